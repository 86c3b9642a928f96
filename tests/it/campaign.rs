//! The differential harness: generators do what their names say, shards
//! merge to the unsharded run, and the report for a fixed seed is
//! snapshotted so any change in any test's behaviour shows up in review.

use proptest::prelude::*;
use rayproof::harness::campaign::{self, Plan, Report};
use rayproof::harness::generate::{class_names, generate};
use rayproof::harness::report;
use rayproof::query::Tie;
use rayproof::{Query, TEST_NAMES};

fn plan(tests: &[&str], cases: u64, shard: (u64, u64)) -> Plan {
    Plan {
        tests: tests.iter().map(|s| s.to_string()).collect(),
        classes: Vec::new(),
        cases: Some(cases),
        seed: 7,
        time: None,
        shard,
    }
}

fn without_timing(mut r: Report) -> Report {
    r.timing.clear();
    r.shards.clear();
    r
}

#[test]
fn every_claimed_location_holds_exactly_for_every_class() {
    let mut claimed = 0;
    for test in TEST_NAMES {
        for class in class_names(test) {
            for index in 0..150 {
                let g = generate(test, class, 3, index)
                    .unwrap_or_else(|| panic!("{test}/{class} #{index} generated nothing"));
                let Some(claim) = g.claim else { continue };
                claimed += 1;
                for q in &g.queries {
                    let e = q.exact();
                    assert_eq!(e.location, Some(claim), "{test}/{class} #{index}: {q:?}");
                }
            }
        }
    }
    assert!(
        claimed > 3000,
        "only {claimed} claimed cases: the claiming classes went missing"
    );
}

#[test]
fn on_edge_classes_lie_exactly_on_the_boundary() {
    // The names the issue gives: points on edges and vertices, rays at
    // vertices, edges, box edges and corners.
    let expect = [
        ("crossing", "on_edge", "boundary"),
        ("winding", "on_vertex", "boundary"),
        ("barycentric", "vertex", "vertex"),
        ("plucker", "edge", "edge"),
        ("slab", "corner", "corner"),
        ("slab", "edge", "edge"),
        ("slab", "along_face", "edge"),
        ("ray_polygon", "edge", "edge"),
        ("barycentric", "mesh_edge", "edge"),
    ];
    for (test, class, location) in expect {
        for index in 0..300 {
            let g = generate(test, class, 11, index).unwrap();
            for q in &g.queries {
                assert_eq!(
                    q.exact().location.map(|l| l.name()),
                    Some(location),
                    "{test}/{class} #{index}"
                );
            }
        }
    }
}

#[test]
fn generation_is_deterministic_per_case() {
    for test in TEST_NAMES {
        for class in class_names(test) {
            let a = generate(test, class, 5, 17).unwrap().queries;
            let b = generate(test, class, 5, 17).unwrap().queries;
            assert_eq!(a, b, "{test}/{class}");
            let c = generate(test, class, 6, 17).unwrap().queries;
            assert_ne!(a, c, "{test}/{class}: the seed must matter");
        }
    }
}

#[test]
fn two_shards_merged_equal_the_unsharded_run() {
    let tests = ["slab", "crossing", "barycentric", "ray_polygon"];
    let whole = campaign::run(&plan(&tests, 41, (0, 1)), &|_, _, _| {});
    let mut merged = campaign::run(&plan(&tests, 41, (0, 2)), &|_, _, _| {});
    let second = campaign::run(&plan(&tests, 41, (1, 2)), &|_, _, _| {});
    merged.merge(&second);
    assert_eq!(merged.shards, vec!["0/2".to_string(), "1/2".to_string()]);
    assert_eq!(without_timing(merged), without_timing(whole));
}

#[test]
fn the_default_campaign_finds_no_oracle_failure_on_a_sample() {
    let r = campaign::run(&plan(&TEST_NAMES, 60, (0, 1)), &|_, _, _| {});
    assert_eq!(r.failures_total, 0, "{:#?}", r.failures);
    // Every test and class was run.
    let classes: usize = TEST_NAMES.iter().map(|t| class_names(t).len()).sum();
    // The first form of each test (the slides' form, where the slides
    // give one).
    let cells_of_primary = r
        .cells
        .keys()
        .filter(|k| {
            let mut parts = k.split('/');
            let (test, form) = (parts.next().unwrap(), parts.next());
            form == campaign::test_forms(test).first().copied()
        })
        .count();
    assert_eq!(cells_of_primary, classes);
}

#[test]
fn a_form_judged_under_its_own_tie_rule_has_it_in_the_report() {
    let r = campaign::run(&plan(&["crossing", "winding"], 8, (0, 1)), &|_, _, _| {});
    for (key, c) in &r.cells {
        let pnpoly = key.starts_with("crossing/pnpoly/");
        assert_eq!(c.tie, pnpoly.then_some(Tie::RightUp), "{key}");
    }
    let table = report::disagreement_table(&r);
    assert!(
        table.contains("| crossing | pnpoly, tie right_up | on_edge |"),
        "{table}"
    );
    assert!(
        table.contains("| crossing | textbook | on_edge |"),
        "{table}"
    );
    campaign::validate_report(&r).expect("a fresh report is valid");
    // A report that hides the rule, or claims one for a form that has
    // none, is refused.
    for (key, tie) in [
        ("crossing/pnpoly/on_edge", None),
        ("crossing/textbook/on_edge", Some(Tie::RightUp)),
        ("winding/textbook/on_vertex", Some(Tie::LeftDown)),
    ] {
        let mut forged = r.clone();
        forged.cells.get_mut(key).expect(key).tie = tie;
        let err = campaign::validate_report(&forged).expect_err(key);
        assert!(err.contains(key) && err.contains(".tie"), "{err}");
    }
}

#[test]
fn campaign_report_snapshot() {
    let r = campaign::run(&plan(&TEST_NAMES, 40, (0, 1)), &|_, _, _| {});
    let text = format!(
        "{}\n{}\nfailures: {}\n",
        report::disagreement_table(&r),
        report::watertight_table(&r),
        r.failures_total
    );
    insta::assert_snapshot!(text);
}

/// The random classes, restricted to cases far from any boundary.
fn far_from_boundary(test: &'static str) -> impl Strategy<Value = Query> {
    (0u64..1_000_000).prop_filter_map("too close to the boundary", move |index| {
        let q = generate(test, "random", 99, index)?.queries.remove(0);
        // 2^16 roundings: a relative margin of about 0.004.
        (q.margin() > 65536.0).then_some(q)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn every_f32_form_agrees_with_exact_far_from_the_boundary(
        q in prop_oneof![
            far_from_boundary("slab"),
            far_from_boundary("crossing"),
            far_from_boundary("winding"),
            far_from_boundary("barycentric"),
            far_from_boundary("plucker"),
            far_from_boundary("ray_polygon"),
            far_from_boundary("sphere"),
            far_from_boundary("plane"),
        ]
    ) {
        let e = q.exact();
        for f in q.run_forms() {
            prop_assert!(f.verdict.agrees(&e), "{} {}: f32 {:?} vs exact {:?} for {:?}", q.name(), f.form, f.verdict, e, q);
        }
    }
}

/// The `rayproof` binary these tests run (built by `cargo test` itself).
fn rayproof() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_rayproof"))
}

/// A fresh folder under the temp dir, unique to this test and this run.
fn temp_dir(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rayproof-campaign-{}-{test}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `rayproof check FILES`: its rows, with the exit status.
fn check_rows(files: &[std::path::PathBuf]) -> (Option<i32>, Vec<serde_json::Value>) {
    let out = rayproof().arg("check").args(files).output().unwrap();
    let rows = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    (out.status.code(), rows)
}

/// Every row decided (no error row) and every `expect` met.
fn assert_clean(what: &str, status: Option<i32>, rows: &[serde_json::Value]) {
    let bad: Vec<&serde_json::Value> = rows
        .iter()
        .filter(|r| r.get("error").is_some() || r["expect_ok"] != serde_json::json!(true))
        .collect();
    assert!(
        bad.is_empty(),
        "{what}: {} of {} rows are errors or miss their expect, e.g. {}",
        bad.len(),
        rows.len(),
        bad[0]
    );
    assert_eq!(status, Some(0), "{what}");
}

#[test]
fn every_case_file_the_campaign_writes_is_checked_clean_and_added_to_a_corpus_clean() {
    let dir = temp_dir("cases-check");
    let out = dir.join("campaign");
    let o = rayproof()
        .args(["campaign", "--cases", "40", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let files: Vec<std::path::PathBuf> = TEST_NAMES
        .iter()
        .map(|t| out.join("cases").join(format!("{t}.jsonl")))
        .collect();
    let mut cases = 0;
    for file in &files {
        assert!(file.exists(), "the campaign wrote no {}", file.display());
        let (status, rows) = check_rows(std::slice::from_ref(file));
        assert!(!rows.is_empty(), "{}", file.display());
        cases += rows.len();
        assert_clean(&file.display().to_string(), status, &rows);
    }
    // The same cases, minimised and given `expect` by `corpus add`.
    let corpus = dir.join("corpus");
    let o = rayproof()
        .args(["corpus", "add", "--dir"])
        .arg(&corpus)
        .args(&files)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (status, rows) = check_rows(&[corpus]);
    assert_eq!(rows.len(), cases, "corpus add stored every case");
    assert_clean("the corpus made by corpus add", status, &rows);
    std::fs::remove_dir_all(&dir).ok();
}
