//! Reports checked and merged: a report on its own ([`validate_report`]),
//! shards against each other, and `campaign merge` ([`merge_reports`]).

use super::*;

pub(crate) use crate::harness::generate::shard_cases;
pub use crate::harness::shard::parse_shard_label;

/// Checks one report on its own: well-formed shards of one `N`, known
/// tests and classes, every count within the cases it counts, one group per
/// case, and (unless truncated) exactly the cases its plan asked for.
/// Returns the shards.
pub fn validate_report(r: &Report) -> Result<Vec<(u64, u64)>, String> {
    if r.shards.is_empty() {
        return Err("shards: empty, the report names no shard".into());
    }
    let shards = r
        .shards
        .iter()
        .map(|s| parse_shard_label(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("shards: {e}"))?;
    let n = shards[0].1;
    if let Some(s) = shards.iter().find(|s| s.1 != n) {
        return Err(format!(
            "shards: shards of {n} and of {} in one report",
            s.1
        ));
    }
    let mut ks: Vec<u64> = shards.iter().map(|s| s.0).collect();
    ks.sort_unstable();
    if let Some(w) = ks.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("shards: shard {}/{n} listed twice", w[0]));
    }
    if r.tests.is_empty() {
        return Err("tests: empty, the report names no test".into());
    }
    for t in &r.tests {
        if !crate::TEST_NAMES.contains(&t.as_str()) {
            return Err(format!("tests: unknown test {t:?}"));
        }
    }
    for c in &r.classes {
        if !r
            .tests
            .iter()
            .any(|t| generate::class_names(t).contains(&c.as_str()))
        {
            return Err(format!("classes: {c:?} belongs to none of its tests"));
        }
    }
    if r.cases_per_class.is_none() && !r.truncated {
        return Err(
            "cases_per_class is null (time-boxed) but truncated is false: a time-boxed report is \
             marked truncated"
                .into(),
        );
    }
    // The planned test/class pairs and the cases each should have run.
    let mut planned: BTreeMap<String, u64> = BTreeMap::new();
    for t in &r.tests {
        for c in generate::class_names(t) {
            if r.classes.is_empty() || r.classes.iter().any(|p| p == c) {
                let want = match r.cases_per_class {
                    Some(cases) => shards.iter().try_fold(0u64, |acc, &s| {
                        acc.checked_add(shard_cases(cases, s))
                            .ok_or_else(|| "case counts overflow".to_string())
                    })?,
                    None => u64::MAX,
                };
                planned.insert(format!("{t}/{c}"), want);
            }
        }
    }
    for (key, &want) in &planned {
        let Some(&ran) = r.cases_run.get(key) else {
            return Err(format!("cases_run[{key:?}] is missing"));
        };
        if ran > want || (!r.truncated && ran != want) {
            return Err(format!(
                "cases_run[{key:?}]: {key} ran {ran} cases where its plan and shards give {}",
                if want == u64::MAX {
                    "an unknown number".to_string()
                } else {
                    want.to_string()
                }
            ));
        }
    }
    if let Some(k) = r.cases_run.keys().find(|k| !planned.contains_key(*k)) {
        return Err(format!("cases_run[{k:?}]: run but not in the plan"));
    }
    let group_classes: BTreeMap<&str, ()> = r.watertight.keys().map(|k| (k.as_str(), ())).collect();
    let mut queries: BTreeMap<String, u64> = BTreeMap::new();
    for (key, c) in &r.cells {
        let (test, form, class) = cell_key(key);
        let tc = format!("{test}/{class}");
        let Some(&ran) = r.cases_run.get(&tc) else {
            return Err(format!("cells[{key:?}]: not in the plan"));
        };
        if form.is_empty() {
            return Err(format!("cells[{key:?}]: names no form"));
        }
        if c.tie != crate::own_tie(test, form) {
            return Err(format!(
                "cells[{key:?}].tie is not the rule the form declares"
            ));
        }
        let decided = [c.agree, c.false_hit, c.false_miss, c.wrong_winding]
            .iter()
            .try_fold(0u64, |a, &b| a.checked_add(b));
        if decided != Some(c.cases) {
            return Err(format!(
                "cells[{key:?}]: agree + false_hit + false_miss + wrong_winding is not its {} cases",
                c.cases
            ));
        }
        let sum = |h: &[u64]| h.iter().try_fold(0u64, |a, &b| a.checked_add(b));
        if c.certified > c.cases {
            return Err(format!(
                "cells[{key:?}].certified is {}, more than its {} cases",
                c.certified, c.cases
            ));
        }
        // A certified answer is the exact one: any other is an oracle
        // failure, which the report counts.
        if c.certified > c.agree.saturating_add(r.failures_total) {
            return Err(format!(
                "cells[{key:?}].certified is {}, more than its {} answers that agree with exact \
                 and the report's {} failures (a certified answer that disagrees is a failure)",
                c.certified, c.agree, r.failures_total
            ));
        }
        // A t error is measured where both the form and the exact test hit:
        // there the form agrees, or gives another winding number.
        let both_hit = c.agree + c.wrong_winding;
        if sum(&c.t_ulps_hist).is_none_or(|s| s > both_hit) {
            return Err(format!(
                "cells[{key:?}].t_ulps_hist counts more t errors than the {both_hit} answers \
                 where both hit (agree + wrong_winding)"
            ));
        }
        if sum(&c.disagree_margin_hist) != Some(c.disagree()) {
            return Err(format!(
                "cells[{key:?}].disagree_margin_hist does not count its {} disagreements",
                c.disagree()
            ));
        }
        let grouped = group_classes.contains_key(tc.as_str());
        if (!grouped && c.cases != ran) || (grouped && c.cases < ran) {
            return Err(format!(
                "cells[{key:?}].cases: {} queries for {ran} cases",
                c.cases
            ));
        }
        if let Some(&q) = queries.get(&tc) {
            if q != c.cases {
                return Err(format!(
                    "cells[{key:?}].cases: the forms of {tc} decided different numbers of queries"
                ));
            }
        } else {
            queries.insert(tc, c.cases);
        }
    }
    for (tc, &ran) in &r.cases_run {
        if ran > 0 && !queries.contains_key(tc) {
            return Err(format!("cells: none for {tc}, which ran {ran} cases"));
        }
    }
    for (tc, forms) in &r.watertight {
        let Some(&ran) = r.cases_run.get(tc) else {
            return Err(format!("watertight[{tc:?}]: not in the plan"));
        };
        for (form, w) in forms {
            let parts = [w.holes, w.single, w.multiple]
                .iter()
                .try_fold(0u64, |a, &b| a.checked_add(b));
            if w.groups != ran
                || parts != Some(w.groups)
                || w.cracks.checked_add(w.grazes).is_none_or(|s| s > w.holes)
            {
                return Err(format!(
                    "watertight[{tc:?}][{form:?}] does not add up to its {ran} groups"
                ));
            }
        }
    }
    let total = queries.values().try_fold(0u64, |a, &b| a.checked_add(b));
    if total.is_none_or(|t| {
        r.reference_checks
            .checked_add(r.reference_full)
            .is_none_or(|s| s > t)
    }) {
        return Err("reference_checks + reference_full: more reference checks than queries".into());
    }
    check_consistency(r, &shards, &planned, &queries)?;
    Ok(shards)
}

/// The highest non-empty bucket of a histogram.
pub(super) fn top_bucket(hist: &[u64]) -> Option<usize> {
    hist.iter().rposition(|&n| n > 0)
}

/// The checks of [`validate_report`] that relate one part of a report to
/// another, as [`run`] makes them: the forms against the registry, the
/// timings against the cells, each histogram against its maximum and its
/// cell, the samples against the generators, the failures against their
/// count. `planned` maps each `test/class` of the plan to its cases,
/// `queries` each run `test/class` to the queries its forms decided.
pub(super) fn check_consistency(
    r: &Report,
    shards: &[(u64, u64)],
    planned: &BTreeMap<String, u64>,
    queries: &BTreeMap<String, u64>,
) -> Result<(), String> {
    let n = shards[0].1;
    // Whether generator index `index` of `tc` is one this report ran.
    let ran_index = |tc: &str, index: u64| {
        shards.iter().any(|&(k, _)| index % n == k)
            && r.cases_per_class.is_none_or(|c| index < c)
            && r.cases_run.get(tc).is_some_and(|&ran| index / n < ran)
    };
    let mut forms_of: BTreeMap<&str, Vec<&'static str>> = BTreeMap::new();
    for t in &r.tests {
        if !forms_of.contains_key(t.as_str()) {
            forms_of.insert(t, test_forms(t));
        } else {
            return Err(format!("tests: {t:?} is listed twice"));
        }
    }
    let mut classes = BTreeMap::new();
    if let Some(c) = r
        .classes
        .iter()
        .find(|c| classes.insert(c.as_str(), ()).is_some())
    {
        return Err(format!("classes: {c:?} is listed twice"));
    }
    // Every run test/class has a cell for each form of its test, no other.
    let mut cell_forms: BTreeMap<String, Vec<&str>> = BTreeMap::new();
    for (key, c) in &r.cells {
        let (test, form, class) = cell_key(key);
        let tc = format!("{test}/{class}");
        let forms = forms_of.get(test).map_or(&[][..], Vec::as_slice);
        if !forms.contains(&form) {
            return Err(format!(
                "cells[{key:?}]: {form:?} is not a form of {test} (its forms are {})",
                forms.join(", ")
            ));
        }
        cell_forms.entry(tc.clone()).or_default().push(form);
        let at = |field: &str| format!("cells[{key:?}].{field}");
        match top_bucket(&c.t_ulps_hist) {
            None if c.t_ulps_max != 0 => {
                return Err(format!(
                    "{} is {} but t_ulps_hist counts no t error",
                    at("t_ulps_max"),
                    c.t_ulps_max
                ));
            }
            Some(top) if bucket(&T_ULPS_BUCKETS, c.t_ulps_max) != top => {
                return Err(format!(
                    "{} is {}, which is not in the highest non-empty bucket ({top}) of t_ulps_hist",
                    at("t_ulps_max"),
                    c.t_ulps_max
                ));
            }
            _ => {}
        }
        let m = c.disagree_margin_max;
        if !(m.is_finite() && m >= 0.0) {
            return Err(format!(
                "{} is {m:e}: a margin is finite and not negative",
                at("disagree_margin_max")
            ));
        }
        match top_bucket(&c.disagree_margin_hist) {
            None if m != 0.0 => {
                return Err(format!(
                    "{} is {m:e} with no disagreement",
                    at("disagree_margin_max")
                ));
            }
            Some(top) if bucket(&MARGIN_BUCKETS, m) != top => {
                return Err(format!(
                    "{} is {m:e}, which is not in the highest non-empty bucket ({top}) of \
                     disagree_margin_hist",
                    at("disagree_margin_max")
                ));
            }
            _ => {}
        }
        check_samples(r, key, (test, form, class), c, &|i| ran_index(&tc, i))
            .map_err(|e| format!("{}{e}", at("samples")))?;
        if r.watertight.contains_key(&tc) {
            let ran = r.cases_run.get(&tc).copied().unwrap_or(0);
            if c.cases / 2 < ran {
                return Err(format!(
                    "{}: {} queries for {ran} mesh groups of at least 2 triangles each",
                    at("cases"),
                    c.cases
                ));
            }
        }
    }
    for (tc, got) in &cell_forms {
        let test = tc.split('/').next().unwrap_or("");
        let want = forms_of.get(test).map_or(0, Vec::len);
        if got.len() != want {
            return Err(format!(
                "cells of {tc}: {} forms of the {want} of {test}",
                got.len()
            ));
        }
    }
    for (tc, forms) in &r.watertight {
        let test = tc.split('/').next().unwrap_or("");
        let known = forms_of.get(test).map_or(&[][..], Vec::as_slice);
        if let Some(f) = forms
            .keys()
            .find(|f| f.as_str() != "exact" && !known.contains(&f.as_str()))
        {
            return Err(format!("watertight[{tc:?}]: {f:?} is not a form of {test}"));
        }
        if r.cases_run.get(tc).is_some_and(|&ran| ran > 0) && forms.len() != known.len() + 1 {
            return Err(format!(
                "watertight[{tc:?}]: {} forms, where {test} has {} and the exact test",
                forms.len(),
                known.len()
            ));
        }
    }
    // The timings: one per test of the plan, counting the queries its
    // cells decided, in a positive time.
    let mut test_queries: BTreeMap<&str, u64> = BTreeMap::new();
    for tc in planned.keys() {
        let test = tc.split('/').next().unwrap_or("");
        let q = queries.get(tc).copied().unwrap_or(0);
        let e = test_queries.entry(test).or_default();
        *e = e.checked_add(q).ok_or("query counts overflow")?;
    }
    if let Some(t) = r
        .timing
        .keys()
        .find(|t| !test_queries.contains_key(t.as_str()))
    {
        return Err(format!("timing.{t}: {t} is not a test the plan ran"));
    }
    for (&test, &decided) in &test_queries {
        let Some(t) = r.timing.get(test) else {
            return Err(format!(
                "timing.{test} is missing, for a test that decided {decided} queries"
            ));
        };
        if t.queries != decided {
            return Err(format!(
                "timing.{test}.queries is {}, but its cells decided {decided} queries",
                t.queries
            ));
        }
        if !(t.seconds.is_finite() && t.seconds >= 0.0) || (decided > 0 && t.seconds <= 0.0) {
            return Err(format!(
                "timing.{test}.seconds is {}: a run's time is finite, and positive when it \
                 decided any query",
                t.seconds
            ));
        }
    }
    // The failures: the first FAILURES_KEPT of failures_total, in order,
    // each of a case the report ran.
    let kept = r.failures_total.min(FAILURES_KEPT as u64);
    if r.failures.len() as u64 != kept {
        return Err(format!(
            "failures_total is {} but the report lists {} failures (it lists every one up to \
             {FAILURES_KEPT})",
            r.failures_total,
            r.failures.len()
        ));
    }
    for (i, f) in r.failures.iter().enumerate() {
        let tc = format!("{}/{}", f.test, f.class);
        if !planned.contains_key(&tc) || !ran_index(&tc, f.index) {
            return Err(format!(
                "failures[{i}]: {tc} #{} is not a case the report ran",
                f.index
            ));
        }
    }
    if r.failures
        .windows(2)
        .any(|w| (&w[0].test, &w[0].class, w[0].index) > (&w[1].test, &w[1].class, w[1].index))
    {
        return Err("failures: not in order of test, class and index".into());
    }
    Ok(())
}

/// The samples of one cell against the counts and the generators: at most
/// [`SAMPLES_PER_CELL`], the most severe first; as many wrong decisions as
/// the cell has (up to the limit), then t errors; each one a case the
/// report ran (`ran_index`) whose severity, `t_ulps` and written case are
/// what the form and the generator give again.
pub(super) fn check_samples(
    r: &Report,
    key: &str,
    (test, form, class): (&str, &str, &str),
    c: &Cell,
    ran_index: &dyn Fn(u64) -> bool,
) -> Result<(), String> {
    let s = &c.samples;
    if s.len() > SAMPLES_PER_CELL {
        return Err(format!(": {} kept, more than {SAMPLES_PER_CELL}", s.len()));
    }
    if s.windows(2).any(|w| w[0].key() >= w[1].key()) {
        return Err(": not in order of severity, t_ulps, index and member, or repeated".into());
    }
    let wrong = s.iter().filter(|x| x.severity == 2).count() as u64;
    if wrong != c.disagree().min(SAMPLES_PER_CELL as u64) {
        return Err(format!(
            ": {wrong} wrong decisions kept of the cell's {} disagreements",
            c.disagree()
        ));
    }
    // Right decisions with a t error: those with a t error of 1 ulp or more,
    // less those among the wrong windings (which cannot be told apart).
    let off = c.t_ulps_hist[1..].iter().sum::<u64>();
    let most = c
        .disagree()
        .saturating_add(off)
        .min(SAMPLES_PER_CELL as u64);
    let least = c
        .disagree()
        .saturating_add(off.saturating_sub(c.wrong_winding))
        .min(SAMPLES_PER_CELL as u64);
    if !(least..=most).contains(&(s.len() as u64)) {
        return Err(format!(
            ": {} kept, where the counts give {least} to {most}",
            s.len()
        ));
    }
    let class: &'static str = generate::class_names(test)
        .into_iter()
        .find(|k| *k == class)
        .ok_or_else(|| format!(" of {key}: unknown class"))?;
    for (i, x) in s.iter().enumerate() {
        let at = format!("[{i}] (case #{}, member {})", x.index, x.member);
        if !ran_index(x.index) {
            return Err(format!("{at}: not a case the report ran"));
        }
        let query = generate::generate(test, class, r.seed, x.index)
            .and_then(|g| g.queries.into_iter().nth(x.member))
            .ok_or_else(|| format!("{at}: the generator makes no such query"))?;
        let Some(f) = query.run_forms().into_iter().find(|f| f.form == form) else {
            return Err(format!("{at}: no form {form}"));
        };
        // Judged as the campaign judged it: under the form's own tie rule.
        let mut truth = Truth::new(&query, Conventions::default(), query.robust());
        let robust = truth.for_form(&f);
        let tu = form_t_ulps(&query, &f, &robust, &mut None);
        let agree = truth.agrees(&f);
        let (sev, t_ulps) = (severity(agree, tu), tu.unwrap_or(0));
        if (x.severity, x.t_ulps) != (sev, t_ulps) {
            return Err(format!(
                "{at}: severity {} and t_ulps {}, where the form gives severity {sev} and \
                 t_ulps {t_ulps}",
                x.severity, x.t_ulps
            ));
        }
        // By value, not text: a report re-saved by another JSON writer
        // (`1.0` for `1`, `3e+38` for `3e38`) is the same report.
        if !crate::json::same_value(&x.case, &sample_case(test, form, class, r.seed, x)) {
            return Err(format!(
                "{at}: the case written is not the case the generator makes (with its note and \
                 expect)"
            ));
        }
    }
    Ok(())
}

/// Why shard reports do not merge into one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// No report given.
    #[error("no report to merge")]
    NoReports,
    /// A report that is not a valid campaign report.
    #[error("{name}: {why}")]
    Invalid {
        /// The report's file.
        name: String,
        /// What is wrong with it.
        why: String,
    },
    /// A shard stopped by `--time` (without `--partial`).
    #[error(
        "{0} was stopped by --time before its case count: it covers an unknown share of the plan \
         (merge it with --partial to get a report marked partial)"
    )]
    Truncated(String),
    /// Two reports of different campaigns.
    #[error("{name} and {first} have different {what}: shards of different campaigns")]
    Differ {
        /// The report's file.
        name: String,
        /// The first report's file.
        first: String,
        /// What differs.
        what: &'static str,
    },
    /// One shard in two reports.
    #[error("shard {k}/{n} is in both {other} and {name}")]
    Twice {
        /// The shard.
        k: u64,
        /// The shard count.
        n: u64,
        /// The first report holding it.
        other: String,
        /// The second.
        name: String,
    },
    /// Shards no report holds (the first ten).
    #[error("shards missing: {0}")]
    Missing(String),
    /// A merged count past `u64`.
    #[error("counts overflow")]
    Overflow,
}

/// Merges shard reports into one, refusing anything that would not be the
/// report of one whole campaign: each report must pass
/// [`validate_report`]; all must share the seed, case count, tests,
/// classes and shard count `N`; together they must list every shard
/// `0..N` exactly once. A time-truncated report is refused unless
/// `partial` (the result is then marked truncated). Sums are checked.
/// `reports` pairs each report with a label (its path) for the messages.
pub fn merge_reports(reports: &[(String, Report)], partial: bool) -> Result<Report, MergeError> {
    let Some((first_name, first)) = reports.first() else {
        return Err(MergeError::NoReports);
    };
    let mut seen: BTreeMap<u64, &str> = BTreeMap::new();
    let mut n = 0;
    for (name, r) in reports {
        let shards = validate_report(r).map_err(|why| MergeError::Invalid {
            name: name.clone(),
            why,
        })?;
        n = shards[0].1;
        if r.truncated && !partial {
            return Err(MergeError::Truncated(name.clone()));
        }
        let differs = |what: &'static str| MergeError::Differ {
            name: name.clone(),
            first: first_name.clone(),
            what,
        };
        if r.seed != first.seed {
            return Err(differs("seeds"));
        }
        if r.cases_per_class != first.cases_per_class {
            return Err(differs("case counts"));
        }
        if r.tests != first.tests {
            return Err(differs("tests"));
        }
        if r.classes != first.classes {
            return Err(differs("classes"));
        }
        if shards[0].1 != parse_shard_label(&first.shards[0]).map_or(0, |s| s.1) {
            return Err(differs("shard counts N"));
        }
        for (k, _) in shards {
            if let Some(other) = seen.insert(k, name) {
                return Err(MergeError::Twice {
                    k,
                    n,
                    other: other.to_string(),
                    name: name.clone(),
                });
            }
        }
    }
    let missing: Vec<String> = (0..n)
        .filter(|k| !seen.contains_key(k))
        .take(10)
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing(missing.join(", ")));
    }
    // Overflow check on every sum before merging (each count is bounded by
    // its cell's cases, so checking cases and the report totals suffices).
    let mut cases: BTreeMap<&str, u64> = BTreeMap::new();
    let mut totals = [0u64; 3];
    let mut timed: BTreeMap<&str, u64> = BTreeMap::new();
    for (_, r) in reports {
        for (t, x) in &r.timing {
            let e = timed.entry(t.as_str()).or_default();
            *e = e.checked_add(x.queries).ok_or(MergeError::Overflow)?;
        }
        for (k, c) in &r.cells {
            let e = cases.entry(k.as_str()).or_default();
            *e = e.checked_add(c.cases).ok_or(MergeError::Overflow)?;
        }
        for (t, x) in
            totals
                .iter_mut()
                .zip([r.failures_total, r.reference_checks, r.reference_full])
        {
            *t = t.checked_add(x).ok_or(MergeError::Overflow)?;
        }
    }
    let mut merged = first.clone();
    for (_, r) in &reports[1..] {
        merged.merge(r);
    }
    merged.truncated = reports.iter().any(|(_, r)| r.truncated);
    Ok(merged)
}

/// The `test`, `form` and `class` of a cell key `test/form/class` (empty
/// where the key has fewer parts).
fn cell_key(key: &str) -> (&str, &str, &str) {
    let mut parts = key.splitn(3, '/');
    (
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
    )
}
