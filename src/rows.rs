//! The row float rules: which numbers of the lines rayproof reads and
//! writes hold a float of which precision, and how a binding whose numbers
//! are f64 (Python floats, JavaScript Numbers) moves them in and out
//! without rounding twice. Every binding takes these rules from here.
//!
//! A line writes each float as the shortest decimal that reads back as it
//! *in its own precision* ([`Precision::num`]): the f32 `t` printed `0.1`
//! is the f32 nearest 0.1, which an f64 reader (`json.loads`,
//! `JSON.parse`) would take for the f64 0.1, and an f32 case's coordinate
//! `1.000000059604644775390625001` is 1 + 2⁻²³, which an f64 reader rounds
//! to 1 + 2⁻²⁴ and then, to f32, to 1. So a binding must know, number by
//! number, which precision a decimal is in:
//!
//! * [`case_float`]: in a case (or claim) line, the coordinates of the
//!   test's input and the claimed `t` and `t_exit`, in the case's
//!   precision;
//! * [`check_float`]: in a `check` row, `exact.t_f32`, `exact.t_nearest`
//!   and each form's `t`, each in its own precision;
//! * [`judge_float`]: in a `judge` row, `exact.t_nearest`, in the claim's
//!   precision.
//!
//! Every other number is a plain JSON number (a count, an index, an ulp
//! distance, `t_rel`, an extra field's value). Then the two directions:
//!
//! * in: [`case_float_value`] writes a host's f64 at a path of a case line
//!   exactly as the case format says (an f32 case's coordinate must be an
//!   f32 value; NaN and infinities as `"bits:…"` so that the reader names
//!   the field);
//! * out: [`widen_row`] and [`widen_case_line`] rewrite each float of a
//!   row or a case line as the shortest decimal of its value *as an f64*
//!   (`-0.0` for negative zero), which every f64 reader reads exactly.
//!
//! A path is the keys from the line's root, an array position written
//! `[i]`, as error messages name fields: `ray.origin[0]` is
//! `["ray", "origin", "[0]"]` ([`field_name`]).
//!
//! ```
//! use rayproof::arith::Precision;
//! use rayproof::rows::{case_float, widen_case_line};
//! let line = r#"{"query": "slab", "ray": {"origin": [1.000000059604644775390625001, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [2, 1, 1]}, "note": 0.1}"#;
//! assert_eq!(case_float("slab", Precision::F32, &["ray", "origin", "[0]"]), Some(Precision::F32));
//! assert_eq!(case_float("slab", Precision::F32, &["note"]), None);
//! let wide = widen_case_line(line).unwrap();
//! // 1 + 2^-23, written so that an f64 reader reads that very value.
//! assert_eq!(wide["ray"]["origin"][0].to_string(), "1.0000001192092896");
//! assert_eq!(wide["note"].to_string(), "0.1");
//! ```

use crate::arith::Precision;
use crate::case::{AnyCase, CaseError, parse_bits, parse_num_raw, parse_raw};
use crate::fields::{abbreviate, shape};
use crate::json::Raw;
use serde_json::Value;
use thiserror::Error;

/// The precision of the number at `path` of a case (or claim) line of
/// test `query` whose precision (`arith`) is `precision`: `precision` for
/// a coordinate of the test's input (every number of the test's own
/// fields, `ray`, `tmin`, `tmax`, `box`, `point`, `polygon`, `triangle`,
/// `sphere`, `plane`, and a mesh's `vertices`, not its triangles'
/// indices) and for `claim.t` and `claim.t_exit`; `None` for every other
/// number (an unknown test has no coordinates). A string at such a path
/// is a hex float or `"bits:…"` of that precision.
///
/// `expect` is not covered: its `t` compares the decimal it is given with
/// the exact `t` rounded, and a string there is a fraction `"p/q"`.
pub fn case_float<S: AsRef<str>>(
    query: &str,
    precision: Precision,
    path: &[S],
) -> Option<Precision> {
    let key = |i: usize| path.get(i).map(AsRef::as_ref);
    let fields = crate::case::test_fields(query);
    let float = match key(0)? {
        "claim" => path.len() == 2 && matches!(key(1), Some("t" | "t_exit")),
        // A mesh is a path (a string) or {"vertices", "triangles"}.
        "mesh" => fields.contains(&"mesh") && key(1) == Some("vertices"),
        // The test's fields that hold no float.
        "rule" | "mesh_sha256" => false,
        k => fields.contains(&k),
    };
    float.then_some(precision)
}

/// The precision of the float a `check` row of `case` prints at `path`
/// (keys from the row's root, as [`crate::check::CheckRow`] serializes):
/// `exact.t_f32` (f32), `exact.t_nearest` (the case's), the slides' form's
/// `f32.t` and each variant's `t` (the form's own); `None` where the number
/// is no float (a count, a winding number, an ulp distance).
pub fn check_float(case: &AnyCase, path: &[&str]) -> Option<Precision> {
    let forms = || match case {
        AnyCase::F32(c) => c.query.form_precisions(),
        AnyCase::F64(_) => Vec::new(),
    };
    match path {
        ["exact", "t_f32"] => Some(Precision::F32),
        ["exact", "t_nearest"] => Some(case.precision()),
        ["f32", "t"] => forms().first().map(|f| f.1),
        ["variants", name, "t"] => forms().iter().find(|f| f.0 == *name).map(|f| f.1),
        _ => None,
    }
}

/// The precision of the float a `judge` row prints at `path` for a claim
/// of `precision` ([`line_precision`] of the claim line): `exact.t_nearest`;
/// `None` for every other number (`t_ulps`, `t_rel`, an f64, …).
pub fn judge_float(precision: Precision, path: &[&str]) -> Option<Precision> {
    match path {
        ["exact", "t_nearest"] => Some(precision),
        _ => None,
    }
}

/// The precision a line's `arith` names, f32 when it names none (or
/// cannot be read: the case reader then says what is wrong).
pub fn line_precision(line: &Raw) -> Precision {
    crate::case::arith_of(line).unwrap_or_default()
}

/// A path as messages name the field: `ray.origin[0]` (`"the case"` for
/// the root).
pub fn field_name<S: AsRef<str>>(path: &[S]) -> String {
    let mut s = String::new();
    for p in path {
        let p = p.as_ref();
        if !s.is_empty() && !p.starts_with('[') {
            s.push('.');
        }
        s.push_str(p);
    }
    if s.is_empty() { "the case".into() } else { s }
}

/// Why a host's float has no form in a line.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FloatError {
    /// An f32 case's float that is no f32 value (an f32 case takes each
    /// float as the exact value it is).
    #[error("{field} = {x:?} is not an f32 value")]
    NotF32 {
        /// The field.
        field: String,
        /// The value.
        x: f64,
    },
    /// NaN or an infinity where the line holds a plain JSON number.
    #[error("{field} is {x}: JSON has no form for it")]
    NotFinite {
        /// The field.
        field: String,
        /// The value.
        x: f64,
    },
}

/// The shortest decimal that reads back as `x` in `precision`, as the
/// CLI writes it ([`Precision::num`]: the digits of `format!("{}")` for an
/// f32, `{:?}` for an f64, as a JSON number's text: `-0`, `-0.0`,
/// `1e+300`). `x` must be finite and, for f32, an f32 value; `field` names
/// it in the error.
pub fn shortest(
    x: f64,
    precision: Precision,
    field: &dyn Fn() -> String,
) -> Result<String, FloatError> {
    if !x.is_finite() {
        return Err(FloatError::NotFinite { field: field(), x });
    }
    if precision == Precision::F32 && f64::from(x as f32) != x {
        return Err(FloatError::NotF32 { field: field(), x });
    }
    Ok(precision.num(x).to_string())
}

/// A host's float `x` as a case line writes it at a path whose precision
/// is `at` ([`case_float`]): at a coordinate, exactly `x` in that
/// precision ([`shortest`]: an f32 case's coordinate must be an f32
/// value), or for NaN and infinities its bits (`"bits:0x7fc00000"`), so
/// that the case reader refuses it naming the field; elsewhere the
/// shortest decimal of the f64 (NaN and infinities refused: JSON has no
/// number for them).
pub fn case_float_value(
    x: f64,
    at: Option<Precision>,
    field: &dyn Fn() -> String,
) -> Result<Value, FloatError> {
    let text = match at {
        Some(Precision::F32) if !x.is_finite() => {
            return Ok(Value::String(format!(
                "bits:0x{:08x}",
                (x as f32).to_bits()
            )));
        }
        Some(Precision::F64) if !x.is_finite() => {
            return Ok(Value::String(format!("bits:0x{:016x}", x.to_bits())));
        }
        Some(p) => shortest(x, p, field)?,
        None => shortest(x, Precision::F64, field)?,
    };
    Ok(number(&text))
}

/// A JSON number of `text` (the text of a JSON number: the writers', or
/// one the JSON reader read).
fn number(text: &str) -> Value {
    text.parse::<serde_json::Number>()
        .map_or_else(|_| Value::String(text.to_string()), Value::Number)
}

/// The f64 `x` (finite) as the shortest decimal that reads back as it in
/// f64: what an f64 reader reads exactly.
fn wide(x: f64) -> Value {
    crate::case::num64(x)
}

/// Rewrites each float of the row `v` that `rule` gives a precision
/// ([`check_float`], [`judge_float`]) as the shortest decimal of its value
/// as an f64, which an f64 reader reads as that very value: the f32 `t`
/// printed `0.1` becomes `0.10000000149011612`. Other numbers, and the
/// strings a row writes for non-finite values (`"inf"`), stay as they are.
pub fn widen_row(v: &mut Value, rule: &dyn Fn(&[&str]) -> Option<Precision>) {
    fn walk(v: &mut Value, path: &mut Vec<String>, rule: &dyn Fn(&[&str]) -> Option<Precision>) {
        match v {
            Value::Number(n) => {
                let keys: Vec<&str> = path.iter().map(String::as_str).collect();
                if let Some(x) = rule(&keys)
                    .and_then(|p| p.parse_decimal(&n.to_string()))
                    .filter(|x| x.is_finite())
                    && let Value::Number(m) = wide(x)
                {
                    *n = m;
                }
            }
            Value::Array(items) => {
                for (i, x) in items.iter_mut().enumerate() {
                    path.push(format!("[{i}]"));
                    walk(x, path, rule);
                    path.pop();
                }
            }
            Value::Object(m) => {
                for (k, x) in m.iter_mut() {
                    path.push(k.clone());
                    walk(x, path, rule);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    walk(v, &mut Vec::new(), rule)
}

/// Reads a case (or claim) line for a host whose numbers are f64: its JSON
/// as it is, keys in order, except that each float of the case's precision
/// ([`case_float`]) is read as the case reader reads it (a decimal rounded
/// once, straight to that precision; a hex float; `"bits:…"`) and written
/// as the shortest decimal of its value as an f64 (`-0.0` for negative
/// zero), so that an f64 reader gets the exact value. Other numbers keep
/// their text.
///
/// The line must be a JSON object (a UTF-8 byte-order mark before it is
/// skipped, a key given twice is an error) naming a known `query`, with a
/// valid `arith`, and each of its floats must be finite in its precision:
/// otherwise the error is the case reader's, naming the field. The rest of
/// the case (its shape, its geometry, a mesh file) is the oracle's to read.
pub fn widen_case_line(line: &str) -> Result<Value, CaseError> {
    let raw = parse_raw(line)?;
    if raw.as_object().is_none() {
        return Err(CaseError::NotObject(abbreviate(&raw)));
    }
    let query = raw
        .get("query")
        .ok_or_else(|| CaseError::Missing("query".into()))?;
    let query = query
        .as_str()
        .ok_or_else(|| shape("query", "a string", query))?;
    if !crate::TEST_NAMES.contains(&query) {
        return Err(CaseError::unknown_query(query));
    }
    let precision = crate::case::arith_of(&raw)?;
    widen_raw(&raw, query, precision, &mut Vec::new())
}

fn widen_raw(
    v: &Raw,
    query: &str,
    precision: Precision,
    path: &mut Vec<String>,
) -> Result<Value, CaseError> {
    Ok(match v {
        Raw::Num(_) | Raw::Str(_) if case_float(query, precision, path).is_some() => {
            let field = field_name(path);
            wide(match precision {
                Precision::F32 => f64::from(parse_num_raw::<f32>(&field, v)?),
                Precision::F64 => parse_num_raw::<f64>(&field, v)?,
            })
        }
        Raw::Num(text) => number(text),
        Raw::Arr(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, x) in items.iter().enumerate() {
                path.push(format!("[{i}]"));
                out.push(widen_raw(x, query, precision, path)?);
                path.pop();
            }
            Value::Array(out)
        }
        Raw::Obj(fields) => {
            let mut out = serde_json::Map::new();
            for (k, x) in fields {
                path.push(k.to_string());
                out.insert(k.to_string(), widen_raw(x, query, precision, path)?);
                path.pop();
            }
            Value::Object(out)
        }
        other => other.to_value(),
    })
}

/// The float of `precision` a bit pattern names (`hex`: what follows
/// `bits:`, see [`parse_bits`]), as an f64 (exact), NaN and infinities
/// included.
pub fn bits_value(hex: &str, precision: Precision) -> Option<f64> {
    match precision {
        Precision::F32 => parse_bits::<f32>(hex).map(f64::from),
        Precision::F64 => parse_bits::<f64>(hex),
    }
}

/// The float of `precision` nearest the hex float `text`
/// ([`crate::case::parse_hex`]), as an f64 (exact; infinite on overflow).
pub fn hex_value(text: &str, precision: Precision) -> Option<f64> {
    match precision {
        Precision::F32 => crate::case::parse_hex::<f32>(text).map(f64::from),
        Precision::F64 => crate::case::parse_hex::<f64>(text),
    }
}

/// The float of `precision` nearest the decimal `text`, rounded once, as
/// an f64 (exact; infinite past the largest finite value, zero below the
/// smallest), if `text` is a JSON number and nothing else (no `+`, no
/// leading zeros, no blanks).
pub fn decimal_value(text: &str, precision: Precision) -> Option<f64> {
    let is_number = text.trim() == text && matches!(crate::json::parse(text), Ok(Raw::Num(_)));
    if is_number {
        precision.parse_decimal(text)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{from_value_any, parse_any};
    use crate::harness::export::{Plan, case_lines};
    use serde_json::json;

    #[test]
    fn the_case_rule_covers_the_coordinates_and_the_claimed_t_only() {
        let f = |q: &str, p: &[&str]| case_float(q, Precision::F32, p);
        assert_eq!(f("slab", &["box", "min", "[2]"]), Some(Precision::F32));
        assert_eq!(f("sphere", &["sphere", "radius"]), Some(Precision::F32));
        assert_eq!(f("plane", &["plane", "offset"]), Some(Precision::F32));
        assert_eq!(
            f("closest_hit", &["mesh", "vertices", "[0]", "[1]"]),
            Some(Precision::F32)
        );
        assert_eq!(f("closest_hit", &["mesh", "triangles", "[0]", "[1]"]), None);
        assert_eq!(f("closest_hit", &["mesh"]), None);
        assert_eq!(f("ray_polygon", &["rule"]), None);
        assert_eq!(f("slab", &["claim", "t"]), Some(Precision::F32));
        assert_eq!(f("slab", &["claim", "t_exit"]), Some(Precision::F32));
        assert_eq!(f("slab", &["claim", "prim"]), None);
        assert_eq!(f("slab", &["expect", "t"]), None);
        assert_eq!(f("slab", &["triangle"]), None);
        assert_eq!(f("nope", &["ray", "origin"]), None);
        assert_eq!(
            case_float("slab", Precision::F64, &["tmax"]),
            Some(Precision::F64)
        );
        assert_eq!(field_name(&["ray", "origin", "[0]"]), "ray.origin[0]");
        assert_eq!(field_name(&["polygon", "[1]", "[0]"]), "polygon[1][0]");
    }

    #[test]
    fn a_hosts_float_is_written_exactly_or_refused_naming_the_field() {
        let name = || "ray.origin[0]".to_string();
        let f32v = Some(Precision::F32);
        assert_eq!(case_float_value(0.1f32.into(), f32v, &name), Ok(json!(0.1)));
        assert_eq!(
            case_float_value(-0.0, f32v, &name).unwrap().to_string(),
            "-0"
        );
        assert_eq!(
            case_float_value(-0.0, None, &name).unwrap().to_string(),
            "-0.0"
        );
        assert_eq!(
            case_float_value(f64::NAN, f32v, &name),
            Ok(json!("bits:0x7fc00000"))
        );
        assert_eq!(
            case_float_value(f64::NEG_INFINITY, Some(Precision::F64), &name),
            Ok(json!("bits:0xfff0000000000000"))
        );
        let e = case_float_value(0.1, f32v, &name).unwrap_err();
        assert_eq!(e.to_string(), "ray.origin[0] = 0.1 is not an f32 value");
        assert!(matches!(
            case_float_value(f64::INFINITY, None, &name),
            Err(FloatError::NotFinite { .. })
        ));
        assert_eq!(
            case_float_value(0.1, Some(Precision::F64), &name),
            Ok(json!(0.1))
        );
    }

    #[test]
    fn a_case_line_widens_each_float_once_and_names_a_bad_one() {
        let line = r#"{"query":"barycentric","ray":{"origin":[1.000000059604644775390625001,"0x1.8p-3",-0],"dir":["bits:0x3f800000",0,1]},"triangle":[[0,0,0],[1,0,0],[0,1,0]],"claim":{"hit":true,"t":0.1,"prim":3},"note":{"n":0.1}}"#;
        let v = widen_case_line(line).unwrap();
        assert_eq!(
            v["ray"]["origin"].to_string(),
            "[1.0000001192092896,0.1875,-0.0]"
        );
        assert_eq!(v["ray"]["dir"].to_string(), "[1.0,0.0,1.0]");
        assert_eq!(
            v["claim"].to_string(),
            r#"{"hit":true,"t":0.10000000149011612,"prim":3}"#
        );
        assert_eq!(v["note"].to_string(), r#"{"n":0.1}"#);
        let tri = |origin: &str| {
            format!(
                r#"{{"query":"barycentric","ray":{{"origin":{origin},"dir":[0,0,1]}},"triangle":[[0,0,0],[1,0,0],[0,1,0]]}}"#
            )
        };
        let err = |l: &str| widen_case_line(l).unwrap_err().to_string();
        assert!(
            err(&tri("[1e39,0,0]"))
                .contains("field `ray.origin[0]`: 1e39 is not a finite f32 (out of range")
        );
        assert!(err(&tri(r#"["bits:0x7fc00000",0,0]"#)).contains("(NaN)"));
        assert!(err(r#"{"query":"slab","query":"slab"}"#).contains("given twice"));
        assert!(err("[1]").contains("a case must be a JSON object"));
        assert!(err(r#"{"query":"slabb"}"#).contains("unknown query"));
        assert!(err(r#"{"ray":{}}"#).contains("missing field `query`"));
        assert!(err(r#"{"query":"slab","arith":"f16"}"#).contains("field `arith`"));
    }

    #[test]
    fn rows_widen_their_floats_of_each_precision_and_nothing_else() {
        let case = parse_any(r#"{"query":"barycentric","ray":{"origin":[0.25,0.25,-1],"dir":[0,0,10]},"triangle":[[0,0,0],[1,0,0],[0,1,0]]}"#).unwrap();
        let mut row = serde_json::to_value(crate::check::check_row(1, &case).unwrap()).unwrap();
        assert_eq!(row["exact"]["t_f32"].to_string(), "0.1");
        widen_row(&mut row, &|p| check_float(&case, p));
        assert_eq!(row["exact"]["t_f32"].to_string(), "0.10000000149011612");
        assert_eq!(row["f32"]["t"].to_string(), "0.10000000149011612");
        assert_eq!(row["line"], json!(1));
        let mut judged = json!({"exact": {"t_nearest": 0.1}, "t_rel": 0.1, "t_ulps": 1});
        widen_row(&mut judged, &|p| judge_float(Precision::F32, p));
        assert_eq!(
            judged.to_string(),
            r#"{"exact":{"t_nearest":0.10000000149011612},"t_rel":0.1,"t_ulps":1}"#
        );
    }

    /// The case rule is the reader's: for every generated case of every
    /// test, in both precisions, the widened line read as an f64 case is
    /// the case itself (every coordinate found, none misread), and its
    /// floats written back by [`case_float_value`] give the very line.
    #[test]
    fn the_case_rule_finds_every_coordinate_the_reader_reads() {
        for precision in [Precision::F32, Precision::F64] {
            let plan = Plan {
                count: 2,
                seed: 11,
                precision,
                ..Plan::default()
            };
            let lines = case_lines(&plan).unwrap();
            let mut tests = std::collections::BTreeSet::new();
            for line in &lines {
                let case = parse_any(line).unwrap();
                tests.insert(case.test_name());
                let mut wide = widen_case_line(line).unwrap();
                let precision = case.precision();
                let query = case.test_name();
                // Back out as a host would write it.
                let back = narrow(&wide, &mut Vec::new(), query, precision);
                assert_eq!(back.to_string(), *line);
                // Read as f64, the widened case is the case.
                wide["arith"] = json!("f64");
                let as64 = from_value_any(&wide).unwrap();
                let want = match &case {
                    AnyCase::F32(c) => crate::case::CaseOf {
                        query: c.query.widen(),
                        conventions: c.conventions,
                        extra: c.extra.clone(),
                    },
                    AnyCase::F64(c) => c.clone(),
                };
                assert_eq!(as64, AnyCase::F64(want), "{line}");
            }
            assert_eq!(tests.len(), crate::TEST_NAMES.len(), "every test has cases");
        }
    }

    /// A host's writer: each number at a float path through
    /// [`case_float_value`], the others as they are.
    fn narrow(v: &Value, path: &mut Vec<String>, query: &str, precision: Precision) -> Value {
        match v {
            Value::Number(n) => match case_float(query, precision, path) {
                Some(p) => {
                    let x: f64 = n.to_string().parse().unwrap();
                    case_float_value(x, Some(p), &|| field_name(path)).unwrap()
                }
                None => v.clone(),
            },
            Value::Array(items) => Value::Array(
                items
                    .iter()
                    .enumerate()
                    .map(|(i, x)| {
                        path.push(format!("[{i}]"));
                        let y = narrow(x, path, query, precision);
                        path.pop();
                        y
                    })
                    .collect(),
            ),
            Value::Object(m) => Value::Object(
                m.iter()
                    .map(|(k, x)| {
                        path.push(k.clone());
                        let y = narrow(x, path, query, precision);
                        path.pop();
                        (k.clone(), y)
                    })
                    .collect(),
            ),
            _ => v.clone(),
        }
    }
}
