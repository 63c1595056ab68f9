//! The planned gait ([`Gait`]): its parameters checked, the stage-boundary
//! IK poses (Table 2's rows), the joint and swing profiles, the given
//! footholds ([`Gait::new`]), what it was planned with, and the default
//! number of cycles ([`Gait::planned_cycles`]).

use crate::{Along, Error, Footholds, GaitMode, GaitParams, Heading, Path, Real, Start, Vec2};
use tripod_geometry::LEGS;
use tripod_kinematics::{Branch, JointAngles, Robot};
use tripod_trajectory::Lspb;

/// A planned gait over a whole number of cycles.
#[derive(Debug, Clone)]
pub struct Gait {
    pub(crate) robot: Robot,
    pub(crate) params: GaitParams,
    pub(crate) start: Start,
    pub(crate) cycles: usize,
    pub(crate) branches: [Branch; LEGS],
    pub(crate) stage_time: Real,
    /// The load-transfer time at the start of each stage, s.
    pub(crate) transfer: Real,
    /// The time a swing lasts: `stage_time - transfer`, s.
    pub(crate) swing_time: Real,
    /// The slot (stage) in which each leg swings.
    pub(crate) slot: [usize; LEGS],
    /// The swing foot's distance along its path in a stage.
    pub(crate) swing_path: Lspb,
    /// Joint profiles per stage, leg and joint (the `paper` mode); a stage is
    /// one leg's swing, so there are `LEGS` stages.
    pub(crate) joint_paths: [[[Lspb; 2]; LEGS]; LEGS],
    /// IK poses at the `LEGS + 1` stage boundaries of a cycle.
    pub(crate) boundary: [[JointAngles; LEGS]; LEGS + 1],
    /// The CG's path.
    pub(crate) path: Path,
    /// The trunk's heading along it.
    pub(crate) heading: Heading,
    /// Whether the heading is not identically zero.
    pub(crate) turning: bool,
    /// The CG's speed along the path, m/s (0 on the spot).
    pub(crate) body_speed: Real,
    /// Footholds of each leg: the start's foot, then one per swing.
    pub(crate) footholds: [Vec<Vec2>; LEGS],
    /// Each swing's unit direction and its distance profile, per leg.
    pub(crate) swings: [Vec<(Vec2, Lspb)>; LEGS],
    /// The smallest workspace margin of each chosen foothold over its
    /// swing and support period (auto footholds only), m.
    pub(crate) foothold_margins: [Vec<Real>; LEGS],
}

/// The most cycles [`Gait::planned_cycles`] gives (a longer path is
/// checked over its first 10000 cycles).
pub const MAX_PLANNED_CYCLES: usize = 10_000;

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
        let mut seen = [false; LEGS];
        for &l in &p.swing_order {
            if l >= LEGS || seen[l] {
                return Err(Error::Parameter {
                    name: "gait.swing_order",
                    value: l as Real + 1.0,
                    allowed: "a permutation of legs 1, 2, 3",
                });
            }
            seen[l] = true;
        }
        let mut slot = [0; LEGS];
        for (k, &l) in p.swing_order.iter().enumerate() {
            slot[l] = k;
        }
        // One stage per leg: each stage is one leg's swing.
        let stage_time = p.cycle_time / LEGS as Real;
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
        let mut branches = [Branch::Positive; LEGS];
        for (i, b) in branches.iter_mut().enumerate() {
            *b = robot
                .select_branch(i, rel0(i), start.branches[i])
                .map_err(|cause| Error::Pose {
                    leg: i + 1,
                    time: 0.0,
                    cause,
                })?;
        }
        let mut boundary = [[[0.0; 2]; LEGS]; LEGS + 1];
        for (k, row) in boundary.iter_mut().enumerate() {
            for (i, q) in row.iter_mut().enumerate() {
                let stepped = if slot[i] < k { p.stroke } else { 0.0 };
                let body_shift = p.stroke * k as Real / LEGS as Real;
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
        let mut joint_paths = [[[swing_path; 2]; LEGS]; LEGS];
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
        let footholds: [Vec<Vec2>; LEGS] = std::array::from_fn(|i| {
            (0..=cycles)
                .map(|n| start.feet[i] + line_dir * (p.stroke * n as Real))
                .collect()
        });
        let swings: [Vec<(Vec2, Lspb)>; LEGS] =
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
    pub fn branches(&self) -> [Branch; LEGS] {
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
    /// (0..LEGS) of the `paper` mode.
    pub fn joint_profile(&self, k: usize, i: usize, j: usize) -> &Lspb {
        &self.joint_paths[k % LEGS][i][j]
    }

    /// The IK poses at the stage boundaries `k = 0..=LEGS` of a cycle (Table 2's
    /// rows), per leg.
    pub fn boundary_poses(&self) -> &[[JointAngles; LEGS]; LEGS + 1] {
        &self.boundary
    }

    /// The load-transfer time at the start of each stage, s (0: none).
    pub fn transfer_time(&self) -> Real {
        self.transfer
    }

    /// The duration of a swing, `stage_time - transfer_time`, s.
    pub fn swing_time(&self) -> Real {
        self.swing_time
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
