//! The closest_hit test's fuzz input (feature `fuzz`): a small mesh that shares edges and a ray aimed at its vertices and edges, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;
use glam::Vec3;

/// Where a ray is aimed at a mesh.
#[derive(arbitrary::Arbitrary, Debug, Clone, Copy)]
pub enum MeshAim {
    /// A vertex (its index modulo the count).
    Vertex(u8),
    /// A point `k/8` of the way along edge `e` of triangle `t`: on a shared
    /// edge, exactly between two triangles.
    Edge(u8, u8, u8),
    /// Anywhere.
    Free(P3),
}

/// The `closest_hit` target's input: a small mesh whose triangles index a
/// few vertices (so they share vertices and edges), and a ray aimed at a
/// vertex or an edge point of it, finished and nudged as the other targets'.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct MeshFuzz {
    vertices: Vec<P3>,
    triangles: Vec<(u8, u8, u8)>,
    origin: P3,
    aim: MeshAim,
    finish: Finish,
    span: Span,
}

/// At most this many vertices and triangles: the brute force and the rug
/// reference are linear in the triangles, and small meshes share edges.
pub(crate) const MESH_MAX: usize = 12;

/// The input built from the structured bytes; `None` when it is invalid
/// (a typed error, which is the right answer) or unusable.
pub(crate) fn input(m: MeshFuzz) -> Option<super::Input> {
    use super::engine::Scene;
    use super::{InputOf, MeshSource};
    use crate::mesh::Mesh;
    let vertices: Vec<Vec3> = m
        .vertices
        .iter()
        .take(MESH_MAX)
        .map(|p| p.value())
        .collect();
    let n = vertices.len();
    if n < 3 {
        return None;
    }
    let index = |i: u8| u32::from(i) % n as u32;
    let triangles: Vec<[u32; 3]> = m
        .triangles
        .iter()
        .take(MESH_MAX)
        .map(|&(a, b, c)| [index(a), index(b), index(c)])
        .collect();
    let aim = match m.aim {
        MeshAim::Vertex(i) => vertices[index(i) as usize],
        MeshAim::Edge(t, e, k) => {
            let tri = triangles.get(usize::from(t) % triangles.len().max(1))?;
            let (a, b) = (
                vertices[tri[usize::from(e) % 3] as usize],
                vertices[tri[(usize::from(e) + 1) % 3] as usize],
            );
            a + (b - a) * (f32::from(k % 9) / 8.0)
        }
        MeshAim::Free(p) => p.value(),
    };
    let mesh = Mesh::new(vertices, triangles).ok()?;
    Some(InputOf {
        scene: std::sync::Arc::new(Scene::new(mesh)),
        source: MeshSource::Inline,
        ray: aimed(m.origin.value(), aim, m.finish)?,
        interval: m.span.value()?,
    })
}
