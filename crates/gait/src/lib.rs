//! The one-leg-swing climbing gait of the paper's Section 3.2 and Table 2.
//!
//! The CG moves at constant speed along a straight path, a third of the
//! stroke per stage. In each stage one leg swings (the order comes from the
//! config, 1-2-3 by default) while the other two support the robot; after
//! three stages every foot has moved one stroke forward and the robot is in
//! its starting posture again, one stroke on. Two modes ([`GaitMode`]):
//!
//! - `paper`: every joint of every leg follows an LSPB ([`tripod_trajectory`])
//!   between the IK poses at the stage boundaries, as the paper describes.
//!   Joints stop at every boundary while the body does not, so the support
//!   feet slide on the wall between boundaries; [`Gait::contact`] gives the
//!   point a support foot should hold, to measure the slide against.
//! - `fixed-feet`: support feet stay on their contact points (IK at every
//!   instant from the body's motion); the swing foot follows an LSPB along a
//!   straight line in the world from lift-off to touch-down, at rest at both
//!   ends. Joint speeds and accelerations are analytic:
//!   `qd = J^-1 pd`, `qdd = J^-1 (pdd - Jd qd)`, with `p` the foot relative
//!   to the body.
//!
//! An optional load transfer ([`GaitParams::transfer_time`], gait.md "Load
//! transfer") opens each stage with all three feet on the wall while the
//! leaving foot's load weight ([`LegState::load`]) ramps 1 -> 0 and the
//! landed foot's 0 -> 1 along [`smoothstep`]; the swing then runs in the
//! rest of the stage. The default, 0, is the paper's instant switch.
//!
//! The planar model has no lift: the swing foot's path is its projection on
//! the wall. A [`Gait`] is immutable; [`Gait::sample`] writes into a
//! caller-owned [`GaitSample`] and allocates nothing.
//!
//! # Example
//! The paper's robot (the numbers of `configs/hazra-hui.toml`, which
//! tripod-config loads into these same types), one cycle:
//! ```
//! use tripod_gait::{Gait, GaitMode, GaitParams, GaitSample, Start, Vec2, Vec3};
//! use tripod_kinematics::{BranchChoice, JointLimit, Leg, LegParams, Robot, WorkspaceRule};
//! let deg = |d: f64| d.to_radians();
//! let limits = [
//!     JointLimit { min: deg(-90.0), max: deg(90.0) },
//!     JointLimit { min: deg(-170.0), max: deg(170.0) },
//! ];
//! let legs = std::array::from_fn(|i| {
//!     let mount = deg([30.0, 150.0, 270.0][i]);
//!     let hip_offset = 0.12 / (2.0 * 3f64.sqrt()); // a / (2 sqrt 3)
//!     Leg::new(LegParams { id: i + 1, mount, hip_offset, l1: 0.04, l2: 0.06, height: 0.05, limits })
//!         .unwrap()
//! });
//! let rule = WorkspaceRule { clearance: 0.002, singularity_margin: deg(5.0) };
//! let robot = Robot::new(legs, rule).unwrap();
//! let start = Start {
//!     body: Vec3::new(0.0, 0.0, 0.05),
//!     feet: [Vec2::new(0.09, 0.05), Vec2::new(-0.09, 0.05), Vec2::new(0.01, -0.11)],
//!     branches: [BranchChoice::Auto; 3],
//! };
//! let params = GaitParams {
//!     mode: GaitMode::FixedFeet,
//!     stroke: 0.03,
//!     cycle_time: 6.0,
//!     swing_order: [0, 1, 2],
//!     blend_k: 1.05,
//!     direction: Vec2::new(0.0, 1.0),
//!     path: None,
//!     transfer_time: 0.0,
//! };
//! let gait = Gait::new(&robot, &params, &start, 1).unwrap();
//! let mut s = GaitSample::default();
//! gait.sample(2.0, &mut s).unwrap(); // the end of stage 1: leg 1 has stepped
//! assert!((s.legs[0].foot_world.y - (0.05 + 0.03)).abs() < 1e-12);
//! assert!((s.body.y - 0.01).abs() < 1e-15);
//! ```

use tripod_geometry::perp;
pub use tripod_geometry::{Named, Real, Vec2, Vec3};
use tripod_kinematics::{Branch, BranchChoice, JointAngles, LegPose, Robot};
pub use tripod_path::{Along, Heading, HeadingState, Kind as PathKind, Path, PathPoint, Side};
use tripod_trajectory::Lspb;

/// How joints move between the stage-boundary poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GaitMode {
    /// Every joint follows an LSPB between stage-boundary IK poses (the paper).
    Paper,
    /// Support feet stay fixed on the wall; the swing foot follows an LSPB line.
    FixedFeet,
}

impl Named for GaitMode {
    const ALL: &'static [Self] = &[GaitMode::Paper, GaitMode::FixedFeet];
    const WHAT: &'static str = "gait mode";
    /// `paper` or `fixed-feet`, as in configs and output.
    fn name(&self) -> &'static str {
        match self {
            GaitMode::Paper => "paper",
            GaitMode::FixedFeet => "fixed-feet",
        }
    }
}
tripod_geometry::named_str_impls!(GaitMode);

/// The gait's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitParams {
    /// The mode.
    pub mode: GaitMode,
    /// Stroke `Delta y` of one cycle: how far the body and each foot advance, m.
    pub stroke: Real,
    /// Duration `Delta t` of one cycle (three stages), s.
    pub cycle_time: Real,
    /// Which leg swings in each stage (indices 0..3, a permutation).
    pub swing_order: [usize; 3],
    /// LSPB blend factor `K > 1`.
    pub blend_k: Real,
    /// Unit direction of the body's path in the world frame (the straight
    /// climb without a [`PathPlan`]; with one, the path's start direction).
    pub direction: Vec2,
    /// The path, heading and footholds (`[path]`, issue 12); `None`: the
    /// straight climb along `direction` with the given footholds and a
    /// trunk that never turns, as before.
    pub path: Option<PathPlan>,
    /// The load-transfer time at the start of each stage, s (gait.md "Load
    /// transfer"): all three feet on the wall while the leaving foot's load
    /// weight ramps 1 -> 0 and the foot that landed at the stage's start
    /// ramps 0 -> 1; the swing runs in the rest of the stage. 0: the
    /// paper's instant switch. Allowed: `0 <= transfer_time < cycle_time / 3`.
    pub transfer_time: Real,
}

/// A path for the CG with the trunk's heading and the foothold rule.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPlan {
    /// The CG's path; it must start at the start's CG.
    pub path: Path,
    /// The trunk's yaw along it.
    pub heading: Heading,
    /// How the feet's footholds are found.
    pub footholds: Footholds,
}

/// How the footholds are found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Footholds {
    /// The start's feet moved by one stroke along the line per step (the
    /// paper's; straight lines only).
    Given,
    /// Chosen by tripod (gait.md "Footholds"): the point of the disc of
    /// `radius` m around the nominal foothold that maximises the smallest
    /// workspace margin over the step's swing and the support period after
    /// it.
    Auto {
        /// The search disc's radius, m.
        radius: Real,
    },
}

impl Footholds {
    /// `given` or `auto`.
    pub fn name(&self) -> &'static str {
        match self {
            Footholds::Given => "given",
            Footholds::Auto { .. } => "auto",
        }
    }
}

/// Where the robot starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The CG in the world frame, m.
    pub body: Vec3,
    /// The feet on the wall in the world frame, m (z = 0).
    pub feet: [Vec2; 3],
    /// How each leg's IK branch is chosen.
    pub branches: [BranchChoice; 3],
}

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

/// Errors of the gait. Each names the leg and the time where it has them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A gait parameter is out of range.
    #[error("{name} = {value} is out of range (allowed: {allowed})")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: Real,
        /// The allowed range.
        allowed: &'static str,
    },
    /// An LSPB could not be built.
    #[error(transparent)]
    Trajectory(#[from] tripod_trajectory::Error),
    /// A pose along the motion fails a kinematic check (reach, joint limit,
    /// singularity, overlap).
    #[error("at t = {time:.4} s: {cause}")]
    Pose {
        /// The leg, 1-based.
        leg: usize,
        /// The time, s.
        time: Real,
        /// The failed check (its message names the leg and the value).
        cause: tripod_kinematics::Error,
    },
    /// The knee crossed to the other IK branch.
    #[error("at t = {time:.4} s: leg {leg}: the knee angle {:.3} deg left the {branch} branch", knee.to_degrees())]
    BranchFlip {
        /// The leg, 1-based.
        leg: usize,
        /// The time, s.
        time: Real,
        /// The knee angle, rad.
        knee: Real,
        /// The branch it should be on.
        branch: Branch,
    },
    /// The path cannot be used with these settings.
    #[error("path: {0}")]
    Path(String),
    /// The path is shorter than the motion asked for.
    #[error(
        "the path is {length} m long, but {cycles} cycle(s) of gait.stroke = {stroke} m need {needed} m (allowed: at most {most} cycle(s))"
    )]
    PathTooShort {
        /// The path's length, m.
        length: Real,
        /// The cycles asked for.
        cycles: usize,
        /// The stroke, m.
        stroke: Real,
        /// `cycles x stroke`, m.
        needed: Real,
        /// The most whole cycles the path holds.
        most: usize,
    },
    /// A check failed somewhere along a configured path.
    #[error("at s = {s:.4} m along the path: {cause}")]
    OnPath {
        /// The CG's arc length, m.
        s: Real,
        /// What failed (names the leg, the time, the rule and its numbers).
        cause: Box<Error>,
    },
    /// A time outside the planned motion.
    #[error("t = {t} s is outside the motion [0, {end}] s")]
    Time {
        /// The time asked for, s.
        t: Real,
        /// The end of the motion, s.
        end: Real,
    },
}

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
    /// The stage within the cycle, 0-based (0, 1, 2).
    pub stage: usize,
    /// The leg that swings in this stage (index 0..3).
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
    pub legs: [LegState; 3],
}

/// The most steps [`Gait::check`] takes, so that a check always ends.
pub const MAX_CHECK_STEPS: Real = 1e9;

/// A planned gait over a whole number of cycles.
#[derive(Debug, Clone)]
pub struct Gait {
    robot: Robot,
    params: GaitParams,
    start: Start,
    cycles: usize,
    branches: [Branch; 3],
    stage_time: Real,
    /// The load-transfer time at the start of each stage, s.
    transfer: Real,
    /// The time a swing lasts: `stage_time - transfer`, s.
    swing_time: Real,
    /// The slot (stage) in which each leg swings.
    slot: [usize; 3],
    /// The swing foot's distance along its path in a stage.
    swing_path: Lspb,
    /// Joint profiles per stage, leg and joint (the `paper` mode).
    joint_paths: [[[Lspb; 2]; 3]; 3],
    /// IK poses at the four stage boundaries of a cycle.
    boundary: [[JointAngles; 3]; 4],
    /// The CG's path.
    path: Path,
    /// The trunk's heading along it.
    heading: Heading,
    /// Whether the heading is not identically zero.
    turning: bool,
    /// The CG's speed along the path, m/s (0 on the spot).
    body_speed: Real,
    /// Footholds of each leg: the start's foot, then one per swing.
    footholds: [Vec<Vec2>; 3],
    /// Each swing's unit direction and its distance profile, per leg.
    swings: [Vec<(Vec2, Lspb)>; 3],
    /// The smallest workspace margin of each chosen foothold over its
    /// swing and support period (auto footholds only), m.
    foothold_margins: [Vec<Real>; 3],
}

/// The most cycles [`Gait::planned_cycles`] gives (a longer path is
/// checked over its first 10000 cycles).
pub const MAX_PLANNED_CYCLES: usize = 10_000;

/// How many samples of a support period the foothold search evaluates.
pub const FOOTHOLD_SUPPORT_SAMPLES: usize = 24;
/// How many samples of a swing the foothold search evaluates.
pub const FOOTHOLD_SWING_SAMPLES: usize = 12;

impl Gait {
    /// Plans `cycles` cycles of the gait for `robot` from `start`.
    ///
    /// Fails when a parameter is out of range, or when a stage-boundary pose
    /// (the rows of Table 2) is infeasible: the error names the leg and the
    /// time. Poses between boundaries are checked by [`Gait::check`].
    pub fn new(
        robot: &Robot,
        params: &GaitParams,
        start: &Start,
        cycles: usize,
    ) -> Result<Self, Error> {
        let p = params;
        let pos = |name, value: Real, allowed| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(Error::Parameter {
                    name,
                    value,
                    allowed,
                })
            }
        };
        pos("gait.stroke", p.stroke, "> 0 m")?;
        pos("gait.cycle_time", p.cycle_time, "> 0 s")?;
        if cycles == 0 {
            return Err(Error::Parameter {
                name: "cycles",
                value: 0.0,
                allowed: ">= 1",
            });
        }
        let n = p.direction.norm();
        if !(n.is_finite() && (n - 1.0).abs() < 1e-9) {
            return Err(Error::Parameter {
                name: "gait.direction",
                value: n,
                allowed: "a unit vector",
            });
        }
        let mut seen = [false; 3];
        for &l in &p.swing_order {
            if l > 2 || seen[l] {
                return Err(Error::Parameter {
                    name: "gait.swing_order",
                    value: l as Real + 1.0,
                    allowed: "a permutation of legs 1, 2, 3",
                });
            }
            seen[l] = true;
        }
        let mut slot = [0; 3];
        for (k, &l) in p.swing_order.iter().enumerate() {
            slot[l] = k;
        }
        let stage_time = p.cycle_time / 3.0;
        let transfer = p.transfer_time;
        if !(transfer.is_finite() && transfer >= 0.0 && transfer < stage_time) {
            return Err(Error::Parameter {
                name: "gait.transfer_time",
                value: transfer,
                allowed: "0 <= transfer_time < cycle_time / 3 s",
            });
        }
        let swing_time = stage_time - transfer;
        let swing_path = Lspb::new(0.0, p.stroke, swing_time, p.blend_k)?;
        let (path, heading, footholds_rule) = match &p.path {
            None => (
                Path::line(start.body.xy(), p.direction, Real::INFINITY)
                    .map_err(|e| Error::Path(e.to_string()))?,
                Heading::Fixed,
                Footholds::Given,
            ),
            Some(plan) => (plan.path.clone(), plan.heading.clone(), plan.footholds),
        };
        if (path.start() - start.body.xy()).norm() > 1e-12 {
            return Err(Error::Path(format!(
                "the path starts at ({}, {}) m, not at the start's CG ({}, {}) m",
                path.start().x,
                path.start().y,
                start.body.x,
                start.body.y
            )));
        }
        let spot = path.kind() == tripod_path::Kind::Spot;
        let needed = p.stroke * cycles as Real;
        if !spot && needed > path.length() * (1.0 + 1e-9) + 1e-12 {
            return Err(Error::PathTooShort {
                length: path.length(),
                cycles,
                stroke: p.stroke,
                needed,
                most: (path.length() / p.stroke * (1.0 + 1e-9)).floor() as usize,
            });
        }
        // A heading that is identically zero is the fixed one: a tangent
        // heading on a line or the spot, a schedule of zeros.
        let heading = match heading {
            Heading::Tangent
                if matches!(
                    path.kind(),
                    tripod_path::Kind::Line | tripod_path::Kind::Spot
                ) =>
            {
                Heading::Fixed
            }
            Heading::Schedule { ref points, .. } if points.iter().all(|p| p.1 == 0.0) => {
                Heading::Fixed
            }
            h => h,
        };
        let turning = heading != Heading::Fixed;
        let straight = path.kind() == tripod_path::Kind::Line && !turning;
        if p.mode == GaitMode::Paper && !straight {
            return Err(Error::Path(
                "gait.mode = \"paper\" needs a straight path with a fixed heading (use \"fixed-feet\")".into(),
            ));
        }
        if footholds_rule == Footholds::Given && path.kind() != tripod_path::Kind::Line {
            return Err(Error::Path(
                "footholds = \"given\" needs a straight line (use \"auto\")".into(),
            ));
        }
        let line_dir = path.start_direction();
        let rel0 = |i: usize| start.feet[i] - start.body.xy();
        let mut branches = [Branch::Positive; 3];
        for (i, b) in branches.iter_mut().enumerate() {
            *b = robot
                .select_branch(i, rel0(i), start.branches[i])
                .map_err(|cause| Error::Pose {
                    leg: i + 1,
                    time: 0.0,
                    cause,
                })?;
        }
        let mut boundary = [[[0.0; 2]; 3]; 4];
        for (k, row) in boundary.iter_mut().enumerate() {
            for (i, q) in row.iter_mut().enumerate() {
                let stepped = if slot[i] < k { p.stroke } else { 0.0 };
                let body_shift = p.stroke * k as Real / 3.0;
                let rel = rel0(i) + line_dir * (stepped - body_shift);
                *q = robot
                    .solve(i, rel, branches[i])
                    .map_err(|cause| Error::Pose {
                        leg: i + 1,
                        time: k as Real * stage_time,
                        cause,
                    })?;
            }
        }
        let mut joint_paths = [[[swing_path; 2]; 3]; 3];
        for (k, stage) in joint_paths.iter_mut().enumerate() {
            for (i, leg) in stage.iter_mut().enumerate() {
                // The swing leg's joints hold still during the transfer.
                let duration = if p.swing_order[k] == i {
                    swing_time
                } else {
                    stage_time
                };
                for (j, path) in leg.iter_mut().enumerate() {
                    *path = Lspb::new(
                        boundary[k][i][j],
                        boundary[k + 1][i][j],
                        duration,
                        p.blend_k,
                    )?;
                }
            }
        }
        // Given footholds: the start's feet, a stroke along the line per step.
        let footholds: [Vec<Vec2>; 3] = std::array::from_fn(|i| {
            (0..=cycles)
                .map(|n| start.feet[i] + line_dir * (p.stroke * n as Real))
                .collect()
        });
        let swings: [Vec<(Vec2, Lspb)>; 3] =
            std::array::from_fn(|_| vec![(line_dir, swing_path); cycles]);
        let mut gait = Self {
            robot: robot.clone(),
            params: p.clone(),
            start: start.clone(),
            cycles,
            branches,
            stage_time,
            transfer,
            swing_time,
            slot,
            swing_path,
            joint_paths,
            boundary,
            path,
            heading,
            turning,
            body_speed: if spot { 0.0 } else { p.stroke / p.cycle_time },
            footholds,
            swings,
            foothold_margins: std::array::from_fn(|_| Vec::new()),
        };
        if let Footholds::Auto { radius } = footholds_rule {
            if !(radius.is_finite() && radius >= 0.0) {
                return Err(Error::Parameter {
                    name: "path.foothold_radius",
                    value: radius,
                    allowed: ">= 0 m",
                });
            }
            gait.choose_footholds(radius)?;
        }
        Ok(gait)
    }

    /// The CG, the heading and the rotation at time `t` (within the motion).
    fn body_at(&self, t: Real) -> (PathPoint, HeadingState) {
        let arc = self.body_speed * t;
        let pp = self.path.point(arc);
        let h = self.heading.at(&self.path, arc, self.body_speed, t);
        (pp, h)
    }

    /// `v` in the body frame turned by `psi`.
    fn to_body(psi: Real, v: Vec2) -> Vec2 {
        let (sn, cs) = psi.sin_cos();
        Vec2::new(cs * v.x + sn * v.y, -sn * v.x + cs * v.y)
    }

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
    /// as in the straight gait, `b(t) + R(psi(t)) (f0 - b0) + T(s) (2 - k)
    /// stroke / 3` at the landing time `t`, with `k` the leg's swing slot
    /// (gait.md "Footholds"). On a straight line with a fixed heading it is
    /// the given foothold `f0 + (n + 1) stroke T`.
    pub fn nominal_foothold(&self, i: usize, n: usize) -> Vec2 {
        let rel0 = self.start.feet[i] - self.start.body.xy();
        let advance = self.body_speed * self.params.cycle_time;
        let t_land = ((3 * n + self.slot[i] + 1) as Real * self.stage_time).min(self.duration());
        let (pp, h) = self.body_at(t_land);
        let (sn, cs) = h.psi.sin_cos();
        let rel = Vec2::new(cs * rel0.x - sn * rel0.y, sn * rel0.x + cs * rel0.y);
        let ahead = advance * (2.0 - self.slot[i] as Real) / 3.0;
        pp.p + rel + pp.tangent * ahead
    }

    /// Chooses every foothold after the start's (gait.md "Footholds").
    fn choose_footholds(&mut self, radius: Real) -> Result<(), Error> {
        use std::f64::consts::TAU;
        let end = self.duration();
        for i in 0..3 {
            let mut margins = Vec::with_capacity(self.cycles);
            for n in 0..self.cycles {
                let g = 3 * n + self.slot[i];
                let t_land = (g + 1) as Real * self.stage_time;
                // Its support period lasts until it lifts off again, after
                // the next swing's transfer.
                let t_next = (t_land + 2.0 * self.stage_time + self.transfer).min(end);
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
    pub fn foothold_margins(&self, i: usize) -> &[Real] {
        &self.foothold_margins[i]
    }

    /// Whether the trunk may turn (the heading rule is not `fixed`).
    pub fn turns(&self) -> bool {
        self.turning
    }

    /// The CG's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The trunk's heading rule.
    pub fn heading(&self) -> &Heading {
        &self.heading
    }

    /// The CG's arc length along the path at time `t`, m.
    pub fn arc_length(&self, t: Real) -> Real {
        self.body_speed * t
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The parameters.
    pub fn params(&self) -> &GaitParams {
        &self.params
    }

    /// The branch each leg keeps.
    pub fn branches(&self) -> [Branch; 3] {
        self.branches
    }

    /// The number of cycles.
    pub fn cycles(&self) -> usize {
        self.cycles
    }

    /// The duration of one stage, s.
    pub fn stage_time(&self) -> Real {
        self.stage_time
    }

    /// The end of the motion, s.
    pub fn duration(&self) -> Real {
        self.params.cycle_time * self.cycles as Real
    }

    /// The swing foot's path profile (distance along the path, m).
    pub fn swing_profile(&self) -> &Lspb {
        &self.swing_path
    }

    /// The joint profile of leg `i` (index), joint `j` (0, 1) in stage `k`
    /// (0..3) of the `paper` mode.
    pub fn joint_profile(&self, k: usize, i: usize, j: usize) -> &Lspb {
        &self.joint_paths[k % 3][i][j]
    }

    /// The IK poses at the stage boundaries `k = 0..=3` of a cycle (Table 2's
    /// rows), per leg.
    pub fn boundary_poses(&self) -> &[[JointAngles; 3]; 4] {
        &self.boundary
    }

    /// Which stage `t` falls in (global index) and the time into it.
    fn locate(&self, t: Real) -> Result<(usize, Real), Error> {
        let end = self.duration();
        if !(t.is_finite() && t >= 0.0 && t <= end * (1.0 + 1e-12)) {
            return Err(Error::Time { t, end });
        }
        let last = 3 * self.cycles - 1;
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
        let (c, k) = (s / 3, s % 3);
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
        let (c, k) = (s / 3, s % 3);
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
        let landed = self.params.swing_order[(k + 2) % 3];
        let ramp = if tau < self.transfer {
            Some(smoothstep(tau / self.transfer))
        } else {
            None
        };
        // The time into the swing (negative before lift-off).
        let swing_tau = tau - self.transfer;
        for i in 0..3 {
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

    /// The load-transfer time at the start of each stage, s (0: none).
    pub fn transfer_time(&self) -> Real {
        self.transfer
    }

    /// The duration of a swing, `stage_time - transfer_time`, s.
    pub fn swing_time(&self) -> Real {
        self.swing_time
    }

    /// Checks one sample against the workspace rule and the branch of each leg.
    pub fn check_sample(&self, s: &GaitSample) -> Result<(), Error> {
        for (i, st) in s.legs.iter().enumerate() {
            self.robot
                .check_pose(i, st.pose.q)
                .map_err(|cause| Error::Pose {
                    leg: i + 1,
                    time: s.t,
                    cause,
                })?;
            if Branch::of(st.pose.q) != self.branches[i] {
                return Err(Error::BranchFlip {
                    leg: i + 1,
                    time: s.t,
                    knee: st.pose.q[1],
                    branch: self.branches[i],
                });
            }
        }
        Ok(())
    }

    /// Samples the whole motion every `dt` s (and at its end) and checks every
    /// pose: reach, joint limits, singularity margin, overlap, branch.
    /// Returns the number of samples checked.
    pub fn check(&self, dt: Real) -> Result<usize, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Parameter {
                name: "dt",
                value: dt,
                allowed: "> 0 s",
            });
        }
        let steps = (self.duration() / dt).ceil();
        if !steps.is_finite() || steps > MAX_CHECK_STEPS {
            return Err(Error::Parameter {
                name: "dt",
                value: dt,
                allowed: "at most 1e9 steps over the motion (duration / dt)",
            });
        }
        let n = steps as usize;
        let mut s = GaitSample::default();
        for k in 0..=n {
            let t = (k as Real * dt).min(self.duration());
            self.sample(t, &mut s)
                .and_then(|()| self.check_sample(&s))
                .map_err(|cause| self.on_path(t, cause))?;
        }
        Ok(n + 1)
    }

    /// `cause` with the arc length at `t` when the gait follows a `[path]`.
    fn on_path(&self, t: Real, cause: Error) -> Error {
        if self.params.path.is_some() {
            Error::OnPath {
                s: self.arc_length(t),
                cause: Box::new(cause),
            }
        } else {
            cause
        }
    }

    /// The number of whole cycles a gait with `params` runs by default: the
    /// cycles a finite path holds (its length over the stroke, rounded
    /// down, at least 1); on the spot, the cycles that cover a heading
    /// schedule in time; 1 otherwise; at most [`MAX_PLANNED_CYCLES`].
    pub fn planned_cycles(params: &GaitParams) -> usize {
        let Some(plan) = &params.path else {
            return 1;
        };
        let n = if plan.path.kind() == tripod_path::Kind::Spot {
            match &plan.heading {
                Heading::Schedule {
                    along: Along::Time,
                    points,
                } => points
                    .last()
                    .map_or(1.0, |p| (p.0 / params.cycle_time).ceil()),
                _ => 1.0,
            }
        } else if plan.path.length().is_finite() {
            (plan.path.length() / params.stroke * (1.0 + 1e-9)).floor()
        } else {
            1.0
        };
        if n.is_finite() {
            (n as usize).clamp(1, MAX_PLANNED_CYCLES)
        } else {
            1
        }
    }
}

/// The load-transfer profile `3 u^2 - 2 u^3` for `u` in `[0, 1]`: 0 and 1 at
/// the ends with zero slope there (C1), largest slope 1.5 at `u = 1/2`.
pub fn smoothstep(u: Real) -> Real {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}
