//! The trunk with its three legs: whole-robot FK, the workspace rule and
//! branch selection.

use crate::{Branch, Error, JointAngles, JointRates, Leg, LegPose};
use tripod_geometry::{LEGS, Named, Real, Vec2, Vec3, cross};

/// Which point of a leg a check is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkPoint {
    /// The knee (end of link 1).
    Knee,
    /// The foot (end of link 2).
    Foot,
}

impl std::fmt::Display for LinkPoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LinkPoint::Knee => "knee",
            LinkPoint::Foot => "foot",
        })
    }
}

/// The rules that keep a pose clear of trouble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceRule {
    /// Least distance of the knee and foot from the leg's sector boundaries
    /// and from the trunk's side, m.
    pub clearance: Real,
    /// Least angle of the knee from straight (0) and from folded (pi), rad.
    pub singularity_margin: Real,
}

/// How a leg's IK branch is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BranchChoice {
    /// This branch, or an error if it is infeasible.
    Fixed(Branch),
    /// The rule of [`Robot::select_branch`].
    Auto,
}

impl Named for BranchChoice {
    const ALL: &'static [Self] = &[
        BranchChoice::Fixed(Branch::Positive),
        BranchChoice::Fixed(Branch::Negative),
        BranchChoice::Auto,
    ];
    const WHAT: &'static str = "branch choice";
    /// `positive`, `negative` or `auto`, as in configs.
    fn name(&self) -> &'static str {
        match self {
            BranchChoice::Fixed(b) => b.name(),
            BranchChoice::Auto => "auto",
        }
    }
}
tripod_geometry::named_str_impls!(BranchChoice);

#[derive(Debug, Clone, PartialEq)]
struct Sector {
    /// Unit vector along the clockwise boundary.
    cw: Vec2,
    /// Unit vector along the counter-clockwise boundary.
    ccw: Vec2,
    /// The neighbour across the clockwise boundary (index).
    cw_leg: usize,
    /// The neighbour across the counter-clockwise boundary (index).
    ccw_leg: usize,
}

/// The trunk and its three legs.
///
/// # Frames
/// Leg quantities are in the body frame `{B}` (origin at the centroid, axes
/// parallel to the world's: the trunk translates without turning). World
/// quantities (`RobotPose`) are in the wall's frame `{W}`: x, y in the wall,
/// z out of it, the wall at `z = 0`.
///
/// # Workspace rule
/// Each leg owns the sector of the plane between the bisectors of its
/// mounting direction and its neighbours'. A pose is feasible when the joints
/// are within their limits, the knee is at least `singularity_margin` from
/// straight and folded, and the knee and foot lie inside the leg's sector and
/// outside the trunk's side, each by at least `clearance`. Sectors are convex
/// and links are straight, so the whole leg then stays in its sector: legs
/// cannot overlap, whatever the other legs do.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    legs: [Leg; LEGS],
    workspace: WorkspaceRule,
    sectors: [Sector; LEGS],
}

/// The whole robot's points in the world frame, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotPose {
    /// The CG (trunk centroid).
    pub body: Vec3,
    /// The hips.
    pub hips: [Vec3; LEGS],
    /// The knees.
    pub knees: [Vec3; LEGS],
    /// The feet (on the wall when the body is at height `h`).
    pub feet: [Vec3; LEGS],
}

/// A leg's reachable region on one branch, sampled on a grid in the body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachableRegion {
    /// The leg, 1-based.
    pub leg: usize,
    /// The branch.
    pub branch: Branch,
    /// Cell centres along x, m.
    pub xs: Vec<Real>,
    /// Cell centres along y, m.
    pub ys: Vec<Real>,
    /// `reachable[iy * xs.len() + ix]`: whether the cell centre is a feasible foot.
    pub reachable: Vec<bool>,
}

impl ReachableRegion {
    /// The feasible cell centres, m.
    pub fn points(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.reachable
            .iter()
            .enumerate()
            .filter(|(_, r)| **r)
            .map(|(k, _)| Vec2::new(self.xs[k % self.xs.len()], self.ys[k / self.xs.len()]))
    }

    /// The fraction of cells that are feasible.
    pub fn fill(&self) -> Real {
        self.reachable.iter().filter(|r| **r).count() as Real / self.reachable.len().max(1) as Real
    }
}

impl Robot {
    /// A robot from its legs (index 0 is leg 1) and workspace rule.
    ///
    /// Fails when the mounting angles are not distinct or a leg's sector is
    /// not narrower than 180 deg, or the workspace margins are negative.
    pub fn new(legs: [Leg; LEGS], workspace: WorkspaceRule) -> Result<Self, Error> {
        use std::f64::consts::{PI, TAU};
        if !(workspace.clearance.is_finite() && workspace.clearance >= 0.0) {
            return Err(Error::WorkspaceRule {
                name: "clearance",
                value: workspace.clearance,
                allowed: ">= 0 m",
            });
        }
        if !(workspace.singularity_margin.is_finite()
            && workspace.singularity_margin >= 0.0
            && workspace.singularity_margin < PI / 2.0)
        {
            return Err(Error::WorkspaceRule {
                name: "singularity_margin",
                value: workspace.singularity_margin,
                allowed: "0 <= margin < 90 deg",
            });
        }
        let angle = |i: usize| legs[i].params().mount.rem_euclid(TAU);
        let gaps: [(Real, usize, Real, usize); LEGS] = std::array::from_fn(|i| {
            // Gaps to the next leg counter-clockwise and clockwise.
            let (mut ccw_gap, mut ccw_leg, mut cw_gap, mut cw_leg) = (TAU, i, TAU, i);
            for j in (0..LEGS).filter(|&j| j != i) {
                let g = (angle(j) - angle(i)).rem_euclid(TAU);
                if g < ccw_gap {
                    ccw_gap = g;
                    ccw_leg = j;
                }
                let g = (angle(i) - angle(j)).rem_euclid(TAU);
                if g < cw_gap {
                    cw_gap = g;
                    cw_leg = j;
                }
            }
            (ccw_gap, ccw_leg, cw_gap, cw_leg)
        });
        let mut out = Vec::with_capacity(LEGS);
        for (i, &(ccw_gap, ccw_leg, cw_gap, cw_leg)) in gaps.iter().enumerate() {
            // Every gap between neighbouring mounts under 180 deg: the side
            // lines then close a triangle around the centroid, and every
            // sector (half of each adjacent gap) is convex.
            if ccw_gap < 1e-9 || cw_gap < 1e-9 || ccw_gap > PI - 1e-6 || cw_gap > PI - 1e-6 {
                return Err(Error::Parameter {
                    leg: i + 1,
                    name: "mount",
                    value: legs[i].params().mount,
                    allowed: "distinct mounting angles, less than 180 deg between neighbours",
                });
            }
            let m = legs[i].params().mount;
            let a_ccw = m + ccw_gap / 2.0;
            let a_cw = m - cw_gap / 2.0;
            out.push(Sector {
                cw: Vec2::new(a_cw.cos(), a_cw.sin()),
                ccw: Vec2::new(a_ccw.cos(), a_ccw.sin()),
                cw_leg,
                ccw_leg,
            });
        }
        let sectors: [Sector; LEGS] = out.try_into().expect("one sector per leg");
        Ok(Self {
            legs,
            workspace,
            sectors,
        })
    }

    /// The legs; index 0 is leg 1.
    pub fn legs(&self) -> &[Leg; LEGS] {
        &self.legs
    }

    /// The workspace rule.
    pub fn workspace_rule(&self) -> &WorkspaceRule {
        &self.workspace
    }

    /// The trunk's corners in the body frame, m: where adjacent legs' side
    /// lines meet (an equilateral triangle of side `a` for the paper's robot).
    pub fn trunk_corners(&self) -> [Vec2; LEGS] {
        std::array::from_fn(|i| {
            let j = self.sectors[i].ccw_leg;
            let (ni, nj) = (self.legs[i].mount_dir(), self.legs[j].mount_dir());
            let (ri, rj) = (
                self.legs[i].params().hip_offset,
                self.legs[j].params().hip_offset,
            );
            // Solve ni . p = ri, nj . p = rj.
            let det = cross(ni, nj);
            Vec2::new((ri * nj.y - rj * ni.y) / det, (ni.x * rj - nj.x * ri) / det)
        })
    }

    /// Signed distances of `p` (body frame) inside leg `i`'s sector from its
    /// clockwise and counter-clockwise boundaries, m.
    fn sector_distances(&self, i: usize, p: Vec2) -> (Real, Real) {
        let s = &self.sectors[i];
        (cross(s.cw, p), cross(p, s.ccw))
    }

    /// The least clearance of the knee and foot of leg `i` (index) at `q`
    /// from its sector boundaries and the trunk, m (negative: violated).
    pub fn clearance_of(&self, i: usize, q: JointAngles) -> Real {
        let leg = &self.legs[i];
        [leg.knee(q), leg.foot(q)]
            .into_iter()
            .map(|p| {
                let (a, b) = self.sector_distances(i, p);
                let t = leg.mount_dir().dot(&p) - leg.params().hip_offset;
                a.min(b).min(t)
            })
            .fold(Real::INFINITY, Real::min)
    }

    /// Checks the pose `q` of leg `i` (index 0..LEGS) against the workspace rule.
    pub fn check_pose(&self, i: usize, q: JointAngles) -> Result<(), Error> {
        use std::f64::consts::PI;
        let leg = &self.legs[i];
        let id = leg.id();
        leg.check_limits(q)?;
        let from_singular = q[1].abs().min(PI - q[1].abs());
        if from_singular < self.workspace.singularity_margin {
            return Err(Error::Singular {
                leg: id,
                knee: q[1],
                margin: self.workspace.singularity_margin,
            });
        }
        let c = self.workspace.clearance;
        for (point, p) in [
            (crate::LinkPoint::Knee, leg.knee(q)),
            (crate::LinkPoint::Foot, leg.foot(q)),
        ] {
            let t = leg.mount_dir().dot(&p) - leg.params().hip_offset;
            if t < c {
                return Err(Error::Trunk {
                    leg: id,
                    point,
                    distance: t,
                    clearance: c,
                });
            }
            let (cw, ccw) = self.sector_distances(i, p);
            let s = &self.sectors[i];
            if cw < c {
                return Err(Error::Overlap {
                    leg: id,
                    point,
                    neighbour: s.cw_leg + 1,
                    distance: cw,
                    clearance: c,
                });
            }
            if ccw < c {
                return Err(Error::Overlap {
                    leg: id,
                    point,
                    neighbour: s.ccw_leg + 1,
                    distance: ccw,
                    clearance: c,
                });
            }
        }
        Ok(())
    }

    /// The joint angles of leg `i` (index) for a foot at `body_p_foot` on
    /// `branch`, if that pose is feasible; the first failed check otherwise.
    pub fn solve(&self, i: usize, body_p_foot: Vec2, branch: Branch) -> Result<JointAngles, Error> {
        let q = self.legs[i].ik_branch(body_p_foot, branch)?;
        self.check_pose(i, q)?;
        Ok(q)
    }

    /// [`Leg::joint_rates`] of leg `i` (index): the joint speeds and
    /// accelerations for a foot moving at `body_v_foot` (m/s) with
    /// acceleration `body_a_foot` (m/s^2) relative to the trunk.
    ///
    /// Fails with [`Error::Singular`] (with this robot's singularity margin)
    /// where the leg's Jacobian is singular.
    pub fn joint_rates(
        &self,
        i: usize,
        pose: &LegPose,
        body_v_foot: Vec2,
        body_a_foot: Vec2,
    ) -> Result<JointRates, Error> {
        let leg = &self.legs[i];
        leg.joint_rates(pose, body_v_foot, body_a_foot)
            .ok_or(Error::Singular {
                leg: leg.id(),
                knee: pose.q[1],
                margin: self.workspace.singularity_margin,
            })
    }

    /// The smallest slack of leg `i`'s (index) workspace rule for a foot at
    /// `body_p_foot` on `branch`, in metres (negative: a rule is broken).
    ///
    /// The minimum of: the reach slack (hip-to-foot distance from both
    /// edges of the reach annulus); each joint's slack from its limits, in
    /// rad times a lever (the hip: the hip-to-foot distance; the knee:
    /// `L2`), so that it is roughly how far the foot may move before the
    /// limit; the knee's slack beyond the singularity margin times `L2`;
    /// the clearance of knee and foot beyond `clearance`
    /// ([`Robot::clearance_of`]). A foot whose margin is `>= 0` passes
    /// [`Robot::check_pose`]; one with a margin `< 0` fails it. Used to
    /// choose footholds (gait.md "Footholds").
    pub fn margin(&self, i: usize, body_p_foot: Vec2, branch: Branch) -> Real {
        use std::f64::consts::PI;
        let leg = &self.legs[i];
        let (rmin, rmax) = leg.reach();
        let dist = (body_p_foot - leg.hip()).norm();
        if !dist.is_finite() {
            return Real::NEG_INFINITY;
        }
        let reach = (dist - rmin).min(rmax - dist);
        let Ok(q) = leg.ik_branch(body_p_foot, branch) else {
            return reach.min(0.0) - Real::EPSILON;
        };
        let lever = [dist, leg.params().l2];
        let mut m = reach;
        for j in 0..2 {
            let lim = leg.params().limits[j];
            m = m.min((q[j] - lim.min).min(lim.max - q[j]) * lever[j]);
        }
        let from_singular = q[1].abs().min(PI - q[1].abs());
        m = m.min((from_singular - self.workspace.singularity_margin) * leg.params().l2);
        m.min(self.clearance_of(i, q) - self.workspace.clearance)
    }

    /// Whether leg `i` (index) can put its foot at `body_p_foot` on `branch`.
    pub fn is_reachable(&self, i: usize, body_p_foot: Vec2, branch: Branch) -> bool {
        self.solve(i, body_p_foot, branch).is_ok()
    }

    /// Chooses the branch of leg `i` (index) for a foot at `body_p_foot`.
    ///
    /// The rule for [`BranchChoice::Auto`]: of the branches whose pose is
    /// feasible, the one whose knee and foot keep the larger clearance from the
    /// trunk and the neighbouring sectors ([`Robot::clearance_of`]); on a tie
    /// (within 1e-12 m) `Positive`. Fails with [`Error::NoFeasibleBranch`]
    /// when neither is feasible, or with the check that fails for a fixed branch.
    pub fn select_branch(
        &self,
        i: usize,
        body_p_foot: Vec2,
        choice: BranchChoice,
    ) -> Result<Branch, Error> {
        match choice {
            BranchChoice::Fixed(b) => self.solve(i, body_p_foot, b).map(|_| b),
            BranchChoice::Auto => {
                let pos = self.solve(i, body_p_foot, Branch::Positive);
                let neg = self.solve(i, body_p_foot, Branch::Negative);
                match (pos, neg) {
                    (Ok(qp), Ok(qn)) => {
                        if self.clearance_of(i, qn) > self.clearance_of(i, qp) + 1e-12 {
                            Ok(Branch::Negative)
                        } else {
                            Ok(Branch::Positive)
                        }
                    }
                    (Ok(_), Err(_)) => Ok(Branch::Positive),
                    (Err(_), Ok(_)) => Ok(Branch::Negative),
                    (Err(p), Err(n)) => Err(Error::NoFeasibleBranch {
                        leg: self.legs[i].id(),
                        positive: Box::new(p),
                        negative: Box::new(n),
                    }),
                }
            }
        }
    }

    /// Whole-robot forward kinematics: the CG at `world_p_body` and the
    /// joint angles of the three legs give every point in the world frame.
    pub fn pose(&self, world_p_body: Vec3, q: &[JointAngles; LEGS]) -> RobotPose {
        let lift = |p: Vec2, z: Real| Vec3::new(world_p_body.x + p.x, world_p_body.y + p.y, z);
        let z = world_p_body.z;
        RobotPose {
            body: world_p_body,
            hips: std::array::from_fn(|i| lift(self.legs[i].hip(), z)),
            knees: std::array::from_fn(|i| lift(self.legs[i].knee(q[i]), z)),
            feet: std::array::from_fn(|i| {
                lift(self.legs[i].foot(q[i]), z - self.legs[i].params().height)
            }),
        }
    }

    /// [`Robot::pose`] for a trunk turned by `heading` (rad, about the wall
    /// normal, counterclockwise seen from outside the wall): every body-frame
    /// point is rotated by `heading` before it is placed at `world_p_body`.
    pub fn pose_turned(
        &self,
        world_p_body: Vec3,
        heading: Real,
        q: &[JointAngles; LEGS],
    ) -> RobotPose {
        if heading == 0.0 {
            return self.pose(world_p_body, q);
        }
        let (sn, cs) = heading.sin_cos();
        let lift = |p: Vec2, z: Real| {
            Vec3::new(
                world_p_body.x + cs * p.x - sn * p.y,
                world_p_body.y + sn * p.x + cs * p.y,
                z,
            )
        };
        let z = world_p_body.z;
        RobotPose {
            body: world_p_body,
            hips: std::array::from_fn(|i| lift(self.legs[i].hip(), z)),
            knees: std::array::from_fn(|i| lift(self.legs[i].knee(q[i]), z)),
            feet: std::array::from_fn(|i| {
                lift(self.legs[i].foot(q[i]), z - self.legs[i].params().height)
            }),
        }
    }

    /// Leg `i`'s (index) reachable region on `branch`, sampled on an
    /// `n x n` grid (`n >= 2`) over the square around the hip that holds
    /// the reach annulus.
    pub fn reachable_region(&self, i: usize, branch: Branch, n: usize) -> ReachableRegion {
        let n = n.max(2);
        let leg = &self.legs[i];
        let (_, max) = leg.reach();
        let c = leg.hip();
        let axis = |c: Real| -> Vec<Real> {
            (0..n)
                .map(|k| c - max + (2.0 * max) * (k as Real + 0.5) / n as Real)
                .collect()
        };
        let (xs, ys) = (axis(c.x), axis(c.y));
        let mut reachable = Vec::with_capacity(n * n);
        for &y in &ys {
            for &x in &xs {
                reachable.push(self.is_reachable(i, Vec2::new(x, y), branch));
            }
        }
        ReachableRegion {
            leg: leg.id(),
            branch,
            xs,
            ys,
            reachable,
        }
    }
}
