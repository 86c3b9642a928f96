//! `rayproof corpus add`: the whole batch checked, then written, each
//! file replaced atomically.

use anyhow::{Context, Result, bail};
use rayproof::case::{self, Case};
use rayproof::stream::{Records, sources};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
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
        if case::is_blank_or_comment(&text) {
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

/// Appends `lines` to `path` by writing the new whole file beside it and
/// renaming it over the old one.
fn append_atomically(path: &Path, lines: &[String]) -> Result<()> {
    let mut text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    if !text.is_empty() && !text.ends_with('\n') {
        text.push('\n');
    }
    for l in lines {
        text.push_str(l);
        text.push('\n');
    }
    let tmp = path.with_extension("jsonl.tmp");
    let mut f =
        std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    f.write_all(text.as_bytes())
        .and_then(|()| f.sync_all())
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("replacing {}", path.display()))
}

/// Runs `rayproof corpus add`.
pub fn add(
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
    // The whole batch is decided and checked before anything is written.
    let mut names = corpus_names(dir)?;
    let mut by_file: BTreeMap<PathBuf, Vec<String>> = BTreeMap::new();
    let mut added = Vec::new();
    for c in &cases {
        let entry = rayproof::harness::minimise::corpus_entry(c, name, note, minimise);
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
            .push(case::write_case(&entry));
        added.push((entry_name, path));
    }
    for (path, lines) in &by_file {
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder)
                .with_context(|| format!("creating {}", folder.display()))?;
        }
        append_atomically(path, lines)?;
    }
    for (n, path) in added {
        note!("added {n} to {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
