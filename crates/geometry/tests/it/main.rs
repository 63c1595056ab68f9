//! Integration tests of tripod-geometry: D-H rows against hand-built
//! homogeneous matrices, the leg chain against the paper's eq. (1), the
//! geometric Jacobian against finite differences, and `wrap_angle`.

use nalgebra::{Matrix4, Rotation3, Vector3};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};
use tripod_geometry::{Chain, DhLink, Error, Isometry3, JointKind, Real, leg_chain, wrap_angle};

// ---------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------

/// Any angle, rad, a little beyond one turn either way.
fn angle() -> impl Strategy<Value = Real> {
    -4.0..4.0f64
}

/// A signed length, m.
fn offset() -> impl Strategy<Value = Real> {
    -0.5..0.5f64
}

/// A positive link length, m.
fn length() -> impl Strategy<Value = Real> {
    0.001..0.3f64
}

fn kind() -> impl Strategy<Value = JointKind> {
    prop_oneof![Just(JointKind::Fixed), Just(JointKind::Revolute)]
}

/// One D-H row with arbitrary twist, length, offset, angle and kind.
fn dh_link() -> impl Strategy<Value = DhLink> {
    (angle(), offset(), offset(), angle(), kind()).prop_map(|(alpha, a, d, theta, kind)| DhLink {
        alpha,
        a,
        d,
        theta,
        kind,
    })
}

/// A spatial chain of 1 to 6 rows, with the joint values it needs.
fn chain_and_q() -> impl Strategy<Value = (Chain, Vec<Real>)> {
    prop::collection::vec(dh_link(), 1..7).prop_flat_map(|links| {
        let chain = Chain::new(links);
        let n = chain.joint_count();
        (Just(chain), prop::collection::vec(angle(), n))
    })
}

// ---------------------------------------------------------------------------
// Independent computations
// ---------------------------------------------------------------------------

fn rot_x(a: Real) -> Matrix4<Real> {
    let (s, c) = a.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, //
        0.0, c, -s, 0.0, //
        0.0, s, c, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

fn rot_z(a: Real) -> Matrix4<Real> {
    let (s, c) = a.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, //
        s, c, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

fn trans(x: Real, y: Real, z: Real) -> Matrix4<Real> {
    Matrix4::new(
        1.0, 0.0, 0.0, x, //
        0.0, 1.0, 0.0, y, //
        0.0, 0.0, 1.0, z, //
        0.0, 0.0, 0.0, 1.0,
    )
}

/// Craig's modified D-H transform written out as a product of 4 x 4 matrices.
fn hand_dh(alpha: Real, a: Real, theta: Real, d: Real) -> Matrix4<Real> {
    rot_x(alpha) * trans(a, 0.0, 0.0) * rot_z(theta) * trans(0.0, 0.0, d)
}

/// The paper's eq. (1), written out: the foot relative to the CG.
fn eq1(mount: Real, r: Real, l1: Real, l2: Real, h: Real, q2: Real, q3: Real) -> Vector3<Real> {
    let (c1, s1) = (mount.cos(), mount.sin());
    let (c12, s12) = ((mount + q2).cos(), (mount + q2).sin());
    let (c123, s123) = ((mount + q2 + q3).cos(), (mount + q2 + q3).sin());
    Vector3::new(
        r * c1 + l1 * c12 + l2 * c123,
        r * s1 + l1 * s12 + l2 * s123,
        -h,
    )
}

fn max_abs(m: &Matrix4<Real>) -> Real {
    m.iter().fold(0.0, |acc, x| acc.max(x.abs()))
}

/// The largest `|a| + |d|` over a chain's rows: the length scale of its
/// positions and of its Jacobian's linear rows, m.
fn length_scale(chain: &Chain) -> Real {
    chain
        .links()
        .iter()
        .map(|l| l.a.abs() + l.d.abs())
        .sum::<Real>()
        .max(1e-3)
}

// ---------------------------------------------------------------------------
// D-H rows and the leg chain
// ---------------------------------------------------------------------------

proptest! {
    /// `DhLink::transform` is RotX(alpha) TransX(a) RotZ(theta) TransZ(d),
    /// with `theta + q` on a revolute row and `q` ignored on a fixed one.
    /// Entries are O(1) (lengths below 0.5 m), so 1e-14 is a few ulps of the
    /// quaternion round trip.
    #[test]
    fn dh_transform_equals_hand_built_matrix_product(link in dh_link(), q in angle()) {
        let theta = match link.kind {
            JointKind::Fixed => link.theta,
            JointKind::Revolute => link.theta + q,
        };
        let expected = hand_dh(link.alpha, link.a, theta, link.d);
        let got = link.transform(q).to_homogeneous();
        let err = max_abs(&(got - expected));
        prop_assert!(err < 1e-14, "err {err:e}\n got {got}\n expected {expected}");
    }

    /// A chain's tip is the product of its rows' transforms, and
    /// `for_each_frame` reports every row once, base first, ending at the tip.
    #[test]
    fn chain_frames_are_the_running_product_of_hand_built_rows((chain, q) in chain_and_q()) {
        let mut expected = Matrix4::identity();
        let mut next = 0;
        let mut frames = Vec::new();
        for link in chain.links() {
            let theta = match link.kind {
                JointKind::Fixed => link.theta,
                JointKind::Revolute => {
                    next += 1;
                    link.theta + q[next - 1]
                }
            };
            expected *= hand_dh(link.alpha, link.a, theta, link.d);
            frames.push(expected);
        }
        let mut rows = Vec::new();
        chain
            .for_each_frame(&q, |row, pose| {
                rows.push(row);
                let err = max_abs(&(pose.to_homogeneous() - frames[row]));
                assert!(err < 1e-13, "row {row}: err {err:e}");
            })
            .unwrap();
        prop_assert_eq!(rows, (0..chain.links().len()).collect::<Vec<_>>());
        let tip = chain.tip_pose(&q).unwrap().to_homogeneous();
        prop_assert!(max_abs(&(tip - expected)) < 1e-13);
    }

    /// The leg chain of Table 1 puts the foot where eq. (1) says, at z = -h,
    /// and the foot frame is turned by theta1 + theta2 + theta3 about z.
    #[test]
    fn leg_chain_tip_is_eq1(
        mount in angle(),
        r in 0.0..0.2f64,
        l1 in length(),
        l2 in length(),
        h in length(),
        q2 in angle(),
        q3 in angle(),
    ) {
        let chain = leg_chain(mount, r, l1, l2, h);
        prop_assert_eq!(chain.joint_count(), 2);
        let tip = chain.tip_pose(&[q2, q3]).unwrap();
        let expected = eq1(mount, r, l1, l2, h, q2, q3);
        let err = (tip.translation.vector - expected).norm();
        prop_assert!(err < 1e-12, "foot off eq. (1) by {err:e} m");
        let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), mount + q2 + q3);
        // Compare matrices, not `angle_to` (its acos loses half the digits near 0).
        let rerr = (tip.rotation.to_rotation_matrix().matrix() - rot.matrix()).abs().max();
        prop_assert!(rerr < 1e-14, "foot frame turned wrongly: {rerr:e}");
    }
}

// ---------------------------------------------------------------------------
// Jacobian
// ---------------------------------------------------------------------------

/// The spatial angular velocity `w` with `R(q + h e_k) R(q - h e_k)^T =
/// exp(2 h [w]x)`, from the log of that rotation.
fn angular_fd(plus: &Isometry3, minus: &Isometry3, h: Real) -> Vector3<Real> {
    let delta = plus.rotation * minus.rotation.inverse();
    delta.scaled_axis() / (2.0 * h)
}

/// Checks `chain.jacobian(q)` column by column against central differences
/// of `tip_pose`.
///
/// Tolerance: with step `h = 1e-6` rad the truncation error of a central
/// difference is `h^2/6 |d^3 p/dq^3| <= 1e-12/6 * L` (`L` the chain's length
/// scale; `1e-12/6` for the unit-norm angular part), and round-off is about
/// `eps * L / h = 2e-10 L`. A bound of `1e-7` (relative to `L` for the
/// linear rows, to 1 for the angular rows) leaves a margin of ~500 and still
/// catches any wrong sign, axis or lever arm (errors of order 1).
fn check_jacobian(chain: &Chain, q: &[Real]) -> Result<(), TestCaseError> {
    let h = 1e-6;
    let jac = chain.jacobian(q).unwrap();
    prop_assert_eq!(jac.ncols(), chain.joint_count());
    let scale = length_scale(chain);
    for k in 0..q.len() {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[k] += h;
        qm[k] -= h;
        let tp = chain.tip_pose(&qp).unwrap();
        let tm = chain.tip_pose(&qm).unwrap();
        let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
        let w = angular_fd(&tp, &tm, h);
        let jv = jac.fixed_view::<3, 1>(0, k).into_owned();
        let jw = jac.fixed_view::<3, 1>(3, k).into_owned();
        let ev = (jv - v).norm() / scale;
        let ew = (jw - w).norm();
        prop_assert!(
            ev < 1e-7,
            "column {k}: linear part off by {ev:e} (relative)\n J {jv}\n fd {v}"
        );
        prop_assert!(
            ew < 1e-7,
            "column {k}: angular part off by {ew:e}\n J {jw}\n fd {w}"
        );
    }
    Ok(())
}

proptest! {
    /// The geometric Jacobian of an arbitrary spatial chain (twists, offsets)
    /// is the derivative of the tip pose.
    #[test]
    fn jacobian_matches_finite_differences_on_spatial_chains((chain, q) in chain_and_q()) {
        check_jacobian(&chain, &q)?;
    }

    /// The same on the paper's leg chain.
    #[test]
    fn jacobian_matches_finite_differences_on_leg_chain(
        mount in angle(),
        r in 0.0..0.2f64,
        l1 in length(),
        l2 in length(),
        h in length(),
        q2 in angle(),
        q3 in angle(),
    ) {
        check_jacobian(&leg_chain(mount, r, l1, l2, h), &[q2, q3])?;
    }
}

/// A hand-checked Jacobian: a planar two-link arm (L1 = 1, L2 = 2) with the
/// elbow at 90 deg: the tip is at (1, 2); joint 1 moves it by z x (1, 2) =
/// (-2, 1), joint 2 by z x (0, 2) = (-2, 0).
#[test]
fn jacobian_of_planar_arm_at_right_angle() {
    let chain = Chain::new(vec![
        DhLink::revolute(0.0, 0.0, 0.0, 0.0),
        DhLink::revolute(0.0, 1.0, 0.0, 0.0),
        DhLink::fixed(0.0, 2.0, 0.0, 0.0),
    ]);
    let jac = chain.jacobian(&[0.0, PI / 2.0]).unwrap();
    #[rustfmt::skip]
    let expected = [
        [-2.0, -2.0],
        [1.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [1.0, 1.0],
    ];
    for (r, row) in expected.iter().enumerate() {
        for (c, &e) in row.iter().enumerate() {
            approx::assert_abs_diff_eq!(jac[(r, c)], e, epsilon = 1e-15);
        }
    }
}

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

#[test]
fn wrong_joint_count_is_an_error_naming_both_counts() {
    let chain = leg_chain(0.5, 0.03, 0.04, 0.06, 0.05);
    let expected = Error::JointCount {
        expected: 2,
        given: 3,
    };
    assert_eq!(chain.tip_pose(&[0.0; 3]).unwrap_err(), expected);
    assert_eq!(chain.jacobian(&[0.0; 3]).unwrap_err(), expected);
    let mut called = false;
    assert_eq!(
        chain
            .for_each_frame(&[0.0; 3], |_, _| called = true)
            .unwrap_err(),
        expected
    );
    assert!(!called, "for_each_frame must not call back on an error");
    let short = chain.tip_pose(&[0.0]).unwrap_err();
    assert_eq!(
        short,
        Error::JointCount {
            expected: 2,
            given: 1
        }
    );
    assert_eq!(
        short.to_string(),
        "chain has 2 joints but 1 joint values were given"
    );
    // A chain of fixed rows takes no joint values.
    let fixed = Chain::new(vec![DhLink::fixed(0.0, 1.0, 0.0, 0.0)]);
    assert_eq!(fixed.joint_count(), 0);
    assert!(fixed.tip_pose(&[]).is_ok());
    assert!(fixed.tip_pose(&[0.0]).is_err());
}

// ---------------------------------------------------------------------------
// wrap_angle
// ---------------------------------------------------------------------------

fn check_wrap(x: Real) -> Result<(), TestCaseError> {
    let y = wrap_angle(x);
    prop_assert!(
        y > -PI && y <= PI,
        "wrap_angle({x}) = {y} outside (-pi, pi]"
    );
    let turns = (x - y) / TAU;
    // x - y is computed from x, so its round-off is a few ulps of |x|.
    let tol = 8.0 * Real::EPSILON * (1.0 + x.abs());
    prop_assert!(
        (turns - turns.round()).abs() * TAU < tol,
        "wrap_angle({x}) = {y} differs by {turns} turns"
    );
    Ok(())
}

fn wide_angle() -> impl Strategy<Value = Real> {
    prop_oneof![
        -1e3..1e3f64,
        -7.0..7.0f64,
        // multiples of pi and their neighbours
        (-20i32..20).prop_map(|k| Real::from(k) * PI),
        (-20i32..20).prop_map(|k| Real::from(k) * PI * (1.0 + Real::EPSILON)),
        (-20i32..20).prop_map(|k| Real::from(k) * PI * (1.0 - Real::EPSILON)),
    ]
}

proptest! {
    #[test]
    fn wrap_angle_lands_in_half_open_interval_and_keeps_the_direction(x in wide_angle()) {
        check_wrap(x)?;
        let y = wrap_angle(x);
        // Same direction: cos and sin agree.
        prop_assert!((y.cos() - x.cos()).abs() < 1e-12 && (y.sin() - x.sin()).abs() < 1e-12);
    }
}

#[test]
fn wrap_angle_edges() {
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert_eq!(wrap_angle(0.0), 0.0);
    assert_eq!(wrap_angle(TAU), 0.0);
    approx::assert_abs_diff_eq!(wrap_angle(1.0), 1.0, epsilon = 1e-15);
    approx::assert_abs_diff_eq!(wrap_angle(-1.0), -1.0, epsilon = 1e-15);
    approx::assert_abs_diff_eq!(wrap_angle(3.0 * PI / 2.0), -PI / 2.0, epsilon = 1e-15);
    approx::assert_abs_diff_eq!(wrap_angle(-3.0 * PI / 2.0), PI / 2.0, epsilon = 1e-15);
    for x in [
        3.0 * PI,
        -3.0 * PI,
        1e-300,
        -1e-300,
        -1e-20,
        PI.next_up(),
        (-PI).next_down(),
        (-PI).next_up(),
    ] {
        check_wrap(x).unwrap();
    }
}
