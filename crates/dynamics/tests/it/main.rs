//! Integration tests of tripod-dynamics: the closed forms against the generic
//! Newton-Euler pass, the whole robot's balance against independent
//! computations, the paper's equations against hand-evaluated numbers, the
//! closed-form reactions against a faer oracle, energy, allocation and
//! errors; one file per concern.

// Joint, leg and foot indices mirror the equations (`tau[j]`, `feet[i]`).
#![allow(clippy::needless_range_loop)]

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use tripod_dynamics::{
    BaseMotion, DynamicsData, DynamicsModel, DynamicsParams, Error, FootInput, JointState,
    LegDynamics, LinkInertia, ReactionProblem, ReactionRule, RneaChain, RneaData, RneaEnv,
    RobotState, RobotTorques, SpatialInertia, TipLoad, TorqueModel, TrunkInertia, Vec2, Vec3,
    Wrench, rnea, robot_torques, solve_reactions,
};
use tripod_geometry::{Chain, DhLink, LEGS, Matrix2, Real};
use tripod_kinematics::{JointLimit, Leg, LegParams};

mod faer_oracle;
use faer_oracle::FaerReactionSolver;

// ---------------------------------------------------------------- fixtures

const PAPER_L1: Real = 0.04;
const PAPER_L2: Real = 0.06;
const PAPER_M1: Real = 0.002;
const PAPER_M2: Real = 0.012;

fn hip_offset() -> Real {
    0.12 / (2.0 * 3f64.sqrt())
}

fn leg(id: usize, mount_deg: Real, hip_offset: Real, l1: Real, l2: Real) -> Leg {
    Leg::new(LegParams {
        id,
        mount: mount_deg.to_radians(),
        hip_offset,
        l1,
        l2,
        height: 0.05,
        limits: [JointLimit::symmetric(std::f64::consts::PI); 2],
    })
    .unwrap()
}

fn paper_legs() -> [Leg; LEGS] {
    let m = [30.0, 150.0, 270.0];
    std::array::from_fn(|i| leg(i + 1, m[i], hip_offset(), PAPER_L1, PAPER_L2))
}

fn paper_params(
    model: TorqueModel,
    reactions: ReactionRule,
    links: [LinkInertia; 2],
) -> DynamicsParams {
    DynamicsParams {
        model,
        reactions,
        gravity: Vec2::new(0.0, -9.81),
        trunk: TrunkInertia {
            mass: 0.1,
            inertia: 1e-4,
        },
        links: [links; LEGS],
    }
}

fn uniform_links() -> [LinkInertia; 2] {
    [
        LinkInertia::uniform_rod(PAPER_M1, PAPER_L1),
        LinkInertia::uniform_rod(PAPER_M2, PAPER_L2),
    ]
}

fn v3(v: Vec2) -> Vec3 {
    Vec3::new(v.x, v.y, 0.0)
}

/// The generic inverse dynamics of one leg through [`rnea`].
struct Rnea {
    model: RneaChain,
    data: RneaData,
}

impl Rnea {
    fn new(leg: &Leg, links: &[LinkInertia; 2]) -> Self {
        let model = RneaChain::leg(leg, links).unwrap();
        let data = RneaData::new(&model);
        Self { model, data }
    }

    fn tau(&mut self, s: &JointState, body_acc: Vec2, g: Vec2, foot: Vec2) -> [Real; 2] {
        let env = RneaEnv {
            base: BaseMotion {
                linear_acceleration: v3(body_acc),
                ..Default::default()
            },
            gravity: v3(g),
            tip: TipLoad {
                force: v3(foot),
                moment: Vec3::zeros(),
            },
        };
        let t = rnea(&self.model, &mut self.data, &s.q, &s.qd, &s.qdd, &env).unwrap();
        [t[0], t[1]]
    }
}

/// A torque scale for one leg at one state: the size of the terms that make
/// up the torque, so that a relative tolerance means something when they
/// cancel.
fn torque_scale(d: &LegDynamics, s: &JointState, body_acc: Vec2, g: Vec2, foot: Vec2) -> Real {
    let [a, b] = d.links();
    let (l1, l2) = (d.leg().params().l1, d.leg().params().l2);
    let r1 = a.com.norm();
    let r2 = l1 + b.com.norm();
    let inertia = a.inertia + a.mass * r1 * r1 + b.inertia + b.mass * r2 * r2;
    let rates = s.qdd[0].abs() + s.qdd[1].abs() + (s.qd[0].abs() + s.qd[1].abs()).powi(2);
    let moment_arm = a.mass * r1 + b.mass * r2;
    inertia * rates + moment_arm * (g.norm() + body_acc.norm()) + (l1 + l2) * foot.norm() + 1e-300
}

fn assert_torques(got: [Real; 2], want: [Real; 2], scale: Real, tol: Real, what: &str) {
    for j in 0..2 {
        let err = (got[j] - want[j]).abs();
        assert!(
            err <= tol * scale,
            "{what}, joint {}: got {:e}, want {:e}, error {:e} > {tol:e} * {scale:e}",
            j + 1,
            got[j],
            want[j],
            err
        );
    }
}

/// The derivative of `f` at `x` by the five-point central stencil
/// `(-f(x+2h) + 8 f(x+h) - 8 f(x-h) + f(x-2h)) / 12h`: truncation error
/// `h^4 / 30 |f^(5)|`, round-off about `1.5 eps |f| / h`.
fn deriv(mut f: impl FnMut(Real) -> Real, x: Real, h: Real) -> Real {
    (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h)
}

fn add(a: [Real; 2], b: [Real; 2]) -> [Real; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn mat_vec(m: Matrix2, v: [Real; 2]) -> [Real; 2] {
    let r = m * Vec2::new(v[0], v[1]);
    [r.x, r.y]
}

// -------------------------------------------------------------- strategies

/// `cases` proptest cases, unless `PROPTEST_CASES` says otherwise (for
/// longer runs: `PROPTEST_CASES=20000 cargo test --release`).
fn config(cases: u32) -> ProptestConfig {
    let default = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_some() {
        default
    } else {
        ProptestConfig { cases, ..default }
    }
}

/// A link of length `len`: mass 1 g to 1 kg (log-uniform), centre of mass
/// anywhere from half a length behind the joint to half a length beyond the
/// far end and up to 0.3 lengths off the axis, central inertia up to
/// `0.3 m L^2`.
fn link_strategy(len: Real) -> impl Strategy<Value = LinkInertia> {
    (-3.0..0.0f64, -0.5..1.5f64, -0.3..0.3f64, 1e-3..0.3f64).prop_map(move |(lm, x, y, k)| {
        let mass = 10f64.powf(lm);
        LinkInertia {
            mass,
            com: Vec2::new(x * len, y * len),
            inertia: k * mass * len * len,
        }
    })
}

/// One random leg with random links: lengths 2 cm to 20 cm, hip offset 0 to
/// 10 cm, any mounting angle.
fn leg_strategy(id: usize) -> impl Strategy<Value = (Leg, [LinkInertia; 2])> {
    (0.02..0.2f64, 0.02..0.2f64, 0.0..0.1f64, -180.0..180.0f64).prop_flat_map(
        move |(l1, l2, r, mount)| {
            (link_strategy(l1), link_strategy(l2))
                .prop_map(move |(a, b)| (leg(id, mount, r, l1, l2), [a, b]))
        },
    )
}

/// Any joint state: angles anywhere, speeds up to 10 rad/s, accelerations up
/// to 50 rad/s^2.
fn joint_state_strategy() -> impl Strategy<Value = JointState> {
    (
        prop::array::uniform2(-3.2..3.2f64),
        prop::array::uniform2(-10.0..10.0f64),
        prop::array::uniform2(-50.0..50.0f64),
    )
        .prop_map(|(q, qd, qdd)| JointState { q, qd, qdd })
}

fn vec2_strategy(max: Real) -> impl Strategy<Value = Vec2> {
    (-max..max, -max..max).prop_map(|(x, y)| Vec2::new(x, y))
}

/// Gravity of any direction in the wall's plane, 0 to 20 m/s^2.
fn gravity_strategy() -> impl Strategy<Value = Vec2> {
    (0.0..20.0f64, -3.2..3.2f64).prop_map(|(g, a)| Vec2::new(g * a.cos(), g * a.sin()))
}

/// A random robot: three random legs, a trunk of 0 to 2 kg, random gravity,
/// a random rule.
fn robot_strategy() -> impl Strategy<Value = ([Leg; LEGS], DynamicsParams)> {
    (
        leg_strategy(1),
        leg_strategy(2),
        leg_strategy(3),
        0.0..2.0f64,
        gravity_strategy(),
        prop_oneof![Just(TorqueModel::RigidBody), Just(TorqueModel::Paper)],
        prop_oneof![Just(ReactionRule::MinNorm), Just(ReactionRule::MinTorque)],
    )
        .prop_map(|(a, b, c, mass, gravity, model, reactions)| {
            let params = DynamicsParams {
                model,
                reactions,
                gravity,
                trunk: TrunkInertia {
                    mass,
                    inertia: 0.01,
                },
                links: [a.1, b.1, c.1],
            };
            ([a.0, b.0, c.0], params)
        })
}

/// At least two feet in support.
fn support_strategy() -> impl Strategy<Value = [bool; LEGS]> {
    prop_oneof![
        Just([false, true, true]),
        Just([true, false, true]),
        Just([true, true, false]),
        Just([true, true, true]),
    ]
}

/// A robot's joint motion, before the kinematics adds the link directions.
#[derive(Debug, Clone, Copy, Default)]
struct Motion {
    joints: [JointState; LEGS],
    body_acceleration: Vec2,
    support: [bool; LEGS],
}

impl Motion {
    /// The dynamics' input: each leg's pose from its kinematics.
    fn state(&self, model: &DynamicsModel) -> RobotState {
        RobotState::from_joints(model, &self.joints, self.body_acceleration, self.support)
    }
}

fn robot_state_strategy() -> impl Strategy<Value = Motion> {
    (
        prop::array::uniform::<_, LEGS>(joint_state_strategy()),
        vec2_strategy(5.0),
        support_strategy(),
    )
        .prop_map(|(joints, body_acceleration, support)| Motion {
            joints,
            body_acceleration,
            support,
        })
}

/// Closed form against Newton-Euler.
mod closed_form;

/// The paper's model.
mod paper;

/// Energy.
mod energy;

/// The generic RNEA on its own.
mod rnea_generic;

/// The whole robot.
mod whole_robot;

/// Errors.
mod errors;

/// A turning trunk.
mod turning;

/// Load-share weights in the reaction rules.
mod load;

/// The joints' bearing loads against the generic RNEA.
mod bearing;

/// The torque models and reaction rules parse their own names back; an
/// unknown name lists the allowed ones.
#[test]
fn named_enums_round_trip_and_list_their_values() {
    use tripod_dynamics::{Named, ReactionRule, TorqueModel};
    for m in TorqueModel::ALL {
        assert_eq!(m.name().parse::<TorqueModel>().unwrap(), *m);
    }
    for r in ReactionRule::ALL {
        assert_eq!(r.to_string().parse::<ReactionRule>().unwrap(), *r);
    }
    let e = "rigid".parse::<TorqueModel>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown torque model `rigid` (allowed: paper, rigid-body)"
    );
    let e = "min".parse::<ReactionRule>().unwrap_err();
    assert_eq!(e.allowed, "min-norm, min-torque, none");
}
