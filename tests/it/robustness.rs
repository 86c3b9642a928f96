//! What bad input each command was tried with, in one place: every test
//! here runs the `rayproof` binary on input a user could give (malformed,
//! huge, deeply nested, contradictory, or with a closed output) and states
//! what the command must do instead of crashing: refuse it with an error
//! that names the offending value, file or line, before doing any work, or
//! get on with the job. Sections are per command.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A fresh folder under the temp dir, unique to this test and this run.
pub(crate) fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rayproof-robust-{}-{test}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub(crate) fn rayproof() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rayproof"))
}

pub(crate) fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The process ended by itself with `code` (not by a signal, not by a
/// panic), and printed no panic message.
pub(crate) fn assert_exit(out: &Output, code: i32) {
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
pub(crate) fn assert_refused(out: &Output, needles: &[&str]) {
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
pub(crate) fn mesh_scene(dir: &Path, obj: &[u8]) {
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

// --- shared by the sections below

/// One ray–triangle case that hits the interior at t = 1.
pub(crate) const CASE: &str = r#"{"query":"barycentric","ray":{"origin":[0.25,0.5,-1],"dir":[0,0,1]},"triangle":[[0,0,0],[1,0,0],[0,1,0]]}"#;

/// [`CASE`] with a claim.
pub(crate) fn claim(hit: bool) -> String {
    format!("{},\"claim\":{{\"hit\":{hit}}}}}", &CASE[..CASE.len() - 1])
}

/// The JSON rows of an output.
pub(crate) fn rows(out: &Output) -> Vec<serde_json::Value> {
    text(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// Runs `rayproof ARGS` with `input` on standard input.
pub(crate) fn run_with_input(args: &[&str], input: &[u8]) -> Output {
    use std::io::Write;
    let mut child = rayproof()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

/// Kills `pid` if it still runs after `secs`: a hang fails the test
/// instead of stalling the suite.
pub(crate) fn watchdog(pid: u32, secs: u64) {
    std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_secs(secs));
        let _ = Command::new("kill").arg("-9").arg(pid.to_string()).status();
    });
}

/// Sends one line, then reads one row before sending the next: the
/// command answers a line as soon as it arrives, not at end of input.
fn answers_each_line_before_the_next(args: &[&str], lines: &[String], key: &str) {
    use std::io::{BufRead, BufReader, Write};
    let mut child = rayproof()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    watchdog(child.id(), 120);
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    for (i, l) in lines.iter().enumerate() {
        writeln!(stdin, "{l}").unwrap();
        stdin.flush().unwrap();
        let mut row = String::new();
        stdout.read_line(&mut row).unwrap();
        let v: serde_json::Value = serde_json::from_str(&row)
            .unwrap_or_else(|e| panic!("row {i} before the next line was sent: {e}: {row:?}"));
        assert_eq!(v["line"], i + 1, "{row}");
        assert!(v.get(key).is_some(), "{row}");
    }
    drop(stdin);
    let status = child.wait().unwrap();
    assert!(
        status.code().is_some(),
        "killed by the watchdog: no answer before the next line"
    );
}

// --- check

#[test]
fn check_gives_a_non_utf8_line_mid_file_one_error_row_and_goes_on_to_the_next_file() {
    let dir = temp_dir("check-utf8");
    let a = dir.join("a.jsonl");
    let mut bytes = format!("{CASE}\n").into_bytes();
    bytes.extend_from_slice(b"{\"query\": \"slab\xff\xfe\"}\n");
    bytes.extend_from_slice(format!("{CASE}\n").as_bytes());
    std::fs::write(&a, bytes).unwrap();
    let b = dir.join("b.jsonl");
    std::fs::write(&b, format!("{CASE}\n")).unwrap();
    let out = rayproof().arg("check").arg(&a).arg(&b).output().unwrap();
    assert_exit(&out, 1);
    let r = rows(&out);
    assert_eq!(r.len(), 4, "{r:?}");
    assert_eq!(r[0]["exact"]["hit"], true);
    assert_eq!(r[1]["line"], 2);
    assert!(
        r[1]["error"].as_str().unwrap().contains("UTF-8"),
        "{}",
        r[1]
    );
    assert_eq!(r[2]["line"], 3);
    assert_eq!(r[2]["exact"]["hit"], true);
    assert_eq!(r[3]["file"], b.display().to_string());
    assert_eq!(r[3]["exact"]["hit"], true);
}

#[test]
fn check_gives_a_broken_symlink_and_a_missing_file_one_row_each_and_goes_on() {
    let dir = temp_dir("check-broken");
    let good = dir.join("good.jsonl");
    std::fs::write(&good, format!("{CASE}\n")).unwrap();
    let link = dir.join("dangling.jsonl");
    std::os::unix::fs::symlink(dir.join("nowhere"), &link).unwrap();
    let missing = dir.join("missing.jsonl");
    let out = rayproof()
        .arg("check")
        .arg(&link)
        .arg(&missing)
        .arg(&dir)
        .output()
        .unwrap();
    assert_exit(&out, 1);
    let r = rows(&out);
    let errors: Vec<&serde_json::Value> = r.iter().filter(|v| v.get("error").is_some()).collect();
    // The dangling link is named once as given; walking the folder finds
    // it again as the same path and does not repeat it.
    assert_eq!(errors.len(), 2, "{r:?}");
    assert_eq!(errors[0]["file"], link.display().to_string());
    assert_eq!(errors[1]["file"], missing.display().to_string());
    let decided: Vec<_> = r.iter().filter(|v| v.get("exact").is_some()).collect();
    assert_eq!(
        decided.len(),
        1,
        "the good file after them is checked: {r:?}"
    );
    assert_eq!(decided[0]["file"], good.display().to_string());
}

#[test]
fn check_walks_a_symlink_loop_once_per_real_file_in_sorted_order() {
    let dir = temp_dir("check-loop");
    let sub = dir.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.join("b.jsonl"), format!("{CASE}\n")).unwrap();
    std::fs::write(sub.join("a.jsonl"), format!("{CASE}\n{CASE}\n")).unwrap();
    std::os::unix::fs::symlink(".", dir.join("loop")).unwrap();
    std::os::unix::fs::symlink("..", sub.join("up")).unwrap();
    let out = rayproof().arg("check").arg(&dir).output().unwrap();
    assert_exit(&out, 0);
    let files: Vec<String> = rows(&out)
        .iter()
        .map(|v| v["file"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        files,
        vec![
            dir.join("b.jsonl").display().to_string(),
            sub.join("a.jsonl").display().to_string(),
            sub.join("a.jsonl").display().to_string(),
        ]
    );
}

/// Peak resident memory of a running process, in KiB (Linux).
fn peak_kib(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn check_streams_a_gigabyte_in_bounded_memory_with_an_overlong_line_as_one_error_row() {
    use std::io::{BufRead, BufReader, Write};
    const GIB: usize = 1 << 30;
    let mut child = rayproof()
        .args(["check", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    watchdog(pid, 900);
    let mut stdin = child.stdin.take().unwrap();
    // 64 KiB comment lines (skipped without a row), a case every 1024
    // lines, and one 4 MiB line (over the 1 MiB limit) half way.
    let comment = format!("#{}\n", "x".repeat((1 << 16) - 2));
    let writer = std::thread::spawn(move || {
        let mut sent = 0usize;
        let mut lines = 0usize;
        let mut cases = 0usize;
        while sent < GIB {
            if lines.is_multiple_of(1024) {
                writeln!(stdin, "{CASE}").unwrap();
                cases += 1;
            }
            if lines == 8192 {
                stdin.write_all(&vec![b'7'; 4 << 20]).unwrap();
                stdin.write_all(b"\n").unwrap();
                sent += 4 << 20;
                lines += 1;
            }
            stdin.write_all(comment.as_bytes()).unwrap();
            sent += comment.len();
            lines += 1;
        }
        stdin.flush().unwrap();
        // Still running (it waits for the end of input): its peak so far.
        let peak = peak_kib(pid);
        drop(stdin);
        (cases, peak)
    });
    let mut decided = 0;
    let mut errors = Vec::new();
    for line in BufReader::new(child.stdout.take().unwrap()).lines() {
        let v: serde_json::Value = serde_json::from_str(&line.unwrap()).unwrap();
        if v.get("error").is_some() {
            errors.push(v);
        } else {
            assert_eq!(v["exact"]["hit"], true);
            decided += 1;
        }
    }
    let (cases, peak) = writer.join().unwrap();
    let status = child.wait().unwrap();
    assert_eq!(
        status.code(),
        Some(1),
        "the overlong line makes the exit code 1"
    );
    assert_eq!(decided, cases);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0]["error"]
            .as_str()
            .unwrap()
            .contains("longer than the limit")
    );
    assert!(
        peak < 64 * 1024,
        "peak memory {peak} KiB for a 1 GiB stream: not flat in the input size"
    );
}

#[test]
fn check_answers_each_line_of_a_pipe_before_the_next_arrives() {
    answers_each_line_before_the_next(
        &["check", "-"],
        &[CASE.to_string(), CASE.to_string()],
        "exact",
    );
}

#[test]
fn check_exits_quietly_when_its_reader_goes_away() {
    // `check - | head -1` with more input still to come: exit 141 (as a
    // tool killed by SIGPIPE), no panic, no hang.
    use std::io::{BufRead, BufReader, Write};
    let mut child = rayproof()
        .args(["check", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    watchdog(child.id(), 120);
    let mut stdin = child.stdin.take().unwrap();
    writeln!(stdin, "{CASE}").unwrap();
    stdin.flush().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    stdout.read_line(&mut first).unwrap();
    assert!(first.contains("\"exact\""), "{first}");
    drop(stdout);
    // More lines after the reader has gone; stdin stays open.
    let _ = writeln!(stdin, "{CASE}");
    let _ = stdin.flush();
    let out = child.wait_with_output().unwrap();
    assert_exit(&out, 141);
    drop(stdin);
}

#[test]
fn check_treats_bad_numbers_keys_and_expects_as_error_rows() {
    let with = |extra: &str| format!("{},{extra}}}", &CASE[..CASE.len() - 1]);
    let lines = [
        // A hex float with a huge exponent and a decimal far below the
        // smallest subnormal read alike: correctly rounded (to 0).
        CASE.replace("[0.25,0.5,-1]", r#"["0x1p-100000",0.5,-1]"#),
        CASE.replace("[0.25,0.5,-1]", "[1e-100001,0.5,-1]"),
        // Out of range either way: the same error.
        CASE.replace("[0.25,0.5,-1]", r#"["0x1p100000",0.5,-1]"#),
        CASE.replace("[0.25,0.5,-1]", "[1e100001,0.5,-1]"),
        // A sign inside `bits:`.
        CASE.replace("[0.25,0.5,-1]", r#"["bits:+3f800000",0.5,-1]"#),
        // A key given twice.
        with(r#""query":"plucker""#),
        // An expect with no known field, and one with a misspelt field.
        with(r#""expect":{}"#),
        with(r#""expect":{"hitt":true}"#),
    ];
    let mut input = "\u{feff}".to_string(); // a BOM starts the stream: skipped
    for l in &lines {
        input.push_str(l);
        input.push('\n');
    }
    let out = run_with_input(&["check", "-"], input.as_bytes());
    assert_exit(&out, 1);
    let r = rows(&out);
    assert_eq!(r.len(), lines.len(), "{r:?}");
    assert_eq!(
        r[0]["exact"], r[1]["exact"],
        "hex and decimal underflow alike"
    );
    assert!(r[0].get("error").is_none(), "{}", r[0]);
    let e2 = r[2]["error"].as_str().unwrap();
    let e3 = r[3]["error"].as_str().unwrap();
    assert!(
        e2.contains("out of range") && e3.contains("out of range"),
        "{e2} / {e3}"
    );
    for (i, what) in [(4, "bits:"), (5, "twice"), (6, "expect"), (7, "hitt")] {
        let e = r[i]["error"]
            .as_str()
            .unwrap_or_else(|| panic!("row {i}: {}", r[i]));
        assert!(e.contains(what), "row {i}: {e}");
    }
}

#[test]
fn check_and_judge_refuse_absurd_thread_counts() {
    for cmd in ["check", "judge"] {
        let out = rayproof()
            .args([cmd, "--threads", "10000", "-"])
            .output()
            .unwrap();
        assert_refused(&out, &["--threads 10000"]);
        let out = rayproof()
            .args([cmd, "--threads", "0", "-"])
            .output()
            .unwrap();
        assert_refused(&out, &["--threads"]);
    }
}

// --- judge

#[test]
fn judge_answers_each_claim_of_a_pipe_before_the_next_arrives() {
    answers_each_line_before_the_next(&["judge", "-"], &[claim(true), claim(false)], "verdict");
}

#[test]
fn judge_gives_bad_lines_error_rows_and_goes_on() {
    let input = format!(
        "{}\n{}\nnot json\n{}\n",
        claim(true),
        claim(true).replace("\"hit\":true", "\"hit\":true,\"tt\":1"),
        claim(false)
    );
    let out = run_with_input(&["judge", "-"], input.as_bytes());
    assert_exit(&out, 1);
    let r = rows(&out);
    assert_eq!(r.len(), 4);
    assert_eq!(r[0]["verdict"], "correct");
    assert!(r[1]["error"].as_str().unwrap().contains("tt"), "{}", r[1]);
    assert!(r[2].get("error").is_some());
    assert_eq!(r[3]["verdict"], "false_miss");
    let out = run_with_input(&["judge", "--no-fail", "-"], input.as_bytes());
    assert_exit(&out, 0);
}

#[test]
fn judge_checks_its_report_folder_before_reading_a_claim() {
    let dir = temp_dir("judge-report");
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let out = run_with_input(
        &["judge", "--report", file.to_str().unwrap(), "-"],
        claim(true).as_bytes(),
    );
    assert_refused(&out, &["not a directory"]);
}

// --- cases

#[test]
fn cases_refuses_bad_plans_and_paths_before_writing() {
    let dir = temp_dir("cases");
    for (args, needle) in [
        (vec!["--count", "0"], "--count"),
        (vec!["--tests", "slabb"], "slabb"),
        (vec!["--classes", "nope"], "nope"),
        (vec!["--shard", "3/2"], "3/2"),
        (vec!["--shard", " 1/2"], "1/2"),
    ] {
        let out = rayproof().arg("cases").args(&args).output().unwrap();
        assert_exit(&out, 2);
        assert!(
            text(&out.stderr).contains(needle),
            "{args:?}: {}",
            text(&out.stderr)
        );
    }
    let target = dir.join("no/such/dir/cases.jsonl");
    let out = rayproof()
        .args(["cases", "--out"])
        .arg(&target)
        .output()
        .unwrap();
    assert_refused(&out, &["not a directory"]);
}

// --- campaign

/// The command of a small campaign into `out`.
pub(crate) fn small_campaign(out: &Path) -> Command {
    let mut cmd = rayproof();
    cmd.args([
        "campaign",
        "--tests",
        "slab,barycentric",
        "--classes",
        "random,mesh_edge",
        "--cases",
        "20",
        "--out",
    ])
    .arg(out);
    cmd
}

/// A small campaign shard into `dir/name`; its report.
pub(crate) fn shard(dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let o = small_campaign(&out).args(args).output().unwrap();
    assert_exit(&o, 0);
    out.join("report.json")
}

pub(crate) fn merge(dir: &Path, reports: &[&Path], extra: &[&str]) -> Output {
    rayproof()
        .args(["campaign", "merge", "--out"])
        .arg(dir.join("merged"))
        .args(reports)
        .args(extra)
        .output()
        .unwrap()
}

/// `report` with `edit` applied to its JSON, written beside it.
pub(crate) fn tampered(
    report: &Path,
    name: &str,
    edit: impl FnOnce(&mut serde_json::Value),
) -> PathBuf {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap();
    edit(&mut v);
    let path = report.with_file_name(name);
    std::fs::write(&path, v.to_string()).unwrap();
    path
}

#[test]
fn campaign_merge_refuses_overlapping_missing_and_foreign_shards() {
    let dir = temp_dir("merge");
    let whole = shard(&dir, "whole", &[]);
    let half0 = shard(&dir, "h0", &["--shard", "0/2"]);
    let half1 = shard(&dir, "h1", &["--shard", "1/2"]);
    let quarter0 = shard(&dir, "q0", &["--shard", "0/4"]);
    let other_tests = {
        let out = dir.join("other");
        let o = rayproof()
            .args([
                "campaign",
                "--tests",
                "slab",
                "--classes",
                "random",
                "--cases",
                "20",
                "--shard",
                "1/2",
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert_exit(&o, 0);
        out.join("report.json")
    };
    let other_seed = shard(&dir, "seed", &["--shard", "1/2", "--seed", "9"]);
    // The good merge: two halves give the whole.
    let good = merge(&dir, &[&half0, &half1], &[]);
    assert_exit(&good, 0);
    let merged: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("merged/report.json")).unwrap())
            .unwrap();
    let whole_v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&whole).unwrap()).unwrap();
    assert_eq!(merged["cells"], whole_v["cells"]);
    for (reports, needle) in [
        (vec![&whole, &half1], "shard counts"),
        (vec![&half0, &quarter0], "shard counts"),
        (vec![&half0], "shards missing: 1/2"),
        (vec![&half0, &half0], "in both"),
        (vec![&half0, &other_tests], "different tests"),
        (vec![&half0, &other_seed], "different seeds"),
    ] {
        let paths: Vec<&Path> = reports.iter().map(|p| p.as_path()).collect();
        let out = merge(&dir, &paths, &[]);
        assert_refused(&out, &[needle]);
    }
}

#[test]
fn campaign_merge_refuses_tampered_reports() {
    let dir = temp_dir("tamper");
    let half0 = shard(&dir, "h0", &["--shard", "0/2"]);
    let half1 = shard(&dir, "h1", &["--shard", "1/2"]);
    let first_cell = |v: &mut serde_json::Value| -> String {
        v["cells"]
            .as_object()
            .unwrap()
            .keys()
            .next()
            .unwrap()
            .clone()
    };
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let edits: Vec<(&str, Edit, &str)> = vec![
        (
            "wrap.json",
            Box::new(move |v| {
                let k = first_cell(v);
                v["cells"][&k]["cases"] = u64::MAX.into();
            }),
            "cases",
        ),
        (
            "over.json",
            Box::new(move |v| {
                let k = first_cell(v);
                v["cells"][&k]["false_hit"] = 500.into();
            }),
            "cases",
        ),
        (
            "nine.json",
            Box::new(|v| v["shards"] = serde_json::json!(["9/2"])),
            "9/2",
        ),
        (
            "empty.json",
            Box::new(|v| v["shards"] = serde_json::json!([])),
            "no shard",
        ),
        (
            "space.json",
            Box::new(|v| v["shards"] = serde_json::json!([" 1/2"])),
            "\" 1/2\"",
        ),
        (
            "runs.json",
            Box::new(|v| {
                let k = v["cases_run"]
                    .as_object()
                    .unwrap()
                    .keys()
                    .next()
                    .unwrap()
                    .clone();
                v["cases_run"][&k] = 1_000_000_000u64.into();
            }),
            "ran 1000000000 cases",
        ),
    ];
    for (name, edit, needle) in edits {
        let bad = tampered(&half1, name, edit);
        let out = merge(&dir, &[&half0, &bad], &[]);
        assert_refused(&out, &[needle]);
    }
}

/// The sum of the histogram `field` of a cell.
fn hist_sum(cell: &serde_json::Value, field: &str) -> u64 {
    cell[field]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .sum()
}

/// The key of the first cell of `v` that `pick` accepts.
fn cell_where(v: &serde_json::Value, pick: impl Fn(&serde_json::Value) -> bool) -> String {
    v["cells"]
        .as_object()
        .unwrap()
        .iter()
        .find(|(_, c)| pick(c))
        .map(|(k, _)| k.clone())
        .expect("no such cell in the shard")
}

#[test]
fn campaign_merge_refuses_shards_whose_numbers_contradict_each_other_naming_file_and_field() {
    let dir = temp_dir("contradict");
    let half0 = shard(&dir, "h0", &["--shard", "0/2"]);
    let half1 = shard(&dir, "h1", &["--shard", "1/2"]);
    let agreeing = |c: &serde_json::Value| hist_sum(c, "disagree_margin_hist") == 0;
    let t_measured = |c: &serde_json::Value| hist_sum(c, "t_ulps_hist") > 0;
    let disagreeing = |c: &serde_json::Value| hist_sum(c, "disagree_margin_hist") > 0;
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    // Issue 16 row 6, and the like: each a report that parses, whose
    // numbers contradict each other.
    let edits: Vec<(&str, Edit, &[&str])> = vec![
        (
            "queries.json",
            Box::new(|v| v["timing"]["slab"]["queries"] = 1_000_000_000_000u64.into()),
            &["timing.slab.queries", "1000000000000"],
        ),
        (
            "negative.json",
            Box::new(|v| v["timing"]["slab"]["seconds"] = (-5.0).into()),
            &["timing.slab.seconds", "-5"],
        ),
        (
            "no-timing.json",
            Box::new(|v| {
                v["timing"].as_object_mut().unwrap().remove("slab");
            }),
            &["timing.slab"],
        ),
        (
            "margin.json",
            Box::new(move |v| {
                let k = cell_where(v, agreeing);
                v["cells"][&k]["disagree_margin_max"] = 1e300.into();
            }),
            &["disagree_margin_max", "no disagreement"],
        ),
        (
            "margin-bucket.json",
            Box::new(move |v| {
                let k = cell_where(v, disagreeing);
                v["cells"][&k]["disagree_margin_max"] = 1e30.into();
            }),
            &["disagree_margin_max", "disagree_margin_hist"],
        ),
        (
            "failures.json",
            Box::new(|v| v["failures_total"] = 3.into()),
            &["failures_total", "3", "lists 0"],
        ),
        (
            "hist.json",
            Box::new(move |v| {
                let k = cell_where(v, |c| t_measured(c) && c["t_ulps_hist"][7] == 0);
                // One t error moved to the open last bucket: the sum holds.
                let h = v["cells"][&k]["t_ulps_hist"].as_array_mut().unwrap();
                let i = h.iter().position(|x| x.as_u64() != Some(0)).unwrap();
                h[i] = (h[i].as_u64().unwrap() - 1).into();
                h[7] = (h[7].as_u64().unwrap() + 1).into();
            }),
            &["t_ulps_hist", "t_ulps_max"],
        ),
        (
            "hist-agree.json",
            Box::new(move |v| {
                let k = cell_where(v, t_measured);
                let c = &mut v["cells"][&k];
                let n = c["agree"].as_u64().unwrap() + c["wrong_winding"].as_u64().unwrap();
                c["t_ulps_hist"][0] = (n + 1).into();
            }),
            &["t_ulps_hist", "both hit"],
        ),
        (
            "unknown.json",
            Box::new(|v| v["signature"] = "trust me".into()),
            &["unknown field `signature`"],
        ),
        (
            "unknown-cell-field.json",
            Box::new(move |v| {
                let k = cell_where(v, |_| true);
                v["cells"][&k]["bugs"] = 0.into();
            }),
            &["unknown field `bugs`"],
        ),
        (
            "form.json",
            Box::new(move |v| {
                let k = cell_where(v, |_| true);
                let c = v["cells"][&k].clone();
                let parts: Vec<&str> = k.splitn(3, '/').collect();
                v["cells"][format!("{}/nonesuch/{}", parts[0], parts[2])] = c;
            }),
            &["nonesuch", "not a form of"],
        ),
        (
            "sample.json",
            Box::new(move |v| {
                let k = cell_where(v, |c| !c["samples"].as_array().unwrap().is_empty());
                v["cells"][&k]["samples"][0]["case"]["name"] = "forged".into();
            }),
            &["samples", "not the case"],
        ),
        (
            "sample-ulps.json",
            Box::new(move |v| {
                let k = cell_where(v, |c| !c["samples"].as_array().unwrap().is_empty());
                v["cells"][&k]["samples"][0]["t_ulps"] = 99.into();
            }),
            &["samples", "t_ulps"],
        ),
    ];
    let mut accepted = Vec::new();
    for (name, edit, needles) in edits {
        let bad = tampered(&half1, name, edit);
        let out = merge(&dir, &[&half0, &bad], &[]);
        // Merged (exit 0, or 1 for a report that claims bugs).
        if out.status.code() != Some(2) {
            accepted.push(name);
            continue;
        }
        let mut needles = needles.to_vec();
        needles.push(name);
        assert_refused(&out, &needles);
    }
    assert!(accepted.is_empty(), "merge accepted {accepted:?}");
    // The shards as written still merge.
    assert_exit(&merge(&dir, &[&half0, &half1], &[]), 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn campaign_merge_refuses_time_truncated_shards_unless_partial_and_then_labels_them() {
    let dir = temp_dir("truncated");
    let mut reports = Vec::new();
    for k in 0..2 {
        let out = dir.join(format!("t{k}"));
        let o = rayproof()
            .args([
                "campaign",
                "--tests",
                "slab",
                "--classes",
                "random",
                "--cases",
                "1000000000",
                "--time",
                "1",
            ])
            .args(["--shard", &format!("{k}/2"), "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert_exit(&o, 0);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        assert_eq!(v["truncated"], true);
        let ran = v["cases_run"]["slab/random"].as_u64().unwrap();
        assert!(ran > 0 && ran < 500_000_000, "records what ran: {ran}");
        assert!(text(&o.stdout).contains("Partial report"));
        reports.push(out.join("report.json"));
    }
    let paths: Vec<&Path> = reports.iter().map(|p| p.as_path()).collect();
    assert_refused(&merge(&dir, &paths, &[]), &["--time", "--partial"]);
    let out = merge(&dir, &paths, &["--partial"]);
    assert_exit(&out, 0);
    assert!(
        text(&out.stdout).contains("Partial report"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn campaign_checks_its_output_folder_before_any_work() {
    let dir = temp_dir("campaign-out");
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let child = rayproof()
        .args(["campaign", "--cases", "1000000000", "--out"])
        .arg(&file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    watchdog(child.id(), 120);
    let out = child.wait_with_output().unwrap();
    assert_refused(&out, &["not a directory"]);
}

#[test]
fn campaign_refuses_a_test_or_class_named_twice_before_any_work() {
    // Run twice into one report, its counts would not match its plan.
    for (args, needle) in [
        (["--tests", "slab,slab"], "--tests names \"slab\" twice"),
        (
            ["--classes", "random,random"],
            "--classes names \"random\" twice",
        ),
    ] {
        let out = rayproof()
            .arg("campaign")
            .args(args)
            .args(["--cases", "1000000000", "--out", "/nonexistent/never"])
            .output()
            .unwrap();
        assert_refused(&out, &[needle]);
    }
}

#[test]
fn campaign_survives_a_closed_or_full_stdout() {
    // `--list-classes | true`: the reader is gone before we write.
    let mut child = rayproof()
        .args(["campaign", "--list-classes"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 141)),
        "{:?}",
        out.status
    );
    assert!(!text(&out.stderr).contains("panicked"));
    // `> /dev/full`: the report is written first, then the error is named.
    let dir = temp_dir("campaign-full");
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = rayproof()
        .args([
            "campaign",
            "--tests",
            "slab",
            "--classes",
            "random",
            "--cases",
            "5",
            "--out",
        ])
        .arg(dir.join("out"))
        .stdout(full)
        .output()
        .unwrap();
    assert_exit(&out, 2);
    assert!(
        text(&out.stderr).contains("writing standard output"),
        "{}",
        text(&out.stderr)
    );
    assert!(dir.join("out/report.json").exists(), "the report was lost");
}

// --- corpus

#[test]
fn corpus_add_checks_the_whole_batch_before_writing_anything() {
    let dir = temp_dir("corpus");
    let corpus = dir.join("corpus");
    let named = |n: &str| format!("{},\"name\":\"{n}\"}}", &CASE[..CASE.len() - 1]);
    let add = |input: String, extra: &[&str]| {
        run_with_input(
            &[
                &[
                    "corpus",
                    "add",
                    "--no-minimise",
                    "--dir",
                    corpus.to_str().unwrap(),
                ],
                extra,
                &["-"],
            ]
            .concat(),
            input.as_bytes(),
        )
    };
    assert_exit(&add(named("taken"), &[]), 0);
    let file = corpus.join("barycentric/added.jsonl");
    let before = std::fs::read_to_string(&file).unwrap();
    let batch = format!(
        "{}\n{}\n{}\n",
        named("first"),
        named("taken"),
        named("third")
    );
    let out = add(batch, &[]);
    assert_refused(&out, &["taken", "nothing was added"]);
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        before,
        "a refused batch wrote"
    );
    let fixed = format!("{}\n{}\n", named("first"), named("third"));
    assert_exit(&add(fixed, &[]), 0);
    assert_eq!(std::fs::read_to_string(&file).unwrap().lines().count(), 3);
    for topic in ["../../x", "/abs", ".hidden", ""] {
        let out = add(named("new"), &["--topic", topic]);
        assert_refused(&out, &["--topic"]);
    }
    assert!(!dir.join("x.jsonl").exists());
}

/// A batch of `n` copies of [`CASE`] named `{prefix}-0` .. `{prefix}-{n-1}`.
pub(crate) fn named_batch(prefix: &str, n: usize) -> String {
    (0..n)
        .map(|i| format!("{},\"name\":\"{prefix}-{i}\"}}\n", &CASE[..CASE.len() - 1]))
        .collect()
}

/// Starts `rayproof corpus add --no-minimise --dir CORPUS FILE` with `extra`.
fn spawn_add(corpus: &Path, file: &Path, extra: &[&str]) -> std::process::Child {
    rayproof()
        .args(["corpus", "add", "--no-minimise", "--dir"])
        .arg(corpus)
        .args(extra)
        .arg(file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The names of every case under `corpus`, with repeats.
pub(crate) fn corpus_case_names(corpus: &Path) -> Vec<String> {
    let mut names = Vec::new();
    for test in std::fs::read_dir(corpus).unwrap() {
        let test = test.unwrap().path();
        if !test.is_dir() {
            continue;
        }
        for file in std::fs::read_dir(&test).unwrap() {
            let file = file.unwrap().path();
            let Some(ext) = file.extension() else {
                continue;
            };
            assert_eq!(
                ext,
                "jsonl",
                "a stray file in the corpus: {}",
                file.display()
            );
            for line in std::fs::read_to_string(&file).unwrap().lines() {
                if line.starts_with('#') {
                    continue;
                }
                let v: serde_json::Value = serde_json::from_str(line).unwrap();
                names.push(v["name"].as_str().unwrap().to_string());
            }
        }
    }
    names.sort();
    names
}

#[test]
fn a_lost_update_is_impossible_under_two_concurrent_corpus_adds_into_one_topic() {
    let dir = temp_dir("corpus-race");
    let (a, b) = (dir.join("a.jsonl"), dir.join("b.jsonl"));
    std::fs::write(&a, named_batch("a", 100)).unwrap();
    std::fs::write(&b, named_batch("b", 100)).unwrap();
    let mut want: Vec<String> = (0..100)
        .flat_map(|i| [format!("a-{i}"), format!("b-{i}")])
        .collect();
    want.sort();
    let padding = format!("#{}\n", "x".repeat(65535)).repeat(64);
    // Every round that went wrong, and how: all are reported at the end.
    let mut wrong = Vec::new();
    for round in 0..40 {
        let corpus = dir.join(format!("corpus-{round}"));
        // A topic file of 4 MB (comments): reading and replacing it takes
        // long enough for the other writer to come in between.
        std::fs::create_dir_all(corpus.join("barycentric")).unwrap();
        std::fs::write(corpus.join("barycentric/added.jsonl"), &padding).unwrap();
        // At once, and with the second a little later (0 to 38 ms, about
        // the time one add takes): the later one then reads the file
        // before the first has replaced it, and replaces it after.
        let pa = spawn_add(&corpus, &a, &[]);
        std::thread::sleep(std::time::Duration::from_millis(round % 20 * 2));
        let pb = spawn_add(&corpus, &b, &[]);
        let outs = [
            pa.wait_with_output().unwrap(),
            pb.wait_with_output().unwrap(),
        ];
        for o in &outs {
            assert!(!text(&o.stderr).contains("panicked"), "{}", text(&o.stderr));
        }
        let said_added: usize = outs
            .iter()
            .map(|o| {
                text(&o.stderr)
                    .lines()
                    .filter(|l| l.starts_with("added "))
                    .count()
            })
            .sum();
        let failed: Vec<String> = outs
            .iter()
            .filter(|o| o.status.code() != Some(0))
            .map(|o| text(&o.stderr))
            .collect();
        let names = corpus_case_names(&corpus);
        if !failed.is_empty() || names != want {
            wrong.push(format!(
                "round {round}: they said they added {said_added}, the corpus holds {} of the \
                 {} cases{}; failures: {failed:?}",
                names.len(),
                want.len(),
                if failed.is_empty() {
                    " (a lost update)"
                } else {
                    ""
                },
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn one_name_given_to_two_concurrent_corpus_adds_into_two_topics_is_admitted_once() {
    let dir = temp_dir("corpus-race-names");
    let batch = dir.join("batch.jsonl");
    std::fs::write(&batch, named_batch("same", 50)).unwrap();
    let mut want: Vec<String> = (0..50).map(|i| format!("same-{i}")).collect();
    want.sort();
    for round in 0..20 {
        let corpus = dir.join(format!("corpus-{round}"));
        let pa = spawn_add(&corpus, &batch, &["--topic", "first"]);
        let pb = spawn_add(&corpus, &batch, &["--topic", "second"]);
        let outs = [
            pa.wait_with_output().unwrap(),
            pb.wait_with_output().unwrap(),
        ];
        let ok = outs.iter().filter(|o| o.status.code() == Some(0)).count();
        assert_eq!(ok, 1, "round {round}: exactly one batch is admitted");
        for o in outs.iter().filter(|o| o.status.code() != Some(0)) {
            assert_refused(o, &["\"same-", "nothing was added"]);
        }
        assert_eq!(corpus_case_names(&corpus), want, "round {round}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

// --- map

#[test]
fn map_refuses_a_picture_or_a_grid_over_its_limits_in_under_a_second() {
    let dir = temp_dir("map-limits");
    let out = dir.join("m.png");
    let o = out.to_str().unwrap();
    for (args, needles) in [
        // Issue 16 row 3: 65536 × 65536 pixels, a 51 GB picture.
        (
            vec!["--test", "slab", "--ulps", "4096", "--scale", "16"],
            vec![
                "--scale 16",
                "65536 pixels a side",
                "4096",
                "--scale 1 or less",
            ],
        ),
        (
            vec!["--test", "slab", "--ulps", "2048", "--scale", "4"],
            vec!["8192 pixels a side", "--scale 2 or less"],
        ),
        (
            vec!["--test", "slab", "--ulps", "64", "--scale", "17"],
            vec!["--scale 17", "1 to 16"],
        ),
        (
            vec!["--test", "slab", "--ulps", "8192", "--scale", "1"],
            vec!["--ulps 8192", "2 to 4096"],
        ),
        // A mesh group: 4096 × 4096 cells of several triangles each.
        (
            vec![
                "--test",
                "barycentric",
                "--around",
                "vertex",
                "--ulps",
                "4096",
                "--scale",
                "1",
            ],
            vec!["--ulps 4096", "decisions", "16777216", "or less"],
        ),
    ] {
        let start = std::time::Instant::now();
        let child = rayproof()
            .arg("map")
            .args(&args)
            .args(["--out", o])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        watchdog(child.id(), 20);
        let result = child.wait_with_output().unwrap();
        let took = start.elapsed();
        assert_refused(&result, &needles);
        assert!(took.as_secs_f64() < 1.0, "{args:?} took {took:?}");
        assert!(!out.exists(), "{args:?} wrote a picture");
    }
    std::fs::remove_dir_all(&dir).ok();
}

// --- exact stages over the whole f64 range (issue 16)

/// Issue 16, row 1: an f64 slab whose ray spans 1e300 to 1e-300, so that
/// its slab ends need integers of about 4000 bits.
const SLAB_1E300: &str = r#"{"query":"slab","arith":"f64","ray":{"origin":[0,1e300,0],"dir":[0,-1e-300,0]},"box":{"min":[-1,0,-1],"max":[1,1,1]}}"#;

/// Issue 16, row 2 (constructed): an f64 ray_polygon triangle hit in its
/// interior at the exact `t = 2^-1129`, below the least f64. The plane is
/// `z = 2^-129`, the ray leaves the origin along `(2^1000, 0, 2^1000)`, so
/// the hit point is `(2^-129, 0, 2^-129)`: inside the triangle
/// `(1, −1), (3, −1), (2, 1)` (times `2^-130`) as seen along `z`, while
/// the origin, where an f64 `t` that underflows to 0 puts it, is outside.
fn tiny_t_polygon(claim: Option<bool>) -> String {
    let s = 2f64.powi(-130);
    let (z, d) = (2.0 * s, 2f64.powi(1000));
    let v = [[s, -s, z], [3.0 * s, -s, z], [2.0 * s, s, z]];
    let polygon: Vec<String> = v
        .iter()
        .map(|p| format!("[{:?},{:?},{:?}]", p[0], p[1], p[2]))
        .collect();
    let claim = claim.map_or(String::new(), |h| format!(",\"claim\":{{\"hit\":{h}}}"));
    format!(
        r#"{{"query":"ray_polygon","arith":"f64","ray":{{"origin":[0,0,0],"dir":[{d:?},0,{d:?}]}},"polygon":[{}],"rule":"crossing"{claim}}}"#,
        polygon.join(",")
    )
}

#[test]
fn check_and_judge_decide_an_f64_slab_spanning_1e300_to_1e_minus_300_instead_of_panicking() {
    let out = run_with_input(&["check", "-"], format!("{SLAB_1E300}\n").as_bytes());
    assert_exit(&out, 0);
    let r = rows(&out);
    assert_eq!(r.len(), 1, "{r:?}");
    let exact = &r[0]["exact"];
    // The y slab is entered at (1e300 − 1)/1e-300 and left at 1e300/1e-300
    // (both beyond the f64 range); x and z are parallel, inside.
    assert_eq!(exact["hit"], true, "{exact}");
    assert_eq!(exact["location"], "face", "{exact}");
    let t = exact["t"].as_str().unwrap();
    let t_exit = exact["t_exit"].as_str().unwrap();
    assert!(t.len() > 600 && t_exit.len() > 600, "{t} {t_exit}");
    assert_ne!(t, t_exit);
    let claim = format!(
        "{},\"claim\":{{\"hit\":true}}}}",
        &SLAB_1E300[..SLAB_1E300.len() - 1]
    );
    let out = run_with_input(&["judge", "-"], format!("{claim}\n").as_bytes());
    assert_exit(&out, 0);
    assert_eq!(rows(&out)[0]["verdict"], "correct");
}

#[test]
fn check_answers_every_row_of_a_5201_line_file_around_the_1e300_slab_on_one_thread_and_many() {
    let dir = temp_dir("slab-1e300-file");
    let file = dir.join("mixed.jsonl");
    let mut text = String::new();
    for i in 0..5201 {
        text.push_str(if i == 2600 { SLAB_1E300 } else { CASE });
        text.push('\n');
    }
    std::fs::write(&file, text).unwrap();
    for threads in ["1", "2"] {
        let child = rayproof()
            .args(["check", "--threads", threads])
            .arg(&file)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        watchdog(child.id(), 120);
        let out = child.wait_with_output().unwrap();
        assert_exit(&out, 0);
        let r = rows(&out);
        assert_eq!(r.len(), 5201, "--threads {threads}");
        assert!(r.iter().all(|row| row.get("error").is_none()));
        assert_eq!(r[2600]["exact"]["hit"], true);
        assert_eq!(r[5200]["line"], 5201);
    }
}

#[test]
fn an_f64_polygon_hit_whose_t_underflows_is_a_hit_for_check_and_judge() {
    let out = run_with_input(
        &["check", "-"],
        format!("{}\n", tiny_t_polygon(None)).as_bytes(),
    );
    assert_exit(&out, 0);
    let exact = &rows(&out)[0]["exact"];
    assert_eq!(exact["hit"], true, "{exact}");
    assert_eq!(exact["location"], "interior", "{exact}");
    assert_eq!(exact["t"], "1/".to_string() + &num_pow2(1129), "{exact}");
    // 2^-1129 is below half the least subnormal: it rounds to 0.
    assert_eq!(exact["t_nearest"], 0.0, "{exact}");
    let input = format!(
        "{}\n{}\n",
        tiny_t_polygon(Some(true)),
        tiny_t_polygon(Some(false))
    );
    let out = run_with_input(&["judge", "-"], input.as_bytes());
    assert_exit(&out, 1);
    let r = rows(&out);
    assert_eq!(r[0]["verdict"], "correct", "{}", r[0]);
    assert_eq!(r[1]["verdict"], "false_miss", "{}", r[1]);
}

/// `2^k` in decimal.
fn num_pow2(k: u32) -> String {
    // Repeated doubling of a little-endian decimal digit vector.
    let mut digits = vec![1u8];
    for _ in 0..k {
        let mut carry = 0;
        for d in &mut digits {
            let x = *d * 2 + carry;
            *d = x % 10;
            carry = x / 10;
        }
        if carry > 0 {
            digits.push(carry);
        }
    }
    digits.iter().rev().map(|d| char::from(b'0' + d)).collect()
}

// --- the renderer's mesh files (issue 16, row 4)

/// `scenes/mesh.txt` with its `TriangleMesh` reading `obj` instead.
pub(crate) fn scene_with_mesh(dir: &Path, obj: &str) -> PathBuf {
    let text = std::fs::read_to_string("scenes/mesh.txt")
        .unwrap()
        .replace("obj_file torus.obj", &format!("obj_file {obj}"));
    let path = dir.join("scene.txt");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn render_refuses_a_mesh_that_is_not_a_regular_file_or_over_its_limit_before_reading_it() {
    let dir = temp_dir("render-mesh-limits");
    let out = dir.join("out.png");
    let render = |scene: &Path, extra: &[&str]| {
        let start = std::time::Instant::now();
        let mut child = rayproof()
            .args(["render", "-input"])
            .arg(scene)
            .args(["-size", "8", "8", "-output"])
            .arg(&out)
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        watchdog(child.id(), 60);
        let status = child.wait().unwrap();
        let mut stderr = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
        (status.code(), stderr, start.elapsed())
    };
    // /dev/zero never ends: it was read until memory ran out.
    let (code, stderr, took) = render(&scene_with_mesh(&dir, "/dev/zero"), &[]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("/dev/zero") && stderr.contains("not a regular file"),
        "{stderr}"
    );
    assert!(took < std::time::Duration::from_secs(5), "{took:?}");
    // The torus is 500 kB or so: over a limit of 1000 bytes, refused, and
    // the message names the file, its size, the limit and the flag.
    let torus = std::fs::canonicalize("scenes/torus.obj").unwrap();
    let scene = scene_with_mesh(&dir, torus.to_str().unwrap());
    let (code, stderr, _) = render(&scene, &["--max-mesh-bytes", "1000"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("torus.obj")
            && stderr.contains("more than the limit of 1000 bytes")
            && stderr.contains("--max-mesh-bytes"),
        "{stderr}"
    );
    assert!(!out.exists());
    // Within the limit it renders.
    let (code, stderr, _) = render(&scene, &[]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(out.exists());
    std::fs::remove_dir_all(&dir).ok();
}

// --- judge's memory (issue 16, row 7)

/// Runs `cmd` to its end; its exit code and its own peak resident memory
/// in KiB (see [`spawn_measured`]).
fn exit_and_peak_kib(cmd: &mut Command) -> (i32, i64) {
    let (status, kib, _) = spawn_measured(cmd.stdout(Stdio::null()).stderr(Stdio::null()));
    assert!(libc::WIFEXITED(status), "judge did not exit: {status}");
    (libc::WEXITSTATUS(status), kib)
}

/// Spawns `cmd` (its standard streams as the caller set them) and waits
/// for it: its wait status, its own peak resident memory in KiB and how
/// long it ran.
///
/// The peak is the child's `VmHWM` (`/proc/PID/status`), read every
/// millisecond while it runs: the high-water mark of its own memory since
/// its `exec`, whatever other tests run at the time. Not `wait4`'s
/// `ru_maxrss`: Linux carries into it, across `exec`, the resident pages
/// of the process that spawned it, here this test process (hundreds of MB
/// while other tests hold their inputs). Only a peak reached in the last
/// millisecond before the child exits could go unseen.
pub(crate) fn spawn_measured(cmd: &mut Command) -> (i32, i64, std::time::Duration) {
    use std::os::unix::process::ExitStatusExt;
    let start = std::time::Instant::now();
    // `spawn` returns once the child has called `exec`: from here on its
    // `/proc` status describes the command, not a copy of this process.
    let mut child = cmd.spawn().unwrap();
    let status_file = format!("/proc/{}/status", child.id());
    let vm_hwm = |text: &str| -> Option<i64> {
        let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
        line.split_whitespace().nth(1)?.parse().ok()
    };
    let mut kib = 0;
    let status = loop {
        if let Some(k) = std::fs::read_to_string(&status_file)
            .ok()
            .as_deref()
            .and_then(vm_hwm)
        {
            kib = kib.max(k);
        }
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    };
    (status.into_raw(), kib, start.elapsed())
}

#[test]
fn judge_keeps_a_fixed_record_per_group_however_many_groups_and_members() {
    use std::io::Write;
    const N: usize = 100_000;
    let dir = temp_dir("judge_memory");
    // N claims of a miss where the exact test hits inside (each group a
    // hole: its triangle kept to be classed, the worst case), without
    // groups, each its own group, and all in one group.
    let line = |k: usize, group: &str| {
        let z = k as f64 / 1024.0;
        format!(
            r#"{{"query":"barycentric",{group}"ray":{{"origin":[0.25,0.25,-1],"dir":[0,0,1]}},"triangle":[[0,0,{z}],[1,0,{z}],[0,1,{z}]],"claim":{{"hit":false}}}}"#
        )
    };
    let write = |name: &str, group: &dyn Fn(usize) -> String| {
        let path = dir.join(name);
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        for k in 0..N {
            writeln!(w, "{}", line(k, &group(k))).unwrap();
        }
        w.flush().unwrap();
        path
    };
    let none = write("none.jsonl", &|_| String::new());
    let own = write("own.jsonl", &|k| format!(r#""group":"g{k}","#));
    let one = write("one.jsonl", &|_| r#""group":"one","#.to_string());
    // The least peak of three runs: how far the reader runs ahead of the
    // two workers varies from run to run (seen: 68 to 191 bytes a group
    // from one binary on one file), and only adds to what is kept.
    let peak = |path: &Path| {
        (0..3)
            .map(|_| {
                let (code, kib) =
                    exit_and_peak_kib(rayproof().arg("judge").arg(path).arg("--no-fail"));
                assert_eq!(code, 0, "judge {}", path.display());
                kib
            })
            .min()
            .expect("three runs")
    };
    let (base, own, one) = (peak(&none), peak(&own), peak(&one));
    // About 70 bytes a group (src/judge/groups.rs); the members kept for
    // the holes go to a temporary file. Before: about 950 bytes a group.
    let per_group = (own - base) * 1024 / N as i64;
    assert!(
        per_group <= 160,
        "{per_group} bytes a group ({own} KiB with {N} groups, {base} KiB without)"
    );
    // One group of N members costs what no group does, give or take 8 MiB.
    assert!(
        one <= base + 8 * 1024,
        "{one} KiB in one group, {base} KiB without"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

// --- judge's groups (issue 16, row 8)

#[test]
fn judge_makes_a_group_member_with_another_ray_an_error_row() {
    let member = |origin: &str, tri: &str| {
        format!(
            r#"{{"query":"barycentric","group":"g","ray":{{"origin":{origin},"dir":[0,0,1]}},"triangle":{tri},"claim":{{"hit":false}}}}"#
        )
    };
    let input = [
        member("[0.5,0.5,-1]", "[[0,0,0],[0.5,0,0],[0.5,1,0]]"),
        member("[0.5,0.5,-1]", "[[0.5,0,0],[1,0,0],[0.5,1,0]]"),
        // An unrelated triangle and ray under the same id.
        member("[7,7,-1]", "[[6,6,0],[8,6,0],[7,8,0]]"),
    ]
    .join("\n");
    let out = run_with_input(&["judge", "-"], format!("{input}\n").as_bytes());
    assert_exit(&out, 1);
    let r = rows(&out);
    assert_eq!(r.len(), 3, "{r:?}");
    assert_eq!(r[0]["verdict"], "false_miss");
    assert_eq!(r[1]["verdict"], "false_miss");
    assert_eq!(r[2]["line"], 3);
    assert!(
        r[2]["error"].as_str().unwrap().contains("share the ray"),
        "{}",
        r[2]
    );
    // The group is the two members that share the ray: one crack.
    let stderr = text(&out.stderr);
    assert!(stderr.contains("(1 error rows)"), "{stderr}");
    assert!(stderr.contains("holes 1 (1 cracks"), "{stderr}");
}
