//! The drawing toolkit of the still pictures: one [`Picture`] drawn with
//! plotters into a bitmap (PNG) and into SVG from the same code, and the
//! pieces every picture uses (colours, tick labels, decimation, legends,
//! the title strip, time panels, equal-scale charts, the robot's outline).

use crate::{Error, FONT_FAMILY as FONT, RobotConfig};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;
use tripod_kinematics::{LEGS, Vec2};
use tripod_record::Run;

/// Where one panel's plotting area lies in its picture (pixels) and the
/// time span it shows (s): what the report's cursor needs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub(crate) struct PanelMap {
    pub x0: i32,
    pub x1: i32,
    pub y0: i32,
    pub y1: i32,
    pub t0: f64,
    pub t1: f64,
}

/// A picture drawn both ways.
pub(crate) struct Rendered {
    pub png: Vec<u8>,
    pub svg: String,
    pub size: (u32, u32),
    pub panels: Vec<PanelMap>,
}

pub(crate) type DResult<T> = Result<T, String>;

pub(crate) fn e<T, E: std::fmt::Display>(r: Result<T, E>) -> DResult<T> {
    r.map_err(|e| e.to_string())
}

/// A picture: its size and how to draw it on any backend.
pub(crate) trait Picture {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>>;
}

/// Draws `p` once, as SVG, and rasterises that SVG into the PNG (resvg,
/// with the embedded DejaVu faces): the two files show the same drawing in
/// the same font.
pub(crate) fn render<P: Picture>(stem: &str, p: &P) -> Result<Rendered, Error> {
    let (w, h) = p.size();
    let err = |ext: &str, message: String| Error::Draw {
        file: PathBuf::from(format!("{stem}.{ext}")),
        message,
    };
    let mut svg = String::new();
    let panels = {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        let r: DResult<Vec<PanelMap>> = (|| {
            e(root.fill(&WHITE))?;
            let panels = p.draw(&root)?;
            e(root.present())?;
            Ok(panels)
        })();
        r.map_err(|m| err("svg", m))?
    };
    // Name the face the text was measured with, before the viewer's generic
    // fallback.
    let svg = svg.replace(
        r#"font-family="sans-serif""#,
        r#"font-family="DejaVu Sans, sans-serif""#,
    );
    let png = rasterise(&svg, w, h).map_err(|m| err("png", m))?;
    Ok(Rendered {
        png,
        svg,
        size: (w, h),
        panels,
    })
}

/// The font database of the rasteriser: the embedded DejaVu Sans faces,
/// also as the generic `sans-serif` family; no system font.
fn fonts() -> std::sync::Arc<resvg::usvg::fontdb::Database> {
    static DB: std::sync::OnceLock<std::sync::Arc<resvg::usvg::fontdb::Database>> =
        std::sync::OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        std::sync::Arc::new(db)
    })
    .clone()
}

/// SVG text to PNG bytes of `w x h` pixels.
pub(crate) fn rasterise(svg: &str, w: u32, h: u32) -> DResult<Vec<u8>> {
    let opts = resvg::usvg::Options {
        fontdb: fonts(),
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    let tree = e(resvg::usvg::Tree::from_str(svg, &opts))?;
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(w, h).ok_or_else(|| format!("no {w} x {h} pixmap"))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    e(pixmap.encode_png())
}

// Colours: torque components (Figure 3), legs, joints, shading.
pub(crate) const COMPONENT_COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(214, 39, 40),
    RGBColor(0, 0, 0),
];
/// One colour per leg, leg 1 first.
pub(crate) const LEG_COLOURS: [RGBColor; LEGS] = [
    RGBColor(27, 158, 119),
    RGBColor(217, 95, 2),
    RGBColor(117, 112, 179),
];
pub(crate) const JOINT_COLOURS: [RGBColor; 2] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40)];
pub(crate) const SWING_FILL: RGBColor = RGBColor(255, 236, 190);
/// The samples where the robot falls (stability picture).
pub(crate) const FALL_FILL: RGBColor = RGBColor(245, 190, 190);
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(242, 242, 242);
pub(crate) const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
pub(crate) const GREY: RGBColor = RGBColor(150, 150, 150);
pub(crate) const DARK: RGBColor = RGBColor(60, 60, 60);

/// The tick labels of one axis: plotters' own tick values for the axis
/// range and label count, written with as many decimals as the tick step
/// needs (steps are 1, 2 or 5 times a power of ten, so `-floor(log10 step)`
/// decimals tell neighbouring ticks apart however narrow the range), no
/// trailing zeros. `scale` multiplies the value before it is written (1e3:
/// metres labelled in mm).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ticks {
    /// The label count asked of plotters (`x_labels`/`y_labels`).
    pub n: usize,
    scale: f64,
    /// The tick step in label units; 0 when there is one tick or none.
    step: f64,
    dec: usize,
}

impl Ticks {
    pub(crate) fn new(range: (f64, f64), n: usize, scale: f64) -> Self {
        use plotters::coord::ranged1d::Ranged;
        let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
        let step = if lo.is_finite() && hi.is_finite() {
            let pts = plotters::coord::types::RangedCoordf64::from(lo..hi).key_points(n);
            pts.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(f64::INFINITY, f64::min)
        } else {
            f64::INFINITY
        };
        let step = if step.is_finite() {
            step * scale.abs()
        } else {
            0.0
        };
        // The step is 1, 2 or 5 x 10^k up to rounding: nudge before the floor.
        let dec = if step > 0.0 {
            (-(step.log10() + 1e-9).floor()).clamp(0.0, 15.0) as usize
        } else {
            3
        };
        Ticks {
            n,
            scale,
            step,
            dec,
        }
    }

    /// The label of tick value `v` (axis units).
    pub(crate) fn label(&self, v: f64) -> String {
        let v = v * self.scale;
        if v.abs() < 1e-6 * self.step || v.abs() < 1e-300 {
            return "0".into();
        }
        // One tick (no step): three significant digits.
        let dec = if self.step > 0.0 {
            self.dec
        } else {
            (2 - v.abs().log10().floor() as i32).clamp(0, 8) as usize
        };
        let s = format!("{v:.dec$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" { "0".into() } else { s }
    }
}

/// Keeps, per bucket of time, the first, lowest, highest and last samples in
/// time order: the curve's envelope survives, the point count drops to a
/// few per pixel column.
pub(crate) fn decimate(t: &[f64], y: &[f64], buckets: usize, scale: f64) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 4 * buckets.max(1) {
        return (0..n).map(|k| (t[k], y[k] * scale)).collect();
    }
    let (t0, t1) = (t[0], t[n - 1]);
    let span = (t1 - t0).max(f64::MIN_POSITIVE);
    let mut out = Vec::with_capacity(4 * buckets);
    let mut k = 0;
    while k < n {
        let b = (((t[k] - t0) / span) * buckets as f64).floor() as usize;
        let start = k;
        let (mut lo, mut hi) = (k, k);
        while k < n && ((((t[k] - t0) / span) * buckets as f64).floor() as usize) == b {
            if y[k] < y[lo] {
                lo = k;
            }
            if y[k] > y[hi] {
                hi = k;
            }
            k += 1;
        }
        let mut idx = [start, lo, hi, k - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out.push((t[i], y[i] * scale));
                last = i;
            }
        }
    }
    out
}

/// The range of all values, padded by 6 % (a flat line gets a band around it).
pub(crate) fn padded_range<'a>(values: impl IntoIterator<Item = &'a f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        0.06 * span
    } else if hi.abs().max(lo.abs()) > 0.0 {
        0.5 * hi.abs().max(lo.abs())
    } else {
        // All zero (a quantity without data, drawn as its zero line):
        // unit ticks rather than a range of 1e-9.
        1.0
    };
    (lo - pad, hi + pad)
}

/// A legend entry's swatch.
#[derive(Clone, Copy)]
pub(crate) enum Key {
    Line(RGBColor, u32),
    Fill(RGBColor),
    Dot(RGBColor),
}

/// A row of legend entries, centred in `area`.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[(Key, String)],
) -> DResult<()> {
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, 17).into_font())
        .pos(Pos::new(HPos::Left, VPos::Center))
        .color(&BLACK);
    let mut widths = Vec::with_capacity(items.len());
    for (_, s) in items {
        widths.push(e(area.estimate_text_size(s, &style))?.0 as i32);
    }
    let total: i32 = widths.iter().map(|w| 34 + 8 + w + 26).sum::<i32>() - 26;
    let mut x = ((w as i32 - total) / 2).max(4);
    let y = h as i32 / 2;
    for ((key, label), tw) in items.iter().zip(widths) {
        match *key {
            Key::Line(c, width) => e(area.draw(&PathElement::new(
                vec![(x, y), (x + 34, y)],
                c.stroke_width(width),
            )))?,
            Key::Fill(c) => {
                e(area.draw(&Rectangle::new([(x, y - 8), (x + 34, y + 8)], c.filled())))?;
                e(area.draw(&Rectangle::new(
                    [(x, y - 8), (x + 34, y + 8)],
                    GREY.stroke_width(1),
                )))?;
            }
            Key::Dot(c) => e(area.draw(&Circle::new((x + 17, y), 6, c.filled())))?,
        }
        e(area.draw(&Text::new(label.clone(), (x + 42, y), style.clone())))?;
        x += 34 + 8 + tw + 26;
    }
    Ok(())
}

/// Splits off a title strip at the top and a legend strip at the bottom.
/// Below the title, a line in smaller type names what made the run
/// (`made`: config, gait, model, reaction rule).
pub(crate) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    made: &str,
    legend_h: u32,
) -> DResult<(DrawingArea<DB, Shift>, DrawingArea<DB, Shift>)> {
    let body = e(root
        .margin(10, 0, 0, 0)
        .titled(title, (FONT, 26, FontStyle::Bold).into_font()))?;
    let body = e(body.titled(made, (FONT, 17).into_font().color(&DARK)))?;
    let (_, bh) = body.dim_in_pixel();
    let (main, leg) = body.split_vertically(bh.saturating_sub(legend_h));
    Ok((main, leg))
}

/// One time-series panel.
pub(crate) struct TimePanel<'a> {
    pub caption: String,
    pub y_desc: String,
    pub lines: Vec<(Vec<(f64, f64)>, ShapeStyle)>,
    pub shade: &'a [(f64, f64)],
    /// Intervals where the robot falls (the stability picture of an
    /// `--allow-falls` run), shaded over the swing shading.
    pub falls: &'a [(f64, f64)],
    pub marks: &'a [f64],
    pub t: (f64, f64),
}

/// What one panel of a grid of time panels draws: its caption, y-axis
/// description and lines, and the leg whose swings it shades.
pub(crate) struct PanelLines {
    pub caption: String,
    pub y_desc: String,
    pub lines: Vec<(Vec<(f64, f64)>, ShapeStyle)>,
    pub leg: usize,
}

/// What every panel of a grid of time panels shades and marks: the swings
/// of each leg, the falls and the stage changes.
pub(crate) struct Shading<'a> {
    pub shade: &'a [Vec<(f64, f64)>; LEGS],
    pub falls: &'a [(f64, f64)],
    pub marks: &'a [f64],
}

/// The time panels of `main` split evenly into `grid` (rows, columns), in
/// reading order, panel `k` drawn from `panel(k)` over the times `t` with
/// its leg's `shade`, the `falls` and the stage `marks`.
pub(crate) fn time_panels<DB: DrawingBackend>(
    main: &DrawingArea<DB, Shift>,
    grid: (usize, usize),
    shading: &Shading<'_>,
    t: (f64, f64),
    mut panel: impl FnMut(usize) -> PanelLines,
) -> DResult<Vec<PanelMap>> {
    let mut maps = Vec::new();
    for (k, area) in main.split_evenly(grid).iter().enumerate() {
        let PanelLines {
            caption,
            y_desc,
            lines,
            leg,
        } = panel(k);
        maps.push(time_panel(
            area,
            &TimePanel {
                caption,
                y_desc,
                lines,
                shade: &shading.shade[leg],
                falls: shading.falls,
                marks: shading.marks,
                t,
            },
        )?);
    }
    Ok(maps)
}

/// The first and last of the run's times, s.
pub(crate) fn time_span(t: &[f64]) -> (f64, f64) {
    (t[0], t[t.len() - 1])
}

pub(crate) fn time_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &TimePanel<'_>,
) -> DResult<PanelMap> {
    let area = e(area.titled(&p.caption, (FONT, 18, FontStyle::Bold).into_font()))?;
    let (lo, hi) = padded_range(
        p.lines
            .iter()
            .flat_map(|(pts, _)| pts.iter().map(|(_, y)| y)),
    );
    let mut chart = panel_chart(&area, p.t, (lo, hi))?;
    let (xt, yt) = (Ticks::new(p.t, 13, 1.0), Ticks::new((lo, hi), 7, 1.0));
    e(chart.draw_series(
        p.shade
            .iter()
            .map(|&(a, b)| Rectangle::new([(a, lo), (b, hi)], SWING_FILL.filled())),
    ))?;
    e(chart.draw_series(
        p.falls
            .iter()
            .map(|&(a, b)| Rectangle::new([(a, lo), (b, hi)], FALL_FILL.filled())),
    ))?;
    draw_mesh(&mut chart, "time (s)", &p.y_desc, &xt, &yt)?;
    for &m in p.marks {
        e(chart.draw_series(LineSeries::new(
            [(m, lo), (m, hi)],
            GRID_BOLD.stroke_width(1),
        )))?;
    }
    if lo < 0.0 && hi > 0.0 {
        e(chart.draw_series(LineSeries::new(
            [(p.t.0, 0.0), (p.t.1, 0.0)],
            GREY.stroke_width(1),
        )))?;
    }
    for (pts, style) in &p.lines {
        e(chart.draw_series(LineSeries::new(pts.iter().copied(), *style)))?;
    }
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Ok(PanelMap {
        x0: xr.start,
        x1: xr.end,
        y0: yr.start,
        y1: yr.end,
        t0: p.t.0,
        t1: p.t.1,
    })
}

/// The chart of one panel (a time panel, a torque-speed panel) over the box
/// `x` x `y`, with its margins and label areas.
pub(crate) fn panel_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
) -> DResult<Chart2d<'a, DB>> {
    e(ChartBuilder::on(area)
        .margin_left(8)
        .margin_right(18)
        .margin_bottom(4)
        .x_label_area_size(40)
        .y_label_area_size(78)
        .build_cartesian_2d(x.0..x.1, y.0..y.1))
}

/// Swing intervals of the legs, s.
pub(crate) fn shades(run: &Run) -> [Vec<(f64, f64)>; LEGS] {
    std::array::from_fn(|l| run.swing_intervals(l))
}

// ---------------------------------------------------------------- equal-scale charts

/// Widens the smaller of the two ranges so that one metre spans as many
/// pixels along x as along y in a plotting area of `w x h` pixels.
pub(crate) fn equalise(w: u32, h: u32, x: (f64, f64), y: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let (sx, sy) = (x.1 - x.0, y.1 - y.0);
    let (w, h) = (w.max(1) as f64, h.max(1) as f64);
    if sx / w > sy / h {
        let half = 0.5 * sx * h / w;
        let c = 0.5 * (y.0 + y.1);
        (x, (c - half, c + half))
    } else {
        let half = 0.5 * sy * w / h;
        let c = 0.5 * (x.0 + x.1);
        ((c - half, c + half), y)
    }
}

pub(crate) type Chart2d<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// An equal-scale chart over the box `x` x `y` (m), axes in mm labels.
pub(crate) fn equal_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
) -> DResult<Chart2d<'a, DB>> {
    let build = |x: (f64, f64), y: (f64, f64)| {
        ChartBuilder::on(area)
            .margin_left(8)
            .margin_right(18)
            .margin_top(6)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
    };
    let (w, h) = e(build(x, y))?.plotting_area().dim_in_pixel();
    let (x, y) = equalise(w, h, x, y);
    let mut chart = e(build(x, y))?;
    // plotters' default label count, 11, kept.
    let (xt, yt) = (Ticks::new(x, 11, 1e3), Ticks::new(y, 11, 1e3));
    draw_mesh(&mut chart, x_desc, y_desc, &xt, &yt)?;
    Ok(chart)
}

/// The mesh of every x-y chart: both axes described and labelled from
/// `xt` and `yt`, light and bold grid lines.
pub(crate) fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    x_desc: &str,
    y_desc: &str,
    xt: &Ticks,
    yt: &Ticks,
) -> DResult<()> {
    e(chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(GRID_LIGHT.stroke_width(1))
        .bold_line_style(GRID_BOLD.stroke_width(1))
        .max_light_lines(1)
        .x_labels(xt.n)
        .y_labels(yt.n)
        .x_label_formatter(&|v| xt.label(*v))
        .y_label_formatter(&|v| yt.label(*v))
        .draw())
}

pub(crate) fn bbox<'a>(
    pts: impl IntoIterator<Item = &'a (f64, f64)>,
    pad: f64,
) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return ((-0.1, 0.1), (-0.1, 0.1));
    }
    ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad))
}

/// The robot's outline at one sample: trunk corners and per leg hip, knee,
/// foot, world frame (or body frame with `world = false`), m.
pub(crate) struct Outline {
    pub trunk: [(f64, f64); LEGS],
    pub legs: [[(f64, f64); 3]; LEGS],
}

pub(crate) fn outline(run: &Run, cfg: &RobotConfig, row: usize, world: bool) -> Outline {
    let sample = &run.samples[row];
    let (bx, by) = if world {
        (sample.body.x, sample.body.y)
    } else {
        (0.0, 0.0)
    };
    // In the world the trunk is turned by its heading (issue 12).
    let (sn, cs) = if world {
        sample.heading.sin_cos()
    } else {
        (0.0, 1.0)
    };
    let p = |v: Vec2| (bx + cs * v.x - sn * v.y, by + sn * v.x + cs * v.y);
    let corners = cfg.robot.trunk_corners();
    let mut legs = [[(0.0, 0.0); 3]; LEGS];
    for (i, leg) in cfg.robot.legs().iter().enumerate() {
        let q = sample.legs[i].q;
        legs[i] = [p(leg.hip()), p(leg.knee(q)), p(leg.foot(q))];
    }
    Outline {
        trunk: corners.map(p),
        legs,
    }
}

pub(crate) fn draw_outline<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    o: &Outline,
    colour: RGBColor,
    width: u32,
) -> DResult<()> {
    let mut ring = o.trunk.to_vec();
    ring.push(o.trunk[0]);
    e(chart.draw_series(std::iter::once(Polygon::new(
        o.trunk.to_vec(),
        colour.mix(0.12).filled(),
    ))))?;
    e(chart.draw_series(LineSeries::new(ring, colour.stroke_width(width))))?;
    for leg in &o.legs {
        e(chart.draw_series(LineSeries::new(
            leg.to_vec(),
            colour.stroke_width(width + 1),
        )))?;
        e(chart.draw_series(
            leg.iter()
                .map(|&p| Circle::new(p, 3 + width as i32 / 2, colour.filled())),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::Ranged;
    use proptest::prelude::*;

    /// The labels plotters draws on an axis over `range` with `n` labels.
    fn labels(range: (f64, f64), n: usize, scale: f64) -> Vec<String> {
        let t = Ticks::new(range, n, scale);
        plotters::coord::types::RangedCoordf64::from(range.0..range.1)
            .key_points(n)
            .into_iter()
            .map(|v| t.label(v))
            .collect()
    }

    // What broke: foot 3's slip-margin panel of the stability picture (a
    // margin that varies by a few mN around 5.94 N) labelled every tick
    // "5.94".
    #[test]
    fn a_narrow_range_labels_every_tick_differently() {
        let got = labels(padded_range(&[5.9372, 5.9441]), 7, 1.0);
        assert_eq!(got, ["5.938", "5.94", "5.942", "5.944"]);
    }

    #[test]
    fn wide_ranges_keep_short_labels() {
        assert_eq!(
            labels((-0.3, 6.3), 13, 1.0),
            [
                "0", "0.5", "1", "1.5", "2", "2.5", "3", "3.5", "4", "4.5", "5", "5.5", "6"
            ]
        );
        assert_eq!(
            labels((-0.05, 0.2), 11, 1e3),
            ["-50", "0", "50", "100", "150", "200"]
        );
        assert_eq!(
            labels((-1234.0, 5678.0), 7, 1.0),
            ["-1000", "0", "1000", "2000", "3000", "4000", "5000"]
        );
    }

    proptest! {
        // Neighbouring labels differ and each reads back within half a
        // step of its tick, for centres and spans over many decades.
        #[test]
        fn labels_differ_and_read_back(
            centre in -1e4f64..1e4,
            rel in -9.0f64..3.0,
            n in 2usize..15,
            scale in prop::sample::select(vec![1.0, 1e3]),
        ) {
            let span = 10f64.powf(rel) * centre.abs().max(1e-3);
            let range = (centre - span / 2.0, centre + span / 2.0);
            let pts = plotters::coord::types::RangedCoordf64::from(range.0..range.1).key_points(n);
            let got = labels(range, n, scale);
            for w in got.windows(2) {
                prop_assert_ne!(&w[0], &w[1]);
            }
            if pts.len() > 1 {
                let step = (pts[1] - pts[0]) * scale;
                for (v, s) in pts.iter().zip(&got) {
                    let back: f64 = s.parse().unwrap();
                    prop_assert!((back - v * scale).abs() <= 0.5 * step * (1.0 + 1e-9), "{s} for {v}");
                }
            }
        }
    }
}
