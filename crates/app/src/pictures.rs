//! The pictures and the HTML report of a run (`tripod-plot`), beside its
//! CSV: drawn from the run in memory after `tripod simulate`, or from the
//! run folder (`run.toml` and `simulation.csv`) by `tripod plot`.

use crate::{AppError, Overrides};
use std::path::{Path, PathBuf};
use tripod_config::RobotConfig;
use tripod_record::Run;

/// Runs longer than this many samples get no pictures: the run is held in
/// memory (about 0.8 kB a sample) and a plot of a million points shows no
/// more than one of a hundred thousand.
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

fn record_err(e: tripod_record::Error) -> AppError {
    plot_err(tripod_plot::Error::Record(e))
}

/// Draws every picture of `run` (of `cfg`); without a run (more than
/// [`MAX_PLOT_SAMPLES`] samples, or `draw == false`: `--no-plots`), removes
/// the pictures of an earlier run, which would no longer match its CSV. The
/// files go into `into` (a run folder's staging folder) until they are
/// installed in `dir`, the name the messages show.
pub fn write_into(
    cfg: &RobotConfig,
    dir: &Path,
    into: &Path,
    run: Option<&Run>,
    samples: usize,
    draw: bool,
) -> Result<Pictures, AppError> {
    let why = match run {
        Some(run) if draw => return draw_into(run, cfg, into),
        _ if !draw => "--no-plots".to_string(),
        _ => format!(
            "{samples} samples is more than {MAX_PLOT_SAMPLES}; rerun with a lower --rate or fewer --cycles, or plot a shorter run with `tripod plot`"
        ),
    };
    let removed = remove_stale(into);
    Ok(Pictures::Skipped(if removed > 0 {
        format!(
            "{why} (removed {removed} pictures of an earlier run from {})",
            crate::output::escape(&dir.display().to_string())
        )
    } else {
        why
    }))
}

/// Renders every file in memory, then writes each atomically into `dir`.
fn draw_into(run: &Run, cfg: &RobotConfig, dir: &Path) -> Result<Pictures, AppError> {
    let files = tripod_plot::render_all(run, cfg, &tripod_plot::PictureOptions::default())
        .map_err(plot_err)?;
    let mut written = Vec::with_capacity(files.len());
    for f in &files {
        let path = dir.join(&f.name);
        crate::output::write_atomic(&path, &f.bytes)?;
        written.push(path);
    }
    Ok(Pictures::Written(written))
}

/// Removes the picture files of an earlier run from `dir`; returns how many.
fn remove_stale(dir: &Path) -> usize {
    tripod_plot::FILE_NAMES
        .iter()
        .chain(&tripod_plot::MOTOR_FILE_NAMES)
        .chain(&tripod_plot::STABILITY_FILE_NAMES)
        .filter(|name| std::fs::remove_file(dir.join(name)).is_ok())
        .count()
}

/// The config that made `run`, from its manifest: the recorded text, with
/// the recorded mode, model and rule.
fn recorded_config(run: &Run, manifest: &str) -> Result<RobotConfig, AppError> {
    let s = &run.settings;
    let mut cfg = tripod_config::parse(&s.config_source, &s.config).map_err(|e| {
        record_err(tripod_record::Error::Manifest {
            file: manifest.to_string(),
            message: format!("the recorded config does not load: {e}"),
        })
    })?;
    Overrides {
        mode: Some(s.mode),
        model: Some(s.model),
        reactions: Some(s.foot_reactions),
    }
    .apply(&mut cfg);
    Ok(cfg)
}

/// `tripod plot DIR [CONFIG] [--mode ..] [--model ..] [--reactions ..]`:
/// the pictures of an existing run, drawn with what made it (`DIR/run.toml`).
///
/// A config or flags given must agree with the run's: otherwise the error
/// names what differs, and nothing is drawn. The pictures go into `into` (a
/// run folder's staging folder) until they are installed in `dir`.
pub fn plot_into(
    dir: &Path,
    config: Option<&Path>,
    overrides: &Overrides,
    into: &Path,
) -> Result<Pictures, AppError> {
    let manifest = dir.join(tripod_record::MANIFEST_FILE).display().to_string();
    let run = Run::load(dir).map_err(record_err)?;
    let recorded = recorded_config(&run, &manifest)?;
    let mut given = match config {
        Some(p) => tripod_config::load_or_default(Some(p))?,
        None => recorded.clone(),
    };
    overrides.apply(&mut given);
    if let Some(why) = disagreement(&recorded, &given) {
        let flags =
            overrides.mode.is_some() || overrides.model.is_some() || overrides.reactions.is_some();
        let what = match (config, flags) {
            (Some(p), true) => format!("{} with these flags", p.display()),
            (Some(p), false) => p.display().to_string(),
            (None, _) => "these flags".to_string(),
        };
        return Err(record_err(tripod_record::Error::Manifest {
            file: manifest,
            message: format!(
                "the run was made with {why}; {what} would relabel it: give no config and no flags (the run's own are used), or the same ones"
            ),
        }));
    }
    if run.len() > MAX_PLOT_SAMPLES {
        return Ok(Pictures::Skipped(format!(
            "{} holds {} samples, more than {MAX_PLOT_SAMPLES}",
            dir.join(tripod_record::CSV_FILE).display(),
            run.len()
        )));
    }
    draw_into(&run, &recorded, into)
}

/// What differs between the config that made a run and the one given, in
/// words; `None` when they agree (whatever their file names).
fn disagreement(recorded: &RobotConfig, given: &RobotConfig) -> Option<String> {
    let (r, g) = (recorded, given);
    if r.gait.mode != g.gait.mode {
        return Some(format!(
            "gait mode {}, not {}",
            r.gait.mode.name(),
            g.gait.mode.name()
        ));
    }
    if r.dynamics.model != g.dynamics.model {
        return Some(format!(
            "torque model {}, not {}",
            r.dynamics.model.name(),
            g.dynamics.model.name()
        ));
    }
    if r.dynamics.reactions != g.dynamics.reactions {
        return Some(format!(
            "foot reactions {}, not {}",
            r.dynamics.reactions.name(),
            g.dynamics.reactions.name()
        ));
    }
    let mut g = g.clone();
    g.source = r.source.clone();
    if *r != g {
        return Some(format!(
            "the config {} ({:?}), whose robot, gait or dynamics differ from the one given",
            r.source, r.name
        ));
    }
    None
}
