//! `[gait]` and `[path]` (issue 12): the gait's parameters, the CG's path,
//! the heading rule and the footholds.

use super::Ctx;
use crate::Error;
use crate::bounds;
use crate::fmt::{number, numbers, quoted};
use crate::raw::{
    RawAlong, RawFootholds, RawGait, RawHeading, RawMode, RawPath, RawPathKind, RawTurn, S,
};
use std::ops::Range;
use tripod_gait::{Along, Footholds, GaitMode, GaitParams, Heading, Path, PathPlan, Side, Start};
use tripod_geometry::{LEGS, Real, Vec2};

pub(super) fn gait(cx: &Ctx<'_>, g: &RawGait) -> Result<GaitParams, Error> {
    let stroke = cx.num(&g.stroke, "gait.stroke", &bounds::STROKE)?;
    let cycle_time = cx.num(&g.cycle_time, "gait.cycle_time", &bounds::CYCLE_TIME)?;
    let blend_k = cx.num(&g.blend_k, "gait.blend_k", &bounds::BLEND_K)?;
    let order = g.swing_order.get_ref();
    let mut sorted = order.clone();
    sorted.sort_unstable();
    if !sorted.iter().copied().eq(1..=LEGS as i64) {
        let shown: Vec<String> = order.iter().map(i64::to_string).collect();
        let legs: Vec<String> = (1..=LEGS).map(|l| l.to_string()).collect();
        return Err(cx.value_err(
            g.swing_order.span(),
            "gait.swing_order",
            format!("[{}]", shown.join(", ")),
            format!("a permutation of [{}]", legs.join(", ")),
        ));
    }
    let swing_order = std::array::from_fn(|k| order[k] as usize - 1);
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
            // One stage per leg: each stage is one leg's swing.
            let stage = cycle_time / LEGS as Real;
            if x >= stage {
                return Err(cx.value_err(
                    v.span(),
                    "gait.transfer_time",
                    number(x),
                    format!(
                        "0 up to (not including) gait.cycle_time / {LEGS} = {} s",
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
pub(super) fn path(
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
