//! A second solver of the foot reactions, kept as a test oracle: faer's
//! dense, in-place QR and SVD on the same `ReactionProblem` that
//! `solve_reactions` solves by closed forms (faer is a dev-dependency of
//! this crate only).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::householder;
use faer::linalg::qr::no_pivoting::{factor as qr_factor, solve as qr_solve};
use faer::linalg::svd::{self, ComputeSvdVectors};
use faer::prelude::*;
use faer::{Accum, Conj, Par};
use tripod_dynamics::{ReactionProblem, ReactionRule, Reactions, Real, Vec2};
use tripod_geometry::LEGS;

/// The support feet, or the answer when no solver is needed.
struct Prepared {
    idx: [usize; LEGS],
    n: usize,
}

enum Plan {
    Done(Reactions),
    Solve(Prepared),
}

/// The cases the library's rules settle without a solve (see
/// `ReactionProblem`): no foot or `None`, and feet at one point.
fn prepare(rule: ReactionRule, p: &ReactionProblem) -> Plan {
    let mut idx = [0; LEGS];
    let mut n = 0;
    for i in 0..LEGS {
        if p.support[i] {
            idx[n] = i;
            n += 1;
        }
    }
    if n == 0 || rule == ReactionRule::None {
        return Plan::Done(Reactions {
            forces: [Vec2::zeros(); LEGS],
            residual: p.required,
        });
    }
    let mean = idx[..n].iter().map(|&i| p.feet[i].position).sum::<Vec2>() / n as Real;
    let far: Real = idx[..n]
        .iter()
        .map(|&i| p.feet[i].position.norm_squared())
        .sum();
    let spread: Real = idx[..n]
        .iter()
        .map(|&i| (p.feet[i].position - mean).norm_squared())
        .sum();
    if spread <= 1e-18 * far {
        let mut forces = [Vec2::zeros(); LEGS];
        for &i in &idx[..n] {
            forces[i] = p.required.force / n as Real;
        }
        return Plan::Done(Reactions {
            forces,
            residual: p.residual(&forces),
        });
    }
    Plan::Solve(Prepared { idx, n })
}

/// The rank tolerance: `1e-10` of the support Jacobians' size.
fn rank_tol(p: &ReactionProblem, s: &Prepared) -> Real {
    let j2: Real = s.idx[..s.n]
        .iter()
        .map(|&i| p.feet[i].jacobian.norm_squared())
        .sum();
    1e-10 * j2.sqrt()
}

/// The equality-constrained least squares of the foot reactions solved with
/// faer, in place, on preallocated matrices and a preallocated
/// [`MemStack`] buffer: after [`FaerReactionSolver::new`] it allocates
/// nothing.
///
/// For `n` = 2 or 3 separate support feet (`k = 2n` unknowns):
/// 1. QR of `A^T` (k x 3): `A^T = Q [R; 0]`. The minimum-norm balance is
///    `F_0 = Q [R^-T b; 0]` and the last `k - 3` columns of `Q`, `Z`, are an
///    orthonormal basis of the free internal forces.
/// 2. For `MinTorque`: `G = C Z` with `C = diag(J_i^T)`, then the least
///    squares `min |(tau0 - C F_0) - G z|` by a QR of `G` (an SVD with the
///    small singular values dropped when `G` is rank-deficient), and
///    `F = F_0 + Z z`.
///
/// It must give the same forces as `solve_reactions` (to round-off) by a
/// different route: general dense QR and SVD instead of closed forms and a
/// null-space projector. It is slower on these tiny matrices (about 1 us
/// against tens of ns for two feet), so it lives here, as a test oracle.
pub struct FaerReactionSolver {
    /// `A^T`, then its QR factors (k x 3).
    at: Mat<Real>,
    /// Householder coefficients of the first QR (1 x 3).
    at_h: Mat<Real>,
    /// The null-space basis `Z` (k x (k-3)).
    z: Mat<Real>,
    /// `G = C Z`, then its QR factors.
    g: Mat<Real>,
    /// Householder coefficients of the second QR (1 x (k-3)).
    g_h: Mat<Real>,
    /// `C = diag(J_i^T)` (k x k).
    c: Mat<Real>,
    /// The forces (k x 1).
    f: Mat<Real>,
    /// The torque residual, then the least-squares solution (k x 1).
    e: Mat<Real>,
    /// Thin SVD of `G`.
    s: Mat<Real>,
    u: Mat<Real>,
    v: Mat<Real>,
    buf: MemBuffer,
}

impl std::fmt::Debug for FaerReactionSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FaerReactionSolver")
            .field("scratch_bytes", &self.buf.len())
            .finish_non_exhaustive()
    }
}

impl Default for FaerReactionSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl FaerReactionSolver {
    /// Allocates the matrices and the scratch buffer for up to three feet.
    pub fn new() -> Self {
        let par = Par::Seq;
        let mut reqs = Vec::new();
        for k in [4, 6] {
            let r = k - 3;
            reqs.extend([
                qr_factor::qr_in_place_scratch::<Real>(k, 3, 1, par, default()),
                qr_factor::qr_in_place_scratch::<Real>(k, r, 1, par, default()),
                householder::apply_block_householder_sequence_on_the_left_in_place_scratch::<Real>(
                    k, 1, k,
                ),
                qr_solve::solve_lstsq_in_place_scratch::<Real>(k, r, 1, 1, par),
                svd::svd_scratch::<Real>(
                    k,
                    r,
                    ComputeSvdVectors::Thin,
                    ComputeSvdVectors::Thin,
                    par,
                    default(),
                ),
            ]);
        }
        Self {
            at: Mat::zeros(6, 3),
            at_h: Mat::zeros(1, 3),
            z: Mat::zeros(6, 3),
            g: Mat::zeros(6, 3),
            g_h: Mat::zeros(1, 3),
            c: Mat::zeros(6, 6),
            f: Mat::zeros(6, 1),
            e: Mat::zeros(6, 1),
            s: Mat::zeros(3, 1),
            u: Mat::zeros(6, 3),
            v: Mat::zeros(3, 3),
            buf: MemBuffer::new(StackReq::any_of(&reqs)),
        }
    }

    /// The wall's forces on the support feet under `rule` (the same problem
    /// and answer as `solve_reactions`). Allocates nothing.
    pub fn solve(&mut self, rule: ReactionRule, p: &ReactionProblem) -> Reactions {
        let s = match prepare(rule, p) {
            Plan::Done(r) => return r,
            Plan::Solve(s) => s,
        };
        let (n, k) = (s.n, 2 * s.n);
        let r = k - 3;
        let par = Par::Seq;
        let stack = MemStack::new(&mut self.buf);

        // A^T: rows per unknown, columns (fx, fy, moment about the centroid).
        let mut at = self.at.as_mut().subrows_mut(0, k);
        for (m, &i) in s.idx[..n].iter().enumerate() {
            let pos = p.feet[i].position;
            at[(2 * m, 0)] = 1.0;
            at[(2 * m, 1)] = 0.0;
            at[(2 * m, 2)] = -pos.y;
            at[(2 * m + 1, 0)] = 0.0;
            at[(2 * m + 1, 1)] = 1.0;
            at[(2 * m + 1, 2)] = pos.x;
        }
        qr_factor::qr_in_place(at.rb_mut(), self.at_h.as_mut(), par, stack, default());
        let at = self.at.as_ref().subrows(0, k);

        // F_0 = Q [R^-T b; 0].
        let mut f = self.f.as_mut().subrows_mut(0, k);
        f[(0, 0)] = p.required.force.x;
        f[(1, 0)] = p.required.force.y;
        f[(2, 0)] = p.required.moment;
        for row in 3..k {
            f[(row, 0)] = 0.0;
        }
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            at.subrows(0, 3).transpose(),
            f.rb_mut().subrows_mut(0, 3),
            par,
        );
        householder::apply_block_householder_sequence_on_the_left_in_place_with_conj(
            at,
            self.at_h.as_ref(),
            Conj::No,
            f.rb_mut(),
            par,
            stack,
        );

        if rule == ReactionRule::MinTorque {
            // Z = Q [0; I].
            let mut z = self.z.as_mut().submatrix_mut(0, 0, k, r);
            z.fill(0.0);
            for j in 0..r {
                z[(3 + j, j)] = 1.0;
            }
            householder::apply_block_householder_sequence_on_the_left_in_place_with_conj(
                at,
                self.at_h.as_ref(),
                Conj::No,
                z.rb_mut(),
                par,
                stack,
            );
            // C = diag(J_i^T), e = tau0 - C F_0.
            let mut c = self.c.as_mut().submatrix_mut(0, 0, k, k);
            c.fill(0.0);
            let mut e = self.e.as_mut().subrows_mut(0, k);
            for (m, &i) in s.idx[..n].iter().enumerate() {
                let foot = &p.feet[i];
                for a in 0..2 {
                    for b in 0..2 {
                        c[(2 * m + a, 2 * m + b)] = foot.jacobian[(b, a)];
                    }
                    e[(2 * m + a, 0)] = foot.torque[a];
                }
            }
            let c = self.c.as_ref().submatrix(0, 0, k, k);
            let z = self.z.as_ref().submatrix(0, 0, k, r);
            faer::linalg::matmul::matmul(e.rb_mut(), Accum::Add, c, f.rb(), -1.0, par);
            let mut g = self.g.as_mut().submatrix_mut(0, 0, k, r);
            faer::linalg::matmul::matmul(g.rb_mut(), Accum::Replace, c, z, 1.0, par);

            let tol = rank_tol(p, &s);
            // The QR overwrites G; the rank-deficient branch rebuilds it.
            let mut g_h = self.g_h.as_mut().subcols_mut(0, r);
            qr_factor::qr_in_place(g.rb_mut(), g_h.rb_mut(), par, stack, default());
            let rmin = (0..r)
                .map(|j| g[(j, j)].abs())
                .fold(Real::INFINITY, Real::min);
            let solved = if rmin > tol {
                qr_solve::solve_lstsq_in_place(g.rb(), g_h.rb(), g.rb(), e.rb_mut(), par, stack);
                true
            } else {
                // Rank-deficient: rebuild G and take the minimum-norm
                // solution from its SVD.
                let mut g = self.g.as_mut().submatrix_mut(0, 0, k, r);
                faer::linalg::matmul::matmul(g.rb_mut(), Accum::Replace, c, z, 1.0, par);
                let mut u = self.u.as_mut().submatrix_mut(0, 0, k, r);
                let mut v = self.v.as_mut().submatrix_mut(0, 0, r, r);
                let mut sv = self.s.as_mut().subrows_mut(0, r);
                let ok = svd::svd(
                    g.rb(),
                    sv.rb_mut().col_mut(0).as_diagonal_mut(),
                    Some(u.rb_mut()),
                    Some(v.rb_mut()),
                    par,
                    stack,
                    default(),
                )
                .is_ok();
                if ok {
                    // z = V diag(1/s) U^T e, dropping s <= tol; stored in e's
                    // first r rows.
                    let mut zt = [0.0; 3];
                    for (j, zj) in zt.iter_mut().enumerate().take(r) {
                        let sj = sv[(j, 0)];
                        if sj > tol {
                            let ute: Real = (0..k).map(|row| u[(row, j)] * e[(row, 0)]).sum();
                            *zj = ute / sj;
                        }
                    }
                    for row in 0..r {
                        e[(row, 0)] = (0..r).map(|j| v[(row, j)] * zt[j]).sum();
                    }
                }
                ok
            };
            if solved {
                faer::linalg::matmul::matmul(
                    f.rb_mut(),
                    Accum::Add,
                    z,
                    e.rb().subrows(0, r),
                    1.0,
                    par,
                );
            }
        }

        let mut forces = [Vec2::zeros(); LEGS];
        for (m, &i) in s.idx[..n].iter().enumerate() {
            forces[i] = Vec2::new(f[(2 * m, 0)], f[(2 * m + 1, 0)]);
        }
        Reactions {
            forces,
            residual: p.residual(&forces),
        }
    }
}
