//! Body paths on the wall and the trunk's heading along them (issue 12).
//!
//! A [`Path`] is a planar curve in the wall's frame `{W}` parametrised by
//! its arc length `s` (m): straight lines, circular arcs, polylines whose
//! corners are blended by circular arcs, natural cubic splines through
//! waypoints, and the zero-length path of a turn on the spot. At every `s`
//! it gives the point, the unit tangent, the tangent's angle (unwrapped,
//! continuous along the path), the curvature `kappa` (positive turning
//! counterclockwise seen from outside the wall) and its derivative
//! `dkappa/ds` ([`PathPoint`]). A [`Heading`] gives the trunk's yaw `psi`
//! and its first two time derivatives along a path travelled at a constant
//! speed.
//!
//! Evaluation ([`Path::point`], [`Heading::at`]) allocates nothing; a path
//! is built once and immutable.
//!
//! # The spline (why no crate)
//! A smooth curve through waypoints is a natural cubic spline in the chord
//! length (each coordinate its own spline, the parameter `u` the
//! accumulated distance between waypoints). The gait needs the point at a
//! given *arc length* and its derivatives to the third order in `u` (the
//! heading's acceleration follows the curvature's rate); the `splines` and
//! `bspline` crates interpolate in their own parameter and give neither
//! the arc length nor the third derivative, so tripod writes the spline
//! itself (a tridiagonal solve, below) and the arc length by Gauss-Legendre
//! quadrature on 16 sub-intervals per piece, inverted by Newton's method
//! to about 1e-14 m. Tests check the arc length against a fine polyline and
//! every derivative against finite differences.
//!
//! # Example
//! ```
//! use tripod_path::{Path, Side};
//! use tripod_geometry::Vec2;
//! let quarter = Path::arc(Vec2::zeros(), Vec2::new(0.0, 1.0), 0.2, std::f64::consts::FRAC_PI_2, Side::Left).unwrap();
//! let end = quarter.point(quarter.length());
//! assert!((end.p - Vec2::new(-0.2, 0.2)).norm() < 1e-15);
//! assert!((end.tangent - Vec2::new(-1.0, 0.0)).norm() < 1e-15);
//! assert!((end.curvature - 5.0).abs() < 1e-12);
//! ```

use std::f64::consts::PI;
pub use tripod_geometry::{Real, Vec2, cross, perp};

/// Errors of building a path or a heading schedule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number out of range.
    #[error("{name} = {value} is out of range (allowed: {allowed})")]
    Parameter {
        /// What it is.
        name: &'static str,
        /// Its value.
        value: Real,
        /// The allowed range.
        allowed: &'static str,
    },
    /// A corner of a polyline cannot take its blend.
    #[error(
        "corner {corner} (1-based waypoint {corner}): a blend of radius {radius} m needs {needed} m of the adjacent segments, which have {available} m"
    )]
    Blend {
        /// The corner's waypoint, 1-based.
        corner: usize,
        /// The blend radius, m.
        radius: Real,
        /// The tangent length the blends need on the shorter side, m.
        needed: Real,
        /// What the segment offers, m.
        available: Real,
    },
    /// Two consecutive waypoints coincide, or a polyline turns back on itself.
    #[error("waypoint {index} (1-based): {what}")]
    Waypoint {
        /// The waypoint, 1-based.
        index: usize,
        /// What is wrong.
        what: &'static str,
    },
}

/// Which way an arc turns, seen from outside the wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Counterclockwise (positive curvature).
    Left,
    /// Clockwise (negative curvature).
    Right,
}

impl Side {
    fn sign(self) -> Real {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// The path at one arc length.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathPoint {
    /// The point, m.
    pub p: Vec2,
    /// The unit tangent (direction of travel).
    pub tangent: Vec2,
    /// The tangent's angle from +x, rad, unwrapped (continuous along the path).
    pub angle: Real,
    /// The curvature `d angle / ds`, 1/m (positive: turning counterclockwise).
    pub curvature: Real,
    /// `d curvature / ds`, 1/m^2.
    pub curvature_rate: Real,
}

const SUB: usize = 16;
const GL_X: [Real; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683,
    0.0,
    0.538_469_310_105_683,
    0.906_179_845_938_664,
];
const GL_W: [Real; 5] = [
    0.236_926_885_056_189,
    0.478_628_670_499_366,
    0.568_888_888_888_889,
    0.478_628_670_499_366,
    0.236_926_885_056_189,
];

/// One cubic piece `p(t) = a + b t + c t^2 + d t^3`, `0 <= t <= h`.
#[derive(Debug, Clone, PartialEq)]
struct Cubic {
    a: Vec2,
    b: Vec2,
    c: Vec2,
    d: Vec2,
    h: Real,
    /// Arc length at the sub-interval nodes `t = h k / SUB`, from the piece's start.
    s_nodes: [Real; SUB + 1],
}

impl Cubic {
    fn d1(&self, t: Real) -> Vec2 {
        self.b + self.c * (2.0 * t) + self.d * (3.0 * t * t)
    }
    fn d2(&self, t: Real) -> Vec2 {
        self.c * 2.0 + self.d * (6.0 * t)
    }
    fn p(&self, t: Real) -> Vec2 {
        self.a + (self.b + (self.c + self.d * t) * t) * t
    }
    fn speed(&self, t: Real) -> Real {
        self.d1(t).norm()
    }
    fn quad(&self, t0: Real, t1: Real) -> Real {
        let (m, r) = ((t0 + t1) / 2.0, (t1 - t0) / 2.0);
        let mut sum = 0.0;
        for k in 0..5 {
            sum += GL_W[k] * self.speed(m + r * GL_X[k]);
        }
        sum * r
    }
    /// Arc length from the piece's start to `t`.
    fn arc(&self, t: Real) -> Real {
        let step = self.h / SUB as Real;
        let j = ((t / step).floor().max(0.0) as usize).min(SUB - 1);
        self.s_nodes[j] + self.quad(step * j as Real, t)
    }
    /// The parameter at arc length `s` from the piece's start.
    fn param(&self, s: Real) -> Real {
        let total = self.s_nodes[SUB];
        let s = s.clamp(0.0, total);
        let j = self.s_nodes[1..].partition_point(|&x| x < s).min(SUB - 1);
        let step = self.h / SUB as Real;
        let (s0, s1) = (self.s_nodes[j], self.s_nodes[j + 1]);
        let frac = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
        let (lo, hi) = (step * j as Real, step * (j + 1) as Real);
        let mut t = lo + frac * step;
        for _ in 0..8 {
            let f = self.arc(t) - s;
            let v = self.speed(t);
            if v <= 0.0 {
                break;
            }
            let next = (t - f / v).clamp(lo, hi);
            let done = (next - t).abs() <= 1e-15 * self.h.max(1.0);
            t = next;
            if done {
                break;
            }
        }
        t
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Line {
        a: Vec2,
        dir: Vec2,
    },
    Arc {
        center: Vec2,
        radius: Real,
        /// Angle of the start point seen from the centre.
        phi0: Real,
        /// +1 left, -1 right.
        side: Real,
    },
    Cubic(Box<Cubic>),
}

#[derive(Debug, Clone, PartialEq)]
struct Segment {
    shape: Shape,
    /// Arc length at the segment's start.
    s0: Real,
    len: Real,
    /// Unwrapped tangent angle at the segment's start.
    angle0: Real,
}

/// What a path is made of, for pictures and messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// One straight line.
    Line,
    /// One circular arc.
    Arc,
    /// Straight segments with blended corners.
    Polyline,
    /// A natural cubic spline through waypoints.
    Spline,
    /// Zero length: the body stays, the trunk may turn.
    Spot,
}

/// A planar path parametrised by arc length.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    kind: Kind,
    segments: Vec<Segment>,
    length: Real,
    start: Vec2,
    start_dir: Vec2,
}

fn finite2(name: &'static str, v: Vec2) -> Result<(), Error> {
    for x in [v.x, v.y] {
        if !x.is_finite() {
            return Err(Error::Parameter {
                name,
                value: x,
                allowed: "finite",
            });
        }
    }
    Ok(())
}

fn unit(name: &'static str, v: Vec2) -> Result<Vec2, Error> {
    finite2(name, v)?;
    let n = v.norm();
    if n.is_nan() || n <= 1e-12 {
        return Err(Error::Parameter {
            name,
            value: n,
            allowed: "a non-zero vector",
        });
    }
    Ok(v / n)
}

fn positive(name: &'static str, v: Real) -> Result<Real, Error> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::Parameter {
            name,
            value: v,
            allowed: "> 0 and finite",
        })
    }
}

fn angle_of(v: Vec2) -> Real {
    v.y.atan2(v.x)
}

/// `a` shifted by a whole number of turns to lie within pi of `near`.
fn unwrap_near(a: Real, near: Real) -> Real {
    a + ((near - a) / (2.0 * PI)).round() * 2.0 * PI
}

impl Path {
    fn from_segments(kind: Kind, segments: Vec<Segment>, start: Vec2, start_dir: Vec2) -> Self {
        let length = segments.last().map_or(0.0, |s| s.s0 + s.len);
        Self {
            kind,
            segments,
            length,
            start,
            start_dir,
        }
    }

    /// A straight line from `start` along `direction` (normalised), `length`
    /// m (`Real::INFINITY`: unbounded).
    pub fn line(start: Vec2, direction: Vec2, length: Real) -> Result<Self, Error> {
        finite2("path.start", start)?;
        let dir = unit("path.direction", direction)?;
        if length.is_nan() || length <= 0.0 {
            return Err(Error::Parameter {
                name: "path.length",
                value: length,
                allowed: "> 0",
            });
        }
        let len = length;
        let seg = Segment {
            shape: Shape::Line { a: start, dir },
            s0: 0.0,
            len,
            angle0: angle_of(dir),
        };
        Ok(Self::from_segments(Kind::Line, vec![seg], start, dir))
    }

    /// A circular arc from `start`, leaving along `direction`, of `radius`
    /// m and `sweep` rad (> 0), turning to `side`.
    pub fn arc(
        start: Vec2,
        direction: Vec2,
        radius: Real,
        sweep: Real,
        side: Side,
    ) -> Result<Self, Error> {
        finite2("path.start", start)?;
        let dir = unit("path.direction", direction)?;
        let r = positive("path.radius", radius)?;
        let sw = positive("path.sweep", sweep)?;
        let seg = arc_segment(start, dir, r, side.sign(), 0.0, r * sw, angle_of(dir));
        Ok(Self::from_segments(Kind::Arc, vec![seg], start, dir))
    }

    /// Straight segments through `points` (at least two), each inner corner
    /// replaced by the circular arc of `blend_radius` m tangent to both
    /// segments (0: sharp corners are refused, since the heading would
    /// jump). Fails when two blends overlap on a segment or the path turns
    /// back on itself.
    pub fn polyline(points: &[Vec2], blend_radius: Real) -> Result<Self, Error> {
        if points.len() < 2 {
            return Err(Error::Parameter {
                name: "path.points",
                value: points.len() as Real,
                allowed: "at least 2 points",
            });
        }
        for p in points {
            finite2("path.points", *p)?;
        }
        let r = positive("path.blend_radius", blend_radius)?;
        let n = points.len();
        let mut dirs = Vec::with_capacity(n - 1);
        let mut lens = Vec::with_capacity(n - 1);
        for k in 0..n - 1 {
            let d = points[k + 1] - points[k];
            let l = d.norm();
            if l.is_nan() || l <= 1e-9 {
                return Err(Error::Waypoint {
                    index: k + 2,
                    what: "coincides with the previous waypoint",
                });
            }
            dirs.push(d / l);
            lens.push(l);
        }
        // Turning angle and tangent length at each inner corner.
        let mut turn = vec![0.0; n];
        let mut tan_len = vec![0.0; n];
        for k in 1..n - 1 {
            let delta = cross(dirs[k - 1], dirs[k]).atan2(dirs[k - 1].dot(&dirs[k]));
            if delta.abs() > PI - 1e-6 {
                return Err(Error::Waypoint {
                    index: k + 1,
                    what: "the path turns back on itself here",
                });
            }
            turn[k] = delta;
            tan_len[k] = r * (delta.abs() / 2.0).tan();
        }
        for k in 0..n - 1 {
            let needed = tan_len[k] + tan_len[k + 1];
            if needed > lens[k] + 1e-12 {
                return Err(Error::Blend {
                    corner: if tan_len[k + 1] >= tan_len[k] {
                        k + 2
                    } else {
                        k + 1
                    },
                    radius: r,
                    needed,
                    available: lens[k],
                });
            }
        }
        let mut segs = Vec::with_capacity(2 * n);
        let mut s = 0.0;
        let mut angle = angle_of(dirs[0]);
        for k in 0..n - 1 {
            let a = points[k] + dirs[k] * tan_len[k];
            let len = lens[k] - tan_len[k] - tan_len[k + 1];
            angle = unwrap_near(angle_of(dirs[k]), angle);
            if len > 1e-15 {
                segs.push(Segment {
                    shape: Shape::Line { a, dir: dirs[k] },
                    s0: s,
                    len,
                    angle0: angle,
                });
                s += len;
            }
            let delta = turn[k + 1];
            if k + 1 < n - 1 && delta.abs() > 1e-12 {
                let from = points[k + 1] - dirs[k] * tan_len[k + 1];
                let side = delta.signum();
                let arc_len = r * delta.abs();
                segs.push(arc_segment(from, dirs[k], r, side, s, arc_len, angle));
                s += arc_len;
                angle += delta;
            }
        }
        Ok(Self::from_segments(
            Kind::Polyline,
            segs,
            points[0],
            dirs[0],
        ))
    }

    /// A natural cubic spline through `points` (at least two), in the chord
    /// length, arc-length parametrised. Fails when two consecutive points
    /// coincide or a piece turns by more than 150 deg.
    pub fn spline(points: &[Vec2]) -> Result<Self, Error> {
        if points.len() < 2 {
            return Err(Error::Parameter {
                name: "path.points",
                value: points.len() as Real,
                allowed: "at least 2 points",
            });
        }
        for p in points {
            finite2("path.points", *p)?;
        }
        let n = points.len();
        let mut h = Vec::with_capacity(n - 1);
        for k in 0..n - 1 {
            let l = (points[k + 1] - points[k]).norm();
            if l.is_nan() || l <= 1e-9 {
                return Err(Error::Waypoint {
                    index: k + 2,
                    what: "coincides with the previous waypoint",
                });
            }
            h.push(l);
        }
        // Second derivatives M_k with M_0 = M_{n-1} = 0 (natural): the
        // tridiagonal system h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1}
        // = 6 ((P_{k+1} - P_k) / h_k - (P_k - P_{k-1}) / h_{k-1}), Thomas algorithm.
        let mut m = vec![Vec2::zeros(); n];
        if n > 2 {
            let inner = n - 2;
            let mut diag = vec![0.0; inner];
            let mut rhs = vec![Vec2::zeros(); inner];
            for j in 0..inner {
                let k = j + 1;
                diag[j] = 2.0 * (h[k - 1] + h[k]);
                rhs[j] = ((points[k + 1] - points[k]) / h[k]
                    - (points[k] - points[k - 1]) / h[k - 1])
                    * 6.0;
            }
            for j in 1..inner {
                let w = h[j] / diag[j - 1];
                diag[j] -= w * h[j];
                let prev = rhs[j - 1];
                rhs[j] -= prev * w;
            }
            m[inner] = rhs[inner - 1] / diag[inner - 1];
            for j in (0..inner - 1).rev() {
                m[j + 1] = (rhs[j] - m[j + 2] * h[j + 1]) / diag[j];
            }
        }
        let mut segs = Vec::with_capacity(n - 1);
        let mut s = 0.0;
        let mut angle = 0.0;
        for k in 0..n - 1 {
            let hk = h[k];
            let a = points[k];
            let b = (points[k + 1] - points[k]) / hk - (m[k] * 2.0 + m[k + 1]) * (hk / 6.0);
            let c = m[k] / 2.0;
            let d = (m[k + 1] - m[k]) / (6.0 * hk);
            let mut cubic = Cubic {
                a,
                b,
                c,
                d,
                h: hk,
                s_nodes: [0.0; SUB + 1],
            };
            let step = hk / SUB as Real;
            for j in 0..SUB {
                cubic.s_nodes[j + 1] =
                    cubic.s_nodes[j] + cubic.quad(step * j as Real, step * (j + 1) as Real);
            }
            // The tangent may not stop or turn too far within a piece (the
            // unwrapped angle is taken near the piece's start angle).
            let a_start = angle_of(cubic.d1(0.0));
            angle = if k == 0 {
                a_start
            } else {
                unwrap_near(a_start, angle)
            };
            let mut prev = angle;
            for j in 1..=64 {
                let t = hk * j as Real / 64.0;
                let v = cubic.d1(t);
                if v.norm().is_nan() || v.norm() <= 1e-9 * hk {
                    return Err(Error::Waypoint {
                        index: k + 1,
                        what: "the spline stops between this waypoint and the next",
                    });
                }
                let here = unwrap_near(angle_of(v), prev);
                if (here - angle).abs() > 150.0_f64.to_radians() {
                    return Err(Error::Waypoint {
                        index: k + 1,
                        what: "the spline turns by more than 150 deg before the next waypoint (add waypoints)",
                    });
                }
                prev = here;
            }
            let len = cubic.s_nodes[SUB];
            segs.push(Segment {
                shape: Shape::Cubic(Box::new(cubic)),
                s0: s,
                len,
                angle0: angle,
            });
            s += len;
            angle = prev;
        }
        let dir = unit("path.points", points[1] - points[0])?;
        let start_dir = match &segs[0].shape {
            Shape::Cubic(c) => c.d1(0.0) / c.d1(0.0).norm(),
            _ => dir,
        };
        Ok(Self::from_segments(
            Kind::Spline,
            segs,
            points[0],
            start_dir,
        ))
    }

    /// A path of zero length at `point`, facing `direction`: the body stays,
    /// only a heading schedule turns the trunk.
    pub fn spot(point: Vec2, direction: Vec2) -> Result<Self, Error> {
        finite2("path.start", point)?;
        let dir = unit("path.direction", direction)?;
        let seg = Segment {
            shape: Shape::Line { a: point, dir },
            s0: 0.0,
            len: 0.0,
            angle0: angle_of(dir),
        };
        Ok(Self::from_segments(Kind::Spot, vec![seg], point, dir))
    }

    /// What the path is made of.
    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// The arc length, m.
    pub fn length(&self) -> Real {
        self.length
    }

    /// Where it starts.
    pub fn start(&self) -> Vec2 {
        self.start
    }

    /// The unit tangent at the start.
    pub fn start_direction(&self) -> Vec2 {
        self.start_dir
    }

    /// The number of pieces (lines, arcs, cubics).
    pub fn pieces(&self) -> usize {
        self.segments.len()
    }

    /// The path at arc length `s` (clamped to `[0, length]`). Allocates nothing.
    pub fn point(&self, s: Real) -> PathPoint {
        let s = if s.is_nan() {
            0.0
        } else {
            s.clamp(0.0, self.length)
        };
        let k = self
            .segments
            .partition_point(|g| g.s0 + g.len < s)
            .min(self.segments.len() - 1);
        let g = &self.segments[k];
        let u = (s - g.s0).clamp(0.0, g.len);
        match &g.shape {
            Shape::Line { a, dir } => PathPoint {
                p: a + dir * u,
                tangent: *dir,
                angle: g.angle0,
                curvature: 0.0,
                curvature_rate: 0.0,
            },
            Shape::Arc {
                center,
                radius,
                phi0,
                side,
            } => {
                let phi = phi0 + side * u / radius;
                let (sn, cs) = phi.sin_cos();
                PathPoint {
                    p: center + Vec2::new(cs, sn) * *radius,
                    tangent: Vec2::new(-sn, cs) * *side,
                    angle: g.angle0 + side * u / radius,
                    curvature: side / radius,
                    curvature_rate: 0.0,
                }
            }
            Shape::Cubic(c) => {
                let t = c.param(u);
                let (d1, d2) = (c.d1(t), c.d2(t));
                let d3 = c.d * 6.0;
                let v = d1.norm();
                let tangent = d1 / v;
                let cr = cross(d1, d2);
                let kappa = cr / (v * v * v);
                // d kappa / du = (cross(d1, d3) v^2 - 3 cross(d1, d2) (d1 . d2)) / v^5
                let dk_du = (cross(d1, d3) * v * v - 3.0 * cr * d1.dot(&d2)) / v.powi(5);
                PathPoint {
                    p: c.p(t),
                    tangent,
                    angle: unwrap_near(angle_of(tangent), g.angle0),
                    curvature: kappa,
                    curvature_rate: dk_du / v,
                }
            }
        }
    }
}

fn arc_segment(
    from: Vec2,
    dir: Vec2,
    r: Real,
    side: Real,
    s0: Real,
    len: Real,
    angle0: Real,
) -> Segment {
    let center = from + perp(dir) * (side * r);
    let rel = from - center;
    Segment {
        shape: Shape::Arc {
            center,
            radius: r,
            phi0: angle_of(rel),
            side,
        },
        s0,
        len,
        angle0,
    }
}

/// What a heading schedule's abscissa is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Along {
    /// Arc length along the path, m.
    Arc,
    /// Time, s.
    Time,
}

/// The trunk's heading `psi`: its yaw about the wall normal from the
/// world's axes, counterclockwise seen from outside the wall, rad.
#[derive(Debug, Clone, PartialEq)]
pub enum Heading {
    /// The trunk turns with the path's tangent: `psi(s) = angle(s) - angle(0)`
    /// (0 at the start, where the config's feet are given).
    Tangent,
    /// The trunk keeps the world's axes: `psi = 0`.
    Fixed,
    /// A schedule of `(x, psi)` knots (`x` in m or s, strictly increasing),
    /// joined by quintic smoothsteps: `psi`, its rate and acceleration are
    /// continuous, and the rate is zero at every knot. Before the first
    /// knot and after the last, `psi` holds.
    Schedule {
        /// What `x` is.
        along: Along,
        /// The knots `(x, psi)`.
        points: Vec<(Real, Real)>,
    },
}

/// The trunk's yaw and its time derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeadingState {
    /// `psi`, rad.
    pub psi: Real,
    /// `d psi / dt`, rad/s.
    pub rate: Real,
    /// `d^2 psi / dt^2`, rad/s^2.
    pub acc: Real,
}

impl Heading {
    /// A schedule, checked: at least one knot, every number finite, `x`
    /// strictly increasing.
    pub fn schedule(along: Along, points: Vec<(Real, Real)>) -> Result<Self, Error> {
        if points.is_empty() {
            return Err(Error::Parameter {
                name: "path.heading.points",
                value: 0.0,
                allowed: "at least 1 point",
            });
        }
        for (k, &(x, psi)) in points.iter().enumerate() {
            if !(x.is_finite() && psi.is_finite()) {
                return Err(Error::Parameter {
                    name: "path.heading.points",
                    value: if x.is_finite() { psi } else { x },
                    allowed: "finite",
                });
            }
            if k > 0 && x <= points[k - 1].0 {
                return Err(Error::Parameter {
                    name: "path.heading.points",
                    value: x,
                    allowed: "strictly increasing abscissae",
                });
            }
        }
        Ok(Heading::Schedule { along, points })
    }

    /// The heading at arc length `s` and time `t`, for a body moving along
    /// `path` at the constant `speed` (m/s, `ds/dt`). Allocates nothing.
    pub fn at(&self, path: &Path, s: Real, speed: Real, t: Real) -> HeadingState {
        match self {
            Heading::Fixed => HeadingState::default(),
            Heading::Tangent => {
                let here = path.point(s);
                let v = speed;
                HeadingState {
                    psi: here.angle - path.segments[0].angle0,
                    rate: v * here.curvature,
                    acc: v * v * here.curvature_rate,
                }
            }
            Heading::Schedule { along, points } => {
                let (x, dx) = match along {
                    Along::Arc => (s, speed),
                    Along::Time => (t, 1.0),
                };
                let (f, f1, f2) = smooth(points, x);
                HeadingState {
                    psi: f,
                    rate: f1 * dx,
                    acc: f2 * dx * dx,
                }
            }
        }
    }
}

/// The quintic smoothstep schedule and its first two derivatives in `x`.
fn smooth(points: &[(Real, Real)], x: Real) -> (Real, Real, Real) {
    let last = points.len() - 1;
    if x <= points[0].0 || last == 0 {
        return (points[0].1, 0.0, 0.0);
    }
    if x >= points[last].0 {
        return (points[last].1, 0.0, 0.0);
    }
    let k = points.partition_point(|p| p.0 <= x) - 1;
    let ((x0, y0), (x1, y1)) = (points[k], points[k + 1]);
    let w = x1 - x0;
    let u = (x - x0) / w;
    let dy = y1 - y0;
    // h(u) = 10 u^3 - 15 u^4 + 6 u^5, h' = 30 u^2 (1 - u)^2, h'' = 60 u (1 - u) (1 - 2 u).
    let h = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    let h1 = 30.0 * u * u * (1.0 - u) * (1.0 - u);
    let h2 = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
    (y0 + dy * h, dy * h1 / w, dy * h2 / (w * w))
}
