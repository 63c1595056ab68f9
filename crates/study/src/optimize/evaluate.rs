//! A design's feasibility and score: every check of `tripod check`, on one run.

use super::*;

/// Checks `cfg` as `tripod check` does ([`crate::check`] at 1 kHz) and
/// scores it on the same run; `Err` names the first check it fails (the
/// gait, then the motors, then the contacts), with a penalty that orders
/// the failures for the search.
pub fn evaluate(cfg: &RobotConfig) -> Result<Metrics, Infeasible> {
    let gait = |e: Error| match e {
        Error::Gait { cause, .. } => format!("gait: {cause}"),
        e => e.message(),
    };
    let study = Study::checked(cfg).map_err(|e| Infeasible::new(gait(e), 20.0))?;
    let dt = crate::check_step(study.gait().duration(), 1000.0);
    let poses = study
        .check_motion(1.0 / dt)
        .map_err(|e| Infeasible::new(gait(e), 10.0))?;
    let checked =
        crate::check::run_checks(&study, 1.0 / dt, (poses, 1.0 / dt), Contacts::Mark, false)
            .map_err(|e| match e {
                Error::Stability { line, .. } => Infeasible::new(format!("stability: {line}"), 6.0),
                e => Infeasible::new(e.message(), 10.0),
            })?;
    let motors = checked.motors;
    if let Some(report) = &motors
        && let Err(v) = report.verdict()
    {
        let margin = report.limiting_report().margin().0;
        return Err(Infeasible::new(
            format!("motor: {v}"),
            1.0 + (-margin).clamp(0.0, 4.0),
        ));
    }
    if let Some(line) = checked.first_fall {
        return Err(Infeasible::new(format!("stability: {line}"), 6.0));
    }
    let required_adhesion = checked.stability.map(|s| {
        s.stages
            .iter()
            .flat_map(|st| st.required_holding_n.iter().flatten().copied())
            .fold(0.0, Real::max)
    });
    let stats = checked.stats;
    let j = stats.joints.iter().flatten();
    let peak_torque = j.clone().map(|s| s.total.peak()).fold(0.0, Real::max);
    let rms_torque = j.clone().map(|s| s.total.rms()).fold(0.0, Real::max);
    let energy: Real = j.map(|s| s.energy_abs).sum();
    let peak_of = |k: usize| {
        (0..LEGS)
            .map(|l| stats.joints[l][k].total.peak())
            .fold(0.0, Real::max)
    };
    Ok(Metrics {
        peak_torque,
        peak_hip_torque: peak_of(0),
        peak_knee_torque: peak_of(1),
        rms_torque,
        energy_per_metre: energy / cfg.gait.stroke,
        cycle_time: cfg.gait.cycle_time,
        required_adhesion,
        stats,
        motors,
    })
}
