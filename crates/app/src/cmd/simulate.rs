//! `tripod simulate`: run the gait, write the run folder (CSV, pictures,
//! report) as one unit, print the summary.

use super::common::{Format, RunArgs, load};
use crate::output::{RunFolder, json};
use crate::pictures::{self, Pictures};
use crate::{AppError, SimOptions};
use std::path::{Path, PathBuf};

/// The arguments of `tripod simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Robot config (TOML); default: the embedded paper robot.
    pub config: Option<PathBuf>,
    /// Output folder (the run's files replace an earlier run's as one unit;
    /// other files in it are kept).
    #[arg(short = 'o', long, default_value = "results")]
    pub out: PathBuf,
    /// Write only the CSV, no pictures or report.html.
    #[arg(long)]
    pub no_plots: bool,
    /// How to run.
    #[command(flatten)]
    pub run: RunArgs,
    /// Format of the summary on stdout (the CSV is the same either way).
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// With contacts configured: keep simulating where the robot falls and
    /// mark those samples (CSV column `falls`) instead of ending with exit 4.
    #[arg(long)]
    pub allow_falls: bool,
}

/// The files of a run folder (`tripod simulate --out DIR`): the CSV (and
/// with contacts `stability.jsonl`), the manifest `run.toml`, the pictures
/// and the report. A run replaces all of them as one unit; other files in
/// the folder are left alone.
pub fn run_files() -> Vec<&'static str> {
    let mut v = vec![
        tripod_record::CSV_FILE,
        tripod_study::STABILITY_JSONL,
        tripod_record::MANIFEST_FILE,
    ];
    v.extend(tripod_plot::FILE_NAMES);
    v.extend(tripod_plot::MOTOR_FILE_NAMES);
    v.extend(tripod_plot::STABILITY_FILE_NAMES);
    v
}

/// Runs `tripod simulate`.
pub(crate) fn run(args: SimulateArgs) -> Result<String, AppError> {
    let SimulateArgs {
        config,
        out,
        no_plots,
        run,
        format,
        allow_falls,
    } = args;
    let mut cfg = load(config)?;
    run.overrides.apply(&mut cfg);
    // Bad flags and oversized runs fail before the folder is touched.
    tripod_study::check_options(run.rate, run.cycles)?;
    tripod_study::check_size(&cfg, run.rate, run.cycles)?;
    let folder = RunFolder::open(&out, &run_files())?;
    let opts = SimOptions {
        rate: run.rate,
        cycles: run.cycles,
        allow_falls,
    };
    let (mut summary, pictures) = (|| {
        let (summary, run) =
            crate::recorded::simulate_into(&cfg, &opts, Some(folder.staging()), !no_plots)?;
        let pictures = pictures::write_into(
            &cfg,
            &out,
            folder.staging(),
            run.as_ref(),
            summary.samples,
            !no_plots,
        )?;
        Ok((summary, pictures))
    })()
    .map_err(|e| folder.unstage(e))?;
    let installed = folder.commit()?;
    for w in &summary.warnings {
        eprintln!("warning: {}", crate::output::escape(w));
    }
    summary.csv = Some(out.join("simulation.csv"));
    let pictures = match pictures {
        Pictures::Written(files) => Pictures::Written(in_folder(&out, &files)),
        Pictures::Skipped(why) => {
            let n = installed
                .removed
                .iter()
                .filter(|r| {
                    tripod_plot::FILE_NAMES.contains(&r.as_str())
                        || tripod_plot::STABILITY_FILE_NAMES.contains(&r.as_str())
                })
                .count();
            Pictures::Skipped(if n > 0 {
                format!(
                    "{why} (removed {n} pictures of an earlier run from {})",
                    crate::output::escape(&out.display().to_string())
                )
            } else {
                why
            })
        }
    };
    match format {
        Format::Text => {
            let mut text = summary.render();
            text.push_str(&pictures.render());
            Ok(text)
        }
        Format::Json => json(&summary.json()),
    }
}

/// `files` (paths in the staging folder) as paths in `dir`.
fn in_folder(dir: &Path, files: &[PathBuf]) -> Vec<PathBuf> {
    files
        .iter()
        .filter_map(|f| f.file_name())
        .map(|n| dir.join(n))
        .collect()
}
