//! The form under study: the slides' f32 test (Newell normal, drop the
//! dominant axis, the 2D test) and its certificate.

use super::*;

/// The Newell normal `Σ vᵢ × vᵢ₊₁` in f32, summed in vertex order (the
/// order [`textbook_certified`]'s bound assumes).
pub(crate) fn newell_normal(v: &[Vec3]) -> Vec3 {
    (0..v.len()).fold(Vec3::ZERO, |n, i| n + v[i].cross(v[(i + 1) % v.len()]))
}

/// The f32 test as the slides describe it.
pub fn textbook(input: &Input) -> Answer {
    let v = input.polygon.vertices();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let mut verdict = Answer::hit_at::<f32>(None);
    let n = newell_normal(v);
    let denom = n.dot(d);
    if denom == 0.0 {
        return verdict;
    }
    let t = n.dot(v[0] - o) / denom;
    if !(t >= input.interval.tmin() && t <= input.interval.tmax()) {
        return verdict;
    }
    let p = o + t * d;
    let axis = dominant_axis(n.abs().to_array());
    let (i, j) = kept(axis);
    let c = crossing::f32_counts(Vec2::new(p[i], p[j]), v.len(), |m| {
        Vec2::new(v[m][i], v[m][j])
    });
    fill_counts(
        &mut verdict.winding,
        &mut verdict.crossings,
        input.rule,
        c,
        n[axis] < 0.0,
    );
    if input.rule.inside(&c) {
        verdict.hit = true;
        verdict.t = Some(f64::from(t));
    }
    verdict
}

/// Whether the textbook form's answer is guaranteed by its error bound.
///
/// Every component of the f32 Newell normal is a sum of `2m` products for
/// `m` vertices, each through a product, a difference and at most `m − 1`
/// sums: within `γ(m + 1)` of its permanent. `n · D` and `n · (v₀ − R)`
/// add the dot products' roundings (`γ(3)`, `γ(4)` with the difference) and
/// carry the normal's error; their quotient encloses `t`, decided against
/// `[tmin, tmax]` after the division's own rounding. On a hit, the f32 point
/// `R + t̂ D` is within `u(|p| + |t̂ D|) + |t̂ − t| |D|` of the exact one per
/// component; the dominant axis must be the same for every normal in its
/// enclosure (so a tilted plane with equal `|nₖ|` is never certified), and
/// the 2D count is certified by `crossing::f32_certified_near` for the
/// point's enclosure.
pub fn textbook_certified(input: &Input) -> bool {
    let v = input.polygon.vertices();
    let m = v.len();
    let (o, d) = (input.ray.origin(), input.ray.dir());
    let n = newell_normal(v);
    let mut perm = [0.0f64; 3];
    for k in 0..m {
        let (a, b) = (f64x3(v[k]), f64x3(v[(k + 1) % m]));
        for (c, p) in perm.iter_mut().enumerate() {
            let (i, j) = ((c + 1) % 3, (c + 2) % 3);
            *p += (a[i] * b[j]).abs() + (a[j] * b[i]).abs();
        }
    }
    let limit = f64::from(f32::MAX);
    if !n.is_finite() || perm.iter().any(|p| *p > limit) {
        return false;
    }
    let mu = m as u32;
    let e = perm.map(|p| gamma32(mu + 1) * p * (1.0 + F64_SLACK) + 2.0 * f64::from(mu) * UNDERFLOW);
    let (fnv, fd) = (f64x3(n), f64x3(d));
    let w = v[0] - o;
    let fw = f64x3(w);
    let dot_bound = |x: [f64; 3], rounds: u32| {
        (0..3)
            .map(|k| {
                gamma32(rounds) * (fnv[k] * x[k]).abs() + e[k] * x[k].abs() * (1.0 + 2.0 * U32)
            })
            .sum::<f64>()
            + 3.0 * UNDERFLOW
    };
    let (denom, num) = (n.dot(d), n.dot(w));
    let (Some(den), Some(numr)) = (
        Range::around(f64::from(denom), dot_bound(fd, 3)),
        Range::around(f64::from(num), dot_bound(fw, 4)),
    ) else {
        return false;
    };
    let Some(t) = numr.div(&den) else {
        return false;
    };
    let tc = t.with_rounding(1);
    match tc.within(&input.interval) {
        Some(false) => return true,
        None => return false,
        Some(true) => {}
    }
    let tf = num / denom;
    let p = o + tf * d;
    if !tf.is_finite() || !p.is_finite() {
        return false;
    }
    // t̂ and the true t both lie in tc, which includes the division's
    // relative rounding and its absolute underflow step (a subnormal t̂ is
    // off by up to 2^-150, which |D| then scales).
    let t_err = tc.hi - tc.lo;
    let fp = f64x3(p);
    let r = |k: usize| {
        2.0 * U32 * (fp[k].abs() + (f64::from(tf) * fd[k]).abs())
            + t_err * fd[k].abs()
            + 2.0 * UNDERFLOW
    };
    let axis = dominant_axis(n.abs().to_array());
    let low = fnv[axis].abs() - e[axis];
    if low <= 0.0 || (0..3).any(|j| j != axis && fnv[j].abs() + e[j] >= low) {
        return false;
    }
    let (i, j) = kept(axis);
    crossing::f32_certified_near(Vec2::new(p[i], p[j]), [r(i), r(j)], m, |q| {
        Vec2::new(v[q][i], v[q][j])
    })
}
