use super::*;

/// Any gravity in space, 0 to 20 m/s^2 per component.
fn gravity3() -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(-20.0..20.0f64).prop_map(Vector3::from)
}

fn wrench3(max: Real) -> impl Strategy<Value = (Vec3, Vec3)> {
    (
        prop::array::uniform3(-max..max),
        prop::array::uniform3(-max * 0.05..max * 0.05),
    )
        .prop_map(|(f, m)| (Vector3::from(f), Vector3::from(m)))
}

proptest! {
    #![proptest_config(config(256))]

    /// The closed-form joint wrenches (hip and knee) equal the generic
    /// RNEA's joint force and moment, for a random leg and links, any joint
    /// state, any trunk acceleration in the plane, gravity in any
    /// direction in space and any 3-D foot wrench applied at the foot's
    /// contact point `h` below the trunk's plane (the chain's tip).
    #[test]
    fn joint_wrenches_match_rnea(
        (leg, links) in leg_strategy(1),
        s in joint_state_strategy(),
        body_acc in vec2_strategy(5.0),
        g in gravity3(),
        (f, m) in wrench3(20.0),
    ) {
        let d = LegDynamics::new(&leg, links).unwrap();
        let got = d.joint_wrenches(&s, body_acc, g, f, m);
        let mut r = Rnea::new(&leg, &links);
        let env = RneaEnv {
            base: BaseMotion {
                linear_acceleration: v3(body_acc),
                ..Default::default()
            },
            gravity: g,
            tip: TipLoad { force: f, moment: m },
        };
        let tau = rnea(&r.model, &mut r.data, &s.q, &s.qd, &s.qdd, &env).unwrap();
        let tau = [tau[0], tau[1]];
        let scale = torque_scale(&d, &s, body_acc, Vec2::new(g.norm(), 0.0), Vec2::new(f.norm(), 0.0))
            + m.norm() + 0.05 * f.norm();
        let fscale = (links[0].mass + links[1].mass) * (g.norm() + 100.0) + f.norm();
        for (j, row) in [1usize, 2].into_iter().enumerate() {
            let (fr, mr) = (r.data.joint_force(row), r.data.joint_moment(row));
            prop_assert!((got[j].force - fr).norm() <= 1e-11 * fscale,
                "joint {}: force {:?} against the RNEA's {:?}", j + 1, got[j].force, fr);
            prop_assert!((got[j].moment - mr).norm() <= 1e-11 * scale,
                "joint {}: moment {:?} against the RNEA's {:?}", j + 1, got[j].moment, mr);
            // The moment about the joint axis is the joint torque.
            prop_assert!((got[j].moment.z - tau[j]).abs() <= 1e-11 * scale);
        }
    }
}

/// A hand case: the leg at rest, stretched along `+x` (mount 0, both joint
/// angles 0), gravity into the wall (a floor, `g = (0, 0, -g)`), a push
/// `f_z` on the foot. The knee carries link 2's weight and the push:
/// axial `m2 g - f_z`; bending about `y` from the weight at `c2` and the
/// push at `L2`: `M_y = -(m2 g) c2 + f_z L2`... with signs from
/// `M_J = r x m (a - g) - d x f`.
#[test]
fn hand_case_stretched_leg_on_a_floor() {
    let (l1, l2, h) = (0.04, 0.06, 0.05);
    let leg = Leg::new(LegParams {
        id: 1,
        mount: 0.0,
        hip_offset: 0.03,
        l1,
        l2,
        height: h,
        limits: [JointLimit::symmetric(3.0); 2],
    })
    .unwrap();
    let links = [
        LinkInertia::uniform_rod(0.002, l1),
        LinkInertia::uniform_rod(0.012, l2),
    ];
    let d = LegDynamics::new(&leg, links).unwrap();
    let g = 9.81;
    let fz = 0.3;
    let rest = JointState::default();
    let w = d.joint_wrenches(
        &rest,
        Vec2::zeros(),
        Vec3::new(0.0, 0.0, -g),
        Vec3::new(0.0, 0.0, fz),
        Vec3::zeros(),
    );
    let (m1, m2) = (0.002, 0.012);
    // Knee: the block beyond it is link 2 (centre of mass at l2 / 2 along
    // x) with the foot at (l2, 0, -h). r x (0, 0, m2 g) = (0, -x m2 g, 0);
    // -(d x (0, 0, f_z)) = (0, x_f f_z, 0).
    assert_relative_eq!(w[1].axial(), m2 * g - fz, epsilon = 1e-15);
    assert_relative_eq!(
        w[1].moment.y,
        -(l2 / 2.0) * m2 * g + l2 * fz,
        epsilon = 1e-15
    );
    assert_relative_eq!(w[1].moment.x, 0.0, epsilon = 1e-15);
    assert_relative_eq!(
        w[1].bending(),
        (l2 * fz - (l2 / 2.0) * m2 * g).abs(),
        epsilon = 1e-15
    );
    // Hip: both links, the foot at l1 + l2.
    assert_relative_eq!(w[0].axial(), (m1 + m2) * g - fz, epsilon = 1e-15);
    let my = -(l1 / 2.0) * m1 * g - (l1 + l2 / 2.0) * m2 * g + (l1 + l2) * fz;
    assert_relative_eq!(w[0].moment.y, my, epsilon = 1e-15);
    assert_relative_eq!(w[0].moment.z, 0.0, epsilon = 1e-15);
}
