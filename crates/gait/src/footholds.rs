//! The foothold search of `footholds = "auto"` (gait.md "Footholds"): the
//! nominal foothold of each swing, the smallest workspace margin a
//! foothold keeps over its swing and support period, the search in the
//! disc around the nominal one, and the footholds chosen.

use crate::{Error, Gait, Real, Vec2};
use tripod_geometry::LEGS;
use tripod_trajectory::Lspb;

/// How many samples of a support period the foothold search evaluates.
pub const FOOTHOLD_SUPPORT_SAMPLES: usize = 24;
/// How many samples of a swing the foothold search evaluates.
pub const FOOTHOLD_SWING_SAMPLES: usize = 12;

impl Gait {
    /// The smallest margin of leg `i` with its foot at the world point `f`
    /// over the support period `[t0, t1]` and the swing from `lift` that
    /// ends at `t0`, at the search's samples.
    fn foothold_margin(&self, i: usize, lift: Vec2, f: Vec2, t0: Real, t1: Real) -> Real {
        let branch = self.branches[i];
        let mut m = Real::INFINITY;
        let at = |t: Real, foot: Vec2| {
            let (pp, h) = self.body_at(t);
            self.robot
                .margin(i, Self::to_body(h.psi, foot - pp.p), branch)
        };
        for k in 0..=FOOTHOLD_SUPPORT_SAMPLES {
            let t = t0 + (t1 - t0) * k as Real / FOOTHOLD_SUPPORT_SAMPLES as Real;
            m = m.min(at(t, f));
        }
        let d = f - lift;
        for k in 1..FOOTHOLD_SWING_SAMPLES {
            let u = k as Real / FOOTHOLD_SWING_SAMPLES as Real;
            let tau = self.swing_time * u;
            let frac = self.swing_path.sample(tau).q / self.params.stroke;
            m = m.min(at(t0 - self.swing_time + tau, lift + d * frac));
        }
        m
    }

    /// The centre of the search disc of leg `i`'s (index) foothold after
    /// its swing `n` (0-based): where the foot lands relative to the trunk
    /// as in the straight gait, `b(t) + R(psi(t)) (f0 - b0) + T(s) (LEGS - 1 - k)
    /// stroke / LEGS` at the landing time `t`, with `k` the leg's swing slot
    /// (gait.md "Footholds"). On a straight line with a fixed heading it is
    /// the given foothold `f0 + (n + 1) stroke T`.
    pub fn nominal_foothold(&self, i: usize, n: usize) -> Vec2 {
        let rel0 = self.start.feet[i] - self.start.body.xy();
        let advance = self.body_speed * self.params.cycle_time;
        let t_land = ((LEGS * n + self.slot[i] + 1) as Real * self.stage_time).min(self.duration());
        let (pp, h) = self.body_at(t_land);
        let (sn, cs) = h.psi.sin_cos();
        let rel = Vec2::new(cs * rel0.x - sn * rel0.y, sn * rel0.x + cs * rel0.y);
        let ahead = advance * ((LEGS - 1) as Real - self.slot[i] as Real) / LEGS as Real;
        pp.p + rel + pp.tangent * ahead
    }

    /// Chooses every foothold after the start's (gait.md "Footholds").
    pub(crate) fn choose_footholds(&mut self, radius: Real) -> Result<(), Error> {
        use std::f64::consts::TAU;
        let end = self.duration();
        for i in 0..LEGS {
            let mut margins = Vec::with_capacity(self.cycles);
            for n in 0..self.cycles {
                let g = LEGS * n + self.slot[i];
                let t_land = (g + 1) as Real * self.stage_time;
                // Its support period lasts until it lifts off again, after
                // the next swing's transfer.
                let t_next =
                    (t_land + (LEGS - 1) as Real * self.stage_time + self.transfer).min(end);
                let nominal = self.nominal_foothold(i, n);
                let lift = self.footholds[i][n];
                let score = |f: Vec2| self.foothold_margin(i, lift, f, t_land, t_next);
                let mut best = (nominal, score(nominal));
                // A polar grid: rings at radius k/4 with 8k points each.
                for ring in 1..=4 {
                    let r = radius * ring as Real / 4.0;
                    let count = 8 * ring;
                    for j in 0..count {
                        let a = TAU * j as Real / count as Real;
                        let f = nominal + Vec2::new(a.cos(), a.sin()) * r;
                        let m = score(f);
                        if m > best.1 {
                            best = (f, m);
                        }
                    }
                }
                // Local refinement: a compass search inside the disc.
                let mut step = radius / 8.0;
                while step > 1e-6 && radius > 0.0 {
                    let mut moved = false;
                    for j in 0..8 {
                        let a = TAU * j as Real / 8.0;
                        let f = best.0 + Vec2::new(a.cos(), a.sin()) * step;
                        if (f - nominal).norm() > radius {
                            continue;
                        }
                        let m = score(f);
                        if m > best.1 {
                            best = (f, m);
                            moved = true;
                        }
                    }
                    if !moved {
                        step /= 2.0;
                    }
                }
                self.footholds[i][n + 1] = best.0;
                margins.push(best.1);
                let d = best.0 - lift;
                let dist = d.norm();
                let dir = if dist > 0.0 {
                    d / dist
                } else {
                    self.path.start_direction()
                };
                let profile = Lspb::new(0.0, dist, self.swing_time, self.params.blend_k)?;
                self.swings[i][n] = (dir, profile);
            }
            self.foothold_margins[i] = margins;
        }
        Ok(())
    }

    /// The footholds of leg `i` (index): its start, then one per swing, in
    /// the world frame, m.
    pub fn footholds(&self, i: usize) -> &[Vec2] {
        &self.footholds[i]
    }

    /// The smallest workspace margin (m, [`Robot::margin`]) each chosen
    /// foothold of leg `i` keeps at the search's samples of its swing and
    /// support period; empty for given footholds.
    ///
    /// [`Robot::margin`]: tripod_kinematics::Robot::margin
    pub fn foothold_margins(&self, i: usize) -> &[Real] {
        &self.foothold_margins[i]
    }
}
