//! Sphere and plane through the registry, end to end: every generated
//! class keeps the invariants (fast exact = rug reference under every
//! convention, robust = reference rounded, the independent oracles, no
//! certified form wrong), the f64 classes are decided alike by both exact
//! oracles, and claims written from the exact answers judge `correct`.

use rayproof::case::{Case, write_case};
use rayproof::harness::campaign::check_invariants;
use rayproof::harness::{generate, generate64};
use rayproof::judge::{Options, Verdict, judge_line};
use rayproof::query::Conventions;
use serde_json::{Value, json};

const TESTS: [&str; 2] = ["sphere", "plane"];

#[test]
fn every_generated_sphere_and_plane_case_keeps_every_invariant() {
    for test in TESTS {
        for class in generate::class_names(test) {
            for index in 0..300 {
                let g = generate::generate(test, class, 11, index).expect("a case");
                for q in &g.queries {
                    let problems = check_invariants(q, g.simple);
                    assert!(
                        problems.is_empty(),
                        "{test}/{class}/{index}: {problems:?}\n{}",
                        write_case(&Case::new(q.clone()))
                    );
                    if let Some(claim) = g.claim {
                        assert_eq!(q.exact().location, Some(claim), "{test}/{class}/{index}");
                    }
                }
            }
        }
    }
}

#[test]
fn the_f64_classes_are_decided_alike_by_both_exact_oracles() {
    for test in TESTS {
        for class in generate64::F64_CLASSES {
            for index in 0..200 {
                for q in generate64::generate64(test, class, 5, index).expect("a case") {
                    for c in rayproof::harness::campaign::CHECKED_CONVENTIONS {
                        assert_eq!(
                            q.exact_with(&c),
                            q.reference_with(&c),
                            "{test}/{class}/{index}: {q:?}"
                        );
                    }
                }
            }
        }
    }
}

/// The claim line of a case whose claim is the exact answer: `hit`,
/// `location` and the correctly rounded `t` (where it is finite).
fn exact_claim(
    mut case: serde_json::Map<String, Value>,
    e: &rayproof::query::ExactVerdict,
    f64_: bool,
) -> String {
    let mut claim = json!({"hit": e.hit});
    if e.hit {
        let t = e.exact_t().expect("a hit has a t");
        let t = if f64_ {
            t.round::<f64>()
        } else {
            f64::from(t.round::<f32>())
        };
        if t.is_finite() {
            claim["t"] = json!(if f64_ {
                rayproof::case::num64(t)
            } else {
                rayproof::case::num(t as f32)
            });
        }
        claim["location"] = json!(e.location.map(|l| l.name()));
    }
    case.insert("claim".into(), claim);
    Value::Object(case).to_string()
}

#[test]
fn claims_that_are_the_exact_answers_judge_correct_in_f32_and_f64() {
    let opts = Options::default();
    for test in TESTS {
        for class in generate::class_names(test) {
            for index in 0..100 {
                for q in generate::generate(test, class, 3, index).unwrap().queries {
                    let line = exact_claim(
                        rayproof::case::query_value(&q),
                        &q.exact_with(&Conventions::default()),
                        false,
                    );
                    let j = judge_line(1, &line, &opts);
                    assert_eq!(j.verdict, Some(Verdict::Correct), "{line}: {}", j.value());
                    assert_eq!(j.t_ulps.unwrap_or(0), 0, "{line}");
                }
            }
        }
        for class in generate64::class_names(test) {
            for index in 0..50 {
                for q in generate64::generate64(test, class, 3, index).unwrap() {
                    let line = exact_claim(
                        rayproof::case::query_value(&q),
                        &q.exact_with(&Conventions::default()),
                        true,
                    );
                    let j = judge_line(1, &line, &opts);
                    assert_eq!(j.verdict, Some(Verdict::Correct), "{line}: {}", j.value());
                    assert_eq!(j.t_ulps.unwrap_or(0), 0, "{line}");
                }
            }
        }
    }
}
