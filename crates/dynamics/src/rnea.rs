//! A generic recursive Newton-Euler pass over a D-H chain with a moving base.

use crate::{Error, LinkInertia, Real};
use nalgebra::Matrix3;
use tripod_geometry::{Chain, Isometry3, JointKind, Vec3};
use tripod_kinematics::Leg;

/// The mass properties of one rigid body in space.
///
/// # Frames
/// `com` and `inertia` are in the frame the body is attached to (the frame
/// after its chain row): `com` is the centre of mass there, m; `inertia` the
/// inertia tensor about the centre of mass in that frame's axes, kg m^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    /// Mass, kg.
    pub mass: Real,
    /// Centre of mass in the body's frame, m.
    pub com: Vec3,
    /// Inertia tensor about the centre of mass, in the body frame's axes, kg m^2.
    pub inertia: Matrix3<Real>,
}

impl SpatialInertia {
    /// A planar link as a body in space: its centre of mass at `z = 0` of
    /// its joint frame, its inertia about the joint-frame `z` axis (normal to
    /// the wall) as given, and the same value about `x` and `y` (these do not
    /// affect rotation about `z`).
    pub fn from_link(link: &LinkInertia) -> Self {
        Self {
            mass: link.mass,
            com: Vec3::new(link.com.x, link.com.y, 0.0),
            inertia: Matrix3::from_diagonal_element(link.inertia),
        }
    }
}

/// The base's motion, all in base coordinates.
///
/// The base's linear velocity does not change the torques (Galilean
/// invariance); it only shifts the velocities [`RneaData`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseMotion {
    /// Linear velocity of the base origin, m/s.
    pub linear_velocity: Vec3,
    /// Linear acceleration of the base origin, m/s^2.
    pub linear_acceleration: Vec3,
    /// Angular velocity of the base, rad/s.
    pub angular_velocity: Vec3,
    /// Angular acceleration of the base, rad/s^2.
    pub angular_acceleration: Vec3,
}

/// A force and moment the environment applies **on** the chain's tip, at
/// the tip frame's origin, in base coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TipLoad {
    /// Force on the tip, N.
    pub force: Vec3,
    /// Moment on the tip, N m.
    pub moment: Vec3,
}

/// The chain's surroundings for one [`rnea`] pass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RneaEnv {
    /// The base's motion.
    pub base: BaseMotion,
    /// Gravity in base coordinates, m/s^2.
    pub gravity: Vec3,
    /// The load on the tip (zero: none).
    pub tip: TipLoad,
}

/// An immutable chain with a body attached to any of its frames.
///
/// # Frames
/// Row `j` of the chain (0-based) produces frame `{j+1}`; the body
/// `bodies[j]`, if any, is rigidly attached to that frame and moves with it.
/// For the leg chain of Table 1 ([`RneaChain::leg`]) row 0 is the fixed mount
/// row (no body), row 1 the hip joint (link 1 rides the hip frame), row 2 the
/// knee joint (link 2 rides the knee frame) and row 3 the fixed foot row (no
/// body).
#[derive(Debug, Clone, PartialEq)]
pub struct RneaChain {
    chain: Chain,
    bodies: Vec<Option<SpatialInertia>>,
}

fn check_body(row: usize, b: &SpatialInertia) -> Result<(), Error> {
    let err = |name, allowed| Error::BodyParameter { row, name, allowed };
    if !(b.mass.is_finite() && b.mass >= 0.0) {
        return Err(err("mass", "finite, >= 0 kg"));
    }
    if !b.com.iter().all(|x| x.is_finite()) {
        return Err(err("com", "finite"));
    }
    if !b.inertia.iter().all(|x| x.is_finite()) {
        return Err(err("inertia", "finite"));
    }
    if (b.inertia - b.inertia.transpose()).abs().max() > 1e-12 * b.inertia.abs().max() {
        return Err(err("inertia", "a symmetric tensor"));
    }
    Ok(())
}

impl RneaChain {
    /// A model with `bodies[j]` attached to the frame after row `j`
    /// (`None`: no body there).
    ///
    /// Fails with [`Error::BodyCount`] unless there is one entry per row,
    /// [`Error::ChainRow`] for a non-finite D-H parameter, and
    /// [`Error::BodyParameter`] for a negative or non-finite mass, a
    /// non-finite centre of mass or an asymmetric or non-finite inertia.
    pub fn new(chain: Chain, bodies: Vec<Option<SpatialInertia>>) -> Result<Self, Error> {
        let rows = chain.links().len();
        if bodies.len() != rows {
            return Err(Error::BodyCount {
                what: "rows",
                expected: rows,
                given: bodies.len(),
            });
        }
        for (row, l) in chain.links().iter().enumerate() {
            for (name, value) in [
                ("alpha", l.alpha),
                ("a", l.a),
                ("d", l.d),
                ("theta", l.theta),
            ] {
                if !value.is_finite() {
                    return Err(Error::ChainRow { row, name, value });
                }
            }
        }
        for (row, b) in bodies.iter().enumerate() {
            if let Some(b) = b {
                check_body(row, b)?;
            }
        }
        Ok(Self { chain, bodies })
    }

    /// A model with body `k` attached to the frame of the chain's `k`-th
    /// revolute joint (the usual "link `k` moves with joint `k`"), and no
    /// body on fixed rows.
    ///
    /// Fails with [`Error::BodyCount`] unless there is one body per joint,
    /// and as [`RneaChain::new`] for a bad body.
    pub fn per_joint(chain: Chain, bodies: Vec<SpatialInertia>) -> Result<Self, Error> {
        if bodies.len() != chain.joint_count() {
            return Err(Error::BodyCount {
                what: "joints",
                expected: chain.joint_count(),
                given: bodies.len(),
            });
        }
        let mut it = bodies.into_iter();
        let per_row = chain
            .links()
            .iter()
            .map(|l| match l.kind {
                JointKind::Revolute => it.next(),
                JointKind::Fixed => None,
            })
            .collect();
        Self::new(chain, per_row)
    }

    /// The leg chain of Table 1 ([`Leg::chain`]) with link 1 on the hip
    /// frame and link 2 on the knee frame ([`SpatialInertia::from_link`]).
    ///
    /// Fails as [`RneaChain::new`] for a bad link.
    pub fn leg(leg: &Leg, links: &[LinkInertia; 2]) -> Result<Self, Error> {
        Self::per_joint(
            leg.chain(),
            links.iter().map(SpatialInertia::from_link).collect(),
        )
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The bodies, one entry per chain row.
    pub fn bodies(&self) -> &[Option<SpatialInertia>] {
        &self.bodies
    }
}

/// The mutable workspace and results of [`rnea`], one entry per chain row.
///
/// Everything is in base coordinates; "frame `j`" is the frame after row `j`.
/// Velocities and accelerations are absolute (the base's motion included).
/// The per-frame accessors panic when `j` is not a row index of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct RneaData {
    poses: Vec<Isometry3>,
    omega: Vec<Vec3>,
    alpha: Vec<Vec3>,
    vel: Vec<Vec3>,
    acc: Vec<Vec3>,
    com_vel: Vec<Vec3>,
    com_acc: Vec<Vec3>,
    force: Vec<Vec3>,
    moment: Vec<Vec3>,
    tau: Vec<Real>,
    base_force: Vec3,
    base_moment: Vec3,
}

impl RneaData {
    /// A workspace for `model` (allocates; reuse it across passes).
    pub fn new(model: &RneaChain) -> Self {
        let n = model.chain.links().len();
        let z = vec![Vec3::zeros(); n];
        Self {
            poses: vec![Isometry3::identity(); n],
            omega: z.clone(),
            alpha: z.clone(),
            vel: z.clone(),
            acc: z.clone(),
            com_vel: z.clone(),
            com_acc: z.clone(),
            force: z.clone(),
            moment: z,
            tau: vec![0.0; model.chain.joint_count()],
            base_force: Vec3::zeros(),
            base_moment: Vec3::zeros(),
        }
    }

    /// The joint torques of the last pass, one per revolute joint, N m: the
    /// moment each joint's actuator applies about its axis.
    pub fn tau(&self) -> &[Real] {
        &self.tau
    }

    /// `base_T_frame` of frame `j` (after row `j`).
    pub fn pose(&self, j: usize) -> &Isometry3 {
        &self.poses[j]
    }

    /// Angular velocity of frame `j`, rad/s.
    pub fn angular_velocity(&self, j: usize) -> Vec3 {
        self.omega[j]
    }

    /// Angular acceleration of frame `j`, rad/s^2.
    pub fn angular_acceleration(&self, j: usize) -> Vec3 {
        self.alpha[j]
    }

    /// Linear velocity of frame `j`'s origin, m/s.
    pub fn origin_velocity(&self, j: usize) -> Vec3 {
        self.vel[j]
    }

    /// Linear acceleration of frame `j`'s origin, m/s^2.
    pub fn origin_acceleration(&self, j: usize) -> Vec3 {
        self.acc[j]
    }

    /// Velocity of the centre of mass of the body on frame `j` (the frame's
    /// origin if it has none), m/s.
    pub fn com_velocity(&self, j: usize) -> Vec3 {
        self.com_vel[j]
    }

    /// Acceleration of the centre of mass of the body on frame `j`, m/s^2.
    pub fn com_acceleration(&self, j: usize) -> Vec3 {
        self.com_acc[j]
    }

    /// The force frame `j`'s predecessor exerts on frame `j` and everything
    /// beyond it, through row `j`, N.
    pub fn joint_force(&self, j: usize) -> Vec3 {
        self.force[j]
    }

    /// The moment about frame `j`'s origin that goes with
    /// [`RneaData::joint_force`], N m.
    pub fn joint_moment(&self, j: usize) -> Vec3 {
        self.moment[j]
    }

    /// The force the base exerts on the chain, N.
    pub fn base_force(&self) -> Vec3 {
        self.base_force
    }

    /// The moment the base exerts on the chain, about the base origin, N m.
    pub fn base_moment(&self) -> Vec3 {
        self.base_moment
    }
}

fn all_finite(v: &Vec3) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The recursive Newton-Euler inverse dynamics of `model` with joint angles
/// `q` (rad), speeds `qd` (rad/s) and accelerations `qdd` (rad/s^2), one
/// value per revolute joint, in `env`.
///
/// The forward pass carries each frame's angular velocity and acceleration
/// and its origin's acceleration from the base outward (fixed rows move
/// rigidly with their predecessor); the backward pass sums each body's
/// `m (a_c - g)` and `I w' + w x I w` from the tip inward, starting from the
/// tip load. Writes every frame's motion and joint wrench into `data` and
/// returns the joint torques, N m (also [`RneaData::tau`]). Allocates nothing.
///
/// Fails with [`Error::JointCount`] for a wrong number of values,
/// [`Error::DataSize`] for data made for another chain,
/// [`Error::RneaInput`] for a non-finite input and [`Error::RneaOverflow`]
/// when finite input overflows (then `data` holds the non-finite result).
///
/// # Example
/// A point mass of 2 kg at the end of a 0.5 m arm, horizontal, held against
/// gravity `-y`: the joint torque is `m g L`.
/// ```
/// use tripod_dynamics::{RneaData, RneaEnv, RneaChain, SpatialInertia, rnea};
/// use nalgebra::Matrix3;
/// use tripod_geometry::{Chain, DhLink, Vec3};
/// let chain = Chain::new(vec![DhLink::revolute(0.0, 0.0, 0.0, 0.0)]);
/// let mass = SpatialInertia { mass: 2.0, com: Vec3::new(0.5, 0.0, 0.0), inertia: Matrix3::zeros() };
/// let model = RneaChain::per_joint(chain, vec![mass]).unwrap();
/// let mut data = RneaData::new(&model);
/// let env = RneaEnv { gravity: Vec3::new(0.0, -9.81, 0.0), ..Default::default() };
/// let tau = rnea(&model, &mut data, &[0.0], &[0.0], &[0.0], &env).unwrap();
/// assert!((tau[0] - 2.0 * 9.81 * 0.5).abs() < 1e-12);
/// ```
pub fn rnea<'d>(
    model: &RneaChain,
    data: &'d mut RneaData,
    q: &[Real],
    qd: &[Real],
    qdd: &[Real],
    env: &RneaEnv,
) -> Result<&'d [Real], Error> {
    let joints = model.chain.joint_count();
    for (what, v) in [("q", q), ("qd", qd), ("qdd", qdd)] {
        if v.len() != joints {
            return Err(Error::JointCount {
                what,
                expected: joints,
                given: v.len(),
            });
        }
        if !v.iter().all(|x| x.is_finite()) {
            return Err(Error::RneaInput { what });
        }
    }
    let rows = model.chain.links().len();
    if data.poses.len() != rows || data.tau.len() != joints {
        return Err(Error::DataSize {
            expected: rows,
            given: data.poses.len(),
        });
    }
    let b = &env.base;
    for (what, v) in [
        ("base linear velocity", &b.linear_velocity),
        ("base linear acceleration", &b.linear_acceleration),
        ("base angular velocity", &b.angular_velocity),
        ("base angular acceleration", &b.angular_acceleration),
        ("gravity", &env.gravity),
        ("tip force", &env.tip.force),
        ("tip moment", &env.tip.moment),
    ] {
        if !all_finite(v) {
            return Err(Error::RneaInput { what });
        }
    }

    // Poses of every frame (the chain already checked the joint count).
    {
        let poses = &mut data.poses;
        model
            .chain
            .for_each_frame(q, |row, pose| poses[row] = *pose)
            .map_err(|_| Error::JointCount {
                what: "q",
                expected: joints,
                given: q.len(),
            })?;
    }

    // Forward pass: motion of each frame.
    let g = env.gravity;
    let (mut w, mut wd) = (b.angular_velocity, b.angular_acceleration);
    let (mut o, mut v, mut a) = (Vec3::zeros(), b.linear_velocity, b.linear_acceleration);
    let mut k = 0;
    for (j, link) in model.chain.links().iter().enumerate() {
        let pose = &data.poses[j];
        let oj = pose.translation.vector;
        let r = oj - o;
        // The new origin is fixed in the previous frame.
        let vj = v + w.cross(&r);
        let aj = a + wd.cross(&r) + w.cross(&w.cross(&r));
        let (wj, wdj) = match link.kind {
            JointKind::Revolute => {
                let z = pose.rotation * Vec3::z();
                let wz = z * qd[k];
                let out = (w + wz, wd + z * qdd[k] + w.cross(&wz));
                k += 1;
                out
            }
            JointKind::Fixed => (w, wd),
        };
        data.omega[j] = wj;
        data.alpha[j] = wdj;
        data.vel[j] = vj;
        data.acc[j] = aj;
        match &model.bodies[j] {
            Some(body) => {
                let c = pose.rotation * body.com;
                data.com_vel[j] = vj + wj.cross(&c);
                data.com_acc[j] = aj + wdj.cross(&c) + wj.cross(&wj.cross(&c));
            }
            None => {
                data.com_vel[j] = vj;
                data.com_acc[j] = aj;
            }
        }
        (o, v, a, w, wd) = (oj, vj, aj, wj, wdj);
    }

    // Backward pass: wrenches from the tip inward (an empty chain's tip is
    // its base).
    let mut f_next = -env.tip.force;
    let mut n_next = -env.tip.moment;
    let mut o_next = data
        .poses
        .last()
        .map_or(Vec3::zeros(), |p| p.translation.vector);
    let mut k = joints;
    for j in (0..rows).rev() {
        let pose = &data.poses[j];
        let oj = pose.translation.vector;
        let mut f = f_next;
        let mut n = n_next + (o_next - oj).cross(&f_next);
        if let Some(body) = &model.bodies[j] {
            let rot = pose.rotation.to_rotation_matrix();
            let c = rot * body.com;
            let inertia = rot.matrix() * body.inertia * rot.matrix().transpose();
            let (wj, wdj) = (data.omega[j], data.alpha[j]);
            let fb = (data.com_acc[j] - g) * body.mass;
            let nb = inertia * wdj + wj.cross(&(inertia * wj));
            f += fb;
            n += nb + c.cross(&fb);
        }
        data.force[j] = f;
        data.moment[j] = n;
        if model.chain.links()[j].kind == JointKind::Revolute {
            k -= 1;
            data.tau[k] = n.dot(&(pose.rotation * Vec3::z()));
        }
        (f_next, n_next, o_next) = (f, n, oj);
    }
    data.base_force = f_next;
    data.base_moment = n_next + o_next.cross(&f_next);
    if !(data.tau.iter().all(|t| t.is_finite())
        && all_finite(&data.base_force)
        && all_finite(&data.base_moment))
    {
        return Err(Error::RneaOverflow {
            quantity: "joint torques",
        });
    }
    Ok(&data.tau)
}
