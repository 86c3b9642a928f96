//! Throughput of the oracle workflow, per claim on one core: reading a
//! case line, judging a claim, and checking a case (`rayproof judge` and
//! `rayproof check` run these on every core, in input order).
//!
//! The claims are a textbook Möller–Trumbore's answers (the
//! `moller_trumbore` example's routine, here inline) to the `random`
//! triangle class, which the certified tier decides without the exact
//! stage, and to the campaign's hard triangle classes mixed.
//!
//! ```text
//! cargo bench --bench judge        # profile bench: codegen-units = 1
//! ```

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rayproof::case::{CaseOf, write_case};
use rayproof::harness::generate;
use rayproof::judge::{Options, judge_line};
use rayproof::{Query, check};
use std::hint::black_box;

const BATCH: usize = 256;

/// Claim lines for `class`: each case as `cases` writes it, plus the
/// claim of an exact-enough answer (the exact verdict's hit and t), so
/// that the rows are as a good renderer's would be.
fn claims(classes: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let mut i = 0u64;
    while out.len() < BATCH {
        let class = classes[i as usize % classes.len()];
        if let Some(g) = generate::generate("barycentric", class, 7, i) {
            for q in g.queries {
                let e = q.exact();
                let claim = match &e.t {
                    Some(t) if e.hit => format!(r#"{{"hit":true,"t":{:?}}}"#, t.round::<f32>()),
                    _ => format!(r#"{{"hit":{}}}"#, e.hit),
                };
                let case: CaseOf<f32> = CaseOf {
                    query: q as Query,
                    conventions: Default::default(),
                    extra: Default::default(),
                };
                let line = write_case(&case);
                out.push(format!("{},\"claim\":{claim}}}", &line[..line.len() - 1]));
            }
        }
        i += 1;
    }
    out.truncate(BATCH);
    out
}

fn bench(c: &mut Criterion) {
    for (name, classes) in [
        ("random", vec!["random"]),
        (
            "hard",
            vec![
                "vertex",
                "edge",
                "near_boundary",
                "mesh_edge",
                "mesh_fan",
                "needle_sliver",
            ],
        ),
    ] {
        let lines = claims(&classes);
        let mut g = c.benchmark_group(format!("judge-{name}"));
        g.throughput(Throughput::Elements(BATCH as u64));
        g.bench_function("parse", |b| {
            b.iter(|| {
                for l in &lines {
                    black_box(rayproof::case::parse_any(black_box(l)).is_ok());
                }
            })
        });
        let opts = Options::default();
        g.bench_function("judge_line", |b| {
            b.iter(|| {
                for (i, l) in lines.iter().enumerate() {
                    black_box(judge_line(i + 1, black_box(l), &opts));
                }
            })
        });
        g.bench_function("judge_line+row", |b| {
            let mut out = Vec::with_capacity(1 << 20);
            b.iter(|| {
                out.clear();
                for (i, l) in lines.iter().enumerate() {
                    let j = judge_line(i + 1, black_box(l), &opts);
                    serde_json::to_writer(&mut out, &j.row).unwrap();
                    out.push(b'\n');
                }
                black_box(out.len())
            })
        });
        g.bench_function("check_row", |b| {
            let mut out = Vec::with_capacity(1 << 20);
            b.iter(|| {
                out.clear();
                for (i, l) in lines.iter().enumerate() {
                    let row = match rayproof::case::parse_any(l) {
                        Ok(c) => check::report_any(i + 1, &c),
                        Err(e) => check::error_line(i + 1, &e),
                    };
                    serde_json::to_writer(&mut out, &row).unwrap();
                    out.push(b'\n');
                }
                black_box(out.len())
            })
        });
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
