//! The robot climbing: poses subsampled from a run, drawn as an animated SVG
//! (SMIL) and as the report's inline drawing.

use crate::RobotConfig;
use std::fmt::Write as _;
use tripod_config::fmt::markup as esc;
use tripod_kinematics::{LEGS, Vec3};
use tripod_record::Run;

/// The scene's size, px.
pub(crate) const SCENE_W: f64 = 720.0;
pub(crate) const SCENE_H: f64 = 720.0;
const MARGIN_L: f64 = 64.0;
const MARGIN_R: f64 = 20.0;
const MARGIN_T: f64 = 44.0;
const MARGIN_B: f64 = 84.0;
/// The most frames an animation holds (a longer run is shown at a lower
/// frame rate).
pub(crate) const MAX_FRAMES: usize = 1500;
/// The progress bar's full width, px.
pub(crate) const BAR_W: f64 = SCENE_W - MARGIN_L - MARGIN_R;

/// Leg colours (as the still pictures') and the swing highlight.
pub(crate) const LEG_CSS: [&str; LEGS] = ["#1b9e77", "#d95f02", "#7570b3"];
const SWING_CSS: &str = "#e7298a";
/// The dash pattern of a swinging leg.
pub(crate) const SWING_DASH: &str = "10 6";

/// The robot at one instant, in scene pixels.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub(crate) struct Frame {
    /// Time, s.
    pub t: f64,
    /// The sample the frame shows (0-based row).
    pub row: usize,
    /// The stage (1-based) and the swinging leg (1-based).
    pub stage: u32,
    pub swing_leg: u32,
    /// The trunk's corners, `"x,y x,y x,y"`.
    pub trunk: String,
    /// Per leg, hip-knee-foot, `"x,y x,y x,y"`.
    pub legs: [String; LEGS],
    /// Per leg, the foot, px.
    pub feet: [[f64; 2]; LEGS],
    /// The CG, px.
    pub body: [f64; 2],
    /// Per leg, whether it swings.
    pub swing: [bool; LEGS],
    /// Per leg, joint angles, rad.
    pub q: [[f64; 2]; LEGS],
    /// Per leg, total joint torques, N m.
    pub tau: [[f64; 2]; LEGS],
}

/// Maps the wall (m) to scene pixels, equal scales, y up.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    x0: f64,
    y1: f64,
    scale: f64,
    /// The shown box, m.
    pub xr: (f64, f64),
    pub yr: (f64, f64),
}

impl View {
    fn new(x: (f64, f64), y: (f64, f64)) -> Self {
        let (w, h) = (SCENE_W - MARGIN_L - MARGIN_R, SCENE_H - MARGIN_T - MARGIN_B);
        let scale = (w / (x.1 - x.0).max(1e-9)).min(h / (y.1 - y.0).max(1e-9));
        let (cx, cy) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
        let (hw, hh) = (0.5 * w / scale, 0.5 * h / scale);
        Self {
            x0: cx - hw,
            y1: cy + hh,
            scale,
            xr: (cx - hw, cx + hw),
            yr: (cy - hh, cy + hh),
        }
    }

    pub(crate) fn px(&self, x: f64, y: f64) -> [f64; 2] {
        [
            MARGIN_L + (x - self.x0) * self.scale,
            MARGIN_T + (self.y1 - y) * self.scale,
        ]
    }
}

/// The poses of a run at `fps` frames per second, and the view that holds them.
pub(crate) struct Frames {
    pub fps: f64,
    pub t0: f64,
    pub duration: f64,
    pub frames: Vec<Frame>,
    pub view: View,
    /// Every foot's and (last) the body's path, decimated, px.
    pub traces: [Vec<[f64; 2]>; LEGS + 1],
    pub robot: String,
}

fn pts(p: &[[f64; 2]]) -> String {
    let mut s = String::new();
    for (k, q) in p.iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{:.1},{:.1}", q[0], q[1]);
    }
    s
}

impl Frames {
    pub(crate) fn new(run: &Run, cfg: &RobotConfig, fps: f64) -> Self {
        let t = run.times();
        let (t0, duration) = (run.t0(), run.duration());
        let fps = if fps.is_finite() && fps > 0.0 {
            fps.clamp(0.01, 200.0)
        } else {
            25.0
        };
        // Long runs are shown at fewer frames per second, to keep the files small.
        let fps = fps.min(MAX_FRAMES as f64 / duration.max(1e-9));
        let n = ((duration * fps) - 1e-9).ceil().max(0.0) as usize + 1;
        let corners = cfg.robot.trunk_corners();
        // World poses of the chosen rows.
        let rows: Vec<usize> = (0..n)
            .map(|k| {
                let tk = t0 + (k as f64 / fps).min(duration);
                let i = t.partition_point(|&x| x <= tk).saturating_sub(1);
                if i + 1 < t.len() && (t[i + 1] - tk).abs() < (tk - t[i]).abs() {
                    i + 1
                } else {
                    i
                }
            })
            .collect();
        let pose = |r: usize| {
            let s = &run.samples[r];
            let qs: [_; LEGS] = std::array::from_fn(|i| s.legs[i].q);
            (
                cfg.robot
                    .pose_turned(Vec3::new(s.body.x, s.body.y, s.body.z), s.heading, &qs),
                qs,
            )
        };
        // The box: every point of every frame, and the foot paths.
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut grow = |x: f64, y: f64| {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        };
        // The trunk's corners turned by the heading (issue 12), world frame.
        let corner = |r: usize, c: &tripod_kinematics::Vec2| {
            let (sn, cs) = run.samples[r].heading.sin_cos();
            (cs * c.x - sn * c.y, sn * c.x + cs * c.y)
        };
        for &r in &rows {
            let (p, _) = pose(r);
            for c in &corners {
                let (cx, cy) = corner(r, c);
                grow(p.body.x + cx, p.body.y + cy);
            }
            for i in 0..LEGS {
                for v in [p.hips[i], p.knees[i], p.feet[i]] {
                    grow(v.x, v.y);
                }
            }
        }
        let pad = 0.012;
        let view = View::new(
            (x0.min(0.0) - pad, x1.max(0.0) + pad),
            (y0.min(0.0) - pad, y1.max(0.0) + pad),
        );
        let frames = rows
            .iter()
            .enumerate()
            .map(|(k, &r)| {
                let (p, qs) = pose(r);
                let sample = &run.samples[r];
                let trunk: Vec<[f64; 2]> = corners
                    .iter()
                    .map(|c| {
                        let (cx, cy) = corner(r, c);
                        view.px(p.body.x + cx, p.body.y + cy)
                    })
                    .collect();
                let legs = std::array::from_fn(|i| {
                    pts(&[p.hips[i], p.knees[i], p.feet[i]].map(|v| view.px(v.x, v.y)))
                });
                Frame {
                    t: (k as f64 / fps).min(duration),
                    row: r,
                    stage: sample.stage as u32 + 1,
                    swing_leg: sample.swing_leg as u32 + 1,
                    trunk: pts(&trunk),
                    legs,
                    feet: std::array::from_fn(|i| view.px(p.feet[i].x, p.feet[i].y)),
                    body: view.px(p.body.x, p.body.y),
                    swing: std::array::from_fn(|i| sample.legs[i].swing),
                    q: qs,
                    tau: std::array::from_fn(|i| sample.legs[i].torque.total),
                }
            })
            .collect();
        let step = (t.len() / 600).max(1);
        let trace = |xy: &dyn Fn(&tripod_record::Sample) -> [f64; 2]| -> Vec<[f64; 2]> {
            (0..t.len())
                .step_by(step)
                .chain(std::iter::once(t.len() - 1))
                .map(|k| {
                    let [x, y] = xy(&run.samples[k]);
                    view.px(x, y)
                })
                .collect()
        };
        let mut traces: [Vec<[f64; 2]>; LEGS + 1] = Default::default();
        for l in 0..LEGS {
            traces[l] = trace(&|s| [s.legs[l].foot_world.x, s.legs[l].foot_world.y]);
        }
        traces[LEGS] = trace(&|s| [s.body.x, s.body.y]);
        Self {
            fps,
            t0,
            duration,
            frames,
            view,
            traces,
            robot: cfg.name.clone(),
        }
    }
}

fn nice_step(span: f64) -> f64 {
    let raw = span / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// The scene: the wall's axes and grid, the traces, and the robot at frame
/// 0; with `animate`, SMIL animations move it through every frame in the
/// run's duration; without, its elements carry ids for the report's script.
pub(crate) fn scene(f: &Frames, animate: bool) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {SCENE_W} {SCENE_H}" width="{SCENE_W}" height="{SCENE_H}" font-family="DejaVu Sans, Verdana, sans-serif"{}>"##,
        if animate { "" } else { r#" id="robot-svg""# }
    );
    let _ = write!(
        s,
        "<title>{} climbing, {:.2} s</title>",
        esc(&f.robot),
        f.duration
    );
    s.push_str(r##"<rect x="0" y="0" width="100%" height="100%" fill="#ffffff"/>"##);
    backdrop(&mut s, f);
    robot(&mut s, f, animate);
    overlay(&mut s, f, animate);
    s.push_str("</svg>");
    s
}

/// The wall: grid, axes in mm, gravity, and the traces of the feet and the body.
fn backdrop(s: &mut String, f: &Frames) {
    let v = &f.view;
    // Grid and the wall's axes, ticks in mm.
    let step = nice_step((v.xr.1 - v.xr.0).max(v.yr.1 - v.yr.0));
    s.push_str(r##"<g stroke="#eeeeee" stroke-width="1">"##);
    let mut gx = (v.xr.0 / step).ceil() * step;
    let mut labels = String::new();
    while gx <= v.xr.1 + 1e-12 {
        let [x, ya] = v.px(gx, v.yr.0);
        let [_, yb] = v.px(gx, v.yr.1);
        let _ = write!(
            s,
            r#"<line x1="{x:.1}" y1="{ya:.1}" x2="{x:.1}" y2="{yb:.1}"/>"#
        );
        let _ = write!(
            labels,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            ya + 16.0,
            (gx * 1e3).round()
        );
        gx += step;
    }
    let mut gy = (v.yr.0 / step).ceil() * step;
    while gy <= v.yr.1 + 1e-12 {
        let [xa, y] = v.px(v.xr.0, gy);
        let [xb, _] = v.px(v.xr.1, gy);
        let _ = write!(
            s,
            r#"<line x1="{xa:.1}" y1="{y:.1}" x2="{xb:.1}" y2="{y:.1}"/>"#
        );
        let _ = write!(
            labels,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            xa - 6.0,
            y + 4.0,
            (gy * 1e3).round()
        );
        gy += step;
    }
    s.push_str("</g>");
    let _ = write!(s, r##"<g font-size="12" fill="#555555">{labels}</g>"##);
    // The axes through the world origin.
    let [ox, oy] = v.px(0.0, 0.0);
    let [xe, _] = v.px(v.xr.1, 0.0);
    let [_, ye] = v.px(0.0, v.yr.1);
    let [xs, _] = v.px(v.xr.0, 0.0);
    let [_, ys] = v.px(0.0, v.yr.0);
    let _ = write!(
        s,
        r##"<g stroke="#888888" stroke-width="1.2"><line x1="{xs:.1}" y1="{oy:.1}" x2="{xe:.1}" y2="{oy:.1}"/><line x1="{ox:.1}" y1="{ys:.1}" x2="{ox:.1}" y2="{ye:.1}"/></g><g fill="#888888"><polygon points="{xe:.1},{oy:.1} {:.1},{:.1} {:.1},{:.1}"/><polygon points="{ox:.1},{ye:.1} {:.1},{:.1} {:.1},{:.1}"/></g>"##,
        xe - 9.0,
        oy - 4.0,
        xe - 9.0,
        oy + 4.0,
        ox - 4.0,
        ye + 9.0,
        ox + 4.0,
        ye + 9.0
    );
    let _ = write!(
        s,
        r##"<g font-size="14" fill="#444444"><text x="{:.1}" y="{:.1}" text-anchor="end">x (mm)</text><text x="{:.1}" y="{:.1}">y (mm)</text><text x="{:.1}" y="{:.1}" text-anchor="middle">wall frame: x, y in the wall, z out of it</text></g>"##,
        xe - 4.0,
        oy - 8.0,
        ox + 8.0,
        ye + 12.0,
        SCENE_W / 2.0,
        SCENE_H - 48.0
    );
    // Gravity.
    let (gx0, gy0) = (SCENE_W - MARGIN_R - 24.0, MARGIN_T + 10.0);
    let _ = write!(
        s,
        r##"<g stroke="#333333" stroke-width="2" fill="#333333"><line x1="{gx0}" y1="{gy0}" x2="{gx0}" y2="{:.1}"/><polygon points="{gx0},{:.1} {:.1},{:.1} {:.1},{:.1}"/></g><text x="{:.1}" y="{:.1}" font-size="14" text-anchor="end">g</text>"##,
        gy0 + 30.0,
        gy0 + 40.0,
        gx0 - 5.0,
        gy0 + 30.0,
        gx0 + 5.0,
        gy0 + 30.0,
        gx0 - 10.0,
        gy0 + 24.0
    );
    // Traces.
    for (i, tr) in f.traces.iter().enumerate() {
        let colour = if i < LEGS { LEG_CSS[i] } else { "#000000" };
        let _ = write!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-opacity="0.35" stroke-width="2"/>"#,
            pts(tr)
        );
    }
}

/// The robot at frame 0: trunk, legs (numbered), feet and CG; with
/// `animate`, SMIL animations through every frame.
fn robot(s: &mut String, f: &Frames, animate: bool) {
    let dur = format!("{:.3}s", f.duration.max(1e-3));
    // The robot.
    let f0 = &f.frames[0];
    let key_times = {
        let mut k = String::new();
        for (i, fr) in f.frames.iter().enumerate() {
            if i > 0 {
                k.push(';');
            }
            let _ = write!(
                k,
                "{:.5}",
                if f.duration > 0.0 {
                    (fr.t / f.duration).min(1.0)
                } else {
                    i as f64
                }
            );
        }
        k
    };
    let anim = |attr: &str, values: &mut dyn Iterator<Item = String>, discrete: bool| -> String {
        if !animate {
            return String::new();
        }
        let vals: Vec<String> = values.collect();
        format!(
            r#"<animate attributeName="{attr}" dur="{dur}" repeatCount="indefinite" calcMode="{}" keyTimes="{key_times}" values="{}"/>"#,
            if discrete { "discrete" } else { "linear" },
            vals.join(";")
        )
    };
    let id = |name: String| {
        if animate {
            String::new()
        } else {
            format!(r#" id="{name}""#)
        }
    };
    let _ = write!(
        s,
        r##"<polygon{} points="{}" fill="#cfd8e3" stroke="#2b3a4a" stroke-width="2.5">{}</polygon>"##,
        id("trunk".into()),
        f0.trunk,
        anim(
            "points",
            &mut f.frames.iter().map(|fr| fr.trunk.clone()),
            false
        )
    );
    for (i, leg_css) in LEG_CSS.iter().enumerate() {
        // Each leg keeps its colour; a swinging leg is dashed and thicker.
        let dash = |sw: bool| if sw { SWING_DASH } else { "none" }.to_string();
        let width = |sw: bool| if sw { "6" } else { "4" }.to_string();
        let _ = write!(
            s,
            r#"<polyline{} points="{}" fill="none" stroke="{leg_css}" stroke-dasharray="{}" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round">{}{}{}</polyline>"#,
            id(format!("leg{}", i + 1)),
            f0.legs[i],
            dash(f0.swing[i]),
            width(f0.swing[i]),
            anim(
                "points",
                &mut f.frames.iter().map(|fr| fr.legs[i].clone()),
                false
            ),
            anim(
                "stroke-dasharray",
                &mut f.frames.iter().map(|fr| dash(fr.swing[i])),
                true
            ),
            anim(
                "stroke-width",
                &mut f.frames.iter().map(|fr| width(fr.swing[i])),
                true
            ),
        );
        // The leg's number beside its foot.
        let label = |fr: &Frame| (fr.feet[i][0] + 11.0, fr.feet[i][1] - 9.0);
        let (lx, ly) = label(f0);
        let _ = write!(
            s,
            r##"<text{} x="{lx:.1}" y="{ly:.1}" font-size="16" font-weight="bold" fill="{leg_css}">{}{}{}</text>"##,
            id(format!("label{}", i + 1)),
            anim(
                "x",
                &mut f.frames.iter().map(|fr| format!("{:.1}", label(fr).0)),
                false
            ),
            anim(
                "y",
                &mut f.frames.iter().map(|fr| format!("{:.1}", label(fr).1)),
                false
            ),
            i + 1
        );
        let _ = write!(
            s,
            r##"<circle{} cx="{:.1}" cy="{:.1}" r="7" fill="{}" stroke="#222222" stroke-width="1.5">{}{}{}</circle>"##,
            id(format!("foot{}", i + 1)),
            f0.feet[i][0],
            f0.feet[i][1],
            if f0.swing[i] { "#ffffff" } else { "#222222" },
            anim(
                "cx",
                &mut f.frames.iter().map(|fr| format!("{:.1}", fr.feet[i][0])),
                false
            ),
            anim(
                "cy",
                &mut f.frames.iter().map(|fr| format!("{:.1}", fr.feet[i][1])),
                false
            ),
            anim(
                "fill",
                &mut f
                    .frames
                    .iter()
                    .map(|fr| if fr.swing[i] { "#ffffff" } else { "#222222" }.to_string()),
                true
            ),
        );
    }
    let _ = write!(
        s,
        r##"<circle{} cx="{:.1}" cy="{:.1}" r="4" fill="#2b3a4a">{}{}</circle>"##,
        id("cg".into()),
        f0.body[0],
        f0.body[1],
        anim(
            "cx",
            &mut f.frames.iter().map(|fr| format!("{:.1}", fr.body[0])),
            false
        ),
        anim(
            "cy",
            &mut f.frames.iter().map(|fr| format!("{:.1}", fr.body[1])),
            false
        ),
    );
}

/// The title, the clock and the progress bar.
fn overlay(s: &mut String, f: &Frames, animate: bool) {
    let dur = format!("{:.3}s", f.duration.max(1e-3));
    // Title line, the current time and, animated, a progress bar.
    let _ = write!(
        s,
        r##"<text x="{MARGIN_L}" y="26" font-size="17" font-weight="bold" fill="#222222">{}: a run of {:.2} s{}</text>"##,
        esc(&f.robot),
        f.duration,
        if animate { ", looping" } else { "" }
    );
    clock(s, f, animate);
    let (bx0, bx1, by) = (MARGIN_L, SCENE_W - MARGIN_R, SCENE_H - 16.0);
    let _ = write!(
        s,
        r##"<rect x="{bx0}" y="{by}" width="{:.1}" height="8" fill="#eeeeee"/>"##,
        bx1 - bx0
    );
    if animate {
        let _ = write!(
            s,
            r##"<rect x="{bx0}" y="{by}" width="0" height="8" fill="{SWING_CSS}"><animate attributeName="width" from="0" to="{:.1}" dur="{dur}" repeatCount="indefinite"/></rect>"##,
            bx1 - bx0
        );
    } else {
        let _ = write!(
            s,
            r##"<rect id="progress" x="{bx0}" y="{by}" width="0" height="8" fill="{SWING_CSS}"/>"##
        );
    }
    let _ = write!(
        s,
        r##"<g font-size="12" fill="#555555"><text x="{bx0}" y="{:.1}">0 s</text><text x="{bx1}" y="{:.1}" text-anchor="end">{:.2} s</text><text x="{:.1}" y="{:.1}" text-anchor="middle">dashed leg: swinging; hollow foot: off the wall</text></g>"##,
        by - 4.0,
        by - 4.0,
        f.duration,
        SCENE_W / 2.0,
        by - 4.0
    );
}

/// The current time at the scene's top right: in the report one element
/// the script updates; animated, one label per tenth of a second (or per
/// 1/600 of a long run), each shown during its own interval.
fn clock(s: &mut String, f: &Frames, animate: bool) {
    let (x, y) = (SCENE_W - MARGIN_R - 44.0, 26.0);
    let style = r##"font-size="17" font-weight="bold" fill="#222222" text-anchor="end""##;
    if !animate {
        let _ = write!(
            s,
            r#"<text id="clock" x="{x}" y="{y}" {style}>t = {:.2} s</text>"#,
            f.t0
        );
        return;
    }
    let dur = f.duration.max(1e-3);
    let step = (f.duration / 600.0).max(0.1);
    let n = (f.duration / step).floor() as usize + 1;
    for k in 0..n {
        let (a, b) = (
            k as f64 * step / dur,
            ((k + 1) as f64 * step / dur).min(1.0),
        );
        let (values, times) = if k == 0 {
            ("visible;hidden".to_string(), format!("0;{b:.5}"))
        } else if b >= 1.0 {
            ("hidden;visible".to_string(), format!("0;{a:.5}"))
        } else {
            (
                "hidden;visible;hidden".to_string(),
                format!("0;{a:.5};{b:.5}"),
            )
        };
        let _ = write!(
            s,
            r#"<text x="{x}" y="{y}" {style} visibility="hidden">t = {:.1} s<animate attributeName="visibility" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete" keyTimes="{times}" values="{values}"/></text>"#,
            f.t0 + k as f64 * step
        );
    }
}

/// The animated SVG file.
pub(crate) fn climb_svg(f: &Frames) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&scene(f, true));
    s.push('\n');
    s
}
