//! Joint angles, speeds and accelerations per leg.

use crate::draw::*;
use crate::{Error, Made};
use plotters::coord::Shift;
use plotters::prelude::*;
use tripod_kinematics::LEGS;
use tripod_record::{LegSample, Run};

struct Joints<'a> {
    run: &'a Run,
    made: &'a Made,
    shade: [Vec<(f64, f64)>; LEGS],
    marks: Vec<f64>,
}

/// One row of panels: which quantity, its axis label, its caption word.
type Quantity = (fn(&LegSample) -> [f64; 2], &'static str, &'static str);

const ROWS: [Quantity; 3] = [
    (|l| l.q, "angle (rad)", "angles"),
    (|l| l.qd, "speed (rad/s)", "speeds"),
    (|l| l.qdd, "acceleration (rad/s²)", "accelerations"),
];

impl Picture for Joints<'_> {
    fn size(&self) -> (u32, u32) {
        (1600, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let run = self.run;
        let (main, leg) = frame(
            root,
            "Joint angles, speeds and accelerations",
            &self.made.line,
            44,
        )?;
        let t = run.times();
        let shading = Shading {
            shade: &self.shade,
            falls: &[],
            marks: &self.marks,
        };
        let maps = time_panels(&main, (3, LEGS), &shading, time_span(&t), |k| {
            let (r, l) = (k / LEGS, k % LEGS);
            let (of, y_desc, what) = ROWS[r];
            let mut lines = Vec::new();
            for j in 0..2 {
                let y = run.column(|s| of(&s.legs[l])[j]);
                lines.push((decimate(&t, &y, 480, 1.0), JOINT_COLOURS[j].stroke_width(2)));
            }
            PanelLines {
                caption: format!("Leg {}: joint {what}", l + 1),
                y_desc: y_desc.into(),
                lines,
                leg: l,
            }
        })?;
        legend(
            &leg,
            &[
                (Key::Line(JOINT_COLOURS[0], 3), "joint 1 (hip, θ2)".into()),
                (Key::Line(JOINT_COLOURS[1], 3), "joint 2 (knee, θ3)".into()),
                (Key::Fill(SWING_FILL), "the leg swings".into()),
            ],
        )?;
        Ok(maps)
    }
}

/// Joint angles, speeds and accelerations per leg.
pub(crate) fn joints(run: &Run, made: &Made) -> Result<Rendered, Error> {
    render(
        "joints",
        &Joints {
            run,
            made,
            shade: shades(run),
            marks: run.stage_changes(),
        },
    )
}
