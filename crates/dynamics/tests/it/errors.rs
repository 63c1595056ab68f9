use super::*;

fn params() -> DynamicsParams {
    paper_params(
        TorqueModel::RigidBody,
        ReactionRule::MinTorque,
        uniform_links(),
    )
}

fn link_err(f: impl FnOnce(&mut LinkInertia)) -> Error {
    let mut p = params();
    f(&mut p.links[1][1]);
    DynamicsModel::new(&paper_legs(), &p).unwrap_err()
}

#[test]
fn link_parameter() {
    let e = link_err(|l| l.mass = 0.0);
    assert!(
        matches!(
            e,
            Error::LinkParameter {
                leg: 2,
                link: 2,
                name: "mass",
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "leg 2, link 2: mass = 0 is out of range (allowed: finite, > 0 kg)"
    );
    let e = link_err(|l| l.inertia = -1.0);
    assert!(
        matches!(
            e,
            Error::LinkParameter {
                name: "inertia",
                ..
            }
        ),
        "{e:?}"
    );
    let e = link_err(|l| l.com.y = Real::NAN);
    assert!(
        matches!(e, Error::LinkParameter { name: "com.y", .. }),
        "{e:?}"
    );
    let e = link_err(|l| {
        l.com = Vec2::zeros();
        l.inertia = 0.0;
    });
    assert!(
        matches!(
            e,
            Error::LinkParameter {
                name: "inertia about the joint",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn trunk_parameter() {
    let mut p = params();
    p.trunk.mass = -1.0;
    let e = DynamicsModel::new(&paper_legs(), &p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "trunk: mass = -1 is out of range (allowed: finite, >= 0 kg)"
    );
    let mut p = params();
    p.trunk.inertia = Real::NAN;
    let e = DynamicsModel::new(&paper_legs(), &p).unwrap_err();
    assert!(
        matches!(
            e,
            Error::TrunkParameter {
                name: "inertia",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn gravity() {
    let mut p = params();
    p.gravity.x = Real::INFINITY;
    let e = DynamicsModel::new(&paper_legs(), &p).unwrap_err();
    assert_eq!(e.to_string(), "gravity (inf, -9.81) m/s^2 is not finite");
}

#[test]
fn leg_order() {
    let [a, b, c] = paper_legs();
    let e = DynamicsModel::new(&[b, a, c], &params()).unwrap_err();
    assert_eq!(
        e,
        Error::LegOrder {
            index: 0,
            id: 2,
            expected: 1
        }
    );
    assert_eq!(e.to_string(), "leg at index 0 has id 2, expected 1");
}

fn tick_err(f: impl FnOnce(&mut Motion)) -> Error {
    let model = DynamicsModel::new(&paper_legs(), &params()).unwrap();
    let mut data = DynamicsData::new();
    let mut s = Motion {
        support: [true; LEGS],
        ..Default::default()
    };
    for j in &mut s.joints {
        j.q = [0.2, 0.8];
    }
    f(&mut s);
    let mut out = RobotTorques::default();
    robot_torques(&model, &mut data, &s.state(&model), &mut out).unwrap_err()
}

#[test]
fn joint_state() {
    let e = tick_err(|s| s.joints[2].qd[1] = Real::NAN);
    assert!(
        matches!(
            e,
            Error::JointState {
                leg: 3,
                joint: 2,
                quantity: "speed",
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(e.to_string(), "leg 3, joint 2: speed = NaN is not finite");
    let e = tick_err(|s| s.joints[0].q[0] = Real::NEG_INFINITY);
    assert!(
        matches!(
            e,
            Error::JointState {
                leg: 1,
                joint: 1,
                quantity: "angle",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn body_acceleration() {
    let e = tick_err(|s| s.body_acceleration.y = Real::NAN);
    assert_eq!(
        e.to_string(),
        "body acceleration (0, NaN) m/s^2 is not finite"
    );
}

#[test]
fn overflow_from_finite_input() {
    let e = tick_err(|s| s.joints[1].qd = [1e200, 1e200]);
    assert_eq!(
        e,
        Error::Overflow {
            leg: 2,
            quantity: "joint torque"
        }
    );
    assert_eq!(
        e.to_string(),
        "leg 2: joint torque overflowed from finite input"
    );
}

#[test]
fn robot_overflow() {
    let mut p = params();
    p.trunk.mass = 1e308;
    let model = DynamicsModel::new(&paper_legs(), &p).unwrap();
    let mut data = DynamicsData::new();
    let mut out = RobotTorques::default();
    let e = robot_torques(
        &model,
        &mut data,
        &Motion::default().state(&model),
        &mut out,
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::RobotOverflow {
            quantity: "required wrench"
        }
    );
    assert_eq!(
        e.to_string(),
        "whole robot: required wrench overflowed from finite input"
    );
}

#[test]
fn reaction_input() {
    let mut p = ReactionProblem {
        support: [true, true, false],
        ..Default::default()
    };
    p.feet[2].torque[0] = Real::NAN; // a swing foot is not read
    p.feet[0].position = Vec2::new(0.1, 0.0);
    assert!(solve_reactions(ReactionRule::MinTorque, &p).is_ok());
    p.feet[1].jacobian[(1, 0)] = Real::INFINITY;
    let e = solve_reactions(ReactionRule::MinTorque, &p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "reaction problem: foot 2 jacobian is not finite"
    );
    p.required.moment = Real::NAN;
    let e = solve_reactions(ReactionRule::MinNorm, &p).unwrap_err();
    assert_eq!(
        e,
        Error::ReactionInput {
            what: "required wrench"
        }
    );
}

#[test]
fn chain_row() {
    let chain = Chain::new(vec![
        DhLink::revolute(0.0, 0.1, 0.0, 0.0),
        DhLink::fixed(0.0, Real::NAN, 0.0, 0.0),
    ]);
    let e = RneaChain::new(chain, vec![None, None]).unwrap_err();
    assert_eq!(e.to_string(), "chain row 1: a = NaN is not finite");
}

#[test]
fn rnea_overflow() {
    let (m, mut d) = leg_rnea();
    let e = rnea(
        &m,
        &mut d,
        &[0.0; 2],
        &[1e200, 1e200],
        &[0.0; 2],
        &RneaEnv::default(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::RneaOverflow {
            quantity: "joint torques"
        }
    );
    assert_eq!(
        e.to_string(),
        "rnea: joint torques overflowed from finite input"
    );
}

#[test]
fn body_count() {
    let l = &paper_legs()[0];
    let e = RneaChain::new(l.chain(), vec![None; 3]).unwrap_err();
    assert_eq!(e.to_string(), "chain has 4 rows but 3 bodies were given");
    let b = SpatialInertia::from_link(&uniform_links()[0]);
    let e = RneaChain::per_joint(l.chain(), vec![b; 3]).unwrap_err();
    assert_eq!(
        e,
        Error::BodyCount {
            what: "joints",
            expected: 2,
            given: 3
        }
    );
}

#[test]
fn body_parameter() {
    let l = &paper_legs()[0];
    let mut b = SpatialInertia::from_link(&uniform_links()[0]);
    b.mass = -1.0;
    let e = RneaChain::per_joint(l.chain(), vec![b, b]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "body of row 1: mass is out of range (allowed: finite, >= 0 kg)"
    );
    let mut b = SpatialInertia::from_link(&uniform_links()[0]);
    b.inertia[(0, 1)] = 1.0;
    let e = RneaChain::per_joint(l.chain(), vec![b, b]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::BodyParameter {
                row: 1,
                name: "inertia",
                ..
            }
        ),
        "{e:?}"
    );
    let mut b = SpatialInertia::from_link(&uniform_links()[0]);
    b.com.z = Real::NAN;
    let e = RneaChain::per_joint(l.chain(), vec![b, b]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::BodyParameter {
                row: 1,
                name: "com",
                ..
            }
        ),
        "{e:?}"
    );
}

fn leg_rnea() -> (RneaChain, RneaData) {
    let m = RneaChain::leg(&paper_legs()[0], &uniform_links()).unwrap();
    let d = RneaData::new(&m);
    (m, d)
}

#[test]
fn joint_count() {
    let (m, mut d) = leg_rnea();
    let e = rnea(
        &m,
        &mut d,
        &[0.0; 3],
        &[0.0; 2],
        &[0.0; 2],
        &RneaEnv::default(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "q: chain has 2 joints but 3 values were given"
    );
    let e = rnea(
        &m,
        &mut d,
        &[0.0; 2],
        &[0.0; 2],
        &[0.0; 1],
        &RneaEnv::default(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::JointCount {
            what: "qdd",
            expected: 2,
            given: 1
        }
    );
}

#[test]
fn rnea_input() {
    let (m, mut d) = leg_rnea();
    let e = rnea(
        &m,
        &mut d,
        &[0.0; 2],
        &[0.0, Real::NAN],
        &[0.0; 2],
        &RneaEnv::default(),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "rnea input qd is not finite");
    let env = RneaEnv {
        gravity: Vec3::new(0.0, Real::NAN, 0.0),
        ..Default::default()
    };
    let e = rnea(&m, &mut d, &[0.0; 2], &[0.0; 2], &[0.0; 2], &env).unwrap_err();
    assert_eq!(e, Error::RneaInput { what: "gravity" });
}

#[test]
fn data_size() {
    let (m, _) = leg_rnea();
    let other = RneaChain::per_joint(
        Chain::new(vec![DhLink::revolute(0.0, 0.1, 0.0, 0.0)]),
        vec![SpatialInertia::from_link(&uniform_links()[0])],
    )
    .unwrap();
    let mut d = RneaData::new(&other);
    let e = rnea(
        &m,
        &mut d,
        &[0.0; 2],
        &[0.0; 2],
        &[0.0; 2],
        &RneaEnv::default(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "rnea data holds 1 rows but the model's chain has 4"
    );
}

/// No NaN from finite input anywhere in the closed forms: a leg whose
/// knee is folded onto its hip, at rest, gives finite torques.
#[test]
fn folded_leg_is_finite() {
    let l = leg(1, 30.0, hip_offset(), 0.05, 0.05);
    let d = LegDynamics::new(&l, uniform_links()).unwrap();
    let s = JointState {
        q: [0.0, std::f64::consts::PI],
        ..Default::default()
    };
    let t = d.torques(
        TorqueModel::RigidBody,
        &s,
        Vec2::zeros(),
        Vec2::new(0.0, -9.81),
        Vec2::new(1.0, 1.0),
    );
    assert!(t.is_finite());
}
