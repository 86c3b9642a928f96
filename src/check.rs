//! What `rayproof check` prints for a case: the exact verdict, the f32
//! verdict of the slides' form, every other f32 form under `variants`, and
//! whether each agrees (see `shared/spec/cases.md`).
//!
//! When a case carries `expect`, the report adds `expect_ok`: whether the
//! exact verdict matches every field `expect` gives (`hit`, `t`,
//! `location`, `winding`, `crossings`).

use crate::Query;
use crate::arith::{Fraction, Real};
use crate::case::{Case, num, num64};
use crate::query::{Answer, ExactVerdict};
use serde_json::{Map, Value, json};

/// The exact verdict as the JSON object `check` prints.
/// 2D queries (`planar`) have no `t` and print none.
pub fn exact_value(e: &ExactVerdict, planar: bool) -> Value {
    let mut m = Map::new();
    m.insert("hit".into(), Value::Bool(e.hit));
    if !planar {
        m.insert(
            "t".into(),
            e.t.as_ref()
                .map_or(Value::Null, |t| Value::String(t.to_string())),
        );
        m.insert(
            "t_f32".into(),
            e.t.as_ref().map_or(Value::Null, |t| num(t.round::<f32>())),
        );
    }
    m.insert(
        "location".into(),
        e.location
            .map_or(Value::Null, |l| Value::String(l.name().into())),
    );
    if let Some(w) = e.winding {
        m.insert("winding".into(), json!(w));
    }
    if let Some(c) = e.crossings {
        m.insert("crossings".into(), json!(c));
    }
    Value::Object(m)
}

/// `t_ulps` of a form's answer against the exact one: the distance from
/// the form's `t` to the float nearest the exact `t`, in units in the last
/// place of the form's `precision` (`"f32"` or `"f64"`), when both hit.
pub fn t_ulps(f: &Answer, precision: &str, e: &ExactVerdict) -> Option<u64> {
    match (f.t, &e.t) {
        (Some(t), Some(exact)) if f.hit && e.hit => Some(if precision == "f64" {
            Real::ulps(t, exact.round::<f64>())
        } else {
            Real::ulps(t as f32, exact.round::<f32>())
        }),
        _ => None,
    }
}

fn f32_value(form: &crate::FormVerdict, e: &ExactVerdict, planar: bool, with_agree: bool) -> Value {
    let (f, certified) = (&form.verdict, form.certified);
    let mut m = Map::new();
    m.insert("hit".into(), Value::Bool(f.hit));
    if !planar {
        m.insert(
            "t".into(),
            f.t.map_or(Value::Null, |t| {
                if form.precision == "f64" {
                    num64(t)
                } else {
                    num(t as f32)
                }
            }),
        );
    }
    if let Some(w) = f.winding {
        m.insert("winding".into(), json!(w));
    }
    if let Some(c) = f.crossings {
        m.insert("crossings".into(), json!(c));
    }
    m.insert("certified".into(), Value::Bool(certified));
    if with_agree {
        m.insert("agree".into(), Value::Bool(f.agrees(e)));
        if let Some(u) = t_ulps(f, form.precision, e) {
            m.insert("t_ulps".into(), json!(u));
        }
    }
    Value::Object(m)
}

/// Whether the exact verdict matches the case's `expect` object, field by
/// field; `None` when the case has no `expect`. An `expect` that is not an
/// object, or holds a field of the wrong type, does not match.
pub fn expect_ok(case: &Case, e: &ExactVerdict) -> Option<bool> {
    let expect = case.extra.get("expect")?;
    let Some(expect) = expect.as_object() else {
        return Some(false);
    };
    let ok = expect.iter().all(|(k, v)| match k.as_str() {
        "hit" => v.as_bool() == Some(e.hit),
        "t" => match v {
            Value::Null => e.t.is_none(),
            Value::String(s) => Fraction::parse(s).is_some_and(|t| e.t.as_ref() == Some(&t)),
            _ => false,
        },
        "location" => match v {
            Value::Null => e.location.is_none(),
            Value::String(s) => e.location.is_some_and(|l| l.name() == s),
            _ => false,
        },
        "winding" => v.as_i64().is_some() && v.as_i64() == e.winding,
        "crossings" => v.as_u64().is_some() && v.as_u64() == e.crossings,
        _ => true,
    });
    Some(ok)
}

/// The whole report line for a case read from line `line`.
pub fn report(line: usize, case: &Case) -> Value {
    let exact = case.query.exact();
    let forms = case.query.run_forms();
    let planar = matches!(case.query, Query::Crossing(_) | Query::Winding(_));
    let mut m = Map::new();
    m.insert("line".into(), json!(line));
    m.insert("query".into(), Value::String(case.query.name().into()));
    if let Some(name) = case.name() {
        m.insert("name".into(), Value::String(name.into()));
    }
    m.insert("exact".into(), exact_value(&exact, planar));
    let primary = &forms[0].verdict;
    m.insert("f32".into(), f32_value(&forms[0], &exact, planar, false));
    m.insert("agree".into(), Value::Bool(primary.agrees(&exact)));
    if let Some(u) = t_ulps(primary, forms[0].precision, &exact) {
        m.insert("t_ulps".into(), json!(u));
    }
    if forms.len() > 1 {
        let variants: Map<String, Value> = forms[1..]
            .iter()
            .map(|f| (f.form.to_string(), f32_value(f, &exact, planar, true)))
            .collect();
        m.insert("variants".into(), Value::Object(variants));
    }
    if let Some(ok) = expect_ok(case, &exact) {
        m.insert("expect_ok".into(), Value::Bool(ok));
    }
    Value::Object(m)
}

/// The error line for an unreadable item.
pub fn error_line(line: usize, error: &dyn std::fmt::Display) -> Value {
    json!({"line": line, "error": error.to_string()})
}
