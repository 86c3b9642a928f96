//! # rayproof
//!
//! Verified ray-casting predicates and the robustness harness that proves
//! them. Every test of the MIT 6.837 "Ray Casting II" lecture — the slab
//! test, crossings, winding numbers, barycentric (Cramer) and Plücker
//! triangle tests, and ray versus polygon — exists in f32, as the slides
//! write it, and in exact rational arithmetic (GMP through `rug`), deciding
//! from the f32 inputs converted without rounding.
//!
//! * [`geom`]: validated plain data (rays, boxes, triangles, polygons).
//! * [`exact`]: f32 → rationals, and correct rounding back.
//! * [`query`]: one module per test, its statement in the module doc, f32
//!   and exact side by side.
//! * [`Query`]: the registry. Everything that runs many queries (the
//!   `check` command, the campaign, the fuzz targets, the corpus replay)
//!   reaches the tests through it.
//! * [`case`]: the shared case-file format; [`check`]: what `check` prints.
//! * [`rows`]: which numbers of a case line or a row are floats of which
//!   precision, for the bindings (whose numbers are f64) to read and
//!   write them exactly.
//!
//! * [`trial`]: judge **your** function — a ray–triangle, ray–box,
//!   point-in-polygon, winding, ray–sphere or closest-hit function of
//!   your renderer, tried on the hard cases and judged exactly, into a
//!   [`trial::Scorecard`] small enough for a snapshot test, with
//!   [`trial::Trial::from_bytes`] for a fuzz target of your own.
//!
//! ```
//! use rayproof::trial::{self, Trial};
//! // Your renderer's point-in-polygon test: here the crossing count of the
//! // slides (a vertex on the ray counts as above it).
//! let inside = |p: glam::Vec2, poly: &[glam::Vec2]| {
//!     let mut inside = false;
//!     for (i, a) in poly.iter().enumerate() {
//!         let b = poly[(i + 1) % poly.len()];
//!         if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
//!             inside = !inside;
//!         }
//!     }
//!     inside
//! };
//! let card = trial::point_in_polygon(&Trial::default().count(20), inside).unwrap();
//! assert_eq!(card.test, "crossing");
//! assert_eq!(card.verdicts.values().sum::<u64>(), card.claims);
//! // What an `insta::assert_json_snapshot!(card)` would keep:
//! let json = serde_json::to_value(&card).unwrap();
//! assert!(json["classes"].as_object().unwrap().len() > 1);
//! ```
//!
//! ```
//! use rayproof::case::parse_line;
//! let case = parse_line(r#"{"query": "winding", "point": [0.5, 0.5], "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}"#).unwrap();
//! let exact = case.query.exact();
//! assert!(exact.hit);
//! assert_eq!(exact.winding, Some(1));
//! ```

pub mod arith;
pub mod bound;
pub mod case;
pub mod check;
pub mod classes;
#[cfg(feature = "rug")]
pub mod exact;
pub mod fields;
pub mod files;
#[cfg(feature = "fuzz")]
pub mod fuzzing;
pub mod geom;
pub mod json;
pub mod judge;
#[cfg(feature = "rug")]
pub mod map;
#[cfg(feature = "rug")]
pub mod margin;
pub mod mesh;
pub mod query;
pub mod rows;
pub mod stream;
pub mod trial;
pub mod verdict;

/// The exact closest-hit engine (see [`query::closest_hit::engine`]): a
/// mesh and its hierarchy, queried for the closest hit of a ray.
pub use query::closest_hit::engine::{ClosestHit, RoundedHit, Scene, SceneOf};

use query::{Answer, Conventions, ExactVerdict, Robust, Test};

/// Defines [`QueryOf`], [`TEST_NAMES`] and the variant of each test.
#[macro_export]
#[doc(hidden)]
macro_rules! define_queries {
    ([$($(#[$doc:meta])* $variant:ident => $test:ty,)*]) => {
        /// One query of any test, with coordinates of precision `F`: the
        /// registry of tests, one variant a test (see the registry in [`query`]).
        #[derive(Debug, Clone, PartialEq)]
        pub enum QueryOf<F: arith::Real> {
            $($(#[$doc])* $variant(<$test as Test>::Input<F>),)*
        }

        /// How many tests the registry has.
        pub const TEST_COUNT: usize = [$(stringify!($variant),)*].len();

        /// The names of all tests, as case files and reports spell them,
        /// in registry order.
        pub const TEST_NAMES: [&str; TEST_COUNT] = [$(<$test as Test>::NAME,)*];

        $(impl Variant for $test {
            fn wrap<F: arith::Real>(input: Self::Input<F>) -> QueryOf<F> {
                QueryOf::$variant(input)
            }
        })*
    };
}

/// Runs `$body` with `$T` bound to the query's [`Test`] type and `$i` to
/// its input (a query of either precision).
#[macro_export]
#[doc(hidden)]
macro_rules! dispatch {
    ($query:expr, $T:ident, $i:ident, $body:expr, [$($(#[$doc:meta])* $variant:ident => $test:ty,)*]) => {
        match $query {
            $($crate::QueryOf::$variant($i) => {
                #[allow(unused_imports)]
                use $crate::query::{CaseFields as _, Classes as _, FuzzInput as _, Oracles as _, Test as _};
                #[allow(dead_code)]
                type $T = $test;
                $body
            })*
        }
    };
}

/// Runs `$body` once for the test named `$name` (with `$T` its type), or
/// evaluates `$otherwise` when no test has that name.
#[macro_export]
#[doc(hidden)]
macro_rules! dispatch_name {
    ($name:expr, $T:ident, $body:expr, $otherwise:expr, [$($(#[$doc:meta])* $variant:ident => $test:ty,)*]) => {{
        let name: &str = $name;
        $(if name == <$test as $crate::query::Test>::NAME {
            #[allow(unused_imports)]
            use $crate::query::{CaseFields as _, Classes as _, FuzzInput as _, Oracles as _, Test as _};
            #[allow(dead_code)]
            type $T = $test;
            $body
        } else)* {
            $otherwise
        }
    }};
}

/// `with_test!(query, |T, i| body)`: `body` with `T` the query's test type
/// and `i` its input.
#[macro_export]
macro_rules! with_test {
    ($query:expr, |$T:ident, $i:ident| $body:expr) => {
        $crate::registry!(dispatch!($query, $T, $i, $body,))
    };
}

/// `with_test_named!(name, |T| body, otherwise)`: `body` with `T` the test
/// named `name`, else `otherwise`.
#[macro_export]
macro_rules! with_test_named {
    ($name:expr, |$T:ident| $body:expr, $otherwise:expr) => {
        $crate::registry!(dispatch_name!($name, $T, $body, $otherwise,))
    };
}

/// Every capability a registered test has: its core ([`Test`]), its case
/// fields, its generator classes, its oracles and margins (feature `rug`)
/// and its fuzz input (feature `fuzz`).
pub trait Registered:
    Test + query::CaseFields + query::Classes + query::Oracles + query::FuzzInput
{
}
impl<T: Test + query::CaseFields + query::Classes + query::Oracles + query::FuzzInput> Registered
    for T
{
}

/// The registry variant of a test: how its input becomes a [`QueryOf`].
pub trait Variant: Registered {
    /// The query holding `input`.
    fn wrap<F: arith::Real>(input: Self::Input<F>) -> QueryOf<F>;
}

registry!(define_queries!());

/// A query of f32 inputs: every lecture test, every form.
pub type Query = QueryOf<f32>;

/// A query of f64 inputs (a case with `arith: "f64"`): decided exactly,
/// as given.
pub type Query64 = QueryOf<f64>;

impl<F: arith::Real> QueryOf<F> {
    /// The test's name.
    pub(crate) fn test_name(&self) -> &'static str {
        with_test!(self, |T, _i| T::NAME)
    }

    /// Whether the test is 2D (no `t`).
    pub fn planar(&self) -> bool {
        with_test!(self, |T, _i| T::PLANAR)
    }

    /// Whether the test's hits have an exit parameter (see [`Test::EXIT`]).
    pub(crate) fn has_exit(&self) -> bool {
        with_test!(self, |T, _i| T::EXIT)
    }

    /// The conventions a case of this test may state.
    pub fn conventions(&self) -> &'static [query::Convention] {
        with_test!(self, |T, _i| T::CONVENTIONS)
    }

    /// Decides the query exactly by the fast exact forms (`t` as a
    /// fraction), under the given conventions.
    pub fn exact_with(&self, c: &Conventions) -> ExactVerdict {
        with_test!(self, |T, i| T::exact(i, c))
    }

    /// Decides the query by the rug reference.
    #[cfg(feature = "rug")]
    pub fn reference_with(&self, c: &Conventions) -> ExactVerdict {
        with_test!(self, |T, i| T::reference(i, c))
    }

    /// What the query casts: its ray and interval, or its 2D point.
    pub(crate) fn probe(&self) -> query::Probe<F> {
        with_test!(self, |T, i| T::probe(i))
    }

    /// The query with another probe (`None` if the result is invalid).
    pub(crate) fn with_probe(&self, probe: query::Probe<F>) -> Option<QueryOf<F>> {
        with_test!(self, |T, i| T::with_probe(i, probe).map(T::wrap))
    }

    /// The query with every coordinate mapped (positions by `pos`,
    /// directions by `dir`); `None` if the result is invalid.
    pub fn map<G: arith::Real>(
        &self,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<QueryOf<G>> {
        with_test!(self, |T, i| T::map(i, pos, dir).map(T::wrap))
    }

    /// The triangle of a ray–triangle query, its ray, and its vertices, as
    /// f64 (exact): what tells a group's crack from a graze.
    pub(crate) fn triangle_coords(
        &self,
    ) -> Option<(query::triangle::RayCoords, query::triangle::TriangleCoords)> {
        use arith::real::v3_f64;
        match self {
            QueryOf::Barycentric(i) | QueryOf::Plucker(i) => Some((
                (v3_f64::<F>(i.ray.origin()), v3_f64::<F>(i.ray.dir())),
                i.triangle.vertices().map(v3_f64::<F>),
            )),
            _ => None,
        }
    }

    /// Where the ray meets a claimed triangle: a closest hit's claim (see
    /// [`query::closest_hit::ClosestHitTest::claimed_prim`]); no other
    /// test's claims name a triangle.
    pub(crate) fn claimed_prim(
        &self,
        prim: query::ClaimedPrim,
        c: &Conventions,
        exact: &ExactVerdict,
    ) -> Result<query::PrimIs, verdict::ClaimError> {
        match self {
            QueryOf::ClosestHit(i) => {
                query::closest_hit::ClosestHitTest::claimed_prim(i, prim, c, exact)
            }
            _ => Err(verdict::ClaimError::NotAField {
                field: match prim {
                    query::ClaimedPrim::Index(_) => "prim",
                    query::ClaimedPrim::Vertices(_) => "vertices",
                },
                test: self.test_name(),
            }),
        }
    }

    /// The kind of hole a missed exact hit leaves: a closest hit's (see
    /// [`query::closest_hit::ClosestHitTest::hole`]); `None` for the other
    /// tests.
    pub(crate) fn hole(&self, exact: &ExactVerdict) -> Option<verdict::HoleKind> {
        match self {
            QueryOf::ClosestHit(i) => query::closest_hit::ClosestHitTest::hole(i, exact),
            _ => None,
        }
    }

    /// The largest absolute coordinate of the query (see [`Test::scale`]).
    pub(crate) fn scale(&self) -> f64 {
        with_test!(self, |T, i| T::scale(i))
    }

    /// The query's fields in the case format (see [`CaseFields::write`]).
    pub(crate) fn write_fields(&self, out: &mut serde_json::Map<String, serde_json::Value>) {
        with_test!(self, |T, i| T::write(i, out))
    }
}

impl Query {
    /// The same query in f64 (every coordinate converted exactly).
    pub fn widen(&self) -> Query64 {
        self.map(&f64::from, &f64::from)
            .expect("an f32 query is a valid f64 query")
    }
}

/// One form's answer to a query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormVerdict {
    /// The form's name (`textbook`, `fast`, `angle_sum`).
    pub form: &'static str,
    /// The form's precision.
    pub precision: arith::Precision,
    /// Its answer, under the case's conventions as the form applies them
    /// (see [`query::Form`]).
    pub verdict: Answer,
    /// Whether the form's error bound guarantees the answer.
    pub certified: bool,
    /// The conventions it is judged under: the case's, with the form's own
    /// tie rule where it has one.
    pub judged_under: Conventions,
}

/// Runs one form on one input under the conventions (see [`query::Form`]).
fn run_form<T: Test>(
    f: &query::Form<T::Input<f32>>,
    i: &T::Input<f32>,
    c: &Conventions,
) -> FormVerdict {
    let probe = T::probe(i);
    let tmin = match probe {
        query::Probe::Ray(_, interval) => Some(interval.tmin()),
        query::Probe::Point(_) => None,
    };
    let with_tmin = |t: f32| match probe {
        query::Probe::Ray(ray, interval) => geom::Interval::new(t, interval.tmax())
            .ok()
            .and_then(|iv| T::with_probe(i, query::Probe::Ray(ray, iv))),
        query::Probe::Point(_) => None,
    };
    let (verdict, certified) = f.answer(i, c, tmin, with_tmin);
    FormVerdict {
        form: f.name,
        precision: f.precision,
        verdict,
        certified,
        judged_under: f.judged_under(c),
    }
}

impl Query {
    /// The test's name.
    pub fn name(&self) -> &'static str {
        with_test!(self, |T, _i| T::NAME)
    }

    /// Decides the query exactly by the fast exact (robust) form, `t` as
    /// a reduced fraction, under the default conventions (see
    /// [`QueryOf::exact_with`]).
    pub fn exact(&self) -> ExactVerdict {
        self.exact_with(&Conventions::default())
    }

    /// The robust verdict: the exact decision, `t` as the nearest f32
    /// (no fractions: the cheapest exact answer).
    pub fn robust(&self) -> Robust {
        self.robust_with(&Conventions::default())
    }

    /// [`Query::robust`] under the given conventions.
    pub fn robust_with(&self, c: &Conventions) -> Robust {
        with_test!(self, |T, i| T::robust(i, c))
    }

    /// The robust verdict with `t` as the nearest f64.
    pub(crate) fn robust64_with(&self, c: &Conventions) -> query::RobustOf<f64> {
        with_test!(self, |T, i| T::robust64(i, c))
    }

    /// Decides the query by the independent rug (GMP) reference oracle.
    #[cfg(feature = "rug")]
    pub fn reference(&self) -> ExactVerdict {
        self.reference_with(&Conventions::default())
    }

    /// The test's independent exact oracles against `reference` (the rug
    /// reference's verdict under the default conventions): any message is
    /// a bug ([`query::Oracles::oracle_checks`]). `simple`: the polygon is
    /// simple (2D tests).
    #[cfg(feature = "rug")]
    pub(crate) fn oracle_checks(&self, reference: &ExactVerdict, simple: bool) -> Vec<String> {
        let mut checks = with_test!(self, |T, i| T::oracle_checks(i, reference, simple));
        if let QueryOf::Barycentric(i) | QueryOf::Plucker(i) = self {
            checks.extend(triangle_oracle_checks(i));
        }
        checks
    }

    /// The margin of the query in units of one f32 rounding (`0` on the
    /// boundary of its decision; see [`query::Oracles::margin`]).
    #[cfg(feature = "rug")]
    pub fn margin(&self) -> f64 {
        with_test!(self, |T, i| T::margin(i))
    }

    /// The rug reference's decision under the default conventions (`t`
    /// rounded to f32) and the margin of the query, sharing the rug work
    /// where the two use the same exact quantities: what the campaign
    /// computes for every query where an f32 form disagrees (see
    /// [`query::Oracles::reference_and_margin`]).
    #[cfg(feature = "rug")]
    pub(crate) fn reference_and_margin(&self, robust: &Robust) -> (Robust, f64) {
        with_test!(self, |T, i| T::reference_and_margin(i, robust))
    }

    /// The name and the precision of each form [`Query::run_forms`] runs,
    /// in its order, without running them.
    pub(crate) fn form_precisions(&self) -> Vec<(&'static str, arith::Precision)> {
        with_test!(self, |T, _i| T::forms()
            .iter()
            .map(|f| (f.name, f.precision))
            .collect())
    }

    /// Runs every form of the test under the default conventions, primary
    /// first.
    pub fn run_forms(&self) -> Vec<FormVerdict> {
        self.run_forms_with(&Conventions::default())
    }

    /// Runs every form of the test that can honour the conventions `c`
    /// (see `Query::skipped_forms`), primary first.
    pub fn run_forms_with(&self, c: &Conventions) -> Vec<FormVerdict> {
        with_test!(self, |T, i| T::forms()
            .iter()
            .filter(|f| f.can_run(c).is_ok())
            .map(|f| run_form::<T>(f, i, c))
            .collect())
    }

    /// Whether form answer `f` decides as the exact verdict `truth` (under
    /// the conventions it is judged under) does: see [`Test::agrees`].
    #[cfg(feature = "rug")]
    pub(crate) fn form_agrees(&self, f: &FormVerdict, truth: &Robust) -> bool {
        with_test!(self, |T, i| T::agrees(
            i,
            &f.verdict,
            truth,
            &f.judged_under
        ))
    }

    /// The mesh the query's ray is cast into, named by path (see
    /// [`query::closest_hit::ClosestHitTest::scene`]).
    pub(crate) fn scene(
        &self,
    ) -> Option<(std::sync::Arc<query::closest_hit::engine::Scene>, String)> {
        match self {
            QueryOf::ClosestHit(i) => query::closest_hit::ClosestHitTest::scene(i),
            _ => None,
        }
    }

    /// The forms that cannot honour the conventions `c`, and why: they are
    /// not run on such a case.
    pub(crate) fn skipped_forms(&self, c: &Conventions) -> Vec<(&'static str, &'static str)> {
        with_test!(self, |T, _i| T::forms()
            .iter()
            .filter_map(|f| f.can_run(c).err().map(|why| (f.name, why)))
            .collect())
    }
}

/// The tie rule form `form` of test `test` declares where it is not the
/// default one ([`query::Tie::LeftDown`], which a case and the campaign state
/// unless told otherwise): the convention the form is judged under, for
/// reports to name beside its figures. `Some(Tie::RightUp)` for crossing's
/// `pnpoly`; `None` for a form that decides by the default rule or states
/// none, and for an unknown test or form.
///
/// ```
/// use rayproof::{own_tie, query::Tie};
/// assert_eq!(own_tie("crossing", "pnpoly"), Some(Tie::RightUp));
/// assert_eq!(own_tie("crossing", "textbook"), None);
/// assert_eq!(own_tie("slab", "fast"), None);
/// ```
pub fn own_tie(test: &str, form: &str) -> Option<query::Tie> {
    with_test_named!(
        test,
        |T| T::forms()
            .iter()
            .find(|f| f.name == form)
            .and_then(|f| f.tie)
            .filter(|t| *t != query::Tie::default()),
        None
    )
}

/// The two triangle tests' independent oracles against each other: Cramer's rule (the
/// barycentric reference) and the Plücker reference decide alike (except
/// on degenerate triangles, where only the former says why).
#[cfg(feature = "rug")]
fn triangle_oracle_checks(i: &query::TriangleInput) -> Vec<String> {
    let b = query::barycentric::exact_verdict(i);
    let p = query::plucker::exact_verdict(i);
    if b.location != Some(query::Location::Degenerate) && b != p {
        vec![format!(
            "exact barycentric ({}) != exact plucker ({})",
            b.describe(),
            p.describe()
        )]
    } else {
        Vec::new()
    }
}

/// The classes of the cases `cases --mesh` aims at a renderer author's own
/// mesh: the closest-hit test's.
pub(crate) const MESH_CLASSES: &[&str] = &query::closest_hit::classes::NAMES;

/// A renderer author's own mesh as the source of `cases --mesh`.
pub(crate) struct UserMesh(query::closest_hit::classes::OwnMesh);

impl UserMesh {
    /// Reads the mesh at `path` (at most `max_bytes`), named `name` in the
    /// cases; the error is the reader's message.
    pub(crate) fn load(path: &str, name: Option<&str>, max_bytes: u64) -> Result<UserMesh, String> {
        query::closest_hit::classes::OwnMesh::load(path, name, max_bytes).map(UserMesh)
    }

    /// Case `index` of `class` under `seed` as a query, and its name;
    /// `None` where no valid case was drawn.
    pub(crate) fn case(&self, seed: u64, class: &str, index: u64) -> Option<(Query, String)> {
        self.0
            .case(seed, class, index)
            .map(|(i, name)| (Query::ClosestHit(i), name))
    }
}

pub mod harness;
#[cfg(feature = "rug")]
pub mod render;
