//! `[motors]` (docs/motors.md, section 6): the joints' motors, `all` or
//! `hip` and `knee`, and the `[[motors.override]]` tables.

use super::Ctx;
use crate::bounds::{self, Bound};
use crate::fmt::{number, quoted};
use crate::raw::{RawMotor, RawMotors, S};
use crate::{Error, MotorSet, NamedMotor};
use std::ops::Range;
use tripod_geometry::{LEGS, Real};

/// `[motors]`: `all` alone, or `hip` and `knee` together; then each
/// `[[motors.override]]` replaces one joint of one leg.
pub(super) fn motors(cx: &Ctx<'_>, raw: &S<RawMotors>) -> Result<MotorSet, Error> {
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
    let mut joints: [_; LEGS] = std::array::from_fn(|_| base.clone());
    for (i, o) in m.overrides.iter().enumerate() {
        let key = format!("motors.override[{}]", i + 1);
        let t = o.get_ref();
        let Some(leg) = &t.leg else {
            return Err(cx.value_err(
                o.span(),
                &format!("{key}.leg"),
                "missing".into(),
                format!("a leg number, 1 to {LEGS}"),
            ));
        };
        let l = *leg.get_ref();
        if !(1..=LEGS as i64).contains(&l) {
            return Err(cx.value_err(
                leg.span(),
                &format!("{key}.leg"),
                l.to_string(),
                format!("a leg number, 1 to {LEGS}"),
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
