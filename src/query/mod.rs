//! The lecture's ray-casting tests, one module each, every one in f32 and in
//! exact rational arithmetic, with the statement of what it decides in the
//! module doc.
//!
//! Each module exposes typed functions (`slab::exact`, `slab::textbook`, …)
//! returning rich records, plus a [`Test`] implementation that reduces them
//! to the common [`ExactVerdict`] / [`Answer`] the harness, the fuzz
//! targets and `check` compare.

pub mod barycentric;
pub mod crossing;
#[cfg(feature = "rug")]
pub mod plane;
pub mod plucker;
pub mod ray_polygon;
pub mod slab;
#[cfg(feature = "rug")]
pub mod sphere;
pub mod triangle;
pub mod winding;

use crate::arith::{Fraction, Real};
#[cfg(feature = "rug")]
use rug::Rational;
use serde::{Deserialize, Serialize};

/// Where an exact hit (or a 2D point) lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Location {
    /// Strictly inside a triangle, polygon or box.
    Interior,
    /// On exactly one face of a box.
    Face,
    /// On an edge (of a triangle or polygon: not at a vertex; of a box: on two faces).
    Edge,
    /// On three faces of a box.
    Corner,
    /// At a vertex of a triangle or polygon.
    Vertex,
    /// 2D: strictly inside by the query's fill rule.
    Inside,
    /// 2D: strictly outside by the query's fill rule.
    Outside,
    /// 2D: exactly on an edge or vertex.
    Boundary,
    /// The ray never meets the primitive's plane (or lies in it).
    Parallel,
    /// The primitive has zero area, so there is no plane to meet.
    Degenerate,
}

impl Location {
    /// The name used in case files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Location::Interior => "interior",
            Location::Face => "face",
            Location::Edge => "edge",
            Location::Corner => "corner",
            Location::Vertex => "vertex",
            Location::Inside => "inside",
            Location::Outside => "outside",
            Location::Boundary => "boundary",
            Location::Parallel => "parallel",
            Location::Degenerate => "degenerate",
        }
    }
}

/// The exact answer to a query, common to all tests: what the fast exact
/// (robust) forms and the rug reference both produce, and what `check`
/// prints.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExactVerdict {
    /// Hit (3D tests) or inside by the rule (2D tests).
    pub hit: bool,
    /// The exact ray parameter of the hit (the entry for slab), reduced.
    pub t: Option<Fraction>,
    /// Where the hit lies; see each module for the values it gives.
    pub location: Option<Location>,
    /// The winding number (winding test, and ray_polygon under the winding rule).
    pub winding: Option<i64>,
    /// The number of crossings counted (crossing test, ray_polygon under the crossing rule).
    pub crossings: Option<u64>,
    /// Triangles and polygons, when the ray meets the plane: whether it
    /// meets the front face (`D · n < 0`).
    pub front_face: Option<bool>,
    /// Slab: the exact exit parameter `tfar` of a hit.
    pub t_exit: Option<Fraction>,
}

/// What a form (f32 or f64) answers, common to all tests. `t` holds the
/// form's own value (an f32 one converts exactly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Answer {
    /// Hit (3D tests) or inside by the rule (2D tests).
    pub hit: bool,
    /// The form's ray parameter of the hit, in its precision.
    pub t: Option<f64>,
    /// The winding number, where the test computes one.
    pub winding: Option<i64>,
    /// The number of crossings counted, where the test counts them.
    pub crossings: Option<u64>,
}

impl ExactVerdict {
    /// A miss with nothing more to say (fields are filled in as known).
    pub fn miss() -> Self {
        ExactVerdict::default()
    }

    /// The decision a robust form makes, with the exact `t` and `t_exit`
    /// as fractions where the verdict has them.
    pub fn from_robust<P>(r: &RobustOf<P>, t: Option<Fraction>, t_exit: Option<Fraction>) -> Self {
        ExactVerdict {
            hit: r.hit,
            t,
            location: r.location,
            winding: r.winding,
            crossings: r.crossings,
            front_face: r.front_face,
            t_exit,
        }
    }

    /// The same verdict as the robust form's shape: `t` and `t_exit`
    /// correctly rounded to `P`.
    pub fn rounded<P: Real>(&self) -> RobustOf<P> {
        RobustOf {
            hit: self.hit,
            t: self.t.as_ref().map(Fraction::round::<P>),
            location: self.location,
            winding: self.winding,
            crossings: self.crossings,
            front_face: self.front_face,
            t_exit: self.t_exit.as_ref().map(Fraction::round::<P>),
        }
    }
}

impl Answer {
    /// A 3D answer from a form's `t` of any precision.
    pub fn hit_at<F: Real>(t: Option<F>) -> Self {
        Answer {
            hit: t.is_some(),
            t: t.map(Real::to_f64),
            winding: None,
            crossings: None,
        }
    }

    /// Whether this answer decides the query as an exact verdict with
    /// `hit` and `winding` does: the same hit or miss and, where both give
    /// one, the same winding number. (For the crossing test, the same hit
    /// is the same parity.)
    pub fn agrees_with(&self, hit: bool, winding: Option<i64>) -> bool {
        self.hit == hit
            && match (self.winding, winding) {
                (Some(a), Some(b)) => a == b,
                _ => true,
            }
    }

    /// [`Answer::agrees_with`] an exact verdict.
    pub fn agrees(&self, exact: &ExactVerdict) -> bool {
        self.agrees_with(exact.hit, exact.winding)
    }
}

/// Which side of a triangle or polygon counts (a case's `cull`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Cull {
    /// Two-sided: both faces are hit (the default).
    #[default]
    None,
    /// One-sided: only the front face, where `D · n < 0`, is hit.
    Back,
}

/// How a 2D point exactly on an edge or level with a vertex is decided (a
/// case's `tie`): as the point nudged by an infinitesimal perturbation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tie {
    /// Nudged by `(−δ, −ε)`, `0 < ε ≪ δ`: a vertex on the ray counts as
    /// above it, a point on an edge as left of it (the default).
    #[default]
    LeftDown,
    /// Nudged by `(+δ, +ε)`: a vertex on the ray counts as below it, a
    /// point on an edge as right of it — what PNPOLY-style code decides.
    RightUp,
}

/// The conventions under which an exact verdict is decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Conventions {
    /// Triangles and polygons: one- or two-sided.
    pub cull: Cull,
    /// 2D tests and ray_polygon's 2D step: the tie rule.
    pub tie: Tie,
}

/// The exact verdict as a robust form gives it: every decision exact and
/// the ray parameters as the nearest floats of precision `P` (ties to
/// even). Fields a test does not decide are `None`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobustOf<P> {
    /// Hit (3D tests) or inside by the rule (2D tests).
    pub hit: bool,
    /// The exact `t` of the hit (the entry for slab), correctly rounded.
    pub t: Option<P>,
    /// Where the hit lies (or why a miss is a miss: `parallel`,
    /// `degenerate`), as [`ExactVerdict::location`].
    pub location: Option<Location>,
    /// The winding number (winding test, ray_polygon under the winding rule).
    pub winding: Option<i64>,
    /// The number of crossings counted (crossing, ray_polygon under crossing).
    pub crossings: Option<u64>,
    /// Triangles and polygons, when the ray meets the plane: whether it
    /// meets the front face (`D · n < 0`).
    pub front_face: Option<bool>,
    /// Slab: the exit parameter `tfar`, correctly rounded.
    pub t_exit: Option<P>,
}

/// A robust verdict with t as the nearest f32.
pub type Robust = RobustOf<f32>;

/// A 2D robust verdict (no `t`) in another precision's shape.
pub fn without_t<P, Q>(r: &RobustOf<P>) -> RobustOf<Q> {
    RobustOf {
        hit: r.hit,
        t: None,
        location: r.location,
        winding: r.winding,
        crossings: r.crossings,
        front_face: r.front_face,
        t_exit: None,
    }
}

/// A form of a test: a name, the precision it computes in, the function,
/// and its certificate.
pub struct Form<I> {
    /// The name reports use, e.g. `textbook` or `fast`.
    pub name: &'static str,
    /// `"f32"` or `"f64"`: the precision of its arithmetic (and of its `t`).
    pub precision: &'static str,
    /// Runs the form.
    pub run: fn(&I) -> Answer,
    /// Whether the form's documented error bound guarantees its answer for
    /// this input (see [`crate::bound`]); `false` where no bound is known.
    /// A certified answer that differs from the exact one is a bug.
    pub certified: fn(&I) -> bool,
}

/// The certificate of a form with no known bound.
pub fn no_bound<I>(_: &I) -> bool {
    false
}

/// One lecture test as the harness sees it: one statement, decided
/// exactly by a fast robust form and by the rug reference, and by one or
/// more f32 forms (the first is the form the slides give).
pub trait Test {
    /// The query's input.
    type Input;
    /// The name used in case files: `slab`, `crossing`, ….
    const NAME: &'static str;
    /// The robust form: the exact decision, `t` the nearest f32.
    fn robust(input: &Self::Input, conventions: &Conventions) -> Robust;
    /// The robust form with `t` the nearest f64.
    fn robust64(input: &Self::Input, conventions: &Conventions) -> RobustOf<f64>;
    /// The exact verdict by the fast exact arithmetic, with `t` as a
    /// reduced fraction.
    fn exact(input: &Self::Input, conventions: &Conventions) -> ExactVerdict;
    /// The exact verdict by the independent rug (GMP) reference.
    #[cfg(feature = "rug")]
    fn reference(input: &Self::Input, conventions: &Conventions) -> ExactVerdict;
    /// The f32 forms, primary first.
    fn forms() -> &'static [Form<Self::Input>];
}

/// The exact parameter interval: `tmin` and `tmax` (None for +inf).
#[cfg(feature = "rug")]
pub(crate) fn exact_interval(i: &crate::geom::Interval) -> (Rational, Option<Rational>) {
    let tmax = i.tmax();
    (
        crate::exact::q(i.tmin()),
        if tmax.is_finite() {
            Some(crate::exact::q(tmax))
        } else {
            None
        },
    )
}

/// `tmin <= t <= tmax` exactly.
#[cfg(feature = "rug")]
pub(crate) fn in_interval(t: &Rational, tmin: &Rational, tmax: &Option<Rational>) -> bool {
    t >= tmin && tmax.as_ref().is_none_or(|m| t <= m)
}

/// A ray against a triangle: the input of the barycentric and Plücker tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleInputOf<F: Real> {
    /// The ray.
    pub ray: crate::geom::RayOf<F>,
    /// The parameter interval searched.
    pub interval: crate::geom::IntervalOf<F>,
    /// The triangle.
    pub triangle: crate::geom::TriangleOf<F>,
}

/// An f32 ray–triangle query.
pub type TriangleInput = TriangleInputOf<f32>;

impl TriangleInput {
    /// The same query in precision `F` (exact: every f32 is an `F`), for
    /// the forms that compute in f64.
    #[inline]
    pub fn to_precision<F: Real>(&self) -> TriangleInputOf<F> {
        TriangleInputOf {
            ray: self.ray.to_precision(),
            interval: self.interval.to_precision(),
            triangle: self.triangle.to_precision(),
        }
    }
}

/// A 2D point against a polygon: the input of the crossing and winding
/// tests. Built by [`PointInputOf::new`], so the point is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct PointInputOf<F: Real> {
    point: F::V2,
    polygon: crate::geom::Polygon2Of<F>,
}

/// An f32 point-in-polygon query.
pub type PointInput = PointInputOf<f32>;

impl<F: Real> PointInputOf<F> {
    /// The query of `point` (finite) against `polygon`.
    ///
    /// ```
    /// use rayproof::geom::Polygon2;
    /// use rayproof::query::PointInput;
    /// use glam::Vec2;
    /// let tri = Polygon2::new(vec![Vec2::ZERO, Vec2::X, Vec2::Y]).unwrap();
    /// assert!(PointInput::new(Vec2::new(0.2, 0.2), tri.clone()).is_ok());
    /// assert!(PointInput::new(Vec2::new(f32::NAN, 0.0), tri).is_err());
    /// ```
    pub fn new(
        point: F::V2,
        polygon: crate::geom::Polygon2Of<F>,
    ) -> Result<Self, crate::geom::GeomError> {
        crate::geom::finite("point[0]", point[0])?;
        crate::geom::finite("point[1]", point[1])?;
        Ok(PointInputOf { point, polygon })
    }
    /// The point.
    #[inline]
    pub fn point(&self) -> F::V2 {
        self.point
    }
    /// The polygon.
    #[inline]
    pub fn polygon(&self) -> &crate::geom::Polygon2Of<F> {
        &self.polygon
    }
}
