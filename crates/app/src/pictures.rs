//! The pictures and the HTML report of a run (`tripod-plot`), beside its CSV.

use crate::AppError;
use std::path::{Path, PathBuf};
use tripod_config::RobotConfig;

/// Runs longer than this many samples get no pictures: the plotting crate
/// holds the whole run in memory (about 0.8 kB a sample) and a plot of a
/// million points shows no more than one of a hundred thousand.
pub const MAX_PLOT_SAMPLES: usize = 200_000;

/// What [`write`] did.
#[derive(Debug, Clone)]
pub enum Pictures {
    /// The files written.
    Written(Vec<PathBuf>),
    /// Why none were.
    Skipped(String),
}

impl Pictures {
    /// One line for the terminal.
    pub fn render(&self) -> String {
        match self {
            Pictures::Written(files) => {
                let dir = files
                    .first()
                    .and_then(|f| f.parent())
                    .map(|d| d.display().to_string())
                    .unwrap_or_default();
                format!(
                    "pictures: {} files in {dir} (open report.html)\n",
                    files.len()
                )
            }
            Pictures::Skipped(why) => format!("pictures: skipped: {why}\n"),
        }
    }
}

fn plot_err(e: tripod_plot::Error) -> AppError {
    AppError::Plot { cause: e }
}

/// Draws every picture of the run in `dir` (its `simulation.csv`) for `cfg`,
/// unless the run has more than [`MAX_PLOT_SAMPLES`] samples.
pub fn write(cfg: &RobotConfig, dir: &Path, samples: usize) -> Result<Pictures, AppError> {
    if samples > MAX_PLOT_SAMPLES {
        return Ok(Pictures::Skipped(format!(
            "{samples} samples is more than {MAX_PLOT_SAMPLES}; rerun with a lower --rate or fewer --cycles, or plot a shorter run with `tripod plot`"
        )));
    }
    plot_dir(cfg, dir)
}

/// `tripod plot DIR`: the pictures of an existing run.
pub fn plot_dir(cfg: &RobotConfig, dir: &Path) -> Result<Pictures, AppError> {
    let series = tripod_plot::Series::from_path(&dir.join("simulation.csv")).map_err(plot_err)?;
    if series.len() > MAX_PLOT_SAMPLES {
        return Ok(Pictures::Skipped(format!(
            "{} holds {} samples, more than {MAX_PLOT_SAMPLES}",
            dir.join("simulation.csv").display(),
            series.len()
        )));
    }
    let files = tripod_plot::write_all(&series, cfg, dir, &tripod_plot::Options::default())
        .map_err(plot_err)?;
    Ok(Pictures::Written(files))
}
