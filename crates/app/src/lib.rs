//! The `tripod` command-line tool, as a library: [`run`] takes the
//! arguments and does the work, so that tests call it in-process.
//!
//! Crates used here and why (a well-kept library beats hand-written code):
//! - `clap` parses arguments, writes `--help` and rejects bad flags with a
//!   usage message;
//! - `csv` writes the time series with correct quoting, so that pandas and
//!   spreadsheets read it as-is;
//! - `serde_json` writes the `--format json` outputs.

mod error;
mod kin;
mod output;
mod report;
mod simulate;

pub use error::{AppError, exit};
pub use simulate::{SimOptions, Summary, simulate};

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::path::PathBuf;
use tripod_config::RobotConfig;

/// Kinematics, gait and joint torques of a three-legged climbing robot.
///
/// Every command takes an optional robot config (TOML); without one it uses
/// the paper's robot (Hazra & Hui, Section 5), compiled in.
#[derive(Debug, Parser)]
#[command(name = "tripod", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Forward kinematics: the whole robot at its start pose, or one leg at given joint angles.
    Fk {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// One leg (1, 2 or 3); with --joints.
        #[arg(long, requires = "joints")]
        leg: Option<usize>,
        /// Joint angles theta2,theta3 in degrees, e.g. --joints=30,-60.
        #[arg(
            long,
            value_delimiter = ',',
            allow_negative_numbers = true,
            requires = "leg"
        )]
        joints: Option<Vec<f64>>,
    },
    /// Inverse kinematics: both branches and their feasibility, for the start feet or one given foot.
    Ik {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// One leg (1, 2 or 3); with --foot.
        #[arg(long, requires = "foot")]
        leg: Option<usize>,
        /// Foot position x,y in metres relative to the CG (body frame), e.g. --foot=0.09,0.05.
        #[arg(
            long,
            value_delimiter = ',',
            allow_negative_numbers = true,
            requires = "leg"
        )]
        foot: Option<Vec<f64>>,
    },
    /// Validate a config, print what it describes, and check the whole gait.
    Check {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
    },
    /// Simulate the climbing gait and write the time series (CSV) and a summary.
    Simulate {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// How to run.
        #[command(flatten)]
        run: RunArgs,
    },
    /// Torque statistics per leg and joint (min, max, RMS of every component,
    /// peak power, energy), beside the paper's reported ranges. Writes nothing.
    Report {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// How to run.
        #[command(flatten)]
        run: RunArgs,
    },
}

/// Options shared by the commands that run the motion.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Sample rate, Hz (1 to 100000).
    #[arg(long, default_value_t = 1000.0)]
    pub rate: f64,
    /// Number of locomotion cycles (1 to 10000).
    #[arg(long, default_value_t = 1)]
    pub cycles: usize,
    /// Gait mode, overriding the config's gait.mode.
    #[arg(long, value_parser = ["paper", "fixed-feet"])]
    pub mode: Option<String>,
    /// Torque model, overriding the config's dynamics.model.
    #[arg(long, value_parser = ["paper", "rigid-body"])]
    pub model: Option<String>,
    /// Foot-reaction rule, overriding the config's dynamics.foot_reactions.
    #[arg(long, value_parser = ["min-norm", "min-torque", "none"])]
    pub reactions: Option<String>,
}

impl RunArgs {
    /// Applies the overrides to `cfg`.
    fn apply(&self, cfg: &mut RobotConfig) {
        use tripod_dynamics::{FootReactions, Model};
        use tripod_gait::GaitMode;
        if let Some(m) = &self.mode {
            cfg.gait.mode = if m == "paper" { GaitMode::Paper } else { GaitMode::FixedFeet };
        }
        if let Some(m) = &self.model {
            cfg.dynamics.model = if m == "paper" { Model::Paper } else { Model::RigidBody };
        }
        if let Some(r) = &self.reactions {
            cfg.dynamics.reactions = match r.as_str() {
                "min-torque" => FootReactions::MinTorque,
                "none" => FootReactions::None,
                _ => FootReactions::MinNorm,
            };
        }
    }
}

/// Parses `args` (the first is the program name) and runs the command.
///
/// Returns the error to report; `--help` and `--version` print and return
/// `Ok`.
pub fn run<I, T>(args: I) -> Result<(), AppError>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            if e.use_stderr() {
                return Err(AppError::Usage(e.render().to_string()));
            }
            let _ = e.print();
            return Ok(());
        }
    };
    match cli.command {
        Command::Fk {
            config,
            leg,
            joints,
        } => kin::fk(&load(config)?, leg, joints.as_deref()),
        Command::Ik { config, leg, foot } => kin::ik(&load(config)?, leg, foot.as_deref()),
        Command::Check { config } => kin::check(&load(config)?),
        Command::Simulate { config, out, run } => {
            let mut cfg = load(config)?;
            run.apply(&mut cfg);
            let opts = SimOptions { out: Some(out), rate: run.rate, cycles: run.cycles };
            let summary = simulate(&cfg, &opts)?;
            print!("{}", summary.render());
            Ok(())
        }
        Command::Report { config, run } => {
            let mut cfg = load(config)?;
            run.apply(&mut cfg);
            let opts = SimOptions { out: None, rate: run.rate, cycles: run.cycles };
            let summary = simulate(&cfg, &opts)?;
            print!("{}", report::render(&summary));
            Ok(())
        }
    }
}

fn load(path: Option<PathBuf>) -> Result<RobotConfig, AppError> {
    Ok(tripod_config::load_or_default(path.as_deref())?)
}

/// A leg number from the command line (1-based) as an index.
fn leg_index(leg: usize) -> Result<usize, AppError> {
    if (1..=3).contains(&leg) {
        Ok(leg - 1)
    } else {
        Err(AppError::Argument {
            arg: "--leg",
            message: format!("leg {leg} does not exist (allowed: 1, 2, 3)"),
        })
    }
}

/// Two finite numbers from the command line.
fn pair(arg: &'static str, v: &[f64]) -> Result<[f64; 2], AppError> {
    match v {
        [a, b] if a.is_finite() && b.is_finite() => Ok([*a, *b]),
        _ => Err(AppError::Argument {
            arg,
            message: format!("{v:?} is not two finite numbers"),
        }),
    }
}
