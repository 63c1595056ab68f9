//! `tripod simulate`: sample the gait, write the time series, summarise.

use crate::AppError;
use crate::output::AtomicFile;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use tripod_config::RobotConfig;
use tripod_gait::{Gait, GaitMode, GaitSample, Phase};
use tripod_geometry::Real;

/// What to simulate and where to write it.
#[derive(Debug, Clone)]
pub struct SimOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Sample rate, Hz.
    pub rate: Real,
    /// Number of cycles.
    pub cycles: usize,
}

/// Peaks of one joint in one phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Peaks {
    /// Largest |speed|, rad/s.
    pub speed: Real,
    /// Largest |acceleration|, rad/s^2.
    pub acceleration: Real,
}

/// What a run found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The config's name.
    pub robot: String,
    /// The gait mode.
    pub mode: &'static str,
    /// Samples written.
    pub samples: usize,
    /// The CSV written.
    pub csv: PathBuf,
    /// `[leg][joint]` peaks during swing.
    pub swing: [[Peaks; 2]; 3],
    /// `[leg][joint]` peaks during support.
    pub support: [[Peaks; 2]; 3],
    /// Per leg, the largest distance of the support foot from its contact
    /// point in this run, m.
    pub slide: [Real; 3],
    /// The same in `paper` mode (sampled at the same rate), m.
    pub slide_paper: [Real; 3],
    /// Wall time of the run, s.
    pub seconds: Real,
}

impl Summary {
    /// The summary as text for the terminal.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} gait, {} samples -> {}",
            self.robot,
            self.mode,
            self.samples,
            self.csv.display()
        );
        let _ = writeln!(s, "peak joint speed (rad/s) and acceleration (rad/s^2):");
        let _ = writeln!(
            s,
            "  leg joint   swing speed   swing acc  support speed  support acc"
        );
        for l in 0..3 {
            for j in 0..2 {
                let (sw, su) = (self.swing[l][j], self.support[l][j]);
                let _ = writeln!(
                    s,
                    "  {:3} {:5} {:13.6} {:11.6} {:14.6} {:12.6}",
                    l + 1,
                    j + 1,
                    sw.speed,
                    sw.acceleration,
                    su.speed,
                    su.acceleration
                );
            }
        }
        let _ = writeln!(
            s,
            "support-foot slide (largest distance from its contact point, m):"
        );
        for l in 0..3 {
            let _ = writeln!(
                s,
                "  leg {}: {}: {:.3e}   paper: {:.3e}",
                l + 1,
                self.mode,
                self.slide[l],
                self.slide_paper[l]
            );
        }
        let _ = writeln!(s, "run time: {:.3} s", self.seconds);
        s
    }
}

/// The sample times: `k / rate` up to the end, and the end itself.
fn sample_count(duration: Real, rate: Real) -> usize {
    (duration * rate - 1e-9).ceil().max(0.0) as usize + 1
}

fn time_of(k: usize, rate: Real, duration: Real) -> Real {
    (k as Real / rate).min(duration)
}

fn gait_err(cfg: &RobotConfig) -> impl Fn(tripod_gait::Error) -> AppError + '_ {
    move |cause| AppError::Gait {
        config: cfg.source.clone(),
        cause,
    }
}

/// The column names of the CSV, with units.
pub fn columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "t_s",
        "cycle",
        "stage",
        "swing_leg",
        "body_x_m",
        "body_y_m",
        "body_z_m",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for l in 1..=3 {
        for name in [
            "phase",
            "q1_rad",
            "q2_rad",
            "qd1_rad_s",
            "qd2_rad_s",
            "qdd1_rad_s2",
            "qdd2_rad_s2",
            "foot_x_m",
            "foot_y_m",
            "foot_z_m",
            "foot_rel_x_m",
            "foot_rel_y_m",
            "slide_m",
        ] {
            c.push(format!("leg{l}_{name}"));
        }
    }
    c
}

fn slide_of(gait: &Gait, s: &GaitSample, i: usize) -> Result<Real, tripod_gait::Error> {
    if s.legs[i].phase == Phase::Support {
        Ok((s.legs[i].foot_world.xy() - gait.contact(i, s.t)?).norm())
    } else {
        Ok(0.0)
    }
}

/// Runs the simulation and writes `simulation.csv` in the output folder.
pub fn simulate(cfg: &RobotConfig, opts: &SimOptions) -> Result<Summary, AppError> {
    let started = Instant::now();
    if !(opts.rate.is_finite() && (1.0..=100_000.0).contains(&opts.rate)) {
        return Err(AppError::Argument {
            arg: "--rate",
            message: format!("{} Hz is out of range (allowed: 1 to 100000 Hz)", opts.rate),
        });
    }
    if !(1..=10_000).contains(&opts.cycles) {
        return Err(AppError::Argument {
            arg: "--cycles",
            message: format!("{} is out of range (allowed: 1 to 10000)", opts.cycles),
        });
    }
    let gait = Gait::new(&cfg.robot, &cfg.gait, &cfg.start, opts.cycles).map_err(gait_err(cfg))?;
    let mut paper_params = cfg.gait.clone();
    paper_params.mode = GaitMode::Paper;
    let paper =
        Gait::new(&cfg.robot, &paper_params, &cfg.start, opts.cycles).map_err(gait_err(cfg))?;
    let duration = gait.duration();
    let n = sample_count(duration, opts.rate);

    let path = opts.out.join("simulation.csv");
    let mut file = AtomicFile::create(&path)?;
    let mut csv = csv::Writer::from_writer(file.writer());
    let csv_err = |e: csv::Error| AppError::Output {
        path: path.clone(),
        cause: std::io::Error::other(e.to_string()),
    };
    csv.write_record(columns()).map_err(csv_err)?;

    let mut summary = Summary {
        robot: cfg.name.clone(),
        mode: cfg.gait.mode.name(),
        samples: n,
        csv: path.clone(),
        swing: Default::default(),
        support: Default::default(),
        slide: [0.0; 3],
        slide_paper: [0.0; 3],
        seconds: 0.0,
    };
    let mut s = GaitSample::default();
    let mut sp = GaitSample::default();
    let mut row: Vec<String> = Vec::with_capacity(64);
    for k in 0..n {
        let t = time_of(k, opts.rate, duration);
        gait.sample(t, &mut s).map_err(gait_err(cfg))?;
        gait.check_sample(&s).map_err(gait_err(cfg))?;
        paper.sample(t, &mut sp).map_err(gait_err(cfg))?;
        row.clear();
        row.push(format!("{t:.6}"));
        row.push((s.cycle + 1).to_string());
        row.push((s.stage + 1).to_string());
        row.push((s.swing_leg + 1).to_string());
        for v in [s.body.x, s.body.y, s.body.z] {
            row.push(format!("{v:.9}"));
        }
        for i in 0..3 {
            let st = &s.legs[i];
            let slide = slide_of(&gait, &s, i).map_err(gait_err(cfg))?;
            summary.slide[i] = summary.slide[i].max(slide);
            summary.slide_paper[i] =
                summary.slide_paper[i].max(slide_of(&paper, &sp, i).map_err(gait_err(cfg))?);
            let peaks = if st.phase == Phase::Swing {
                &mut summary.swing[i]
            } else {
                &mut summary.support[i]
            };
            for j in 0..2 {
                peaks[j].speed = peaks[j].speed.max(st.qd[j].abs());
                peaks[j].acceleration = peaks[j].acceleration.max(st.qdd[j].abs());
            }
            row.push(st.phase.name().to_string());
            for v in [st.q[0], st.q[1], st.qd[0], st.qd[1], st.qdd[0], st.qdd[1]] {
                row.push(format!("{v:.9e}"));
            }
            for v in [
                st.foot_world.x,
                st.foot_world.y,
                st.foot_world.z,
                st.foot_body.x,
                st.foot_body.y,
                slide,
            ] {
                row.push(format!("{v:.9e}"));
            }
        }
        csv.write_record(&row).map_err(csv_err)?;
    }
    csv.flush().map_err(|c| AppError::Output {
        path: path.clone(),
        cause: c,
    })?;
    drop(csv);
    file.commit()?;
    summary.seconds = started.elapsed().as_secs_f64();
    Ok(summary)
}
