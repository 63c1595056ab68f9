use super::*;

fn run(
    legs: &[Leg; LEGS],
    params: &DynamicsParams,
    s: &Motion,
) -> (DynamicsModel, DynamicsData, RobotTorques) {
    let model = DynamicsModel::new(legs, params).unwrap();
    let mut data = DynamicsData::new();
    let mut out = RobotTorques::default();
    robot_torques(&model, &mut data, &s.state(&model), &mut out).unwrap();
    (model, data, out)
}

/// A force scale for the whole robot.
fn force_scale(model: &DynamicsModel, s: &Motion, out: &RobotTorques) -> Real {
    let g = model.params().gravity;
    let mut f = model.params().trunk.mass * (g.norm() + s.body_acceleration.norm());
    for (leg, js) in model.legs().iter().zip(&s.joints) {
        let reach = leg.leg().hip().norm()
            + leg.leg().params().l1
            + leg.leg().params().l2
            + leg.links()[0].com.norm()
            + leg.links()[1].com.norm();
        let rates = js.qdd[0].abs() + js.qdd[1].abs() + (js.qd[0].abs() + js.qd[1].abs()).powi(2);
        f += leg.mass() * (g.norm() + s.body_acceleration.norm() + reach * rates);
    }
    f + out.feet.iter().map(|f| f.norm()).sum::<Real>() + 1e-300
}

proptest! {
    #![proptest_config(config(256))]

    /// The foot forces satisfy the whole robot's equations of motion,
    /// checked through the RNEA: with each support foot's force as the
    /// chain's tip load, the forces the three legs exert back on the
    /// trunk (minus their base wrenches) must accelerate the trunk,
    /// `sum_i f_base_i = m_t (g - a_b)`, and exert no moment about its
    /// centroid (the trunk does not turn). The RNEA's joint torques
    /// with those tip loads are the tick's totals.
    #[test]
    fn foot_forces_balance_the_robot_via_rnea(
        (legs, params) in robot_strategy(),
        s in robot_state_strategy(),
    ) {
        let (model, _, out) = run(&legs, &params, &s);
        let g = params.gravity;
        let (mut force, mut moment) = (Vec3::zeros(), 0.0);
        let fs = force_scale(&model, &s, &out);
        let reach = model.legs().iter().map(|l| l.leg().hip().norm() + l.leg().params().l1 + l.leg().params().l2).fold(0.0, Real::max);
        for i in 0..LEGS {
            let mut r = Rnea::new(&legs[i], &params.links[i]);
            let tau = r.tau(&s.joints[i], s.body_acceleration, g, out.feet[i]);
            force += r.data.base_force();
            moment += r.data.base_moment().z;
            if params.model == TorqueModel::RigidBody {
                let d = &model.legs()[i];
                let scale = torque_scale(d, &s.joints[i], s.body_acceleration, g, out.feet[i]);
                assert_torques(out.legs[i].total, tau, scale, 1e-12, "total vs rnea");
            }
            if !s.support[i] {
                prop_assert_eq!(out.feet[i], Vec2::zeros());
            }
        }
        let trunk = v3(g - s.body_acceleration) * params.trunk.mass;
        prop_assert!((force - trunk).norm() <= 1e-12 * fs, "force {force:?} vs {trunk:?}");
        prop_assert!(moment.abs() <= 1e-12 * fs * reach, "moment {moment:e}");
        prop_assert!(out.residual.force.norm() <= 1e-12 * fs);
        prop_assert!(out.residual.moment.abs() <= 1e-12 * fs * reach);
    }

    /// The required wrench is the rate of the whole robot's momentum:
    /// along a smooth motion of trunk and joints, central differences
    /// (h = 1e-5 s) of the linear momentum and of the angular momentum
    /// about the world origin (from link velocities, not
    /// accelerations) equal the foot forces plus the weight, and their
    /// moments plus the weight's.
    #[test]
    fn foot_forces_are_momentum_rate(
        (legs, params) in robot_strategy(),
        amp in prop::array::uniform::<_, LEGS>(0.1..0.8f64),
        w in 0.5..3.0f64,
        t in 0.0..4.0f64,
        support in support_strategy(),
    ) {
        let model = DynamicsModel::new(&legs, &params).unwrap();
        let mut data = DynamicsData::new();
        let g = params.gravity;
        let joint = |i: usize, t: Real| {
            let (a, k) = (amp[i], w * (1.0 + 0.3 * i as Real));
            let ph = i as Real;
            JointState {
                q: [a * (k * t + ph).sin(), 0.7 + a * (1.3 * k * t).cos()],
                qd: [a * k * (k * t + ph).cos(), -a * 1.3 * k * (1.3 * k * t).sin()],
                qdd: [-a * k * k * (k * t + ph).sin(), -a * 1.69 * k * k * (1.3 * k * t).cos()],
            }
        };
        let body = |t: Real| {
            let p = Vec2::new(0.02 * (w * t).sin(), 0.01 * t + 0.03 * (0.7 * w * t).cos());
            let v = Vec2::new(0.02 * w * (w * t).cos(), 0.01 - 0.03 * 0.7 * w * (0.7 * w * t).sin());
            let a = Vec2::new(-0.02 * w * w * (w * t).sin(), -0.03 * 0.49 * w * w * (0.7 * w * t).cos());
            (p, v, a)
        };
        // Momentum and angular momentum about the world origin.
        let momentum = |t: Real| {
            let (pb, vb, _) = body(t);
            let mt = params.trunk.mass;
            let (mut p, mut l) = (vb * mt, mt * (pb.x * vb.y - pb.y * vb.x));
            for (i, leg) in model.legs().iter().enumerate() {
                let s = joint(i, t);
                let rates = [s.qd[0], s.qd[0] + s.qd[1]];
                let (coms, jacs) = (leg.coms(s.q), leg.com_jacobians(s.q));
                for k in 0..2 {
                    let link = &leg.links()[k];
                    let x = pb + coms[k];
                    let v = vb + jacs[k] * Vec2::new(s.qd[0], s.qd[1]);
                    p += v * link.mass;
                    l += link.mass * (x.x * v.y - x.y * v.x) + link.inertia * rates[k];
                }
            }
            (p, l)
        };
        let (pb, _, ab) = body(t);
        let state = Motion { joints: std::array::from_fn(|i| joint(i, t)), body_acceleration: ab, support };
        let mut out = RobotTorques::default();
        robot_torques(&model, &mut data, &state.state(&model), &mut out).unwrap();
        let h = 1e-4;
        let dp = Vec2::new(deriv(|t| momentum(t).0.x, t, h), deriv(|t| momentum(t).0.y, t, h));
        let dl = deriv(|t| momentum(t).1, t, h);
        // External forces: feet and weight; moments about the origin.
        let m = model.total_mass();
        let mut f = g * m;
        let mut n = 0.0;
        for i in 0..LEGS {
            let x = pb + model.legs()[i].leg().foot(state.joints[i].q);
            n += x.x * out.feet[i].y - x.y * out.feet[i].x;
            f += out.feet[i];
        }
        let mut weight_moment = params.trunk.mass * (pb.x * g.y - pb.y * g.x);
        for (i, leg) in model.legs().iter().enumerate() {
            let coms = leg.coms(state.joints[i].q);
            for k in 0..2 {
                let x = pb + coms[k];
                weight_moment += leg.links()[k].mass * (x.x * g.y - x.y * g.x);
            }
        }
        n += weight_moment;
        let fs = force_scale(&model, &state, &out);
        let reach = pb.norm() + model.legs().iter().map(|l| {
            l.leg().hip().norm() + l.leg().params().l1 + l.leg().params().l2 + l.links()[1].com.norm()
        }).fold(0.0, Real::max);
        // Five-point stencil, h = 1e-4 s: frequencies up to 1.3 * 1.6 w
        // <= 6.3 rad/s make the truncation h^4 / 30 * 6.3^4 ~ 5e-15 of
        // the force scale (which holds m w reach), the round-off
        // ~ 1.5 eps |P| / h ~ 3e-12 of it: 1e-9 is ample.
        prop_assert!((dp - f).norm() <= 1e-9 * fs, "dP/dt {dp:?} vs {f:?}");
        prop_assert!((dl - n).abs() <= 1e-9 * fs * reach, "dL/dt {dl:e} vs {n:e}");
    }

    /// `MinTorque` never gives a larger torque cost than `MinNorm`, and
    /// it is a minimum: moving along any free internal force raises it.
    #[test]
    fn min_torque_beats_min_norm(
        (legs, params) in robot_strategy(),
        s in robot_state_strategy(),
        dir in prop::array::uniform::<_, { 2 * LEGS }>(-1.0..1.0f64),
    ) {
        let mut p = params.clone();
        p.reactions = ReactionRule::MinNorm;
        let (_, data, norm) = run(&legs, &p, &s);
        p.reactions = ReactionRule::MinTorque;
        let (_, _, torque) = run(&legs, &p, &s);
        let problem = data.problem();
        let c_norm = problem.torque_cost(&norm.feet);
        let c_torque = problem.torque_cost(&torque.feet);
        prop_assert!(c_torque <= c_norm * (1.0 + 1e-12) + 1e-300, "{c_torque:e} > {c_norm:e}");
        // The support legs' squared totals are the cost.
        let total: Real = (0..LEGS).filter(|&i| s.support[i])
            .map(|i| torque.legs[i].total.iter().map(|t| t * t).sum::<Real>()).sum();
        prop_assert!((total - c_torque).abs() <= 1e-12 * c_norm.max(1e-300) + 1e-30);
        // A free internal force: project a random direction onto the
        // null space of the balance (sum F = 0, sum p x F = 0).
        let idx: Vec<usize> = (0..LEGS).filter(|&i| s.support[i]).collect();
        let mut df = [Vec2::zeros(); LEGS];
        for (k, &i) in idx.iter().enumerate() {
            df[i] = Vec2::new(dir[2 * k], dir[2 * k + 1]);
        }
        for _ in 0..3 {
            // Alternate projections converge to the intersection.
            let mean = idx.iter().map(|&i| df[i]).sum::<Vec2>() / idx.len() as Real;
            for &i in &idx { df[i] -= mean; }
            let pos: Vec<Vec2> = idx.iter().map(|&i| problem.feet[i].position).collect();
            let c = pos.iter().sum::<Vec2>() / pos.len() as Real;
            let perp: Vec<Vec2> = pos.iter().map(|p| Vec2::new(-(p.y - c.y), p.x - c.x)).collect();
            let mom: Real = idx.iter().zip(&perp).map(|(&i, q)| q.dot(&df[i])).sum();
            let nn: Real = perp.iter().map(|q| q.norm_squared()).sum();
            for (&i, q) in idx.iter().zip(&perp) { df[i] -= q * (mom / nn); }
        }
        let scale = 1e-3 * torque.feet.iter().map(|f| f.norm()).sum::<Real>().max(1e-6);
        for sign in [-1.0, 1.0] {
            let moved: [Vec2; LEGS] = std::array::from_fn(|i| torque.feet[i] + df[i] * (sign * scale));
            prop_assert!(problem.residual(&moved).force.norm() <= 1e-9 * scale + 1e-12 * force_scale_of(problem));
            prop_assert!(problem.torque_cost(&moved) >= c_torque * (1.0 - 1e-12) - 1e-300);
        }
    }

    /// The split sums to the total, leg by leg, and each leg's parts in
    /// the tick are the standalone closed form's with the tick's foot
    /// force.
    #[test]
    fn split_sums_to_total(
        (legs, params) in robot_strategy(),
        s in robot_state_strategy(),
    ) {
        let (model, _, out) = run(&legs, &params, &s);
        for i in 0..LEGS {
            let t = &out.legs[i];
            let sum = t.sum();
            for j in 0..2 {
                let mag = t.inertial[j].abs() + t.coriolis[j].abs() + t.gravity[j].abs()
                    + t.body[j].abs() + t.foot[j].abs();
                prop_assert!((sum[j] - t.total[j]).abs() <= 1e-15 * mag);
            }
            let alone = model.legs()[i].torques(params.model, &s.joints[i], s.body_acceleration, params.gravity, out.feet[i]);
            prop_assert_eq!(&alone, t);
        }
    }

    /// faer's in-place solver and the closed-form one give the same
    /// forces, for two and three feet and both rules.
    #[test]
    fn faer_agrees_with_closed_form(
        (legs, params) in robot_strategy(),
        s in robot_state_strategy(),
    ) {
        for rule in [ReactionRule::MinNorm, ReactionRule::MinTorque] {
            let mut p = params.clone();
            p.reactions = rule;
            let (model, data, a) = run(&legs, &p, &s);
            let b = FaerReactionSolver::new().solve(rule, data.problem());
            let fs = force_scale(&model, &s, &a);
            for i in 0..LEGS {
                prop_assert!((a.feet[i] - b.forces[i]).norm() <= 1e-12 * fs,
                    "{rule:?}, foot {}: {:?} vs {:?}", i + 1, a.feet[i], b.forces[i]);
            }
        }
    }
}

fn force_scale_of(p: &ReactionProblem) -> Real {
    p.required.force.norm() + 1e-300
}

fn paper_state(support: [bool; LEGS]) -> Motion {
    Motion {
        joints: [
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
        ],
        body_acceleration: Vec2::new(0.0, 0.2),
        support,
    }
}

/// One foot: the force balance is met exactly and the moment it cannot
/// supply is the residual; no foot: everything is residual; `None`:
/// no forces whatever the support.
#[test]
fn one_foot_none_and_no_foot() {
    let legs = paper_legs();
    for reactions in [ReactionRule::MinNorm, ReactionRule::MinTorque] {
        let params = paper_params(TorqueModel::RigidBody, reactions, uniform_links());
        let s = paper_state([false, false, true]);
        {
            let (_, data, out) = run(&legs, &params, &s);
            let oracle = FaerReactionSolver::new().solve(reactions, data.problem());
            assert_relative_eq!(oracle.forces[2], out.feet[2], max_relative = 1e-14);
            assert_relative_eq!(out.feet[2], out.required.force, max_relative = 1e-15);
            assert_eq!(out.feet[0], Vec2::zeros());
            assert!(out.residual.force.norm() < 1e-15);
            let p = data.problem().feet[2].position;
            let want = out.required.moment - (p.x * out.feet[2].y - p.y * out.feet[2].x);
            assert_relative_eq!(out.residual.moment, want, max_relative = 1e-12);
            assert!(
                out.residual.moment.abs() > 1e-4,
                "a single foot cannot balance this"
            );
        }
        let (_, _, out) = run(&legs, &params, &paper_state([false; LEGS]));
        assert_eq!(out.feet, [Vec2::zeros(); LEGS]);
        assert_eq!(out.residual, out.required);
    }
    let params = paper_params(TorqueModel::RigidBody, ReactionRule::None, uniform_links());
    let (_, _, out) = run(&legs, &params, &paper_state([true; LEGS]));
    assert_eq!(out.feet, [Vec2::zeros(); LEGS]);
    assert_eq!(out.residual, out.required);
    for t in &out.legs {
        assert_eq!(t.foot, [0.0; 2]);
    }
}

/// Two feet at one point act as one foot sharing the force.
#[test]
fn coincident_feet_share_the_force() {
    let feet = FootInput {
        position: Vec2::new(0.1, 0.05),
        jacobian: Matrix2::new(0.01, 0.02, 0.03, 0.05),
        torque: [0.01, 0.02],
    };
    let p = ReactionProblem {
        required: Wrench {
            force: Vec2::new(0.3, 1.0),
            moment: 0.02,
        },
        support: [true, true, false],
        feet: [feet, feet, FootInput::default()],
        load: [1.0; LEGS],
    };
    for rule in [ReactionRule::MinNorm, ReactionRule::MinTorque] {
        let a = solve_reactions(rule, &p).unwrap();
        let b = FaerReactionSolver::new().solve(rule, &p);
        assert_eq!(a, b);
        assert_relative_eq!(a.forces[0], Vec2::new(0.15, 0.5), max_relative = 1e-15);
        assert_eq!(a.forces[0], a.forces[1]);
        assert!(a.residual.force.norm() < 1e-15);
        assert_relative_eq!(
            a.residual.moment,
            0.02 - (0.1 * 1.0 - 0.05 * 0.3),
            max_relative = 1e-12
        );
    }
}

/// Two straight legs lying along the line between their feet: the
/// squeeze between the feet costs no torque, so `MinTorque` cannot fix
/// it and falls back to the smallest forces, in both solvers, without
/// NaN.
#[test]
fn singular_legs_along_the_foot_line_fall_back_to_min_norm() {
    let legs = [
        leg(1, 0.0, hip_offset(), PAPER_L1, PAPER_L2),
        leg(2, 180.0, hip_offset(), PAPER_L1, PAPER_L2),
        leg(3, 270.0, hip_offset(), PAPER_L1, PAPER_L2),
    ];
    let s = Motion {
        joints: [
            JointState {
                q: [0.0, 0.0],
                ..Default::default()
            },
            JointState {
                q: [0.0, 0.0],
                ..Default::default()
            },
            JointState {
                q: [0.2, 0.9],
                ..Default::default()
            },
        ],
        body_acceleration: Vec2::new(0.1, 0.3),
        support: [true, true, false],
    };
    let mut params = paper_params(
        TorqueModel::RigidBody,
        ReactionRule::MinNorm,
        uniform_links(),
    );
    let (_, _, norm) = run(&legs, &params, &s);
    params.reactions = ReactionRule::MinTorque;
    let (_, data, t) = run(&legs, &params, &s);
    let oracle = FaerReactionSolver::new().solve(params.reactions, data.problem());
    for i in 0..LEGS {
        assert_relative_eq!(t.feet[i], norm.feet[i], epsilon = 1e-15);
        assert_relative_eq!(oracle.forces[i], norm.feet[i], epsilon = 1e-15);
    }
}

/// Three feet with a singular, aligned pair: the rank-deficient branch
/// of both three-foot solvers (SVD) gives the same balanced forces.
#[test]
fn three_feet_rank_deficient_solvers_agree() {
    let feet = [
        FootInput {
            position: Vec2::new(0.2, 0.0),
            jacobian: Matrix2::new(0.0, 0.0, 0.1, 0.06),
            torque: [0.01, -0.02],
        },
        FootInput {
            position: Vec2::new(-0.2, 0.0),
            jacobian: Matrix2::new(0.0, 0.0, -0.1, -0.06),
            torque: [0.03, 0.01],
        },
        FootInput {
            position: Vec2::new(0.0, -0.15),
            jacobian: Matrix2::new(0.08, 0.03, 0.01, 0.05),
            torque: [-0.02, 0.005],
        },
    ];
    let p = ReactionProblem {
        required: Wrench {
            force: Vec2::new(0.2, 1.3),
            moment: 0.01,
        },
        support: [true; LEGS],
        feet,
        load: [1.0; LEGS],
    };
    let a = solve_reactions(ReactionRule::MinTorque, &p).unwrap();
    let b = FaerReactionSolver::new().solve(ReactionRule::MinTorque, &p);
    for i in 0..LEGS {
        assert_relative_eq!(a.forces[i], b.forces[i], epsilon = 1e-13);
    }
    assert!(a.residual.force.norm() < 1e-14 && a.residual.moment.abs() < 1e-14);
    let n = solve_reactions(ReactionRule::MinNorm, &p).unwrap();
    assert!(p.torque_cost(&a.forces) <= p.torque_cost(&n.forces));
}

/// The paper's robot at rest on two feet: the feet carry the weight.
#[test]
fn paper_robot_at_rest_carries_its_weight() {
    let legs = paper_legs();
    let params = paper_params(TorqueModel::Paper, ReactionRule::MinTorque, uniform_links());
    let mut s = paper_state([true, false, true]);
    for j in &mut s.joints {
        j.qd = [0.0; 2];
        j.qdd = [0.0; 2];
    }
    s.body_acceleration = Vec2::zeros();
    let (model, _, out) = run(&legs, &params, &s);
    let lift = out.feet[0] + out.feet[2];
    assert_relative_eq!(
        lift,
        Vec2::new(0.0, model.total_mass() * 9.81),
        epsilon = 1e-15
    );
}

/// The tick allocates nothing after set-up, with any model, rule and
/// support; neither do the RNEA and the standalone solver.
#[test]
fn tick_allocates_nothing() {
    let legs = paper_legs();
    for reactions in [
        ReactionRule::MinNorm,
        ReactionRule::MinTorque,
        ReactionRule::None,
    ] {
        for model_kind in [TorqueModel::RigidBody, TorqueModel::Paper] {
            {
                let params = paper_params(model_kind, reactions, uniform_links());
                let model = DynamicsModel::new(&legs, &params).unwrap();
                let mut data = DynamicsData::new();
                let mut out = RobotTorques::default();
                let supports = [
                    [true, true, true],
                    [false, true, true],
                    [true, false, true],
                    [false, false, true],
                    [false; LEGS],
                ];
                let allocations = allocation_counter::measure(|| {
                    for support in supports {
                        robot_torques(
                            &model,
                            &mut data,
                            &paper_state(support).state(&model),
                            &mut out,
                        )
                        .unwrap();
                    }
                })
                .count_total;
                assert_eq!(allocations, 0, "{reactions:?} {model_kind:?}");
            }
        }
    }
    let l = &legs[0];
    let m = RneaChain::leg(l, &uniform_links()).unwrap();
    let mut d = RneaData::new(&m);
    let env = RneaEnv::default();
    let allocations = allocation_counter::measure(|| {
        rnea(&m, &mut d, &[0.1, 0.2], &[0.3, 0.4], &[0.5, 0.6], &env).unwrap();
    })
    .count_total;
    assert_eq!(allocations, 0, "rnea");
    // The counter does count.
    let allocations = allocation_counter::measure(|| {
        let v = std::hint::black_box(vec![1u8; 16]);
        drop(v);
    })
    .count_total;
    assert_eq!(allocations, 1);
}
