//! Does it stay on the wall (issue 11): per foot, the holding force it needs
//! against the one it has, and its slip and tilt margins over the run, the
//! swing phases shaded. Drawn only for a run with the stability outputs.

use crate::draw::*;
use crate::{Error, Made};
use plotters::coord::Shift;
use plotters::prelude::*;
use tripod_config::RobotConfig;
use tripod_kinematics::LEGS;
use tripod_record::{LegStability, Run};

struct Stability<'a> {
    run: &'a Run,
    made: &'a Made,
    holding: [f64; LEGS],
    shade: [Vec<(f64, f64)>; LEGS],
    falls: Vec<(f64, f64)>,
    marks: Vec<f64>,
}

/// The stretches of samples where the robot falls, each widened by half a
/// sample step either side so that a single sample shows.
fn fall_intervals(run: &Run) -> Vec<(f64, f64)> {
    let t = run.times();
    let half = if t.len() > 1 {
        0.5 * (t[1] - t[0])
    } else {
        0.0
    };
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut last_fell = false;
    for s in &run.samples {
        let falls = s.stability.as_ref().is_some_and(|st| st.falls);
        match (falls, last_fell, out.last_mut()) {
            (true, true, Some(iv)) => iv.1 = s.t + half,
            (true, _, _) => out.push((s.t - half, s.t + half)),
            _ => {}
        }
        last_fell = falls;
    }
    out
}

type Of = fn(&LegStability) -> Option<f64>;

/// The curves of one quantity of leg `l` while its foot supports: one
/// polyline per stretch of samples that have the value (none in swing, at a
/// falling sample or without the limit).
fn segments(run: &Run, l: usize, of: Of) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let (mut t, mut y) = (Vec::new(), Vec::new());
    let mut flush = |t: &mut Vec<f64>, y: &mut Vec<f64>| {
        if !t.is_empty() {
            out.push(decimate(t, y, 480, 1.0));
            t.clear();
            y.clear();
        }
    };
    for s in &run.samples {
        let v = s
            .stability
            .as_ref()
            .and_then(|st| st.legs.as_ref())
            .and_then(|legs| of(&legs[l]))
            .filter(|_| !s.legs[l].swing);
        match v {
            Some(v) => {
                t.push(s.t);
                y.push(v);
            }
            None => flush(&mut t, &mut y),
        }
    }
    flush(&mut t, &mut y);
    out
}

const NEED: RGBColor = RGBColor(214, 39, 40);
const PULL: RGBColor = RGBColor(31, 119, 180);
const HAVE: RGBColor = RGBColor(60, 60, 60);

impl Picture for Stability<'_> {
    fn size(&self) -> (u32, u32) {
        (1600, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let run = self.run;
        let (main, leg) = frame(
            root,
            "Does it stay on the wall? Holding force and margins per foot",
            &self.made.line,
            44,
        )?;
        let span = time_span(&run.times());
        let shading = Shading {
            shade: &self.shade,
            falls: &self.falls,
            marks: &self.marks,
        };
        let maps = time_panels(&main, (3, LEGS), &shading, span, |k| {
            let (r, l) = (k / LEGS, k % LEGS);
            let mut lines = Vec::new();
            let (caption, y_desc) = match r {
                0 => {
                    for p in segments(run, l, |s| Some(s.foot.required_holding)) {
                        lines.push((p, NEED.stroke_width(2)));
                    }
                    for p in segments(run, l, |s| Some(-s.foot.normal)) {
                        lines.push((p, PULL.stroke_width(2)));
                    }
                    if self.holding[l].is_finite() {
                        lines.push((
                            vec![(span.0, self.holding[l]), (span.1, self.holding[l])],
                            HAVE.stroke_width(2),
                        ));
                    }
                    ("holding force", "force (N)")
                }
                1 => {
                    for p in segments(run, l, |s| s.foot.slip_margin) {
                        lines.push((p, NEED.stroke_width(2)));
                    }
                    ("slip margin", "μ N - |f_t| (N)")
                }
                _ => {
                    for p in segments(run, l, |s| s.foot.tilt_margin) {
                        lines.push((p, NEED.stroke_width(2)));
                    }
                    ("tilt margin", "ρ N - |m_t| (N m)")
                }
            };
            // A quantity the foot does not have (no limit): a zero line.
            if lines.iter().all(|(p, _)| p.is_empty()) {
                lines = vec![(vec![(span.0, 0.0), (span.1, 0.0)], GREY.stroke_width(1))];
            }
            lines.retain(|(p, _)| !p.is_empty());
            PanelLines {
                caption: format!("Foot {}: {caption}", l + 1),
                y_desc: y_desc.into(),
                lines,
                leg: l,
            }
        })?;
        let mut keys = vec![
            (
                Key::Line(NEED, 3),
                "needed (holding force at S) / margin".to_string(),
            ),
            (Key::Line(PULL, 3), "pull on the foot, -f_z".into()),
            (Key::Line(HAVE, 3), "holding force it has".into()),
            (Key::Fill(SWING_FILL), "the leg swings".into()),
        ];
        if !self.falls.is_empty() {
            keys.push((
                Key::Fill(FALL_FILL),
                "the robot falls (no admissible wrench)".into(),
            ));
        }
        legend(&leg, &keys)?;
        Ok(maps)
    }
}

/// The stability picture, when the run has the stability outputs (a config
/// with contacts); `None` otherwise.
pub(crate) fn stability(
    run: &Run,
    cfg: &RobotConfig,
    made: &Made,
) -> Result<Option<Rendered>, Error> {
    let Some(st) = &cfg.stability else {
        return Ok(None);
    };
    if run.samples.iter().all(|s| s.stability.is_none()) {
        return Ok(None);
    }
    render(
        "stability",
        &Stability {
            run,
            made,
            holding: std::array::from_fn(|i| st.contacts[i].holding()),
            shade: shades(run),
            falls: fall_intervals(run),
            marks: run.stage_changes(),
        },
    )
    .map(Some)
}
