//! `rayproof corpus add`: the whole batch checked, then written whole or
//! not at all (every file staged beside its target, then a journal, then
//! the renames: see [`write_batch`]), under a lock on the corpus:
//! concurrent adds are serialised, so none loses another's cases and a
//! name is admitted once across every topic.

use anyhow::{Context, Result, bail};
use rayproof::case::{self, Case};
use rayproof::stream::{Records, sources};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// A topic names one file inside a test's folder: no separator, no `..`,
/// nothing hidden.
fn check_topic(topic: &str) -> Result<()> {
    let ok = !topic.is_empty()
        && !topic.starts_with('.')
        && topic
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if !ok {
        bail!(
            "--topic {topic:?} must be a plain file name (letters, digits, _, - and ., not \
             starting with .): it names DIR/TEST/TOPIC.jsonl inside the corpus"
        );
    }
    Ok(())
}

/// Every case of `paths`, or the first line that is not one.
fn read_cases(paths: &[PathBuf]) -> Result<Vec<Case>> {
    let mut cases = Vec::new();
    for rec in Records::new(sources(paths)) {
        let text = match rec.text {
            Ok(t) => t,
            Err(e) if rec.line == 0 => bail!("{e}"),
            Err(e) => bail!("{}:{}: {e}", rec.file, rec.line),
        };
        if rayproof::stream::is_blank_or_comment(&text) {
            continue;
        }
        let c = case::parse_line(&text).with_context(|| format!("{}:{}", rec.file, rec.line))?;
        cases.push(c);
    }
    Ok(cases)
}

/// The names already in the corpus.
fn corpus_names(dir: &Path) -> Result<BTreeSet<String>> {
    let mut names = BTreeSet::new();
    if !dir.exists() {
        return Ok(names);
    }
    for rec in Records::new(sources(&[dir.to_path_buf()])) {
        let text = match rec.text {
            Ok(t) => t,
            Err(e) => bail!(
                "the corpus cannot be read ({}: {e}); fix it first",
                rec.file
            ),
        };
        if let Ok(c) = case::parse_any(&text)
            && let Some(Value::String(n)) = c.extra().get("name")
        {
            names.insert(n.clone());
        }
    }
    Ok(names)
}

/// The lock file inside the corpus folder: every `corpus add` holds an
/// exclusive lock on it (`flock`) from reading the corpus's names to the
/// last file replaced.
const LOCK_FILE: &str = ".rayproof-corpus.lock";

/// Takes the corpus's lock, waiting for any other writer to finish; held
/// until the returned file is dropped.
fn lock_corpus(dir: &Path) -> Result<std::fs::File> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(LOCK_FILE);
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .with_context(|| format!("opening the corpus lock {}", path.display()))?;
    f.lock()
        .with_context(|| format!("locking the corpus ({})", path.display()))?;
    Ok(f)
}

/// The journal of a batch written across several files, inside the
/// corpus folder: one `TMP\tTARGET` line (paths relative to the folder)
/// per file staged. Written (atomically) once every file of the batch is
/// staged and before any is renamed, it is the batch's commit point: a
/// batch whose journal exists lands whole ([`complete_journal`]), one
/// without lands not at all.
const JOURNAL: &str = ".rayproof-corpus.journal";

/// The largest corpus file (or journal) read to be rewritten: 256 MiB.
const MAX_CORPUS_FILE: u64 = 256 << 20;

/// Completes the renames of a batch whose journal was written but which
/// was stopped before its last rename (a crash, SIGKILL): every file it
/// staged that is still there replaces its target, then the journal goes.
/// The caller holds the corpus lock.
fn complete_journal(dir: &Path) -> Result<()> {
    let path = dir.join(JOURNAL);
    let bytes = match rayproof::files::read_bounded(&path, MAX_CORPUS_FILE) {
        Ok(b) => b,
        Err(rayproof::files::ReadError::Io { source, .. })
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            return Ok(());
        }
        Err(e) => return Err(e.into()),
    };
    let text = String::from_utf8_lossy(&bytes);
    for line in text.lines() {
        let Some((tmp, target)) = line.split_once('\t') else {
            bail!(
                "{}: a line that is not TMP<tab>TARGET: {line:?}",
                path.display()
            );
        };
        let (tmp, target) = (dir.join(tmp), dir.join(target));
        if tmp.exists() {
            std::fs::rename(&tmp, &target)
                .with_context(|| format!("replacing {} (completing a batch)", target.display()))?;
            rayproof::files::sync_folder(&target)?;
        }
    }
    std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
    rayproof::files::sync_folder(&path)?;
    Ok(())
}

/// Removes the temporary files a stopped `corpus add` left (staged but
/// never journalled: a batch that did not land). Every file is staged
/// under the corpus lock, which the caller holds, so no temporary file in
/// the corpus belongs to a running add.
fn remove_orphans(dir: &Path) {
    let orphan = |p: &Path| {
        p.file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('.') && n.ends_with(".tmp"))
    };
    let Ok(tests) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in tests.flatten() {
        let path = entry.path();
        if orphan(&path) {
            let _ = std::fs::remove_file(&path);
        } else if entry.file_type().is_ok_and(|t| t.is_dir())
            && let Ok(files) = std::fs::read_dir(&path)
        {
            for f in files.flatten() {
                if orphan(&f.path()) {
                    let _ = std::fs::remove_file(f.path());
                }
            }
        }
    }
}

/// The new whole content of `path` (its old lines, then `lines`), staged
/// beside it ([`rayproof::files::stage`]), not yet replacing it.
fn stage_append(path: &Path, lines: &[String]) -> Result<rayproof::files::Staged> {
    let old = match rayproof::files::read_bounded(path, MAX_CORPUS_FILE) {
        Ok(b) => b,
        Err(rayproof::files::ReadError::Io { source, .. })
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            Vec::new()
        }
        Err(e) => return Err(e.into()),
    };
    rayproof::files::stage(path, |w| {
        w.write_all(&old)?;
        if !old.is_empty() && !old.ends_with(b"\n") {
            w.write_all(b"\n")?;
        }
        for l in lines {
            w.write_all(l.as_bytes())?;
            w.write_all(b"\n")?;
        }
        Ok(())
    })
    .with_context(|| format!("writing {} (nothing was added)", path.display()))
}

/// Writes a batch into its files whole or not at all: every file staged
/// first (a full disk stops here, with nothing added), then the journal
/// written, then every file renamed over its target. The caller holds the
/// corpus lock.
fn write_batch(dir: &Path, by_file: &BTreeMap<PathBuf, Vec<String>>) -> Result<()> {
    let mut staged = Vec::new();
    for (path, lines) in by_file {
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder)
                .with_context(|| format!("creating {}", folder.display()))?;
        }
        staged.push(stage_append(path, lines)?);
    }
    if staged.len() == 1 {
        let one = staged.pop().expect("one file staged");
        let target = one.target().to_path_buf();
        return one
            .commit()
            .with_context(|| format!("replacing {}", target.display()));
    }
    let relative = |p: &Path| p.strip_prefix(dir).unwrap_or(p).display().to_string();
    let journal = dir.join(JOURNAL);
    rayproof::files::write_atomic(&journal, |w| {
        for s in &staged {
            writeln!(w, "{}\t{}", relative(s.tmp()), relative(s.target()))?;
        }
        Ok(())
    })
    .with_context(|| format!("writing {} (nothing was added)", journal.display()))?;
    // From here the batch is committed: should a rename fail (or the
    // process die), the next `corpus add` completes it from the journal.
    let _moves: Vec<(PathBuf, PathBuf)> = staged
        .into_iter()
        .map(rayproof::files::Staged::keep)
        .collect();
    complete_journal(dir).context(
        "the batch is committed but not every file was replaced; the next `corpus add` \
         completes it",
    )
}

/// Runs `rayproof corpus add`.
pub(crate) fn add(
    files: &[PathBuf],
    name: Option<&str>,
    note: Option<&str>,
    dir: &Path,
    topic: &str,
    minimise: bool,
) -> Result<ExitCode> {
    check_topic(topic)?;
    if dir.exists() && !dir.is_dir() {
        bail!("{} is not a directory", dir.display());
    }
    let cases = read_cases(files)?;
    if cases.is_empty() {
        bail!("no cases in the files given");
    }
    if name.is_some() && cases.len() != 1 {
        bail!("--name names one case, but {} were given", cases.len());
    }
    // The whole batch is decided (minimised: the slow part) before the
    // lock, then checked against the corpus and written under it.
    let entries: Vec<Case> = cases
        .iter()
        .map(|c| rayproof::harness::minimise::corpus_entry(c, name, note, minimise))
        .collect();
    let _lock = lock_corpus(dir)?;
    complete_journal(dir)?;
    remove_orphans(dir);
    let mut names = corpus_names(dir)?;
    let mut by_file: BTreeMap<PathBuf, Vec<String>> = BTreeMap::new();
    let mut added = Vec::new();
    for entry in &entries {
        let entry_name = entry.name().unwrap_or_default().to_string();
        if !names.insert(entry_name.clone()) {
            bail!(
                "the corpus (or this batch) already has a case named {entry_name:?}; give \
                 another --name: nothing was added"
            );
        }
        let path = dir.join(entry.query.name()).join(format!("{topic}.jsonl"));
        by_file
            .entry(path.clone())
            .or_default()
            .push(case::write_case(entry));
        added.push((entry_name, path));
    }
    write_batch(dir, &by_file)?;
    for (n, path) in added {
        note!("added {n} to {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
