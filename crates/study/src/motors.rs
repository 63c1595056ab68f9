//! The motor check of a run (docs/motors.md): one cycle of the config's
//! gait simulated at a given rate, every joint's (speed, torque) checked
//! against its motor's envelope and the cycle RMS against the rated torque;
//! shared by `tripod check`, `tripod report` and `tripod fastest`.

use crate::{Contacts, Error, Frame, Observer, Study};
use std::fmt::Write as _;
use tripod_config::{MotorSet, RobotConfig};
use tripod_geometry::{LEGS, Real};
use tripod_motor::{JointReport, MotorCheck, MotorReport, joint_name};
use tripod_sim::Stats;

/// The motor envelope over a run, as an observer: every sample's (speed,
/// torque) of every joint against its motor, and the RMS against the
/// rated torque.
#[derive(Debug, Clone)]
pub struct MotorEnvelope<'a> {
    check: MotorCheck,
    config: &'a str,
}

impl<'a> MotorEnvelope<'a> {
    /// An empty check of `cfg`'s `motors`.
    pub fn new(cfg: &'a RobotConfig, motors: &MotorSet) -> Self {
        Self {
            check: MotorCheck::new(motors.motors()),
            config: &cfg.source,
        }
    }

    /// The report: the margins; `report.verdict()` says whether every
    /// motor can follow.
    pub fn report(&self) -> MotorReport {
        self.check.report()
    }
}

impl Observer for MotorEnvelope<'_> {
    fn observe(&mut self, f: &Frame<'_>) -> Result<(), Error> {
        let g = &f.tick.gait;
        let speeds: [[Real; 2]; LEGS] = std::array::from_fn(|i| g.legs[i].qd);
        let torques: [[Real; 2]; LEGS] = std::array::from_fn(|i| f.tick.torques.legs[i].total);
        self.check
            .add(f.time, &speeds, &torques)
            .map_err(|cause| Error::MotorInput {
                config: self.config.to_string(),
                cause,
            })
    }
}

/// Simulates the checked cycles of `cfg` ([`Study::checked`]) at `rate` Hz
/// and checks every joint against `motors`.
pub fn check_motors(
    cfg: &RobotConfig,
    motors: &MotorSet,
    rate: Real,
) -> Result<MotorReport, Error> {
    Ok(run_cycle(cfg, Some(motors), rate)?
        .1
        .unwrap_or_else(|| MotorCheck::new(motors.motors()).report()))
}

/// The motion of `cfg` at `rate` Hz over its checked cycles: its statistics
/// and, with `motors`, the motor check of the same samples.
pub fn run_cycle(
    cfg: &RobotConfig,
    motors: Option<&MotorSet>,
    rate: Real,
) -> Result<(Stats, Option<MotorReport>), Error> {
    let study = Study::checked(cfg)?;
    crate::check_size(cfg, rate, study.cycles())?;
    let mut stats = Stats::default();
    let mut envelope = motors.map(|m| MotorEnvelope::new(cfg, m));
    match envelope.as_mut() {
        Some(e) => study.run(rate, Contacts::Off, &mut [&mut stats, e])?,
        None => study.run(rate, Contacts::Off, &mut [&mut stats])?,
    };
    Ok((stats, envelope.map(|e| e.report())))
}

/// `Ok` with the report when every motor follows, else the violation as an
/// error (exit 4).
pub fn require(cfg: &RobotConfig, report: MotorReport) -> Result<MotorReport, Error> {
    match report.verdict() {
        Ok(()) => Ok(report),
        Err(cause) => Err(Error::Motor {
            config: cfg.source.clone(),
            cause,
        }),
    }
}

/// One joint's motor margins (`motors.joints[]` of docs/cli.md's JSON).
#[derive(Debug, serde::Serialize)]
pub struct JointMotorJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// `hip` or `knee`.
    pub joint: &'static str,
    /// The motor's name in the config.
    pub motor: String,
    /// The motor's stall torque at the joint, N m.
    pub stall_torque_n_m: Real,
    /// The motor's no-load speed at the joint, rad/s.
    pub no_load_speed_rad_s: Real,
    /// The motor's rated (continuous) torque at the joint, N m.
    pub rated_torque_n_m: Real,
    /// Largest |torque| over the cycle, N m.
    pub peak_torque_n_m: Real,
    /// Largest |speed| over the cycle, rad/s.
    pub peak_speed_rad_s: Real,
    /// RMS torque over the cycle, N m.
    pub rms_torque_n_m: Real,
    /// Smallest envelope margin of any sample (1 at rest, 0 on the
    /// boundary, negative outside).
    pub envelope_margin: Real,
    /// Time of that sample, s.
    pub envelope_margin_time_s: Real,
    /// `1 - rms / rated`.
    pub thermal_margin: Real,
    /// The smaller of the two margins.
    pub margin: Real,
    /// The limit that sets `margin`.
    pub limit: &'static str,
}

/// The `motors` object of `tripod check --format json`.
#[derive(Debug, serde::Serialize)]
pub struct MotorsJson {
    /// The rate the cycle was simulated at, Hz.
    pub rate_hz: Real,
    /// Samples per joint.
    pub samples: usize,
    /// Always `true` (a motor that cannot follow is an error, exit 4).
    pub feasible: bool,
    /// The joint with the smallest margin.
    pub limiting: LimitingJson,
    /// Every joint, leg by leg, hip then knee.
    pub joints: Vec<JointMotorJson>,
}

/// The limiting joint.
#[derive(Debug, serde::Serialize)]
pub struct LimitingJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// `hip` or `knee`.
    pub joint: &'static str,
}

fn joint_json(r: &JointReport, name: &str) -> JointMotorJson {
    let (margin, limit) = r.margin();
    let (env, env_t) = r.worst.map_or((1.0, 0.0), |w| (w.check.margin, w.time));
    JointMotorJson {
        leg: r.leg,
        joint: joint_name(r.joint),
        motor: name.to_string(),
        stall_torque_n_m: r.motor.stall_torque(),
        no_load_speed_rad_s: r.motor.no_load_speed(),
        rated_torque_n_m: r.motor.rated_torque(),
        peak_torque_n_m: r.peak_torque,
        peak_speed_rad_s: r.peak_speed,
        rms_torque_n_m: r.rms,
        envelope_margin: env,
        envelope_margin_time_s: env_t,
        thermal_margin: r.thermal_margin,
        margin,
        limit: limit.name(),
    }
}

/// The report as JSON.
pub fn json(report: &MotorReport, motors: &MotorSet, rate: Real) -> MotorsJson {
    let (leg, joint) = report.limiting();
    MotorsJson {
        rate_hz: rate,
        samples: report.joints[0][0].samples,
        feasible: report.verdict().is_ok(),
        limiting: LimitingJson {
            leg,
            joint: joint_name(joint),
        },
        joints: report
            .joints
            .iter()
            .flatten()
            .map(|r| joint_json(r, &motors.joints[r.leg - 1][r.joint - 1].name))
            .collect(),
    }
}

/// The report as text: one line per joint, then the limiting joint.
pub fn render(m: &MotorsJson) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "  motors (one cycle at {} Hz, {} samples per joint):",
        tripod_config::fmt::exact(m.rate_hz),
        m.samples
    );
    for j in &m.joints {
        let _ = writeln!(
            out,
            "    leg {} {:<4} {}: peak {:.4e} N m (stall {:.4e}), peak speed {:.4} rad/s (no-load {:.4}), RMS {:.4e} N m (rated {:.4e}); margins: envelope {:.4} at t = {:.4} s, thermal {:.4}",
            j.leg,
            j.joint,
            tripod_config::fmt::terminal(&j.motor),
            j.peak_torque_n_m,
            j.stall_torque_n_m,
            j.peak_speed_rad_s,
            j.no_load_speed_rad_s,
            j.rms_torque_n_m,
            j.rated_torque_n_m,
            j.envelope_margin,
            j.envelope_margin_time_s,
            j.thermal_margin
        );
    }
    let lim = m
        .joints
        .iter()
        .find(|j| j.leg == m.limiting.leg && j.joint == m.limiting.joint);
    if let Some(j) = lim {
        let _ = writeln!(
            out,
            "  limiting joint: leg {} {}, margin {:.4} ({})",
            j.leg, j.joint, j.margin, j.limit
        );
    }
    out
}
