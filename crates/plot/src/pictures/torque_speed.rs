//! The torque-speed plot (only with `[motors]` configured): per leg and
//! joint, every sample's (speed, torque) operating point over its motor's
//! four-quadrant envelope (docs/motors.md, section 2), with the rated
//! (continuous) torque lines.

use crate::draw::*;
use crate::{Error, Made};
use plotters::coord::Shift;
use plotters::prelude::*;
use tripod_config::MotorSet;
use tripod_kinematics::LEGS;
use tripod_record::{COMPONENTS, Run, TOTAL};

struct TorqueSpeed<'a> {
    run: &'a Run,
    made: &'a Made,
    motors: &'a MotorSet,
}

const PANEL_LETTERS: [&str; 6] = ["a", "b", "c", "d", "e", "f"];
const ENVELOPE_FILL: RGBColor = RGBColor(222, 235, 247);
const ENVELOPE_LINE: RGBColor = RGBColor(31, 119, 180);
const RATED_LINE: RGBColor = RGBColor(255, 127, 14);
const POINTS: RGBColor = RGBColor(214, 39, 40);
/// The most operating points drawn per panel (every k-th sample beyond).
const MAX_POINTS: usize = 1500;

/// The envelope's boundary, counter-clockwise: speed from -w0 to w0 along
/// the upper edge, back along the lower one (N m against rad/s).
pub(crate) fn envelope_outline(motor: &tripod_motor::Motor, n: usize) -> Vec<(f64, f64)> {
    let w0 = motor.no_load_speed();
    let speeds: Vec<f64> = (0..=n)
        .map(|k| -w0 + 2.0 * w0 * k as f64 / n as f64)
        .collect();
    let mut pts = Vec::with_capacity(2 * n + 3);
    for &w in &speeds {
        if let Some(r) = motor.envelope(w) {
            pts.push((w, r.max));
        }
    }
    for &w in speeds.iter().rev() {
        if let Some(r) = motor.envelope(w) {
            pts.push((w, r.min));
        }
    }
    if let Some(&p) = pts.first() {
        pts.push(p);
    }
    pts
}

impl Picture for TorqueSpeed<'_> {
    fn size(&self) -> (u32, u32) {
        (1600, 1300)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<Vec<PanelMap>> {
        let run = self.run;
        let (main, leg) = frame(
            root,
            "Torque-speed: every sample's operating point over its motor's envelope",
            &self.made.line,
            44,
        )?;
        let stride = run.len().div_ceil(MAX_POINTS).max(1);
        for (k, area) in main.split_evenly((LEGS, 2)).iter().enumerate() {
            let (l, j) = (k / 2, k % 2);
            let named = &self.motors.joints[l][j];
            let m = named.motor;
            let (w0, ts, tr) = (m.no_load_speed(), m.stall_torque(), m.rated_torque());
            let pts: Vec<(f64, f64)> = run
                .samples
                .iter()
                .step_by(stride)
                .map(|s| {
                    let tau = (COMPONENTS[TOTAL].of)(&s.legs[l].torque)[j];
                    (s.legs[l].qd[j], tau)
                })
                .collect();
            let peak_w = pts.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
            let peak_t = pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
            let xr = 1.12 * w0.max(peak_w);
            let yr = 1.12 * ts.max(peak_t);
            let area = e(area.titled(
                &format!(
                    "({}) Joint {} of Leg-{}: {}",
                    PANEL_LETTERS[k],
                    j + 1,
                    l + 1,
                    named.name
                ),
                (crate::FONT_FAMILY, 18, FontStyle::Bold).into_font(),
            ))?;
            let mut chart = panel_chart(&area, (-xr, xr), (-yr, yr))?;
            let (xt, yt) = (Ticks::new((-xr, xr), 9, 1.0), Ticks::new((-yr, yr), 7, 1.0));
            let outline = envelope_outline(&m, 200);
            e(chart.draw_series(std::iter::once(Polygon::new(
                outline.clone(),
                ENVELOPE_FILL.filled(),
            ))))?;
            draw_mesh(
                &mut chart,
                "joint speed (rad/s)",
                "joint torque (N·m)",
                &xt,
                &yt,
            )?;
            for axis in [[(-xr, 0.0), (xr, 0.0)], [(0.0, -yr), (0.0, yr)]] {
                e(chart.draw_series(LineSeries::new(axis, GREY.stroke_width(1))))?;
            }
            e(chart.draw_series(LineSeries::new(outline, ENVELOPE_LINE.stroke_width(2))))?;
            for sign in [1.0, -1.0] {
                e(chart.draw_series(LineSeries::new(
                    [(-w0, sign * tr), (w0, sign * tr)],
                    RATED_LINE.stroke_width(2),
                )))?;
            }
            e(chart.draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, 3, POINTS.mix(0.6).filled())),
            ))?;
        }
        legend(
            &leg,
            &[
                (Key::Fill(ENVELOPE_FILL), "the motor's envelope".into()),
                (
                    Key::Line(ENVELOPE_LINE, 3),
                    "stall torque, torque-speed line, no-load speed".into(),
                ),
                (
                    Key::Line(RATED_LINE, 3),
                    "± rated (continuous) torque".into(),
                ),
                (Key::Dot(POINTS), "operating points (speed, torque)".into()),
            ],
        )?;
        Ok(Vec::new())
    }
}

/// The torque-speed plot of `run` against `motors`.
pub(crate) fn torque_speed(run: &Run, made: &Made, motors: &MotorSet) -> Result<Rendered, Error> {
    render("torque-speed", &TorqueSpeed { run, made, motors })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outline's points lie on the envelope's boundary (each is an end
    /// of `envelope(w)`), and the corners are where docs/motors.md puts
    /// them: full stall torque on the braking side up to the no-load speed.
    #[test]
    fn the_outline_is_the_envelope_boundary() {
        let m = tripod_motor::Motor::from_servo(1.8, 0.10, 0.6).unwrap();
        let pts = envelope_outline(&m, 100);
        let (w0, ts) = (m.no_load_speed(), m.stall_torque());
        for &(w, t) in &pts {
            let r = m.envelope(w).unwrap();
            assert!(
                (t - r.max).abs() < 1e-12 || (t - r.min).abs() < 1e-12,
                "{w} {t}"
            );
        }
        // Upper edge at -w0 is the stall torque (braking), at +w0 zero.
        assert!((pts[0].1 - ts).abs() < 1e-12 && (pts[0].0 + w0).abs() < 1e-12);
        assert!(pts[100].1.abs() < 1e-12 && (pts[100].0 - w0).abs() < 1e-12);
        assert_eq!(pts.first(), pts.last());
    }
}
