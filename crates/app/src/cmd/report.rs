//! `tripod report`: the torque statistics of a run, beside the paper's
//! ranges. Writes no file.

use super::common::{Format, RunArgs, load};
use crate::output::json;
use crate::{AppError, SimOptions};
use std::path::PathBuf;

/// The arguments of `tripod report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// Robot config (TOML); default: the embedded paper robot.
    pub config: Option<PathBuf>,
    /// How to run.
    #[command(flatten)]
    pub run: RunArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// With contacts configured: report the samples where the robot falls
    /// instead of ending with exit 4.
    #[arg(long)]
    pub allow_falls: bool,
}

/// Runs `tripod report`.
pub(crate) fn run(args: ReportArgs) -> Result<String, AppError> {
    let mut cfg = load(args.config)?;
    args.run.overrides.apply(&mut cfg);
    let opts = SimOptions {
        rate: args.run.rate,
        cycles: args.run.cycles,
        allow_falls: args.allow_falls,
    };
    // One run: its statistics, its stage table and its motor margins; a
    // motor that cannot follow is reported, not an error (`tripod check`
    // is the gate).
    let tripod_study::report::Reported {
        summary,
        stability,
        motors,
    } = tripod_study::report::report(&cfg, &opts)?;
    let motors = match (&cfg.motors, motors) {
        (Some(m), Some(report)) => {
            let violation = report.verdict().err().map(|v| v.to_string());
            Some((
                tripod_study::motors::json(&report, m, args.run.rate),
                violation,
            ))
        }
        _ => None,
    };
    match args.format {
        Format::Text => {
            let mut text = tripod_study::report::render(&summary);
            if let Some(s) = &stability {
                text.push_str(&tripod_study::render_stability_report(s));
            }
            if let Some(s) = &summary.stability {
                text.push_str(&tripod_study::render_run_stability(s));
            }
            for w in &summary.warnings {
                eprintln!("warning: {}", crate::output::escape(w));
            }
            if let Some((m, violation)) = &motors {
                text.push_str(&tripod_study::motors::render(m));
                if let Some(v) = violation {
                    text.push_str(&format!(
                        "  a motor cannot follow: {}\n",
                        crate::output::escape(v)
                    ));
                }
            }
            Ok(text)
        }
        Format::Json => {
            let to_value = |v: serde_json::Result<serde_json::Value>| {
                v.map_err(|e| {
                    AppError::Study(tripod_study::Error::Argument {
                        arg: "--format",
                        message: e.to_string(),
                    })
                })
            };
            let mut v = match motors {
                None => to_value(serde_json::to_value(tripod_study::report::json(&summary)))?,
                Some((m, violation)) => to_value(serde_json::to_value(ReportWithMotors {
                    report: tripod_study::report::json(&summary),
                    motors: m,
                    motor_violation: violation,
                }))?,
            };
            if let Some(s) = &stability {
                let mut s = to_value(serde_json::to_value(s))?;
                // The worst instants over the report's run, every sample.
                if let (Some(run), Some(o)) = (&summary.stability, s.as_object_mut()) {
                    o.insert("run".into(), to_value(serde_json::to_value(run))?);
                }
                if let Some(o) = v.as_object_mut() {
                    o.insert("stability".into(), s);
                }
            }
            if !summary.warnings.is_empty()
                && let Some(o) = v.as_object_mut()
            {
                o.insert("warnings".into(), summary.warnings.clone().into());
            }
            json(&v)
        }
    }
}

/// `tripod report --format json` with a `motors` object (and
/// `motor_violation`, the first violation's line or null) beside the run's
/// fields, when the config has `[motors]`.
#[derive(serde::Serialize)]
struct ReportWithMotors<R: serde::Serialize> {
    #[serde(flatten)]
    report: R,
    motors: tripod_study::motors::MotorsJson,
    motor_violation: Option<String>,
}
