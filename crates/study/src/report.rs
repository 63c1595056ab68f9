//! The report of a run (`tripod report`): the numbers a motor is chosen
//! by, beside the paper's ranges, as text and JSON.

use crate::simulate::Summary;
use serde::Serialize;
use std::fmt::Write as _;
use tripod_geometry::LEGS;
use tripod_record::{COMPONENTS, PAPER_RANGES, total_range};
use tripod_sim::ComponentStats;

/// The report as text.
pub fn render(s: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} ({}): {} gait, {} model, {} foot reactions, {} cycle(s) at {} Hz",
        s.robot, s.source, s.mode, s.model, s.reactions, s.cycles, s.rate
    );
    let _ = writeln!(
        out,
        "\ntorque per leg and joint, N m (joint 1 = hip theta2, joint 2 = knee theta3):"
    );
    let _ = writeln!(
        out,
        "  leg joint component          min          max          rms"
    );
    for l in 0..LEGS {
        for j in 0..2 {
            let st = &s.stats.joints[l][j];
            for comp in &COMPONENTS {
                let c = (comp.stats)(st);
                let _ = writeln!(
                    out,
                    "  {:3} {:5} {:9} {:12.4e} {:12.4e} {:12.4e}",
                    l + 1,
                    j + 1,
                    comp.column,
                    // `+ 0.0` prints a negative zero as 0.
                    c.min + 0.0,
                    c.max + 0.0,
                    c.rms()
                );
            }
        }
    }
    let body_zero = s
        .stats
        .joints
        .iter()
        .flatten()
        .all(|j| j.body.min == 0.0 && j.body.max == 0.0);
    if body_zero {
        let _ = writeln!(
            out,
            "  (body: zero throughout: the CG moves at constant speed, so y_c'' = 0; docs/dynamics.md)"
        );
    }
    let cycles = s.cycles as f64;
    let _ = writeln!(
        out,
        "\nper joint: peak speed, peak |power|, energy per cycle (|P| and positive work):"
    );
    let _ = writeln!(
        out,
        "  leg joint  speed rad/s     power W  |P| J/cycle  work J/cycle"
    );
    for l in 0..LEGS {
        for j in 0..2 {
            let st = &s.stats.joints[l][j];
            let _ = writeln!(
                out,
                "  {:3} {:5} {:12.5} {:11.4e} {:12.4e} {:13.4e}",
                l + 1,
                j + 1,
                st.peak_speed,
                st.peak_power,
                st.energy_abs / cycles,
                st.energy_positive / cycles
            );
        }
    }
    let _ = writeln!(
        out,
        "\npeak foot force per leg, N: {:.4} {:.4} {:.4}",
        s.stats.peak_foot_force[0], s.stats.peak_foot_force[1], s.stats.peak_foot_force[2]
    );
    let _ = writeln!(
        out,
        "\nthe paper's reported ranges (Section 6) beside this run's, all legs, N m:"
    );
    for (j, &(plo, phi)) in PAPER_RANGES.iter().enumerate() {
        let (lo, hi) = total_range(&s.stats, j);
        let _ = writeln!(
            out,
            "  joint {}: paper {:+.5} to {:+.5}   tripod {:+.5} to {:+.5}",
            j + 1,
            plo,
            phi,
            lo,
            hi
        );
    }
    let ratio = |j: usize| {
        let (lo, hi) = total_range(&s.stats, j);
        let (plo, phi) = PAPER_RANGES[j];
        lo.abs().max(hi.abs()) / plo.abs().max(phi.abs())
    };
    let _ = writeln!(
        out,
        "  why they differ ({:.0}x, {:.0}x): {}the paper's joint 2 range lies below its own eq. (7) gravity term; see docs/dynamics.md, \"Reproduction of the paper's figures\"",
        ratio(0),
        ratio(1),
        if s.reactions == "none" {
            ""
        } else {
            "the paper has no foot reactions, which here carry the robot on its support feet; "
        }
    );
    out
}

/// `tripod report --format json` (schema `tripod.report.v1`, docs/cli.md).
#[derive(Debug, Serialize)]
pub struct ReportJson<'a> {
    /// The run: schema, robot, source, mode, model, foot_reactions, cycles,
    /// rate_hz, samples.
    #[serde(flatten)]
    pub run: crate::RunJson<'a>,
    /// Per leg and joint, leg-major.
    pub joints: Vec<ReportJointJson>,
    /// Largest |foot force| per leg, N (JSON key `peak_foot_force_N`).
    #[serde(rename = "peak_foot_force_N")]
    pub peak_foot_force_n: [f64; LEGS],
    /// The paper's ranges beside this run's, per joint (JSON key `paper_ranges_Nm`).
    #[serde(rename = "paper_ranges_Nm")]
    pub paper_ranges_nm: Vec<RangeJson>,
}

/// Min, max and RMS of one torque component, N m.
#[derive(Debug, Serialize)]
pub struct MinMaxRms {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Root mean square over the samples.
    pub rms: f64,
}

/// The torque components of one joint, N m.
#[derive(Debug, Serialize)]
pub struct ComponentsJson {
    /// `M q''`.
    pub inertial: MinMaxRms,
    /// Coriolis and centrifugal.
    pub coriolis: MinMaxRms,
    /// Gravity.
    pub gravity: MinMaxRms,
    /// Due to the trunk's motion: its acceleration and, on a turning
    /// trunk, its yaw rate terms (docs/dynamics.md, "Which part").
    pub body: MinMaxRms,
    /// Foot reactions.
    pub foot: MinMaxRms,
    /// The motor's total.
    pub total: MinMaxRms,
}

/// One joint of `tripod.report.v1`.
#[derive(Debug, Serialize)]
pub struct ReportJointJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// Joint, 1 (hip, theta2) or 2 (knee, theta3).
    pub joint: usize,
    /// The torque components (JSON key `torque_Nm`).
    #[serde(rename = "torque_Nm")]
    pub torque_nm: ComponentsJson,
    /// Largest |speed|, rad/s.
    pub peak_speed_rad_s: f64,
    /// Largest |tau q'|, W (JSON key `peak_power_W`).
    #[serde(rename = "peak_power_W")]
    pub peak_power_w: f64,
    /// Integral of |tau q'| per cycle, J (JSON key `energy_abs_J_per_cycle`).
    #[serde(rename = "energy_abs_J_per_cycle")]
    pub energy_abs_j_per_cycle: f64,
    /// Positive work per cycle, J (JSON key `work_J_per_cycle`).
    #[serde(rename = "work_J_per_cycle")]
    pub work_j_per_cycle: f64,
}

/// The paper's and this run's total-torque range of one joint over all legs, N m.
#[derive(Debug, Serialize)]
pub struct RangeJson {
    /// Joint, 1 or 2.
    pub joint: usize,
    /// The paper's `[min, max]` (Section 6).
    pub paper: [f64; 2],
    /// This run's `[min, max]`.
    pub tripod: [f64; 2],
}

fn mmr(c: &ComponentStats) -> MinMaxRms {
    MinMaxRms {
        min: c.min,
        max: c.max,
        rms: c.rms(),
    }
}

/// The report as `tripod.report.v1` JSON.
pub fn json(s: &Summary) -> ReportJson<'_> {
    let cycles = s.cycles as f64;
    let mut joints = Vec::with_capacity(6);
    for l in 0..LEGS {
        for j in 0..2 {
            let st = &s.stats.joints[l][j];
            joints.push(ReportJointJson {
                leg: l + 1,
                joint: j + 1,
                torque_nm: ComponentsJson {
                    inertial: mmr(&st.inertial),
                    coriolis: mmr(&st.coriolis),
                    gravity: mmr(&st.gravity),
                    body: mmr(&st.body),
                    foot: mmr(&st.foot),
                    total: mmr(&st.total),
                },
                peak_speed_rad_s: st.peak_speed,
                peak_power_w: st.peak_power,
                energy_abs_j_per_cycle: st.energy_abs / cycles,
                work_j_per_cycle: st.energy_positive / cycles,
            });
        }
    }
    let paper_ranges_nm = (0..2)
        .map(|j| {
            let (lo, hi) = total_range(&s.stats, j);
            RangeJson {
                joint: j + 1,
                paper: [PAPER_RANGES[j].0, PAPER_RANGES[j].1],
                tripod: [lo, hi],
            }
        })
        .collect();
    ReportJson {
        run: s.run_json("tripod.report.v1"),
        joints,
        peak_foot_force_n: s.stats.peak_foot_force,
        paper_ranges_nm,
    }
}

/// What `tripod report` finds in one run: the run's summary, the stage
/// table of its contact analysis (with each foot's smallest holding force
/// alone) and its motor check, all from the same samples.
#[derive(Debug, Clone)]
pub struct Reported {
    /// The run.
    pub summary: Summary,
    /// The stage table, with contacts configured.
    pub stability: Option<crate::StabilityJson>,
    /// The motor check, with `[motors]` configured.
    pub motors: Option<tripod_motor::MotorReport>,
}

/// Plans and runs `cfg` with `opts` for its report.
///
/// # Errors
/// Those of [`crate::plan`] and [`crate::simulate`], and a contact solver
/// that breaks down in the search for a foot's smallest holding force.
pub fn report(
    cfg: &tripod_config::RobotConfig,
    opts: &crate::SimOptions,
) -> Result<Reported, crate::Error> {
    let study = crate::plan(cfg, opts)?;
    let mut stages = cfg
        .stability
        .map(|st| crate::CycleStability::new(st, opts.rate, true));
    let mut envelope = cfg
        .motors
        .as_ref()
        .map(|m| crate::MotorEnvelope::new(cfg, m));
    let mut observers: Vec<&mut dyn crate::Observer> = Vec::new();
    if let Some(s) = stages.as_mut() {
        observers.push(s);
    }
    if let Some(e) = envelope.as_mut() {
        observers.push(e);
    }
    let sinks = crate::Sinks {
        observers,
        ..crate::Sinks::default()
    };
    let (summary, _) = crate::simulate(&study, opts, sinks)?;
    Ok(Reported {
        summary,
        stability: stages.map(|s| s.finish(cfg)).transpose()?,
        motors: envelope.map(|e| e.report()),
    })
}
