//! The joints' bearing loads: the whole wrench each joint carries, of which
//! the motor carries only the moment about the joint axis
//! (`docs/stability.md`, section 11).

use crate::{JointState, LegDynamics, Real, Vec2, Vec3};
use tripod_geometry::perp;

/// The wrench one joint transmits: what the inner side (trunk or link 1)
/// exerts on everything beyond the joint, through it.
///
/// # Frames
/// `{B}` axes (parallel to `{W}`'s, `z` out of the wall); the moment is
/// about the joint's centre, which lies in the trunk's plane (`z = 0` of
/// `{B}`, height `h` above the wall).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointWrench {
    /// Force, N.
    pub force: Vec3,
    /// Moment about the joint's centre, N m. Its `z` part is the joint
    /// torque (what the motor applies); `x` and `y` load the bearing.
    pub moment: Vec3,
}

impl JointWrench {
    /// The axial force on the bearing, along the joint axis (`+z`, out of
    /// the wall), N, signed.
    pub fn axial(&self) -> Real {
        self.force.z
    }

    /// The bending moment on the bearing, `|(M_x, M_y)|`, N m.
    pub fn bending(&self) -> Real {
        self.moment.x.hypot(self.moment.y)
    }

    /// The radial force, `|(F_x, F_y)|`, N.
    pub fn radial(&self) -> Real {
        self.force.x.hypot(self.force.y)
    }
}

impl LegDynamics {
    /// The wrenches through the hip (`[0]`) and the knee (`[1]`) for the
    /// joint state `s`, the trunk's acceleration `body_acc` (m/s^2, in the
    /// wall plane), gravity in space `gravity` (m/s^2, `{W}`) and the
    /// surface's wrench on the foot, `foot_force` (N) and `foot_moment`
    /// (N m, about the foot's contact point), both zero for a swing foot.
    ///
    /// Statics of the block beyond each joint (link 2 for the knee, both
    /// links for the hip) with its inertial terms: the links' centres of
    /// mass in the trunk's plane (as the leg chain puts them), the foot's
    /// contact point `h` (the leg's `height`) below it, on the wall:
    /// `F_J = sum_k m_k (a_k - g) - f`,
    /// `M_J = sum_k [(c_k - p_J) x m_k (a_k - g) + I_k alpha_k z] - (p_f - p_J) x f - m`.
    /// Allocates nothing.
    pub fn joint_wrenches(
        &self,
        s: &JointState,
        body_acc: Vec2,
        gravity: Vec3,
        foot_force: Vec3,
        foot_moment: Vec3,
    ) -> [JointWrench; 2] {
        let p = self.arms_q(s.q);
        let [a, b] = self.links();
        let (w1, al1) = (s.qd[0], s.qdd[0]);
        let (w2, al2) = (s.qd[0] + s.qd[1], s.qdd[0] + s.qdd[1]);
        // In-plane accelerations of the centres of mass (the trunk does not turn).
        let a1 = body_acc + perp(p.r1) * al1 - p.r1 * (w1 * w1);
        let a2 = body_acc + perp(p.l) * al1 - p.l * (w1 * w1) + perp(p.r2) * al2 - p.r2 * (w2 * w2);
        let f1 = (Vec3::new(a1.x, a1.y, 0.0) - gravity) * a.mass;
        let f2 = (Vec3::new(a2.x, a2.y, 0.0) - gravity) * b.mass;
        let v3 = |v: Vec2| Vec3::new(v.x, v.y, 0.0);
        let height = self.leg().params().height;
        // Positions relative to the hip: the knee, the centres of mass, the
        // foot's contact point (h below the trunk's plane).
        let knee = v3(p.l);
        let c1 = v3(p.r1);
        let c2 = v3(p.l + p.r2);
        let foot = Vec3::new(p.l.x + p.k2f.x, p.l.y + p.k2f.y, -height);
        let z = Vec3::z();
        let wrench_about = |joint: Vec3, bodies: &[(Vec3, Vec3, Real)]| {
            let mut force = -foot_force;
            let mut moment = -(foot - joint).cross(&foot_force) - foot_moment;
            for &(c, f, i_alpha) in bodies {
                force += f;
                moment += (c - joint).cross(&f) + z * i_alpha;
            }
            JointWrench { force, moment }
        };
        let body2 = (c2, f2, b.inertia * al2);
        [
            wrench_about(Vec3::zeros(), &[(c1, f1, a.inertia * al1), body2]),
            wrench_about(knee, &[body2]),
        ]
    }
}
