//! One module per command: each holds its arguments (a clap `Args`
//! struct), runs the library work and shapes the answer (terminal text and
//! JSON). No command module imports from another; what several share is in
//! [`common`].

pub mod check;
pub mod common;
pub mod export;
pub mod fastest;
pub mod fk;
pub mod ik;
pub mod init;
pub mod optimize;
pub mod plot;
pub mod report;
pub mod simulate;
pub mod sweep;
