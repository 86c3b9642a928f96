//! Ray versus sphere: the quadratic of slide "Ray-Sphere Intersection".
//!
//! # What it decides
//!
//! The sphere is the **surface** `|P − c| = r` (not the ball; `r = 0` is
//! one point). With `P(t) = R + tD`, the ray meets it where
//! `A t² + B t + C = 0`, `A = D · D`, `B = 2 D · (R − c)`,
//! `C = |R − c|² − r²`, i.e. at `t∓ = (−B ∓ √Δ) / 2A`, `Δ = B² − 4AC`.
//! The ray hits iff `Δ ≥ 0` and a root lies in the interval; the hit is
//! the **least** root in it (`t−` when it is in the interval, else `t+`),
//! so a ray starting inside the sphere hits it on the way out.
//!
//! Boundary conventions, each tested at the boundary itself:
//!
//! * the interval is **closed**, `[tmin, tmax]`, unless the case says
//!   `tmin_open` (then `(tmin, tmax]`: a root exactly at `tmin` does not
//!   count, and the other root, if it is in the interval, is the hit — a
//!   ray spawned on the surface going in hits the far side);
//! * a **tangent** ray (`Δ = 0` exactly) **hits**, at the double root,
//!   located `tangent`; every other hit is `secant`;
//! * an **origin on the surface** (`C = 0`) hits at `t = 0` (a root) under
//!   the closed interval with `tmin = 0`, whichever way it points.
//!
//! `exact.t` is the root as a reduced fraction where it is rational (`Δ` a
//! perfect square), else [`ExactVerdict::t_root`], the [`Root`]
//! `root:smaller:A,B,C` / `root:larger:A,B,C`; either way `t_nearest` is
//! the correctly rounded float.
//!
//! # The fast exact stage (no rug)
//!
//! [`robust`] and [`Test::exact`] decide in two stages.
//!
//! **Filter.** The half-`b` quantities `A`, `b = D · (R − c)`,
//! `C`, `Δ/4 = b² − AC` and the roots `(−b ∓ √(Δ/4)) / A` are evaluated on
//! f64 enclosures ([`Rounded`] over f64: interval arithmetic, each
//! operation widened by one f64 rounding and `2^-1074`, and by `2^-40`
//! relative for the rounding of the bounds themselves; no enclosure on
//! overflow). The filter decides when the enclosure of `Δ/4` excludes 0
//! (then: miss, or a certain secant), the enclosures of the roots are clear
//! of `tmin` and `tmax`, and [`certain_round`] rounds the chosen root's
//! enclosure to one float. A tangent is never decided here.
//!
//! **Exact.** Everything else is decided on integers. The ten coordinates
//! `R, D, c, r` are `X · 2^E` with integers `|X| < 2^w` ([`Scaled`]); then
//! `R − c` is below `2^(w+1)`, and scaled by `2^(-2E)` the coefficients are
//! integers with `A < 3 · 2^(2w) < 2^(2w+2)`, `|B| < 2 · 3 · 2^(2w+1) <
//! 2^(2w+4)`, `|C| ≤ max(|R − c|², r²) < 2^(2w+4)`: all below `2^cb`,
//! `cb = 2w + 4`. The discriminant `B² − 4AC` is below `2^(4w+8) + 2^(4w+8)
//! = 2^(4w+9)`, so its sign is exact in `4w + 10` bits. A root is compared
//! with a float (or a rounding midpoint) `x = m · 2^e` by the signs of
//! `q(x)` and `q'(x)` (`root::cmp_root`, no square root), exact in
//! `cb + 113 + 2|e|` bits (`root::cmp_bits`), and rounded correctly by
//! the midpoint search over those comparisons (`root::round_root`).
//! For f32 inputs `w ≤ 277` (from `2^-149` to `2^127`'s top bit), so the
//! discriminant needs at most 1118 bits; the comparisons with `tmin`,
//! `tmax` (`|e| ≤ 149`) at most 980, and the rounding of a root to f32
//! or f64 a little more for the rare roots far outside the inputs' range.
//! For f64 inputs `w ≤ 2098` and `4w + 10` reaches 8402 bits: every width
//! is taken from `i128`, `Wide<4…32>` up to 2048 bits and from [`BigInt`]
//! (num-bigint) beyond ([`with_ring!`](crate::arith::root::with_ring)), so the whole f64
//! range is decided and nothing panics.
//!
//! The rug reference (`reference_verdict`) decides by [`Surd`]s
//! `α + β√δ` (exact comparison by squaring with sign bookkeeping): a
//! different formulation (the quarter discriminant, surds, GMP) of the
//! same statement, cross-checked against the fast stage in the tests, the
//! fuzz target and the campaign.
//!
//! # The forms
//!
//! Each in f32 and (suffix `_f64`) in f64 on the f32 inputs, written once
//! over [`Real`]:
//!
//! * `textbook` (`textbook_of`): the slides: `a = D·D`, `b = 2 D·(R−c)`,
//!   `c = (R−c)·(R−c) − r²`, `disc = b² − 4ac`, `t = (−b ∓ √disc) / 2a`.
//!   `b² − 4ac` cancels for grazing rays, and `−b + √disc` cancels for the
//!   near root of a ray starting near the surface (the reason renderers
//!   need an epsilon for secondary rays).
//! * `half_b` (`half_b_of`): `b = D·(R−c)`, `disc = b² − ac`,
//!   `t = (−b ∓ √disc) / a`: two fewer roundings, the same cancellations.
//! * `rtg` (`rtg_of`): E. Haines, J. Günther, T. Akenine-Möller,
//!   "Precision Improvements for Ray/Sphere Intersection", *Ray Tracing
//!   Gems* ch. 7 (2019): the discriminant from the distance of the centre
//!   to the line, `Δ/(4a) = r² − |f + (b'/a) D|²` with `f = R − c`,
//!   `b' = −f·D`, which does not cancel for a distant sphere, and the
//!   stable root pair `q = b' + sign(b') √(a Δ/(4a))`, `t₀ = c/q`,
//!   `t₁ = q/a`, which does not cancel for the near root.
//!
//! # Error bounds of the forms
//!
//! Each form's certificate (`textbook_certified_of` and the others)
//! evaluates the form's own chain of operations on [`Rounded`] enclosures
//! in its precision (`u = 2^-24` or `2^-53`, plus the subnormal step per
//! operation): each enclosure holds both the form's computed value and the
//! exact value of the same expression, which for every form is the true
//! `Δ` (up to a positive factor) and the true roots. The answer is
//! certified when the discriminant's enclosure excludes zero and each
//! root's enclosure is clear of `tmin` and `tmax`: then the form and the
//! exact test make every decision alike. Grazing rays (`Δ` within the
//! enclosure's width of 0) and roots within it of an interval end are not
//! certified; the textbook's enclosure of `Δ` is about
//! `2^-24 · (b² + 4|ac|)` wide, and `rtg`'s about `2^-24 · r²`.
//!
//! ```
//! use rayproof::geom::{Interval, Ray, Sphere};
//! use rayproof::query::sphere::{self, Input};
//! use glam::Vec3;
//! let input = Input {
//!     ray: Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap(),
//!     interval: Interval::default(),
//!     sphere: Sphere::new(Vec3::ZERO, 2.0).unwrap(),
//! };
//! assert_eq!(sphere::robust(&input), Some((3.0, rayproof::query::Location::Secant)));
//! assert_eq!(sphere::textbook(&input), Some(3.0));
//! // Through (1, 1) at radius 2: t = 5 − √2, irrational.
//! let off = Input { ray: Ray::new(Vec3::new(1.0, 1.0, -5.0), Vec3::Z).unwrap(), ..input };
//! let v = sphere::exact_verdict_of(&off, false);
//! assert_eq!(v.t, None);
//! assert_eq!(v.t_root.unwrap().to_string(), "root:smaller:1/1,-10/1,23/1");
//! assert_eq!(sphere::robust(&off).unwrap().0, (5.0f64 - 2.0f64.sqrt()) as f32);
//! ```

#[cfg(feature = "rug")]
mod surd;

pub use crate::arith::root::Root;
#[cfg(feature = "rug")]
pub use surd::Surd;

use super::{Answer, ExactVerdict, Form, Location, RobustOf, Test};
use crate::arith::root::{self, Dyadic, Ring, cmp_bits, cmp_root, round_root};
use crate::arith::{Fraction, Precision, Real, Scaled, certain_round, split};
use crate::bound::{Range, Rounded};
use crate::geom::{Interval, IntervalOf, RayOf, SphereOf};
use num_bigint::BigInt;
use std::cmp::Ordering;

mod robust;
#[cfg(feature = "rug")]
use robust::location;
pub use robust::{Coords, exact_verdict_of, robust, robust_exact, robust_query};
#[cfg(feature = "rug")]
mod reference;
#[cfg(feature = "rug")]
use reference::reference_coefficients;
#[cfg(feature = "rug")]
pub use reference::{ExactHit, reference};
#[cfg(feature = "rug")]
pub(crate) use reference::{reference_hit, reference_verdict};
mod forms;
use forms::answer;
pub use forms::textbook;
pub(crate) use forms::{
    half_b_certified_of, half_b_of, rtg_certified_of, rtg_of, textbook_certified_of, textbook_of,
};

/// A ray against a sphere, coordinates of precision `F`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The sphere.
    pub sphere: SphereOf<F>,
}

/// An f32 ray–sphere query.
pub type Input = InputOf<f32>;

// ---------------------------------------------------------------- the Test

/// Decides [`Input`] exactly and by the textbook, half-`b` and *Ray
/// Tracing Gems* forms in f32 and f64.
pub struct SphereTest;

impl Test for SphereTest {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "sphere";
    const CONVENTIONS: &'static [super::Convention] = super::RAY_CONVENTIONS;
    /// The centre is a position, the radius a length (mapped as a
    /// direction: scaled, never shifted).
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        Some(InputOf {
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
            sphere: SphereOf::new(
                super::map3::<F, G>(i.sphere.center(), pos),
                dir(i.sphere.radius()).abs(),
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
        exact_verdict_of(input, c.tmin_open)
    }
    fn robust(input: &Input, c: &super::Conventions) -> super::Robust {
        robust_query::<f32>(&Coords::of(input), c.tmin_open)
    }
    fn robust64(input: &Input, c: &super::Conventions) -> RobustOf<f64> {
        robust_query::<f64>(&Coords::of(input), c.tmin_open)
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        reference_verdict(input, c.tmin_open)
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| answer(textbook_of::<f32>(i)),
                textbook_certified_of::<f32>,
            ),
            Form::new(
                "half_b",
                Precision::F32,
                |i| answer(half_b_of::<f32>(i)),
                half_b_certified_of::<f32>,
            ),
            Form::new(
                "rtg",
                Precision::F32,
                |i| answer(rtg_of::<f32>(i)),
                rtg_certified_of::<f32>,
            ),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| answer(textbook_of::<f64>(i)),
                textbook_certified_of::<f64>,
            ),
            Form::new(
                "half_b_f64",
                Precision::F64,
                |i| answer(half_b_of::<f64>(i)),
                half_b_certified_of::<f64>,
            ),
            Form::new(
                "rtg_f64",
                Precision::F64,
                |i| answer(rtg_of::<f64>(i)),
                rtg_certified_of::<f64>,
            ),
        ];
        FORMS
    }
}

impl super::CaseFields for SphereTest {
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "sphere"];
    fn read<F: Real>(
        fields: &crate::fields::Fields,
    ) -> Result<InputOf<F>, crate::fields::CaseError> {
        let mut prefix = String::new();
        let s = fields.object("sphere", "an object {\"center\", \"radius\"}", &mut prefix)?;
        let (center, radius) = (s.vec3::<F>("center")?, s.num::<F>("radius")?);
        Ok(InputOf {
            ray: fields.ray()?,
            interval: fields.interval()?,
            sphere: SphereOf::new(center, radius)?,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        use crate::fields::{num_of, vec3_value};
        crate::fields::ray_fields(m, &i.ray, &i.interval);
        let mut s = serde_json::Map::new();
        s.insert("center".into(), vec3_value::<F>(i.sphere.center()));
        s.insert("radius".into(), num_of::<F>(i.sphere.radius()));
        m.insert("sphere".into(), serde_json::Value::Object(s));
    }
}

impl super::Classes for SphereTest {
    fn classes() -> &'static [crate::classes::Class<Input>] {
        classes::CLASSES
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = &[
        ("near_boundary_f64", "tangent"),
        ("far_offset_f64", "tangent"),
        ("huge_tiny_f64", "random"),
    ];
    const AROUND: &'static [(&'static str, &'static str)] = &[("tangent", "tangent")];
}

impl super::Oracles for SphereTest {
    const BOUNDARY: &'static [Location] = &[Location::Tangent];
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, reference: &ExactVerdict, _: bool) -> Vec<String> {
        oracles::checks(i, reference)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        oracles::margin(i)
    }
}

impl super::FuzzInput for SphereTest {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(u: &mut arbitrary::Unstructured<'_>) -> arbitrary::Result<Option<(Input, bool)>> {
        use arbitrary::Arbitrary;
        Ok(fuzz::input(fuzz::SphereFuzz::arbitrary(u)?).map(|i| (i, false)))
    }
}

pub mod classes;
#[cfg(feature = "fuzz")]
pub(crate) mod fuzz;
#[cfg(feature = "rug")]
mod oracles;

#[cfg(test)]
mod tests;
