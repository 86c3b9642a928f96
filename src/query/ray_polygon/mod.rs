//! Ray versus 3D polygon: ray–plane intersection, drop the dominant axis,
//! then a 2D point-in-polygon test (slide 33).
//!
//! # What it decides
//!
//! The polygon's plane passes through its first vertex `v₀` with the Newell
//! normal `n = Σ vᵢ × vᵢ₊₁` (for a planar polygon, twice its area times the
//! unit normal; for a non-planar one this *defines* the plane used). The ray
//! meets the plane at `t = n · (v₀ − R) / (n · D)`; `n · D = 0` is a miss
//! located `parallel` (a ray lying in the plane included) and `n = 0` a miss
//! located `degenerate`. `t` must lie in `[tmin, tmax]`. The hit point and
//! the polygon are projected by dropping the axis `k` of the largest `|nₖ|`
//! (the lowest such axis on a tie), keeping the other two in cyclic order
//! (`y,z` / `z,x` / `x,y`), and the 2D test of the case's `rule` decides:
//! odd [`super::crossing`] count, or non-zero [`super::winding`] number,
//! with those tests' tie rules (a boundary point counts as nudged left and
//! down in the projection). The winding number is reported relative to the
//! polygon's own orientation (multiplied by the sign of `nₖ`).
//!
//! `exact.location`: `interior` when the exact point is strictly inside by
//! the rule, `edge` or `vertex` when it lies exactly on the boundary
//! (whatever the tie rule then decides), none when it is outside.
//!
//! # Error bound of the f32 form
//!
//! The f32 Newell normal of `m` vertices is within `γ(m + 1)` of its
//! permanent per component (`Σ |vᵢ,ⱼ vᵢ₊₁,ₖ| + |vᵢ,ₖ vᵢ₊₁,ⱼ|`); `t` carries
//! that error and the dot products' roundings; the f32 hit point
//! `R + t̂ D` lies within `2u (|p| + |t̂ D|) + |t̂ − t| |D|` of the exact one
//! per component, and the 2D test adds the crossing test's bound for that
//! enclosure. A wrong answer needs the exact point that close to an edge, a
//! near-tie between the largest normal components (a different projection),
//! or `t` that close to `tmin`/`tmax`. [`textbook_certified`] implements it;
//! overflowing or underflowing normals (coordinates near `1e±19`) are not
//! certified.

use super::crossing::{self, Counts};
#[cfg(feature = "rug")]
use super::in_interval;
use super::{Answer, Cull, ExactVerdict, Form, Location, RobustOf, Test};
use crate::arith::Precision;
use crate::arith::Real;
use crate::arith::{Fraction, Int, Scale, ratio_cmp, ratio_round};
use crate::bound::{F64_SLACK, Range, U32, UNDERFLOW, f64x3, gamma32};
#[cfg(feature = "rug")]
use crate::exact::{QVec2, QVec3, axpy3, cross3, dot3, interval_of, q3_of, sub3};
use crate::geom::{IntervalOf, Polygon3Of, RayOf};
use glam::{Vec2, Vec3};
#[cfg(feature = "rug")]
use rug::Rational;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

mod reference;
pub use reference::PlaneMiss;
#[cfg(feature = "rug")]
use reference::oracle_checks;
#[cfg(feature = "rug")]
pub use reference::{ExactPlaneHit, exact_verdict, reference_plane};
#[cfg(feature = "rug")]
pub(crate) use reference::{reference_from, reference_of};
mod robust;
pub use robust::{Coords, exact_verdict_of, query_of, robust, robust_exact, robust_query};
mod forms;
#[cfg(feature = "rug")]
pub(crate) use forms::newell_normal;
pub use forms::{textbook, textbook_certified};

/// Which 2D test decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rule {
    /// Even-odd crossing count.
    Crossing,
    /// Non-zero winding number.
    Winding,
}

impl Rule {
    /// The name used in case files.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Rule::Crossing => "crossing",
            Rule::Winding => "winding",
        }
    }
    fn inside(self, c: &Counts) -> bool {
        match self {
            Rule::Crossing => c.crossings % 2 == 1,
            Rule::Winding => c.winding != 0,
        }
    }
}

/// A ray against a 3D polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct InputOf<F: Real> {
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
    /// The polygon.
    pub polygon: Polygon3Of<F>,
    /// The 2D rule.
    pub rule: Rule,
}

/// An f32 ray–polygon query.
pub type Input = InputOf<f32>;

/// The axis of the largest `|nₖ|`, lowest on a tie.
fn dominant_axis<T: PartialOrd>(abs: [T; 3]) -> usize {
    let mut k = 0;
    for i in 1..3 {
        if abs[i] > abs[k] {
            k = i;
        }
    }
    k
}

/// The two coordinates kept when axis `k` is dropped, in cyclic order.
fn kept(k: usize) -> (usize, usize) {
    ((k + 1) % 3, (k + 2) % 3)
}

fn fill_counts(
    winding: &mut Option<i64>,
    crossings: &mut Option<u64>,
    rule: Rule,
    c: Counts,
    flipped: bool,
) {
    match rule {
        Rule::Crossing => *crossings = Some(c.crossings),
        Rule::Winding => *winding = Some(if flipped { -c.winding } else { c.winding }),
    }
}

/// Decides an [`Input`] by plane hit and 2D test.
pub struct RayPolygon;

impl Test for RayPolygon {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "ray_polygon";
    const CONVENTIONS: &'static [super::Convention] = &[
        super::Convention::Cull,
        super::Convention::Tie,
        super::Convention::TminOpen,
    ];
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        Some(InputOf {
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
            polygon: Polygon3Of::new(
                i.polygon
                    .vertices()
                    .iter()
                    .map(|&v| super::map3::<F, G>(v, pos))
                    .collect(),
            )
            .ok()?,
            rule: i.rule,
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
                ..i.clone()
            }),
            super::Probe::Point(_) => None,
        }
    }
    fn exact<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        super::open_at_tmin(exact_verdict_of(input, c), input.interval.tmin(), c)
    }
    fn robust(input: &Input, c: &super::Conventions) -> crate::query::Robust {
        let r = robust_query::<f32, _>(&query_of(input, *c)).expect("f32 inputs always fit");
        super::open_at_tmin_robust(r, input.interval.tmin(), c, || exact_verdict_of(input, c))
    }
    fn robust64(input: &Input, c: &super::Conventions) -> RobustOf<f64> {
        let r = robust_query::<f64, _>(&query_of(input, *c)).expect("f32 inputs always fit");
        super::open_at_tmin_robust(r, input.interval.tmin(), c, || exact_verdict_of(input, c))
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &InputOf<F>, c: &super::Conventions) -> ExactVerdict {
        super::open_at_tmin(reference_of(input, c), input.interval.tmin(), c)
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[Form::new(
            "textbook",
            Precision::F32,
            textbook,
            textbook_certified,
        )];
        FORMS
    }
}

impl super::CaseFields for RayPolygon {
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "polygon", "rule"];
    fn read<F: Real>(f: &crate::fields::Fields) -> Result<InputOf<F>, crate::fields::CaseError> {
        let rule = match f.lookup("rule") {
            None => Rule::Crossing,
            Some(v) => match v.as_str() {
                Some("crossing") => Rule::Crossing,
                Some("winding") => Rule::Winding,
                _ => return Err(f.shape("rule", "\"crossing\" or \"winding\"", v)),
            },
        };
        Ok(InputOf {
            ray: f.ray()?,
            interval: f.interval()?,
            polygon: f.polygon3()?,
            rule,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        crate::fields::ray_fields(m, &i.ray, &i.interval);
        m.insert(
            "polygon".into(),
            crate::fields::points3_value::<F>(i.polygon.vertices()),
        );
        m.insert(
            "rule".into(),
            serde_json::Value::String(i.rule.name().into()),
        );
    }
}

impl super::Classes for RayPolygon {
    fn classes() -> &'static [crate::classes::Class<Input>] {
        classes::RAY_POLYGON
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = super::triangle::F64_BASES;
    const AROUND: &'static [(&'static str, &'static str)] =
        &[("edge", "edge"), ("vertex", "vertex")];
}

impl super::Oracles for RayPolygon {
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, exact: &ExactVerdict, _: bool) -> Vec<String> {
        oracle_checks(i, exact)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        margin::ray_polygon_margin(i)
    }
    const BOUNDARY: &'static [Location] = &[Location::Edge, Location::Vertex];
    #[cfg(feature = "rug")]
    fn reference_and_margin(
        i: &Input,
        robust: &crate::query::Robust,
    ) -> (crate::query::Robust, f64) {
        let on_boundary = robust.location.is_some_and(|l| Self::BOUNDARY.contains(&l));
        margin::ray_polygon_reference_and_margin(i, on_boundary)
    }
}

impl super::FuzzInput for RayPolygon {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(u: &mut arbitrary::Unstructured<'_>) -> arbitrary::Result<Option<(Input, bool)>> {
        use arbitrary::Arbitrary;
        Ok(fuzz::input(fuzz::RayPolygonFuzz::arbitrary(u)?).map(|i| (i, false)))
    }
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
    use glam::DVec3;

    /// Issue 16, row 2 (constructed): an f64 triangle in the plane
    /// z = 2^-129, a ray from the origin along (2^1000, 0, 2^1000). The
    /// exact `t = 2^-1129` rounds to 0, but `t·D` is `2^-129`: the hit
    /// point (2^-129, 0) is inside the triangle (1, −1), (3, −1), (2, 1)
    /// (times 2^-130) as seen along z, while the origin is outside it.
    fn hit_at_a_t_below_the_least_f64() -> InputOf<f64> {
        let s = 2f64.powi(-130);
        let z = 2.0 * s;
        InputOf {
            ray: RayOf::new(
                DVec3::ZERO,
                DVec3::new(2f64.powi(1000), 0.0, 2f64.powi(1000)),
            )
            .unwrap(),
            interval: IntervalOf::default(),
            polygon: Polygon3Of::new(vec![
                DVec3::new(s, -s, z),
                DVec3::new(3.0 * s, -s, z),
                DVec3::new(2.0 * s, s, z),
            ])
            .unwrap(),
            rule: Rule::Crossing,
        }
    }

    #[test]
    fn a_hit_whose_t_underflows_to_zero_is_a_hit() {
        let i = hit_at_a_t_below_the_least_f64();
        let c = super::super::Conventions::default();
        let q = query_of(&i, c);
        let (exact, t) = robust_exact::<f64, _>(&q, true).unwrap();
        assert!(exact.hit, "{exact:?}");
        assert_eq!(exact.location, Some(Location::Interior));
        assert_eq!(exact.t, Some(0.0));
        let two = num_bigint::BigUint::from(1u32);
        assert_eq!(t.unwrap().to_string(), format!("1/{}", two << 1129));
        assert_eq!(robust_query::<f64, _>(&q).unwrap(), exact);
        assert!(robust_query::<f32, _>(&q).unwrap().hit);
        let v = exact_verdict_of(&i, &c);
        assert!(v.hit && v.location == Some(Location::Interior), "{v:?}");
        #[cfg(feature = "rug")]
        {
            assert_eq!(v, reference_of(&i, &c));
            // The independent triangle formulas say the same.
            let tri = super::super::TriangleInputOf::<f64> {
                ray: i.ray,
                interval: i.interval,
                triangle: crate::geom::TriangleOf::new(
                    i.polygon.vertices()[0],
                    i.polygon.vertices()[1],
                    i.polygon.vertices()[2],
                )
                .unwrap(),
            };
            for reference in [
                super::super::barycentric::reference_of(&tri, Cull::None),
                super::super::plucker::reference_of(&tri, Cull::None),
            ] {
                assert!(reference.hit, "{reference:?}");
                assert_eq!(reference.t, v.t);
            }
        }
    }
}
