//! The vocabulary every test speaks: where an exact hit lies
//! ([`Location`]), the exact verdict ([`ExactVerdict`], its `t` as
//! [`ExactT`]), a form's answer ([`Answer`]), the robust verdict
//! ([`RobustOf`]), the conventions a case states ([`Conventions`]), and
//! what a closest-hit claim's triangle is ([`PrimIs`], [`HoleKind`]).
//!
//! It sits below the tests ([`crate::query`]) and the toolkits they are
//! written with: every layer above reads and writes verdicts in these
//! words, and nothing here knows a test.

use crate::arith::root::Root;
use crate::arith::{Fraction, Precision, Real};
use serde::{Deserialize, Serialize};
use serde_json::Value;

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
    /// A sphere hit where the ray touches it: the discriminant is exactly 0.
    Tangent,
    /// A sphere hit where the ray crosses it: the discriminant is positive.
    Secant,
}

impl Location {
    /// Every location, in declaration order.
    pub const ALL: &'static [Location] = &[
        Location::Interior,
        Location::Face,
        Location::Edge,
        Location::Corner,
        Location::Vertex,
        Location::Inside,
        Location::Outside,
        Location::Boundary,
        Location::Parallel,
        Location::Degenerate,
        Location::Tangent,
        Location::Secant,
    ];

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
            Location::Tangent => "tangent",
            Location::Secant => "secant",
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
    /// Closest hit: every triangle the ray meets at the closest `t`,
    /// ascending (empty on a miss).
    pub prims: Option<Vec<u32>>,
    /// Sphere: the exact `t` of a hit where it is irrational, a root of a
    /// quadratic (`t` is then `None`).
    pub t_root: Option<Root>,
}

/// The exact `t` of a verdict: a fraction, or a quadratic's root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExactT<'a> {
    /// A rational `t`.
    Rational(&'a Fraction),
    /// An irrational `t`: a root of a quadratic.
    Root(&'a Root),
}

impl ExactT<'_> {
    /// The nearest float of precision `P`, ties to even.
    pub fn round<P: Real>(&self) -> P {
        match self {
            ExactT::Rational(t) => t.round::<P>(),
            ExactT::Root(r) => r.round::<P>(),
        }
    }
    /// The nearest float of `precision`, as an f64.
    pub(crate) fn round_in(&self, precision: Precision) -> f64 {
        match precision {
            Precision::F32 => f64::from(self.round::<f32>()),
            Precision::F64 => self.round::<f64>(),
        }
    }
    /// Compares with a finite float, exactly.
    pub fn cmp_float(&self, x: f64) -> std::cmp::Ordering {
        match self {
            ExactT::Rational(t) => t.cmp_float(x),
            ExactT::Root(r) => r.cmp_float(x),
        }
    }
    /// An f64 approximation.
    pub(crate) fn approx(&self) -> f64 {
        match self {
            ExactT::Rational(t) => t.approx(),
            ExactT::Root(r) => r.approx(),
        }
    }
}

impl std::fmt::Display for ExactT<'_> {
    /// `p/q`, or `root:smaller:A,B,C` / `root:larger:A,B,C`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExactT::Rational(t) => t.fmt(f),
            ExactT::Root(r) => r.fmt(f),
        }
    }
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
    /// The slab forms: the exit parameter of a hit.
    pub t_exit: Option<f64>,
    /// Closest-hit forms: the triangle hit.
    pub prim: Option<u32>,
}

impl ExactVerdict {
    /// A miss with nothing more to say (fields are filled in as known).
    pub(crate) fn miss() -> Self {
        ExactVerdict::default()
    }

    /// The verdict in words, for notes and failure messages.
    pub fn describe(&self) -> String {
        let what = if self.hit { "hit" } else { "miss" };
        let loc = self
            .location
            .map(|l| format!(" ({})", l.name()))
            .unwrap_or_default();
        match (self.exact_t(), self.winding) {
            (_, Some(w)) => format!("{what}{loc} (winding {w})"),
            (Some(t), _) => format!("{what}{loc} at t = {t}"),
            _ => format!("{what}{loc}"),
        }
    }

    /// The exact `t`: [`ExactVerdict::t`], else [`ExactVerdict::t_root`].
    pub fn exact_t(&self) -> Option<ExactT<'_>> {
        self.t
            .as_ref()
            .map(ExactT::Rational)
            .or(self.t_root.as_ref().map(ExactT::Root))
    }

    /// The decision a robust form makes, with the exact `t` and `t_exit`
    /// as fractions where the verdict has them.
    pub(crate) fn from_robust<P>(
        r: &RobustOf<P>,
        t: Option<Fraction>,
        t_exit: Option<Fraction>,
    ) -> Self {
        ExactVerdict {
            hit: r.hit,
            t,
            location: r.location,
            winding: r.winding,
            crossings: r.crossings,
            front_face: r.front_face,
            t_exit,
            prims: r.prim.map(|p| vec![p]),
            t_root: None,
        }
    }

    /// The same verdict as the robust form's shape: `t` and `t_exit`
    /// correctly rounded to `P`.
    pub fn rounded<P: Real>(&self) -> RobustOf<P> {
        RobustOf {
            hit: self.hit,
            t: self.exact_t().map(|t| t.round::<P>()),
            location: self.location,
            winding: self.winding,
            crossings: self.crossings,
            front_face: self.front_face,
            t_exit: self.t_exit.as_ref().map(Fraction::round::<P>),
            prim: self.prims.as_ref().and_then(|p| p.first().copied()),
        }
    }
}

impl Answer {
    /// A 3D answer from a form's `t` of any precision.
    pub(crate) fn hit_at<F: Real>(t: Option<F>) -> Self {
        Answer {
            hit: t.is_some(),
            t: t.map(Real::to_f64),
            winding: None,
            crossings: None,
            t_exit: None,
            prim: None,
        }
    }

    /// The same answer with the hit dropped (by a convention).
    pub(crate) fn missed(self) -> Self {
        Answer {
            hit: false,
            t: None,
            t_exit: None,
            prim: None,
            ..self
        }
    }

    /// Whether this answer decides the query as an exact verdict with
    /// `hit` and `winding` does: the same hit or miss and, where both give
    /// one, the same winding number. (For the crossing test, the same hit
    /// is the same parity.)
    pub(crate) fn agrees_with(&self, hit: bool, winding: Option<i64>) -> bool {
        self.hit == hit
            && match (self.winding, winding) {
                (Some(a), Some(b)) => a == b,
                _ => true,
            }
    }

    /// `Answer::agrees_with` an exact verdict, and where both name the
    /// triangle hit (a closest hit), the answer's is among the exact ones.
    pub fn agrees(&self, exact: &ExactVerdict) -> bool {
        self.agrees_with(exact.hit, exact.winding)
            && match (self.hit, self.prim, &exact.prims) {
                (true, Some(p), Some(prims)) => prims.contains(&p),
                _ => true,
            }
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
    /// Ray tests: the interval is `(tmin, tmax]`, so a hit at exactly
    /// `t = tmin` does not count (a case's `"tmin_open": true`).
    pub tmin_open: bool,
}

/// A convention a case may state, as the case format names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Convention {
    /// `cull`: one- or two-sided triangles and polygons.
    Cull,
    /// `tie`: the 2D tie rule.
    Tie,
    /// `tmin_open`: an open lower end of the ray interval.
    TminOpen,
}

impl Convention {
    /// The case field that states it.
    pub(crate) fn field(self) -> &'static str {
        match self {
            Convention::Cull => "cull",
            Convention::Tie => "tie",
            Convention::TminOpen => "tmin_open",
        }
    }
}

/// The conventions of a ray test of a primitive with no sides and no 2D
/// step (slab, sphere, plane): only the interval's lower end.
pub const RAY_CONVENTIONS: &[Convention] = &[Convention::TminOpen];
/// The conventions of a ray test of triangles: sides and the interval.
pub const TRIANGLE_CONVENTIONS: &[Convention] = &[Convention::Cull, Convention::TminOpen];
/// The conventions of a 2D test: the tie rule only.
pub const PLANAR_CONVENTIONS: &[Convention] = &[Convention::Tie];

/// The conventions every rug cross-check is made under: the defaults,
/// back-face culling with an open `tmin`, and the right/up tie rule.
pub const CHECKED_CONVENTIONS: [Conventions; 3] = [
    Conventions {
        cull: Cull::None,
        tie: Tie::LeftDown,
        tmin_open: false,
    },
    Conventions {
        cull: Cull::Back,
        tie: Tie::LeftDown,
        tmin_open: true,
    },
    Conventions {
        cull: Cull::None,
        tie: Tie::RightUp,
        tmin_open: false,
    },
];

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
    /// Closest hit: the first of the triangles hit at the closest `t`.
    pub prim: Option<u32>,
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
        prim: None,
    }
}

/// Where the ray meets a claimed triangle of a closest hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrimIs {
    /// At the closest `t`: the claim names one of `prims`.
    Among,
    /// At a greater `t`: a farther triangle than the closest.
    Farther,
    /// Not at all, but it shares a vertex with a triangle of `prims`: the
    /// rounding-level swap across a shared edge or vertex.
    Neighbour,
    /// Not at all (within the interval, under the conventions), and it
    /// shares no vertex with the closest triangles.
    Missed,
}

impl PrimIs {
    /// The name a judge row gives (`prim_is`).
    pub(crate) fn name(self) -> &'static str {
        match self {
            PrimIs::Among => "among",
            PrimIs::Farther => "farther",
            PrimIs::Neighbour => "neighbour",
            PrimIs::Missed => "missed",
        }
    }
}

/// Why a claimed triangle cannot be judged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ClaimError {
    /// The test's claims name no triangle.
    #[error("`claim.{field}` is not a claim field of a {test} case")]
    NotAField {
        /// `prim` or `vertices`.
        field: &'static str,
        /// The case's test.
        test: &'static str,
    },
    /// `claim.prim` is past the mesh's triangles.
    #[error("`claim.prim` {prim} is not a triangle of the mesh: it has {count} (0 to {})", count - 1)]
    NoSuchPrim {
        /// The index claimed.
        prim: u64,
        /// The mesh's triangles.
        count: usize,
    },
    /// `claim.vertices` names a vertex past the mesh's.
    #[error("`claim.vertices` names vertex {vertex}: the mesh has {count} (0 to {})", count.saturating_sub(1))]
    NoSuchVertex {
        /// The vertex index claimed.
        vertex: u64,
        /// The mesh's vertices.
        count: usize,
    },
    /// No triangle of the mesh has the three claimed vertices.
    #[error("`claim.vertices` {0:?}: no triangle of the mesh has these three vertices")]
    NoTriangle([u64; 3]),
}

/// The triangle a closest-hit claim names: by its index in the mesh
/// (`prim`), or by its three vertex indices in any order (`vertices`, for
/// a BVH that renumbers its triangles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClaimedPrim {
    /// `claim.prim`.
    Index(u64),
    /// `claim.vertices`.
    Vertices([u64; 3]),
}

/// Whether a hole (an exact hit that no triangle was claimed for) is a
/// crack or a graze: whether the closed triangles the exact rule hits at
/// the closest point cover a neighbourhood of it as seen along the ray
/// (`query::triangle::hole_kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HoleKind {
    /// The triangles cover a neighbourhood of the point, seen along the
    /// ray: every ray near it meets them there, so a watertight renderer
    /// that misses every one lets the ray through the surface (a shared
    /// edge, a vertex inside the surface, a corner entered).
    Crack,
    /// Some rays arbitrarily close pass beside them (a silhouette edge or
    /// vertex, a boundary, a concave silhouette corner, a reflex vertex
    /// only touched, a pinch): a watertight renderer may rightly miss.
    Graze,
}

impl HoleKind {
    /// The name rows and reports use: `crack` or `graze`.
    pub(crate) fn name(self) -> &'static str {
        match self {
            HoleKind::Crack => "crack",
            HoleKind::Graze => "graze",
        }
    }
}

/// Under an open lower end (`tmin_open`), a test whose hit is one `t`
/// (a triangle, a polygon, a plane) misses where that `t` is exactly
/// `tmin`: the verdict with the hit removed (its `front_face` kept: the
/// ray still meets the plane).
pub fn open_at_tmin<F: Real>(v: ExactVerdict, tmin: F, c: &Conventions) -> ExactVerdict {
    if c.tmin_open
        && v.hit
        && v.t
            .as_ref()
            .is_some_and(|t| t.cmp_float(tmin.to_f64()) == std::cmp::Ordering::Equal)
    {
        ExactVerdict {
            hit: false,
            t: None,
            location: None,
            t_exit: None,
            t_root: None,
            ..v
        }
    } else {
        v
    }
}

/// [`open_at_tmin`] for a robust verdict, whose `t` is rounded: the exact
/// `t` equals `tmin` only if the rounded one does, and then the exact
/// verdict (`exact`, computed only in that case) decides.
pub(crate) fn open_at_tmin_robust<P: Real, F: Real>(
    r: RobustOf<P>,
    tmin: F,
    c: &Conventions,
    exact: impl FnOnce() -> ExactVerdict,
) -> RobustOf<P> {
    if c.tmin_open && r.hit && r.t.is_some_and(|t| t.to_f64() == tmin.to_f64()) {
        let e = open_at_tmin(exact(), tmin, c);
        if !e.hit {
            return RobustOf {
                hit: false,
                t: None,
                location: None,
                t_exit: None,
                ..r
            };
        }
    }
    r
}

/// The exact verdict as the JSON object `check` and `judge` print (keys
/// in this order; absent ones are not printed, `null` ones are).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactRow {
    /// Hit (inside).
    pub hit: bool,
    /// The exact `t` as a reduced fraction `p/q` (`null` on a miss);
    /// absent for 2D queries.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<Value>,
    /// The f32 nearest the exact `t` (f32 cases of `check`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_f32: Option<Value>,
    /// The float of the case's precision nearest the exact `t`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_nearest: Option<Value>,
    /// Where the hit lies (`null` when nowhere).
    pub location: Option<&'static str>,
    /// The winding number (winding queries).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub winding: Option<i64>,
    /// The crossing count (crossing queries).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossings: Option<u64>,
    /// Whether the ray meets the front face (triangles and polygons).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front_face: Option<bool>,
    /// The exact exit `t` of a slab hit, `p/q`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_exit: Option<String>,
    /// A closest hit: every triangle at the closest `t`, ascending.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prims: Option<Vec<u32>>,
}

impl ExactRow {
    /// The row of `e`. 2D queries (`planar`) have no `t` and print none;
    /// `precision` names the float the nearest `t` rounds to (printed as
    /// `t_f32` for f32, as the spec has it, else `t_nearest`).
    pub fn new(e: &ExactVerdict, planar: bool, precision: Precision) -> ExactRow {
        let mut row = ExactRow {
            hit: e.hit,
            t: None,
            t_f32: None,
            t_nearest: None,
            location: e.location.map(|l| l.name()),
            winding: e.winding,
            crossings: e.crossings,
            front_face: e.front_face,
            t_exit: e.t_exit.as_ref().map(Fraction::to_string),
            prims: e.prims.clone(),
        };
        if !planar {
            row.t = Some(
                e.exact_t()
                    .map_or(Value::Null, |t| Value::String(t.to_string())),
            );
            let nearest = e
                .exact_t()
                .map_or(Value::Null, |t| precision.num(t.round_in(precision)));
            if precision == Precision::F64 {
                row.t_nearest = Some(nearest);
            } else {
                row.t_f32 = Some(nearest);
            }
        }
        row
    }
}

/// [`ExactRow`] as a JSON value.
pub fn exact_value_in(e: &ExactVerdict, planar: bool, precision: Precision) -> Value {
    serde_json::to_value(ExactRow::new(e, planar, precision)).expect("a row always serializes")
}

/// [`exact_value_in`] for an f32 case.
#[cfg(feature = "rug")]
pub(crate) fn exact_value(e: &ExactVerdict, planar: bool) -> Value {
    exact_value_in(e, planar, Precision::F32)
}
