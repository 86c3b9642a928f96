//! The numbers the JavaScript case reader and writer (`bindings/js`, a
//! thin layer over this crate compiled to WebAssembly) are checked against,
//! bit for bit: what this crate's reader makes of each text, in f32 and in
//! f64, and the shortest text its writer emits ([`Precision::num`], what
//! the CLI writes), here in the native build. The JS tests so check that
//! the WebAssembly build, through its interface and JavaScript's numbers,
//! gives the very same answers.
//!
//! `bindings/js/testdata/numbers.jsonl` is regenerated here and compared
//! (`RAYPROOF_UPDATE_JS_NUMBERS=1` rewrites it). Among the texts are
//! decimals that round wrongly to f32 through f64 (a hair above or below
//! an f32 midpoint, so that f64 lands on the midpoint and ties to the other
//! neighbour): the generator asserts that each of them does, so the data
//! keeps the property the JS tests need.

use num_bigint::BigUint;
use rayproof::arith::Precision;
use rayproof::case::parse_num;
use serde_json::{Value, json};
use std::fmt::Write;

/// splitmix64: a fixed sequence, so the file is the same on every machine.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// The exact decimal value of a finite f64, as `(digits, places)`: the
/// value is `digits / 10^places`.
fn exact_decimal(x: f64) -> (BigUint, u32) {
    assert!(x.is_finite() && x >= 0.0);
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1 << 52) - 1);
    let (m, e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    };
    if e >= 0 {
        (BigUint::from(m) << e as usize, 0)
    } else {
        // m / 2^k = m · 5^k / 10^k
        let k = (-e) as u32;
        (BigUint::from(m) * BigUint::from(5u32).pow(k), k)
    }
}

/// `digits / 10^places` as decimal text.
fn decimal_text(digits: &BigUint, places: u32) -> String {
    let s = digits.to_string();
    let places = places as usize;
    if places == 0 {
        return s;
    }
    let s = format!("{s:0>width$}", width = places + 1);
    let (int, frac) = s.split_at(s.len() - places);
    format!("{int}.{frac}")
}

fn hex32(x: f32) -> String {
    format!("{:08x}", x.to_bits())
}

fn hex64(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

/// The f32 column: the bits, or why the reader refuses the text.
fn read32(v: &Value) -> Value {
    match parse_num::<f32>("x", v) {
        Ok(x) => json!(hex32(x)),
        Err(_) => Value::Null,
    }
}

fn read64(v: &Value) -> Value {
    match parse_num::<f64>("x", v) {
        Ok(x) => json!(hex64(x)),
        Err(_) => Value::Null,
    }
}

/// One entry: the JSON text of a coordinate (a number or a string), what
/// the reader makes of it in each precision (`null`: refused), and the
/// writers' shortest texts of those values.
fn entry(kind: &str, text: &str) -> Value {
    let v: Value = serde_json::from_str(text).expect("entries are JSON values");
    let (f32v, f64v) = (read32(&v), read64(&v));
    let mut e = json!({"kind": kind, "text": text, "f32": f32v, "f64": f64v});
    if let Ok(x) = parse_num::<f32>("x", &v) {
        e["shortest_f32"] = json!(Precision::F32.num(f64::from(x)).to_string());
    }
    if let Ok(x) = parse_num::<f64>("x", &v) {
        e["shortest_f64"] = json!(Precision::F64.num(x).to_string());
    }
    if let Value::Number(n) = &v {
        // What reading the decimal as an f64 first, then rounding it to
        // f32, gives: kept where it is wrong.
        let via = n.to_string().parse::<f64>().unwrap() as f32;
        if let Ok(x) = parse_num::<f32>("x", &v)
            && via.to_bits() != x.to_bits()
        {
            e["via_f64_f32"] = json!(hex32(via));
        }
    }
    e
}

/// A decimal a hair above (`up`) or below the midpoint between `x` and its
/// upper neighbour: f64 reads it as the midpoint, f32 rounds it away.
fn near_midpoint(x: f32, up: bool) -> String {
    let mid = (f64::from(x) + f64::from(x.next_up())) / 2.0;
    let (digits, places) = exact_decimal(mid);
    let k = 30;
    let scaled = digits * BigUint::from(10u32).pow(k);
    let nudged = if up { scaled + 1u32 } else { scaled - 1u32 };
    let text = decimal_text(&nudged, places + k);
    assert_eq!(
        text.parse::<f64>().unwrap(),
        mid,
        "{text} reads as the midpoint in f64"
    );
    let want = if up { x.next_up() } else { x };
    assert_eq!(
        text.parse::<f32>().unwrap(),
        want,
        "{text} rounds away from the midpoint in f32"
    );
    assert_ne!(
        (mid as f32).to_bits(),
        want.to_bits(),
        "{text}: f64 then f32 must round wrongly"
    );
    text
}

/// An f32 with its lowest significand bit as asked (normal or subnormal).
fn f32_with_parity(bits: u32, odd: bool) -> f32 {
    f32::from_bits((bits & !1) | u32::from(odd))
}

fn entries() -> Vec<Value> {
    let mut out = Vec::new();
    let mut rng = Mix(20_261_214);

    // Decimals that double-round: the spec's example first, then midpoints
    // of random normal and subnormal f32s, and next to f32::MAX.
    out.push(entry("double_rounding", "1.000000059604644775390625001"));
    for i in 0..24 {
        let up = i % 2 == 0;
        // Above the midpoint the even neighbour is below; below it, above.
        let raw = if i < 16 {
            0x0080_0000 + (rng.next() as u32 % 0x7e00_0000)
        } else {
            1 + (rng.next() as u32 % 0x007f_fffe)
        };
        let x = f32_with_parity(raw, !up);
        out.push(entry("double_rounding", &near_midpoint(x, up)));
    }
    out.push(entry(
        "double_rounding",
        &near_midpoint(f32::MAX.next_down(), true),
    ));

    // Exact midpoints (ties to even) and their f64 neighbours' texts.
    for _ in 0..8 {
        let x = f32::from_bits(0x0080_0000 + (rng.next() as u32 % 0x7e00_0000));
        let mid = (f64::from(x) + f64::from(x.next_up())) / 2.0;
        let (d, p) = exact_decimal(mid);
        out.push(entry("midpoint", &decimal_text(&d, p)));
    }

    // Subnormals, zeros, the ends of the range.
    let specials = [
        "0",
        "-0",
        "-0.0",
        "0e-999",
        "-1e-999",
        "1e-45",
        "1.401298464324817e-45",
        "7.006492321624085e-46",
        "7.006492321624086e-46",
        "1.1754942e-38",
        "1.17549435e-38",
        "1.1754943508222875e-38",
        "3.4028235e38",
        "340282346638528859811704183484516925440",
        "340282356779733661637539395458142568448",
        "340282356779733661637539395458142568447",
        "3.4028236e38",
        "1e39",
        "1.7976931348623157e308",
        "1.7976931348623159e308",
        "2.2250738585072014e-308",
        "4.9406564584124654e-324",
        "2.4703282292062327e-324",
        "2.4703282292062328e-324",
        "5e-324",
        "16777217",
        "16777219",
        "9007199254740993",
        "123456789012345678901234567890",
        "0.1",
        "0.2",
        "0.3",
        "-2.5e-3",
        "1E10",
        "1e+10",
        "0.000000000000000000000000000000000000000000001",
    ];
    for t in specials {
        out.push(entry("special", t));
    }

    // Hex floats and bit patterns, as strings.
    let hex = [
        "0x1.8p-3",
        "-0x1.8p-3",
        "0x1p0",
        "0X1P0",
        "0x1.fffffep127",
        "0x1.ffffffp127",
        "0x1.000001p0",
        "0x1.000003p0",
        "0x1.0000010000000001p0",
        "0x1p-149",
        "0x1p-150",
        "0x1.0000001p-150",
        "0x1.8p-149",
        "-0x0p0",
        "0x.8",
        "0x10",
        "0x1p-1074",
        "0x1p-1075",
        "0x1.fffffffffffffp1023",
        "0x1p1024",
        "0x123456789abcdef0123p-40",
        "0x1p99999999999999",
        "0x1p-99999999999999",
        "bits:0x3e400000",
        "bits:0x80000000",
        "bits:0x00000001",
        "bits:0x007fffff",
        "bits:0x7f7fffff",
        "bits:0xff7fffff",
        "bits:0x7f800000",
        "bits:0x7fc00000",
        "bits:0x3FF0000000000000",
        "bits:0x8000000000000000",
        "bits:0x0000000000000001",
        "bits:0x7fefffffffffffff",
        "bits:0x1",
        "bits:0x3e40000",
        "0x1.8q3",
        "1.5",
    ];
    for t in hex {
        out.push(entry("string", &serde_json::to_string(t).unwrap()));
    }

    // Random decimals: 1 to 30 significant digits, exponents over both
    // ranges, both signs.
    for _ in 0..150 {
        let digits = 1 + rng.next() % 30;
        let mut s = String::new();
        if rng.next().is_multiple_of(2) {
            s.push('-');
        }
        for i in 0..digits {
            let d = if i == 0 {
                1 + rng.next() % 9
            } else {
                rng.next() % 10
            };
            write!(s, "{d}").unwrap();
            if i == 0 && digits > 1 {
                s.push('.');
            }
        }
        let exp = (rng.next() % 700) as i64 - 350;
        write!(s, "e{exp}").unwrap();
        out.push(entry("random", &s));
    }
    // Random f32 and f64 values, as their own shortest texts.
    for _ in 0..60 {
        let x = f32::from_bits(rng.next() as u32);
        if x.is_finite() {
            out.push(entry("f32_value", &format!("{x}")));
        }
        let y = f64::from_bits(rng.next());
        if y.is_finite() {
            out.push(entry("f64_value", &format!("{y:?}")));
        }
    }
    out
}

#[test]
fn the_js_test_numbers_are_what_the_rust_reader_makes_of_them() {
    let mut text = String::new();
    for e in entries() {
        text.push_str(&e.to_string());
        text.push('\n');
    }
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("bindings/js/testdata/numbers.jsonl");
    if std::env::var_os("RAYPROOF_UPDATE_JS_NUMBERS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    let diff = committed
        .lines()
        .zip(text.lines())
        .position(|(a, b)| a != b);
    assert!(
        committed == text,
        "{} is stale (first difference at line {}); RAYPROOF_UPDATE_JS_NUMBERS=1 cargo test --test it js_numbers rewrites it",
        path.display(),
        diff.map_or(committed.lines().count().min(text.lines().count()), |d| d) + 1
    );
}

#[test]
fn the_data_holds_decimals_that_double_round_and_every_kind_of_edge() {
    let e = entries();
    let doubled = e.iter().filter(|x| x.get("via_f64_f32").is_some()).count();
    assert!(doubled >= 26, "{doubled} decimals double-round");
    let has = |bits: &str| e.iter().any(|x| x["f32"] == bits);
    // -0, the smallest subnormal, the largest finite, an f32 midpoint tie.
    for bits in ["80000000", "00000001", "7f7fffff", "3e400000"] {
        assert!(has(bits), "no entry reads as {bits}");
    }
    // Texts the f32 reader refuses (overflow, NaN bits, bad hex) are there.
    assert!(e.iter().filter(|x| x["f32"].is_null()).count() >= 5);
}
