//! Tests of tripod-plot: every file is produced and valid, the animation
//! lasts the run, the report is self-contained and its slider and play
//! button move the robot in a real browser, titles name what made the run.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};
use tripod_config::RobotConfig;
use tripod_plot::{FILE_NAMES, Output, PictureOptions};
use tripod_record::{Run, Sample, Settings};
use tripod_sim::{Controller, Tick, TickData};

fn settings(cfg: &RobotConfig, rate: f64, samples: usize) -> Settings {
    Settings {
        tripod_version: "0.1.0".into(),
        robot: cfg.name.clone(),
        config_source: cfg.source.clone(),
        mode: cfg.gait.mode,
        model: tripod_record::TorqueModel::RigidBody,
        foot_reactions: tripod_record::ReactionRule::MinNorm,
        rate_hz: rate,
        cycles: 1,
        samples,
        config: tripod_config::PAPER_ROBOT_TOML.into(),
    }
}

/// A run of `cfg` at `rate` Hz, recorded as `tripod simulate` records it.
fn simulate(cfg: &RobotConfig, rate: f64, cycles: usize) -> Run {
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, cycles).unwrap();
    let n = ctrl.tick_count(rate).unwrap();
    let mut data = TickData::new();
    let mut tick = Tick::default();
    let mut samples = Vec::with_capacity(n);
    for k in 0..n {
        let t = ctrl.tick_time(k, rate);
        tripod_sim::tick(&ctrl, &mut data, t, &mut tick).unwrap();
        let slides = std::array::from_fn(|i| {
            if tick.gait.legs[i].phase.name() == "support" {
                (tick.gait.legs[i].foot_world.xy() - ctrl.gait().contact(i, t).unwrap()).norm()
            } else {
                0.0
            }
        });
        samples.push(Sample::from_tick(&tick, slides));
    }
    Run::new(settings(cfg, rate, n), samples, "sim").unwrap()
}

struct Fixture {
    cfg: RobotConfig,
    run: Run,
}

/// One cycle of the paper's robot at 200 Hz, made once.
fn run() -> &'static Fixture {
    static RUN: OnceLock<Fixture> = OnceLock::new();
    RUN.get_or_init(|| {
        let cfg = tripod_config::paper_robot();
        let run = simulate(&cfg, 200.0, 1);
        Fixture { cfg, run }
    })
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tripod-plot-it-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn quick_options() -> PictureOptions {
    let mut o = PictureOptions::default();
    o.workspace_grid = 60;
    o
}

fn write(dir: &Path, files: &[Output]) {
    for f in files {
        std::fs::write(dir.join(&f.name), &f.bytes).unwrap();
    }
}

/// Every file rendered and written once, shared by the tests that read them.
fn written() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let r = run();
        let dir = tmp_dir("all");
        let files = tripod_plot::render_all(&r.run, &r.cfg, &quick_options()).unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, FILE_NAMES);
        write(&dir, &files);
        dir
    })
}

fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let f = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(f))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf, channels)
}

fn distinct_colours(buf: &[u8], channels: usize) -> usize {
    let mut set = std::collections::HashSet::new();
    for px in buf.chunks(channels) {
        set.insert(px[..3.min(channels)].to_vec());
    }
    set.len()
}

#[test]
fn every_png_is_a_decodable_picture_with_content() {
    let dir = written();
    for name in FILE_NAMES.iter().filter(|n| n.ends_with(".png")) {
        let (w, h, buf, ch) = decode_png(&dir.join(name));
        assert!(w >= 1000 && h >= 700, "{name}: {w}x{h}");
        let n = distinct_colours(&buf, ch);
        assert!(n >= 8, "{name}: only {n} distinct colours");
        let non_white = buf.chunks(ch).filter(|p| p[..3] != [255, 255, 255]).count();
        assert!(
            non_white * 100 > buf.len() / ch,
            "{name}: {non_white} non-white pixels: nearly blank"
        );
    }
}

#[test]
fn png_titles_are_drawn_with_the_embedded_font() {
    // The title strip (top 40 px) of Figure 3 holds only text: dark pixels
    // there mean glyphs were rasterised from the embedded font.
    let (w, _, buf, ch) = decode_png(&written().join("figure3.png"));
    let dark = (0..40 * w as usize)
        .filter(|&k| buf[k * ch..k * ch + 3].iter().all(|&c| c < 80))
        .count();
    assert!(dark > 500, "only {dark} dark pixels in the title strip");
}

#[test]
fn every_svg_is_well_formed_with_text_and_lines() {
    let dir = written();
    for name in FILE_NAMES.iter().filter(|n| n.ends_with(".svg")) {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{name}");
        let count = |tag: &str| {
            doc.descendants()
                .filter(|n| n.tag_name().name() == tag)
                .count()
        };
        assert!(
            count("text") >= 5,
            "{name}: {} text elements",
            count("text")
        );
        let lines = count("path") + count("polyline") + count("polygon") + count("line");
        assert!(lines >= 5, "{name}: {lines} path/polyline elements");
    }
}

#[test]
fn the_animation_lasts_the_run_and_moves_every_part() {
    let r = run();
    let text = std::fs::read_to_string(written().join("climb.svg")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let anims: Vec<_> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "animate")
        .collect();
    assert!(
        anims.len() >= tripod_kinematics::LEGS * 6 + 2,
        "{} animate elements",
        anims.len()
    );
    let duration = r.run.duration();
    assert!((duration - 6.0).abs() < 1e-9);
    for a in &anims {
        let dur = a.attribute("dur").unwrap();
        let secs: f64 = dur.strip_suffix('s').unwrap().parse().unwrap();
        assert!(
            (secs - duration).abs() < 1e-3,
            "dur {dur} for a {duration} s run"
        );
        assert_eq!(a.attribute("repeatCount"), Some("indefinite"));
        if let (Some(k), Some(v)) = (a.attribute("keyTimes"), a.attribute("values")) {
            if a.attribute("attributeName") == Some("visibility") {
                // The clock: each reading shows during its own tenth of a second.
                assert!(v.split(';').count() == k.split(';').count());
                continue;
            }
            let frames = k.split(';').count();
            assert_eq!(
                frames,
                v.split(';').count(),
                "keyTimes and values differ in count"
            );
            // 25 frames per second over 6 s, both ends included.
            assert_eq!(frames, 151);
        }
    }
    let attrs: std::collections::HashSet<_> = anims
        .iter()
        .filter_map(|a| a.attribute("attributeName"))
        .collect();
    for a in [
        "points",
        "cx",
        "cy",
        "stroke-dasharray",
        "fill",
        "x",
        "y",
        "visibility",
    ] {
        assert!(attrs.contains(a), "nothing animates {a}");
    }
    // The trunk's first and middle frames differ: the robot climbs.
    let trunk = doc
        .descendants()
        .find(|n| n.tag_name().name() == "polygon" && n.attribute("fill") == Some("#cfd8e3"))
        .unwrap();
    let values = trunk
        .first_element_child()
        .unwrap()
        .attribute("values")
        .unwrap();
    let v: Vec<&str> = values.split(';').collect();
    assert_ne!(v[0], v[75]);
}

#[test]
fn the_report_is_self_contained_with_slider_tables_and_images() {
    let html = std::fs::read_to_string(written().join("report.html")).unwrap();
    let lower = html.to_ascii_lowercase();
    for bad in [
        "http://", "https://", "<link", "@import", "src=\"//", "url(",
    ] {
        assert!(!lower.contains(bad), "report.html contains {bad}");
    }
    // Every src= is a data URI.
    for (k, _) in lower.match_indices("src=\"") {
        assert!(
            lower[k + 5..].starts_with("data:image/png;base64,"),
            "external src at {k}"
        );
    }
    // Links go to places on the page or to the full-size files beside it.
    for (k, _) in lower.match_indices("href=\"") {
        let target = &lower[k + 6..k + 6 + lower[k + 6..].find('"').unwrap()];
        assert!(
            target.starts_with('#')
                || FILE_NAMES
                    .iter()
                    .any(|n| *n == target && !n.ends_with(".html")),
            "link to {target}"
        );
    }
    for stem in [
        "figure3",
        "figure3-dynamic",
        "joints",
        "gait",
        "paths",
        "workspace",
    ] {
        assert!(
            html.contains(&format!(r#"<a href="{stem}.png">"#)),
            "no link to {stem}.png"
        );
    }
    assert!(html.contains(r#"<input type="range" id="slider""#));
    for id in [
        "table-torque",
        "table-power",
        "table-feet",
        "table-paper",
        "params-robot",
        "params-legs",
        "robot-svg",
    ] {
        assert!(html.contains(&format!(r#"id="{id}""#)), "no element {id}");
    }
    let images = html.matches("data:image/png;base64,").count();
    assert_eq!(images, 6, "embedded PNGs: every picture");
    assert!(
        html.matches(r#"class="cursor""#).count() >= 6 + 6 + 9 + 2,
        "cursor lines on the time plots"
    );
    // The embedded poses parse and cover the run at 25 frames per second.
    let start = html
        .find(r#"<script type="application/json" id="tripod-data">"#)
        .unwrap();
    let rest = &html[start..];
    let json = &rest[rest.find('>').unwrap() + 1..rest.find("</script>").unwrap()];
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    assert_eq!(v["frames"].as_array().unwrap().len(), 151);
    assert_eq!(v["duration"].as_f64().unwrap(), 6.0);
    // The tables carry this run's numbers (its statistics, computed once).
    let s = &run().run.stats;
    assert!(html.contains(&format!("{:.4e}", s.joints[0][0].total.min)));
    assert!(html.contains(&format!("{:.5}", s.joints[2][1].peak_speed)));
}

// ------------------------------------------------------------- the browser

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TRIPOD_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let fixed = [
        "/usr/bin/chromium",
        "/usr/bin/chromium-browser",
        "/usr/bin/google-chrome",
    ];
    if let Some(p) = fixed.iter().map(PathBuf::from).find(|p| p.exists()) {
        return Some(p);
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.exists())
}

/// The value of the first attribute `name` in `doc`.
fn attr<'a>(doc: &'a str, name: &str) -> &'a str {
    let pat = format!("{name}=\"");
    let k = doc
        .find(&pat)
        .unwrap_or_else(|| panic!("no {name} in the page"))
        + pat.len();
    &doc[k..k + doc[k..].find('"').unwrap()]
}

/// Runs headless Chromium on `url` with `extra` arguments; returns stdout.
fn run_chromium(bin: &Path, profile: &Path, extra: &[String], url: &str) -> String {
    let mut cmd = std::process::Command::new(bin);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--force-device-scale-factor=1",
        "--window-size=1400,1000",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(extra)
    .arg(url)
    .stdin(std::process::Stdio::null())
    .stdout(std::process::Stdio::piped())
    .stderr(std::process::Stdio::null());
    let mut child = cmd
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", bin.display()));
    let mut out = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut out, &mut s);
        s
    });
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "chromium failed: {status}");
            break;
        }
        if started.elapsed() > Duration::from_secs(25) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium took more than 25 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    reader.join().unwrap()
}

#[test]
fn in_a_browser_the_page_shows_and_the_slider_moves_the_robot() {
    let Some(bin) = chromium() else {
        // Straight to the process's stderr, past the test harness's capture,
        // so that the skip shows in every run.
        let _ = std::io::Write::write_all(
            &mut std::io::stderr(),
            b"SKIPPED: in_a_browser_the_page_shows_and_the_slider_moves_the_robot: no chromium \
              (looked at $TRIPOD_CHROMIUM, /usr/bin/chromium, /usr/bin/chromium-browser and PATH); \
              apt-get install chromium\n",
        );
        return;
    };
    let report = written().join("report.html");
    let url = format!("file://{}", report.display());
    let dir = tmp_dir("browser");
    let shot = |name: &str, fragment: &str| -> (u32, u32, Vec<u8>, usize) {
        let png = dir.join(format!("{name}.png"));
        run_chromium(
            &bin,
            &dir.join(format!("profile-{name}")),
            &[format!("--screenshot={}", png.display())],
            &format!("{url}{fragment}"),
        );
        decode_png(&png)
    };
    let (w0, h0, a, ch) = shot("start", "");
    let (w1, h1, b, _) = shot("later", "#t=3.0");
    assert_eq!((w0, h0), (1400, 1000));
    assert_eq!((w1, h1), (1400, 1000));
    for (name, buf) in [("start", &a), ("later", &b)] {
        let n = distinct_colours(buf, ch);
        assert!(n >= 32, "{name} screenshot has {n} colours: blank?");
    }
    // The robot's drawing (the viewer at the top left) differs between t = 0 and 3 s.
    let region = |buf: &[u8]| -> Vec<u8> {
        let mut r = Vec::new();
        for y in 80..560usize {
            let row = &buf[(y * 1400 + 20) * ch..(y * 1400 + 560) * ch];
            r.extend_from_slice(row);
        }
        r
    };
    let (ra, rb) = (region(&a), region(&b));
    let changed = ra
        .chunks(ch)
        .zip(rb.chunks(ch))
        .filter(|(p, q)| p != q)
        .count();
    assert!(
        changed > 2000,
        "only {changed} pixels of the robot's drawing changed"
    );

    // The DOM after the script ran: the slider's input handler moved leg 2.
    let dom = run_chromium(
        &bin,
        &dir.join("profile-dom"),
        &["--dump-dom".into()],
        &format!("{url}#t=3.0"),
    );
    assert!(
        dom.contains(r#"data-t="3.000""#),
        "the page did not go to t = 3 s"
    );
    let html = std::fs::read_to_string(&report).unwrap();
    let points = |doc: &str| -> String {
        let k = doc.find(r#"id="leg2""#).unwrap();
        let rest = &doc[k..];
        let p = rest.find("points=\"").unwrap() + 8;
        rest[p..p + rest[p..].find('"').unwrap()].to_string()
    };
    assert_ne!(points(&dom), points(&html), "leg 2 did not move");

    // Press play: after 2 s the time has moved at real speed (the slider's
    // 0.04 s step once rounded every 16.7 ms frame away), whatever the
    // browser's frame rate. Virtual time: the 2 s pass at once.
    let play = dir.join("play.html");
    std::fs::write(
        &play,
        html.replace(
            "</body>",
            "<script>document.getElementById('play').click();</script></body>",
        ),
    )
    .unwrap();
    let dom = run_chromium(
        &bin,
        &dir.join("profile-play"),
        &["--dump-dom".into(), "--virtual-time-budget=2000".into()],
        &format!("file://{}", play.display()),
    );
    let t = attr(&dom, "data-t").parse::<f64>().unwrap();
    assert!(
        (1.0..=2.5).contains(&t),
        "after 2 s of play the time is {t} s"
    );
    // `data-t` is the time to 3 decimals and the clock shows it to 2, both
    // rounded from the same unrounded time in [t - 0.0005, t + 0.0005], so
    // the clock reads one of the two 2-decimal roundings of that interval's
    // ends (one reading of 2.0151 s is data-t 2.015 and the clock 2.02).
    let (lo, hi) = (
        format!("t = {:.2} s", t - 5e-4),
        format!("t = {:.2} s", t + 5e-4),
    );
    assert!(
        dom.contains(&lo) || dom.contains(&hi),
        "no clock reading \"{lo}\" or \"{hi}\" (data-t {t})"
    );

    // The page fits its window, narrow or wide: nothing sticks out sideways.
    for width in [390, 800, 1400] {
        let dom = run_chromium(
            &bin,
            &dir.join(format!("profile-{width}")),
            &["--dump-dom".into(), format!("--window-size={width},900")],
            &url,
        );
        assert_eq!(attr(&dom, "data-overflow"), "0", "at {width} px");
    }
    let _ = std::fs::remove_dir_all(&dir); // the browser profiles are large
}

#[test]
fn a_run_of_two_samples_draws_without_panicking() {
    let r = run();
    let two = r.run.samples[..2].to_vec();
    let short = Run::new(settings(&r.cfg, 200.0, 2), two, "tiny").unwrap();
    let out = tripod_plot::render_all(&short, &r.cfg, &quick_options()).unwrap();
    assert_eq!(out.len(), FILE_NAMES.len());
    let climb = out.iter().find(|o| o.name == "climb.svg").unwrap();
    roxmltree::Document::parse(std::str::from_utf8(&climb.bytes).unwrap()).unwrap();
}

#[test]
fn every_title_names_the_config_gait_model_and_reaction_rule() {
    let r = run();
    let line = tripod_plot::Made::of(&r.run.settings).line;
    assert_eq!(
        line,
        format!(
            "{} ({}): fixed-feet gait, rigid-body model, min-norm foot reactions",
            r.cfg.name, r.cfg.source
        )
    );
    let dir = written();
    for name in FILE_NAMES
        .iter()
        .filter(|n| n.ends_with(".svg") && **n != "climb.svg")
    {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert!(
            doc.descendants()
                .any(|n| n.text().map(str::trim) == Some(line.as_str())),
            "{name} does not name what made it"
        );
    }
    // Another rule, another title: the two runs' Figure 3 differ in their titles.
    let mut other = r.run.clone();
    other.settings.foot_reactions = tripod_record::ReactionRule::None;
    let a = tripod_plot::render_all(&r.run, &r.cfg, &quick_options()).unwrap();
    let b = tripod_plot::render_all(&other, &r.cfg, &quick_options()).unwrap();
    assert_ne!(a[1].bytes, b[1].bytes);
    let html = String::from_utf8(b[13].bytes.clone()).unwrap();
    assert!(html.contains("none foot reactions"));
}

// What broke: the `body` part carries the turning trunk's rate terms too
// (docs/dynamics.md, "Which part") but its legend still read "body
// acceleration".
#[test]
fn the_body_part_is_labelled_trunk_motion_everywhere() {
    let dir = written();
    for name in FILE_NAMES
        .iter()
        .filter(|n| n.ends_with(".svg") || n.ends_with(".html"))
    {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(
            !text.contains("body acceleration") && !text.contains("body-acceleration"),
            "{name} still calls the body part body acceleration"
        );
    }
    for name in ["figure3.svg", "figure3-dynamic.svg", "report.html"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(text.contains("body (trunk motion)"), "{name}");
    }
}
