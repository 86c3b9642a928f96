//! Shards of oracle runs, as a batch engine runs them: `cases --shard`
//! and `judge --shard` take the same claims, the judge shards of one input
//! add up to judging it whole, and `--shard auto` reads the engine's
//! variables in a child process's environment (the parsing itself is unit
//! tested in `harness::shard`).

use serde_json::Value;
use std::collections::BTreeMap;
use std::process::{Command, Output};

/// The engine variables `--shard auto` reads, removed so that a test run
/// inside a Slurm job or a pod sees only what the test sets.
const ENGINE_VARS: [&str; 8] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
    "SLURM_ARRAY_TASK_STEP",
    "SLURM_JOB_ID",
    "JOB_COMPLETION_INDEX",
    "RAYPROOF_SHARD_COUNT",
];

fn rayproof(env: &[(&str, &str)]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rayproof"));
    for v in ENGINE_VARS {
        c.env_remove(v);
    }
    c.envs(env.iter().copied());
    c
}

fn run(args: &[&str], env: &[(&str, &str)]) -> Output {
    rayproof(env).args(args).output().unwrap()
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn temp_dir(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rayproof-shard-{}-{test}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const PLAN: [&str; 6] = [
    "--tests",
    "barycentric,slab",
    "--classes",
    "mesh_fan,near_boundary,corner",
    "--count",
    "30",
];

/// The cases of `shard`, each with a claim of no hit.
fn claims(shard: &str) -> Vec<String> {
    let out = run(&[&["cases", "--shard", shard][..], &PLAN].concat(), &[]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    stdout(&out)
        .lines()
        .map(|l| format!(r#"{},"claim":{{"hit":false}}}}"#, &l[..l.len() - 1]))
        .collect()
}

/// Every number of a judge report's totals, by path, summed into `sum`.
fn add_numbers(sum: &mut BTreeMap<String, u64>, path: &str, v: &Value) {
    match v {
        Value::Object(m) => m
            .iter()
            .for_each(|(k, v)| add_numbers(sum, &format!("{path}/{k}"), v)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, v)| add_numbers(sum, &format!("{path}/{i}"), v)),
        _ => {
            if let Some(n) = v.as_u64() {
                *sum.entry(path.to_string()).or_default() += n;
            }
        }
    }
}

/// The report's counts: every number but the tolerance and the shard's
/// own bookkeeping, and the holes listed (by group id).
fn counts(report: &Value) -> (BTreeMap<String, u64>, Vec<String>) {
    let mut sum = BTreeMap::new();
    for key in ["claims", "errors", "verdicts", "cells", "group_totals"] {
        add_numbers(&mut sum, key, &report[key]);
    }
    let holes = report["groups"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    (sum, holes)
}

#[test]
fn judge_shards_take_the_claims_of_cases_shards_and_add_up_to_the_whole() {
    let dir = temp_dir("judge");
    let n = 3;
    let mut whole = claims("0/1");
    // A line that names no shard: an error row in exactly one shard.
    whole.push(r#"{"query":"slab","name":"mine","claim":{"hit":false}}"#.into());
    let input = dir.join("claims.jsonl");
    std::fs::write(&input, whole.join("\n") + "\n").unwrap();
    let judge = |shard: Option<String>, report: &str| {
        let mut args = vec!["judge".to_string(), "--no-fail".into()];
        if let Some(s) = shard {
            args.extend(["--shard".into(), s]);
        }
        let report = dir.join(report);
        args.extend(["--report".into(), report.display().to_string()]);
        args.push(input.display().to_string());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run(&args, &[]);
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        let json: Value =
            serde_json::from_str(&std::fs::read_to_string(report.join("report.json")).unwrap())
                .unwrap();
        (stdout(&out), json)
    };
    let (all_rows, all) = judge(None, "whole");
    assert!(
        all.get("shard").is_none(),
        "an unsharded report names no shard"
    );
    let mut rows = Vec::new();
    let mut sum = BTreeMap::new();
    let mut holes = Vec::new();
    let mut skipped = 0;
    for k in 0..n {
        let (shard_rows, report) = judge(Some(format!("{k}/{n}")), &format!("s{k}"));
        assert_eq!(report["shard"], format!("{k}/{n}"));
        // Its rows are the claims of `cases --shard k/n`, in order.
        let names: Vec<Value> = shard_rows
            .lines()
            .map(|l| serde_json::from_str::<Value>(l).unwrap()["name"].clone())
            .filter(|n| !n.is_null())
            .collect();
        let wanted: Vec<Value> = claims(&format!("{k}/{n}"))
            .iter()
            .map(|l| serde_json::from_str::<Value>(l).unwrap()["name"].clone())
            .collect();
        assert!(!wanted.is_empty());
        assert_eq!(names, wanted, "shard {k}/{n}");
        skipped += report["other_shards"].as_u64().unwrap();
        rows.extend(shard_rows.lines().map(str::to_string));
        let (s, h) = counts(&report);
        for (key, v) in s {
            *sum.entry(key).or_default() += v;
        }
        holes.extend(h);
    }
    // Every line judged once, with the row judging it whole gives; the
    // line that names no shard is an error row in one shard.
    let (errors, mut rows): (Vec<String>, Vec<String>) =
        rows.into_iter().partition(|r| r.contains(r#""error":"#));
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("names no shard"), "{}", errors[0]);
    let mut all_rows: Vec<String> = all_rows
        .lines()
        .filter(|r| !r.contains(r#""error":"#))
        .map(str::to_string)
        .collect();
    all_rows.sort();
    rows.sort();
    assert!(rows == all_rows, "the shards' rows are not the whole run's");
    assert_eq!(skipped, (n - 1) * whole.len() as u64);
    let (all_counts, mut all_holes) = counts(&all);
    assert_eq!(sum, all_counts);
    assert_eq!(all_counts["errors"], 1);
    assert!(all_counts["group_totals/groups"] > 0, "mesh groups judged");
    all_holes.sort();
    holes.sort();
    assert_eq!(holes, all_holes);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shard_auto_takes_the_shard_of_a_slurm_task_or_a_kubernetes_pod() {
    let given = run(&[&["cases", "--shard", "2/3"][..], &PLAN].concat(), &[]);
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "5"),
        ("SLURM_ARRAY_TASK_MIN", "1"),
        ("SLURM_ARRAY_TASK_MAX", "5"),
        ("SLURM_ARRAY_TASK_STEP", "2"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
    ];
    let k8s = [("JOB_COMPLETION_INDEX", "2"), ("RAYPROOF_SHARD_COUNT", "3")];
    for env in [&slurm[..], &k8s[..]] {
        let auto = run(&[&["cases", "--shard", "auto"][..], &PLAN].concat(), env);
        assert_eq!(auto.status.code(), Some(0), "{auto:?}");
        assert_eq!(stdout(&auto), stdout(&given), "{env:?}");
        let note = String::from_utf8_lossy(&auto.stderr);
        assert!(note.contains("--shard auto: shard 2/3"), "{note}");
    }
}

#[test]
fn shard_auto_without_an_engine_or_with_bad_values_is_refused_before_any_work() {
    let out_dir = temp_dir("refused");
    let out = out_dir.join("c");
    let out = out.to_str().unwrap();
    for (env, needle) in [
        (&[][..], "SLURM_ARRAY_TASK_ID"),
        (&[("JOB_COMPLETION_INDEX", "1")][..], "RAYPROOF_SHARD_COUNT"),
        (
            &[("JOB_COMPLETION_INDEX", "3"), ("RAYPROOF_SHARD_COUNT", "3")][..],
            "not below",
        ),
        (
            &[
                ("JOB_COMPLETION_INDEX", "one"),
                ("RAYPROOF_SHARD_COUNT", "3"),
            ][..],
            "JOB_COMPLETION_INDEX=\"one\"",
        ),
    ] {
        for args in [
            &["campaign", "--cases", "1", "--shard", "auto", "--out", out][..],
            &["cases", "--shard", "auto"][..],
            &["judge", "--shard", "auto", "-"][..],
        ] {
            let o = run(args, env);
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?} {env:?}: {stderr}");
            assert!(stderr.contains(needle), "{args:?} {env:?}: {stderr}");
            assert!(!stderr.contains("panicked"), "{stderr}");
            assert!(o.stdout.is_empty(), "{args:?}: work was done");
        }
    }
    assert!(
        !std::path::Path::new(out).exists(),
        "the campaign wrote before the error"
    );
    std::fs::remove_dir_all(&out_dir).ok();
}
