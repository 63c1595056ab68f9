//! Tests of tripod-motor: a motor whose envelope is known by hand, the
//! accumulators, property tests of the margin, and the fastest-cycle search
//! (synthetic; the paper's robot with the SG90 is tripod-study's
//! `tests/it/motor_paper.rs`).

mod alloc;
mod envelope;
mod fastest;
mod load;
