//! The differential campaign: every generated case decided by every f32
//! form and exactly, tallied per test × form × class, with the exact
//! oracles cross-checked against each other on the same cases.

use super::generate::{self, Generated};
use crate::arith::Precision;
use crate::case::query_value;
use crate::query::{Answer, Conventions, ExactVerdict, Robust, RobustOf, Tie};
use crate::{FormVerdict, Query};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::time::Instant;

mod checks;
pub use checks::{
    CHECKED_CONVENTIONS, Truth, certificate_checks, check_invariants, reference_check_under,
    reference_checks,
};
mod merge;
pub use merge::{MergeError, merge_reports, validate_report};

/// Upper edges of the `t_ulps` histogram buckets (the last is open).
pub const T_ULPS_BUCKETS: [u64; 7] = [0, 1, 2, 4, 16, 256, 65536];
/// Upper edges of the margin histogram buckets, in roundings (the last is open).
pub const MARGIN_BUCKETS: [f64; 6] = [0.0, 1.0, 16.0, 256.0, 65536.0, 16_777_216.0];
/// How many sample cases a cell keeps.
pub const SAMPLES_PER_CELL: usize = 5;
/// How many oracle failures a report keeps in full.
pub const FAILURES_KEPT: usize = 50;
/// The largest report `campaign merge` reads (64 MiB; a report of every
/// test and class is well under 1 MiB): a file of any kind (a device, a
/// pipe) is read until this limit is passed, then refused.
pub const MAX_REPORT_BYTES: u64 = 64 << 20;

fn bucket<T: PartialOrd>(edges: &[T], x: T) -> usize {
    edges.iter().position(|e| x <= *e).unwrap_or(edges.len())
}

/// A case kept as an example: what was wrong, and the case itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    /// 2 for a wrong decision, 1 for a t error only.
    pub severity: u8,
    /// The t error in ulps (0 when not both hit).
    pub t_ulps: u64,
    /// The case index within its class.
    pub index: u64,
    /// The position within a mesh group.
    pub member: usize,
    /// The case, as a line of the case format.
    pub case: Value,
}

impl Sample {
    fn key(&self) -> (std::cmp::Reverse<u8>, std::cmp::Reverse<u64>, u64, usize) {
        (
            std::cmp::Reverse(self.severity),
            std::cmp::Reverse(self.t_ulps),
            self.index,
            self.member,
        )
    }
}

/// Counts for one test × f32 form × class.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cell {
    /// Queries decided.
    pub cases: u64,
    /// Same decision as exact.
    pub agree: u64,
    /// f32 hit (inside), exact miss (outside).
    pub false_hit: u64,
    /// f32 miss, exact hit.
    pub false_miss: u64,
    /// Same inside/outside but a different winding number.
    pub wrong_winding: u64,
    /// Answers the form's error bound guarantees (see `rayproof::bound`).
    pub certified: u64,
    /// Both hit: histogram of the t error in ulps (buckets [`T_ULPS_BUCKETS`]).
    pub t_ulps_hist: [u64; 8],
    /// Largest t error in ulps where both hit.
    pub t_ulps_max: u64,
    /// Disagreements: histogram of the exact margin (buckets [`MARGIN_BUCKETS`]).
    pub disagree_margin_hist: [u64; 7],
    /// Largest exact margin (in roundings) of any disagreement.
    pub disagree_margin_max: f64,
    /// The worst cases, most severe first.
    pub samples: Vec<Sample>,
    /// The tie rule the form declares and is judged under, where it is
    /// not the campaign's default ([`crate::own_tie`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tie: Option<Tie>,
}

impl Cell {
    /// Disagreements of any kind.
    pub(crate) fn disagree(&self) -> u64 {
        self.false_hit + self.false_miss + self.wrong_winding
    }

    fn add_sample(&mut self, s: Sample) {
        self.samples.push(s);
        self.samples.sort_by_key(Sample::key);
        self.samples.truncate(SAMPLES_PER_CELL);
    }

    /// Adds another cell's counts.
    pub(crate) fn merge(&mut self, o: &Cell) {
        self.cases += o.cases;
        self.agree += o.agree;
        self.false_hit += o.false_hit;
        self.false_miss += o.false_miss;
        self.wrong_winding += o.wrong_winding;
        self.certified += o.certified;
        for (a, b) in self.t_ulps_hist.iter_mut().zip(&o.t_ulps_hist) {
            *a += b;
        }
        self.t_ulps_max = self.t_ulps_max.max(o.t_ulps_max);
        for (a, b) in self
            .disagree_margin_hist
            .iter_mut()
            .zip(&o.disagree_margin_hist)
        {
            *a += b;
        }
        self.disagree_margin_max = self.disagree_margin_max.max(o.disagree_margin_max);
        self.tie = self.tie.or(o.tie);
        for s in &o.samples {
            self.add_sample(s.clone());
        }
    }

    /// [`Cell::merge`], taking the other cell's samples instead of copying them.
    fn merge_owned(&mut self, mut o: Cell) {
        let samples = std::mem::take(&mut o.samples);
        self.merge(&o);
        self.samples.extend(samples);
        self.samples.sort_by_key(Sample::key);
        self.samples.truncate(SAMPLES_PER_CELL);
    }
}

/// Watertightness of one f32 form (or the exact test) over mesh groups.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Watertight {
    /// Groups cast (one ray through a shared edge or vertex each).
    pub groups: u64,
    /// Groups where no triangle was hit: a hole.
    pub holes: u64,
    /// Holes where the exact ray passes through the surface
    /// ([`crate::query::triangle::HoleKind::Crack`]).
    #[serde(default)]
    pub cracks: u64,
    /// Holes at a silhouette, where a watertight renderer rightly misses
    /// ([`crate::query::triangle::HoleKind::Graze`]).
    #[serde(default)]
    pub grazes: u64,
    /// Groups where exactly one triangle was hit.
    pub single: u64,
    /// Groups where two or more triangles were hit.
    pub multiple: u64,
}

impl Watertight {
    fn record(&mut self, hits: usize, hole: Option<crate::query::triangle::HoleKind>) {
        use crate::query::triangle::HoleKind;
        self.groups += 1;
        match hits {
            0 => {
                self.holes += 1;
                match hole {
                    Some(HoleKind::Crack) => self.cracks += 1,
                    Some(HoleKind::Graze) => self.grazes += 1,
                    None => {}
                }
            }
            1 => self.single += 1,
            _ => self.multiple += 1,
        }
    }
    fn merge(&mut self, o: &Watertight) {
        self.groups += o.groups;
        self.holes += o.holes;
        self.cracks += o.cracks;
        self.grazes += o.grazes;
        self.single += o.single;
        self.multiple += o.multiple;
    }
}

/// An exact oracle that disagreed with another, or a generator whose claim
/// did not hold: a bug.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Failure {
    /// The test.
    pub test: String,
    /// The class.
    pub class: String,
    /// The case index.
    pub index: u64,
    /// What disagreed.
    pub what: String,
    /// The case.
    pub case: Value,
}

/// Throughput of one test in one run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Queries decided.
    pub queries: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// The whole report of a campaign (or of merged shards).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Report {
    /// The seed.
    pub seed: u64,
    /// Cases requested per test × class (`null` for a time-boxed run).
    pub cases_per_class: Option<u64>,
    /// The shards this report covers, as `K/N` strings.
    pub shards: Vec<String>,
    /// The tests the plan ran.
    #[serde(default)]
    pub tests: Vec<String>,
    /// The classes the plan named (empty: every class of each test).
    #[serde(default)]
    pub classes: Vec<String>,
    /// `test/class` → cases (generator indices) actually run.
    #[serde(default)]
    pub cases_run: BTreeMap<String, u64>,
    /// Whether `--time` stopped a test before its case count: such a
    /// report covers an unknown share of its plan, and merge refuses it
    /// (unless `--partial`, which labels the result).
    #[serde(default)]
    pub truncated: bool,
    /// `test/form/class` → counts.
    pub cells: BTreeMap<String, Cell>,
    /// `test/class` → form (or `exact`) → watertightness.
    pub watertight: BTreeMap<String, BTreeMap<String, Watertight>>,
    /// Queries with a disagreement (or a failed invariant) whose robust
    /// decision was checked against the rug reference.
    #[serde(default)]
    pub reference_checks: u64,
    /// Queries cross-checked in full against the rug reference (every
    /// [`REFERENCE_EVERY`]-th case).
    #[serde(default)]
    pub reference_full: u64,
    /// How many oracle failures were found.
    pub failures_total: u64,
    /// The first [`FAILURES_KEPT`] of them, by test, class, index.
    pub failures: Vec<Failure>,
    /// Per test, throughput (not part of the deterministic result).
    pub timing: BTreeMap<String, Timing>,
}

impl Report {
    /// Adds another report (another shard) into this one.
    pub fn merge(&mut self, o: &Report) {
        for (k, c) in &o.cells {
            self.cells.entry(k.clone()).or_default().merge(c);
        }
        for (k, forms) in &o.watertight {
            let mine = self.watertight.entry(k.clone()).or_default();
            for (f, w) in forms {
                mine.entry(f.clone()).or_default().merge(w);
            }
        }
        self.failures_total += o.failures_total;
        self.reference_checks += o.reference_checks;
        self.reference_full += o.reference_full;
        self.failures.extend(o.failures.iter().cloned());
        // No two failures are the same (shards are disjoint, tests differ):
        // the list is the first FAILURES_KEPT of failures_total.
        self.failures
            .sort_by(|a, b| (&a.test, &a.class, a.index).cmp(&(&b.test, &b.class, b.index)));
        self.failures.truncate(FAILURES_KEPT);
        for (k, t) in &o.timing {
            let mine = self.timing.entry(k.clone()).or_default();
            mine.queries += t.queries;
            mine.seconds += t.seconds;
        }
        self.shards.extend(o.shards.iter().cloned());
        self.shards.sort();
        for (k, n) in &o.cases_run {
            *self.cases_run.entry(k.clone()).or_default() += n;
        }
        self.truncated |= o.truncated;
    }

    /// Total queries decided.
    pub(crate) fn total_queries(&self) -> u64 {
        let mut seen = BTreeMap::new();
        for (k, c) in &self.cells {
            // Every form of a test sees the same queries: count one form.
            let mut parts = k.split('/');
            let (test, _form, class) = (parts.next(), parts.next(), parts.next());
            seen.entry((test, class)).or_insert(c.cases);
        }
        seen.values().sum()
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Tests to run (registry names).
    pub tests: Vec<String>,
    /// Classes to run; empty for all classes of each test.
    pub classes: Vec<String>,
    /// Cases per test × class; `None` with a time budget means "until the time is up".
    pub cases: Option<u64>,
    /// The seed.
    pub seed: u64,
    /// Wall-clock budget in seconds for the whole run, shared evenly by the tests.
    pub time: Option<f64>,
    /// `(k, n)`: this run takes the indices `i` with `i % n == k`.
    pub shard: (u64, u64),
}

/// Progress callback: `(queries done so far in this test, disagreements so far)`.
pub type Progress<'a> = &'a (dyn Fn(&str, u64, u64) + Sync);

/// The partial result of some cases: merged into the report.
#[derive(Default)]
struct Partial {
    reference_checks: u64,
    reference_full: u64,
    /// `(form, class)` → counts (the test is fixed within a run).
    cells: BTreeMap<(&'static str, &'static str), Cell>,
    /// `class` → form (or `exact`) → watertightness.
    watertight: BTreeMap<&'static str, BTreeMap<&'static str, Watertight>>,
    failures: Vec<Failure>,
    failures_total: u64,
    queries: u64,
}

impl Partial {
    fn merge(mut self, o: Partial) -> Partial {
        for (k, c) in o.cells {
            self.cells.entry(k).or_default().merge_owned(c);
        }
        for (k, forms) in o.watertight {
            let mine = self.watertight.entry(k).or_default();
            for (f, w) in forms {
                mine.entry(f).or_default().merge(&w);
            }
        }
        self.failures.extend(o.failures);
        self.failures.sort_by_key(|f| f.index);
        self.failures.truncate(FAILURES_KEPT);
        self.failures_total += o.failures_total;
        self.queries += o.queries;
        self.reference_checks += o.reference_checks;
        self.reference_full += o.reference_full;
        self
    }
}

fn case_value(query: &Query, extra: Vec<(&str, Value)>) -> Value {
    let mut m = query_value(query);
    for (k, v) in extra {
        m.insert(k.to_string(), v);
    }
    Value::Object(m)
}

/// The case line of a kept sample: its query regenerated from the seed
/// and index, with the form's answer and the exact one in the note and
/// the exact verdict as `expect` (so `rayproof check` reproduces it).
fn sample_case(test: &str, form: &str, class: &str, seed: u64, s: &Sample) -> Value {
    let Some(query) = generate::generate(test, class, seed, s.index)
        .and_then(|g| g.queries.into_iter().nth(s.member))
    else {
        return Value::Null;
    };
    let group = generate::generate(test, class, seed, s.index).is_some_and(|g| g.queries.len() > 1);
    let name = format!("{test}/{class}/{}", s.index)
        + &if group {
            format!("/{}", s.member)
        } else {
            String::new()
        };
    let Some(f) = query.run_forms().into_iter().find(|f| f.form == form) else {
        return Value::Null;
    };
    let exact = query.exact();
    let tu = (s.t_ulps > 0).then_some(s.t_ulps);
    let note = format!(
        "campaign seed {seed}: {} {form} says {}, exact says {}{}",
        f.precision,
        describe(&f),
        exact.describe(),
        tu.map(|u| format!(", t off by {u} ulps"))
            .unwrap_or_default()
    );
    // The corpus's rule for `expect`: every field `check` accepts.
    let expect = expect(&query, &Conventions::default());
    case_value(
        &query,
        vec![
            ("name", json!(format!("{name}/{form}"))),
            ("note", json!(note)),
            ("expect", expect),
        ],
    )
}

/// The `expect` object of a query: its exact verdict (`t` as `p/q`).
pub(crate) fn expect(query: &Query, c: &Conventions) -> Value {
    let mut e = crate::verdict::exact_value(&query.exact_with(c), query.planar());
    if let Some(o) = e.as_object_mut() {
        o.remove("t_f32");
    }
    e
}

/// A form's answer in words, for notes and failure messages: its `t` as
/// its own precision prints it.
pub fn describe(f: &FormVerdict) -> String {
    let v = &f.verdict;
    let what = if v.hit { "hit" } else { "miss" };
    match (v.t, v.winding) {
        (_, Some(w)) => format!("{what} (winding {w})"),
        (Some(t), _) if f.precision == Precision::F64 => format!("{what} at t = {t}"),
        (Some(t), _) => format!("{what} at t = {}", t as f32),
        _ => what.to_string(),
    }
}

/// A robust verdict in words.
pub(crate) fn describe_robust(r: &Robust) -> String {
    let what = if r.hit { "hit" } else { "miss" };
    let loc = r
        .location
        .map(|l| format!(" ({})", l.name()))
        .unwrap_or_default();
    match (r.t, r.winding) {
        (_, Some(w)) => format!("{what}{loc} (winding {w})"),
        (Some(t), _) => format!("{what}{loc} at t ≈ {t}"),
        _ => format!("{what}{loc}"),
    }
}

/// `t_ulps` of an f32 form's answer against a robust verdict: the
/// distance from its `t` to the f32 nearest the exact `t`, when both hit.
pub(crate) fn t_ulps_robust(f: &Answer, r: &Robust) -> Option<u64> {
    match (f.t, r.t) {
        (Some(t), Some(exact)) if f.hit && r.hit => Some(crate::arith::Real::ulps(t as f32, exact)),
        _ => None,
    }
}

/// `t_ulps` of an f64 form's answer against the robust verdict with `t`
/// the f64 nearest the exact `t`: in f64 ulps, when both hit.
pub(crate) fn t_ulps_robust64(f: &Answer, r: &RobustOf<f64>) -> Option<u64> {
    match (f.t, r.t) {
        (Some(t), Some(exact)) if f.hit && r.hit => Some(crate::arith::Real::ulps(t, exact)),
        _ => None,
    }
}

/// `t_ulps` of form `f`'s answer on `query` against the robust verdict,
/// in the form's precision: f64 forms against the exact `t` rounded to
/// f64 (computed once into `robust64`, shared by the forms of a query).
fn form_t_ulps(
    query: &Query,
    f: &FormVerdict,
    robust: &Robust,
    robust64: &mut Option<RobustOf<f64>>,
) -> Option<u64> {
    let v = &f.verdict;
    if f.precision == Precision::F64 {
        if v.hit && robust.hit {
            let r = robust64.get_or_insert_with(|| query.robust64_with(&Conventions::default()));
            t_ulps_robust64(v, r)
        } else {
            None
        }
    } else {
        t_ulps_robust(v, robust)
    }
}

/// How bad an answer is, for the samples: 2 for a wrong decision, 1 for a
/// right one with its `t` off, 0 for a right one.
fn severity(agree: bool, t_ulps: Option<u64>) -> u8 {
    if !agree {
        2
    } else {
        u8::from(t_ulps.unwrap_or(0) > 0)
    }
}

/// The forms of `test` (its registry forms, f32 and f64), in registry
/// order; empty for an unknown test.
pub fn test_forms(test: &str) -> Vec<&'static str> {
    generate::class_names(test)
        .into_iter()
        .find_map(|c| generate::generate(test, c, 1, 0))
        .map(|g| {
            g.queries[0]
                .form_precisions()
                .into_iter()
                .map(|(form, _)| form)
                .collect()
        })
        .unwrap_or_default()
}

/// One case in this many is cross-checked in full against the rug
/// reference in the campaign ([`reference_checks`]: every convention,
/// fractions, the reference oracles against each other); every other
/// query where an f32 form disagrees has its decision checked against the
/// reference under the default conventions.
pub const REFERENCE_EVERY: u64 = 256;

/// Runs one case of one class: every query of the generated group.
fn run_case(test: &str, class: &'static str, seed: u64, index: u64, part: &mut Partial) {
    let Some(Generated {
        queries,
        simple,
        claim,
    }) = generate::generate(test, class, seed, index)
    else {
        part.failures_total += 1;
        part.failures.push(Failure {
            test: test.into(),
            class: class.into(),
            index,
            what: "the generator produced no valid case in 64 draws".into(),
            case: Value::Null,
        });
        return;
    };
    let group = queries.len() > 1;
    let mut group_hits: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut exact_hits = 0;
    // The exactly hit triangles of a group and their ray, to tell a
    // crack from a graze when a form misses them all.
    let mut touched: Vec<[[f64; 3]; 3]> = Vec::new();
    let mut touched_ray = None;
    for (member, query) in queries.iter().enumerate() {
        let robust = query.robust();
        if group
            && robust.hit
            && let Some((ray, triangle)) = query.triangle_coords()
        {
            touched.push(triangle);
            touched_ray.get_or_insert(ray);
        }
        let forms: Vec<FormVerdict> = query.run_forms();
        part.queries += 1;
        let name = || {
            format!("{test}/{class}/{index}")
                + &if group {
                    format!("/{member}")
                } else {
                    String::new()
                }
        };
        let mut truth = Truth::new(query, Conventions::default(), robust);
        let mut problems = certificate_checks(&mut truth, &forms);
        if let Some(c) = claim
            && robust.location != Some(c)
        {
            problems.push(format!(
                "the class claims location {} but the exact oracle says {}",
                c.name(),
                describe_robust(&robust)
            ));
        }
        let disagreement = forms.iter().any(|f| !truth.agrees(f));
        // The margin of a disagreement, computed with its reference check.
        let mut disagreement_margin = None;
        if index.is_multiple_of(REFERENCE_EVERY) {
            part.reference_full += 1;
            problems.extend(reference_checks(query, simple));
        } else if disagreement || !problems.is_empty() {
            part.reference_checks += 1;
            let (reference, m) = query.reference_and_margin(&robust);
            disagreement_margin = Some(m);
            if reference != robust {
                problems.push(format!(
                    "robust {robust:?} != rug reference rounded {reference:?}"
                ));
            }
        }
        for what in problems {
            part.failures_total += 1;
            part.failures.push(Failure {
                test: test.into(),
                class: class.into(),
                index,
                what,
                case: case_value(query, vec![("name", json!(name()))]),
            });
        }
        let mut m: Option<f64> = disagreement_margin;
        // The exact t rounded to f64, for f64 forms that hit (computed once).
        let mut robust64 = None;
        for f in &forms {
            let cell = part.cells.entry((f.form, class)).or_default();
            let v = &f.verdict;
            cell.cases += 1;
            let tie = f.judged_under.tie;
            cell.tie = (tie != Conventions::default().tie).then_some(tie);
            // The exact verdict the form is judged against (its own tie
            // rule, where it has one).
            let robust = truth.for_form(f);
            let agree = truth.agrees(f);
            let tu = form_t_ulps(query, f, &robust, &mut robust64);
            cell.certified += u64::from(f.certified);
            if let Some(u) = tu {
                cell.t_ulps_hist[bucket(&T_ULPS_BUCKETS, u)] += 1;
                cell.t_ulps_max = cell.t_ulps_max.max(u);
            }
            if agree {
                cell.agree += 1;
            } else if v.hit && !robust.hit {
                cell.false_hit += 1;
            } else if !v.hit && robust.hit {
                cell.false_miss += 1;
            } else {
                cell.wrong_winding += 1;
            }
            if !agree {
                let margin = *m.get_or_insert_with(|| query.margin());
                cell.disagree_margin_hist[bucket(&MARGIN_BUCKETS, margin)] += 1;
                cell.disagree_margin_max = cell.disagree_margin_max.max(margin);
            }
            let severity = severity(agree, tu);
            if severity > 0 {
                let worst_kept = cell.samples.last().map(Sample::key);
                let key = (
                    std::cmp::Reverse(severity),
                    std::cmp::Reverse(tu.unwrap_or(0)),
                    index,
                    member,
                );
                if cell.samples.len() < SAMPLES_PER_CELL || worst_kept.is_some_and(|w| key < w) {
                    // The case itself is written when the test is done
                    // (sample_case): most samples kept here are dropped.
                    cell.add_sample(Sample {
                        severity,
                        t_ulps: tu.unwrap_or(0),
                        index,
                        member,
                        case: Value::Null,
                    });
                }
            }
            if group && v.hit {
                *group_hits.entry(f.form).or_default() += 1;
            }
        }
        if group {
            for f in &forms {
                group_hits.entry(f.form).or_default();
            }
            exact_hits += usize::from(robust.hit);
        }
    }
    if group {
        // A hole is classified once per group, only if some form has one.
        let hole = if group_hits.values().any(|&h| h == 0) {
            touched_ray.map(|ray| crate::query::triangle::hole_kind(ray, &touched))
        } else {
            None
        };
        let w = part.watertight.entry(class).or_default();
        w.entry("exact").or_default().record(exact_hits, hole);
        for (form, hits) in group_hits {
            w.entry(form).or_default().record(hits, hole);
        }
    }
}

/// Runs a campaign. `progress` is called from worker threads as chunks
/// finish.
pub fn run(plan: &Plan, progress: Progress) -> Report {
    let mut report = Report {
        seed: plan.seed,
        cases_per_class: plan.cases,
        shards: vec![format!("{}/{}", plan.shard.0, plan.shard.1)],
        tests: plan.tests.clone(),
        classes: plan.classes.clone(),
        truncated: plan.cases.is_none(),
        ..Report::default()
    };
    let per_test_budget = plan.time.map(|t| t / plan.tests.len().max(1) as f64);
    for test in &plan.tests {
        let classes: Vec<&'static str> = generate::class_names(test)
            .into_iter()
            .filter(|c| plan.classes.is_empty() || plan.classes.iter().any(|p| p == c))
            .collect();
        if classes.is_empty() {
            continue;
        }
        let start = Instant::now();
        let (k, n) = plan.shard;
        // Local index j maps to the global index j * n + k.
        let local_cases = plan
            .cases
            .map(|c| if c > k { (c - k).div_ceil(n) } else { 0 });
        let chunk: u64 = 256;
        let mut done: u64 = 0;
        let mut total = Partial::default();
        let mut disagreements = 0;
        loop {
            let end = local_cases.map_or(done + chunk, |lc| lc.min(done + chunk));
            if end <= done {
                break;
            }
            // One task per class and slice of 64 cases: few partial
            // results to merge.
            let slices: Vec<(u64, u64, &'static str)> = (done..end)
                .step_by(64)
                .flat_map(|j| classes.iter().map(move |c| (j, (j + 64).min(end), *c)))
                .collect();
            let part = slices
                .into_par_iter()
                .map(|(from, to, class)| {
                    let mut part = Partial::default();
                    for j in from..to {
                        run_case(test, class, plan.seed, j * n + k, &mut part);
                    }
                    part
                })
                .reduce(Partial::default, Partial::merge);
            disagreements += part.cells.values().map(Cell::disagree).sum::<u64>();
            total = total.merge(part);
            done = end;
            progress(test, total.queries, disagreements);
            if per_test_budget.is_some_and(|b| start.elapsed().as_secs_f64() >= b) {
                if local_cases.is_none_or(|lc| done < lc) {
                    report.truncated = true;
                }
                break;
            }
        }
        for class in &classes {
            report.cases_run.insert(format!("{test}/{class}"), done);
        }
        report.timing.insert(
            test.clone(),
            Timing {
                queries: total.queries,
                seconds: start.elapsed().as_secs_f64(),
            },
        );
        for ((form, class), cell) in total.cells.iter_mut() {
            for sample in &mut cell.samples {
                sample.case = sample_case(test, form, class, plan.seed, sample);
            }
        }
        let failures_total = total.failures_total;
        let failures = std::mem::take(&mut total.failures);
        let part_report = Report {
            reference_checks: total.reference_checks,
            reference_full: total.reference_full,
            cells: total
                .cells
                .into_iter()
                .map(|((form, class), c)| (format!("{test}/{form}/{class}"), c))
                .collect(),
            watertight: total
                .watertight
                .into_iter()
                .map(|(class, forms)| {
                    let forms = forms.into_iter().map(|(f, w)| (f.to_string(), w)).collect();
                    (format!("{test}/{class}"), forms)
                })
                .collect(),
            failures_total,
            failures,
            ..Report::default()
        };
        report.merge(&part_report);
        report.shards.dedup();
    }
    report
}

/// The case lines (JSONL) of every sample kept, for `test`.
pub fn sample_cases(report: &Report, test: &str) -> Vec<String> {
    let mut lines = Vec::new();
    for (key, cell) in &report.cells {
        if key.split('/').next() == Some(test) {
            for s in &cell.samples {
                lines.push(s.case.to_string());
            }
        }
    }
    lines
}
