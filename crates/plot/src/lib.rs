//! Pictures and a report of a simulated climb of the three-legged robot:
//! what a robot designer looks at after `tripod simulate`.
//!
//! From a run ([`Run`], the typed record of `tripod-record`: its settings,
//! every sample and its statistics) and the robot's [`RobotConfig`],
//! [`render_all`] draws, in memory:
//!
//! | file | what it shows |
//! |---|---|
//! | `figure3.png`, `figure3.svg` | the paper's Figure 3: per leg and joint, the inertial (M), Coriolis (H), gravity (G), trunk-motion (body) and foot-reaction parts of the torque and the total, swing phases shaded |
//! | `figure3-dynamic.png`, `.svg` | Figure 3's small parts magnified (µN·m): inertial, Coriolis and trunk-motion (body) torques, which gravity and the foot reactions dwarf |
//! | `joints.png`, `joints.svg` | joint angles, speeds and accelerations per leg, swing phases shaded |
//! | `gait.png`, `gait.svg` | the gait diagram: which leg swings when |
//! | `paths.png`, `paths.svg` | the body's and every foot's path on the wall, world frame, equal axis scales |
//! | `workspace.png`, `workspace.svg` | each leg's reachable workspace on both IK branches with the planned foot path and the trunk |
//! | `torque-speed.png`, `.svg` | only with `[motors]`: per leg and joint, every sample's (speed, torque) over its motor's envelope, with the rated torque lines |
//! | `climb.svg` | an animation of the robot climbing (SMIL, plays in any browser) |
//! | `report.html` | one self-contained page: the parameters, every picture, the robot with a time slider and a cursor on the torque plots, and the tables of `tripod report` |
//!
//! This crate reads and writes no file: it returns each file's name and
//! bytes ([`Output`]), and the caller (`tripod simulate`, `tripod plot`)
//! writes them atomically. Every picture's title names what made the run
//! ([`Made`]: config, gait mode, torque model, foot-reaction rule).
//!
//! # Why plotters and resvg, and the font
//! [plotters] draws each still picture once, into SVG, in pure Rust; the
//! PNG is that SVG rasterised with `resvg` (plotters' own bitmap backend
//! drew spikes along thick lines that the SVG did not have). plotters'
//! default text feature links the system's fontconfig and freetype, which a
//! user's machine may lack; this crate uses its `ab_glyph` feature instead
//! and registers one font family, `sans-serif`, once per process from
//! bytes compiled into the binary (the DejaVu Sans regular and bold faces
//! of the `dejavu` crate); resvg rasterises with the same two faces in its
//! font database. Nothing reads a font from the system, so the PNGs come
//! out the same on every machine; the SVGs name `DejaVu Sans` first (the
//! faces are not embedded in them: 2 MB per file). Bold text gives its
//! style in the font tuple (`("sans-serif", 20, FontStyle::Bold)`), which
//! picks the registered bold face.
//!
//! The animation and the report are written by hand (string building):
//! plotters draws still pictures only.
//!
//! # Dependencies
//! `tripod-record` (the run it draws), `tripod-sim` (its statistics'
//! type), `tripod-kinematics` (the legs' outlines and workspaces); beyond
//! the workspace's: `dejavu` (the embedded font bytes), `resvg` (SVG to
//! PNG, with text shaped from those bytes; without its system-font
//! features), `base64` (PNGs embedded in `report.html` as data URIs).
//!
//! # Example
//! ```
//! use tripod_record::{Run, Sample, Settings};
//! use tripod_kinematics::LEGS;
//! use tripod_sim::{Controller, Tick, TickData};
//! let cfg = tripod_config::paper_robot();
//! let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).unwrap();
//! let (mut data, mut tick) = (TickData::new(), Tick::default());
//! let samples: Vec<Sample> = (0..=60)
//!     .map(|k| {
//!         tripod_sim::tick(&ctrl, &mut data, k as f64 * 0.1, &mut tick).unwrap();
//!         Sample::from_tick(&tick, [0.0; LEGS])
//!     })
//!     .collect();
//! let settings = Settings {
//!     tripod_version: "0.1.0".into(),
//!     robot: cfg.name.clone(),
//!     config_source: cfg.source.clone(),
//!     mode: tripod_record::GaitMode::Paper,
//!     model: tripod_record::TorqueModel::RigidBody,
//!     foot_reactions: tripod_record::ReactionRule::MinNorm,
//!     rate_hz: 10.0,
//!     cycles: 1,
//!     samples: samples.len(),
//!     config: tripod_config::PAPER_ROBOT_TOML.into(),
//! };
//! let run = Run::new(settings, samples, "example").unwrap();
//! let mut opts = tripod_plot::PictureOptions::default();
//! opts.workspace_grid = 40; // a coarse grid for a quick example
//! let files = tripod_plot::render_all(&run, &cfg, &opts).unwrap();
//! let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
//! assert_eq!(names, tripod_plot::FILE_NAMES);
//! assert!(files[0].bytes.starts_with(b"\x89PNG"));
//! ```

mod anim;
pub mod compare;
mod draw;
mod html;
mod pictures;

pub use tripod_config::RobotConfig;
pub use tripod_record::{Run, Settings};

use std::path::PathBuf;

/// Errors of this crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The run could not be read (names the file, line and column); for
    /// callers that read a run folder before drawing it.
    #[error(transparent)]
    Record(#[from] tripod_record::Error),
    /// The embedded font could not be registered.
    #[error("the embedded font is not a valid font")]
    Font,
    /// Drawing a picture failed.
    #[error("{}: cannot draw: {message}", file.display())]
    Draw {
        /// The picture's file.
        file: PathBuf,
        /// What plotters or the encoder said.
        message: String,
    },
}

/// What made a run, in one line for every picture's title and the
/// report's header: the config's name and file, the gait mode, the torque
/// model and the foot-reaction rule (from the run's [`Settings`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Made {
    /// The line, e.g. `Hazra & Hui (configs/hazra-hui.toml): paper gait,
    /// rigid-body model, min-norm foot reactions`.
    pub line: String,
}

impl Made {
    /// The line for `settings`.
    pub fn of(settings: &Settings) -> Self {
        Self {
            line: format!(
                "{} ({}): {} gait, {} model, {} foot reactions",
                settings.robot,
                settings.config_source,
                settings.mode.name(),
                settings.model.name(),
                settings.foot_reactions.name()
            ),
        }
    }
}

/// What to draw and how finely.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PictureOptions {
    /// Frames per second of the animation and of the report's slider (the
    /// run is subsampled to this rate; a run longer than 1500 frames is
    /// shown at the rate that gives 1500).
    pub fps: f64,
    /// Cells along each side of the grid on which each leg's workspace is
    /// sampled.
    pub workspace_grid: usize,
}

impl Default for PictureOptions {
    fn default() -> Self {
        Self {
            fps: 25.0,
            workspace_grid: 140,
        }
    }
}

/// One file's name (in the output folder) and content.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// The file name, e.g. `figure3.png`.
    pub name: String,
    /// The bytes to write.
    pub bytes: Vec<u8>,
}

/// The file names [`render_all`] gives, in order.
pub const FILE_NAMES: [&str; 14] = [
    "figure3.png",
    "figure3.svg",
    "figure3-dynamic.png",
    "figure3-dynamic.svg",
    "joints.png",
    "joints.svg",
    "gait.png",
    "gait.svg",
    "paths.png",
    "paths.svg",
    "workspace.png",
    "workspace.svg",
    "climb.svg",
    "report.html",
];

/// The files [`render_all`] adds when the config has `[motors]` (after
/// `workspace.svg`).
pub const MOTOR_FILE_NAMES: [&str; 2] = ["torque-speed.png", "torque-speed.svg"];
/// The files [`render_all`] adds after [`FILE_NAMES`] for a run with the
/// stability outputs (a config with contacts, issue 11).
pub const STABILITY_FILE_NAMES: [&str; 2] = ["stability.png", "stability.svg"];

const FONT_FAMILY: &str = "sans-serif";

/// Registers the embedded font family with plotters, once per process.
fn ensure_font() -> Result<(), Error> {
    use plotters::style::{FontStyle, register_font};
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        register_font(FONT_FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FONT_FAMILY, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok { Ok(()) } else { Err(Error::Font) }
}

/// Renders every picture, the animation and the report of `run` for the
/// robot `cfg` (the config that made it: the caller checks that against
/// the run's settings) in memory, in the order of [`FILE_NAMES`] (with
/// [`MOTOR_FILE_NAMES`] after `workspace.svg` when `cfg` has `[motors]`),
/// then, for a run with the stability outputs, [`STABILITY_FILE_NAMES`];
/// writes nothing.
///
/// Fails with [`Error::Font`] or [`Error::Draw`] when drawing fails.
pub fn render_all(
    run: &Run,
    cfg: &RobotConfig,
    opts: &PictureOptions,
) -> Result<Vec<Output>, Error> {
    ensure_font()?;
    let made = Made::of(&run.settings);
    let mut out = Vec::with_capacity(FILE_NAMES.len());
    let mut push_pair = |stem: &str, r: &draw::Rendered| {
        out.push(Output {
            name: format!("{stem}.png"),
            bytes: r.png.clone(),
        });
        out.push(Output {
            name: format!("{stem}.svg"),
            bytes: r.svg.clone().into_bytes(),
        });
    };
    let fig3 = pictures::figure3::figure3(run, &made)?;
    push_pair("figure3", &fig3);
    let dynamic = pictures::figure3::dynamic_parts(run, &made)?;
    push_pair("figure3-dynamic", &dynamic);
    let joints = pictures::joints::joints(run, &made)?;
    push_pair("joints", &joints);
    let gait = pictures::gait::gait(run, &made)?;
    push_pair("gait", &gait);
    let paths = pictures::paths::paths(run, cfg, &made)?;
    push_pair("paths", &paths);
    let ws = pictures::workspace::workspace(run, cfg, &made, opts.workspace_grid)?;
    push_pair("workspace", &ws);
    let torque_speed = match &cfg.motors {
        Some(m) => Some(pictures::torque_speed::torque_speed(run, &made, m)?),
        None => None,
    };
    if let Some(r) = &torque_speed {
        push_pair("torque-speed", r);
    }
    let stab = pictures::stability::stability(run, cfg, &made)?;
    let frames = anim::Frames::new(run, cfg, opts.fps);
    out.push(Output {
        name: "climb.svg".into(),
        bytes: anim::climb_svg(&frames).into_bytes(),
    });
    let image = |r: &'_ draw::Rendered, name: &'static str, panels: bool| html::Image {
        png: r.png.clone(),
        size: r.size,
        panels: if panels { r.panels.clone() } else { Vec::new() },
        file: name,
    };
    let page = html::Page {
        run,
        cfg,
        made: &made,
        frames: &frames,
        figure3: image(&fig3, "figure3", true),
        dynamic: image(&dynamic, "figure3-dynamic", true),
        joints: image(&joints, "joints", true),
        gait: image(&gait, "gait", true),
        paths: image(&paths, "paths", false),
        workspace: image(&ws, "workspace", false),
        torque_speed: torque_speed
            .as_ref()
            .map(|r| image(r, "torque-speed", false)),
        stability: stab.as_ref().map(|r| image(r, "stability", true)),
    };
    out.push(Output {
        name: "report.html".into(),
        bytes: html::report(&page).into_bytes(),
    });
    if let Some(r) = &stab {
        for (name, bytes) in STABILITY_FILE_NAMES
            .iter()
            .zip([r.png.clone(), r.svg.clone().into_bytes()])
        {
            out.push(Output {
                name: name.to_string(),
                bytes,
            });
        }
    }
    Ok(out)
}
