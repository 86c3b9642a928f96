//! The margin of a ray–triangle input (see [`crate::margin`]): how far it is
//! from the boundary of its decision, exactly, in units of one f32 rounding.

use super::reference as barycentric;
use crate::margin::{interval_margin, rel};
use rug::Rational;

/// The margin of a ray–triangle input.
pub(crate) fn triangle_margin(i: &crate::query::TriangleInput) -> f64 {
    triangle_margin_of(&barycentric::reference_solve(i), i)
}

/// The margin of a ray–triangle input from its rug solution `solve`.
pub(crate) fn triangle_margin_of(
    solve: &super::Solve<Rational>,
    i: &crate::query::TriangleInput,
) -> f64 {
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
    let solve = barycentric::reference_solve(i);
    let m = if on_boundary {
        0.0
    } else {
        triangle_margin_of(&solve, i)
    };
    (
        barycentric::reference_from(solve, i, crate::query::Cull::None).rounded(),
        m,
    )
}
