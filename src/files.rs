//! Files read with a bound and written whole: the one place every command
//! reads an input file and replaces an output file.
//!
//! # Reading
//!
//! A file's claimed length says nothing about what reading it gives: a
//! device (`/dev/zero`) or a FIFO claims 0 bytes and never ends, a `/proc`
//! file claims 0 and gives megabytes, a sparse file claims 100 GB of
//! zeros. So nothing here is sized from a claimed length: [`read_bounded`]
//! reads any kind of file into a buffer that grows with what was actually
//! read, and stops with [`ReadError::TooLarge`] as soon as one byte more
//! than its limit arrives; `read_line_bounded` reads one line of a
//! stream, reporting a line over its limit as soon as the limit is passed
//! (and skipping the rest of it in flat memory). A regular file whose
//! stated size is already over the limit is refused before it is read.
//!
//! Opening a FIFO blocks until a writer opens it (POSIX `open`): a FIFO
//! with no writer makes a read wait, as `cat` does.
//!
//! # Writing
//!
//! [`write_atomic`] replaces a file whole or not at all: the new content
//! is written to a hidden temporary file beside it (same folder, so the
//! same file system; a name unique to the process and the moment),
//! flushed to disk (`fsync`), renamed over the target, and the folder
//! synced. A writer stopped at any point (a full disk, `ulimit -f`,
//! SIGKILL) leaves the old file or the new one, never a part of either.
//! [`stage`] does the first half only, so that several files can be
//! written before any of them replaces its target ([`Staged::commit`]).
//!
//! ```
//! use rayproof::files::{read_bounded, write_atomic, ReadError};
//! let dir = std::env::temp_dir().join(format!("rayproof-files-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("a.txt");
//! write_atomic(&path, |w| w.write_all(b"hello")).unwrap();
//! assert_eq!(read_bounded(&path, 5).unwrap(), b"hello");
//! assert!(matches!(read_bounded(&path, 4), Err(ReadError::TooLarge { limit: 4, .. })));
//! # #[cfg(unix)]
//! assert!(matches!(
//!     read_bounded(std::path::Path::new("/dev/zero"), 1 << 20),
//!     Err(ReadError::TooLarge { .. })
//! ));
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::fs::File;
use std::io::{self, BufRead, Read, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a file was not read.
#[derive(Debug, Error)]
pub enum ReadError {
    /// The system refused (missing, unreadable, a folder, ...).
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: io::Error,
    },
    /// More bytes than the limit: stated by its size, or given by reading.
    #[error("{path}: more than the limit of {limit} bytes{}", size_text(*.size))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The size it states, when that already passes the limit.
        size: Option<u64>,
        /// The limit.
        limit: u64,
    },
}

fn size_text(size: Option<u64>) -> String {
    size.map_or_else(
        || " (read until the limit was passed)".to_string(),
        |s| format!(" (its size is {s} bytes)"),
    )
}

/// The bytes of the file at `path`, whatever its kind, if they are at most
/// `limit` (module doc): read into a buffer that grows with the bytes
/// read, stopping at the first byte past the limit.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if meta.is_dir() {
        return Err(io(io::Error::new(
            io::ErrorKind::IsADirectory,
            "it is a folder",
        )));
    }
    if meta.is_file() && meta.len() > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size: Some(meta.len()),
            limit,
        });
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size: None,
            limit,
        });
    }
    Ok(bytes)
}

/// `r.fill_buf()`, tried again when a signal interrupted it: the bytes
/// buffered (empty at the end of input), or the error that stopped it.
pub(crate) fn fill_buf(r: &mut dyn BufRead) -> io::Result<&[u8]> {
    loop {
        match r.fill_buf() {
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
            // The end: not read again (a terminal would wait for more).
            Ok([]) => return Ok(&[]),
            Ok(_) => break,
        }
    }
    // Bytes are buffered: this returns them without reading again.
    r.fill_buf()
}

/// Reads one line into `buf` (without its `\n`). `Ok(Ok(true))`: a line;
/// `Ok(Ok(false))`: end of input; `Ok(Err(n))`: the line is longer than
/// `max` — reported as soon as `n > max` bytes of it are seen, and the
/// rest of it is skipped (without being stored) by the next call, which
/// `skipping` tells. An endless line (`/dev/zero`) thus gives one error
/// at once, then is skipped in flat memory.
pub(crate) fn read_line_bounded(
    r: &mut dyn BufRead,
    buf: &mut Vec<u8>,
    max: usize,
    skipping: &mut bool,
) -> io::Result<Result<bool, usize>> {
    buf.clear();
    loop {
        let available = fill_buf(r)?;
        if available.is_empty() {
            *skipping = false;
            return Ok(Ok(!buf.is_empty()));
        }
        let (chunk, done) = match memchr::memchr(b'\n', available) {
            Some(i) => (&available[..i], Some(i + 1)),
            None => (available, None),
        };
        let used = done.unwrap_or(chunk.len());
        if *skipping {
            r.consume(used);
            if done.is_some() {
                *skipping = false;
            }
            continue;
        }
        if buf.len() + chunk.len() > max {
            let seen = buf.len() + chunk.len();
            buf.clear();
            buf.shrink_to(max.min(1 << 16));
            r.consume(used);
            *skipping = done.is_none();
            return Ok(Err(seen));
        }
        buf.extend_from_slice(chunk);
        r.consume(used);
        if done.is_some() {
            return Ok(Ok(true));
        }
    }
}

/// A file written beside its target and flushed to disk, not yet renamed
/// over it ([`stage`]). Dropped without [`Staged::commit`], the temporary
/// file is removed and the target is left as it was.
#[derive(Debug)]
pub struct Staged {
    tmp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staged {
    /// The temporary file.
    pub fn tmp(&self) -> &Path {
        &self.tmp
    }

    /// The file it replaces.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Renames the temporary file over the target and syncs the folder:
    /// from here the new content is the file's.
    pub fn commit(mut self) -> io::Result<()> {
        std::fs::rename(&self.tmp, &self.target)?;
        self.committed = true;
        sync_folder(&self.target)
    }

    /// Gives up the temporary file without renaming or removing it (its
    /// rename is then someone else's job, as a journal's).
    pub fn keep(mut self) -> (PathBuf, PathBuf) {
        self.committed = true;
        (
            std::mem::take(&mut self.tmp),
            std::mem::take(&mut self.target),
        )
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Flushes the folder holding `path` to disk, so that a rename in it is
/// durable (where the system can: a folder cannot be opened on every
/// platform, which is then not an error).
pub fn sync_folder(path: &Path) -> io::Result<()> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match File::open(folder) {
        Ok(f) => f.sync_all().or(Ok(())),
        Err(_) => Ok(()),
    }
}

/// The hidden temporary name beside `target` for this process and moment
/// (never a case file: it ends in `.tmp`).
pub(crate) fn temp_beside(target: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNT: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let name = target
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    target.with_file_name(format!(
        ".{name}.{}.{nanos}.{}.tmp",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Writes a new content for `target` with `write` into a temporary file
/// beside it and flushes it to disk, without replacing `target` yet
/// (module doc). On any error the temporary file is removed.
pub fn stage(
    target: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<Staged> {
    let tmp = temp_beside(target);
    let file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)?;
    let staged = Staged {
        tmp,
        target: target.to_path_buf(),
        committed: false,
    };
    let mut w = io::BufWriter::new(file);
    write(&mut w)?;
    let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
    file.sync_all()?;
    Ok(staged)
}

/// Replaces `target` by what `write` writes, whole or not at all (module
/// doc): written beside it, flushed, renamed over it.
pub fn write_atomic(
    target: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    stage(target, write)?.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rayproof-files-{}-{name}", std::process::id()));
        std::fs::remove_dir_all(&d).ok();
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let d = dir("failed");
        let path = d.join("report.json");
        write_atomic(&path, |w| w.write_all(b"old")).unwrap();
        let e = write_atomic(&path, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("stopped"))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        let staged = stage(&path, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        staged.commit().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        drop(stage(&path, |w| w.write_all(b"dropped")).unwrap());
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_bounded_read_stops_at_its_limit_whatever_the_file_claims() {
        let d = dir("bounded");
        let e = read_bounded(&d, 10).unwrap_err();
        assert!(e.to_string().contains("folder"), "{e}");
        let path = d.join("ten");
        std::fs::write(&path, b"0123456789").unwrap();
        assert_eq!(read_bounded(&path, 10).unwrap().len(), 10);
        let e = read_bounded(&path, 9).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::TooLarge {
                    size: Some(10),
                    limit: 9,
                    ..
                }
            ),
            "{e}"
        );
        #[cfg(target_os = "linux")]
        {
            // Claims 0 bytes, gives far more.
            let e = read_bounded(Path::new("/proc/self/pagemap"), 1 << 16);
            assert!(
                matches!(
                    e,
                    Err(ReadError::TooLarge { size: None, .. }) | Err(ReadError::Io { .. })
                ),
                "{e:?}"
            );
            let e = read_bounded(Path::new("/dev/zero"), 1 << 16).unwrap_err();
            assert!(e.to_string().contains("/dev/zero"), "{e}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn overlong_lines_are_skipped_and_reported_without_being_stored() {
        let text = format!("short\n{}\nafter\n", "x".repeat(5000));
        let mut r = io::Cursor::new(text.into_bytes());
        let mut buf = Vec::new();
        let mut skip = false;
        let mut next = |buf: &mut Vec<u8>| read_line_bounded(&mut r, buf, 100, &mut skip).unwrap();
        assert_eq!(next(&mut buf), Ok(true));
        assert_eq!(buf, b"short");
        let long = next(&mut buf);
        assert!(matches!(long, Err(n) if n > 100), "{long:?}");
        assert!(buf.capacity() < 5000);
        assert_eq!(next(&mut buf), Ok(true));
        assert_eq!(buf, b"after");
        assert_eq!(next(&mut buf), Ok(false));
    }
}
