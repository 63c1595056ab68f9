//! `tripod fk`: forward kinematics, of the whole robot at its start pose or
//! of one leg at given joint angles.

use super::common::{Format, deg, leg_index, load, pair, start_pose};
use crate::AppError;
use crate::output::json;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use tripod_config::RobotConfig;
use tripod_config::fmt::Nz;
use tripod_geometry::LEGS;

/// The arguments of `tripod fk`.
#[derive(Debug, clap::Args)]
pub struct FkArgs {
    /// Robot config (TOML); default: the embedded paper robot.
    pub config: Option<PathBuf>,
    /// One leg (1, 2 or 3); with --joints.
    #[arg(long, requires = "joints")]
    pub leg: Option<usize>,
    /// Joint angles theta2,theta3 in degrees, e.g. --joints 30,-60.
    #[arg(
        long,
        value_name = "THETA2,THETA3",
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "leg"
    )]
    pub joints: Option<Vec<f64>>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// `tripod fk --format json` (schema `tripod.fk.v1`, docs/cli.md).
#[derive(Debug, Serialize)]
pub struct FkJson<'a> {
    /// `"tripod.fk.v1"`.
    pub schema: &'static str,
    /// The config's name.
    pub robot: &'a str,
    /// The config's source.
    pub source: &'a str,
    /// `"world"` (the start pose) or `"body"` (one leg, `--leg`).
    pub frame: &'static str,
    /// The CG in the world frame, m (start pose; null for one leg).
    pub cg_m: Option<[f64; 3]>,
    /// One entry per leg.
    pub legs: Vec<FkLegJson>,
}

/// One leg of `tripod.fk.v1`.
#[derive(Debug, Serialize)]
pub struct FkLegJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// The IK branch of the start pose (null for one leg at given angles).
    pub branch: Option<&'static str>,
    /// `[theta2, theta3]`, deg.
    pub q_deg: [f64; 2],
    /// The hip: `[x, y, z]` in the world frame, `[x, y]` in the body frame, m.
    pub hip_m: Vec<f64>,
    /// The knee: `[x, y, z]` in the world frame, `[x, y]` in the body frame, m.
    pub knee_m: Vec<f64>,
    /// The foot `[x, y, z]`, m (eq. 1 in the body frame).
    pub foot_m: [f64; 3],
    /// Whether the pose passes the workspace rule.
    pub feasible: bool,
    /// Why it does not (null when feasible).
    pub reason: Option<String>,
}

/// Runs `tripod fk`.
pub(crate) fn run(args: FkArgs) -> Result<String, AppError> {
    let cfg = load(args.config)?;
    let doc = match (args.leg, args.joints.as_deref()) {
        (Some(leg), Some(j)) => one_leg(&cfg, leg, j)?,
        _ => start(&cfg)?,
    };
    match args.format {
        Format::Json => json(&doc),
        Format::Text => Ok(render(&doc, &cfg)),
    }
}

fn one_leg<'a>(cfg: &'a RobotConfig, leg: usize, j: &[f64]) -> Result<FkJson<'a>, AppError> {
    let i = leg_index(leg)?;
    let [a, b] = pair("--joints", j, 1e5, "deg")?;
    let q = [a.to_radians(), b.to_radians()];
    let l = &cfg.robot.legs()[i];
    let f = l.foot3(q);
    let k = l.knee(q);
    let h = l.hip();
    let check = cfg.robot.check_pose(i, q);
    Ok(FkJson {
        schema: "tripod.fk.v1",
        robot: &cfg.name,
        source: &cfg.source,
        frame: "body",
        cg_m: None,
        legs: vec![FkLegJson {
            leg,
            branch: None,
            q_deg: [a, b],
            hip_m: vec![h.x, h.y],
            knee_m: vec![k.x, k.y],
            foot_m: [f.x, f.y, f.z],
            feasible: check.is_ok(),
            reason: check.err().map(|e| e.to_string()),
        }],
    })
}

fn start(cfg: &RobotConfig) -> Result<FkJson<'_>, AppError> {
    let (q, b) = start_pose(cfg)?;
    let pose = cfg.robot.pose(cfg.start.body, &q);
    let p3 = |p: &tripod_kinematics::Vec3| vec![p.x, p.y, p.z];
    Ok(FkJson {
        schema: "tripod.fk.v1",
        robot: &cfg.name,
        source: &cfg.source,
        frame: "world",
        cg_m: Some([pose.body.x, pose.body.y, pose.body.z]),
        legs: (0..LEGS)
            .map(|i| FkLegJson {
                leg: i + 1,
                branch: Some(b[i].name()),
                q_deg: [q[i][0].to_degrees(), q[i][1].to_degrees()],
                hip_m: p3(&pose.hips[i]),
                knee_m: p3(&pose.knees[i]),
                foot_m: [pose.feet[i].x, pose.feet[i].y, pose.feet[i].z],
                // The config's start pose has been checked on loading.
                feasible: true,
                reason: None,
            })
            .collect(),
    })
}

fn render(doc: &FkJson<'_>, cfg: &RobotConfig) -> String {
    let mut out = String::new();
    let rad = |q: [f64; 2]| [q[0].to_radians(), q[1].to_radians()];
    if doc.frame == "body" {
        let l = &doc.legs[0];
        // The angles as given (degrees), not converted back and forth.
        let _ = writeln!(
            out,
            "leg {} at theta2 = {:9.4} deg, theta3 = {:9.4} deg",
            l.leg,
            Nz(l.q_deg[0]),
            Nz(l.q_deg[1])
        );
        let _ = writeln!(
            out,
            "  knee (body frame):  x = {:.6} m, y = {:.6} m",
            Nz(l.knee_m[0]),
            Nz(l.knee_m[1])
        );
        let _ = writeln!(
            out,
            "  foot (body frame):  x = {:.6} m, y = {:.6} m, z = {:.6} m  (eq. 1)",
            Nz(l.foot_m[0]),
            Nz(l.foot_m[1]),
            Nz(l.foot_m[2])
        );
        match &l.reason {
            None => out.push_str("  pose: feasible\n"),
            Some(e) => {
                let _ = writeln!(out, "  pose: infeasible: {e}");
            }
        }
        return out;
    }
    let cg = doc.cg_m.unwrap_or_default();
    let _ = writeln!(
        out,
        "{} at its start pose (world frame, m):",
        crate::output::escape(&cfg.name)
    );
    let _ = writeln!(
        out,
        "  CG      ({:9.6}, {:9.6}, {:9.6})",
        Nz(cg[0]),
        Nz(cg[1]),
        Nz(cg[2])
    );
    for l in &doc.legs {
        let _ = writeln!(
            out,
            "  leg {} ({} branch): {}",
            l.leg,
            l.branch.unwrap_or("?"),
            deg(rad(l.q_deg))
        );
        for (name, p) in [
            ("hip ", &l.hip_m[..]),
            ("knee", &l.knee_m[..]),
            ("foot", &l.foot_m[..]),
        ] {
            let _ = writeln!(
                out,
                "    {name}  ({:9.6}, {:9.6}, {:9.6})",
                Nz(p[0]),
                Nz(p[1]),
                Nz(p[2])
            );
        }
    }
    out
}
