//! `tripod ik`: inverse kinematics, both branches and their feasibility,
//! for the start feet or one given foot.

use super::common::{Format, deg, leg_index, load, pair};
use crate::AppError;
use crate::output::json;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use tripod_geometry::LEGS;
use tripod_kinematics::{BranchChoice, Robot, Vec2};

/// The arguments of `tripod ik`.
#[derive(Debug, clap::Args)]
pub struct IkArgs {
    /// Robot config (TOML); default: the embedded paper robot.
    pub config: Option<PathBuf>,
    /// One leg (1, 2 or 3); with --foot.
    #[arg(long, requires = "foot")]
    pub leg: Option<usize>,
    /// Foot position x,y in metres relative to the CG (body frame), e.g. --foot 0.09,-0.05.
    #[arg(
        long,
        value_name = "X,Y",
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "leg"
    )]
    pub foot: Option<Vec<f64>>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// One solution of `tripod.ik.v1`.
#[derive(Debug, Serialize)]
pub struct IkSolutionJson {
    /// `"positive"` (theta3 >= 0) or `"negative"`.
    pub branch: &'static str,
    /// `[theta2, theta3]`, deg.
    pub q_deg: [f64; 2],
    /// Whether the pose passes the workspace rule.
    pub feasible: bool,
    /// Clearance of the knee and foot from the trunk side and sector edges, m (feasible poses).
    pub clearance_m: Option<f64>,
    /// Why the pose is infeasible (infeasible poses).
    pub reason: Option<String>,
}

/// One leg of `tripod.ik.v1`.
#[derive(Debug, Serialize)]
pub struct IkLegJson {
    /// Leg, 1-based.
    pub leg: usize,
    /// Mounting angle theta1, deg.
    pub mount_deg: f64,
    /// The foot relative to the CG (body frame), m.
    pub foot_m: [f64; 2],
    /// Distance from the hip to the foot, m.
    pub hip_distance_m: f64,
    /// The reach annulus `[|L1 - L2|, L1 + L2]` around the hip, m.
    pub reach_m: [f64; 2],
    /// Why there is no solution (out of reach); then `solutions` is empty.
    pub error: Option<String>,
    /// Both branches.
    pub solutions: Vec<IkSolutionJson>,
    /// The config's branch choice: `"auto"`, `"positive"` or `"negative"`.
    pub branch_choice: &'static str,
    /// The branch the choice gives, if any.
    pub selected: Option<&'static str>,
    /// Why no branch is usable, when `selected` is null and `error` too.
    pub selection_error: Option<String>,
}

/// `tripod ik --format json` (schema `tripod.ik.v1`, docs/cli.md).
#[derive(Debug, Serialize)]
pub struct IkJson<'a> {
    /// `"tripod.ik.v1"`.
    pub schema: &'static str,
    /// The config's name.
    pub robot: &'a str,
    /// The config's source.
    pub source: &'a str,
    /// One entry per leg asked about (three for the start feet).
    pub legs: Vec<IkLegJson>,
}

fn ik_leg(r: &Robot, i: usize, rel: Vec2, choice: BranchChoice) -> IkLegJson {
    let l = &r.legs()[i];
    let (min, max) = l.reach();
    let mut leg = IkLegJson {
        leg: i + 1,
        mount_deg: l.params().mount.to_degrees(),
        foot_m: [rel.x, rel.y],
        hip_distance_m: (rel - l.hip()).norm(),
        reach_m: [min, max],
        error: None,
        solutions: Vec::new(),
        branch_choice: match choice {
            BranchChoice::Auto => "auto",
            BranchChoice::Fixed(b) => b.name(),
        },
        selected: None,
        selection_error: None,
    };
    match l.ik(rel) {
        Err(e) => leg.error = Some(e.to_string()),
        Ok(sols) => {
            for s in sols {
                let (feasible, clearance_m, reason) = match r.check_pose(i, s.q) {
                    Ok(()) => (true, Some(r.clearance_of(i, s.q)), None),
                    Err(e) => (false, None, Some(e.to_string())),
                };
                leg.solutions.push(IkSolutionJson {
                    branch: s.branch.name(),
                    q_deg: [s.q[0].to_degrees(), s.q[1].to_degrees()],
                    feasible,
                    clearance_m,
                    reason,
                });
            }
            match r.select_branch(i, rel, choice) {
                Ok(b) => leg.selected = Some(b.name()),
                Err(e) => leg.selection_error = Some(e.to_string()),
            }
        }
    }
    leg
}

fn render_ik_leg(out: &mut String, leg: &IkLegJson) {
    let _ = writeln!(
        out,
        "leg {} (mount {:.1} deg): foot ({:.6}, {:.6}) m from the CG, {:.6} m from the hip (reach {:.3} to {:.3} m)",
        leg.leg,
        leg.mount_deg,
        leg.foot_m[0],
        leg.foot_m[1],
        leg.hip_distance_m,
        leg.reach_m[0],
        leg.reach_m[1]
    );
    if let Some(e) = &leg.error {
        let _ = writeln!(out, "  no solution: {e}");
        return;
    }
    for s in &leg.solutions {
        let verdict = match (s.clearance_m, &s.reason) {
            (Some(c), _) => format!("feasible, clearance {c:.4} m"),
            (None, Some(e)) => format!("infeasible: {e}"),
            (None, None) => "infeasible".to_string(),
        };
        let q = [s.q_deg[0].to_radians(), s.q_deg[1].to_radians()];
        let _ = writeln!(out, "  {:8} {}  {}", s.branch, deg(q), verdict);
    }
    match (leg.selected, &leg.selection_error) {
        (Some(b), _) => {
            let how = if leg.branch_choice == "auto" {
                "auto picks"
            } else {
                "config fixes"
            };
            let _ = writeln!(out, "  {how}: {b}");
        }
        (None, Some(e)) => {
            let _ = writeln!(out, "  no usable branch: {e}");
        }
        (None, None) => {}
    }
}

/// Runs `tripod ik`.
pub(crate) fn run(args: IkArgs) -> Result<String, AppError> {
    let cfg = &load(args.config)?;
    let format = args.format;
    let legs = match (args.leg, args.foot.as_deref()) {
        (Some(leg), Some(f)) => {
            let i = leg_index(leg)?;
            let [x, y] = pair("--foot", f, 1e3, "m")?;
            vec![ik_leg(
                &cfg.robot,
                i,
                Vec2::new(x, y),
                cfg.start.branches[i],
            )]
        }
        _ => (0..LEGS)
            .map(|i| {
                let rel = cfg.start.feet[i] - cfg.start.body.xy();
                ik_leg(&cfg.robot, i, rel, cfg.start.branches[i])
            })
            .collect(),
    };
    if format == Format::Json {
        return json(&IkJson {
            schema: "tripod.ik.v1",
            robot: &cfg.name,
            source: &cfg.source,
            legs,
        });
    }
    let mut out = String::new();
    if legs.len() == 3 {
        let _ = writeln!(
            out,
            "{}: IK of the start feet (angles in degrees)",
            crate::output::escape(&cfg.name)
        );
    }
    for l in &legs {
        render_ik_leg(&mut out, l);
    }
    Ok(out)
}
