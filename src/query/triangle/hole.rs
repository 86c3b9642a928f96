//! A hole's crack-or-graze decision over any number of triangles, in
//! memory that does not grow with them: what `judge` runs on a group's
//! triangles, which it reads back from disk (a group may have millions).
//!
//! It decides what [`super::hole_kind`] decides (the tests check the two
//! on random sets, degenerate ones included), by another route:
//! [`super::hole_kind`] compares every pair of directions from the hit
//! point `H` to the vertices (quadratic, all of them in memory); this keeps
//! the smallest angular arc, seen along `D`, that holds the directions so
//! far, and stops when no closed half-plane can hold them.
//!
//! The directions are those of `hole_kind`: `(V − H)·q` for each vertex
//! `V` other than `H`, over integers (every coordinate is a dyadic, scaled
//! by a common power of two, which a first pass finds), compared by the
//! orientation `D · (u × w)`. A direction along `D` is in every half-plane
//! seen along `D`: the hole is then a graze, as there, wherever it comes.

use super::{HoleKind, RayCoords, TriangleCoords};
use crate::arith::Fraction;
use num_bigint::{BigInt, Sign};

type V = [BigInt; 3];

fn cross(u: &V, w: &V) -> V {
    [
        &u[1] * &w[2] - &u[2] * &w[1],
        &u[2] * &w[0] - &u[0] * &w[2],
        &u[0] * &w[1] - &u[1] * &w[0],
    ]
}

fn dot(u: &V, w: &V) -> BigInt {
    &u[0] * &w[0] + &u[1] * &w[1] + &u[2] * &w[2]
}

/// The smallest closed arc, seen along `D`, that holds the directions so
/// far, while one exists that is at most a half-turn.
enum Arc {
    /// No direction yet.
    Empty,
    /// From `lo` counter-clockwise to `hi`, less than a half-turn (`lo`
    /// and `hi` may be one direction).
    Less(V, V),
    /// Directions `a` and `−a` only: either half-plane bounded by their
    /// line may be the one.
    Line(V),
    /// Exactly a half-turn from `lo`: every direction is on or left of
    /// `lo`.
    Half(V),
    /// No closed half-plane holds them.
    Full,
}

struct Seen<'a> {
    d: &'a V,
    dd: BigInt,
}

impl Seen<'_> {
    /// The orientation of `u` then `w`, seen along `D`.
    fn orient(&self, u: &V, w: &V) -> Sign {
        dot(self.d, &cross(u, w)).sign()
    }
    /// Whether two directions whose orientation is 0 point the same way
    /// (seen along `D`: their projections' dot product is positive).
    fn same(&self, u: &V, w: &V) -> bool {
        (dot(u, w) * &self.dd - dot(u, self.d) * dot(w, self.d)).sign() == Sign::Plus
    }
    fn add(&self, arc: Arc, u: V) -> Arc {
        use Sign::{Minus, NoSign, Plus};
        match arc {
            Arc::Empty => Arc::Less(u.clone(), u),
            Arc::Full => Arc::Full,
            Arc::Line(a) => match self.orient(&a, &u) {
                Plus => Arc::Half(a),
                Minus => Arc::Half(a.map(|x| -x)),
                NoSign => Arc::Line(a),
            },
            Arc::Half(lo) => {
                if self.orient(&lo, &u) == Minus {
                    Arc::Full
                } else {
                    Arc::Half(lo)
                }
            }
            Arc::Less(lo, hi) => {
                let (o1, o2) = (self.orient(&lo, &u), self.orient(&u, &hi));
                match (o1, o2) {
                    (NoSign, NoSign) => {
                        // `lo` and `hi` are one direction, `u` on its line.
                        if self.same(&lo, &u) {
                            Arc::Less(lo, hi)
                        } else {
                            Arc::Line(lo)
                        }
                    }
                    (NoSign, _) => {
                        if self.same(&lo, &u) {
                            Arc::Less(lo, hi)
                        } else {
                            Arc::Half(lo)
                        }
                    }
                    (_, NoSign) => {
                        if self.same(&u, &hi) {
                            Arc::Less(lo, hi)
                        } else {
                            Arc::Half(u)
                        }
                    }
                    (Plus, Plus) => Arc::Less(lo, hi),
                    (Plus, Minus) => Arc::Less(lo, u),
                    (Minus, Plus) => Arc::Less(u, hi),
                    (Minus, Minus) => Arc::Full,
                }
            }
        }
    }
}

/// [`super::hole_kind`] for the triangles `touched()` yields, which it
/// calls twice (once for the common exponent, once to decide): memory
/// independent of their number, time linear in it.
pub fn hole_kind_streaming<I: Iterator<Item = TriangleCoords>>(
    ray: RayCoords,
    t: &Fraction,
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
    let big3 = |v: [f64; 3]| -> V { v.map(|x| super::dyadic_int(x, lo)) };
    let (ob, db) = (big3(o), big3(d));
    let (p, q) = (t.numer().clone(), BigInt::from(t.denom().clone()));
    let hq: V = std::array::from_fn(|k| &ob[k] * &q + &p * &db[k]);
    let seen = Seen {
        dd: dot(&db, &db),
        d: &db,
    };
    let mut arc = Arc::Empty;
    for v in touched().flat_map(|tri| tri.into_iter()) {
        let vb = big3(v);
        let u: V = std::array::from_fn(|k| &vb[k] * &q - &hq[k]);
        if u.iter().all(|x| x.sign() == Sign::NoSign) {
            continue;
        }
        if cross(&u, &db).iter().all(|x| x.sign() == Sign::NoSign) {
            // Along D: in every half-plane seen along D.
            return HoleKind::Graze;
        }
        // Once full, only a direction along D can still change the
        // answer: the rest are not compared.
        if !matches!(arc, Arc::Full) {
            arc = seen.add(arc, u);
        }
    }
    match arc {
        // No direction at all: as `hole_kind`, not a graze.
        Arc::Empty | Arc::Full => HoleKind::Crack,
        _ => HoleKind::Graze,
    }
}

#[cfg(test)]
mod tests {
    use super::super::hole_kind;
    use super::*;
    use proptest::prelude::*;

    fn grid() -> impl Strategy<Value = f64> {
        prop_oneof![
            (-3i32..=3).prop_map(f64::from),
            (-24i32..=24).prop_map(|m| f64::from(m) / 8.0)
        ]
    }

    fn point() -> impl Strategy<Value = [f64; 3]> {
        [grid(), grid(), grid()]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// The streaming decision equals the pairwise one on small sets
        /// of triangles around a hit point on a grid (vertices on it,
        /// directions along D, opposite directions, and repeats come up).
        #[test]
        fn the_streaming_hole_kind_equals_the_pairwise_one(
            h in point(),
            d in point(),
            s in 1i64..=4,
            tris in proptest::collection::vec([point(), point(), point()], 1..6),
        ) {
            prop_assume!(d.iter().any(|&x| x != 0.0));
            // The hit at t = s: R = H − s D.
            let sf = s as f64;
            let o = [h[0] - sf * d[0], h[1] - sf * d[1], h[2] - sf * d[2]];
            let t = Fraction::new(BigInt::from(s), BigInt::from(1)).unwrap();
            let a = hole_kind((o, d), &tris, &t);
            let b = hole_kind_streaming((o, d), &t, || tris.iter().copied());
            prop_assert_eq!(a, b);
        }
    }

    #[test]
    fn a_vertex_fan_is_a_crack_and_a_silhouette_edge_a_graze() {
        let t = Fraction::new(BigInt::from(1), BigInt::from(1)).unwrap();
        let ray = ([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
        // Four triangles around the origin: the ray passes through their
        // shared vertex, with triangles on every side.
        let fan: Vec<TriangleCoords> = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]
            .iter()
            .zip([[0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 0.0]])
            .map(|(a, b)| [[0.0, 0.0, 0.0], [a[0], a[1], 0.0], [b[0], b[1], 0.0]])
            .collect();
        assert_eq!(
            hole_kind_streaming(ray, &t, || fan.iter().copied()),
            HoleKind::Crack
        );
        // Two of them, on one side of the line y = 0 through the vertex.
        let half = &fan[..2];
        assert_eq!(
            hole_kind_streaming(ray, &t, || half.iter().copied()),
            HoleKind::Graze
        );
        assert_eq!(hole_kind(ray, half, &t), HoleKind::Graze);
    }
}
