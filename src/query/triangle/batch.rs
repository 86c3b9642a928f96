//! The robust ray–triangle test in batches: one ray against `N`
//! triangles (a BVH leaf, [`one_ray`]), `N` rays against one triangle (a
//! packet, [`packet`]), or `N` independent queries ([`each`]), each
//! lane's verdict, `t`, location and facing those of the scalar
//! [`robust`](super::robust), bit for bit.
//!
//! # How
//!
//! The filter is the scalar one (the module doc of [`super`]) over lanes
//! ([`Lanes`], structure of arrays): the same generic edge functions
//! instantiated over lanes, the same bounds ([`E_BOUND`],
//! [`V_BOUND`], [`SLACK`], [`TINY`]) evaluated in the same order, and the
//! scalar filter's sequence of early answers (an uncertain sign of
//! `D · n`, a certain opposite edge sign or a culled back face, an
//! unusable `1/(D · n)`, a `t` certainly outside the interval, an edge
//! function within its bound) turned into lane masks taken in the same
//! priority, with no branch. One difference, on the safe side: where a
//! bound's factors leave `[2^-300, 2^300]` (f64 inputs, or a triangle
//! whose vertices all coincide with the origin) the scalar filter
//! reorders the product (`crate::arith::filter::bound_product`); the
//! batch filter leaves that lane undecided instead.
//!
//! An undecided lane is decided by the scalar exact stage on that lane
//! alone, with the `t` the filter rounded with certainty when it did, as
//! the scalar form passes it. Both filters decide only what their bounds
//! prove, so each answer is the exact verdict with `t` correctly rounded;
//! the tests in this module check every lane against the scalar form.
//!
//! # SIMD
//!
//! As [`crate::query::slab::batch`]: see [`crate::arith::lanes`].

use super::{Coords, E_BOUND, V_BOUND, edge_functions, exact_stage};
use crate::arith::Real;
use crate::arith::filter::{PLAIN_HI, PLAIN_LO, SLACK, TINY, U64, gamma64};
use crate::arith::lanes::{
    Kernel, LaneMask, Lanes, Spread, at3, certain_round, dispatch, set_lanes,
};
use crate::arith::vec::dot;
use crate::query::{Cull, Location, RobustOf};
use std::marker::PhantomData;

/// A ray for batches of triangles: `R`, `D`, the interval and the face
/// rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleRay {
    /// `R`.
    pub origin: [f64; 3],
    /// `D`.
    pub dir: [f64; 3],
    /// `tmin` (finite).
    pub tmin: f64,
    /// `tmax` (finite or `+∞`).
    pub tmax: f64,
    /// One- or two-sided.
    pub cull: Cull,
}

impl TriangleRay {
    /// The ray of a scalar query (its triangle is not read).
    pub fn of(q: &Coords) -> TriangleRay {
        TriangleRay {
            origin: q.origin,
            dir: q.dir,
            tmin: q.tmin,
            tmax: q.tmax,
            cull: q.cull,
        }
    }
}

/// Up to `N` triangles in structure-of-arrays layout,
/// `vertices[vertex][axis][lane]`. Lanes from [`Triangles::len`] on
/// repeat the last triangle and are reported as misses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangles<const N: usize> {
    /// The vertices `a, b, c`, by vertex, axis, lane.
    pub vertices: [[[f64; N]; 3]; 3],
    len: usize,
}

impl<const N: usize> Triangles<N> {
    /// `len` triangles, triangle `k` from `vertices(k)` (1 to `N`).
    ///
    /// # Panics
    ///
    /// If `len` is 0 or above `N`.
    #[inline]
    pub fn from_fn(len: usize, mut vertices: impl FnMut(usize) -> [[f64; 3]; 3]) -> Triangles<N> {
        assert!(len >= 1 && len <= N, "1 to {N} triangles, not {len}");
        let mut t = Triangles {
            vertices: [[[0.0; N]; 3]; 3],
            len,
        };
        for k in 0..len {
            let v = vertices(k);
            for (tj, vj) in t.vertices.iter_mut().zip(v) {
                for (tji, x) in tj.iter_mut().zip(vj) {
                    tji[k] = x;
                }
            }
        }
        for k in len..N {
            for j in 0..3 {
                for i in 0..3 {
                    t.vertices[j][i][k] = t.vertices[j][i][len - 1];
                }
            }
        }
        t
    }

    /// The triangles `tris` (1 to `N`).
    pub fn new(tris: &[[[f64; 3]; 3]]) -> Triangles<N> {
        Triangles::from_fn(tris.len(), |k| tris[k])
    }

    /// How many lanes hold triangles.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no lane holds a triangle (never: at least one is taken).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Up to `N` rays in structure-of-arrays layout, each with its interval
/// (one face rule for all). Lanes from [`Rays::len`] on repeat the last
/// ray and are reported as misses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rays<const N: usize> {
    origin: [[f64; N]; 3],
    dir: [[f64; N]; 3],
    tmin: [f64; N],
    tmax: [f64; N],
    cull: Cull,
    len: usize,
}

impl<const N: usize> Rays<N> {
    /// The rays `(origin, dir, tmin, tmax)` (1 to `N`) under `cull`.
    ///
    /// # Panics
    ///
    /// If `rays` is empty or longer than `N`.
    pub fn new(rays: &[([f64; 3], [f64; 3], f64, f64)], cull: Cull) -> Rays<N> {
        assert!(
            !rays.is_empty() && rays.len() <= N,
            "1 to {N} rays, not {}",
            rays.len()
        );
        let mut r = Rays {
            origin: [[0.0; N]; 3],
            dir: [[0.0; N]; 3],
            tmin: [0.0; N],
            tmax: [0.0; N],
            cull,
            len: rays.len(),
        };
        for k in 0..N {
            let (o, d, tmin, tmax) = rays[k.min(rays.len() - 1)];
            for i in 0..3 {
                r.origin[i][k] = o[i];
                r.dir[i][k] = d[i];
            }
            r.tmin[k] = tmin;
            r.tmax[k] = tmax;
        }
        r
    }

    /// The rays of scalar queries (their triangles are not read; the
    /// first's face rule for all).
    pub fn of(qs: &[Coords]) -> Rays<N> {
        let rays: Vec<_> = qs
            .iter()
            .map(|q| (q.origin, q.dir, q.tmin, q.tmax))
            .collect();
        Rays::new(&rays, qs.first().map_or(Cull::None, |q| q.cull))
    }

    /// How many lanes hold rays.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no lane holds a ray (never: at least one is taken).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

pub use crate::query::batch::Hits;

/// What a kernel reads: `R`, `D` and the interval (`R = f64`: one ray
/// for every lane; `[f64; N]`: one per lane), the vertices (`V` alike),
/// the face rule, and how many lanes hold queries; `P` the precision the
/// verdicts round to.
struct Batch<'a, P, R, V, const N: usize> {
    origin: &'a [R; 3],
    dir: &'a [R; 3],
    tmin: R,
    tmax: R,
    cull: Cull,
    vertices: &'a [[V; 3]; 3],
    len: usize,
    precision: PhantomData<P>,
}

impl<P, R: Spread<N>, V: Spread<N>, const N: usize> Batch<'_, P, R, V, N> {
    /// Lane `k` as a scalar query, for the exact stage.
    fn coords(&self, k: usize) -> Coords {
        Coords {
            origin: at3(self.origin, k),
            dir: at3(self.dir, k),
            vertices: self.vertices.each_ref().map(|v| at3(v, k)),
            tmin: self.tmin.at(k),
            tmax: self.tmax.at(k),
            cull: self.cull,
        }
    }
}

impl<P: Real, R: Spread<N>, V: Spread<N>, const N: usize> Kernel<N> for Batch<'_, P, R, V, N> {
    type Out = Hits<P, N>;
    #[inline(always)]
    fn run<L: Lanes<N>>(&self) -> Hits<P, N> {
        kernel::<P, R, V, L, N>(self)
    }
}

impl TriangleRay {
    /// This ray against some triangles.
    #[inline(always)]
    fn against<'a, P, V, const N: usize>(
        &'a self,
        vertices: &'a [[V; 3]; 3],
        len: usize,
    ) -> Batch<'a, P, f64, V, N> {
        Batch {
            origin: &self.origin,
            dir: &self.dir,
            tmin: self.tmin,
            tmax: self.tmax,
            cull: self.cull,
            vertices,
            len,
            precision: PhantomData,
        }
    }
}

impl<const N: usize> Rays<N> {
    /// These rays against some triangles (at most `len` lanes).
    #[inline(always)]
    fn against<'a, P, V>(
        &'a self,
        vertices: &'a [[V; 3]; 3],
        len: usize,
    ) -> Batch<'a, P, [f64; N], V, N> {
        Batch {
            origin: &self.origin,
            dir: &self.dir,
            tmin: self.tmin,
            tmax: self.tmax,
            cull: self.cull,
            vertices,
            len: len.min(self.len),
            precision: PhantomData,
        }
    }
}

/// `bound_product(c, xs)` in lanes where every factor is plain, and
/// where that is so (elsewhere the lane is left to the exact stage).
#[inline(always)]
fn bound_product_lanes<L: Lanes<N>, const N: usize, const K: usize>(
    c: f64,
    xs: [L; K],
) -> (L, L::Mask) {
    let (lo, hi) = (L::splat(PLAIN_LO), L::splat(PLAIN_HI));
    let mut plain = L::Mask::splat(true);
    let mut p = L::splat(c);
    for x in xs {
        plain = plain & x.ge(lo) & x.le(hi);
        p = p * x;
    }
    (p, plain)
}

/// The exact stage on one undecided lane.
#[cold]
#[inline(never)]
fn undecided<P: Real>(q: &Coords, known_t: Option<P>) -> RobustOf<P> {
    exact_stage(q, known_t, false)
        .expect("3w + 8 ≤ 6302 bits for finite inputs: the exact stage always decides")
        .robust
}

/// The batch filter and, for its undecided lanes, the scalar exact stage.
#[inline(always)]
fn kernel<P: Real, R: Spread<N>, V: Spread<N>, L: Lanes<N>, const N: usize>(
    s: &Batch<'_, P, R, V, N>,
) -> Hits<P, N> {
    const { assert!(N >= 1 && N <= 32, "1 to 32 lanes") };
    let splat = L::splat;
    // Written out, not `map`: `map` is not always inlined, and the AVX
    // lanes must not leave their AVX-compiled kernel.
    #[inline(always)]
    fn lanes3<S: Spread<N>, L: Lanes<N>, const N: usize>(v: &[S; 3]) -> [L; 3] {
        [v[0].lanes(), v[1].lanes(), v[2].lanes()]
    }
    let (o, d): ([L; 3], [L; 3]) = (lanes3(s.origin), lanes3(s.dir));
    let v: [[L; 3]; 3] = [
        lanes3(&s.vertices[0]),
        lanes3(&s.vertices[1]),
        lanes3(&s.vertices[2]),
    ];
    let ([a, b, c], [bc, _, _], e) = edge_functions(o, d, v);
    let mut m = splat(0.0);
    for x in [a, b, c] {
        m = m.max(x[0].abs()).max(x[1].abs()).max(x[2].abs());
    }
    let md = d[0].abs().max(d[1].abs()).max(d[2].abs());
    let (eb, eb_plain) = bound_product_lanes::<L, N, 3>(E_BOUND, [md, m, m]);
    let eb = eb + splat(TINY) * (splat(1.0) + md);
    let sum = e[0] + e[1] + e[2];
    let sb = (splat(3.0) * eb + splat(gamma64(2)) * (e[0].abs() + e[1].abs() + e[2].abs()))
        * splat(SLACK);
    let positive = sum.gt(sb);
    let signed = positive | sum.lt(-sb);
    let sg = L::select(positive, splat(1.0), splat(-1.0));
    let (e0, e1, e2) = (e[0] * sg, e[1] * sg, e[2] * sg);
    let culled = L::Mask::splat(s.cull == Cull::Back) & positive;
    let opposite = culled | e0.lt(-eb) | e1.lt(-eb) | e2.lt(-eb);
    let active = L::Mask::first(s.len);
    // The scalar filter's answers, in its order: each step only for the
    // lanes no earlier step answered.
    let step1 = eb_plain & signed;
    let miss1 = step1 & opposite;
    let none = L::Mask::splat(false);
    if (step1 & !opposite & active).bits() == 0 {
        // Every lane a certain miss or left to the exact stage (the
        // common case of a ray beside a leaf): nothing else to decide.
        return finish::<P, R, V, L, N>(s, miss1, none, positive, [P::ZERO; N], none, active);
    }
    let r = splat(1.0) / sum;
    let ra = r.abs();
    let unusable = (sb * ra).gt(splat(0.5)) | ra.lt(splat(f64::MIN_POSITIVE));
    let vol = dot(a, bc);
    let (vb, vb_plain) = bound_product_lanes::<L, N, 3>(V_BOUND, [m, m, m]);
    let vb = vb + splat(TINY) * (splat(1.0) + m);
    let t = vol * r;
    let err = ((vb + t.abs() * sb) * ra * (splat(1.0) + splat(2.0) * sb * ra)
        + splat(3.0 * U64) * t.abs())
        * splat(SLACK)
        + splat(TINY);
    let (tmin, tmax): (L, L) = (s.tmin.lanes(), s.tmax.lanes());
    let outside = (t + err).lt(tmin) | (t - err).gt(tmax);
    let (known, known_ok) = certain_round::<P, L, N>(t, err);
    let all_certain = e0.gt(eb) & e1.gt(eb) & e2.gt(eb);
    let on_edge = !all_certain | (t - err).lt(tmin) | (t + err).gt(tmax);
    let step2 = step1 & !opposite & !unusable & vb_plain;
    let miss2 = step2 & outside;
    let step3 = step2 & !outside;
    let hit = step3 & !on_edge & known_ok;
    finish::<P, R, V, L, N>(
        s,
        miss1 | miss2,
        hit,
        positive,
        known,
        step3 & known_ok,
        active,
    )
}

/// The lanes' verdicts: `hit` (at `known`) and `miss` decided by the
/// filter, facing `!positive`; every other active lane by the exact
/// stage, with `known` where `with_t`.
#[inline(always)]
fn finish<P: Real, R: Spread<N>, V: Spread<N>, L: Lanes<N>, const N: usize>(
    s: &Batch<'_, P, R, V, N>,
    miss: L::Mask,
    hit: L::Mask,
    positive: L::Mask,
    known: [P; N],
    with_t: L::Mask,
    active: L::Mask,
) -> Hits<P, N> {
    let (decided, front) = (((miss | hit) & active).to_array(), (!positive).to_array());
    let mut out = Hits::misses();
    out.hit = (hit & active).to_array();
    out.t = known;
    for k in 0..N {
        if out.hit[k] {
            out.location[k] = Some(Location::Interior);
        }
        if decided[k] {
            out.front_face[k] = Some(front[k]);
        }
    }
    let rest = (active & !miss & !hit).bits();
    if rest != 0 {
        let with_t = with_t.to_array();
        for k in set_lanes(rest) {
            let known_t = with_t[k].then_some(known[k]);
            out.set(k, &undecided::<P>(&s.coords(k), known_t));
        }
    }
    out
}

/// One ray against up to `N` triangles: lane `k` is
/// [`robust`](super::robust) of the ray and triangle `k`, bit for bit
/// (lanes from `tris.len()` on are misses).
///
/// ```
/// use rayproof::query::triangle::batch::{self, TriangleRay, Triangles};
/// use rayproof::query::{Cull, Location};
/// let ray = TriangleRay {
///     origin: [0.25, 0.25, 1.0],
///     dir: [0.0, 0.0, -1.0],
///     tmin: 0.0,
///     tmax: f64::INFINITY,
///     cull: Cull::None,
/// };
/// let tris = Triangles::<4>::new(&[
///     [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], // inside
///     [[0.0, 0.0, 0.5], [0.5, 0.5, 0.5], [0.0, 1.0, 0.5]], // through its edge
///     [[2.0, 0.0, 0.0], [3.0, 0.0, 0.0], [2.0, 1.0, 0.0]], // beside
/// ]);
/// let hits = batch::one_ray::<f32, 4>(&ray, &tris);
/// assert_eq!(hits.hit, [true, true, false, false]);
/// assert_eq!((hits.t[0], hits.t[1]), (1.0, 0.5));
/// assert_eq!(hits.location[1], Some(Location::Edge));
/// ```
#[inline]
pub fn one_ray<P: Real, const N: usize>(ray: &TriangleRay, tris: &Triangles<N>) -> Hits<P, N> {
    dispatch(&ray.against(&tris.vertices, tris.len))
}

/// [`one_ray`] against triangles stored as lanes (`vertices[j][i][k]`:
/// vertex `j`, axis `i`, lane `k`; f32 lanes are held exactly in f64), the
/// first `len` of them (the others copies of a taken one): the same
/// verdicts as `one_ray` of the same triangles.
#[inline]
pub(crate) fn one_ray_of<P: Real, V: Spread<N>, const N: usize>(
    ray: &TriangleRay,
    vertices: &[[V; 3]; 3],
    len: usize,
) -> Hits<P, N> {
    dispatch(&ray.against(vertices, len))
}

/// Up to `N` rays against one triangle: lane `k` is
/// [`robust`](super::robust) of ray `k` and the triangle, bit for bit
/// (lanes from `rays.len()` on are misses).
#[inline]
pub fn packet<P: Real, const N: usize>(rays: &Rays<N>, vertices: [[f64; 3]; 3]) -> Hits<P, N> {
    dispatch(&rays.against(&vertices, N))
}

/// `N` independent queries, ray `k` against triangle `k`: lane `k` is
/// [`robust`](super::robust) of that pair, bit for bit (lanes from the
/// shorter's `len()` on are misses).
#[inline]
pub fn each<P: Real, const N: usize>(rays: &Rays<N>, tris: &Triangles<N>) -> Hits<P, N> {
    dispatch(&rays.against(&tris.vertices, tris.len))
}

#[cfg(test)]
mod tests;
