//! The closest hit over a mesh: what a renderer with a BVH answers.
//!
//! # What it decides
//!
//! A case names a triangle mesh and a ray (`docs/format.md`,
//! "Scenes"); the statement and the exact engine are
//! [`crate::query::closest_hit::engine`]'s: among the mesh's **closed** triangles (under
//! `cull`) that the ray meets at some `t` in the interval (closed, or
//! open at `tmin` under `tmin_open`), the least such `t`, and **every**
//! triangle attaining it (`prims`, ascending). `exact.location` is where
//! the hit lies on the first of `prims` (`interior`, `edge`, `vertex`),
//! `front_face` whether the ray meets its front face (`D · n < 0`,
//! `n = (b − a) × (c − a)`).
//!
//! # The case
//!
//! `mesh` is a path to a Wavefront OBJ file (relative to the case file's
//! folder; for standard input, the current folder; read as
//! [`crate::mesh`] says, regular files of at most the stated size)
//! or an inline `{"vertices": [[x, y, z], …], "triangles": [[i, j, k], …]}`
//! (0-based indices), in the case's precision. `mesh_sha256` (optional) is
//! the SHA-256 of the file's bytes: a file that differs is an error. A
//! triangle's index (`prim`) is its position after OBJ's fan split.
//!
//! # The forms
//!
//! What BVH renderers ship, in f32, over the same hierarchy as the exact
//! engine (so the comparison isolates the arithmetic):
//!
//! * `moller_trumbore`: boxes by the f32 slab test with a precomputed
//!   inverse ([`super::slab::fast`]), triangles by Möller–Trumbore
//!   ([`super::barycentric::moller_trumbore`]), the nearest by `t < best`.
//! * `watertight`: the same traversal, triangles by Woop et al.'s
//!   watertight test ([`super::barycentric::watertight`]).
//!
//! Each applies the conventions as a renderer does: under `cull: back` it
//! skips a triangle its f32 face test finds back-facing
//! (`super::triangle::front_face`), under `tmin_open` a hit at exactly
//! `t = tmin`. No error bound is stated for a closest hit in f32 (it would
//! have to bound every box the traversal rejects): the forms are not
//! certified.

pub mod bvh;
pub mod classes;
pub mod engine;
#[cfg(feature = "fuzz")]
pub(crate) mod fuzz;
pub mod wide;

use super::{Answer, Conventions, ExactVerdict, Form, Probe, Robust, RobustOf, Test};
use crate::arith::{Precision, Real};
use crate::fields::{CaseError, Fields};
use crate::geom::{Aabb, IntervalOf, RayOf};
use crate::mesh::MeshOf;
use engine::{ClosestHit, SceneOf};
use serde_json::{Map, Value};
use std::sync::Arc;

/// How a case names its mesh.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshSource {
    /// A file, as the case writes its path, and the SHA-256 the case
    /// states (checked when read).
    Path {
        /// The path as written.
        path: String,
        /// The case's `mesh_sha256`, if any.
        sha256: Option<String>,
    },
    /// Inline vertices and triangles.
    Inline,
}

/// A closest-hit query: a mesh (its scene, shared by every case naming
/// it) and a ray.
#[derive(Debug, Clone)]
pub struct InputOf<F: Real> {
    /// The mesh's scene.
    pub scene: Arc<SceneOf<F>>,
    /// How the case names the mesh.
    pub source: MeshSource,
    /// The ray.
    pub ray: RayOf<F>,
    /// The parameter interval searched.
    pub interval: IntervalOf<F>,
}

/// An f32 closest-hit query.
pub type Input = InputOf<f32>;

impl<F: Real> PartialEq for InputOf<F> {
    fn eq(&self, other: &Self) -> bool {
        self.source == other.source
            && self.ray == other.ray
            && self.interval == other.interval
            && (Arc::ptr_eq(&self.scene, &other.scene) || self.scene.mesh() == other.scene.mesh())
    }
}

impl<F: Real> InputOf<F> {
    /// The query of `ray` against the inline mesh of `scene`.
    pub fn inline(scene: Arc<SceneOf<F>>, ray: RayOf<F>, interval: IntervalOf<F>) -> Self {
        InputOf {
            scene,
            source: MeshSource::Inline,
            ray,
            interval,
        }
    }

    /// The exact closest hit.
    pub fn closest_hit(&self, c: &Conventions) -> ClosestHit {
        self.scene.closest_hit(&self.ray, &self.interval, c)
    }
}

/// Decides a closest-hit query.
pub struct ClosestHitTest;

/// The verdict of an exact closest hit.
fn verdict(h: ClosestHit) -> ExactVerdict {
    ExactVerdict {
        hit: h.hit,
        t: h.t,
        location: h.location,
        front_face: h.front_face,
        prims: Some(h.prims),
        ..ExactVerdict::default()
    }
}

/// Reads the `mesh` field (and `mesh_sha256`).
fn read_mesh<F: Real>(f: &Fields) -> Result<(Arc<SceneOf<F>>, MeshSource), CaseError> {
    let v = f.get("mesh")?;
    let sha = f.str_in("mesh_sha256", "64 hex digits")?;
    if let Some(path) = v.as_str() {
        let full = f.context().base.join(path);
        let loaded =
            crate::query::closest_hit::engine::load::<F>(&full, f.context().max_mesh_bytes)
                .map_err(|e| CaseError::Mesh(format!("mesh {path:?}: {e}")))?;
        if let Some(want) = sha
            && !want.eq_ignore_ascii_case(&loaded.sha256)
        {
            return Err(CaseError::Mesh(format!(
                "mesh {path:?}: its SHA-256 is {}, but the case's mesh_sha256 is {want}",
                loaded.sha256
            )));
        }
        return Ok((
            loaded.scene,
            MeshSource::Path {
                path: path.to_string(),
                sha256: sha.map(str::to_string),
            },
        ));
    }
    if sha.is_some() {
        return Err(CaseError::NotApplicable {
            field: "mesh_sha256".into(),
            query: "closest_hit case with an inline mesh".into(),
        });
    }
    let mut prefix = String::new();
    let m = f.object(
        "mesh",
        "a path to an OBJ file, or an object {\"vertices\", \"triangles\"}",
        &mut prefix,
    )?;
    let vertices = m.points3::<F>("vertices")?;
    let triangles = read_indices(&m)?;
    let mesh =
        MeshOf::new(vertices, triangles).map_err(|e| CaseError::Mesh(format!("mesh: {e}")))?;
    Ok((Arc::new(SceneOf::new(mesh)), MeshSource::Inline))
}

/// An inline mesh's `triangles`: arrays of three vertex indices.
fn read_indices(m: &Fields) -> Result<Vec<[u32; 3]>, CaseError> {
    use crate::json::Raw;
    let v = m.get("triangles")?;
    let Raw::Arr(items) = v else {
        return Err(m.shape("triangles", "an array of [i, j, k] index triples", v));
    };
    items
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let bad = || CaseError::Shape {
                field: format!("{}[{k}]", m.path("triangles")),
                expected: "three vertex indices (integers from 0)".into(),
                found: t.to_string().chars().take(40).collect(),
            };
            let Raw::Arr(ijk) = t else { return Err(bad()) };
            if ijk.len() != 3 {
                return Err(bad());
            }
            let mut out = [0u32; 3];
            for (o, x) in out.iter_mut().zip(ijk) {
                *o = match x {
                    Raw::Num(n) => n.parse::<u32>().map_err(|_| bad())?,
                    _ => return Err(bad()),
                };
            }
            Ok(out)
        })
        .collect()
}

/// The `mesh` field as a case writes it.
fn write_mesh<F: Real>(i: &InputOf<F>, m: &mut Map<String, Value>) {
    match &i.source {
        MeshSource::Path { path, sha256 } => {
            m.insert("mesh".into(), Value::String(path.clone()));
            if let Some(s) = sha256 {
                m.insert("mesh_sha256".into(), Value::String(s.clone()));
            }
        }
        MeshSource::Inline => {
            let mesh = i.scene.mesh();
            let mut o = Map::new();
            o.insert(
                "vertices".into(),
                crate::fields::points3_value::<F>(mesh.vertices()),
            );
            o.insert(
                "triangles".into(),
                Value::Array(
                    mesh.triangles()
                        .iter()
                        .map(|t| Value::Array(t.iter().map(|&k| Value::from(k)).collect()))
                        .collect(),
                ),
            );
            m.insert("mesh".into(), Value::Object(o));
        }
    }
}

/// The f32 hierarchy traversal of the forms: boxes by the f32 slab test
/// with a precomputed inverse, each leaf's triangles by `hit`, the nearest
/// by `t < best` (the first found wins a tie), the conventions applied as
/// a renderer applies them.
fn f32_closest(
    i: &Input,
    c: &Conventions,
    hit: fn(&super::TriangleInput) -> Option<f32>,
) -> Answer {
    let tmin = i.interval.tmin();
    let mut best: Option<(f32, u32)> = None;
    // One input, its triangle replaced: the form's own interval test keeps
    // `t` in `[tmin, tmax]`, the nearest is kept below.
    let mut input = super::TriangleInput {
        ray: i.ray,
        interval: i.interval,
        triangle: crate::geom::Triangle::from_finite([glam::Vec3::ZERO; 3]),
    };
    let mut test = |tri: [glam::Vec3; 3], prim: u32| -> Option<f32> {
        input.triangle = crate::geom::Triangle::from_finite(tri);
        if c.cull == super::Cull::Back && !super::triangle::front_face(&input).0 {
            return None;
        }
        let t = hit(&input)?;
        if c.tmin_open && t == tmin {
            return None;
        }
        if best.is_none_or(|(b, _)| t < b) {
            best = Some((t, prim));
        }
        Some(t)
    };
    let scene = &i.scene;
    {
        let fast = super::slab::FastRay::new(&i.ray, &i.interval);
        let tris = scene.bvh().leaf_triangles();
        let best_t = std::cell::Cell::new(i.interval.tmax());
        scene.bvh().traverse(
            |node| {
                let aabb = Aabb::from_finite(node.min.into(), node.max.into());
                let ray = super::slab::FastRay {
                    tmax: best_t.get(),
                    ..fast
                };
                super::slab::fast(&ray, &aabb).map(|h| f64::from(h.tnear))
            },
            |first, count| {
                for (k, &tri) in tris.iter().enumerate().skip(first).take(count) {
                    if let Some(t) = test(tri, scene.bvh().prim(k))
                        && t < best_t.get()
                    {
                        best_t.set(t);
                    }
                }
            },
        );
    }
    match best {
        Some((t, prim)) => Answer {
            prim: Some(prim),
            ..Answer::hit_at(Some(t))
        },
        None => Answer::hit_at(None::<f32>),
    }
}

impl Test for ClosestHitTest {
    type Input<F: Real> = InputOf<F>;
    const NAME: &'static str = "closest_hit";
    const CONVENTIONS: &'static [super::Convention] = super::TRIANGLE_CONVENTIONS;
    fn map<F: Real, G: Real>(
        i: &InputOf<F>,
        pos: &dyn Fn(F) -> G,
        dir: &dyn Fn(F) -> G,
    ) -> Option<InputOf<G>> {
        Some(InputOf {
            scene: Arc::new(SceneOf::new(i.scene.mesh().map(pos)?)),
            source: MeshSource::Inline,
            ray: super::map_ray(&i.ray, pos, dir)?,
            interval: super::map_interval(&i.interval)?,
        })
    }
    fn probe<F: Real>(i: &InputOf<F>) -> Probe<F> {
        super::ray_probe(&i.ray, &i.interval)
    }
    fn with_probe<F: Real>(i: &InputOf<F>, p: Probe<F>) -> Option<InputOf<F>> {
        match p {
            Probe::Ray(ray, interval) => Some(InputOf {
                ray,
                interval,
                ..i.clone()
            }),
            Probe::Point(_) => None,
        }
    }
    fn exact<F: Real>(i: &InputOf<F>, c: &Conventions) -> ExactVerdict {
        verdict(i.closest_hit(c))
    }
    fn robust(i: &Input, c: &Conventions) -> Robust {
        Self::exact(i, c).rounded::<f32>()
    }
    fn robust64(i: &Input, c: &Conventions) -> RobustOf<f64> {
        Self::exact(i, c).rounded::<f64>()
    }
    #[cfg(feature = "rug")]
    fn reference<F: Real>(i: &InputOf<F>, c: &Conventions) -> ExactVerdict {
        verdict(crate::query::closest_hit::engine::reference(
            i.scene.mesh(),
            &i.ray,
            &i.interval,
            c,
        ))
    }
    fn forms() -> &'static [Form<Input>] {
        const FORMS: &[Form<Input>] = &[
            Form::new(
                "moller_trumbore",
                Precision::F32,
                |i| {
                    f32_closest(
                        i,
                        &Conventions::default(),
                        super::barycentric::moller_trumbore,
                    )
                },
                super::no_bound,
            )
            .with_conventions(|i, c| f32_closest(i, c, super::barycentric::moller_trumbore)),
            Form::new(
                "watertight",
                Precision::F32,
                |i| f32_closest(i, &Conventions::default(), super::barycentric::watertight),
                super::no_bound,
            )
            .with_conventions(|i, c| f32_closest(i, c, super::barycentric::watertight)),
        ];
        FORMS
    }
    fn agrees(i: &Input, a: &Answer, r: &Robust, c: &Conventions) -> bool {
        if a.hit != r.hit {
            return false;
        }
        match (a.hit, a.prim) {
            (true, Some(p)) if Some(p) != r.prim => {
                // Another prim than the first at the closest t: right only
                // if the ray meets it at that same exact t.
                let closest = i.closest_hit(c);
                closest.prims.contains(&p)
            }
            _ => true,
        }
    }
    fn scale<F: Real>(i: &InputOf<F>) -> f64 {
        let o = crate::arith::real::v3_f64::<F>(i.ray.origin());
        o.iter().fold(i.scene.max_abs(), |m, x| m.max(x.abs()))
    }
}

impl super::CaseFields for ClosestHitTest {
    const FIELDS: &'static [&'static str] = &["ray", "tmin", "tmax", "mesh", "mesh_sha256"];
    fn read<F: Real>(f: &Fields) -> Result<InputOf<F>, CaseError> {
        let (scene, source) = read_mesh::<F>(f)?;
        Ok(InputOf {
            scene,
            source,
            ray: f.ray()?,
            interval: f.interval()?,
        })
    }
    fn write<F: Real>(i: &InputOf<F>, m: &mut Map<String, Value>) {
        crate::fields::ray_fields(m, &i.ray, &i.interval);
        write_mesh(i, m);
    }
}

impl super::Classes for ClosestHitTest {
    // No map: a map varies one primitive's inputs, and its cells say hit
    // or miss, not which triangle; a mesh's failures are drawn by
    // `judge --report` instead.
    fn classes() -> &'static [crate::classes::Class<Input>] {
        classes::CLASSES
    }
    const F64_BASES: &'static [(&'static str, &'static str)] = &[
        ("near_boundary_f64", "mesh_vertex"),
        ("far_offset_f64", "mesh_edge"),
        ("huge_tiny_f64", "random"),
    ];
}

impl super::Oracles for ClosestHitTest {
    #[cfg(feature = "rug")]
    fn oracle_checks(i: &Input, reference: &ExactVerdict, _: bool) -> Vec<String> {
        let mut problems = Vec::new();
        for c in crate::verdict::CHECKED_CONVENTIONS {
            let engine = i.closest_hit(&c);
            let brute = crate::query::closest_hit::engine::brute_force(
                i.scene.mesh(),
                &i.ray,
                &i.interval,
                &c,
            );
            if engine != brute {
                problems.push(format!(
                    "the exact engine ({engine:?}) != the exact brute force ({brute:?}) under {c:?}"
                ));
            }
        }
        let engine = verdict(i.closest_hit(&Conventions::default()));
        if engine != *reference {
            problems.push(format!(
                "the exact engine ({engine:?}) != the rug reference ({reference:?})"
            ));
        }
        problems
    }
    #[cfg(feature = "rug")]
    fn margin(i: &Input) -> f64 {
        classes::margin(i)
    }
    #[cfg(feature = "rug")]
    fn reference_and_margin(i: &Input, _: &Robust) -> (Robust, f64) {
        let (hit, margin) = classes::reference_and_margin(i);
        (verdict(hit).rounded(), margin)
    }
}

impl super::FuzzInput for ClosestHitTest {
    #[cfg(feature = "fuzz")]
    fn fuzz_input(u: &mut arbitrary::Unstructured<'_>) -> arbitrary::Result<Option<(Input, bool)>> {
        use arbitrary::Arbitrary;
        Ok(fuzz::input(fuzz::MeshFuzz::arbitrary(u)?).map(|i| (i, false)))
    }
}

impl ClosestHitTest {
    /// A claimed triangle: whether the ray meets it at the exact verdict's
    /// `t` (one of `prims`), farther, or not at all (and then whether it
    /// shares a vertex with the closest triangles).
    pub(crate) fn claimed_prim<F: Real>(
        i: &InputOf<F>,
        prim: super::ClaimedPrim,
        c: &Conventions,
        exact: &ExactVerdict,
    ) -> Result<super::PrimIs, crate::verdict::ClaimError> {
        let n = i.scene.mesh().len();
        let closest = exact.prims.as_deref().unwrap_or(&[]);
        let p = match prim {
            super::ClaimedPrim::Index(prim) => u32::try_from(prim)
                .ok()
                .filter(|&p| (p as usize) < n)
                .ok_or(crate::verdict::ClaimError::NoSuchPrim { prim, count: n })?,
            super::ClaimedPrim::Vertices(v) => {
                let nv = i.scene.mesh().vertices().len();
                let index = |k: u64| {
                    u32::try_from(k).ok().filter(|&k| (k as usize) < nv).ok_or(
                        crate::verdict::ClaimError::NoSuchVertex {
                            vertex: k,
                            count: nv,
                        },
                    )
                };
                let found = i
                    .scene
                    .prims_with_vertices([index(v[0])?, index(v[1])?, index(v[2])?]);
                // Two triangles on the same three vertices: the claim names
                // whichever of them is closest, if one is.
                *found
                    .iter()
                    .find(|p| closest.contains(p))
                    .or(found.first())
                    .ok_or(crate::verdict::ClaimError::NoTriangle(v))?
            }
        };
        if closest.contains(&p) {
            return Ok(super::PrimIs::Among);
        }
        Ok(match i.scene.triangle_hit(p, &i.ray, &i.interval, c) {
            Some((r, _)) if r.hit => super::PrimIs::Farther,
            _ => {
                let mesh = i.scene.mesh();
                let corners = mesh.triangle(p);
                let shares = closest
                    .iter()
                    .any(|&q| mesh.triangle(q).iter().any(|v| corners.contains(v)));
                if shares {
                    super::PrimIs::Neighbour
                } else {
                    super::PrimIs::Missed
                }
            }
        })
    }
    /// The kind of the hole a missed exact hit leaves: the triangles at the
    /// closest point, seen along the ray.
    pub(crate) fn hole<F: Real>(
        i: &InputOf<F>,
        exact: &ExactVerdict,
    ) -> Option<super::triangle::HoleKind> {
        let prims = exact.prims.as_ref().filter(|_| exact.hit)?;
        let ray = (
            crate::arith::real::v3_f64::<F>(i.ray.origin()),
            crate::arith::real::v3_f64::<F>(i.ray.dir()),
        );
        Some(super::triangle::hole_kind(ray, &i.scene.vertices_of(prims)))
    }
    /// The mesh an input's ray is cast into, when it names one by path:
    /// what `judge --report` draws failures on.
    pub(crate) fn scene(i: &Input) -> Option<(Arc<SceneOf<f32>>, String)> {
        match &i.source {
            MeshSource::Path { path, .. } => Some((i.scene.clone(), path.clone())),
            MeshSource::Inline => None,
        }
    }
}
