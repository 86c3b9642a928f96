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
//!   input converts exactly); the registry's `Query` (at the crate root) is a case's input, of any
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

/// The registry: every test, once, beside its module. Each line is
/// `Variant => type`: the variant of `QueryOf` (at the crate root) and the type
/// implementing [`Test`]. Everything that dispatches on a test (reading
/// and writing cases, `check`, `judge`, the campaign, the maps, the
/// generators, the fuzz targets) is derived from this list (the crate
/// root's `QueryOf` and its dispatchers): adding a test is its folder, its
/// `pub mod` above and one line here.
#[macro_export]
#[doc(hidden)]
macro_rules! registry {
    ($callback:ident ! ($($args:tt)*)) => {
        $crate::$callback! { $($args)* [
            /// Ray versus box.
            Slab => $crate::query::slab::Slab,
            /// Point in polygon by crossing parity.
            Crossing => $crate::query::crossing::Crossing,
            /// Point in polygon by winding number.
            Winding => $crate::query::winding::Winding,
            /// Ray versus triangle by Cramer's rule.
            Barycentric => $crate::query::barycentric::Barycentric,
            /// Ray versus triangle by Plücker coordinates.
            Plucker => $crate::query::plucker::Plucker,
            /// Ray versus 3D polygon.
            RayPolygon => $crate::query::ray_polygon::RayPolygon,
            /// Ray versus sphere.
            Sphere => $crate::query::sphere::SphereTest,
            /// Ray versus plane.
            Plane => $crate::query::plane::PlaneTest,
            /// The closest hit of a ray over a triangle mesh.
            ClosestHit => $crate::query::closest_hit::ClosestHitTest,
        ] }
    };
}

pub use crate::arith::root::Root;
pub use crate::geom::Probe;
pub(crate) use crate::geom::{map_interval, map_ray, map2, map3, ray_probe};
pub(crate) use crate::verdict::open_at_tmin_robust;
pub use crate::verdict::{
    Answer, ClaimedPrim, Convention, Conventions, Cull, ExactT, ExactVerdict, Location,
    PLANAR_CONVENTIONS, PrimIs, RAY_CONVENTIONS, Robust, RobustOf, TRIANGLE_CONVENTIONS, Tie,
    open_at_tmin, without_t,
};

use crate::arith::{Precision, Real};

/// A form of a test: a name, the precision it computes in, the function,
/// its certificate, and how it states the conventions a case may give.
///
/// A form runs on the closed interval with no culling, as the slides (or
/// its paper) write it; the conventions are applied to its answer the way
/// a renderer applies them in the form's own precision
/// (`Form::answer`):
///
/// * `cull: back`: a hit the form's own face test ([`Form::front_face`])
///   finds back-facing is dropped; a form without one is not run on such
///   a case (`Form::can_run` says why).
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
    pub(crate) fn judged_under(&self, c: &Conventions) -> Conventions {
        Conventions {
            tie: self.tie.unwrap_or(c.tie),
            ..*c
        }
    }

    /// `Err(why)` when the form cannot honour the case's conventions (and
    /// so is not run on it).
    pub(crate) fn can_run(&self, c: &Conventions) -> Result<(), &'static str> {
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
    pub(crate) fn answer(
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
/// The certificate of a form with no known bound.
pub(crate) fn no_bound<I>(_: &I) -> bool {
    false
}

/// A built hit with one end of its interval moved onto its exact `t`, for
/// a hit whose `t` is an f32 (each input of a group separately): the
/// closed interval keeps the hit, a form open at that end loses it. `None`
/// (another draw) for a miss or a `t` that no f32 is.
pub(crate) fn at_interval_end<T: Test>(
    built: crate::classes::Built<T::Input<f32>>,
    end: crate::classes::End,
) -> Option<crate::classes::Built<T::Input<f32>>> {
    at_interval_end_by(
        built,
        end,
        |i| T::exact(i, &Conventions::default()),
        T::probe,
        T::with_probe,
    )
}

/// [`at_interval_end`] for inputs decided by `exact`, cast by `probe` and
/// moved by `with_probe` (a family of tests sharing one input type).
pub(crate) fn at_interval_end_by<I>(
    built: crate::classes::Built<I>,
    end: crate::classes::End,
    exact: impl Fn(&I) -> ExactVerdict,
    probe: impl Fn(&I) -> Probe<f32>,
    with_probe: impl Fn(&I, Probe<f32>) -> Option<I>,
) -> Option<crate::classes::Built<I>> {
    use crate::classes::{Built, End};
    use std::cmp::Ordering;
    let inputs = built
        .inputs
        .iter()
        .map(|i| {
            let exact = exact(i);
            let t = exact.t.as_ref().filter(|_| exact.hit)?;
            let t32 = t.round::<f32>();
            (t.cmp_float(f64::from(t32)) == Ordering::Equal).then_some(())?;
            let Probe::Ray(ray, interval) = probe(i) else {
                return None;
            };
            let moved = match end {
                End::Min => crate::geom::Interval::new(t32, interval.tmax()),
                End::Max => crate::geom::Interval::new(interval.tmin(), t32),
            };
            with_probe(i, Probe::Ray(ray, moved.ok()?))
        })
        .collect::<Option<Vec<_>>>()?;
    Some(Built { inputs, ..built })
}

/// One test: everything about it that the rest of the crate needs, in one
/// place (its folder under `src/query/`). The registry (the `registry!` macro
/// above) lists every test once; every dispatcher — case reading and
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
}

/// How a test's input is read from a case's fields and written back
/// (the case format, `docs/format.md`), written with [`crate::fields`].
pub trait CaseFields: Test {
    /// The case fields the test's input is read from (besides `query`,
    /// `arith` and the conventions); everything else a case holds is kept
    /// as an extra.
    const FIELDS: &'static [&'static str];
    /// Reads the input from a case's fields.
    fn read<F: Real>(
        fields: &crate::fields::Fields<'_, '_>,
    ) -> Result<Self::Input<F>, crate::fields::CaseError>;
    /// Writes the input's fields (the inverse of [`CaseFields::read`]).
    fn write<F: Real>(input: &Self::Input<F>, out: &mut serde_json::Map<String, serde_json::Value>);
}

/// A test's generator classes of hard cases (written with
/// [`crate::classes`]), and what its maps are drawn around.
pub trait Classes: Test {
    /// The generator classes of hard cases (drawn by the harness's generators).
    fn classes() -> &'static [crate::classes::Class<Self::Input<f32>>];
    /// The f32 class each f64-only class starts from
    /// (drawn by the harness's f64 generators): `(f64 class, base class)`.
    const F64_BASES: &'static [(&'static str, &'static str)];
    /// What a map `--around` names, and the class it maps: `(around,
    /// class)`.
    const AROUND: &'static [(&'static str, &'static str)] = &[];
    /// A map-only base case of class `class` (none by default).
    fn map_case(_class: &str) -> Option<Vec<Self::Input<f32>>> {
        None
    }
}

/// A test's independent exact oracles and its margins: what the campaign
/// and `check` hold the fast exact verdict to (feature `rug`).
pub trait Oracles: Test {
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
    /// of one f32 rounding ([`crate::margin`]).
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

/// A test's structured fuzz input (feature `fuzz`, written with the
/// toolkit `crate::fuzzing`); without the feature it has no items.
pub trait FuzzInput: Test {
    /// An input built from a fuzzer's bytes with structure that reaches the
    /// hard cases (feature `fuzz`; see [`crate::fuzzing`]), and whether its
    /// polygon is simple by construction (2D tests); `None` when the bytes
    /// build no valid input.
    #[cfg(feature = "fuzz")]
    fn fuzz_input(
        u: &mut arbitrary::Unstructured<'_>,
    ) -> arbitrary::Result<Option<(Self::Input<f32>, bool)>>;
}

/// `tmin <= t <= tmax` exactly.
#[cfg(feature = "rug")]
pub(crate) fn in_interval(
    t: &rug::Rational,
    tmin: &rug::Rational,
    tmax: &Option<rug::Rational>,
) -> bool {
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

impl<F: Real> PointInputOf<F> {
    /// The case fields of a point input: `point` and `polygon`.
    pub const FIELDS: &'static [&'static str] = &["point", "polygon"];

    /// Reads `point` and `polygon`.
    pub(crate) fn read(fields: &crate::fields::Fields) -> Result<Self, crate::fields::CaseError> {
        Ok(PointInputOf::new(
            fields.vec2::<F>("point")?,
            fields.polygon2::<F>()?,
        )?)
    }

    /// Writes `point` and `polygon`.
    pub(crate) fn write(&self, m: &mut serde_json::Map<String, serde_json::Value>) {
        use crate::fields::vec2_value;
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
    pub(crate) fn with_probe(&self, p: Probe<F>) -> Option<Self> {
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
    pub(crate) fn read(fields: &crate::fields::Fields) -> Result<Self, crate::fields::CaseError> {
        Ok(TriangleInputOf {
            ray: fields.ray()?,
            interval: fields.interval()?,
            triangle: fields.triangle()?,
        })
    }

    /// Writes `ray`, the interval and `triangle`.
    pub(crate) fn write(&self, m: &mut serde_json::Map<String, serde_json::Value>) {
        crate::fields::ray_fields(m, &self.ray, &self.interval);
        m.insert(
            "triangle".into(),
            crate::fields::points3_value::<F>(&self.triangle.vertices()),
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
    pub(crate) fn with_probe(&self, p: Probe<F>) -> Option<Self> {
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
