//! The primal log-barrier interior-point method's programs: a problem's
//! [`Program`] (`min-norm`, phase I, `max-margin`), phase I to a strictly
//! feasible point or the shortfall, the limit check, and `max-margin` by
//! the barrier method, the fallback of the Newton and proximal paths and
//! the tool of a fall's classification (`docs/stability.md`, section 4).

use super::problem::ContactProblem;
use super::setup::{Setup, Variant};
use crate::MAX_FEET;
use crate::Real;
use crate::program::{Cone, NC, NV, Program, SHIFT, VecN};

const EPS_REG: Real = 1e-9;
/// The duality gap the barrier method ends at (scaled units: N^2 / fs^2 for
/// min-norm, holding-force multiples for max-margin).
pub(super) const GAP: Real = 1e-15;
const GAP_MARGIN: Real = 1e-10;
/// The phase I ends as soon as `sigma` is below this (scaled): strictly
/// feasible with that slack.
const PHASE1_STOP: Real = -1e-3;
/// Feasible when phase I's optimum is below this (scaled).
const PHASE1_FEASIBLE: Real = -1e-10;
/// The holding-force multiple a max-margin start may use with resting feet.
pub(super) const T_BIG: Real = 1e3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
    /// `min-norm` with the holding forces at `theta F_s`.
    MinNorm { theta: Real },
    /// Phase I: `min sigma` with `N = f_z + theta F_s + sigma`.
    Phase1 { theta: Real },
    /// `min t` with `N = f_z + t F_s`, `t > 0`.
    MaxMargin,
}

pub(super) fn program(p: &ContactProblem, s: &Setup, var: Variant, kind: Kind) -> Program {
    let mut prog = Program {
        a: s.ln.rows,
        dropped: s.ln.dropped,
        b: s.ln.rows_b,
        active: s.active,
        quad: [0.0; NV],
        lin: 0.0,
        cones: [Cone::default(); NC],
        ncones: 0,
        base: [0.0; MAX_FEET],
        shift: [0.0; MAX_FEET],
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

/// The norm of cone `c`'s components of `x` over its coefficient (0 for
/// a cone of the normal alone).
fn cone_norm(c: &Cone, x: &VecN) -> Real {
    if c.nv == 0 {
        0.0
    } else {
        c.v[..c.nv]
            .iter()
            .map(|&k| x[k] * x[k])
            .sum::<Real>()
            .sqrt()
            / c.c
    }
}

/// The smallest `sigma` (scaled) making every cone of `prog` hold at `x`
/// (with `N + sigma`), plus one.
fn sigma_start(prog: &Program, x: &VecN) -> Real {
    let mut need: Real = -Real::INFINITY;
    for c in &prog.cones[..prog.ncones] {
        let n = prog.normal(x, c.foot);
        need = need.max(cone_norm(c, x) - n);
    }
    need + 1.0
}

/// Phase I at `theta`: a strictly feasible point (shift variable zero) or
/// the shortfall `sigma* >= 0` (scaled).
pub(super) fn phase1(
    p: &ContactProblem,
    s: &Setup,
    var: Variant,
    theta: Real,
) -> Result<VecN, Real> {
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
pub(super) fn meets(prog: &Program, x: &VecN) -> bool {
    prog.min_slack(x) >= -1e-12
}

/// `t*` and its point: `None` when no holding force up to `T_BIG` times
/// the given ones suffices.
pub(super) fn max_margin(p: &ContactProblem, s: &Setup) -> Option<(Real, VecN)> {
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
            t = t.max((cone_norm(c, &x) - n + 1.0) / prog.shift[c.foot]);
        }
        x[SHIFT] = t;
    }
    prog.barrier(&mut x, GAP_MARGIN, &|_| false);
    Some((x[SHIFT], x))
}
