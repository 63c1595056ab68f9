//! `tripod fk`, `tripod ik` and `tripod check`.

use crate::{AppError, leg_index, pair};
use std::fmt::Write as _;
use tripod_config::RobotConfig;
use tripod_gait::Gait;
use tripod_kinematics::{Branch, BranchChoice, JointAngles, Robot, Vec2};

fn kin_err(cfg: &RobotConfig) -> impl Fn(tripod_kinematics::Error) -> AppError + '_ {
    move |cause| AppError::Kinematics {
        config: cfg.source.clone(),
        cause,
    }
}

/// The start pose's joint angles and branches.
fn start_pose(cfg: &RobotConfig) -> Result<([JointAngles; 3], [Branch; 3]), AppError> {
    let mut q = [[0.0; 2]; 3];
    let mut b = [Branch::Positive; 3];
    for i in 0..3 {
        let rel = cfg.start.feet[i] - cfg.start.body.xy();
        b[i] = cfg
            .robot
            .select_branch(i, rel, cfg.start.branches[i])
            .map_err(kin_err(cfg))?;
        q[i] = cfg.robot.solve(i, rel, b[i]).map_err(kin_err(cfg))?;
    }
    Ok((q, b))
}

fn deg(q: JointAngles) -> String {
    format!(
        "theta2 = {:9.4} deg, theta3 = {:9.4} deg",
        q[0].to_degrees(),
        q[1].to_degrees()
    )
}

pub(crate) fn fk(
    cfg: &RobotConfig,
    leg: Option<usize>,
    joints: Option<&[f64]>,
) -> Result<(), AppError> {
    let mut out = String::new();
    let r = &cfg.robot;
    match (leg, joints) {
        (Some(leg), Some(j)) => {
            let i = leg_index(leg)?;
            let [a, b] = pair("--joints", j)?;
            let q = [a.to_radians(), b.to_radians()];
            let l = &r.legs()[i];
            let f = l.foot3(q);
            let k = l.knee(q);
            let _ = writeln!(out, "leg {leg} at {}", deg(q));
            let _ = writeln!(
                out,
                "  knee (body frame):  x = {:.6} m, y = {:.6} m",
                k.x, k.y
            );
            let _ = writeln!(
                out,
                "  foot (body frame):  x = {:.6} m, y = {:.6} m, z = {:.6} m  (eq. 1)",
                f.x, f.y, f.z
            );
            match r.check_pose(i, q) {
                Ok(()) => out.push_str("  pose: feasible\n"),
                Err(e) => {
                    let _ = writeln!(out, "  pose: infeasible: {e}");
                }
            }
        }
        _ => {
            let (q, b) = start_pose(cfg)?;
            let pose = r.pose(cfg.start.body, &q);
            let _ = writeln!(out, "{} at its start pose (world frame, m):", cfg.name);
            let _ = writeln!(
                out,
                "  CG      ({:9.6}, {:9.6}, {:9.6})",
                pose.body.x, pose.body.y, pose.body.z
            );
            for i in 0..3 {
                let _ = writeln!(out, "  leg {} ({} branch): {}", i + 1, b[i], deg(q[i]));
                for (name, p) in [
                    ("hip ", pose.hips[i]),
                    ("knee", pose.knees[i]),
                    ("foot", pose.feet[i]),
                ] {
                    let _ = writeln!(out, "    {name}  ({:9.6}, {:9.6}, {:9.6})", p.x, p.y, p.z);
                }
            }
        }
    }
    print!("{out}");
    Ok(())
}

fn ik_leg(out: &mut String, r: &Robot, i: usize, rel: Vec2, choice: BranchChoice) {
    let l = &r.legs()[i];
    let (min, max) = l.reach();
    let dist = (rel - l.hip()).norm();
    let _ = writeln!(
        out,
        "leg {} (mount {:.1} deg): foot ({:.6}, {:.6}) m from the CG, {:.6} m from the hip (reach {:.3} to {:.3} m)",
        i + 1,
        l.params().mount.to_degrees(),
        rel.x,
        rel.y,
        dist,
        min,
        max
    );
    match l.ik(rel) {
        Err(e) => {
            let _ = writeln!(out, "  no solution: {e}");
        }
        Ok(sols) => {
            for s in sols {
                let verdict = match r.check_pose(i, s.q) {
                    Ok(()) => format!("feasible, clearance {:.4} m", r.clearance_of(i, s.q)),
                    Err(e) => format!("infeasible: {e}"),
                };
                let _ = writeln!(out, "  {:8} {}  {}", s.branch.name(), deg(s.q), verdict);
            }
            match r.select_branch(i, rel, choice) {
                Ok(b) => {
                    let how = if choice == BranchChoice::Auto {
                        "auto picks"
                    } else {
                        "config fixes"
                    };
                    let _ = writeln!(out, "  {how}: {b}");
                }
                Err(e) => {
                    let _ = writeln!(out, "  no usable branch: {e}");
                }
            }
        }
    }
}

pub(crate) fn ik(
    cfg: &RobotConfig,
    leg: Option<usize>,
    foot: Option<&[f64]>,
) -> Result<(), AppError> {
    let mut out = String::new();
    match (leg, foot) {
        (Some(leg), Some(f)) => {
            let i = leg_index(leg)?;
            let [x, y] = pair("--foot", f)?;
            ik_leg(
                &mut out,
                &cfg.robot,
                i,
                Vec2::new(x, y),
                cfg.start.branches[i],
            );
        }
        _ => {
            let _ = writeln!(
                out,
                "{}: IK of the start feet (angles in degrees)",
                cfg.name
            );
            for i in 0..3 {
                let rel = cfg.start.feet[i] - cfg.start.body.xy();
                ik_leg(&mut out, &cfg.robot, i, rel, cfg.start.branches[i]);
            }
        }
    }
    print!("{out}");
    Ok(())
}

pub(crate) fn check(cfg: &RobotConfig) -> Result<(), AppError> {
    let mut out = String::new();
    let r = &cfg.robot;
    let l = r.legs()[0].params();
    let _ = writeln!(out, "{} ({})", cfg.name, cfg.source);
    let _ = writeln!(
        out,
        "  trunk: side a = {} m, height h = {} m, hip offset a/(2 sqrt 3) = {:.6} m, mass {} kg",
        cfg.trunk_side, l.height, l.hip_offset, cfg.dynamics.trunk.mass
    );
    for (j, (len, inertia)) in [
        (l.l1, cfg.dynamics.links[0][0]),
        (l.l2, cfg.dynamics.links[0][1]),
    ]
    .iter()
    .enumerate()
    {
        let lim = l.limits[j];
        let _ = writeln!(
            out,
            "  link {}: L = {} m, m = {} kg, com = ({}, {}) m, I = {:.4e} kg m^2, joint limits [{}, {}] deg",
            j + 1,
            len,
            inertia.mass,
            inertia.com.x,
            inertia.com.y,
            inertia.inertia,
            lim.min.to_degrees(),
            lim.max.to_degrees()
        );
    }
    let (q, b) = start_pose(cfg)?;
    for i in 0..3 {
        let p = r.legs()[i].params();
        let f = cfg.start.feet[i];
        let _ = writeln!(
            out,
            "  leg {}: mount {:.1} deg, start foot ({}, {}) m, {} branch, {}",
            i + 1,
            p.mount.to_degrees(),
            f.x,
            f.y,
            b[i],
            deg(q[i])
        );
    }
    let g = &cfg.gait;
    let _ = writeln!(
        out,
        "  gait: {}, stroke {} m, cycle {} s (stages of {} s), swing order {:?}, K = {}, direction ({}, {})",
        g.mode.name(),
        g.stroke,
        g.cycle_time,
        g.cycle_time / 3.0,
        g.swing_order.map(|i| i + 1),
        g.blend_k,
        g.direction.x,
        g.direction.y
    );
    let d = &cfg.dynamics;
    let _ = writeln!(
        out,
        "  dynamics: {:?} model, {:?} foot reactions, gravity ({}, {}) m/s^2",
        d.model, d.reactions, d.gravity.x, d.gravity.y
    );
    let _ = writeln!(
        out,
        "  workspace: clearance {} m, singularity margin {:.1} deg",
        r.workspace().clearance,
        r.workspace().singularity_margin.to_degrees()
    );
    let gait = Gait::new(r, g, &cfg.start, 1).map_err(|cause| AppError::Gait {
        config: cfg.source.clone(),
        cause,
    })?;
    let n = gait.check(1e-3).map_err(|cause| AppError::Gait {
        config: cfg.source.clone(),
        cause,
    })?;
    let _ = writeln!(
        out,
        "  gait check: {n} poses over one cycle at 1 kHz, all feasible"
    );
    print!("{out}");
    Ok(())
}
