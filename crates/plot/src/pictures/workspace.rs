//! Each leg's reachable workspace on both IK branches, with its foot path.

use crate::draw::*;
use crate::{Error, FONT_FAMILY as FONT, Made, RobotConfig};
use plotters::coord::Shift;
use plotters::prelude::*;
use tripod_kinematics::{Branch, LEGS};
use tripod_record::Run;

struct WorkspacePic<'a> {
    run: &'a Run,
    made: &'a Made,
    cfg: &'a RobotConfig,
    /// Per leg: the branch used, and the rectangles of cells reachable on it
    /// and on the other branch only, body frame, m.
    regions: [(Branch, Rects, Rects); LEGS],
}

/// Axis-aligned rectangles, corner pairs, m.
type Rects = Vec<[(f64, f64); 2]>;

/// Merges each grid row's runs of cells of one kind (1 or 2) into rectangles.
fn runs(xs: &[f64], ys: &[f64], kind: impl Fn(usize) -> u8) -> (Rects, Rects) {
    let (nx, ny) = (xs.len(), ys.len());
    let dx = if nx > 1 { xs[1] - xs[0] } else { 0.0 };
    let dy = if ny > 1 { ys[1] - ys[0] } else { 0.0 };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (iy, &y) in ys.iter().enumerate() {
        let mut ix = 0;
        while ix < nx {
            let k = kind(iy * nx + ix);
            let start = ix;
            while ix < nx && kind(iy * nx + ix) == k {
                ix += 1;
            }
            let r = [
                (xs[start] - dx / 2.0, y - dy / 2.0),
                (xs[ix - 1] + dx / 2.0, y + dy / 2.0),
            ];
            match k {
                1 => a.push(r),
                2 => b.push(r),
                _ => {}
            }
        }
    }
    (a, b)
}

impl Picture for WorkspacePic<'_> {
    fn size(&self) -> (u32, u32) {
        (1800, 760)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let s = self.run;
        let (main, leg) = frame(
            root,
            "Reachable workspace of each leg and the planned foot path, body frame (the trunk does not turn)",
            &self.made.line,
            44,
        )?;
        let o = outline(s, self.cfg, 0, false);
        let own = RGBColor(190, 225, 205);
        let other = RGBColor(225, 225, 225);
        for (i, area) in main.split_evenly((1, LEGS)).iter().enumerate() {
            let (branch, ref mine, ref theirs) = self.regions[i];
            let area = e(area.titled(
                &format!(
                    "Leg {}: foot path in its {} branch's workspace",
                    i + 1,
                    branch.name()
                ),
                (FONT, 18, FontStyle::Bold).into_font(),
            ))?;
            let px = s.column(|x| x.legs[i].foot_body.x);
            let py = s.column(|x| x.legs[i].foot_body.y);
            let sw: Vec<bool> = s.samples.iter().map(|x| x.legs[i].swing).collect();
            let corners: Vec<(f64, f64)> = mine
                .iter()
                .chain(theirs.iter())
                .flat_map(|r| [r[0], r[1]])
                .chain(o.trunk.iter().copied())
                .collect();
            let (x, y) = bbox(corners.iter(), 0.006);
            let mut chart = equal_chart(&area, x, y, "x, body frame (mm)", "y, body frame (mm)")?;
            e(chart.draw_series(theirs.iter().map(|r| Rectangle::new(*r, other.filled()))))?;
            e(chart.draw_series(mine.iter().map(|r| Rectangle::new(*r, own.filled()))))?;
            // The trunk and the hips; the leg at the start.
            let mut ring = o.trunk.to_vec();
            ring.push(o.trunk[0]);
            e(chart.draw_series(std::iter::once(Polygon::new(
                o.trunk.to_vec(),
                RGBColor(250, 250, 250).filled(),
            ))))?;
            e(chart.draw_series(LineSeries::new(ring, BLACK.stroke_width(2))))?;
            for (k, l) in o.legs.iter().enumerate() {
                let c = if k == i { DARK } else { GREY };
                e(chart.draw_series(LineSeries::new(l.to_vec(), c.stroke_width(2))))?;
                e(chart.draw_series(l.iter().map(|&p| Circle::new(p, 3, c.filled()))))?;
            }
            // The foot path: support in a thin line, swing thick.
            let step = (s.len() / 3000).max(1);
            let mut seg: Vec<(f64, f64)> = Vec::new();
            let mut seg_swing = sw[0];
            let flush =
                |chart: &mut Chart2d<'_, DB>, seg: &[(f64, f64)], swing: bool| -> DResult<()> {
                    if seg.len() > 1 {
                        let style = if swing {
                            LEG_COLOURS[i].stroke_width(4)
                        } else {
                            DARK.stroke_width(2)
                        };
                        e(chart.draw_series(LineSeries::new(seg.iter().copied(), style)))?;
                    }
                    Ok(())
                };
            for k in (0..s.len())
                .step_by(step)
                .chain(std::iter::once(s.len() - 1))
            {
                if sw[k] != seg_swing {
                    seg.push((px[k], py[k]));
                    flush(&mut chart, &seg, seg_swing)?;
                    seg.clear();
                    seg_swing = sw[k];
                }
                seg.push((px[k], py[k]));
            }
            flush(&mut chart, &seg, seg_swing)?;
            e(chart.draw_series(std::iter::once(Circle::new(
                (px[0], py[0]),
                6,
                LEG_COLOURS[i].filled(),
            ))))?;
        }
        legend(
            &leg,
            &[
                (Key::Fill(own), "reachable on the branch used".into()),
                (
                    Key::Fill(other),
                    "reachable on the other branch only".into(),
                ),
                (
                    Key::Line(LEG_COLOURS[0], 4),
                    "foot path while swinging".into(),
                ),
                (
                    Key::Line(DARK, 2),
                    "while supporting (the body moves)".into(),
                ),
                (Key::Line(BLACK, 2), "trunk; legs at the start".into()),
            ],
        )?;
        Ok(Vec::new())
    }
}

/// Each leg's workspace (both branches) with its planned foot path.
pub(crate) fn workspace(
    run: &Run,
    cfg: &RobotConfig,
    made: &Made,
    grid: usize,
) -> Result<Rendered, Error> {
    let grid = grid.clamp(8, 600);
    let mut regions = Vec::with_capacity(LEGS);
    for i in 0..LEGS {
        let q = run.samples[0].legs[i].q;
        let branch = Branch::of(q);
        let other = if branch == Branch::Positive {
            Branch::Negative
        } else {
            Branch::Positive
        };
        let a = cfg.robot.reachable_region(i, branch, grid);
        let b = cfg.robot.reachable_region(i, other, grid);
        let (mine, theirs) = runs(&a.xs, &a.ys, |k| {
            if a.reachable[k] {
                1
            } else if b.reachable[k] {
                2
            } else {
                0
            }
        });
        regions.push((branch, mine, theirs));
    }
    let regions: [_; LEGS] = match regions.try_into() {
        Ok(r) => r,
        Err(_) => {
            return Err(Error::Draw {
                file: "workspace.png".into(),
                message: "three legs expected".into(),
            });
        }
    };
    // Legend swatch for the swing path is leg 1's colour; each panel uses its own leg's.
    render(
        "workspace",
        &WorkspacePic {
            run,
            made,
            cfg,
            regions,
        },
    )
}
