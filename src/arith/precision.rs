//! The precision of a case, a form or a float in a row: f32 or f64, as
//! one value that knows its unit roundoff, its `γₙ`, how far apart two of
//! its floats are in ulps, how an exact value rounds to it, and how its
//! floats are read and written. Cases, forms, rows and the bindings all
//! carry this type; no precision is a string.

use super::{Fraction, Real};

/// f32 or f64.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Precision {
    /// IEEE binary32: 24 significand bits (the lecture's precision, and
    /// every case's unless it says `"arith": "f64"`).
    #[default]
    F32,
    /// IEEE binary64: 53 significand bits.
    F64,
}

impl Precision {
    /// The precision of the float type `F`.
    pub(crate) fn of<F: Real>() -> Precision {
        if F::PRECISION == 24 {
            Precision::F32
        } else {
            Precision::F64
        }
    }

    /// `"f32"` or `"f64"`, as case files (`arith`) and reports write it.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }

    /// The precision named `"f32"` or `"f64"`.
    pub fn from_name(name: &str) -> Option<Precision> {
        match name {
            "f32" => Some(Precision::F32),
            "f64" => Some(Precision::F64),
            _ => None,
        }
    }

    /// Significand bits, the hidden bit included (24, 53).
    pub fn bits(self) -> u32 {
        match self {
            Precision::F32 => 24,
            Precision::F64 => 53,
        }
    }

    /// The unit roundoff `u = 2^-p` (`2^-24`, `2^-53`).
    pub const fn unit_roundoff(self) -> f64 {
        match self {
            Precision::F32 => <f32 as Real>::UNIT_ROUNDOFF,
            Precision::F64 => <f64 as Real>::UNIT_ROUNDOFF,
        }
    }

    /// `γₙ = n u / (1 − n u)`: the relative error of `n` chained roundings.
    pub const fn gamma(self, n: u32) -> f64 {
        let nu = n as f64 * self.unit_roundoff();
        nu / (1.0 - nu)
    }

    /// The float of this precision nearest to `x` (ties to even), as an
    /// f64 (exact: every f32 is an f64).
    pub fn round(self, x: &Fraction) -> f64 {
        match self {
            Precision::F32 => f64::from(x.round::<f32>()),
            Precision::F64 => x.round::<f64>(),
        }
    }

    /// One unit in the last place of this precision at `|x|`: the gap
    /// above `|x|` rounded to this precision (the smallest subnormal at 0;
    /// the gap below the largest finite value beyond it).
    pub(crate) fn ulp_of(self, x: f64) -> f64 {
        match self {
            Precision::F32 => {
                let a = (x.abs() as f32).min(f32::MAX);
                if a == f32::MAX {
                    f64::from(a) - f64::from(a.next_down())
                } else {
                    f64::from(a.next_up()) - f64::from(a)
                }
            }
            Precision::F64 => {
                let a = x.abs().min(f64::MAX);
                if a == f64::MAX {
                    a - a.next_down()
                } else {
                    a.next_up() - a
                }
            }
        }
    }

    /// The distance from `a` to `b`, floats of this precision held in f64s,
    /// in units in the last place of this precision (`+0` and `-0` are one
    /// value).
    pub(crate) fn ulps(self, a: f64, b: f64) -> u64 {
        match self {
            Precision::F32 => Real::ulps(a as f32, b as f32),
            Precision::F64 => Real::ulps(a, b),
        }
    }

    /// The float of this precision nearest the decimal `text`, rounded
    /// once, straight from the text (never through another precision).
    pub fn parse_decimal(self, text: &str) -> Option<f64> {
        match self {
            Precision::F32 => text.parse::<f32>().ok().map(f64::from),
            Precision::F64 => text.parse::<f64>().ok(),
        }
    }

    /// The float as a JSON number, the shortest decimal that reads back as
    /// the same float of this precision (see [`crate::json::num`]).
    pub fn num(self, x: f64) -> serde_json::Value {
        match self {
            Precision::F32 => crate::json::num(x as f32),
            Precision::F64 => crate::json::num64(x),
        }
    }
}

impl std::fmt::Display for Precision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl serde::Serialize for Precision {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_precision_knows_its_roundoff_its_ulps_and_its_rounding() {
        assert_eq!(Precision::F32.unit_roundoff(), 2f64.powi(-24));
        assert_eq!(Precision::F64.unit_roundoff(), 2f64.powi(-53));
        assert_eq!(Precision::F32.gamma(2), crate::bound::gamma32(2));
        assert_eq!(Precision::F64.gamma(7), crate::arith::filter::gamma64(7));
        assert_eq!(Precision::F32.ulps(1.0, f64::from(1.0f32.next_up())), 1);
        assert_eq!(Precision::F64.ulps(1.0, 1.0f64.next_up()), 1);
        let third = Fraction::parse("1/3").unwrap();
        assert_eq!(Precision::F32.round(&third), f64::from(1.0f32 / 3.0));
        assert_eq!(Precision::F64.round(&third), 1.0 / 3.0);
        assert_eq!(Precision::of::<f32>(), Precision::F32);
        assert_eq!(Precision::from_name("f64"), Some(Precision::F64));
        assert_eq!(Precision::from_name("f16"), None);
    }
}
