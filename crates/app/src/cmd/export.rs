//! `tripod export`: the robot in other tools' formats (the documents come
//! from `tripod-export`; this module parses the flags and writes the file).

use super::common::{RunArgs, load};
use crate::{AppError, DEFAULT_EFFORT, DEFAULT_VELOCITY, output};
use std::path::PathBuf;
use tripod_geometry::LEGS;

/// The formats `tripod export` writes.
#[derive(Debug, clap::Subcommand)]
pub enum Export {
    /// The robot as URDF (trunk, three legs of two revolute joints, the
    /// rigid-body model's masses and inertias, joint limits; docs/urdf.md).
    Urdf {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// The file to write (atomically); default: stdout.
        #[arg(short = 'o', long = "out")]
        out: Option<PathBuf>,
        /// Every joint's effort limit, N m (URDF requires one; default: a
        /// 9 g micro servo's stall torque).
        #[arg(long, default_value_t = DEFAULT_EFFORT, allow_negative_numbers = true)]
        effort: f64,
        /// Every joint's velocity limit, rad/s (URDF requires one; default:
        /// a 9 g micro servo's 0.1 s per 60 deg).
        #[arg(long, default_value_t = DEFAULT_VELOCITY, allow_negative_numbers = true)]
        velocity: f64,
        /// Add a root link `world` and a floating joint to the trunk.
        #[arg(long)]
        floating_base: bool,
    },
    /// The robot on its wall as an MJCF model for MuJoCo (free trunk, hinge
    /// joints, feet with adhesion, torque motors, the start keyframe;
    /// docs/mujoco.md).
    Mjcf {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// The file to write (atomically); default: stdout.
        #[arg(short = 'o', long = "out")]
        out: Option<PathBuf>,
        /// Every foot's holding force, N (default: the foot's contact model's,
        /// else twice the robot's weight).
        #[arg(long, allow_negative_numbers = true)]
        holding_force: Option<f64>,
        /// Every joint motor's torque limit, N m.
        #[arg(long, default_value_t = DEFAULT_EFFORT, allow_negative_numbers = true)]
        effort: f64,
    },
    /// The simulated motion as a control sequence (CSV): per sample, the
    /// joint angles, speeds and accelerations, feed-forward torques, foot
    /// forces and which feet adhere (docs/mujoco.md).
    Controls {
        /// Robot config (TOML); default: the embedded paper robot.
        config: Option<PathBuf>,
        /// The file to write (atomically); default: stdout.
        #[arg(short = 'o', long = "out")]
        out: Option<PathBuf>,
        /// How to run.
        #[command(flatten)]
        run: RunArgs,
    },
}

/// Runs `tripod export`.
pub(crate) fn run(what: Export) -> Result<String, AppError> {
    let (text, out, source) = match what {
        Export::Urdf {
            config,
            out,
            effort,
            velocity,
            floating_base,
        } => {
            let cfg = load(config)?;
            let opts = tripod_export::UrdfOptions {
                effort,
                velocity,
                floating_base,
            };
            (tripod_export::urdf(&cfg, &opts), out, cfg.source)
        }
        Export::Mjcf {
            config,
            out,
            holding_force,
            effort,
        } => {
            let cfg = load(config)?;
            let mut opts = tripod_export::MjcfOptions::new(&cfg);
            opts.effort = effort;
            if let Some(f) = holding_force {
                opts.holding_force = [f; LEGS];
            }
            (tripod_export::mjcf(&cfg, &opts), out, cfg.source)
        }
        Export::Controls { config, out, run } => {
            let mut cfg = load(config)?;
            run.overrides.apply(&mut cfg);
            let opts = tripod_export::ControlsOptions {
                rate: run.rate,
                cycles: run.cycles,
            };
            (tripod_export::controls(&cfg, &opts), out, cfg.source)
        }
    };
    let text = text.map_err(|e| match e {
        tripod_export::Error::Option {
            name,
            value,
            allowed,
        } => AppError::Study(tripod_study::Error::Argument {
            arg: match name {
                "effort" => "--effort",
                "velocity" => "--velocity",
                "holding_force" => "--holding-force",
                "cycles" => "--cycles",
                _ => "--rate",
            },
            message: format!(
                "{} is out of range (allowed: {allowed})",
                output::num(value)
            ),
        }),
        tripod_export::Error::Sim(cause) => AppError::Study(tripod_study::Error::Sim {
            config: source.clone(),
            cause,
        }),
        tripod_export::Error::Gait(cause) => AppError::Study(tripod_study::Error::Gait {
            config: source.clone(),
            cause,
        }),
        e => AppError::Study(tripod_study::Error::Argument {
            arg: "--rate",
            message: e.to_string(),
        }),
    })?;
    match out {
        Some(path) => output::write_atomic(&path, text.as_bytes())
            .map(|()| format!("wrote {}\n", path.display())),
        None => Ok(text),
    }
}
