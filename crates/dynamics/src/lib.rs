//! Per-joint torque decomposition of the three-legged climbing robot.
//!
//! (Being written: see issue 4. The parameter types below are what the
//! config crate fills in.)

pub use tripod_geometry::{Real, Vec2};

/// Mass properties of one link, planar.
///
/// # Frames
/// `com` is in the link's own frame: x along the link from its joint toward
/// its far end, y normal to it in the wall's plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// Mass, kg.
    pub mass: Real,
    /// Centre of mass in the link frame, m.
    pub com: Vec2,
    /// Moment of inertia about the centre of mass, about the axis normal to the wall, kg m^2.
    pub inertia: Real,
}

impl LinkInertia {
    /// A uniform rod of `mass` (kg) and `length` (m): the centre of mass at
    /// mid-length, inertia `m L^2 / 12`.
    pub fn uniform_rod(mass: Real, length: Real) -> Self {
        Self {
            mass,
            com: Vec2::new(length / 2.0, 0.0),
            inertia: mass * length * length / 12.0,
        }
    }
}

/// Mass properties of the trunk, planar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrunkInertia {
    /// Mass, kg (the centre of mass is the centroid).
    pub mass: Real,
    /// Moment of inertia about the centroid, normal to the wall, kg m^2.
    pub inertia: Real,
}

/// Which torque model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// Eqs. (6)-(7) exactly as printed.
    Paper,
    /// A consistent Lagrange-Euler model from the configured mass properties.
    RigidBody,
}

/// How the free internal force between support feet is resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FootReactions {
    /// The smallest foot forces (least squares, minimum norm).
    MinNorm,
    /// The smallest sum of squared joint torques of the support legs.
    MinTorque,
    /// No foot reactions at all (the paper's reported figures).
    None,
}

/// Everything the dynamics needs beyond the kinematics.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsParams {
    /// The torque model.
    pub model: Model,
    /// The foot-reaction rule.
    pub reactions: FootReactions,
    /// Gravity in the world (wall) frame, m/s^2.
    pub gravity: Vec2,
    /// The trunk.
    pub trunk: TrunkInertia,
    /// Links 1 and 2 of each leg; index 0 is leg 1.
    pub links: [[LinkInertia; 2]; 3],
}
