//! The simulated motion as a control sequence a script can replay
//! (docs/mujoco.md): one CSV row per sample.

use crate::Error;
use crate::xml::num;
use std::fmt::Write as _;
use tripod_config::RobotConfig;
use tripod_gait::Phase;
use tripod_geometry::{LEGS, Real};
use tripod_sim::Tick;

/// The most samples [`controls`] writes (about 0.4 GB of text).
pub const MAX_CONTROL_SAMPLES: usize = 1_000_000;

/// What [`controls`] samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlsOptions {
    /// Sample rate, Hz (> 0, finite).
    pub rate: Real,
    /// Locomotion cycles (1 to 10000).
    pub cycles: usize,
}

impl Default for ControlsOptions {
    fn default() -> Self {
        Self {
            rate: 1000.0,
            cycles: 1,
        }
    }
}

/// The CSV header: column names with their units, every column a number.
///
/// `t_s`; the CG `body_{x,y,z}_m`, its velocity `body_v{x,y}_m_s` and
/// acceleration `body_a{x,y}_m_s2` (world frame); then for each leg
/// `leg<i>_`: `adhere` (1 when the foot is on the wall and holds, 0 when
/// it swings), `q{1,2}_rad`, `qd{1,2}_rad_s`, `qdd{1,2}_rad_s2` (hip, knee:
/// the URDF's and MJCF's `leg<i>_hip`, `leg<i>_knee`), `tau{1,2}_Nm` (the
/// feed-forward torque: the rigid-body model's total with the foot forces
/// as computed), `force_{x,y}_N` (the wall's force on the foot, world
/// frame) and `foot_{x,y}_m` (the foot on the wall, world frame).
///
/// A run whose trunk turns adds [`HEADING_COLUMNS`] at the end.
pub fn controls_header() -> String {
    let mut h = String::from(
        "t_s,body_x_m,body_y_m,body_z_m,body_vx_m_s,body_vy_m_s,body_ax_m_s2,body_ay_m_s2",
    );
    for n in 1..=LEGS {
        let _ = write!(
            h,
            ",leg{n}_adhere,leg{n}_q1_rad,leg{n}_q2_rad,leg{n}_qd1_rad_s,leg{n}_qd2_rad_s,\
             leg{n}_qdd1_rad_s2,leg{n}_qdd2_rad_s2,leg{n}_tau1_Nm,leg{n}_tau2_Nm,\
             leg{n}_force_x_N,leg{n}_force_y_N,leg{n}_foot_x_m,leg{n}_foot_y_m"
        );
    }
    h
}

/// The trunk's yaw columns, last in the header of a run whose trunk turns
/// (a config whose `[path]` heading is not `fixed`, `tripod_gait::Gait::
/// turns`): the yaw `psi` about the wall normal (counterclockwise seen from
/// outside the wall, 0 = body axes along the world's), rad, its rate,
/// rad/s, and its acceleration, rad/s^2. Without them a replay of a
/// turning run would hold the trunk at yaw 0. A run whose trunk cannot
/// turn (the paper's robot) has none, so its export is the same bytes as
/// before they existed; the rule is that of `simulation.csv`'s
/// `heading_rad` column.
pub const HEADING_COLUMNS: [&str; 3] = [
    "body_heading_rad",
    "body_heading_rate_rad_s",
    "body_heading_acc_rad_s2",
];

/// The motion of `cfg` (its gait mode, its torque model and reaction rule)
/// sampled at `opts.rate` Hz by [`tripod_sim::tick`], as CSV text: the
/// header [`controls_header`] (and [`HEADING_COLUMNS`] when the trunk
/// turns), then one row per sample, every number the shortest decimal that
/// reads back to the same `f64`.
///
/// Fails on an option out of range ([`Error::Option`]), a run of more
/// than [`MAX_CONTROL_SAMPLES`] samples ([`Error::TooLong`]), or a motion
/// the robot cannot make ([`Error::Sim`]).
pub fn controls(cfg: &RobotConfig, opts: &ControlsOptions) -> Result<String, Error> {
    if !(opts.rate.is_finite() && (1.0..=100_000.0).contains(&opts.rate)) {
        return Err(Error::Option {
            name: "rate",
            value: opts.rate,
            allowed: "1 to 100000 Hz",
        });
    }
    if !(1..=10_000).contains(&opts.cycles) {
        return Err(Error::Option {
            name: "cycles",
            value: opts.cycles as Real,
            allowed: "1 to 10000",
        });
    }
    let study = tripod_study::Study::new(cfg, opts.cycles).map_err(from_study)?;
    // The whole motion is checked at 1 kHz at least, whatever the rate (as
    // `tripod simulate` does).
    let dt = (1.0 / opts.rate).min(1e-3);
    study
        .gait()
        .check(dt.max(study.gait().duration() / (MAX_CONTROL_SAMPLES - 1) as Real))?;
    let n = study.samples(opts.rate).map_err(from_study)?;
    if n > MAX_CONTROL_SAMPLES {
        return Err(Error::TooLong {
            samples: n,
            max: MAX_CONTROL_SAMPLES,
        });
    }
    let turns = study.gait().turns();
    let mut out = controls_header();
    if turns {
        for c in HEADING_COLUMNS {
            out.push(',');
            out.push_str(c);
        }
    }
    out.push('\n');
    // One row per sample of the study's run loop (the same samples as
    // `tripod simulate` at this rate).
    let mut rows = |f: &tripod_study::Frame<'_>| -> Result<(), tripod_study::Error> {
        row(&mut out, f.tick, turns);
        Ok(())
    };
    study
        .run(opts.rate, tripod_study::Contacts::Off, &mut [&mut rows])
        .map_err(from_study)?;
    Ok(out)
}

/// A study's error as the export's: a gait or tick failure as before.
fn from_study(e: tripod_study::Error) -> Error {
    match e {
        tripod_study::Error::Gait { cause, .. } => Error::Gait(cause),
        tripod_study::Error::Sim { cause, .. } => Error::Sim(cause),
        e => Error::Study(e.message()),
    }
}

/// Appends one sample's row.
fn row(out: &mut String, s: &Tick, turns: bool) {
    {
        let g = &s.gait;
        let row = [
            g.t,
            g.body.x,
            g.body.y,
            g.body.z,
            g.body_vel.x,
            g.body_vel.y,
            g.body_acc.x,
            g.body_acc.y,
        ];
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            out.push_str(&num(*v));
        }
        for i in 0..LEGS {
            let l = &g.legs[i];
            let tau = s.torques.legs[i].total;
            let f = s.torques.feet[i];
            let adhere = if l.phase == Phase::Support { 1.0 } else { 0.0 };
            for v in [
                adhere,
                l.pose.q[0],
                l.pose.q[1],
                l.qd[0],
                l.qd[1],
                l.qdd[0],
                l.qdd[1],
                tau[0],
                tau[1],
                f.x,
                f.y,
                l.foot_world.x,
                l.foot_world.y,
            ] {
                out.push(',');
                out.push_str(&num(v));
            }
        }
        if turns {
            for v in [g.heading, g.heading_rate, g.heading_acc] {
                out.push(',');
                out.push_str(&num(v));
            }
        }
        out.push('\n');
    }
}
