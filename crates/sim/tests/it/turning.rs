//! The control tick on a turning path (issue 12): the gait's heading reaches
//! the dynamics, and the whole robot's energy balance holds along a turning
//! cycle.

use tripod_config::parse;
use tripod_geometry::{LEGS, Real, Vec2};
use tripod_sim::{Controller, Tick, TickData, tick};

const ARC90: &str = include_str!("../../../../configs/hazra-hui-arc90.toml");
const SPOT: &str = include_str!("../../../../configs/hazra-hui-spot.toml");

fn rot(psi: Real, v: Vec2) -> Vec2 {
    let (s, c) = psi.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The whole robot's kinetic plus potential energy in the world: the trunk
/// (`m_t |v_b|^2 / 2 + I_t psi'^2 / 2 - m_t g . p_b`) and every link, its
/// centre moving at `v_b + R (J_k q' + psi' p_k^perp)` and turning at
/// `psi' + (q1' or q1' + q2')`, from the tick's gait sample alone.
fn energy(ctrl: &Controller, t: &Tick) -> Real {
    let p = ctrl.dynamics().params();
    let g = p.gravity;
    let s = &t.gait;
    let (psi, w) = (s.heading, s.heading_rate);
    let (pb, vb) = (s.body.xy(), s.body_vel);
    let mut e = 0.5 * p.trunk.mass * vb.norm_squared() + 0.5 * p.trunk.inertia * w * w
        - p.trunk.mass * g.dot(&pb);
    for (i, leg) in ctrl.dynamics().legs().iter().enumerate() {
        let l = &s.legs[i];
        let coms = leg.coms(l.pose.q);
        let jacs = leg.com_jacobians(l.pose.q);
        let rates = [l.qd[0], l.qd[0] + l.qd[1]];
        for k in 0..2 {
            let link = &leg.links()[k];
            let rel = jacs[k] * Vec2::new(l.qd[0], l.qd[1]) + perp(coms[k]) * w;
            let v = vb + rot(psi, rel);
            let om = w + rates[k];
            e += 0.5 * link.mass * v.norm_squared() + 0.5 * link.inertia * om * om
                - link.mass * g.dot(&(pb + rot(psi, coms[k])));
        }
    }
    e
}

/// The joints' power `sum tau . q'`: the only power into the robot, since
/// the wall's forces act on feet that do not move.
fn power(t: &Tick) -> (Real, Real) {
    let mut p = 0.0;
    let mut size = 0.0;
    for i in 0..LEGS {
        for j in 0..2 {
            let x = t.torques.legs[i].total[j] * t.gait.legs[i].qd[j];
            p += x;
            size += x.abs();
        }
    }
    (p, size)
}

/// Along a turning cycle (the 90-degree arc's second cycle and the spot
/// turn), with the feet's reactions from the config's rule, the rate of
/// change of the whole robot's energy in the world equals the joints'
/// power: pointwise by central differences inside each stage, and
/// integrated over each stage (Simpson, 1 ms).
#[test]
fn the_whole_robot_energy_balance_holds_along_a_turning_cycle() {
    for (name, text, cycles, c) in [("arc90", ARC90, 10, 1usize), ("spot", SPOT, 1, 0)] {
        let cfg = parse(name, text).unwrap();
        let ctrl =
            Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, cycles).unwrap();
        assert!(ctrl.gait().turns());
        let mut data = TickData::new();
        let at = |data: &mut TickData, t: Real| {
            let mut out = Tick::default();
            tick(&ctrl, data, t, &mut out).unwrap();
            out
        };
        let stage = ctrl.gait().stage_time();
        let mut turned: Real = 0.0;
        for k in 0..LEGS {
            let t0 = (LEGS * c + k) as Real * stage;
            // Pointwise, away from the stage's ends and the LSPB's blend
            // boundaries (where accelerations, so the power, step).
            let h = 1e-4;
            for frac in [0.2, 0.5, 0.8] {
                let t = t0 + frac * stage;
                let (a, b, m) = (at(&mut data, t - h), at(&mut data, t + h), at(&mut data, t));
                let rate = (energy(&ctrl, &b) - energy(&ctrl, &a)) / (2.0 * h);
                let (p, size) = power(&m);
                assert!(
                    (rate - p).abs() < 1e-6 * size.max(1e-9),
                    "{name} t = {t}: energy rate {rate:e}, joint power {p:e}"
                );
                turned = turned.max(m.gait.heading_rate.abs());
            }
            // Integrated over the stage: Simpson on 1 ms, the energy
            // change at its ends (the power is smooth inside a stage but
            // for the LSPB's blend steps, so the rule is O(dt^2) there).
            let n = 2000;
            let dt = stage / n as Real;
            let (mut work, mut size) = (0.0, 0.0);
            for j in 0..=n {
                let w = if j == 0 || j == n {
                    1.0
                } else if j % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let t = (t0 + j as Real * dt).min(t0 + stage * (1.0 - 1e-12));
                let (p, s) = power(&at(&mut data, t));
                work += w * p;
                size += w * s;
            }
            work *= dt / 3.0;
            size *= dt / 3.0;
            let e0 = energy(&ctrl, &at(&mut data, t0));
            let e1 = energy(&ctrl, &at(&mut data, t0 + stage * (1.0 - 1e-12)));
            assert!(
                (work - (e1 - e0)).abs() < 1e-4 * size,
                "{name} stage {}: work {work:e}, energy change {:e}, size {size:e}",
                k + 1,
                e1 - e0
            );
        }
        assert!(turned > 1e-3, "{name}: the trunk turns ({turned} rad/s)");
    }
}

/// The heading reaches the dynamics: the same tick with the trunk's turning
/// removed gives other torques.
#[test]
fn the_heading_reaches_the_dynamics() {
    let cfg = parse("arc90", ARC90).unwrap();
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 10).unwrap();
    let mut data = TickData::new();
    let mut out = Tick::default();
    tick(&ctrl, &mut data, 31.0, &mut out).unwrap();
    assert!(out.gait.heading > 0.5);
    let mut st = tripod_dynamics::RobotState::default();
    for i in 0..LEGS {
        st.poses[i] = out.gait.legs[i].pose;
        st.rates[i] = tripod_kinematics::JointRates {
            qd: out.gait.legs[i].qd,
            qdd: out.gait.legs[i].qdd,
        };
        st.support[i] = out.gait.legs[i].phase == tripod_gait::Phase::Support;
    }
    st.body_acceleration = out.gait.body_acc;
    let mut ws = tripod_dynamics::DynamicsData::default();
    let mut straight = tripod_dynamics::RobotTorques::default();
    tripod_dynamics::robot_torques(ctrl.dynamics(), &mut ws, &st, &mut straight).unwrap();
    let differs =
        (0..LEGS).any(|i| (straight.legs[i].total[0] - out.torques.legs[i].total[0]).abs() > 1e-6);
    assert!(differs, "the torques ignore the heading");
}

/// On a path the tick still allocates nothing (the path, heading and
/// footholds are planned once, in `Controller::new`): the arc, the spot turn
/// and a spline.
#[test]
fn a_turning_tick_allocates_nothing() {
    let spline = ARC90.replace(
        "kind = \"arc\"\n# Leaves the start's CG along +y (default: gait.direction).\ndirection = [0.0, 1.0]\nradius = 0.190985931710274   # 0.6 / pi: the quarter circle is 0.3 m long\nsweep_deg = 90.0\nturn = \"left\"",
        "kind = \"spline\"\npoints = [[-0.02, 0.06], [-0.03, 0.12]]",
    );
    for (name, text, cycles) in [
        ("arc90", ARC90.to_string(), 10),
        ("spot", SPOT.to_string(), 1),
        ("spline", spline, 3),
    ] {
        let cfg = parse(name, &text).unwrap();
        assert!(cfg.gait.path.is_some());
        let ctrl =
            Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, cycles).unwrap();
        let mut data = TickData::new();
        let mut out = Tick::default();
        tick(&ctrl, &mut data, 0.0, &mut out).unwrap();
        let end = ctrl.gait().duration();
        let n = allocation_counter::measure(|| {
            for k in 0..=2000 {
                tick(&ctrl, &mut data, end * k as Real / 2000.0, &mut out).unwrap();
            }
        })
        .count_total;
        assert_eq!(n, 0, "{name}: {n} allocations in 2001 ticks");
    }
}
