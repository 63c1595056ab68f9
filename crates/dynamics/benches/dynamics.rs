//! Benchmarks of tripod-dynamics: one whole-robot tick, and one leg's
//! closed-form torques against the generic Newton-Euler pass.
//!
//! `cargo bench -p tripod-dynamics`

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tripod_dynamics::{
    BaseMotion, DynamicsData, DynamicsModel, DynamicsParams, JointState, LinkInertia, ReactionRule,
    RneaChain, RneaData, RneaEnv, RobotState, RobotTorques, TipLoad, TorqueModel, TrunkInertia,
    Vec2, Vec3, rnea, robot_torques,
};
use tripod_geometry::LEGS;
use tripod_kinematics::{JointLimit, Leg, LegParams};

fn legs() -> [Leg; LEGS] {
    let mounts = [30.0f64, 150.0, 270.0];
    std::array::from_fn(|i| {
        Leg::new(LegParams {
            id: i + 1,
            mount: mounts[i].to_radians(),
            hip_offset: 0.12 / (2.0 * 3f64.sqrt()),
            l1: 0.04,
            l2: 0.06,
            height: 0.05,
            limits: [JointLimit::symmetric(3.0); 2],
        })
        .unwrap()
    })
}

fn links() -> [LinkInertia; 2] {
    [
        LinkInertia::uniform_rod(0.002, 0.04),
        LinkInertia::uniform_rod(0.012, 0.06),
    ]
}

fn params(model: TorqueModel, reactions: ReactionRule) -> DynamicsParams {
    DynamicsParams {
        model,
        reactions,
        gravity: Vec2::new(0.0, -9.81),
        trunk: TrunkInertia {
            mass: 0.1,
            inertia: 1e-4,
        },
        links: [links(); LEGS],
    }
}

fn joints() -> [JointState; LEGS] {
    [
        JointState {
            q: [0.3, 0.5],
            qd: [0.1, -0.2],
            qdd: [0.3, 0.1],
        },
        JointState {
            q: [-0.2, 0.6],
            qd: [0.0, 0.1],
            qdd: [-0.2, 0.0],
        },
        JointState {
            q: [0.1, -0.7],
            qd: [0.05, 0.0],
            qdd: [0.0, 0.4],
        },
    ]
}

fn bench_tick(c: &mut Criterion) {
    let mut g = c.benchmark_group("tick for three legs");
    let two = [false, true, true];
    let cases = [
        (
            "rigid body, min torque, two feet",
            TorqueModel::RigidBody,
            ReactionRule::MinTorque,
            two,
        ),
        (
            "rigid body, min norm, two feet",
            TorqueModel::RigidBody,
            ReactionRule::MinNorm,
            two,
        ),
        (
            "paper, min torque, two feet",
            TorqueModel::Paper,
            ReactionRule::MinTorque,
            two,
        ),
        (
            "rigid body, min torque, three feet",
            TorqueModel::RigidBody,
            ReactionRule::MinTorque,
            [true; LEGS],
        ),
        (
            "rigid body, no reactions",
            TorqueModel::RigidBody,
            ReactionRule::None,
            two,
        ),
    ];
    for (name, model, reactions, support) in cases {
        let m = DynamicsModel::new(&legs(), &params(model, reactions)).unwrap();
        let mut data = DynamicsData::new();
        let mut out = RobotTorques::default();
        let s = RobotState::from_joints(&m, &joints(), Vec2::new(0.0, 0.2), support);
        g.bench_function(name, |b| {
            b.iter(|| robot_torques(&m, &mut data, black_box(&s), &mut out).unwrap())
        });
    }
    // A turning trunk with a load transfer under way (three feet, one
    // weight 0.4: the penalised paths).
    for (name, reactions, support, load) in [
        (
            "rigid body, min-torque, two feet, turning",
            ReactionRule::MinTorque,
            two,
            [1.0; LEGS],
        ),
        (
            "rigid body, min-norm, three feet, turning, weight 0.4",
            ReactionRule::MinNorm,
            [true; LEGS],
            [0.4, 1.0, 1.0],
        ),
        (
            "rigid body, min-torque, three feet, turning, weight 0.4",
            ReactionRule::MinTorque,
            [true; LEGS],
            [0.4, 1.0, 1.0],
        ),
    ] {
        let m = DynamicsModel::new(&legs(), &params(TorqueModel::RigidBody, reactions)).unwrap();
        let mut data = DynamicsData::new();
        let mut out = RobotTorques::default();
        let s = RobotState {
            heading: 0.5,
            heading_rate: 0.3,
            heading_acc: 0.2,
            load,
            ..RobotState::from_joints(&m, &joints(), Vec2::new(0.0, 0.2), support)
        };
        g.bench_function(name, |b| {
            b.iter(|| robot_torques(&m, &mut data, black_box(&s), &mut out).unwrap())
        });
    }
    g.finish();
}

fn bench_leg(c: &mut Criterion) {
    let mut g = c.benchmark_group("one leg: closed form vs rnea");
    let leg = &legs()[0];
    let d = tripod_dynamics::LegDynamics::new(leg, links()).unwrap();
    let s = joints()[0];
    let (ab, grav, foot) = (
        Vec2::new(0.1, 0.2),
        Vec2::new(0.0, -9.81),
        Vec2::new(0.05, 0.1),
    );
    g.bench_function("closed form, rigid body", |b| {
        b.iter(|| d.torques(TorqueModel::RigidBody, black_box(&s), ab, grav, foot))
    });
    g.bench_function("closed form, paper", |b| {
        b.iter(|| d.torques(TorqueModel::Paper, black_box(&s), ab, grav, foot))
    });
    let model = RneaChain::leg(leg, &links()).unwrap();
    let mut data = RneaData::new(&model);
    let env = RneaEnv {
        base: BaseMotion {
            linear_acceleration: Vec3::new(ab.x, ab.y, 0.0),
            ..Default::default()
        },
        gravity: Vec3::new(grav.x, grav.y, 0.0),
        tip: TipLoad {
            force: Vec3::new(foot.x, foot.y, 0.0),
            moment: Vec3::zeros(),
        },
    };
    g.bench_function("rnea over the d-h chain", |b| {
        b.iter(|| {
            let s = black_box(&s);
            rnea(&model, &mut data, &s.q, &s.qd, &s.qdd, &env).unwrap()[0]
        })
    });
    g.finish();
}

criterion_group!(benches, bench_tick, bench_leg);
criterion_main!(benches);
