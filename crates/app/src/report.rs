//! `tripod report`: the numbers a motor is chosen by.

use crate::simulate::{COMPONENTS, Summary};
use std::fmt::Write as _;
use tripod_sim::{ComponentStats, JointStats};

/// The paper's reported torque ranges (Section 6), N m: joint 1, joint 2.
pub const PAPER_RANGES: [(f64, f64); 2] = [(-0.004, 0.00585), (-0.00003, 0.00007)];

fn component(j: &JointStats, k: usize) -> &ComponentStats {
    [&j.inertial, &j.coriolis, &j.gravity, &j.body, &j.foot, &j.total][k]
}

/// The report as text.
pub fn render(s: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} ({}): {} gait, {} model, {} foot reactions, {} cycle(s) at {} Hz",
        s.robot, s.source, s.mode, s.model, s.reactions, s.cycles, s.rate
    );
    let _ = writeln!(out, "\ntorque per leg and joint, N m (joint 1 = hip theta2, joint 2 = knee theta3):");
    let _ = writeln!(out, "  leg joint component          min          max          rms");
    for l in 0..3 {
        for j in 0..2 {
            let st = &s.stats.joints[l][j];
            for (k, name) in COMPONENTS.iter().enumerate() {
                let c = component(st, k);
                let _ = writeln!(
                    out,
                    "  {:3} {:5} {:9} {:12.4e} {:12.4e} {:12.4e}",
                    l + 1,
                    j + 1,
                    name,
                    c.min,
                    c.max,
                    c.rms()
                );
            }
        }
    }
    let cycles = s.cycles as f64;
    let _ = writeln!(out, "\nper joint: peak speed, peak |power|, energy per cycle (|P| and positive work):");
    let _ = writeln!(out, "  leg joint  speed rad/s     power W  |P| J/cycle  work J/cycle");
    for l in 0..3 {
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
    let _ = writeln!(out, "\npeak foot force per leg, N: {:.4} {:.4} {:.4}", s.stats.peak_foot_force[0], s.stats.peak_foot_force[1], s.stats.peak_foot_force[2]);
    let _ = writeln!(out, "\nthe paper's reported ranges (Section 6) beside this run's, all legs, N m:");
    for j in 0..2 {
        let lo = (0..3).map(|l| s.stats.joints[l][j].total.min).fold(f64::INFINITY, f64::min);
        let hi = (0..3).map(|l| s.stats.joints[l][j].total.max).fold(f64::NEG_INFINITY, f64::max);
        let (plo, phi) = PAPER_RANGES[j];
        let _ = writeln!(out, "  joint {}: paper {:+.5} to {:+.5}   tripod {:+.5} to {:+.5}", j + 1, plo, phi, lo, hi);
    }
    out
}
