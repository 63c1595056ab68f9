//! The rate rule every command shares: the run options' ranges, the
//! largest run, and the step at which a motion's poses are checked.

use crate::Error;
use tripod_config::RobotConfig;
use tripod_geometry::Real;

/// The step of the whole-motion check: 1 ms, or the run's own step if finer,
/// but never more than [`MAX_SAMPLES`] poses, so that a check always ends.
pub fn check_step(duration: Real, rate: Real) -> Real {
    let dt = (1.0 / rate).min(1e-3);
    dt.max(duration / (MAX_SAMPLES - 1) as Real)
}

/// Checks the run options.
pub fn check_options(rate: Real, cycles: usize) -> Result<(), Error> {
    if !(rate.is_finite() && (1.0..=100_000.0).contains(&rate)) {
        return Err(Error::Argument {
            arg: "--rate",
            message: format!(
                "{} Hz is out of range (allowed: 1 to 100000 Hz)",
                tripod_config::fmt::exact(rate)
            ),
        });
    }
    if !(1..=10_000).contains(&cycles) {
        return Err(Error::Argument {
            arg: "--cycles",
            message: format!("{cycles} is out of range (allowed: 1 to 10000)"),
        });
    }
    Ok(())
}

/// The most samples one run takes (`rate x cycles x gait.cycle_time`, plus
/// one): 10^7, e.g. 1 kHz over 1666 cycles of 6 s. More would take minutes
/// to hours and, with a CSV, gigabytes per million rows' worth of 1.3 kB.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Formats a sample count that may be astronomically large.
pub fn count(n: Real) -> String {
    if n < 1e15 {
        format!("{n:.0}")
    } else {
        format!("{n:.3e}")
    }
}

/// Checks that a run of `cfg` at `rate` Hz over `cycles` cycles stays within
/// [`MAX_SAMPLES`], before anything is planned.
pub fn check_size(cfg: &RobotConfig, rate: Real, cycles: usize) -> Result<(), Error> {
    let n = (cfg.gait.cycle_time * cycles as Real * rate).ceil() + 1.0;
    if n.is_finite() && n <= MAX_SAMPLES as Real {
        return Ok(());
    }
    Err(Error::Argument {
        arg: "--rate, --cycles",
        message: format!(
            "{} Hz over {cycles} cycle(s) of gait.cycle_time = {} s is {} samples (allowed: up to {MAX_SAMPLES} per run; lower --rate or --cycles)",
            tripod_config::fmt::exact(rate),
            tripod_config::fmt::exact(cfg.gait.cycle_time),
            count(n)
        ),
    })
}
