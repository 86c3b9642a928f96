//! What bad input each command was tried with, in one place: every test
//! here runs the `rayproof` binary on input a user could give (malformed,
//! huge, deeply nested, contradictory, or with a closed output) and states
//! what the command must do instead of crashing: refuse it with an error
//! that names the offending value, file or line, before doing any work, or
//! get on with the job. Sections are per command.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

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

fn spheres() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/spheres.txt")
}

/// `rayproof render -input scenes/spheres.txt ARGS...` in `dir`.
fn render_spheres(dir: &Path, args: &[&str]) -> Output {
    rayproof()
        .current_dir(dir)
        .arg("render")
        .arg("-input")
        .arg(spheres())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn render_with_stdout_closed_writes_its_images_and_exits_quietly() {
    let dir = temp_dir("closed-stdout");
    let args = [
        "-size", "8", "8", "-output", "out.png", "--arith", "both", "--stats",
    ];
    // The reading end of the pipe is closed before the command writes
    // (`| head -0`): a broken pipe ends it quietly, with success.
    let mut child = rayproof()
        .current_dir(&dir)
        .arg("render")
        .arg("-input")
        .arg(spheres())
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_exit(&out, 0);
    assert_eq!(text(&out.stderr), "");
    for image in ["out.png", "out-f32.png"] {
        assert!(dir.join(image).exists(), "{image} was not written");
    }
    // A full disk is an error worth a message and a failing status, but
    // the images are written first all the same.
    std::fs::remove_file(dir.join("out.png")).unwrap();
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = rayproof()
        .current_dir(&dir)
        .arg("render")
        .arg("-input")
        .arg(spheres())
        .args(args)
        .stdout(full)
        .output()
        .unwrap();
    assert_exit(&out, 2);
    assert!(text(&out.stderr).starts_with("rayproof: stdout: No space left on device"));
    assert!(dir.join("out.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_checks_every_output_path_before_reading_the_scene_or_rendering() {
    let dir = temp_dir("output-paths");
    // Before the fix each of these rendered first (printing its timing
    // line, writing --to-json), then failed.
    for (args, error) in [
        (
            &["-output", "/nonexistent/dir/t.png"][..],
            "-output /nonexistent/dir/t.png: the folder /nonexistent/dir does not exist",
        ),
        (
            &["-normals", "n.png", "--to-json", "/nonexistent/s.json"][..],
            "--to-json /nonexistent/s.json: the folder /nonexistent does not exist",
        ),
        (
            &["-output", "."][..],
            "-output .: the output format is chosen by extension",
        ),
        (
            &["-depth", "1", "2", "sub.png/d.png"][..],
            "-depth sub.png/d.png: sub.png is not a folder",
        ),
        (
            &["-output", "a.png", "--to-json", "a.txt"][..],
            "--to-json a.txt: the file must end in .json",
        ),
    ] {
        std::fs::write(dir.join("sub.png"), b"").unwrap();
        let out = render_spheres(&dir, &[&["-size", "4", "4"], args].concat());
        assert_refused(&out, &[error]);
        assert!(!dir.join("a.png").exists() && !dir.join("n.png").exists());
    }
    // A TGA's header holds 16-bit sides: refused before a 70000-pixel render.
    let out = render_spheres(&dir, &["-size", "70000", "1", "-output", "wide.tga"]);
    assert_refused(
        &out,
        &["-output wide.tga: TGA images are at most 65535 pixels wide and high, not 70000 × 1"],
    );
    assert!(!dir.join("wide.tga").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_refuses_a_size_over_the_pixel_limit_before_allocating() {
    let dir = temp_dir("size");
    // 10^10 pixels allocated until memory ran out (a debug build panicked
    // on the u32 overflow of width × height first).
    for (w, h) in [
        ("100000", "100000"),
        ("33554433", "1"),
        ("4294967295", "4294967295"),
    ] {
        let out = render_spheres(&dir, &["-size", w, h, "-output", "big.png"]);
        assert_refused(
            &out,
            &[
                &format!("-size {w} {h}: "),
                "is more than the 33554432 an image may have",
            ],
        );
    }
    for (w, h, found) in [
        ("0", "4", "`0`"),
        ("4", "-1", "`-1`"),
        ("4", "1e3", "`1e3`"),
    ] {
        let out = render_spheres(&dir, &["-size", w, h]);
        assert_refused(&out, &["-size: expected a positive ", found]);
    }
    // The limit itself passes the size check: the refusal is for the
    // extension, checked next (rendering it would take a while).
    let out = render_spheres(&dir, &["-size", "33554432", "1", "-output", "big.jpg"]);
    assert_refused(
        &out,
        &["-output big.jpg: the output format is chosen by extension"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_refuses_non_finite_and_negative_numbers_in_every_numeric_option() {
    let dir = temp_dir("numbers");
    for (args, error) in [
        // A NaN weight was accepted and cast no reflection ray.
        (
            &["-weight", "NaN"][..],
            "-weight: expected a finite weight >= 0, found `NaN`",
        ),
        (
            &["-weight", "inf"][..],
            "-weight: expected a finite weight >= 0, found `inf`",
        ),
        (
            &["-weight", "-0.5"][..],
            "-weight: expected a finite weight >= 0, found `-0.5`",
        ),
        (
            &["-depth", "NaN", "2", "d.png"][..],
            "-depth: expected a finite near distance, found `NaN`",
        ),
        (
            &["-depth", "1", "infinity", "d.png"][..],
            "-depth: expected a finite far distance, found `infinity`",
        ),
        (
            &["-depth", "2", "1", "d.png"][..],
            "-depth: need finite NEAR < FAR, found 2 1",
        ),
        (
            &["-bounces", "-1"][..],
            "-bounces: expected a count of at most 1000000, found `-1`",
        ),
        (
            &["-bounces", "1000001"][..],
            "-bounces: expected a count of at most 1000000, found `1000001`",
        ),
    ] {
        let out = render_spheres(&dir, &[&["-size", "4", "4"], args].concat());
        assert_refused(&out, &[error]);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_refuses_a_repeated_option_instead_of_letting_the_last_one_win() {
    let dir = temp_dir("repeated");
    for args in [
        &["-output", "a.png", "-output", "b.png"][..],
        &["-bounces", "2", "-bounces", "3"][..],
        &["--arith", "f32", "--arith", "exact"][..],
        &["-shadows", "-shadows"][..],
    ] {
        let out = render_spheres(&dir, &[&["-size", "4", "4"], args].concat());
        assert_refused(&out, &[&format!("rayproof: {} given twice", args[0])]);
    }
    let out = render_spheres(&dir, &["-size", "4", "4", "-size", "8", "8"]);
    assert_refused(&out, &["rayproof: -size given twice"]);
    assert!(!dir.join("a.png").exists() && !dir.join("b.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_refuses_two_outputs_naming_the_same_file() {
    let dir = temp_dir("same-file");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::copy(spheres().with_extension("json"), dir.join("s.json")).unwrap();
    for (args, error) in [
        (
            &["-output", "a.png", "-depth", "1", "2", "a.png"][..],
            "-output and -depth both name a.png",
        ),
        (
            &["-output", "a.png", "-normals", "./sub/../a.png"][..],
            "-output and -normals both name ./sub/../a.png",
        ),
        // With --arith both the f32 colour image goes to STEM-f32.EXT.
        (
            &["-output", "a.png", "--arith", "both", "--diff", "a-f32.png"][..],
            "-output's f32 image and --diff both name a-f32.png",
        ),
        (
            &[
                "-normals", "n.png", "-depth", "1", "2", "N.png", "-output", "n.png",
            ][..],
            "-output and -normals both name n.png",
        ),
    ] {
        let out = render_spheres(&dir, &[&["-size", "4", "4"], args].concat());
        assert_refused(&out, &[error]);
        assert!(!dir.join("a.png").exists());
    }
    // Nor may an output overwrite the scene it renders.
    let out = render_in(
        &dir,
        &[
            "-input",
            "s.json",
            "-size",
            "4",
            "4",
            "--to-json",
            "./s.json",
        ],
    );
    assert_refused(&out, &["-input and --to-json both name ./s.json"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_accepts_image_extensions_in_any_case() {
    let dir = temp_dir("extension-case");
    let out = render_spheres(
        &dir,
        &[
            "-size", "4", "4", "-output", "A.PNG", "-depth", "8", "11", "D.Tga",
        ],
    );
    assert_exit(&out, 0);
    assert_eq!(&std::fs::read(dir.join("A.PNG")).unwrap()[1..4], b"PNG");
    assert_eq!(
        std::fs::read(dir.join("D.Tga")).unwrap().len(),
        18 + 4 * 4 * 3
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A scene of one mesh, `mesh.obj`, written to `dir` with `obj` as its text.
fn mesh_scene(dir: &Path, obj: &[u8]) {
    std::fs::write(dir.join("mesh.obj"), obj).unwrap();
    std::fs::write(
        dir.join("mesh.txt"),
        format!("{CAMERA}Group {{ numObjects 1 TriangleMesh {{ obj_file mesh.obj }} }}\n"),
    )
    .unwrap();
}

#[test]
fn render_refuses_an_obj_without_faces_naming_the_file() {
    let dir = temp_dir("obj-no-face");
    // Each of these became an empty mesh and a blank image, with status 0.
    for (obj, line) in [
        (&b""[..], 1),
        (&b"# just a comment\n\n"[..], 2),
        (&b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"[..], 3),
        // A text file given by mistake: no `v` or `f` line at all.
        (
            &b"Dear diary,\nthe render came out blank.\nvery truly yours\n"[..],
            3,
        ),
    ] {
        mesh_scene(&dir, obj);
        let out = render_in(
            &dir,
            &["-input", "mesh.txt", "-size", "4", "4", "-output", "m.png"],
        );
        assert_refused(
            &out,
            &[&format!(
                "mesh.obj: line {line}: the file ends without a face (`f` line): a mesh needs at least one"
            )],
        );
        assert!(!dir.join("m.png").exists());
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_reads_an_obj_with_a_non_utf8_comment_and_names_the_line_of_a_non_utf8_number() {
    let dir = temp_dir("obj-bytes");
    // Latin-1 "é" in a comment and in a group name used to reject the mesh.
    mesh_scene(
        &dir,
        b"# caf\xe9\ng caf\xe9\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n",
    );
    let out = render_in(
        &dir,
        &["-input", "mesh.txt", "-size", "4", "4", "-output", "m.png"],
    );
    assert_exit(&out, 0);
    assert!(dir.join("m.png").exists());
    // In a data line the byte is an error, naming file and line.
    mesh_scene(&dir, b"v -1 -1 0\nv 1 -1 0\nv 0 1\xe9 0\nf 1 2 3\n");
    let out = render_in(
        &dir,
        &["-input", "mesh.txt", "-size", "4", "4", "-output", "n.png"],
    );
    assert_refused(
        &out,
        &["mesh.obj: line 3: expected a finite number, found `1\u{fffd}`"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_reads_a_scene_with_a_non_utf8_comment_and_names_the_line_of_a_non_utf8_token() {
    let dir = temp_dir("scene-bytes");
    let mut scene = b"# caf\xe9 scene\n".to_vec();
    scene.extend_from_slice(CAMERA.as_bytes());
    scene.extend_from_slice(b"Group { numObjects 1 Sphere { center 0 0 0 radius 1 } }\n");
    std::fs::write(dir.join("s.txt"), &scene).unwrap();
    let out = render_in(&dir, &["-input", "s.txt", "-size", "4", "4"]);
    assert_exit(&out, 0);
    std::fs::write(
        dir.join("t.txt"),
        [CAMERA.as_bytes(), b"Gr\xe9up { }\n"].concat(),
    )
    .unwrap();
    let out = render_in(&dir, &["-input", "t.txt", "-size", "4", "4"]);
    assert_refused(
        &out,
        &["t.txt: line 2: expected one of ", "found `Gr\u{fffd}up`"],
    );
    // The JSON form must be UTF-8: the error says where it is not.
    std::fs::write(dir.join("u.json"), b"{\"camera\": \"caf\xe9\"}").unwrap();
    let out = render_in(&dir, &["-input", "u.json", "-size", "4", "4"]);
    assert_refused(
        &out,
        &["u.json: byte 15 is not UTF-8, which the JSON form must be"],
    );
    std::fs::remove_dir_all(&dir).ok();
}
