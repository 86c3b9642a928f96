//! Ray versus triangle by barycentric coordinates and Cramer's rule.
//!
//! # What it decides
//!
//! Solve `R + tD = a + β(b − a) + γ(c − a)`, i.e. the 3×3 system
//! `[a−b | a−c | D] (β, γ, t)ᵀ = a − R`, by Cramer's rule (slides 44–46):
//! `β = |a−R, a−c, D| / |A|`, `γ = |a−b, a−R, D| / |A|`,
//! `t = |a−b, a−c, a−R| / |A|`. The triangle is **closed**: the ray hits
//! iff `|A| ≠ 0`, `β ≥ 0`, `γ ≥ 0`, `β + γ ≤ 1` and `tmin ≤ t ≤ tmax`.
//! `|A| = 0` is a miss, located `degenerate` when the triangle has zero area
//! and `parallel` otherwise (the ray is parallel to the plane, or lies in
//! it: a ray coplanar with a triangle never hits it).
//!
//! `exact.location` of a hit counts the barycentric coordinates
//! `β, γ, α = 1 − β − γ` that are exactly zero: none `interior`, one `edge`,
//! two `vertex`.
//!
//! # The forms
//!
//! * `textbook` ([`textbook`]): Cramer's rule in f32, as the slides write it.
//! * `textbook_f64` ([`textbook_f64`]): the same formula (written once,
//!   `textbook_of`, over [`Real`]) computed in f64 on the f32 inputs
//!   converted exactly, as most CPU renderers compute. Its bound is the one
//!   below with `u = 2^-53` (`textbook_f64_certified`): about `2^29`
//!   times narrower, so it errs only for rays within about `2^-50`
//!   (relative) of an edge, and never on f32 inputs through the subnormal
//!   or overflow ranges (a degree-3 product of f32 values always lies in
//!   the normal f64 range). Rays exactly through an edge or vertex still
//!   depend on the rounding of the determinants: its answer there is not
//!   certified.
//! * `moller_trumbore` ([`moller_trumbore`]): T. Möller and B. Trumbore,
//!   "Fast, minimum storage ray/triangle intersection", *Journal of
//!   Graphics Tools* 2(1), 1997, the two-sided code of the paper in f32:
//!   the same system with edges from `v0` (`edge1 = v1 − v0`,
//!   `edge2 = v2 − v0`, `pvec = D × edge2`, `det = edge1 · pvec`,
//!   `u = (tvec · pvec) · (1/det)`, `qvec = tvec × edge1`,
//!   `v = (D · qvec) · (1/det)`, `t = (edge2 · qvec) · (1/det)`), misses
//!   `u < 0 || u > 1`, `v < 0 || u + v > 1`, and a hit returned only for
//!   `t` in `[tmin, tmax]`. Its `EPSILON = 0.000001` test
//!   (`det > −EPSILON && det < EPSILON` → miss) is an *absolute* threshold
//!   on `det = D · (edge2 × edge1)`, which scales with `|D|` times twice
//!   the area seen along `D`: a triangle with edges of about `1e-3` seen
//!   along a unit direction, or any triangle seen at a grazing angle, is
//!   missed whatever the ray. That is a different statement from the
//!   closed triangle, not an error bound. Bound ([`moller_trumbore_certified`]):
//!   `det` and the three numerators are triple products of differences,
//!   enclosed as the textbook determinants are; each quotient takes two
//!   more roundings (the reciprocal, the product), `u + v` one more. It is
//!   not watertight: the edge tests of two triangles sharing an edge are
//!   different roundings of different expressions (the campaign finds
//!   holes in `mesh_edge` and `mesh_fan`).
//! * `watertight` ([`watertight`]): S. Woop, C. Benthin and I. Wald,
//!   "Watertight Ray/Triangle Intersection", *Journal of Computer Graphics
//!   Techniques* 2(1), 2013, two-sided, in f32 with the paper's f64
//!   fallback. The vertices are taken relative to `R` and sheared so that
//!   the ray becomes the `+z` axis ([`Shear`]: `kz` the dominant axis of
//!   `|D|`, `kx`, `ky` the next two, swapped when `D[kz] < 0`;
//!   `Sx = D[kx]/D[kz]`, `Sy = D[ky]/D[kz]`, `Sz = 1/D[kz]`;
//!   `Ax = A[kx] − Sx·A[kz]`, `Ay = A[ky] − Sy·A[kz]`, …); the scaled
//!   barycentrics are the 2D edge functions `U = Cx·By − Cy·Bx`,
//!   `V = Ax·Cy − Ay·Cx`, `W = Bx·Ay − By·Ax`, recomputed in f64 (whose
//!   products of two f32 are exact) when any is exactly 0; mixed signs
//!   miss, `det = U + V + W = 0` misses, `T = U·Az + V·Bz + W·Cz` with
//!   `Az = Sz·A[kz]` is compared, with `det`'s sign flipped into both
//!   (the paper's `xorf` trick), against `|det|·tmin` and `|det|·tmax`, and
//!   `t = T / det` (the paper multiplies by `1/det`: one more rounding).
//!
//!   *Watertight where the ray crosses a closed mesh.* A sheared vertex
//!   depends only on the vertex and the ray, not on the triangle, so two
//!   triangles sharing an edge compute its edge function from the same two
//!   f32 points, with exactly opposite signs (`fl(p·q − r·s)` is
//!   `−fl(r·s − p·q)`), and exactly when it is 0 (the fallback). Their
//!   edge decisions are therefore exact and complementary for the ray's
//!   rounded, sheared copy of the mesh: a ray crossing the surface through
//!   a shared edge or vertex hits at least one of the triangles. The
//!   campaign finds no hole in `mesh_fan` and none among the `mesh_edge`
//!   pairs facing the ray the same way.
//!
//!   *Where it still differs from the closed exact triangle.* (1) The
//!   sheared vertices are rounded: a ray exactly through a shared edge
//!   usually hits one triangle, not both (the `1 hit` column of the
//!   watertightness table); both only when the rounded origin lies on the
//!   rounded edge. (2) Single-edge rays: an edge or vertex that no other
//!   triangle completes (a border, or a silhouette, where both faces lie
//!   on one side of the edge as the ray sees them) is decided either way
//!   for a ray exactly through it, and a few ulps (of the sheared
//!   coordinates) from it; at a silhouette edge the ray may miss both
//!   faces (57 of the 141 silhouette pairs in the campaign's `mesh_edge`).
//!   (3) Grazes and interval ends: `det` and `T` are rounded, so a ray
//!   nearly in the plane, or a hit within a few ulps of `tmin` or `tmax`,
//!   may be decided either way, and `t` may lie an ulp outside the interval
//!   the `T` test accepted. (4) There is no epsilon: a tiny or grazing
//!   triangle is hit. (5) Overflow and underflow: with sheared coordinates
//!   beyond about `1e19` a product overflows, NaN passes every test, and
//!   the form reports a hit at `t = NaN`, as the paper's code does; below
//!   about `1e-19` the products underflow, and the fallback's exact f64
//!   values round to 0 or a subnormal when cast back to f32, so the signs
//!   are lost (the campaign's `huge_tiny` disagreements, 59%). Bound
//!   ([`watertight_certified`]): interval arithmetic through every step
//!   of the computation (see its doc).
//!
//! # Error bound of the textbook forms
//!
//! Each determinant is a triple product of differences of inputs: with `M`
//! the largest magnitude of the difference vectors, every f32 determinant is
//! within about `8 · 2^-24 · M³` of its exact value (three roundings in the
//! differences, two in each product, two in the sums). A sign error in
//! `β`, `γ` or `α` therefore needs the exact value within that absolute
//! bound of zero, i.e. the ray passes within about `8 · 2^-24 · M³ / |A|`
//! (in barycentric units) of an edge. The harness records every
//! disagreement with its exact barycentric margin.
//!
//! ```
//! use rayproof::geom::{Interval, Ray, Triangle};
//! use rayproof::query::{barycentric, TriangleInput, Location};
//! use glam::Vec3;
//! let input = TriangleInput {
//!     ray: Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z).unwrap(),
//!     interval: Interval::default(),
//!     triangle: Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap(),
//! };
//! // The robust form: the exact decision, t correctly rounded.
//! let hit = barycentric::robust(&input);
//! assert!(hit.hit);
//! assert_eq!(hit.t, Some(1.0));
//! assert_eq!(hit.location, Some(Location::Interior));
//! assert_eq!(barycentric::textbook(&input), Some(1.0));
//! ```

use super::{Answer, Conventions, Cull, ExactVerdict, Form, Test, TriangleInput, TriangleInputOf};
use crate::arith::Precision;
use crate::arith::Real;

mod forms;

pub use super::triangle::Solve;
#[cfg(feature = "rug")]
pub(crate) use super::triangle::reference::reference_of;
#[cfg(feature = "rug")]
pub use super::triangle::reference::{
    ExactHit, exact_verdict, location, reference, reference_solve,
};
pub use forms::{
    MT_EPSILON, Shear, moller_trumbore, moller_trumbore_certified, textbook, textbook_certified,
    textbook_f64, watertight, watertight_certified,
};
pub(crate) use forms::{det3_range, textbook_f64_certified};

/// The robust form (see [`super::triangle`]): the exact verdict of the
/// closed triangle at near-f32 speed, `t` the f32 nearest to the exact
/// `t`, and which face the ray meets.
///
/// ```
/// use rayproof::geom::{Interval, Ray, Triangle};
/// use rayproof::query::{barycentric, Location, TriangleInput};
/// use glam::Vec3;
/// let input = TriangleInput {
///     ray: Ray::new(Vec3::new(0.5, 0.5, -1.0), Vec3::Z).unwrap(), // the hypotenuse's midpoint
///     interval: Interval::default(),
///     triangle: Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap(),
/// };
/// let v = barycentric::robust(&input);
/// assert!(v.hit);
/// assert_eq!((v.t, v.location, v.front_face), (Some(1.0), Some(Location::Edge), Some(false)));
/// ```
#[inline]
pub fn robust(input: &TriangleInput) -> crate::query::Robust {
    super::triangle::robust_f32(input, Cull::None)
}

/// Decides a [`TriangleInput`] by Cramer's rule.
pub struct Barycentric;

impl Test for Barycentric {
    const NAME: &'static str = "barycentric";
    super::triangle::triangle_test_items!(core);
    fn forms() -> &'static [Form<TriangleInput>] {
        const FORMS: &[Form<TriangleInput>] = &[
            Form::new(
                "textbook",
                Precision::F32,
                |i| Answer::hit_at(textbook(i)),
                textbook_certified,
            )
            .with_front_face(super::triangle::front_face),
            Form::new(
                "textbook_f64",
                Precision::F64,
                |i| Answer::hit_at(textbook_f64(i)),
                textbook_f64_certified,
            )
            .with_front_face(super::triangle::front_face_f64),
            Form::new(
                "moller_trumbore",
                Precision::F32,
                |i| Answer::hit_at(moller_trumbore(i)),
                moller_trumbore_certified,
            )
            .with_front_face(super::triangle::front_face),
            Form::new(
                "watertight",
                Precision::F32,
                |i| Answer::hit_at(watertight(i)),
                watertight_certified,
            )
            .with_front_face(super::triangle::front_face),
        ];
        FORMS
    }
}

super::triangle::triangle_test_items!(capabilities Barycentric);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Interval, Ray, Triangle};
    use forms::textbook_of;
    use glam::Vec3;

    pub(crate) fn input(o: [f32; 3], d: [f32; 3], tri: [[f32; 3]; 3]) -> TriangleInput {
        let [a, b, c] = tri.map(Vec3::from);
        TriangleInput {
            ray: Ray::new(Vec3::from(o), Vec3::from(d)).unwrap(),
            interval: Interval::default(),
            triangle: Triangle::new(a, b, c).unwrap(),
        }
    }

    #[test]
    fn the_f64_form_is_certified_a_hair_outside_an_edge_where_f32_errs() {
        // corpus/barycentric/campaign.jsonl:4
        let i = input(
            [12.0, 6.0, -5.0],
            [-6.0, 1.9999999, 9.0],
            [[4.0, 3.0, 2.0], [5.0, -3.0, 1.0], [6.0, 8.0, 4.0]],
        );
        assert!(!robust(&i).hit);
        assert!(textbook(&i).is_some() && !textbook_certified(&i));
        assert_eq!(textbook_f64(&i), None);
        assert!(textbook_f64_certified(&i));
    }

    #[test]
    fn the_f64_form_is_the_f32_formula_in_f64() {
        let i = input(
            [0.2, 0.3, -1.0],
            [0.1, 0.0, 1.0],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        );
        assert_eq!(textbook_f64(&i), textbook_of(&i.to_precision::<f64>()));
        assert_eq!(textbook(&i).map(f64::from), Some(1.0));
        assert_eq!(textbook_f64(&i), Some(1.0));
        assert!(textbook_certified(&i) && textbook_f64_certified(&i));
    }

    type F32Form = fn(&TriangleInput) -> Option<f32>;

    const UNIT_TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn moller_trumbore_and_watertight_decide_the_lecture_examples() {
        let forms: [(&str, F32Form); 2] = [("mt", moller_trumbore), ("wt", watertight)];
        for (name, form) in forms {
            // The spec example: interior, t = 1, certified.
            let i = input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
            assert_eq!(form(&i), Some(1.0), "{name}");
            // Through each vertex (small integers: exact arithmetic).
            for v in UNIT_TRI {
                let i = input([v[0], v[1], -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
                assert_eq!(form(&i), Some(1.0), "{name} {v:?}");
            }
            // Through the hypotenuse's midpoint, on the axis.
            let i = input([0.5, 0.5, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
            assert_eq!(form(&i), Some(1.0), "{name}");
            // Just outside an edge, parallel, in the plane, degenerate.
            for i in [
                input([0.5, -0.25, -1.0], [0.0, 0.0, 1.0], UNIT_TRI),
                input([0.25, 0.25, -1.0], [1.0, 2.0, 0.0], UNIT_TRI),
                input([-1.0, 0.25, 0.0], [1.0, 0.0, 0.0], UNIT_TRI),
                input(
                    [0.5, 0.5, -1.0],
                    [0.0, 0.0, 1.0],
                    [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]],
                ),
            ] {
                assert_eq!(form(&i), None, "{name} {i:?}");
            }
            // The interval is closed, and a hit outside it misses.
            let mut i = input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
            i.interval = Interval::new(1.0, 1.0).unwrap();
            assert_eq!(form(&i), Some(1.0), "{name}");
            i.interval = Interval::new(0.0, 0.5).unwrap();
            assert_eq!(form(&i), None, "{name}");
            i.interval = Interval::new(1.5, 9.0).unwrap();
            assert_eq!(form(&i), None, "{name}");
        }
        let i = input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
        assert!(moller_trumbore_certified(&i) && watertight_certified(&i));
    }

    #[test]
    fn moller_trumbore_misses_a_tiny_triangle_its_epsilon_rejects() {
        // Edges of 2^-13 (about 1.2e-4) seen along a unit direction:
        // det = -2^-26, inside (-EPSILON, EPSILON). The closed triangle is
        // hit in its interior, and every value here is exact.
        let e = 2f32.powi(-13);
        let tiny = [[0.0, 0.0, 0.0], [e, 0.0, 0.0], [0.0, e, 0.0]];
        let i = input([e / 4.0, e / 4.0, -1.0], [0.0, 0.0, 1.0], tiny);
        assert!(robust(&i).hit);
        assert_eq!(textbook(&i), Some(1.0));
        assert_eq!(watertight(&i), Some(1.0));
        assert_eq!(moller_trumbore(&i), None);
        assert!(
            !moller_trumbore_certified(&i),
            "a wrong miss is never certified"
        );
        // The same triangle, the direction 1024 times longer: det = -2^-16.
        let i = input([e / 4.0, e / 4.0, -1024.0], [0.0, 0.0, 1024.0], tiny);
        assert_eq!(moller_trumbore(&i), Some(1.0));
        assert!(moller_trumbore_certified(&i));
        // A tiny determinant where the exact test certainly misses too.
        let i = input([1.0, 1.0, -1.0], [0.0, 0.0, 1.0], tiny);
        assert_eq!(moller_trumbore(&i), None);
        assert!(moller_trumbore_certified(&i));
    }

    /// A small LCG for deterministic test geometry.
    struct Lcg(u64);

    impl Lcg {
        fn unit(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        /// A point on the 2^-12 grid in [-4, 4]³.
        fn grid3(&mut self) -> Vec3 {
            Vec3::new(self.unit(), self.unit(), self.unit())
                .map(|x| ((x * 8.0 - 4.0) * 4096.0).round() / 4096.0)
        }
        fn vec3(&mut self, spread: f32) -> Vec3 {
            Vec3::new(self.unit(), self.unit(), self.unit()).map(|x| (x * 2.0 - 1.0) * spread)
        }
    }

    fn with(o: Vec3, d: Vec3, t: [Vec3; 3]) -> TriangleInput {
        input(o.to_array(), d.to_array(), t.map(|v| v.to_array()))
    }

    #[test]
    fn watertight_hits_a_shared_edge_from_at_least_one_of_its_triangles() {
        // Two triangles (a, b, c) and (b, a, d) sharing the edge ab, and a
        // ray from a grid point exactly through a grid point of ab: the
        // closed triangles both contain the hit; c and d round. Where the
        // ray crosses the surface (both faces turned the same way to it),
        // watertight never misses both; the textbook form does.
        let mut rng = Lcg(12);
        let (mut holes_wt, mut holes_textbook, mut cases) = (0, 0, 0);
        let (mut folds, mut fold_misses) = (0, 0);
        while cases < 400 {
            let (a, b) = (rng.grid3(), rng.grid3());
            let side = (b - a).cross(rng.vec3(1.0));
            if side.length_squared() < 1e-2 {
                continue;
            }
            let mid = (a + b) * 0.5;
            let (c, d) = (mid + side + rng.vec3(0.3), mid - side + rng.vec3(0.3));
            let aim = a + (b - a) * 0.25;
            let o = rng.grid3() * 3.0;
            let pair = [with(o, aim - o, [a, b, c]), with(o, aim - o, [b, a, d])];
            if pair.iter().any(|i| !robust(i).hit) {
                continue; // parallel to a plane, or the edge behind the origin
            }
            cases += 1;
            let hole = |f: F32Form| pair.iter().all(|i| f(i).is_none());
            if robust(&pair[0]).front_face != robust(&pair[1]).front_face {
                // A silhouette: both faces on one side of the edge as the
                // ray sees them, so a ray through the edge grazes the
                // surface; watertight may miss both, as a single edge.
                folds += 1;
                fold_misses += usize::from(hole(watertight));
                continue;
            }
            holes_wt += usize::from(hole(watertight));
            holes_textbook += usize::from(hole(textbook));
        }
        assert_eq!(holes_wt, 0);
        assert!(holes_textbook > 0, "the construction must be able to crack");
        assert!(folds > 0 && fold_misses > 0, "{folds} {fold_misses}");
    }

    #[test]
    fn watertight_hits_a_shared_vertex_of_a_closed_fan() {
        let mut rng = Lcg(34);
        for _ in 0..200 {
            let v = rng.grid3();
            let k = 3 + (rng.unit() * 5.0) as usize;
            let ring: Vec<Vec3> = (0..k)
                .map(|i| {
                    let ang = std::f32::consts::TAU * (i as f32 + 0.3 * rng.unit()) / k as f32;
                    v + Vec3::new(ang.cos(), ang.sin(), 0.3 * rng.unit()) * (0.5 + rng.unit())
                })
                .collect();
            let o = v + Vec3::new(1.0, -2.0, 5.0);
            let hits = (0..k)
                .filter(|&i| watertight(&with(o, v - o, [v, ring[i], ring[(i + 1) % k]])).is_some())
                .count();
            assert!(hits > 0, "a hole at the fan's centre {v:?}");
        }
    }
}
