//! The fastest cycle (`tripod fastest`, docs/motors.md "How to run it"):
//! the gait keeps its shape (the three stages scale with the cycle time);
//! each candidate cycle is run and checked as [`crate::check`] does, and
//! `tripod_motor::fastest_cycle` brackets and bisects to 0.1 %.

use crate::{Error, motors::MotorsJson};
use std::fmt::Write as _;
use tripod_config::RobotConfig;
use tripod_geometry::Real;
use tripod_motor::{MotorReport, SearchError, SearchOptions, Verdict, fastest_cycle};

/// The fastest cycle and its motor check: `tripod fastest --format json`
/// (schema `tripod.fastest.v1`).
#[derive(Debug, serde::Serialize)]
pub struct Fastest {
    /// `"tripod.fastest.v1"`.
    pub schema: &'static str,
    /// The config's source.
    pub source: String,
    /// The config's own cycle time, s.
    pub config_cycle_time_s: Real,
    /// Whether every motor follows the config's own cycle.
    pub config_cycle_feasible: bool,
    /// The shortest cycle time found feasible, s.
    pub cycle_time_s: Real,
    /// The climbing speed at that cycle time, `gait.stroke / cycle_time`,
    /// m/s.
    pub climbing_speed_m_s: Real,
    /// Predicate evaluations (simulated cycles) of the search.
    pub evaluations: usize,
    /// The motor check at `cycle_time_s`.
    pub motors: MotorsJson,
    /// The cycle time 1 % shorter, s.
    pub faster_cycle_time_s: Real,
    /// Why a motor cannot follow it (the violation's line), or null if it
    /// can (the search's assumption of monotonicity failed).
    pub faster_violation: Option<String>,
}

fn with_cycle(cfg: &RobotConfig, t: Real) -> RobotConfig {
    let mut c = cfg.clone();
    c.gait.cycle_time = t;
    c
}

/// The rate a cycle of `t` s is checked at: `tripod check`'s rule.
fn rate_for(rate: Real, t: Real) -> Real {
    1.0 / crate::check_step(t, rate)
}

/// The motor check of `cfg` at cycle time `t`.
fn verdict_at(cfg: &RobotConfig, t: Real, rate: Real) -> Result<Verdict<MotorReport>, Error> {
    let Some(m) = &cfg.motors else {
        return Err(no_motors(cfg));
    };
    let c = with_cycle(cfg, t);
    let r = crate::motors::check_motors(&c, m, rate_for(rate, t))?;
    Ok(if r.verdict().is_ok() {
        Verdict::Feasible(r)
    } else {
        Verdict::Infeasible(r)
    })
}

fn no_motors(cfg: &RobotConfig) -> Error {
    Error::Argument {
        arg: "CONFIG",
        message: format!(
            "{} has no [motors] section: nothing to check the cycle against (see configs/servos/sg90.toml)",
            cfg.source
        ),
    }
}

/// The shortest cycle time every motor of `cfg`'s `[motors]` can follow,
/// its runs sampled at `rate` Hz (never coarser than a check's 1 kHz).
///
/// # Errors
/// No `[motors]`, a bad rate, no cycle up to 600 s that every motor
/// follows (the violation of the longest), or a run that fails.
pub fn fastest(cfg: &RobotConfig, rate: Real) -> Result<Fastest, Error> {
    crate::check_options(rate, 1)?;
    let Some(motors) = cfg.motors.clone() else {
        return Err(no_motors(cfg));
    };
    let start = cfg.gait.cycle_time;
    let bound = tripod_config::bounds::CYCLE_TIME.extremes();
    // The search stays inside the config's range of gait.cycle_time, and
    // below 600 s (a cycle that long is simulated at 1 Hz).
    let opts = SearchOptions {
        min: (start * 1e-3).max(bound[0]),
        max: (start * 1e3).min(bound[1]).min(600.0).max(start),
        ..SearchOptions::from_start(start)
    };
    let own = verdict_at(cfg, start, rate)?.is_feasible();
    let found = fastest_cycle(opts, |t| verdict_at(cfg, t, rate)).map_err(|e| match e {
        SearchError::Predicate { source, .. } => source,
        SearchError::NeverFeasible { report, max } => match report.verdict() {
            Err(cause) => Error::Motor {
                config: format!("{} (every cycle up to {max} s)", cfg.source),
                cause,
            },
            Ok(()) => Error::Argument {
                arg: "CONFIG",
                message: format!("no cycle time up to {max} s is feasible"),
            },
        },
        e => Error::Argument {
            arg: "CONFIG",
            message: e.to_string(),
        },
    })?;
    let t = found.cycle_time;
    let faster = 0.99 * t;
    let faster_violation = match verdict_at(cfg, faster, rate)? {
        Verdict::Infeasible(r) => r.verdict().err().map(|v| v.to_string()),
        Verdict::Feasible(_) => None,
    };
    Ok(Fastest {
        schema: "tripod.fastest.v1",
        source: cfg.source.clone(),
        config_cycle_time_s: start,
        config_cycle_feasible: own,
        cycle_time_s: t,
        climbing_speed_m_s: cfg.gait.stroke / t,
        evaluations: found.evaluations,
        motors: crate::motors::json(&found.report, &motors, rate_for(rate, t)),
        faster_cycle_time_s: faster,
        faster_violation,
    })
}

/// The text of `tripod fastest`.
pub fn render(f: &Fastest) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: fastest cycle every motor can follow: {:.4} s (climbing speed {:.4e} m/s; {} simulated cycles)",
        tripod_config::fmt::terminal(&f.source),
        f.cycle_time_s,
        f.climbing_speed_m_s,
        f.evaluations
    );
    let _ = writeln!(
        out,
        "  the config's own cycle, {} s: {}",
        tripod_config::fmt::exact(f.config_cycle_time_s),
        if f.config_cycle_feasible {
            "every motor follows"
        } else {
            "a motor cannot follow"
        }
    );
    let m = &f.motors;
    if let Some(j) = m
        .joints
        .iter()
        .find(|j| j.leg == m.limiting.leg && j.joint == m.limiting.joint)
    {
        let _ = writeln!(
            out,
            "  limiting: leg {} {} ({}), margin {:.4} ({}): peak {:.4e} N m at up to {:.4} rad/s, RMS {:.4e} N m",
            j.leg,
            j.joint,
            tripod_config::fmt::terminal(&j.motor),
            j.margin,
            j.limit,
            j.peak_torque_n_m,
            j.peak_speed_rad_s,
            j.rms_torque_n_m
        );
    }
    match &f.faster_violation {
        Some(v) => {
            let _ = writeln!(
                out,
                "  1 % faster ({:.4} s) fails: {}",
                f.faster_cycle_time_s,
                tripod_config::fmt::terminal(v)
            );
        }
        None => {
            let _ = writeln!(
                out,
                "  1 % faster ({:.4} s): every motor still follows (the feasibility is not monotone here)",
                f.faster_cycle_time_s
            );
        }
    }
    out
}
