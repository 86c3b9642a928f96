//! 2D point in polygon by counting crossings of a ray.
//!
//! # What it decides
//!
//! From the point `p` a ray runs towards `+x`. An edge `(a, b)` is crossed
//! when its endpoints lie on opposite sides of the line `y = p.y`, where
//! **a vertex with `y == p.y` counts as above the ray** (so a horizontal
//! edge on the ray is never crossed, and a vertex on the ray is counted once
//! when its edges go on to opposite sides; when they turn back it is counted
//! not at all if they stay above the ray, and twice, leaving the parity
//! unchanged, if they stay below it).
//! A crossed edge is counted when its intersection with the line has
//! `x >= p.x`: a point **exactly on an edge** is treated as if it were
//! nudged infinitesimally left (and, by the vertex rule, down), so it is
//! inside when the polygon extends to its left. The point is inside iff
//! the count is odd (even-odd rule).
//!
//! These two rules are exactly the symbolic perturbation
//! `p' = (p.x - δ, p.y - ε)` with `0 < ε ≪ δ` infinitesimal: the count is the
//! true crossing count of `p'`, which lies on no edge. `perturbed_counts`
//! checks that claim independently, with explicit small rationals. That is why crossing
//! parity and the winding number of [`super::winding`] (same rules) always
//! have the same parity, and why the two tests agree on simple polygons.
//!
//! The exact test decides `x >= p.x` without division:
//! `x - p.x = orient(p, a, b) / (b.y - a.y)`, so the edge counts iff
//! `orient(p, a, b)` is `>= 0` for an upward edge and `<= 0` for a
//! downward one.
//!
//! `exact.location` is the true position, independent of the tie rules:
//! `boundary` when `p` lies on an edge (or vertex), otherwise `inside` or
//! `outside` by the even-odd rule.
//!
//! # The forms
//!
//! * `textbook` ([`textbook`]): the intersection `x` of each crossed edge
//!   in f32, counted when `x >= p.x`.
//! * `textbook_f64` ([`textbook_f64`]): the same count (written once,
//!   `counts_of`, over [`Real`]) in f64 on the f32 inputs converted
//!   exactly; the bound below with `u = 2^-53`
//!   (`textbook_f64_certified`).
//! * `pnpoly` ([`pnpoly`], `pnpoly_count`): W. Randolph Franklin's
//!   PNPOLY ("PNPOLY – Point Inclusion in Polygon Test",
//!   <https://wrfranklin.org/Research/Short_Notes/pnpoly.html>), in f32, as
//!   commonly copied (the C loop is in `pnpoly_count`'s doc). Its tie
//!   rule is the **mirror** of this module's: a vertex is above the ray
//!   only when strictly above (`verty > testy`), so a vertex level with
//!   `p` counts as *below* it, and an edge counts only when its
//!   intersection is strictly right of `p` (`testx < x`), so a point
//!   exactly on a crossed edge acts as if nudged *right*. With exact
//!   arithmetic that is the parity of `p + (δ, ε)`, `0 < ε ≪ δ`: the
//!   exact test under [`Tie::RightUp`]. On the boundary of an axis-aligned
//!   rectangle it puts the left and bottom edges and the lower-left corner
//!   inside and the rest of the boundary outside (the half-open
//!   `[x0, x1) × [y0, y1)`, so polygons tiling the plane count each point
//!   once), where the default rule takes the right and top edges and the
//!   upper-right corner. The campaign compares it with the default rule,
//!   so its boundary answers show as disagreements (`on_edge`,
//!   `on_vertex`). Its `x`, `(vx[j] − vx[i])(testy − vy[i])/(vy[j] − vy[i]) + vx[i]`,
//!   is the textbook's expression for the edge taken from `v[i]` (IEEE `+`
//!   and `×` commute: the same bits), with the same bound
//!   (`pnpoly_certified`: off the boundary only, where the two tie rules
//!   agree).
//!
//! # Error bound of the textbook forms
//!
//! The textbook form computes `x = a.x + (p.y - a.y)(b.x - a.x)/(b.y - a.y)`
//! with five roundings: `x` is within about `4u (|a.x| + |b.x - a.x|)`
//! (`u = 2^-24` in f32, `2^-53` in f64) of the exact intersection, so a
//! miscount needs `p` within that distance of an edge. The `y` comparisons
//! are exact.
//!
//! ```
//! use rayproof::geom::Polygon2;
//! use rayproof::query::{crossing, PointInput};
//! use glam::Vec2;
//! let square = Polygon2::new(vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)]).unwrap();
//! let input = PointInput::new(Vec2::new(0.5, 0.5), square).unwrap();
//! assert_eq!(crossing::robust(&input).crossings, Some(1));
//! assert_eq!(crossing::textbook(&input).crossings, 1);
//! ```

use super::{
    Answer, Conventions, ExactVerdict, Form, Location, PointInput, PointInputOf, Test, Tie,
};
use crate::arith::Precision;
use crate::arith::Real;
use crate::arith::Vec2Like;
use crate::arith::real::v2_from_f32;
use crate::bound::{Range, gamma_of};
#[cfg(feature = "rug")]
use crate::exact::{QVec2, RugNum, orient2, orient2_of};
use glam::Vec2;
#[cfg(feature = "rug")]
use rug::Rational;
#[cfg(feature = "rug")]
use std::cmp::Ordering;

#[cfg(feature = "rug")]
mod reference;
#[cfg(feature = "rug")]
pub(crate) use reference::{oracle_checks, perturbed_counts, reference_counts};
#[cfg(feature = "rug")]
pub use reference::{reference, reference_full};
mod robust;
pub(crate) use robust::count_with;
pub use robust::{orient_sign_exact, robust, robust_of};
mod forms;
pub(crate) use forms::{
    f32_certified_near, f32_counts, pnpoly_certified, pnpoly_count, textbook_f64_certified,
};
pub use forms::{pnpoly, textbook, textbook_certified, textbook_f64};

/// Crossings counted by the tie rules, and the signed sum of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Edges counted.
    pub crossings: u64,
    /// Upward counted edges minus downward ones: the winding number
    /// (counter-clockwise positive).
    pub winding: i64,
}

/// An exact 2D answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExactCounts {
    /// The counts under the tie rules.
    pub counts: Counts,
    /// Whether `p` lies exactly on an edge or vertex.
    pub on_boundary: bool,
    /// Whether `p` is exactly a vertex.
    pub at_vertex: bool,
}

/// The true location of the point: `boundary`, or `inside`/`outside` by
/// the given fill rule (applied to the unperturbed point, where it is
/// unambiguous).
pub fn location(e: &ExactCounts, inside: bool) -> Location {
    if e.on_boundary {
        Location::Boundary
    } else if inside {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// Decides a [`PointInput`] by crossing parity.
pub struct Crossing;

/// A form's answer from its crossing count: inside iff odd.
fn parity(c: Counts) -> Answer {
    Answer {
        t_exit: None,
        prim: None,
        hit: c.crossings % 2 == 1,
        t: None,
        winding: None,
        crossings: Some(c.crossings),
    }
}

/// The verdict of crossing counts (`winding`: by the nonzero rule,
/// reporting the winding number; else by parity, reporting the count).
pub fn verdict_from_counts(e: &ExactCounts, winding: bool) -> super::Robust {
    let hit = if winding {
        e.counts.winding != 0
    } else {
        e.counts.crossings % 2 == 1
    };
    super::Robust {
        hit,
        location: Some(location(e, hit)),
        winding: winding.then_some(e.counts.winding),
        crossings: (!winding).then_some(e.counts.crossings),
        ..super::Robust::default()
    }
}

impl Test for Crossing {
    type Input<F: Real> = PointInputOf<F>;
    const NAME: &'static str = "crossing";
    const PLANAR: bool = true;
    const CONVENTIONS: &'static [super::Convention] = super::PLANAR_CONVENTIONS;
    fn map<F: Real, G: Real>(
        i: &PointInputOf<F>,
        pos: &dyn Fn(F) -> G,
        _dir: &dyn Fn(F) -> G,
    ) -> Option<PointInputOf<G>> {
        i.map(pos)
    }
    fn probe<F: Real>(i: &PointInputOf<F>) -> super::Probe<F> {
        super::Probe::Point(i.point())
    }
    fn with_probe<F: Real>(i: &PointInputOf<F>, p: super::Probe<F>) -> Option<PointInputOf<F>> {
        i.with_probe(p)
    }
    fn exact<F: Real>(input: &PointInputOf<F>, c: &Conventions) -> ExactVerdict {
        ExactVerdict::from_robust(
            &verdict_from_counts(&robust_of(input, c.tie), false),
            None,
            None,
        )
    }
    fn robust(input: &PointInput, c: &Conventions) -> super::Robust {
        verdict_from_counts(&robust_of(input, c.tie), false)
    }
    fn robust64(input: &PointInput, c: &Conventions) -> super::RobustOf<f64> {
        super::without_t(&Self::robust(input, c))
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(input: &PointInputOf<F>, c: &Conventions) -> ExactVerdict {
        ExactVerdict::from_robust(
            &verdict_from_counts(&reference_full(input, c.tie), false),
            None,
            None,
        )
    }
    fn forms() -> &'static [Form<PointInput>] {
        const FORMS: &[Form<PointInput>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| parity(textbook(i)),
                textbook_certified,
            )
            .with_tie(Tie::LeftDown),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| parity(textbook_f64(i)),
                textbook_f64_certified,
            )
            .with_tie(Tie::LeftDown),
            Form::new(
                "pnpoly",
                Precision::F32,
                |i| {
                    let v = i.polygon().vertices();
                    let toggles = pnpoly_count(i.point(), v.len(), |k| v[k]);
                    parity(Counts {
                        crossings: toggles,
                        winding: 0,
                    })
                },
                pnpoly_certified,
            )
            .with_tie(Tie::RightUp),
        ];
        FORMS
    }
}

impl super::CaseFields for Crossing {
    const FIELDS: &'static [&'static str] = PointInput::FIELDS;
    fn read<F: Real>(
        fields: &crate::fields::Fields,
    ) -> Result<PointInputOf<F>, crate::fields::CaseError> {
        PointInputOf::read(fields)
    }
    fn write<F: Real>(i: &PointInputOf<F>, m: &mut serde_json::Map<String, serde_json::Value>) {
        i.write(m)
    }
}

impl super::Classes for Crossing {
    fn classes() -> &'static [crate::classes::Class<PointInput>] {
        classes::POLYGON
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = F64_BASES;
    const AROUND: &'static [(&'static str, &'static str)] = AROUND;
}

impl super::Oracles for Crossing {
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &PointInput, _: &ExactVerdict, simple: bool) -> Vec<String> {
        oracle_checks(i, simple)
    }
    #[cfg(feature = "rug")]
    fn margin(i: &PointInput) -> f64 {
        margin::point_margin(i)
    }
    const BOUNDARY: &'static [super::Location] = &[super::Location::Boundary];
}

impl super::FuzzInput for Crossing {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(
        u: &mut arbitrary::Unstructured<'_>,
    ) -> arbitrary::Result<Option<(PointInput, bool)>> {
        use arbitrary::Arbitrary;
        Ok(fuzz::point_input(fuzz::PointFuzz::arbitrary(u)?))
    }
}

/// The f64-only classes of the 2D tests and the f32 classes they start from.
pub(crate) const F64_BASES: &[(&str, &str)] = &[
    ("near_boundary_f64", "on_vertex"),
    ("far_offset_f64", "on_edge"),
    ("huge_tiny_f64", "random"),
];

/// What the maps of the 2D tests are drawn around.
pub(crate) const AROUND: &[(&str, &str)] = &[("edge", "on_edge"), ("vertex", "on_vertex")];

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
    use crate::geom::Polygon2;

    fn input(p: [f32; 2], v: &[[f32; 2]]) -> PointInput {
        let polygon = Polygon2::new(v.iter().map(|&q| Vec2::from(q)).collect()).unwrap();
        PointInput::new(Vec2::from(p), polygon).unwrap()
    }

    fn exact_under(i: &PointInput, tie: Tie) -> bool {
        let c = Conventions {
            tie,
            ..Conventions::default()
        };
        <Crossing as Test>::exact(i, &c).hit
    }

    const SQUARE: [[f32; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    #[test]
    fn pnpoly_decides_the_lecture_examples() {
        assert!(pnpoly(&input([0.5, 0.5], &SQUARE)));
        assert!(!pnpoly(&input([1.5, 0.5], &SQUARE)));
        // The star pentagon's centre: two crossings, outside by parity.
        let star = [
            [0.0, 10.0],
            [-6.0, -8.0],
            [10.0, 3.0],
            [-10.0, 3.0],
            [6.0, -8.0],
        ];
        let centre = input([0.0, 0.0], &star);
        assert!(!pnpoly(&centre));
        let v = centre.polygon().vertices();
        assert_eq!(pnpoly_count(centre.point(), v.len(), |k| v[k]), 2);
        assert!(pnpoly(&input([0.0, 8.0], &star)), "a tip of the star");
        // A vertex on the ray whose edges go down and up: counted once.
        assert!(pnpoly(&input(
            [0.0, 0.0],
            &[[-1.0, -1.0], [2.0, 0.0], [-1.0, 1.0]]
        )));
        // Spikes touching the ray from above and from below: parity kept.
        assert!(!pnpoly(&input(
            [0.0, 0.0],
            &[[2.0, 0.0], [3.0, 1.0], [1.0, 1.0]]
        )));
        assert!(!pnpoly(&input(
            [0.0, 0.0],
            &[[2.0, 0.0], [1.0, -1.0], [3.0, -1.0]]
        )));
        assert!(pnpoly_certified(&input([0.5, 0.5], &SQUARE)));
        assert!(pnpoly_certified(&centre));
    }

    #[test]
    fn pnpoly_decides_the_boundary_as_the_point_nudged_right_and_up() {
        // The unit square's left and bottom edges and its (0, 0) corner are
        // inside, the right and top edges and the other corners outside:
        // the half-open [0, 1) × [0, 1). The default rule decides the
        // mirror, (0, 1] × (0, 1]; the corners (1, 0) and (0, 1) are
        // outside by both.
        for (p, inside, by_default) in [
            ([0.0, 0.5], true, false),
            ([1.0, 0.5], false, true),
            ([0.5, 0.0], true, false),
            ([0.5, 1.0], false, true),
            ([0.0, 0.0], true, false),
            ([1.0, 1.0], false, true),
            ([1.0, 0.0], false, false),
            ([0.0, 1.0], false, false),
        ] {
            let i = input(p, &SQUARE);
            assert_eq!(pnpoly(&i), inside, "{p:?}");
            assert_eq!(exact_under(&i, Tie::RightUp), inside, "{p:?}");
            assert_eq!(exact_under(&i, Tie::LeftDown), by_default, "{p:?}");
            assert!(!pnpoly_certified(&i), "{p:?} is on the boundary");
        }
    }

    #[test]
    fn pnpoly_agrees_with_the_exact_right_up_rule_where_its_arithmetic_is_exact() {
        // Polygons on a small grid with slopes that divide exactly, every
        // point of a finer grid (boundary points included): the
        // intersection x is computed exactly, so PNPOLY is the exact
        // right/up rule.
        let polygons: [&[[f32; 2]]; 4] = [
            &[[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 4.0], [0.0, 2.0]],
            &[[0.0, 0.0], [4.0, 4.0], [0.0, 4.0], [4.0, 0.0]],
            &[
                [-2.0, -2.0],
                [2.0, -2.0],
                [2.0, 0.0],
                [0.0, 0.0],
                [0.0, 2.0],
                [-2.0, 2.0],
            ],
            &[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 0.0], [0.0, 2.0]],
        ];
        let (mut boundary, mut differs_from_default) = (0, 0);
        for v in polygons {
            for xi in -6..=10 {
                for yi in -6..=10 {
                    let p = [xi as f32 * 0.5, yi as f32 * 0.5];
                    let i = input(p, v);
                    let right_up = exact_under(&i, Tie::RightUp);
                    assert_eq!(pnpoly(&i), right_up, "{p:?} in {v:?}");
                    if <Crossing as Test>::robust(&i, &Conventions::default()).location
                        == Some(Location::Boundary)
                    {
                        boundary += 1;
                        differs_from_default +=
                            usize::from(right_up != exact_under(&i, Tie::LeftDown));
                    }
                }
            }
        }
        assert!(
            boundary > 50 && differs_from_default > 20,
            "{boundary} {differs_from_default}"
        );
    }
}
