//! The lines `rayproof cases` writes: every generated hard case of the
//! chosen tests and classes, in the case format, ready for another
//! renderer to answer.
//!
//! The CLI and the language bindings (the Python module's `cases()`) share
//! this core, so a binding's cases are the command's, line for line. For
//! each test and class, the cases of global indices `0..count` (of the
//! plan's shard) in order; a mesh group is written whole, each member
//! carrying `group` (shared by the triangles of one ray), and every case
//! carries `class` and `name` (`TEST/CLASS/INDEX`, plus `/MEMBER` in a
//! group).
//!
//! ```
//! use rayproof::harness::export::{Plan, case_lines};
//! let plan = Plan {
//!     tests: vec!["barycentric".into()],
//!     classes: vec!["mesh_edge".into()],
//!     count: 2,
//!     ..Plan::default()
//! };
//! let lines = case_lines(&plan).unwrap();
//! assert!(lines.iter().all(|l| l.contains(r#""class":"mesh_edge""#)));
//! ```

use super::{generate, generate64};
use crate::TEST_NAMES;
use crate::arith::Precision;
use crate::case::{CaseOf, ConventionDefaults, write_case};
use crate::query::Conventions;
use serde_json::{Map, Value, json};
use thiserror::Error;

/// What to write.
#[derive(Debug, Clone, PartialEq, Eq)]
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
    /// The precision of the cases written (f64 cases, `arith: "f64"`, add
    /// the f64-only classes).
    pub precision: Precision,
    /// Write closest-hit cases on this OBJ file (read from this path)
    /// instead of the tests' generated cases.
    pub mesh: Option<String>,
    /// The mesh's path as the cases name it (relative to the folder the
    /// cases are written to); `None`: as read.
    pub mesh_name: Option<String>,
    /// The largest mesh file read, in bytes.
    pub max_mesh_bytes: u64,
    /// Conventions written into every case they apply to.
    pub conventions: ConventionDefaults,
}

impl Default for Plan {
    /// Every test and class, 100 cases each, seed 1, f32: the CLI's
    /// defaults.
    fn default() -> Self {
        Plan {
            tests: TEST_NAMES.iter().map(|s| s.to_string()).collect(),
            classes: Vec::new(),
            count: 100,
            seed: 1,
            shard: (0, 1),
            precision: Precision::F32,
            mesh: None,
            mesh_name: None,
            max_mesh_bytes: crate::mesh::DEFAULT_MAX_BYTES,
            conventions: ConventionDefaults::default(),
        }
    }
}

/// Why a plan was refused (before any case is made).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PlanError {
    /// A test name not in the registry.
    #[error("unknown test {test:?}; the tests are {}", TEST_NAMES.join(", "))]
    UnknownTest {
        /// The name given.
        test: String,
    },
    /// A class that none of the plan's tests has.
    #[error(
        "class {class:?} belongs to none of the tests written; see `rayproof campaign --list-classes`{}",
        if *precision == Precision::F64 { " (f64 cases add near_boundary_f64, huge_tiny_f64, far_offset_f64)" } else { "" }
    )]
    UnknownClass {
        /// The name given.
        class: String,
        /// The precision of the plan's cases.
        precision: Precision,
    },
    /// `count` is 0.
    #[error("--count must be at least 1")]
    ZeroCount,
    /// The mesh could not be read.
    #[error("--mesh {0}")]
    Mesh(String),
    /// A class the mesh cases do not have.
    #[error("--mesh cases have no class {class:?}; the classes are {}", crate::MESH_CLASSES.join(", "))]
    UnknownMeshClass {
        /// The name given.
        class: String,
    },
    /// f64 mesh cases.
    #[error("--mesh cases are f32 (an OBJ file's coordinates read as f32): drop --arith f64")]
    MeshF64,
    /// A shard `k/n` with `n == 0` or `k >= n`.
    #[error("shard {k}/{n} is not one of 0/{n} .. {}/{n}", n.saturating_sub(1))]
    BadShard {
        /// The shard's index.
        k: u64,
        /// The number of shards.
        n: u64,
    },
}

/// Every class of `test` in the precision (f64 adds its own classes).
fn all_classes(precision: Precision, test: &str) -> Vec<&'static str> {
    if precision == Precision::F64 {
        generate64::class_names(test)
    } else {
        generate::class_names(test)
    }
}

/// The classes of `test` this plan writes.
fn classes(plan: &Plan, test: &str) -> Vec<&'static str> {
    all_classes(plan.precision, test)
        .into_iter()
        .filter(|c| plan.classes.is_empty() || plan.classes.iter().any(|p| p == c))
        .collect()
}

/// Checks the plan's names, count and shard before any work.
pub fn validate(plan: &Plan) -> Result<(), PlanError> {
    if plan.mesh.is_some() {
        if plan.precision == Precision::F64 {
            return Err(PlanError::MeshF64);
        }
        for c in &plan.classes {
            if !crate::MESH_CLASSES.contains(&c.as_str()) {
                return Err(PlanError::UnknownMeshClass { class: c.clone() });
            }
        }
        if plan.count == 0 {
            return Err(PlanError::ZeroCount);
        }
        let (k, n) = plan.shard;
        if n == 0 || k >= n {
            return Err(PlanError::BadShard { k, n });
        }
        return Ok(());
    }
    for t in &plan.tests {
        if !TEST_NAMES.contains(&t.as_str()) {
            return Err(PlanError::UnknownTest { test: t.clone() });
        }
    }
    for c in &plan.classes {
        if !plan
            .tests
            .iter()
            .any(|t| all_classes(plan.precision, t).contains(&c.as_str()))
        {
            return Err(PlanError::UnknownClass {
                class: c.clone(),
                precision: plan.precision,
            });
        }
    }
    if plan.count == 0 {
        return Err(PlanError::ZeroCount);
    }
    let (k, n) = plan.shard;
    if n == 0 || k >= n {
        return Err(PlanError::BadShard { k, n });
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

/// The lines of one generated index: several for a mesh group, none when
/// the generator found no valid case for it.
fn index_lines(plan: &Plan, test: &str, class: &str, index: u64) -> Option<Vec<String>> {
    fn lines<F: crate::arith::Real>(
        qs: Vec<crate::QueryOf<F>>,
        test: &str,
        class: &str,
        index: u64,
        defaults: &ConventionDefaults,
    ) -> Vec<String> {
        let group = qs.len() > 1;
        qs.into_iter()
            .enumerate()
            .map(|(m, q)| {
                write_case(&CaseOf {
                    conventions: conventions_of(&q, defaults),
                    query: q,
                    extra: extras(test, class, index, group.then_some(m)),
                })
            })
            .collect()
    }
    let defaults = &plan.conventions;
    if plan.precision == Precision::F64 {
        generate64::generate64(test, class, plan.seed, index)
            .map(|qs| lines(qs, test, class, index, defaults))
    } else {
        generate::generate(test, class, plan.seed, index)
            .map(|g| lines(g.queries, test, class, index, defaults))
    }
}

/// The conventions of `defaults` that apply to the query's test.
fn conventions_of<F: crate::arith::Real>(
    q: &crate::QueryOf<F>,
    defaults: &ConventionDefaults,
) -> Conventions {
    defaults.applied_to(q.conventions())
}

/// The indices of a class this plan's shard writes: `k, k + n, …` below
/// the count.
fn shard_indices(plan: &Plan) -> impl Iterator<Item = u64> {
    let ((k, n), count) = (plan.shard, plan.count);
    std::iter::successors(Some(k), move |&i| i.checked_add(n)).take_while(move |&i| i < count)
}

/// The closest-hit cases of a mesh plan, written one by one.
fn mesh_lines<E: From<PlanError>>(
    plan: &Plan,
    path: &str,
    sink: &mut impl FnMut(String) -> Result<(), E>,
) -> Result<Written, E> {
    let mesh = crate::UserMesh::load(path, plan.mesh_name.as_deref(), plan.max_mesh_bytes)
        .map_err(PlanError::Mesh)?;
    let mut written = Written::default();
    for class in crate::MESH_CLASSES
        .iter()
        .filter(|c| plan.classes.is_empty() || plan.classes.iter().any(|p| p == *c))
    {
        for index in shard_indices(plan) {
            match mesh.case(plan.seed, class, index) {
                Some((q, name)) => {
                    let mut extra = Map::new();
                    extra.insert("class".into(), json!(class));
                    extra.insert("name".into(), json!(name));
                    sink(write_case(&CaseOf {
                        conventions: conventions_of(&q, &plan.conventions),
                        query: q,
                        extra,
                    }))?;
                    written.lines += 1;
                }
                None => written.skipped += 1,
            }
        }
    }
    Ok(written)
}

/// What a run wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Written {
    /// Lines (cases) written.
    pub lines: u64,
    /// Indices the generator found no valid case for (in 64 draws).
    pub skipped: u64,
}

/// Calls `sink` with every line of the plan, in order (no newline), and
/// stops at the first error `sink` returns. The plan is checked first
/// ([`validate`]).
pub fn for_each_line<E: From<PlanError>>(
    plan: &Plan,
    mut sink: impl FnMut(String) -> Result<(), E>,
) -> Result<Written, E> {
    validate(plan)?;
    if let Some(path) = &plan.mesh {
        return mesh_lines(plan, path, &mut sink);
    }
    let mut written = Written::default();
    for test in &plan.tests {
        for class in classes(plan, test) {
            for index in shard_indices(plan) {
                match index_lines(plan, test, class, index) {
                    Some(lines) => {
                        for l in lines {
                            sink(l)?;
                            written.lines += 1;
                        }
                    }
                    None => written.skipped += 1,
                }
            }
        }
    }
    Ok(written)
}

/// Every line of the plan, collected.
pub fn case_lines(plan: &Plan) -> Result<Vec<String>, PlanError> {
    let mut out = Vec::new();
    for_each_line(plan, |l| {
        out.push(l);
        Ok::<(), PlanError>(())
    })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_with_an_unknown_name_or_no_cases_is_refused() {
        let bad = |p: Plan| case_lines(&p).unwrap_err().to_string();
        assert!(
            bad(Plan {
                tests: vec!["slabb".into()],
                ..Plan::default()
            })
            .contains("unknown test \"slabb\"")
        );
        assert!(
            bad(Plan {
                classes: vec!["nope".into()],
                ..Plan::default()
            })
            .contains("class \"nope\"")
        );
        assert!(
            bad(Plan {
                count: 0,
                ..Plan::default()
            })
            .contains("--count")
        );
        assert!(
            bad(Plan {
                shard: (2, 2),
                ..Plan::default()
            })
            .contains("shard 2/2")
        );
    }

    #[test]
    fn shards_partition_the_lines_of_the_whole_plan() {
        let plan = Plan {
            tests: vec!["barycentric".into(), "slab".into()],
            count: 5,
            ..Plan::default()
        };
        let whole = case_lines(&plan).unwrap();
        let mut parts: Vec<String> = (0..2)
            .flat_map(|k| {
                case_lines(&Plan {
                    shard: (k, 2),
                    ..plan.clone()
                })
                .unwrap()
            })
            .collect();
        assert!(!whole.is_empty());
        let mut sorted = whole.clone();
        sorted.sort();
        parts.sort();
        assert_eq!(parts, sorted);
    }
}
