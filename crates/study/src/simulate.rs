//! The simulation study of `tripod simulate`, `tripod report` and `tripod
//! sweep`: the run loop with the statistics, the paper-mode slide
//! comparison, the stability outputs and the recorder as observers, and the
//! run's summary.

use crate::recorder::{Recorder, Sink};
use crate::run::slide_of;
use crate::{Contacts, Error, Frame, Observer, Study, gait_err};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use tripod_config::RobotConfig;
use tripod_gait::{Gait, GaitMode, GaitSample};
use tripod_geometry::{LEGS, Real};
use tripod_record::Sample;
use tripod_sim::Stats;

/// What to simulate.
#[derive(Debug, Clone)]
pub struct SimOptions {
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
    pub slide_paper: Option<[Real; LEGS]>,
    /// Wall time of the run, s.
    pub seconds: Real,
    /// The stability outputs over the run, with contacts configured.
    pub stability: Option<crate::RunStability>,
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
    pub fn run_json(&self, schema: &'static str) -> RunJson<'_> {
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
    pub stability: Option<&'a crate::RunStability>,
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
        for l in 0..LEGS {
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
            slide_m: (0..LEGS)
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
        for l in 0..LEGS {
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
        for l in 0..LEGS {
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
        for l in 0..LEGS {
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
pub fn warnings(cfg: &RobotConfig) -> Vec<String> {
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

/// The paper mode's support-foot slide at the run's sample times, beside a
/// run in another mode (an observer).
struct PaperSlide<'a> {
    cfg: &'a RobotConfig,
    gait: Gait,
    sample: GaitSample,
    slides: [Real; LEGS],
}

impl Observer for PaperSlide<'_> {
    fn observe(&mut self, f: &Frame<'_>) -> Result<(), Error> {
        self.gait
            .sample(f.time, &mut self.sample)
            .map_err(gait_err(self.cfg))?;
        for (i, sl) in self.slides.iter_mut().enumerate() {
            *sl = Real::max(
                *sl,
                slide_of(&self.gait, &self.sample, i).map_err(gait_err(self.cfg))?,
            );
        }
        Ok(())
    }
}

/// Where a simulation writes: the CSV, the stability outputs (JSON Lines),
/// how many samples to keep in memory, and the caller's observers (another
/// analysis of the same samples, a progress bar), which see every sample
/// last, in their order.
#[derive(Default)]
pub struct Sinks<'w> {
    /// `simulation.csv`.
    pub csv: Option<Sink<'w>>,
    /// `stability.jsonl` (written only with contacts).
    pub jsonl: Option<Sink<'w>>,
    /// Keep up to this many samples in memory (0: none).
    pub keep: usize,
    /// The caller's observers.
    pub observers: Vec<&'w mut dyn Observer>,
}

/// Plans the run of `cfg` with `opts` and checks it before anything is
/// written: the options' ranges, the run's size, the gait, and every pose
/// of the motion at [`crate::check_step`].
///
/// # Errors
/// A bad rate or cycle count, a run larger than [`crate::MAX_SAMPLES`],
/// a gait that cannot be planned or an infeasible pose.
pub fn plan<'a>(cfg: &'a RobotConfig, opts: &SimOptions) -> Result<Study<'a>, Error> {
    crate::check_options(opts.rate, opts.cycles)?;
    crate::check_size(cfg, opts.rate, opts.cycles)?;
    let study = Study::new(cfg, opts.cycles)?;
    study.check_motion(opts.rate)?;
    Ok(study)
}

/// Runs the planned simulation `study` with `opts` into `sinks`: the
/// statistics, the paper mode's slide beside it, the stability outputs
/// with contacts, the recorder; returns the summary and the samples kept.
///
/// # Errors
/// Those of [`Study::run`]: a tick that fails, a fall (without
/// `allow_falls`), a write that fails.
pub fn simulate(
    study: &Study<'_>,
    opts: &SimOptions,
    sinks: Sinks<'_>,
) -> Result<(Summary, Option<Vec<Sample>>), Error> {
    let started = Instant::now();
    let cfg = study.config();
    let mut paper_params = cfg.gait.clone();
    paper_params.mode = GaitMode::Paper;
    // The paper mode follows only a straight line with a fixed heading.
    let paper = match Gait::new(&cfg.robot, &paper_params, &cfg.start, opts.cycles) {
        Ok(g) => Some(g),
        Err(tripod_gait::Error::Path(_)) if cfg.gait.path.is_some() => None,
        Err(e) => return Err(gait_err(cfg)(e)),
    };
    let followed = paper.is_some();
    let mut paper = paper
        .filter(|_| cfg.gait.mode != GaitMode::Paper)
        .map(|gait| PaperSlide {
            cfg,
            gait,
            sample: GaitSample::default(),
            slides: [0.0; LEGS],
        });
    let csv = sinks.csv.as_ref().map(|s| s.path.clone());
    let jsonl = if cfg.stability.is_some() {
        sinks.jsonl
    } else {
        None
    };
    let mut recorder = Recorder::new(
        sinks.csv,
        jsonl,
        study.gait().turns(),
        cfg.stability.is_some(),
        sinks.keep,
    )?;
    let mut stats = Stats::default();
    let mut run_stab = cfg.stability.as_ref().map(crate::RunStability::new);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut stats];
    if let Some(p) = paper.as_mut() {
        observers.push(p);
    }
    if let Some(r) = run_stab.as_mut() {
        observers.push(r);
    }
    observers.push(&mut recorder);
    let mut extra = sinks.observers;
    for o in extra.iter_mut() {
        observers.push(&mut **o);
    }
    let contacts = if opts.allow_falls {
        Contacts::Mark
    } else {
        Contacts::Stop
    };
    let ran = study.run(opts.rate, contacts, &mut observers)?;
    drop(observers);
    let kept = recorder.finish()?;
    let slide_paper = match paper {
        Some(p) => Some(p.slides),
        None => followed.then_some(stats.slide),
    };
    if let (Some(rs), Some(st)) = (run_stab.as_mut(), cfg.stability.as_ref()) {
        rs.solve_time_s = ran.contact_seconds;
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
        samples: ran.samples,
        csv,
        stats,
        slide_paper,
        seconds: started.elapsed().as_secs_f64(),
    };
    Ok((summary, kept))
}

/// What made a run of `cfg` with `opts`, as its manifest records it.
pub fn settings(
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
