//! The paper's robot and the path plans of the example configs, written out
//! from the gait's, kinematics' and path's own APIs (tripod-config builds on
//! this crate, so its tests cannot load them).
//!
//! The numbers are those of `configs/hazra-hui.toml` (the paper's Section 5
//! and the values it marks NOT IN PAPER), with the config's conversions:
//! degrees to radians by `to_radians`, the hip offset `a / (2 sqrt 3)`, the
//! swing order 1-based in the file and 0-based here. The `[path]` sections
//! are those of `configs/hazra-hui-arc90.toml` and
//! `configs/hazra-hui-diagonal.toml`, with the config's defaults (a line
//! keeps the given footholds, an arc or a spline chooses them in a 15 mm
//! disc, the heading follows the tangent). tripod-study's
//! `tests/it/gait_fixture.rs` checks every one against what tripod-config
//! loads from those files, so that they cannot drift apart.

use tripod_gait::{
    Footholds, GaitMode, GaitParams, Heading, Path, PathPlan, Real, Side, Start, Vec2, Vec3,
};
use tripod_geometry::LEGS;
use tripod_kinematics::{BranchChoice, JointLimit, Leg, LegParams, Robot, WorkspaceRule};

/// What a test needs of a robot config: the fields of
/// `tripod_config::RobotConfig` that the gait takes, under the same names.
#[derive(Debug, Clone, PartialEq)]
pub struct Paper {
    /// The legs and the workspace rule.
    pub robot: Robot,
    /// The starting CG, feet and branch choices.
    pub start: Start,
    /// The gait.
    pub gait: GaitParams,
}

/// The paper's robot (`configs/hazra-hui.toml`).
pub fn paper_robot() -> Paper {
    let limit = |min: Real, max: Real| JointLimit {
        min: min.to_radians(),
        max: max.to_radians(),
    };
    // [trunk] side = 0.12, height = 0.05; [link1] length = 0.04, limits_deg
    // = [-90, 90]; [link2] length = 0.06, limits_deg = [-170, 170];
    // legs[i].mount_deg = 30, 150, 270.
    let side: Real = 0.12;
    let mounts: [Real; LEGS] = [30.0, 150.0, 270.0];
    let legs = std::array::from_fn(|i| {
        Leg::new(LegParams {
            id: i + 1,
            mount: mounts[i].to_radians(),
            hip_offset: side / (2.0 * (3.0 as Real).sqrt()),
            l1: 0.04,
            l2: 0.06,
            height: 0.05,
            limits: [limit(-90.0, 90.0), limit(-170.0, 170.0)],
        })
        .expect("the paper's leg")
    });
    // [workspace] clearance = 0.002, singularity_margin_deg = 5.
    let workspace = WorkspaceRule {
        clearance: 0.002,
        singularity_margin: (5.0 as Real).to_radians(),
    };
    let robot = Robot::new(legs, workspace).expect("the paper's robot");
    // [start] cg = [0, 0, 0.05]; legs[i].foot; branch = "auto".
    let start = Start {
        body: Vec3::new(0.0, 0.0, 0.05),
        feet: [
            Vec2::new(0.09, 0.05),
            Vec2::new(-0.09, 0.05),
            Vec2::new(0.01, -0.11),
        ],
        branches: [BranchChoice::Auto; LEGS],
    };
    // [gait]: mode = "fixed-feet", stroke = 0.03, cycle_time = 6,
    // swing_order = [1, 2, 3], blend_k = 1.05, direction = [0, 1]; no
    // transfer_time, no [path].
    let gait = GaitParams {
        mode: GaitMode::FixedFeet,
        stroke: 0.03,
        cycle_time: 6.0,
        swing_order: [0, 1, 2],
        blend_k: 1.05,
        direction: Vec2::new(0.0, 1.0),
        path: None,
        transfer_time: 0.0,
    };
    Paper { robot, start, gait }
}

/// `cfg` with `path`, `heading` and `footholds` as its `[path]`: the gait's
/// direction becomes the path's start direction, as the config sets it.
pub fn with_plan(cfg: &Paper, path: Path, heading: Heading, footholds: Footholds) -> Paper {
    let mut c = cfg.clone();
    c.gait.direction = path.start_direction();
    c.gait.path = Some(PathPlan {
        path,
        heading,
        footholds,
    });
    c
}

/// The search disc of automatic footholds when the config gives no
/// `path.foothold_radius` (tripod-config's `bounds::FOOTHOLD_RADIUS_DEFAULT`),
/// and the one the example configs write, m.
pub const FOOTHOLD_RADIUS: Real = 0.015;

/// The paper's robot with an explicit `[path]` line along its direction:
/// `kind = "line"`, `direction = [0, 1]`, `length = 0.09` (heading tangent
/// and given footholds by default).
pub fn explicit_line() -> Paper {
    let cfg = paper_robot();
    let line = Path::line(cfg.start.body.xy(), Vec2::new(0.0, 1.0), 0.09).expect("a line");
    with_plan(&cfg, line, Heading::Tangent, Footholds::Given)
}

/// `configs/hazra-hui-arc90.toml`: the paper's robot on a quarter circle to
/// the left, `radius = 0.190985931710274` (0.6 / pi: 0.3 m long), leaving
/// the start's CG along +y; heading tangent, automatic footholds in a 15 mm
/// disc.
pub fn arc90() -> Paper {
    let cfg = paper_robot();
    let arc = Path::arc(
        cfg.start.body.xy(),
        Vec2::new(0.0, 1.0),
        0.190985931710274,
        (90.0 as Real).to_radians(),
        Side::Left,
    )
    .expect("the quarter circle");
    with_plan(
        &cfg,
        arc,
        Heading::Tangent,
        Footholds::Auto {
            radius: FOOTHOLD_RADIUS,
        },
    )
}

/// `configs/hazra-hui-arc90.toml` with its arc replaced by
/// `kind = "spline"`, `points = [[-0.02, 0.06], [-0.03, 0.12]]` (after the
/// start's CG): heading tangent, automatic footholds in a 15 mm disc.
pub fn spline() -> Paper {
    let cfg = paper_robot();
    let o = cfg.start.body.xy();
    let spline =
        Path::spline(&[o, Vec2::new(-0.02, 0.06), Vec2::new(-0.03, 0.12)]).expect("the spline");
    with_plan(
        &cfg,
        spline,
        Heading::Tangent,
        Footholds::Auto {
            radius: FOOTHOLD_RADIUS,
        },
    )
}

/// `configs/hazra-hui-diagonal.toml`: the paper's robot on a 0.3 m line at
/// 45 deg (`direction = [1, 1]`, normalised); heading fixed, automatic
/// footholds in a 15 mm disc.
pub fn diagonal() -> Paper {
    let cfg = paper_robot();
    let line = Path::line(cfg.start.body.xy(), Vec2::new(1.0, 1.0).normalize(), 0.3)
        .expect("the diagonal");
    with_plan(
        &cfg,
        line,
        Heading::Fixed,
        Footholds::Auto {
            radius: FOOTHOLD_RADIUS,
        },
    )
}
