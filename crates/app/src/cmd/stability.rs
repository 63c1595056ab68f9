//! The stability analysis of `tripod check` and `tripod report` (issue 11,
//! `docs/stability.md`): does the robot stay on the wall over one cycle?
//!
//! Runs only when the config has `[surface]` or a `legs[i].contact`. Every
//! sample at [`RATE_HZ`] builds the contact problem from the control tick:
//! the planar required wrench (`torques.required`: `m (a - g)` of trunk and
//! links, its moment about the CG) placed at the CG `(x, y, h)`, plus the
//! out-of-plane weight `-M g_z` there. Assumption (the planar model has no
//! link heights): every body's centre of mass is at the trunk's height `h`
//! and the out-of-plane weight acts at the CG. One warm
//! [`tripod_contact::Solver`] solves every sample in time order (the
//! objective's distribution, then the safety factor; docs/stability.md §9).

use crate::AppError;
use serde::Serialize;
use std::fmt::Write as _;
use tripod_config::{RobotConfig, Stability};
use tripod_contact::{
    ContactProblem, Error as CErr, LegTorque, Matrix2, Objective, SafetyFactor, Solution, Solver,
    Vec3,
};
use tripod_dynamics::DynamicsModel;
use tripod_sim::{Controller, Tick, TickData, tick};

/// Samples per second of the stability analysis: one cycle at 100 Hz
/// (601 samples of the paper's 6 s cycle; the figures in docs/stability.md
/// are at this rate). `tripod simulate` gives the same outputs at its own
/// rate, 1 kHz by default.
pub const RATE_HZ: f64 = 100.0;

/// One stage's figures.
#[derive(Debug, Clone, Serialize)]
pub struct StageJson {
    /// 1, 2 or 3.
    pub stage: usize,
    /// The legs on the wall (1-based).
    pub feet_in_contact: Vec<usize>,
    /// Per leg, the largest required holding force over the stage under the
    /// objective's distribution, N (`null` for the swing leg, or when every
    /// sample of the stage falls).
    pub required_holding_n: [Option<f64>; 3],
    /// The smallest safety factor `s*` over the stage (`null`: unlimited or
    /// not defined, such as for falling samples).
    pub min_safety_factor: Option<f64>,
    /// When it occurs, s.
    pub min_safety_factor_time_s: Option<f64>,
    /// The first fall in the stage (with `--allow-falls`), one line.
    pub fall: Option<String>,
}

/// `stability` in `tripod.check.v1` (docs/cli.md).
#[derive(Debug, Clone, Serialize)]
pub struct StabilityJson {
    /// Samples per second, Hz.
    pub rate_hz: f64,
    /// Samples analysed over one cycle.
    pub samples: usize,
    /// Gravity in {W}, m/s^2.
    pub gravity_m_s2: [f64; 3],
    /// The configured safety factor `S`.
    pub safety_factor: f64,
    /// `"min-norm"` or `"max-margin"`.
    pub objective: &'static str,
    /// Per stage.
    pub stages: Vec<StageJson>,
    /// Samples at which the robot falls (0 unless `--allow-falls`).
    pub falling_samples: usize,
    /// The smallest holding force per foot (N) that keeps the whole cycle
    /// on the wall at `S`, all holding forces scaled alike; `null` for a
    /// foot with no holding limit, or when no scaling holds.
    pub smallest_holding_n: [Option<f64>; 3],
    /// `tripod report` only (else `null`s): the smallest holding force of
    /// each foot alone (N) that keeps the whole cycle on the wall at `S`,
    /// the other feet keeping their configured holding forces (by
    /// bisection, to 1e-4 of the configured value, on whether every sample
    /// has an admissible wrench); `null` for a foot with no holding limit,
    /// or when the cycle falls as configured.
    pub smallest_holding_alone_n: [Option<f64>; 3],
    /// The smallest safety factor over the cycle and when.
    pub min_safety_factor: Option<f64>,
    /// When, s.
    pub min_safety_factor_time_s: Option<f64>,
    /// The largest |moment about the support line| over the cycle, N m, and when.
    pub max_line_moment_n_m: Option<f64>,
    /// When, s.
    pub max_line_moment_time_s: Option<f64>,
}

fn fall_err(cfg: &RobotConfig, line: String) -> AppError {
    AppError::Stability {
        config: cfg.source.clone(),
        line,
    }
}

/// The contact problem of one control tick ([`Stability::problem`] at the
/// tick's CG, required wrench and feet): what `check`, `report`,
/// `simulate` and the benches solve.
pub fn problem(st: &Stability, mass: f64, out: &Tick) -> ContactProblem {
    let s = &out.gait;
    let req = out.torques.required;
    st.problem(
        Vec3::new(s.body.x, s.body.y, s.body.z),
        [req.force.x, req.force.y],
        req.moment,
        mass,
        std::array::from_fn(|i| [s.legs[i].foot_world.x, s.legs[i].foot_world.y]),
        std::array::from_fn(|i| s.legs[i].phase == tripod_gait::Phase::Support),
    )
}

/// The objective's name as the config spells it (`surface.objective`).
pub(crate) fn objective_name(o: Objective) -> &'static str {
    match o {
        Objective::MaxMargin => "max-margin",
        Objective::MinTorque => "min-torque",
        _ => "min-norm",
    }
}

/// The contact solve of one tick under the config's objective, started
/// from `solver`'s previous call (consecutive samples of a run: a warm
/// start, docs/stability.md section 4). `min-torque` takes each support
/// leg's foot Jacobian, turned into `{W}` by the trunk's heading (`J_W = R(psi)
/// J_B`: the leg's `-J_B^T F_B` is `-(R J_B)^T F_W`), and its joint torques
/// without the foot's part (inertial, Coriolis, gravity and trunk-motion
/// parts of the tick). Allocates nothing.
///
/// # Errors
/// Those of [`tripod_contact::Solver::solve`] and
/// [`tripod_contact::Solver::solve_min_torque`] (a fall among them).
pub fn solve_tick(
    solver: &mut Solver,
    objective: Objective,
    p: &ContactProblem,
    out: &Tick,
    dynamics: &DynamicsModel,
) -> Result<Solution, CErr> {
    if objective != Objective::MinTorque {
        return solver.solve(p, objective);
    }
    let (sn, cs) = out.gait.heading.sin_cos();
    let turn = Matrix2::new(cs, -sn, sn, cs);
    let legs: [LegTorque; 3] = std::array::from_fn(|i| {
        let t = &out.torques.legs[i];
        LegTorque {
            jacobian: turn * dynamics.legs()[i].leg().jacobian_at(&out.gait.legs[i].pose),
            torque: std::array::from_fn(|k| {
                t.inertial[k] + t.coriolis[k] + t.gravity[k] + t.body[k]
            }),
        }
    });
    solver.solve_min_torque(p, &legs)
}

/// The analysis over one cycle; `None` without contacts. A fall is an error
/// (exit 4, one line) unless `allow_falls`.
pub(crate) fn analyse(
    cfg: &RobotConfig,
    allow_falls: bool,
) -> Result<Option<StabilityJson>, AppError> {
    analyse_with(cfg, allow_falls, false)
}

/// [`analyse`], and with `alone` each foot's smallest holding force alone
/// ([`StabilityJson::smallest_holding_alone_n`], what `tripod report` adds).
pub(crate) fn analyse_with(
    cfg: &RobotConfig,
    allow_falls: bool,
    alone: bool,
) -> Result<Option<StabilityJson>, AppError> {
    let Some(st) = cfg.stability else {
        return Ok(None);
    };
    let sim = |cause| AppError::Sim {
        config: cfg.source.clone(),
        cause,
    };
    let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).map_err(sim)?;
    let mut data = TickData::new();
    let mut out = Tick::default();
    let n = ctrl.tick_count(RATE_HZ).map_err(sim)?;
    let mass = ctrl.dynamics().total_mass();
    let mut stages: Vec<StageJson> = (0..3)
        .map(|k| StageJson {
            stage: k + 1,
            feet_in_contact: vec![],
            required_holding_n: [None; 3],
            min_safety_factor: None,
            min_safety_factor_time_s: None,
            fall: None,
        })
        .collect();
    let mut falling = 0;
    let mut min_s: Option<(f64, f64)> = None;
    let mut max_line: Option<(f64, f64)> = None;
    let mut no_scaling_holds = false;
    let mut solver = Solver::new();
    let mut problems = Vec::with_capacity(if alone { n } else { 0 });
    for k in 0..n {
        let t = ctrl.tick_time(k, RATE_HZ);
        tick(&ctrl, &mut data, t, &mut out).map_err(sim)?;
        let stage = out.gait.stage.min(2);
        let p = problem(&st, mass, &out);
        if alone {
            problems.push((t, p));
        }
        let sg = &mut stages[stage];
        if sg.feet_in_contact.is_empty() {
            sg.feet_in_contact = (0..3)
                .filter(|&i| p.feet[i].in_contact)
                .map(|i| i + 1)
                .collect();
        }
        match solve_tick(&mut solver, st.objective, &p, &out, ctrl.dynamics()) {
            Ok(sol) => {
                for i in 0..3 {
                    if p.feet[i].in_contact {
                        let r = sol.feet[i].required_holding;
                        let e = sg.required_holding_n[i].get_or_insert(r);
                        *e = e.max(r);
                    }
                }
                if let Some(m) = sol.line_moment
                    && max_line.is_none_or(|(v, _)| m.abs() > v)
                {
                    max_line = Some((m.abs(), t));
                }
            }
            Err(CErr::Falls(fall)) => {
                let line = format!("t = {t:.3} s, stage {}: {fall}", stage + 1);
                if !allow_falls {
                    return Err(fall_err(cfg, line));
                }
                falling += 1;
                sg.fall.get_or_insert(line);
                // The safety factor below says by how much it falls short.
            }
            Err(e) => return Err(fall_err(cfg, format!("t = {t:.3} s: contact solver: {e}"))),
        }
        match solver.safety_factor(&p) {
            Ok(Some(SafetyFactor::Finite(s))) => {
                if sg.min_safety_factor.is_none_or(|v| s < v) {
                    sg.min_safety_factor = Some(s);
                    sg.min_safety_factor_time_s = Some(t);
                }
                if min_s.is_none_or(|(v, _)| s < v) {
                    min_s = Some((s, t));
                }
            }
            Ok(Some(SafetyFactor::Unlimited)) => {}
            Ok(None) | Err(CErr::Falls(_)) => no_scaling_holds = true,
            Err(e) => return Err(fall_err(cfg, format!("t = {t:.3} s: contact solver: {e}"))),
        }
    }
    let smallest = std::array::from_fn(|i| {
        let h = st.contacts[i].holding();
        match min_s {
            _ if !h.is_finite() || no_scaling_holds => None,
            Some((s, _)) => Some(h * st.safety_factor / s),
            None => Some(0.0),
        }
    });
    let smallest_alone = if alone && falling == 0 {
        let mut v = [None; 3];
        for (i, slot) in v.iter_mut().enumerate() {
            *slot = smallest_alone(&problems, i, st.contacts[i].holding())
                .map_err(|(t, e)| fall_err(cfg, format!("t = {t:.3} s: contact solver: {e}")))?;
        }
        v
    } else {
        [None; 3]
    };
    Ok(Some(StabilityJson {
        rate_hz: RATE_HZ,
        samples: n,
        gravity_m_s2: [st.gravity.x, st.gravity.y, st.gravity.z],
        safety_factor: st.safety_factor,
        objective: objective_name(st.objective),
        stages,
        falling_samples: falling,
        smallest_holding_n: smallest,
        smallest_holding_alone_n: smallest_alone,
        min_safety_factor: min_s.map(|x| x.0),
        min_safety_factor_time_s: min_s.map(|x| x.1),
        max_line_moment_n_m: max_line.map(|x| x.0),
        max_line_moment_time_s: max_line.map(|x| x.1),
    }))
}

/// The smallest holding force of foot `i` alone (the others as in the
/// problems) with which every problem has an admissible wrench, by
/// bisection between 0 and `configured` (which holds) to 1e-4 of
/// `configured`: feasibility grows with the holding force (the foot's
/// limits only widen), so the bracket's upper end is the answer. `None`
/// for a foot without a holding limit or never on the surface.
fn smallest_alone(
    problems: &[(f64, ContactProblem)],
    i: usize,
    configured: f64,
) -> Result<Option<f64>, (f64, CErr)> {
    if !configured.is_finite() || !problems.iter().any(|(_, p)| p.feet[i].in_contact) {
        return Ok(None);
    }
    let mut solver = Solver::new();
    let mut holds = |f: f64| -> Result<bool, (f64, CErr)> {
        solver.reset();
        for (t, p) in problems {
            if !p.feet[i].in_contact {
                continue;
            }
            let mut q = *p;
            q.feet[i].contact = p.feet[i].contact.with_holding(f).map_err(|e| (*t, e))?;
            match solver.solve(&q, Objective::MinNorm) {
                Ok(_) => {}
                Err(CErr::Falls(_)) => return Ok(false),
                Err(e) => return Err((*t, e)),
            }
        }
        Ok(true)
    };
    if holds(0.0)? {
        return Ok(Some(0.0));
    }
    let (mut lo, mut hi) = (0.0, configured);
    while hi - lo > 1e-4 * configured {
        let mid = 0.5 * (lo + hi);
        if holds(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

fn n(x: Option<f64>, unit: &str) -> String {
    match x {
        Some(v) => format!("{v:.3} {unit}"),
        None => "-".to_string(),
    }
}

/// The text block of `tripod check` and `tripod report`.
pub(crate) fn render(s: &StabilityJson) -> String {
    let mut o = String::new();
    let g = s.gravity_m_s2;
    let _ = writeln!(
        o,
        "stability: gravity [{}, {}, {}] m/s^2, safety factor {}, {}, {} samples at {} Hz",
        g[0], g[1], g[2], s.safety_factor, s.objective, s.samples, s.rate_hz
    );
    for sg in &s.stages {
        let feet: Vec<String> = sg.feet_in_contact.iter().map(|f| f.to_string()).collect();
        let _ = write!(o, "  stage {} (feet {}):", sg.stage, feet.join(" "));
        if let Some(f) = &sg.fall {
            let _ = writeln!(o, " FALLS: {f}");
            continue;
        }
        let need: Vec<String> = (0..3)
            .filter_map(|i| sg.required_holding_n[i].map(|v| format!("foot {} {v:.3} N", i + 1)))
            .collect();
        let _ = write!(o, " required holding force {}", need.join(", "));
        match (sg.min_safety_factor, sg.min_safety_factor_time_s) {
            (Some(v), Some(t)) => {
                let _ = writeln!(o, "; smallest safety factor {v:.3} at t = {t:.3} s");
            }
            _ => {
                let _ = writeln!(o, "; safety factor unlimited");
            }
        }
    }
    if s.falling_samples > 0 {
        let _ = writeln!(
            o,
            "  falls at {} of {} samples",
            s.falling_samples, s.samples
        );
    }
    o
}

/// The extra lines of `tripod report`: the worst instants and the smallest
/// holding force per foot.
pub(crate) fn render_report(s: &StabilityJson) -> String {
    let mut o = render(s);
    let at = |v: Option<f64>, t: Option<f64>, unit: &str| match (v, t) {
        (Some(v), Some(t)) => format!("{v:.4}{unit} at t = {t:.3} s"),
        _ => "-".to_string(),
    };
    let _ = writeln!(
        o,
        "  worst: smallest safety factor {}; largest moment about the support line {}",
        at(s.min_safety_factor, s.min_safety_factor_time_s, ""),
        at(s.max_line_moment_n_m, s.max_line_moment_time_s, " N m")
    );
    let _ = writeln!(
        o,
        "  smallest holding force that keeps the cycle on the wall at S = {}: foot 1 {}, foot 2 {}, foot 3 {}",
        s.safety_factor,
        n(s.smallest_holding_n[0], "N"),
        n(s.smallest_holding_n[1], "N"),
        n(s.smallest_holding_n[2], "N")
    );
    if s.smallest_holding_alone_n.iter().any(Option::is_some) {
        let _ = writeln!(
            o,
            "  smallest holding force of each foot alone, the others as configured: foot 1 {}, foot 2 {}, foot 3 {}",
            n(s.smallest_holding_alone_n[0], "N"),
            n(s.smallest_holding_alone_n[1], "N"),
            n(s.smallest_holding_alone_n[2], "N")
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tick of the cups config followed by its contact problem and the
    /// warm solves `tripod simulate` does at every sample (each objective's
    /// distribution and the safety factor) allocates nothing, over the
    /// whole cycle at 100 Hz (601 ticks, the phase changes included).
    /// The cups config's stability section, its controller for one cycle
    /// and the robot's mass.
    fn cups() -> (Stability, Controller, f64) {
        let cfg = tripod_config::parse(
            "configs/hazra-hui-cups.toml",
            include_str!("../../../../configs/hazra-hui-cups.toml"),
        )
        .unwrap();
        let ctrl = Controller::new(&cfg.robot, &cfg.gait, &cfg.start, &cfg.dynamics, 1).unwrap();
        let mass = ctrl.dynamics().total_mass();
        (cfg.stability.unwrap(), ctrl, mass)
    }

    /// The paper's robot on 10 mm cups (the cups config), every 1 kHz
    /// sample of its cycle, each objective: the solved foot wrenches balance
    /// the robot in 3-D (the required wrench, six equations) to 1e-9 N and
    /// N m, checked here from the wrenches themselves (not the solver's
    /// residual); every foot meets its pull-off, slip, tilt and twist limits
    /// at the safety factor (the required holding force recomputed here from
    /// the wrench, at most the cup's); and the required wrench's in-plane
    /// part is what the planar dynamics' foot forces carry (their sum, and
    /// their moment about the wall normal).
    #[test]
    fn the_paper_cycle_balances_in_3d_at_every_sample() {
        let (st, ctrl, mass) = cups();
        let mut data = TickData::new();
        let mut out = Tick::default();
        let mut solvers = [Solver::new(); 3];
        let n = ctrl.tick_count(1000.0).unwrap();
        let (mut worst_f, mut worst_m, mut worst_plane, mut worst_hold) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut solves = 0;
        for k in 0..n {
            tick(&ctrl, &mut data, ctrl.tick_time(k, 1000.0), &mut out).unwrap();
            let p = problem(&st, mass, &out);
            // The planar dynamics' foot forces carry the in-plane part.
            let (mut fp, mut mz) = (tripod_contact::Vec2::zeros(), 0.0);
            for (i, f) in out.torques.feet.iter().enumerate() {
                if p.feet[i].in_contact {
                    fp += f;
                    let q = p.feet[i].position;
                    mz += q.x * f.y - q.y * f.x;
                }
            }
            worst_plane = worst_plane
                .max((fp.x - p.required.force.x).abs())
                .max((fp.y - p.required.force.y).abs())
                .max((mz - p.required.moment.z).abs());
            for (s, o) in solvers.iter_mut().zip([
                Objective::MinNorm,
                Objective::MinTorque,
                Objective::MaxMargin,
            ]) {
                let sol = solve_tick(s, o, &p, &out, ctrl.dynamics()).unwrap();
                solves += 1;
                let (mut f, mut m) = (Vec3::zeros(), Vec3::zeros());
                for (i, r) in sol.feet.iter().enumerate() {
                    if !p.feet[i].in_contact {
                        assert_eq!((r.force, r.moment), (Vec3::zeros(), Vec3::zeros()));
                        continue;
                    }
                    let q = p.feet[i].position;
                    f += r.force;
                    m += Vec3::new(q.x, q.y, 0.0).cross(&r.force) + r.moment;
                    // Each limit at the safety factor, from the wrench.
                    let c = st.contacts[i];
                    let (fz, ft) = (r.force.z, r.force.x.hypot(r.force.y));
                    let (mt, mzz) = (r.moment.x.hypot(r.moment.y), r.moment.z.abs());
                    let need = p.safety_factor
                        * [
                            0.0,
                            -fz,
                            ft / c.mu() - fz,
                            mt / c.tilt_arm() - fz,
                            mzz / c.twist_arm() - fz,
                        ]
                        .into_iter()
                        .fold(0.0, f64::max);
                    worst_hold = worst_hold.max(need / c.holding());
                }
                worst_f = worst_f.max((f - p.required.force).norm());
                worst_m = worst_m.max((m - p.required.moment).norm());
            }
        }
        eprintln!(
            "3-D balance {worst_f:e} N, {worst_m:e} N m; planar {worst_plane:e}; holding used {worst_hold}"
        );
        assert_eq!(solves, 3 * n);
        assert!(
            worst_f < 1e-9 && worst_m < 1e-9,
            "balance residual {worst_f:e} N, {worst_m:e} N m"
        );
        assert!(
            worst_plane < 1e-9,
            "in-plane part vs the planar forces: {worst_plane:e}"
        );
        assert!(
            worst_hold <= 1.0 + 1e-9,
            "a foot needs {worst_hold} of its holding force"
        );
        assert!(
            worst_hold > 0.1,
            "the limits are not exercised: {worst_hold}"
        );
    }

    #[test]
    fn the_tick_with_its_contact_solves_allocates_nothing() {
        let (st, ctrl, mass) = cups();
        let mut data = TickData::new();
        let mut out = Tick::default();
        let mut solvers = [Solver::new(); 3];
        let mut solved = 0;
        let n = ctrl.tick_count(1000.0).unwrap();
        let allocations = allocation_counter::measure(|| {
            for k in (0..n).step_by(10) {
                tick(&ctrl, &mut data, ctrl.tick_time(k, 1000.0), &mut out).unwrap();
                let p = problem(&st, mass, &out);
                for (s, o) in solvers.iter_mut().zip([
                    Objective::MinNorm,
                    Objective::MinTorque,
                    Objective::MaxMargin,
                ]) {
                    solved += usize::from(solve_tick(s, o, &p, &out, ctrl.dynamics()).is_ok());
                    solved += usize::from(matches!(s.safety_factor(&p), Ok(Some(_))));
                }
            }
        })
        .count_total;
        assert_eq!(allocations, 0);
        assert_eq!(solved, 6 * n.div_ceil(10));
    }
}
