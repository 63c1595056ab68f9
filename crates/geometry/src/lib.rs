//! Denavit-Hartenberg frames for tripod, in Craig's *modified* convention.
//!
//! This crate is the bottom layer of tripod: it knows rigid transforms, D-H
//! links, serial chains and their Jacobians, and nothing about legs, gaits or
//! TOML. The leg chain of the paper's Table 1 is built by [`leg_chain`].
//!
//! # Frames
//! A [`DhLink`] row `(alpha_{j-1}, a_{j-1}, d_j, theta_j)` gives the pose of
//! frame `{j}` in frame `{j-1}`:
//!
//! ```text
//! prev_T_j = RotX(alpha_{j-1}) * TransX(a_{j-1}) * RotZ(theta_j) * TransZ(d_j)
//! ```
//!
//! A [`Chain`] composes its rows from its base frame (for a leg: the body
//! frame `{B}` at the trunk's centroid, the paper's `Sigma_0`) to its tip (the
//! foot). Angles are in radians, lengths in metres.
//!
//! # Example
//! The foot of the paper's first leg (Table 1 with `theta1 = 30 deg`), with
//! both joints at zero, lies straight out along the mounting direction:
//! ```
//! use tripod_geometry::{leg_chain, Real};
//! let r = 0.12 / (2.0 * (3.0 as Real).sqrt()); // hip offset a / (2 sqrt 3)
//! let chain = leg_chain(30f64.to_radians(), r, 0.04, 0.06, 0.05);
//! let body_t_foot = chain.tip_pose(&[0.0, 0.0]).unwrap();
//! let p = body_t_foot.translation.vector;
//! let reach = r + 0.04 + 0.06;
//! assert!((p.x - reach * 30f64.to_radians().cos()).abs() < 1e-15);
//! assert!((p.y - reach * 30f64.to_radians().sin()).abs() < 1e-15);
//! assert!((p.z + 0.05).abs() < 1e-15); // the foot is h below the trunk
//! ```

pub mod math;
pub mod names;

pub use math::{Isometry3, Matrix2, Real, Translation3, UnitQuaternion, Vec2, Vec3, cross, perp};
pub use names::{Named, UnknownName};

/// The number of legs: the one place it is written. Arrays of per-leg data
/// are `[T; LEGS]` and loops over the legs run `0..LEGS`, so that a four- or
/// six-legged climber is a change here and in the data, not a hunt through
/// the code (only three legs are modelled and tested today).
pub const LEGS: usize = 3;

use nalgebra::{Matrix6xX, Vector3};

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The number of joint values does not match the chain's joints.
    #[error("chain has {expected} joints but {given} joint values were given")]
    JointCount {
        /// Joints in the chain.
        expected: usize,
        /// Values given.
        given: usize,
    },
}

/// Whether a D-H row carries a joint variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// No joint: `theta_j` is the row's constant.
    Fixed,
    /// A revolute joint about `z_j`: `theta_j = theta + q`.
    Revolute,
}

/// One row of a D-H table in Craig's modified convention.
///
/// # Frames
/// Gives `prev_T_j`, the pose of frame `{j}` in frame `{j-1}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhLink {
    /// Link twist `alpha_{j-1}` about `x_{j-1}`, rad.
    pub alpha: Real,
    /// Link length `a_{j-1}` along `x_{j-1}`, m.
    pub a: Real,
    /// Joint offset `d_j` along `z_j`, m.
    pub d: Real,
    /// Joint angle `theta_j` (for a revolute row: its offset added to `q`), rad.
    pub theta: Real,
    /// Whether the row carries a joint variable.
    pub kind: JointKind,
}

impl DhLink {
    /// A fixed row (no joint variable).
    pub fn fixed(alpha: Real, a: Real, d: Real, theta: Real) -> Self {
        Self {
            alpha,
            a,
            d,
            theta,
            kind: JointKind::Fixed,
        }
    }

    /// A revolute row whose angle is `theta + q`.
    pub fn revolute(alpha: Real, a: Real, d: Real, theta: Real) -> Self {
        Self {
            alpha,
            a,
            d,
            theta,
            kind: JointKind::Revolute,
        }
    }

    /// `prev_T_j` for the joint value `q` (ignored by a fixed row).
    pub fn transform(&self, q: Real) -> Isometry3 {
        let theta = match self.kind {
            JointKind::Fixed => self.theta,
            JointKind::Revolute => self.theta + q,
        };
        let rot_x = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.alpha);
        let rot_z = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
        // RotX(alpha) TransX(a) RotZ(theta) TransZ(d)
        let t = rot_x * Vector3::new(self.a, 0.0, 0.0)
            + (rot_x * rot_z) * Vector3::new(0.0, 0.0, self.d);
        Isometry3::from_parts(Translation3::from(t), rot_x * rot_z)
    }
}

/// A serial chain of D-H rows, from its base frame to its tip frame.
///
/// # Frames
/// Row `j` (0-based) maps frame `{j+1}` into frame `{j}`; frame `{0}` is the
/// base, the last frame is the tip.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    links: Vec<DhLink>,
    joints: usize,
}

impl Chain {
    /// A chain from its rows, base first.
    pub fn new(links: Vec<DhLink>) -> Self {
        let joints = links
            .iter()
            .filter(|l| l.kind == JointKind::Revolute)
            .count();
        Self { links, joints }
    }

    /// The rows, base first.
    pub fn links(&self) -> &[DhLink] {
        &self.links
    }

    /// The number of joint variables.
    pub fn joint_count(&self) -> usize {
        self.joints
    }

    fn check(&self, q: &[Real]) -> Result<(), Error> {
        if q.len() == self.joints {
            Ok(())
        } else {
            Err(Error::JointCount {
                expected: self.joints,
                given: q.len(),
            })
        }
    }

    /// Calls `f(row, base_T_frame)` for every frame after row `row`, base
    /// first, so that a caller can collect the poses without allocating.
    ///
    /// Fails when `q` does not have one value per joint.
    pub fn for_each_frame(
        &self,
        q: &[Real],
        mut f: impl FnMut(usize, &Isometry3),
    ) -> Result<(), Error> {
        self.check(q)?;
        let mut pose = Isometry3::identity();
        let mut next_joint = 0;
        for (row, link) in self.links.iter().enumerate() {
            let qj = match link.kind {
                JointKind::Revolute => {
                    next_joint += 1;
                    q[next_joint - 1]
                }
                JointKind::Fixed => 0.0,
            };
            pose *= link.transform(qj);
            f(row, &pose);
        }
        Ok(())
    }

    /// `base_T_tip`, the tip's pose in the base frame.
    ///
    /// Fails when `q` does not have one value per joint.
    pub fn tip_pose(&self, q: &[Real]) -> Result<Isometry3, Error> {
        let mut tip = Isometry3::identity();
        self.for_each_frame(q, |_, p| tip = *p)?;
        Ok(tip)
    }

    /// The geometric Jacobian of the tip point, in the base frame.
    ///
    /// Column `k` is the tip's velocity for a unit rate of joint `k`: rows
    /// 0-2 the linear velocity of the tip's origin (m/s per rad/s), rows 3-5
    /// the angular velocity (rad/s per rad/s), all in base coordinates. For a
    /// revolute joint about `z_j` at `o_j`: `[z_j x (o_tip - o_j); z_j]`.
    ///
    /// Fails when `q` does not have one value per joint.
    pub fn jacobian(&self, q: &[Real]) -> Result<Matrix6xX<Real>, Error> {
        self.check(q)?;
        let mut axes = Vec::with_capacity(self.joints);
        let mut tip = Isometry3::identity();
        self.for_each_frame(q, |row, pose| {
            if self.links[row].kind == JointKind::Revolute {
                axes.push((pose.rotation * Vector3::z(), pose.translation.vector));
            }
            tip = *pose;
        })?;
        let o_tip = tip.translation.vector;
        let mut jac = Matrix6xX::zeros(self.joints);
        for (k, (z, o)) in axes.iter().enumerate() {
            let v = z.cross(&(o_tip - o));
            jac.fixed_view_mut::<3, 1>(0, k).copy_from(&v);
            jac.fixed_view_mut::<3, 1>(3, k).copy_from(z);
        }
        Ok(jac)
    }
}

/// The leg chain of the paper's Table 1, from the body frame `{B}` to the foot.
///
/// Rows: the mounting rotation `theta1` (fixed, rad); the hip joint `theta2`
/// at `hip_offset` along the mounting direction (the paper's `a/(2 sqrt 3)`);
/// the knee joint `theta3` at `l1` along link 1; the foot at `l2` along
/// link 2 and `d = -height` below it. Joint values are `[theta2, theta3]`.
pub fn leg_chain(mount: Real, hip_offset: Real, l1: Real, l2: Real, height: Real) -> Chain {
    Chain::new(vec![
        DhLink::fixed(0.0, 0.0, 0.0, mount),
        DhLink::revolute(0.0, hip_offset, 0.0, 0.0),
        DhLink::revolute(0.0, l1, 0.0, 0.0),
        DhLink::fixed(0.0, l2, -height, 0.0),
    ])
}

/// Wraps an angle to `(-pi, pi]`, rad.
pub fn wrap_angle(x: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    let mut y = x.rem_euclid(TAU);
    if y > PI {
        y -= TAU;
    }
    y
}
