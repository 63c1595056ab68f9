//! The one-leg-swing climbing gait (being written: issue 3).

pub use tripod_geometry::{Real, Vec2, Vec3};
use tripod_kinematics::BranchChoice;

/// How joints move between the stage-boundary poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GaitMode {
    /// Every joint follows an LSPB between stage-boundary IK poses (the paper).
    Paper,
    /// Support feet stay fixed on the wall; the swing foot follows an LSPB line.
    FixedFeet,
}

impl GaitMode {
    /// The mode's name in configs and output.
    pub fn name(self) -> &'static str {
        match self {
            GaitMode::Paper => "paper",
            GaitMode::FixedFeet => "fixed-feet",
        }
    }
}

/// The gait's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitParams {
    /// The mode.
    pub mode: GaitMode,
    /// Stroke `Delta y` of one cycle: how far the body and each foot advance, m.
    pub stroke: Real,
    /// Duration `Delta t` of one cycle (three stages), s.
    pub cycle_time: Real,
    /// Which leg swings in each stage (indices 0..3, a permutation).
    pub swing_order: [usize; 3],
    /// LSPB blend factor `K > 1`.
    pub blend_k: Real,
    /// Unit direction of the body's path in the world frame.
    pub direction: Vec2,
}

/// Where the robot starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The CG in the world frame, m.
    pub body: Vec3,
    /// The feet on the wall in the world frame, m (z = 0).
    pub feet: [Vec2; 3],
    /// How each leg's IK branch is chosen.
    pub branches: [BranchChoice; 3],
}
