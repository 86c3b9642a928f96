//! The closed ray–triangle test decided robustly: the robust form of both
//! [`super::barycentric`] and [`super::plucker`], which state the same
//! decision (a hit on the **closed** triangle; `|A| = D · n = 0` a miss,
//! located `degenerate` when `n = 0`, else `parallel`).
//!
//! # The formula (a third one)
//!
//! With the vertices taken relative to the ray origin, `A = a − R`,
//! `B = b − R`, `C = c − R`, the three edge functions
//!
//! ```text
//! e_a = D · (B × C),   e_b = D · (C × A),   e_c = D · (A × B)
//! ```
//!
//! are the signed volumes of the ray direction with each edge seen from
//! `R` (the Plücker side products of the edges, up to sign). Their sum is
//! `D · n` with `n = (b − a) × (c − a) = A×B + B×C + C×A`, and
//! `α, β, γ = e_a, e_b, e_c / (D · n)` are the barycentric coordinates of
//! the ray's plane hit. The hit parameter is `t = A · (B × C) / (D · n)`.
//! So the closed triangle is hit iff `D · n ≠ 0`, no `e` has the sign
//! opposite to `D · n`, and `tmin ≤ t ≤ tmax`; the location is `interior`,
//! `edge` or `vertex` by the number of zero `e`s. With `cull: back` the hit
//! must also meet the front face, `D · n < 0`; a back face is then a miss
//! (location none). This formulation shares no code with Cramer's rule
//! (the barycentric reference) or the Plücker lines of the edges (the
//! Plücker reference); the three are cross-checked everywhere.
//!
//! # Filter stage (f64)
//!
//! `ẽ = fl(D · (B̃ × C̃))` with `B̃ = fl(b − R)`: each of the six terms
//! `Dᵢ Bⱼ Cₖ` passes two input roundings, the product, the cross
//! product's subtraction, the product with `Dᵢ` and at most two sums:
//! seven roundings, so `|ẽ − e| ≤ γ₇ · 6 · |D|∞ · M²` with `M` the largest
//! `|Aᵢ|, |Bᵢ|, |Cᵢ|` ([`E_BOUND`]). The volume `A · (B × C)` has one more
//! input rounding: `γ₈ · 6 · M³` ([`V_BOUND`]). The sum of the three `ẽ`
//! adds their three errors and `γ₂ Σ|ẽ|`. A decision whose value is
//! farther from zero (or from `tmin`, `tmax`, or an f32 rounding midpoint
//! for `t`) than its bound is certain; the others go to the exact stage.
//!
//! f64 inputs can underflow and overflow in f64: each bound adds
//! [`TINY`] per operation that can underflow (times the factors that
//! scale it later), and the bounds themselves are products taken so that
//! no underflow is scaled up (`crate::arith::filter::bound_product`), `t̂ = Ṽ · fl(1/s̃)` one more for its product; a
//! subnormal `fl(1/s̃)` (no relative bound) or a non-finite value is left
//! to the exact stage. So a hit whose `t` underflows (to 0 or a
//! subnormal) is never taken from the filter: its interval test and its
//! rounding are decided exactly.
//!
//! # Exact stage
//!
//! The 15 coordinates as integers over a common exponent
//! ([`crate::arith::Scaled`], `|X| < 2^w`): differences below `2^(w+1)`,
//! cross products below `2^(2w+3)`, each `e` below `2^(3w+5)`, their sum
//! below `2^(3w+7)`, so everything fits `3w + 8` bits: `i128` up to
//! `w = 40`, [`crate::arith::Wide`] beyond (`w ≤ 277` for any f32 input,
//! 839 bits; `w ≤ 2098` for any f64 input, 6302 bits, `Wide<100>`: the
//! table in `arith::scaled`).

use super::{Cull, Location, RobustOf};
use crate::arith::filter::{SLACK, TINY, bound_product, gamma64};
use crate::arith::vec::{add, cross, dot, is_zero, sub};
use crate::arith::{Fraction, Int, Real, Scaled, certain_round, ratio_cmp, ratio_round};
pub use crate::verdict::HoleKind;
use std::cmp::Ordering;
use std::ops::{Add, Mul, Sub};

/// `|ẽ − e| ≤ E_BOUND · |D|∞ · M²` (module doc).
pub const E_BOUND: f64 = 6.0 * gamma64(7) * SLACK;
/// `|Ṽ − V| ≤ V_BOUND · M³` (module doc).
pub const V_BOUND: f64 = 6.0 * gamma64(8) * SLACK;

/// The coordinates of a ray–triangle query in f64, as the robust forms
/// read them (f32 inputs convert exactly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coords {
    /// `R`.
    pub origin: [f64; 3],
    /// `D`.
    pub dir: [f64; 3],
    /// `a, b, c`.
    pub vertices: [[f64; 3]; 3],
    /// `tmin` (finite).
    pub tmin: f64,
    /// `tmax` (finite or `+∞`).
    pub tmax: f64,
    /// One- or two-sided.
    pub cull: Cull,
}

/// The exact quantities, as integers over the query's common exponent.
struct Exact<N> {
    e: [N; 3],
    sum: N,
    volume: N,
    degenerate: bool,
}

impl Coords {
    fn scaled(&self) -> Scaled<15> {
        let [a, b, c] = self.vertices;
        let (o, d) = (self.origin, self.dir);
        Scaled::new([
            o[0], o[1], o[2], d[0], d[1], d[2], a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1],
            c[2],
        ])
    }
}

/// The triangle relative to the origin (`A = a − R`, `B`, `C`), the cross
/// products `B × C`, `C × A`, `A × B`, and the three edge functions
/// `e = (D · (B × C), D · (C × A), D · (A × B))` (module doc): one formula
/// over the number type, f64 in the filter, integers in the exact stage.
type EdgeFunctions<T> = ([[T; 3]; 3], [[T; 3]; 3], [T; 3]);

/// [`EdgeFunctions`] of the origin `o`, direction `d` and vertices `v`.
#[inline(always)]
fn edge_functions<T>(o: [T; 3], d: [T; 3], v: [[T; 3]; 3]) -> EdgeFunctions<T>
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
{
    // Written out, not `v.map`: `map` is not always inlined, and the batch
    // forms' AVX lanes must not leave their AVX-compiled kernel.
    let [a, b, c] = [sub(v[0], o), sub(v[1], o), sub(v[2], o)];
    let (bc, ca, ab) = (cross(b, c), cross(c, a), cross(a, b));
    (
        [a, b, c],
        [bc, ca, ab],
        [dot(d, bc), dot(d, ca), dot(d, ab)],
    )
}

fn exact_parts<N: Int>(s: &Scaled<15>) -> Exact<N> {
    let v = [s.get3::<N>(6), s.get3::<N>(9), s.get3::<N>(12)];
    let ([a, _, _], [bc, ca, ab], e) = edge_functions(s.get3::<N>(0), s.get3::<N>(3), v);
    Exact {
        e,
        sum: e[0] + e[1] + e[2],
        volume: dot(a, bc),
        degenerate: is_zero(add(add(bc, ca), ab)),
    }
}

/// What the exact stage decided, and the exact `t` when asked.
struct ExactOutcome<P> {
    robust: RobustOf<P>,
    fraction: Option<Fraction>,
}

fn decide_exact<N: Int, P: Real>(
    q: &Coords,
    x: Exact<N>,
    known_t: Option<P>,
    fraction: bool,
) -> ExactOutcome<P> {
    let mut r = RobustOf::<P>::default();
    let s = x.sum.signum();
    if s == 0 {
        r.location = Some(if x.degenerate {
            Location::Degenerate
        } else {
            Location::Parallel
        });
        return ExactOutcome {
            robust: r,
            fraction: None,
        };
    }
    r.front_face = Some(s < 0);
    if q.cull == Cull::Back && s > 0 {
        return ExactOutcome {
            robust: r,
            fraction: None,
        };
    }
    let signs = x.e.map(|e| e.signum());
    if signs.contains(&-s) {
        return ExactOutcome {
            robust: r,
            fraction: None,
        };
    }
    let inside = ratio_cmp(x.volume, x.sum, q.tmin) != Ordering::Less
        && (q.tmax == f64::INFINITY || ratio_cmp(x.volume, x.sum, q.tmax) != Ordering::Greater);
    if !inside {
        return ExactOutcome {
            robust: r,
            fraction: None,
        };
    }
    let zeros = signs.iter().filter(|&&x| x == 0).count();
    r.hit = true;
    r.location = Some(match zeros {
        0 => Location::Interior,
        1 => Location::Edge,
        _ => Location::Vertex,
    });
    r.t = Some(known_t.unwrap_or_else(|| ratio_round::<N, P>(x.volume, x.sum)));
    ExactOutcome {
        robust: r,
        fraction: fraction.then(|| Fraction::from_ints(x.volume, x.sum)),
    }
}

/// Runs the exact stage at the width the query needs.
fn exact_stage<P: Real>(q: &Coords, known_t: Option<P>, fraction: bool) -> Option<ExactOutcome<P>> {
    let s = q.scaled();
    crate::arith::scaled::with_width!(3 * s.w() + 8, |N| Some(decide_exact::<N, P>(
        q,
        exact_parts::<N>(&s),
        known_t,
        fraction
    )), else None)
}

/// The filter's view: decided, or which parts are left to the exact stage.
enum Filtered<P> {
    /// Everything decided.
    Done(RobustOf<P>),
    /// Undecided; `t` is the certified rounding when the filter found it.
    Exact(Option<P>),
}

/// `max(a, b)` for finite values, one instruction.
#[inline(always)]
fn fmax(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

#[inline(always)]
fn filter<P: Real>(q: &Coords) -> Filtered<P> {
    let d = q.dir;
    let ([a, b, c], [bc, _, _], e) = edge_functions(q.origin, d, q.vertices);
    let mut m = 0.0f64;
    for v in [a, b, c] {
        m = fmax(fmax(fmax(m, v[0].abs()), v[1].abs()), v[2].abs());
    }
    let md = fmax(fmax(d[0].abs(), d[1].abs()), d[2].abs());
    let eb = bound_product(E_BOUND, [md, m, m]) + TINY * (1.0 + md);
    let sum = e[0] + e[1] + e[2];
    let sb = (3.0 * eb + gamma64(2) * (e[0].abs() + e[1].abs() + e[2].abs())) * SLACK;
    // Comparisons are combined with `&` and `|`, not `&&` and `||`: on
    // random rays each would be an unpredictable branch.
    let positive = sum > sb;
    // NaN or an infinite bound (f64 inputs only) fails both comparisons.
    if !(positive | (sum < -sb)) {
        return Filtered::Exact(None);
    }
    let sg = if positive { 1.0 } else { -1.0 };
    let (e0, e1, e2) = (e[0] * sg, e[1] * sg, e[2] * sg);
    let front = Some(!positive);
    let miss = Filtered::Done(RobustOf {
        front_face: front,
        ..RobustOf::default()
    });
    // A certain sign opposite to the sum's is a certain miss, as is a
    // back face under culling.
    let culled = (q.cull == Cull::Back) & positive;
    if culled | (e0 < -eb) | (e1 < -eb) | (e2 < -eb) {
        return miss;
    }
    // t = V / sum, with |V − Ṽ| ≤ vb and |sum − s̃| ≤ sb ≤ |s̃| / 2: then
    // |t − t̂| ≤ (vb + |t̂| sb) / (|s̃| − sb) plus the two roundings of
    // t̂ = Ṽ · fl(1/s̃), and 1/(|s̃| − sb) ≤ (1/|s̃|)(1 + 2 sb/|s̃|).
    // A subnormal 1/s̃ (f64 inputs with |s̃| > 2^1022) is not within a
    // relative u of 1/s̃: left to the exact stage.
    let r = 1.0 / sum;
    let ra = r.abs();
    if (sb * ra > 0.5) | (ra < f64::MIN_POSITIVE) {
        return Filtered::Exact(None);
    }
    let v = dot(a, bc);
    let vb = bound_product(V_BOUND, [m, m, m]) + TINY * (1.0 + m);
    let t = v * r;
    // The product t̂ = Ṽ · r may underflow (f64 inputs): TINY for it.
    let err = ((vb + t.abs() * sb) * ra * (1.0 + 2.0 * sb * ra)
        + 3.0 * crate::arith::filter::U64 * t.abs())
        * SLACK
        + TINY;
    if (t + err < q.tmin) | (t - err > q.tmax) {
        return miss;
    }
    let known_t = certain_round::<P>(t, err);
    let all_certain = (e0 > eb) & (e1 > eb) & (e2 > eb);
    if !all_certain | (t - err < q.tmin) | (t + err > q.tmax) {
        return Filtered::Exact(known_t);
    }
    match known_t {
        Some(t) => Filtered::Done(RobustOf {
            hit: true,
            t: Some(t),
            location: Some(Location::Interior),
            front_face: front,
            ..RobustOf::default()
        }),
        None => Filtered::Exact(None),
    }
}

/// Decides the query exactly, `t` correctly rounded to `P`: the f64
/// filter first, the exact stage only for what it leaves undecided.
/// Always `Some` for finite f32 or f64 inputs (`3w + 8 ≤ 6302` bits, which
/// the widest exact integer type holds; the `Option` is the width test's).
#[inline]
pub fn robust<P: Real>(q: &Coords) -> Option<RobustOf<P>> {
    match filter::<P>(q) {
        Filtered::Done(r) => Some(r),
        Filtered::Exact(known_t) => exact_stage(q, known_t, false).map(|x| x.robust),
    }
}

/// The exact stage alone, without the filter (for benchmarks and
/// cross-checks), optionally with the exact `t` as a fraction.
pub fn robust_exact<P: Real>(
    q: &Coords,
    fraction: bool,
) -> Option<(RobustOf<P>, Option<Fraction>)> {
    exact_stage(q, None, fraction).map(|x| (x.robust, x.fraction))
}

/// The robust verdict and, on a hit, the exact `t` as a reduced fraction
/// (what `check` and `judge` print): the filter decides, the exact stage
/// supplies the fraction.
pub(crate) fn robust_with_fraction<P: Real>(q: &Coords) -> Option<(RobustOf<P>, Option<Fraction>)> {
    match filter::<P>(q) {
        Filtered::Done(r) if !r.hit => Some((r, None)),
        Filtered::Done(r) => exact_stage(q, r.t, true).map(|x| (x.robust, x.fraction)),
        Filtered::Exact(known_t) => exact_stage(q, known_t, true).map(|x| (x.robust, x.fraction)),
    }
}

/// The robust query of a triangle input of any precision.
#[inline]
pub fn query_of<F: Real>(input: &super::TriangleInputOf<F>, cull: Cull) -> Coords {
    use crate::arith::real::v3_f64;
    let [a, b, c] = input.triangle.vertices();
    Coords {
        origin: v3_f64::<F>(input.ray.origin()),
        dir: v3_f64::<F>(input.ray.dir()),
        vertices: [v3_f64::<F>(a), v3_f64::<F>(b), v3_f64::<F>(c)],
        tmin: input.interval.tmin().to_f64(),
        tmax: input.interval.tmax().to_f64(),
        cull,
    }
}

/// The robust form of an f32 triangle input: the exact verdict, `t` the
/// nearest f32.
#[inline]
pub(crate) fn robust_f32(input: &super::TriangleInput, cull: Cull) -> super::Robust {
    // The query is rebuilt in the cold path, so that the hot one keeps it
    // in registers.
    #[cold]
    #[inline(never)]
    fn exact(input: &super::TriangleInput, cull: Cull, known_t: Option<f32>) -> super::Robust {
        exact_stage(&query_of(input, cull), known_t, false)
            .expect("f32 inputs always fit the exact stage")
            .robust
    }
    match filter::<f32>(&query_of(input, cull)) {
        Filtered::Done(r) => r,
        Filtered::Exact(known_t) => exact(input, cull, known_t),
    }
}

/// The exact verdict of a triangle input of any precision (the fast exact
/// arithmetic), `t` as a fraction.
pub fn exact_verdict<F: Real>(
    input: &super::TriangleInputOf<F>,
    cull: Cull,
) -> super::ExactVerdict {
    let q = query_of(input, cull);
    let (r, t) = robust_with_fraction::<F>(&q).unwrap_or_else(|| reference_fallback(input, cull));
    super::ExactVerdict::from_robust(&r, t, None)
}

#[cfg(feature = "rug")]
fn reference_fallback<F: Real>(
    input: &super::TriangleInputOf<F>,
    cull: Cull,
) -> (RobustOf<F>, Option<Fraction>) {
    let v = reference::reference_of(input, cull);
    let r = v.rounded::<F>();
    (r, v.t)
}

#[cfg(not(feature = "rug"))]
fn reference_fallback<F: Real>(
    _: &super::TriangleInputOf<F>,
    _: Cull,
) -> (RobustOf<F>, Option<Fraction>) {
    unreachable!("3w + 8 ≤ 6302 bits for finite inputs: the exact stage always decides")
}

/// A ray as `(R, D)` in f64 coordinates (f32 inputs widen exactly).
pub type RayCoords = ([f64; 3], [f64; 3]);
/// A triangle's vertices in f64 coordinates.
pub type TriangleCoords = [[f64; 3]; 3];

/// The dyadic `x` as an integer over `2^lo` (`lo` at most the exponent of
/// `x`'s last bit): what the hole tests compare exactly.
pub(crate) fn dyadic_int(x: f64, lo: i32) -> num_bigint::BigInt {
    match crate::arith::split(x) {
        None => num_bigint::BigInt::from(0),
        Some((m, e, neg)) => {
            let v = num_bigint::BigInt::from(m) << (e - lo) as usize;
            if neg { -v } else { v }
        }
    }
}

/// How a ray that the exact rule hits on the triangles `touched`, and
/// that none is claimed to hit, passes them: [`HoleKind::Crack`] when the
/// triangles hit at the closest point (the least `t` among them) cover a
/// neighbourhood of it seen along the ray, else [`HoleKind::Graze`].
/// `ray` is `(R, D)`; `touched` holds the vertices of the triangles the
/// exact test hits (under the case's conventions: a culled triangle is
/// not among them). Decided exactly, by the sectors each triangle covers
/// around the point (the module doc of [`hole`]).
///
/// ```
/// use rayproof::query::triangle::{HoleKind, hole_kind};
/// let ray = ([0.5, 0.5, -1.0], [0.0, 0.0, 1.0]);
/// // Two triangles sharing the edge x = 0.5 of the unit square...
/// let left = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.5, 1.0, 0.0]];
/// let right = [[0.5, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0]];
/// assert_eq!(hole_kind(ray, &[left, right]), HoleKind::Crack);
/// // ...and one of them alone: the ray passes its rim.
/// assert_eq!(hole_kind(ray, &[left]), HoleKind::Graze);
/// ```
pub fn hole_kind(ray: RayCoords, touched: &[TriangleCoords]) -> HoleKind {
    hole::hole_kind_streaming(ray, || touched.iter().copied())
}

/// The exact verdict of a triangle input under the conventions (`cull`,
/// and `tmin_open` on the result).
pub(crate) fn exact_under<F: Real>(
    input: &super::TriangleInputOf<F>,
    c: &super::Conventions,
) -> super::ExactVerdict {
    super::open_at_tmin(exact_verdict(input, c.cull), input.interval.tmin(), c)
}

/// The robust verdict of an f32 triangle input under the conventions.
#[inline]
pub(crate) fn robust_under(input: &super::TriangleInput, c: &super::Conventions) -> super::Robust {
    super::open_at_tmin_robust(robust_f32(input, c.cull), input.interval.tmin(), c, || {
        exact_verdict(input, c.cull)
    })
}

/// The robust verdict with `t` the nearest f64, under the conventions.
pub(crate) fn robust64_under(
    input: &super::TriangleInput,
    c: &super::Conventions,
) -> RobustOf<f64> {
    let r = robust::<f64>(&query_of(input, c.cull)).expect("f32 inputs always fit the exact stage");
    super::open_at_tmin_robust(r, input.interval.tmin(), c, || exact_verdict(input, c.cull))
}

/// What the two triangle tests (barycentric and Plücker) share: `core`,
/// the [`super::Test`] items (one input, one robust form); `capabilities T`,
/// the capability traits of `T` (one case schema, one set of classes, one
/// margin, one fuzz input).
macro_rules! triangle_test_items {
    (core) => {
        type Input<F: Real> = TriangleInputOf<F>;
        const CONVENTIONS: &'static [super::Convention] = super::TRIANGLE_CONVENTIONS;

        fn map<F: Real, G: Real>(
            i: &TriangleInputOf<F>,
            pos: &dyn Fn(F) -> G,
            dir: &dyn Fn(F) -> G,
        ) -> Option<TriangleInputOf<G>> {
            i.map(pos, dir)
        }
        fn probe<F: Real>(i: &TriangleInputOf<F>) -> super::Probe<F> {
            super::ray_probe(&i.ray, &i.interval)
        }
        fn with_probe<F: Real>(
            i: &TriangleInputOf<F>,
            p: super::Probe<F>,
        ) -> Option<TriangleInputOf<F>> {
            i.with_probe(p)
        }
        fn exact<F: Real>(input: &TriangleInputOf<F>, c: &Conventions) -> ExactVerdict {
            super::triangle::exact_under(input, c)
        }
        fn robust(input: &TriangleInput, c: &Conventions) -> crate::query::Robust {
            super::triangle::robust_under(input, c)
        }
        fn robust64(input: &TriangleInput, c: &Conventions) -> crate::query::RobustOf<f64> {
            super::triangle::robust64_under(input, c)
        }
        #[cfg(feature = "rug")]
        fn reference<F: Real>(input: &TriangleInputOf<F>, c: &Conventions) -> ExactVerdict {
            super::open_at_tmin(reference_of(input, c.cull), input.interval.tmin(), c)
        }
    };
    (capabilities $ty:ident) => {
        impl super::CaseFields for $ty {
            const FIELDS: &'static [&'static str] = TriangleInput::FIELDS;
            fn read<F: Real>(
                fields: &crate::fields::Fields,
            ) -> Result<TriangleInputOf<F>, crate::fields::CaseError> {
                TriangleInputOf::read(fields)
            }
            fn write<F: Real>(
                i: &TriangleInputOf<F>,
                m: &mut serde_json::Map<String, serde_json::Value>,
            ) {
                i.write(m)
            }
        }

        impl super::Classes for $ty {
            fn classes() -> &'static [crate::classes::Class<TriangleInput>] {
                super::triangle::classes::TRIANGLE
            }
            const F64_BASES: &'static [(&'static str, &'static str)] = super::triangle::F64_BASES;
            const AROUND: &'static [(&'static str, &'static str)] = super::triangle::AROUND;
        }

        impl super::Oracles for $ty {
            #[cfg(feature = "rug")]
            fn margin(i: &TriangleInput) -> f64 {
                super::triangle::margin::triangle_margin(i)
            }
            const BOUNDARY: &'static [super::Location] =
                &[super::Location::Edge, super::Location::Vertex];
            #[cfg(feature = "rug")]
            fn reference_and_margin(
                i: &TriangleInput,
                robust: &crate::query::Robust,
            ) -> (crate::query::Robust, f64) {
                let on_boundary = robust.location.is_some_and(|l| Self::BOUNDARY.contains(&l));
                super::triangle::margin::triangle_reference_and_margin(i, on_boundary)
            }
        }

        impl super::FuzzInput for $ty {
            #[cfg(feature = "fuzz")]
            fn fuzz_input(
                u: &mut arbitrary::Unstructured<'_>,
            ) -> arbitrary::Result<Option<(TriangleInput, bool)>> {
                use arbitrary::Arbitrary;
                Ok(super::triangle::fuzz::triangle_input(
                    super::triangle::fuzz::TriangleFuzz::arbitrary(u)?,
                )
                .map(|i| (i, false)))
            }
        }
    };
}
pub(crate) use triangle_test_items;

/// The f64-only classes of the triangle tests and their f32 bases.
pub(crate) const F64_BASES: &[(&str, &str)] = &[
    ("near_boundary_f64", "vertex"),
    ("far_offset_f64", "edge"),
    ("huge_tiny_f64", "random"),
];

/// What the triangle tests' maps are drawn around.
pub(crate) const AROUND: &[(&str, &str)] = &[("edge", "mesh_edge"), ("vertex", "mesh_fan")];

/// The face test a triangle form makes in its precision `F`:
/// `D · ((b − a) × (c − a)) < 0` computed in `F` (front), and whether its
/// error bound guarantees that sign. Each of the six terms `Dᵢ Eⱼ Gₖ`
/// passes seven roundings (the two edge differences, the product and
/// difference of the cross product, the product with `Dᵢ`, two sums), so
/// the computed value is within `γ₇` of the permanent (plus underflow
/// slack; no bound where a partial product may be subnormal).
pub(crate) fn front_face_of<F: Real>(input: &super::TriangleInputOf<F>) -> (bool, bool) {
    use crate::arith::Vec3Like;
    use crate::arith::real::v3_f64;
    use crate::bound::{cross_products_normal_of, permanent3, sum_of_products_of};
    let [a, b, c] = input.triangle.vertices();
    let (e1, e2) = (b - a, c - a);
    let d = input.ray.dir();
    let dn = d.dot(e1.cross(e2));
    let (df, ef, gf) = (v3_f64::<F>(d), v3_f64::<F>(e1), v3_f64::<F>(e2));
    let sure = cross_products_normal_of::<F>(ef, gf)
        && sum_of_products_of::<F>(dn, permanent3(df, ef, gf), 7, 12)
            .and_then(|r| r.sign())
            .is_some_and(|s| s != 0);
    (dn < F::ZERO, sure)
}

/// [`front_face_of`] in f32.
pub(crate) fn front_face(input: &super::TriangleInput) -> (bool, bool) {
    front_face_of(input)
}

/// [`front_face_of`] in f64, on the f32 input converted exactly.
pub(crate) fn front_face_f64(input: &super::TriangleInput) -> (bool, bool) {
    front_face_of(&input.to_precision::<f64>())
}

/// The solution of the system, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum Solve<T> {
    /// `|A| ≠ 0`: the unique solution.
    Solved {
        /// `|A| = det[a−b, a−c, D]` (`= D · n`, negative on the front face).
        det: T,
        /// Weight of `b`.
        beta: T,
        /// Weight of `c`.
        gamma: T,
        /// Ray parameter.
        t: T,
    },
    /// `|A| = 0` with a non-degenerate triangle.
    Parallel,
    /// The triangle has zero area.
    Degenerate,
}

pub mod batch;
/// The generator classes.
pub mod classes;
#[cfg(feature = "fuzz")]
pub(crate) mod fuzz;
pub mod hole;
/// The margin (how far from the decision's boundary).
#[cfg(feature = "rug")]
pub mod margin;
/// The rug reference of the triangle tests: Cramer's rule over rationals.
#[cfg(feature = "rug")]
pub mod reference;

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether the filter decides `q` itself (and does not hand it to the
    /// exact stage).
    fn filter_decides(q: &Coords) -> bool {
        matches!(filter::<f32>(q), Filtered::Done(_))
    }

    /// The unit right triangle in `z = 0`, met along `dir` from `origin`.
    fn unit_triangle(origin: [f32; 3], dir: [f32; 3], [tmin, tmax]: [f64; 2]) -> Coords {
        Coords {
            origin: origin.map(f64::from),
            dir: dir.map(f64::from),
            vertices: [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            tmin,
            tmax,
            cull: Cull::None,
        }
    }

    /// The bounds as the module doc states them, to first order in the
    /// unit roundoff `u` (`γₙ = n u + O(u²)`), written here apart from the
    /// constants the filter uses: seven roundings of six terms for an edge
    /// function, eight for the volume, two for the sum of three.
    const U: f64 = f64::EPSILON / 2.0;
    const STATED_E: f64 = 6.0 * 7.0 * U;
    const STATED_V: f64 = 6.0 * 8.0 * U;

    /// The computed edge functions, `M` and `|D|∞` of a query.
    fn computed(q: &Coords) -> ([f64; 3], f64, f64) {
        let ([a, b, c], _, e) = edge_functions(q.origin, q.dir, q.vertices);
        let m = crate::arith::filter::max_abs(&[a, b, c]);
        let md = q.dir.iter().fold(0.0f64, |x, d| x.max(d.abs()));
        (e, m, md)
    }

    #[test]
    fn the_filter_constants_are_the_stated_bounds() {
        for (constant, stated) in [(E_BOUND, STATED_E), (V_BOUND, STATED_V)] {
            assert!(
                constant >= stated && constant < stated * (1.0 + 1e-12),
                "{constant} against the stated {stated}"
            );
        }
    }

    /// The filter's bounds tested at the bound, as Shewchuk's predicates
    /// are: a value its stated bound cannot certify goes to the exact
    /// stage, one just past the bound is decided by the filter. A bound
    /// halved certifies the first and fails here.
    #[test]
    fn an_edge_function_just_inside_its_bound_goes_to_the_exact_stage() {
        // From (0.25, y, -1) along +z: A = (-0.25, -y, 1), B = (0.75, -y, 1),
        // C = (-0.25, 1 - y, 1); the edge function of ab is
        // D · (A × B) = 0.25 y + 0.75 y = y, computed exactly, and
        // M = |D| = 1: its stated bound is 42 u.
        for (scale, decided) in [(0.6, false), (0.95, false), (1.05, true), (1.5, true)] {
            let y = (scale * STATED_E) as f32;
            let q = unit_triangle([0.25, y, -1.0], [0.0, 0.0, 1.0], [0.0, f64::INFINITY]);
            let (e, m, md) = computed(&q);
            assert_eq!((e[2], m, md), (f64::from(y), 1.0, 1.0), "as constructed");
            assert_eq!(filter_decides(&q), decided, "y = {scale} · 42 u: {q:?}");
            // Either way the verdict is the exact stage's: a hit inside.
            let (exact, _) = robust_exact::<f32>(&q, false).unwrap();
            assert_eq!(robust::<f32>(&q).unwrap(), exact);
            assert!(exact.hit && exact.location == Some(Location::Interior));
        }
    }

    #[test]
    fn a_sum_within_twice_its_bound_goes_to_the_exact_stage() {
        // Along (1, 0, δ), δ tiny, from (-0.25, 0.25, -δ/2): the ray meets
        // the triangle at t = 1/2 at (0.25, 0.25), and the edge functions
        // sum to δ. Past its bound `sb = 3 · 42 u |D| M² + 2 u Σ|e|` the
        // sum's sign is certain, but `1/sum` still carries a relative error
        // up to `sb / |sum|`, which the filter's `t` bound takes as at most
        // 1/2: a sum below `2 sb` goes to the exact stage, one above is
        // decided by the filter. The interval [-10, -5] lies behind the
        // ray: past `2 sb` the filter's `t` bound makes the miss certain;
        // below it that bound no longer holds (the true `t` could be any
        // multiple of `t̂` up to `s̃ / (s̃ - sb)`), and a filter that took
        // the miss from it would decide what it cannot know.
        for (scale, decided) in [(1.5, false), (1.9, false), (2.1, true), (3.0, true)] {
            let mut delta = 0.0f32;
            let mut sb = 0.0;
            // δ = scale · sb, where sb itself depends (slightly) on δ.
            for _ in 0..4 {
                let q = unit_triangle(
                    [-0.25, 0.25, -delta / 2.0],
                    [1.0, 0.0, delta],
                    [-10.0, -5.0],
                );
                let (e, m, md) = computed(&q);
                sb = 3.0 * STATED_E * md * m * m + 2.0 * U * e.iter().map(|x| x.abs()).sum::<f64>();
                delta = (scale * sb) as f32;
            }
            let q = unit_triangle(
                [-0.25, 0.25, -delta / 2.0],
                [1.0, 0.0, delta],
                [-10.0, -5.0],
            );
            let (e, _, _) = computed(&q);
            let sum = e[0] + e[1] + e[2];
            assert!(
                sum > sb,
                "the sum's sign is certain at {scale}: {sum} vs {sb}"
            );
            assert_eq!(
                sum > 2.0 * sb,
                decided,
                "sum {sum} against 2 sb = {}",
                2.0 * sb
            );
            assert_eq!(filter_decides(&q), decided, "sum = {scale} sb: {q:?}");
            let (exact, _) = robust_exact::<f32>(&q, false).unwrap();
            assert_eq!(robust::<f32>(&q).unwrap(), exact);
            assert!(!exact.hit, "t = 1/2 is outside [-10, -5]: {exact:?}");
        }
    }

    #[test]
    fn a_t_within_its_bound_of_tmax_goes_to_the_exact_stage() {
        // Straight down onto the interior at t = 1 (sum = 1, V = 1, M = 1):
        // the filter's t carries `err = (vb + sb)(1 + 2 sb) + 3u`, `vb` the
        // volume's bound 48 u, `sb` the sum's 3 · 42 u + 2 u. A tmax within
        // err below 1 cannot be decided by the filter; one farther is a
        // certain miss.
        let q = unit_triangle([0.25, 0.25, -1.0], [0.0, 0.0, 1.0], [0.0, f64::INFINITY]);
        let (e, m, _) = computed(&q);
        assert_eq!((e[0] + e[1] + e[2], m), (1.0, 1.0));
        let sb = 3.0 * STATED_E + 2.0 * U;
        let err = (STATED_V + sb) * (1.0 + 2.0 * sb) + 3.0 * U;
        for (scale, decided) in [(0.9, false), (0.97, false), (1.03, true), (1.5, true)] {
            let q = Coords {
                tmax: 1.0 - scale * err,
                ..q
            };
            assert_eq!(filter_decides(&q), decided, "tmax = 1 - {scale} err");
            let (exact, _) = robust_exact::<f32>(&q, false).unwrap();
            assert!(!exact.hit, "beyond tmax: {exact:?}");
            assert_eq!(robust::<f32>(&q).unwrap(), exact);
        }
    }

    /// A triangle of size 2^-60 in the plane `z = z`, met by a ray from the
    /// origin along (0, 0, 2^1020) at the exact `t = z · 2^-1020`: for
    /// `|z| ≤ 2^-54`, at or below the least f64. The filter's bound for `t`
    /// was relative only (and underflowed to 0 with `t̂`), so whatever `t̂`
    /// rounded to was taken as exact.
    fn plane_hit_near_the_least_f64(z: f64, tmin: f64) -> Coords {
        let s = 2f64.powi(-60);
        Coords {
            origin: [0.0; 3],
            dir: [0.0, 0.0, 2f64.powi(1020)],
            vertices: [[-s, -s, z], [s, -s, z], [0.0, s, z]],
            tmin,
            tmax: f64::INFINITY,
            cull: Cull::None,
        }
    }

    #[test]
    fn a_plane_hit_near_the_least_f64_is_decided_by_its_exact_t() {
        let least = f64::from_bits(1);
        let two = || num_bigint::BigUint::from(1u32);
        // t = 3 · 2^-1076 = 0.75 · least: t̂ rounds to `least`, yet the
        // exact t is below tmin = least: a miss (the filter hit).
        let q = plane_hit_near_the_least_f64(3.0 * 2f64.powi(-56), least);
        let (decided, _) = robust_exact::<f64>(&q, false).unwrap();
        assert!(!decided.hit, "{decided:?}");
        assert_eq!(robust::<f64>(&q).unwrap(), decided);
        assert!(!robust::<f32>(&q).unwrap().hit);
        // From tmin = 0 it is a hit, at the t that rounds to `least`.
        let q = plane_hit_near_the_least_f64(3.0 * 2f64.powi(-56), 0.0);
        let (decided, t) = robust_exact::<f64>(&q, true).unwrap();
        assert!(decided.hit && decided.t == Some(least), "{decided:?}");
        assert_eq!(t.unwrap().to_string(), format!("3/{}", two() << 1076));
        assert_eq!(robust::<f64>(&q).unwrap(), decided);
        assert_eq!(robust::<f32>(&q).unwrap().t, Some(0.0));
        // Behind the origin by 2^-1080: a miss, as in front a hit at +0.
        for (z, hit) in [(-2f64.powi(-60), false), (2f64.powi(-60), true)] {
            let q = plane_hit_near_the_least_f64(z, 0.0);
            let (decided, _) = robust_exact::<f64>(&q, false).unwrap();
            assert_eq!(decided.hit, hit, "{decided:?}");
            assert_eq!(robust::<f64>(&q).unwrap(), decided);
        }
    }
}
