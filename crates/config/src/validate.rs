//! The raw structs checked, section by section, into a [`RobotConfig`].
//!
//! Each number is checked against its [`Bound`](crate::bounds::Bound) once,
//! here; each error names the key (with 1-based indices, in the file's units:
//! degrees for a `_deg` key), the value as written and the allowed range.
//! Rules that depend on the robot as a whole (distinct mounts, reach, the
//! workspace) are left to the kinematics' constructors, whose errors are
//! mapped to the key they trace to.

use crate::bounds::{self, Bound};
use crate::fmt::{number, numbers, quoted};
use crate::locate::line_col;
use crate::raw::RawOptimize;
use crate::raw::{
    Arr, RawBranch, RawConfig, RawDynamics, RawGait, RawLeg, RawLink, RawMode, RawModel, RawMotor,
    RawMotors, RawReactions, RawStart, RawTrunk, RawWorkspace, S,
};
use crate::raw::{RawAlong, RawFootholds, RawHeading, RawPath, RawPathKind, RawTurn};
use crate::raw::{RawContact, RawContactModel, RawObjective, RawSurface};
use crate::{Error, MotorSet, NamedMotor, OptimizeSection, RobotConfig};
use std::ops::Range;
use toml::Spanned;
use tripod_dynamics::{DynamicsParams, LinkInertia, ReactionRule, TorqueModel, TrunkInertia};
use tripod_gait::{Along, Footholds, GaitMode, GaitParams, Heading, Path, PathPlan, Side, Start};
use tripod_geometry::{Real, Vec2, Vec3};
use tripod_kinematics::{Branch, BranchChoice, JointLimit, Leg, LegParams, Robot, WorkspaceRule};

/// The file being validated, for messages.
pub(crate) struct Ctx<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

impl Ctx<'_> {
    fn value_err(&self, span: Range<usize>, key: &str, value: String, allowed: String) -> Error {
        let (line, column) = line_col(self.text, span.start);
        Error::Value {
            file: self.file.to_string(),
            line,
            column,
            key: key.to_string(),
            value,
            allowed,
        }
    }

    fn infeasible(&self, span: Range<usize>, key: &str, cause: tripod_kinematics::Error) -> Error {
        let (line, column) = line_col(self.text, span.start);
        Error::Infeasible {
            file: self.file.to_string(),
            line,
            column,
            key: key.to_string(),
            cause,
        }
    }

    /// The number at `key`, if `bound` allows it.
    fn num(&self, v: &S<Real>, key: &str, bound: &Bound) -> Result<Real, Error> {
        let x = *v.get_ref();
        if bound.contains(x) {
            Ok(x)
        } else {
            Err(self.value_err(v.span(), key, number(x), bound.describe()))
        }
    }

    /// The numbers of the array at `key`, each allowed by `bound`; an error
    /// names the element (`key[i]`, 1-based) and points at it.
    fn arr<const N: usize>(
        &self,
        v: &S<Arr<N>>,
        key: &str,
        bound: &Bound,
    ) -> Result<[Real; N], Error> {
        for (i, x) in v.get_ref().0.iter().enumerate() {
            if !bound.contains(*x.get_ref()) {
                let span = if x.span().is_empty() {
                    v.span()
                } else {
                    x.span()
                };
                return Err(self.value_err(
                    span,
                    &format!("{key}[{}]", i + 1),
                    number(*x.get_ref()),
                    bound.describe(),
                ));
            }
        }
        Ok(v.get_ref().values())
    }
}

/// The trunk's checked values.
struct Trunk {
    side: Real,
    height: Real,
    inertia: TrunkInertia,
}

/// One link's checked values (alike in every leg).
struct Link {
    length: Real,
    inertia: LinkInertia,
    limit: JointLimit,
}

pub(crate) fn validate(cx: &Ctx<'_>, raw: RawConfig) -> Result<RobotConfig, Error> {
    let name = name(cx, raw.name.as_ref())?;
    let trunk = trunk(cx, &raw.trunk)?;
    let link1 = link(cx, &raw.link1, "link1")?;
    let link2 = link(cx, &raw.link2, "link2")?;
    let workspace = workspace(cx, &raw.workspace)?;
    let robot = legs(cx, &raw.legs, &trunk, [&link1, &link2], workspace)?;
    let start = start(cx, &raw.start, raw.legs.get_ref(), &robot, trunk.height)?;
    let mut gait = gait(cx, &raw.gait)?;
    if let Some(p) = &raw.path {
        gait.path = Some(path(cx, p, &start, &mut gait)?);
    }
    let mut dynamics = dynamics(cx, &raw.dynamics, trunk.inertia, [&link1, &link2])?;
    let stability = stability(cx, &raw, &mut dynamics)?;
    let motors = match &raw.motors {
        Some(m) => Some(motors(cx, m)?),
        None => None,
    };
    let optimize = match &raw.optimize {
        Some(o) => Some(optimize(cx, o.get_ref())?),
        None => None,
    };
    Ok(RobotConfig {
        optimize,
        source: cx.file.to_string(),
        name,
        trunk_side: trunk.side,
        robot,
        start,
        gait,
        dynamics,
        stability,
        motors,
    })
}

/// `name`: printable text, not too long (it goes into titles, headers and
/// exported files).
fn name(cx: &Ctx<'_>, raw: Option<&S<String>>) -> Result<String, Error> {
    let Some(n) = raw else {
        return Ok("unnamed robot".to_string());
    };
    let s = n.get_ref();
    let printable = !s.chars().any(crate::fmt::unsafe_char);
    if printable && !s.trim().is_empty() && s.chars().count() <= bounds::NAME_MAX_CHARS {
        return Ok(s.clone());
    }
    let shown: String = s.chars().take(60).collect();
    let more = if shown.len() < s.len() { "..." } else { "" };
    // An empty or blank name is refused too: it would title nothing.
    Err(cx.value_err(
        n.span(),
        "name",
        format!("{}{more}", quoted(&shown)),
        format!(
            "printable text of 1 to {} characters, no control characters",
            bounds::NAME_MAX_CHARS
        ),
    ))
}

fn trunk(cx: &Ctx<'_>, raw: &RawTrunk) -> Result<Trunk, Error> {
    let side = cx.num(&raw.side, "trunk.side", &bounds::LENGTH)?;
    let height = cx.num(&raw.height, "trunk.height", &bounds::LENGTH)?;
    let mass = cx.num(&raw.mass, "trunk.mass", &bounds::MASS)?;
    let inertia = match &raw.inertia {
        Some(i) => cx.num(i, "trunk.inertia", &bounds::INERTIA)?,
        // A uniform equilateral plate.
        None => mass * side * side / 12.0,
    };
    Ok(Trunk {
        side,
        height,
        inertia: TrunkInertia { mass, inertia },
    })
}

fn link(cx: &Ctx<'_>, raw: &RawLink, name: &str) -> Result<Link, Error> {
    let length = cx.num(&raw.length, &format!("{name}.length"), &bounds::LENGTH)?;
    let mass = cx.num(&raw.mass, &format!("{name}.mass"), &bounds::MASS)?;
    let mut inertia = LinkInertia::uniform_rod(mass, length);
    if let Some(com) = &raw.com {
        let c = cx.arr(com, &format!("{name}.com"), &bounds::COM)?;
        inertia.com = Vec2::new(c[0], c[1]);
    }
    if let Some(i) = &raw.inertia {
        inertia.inertia = cx.num(i, &format!("{name}.inertia"), &bounds::INERTIA)?;
    }
    let about_joint = inertia.inertia_about_joint();
    if about_joint < bounds::INERTIA_ABOUT_JOINT_MIN {
        let (key, span) = match (&raw.inertia, &raw.com) {
            (Some(i), _) => (format!("{name}.inertia"), i.span()),
            (None, Some(c)) => (format!("{name}.com"), c.span()),
            (None, None) => (format!("{name}.mass"), raw.mass.span()),
        };
        return Err(cx.value_err(
            span,
            &key,
            format!("{} (inertia about the joint {} kg m^2)", number(inertia.inertia), number(about_joint)),
            format!(
                "inertia + mass * |com|^2 >= {} kg m^2: a point mass on the joint axis makes the mass matrix singular",
                number(bounds::INERTIA_ABOUT_JOINT_MIN)
            ),
        ));
    }
    let key = format!("{name}.limits_deg");
    let lim = cx.arr(&raw.limits_deg, &key, &bounds::LIMIT_DEG)?;
    if lim[0] >= lim[1] {
        return Err(cx.value_err(
            raw.limits_deg.span(),
            &key,
            numbers(&lim),
            format!(
                "[min, max] with min < max, each {}",
                bounds::LIMIT_DEG.describe()
            ),
        ));
    }
    Ok(Link {
        length,
        inertia,
        limit: JointLimit {
            min: lim[0].to_radians(),
            max: lim[1].to_radians(),
        },
    })
}

fn workspace(cx: &Ctx<'_>, raw: &RawWorkspace) -> Result<WorkspaceRule, Error> {
    let clearance = cx.num(&raw.clearance, "workspace.clearance", &bounds::CLEARANCE)?;
    let margin = cx.num(
        &raw.singularity_margin_deg,
        "workspace.singularity_margin_deg",
        &bounds::SINGULARITY_MARGIN_DEG,
    )?;
    Ok(WorkspaceRule {
        clearance,
        singularity_margin: margin.to_radians(),
    })
}

/// The three legs, alike but for their mounting angles, and the robot they
/// make.
fn legs(
    cx: &Ctx<'_>,
    raw: &S<Vec<RawLeg>>,
    trunk: &Trunk,
    links: [&Link; 2],
    workspace: WorkspaceRule,
) -> Result<Robot, Error> {
    let legs_raw = raw.get_ref();
    if legs_raw.len() != 3 {
        return Err(cx.value_err(
            raw.span(),
            "legs",
            format!("{} legs", legs_raw.len()),
            "exactly 3 [[legs]] tables".into(),
        ));
    }
    let hip_offset = trunk.side / (2.0 * (3.0 as Real).sqrt());
    let mut mounts = [0.0; 3];
    let mut legs = Vec::with_capacity(3);
    for (i, l) in legs_raw.iter().enumerate() {
        let key = format!("legs[{}].mount_deg", i + 1);
        mounts[i] = cx.num(&l.mount_deg, &key, &bounds::MOUNT_DEG)?;
        let leg = Leg::new(LegParams {
            id: i + 1,
            mount: mounts[i].to_radians(),
            hip_offset,
            l1: links[0].length,
            l2: links[1].length,
            height: trunk.height,
            limits: [links[0].limit, links[1].limit],
        })
        .map_err(|e| cx.infeasible(l.mount_deg.span(), &key, e))?;
        legs.push(leg);
    }
    let legs: [Leg; 3] = legs
        .try_into()
        .map_err(|_| cx.value_err(raw.span(), "legs", "?".into(), "exactly 3".into()))?;
    Robot::new(legs, workspace).map_err(|e| {
        let i = e.leg().unwrap_or(1).clamp(1, 3) - 1;
        let key = format!("legs[{}].mount_deg", i + 1);
        let span = legs_raw[i].mount_deg.span();
        match e {
            // The mounting rule, reported in the file's degrees.
            tripod_kinematics::Error::Parameter {
                name: "mount",
                allowed,
                ..
            } => cx.value_err(span, &key, number(mounts[i]), allowed.to_string()),
            e => cx.infeasible(span, &key, e),
        }
    })
}

/// The starting CG and feet; each foot's branch is chosen (or checked) here,
/// so an unreachable start is a config error naming the foot.
fn start(
    cx: &Ctx<'_>,
    raw: &RawStart,
    legs: &[RawLeg],
    robot: &Robot,
    height: Real,
) -> Result<Start, Error> {
    let cg = cx.arr(&raw.cg, "start.cg", &bounds::POSITION)?;
    let body = Vec3::new(cg[0], cg[1], cg[2]);
    let mut feet = [Vec2::zeros(); 3];
    let mut branches = [BranchChoice::Auto; 3];
    for (i, l) in legs.iter().enumerate().take(3) {
        let key = format!("legs[{}].foot", i + 1);
        let f = cx.arr(&l.foot, &key, &bounds::POSITION)?;
        let drop = cg[2] - f[2];
        if (drop - height).abs() > 1e-9 * height.max(1.0) {
            return Err(cx.value_err(
                l.foot.span(),
                &key,
                numbers(&f),
                format!(
                    "a foot on the wall, trunk.height = {} m below start.cg: z = {}",
                    number(height),
                    number(cg[2] - height)
                ),
            ));
        }
        feet[i] = Vec2::new(f[0], f[1]);
        branches[i] = match *l.branch.get_ref() {
            RawBranch::Auto => BranchChoice::Auto,
            RawBranch::Positive => BranchChoice::Fixed(Branch::Positive),
            RawBranch::Negative => BranchChoice::Fixed(Branch::Negative),
        };
        let rel = feet[i] - Vec2::new(body.x, body.y);
        robot
            .select_branch(i, rel, branches[i])
            .map_err(|e| cx.infeasible(l.foot.span(), &key, e))?;
    }
    Ok(Start {
        body,
        feet,
        branches,
    })
}

fn gait(cx: &Ctx<'_>, g: &RawGait) -> Result<GaitParams, Error> {
    let stroke = cx.num(&g.stroke, "gait.stroke", &bounds::STROKE)?;
    let cycle_time = cx.num(&g.cycle_time, "gait.cycle_time", &bounds::CYCLE_TIME)?;
    let blend_k = cx.num(&g.blend_k, "gait.blend_k", &bounds::BLEND_K)?;
    let order = g.swing_order.get_ref();
    let mut sorted = order.clone();
    sorted.sort_unstable();
    if sorted != [1, 2, 3] {
        let shown: Vec<String> = order.iter().map(i64::to_string).collect();
        return Err(cx.value_err(
            g.swing_order.span(),
            "gait.swing_order",
            format!("[{}]", shown.join(", ")),
            "a permutation of [1, 2, 3]".into(),
        ));
    }
    let swing_order = [
        order[0] as usize - 1,
        order[1] as usize - 1,
        order[2] as usize - 1,
    ];
    let d = cx.arr(&g.direction, "gait.direction", &bounds::DIRECTION)?;
    let dir = Vec2::new(d[0], d[1]);
    if dir.norm() < bounds::DIRECTION_NORM_MIN {
        return Err(cx.value_err(
            g.direction.span(),
            "gait.direction",
            numbers(&d),
            format!(
                "a vector of length at least {}",
                number(bounds::DIRECTION_NORM_MIN)
            ),
        ));
    }
    let transfer_time = match &g.transfer_time {
        None => 0.0,
        Some(v) => {
            let x = cx.num(v, "gait.transfer_time", &bounds::TRANSFER_TIME)?;
            let stage = cycle_time / 3.0;
            if x >= stage {
                return Err(cx.value_err(
                    v.span(),
                    "gait.transfer_time",
                    number(x),
                    format!(
                        "0 up to (not including) gait.cycle_time / 3 = {} s",
                        number(stage)
                    ),
                ));
            }
            x
        }
    };
    let mode = match *g.mode.get_ref() {
        RawMode::Paper => GaitMode::Paper,
        RawMode::FixedFeet => GaitMode::FixedFeet,
    };
    Ok(GaitParams {
        mode,
        stroke,
        cycle_time,
        swing_order,
        blend_k,
        direction: dir.normalize(),
        path: None,
        transfer_time,
    })
}

/// `[path]` (issue 12): the path from the start's CG, the heading rule
/// and the footholds. Sets `gait.direction` to the path's start direction.
fn path(
    cx: &Ctx<'_>,
    raw: &S<RawPath>,
    start: &Start,
    gait: &mut GaitParams,
) -> Result<PathPlan, Error> {
    let p = raw.get_ref();
    let kind = *p.kind.get_ref();
    let kind_name = match kind {
        RawPathKind::Line => "line",
        RawPathKind::Arc => "arc",
        RawPathKind::Polyline => "polyline",
        RawPathKind::Spline => "spline",
        RawPathKind::Spot => "spot",
    };
    // Keys that do not belong to this kind of path are errors, not ignored.
    type KeyFor<'a> = (&'a str, Option<Range<usize>>, &'a [RawPathKind]);
    let spans: [KeyFor<'_>; 7] = [
        (
            "direction",
            p.direction.as_ref().map(|v| v.span()),
            &[RawPathKind::Line, RawPathKind::Arc, RawPathKind::Spot],
        ),
        (
            "length",
            p.length.as_ref().map(|v| v.span()),
            &[RawPathKind::Line],
        ),
        (
            "radius",
            p.radius.as_ref().map(|v| v.span()),
            &[RawPathKind::Arc],
        ),
        (
            "sweep_deg",
            p.sweep_deg.as_ref().map(|v| v.span()),
            &[RawPathKind::Arc],
        ),
        (
            "turn",
            p.turn.as_ref().map(|v| v.span()),
            &[RawPathKind::Arc],
        ),
        (
            "points",
            p.points.as_ref().map(|v| v.span()),
            &[RawPathKind::Polyline, RawPathKind::Spline],
        ),
        (
            "blend_radius",
            p.blend_radius.as_ref().map(|v| v.span()),
            &[RawPathKind::Polyline],
        ),
    ];
    for (key, span, kinds) in spans {
        if let Some(span) = span
            && !kinds.contains(&kind)
        {
            return Err(cx.value_err(
                span,
                &format!("path.{key}"),
                "(given)".into(),
                format!("no path.{key} for kind = {}", quoted(kind_name)),
            ));
        }
    }
    let missing = |key: &str| {
        cx.value_err(
            raw.span(),
            &format!("path.{key}"),
            "(missing)".into(),
            format!("a value: kind = {} needs path.{key}", quoted(kind_name)),
        )
    };
    let built =
        |e: tripod_path::Error| cx.value_err(raw.span(), "path", kind_name.into(), e.to_string());
    let origin = start.body.xy();
    let direction = match &p.direction {
        Some(d) => {
            let v = cx.arr(d, "path.direction", &bounds::PATH_POINT)?;
            let v = Vec2::new(v[0], v[1]);
            if v.norm() < bounds::DIRECTION_NORM_MIN {
                return Err(cx.value_err(
                    d.span(),
                    "path.direction",
                    numbers(&[v.x, v.y]),
                    format!(
                        "a vector of length at least {}",
                        number(bounds::DIRECTION_NORM_MIN)
                    ),
                ));
            }
            v.normalize()
        }
        None => gait.direction,
    };
    let waypoints = |cx: &Ctx<'_>| -> Result<Vec<Vec2>, Error> {
        let pts = p.points.as_ref().ok_or_else(|| missing("points"))?;
        let list = pts.get_ref();
        if list.is_empty() || list.len() > bounds::PATH_POINTS_MAX {
            return Err(cx.value_err(
                pts.span(),
                "path.points",
                format!("{} point(s)", list.len()),
                format!(
                    "1 to {} waypoints after the start's CG",
                    bounds::PATH_POINTS_MAX
                ),
            ));
        }
        let mut out = vec![origin];
        for (k, q) in list.iter().enumerate() {
            let v = cx.arr(q, &format!("path.points[{}]", k + 1), &bounds::PATH_POINT)?;
            out.push(Vec2::new(v[0], v[1]));
        }
        Ok(out)
    };
    let path = match kind {
        RawPathKind::Line => {
            let len = match &p.length {
                Some(l) => cx.num(l, "path.length", &bounds::PATH_LENGTH)?,
                None => Real::INFINITY,
            };
            Path::line(origin, direction, len).map_err(built)?
        }
        RawPathKind::Arc => {
            let r = p.radius.as_ref().ok_or_else(|| missing("radius"))?;
            let r = cx.num(r, "path.radius", &bounds::PATH_RADIUS)?;
            let sw = p.sweep_deg.as_ref().ok_or_else(|| missing("sweep_deg"))?;
            let sw = cx.num(sw, "path.sweep_deg", &bounds::SWEEP_DEG)?;
            let side = match *p.turn.as_ref().ok_or_else(|| missing("turn"))?.get_ref() {
                RawTurn::Left => Side::Left,
                RawTurn::Right => Side::Right,
            };
            Path::arc(origin, direction, r, sw.to_radians(), side).map_err(built)?
        }
        RawPathKind::Polyline => {
            let pts = waypoints(cx)?;
            let b = p
                .blend_radius
                .as_ref()
                .ok_or_else(|| missing("blend_radius"))?;
            let b = cx.num(b, "path.blend_radius", &bounds::PATH_RADIUS)?;
            Path::polyline(&pts, b).map_err(built)?
        }
        RawPathKind::Spline => Path::spline(&waypoints(cx)?).map_err(built)?,
        RawPathKind::Spot => Path::spot(origin, direction).map_err(built)?,
    };
    let heading_kind = p.heading.as_ref().map(|h| *h.get_ref());
    let heading = match heading_kind {
        None | Some(RawHeading::Tangent) if kind == RawPathKind::Spot => Heading::Fixed,
        None | Some(RawHeading::Tangent) => Heading::Tangent,
        Some(RawHeading::Fixed) => Heading::Fixed,
        Some(RawHeading::Schedule) => {
            let hp = p
                .heading_points
                .as_ref()
                .ok_or_else(|| missing("heading_points"))?;
            let list = hp.get_ref();
            if list.is_empty() || list.len() > bounds::PATH_POINTS_MAX {
                return Err(cx.value_err(
                    hp.span(),
                    "path.heading_points",
                    format!("{} point(s)", list.len()),
                    format!("1 to {} points [at, heading_deg]", bounds::PATH_POINTS_MAX),
                ));
            }
            let mut pts: Vec<(Real, Real)> = Vec::with_capacity(list.len());
            for (k, q) in list.iter().enumerate() {
                let key = format!("path.heading_points[{}]", k + 1);
                let [x, deg] = &q.get_ref().0;
                let x = cx.num(x, &format!("{key}[1]"), &bounds::HEADING_AT)?;
                let deg = cx.num(deg, &format!("{key}[2]"), &bounds::HEADING_DEG)?;
                if let Some(&(prev, _)) = pts.last()
                    && x <= prev
                {
                    return Err(cx.value_err(
                        q.span(),
                        &format!("{key}[1]"),
                        number(x),
                        format!("more than the previous point's {}", number(prev)),
                    ));
                }
                pts.push((x, deg.to_radians()));
            }
            let along = match p.heading_along.as_ref().map(|a| *a.get_ref()) {
                Some(RawAlong::Time) => Along::Time,
                Some(RawAlong::Arc) if kind == RawPathKind::Spot => {
                    return Err(cx.value_err(
                        p.heading_along.as_ref().map_or(raw.span(), |a| a.span()),
                        "path.heading_along",
                        quoted("arc"),
                        "\"time\" on the spot (the path has no length)".into(),
                    ));
                }
                None if kind == RawPathKind::Spot => Along::Time,
                Some(RawAlong::Arc) | None => Along::Arc,
            };
            Heading::schedule(along, pts).map_err(built)?
        }
    };
    if heading_kind != Some(RawHeading::Schedule) {
        for (key, span) in [
            (
                "heading_points",
                p.heading_points.as_ref().map(|v| v.span()),
            ),
            ("heading_along", p.heading_along.as_ref().map(|v| v.span())),
        ] {
            if let Some(span) = span {
                return Err(cx.value_err(
                    span,
                    &format!("path.{key}"),
                    "(given)".into(),
                    format!("no path.{key} unless heading = \"schedule\""),
                ));
            }
        }
    }
    let footholds = match p.footholds.as_ref().map(|f| *f.get_ref()) {
        Some(RawFootholds::Given) if kind != RawPathKind::Line => {
            return Err(cx.value_err(
                p.footholds.as_ref().map_or(raw.span(), |f| f.span()),
                "path.footholds",
                quoted("given"),
                "\"auto\" (given footholds need kind = \"line\")".into(),
            ));
        }
        Some(RawFootholds::Given) => Footholds::Given,
        None if kind == RawPathKind::Line => Footholds::Given,
        Some(RawFootholds::Auto) | None => {
            let radius = match &p.foothold_radius {
                Some(r) => cx.num(r, "path.foothold_radius", &bounds::FOOTHOLD_RADIUS)?,
                None => bounds::FOOTHOLD_RADIUS_DEFAULT,
            };
            Footholds::Auto { radius }
        }
    };
    if footholds == Footholds::Given
        && let Some(r) = &p.foothold_radius
    {
        return Err(cx.value_err(
            r.span(),
            "path.foothold_radius",
            number(*r.get_ref()),
            "no path.foothold_radius with given footholds".into(),
        ));
    }
    gait.direction = path.start_direction();
    Ok(PathPlan {
        path,
        heading,
        footholds,
    })
}

fn dynamics(
    cx: &Ctx<'_>,
    dy: &RawDynamics,
    trunk: TrunkInertia,
    links: [&Link; 2],
) -> Result<DynamicsParams, Error> {
    let g = cx.arr(&dy.gravity, "dynamics.gravity", &bounds::GRAVITY)?;
    Ok(DynamicsParams {
        model: match *dy.model.get_ref() {
            RawModel::Paper => TorqueModel::Paper,
            RawModel::RigidBody => TorqueModel::RigidBody,
        },
        reactions: match *dy.foot_reactions.get_ref() {
            RawReactions::MinNorm => ReactionRule::MinNorm,
            RawReactions::MinTorque => ReactionRule::MinTorque,
            RawReactions::None => ReactionRule::None,
        },
        gravity: Vec2::new(g[0], g[1]),
        trunk,
        links: [[links[0].inertia, links[1].inertia]; 3],
    })
}

// --- Surface and contacts (issue 11, docs/stability.md) ---

/// `[surface]` and `legs[i].contact`: `None` when the config has neither.
/// `surface.gravity` sets `dynamics.gravity` to its in-plane part when that
/// key is absent; both given must agree.
fn stability(
    cx: &Ctx<'_>,
    raw: &RawConfig,
    dynamics: &mut DynamicsParams,
) -> Result<Option<crate::Stability>, Error> {
    let any_contact = raw.legs.get_ref().iter().any(|l| l.contact.is_some());
    if raw.surface.is_none() && !any_contact {
        return Ok(None);
    }
    let default_surface;
    let surface = match &raw.surface {
        Some(s) => s,
        None => {
            default_surface = RawSurface {
                gravity: None,
                safety_factor: Spanned::new(0..0, tripod_contact::safety::SMOOTH),
                objective: Spanned::new(0..0, RawObjective::MinNorm),
            };
            &default_surface
        }
    };
    let gravity = match &surface.gravity {
        None => Vec3::new(dynamics.gravity.x, dynamics.gravity.y, 0.0),
        Some(g) => {
            let v = cx.arr(g, "surface.gravity", &bounds::SURFACE_GRAVITY)?;
            let given = !raw.dynamics.gravity.span().is_empty();
            let planar = Vec2::new(v[0], v[1]);
            if given && planar != dynamics.gravity {
                return Err(cx.value_err(
                    g.span(),
                    "surface.gravity",
                    numbers(&v),
                    format!(
                        "[gx, gy] equal to dynamics.gravity = {} (or leave dynamics.gravity out)",
                        numbers(&[dynamics.gravity.x, dynamics.gravity.y])
                    ),
                ));
            }
            dynamics.gravity = planar;
            Vec3::new(v[0], v[1], v[2])
        }
    };
    let safety_factor = cx.num(
        &surface.safety_factor,
        "surface.safety_factor",
        &bounds::SAFETY_FACTOR,
    )?;
    let objective = match *surface.objective.get_ref() {
        RawObjective::MinNorm => tripod_contact::Objective::MinNorm,
        RawObjective::MinTorque => tripod_contact::Objective::MinTorque,
        RawObjective::MaxMargin => tripod_contact::Objective::MaxMargin,
    };
    let mut contacts = [tripod_contact::Contact::IDEAL_POINT; 3];
    for (i, leg) in raw.legs.get_ref().iter().enumerate().take(3) {
        if let Some(c) = &leg.contact {
            contacts[i] = contact(cx, c, i)?;
        }
    }
    Ok(Some(crate::Stability {
        gravity,
        contacts,
        safety_factor,
        objective,
    }))
}

/// One foot's `legs[i].contact`: the keys its model takes, each in range.
fn contact(cx: &Ctx<'_>, c: &S<RawContact>, i: usize) -> Result<tripod_contact::Contact, Error> {
    use tripod_contact::{Contact, Holding, Pad, SuctionCup};
    let key = |k: &str| format!("legs[{}].contact.{k}", i + 1);
    let r = c.get_ref();
    let model = *r.model.get_ref();
    let model_name = match model {
        RawContactModel::Point => "point",
        RawContactModel::SuctionCup => "suction-cup",
        RawContactModel::Pad => "pad",
    };
    // Keys a model does not take are refused, not ignored.
    let allowed: &[&str] = match model {
        RawContactModel::Point => &["holding_force", "mu"],
        RawContactModel::SuctionCup => {
            &["radius", "holding_force", "vacuum", "mu", "moment_capacity"]
        }
        RawContactModel::Pad => &["holding_force", "mu", "moment_capacity", "twist_capacity"],
    };
    let present = [
        ("radius", &r.radius),
        ("holding_force", &r.holding_force),
        ("vacuum", &r.vacuum),
        ("mu", &r.mu),
        ("moment_capacity", &r.moment_capacity),
        ("twist_capacity", &r.twist_capacity),
    ];
    for (k, v) in present {
        if let Some(v) = v
            && !allowed.contains(&k)
        {
            let (line, column) = line_col(cx.text, v.span().start);
            return Err(Error::Parse {
                file: cx.file.to_string(),
                line,
                column,
                key: key(k),
                message: format!(
                    "model \"{model_name}\" takes no such key (its keys: {})",
                    allowed.join(", ")
                ),
            });
        }
    }
    // A nonzero moment arm far below the foot's size (tripod_contact::
    // MIN_ARM_RATIO), named at the key that gives it.
    let thin = |v: &Option<S<Real>>, k: &str, holding: Real, size: Real, what: &str| {
        let min = tripod_contact::MIN_ARM_RATIO * size;
        match v {
            Some(v) if *v.get_ref() > 0.0 && *v.get_ref() / holding < min => Err(cx.value_err(
                v.span(),
                &key(k),
                number(*v.get_ref()),
                format!(
                    "0 (none), or at least {} N m: an arm ({k} / holding force) of 1e-6 of \
                     {what}, {} m; this one is {} m",
                    number(min * holding),
                    number(min),
                    number(*v.get_ref() / holding)
                ),
            )),
            _ => Ok(()),
        }
    };
    let need = |v: &Option<S<Real>>, k: &str, b: &Bound| -> Result<Real, Error> {
        match v {
            Some(v) => cx.num(v, &key(k), b),
            None => Err(cx.value_err(
                c.span(),
                &key(k),
                "missing".into(),
                format!("required for model \"{model_name}\": {}", b.describe()),
            )),
        }
    };
    let opt = |v: &Option<S<Real>>, k: &str, b: &Bound| -> Result<Option<Real>, Error> {
        v.as_ref().map(|v| cx.num(v, &key(k), b)).transpose()
    };
    let mu = need(&r.mu, "mu", &bounds::FRICTION)?;
    let built = match model {
        RawContactModel::Point => {
            let h = opt(
                &r.holding_force,
                "holding_force",
                &bounds::POINT_HOLDING_FORCE,
            )?;
            Contact::point(h.unwrap_or(0.0), mu)
        }
        RawContactModel::SuctionCup => {
            let radius = need(&r.radius, "radius", &bounds::CONTACT_RADIUS)?;
            let holding = match (&r.holding_force, &r.vacuum) {
                (Some(_), Some(v)) => {
                    return Err(cx.value_err(
                        v.span(),
                        &key("vacuum"),
                        number(*v.get_ref()),
                        "either holding_force or vacuum, not both".into(),
                    ));
                }
                (Some(f), None) => {
                    Holding::Force(cx.num(f, &key("holding_force"), &bounds::HOLDING_FORCE)?)
                }
                (None, Some(v)) => Holding::Vacuum(cx.num(v, &key("vacuum"), &bounds::VACUUM)?),
                (None, None) => {
                    return Err(cx.value_err(
                        c.span(),
                        &key("holding_force"),
                        "missing".into(),
                        format!(
                            "holding_force ({}) or vacuum ({}) for model \"suction-cup\"",
                            bounds::HOLDING_FORCE.describe(),
                            bounds::VACUUM.describe()
                        ),
                    ));
                }
            };
            let moment_capacity = opt(
                &r.moment_capacity,
                "moment_capacity",
                &bounds::MOMENT_CAPACITY,
            )?;
            let force = match holding {
                Holding::Force(f) => f,
                Holding::Vacuum(dp) => dp * std::f64::consts::PI * radius * radius,
            };
            if let (Holding::Vacuum(dp), Some(v)) = (holding, &r.vacuum)
                && !HOLDING_FORCE_OF_VACUUM.contains(force)
            {
                return Err(cx.value_err(
                    v.span(),
                    &key("vacuum"),
                    number(dp),
                    format!(
                        "a holding force vacuum * pi * radius^2 {}; this one is {} N",
                        HOLDING_FORCE_OF_VACUUM.describe(),
                        number(force)
                    ),
                ));
            }
            thin(
                &r.moment_capacity,
                "moment_capacity",
                force,
                radius,
                "the radius",
            )?;
            Contact::suction_cup(&SuctionCup {
                radius,
                holding,
                mu,
                moment_capacity,
            })
        }
        RawContactModel::Pad => {
            let holding = need(&r.holding_force, "holding_force", &bounds::HOLDING_FORCE)?;
            let moment_capacity = need(
                &r.moment_capacity,
                "moment_capacity",
                &bounds::MOMENT_CAPACITY,
            )?;
            let twist_capacity = opt(
                &r.twist_capacity,
                "twist_capacity",
                &bounds::MOMENT_CAPACITY,
            )?;
            let rho = moment_capacity / holding;
            let kappa = twist_capacity.map_or(2.0 / 3.0 * mu * rho, |t| t / holding);
            let size = rho.max(kappa);
            thin(
                &r.moment_capacity,
                "moment_capacity",
                holding,
                size,
                "the larger arm",
            )?;
            thin(
                &r.twist_capacity,
                "twist_capacity",
                holding,
                size,
                "the larger arm",
            )?;
            Contact::pad(&Pad {
                holding,
                mu,
                moment_capacity,
                twist_capacity,
            })
        }
    };
    // Every value is in range here and the arms are checked above, so the
    // model accepts it; should it not, its reason is named at the section.
    built.map_err(|e| {
        let (line, column) = line_col(cx.text, c.span().start);
        Error::Parse {
            file: cx.file.to_string(),
            line,
            column,
            key: format!("legs[{}].contact", i + 1),
            message: e.to_string(),
        }
    })
}

/// The holding force a cup's `vacuum` gives, `vacuum * pi * radius^2`: the
/// range of `holding_force`.
const HOLDING_FORCE_OF_VACUUM: Bound = bounds::HOLDING_FORCE;

// ---- [motors] (docs/motors.md, section 6) ----

/// `[motors]`: `all` alone, or `hip` and `knee` together; then each
/// `[[motors.override]]` replaces one joint of one leg.
fn motors(cx: &Ctx<'_>, raw: &S<RawMotors>) -> Result<MotorSet, Error> {
    let m = raw.get_ref();
    let base: [NamedMotor; 2] = match (&m.all, &m.hip, &m.knee) {
        (Some(all), None, None) => {
            let a = motor(cx, all, "motors.all", false)?;
            [a.clone(), a]
        }
        (None, Some(hip), Some(knee)) => [
            motor(cx, hip, "motors.hip", false)?,
            motor(cx, knee, "motors.knee", false)?,
        ],
        (Some(all), _, _) => {
            return Err(cx.value_err(
                all.span(),
                "motors.all",
                "[motors.all] with [motors.hip] or [motors.knee]".into(),
                "either [motors.all], or both [motors.hip] and [motors.knee]".into(),
            ));
        }
        (None, hip, knee) => {
            let span = hip
                .as_ref()
                .or(knee.as_ref())
                .map_or(raw.span(), |t| t.span());
            let (key, missing) = if hip.is_some() {
                ("motors.hip", "[motors.knee] is missing")
            } else if knee.is_some() {
                ("motors.knee", "[motors.hip] is missing")
            } else {
                ("motors", "no motor table")
            };
            return Err(cx.value_err(
                span,
                key,
                missing.into(),
                "either [motors.all], or both [motors.hip] and [motors.knee]".into(),
            ));
        }
    };
    let mut joints = [base.clone(), base.clone(), base];
    for (i, o) in m.overrides.iter().enumerate() {
        let key = format!("motors.override[{}]", i + 1);
        let t = o.get_ref();
        let Some(leg) = &t.leg else {
            return Err(cx.value_err(
                o.span(),
                &format!("{key}.leg"),
                "missing".into(),
                "a leg number, 1 to 3".into(),
            ));
        };
        let l = *leg.get_ref();
        if !(1..=3).contains(&l) {
            return Err(cx.value_err(
                leg.span(),
                &format!("{key}.leg"),
                l.to_string(),
                "a leg number, 1 to 3".into(),
            ));
        }
        let joint = match t.joint.as_ref().map(|j| (j, j.get_ref().as_str())) {
            Some((_, "hip")) => 0,
            Some((_, "knee")) => 1,
            Some((j, other)) => {
                return Err(cx.value_err(
                    j.span(),
                    &format!("{key}.joint"),
                    quoted(other),
                    "\"hip\" or \"knee\"".into(),
                ));
            }
            None => {
                return Err(cx.value_err(
                    o.span(),
                    &format!("{key}.joint"),
                    "missing".into(),
                    "\"hip\" or \"knee\"".into(),
                ));
            }
        };
        joints[l as usize - 1][joint] = motor(cx, o, &key, true)?;
    }
    Ok(MotorSet { joints })
}

/// Exactly one of two keys: the first in N m (or rad/s), the second in
/// datasheet units converted with `convert`; `None` when neither is given
/// and `default` is `None`.
#[allow(clippy::too_many_arguments)]
fn one_of(
    cx: &Ctx<'_>,
    table: &S<RawMotor>,
    prefix: &str,
    (si, si_key, si_bound): (&Option<S<Real>>, &str, &Bound),
    (ds, ds_key, ds_bound): (&Option<S<Real>>, &str, &Bound),
    convert: fn(Real) -> Real,
) -> Result<(Real, String, Range<usize>), Error> {
    match (si, ds) {
        (Some(v), None) => {
            let key = format!("{prefix}.{si_key}");
            Ok((cx.num(v, &key, si_bound)?, key, v.span()))
        }
        (None, Some(v)) => {
            let key = format!("{prefix}.{ds_key}");
            Ok((convert(cx.num(v, &key, ds_bound)?), key, v.span()))
        }
        (Some(v), Some(_)) => Err(cx.value_err(
            v.span(),
            &format!("{prefix}.{si_key}"),
            format!("both {si_key} and {ds_key}"),
            format!("exactly one of {si_key} and {ds_key}"),
        )),
        (None, None) => Err(cx.value_err(
            table.span(),
            &format!("{prefix}.{si_key}"),
            "missing".into(),
            format!("exactly one of {si_key} and {ds_key}"),
        )),
    }
}

/// One motor table at `prefix`; `leg` and `joint` are allowed only in an
/// override.
fn motor(
    cx: &Ctx<'_>,
    table: &S<RawMotor>,
    prefix: &str,
    is_override: bool,
) -> Result<NamedMotor, Error> {
    let t = table.get_ref();
    if !is_override {
        for (k, span) in [
            ("leg", t.leg.as_ref().map(|v| v.span())),
            ("joint", t.joint.as_ref().map(|v| v.span())),
        ] {
            if let Some(span) = span {
                return Err(cx.value_err(
                    span,
                    &format!("{prefix}.{k}"),
                    format!("{k} in {prefix}"),
                    "leg and joint only in a [[motors.override]] table".into(),
                ));
            }
        }
    }
    let kgf_cm = |x: Real| x * tripod_motor::KGF_CM;
    let (stall, stall_key, stall_span) = one_of(
        cx,
        table,
        prefix,
        (&t.stall_torque, "stall_torque", &bounds::MOTOR_TORQUE),
        (
            &t.stall_torque_kgf_cm,
            "stall_torque_kgf_cm",
            &bounds::MOTOR_TORQUE_KGF_CM,
        ),
        kgf_cm,
    )?;
    let (speed, speed_key, speed_span) = one_of(
        cx,
        table,
        prefix,
        (&t.no_load_speed, "no_load_speed", &bounds::MOTOR_SPEED),
        (
            &t.speed_s_per_60deg,
            "speed_s_per_60deg",
            &bounds::MOTOR_S_PER_60DEG,
        ),
        tripod_motor::speed_from_s_per_60deg,
    )?;
    let (rated, rated_key, rated_span) = one_of(
        cx,
        table,
        prefix,
        (&t.rated_torque, "rated_torque", &bounds::MOTOR_TORQUE),
        (
            &t.rated_torque_kgf_cm,
            "rated_torque_kgf_cm",
            &bounds::MOTOR_TORQUE_KGF_CM,
        ),
        kgf_cm,
    )?;
    let ratio_key = format!("{prefix}.gear_ratio");
    let (gear_ratio, ratio_span) = match &t.gear_ratio {
        Some(v) => (cx.num(v, &ratio_key, &bounds::GEAR_RATIO)?, v.span()),
        None => (1.0, table.span()),
    };
    let eff_key = format!("{prefix}.efficiency");
    let (efficiency, eff_span) = match &t.efficiency {
        Some(v) => (cx.num(v, &eff_key, &bounds::EFFICIENCY)?, v.span()),
        None => (1.0, table.span()),
    };
    let params = tripod_motor::MotorParams {
        stall_torque: stall,
        no_load_speed: speed,
        rated_torque: rated,
        gear_ratio,
        efficiency,
    };
    let m = tripod_motor::Motor::new(params).map_err(|e| {
        // The relational rules (rated <= stall, joint values after the
        // gearbox): the motor crate's message, at the key it names.
        let (key, span) = match &e {
            tripod_motor::Error::Parameter { name, .. } => match *name {
                "stall_torque" => (&stall_key, stall_span.clone()),
                "no_load_speed" => (&speed_key, speed_span.clone()),
                "gear_ratio" => (&ratio_key, ratio_span.clone()),
                "efficiency" => (&eff_key, eff_span.clone()),
                _ => (&rated_key, rated_span.clone()),
            },
            _ => (&rated_key, rated_span.clone()),
        };
        let (value, allowed) = match e {
            tripod_motor::Error::Parameter { value, allowed, .. } => (number(value), allowed),
            other => ("?".into(), other.to_string()),
        };
        cx.value_err(span, key, value, format!("{allowed} (in N m and rad/s)"))
    })?;
    let name = match &t.name {
        Some(n) => {
            let s = n.get_ref();
            if s.chars().any(crate::fmt::unsafe_char)
                || s.trim().is_empty()
                || s.chars().count() > bounds::NAME_MAX_CHARS
            {
                let shown: String = s.chars().take(60).collect();
                return Err(cx.value_err(
                    n.span(),
                    &format!("{prefix}.name"),
                    quoted(&shown),
                    format!(
                        "printable text of 1 to {} characters, no control characters",
                        bounds::NAME_MAX_CHARS
                    ),
                ));
            }
            s.clone()
        }
        None => "unnamed motor".to_string(),
    };
    Ok(NamedMotor { name, motor: m })
}

// ---- [optimize] (tripod optimize, docs/cli.md) ----

/// `[optimize]`: printable text of bounded length, at most
/// [`bounds::OPTIMIZE_VARY_MAX`] variables, a seed of 0 or more, and
/// evaluations in [`bounds::OPTIMIZE_EVALUATIONS`]. The words themselves
/// (objective names, key paths, ranges) are checked by `tripod optimize`.
fn optimize(cx: &Ctx<'_>, raw: &RawOptimize) -> Result<OptimizeSection, Error> {
    let max = bounds::OPTIMIZE_TEXT_MAX_CHARS;
    let text = |s: &S<String>, key: &str| -> Result<(String, (usize, usize)), Error> {
        let v = s.get_ref();
        if !v.chars().any(crate::fmt::unsafe_char)
            && !v.trim().is_empty()
            && v.chars().count() <= max
        {
            return Ok((v.clone(), line_col(cx.text, s.span().start)));
        }
        let shown: String = v.chars().take(60).collect();
        let more = if shown.len() < v.len() { "..." } else { "" };
        Err(cx.value_err(
            s.span(),
            key,
            format!("{}{more}", quoted(&shown)),
            format!("printable text of 1 to {max} characters"),
        ))
    };
    let objective = match &raw.objective {
        Some(o) => Some(text(o, "optimize.objective")?),
        None => None,
    };
    let mut vary = Vec::new();
    if let Some(list) = &raw.vary {
        if list.get_ref().len() > bounds::OPTIMIZE_VARY_MAX {
            return Err(cx.value_err(
                list.span(),
                "optimize.vary",
                format!("{} entries", list.get_ref().len()),
                format!("up to {} entries", bounds::OPTIMIZE_VARY_MAX),
            ));
        }
        for (i, v) in list.get_ref().iter().enumerate() {
            vary.push(text(v, &format!("optimize.vary[{}]", i + 1))?);
        }
    }
    let seed = match &raw.seed {
        Some(s) if *s.get_ref() >= 0 => Some(*s.get_ref() as u64),
        Some(s) => {
            return Err(cx.value_err(
                s.span(),
                "optimize.seed",
                s.get_ref().to_string(),
                format!("0 to {}", i64::MAX),
            ));
        }
        None => None,
    };
    let (lo, hi) = bounds::OPTIMIZE_EVALUATIONS;
    let evaluations = match &raw.evaluations {
        Some(e) if (lo..=hi).contains(e.get_ref()) => Some(*e.get_ref() as usize),
        Some(e) => {
            return Err(cx.value_err(
                e.span(),
                "optimize.evaluations",
                e.get_ref().to_string(),
                format!("{lo} to {hi}"),
            ));
        }
        None => None,
    };
    Ok(OptimizeSection {
        objective,
        vary,
        seed,
        evaluations,
    })
}
