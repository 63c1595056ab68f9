//! The gait sampled at one instant: a leg's phase ([`Phase`]) and state
//! ([`LegState`]), the whole robot's ([`GaitSample`]), the body on its path
//! at a time, the stage a time falls in, the contact points, [`Gait::sample`]
//! in both modes, and the load-transfer profile ([`smoothstep`]).

use crate::{Error, Gait, GaitMode, HeadingState, Named, PathPoint, Real, Vec2, Vec3};
use tripod_geometry::{LEGS, perp};
use tripod_kinematics::LegPose;

/// Whether a leg carries the robot or steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// The foot is on the wall.
    #[default]
    Support,
    /// The leg steps to its next foothold.
    Swing,
}

impl Named for Phase {
    const ALL: &'static [Self] = &[Phase::Support, Phase::Swing];
    const WHAT: &'static str = "phase";
    /// `support` or `swing`.
    fn name(&self) -> &'static str {
        match self {
            Phase::Support => "support",
            Phase::Swing => "swing",
        }
    }
}
tripod_geometry::named_str_impls!(Phase);

/// One leg's state at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegState {
    /// Support or swing.
    pub phase: Phase,
    /// The leg's pose: joint angles `pose.q = [theta2, theta3]` (rad) with
    /// the link directions and knee trigonometry the Jacobian and the
    /// dynamics read (from [`tripod_kinematics::Leg::ik_pose`] or
    /// [`tripod_kinematics::Leg::pose`]).
    pub pose: LegPose,
    /// Joint speeds, rad/s.
    pub qd: [Real; 2],
    /// Joint accelerations, rad/s^2.
    pub qdd: [Real; 2],
    /// The foot in the world frame, m.
    pub foot_world: Vec3,
    /// The foot relative to the CG in the body frame `{B}` (planar, turned
    /// by the heading), m.
    pub foot_body: Vec2,
    /// The foot's load-share weight in `[0, 1]` (the dynamics'
    /// `RobotState::load`): 1 for a full support foot, 0 for a swing foot,
    /// in between during a load transfer (gait.md "Load transfer").
    pub load: Real,
}

/// The whole robot at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GaitSample {
    /// Time, s.
    pub t: Real,
    /// The cycle, 0-based.
    pub cycle: usize,
    /// The stage within the cycle, 0-based (`0..LEGS`: a stage is one leg's swing).
    pub stage: usize,
    /// The leg that swings in this stage (index 0..LEGS).
    pub swing_leg: usize,
    /// The CG in the world frame, m.
    pub body: Vec3,
    /// The CG's velocity, m/s.
    pub body_vel: Vec2,
    /// The CG's acceleration, m/s^2.
    pub body_acc: Vec2,
    /// The trunk's yaw `psi` about the wall normal (counterclockwise seen
    /// from outside the wall, 0 = body axes along the world's), rad.
    pub heading: Real,
    /// `d psi / dt`, rad/s.
    pub heading_rate: Real,
    /// `d^2 psi / dt^2`, rad/s^2.
    pub heading_acc: Real,
    /// The CG's arc length along the path, m.
    pub arc_length: Real,
    /// The legs; index 0 is leg 1.
    pub legs: [LegState; LEGS],
}

impl Gait {
    /// The CG, the heading and the rotation at time `t` (within the motion).
    pub(crate) fn body_at(&self, t: Real) -> (PathPoint, HeadingState) {
        let arc = self.body_speed * t;
        let pp = self.path.point(arc);
        let h = self.heading.at(&self.path, arc, self.body_speed, t);
        (pp, h)
    }

    /// `v` in the body frame turned by `psi`.
    pub(crate) fn to_body(psi: Real, v: Vec2) -> Vec2 {
        let (sn, cs) = psi.sin_cos();
        Vec2::new(cs * v.x + sn * v.y, -sn * v.x + cs * v.y)
    }

    /// Which stage `t` falls in (global index) and the time into it.
    fn locate(&self, t: Real) -> Result<(usize, Real), Error> {
        let end = self.duration();
        if !(t.is_finite() && t >= 0.0 && t <= end * (1.0 + 1e-12)) {
            return Err(Error::Time { t, end });
        }
        let last = LEGS * self.cycles - 1; // one stage per leg
        let s = ((t / self.stage_time).floor() as usize).min(last);
        let tau = (t - s as Real * self.stage_time).clamp(0.0, self.stage_time);
        Ok((s, tau))
    }

    /// The point on the wall where leg `i`'s (index) foot stands, or should
    /// stand, at time `t` while in support; during its swing, the point it
    /// lifted off from. World frame, m.
    pub fn contact(&self, i: usize, t: Real) -> Result<Vec2, Error> {
        let (s, _) = self.locate(t)?;
        Ok(self.lift_point(i, s))
    }

    fn lift_point(&self, i: usize, s: usize) -> Vec2 {
        let (c, k) = (s / LEGS, s % LEGS);
        let steps = c + usize::from(self.slot[i] < k);
        self.footholds[i][steps]
    }

    /// The whole robot's state at time `t` (s, within `[0, duration]`),
    /// written into `out`. Allocates nothing.
    ///
    /// Fails for a time outside the motion, or (in `fixed-feet` mode) when
    /// the IK of a foot fails at `t`; poses are not checked against the
    /// workspace rule here (see [`Gait::check`]).
    pub fn sample(&self, t: Real, out: &mut GaitSample) -> Result<(), Error> {
        let (s, tau) = self.locate(t)?;
        let (c, k) = (s / LEGS, s % LEGS);
        let (pp, h) = self.body_at(t);
        let body_xy = pp.p;
        out.t = t;
        out.cycle = c;
        out.stage = k;
        out.swing_leg = self.params.swing_order[k];
        out.body = Vec3::new(body_xy.x, body_xy.y, self.start.body.z);
        out.body_vel = pp.tangent * self.body_speed;
        out.body_acc = if pp.curvature == 0.0 || self.body_speed == 0.0 {
            Vec2::zeros()
        } else {
            perp(pp.tangent) * (self.body_speed * self.body_speed * pp.curvature)
        };
        out.heading = h.psi;
        out.heading_rate = h.rate;
        out.heading_acc = h.acc;
        out.arc_length = self.body_speed * t;
        let rotate = self.turning && (h.psi != 0.0 || h.rate != 0.0 || h.acc != 0.0);
        let foot_z = self.start.body.z - self.robot.legs()[0].params().height;
        // The load transfer (gait.md "Load transfer"): the swing leg lifts
        // off at `transfer`; before, its weight ramps 1 -> 0 while the leg
        // that landed at the stage's start ramps 0 -> 1.
        let landed = self.params.swing_order[(k + LEGS - 1) % LEGS];
        let ramp = if tau < self.transfer {
            Some(smoothstep(tau / self.transfer))
        } else {
            None
        };
        // The time into the swing (negative before lift-off).
        let swing_tau = tau - self.transfer;
        for i in 0..LEGS {
            let leg = &self.robot.legs()[i];
            let swing = out.swing_leg == i && ramp.is_none();
            let st = &mut out.legs[i];
            st.phase = if swing { Phase::Swing } else { Phase::Support };
            st.load = match ramp {
                _ if swing => 0.0,
                Some(r) if out.swing_leg == i => 1.0 - r,
                Some(r) if landed == i => r,
                _ => 1.0,
            };
            match self.params.mode {
                GaitMode::FixedFeet => {
                    let lift = self.lift_point(i, s);
                    let (foot, vel, acc) = if swing {
                        let (dir, profile) = &self.swings[i][c];
                        let p = profile.sample(swing_tau);
                        (lift + dir * p.q, dir * p.qd, dir * p.qdd)
                    } else {
                        (lift, Vec2::zeros(), Vec2::zeros())
                    };
                    let mut rel = foot - body_xy;
                    let mut rel_v = vel - out.body_vel;
                    let mut rel_a = acc - out.body_acc;
                    if rotate {
                        // r_B = R^T d: r_B' = R^T d' - w J r_B,
                        // r_B'' = R^T d'' - 2 w J R^T d' - w' J r_B - w^2 r_B
                        // (J the quarter turn, gait.md "Feet seen from a turning trunk").
                        let (w, wd) = (h.rate, h.acc);
                        let r_b = Self::to_body(h.psi, rel);
                        let dv_b = Self::to_body(h.psi, rel_v);
                        let da_b = Self::to_body(h.psi, rel_a);
                        rel = r_b;
                        rel_v = dv_b - perp(r_b) * w;
                        rel_a = da_b - perp(dv_b) * (2.0 * w) - perp(r_b) * wd - r_b * (w * w);
                    }
                    let pose = leg
                        .ik_pose(rel, self.branches[i])
                        .map_err(|cause| Error::Pose {
                            leg: i + 1,
                            time: t,
                            cause,
                        })?;
                    let rates =
                        self.robot
                            .joint_rates(i, &pose, rel_v, rel_a)
                            .map_err(|cause| Error::Pose {
                                leg: i + 1,
                                time: t,
                                cause,
                            })?;
                    st.pose = pose;
                    st.qd = rates.qd;
                    st.qdd = rates.qdd;
                    st.foot_body = rel;
                    st.foot_world = Vec3::new(foot.x, foot.y, foot_z);
                }
                GaitMode::Paper => {
                    let mut q = [0.0; 2];
                    // The swing leg's profiles start at lift-off (they hold
                    // their start before it).
                    let tj = if out.swing_leg == i { swing_tau } else { tau };
                    for j in 0..2 {
                        let p = self.joint_paths[k][i][j].sample(tj);
                        q[j] = p.q;
                        st.qd[j] = p.qd;
                        st.qdd[j] = p.qdd;
                    }
                    st.pose = leg.pose(q);
                    let rel = leg.foot_at(&st.pose);
                    st.foot_body = rel;
                    st.foot_world = Vec3::new(body_xy.x + rel.x, body_xy.y + rel.y, foot_z);
                }
            }
        }
        Ok(())
    }
}

/// The load-transfer profile `3 u^2 - 2 u^3` for `u` in `[0, 1]`: 0 and 1 at
/// the ends with zero slope there (C1), largest slope 1.5 at `u = 1/2`.
pub fn smoothstep(u: Real) -> Real {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}
