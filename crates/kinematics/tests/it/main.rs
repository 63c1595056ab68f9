//! Integration tests of tripod-kinematics.
//!
//! - `leg`: FK against IK, the D-H chain, finite differences and the mirror
//!   symmetry of the two branches, for random legs.
//! - `errors`: every error variant and what its message names.
//! - `paper`: the paper's robot (Section 5): its initial feet, an
//!   independent law-of-cosines IK, the workspace rule, trunk geometry,
//!   workspace regions and leg symmetry.
//! - `branch`: the `Auto` branch rule.

mod branch;
mod common;
mod errors;
mod leg;
mod paper;
