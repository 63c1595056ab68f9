//! TOML robot configs for tripod: parse, validate, and the embedded paper robot.
//!
//! A config is read in two steps, after ripgrep's raw-then-validated
//! arguments: the TOML text is parsed into raw structs that reject unknown
//! keys (`deny_unknown_fields`), then every value is checked once and turned
//! into the typed parameters of the domain crates ([`RobotConfig`]). Every
//! error names the file, the line and column, the key, the value and the
//! allowed range; nothing here panics on any input.
//!
//! The keys are documented in `configs/hazra-hui.toml`, the paper's robot,
//! which is compiled in as [`PAPER_ROBOT_TOML`].
//!
//! # Example
//! ```
//! let robot = tripod_config::paper_robot();
//! assert_eq!(robot.gait.cycle_time, 6.0);
//! let err = tripod_config::parse("my.toml", "[trunk]\nsid = 0.1\n").unwrap_err();
//! let msg = err.to_string();
//! assert!(msg.contains("my.toml:2:1") && msg.contains("sid"), "{msg}");
//! ```

mod raw;

use std::path::Path;

pub use tripod_dynamics::DynamicsParams;
pub use tripod_gait::{GaitParams, Start};
pub use tripod_geometry::Real;
pub use tripod_kinematics::Robot;

/// The paper's robot (`configs/hazra-hui.toml`), compiled in.
pub const PAPER_ROBOT_TOML: &str = include_str!("../../../configs/hazra-hui.toml");

/// The name the embedded config goes by in messages.
pub const PAPER_ROBOT_NAME: &str = "<embedded configs/hazra-hui.toml>";

/// A validated robot: everything the paper's model needs.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotConfig {
    /// Where it came from (a path, or [`PAPER_ROBOT_NAME`]).
    pub source: String,
    /// The robot's name.
    pub name: String,
    /// The trunk side `a`, m.
    pub trunk_side: Real,
    /// The legs and the workspace rule.
    pub robot: Robot,
    /// The starting pose and branch choices.
    pub start: Start,
    /// The gait.
    pub gait: GaitParams,
    /// Mass properties, gravity, the torque model and foot-reaction rule.
    pub dynamics: DynamicsParams,
}

/// A config error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be read.
    #[error("{file}: cannot read the config")]
    Io {
        /// The file.
        file: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown or misspelt key, lacks a key, or
    /// holds a value of the wrong type.
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the TOML parser said.
        message: String,
    },
    /// A value is out of its allowed range.
    #[error("{file}:{line}:{column}: {key} = {value} is out of range (allowed: {allowed})")]
    Value {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The key, as a dotted path (`link1.length`, `legs[2].foot`).
        key: String,
        /// The value, as written.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// The values are each fine but do not make a feasible robot (a foot out
    /// of reach at the start, a pose past a joint limit, legs overlapping).
    #[error("{file}:{line}:{column}: {key}: {cause}")]
    Infeasible {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The key the problem is traced to.
        key: String,
        /// What the kinematics said.
        cause: tripod_kinematics::Error,
    },
}

/// Reads and validates the config at `path`.
pub fn load(path: &Path) -> Result<RobotConfig, Error> {
    let file = path.display().to_string();
    let text = std::fs::read(path).map_err(|source| Error::Io {
        file: file.clone(),
        source,
    })?;
    match String::from_utf8(text) {
        Ok(text) => parse(&file, &text),
        Err(e) => {
            let upto = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = upto.iter().filter(|&&b| b == b'\n').count() + 1;
            Err(Error::Parse {
                file,
                line,
                column: 1,
                message: "the file is not UTF-8 text".into(),
            })
        }
    }
}

/// Parses and validates config `text`; `file` names it in messages.
pub fn parse(file: &str, text: &str) -> Result<RobotConfig, Error> {
    raw::parse(file, text)
}

/// The paper's robot, from the embedded config.
pub fn paper_robot() -> RobotConfig {
    // The embedded text is tested to parse (tests/it); a failure here is a
    // build defect, not user input.
    parse(PAPER_ROBOT_NAME, PAPER_ROBOT_TOML).expect("the embedded paper robot is valid")
}

/// Loads `path`, or the embedded paper robot when `path` is `None`.
pub fn load_or_default(path: Option<&Path>) -> Result<RobotConfig, Error> {
    match path {
        Some(p) => load(p),
        None => parse(PAPER_ROBOT_NAME, PAPER_ROBOT_TOML),
    }
}
