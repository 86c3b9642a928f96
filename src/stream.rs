//! Reading case files as streams, and answering them in order on every
//! core: what `check` and `judge` are built on.
//!
//! # Inputs
//!
//! [`sources`] turns the paths given into a list of sources: `-` is
//! standard input, a file is itself, a directory is walked depth first with
//! each directory's entries in sorted (byte) order, keeping `*.jsonl` and
//! `*.json` files. Every real file is read once, however many paths or
//! symbolic links lead to it (a link loop is walked once); a path that
//! cannot be read or listed becomes an error record naming it, and the
//! rest goes on.
//!
//! [`Records`] reads the sources one after another, every one in memory
//! bounded by [`MAX_LINE`] whatever its size or kind (a file, a pipe, a
//! device). A JSONL source is read a line at a time; a line longer than
//! [`MAX_LINE`] bytes is an error record (the rest of it is skipped without
//! being stored), and so is a line that is not UTF-8. A source whose first
//! non-blank byte is `[` is one JSON array of cases, streamed the same way:
//! an item at a time, numbered by position, an item over [`MAX_LINE`] an
//! error record. Any other `.json` file is one JSON value (one case) if it
//! is at most [`MAX_LINE`] bytes, and is read as JSONL otherwise.
//!
//! # Answering in order
//!
//! [`ordered_map`] hands batches of records to worker threads and writes
//! their answers in input order. A batch is cut as soon as the reader has
//! no more buffered input, so a line arriving on a slow pipe is answered
//! at once; the output is flushed whenever no answer is waiting. Channels
//! are bounded, so memory stays flat too.
//!
//! # A panic in the work
//!
//! A panic is a bug, but it must cost one answer, not the run: a command
//! wraps the work of each record in [`catch_panic`] and answers a record
//! whose work panicked with an error row naming its line. Should work
//! passed to [`ordered_map`] panic anyway, the worker catches it, that
//! item gets no answer, every other item is still answered and written in
//! order, and the first panic is resumed on the calling thread once all of
//! them are out. (Before, the panic ended the worker: its batch was lost,
//! the reader blocked for ever on the full job channel of a single
//! worker — `--threads 1` hung — and with more workers the run ended in
//! the scope's panic with the rows of the unwritten batches lost.)

use std::collections::{BTreeMap, HashSet};
use std::fs::File;
use std::io::{self, BufRead, BufReader, Read};
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::sync::{Arc, Mutex, PoisonError};

/// The longest line read (1 MiB); a longer one is an error record.
pub const MAX_LINE: usize = 1 << 20;

/// Where records come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// Standard input.
    Stdin,
    /// A file, with the name records show for it.
    File(PathBuf),
    /// A path that could not be used, and why.
    Broken(String, String),
    /// Bytes already in memory, with the name records show for them (a
    /// name ending in `.json` is read whole, as a `.json` file is).
    Memory(String, Vec<u8>),
}

impl Source {
    /// The name shown in records.
    pub(crate) fn name(&self) -> String {
        match self {
            Source::Stdin => "-".to_string(),
            Source::File(p) => p.display().to_string(),
            Source::Broken(name, _) | Source::Memory(name, _) => name.clone(),
        }
    }
}

/// The sources named by `paths` (see the module doc).
pub fn sources(paths: &[PathBuf]) -> Vec<Source> {
    let mut out = Vec::new();
    let mut seen_files = HashSet::new();
    let mut seen_dirs = HashSet::new();
    for p in paths {
        if p.as_os_str() == "-" {
            out.push(Source::Stdin);
            continue;
        }
        walk(p, true, &mut out, &mut seen_files, &mut seen_dirs);
    }
    out
}

fn walk(
    p: &Path,
    named: bool,
    out: &mut Vec<Source>,
    seen_files: &mut HashSet<PathBuf>,
    seen_dirs: &mut HashSet<PathBuf>,
) {
    let broken = |e: &dyn std::fmt::Display| Source::Broken(p.display().to_string(), e.to_string());
    let case_file = p.extension().is_some_and(|e| e == "jsonl" || e == "json");
    let meta = match std::fs::metadata(p) {
        Ok(m) => m,
        Err(e) => {
            // A dangling link or a missing file: one error, once (it may
            // be named and also found in a folder), if it is a case file
            // or was named.
            let key = match (p.parent().map(std::fs::canonicalize), p.file_name()) {
                (Some(Ok(dir)), Some(name)) => dir.join(name),
                _ => p.to_path_buf(),
            };
            if (named || case_file) && seen_files.insert(key) {
                out.push(broken(&format!("cannot read {}: {e}", p.display())));
            }
            return;
        }
    };
    let real = std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    if meta.is_dir() {
        if !seen_dirs.insert(real) {
            return;
        }
        let mut entries: Vec<PathBuf> = match std::fs::read_dir(p) {
            Ok(rd) => rd.filter_map(|e| e.ok().map(|e| e.path())).collect(),
            Err(e) => {
                out.push(broken(&format!("cannot list {}: {e}", p.display())));
                return;
            }
        };
        entries.sort();
        for e in entries {
            walk(&e, false, out, seen_files, seen_dirs);
        }
    } else {
        // A file named on the command line is read whatever its name.
        if (named || case_file) && seen_files.insert(real) {
            out.push(Source::File(p.to_path_buf()));
        }
    }
}

/// One record: a line (or an item of a whole-file array) of a source, or
/// an error about the source itself.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The source's name.
    pub file: Arc<str>,
    /// The line (or array position) from 1; 0 for an error about the source.
    pub line: usize,
    /// The text, or why it could not be read.
    pub text: Result<String, String>,
}

/// The records of a list of sources, read lazily (see the module doc).
pub struct Records {
    sources: std::vec::IntoIter<Source>,
    current: Option<Current>,
    pending: std::collections::VecDeque<Record>,
    max_line: usize,
}

struct Current {
    name: Arc<str>,
    reader: Reader,
    line: usize,
    buf: Vec<u8>,
    /// The rest of an overlong line is being skipped.
    skipping: bool,
    /// Reading the items of one JSON array, not lines.
    array: Option<ArrayState>,
}

/// Where the reading of a JSON array's items is.
#[derive(Debug, Default)]
struct ArrayState {
    /// Items read so far.
    items: usize,
    /// The closing `]` was read (or the array is given up).
    done: bool,
}

/// A buffered source whose buffer can be inspected.
enum Reader {
    Stdin(BufReader<io::Stdin>),
    File(BufReader<File>),
    Memory(io::Cursor<Vec<u8>>),
    /// Bytes already read, then the rest of the source.
    Chained(Box<io::Chain<io::Cursor<Vec<u8>>, Reader>>),
}

impl Reader {
    /// Bytes already buffered (a next line may not need to wait).
    fn buffered(&self) -> usize {
        match self {
            Reader::Stdin(r) => r.buffer().len(),
            Reader::File(r) => r.buffer().len(),
            Reader::Memory(r) => r.get_ref().len().saturating_sub(r.position() as usize),
            Reader::Chained(r) => {
                let (head, rest) = r.get_ref();
                head.get_ref()
                    .len()
                    .saturating_sub(head.position() as usize)
                    + rest.buffered()
            }
        }
    }
}

impl Read for Reader {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self {
            Reader::Stdin(r) => r.read(buf),
            Reader::File(r) => r.read(buf),
            Reader::Memory(r) => r.read(buf),
            Reader::Chained(r) => r.read(buf),
        }
    }
}

impl BufRead for Reader {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        match self {
            Reader::Stdin(r) => r.fill_buf(),
            Reader::File(r) => r.fill_buf(),
            Reader::Memory(r) => r.fill_buf(),
            Reader::Chained(r) => r.fill_buf(),
        }
    }
    fn consume(&mut self, n: usize) {
        match self {
            Reader::Stdin(r) => r.consume(n),
            Reader::File(r) => r.consume(n),
            Reader::Memory(r) => r.consume(n),
            Reader::Chained(r) => r.consume(n),
        }
    }
}

impl Records {
    /// The records of `sources`.
    pub fn new(sources: Vec<Source>) -> Records {
        Records {
            sources: sources.into_iter(),
            current: None,
            pending: Default::default(),
            max_line: MAX_LINE,
        }
    }

    /// Whether the current source has input buffered (a next record would
    /// not wait for more input).
    pub fn has_buffered(&self) -> bool {
        !self.pending.is_empty()
            || self
                .current
                .as_ref()
                .is_some_and(|c| c.reader.buffered() > 0)
    }

    fn open(&mut self, src: Source) {
        let name: Arc<str> = Arc::from(src.name());
        let err = |msg: String| Record {
            file: name.clone(),
            line: 0,
            text: Err(msg),
        };
        let reader = match &src {
            Source::Broken(_, msg) => {
                self.pending.push_back(err(msg.clone()));
                return;
            }
            Source::Stdin => Reader::Stdin(BufReader::with_capacity(1 << 16, io::stdin())),
            Source::Memory(_, bytes) => Reader::Memory(io::Cursor::new(bytes.clone())),
            Source::File(p) => match File::open(p) {
                Ok(f) => Reader::File(BufReader::with_capacity(1 << 16, f)),
                Err(e) => {
                    self.pending
                        .push_back(err(format!("cannot read {}: {e}", p.display())));
                    return;
                }
            },
        };
        let whole_by_name = match &src {
            Source::File(p) => p.extension().is_some_and(|e| e == "json"),
            Source::Memory(name, _) => name.ends_with(".json"),
            _ => false,
        };
        let mut cur = Current {
            name: name.clone(),
            reader,
            line: 0,
            buf: Vec::new(),
            skipping: false,
            array: None,
        };
        // Peek at the first non-blank byte: `[` means one JSON array.
        let starts_array = loop {
            match cur.reader.fill_buf() {
                Ok([]) => break false,
                Ok(b) => {
                    // Skip a BOM and leading whitespace without losing lines.
                    let b = b.strip_prefix(b"\xef\xbb\xbf".as_slice()).unwrap_or(b);
                    match b.iter().find(|c| !c.is_ascii_whitespace()) {
                        Some(&c) => break c == b'[',
                        None => {
                            // All blank so far: count and drop the newlines.
                            let n = b.iter().filter(|&&c| c == b'\n').count();
                            let len = cur.reader.fill_buf().map(|x| x.len()).unwrap_or(0);
                            cur.line += n;
                            cur.reader.consume(len);
                        }
                    }
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => {
                    self.pending
                        .push_back(err(format!("cannot read {name}: {e}")));
                    return;
                }
            }
        };
        if starts_array {
            if cur
                .reader
                .fill_buf()
                .is_ok_and(|b| b.starts_with(b"\xef\xbb\xbf"))
            {
                cur.reader.consume(3);
            }
            cur.array = Some(ArrayState::default());
        } else if whole_by_name {
            // One value, read whole if it is no longer than a line may be;
            // a longer file is read as JSONL (from its first byte), whose
            // lines are bounded.
            let mut text = Vec::new();
            match (&mut cur.reader)
                .take(self.max_line as u64 + 1)
                .read_to_end(&mut text)
            {
                Err(e) => {
                    self.pending
                        .push_back(err(format!("cannot read {name}: {e}")));
                    return;
                }
                Ok(n) if n <= self.max_line => {
                    match String::from_utf8(text) {
                        Err(e) => self.pending.push_back(err(format!(
                            "{name} is not valid UTF-8 (byte {})",
                            e.utf8_error().valid_up_to()
                        ))),
                        Ok(text) => self.split_whole(&name, cur.line, &text),
                    }
                    return;
                }
                Ok(_) => {
                    let rest =
                        std::mem::replace(&mut cur.reader, Reader::Memory(Default::default()));
                    cur.reader = Reader::Chained(Box::new(io::Cursor::new(text).chain(rest)));
                }
            }
        }
        self.current = Some(cur);
    }

    /// One record for a small `.json` file holding one value (a text that
    /// is not one JSON value is read as JSONL).
    fn split_whole(&mut self, name: &Arc<str>, blank_lines: usize, text: &str) {
        let rec = |line: usize, text: Result<String, String>| Record {
            file: name.clone(),
            line,
            text,
        };
        // (An array, whose first byte is `[`, was streamed instead.)
        match crate::json::parse(text.strip_prefix('\u{feff}').unwrap_or(text))
            .map(|v| v.to_value())
        {
            Ok(v) => {
                let line =
                    blank_lines + text.lines().position(|l| !l.trim().is_empty()).unwrap_or(0) + 1;
                self.pending.push_back(rec(line, Ok(v.to_string())));
            }
            Err(_) => {
                for (i, l) in text.lines().enumerate() {
                    self.pending
                        .push_back(rec(blank_lines + i + 1, Ok(l.to_string())));
                }
            }
        }
    }
}

/// The next byte of `r` that is not JSON whitespace, not consumed
/// (`None` at the end of input).
fn peek_non_blank(r: &mut dyn BufRead) -> io::Result<Option<u8>> {
    loop {
        let b = crate::files::fill_buf(r)?;
        if b.is_empty() {
            return Ok(None);
        }
        match b
            .iter()
            .position(|c| !matches!(c, b' ' | b'\t' | b'\n' | b'\r'))
        {
            Some(i) => {
                let c = b[i];
                r.consume(i);
                return Ok(Some(c));
            }
            None => {
                let n = b.len();
                r.consume(n);
            }
        }
    }
}

/// Reads one JSON value's bytes from `r` into `buf` (at most `max` of them
/// kept; the count of all is returned): the value ends where its brackets
/// close, or for a number or literal at the first `,`, `]`, `}` or
/// whitespace outside a string. Only its extent is found here; the case
/// reader checks its syntax. `Ok(None)`: the input ended inside it.
fn scan_value(r: &mut dyn BufRead, buf: &mut Vec<u8>, max: usize) -> io::Result<Option<usize>> {
    buf.clear();
    let (mut depth, mut in_string, mut escape, mut seen) = (0usize, false, false, 0usize);
    loop {
        let b = crate::files::fill_buf(r)?;
        if b.is_empty() {
            return Ok((depth == 0 && !in_string && seen > 0).then_some(seen));
        }
        let mut end = None;
        for (i, &c) in b.iter().enumerate() {
            if in_string {
                if escape {
                    escape = false;
                } else if c == b'\\' {
                    escape = true;
                } else if c == b'"' {
                    in_string = false;
                    if depth == 0 {
                        end = Some(i + 1);
                        break;
                    }
                }
                continue;
            }
            match c {
                b'"' => in_string = true,
                b'[' | b'{' => depth += 1,
                b']' | b'}' if depth > 0 => {
                    depth -= 1;
                    if depth == 0 {
                        end = Some(i + 1);
                        break;
                    }
                }
                b']' | b'}' | b',' | b' ' | b'\t' | b'\n' | b'\r' if depth == 0 => {
                    end = Some(i);
                    break;
                }
                _ => {}
            }
        }
        let used = end.unwrap_or(b.len());
        if seen + used <= max {
            buf.extend_from_slice(&b[..used]);
        } else if seen <= max {
            // Over the limit: keep nothing more (flat memory).
            buf.clear();
            buf.shrink_to(max.min(1 << 16));
        }
        seen += used;
        r.consume(used);
        if end.is_some() {
            return Ok(Some(seen));
        }
    }
}

/// The next record of a source read as one JSON array (`None` once its
/// `]` and only whitespace after it were read): each item is one record,
/// numbered by its position, read in memory bounded by the line limit, so
/// a big `.json` array streams as JSON lines do.
fn next_item(cur: &mut Current, max: usize) -> Option<Record> {
    let state = cur.array.as_mut()?;
    if state.done {
        return None;
    }
    let at = state.items + 1;
    let rec = |text: Result<String, String>| {
        Some(Record {
            file: cur.name.clone(),
            line: at,
            text,
        })
    };
    let fail = |state: &mut ArrayState, e: String| {
        state.done = true;
        Err(e)
    };
    let r: &mut dyn BufRead = &mut cur.reader;
    let read = |e: io::Error| format!("cannot read {}: {e}", cur.name);
    // Before the first item the `[`, before each other a `,`.
    let step = (|| -> io::Result<Result<bool, String>> {
        if state.items == 0 && !state.done {
            if peek_non_blank(r)? != Some(b'[') {
                return Ok(Err("expected [ to open the array".into()));
            }
            r.consume(1);
            if peek_non_blank(r)? == Some(b']') {
                r.consume(1);
                return Ok(Ok(false));
            }
            return Ok(Ok(true));
        }
        match peek_non_blank(r)? {
            Some(b',') => {
                r.consume(1);
                Ok(Ok(true))
            }
            Some(b']') => {
                r.consume(1);
                Ok(Ok(false))
            }
            Some(c) => Ok(Err(format!(
                "expected , or ] after item {}, found {:?}",
                state.items,
                char::from(c)
            ))),
            None => Ok(Err(format!(
                "the array ends after item {} without its ]",
                state.items
            ))),
        }
    })();
    match step {
        Err(e) => return rec(fail(state, read(e))),
        Ok(Err(e)) => return rec(fail(state, e)),
        Ok(Ok(false)) => {
            state.done = true;
            return match peek_non_blank(r) {
                Err(e) => rec(Err(read(e))),
                Ok(None) => None,
                Ok(Some(_)) => rec(Err("characters after the array's closing ]".into())),
            };
        }
        Ok(Ok(true)) => {}
    }
    state.items += 1;
    match peek_non_blank(r) {
        Err(e) => return rec(fail(state, read(e))),
        Ok(None) => return rec(fail(state, "the array ends without its ]".into())),
        Ok(Some(b']' | b',')) => return rec(fail(state, "expected an item of the array".into())),
        Ok(Some(_)) => {}
    }
    match scan_value(r, &mut cur.buf, max) {
        Err(e) => rec(fail(state, read(e))),
        Ok(None) => rec(fail(
            state,
            "the array ends inside an item, without its ]".into(),
        )),
        Ok(Some(n)) if n > max => rec(Err(format!(
            "item longer than the limit of {max} bytes (over {n} seen); skipped"
        ))),
        Ok(Some(_)) => match String::from_utf8(std::mem::take(&mut cur.buf)) {
            Ok(text) => rec(Ok(text)),
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                cur.buf = e.into_bytes();
                rec(Err(format!(
                    "not valid UTF-8 (byte {} of the item)",
                    at + 1
                )))
            }
        },
    }
}

impl Iterator for Records {
    type Item = Record;
    fn next(&mut self) -> Option<Record> {
        loop {
            if let Some(r) = self.pending.pop_front() {
                return Some(r);
            }
            if let Some(cur) = &mut self.current {
                cur.line += 1;
                let line = cur.line;
                if cur.array.is_some() {
                    match next_item(cur, self.max_line) {
                        Some(rec) => return Some(rec),
                        None => {
                            self.current = None;
                            continue;
                        }
                    }
                }
                match crate::files::read_line_bounded(
                    &mut cur.reader,
                    &mut cur.buf,
                    self.max_line,
                    &mut cur.skipping,
                ) {
                    Err(e) => {
                        let name = cur.name.clone();
                        self.current = None;
                        return Some(Record {
                            file: name.clone(),
                            line,
                            text: Err(format!("cannot read {name}: {e}")),
                        });
                    }
                    Ok(Ok(false)) => {
                        self.current = None;
                        continue;
                    }
                    Ok(Err(len)) => {
                        return Some(Record {
                            file: cur.name.clone(),
                            line,
                            text: Err(format!(
                                "line longer than the limit of {} bytes (over {len} seen); skipped",
                                self.max_line
                            )),
                        });
                    }
                    Ok(Ok(true)) => {
                        let bytes = std::mem::take(&mut cur.buf);
                        let text = match String::from_utf8(bytes) {
                            Ok(s) => Ok(s),
                            Err(e) => {
                                let at = e.utf8_error().valid_up_to();
                                cur.buf = e.into_bytes();
                                Err(format!("not valid UTF-8 (byte {} of the line)", at + 1))
                            }
                        };
                        if let Ok(s) = &text
                            && is_blank_or_comment(s.strip_prefix('\u{feff}').unwrap_or(s))
                        {
                            cur.buf = text.unwrap_or_default().into_bytes();
                            continue;
                        }
                        return Some(Record {
                            file: cur.name.clone(),
                            line,
                            text,
                        });
                    }
                }
            }
            let src = self.sources.next()?;
            self.open(src);
        }
    }
}

/// The message of a panic's payload (a `&str` or `String` payload, as
/// `panic!` makes; another payload is named as such).
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Runs `f`; a panic in it becomes `Err` with the panic's message (the
/// panic hook has printed it already), so that the caller can answer with
/// an error row and go on. `f` must not leave shared state half-updated
/// when it panics (the work of one record does not).
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(&*p))
}

/// The error text of a record whose work panicked with `msg`.
pub fn internal_error(msg: &str) -> String {
    format!("internal error (a bug in rayproof; please report this line): {msg}")
}

/// Maps `work` over `items` on `threads` worker threads and hands the
/// results to `emit` in input order (see the module doc). `more_ready`
/// says whether the next item is already available without waiting; a
/// batch is cut when it is not (or at `batch` items). `emit` returning an
/// error stops the run (the error is returned); `flush` is called whenever
/// no result is waiting. An item whose `work` panics gets no result; the
/// others all do, and the first such panic is resumed once they are
/// written and flushed (module doc).
pub fn ordered_map<It, I, O, W, E, F>(
    mut items: It,
    mut more_ready: impl FnMut(&It) -> bool + Send,
    threads: usize,
    batch: usize,
    work: W,
    mut emit: E,
    mut flush: F,
) -> io::Result<()>
where
    It: Iterator<Item = I> + Send,
    I: Send,
    O: Send,
    W: Fn(I) -> O + Sync,
    E: FnMut(O) -> io::Result<()>,
    F: FnMut() -> io::Result<()>,
{
    let threads = threads.max(1);
    let (job_tx, job_rx) = mpsc::sync_channel::<(u64, Vec<I>)>(2 * threads);
    let job_rx = Mutex::new(job_rx);
    let (res_tx, res_rx) = mpsc::sync_channel::<(u64, Vec<O>)>(2 * threads);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let stop = &stop;
    // The first panic of `work`, resumed when everything else is written.
    let panicked: Mutex<Option<Box<dyn std::any::Any + Send>>> = Mutex::new(None);
    let panicked = &panicked;
    let result = std::thread::scope(|scope| {
        scope.spawn(move || {
            let mut id = 0u64;
            let mut chunk = Vec::with_capacity(batch);
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                let Some(item) = items.next() else { break };
                chunk.push(item);
                if chunk.len() >= batch || !more_ready(&items) {
                    let full = std::mem::replace(&mut chunk, Vec::with_capacity(batch));
                    if job_tx.send((id, full)).is_err() {
                        return;
                    }
                    id += 1;
                }
            }
            if !chunk.is_empty() {
                let _ = job_tx.send((id, chunk));
            }
        });
        for _ in 0..threads {
            let (job_rx, res_tx, work) = (&job_rx, res_tx.clone(), &work);
            scope.spawn(move || {
                loop {
                    let job = job_rx.lock().unwrap_or_else(PoisonError::into_inner).recv();
                    let Ok((id, batch)) = job else { break };
                    let mut out: Vec<O> = Vec::with_capacity(batch.len());
                    for item in batch {
                        // A panic costs this item's answer, not the
                        // worker (whose death would starve the reader).
                        match catch_unwind(AssertUnwindSafe(|| work(item))) {
                            Ok(o) => out.push(o),
                            Err(p) => {
                                let mut first =
                                    panicked.lock().unwrap_or_else(PoisonError::into_inner);
                                first.get_or_insert(p);
                            }
                        }
                    }
                    if res_tx.send((id, out)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(res_tx);
        let mut next = 0u64;
        let mut waiting: BTreeMap<u64, Vec<O>> = BTreeMap::new();
        let mut result = Ok(());
        'outer: loop {
            let msg = match res_rx.try_recv() {
                Ok(m) => m,
                Err(mpsc::TryRecvError::Empty) => {
                    if let Err(e) = flush() {
                        result = Err(e);
                        break;
                    }
                    match res_rx.recv() {
                        Ok(m) => m,
                        Err(_) => break,
                    }
                }
                Err(mpsc::TryRecvError::Disconnected) => break,
            };
            waiting.insert(msg.0, msg.1);
            while let Some(out) = waiting.remove(&next) {
                for o in out {
                    if let Err(e) = emit(o) {
                        result = Err(e);
                        break 'outer;
                    }
                }
                next += 1;
            }
        }
        if result.is_err() {
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
            // Drain so that the reader and workers can finish.
            while res_rx.recv().is_ok() {}
        } else if let Err(e) = flush() {
            result = Err(e);
        }
        result
    });
    if let Some(p) = panicked
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .take()
    {
        resume_unwind(p);
    }
    result
}

/// Whether a JSONL line holds no case: blank, or a `#` / `//` comment.
pub fn is_blank_or_comment(line: &str) -> bool {
    let l = line.trim();
    l.is_empty() || l.starts_with('#') || l.starts_with("//")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `ordered_map` over `0..n` on `threads` workers with work that
    /// panics on the multiples of 1000 (the reader, the workers and the
    /// writer must all finish), and returns what was written and the
    /// panic's message; a watchdog thread fails the test on a hang.
    fn run_with_panics(n: u64, threads: usize) -> (Vec<u64>, Option<String>) {
        let (done_tx, done_rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut out = Vec::new();
            let r = catch_panic(|| {
                ordered_map(
                    0..n,
                    |_| true,
                    threads,
                    7,
                    |x| {
                        assert!(x % 1000 != 999, "work panicked on {x}");
                        x
                    },
                    |o| {
                        out.push(o);
                        Ok(())
                    },
                    || Ok(()),
                )
            });
            let _ = done_tx.send((out, r.err()));
        });
        done_rx
            .recv_timeout(std::time::Duration::from_secs(60))
            .expect("ordered_map hung after a panic in its work")
    }

    #[test]
    fn a_panicking_item_costs_its_own_answer_and_never_hangs_or_loses_the_others() {
        for threads in [1, 3] {
            let (out, panic) = run_with_panics(5201, threads);
            let expect: Vec<u64> = (0..5201).filter(|x| x % 1000 != 999).collect();
            assert_eq!(out, expect, "{threads} threads");
            let msg = panic.expect("the first panic is resumed at the end");
            assert!(msg.contains("work panicked on"), "{msg}");
        }
    }

    #[test]
    fn catch_panic_turns_a_panic_into_its_message() {
        assert_eq!(catch_panic(|| 3), Ok(3));
        let e = catch_panic(|| -> u8 { panic!("cannot happen: {}", 7) });
        assert_eq!(e, Err("cannot happen: 7".to_string()));
        let e = catch_panic(|| -> u8 { std::panic::panic_any(5u32) });
        assert_eq!(e, Err("a panic without a message".to_string()));
    }

    #[test]
    fn answers_come_out_in_input_order_from_many_threads() {
        let mut out = Vec::new();
        ordered_map(
            0..10_000u64,
            |_| true,
            4,
            7,
            |x| {
                // Uneven work, so batches finish out of order.
                if x % 13 == 0 {
                    std::thread::sleep(std::time::Duration::from_micros(50));
                }
                x * 2
            },
            |o| {
                out.push(o);
                Ok(())
            },
            || Ok(()),
        )
        .unwrap();
        assert_eq!(out, (0..10_000u64).map(|x| x * 2).collect::<Vec<_>>());
    }
}
