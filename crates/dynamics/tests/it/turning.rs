//! A turning trunk: the closed-form turning terms against the generic RNEA
//! with a turning base, against Lagrange's equations by finite differences,
//! and by an energy balance; the whole robot's balance with a turning trunk.

use super::*;
use tripod_dynamics::Yaw;

/// `R(psi) v`.
fn rot(psi: Real, v: Vec2) -> Vec2 {
    let (s, c) = psi.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Any yaw motion: any heading, rates up to 5 rad/s, accelerations up to
/// 30 rad/s^2.
pub(crate) fn yaw_strategy() -> impl Strategy<Value = Yaw> {
    (-3.2..3.2f64, -5.0..5.0f64, -30.0..30.0f64).prop_map(|(heading, rate, acc)| Yaw {
        heading,
        rate,
        acc,
    })
}

impl Rnea {
    /// The RNEA with the base turning as `yaw`: everything in base (trunk)
    /// axes, the world vectors `ab`, `g` and `foot` rotated in by `-psi`.
    pub(crate) fn tau_turning(
        &mut self,
        s: &JointState,
        yaw: Yaw,
        ab: Vec2,
        g: Vec2,
        foot: Vec2,
    ) -> [Real; 2] {
        let body = |v: Vec2| v3(rot(-yaw.heading, v));
        let env = RneaEnv {
            base: BaseMotion {
                linear_acceleration: body(ab),
                angular_velocity: Vec3::new(0.0, 0.0, yaw.rate),
                angular_acceleration: Vec3::new(0.0, 0.0, yaw.acc),
                ..Default::default()
            },
            gravity: body(g),
            tip: TipLoad {
                force: body(foot),
                moment: Vec3::zeros(),
            },
        };
        let t = rnea(&self.model, &mut self.data, &s.q, &s.qd, &s.qdd, &env).unwrap();
        [t[0], t[1]]
    }
}

/// [`torque_scale`] plus the turning's: the leg's inertia about the trunk's
/// centroid times `|psi''| + psi'^2 + 2 |psi'| |q'|`.
pub(crate) fn turn_scale(
    d: &LegDynamics,
    s: &JointState,
    yaw: Yaw,
    ab: Vec2,
    g: Vec2,
    foot: Vec2,
) -> Real {
    let [a, b] = d.links();
    let p = d.leg().params();
    let reach = d.leg().hip().norm() + p.l1 + p.l2 + a.com.norm() + b.com.norm();
    let inertia = a.inertia + b.inertia + (a.mass + b.mass) * reach * reach;
    let rates = yaw.acc.abs()
        + yaw.rate * yaw.rate
        + 2.0 * yaw.rate.abs() * (s.qd[0].abs() + s.qd[1].abs());
    torque_scale(d, s, ab, g, foot) + inertia * rates + (a.mass + b.mass) * reach * yaw.rate.abs()
}

/// The same leg with its mount turned by `psi` (the leg as the world sees it
/// when the trunk's heading is `psi`).
fn turned_leg(leg: &Leg, psi: Real) -> Leg {
    let mut p = *leg.params();
    p.mount += psi;
    Leg::new(p).unwrap()
}

proptest! {
    #![proptest_config(config(512))]

    /// The rigid-body closed form on a turning trunk equals the generic
    /// RNEA with a turning base (angular velocity `psi' z`, acceleration
    /// `psi'' z`, gravity, base acceleration and foot force rotated into
    /// the base's axes), to `1e-12` of the terms' size.
    #[test]
    fn rigid_body_turning_equals_rnea(
        (leg, links) in leg_strategy(1),
        s in joint_state_strategy(),
        yaw in yaw_strategy(),
        ab in vec2_strategy(5.0),
        g in gravity_strategy(),
        foot in vec2_strategy(10.0),
    ) {
        let d = LegDynamics::new(&leg, links).unwrap();
        let mut r = Rnea::new(&leg, &links);
        let t = d.torques_turning(TorqueModel::RigidBody, &s, yaw, ab, g, foot);
        let want = r.tau_turning(&s, yaw, ab, g, foot);
        assert_torques(t.total, want, turn_scale(&d, &s, yaw, ab, g, foot), 1e-12, "total");
        // The turning adds to the body part only.
        let flat = d.torques_turning(TorqueModel::RigidBody, &s, Yaw { heading: yaw.heading, ..Yaw::default() }, ab, g, foot);
        prop_assert_eq!(t.inertial, flat.inertial);
        prop_assert_eq!(t.coriolis, flat.coriolis);
        prop_assert_eq!(t.gravity, flat.gravity);
        prop_assert_eq!(t.foot, flat.foot);
        let turn = d.turning_terms(TorqueModel::RigidBody, s.q, s.qd).torque(yaw.rate, yaw.acc);
        for j in 0..2 {
            prop_assert_eq!(t.body[j], flat.body[j] + turn[j]);
        }
    }

    /// Each turning coefficient equals the RNEA with only its cause:
    /// `H_psi` at unit `psi''`, `k` at unit `psi'` with the joints still,
    /// and `c_psi psi'` the part of the RNEA at `(q', psi')` that neither
    /// alone gives.
    #[test]
    fn turning_coefficients_equal_rnea(
        (leg, links) in leg_strategy(1),
        s in joint_state_strategy(),
        rate in -5.0..5.0f64,
    ) {
        let d = LegDynamics::new(&leg, links).unwrap();
        let mut r = Rnea::new(&leg, &links);
        let z = Vec2::zeros();
        let c = d.turning_terms(TorqueModel::RigidBody, s.q, s.qd);
        let still = JointState { q: s.q, ..Default::default() };
        let moving = JointState { qdd: [0.0; 2], ..s };
        let unit = |rate: Real, acc: Real| Yaw { heading: 0.0, rate, acc };
        let scale = turn_scale(&d, &s, unit(rate, 1.0), z, z, z);
        assert_torques(c.h_psi, r.tau_turning(&still, unit(0.0, 1.0), z, z, z), scale, 1e-12, "H_psi");
        assert_torques(c.k, r.tau_turning(&still, unit(1.0, 0.0), z, z, z), scale, 1e-12, "k");
        let both = r.tau_turning(&moving, unit(rate, 0.0), z, z, z);
        let joints_only = r.tau_turning(&moving, unit(0.0, 0.0), z, z, z);
        let yaw_only = r.tau_turning(&still, unit(rate, 0.0), z, z, z);
        let cross = [0, 1].map(|j| both[j] - joints_only[j] - yaw_only[j]);
        let want = [c.c_psi[0] * rate, c.c_psi[1] * rate];
        assert_torques(want, cross, scale, 1e-12, "c_psi psi'");
        // c_psi q' = 0: the Coriolis torque of the turning does no work.
        let power = c.c_psi[0] * s.qd[0] + c.c_psi[1] * s.qd[1];
        prop_assert!(power.abs() <= 1e-12 * scale * (s.qd[0].abs() + s.qd[1].abs() + 1.0));
    }

    /// A trunk at heading `psi` (no turning rates) loads its legs exactly
    /// as a trunk at heading 0 whose legs are mounted `psi` further round:
    /// gravity, body acceleration and foot forces are rotated correctly,
    /// in both torque models, part by part.
    #[test]
    fn heading_is_a_turned_mount(
        (leg, links) in leg_strategy(1),
        s in joint_state_strategy(),
        psi in -3.2..3.2f64,
        ab in vec2_strategy(5.0),
        g in gravity_strategy(),
        foot in vec2_strategy(10.0),
        paper in any::<bool>(),
    ) {
        let model = if paper { TorqueModel::Paper } else { TorqueModel::RigidBody };
        let d = LegDynamics::new(&leg, links).unwrap();
        let dt = LegDynamics::new(&turned_leg(&leg, psi), links).unwrap();
        let yaw = Yaw { heading: psi, ..Yaw::default() };
        let a = d.torques_turning(model, &s, yaw, ab, g, foot);
        let b = dt.torques(model, &s, ab, g, foot);
        let scale = torque_scale(&d, &s, ab, g, foot);
        assert_torques(a.inertial, b.inertial, scale, 1e-12, "inertial");
        assert_torques(a.coriolis, b.coriolis, scale, 1e-12, "coriolis");
        assert_torques(a.gravity, b.gravity, scale, 1e-12, "gravity");
        assert_torques(a.body, b.body, scale, 1e-12, "body");
        assert_torques(a.foot, b.foot, scale, 1e-12, "foot");
        // The required wrench: the same force in {W} and the same moment.
        let wa = d.required_wrench_turning(&s, yaw, ab, g);
        let wb = dt.required_wrench(&s, ab, g);
        let p = d.leg().params();
        let reach = d.leg().hip().norm() + p.l1 + p.l2 + links[0].com.norm() + links[1].com.norm();
        let rates = s.qdd[0].abs() + s.qdd[1].abs() + (s.qd[0].abs() + s.qd[1].abs()).powi(2);
        let fs = (links[0].mass + links[1].mass) * (g.norm() + ab.norm() + reach * rates) + 1e-300;
        prop_assert!((wa.force - wb.force).norm() <= 1e-12 * fs);
        prop_assert!((wa.moment - wb.moment).abs() <= 1e-12 * (fs * reach + scale));
    }

    /// The paper's model has no turning; tripod's extension gives it the
    /// turning terms of the body its `M` describes, end-mass links
    /// (`LinkInertia::end_mass`): equal to the RNEA of those links.
    #[test]
    fn paper_turning_is_end_mass_rnea(
        (leg, links) in leg_strategy(1),
        s in joint_state_strategy(),
        yaw in yaw_strategy(),
    ) {
        let p = leg.params();
        let end = [
            LinkInertia::end_mass(links[0].mass, p.l1),
            LinkInertia::end_mass(links[1].mass, p.l2),
        ];
        let d = LegDynamics::new(&leg, links).unwrap();
        let de = LegDynamics::new(&leg, end).unwrap();
        let mut r = Rnea::new(&leg, &end);
        let z = Vec2::zeros();
        let flat = Yaw { heading: yaw.heading, ..Yaw::default() };
        let turn = [0, 1].map(|j| {
            d.torques_turning(TorqueModel::Paper, &s, yaw, z, z, z).body[j]
                - d.torques_turning(TorqueModel::Paper, &s, flat, z, z, z).body[j]
        });
        let still_joints = JointState { qdd: [0.0; 2], ..s };
        let want = [0, 1].map(|j| {
            r.tau_turning(&still_joints, yaw, z, z, z)[j] - r.tau_turning(&still_joints, flat, z, z, z)[j]
        });
        assert_torques(turn, want, turn_scale(&de, &s, yaw, z, z, z), 1e-12, "paper turning");
    }
}

/// A smooth turning motion: joint angles, the heading and the trunk's
/// position as sums of sinusoids (with a steady turn and climb), with
/// their first and second derivatives.
#[derive(Debug, Clone, Copy)]
struct Turning {
    amp: [Real; 2],
    w: [Real; 2],
    turn: [Real; 3], // heading amplitude, frequency, steady rate
    body: [Real; 3], // trunk amplitude, frequency, steady climb speed
}

impl Turning {
    fn joints(&self, t: Real) -> JointState {
        let f = |j: usize| {
            let (a, w) = (self.amp[j], self.w[j]);
            let x = w * t + j as Real;
            (a * x.sin(), a * w * x.cos(), -a * w * w * x.sin())
        };
        let (a, b) = (f(0), f(1));
        JointState {
            q: [a.0 + 0.4, b.0 + 0.9],
            qd: [a.1, b.1],
            qdd: [a.2, b.2],
        }
    }

    fn yaw(&self, t: Real) -> Yaw {
        let [a, w, r] = self.turn;
        Yaw {
            heading: a * (w * t).sin() + r * t,
            rate: a * w * (w * t).cos() + r,
            acc: -a * w * w * (w * t).sin(),
        }
    }

    /// Position, velocity, acceleration of the trunk's centroid in {W}.
    fn trunk(&self, t: Real) -> (Vec2, Vec2, Vec2) {
        let [a, w, v] = self.body;
        let (s, c) = (w * t).sin_cos();
        let (s2, c2) = (1.3 * w * t).sin_cos();
        (
            Vec2::new(a * s, v * t + a * c2),
            Vec2::new(a * w * c, v - 1.3 * a * w * s2),
            Vec2::new(-a * w * w * s, -1.69 * a * w * w * c2),
        )
    }
}

fn turning_strategy() -> impl Strategy<Value = Turning> {
    (
        prop::array::uniform2(0.1..1.0f64),
        prop::array::uniform2(0.5..4.0f64),
        (0.0..1.0f64, 0.5..4.0f64, -1.0..1.0f64),
        (0.0..0.05f64, 0.5..4.0f64, -0.1..0.1f64),
    )
        .prop_map(|(amp, w, turn, body)| Turning {
            amp,
            w,
            turn: [turn.0, turn.1, turn.2],
            body: [body.0, body.1, body.2],
        })
}

/// The legs' kinetic energy in the world, from each link's velocity
/// `v_b + R (J_k q' + psi' p_k^perp)` and rotation rate `psi' + j_k q'`
/// (not from `M`), at joint speeds `qd` (given separately so that Lagrange's
/// `dL/dq'` can vary them).
fn world_kinetic(d: &LegDynamics, q: [Real; 2], qd: [Real; 2], yaw: Yaw, vb: Vec2) -> Real {
    let coms = d.coms(q);
    let jacs = d.com_jacobians(q);
    let rates = [qd[0], qd[0] + qd[1]];
    let mut e = 0.0;
    for k in 0..2 {
        let link = &d.links()[k];
        let rel = jacs[k] * Vec2::new(qd[0], qd[1]) + perp_of(coms[k]) * yaw.rate;
        let v = vb + rot(yaw.heading, rel);
        let w = yaw.rate + rates[k];
        e += 0.5 * link.mass * v.norm_squared() + 0.5 * link.inertia * w * w;
    }
    e
}

fn perp_of(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The legs' potential energy in the world: `-sum m_k g . (p_b + R p_k)`.
fn world_potential(d: &LegDynamics, q: [Real; 2], heading: Real, pb: Vec2, g: Vec2) -> Real {
    let coms = d.coms(q);
    (0..2)
        .map(|k| -d.links()[k].mass * g.dot(&(pb + rot(heading, coms[k]))))
        .sum()
}

proptest! {
    #![proptest_config(config(48))]

    /// Lagrange's equations by finite differences: with the trunk's
    /// position and heading prescribed, `tau = d/dt dL/dq' - dL/dq` for
    /// `L = T - V` from link velocities and heights in the world. `L` is
    /// quadratic in `q'`, so `dL/dq'` by a central difference of step 1 is
    /// exact up to round-off; `d/dt` and `dL/dq` by five-point stencils
    /// (`h = 1e-3 s`, `1e-4 rad`). The closed form, all parts with the
    /// turning, agrees to `1e-7` of the torque scale (the stencils'
    /// round-off is about `1e-12 |L| / h`).
    #[test]
    fn turning_torques_satisfy_lagrange(
        (leg, links) in leg_strategy(1),
        m in turning_strategy(),
        t in 0.0..5.0f64,
        g in gravity_strategy(),
    ) {
        let d = LegDynamics::new(&leg, links).unwrap();
        let lagrangian = |q: [Real; 2], qd: [Real; 2], t: Real| {
            let (pb, vb, _) = m.trunk(t);
            let yaw = m.yaw(t);
            world_kinetic(&d, q, qd, yaw, vb) - world_potential(&d, q, yaw.heading, pb, g)
        };
        let s = m.joints(t);
        let (_, _, ab) = m.trunk(t);
        let yaw = m.yaw(t);
        let closed = d.torques_turning(TorqueModel::RigidBody, &s, yaw, ab, g, Vec2::zeros()).total;
        let scale = turn_scale(&d, &s, yaw, ab, g, Vec2::zeros())
            + (links[0].mass + links[1].mass) * 0.5;
        for i in 0..2 {
            let dl_dqd = |t: Real| {
                let s = m.joints(t);
                let mut up = s.qd;
                let mut down = s.qd;
                up[i] += 1.0;
                down[i] -= 1.0;
                (lagrangian(s.q, up, t) - lagrangian(s.q, down, t)) / 2.0
            };
            let dl_dq = deriv(|x| {
                let mut q = s.q;
                q[i] = x;
                lagrangian(q, s.qd, t)
            }, s.q[i], 1e-4);
            let tau = deriv(dl_dqd, t, 1e-3) - dl_dq;
            prop_assert!((tau - closed[i]).abs() <= 1e-7 * scale,
                "joint {}: Lagrange {tau:e}, closed form {:e}, scale {scale:e}", i + 1, closed[i]);
        }
    }

    /// The energy balance along a turning motion: the legs' kinetic plus
    /// potential energy in the world changes by the joint power plus the
    /// power of the trunk on the legs, `F_req . v_b + n_req psi'` (the
    /// closed form's required wrench: what the trunk must exert on the
    /// legs, moment about the centroid). Pointwise (five-point stencil,
    /// `h = 1e-4 s`, `1e-8`) and integrated over 1 s (composite Simpson,
    /// 2000 intervals, `1e-8` of the integrated power's size).
    #[test]
    fn turning_energy_balance(
        (leg, links) in leg_strategy(1),
        m in turning_strategy(),
        t0 in 0.0..5.0f64,
        g in gravity_strategy(),
    ) {
        let d = LegDynamics::new(&leg, links).unwrap();
        let energy = |t: Real| {
            let s = m.joints(t);
            let (pb, vb, _) = m.trunk(t);
            let yaw = m.yaw(t);
            world_kinetic(&d, s.q, s.qd, yaw, vb) + world_potential(&d, s.q, yaw.heading, pb, g)
        };
        let power = |t: Real| {
            let s = m.joints(t);
            let (_, vb, ab) = m.trunk(t);
            let yaw = m.yaw(t);
            let tau = d.torques_turning(TorqueModel::RigidBody, &s, yaw, ab, g, Vec2::zeros()).total;
            let w = d.required_wrench_turning(&s, yaw, ab, g);
            let joints = tau[0] * s.qd[0] + tau[1] * s.qd[1];
            let base = w.force.dot(&vb) + w.moment * yaw.rate;
            (joints + base, joints.abs() + base.abs())
        };
        let s = m.joints(t0);
        let yaw = m.yaw(t0);
        let (_, vb, ab) = m.trunk(t0);
        let rates = s.qd[0].abs() + s.qd[1].abs() + yaw.rate.abs() + vb.norm() * 10.0 + 1.0;
        let scale = turn_scale(&d, &s, yaw, ab, g, Vec2::zeros()) * rates;
        let (p0, _) = power(t0);
        let rate = deriv(energy, t0, 1e-4);
        prop_assert!((p0 - rate).abs() <= 1e-8 * scale, "power {p0:e}, energy rate {rate:e}, scale {scale:e}");

        let n = 2000;
        let h = 1.0 / n as Real;
        let (mut integral, mut size) = (0.0, 0.0);
        for k in 0..=n {
            let wk = if k == 0 || k == n { 1.0 } else if k % 2 == 1 { 4.0 } else { 2.0 };
            let (p, a) = power(t0 + k as Real * h);
            integral += wk * p;
            size += wk * a;
        }
        integral *= h / 3.0;
        size *= h / 3.0;
        let change = energy(t0 + 1.0) - energy(t0);
        prop_assert!((integral - change).abs() <= 1e-8 * (size + scale),
            "integrated power {integral:e}, energy change {change:e}, size {size:e}");
    }
}
