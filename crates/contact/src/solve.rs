//! The contact problem, its solution and the falls (`docs/stability.md`,
//! sections 4 and 5).

use crate::fast::{self, FootSet};
use crate::fast_torque;
use crate::program::{
    Cone, LeastNorm, MatN, NV, Program, Rows, SHIFT, Vec6, VecN, least_norm, least_norm_cholesky,
};
use crate::{Contact, Error, Matrix2, Real, Vec2, Vec3, Wrench3};

/// At most this many feet.
pub const MAX_FEET: usize = 3;

/// One foot at one instant.
///
/// # Frames
/// `position` is the contact point on the surface, `{W}` (`z = 0`), m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Foot {
    /// Where the foot touches the surface, m.
    pub position: Vec2,
    /// What it can hold.
    pub contact: Contact,
    /// Whether it is on the surface (a swing foot carries nothing).
    pub in_contact: bool,
}

/// The whole robot's contact problem at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactProblem {
    /// The wrench the feet must supply together, moments about the world
    /// origin ([`crate::required_wrench`]), N and N m.
    pub required: Wrench3,
    /// The feet; index 0 is leg 1.
    pub feet: [Foot; MAX_FEET],
    /// The safety factor `S` (finite, >= 1): the holding forces enter the
    /// limits as `F_s / S`.
    pub safety_factor: Real,
}

/// How the required wrench is shared among the feet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Objective {
    /// The least squares of the foot wrenches, `sum |f_i|^2 + |m_i|^2 /
    /// l_i^2` (today's `min-norm` for ideal point feet).
    #[default]
    MinNorm,
    /// The largest safety factor: minimise `t` with the holding forces
    /// scaled by `t`; the solution carries [`Solution::safety_factor`].
    MaxMargin,
    /// The smallest sum of the support legs' squared joint torques, then
    /// the smallest `min-norm` cost among those (lexicographic): needs each
    /// leg's Jacobian and torques, so it is solved by [`solve_min_torque`];
    /// [`solve`] answers [`Error::TorqueData`].
    MinTorque,
}

/// What `min-torque` needs of one support leg (`tripod_dynamics::FootInput`'s
/// data).
///
/// # Frames
/// `jacobian` maps joint rates to the foot's velocity in the axes of the
/// problem's forces (`{W}`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegTorque {
    /// The foot's Jacobian `d foot / d q`, m/rad, columns `[hip, knee]`.
    pub jacobian: Matrix2,
    /// The leg's joint torques without the foot's part, N m, `[hip, knee]`.
    pub torque: [Real; 2],
}

/// The weight `delta` of the `min-norm` cost against the torque cost in
/// `min-torque` with a limit active: `w sum_i |tau_i|^2 + (delta / 2) (sum_i
/// |f_i|^2 + |m_i|^2 / l_i^2)`, `w = 1 / L^2`, `L^2 = sum_i |J_i|_F^2 / (2
/// n)` over the `n` support legs (`docs/stability.md`, section 4).
pub const MIN_TORQUE_DELTA: Real = 1e-6;

/// The robot's safety factor `s*`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SafetyFactor {
    /// The factor by which every foot's holding force can shrink before the
    /// robot falls.
    Finite(Real),
    /// It holds with no holding force at all (`s* > 1e9` is reported so).
    Unlimited,
}

/// What one foot carries and how close it is to its limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootResult {
    /// The surface's force on the foot, N, `{W}`.
    pub force: Vec3,
    /// The surface's moment on the foot about its contact point, N m.
    pub moment: Vec3,
    /// `f_z`: the surface's push, N (negative: the foot pulls).
    pub normal: Real,
    /// `|f_t|`, N.
    pub tangential: Real,
    /// `|m_t|`, the moment about in-surface axes, N m.
    pub tilt: Real,
    /// `|m_z|`, N m.
    pub twist: Real,
    /// The smallest holding force that keeps this foot's limits at the
    /// problem's safety factor: `S max(0, -f_z, |f_t|/mu - f_z, |m_t|/rho -
    /// f_z, |m_z|/kappa - f_z)`, N (the terms of absent limits left out).
    pub required_holding: Real,
    /// `mu N - |f_t|`, N, with `N = f_z + F_s / S`; `None` without a slip
    /// limit (or off the surface).
    pub slip_margin: Option<Real>,
    /// `rho N - |m_t|`, N m; `None` without a tilt capacity.
    pub tilt_margin: Option<Real>,
}

/// The distribution of the required wrench among the feet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Per foot; zero for feet off the surface.
    pub feet: [FootResult; MAX_FEET],
    /// The required wrench minus what the feet supply (about the origin):
    /// round-off.
    pub residual: Wrench3,
    /// With exactly two feet on the surface: the required wrench's moment
    /// about the support line (`u . M(p_a)`, `u` from the lower-index foot
    /// to the other), N m.
    pub line_moment: Option<Real>,
    /// `s*`, under [`Objective::MaxMargin`] only.
    pub safety_factor: Option<SafetyFactor>,
    /// Whether a limit was active (the barrier path ran); `false` when the
    /// closed form met every limit.
    pub iterative: bool,
}

/// How the robot falls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FallMode {
    /// A foot would have to pull harder than it holds.
    PullOff,
    /// A foot's tangential force leaves its friction cone.
    Slip,
    /// The moment about the support line (or point) exceeds what the feet
    /// can hold.
    Tip,
}

impl std::fmt::Display for FallMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FallMode::PullOff => "pull-off",
            FallMode::Slip => "slip",
            FallMode::Tip => "tip about the support line",
        })
    }
}

/// What [`Fall::required`] and [`Fall::available`] measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantity {
    /// A foot's holding force, N: the one it would need at the safety
    /// factor (all holding forces scaled alike) against the one it has.
    HoldingForce,
    /// A moment the feet cannot carry at all, N m (against 0).
    Moment,
    /// The extra effective normal load every limited foot would need, N,
    /// when no holding force suffices (against 0).
    NormalLoad,
}

impl Quantity {
    /// The unit.
    pub fn unit(&self) -> &'static str {
        match self {
            Quantity::Moment => "N m",
            _ => "N",
        }
    }
}

/// No admissible contact wrench: the robot falls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fall {
    /// How.
    pub mode: FallMode,
    /// Which feet were on the surface.
    pub feet: [bool; MAX_FEET],
    /// The foot the values are for, when one is.
    pub foot: Option<usize>,
    /// What is needed.
    pub required: Real,
    /// What is there.
    pub available: Real,
    /// What `required` and `available` measure.
    pub quantity: Quantity,
    /// `s*` (below the problem's safety factor), when some holding force
    /// would do.
    pub safety_factor: Option<Real>,
}

impl std::fmt::Display for Fall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "falls by {} (feet on the surface:", self.mode)?;
        for (i, on) in self.feet.iter().enumerate() {
            if *on {
                write!(f, " {}", i + 1)?;
            }
        }
        write!(f, ")")?;
        if let Some(i) = self.foot {
            write!(f, ", foot {}", i + 1)?;
        }
        let what = match self.quantity {
            Quantity::HoldingForce => "holding force",
            Quantity::Moment => "moment",
            Quantity::NormalLoad => "normal load",
        };
        write!(
            f,
            ": {what} required {:.6} {u}, available {:.6} {u}",
            self.required,
            self.available,
            u = self.quantity.unit()
        )?;
        if let Some(s) = self.safety_factor {
            write!(f, " (safety factor {s:.4})")?;
        }
        Ok(())
    }
}

/// A relaxed problem, to classify a fall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Variant {
    no_slip: bool,
    free_moments: bool,
}

/// The scaled program's data for one problem and variant.
#[derive(Debug, Clone, Copy)]
struct Setup {
    idx: [usize; MAX_FEET],
    /// The feet's centroid, m: the moments are about it.
    p0: Vec2,
    n: usize,
    /// Force scale, N: the unknowns are forces / `fs` and moments / (`fs l`).
    fs: Real,
    ell: [Real; MAX_FEET],
    tilt: [bool; MAX_FEET],
    twist: [bool; MAX_FEET],
    active: [bool; NV],
    ln: LeastNorm,
}

const EPS_REG: Real = 1e-9;
/// The duality gap the barrier method ends at (scaled units: N^2 / fs^2 for
/// min-norm, holding-force multiples for max-margin).
const GAP: Real = 1e-15;
const GAP_MARGIN: Real = 1e-10;
/// The phase I ends as soon as `sigma` is below this (scaled): strictly
/// feasible with that slack.
const PHASE1_STOP: Real = -1e-3;
/// Feasible when phase I's optimum is below this (scaled).
const PHASE1_FEASIBLE: Real = -1e-10;
/// The holding-force multiple a max-margin start may use with resting feet.
const T_BIG: Real = 1e3;

fn check(p: &ContactProblem) -> Result<(), Error> {
    if !p.required.is_finite() {
        return Err(Error::NonFinite {
            what: "required wrench",
        });
    }
    let s = p.safety_factor;
    if !(s.is_finite() && s >= 1.0) {
        return Err(Error::Parameter {
            name: "safety factor",
            value: s,
            allowed: "finite, >= 1",
        });
    }
    for f in p.feet.iter().filter(|f| f.in_contact) {
        if !(f.position.x.is_finite() && f.position.y.is_finite()) {
            return Err(Error::NonFinite {
                what: "foot position",
            });
        }
        let c = &f.contact;
        // A Contact is validated on construction; the fields are private.
        if c.limited() && (c.mu.is_nan() || c.mu <= 0.0) {
            return Err(Error::Parameter {
                name: "friction coefficient",
                value: c.mu,
                allowed: "> 0 (or infinite) for a foot with a holding force",
            });
        }
    }
    Ok(())
}

fn setup(p: &ContactProblem, var: Variant) -> Setup {
    setup_with(p, var, false)
}

/// With `fast`, the least-norm balance by a Cholesky factorisation of `A
/// A'` when it has full rank (the rows are then not orthogonalised: only
/// for the closed-form path).
fn setup_with(p: &ContactProblem, var: Variant, fast: bool) -> Setup {
    setup_rows(
        p,
        var,
        if fast {
            Factor::Cholesky
        } else {
            Factor::Eigen
        },
    )
}

/// How [`setup_rows`] solves the least-norm balance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Factor {
    /// The eigen-decomposition (rows orthogonalised, dependent ones dropped).
    Eigen,
    /// Cholesky when `A` has full rank, else the eigen-decomposition.
    Cholesky,
    /// Not at all: the balance rows only (`ln.x`, `ln.lambda` zero), for a
    /// warm Newton start.
    None,
}

fn setup_rows(p: &ContactProblem, var: Variant, factor: Factor) -> Setup {
    let mut idx = [0; MAX_FEET];
    let mut n = 0;
    for i in 0..MAX_FEET {
        if p.feet[i].in_contact {
            idx[n] = i;
            n += 1;
        }
    }
    let mut p0 = Vec2::zeros();
    for &i in &idx[..n] {
        p0 += p.feet[i].position;
    }
    if n > 0 {
        p0 /= n as Real;
    }
    let mut spread: Real = 0.0;
    for &i in &idx[..n] {
        spread = spread.max((p.feet[i].position - p0).norm());
    }
    let req = p.required.about(Vec3::new(p0.x, p0.y, 0.0));
    let mut fs = req.force.norm() + req.moment.norm() / spread.max(1e-3);
    for &i in &idx[..n] {
        let h = p.feet[i].contact.holding;
        if h.is_finite() {
            fs += h / p.safety_factor;
        }
    }
    if fs.is_nan() || fs <= 0.0 {
        fs = 1.0;
    }
    let mut a = Rows::zeros();
    let mut active = [false; NV];
    let mut ell = [0.0; MAX_FEET];
    let mut tilt = [false; MAX_FEET];
    let mut twist = [false; MAX_FEET];
    for &i in &idx[..n] {
        let f = &p.feet[i];
        let q = f.position - p0;
        let c = 6 * i;
        let l = if f.contact.size > 0.0 {
            f.contact.size
        } else {
            spread.max(1e-3)
        };
        ell[i] = l;
        tilt[i] = var.free_moments || f.contact.has_tilt();
        twist[i] = var.free_moments || f.contact.has_twist();
        a[(0, c)] = 1.0;
        a[(5, c)] = -q.y;
        a[(1, c + 1)] = 1.0;
        a[(5, c + 1)] = q.x;
        a[(2, c + 2)] = 1.0;
        a[(3, c + 2)] = q.y;
        a[(4, c + 2)] = -q.x;
        active[c] = true;
        active[c + 1] = true;
        active[c + 2] = true;
        if tilt[i] {
            a[(3, c + 3)] = l;
            a[(4, c + 4)] = l;
            active[c + 3] = true;
            active[c + 4] = true;
        }
        if twist[i] {
            a[(5, c + 5)] = l;
            active[c + 5] = true;
        }
    }
    let mut b = Vec6::zeros();
    for k in 0..3 {
        b[k] = req.force[k] / fs;
        b[3 + k] = req.moment[k] / fs;
    }
    let mut winv = VecN::zeros();
    for k in 0..NV {
        if active[k] {
            winv[k] = 1.0;
        }
    }
    let ln = match factor {
        Factor::None => LeastNorm {
            x: VecN::zeros(),
            rows: a,
            rows_b: b,
            dropped: [false; 6],
            residual: Vec6::zeros(),
            lambda: Vec6::zeros(),
            plain: true,
        },
        Factor::Cholesky => {
            least_norm_cholesky(&a, &b).unwrap_or_else(|| least_norm(&a, &b, &winv))
        }
        Factor::Eigen => least_norm(&a, &b, &winv),
    };
    Setup {
        idx,
        p0,
        n,
        fs,
        ell,
        tilt,
        twist,
        active,
        ln,
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// `min-norm` with the holding forces at `theta F_s`.
    MinNorm { theta: Real },
    /// Phase I: `min sigma` with `N = f_z + theta F_s + sigma`.
    Phase1 { theta: Real },
    /// `min t` with `N = f_z + t F_s`, `t > 0`.
    MaxMargin,
}

fn program(p: &ContactProblem, s: &Setup, var: Variant, kind: Kind) -> Program {
    let mut prog = Program {
        a: s.ln.rows,
        dropped: s.ln.dropped,
        b: s.ln.rows_b,
        active: s.active,
        quad: [0.0; NV],
        lin: 0.0,
        cones: [Cone::default(); 12],
        ncones: 0,
        base: [0.0; 3],
        shift: [0.0; 3],
        shift_floor: false,
        q: None,
    };
    let (quad, shift_on) = match kind {
        Kind::MinNorm { .. } => (1.0, false),
        _ => (EPS_REG, true),
    };
    for k in 0..NV {
        if s.active[k] {
            prog.quad[k] = quad;
        }
    }
    if shift_on {
        prog.active[SHIFT] = true;
        prog.lin = 1.0;
    }
    prog.shift_floor = kind == Kind::MaxMargin;
    let mut nc = 0;
    for &i in &s.idx[..s.n] {
        let c = &p.feet[i].contact;
        if !c.limited() {
            continue;
        }
        let h = c.holding / s.fs;
        match kind {
            Kind::MinNorm { theta } => prog.base[i] = theta * h,
            Kind::Phase1 { theta } => {
                prog.base[i] = theta * h;
                prog.shift[i] = 1.0;
            }
            Kind::MaxMargin => prog.shift[i] = h,
        }
        let k = 6 * i;
        prog.cones[nc] = Cone {
            foot: i,
            c: 1.0,
            v: [0, 0],
            nv: 0,
        };
        nc += 1;
        if c.mu.is_finite() && !var.no_slip {
            prog.cones[nc] = Cone {
                foot: i,
                c: c.mu,
                v: [k, k + 1],
                nv: 2,
            };
            nc += 1;
        }
        if !var.free_moments {
            if s.tilt[i] {
                prog.cones[nc] = Cone {
                    foot: i,
                    c: c.tilt_arm / s.ell[i],
                    v: [k + 3, k + 4],
                    nv: 2,
                };
                nc += 1;
            }
            if s.twist[i] {
                prog.cones[nc] = Cone {
                    foot: i,
                    c: c.twist_arm / s.ell[i],
                    v: [k + 5, 0],
                    nv: 1,
                };
                nc += 1;
            }
        }
    }
    prog.ncones = nc;
    prog
}

/// The smallest `sigma` (scaled) making every cone of `prog` hold at `x`
/// (with `N + sigma`), plus one.
fn sigma_start(prog: &Program, x: &VecN) -> Real {
    let mut need: Real = -Real::INFINITY;
    for c in &prog.cones[..prog.ncones] {
        let n = prog.normal(x, c.foot);
        let v = if c.nv == 0 {
            0.0
        } else {
            c.v[..c.nv]
                .iter()
                .map(|&k| x[k] * x[k])
                .sum::<Real>()
                .sqrt()
                / c.c
        };
        need = need.max(v - n);
    }
    need + 1.0
}

/// Phase I at `theta`: a strictly feasible point (shift variable zero) or
/// the shortfall `sigma* >= 0` (scaled).
fn phase1(p: &ContactProblem, s: &Setup, var: Variant, theta: Real) -> Result<VecN, Real> {
    let prog = program(p, s, var, Kind::Phase1 { theta });
    let mut x = s.ln.x;
    x[SHIFT] = sigma_start(&prog, &x);
    if prog.ncones == 0 {
        x[SHIFT] = 0.0;
        return Ok(x);
    }
    let stop = |x: &VecN| x[SHIFT] < PHASE1_STOP;
    prog.barrier(&mut x, GAP, &stop);
    if x[SHIFT] < PHASE1_FEASIBLE {
        x[SHIFT] = 0.0;
        Ok(x)
    } else {
        Err(x[SHIFT].max(0.0))
    }
}

/// Whether `x` meets every limit of `prog` (non-strictly, to round-off).
fn meets(prog: &Program, x: &VecN) -> bool {
    prog.min_slack(x) >= -1e-12
}

/// `t*` and its point: `None` when no holding force up to `T_BIG` times
/// the given ones suffices.
fn max_margin(p: &ContactProblem, s: &Setup) -> Option<(Real, VecN)> {
    let prog = program(p, s, Variant::default(), Kind::MaxMargin);
    let mut x = s.ln.x;
    let limited = s.idx[..s.n]
        .iter()
        .filter(|&&i| p.feet[i].contact.limited())
        .count();
    if limited == 0 {
        x[SHIFT] = 0.0;
        return Some((0.0, x));
    }
    let resting = s.idx[..s.n].iter().any(|&i| {
        let c = &p.feet[i].contact;
        c.limited() && c.holding == 0.0
    });
    let adhesive = s.idx[..s.n].iter().any(|&i| {
        let c = &p.feet[i].contact;
        c.limited() && c.holding > 0.0
    });
    if resting {
        // A start for the resting feet first, with the holding forces at
        // T_BIG times their value.
        x = phase1(p, s, Variant::default(), T_BIG).ok()?;
        if !adhesive {
            return Some((0.0, x));
        }
        x[SHIFT] = T_BIG;
    } else {
        // t large enough for every cone at the least-norm balance.
        let mut t: Real = 1.0;
        for c in &prog.cones[..prog.ncones] {
            let n = x[6 * c.foot + 2];
            let v = if c.nv == 0 {
                0.0
            } else {
                c.v[..c.nv]
                    .iter()
                    .map(|&k| x[k] * x[k])
                    .sum::<Real>()
                    .sqrt()
                    / c.c
            };
            t = t.max((v - n + 1.0) / prog.shift[c.foot]);
        }
        x[SHIFT] = t;
    }
    prog.barrier(&mut x, GAP_MARGIN, &|_| false);
    Some((x[SHIFT], x))
}

/// The feet's sets for the lifted projection: `h_i` the scaled holding
/// forces over the largest of them, `hmax` (1 when every limited foot
/// rests), so that the shift variable `u = hmax t` is a force (scaled)
/// like the other unknowns.
fn lifted_sets(p: &ContactProblem, s: &Setup) -> ([FootSet; MAX_FEET], Real) {
    let mut sets = foot_sets(p, s, 1.0);
    let hmax = sets.iter().map(|f| f.h).fold(0.0, Real::max);
    let hmax = if hmax > 0.0 { hmax } else { 1.0 };
    for f in &mut sets {
        f.h /= hmax;
    }
    (sets, hmax)
}

/// The smallest `u` at which the least-norm balance `x` meets every limit
/// of the adhesive feet: the cold start's `u` (an upper bound on `u*` when
/// `x` meets the resting feet's limits too).
fn margin_start(sets: &[FootSet; MAX_FEET], x: &VecN) -> Real {
    let mut u: Real = 0.0;
    for (i, f) in sets.iter().enumerate() {
        if !(f.on && f.limited && f.h > 0.0) {
            continue;
        }
        let mut need = 0.0 as Real;
        for &(o, len, c) in &f.groups[..f.ng] {
            let r: Real = (o..o + len)
                .map(|k| x[6 * i + k] * x[6 * i + k])
                .sum::<Real>()
                .sqrt();
            need = need.max(r / c);
        }
        u = u.max((need - x[6 * i + 2]) / f.h);
    }
    u
}

/// The fast path's `max-margin` point in `t` (from `u = hmax t`), when it
/// is an answer: `t` in `[0, T_BIG]` (beyond, the barrier decides whether
/// any holding force suffices) and every limit met at it.
fn accept_margin(p: &ContactProblem, s: &Setup, pr: fast::Prox, hmax: Real) -> Option<fast::Prox> {
    let mut pr = pr;
    pr.z[SHIFT] /= hmax;
    let t = pr.z[SHIFT];
    (pr.z.iter().all(|v| v.is_finite())
        && (0.0..=T_BIG).contains(&t)
        && meets(&program(p, s, Variant::default(), Kind::MaxMargin), &pr.z))
    .then_some(pr)
}

impl MarginWarm {
    /// From the scaled optimum of set-up `s` (`t` at `SHIFT`; `mu` and
    /// `sigma` of the problem in `u = hmax t`).
    fn new(s: &Setup, pr: &fast::Prox, hmax: Real) -> Self {
        let mut z = [0.0; NV];
        for &i in &s.idx[..s.n] {
            for k in 0..6 {
                let unit = if k < 3 { s.fs } else { s.fs * s.ell[i] };
                if s.active[6 * i + k] {
                    z[6 * i + k] = pr.z[6 * i + k] * unit;
                }
            }
        }
        z[SHIFT] = pr.z[SHIFT];
        // mu pairs with the scaled b (about p0): per N it is mu / fs; the
        // moment about the origin is M_0 = M_p0 + p0 x F.
        let mf = Vec3::new(pr.mu[0], pr.mu[1], pr.mu[2]) / (s.fs * hmax);
        let mm = Vec3::new(pr.mu[3], pr.mu[4], pr.mu[5]) / (s.fs * hmax);
        let p0 = Vec3::new(s.p0.x, s.p0.y, 0.0);
        let f = mf - mm.cross(&p0);
        Self {
            z,
            mu: [f.x, f.y, f.z, mm.x, mm.y, mm.z],
            sigma: pr.sigma,
            feet: std::array::from_fn(|i| s.idx[..s.n].contains(&i)),
        }
    }

    /// The scaled start `(z0, mu0)` for set-up `s`, in `u = hmax t`.
    fn start(&self, s: &Setup, hmax: Real) -> (VecN, Vec6) {
        let mut z = VecN::zeros();
        for &i in &s.idx[..s.n] {
            for k in 0..6 {
                let unit = if k < 3 { s.fs } else { s.fs * s.ell[i] };
                if s.active[6 * i + k] {
                    z[6 * i + k] = self.z[6 * i + k] / unit;
                }
            }
        }
        z[SHIFT] = self.z[SHIFT] * hmax;
        let mm = Vec3::new(self.mu[3], self.mu[4], self.mu[5]);
        let p0 = Vec3::new(s.p0.x, s.p0.y, 0.0);
        let mf = Vec3::new(self.mu[0], self.mu[1], self.mu[2]) + mm.cross(&p0);
        let mu = Vec6::new(mf.x, mf.y, mf.z, mm.x, mm.y, mm.z) * (s.fs * hmax);
        (z, mu)
    }
}

fn margin_of(t: Real) -> SafetyFactor {
    if t < 1e-9 {
        SafetyFactor::Unlimited
    } else {
        SafetyFactor::Finite(1.0 / t)
    }
}

/// The per-foot results of the scaled point `x`.
fn results(p: &ContactProblem, s: &Setup, x: &VecN) -> ([FootResult; MAX_FEET], Wrench3) {
    let mut out = [FootResult::default(); MAX_FEET];
    let mut supplied = Wrench3::ZERO;
    let sf = p.safety_factor;
    for &i in &s.idx[..s.n] {
        let k = 6 * i;
        let force = Vec3::new(x[k], x[k + 1], x[k + 2]) * s.fs;
        let ml = s.fs * s.ell[i];
        let moment = Vec3::new(
            if s.tilt[i] { x[k + 3] * ml } else { 0.0 },
            if s.tilt[i] { x[k + 4] * ml } else { 0.0 },
            if s.twist[i] { x[k + 5] * ml } else { 0.0 },
        );
        let c = &p.feet[i].contact;
        let fz = force.z;
        let ft = force.x.hypot(force.y);
        let mt = moment.x.hypot(moment.y);
        let mz = moment.z.abs();
        let mut need = (-fz).max(0.0);
        if c.mu.is_finite() {
            need = need.max(ft / c.mu - fz);
        }
        if c.has_tilt() {
            need = need.max(mt / c.tilt_arm - fz);
        }
        if c.has_twist() {
            need = need.max(mz / c.twist_arm - fz);
        }
        let n = fz + c.holding / sf;
        out[i] = FootResult {
            force,
            moment,
            normal: fz,
            tangential: ft,
            tilt: mt,
            twist: mz,
            required_holding: sf * need,
            slip_margin: (c.limited() && c.mu.is_finite()).then_some(c.mu * n - ft),
            tilt_margin: (c.limited() && c.has_tilt()).then_some(c.tilt_arm * n - mt),
        };
        let pos = Vec3::new(p.feet[i].position.x, p.feet[i].position.y, 0.0);
        supplied.force += force;
        supplied.moment += pos.cross(&force) + moment;
    }
    let residual = Wrench3 {
        force: p.required.force - supplied.force,
        moment: p.required.moment - supplied.moment,
    };
    (out, residual)
}

fn line_moment(p: &ContactProblem, s: &Setup) -> Option<Real> {
    if s.n != 2 {
        return None;
    }
    let (pa, pb) = (p.feet[s.idx[0]].position, p.feet[s.idx[1]].position);
    let d = pb - pa;
    let len = d.norm();
    if len.is_nan() || len <= 0.0 {
        return None;
    }
    let u = Vec3::new(d.x / len, d.y / len, 0.0);
    Some(u.dot(&p.required.about(Vec3::new(pa.x, pa.y, 0.0)).moment))
}

fn feet_on(p: &ContactProblem) -> [bool; MAX_FEET] {
    [
        p.feet[0].in_contact,
        p.feet[1].in_contact,
        p.feet[2].in_contact,
    ]
}

/// The balance equations alone have no solution: a moment no foot can carry.
fn unbalanced(p: &ContactProblem, s: &Setup) -> Option<Fall> {
    let r = &s.ln.residual;
    let scale = s.ln.rows_b.norm().max(1.0);
    if r.norm() <= 1e-9 * scale {
        return None;
    }
    let m = Vec3::new(r[3], r[4], r[5]) * s.fs;
    Some(Fall {
        mode: FallMode::Tip,
        feet: feet_on(p),
        foot: None,
        required: m.norm(),
        available: 0.0,
        quantity: Quantity::Moment,
        safety_factor: None,
    })
}

/// Why no admissible wrench exists at the problem's safety factor.
fn classify(p: &ContactProblem, s: &Setup) -> Fall {
    let theta = 1.0 / p.safety_factor;
    let relaxed = |var: Variant| phase1(p, &setup(p, var), var, theta).is_ok();
    let mode = if relaxed(Variant {
        no_slip: true,
        free_moments: false,
    }) {
        FallMode::Slip
    } else if relaxed(Variant {
        no_slip: false,
        free_moments: true,
    }) {
        FallMode::Tip
    } else if relaxed(Variant {
        no_slip: true,
        free_moments: true,
    }) {
        FallMode::Slip
    } else {
        FallMode::PullOff
    };
    let feet = feet_on(p);
    match max_margin(p, s) {
        Some((t, x)) if t > 0.0 => {
            let (res, _) = results(p, s, &x);
            let mut worst: Option<(usize, Real)> = None;
            for &i in &s.idx[..s.n] {
                let c = &p.feet[i].contact;
                if c.limited() && c.holding > 0.0 {
                    let ratio = res[i].required_holding / c.holding;
                    if worst.is_none_or(|(_, r)| ratio > r) {
                        worst = Some((i, ratio));
                    }
                }
            }
            let (i, _) = worst.unwrap_or((s.idx[0], 0.0));
            Fall {
                mode,
                feet,
                foot: Some(i),
                required: res[i].required_holding,
                available: p.feet[i].contact.holding,
                quantity: Quantity::HoldingForce,
                safety_factor: Some(1.0 / t),
            }
        }
        _ => {
            let short = match phase1(p, s, Variant::default(), theta) {
                Ok(_) => 0.0,
                Err(sigma) => sigma * s.fs,
            };
            Fall {
                mode,
                feet,
                foot: None,
                required: short,
                available: 0.0,
                quantity: Quantity::NormalLoad,
                safety_factor: None,
            }
        }
    }
}

/// Which path a [`Solver`] call took.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Path {
    /// No foot on the surface, or a balance with no solution (a tip).
    Trivial,
    /// The closed-form minimum-norm balance met every limit.
    ClosedForm,
    /// The semismooth Newton method converged in `steps` steps, started
    /// from the previous call's multipliers when `warm`.
    Newton {
        /// Newton steps taken.
        steps: usize,
        /// Whether it started from the previous call's multipliers.
        warm: bool,
    },
    /// `max-margin` by the proximal point iteration around the lifted
    /// projection: `outer` projections, `inner` Newton steps in all,
    /// started from the previous call's optimum and multipliers when
    /// `warm`.
    Proximal {
        /// Proximal steps (lifted projections).
        outer: usize,
        /// Newton steps over all of them.
        inner: usize,
        /// Whether it started from the previous call's `max-margin`.
        warm: bool,
    },
    /// The barrier method (`max-margin`'s fallback, a fall's
    /// classification, or the Newton method's fallback).
    Barrier,
}

/// The last `max-margin` optimum, kept by [`Solver`] for the next call.
#[derive(Debug, Clone, Copy)]
struct MarginWarm {
    /// Per foot the force (N) and moment (N m), then `t`.
    z: [Real; NV],
    /// The LP's balance multipliers about the world origin: force part per
    /// N, moment part per N m (`t* = mu . (F_req, M_req)` at the optimum).
    mu: [Real; 6],
    /// The last proximal parameter (scaled).
    sigma: Real,
    feet: [bool; MAX_FEET],
}

/// What [`Solver::margin`] found. (The set-up is large, but boxing it
/// would allocate.)
#[allow(clippy::large_enum_variant)]
enum Margin {
    NoFoot,
    Unbalanced(Fall),
    /// No holding force up to `T_BIG` times the given ones suffices.
    NoneSuffices,
    Solved {
        t: Real,
        x: VecN,
        s: Setup,
    },
}

/// A contact solver that keeps the last solution's balance multipliers to
/// start the next call from (a controller calls it once per tick with a
/// problem close to the last one). Allocation-free, `Copy`, about 420
/// bytes of state (`min-norm`'s, `min-torque`'s and `max-margin`'s): one per robot, kept across ticks. After a tick with a
/// limit active the next call starts with the Newton method from those
/// multipliers (no factorisation); after one without, with the closed form
/// (one 6 x 6 Cholesky), then the Newton method from the multipliers.
/// `max-margin` ([`Solver::solve`] with [`Objective::MaxMargin`], or
/// [`Solver::safety_factor`]) keeps its own last optimum, multipliers and
/// proximal parameter and starts the proximal iteration from them. A
/// change of the feet on the surface (a phase boundary) starts cold.
///
/// [`Solver::solve`] gives the same results as [`solve`] (the same optimum to
/// round-off, the same falls); only the cost differs.
///
/// # Example
/// ```
/// use tripod_contact::{Contact, ContactProblem, Foot, Objective, Solver, Vec2, Vec3, Wrench3};
/// let foot = |x: f64| Foot { position: Vec2::new(x, 0.0), contact: Contact::IDEAL_POINT, in_contact: true };
/// let mut solver = Solver::new();
/// for k in 0..3 {
///     let p = ContactProblem {
///         required: Wrench3 { force: Vec3::new(0.0, 1.0 + 0.01 * k as f64, 0.0), moment: Vec3::zeros() },
///         feet: [foot(-0.1), foot(0.1), Foot::default()],
///         safety_factor: 1.5,
///     };
///     let s = solver.solve(&p, Objective::MinNorm).unwrap();
///     assert!((s.feet[1].force.y - (0.5 + 0.005 * k as f64)).abs() < 1e-15);
/// }
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct Solver {
    /// The balance multipliers of the last Newton or closed-form solution,
    /// unscaled, about the world origin: `(force part N, moment part N/m)`.
    warm: Option<[Real; 6]>,
    /// Whether a limit was active there: only then does the next call start
    /// with the Newton method (otherwise with the cheaper closed form).
    active: bool,
    /// The feet on the surface there: a warm start needs the same.
    feet: [bool; MAX_FEET],
    path: Option<Path>,
    /// The last `max-margin` optimum (of [`Solver::solve`] or
    /// [`Solver::safety_factor`]).
    margin: Option<MarginWarm>,
    /// `min-torque`'s warm start ([`Solver::solve_min_torque`]).
    torque: fast_torque::Warm,
}

impl Solver {
    /// A solver with no previous solution (its first call is a cold one).
    pub const fn new() -> Self {
        Self {
            warm: None,
            active: false,
            feet: [false; MAX_FEET],
            path: None,
            margin: None,
            torque: fast_torque::Warm {
                nu: None,
                active: false,
                feet: [false; MAX_FEET],
            },
        }
    }

    /// Forgets the previous solution: the next call is a cold one.
    pub fn reset(&mut self) {
        self.warm = None;
        self.margin = None;
        self.torque.nu = None;
        self.torque.active = false;
    }

    /// Like [`safety_factor`], started from the previous `max-margin`
    /// optimum of this solver (of this method or of [`Solver::solve`] with
    /// [`Objective::MaxMargin`]) when the feet on the surface are the same:
    /// the per-sample safety factor of a caller that solves `min-norm` for
    /// the wrenches. The same `s*` as [`safety_factor`] to round-off.
    ///
    /// # Errors
    /// Those of [`safety_factor`].
    pub fn safety_factor(&mut self, p: &ContactProblem) -> Result<Option<SafetyFactor>, Error> {
        self.path = None;
        check(p)?;
        Ok(match self.margin(p) {
            Margin::Solved { t, .. } => Some(margin_of(t)),
            _ => None,
        })
    }

    /// `max-margin`'s `t*` and point: warm by the proximal point method
    /// from the stored optimum (no factorisation of the balance), else
    /// cold by it from the least-norm balance, else by the barrier method
    /// (`docs/stability.md`, section 4).
    fn margin(&mut self, p: &ContactProblem) -> Margin {
        if let Some(w) = self.margin
            && w.feet == feet_on(p)
        {
            let s = setup_rows(p, Variant::default(), Factor::None);
            if s.n > 0 {
                let (sets, hmax) = lifted_sets(p, &s);
                let (z0, mu0) = w.start(&s, hmax);
                if let Some(pr) =
                    fast::max_margin(&s.ln.rows, &s.ln.rows_b, &sets, &z0, &mu0, w.sigma)
                    && let Some(pr) = accept_margin(p, &s, pr, hmax)
                {
                    self.path = Some(Path::Proximal {
                        outer: pr.outer,
                        inner: pr.inner,
                        warm: true,
                    });
                    self.margin = Some(MarginWarm::new(&s, &pr, hmax));
                    return Margin::Solved {
                        t: pr.z[SHIFT],
                        x: pr.z,
                        s,
                    };
                }
            }
        }
        self.margin = None;
        let s = setup_with(p, Variant::default(), true);
        if s.n == 0 {
            self.path = Some(Path::Trivial);
            return Margin::NoFoot;
        }
        if let Some(fall) = unbalanced(p, &s) {
            self.path = Some(Path::Trivial);
            return Margin::Unbalanced(fall);
        }
        if !s.idx[..s.n].iter().any(|&i| p.feet[i].contact.limited()) {
            // No limit at all: the least-norm balance, t* = 0.
            self.path = Some(Path::ClosedForm);
            let mut x = s.ln.x;
            x[SHIFT] = 0.0;
            return Margin::Solved { t: 0.0, x, s };
        }
        let (sets, hmax) = lifted_sets(p, &s);
        let mut z0 = s.ln.x;
        z0[SHIFT] = margin_start(&sets, &z0);
        if let Some(pr) = fast::max_margin(
            &s.ln.rows,
            &s.ln.rows_b,
            &sets,
            &z0,
            &Vec6::zeros(),
            fast::SIGMA0,
        ) && let Some(pr) = accept_margin(p, &s, pr, hmax)
        {
            self.path = Some(Path::Proximal {
                outer: pr.outer,
                inner: pr.inner,
                warm: false,
            });
            if s.ln.plain {
                self.margin = Some(MarginWarm::new(&s, &pr, hmax));
            }
            return Margin::Solved {
                t: pr.z[SHIFT],
                x: pr.z,
                s,
            };
        }
        self.path = Some(Path::Barrier);
        // The barrier path needs the orthogonalised rows.
        let s = setup(p, Variant::default());
        match max_margin(p, &s) {
            Some((t, x)) => Margin::Solved { t, x, s },
            None => Margin::NoneSuffices,
        }
    }

    /// `max-margin` under [`Solver::solve`].
    fn solve_max_margin(&mut self, p: &ContactProblem) -> Result<Solution, Error> {
        let theta = 1.0 / p.safety_factor;
        match self.margin(p) {
            Margin::NoFoot => {
                if p.required.force.norm() + p.required.moment.norm() > 0.0 {
                    self.path = None;
                    return Err(Error::NoContact);
                }
                Ok(Solution {
                    feet: [FootResult::default(); MAX_FEET],
                    residual: p.required,
                    line_moment: None,
                    safety_factor: Some(SafetyFactor::Unlimited),
                    iterative: false,
                })
            }
            Margin::Unbalanced(fall) => Err(Error::Falls(fall)),
            Margin::NoneSuffices => {
                let s = setup(p, Variant::default());
                Err(Error::Falls(classify(p, &s)))
            }
            Margin::Solved { t, x, s } => {
                if t > theta * (1.0 + 1e-9) {
                    let s = setup(p, Variant::default());
                    return Err(Error::Falls(classify(p, &s)));
                }
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(Error::Solver);
                }
                let (feet, residual) = results(p, &s, &x);
                Ok(Solution {
                    feet,
                    residual,
                    line_moment: line_moment(p, &s),
                    safety_factor: Some(margin_of(t)),
                    iterative: true,
                })
            }
        }
    }

    /// The path the last call took (`None` before the first call, or after
    /// an input error).
    pub fn last_path(&self) -> Option<Path> {
        self.path
    }

    /// Like [`solve`], started from the previous call's solution.
    ///
    /// # Errors
    /// Those of [`solve`].
    pub fn solve(&mut self, p: &ContactProblem, objective: Objective) -> Result<Solution, Error> {
        self.path = None;
        let r = self.solve_inner(p, objective);
        if r.is_err() {
            self.warm = None;
        }
        r
    }

    /// `min-norm` by the Newton method from the previous multipliers
    /// alone, with no factorisation of the balance: `None` (nothing
    /// changed) when there are none or it does not converge.
    fn warm_min_norm(&mut self, p: &ContactProblem) -> Option<Solution> {
        self.warm?;
        let s = setup_rows(p, Variant::default(), Factor::None);
        if s.n == 0 {
            return None;
        }
        let start = self.start(&s)?;
        let theta = 1.0 / p.safety_factor;
        let sets = foot_sets(p, &s, theta);
        let nt = fast::newton(&s.ln.rows, &s.ln.rows_b, &sets, start);
        if !nt.converged || !nt.x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let prog = program(p, &s, Variant::default(), Kind::MinNorm { theta });
        if !meets(&prog, &nt.x) {
            return None;
        }
        self.path = Some(Path::Newton {
            steps: nt.steps,
            warm: true,
        });
        self.store(&s, &nt.lambda);
        // Whether a limit is active: the closed form's test (`A' lambda` is
        // the closed form's point when no limit is).
        let iterative = !meets(&prog, &(s.ln.rows.transpose() * nt.lambda));
        self.active = iterative;
        let (feet, residual) = results(p, &s, &nt.x);
        Some(Solution {
            feet,
            residual,
            line_moment: line_moment(p, &s),
            safety_factor: None,
            iterative,
        })
    }

    fn store(&mut self, s: &Setup, lambda: &Vec6) {
        if !s.ln.plain {
            self.warm = None;
            return;
        }
        let lf = Vec3::new(lambda[0], lambda[1], lambda[2]);
        let lm = Vec3::new(lambda[3], lambda[4], lambda[5]);
        let p0 = Vec3::new(s.p0.x, s.p0.y, 0.0);
        let f = (lf - lm.cross(&p0)) * s.fs;
        let m = lm * s.fs;
        self.warm = Some([f.x, f.y, f.z, m.x, m.y, m.z]);
        for i in 0..MAX_FEET {
            self.feet[i] = s.idx[..s.n].contains(&i);
        }
    }

    fn start(&self, s: &Setup) -> Option<Vec6> {
        let w = self.warm?;
        for i in 0..MAX_FEET {
            if self.feet[i] != s.idx[..s.n].contains(&i) {
                return None;
            }
        }
        if !s.ln.plain {
            return None;
        }
        let lm = Vec3::new(w[3], w[4], w[5]) / s.fs;
        let p0 = Vec3::new(s.p0.x, s.p0.y, 0.0);
        let lf = Vec3::new(w[0], w[1], w[2]) / s.fs + lm.cross(&p0);
        let l = Vec6::new(lf.x, lf.y, lf.z, lm.x, lm.y, lm.z);
        l.iter().all(|v| v.is_finite()).then_some(l)
    }

    fn solve_inner(&mut self, p: &ContactProblem, objective: Objective) -> Result<Solution, Error> {
        check(p)?;
        if objective == Objective::MinTorque {
            return Err(Error::TorqueData);
        }
        if objective == Objective::MaxMargin {
            return self.solve_max_margin(p);
        }
        if objective == Objective::MinNorm
            && self.active
            && self.feet == feet_on(p)
            && let Some(sol) = self.warm_min_norm(p)
        {
            return Ok(sol);
        }
        let mut s = setup_with(p, Variant::default(), objective == Objective::MinNorm);
        if s.n == 0 {
            if p.required.force.norm() + p.required.moment.norm() > 0.0 {
                return Err(Error::NoContact);
            }
            self.path = Some(Path::Trivial);
            return Ok(Solution {
                feet: [FootResult::default(); MAX_FEET],
                residual: p.required,
                line_moment: None,
                safety_factor: (objective == Objective::MaxMargin)
                    .then_some(SafetyFactor::Unlimited),
                iterative: false,
            });
        }
        if let Some(fall) = unbalanced(p, &s) {
            self.path = Some(Path::Trivial);
            return Err(Error::Falls(fall));
        }
        let theta = 1.0 / p.safety_factor;
        let (x, iterative, margin) = match objective {
            Objective::MinNorm => {
                let prog = program(p, &s, Variant::default(), Kind::MinNorm { theta });
                if meets(&prog, &s.ln.x) {
                    self.path = Some(Path::ClosedForm);
                    let l = s.ln.lambda;
                    self.store(&s, &l);
                    self.active = false;
                    (s.ln.x, false, None)
                } else {
                    let warm = self.start(&s);
                    let sets = foot_sets(p, &s, theta);
                    let nt =
                        fast::newton(&s.ln.rows, &s.ln.rows_b, &sets, warm.unwrap_or(s.ln.lambda));
                    if nt.converged && meets(&prog, &nt.x) {
                        self.path = Some(Path::Newton {
                            steps: nt.steps,
                            warm: warm.is_some(),
                        });
                        self.store(&s, &nt.lambda);
                        self.active = true;
                        (nt.x, true, None)
                    } else {
                        self.warm = None;
                        self.path = Some(Path::Barrier);
                        // The barrier path needs the orthogonalised rows.
                        s = setup(p, Variant::default());
                        let prog = program(p, &s, Variant::default(), Kind::MinNorm { theta });
                        let Ok(mut x) = phase1(p, &s, Variant::default(), theta) else {
                            return Err(Error::Falls(classify(p, &s)));
                        };
                        if !prog.barrier(&mut x, GAP, &|_| false) {
                            return Err(Error::Solver);
                        }
                        (x, true, None)
                    }
                }
            }
            Objective::MinTorque => return Err(Error::TorqueData),
            Objective::MaxMargin => return self.solve_max_margin(p),
        };
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Solver);
        }
        let (feet, residual) = results(p, &s, &x);
        Ok(Solution {
            feet,
            residual,
            line_moment: line_moment(p, &s),
            safety_factor: margin,
            iterative,
        })
    }
}

/// The feet's admissible sets of `min-norm` at `theta` (scaled), for the
/// Newton method.
fn foot_sets(p: &ContactProblem, s: &Setup, theta: Real) -> [FootSet; MAX_FEET] {
    let mut sets = [FootSet::default(); MAX_FEET];
    for &i in &s.idx[..s.n] {
        let c = &p.feet[i].contact;
        let set = &mut sets[i];
        set.on = true;
        if !c.limited() {
            continue;
        }
        set.limited = true;
        set.h = theta * c.holding / s.fs;
        if c.mu.is_finite() {
            set.groups[set.ng] = (0, 2, c.mu);
            set.ng += 1;
        }
        if s.tilt[i] {
            set.groups[set.ng] = (3, 2, c.tilt_arm / s.ell[i]);
            set.ng += 1;
        }
        if s.twist[i] {
            set.groups[set.ng] = (5, 1, c.twist_arm / s.ell[i]);
            set.ng += 1;
        }
    }
    sets
}

/// Shares the required wrench among the feet on the surface under
/// `objective`, within every foot's limits at the problem's safety factor.
///
/// `min-norm`: the closed-form minimum-norm balance is returned when it
/// meets every limit; otherwise a semismooth Newton method on the six
/// balance multipliers runs. `max-margin`: a proximal point iteration of
/// such projections (lifted by `t`). The barrier method runs when either
/// does not converge within its bounds, and to classify a fall
/// (`docs/stability.md`, section 4). A cold call: [`Solver`] starts from
/// the previous solution. Allocates nothing.
///
/// Fails with [`Error::NonFinite`] or [`Error::Parameter`] for bad input,
/// [`Error::NoContact`] when no foot is on the surface but a wrench is
/// required, [`Error::Falls`] when no admissible wrench exists (with the
/// mode and the required and available values), and [`Error::Solver`] if
/// the barrier method breaks down (not seen on finite input).
///
/// # Example
/// Two ideal point feet under a 1 N upward load between them share it:
/// ```
/// use tripod_contact::{Contact, ContactProblem, Foot, Objective, Vec2, Vec3, Wrench3, solve};
/// let foot = |x: f64| Foot { position: Vec2::new(x, 0.0), contact: Contact::IDEAL_POINT, in_contact: true };
/// let p = ContactProblem {
///     required: Wrench3 { force: Vec3::new(0.0, 1.0, 0.0), moment: Vec3::zeros() },
///     feet: [foot(-0.1), foot(0.1), Foot::default()],
///     safety_factor: 1.5,
/// };
/// let s = solve(&p, Objective::MinNorm).unwrap();
/// assert!((s.feet[0].force.y - 0.5).abs() < 1e-15);
/// ```
pub fn solve(p: &ContactProblem, objective: Objective) -> Result<Solution, Error> {
    Solver::new().solve(p, objective)
}

/// The robot's safety factor `s*` alone (the [`Objective::MaxMargin`]
/// program), whatever the problem's own safety factor: `Ok(None)` when no
/// holding force would do (the balance has no solution, or resting feet
/// cannot hold it). A cold call of [`Solver::safety_factor`] (the proximal
/// point path, the barrier method as its fallback).
///
/// Fails with [`Error::NonFinite`] or [`Error::Parameter`] for bad input.
pub fn safety_factor(p: &ContactProblem) -> Result<Option<SafetyFactor>, Error> {
    Solver::new().safety_factor(p)
}

/// [`safety_factor`] by the barrier method alone (the fast path's
/// fallback): the tests' second reference. Not part of the stable API.
///
/// # Errors
/// Those of [`safety_factor`].
#[doc(hidden)]
pub fn safety_factor_by_barrier(p: &ContactProblem) -> Result<Option<SafetyFactor>, Error> {
    check(p)?;
    let s = setup(p, Variant::default());
    if s.n == 0 || unbalanced(p, &s).is_some() {
        return Ok(None);
    }
    Ok(max_margin(p, &s).map(|(t, _)| margin_of(t)))
}

/// The torque map of the support legs in the scaled unknowns: `tau_i / fs =
/// t_i - G_i x` (rows `2k, 2k + 1` for the `k`-th foot on the surface),
/// and the weight `w = 1 / L^2`.
fn torque_map(s: &Setup, legs: &[LegTorque; MAX_FEET]) -> (Rows, Vec6, Real) {
    let mut g = Rows::zeros();
    let mut t = Vec6::zeros();
    let mut j2 = 0.0;
    for (k, &i) in s.idx[..s.n].iter().enumerate() {
        let jac = &legs[i].jacobian;
        j2 += jac.norm_squared();
        for r in 0..2 {
            // tau = tau0 - J' f - [1, 1] m_z.
            g[(2 * k + r, 6 * i)] = jac[(0, r)];
            g[(2 * k + r, 6 * i + 1)] = jac[(1, r)];
            if s.twist[i] {
                g[(2 * k + r, 6 * i + 5)] = s.ell[i];
            }
            t[2 * k + r] = legs[i].torque[r] / s.fs;
        }
    }
    let l2 = (j2 / (2.0 * s.n as Real)).max(1e-12);
    (g, t, 1.0 / l2)
}

/// Shares the required wrench among the feet under `min-torque`
/// ([`Objective::MinTorque`]): the support legs' joint torques `tau_i =
/// tau0_i - J_i^T f_t,i - [1, 1]^T m_iz` as small as possible in the sum of
/// squares, then the `min-norm` cost as small as possible among those (the
/// out-of-plane block costs no motor torque: it takes its minimum norm),
/// within every foot's limits (`docs/stability.md`, section 4).
///
/// With no limit active this is exact and closed-form (the torque least
/// squares on the balance's null space, its minimum-norm solution); with a
/// limit active it minimises `w sum |tau_i|^2 + (MIN_TORQUE_DELTA / 2)
/// min-norm` ([`MIN_TORQUE_DELTA`]) by a semismooth Newton method on the
/// balance and torque multipliers, the barrier method when that does not
/// converge. A cold call: [`Solver::solve_min_torque`] starts from the
/// previous solution. `legs[i]` is read for the feet on the surface only.
/// Allocates nothing.
///
/// # Errors
/// Those of [`solve`], and [`Error::NonFinite`] for a support leg's
/// non-finite Jacobian or torque.
pub fn solve_min_torque(
    p: &ContactProblem,
    legs: &[LegTorque; MAX_FEET],
) -> Result<Solution, Error> {
    Solver::new().solve_min_torque(p, legs)
}

/// [`solve_min_torque`] with the barrier method on every limit-active
/// problem (no Newton method): the reference of the tests and the bench.
#[doc(hidden)]
pub fn solve_min_torque_barrier(
    p: &ContactProblem,
    legs: &[LegTorque; MAX_FEET],
) -> Result<Solution, Error> {
    Solver::new().min_torque_inner(p, legs, false)
}

/// The balance residual (N, N m) above which `min-torque`'s Newton answer
/// goes to the barrier method (its round-off, `eps |A' lambda + G' mu|`,
/// is larger where the torque multipliers are).
const MIN_TORQUE_BALANCE: Real = 5e-10;

impl Solver {
    /// Like [`solve_min_torque`], started from the previous call's
    /// multipliers when a limit was active there and the same feet are on
    /// the surface (the Newton method on the balance and torque
    /// multipliers, `docs/stability.md`, section 4); [`Solver::last_path`]
    /// tells the path. Allocates nothing.
    ///
    /// # Errors
    /// Those of [`solve_min_torque`].
    pub fn solve_min_torque(
        &mut self,
        p: &ContactProblem,
        legs: &[LegTorque; MAX_FEET],
    ) -> Result<Solution, Error> {
        self.path = None;
        let r = self.min_torque_inner(p, legs, true);
        if r.is_err() {
            self.torque.nu = None;
            self.torque.active = false;
        }
        r
    }

    /// `min-torque` with a limit active by the Newton method from the
    /// stored multipliers, with no factorisation: `None` when there are
    /// none, it does not converge, or no limit is active at its optimum
    /// (then the closed form is the answer).
    fn warm_min_torque(
        &mut self,
        p: &ContactProblem,
        legs: &[LegTorque; MAX_FEET],
    ) -> Option<Solution> {
        let s = setup_rows(p, Variant::default(), Factor::None);
        if s.n == 0 {
            return None;
        }
        let (g, t, w) = torque_map(&s, legs);
        let sc = (2.0 * w / MIN_TORQUE_DELTA).sqrt();
        let (l0, m0) = self.torque.start([s.p0.x, s.p0.y], s.fs, sc, feet_on(p))?;
        let theta = 1.0 / p.safety_factor;
        let sets = foot_sets(p, &s, theta);
        let nt = fast_torque::newton(&s.ln.rows, &s.ln.rows_b, &g, &t, sc, &sets, l0, m0);
        if !nt.converged
            || !nt.clipped
            || nt.balance * s.fs > MIN_TORQUE_BALANCE
            || !nt.x.iter().all(|v| v.is_finite())
        {
            return None;
        }
        let prog = program(p, &s, Variant::default(), Kind::MinNorm { theta });
        if !meets(&prog, &nt.x) {
            return None;
        }
        self.path = Some(Path::Newton {
            steps: nt.steps,
            warm: true,
        });
        self.torque.store(
            ([s.p0.x, s.p0.y], s.fs, sc),
            (&nt.lambda, &nt.mu),
            feet_on(p),
            true,
        );
        let (feet, residual) = results(p, &s, &nt.x);
        Some(Solution {
            feet,
            residual,
            line_moment: line_moment(p, &s),
            safety_factor: None,
            iterative: true,
        })
    }

    /// The cold (or, after a failed warm call, warm) Newton method of
    /// `min-torque` with a limit active, on the plain balance rows: the
    /// scaled optimum, or `None` (then the barrier method runs).
    fn newton_min_torque(
        &mut self,
        p: &ContactProblem,
        (g, t, w): (&Rows, &Vec6, Real),
        prog: &Program,
    ) -> Option<VecN> {
        let s = setup_rows(p, Variant::default(), Factor::None);
        let sc = (2.0 * w / MIN_TORQUE_DELTA).sqrt();
        let warm = self.torque.start([s.p0.x, s.p0.y], s.fs, sc, feet_on(p));
        let sets = foot_sets(p, &s, 1.0 / p.safety_factor);
        let (l0, m0) = warm.unwrap_or((Vec6::zeros(), Vec6::zeros()));
        let nt = fast_torque::newton(&s.ln.rows, &s.ln.rows_b, g, t, sc, &sets, l0, m0);
        if !nt.converged
            || nt.balance * s.fs > MIN_TORQUE_BALANCE
            || !nt.x.iter().all(|v| v.is_finite())
            || !meets(prog, &nt.x)
        {
            return None;
        }
        self.path = Some(Path::Newton {
            steps: nt.steps,
            warm: warm.is_some(),
        });
        self.torque.store(
            ([s.p0.x, s.p0.y], s.fs, sc),
            (&nt.lambda, &nt.mu),
            feet_on(p),
            nt.clipped,
        );
        Some(nt.x)
    }

    /// `min-torque`; with `newton` false the barrier method solves every
    /// limit-active problem (the tests' reference).
    fn min_torque_inner(
        &mut self,
        p: &ContactProblem,
        legs: &[LegTorque; MAX_FEET],
        newton: bool,
    ) -> Result<Solution, Error> {
        check(p)?;
        for (f, l) in p.feet.iter().zip(legs) {
            if f.in_contact
                && !(l.jacobian.iter().all(|v| v.is_finite())
                    && l.torque.iter().all(|v| v.is_finite()))
            {
                return Err(Error::NonFinite {
                    what: "leg Jacobian or torque",
                });
            }
        }
        if newton
            && self.torque.active
            && self.torque.feet == feet_on(p)
            && let Some(sol) = self.warm_min_torque(p, legs)
        {
            return Ok(sol);
        }
        let s = setup(p, Variant::default());
        if s.n == 0 {
            let r = Solver::new().solve(p, Objective::MinNorm);
            self.path = r.is_ok().then_some(Path::Trivial);
            return r;
        }
        if let Some(fall) = unbalanced(p, &s) {
            self.path = Some(Path::Trivial);
            return Err(Error::Falls(fall));
        }
        let theta = 1.0 / p.safety_factor;
        let (g, t, w) = torque_map(&s, legs);
        // The balance's null space: P = I - sum_k r_k r_k' / |r_k|^2 over the
        // kept (orthogonal) rows, on the active unknowns.
        let mut proj = MatN::zeros();
        for k in 0..NV {
            if s.active[k] {
                proj[(k, k)] = 1.0;
            }
        }
        for r in 0..6 {
            if s.ln.dropped[r] {
                continue;
            }
            let row = s.ln.rows.row(r).transpose();
            let nn = row.norm_squared();
            if nn > 0.0 {
                proj -= row * row.transpose() / nn;
            }
        }
        // x = x_p + P G' (G P G')^+ (t - G x_p): the torque least squares on the
        // null space, its minimum-norm solution.
        let gp = g * proj;
        let m = gp * g.transpose();
        let eig = nalgebra::SymmetricEigen::new(m);
        let lmax = eig
            .eigenvalues
            .iter()
            .fold(0.0 as Real, |a, &v| a.max(v.abs()));
        let r = t - g * s.ln.x;
        let ur = eig.eigenvectors.transpose() * r;
        let mut c = Vec6::zeros();
        for k in 0..6 {
            let l = eig.eigenvalues[k];
            if l > 1e-12 * lmax && l > 0.0 {
                c[k] = ur[k] / l;
            }
        }
        let x0: VecN = s.ln.x + gp.transpose() * (eig.eigenvectors * c);
        let x0 = program(p, &s, Variant::default(), Kind::MinNorm { theta }).project(&x0);
        let mut prog = program(p, &s, Variant::default(), Kind::MinNorm { theta });
        let (x, iterative) = if meets(&prog, &x0) {
            self.path = Some(Path::ClosedForm);
            self.torque.active = false;
            (x0, false)
        } else if let Some(x) = newton
            .then(|| self.newton_min_torque(p, (&g, &t, w), &prog))
            .flatten()
        {
            (x, true)
        } else {
            self.path = Some(Path::Barrier);
            self.torque.nu = None;
            self.torque.active = false;
            for k in 0..NV {
                if s.active[k] {
                    prog.quad[k] = MIN_TORQUE_DELTA;
                }
            }
            prog.q = Some((
                g.transpose() * g * (2.0 * w),
                g.transpose() * t * (-2.0 * w),
            ));
            let Ok(mut x) = phase1(p, &s, Variant::default(), theta) else {
                return Err(Error::Falls(classify(p, &s)));
            };
            if !prog.barrier(&mut x, GAP, &|_| false) {
                return Err(Error::Solver);
            }
            (x, true)
        };
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Solver);
        }
        let (feet, residual) = results(p, &s, &x);
        Ok(Solution {
            feet,
            residual,
            line_moment: line_moment(p, &s),
            safety_factor: None,
            iterative,
        })
    }
}
