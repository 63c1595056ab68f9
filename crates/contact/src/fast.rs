//! The fast solvers: `min-norm` by a semismooth Newton method on the six
//! balance multipliers (`docs/stability.md`, section 4, "The solvers").
//!
//! In the scaled unknowns `x` the program is `min |x|^2 / 2` subject to `A x
//! = b` and `x in K`, `K` the product of the feet's admissible sets. Its dual
//! is the unconstrained, convex, once continuously differentiable
//! `phi(l) = |A' l|^2 / 2 - dist(A' l, K)^2 / 2 - b' l` with gradient `A P(A'
//! l) - b`, `P` the Euclidean projection onto `K`. A root `l*` of the
//! gradient gives the optimum `x* = P(A' l*)`: it lies in `K` by
//! construction and `A' l* - x*` is in the normal cone of `K` at `x*`, so the
//! KKT conditions hold exactly. Newton steps use `A J A'` with `J` an
//! element of the generalised Jacobian of `P` (strongly semismooth for
//! second-order cones), regularised, with an Armijo line search on `phi`.
//! Six unknowns, whatever the limits: a 6 x 6 Cholesky per step.
//!
//! Projection onto one foot's set (the cones share the effective normal load
//! `N`): for a fixed `N` each cone's vector is clipped radially to `c_j N`,
//! so the projection is the 1-D convex piecewise-quadratic problem `min_{N >=
//! 0} (N - n0)^2 + sum_j max(0, r_j - c_j N)^2`, solved exactly over its (at
//! most three) breakpoints `r_j / c_j`.
//!
//! `max-margin` ([`max_margin`]): the proximal point iteration `z_{k+1} =
//! P_F(z_k - sigma_k e_t)` on the LP `min t` over the balance and the feet's
//! sets lifted by `t`; each step is the same dual Newton method with the
//! lifted projection ([`project_lifted`]: `t` from a piecewise-linear
//! scalar equation, exactly), section 4 item 3 of `docs/stability.md`.

use crate::program::{NV, Rows, SHIFT, Vec6, VecN};
use crate::{MAX_FEET, Real};
use nalgebra::SMatrix;

pub(crate) type Mat6 = SMatrix<Real, 6, 6>;

/// The most Newton steps the fast method takes before the barrier method
/// takes over.
pub(crate) const MAX_NEWTON: usize = 30;
/// `|A x - b|` (scaled) at which it stops.
const TOL: Real = 1e-13;

/// One foot's admissible set, scaled: `N = x_fz + h >= 0` and `|x_g| <= c
/// N` for each group `g` (offset in the foot's block, length, `c`).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct FootSet {
    pub on: bool,
    pub limited: bool,
    pub h: Real,
    pub groups: [(usize, usize, Real); 3],
    pub ng: usize,
}

/// Projects the foot block `y` (6 entries) onto `set`; writes the
/// projection into `z` and the Jacobian `J` (6 x 6, symmetric) into `jac`.
fn project(set: &FootSet, y: &[Real; 6], z: &mut [Real; 6], jac: &mut Mat6) {
    *z = *y;
    jac.fill_with_identity();
    if !set.limited {
        return;
    }
    let n0 = y[2] + set.h;
    let mut r = [0.0; 3];
    let mut bp = [0.0; 3];
    let mut sum_cr = 0.0;
    for (j, &(o, len, c)) in set.groups[..set.ng].iter().enumerate() {
        let mut s = 0.0;
        for k in o..o + len {
            s += y[k] * y[k];
        }
        r[j] = s.sqrt();
        bp[j] = r[j] / c;
        sum_cr += c * r[j];
    }
    // D(N) = N - n0 - sum_j c_j max(0, r_j - c_j N), increasing.
    if -n0 - sum_cr >= 0.0 {
        // The apex: N = 0, every group zero.
        z[2] = -set.h;
        jac[(2, 2)] = 0.0;
        for &(o, len, _) in &set.groups[..set.ng] {
            for k in o..o + len {
                z[k] = 0.0;
                jac[(k, k)] = 0.0;
            }
        }
        return;
    }
    // The groups by breakpoint, ascending (at most three: insertion sort).
    let mut order = [0usize, 1, 2];
    let ng = set.ng;
    for a in 1..ng {
        let mut b = a;
        while b > 0 && bp[order[b - 1]] > bp[order[b]] {
            order.swap(b - 1, b);
            b -= 1;
        }
    }
    // Interval k: N in [bp[order[k-1]], bp[order[k]]], clipped groups
    // order[k..].
    let mut n = n0;
    let mut clipped = [false; 3];
    for k in 0..=ng {
        let lo = if k == 0 { 0.0 } else { bp[order[k - 1]] };
        let hi = if k < ng { bp[order[k]] } else { Real::INFINITY };
        let (mut num, mut den) = (n0, 1.0);
        for &j in &order[k..ng] {
            let c = set.groups[j].2;
            num += c * r[j];
            den += c * c;
        }
        let cand = num / den;
        if cand <= hi || k == ng {
            n = cand.max(lo);
            for &j in &order[k..ng] {
                clipped[j] = true;
            }
            break;
        }
    }
    z[2] = n - set.h;
    // J = u u' / s + sum_clipped (c N / r) (I - v v') on the group's
    // entries, u = e_fz + sum_clipped c v (v the unit direction).
    let mut u = [0.0; 6];
    u[2] = 1.0;
    let mut s = 1.0;
    for j in 0..ng {
        if !clipped[j] {
            continue;
        }
        let (o, len, c) = set.groups[j];
        let f = c * n / r[j];
        s += c * c;
        for k in o..o + len {
            let v = y[k] / r[j];
            z[k] = y[k] * f;
            u[k] = c * v;
            for l in o..o + len {
                let vl = y[l] / r[j];
                jac[(k, l)] = f * (if k == l { 1.0 } else { 0.0 } - v * vl);
            }
        }
    }
    jac[(2, 2)] = 0.0;
    for a in 0..6 {
        if u[a] == 0.0 {
            continue;
        }
        for b in 0..6 {
            jac[(a, b)] += u[a] * u[b] / s;
        }
    }
}

/// The projection of `y` onto `K` (all feet) and, when `jac` is given, the
/// per-foot Jacobians.
pub(crate) fn project_all(
    sets: &[FootSet; MAX_FEET],
    y: &VecN,
    z: &mut VecN,
    jac: Option<&mut [Mat6; MAX_FEET]>,
) {
    let mut scratch = [Mat6::zeros(); MAX_FEET];
    let jacs = match jac {
        Some(j) => j,
        None => &mut scratch,
    };
    for (i, set) in sets.iter().enumerate() {
        let mut yb = [0.0; 6];
        let mut zb = [0.0; 6];
        for k in 0..6 {
            yb[k] = y[6 * i + k];
        }
        if set.on {
            project(set, &yb, &mut zb, &mut jacs[i]);
        } else {
            jacs[i].fill(0.0);
        }
        for k in 0..6 {
            z[6 * i + k] = zb[k];
        }
    }
    z[NV - 1] = 0.0;
}

/// The dual function `phi` and, in `z` and `jac`, the projection at `l` and
/// its Jacobians.
fn phi(
    a: &Rows,
    b: &Vec6,
    sets: &[FootSet; MAX_FEET],
    l: &Vec6,
    z: &mut VecN,
    jac: &mut [Mat6; MAX_FEET],
) -> Real {
    let y = a.transpose() * l;
    project_all(sets, &y, z, Some(jac));
    y.dot(z) - 0.5 * z.norm_squared() - b.dot(l)
}

/// How the fast method ended.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Newton {
    /// The optimum, scaled (meaningful when `converged`).
    pub x: VecN,
    /// The multipliers of the rows of `a`.
    pub lambda: Vec6,
    pub steps: usize,
    pub converged: bool,
}

/// `V = sum_i A_i J_i A_i'` over the feet on (`A_i` the foot's six columns
/// of `a`, `J_i` its projection's Jacobian).
fn feet_schur(a: &Rows, sets: &[FootSet; MAX_FEET], jac: &[Mat6; MAX_FEET]) -> Mat6 {
    let mut v = Mat6::zeros();
    for (i, set) in sets.iter().enumerate() {
        if !set.on {
            continue;
        }
        let ai = a.fixed_view::<6, 6>(0, 6 * i);
        v += ai * jac[i] * ai.transpose();
    }
    v
}

/// The semismooth Newton method from the multipliers `lambda` (rows of `a`,
/// right-hand sides `b`); at most [`MAX_NEWTON`] steps.
pub(crate) fn newton(a: &Rows, b: &Vec6, sets: &[FootSet; MAX_FEET], lambda: Vec6) -> Newton {
    let mut l = lambda;
    let mut z = VecN::zeros();
    let mut jac = [Mat6::zeros(); MAX_FEET];
    let scale = 1.0 + b.norm();
    let mut f0 = phi(a, b, sets, &l, &mut z, &mut jac);
    let mut zt = VecN::zeros();
    let mut jt = [Mat6::zeros(); MAX_FEET];
    for step in 0..MAX_NEWTON {
        let grad = a * z - b;
        let gn = grad.norm();
        if !gn.is_finite() {
            break;
        }
        if gn <= TOL * scale {
            return Newton {
                x: z,
                lambda: l,
                steps: step,
                converged: true,
            };
        }
        let mut v = feet_schur(a, sets, &jac);
        let mu = 1e-12 * (1.0 + v.trace()) + 1e-3 * gn.min(1.0);
        for k in 0..6 {
            v[(k, k)] += mu;
        }
        let Some(ch) = v.cholesky() else {
            break;
        };
        let d = -ch.solve(&grad);
        let slope = grad.dot(&d);
        let mut s = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let ln = l + d * s;
            let f = phi(a, b, sets, &ln, &mut zt, &mut jt);
            // Armijo on phi, or (where phi's decrease is below its
            // round-off, near the root) a halved gradient.
            if f <= f0 + 1e-4 * s * slope || (a * zt - b).norm() <= 0.5 * gn {
                l = ln;
                f0 = f;
                z = zt;
                jac = jt;
                accepted = true;
                break;
            }
            s *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    Newton {
        x: z,
        lambda: l,
        steps: MAX_NEWTON,
        converged: false,
    }
}

// ---------------------------------------------------------------------
// max-margin: proximal point around the lifted projection
// (`docs/stability.md`, section 4, "max-margin by proximal point").
// ---------------------------------------------------------------------

/// One foot's cone data at a point `y`: the groups' radii and breakpoints
/// in ascending order, for the effective normal load `N(n0)` of the
/// projection (piecewise linear and nondecreasing in `n0`).
#[derive(Debug, Clone, Copy, Default)]
struct Radii {
    r: [Real; 3],
    c: [Real; 3],
    bp: [Real; 3],
    order: [usize; 3],
    ng: usize,
}

impl Radii {
    fn new(set: &FootSet, y: &[Real]) -> Self {
        let mut out = Radii {
            ng: set.ng,
            order: [0, 1, 2],
            ..Radii::default()
        };
        for (j, &(o, len, c)) in set.groups[..set.ng].iter().enumerate() {
            let mut s = 0.0;
            for v in &y[o..o + len] {
                s += v * v;
            }
            out.r[j] = s.sqrt();
            out.c[j] = c;
            out.bp[j] = out.r[j] / c;
        }
        for a in 1..out.ng {
            let mut b = a;
            while b > 0 && out.bp[out.order[b - 1]] > out.bp[out.order[b]] {
                out.order.swap(b - 1, b);
                b -= 1;
            }
        }
        out
    }

    /// The projection's `N` for the unshifted load `n0` (as in [`project`]).
    fn n(&self, n0: Real) -> Real {
        let ng = self.ng;
        let sum_cr: Real = (0..ng).map(|j| self.c[j] * self.r[j]).sum();
        if -n0 - sum_cr >= 0.0 {
            return 0.0;
        }
        for k in 0..=ng {
            let lo = if k == 0 {
                0.0
            } else {
                self.bp[self.order[k - 1]]
            };
            let hi = if k < ng {
                self.bp[self.order[k]]
            } else {
                Real::INFINITY
            };
            let (mut num, mut den) = (n0, 1.0);
            for &j in &self.order[k..ng] {
                num += self.c[j] * self.r[j];
                den += self.c[j] * self.c[j];
            }
            let cand = num / den;
            if cand <= hi || k == ng {
                return cand.max(lo);
            }
        }
        n0.max(0.0)
    }

    /// The slope `dN/dn0` on segment `k` (`k` breakpoints of [`Radii::breaks`]
    /// at or below `n0`): 0 at the apex, then `1 / (1 + sum c_j^2)` over the
    /// groups still clipped.
    fn slope(&self, k: usize) -> Real {
        if k == 0 {
            return 0.0;
        }
        let mut den = 1.0;
        for &j in &self.order[k - 1..self.ng] {
            den += self.c[j] * self.c[j];
        }
        1.0 / den
    }

    /// The loads `n0` at which `N(n0)` changes slope (at most four).
    fn breaks(&self) -> ([Real; 4], usize) {
        let ng = self.ng;
        let mut out = [0.0; 4];
        let mut sum_cr = 0.0;
        for j in 0..ng {
            sum_cr += self.c[j] * self.r[j];
        }
        out[0] = -sum_cr;
        // N = bp_k with the groups above it clipped.
        for k in 0..ng {
            let j = self.order[k];
            sum_cr -= self.c[j] * self.r[j];
            let mut c2 = 0.0;
            for &m in &self.order[k + 1..ng] {
                c2 += self.c[m] * self.c[m];
            }
            out[k + 1] = self.bp[j] * (1.0 + c2) - sum_cr;
        }
        (out, ng + 1)
    }
}

/// The lifted projection's Jacobian: the feet's blocks at the optimal
/// `t`, and the rank-one coupling `w w' / d` through `t` (absent when `t =
/// 0` is active).
#[derive(Debug, Clone, Copy)]
struct LiftJac {
    feet: [Mat6; MAX_FEET],
    w: VecN,
    d: Real,
    coupled: bool,
}

impl LiftJac {
    fn zeros() -> Self {
        Self {
            feet: [Mat6::zeros(); MAX_FEET],
            w: VecN::zeros(),
            d: 1.0,
            coupled: false,
        }
    }
}

/// The Euclidean projection of `(y, tau)` (`tau = y[SHIFT]`) onto the
/// lifted set `{(x, t): t >= 0, x_i in K_i(t)}`, `K_i(t)` the foot's set
/// with the effective normal load `N_i = x_fz,i + t h_i` (`h_i =
/// sets[i].h`): the scalar `t` solves the increasing piecewise-linear `G(t)
/// = t - tau - sum_i h_i (N_i(y_fz,i + t h_i) - y_fz,i - t h_i) = 0`, found
/// exactly over its breakpoints; then each foot is projected at `t`.
fn project_lifted(sets: &[FootSet; MAX_FEET], y: &VecN, z: &mut VecN, jac: &mut LiftJac) {
    let tau = y[SHIFT];
    let mut radii = [Radii::default(); MAX_FEET];
    let mut yfz = [0.0; MAX_FEET];
    let mut h = [0.0; MAX_FEET];
    // The events of the walk: (t, foot, segment of N_i after t).
    let mut ev = [(0.0, 0usize, 0usize); 4 * MAX_FEET];
    let mut ne = 0;
    // Per foot, the segment of N_i(n0) at t = 0+ (the number of its
    // breakpoints at or below n0) and the breakpoints.
    let mut seg = [0usize; MAX_FEET];
    for (i, set) in sets.iter().enumerate() {
        if !(set.on && set.limited) {
            continue;
        }
        radii[i] = Radii::new(set, &y.as_slice()[6 * i..6 * i + 6]);
        yfz[i] = y[6 * i + 2];
        h[i] = set.h;
        if h[i] > 0.0 {
            let (br, nb) = radii[i].breaks();
            for (j, &b) in br[..nb].iter().enumerate() {
                let t = (b - yfz[i]) / h[i];
                if t > 0.0 && t.is_finite() {
                    ev[ne] = (t, i, j + 1);
                    ne += 1;
                } else {
                    seg[i] = j + 1;
                }
            }
        }
    }
    // G(0) exactly; then G is linear between events, with slope dG/dt = 1
    // + sum_i h_i^2 (1 - a_i), a_i the slope of N_i on its segment.
    let mut g0 = -tau;
    for i in 0..MAX_FEET {
        if h[i] > 0.0 {
            g0 -= h[i] * (radii[i].n(yfz[i]) - yfz[i]);
        }
    }
    let t = if g0 >= 0.0 {
        0.0
    } else {
        for a in 1..ne {
            let mut b = a;
            while b > 0 && ev[b - 1].0 > ev[b].0 {
                ev.swap(b - 1, b);
                b -= 1;
            }
        }
        let mut slope_part = [0.0; MAX_FEET];
        for i in 0..MAX_FEET {
            if h[i] > 0.0 {
                slope_part[i] = h[i] * h[i] * (1.0 - radii[i].slope(seg[i]));
            }
        }
        let (mut ta, mut ga) = (0.0, g0);
        let mut root = None;
        for &(te, i, k) in &ev[..ne] {
            let sl = 1.0 + slope_part.iter().sum::<Real>();
            let gb = ga + sl * (te - ta);
            if gb >= 0.0 {
                root = Some(ta - ga / sl);
                break;
            }
            (ta, ga) = (te, gb);
            slope_part[i] = h[i] * h[i] * (1.0 - radii[i].slope(k));
        }
        root.unwrap_or_else(|| ta - ga / (1.0 + slope_part.iter().sum::<Real>()))
    };
    let t = t.max(0.0);
    let mut s = *sets;
    jac.w.fill(0.0);
    let mut d = 1.0;
    for (i, set) in s.iter_mut().enumerate() {
        set.h *= t;
        let mut yb = [0.0; 6];
        let mut zb = [0.0; 6];
        for k in 0..6 {
            yb[k] = y[6 * i + k];
        }
        if set.on {
            project(set, &yb, &mut zb, &mut jac.feet[i]);
            if set.limited && h[i] > 0.0 {
                // d x_i / d t = h_i (J_i e_fz - e_fz).
                for k in 0..6 {
                    jac.w[6 * i + k] = h[i] * jac.feet[i][(k, 2)];
                }
                jac.w[6 * i + 2] -= h[i];
                d += h[i] * h[i] * (1.0 - jac.feet[i][(2, 2)]);
            }
        } else {
            jac.feet[i].fill(0.0);
        }
        for k in 0..6 {
            z[6 * i + k] = zb[k];
        }
    }
    z[SHIFT] = t;
    jac.d = d;
    jac.coupled = t > 0.0;
}

/// `phi` of the lifted projection of `y0` onto `{A x = b}`: `q.P(q) -
/// |P(q)|^2 / 2 - b' l` with `q = y0 + A' l`.
fn phi_lifted(
    a: &Rows,
    b: &Vec6,
    sets: &[FootSet; MAX_FEET],
    y0: &VecN,
    l: &Vec6,
    z: &mut VecN,
    jac: &mut LiftJac,
) -> Real {
    let q = y0 + a.tr_mul(l);
    project_lifted(sets, &q, z, jac);
    q.dot(z) - 0.5 * z.norm_squared() - b.dot(l)
}

/// The semismooth Newton method for the lifted projection of `y0` (the
/// same method as [`newton`]; the Jacobian gains the rank-one term of `t`).
/// `tol` is the absolute gradient tolerance.
fn newton_lifted(
    a: &Rows,
    b: &Vec6,
    sets: &[FootSet; MAX_FEET],
    y0: &VecN,
    lambda: Vec6,
    tol: Real,
) -> Newton {
    let mut l = lambda;
    let mut z = VecN::zeros();
    let mut jac = LiftJac::zeros();
    let mut f0 = phi_lifted(a, b, sets, y0, &l, &mut z, &mut jac);
    let mut zt = VecN::zeros();
    let mut jt = LiftJac::zeros();
    let mut gn_prev = Real::INFINITY;
    for step in 0..MAX_NEWTON {
        let grad = a * z - b;
        let gn = grad.norm();
        if !gn.is_finite() {
            break;
        }
        // The round-off of `A P(q)`: `q = y0 + A' l` is of order `sigma`.
        // Converged at `tol`, or where the steps stall within `10 tol +
        // ROUND |q|`.
        let q_norm = (y0 + a.tr_mul(&l)).norm();
        let stalled = step > 0 && gn > 0.5 * gn_prev && gn <= 10.0 * tol + ROUND * q_norm;
        if gn <= tol + 0.01 * ROUND * q_norm || stalled {
            return Newton {
                x: z,
                lambda: l,
                steps: step,
                converged: true,
            };
        }
        let mut v = feet_schur(a, sets, &jac.feet);
        if jac.coupled {
            let aw = a * jac.w;
            v += aw * aw.transpose() / jac.d;
        }
        let mu = 1e-12 * (1.0 + v.trace()) + 1e-3 * gn.min(1.0);
        for k in 0..6 {
            v[(k, k)] += mu;
        }
        let Some(ch) = v.cholesky() else {
            break;
        };
        let dl = -ch.solve(&grad);
        let slope = grad.dot(&dl);
        let mut s = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let ln = l + dl * s;
            let f = phi_lifted(a, b, sets, y0, &ln, &mut zt, &mut jt);
            if f <= f0 + 1e-4 * s * slope || (a * zt - b).norm() <= 0.5 * gn {
                l = ln;
                f0 = f;
                z = zt;
                std::mem::swap(&mut jac, &mut jt);
                accepted = true;
                break;
            }
            s *= 0.5;
        }
        if !accepted {
            break;
        }
        gn_prev = gn;
    }
    Newton {
        x: z,
        lambda: l,
        steps: MAX_NEWTON,
        converged: false,
    }
}

/// The most retries of a failed projection with a smaller `sigma`.
const MAX_RETRIES: usize = 2;
/// The most proximal steps of [`max_margin`] (retries included).
pub(crate) const MAX_OUTER: usize = 16;
/// The first proximal parameter of a cold start (scaled: `t` in multiples
/// of the holding forces, forces over `fs`).
pub(crate) const SIGMA0: Real = 1.0;
/// The proximal parameter's cap (scaled): beyond it the projection's
/// round-off (`~ sigma eps |z|`) outgrows the stopping test.
const SIGMA_MAX: Real = 1e3;
/// `|u_{k+1} - u_k|` (scaled, relative to `1 + u`) at which the proximal
/// iteration stops, plus `ROUND sigma` (the projection's round-off).
const T_TOL: Real = 1e-12;
/// The relative round-off allowed in a lifted projection, `|A P(q) - b| <=
/// TOL (1 + |b|) + ROUND |q|`, and in `u` per unit `sigma`.
const ROUND: Real = 1e-14;

/// How [`max_margin`] ended.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Prox {
    /// The optimum `(x, t)` (scaled, `t` at `SHIFT`).
    pub z: VecN,
    /// The LP's balance multipliers `lambda / sigma` of the last step.
    pub mu: Vec6,
    /// The last proximal parameter.
    pub sigma: Real,
    pub outer: usize,
    pub inner: usize,
}

/// `min t` subject to `A x = b`, `(x, t)` in the lifted set, by the
/// proximal point iteration `z_{k+1} = P_F(z_k - sigma_k e_t)` (each a
/// lifted projection by [`newton_lifted`], warm-started from `sigma_k mu_k`)
/// from `z0` with multipliers `mu0` and parameter `sigma0`, growing `sigma`
/// tenfold a step up to [`SIGMA_MAX`]. `None` when a projection does not
/// converge or [`MAX_OUTER`] steps do not settle `t`.
pub(crate) fn max_margin(
    a: &Rows,
    b: &Vec6,
    sets: &[FootSet; MAX_FEET],
    z0: &VecN,
    mu0: &Vec6,
    sigma0: Real,
) -> Option<Prox> {
    let mut z = *z0;
    let mut mu = *mu0;
    let mut sigma = sigma0;
    let mut inner = 0;
    let mut retries = 0;
    let bn = b.norm();
    for outer in 0..MAX_OUTER {
        let mut y0 = z;
        y0[SHIFT] -= sigma;
        let tol = TOL * (1.0 + bn);
        let nt = newton_lifted(a, b, sets, &y0, mu * sigma, tol);
        inner += nt.steps;
        if !nt.converged || !nt.x.iter().all(|v| v.is_finite()) {
            // A step too long for the projection's Newton method: once
            // (twice) more from the same point with a tenth of `sigma`.
            if retries < MAX_RETRIES && sigma > SIGMA0 {
                retries += 1;
                sigma = (sigma / 10.0).max(SIGMA0);
                continue;
            }
            return None;
        }
        let dt = (nt.x[SHIFT] - z[SHIFT]).abs();
        z = nt.x;
        mu = nt.lambda / sigma;
        // From a feasible `z_k` (any `k >= 1`) a step that leaves `t`
        // where it was ends at a minimiser (else some feasible direction
        // would lower `t + |z - z_k|^2 / (2 sigma)` below `t_k`); `z_0` (a
        // warm start, or resting feet) need not be feasible.
        if outer > 0 && dt <= (T_TOL + 2.0 * ROUND * sigma) * (1.0 + z[SHIFT]) {
            // The balance to the round-off of an order-one projection: `z`
            // projected onto the feasible set (sigma = 0), which moves it
            // by the last step's round-off.
            if (a * z - b).norm() > tol {
                let polish = newton_lifted(a, b, sets, &z, Vec6::zeros(), tol);
                inner += polish.steps;
                if !polish.converged || !polish.x.iter().all(|v| v.is_finite()) {
                    return None;
                }
                z = polish.x;
            }
            return Some(Prox {
                z,
                mu,
                sigma,
                outer: outer + 1,
                inner,
            });
        }
        sigma = (sigma * 10.0).min(SIGMA_MAX);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `Solver` a controller keeps per robot stays small (its docs say
    /// how small).
    #[test]
    fn solver_state_is_small() {
        let n = std::mem::size_of::<crate::Solver>();
        eprintln!("Solver: {n} bytes");
        assert!(n <= 448, "Solver is {n} bytes");
    }

    /// A small deterministic generator (no dev-dependency needed here).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> Real {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as Real) / ((1u64 << 53) as Real)
        }
        fn range(&mut self, lo: Real, hi: Real) -> Real {
            lo + (hi - lo) * self.next()
        }
    }

    fn random_sets(r: &mut Lcg) -> [FootSet; MAX_FEET] {
        let mut sets = [FootSet::default(); MAX_FEET];
        for (i, s) in sets.iter_mut().enumerate() {
            s.on = true;
            s.limited = i < 2 || r.next() < 0.5;
            s.h = if r.next() < 0.2 {
                0.0
            } else {
                r.range(0.05, 1.0)
            };
            s.groups[0] = (0, 2, r.range(0.3, 0.9));
            s.groups[1] = (3, 2, r.range(0.2, 1.5));
            s.groups[2] = (5, 1, r.range(0.1, 0.8));
            s.ng = 1 + (r.next() * 3.0) as usize % 3;
        }
        sets
    }

    fn random_y(r: &mut Lcg) -> VecN {
        let mut y = VecN::zeros();
        for k in 0..NV {
            y[k] = r.range(-1.0, 1.0);
        }
        y[SHIFT] = r.range(-2.0, 1.0);
        y
    }

    /// `(t - tau)^2 / 2 + sum_i dist(y_i, K_i(t))^2 / 2` by the per-foot
    /// projection at fixed `t`.
    fn lifted_cost(sets: &[FootSet; MAX_FEET], y: &VecN, t: Real) -> Real {
        let mut f = 0.5 * (t - y[SHIFT]).powi(2);
        for (i, set) in sets.iter().enumerate() {
            let mut s = *set;
            s.h *= t;
            let mut yb = [0.0; 6];
            yb.copy_from_slice(&y.as_slice()[6 * i..6 * i + 6]);
            let mut zb = [0.0; 6];
            let mut j = Mat6::zeros();
            project(&s, &yb, &mut zb, &mut j);
            f += 0.5
                * yb.iter()
                    .zip(&zb)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<Real>();
        }
        f
    }

    /// The lifted projection's `t` against a golden-section minimisation
    /// of the (convex) cost over `t >= 0`, and its Jacobian against central
    /// differences.
    #[test]
    fn lifted_projection_matches_golden_section_and_differences() {
        let mut r = Lcg(20261218);
        let mut checked_jac = 0;
        for _ in 0..400 {
            let sets = random_sets(&mut r);
            let y = random_y(&mut r);
            let mut z = VecN::zeros();
            let mut jac = LiftJac::zeros();
            project_lifted(&sets, &y, &mut z, &mut jac);
            let (mut lo, mut hi) = (0.0, 50.0);
            let g = 0.5 * (5.0_f64.sqrt() - 1.0);
            for _ in 0..200 {
                let a = hi - g * (hi - lo);
                let b = lo + g * (hi - lo);
                if lifted_cost(&sets, &y, a) <= lifted_cost(&sets, &y, b) {
                    hi = b;
                } else {
                    lo = a;
                }
            }
            let t = 0.5 * (lo + hi);
            assert!((z[SHIFT] - t).abs() < 1e-7, "t {} golden {t}", z[SHIFT]);
            // The optimality of the exact t: the cost is no lower nearby.
            let f = lifted_cost(&sets, &y, z[SHIFT]);
            for d in [1e-6, -1e-6] {
                let tt = (z[SHIFT] + d).max(0.0);
                assert!(lifted_cost(&sets, &y, tt) >= f - 1e-14);
            }
            // Jacobian: blockdiag(J_i) + w w' / d against differences.
            let mut full = SMatrix::<Real, NV, NV>::zeros();
            for i in 0..MAX_FEET {
                full.fixed_view_mut::<6, 6>(6 * i, 6 * i)
                    .copy_from(&jac.feet[i]);
            }
            if jac.coupled {
                full += jac.w * jac.w.transpose() / jac.d;
            }
            let h = 1e-7;
            let mut worst: Real = 0.0;
            for k in 0..SHIFT {
                let (mut yp, mut ym) = (y, y);
                yp[k] += h;
                ym[k] -= h;
                let (mut zp, mut zm) = (VecN::zeros(), VecN::zeros());
                let mut jj = LiftJac::zeros();
                project_lifted(&sets, &yp, &mut zp, &mut jj);
                project_lifted(&sets, &ym, &mut zm, &mut jj);
                for m in 0..SHIFT {
                    let fd = (zp[m] - zm[m]) / (2.0 * h);
                    worst = worst.max((fd - full[(m, k)]).abs());
                }
            }
            // Agreement away from a kink (where the differences straddle
            // two pieces of the piecewise-smooth projection).
            checked_jac += usize::from(worst < 1e-6);
        }
        eprintln!("Jacobian within 1e-6 of the differences at {checked_jac} of 400 points");
        assert!(
            checked_jac >= 390,
            "Jacobians agreeing: {checked_jac} of 400"
        );
    }
}
