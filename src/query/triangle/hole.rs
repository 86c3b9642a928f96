//! A hole's crack-or-graze decision: whether the closed triangles the
//! exact rule hits at the closest point cover a neighbourhood of it as
//! seen along the ray (every ray near it meets them there: a `crack`), or
//! leave some ray arbitrarily close to pass beside them (a `graze`).
//!
//! # The cover, seen along the ray
//!
//! Seen along `D` (projected along it onto a plane), the ray's line is one
//! point and each triangle it meets a triangle that holds that point. Near
//! the point a triangle covers one angular sector around it: the cone of
//! its corner when the point is a vertex, a closed half-plane when it is
//! on an edge, everything when it is inside. Near enough, the union of the
//! closed triangles is the union of their sectors, so they cover a
//! neighbourhood iff the sectors cover the full turn. A triangle whose
//! plane holds `D` (parallel, or of zero area) is no triangle seen along
//! the ray: the exact rule does not hit it, and it covers nothing.
//!
//! # Exactly
//!
//! Every coordinate is a dyadic, so over a common power of two (a first
//! pass finds it) they are integers. Dropping an axis `k` with `D_k ≠ 0`,
//! `p(u) = (u_i D_k − u_k D_i, u_j D_k − u_k D_j)` (`i, j, k` cyclic) maps
//! `u` to integers with `p(D) = 0` and `cross(p(u), p(w)) = D_k · D·(u×w)`:
//! the orientation seen along `D` up to the sign of `D_k`, which a swap of
//! the two coordinates fixes. So the directions from the hit point `H` to
//! the vertices are `p(V − R)` (`H − R` is along `D`: no `t` in them), and
//! every decision is the sign of an integer 2×2 cross product: which
//! vertex or edge the point is on (a zero direction, a zero edge
//! function), the corner's sector, and the angular order of the sectors'
//! ends, which a sweep once round the turn compares (the sectors sorted by
//! where they start, a gap found where one starts past the reach of those
//! before it).
//!
//! The closest point is the least `t = (A − R)·n / D·n` (`n = (B − A) ×
//! (C − A)`) over the triangles given, compared by cross-multiplying:
//! triangles hit farther on (a group's members need not meet the ray at
//! one point) are not part of the cover.
//!
//! Memory: the sectors at the closest point so far (each two integer
//! directions), never the other triangles; time linear in the triangles
//! and `k log k` in the `k` that meet the closest point.

use super::{HoleKind, RayCoords, TriangleCoords};
use num_bigint::{BigInt, Sign};
use std::cmp::Ordering;

type V3 = [BigInt; 3];
/// A direction in the plane seen along `D`.
type P = [BigInt; 2];

fn cross(u: &P, w: &P) -> BigInt {
    &u[0] * &w[1] - &u[1] * &w[0]
}

fn is_zero(u: &P) -> bool {
    u.iter().all(|x| x.sign() == Sign::NoSign)
}

fn sub(u: &V3, w: &V3) -> V3 {
    std::array::from_fn(|k| &u[k] - &w[k])
}

fn dot(u: &V3, w: &V3) -> BigInt {
    &u[0] * &w[0] + &u[1] * &w[1] + &u[2] * &w[2]
}

fn cross3(u: &V3, w: &V3) -> V3 {
    [
        &u[1] * &w[2] - &u[2] * &w[1],
        &u[2] * &w[0] - &u[0] * &w[2],
        &u[0] * &w[1] - &u[1] * &w[0],
    ]
}

/// The projection along `D` (see the module doc): the axis dropped, and
/// whether the two kept ones swap to make `cross` the orientation seen
/// along `D`.
struct View {
    d: V3,
    k: usize,
    swap: bool,
}

impl View {
    /// `None` for `D = 0`, which is no ray.
    fn new(d: V3) -> Option<View> {
        let k = (0..3).find(|&k| d[k].sign() != Sign::NoSign)?;
        let swap = d[k].sign() == Sign::Minus;
        Some(View { d, k, swap })
    }

    fn project(&self, u: &V3) -> P {
        let (i, j, k) = ((self.k + 1) % 3, (self.k + 2) % 3, self.k);
        let a = &u[i] * &self.d[k] - &u[k] * &self.d[i];
        let b = &u[j] * &self.d[k] - &u[k] * &self.d[j];
        if self.swap { [b, a] } else { [a, b] }
    }
}

/// What one triangle covers around the point, seen along `D`.
#[derive(Debug)]
enum Sector {
    /// The point is inside it: everything.
    Full,
    /// From `.0` counter-clockwise to `.1` (closed): less than a half-turn
    /// at a vertex, exactly one at an edge.
    Arc(P, P),
}

/// The sector triangle `tri` covers (vertices relative to `R`), with the
/// `t` of its hit as `(num, den)`, `den > 0`; `None` when the triangle,
/// seen along `D`, is not a triangle or does not hold the ray's point.
fn sector(view: &View, tri: &[V3; 3]) -> Option<(Sector, (BigInt, BigInt))> {
    let [a, b, c] = tri.each_ref().map(|v| view.project(v));
    let o = (cross(&a, &b) + cross(&b, &c) + cross(&c, &a)).sign();
    if o == Sign::NoSign {
        return None;
    }
    // Counter-clockwise seen along D.
    let (a, b, c) = if o == Sign::Plus {
        (a, b, c)
    } else {
        (a, c, b)
    };
    let edges = [
        cross(&a, &b).sign(),
        cross(&b, &c).sign(),
        cross(&c, &a).sign(),
    ];
    if edges.contains(&Sign::Minus) {
        return None;
    }
    let n = cross3(&sub(&tri[1], &tri[0]), &sub(&tri[2], &tri[0]));
    let (num, den) = (dot(&tri[0], &n), dot(&view.d, &n));
    let t = if den.sign() == Sign::Minus {
        (-num, -den)
    } else {
        (num, den)
    };
    let s = match (is_zero(&a), is_zero(&b), is_zero(&c), edges) {
        // At a vertex: the cone between the two edges leaving it.
        (true, _, _, _) => Sector::Arc(b, c),
        (_, true, _, _) => Sector::Arc(c, a),
        (_, _, true, _) => Sector::Arc(a, b),
        // On an edge: the half-plane on the third vertex's side.
        (_, _, _, [Sign::NoSign, _, _]) => Sector::Arc(b, a),
        (_, _, _, [_, Sign::NoSign, _]) => Sector::Arc(c, b),
        (_, _, _, [_, _, Sign::NoSign]) => Sector::Arc(a, c),
        _ => Sector::Full,
    };
    Some((s, t))
}

/// Which half-turn from `(1, 0)` counter-clockwise holds `u` (0: angles in
/// `[0, π)`, 1: in `[π, 2π)`).
fn half(u: &P) -> u8 {
    match (u[1].sign(), u[0].sign()) {
        (Sign::Plus, _) | (Sign::NoSign, Sign::Plus) => 0,
        _ => 1,
    }
}

/// The angular order from `(1, 0)` counter-clockwise (one direction's
/// multiples are equal).
fn angle_cmp(u: &P, w: &P) -> Ordering {
    half(u)
        .cmp(&half(w))
        .then_with(|| match cross(u, w).sign() {
            Sign::Plus => Ordering::Less,
            Sign::Minus => Ordering::Greater,
            Sign::NoSign => Ordering::Equal,
        })
}

/// A place on the turn unrolled: `turn` whole turns past the direction.
type At = (i8, P);

fn at_cmp(x: &At, y: &At) -> Ordering {
    x.0.cmp(&y.0).then_with(|| angle_cmp(&x.1, &y.1))
}

/// Whether closed arcs (each less than a full turn) cover the full turn.
///
/// Unrolled from `(1, 0)`, an arc is an interval from its start (in
/// `[0, 2π)`) to its end, a turn later where it wraps; a wrapping arc
/// also covers `[0, end − 2π]`, its copy a turn earlier. The turn is
/// covered iff those closed intervals cover `[0, 2π]`: sorted by start, a
/// gap is a start beyond the reach of every interval before it.
fn covers_turn(arcs: Vec<(P, P)>) -> bool {
    let zero = || BigInt::from(0);
    let reference = || [BigInt::from(1), zero()];
    let mut spans: Vec<(At, At)> = Vec::with_capacity(arcs.len() + arcs.len() / 2);
    for (s, e) in arcs {
        if angle_cmp(&e, &s) == Ordering::Greater {
            spans.push(((0, s), (0, e)));
        } else {
            spans.push(((-1, s.clone()), (0, e.clone())));
            spans.push(((0, s), (1, e)));
        }
    }
    spans.sort_by(|x, y| at_cmp(&x.0, &y.0));
    let target: At = (1, reference());
    let mut reach: At = (0, reference());
    for (start, end) in spans {
        if at_cmp(&reach, &target) != Ordering::Less {
            return true;
        }
        if at_cmp(&start, &reach) == Ordering::Greater {
            return false;
        }
        if at_cmp(&end, &reach) == Ordering::Greater {
            reach = end;
        }
    }
    at_cmp(&reach, &target) != Ordering::Less
}

/// The sectors at the closest point so far.
#[derive(Default)]
struct Cover {
    /// The closest `t` so far, `(num, den)` with `den > 0`.
    t: Option<(BigInt, BigInt)>,
    /// Some triangle there holds the point inside: all is covered.
    full: bool,
    arcs: Vec<(P, P)>,
}

impl Cover {
    fn add(&mut self, sector: Sector, t: (BigInt, BigInt)) {
        let order = match &self.t {
            None => Ordering::Less,
            Some((n, d)) => (&t.0 * d).cmp(&(n * &t.1)),
        };
        match order {
            Ordering::Greater => return,
            Ordering::Less => {
                *self = Cover {
                    t: Some(t),
                    ..Cover::default()
                }
            }
            Ordering::Equal => {}
        }
        match sector {
            Sector::Full => {
                self.full = true;
                self.arcs = Vec::new();
            }
            Sector::Arc(s, e) if !self.full => self.arcs.push((s, e)),
            Sector::Arc(..) => {}
        }
    }

    fn kind(self) -> HoleKind {
        if self.full || (!self.arcs.is_empty() && covers_turn(self.arcs)) {
            HoleKind::Crack
        } else {
            HoleKind::Graze
        }
    }
}

/// [`super::hole_kind`] for the triangles `touched()` yields, which it
/// calls twice (once for the common exponent, once to decide): memory for
/// the triangles that meet the closest point only (see the module doc).
pub(crate) fn hole_kind_streaming<I: Iterator<Item = TriangleCoords>>(
    ray: RayCoords,
    touched: impl Fn() -> I,
) -> HoleKind {
    let (o, d) = ray;
    let exponent = |x: f64| crate::arith::split(x).map(|p| p.1);
    let lo = o
        .iter()
        .chain(d.iter())
        .copied()
        .chain(touched().flat_map(|tri| tri.into_iter().flatten()))
        .filter_map(exponent)
        .min()
        .unwrap_or(0);
    let big3 = |v: [f64; 3]| -> V3 { v.map(|x| super::dyadic_int(x, lo)) };
    let ob = big3(o);
    let Some(view) = View::new(big3(d)) else {
        return HoleKind::Graze;
    };
    let mut cover = Cover::default();
    for tri in touched() {
        let rel = tri.map(|v| sub(&big3(v), &ob));
        if let Some((s, t)) = sector(&view, &rel) {
            cover.add(s, t);
        }
    }
    cover.kind()
}

#[cfg(test)]
mod tests {
    use super::super::hole_kind;
    use super::*;
    use crate::geom::{IntervalOf, RayOf};
    use crate::mesh::MeshOf;
    use crate::query::closest_hit::engine::SceneOf;
    use crate::query::{Conventions, Cull};
    use glam::DVec3;
    use proptest::prelude::*;

    /// The hole label of the ray against the mesh as `closest_hit` judges
    /// it: the triangles the exact rule hits at the closest point, under
    /// `cull`; `None` when the ray hits nothing.
    fn label(
        vertices: &[[f64; 3]],
        triangles: &[[u32; 3]],
        origin: [f64; 3],
        dir: [f64; 3],
        cull: Cull,
    ) -> Option<HoleKind> {
        let (scene, hit) = closest(vertices, triangles, origin, dir, cull);
        hit.hit
            .then(|| hole_kind((origin, dir), &scene.vertices_of(&hit.prims)))
    }

    fn closest(
        vertices: &[[f64; 3]],
        triangles: &[[u32; 3]],
        origin: [f64; 3],
        dir: [f64; 3],
        cull: Cull,
    ) -> (SceneOf<f64>, crate::query::closest_hit::engine::ClosestHit) {
        let mesh = MeshOf::<f64>::new(
            vertices.iter().map(|&v| DVec3::from(v)).collect(),
            triangles.to_vec(),
        )
        .unwrap();
        let scene = SceneOf::new(mesh);
        let ray = RayOf::<f64>::new(DVec3::from(origin), DVec3::from(dir)).unwrap();
        let c = Conventions {
            cull,
            ..Conventions::default()
        };
        let hit = scene.closest_hit(&ray, &IntervalOf::default(), &c);
        (scene, hit)
    }

    /// The unit cube `[0, 1]³`, outward faces counter-clockwise.
    fn cube() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let v = (0..8)
            .map(|k| [k & 1, (k >> 1) & 1, (k >> 2) & 1].map(f64::from))
            .collect();
        let quads = [
            [0, 2, 3, 1], // z = 0
            [4, 5, 7, 6], // z = 1
            [0, 1, 5, 4], // y = 0
            [2, 6, 7, 3], // y = 1
            [0, 4, 6, 2], // x = 0
            [1, 3, 7, 5], // x = 1
        ];
        let t = quads
            .iter()
            .flat_map(|q: &[u32; 4]| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        (v, t)
    }

    /// The closed L-shaped prism of issue 32: `[0, 2] × [0, 1] ∪ [0, 1] ×
    /// [0, 2]`, `z` in `[0, 1]`, its reflex vertical edge at `x = y = 1`.
    fn l_prism() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let base = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]];
        let v = [0.0, 1.0]
            .iter()
            .flat_map(|&z| base.map(|[x, y]| [f64::from(x), f64::from(y), z]))
            .collect();
        let t = vec![
            [6, 7, 8],
            [0, 2, 1],
            [6, 8, 9],
            [0, 3, 2],
            [6, 9, 10],
            [0, 4, 3],
            [6, 10, 11],
            [0, 5, 4],
            [0, 1, 7],
            [0, 7, 6],
            [1, 2, 8],
            [1, 8, 7],
            [2, 3, 9],
            [2, 9, 8],
            [3, 4, 10],
            [3, 10, 9],
            [4, 5, 11],
            [4, 11, 10],
            [5, 0, 6],
            [5, 6, 11],
        ];
        (v, t)
    }

    /// A square pyramid, apex `(0, 0, 1)` over the base corners `(±1, 0,
    /// 0)`, `(0, ±1, 0)`: its four sides, or the first `sides` of them.
    fn pyramid(sides: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let v = vec![
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ];
        let t = (0..sides as u32)
            .map(|k| [0, 1 + k, 1 + (k + 1) % 4])
            .collect();
        (v, t)
    }

    const DOWN: [f64; 3] = [0.0, 0.0, -1.0];

    #[test]
    fn a_ray_through_a_shared_edge_is_a_crack_and_through_one_of_its_triangles_rim_a_graze() {
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let both = [[0, 1, 2], [0, 2, 3]];
        let on_diagonal = [0.5, 0.5, 1.0];
        assert_eq!(
            label(&v, &both, on_diagonal, DOWN, Cull::None),
            Some(HoleKind::Crack)
        );
        assert_eq!(
            label(&v, &both[..1], on_diagonal, DOWN, Cull::None),
            Some(HoleKind::Graze)
        );
        // Folded along the diagonal, both halves still either side of it
        // seen along the ray: a crack; folded over onto one side: a graze.
        let up = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 1.0],
        ];
        assert_eq!(
            label(&up, &both, on_diagonal, DOWN, Cull::None),
            Some(HoleKind::Crack)
        );
        let over = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 1.0],
        ];
        assert_eq!(
            label(&over, &both, on_diagonal, DOWN, Cull::None),
            Some(HoleKind::Graze)
        );
    }

    #[test]
    fn a_closed_fan_around_a_vertex_is_a_crack_and_an_open_fan_with_a_gap_a_graze() {
        let apex_from_above = ([0.0, 0.0, 3.0], DOWN);
        let (v, t) = pyramid(4);
        let (o, d) = apex_from_above;
        assert_eq!(label(&v, &t, o, d, Cull::None), Some(HoleKind::Crack));
        // Three of the four sides: three quarters of the turn, covering
        // more than a half-plane, but the rays over the missing one pass.
        let (v, t) = pyramid(3);
        assert_eq!(label(&v, &t, o, d, Cull::None), Some(HoleKind::Graze));
        // The same for a flat fan of three quarters through its centre.
        let flat = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ];
        let three = [[0, 1, 2], [0, 2, 3], [0, 3, 4]];
        assert_eq!(
            label(&flat, &three, o, d, Cull::None),
            Some(HoleKind::Graze)
        );
        let four = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]];
        assert_eq!(label(&flat, &four, o, d, Cull::None), Some(HoleKind::Crack));
    }

    #[test]
    fn a_convex_silhouette_vertex_and_edge_are_grazes() {
        // The pyramid's apex seen from the side: all four sides are hit
        // there, all below it.
        let (v, t) = pyramid(4);
        let apex_side = label(&v, &t, [-3.0, 0.0, 1.0], [1.0, 0.0, 0.0], Cull::None);
        assert_eq!(apex_side, Some(HoleKind::Graze));
        // The cube's corner (1, 1, 1) passed level with its top face, and
        // its edge x = 1, z = 1 likewise: the top face is parallel to the
        // ray (not hit), the sides hit lie below the ray.
        let (v, t) = cube();
        let corner = label(&v, &t, [2.0, 2.0, 1.0], [-1.0, -1.0, 0.0], Cull::None);
        assert_eq!(corner, Some(HoleKind::Graze));
        let edge = label(&v, &t, [2.0, 0.5, 1.0], [-1.0, 0.0, 0.0], Cull::None);
        assert_eq!(edge, Some(HoleKind::Graze));
        // A ray a little lower enters the side: an interior hit.
        let below = label(&v, &t, [2.0, 0.5, 0.75], [-1.0, 0.0, 0.0], Cull::None);
        assert_eq!(below, Some(HoleKind::Crack));
    }

    #[test]
    fn a_cube_corner_entered_is_a_crack() {
        let (v, t) = cube();
        let entered = label(&v, &t, [2.0, 2.0, 2.0], [-1.0, -1.0, -1.0], Cull::None);
        assert_eq!(entered, Some(HoleKind::Crack));
        // Entered obliquely, still between its three faces seen along it.
        let oblique = label(&v, &t, [3.0, 2.0, 2.0], [-2.0, -1.0, -1.0], Cull::None);
        assert_eq!(oblique, Some(HoleKind::Crack));
        // Through the corner and out along a face's diagonal: a graze.
        let along = label(&v, &t, [2.0, 2.0, 1.0], [-1.0, -1.0, 0.0], Cull::None);
        assert_eq!(along, Some(HoleKind::Graze));
    }

    #[test]
    fn a_concave_silhouette_corner_is_a_graze() {
        // Straight down onto the L-prism's reflex vertex: the top face
        // covers three quarters around it, the notch walls are parallel
        // to the ray, and the rays over the notch miss the solid.
        let (v, t) = l_prism();
        let down = label(&v, &t, [1.0, 1.0, 2.0], DOWN, Cull::None);
        assert_eq!(down, Some(HoleKind::Graze));
    }

    #[test]
    fn a_reflex_vertex_only_touched_is_a_graze_and_entered_a_crack() {
        let (v, t) = l_prism();
        // Issue 32's ray: through (1, 1, 1) on its way into the notch.
        let touched = label(&v, &t, [0.5, 0.5, 2.0], [0.5, 0.5, -1.0], Cull::None);
        assert_eq!(touched, Some(HoleKind::Graze));
        // The mirror ray: through the same vertex into the solid; the
        // notch walls seen along it fill the quarter the top face leaves.
        let entered = label(&v, &t, [1.5, 1.5, 2.0], [-0.5, -0.5, -1.0], Cull::None);
        assert_eq!(entered, Some(HoleKind::Crack));
    }

    #[test]
    fn a_pinch_of_two_triangles_meeting_at_a_vertex_is_a_graze() {
        // A bow tie: the directions to the vertices span more than a
        // half-turn, but the two quarter cones leave two quarters open.
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, -1.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 1.0, 0.0],
            [-1.0, -1.0, 0.0],
        ];
        let t = [[0, 1, 2], [0, 3, 4]];
        assert_eq!(
            label(&v, &t, [0.0, 0.0, 1.0], DOWN, Cull::None),
            Some(HoleKind::Graze)
        );
        // Four such cones, the gaps filled: a crack.
        let t = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]];
        assert_eq!(
            label(&v, &t, [0.0, 0.0, 1.0], DOWN, Cull::None),
            Some(HoleKind::Crack)
        );
    }

    #[test]
    fn a_ray_along_a_crease_hits_nothing_and_leaves_no_hole() {
        // Two triangles meeting along the z axis at a right angle; the ray
        // runs along their common edge, in both their planes.
        let v = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 2.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let t = [[0, 1, 2], [0, 1, 3]];
        let (_, hit) = closest(&v, &t, [0.0, 0.0, -1.0], [0.0, 0.0, 1.0], Cull::None);
        assert!(!hit.hit, "{hit:?}");
        assert_eq!(
            label(&v, &t, [0.0, 0.0, -1.0], [0.0, 0.0, 1.0], Cull::None),
            None
        );
        // Such triangles given anyway cover nothing.
        let tris = t.map(|k| k.map(|i| v[i as usize]));
        assert_eq!(
            hole_kind(([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]), &tris),
            HoleKind::Graze
        );
    }

    #[test]
    fn under_cull_back_only_front_faces_cover() {
        // The square's two halves wound opposite ways: seen from above
        // the first faces the ray, the second turns its back.
        let v = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let t = [[0, 1, 2], [0, 3, 2]];
        let o = [0.5, 0.5, 1.0];
        assert_eq!(label(&v, &t, o, DOWN, Cull::None), Some(HoleKind::Crack));
        assert_eq!(label(&v, &t, o, DOWN, Cull::Back), Some(HoleKind::Graze));
        // Wound alike, both front faces: a crack under either.
        let t = [[0, 1, 2], [0, 2, 3]];
        assert_eq!(label(&v, &t, o, DOWN, Cull::Back), Some(HoleKind::Crack));
        // The cube's corner entered from outside: its three front faces.
        let (v, t) = cube();
        let entered = label(&v, &t, [2.0, 2.0, 2.0], [-1.0, -1.0, -1.0], Cull::Back);
        assert_eq!(entered, Some(HoleKind::Crack));
    }

    #[test]
    fn only_the_triangles_at_the_closest_point_cover_it() {
        let ray = ([0.5, 0.5, 1.0], DOWN);
        // A rim at z = 0 (a half-plane), and below it at z = -1 a
        // triangle the ray enters inside: the closest point is the rim's.
        let rim = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
        let below = [[-2.0, -2.0, -1.0], [4.0, -2.0, -1.0], [-2.0, 4.0, -1.0]];
        assert_eq!(hole_kind(ray, &[rim, below]), HoleKind::Graze);
        assert_eq!(hole_kind(ray, &[below, rim]), HoleKind::Graze);
        // Above it, the inside hit is the closest point.
        let above = below.map(|[x, y, _]| [x, y, 0.5]);
        assert_eq!(hole_kind(ray, &[rim, above]), HoleKind::Crack);
        assert_eq!(hole_kind(ray, &[above, rim]), HoleKind::Crack);
    }

    #[test]
    fn the_cover_is_decided_exactly_at_any_scale() {
        // A closed fan of tilted triangles of side 2^-540 around a vertex,
        // seen from 10^300 away: f64 products of its directions underflow.
        let s = 2f64.powi(-540);
        let w = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
        let v = |(x, y): (f64, f64)| [x * s, y * s, y * s];
        let fan: Vec<TriangleCoords> = (0..4)
            .map(|k| [[0.0, 0.0, 0.0], v(w[k]), v(w[(k + 1) % 4])])
            .collect();
        let ray = ([0.0, 0.0, 1e300], [0.0, 0.0, -1.0]);
        assert_eq!(hole_kind(ray, &fan), HoleKind::Crack);
        assert_eq!(hole_kind(ray, &fan[..3]), HoleKind::Graze);
    }

    fn grid() -> impl Strategy<Value = f64> {
        (-8i32..=8).prop_map(|m| f64::from(m) / 4.0)
    }

    fn offset() -> impl Strategy<Value = [f64; 3]> {
        [grid(), grid(), grid()]
    }

    fn add(u: [f64; 3], w: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|k| u[k] + w[k])
    }

    fn scale(u: [f64; 3], s: f64) -> [f64; 3] {
        u.map(|x| x * s)
    }

    fn cross_f(u: [f64; 3], w: [f64; 3]) -> [f64; 3] {
        [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ]
    }

    /// The triangles of one generated piece around `h` (shifted along
    /// the ray by `shift` of `d`): `h` a corner (0), on an edge (1),
    /// inside (2), the centre of an open (3) or closed (4) fan or of a
    /// ring round it, closed (5) or open (6), on the edge two triangles
    /// share (7), or no part of it (8, vertices anywhere); `flip` turns
    /// its winding.
    fn piece(
        kind: u8,
        w: &[[f64; 3]],
        h: [f64; 3],
        d: [f64; 3],
        shift: i8,
        flip: bool,
    ) -> Vec<TriangleCoords> {
        let hk = add(h, scale(d, f64::from(shift)));
        let at = |u: [f64; 3]| add(hk, u);
        let mut tris: Vec<TriangleCoords> = match kind {
            0 => vec![[hk, at(w[0]), at(w[1])]],
            1 => vec![[at(w[0]), at(scale(w[0], -1.0)), at(w[1])]],
            2 => vec![[at(w[0]), at(w[1]), at(scale(add(w[0], w[1]), -1.0))]],
            3 | 4 => {
                let m = w.len();
                let ends = if kind == 4 { m } else { m - 1 };
                (0..ends)
                    .map(|k| [hk, at(w[k]), at(w[(k + 1) % m])])
                    .collect()
            }
            5 | 6 => {
                // A ring through p, q, -p + r, -q: closed (a crack when
                // it winds round seen along d), or one short.
                let (p, q) = (w[0], w[1]);
                let ring = [p, q, add(scale(p, -1.0), w[2]), scale(q, -1.0)];
                let ends = if kind == 5 { 4 } else { 3 };
                (0..ends)
                    .map(|k| [hk, at(ring[k]), at(ring[(k + 1) % 4])])
                    .collect()
            }
            7 => {
                // Two triangles on one edge through h, either side or not.
                let u = w[0];
                vec![
                    [at(u), at(scale(u, -1.0)), at(w[1])],
                    [at(scale(u, -1.0)), at(u), at(w[2])],
                ]
            }
            _ => vec![[w[0], w[1], w[2]]],
        };
        if flip {
            for t in &mut tris {
                t.swap(1, 2);
            }
        }
        tris
    }

    /// The directions to nudge the ray's origin by, seen along `d` one
    /// each: every direction from the ray's point to a vertex of `tris`
    /// and its opposite (the ends of every sector are among them), the
    /// sum of every two (inside the arc between them when it is less
    /// than a half-turn), a normal `d × g` of each (inside the half-turns
    /// they bound), and the 26 neighbours of the origin.
    fn nudges(tris: &[TriangleCoords], o: [f64; 3], d: [f64; 3]) -> Vec<[f64; 3]> {
        let g: Vec<[f64; 3]> = tris
            .iter()
            .flatten()
            .map(|&v| add(v, scale(o, -1.0)))
            .flat_map(|g| [g, scale(g, -1.0)])
            .collect();
        let mut all: Vec<[f64; 3]> = Vec::new();
        for &a in &g {
            all.push(a);
            all.push(cross_f(d, a));
            all.extend(g.iter().map(|&b| add(a, b)));
        }
        for k in 0..27 {
            all.push([k % 3, (k / 3) % 3, k / 9].map(|x| f64::from(x) - 1.0));
        }
        // Seen along d (integers: every value is a multiple of 1/4), one
        // of each direction.
        let k = (0..3).find(|&k| d[k] != 0.0).expect("a ray");
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let mut seen = std::collections::HashSet::new();
        all.retain(|u| {
            let q = u.map(|x| (x * 4.0) as i64);
            let dk = d.map(|x| x as i64);
            let (a, b) = (q[i] * dk[k] - q[k] * dk[i], q[j] * dk[k] - q[k] * dk[j]);
            let g = num_integer::gcd(a, b);
            g != 0 && seen.insert((a / g, b / g))
        });
        all
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1000))]
        /// The label agrees with a brute-force reading of the rule: a
        /// crack iff every ray nudged off the exact one (by 2^-30 of each
        /// direction of [`nudges`], exactly in f64) still meets a triangle
        /// the exact ray hits at the closest point, exactly.
        #[test]
        fn a_crack_is_a_hole_every_nudged_ray_falls_through(
            h in [grid(), grid(), grid()],
            d in [-2i32..=2, -2i32..=2, -2i32..=2],
            s in 2i32..=3,
            pieces in proptest::collection::vec(
                (
                    0u8..9,
                    proptest::collection::vec(offset(), 3..=5),
                    prop_oneof![Just(0i8), Just(0), Just(-1), Just(1)],
                    any::<bool>(),
                ),
                1..=3,
            ),
            back in any::<bool>(),
        ) {
            prop_assume!(d.iter().any(|&x| x != 0));
            let d = d.map(f64::from);
            let o = add(h, scale(d, -f64::from(s)));
            let tris: Vec<TriangleCoords> = pieces
                .iter()
                .flat_map(|(kind, w, shift, flip)| piece(*kind, w, h, d, *shift, *flip))
                .collect();
            let vertices: Vec<[f64; 3]> = tris.iter().flatten().copied().collect();
            let index: Vec<[u32; 3]> =
                (0..tris.len() as u32).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect();
            let cull = if back { Cull::Back } else { Cull::None };
            let (scene, hit) = closest(&vertices, &index, o, d, cull);
            if !hit.hit {
                return Ok(());
            }
            // Away from the interval's end: nudged rays meet the triangles
            // at a t near the exact one, still in the interval.
            let t = hit.t.clone().expect("a hit has a t");
            prop_assume!(t.cmp_float(0.25) != Ordering::Less);
            let touched = scene.vertices_of(&hit.prims);
            let kind = hole_kind((o, d), &touched);
            let c = Conventions { cull, ..Conventions::default() };
            let eps = 2f64.powi(-30);
            let every = nudges(&touched, o, d).into_iter().all(|u| {
                let e = scale(u, eps);
                let n = add(o, e);
                // Exact: multiples of 2^-32 below 2^5.
                assert!((0..3).all(|k| n[k] - o[k] == e[k] && (n[k] * 2f64.powi(32)).fract() == 0.0));
                let ray = RayOf::<f64>::new(DVec3::from(n), DVec3::from(d)).unwrap();
                hit.prims.iter().any(|&p| {
                    scene
                        .triangle_hit(p, &ray, &IntervalOf::default(), &c)
                        .is_some_and(|(r, _)| r.hit)
                })
            });
            prop_assert_eq!(kind == HoleKind::Crack, every, "{:?} {:?}", touched, (o, d));
        }
    }
}
