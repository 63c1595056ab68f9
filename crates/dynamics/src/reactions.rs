//! The wall's forces on the support feet, from the whole robot's planar
//! equations of motion (see [`ReactionProblem`]).

use crate::{Error, ReactionRule, Real, Vec2};
use nalgebra::{Matrix6, Matrix6x3, SMatrix, SVD, SVector, Vector2, Vector3, Vector6};
use tripod_geometry::{LEGS, Matrix2, cross, perp};

/// A planar force and the moment about `+z` that goes with it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force, N.
    pub force: Vec2,
    /// Moment about `+z`, N m (about the point its user names).
    pub moment: Real,
}

impl Wrench {
    /// Whether both parts are finite.
    pub fn is_finite(&self) -> bool {
        self.force.x.is_finite() && self.force.y.is_finite() && self.moment.is_finite()
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    fn add_assign(&mut self, o: Wrench) {
        *self = *self + o;
    }
}

/// What the reaction rules need to know of one foot.
///
/// # Frames
/// `position` is in the body frame `{B}` (relative to the trunk's centroid);
/// `jacobian` maps joint rates to foot velocity in `{B}` axes (the whole
/// problem, forces included, is in `{B}` axes; [`crate::robot_torques`]
/// rotates its forces to `{W}`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootInput {
    /// The foot, m, in `{B}`.
    pub position: Vec2,
    /// The foot's Jacobian `d foot / d q`, m/rad, columns `[hip, knee]`.
    pub jacobian: Matrix2,
    /// The leg's joint torques without the foot's part (`M q'' + H + G + B
    /// a_b`), N m, `[hip, knee]`.
    pub torque: [Real; 2],
}

impl Default for FootInput {
    fn default() -> Self {
        Self {
            position: Vec2::zeros(),
            jacobian: Matrix2::zeros(),
            torque: [0.0; 2],
        }
    }
}

/// The whole robot's balance at one instant.
///
/// With `n` feet on the wall the unknowns are the `2n` components of their
/// forces `F_i` and the equations are the three of planar balance: the
/// forces sum to the required force and their moments (about the trunk's
/// centroid) to the required moment:
///
/// ```text
/// sum_i F_i = f_req,   sum_i p_i x F_i = n_req        (A F = b, A is 3 x 2n)
/// ```
///
/// * `n = 2` (the paper's support phase): 4 unknowns, 3 equations, one free
///   internal force (the two feet squeezing or pulling apart along the line
///   between them). [`ReactionRule::MinNorm`] takes the smallest forces,
///   [`ReactionRule::MinTorque`] the smallest sum of squared joint torques
///   of the support legs, `sum_i |tau0_i - J_i^T F_i|^2`, subject to
///   balance.
/// * `n = 3` (a gait with three feet down; tripod's own gait never has
///   them): 6 unknowns, 3 free; the same two rules.
/// * `n = 1`: 2 unknowns, 3 equations. The force balance is met exactly
///   (`F = f_req`, the only force that moves the robot's centre of mass as
///   prescribed) and the moment the point foot cannot supply is reported as
///   the residual. This is the least-squares solution with the force
///   equations weighted infinitely; any finite weighting would need an
///   arbitrary length to compare newtons with newton-metres.
/// * Several feet at one point (closer than `1e-9` of their distance from
///   the centroid): as one foot, the force shared equally.
/// * `n = 0`, or [`ReactionRule::None`]: no forces; the whole required
///   wrench is the residual.
///
/// When the torque cost does not fix the internal force (support legs at a
/// singularity, the foot force along a straight leg costing no torque), the
/// free part is taken as small as possible, i.e. the minimum-norm minimiser.
///
/// # Load-share weights
/// Each support foot has a weight `w_i` in `[0, 1]` ([`ReactionProblem::load`]).
/// `w_i = 0` is exactly a foot off the wall; all weights 1 give the rules
/// above, bit for bit. In between:
/// * [`ReactionRule::MinNorm`] minimises `sum_i |F_i|^2 / w_i`, which gives
///   `F_i = w_i (f_req / W + q_i^perp n'_req / S)` with `W = sum w_i`, `q_i`
///   the foot's position relative to the weighted mean `sum w_i p_i / W`,
///   `S = sum w_i |q_i|^2` and `n'_req` the moment about that mean;
/// * [`ReactionRule::MinTorque`] minimises
///   `sum_i |tau0_i - J_i^T F_i|^2 + rho_i |F_i|^2` with the penalty
///   `rho_i = (1 / w_i - 1) |J_i|_F^2` (N^2 m^2 per N^2, the leg's own
///   lever squared).
///
/// With three feet and one weight going to 0 that foot's force goes to 0
/// continuously (like `w_i`), and the other two take the balance. With two
/// feet it cannot: the last foot alone cannot hold a moment, so the
/// leaving foot keeps the force the moment needs until its weight is 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReactionProblem {
    /// The wrench the feet must supply: the sum over all bodies of
    /// `m (a - g)` and of their moments about the trunk's centroid
    /// (N, N m).
    pub required: Wrench,
    /// Which feet are on the wall; index 0 is leg 1.
    pub support: [bool; LEGS],
    /// Each foot (only the support feet's entries are read).
    pub feet: [FootInput; LEGS],
    /// Each foot's load-share weight in `[0, 1]` (see above; only the
    /// support feet's are read); [`ReactionProblem::default`] has 1.
    pub load: [Real; LEGS],
}

impl Default for ReactionProblem {
    fn default() -> Self {
        Self {
            required: Wrench::default(),
            support: [false; LEGS],
            feet: [FootInput::default(); LEGS],
            load: [1.0; LEGS],
        }
    }
}

impl ReactionProblem {
    /// The sum over the support legs (weight > 0) of their squared joint
    /// torques with foot forces `forces` (N, `{B}` axes) and the load
    /// penalty, `sum_i |tau0_i - J_i^T F_i|^2 + rho_i |F_i|^2`, N^2 m^2
    /// (`rho_i = 0` at weight 1): what [`ReactionRule::MinTorque`] minimises.
    pub fn torque_cost(&self, forces: &[Vec2; LEGS]) -> Real {
        (0..LEGS)
            .filter(|&i| self.active(i))
            .map(|i| {
                let f = &self.feet[i];
                let t = f.jacobian.transpose() * forces[i];
                (f.torque[0] - t.x).powi(2)
                    + (f.torque[1] - t.y).powi(2)
                    + self.penalty(i) * forces[i].norm_squared()
            })
            .sum()
    }

    /// Whether foot `i` takes part: on the wall with a weight above 0.
    #[inline]
    pub fn active(&self, i: usize) -> bool {
        self.support[i] && self.load[i] > 0.0
    }

    /// The load penalty `rho_i = (1 / w_i - 1) |J_i|_F^2` of foot `i`,
    /// m^2 (0 at weight 1).
    #[inline]
    pub fn penalty(&self, i: usize) -> Real {
        let w = self.load[i];
        if w >= 1.0 {
            0.0
        } else {
            // A subnormal weight counts as the smallest normal one, so that
            // `1 / w` stays finite.
            (1.0 / w.max(Real::MIN_POSITIVE) - 1.0) * self.feet[i].jacobian.norm_squared()
        }
    }

    /// What `forces` leave unbalanced: the required wrench minus the forces'
    /// sum and their moment about the centroid (N, N m).
    pub fn residual(&self, forces: &[Vec2; LEGS]) -> Wrench {
        let mut r = self.required;
        for (foot, f) in self.feet.iter().zip(forces) {
            r.force -= f;
            r.moment -= cross(foot.position, *f);
        }
        r
    }
}

/// The wall's force on each foot and what they leave unbalanced.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reactions {
    /// The wall's force on each foot, N, in the problem's axes (`{B}`, the
    /// same as `{W}` for a trunk that does not turn); zero for a swing foot.
    pub forces: [Vec2; LEGS],
    /// The required wrench the forces do not supply (N, N m about the
    /// centroid): zero up to round-off with two or three separate feet.
    pub residual: Wrench,
}

/// The support feet, their centroid-shifted positions and the shifted
/// balance, or the answer when no solver is needed.
struct Prepared {
    idx: [usize; LEGS],
    n: usize,
    /// The active feet's weights (1 for a full support foot).
    weight: [Real; LEGS],
    /// `sum weight`.
    wsum: Real,
    /// Foot positions relative to their weighted mean, m.
    shifted: [Vec2; LEGS],
    /// `sum weight |shifted|^2`, m^2.
    spread: Real,
    /// The required moment about the feet's weighted mean, N m.
    moment: Real,
}

enum Plan {
    Done(Reactions),
    Solve(Prepared),
}

fn check(p: &ReactionProblem) -> Result<(), Error> {
    if !p.required.is_finite() {
        return Err(Error::ReactionInput {
            what: "required wrench",
        });
    }
    // Per foot: its position, Jacobian and torque.
    const WHAT: [[&str; 3]; LEGS] = [
        ["foot 1 position", "foot 1 jacobian", "foot 1 torque"],
        ["foot 2 position", "foot 2 jacobian", "foot 2 torque"],
        ["foot 3 position", "foot 3 jacobian", "foot 3 torque"],
    ];
    for (i, f) in p.feet.iter().enumerate() {
        if !p.support[i] {
            continue;
        }
        let w = p.load[i];
        if !(0.0..=1.0).contains(&w) {
            return Err(Error::LoadWeight {
                leg: i + 1,
                value: w,
            });
        }
        let finite = |v: &[Real]| v.iter().all(|x| x.is_finite());
        for (k, ok) in [
            finite(f.position.as_slice()),
            finite(f.jacobian.as_slice()),
            finite(&f.torque),
        ]
        .into_iter()
        .enumerate()
        {
            if !ok {
                return Err(Error::ReactionInput { what: WHAT[i][k] });
            }
        }
    }
    Ok(())
}

fn prepare(rule: ReactionRule, p: &ReactionProblem) -> Plan {
    let mut idx = [0; LEGS];
    let mut weight = [0.0; LEGS];
    let mut n = 0;
    for i in 0..LEGS {
        if p.active(i) {
            idx[n] = i;
            weight[n] = p.load[i];
            n += 1;
        }
    }
    if n == 0 || rule == ReactionRule::None {
        return Plan::Done(Reactions {
            forces: [Vec2::zeros(); LEGS],
            residual: p.required,
        });
    }
    // The weighted sums: at weight 1 every product below is exact, so all
    // weights 1 reproduce the unweighted sums bit for bit.
    let mut mean = Vec2::zeros();
    let mut far = 0.0;
    let mut wsum = 0.0;
    for (k, &i) in idx[..n].iter().enumerate() {
        let w = weight[k];
        mean += p.feet[i].position * w;
        far += w * p.feet[i].position.norm_squared();
        wsum += w;
    }
    mean /= wsum;
    let mut shifted = [Vec2::zeros(); LEGS];
    let mut spread = 0.0;
    for (k, &i) in idx[..n].iter().enumerate() {
        shifted[k] = p.feet[i].position - mean;
        spread += weight[k] * shifted[k].norm_squared();
    }
    if spread <= 1e-18 * far {
        // One foot, or all at one point: force balance only, shared by weight.
        let mut forces = [Vec2::zeros(); LEGS];
        let share = p.required.force / wsum;
        for (k, &i) in idx[..n].iter().enumerate() {
            forces[i] = share * weight[k];
        }
        return Plan::Done(Reactions {
            forces,
            residual: p.residual(&forces),
        });
    }
    Plan::Solve(Prepared {
        idx,
        n,
        weight,
        wsum,
        shifted,
        spread,
        moment: p.required.moment - cross(mean, p.required.force),
    })
}

/// The (weighted) minimum-norm forces: with positions `q_i` relative to the
/// feet's weighted mean,
/// `F_i = w_i (f_req / W + perp(q_i) n'_req / sum w_j |q_j|^2)` (`n'_req`
/// the required moment about that mean, `W = sum w_j`).
fn min_norm(p: &ReactionProblem, s: &Prepared) -> [Vec2; LEGS] {
    let mut forces = [Vec2::zeros(); LEGS];
    let share = p.required.force / s.wsum;
    let turn = s.moment / s.spread;
    for k in 0..s.n {
        forces[s.idx[k]] = (share + perp(s.shifted[k]) * turn) * s.weight[k];
    }
    forces
}

/// The rank tolerance of the torque least squares: a free internal force
/// direction whose torque is below `1e-10` of the Jacobians' size costs
/// nothing.
fn rank_tol(p: &ReactionProblem, s: &Prepared) -> Real {
    let j2: Real = s.idx[..s.n]
        .iter()
        .map(|&i| p.feet[i].jacobian.norm_squared())
        .sum();
    1e-10 * j2.sqrt()
}

/// The wall's forces on the support feet under `rule`, by closed forms and
/// fixed-size linear algebra (nalgebra, on the stack): allocates nothing.
///
/// Two feet (the common case) take a few dozen flops: the minimum-norm
/// forces in closed form, then for `MinTorque` the one free internal force
/// along the line between the feet by a one-dimensional least squares.
/// Three feet project the torque least squares onto the three-dimensional
/// null space of the balance and solve it by a 6 x 3 QR (an SVD if it is
/// rank-deficient). See [`ReactionProblem`] for one foot and the
/// degenerate cases. The crate's tests check it against a general solver
/// (faer's dense QR and SVD, `tests/it/faer_oracle.rs`).
///
/// Fails with [`Error::ReactionInput`] when the required wrench or a
/// support foot's data is not finite, and [`Error::LoadWeight`] when a
/// support foot's weight is outside `[0, 1]` (swing feet are not read).
///
/// # Example
/// Two feet 0.2 m apart under a 1 N load at their midpoint share it:
/// ```
/// use tripod_dynamics::{FootInput, ReactionRule, ReactionProblem, Vec2, Wrench, solve_reactions};
/// use tripod_geometry::{LEGS, Matrix2, cross, perp};
/// let foot = |x: f64| FootInput {
///     position: Vec2::new(x, -0.1),
///     jacobian: Matrix2::new(0.0, 0.0, 0.1, 0.05),
///     torque: [0.0; 2],
/// };
/// let p = ReactionProblem {
///     required: Wrench { force: Vec2::new(0.0, 1.0), moment: 0.0 },
///     support: [true, true, false],
///     feet: [foot(-0.1), foot(0.1), FootInput::default()],
///     load: [1.0; LEGS],
/// };
/// let r = solve_reactions(ReactionRule::MinNorm, &p).unwrap();
/// assert!((r.forces[0] - Vec2::new(0.0, 0.5)).norm() < 1e-15);
/// assert!((r.forces[1] - Vec2::new(0.0, 0.5)).norm() < 1e-15);
/// ```
pub fn solve_reactions(rule: ReactionRule, p: &ReactionProblem) -> Result<Reactions, Error> {
    check(p)?;
    let s = match prepare(rule, p) {
        Plan::Done(r) => return Ok(r),
        Plan::Solve(s) => s,
    };
    let mut forces = min_norm(p, &s);
    if rule == ReactionRule::MinTorque {
        if s.n == 2 {
            min_torque_two(p, &s, &mut forces);
        } else {
            min_torque_three(p, &s, &mut forces);
        }
    }
    Ok(Reactions {
        forces,
        residual: p.residual(&forces),
    })
}

/// `e_i = tau0_i - J_i^T F_i`, N m.
fn torque_left(p: &ReactionProblem, i: usize, f: Vec2) -> Vec2 {
    let foot = &p.feet[i];
    Vec2::new(foot.torque[0], foot.torque[1]) - foot.jacobian.transpose() * f
}

fn min_torque_two(p: &ReactionProblem, s: &Prepared, forces: &mut [Vec2; LEGS]) {
    let (a, b) = (s.idx[0], s.idx[1]);
    let d = (s.shifted[0] - s.shifted[1]).normalize();
    // F_a = F_a0 + t d, F_b = F_b0 - t d keeps the balance for every t.
    let va = p.feet[a].jacobian.transpose() * d;
    let vb = -(p.feet[b].jacobian.transpose() * d);
    let (ea, eb) = (torque_left(p, a, forces[a]), torque_left(p, b, forces[b]));
    let vv = va.norm_squared() + vb.norm_squared();
    let (ra, rb) = (p.penalty(a), p.penalty(b));
    if ra == 0.0 && rb == 0.0 {
        let tol = rank_tol(p, s);
        if vv > tol * tol {
            let t = (va.dot(&ea) + vb.dot(&eb)) / vv;
            forces[a] += d * t;
            forces[b] -= d * t;
        }
    } else {
        // With the load penalty: d/dt of |ea - t va|^2 + |eb - t vb|^2
        // + ra |F_a + t d|^2 + rb |F_b - t d|^2 = 0 (|d| = 1).
        let t = (va.dot(&ea) + vb.dot(&eb) - ra * d.dot(&forces[a]) + rb * d.dot(&forces[b]))
            / (vv + ra + rb);
        forces[a] += d * t;
        forces[b] -= d * t;
    }
}

/// The case of three support feet (`s.n == 3`): its 3s and 6s here and in
/// `apply` are that case's sizes (three feet, six force components, a
/// three-dimensional null space of the balance), not the number of legs.
fn min_torque_three(p: &ReactionProblem, s: &Prepared, forces: &mut [Vec2; LEGS]) {
    // Projector onto the null space of the balance, with the feet's mean as
    // the moment point: the rows [I I I] / sqrt 3 (twice) and w / |w|, with
    // w = [perp q_1; perp q_2; perp q_3], are orthonormal.
    // The positions relative to the plain (unweighted) mean, computed as
    // `prepare` does at weight 1 (so bit for bit the same there).
    let mut mean = Vector2::zeros();
    for k in 0..3 {
        mean += p.feet[s.idx[k]].position;
    }
    mean /= 3.0;
    let mut w = Vector6::zeros();
    let mut spread = 0.0;
    for k in 0..3 {
        let q = p.feet[s.idx[k]].position - mean;
        spread += q.norm_squared();
        let v = perp(q);
        w[2 * k] = v.x;
        w[2 * k + 1] = v.y;
    }
    let mut proj = Matrix6::identity() - w * w.transpose() / spread;
    for r in 0..6 {
        for c in 0..6 {
            if r % 2 == c % 2 {
                proj[(r, c)] -= 1.0 / 3.0;
            }
        }
    }
    // An orthonormal basis of its range by pivoted Gram-Schmidt.
    let mut basis = Matrix6x3::zeros();
    for k in 0..3 {
        let (mut best, mut norm): (usize, Real) = (0, -1.0);
        for c in 0..6 {
            let nc = proj.column(c).norm_squared();
            if nc > norm {
                (best, norm) = (c, nc);
            }
        }
        let u = proj.column(best) / norm.sqrt();
        proj -= u * (u.transpose() * proj);
        basis.set_column(k, &u);
    }
    // Torque least squares in the null space: min |e - C N z|.
    let mut cmat = Matrix6::zeros();
    let mut e = Vector6::zeros();
    for k in 0..3 {
        let i = s.idx[k];
        cmat.fixed_view_mut::<2, 2>(2 * k, 2 * k)
            .copy_from(&p.feet[i].jacobian.transpose());
        let ek = torque_left(p, i, forces[i]);
        e[2 * k] = ek.x;
        e[2 * k + 1] = ek.y;
    }
    let g = cmat * basis;
    let tol = rank_tol(p, s);
    let rho: [Real; 3] = std::array::from_fn(|k| p.penalty(s.idx[k]));
    if rho.iter().any(|&r| r > 0.0) {
        // With the load penalty: min |e - G z|^2 + |D (F0 + N z)|^2, the
        // rows of D N (D = diag sqrt(rho)) stacked under G.
        let mut big = SMatrix::<Real, 12, 3>::zeros();
        let mut rhs = SVector::<Real, 12>::zeros();
        big.fixed_view_mut::<6, 3>(0, 0).copy_from(&g);
        rhs.fixed_rows_mut::<6>(0).copy_from(&e);
        for k in 0..3 {
            let sq = rho[k].sqrt();
            let f0 = forces[s.idx[k]];
            for c in 0..2 {
                let r = 6 + 2 * k + c;
                for col in 0..3 {
                    big[(r, col)] = sq * basis[(2 * k + c, col)];
                }
                rhs[r] = -sq * f0[c];
            }
        }
        let z = least_squares(big, rhs, tol);
        apply(&basis, z, s, forces);
        return;
    }
    let qr = g.qr();
    let r = qr.r();
    let rmin = (0..3)
        .map(|k| r[(k, k)].abs())
        .fold(Real::INFINITY, Real::min);
    let z: Vector3<Real> = if rmin > tol {
        let mut rhs = e;
        qr.q_tr_mul(&mut rhs);
        r.solve_upper_triangular(&rhs.fixed_rows::<3>(0).into_owned())
            .unwrap_or_else(Vector3::zeros)
    } else {
        // Finite input converges in a few sweeps; the cap only guards.
        SVD::try_new(g, true, true, Real::EPSILON, 1000)
            .and_then(|svd| svd.solve(&e, tol).ok())
            .unwrap_or_else(Vector3::zeros)
    };
    apply(&basis, z, s, forces);
}

/// `forces += N z`.
fn apply(basis: &Matrix6x3<Real>, z: Vector3<Real>, s: &Prepared, forces: &mut [Vec2; LEGS]) {
    let df = basis * z;
    for k in 0..3 {
        forces[s.idx[k]] += Vec2::new(df[2 * k], df[2 * k + 1]);
    }
}

/// `min |rhs - g z|` for the 12 x 3 penalised problem: QR, or an SVD when
/// `g` is rank-deficient (the minimum-norm `z`).
fn least_squares(g: SMatrix<Real, 12, 3>, rhs: SVector<Real, 12>, tol: Real) -> Vector3<Real> {
    let qr = g.qr();
    let r = qr.r();
    let rmin = (0..3)
        .map(|k| r[(k, k)].abs())
        .fold(Real::INFINITY, Real::min);
    if rmin > tol {
        let mut b = rhs;
        qr.q_tr_mul(&mut b);
        r.solve_upper_triangular(&b.fixed_rows::<3>(0).into_owned())
            .unwrap_or_else(Vector3::zeros)
    } else {
        SVD::try_new(g, true, true, Real::EPSILON, 1000)
            .and_then(|svd| svd.solve(&rhs, tol).ok())
            .unwrap_or_else(Vector3::zeros)
    }
}
