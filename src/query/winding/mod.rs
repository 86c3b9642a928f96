//! 2D point in polygon by the winding number.
//!
//! # What it decides
//!
//! The winding number of the polygon around `p`, counter-clockwise
//! positive, computed as signed crossings of the ray from `p` towards `+x`
//! with **the same tie rules as [`super::crossing`]** (a vertex on the ray
//! counts as above it; a point on an edge acts as if nudged infinitesimally
//! left): an upward counted edge adds 1, a downward one subtracts 1. The
//! point is inside iff the winding number is non-zero (nonzero rule). For
//! the star pentagon the centre has winding number 2: inside by this rule,
//! outside by crossing parity.
//!
//! `exact.location` is the true position: `boundary` on an edge, otherwise
//! `inside` or `outside` by the nonzero rule.
//!
//! # The forms
//!
//! * `textbook`: signed crossings in f32, the same arithmetic as the
//!   crossing test (and the same error bound, see there).
//! * `textbook_f64`: the same signed crossings in f64 on the f32 inputs
//!   converted exactly ([`crossing::textbook_f64`], certified by the same
//!   bound with `u = 2^-53`).
//! * `angle_sum` (slide 32): the sum of the signed angles each edge subtends
//!   at `p`, divided by `2π` and rounded. Each angle is an `atan2` with
//!   about one ulp of error, so the sum is off by at most about
//!   `n · 2^-22` radians away from the boundary, far from the `π` that
//!   would change the rounded result; at the boundary an edge subtends `±π`
//!   and the answer is arbitrary. No bound in terms of distance is claimed.

use super::crossing;
use super::{Answer, Conventions, ExactVerdict, Form, PointInput, PointInputOf, Robust, Test, Tie};
use crate::arith::Precision;
use glam::Vec2;

/// The textbook f32 signed-crossing count.
pub fn textbook(input: &PointInput) -> i64 {
    crossing::textbook(input).winding
}

/// The textbook signed-crossing count computed in f64 on the f32 input
/// (converted exactly): [`crossing::textbook_f64`]'s arithmetic.
pub fn textbook_f64(input: &PointInput) -> i64 {
    crossing::textbook_f64(input).winding
}

/// The exact winding number under the default tie rules (the rug reference).
#[cfg(feature = "rug")]
pub fn reference(input: &PointInput) -> i64 {
    crossing::reference(input).winding
}

/// The robust form: the exact winding number and location.
pub fn robust(input: &PointInput) -> Robust {
    crossing::verdict_from_counts(&crossing::robust_of(input, Tie::LeftDown), true)
}

/// The winding number of the polygon whose `i`-th of `n` vertices is
/// `vertex(i)` around `p`, by summing angles in f32.
pub(crate) fn angle_sum_with(p: Vec2, n: usize, vertex: impl Fn(usize) -> Vec2) -> i64 {
    if n == 0 {
        return 0;
    }
    let mut total = 0.0f32;
    let mut a = vertex(n - 1) - p;
    for i in 0..n {
        let b = vertex(i) - p;
        total += a.perp_dot(b).atan2(a.dot(b));
        a = b;
    }
    // Saturating cast: a non-finite sum (from overflowing inputs) gives 0.
    (total / std::f32::consts::TAU).round() as i64
}

/// The angle-sum form for a point query.
pub fn angle_sum(input: &PointInput) -> i64 {
    let v = input.polygon().vertices();
    angle_sum_with(input.point(), v.len(), |i| v[i])
}

fn verdict(winding: i64) -> Answer {
    Answer {
        t_exit: None,
        prim: None,
        hit: winding != 0,
        t: None,
        winding: Some(winding),
        crossings: None,
    }
}

/// Decides a [`PointInput`] by the nonzero winding rule.
pub struct Winding;

impl Test for Winding {
    type Input<F: crate::arith::Real> = PointInputOf<F>;
    const NAME: &'static str = "winding";
    const PLANAR: bool = true;
    const CONVENTIONS: &'static [super::Convention] = super::PLANAR_CONVENTIONS;
    fn map<F: crate::arith::Real, G: crate::arith::Real>(
        i: &PointInputOf<F>,
        pos: &dyn Fn(F) -> G,
        _dir: &dyn Fn(F) -> G,
    ) -> Option<PointInputOf<G>> {
        i.map(pos)
    }
    fn probe<F: crate::arith::Real>(i: &PointInputOf<F>) -> super::Probe<F> {
        super::Probe::Point(i.point())
    }
    fn with_probe<F: crate::arith::Real>(
        i: &PointInputOf<F>,
        p: super::Probe<F>,
    ) -> Option<PointInputOf<F>> {
        i.with_probe(p)
    }
    fn exact<F: crate::arith::Real>(input: &PointInputOf<F>, c: &Conventions) -> ExactVerdict {
        ExactVerdict::from_robust(
            &crossing::verdict_from_counts(&crossing::robust_of(input, c.tie), true),
            None,
            None,
        )
    }
    fn robust(input: &PointInput, c: &Conventions) -> Robust {
        crossing::verdict_from_counts(&crossing::robust_of(input, c.tie), true)
    }
    fn robust64(input: &PointInput, c: &Conventions) -> super::RobustOf<f64> {
        super::without_t(&Self::robust(input, c))
    }
    #[cfg(feature = "rug")]
    fn reference<F: crate::arith::Real>(input: &PointInputOf<F>, c: &Conventions) -> ExactVerdict {
        let e = crossing::reference_full(input, c.tie);
        ExactVerdict::from_robust(&crossing::verdict_from_counts(&e, true), None, None)
    }
    fn forms() -> &'static [Form<PointInput>] {
        const FORMS: &[Form<PointInput>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| verdict(textbook(i)),
                crossing::textbook_certified,
            )
            .with_tie(Tie::LeftDown),
            Form::new(
                "angle_sum",
                Precision::F32,
                |i| verdict(angle_sum(i)),
                super::no_bound,
            ),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| verdict(textbook_f64(i)),
                crossing::textbook_f64_certified,
            )
            .with_tie(Tie::LeftDown),
        ];
        FORMS
    }
}

impl super::CaseFields for Winding {
    const FIELDS: &'static [&'static str] = PointInput::FIELDS;
    fn read<F: crate::arith::Real>(
        fields: &crate::fields::Fields,
    ) -> Result<PointInputOf<F>, crate::fields::CaseError> {
        PointInputOf::read(fields)
    }
    fn write<F: crate::arith::Real>(
        i: &PointInputOf<F>,
        m: &mut serde_json::Map<String, serde_json::Value>,
    ) {
        i.write(m)
    }
}

impl super::Classes for Winding {
    fn classes() -> &'static [crate::classes::Class<PointInput>] {
        super::crossing::classes::POLYGON
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = crossing::F64_BASES;
    const AROUND: &'static [(&'static str, &'static str)] = crossing::AROUND;
}

impl super::Oracles for Winding {
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &PointInput, _: &ExactVerdict, simple: bool) -> Vec<String> {
        crossing::oracle_checks(i, simple)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &PointInput) -> f64 {
        super::crossing::margin::point_margin(i)
    }
    const BOUNDARY: &'static [super::Location] = &[super::Location::Boundary];
}

impl super::FuzzInput for Winding {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(
        u: &mut arbitrary::Unstructured<'_>,
    ) -> arbitrary::Result<Option<(PointInput, bool)>> {
        use arbitrary::Arbitrary;
        Ok(super::crossing::fuzz::point_input(
            super::crossing::fuzz::PointFuzz::arbitrary(u)?,
        ))
    }
}
