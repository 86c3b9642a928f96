//! A Wavefront OBJ reader: the vertices and faces of a triangle mesh.
//!
//! Reads `v x y z [w]` and `f i j k …` lines; a face index may be written
//! `i`, `i/t`, `i//n` or `i/t/n` (only `i` is used) and may be negative
//! (relative to the end of the vertex list so far). A face of more than
//! three vertices is split into a fan `(0, k, k+1)`. Every other line (`vn`,
//! `vt`, `g`, `o`, `s`, `usemtl`, `mtllib`, comments) is ignored.
//!
//! A file without a face is refused: it is no mesh, and most likely not an
//! OBJ file at all. Files are read as bytes ([`parse_obj_bytes`]), so that
//! text in another encoding in a comment or a group name does not reject
//! the mesh; a malformed `v` or `f` line is an error naming its line.
//!
//! ```
//! use rayproof::render::obj::{parse_obj, parse_obj_bytes};
//! let mesh = parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
//! assert_eq!(mesh.triangles, [[0, 1, 2], [0, 2, 3]]);
//! assert_eq!(parse_obj("v 0 0\n").unwrap_err().line, 1);
//! assert_eq!(parse_obj("# a comment\nv 0 0 0\n").unwrap_err().to_string(),
//!     "line 2: the file ends without a face (`f` line): a mesh needs at least one");
//! // Latin-1 in a comment is not an error.
//! assert!(parse_obj_bytes(b"# caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").is_ok());
//! ```

use thiserror::Error;

/// A mesh: vertex positions and triangles as indices into them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<[f32; 3]>,
    /// Triangles, each three indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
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
pub fn parse_obj_bytes(bytes: &[u8]) -> Result<Mesh, ObjError> {
    parse_obj(&String::from_utf8_lossy(bytes))
}

/// Parses OBJ text.
pub fn parse_obj(text: &str) -> Result<Mesh, ObjError> {
    let mut mesh = Mesh::default();
    let mut face: Vec<u32> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let err = |message: String| ObjError { line, message };
        let mut words = raw.split('#').next().unwrap_or("").split_whitespace();
        match words.next() {
            Some("v") => {
                let mut v = [0.0f32; 3];
                for (k, x) in v.iter_mut().enumerate() {
                    let w = words
                        .next()
                        .ok_or_else(|| err(format!("a vertex needs 3 coordinates, found {k}")))?;
                    *x = w
                        .parse::<f32>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| err(format!("expected a finite number, found `{w}`")))?;
                }
                mesh.vertices.push(v);
            }
            Some("f") => {
                face.clear();
                for w in words {
                    let index = w.split('/').next().unwrap_or("");
                    let k: i64 = index
                        .parse()
                        .map_err(|_| err(format!("expected a vertex index, found `{w}`")))?;
                    let n = mesh.vertices.len() as i64;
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
                    mesh.triangles.push([face[0], face[k], face[k + 1]]);
                }
            }
            _ => {}
        }
    }
    if mesh.triangles.is_empty() {
        return Err(ObjError {
            line: text.lines().count().max(1),
            message: "the file ends without a face (`f` line): a mesh needs at least one".into(),
        });
    }
    Ok(mesh)
}
