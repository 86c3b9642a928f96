//! `rayproof judge`: one verdict row per claim, in input order, streamed;
//! then the summary.

use super::{output_failure, row_bytes, stdout, write_bytes};
use anyhow::{Context, Result, bail};
use rayproof::case::ReadContext;
use rayproof::files::write_atomic;
use rayproof::harness::shard::case_index;
use rayproof::judge::{Judged, Options, Summary, judge_line_in};
use rayproof::stream::{Records, catch_panic, internal_error, ordered_map, sources};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What `judge --shard (k, n)` does with record `rec`.
#[derive(PartialEq)]
enum Take {
    /// Judge it.
    Judge,
    /// Another shard's: skip it.
    Skip,
    /// A line that names no shard: its error row, in the shard of its
    /// line number (so exactly one of the shards reports it).
    NoIndex,
}

/// Which shard `rec` is of: its case index's, else its line number's; an
/// error about a whole source (line 0) is every shard's.
fn take(rec: &rayproof::stream::Record, (k, n): (u64, u64)) -> Take {
    if rec.line == 0 {
        return Take::Judge;
    }
    let index = rec.text.as_deref().ok().and_then(case_index);
    match index {
        _ if index.unwrap_or(rec.line as u64) % n != k => Take::Skip,
        None if rec.text.is_ok() => Take::NoIndex,
        _ => Take::Judge,
    }
}

/// What `judge` is asked besides its files.
pub struct Flags<'a> {
    /// How claims are judged.
    pub opts: Options,
    /// `--tmin T`, as given.
    pub tmin: Option<&'a str>,
    /// `--mesh-dir DIR`.
    pub mesh_dir: Option<&'a Path>,
    /// `--report DIR`.
    pub report: Option<&'a Path>,
    /// `--no-fail`.
    pub no_fail: bool,
    /// `--shard K/N`.
    pub shard: Option<(u64, u64)>,
}

/// Judges every claim of `paths` (of `shard` only, when given). Exit
/// status 1 when a line was in error or a verdict was not `correct` (0
/// with `no_fail`).
pub(crate) fn run(
    paths: &[PathBuf],
    flags: &Flags,
    threads: usize,
    read: &super::ConventionArgs,
) -> Result<ExitCode> {
    let Flags {
        opts,
        tmin,
        mesh_dir,
        report,
        no_fail,
        shard,
    } = *flags;
    let (max_mesh_bytes, mut defaults) = (read.max_mesh_bytes, read.defaults());
    if let Some(t) = tmin {
        defaults.tmin_floor = Some(
            rayproof::case::TminFloor::parse("--tmin", t)
                .map_err(|e| anyhow::anyhow!("{e}"))
                .context("judge --tmin")?,
        );
    }
    if let Some(dir) = mesh_dir
        && !dir.is_dir()
    {
        bail!("judge --mesh-dir {}: not a folder", dir.display());
    }
    if let Some(dir) = report {
        super::ensure_dir(dir)?;
    }
    let srcs = sources(paths);
    let many = srcs.len() > 1;
    let records = Records::new(srcs);
    let out = std::cell::RefCell::new(stdout());
    let mut summary = Summary::new(opts.t_ulps);
    summary.shard = shard;
    let result = ordered_map(
        records,
        |r: &Records| r.has_buffered(),
        threads,
        256,
        |rec| {
            let taken = shard.map_or(Take::Judge, |s| take(&rec, s));
            if taken == Take::Skip {
                return None;
            }
            // A bug that panics on one line costs that line's row only.
            let mut j = match &rec.text {
                Err(e) => Judged::error(rec.line, e.clone()),
                Ok(_) if taken == Take::NoIndex => Judged::error(
                    rec.line,
                    "judge --shard: this line's `name` is not TEST/CLASS/INDEX[/MEMBER] as \
                     `rayproof cases` writes it, so it names no shard (reported by the shard \
                     of its line number)"
                        .into(),
                ),
                Ok(text) => catch_panic(|| {
                    let mut context = ReadContext::of_source(&rec.file, max_mesh_bytes, defaults);
                    if let Some(dir) = mesh_dir {
                        context.base = dir;
                    }
                    judge_line_in(rec.line, text, &opts, &context)
                })
                .unwrap_or_else(|msg| Judged::error(rec.line, internal_error(&msg))),
            };
            if many || rec.line == 0 {
                j.row.file = Some(rec.file.to_string());
            }
            // The row is serialized (and dropped) on the worker; its line
            // and file stay, for the error row a group's check may make.
            let (line, file) = (j.row.line, j.row.file.clone());
            let row = row_bytes(&std::mem::take(&mut j.row));
            (j.row.line, j.row.file) = (line, file);
            Some((row, j))
        },
        |judged: Option<(Vec<u8>, Judged)>| {
            let Some((row, j)) = judged else {
                summary.other_shards += 1;
                return Ok(());
            };
            match summary.add(&j) {
                Ok(()) => write_bytes(&mut *out.borrow_mut(), &row),
                Err(why) => {
                    let mut e = Judged::error(j.row.line.unwrap_or(0), why);
                    e.row.file = j.row.file.clone();
                    write_bytes(&mut *out.borrow_mut(), &row_bytes(&e.row))
                }
            }
        },
        || super::exit_if_gone(std::io::Write::flush(&mut *out.borrow_mut())),
    );
    if let Err(e) = result {
        return output_failure(e, "standard output");
    }
    // The first 50 holes for report.md; report.json gets every one,
    // written one at a time.
    let r = summary.report_with(50);
    if r.claims == 0 && r.errors == 0 && summary.other_shards > 0 {
        // A shard may hold no claim of a small input: an empty shard
        // report, which a sum of the shards needs as much as any.
        note!(
            "judge --shard: none of the input's {} claim lines is of this shard",
            summary.other_shards
        );
    } else if r.claims == 0 && r.errors == 0 {
        bail!("the input holds no claim line (a case with a `claim`): nothing was judged");
    }
    if let Some(e) = &r.error {
        bail!("{e}");
    }
    // The summary is the verdict of the run: an error writing it (a full
    // standard error) fails the run rather than lose it with exit 0.
    if let Err(e) = writeln!(std::io::stderr(), "{}", r.text()) {
        return output_failure(e, "standard error (the summary)");
    }
    if let Some(dir) = report {
        // Each replaced whole (written beside, flushed, renamed).
        let path = dir.join("report.json");
        write_atomic(&path, |mut w| summary.write_report_json(&r, &mut w))
            .with_context(|| format!("writing {}", path.display()))?;
        let mut md = r.markdown();
        md.push_str(&pictures(&summary, dir)?);
        write_atomic(&dir.join("report.md"), |w| w.write_all(md.as_bytes()))
            .with_context(|| format!("writing {}/report.md", dir.display()))?;
        note!("wrote {0}/report.json and {0}/report.md", dir.display());
    }
    Ok(if summary.failed() && !no_fail {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// The side of a failure picture, in pixels.
#[cfg(feature = "rug")]
const PICTURE_SIZE: u32 = 512;

/// Without `rug` the renderer is not built: the report says so instead
/// of drawing.
#[cfg(not(feature = "rug"))]
fn pictures(summary: &Summary, _dir: &Path) -> Result<String> {
    Ok(if summary.marks.is_empty() {
        String::new()
    } else {
        "\n## Where the claims fail\n\nNot drawn: this rayproof was built without the `rug` feature, which the renderer needs (`cargo build --release` builds it with).\n".to_string()
    })
}

#[cfg(feature = "rug")]
/// Draws, for each mesh the claims name by path, where they fail
/// ([`rayproof::render::judged`]) as DIR/NAME-failures.png, and returns
/// the report's section on them (empty when no claim on a mesh failed).
fn pictures(summary: &Summary, dir: &Path) -> Result<String> {
    use rayproof::judge::Verdict;
    use rayproof::query::PrimIs;
    use rayproof::query::triangle::HoleKind;
    use rayproof::render::judged::{Kind, picture};
    use std::fmt::Write;
    if summary.marks.is_empty() {
        return Ok(String::new());
    }
    let mut s = String::from(
        "\n## Where the claims fail\n\nEach mesh rendered by rayproof's exact engine; a dot at each wrong claim's exact closest hit (a false hit: at its claimed point), hollow where the surface hides it.\n",
    );
    let mut used = std::collections::HashSet::new();
    for (path, marks) in &summary.marks {
        let stem = Path::new(path)
            .file_stem()
            .map_or("mesh".into(), |s| s.to_string_lossy().into_owned());
        let mut name = format!("{stem}-failures.png");
        let mut k = 1;
        while !used.insert(name.clone()) {
            k += 1;
            name = format!("{stem}-{k}-failures.png");
        }
        let dots: Vec<([f64; 3], Kind)> = marks
            .points
            .iter()
            .map(|&(p, v, hole, prim_is)| {
                let kind = match (v, hole, prim_is) {
                    (Verdict::FalseHit, _, _) => Kind::FalseHit,
                    (Verdict::FalseMiss, Some(HoleKind::Crack), _) => Kind::Crack,
                    (Verdict::FalseMiss, _, _) => Kind::Graze,
                    (_, _, Some(PrimIs::Missed)) => Kind::Missed,
                    _ => Kind::Farther,
                };
                (p, kind)
            })
            .collect();
        let image = picture(&marks.scene, &dots, PICTURE_SIZE);
        let file = dir.join(&name);
        image
            .write(&file)
            .with_context(|| format!("writing {}", file.display()))?;
        let mut counts = std::collections::BTreeMap::new();
        for (_, kind) in &dots {
            *counts.entry(*kind).or_insert(0u64) += 1;
        }
        let _ = writeln!(
            s,
            "\n### `{path}`\n\n![where the claims on {path} fail]({name})\n"
        );
        for (kind, n) in counts {
            let [r, g, b] = kind.rgb().map(|c| (c * 255.0).round() as u8);
            let _ = writeln!(s, "- #{r:02x}{g:02x}{b:02x} {}: {n}", kind.name());
        }
        note!("wrote {}", file.display());
    }
    if summary.marks_dropped > 0 {
        let _ = writeln!(
            s,
            "\n{} more wrong claims are not drawn (the pictures keep the first {}).",
            summary.marks_dropped,
            rayproof::judge::MAX_MARKS
        );
    }
    Ok(s)
}
