//! The rug reference of the crossing rules and the independent oracles
//! the fast paths are checked against (the perturbed point, the 2D
//! cross-checks); feature `rug`.

use super::*;

/// Counts crossings exactly for `p` against the closed polygon `vertices`
/// under the tie rule `tie` (the rug reference), over rationals or, for
/// dyadic inputs over a common denominator, integers.
pub(crate) fn reference_counts<T: RugNum>(
    p: &[T; 2],
    vertices: &[[T; 2]],
    tie: Tie,
) -> ExactCounts {
    let n = vertices.len();
    let right_up = tie == Tie::RightUp;
    let mut counts = Counts {
        crossings: 0,
        winding: 0,
    };
    let mut on_boundary = false;
    let mut at_vertex = false;
    for i in 0..n {
        let a = &vertices[i];
        let b = &vertices[(i + 1) % n];
        let o = orient2_of(p, a, b);
        if a == p {
            at_vertex = true;
        }
        if o.sign() == Ordering::Equal && within(&a[0], &b[0], &p[0]) && within(&a[1], &b[1], &p[1])
        {
            on_boundary = true;
        }
        let (a_above, b_above) = if right_up {
            (a[1] > p[1], b[1] > p[1])
        } else {
            (a[1] >= p[1], b[1] >= p[1])
        };
        if a_above == b_above {
            continue;
        }
        let sign = o.sign();
        let on_edge_counts = !right_up;
        if b_above && (sign == Ordering::Greater || (sign == Ordering::Equal && on_edge_counts)) {
            counts.crossings += 1;
            counts.winding += 1;
        } else if a_above && (sign == Ordering::Less || (sign == Ordering::Equal && on_edge_counts))
        {
            counts.crossings += 1;
            counts.winding -= 1;
        }
    }
    ExactCounts {
        counts,
        on_boundary,
        at_vertex,
    }
}

/// An independent oracle for the tie rules: the counts of the point
/// `p' = p + s(δ, ε)` (`s = −1` for `left_down`, `+1` for `right_up`) for
/// explicit rationals `δ` and `ε` small enough that no vertex height lies
/// between `p.y` and `p'.y` and no intersection moves across `p'.x`,
/// decided with strict comparisons only (nothing is tied at `p'`). The
/// symbolic rules of [`reference_counts`] claim to be exactly this
/// perturbation, so the two must agree everywhere, on the boundary too.
/// Returns `None` if a tie appears at `p'` anyway (which would mean `δ`,
/// `ε` were chosen too large).
pub(crate) fn perturbed_counts(p: &QVec2, vertices: &[QVec2], tie: Tie) -> Option<Counts> {
    let n = vertices.len();
    let edges = || (0..n).map(|i| (&vertices[i], &vertices[(i + 1) % n]));
    // ε below the smallest distance from p.y to another vertex height.
    let mut gap_y: Option<Rational> = None;
    for v in vertices {
        if v[1] != p[1] {
            let d = Rational::from(&p[1] - &v[1]).abs();
            if gap_y.as_ref().is_none_or(|g| d < *g) {
                gap_y = Some(d);
            }
        }
    }
    // For each non-horizontal edge spanning the line y = p.y: the gap
    // g = x − p.x of its intersection and its slope dx/dy.
    let mut min_g: Option<Rational> = None;
    let mut max_s = Rational::new();
    for (a, b) in edges() {
        let (lo, hi) = if a[1] <= b[1] { (a, b) } else { (b, a) };
        if a[1] == b[1] || lo[1] > p[1] || hi[1] < p[1] {
            continue;
        }
        let dy = Rational::from(&b[1] - &a[1]);
        let s = Rational::from(&b[0] - &a[0]) / &dy;
        let g = orient2(p, a, b) / &dy;
        if !g.is_zero() {
            let g = g.abs();
            if min_g.as_ref().is_none_or(|m| g < *m) {
                min_g = Some(g);
            }
        }
        let s = s.abs();
        if s > max_s {
            max_s = s;
        }
    }
    let one = Rational::from(1);
    let delta = min_g.clone().map_or(one.clone(), |g| g / 4);
    let damp = Rational::from(&max_s + &one) * 4;
    let mut eps = Rational::from(&delta / &damp);
    if let Some(g) = min_g {
        eps = eps.min(g / &damp);
    }
    if let Some(g) = gap_y {
        eps = eps.min(g / 2);
    }
    let (y, x) = if tie == Tie::RightUp {
        (Rational::from(&p[1] + &eps), Rational::from(&p[0] + &delta))
    } else {
        (Rational::from(&p[1] - &eps), Rational::from(&p[0] - &delta))
    };
    let mut counts = Counts {
        crossings: 0,
        winding: 0,
    };
    for (a, b) in edges() {
        if a[1] == y || b[1] == y {
            return None;
        }
        let (a_above, b_above) = (a[1] > y, b[1] > y);
        if a_above == b_above {
            continue;
        }
        let xi = Rational::from(&y - &a[1]) * Rational::from(&b[0] - &a[0])
            / Rational::from(&b[1] - &a[1])
            + &a[0];
        match xi.cmp(&x) {
            Ordering::Equal => return None,
            Ordering::Greater => {
                counts.crossings += 1;
                counts.winding += if b_above { 1 } else { -1 };
            }
            Ordering::Less => {}
        }
    }
    Some(counts)
}

pub(super) fn within<T: Ord>(a: &T, b: &T, x: &T) -> bool {
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    lo <= x && x <= hi
}

/// Exact crossing counts for a point query (the rug reference, default tie rule).
pub fn reference(input: &PointInput) -> Counts {
    reference_full(input, Tie::LeftDown).counts
}

/// Exact crossing counts plus the boundary facts (the rug reference), in
/// integers over the coordinates' common power-of-two denominator.
pub fn reference_full<F: Real>(input: &PointInputOf<F>, tie: Tie) -> ExactCounts {
    let v = input.polygon().vertices();
    let mut values = Vec::with_capacity(2 * v.len() + 2);
    values.extend(crate::arith::real::v2_f64::<F>(input.point()));
    for &q in v {
        values.extend(crate::arith::real::v2_f64::<F>(q));
    }
    let ints = crate::exact::dyadic_integer_vec(&values);
    let p = [ints[0].clone(), ints[1].clone()];
    let vertices: Vec<[rug::Integer; 2]> = ints[2..]
        .chunks(2)
        .map(|c| [c[0].clone(), c[1].clone()])
        .collect();
    reference_counts(&p, &vertices, tie)
}

/// The independent oracles of the 2D tests, on one input: crossing parity
/// against winding parity (and, on a simple polygon, against `winding ≠
/// 0`), the tie rules against an explicitly perturbed point, and off the
/// boundary the `+x` ray against the `+y` ray. Any message is a bug.
pub(crate) fn oracle_checks(i: &PointInput, simple: bool) -> Vec<String> {
    let mut problems = Vec::new();
    let e = reference_full(i, Tie::LeftDown);
    let c = e.counts;
    if c.crossings % 2 != c.winding.rem_euclid(2) as u64 {
        problems.push(format!(
            "crossing parity {} != winding parity {}",
            c.crossings, c.winding
        ));
    }
    let p = crate::exact::q2(i.point());
    let v: Vec<crate::exact::QVec2> = i
        .polygon()
        .vertices()
        .iter()
        .map(|&v| crate::exact::q2(v))
        .collect();
    for tie in [Tie::LeftDown, Tie::RightUp] {
        let rules = reference_counts(&p, &v, tie).counts;
        let perturbed = perturbed_counts(&p, &v, tie);
        if perturbed != Some(rules) {
            problems.push(format!(
                "the {tie:?} tie rules give {} crossings (winding {}), the explicitly perturbed point {:?}",
                rules.crossings, rules.winding, perturbed
            ));
        }
    }
    if simple && (c.crossings % 2 == 1) != (c.winding != 0) {
        problems.push(format!(
            "simple polygon: crossings {} but winding {}",
            c.crossings, c.winding
        ));
    }
    if !e.on_boundary {
        // Off the boundary the answer cannot depend on the ray's
        // direction: cast towards +y instead (swap the axes, which
        // reverses orientation) and compare.
        let swap = |v: Vec2| Vec2::new(v.y, v.x);
        let polygon =
            crate::geom::Polygon2::new(i.polygon().vertices().iter().map(|&v| swap(v)).collect());
        let transposed = polygon
            .and_then(|p| PointInput::new(swap(i.point()), p))
            .expect("swapping keeps the input valid");
        let t = reference(&transposed);
        if t.winding != -c.winding || t.crossings % 2 != c.crossings % 2 {
            problems.push(format!(
                "ray towards +x gives winding {} ({} crossings), towards +y {} ({})",
                c.winding, c.crossings, -t.winding, t.crossings
            ));
        }
    }
    problems
}
