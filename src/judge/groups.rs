//! What `judge` keeps of its groups while claims stream in: a fixed record
//! per group and never anything per member in memory.
//!
//! A group's members may come anywhere in the input (the spec), so every
//! group stays open to the end. Each keeps one record — its id,
//! the hash of what its members share, three counts and the offset of its
//! newest spilled member: 56 bytes, plus the id's bytes and about 5 bytes
//! of index (a `hashbrown` table of `u32`s at most 7/8 full) — about 70
//! bytes for a short id, so 10^6 groups take about 70 MB, whatever their
//! sizes.
//!
//! The members the exact test hits while none of their group is claimed
//! are what a hole's crack-or-graze decision needs (their ray and
//! triangle: the closest point is the least `t` among them): they are
//! appended to an unlinked temporary file (in the system's temporary
//! folder; in memory only where no file can be made), and read back at
//! the end, a group's chain at a time, by `hole_kind_streaming`, which
//! keeps in memory only the sectors of the triangles that meet the
//! closest point, however many others the chain holds. A group that gets
//! a claim forgets its chain.

use crate::query::triangle::hole::hole_kind_streaming;
use crate::query::triangle::{HoleKind, RayCoords, TriangleCoords};
use std::cell::{Cell, RefCell};
use std::hash::BuildHasher;
use std::io::{self, Read, Seek, SeekFrom, Write};

/// Groups per storage chunk (a chunk is allocated whole: the store never
/// copies itself to grow).
const CHUNK: usize = 1 << 14;

/// One group: what the census needs, and the chain of its spilled members.
#[derive(Debug)]
pub(super) struct GroupState {
    pub(super) id: Box<str>,
    /// The first member's [`super::Member::key`].
    pub(super) key: u64,
    pub(super) members: u64,
    pub(super) exact_hits: u64,
    /// 1 + the offset of the newest spilled member's record; 0 for none.
    touched: u64,
    /// Claimed members, counted to 2 (all the census tells apart).
    pub(super) claimed: u8,
    /// The hole's kind once classed: 0 not yet, 1 crack, 2 graze, 3 none
    /// (not triangles, or the spill could not be read).
    hole: Cell<u8>,
}

/// The groups, by id.
#[derive(Debug, Default)]
pub(super) struct Groups {
    index: hashbrown::HashTable<u32>,
    hasher: std::hash::RandomState,
    chunks: Vec<Vec<GroupState>>,
    len: usize,
    spill: Spill,
}

impl Groups {
    fn hash(&self, id: &str) -> u64 {
        self.hasher.hash_one(id)
    }

    /// The number of groups.
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Group `i`.
    pub(super) fn get(&self, i: usize) -> &GroupState {
        &self.chunks[i / CHUNK][i % CHUNK]
    }

    /// The index of group `id`, if seen.
    pub(super) fn find(&self, id: &str) -> Option<usize> {
        self.find_hashed(id, self.hash(id))
    }

    fn find_hashed(&self, id: &str, h: u64) -> Option<usize> {
        self.index
            .find(h, |&i| &*self.get(i as usize).id == id)
            .map(|&i| i as usize)
    }

    /// Adds a member to group `id` (made with key `key` if new): counts it,
    /// and spills it while it is an exact hit and none is claimed.
    /// `Err` only when the 2^32nd group is made.
    pub(super) fn add(&mut self, id: &str, key: u64, m: &super::Member) -> Result<(), String> {
        let h = self.hash(id);
        let i = match self.find_hashed(id, h) {
            Some(i) => i,
            None => {
                let i = u32::try_from(self.len).map_err(|_| {
                    "more than 2^32 groups: judge keeps at most that many".to_string()
                })?;
                if self.len.is_multiple_of(CHUNK) {
                    self.chunks.push(Vec::with_capacity(CHUNK));
                }
                self.chunks.last_mut().expect("a chunk").push(GroupState {
                    id: id.into(),
                    key,
                    members: 0,
                    exact_hits: 0,
                    touched: 0,
                    claimed: 0,
                    hole: Cell::new(0),
                });
                self.len += 1;
                let (chunks, hasher) = (&self.chunks, &self.hasher);
                self.index.insert_unique(h, i, |&j| {
                    hasher.hash_one(&*chunks[j as usize / CHUNK][j as usize % CHUNK].id)
                });
                i as usize
            }
        };
        let g = &mut self.chunks[i / CHUNK][i % CHUNK];
        g.members += 1;
        g.exact_hits += u64::from(m.exact_hit);
        if m.claimed {
            g.claimed = (g.claimed + 1).min(2);
            g.touched = 0;
        } else if g.claimed == 0
            && m.exact_hit
            && let Some((ray, tri)) = m.triangle
        {
            g.touched = 1 + self.spill.push(g.touched, ray, tri);
        }
        Ok(())
    }

    /// The kind of group `i`'s hole (for a group that is one): from its
    /// spilled members' triangles, once, then remembered. `None` when its
    /// members are not triangles (or the spill cannot be read: `error`
    /// then says why).
    pub(super) fn hole_kind(&self, i: usize, error: &RefCell<Option<String>>) -> Option<HoleKind> {
        let g = self.get(i);
        if g.hole.get() == 0 {
            let kind = if g.touched == 0 {
                None
            } else {
                match self.classify(g.touched - 1) {
                    Ok(k) => k,
                    Err(e) => {
                        error.borrow_mut().get_or_insert_with(|| {
                            format!("reading judge's temporary file of group members: {e}")
                        });
                        None
                    }
                }
            };
            g.hole.set(match kind {
                Some(HoleKind::Crack) => 1,
                Some(HoleKind::Graze) => 2,
                None => 3,
            });
        }
        match g.hole.get() {
            1 => Some(HoleKind::Crack),
            2 => Some(HoleKind::Graze),
            _ => None,
        }
    }

    /// The hole kind of the chain from `newest`.
    fn classify(&self, newest: u64) -> io::Result<Option<HoleKind>> {
        // All the members share the ray.
        let ray = self.spill.read(newest)?.ray;
        let failed = RefCell::new(None);
        let chain = || Chain {
            spill: &self.spill,
            next: 1 + newest,
            failed: &failed,
        };
        let kind = hole_kind_streaming(ray, chain);
        match failed.into_inner() {
            Some(e) => Err(e),
            None => Ok(Some(kind)),
        }
    }
}

/// A group's spilled triangles, newest first.
struct Chain<'a> {
    spill: &'a Spill,
    next: u64,
    failed: &'a RefCell<Option<io::Error>>,
}

impl Iterator for Chain<'_> {
    type Item = TriangleCoords;
    fn next(&mut self) -> Option<TriangleCoords> {
        if self.next == 0 {
            return None;
        }
        match self.spill.read(self.next - 1) {
            Ok(r) => {
                self.next = r.prev;
                Some(r.triangle)
            }
            Err(e) => {
                self.failed.borrow_mut().get_or_insert(e);
                self.next = 0;
                None
            }
        }
    }
}

/// One spilled member, as read back.
struct Record {
    prev: u64,
    ray: RayCoords,
    triangle: TriangleCoords,
}

/// The bytes of a record: `prev`, then 15 f64 (the ray, the triangle).
const RECORD: usize = 8 + 15 * 8;

/// Where spilled members go: an unlinked temporary file, or memory.
#[derive(Debug, Default)]
struct Spill {
    file: RefCell<Option<std::fs::File>>,
    /// Records not yet written to the file (all of them without one).
    buf: RefCell<Vec<u8>>,
    /// Bytes in the file.
    written: Cell<u64>,
    /// Whether a file was tried for.
    tried: bool,
    /// Whether writing to the file failed: later records stay in memory.
    stuck: Cell<bool>,
}

/// Bytes kept in memory before they are written to the file.
const FLUSH_AT: usize = 1 << 16;

impl Spill {
    /// Appends a record; returns its offset.
    fn push(&mut self, prev: u64, (o, d): RayCoords, tri: TriangleCoords) -> u64 {
        if !self.tried {
            self.tried = true;
            *self.file.get_mut() = temp_file().ok();
        }
        let at = self.written.get() + self.buf.get_mut().len() as u64;
        let buf = self.buf.get_mut();
        buf.extend_from_slice(&prev.to_le_bytes());
        for x in o.iter().chain(&d).chain(tri.iter().flatten()) {
            buf.extend_from_slice(&x.to_le_bytes());
        }
        if buf.len() >= FLUSH_AT && self.flush().is_err() {
            // The file failed: what it holds stays readable, the rest
            // stays in memory.
            self.stuck.set(true);
        }
        at
    }

    /// Writes the buffered records to the file.
    fn flush(&self) -> io::Result<()> {
        let mut file = self.file.borrow_mut();
        let Some(f) = file.as_mut().filter(|_| !self.stuck.get()) else {
            return Ok(());
        };
        let mut buf = self.buf.borrow_mut();
        f.seek(SeekFrom::Start(self.written.get()))?;
        f.write_all(&buf)?;
        self.written.set(self.written.get() + buf.len() as u64);
        buf.clear();
        Ok(())
    }

    /// The record at `at`.
    fn read(&self, at: u64) -> io::Result<Record> {
        let mut head = [0u8; RECORD];
        if at < self.written.get() {
            let mut file = self.file.borrow_mut();
            let f = file
                .as_mut()
                .ok_or_else(|| io::Error::other("the temporary file is gone"))?;
            f.seek(SeekFrom::Start(at))?;
            f.read_exact(&mut head)?;
        } else {
            let flushable = self.file.borrow().is_some() && !self.stuck.get();
            if flushable && !self.buf.borrow().is_empty() {
                // Read from the file only: write what is buffered first.
                self.flush()?;
                return self.read(at);
            }
            let buf = self.buf.borrow();
            let start = usize::try_from(at - self.written.get()).map_err(io::Error::other)?;
            let bad = || io::Error::other("a spilled record is cut short");
            head.copy_from_slice(buf.get(start..start + RECORD).ok_or_else(bad)?);
        }
        let f =
            |k: usize| f64::from_le_bytes(head[8 + 8 * k..16 + 8 * k].try_into().expect("8 bytes"));
        let v = |k: usize| [f(k), f(k + 1), f(k + 2)];
        Ok(Record {
            prev: u64::from_le_bytes(head[..8].try_into().expect("8 bytes")),
            ray: (v(0), v(3)),
            triangle: [v(6), v(9), v(12)],
        })
    }
}

/// A new temporary file, unlinked at once where the system allows (it
/// goes when the process does). None in WebAssembly, which has no files
/// (and whose clock and process id would panic): the spill stays in memory.
#[cfg(target_arch = "wasm32")]
fn temp_file() -> io::Result<std::fs::File> {
    Err(io::Error::from(io::ErrorKind::Unsupported))
}

/// A new temporary file, unlinked at once where the system allows (it
/// goes when the process does).
#[cfg(not(target_arch = "wasm32"))]
fn temp_file() -> io::Result<std::fs::File> {
    static COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let path = std::env::temp_dir().join(format!(
        "rayproof-judge-{}-{}-{nanos}",
        std::process::id(),
        COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create_new(true)
        .open(&path)?;
    let _ = std::fs::remove_file(&path);
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(k: f64) -> (RayCoords, TriangleCoords) {
        (
            ([k, 0.0, -1.0], [0.0, 0.0, 1.0]),
            [[k, 1.0, 2.0], [3.0, k, 5.0], [6.0, 7.0, -k]],
        )
    }

    #[test]
    fn spilled_records_read_back_as_written_from_the_file_and_from_memory() {
        for in_memory in [false, true] {
            let mut s = Spill::default();
            if in_memory {
                s.tried = true;
            }
            let mut offsets = Vec::new();
            // Enough records to pass the flush threshold several times.
            for k in 0..2000 {
                let (ray, tri) = record(f64::from(k));
                let prev = offsets.last().map_or(0, |&o| o + 1);
                offsets.push(s.push(prev, ray, tri));
            }
            assert_eq!(s.file.borrow().is_some(), !in_memory);
            for (k, &at) in offsets.iter().enumerate().rev() {
                let r = s.read(at).unwrap();
                let (ray, tri) = record(k as f64);
                assert_eq!((r.ray, r.triangle), (ray, tri));
                assert_eq!(r.prev, if k == 0 { 0 } else { offsets[k - 1] + 1 });
            }
        }
    }
}
