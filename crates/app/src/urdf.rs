//! `tripod export urdf`: the robot as URDF, for Pinocchio, ROS and other
//! rigid-body tools (docs/urdf.md).
//!
//! # Frames
//! The root link `trunk` is the body frame `{B}` (the paper's `Sigma_0`): at
//! the CG, x and y in the wall's plane, z out of the wall. Each leg `i` is
//! Table 1 row by row (Craig's modified D-H, every twist zero):
//!
//! | Table 1 row | URDF | origin (parent frame) |
//! |---|---|---|
//! | CG: `theta1` | fixed joint `leg<i>_mount_fixed`, link `leg<i>_mount` (`Sigma_1`) | `rpy = (0, 0, theta1)` |
//! | 1: `a/(2 sqrt 3)`, `theta2` | revolute `leg<i>_hip` (axis z), link `leg<i>_link1` (`Sigma_2`) | `xyz = (a/(2 sqrt 3), 0, 0)` |
//! | 2: `L1`, `theta3` | revolute `leg<i>_knee` (axis z), link `leg<i>_link2` (`Sigma_3`) | `xyz = (L1, 0, 0)` |
//! | tip: `L2`, `d = -h` | fixed joint `leg<i>_foot_fixed`, link `leg<i>_foot` | `xyz = (L2, 0, -h)` |
//!
//! A modified D-H row `RotX(alpha) TransX(a) RotZ(theta) TransZ(d)` with
//! `alpha = 0` is a URDF joint origin `xyz = (a, 0, d)` followed by the
//! joint's rotation about z: so joint positions are tripod's
//! `q = [theta2, theta3]` as they are, rad.

use crate::AppError;
use crate::output::{num, write_atomic};
use std::fmt::Write as _;
use std::path::Path;
use tripod_config::RobotConfig;
use tripod_geometry::Real;

/// Default effort limit of every joint, N m: the stall torque of a 9 g
/// micro servo (1.8 kg cm = 0.18 N m at 4.8 V), the kind the trunk's mass
/// budget assumes (configs/hazra-hui.toml).
pub const DEFAULT_EFFORT: Real = 0.18;

/// Default velocity limit of every joint, rad/s: the same servo's no-load
/// speed, 0.1 s per 60 deg = 10.5 rad/s.
pub const DEFAULT_VELOCITY: Real = 10.5;

/// Ratio of a link's inertia about its own axis (x) to that normal to the
/// wall (z): a slender rod whose radius is about 4 % of its length
/// (`6 r^2 / L^2 = 0.01`). Its inertia about y equals that about z.
const ROD_AXIAL_RATIO: Real = 0.01;

fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Text safe inside an XML comment (no `--`, no trailing `-`).
fn comment_safe(s: &str) -> String {
    let mut out = xml_escape(s);
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    out.push(' ');
    out
}

fn inertial(out: &mut String, mass: Real, com: [Real; 3], ixx: Real, iyy: Real, izz: Real) {
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(
        out,
        "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
        num(com[0]),
        num(com[1]),
        num(com[2])
    );
    let _ = writeln!(out, "      <mass value=\"{}\"/>", num(mass));
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>",
        num(ixx),
        num(iyy),
        num(izz)
    );
    let _ = writeln!(out, "    </inertial>");
}

fn fixed(out: &mut String, name: &str, parent: &str, child: &str, xyz: [Real; 3], yaw: Real) {
    let _ = writeln!(out, "  <joint name=\"{name}\" type=\"fixed\">");
    let _ = writeln!(out, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(out, "    <child link=\"{child}\"/>");
    let _ = writeln!(
        out,
        "    <origin xyz=\"{} {} {}\" rpy=\"0 0 {}\"/>",
        num(xyz[0]),
        num(xyz[1]),
        num(xyz[2]),
        num(yaw)
    );
    let _ = writeln!(out, "  </joint>");
}

struct Revolute<'a> {
    name: &'a str,
    parent: &'a str,
    child: &'a str,
    x: Real,
    lower: Real,
    upper: Real,
    effort: Real,
    velocity: Real,
}

fn revolute(out: &mut String, j: &Revolute<'_>) {
    let _ = writeln!(out, "  <joint name=\"{}\" type=\"revolute\">", j.name);
    let _ = writeln!(out, "    <parent link=\"{}\"/>", j.parent);
    let _ = writeln!(out, "    <child link=\"{}\"/>", j.child);
    let _ = writeln!(out, "    <origin xyz=\"{} 0 0\" rpy=\"0 0 0\"/>", num(j.x));
    let _ = writeln!(out, "    <axis xyz=\"0 0 1\"/>");
    let _ = writeln!(
        out,
        "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
        num(j.lower),
        num(j.upper),
        num(j.effort),
        num(j.velocity)
    );
    let _ = writeln!(out, "  </joint>");
}

/// The robot of `cfg` as a URDF document, every joint limited to `effort`
/// (N m) and `velocity` (rad/s).
///
/// Masses, centres of mass and inertias are those of the `rigid-body` model
/// (`cfg.dynamics`), whatever `dynamics.model` says. The planar model gives
/// only the inertias normal to the wall (`izz`); the others are chosen:
/// the trunk as a thin plate (`ixx = iyy = izz / 2`), each link as a slender
/// rod along x (`iyy = izz`, `ixx = izz / 100`). They never enter tripod's
/// motion, in which every axis stays normal to the wall.
pub fn urdf(cfg: &RobotConfig, effort: Real, velocity: Real) -> String {
    let mut out = String::new();
    let legs = cfg.robot.legs();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- Written by tripod export urdf from {}-->",
        comment_safe(&cfg.source)
    );
    let _ = writeln!(
        out,
        "<!-- Units: m, kg, rad, N m, rad/s. Frames: trunk = the body frame at the CG, x and y in the\n     wall, z out of it; each leg follows Table 1 (modified D-H) row by row, docs/urdf.md.\n     Joint positions are tripod's q = [theta2, theta3]. Effort and velocity limits are not\n     in the config: {} N m and {} rad/s (a 9 g micro servo unless given).\n     Inertias about x and y are chosen (trunk: thin plate; links: slender rods along x). -->",
        num(effort),
        num(velocity)
    );
    let _ = writeln!(out, "<robot name=\"{}\">", xml_escape(&cfg.name));
    let trunk = cfg.dynamics.trunk;
    let _ = writeln!(out, "  <link name=\"trunk\">");
    inertial(
        &mut out,
        trunk.mass,
        [0.0; 3],
        trunk.inertia / 2.0,
        trunk.inertia / 2.0,
        trunk.inertia,
    );
    let _ = writeln!(out, "  </link>");
    for (i, leg) in legs.iter().enumerate() {
        let n = i + 1;
        let p = leg.params();
        let mount = format!("leg{n}_mount");
        let link1 = format!("leg{n}_link1");
        let link2 = format!("leg{n}_link2");
        let foot = format!("leg{n}_foot");
        let _ = writeln!(
            out,
            "  <!-- leg {n}: mount theta1 = {:.4} deg -->",
            p.mount.to_degrees()
        );
        let _ = writeln!(out, "  <link name=\"{mount}\"/>");
        fixed(
            &mut out,
            &format!("leg{n}_mount_fixed"),
            "trunk",
            &mount,
            [0.0; 3],
            p.mount,
        );
        for (j, (name, parent, child, x)) in [
            ("hip", &mount, &link1, p.hip_offset),
            ("knee", &link1, &link2, p.l1),
        ]
        .into_iter()
        .enumerate()
        {
            let m = cfg.dynamics.links[i][j];
            let _ = writeln!(out, "  <link name=\"{child}\">");
            inertial(
                &mut out,
                m.mass,
                [m.com.x, m.com.y, 0.0],
                m.inertia * ROD_AXIAL_RATIO,
                m.inertia,
                m.inertia,
            );
            let _ = writeln!(out, "  </link>");
            revolute(
                &mut out,
                &Revolute {
                    name: &format!("leg{n}_{name}"),
                    parent,
                    child,
                    x,
                    lower: p.limits[j].min,
                    upper: p.limits[j].max,
                    effort,
                    velocity,
                },
            );
        }
        let _ = writeln!(out, "  <link name=\"{foot}\"/>");
        fixed(
            &mut out,
            &format!("leg{n}_foot_fixed"),
            &link2,
            &foot,
            [p.l2, 0.0, -p.height],
            0.0,
        );
    }
    let _ = writeln!(out, "</robot>");
    out
}

/// `tripod export urdf`: checks the limits, then writes to `out` (atomically)
/// and returns a line saying so, or returns the document for stdout.
pub(crate) fn export(
    cfg: &RobotConfig,
    out: Option<&Path>,
    effort: Real,
    velocity: Real,
) -> Result<String, AppError> {
    for (arg, v, unit) in [
        ("--effort", effort, "N m"),
        ("--velocity", velocity, "rad/s"),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(AppError::Argument {
                arg,
                message: format!("{v} {unit} is out of range (allowed: > 0, finite)"),
            });
        }
    }
    let text = urdf(cfg, effort, velocity);
    match out {
        Some(path) => {
            write_atomic(path, text.as_bytes()).map(|()| format!("wrote {}\n", path.display()))
        }
        None => Ok(text),
    }
}
