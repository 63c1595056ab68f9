//! What several commands share: the output format, the run flags, the
//! mode overrides, loading a config, and the start pose's kinematics.

use crate::AppError;
use std::path::PathBuf;
use tripod_config::RobotConfig;
use tripod_dynamics::{ReactionRule, TorqueModel};
use tripod_gait::GaitMode;
use tripod_geometry::{LEGS, Named};
use tripod_kinematics::{Branch, JointAngles};

/// How a command prints its answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// Text for a person.
    #[default]
    Text,
    /// One JSON document with a `schema` field (docs/cli.md).
    Json,
}

/// Options shared by the commands that run the motion.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Sample rate, Hz (1 to 100000).
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub rate: f64,
    /// Number of locomotion cycles (1 to 10000).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub cycles: usize,
    /// Overrides of the config's modes.
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Command-line overrides of the config's gait mode, torque model and
/// foot-reaction rule. Each flag's allowed values are its enum's
/// [`Named::ALL`] names.
#[derive(Debug, Clone, clap::Args)]
pub struct Overrides {
    /// Gait mode, overriding the config's gait.mode.
    #[arg(long, value_parser = named::<GaitMode>())]
    pub mode: Option<GaitMode>,
    /// Torque model, overriding the config's dynamics.model.
    #[arg(long, value_parser = named::<TorqueModel>())]
    pub model: Option<TorqueModel>,
    /// Foot-reaction rule, overriding the config's dynamics.foot_reactions.
    #[arg(long, value_parser = named::<ReactionRule>())]
    pub reactions: Option<ReactionRule>,
}

/// The clap parser of a [`Named`] enum: its names are the possible values
/// (shown in `--help` and in the error for any other word).
fn named<T: Named + Send + Sync>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(T::names())
        .try_map(|s: String| tripod_geometry::names::parse::<T>(&s))
}

impl Overrides {
    /// Applies the overrides to `cfg`.
    pub(crate) fn apply(&self, cfg: &mut RobotConfig) {
        if let Some(m) = self.mode {
            cfg.gait.mode = m;
        }
        if let Some(m) = self.model {
            cfg.dynamics.model = m;
        }
        if let Some(r) = self.reactions {
            cfg.dynamics.reactions = r;
        }
    }
}

/// The config at `path`, or the embedded paper robot.
pub(crate) fn load(path: Option<PathBuf>) -> Result<RobotConfig, AppError> {
    Ok(tripod_config::load_or_default(path.as_deref())?)
}

/// A leg number from the command line (1-based) as an index.
pub(crate) fn leg_index(leg: usize) -> Result<usize, AppError> {
    if (1..=LEGS).contains(&leg) {
        Ok(leg - 1)
    } else {
        let allowed: Vec<String> = (1..=LEGS).map(|l| l.to_string()).collect();
        Err(AppError::Study(tripod_study::Error::Argument {
            arg: "--leg",
            message: format!("leg {leg} does not exist (allowed: {})", allowed.join(", ")),
        }))
    }
}

/// Two finite numbers from the command line.
pub(crate) fn pair(
    arg: &'static str,
    v: &[f64],
    limit: f64,
    unit: &str,
) -> Result<[f64; 2], AppError> {
    match v {
        [a, b] if a.is_finite() && b.is_finite() => {
            if let Some(x) = [*a, *b].into_iter().find(|x| x.abs() > limit) {
                return Err(AppError::Study(tripod_study::Error::Argument {
                    arg,
                    message: format!(
                        "{} {unit} is out of range (allowed: -{} to {} {unit})",
                        crate::output::num(x),
                        crate::output::num(limit),
                        crate::output::num(limit)
                    ),
                }));
            }
            Ok([*a, *b])
        }
        _ => Err(AppError::Study(tripod_study::Error::Argument {
            arg,
            message: format!("{v:?} is not two finite numbers"),
        })),
    }
}

/// The start pose's joint angles and branches ([`tripod_study::describe::start_pose`]).
pub(crate) fn start_pose(
    cfg: &RobotConfig,
) -> Result<([JointAngles; LEGS], [Branch; LEGS]), AppError> {
    Ok(tripod_study::describe::start_pose(cfg)?)
}

pub(crate) use tripod_study::describe::deg;
