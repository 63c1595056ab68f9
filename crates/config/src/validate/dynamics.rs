//! `[dynamics]`: the torque model, the foot-reaction rule, gravity in the
//! plane, and the trunk's and links' mass properties.

use super::Ctx;
use super::robot::Link;
use crate::Error;
use crate::bounds;
use crate::raw::{RawDynamics, RawModel, RawReactions};
use tripod_dynamics::{DynamicsParams, ReactionRule, TorqueModel, TrunkInertia};
use tripod_geometry::{LEGS, Vec2};

pub(super) fn dynamics(
    cx: &Ctx<'_>,
    dy: &RawDynamics,
    trunk: TrunkInertia,
    links: [&Link; 2],
) -> Result<DynamicsParams, Error> {
    let g = cx.arr(&dy.gravity, "dynamics.gravity", &bounds::GRAVITY)?;
    Ok(DynamicsParams {
        model: match *dy.model.get_ref() {
            RawModel::Paper => TorqueModel::Paper,
            RawModel::RigidBody => TorqueModel::RigidBody,
        },
        reactions: match *dy.foot_reactions.get_ref() {
            RawReactions::MinNorm => ReactionRule::MinNorm,
            RawReactions::MinTorque => ReactionRule::MinTorque,
            RawReactions::None => ReactionRule::None,
        },
        gravity: Vec2::new(g[0], g[1]),
        trunk,
        links: [[links[0].inertia, links[1].inertia]; LEGS],
    })
}
