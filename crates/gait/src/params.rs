//! What a gait is planned from: the mode ([`GaitMode`]), the parameters
//! ([`GaitParams`]), the path with its heading and foothold rule
//! ([`PathPlan`], [`Footholds`]) and the start ([`Start`]).

use crate::{Heading, Named, Path, Real, Vec2, Vec3};
use tripod_geometry::LEGS;
use tripod_kinematics::BranchChoice;

/// How joints move between the stage-boundary poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GaitMode {
    /// Every joint follows an LSPB between stage-boundary IK poses (the paper).
    Paper,
    /// Support feet stay fixed on the wall; the swing foot follows an LSPB line.
    FixedFeet,
}

impl Named for GaitMode {
    const ALL: &'static [Self] = &[GaitMode::Paper, GaitMode::FixedFeet];
    const WHAT: &'static str = "gait mode";
    /// `paper` or `fixed-feet`, as in configs and output.
    fn name(&self) -> &'static str {
        match self {
            GaitMode::Paper => "paper",
            GaitMode::FixedFeet => "fixed-feet",
        }
    }
}
tripod_geometry::named_str_impls!(GaitMode);

/// The gait's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitParams {
    /// The mode.
    pub mode: GaitMode,
    /// Stroke `Delta y` of one cycle: how far the body and each foot advance, m.
    pub stroke: Real,
    /// Duration `Delta t` of one cycle (`LEGS` stages, one swing each), s.
    pub cycle_time: Real,
    /// Which leg swings in each stage (indices 0..LEGS, a permutation).
    pub swing_order: [usize; LEGS],
    /// LSPB blend factor `K > 1`.
    pub blend_k: Real,
    /// Unit direction of the body's path in the world frame (the straight
    /// climb without a [`PathPlan`]; with one, the path's start direction).
    pub direction: Vec2,
    /// The path, heading and footholds (`[path]`, issue 12); `None`: the
    /// straight climb along `direction` with the given footholds and a
    /// trunk that never turns, as before.
    pub path: Option<PathPlan>,
    /// The load-transfer time at the start of each stage, s (gait.md "Load
    /// transfer"): all three feet on the wall while the leaving foot's load
    /// weight ramps 1 -> 0 and the foot that landed at the stage's start
    /// ramps 0 -> 1; the swing runs in the rest of the stage. 0: the
    /// paper's instant switch. Allowed: `0 <= transfer_time < cycle_time / LEGS`.
    pub transfer_time: Real,
}

/// A path for the CG with the trunk's heading and the foothold rule.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPlan {
    /// The CG's path; it must start at the start's CG.
    pub path: Path,
    /// The trunk's yaw along it.
    pub heading: Heading,
    /// How the feet's footholds are found.
    pub footholds: Footholds,
}

/// How the footholds are found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Footholds {
    /// The start's feet moved by one stroke along the line per step (the
    /// paper's; straight lines only).
    Given,
    /// Chosen by tripod (gait.md "Footholds"): the point of the disc of
    /// `radius` m around the nominal foothold that maximises the smallest
    /// workspace margin over the step's swing and the support period after
    /// it.
    Auto {
        /// The search disc's radius, m.
        radius: Real,
    },
}

impl Footholds {
    /// `given` or `auto`.
    pub fn name(&self) -> &'static str {
        match self {
            Footholds::Given => "given",
            Footholds::Auto { .. } => "auto",
        }
    }
}

/// Where the robot starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The CG in the world frame, m.
    pub body: Vec3,
    /// The feet on the wall in the world frame, m (z = 0).
    pub feet: [Vec2; LEGS],
    /// How each leg's IK branch is chosen.
    pub branches: [BranchChoice; LEGS],
}
