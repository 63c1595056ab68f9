//! The paths of the body and the feet on the wall.

use crate::draw::*;
use crate::{Error, Made, RobotConfig};
use plotters::coord::Shift;
use plotters::prelude::*;
use tripod_kinematics::LEGS;
use tripod_record::{Run, Sample};

struct Paths<'a> {
    run: &'a Run,
    cfg: &'a RobotConfig,
    made: &'a Made,
}

impl Picture for Paths<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let run = self.run;
        let (main, leg) = frame(
            root,
            "Paths on the wall: the body (CG) and every foot, world frame, equal scales",
            &self.made.line,
            44,
        )?;
        let n = run.len();
        let start = outline(run, self.cfg, 0, true);
        let end = outline(run, self.cfg, n - 1, true);
        let t = run.times();
        let xy = |x: &dyn Fn(&Sample) -> f64, y: &dyn Fn(&Sample) -> f64| -> Vec<(f64, f64)> {
            let (xs, ys) = (run.column(x), run.column(y));
            decimate(&t, &xs, 1500, 1.0)
                .into_iter()
                .zip(decimate(&t, &ys, 1500, 1.0))
                .map(|(a, b)| (a.1, b.1))
                .collect()
        };
        let body = xy(&|s| s.body.x, &|s| s.body.y);
        let feet: Vec<Vec<(f64, f64)>> = (0..LEGS)
            .map(|l| xy(&|s| s.legs[l].foot_world.x, &|s| s.legs[l].foot_world.y))
            .collect();
        let all = body
            .iter()
            .chain(feet.iter().flatten())
            .chain(start.trunk.iter())
            .chain(end.trunk.iter())
            .chain(start.legs.iter().flatten())
            .chain(end.legs.iter().flatten());
        let (x, y) = bbox(all, 0.015);
        let mut chart = equal_chart(
            &main,
            x,
            y,
            "x on the wall (mm)",
            "y on the wall (mm), up: against gravity",
        )?;
        // On a [path] (issue 12): the trunk's outline and a heading mark (the
        // body's +y axis, 15 mm) at every cycle's start, and every foothold.
        let on_path = self.cfg.gait.path.is_some();
        let mut footholds = Vec::new();
        if on_path {
            let cycle = self.cfg.gait.cycle_time;
            let t0 = run.t0();
            let mut next = t0;
            for (r, s) in run.samples.iter().enumerate() {
                if s.t + 1e-9 >= next || r == n - 1 {
                    let o = outline(run, self.cfg, r, true);
                    let mut ring = o.trunk.to_vec();
                    ring.push(o.trunk[0]);
                    e(chart.draw_series(LineSeries::new(ring, GREY.stroke_width(1))))?;
                    let (sn, cs) = s.heading.sin_cos();
                    let tip = (s.body.x - 0.015 * sn, s.body.y + 0.015 * cs);
                    e(chart.draw_series(LineSeries::new(
                        [(s.body.x, s.body.y), tip],
                        DARK.stroke_width(2),
                    )))?;
                    e(chart.draw_series(std::iter::once(Circle::new(tip, 3, DARK.filled()))))?;
                    next += cycle;
                }
                for l in 0..LEGS {
                    let landed = r == 0 || run.samples[r - 1].legs[l].swing;
                    if !s.legs[l].swing && landed {
                        footholds.push((l, (s.legs[l].foot_world.x, s.legs[l].foot_world.y)));
                    }
                }
            }
        }
        draw_outline(&mut chart, &start, RGBColor(170, 170, 170), 1)?;
        draw_outline(&mut chart, &end, DARK, 1)?;
        for (l, f) in &footholds {
            e(chart.draw_series(std::iter::once(Circle::new(
                *f,
                4,
                LEG_COLOURS[*l].stroke_width(2),
            ))))?;
        }
        for (l, f) in feet.iter().enumerate() {
            e(chart.draw_series(LineSeries::new(
                f.iter().copied(),
                LEG_COLOURS[l].stroke_width(3),
            )))?;
            e(chart.draw_series(std::iter::once(Circle::new(
                f[0],
                6,
                LEG_COLOURS[l].filled(),
            ))))?;
            e(chart.draw_series(std::iter::once(Cross::new(
                f[f.len() - 1],
                7,
                LEG_COLOURS[l].stroke_width(3),
            ))))?;
        }
        e(chart.draw_series(LineSeries::new(body.iter().copied(), BLACK.stroke_width(3))))?;
        e(chart.draw_series(std::iter::once(Circle::new(body[0], 6, BLACK.filled()))))?;
        e(chart.draw_series(std::iter::once(Cross::new(
            body[body.len() - 1],
            7,
            BLACK.stroke_width(3),
        ))))?;
        legend(
            &leg,
            &std::iter::once((Key::Line(BLACK, 3), "body (CG)".into()))
                .chain((1..=LEGS).map(|l| (Key::Line(LEG_COLOURS[l - 1], 3), format!("foot {l}"))))
                .chain([
                    (Key::Dot(GREY), "start (dot) / end (cross)".into()),
                    (
                        Key::Line(RGBColor(170, 170, 170), 2),
                        "robot at the start".into(),
                    ),
                    (Key::Line(DARK, 2), "at the end".into()),
                ])
                .chain(on_path.then(|| (Key::Line(GREY, 1), "rings: footholds".into())))
                .collect::<Vec<_>>(),
        )?;
        Ok(Vec::new())
    }
}

/// The paths of the body and the feet on the wall.
pub(crate) fn paths(run: &Run, cfg: &RobotConfig, made: &Made) -> Result<Rendered, Error> {
    render("paths", &Paths { run, cfg, made })
}
