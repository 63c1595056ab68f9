//! `tripod sweep`: the command line of the design sweep (the work is in
//! `tripod_study::sweep`).

use super::common::Overrides;
use crate::AppError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::time::Instant;
use tripod_study::sweep::Grid;

/// The arguments of `tripod sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Robot config (TOML) the grid starts from; default: the embedded paper robot.
    pub config: Option<PathBuf>,
    /// The swept keys and their values (`tripod sweep --help`).
    #[arg(
        help = "A numeric config key by its dotted path and its values: KEY=START:STOP:STEPS (STEPS evenly spaced values, both ends included) or KEY=V1,V2,...; array elements are 1-based, e.g. legs[1].mount_deg, start.cg[2]. Repeat for a grid over several keys.",
        long = "set",
        value_name = "KEY=START:STOP:STEPS",
        required = true,
        allow_hyphen_values = true
    )]
    pub set: Vec<String>,
    /// The CSV to write (atomically; `-` for stdout, the summary then goes
    /// to stderr).
    #[arg(short = 'o', long = "out", default_value = "results/sweep.csv")]
    pub out: PathBuf,
    /// Sample rate of each simulation, Hz (1 to 100000).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub rate: f64,
    /// Number of locomotion cycles of each simulation (1 to 10000).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub cycles: usize,
    /// Overrides of the config's modes, for every combination.
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Runs `tripod sweep`.
pub(crate) fn run(args: SweepArgs, stdout: &mut dyn std::io::Write) -> Result<String, AppError> {
    let started = Instant::now();
    let grid = Grid::new(args.config.as_deref(), &args.set, args.rate, args.cycles)?;
    // Fail on an unwritable output before the work, not after it; the file
    // (and its temporary) is made only once the results exist.
    crate::output::check_output(&args.out)?;
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(grid.combinations() as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("sweep {bar:40} {pos}/{len} combinations, ETA {eta}")
    {
        bar.set_style(style);
    }
    let overrides = |cfg: &mut tripod_config::RobotConfig| args.overrides.apply(cfg);
    // After SIGINT/SIGTERM the remaining combinations are skipped.
    let full = grid.run(&overrides, &|| bar.inc(1), &|| {
        crate::output::signalled().is_some()
    });
    bar.finish_and_clear();
    if let Some(signal) = crate::output::signalled() {
        return Err(AppError::Files(tripod_files::Error::Interrupted { signal }));
    }
    let bytes = grid
        .table(&full)
        .map_err(|e| AppError::output(&args.out, std::io::Error::other(e.to_string())))?;
    crate::output::write_output(&args.out, &bytes, stdout)?;
    let text = grid.summary(
        &full,
        &overrides,
        &args.out.display().to_string(),
        started.elapsed().as_secs_f64(),
    );
    if args.out.as_os_str() == "-" {
        // The CSV took stdout: the summary goes to stderr.
        let _ = std::io::Write::write_all(&mut std::io::stderr(), text.as_bytes());
        return Ok(String::new());
    }
    Ok(text)
}
