//! The case-file format shared by the corpus, `check`, the campaign and the
//! fuzz targets (`shared/spec/cases.md`).
//!
//! One JSON object per line (JSONL); a file holding a single JSON object or
//! an array of objects is read the same way. Coordinates are f32: a JSON
//! number means the f32 nearest to its decimal text, **rounded once,
//! directly from the decimal** (the text is handed to Rust's correctly
//! rounded `f32` parser, never through f64); a string holds a hexadecimal
//! float (`"0x1.8p-3"`, rounded to nearest if it has more bits than f32) or
//! raw bits (`"bits:0x3e400000"`). NaN, infinities and decimals that round
//! to infinity are rejected, naming the field.
//!
//! Writers emit the shortest decimal that reads back as the same f32, so a
//! case survives a round trip bit for bit.
//!
//! ```
//! use rayproof::case::{parse_line, write_case};
//! let text = r#"{"query": "slab", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [2, 1, 1]}}"#;
//! let case = parse_line(text).unwrap();
//! assert_eq!(parse_line(&write_case(&case)).unwrap(), case);
//! ```

use crate::Query;
use crate::exact::round_to_f32;
use crate::geom::{Aabb, GeomError, Interval, Polygon2, Polygon3, Ray, Triangle};
use crate::query::{PointInput, TriangleInput, ray_polygon, slab};
use glam::{Vec2, Vec3};
use rug::{Integer, Rational};
use serde_json::{Map, Number, Value};
use std::str::FromStr;
use thiserror::Error;

/// Why a case could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CaseError {
    /// The text is not JSON.
    #[error("not valid JSON: {0}")]
    Json(String),
    /// The JSON is not an object.
    #[error("a case must be a JSON object, found {0}")]
    NotObject(String),
    /// A required field is absent.
    #[error("missing field `{0}`")]
    Missing(String),
    /// A field has the wrong shape.
    #[error("field `{field}`: expected {expected}, found {found}")]
    Shape {
        /// The field.
        field: String,
        /// What was expected.
        expected: String,
        /// What was found (abbreviated).
        found: String,
    },
    /// A number could not be read as a finite f32.
    #[error("field `{field}`: {text} is not a finite f32 ({reason})")]
    Number {
        /// The field.
        field: String,
        /// The text given.
        text: String,
        /// Why.
        reason: String,
    },
    /// `query` names no known test.
    #[error(
        "unknown query {0:?}; expected one of slab, crossing, winding, barycentric, plucker, ray_polygon"
    )]
    UnknownQuery(String),
    /// The geometry is invalid.
    #[error("{0}")]
    Geom(#[from] GeomError),
}

/// A query with the extra fields the case carried (`name`, `note`,
/// `expect`, …), kept so that a rewritten case loses nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The query.
    pub query: Query,
    /// Fields other than the query's own, in their original order.
    pub extra: Map<String, Value>,
}

impl Case {
    /// A case with no extra fields.
    pub fn new(query: Query) -> Self {
        Case {
            query,
            extra: Map::new(),
        }
    }
    /// The `name` field, if any.
    pub fn name(&self) -> Option<&str> {
        self.extra.get("name").and_then(Value::as_str)
    }
}

/// The fields a query owns (everything else is extra).
const QUERY_FIELDS: [&str; 9] = [
    "query", "ray", "box", "triangle", "polygon", "point", "tmin", "tmax", "rule",
];

fn abbreviate(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

fn shape(field: &str, expected: &str, found: &Value) -> CaseError {
    CaseError::Shape {
        field: field.to_string(),
        expected: expected.to_string(),
        found: abbreviate(found),
    }
}

/// Reads one coordinate: a JSON number (correctly rounded from its decimal
/// text), a hex-float string or a `bits:` string.
pub fn parse_coord(field: &str, v: &Value) -> Result<f32, CaseError> {
    let bad = |text: &str, reason: &str| CaseError::Number {
        field: field.to_string(),
        text: text.to_string(),
        reason: reason.to_string(),
    };
    let x = match v {
        // With serde_json's arbitrary_precision the number keeps its text.
        Value::Number(n) => {
            let text = n.to_string();
            text.parse::<f32>()
                .map_err(|e| bad(&text, &e.to_string()))?
        }
        Value::String(s) => {
            if let Some(hex) = s.strip_prefix("bits:") {
                let digits = hex
                    .strip_prefix("0x")
                    .or_else(|| hex.strip_prefix("0X"))
                    .unwrap_or(hex);
                let bits = u32::from_str_radix(digits, 16)
                    .map_err(|_| bad(s, "bits: wants up to 8 hex digits"))?;
                f32::from_bits(bits)
            } else {
                parse_hex_float(s).ok_or_else(|| {
                    bad(
                        s,
                        "not a hex float such as \"0x1.8p-3\" nor \"bits:0x3e400000\"",
                    )
                })?
            }
        }
        other => return Err(shape(field, "a number or a hex-float string", other)),
    };
    if x.is_finite() {
        Ok(x)
    } else {
        let text = match v {
            Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        Err(bad(
            &text,
            if x.is_nan() {
                "NaN"
            } else {
                "out of range: rounds to infinity"
            },
        ))
    }
}

/// Parses `[-]0x<hex>[.<hex>][p[+-]<dec>]`, rounding to the nearest f32.
/// Returns `None` on malformed text (infinity on overflow).
pub fn parse_hex_float(s: &str) -> Option<f32> {
    let (negative, rest) = match s.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let rest = rest
        .strip_prefix("0x")
        .or_else(|| rest.strip_prefix("0X"))?;
    let (mantissa, exp) = match rest.find(['p', 'P']) {
        Some(i) => (&rest[..i], rest[i + 1..].parse::<i32>().ok()?),
        None => (rest, 0),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if int.is_empty() && frac.is_empty() {
        return None;
    }
    let digits = format!("{int}{frac}");
    if !digits.chars().all(|c| c.is_ascii_hexdigit())
        || digits.len() > 4096
        || exp.unsigned_abs() > 100_000
    {
        return None;
    }
    let m = Integer::from_str_radix(&digits, 16).ok()?;
    let e = i64::from(exp) - 4 * frac.len() as i64;
    let mut r = Rational::from(m);
    if e >= 0 {
        r <<= e as u32;
    } else {
        r >>= (-e) as u32;
    }
    let x = round_to_f32(&r);
    Some(if negative { -x } else { x })
}

fn get<'a>(obj: &'a Map<String, Value>, field: &str) -> Result<&'a Value, CaseError> {
    obj.get(field)
        .ok_or_else(|| CaseError::Missing(field.to_string()))
}

fn array<'a>(field: &str, v: &'a Value, len: Option<usize>) -> Result<&'a Vec<Value>, CaseError> {
    match v {
        Value::Array(a) if len.is_none_or(|n| a.len() == n) => Ok(a),
        other => Err(shape(
            field,
            &len.map_or("an array".to_string(), |n| {
                format!("an array of {n} numbers")
            }),
            other,
        )),
    }
}

fn vec3(field: &str, v: &Value) -> Result<Vec3, CaseError> {
    let a = array(field, v, Some(3))?;
    Ok(Vec3::new(
        parse_coord(&format!("{field}[0]"), &a[0])?,
        parse_coord(&format!("{field}[1]"), &a[1])?,
        parse_coord(&format!("{field}[2]"), &a[2])?,
    ))
}

fn vec2(field: &str, v: &Value) -> Result<Vec2, CaseError> {
    let a = array(field, v, Some(2))?;
    Ok(Vec2::new(
        parse_coord(&format!("{field}[0]"), &a[0])?,
        parse_coord(&format!("{field}[1]"), &a[1])?,
    ))
}

fn ray(obj: &Map<String, Value>) -> Result<Ray, CaseError> {
    let r = get(obj, "ray")?;
    let r = r
        .as_object()
        .ok_or_else(|| shape("ray", "an object {\"origin\", \"dir\"}", r))?;
    let origin = vec3(
        "ray.origin",
        get(r, "origin").map_err(|_| CaseError::Missing("ray.origin".into()))?,
    )?;
    let dir = vec3(
        "ray.dir",
        get(r, "dir").map_err(|_| CaseError::Missing("ray.dir".into()))?,
    )?;
    Ok(Ray::new(origin, dir)?)
}

fn interval(obj: &Map<String, Value>) -> Result<Interval, CaseError> {
    let tmin = obj
        .get("tmin")
        .map(|v| parse_coord("tmin", v))
        .transpose()?
        .unwrap_or(0.0);
    let tmax = obj
        .get("tmax")
        .map(|v| parse_coord("tmax", v))
        .transpose()?
        .unwrap_or(f32::INFINITY);
    Ok(Interval::new(tmin, tmax)?)
}

fn polygon2(obj: &Map<String, Value>) -> Result<Polygon2, CaseError> {
    let a = array("polygon", get(obj, "polygon")?, None)?;
    let v = a
        .iter()
        .enumerate()
        .map(|(i, p)| vec2(&format!("polygon[{i}]"), p))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Polygon2::new(v)?)
}

fn polygon3(obj: &Map<String, Value>) -> Result<Polygon3, CaseError> {
    let a = array("polygon", get(obj, "polygon")?, None)?;
    let v = a
        .iter()
        .enumerate()
        .map(|(i, p)| vec3(&format!("polygon[{i}]"), p))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Polygon3::new(v)?)
}

fn triangle(obj: &Map<String, Value>) -> Result<Triangle, CaseError> {
    let a = array("triangle", get(obj, "triangle")?, Some(3)).map_err(|e| match e {
        CaseError::Shape { field, found, .. } => CaseError::Shape {
            field,
            expected: "an array of 3 vertices".into(),
            found,
        },
        e => e,
    })?;
    Ok(Triangle::new(
        vec3("triangle[0]", &a[0])?,
        vec3("triangle[1]", &a[1])?,
        vec3("triangle[2]", &a[2])?,
    )?)
}

fn point_input(obj: &Map<String, Value>) -> Result<PointInput, CaseError> {
    Ok(PointInput::new(
        vec2("point", get(obj, "point")?)?,
        polygon2(obj)?,
    )?)
}

fn triangle_input(obj: &Map<String, Value>) -> Result<TriangleInput, CaseError> {
    Ok(TriangleInput {
        ray: ray(obj)?,
        interval: interval(obj)?,
        triangle: triangle(obj)?,
    })
}

/// Reads a case from a parsed JSON value.
pub fn from_value(v: &Value) -> Result<Case, CaseError> {
    let obj = v
        .as_object()
        .ok_or_else(|| CaseError::NotObject(abbreviate(v)))?;
    let kind = get(obj, "query")?;
    let kind = kind
        .as_str()
        .ok_or_else(|| shape("query", "a string", kind))?;
    let query = match kind {
        "slab" => {
            let b = get(obj, "box")?;
            let bo = b
                .as_object()
                .ok_or_else(|| shape("box", "an object {\"min\", \"max\"}", b))?;
            let min = vec3(
                "box.min",
                get(bo, "min").map_err(|_| CaseError::Missing("box.min".into()))?,
            )?;
            let max = vec3(
                "box.max",
                get(bo, "max").map_err(|_| CaseError::Missing("box.max".into()))?,
            )?;
            Query::Slab(slab::Input {
                ray: ray(obj)?,
                interval: interval(obj)?,
                aabb: Aabb::new(min, max)?,
            })
        }
        "crossing" => Query::Crossing(point_input(obj)?),
        "winding" => Query::Winding(point_input(obj)?),
        "barycentric" => Query::Barycentric(triangle_input(obj)?),
        "plucker" => Query::Plucker(triangle_input(obj)?),
        "ray_polygon" => {
            let rule = match obj.get("rule") {
                None => ray_polygon::Rule::Crossing,
                Some(Value::String(s)) if s == "crossing" => ray_polygon::Rule::Crossing,
                Some(Value::String(s)) if s == "winding" => ray_polygon::Rule::Winding,
                Some(other) => return Err(shape("rule", "\"crossing\" or \"winding\"", other)),
            };
            Query::RayPolygon(ray_polygon::Input {
                ray: ray(obj)?,
                interval: interval(obj)?,
                polygon: polygon3(obj)?,
                rule,
            })
        }
        other => return Err(CaseError::UnknownQuery(other.to_string())),
    };
    let extra = obj
        .iter()
        .filter(|(k, _)| !QUERY_FIELDS.contains(&k.as_str()))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    Ok(Case { query, extra })
}

/// Reads one case from one line (or one JSON text).
pub fn parse_line(text: &str) -> Result<Case, CaseError> {
    let v: Value = serde_json::from_str(text).map_err(|e| CaseError::Json(e.to_string()))?;
    from_value(&v)
}

/// Reads a whole case file: JSONL, or one JSON object, or a JSON array of
/// objects. Each item is numbered: its line in a JSONL file, its position
/// (from 1) in an array. Blank lines and lines starting with `#` or `//`
/// are skipped in JSONL.
pub fn parse_file(text: &str) -> Vec<(usize, Result<Case, CaseError>)> {
    let trimmed = text.trim_start();
    let whole =
        trimmed.starts_with('[') || (trimmed.starts_with('{') && text.trim().lines().count() > 1);
    if whole && let Ok(v) = serde_json::from_str::<Value>(text) {
        return match v {
            Value::Array(items) => items
                .iter()
                .enumerate()
                .map(|(i, v)| (i + 1, from_value(v)))
                .collect(),
            v => {
                let line = text.lines().position(|l| !l.trim().is_empty()).unwrap_or(0) + 1;
                vec![(line, from_value(&v))]
            }
        };
    }
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let l = l.trim();
            !l.is_empty() && !l.starts_with('#') && !l.starts_with("//")
        })
        .map(|(i, l)| (i + 1, parse_line(l)))
        .collect()
}

/// An f32 as a JSON number, written as the shortest decimal that reads back
/// as the same f32 (`format!("{}", x)`). Non-finite values (which no
/// validated coordinate holds, but an f32 result can) become the strings
/// `"inf"`, `"-inf"`, `"nan"`.
pub fn num(x: f32) -> Value {
    if x.is_finite() {
        Value::Number(Number::from_str(&format!("{x}")).expect("f32 Display is a JSON number"))
    } else if x.is_nan() {
        Value::String("nan".into())
    } else if x > 0.0 {
        Value::String("inf".into())
    } else {
        Value::String("-inf".into())
    }
}

/// An f64 as a JSON number, the shortest decimal that reads back as the
/// same f64 (`-0.0` keeps its sign); non-finite values as in [`num`].
pub fn num64(x: f64) -> Value {
    if x.is_finite() {
        let text = if x == 0.0 && x.is_sign_negative() {
            "-0.0".to_string()
        } else {
            format!("{x:?}")
        };
        Value::Number(Number::from_str(&text).expect("f64 Debug is a JSON number"))
    } else if x.is_nan() {
        Value::String("nan".into())
    } else if x > 0.0 {
        Value::String("inf".into())
    } else {
        Value::String("-inf".into())
    }
}

fn vec3_value(v: Vec3) -> Value {
    Value::Array(v.to_array().iter().map(|&x| num(x)).collect())
}

fn vec2_value(v: Vec2) -> Value {
    Value::Array(v.to_array().iter().map(|&x| num(x)).collect())
}

fn ray_fields(m: &mut Map<String, Value>, ray: &Ray, interval: &Interval) {
    let mut r = Map::new();
    r.insert("origin".into(), vec3_value(ray.origin()));
    r.insert("dir".into(), vec3_value(ray.dir()));
    m.insert("ray".into(), Value::Object(r));
    if interval.tmin() != 0.0 || interval.tmin().is_sign_negative() {
        m.insert("tmin".into(), num(interval.tmin()));
    }
    if interval.tmax().is_finite() {
        m.insert("tmax".into(), num(interval.tmax()));
    }
}

/// The query as the JSON object of the case format (no extra fields).
pub fn query_value(q: &Query) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("query".into(), Value::String(q.name().into()));
    match q {
        Query::Slab(i) => {
            ray_fields(&mut m, &i.ray, &i.interval);
            let mut b = Map::new();
            b.insert("min".into(), vec3_value(i.aabb.min()));
            b.insert("max".into(), vec3_value(i.aabb.max()));
            m.insert("box".into(), Value::Object(b));
        }
        Query::Crossing(i) | Query::Winding(i) => {
            m.insert("point".into(), vec2_value(i.point()));
            m.insert(
                "polygon".into(),
                Value::Array(
                    i.polygon()
                        .vertices()
                        .iter()
                        .map(|&v| vec2_value(v))
                        .collect(),
                ),
            );
        }
        Query::Barycentric(i) | Query::Plucker(i) => {
            ray_fields(&mut m, &i.ray, &i.interval);
            m.insert(
                "triangle".into(),
                Value::Array(
                    i.triangle
                        .vertices()
                        .iter()
                        .map(|&v| vec3_value(v))
                        .collect(),
                ),
            );
        }
        Query::RayPolygon(i) => {
            ray_fields(&mut m, &i.ray, &i.interval);
            m.insert(
                "polygon".into(),
                Value::Array(
                    i.polygon
                        .vertices()
                        .iter()
                        .map(|&v| vec3_value(v))
                        .collect(),
                ),
            );
            m.insert("rule".into(), Value::String(i.rule.name().into()));
        }
    }
    m
}

/// Writes a case as one JSONL line: the query's fields, then the extras.
pub fn write_case(case: &Case) -> String {
    let mut m = query_value(&case.query);
    for (k, v) in &case.extra {
        m.insert(k.clone(), v.clone());
    }
    Value::Object(m).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn decimal_is_rounded_once_straight_to_f32() {
        // The spec's example: via f64 this would become 1.0.
        let v: Value = serde_json::from_str("1.000000059604644775390625001").unwrap();
        assert_eq!(
            parse_coord("x", &v).unwrap(),
            1.0 + f32::EPSILON,
            "1 + 2^-23"
        );
        let v: Value = serde_json::from_str("1.000000059604644775390625").unwrap();
        assert_eq!(
            parse_coord("x", &v).unwrap(),
            1.0,
            "an exact tie goes to even"
        );
    }

    #[test]
    fn hex_floats_and_raw_bits_are_read() {
        assert_eq!(parse_coord("x", &json!("0x1.8p-3")).unwrap(), 0.1875);
        assert_eq!(parse_coord("x", &json!("-0x1p0")).unwrap(), -1.0);
        assert_eq!(parse_coord("x", &json!("bits:0x3e400000")).unwrap(), 0.1875);
        assert_eq!(
            parse_coord("x", &json!("0x1p-149")).unwrap(),
            f32::from_bits(1)
        );
        assert!(parse_coord("x", &json!("0x1p128")).is_err());
        assert!(
            parse_coord("x", &json!("bits:0x7fc00000")).is_err(),
            "NaN bits"
        );
        assert!(parse_coord("x", &json!("0x")).is_err());
        assert!(parse_coord("x", &json!("12")).is_err());
    }

    #[test]
    fn out_of_range_decimal_is_an_error_naming_the_field() {
        let err = parse_line(
            r#"{"query": "crossing", "point": [1e39, 0], "polygon": [[0, 0], [1, 0], [1, 1]]}"#,
        )
        .unwrap_err();
        assert!(err.to_string().contains("point[0]"), "{err}");
    }

    #[test]
    fn a_written_case_reads_back_bit_for_bit() {
        let text = r#"{"query": "ray_polygon", "ray": {"origin": [0.1, 1e-30, -1e30], "dir": ["bits:0x00000001", 0, 1]}, "polygon": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "rule": "winding", "tmin": -0.0, "name": "x"}"#;
        let case = parse_line(text).unwrap();
        let again = parse_line(&write_case(&case)).unwrap();
        assert_eq!(again, case);
        let Query::RayPolygon(i) = &again.query else {
            panic!()
        };
        assert_eq!(i.ray.dir().x.to_bits(), 1);
        assert!(i.interval.tmin().is_sign_negative());
        assert_eq!(again.name(), Some("x"));
    }

    #[test]
    fn a_file_may_be_jsonl_an_object_or_an_array() {
        let one = r#"{"query": "winding", "point": [0, 0], "polygon": [[0, 0], [1, 0], [1, 1]]}"#;
        assert_eq!(parse_file(&format!("{one}\n\n{one}\n")).len(), 2);
        assert_eq!(parse_file(&format!("[{one},\n{one},\n{one}]")).len(), 3);
        let pretty =
            serde_json::to_string_pretty(&serde_json::from_str::<Value>(one).unwrap()).unwrap();
        let items = parse_file(&pretty);
        assert_eq!(items.len(), 1);
        assert!(items[0].1.is_ok());
    }

    #[test]
    fn bad_geometry_names_field_and_value() {
        let err = parse_line(r#"{"query": "slab", "ray": {"origin": [0, 0, 0], "dir": [0, 0, 0]}, "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}"#).unwrap_err();
        assert!(err.to_string().contains("ray.dir"), "{err}");
        let err = parse_line(r#"{"query": "slab", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [2, 0, 0], "max": [1, 1, 1]}}"#).unwrap_err();
        assert!(err.to_string().contains("box.min[0] = 2"), "{err}");
        let err =
            parse_line(r#"{"query": "crossing", "point": [0, 0], "polygon": [[0, 0], [1, 0]]}"#)
                .unwrap_err();
        assert!(err.to_string().contains("2 vertices"), "{err}");
        let err = parse_line(r#"{"query": "sphere"}"#).unwrap_err();
        assert!(matches!(err, CaseError::UnknownQuery(_)));
    }
}
