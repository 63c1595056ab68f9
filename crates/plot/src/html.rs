//! `report.html`: one self-contained page (inline CSS, JS, SVG; PNGs as
//! data URIs; nothing loaded from elsewhere).

use crate::anim::{self, Frames};
use crate::draw::PanelMap;
use crate::{Made, RobotConfig};
use base64::Engine as _;
use std::fmt::Write as _;
use tripod_config::fmt::Nz;
use tripod_config::fmt::markup as esc;
use tripod_kinematics::{Branch, BranchChoice, LEGS};
use tripod_record::{COMPONENTS, PAPER_RANGES, Run, TOTAL};
use tripod_sim::Stats;

/// A picture as the page shows it.
pub(crate) struct Image {
    pub png: Vec<u8>,
    pub size: (u32, u32),
    pub panels: Vec<PanelMap>,
    /// The file stem beside the page (`figure3` for `figure3.png`, `.svg`).
    pub file: &'static str,
}

/// Everything on the page.
pub(crate) struct Page<'a> {
    pub run: &'a Run,
    pub cfg: &'a RobotConfig,
    pub made: &'a Made,
    pub frames: &'a Frames,
    pub figure3: Image,
    pub dynamic: Image,
    pub joints: Image,
    pub gait: Image,
    pub paths: Image,
    pub workspace: Image,
    /// The torque-speed plot, with `[motors]`.
    pub torque_speed: Option<Image>,
    /// With the stability outputs (issue 11).
    pub stability: Option<Image>,
}

const CSS: &str = r#"
body{font-family:"DejaVu Sans",Verdana,Arial,sans-serif;margin:0;padding:0 18px 40px;color:#222;background:#fafafa}
h1{font-size:22px;margin:14px 0 2px}h2{font-size:19px;margin:26px 0 8px;border-bottom:1px solid #ddd;padding-bottom:4px}
.sub{color:#555;font-size:14px;margin-bottom:10px}
.top{display:grid;grid-template-columns:minmax(0,1fr);gap:16px;align-items:start}
@media (min-width:1700px){.top{grid-template-columns:minmax(0,600px) minmax(0,1fr)}}
.viewer{background:#fff;border:1px solid #ddd;padding:8px;max-width:720px;box-sizing:border-box}
.viewer svg{width:100%;height:auto;display:block}
.controls{display:flex;align-items:center;gap:10px;margin:6px 0;font-size:14px}
#slider{flex:1}
.fig{position:relative;background:#fff;border:1px solid #ddd;box-sizing:border-box}
.full{font-size:12px;color:#555;margin:2px 0 10px}
.fig img{width:100%;height:auto;display:block}
.cursor{position:absolute;width:2px;margin-left:-1px;background:#e7298a;pointer-events:none}
table{border-collapse:collapse;font-size:13px;background:#fff;display:block;max-width:100%;overflow-x:auto}
code{overflow-wrap:anywhere}
th,td{border:1px solid #ddd;padding:3px 7px;text-align:right}
th{background:#f0f0f0}td.l,th.l{text-align:left}
.now td{font-variant-numeric:tabular-nums}
.swing{color:#e7298a;font-weight:bold}
.note{font-size:13px;color:#555;max-width:1100px}
.cols{display:flex;flex-wrap:wrap;gap:24px;align-items:flex-start}
"#;

const JS: &str = r#"
(function(){
const D = JSON.parse(document.getElementById('tripod-data').textContent);
const slider = document.getElementById('slider');
const tval = document.getElementById('tval');
const $ = id => document.getElementById(id);
function frameAt(t){
  let k = Math.round((t - D.t0) * D.fps);
  if (!(k >= 0)) k = 0;
  if (k > D.frames.length - 1) k = D.frames.length - 1;
  return D.frames[k];
}
function fmt(v, d){ return (v >= 0 ? '\u2007' : '') + v.toFixed(d); }
// The time shown, s: a float of its own, so that playing advances by each
// frame's real interval (the slider's step would round 16.7 ms away).
let now = D.t0;
function show(t){
  now = t;
  const f = frameAt(t);
  $('trunk').setAttribute('points', f.trunk);
  $('cg').setAttribute('cx', f.body[0]); $('cg').setAttribute('cy', f.body[1]);
  for (let i = 0; i < 3; i++) {
    const leg = $('leg' + (i + 1)), foot = $('foot' + (i + 1));
    leg.setAttribute('points', f.legs[i]);
    leg.setAttribute('stroke-dasharray', f.swing[i] ? D.swing_dash : 'none');
    leg.setAttribute('stroke-width', f.swing[i] ? 6 : 4);
    const label = $('label' + (i + 1));
    label.setAttribute('x', f.feet[i][0] + 11); label.setAttribute('y', f.feet[i][1] - 9);
    foot.setAttribute('cx', f.feet[i][0]); foot.setAttribute('cy', f.feet[i][1]);
    foot.setAttribute('fill', f.swing[i] ? '#ffffff' : '#222222');
    const row = $('now' + (i + 1));
    row.cells[1].textContent = f.swing[i] ? 'swing' : 'support';
    row.className = f.swing[i] ? 'swing' : '';
    for (let j = 0; j < 2; j++) {
      row.cells[2 + j].textContent = fmt(f.q[i][j], 4);
      row.cells[4 + j].textContent = fmt(f.tau[i][j] * 1e3, 3);
    }
  }
  $('progress').setAttribute('width', (D.duration > 0 ? (f.t / D.duration) : 0) * D.bar_w);
  tval.textContent = 't = ' + now.toFixed(2) + ' s, stage ' + f.stage + ', leg ' + f.swing_leg + ' swings';
  $('clock').textContent = 't = ' + now.toFixed(2) + ' s';
  document.querySelectorAll('.cursor').forEach(c => {
    const p = c.dataset, fig = c.parentNode.dataset;
    const tt = Math.min(Math.max(D.t0 + f.t, +p.t0), +p.t1);
    const x = +p.x0 + (tt - p.t0) / ((p.t1 - p.t0) || 1) * (p.x1 - p.x0);
    c.style.left = (100 * x / fig.w) + '%';
    c.style.top = (100 * p.y0 / fig.h) + '%';
    c.style.height = (100 * (p.y1 - p.y0) / fig.h) + '%';
  });
  document.body.dataset.t = now.toFixed(3);
  document.body.dataset.frame = String(Math.round(f.t * D.fps));
}
slider.addEventListener('input', () => show(parseFloat(slider.value)));
document.querySelectorAll('.fig[data-clickable]').forEach(fig => fig.addEventListener('click', ev => {
  const r = fig.getBoundingClientRect(), x = (ev.clientX - r.left) / r.width * fig.dataset.w;
  for (const c of fig.querySelectorAll('.cursor')) {
    const p = c.dataset;
    if (x >= +p.x0 && x <= +p.x1) {
      slider.value = +p.t0 + (x - p.x0) / (p.x1 - p.x0) * (p.t1 - p.t0);
      slider.dispatchEvent(new Event('input'));
      break;
    }
  }
}));
let playing = null;
$('play').addEventListener('click', () => {
  if (playing) { clearTimeout(playing); playing = null; $('play').textContent = 'play'; return; }
  $('play').textContent = 'pause';
  // Each step advances by the real time since the last one (the clock's,
  // not a frame count), so playing keeps real speed at any frame rate; a
  // timer rather than animation frames, which headless browsers and
  // hidden tabs do not run.
  let last = performance.now();
  const step = () => {
    const ts = performance.now();
    let v = now + (ts - last) / 1000;
    if (v > D.t0 + D.duration) v = D.t0;
    last = ts;
    slider.value = v;
    show(v);
    playing = setTimeout(step, 16);
  };
  playing = setTimeout(step, 16);
});
function fromLocation(){
  const m = /(?:^|[#&?])t=([-+0-9.eE]+)/.exec(location.hash + '&' + location.search.slice(1));
  if (m) { slider.value = m[1]; slider.dispatchEvent(new Event('input')); }
}
window.addEventListener('hashchange', fromLocation);
// How far the page is wider than its window, px (0: it fits).
function fits(){ document.body.dataset.overflow = String(Math.max(0, document.documentElement.scrollWidth - window.innerWidth)); }
window.addEventListener('resize', fits);
window.addEventListener('load', fits);
show(parseFloat(slider.value));
fromLocation();
})();
"#;

fn img(out: &mut String, image: &Image, alt: &str, id: &str) {
    let b64 = base64::engine::general_purpose::STANDARD.encode(&image.png);
    let clickable = if image.panels.is_empty() {
        ""
    } else {
        " data-clickable=\"1\""
    };
    let _ = write!(
        out,
        r#"<div class="fig" id="{id}" style="max-width:{}px" data-w="{}" data-h="{}"{clickable}><img alt="{}" src="data:image/png;base64,{b64}">"#,
        image.size.0,
        image.size.0,
        image.size.1,
        esc(alt)
    );
    for p in &image.panels {
        let _ = write!(
            out,
            r#"<div class="cursor" data-x0="{}" data-x1="{}" data-y0="{}" data-y1="{}" data-t0="{}" data-t1="{}"></div>"#,
            p.x0, p.x1, p.y0, p.y1, p.t0, p.t1
        );
    }
    out.push_str("</div>");
    // The full-size files beside the page.
    let _ = write!(
        out,
        r#"<div class="full">full size: <a href="{f}.png">{f}.png</a> · <a href="{f}.svg">{f}.svg</a></div>"#,
        f = image.file
    );
}

fn row(out: &mut String, cells: &[String]) {
    out.push_str("<tr>");
    for (k, c) in cells.iter().enumerate() {
        if k == 0 {
            let _ = write!(out, r#"<td class="l">{c}</td>"#);
        } else {
            let _ = write!(out, "<td>{c}</td>");
        }
    }
    out.push_str("</tr>");
}

fn head(out: &mut String, cells: &[&str]) {
    out.push_str("<tr>");
    for c in cells {
        let _ = write!(out, "<th>{c}</th>");
    }
    out.push_str("</tr>");
}

fn params(out: &mut String, page: &Page<'_>) {
    let cfg = page.cfg;
    let run = page.run;
    let set = &run.settings;
    let legs = cfg.robot.legs();
    let d = &cfg.dynamics;
    let g = &cfg.gait;
    out.push_str(r#"<div class="cols"><table id="params-robot"><caption>Robot and run</caption>"#);
    head(out, &["quantity", "value"]);
    let kv = |out: &mut String, k: &str, v: String| row(out, &[k.to_string(), v]);
    kv(out, "robot", esc(&cfg.name));
    kv(out, "config", esc(&cfg.source));
    kv(out, "trunk side a", format!("{} m", cfg.trunk_side));
    kv(
        out,
        "trunk height h",
        format!("{} m", legs[0].params().height),
    );
    kv(out, "trunk mass", format!("{} kg", d.trunk.mass));
    kv(out, "gait mode", set.mode.name().to_string());
    kv(out, "stroke Δy", format!("{} m", g.stroke));
    kv(
        out,
        "cycle time Δt",
        format!(
            "{} s (three stages of {} s)",
            g.cycle_time,
            g.cycle_time / LEGS as f64
        ),
    );
    kv(
        out,
        "swing order",
        g.swing_order
            .iter()
            .map(|l| (l + 1).to_string())
            .collect::<Vec<_>>()
            .join(", "),
    );
    kv(out, "LSPB blend factor K", format!("{}", g.blend_k));
    kv(
        out,
        "body path direction",
        format!("({}, {})", g.direction.x, g.direction.y),
    );
    kv(
        out,
        "start CG",
        format!(
            "({}, {}, {}) m",
            cfg.start.body.x, cfg.start.body.y, cfg.start.body.z
        ),
    );
    kv(out, "torque model", set.model.name().to_string());
    kv(out, "foot reactions", set.foot_reactions.name().to_string());
    kv(
        out,
        "gravity",
        format!("({}, {}) m/s²", d.gravity.x, d.gravity.y),
    );
    let ws = cfg.robot.workspace_rule();
    kv(out, "workspace clearance", format!("{} m", ws.clearance));
    kv(
        out,
        "singularity margin",
        format!("{:.1}°", ws.singularity_margin.to_degrees()),
    );
    kv(
        out,
        "samples",
        format!("{} ({} Hz)", run.len(), set.rate_hz),
    );
    kv(
        out,
        "simulated time",
        format!("{:.3} s, {} cycle(s)", run.duration(), set.cycles),
    );
    kv(
        out,
        "made by",
        format!("tripod {}", esc(&set.tripod_version)),
    );
    out.push_str("</table>");
    out.push_str(
        r#"<table id="params-legs"><caption>Legs (angles in degrees; leg 1 first)</caption>"#,
    );
    let names: Vec<String> = (1..=LEGS).map(|l| format!("leg {l}")).collect();
    let mut cols = vec![""];
    cols.extend(names.iter().map(String::as_str));
    head(out, &cols);
    let per_leg = |out: &mut String, k: &str, f: &dyn Fn(usize) -> String| {
        let mut cells = vec![k.to_string()];
        cells.extend((0..LEGS).map(f));
        row(out, &cells);
    };
    per_leg(out, "mounting angle θ1", &|i| {
        format!("{:.1}", legs[i].params().mount.to_degrees())
    });
    per_leg(out, "hip offset a/(2√3), m", &|i| {
        format!("{:.5}", legs[i].params().hip_offset)
    });
    per_leg(out, "link 1 length L1, m", &|i| {
        format!("{}", legs[i].params().l1)
    });
    per_leg(out, "link 2 length L2, m", &|i| {
        format!("{}", legs[i].params().l2)
    });
    per_leg(out, "link 1 mass m1, kg", &|i| {
        format!("{}", d.links[i][0].mass)
    });
    per_leg(out, "link 2 mass m2, kg", &|i| {
        format!("{}", d.links[i][1].mass)
    });
    per_leg(out, "link 1 centre of mass, m", &|i| {
        format!("({}, {})", d.links[i][0].com.x, d.links[i][0].com.y)
    });
    per_leg(out, "link 2 centre of mass, m", &|i| {
        format!("({}, {})", d.links[i][1].com.x, d.links[i][1].com.y)
    });
    per_leg(out, "link 1 inertia, kg m²", &|i| {
        format!("{:.4e}", d.links[i][0].inertia)
    });
    per_leg(out, "link 2 inertia, kg m²", &|i| {
        format!("{:.4e}", d.links[i][1].inertia)
    });
    per_leg(out, "hip limits θ2", &|i| {
        let l = legs[i].params().limits[0];
        format!("{:.0} to {:.0}", l.min.to_degrees(), l.max.to_degrees())
    });
    per_leg(out, "knee limits θ3", &|i| {
        let l = legs[i].params().limits[1];
        format!("{:.0} to {:.0}", l.min.to_degrees(), l.max.to_degrees())
    });
    per_leg(out, "start foot, m", &|i| {
        format!("({}, {})", cfg.start.feet[i].x, cfg.start.feet[i].y)
    });
    per_leg(out, "branch (config)", &|i| match cfg.start.branches[i] {
        BranchChoice::Fixed(b) => b.name().to_string(),
        BranchChoice::Auto => "auto".to_string(),
    });
    per_leg(out, "branch (used)", &|i| {
        Branch::of(run.samples[0].legs[i].q).name().to_string()
    });
    out.push_str("</table></div>");
}

fn tables(out: &mut String, s: &Stats, cycles: usize) {
    out.push_str(r#"<h2 id="tables">The numbers a motor is chosen by (tripod report)</h2>"#);
    out.push_str(
        r#"<p class="note">The statistics <code>tripod report</code> prints (<code>tripod_sim::Stats</code>, computed once per run): minimum, maximum and RMS over every sample; peak = largest magnitude; power = total torque × joint speed; energies integrate |power| and its positive part (the work the motor puts in) with the trapezoid rule, divided by the number of cycles. Joint 1 is the hip (θ2), joint 2 the knee (θ3).</p>"#,
    );
    out.push_str(r#"<div class="cols"><table id="table-torque"><caption>Torque per leg, joint and component, N m</caption>"#);
    head(
        out,
        &["leg", "joint", "component", "min", "max", "rms", "peak"],
    );
    for (l, leg) in s.joints.iter().enumerate() {
        for (j, jt) in leg.iter().enumerate() {
            for (k, c) in COMPONENTS.iter().enumerate() {
                let v = (c.stats)(jt);
                let _ = write!(
                    out,
                    r#"<tr{}><td>{}</td><td>{}</td><td class="l">{}</td><td>{:.4e}</td><td>{:.4e}</td><td>{:.4e}</td><td>{:.4e}</td></tr>"#,
                    if k == TOTAL {
                        r#" style="font-weight:bold""#
                    } else {
                        ""
                    },
                    l + 1,
                    j + 1,
                    c.label,
                    Nz(v.min),
                    Nz(v.max),
                    Nz(v.rms()),
                    Nz(v.peak())
                );
            }
        }
    }
    out.push_str("</table><div>");
    out.push_str(r#"<table id="table-power"><caption>Per joint: speed, power, energy</caption>"#);
    head(
        out,
        &[
            "leg",
            "joint",
            "peak speed, rad/s",
            "peak |power|, W",
            "|P| per cycle, J",
            "work per cycle, J",
        ],
    );
    let cycles = cycles.max(1) as f64;
    for (l, leg) in s.joints.iter().enumerate() {
        for (j, jt) in leg.iter().enumerate() {
            let _ = write!(
                out,
                "<tr><td>{}</td><td>{}</td><td>{:.5}</td><td>{:.4e}</td><td>{:.4e}</td><td>{:.4e}</td></tr>",
                l + 1,
                j + 1,
                Nz(jt.peak_speed),
                Nz(jt.peak_power),
                Nz(jt.energy_abs / cycles),
                Nz(jt.energy_positive / cycles)
            );
        }
    }
    out.push_str("</table><br>");
    out.push_str(r#"<table id="table-feet"><caption>Per foot</caption>"#);
    head(
        out,
        &["leg", "peak foot force, N", "largest support-foot slide, m"],
    );
    for l in 0..LEGS {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{:.4}</td><td>{:.3e}</td></tr>",
            l + 1,
            Nz(s.peak_foot_force[l]),
            Nz(s.slide[l])
        );
    }
    out.push_str("</table><br>");
    out.push_str(
        r#"<table id="table-paper"><caption>The paper's torque ranges (Section 6) beside this run's, all legs, N m</caption>"#,
    );
    head(
        out,
        &[
            "joint",
            "paper min",
            "paper max",
            "tripod min",
            "tripod max",
        ],
    );
    for (j, &(plo, phi)) in PAPER_RANGES.iter().enumerate() {
        let (lo, hi) = tripod_record::total_range(s, j);
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{plo:+.5}</td><td>{phi:+.5}</td><td>{lo:+.5}</td><td>{hi:+.5}</td></tr>",
            j + 1
        );
    }
    out.push_str("</table></div></div>");
}

#[derive(serde::Serialize)]
struct Data<'a> {
    fps: f64,
    t0: f64,
    duration: f64,
    bar_w: f64,
    swing_dash: &'static str,
    frames: &'a [anim::Frame],
}

/// The page.
pub(crate) fn report(page: &Page<'_>) -> String {
    let f = page.frames;
    let cfg = page.cfg;
    let mut out = String::with_capacity(2 << 20);
    let _ = write!(
        out,
        r#"<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1"><title>tripod report: {}</title><style>{CSS}</style></head><body>"#,
        esc(&cfg.name)
    );
    let _ = write!(
        out,
        r#"<h1>tripod report: {}</h1><div class="sub">{}; {} cycle(s), {:.3} s, {} samples at {} Hz</div>"#,
        esc(&cfg.name),
        esc(&page.made.line),
        page.run.settings.cycles,
        page.run.duration(),
        page.run.len(),
        page.run.settings.rate_hz,
    );
    // The robot with its slider, beside Figure 3 with its cursors.
    out.push_str(r#"<div class="top"><div class="viewer" id="viewer">"#);
    out.push_str(&anim::scene(f, false).replacen(r#" xmlns="http://www.w3.org/2000/svg""#, "", 1));
    let step = 1.0 / f.fps;
    let _ = write!(
        out,
        r#"<div class="controls"><button id="play" type="button">play</button><input type="range" id="slider" min="{t0}" max="{t1}" step="{step}" value="{t0}" aria-label="time (s)"><span id="tval"></span></div>"#,
        t0 = f.t0,
        t1 = f.t0 + f.duration,
    );
    out.push_str(r#"<table class="now" id="now"><tr><th class="l">leg</th><th>phase</th><th>θ2, rad</th><th>θ3, rad</th><th>τ1, mN·m</th><th>τ2, mN·m</th></tr>"#);
    for l in 1..=LEGS {
        let _ = write!(
            out,
            r#"<tr id="now{l}"><td class="l">{l}</td><td></td><td></td><td></td><td></td><td></td></tr>"#
        );
    }
    out.push_str("</table>");
    out.push_str(r#"<p class="note">Drag the slider, press play, or click a plot: the robot and the cursors on the plots follow. Open the page as <code>report.html#t=3</code> to start at 3 s. The legs are drawn hip-knee-foot in their own colours and numbered at the foot; the swinging leg is dashed and its foot hollow.</p></div>"#);
    out.push_str("<div>");
    img(
        &mut out,
        &page.figure3,
        "Figure 3: torque components per leg and joint",
        "fig-figure3",
    );
    out.push_str("</div></div>");

    out.push_str(r#"<h2 id="parameters">Parameters</h2>"#);
    params(&mut out, page);

    out.push_str(r#"<h2 id="dynamic">The small parts of the torque, magnified</h2>"#);
    img(
        &mut out,
        &page.dynamic,
        "inertial, Coriolis and trunk-motion (body) torques",
        "fig-dynamic",
    );
    out.push_str(r#"<h2 id="joints">Joint angles, speeds and accelerations</h2>"#);
    img(
        &mut out,
        &page.joints,
        "joint angles, speeds and accelerations",
        "fig-joints",
    );
    out.push_str(r#"<h2 id="gait">Gait</h2>"#);
    img(&mut out, &page.gait, "gait diagram", "fig-gait");
    out.push_str(r#"<h2 id="paths">Paths on the wall</h2><div>"#);
    img(
        &mut out,
        &page.paths,
        "paths of the body and the feet",
        "fig-paths",
    );
    out.push_str(r#"</div><h2 id="workspace">Workspace</h2>"#);
    img(
        &mut out,
        &page.workspace,
        "reachable workspace of each leg",
        "fig-workspace",
    );
    if let Some(ts) = &page.torque_speed {
        out.push_str(r#"<h2 id="torque-speed">Motors: torque-speed</h2>"#);
        img(
            &mut out,
            ts,
            "operating points over each motor's envelope",
            "fig-torque-speed",
        );
    }
    if let Some(st) = &page.stability {
        out.push_str(r#"<h2 id="stability">Does it stay on the wall?</h2>"#);
        img(
            &mut out,
            st,
            "holding force and margins per foot",
            "fig-stability",
        );
    }
    tables(&mut out, &page.run.stats, page.run.settings.cycles);
    let _ = write!(
        out,
        r#"<p class="note">Made by tripod-plot {} from a run of tripod {} (config <code>{}</code>). The animation is also in <code>climb.svg</code>; every picture is also a PNG and an SVG beside this page.</p>"#,
        env!("CARGO_PKG_VERSION"),
        esc(&page.run.settings.tripod_version),
        esc(&page.run.settings.config_source)
    );
    let data = Data {
        fps: f.fps,
        t0: f.t0,
        duration: f.duration,
        bar_w: anim::BAR_W,
        swing_dash: anim::SWING_DASH,
        frames: &f.frames,
    };
    let json = serde_json::to_string(&data)
        .unwrap_or_else(|_| "{}".into())
        .replace("</", "<\\/");
    let _ = write!(
        out,
        r#"<script type="application/json" id="tripod-data">{json}</script><script>{JS}</script></body></html>"#
    );
    out.push('\n');
    out
}
