//! The fast `min-norm` solver: a semismooth Newton method on the six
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

use crate::Real;
use crate::program::{NV, Rows, Vec6, VecN};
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
    sets: &[FootSet; 3],
    y: &VecN,
    z: &mut VecN,
    jac: Option<&mut [Mat6; 3]>,
) {
    let mut scratch = [Mat6::zeros(); 3];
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
    sets: &[FootSet; 3],
    l: &Vec6,
    z: &mut VecN,
    jac: &mut [Mat6; 3],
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

/// The semismooth Newton method from the multipliers `lambda` (rows of `a`,
/// right-hand sides `b`); at most [`MAX_NEWTON`] steps.
pub(crate) fn newton(a: &Rows, b: &Vec6, sets: &[FootSet; 3], lambda: Vec6) -> Newton {
    let mut l = lambda;
    let mut z = VecN::zeros();
    let mut jac = [Mat6::zeros(); 3];
    let scale = 1.0 + b.norm();
    let mut f0 = phi(a, b, sets, &l, &mut z, &mut jac);
    let mut zt = VecN::zeros();
    let mut jt = [Mat6::zeros(); 3];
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
        // V = sum_i A_i J_i A_i' (A_i the foot's six columns).
        let mut v = Mat6::zeros();
        for (i, set) in sets.iter().enumerate() {
            if !set.on {
                continue;
            }
            let ai = a.fixed_view::<6, 6>(0, 6 * i);
            v += ai * jac[i] * ai.transpose();
        }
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
