use super::*;

fn spd_inertia() -> impl Strategy<Value = Matrix3<Real>> {
    (prop::array::uniform9(-1.0..1.0f64), 0.01..1.0f64).prop_map(|(a, s)| {
        let a = Matrix3::from_row_slice(&a);
        (a * a.transpose() + Matrix3::identity() * 0.1) * s
    })
}

fn body() -> impl Strategy<Value = SpatialInertia> {
    (
        0.1..2.0f64,
        prop::array::uniform3(-0.3..0.3f64),
        spd_inertia(),
    )
        .prop_map(|(mass, c, inertia)| SpatialInertia {
            mass,
            com: Vector3::from(c),
            inertia,
        })
}

/// A random spatial chain: 1 to 4 rows, each revolute or fixed, with
/// any twist, length, offset and angle, and a body on every row.
fn chain_strategy() -> impl Strategy<Value = RneaChain> {
    prop::collection::vec(
        (
            any::<bool>(),
            -3.2..3.2f64,
            -0.5..0.5f64,
            -0.5..0.5f64,
            -3.2..3.2f64,
            prop::option::of(body()),
        ),
        1..5,
    )
    .prop_map(|rows| {
        let mut links = Vec::new();
        let mut bodies = Vec::new();
        for (i, (rev, alpha, a, d, theta, b)) in rows.into_iter().enumerate() {
            // Keep at least one revolute joint.
            links.push(if rev || i == 0 {
                DhLink::revolute(alpha, a, d, theta)
            } else {
                DhLink::fixed(alpha, a, d, theta)
            });
            bodies.push(b);
        }
        RneaChain::new(Chain::new(links), bodies).unwrap()
    })
}

fn kinetic_plus_potential(model: &RneaChain, data: &RneaData, g: Vec3) -> Real {
    let mut e = 0.0;
    for (j, b) in model.bodies().iter().enumerate() {
        if let Some(b) = b {
            let rot = data.pose(j).rotation.to_rotation_matrix();
            let i_w = rot.matrix() * b.inertia * rot.matrix().transpose();
            let w = data.angular_velocity(j);
            let v = data.com_velocity(j);
            let x = data.pose(j) * nalgebra::Point3::from(b.com);
            e += 0.5 * b.mass * v.norm_squared() + 0.5 * w.dot(&(i_w * w))
                - b.mass * g.dot(&x.coords);
        }
    }
    e
}

proptest! {
    #![proptest_config(config(128))]

    /// For a random spatial chain (twists, offsets, fixed rows, full
    /// inertia tensors) on a fixed base in gravity, along a sinusoidal
    /// trajectory, the RNEA's joint power equals the rate of the
    /// chain's energy computed from the RNEA's own forward-pass
    /// velocities (five-point stencil, `h = 1e-4 s`; joint frequencies up
    /// to `2.8 w <= 8.4 rad/s`, see the leg energy test for the
    /// tolerance).
    #[test]
    fn spatial_power_is_energy_rate(
        model in chain_strategy(),
        w in 0.5..3.0f64,
        t in 0.0..5.0f64,
        g in prop::array::uniform3(-10.0..10.0f64),
    ) {
        let g = Vector3::from(g);
        let n = model.chain().joint_count();
        let mut data = RneaData::new(&model);
        let traj = |t: Real| {
            let q: Vec<Real> = (0..n).map(|k| (w * (k + 1) as Real * 0.7 * t + k as Real).sin()).collect();
            let qd: Vec<Real> = (0..n).map(|k| {
                let wk = w * (k + 1) as Real * 0.7;
                wk * (wk * t + k as Real).cos()
            }).collect();
            let qdd: Vec<Real> = (0..n).map(|k| {
                let wk = w * (k + 1) as Real * 0.7;
                -wk * wk * (wk * t + k as Real).sin()
            }).collect();
            (q, qd, qdd)
        };
        let env = RneaEnv { gravity: g, ..Default::default() };
        let (q, qd, qdd) = traj(t);
        let tau = rnea(&model, &mut data, &q, &qd, &qdd, &env).unwrap().to_vec();
        let power: Real = tau.iter().zip(&qd).map(|(a, b)| a * b).sum();
        let energy = |t: Real| {
            let (q, qd, qdd) = traj(t);
            rnea(&model, &mut data, &q, &qd, &qdd, &env).unwrap();
            kinetic_plus_potential(&model, &data, g)
        };
        let rate = deriv(energy, t, 1e-4);
        let scale: Real = tau.iter().zip(&qd).map(|(a, b)| (a * b).abs()).sum::<Real>()
            + kinetic_plus_potential(&model, &data, g).abs() * w + 1.0;
        prop_assert!((power - rate).abs() <= 1e-9 * scale, "power {power:e}, rate {rate:e}");
    }

    /// For a random spatial chain, the RNEA's torques equal Lagrange's
    /// equations evaluated numerically from the chain's kinetic and
    /// potential energy, `tau = d/dt dT/dq' - dT/dq + dV/dq`. Unlike
    /// the power balance this sees terms that do no work, such as the
    /// gyroscopic `w x I w`.
    ///
    /// All derivatives are five-point stencils. `dT/dq'` (step `1e-3`) is
    /// exact up to round-off, `~ 1e-13` relative, T being quadratic in
    /// `q'`; its time derivative (step `1e-4 s`) adds truncation `~ 5e-12`
    /// and amplifies that round-off to `~ 1e-9`; `dT/dq` and `dV/dq`
    /// (step `1e-3`) err by `~ 1e-13`. Hence `1e-7` of the torque scale.
    #[test]
    fn spatial_rnea_equals_numerical_lagrangian(
        model in chain_strategy(),
        w in 0.5..3.0f64,
        t in 0.0..5.0f64,
        g in prop::array::uniform3(-10.0..10.0f64),
    ) {
        let g = Vector3::from(g);
        let n = model.chain().joint_count();
        let mut data = RneaData::new(&model);
        let wk = |k: usize| w * (1.0 + 0.6 * k as Real);
        let q_of = |t: Real| -> Vec<Real> { (0..n).map(|k| (wk(k) * t + k as Real).sin()).collect() };
        let qd_of = |t: Real| -> Vec<Real> { (0..n).map(|k| wk(k) * (wk(k) * t + k as Real).cos()).collect() };
        let qdd_of = |t: Real| -> Vec<Real> { (0..n).map(|k| -wk(k) * wk(k) * (wk(k) * t + k as Real).sin()).collect() };
        let env = RneaEnv { gravity: g, ..Default::default() };
        let tau = rnea(&model, &mut data, &q_of(t), &qd_of(t), &qdd_of(t), &env).unwrap().to_vec();
        let zero = vec![0.0; n];
        // T and V from the forward pass at (q, q').
        let mut energies = |q: &[Real], qd: &[Real]| -> (Real, Real) {
            rnea(&model, &mut data, q, qd, &zero, &env).unwrap();
            let (mut tk, mut v) = (0.0, 0.0);
            for (j, b) in model.bodies().iter().enumerate() {
                if let Some(b) = b {
                    let rot = data.pose(j).rotation.to_rotation_matrix();
                    let i_w = rot.matrix() * b.inertia * rot.matrix().transpose();
                    let om = data.angular_velocity(j);
                    tk += 0.5 * b.mass * data.com_velocity(j).norm_squared() + 0.5 * om.dot(&(i_w * om));
                    let x = data.pose(j) * nalgebra::Point3::from(b.com);
                    v -= b.mass * g.dot(&x.coords);
                }
            }
            (tk, v)
        };
        let shifted = |x: &[Real], k: usize, d: Real| -> Vec<Real> {
            let mut y = x.to_vec();
            y[k] += d;
            y
        };
        let mut want = vec![0.0; n];
        for (k, wk) in want.iter_mut().enumerate() {
            let momentum = |t: Real| {
                let (q, qd) = (q_of(t), qd_of(t));
                deriv(|x| energies(&q, &shifted(&qd, k, x - qd[k])).0, qd[k], 1e-3)
            };
            let momentum_rate = deriv(momentum, t, 1e-4);
            let (q, qd) = (q_of(t), qd_of(t));
            let lagrangian_q = deriv(|x| {
                let (tk, v) = energies(&shifted(&q, k, x - q[k]), &qd);
                tk - v
            }, q[k], 1e-3);
            *wk = momentum_rate - lagrangian_q;
        }
        let scale: Real = tau.iter().map(|x| x.abs()).sum::<Real>()
            + model.bodies().iter().flatten().map(|b| b.mass * (1.0 + g.norm()) + b.inertia.norm()).sum::<Real>() * w * w;
        for k in 0..n {
            prop_assert!((tau[k] - want[k]).abs() <= 1e-7 * scale,
                "joint {k}: rnea {:e}, lagrange {:e}, scale {scale:e}", tau[k], want[k]);
        }
    }

    /// A base turning about its z axis (angular velocity and
    /// acceleration given in `BaseMotion`) gives the same torques as the
    /// same chain on a fixed base behind an extra revolute joint moving
    /// at that rate; the base's linear velocity changes nothing.
    #[test]
    fn turning_base_is_an_extra_joint(
        model in chain_strategy(),
        q0 in -3.2..3.2f64, w in -3.0..3.0f64, wd in -10.0..10.0f64,
        acc in prop::array::uniform3(-5.0..5.0f64),
        vel in prop::array::uniform3(-5.0..5.0f64),
        g in prop::array::uniform3(-10.0..10.0f64),
        tip in prop::array::uniform3(-5.0..5.0f64),
        seed in prop::array::uniform3(-2.0..2.0f64),
    ) {
        let n = model.chain().joint_count();
        let q: Vec<Real> = (0..n).map(|k| seed[k % 3] + k as Real).collect();
        let qd: Vec<Real> = (0..n).map(|k| seed[(k + 1) % 3] * 2.0).collect();
        let qdd: Vec<Real> = (0..n).map(|k| seed[(k + 2) % 3] * 5.0).collect();
        // The turning base: rotate the base frame by q0 so that both
        // chains see the same instant; express everything in the
        // turned frame.
        let mut rows = vec![DhLink::revolute(0.0, 0.0, 0.0, 0.0)];
        rows.extend_from_slice(model.chain().links());
        let mut bodies = vec![None];
        bodies.extend_from_slice(model.bodies());
        let ext = RneaChain::new(Chain::new(rows), bodies).unwrap();
        let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), q0);
        let (acc, g, tip) = (Vector3::from(acc), Vector3::from(g), Vector3::from(tip));
        let env_ext = RneaEnv {
            base: BaseMotion { linear_acceleration: acc, ..Default::default() },
            gravity: g,
            tip: TipLoad { force: tip, moment: Vec3::zeros() },
        };
        let mut qe = vec![q0];
        qe.extend_from_slice(&q);
        let mut qde = vec![w];
        qde.extend_from_slice(&qd);
        let mut qdde = vec![wd];
        qdde.extend_from_slice(&qdd);
        let mut de = RneaData::new(&ext);
        let want = rnea(&ext, &mut de, &qe, &qde, &qdde, &env_ext).unwrap().to_vec();

        let inv = rot.inverse();
        let env = RneaEnv {
            base: BaseMotion {
                linear_velocity: Vector3::from(vel),
                linear_acceleration: inv * acc,
                angular_velocity: Vector3::new(0.0, 0.0, w),
                angular_acceleration: Vector3::new(0.0, 0.0, wd),
            },
            gravity: inv * g,
            tip: TipLoad { force: inv * tip, moment: Vec3::zeros() },
        };
        let mut d = RneaData::new(&model);
        let got = rnea(&model, &mut d, &q, &qd, &qdd, &env).unwrap();
        let scale: Real = want.iter().map(|x| x.abs()).sum::<Real>() + 1.0;
        for k in 0..n {
            prop_assert!((got[k] - want[k + 1]).abs() <= 1e-12 * scale,
                "joint {k}: {} vs {}", got[k], want[k + 1]);
        }
    }
}

/// The fixed rows of the leg chain carry no mass: moving the bodies to
/// the mount or the foot row changes the torques (so the leg model's
/// attachment is not a no-op), and the mount row's frame is where the
/// base wrench is taken.
#[test]
fn leg_bodies_ride_the_joint_frames() {
    let l = leg(1, 30.0, hip_offset(), PAPER_L1, PAPER_L2);
    let links = uniform_links();
    let m = RneaChain::leg(&l, &links).unwrap();
    let b = m.bodies();
    assert!(b[0].is_none() && b[1].is_some() && b[2].is_some() && b[3].is_none());
    let mut data = RneaData::new(&m);
    let env = RneaEnv {
        gravity: Vec3::new(0.0, -9.81, 0.0),
        ..Default::default()
    };
    let t = rnea(&m, &mut data, &[0.2, 0.3], &[0.0; 2], &[0.0; 2], &env)
        .unwrap()
        .to_vec();
    let d = LegDynamics::new(&l, links).unwrap();
    let g = d.gravity([0.2, 0.3], Vec2::new(0.0, -9.81));
    assert_relative_eq!(t[0], g[0], max_relative = 1e-13);
    assert_relative_eq!(t[1], g[1], max_relative = 1e-13);
    // Link 2 on the foot frame instead of the knee frame: wrong torques.
    let shifted = RneaChain::new(
        l.chain(),
        vec![
            None,
            Some(SpatialInertia::from_link(&links[0])),
            None,
            Some(SpatialInertia::from_link(&links[1])),
        ],
    )
    .unwrap();
    let mut ds = RneaData::new(&shifted);
    let ts = rnea(&shifted, &mut ds, &[0.2, 0.3], &[0.0; 2], &[0.0; 2], &env).unwrap();
    assert!((ts[0] - t[0]).abs() > 1e-4);
    // The base (the trunk) holds the leg's weight.
    let weight = (PAPER_M1 + PAPER_M2) * 9.81;
    assert_relative_eq!(
        data.base_force(),
        Vec3::new(0.0, weight, 0.0),
        epsilon = 1e-15
    );
}
