//! The lecture's ray-casting tests, one module each, every one in f32 and in
//! exact rational arithmetic, with the statement of what it decides in the
//! module doc.
//!
//! Each module exposes typed functions (`slab::exact`, `slab::textbook`, …)
//! returning rich records, plus a [`Test`] implementation that reduces them
//! to the common [`ExactVerdict`] / [`F32Verdict`] the harness, the fuzz
//! targets and `check` compare.

pub mod barycentric;
pub mod crossing;
pub mod plane;
pub mod plucker;
pub mod ray_polygon;
pub mod slab;
pub mod sphere;
pub mod winding;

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

/// The exact answer to a query, common to all tests.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactVerdict {
    /// Hit (3D tests) or inside by the rule (2D tests).
    pub hit: bool,
    /// The exact ray parameter of the hit (the entry for slab), reduced.
    pub t: Option<Rational>,
    /// Where the hit lies; see each module for the values it gives.
    pub location: Option<Location>,
    /// The winding number (winding test, and ray_polygon under the winding rule).
    pub winding: Option<i64>,
    /// The number of crossings counted (crossing test, ray_polygon under the crossing rule).
    pub crossings: Option<u64>,
}

/// An f32 answer to a query, common to all tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct F32Verdict {
    /// Hit (3D tests) or inside by the rule (2D tests).
    pub hit: bool,
    /// The f32 ray parameter of the hit.
    pub t: Option<f32>,
    /// The winding number, where the test computes one.
    pub winding: Option<i64>,
    /// The number of crossings counted, where the test counts them.
    pub crossings: Option<u64>,
}

impl ExactVerdict {
    /// A miss with nothing more to say (fields are filled in as known).
    pub fn miss() -> Self {
        ExactVerdict {
            hit: false,
            t: None,
            location: None,
            winding: None,
            crossings: None,
        }
    }
}

impl F32Verdict {
    /// A 3D answer.
    pub fn hit_at(t: Option<f32>) -> Self {
        F32Verdict {
            hit: t.is_some(),
            t,
            winding: None,
            crossings: None,
        }
    }

    /// Whether this answer decides the query as `exact` does: the same hit or
    /// miss and, where both give one, the same winding number. (For the
    /// crossing test, the same hit is the same parity.)
    pub fn agrees(&self, exact: &ExactVerdict) -> bool {
        self.hit == exact.hit
            && match (self.winding, exact.winding) {
                (Some(a), Some(b)) => a == b,
                _ => true,
            }
    }
}

/// An f32 form of a test: a name, the function, and its certificate.
pub struct Form<I> {
    /// The name reports use, e.g. `textbook` or `fast`.
    pub name: &'static str,
    /// Runs the form.
    pub run: fn(&I) -> F32Verdict,
    /// Whether the form's documented error bound guarantees its answer for
    /// this input (see [`crate::bound`]); `false` where no bound is known.
    /// A certified answer that differs from the exact one is a bug.
    pub certified: fn(&I) -> bool,
}

/// The certificate of a form with no known bound.
pub fn no_bound<I>(_: &I) -> bool {
    false
}

/// One lecture test as the harness sees it: one statement, decided exactly
/// and by one or more f32 forms (the first is the form the slides give).
pub trait Test {
    /// The query's input.
    type Input;
    /// The name used in case files: `slab`, `crossing`, ….
    const NAME: &'static str;
    /// Decides the query exactly.
    fn exact(input: &Self::Input) -> ExactVerdict;
    /// The f32 forms, primary first.
    fn forms() -> &'static [Form<Self::Input>];
}

/// The exact parameter interval: `tmin` and `tmax` (None for +inf).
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
pub(crate) fn in_interval(t: &Rational, tmin: &Rational, tmax: &Option<Rational>) -> bool {
    t >= tmin && tmax.as_ref().is_none_or(|m| t <= m)
}

/// A ray against a triangle: the input of the barycentric and Plücker tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleInput {
    /// The ray.
    pub ray: crate::geom::Ray,
    /// The parameter interval searched.
    pub interval: crate::geom::Interval,
    /// The triangle.
    pub triangle: crate::geom::Triangle,
}

/// A 2D point against a polygon: the input of the crossing and winding
/// tests. Built by [`PointInput::new`], so the point is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct PointInput {
    point: glam::Vec2,
    polygon: crate::geom::Polygon2,
}

impl PointInput {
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
        point: glam::Vec2,
        polygon: crate::geom::Polygon2,
    ) -> Result<Self, crate::geom::GeomError> {
        crate::geom::finite("point[0]", point.x)?;
        crate::geom::finite("point[1]", point.y)?;
        Ok(PointInput { point, polygon })
    }
    /// The point.
    pub fn point(&self) -> glam::Vec2 {
        self.point
    }
    /// The polygon.
    pub fn polygon(&self) -> &crate::geom::Polygon2 {
        &self.polygon
    }
}
