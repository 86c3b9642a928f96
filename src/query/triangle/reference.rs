//! The statement in rationals: Cramer's rule over integers and `rug`
//! rationals (the rug reference every form and the robust form are checked
//! against), and its verdict under the conventions.

use super::Solve;
use crate::arith::{Fraction, Real};
use crate::exact::{ZVec3, cross3i, dot3i, dyadic_integers, interval_of, sub3i};
use crate::query::{Cull, ExactVerdict, Location, TriangleInput, TriangleInputOf, in_interval};
use rug::{Integer, Rational};

/// An exact hit.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactHit {
    /// The ray parameter.
    pub t: Rational,
    /// Weight of `b`.
    pub beta: Rational,
    /// Weight of `c`.
    pub gamma: Rational,
    /// Interior, edge or vertex.
    pub location: Location,
}

/// `u · (v × w)`: the determinant of the columns `u, v, w`.
fn det(u: &ZVec3, v: &ZVec3, w: &ZVec3) -> Integer {
    dot3i(u, &cross3i(v, w))
}

/// Cramer's rule in integers: the determinant `|A|` and the numerators of
/// `β`, `γ` and `t` (each `|Aᵢ| / |A|`), every one over the coordinates'
/// common power of two `2^e` (see [`reference_solve`]), and `e`; with
/// `α|A| = |A| − β|A| − γ|A|`, which the verdict and the margin both need.
struct Numerators {
    det: Integer,
    beta: Integer,
    gamma: Integer,
    alpha: Integer,
    t: Integer,
    e: i32,
}

/// Why the system has no unique solution: `|A| = 0`.
#[derive(Clone, Copy)]
enum Singular {
    /// The triangle has zero area.
    Degenerate,
    /// The ray is parallel to the triangle's plane.
    Parallel,
}

impl Singular {
    fn solve(self) -> Solve<Rational> {
        match self {
            Singular::Degenerate => Solve::Degenerate,
            Singular::Parallel => Solve::Parallel,
        }
    }
}

/// The system's determinants (the rug reference's one computation), or
/// why it has no unique solution.
fn numerators<F: Real>(input: &TriangleInputOf<F>) -> Result<Numerators, Singular> {
    let [a, b, c] = input
        .triangle
        .vertices()
        .map(|v| crate::arith::real::v3_f64::<F>(v));
    let o = crate::arith::real::v3_f64::<F>(input.ray.origin());
    let d = crate::arith::real::v3_f64::<F>(input.ray.dir());
    let (x, e) = dyadic_integers([
        a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], o[0], o[1], o[2], d[0], d[1], d[2],
    ]);
    let [a0, a1, a2, b0, b1, b2, c0, c1, c2, o0, o1, o2, d0, d1, d2] = x;
    let (a, b, c) = ([a0, a1, a2], [b0, b1, b2], [c0, c1, c2]);
    let (o, d) = ([o0, o1, o2], [d0, d1, d2]);
    let ab = sub3i(&a, &b);
    let ac = sub3i(&a, &c);
    let ao = sub3i(&a, &o);
    let ac_x_d = cross3i(&ac, &d);
    let det_a = dot3i(&ab, &ac_x_d);
    if det_a.is_zero() {
        return Err(if cross3i(&ab, &ac).iter().all(|x| x.is_zero()) {
            Singular::Degenerate
        } else {
            Singular::Parallel
        });
    }
    let beta = dot3i(&ao, &ac_x_d);
    let gamma = det(&ab, &ao, &d);
    Ok(Numerators {
        alpha: Integer::from(&det_a - &beta) - &gamma,
        beta,
        gamma,
        t: det(&ab, &ac, &ao),
        det: det_a,
        e,
    })
}

/// Solves the system exactly (the rug reference), by Cramer's rule. The
/// coordinates are dyadic, so divided by a common power of two `2^e` they
/// are integers: the four determinants are integers (scaled by `2^-3e`,
/// which cancels in each quotient), and only the quotients are rationals.
pub fn reference_solve<F: Real>(input: &TriangleInputOf<F>) -> Solve<Rational> {
    let n = match numerators(input) {
        Ok(n) => n,
        Err(why) => return why.solve(),
    };
    let beta = Rational::from((n.beta, n.det.clone()));
    let gamma = Rational::from((n.gamma, n.det.clone()));
    let t = Rational::from((n.t, n.det.clone()));
    let mut det_a = Rational::from(n.det);
    if n.e >= 0 {
        det_a <<= (3 * n.e) as u32;
    } else {
        det_a >>= (-3 * n.e) as u32;
    }
    Solve::Solved {
        det: det_a,
        beta,
        gamma,
        t,
    }
}

/// The location of the plane point with barycentrics `beta, gamma`, when it
/// is in the closed triangle.
pub fn location(beta: &Rational, gamma: &Rational) -> Option<Location> {
    let alpha = Rational::from(1) - beta - gamma;
    if beta.is_negative() || gamma.is_negative() || alpha.is_negative() {
        return None;
    }
    let zeros = [beta, gamma, &alpha].iter().filter(|x| x.is_zero()).count();
    Some(on_triangle(zeros))
}

/// Where a point of the closed triangle lies, by how many of its three
/// barycentric weights are zero.
fn on_triangle(zeros: usize) -> Location {
    match zeros {
        0 => Location::Interior,
        1 => Location::Edge,
        _ => Location::Vertex,
    }
}

/// The exact test (the rug reference): the hit, or `None` for a miss.
pub fn reference<F: Real>(input: &TriangleInputOf<F>) -> Option<ExactHit> {
    decide(reference_solve(input), input)
}

fn decide<F: Real>(solve: Solve<Rational>, input: &TriangleInputOf<F>) -> Option<ExactHit> {
    let Solve::Solved { beta, gamma, t, .. } = solve else {
        return None;
    };
    let location = location(&beta, &gamma)?;
    let (tmin, tmax) = interval_of(&input.interval);
    in_interval(&t, &tmin, &tmax).then_some(ExactHit {
        t,
        beta,
        gamma,
        location,
    })
}

/// The rug reference's verdict: the hit, or a miss located `parallel` or
/// `degenerate` when `|A| = 0`; with `cull: back`, a back face (`|A| > 0`)
/// is a miss located nowhere.
///
/// Decided as [`reference_from`] decides the solved system, with the
/// quotients left undivided: the point is in the closed triangle when
/// `β·|A|`, `γ·|A|` and `α·|A| = |A| − β·|A| − γ·|A|` all have the sign of
/// `|A|` or are zero (the same signs and zeros as `β`, `γ`, `α`), and only
/// then is `t` formed as a rational, to be compared with the interval.
/// Most triangles of a mesh are missed so, without a gcd.
pub(crate) fn reference_of<F: Real>(input: &TriangleInputOf<F>, cull: Cull) -> ExactVerdict {
    match numerators(input) {
        Ok(n) => verdict_of(&n, input, cull),
        Err(why) => reference_from(why.solve(), input, cull),
    }
}

/// [`reference_of`] and the margin ([`super::margin`]) of an f32 input
/// from one computation of the determinants: the margin's quotients as
/// `Rational::to_f64` gives them, without forming the rationals.
pub(crate) fn reference_and_margin_of(
    input: &crate::query::TriangleInput,
    cull: Cull,
) -> (ExactVerdict, f64) {
    use crate::margin::{interval_margin_of, rel_quotient};
    match numerators(input) {
        Err(why) => (reference_from(why.solve(), input, cull), 0.0),
        Ok(n) => {
            let margin = [&n.beta, &n.gamma, &n.alpha]
                .iter()
                .map(|w| rel_quotient(w, &n.det))
                .fold(f64::INFINITY, f64::min)
                .min(interval_margin_of(&n.t, &n.det, &input.interval));
            (verdict_of(&n, input, cull), margin)
        }
    }
}

/// The verdict of the solved system, from its undivided determinants.
fn verdict_of<F: Real>(n: &Numerators, input: &TriangleInputOf<F>, cull: Cull) -> ExactVerdict {
    let front_face = n.det.is_negative();
    let miss = ExactVerdict {
        front_face: Some(front_face),
        ..ExactVerdict::default()
    };
    if cull == Cull::Back && !front_face {
        return miss;
    }
    let weights = [&n.beta, &n.gamma, &n.alpha];
    let sign = n.det.cmp0();
    if weights.iter().any(|w| w.cmp0() == sign.reverse()) {
        return miss;
    }
    let location = on_triangle(weights.iter().filter(|w| w.is_zero()).count());
    let t = Rational::from((&n.t, &n.det));
    let (tmin, tmax) = interval_of(&input.interval);
    if !in_interval(&t, &tmin, &tmax) {
        return miss;
    }
    ExactVerdict {
        hit: true,
        location: Some(location),
        t: Some(Fraction::from_rug(&t)),
        front_face: Some(front_face),
        ..ExactVerdict::default()
    }
}

/// [`reference_of`] from the solved system (for callers that also need
/// the solution, as the campaign's margins do).
pub(crate) fn reference_from<F: Real>(
    solve: Solve<Rational>,
    input: &TriangleInputOf<F>,
    cull: Cull,
) -> ExactVerdict {
    let (miss_location, front_face) = match &solve {
        Solve::Parallel => (Some(Location::Parallel), None),
        Solve::Degenerate => (Some(Location::Degenerate), None),
        Solve::Solved { det, .. } => (None, Some(det.is_negative())),
    };
    let culled = cull == Cull::Back && front_face == Some(false);
    let hit = if culled { None } else { decide(solve, input) };
    ExactVerdict {
        hit: hit.is_some(),
        location: hit.as_ref().map(|h| h.location).or(miss_location),
        t: hit.map(|h| Fraction::from_rug(&h.t)),
        front_face,
        ..ExactVerdict::default()
    }
}

/// The rug reference's verdict, two-sided.
pub fn exact_verdict(input: &TriangleInput) -> ExactVerdict {
    reference_of(input, Cull::None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Query;
    use crate::harness::generate;

    /// The verdict decided from the undivided determinants is the one of
    /// the divided quotients, on every generator class (vertices, edges,
    /// parallel rays, slivers: the boundary itself) and both culls.
    #[test]
    fn the_undivided_verdict_is_the_verdict_of_the_quotients() {
        let (mut hits, mut boundary, mut culled) = (0, 0, 0);
        for class in generate::class_names("barycentric") {
            for index in 0..64 {
                let Some(g) = generate::generate("barycentric", class, 5, index) else {
                    continue;
                };
                for q in g.queries {
                    let Query::Barycentric(i) = q else {
                        unreachable!()
                    };
                    for cull in [Cull::None, Cull::Back] {
                        let fast = reference_of(&i, cull);
                        assert_eq!(
                            fast,
                            reference_from(reference_solve(&i), &i, cull),
                            "{class}/{index} under {cull:?}"
                        );
                        hits += usize::from(fast.hit);
                        boundary += usize::from(matches!(
                            fast.location,
                            Some(Location::Edge | Location::Vertex)
                        ));
                        culled += usize::from(cull == Cull::Back && fast.front_face == Some(false));
                    }
                }
            }
        }
        // The classes reach what the shortcut decides differently from a
        // division: hits on edges and vertices, and culled back faces.
        assert!(
            hits > 500 && boundary > 200 && culled > 200,
            "{hits} {boundary} {culled}"
        );
    }
}
