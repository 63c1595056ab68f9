use super::*;
use tripod_dynamics::TorqueParts;

/// Eqs. (6)-(7) at one state, against values evaluated by hand
/// (independently, in double precision, from the printed equations):
/// mount 30 deg, theta = (0.3, 0.5) rad, theta' = (0.25, -0.4) rad/s,
/// theta'' = (1.5, -2.0) rad/s^2, y_c'' = 0.7 m/s^2, g = 9.81 m/s^2.
#[test]
fn eqs_6_7_reproduced_at_one_state() {
    let legs = paper_legs();
    // The paper model ignores centres of mass and inertias: give odd ones.
    let odd = [
        LinkInertia {
            mass: PAPER_M1,
            com: Vec2::new(0.001, 0.003),
            inertia: 1.0,
        },
        LinkInertia {
            mass: PAPER_M2,
            com: Vec2::new(-0.01, 0.02),
            inertia: 2.0,
        },
    ];
    let d = LegDynamics::new(&legs[0], odd).unwrap();
    let s = JointState {
        q: [0.3, 0.5],
        qd: [0.25, -0.4],
        qdd: [1.5, -2.0],
    };
    // x components must be ignored by the paper's model.
    let t = d.torques(
        TorqueModel::Paper,
        &s,
        Vec2::new(3.0, 0.7),
        Vec2::new(1.0, -9.81),
        Vec2::zeros(),
    );
    let close = |got: [Real; 2], want: [Real; 2]| {
        for j in 0..2 {
            assert_relative_eq!(got[j], want[j], max_relative = 1e-14);
        }
    };
    close(t.inertial, [3.587437778244273e-5, 1.4511566673664113e-5]);
    close(t.body, [3.897201242137222e-4, 1.2332258257130037e-4]);
    close(t.coriolis, [5.522982204720417e-7, 3.4518638779502614e-6]);
    close(t.gravity, [4.330840839880536e-3, 8.641389535888977e-4]);
    close(t.total, [4.756987640097172e-3, 1.0054249667118124e-3]);
    assert_eq!(t.foot, [0.0; 2]);
}

/// One leg (mount `mount` deg, links `l1`, `l2` m with `links`) at state
/// `s` under a body acceleration `ay` along y and gravity `gm` down: the
/// paper's torques, the rigid-body ones, their scale and the cosines of
/// the links' world angles, `c12` and `c123`.
struct PaperAndRigid {
    p: TorqueParts,
    r: TorqueParts,
    scale: Real,
    c12: Real,
    c123: Real,
}

fn paper_and_rigid(
    (mount, l1, l2): (Real, Real, Real),
    links: [LinkInertia; 2],
    s: &JointState,
    (ay, gm): (Real, Real),
) -> PaperAndRigid {
    let l = leg(1, mount, 0.05, l1, l2);
    let d = LegDynamics::new(&l, links).unwrap();
    let (ab, g) = (Vec2::new(0.0, ay), Vec2::new(0.0, -gm));
    let a1 = mount.to_radians() + s.q[0];
    PaperAndRigid {
        p: d.torques(TorqueModel::Paper, s, ab, g, Vec2::zeros()),
        r: d.torques(TorqueModel::RigidBody, s, ab, g, Vec2::zeros()),
        scale: torque_scale(&d, s, ab, g, Vec2::zeros()),
        c12: a1.cos(),
        c123: (a1 + s.q[1]).cos(),
    }
}

proptest! {
    #![proptest_config(config(256))]

    /// With each link's mass at its far end plus a rod's central
    /// inertia (`LinkInertia::end_mass`), the rigid-body model has the
    /// paper's `M`, `y_c''` terms and joint-1 Coriolis term exactly; the
    /// differences are eq. (7)'s Coriolis, `m2 L1 L2 s3 (q1' - q1'^2)`,
    /// and the gravity, which the paper takes at mid-length:
    /// `-(g/2) [m1 L1 c12 + m2 L2 c123, m2 L2 c123]`.
    #[test]
    fn paper_minus_end_mass_rigid_body(
        l1 in 0.02..0.2f64, l2 in 0.02..0.2f64, mount in -180.0..180.0f64,
        m1 in 1e-3..1.0f64, m2 in 1e-3..1.0f64,
        s in joint_state_strategy(),
        ay in -5.0..5.0f64, gm in 0.0..20.0f64,
    ) {
        let links = [LinkInertia::end_mass(m1, l1), LinkInertia::end_mass(m2, l2)];
        let PaperAndRigid { p, r, scale, c12, c123 } =
            paper_and_rigid((mount, l1, l2), links, &s, (ay, gm));
        let (s3, w) = (s.q[1].sin(), s.qd[0]);
        assert_torques(p.inertial, r.inertial, scale, 1e-13, "M");
        assert_torques(p.body, r.body, scale, 1e-13, "y_c''");
        assert_torques(p.coriolis, add(r.coriolis, [0.0, m2 * l1 * l2 * s3 * (w - w * w)]), scale, 1e-13, "H");
        let dg = [-0.5 * gm * (m1 * l1 * c12 + m2 * l2 * c123), -0.5 * gm * m2 * l2 * c123];
        assert_torques(p.gravity, add(r.gravity, dg), scale, 1e-13, "G");
    }

    /// With uniform rods the rigid-body gravity is the paper's, and the
    /// rest differs by the amounts of `docs/dynamics.md`:
    /// `dM = [[3/4 (m1 L1^2 + m2 L2^2) + m2 L1 L2 c3, 3/4 m2 L2^2 + 1/2 m2 L1 L2 c3],
    ///        [.., 3/4 m2 L2^2]]`,
    /// `dH = [-1/2 m2 L1 L2 s3 q2' (2 q1' + q2'), m2 L1 L2 s3 (q1' - q1'^2 / 2)]`,
    /// `dB = 1/2 [m1 L1 c12 + m2 L2 c123, m2 L2 c123] y_c''`.
    #[test]
    fn paper_minus_uniform_rod_rigid_body(
        l1 in 0.02..0.2f64, l2 in 0.02..0.2f64, mount in -180.0..180.0f64,
        m1 in 1e-3..1.0f64, m2 in 1e-3..1.0f64,
        s in joint_state_strategy(),
        ay in -5.0..5.0f64, gm in 0.0..20.0f64,
    ) {
        let links = [LinkInertia::uniform_rod(m1, l1), LinkInertia::uniform_rod(m2, l2)];
        let PaperAndRigid { p, r, scale, c12, c123 } =
            paper_and_rigid((mount, l1, l2), links, &s, (ay, gm));
        let (c3, s3) = (s.q[1].cos(), s.q[1].sin());
        let k = m2 * l1 * l2;
        let dm = Matrix2::new(
            0.75 * (m1 * l1 * l1 + m2 * l2 * l2) + k * c3,
            0.75 * m2 * l2 * l2 + 0.5 * k * c3,
            0.75 * m2 * l2 * l2 + 0.5 * k * c3,
            0.75 * m2 * l2 * l2,
        );
        let [w1, w2] = s.qd;
        assert_torques(p.gravity, r.gravity, scale, 1e-13, "G");
        assert_torques(p.inertial, add(r.inertial, mat_vec(dm, s.qdd)), scale, 1e-13, "M");
        let dh = [-0.5 * k * s3 * w2 * (2.0 * w1 + w2), k * s3 * (w1 - 0.5 * w1 * w1)];
        assert_torques(p.coriolis, add(r.coriolis, dh), scale, 1e-13, "H");
        let db = [0.5 * (m1 * l1 * c12 + m2 * l2 * c123) * ay, 0.5 * m2 * l2 * c123 * ay];
        assert_torques(p.body, add(r.body, db), scale, 1e-13, "B");
    }
}
