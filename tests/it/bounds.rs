//! Nothing read without a bound, nothing written half (issue 29): each
//! failure of the third hostile trial made again from its description,
//! and what the command must do instead — a clear error or the right
//! answer, in bounded time and memory. Every run here is under `ulimit -v
//! 1000000` (the issue's acceptance): none may be killed or abort.

use crate::robustness::{
    CASE, assert_exit, claim, corpus_case_names, named_batch, rayproof, rows, scene_with_mesh,
    shard, small_campaign, spawn_measured, tampered, temp_dir, text,
};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// The issue's "answers within 2 s", for the build under test: 2 s for an
/// optimised build; an unoptimised one (`cargo test`'s, this crate at
/// opt-level 0, sharing 2 cores with the rest of the suite) parses 10^6
/// keys in about 3.5 s, so it gets 20 s. Either is far below what the
/// quadratic check took (21 s for 116k keys, about 26 minutes for 10^6).
const SECS: u64 = if cfg!(debug_assertions) { 20 } else { 2 };

/// What a bounded run gave.
struct Run {
    /// The exit code (`None`: ended by a signal).
    code: Option<i32>,
    /// Its own peak resident memory, KiB.
    kib: i64,
    took: Duration,
    stdout: String,
    stderr: String,
}

/// `cmd` run through `sh -c 'ulimit -v 1000000 && exec CMD'`: the issue's
/// acceptance, as a shell user runs it (the same process, its address
/// space limited to 1,000,000 KiB).
fn limit_memory(cmd: &Command) -> Command {
    let mut sh = Command::new("sh");
    sh.arg("-c")
        .arg("ulimit -v 1000000 && exec \"$@\"")
        .arg("sh")
        .arg(cmd.get_program())
        .args(cmd.get_args());
    if let Some(d) = cmd.get_current_dir() {
        sh.current_dir(d);
    }
    for (k, v) in cmd.get_envs() {
        match v {
            Some(v) => sh.env(k, v),
            None => sh.env_remove(k),
        };
    }
    sh
}

/// Limits the size of any file `cmd` writes to `bytes` (`ulimit -f`),
/// with SIGXFSZ ignored so that a write past it fails as on a full disk.
fn limit_file_size(cmd: &mut Command, bytes: u64) -> &mut Command {
    // SAFETY: setrlimit and signal are async-signal-safe.
    unsafe {
        cmd.pre_exec(move || {
            let lim = libc::rlimit {
                rlim_cur: bytes,
                rlim_max: bytes,
            };
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            if libc::setrlimit(libc::RLIMIT_FSIZE, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        })
    }
}

/// Runs `cmd` under [`limit_memory`], its output to files in `dir`: what
/// it gave, and how long it took and how much memory.
fn bounded(dir: &Path, cmd: &mut Command) -> Run {
    let (out, err) = (dir.join("run.stdout"), dir.join("run.stderr"));
    let (status, kib, took) = spawn_measured(
        limit_memory(cmd)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(&out).unwrap())
            .stderr(std::fs::File::create(&err).unwrap()),
    );
    Run {
        code: libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status)),
        kib,
        took,
        stdout: text(&std::fs::read(&out).unwrap()),
        stderr: text(&std::fs::read(&err).unwrap()),
    }
}

impl Run {
    /// It ended by itself with `code`, printing no panic.
    fn exited(&self, code: i32) -> &Self {
        assert_eq!(self.code, Some(code), "stderr: {}", self.stderr);
        assert!(!self.stderr.contains("panicked"), "{}", self.stderr);
        self
    }

    /// Within `secs` seconds and `mib` MiB.
    fn within(&self, secs: u64, mib: i64) -> &Self {
        assert!(
            self.took < Duration::from_secs(secs),
            "took {:?}: {}",
            self.took,
            self.stderr
        );
        assert!(self.kib < mib * 1024, "peak {} KiB", self.kib);
        self
    }

    fn rows(&self) -> Vec<serde_json::Value> {
        self.stdout
            .lines()
            .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
            .collect()
    }
}

/// A JSON object of `n` distinct keys (base-36 numerals, the shortest
/// names: 116k of them fit in a line under 1 MiB, as in the trial).
fn object_of(n: usize) -> String {
    let name = |mut k: usize| {
        let mut digits = Vec::new();
        loop {
            digits.push(b"0123456789abcdefghijklmnopqrstuvwxyz"[k % 36]);
            k /= 36;
            if k == 0 {
                break;
            }
        }
        digits.reverse();
        String::from_utf8(digits).unwrap()
    };
    let mut s = String::with_capacity(n * 12);
    s.push('{');
    for k in 0..n {
        s.push_str(&format!("\"{}\":0,", name(k)));
    }
    s.pop();
    s.push('}');
    s
}

#[test]
fn the_duplicate_key_check_is_linear_a_10_6_key_object_and_a_1_mib_line_of_116k_keys_answer_in_2_s()
{
    let dir = temp_dir("bounds-keys");
    // The parser itself: 10^6 keys, then the same with the last key twice.
    let million = object_of(1_000_000);
    let start = std::time::Instant::now();
    assert!(rayproof::json::parse(&million).is_ok());
    let twice = format!("{},\"0\":1}}", &million[..million.len() - 1]);
    assert!(matches!(
        rayproof::json::parse(&twice),
        Err(rayproof::json::JsonError::DuplicateKey(k)) if k == "0"
    ));
    let took = start.elapsed();
    assert!(took < Duration::from_secs(SECS), "10^6 keys took {took:?}");
    // Through `check`: a line just under 1 MiB of 116k keys (21 s before)
    // is one error row naming a field the format does not have.
    let keys = object_of(116_000);
    let line = format!("{},{}", &CASE[..CASE.len() - 1], &keys[1..]);
    assert!(line.len() < 1 << 20, "{}", line.len());
    std::fs::write(dir.join("keys.jsonl"), format!("{line}\n")).unwrap();
    let run = bounded(&dir, rayproof().arg("check").arg(dir.join("keys.jsonl")));
    run.exited(1).within(SECS, 200);
    let rows = run.rows();
    assert_eq!(rows.len(), 1);
    assert!(rows[0]["error"].is_string(), "{:?}", rows[0]);
    // A `.json` object of 10^6 keys (120 s with no row before): one row.
    std::fs::write(dir.join("million.json"), &million).unwrap();
    let run = bounded(&dir, rayproof().arg("check").arg(dir.join("million.json")));
    run.exited(1).within(SECS, 200);
    assert_eq!(run.rows().len(), 1, "{}", run.stdout);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn campaign_merge_render_and_meshes_read_devices_proc_files_and_sparse_files_only_to_a_limit() {
    let dir = temp_dir("bounds-devices");
    // campaign merge REPORT /dev/zero grew to 23.8 GB.
    let report = shard(&dir, "s", &[]);
    let run = bounded(
        &dir,
        rayproof()
            .args(["campaign", "merge", "--out"])
            .arg(dir.join("merged"))
            .arg(&report)
            .arg("/dev/zero"),
    );
    run.exited(2).within(30, 400);
    assert!(
        run.stderr.contains("/dev/zero") && run.stderr.contains("more than the limit of"),
        "{}",
        run.stderr
    );
    // render -input /dev/zero reached 3.7 GB.
    let run = bounded(
        &dir,
        rayproof()
            .args([
                "render",
                "-input",
                "/dev/zero",
                "-size",
                "2",
                "2",
                "-output",
            ])
            .arg(dir.join("out.png")),
    );
    run.exited(2).within(30, 400);
    assert!(
        run.stderr.contains("/dev/zero") && run.stderr.contains("more than the limit of"),
        "{}",
        run.stderr
    );
    // A mesh that states 0 bytes and gives many (683 MB were read).
    let render = |scene: &Path, extra: &[&str]| {
        bounded(
            &dir,
            rayproof()
                .args(["render", "-input"])
                .arg(scene)
                .args(["-size", "2", "2", "-output"])
                .arg(dir.join("out.png"))
                .args(extra),
        )
    };
    let run = render(&scene_with_mesh(&dir, "/proc/self/pagemap"), &[]);
    run.exited(2).within(10, 100);
    assert!(run.stderr.contains("/proc/self/pagemap"), "{}", run.stderr);
    // A sparse 100 GB file under a raised limit was allocated whole up
    // front: SIGABRT, every row lost.
    let sparse = dir.join("sparse.obj");
    std::fs::File::create(&sparse)
        .unwrap()
        .set_len(100 << 30)
        .unwrap();
    let run = render(
        &scene_with_mesh(&dir, sparse.to_str().unwrap()),
        &["--max-mesh-bytes", "200000000000"],
    );
    run.exited(2).within(10, 100);
    assert!(
        run.stderr
            .contains("sparse.obj: line 1: the line is longer than the limit"),
        "{}",
        run.stderr
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_40_mb_fan_line_is_an_error_row_in_2_s_and_a_big_json_array_streams_in_flat_memory() {
    let dir = temp_dir("bounds-fan");
    let case = r#"{"query": "closest_hit", "mesh": "fan.obj", "ray": {"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}}"#;
    std::fs::write(dir.join("fan.jsonl"), format!("{case}\n")).unwrap();
    // A fan of 10 MB took 1.23 GB; 40 MB, 2.7 GB and 38 s.
    for mb in [10, 40] {
        let fan = format!(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf{}\n",
            " 1 2 3".repeat(mb * 1_000_000 / 6)
        );
        std::fs::write(dir.join("fan.obj"), fan).unwrap();
        let run = bounded(&dir, rayproof().arg("check").arg(dir.join("fan.jsonl")));
        run.exited(1).within(SECS, 150);
        let rows = run.rows();
        let why = rows[0]["error"].as_str().unwrap_or_default();
        assert!(
            why.contains("fan.obj: line 4: the line is longer than the limit of 1048576 bytes"),
            "{rows:?}"
        );
    }
    // A 34 MB `.json` array (121 MB peaked at 5.2 GB): streamed an item at
    // a time, each answered, in the memory of a few items.
    let n = 30_000;
    let item = format!(
        "{},\"note\":\"{}\"}}",
        &CASE[..CASE.len() - 1],
        "x".repeat(1000)
    );
    let mut array = String::from("[\n");
    for k in 0..n {
        array.push_str(&item);
        array.push_str(if k + 1 < n { ",\n" } else { "\n]\n" });
    }
    std::fs::write(dir.join("big.json"), &array).unwrap();
    let run = bounded(&dir, rayproof().arg("check").arg(dir.join("big.json")));
    run.exited(0).within(120, 80);
    let rows = run.rows();
    assert_eq!(rows.len(), n);
    assert_eq!(rows[n - 1]["line"], n, "{:?}", rows[n - 1]);
    assert!(rows.iter().all(|r| r["exact"]["hit"] == true));
    std::fs::remove_dir_all(&dir).ok();
}

/// The names of the files in `dir` (not recursing).
fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_report_writer_stopped_mid_write_leaves_the_old_report_whole() {
    let dir = temp_dir("bounds-reports");
    // judge --report, then the same stopped by `ulimit -f` (a full disk).
    std::fs::write(dir.join("claims.jsonl"), format!("{}\n", claim(true))).unwrap();
    let judge = |limit: Option<u64>| {
        let mut cmd = rayproof();
        cmd.arg("judge")
            .arg(dir.join("claims.jsonl"))
            .arg("--report")
            .arg(dir.join("judged"));
        if let Some(b) = limit {
            limit_file_size(&mut cmd, b);
        }
        cmd.output().unwrap()
    };
    assert_exit(&judge(None), 0);
    let good = std::fs::read(dir.join("judged/report.json")).unwrap();
    let out = judge(Some(64));
    assert_exit(&out, 2);
    assert!(
        text(&out.stderr).contains("report.json"),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(std::fs::read(dir.join("judged/report.json")).unwrap(), good);
    assert_eq!(files_in(&dir.join("judged")), ["report.json", "report.md"]);
    // campaign (and so campaign merge, which writes through the same
    // code): the old report stays whole.
    let report = shard(&dir, "c", &[]);
    let good = std::fs::read(&report).unwrap();
    let mut cmd = small_campaign(&dir.join("c"));
    let out = limit_file_size(&mut cmd, 1024).output().unwrap();
    assert_exit(&out, 2);
    assert_eq!(std::fs::read(&report).unwrap(), good);
    assert!(
        files_in(&dir.join("c"))
            .iter()
            .all(|n| !n.ends_with(".tmp")),
        "{:?}",
        files_in(&dir.join("c"))
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A slab case named `name`.
fn slab_named(name: &str) -> String {
    format!(
        r#"{{"query": "slab", "ray": {{"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}}, "box": {{"min": [0, 0, 0], "max": [1, 1, 1]}}, "name": "{name}"}}"#
    )
}

/// A batch of two cases into two files: a barycentric and a slab case.
fn two_file_batch(prefix: &str) -> String {
    let bary = named_batch(&format!("{prefix}-b"), 1);
    format!("{bary}{}\n", slab_named(&format!("{prefix}-s-0")))
}

fn corpus_add(corpus: &Path, batch: &Path) -> Command {
    let mut cmd = rayproof();
    cmd.args(["corpus", "add", "--no-minimise", "--dir"])
        .arg(corpus)
        .arg(batch)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

#[test]
fn a_corpus_batch_over_two_files_lands_whole_or_not_at_all_and_a_retry_succeeds() {
    let dir = temp_dir("bounds-corpus");
    let corpus = dir.join("corpus");
    // The slab file is there already, and large: its new copy passes a
    // file-size limit that the new barycentric file does not.
    std::fs::create_dir_all(corpus.join("slab")).unwrap();
    let old = format!("# {}\n{}\n", "x".repeat(20_000), slab_named("old"));
    std::fs::write(corpus.join("slab/added.jsonl"), &old).unwrap();
    let batch = dir.join("batch.jsonl");
    std::fs::write(&batch, two_file_batch("full")).unwrap();
    // A full disk: one of two cases landed, and the retry was refused.
    let out = limit_file_size(&mut corpus_add(&corpus, &batch), 8192)
        .output()
        .unwrap();
    assert_exit(&out, 2);
    assert!(
        text(&out.stderr).contains("nothing was added"),
        "{}",
        text(&out.stderr)
    );
    assert!(!corpus.join("barycentric/added.jsonl").exists());
    assert_eq!(
        std::fs::read_to_string(corpus.join("slab/added.jsonl")).unwrap(),
        old
    );
    assert_eq!(corpus_case_names(&corpus), ["old"]);
    let out = corpus_add(&corpus, &batch).output().unwrap();
    assert_exit(&out, 0);
    assert_eq!(corpus_case_names(&corpus), ["full-b-0", "full-s-0", "old"]);
    // SIGKILL at any moment of a batch: after the next add, each batch is
    // in the corpus whole or not at all (4 of 60 were partial before).
    let mut started = Vec::new();
    for k in 0..24u64 {
        let file = dir.join(format!("kill-{k}.jsonl"));
        std::fs::write(&file, two_file_batch(&format!("k{k}"))).unwrap();
        let mut child = corpus_add(&corpus, &file).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(3 * k));
        let _ = child.kill();
        let _ = child.wait();
        started.push(k);
    }
    std::fs::write(&batch, two_file_batch("after")).unwrap();
    assert_exit(&corpus_add(&corpus, &batch).output().unwrap(), 0);
    let names = corpus_case_names(&corpus);
    for k in started {
        let (b, s) = (format!("k{k}-b-0"), format!("k{k}-s-0"));
        assert_eq!(
            names.contains(&b),
            names.contains(&s),
            "batch {k} landed in part: {names:?}"
        );
    }
    assert!(names.contains(&"after-b-0".to_string()));
    assert!(!corpus.join(".rayproof-corpus.journal").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// An OBJ read by a second, independent reader: its vertices (after a
/// byte-order mark) and its triangles (faces of three indices from 1).
fn second_reading(bytes: &[u8]) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let text = std::str::from_utf8(bytes).unwrap();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push([1, 2, 3].map(|k| w[k].parse::<f32>().unwrap())),
            Some(&"f") => f.push([1, 2, 3].map(|k| w[k].parse::<u32>().unwrap() - 1)),
            _ => {}
        }
    }
    (v, f)
}

#[test]
fn an_obj_with_a_byte_order_mark_reads_as_its_bytes_say_and_as_a_second_reader_reads_it() {
    let dir = temp_dir("bounds-bom");
    // The mark hid the first vertex: a hit at t = 1 became a miss.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n";
    let marked = format!("\u{feff}{obj}");
    std::fs::write(dir.join("bom.obj"), &marked).unwrap();
    std::fs::write(dir.join("plain.obj"), obj).unwrap();
    let (mesh, _) = rayproof::mesh::read_obj_file::<f32>(&dir.join("bom.obj"), 1 << 20).unwrap();
    let (plain, _) = rayproof::mesh::read_obj_file::<f32>(&dir.join("plain.obj"), 1 << 20).unwrap();
    assert_eq!(mesh, plain);
    let (v, f) = second_reading(marked.as_bytes());
    let read: Vec<[f32; 3]> = mesh.vertices().iter().map(|p| p.to_array()).collect();
    assert_eq!(read, v);
    assert_eq!(mesh.triangles(), f);
    for name in ["bom.obj", "plain.obj"] {
        let case = format!(
            r#"{{"query": "closest_hit", "mesh": "{name}", "ray": {{"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}}}}"#
        );
        std::fs::write(dir.join("case.jsonl"), format!("{case}\n")).unwrap();
        let run = bounded(&dir, rayproof().arg("check").arg(dir.join("case.jsonl")));
        run.exited(0);
        let rows = run.rows();
        assert_eq!(rows[0]["exact"]["hit"], true, "{name}: {rows:?}");
        assert_eq!(rows[0]["exact"]["t"], "1/1", "{name}: {rows:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `v` with every number under it written in other text of the same
/// value (`1` as `1.0`, `0.5` as `0.50`, `1e-5` as `1.0e-5`), as another
/// JSON writer may write it. Returns how many were rewritten.
fn renumbered(v: &mut serde_json::Value) -> usize {
    use serde_json::Value;
    match v {
        Value::Number(n) => {
            let t = n.to_string();
            let (mantissa, exp) = match t.find(['e', 'E']) {
                Some(i) => (&t[..i], &t[i..]),
                None => (t.as_str(), ""),
            };
            let mantissa = if mantissa.contains('.') {
                format!("{mantissa}0")
            } else {
                format!("{mantissa}.0")
            };
            *v = serde_json::from_str(&format!("{mantissa}{exp}")).unwrap();
            1
        }
        Value::Array(items) => items.iter_mut().map(renumbered).sum(),
        Value::Object(m) => m.values_mut().map(renumbered).sum(),
        _ => 0,
    }
}

#[test]
fn campaign_merge_compares_values_not_text_and_a_certified_count_against_what_agrees() {
    let dir = temp_dir("bounds-merge");
    let a = shard(&dir, "a", &["--shard", "0/2"]);
    let b = shard(&dir, "b", &["--shard", "1/2"]);
    // Re-saved by another writer: the same values in other number text.
    let mut rewritten = 0;
    let resaved = tampered(&b, "resaved.json", |v| {
        for cell in v["cells"].as_object_mut().unwrap().values_mut() {
            for s in cell["samples"].as_array_mut().unwrap() {
                rewritten += renumbered(&mut s["case"]);
            }
        }
    });
    assert!(rewritten > 0, "no sample case to re-save");
    let merged = |reports: &[&Path]| {
        rayproof()
            .args(["campaign", "merge", "--out"])
            .arg(dir.join("merged"))
            .args(reports)
            .output()
            .unwrap()
    };
    assert_exit(&merged(&[&a, &resaved]), 0);
    // More certified answers than agree with exact (and no failure): a
    // certified answer is the exact one.
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&a).unwrap()).unwrap();
    assert_eq!(v["failures_total"], 0);
    let key = v["cells"]
        .as_object()
        .unwrap()
        .iter()
        .find(|(_, c)| c["agree"].as_u64() < c["cases"].as_u64())
        .map(|(k, _)| k.clone())
        .expect("a cell with a disagreement");
    let forged = tampered(&a, "forged.json", |v| {
        v["cells"][&key]["certified"] = v["cells"][&key]["cases"].clone();
    });
    let out = merged(&[&forged, &b]);
    assert_exit(&out, 2);
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("forged.json") && stderr.contains(&format!("cells[{key:?}].certified")),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_mesh_cache_keys_a_path_by_its_bytes_and_an_error_names_the_file_as_the_case_does() {
    let dir = temp_dir("bounds-cache");
    std::fs::copy("docs/examples/quad.obj", dir.join("quad.obj")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.obj")).unwrap();
    let line = |mesh: &str| {
        format!(
            r#"{{"query": "closest_hit", "mesh": "{mesh}", "ray": {{"origin": [0.25, 0.5, -1], "dir": [0, 0, 1]}}}}"#
        )
    };
    let run = |meshes: &[&str]| {
        let lines: String = meshes.iter().map(|m| line(m) + "\n").collect();
        std::fs::write(dir.join("cases.jsonl"), lines).unwrap();
        bounded(&dir, rayproof().arg("check").arg(dir.join("cases.jsonl"))).rows()
    };
    // `quad.obj/` alone is an error (not a folder); so it is after a line
    // that named `quad.obj` (it was a hit then).
    let alone = run(&["quad.obj/"]);
    assert!(alone[0]["error"].is_string(), "{alone:?}");
    let after = run(&["quad.obj", "quad.obj/"]);
    assert_eq!(after[0]["exact"]["hit"], true, "{after:?}");
    assert!(after[1]["error"].is_string(), "{after:?}");
    // One file by two names: each error names it as its own case does.
    let rows = run(&["zero.obj", "/dev/zero"]);
    let why = |k: usize| rows[k]["error"].as_str().unwrap().to_string();
    assert!(why(0).contains("zero.obj: not a regular file"), "{rows:?}");
    assert!(why(1).contains("/dev/zero: not a regular file"), "{rows:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn judge_fails_when_its_summary_cannot_be_written_to_a_full_standard_error() {
    let dir = temp_dir("bounds-full");
    std::fs::write(dir.join("claims.jsonl"), format!("{}\n", claim(true))).unwrap();
    let ok = rayproof()
        .arg("judge")
        .arg(dir.join("claims.jsonl"))
        .output()
        .unwrap();
    assert_exit(&ok, 0);
    let status = rayproof()
        .arg("judge")
        .arg(dir.join("claims.jsonl"))
        .stdout(Stdio::null())
        .stderr(
            std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap(),
        )
        .status()
        .unwrap();
    assert_eq!(
        status.code(),
        Some(2),
        "the summary was lost with {status:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_group_member_writing_minus_zero_for_zero_is_on_the_same_ray() {
    let member = |dir: &str, tri: &str| {
        format!(
            r#"{{"query": "barycentric", "group": "g", "ray": {{"origin": [0.25, 0.25, -1], "dir": {dir}}}, "triangle": {tri}, "claim": {{"hit": true}}}}"#
        )
    };
    let input = format!(
        "{}\n{}\n",
        member("[0, 0, 1]", "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]"),
        member("[-0.0, 0, 1]", "[[0, 0, 0], [1, 0, 0], [0, 1, 0.5]]")
    );
    let dir = temp_dir("bounds-zero");
    std::fs::write(dir.join("group.jsonl"), input).unwrap();
    let out = rayproof()
        .arg("judge")
        .arg(dir.join("group.jsonl"))
        .output()
        .unwrap();
    let rows = rows(&out);
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|r| r.get("error").is_none()), "{rows:?}");
    std::fs::remove_dir_all(&dir).ok();
}
