//! The C side, compiled with the system's C compiler (`$CC`, else `cc`)
//! against the library cargo just built and the committed header:
//! `tests/c_api.c` (known answers and every failure path, from C) and the
//! example `examples/judge_mt.c` (Möller–Trumbore judged on hard cases),
//! linked both dynamically and statically.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `target/<profile>` with `librayproof.so` and `.a` up to date. An
/// integration test does not link a cdylib, so cargo does not build it for
/// this test: the test builds it, with the cargo and profile that built the
/// test (this test runs from `target/<profile>/deps`). The build selects
/// what the README's `cargo test` selects (both crates, their tests, so
/// the dev-dependencies' features are unified as they were), so it reuses
/// every artifact `cargo test` made and only links the C library: a build
/// of `-p rayproof-c` alone resolves serde, num-traits and others with
/// fewer features, and so rebuilt them and the whole main crate (108 s on
/// a fresh machine).
fn lib_dir() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let exe = std::env::current_exe().expect("the test's path");
            let dir = exe
                .parent()
                .and_then(Path::parent)
                .expect("target/<profile>")
                .to_path_buf();
            let target = dir.parent().expect("target/");
            let profile = match dir.file_name().and_then(|n| n.to_str()) {
                Some("debug") => "dev",
                Some(other) => other,
                None => panic!("no profile directory above {}", exe.display()),
            };
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let status = Command::new(&cargo)
                .args([
                    "build",
                    "-q",
                    "-p",
                    "rayproof",
                    "-p",
                    "rayproof-c",
                    "--lib",
                    "--tests",
                    "--profile",
                    profile,
                    "--target-dir",
                ])
                .arg(target)
                .status()
                .unwrap_or_else(|e| panic!("running {cargo}: {e}"));
            assert!(
                status.success(),
                "cargo build -p rayproof -p rayproof-c --lib --tests failed"
            );
            for lib in ["librayproof.so", "librayproof.a"] {
                assert!(
                    dir.join(lib).is_file(),
                    "{} is missing after the build",
                    dir.join(lib).display()
                );
            }
            dir
        })
        .clone()
}

fn out_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("rayproof-c");
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[derive(Clone, Copy)]
enum Link {
    Dynamic,
    Static,
}

/// Compiles `source` into `name`, warnings as errors, linked to the library.
fn compile(source: &Path, name: &str, link: Link) -> PathBuf {
    let lib = lib_dir();
    let exe = out_dir().join(name);
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let mut cmd = Command::new(&cc);
    cmd.args([
        "-std=c11",
        "-O2",
        "-ffp-contract=off",
        "-Wall",
        "-Wextra",
        "-Werror",
    ])
    .arg("-I")
    .arg(crate_dir().join("include"))
    .arg(source)
    .arg("-o")
    .arg(&exe);
    match link {
        Link::Dynamic => {
            cmd.arg("-L")
                .arg(&lib)
                .arg("-lrayproof")
                .arg(format!("-Wl,-rpath,{}", lib.display()));
        }
        Link::Static => {
            cmd.arg(lib.join("librayproof.a"))
                .args(["-lm", "-lpthread", "-ldl"]);
        }
    }
    let out = cmd.output().unwrap_or_else(|e| panic!("running {cc}: {e}"));
    assert!(
        out.status.success(),
        "{cc} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

fn run(exe: &Path, args: &[&Path]) -> Output {
    Command::new(exe)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("running {}: {e}", exe.display()))
}

fn text(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn the_c_api_answers_and_fails_as_documented_from_c() {
    for (name, link) in [("c_api", Link::Dynamic), ("c_api_static", Link::Static)] {
        let exe = compile(&crate_dir().join("tests/c_api.c"), name, link);
        let out = run(&exe, &[]);
        let stdout = text(&out);
        assert!(
            out.status.success(),
            "{name}:\n{stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let last = stdout.lines().last().unwrap_or_default();
        assert!(last.ends_with("checks, 0 failed"), "{name}: {stdout}");
        let n: u32 = last.split(' ').next().unwrap().parse().unwrap();
        assert!(n >= 25, "{name}: only {n} checks ran");
    }
}

/// The number after `key` in `line` (`"correct 158,"` → 158).
fn count_after(line: &str, key: &str) -> u64 {
    let rest = &line[line
        .find(key)
        .unwrap_or_else(|| panic!("no {key:?} in {line:?}"))
        + key.len()..];
    rest.trim_start()
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

fn line_with<'a>(stdout: &'a str, prefix: &str) -> &'a str {
    stdout
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line {prefix:?} in:\n{stdout}"))
}

#[test]
fn the_moller_trumbore_example_is_judged_and_shows_its_false_misses() {
    let cases = crate_dir().join("examples/hard_cases.jsonl");
    let source = crate_dir().join("examples/judge_mt.c");
    let dynamic = run(&compile(&source, "judge_mt", Link::Dynamic), &[&cases]);
    let stat = run(
        &compile(&source, "judge_mt_static", Link::Static),
        &[&cases],
    );
    let stdout = text(&dynamic);
    assert!(
        dynamic.status.success(),
        "judge_mt failed:\n{stdout}{}",
        String::from_utf8_lossy(&dynamic.stderr)
    );
    assert_eq!(
        stdout,
        text(&stat),
        "the static and the shared library answer alike"
    );
    println!("{stdout}");

    let lines = std::fs::read_to_string(&cases)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .count() as u64;
    assert_eq!(count_after(line_with(&stdout, "cases:"), "cases:"), lines);
    let total = line_with(&stdout, "total:");
    let (correct, false_hit, false_miss) = (
        count_after(total, "correct"),
        count_after(total, "false_hit"),
        count_after(total, "false_miss"),
    );
    assert_eq!(correct + false_hit + false_miss, lines, "{total}");
    let api = line_with(&stdout, "api:");
    assert_eq!(count_after(api, "error rows"), 0, "{api}");
    assert_eq!(count_after(api, "disagreements"), 0, "{api}");

    // The class table adds up to the totals, and has every class of the file.
    let mut sums = [0u64; 3];
    let mut classes = std::collections::BTreeMap::new();
    let header = stdout
        .lines()
        .position(|l| l.starts_with("class "))
        .expect("the class table");
    for row in stdout
        .lines()
        .skip(header + 1)
        .take_while(|l| !l.starts_with("cases:"))
    {
        let f: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(f.len(), 4, "{row}");
        let n: Vec<u64> = f[1..].iter().map(|x| x.parse().unwrap()).collect();
        for k in 0..3 {
            sums[k] += n[k];
        }
        classes.insert(f[0].to_string(), (n[0], n[1], n[2]));
    }
    assert_eq!(sums, [correct, false_hit, false_miss]);
    for class in [
        "vertex",
        "edge",
        "mesh_edge",
        "mesh_fan",
        "nearly_parallel",
        "near_boundary",
    ] {
        assert!(classes.contains_key(class), "no row for {class}:\n{stdout}");
    }

    // Plausible for a textbook f32 routine on these cases: mostly right,
    // but rays through the shared edges of a mesh fall through its cracks.
    assert!(correct * 2 > lines, "{total}");
    let (_, _, mesh_edge_misses) = classes["mesh_edge"];
    assert!(
        mesh_edge_misses > 0,
        "Möller–Trumbore missed no shared edge:\n{stdout}"
    );
    let groups = line_with(&stdout, "groups:");
    assert!(count_after(groups, "groups:") > 0, "{groups}");
    assert!(
        count_after(groups, "holes") <= count_after(groups, "groups:"),
        "{groups}"
    );
    let t = line_with(&stdout, "t of correct hits:");
    assert!(count_after(t, "exact") > 0, "{t}");
}

#[test]
fn the_example_refuses_a_missing_file_with_status_2() {
    let exe = compile(
        &crate_dir().join("examples/judge_mt.c"),
        "judge_mt_missing",
        Link::Dynamic,
    );
    let out = run(&exe, &[Path::new("/nonexistent/cases.jsonl")]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn the_readme_quickstart_is_this_example_and_prints_what_it_says() {
    let source = crate_dir().join("examples/quickstart.c");
    // The binding's own README (the project's README links to it).
    let readme = std::fs::read_to_string(crate_dir().join("README.md")).unwrap();
    let code = std::fs::read_to_string(&source).unwrap();
    assert!(
        readme.contains(&format!("```c\n{code}```")),
        "bindings/c/README.md does not show examples/quickstart.c as it is"
    );
    let out = run(&compile(&source, "quickstart", Link::Dynamic), &[]);
    assert!(out.status.success());
    let stdout = text(&out);
    let mut lines = stdout.lines();
    assert_eq!(lines.next(), Some("hit 1, t 1, edge"));
    let row: serde_json::Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    assert_eq!(row["verdict"], "false_miss");
    assert_eq!(row["exact"]["location"], "edge");
}
