//! Shrinking a case while it stays interesting, and turning it into a
//! corpus entry with `expect` filled in from the exact oracle.
//!
//! A case is *interesting* for what made it worth keeping: the set of f32
//! forms that disagree with the exact answer, and whether an invariant
//! (exact cross-check or certificate) is violated. The minimiser works on
//! the case's JSON form, so it serves every test alike: it tries, for each
//! coordinate, simpler values (0, the nearest integer, the value with its
//! mantissa cut to fewer bits), and for polygons the removal of a vertex,
//! keeping each change that leaves the case valid and as interesting.

use super::campaign::{check_invariants, describe, expect};
use crate::Query;
use crate::case::{Case, from_value, query_value};
use crate::query::Conventions;
use serde_json::{Value, json};

/// What makes a case worth keeping.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Signature {
    /// The f32 forms whose answer differs from the exact one.
    pub disagreeing: Vec<&'static str>,
    /// Whether some invariant is violated (a bug).
    pub violation: bool,
}

/// The forms whose answer differs from the exact one they are judged
/// against, under the case's conventions `c`.
fn disagreeing(query: &Query, c: &Conventions) -> Vec<&'static str> {
    query
        .run_forms_with(c)
        .iter()
        .filter(|f| !f.verdict.agrees(&query.exact_with(&f.judged_under)))
        .map(|f| f.form)
        .collect()
}

impl Signature {
    /// The signature of a query under the default conventions.
    pub fn of(query: &Query) -> Signature {
        Signature::under(query, &Conventions::default())
    }

    /// The signature of a query under the case's conventions `c`.
    pub(crate) fn under(query: &Query, c: &Conventions) -> Signature {
        Signature {
            disagreeing: disagreeing(query, c),
            violation: !check_invariants(query, false).is_empty(),
        }
    }

    /// Whether `query` has this signature. The invariants (the rug
    /// cross-checks, the expensive part) are checked on every trial only
    /// when a violation is what is kept; otherwise once, on the result
    /// ([`corpus_entry`]).
    fn kept_by(&self, query: &Query, c: &Conventions) -> bool {
        disagreeing(query, c) == self.disagreeing
            && (!self.violation || !check_invariants(query, false).is_empty())
    }
    /// Whether there is anything to preserve.
    pub(crate) fn is_interesting(&self) -> bool {
        self.violation || !self.disagreeing.is_empty()
    }
}

/// Simpler values to try in place of `x`, simplest first.
fn simpler(x: f32) -> Vec<f32> {
    let mut out = vec![0.0, x.round()];
    let bits = x.to_bits();
    for keep in 0..23 {
        let mask = !((1u32 << (23 - keep)) - 1);
        out.push(f32::from_bits(bits & mask));
    }
    out.retain(|c| c.is_finite() && c.to_bits() != bits && c.abs() <= x.abs());
    out.dedup_by_key(|c| c.to_bits());
    out
}

/// Paths to the numeric leaves of a JSON value.
fn leaves(v: &Value, path: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
    match v {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                path.push(i);
                leaves(item, path, out);
                path.pop();
            }
        }
        Value::Number(_) | Value::String(_) => out.push(path.clone()),
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[usize]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, &i| v.get_mut(i))
}

const GEOMETRY_FIELDS: [&str; 5] = ["ray", "box", "triangle", "polygon", "point"];

/// Shrinks `query` while `keep` holds of the result, up to `rounds`
/// passes. Returns the smallest query found (the input if nothing shrinks).
pub(crate) fn minimise(query: &Query, keep: impl Fn(&Query) -> bool, rounds: usize) -> Query {
    let mut best = query_value(query);
    let mut best_query = query.clone();
    for _ in 0..rounds {
        let mut changed = false;
        // Drop polygon vertices (keeping at least three).
        if let Some(Value::Array(vs)) = best.get("polygon") {
            for i in (0..vs.len()).rev() {
                let mut trial = best.clone();
                if let Some(Value::Array(vs)) = trial.get_mut("polygon") {
                    if vs.len() <= 3 {
                        break;
                    }
                    vs.remove(i);
                }
                if let Ok(c) = from_value(&Value::Object(trial.clone()))
                    && keep(&c.query)
                {
                    best = trial;
                    best_query = c.query;
                    changed = true;
                }
            }
        }
        // Simplify coordinates.
        for field in GEOMETRY_FIELDS {
            let Some(v) = best.get(field).cloned() else {
                continue;
            };
            // Objects (ray, box) have named parts; treat each as an array.
            let parts: Vec<(Option<&str>, Value)> = match &v {
                Value::Object(o) => o
                    .iter()
                    .map(|(k, v)| (Some(k.as_str()), v.clone()))
                    .collect(),
                other => vec![(None, other.clone())],
            };
            for (key, part) in parts {
                let mut paths = Vec::new();
                leaves(&part, &mut Vec::new(), &mut paths);
                for path in paths {
                    let current = {
                        let mut p = part.clone();
                        let leaf = at(&mut p, &path).cloned();
                        leaf.and_then(|l| crate::fields::parse_coord("", &l).ok())
                    };
                    let Some(x) = current else { continue };
                    for candidate in simpler(x) {
                        let mut trial = best.clone();
                        let target = match key {
                            Some(k) => trial.get_mut(field).and_then(|o| o.get_mut(k)),
                            None => trial.get_mut(field),
                        };
                        let Some(slot) = target.and_then(|t| at(t, &path)) else {
                            continue;
                        };
                        *slot = crate::case::num(candidate);
                        if let Ok(c) = from_value(&Value::Object(trial.clone()))
                            && keep(&c.query)
                        {
                            best = trial;
                            best_query = c.query;
                            changed = true;
                            break;
                        }
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    best_query
}

/// A corpus entry for `case`: minimised while its [`Signature`] stays the
/// same (when it has one worth keeping), with `expect` from the exact
/// oracle, and `name` and `note` as given or derived.
pub fn corpus_entry(case: &Case, name: Option<&str>, note: Option<&str>, shrink: bool) -> Case {
    let c = &case.conventions;
    let sig = Signature::under(&case.query, c);
    let query = if shrink && sig.is_interesting() {
        let shrunk = minimise(&case.query, |q| sig.kept_by(q, c), 8);
        // A shrunk case that breaks an invariant the original kept is not
        // the same case (found only here, where the check runs once).
        if Signature::under(&shrunk, c) == sig {
            shrunk
        } else {
            case.query.clone()
        }
    } else {
        case.query.clone()
    };
    let mut extra = case.extra.clone();
    let name = name
        .map(str::to_string)
        .or_else(|| case.name().map(str::to_string))
        .unwrap_or_else(|| format!("{}-added-{:08x}", query.name(), fingerprint(&query)));
    extra.insert("name".into(), json!(name));
    let derived = derived_note(&query, &sig, c);
    // A note that came with the case describes the case as it was: keep it
    // only if the case is unchanged.
    let kept = (query == case.query).then(|| {
        extra
            .get("note")
            .and_then(Value::as_str)
            .map(str::to_string)
    });
    let note = note
        .map(str::to_string)
        .or(kept.flatten())
        .unwrap_or(derived);
    extra.insert("note".into(), json!(note));
    extra.insert("expect".into(), expect(&query, c));
    Case {
        query,
        conventions: case.conventions,
        extra,
    }
}

/// A note saying what each disagreeing f32 form answers.
fn derived_note(query: &Query, sig: &Signature, c: &Conventions) -> String {
    if sig.violation {
        return format!(
            "invariant violated: {}",
            check_invariants(query, false).join("; ")
        );
    }
    let exact = query.exact_with(c);
    let forms = query.run_forms_with(c);
    let wrong: Vec<String> = forms
        .iter()
        .filter(|f| !f.verdict.agrees(&query.exact_with(&f.judged_under)))
        .map(|f| format!("{} {} says {}", f.precision, f.form, describe(f)))
        .collect();
    if wrong.is_empty() {
        format!("f32 and exact agree: {}", exact.describe())
    } else {
        format!("{}; exact says {}", wrong.join(", "), exact.describe())
    }
}

/// A stable 32-bit fingerprint of a query's case text (FNV-1a).
fn fingerprint(query: &Query) -> u32 {
    let text = Value::Object(query_value(query)).to_string();
    text.bytes().fold(0x811c_9dc5u32, |h, b| {
        (h ^ u32::from(b)).wrapping_mul(0x0100_0193)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::parse_line;

    #[test]
    fn minimising_keeps_the_disagreement_and_simplifies_the_rest() {
        // The fast slab form misses a ray along the min face; exact hits.
        let case = parse_line(r#"{"query": "slab", "ray": {"origin": [-1.37, 0.5, 0], "dir": [1, 0, 0]}, "box": {"min": [0, 0, 0], "max": [1.25, 1.5, 3.75]}}"#).unwrap();
        let sig = Signature::of(&case.query);
        assert_eq!(sig.disagreeing, vec!["fast"]);
        let entry = corpus_entry(&case, None, None, true);
        assert_eq!(Signature::of(&entry.query), sig);
        let shrunk = crate::case::write_case(&Case::new(entry.query.clone()));
        assert!(
            shrunk.len() < crate::case::write_case(&case).len(),
            "{shrunk}"
        );
        assert_eq!(entry.extra["expect"]["hit"], json!(true));
        assert!(entry.name().unwrap().starts_with("slab-added-"));
    }

    #[test]
    fn an_agreeing_case_is_kept_as_it_is() {
        let case = parse_line(r#"{"query": "crossing", "point": [0.3, 0.3], "polygon": [[0, 0], [1, 0], [0, 1]], "name": "x", "note": "y"}"#).unwrap();
        let entry = corpus_entry(&case, None, None, true);
        assert_eq!(entry.query, case.query);
        assert_eq!(entry.name(), Some("x"));
        assert_eq!(entry.extra["note"], json!("y"));
        assert_eq!(entry.extra["expect"]["crossings"], json!(1));
    }
}
