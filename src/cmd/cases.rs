//! `rayproof cases`: every generated case of the chosen tests and
//! classes, in the case format, ready for another renderer to answer.

use super::{output_failure, stdout};
use anyhow::{Context, Result, bail};
use rayproof::case::{Case64, CaseOf, write_case};
use rayproof::harness::{generate, generate64};
use rayproof::{Query, Query64, TEST_NAMES};
use serde_json::{Map, Value, json};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// What `cases` writes.
pub struct Plan {
    /// Tests (registry names).
    pub tests: Vec<String>,
    /// Classes; empty for every class of each test.
    pub classes: Vec<String>,
    /// Cases per test × class (global indices `0..count`).
    pub count: u64,
    /// The generators' seed.
    pub seed: u64,
    /// `(k, n)`: this run takes the indices `i` with `i % n == k`.
    pub shard: (u64, u64),
    /// Write f64 cases (`arith: "f64"`), with the f64-only classes.
    pub f64: bool,
}

/// Every class of `test` in the precision (f64 adds its own classes).
fn all_classes(f64: bool, test: &str) -> Vec<&'static str> {
    if f64 {
        generate64::class_names(test)
    } else {
        generate::class_names(test)
    }
}

/// The classes of `test` this plan writes.
fn classes(plan: &Plan, test: &str) -> Vec<&'static str> {
    all_classes(plan.f64, test)
        .into_iter()
        .filter(|c| plan.classes.is_empty() || plan.classes.iter().any(|p| p == c))
        .collect()
}

/// Checks the plan's names before any work.
pub fn validate(plan: &Plan) -> Result<()> {
    for t in &plan.tests {
        if !TEST_NAMES.contains(&t.as_str()) {
            bail!(
                "unknown test {t:?}; the tests are {}",
                TEST_NAMES.join(", ")
            );
        }
    }
    for c in &plan.classes {
        if !plan
            .tests
            .iter()
            .any(|t| all_classes(plan.f64, t).contains(&c.as_str()))
        {
            bail!(
                "class {c:?} belongs to none of the tests written; see `rayproof campaign --list-classes`{}",
                if plan.f64 {
                    " (f64 cases add near_boundary_f64, huge_tiny_f64, far_offset_f64)"
                } else {
                    ""
                }
            );
        }
    }
    if plan.count == 0 {
        bail!("--count must be at least 1");
    }
    Ok(())
}

fn extras(test: &str, class: &str, index: u64, member: Option<usize>) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("class".into(), json!(class));
    let base = format!("{test}/{class}/{index}");
    match member {
        Some(k) => {
            m.insert("name".into(), json!(format!("{base}/{k}")));
            m.insert("group".into(), json!(base));
        }
        None => {
            m.insert("name".into(), json!(base));
        }
    }
    m
}

/// Writes the plan's cases to `out` (a file, checked first) or standard
/// output.
pub fn run(plan: &Plan, out: Option<&Path>) -> Result<ExitCode> {
    validate(plan)?;
    let mut sink: Box<dyn Write> = match out {
        Some(p) => {
            if let Some(parent) = p.parent().filter(|d| !d.as_os_str().is_empty())
                && !parent.is_dir()
            {
                bail!(
                    "cannot write {}: {} is not a directory",
                    p.display(),
                    parent.display()
                );
            }
            Box::new(std::io::BufWriter::new(
                std::fs::File::create(p).with_context(|| format!("creating {}", p.display()))?,
            ))
        }
        None => Box::new(stdout()),
    };
    let (k, n) = plan.shard;
    let mut written = 0u64;
    let mut skipped = 0u64;
    let result = (|| -> std::io::Result<()> {
        for test in &plan.tests {
            for class in classes(plan, test) {
                let mut index = k;
                while index < plan.count {
                    let lines: Vec<String> = if plan.f64 {
                        let qs: Vec<Query64> = generate64::generate64(
                            test, class, plan.seed, index,
                        )
                        .unwrap_or_else(|| {
                            skipped += 1;
                            Vec::new()
                        });
                        let group = qs.len() > 1;
                        qs.into_iter()
                            .enumerate()
                            .map(|(m, q)| {
                                let c: Case64 = CaseOf {
                                    query: q,
                                    conventions: Default::default(),
                                    extra: extras(test, class, index, group.then_some(m)),
                                };
                                write_case(&c)
                            })
                            .collect()
                    } else {
                        let qs: Vec<Query> = generate::generate(test, class, plan.seed, index)
                            .map_or_else(
                                || {
                                    skipped += 1;
                                    Vec::new()
                                },
                                |g| g.queries,
                            );
                        let group = qs.len() > 1;
                        qs.into_iter()
                            .enumerate()
                            .map(|(m, q)| {
                                let c = CaseOf {
                                    query: q,
                                    conventions: Default::default(),
                                    extra: extras(test, class, index, group.then_some(m)),
                                };
                                write_case(&c)
                            })
                            .collect()
                    };
                    for l in lines {
                        sink.write_all(l.as_bytes())?;
                        sink.write_all(b"\n")?;
                        written += 1;
                    }
                    match index.checked_add(n) {
                        Some(i) => index = i,
                        None => break,
                    }
                }
            }
        }
        sink.flush()
    })();
    if let Err(e) = result {
        return output_failure(
            e,
            out.map_or("standard output".to_string(), |p| p.display().to_string())
                .as_str(),
        );
    }
    note!("wrote {written} cases");
    if skipped > 0 {
        note!("{skipped} indices skipped: the generator found no valid case for them in 64 draws");
    }
    Ok(ExitCode::SUCCESS)
}
