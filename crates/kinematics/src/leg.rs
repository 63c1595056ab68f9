//! One leg: eq. (1) forward kinematics, eqs. (2)-(3) inverse kinematics.

use crate::Error;
use tripod_geometry::{Chain, Matrix2, Real, Vec2, Vec3, leg_chain, wrap_angle};

/// Joint angles of one leg, `[theta2, theta3]` (hip, knee), rad.
pub type JointAngles = [Real; 2];

/// The closed interval a joint may move in, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Lower limit, rad.
    pub min: Real,
    /// Upper limit, rad.
    pub max: Real,
}

impl JointLimit {
    /// `[-half_range, half_range]`, rad.
    pub fn symmetric(half_range: Real) -> Self {
        Self {
            min: -half_range,
            max: half_range,
        }
    }

    /// Whether `q` (rad) lies within the limits.
    pub fn contains(&self, q: Real) -> bool {
        q >= self.min && q <= self.max
    }
}

/// The two inverse-kinematics solutions, named by the sign of the knee angle
/// `theta3`.
///
/// Seen from outside the wall (z toward the viewer), `Positive` bends the
/// knee counter-clockwise from link 1 to link 2 (`0 < theta3 < pi`), and
/// `Negative` clockwise (`-pi < theta3 < 0`). At the edge of the reach
/// annulus the two coincide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Branch {
    /// `theta3 >= 0` (the paper's `theta31`, `atan2(s3, c3)`).
    Positive,
    /// `theta3 <= 0` (the paper's `theta32`, `atan2(-s3, c3)`).
    Negative,
}

impl Branch {
    /// Both branches, `Positive` first.
    pub const BOTH: [Branch; 2] = [Branch::Positive, Branch::Negative];

    /// The branch's name as written in configs and output: `positive` or `negative`.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Positive => "positive",
            Branch::Negative => "negative",
        }
    }

    /// The sign of `theta3` on this branch, `+1` or `-1`.
    pub fn sign(self) -> Real {
        match self {
            Branch::Positive => 1.0,
            Branch::Negative => -1.0,
        }
    }

    /// The branch a knee angle lies on (`Positive` for `theta3 >= 0`).
    pub fn of(q: JointAngles) -> Self {
        if q[1] >= 0.0 {
            Branch::Positive
        } else {
            Branch::Negative
        }
    }
}

impl std::fmt::Display for Branch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One IK solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// The branch it lies on.
    pub branch: Branch,
    /// Joint angles `[theta2, theta3]`, rad, in `(-pi, pi]`.
    pub q: JointAngles,
}

/// The parameters of one leg (Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegParams {
    /// The leg's number, 1-based, used in messages.
    pub id: usize,
    /// Mounting angle `theta1` of the hip's direction from the body x axis, rad.
    pub mount: Real,
    /// Distance from the centroid to the hip, m (the paper's `a / (2 sqrt 3)`).
    pub hip_offset: Real,
    /// Link 1 length `L1` (hip to knee), m.
    pub l1: Real,
    /// Link 2 length `L2` (knee to foot), m.
    pub l2: Real,
    /// Height `h` of the trunk above the wall, m (the foot is at `z = -h`).
    pub height: Real,
    /// Limits of `[theta2, theta3]`, rad.
    pub limits: [JointLimit; 2],
}

/// One leg, validated, with its trigonometry cached.
///
/// # Frames
/// Positions are in the body frame `{B}`: origin at the trunk's centroid
/// (the CG), x and y in the wall's plane, z out of the wall.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    p: LegParams,
    body_p_hip: Vec2,
    cos1: Real,
    sin1: Real,
}

impl Leg {
    /// Validates the parameters: finite, positive lengths and height, limits
    /// `min < max` within `[-pi, pi]`.
    pub fn new(p: LegParams) -> Result<Self, Error> {
        let leg = p.id;
        let check_pos = |name, value: Real| {
            if !value.is_finite() {
                Err(Error::NotFinite { leg, name })
            } else if value <= 0.0 {
                Err(Error::Parameter {
                    leg,
                    name,
                    value,
                    allowed: "> 0",
                })
            } else {
                Ok(())
            }
        };
        check_pos("l1", p.l1)?;
        check_pos("l2", p.l2)?;
        check_pos("height", p.height)?;
        if !p.hip_offset.is_finite() {
            return Err(Error::NotFinite {
                leg,
                name: "hip_offset",
            });
        }
        if p.hip_offset < 0.0 {
            return Err(Error::Parameter {
                leg,
                name: "hip_offset",
                value: p.hip_offset,
                allowed: ">= 0",
            });
        }
        if !p.mount.is_finite() {
            return Err(Error::NotFinite { leg, name: "mount" });
        }
        for (j, (name, lim)) in [
            ("joint 1 limits", p.limits[0]),
            ("joint 2 limits", p.limits[1]),
        ]
        .into_iter()
        .enumerate()
        {
            if !(lim.min.is_finite() && lim.max.is_finite()) {
                return Err(Error::NotFinite { leg, name });
            }
            if lim.min < -std::f64::consts::PI
                || lim.max > std::f64::consts::PI
                || lim.min >= lim.max
            {
                return Err(Error::Limits {
                    leg,
                    joint: j + 1,
                    min: lim.min,
                    max: lim.max,
                });
            }
        }
        let (sin1, cos1) = p.mount.sin_cos();
        Ok(Self {
            p,
            body_p_hip: Vec2::new(cos1, sin1) * p.hip_offset,
            cos1,
            sin1,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &LegParams {
        &self.p
    }

    /// The leg's number, 1-based.
    pub fn id(&self) -> usize {
        self.p.id
    }

    /// The generic D-H chain of Table 1 for this leg (for cross-checks and
    /// generic algorithms; the closed forms here do not use it).
    pub fn chain(&self) -> Chain {
        leg_chain(
            self.p.mount,
            self.p.hip_offset,
            self.p.l1,
            self.p.l2,
            self.p.height,
        )
    }

    /// The reach annulus `[|L1 - L2|, L1 + L2]` of hip-to-foot distances, m.
    pub fn reach(&self) -> (Real, Real) {
        ((self.p.l1 - self.p.l2).abs(), self.p.l1 + self.p.l2)
    }

    /// The hip (joint 1 axis) in the body frame, m.
    pub fn hip(&self) -> Vec2 {
        self.body_p_hip
    }

    /// The unit mounting direction in the body frame.
    pub fn mount_dir(&self) -> Vec2 {
        Vec2::new(self.cos1, self.sin1)
    }

    /// The knee (joint 2 axis) in the body frame, m.
    pub fn knee(&self, q: JointAngles) -> Vec2 {
        let a = self.p.mount + q[0];
        self.body_p_hip + Vec2::new(a.cos(), a.sin()) * self.p.l1
    }

    /// Eq. (1): the foot in the body frame, `(p_x, p_y)`, m.
    pub fn foot(&self, q: JointAngles) -> Vec2 {
        let a12 = self.p.mount + q[0];
        let a123 = a12 + q[1];
        let (s12, c12) = a12.sin_cos();
        let (s123, c123) = a123.sin_cos();
        self.body_p_hip
            + Vec2::new(
                self.p.l1 * c12 + self.p.l2 * c123,
                self.p.l1 * s12 + self.p.l2 * s123,
            )
    }

    /// Eq. (1) in space: the foot in the body frame with `p_z = -h`, m.
    pub fn foot3(&self, q: JointAngles) -> Vec3 {
        let f = self.foot(q);
        Vec3::new(f.x, f.y, -self.p.height)
    }

    /// The planar Jacobian `d foot / d q` (m/rad), columns `[hip, knee]`.
    pub fn jacobian(&self, q: JointAngles) -> Matrix2 {
        let a12 = self.p.mount + q[0];
        let a123 = a12 + q[1];
        let (s12, c12) = a12.sin_cos();
        let (s123, c123) = a123.sin_cos();
        let (l1, l2) = (self.p.l1, self.p.l2);
        Matrix2::new(
            -l1 * s12 - l2 * s123,
            -l2 * s123,
            l1 * c12 + l2 * c123,
            l2 * c123,
        )
    }

    /// The time derivative of [`Leg::jacobian`] at joint speeds `qd` (m/s per rad).
    pub fn jacobian_dot(&self, q: JointAngles, qd: [Real; 2]) -> Matrix2 {
        let a12 = self.p.mount + q[0];
        let a123 = a12 + q[1];
        let (s12, c12) = a12.sin_cos();
        let (s123, c123) = a123.sin_cos();
        let (l1, l2) = (self.p.l1, self.p.l2);
        let w12 = qd[0];
        let w123 = qd[0] + qd[1];
        Matrix2::new(
            -l1 * c12 * w12 - l2 * c123 * w123,
            -l2 * c123 * w123,
            -l1 * s12 * w12 - l2 * s123 * w123,
            -l2 * s123 * w123,
        )
    }

    /// Eqs. (2)-(3): both IK solutions for a foot at `body_p_foot` (m, body
    /// frame), `Positive` first. Joint limits are not applied here (see
    /// [`Leg::check_limits`] and [`crate::Robot::check_pose`]).
    ///
    /// Fails with [`Error::Unreachable`] when the hip-to-foot distance is
    /// outside the reach annulus, and [`Error::NotFinite`] for a NaN target.
    pub fn ik(&self, body_p_foot: Vec2) -> Result<[IkSolution; 2], Error> {
        let (c3, s3, base) = self.ik_common(body_p_foot)?;
        Ok(Branch::BOTH.map(|branch| IkSolution {
            branch,
            q: self.ik_finish(c3, branch.sign() * s3, base),
        }))
    }

    /// The IK solution on one branch (see [`Leg::ik`]).
    pub fn ik_branch(&self, body_p_foot: Vec2, branch: Branch) -> Result<JointAngles, Error> {
        let (c3, s3, base) = self.ik_common(body_p_foot)?;
        Ok(self.ik_finish(c3, branch.sign() * s3, base))
    }

    fn ik_common(&self, body_p_foot: Vec2) -> Result<(Real, Real, Real), Error> {
        if !(body_p_foot.x.is_finite() && body_p_foot.y.is_finite()) {
            return Err(Error::NotFinite {
                leg: self.p.id,
                name: "foot target",
            });
        }
        let (l1, l2) = (self.p.l1, self.p.l2);
        let d = body_p_foot - self.body_p_hip;
        let dist2 = d.norm_squared();
        let (min, max) = self.reach();
        // Round-off on the annulus' edge is not a miss.
        let tol = 1e-12 * max;
        let dist = dist2.sqrt();
        if dist > max + tol || dist < min - tol {
            return Err(Error::Unreachable {
                leg: self.p.id,
                distance: dist,
                min,
                max,
            });
        }
        // Eq. (2), c3 = (|d|^2 - L1^2 - L2^2) / (2 L1 L2), evaluated through
        // its factored complements so that neither edge of the annulus
        // cancels digits:
        //   1 - c3 = (L1 + L2 - d)(L1 + L2 + d) / (2 L1 L2)
        //   1 + c3 = (d - |L1 - L2|)(d + |L1 - L2|) / (2 L1 L2)
        let two_l1l2 = 2.0 * l1 * l2;
        let one_minus = ((max - dist) * (max + dist) / two_l1l2).clamp(0.0, 2.0);
        let one_plus = ((dist - min) * (dist + min) / two_l1l2).clamp(0.0, 2.0);
        let c3 = (0.5 * (one_plus - one_minus)).clamp(-1.0, 1.0);
        let s3 = (one_minus * one_plus).sqrt();
        Ok((c3, s3, d.y.atan2(d.x)))
    }

    fn ik_finish(&self, c3: Real, s3: Real, base: Real) -> JointAngles {
        let (l1, l2) = (self.p.l1, self.p.l2);
        let q3 = s3.atan2(c3);
        // Eq. (3): phi is the direction of hip-to-foot with theta2 = 0, i.e.
        // theta1 + atan2(L2 s3, L1 + L2 c3).
        let q2 = base - self.p.mount - (l2 * s3).atan2(l1 + l2 * c3);
        [wrap_angle(q2), wrap_angle(q3)]
    }

    /// Checks `q` against the joint limits.
    pub fn check_limits(&self, q: JointAngles) -> Result<(), Error> {
        for (j, (&v, lim)) in q.iter().zip(self.p.limits.iter()).enumerate() {
            if !v.is_finite() {
                return Err(Error::NotFinite {
                    leg: self.p.id,
                    name: "joint angle",
                });
            }
            if !lim.contains(v) {
                return Err(Error::JointLimit {
                    leg: self.p.id,
                    joint: j + 1,
                    value: v,
                    min: lim.min,
                    max: lim.max,
                });
            }
        }
        Ok(())
    }
}
