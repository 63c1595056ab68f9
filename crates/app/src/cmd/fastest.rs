//! `tripod fastest`: the shortest cycle time every motor can follow
//! (docs/motors.md, "How to run it"; the search is
//! [`tripod_study::fastest`]).

use super::common::{Format, load};
use crate::AppError;
use crate::output::json;
use std::path::PathBuf;

/// The arguments of `tripod fastest`.
#[derive(Debug, clap::Args)]
pub struct FastestArgs {
    /// Robot config (TOML) with a `[motors]` section; default: the embedded
    /// paper robot (which has none).
    pub config: Option<PathBuf>,
    /// Sample rate of each simulated cycle, Hz (1 to 100000); never coarser
    /// than `tripod check`'s 1 kHz, so that `tripod check` of a config with
    /// the cycle time found samples the same points.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub rate: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Runs `tripod fastest`.
pub(crate) fn run(args: FastestArgs) -> Result<String, AppError> {
    let cfg = load(args.config)?;
    let found = tripod_study::fastest(&cfg, args.rate)?;
    match args.format {
        Format::Json => json(&found),
        Format::Text => Ok(tripod_study::fastest::render(&found)),
    }
}
