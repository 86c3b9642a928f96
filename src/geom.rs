//! Validated plain geometry: rays, parameter intervals, boxes, triangles and
//! polygons.
//!
//! Every constructor checks its input and returns a [`GeomError`] naming the
//! offending field and value; nothing here panics on any f32, NaN and
//! infinities included. Once built, a value is known to hold only finite
//! coordinates, which is what lets [`crate::exact`] convert it to rationals
//! without a failure path.

use glam::{Vec2, Vec3};
use thiserror::Error;

/// Why a geometric value was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeomError {
    /// A coordinate is NaN or infinite.
    #[error("{field} is {value}, but coordinates must be finite")]
    NonFinite {
        /// Dotted path of the field, e.g. `ray.dir[1]`.
        field: String,
        /// The value given.
        value: f32,
    },
    /// The ray direction is the zero vector.
    #[error("ray.dir is [0, 0, 0]: a ray needs a non-zero direction")]
    ZeroDirection,
    /// A box has `min > max` on some axis.
    #[error("box.min[{axis}] = {min} is greater than box.max[{axis}] = {max}")]
    InvertedBox {
        /// The axis (0, 1, 2).
        axis: usize,
        /// `min` on that axis.
        min: f32,
        /// `max` on that axis.
        max: f32,
    },
    /// A polygon has fewer than three vertices.
    #[error("{field} has {count} vertices, but a polygon needs at least 3")]
    TooFewVertices {
        /// The field holding the polygon.
        field: String,
        /// How many vertices it had.
        count: usize,
    },
    /// A sphere has a negative radius.
    #[error("sphere.radius is {0}, but a radius must be >= 0")]
    NegativeRadius(f32),
    /// A plane's normal is the zero vector.
    #[error("plane.normal is [0, 0, 0]: a plane needs a non-zero normal")]
    ZeroNormal,
    /// The parameter interval is not `tmin <= tmax` with finite `tmin`.
    #[error(
        "the interval [tmin, tmax] = [{tmin}, {tmax}] is invalid: tmin must be finite, tmax finite or +inf, and tmin <= tmax"
    )]
    BadInterval {
        /// Lower end.
        tmin: f32,
        /// Upper end.
        tmax: f32,
    },
}

/// Checks that `value` is finite, naming `field` otherwise.
pub fn finite(field: &str, value: f32) -> Result<f32, GeomError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GeomError::NonFinite {
            field: field.to_string(),
            value,
        })
    }
}

fn finite3(field: &str, v: Vec3) -> Result<Vec3, GeomError> {
    for i in 0..3 {
        finite(&format!("{field}[{i}]"), v[i])?;
    }
    Ok(v)
}

fn finite2(field: &str, v: Vec2) -> Result<Vec2, GeomError> {
    for i in 0..2 {
        finite(&format!("{field}[{i}]"), v[i])?;
    }
    Ok(v)
}

/// A ray `P(t) = R + tD`. The direction need not be normalised; every test
/// uses it exactly as given, so `t` is in units of `|D|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    origin: Vec3,
    dir: Vec3,
}

impl Ray {
    /// A ray from `origin` along `dir`; both finite, `dir` non-zero.
    ///
    /// ```
    /// use rayproof::geom::Ray;
    /// use glam::Vec3;
    /// assert!(Ray::new(Vec3::ZERO, Vec3::X).is_ok());
    /// assert!(Ray::new(Vec3::ZERO, Vec3::ZERO).is_err());
    /// assert!(Ray::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::X).is_err());
    /// ```
    pub fn new(origin: Vec3, dir: Vec3) -> Result<Self, GeomError> {
        let origin = finite3("ray.origin", origin)?;
        let dir = finite3("ray.dir", dir)?;
        if dir == Vec3::ZERO {
            return Err(GeomError::ZeroDirection);
        }
        Ok(Ray { origin, dir })
    }
    /// `R`.
    pub fn origin(&self) -> Vec3 {
        self.origin
    }
    /// `D`.
    pub fn dir(&self) -> Vec3 {
        self.dir
    }
    /// `R + tD` in f32.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }
}

/// The closed parameter interval `[tmin, tmax]` a query searches, as the
/// lecture's `intersect(ray, hit, tmin)`. The default is `[0, +inf]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    tmin: f32,
    tmax: f32,
}

impl Default for Interval {
    fn default() -> Self {
        Interval {
            tmin: 0.0,
            tmax: f32::INFINITY,
        }
    }
}

impl Interval {
    /// `[tmin, tmax]`: `tmin` finite, `tmax` finite or `+inf`, `tmin <= tmax`.
    ///
    /// ```
    /// use rayproof::geom::Interval;
    /// assert!(Interval::new(0.0, f32::INFINITY).is_ok());
    /// assert!(Interval::new(2.0, 1.0).is_err());
    /// ```
    pub fn new(tmin: f32, tmax: f32) -> Result<Self, GeomError> {
        let ok = tmin.is_finite() && !tmax.is_nan() && tmax != f32::NEG_INFINITY && tmin <= tmax;
        if ok {
            Ok(Interval { tmin, tmax })
        } else {
            Err(GeomError::BadInterval { tmin, tmax })
        }
    }
    /// Lower end (finite).
    pub fn tmin(&self) -> f32 {
        self.tmin
    }
    /// Upper end (finite or `+inf`).
    pub fn tmax(&self) -> f32 {
        self.tmax
    }
}

/// A closed axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    min: Vec3,
    max: Vec3,
}

impl Aabb {
    /// The box `[min, max]`; finite, `min <= max` on every axis (a flat or
    /// point box is allowed).
    pub fn new(min: Vec3, max: Vec3) -> Result<Self, GeomError> {
        let min = finite3("box.min", min)?;
        let max = finite3("box.max", max)?;
        for axis in 0..3 {
            if min[axis] > max[axis] {
                return Err(GeomError::InvertedBox {
                    axis,
                    min: min[axis],
                    max: max[axis],
                });
            }
        }
        Ok(Aabb { min, max })
    }
    /// Lower corner.
    pub fn min(&self) -> Vec3 {
        self.min
    }
    /// Upper corner.
    pub fn max(&self) -> Vec3 {
        self.max
    }
}

/// A sphere: the points at distance `radius` from `center` (a surface, not a
/// ball). A zero radius is allowed: the sphere is then one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    center: Vec3,
    radius: f32,
}

impl Sphere {
    /// The sphere of `center` and `radius`: finite, `radius >= 0`.
    ///
    /// ```
    /// use rayproof::geom::Sphere;
    /// use glam::Vec3;
    /// assert!(Sphere::new(Vec3::ZERO, 1.0).is_ok());
    /// assert!(Sphere::new(Vec3::ZERO, -1.0).is_err());
    /// ```
    pub fn new(center: Vec3, radius: f32) -> Result<Self, GeomError> {
        let center = finite3("sphere.center", center)?;
        let radius = finite("sphere.radius", radius)?;
        if radius < 0.0 {
            return Err(GeomError::NegativeRadius(radius));
        }
        Ok(Sphere { center, radius })
    }
    /// The centre.
    pub fn center(&self) -> Vec3 {
        self.center
    }
    /// The radius.
    pub fn radius(&self) -> f32 {
        self.radius
    }
}

/// A plane: the points `P` with `normal · P = offset` (the course's
/// `Plane { normal … offset … }`). The normal need not be unit length; it
/// orients the plane and scales `offset` with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    normal: Vec3,
    offset: f32,
}

impl Plane {
    /// The plane `normal · P = offset`: finite, `normal` non-zero.
    ///
    /// ```
    /// use rayproof::geom::Plane;
    /// use glam::Vec3;
    /// assert!(Plane::new(Vec3::Y, -1.0).is_ok());
    /// assert!(Plane::new(Vec3::ZERO, 0.0).is_err());
    /// ```
    pub fn new(normal: Vec3, offset: f32) -> Result<Self, GeomError> {
        let normal = finite3("plane.normal", normal)?;
        let offset = finite("plane.offset", offset)?;
        if normal == Vec3::ZERO {
            return Err(GeomError::ZeroNormal);
        }
        Ok(Plane { normal, offset })
    }
    /// The normal, as given.
    pub fn normal(&self) -> Vec3 {
        self.normal
    }
    /// The offset, as given.
    pub fn offset(&self) -> f32 {
        self.offset
    }
}

/// A triangle `a, b, c`. Degenerate (zero-area) triangles are valid input;
/// the tests report them as `degenerate` rather than rejecting them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    v: [Vec3; 3],
}

impl Triangle {
    /// The triangle with vertices `a`, `b`, `c`, all finite.
    pub fn new(a: Vec3, b: Vec3, c: Vec3) -> Result<Self, GeomError> {
        Ok(Triangle {
            v: [
                finite3("triangle[0]", a)?,
                finite3("triangle[1]", b)?,
                finite3("triangle[2]", c)?,
            ],
        })
    }
    /// The vertices in order.
    pub fn vertices(&self) -> [Vec3; 3] {
        self.v
    }
}

/// A closed 2D polygon: vertices in order, the last joined to the first.
/// Repeated and collinear vertices, horizontal edges and self-intersections
/// are all allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon2 {
    v: Vec<Vec2>,
}

impl Polygon2 {
    /// A polygon of at least three finite vertices.
    pub fn new(vertices: Vec<Vec2>) -> Result<Self, GeomError> {
        check_count(vertices.len())?;
        for (i, p) in vertices.iter().enumerate() {
            finite2(&format!("polygon[{i}]"), *p)?;
        }
        Ok(Polygon2 { v: vertices })
    }
    /// The vertices in order.
    pub fn vertices(&self) -> &[Vec2] {
        &self.v
    }
    /// The edges `(v[i], v[i+1 mod n])`.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let n = self.v.len();
        (0..n).map(move |i| (self.v[i], self.v[(i + 1) % n]))
    }
}

/// A closed 3D polygon, meant to be planar; see [`crate::query::ray_polygon`]
/// for the plane a non-planar one is given.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon3 {
    v: Vec<Vec3>,
}

impl Polygon3 {
    /// A polygon of at least three finite vertices.
    pub fn new(vertices: Vec<Vec3>) -> Result<Self, GeomError> {
        check_count(vertices.len())?;
        for (i, p) in vertices.iter().enumerate() {
            finite3(&format!("polygon[{i}]"), *p)?;
        }
        Ok(Polygon3 { v: vertices })
    }
    /// The vertices in order.
    pub fn vertices(&self) -> &[Vec3] {
        &self.v
    }
}

fn check_count(count: usize) -> Result<(), GeomError> {
    if count < 3 {
        Err(GeomError::TooFewVertices {
            field: "polygon".to_string(),
            count,
        })
    } else {
        Ok(())
    }
}
