//! The one-leg-swing climbing gait of the paper's Section 3.2 and Table 2.
//!
//! The CG moves at constant speed along a straight path, a third of the
//! stroke per stage. In each stage one leg swings (the order comes from the
//! config, 1-2-3 by default) while the other two support the robot; after
//! three stages every foot has moved one stroke forward and the robot is in
//! its starting posture again, one stroke on. Two modes ([`GaitMode`]):
//!
//! - `paper`: every joint of every leg follows an LSPB ([`tripod_trajectory`])
//!   between the IK poses at the stage boundaries, as the paper describes.
//!   Joints stop at every boundary while the body does not, so the support
//!   feet slide on the wall between boundaries; [`Gait::contact`] gives the
//!   point a support foot should hold, to measure the slide against.
//! - `fixed-feet`: support feet stay on their contact points (IK at every
//!   instant from the body's motion); the swing foot follows an LSPB along a
//!   straight line in the world from lift-off to touch-down, at rest at both
//!   ends. Joint speeds and accelerations are analytic:
//!   `qd = J^-1 pd`, `qdd = J^-1 (pdd - Jd qd)`, with `p` the foot relative
//!   to the body.
//!
//! An optional load transfer ([`GaitParams::transfer_time`], gait.md "Load
//! transfer") opens each stage with all three feet on the wall while the
//! leaving foot's load weight ([`LegState::load`]) ramps 1 -> 0 and the
//! landed foot's 0 -> 1 along [`smoothstep`]; the swing then runs in the
//! rest of the stage. The default, 0, is the paper's instant switch.
//!
//! The planar model has no lift: the swing foot's path is its projection on
//! the wall. A [`Gait`] is immutable; [`Gait::sample`] writes into a
//! caller-owned [`GaitSample`] and allocates nothing.
//!
//! # Example
//! The paper's robot (the numbers of `configs/hazra-hui.toml`, which
//! tripod-config loads into these same types), one cycle:
//! ```
//! use tripod_gait::{Gait, GaitMode, GaitParams, GaitSample, Start, Vec2, Vec3};
//! use tripod_geometry::LEGS;
//! use tripod_kinematics::{BranchChoice, JointLimit, Leg, LegParams, Robot, WorkspaceRule};
//! let deg = |d: f64| d.to_radians();
//! let limits = [
//!     JointLimit { min: deg(-90.0), max: deg(90.0) },
//!     JointLimit { min: deg(-170.0), max: deg(170.0) },
//! ];
//! let legs = std::array::from_fn(|i| {
//!     let mount = deg([30.0, 150.0, 270.0][i]);
//!     let hip_offset = 0.12 / (2.0 * 3f64.sqrt()); // a / (2 sqrt 3)
//!     Leg::new(LegParams { id: i + 1, mount, hip_offset, l1: 0.04, l2: 0.06, height: 0.05, limits })
//!         .unwrap()
//! });
//! let rule = WorkspaceRule { clearance: 0.002, singularity_margin: deg(5.0) };
//! let robot = Robot::new(legs, rule).unwrap();
//! let start = Start {
//!     body: Vec3::new(0.0, 0.0, 0.05),
//!     feet: [Vec2::new(0.09, 0.05), Vec2::new(-0.09, 0.05), Vec2::new(0.01, -0.11)],
//!     branches: [BranchChoice::Auto; LEGS],
//! };
//! let params = GaitParams {
//!     mode: GaitMode::FixedFeet,
//!     stroke: 0.03,
//!     cycle_time: 6.0,
//!     swing_order: [0, 1, 2],
//!     blend_k: 1.05,
//!     direction: Vec2::new(0.0, 1.0),
//!     path: None,
//!     transfer_time: 0.0,
//! };
//! let gait = Gait::new(&robot, &params, &start, 1).unwrap();
//! let mut s = GaitSample::default();
//! gait.sample(2.0, &mut s).unwrap(); // the end of stage 1: leg 1 has stepped
//! assert!((s.legs[0].foot_world.y - (0.05 + 0.03)).abs() < 1e-12);
//! assert!((s.body.y - 0.01).abs() < 1e-15);
//! ```

mod check;
mod error;
mod footholds;
mod params;
mod plan;
mod sample;

pub use check::MAX_CHECK_STEPS;
pub use error::Error;
pub use footholds::{FOOTHOLD_SUPPORT_SAMPLES, FOOTHOLD_SWING_SAMPLES};
pub use params::{Footholds, GaitMode, GaitParams, PathPlan, Start};
pub use plan::{Gait, MAX_PLANNED_CYCLES};
pub use sample::{GaitSample, LegState, Phase, smoothstep};
pub use tripod_geometry::{Named, Real, Vec2, Vec3};
pub use tripod_path::{Along, Heading, HeadingState, Kind as PathKind, Path, PathPoint, Side};
