//! `tripod optimize`: the command line of the design optimisation (the
//! work is in `crate::optimize`; docs/optimization.md, docs/cli.md).

use super::common::Format;
use crate::AppError;
use crate::output::{RunFolder, escape, json, num};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tripod_config::edit::Document;
use tripod_geometry::Real;
use tripod_study::optimize::{
    MAX_CHOICE_COMBINATIONS, Metrics, Objective, Optimised, OptimizeJson, Search, Vary, check_keys,
    render_rows,
};

/// The arguments of `tripod optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {
    /// Robot config (TOML) to start from; default: the embedded paper robot.
    pub config: Option<PathBuf>,
    /// What to minimise: peak-torque (any joint), peak-hip-torque,
    /// peak-knee-torque, rms-torque (the largest joint RMS),
    /// energy-per-metre, cycle-time or required-adhesion (only with contacts
    /// configured), or a weighted sum such as `peak-torque=1,rms-torque=0.5`.
    /// Default: the config's `[optimize]` `objective`.
    #[arg(long, value_name = "NAME[=WEIGHT],...")]
    pub objective: Option<String>,
    /// A config key to vary, by the dotted path of `tripod sweep --set`
    /// (1-based array elements): `KEY=LO:HI` for a number within bounds
    /// (e.g. `gait.stroke=0.02:0.04`, `legs[1].foot[1]=0.07:0.11`; the
    /// range grammar of `tripod sweep --set`, whose START:STOP:STEPS adds
    /// the steps; the older `LO..HI` is read the same, with a hint), or
    /// `KEY=A,B,...` for a choice among values (e.g.
    /// `legs[1].branch=positive,negative`). Repeat for several keys.
    /// Default: the config's `[optimize]` `vary` list.
    #[arg(
        long = "vary",
        value_name = "KEY=LO:HI|KEY=A,B",
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,
    /// The seed of the search: the same seed gives the same result
    /// (default: the config's `[optimize]` `seed`, else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Objective evaluations (designs simulated) per combination of
    /// choices, 1 to 100000 (default: the config's `[optimize]`
    /// `evaluations`, else 600).
    #[arg(long, allow_negative_numbers = true)]
    pub evaluations: Option<i64>,
    /// Output folder: optimized.toml (the optimised config, comments
    /// kept), optimize.json, Figure 3 before and after, report.html.
    #[arg(short = 'o', long, default_value = "results/optimize")]
    pub out: PathBuf,
    /// No progress bar (it is also off when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
    /// Format of the comparison on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// The files of an optimisation's output folder.
pub const FILES: [&str; 7] = [
    "optimized.toml",
    "optimize.json",
    "figure3-before.png",
    "figure3-before.svg",
    "figure3-after.png",
    "figure3-after.svg",
    "report.html",
];

fn arg(arg: &'static str, message: String) -> tripod_study::Error {
    tripod_study::Error::Argument { arg, message }
}

/// Runs `tripod optimize`.
pub(crate) fn run(args: OptimizeArgs) -> Result<String, AppError> {
    let started = Instant::now();
    let doc = Document::load_or_default(args.config.as_deref())?;
    let base = doc.config();
    let section = base.optimize.clone().unwrap_or_default();
    // A word from the config's [optimize] fails as a config error naming
    // the file, line, column and key (exit 3); from a flag, as a usage error.
    let in_config = |e: tripod_study::Error, key: String, at: (usize, usize)| match e {
        tripod_study::Error::Argument { message, .. } => {
            tripod_study::Error::Config(tripod_config::Error::Parse {
                file: base.source.clone(),
                line: at.0,
                column: at.1,
                key,
                message,
            })
        }
        e => e,
    };
    let objective = match (&args.objective, &section.objective) {
        (Some(o), _) => Objective::parse(o)?,
        (None, Some((o, at))) => {
            Objective::parse(o).map_err(|e| in_config(e, "optimize.objective".into(), *at))?
        }
        (None, None) => {
            return Err(arg(
                "--objective",
                format!(
                    "no objective: give --objective or `objective` in the config's [optimize] (allowed: {})",
                    tripod_study::optimize::OBJECTIVES.join(", ")
                ),
            ).into());
        }
    };
    let (lo, hi) = tripod_config::bounds::OPTIMIZE_EVALUATIONS;
    let evaluations = args
        .evaluations
        .or(section.evaluations.map(|n| n as i64))
        .unwrap_or(600);
    let budget = usize::try_from(evaluations)
        .ok()
        .filter(|&n| n >= lo as usize && n <= hi as usize)
        .ok_or_else(|| {
            arg(
                "--evaluations",
                format!("{evaluations} is out of range (allowed: {lo} to {hi})"),
            )
        })?;
    let seed = args.seed.or(section.seed).unwrap_or(1);
    let vary = if args.vary.is_empty() {
        section
            .vary
            .iter()
            .enumerate()
            .map(|(i, (v, at))| {
                Vary::parse(v).map_err(|e| in_config(e, format!("optimize.vary[{}]", i + 1), *at))
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        let vary = args
            .vary
            .iter()
            .map(|s| Vary::parse(s))
            .collect::<Result<Vec<_>, _>>()?;
        // The older range form, once every spec reads: a hint, not an error.
        for h in args.vary.iter().filter_map(|s| Vary::hint(s)) {
            eprintln!("hint: {h}");
        }
        vary
    };
    if vary.is_empty() {
        return Err(arg(
            "--vary",
            "nothing to vary: give --vary KEY=LO:HI or KEY=A,B,..., or `vary` in the config's [optimize]".into(),
        ).into());
    }
    if objective.needs_stability() && base.stability.is_none() {
        return Err(arg(
            "--objective",
            format!(
                "required-adhesion needs contacts, and {} has no [surface] or legs[i].contact (allowed here: peak-torque, peak-hip-torque, peak-knee-torque, rms-torque, energy-per-metre, cycle-time)",
                escape(&base.source)
            ),
        ).into());
    }
    // An entry of the config's `vary` is named by its key and line there.
    let vary_context = |k: usize, e: tripod_study::Error| match section.vary.get(k) {
        Some((_, at)) if args.vary.is_empty() => {
            in_config(e, format!("optimize.vary[{}]", k + 1), *at)
        }
        _ => e,
    };
    check_keys(&doc, &vary, vary_context)?;

    // The problem: ranges in order, then choices.
    let (problem, starts) = tripod_study::optimize::problem(&doc, &vary, vary_context)?;
    if problem.combinations() > MAX_CHOICE_COMBINATIONS {
        let e = arg(
            "--vary",
            format!(
                "the choices make {} combinations, each searched on its own (allowed: up to {MAX_CHOICE_COMBINATIONS})",
                problem.combinations()
            ),
        );
        return Err(match section.vary.first() {
            Some((_, at)) if args.vary.is_empty() => in_config(e, "optimize.vary".into(), *at),
            _ => e,
        }
        .into());
    }
    // Fail on an unusable output folder before the work.
    let folder = RunFolder::open(&args.out, &FILES)?;

    let total = budget * problem.combinations();
    let target = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(total as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("optimize {bar:40} {pos}/{len} evaluations, {msg}, ETA {eta}")
    {
        bar.set_style(style);
    }
    let search = Search {
        doc: &doc,
        vary: &vary,
        objective: &objective,
        seed,
        budget,
        bounds: if args.vary.is_empty() {
            "optimize.vary"
        } else {
            "--vary"
        },
        files: &FILES,
    };
    let found = tripod_study::optimize::search(
        &search,
        &problem,
        &starts,
        &|| crate::output::signalled().is_some(),
        |p| {
            bar.set_position(p.evaluations.min(total) as u64);
            if let Some(b) = p.best {
                bar.set_message(format!("best {b:.6e}"));
            }
        },
    );
    bar.finish_and_clear();
    if let Some(signal) = crate::output::signalled() {
        return Err(AppError::Files(tripod_files::Error::Interrupted { signal }));
    }
    let Optimised {
        report,
        text,
        after: mut cfg_after,
        before,
    } = found?;
    // The optimised config is named by the file it is written to.
    cfg_after.source = args.out.join(FILES[0]).display().to_string();

    (|| {
        let dir = folder.staging();
        crate::output::write_atomic(&dir.join(FILES[0]), text.as_bytes())?;
        let body = json(&report)?;
        crate::output::write_atomic(&dir.join(FILES[1]), body.as_bytes())?;
        write_pictures(dir, base, before.as_ref().ok(), &cfg_after, &report)
    })()
    .map_err(|e| folder.unstage(e))?;
    folder.commit()?;

    match args.format {
        Format::Json => json(&report),
        Format::Text => Ok(render(&report, &args.out, started.elapsed().as_secs_f64())),
    }
}

/// A run of `cfg` for its Figure 3 (one cycle, at most 20000 samples).
fn run_of(cfg: &tripod_config::RobotConfig) -> Result<Option<tripod_record::Run>, AppError> {
    let rate = (20_000.0 / cfg.gait.cycle_time).clamp(1.0, 1000.0);
    let opts = crate::SimOptions {
        rate,
        cycles: 1,
        // Only the picture: a returned design has passed the stability
        // check already, and the base config's figure must not fail.
        allow_falls: true,
    };
    Ok(crate::recorded::simulate_into(cfg, &opts, None, true)?.1)
}

fn write_pictures(
    dir: &Path,
    base: &tripod_config::RobotConfig,
    before: Option<&Metrics>,
    after_cfg: &tripod_config::RobotConfig,
    report: &OptimizeJson,
) -> Result<(), AppError> {
    let plot = |e| AppError::Plot { cause: e };
    let mut images: Vec<(String, Vec<u8>, String)> = Vec::new();
    let runs = [
        (
            "figure3-before",
            "before (the config as given)",
            before.map(|_| base),
        ),
        (
            "figure3-after",
            "after (the optimised config)",
            Some(after_cfg),
        ),
    ];
    for (stem, title, cfg) in runs {
        let Some(cfg) = cfg else { continue };
        let Some(run) = run_of(cfg)? else { continue };
        let files = tripod_plot::compare::figure3_files(&run, stem, title).map_err(plot)?;
        for f in &files {
            crate::output::write_atomic(&dir.join(&f.name), &f.bytes)?;
        }
        images.push((
            format!("Figure 3, {title}"),
            files[0].bytes.clone(),
            format!("{stem}.png, {stem}.svg"),
        ));
    }
    let mut notes = vec![format!(
        "{}: minimise {} over {} (seed {}, {} evaluations, {} infeasible).",
        report.source,
        report.objective,
        report
            .variables
            .iter()
            .map(|v| format!("{} in [{}, {}]", v.key, num(v.lower), num(v.upper)))
            .chain(report.choices.iter().map(|c| format!(
                "{} in {{{}}}",
                c.key,
                c.options.join(", ")
            )))
            .collect::<Vec<_>>()
            .join(", "),
        report.seed,
        report.evaluations,
        report.infeasible
    )];
    for v in &report.variables {
        notes.push(format!(
            "{}: {} -> {}",
            v.key,
            v.before.map_or("(absent)".to_string(), num),
            num(v.after)
        ));
    }
    for c in &report.choices {
        notes.push(format!(
            "{}: {} -> {}",
            c.key,
            c.before.clone().unwrap_or_else(|| "(absent)".into()),
            c.after
        ));
    }
    if let Some(r) = &report.before_reason {
        notes.push(format!("The config as given fails a check: {r}"));
    }
    let cell = |x: Option<Real>| x.map_or("-".to_string(), |v| format!("{v:.6e}"));
    let page = tripod_plot::compare::Comparison {
        title: "tripod optimize: before and after".into(),
        notes,
        header: vec!["".into(), "before".into(), "after".into(), "change".into()],
        rows: report
            .rows
            .iter()
            .map(|r| {
                vec![
                    r.name.clone(),
                    cell(r.before),
                    cell(r.after),
                    match (r.before, r.after) {
                        (Some(b), Some(a)) if b != 0.0 => {
                            format!("{:+.1} %", 100.0 * (a / b - 1.0))
                        }
                        _ => String::new(),
                    },
                ]
            })
            .collect(),
        images: images
            .iter()
            .map(|(c, b, f)| (c.clone(), b.as_slice(), f.clone()))
            .collect(),
    };
    let html = tripod_plot::compare::comparison_html(&page);
    crate::output::write_atomic(&dir.join("report.html"), html.as_bytes())
}

fn render(r: &OptimizeJson, out: &Path, seconds: Real) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: minimised {} in {} evaluations ({} infeasible, seed {}) in {seconds:.1} s",
        escape(&r.source),
        r.objective,
        r.evaluations,
        r.infeasible,
        r.seed
    );
    for v in &r.variables {
        let _ = writeln!(
            s,
            "  {} = {} (was {}, bounds [{}, {}]){}",
            escape(&v.key),
            num(v.after),
            v.before.map_or("absent".to_string(), num),
            num(v.lower),
            num(v.upper),
            if v.after <= v.lower + 1e-6 * (v.upper - v.lower)
                || v.after >= v.upper - 1e-6 * (v.upper - v.lower)
            {
                " on its bound: the optimum may lie beyond"
            } else {
                ""
            }
        );
    }
    for c in &r.choices {
        let _ = writeln!(
            s,
            "  {} = {} (was {}, of {})",
            escape(&c.key),
            escape(&c.after),
            escape(c.before.as_deref().unwrap_or("absent")),
            escape(&c.options.join(", "))
        );
    }
    if let Some(why) = &r.before_reason {
        let _ = writeln!(s, "  the config as given fails a check: {}", escape(why));
    }
    if r.kept_original {
        let _ = writeln!(
            s,
            "  no design found scores better than the config as given: it is written unchanged"
        );
    }
    s.push_str(&render_rows(&r.rows, "infeasible"));
    let _ = writeln!(
        s,
        "wrote {} (optimized.toml runs with `tripod simulate` as it is; report.html compares)",
        escape(&out.display().to_string())
    );
    s
}
