//! `tripod optimize`: minimise an objective over config values with bounds
//! (and discrete choices), subject to every check tripod has
//! (docs/optimization.md, "tripod optimize").
//!
//! A design is the config with the varied keys set (`tripod_config::edit`,
//! the key spelling of `tripod sweep`). It is feasible when the config
//! validates (ranges, reach of the start pose), the whole gait passes
//! `tripod check`'s gait check (reach, joint limits, clearance, singularity
//! margin at 1 kHz), every motor of `[motors]` follows the cycle (envelope
//! and RMS, at the same samples as `tripod check`), and, with contacts
//! configured, the robot stays on the wall (`tripod check`'s stability
//! analysis). The objective is scored on the same one-cycle run as the
//! motor check. The search is `tripod_optimize::minimize` (CMA-ES, seeded;
//! the population is evaluated in parallel with rayon, and the result does
//! not depend on the thread count).

use crate::{Contacts, Error, Study};
use std::fmt::Write as _;
use tripod_config::RobotConfig;
use tripod_config::edit::{Document, EditError, EditValue, KeyPath};
use tripod_config::fmt::exact as num;
use tripod_geometry::{LEGS, Real};
use tripod_motor::MotorReport;
use tripod_optimize::{Infeasible, Options, Point, Problem, minimize};
use tripod_sim::Stats;

mod evaluate;
mod objective;
mod search;
mod table;
mod vary;

pub use evaluate::*;
pub use objective::*;
pub use search::*;
pub use table::*;
pub use vary::*;

#[cfg(test)]
mod tests {
    use super::*;

    /// One grammar for ranges: `LO:HI` (sweep's START:STOP without the
    /// steps); the older `LO..HI` reads the same, with a hint; a sweep's
    /// STEPS is refused with a message that says so.
    #[test]
    fn ranges_are_lo_colon_hi_and_the_old_form_reads_the_same_with_a_hint() {
        let range = |s: &str| match Vary::parse(s) {
            Ok(Vary::Range { lower, upper, .. }) => (lower, upper),
            other => panic!("{s}: {other:?}"),
        };
        assert_eq!(range("gait.stroke=0.02:0.04"), (0.02, 0.04));
        assert_eq!(range("gait.stroke=0.02..0.04"), (0.02, 0.04));
        assert_eq!(range("legs[1].foot[1]=-0.01:0.03"), (-0.01, 0.03));
        assert!(Vary::hint("gait.stroke=0.02:0.04").is_none());
        let h = Vary::hint("gait.stroke=0.02..0.04").unwrap();
        assert!(h.contains("gait.stroke=0.02:0.04"), "{h}");
        let e = Vary::parse("gait.stroke=0.02:0.04:5")
            .unwrap_err()
            .to_string();
        assert!(e.contains("sweep's grid") && e.contains("KEY=LO:HI"), "{e}");
        let e = Vary::parse("gait.stroke=0.04:0.02")
            .unwrap_err()
            .to_string();
        assert!(e.contains("0.04:0.02 is empty"), "{e}");
        assert!(matches!(
            Vary::parse("legs[1].branch=positive,negative"),
            Ok(Vary::Choice { .. })
        ));
    }
}
