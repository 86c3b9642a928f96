//! The lecture's ray-casting tests, one module each, every one in f32 and in
//! exact rational arithmetic, with the statement of what it decides in the
//! module doc.
//!
//! Each module exposes typed functions (`slab::reference`, `slab::textbook`, …)
//! returning rich records, plus a [`Test`] implementation that reduces them
//! to the common [`ExactVerdict`] / [`Answer`] the harness, the fuzz
//! targets and `check` compare.
//!
//! # Names
//!
//! * `reference…`: the statement in `rug` rationals, the oracle (with
//!   `exact_naive`, an independent second statement, where a test has one).
//!   [`Test::reference`] is it.
//! * `robust…`: the exact answer at near-f32 speed, an f64 filter with an
//!   integer exact stage behind it; `robust_exact` is that stage alone.
//!   [`Test::robust`] is it in f32, and [`Test::exact`] its verdict with
//!   `t` as a fraction (what `check` and `judge` compare claims with).
//! * the forms under study (`textbook`, `fast`, `pbrt`, …), each with its
//!   `…_certified` error bound.
//! * `…_of<F>` (a function with a precision parameter): the same function
//!   generic over the precision `F`.
//! * `Coords`: the f64 coordinates a robust form reads (every f32 and f64
//!   input converts exactly); [`crate::Query`] is a case's input, of any
//!   test.

pub mod barycentric;
pub mod batch;
pub mod closest_hit;
pub mod crossing;
pub mod plane;
pub mod plucker;
pub mod ray_polygon;
pub mod slab;
pub mod sphere;
pub mod triangle;
pub mod winding;

/// An exact `t` that is a root of a quadratic (a sphere's), where it is not
/// rational: the common verdict's [`ExactVerdict::t_root`].
pub use sphere::Root;

use crate::arith::{Fraction, Precision, Real};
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
    pub fn round_in(&self, precision: Precision) -> f64 {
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
    pub fn approx(&self) -> f64 {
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
    pub fn miss() -> Self {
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
    pub fn from_robust<P>(r: &RobustOf<P>, t: Option<Fraction>, t_exit: Option<Fraction>) -> Self {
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
    pub fn hit_at<F: Real>(t: Option<F>) -> Self {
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
    pub fn missed(self) -> Self {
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
    pub fn agrees_with(&self, hit: bool, winding: Option<i64>) -> bool {
        self.hit == hit
            && match (self.winding, winding) {
                (Some(a), Some(b)) => a == b,
                _ => true,
            }
    }

    /// [`Answer::agrees_with`] an exact verdict, and where both name the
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
    pub fn field(self) -> &'static str {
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

/// A form of a test: a name, the precision it computes in, the function,
/// its certificate, and how it states the conventions a case may give.
///
/// A form runs on the closed interval with no culling, as the slides (or
/// its paper) write it; the conventions are applied to its answer the way
/// a renderer applies them in the form's own precision
/// ([`Form::answer`]):
///
/// * `cull: back`: a hit the form's own face test ([`Form::front_face`])
///   finds back-facing is dropped; a form without one is not run on such
///   a case ([`Form::can_run`] says why).
/// * `tmin_open`: a hit at exactly `t = tmin` (for the slab, an exit at
///   `tmin`) is dropped, and the form is run again on `[next_up(tmin),
///   tmax]` (`t > tmin` in f32), which finds a sphere's second root.
/// * `tie`: a 2D form has a tie rule of its own ([`Form::tie`]), and is
///   judged against the exact verdict under that rule, not the case's.
pub struct Form<I> {
    /// The name reports use, e.g. `textbook` or `fast`.
    pub name: &'static str,
    /// The precision of its arithmetic (and of its `t`).
    pub precision: Precision,
    /// Runs the form (closed interval, two-sided).
    pub run: fn(&I) -> Answer,
    /// Whether the form's documented error bound guarantees its answer for
    /// this input (see [`crate::bound`]); `false` where no bound is known.
    /// A certified answer that differs from the exact one is a bug.
    pub certified: fn(&I) -> bool,
    /// The tie rule a 2D form decides by (`None`: the form states no rule,
    /// or is not 2D).
    pub tie: Option<Tie>,
    /// The form's face test in its precision: whether the ray meets the
    /// front face (`D · n < 0`), and whether its error bound guarantees
    /// that sign. `None`: the form cannot cull.
    pub front_face: Option<FaceTest<I>>,
    /// A form that applies the conventions itself (a closest hit: culling
    /// a triangle moves the answer to the next one, not to a miss): it
    /// runs instead of [`Form::run`], and its answer is taken as it is.
    pub run_under: Option<fn(&I, &Conventions) -> Answer>,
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
    pub fn name(self) -> &'static str {
        match self {
            PrimIs::Among => "among",
            PrimIs::Farther => "farther",
            PrimIs::Neighbour => "neighbour",
            PrimIs::Missed => "missed",
        }
    }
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

/// A form's face test: whether the ray meets the front face, and whether
/// the form's error bound guarantees that sign.
pub type FaceTest<I> = fn(&I) -> (bool, bool);

impl<I> Form<I> {
    /// A form with no tie rule and no face test.
    pub const fn new(
        name: &'static str,
        precision: Precision,
        run: fn(&I) -> Answer,
        certified: fn(&I) -> bool,
    ) -> Form<I> {
        Form {
            name,
            precision,
            run,
            certified,
            tie: None,
            front_face: None,
            run_under: None,
        }
    }

    /// The same form, applying the conventions itself.
    pub const fn with_conventions(self, run_under: fn(&I, &Conventions) -> Answer) -> Form<I> {
        Form {
            run_under: Some(run_under),
            ..self
        }
    }

    /// The same form deciding 2D ties by `tie`.
    pub const fn with_tie(self, tie: Tie) -> Form<I> {
        Form {
            tie: Some(tie),
            ..self
        }
    }

    /// The same form with a face test, so that it can cull.
    pub const fn with_front_face(self, front_face: FaceTest<I>) -> Form<I> {
        Form {
            front_face: Some(front_face),
            ..self
        }
    }

    /// The conventions the form is judged under on a case stating `c`:
    /// the case's, with the form's own tie rule where it has one.
    pub fn judged_under(&self, c: &Conventions) -> Conventions {
        Conventions {
            tie: self.tie.unwrap_or(c.tie),
            ..*c
        }
    }

    /// `Err(why)` when the form cannot honour the case's conventions (and
    /// so is not run on it).
    pub fn can_run(&self, c: &Conventions) -> Result<(), &'static str> {
        if c.cull == Cull::Back && self.front_face.is_none() && self.run_under.is_none() {
            Err("makes no face test, so cannot cull back faces")
        } else {
            Ok(())
        }
    }
}

impl<I: Clone> Form<I> {
    /// The form's answer under the case's conventions, and whether its
    /// error bound guarantees it (see the type's doc). `with_interval`
    /// gives the input searched over another interval (for the open
    /// lower end: a hit certified on `[next_up(tmin), tmax]` lies in
    /// `(tmin, tmax]`); `tmin` is the interval's lower end.
    pub fn answer(
        &self,
        input: &I,
        c: &Conventions,
        tmin: Option<f32>,
        with_tmin: impl Fn(f32) -> Option<I>,
    ) -> (Answer, bool) {
        if let Some(run) = self.run_under {
            return (run(input, c), (self.certified)(input));
        }
        let culled = |mut a: Answer, mut certified: bool| {
            if c.cull == Cull::Back
                && a.hit
                && let Some(face) = self.front_face
            {
                let (front, sure) = face(input);
                certified &= sure;
                if !front {
                    a = a.missed();
                }
            }
            (a, certified)
        };
        let (mut a, mut certified) = culled((self.run)(input), (self.certified)(input));
        if c.tmin_open
            && a.hit
            && let Some(tmin) = tmin
        {
            let end = a.t_exit.or(a.t);
            if end.is_some_and(|t| t == f64::from(tmin)) {
                // Exactly at tmin: what a renderer testing `t > tmin` in
                // f32 finds is the form run on `[next_up(tmin), tmax]`
                // (a sphere's second root, say). Whether the exact value
                // is at tmin too, no bound here can tell: not certified.
                a = match with_tmin(tmin.next_up()) {
                    Some(i) => culled((self.run)(&i), false).0,
                    None => a.missed(),
                };
                certified = false;
            } else {
                certified &= with_tmin(tmin.next_up())
                    .is_some_and(|i| (self.run)(&i).hit && (self.certified)(&i));
            }
        }
        (a, certified)
    }
}
/// The tie rule form `form` of test `test` declares where it is not the
/// default one ([`Tie::LeftDown`], which a case and the campaign state
/// unless told otherwise): the convention the form is judged under, for
/// reports to name beside its figures. `Some(Tie::RightUp)` for crossing's
/// `pnpoly`; `None` for a form that decides by the default rule or states
/// none, and for an unknown test or form.
///
/// ```
/// use rayproof::query::{Tie, own_tie};
/// assert_eq!(own_tie("crossing", "pnpoly"), Some(Tie::RightUp));
/// assert_eq!(own_tie("crossing", "textbook"), None);
/// assert_eq!(own_tie("slab", "fast"), None);
/// ```
pub fn own_tie(test: &str, form: &str) -> Option<Tie> {
    crate::with_test_named!(
        test,
        |T| T::forms()
            .iter()
            .find(|f| f.name == form)
            .and_then(|f| f.tie)
            .filter(|t| *t != Tie::default()),
        None
    )
}

/// The certificate of a form with no known bound.
pub fn no_bound<I>(_: &I) -> bool {
    false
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

/// One test: everything about it that the rest of the crate needs, in one
/// place (its folder under `src/query/`). The registry (`crate::registry!`
/// in `lib.rs`) lists every test once; every dispatcher — case reading and
/// writing, `check`, `judge`, the campaign, the maps, the generators, in
/// f32 and f64 alike — is derived from that list through this trait.
///
/// A test states one decision, decided exactly by a fast robust form
/// ([`Test::exact`], [`Test::robust`]) and by the independent rug
/// reference ([`Test::reference`]), and by the forms under study
/// ([`Test::forms`], the slides' form first).
pub trait Test: 'static {
    /// The query's input, with coordinates of precision `F`.
    type Input<F: Real>: Clone + PartialEq + std::fmt::Debug + Send + Sync + 'static;
    /// The name used in case files: `slab`, `crossing`, ….
    const NAME: &'static str;
    /// Whether the test is 2D (a point; no `t`).
    const PLANAR: bool = false;
    /// Whether a hit has an exit parameter `t_exit` (a box), which a claim
    /// may give.
    const EXIT: bool = false;
    /// The conventions a case of this test may state.
    const CONVENTIONS: &'static [Convention];
    /// The case fields the test's input is read from (besides `query`,
    /// `arith` and the conventions); everything else a case holds is kept
    /// as an extra.
    const FIELDS: &'static [&'static str];

    /// Reads the input from a case's fields.
    fn read<F: Real>(
        fields: &crate::case::Fields<'_, '_>,
    ) -> Result<Self::Input<F>, crate::case::CaseError>;
    /// Writes the input's fields (the inverse of [`Test::read`]).
    fn write<F: Real>(input: &Self::Input<F>, out: &mut serde_json::Map<String, serde_json::Value>);
    /// The input with every coordinate mapped: positions by `pos`,
    /// directions by `dir` (`None` when the result is not a valid input).
    /// Widening to f64 is the exact map; the f64 classes scale and shift.
    fn map<F: Real, G: Real>(
        input: &Self::Input<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<Self::Input<G>>;
    /// What the input casts: its ray and interval, or its point.
    fn probe<F: Real>(input: &Self::Input<F>) -> Probe<F>;
    /// The input with another probe of the same kind (`None` if invalid).
    fn with_probe<F: Real>(input: &Self::Input<F>, probe: Probe<F>) -> Option<Self::Input<F>>;
    /// The triangle a ray–triangle input is tested against (for telling a
    /// group's cracks from its grazes); `None` for other tests.
    fn triangle<F: Real>(_input: &Self::Input<F>) -> Option<[F::V3; 3]> {
        None
    }

    /// The exact verdict by the fast exact arithmetic, `t` as a reduced
    /// fraction, for inputs of either precision.
    fn exact<F: Real>(input: &Self::Input<F>, conventions: &Conventions) -> ExactVerdict;
    /// The robust form: the exact decision, `t` the nearest f32.
    fn robust(input: &Self::Input<f32>, conventions: &Conventions) -> Robust;
    /// The robust form with `t` the nearest f64.
    fn robust64(input: &Self::Input<f32>, conventions: &Conventions) -> RobustOf<f64>;
    /// The exact verdict by the independent rug (GMP) reference.
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &Self::Input<F>, conventions: &Conventions) -> ExactVerdict;
    /// The forms under study, the slides' form first.
    fn forms() -> &'static [Form<Self::Input<f32>>];
    /// Whether a form's answer decides as the exact verdict `truth` does
    /// (under the conventions `c` it is judged under): the same hit or
    /// miss and winding number, by default.
    fn agrees(
        _input: &Self::Input<f32>,
        answer: &Answer,
        truth: &Robust,
        _c: &Conventions,
    ) -> bool {
        answer.agrees_with(truth.hit, truth.winding)
    }

    /// A claimed triangle (a closest hit's `claim.prim`): whether the ray
    /// meets it at the exact verdict's `t`, farther, or not at all; `Err`
    /// for a test whose claims name no triangle, or an index out of range.
    fn claimed_prim<F: Real>(
        _input: &Self::Input<F>,
        prim: ClaimedPrim,
        _c: &Conventions,
        _exact: &ExactVerdict,
    ) -> Result<PrimIs, String> {
        let field = match prim {
            ClaimedPrim::Index(_) => "prim",
            ClaimedPrim::Vertices(_) => "vertices",
        };
        Err(format!(
            "`claim.{field}` is not a claim field of a {} case",
            Self::NAME
        ))
    }
    /// The kind of the hole a missed exact hit leaves (a closest hit: the
    /// triangles at the closest point seen along the ray); `None` where
    /// the test has no such notion.
    fn hole<F: Real>(_input: &Self::Input<F>, _exact: &ExactVerdict) -> Option<triangle::HoleKind> {
        None
    }
    /// The mesh an input's ray is cast into, when it names one by path (a
    /// closest hit): what `judge --report` draws failures on.
    fn scene(_input: &Self::Input<f32>) -> Option<(std::sync::Arc<crate::scene::Scene>, String)> {
        None
    }
    /// The largest absolute coordinate of the input: the scale a `t` error
    /// is measured against where `t` itself is near 0.
    fn scale<F: Real>(input: &Self::Input<F>) -> f64 {
        let max = std::cell::Cell::new(0.0f64);
        let seen = |x: F| {
            max.set(max.get().max(x.to_f64().abs()));
            x
        };
        let _ = Self::map::<F, F>(input, &seen, &|x| x);
        max.get()
    }
    /// The generator classes of hard cases (`crate::harness::generate`).
    fn classes() -> &'static [crate::harness::generate::Class<Self::Input<f32>>];
    /// The f32 class each f64-only class starts from
    /// (`crate::harness::generate64`): `(f64 class, base class)`.
    const F64_BASES: &'static [(&'static str, &'static str)];
    /// What a map `--around` names, and the class it maps: `(around,
    /// class)`.
    const AROUND: &'static [(&'static str, &'static str)] = &[];
    /// A map-only base case of class `class` (none by default).
    fn map_case(_class: &str) -> Option<Vec<Self::Input<f32>>> {
        None
    }
    /// The independent oracles' cross-checks on one input, given the
    /// reference verdict under the default conventions: any message is a
    /// bug. `simple`: a 2D polygon is known to be simple.
    #[cfg(feature = "rug")]
    fn oracle_checks(
        _input: &Self::Input<f32>,
        _reference: &ExactVerdict,
        _simple: bool,
    ) -> Vec<String> {
        Vec::new()
    }
    /// How far the input is from the boundary of its decision, in units
    /// of one f32 rounding (`crate::harness::margin`).
    #[cfg(feature = "rug")]
    fn margin(input: &Self::Input<f32>) -> f64;
    /// The exact locations that lie on the boundary of the decision
    /// itself, where the margin is 0 (a point on an edge, a ray through a
    /// triangle's edge or vertex).
    const BOUNDARY: &'static [Location] = &[];
    /// The rug reference's decision under the default conventions (`t`
    /// rounded to f32) and the margin, given the robust verdict: what the
    /// campaign computes where a form disagrees. A test may share the rug
    /// work of the two.
    #[cfg(feature = "rug")]
    fn reference_and_margin(input: &Self::Input<f32>, robust: &Robust) -> (Robust, f64) {
        let reference = Self::reference(input, &Conventions::default()).rounded();
        let on_boundary = robust.location.is_some_and(|l| Self::BOUNDARY.contains(&l));
        (
            reference,
            if on_boundary {
                0.0
            } else {
                Self::margin(input)
            },
        )
    }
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

/// A ray with every coordinate mapped (see [`Test::map`]).
pub fn map_ray<F: Real, G: Real>(
    ray: &crate::geom::RayOf<F>,
    pos: &dyn Fn(F) -> G,
    dir: &dyn Fn(F) -> G,
) -> Option<crate::geom::RayOf<G>> {
    crate::geom::RayOf::new(map3(ray.origin(), pos), map3(ray.dir(), dir)).ok()
}

/// A 3-vector with every component mapped.
pub fn map3<F: Real, G: Real>(v: F::V3, f: &dyn Fn(F) -> G) -> G::V3 {
    use crate::arith::Vec3Like;
    G::V3::new(f(v[0]), f(v[1]), f(v[2]))
}

/// A 2-vector with every component mapped.
pub fn map2<F: Real, G: Real>(v: F::V2, f: &dyn Fn(F) -> G) -> G::V2 {
    use crate::arith::Vec2Like;
    G::V2::new(f(v[0]), f(v[1]))
}

/// An interval in another precision. `t` is a ratio of lengths, which a
/// map that scales positions and directions alike leaves unchanged, so its
/// ends convert as numbers (exactly, from f32 to f64).
pub fn map_interval<F: Real, G: Real>(
    i: &crate::geom::IntervalOf<F>,
) -> Option<crate::geom::IntervalOf<G>> {
    crate::geom::IntervalOf::new(
        G::from_f64(i.tmin().to_f64()),
        G::from_f64(i.tmax().to_f64()),
    )
    .ok()
}

/// The probe of a ray input.
pub fn ray_probe<F: Real>(
    ray: &crate::geom::RayOf<F>,
    interval: &crate::geom::IntervalOf<F>,
) -> Probe<F> {
    Probe::Ray(*ray, *interval)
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
pub fn open_at_tmin_robust<P: Real, F: Real>(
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

impl<F: Real> PointInputOf<F> {
    /// The case fields of a point input: `point` and `polygon`.
    pub const FIELDS: &'static [&'static str] = &["point", "polygon"];

    /// Reads `point` and `polygon`.
    pub fn read(fields: &crate::case::Fields) -> Result<Self, crate::case::CaseError> {
        Ok(PointInputOf::new(
            fields.vec2::<F>("point")?,
            fields.polygon2::<F>()?,
        )?)
    }

    /// Writes `point` and `polygon`.
    pub fn write(&self, m: &mut serde_json::Map<String, serde_json::Value>) {
        use crate::case::vec2_value;
        m.insert("point".into(), vec2_value::<F>(self.point));
        m.insert(
            "polygon".into(),
            serde_json::Value::Array(
                self.polygon
                    .vertices()
                    .iter()
                    .map(|&v| vec2_value::<F>(v))
                    .collect(),
            ),
        );
    }

    /// Every coordinate mapped by `pos` (`None` if invalid).
    pub fn map<G: Real>(&self, pos: &dyn Fn(F) -> G) -> Option<PointInputOf<G>> {
        let polygon = crate::geom::Polygon2Of::new(
            self.polygon
                .vertices()
                .iter()
                .map(|&v| map2::<F, G>(v, pos))
                .collect(),
        )
        .ok()?;
        PointInputOf::new(map2::<F, G>(self.point, pos), polygon).ok()
    }

    /// The input with another point (`None` for a ray probe or an invalid
    /// point).
    pub fn with_probe(&self, p: Probe<F>) -> Option<Self> {
        match p {
            Probe::Point(point) => PointInputOf::new(point, self.polygon.clone()).ok(),
            Probe::Ray(..) => None,
        }
    }
}

impl<F: Real> TriangleInputOf<F> {
    /// The case fields of a ray–triangle input.
    pub const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "triangle"];

    /// Reads `ray`, the interval and `triangle`.
    pub fn read(fields: &crate::case::Fields) -> Result<Self, crate::case::CaseError> {
        Ok(TriangleInputOf {
            ray: fields.ray()?,
            interval: fields.interval()?,
            triangle: fields.triangle()?,
        })
    }

    /// Writes `ray`, the interval and `triangle`.
    pub fn write(&self, m: &mut serde_json::Map<String, serde_json::Value>) {
        crate::case::ray_fields(m, &self.ray, &self.interval);
        m.insert(
            "triangle".into(),
            crate::case::points3_value::<F>(&self.triangle.vertices()),
        );
    }

    /// Every coordinate mapped (`None` if invalid).
    pub fn map<G: Real>(
        &self,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<TriangleInputOf<G>> {
        let [a, b, c] = self.triangle.vertices().map(|v| map3::<F, G>(v, pos));
        Some(TriangleInputOf {
            ray: map_ray(&self.ray, pos, dir)?,
            interval: map_interval(&self.interval)?,
            triangle: crate::geom::TriangleOf::new(a, b, c).ok()?,
        })
    }

    /// The input with another ray and interval (`None` for a point).
    pub fn with_probe(&self, p: Probe<F>) -> Option<Self> {
        match p {
            Probe::Ray(ray, interval) => Some(TriangleInputOf {
                ray,
                interval,
                ..*self
            }),
            Probe::Point(_) => None,
        }
    }
}
