//! Replays the curated corpus: every case's exact verdict must match its
//! `expect`, every invariant must hold, and what each f32 form answers is
//! snapshotted, so a change in any f32 verdict is reviewed, not silent.

use rayproof::case::{AnyCase, Case, ReadContext, parse_file_in};
use rayproof::check::{CrossCheck, exact_forms, expect_ok};
use rayproof::harness::campaign::check_invariants;
use rayproof::{Query, TEST_NAMES};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus")
}

/// Every case under `corpus/TEST/`, with `file:line`.
fn cases(test: &str) -> Vec<(String, Case)> {
    let dir = corpus_dir().join(test);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "jsonl"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for file in files {
        let bytes = std::fs::read(&file).unwrap();
        let rel = file
            .strip_prefix(corpus_dir())
            .unwrap()
            .display()
            .to_string();
        let context = ReadContext {
            base: &dir,
            ..ReadContext::default()
        };
        for (line, item) in parse_file_in(&rel, &bytes, &context) {
            let case = match item.unwrap_or_else(|e| panic!("corpus/{rel}:{line}: {e}")) {
                AnyCase::F32(c) => c,
                // An f64 case has no f32 forms to snapshot: its expect is
                // checked here.
                AnyCase::F64(c) => {
                    let e = c.query.exact_with(&c.conventions);
                    assert_eq!(
                        rayproof::check::expect_check(
                            &c.extra,
                            &e,
                            rayproof::arith::Precision::F64
                        ),
                        Some(Ok(true)),
                        "corpus/{rel}:{line}: the f64 case's exact verdict {e:?}"
                    );
                    let any = AnyCase::F64(c.clone());
                    let problems = exact_forms(&any, &c.conventions, &e, CrossCheck::All);
                    assert!(problems.is_empty(), "corpus/{rel}:{line}: {problems:?}");
                    continue;
                }
            };
            out.push((format!("corpus/{rel}:{line}"), case));
        }
    }
    out
}

fn verdict_line(where_: &str, case: &Case) -> String {
    let q: &Query = &case.query;
    let c = &case.conventions;
    let exact = q.exact_with(c);
    let mut s = format!(
        "{} ({where_}): exact {}",
        case.name().unwrap_or("?"),
        exact.describe()
    );
    for f in q.run_forms_with(c) {
        s += &format!(
            " | {} {}{}{}",
            f.form,
            rayproof::harness::campaign::describe(&f),
            if f.verdict.agrees(&q.exact_with(&f.judged_under)) {
                ""
            } else {
                " (DISAGREES)"
            },
            if f.certified { " [certified]" } else { "" }
        );
    }
    s
}

#[test]
fn every_corpus_case_has_the_exact_verdict_it_expects() {
    let mut names = BTreeSet::new();
    let mut failures = Vec::new();
    for test in TEST_NAMES {
        let cases = cases(test);
        assert!(
            cases.len() >= 20,
            "corpus/{test} has {} cases; the corpus promises at least 20",
            cases.len()
        );
        for (at, case) in cases {
            assert_eq!(
                case.query.name(),
                test,
                "{at}: a {} case in the {test} folder",
                case.query.name()
            );
            let name = case
                .name()
                .unwrap_or_else(|| panic!("{at}: no name"))
                .to_string();
            assert!(
                names.insert(name.clone()),
                "{at}: the name {name:?} is used twice"
            );
            assert!(
                case.extra
                    .get("note")
                    .and_then(|n| n.as_str())
                    .is_some_and(|n| !n.is_empty()),
                "{at} ({name}): no note"
            );
            // Under the case's own conventions (`tmin_open`, `cull`, `tie`).
            let exact = case.query.exact_with(&case.conventions);
            match expect_ok(&case, &exact) {
                None => failures.push(format!("{at} ({name}): no expect")),
                Some(false) => failures.push(format!(
                    "{at} ({name}): exact says {} but expect is {}",
                    exact.describe(),
                    case.extra["expect"]
                )),
                Some(true) => {}
            }
            // Every other exact form, as `check` replays it.
            let any = AnyCase::F32(case.clone());
            for problem in exact_forms(&any, &case.conventions, &exact, CrossCheck::All) {
                failures.push(format!("{at} ({name}): {problem}"));
            }
            for problem in check_invariants(&case.query, false) {
                failures.push(format!("{at} ({name}): {problem}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} corpus failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

macro_rules! f32_snapshot {
    ($fn_name:ident, $test:literal) => {
        #[test]
        fn $fn_name() {
            let lines: Vec<String> = cases($test)
                .iter()
                .map(|(at, c)| verdict_line(at, c))
                .collect();
            insta::assert_snapshot!(concat!("f32_verdicts_", $test), lines.join("\n"));
        }
    };
}

f32_snapshot!(f32_verdicts_of_slab_corpus, "slab");
f32_snapshot!(f32_verdicts_of_crossing_corpus, "crossing");
f32_snapshot!(f32_verdicts_of_winding_corpus, "winding");
f32_snapshot!(f32_verdicts_of_barycentric_corpus, "barycentric");
f32_snapshot!(f32_verdicts_of_plucker_corpus, "plucker");
f32_snapshot!(f32_verdicts_of_ray_polygon_corpus, "ray_polygon");
f32_snapshot!(f32_verdicts_of_sphere_corpus, "sphere");
f32_snapshot!(f32_verdicts_of_plane_corpus, "plane");
f32_snapshot!(f32_verdicts_of_closest_hit_corpus, "closest_hit");
