//! What bad input each command was tried with, in one place: every test
//! here runs the `rayproof` binary on input a user could give (malformed,
//! huge, deeply nested, contradictory, or with a closed output) and states
//! what the command must do instead of crashing: refuse it with an error
//! that names the offending value, file or line, before doing any work, or
//! get on with the job. Sections are per command.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh folder under the temp dir, unique to this test and this run.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayproof-robust-{}-{test}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn rayproof() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rayproof"))
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The process ended by itself with `code` (not by a signal, not by a
/// panic), and printed no panic message.
fn assert_exit(out: &Output, code: i32) {
    let stderr = text(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(code),
        "status {:?}\nstdout: {}\nstderr: {stderr}",
        out.status,
        text(&out.stdout)
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!stderr.contains("overflow"), "{stderr}");
}

/// The command was refused with exit code 2, an error naming every one of
/// `needles`, and did no work (printed nothing on stdout).
fn assert_refused(out: &Output, needles: &[&str]) {
    assert_exit(out, 2);
    let stderr = text(&out.stderr);
    assert!(stderr.starts_with("rayproof: "), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "wanted `{needle}` in: {stderr}");
    }
    assert_eq!(text(&out.stdout), "", "work was done before the error");
}

// --- render

const CAMERA: &str = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n";
const JSON_CAMERA: &str = r#""camera": {"orthographic": {"center": [0, 0, 10], "direction": [0, 0, -1], "up": [0, 1, 0], "size": 5}}"#;

/// A scene of `n` nested groups (or transforms with a rotation) around one
/// polygon, one block a line: the deepest JSON any `n` needs.
fn nested_text(n: usize, transform: bool) -> String {
    let (open, close) = if transform {
        ("Transform { Rotate { 0 0 1 30 }\n", "}\n")
    } else {
        ("Group { numObjects 1\n", "}\n")
    };
    let mut s = String::from(CAMERA);
    if transform {
        // The top level must be a group.
        s.push_str("Group { numObjects 1\n");
    }
    let levels = if transform { n - 1 } else { n };
    s.push_str(&open.repeat(levels));
    s.push_str("Polygon { numVertices 3 vertex -1 -1 0 vertex 1 -1 0 vertex 0 1 0 }\n");
    s.push_str(&close.repeat(levels));
    if transform {
        s.push_str("}\n");
    }
    s
}

/// The JSON form of `n` nested groups around one sphere.
fn nested_json(n: usize) -> String {
    format!(
        "{{{JSON_CAMERA}, \"group\": {}{}{}}}",
        r#"{"group": {"objects": ["#.repeat(n),
        r#"{"sphere": {"center": [0, 0, 0], "radius": 1}}"#,
        "]}}".repeat(n)
    )
}

fn render_in(dir: &Path, args: &[&str]) -> Output {
    rayproof()
        .current_dir(dir)
        .arg("render")
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn render_refuses_a_scene_nested_100000_deep_naming_the_line_instead_of_overflowing_the_stack() {
    let dir = temp_dir("deep-text");
    // 9,000 was the first depth that crashed; 100,000 is a few MB of text.
    for (n, transform) in [(9_000, false), (100_000, false), (100_000, true)] {
        std::fs::write(dir.join("deep.txt"), nested_text(n, transform)).unwrap();
        let out = render_in(&dir, &["-input", "deep.txt", "-size", "2", "2"]);
        // Line 1 is the camera, line 2 the first group: the 41st level is line 42.
        let block = if transform { "Transform" } else { "Group" };
        assert_refused(
            &out,
            &[
                "deep.txt: line 42: ",
                &format!("`{block}` nested deeper than 40 groups and transforms"),
            ],
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_refuses_a_json_scene_nested_100000_deep_instead_of_overflowing_the_stack() {
    let dir = temp_dir("deep-json");
    std::fs::write(dir.join("deep.json"), nested_json(100_000)).unwrap();
    let out = render_in(&dir, &["-input", "deep.json", "-size", "2", "2"]);
    assert_refused(
        &out,
        &[
            "deep.json: line 1 column ",
            "nesting deeper than 40 groups and transforms is refused",
        ],
    );
    // Transforms nest with fewer brackets: 41 of them pass the bracket
    // scan and are refused by the nesting bound itself.
    let mut deep = String::from(r#"{"group": {"objects": ["#);
    deep.push_str(&r#"{"transform": {"ops": [], "object": "#.repeat(40));
    deep.push_str(r#"{"sphere": {"center": [0, 0, 0], "radius": 1}}"#);
    deep.push_str(&"}}".repeat(40));
    deep.push_str("]}}");
    std::fs::write(
        dir.join("t41.json"),
        format!("{{{JSON_CAMERA}, \"group\": {deep}}}"),
    )
    .unwrap();
    let out = render_in(&dir, &["-input", "t41.json", "-size", "2", "2"]);
    assert_refused(
        &out,
        &["t41.json: groups and transforms nested 41 deep: nesting deeper than 40 is refused"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_writes_to_json_that_it_reads_back_for_scenes_nested_to_the_limit() {
    let dir = temp_dir("deep-round-trip");
    for transform in [false, true] {
        // Before the bound, 50 nested groups wrote JSON the reader refused
        // ("recursion limit exceeded"); at the bound both directions work.
        std::fs::write(dir.join("at.txt"), nested_text(40, transform)).unwrap();
        let out = render_in(
            &dir,
            &[
                "-input",
                "at.txt",
                "-size",
                "2",
                "2",
                "--to-json",
                "at.json",
            ],
        );
        assert_exit(&out, 0);
        let out = render_in(
            &dir,
            &["-input", "at.json", "-size", "8", "8", "-output", "at.png"],
        );
        assert_exit(&out, 0);
        assert!(dir.join("at.png").exists());
        // One level more is refused by both readers.
        std::fs::write(dir.join("over.txt"), nested_text(41, transform)).unwrap();
        let out = render_in(&dir, &["-input", "over.txt", "-size", "2", "2"]);
        assert_refused(&out, &["over.txt: line 42: ", "nested deeper than 40"]);
    }
    std::fs::write(dir.join("over.json"), nested_json(41)).unwrap();
    let out = render_in(&dir, &["-input", "over.json", "-size", "2", "2"]);
    assert_refused(&out, &["over.json: ", "nesting deeper than 40"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// Two mirror planes facing each other across the camera: every camera
/// ray bounces between them until the bounce limit.
const MIRRORS: &str = "OrthographicCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 size 1 }
Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 1 1 1 } }
Materials { numMaterials 1
  PhongMaterial { diffuseColor 0.1 0.1 0.1 reflectiveColor 1 1 1 } }
Group { numObjects 3 MaterialIndex 0
  Plane { normal 0 0 1 offset 0 }
  Plane { normal 0 0 1 offset 10 }
  Sphere { center 100 100 100 radius 1 } }
";

#[test]
fn render_follows_100000_bounces_between_facing_mirrors_without_overflowing_the_stack() {
    let dir = temp_dir("mirrors");
    std::fs::write(dir.join("mirrors.txt"), MIRRORS).unwrap();
    // 4,000 bounces overflowed the stack when each bounce was a recursive call.
    let out = render_in(
        &dir,
        &[
            "-input",
            "mirrors.txt",
            "-size",
            "1",
            "1",
            "-output",
            "m.png",
            "-bounces",
            "100000",
            "-weight",
            "0",
            "--stats",
        ],
    );
    assert_exit(&out, 0);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("rays: primary 1, shadow 0, reflection 100000"),
        "{stdout}"
    );
    assert!(dir.join("m.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}
