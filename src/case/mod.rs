//! The case-file format shared by the corpus, `check`, `judge`, the
//! campaign and the fuzz targets (`docs/format.md`).
//!
//! One JSON object per line (JSONL); a file holding a single JSON object or
//! an array of objects is read the same way. Coordinates are f32 unless the
//! case says `"arith": "f64"`: a JSON number means the float nearest to its
//! decimal text, **rounded once, directly from the decimal** (the text goes
//! to Rust's correctly rounded parser of that precision, never through
//! another precision); a string holds a hexadecimal float (`"0x1.8p-3"`,
//! rounded to nearest if it has more bits, whatever its exponent) or raw
//! bits (`"bits:0x3e400000"`: exactly 8 hex digits for f32, up to 16 for
//! f64). NaN, infinities and values that round to infinity are rejected,
//! naming the field; a value that rounds to zero reads as zero, in
//! decimal and hex alike. A case may state `cull` (triangles,
//! ray_polygon) and `tie` (2D tests, ray_polygon); a key given twice in an
//! object is an error, and a UTF-8 byte-order mark before a file's first
//! line is skipped.
//!
//! Writers emit the shortest decimal that reads back as the same float
//! (`-0` included), so a case survives a round trip bit for bit.
//!
//! ```
//! use rayproof::case::{parse_line, write_case};
//! let text = r#"{"query": "slab", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [2, 1, 1]}}"#;
//! let case = parse_line(text).unwrap();
//! assert_eq!(parse_line(&write_case(&case)).unwrap(), case);
//! ```

pub use crate::fields::{
    CaseError, ConventionDefaults, Fields, ReadContext, TminFloor, num, num_of, num64, parse_bits,
    parse_hex, parse_hex_float, parse_num, parse_num_raw,
};

use crate::arith::{Precision, Real};
use crate::fields::{Obj, abbreviate, get, lookup, shape};
use crate::json::{self, Raw};
use crate::query::{Convention, Conventions, Cull, Tie};
use crate::{Query, Query64, QueryOf};
use serde_json::{Map, Value};

impl CaseError {
    /// A case naming no test of the registry: the error lists them all.
    pub(crate) fn unknown_query(name: &str) -> CaseError {
        CaseError::UnknownQuery(name.to_string(), crate::TEST_NAMES.join(", "))
    }
}

/// A query with its conventions and the extra fields the case carried
/// (`name`, `note`, `expect`, `claim`, `group`, …), kept so that a
/// rewritten case loses nothing. `Case` is an f32 case; [`Case64`] an f64
/// one.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseOf<F: Real> {
    /// The query.
    pub query: QueryOf<F>,
    /// The conventions the case states (`cull`, `tie`), defaults otherwise.
    pub conventions: Conventions,
    /// Fields other than the query's own, in their original order.
    pub extra: Map<String, Value>,
}

/// An f32 case.
pub type Case = CaseOf<f32>;
/// An f64 case.
pub type Case64 = CaseOf<f64>;

impl<F: Real> CaseOf<F> {
    /// A case with default conventions and no extra fields.
    pub fn new(query: QueryOf<F>) -> Self {
        CaseOf {
            query,
            conventions: Conventions::default(),
            extra: Map::new(),
        }
    }
    /// The `name` field, if any.
    pub fn name(&self) -> Option<&str> {
        self.extra.get("name").and_then(Value::as_str)
    }
}

/// A case of either precision, as `check` and `judge` read them.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyCase {
    /// An f32 case (the default).
    F32(Case),
    /// An f64 case (`arith: "f64"`).
    F64(Case64),
}

impl AnyCase {
    /// The extra fields.
    pub fn extra(&self) -> &Map<String, Value> {
        match self {
            AnyCase::F32(c) => &c.extra,
            AnyCase::F64(c) => &c.extra,
        }
    }
    /// The test's name.
    pub(crate) fn test_name(&self) -> &'static str {
        match self {
            AnyCase::F32(c) => c.query.test_name(),
            AnyCase::F64(c) => c.query.test_name(),
        }
    }
    /// The precision of its coordinates.
    pub(crate) fn precision(&self) -> Precision {
        match self {
            AnyCase::F32(_) => Precision::F32,
            AnyCase::F64(_) => Precision::F64,
        }
    }
    /// The conventions.
    pub fn conventions(&self) -> Conventions {
        match self {
            AnyCase::F32(c) => c.conventions,
            AnyCase::F64(c) => c.conventions,
        }
    }
    /// Whether the test's hits have an exit parameter (a box's).
    pub(crate) fn has_exit(&self) -> bool {
        match self {
            AnyCase::F32(c) => c.query.has_exit(),
            AnyCase::F64(c) => c.query.has_exit(),
        }
    }
    /// Whether the test is 2D (no `t`).
    pub(crate) fn planar(&self) -> bool {
        match self {
            AnyCase::F32(c) => c.query.planar(),
            AnyCase::F64(c) => c.query.planar(),
        }
    }
}

/// The fields every case may hold besides its test's own: the query, its
/// precision and the conventions (everything else is extra).
const COMMON_FIELDS: [&str; 5] = ["query", "arith", "cull", "tie", "tmin_open"];

/// Reads the input of test `T` and wraps it as a query.
fn read_query<T: crate::Variant, F: Real>(fields: &Fields) -> Result<QueryOf<F>, CaseError> {
    T::read::<F>(fields).map(T::wrap)
}

/// The query of test `kind`, read from a case object.
fn query_of<F: Real>(
    obj: &Obj,
    kind: &str,
    context: &ReadContext,
) -> Result<QueryOf<F>, CaseError> {
    let fields = Fields::top(obj, context);
    crate::with_test_named!(
        kind,
        |T| read_query::<T, F>(&fields),
        Err(CaseError::unknown_query(kind))
    )
}

/// The fields test `kind` owns (for telling its fields from the extras).
pub(crate) fn test_fields(kind: &str) -> &'static [&'static str] {
    crate::with_test_named!(kind, |T| T::FIELDS, &[])
}

/// The conventions a case states, checked against its test, over the
/// defaults that apply to it.
fn conventions(
    obj: &Obj,
    kind: &str,
    defaults: &ConventionDefaults,
) -> Result<Conventions, CaseError> {
    let applies: &[Convention] = crate::with_test_named!(kind, |T| T::CONVENTIONS, &[]);
    let mut c = defaults.applied_to(applies);
    for convention in [Convention::Cull, Convention::Tie, Convention::TminOpen] {
        let field = convention.field();
        let Some(v) = lookup(obj, field) else {
            continue;
        };
        if !applies.contains(&convention) {
            return Err(CaseError::NotApplicable {
                field: field.to_string(),
                query: kind.to_string(),
            });
        }
        match convention {
            Convention::Cull => {
                c.cull = match v.as_str() {
                    Some("none") => Cull::None,
                    Some("back") => Cull::Back,
                    _ => return Err(shape(field, "\"none\" or \"back\"", v)),
                }
            }
            Convention::Tie => {
                c.tie = match v.as_str() {
                    Some("left_down") => Tie::LeftDown,
                    Some("right_up") => Tie::RightUp,
                    _ => return Err(shape(field, "\"left_down\" or \"right_up\"", v)),
                }
            }
            Convention::TminOpen => {
                c.tmin_open = match v {
                    Raw::Bool(b) => *b,
                    _ => return Err(shape(field, "true or false", v)),
                }
            }
        }
    }
    Ok(c)
}

/// Reads a case of either precision from a parsed JSON value.
pub(crate) fn from_value_any(v: &Value) -> Result<AnyCase, CaseError> {
    from_raw(&Raw::from_value(v))
}

/// Reads a case of either precision from a [`json::parse`]d value.
pub(crate) fn from_raw(v: &Raw) -> Result<AnyCase, CaseError> {
    from_raw_skipping(v, &[])
}

/// [`from_raw`], leaving the fields named in `skip` out of the extras
/// (a reader that takes them itself, as `judge` takes `claim`).
pub(crate) fn from_raw_skipping(v: &Raw, skip: &[&str]) -> Result<AnyCase, CaseError> {
    from_raw_in(v, skip, &ReadContext::default())
}

/// [`from_raw_skipping`] of a case read from `context` (its mesh paths
/// relative to the case file's folder).
pub(crate) fn from_raw_in(
    v: &Raw,
    skip: &[&str],
    context: &ReadContext,
) -> Result<AnyCase, CaseError> {
    let obj = v
        .as_object()
        .ok_or_else(|| CaseError::NotObject(abbreviate(v)))?;
    let kind = get(obj, "query")?;
    let kind = kind
        .as_str()
        .ok_or_else(|| shape("query", "a string", kind))?;
    let precision = arith_of(v)?;
    let conventions = conventions(obj, kind, &context.defaults)?;
    let own = test_fields(kind);
    let extra: Map<String, Value> = obj
        .iter()
        .filter(|(k, _)| {
            let k = k.as_ref();
            !COMMON_FIELDS.contains(&k) && !own.contains(&k) && !skip.contains(&k)
        })
        .map(|(k, v)| (k.to_string(), v.to_value()))
        .collect();
    Ok(if precision == Precision::F64 {
        AnyCase::F64(CaseOf {
            query: query_of::<f64>(obj, kind, context)?,
            conventions,
            extra,
        })
    } else {
        AnyCase::F32(CaseOf {
            query: query_of::<f32>(obj, kind, context)?,
            conventions,
            extra,
        })
    })
}

/// The precision a case object's `arith` names: f32 when it has none,
/// an error naming the field when it is neither `"f32"` nor `"f64"`.
pub fn arith_of(v: &Raw) -> Result<Precision, CaseError> {
    match v.get("arith") {
        None => Ok(Precision::F32),
        Some(other) => other
            .as_str()
            .and_then(Precision::from_name)
            .ok_or_else(|| shape("arith", "\"f32\" or \"f64\"", other)),
    }
}

/// Reads an f32 case from a parsed JSON value (an f64 case is an error).
pub fn from_value(v: &Value) -> Result<Case, CaseError> {
    match from_value_any(v)? {
        AnyCase::F32(c) => Ok(c),
        AnyCase::F64(_) => Err(CaseError::F64Case),
    }
}

/// Parses one JSON text strictly: a key twice in one object is an error.
/// A UTF-8 byte-order mark before it is skipped.
pub fn parse_json(text: &str) -> Result<Value, CaseError> {
    Ok(parse_raw(text)?.to_value())
}

/// [`json::parse`] after a UTF-8 byte-order mark, with [`CaseError`]s.
pub fn parse_raw(text: &str) -> Result<Raw<'_>, CaseError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    Ok(json::parse(text)?)
}

/// Reads one f32 case from one line (or one JSON text).
pub fn parse_line(text: &str) -> Result<Case, CaseError> {
    match from_raw(&parse_raw(text)?)? {
        AnyCase::F32(c) => Ok(c),
        AnyCase::F64(_) => Err(CaseError::F64Case),
    }
}

/// Reads one case of either precision from one line (or one JSON text).
pub fn parse_any(text: &str) -> Result<AnyCase, CaseError> {
    from_raw(&parse_raw(text)?)
}

/// [`parse_any`] of a line read from `context`.
pub fn parse_any_in(text: &str, context: &ReadContext) -> Result<AnyCase, CaseError> {
    from_raw_in(&parse_raw(text)?, &[], context)
}

/// The cases of a file named `name` whose bytes are `bytes`, read as
/// `check` and `judge` read a file (one reader: [`crate::stream::Records`];
/// JSONL with blank and `#` lines skipped, a text starting with `[` or a
/// name ending in `.json` read whole, overlong and non-UTF-8 lines error
/// items), each with its line (or array position).
pub fn parse_file_any(name: &str, bytes: &[u8]) -> Vec<(usize, Result<AnyCase, CaseError>)> {
    parse_file_in(name, bytes, &ReadContext::default())
}

/// [`parse_file_any`] of a file read from `context` (mesh paths relative
/// to its folder).
pub fn parse_file_in(
    name: &str,
    bytes: &[u8],
    context: &ReadContext,
) -> Vec<(usize, Result<AnyCase, CaseError>)> {
    let source = crate::stream::Source::Memory(name.to_string(), bytes.to_vec());
    crate::stream::Records::new(vec![source])
        .map(|rec| {
            let item = match &rec.text {
                Ok(text) => parse_any_in(text, context),
                Err(e) => Err(CaseError::Read(e.clone())),
            };
            (rec.line, item)
        })
        .collect()
}

/// [`parse_file_any`], f32 cases only (an f64 case is an error item).
#[cfg(test)]
pub(crate) fn parse_file(name: &str, bytes: &[u8]) -> Vec<(usize, Result<Case, CaseError>)> {
    parse_file_any(name, bytes)
        .into_iter()
        .map(|(line, item)| {
            (
                line,
                item.and_then(|c| match c {
                    AnyCase::F32(c) => Ok(c),
                    AnyCase::F64(_) => Err(CaseError::F64Case),
                }),
            )
        })
        .collect()
}

/// The query as the JSON object of the case format (no extra fields; an
/// f64 query carries `"arith": "f64"`).
pub fn query_value<F: Real>(q: &QueryOf<F>) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("query".into(), Value::String(q.test_name().into()));
    if F::PRECISION != 24 {
        m.insert("arith".into(), Value::String("f64".into()));
    }
    q.write_fields(&mut m);
    m
}

/// The JSON fields of non-default conventions.
fn convention_fields(m: &mut Map<String, Value>, c: &Conventions) {
    if c.cull == Cull::Back {
        m.insert("cull".into(), Value::String("back".into()));
    }
    if c.tie == Tie::RightUp {
        m.insert("tie".into(), Value::String("right_up".into()));
    }
    if c.tmin_open {
        m.insert("tmin_open".into(), Value::Bool(true));
    }
}

/// Writes a case as one JSONL line: the query's fields, its conventions,
/// then the extras.
pub fn write_case<F: Real>(case: &CaseOf<F>) -> String {
    let mut m = query_value(&case.query);
    convention_fields(&mut m, &case.conventions);
    for (k, v) in &case.extra {
        m.insert(k.clone(), v.clone());
    }
    Value::Object(m).to_string()
}

/// [`write_case`] of a case of either precision.
pub fn write_any(case: &AnyCase) -> String {
    match case {
        AnyCase::F32(c) => write_case(c),
        AnyCase::F64(c) => write_case(c),
    }
}

/// The f64 query of an f32 one (every coordinate converted exactly).
pub fn widen(q: &Query) -> Query64 {
    q.widen()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fields::parse_coord;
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
    fn huge_exponents_round_alike_in_decimal_and_hex() {
        // Underflow reads as zero, overflow is an error, whatever the size.
        assert_eq!(
            parse_coord("x", &serde_json::from_str("1e-100001").unwrap()).unwrap(),
            0.0
        );
        assert_eq!(parse_coord("x", &json!("0x1p-100001")).unwrap(), 0.0);
        assert_eq!(
            parse_coord("x", &json!("0x1p-99999999999999999999")).unwrap(),
            0.0
        );
        let e = parse_coord("x", &json!("0x1p100001"))
            .unwrap_err()
            .to_string();
        let d = parse_coord("x", &serde_json::from_str("1e100001").unwrap())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("rounds to infinity") && d.contains("rounds to infinity"),
            "{e} / {d}"
        );
        // Half the smallest subnormal is a tie: to even, zero; a bit more rounds up.
        assert_eq!(parse_coord("x", &json!("0x1p-150")).unwrap(), 0.0);
        assert_eq!(
            parse_coord("x", &json!("0x1.000000001p-150")).unwrap(),
            f32::from_bits(1)
        );
        // Many digits: rounded once. 0x1.000001 is the midpoint of 1 and
        // 1 + 2^-23 (to even: 1); any later digit puts it above.
        assert_eq!(parse_coord("x", &json!("0x1.000001")).unwrap(), 1.0);
        assert_eq!(
            parse_coord("x", &json!("0x1.000001000000000000000000000000001")).unwrap(),
            1.0 + f32::EPSILON
        );
        assert_eq!(
            parse_coord("x", &json!("0x1.000001ffffffffffffffffffffffffffffff")).unwrap(),
            1.0 + f32::EPSILON
        );
        assert_eq!(
            parse_num::<f64>("x", &json!("0x1.8p-1074")).unwrap(),
            2.0 * f64::from_bits(1)
        );
    }

    #[test]
    fn hex_floats_round_as_the_exact_value_does() {
        // Up to 13 hex digits and a moderate exponent are exact in f64, whose
        // conversion to f32 is then the one correct rounding.
        let mut z = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20_000 {
            z = z.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let digits = 1 + (z >> 60) as usize % 13;
            let m = (z >> 3) & ((1u64 << (4 * digits)) - 1);
            let point = (z as usize >> 7) % (digits + 1);
            let exp = ((z >> 20) % 400) as i32 - 200;
            let hex = format!("{m:0digits$x}");
            let text = format!("0x{}.{}p{exp}", &hex[..point], &hex[point..]);
            let exact = m as f64 * 2f64.powi(exp - 4 * (digits - point) as i32);
            assert_eq!(parse_hex::<f32>(&text), Some(exact as f32), "{text}");
            assert_eq!(parse_hex::<f64>(&text), Some(exact), "{text}");
        }
    }

    #[test]
    fn bits_take_exact_hex_digits_and_no_sign() {
        assert!(parse_coord("x", &json!("bits:+3f800000")).is_err());
        assert!(parse_coord("x", &json!("bits:0x+3f80000")).is_err());
        assert!(parse_coord("x", &json!("bits:0x3f80")).is_err());
        assert_eq!(parse_coord("x", &json!("bits:0x3f800000")).unwrap(), 1.0);
        assert_eq!(
            parse_num::<f64>("x", &json!("bits:0x3ff0000000000000")).unwrap(),
            1.0
        );
    }

    #[test]
    fn a_key_given_twice_is_an_error_and_a_bom_is_skipped() {
        let dup = r#"{"query": "crossing", "point": [0, 0], "point": [5, 5], "polygon": [[0, 0], [1, 0], [1, 1]]}"#;
        assert_eq!(
            parse_line(dup).unwrap_err(),
            CaseError::DuplicateKey("point".into())
        );
        let nested = r#"{"query": "slab", "ray": {"origin": [0, 0, 0], "origin": [1, 1, 1], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [2, 1, 1]}}"#;
        assert!(matches!(
            parse_line(nested),
            Err(CaseError::DuplicateKey(_))
        ));
        // The same key in different objects is fine; so is a key-like string value.
        let ok = r#"{"query": "slab", "name": "min", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [2, 1, 1]}}"#;
        assert!(parse_line(ok).is_ok());
        let bom = format!("\u{feff}{ok}");
        assert_eq!(parse_file("-", bom.as_bytes()).len(), 1);
        assert!(parse_file("-", bom.as_bytes())[0].1.is_ok());
    }

    #[test]
    fn f64_cases_keep_their_precision_and_negative_zero() {
        let text = r#"{"query": "barycentric", "arith": "f64", "ray": {"origin": [0.1, 0.2, -1], "dir": [-0.0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}"#;
        let AnyCase::F64(c) = parse_any(text).unwrap() else {
            panic!("an f64 case")
        };
        let QueryOf::Barycentric(i) = &c.query else {
            panic!()
        };
        assert_eq!(i.ray.origin().x, 0.1f64);
        assert!(i.ray.dir().x.is_sign_negative());
        let again = parse_any(&write_any(&AnyCase::F64(c.clone()))).unwrap();
        assert_eq!(again, AnyCase::F64(c));
        assert_eq!(parse_line(text).unwrap_err(), CaseError::F64Case);
    }

    #[test]
    fn conventions_are_read_checked_against_the_test_and_written_back() {
        let tri = r#"{"query": "plucker", "cull": "back", "ray": {"origin": [0.2, 0.2, -1], "dir": [0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}"#;
        let c = parse_line(tri).unwrap();
        assert_eq!(c.conventions.cull, Cull::Back);
        assert_eq!(parse_line(&write_case(&c)).unwrap(), c);
        let bad = r#"{"query": "slab", "tie": "right_up", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [2, 1, 1]}}"#;
        assert!(matches!(
            parse_line(bad),
            Err(CaseError::NotApplicable { .. })
        ));
        let odd = r#"{"query": "crossing", "tie": "up", "point": [0, 0], "polygon": [[0, 0], [1, 0], [1, 1]]}"#;
        assert!(matches!(parse_line(odd), Err(CaseError::Shape { .. })));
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
        let jsonl = format!("{one}\n\n# a comment\n{one}\n");
        assert_eq!(parse_file("a.jsonl", jsonl.as_bytes()).len(), 2);
        let array = format!("[{one},\n{one},\n{one}]");
        assert_eq!(parse_file("a.jsonl", array.as_bytes()).len(), 3);
        let pretty =
            serde_json::to_string_pretty(&serde_json::from_str::<Value>(one).unwrap()).unwrap();
        // One object over several lines is a `.json` file's, read whole;
        // in a JSONL file each of its lines is a (bad) case, as `check`
        // reads it.
        let items = parse_file("a.json", pretty.as_bytes());
        assert_eq!(items.len(), 1);
        assert!(items[0].1.is_ok());
        let lines = parse_file("a.jsonl", pretty.as_bytes());
        assert_eq!(lines.len(), pretty.lines().count());
        assert!(lines.iter().all(|(_, item)| item.is_err()));
        // A line that is not UTF-8 is an error item, and the next line is read.
        let mut bytes = b"\xff\n".to_vec();
        bytes.extend_from_slice(one.as_bytes());
        let items = parse_file("a.jsonl", &bytes);
        assert!(matches!(&items[0], (1, Err(CaseError::Read(_)))));
        assert!(matches!(&items[1], (2, Ok(_))));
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
        let err = parse_line(r#"{"query": "torus"}"#).unwrap_err();
        assert!(matches!(err, CaseError::UnknownQuery(..)));
        let err = parse_line(r#"{"query": "sphere", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "sphere": {"center": [0, 0, 0], "radius": -1}}"#).unwrap_err();
        assert!(err.to_string().contains("radius"), "{err}");
        let err = parse_line(r#"{"query": "plane", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "plane": {"normal": [0, 0, 0], "offset": 1}}"#).unwrap_err();
        assert!(err.to_string().contains("normal"), "{err}");
    }
}
