//! Validated plain geometry: rays, parameter intervals, boxes, triangles and
//! polygons.
//!
//! Each type is generic over the precision of its coordinates
//! ([`Real`]: f32 or f64) and has a short alias for f32, the precision of
//! every lecture test (`Ray = RayOf<f32>`, …) and one for f64 cases
//! (`Ray64`, …), whose exact verdicts decide the f64 values as given.
//!
//! Every constructor checks its input and returns a [`GeomError`] naming the
//! offending field and value; nothing here panics on any f32, NaN and
//! infinities included. Once built, a value is known to hold only finite
//! coordinates, which is what lets [`crate::exact`] convert it to rationals
//! without a failure path.

use crate::arith::real::v3_from_f32;
use crate::arith::{Real, Vec3Like};
use thiserror::Error;

/// A coordinate as a message shows it: in f32 terms when it is an f32.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x.is_nan() || f64::from(x as f32) == x {
            write!(f, "{}", x as f32)
        } else {
            write!(f, "{x}")
        }
    }
}

/// Why a geometric value was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeomError {
    /// A coordinate is NaN or infinite.
    #[error("{field} is {value}, but coordinates must be finite")]
    NonFinite {
        /// Dotted path of the field, e.g. `ray.dir[1]`.
        field: String,
        /// The value given.
        value: Shown,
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
        min: Shown,
        /// `max` on that axis.
        max: Shown,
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
    NegativeRadius(Shown),
    /// A plane's normal is the zero vector.
    #[error("plane.normal is [0, 0, 0]: a plane needs a non-zero normal")]
    ZeroNormal,
    /// The parameter interval is not `tmin <= tmax` with finite `tmin`.
    #[error(
        "the interval [tmin, tmax] = [{tmin}, {tmax}] is invalid: tmin must be finite, tmax finite or +inf, and tmin <= tmax"
    )]
    BadInterval {
        /// Lower end.
        tmin: Shown,
        /// Upper end.
        tmax: Shown,
    },
}

/// Checks that `value` is finite, naming `field` otherwise.
pub(crate) fn finite<F: Real>(field: &str, value: F) -> Result<F, GeomError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GeomError::NonFinite {
            field: field.to_string(),
            value: Shown(value.to_f64()),
        })
    }
}

/// Checks that `value` is finite, naming the field `name()` otherwise (the
/// name is only built for an error).
fn finite_named<F: Real>(name: impl FnOnce() -> String, value: F) -> Result<F, GeomError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GeomError::NonFinite {
            field: name(),
            value: Shown(value.to_f64()),
        })
    }
}

fn finite3<F: Real>(field: &str, v: F::V3) -> Result<F::V3, GeomError> {
    for i in 0..3 {
        finite_named(|| format!("{field}[{i}]"), v[i])?;
    }
    Ok(v)
}

/// A ray `P(t) = R + tD`. The direction need not be normalised; every test
/// uses it exactly as given, so `t` is in units of `|D|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayOf<F: Real> {
    origin: F::V3,
    dir: F::V3,
}

/// An f32 ray.
pub type Ray = RayOf<f32>;
/// An f64 ray.
pub type Ray64 = RayOf<f64>;

impl<F: Real> RayOf<F> {
    /// A ray from `origin` along `dir`; both finite, `dir` non-zero.
    ///
    /// ```
    /// use rayproof::geom::Ray;
    /// use glam::Vec3;
    /// assert!(Ray::new(Vec3::ZERO, Vec3::X).is_ok());
    /// assert!(Ray::new(Vec3::ZERO, Vec3::ZERO).is_err());
    /// assert!(Ray::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::X).is_err());
    /// ```
    pub fn new(origin: F::V3, dir: F::V3) -> Result<Self, GeomError> {
        let origin = finite3::<F>("ray.origin", origin)?;
        let dir = finite3::<F>("ray.dir", dir)?;
        if dir == F::V3::ZERO {
            return Err(GeomError::ZeroDirection);
        }
        Ok(RayOf { origin, dir })
    }
    /// `R`.
    #[inline]
    pub fn origin(&self) -> F::V3 {
        self.origin
    }
    /// `D`.
    #[inline]
    pub fn dir(&self) -> F::V3 {
        self.dir
    }
    /// `R + tD` in this precision.
    pub fn at(&self, t: F) -> F::V3 {
        self.origin + self.dir * t
    }
}

impl Ray {
    /// The same ray in precision `F`: exact, every f32 is an `F`.
    ///
    /// ```
    /// use rayproof::geom::Ray;
    /// use glam::{DVec3, Vec3};
    /// let ray = Ray::new(Vec3::new(0.1, 0.0, 0.0), Vec3::X).unwrap();
    /// assert_eq!(ray.to_precision::<f64>().origin(), DVec3::new(0.1f32 as f64, 0.0, 0.0));
    /// ```
    #[inline]
    pub fn to_precision<F: Real>(&self) -> RayOf<F> {
        RayOf {
            origin: v3_from_f32::<F>(self.origin),
            dir: v3_from_f32::<F>(self.dir),
        }
    }
}

/// The closed parameter interval `[tmin, tmax]` a query searches, as the
/// lecture's `intersect(ray, hit, tmin)`. The default is `[0, +inf]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalOf<F: Real> {
    tmin: F,
    tmax: F,
}

/// An f32 interval.
pub type Interval = IntervalOf<f32>;
/// An f64 interval.
pub type Interval64 = IntervalOf<f64>;

impl<F: Real> Default for IntervalOf<F> {
    fn default() -> Self {
        IntervalOf {
            tmin: F::ZERO,
            tmax: F::INFINITY,
        }
    }
}

impl<F: Real> IntervalOf<F> {
    /// `[tmin, tmax]`: `tmin` finite, `tmax` finite or `+inf`, `tmin <= tmax`.
    ///
    /// ```
    /// use rayproof::geom::Interval;
    /// assert!(Interval::new(0.0, f32::INFINITY).is_ok());
    /// assert!(Interval::new(2.0, 1.0).is_err());
    /// ```
    pub fn new(tmin: F, tmax: F) -> Result<Self, GeomError> {
        let ok = tmin.is_finite() && !tmax.is_nan() && tmax != F::NEG_INFINITY && tmin <= tmax;
        if ok {
            Ok(IntervalOf { tmin, tmax })
        } else {
            Err(GeomError::BadInterval {
                tmin: Shown(tmin.to_f64()),
                tmax: Shown(tmax.to_f64()),
            })
        }
    }
    /// Lower end (finite).
    #[inline]
    pub fn tmin(&self) -> F {
        self.tmin
    }
    /// Upper end (finite or `+inf`).
    #[inline]
    pub fn tmax(&self) -> F {
        self.tmax
    }
}

impl Interval {
    /// The same interval in precision `F` (exact).
    #[inline]
    pub fn to_precision<F: Real>(&self) -> IntervalOf<F> {
        IntervalOf {
            tmin: F::from_f32(self.tmin),
            tmax: F::from_f32(self.tmax),
        }
    }
}

/// A closed axis-aligned box `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AabbOf<F: Real> {
    min: F::V3,
    max: F::V3,
}

/// An f32 box.
pub type Aabb = AabbOf<f32>;
/// An f64 box.
pub type Aabb64 = AabbOf<f64>;

impl<F: Real> AabbOf<F> {
    /// A box whose corners are already known valid (a hierarchy's).
    #[inline]
    pub(crate) fn from_finite(min: F::V3, max: F::V3) -> Self {
        AabbOf { min, max }
    }

    /// The box `[min, max]`; finite, `min <= max` on every axis (a flat or
    /// point box is allowed).
    pub fn new(min: F::V3, max: F::V3) -> Result<Self, GeomError> {
        let min = finite3::<F>("box.min", min)?;
        let max = finite3::<F>("box.max", max)?;
        for axis in 0..3 {
            if min[axis] > max[axis] {
                return Err(GeomError::InvertedBox {
                    axis,
                    min: Shown(min[axis].to_f64()),
                    max: Shown(max[axis].to_f64()),
                });
            }
        }
        Ok(AabbOf { min, max })
    }
    /// Lower corner.
    #[inline]
    pub fn min(&self) -> F::V3 {
        self.min
    }
    /// Upper corner.
    #[inline]
    pub fn max(&self) -> F::V3 {
        self.max
    }
}

impl Aabb {
    /// The same box in precision `F` (exact).
    #[inline]
    pub fn to_precision<F: Real>(&self) -> AabbOf<F> {
        AabbOf {
            min: v3_from_f32::<F>(self.min),
            max: v3_from_f32::<F>(self.max),
        }
    }
}

/// A sphere: the points at distance `radius` from `center` (a surface, not a
/// ball). A zero radius is allowed: the sphere is then one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereOf<F: Real> {
    center: F::V3,
    radius: F,
}

/// An f32 sphere.
pub type Sphere = SphereOf<f32>;

impl<F: Real> SphereOf<F> {
    /// The sphere of `center` and `radius`: finite, `radius >= 0`.
    ///
    /// ```
    /// use rayproof::geom::Sphere;
    /// use glam::Vec3;
    /// assert!(Sphere::new(Vec3::ZERO, 1.0).is_ok());
    /// assert!(Sphere::new(Vec3::ZERO, -1.0).is_err());
    /// ```
    pub fn new(center: F::V3, radius: F) -> Result<Self, GeomError> {
        let center = finite3::<F>("sphere.center", center)?;
        let radius = finite("sphere.radius", radius)?;
        if radius < F::ZERO {
            return Err(GeomError::NegativeRadius(Shown(radius.to_f64())));
        }
        Ok(SphereOf { center, radius })
    }
    /// The centre.
    #[inline]
    pub(crate) fn center(&self) -> F::V3 {
        self.center
    }
    /// The radius.
    #[inline]
    pub(crate) fn radius(&self) -> F {
        self.radius
    }
}

/// A plane: the points `P` with `normal · P = offset` (the course's
/// `Plane { normal … offset … }`). The normal need not be unit length; it
/// orients the plane and scales `offset` with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneOf<F: Real> {
    normal: F::V3,
    offset: F,
}

/// An f32 plane.
pub type Plane = PlaneOf<f32>;

impl<F: Real> PlaneOf<F> {
    /// The plane `normal · P = offset`: finite, `normal` non-zero.
    ///
    /// ```
    /// use rayproof::geom::Plane;
    /// use glam::Vec3;
    /// assert!(Plane::new(Vec3::Y, -1.0).is_ok());
    /// assert!(Plane::new(Vec3::ZERO, 0.0).is_err());
    /// ```
    pub fn new(normal: F::V3, offset: F) -> Result<Self, GeomError> {
        let normal = finite3::<F>("plane.normal", normal)?;
        let offset = finite("plane.offset", offset)?;
        if normal == F::V3::ZERO {
            return Err(GeomError::ZeroNormal);
        }
        Ok(PlaneOf { normal, offset })
    }
    /// The normal, as given.
    #[inline]
    pub(crate) fn normal(&self) -> F::V3 {
        self.normal
    }
    /// The offset, as given.
    #[inline]
    pub(crate) fn offset(&self) -> F {
        self.offset
    }
}

/// A triangle `a, b, c`. Degenerate (zero-area) triangles are valid input;
/// the tests report them as `degenerate` rather than rejecting them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleOf<F: Real> {
    v: [F::V3; 3],
}

/// An f32 triangle.
pub type Triangle = TriangleOf<f32>;
/// An f64 triangle.
pub type Triangle64 = TriangleOf<f64>;

impl<F: Real> TriangleOf<F> {
    /// The triangle with vertices `a`, `b`, `c`, all finite.
    pub fn new(a: F::V3, b: F::V3, c: F::V3) -> Result<Self, GeomError> {
        Ok(TriangleOf {
            v: [
                finite3::<F>("triangle[0]", a)?,
                finite3::<F>("triangle[1]", b)?,
                finite3::<F>("triangle[2]", c)?,
            ],
        })
    }
    /// The vertices in order.
    #[inline]
    pub fn vertices(&self) -> [F::V3; 3] {
        self.v
    }
    /// A triangle of vertices already known finite (a validated mesh's).
    #[inline]
    pub(crate) fn from_finite(v: [F::V3; 3]) -> Self {
        TriangleOf { v }
    }
}

impl Triangle {
    /// The same triangle in precision `F` (exact).
    #[inline]
    pub fn to_precision<F: Real>(&self) -> TriangleOf<F> {
        TriangleOf {
            v: self.v.map(v3_from_f32::<F>),
        }
    }
}

/// A closed 2D polygon: vertices in order, the last joined to the first.
/// Repeated and collinear vertices, horizontal edges and self-intersections
/// are all allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon2Of<F: Real> {
    v: Vec<F::V2>,
}

/// An f32 2D polygon.
pub type Polygon2 = Polygon2Of<f32>;
/// An f64 2D polygon.
pub type Polygon2_64 = Polygon2Of<f64>;

impl<F: Real> Polygon2Of<F> {
    /// A polygon of at least three finite vertices.
    pub fn new(vertices: Vec<F::V2>) -> Result<Self, GeomError> {
        check_count(vertices.len())?;
        for (i, p) in vertices.iter().enumerate() {
            for k in 0..2 {
                finite_named(|| format!("polygon[{i}][{k}]"), p[k])?;
            }
        }
        Ok(Polygon2Of { v: vertices })
    }
    /// The vertices in order.
    #[inline]
    pub fn vertices(&self) -> &[F::V2] {
        &self.v
    }
    /// The edges `(v[i], v[i+1 mod n])`.
    pub fn edges(&self) -> impl Iterator<Item = (F::V2, F::V2)> + '_ {
        let n = self.v.len();
        (0..n).map(move |i| (self.v[i], self.v[(i + 1) % n]))
    }
}

/// A closed 3D polygon, meant to be planar; see [`crate::query::ray_polygon`]
/// for the plane a non-planar one is given.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon3Of<F: Real> {
    v: Vec<F::V3>,
}

/// An f32 3D polygon.
pub type Polygon3 = Polygon3Of<f32>;
/// An f64 3D polygon.
pub type Polygon3_64 = Polygon3Of<f64>;

impl<F: Real> Polygon3Of<F> {
    /// A polygon of at least three finite vertices.
    pub fn new(vertices: Vec<F::V3>) -> Result<Self, GeomError> {
        check_count(vertices.len())?;
        for (i, p) in vertices.iter().enumerate() {
            for k in 0..3 {
                finite_named(|| format!("polygon[{i}][{k}]"), p[k])?;
            }
        }
        Ok(Polygon3Of { v: vertices })
    }
    /// The vertices in order.
    #[inline]
    pub fn vertices(&self) -> &[F::V3] {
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

/// What a test casts against its primitive: a ray (3D tests) or a point
/// (2D tests). Maps and minimisers move it; the generators aim it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Probe<F: Real> {
    /// A ray and the interval it is searched over.
    Ray(crate::geom::RayOf<F>, crate::geom::IntervalOf<F>),
    /// A 2D point.
    Point(F::V2),
}

/// A ray with every coordinate mapped (see [`Test::map`]).
pub(crate) fn map_ray<F: Real, G: Real>(
    ray: &crate::geom::RayOf<F>,
    pos: &dyn Fn(F) -> G,
    dir: &dyn Fn(F) -> G,
) -> Option<crate::geom::RayOf<G>> {
    crate::geom::RayOf::new(map3(ray.origin(), pos), map3(ray.dir(), dir)).ok()
}

/// A 3-vector with every component mapped.
pub(crate) fn map3<F: Real, G: Real>(v: F::V3, f: &dyn Fn(F) -> G) -> G::V3 {
    use crate::arith::Vec3Like;
    G::V3::new(f(v[0]), f(v[1]), f(v[2]))
}

/// A 2-vector with every component mapped.
pub(crate) fn map2<F: Real, G: Real>(v: F::V2, f: &dyn Fn(F) -> G) -> G::V2 {
    use crate::arith::Vec2Like;
    G::V2::new(f(v[0]), f(v[1]))
}

/// An interval in another precision. `t` is a ratio of lengths, which a
/// map that scales positions and directions alike leaves unchanged, so its
/// ends convert as numbers (exactly, from f32 to f64).
pub(crate) fn map_interval<F: Real, G: Real>(
    i: &crate::geom::IntervalOf<F>,
) -> Option<crate::geom::IntervalOf<G>> {
    crate::geom::IntervalOf::new(
        G::from_f64(i.tmin().to_f64()),
        G::from_f64(i.tmax().to_f64()),
    )
    .ok()
}

/// The probe of a ray input.
pub(crate) fn ray_probe<F: Real>(
    ray: &crate::geom::RayOf<F>,
    interval: &crate::geom::IntervalOf<F>,
) -> Probe<F> {
    Probe::Ray(*ray, *interval)
}
