//! The campaign report for people: Markdown tables of the counts.

use super::campaign::Report;
use crate::query::Tie;
use std::fmt::Write;

fn pct(n: u64, d: u64) -> String {
    if d == 0 {
        "-".into()
    } else if n == 0 {
        "0".into()
    } else {
        let p = 100.0 * n as f64 / d as f64;
        if p < 0.01 {
            "<0.01%".into()
        } else {
            format!("{p:.2}%")
        }
    }
}

fn margin(m: f64, any: bool) -> String {
    if !any {
        "-".into()
    } else if m == 0.0 {
        "0".into()
    } else if m.is_infinite() {
        "inf".into()
    } else {
        format!("{m:.3e}")
    }
}

/// The disagreement table: one row per test × form × class. A form judged
/// under a tie rule of its own has it named after its name (`pnpoly, tie
/// right_up`).
pub fn disagreement_table(r: &Report) -> String {
    let mut s = String::new();
    s.push_str("| test | f32 form | class | cases | disagree | false hit | false miss | wrong winding or prim | certified | max t ulps | max margin of a disagreement |\n");
    s.push_str("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (key, c) in &r.cells {
        let mut parts = key.split('/');
        let (test, form, class) = (
            parts.next().unwrap_or(""),
            parts.next().unwrap_or(""),
            parts.next().unwrap_or(""),
        );
        let form = match c.tie {
            Some(Tie::RightUp) => format!("{form}, tie right_up"),
            Some(Tie::LeftDown) => format!("{form}, tie left_down"),
            None => form.to_string(),
        };
        let _ = writeln!(
            s,
            "| {test} | {form} | {class} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.cases,
            pct(c.disagree(), c.cases),
            c.false_hit,
            c.false_miss,
            c.wrong_winding,
            pct(c.certified, c.cases),
            c.t_ulps_max,
            margin(c.disagree_margin_max, c.disagree() > 0)
        );
    }
    s
}

/// The watertightness table for mesh classes.
pub fn watertight_table(r: &Report) -> String {
    let mut s = String::new();
    s.push_str(
        "| test | class | form | groups | holes (0 hit) | cracks | grazes | 1 hit | 2+ hits |\n",
    );
    s.push_str("|---|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (key, forms) in &r.watertight {
        let (test, class) = key.split_once('/').unwrap_or((key, ""));
        for (form, w) in forms {
            let _ = writeln!(
                s,
                "| {test} | {class} | {form} | {} | {} | {} | {} | {} | {} |",
                w.groups, w.holes, w.cracks, w.grazes, w.single, w.multiple
            );
        }
    }
    s
}

/// Throughput per test.
pub(crate) fn timing_table(r: &Report) -> String {
    let mut s = String::new();
    s.push_str("| test | queries | seconds | queries/s |\n|---|---:|---:|---:|\n");
    for (test, t) in &r.timing {
        let rate = if t.seconds > 0.0 {
            t.queries as f64 / t.seconds
        } else {
            0.0
        };
        let _ = writeln!(
            s,
            "| {test} | {} | {:.2} | {:.0} |",
            t.queries, t.seconds, rate
        );
    }
    s
}

/// The whole Markdown report.
pub fn markdown(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# rayproof campaign\n\nseed {}, {} per test × class, shards {}; {} queries in all.\n",
        r.seed,
        r.cases_per_class
            .map_or("time-boxed".to_string(), |c| format!("{c} cases")),
        r.shards.join(", "),
        r.total_queries()
    );
    if r.truncated {
        s.push_str(
            "**Partial report**: `--time` stopped it before its case count. Cases actually run: ",
        );
        let ran: Vec<String> = r
            .cases_run
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        s.push_str(&ran.join(", "));
        s.push_str(".\n\n");
    }
    s.push_str("## f32 against exact\n\n`disagree`: share of queries where the f32 form decides otherwise than the exact test. `certified`: share of answers the form's own error bound guarantees (a certified answer that disagrees is reported below as a bug; a filter would fall back to exact arithmetic only for the rest). `max margin`: the largest exact distance from the decision boundary (in f32 roundings, relative) of any disagreement: small means f32 is wrong only next to the boundary. A form that decides ties by a rule of its own (`pnpoly`: a point on an edge or level with a vertex counts as nudged right and up, `tie right_up`) is judged against the exact verdict under that rule, named after the form: deciding a boundary point its way is a convention, not an error.\n\n");
    s.push_str(&disagreement_table(r));
    if !r.watertight.is_empty() {
        s.push_str("\n## Watertightness\n\nOne ray through a shared edge or vertex of a small mesh per group. The exact closed triangles hit every triangle the ray touches, so `2+ hits` is expected of them; a hole (0) is a ray that no triangle claims. A *crack* is a hole where the triangles the exact rule hits at the closest point cover a neighbourhood of it, seen along the ray (every nearby ray meets them): the renderer lets the ray through the surface. A *graze* is any other hole (a silhouette edge or vertex, a reflex vertex only touched, a fan with a gap, a pinch): rays arbitrarily close pass beside the surface, and a watertight renderer may rightly miss it.\n\n");
        s.push_str(&watertight_table(r));
    }
    let _ = writeln!(
        s,
        "\n## Exact oracles\n\nEvery decision above is the fast exact (robust) form's. Cross-checked against the independent rug reference: in full (three conventions, fractions, the reference oracles against each other) on every {}th case, {} queries; the decision of every other query where an f32 form disagrees, {} queries. {} cross-check failures.",
        super::campaign::REFERENCE_EVERY,
        r.reference_full,
        r.reference_checks,
        r.failures_total
    );
    for f in &r.failures {
        let _ = writeln!(s, "- {}/{} #{}: {}", f.test, f.class, f.index, f.what);
    }
    s.push_str("\n## Throughput\n\n");
    s.push_str(&timing_table(r));
    s
}
