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
#[cfg(feature = "rug")]
pub mod exact;
pub mod geom;
pub mod json;
pub mod judge;
#[cfg(feature = "rug")]
pub mod map;
pub mod query;
pub mod stream;

use query::{
    Answer, Conventions, ExactVerdict, Robust, Test, barycentric, crossing, plucker, ray_polygon,
    slab, winding,
};

/// One query of any test, with coordinates of precision `F`: the registry
/// of tests.
///
/// Adding a test is one module under [`query`], one variant here, and one
/// line in the dispatch macro below.
#[derive(Debug, Clone, PartialEq)]
pub enum QueryOf<F: arith::Real> {
    /// Ray versus box.
    Slab(slab::InputOf<F>),
    /// Point in polygon by crossing parity.
    Crossing(query::PointInputOf<F>),
    /// Point in polygon by winding number.
    Winding(query::PointInputOf<F>),
    /// Ray versus triangle by Cramer's rule.
    Barycentric(query::TriangleInputOf<F>),
    /// Ray versus triangle by Plücker coordinates.
    Plucker(query::TriangleInputOf<F>),
    /// Ray versus 3D polygon.
    RayPolygon(ray_polygon::InputOf<F>),
}

/// A query of f32 inputs: every lecture test, every form.
pub type Query = QueryOf<f32>;

/// A query of f64 inputs (a case with `arith: "f64"`): decided exactly,
/// as given.
pub type Query64 = QueryOf<f64>;

impl<F: arith::Real> QueryOf<F> {
    /// The test's name.
    pub fn test_name(&self) -> &'static str {
        match self {
            QueryOf::Slab(_) => "slab",
            QueryOf::Crossing(_) => "crossing",
            QueryOf::Winding(_) => "winding",
            QueryOf::Barycentric(_) => "barycentric",
            QueryOf::Plucker(_) => "plucker",
            QueryOf::RayPolygon(_) => "ray_polygon",
        }
    }

    /// Whether the test is 2D (no `t`).
    pub fn planar(&self) -> bool {
        matches!(self, QueryOf::Crossing(_) | QueryOf::Winding(_))
    }
}

impl Query64 {
    /// Decides the f64 query exactly by the fast exact forms (`t` as a
    /// fraction), under the given conventions. (An f64 query spread over
    /// more binades than the widest exact integer type is decided by the
    /// rug reference.)
    pub fn exact_with(&self, c: &Conventions) -> ExactVerdict {
        match self {
            QueryOf::Slab(i) => slab::exact_verdict_of(i),
            QueryOf::Crossing(i) => ExactVerdict::from_robust(
                &crossing::verdict_of(&crossing::robust_of(i, c.tie), false),
                None,
                None,
            ),
            QueryOf::Winding(i) => ExactVerdict::from_robust(
                &crossing::verdict_of(&crossing::robust_of(i, c.tie), true),
                None,
                None,
            ),
            QueryOf::Barycentric(i) | QueryOf::Plucker(i) => {
                query::triangle::exact_verdict(i, c.cull)
            }
            QueryOf::RayPolygon(i) => ray_polygon::exact_verdict_of(i, c),
        }
    }

    /// Decides the f64 query by the rug reference.
    #[cfg(feature = "rug")]
    pub fn reference_with(&self, c: &Conventions) -> ExactVerdict {
        match self {
            QueryOf::Slab(i) => slab::exact_verdict(slab::exact(i)),
            QueryOf::Crossing(i) => ExactVerdict::from_robust(
                &crossing::verdict_of(&crossing::exact_full(i, c.tie), false),
                None,
                None,
            ),
            QueryOf::Winding(i) => ExactVerdict::from_robust(
                &crossing::verdict_of(&crossing::exact_full(i, c.tie), true),
                None,
                None,
            ),
            QueryOf::Barycentric(i) => barycentric::reference_of(i, c.cull),
            QueryOf::Plucker(i) => plucker::reference_of(i, c.cull),
            QueryOf::RayPolygon(i) => ray_polygon::reference_of(i, c),
        }
    }
}

/// Runs `$body` with `$T` bound to the query's [`Test`] type and `$i` to its input.
macro_rules! with_test {
    ($query:expr, |$T:ident, $i:ident| $body:expr) => {
        match $query {
            Query::Slab($i) => {
                type $T = slab::Slab;
                $body
            }
            Query::Crossing($i) => {
                type $T = crossing::Crossing;
                $body
            }
            Query::Winding($i) => {
                type $T = winding::Winding;
                $body
            }
            Query::Barycentric($i) => {
                type $T = barycentric::Barycentric;
                $body
            }
            Query::Plucker($i) => {
                type $T = plucker::Plucker;
                $body
            }
            Query::RayPolygon($i) => {
                type $T = ray_polygon::RayPolygon;
                $body
            }
        }
    };
}

/// The names of all tests, as case files and reports spell them.
pub const TEST_NAMES: [&str; 6] = [
    "slab",
    "crossing",
    "winding",
    "barycentric",
    "plucker",
    "ray_polygon",
];

/// One f32 form's answer to a query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormVerdict {
    /// The form's name (`textbook`, `fast`, `angle_sum`).
    pub form: &'static str,
    /// The form's precision, `"f32"` or `"f64"`.
    pub precision: &'static str,
    /// Its answer.
    pub verdict: Answer,
    /// Whether the form's error bound guarantees the answer.
    pub certified: bool,
}

impl Query {
    /// The test's name.
    pub fn name(&self) -> &'static str {
        with_test!(self, |T, _i| <T as Test>::NAME)
    }

    /// Decides the query exactly by the fast exact (robust) form, `t` as
    /// a reduced fraction, under the default conventions.
    pub fn exact(&self) -> ExactVerdict {
        self.exact_with(&Conventions::default())
    }

    /// [`Query::exact`] under the given conventions.
    pub fn exact_with(&self, c: &Conventions) -> ExactVerdict {
        with_test!(self, |T, i| <T as Test>::exact(i, c))
    }

    /// The robust verdict: the exact decision, `t` as the nearest f32
    /// (no fractions: the cheapest exact answer).
    pub fn robust(&self) -> Robust {
        self.robust_with(&Conventions::default())
    }

    /// [`Query::robust`] under the given conventions.
    pub fn robust_with(&self, c: &Conventions) -> Robust {
        with_test!(self, |T, i| <T as Test>::robust(i, c))
    }

    /// The robust verdict with `t` as the nearest f64.
    pub fn robust64_with(&self, c: &Conventions) -> query::RobustOf<f64> {
        with_test!(self, |T, i| <T as Test>::robust64(i, c))
    }

    /// Decides the query by the independent rug (GMP) reference oracle.
    #[cfg(feature = "rug")]
    pub fn reference(&self) -> ExactVerdict {
        self.reference_with(&Conventions::default())
    }

    /// [`Query::reference`] under the given conventions.
    #[cfg(feature = "rug")]
    pub fn reference_with(&self, c: &Conventions) -> ExactVerdict {
        with_test!(self, |T, i| <T as Test>::reference(i, c))
    }

    /// The name and the precision (`"f32"` or `"f64"`) of each form
    /// [`Query::run_forms`] runs, in its order, without running them.
    pub fn form_precisions(&self) -> Vec<(&'static str, &'static str)> {
        with_test!(self, |T, _i| <T as Test>::forms()
            .iter()
            .map(|f| (f.name, f.precision))
            .collect())
    }

    /// Runs every f32 form of the test, primary first.
    pub fn run_forms(&self) -> Vec<FormVerdict> {
        with_test!(self, |T, i| <T as Test>::forms()
            .iter()
            .map(|f| FormVerdict {
                form: f.name,
                precision: f.precision,
                verdict: (f.run)(i),
                certified: (f.certified)(i),
            })
            .collect())
    }
}

pub mod harness;
#[cfg(feature = "rug")]
pub mod render;
