//! The margin of a ray–triangle input (see [`crate::margin`]): how far it is
//! from the boundary of its decision, exactly, in units of one f32 rounding.

use super::reference as barycentric;

/// The margin of a ray–triangle input.
pub(crate) fn triangle_margin(i: &crate::query::TriangleInput) -> f64 {
    barycentric::reference_and_margin_of(i, crate::query::Cull::None).1
}

/// The margin of a ray–triangle input from its rug solution `solve`: the
/// rational form [`triangle_margin`] is checked against.
#[cfg(test)]
pub(crate) fn triangle_margin_of(
    solve: &super::Solve<rug::Rational>,
    i: &crate::query::TriangleInput,
) -> f64 {
    use crate::margin::{interval_margin, rel};
    use rug::Rational;
    match solve {
        super::Solve::Solved { beta, gamma, t, .. } => {
            let alpha = Rational::from(1) - beta - gamma;
            let bary = [beta, gamma, &alpha]
                .iter()
                .map(|x| rel(x, 1.0))
                .fold(f64::INFINITY, f64::min);
            bary.min(interval_margin(t, &i.interval))
        }
        _ => 0.0,
    }
}

/// [`reference_and_margin`] of a ray–triangle input: one rug solve gives
/// both. For a Plücker query the reference decision is Cramer's (the same
/// statement, the cheaper rug formula; the full cross-checks compare both
/// references).
pub(crate) fn triangle_reference_and_margin(
    i: &crate::query::TriangleInput,
    on_boundary: bool,
) -> (crate::query::Robust, f64) {
    let (verdict, margin) = barycentric::reference_and_margin_of(i, crate::query::Cull::None);
    (verdict.rounded(), if on_boundary { 0.0 } else { margin })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Query;
    use crate::harness::generate;

    /// The margin from the undivided determinants is the rational one, bit
    /// for bit, on every triangle class (tiny and huge coordinates, rays
    /// through vertices and edges, the ends of the interval).
    #[test]
    fn the_margin_without_rationals_is_the_rational_margin() {
        let mut finite = 0;
        for class in generate::class_names("barycentric") {
            for index in 0..256 {
                let Some(g) = generate::generate("barycentric", class, 9, index) else {
                    continue;
                };
                for q in g.queries {
                    let Query::Barycentric(i) = q else {
                        unreachable!()
                    };
                    let rational = triangle_margin_of(&barycentric::reference_solve(&i), &i);
                    let fast = triangle_margin(&i);
                    assert_eq!(
                        fast.to_bits(),
                        rational.to_bits(),
                        "{class}/{index}: {fast} vs {rational}"
                    );
                    finite += usize::from(rational.is_finite() && rational > 0.0);
                }
            }
        }
        assert!(finite > 1000, "{finite}");
    }

    /// `quotient_f64` is `Rational::to_f64` of the reduced quotient.
    #[test]
    fn the_quotient_truncates_as_the_rational_conversion_does() {
        use rug::Integer;
        let mut rng = crate::classes::Rng::for_case(3, "margin", "quotient", 0);
        for k in 0..20_000 {
            let bits = |rng: &mut crate::classes::Rng| rng.int(1, 300) as u32;
            let mut n = Integer::from(1) << bits(&mut rng);
            n -= Integer::from(rng.int(0, 1 << 40)) * (k % 7 + 1);
            let d = (Integer::from(3) << bits(&mut rng)) + rng.int(1, 1 << 30);
            let n = if rng.coin() { -n } else { n };
            let d = if rng.coin() { -d } else { d };
            let expected = rug::Rational::from((n.clone(), d.clone())).to_f64();
            assert_eq!(
                crate::margin::quotient_f64(&n, &d).to_bits(),
                expected.to_bits(),
                "{n} / {d}"
            );
        }
    }
}
