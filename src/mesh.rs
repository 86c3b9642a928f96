//! Triangle meshes: vertex positions of one precision and triangles as
//! indices into them, read from a Wavefront OBJ file or from a case's
//! inline `{"vertices": …, "triangles": …}`.
//!
//! # OBJ
//!
//! Reads `v x y z [w]` and `f i j k …` lines; a face index may be written
//! `i`, `i/t`, `i//n` or `i/t/n` (only `i` is used) and may be negative
//! (relative to the end of the vertex list so far, as OBJ says). A face of
//! more than three vertices is split into a fan from its first vertex,
//! `(0, k, k+1)`; a triangle's index (`prim`) is its position after the
//! split. Every other line (`vn`, `vt`, `g`, `o`, `s`, `usemtl`, `mtllib`,
//! comments) is ignored. A coordinate is the float of the mesh's precision
//! nearest its decimal text, rounded once (straight from the text).
//!
//! A file without a face is refused: it is no mesh, and most likely not an
//! OBJ file at all. Files are read as bytes, so that text in another
//! encoding in a comment or a group name does not reject the mesh; a
//! malformed `v` or `f` line is an error naming its line.
//!
//! # Files
//!
//! [`read_obj_file`] reads only regular files (not a device, a pipe or a
//! folder: `/dev/zero` would never end), of at most a stated size
//! ([`DEFAULT_MAX_BYTES`], raised by the caller's flag), checked before
//! reading and again while reading (a `/proc` file states 0 bytes), a line
//! at a time, each line at most [`MAX_LINE`] bytes; every error names the
//! file. A UTF-8 byte-order mark at the start is skipped, as in a case
//! file.
//!
//! ```
//! use rayproof::mesh::{parse_obj, parse_obj_bytes};
//! let mesh = parse_obj::<f32>("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
//! assert_eq!(mesh.triangles(), [[0, 1, 2], [0, 2, 3]]);
//! assert_eq!(parse_obj::<f32>("v 0 0\n").unwrap_err().line, 1);
//! assert_eq!(parse_obj::<f32>("# a comment\nv 0 0 0\n").unwrap_err().to_string(),
//!     "line 2: the file ends without a face (`f` line): a mesh needs at least one");
//! // Latin-1 in a comment is not an error.
//! assert!(parse_obj_bytes::<f32>(b"# caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").is_ok());
//! ```

use crate::arith::{Precision, Real, Vec3Like};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A triangle mesh of precision `F`: finite vertex positions and
/// triangles as indices into them (each index in range).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshOf<F: Real> {
    vertices: Vec<F::V3>,
    triangles: Vec<[u32; 3]>,
}

/// An f32 mesh.
pub type Mesh = MeshOf<f32>;

/// Why a mesh was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// A vertex coordinate is not finite.
    #[error("vertex {vertex}: coordinate {axis} is {value}, but coordinates must be finite")]
    NonFinite {
        /// The vertex.
        vertex: usize,
        /// The axis.
        axis: usize,
        /// The value.
        value: f64,
    },
    /// A triangle names a vertex the mesh does not have.
    #[error(
        "triangle {triangle}: vertex index {index} is out of range: the mesh has {count} vertices"
    )]
    Index {
        /// The triangle.
        triangle: usize,
        /// The index.
        index: u64,
        /// How many vertices there are.
        count: usize,
    },
    /// The mesh has no triangle.
    #[error("the mesh has no triangle")]
    Empty,
    /// More triangles or vertices than 32-bit indices hold.
    #[error("the mesh has {0} elements, more than 2^32 - 1")]
    TooLarge(usize),
}

impl<F: Real> MeshOf<F> {
    /// A mesh of `vertices` and `triangles`, checked: every coordinate
    /// finite, every index in range, at least one triangle.
    pub fn new(vertices: Vec<F::V3>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        if triangles.is_empty() {
            return Err(MeshError::Empty);
        }
        if vertices.len() > u32::MAX as usize || triangles.len() > u32::MAX as usize {
            return Err(MeshError::TooLarge(vertices.len().max(triangles.len())));
        }
        for (vertex, v) in vertices.iter().enumerate() {
            for axis in 0..3 {
                if !v[axis].is_finite() {
                    return Err(MeshError::NonFinite {
                        vertex,
                        axis,
                        value: v[axis].to_f64(),
                    });
                }
            }
        }
        for (triangle, t) in triangles.iter().enumerate() {
            if let Some(&index) = t.iter().find(|&&k| k as usize >= vertices.len()) {
                return Err(MeshError::Index {
                    triangle,
                    index: u64::from(index),
                    count: vertices.len(),
                });
            }
        }
        Ok(MeshOf {
            vertices,
            triangles,
        })
    }

    /// The vertex positions.
    pub fn vertices(&self) -> &[F::V3] {
        &self.vertices
    }

    /// The triangles, as indices into [`MeshOf::vertices`].
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The three vertices of triangle `prim`.
    #[inline]
    pub fn triangle(&self, prim: u32) -> [F::V3; 3] {
        let [a, b, c] = self.triangles[prim as usize];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether the mesh has no triangle (never, once built).
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The mesh with every coordinate mapped (`None` if a result is not
    /// finite).
    pub fn map<G: Real>(&self, f: &dyn Fn(F) -> G) -> Option<MeshOf<G>> {
        MeshOf::new(
            self.vertices
                .iter()
                .map(|&v| crate::geom::map3::<F, G>(v, f))
                .collect(),
            self.triangles.clone(),
        )
        .ok()
    }

    /// The largest absolute value of any coordinate.
    pub(crate) fn max_abs(&self) -> f64 {
        self.vertices.iter().fold(0.0f64, |m, v| {
            (0..3).fold(m, |m, k| m.max(v[k].to_f64().abs()))
        })
    }

    /// The mesh as OBJ text (`v` lines in the shortest decimals that read
    /// back as the same floats, then one `f` line per triangle): reading
    /// it back gives the same mesh.
    #[cfg(test)]
    pub(crate) fn to_obj(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let p = Precision::of::<F>();
        for v in &self.vertices {
            let _ = writeln!(
                s,
                "v {} {} {}",
                p.num(v[0].to_f64()),
                p.num(v[1].to_f64()),
                p.num(v[2].to_f64())
            );
        }
        for t in &self.triangles {
            let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        s
    }
}

/// Why an OBJ text was rejected: the line and what is wrong.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("line {line}: {message}")]
pub struct ObjError {
    /// 1-based line.
    pub line: usize,
    /// What is wrong, naming the token.
    pub message: String,
}

/// Parses the bytes of an OBJ file: each line is decoded as UTF-8, any
/// invalid byte replaced by U+FFFD, which only a data line can trip over
/// (as a malformed number or index, naming the line).
pub fn parse_obj_bytes<F: Real>(bytes: &[u8]) -> Result<MeshOf<F>, ObjError> {
    parse_obj(&String::from_utf8_lossy(bytes))
}

/// The longest OBJ line read (1 MiB, as for a line of a case file): a
/// longer one is an error naming it. It bounds what one `f` line can
/// make: a fan of its vertices gives a triangle for every 2 bytes of it,
/// and a 40 MB fan line once took 2.7 GB and 38 s to build.
pub const MAX_LINE: usize = 1 << 20;

/// Parses OBJ text into a mesh of precision `F`. A UTF-8 byte-order mark
/// at its start is skipped, as in a case file.
pub fn parse_obj<F: Real>(text: &str) -> Result<MeshOf<F>, ObjError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut obj = ObjReader::<F>::default();
    for (i, raw) in text.lines().enumerate() {
        obj.line(i + 1, raw)?;
    }
    obj.finish()
}

/// An OBJ text read a line at a time (what [`parse_obj`] and
/// [`read_obj_file`] share).
struct ObjReader<F: Real> {
    vertices: Vec<F::V3>,
    triangles: Vec<[u32; 3]>,
    face: Vec<u32>,
    /// The last line read.
    last: usize,
}

impl<F: Real> Default for ObjReader<F> {
    fn default() -> Self {
        ObjReader {
            vertices: Vec::new(),
            triangles: Vec::new(),
            face: Vec::new(),
            last: 0,
        }
    }
}

/// The error of a line over [`MAX_LINE`] bytes.
fn overlong(line: usize, len: usize) -> ObjError {
    ObjError {
        line,
        message: format!("the line is longer than the limit of {MAX_LINE} bytes (over {len} seen)"),
    }
}

impl<F: Real> ObjReader<F> {
    /// Reads line number `line` (from 1), `raw` without its line end.
    fn line(&mut self, line: usize, raw: &str) -> Result<(), ObjError> {
        self.last = line;
        let err = |message: String| ObjError { line, message };
        if raw.len() > MAX_LINE {
            return Err(overlong(line, raw.len()));
        }
        let precision = Precision::of::<F>();
        let (vertices, triangles, face) = (&mut self.vertices, &mut self.triangles, &mut self.face);
        let mut words = raw.split('#').next().unwrap_or("").split_whitespace();
        match words.next() {
            Some("v") => {
                let mut v = [F::ZERO; 3];
                for (k, x) in v.iter_mut().enumerate() {
                    let w = words
                        .next()
                        .ok_or_else(|| err(format!("a vertex needs 3 coordinates, found {k}")))?;
                    *x = precision
                        .parse_decimal(w)
                        .filter(|x| x.is_finite())
                        .map(F::from_f64)
                        .ok_or_else(|| err(format!("expected a finite number, found `{w}`")))?;
                }
                if vertices.len() >= u32::MAX as usize {
                    return Err(err("more than 2^32 - 1 vertices".into()));
                }
                vertices.push(F::V3::new(v[0], v[1], v[2]));
            }
            Some("f") => {
                face.clear();
                for w in words {
                    let index = w.split('/').next().unwrap_or("");
                    let k: i64 = index
                        .parse()
                        .map_err(|_| err(format!("expected a vertex index, found `{w}`")))?;
                    let n = vertices.len() as i64;
                    let resolved = if k > 0 { k - 1 } else { n + k };
                    if k == 0 || resolved < 0 || resolved >= n {
                        return Err(err(format!(
                            "vertex index {k} is out of range: {n} vertices so far"
                        )));
                    }
                    face.push(resolved as u32);
                }
                if face.len() < 3 {
                    return Err(err(format!(
                        "a face needs at least 3 vertices, found {}",
                        face.len()
                    )));
                }
                for k in 1..face.len() - 1 {
                    triangles.push([face[0], face[k], face[k + 1]]);
                }
                if triangles.len() > u32::MAX as usize {
                    return Err(err("more than 2^32 - 1 triangles".into()));
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The mesh read, or the error of a text without a face.
    fn finish(self) -> Result<MeshOf<F>, ObjError> {
        if self.triangles.is_empty() {
            return Err(ObjError {
                line: self.last.max(1),
                message: "the file ends without a face (`f` line): a mesh needs at least one"
                    .into(),
            });
        }
        Ok(MeshOf {
            vertices: self.vertices,
            triangles: self.triangles,
        })
    }
}

/// The largest OBJ file read unless the caller raises the limit: 256 MiB
/// (a mesh of several million triangles).
pub const DEFAULT_MAX_BYTES: u64 = 256 << 20;

/// Why a mesh file could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FileError {
    /// The file could not be opened or read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        message: String,
    },
    /// Not a regular file (a folder, a device, a pipe).
    #[error("{path}: not a regular file (a mesh is read from an OBJ file)")]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
    /// Larger than the limit.
    #[error(
        "{path}: {size} bytes, more than the limit of {limit} bytes (raise it with --max-mesh-bytes)"
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// More bytes than the limit came while reading (the size it states
    /// did not show it: a `/proc` file, a file that grows).
    #[error(
        "{path}: more than the limit of {limit} bytes given while reading (raise it with --max-mesh-bytes)"
    )]
    TooLargeRead {
        /// The file.
        path: PathBuf,
        /// The limit.
        limit: u64,
    },
    /// The file is not a valid OBJ mesh.
    #[error("{path}: {source}")]
    Obj {
        /// The file.
        path: PathBuf,
        /// What is wrong, and on which line.
        source: ObjError,
    },
}

impl FileError {
    /// The same error, naming the file as `path`.
    pub(crate) fn at(mut self, path: &Path) -> FileError {
        match &mut self {
            FileError::Io { path: p, .. }
            | FileError::NotAFile { path: p }
            | FileError::TooLarge { path: p, .. }
            | FileError::TooLargeRead { path: p, .. }
            | FileError::Obj { path: p, .. } => *p = path.to_path_buf(),
        }
        self
    }
}

/// What reads a file's bytes passes through: counted and hashed.
struct Hashing<R> {
    inner: R,
    hasher: sha2::Sha256,
    count: u64,
}

impl<R: std::io::Read> std::io::Read for Hashing<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        use sha2::Digest;
        let n = self.inner.read(buf)?;
        self.hasher.update(&buf[..n]);
        self.count += n as u64;
        Ok(n)
    }
}

/// Reads an OBJ file (see the module doc) a line at a time, in memory
/// bounded by the mesh it makes: `(mesh, the SHA-256 of the file's
/// bytes)`. A regular file whose size is over `limit` is refused before
/// reading; one that gives more bytes than `limit` while read (a `/proc`
/// file states 0) is refused when the limit is passed. Nothing is sized
/// from the size the file states.
pub fn read_obj_file<F: Real>(path: &Path, limit: u64) -> Result<(MeshOf<F>, String), FileError> {
    use sha2::Digest;
    use std::io::Read;
    let io = |e: std::io::Error| FileError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(FileError::NotAFile {
            path: path.to_path_buf(),
        });
    }
    if meta.len() > limit {
        return Err(FileError::TooLarge {
            path: path.to_path_buf(),
            size: meta.len(),
            limit,
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut r = std::io::BufReader::with_capacity(
        1 << 16,
        Hashing {
            inner: file.take(limit.saturating_add(1)),
            hasher: sha2::Sha256::new(),
            count: 0,
        },
    );
    let obj_err = |source| FileError::Obj {
        path: path.to_path_buf(),
        source,
    };
    let past_limit = |r: &std::io::BufReader<Hashing<_>>| {
        (r.get_ref().count > limit).then(|| FileError::TooLargeRead {
            path: path.to_path_buf(),
            limit,
        })
    };
    let mut obj = ObjReader::<F>::default();
    let (mut buf, mut skipping, mut line) = (Vec::new(), false, 0);
    loop {
        line += 1;
        let got = crate::files::read_line_bounded(&mut r, &mut buf, MAX_LINE, &mut skipping)
            .map_err(io)?;
        if let Some(e) = past_limit(&r) {
            return Err(e);
        }
        match got {
            Err(len) => return Err(obj_err(overlong(line, len))),
            Ok(false) => break,
            Ok(true) => {
                let mut bytes = buf.as_slice();
                if line == 1 {
                    bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
                }
                let bytes = bytes.strip_suffix(b"\r").unwrap_or(bytes);
                obj.line(line, &String::from_utf8_lossy(bytes))
                    .map_err(obj_err)?;
            }
        }
    }
    let mesh = obj.finish().map_err(obj_err)?;
    let digest = r.into_inner().hasher.finalize();
    Ok((mesh, hex(&digest)))
}

/// The SHA-256 of `bytes`, as 64 lowercase hex digits (a case's
/// `mesh_sha256`).
#[cfg(test)]
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    hex(&sha2::Sha256::digest(bytes))
}

/// Bytes as lowercase hex digits.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_reads_fans_negative_indices_and_slashed_forms() {
        let m =
            parse_obj::<f32>("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2//2 3/3/3 -1\n").unwrap();
        assert_eq!(m.triangles(), [[0, 1, 2], [0, 2, 3]]);
        assert!(parse_obj::<f32>("v 0 0 0\nf 1 2 3\n").is_err());
        assert!(parse_obj::<f32>("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 0\n").is_err());
    }

    #[test]
    fn obj_coordinates_round_once_in_the_meshs_precision() {
        let text = "v 1.000000059604644775390625001 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n";
        let m32 = parse_obj::<f32>(text).unwrap();
        assert_eq!(m32.vertices()[0].x, 1.0 + f32::EPSILON);
        let m64 = parse_obj::<f64>(text).unwrap();
        assert_eq!(m64.vertices()[0].x, 1.000_000_059_604_644_8_f64);
        assert!(parse_obj::<f32>("v 1e39 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n").is_err());
    }

    #[test]
    fn a_written_mesh_reads_back_bit_for_bit() {
        let m = MeshOf::<f32>::new(
            vec![
                glam::Vec3::new(0.1, -0.0, 1e-30),
                glam::Vec3::new(3e38, 1.0, 2.0),
                glam::Vec3::new(f32::from_bits(1), 0.5, 0.25),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        assert_eq!(parse_obj::<f32>(&m.to_obj()).unwrap(), m);
    }

    #[test]
    fn a_mesh_file_must_be_a_regular_file_within_the_limit() {
        let dir = std::env::temp_dir().join(format!("rayproof-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e = read_obj_file::<f32>(&dir, 1 << 20).unwrap_err();
        assert!(matches!(e, FileError::NotAFile { .. }), "{e}");
        #[cfg(unix)]
        {
            let e = read_obj_file::<f32>(Path::new("/dev/zero"), 1 << 20).unwrap_err();
            assert!(matches!(e, FileError::NotAFile { .. }), "{e}");
            assert!(e.to_string().contains("/dev/zero"), "{e}");
        }
        let file = dir.join("m.obj");
        std::fs::write(&file, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert!(read_obj_file::<f32>(&file, 1 << 20).is_ok());
        let e = read_obj_file::<f32>(&file, 10).unwrap_err();
        assert!(
            e.to_string().contains("more than the limit of 10 bytes"),
            "{e}"
        );
        let missing = read_obj_file::<f32>(&dir.join("none.obj"), 1 << 20).unwrap_err();
        assert!(missing.to_string().contains("none.obj"), "{missing}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_an_overlong_line_refused_by_both_readers() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let plain = parse_obj::<f32>(obj).unwrap();
        let marked = format!("\u{feff}{obj}");
        assert_eq!(parse_obj::<f32>(&marked).unwrap(), plain);
        assert_eq!(parse_obj_bytes::<f32>(marked.as_bytes()).unwrap(), plain);
        let dir = std::env::temp_dir().join(format!("rayproof-mesh-bom-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("bom.obj");
        std::fs::write(&file, &marked).unwrap();
        let (mesh, sha) = read_obj_file::<f32>(&file, 1 << 20).unwrap();
        assert_eq!(mesh, plain);
        assert_eq!(sha, sha256_hex(marked.as_bytes()));
        let fan = format!("{obj}f{}\n", " 1 2 3".repeat(MAX_LINE / 6 + 1));
        let e = parse_obj::<f32>(&fan).unwrap_err();
        assert_eq!(e.line, 5, "{e}");
        std::fs::write(&file, &fan).unwrap();
        let e = read_obj_file::<f32>(&file, 1 << 30)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 5: the line is longer than the limit"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sha256_is_the_standard_digest() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
