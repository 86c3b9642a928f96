//! Ray versus axis-aligned box: the slab test.
//!
//! # What it decides
//!
//! The box is **closed**: `[min.x, max.x] × [min.y, max.y] × [min.z, max.z]`,
//! faces, edges and corners included. The ray hits iff some `t` in the
//! closed interval `[tmin, tmax]` puts `P(t) = R + tD` in the box. On a hit
//! the test returns `tnear`, the smallest such `t` (the entry, equal to
//! `tmin` when `P(tmin)` is already in the box), and `tfar`, the largest.
//! The exact location is where `P(tnear)` lies: `interior`, or on one
//! (`face`), two (`edge`) or three (`corner`) of the box's face planes.
//! A ray that runs exactly along a face (`D` has a zero component and `R`
//! lies on that face plane) is inside the closed slab of that axis, so it
//! hits.
//!
//! # The forms
//!
//! * [`reference()`]: the slab algorithm over rationals, the reference.
//! * [`exact_naive`]: an independent oracle (slide 18): intersect the six
//!   face planes, keep the points that lie in the box, and take the smallest
//!   and largest parameter; the two exact forms must agree everywhere.
//! * [`textbook`]: the slides' f32 algorithm: per axis, the parallel test
//!   `R < X1 or R > X2`, `t1`, `t2` with a swap, `tnear > tfar → miss`,
//!   `tfar < tmin → miss`. For a ray along a face it answers **hit**, as the
//!   closed box does, because the parallel test uses strict comparisons.
//! * [`textbook_f64`] (`textbook_f64`): the same algorithm (written once,
//!   `textbook_of`, over [`Real`]) in f64 on the f32 inputs converted
//!   exactly; the bound below with `u = 2^-53`
//!   (`textbook_f64_certified`). It decides the along-face rays as the
//!   f32 textbook form does (the parallel test is exact in both).
//! * [`fast`]: precomputed `1/D` ([`FastRay`], shared across boxes), the
//!   loop unrolled, and IEEE infinities for `D = 0` instead of a branch
//!   per axis. Where `1/D` has no zero or infinity no slab end can be NaN,
//!   and `min`/`max` are a compare and select each (their answer bit for
//!   bit); otherwise `f32::min`/`max`, which drop a NaN.
//!   For a ray along a face with `D_i = 0` the product `0 × ∞` is NaN, and
//!   `f32::min`/`max` drop the NaN in favour of the other slab end, so the
//!   fast form answers **miss** along the `min` face and the `max` face alike.
//!   A ray parallel to a slab and outside it gets both ends `+∞` or both
//!   `−∞`; when every slab end is `+∞` and `tmax = +∞` (for instance a
//!   direction whose other components are 0 or so small that `1/D`
//!   overflows), the fast form reports a **hit at `t = +∞`** for a ray that
//!   misses (found by the `slab` fuzz target).
//!
//! * [`pbrt`] (`pbrt`): pbrt-v4's `Bounds3::IntersectP` (M. Pharr,
//!   W. Jakob, G. Humphreys, *Physically Based Rendering*, 4th ed., 2023,
//!   "Bounding boxes" and "Robust ray–bounds intersections"), in f32:
//!   `invRayDir = 1 / d[i]`, `tNear`, `tFar`, a swap, then
//!   `tFar *= 1 + 2 * gamma(3)` with pbrt's `gamma(n) = nε/(1 − nε)`,
//!   `ε = 2^-24` ([`PBRT_WIDEN`] `= 1 + 3 · 2^-23`), and
//!   `t0 = tNear > t0 ? tNear : t0; t1 = tFar < t1 ? tFar : t1;
//!   if (t0 > t1) return false`. Each end carries about `γ₃` of relative
//!   error; widening every exit by `2γ₃` is pbrt's way of never missing a
//!   box the ray truly touches (it may hit one the ray passes within
//!   about `3 · 2^-23 |t|` of: a conservative test, which is what a BVH
//!   traversal needs). The widening scales `|tFar|`, so a negative exit
//!   moves *down*; and `D = 0` gives `±∞` ends or NaN (`0 × ∞` on a face
//!   plane), which the `?:` comparisons drop: along a face with `D = +0`
//!   the axis is ignored (a hit, as the closed box), with `D = −0` an end
//!   of `−∞` or `+∞` empties the interval (a false miss). A subnormal
//!   `D[i]` (below `2^-128`) makes `1/D[i]` overflow to `∞`, so the axis is
//!   treated as parallel: from an origin on that face plane the NaN end is
//!   dropped and the ray, which truly leaves the slab at once, hits (the
//!   campaign's `nearly_parallel` false hits, far from any boundary in `t`).
//!   Bound
//!   (`pbrt_certified`): the ends as [`fast`]'s, the widened exit one
//!   more rounding.
//! * [`williams`] (`williams`): A. Williams, S. Barrus, R. K. Morley and
//!   P. Shirley, "An Efficient and Robust Ray–Box Intersection Algorithm",
//!   *Journal of Graphics Tools* 10(1), 2005, the optimized version, in
//!   f32: the ray stores `inv_direction` and `sign[i] = inv_direction[i] < 0`
//!   ([`WilliamsRay`]), the box its corners as `parameters[2]`, the entry
//!   of each axis is `(parameters[sign[i]][i] − R[i]) · inv_direction[i]`
//!   and the exit the other corner's, with the paper's early outs and its
//!   final test `(tmin < t1) && (tmax > t0)` kept as written. That test is
//!   an **open** interval: a box whose entry is exactly `t1` (`tmax`), or
//!   whose exit is exactly `t0` (`tmin`: a ray starting on the far face,
//!   leaving), is a miss, where the closed statement hits. The sign array
//!   makes `D = −0` pick the corners `1/−0 = −∞` calls for, so a ray
//!   parallel to a slab and inside it gets the ends `−∞, +∞` with either
//!   zero. On a face plane with `D = 0` the end is NaN: the `y` and `z`
//!   comparisons drop it (a hit, as the closed box), but a NaN `x` end is
//!   kept as `tmin` or `tmax`, and the final test fails (a false miss).
//!   A subnormal `D[i]` overflows `1/D[i]` as in pbrt's form (false hits
//!   and misses in `nearly_parallel`). Bound (`williams_certified`): the ends as [`fast`]'s; the interval
//!   comparisons decided strictly.
//!
//! # Error bound of the textbook and fast forms
//!
//! Each `t1 = (X1 - R) / D` is computed with two roundings, so it is within
//! about `2u |t1|` (relative; `u = 2^-24` in f32, `2^-53` in f64) of the
//! exact slab end; the fast form's
//! reciprocal adds one more rounding (about `3 · 2^-24` in all). A wrong
//! hit/miss therefore needs two slab ends of different axes (or a slab end
//! and `tmin`/`tmax`) within a few ulps of each other: the ray passes within
//! a few ulps (relative to `|t|`) of a box edge or corner, or of the interval
//! ends. The harness checks that every disagreement it finds is near such a
//! boundary.
//!
//! ```
//! use rayproof::geom::{Aabb, Interval, Ray};
//! use rayproof::query::slab::{self, Input};
//! use glam::Vec3;
//! let input = Input {
//!     ray: Ray::new(Vec3::ZERO, Vec3::X).unwrap(),
//!     interval: Interval::default(),
//!     aabb: Aabb::new(Vec3::new(1.0, -1.0, -1.0), Vec3::new(2.0, 1.0, 1.0)).unwrap(),
//! };
//! let hit = slab::robust(&input);
//! assert_eq!((hit.t, hit.t_exit), (Some(1.0), Some(2.0)));
//! assert_eq!(slab::textbook(&input).unwrap().tnear, 1.0);
//! ```

#[cfg(feature = "rug")]
use super::Location;
use super::{Answer, ExactVerdict, Form, RobustOf, Test};
use crate::arith::Fraction;
use crate::arith::Precision;
use crate::arith::Real;
use crate::geom::{Aabb, AabbOf, Interval, IntervalOf, RayOf};
use glam::Vec3;
#[cfg(feature = "rug")]
use rug::Rational;
use std::cmp::Ordering;

/// A slab query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The box.
    pub aabb: AabbOf<F>,
}

/// An f32 slab query.
pub type Input = InputOf<f32>;

impl Input {
    /// The same query in precision `F` (exact: every f32 is an `F`).
    #[inline]
    pub fn to_precision<F: Real>(&self) -> InputOf<F> {
        InputOf {
            ray: self.ray.to_precision(),
            interval: self.interval.to_precision(),
            aabb: self.aabb.to_precision(),
        }
    }
}

/// An exact hit: entry and exit parameters, and where the entry lies.
#[derive(Debug, Clone, PartialEq)]
#[cfg(feature = "rug")]
pub struct ExactHit {
    /// Smallest `t` in `[tmin, tmax]` with `P(t)` in the box.
    pub tnear: Rational,
    /// Largest such `t`.
    pub tfar: Rational,
    /// Where `P(tnear)` lies: interior, face, edge or corner.
    pub location: Location,
}

/// A hit of a form computing in precision `F`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HitOf<F> {
    /// Entry parameter, clipped to `tmin`.
    pub tnear: F,
    /// Exit parameter, clipped to `tmax`.
    pub tfar: F,
}

/// An f32 hit.
pub type Hit = HitOf<f32>;

pub mod batch;
mod forms;
#[cfg(feature = "rug")]
mod reference;
mod robust;
mod walk;

pub use forms::{
    FastRay, PBRT_WIDEN, WilliamsRay, fast, pbrt, pbrt_gamma, textbook, textbook_certified,
    textbook_f64, williams,
};
pub(crate) use forms::{
    fast_certified, pbrt_certified, textbook_f64_certified, williams_certified, williams_query,
};
#[cfg(feature = "rug")]
pub use reference::{exact_naive, reference};
pub use robust::{Coords, exact_verdict_of, robust, robust_exact, robust_query};

/// Decides [`Input`] exactly and with the textbook and fast f32 forms.
pub struct Slab;

fn verdict<F: Real>(hit: Option<HitOf<F>>) -> Answer {
    Answer {
        t_exit: hit.map(|h| h.tfar.to_f64()),
        ..Answer::hit_at(hit.map(|h| h.tnear))
    }
}

/// The exact verdict of a rug hit record, shared by both rug forms.
#[cfg(feature = "rug")]
pub fn exact_verdict(hit: Option<ExactHit>) -> ExactVerdict {
    ExactVerdict {
        hit: hit.is_some(),
        location: hit.as_ref().map(|h| h.location),
        t: hit.as_ref().map(|h| Fraction::from_rug(&h.tnear)),
        t_exit: hit.as_ref().map(|h| Fraction::from_rug(&h.tfar)),
        ..ExactVerdict::default()
    }
}

impl Test for Slab {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "slab";
    const EXIT: bool = true;
    const CONVENTIONS: &'static [super::Convention] = super::RAY_CONVENTIONS;
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        Some(InputOf {
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
            aabb: AabbOf::new(
                super::map3::<F, G>(i.aabb.min(), pos),
                super::map3::<F, G>(i.aabb.max(), pos),
            )
            .ok()?,
        })
    }
    fn probe<F: Real>(i: &InputOf<F>) -> super::Probe<F> {
        super::ray_probe(&i.ray, &i.interval)
    }
    fn with_probe<F: Real>(i: &InputOf<F>, p: super::Probe<F>) -> Option<InputOf<F>> {
        match p {
            super::Probe::Ray(ray, interval) => Some(InputOf {
                ray,
                interval,
                ..*i
            }),
            super::Probe::Point(_) => None,
        }
    }
    fn exact<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        open_slab(exact_verdict_of(input), input.interval.tmin(), c)
    }
    fn robust(input: &Input, c: &super::Conventions) -> crate::query::Robust {
        open_slab_robust(robust(input), input, c)
    }
    fn robust64(input: &Input, c: &super::Conventions) -> RobustOf<f64> {
        open_slab_robust(
            robust_query::<f64>(&Coords::of(input)).expect("always decided"),
            input,
            c,
        )
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        open_slab(exact_verdict(reference(input)), input.interval.tmin(), c)
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| verdict(textbook(i)),
                textbook_certified,
            ),
            Form::new(
                "fast",
                Precision::F32,
                |i| verdict(fast(&FastRay::new(&i.ray, &i.interval), &i.aabb)),
                fast_certified,
            ),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| verdict(textbook_f64(i)),
                textbook_f64_certified,
            ),
            Form::new("pbrt", Precision::F32, |i| verdict(pbrt(i)), pbrt_certified),
            Form::new(
                "williams",
                Precision::F32,
                |i| verdict(williams_query(i)),
                williams_certified,
            ),
        ];
        FORMS
    }
}

impl super::CaseFields for Slab {
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "box"];
    fn read<F: Real>(
        fields: &crate::fields::Fields,
    ) -> Result<InputOf<F>, crate::fields::CaseError> {
        let mut prefix = String::new();
        let b = fields.object("box", "an object {\"min\", \"max\"}", &mut prefix)?;
        let (min, max) = (b.vec3::<F>("min")?, b.vec3::<F>("max")?);
        Ok(InputOf {
            ray: fields.ray()?,
            interval: fields.interval()?,
            aabb: AabbOf::new(min, max)?,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        use crate::fields::vec3_value;
        crate::fields::ray_fields(m, &i.ray, &i.interval);
        let mut b = serde_json::Map::new();
        b.insert("min".into(), vec3_value::<F>(i.aabb.min()));
        b.insert("max".into(), vec3_value::<F>(i.aabb.max()));
        m.insert("box".into(), serde_json::Value::Object(b));
    }
}

impl super::Classes for Slab {
    fn classes() -> &'static [crate::classes::Class<Input>] {
        classes::SLAB
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = &[
        ("near_boundary_f64", "corner"),
        ("far_offset_f64", "edge"),
        ("huge_tiny_f64", "random"),
    ];
    const AROUND: &'static [(&'static str, &'static str)] = &[("edge", GRAZE)];
    fn map_case(class: &str) -> Option<Vec<Input>> {
        (class == GRAZE).then(graze).flatten().map(|i| vec![i])
    }
}

impl super::Oracles for Slab {
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, _: &ExactVerdict, _: bool) -> Vec<String> {
        let (a, b) = (reference(i), exact_naive(i));
        if a != b {
            vec![format!("exact slab {a:?} != exact naive slab {b:?}")]
        } else {
            Vec::new()
        }
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        margin::slab_margin(i)
    }
}

impl super::FuzzInput for Slab {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(u: &mut arbitrary::Unstructured<'_>) -> arbitrary::Result<Option<(Input, bool)>> {
        use arbitrary::Arbitrary;
        Ok(fuzz::input(fuzz::SlabInput::arbitrary(u)?).map(|i| (i, false)))
    }
}

/// Under an open lower end the hit parameters are `(tmin, tfar]`: a ray
/// that only touches the box at `t = tmin` (its exit) misses; otherwise
/// the entry stays the infimum, `tmin` for an origin inside.
fn open_slab<F: Real>(v: ExactVerdict, tmin: F, c: &super::Conventions) -> ExactVerdict {
    let at_tmin = |t: &Option<Fraction>| {
        t.as_ref()
            .is_some_and(|t| t.cmp_float(tmin.to_f64()) == Ordering::Equal)
    };
    if c.tmin_open && v.hit && at_tmin(&v.t_exit) {
        ExactVerdict {
            hit: false,
            t: None,
            t_exit: None,
            location: None,
            ..v
        }
    } else {
        v
    }
}

/// [`open_slab`] of a robust verdict: the exit rounds to `tmin` only if
/// it may be `tmin`, and then the exact verdict decides.
fn open_slab_robust<P: Real>(r: RobustOf<P>, i: &Input, c: &super::Conventions) -> RobustOf<P> {
    let tmin = i.interval.tmin();
    if c.tmin_open && r.hit && r.t_exit.is_some_and(|t| t.to_f64() == f64::from(tmin)) {
        let e = open_slab(exact_verdict_of(i), tmin, c);
        if !e.hit {
            return RobustOf {
                hit: false,
                t: None,
                t_exit: None,
                location: None,
                ..r
            };
        }
    }
    r
}

/// The map-only case name: a ray grazing a box's silhouette edge (see
/// `graze`).
pub const GRAZE: &str = "graze";

/// The map-only slab case: a ray grazing a box's silhouette edge (its
/// origin beyond one face of the edge, within the slab of the other),
/// with generic f32 coordinates, so that nearby rays miss on one side and
/// hit on the other. (The generators aim at an edge from beyond both of
/// its faces, where every nearby ray hits.)
fn graze() -> Option<Input> {
    let aabb = Aabb::new(Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.7, 0.9, 0.8)).ok()?;
    let aim = Vec3::new(0.7, 0.9, 0.55);
    let origin = Vec3::new(1.7, 0.35, 0.61);
    Some(Input {
        ray: RayOf::new(origin, aim - origin).ok()?,
        interval: Interval::default(),
        aabb,
    })
}

pub mod classes;
/// The generator classes.
#[cfg(feature = "fuzz")]
pub(crate) mod fuzz;
/// The margin (how far from the decision's boundary).
#[cfg(feature = "rug")]
pub mod margin;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Ray;
    use glam::Vec3;

    fn input(o: [f32; 3], d: [f32; 3]) -> Input {
        Input {
            ray: Ray::new(Vec3::from(o), Vec3::from(d)).unwrap(),
            interval: Interval::default(),
            aabb: Aabb::new(Vec3::ZERO, Vec3::ONE).unwrap(),
        }
    }

    type SlabForm = fn(&Input) -> Option<Hit>;

    fn hits(f: SlabForm, i: &Input) -> Option<(f32, f32)> {
        f(i).map(|h| (h.tnear, h.tfar))
    }

    #[test]
    fn pbrt_and_williams_decide_the_lecture_examples() {
        let forms: [(&str, SlabForm); 2] = [("pbrt", pbrt), ("williams", williams_query)];
        for (name, f) in forms {
            // The spec example: enters the x face at t = 1, leaves at 2
            // (pbrt's exit is widened).
            let i = input([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
            let (tnear, tfar) = hits(f, &i).unwrap();
            assert_eq!(tnear, 1.0, "{name}");
            assert!(tfar == 2.0 || tfar == 2.0 * PBRT_WIDEN, "{name} {tfar}");
            // Through a box edge and a box corner: the closed box is hit.
            assert!(
                f(&input([-1.0, -1.0, 0.5], [1.0, 1.0, 0.0])).is_some(),
                "{name}"
            );
            assert!(f(&input([-1.0; 3], [1.0; 3])).is_some(), "{name}");
            // Parallel to a face, outside its slab; behind the ray.
            assert_eq!(f(&input([-1.0, 0.5, 1.5], [1.0, 0.0, 0.0])), None, "{name}");
            assert_eq!(f(&input([3.0, 0.5, 0.5], [1.0, 0.0, 0.0])), None, "{name}");
            // Starting inside: the entry is clipped to tmin.
            assert_eq!(
                hits(f, &input([0.5; 3], [1.0, 0.0, 0.0])).map(|h| h.0),
                Some(0.0),
                "{name}"
            );
            assert!(pbrt_certified(&i) && williams_certified(&i));
        }
    }

    #[cfg(feature = "rug")]
    #[test]
    fn pbrt_widens_tfar_into_a_false_hit_just_outside_a_box_edge() {
        assert_eq!(PBRT_WIDEN, 1.0 + 3.0 * f32::EPSILON);
        // x's slab ends at t = 1, y's begins at t = 1 + 2^-22: the ray
        // passes 2^-22 outside the edge x = y = 1 (every value exact).
        let i = input([0.0, 2.0 + 2f32.powi(-22), 0.5], [1.0, -1.0, 0.0]);
        assert_eq!(reference(&i), None);
        assert_eq!(textbook(&i), None);
        // tFar = 1 · (1 + 3·2^-23) reaches the entry: pbrt hits.
        assert_eq!(
            hits(pbrt, &i),
            Some((1.0 + 2f32.powi(-22), 1.0 + 3.0 * f32::EPSILON))
        );
        assert!(!pbrt_certified(&i), "a false hit is never certified");
        // Twice as far out, the widening no longer reaches.
        let i = input([0.0, 2.0 + 2f32.powi(-21), 0.5], [1.0, -1.0, 0.0]);
        assert_eq!(pbrt(&i), None);
    }

    #[cfg(feature = "rug")]
    #[test]
    fn williams_sign_array_counts_a_negative_zero_direction_as_negative() {
        let r = WilliamsRay::new(
            &Ray::new(Vec3::new(0.5, 0.5, -1.0), Vec3::new(-0.0, 0.0, 1.0)).unwrap(),
        );
        assert_eq!(r.sign, [1, 0, 0]);
        assert_eq!(r.inv_direction.x, f32::NEG_INFINITY);
        // Parallel and inside the x and y slabs, with either zero: a hit,
        // the infinite ends chosen by the sign array.
        for dx in [0.0, -0.0] {
            for dy in [0.0, -0.0] {
                let i = input([0.5, 0.5, -1.0], [dx, dy, 1.0]);
                assert_eq!(hits(williams_query, &i), Some((1.0, 2.0)), "{dx} {dy}");
                assert!(williams_certified(&i));
            }
        }
        // Along a face plane, 0 × ∞ is NaN: dropped by the y and z
        // comparisons (a hit, as the closed box), but kept as tmin or tmax
        // on the x axis, where the final test fails (a false miss).
        for d in [0.0, -0.0] {
            let on_y_face = input([0.5, 0.0, -1.0], [0.0, d, 1.0]);
            assert!(reference(&on_y_face).is_some());
            assert!(williams_query(&on_y_face).is_some(), "y face, dy = {d}");
            assert!(williams_certified(&on_y_face));
            let on_x_face = input([0.0, 0.5, -1.0], [d, 0.0, 1.0]);
            assert!(reference(&on_x_face).is_some());
            assert_eq!(williams_query(&on_x_face), None, "x face, dx = {d}");
            assert!(!williams_certified(&on_x_face));
        }
    }

    #[cfg(feature = "rug")]
    #[test]
    fn williams_open_interval_misses_a_box_touching_either_end() {
        // The box's exit is t = 0 = tmin: the closed statement hits (at the
        // far face), the paper's `tmax > t0` does not.
        let i = input([1.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
        assert!(reference(&i).is_some());
        assert_eq!(williams_query(&i), None);
        // The entry is t = 1 = tmax: `tmin < t1` fails.
        let mut i = input([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
        i.interval = Interval::new(0.0, 1.0).unwrap();
        assert!(reference(&i).is_some());
        assert_eq!(williams_query(&i), None);
        assert!(!williams_certified(&i));
        // pbrt's closed comparisons hit both.
        assert!(pbrt(&i).is_some());
        assert!(pbrt(&input([1.0, 0.5, 0.5], [1.0, 0.0, 0.0])).is_some());
    }

    #[cfg(feature = "rug")]
    #[test]
    fn pbrt_along_a_face_depends_on_the_sign_of_a_zero_direction() {
        // +0: 0 × +∞ = NaN is dropped by pbrt's comparisons on both faces.
        // −0: on the min face tFar = −∞ empties the interval; on the max
        // face tNear = +∞ does.
        for (o, d, hit) in [
            ([0.5, 0.0, -1.0], 0.0, true),
            ([0.5, 1.0, -1.0], 0.0, true),
            ([0.5, 0.0, -1.0], -0.0, false),
            ([0.5, 1.0, -1.0], -0.0, false),
        ] {
            let i = input(o, [0.0, d, 1.0]);
            assert!(reference(&i).is_some());
            assert_eq!(pbrt(&i).is_some(), hit, "{o:?} {d}");
            assert_eq!(pbrt_certified(&i), hit, "{o:?} {d}");
        }
    }

    /// An f64 slab whose x ends pass through a subnormal `1/D`:
    /// `D = 1.6253686828528924e308` (above 2^1023), so `fl(1/D)` is off by
    /// nearly 4u, and `fl(X · fl(1/D))` for `X = 1.2426404322359928e308` is
    /// more than 3u above the exact end `X / D`. The box is flat in x
    /// (entry = exit = `X / D`) and `tmax` the f64 nearest `X / D`, which
    /// is above it: the closed interval is hit. A relative bound of 3u put
    /// the end above `tmax`, and the query was a miss.
    #[cfg(feature = "rug")]
    fn through_a_subnormal_reciprocal() -> InputOf<f64> {
        use glam::DVec3;
        let (d, x) = (1.6253686828528924e308, 1.2426404322359928e308);
        let tmax = 0.7645283469193437;
        assert!((1.0 / d) < f64::MIN_POSITIVE && x * (1.0 / d) > tmax.next_up());
        let q = |v: f64| Rational::from_f64(v).unwrap();
        assert!(q(tmax) > q(x) / q(d));
        InputOf {
            ray: RayOf::new(DVec3::ZERO, DVec3::new(d, 1.0, 1.0)).unwrap(),
            interval: IntervalOf::new(0.0, tmax).unwrap(),
            aabb: AabbOf::new(DVec3::new(x, -1.0, -1.0), DVec3::new(x, 2.0, 2.0)).unwrap(),
        }
    }

    #[cfg(feature = "rug")]
    #[test]
    fn an_f64_slab_end_through_a_subnormal_reciprocal_is_decided_exactly() {
        let i = through_a_subnormal_reciprocal();
        let reference = exact_verdict(reference(&i));
        assert!(reference.hit, "{reference:?}");
        assert_eq!(exact_verdict_of(&i), reference);
        let q = Coords::of(&i);
        let t = reference.t.as_ref().unwrap().round::<f64>();
        assert_eq!(t, 0.7645283469193437);
        for r in [
            robust_query::<f64>(&q).unwrap(),
            robust_exact::<f64>(&q, false).unwrap().0,
        ] {
            assert_eq!((r.hit, r.t, r.t_exit), (true, Some(t), Some(t)));
        }
        assert!(robust_query::<f32>(&q).unwrap().hit);
    }
}
