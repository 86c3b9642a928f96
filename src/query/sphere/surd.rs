//! The rug reference's numbers: `a + b√d` with rational parts, compared
//! and rounded exactly (the independent oracle of the sphere test).

use crate::exact::{q, round_to_f32};
use rug::{Integer, Rational};
use std::cmp::Ordering;

/// The real number `a + b·√d` with rational `a`, `b` and `d ≥ 0`.
///
/// Comparisons ([`Ord`], [`PartialEq`]) are by **value**, decided exactly:
/// `Surd::rational(2) == Surd { a: 0, b: 1, d: 4 }`.
#[derive(Debug, Clone)]
pub struct Surd {
    /// The rational part.
    pub a: Rational,
    /// The coefficient of the root.
    pub b: Rational,
    /// The radicand, `>= 0`.
    pub d: Rational,
}

impl Surd {
    /// The rational `a` as a surd.
    pub(crate) fn rational(a: Rational) -> Self {
        Surd {
            a,
            b: Rational::new(),
            d: Rational::new(),
        }
    }

    /// Whether the value is written without a root (`b = 0` or `d = 0`).
    /// A surd built by [`super::reference()`] has a perfect-square radicand folded into
    /// `a`, so there this is also whether the value is rational.
    pub fn is_rational(&self) -> bool {
        self.b.is_zero() || self.d.is_zero()
    }

    /// The value, when [`Surd::is_rational`].
    pub(crate) fn as_rational(&self) -> Option<&Rational> {
        self.is_rational().then_some(&self.a)
    }

    /// The sign of `a + b·√d`, exactly.
    pub fn sign(&self) -> Ordering {
        sign1(&self.a, &self.b, &self.d)
    }

    /// Compares `self` with the rational `x` exactly.
    pub(crate) fn cmp_rational(&self, x: &Rational) -> Ordering {
        sign1(&Rational::from(&self.a - x), &self.b, &self.d)
    }

    /// The f32 nearest to the value, ties to even, overflowing to
    /// ±infinity: IEEE 754 rounding of the real number, decided by exact
    /// comparisons with f32 values and their midpoints (an f64 estimate
    /// only chooses where to start looking).
    pub fn round_to_f32(&self) -> f32 {
        if self.is_rational() {
            return round_to_f32(&self.a);
        }
        // Beyond MAX + ulp(MAX)/2 = 2^128 - 2^103 lies infinity (MAX is odd,
        // so the tie goes to infinity too).
        let limit =
            Rational::from(Integer::from(1) << 128u32) - Rational::from(Integer::from(1) << 103u32);
        if self.cmp_rational(&limit) != Ordering::Less {
            return f32::INFINITY;
        }
        if self.cmp_rational(&-limit) != Ordering::Greater {
            return f32::NEG_INFINITY;
        }
        let floor = self.floor_f32();
        if self.cmp_rational(&q(floor)) == Ordering::Equal {
            return if floor == 0.0 { 0.0 } else { floor };
        }
        let above = floor.next_up();
        if above.is_infinite() {
            return floor;
        }
        let mid = (q(floor) + q(above)) / 2u32;
        match self.cmp_rational(&mid) {
            Ordering::Less => floor,
            Ordering::Greater => above,
            Ordering::Equal if floor.to_bits() & 1 == 0 => floor,
            Ordering::Equal => above,
        }
    }

    /// The largest finite f32 `<= self`, for a value in `[-MAX, 2^128)`.
    fn floor_f32(&self) -> f32 {
        let le = |k: i64| self.cmp_rational(&q(from_key(k))) != Ordering::Less;
        let guess = self.a.to_f64() + self.b.to_f64() * self.d.to_f64().sqrt();
        let (mut lo, mut hi) = (key(-f32::MAX), key(f32::MAX));
        if guess.is_finite() && (guess as f32).is_finite() {
            let g = key(guess as f32);
            let (a, b) = ((g - 4).max(lo), (g + 4).min(hi));
            if le(a) && !le(b) {
                (lo, hi) = (a, b);
            }
        }
        if le(hi) {
            return from_key(hi);
        }
        // Invariant: le(lo) and !le(hi).
        while hi - lo > 1 {
            let m = lo + (hi - lo) / 2;
            if le(m) {
                lo = m;
            } else {
                hi = m;
            }
        }
        from_key(lo)
    }
}

/// f32 values in order as integers (`-0` and `+0` share key 0).
fn key(x: f32) -> i64 {
    let bits = x.to_bits();
    let mag = i64::from(bits & 0x7fff_ffff);
    if bits & 0x8000_0000 != 0 { -mag } else { mag }
}

fn from_key(k: i64) -> f32 {
    let mag = f32::from_bits(k.unsigned_abs() as u32);
    if k < 0 { -mag } else { mag }
}

/// The sign of `a + b√d`.
fn sign1(a: &Rational, b: &Rational, d: &Rational) -> Ordering {
    let sa = a.cmp0();
    let sb = if d.is_zero() {
        Ordering::Equal
    } else {
        b.cmp0()
    };
    if sb == Ordering::Equal || sa == sb {
        return if sa == Ordering::Equal { sb } else { sa };
    }
    if sa == Ordering::Equal {
        return sb;
    }
    // Opposite signs: the larger magnitude wins, compared squared.
    let a2 = Rational::from(a * a);
    let b2d = Rational::from(b * b) * d;
    match a2.cmp(&b2d) {
        Ordering::Greater => sa,
        Ordering::Less => sb,
        Ordering::Equal => Ordering::Equal,
    }
}

/// The sign of `α + β√m + γ√n`.
fn sign2(
    alpha: &Rational,
    beta: &Rational,
    m: &Rational,
    gamma: &Rational,
    n: &Rational,
) -> Ordering {
    if m == n {
        return sign1(alpha, &Rational::from(beta + gamma), m);
    }
    // W = β√m + γ√n; its sign is sign1(β√m, γ√n) with both roots positive.
    let sw = {
        let sb = if m.is_zero() {
            Ordering::Equal
        } else {
            beta.cmp0()
        };
        let sg = if n.is_zero() {
            Ordering::Equal
        } else {
            gamma.cmp0()
        };
        if sb == Ordering::Equal || sb == sg {
            sg
        } else if sg == Ordering::Equal {
            sb
        } else {
            match (Rational::from(beta * beta) * m).cmp(&(Rational::from(gamma * gamma) * n)) {
                Ordering::Greater => sb,
                Ordering::Less => sg,
                Ordering::Equal => Ordering::Equal,
            }
        }
    };
    let sa = alpha.cmp0();
    if sw == Ordering::Equal || sa == sw {
        return if sa == Ordering::Equal { sw } else { sa };
    }
    if sa == Ordering::Equal {
        return sw;
    }
    // Opposite signs: compare α² with W² = β²m + γ²n + 2βγ√(mn).
    let rest = Rational::from(alpha * alpha)
        - Rational::from(beta * beta) * m
        - Rational::from(gamma * gamma) * n;
    let coeff = Rational::from(beta * gamma) * -2i32;
    let mn = Rational::from(m * n);
    match sign1(&rest, &coeff, &mn) {
        Ordering::Greater => sa,
        Ordering::Less => sw,
        Ordering::Equal => Ordering::Equal,
    }
}

impl PartialEq for Surd {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Surd {}

impl PartialOrd for Surd {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Surd {
    /// Exact comparison of the two real values.
    fn cmp(&self, other: &Self) -> Ordering {
        match (self.as_rational(), other.as_rational()) {
            (Some(x), Some(y)) => x.cmp(y),
            (_, Some(y)) => self.cmp_rational(y),
            (Some(x), _) => other.cmp_rational(x).reverse(),
            _ => sign2(
                &Rational::from(&self.a - &other.a),
                &self.b,
                &self.d,
                &Rational::from(-&other.b),
                &other.d,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surd(a: i32, b: i32, d: i32) -> Surd {
        Surd {
            a: Rational::from(a),
            b: Rational::from(b),
            d: Rational::from(d),
        }
    }

    #[test]
    fn surd_comparison_matches_f64_where_values_are_far_apart_and_is_exact_at_ties() {
        let values: Vec<(Surd, f64)> = (-3..=3)
            .flat_map(|a| (-2..=2).flat_map(move |b| [0, 2, 3, 8, 9].map(|d| (a, b, d))))
            .map(|(a, b, d)| {
                (
                    surd(a, b, d),
                    f64::from(a) + f64::from(b) * f64::from(d).sqrt(),
                )
            })
            .collect();
        for (x, fx) in &values {
            for (y, fy) in &values {
                let c = x.cmp(y);
                if (fx - fy).abs() > 1e-9 {
                    assert_eq!(c, fx.partial_cmp(fy).unwrap(), "{x:?} vs {y:?}");
                }
            }
        }
        // 2√2 = √8 and 1 + √9 = 4 exactly, which f64 cannot be trusted to say.
        assert_eq!(surd(0, 2, 2), surd(0, 1, 8));
        assert_eq!(surd(1, 1, 9), Surd::rational(Rational::from(4)));
        // Roots of different radicands, opposite signs.
        assert_eq!(surd(0, 1, 2).cmp(&surd(0, -1, 3)), Ordering::Greater);
    }

    #[test]
    fn surd_rounding_agrees_with_f64_sqrt_rounded_to_f32_for_well_separated_values() {
        for d in [2, 3, 5, 7, 10, 1000, 12345] {
            for a in [-7, 0, 1, 100] {
                let s = surd(a, 1, d);
                let f = (f64::from(a) + f64::from(d).sqrt()) as f32;
                assert_eq!(s.round_to_f32(), f, "{a} + sqrt({d})");
            }
        }
        // Cancellation: 10^4 - sqrt(10^8 - 1) ≈ 5e-5; f64 still has ~8 digits.
        let s = Surd {
            a: Rational::from(10_000),
            b: Rational::from(-1),
            d: Rational::from(99_999_999),
        };
        let reference = 1.0 / (10_000.0f64 + 99_999_999.0f64.sqrt());
        assert_eq!(s.round_to_f32(), reference as f32);
    }
}
