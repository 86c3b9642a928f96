//! What `rayproof check` prints for a case: the exact verdict, the verdict
//! of the slides' f32 form, every other form under `variants`, and whether
//! each agrees (see `docs/format.md`).
//!
//! The exact verdict is decided under the case's conventions (`cull`,
//! `tie`) and prints, besides the spec's fields, `front_face` (triangles
//! and polygons, when the ray meets the plane) and, for slab, `t_exit`.
//! An f64 case (`arith: "f64"`) prints the exact verdict with `t_nearest`,
//! the exact `t` rounded to f64; it has no f32 forms.
//!
//! When a case carries `expect`, the report adds `expect_ok`: whether the
//! exact verdict matches every field `expect` gives (`hit`, `t` and
//! `t_exit` each as a `p/q` string or as the float nearest to it,
//! `location`, `winding`, `crossings`, `front_face`): every field of the
//! exact verdict but the nearest floats, so the exact verdict itself, as
//! `check` prints it without `t_f32`/`t_nearest`, is an `expect` that holds. An `expect` that is not an object, has no
//! field, or has a field other than these is an error row, not a silent
//! pass.

use crate::arith::{Fraction, Precision};
use crate::case::{AnyCase, Case};
use crate::query::{Answer, Conventions, ExactT, ExactVerdict};
pub use crate::verdict::{ExactRow, exact_value_in};
use serde::Serialize;
use serde_json::{Map, Value, json};

/// `t_ulps` of a form's answer against the exact one: the distance from
/// the form's `t` to the float nearest the exact `t`, in units in the last
/// place of the form's `precision`, when both hit.
pub(crate) fn t_ulps(f: &Answer, precision: Precision, e: &ExactVerdict) -> Option<u64> {
    match (f.t, e.exact_t()) {
        (Some(t), Some(exact)) if f.hit && e.hit => {
            Some(precision.ulps(t, exact.round_in(precision)))
        }
        _ => None,
    }
}

/// A form's answer as `check` prints it (under `f32`, and under
/// `variants` with `agree` and `t_ulps`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FormRow {
    /// Hit (inside).
    pub hit: bool,
    /// Its `t` in its own precision (`null` on a miss); absent for 2D.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<Value>,
    /// Its winding number.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub winding: Option<i64>,
    /// Its crossing count.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossings: Option<u64>,
    /// The triangle it hit (closest-hit forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prim: Option<u32>,
    /// Whether its error bound guarantees the answer.
    pub certified: bool,
    /// Whether it decides as the exact test does (variants).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agree: Option<bool>,
    /// Its `t` error in ulps of its precision (variants, both hit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_ulps: Option<u64>,
    /// The tie rule it was judged under, where it is the form's own and
    /// not the case's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tie: Option<crate::query::Tie>,
}

/// A form's entry in a row: what it answered, or why it was not run (it
/// cannot honour the case's conventions).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FormEntry {
    /// The form ran.
    Ran(FormRow),
    /// The form was not run on this case.
    Skipped {
        /// Why.
        skipped: &'static str,
    },
}

impl FormRow {
    fn new(
        form: &crate::FormVerdict,
        e: &ExactVerdict,
        planar: bool,
        with_agree: bool,
        case_tie: crate::query::Tie,
    ) -> FormRow {
        let f = &form.verdict;
        FormRow {
            hit: f.hit,
            t: (!planar).then(|| f.t.map_or(Value::Null, |t| form.precision.num(t))),
            winding: f.winding,
            crossings: f.crossings,
            prim: f.prim,
            certified: form.certified,
            agree: with_agree.then(|| f.agrees(e)),
            t_ulps: if with_agree {
                t_ulps(f, form.precision, e)
            } else {
                None
            },
            tie: (form.judged_under.tie != case_tie).then_some(form.judged_under.tie),
        }
    }
}

/// The other forms of a row, by name, in registry order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Variants(pub Vec<(&'static str, FormEntry)>);

impl Serialize for Variants {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// The row `check` prints for a case (keys in this order; absent ones are
/// not printed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// The line (or array position) from 1.
    pub line: usize,
    /// The test.
    pub query: &'static str,
    /// `f64` for an f64 case.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arith: Option<&'static str>,
    /// The case's `name`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The exact verdict.
    pub exact: ExactRow,
    /// The slides' f32 form.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f32: Option<FormEntry>,
    /// Whether the slides' form decides as the exact test does.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agree: Option<bool>,
    /// The slides' form's `t` error in f32 ulps (both hit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_ulps: Option<u64>,
    /// Every other form.
    #[serde(skip_serializing_if = "variants_empty")]
    pub variants: Variants,
    /// Whether the exact verdict matches the case's `expect`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expect_ok: Option<bool>,
    /// Where the project's other exact forms disagree with the exact
    /// verdict, one message each naming the form (see [`exact_forms`]):
    /// a bug in one of them. Printed only when not empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub forms_disagree: Vec<String>,
    /// The source, when several are read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
}

fn variants_empty(v: &Variants) -> bool {
    v.0.is_empty()
}

/// The fields `expect` may give: every field of the exact verdict but the
/// nearest float (`t_f32`, `t_nearest`), which `t` given as a number covers.
pub const EXPECT_FIELDS: [&str; 8] = [
    "hit",
    "t",
    "t_exit",
    "location",
    "winding",
    "crossings",
    "front_face",
    "prims",
];

/// Whether an expected `t` or `t_exit` matches the exact one: `null` for
/// none, a `"p/q"` string for the fraction itself, or a number for the
/// float of `precision` nearest to it. `None` when `v` is none of these.
fn fraction_matches(v: &Value, exact: Option<&Fraction>, precision: Precision) -> Option<bool> {
    Some(match v {
        Value::Null => exact.is_none(),
        Value::String(s) => exact == Some(&Fraction::parse(s)?),
        Value::Number(n) => {
            let text = n.to_string();
            exact.is_some_and(|t| precision.parse_decimal(&text) == Some(precision.round(t)))
        }
        _ => return None,
    })
}

/// Why a case's `expect` cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ExpectError {
    /// `expect` is not an object.
    #[error("`expect` must be an object, found {0}")]
    NotObject(String),
    /// `expect` is `{}`.
    #[error("`expect` is empty: give some of {fields}", fields = EXPECT_FIELDS.join(", "))]
    Empty,
    /// A field of the wrong kind.
    #[error("`expect.{field}` must be {what}, found {found}")]
    Wrong {
        /// The field.
        field: String,
        /// What it must be.
        what: &'static str,
        /// What it is.
        found: String,
    },
    /// A field no exact verdict has.
    #[error(
        "`expect.{0}` is not a field of an exact verdict (one of {fields})",
        fields = EXPECT_FIELDS.join(", ")
    )]
    Unknown(String),
}

/// Whether the exact verdict matches the case's `expect` object, field by
/// field; `None` when the case has no `expect`; `Err` when `expect` is
/// malformed (not an object, empty, an unknown field, a field of the wrong
/// type). `precision` is the case's, for an `expect.t` given as a number
/// (the float nearest to the exact `t`).
pub fn expect_check(
    extra: &Map<String, Value>,
    e: &ExactVerdict,
    precision: Precision,
) -> Option<Result<bool, ExpectError>> {
    let expect = extra.get("expect")?;
    let Some(expect) = expect.as_object() else {
        return Some(Err(ExpectError::NotObject(expect.to_string())));
    };
    if expect.is_empty() {
        return Some(Err(ExpectError::Empty));
    }
    let mut ok = true;
    for (k, v) in expect {
        let wrong = |what: &'static str| {
            Err(ExpectError::Wrong {
                field: k.clone(),
                what,
                found: v.to_string(),
            })
        };
        let matched = match k.as_str() {
            "hit" => match v.as_bool() {
                Some(b) => b == e.hit,
                None => return Some(wrong("true or false")),
            },
            "t" => match (v, &e.t_root) {
                (Value::Null, _) => e.exact_t().is_none(),
                // An irrational `t` (a sphere's): a root, or its float.
                (Value::String(s), _) if crate::query::Root::parse(s).is_some() => {
                    e.t_root == crate::query::Root::parse(s)
                }
                (Value::Number(n), Some(r)) => {
                    let text = n.to_string();
                    precision.parse_decimal(&text) == Some(ExactT::Root(r).round_in(precision))
                }
                _ => match fraction_matches(v, e.t.as_ref(), precision) {
                    Some(m) => m,
                    None => {
                        return Some(wrong(
                            "a fraction \"p/q\", a root \"root:smaller:A,B,C\", a number or null",
                        ));
                    }
                },
            },
            "t_exit" => match fraction_matches(v, e.t_exit.as_ref(), precision) {
                Some(m) => m,
                None => return Some(wrong("a fraction \"p/q\", a number or null")),
            },
            "location" => match v {
                Value::Null => e.location.is_none(),
                Value::String(s) => e.location.is_some_and(|l| l.name() == s),
                _ => return Some(wrong("a location name or null")),
            },
            "winding" => match v.as_i64() {
                Some(w) => Some(w) == e.winding,
                None => return Some(wrong("an integer")),
            },
            "crossings" => match v.as_u64() {
                Some(c) => Some(c) == e.crossings,
                None => return Some(wrong("a non-negative integer")),
            },
            "front_face" => match v {
                Value::Null => e.front_face.is_none(),
                Value::Bool(b) => e.front_face == Some(*b),
                _ => return Some(wrong("true, false or null")),
            },
            "prims" => {
                let given: Option<Vec<u32>> = v.as_array().and_then(|a| {
                    a.iter()
                        .map(|x| x.as_u64().and_then(|p| u32::try_from(p).ok()))
                        .collect()
                });
                match given {
                    Some(p) => e.prims.as_ref() == Some(&p),
                    None => return Some(wrong("an array of triangle indices")),
                }
            }
            other => {
                return Some(Err(ExpectError::Unknown(other.to_string())));
            }
        };
        ok &= matched;
    }
    Some(Ok(ok))
}

/// Whether the exact verdict matches an f32 case's `expect` (see
/// [`expect_check`]; a malformed `expect` does not match).
pub fn expect_ok(case: &Case, e: &ExactVerdict) -> Option<bool> {
    expect_check(&case.extra, e, Precision::F32).map(|r| r.unwrap_or(false))
}

/// The whole report line for an f32 case read from line `line`, or the
/// error a malformed `expect` gives.
pub fn report(line: usize, case: &Case) -> Value {
    report_any(line, &AnyCase::F32(case.clone()))
}

/// The report line of a case of either precision (an error line for a
/// malformed `expect`).
pub fn report_any(line: usize, case: &AnyCase) -> Value {
    match check_row(line, case) {
        Ok(row) => serde_json::to_value(row).expect("a row always serializes"),
        Err(e) => error_line(line, &e),
    }
}

/// Which of the other exact forms [`check_row`] decides a case with,
/// besides the fast exact form that gives the row's `exact`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossCheck {
    /// None.
    Off,
    /// The robust forms (`t` as the nearest f32 and f64): cheap.
    Robust,
    /// The robust forms, and with the `rug` feature the rug reference and
    /// the test's independent oracles (`exact_naive`, the other reference
    /// formulations).
    All,
}

impl CrossCheck {
    /// The names `check --cross-check` takes, in the order of the variants.
    pub const NAMES: [&'static str; 3] = ["off", "robust", "all"];

    /// The cross-check of a name in [`CrossCheck::NAMES`].
    pub fn from_name(name: &str) -> Option<CrossCheck> {
        match name {
            "off" => Some(CrossCheck::Off),
            "robust" => Some(CrossCheck::Robust),
            "all" => Some(CrossCheck::All),
            _ => None,
        }
    }
}

/// The other exact forms of a case against its fast exact verdict `exact`
/// (under the case's conventions `c`): the robust form with `t` rounded to
/// f32 and to f64 (f32 cases), and under [`CrossCheck::All`] the rug
/// reference and the independent oracles. One message per disagreement,
/// naming the form; every message is a bug in a form.
pub fn exact_forms(
    case: &AnyCase,
    c: &Conventions,
    exact: &ExactVerdict,
    which: CrossCheck,
) -> Vec<String> {
    let mut problems = Vec::new();
    if which == CrossCheck::Off {
        return problems;
    }
    if let AnyCase::F32(case) = case {
        let robust = case.query.robust_with(c);
        if robust != exact.rounded::<f32>() {
            problems.push(format!(
                "robust (f32) {robust:?} != the exact verdict rounded {:?}",
                exact.rounded::<f32>()
            ));
        }
        let robust64 = case.query.robust64_with(c);
        if robust64 != exact.rounded::<f64>() {
            problems.push(format!(
                "robust (f64) {robust64:?} != the exact verdict rounded {:?}",
                exact.rounded::<f64>()
            ));
        }
    }
    #[cfg(feature = "rug")]
    if which == CrossCheck::All {
        let reference = match case {
            AnyCase::F32(case) => case.query.reference_with(c),
            AnyCase::F64(case) => case.query.reference_with(c),
        };
        if reference != *exact {
            problems.push(format!(
                "rug reference ({}) != fast exact ({}): {reference:?} vs {exact:?}",
                reference.describe(),
                exact.describe(),
            ));
        }
        if let AnyCase::F32(case) = case {
            // The independent oracles decide under the default conventions.
            let defaults = Conventions::default();
            let reference = if *c == defaults {
                reference
            } else {
                case.query.reference_with(&defaults)
            };
            problems.extend(case.query.oracle_checks(&reference, false));
        }
    }
    problems
}

/// The typed row of [`report_any`]; `Err` for a malformed `expect`.
pub fn check_row(line: usize, case: &AnyCase) -> Result<CheckRow, ExpectError> {
    check_row_with(line, case, CrossCheck::All)
}

/// [`check_row`], cross-checking the exact verdict by the forms `which`.
pub fn check_row_with(
    line: usize,
    case: &AnyCase,
    which: CrossCheck,
) -> Result<CheckRow, ExpectError> {
    let planar = case.planar();
    let conventions = case.conventions();
    let exact = match case {
        AnyCase::F32(c) => c.query.exact_with(&conventions),
        AnyCase::F64(c) => c.query.exact_with(&conventions),
    };
    let precision = case.precision();
    let expect_ok = expect_check(case.extra(), &exact, precision).transpose()?;
    let mut row = CheckRow {
        line,
        query: case.test_name(),
        arith: (precision == Precision::F64).then_some("f64"),
        name: case
            .extra()
            .get("name")
            .and_then(Value::as_str)
            .map(str::to_string),
        exact: ExactRow::new(&exact, planar, precision),
        f32: None,
        agree: None,
        t_ulps: None,
        variants: Variants::default(),
        expect_ok,
        forms_disagree: exact_forms(case, &conventions, &exact, which),
        file: None,
    };
    if let AnyCase::F32(c) = case {
        // Each form is judged under the case's conventions with its own tie
        // rule: the exact verdict under another rule is decided once.
        let mut other: Option<(crate::query::Conventions, ExactVerdict)> = None;
        let mut exact_for = |f: &crate::FormVerdict| -> ExactVerdict {
            if f.judged_under == conventions {
                return exact.clone();
            }
            match &other {
                Some((k, e)) if *k == f.judged_under => e.clone(),
                _ => {
                    let e = c.query.exact_with(&f.judged_under);
                    other = Some((f.judged_under, e.clone()));
                    e
                }
            }
        };
        let ran = c.query.run_forms_with(&conventions);
        let skipped = c.query.skipped_forms(&conventions);
        let names = c.query.form_precisions();
        for (k, (name, _)) in names.iter().enumerate() {
            let entry = if let Some(f) = ran.iter().find(|f| f.form == *name) {
                let e = exact_for(f);
                if k == 0 {
                    row.agree = Some(f.verdict.agrees(&e));
                    row.t_ulps = t_ulps(&f.verdict, f.precision, &e);
                }
                FormEntry::Ran(FormRow::new(f, &e, planar, k > 0, conventions.tie))
            } else {
                let why = skipped
                    .iter()
                    .find(|(n, _)| n == name)
                    .map_or("not run", |(_, why)| *why);
                FormEntry::Skipped { skipped: why }
            };
            if k == 0 {
                row.f32 = Some(entry);
            } else {
                row.variants.0.push((name, entry));
            }
        }
    }
    Ok(row)
}

/// The error line for an unreadable item.
pub fn error_line(line: usize, error: &dyn std::fmt::Display) -> Value {
    json!({"line": line, "error": error.to_string()})
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::parse_any;

    fn row(text: &str) -> Value {
        report_any(1, &parse_any(text).unwrap())
    }

    const TRI: &str = r#""query": "barycentric", "ray": {"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]"#;

    #[test]
    fn a_back_face_under_cull_back_is_a_miss_for_every_form_that_can_cull() {
        // The ray meets the triangle's back face (D · n > 0 with
        // n = (b − a) × (c − a) = +z): two-sided it is a hit; culled, a miss,
        // for the exact verdict and for every form alike.
        let two_sided = row(&format!("{{{TRI}}}"));
        assert_eq!(two_sided["exact"]["hit"], Value::Bool(true), "{two_sided}");
        let r = row(&format!(r#"{{{TRI}, "cull": "back"}}"#));
        assert_eq!(r["exact"]["hit"], Value::Bool(false), "{r}");
        assert_eq!(r["f32"]["hit"], Value::Bool(false), "{r}");
        assert_eq!(r["agree"], Value::Bool(true), "{r}");
        for (name, v) in r["variants"].as_object().unwrap() {
            assert_eq!(v["hit"], Value::Bool(false), "{name}: {r}");
            assert_eq!(v["agree"], Value::Bool(true), "{name}: {r}");
        }
        // The front face (the ray reversed) still hits under culling.
        let front = row(
            r#"{"query": "barycentric", "cull": "back", "ray": {"origin": [0.25, 0.25, 1], "dir": [0, 0, -1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}"#,
        );
        assert_eq!(front["f32"]["hit"], Value::Bool(true), "{front}");
        assert_eq!(front["agree"], Value::Bool(true), "{front}");
    }

    #[test]
    fn a_form_that_cannot_cull_is_not_run_on_a_culled_case_and_says_so() {
        let r = row(
            r#"{"query": "ray_polygon", "cull": "back", "ray": {"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}, "polygon": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]}"#,
        );
        assert_eq!(r["exact"]["hit"], Value::Bool(false), "{r}");
        assert!(
            r["f32"]["skipped"].as_str().unwrap().contains("cull"),
            "{r}"
        );
        assert!(r.get("agree").is_none(), "{r}");
    }

    #[test]
    fn a_form_with_its_own_tie_rule_is_judged_under_it() {
        // On the square's left edge: the default rule (left/down) puts the
        // point outside, PNPOLY's (right/up) inside; each is right by its rule.
        let r = row(
            r#"{"query": "crossing", "point": [0, 0.5], "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}"#,
        );
        assert_eq!(r["exact"]["hit"], Value::Bool(false), "{r}");
        let pnpoly = &r["variants"]["pnpoly"];
        assert_eq!(pnpoly["hit"], Value::Bool(true), "{r}");
        assert_eq!(pnpoly["agree"], Value::Bool(true), "{r}");
        assert_eq!(pnpoly["tie"], Value::String("right_up".into()), "{r}");
        assert!(r["f32"].get("tie").is_none(), "{r}");
    }

    #[test]
    fn an_expect_with_an_unknown_or_no_field_is_an_error_row() {
        let r = row(&format!(r#"{{{TRI}, "expect": {{"hitt": true}}}}"#));
        assert!(r["error"].as_str().unwrap().contains("expect.hitt"), "{r}");
        let r = row(&format!(r#"{{{TRI}, "expect": {{}}}}"#));
        assert!(r["error"].as_str().unwrap().contains("empty"), "{r}");
        let r = row(&format!(r#"{{{TRI}, "expect": {{"hit": "yes"}}}}"#));
        assert!(r["error"].as_str().is_some(), "{r}");
        let r = row(&format!(
            r#"{{{TRI}, "expect": {{"hit": true, "t": "1/1"}}}}"#
        ));
        assert_eq!(r["expect_ok"], Value::Bool(true), "{r}");
    }

    #[test]
    fn a_numeric_expected_t_is_the_nearest_float() {
        let r = row(&format!(r#"{{{TRI}, "expect": {{"t": 1.0}}}}"#));
        assert_eq!(r["expect_ok"], Value::Bool(true), "{r}");
        let r = row(&format!(r#"{{{TRI}, "expect": {{"t": 1.0000001}}}}"#));
        assert_eq!(r["expect_ok"], Value::Bool(false), "{r}");
    }

    #[test]
    fn f64_cases_print_t_nearest_in_f64_and_no_f32_forms() {
        let r = row(
            r#"{"query": "barycentric", "arith": "f64", "ray": {"origin": [0.1, 0.1, -0.3], "dir": [0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}"#,
        );
        assert_eq!(r["exact"]["t_nearest"], json!(0.3), "{r}");
        assert!(r.get("f32").is_none());
        assert_eq!(r["arith"], json!("f64"));
    }

    #[test]
    fn the_exact_verdict_without_its_nearest_floats_is_an_expect_that_holds() {
        let slab = r#""query": "slab", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [3, 1, 1]}"#;
        let square = r#""query": "winding", "point": [0.5, 0.5], "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]"#;
        for case in [
            TRI.to_string(),
            slab.to_string(),
            slab.replace("[1, 0, 0]", "[-1, 0, 0]"),
            square.to_string(),
        ] {
            let first = row(&format!("{{{case}}}"));
            let mut expect = first["exact"].clone();
            let o = expect.as_object_mut().unwrap();
            o.remove("t_f32");
            for k in o.keys() {
                assert!(EXPECT_FIELDS.contains(&k.as_str()), "{k} of {first}");
            }
            let again = row(&format!("{{{case}, \"expect\": {expect}}}"));
            assert_eq!(again["expect_ok"], json!(true), "{again}");
        }
        let r = row(&format!(r#"{{{slab}, "expect": {{"t_exit": "2/1"}}}}"#));
        assert_eq!(
            r["expect_ok"],
            json!(false),
            "a wrong t_exit is a mismatch: {r}"
        );
        let r = row(&format!(r#"{{{slab}, "expect": {{"t_exit": 3.0}}}}"#));
        assert_eq!(r["expect_ok"], json!(true), "the nearest float: {r}");
    }

    #[test]
    fn culling_and_the_exit_parameter_are_in_the_exact_verdict() {
        let back = row(&format!(
            r#"{{{}, "cull": "back"}}"#,
            TRI.replace("-1]", "1]").replace("[0, 0, 1]", "[0, 0, -1]")
        ));
        assert_eq!(
            back["exact"]["hit"],
            json!(true),
            "the ray from +z meets the front face: {back}"
        );
        let culled = row(&format!(r#"{{{TRI}, "cull": "back"}}"#));
        assert_eq!(culled["exact"]["hit"], json!(false), "{culled}");
        assert_eq!(culled["exact"]["front_face"], json!(false), "{culled}");
        let slab = row(
            r#"{"query": "slab", "ray": {"origin": [0, 0, 0], "dir": [1, 0, 0]}, "box": {"min": [1, -1, -1], "max": [3, 1, 1]}}"#,
        );
        assert_eq!(slab["exact"]["t_exit"], json!("3/1"), "{slab}");
    }
}
