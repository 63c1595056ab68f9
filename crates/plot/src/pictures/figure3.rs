//! The paper's Figure 3 (torque parts per leg and joint) and its small
//! parts magnified.

use crate::draw::*;
use crate::{Error, Made};
use plotters::coord::Shift;
use plotters::prelude::*;
use tripod_kinematics::LEGS;
use tripod_record::{COMPONENTS, Run, TOTAL};

struct Figure3<'a> {
    run: &'a Run,
    made: &'a Made,
    shade: [Vec<(f64, f64)>; LEGS],
    marks: Vec<f64>,
    /// Which components (indices into COMPONENTS) to draw.
    parts: &'a [usize],
    title: &'a str,
    /// Unit label and the factor from N m.
    unit: (&'a str, f64),
}

/// One letter per panel (legs x joints).
const PANEL_LETTERS: [&str; 2 * LEGS] = ["a", "b", "c", "d", "e", "f"];

impl Picture for Figure3<'_> {
    fn size(&self) -> (u32, u32) {
        (1600, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let run = self.run;
        let (main, leg) = frame(root, self.title, &self.made.line, 44)?;
        let t = run.times();
        let shading = Shading {
            shade: &self.shade,
            falls: &[],
            marks: &self.marks,
        };
        let maps = time_panels(&main, (LEGS, 2), &shading, time_span(&t), |k| {
            let (l, j) = (k / 2, k % 2);
            let mut lines = Vec::new();
            for &c in self.parts {
                let y = run.column(|s| (COMPONENTS[c].of)(&s.legs[l].torque)[j]);
                let width = if c == TOTAL { 2 } else { 1 };
                lines.push((
                    decimate(&t, &y, 700, self.unit.1),
                    COMPONENT_COLOURS[c].stroke_width(width),
                ));
            }
            PanelLines {
                caption: format!("({}) Joint {} of Leg-{}", PANEL_LETTERS[k], j + 1, l + 1),
                y_desc: format!("torque ({})", self.unit.0),
                lines,
                leg: l,
            }
        })?;
        let mut items: Vec<(Key, String)> = self
            .parts
            .iter()
            .map(|&c| {
                (
                    Key::Line(COMPONENT_COLOURS[c], if c == TOTAL { 4 } else { 3 }),
                    COMPONENTS[c].label.to_string(),
                )
            })
            .collect();
        items.push((Key::Fill(SWING_FILL), "the leg swings".into()));
        legend(&leg, &items)?;
        Ok(maps)
    }
}

/// The paper's Figure 3: six panels (legs x joints) of torque components.
pub(crate) fn figure3(run: &Run, made: &Made) -> Result<Rendered, Error> {
    render(
        "figure3",
        &Figure3 {
            run,
            made,
            shade: shades(run),
            marks: run.stage_changes(),
            parts: &[0, 1, 2, 3, 4, 5],
            title: "Joint torque and its parts over the run (the paper's Figure 3)",
            unit: ("mN·m", 1e3),
        },
    )
}

/// Figure 3's small parts alone, magnified: inertial, Coriolis and
/// trunk-motion (`body`) torques, which the gravity and foot parts dwarf.
pub(crate) fn dynamic_parts(run: &Run, made: &Made) -> Result<Rendered, Error> {
    render(
        "figure3-dynamic",
        &Figure3 {
            run,
            made,
            shade: shades(run),
            marks: run.stage_changes(),
            parts: &[0, 1, 3],
            title: "The small parts of Figure 3, magnified: inertial (M), Coriolis (H) and trunk-motion (body) torques",
            unit: ("µN·m", 1e6),
        },
    )
}
