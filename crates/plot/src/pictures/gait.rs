//! The gait diagram: which leg swings when, and the climb against time.

use crate::draw::*;
use crate::{Error, FONT_FAMILY as FONT, Made};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use tripod_kinematics::LEGS;
use tripod_record::Run;

struct GaitDiagram<'a> {
    run: &'a Run,
    made: &'a Made,
    shade: [Vec<(f64, f64)>; LEGS],
    marks: Vec<f64>,
}

impl Picture for GaitDiagram<'_> {
    fn size(&self) -> (u32, u32) {
        (1600, 800)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let run = self.run;
        let (main, leg) = frame(
            root,
            "Gait: which leg swings when, and how far each foot and the body have climbed",
            &self.made.line,
            44,
        )?;
        let (top, bottom) = main.split_vertically(330);
        let t = run.times();
        let (t0, t1) = time_span(&t);
        let top = e(top.titled(
            "Phases (bars: swing; thin line: support)",
            (FONT, 18, FontStyle::Bold).into_font(),
        ))?;
        let mut chart = e(ChartBuilder::on(&top)
            .margin_left(8)
            .margin_right(18)
            .x_label_area_size(40)
            .y_label_area_size(78)
            .build_cartesian_2d(t0..t1, 0.0..LEGS as f64 + 0.35))?;
        let xt = Ticks::new((t0, t1), 13, 1.0);
        e(chart
            .configure_mesh()
            .x_desc("time (s)")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .disable_y_mesh()
            .y_labels(0)
            .light_line_style(GRID_LIGHT.stroke_width(1))
            .bold_line_style(GRID_BOLD.stroke_width(1))
            .max_light_lines(1)
            .x_labels(xt.n)
            .x_label_formatter(&|v| xt.label(*v))
            .draw())?;
        for &m in &self.marks {
            e(chart.draw_series(LineSeries::new(
                [(m, 0.0), (m, LEGS as f64 + 0.35)],
                GREY.stroke_width(1),
            )))?;
        }
        let label = TextStyle::from((FONT, 17).into_font())
            .pos(Pos::new(HPos::Right, VPos::Center))
            .color(&BLACK);
        for (l, (colour, shade)) in LEG_COLOURS.iter().zip(&self.shade).enumerate() {
            // One bar per leg, leg 1 on top.
            let yc = LEGS as f64 - 0.5 - l as f64;
            e(chart.draw_series(LineSeries::new(
                [(t0, yc), (t1, yc)],
                colour.stroke_width(2),
            )))?;
            e(chart.draw_series(
                shade
                    .iter()
                    .map(|&(a, b)| Rectangle::new([(a, yc - 0.3), (b, yc + 0.3)], colour.filled())),
            ))?;
            let (px, py) = chart.backend_coord(&(t0, yc));
            e(root.draw(&Text::new(
                format!("leg {}", l + 1),
                (px - 10, py),
                label.clone(),
            )))?;
        }
        // Stage names above the bars.
        let mut edges = vec![t0];
        edges.extend(self.marks.iter().copied());
        edges.push(t1);
        let small = TextStyle::from((FONT, 15).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center))
            .color(&DARK);
        for w in edges.windows(2) {
            let k = run.index_at(0.5 * (w[0] + w[1]));
            let (px, py) = chart.backend_coord(&(0.5 * (w[0] + w[1]), LEGS as f64 + 0.17));
            let text = format!(
                "stage {}: leg {} swings",
                run.samples[k].stage + 1,
                run.samples[k].swing_leg + 1
            );
            e(root.draw(&Text::new(text, (px, py), small.clone())))?;
        }
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let mut maps = vec![PanelMap {
            x0: xr.start,
            x1: xr.end,
            y0: yr.start,
            y1: yr.end,
            t0,
            t1,
        }];

        let by = run.column(|s| s.body.y);
        let mut lines = vec![(decimate(&t, &by, 800, 1e3), BLACK.stroke_width(2))];
        for l in 1..=LEGS {
            let fy = run.column(|s| s.legs[l - 1].foot_world.y);
            let y0 = fy[0];
            let rel: Vec<f64> = fy.iter().map(|v| v - y0).collect();
            lines.push((
                decimate(&t, &rel, 800, 1e3),
                LEG_COLOURS[l - 1].stroke_width(2),
            ));
        }
        let by0 = by[0];
        lines[0].0.iter_mut().for_each(|p| p.1 -= by0 * 1e3);
        maps.push(time_panel(
            &bottom,
            &TimePanel {
                caption: "Progress along the wall from the start (y)".into(),
                y_desc: "climbed (mm)".into(),
                lines,
                shade: &[],
                falls: &[],
                marks: &self.marks,
                t: (t0, t1),
            },
        )?);
        let mut keys = vec![(Key::Line(BLACK, 3), "body (CG)".to_string())];
        keys.extend((1..=LEGS).map(|l| {
            (
                Key::Line(LEG_COLOURS[l - 1], 3),
                format!("leg {l} / foot {l}"),
            )
        }));
        legend(&leg, &keys)?;
        Ok(maps)
    }
}

/// The gait diagram and the climb of body and feet against time.
pub(crate) fn gait(run: &Run, made: &Made) -> Result<Rendered, Error> {
    render(
        "gait",
        &GaitDiagram {
            run,
            made,
            shade: shades(run),
            marks: run.stage_changes(),
        },
    )
}
