//! The fast `min-torque` solver with a limit active: the semismooth Newton
//! method of [`crate::fast`] on the balance and torque multipliers
//! (`docs/stability.md`, section 4, "min-torque with a limit active").
//!
//! In the scaled unknowns `x` of the `min-norm` program the `delta`-program
//! of `min-torque` is `min (delta / 2) |x|^2 + w |t - G x|^2` subject to `A
//! x = b`, `x in K`. With the torque residuals as free unknowns, `rho =
//! sc (t - G x)`, `sc = sqrt(2 w / delta)`, and the objective divided by
//! `delta`, it is the Euclidean projection
//!
//! ```text
//! min |x|^2 / 2 + |rho|^2 / 2   s.t.   A x = b,   sc G x + rho = sc t,   x in K,   rho free
//! ```
//!
//! onto `{linear equalities} x (K x R^2n)`: the set is the same `K` (the
//! feet's admissible sets, projected exactly by [`fast::project_all`]) and
//! `rho`'s projection is the identity. With the multipliers `nu = (lambda,
//! mu)` of the six balance rows and the `2 n <= 6` torque rows, `M = [A;
//! sc G]`, `c = [b; sc t]`, `y = M' nu`, `z = P_K(y)`, the dual is
//!
//! ```text
//! phi(nu) = y.z - |z|^2 / 2 + |mu|^2 / 2 - c.nu,   grad = M z + [0; mu] - c,
//! V = M J M' + diag(0, I)                                    (12 x 12)
//! ```
//!
//! and a root gives the optimum `x* = z`, `rho* = mu` exactly (the KKT
//! conditions of the projection). The torque rows without a leg (`k >= 2
//! n`) have zero rows in `G` and `t`: their multipliers go to zero, `V` has
//! a one on their diagonal. Allocation-free, fixed-size.

use crate::fast::{self, FootSet, Mat6};
use crate::program::{NV, Rows, Vec6, VecN};
use crate::{MAX_FEET, Real};
use nalgebra::{SMatrix, SVector};

type Vec12 = SVector<Real, 12>;
type Mat12 = SMatrix<Real, 12, 12>;
type Rows12 = SMatrix<Real, 12, NV>;

/// The most Newton steps before the barrier method takes over.
pub(crate) const MAX_NEWTON: usize = 60;
/// `|A x - b|` (scaled) at which it stops, relative to `1 + |b|`.
const TOL: Real = 1e-13;
/// How the method ended.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Newton {
    /// The optimum, scaled (meaningful when `converged`).
    pub x: VecN,
    /// The balance multipliers (rows of `a`).
    pub lambda: Vec6,
    /// The torque multipliers, `mu = rho = sc (t - G x)`.
    pub mu: Vec6,
    pub steps: usize,
    pub converged: bool,
    /// Whether a limit is active at the optimum: `A' lambda + sc G' mu`
    /// lies outside `K` (by more than `1e-12` of its size).
    pub clipped: bool,
    /// `|A x - b|` at the end (scaled).
    pub balance: Real,
}

/// The stacked rows `[A; sc G]` and right-hand sides `[b; sc t]`.
fn stack(a: &Rows, b: &Vec6, g: &Rows, t: &Vec6, sc: Real) -> (Rows12, Vec12) {
    let mut m = Rows12::zeros();
    let mut c = Vec12::zeros();
    m.fixed_view_mut::<6, NV>(0, 0).copy_from(a);
    m.fixed_view_mut::<6, NV>(6, 0).copy_from(g);
    c.fixed_rows_mut::<6>(0).copy_from(b);
    c.fixed_rows_mut::<6>(6).copy_from(t);
    let _ = sc;
    (m, c)
}

/// `phi` at `nu` with `y = M' nu`; the projection and its Jacobians in `z`,
/// `jac`.
fn phi(
    c: &Vec12,
    isc2: Real,
    sets: &[FootSet; MAX_FEET],
    nu: &Vec12,
    y: &VecN,
    z: &mut VecN,
    jac: &mut [Mat6; MAX_FEET],
) -> Real {
    fast::project_all(sets, y, z, Some(jac));
    let mu = nu.fixed_rows::<6>(6);
    y.dot(z) - 0.5 * z.norm_squared() + 0.5 * isc2 * mu.norm_squared() - c.dot(nu)
}

fn gradient(m: &Rows12, c: &Vec12, isc2: Real, nu: &Vec12, z: &VecN) -> Vec12 {
    let mut g = m * z - c;
    for k in 6..12 {
        g[k] += isc2 * nu[k];
    }
    g
}

/// Whether `grad` is small enough: each part to [`TOL`] of its right-hand
/// side's size, or to the round-off of the projection of `y`, `eps |y|`
/// (the torque rows times `|G|`): where a limit is active `y - z`, the
/// cones' multipliers, is of the order of the torque multipliers `mu = sc^2
/// (t - G x)`, up to `1e5`, and the clip's effective normal load `N` is a
/// difference of terms that large.
fn small(y: &VecN, grad: &Vec12, bn: Real, tn: Real, gn: Real) -> bool {
    let (gb, gt) = (
        grad.fixed_rows::<6>(0).norm(),
        grad.fixed_rows::<6>(6).norm(),
    );
    let floor = Real::EPSILON * y.norm();
    gb <= floor.max(TOL * (1.0 + bn)) && gt <= (floor * gn).max(TOL * (1.0 + tn))
}

/// The semismooth Newton method on `delta`-`min-torque` from the multipliers
/// `(lambda, mu)`: balance rows `a`, `b`, torque map `t - G x` (rows of `g`
/// beyond the support legs zero), `sc = sqrt(2 w / delta)`, the feet's sets
/// `sets`; at most [`MAX_NEWTON`] steps.
#[allow(clippy::too_many_arguments)]
pub(crate) fn newton(
    a: &Rows,
    b: &Vec6,
    g: &Rows,
    t: &Vec6,
    sc: Real,
    sets: &[FootSet; MAX_FEET],
    lambda: Vec6,
    mu: Vec6,
) -> Newton {
    let (m, c) = stack(a, b, g, t, sc);
    let isc2 = 1.0 / (sc * sc);
    let (bn, tn, gnorm) = (b.norm(), t.norm(), g.norm());
    let mut nu = Vec12::zeros();
    nu.fixed_rows_mut::<6>(0).copy_from(&lambda);
    nu.fixed_rows_mut::<6>(6).copy_from(&mu);
    let mut z = VecN::zeros();
    let mut jac = [Mat6::zeros(); MAX_FEET];
    // `y = M' nu` is carried along and updated by the steps `M' d`: its two
    // terms `A' lambda` and `G' mu` are each of the order of the torque
    // multipliers (`~1e5`) and cancel to `|x|` where no limit is active, so
    // recomputing it would leave a round-off floor of `eps |mu|` in the
    // balance; the updates shrink with the steps.
    let mut y = m.transpose() * nu;
    let mut f0 = phi(&c, isc2, sets, &nu, &y, &mut z, &mut jac);
    let mut zt = VecN::zeros();
    let mut jt = [Mat6::zeros(); MAX_FEET];
    let mut grad = gradient(&m, &c, isc2, &nu, &z);
    let done = |nu: &Vec12, y: &VecN, z: &VecN, steps: usize, converged: bool| Newton {
        x: *z,
        lambda: nu.fixed_rows::<6>(0).into_owned(),
        mu: nu.fixed_rows::<6>(6).into_owned(),
        steps,
        converged,
        clipped: (y - z).norm() > 1e-12 * (1.0 + z.norm()),
        balance: (a * z - b).norm(),
    };
    let mut taken = 0;
    for step in 0..MAX_NEWTON {
        taken = step;
        let gn = grad.norm();
        if !gn.is_finite() {
            break;
        }
        if small(&y, &grad, bn, tn, gnorm) {
            return done(&nu, &y, &z, step, true);
        }
        // V = sum_i M_i J_i M_i' + diag(0, I) (M_i the foot's six columns).
        let mut v = Mat12::zeros();
        for (i, set) in sets.iter().enumerate() {
            if !set.on {
                continue;
            }
            let mi = m.fixed_view::<12, 6>(0, 6 * i);
            v += mi * jac[i] * mi.transpose();
        }
        // The regularisation: round-off, and a Levenberg-Marquardt term of
        // the order of the flattest curvature (`1 / sc^2`, the torque rows'
        // own) far from the root, vanishing at it.
        let reg = 1e-14 * (1.0 + v.trace()) + isc2 * gn.min(1.0);
        for k in 0..12 {
            v[(k, k)] += if k < 6 { reg } else { isc2 + reg };
        }
        let Some(ch) = v.cholesky() else {
            break;
        };
        let d = -ch.solve(&grad);
        let md = m.transpose() * d;
        let slope = grad.dot(&d);
        let mut s = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let nn = nu + d * s;
            let yn = y + md * s;
            let f = phi(&c, isc2, sets, &nn, &yn, &mut zt, &mut jt);
            let gt = gradient(&m, &c, isc2, &nn, &zt);
            // Armijo on phi, or (where phi's decrease is below its
            // round-off, near the root) a halved gradient.
            if f <= f0 + 1e-4 * s * slope
                || ((f - f0).abs() <= 1e-12 * (1.0 + f0.abs()) && gt.norm() <= 0.5 * gn)
            {
                nu = nn;
                y = yn;
                f0 = f;
                z = zt;
                jac = jt;
                grad = gt;
                accepted = true;
                break;
            }
            s *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if small(&y, &grad, bn, tn, gnorm) {
        return done(&nu, &y, &z, taken + 1, true);
    }
    done(&nu, &y, &z, MAX_NEWTON, false)
}

/// The warm start of `min-torque` kept by [`crate::Solver`]: the last
/// Newton solution's multipliers in units that survive a change of the
/// feet's centroid `p0`, the force scale `fs` and the weight `sc` (the
/// balance multipliers as a screw about the world origin, N and N/m; the
/// torque multipliers as the joint torques they are, `tau = mu fs / sc`, N
/// m), and the feet on the surface then.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Warm {
    pub nu: Option<([Real; 6], [Real; 6])>,
    /// Whether a limit was active there (only then is a warm start tried).
    pub active: bool,
    pub feet: [bool; MAX_FEET],
}

impl Warm {
    /// Keeps `(lambda, mu)` of a solution on plain balance rows about `p0`
    /// (m), with force scale `fs` and weight `sc` (`frame = (p0, fs, sc)`).
    pub(crate) fn store(
        &mut self,
        (p0, fs, sc): ([Real; 2], Real, Real),
        (lambda, mu): (&Vec6, &Vec6),
        feet: [bool; MAX_FEET],
        active: bool,
    ) {
        // f(p) = lambda_F + lambda_M x (p - p0): about the origin, lambda_F
        // - lambda_M x p0.
        let (px, py) = (p0[0], p0[1]);
        let (lx, ly, lz) = (lambda[3], lambda[4], lambda[5]);
        // lambda_M x p0 with p0 = (px, py, 0).
        let cross = [-lz * py, lz * px, lx * py - ly * px];
        let mut l = [0.0; 6];
        for k in 0..3 {
            l[k] = (lambda[k] - cross[k]) * fs;
            l[3 + k] = lambda[3 + k] * fs;
        }
        let mut tau = [0.0; 6];
        for k in 0..6 {
            tau[k] = mu[k] * fs / (sc * sc);
        }
        self.nu = Some((l, tau));
        self.feet = feet;
        self.active = active;
    }

    /// The stored multipliers for a problem about `p0` with `fs`, `sc` and
    /// the feet `feet` on the surface: `None` if there are none or the feet
    /// differ.
    pub(crate) fn start(
        &self,
        p0: [Real; 2],
        fs: Real,
        sc: Real,
        feet: [bool; MAX_FEET],
    ) -> Option<(Vec6, Vec6)> {
        let (l, tau) = self.nu?;
        if feet != self.feet {
            return None;
        }
        let (px, py) = (p0[0], p0[1]);
        let (lx, ly, lz) = (l[3] / fs, l[4] / fs, l[5] / fs);
        let cross = [-lz * py, lz * px, lx * py - ly * px];
        let mut lambda = Vec6::zeros();
        let mut mu = Vec6::zeros();
        for k in 0..3 {
            lambda[k] = l[k] / fs + cross[k];
            lambda[3 + k] = l[3 + k] / fs;
        }
        for k in 0..6 {
            mu[k] = tau[k] * sc * sc / fs;
        }
        (lambda.iter().chain(mu.iter()).all(|v| v.is_finite())).then_some((lambda, mu))
    }
}
