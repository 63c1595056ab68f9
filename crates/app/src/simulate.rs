//! `tripod simulate` and `tripod report`: run the control tick over the
//! motion, stream the time series, summarise.

use crate::AppError;
use crate::output::AtomicFile;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::time::Instant;
use tripod_config::RobotConfig;
use tripod_gait::{Gait, GaitMode, GaitSample, Phase};
use tripod_geometry::Real;
use tripod_sim::{Controller, Stats, Tick, TickData};

/// What to simulate and where to write it.
#[derive(Debug, Clone)]
pub struct SimOptions {
    /// Output folder; `None`: write nothing (`tripod report`).
    pub out: Option<PathBuf>,
    /// Sample rate, Hz.
    pub rate: Real,
    /// Number of cycles.
    pub cycles: usize,
    /// With contacts configured: keep simulating where the robot falls
    /// (marking the samples) instead of ending with exit 4.
    pub allow_falls: bool,
}

/// What a run found.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The config's name.
    pub robot: String,
    /// The config's source.
    pub source: String,
    /// The gait mode.
    pub mode: &'static str,
    /// The torque model.
    pub model: &'static str,
    /// The foot-reaction rule.
    pub reactions: &'static str,
    /// Cycles run.
    pub cycles: usize,
    /// Sample rate, Hz.
    pub rate: Real,
    /// Samples taken.
    pub samples: usize,
    /// The CSV written, if any.
    pub csv: Option<PathBuf>,
    /// Statistics of the run (slide: this run's mode).
    pub stats: Stats,
    /// Per leg, the largest support-foot slide in `paper` mode at the same
    /// rate, m; `None` on a `[path]` that the `paper` mode cannot follow
    /// (anything but a straight line with a fixed heading).
    pub slide_paper: Option<[Real; 3]>,
    /// Wall time of the run, s.
    pub seconds: Real,
    /// The stability outputs over the run, with contacts configured.
    pub stability: Option<crate::onwall::RunStability>,
    /// Warnings about the run's model (also printed on stderr).
    pub warnings: Vec<String>,
}

/// The fields every run's JSON document opens with (`tripod.simulate.v1`,
/// `tripod.report.v1`), flattened into it.
#[derive(Debug, Serialize)]
pub struct RunJson<'a> {
    /// `"tripod.<command>.v1"`.
    pub schema: &'static str,
    /// The config's name.
    pub robot: &'a str,
    /// The config's source.
    pub source: &'a str,
    /// Gait mode.
    pub mode: &'a str,
    /// Torque model.
    pub model: &'a str,
    /// Foot-reaction rule.
    pub foot_reactions: &'a str,
    /// Cycles run.
    pub cycles: usize,
    /// Sample rate, Hz.
    pub rate_hz: Real,
    /// Samples taken.
    pub samples: usize,
}

impl Summary {
    /// The run's header under `schema`.
    pub(crate) fn run_json(&self, schema: &'static str) -> RunJson<'_> {
        RunJson {
            schema,
            robot: &self.robot,
            source: &self.source,
            mode: self.mode,
            model: self.model,
            foot_reactions: self.reactions,
            cycles: self.cycles,
            rate_hz: self.rate,
            samples: self.samples,
        }
    }
}

/// `tripod simulate --format json` (schema `tripod.simulate.v1`, docs/cli.md).
#[derive(Debug, Serialize)]
pub struct SimulateJson<'a> {
    /// The run: schema, robot, source, mode, model, foot_reactions, cycles,
    /// rate_hz, samples.
    #[serde(flatten)]
    pub run: RunJson<'a>,
    /// The CSV written.
    pub csv: Option<String>,
    /// Per leg and joint, leg-major.
    pub joints: Vec<SimJointJson>,
    /// Per leg.
    pub slide_m: Vec<SlideJson>,
    /// Wall time of the run, s.
    pub run_time_s: Real,
    /// With contacts configured: the stability outputs' worst instants.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability: Option<&'a crate::onwall::RunStability>,
    /// Warnings about the run's model (absent when there is none).
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    pub warnings: &'a [String],
}

/// A value in swing and in support.
#[derive(Debug, Serialize)]
pub struct PhasePair {
    /// While the leg swings.
    pub swing: Real,
    /// While the leg supports.
    pub support: Real,
}

/// One joint of `tripod.simulate.v1`.
#[derive(Debug, Serialize)]
pub struct SimJointJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// Joint, 1 (hip, theta2) or 2 (knee, theta3).
    pub joint: usize,
    /// Largest |joint speed|, rad/s.
    pub peak_speed_rad_s: PhasePair,
    /// Largest |joint acceleration|, rad/s^2.
    pub peak_acc_rad_s2: PhasePair,
    /// Total joint torque, N m (JSON key `torque_Nm`).
    #[serde(rename = "torque_Nm")]
    pub torque_nm: TorqueSummaryJson,
}

/// Total torque of one joint over a run, N m.
#[derive(Debug, Serialize)]
pub struct TorqueSummaryJson {
    /// Smallest value.
    pub min: Real,
    /// Largest value.
    pub max: Real,
    /// Largest |value| while the leg swings.
    pub peak_swing: Real,
    /// Largest |value| while the leg supports.
    pub peak_support: Real,
}

/// One leg's support-foot slide, m.
#[derive(Debug, Serialize)]
pub struct SlideJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// Largest distance of the support foot from its contact point in this run's mode.
    pub this_mode: Real,
    /// The same in `paper` mode at the same rate (`null` on a `[path]` the
    /// `paper` mode cannot follow).
    pub paper_mode: Option<Real>,
}

impl Summary {
    /// The summary as `tripod.simulate.v1` JSON.
    pub fn json(&self) -> SimulateJson<'_> {
        let mut joints = Vec::with_capacity(6);
        for l in 0..3 {
            for j in 0..2 {
                let st = &self.stats.joints[l][j];
                joints.push(SimJointJson {
                    leg: l + 1,
                    joint: j + 1,
                    peak_speed_rad_s: PhasePair {
                        swing: st.peak_speed_phase[0],
                        support: st.peak_speed_phase[1],
                    },
                    peak_acc_rad_s2: PhasePair {
                        swing: st.peak_acc_phase[0],
                        support: st.peak_acc_phase[1],
                    },
                    torque_nm: TorqueSummaryJson {
                        min: st.total.min,
                        max: st.total.max,
                        peak_swing: st.total_swing.peak(),
                        peak_support: st.total_support.peak(),
                    },
                });
            }
        }
        SimulateJson {
            run: self.run_json("tripod.simulate.v1"),
            csv: self.csv.as_ref().map(|p| p.display().to_string()),
            joints,
            slide_m: (0..3)
                .map(|l| SlideJson {
                    leg: l + 1,
                    this_mode: self.stats.slide[l],
                    paper_mode: self.slide_paper.map(|p| p[l]),
                })
                .collect(),
            run_time_s: self.seconds,
            stability: self.stability.as_ref(),
            warnings: &self.warnings,
        }
    }

    /// The summary as text for the terminal (what `tripod simulate` prints).
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} gait, {} model, {} foot reactions, {} cycle(s) at {} Hz: {} samples",
            self.robot, self.mode, self.model, self.reactions, self.cycles, self.rate, self.samples
        );
        if let Some(csv) = &self.csv {
            let _ = writeln!(s, "wrote {}", csv.display());
        }
        let _ = writeln!(
            s,
            "peak joint speed (rad/s) and acceleration (rad/s^2), swing vs support:"
        );
        let _ = writeln!(
            s,
            "  leg joint   swing speed   swing acc  support speed  support acc"
        );
        for l in 0..3 {
            for j in 0..2 {
                let st = &self.stats.joints[l][j];
                let _ = writeln!(
                    s,
                    "  {:3} {:5} {:13.6} {:11.6} {:14.6} {:12.6}",
                    l + 1,
                    j + 1,
                    st.peak_speed_phase[0],
                    st.peak_acc_phase[0],
                    st.peak_speed_phase[1],
                    st.peak_acc_phase[1]
                );
            }
        }
        let _ = writeln!(
            s,
            "joint torque (N m): range over the run, peak |total| in swing vs support:"
        );
        let _ = writeln!(
            s,
            "  leg joint          min          max   swing peak support peak"
        );
        for l in 0..3 {
            for j in 0..2 {
                let st = &self.stats.joints[l][j];
                let _ = writeln!(
                    s,
                    "  {:3} {:5} {:12.5e} {:12.5e} {:12.5e} {:12.5e}",
                    l + 1,
                    j + 1,
                    st.total.min,
                    st.total.max,
                    st.total_swing.peak(),
                    st.total_support.peak()
                );
            }
        }
        let _ = writeln!(
            s,
            "support-foot slide (largest distance from its contact point, m):"
        );
        for l in 0..3 {
            if self.mode == "paper" {
                let _ = writeln!(s, "  leg {}: paper: {:.3e}", l + 1, self.stats.slide[l]);
            } else if let Some(paper) = self.slide_paper {
                let _ = writeln!(
                    s,
                    "  leg {}: {}: {:.3e}   paper mode would slide: {:.3e}",
                    l + 1,
                    self.mode,
                    self.stats.slide[l],
                    paper[l]
                );
            } else {
                let _ = writeln!(
                    s,
                    "  leg {}: {}: {:.3e}   (the paper mode cannot follow this path)",
                    l + 1,
                    self.mode,
                    self.stats.slide[l]
                );
            }
        }
        if let Some(st) = &self.stability {
            s.push_str(&crate::onwall::render(st));
        }
        let _ = writeln!(s, "run time: {:.3} s", self.seconds);
        s
    }
}

/// The warnings about a config's model, for simulate, check and report
/// (issue 11): the paper gait's support feet slide, and the foot reactions
/// are static forces on them.
pub(crate) fn warnings(cfg: &RobotConfig) -> Vec<String> {
    let mut w = Vec::new();
    if cfg.gait.mode == GaitMode::Paper
        && cfg.dynamics.reactions != tripod_dynamics::ReactionRule::None
    {
        w.push(format!(
            "gait mode paper with {} foot reactions: the support feet slide (docs/gait.md) but the reactions are those of feet at rest; a friction force cannot do positive work on a sliding foot (docs/stability.md section 12)",
            cfg.dynamics.reactions.name()
        ));
    }
    w
}

pub(crate) fn gait_err(cfg: &RobotConfig) -> impl Fn(tripod_gait::Error) -> AppError + '_ {
    move |cause| AppError::Gait {
        config: cfg.source.clone(),
        cause,
    }
}

pub(crate) fn sim_err(cfg: &RobotConfig) -> impl Fn(tripod_sim::Error) -> AppError + '_ {
    move |cause| match cause {
        // A gait failure inside the tick reads as one from the gait itself.
        tripod_sim::Error::Gait(cause) => AppError::Gait {
            config: cfg.source.clone(),
            cause,
        },
        cause => AppError::Sim {
            config: cfg.source.clone(),
            cause,
        },
    }
}

/// The column names of the CSV, with units: the format `tripod-record`
/// writes and reads, defined there once ([`tripod_record::columns`]).
pub fn columns() -> Vec<String> {
    tripod_record::columns()
}

fn slide_of(gait: &Gait, s: &GaitSample, i: usize) -> Result<Real, tripod_gait::Error> {
    if s.legs[i].phase == Phase::Support {
        Ok((s.legs[i].foot_world.xy() - gait.contact(i, s.t)?).norm())
    } else {
        Ok(0.0)
    }
}

/// The step of the whole-motion check: 1 ms, or the run's own step if finer,
/// but never more than [`MAX_SAMPLES`] poses, so that a check always ends.
pub(crate) fn check_step(duration: Real, rate: Real) -> Real {
    let dt = (1.0 / rate).min(1e-3);
    dt.max(duration / (MAX_SAMPLES - 1) as Real)
}

/// Runs of at least this many samples show a progress bar (on a terminal).
pub const PROGRESS_SAMPLES: usize = 200_000;

/// Checks the run options.
pub(crate) fn check_options(rate: Real, cycles: usize) -> Result<(), AppError> {
    if !(rate.is_finite() && (1.0..=100_000.0).contains(&rate)) {
        return Err(AppError::Argument {
            arg: "--rate",
            message: format!(
                "{} Hz is out of range (allowed: 1 to 100000 Hz)",
                crate::output::num(rate)
            ),
        });
    }
    if !(1..=10_000).contains(&cycles) {
        return Err(AppError::Argument {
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
pub(crate) fn count(n: Real) -> String {
    if n < 1e15 {
        format!("{n:.0}")
    } else {
        format!("{n:.3e}")
    }
}

/// Checks that a run of `cfg` at `rate` Hz over `cycles` cycles stays within
/// [`MAX_SAMPLES`], before anything is planned.
pub(crate) fn check_size(cfg: &RobotConfig, rate: Real, cycles: usize) -> Result<(), AppError> {
    let n = (cfg.gait.cycle_time * cycles as Real * rate).ceil() + 1.0;
    if n.is_finite() && n <= MAX_SAMPLES as Real {
        return Ok(());
    }
    Err(AppError::Argument {
        arg: "--rate, --cycles",
        message: format!(
            "{} Hz over {cycles} cycle(s) of gait.cycle_time = {} s is {} samples (allowed: up to {MAX_SAMPLES} per run; lower --rate or --cycles)",
            crate::output::num(rate),
            crate::output::num(cfg.gait.cycle_time),
            count(n)
        ),
    })
}

/// The run folder's per-sample stability file (a config with contacts).
pub const STABILITY_JSONL: &str = "stability.jsonl";

/// One sample's stability outputs as one JSON object (a line of
/// [`STABILITY_JSONL`]): the keys are the CSV's stability columns (a leg's
/// without its `legL_` prefix, under `legs`), `null` where the CSV has an
/// empty field; `legs` is `null` at a falling sample.
fn stability_line(
    t: Real,
    stage: usize,
    support: [bool; 3],
    st: &tripod_record::StabilitySample,
) -> serde_json::Value {
    let legs = st.legs.map(|legs| {
        serde_json::Value::Array(
            legs.iter()
                .enumerate()
                .map(|(i, l)| {
                    let f = &l.foot;
                    serde_json::json!({
                        "leg": i + 1,
                        "support": support[i],
                        "normal_N": f.normal,
                        "tangential_N": f.tangential,
                        "tilt_Nm": f.tilt,
                        "twist_Nm": f.twist,
                        "holding_N": f.required_holding,
                        "slip_margin_N": f.slip_margin,
                        "tilt_margin_Nm": f.tilt_margin,
                        "hip_axial_N": l.bearing[0].axial,
                        "hip_bending_Nm": l.bearing[0].bending,
                        "knee_axial_N": l.bearing[1].axial,
                        "knee_bending_Nm": l.bearing[1].bending,
                    })
                })
                .collect(),
        )
    });
    serde_json::json!({
        "t_s": t,
        "stage": stage,
        "falls": st.falls,
        "safety_factor": st.safety_factor,
        "line_moment_Nm": st.line_moment,
        "legs": legs,
    })
}

/// Runs the simulation; with an output folder, streams `simulation.csv`
/// into it and then writes the run's manifest `run.toml` beside it.
///
/// Fails before writing anything on a bad rate or cycle count, a run larger
/// than [`MAX_SAMPLES`], or a gait that cannot be planned; a failure during
/// the run leaves any earlier `simulation.csv` as it was.
pub fn simulate(cfg: &RobotConfig, opts: &SimOptions) -> Result<Summary, AppError> {
    Ok(simulate_recorded(cfg, opts, false)?.0)
}

/// The config's text, for the run's manifest: the embedded config's, or
/// the file's as it is read again now.
fn config_text(cfg: &RobotConfig) -> Result<String, AppError> {
    if cfg.source == tripod_config::PAPER_ROBOT_NAME {
        return Ok(tripod_config::PAPER_ROBOT_TOML.to_string());
    }
    std::fs::read_to_string(&cfg.source).map_err(|source| {
        AppError::Config(tripod_config::Error::Io {
            file: cfg.source.clone(),
            source,
        })
    })
}

/// What made a run of `cfg` with `opts`, as its manifest records it.
fn settings(
    cfg: &RobotConfig,
    opts: &SimOptions,
    samples: usize,
    config: String,
) -> tripod_record::Settings {
    tripod_record::Settings {
        tripod_version: env!("CARGO_PKG_VERSION").to_string(),
        robot: cfg.name.clone(),
        config_source: cfg.source.clone(),
        mode: cfg.gait.mode,
        model: cfg.dynamics.model,
        foot_reactions: cfg.dynamics.reactions,
        rate_hz: opts.rate,
        cycles: opts.cycles,
        samples,
        config,
    }
}

/// [`simulate`], and with `keep` (and no more than
/// [`crate::pictures::MAX_PLOT_SAMPLES`] samples) the whole run in memory
/// for the pictures.
pub(crate) fn simulate_recorded(
    cfg: &RobotConfig,
    opts: &SimOptions,
    keep: bool,
) -> Result<(Summary, Option<tripod_record::Run>), AppError> {
    let started = Instant::now();
    check_options(opts.rate, opts.cycles)?;
    check_size(cfg, opts.rate, opts.cycles)?;
    let ctrl = Controller::new(
        &cfg.robot,
        &cfg.gait,
        &cfg.start,
        &cfg.dynamics,
        opts.cycles,
    )
    .map_err(sim_err(cfg))?;
    let mut paper_params = cfg.gait.clone();
    paper_params.mode = GaitMode::Paper;
    // The paper mode follows only a straight line with a fixed heading.
    let paper = match Gait::new(&cfg.robot, &paper_params, &cfg.start, opts.cycles) {
        Ok(g) => Some(g),
        Err(tripod_gait::Error::Path(_)) if cfg.gait.path.is_some() => None,
        Err(e) => return Err(gait_err(cfg)(e)),
    };
    let n = ctrl.tick_count(opts.rate).map_err(sim_err(cfg))?;
    // Every pose of the motion is checked at 1 kHz (or the run's rate if
    // finer), whatever the output rate, before anything is written: a joint
    // limit crossed between two samples of a coarse run is still found.
    ctrl.gait()
        .check(check_step(ctrl.gait().duration(), opts.rate))
        .map_err(gait_err(cfg))?;

    // Read before the run: a config file that is gone fails before writing.
    let text = match &opts.out {
        Some(_) => Some(config_text(cfg)?),
        None => None,
    };
    let mut file = match &opts.out {
        Some(dir) => Some(AtomicFile::create(&dir.join(tripod_record::CSV_FILE))?),
        None => None,
    };
    let path = opts.out.as_ref().map(|d| d.join(tripod_record::CSV_FILE));
    let csv_err = |cause: std::io::Error| AppError::Output {
        path: path.clone().unwrap_or_default(),
        cause,
    };
    let onwall = crate::onwall::OnWall::new(cfg.stability, ctrl.dynamics());
    let mut run_stab = cfg.stability.as_ref().map(crate::onwall::RunStability::new);
    let mut csv = match file.as_mut() {
        // A trunk that turns adds the heading column, a config with
        // contacts the stability group; a straight climb without contacts
        // keeps its CSV as it was (docs/plots.md "simulation.csv").
        Some(f) if ctrl.gait().turns() || onwall.is_some() => Some(
            tripod_record::CsvWriter::with_groups(
                f.writer(),
                ctrl.gait().turns(),
                onwall.is_some(),
            )
            .map_err(csv_err)?,
        ),
        Some(f) => Some(tripod_record::CsvWriter::new(f.writer()).map_err(csv_err)?),
        None => None,
    };
    // With contacts, the stability outputs of every sample as JSON Lines
    // beside the CSV (docs/cli.md "stability.jsonl"), written and committed
    // like the CSV.
    let mut jsonl = match (&opts.out, &onwall) {
        (Some(dir), Some(_)) => Some(AtomicFile::create(&dir.join(STABILITY_JSONL))?),
        _ => None,
    };
    let jsonl_path = opts.out.as_ref().map(|d| d.join(STABILITY_JSONL));
    let jsonl_err = |cause: std::io::Error| AppError::Output {
        path: jsonl_path.clone().unwrap_or_default(),
        cause,
    };
    let keep = keep && n <= crate::pictures::MAX_PLOT_SAMPLES;
    let mut samples = Vec::with_capacity(if keep { n } else { 0 });

    let mut stats = Stats::default();
    let mut slide_paper = [0.0; 3];
    let mut data = TickData::new();
    let mut tick = Tick::default();
    let mut sp = GaitSample::default();
    // A progress bar for runs long enough to need one, on a terminal only.
    let bar = if n >= PROGRESS_SAMPLES && std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(Some(n as u64), ProgressDrawTarget::stderr());
        if let Ok(style) =
            ProgressStyle::with_template("simulate {bar:40} {pos}/{len} samples, ETA {eta}")
        {
            bar.set_style(style);
        }
        Some(bar)
    } else {
        None
    };
    for k in 0..n {
        let t = ctrl.tick_time(k, opts.rate);
        tripod_sim::tick(&ctrl, &mut data, t, &mut tick).map_err(sim_err(cfg))?;
        stats.add(&tick);
        let mut slides = [0.0; 3];
        for (i, sl) in slides.iter_mut().enumerate() {
            *sl = slide_of(ctrl.gait(), &tick.gait, i).map_err(gait_err(cfg))?;
            stats.add_slide(i, *sl);
        }
        if let Some(paper) = paper.as_ref().filter(|_| cfg.gait.mode != GaitMode::Paper) {
            paper.sample(t, &mut sp).map_err(gait_err(cfg))?;
            for (i, sl) in slide_paper.iter_mut().enumerate() {
                *sl = Real::max(*sl, slide_of(paper, &sp, i).map_err(gait_err(cfg))?);
            }
        }
        let mut stability = None;
        if let (Some(ow), Some(rs)) = (&onwall, run_stab.as_mut()) {
            let started = Instant::now();
            let stab_err = |line: String| AppError::Stability {
                config: cfg.source.clone(),
                line,
            };
            let (st, fall) = ow
                .sample(&tick)
                .map_err(|e| stab_err(format!("t = {t:.3} s: {e}")))?;
            if let Some(f) = fall {
                let line = format!("t = {t:.3} s, stage {}: {f}", tick.gait.stage.min(2) + 1);
                if !opts.allow_falls {
                    return Err(stab_err(line));
                }
                rs.first_fall.get_or_insert(line);
            }
            let support = std::array::from_fn(|i| tick.gait.legs[i].phase == Phase::Support);
            rs.add(t, support, &st);
            rs.solve_time_s += started.elapsed().as_secs_f64();
            stability = Some(st);
        }
        if let (Some(f), Some(st)) = (jsonl.as_mut(), &stability) {
            let support: [bool; 3] =
                std::array::from_fn(|i| tick.gait.legs[i].phase == Phase::Support);
            let line = stability_line(t, tick.gait.stage.min(2) + 1, support, st);
            std::io::Write::write_fmt(f.writer(), format_args!("{line}\n")).map_err(jsonl_err)?;
        }
        if csv.is_some() || keep {
            let mut sample = tripod_record::Sample::from_tick(&tick, slides);
            sample.stability = stability;
            if let Some(w) = csv.as_mut() {
                w.write(&sample).map_err(csv_err)?;
            }
            if keep {
                samples.push(sample);
            }
        }
        if let Some(bar) = &bar
            && k % 4096 == 0
        {
            bar.set_position(k as u64);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if cfg.gait.mode == GaitMode::Paper {
        slide_paper = stats.slide;
    }
    let slide_paper = paper.is_some().then_some(slide_paper);
    csv.map(|w| w.finish()).transpose().map_err(csv_err)?;
    if let Some(f) = file.take() {
        f.commit()?;
    }
    if let Some(f) = jsonl.take() {
        f.commit()?;
    }
    let settings = settings(cfg, opts, n, text.unwrap_or_default());
    if let Some(dir) = &opts.out {
        crate::output::write_atomic(
            &dir.join(tripod_record::MANIFEST_FILE),
            settings.to_toml().as_bytes(),
        )?;
    }
    let run = if keep {
        let source = path
            .as_ref()
            .map_or("the run".to_string(), |p| p.display().to_string());
        // Two samples or more in increasing time, as the tick count gives.
        Some(
            tripod_record::Run::new(settings, samples, &source).map_err(|cause| {
                AppError::Plot {
                    cause: tripod_plot::Error::Record(cause),
                }
            })?,
        )
    } else {
        None
    };
    if let (Some(rs), Some(st)) = (run_stab.as_mut(), cfg.stability.as_ref()) {
        rs.finish(st);
    }
    let summary = Summary {
        stability: run_stab,
        warnings: warnings(cfg),
        robot: cfg.name.clone(),
        source: cfg.source.clone(),
        mode: cfg.gait.mode.name(),
        model: cfg.dynamics.model.name(),
        reactions: cfg.dynamics.reactions.name(),
        cycles: opts.cycles,
        rate: opts.rate,
        samples: n,
        csv: path,
        stats,
        slide_paper,
        seconds: started.elapsed().as_secs_f64(),
    };
    Ok((summary, run))
}
