//! The closest hit over a triangle mesh, decided exactly: what a renderer
//! with a BVH answers, and the oracle that judges it.
//!
//! A [`SceneOf`] is a mesh and its hierarchy, built once and queried many
//! times ([`SceneOf::closest_hit`]). The statement: among the mesh's
//! **closed** triangles (two-sided unless `cull: back`, which keeps only
//! those whose front face the ray meets, `D · n < 0` with
//! `n = (b − a) × (c − a)`), those the ray meets at some `t` in the
//! interval (`[tmin, tmax]`, or `(tmin, tmax]` under `tmin_open`); the
//! closest hit is the least such `t`, and `prims` lists **every**
//! triangle that attains it, in ascending order (more than one where the
//! ray meets a shared edge or vertex, or triangles that overlap). A
//! degenerate (zero-area) triangle is never hit, as for the single
//! triangle tests.
//!
//! # Why the engine is exact
//!
//! * **No subtree holding a hit is skipped.** A node's box holds its
//!   triangles exactly ([`super::bvh`]), and the box test is conservative
//!   ([`super::wide::WideRay`], four boxes at once): it may
//!   visit a box the ray misses, never reject one it meets within the
//!   interval searched.
//! * **Each triangle is decided exactly**, by the robust form of the
//!   triangle tests ([`crate::query::triangle`]: an f64 filter, an exact
//!   integer stage where the filter cannot decide), with `t` correctly
//!   rounded to f64; a leaf's triangles at once, by its batch form
//!   ([`crate::query::triangle::batch`], lane by lane the same verdicts).
//! * **The nearest `t` is chosen by exact comparison, ties kept.**
//!   Correct rounding is monotone, so a rounded `t` strictly below another
//!   means the exact one is strictly below; where two round alike, their
//!   exact fractions are compared. The interval searched shrinks to
//!   `[tmin, next_up(t̃)]` as hits are found (`t̃` the best rounded `t`):
//!   it still holds the exact best `t`, so a tie found later is kept.
//!
//! [`brute_force`] decides the same statement without the hierarchy (every
//! triangle, the same exact comparisons); the rug reference
//! ([`reference()`], feature `rug`) decides it with Cramer's rule over
//! rationals, triangle by triangle: the independent oracle the engine is
//! checked against in the tests and the fuzz target.
//!
//! ```
//! use rayproof::query::closest_hit::engine::Scene;
//! use rayproof::mesh::Mesh;
//! use rayproof::geom::{Interval, Ray};
//! use rayproof::query::Conventions;
//! use glam::Vec3;
//! // Two triangles sharing the edge x + y = 1 of the unit square.
//! let mesh = Mesh::new(
//!     vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0)],
//!     vec![[0, 1, 2], [1, 3, 2]],
//! ).unwrap();
//! let scene = Scene::new(mesh);
//! let through_edge = Ray::new(Vec3::new(0.5, 0.5, -1.0), Vec3::Z).unwrap();
//! let hit = scene.closest_hit(&through_edge, &Interval::default(), &Conventions::default());
//! assert_eq!(hit.prims, [0, 1]);
//! assert_eq!(hit.t.unwrap().to_string(), "1/1");
//! ```

use super::bvh::BvhOf;
use super::wide::{Wide, WideRay};
use crate::arith::real::v3_f64;
use crate::arith::{Fraction, Real};
use crate::geom::{IntervalOf, RayOf};
use crate::mesh::{self, MeshOf};
use crate::query::triangle::batch::TriangleRay;
use crate::query::triangle::{self, Coords as TriangleCoords};
use crate::query::{Conventions, Cull, Location, RobustOf};
use std::any::Any;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, LazyLock, Mutex, OnceLock, RwLock};
use std::time::SystemTime;

/// A mesh and its hierarchy.
#[derive(Debug, Clone)]
pub struct SceneOf<F: Real> {
    mesh: MeshOf<F>,
    /// The hierarchy collapsed to four-wide nodes, which the engine walks.
    wide: Wide,
    bvh: BvhOf<F>,
    max_abs: f64,
    /// The triangles by their vertex indices (sorted), built on the first
    /// claim that names a triangle by its vertices.
    by_vertices: std::sync::OnceLock<std::collections::HashMap<[u32; 3], Vec<u32>>>,
}

/// A scene of an f32 mesh.
pub type Scene = SceneOf<f32>;

/// The exact closest hit of a ray.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClosestHit {
    /// Whether any triangle is hit.
    pub hit: bool,
    /// The exact `t` of the closest hit, reduced.
    pub t: Option<Fraction>,
    /// Every triangle hit at that `t`, ascending.
    pub prims: Vec<u32>,
    /// Where the hit lies on the first of `prims`: `interior`, `edge` or
    /// `vertex`.
    pub location: Option<Location>,
    /// Whether the ray meets the first of `prims` on its front face.
    pub front_face: Option<bool>,
}

/// The closest hit with its `t` correctly rounded to a precision `P`,
/// not exact: what a renderer shading the hit needs
/// ([`SceneOf::closest_hit_rounded`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundedHit<P> {
    /// The lowest index among the triangles hit at the closest `t` (the
    /// first of [`ClosestHit::prims`]).
    pub prim: u32,
    /// The exact closest `t`, correctly rounded to `P`.
    pub t: P,
    /// Where the hit lies on that triangle.
    pub location: Option<Location>,
    /// Whether the ray meets that triangle on its front face.
    pub front_face: Option<bool>,
}

/// The work of one closest-hit query.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Work {
    /// Boxes tested (the occupied lanes of each wide node visited).
    pub nodes: u64,
    /// Triangles decided.
    pub triangles: u64,
}

/// One triangle's exact decision, as the engine keeps it: its robust
/// verdict with `t` correctly rounded to `P` (the mesh's precision in
/// the traversal, f64 in the brute force).
#[derive(Debug, Clone)]
struct Candidate<P> {
    prim: u32,
    robust: RobustOf<P>,
    query: TriangleCoords,
    fraction: Option<Fraction>,
}

impl<P> Candidate<P> {
    fn fraction(&mut self) -> &Fraction {
        if self.fraction.is_none() {
            self.fraction = Some(exact_t(&self.query));
        }
        self.fraction.as_ref().expect("just set")
    }
}

/// The exact `t` of a triangle the exact verdict hits.
fn exact_t(q: &TriangleCoords) -> Fraction {
    triangle::robust_with_fraction::<f64>(q)
        .and_then(|(_, t)| t)
        .unwrap_or_else(|| fallback_t(q))
}

#[cfg(feature = "rug")]
fn fallback_t(q: &TriangleCoords) -> Fraction {
    reference_triangle(q).t.expect("a hit has a t")
}

#[cfg(not(feature = "rug"))]
fn fallback_t(_: &TriangleCoords) -> Fraction {
    panic!("f64 inputs beyond the exact stage's widths need the rug feature")
}

/// The exact decision of one triangle under the conventions.
fn decide(q: &TriangleCoords, c: &Conventions) -> Option<(RobustOf<f64>, Option<Fraction>)> {
    let r = triangle::robust::<f64>(q).unwrap_or_else(|| fallback_robust(q));
    decided(q, r, c)
}

/// [`decide`] from the robust verdict `r` of `q` (the scalar form's, or
/// a batch lane's, which is the same).
fn decided<P: Real>(
    q: &TriangleCoords,
    r: RobustOf<P>,
    c: &Conventions,
) -> Option<(RobustOf<P>, Option<Fraction>)> {
    if !r.hit {
        return None;
    }
    if c.tmin_open && r.t.map(P::to_f64) == Some(q.tmin) {
        // Rounds to tmin: the exact t decides.
        let t = exact_t(q);
        if t.cmp_float(q.tmin) == Ordering::Equal {
            return None;
        }
        return Some((r, Some(t)));
    }
    Some((r, None))
}

#[cfg(feature = "rug")]
fn fallback_robust(q: &TriangleCoords) -> RobustOf<f64> {
    reference_triangle(q).rounded::<f64>()
}

#[cfg(not(feature = "rug"))]
fn fallback_robust(_: &TriangleCoords) -> RobustOf<f64> {
    panic!("f64 inputs beyond the exact stage's widths need the rug feature")
}

/// The rug reference of one triangle query (Cramer's rule over rationals).
#[cfg(feature = "rug")]
fn reference_triangle(q: &TriangleCoords) -> crate::query::ExactVerdict {
    use glam::DVec3;
    let input = crate::query::TriangleInputOf::<f64> {
        ray: RayOf::new(DVec3::from(q.origin), DVec3::from(q.dir)).expect("a valid ray"),
        interval: IntervalOf::new(q.tmin, q.tmax).expect("a valid interval"),
        triangle: crate::geom::TriangleOf::new(
            DVec3::from(q.vertices[0]),
            DVec3::from(q.vertices[1]),
            DVec3::from(q.vertices[2]),
        )
        .expect("finite vertices"),
    };
    crate::query::barycentric::reference_of(&input, q.cull)
}

/// Keeps the candidates attaining the least exact `t`, each `t` rounded
/// to `P`: rounding is monotone, so of two rounded `t`s the smaller
/// belongs to the smaller exact `t`, and only equal ones need the exact
/// `t`s compared. The first is held inline (most rays have one), the ties
/// beside it.
struct Nearest<P> {
    first: Option<Candidate<P>>,
    ties: Vec<Candidate<P>>,
}

impl<P> Default for Nearest<P> {
    fn default() -> Self {
        Nearest {
            first: None,
            ties: Vec::new(),
        }
    }
}

impl<P: Real> Nearest<P> {
    /// The rounded `t` of the best so far.
    fn t(&self) -> Option<P> {
        self.first.as_ref().and_then(|c| c.robust.t)
    }

    fn offer(&mut self, mut c: Candidate<P>) {
        let Some(first) = self.first.as_mut() else {
            self.first = Some(c);
            return;
        };
        let t = c.robust.t.expect("a hit has a t");
        let best = first.robust.t.expect("a hit has a t");
        let order = match t.partial_cmp(&best) {
            Some(Ordering::Equal) | None => c.fraction().cmp(first.fraction()),
            Some(o) => o,
        };
        match order {
            Ordering::Less => {
                *first = c;
                self.ties.clear();
            }
            Ordering::Equal => self.ties.push(c),
            Ordering::Greater => {}
        }
    }

    /// Every candidate kept, the first first.
    fn all(self) -> Vec<Candidate<P>> {
        let mut all = Vec::with_capacity(1 + self.ties.len());
        all.extend(self.first);
        all.extend(self.ties);
        all
    }

    /// The closest hit with `t` rounded to `Q`. The kept `t` is the exact
    /// one correctly rounded to `P`: it is the answer when `Q` is `P`. A
    /// coarser `Q`: the kept `t` is within half a `P` ulp of the exact
    /// one, an enclosure that rounds to one `Q` unless it holds a rounding
    /// midpoint of `Q` (rare: the exact `t` within about a `P` ulp of
    /// one), and only then is the exact `t` computed (double rounding
    /// could be wrong there). A finer `Q`: from the exact `t`.
    fn rounded<Q: Real>(&mut self) -> Option<RoundedHit<Q>> {
        let first = self.first.as_mut()?;
        let c = match self.ties.iter_mut().min_by_key(|c| c.prim) {
            Some(tie) if tie.prim < first.prim => tie,
            _ => first,
        };
        let kept = c.robust.t.expect("a hit has a t");
        let t = if Q::PRECISION == P::PRECISION {
            Q::from_f64(kept.to_f64())
        } else if Q::PRECISION < P::PRECISION {
            let tp = kept.to_f64();
            let half_ulp = (kept.next_up().to_f64() - tp).max(tp - kept.next_down().to_f64()) / 2.0;
            crate::arith::certain_round::<Q>(tp, half_ulp)
                .unwrap_or_else(|| c.fraction().round::<Q>())
        } else {
            c.fraction().round::<Q>()
        };
        Some(RoundedHit {
            prim: c.prim,
            t,
            location: c.robust.location,
            front_face: c.robust.front_face,
        })
    }

    fn finish(self) -> ClosestHit {
        let mut best = self.all();
        if best.is_empty() {
            return ClosestHit::default();
        }
        best.sort_by_key(|c| c.prim);
        best.dedup_by_key(|c| c.prim);
        let t = best[0].fraction().clone();
        let first = &best[0];
        ClosestHit {
            hit: true,
            t: Some(t),
            location: first.robust.location,
            front_face: first.robust.front_face,
            prims: best.iter().map(|c| c.prim).collect(),
        }
    }
}

impl<F: Real> SceneOf<F> {
    /// The scene of `mesh`: its hierarchy built once.
    pub fn new(mesh: MeshOf<F>) -> SceneOf<F> {
        let bvh = BvhOf::build(&mesh);
        let wide = Wide::of(&bvh);
        let max_abs = mesh.max_abs();
        SceneOf {
            mesh,
            wide,
            bvh,
            max_abs,
            by_vertices: std::sync::OnceLock::new(),
        }
    }

    /// The triangles whose three vertex indices are `vertices`, in any
    /// order (a claim from a BVH that renumbers its triangles), in index
    /// order; empty when none is.
    pub(crate) fn prims_with_vertices(&self, mut vertices: [u32; 3]) -> &[u32] {
        let index = self.by_vertices.get_or_init(|| {
            let mut m = std::collections::HashMap::<[u32; 3], Vec<u32>>::new();
            for (p, t) in self.mesh.triangles().iter().enumerate() {
                let mut key = *t;
                key.sort_unstable();
                m.entry(key).or_default().push(p as u32);
            }
            m
        });
        vertices.sort_unstable();
        index.get(&vertices).map_or(&[], Vec::as_slice)
    }

    /// The mesh.
    pub fn mesh(&self) -> &MeshOf<F> {
        &self.mesh
    }

    /// The hierarchy.
    pub(crate) fn bvh(&self) -> &BvhOf<F> {
        &self.bvh
    }

    /// The largest absolute vertex coordinate (the scale `t` errors are
    /// measured against).
    pub(crate) fn max_abs(&self) -> f64 {
        self.max_abs
    }

    /// Bytes held by the mesh and its hierarchy.
    pub fn heap_bytes(&self) -> usize {
        std::mem::size_of_val(self.mesh.vertices())
            + self.mesh.triangles().len() * 12
            + self.bvh.heap_bytes()
            + self.wide.heap_bytes()
    }

    /// The robust query of triangle `tri` (vertices) for the ray.
    #[inline]
    fn query(
        origin: [f64; 3],
        dir: [f64; 3],
        tri: &[F::V3; 3],
        tmin: f64,
        tmax: f64,
        cull: Cull,
    ) -> TriangleCoords {
        TriangleCoords {
            origin,
            dir,
            vertices: tri.map(v3_f64::<F>),
            tmin,
            tmax,
            cull,
        }
    }

    /// The exact closest hit of the ray within the interval, under the
    /// conventions (`cull`, `tmin_open`; see the module doc).
    pub fn closest_hit(
        &self,
        ray: &RayOf<F>,
        interval: &IntervalOf<F>,
        c: &Conventions,
    ) -> ClosestHit {
        self.closest_hit_counted(ray, interval, c).0
    }

    /// [`SceneOf::closest_hit`], and the work it took.
    pub(crate) fn closest_hit_counted(
        &self,
        ray: &RayOf<F>,
        interval: &IntervalOf<F>,
        c: &Conventions,
    ) -> (ClosestHit, Work) {
        let mut nearest = Nearest::default();
        let work = self.nearest(ray, interval, c, &mut nearest);
        (nearest.finish(), work)
    }

    /// The closest hit as `SceneOf::closest_hit_counted` decides it, with
    /// its `t` correctly rounded to `P` instead of exact (`None`: no hit):
    /// the exact `t` as a fraction, which a hit otherwise costs, is
    /// computed only where the rounding needs it.
    pub fn closest_hit_rounded<P: Real>(
        &self,
        ray: &RayOf<F>,
        interval: &IntervalOf<F>,
        c: &Conventions,
    ) -> (Option<RoundedHit<P>>, Work) {
        // Filled in place: a candidate is a few hundred bytes, which a
        // returned value would copy.
        let mut nearest = Nearest::default();
        let work = self.nearest(ray, interval, c, &mut nearest);
        (nearest.rounded::<P>(), work)
    }

    /// The traversal: the candidates at the least exact `t`, offered to
    /// `nearest`.
    fn nearest(
        &self,
        ray: &RayOf<F>,
        interval: &IntervalOf<F>,
        c: &Conventions,
        nearest: &mut Nearest<F>,
    ) -> Work {
        let origin = v3_f64::<F>(ray.origin());
        let dir = v3_f64::<F>(ray.dir());
        let tmin = interval.tmin().to_f64();
        let tmax = interval.tmax().to_f64();
        // The end of the interval still searched: it holds the exact best t.
        let mut end = tmax;
        let tris = self.bvh.leaf_triangles();
        let mut triangles = 0u64;
        let leaf = |chunk: usize, chunks: usize| {
            // A leaf's triangles decided at once by the batch robust
            // form, over the interval as it stands at the leaf: a
            // triangle that a hit earlier in the leaf would have put
            // beyond the end is decided over the longer interval, and
            // its hit, at an exact t beyond `next_up` of the best rounded
            // t, rounds above it and is not kept (`Nearest::offer`): the
            // closest hit is the same.
            for chunk in chunk..chunk + chunks {
                let (start, n) = self.wide.chunk(chunk);
                triangles += n as u64;
                let tmax = end;
                let ray = TriangleRay {
                    origin,
                    dir,
                    tmin,
                    tmax,
                    cull: c.cull,
                };
                // `t` rounded to the mesh's precision: for an f32 mesh
                // most hits are rounded by the filter alone.
                let hits = self.wide.leaf_hits::<F>(chunk, &ray);
                for k in 0..n {
                    if !hits.hit[k] {
                        continue;
                    }
                    let q = Self::query(origin, dir, &tris[start + k], tmin, tmax, c.cull);
                    if let Some((robust, fraction)) = decided(&q, hits.get(k), c) {
                        nearest.offer(Candidate {
                            prim: self.bvh.prim(start + k),
                            robust,
                            query: q,
                            fraction,
                        });
                        // Every exact t that rounds to the best's rounded
                        // t lies at or below the next float up.
                        if let Some(t) = nearest.t() {
                            end = end.min(t.next_up().to_f64());
                        }
                    }
                }
            }
            end
        };
        let nodes = self
            .wide
            .traverse(&WideRay::new(origin, dir), tmin, tmax, leaf);
        Work { nodes, triangles }
    }

    /// The exact decision of the ray against one triangle of the mesh
    /// (`None` for an index out of range): its robust verdict (`t`
    /// rounded to f64) and exact `t`.
    pub(crate) fn triangle_hit(
        &self,
        prim: u32,
        ray: &RayOf<F>,
        interval: &IntervalOf<F>,
        c: &Conventions,
    ) -> Option<(RobustOf<f64>, Option<Fraction>)> {
        if prim as usize >= self.mesh.len() {
            return None;
        }
        let q = Self::query(
            v3_f64::<F>(ray.origin()),
            v3_f64::<F>(ray.dir()),
            &self.mesh.triangle(prim),
            interval.tmin().to_f64(),
            interval.tmax().to_f64(),
            c.cull,
        );
        Some(match decide(&q, c) {
            Some((r, t)) => (r, Some(t.unwrap_or_else(|| exact_t(&q)))),
            None => (
                triangle::robust::<f64>(&q)
                    .map(|r| RobustOf {
                        hit: false,
                        t: None,
                        location: None,
                        ..r
                    })
                    .unwrap_or_default(),
                None,
            ),
        })
    }

    /// The triangles (indices) the ray meets exactly at `t` (the closest
    /// point), for telling a crack from a graze: their vertices, in f64.
    pub(crate) fn vertices_of(&self, prims: &[u32]) -> Vec<[[f64; 3]; 3]> {
        prims
            .iter()
            .map(|&p| self.mesh.triangle(p).map(v3_f64::<F>))
            .collect()
    }
}

/// A scene loaded from an OBJ file, and the SHA-256 of the file's bytes.
#[derive(Debug, Clone)]
pub struct Loaded<F: Real> {
    /// The scene.
    pub scene: Arc<SceneOf<F>>,
    /// The file's SHA-256, 64 lowercase hex digits.
    pub sha256: Arc<str>,
}

type Slot = Arc<OnceLock<Result<Arc<dyn Any + Send + Sync>, mesh::FileError>>>;

/// Loaded scenes by file (canonical path, size, modification time) and
/// precision: a file is read and its hierarchy built once per process,
/// however many cases (and threads) name it, by whatever path.
static LOADED: LazyLock<Mutex<HashMap<FileKey, Slot>>> =
    LazyLock::new(|| Mutex::new(HashMap::new()));

/// A file as the cache knows it: canonical path, size, modification time,
/// and the precision it is read in.
type FileKey = (PathBuf, u64, Option<SystemTime>, u32);

/// The slots by path as named, byte for byte (no system call on the
/// common path: a file named again is not looked at again in this
/// process). Not a `PathBuf`, which compares by components: `quad.obj/`
/// would be found as `quad.obj` once that was named, and read as it,
/// where alone it is an error (not a folder).
static NAMED: LazyLock<RwLock<HashMap<(std::ffi::OsString, u32), Slot>>> =
    LazyLock::new(|| RwLock::new(HashMap::new()));

/// The scene of the OBJ file at `path` (regular, at most `limit` bytes),
/// loaded once per process and shared (see [`mesh::read_obj_file`]).
pub fn load<F: Real>(path: &Path, limit: u64) -> Result<Loaded<F>, mesh::FileError> {
    let named = (path.as_os_str().to_os_string(), F::PRECISION);
    let known = NAMED
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .get(&named)
        .cloned();
    let slot = match known {
        Some(slot) => slot,
        None => {
            let io = |e: std::io::Error| mesh::FileError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            };
            let real = std::fs::canonicalize(path).map_err(io)?;
            let meta = std::fs::metadata(&real).map_err(io)?;
            let key = (real, meta.len(), meta.modified().ok(), F::PRECISION);
            let slot: Slot = LOADED
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .entry(key)
                .or_default()
                .clone();
            NAMED
                .write()
                .unwrap_or_else(|e| e.into_inner())
                .insert(named, slot.clone());
            slot
        }
    };
    let loaded = slot.get_or_init(|| {
        let (mesh, sha256) = mesh::read_obj_file::<F>(path, limit)?;
        let any: Arc<dyn Any + Send + Sync> = Arc::new(Loaded {
            scene: Arc::new(SceneOf::new(mesh)),
            sha256: Arc::from(sha256),
        });
        Ok(any)
    });
    match loaded {
        Ok(any) => Ok(any
            .downcast_ref::<Loaded<F>>()
            .expect("a slot holds the precision of its key")
            .clone()),
        // The error names the file as this case names it, not as the
        // case that first loaded it did.
        Err(e) => Err(e.clone().at(path)),
    }
}

/// The same statement decided without the hierarchy: every triangle, the
/// same exact decisions and comparisons (for cross-checks).
pub fn brute_force<F: Real>(
    mesh: &MeshOf<F>,
    ray: &RayOf<F>,
    interval: &IntervalOf<F>,
    c: &Conventions,
) -> ClosestHit {
    let origin = v3_f64::<F>(ray.origin());
    let dir = v3_f64::<F>(ray.dir());
    let (tmin, tmax) = (interval.tmin().to_f64(), interval.tmax().to_f64());
    let mut nearest = Nearest::default();
    for prim in 0..mesh.len() as u32 {
        let q = SceneOf::<F>::query(origin, dir, &mesh.triangle(prim), tmin, tmax, c.cull);
        if let Some((robust, fraction)) = decide(&q, c) {
            nearest.offer(Candidate {
                prim,
                robust,
                query: q,
                fraction,
            });
        }
    }
    nearest.finish()
}

/// The independent reference: every triangle decided by the rug reference
/// of the barycentric test (Cramer's rule over rationals, under the
/// conventions), the least exact `t` and every triangle attaining it.
#[cfg(feature = "rug")]
pub fn reference<F: Real>(
    mesh: &MeshOf<F>,
    ray: &RayOf<F>,
    interval: &IntervalOf<F>,
    c: &Conventions,
) -> ClosestHit {
    reference_by(mesh, ray, interval, c, |input| {
        crate::query::barycentric::reference_of(input, c.cull)
    })
}

/// [`reference`] with each triangle's rug verdict (under `c.cull`) given by
/// `verdict`: for a caller that also wants the rug solution of every
/// triangle (the campaign's margin), solved once.
#[cfg(feature = "rug")]
pub(crate) fn reference_by<F: Real>(
    mesh: &MeshOf<F>,
    ray: &RayOf<F>,
    interval: &IntervalOf<F>,
    c: &Conventions,
    mut verdict: impl FnMut(&crate::query::TriangleInputOf<F>) -> crate::query::ExactVerdict,
) -> ClosestHit {
    let mut best: Option<(Fraction, Vec<(u32, crate::query::ExactVerdict)>)> = None;
    for prim in 0..mesh.len() as u32 {
        let [a, b, cc] = mesh.triangle(prim);
        let Ok(triangle) = crate::geom::TriangleOf::new(a, b, cc) else {
            continue;
        };
        let input = crate::query::TriangleInputOf {
            ray: *ray,
            interval: *interval,
            triangle,
        };
        let v = crate::query::open_at_tmin(verdict(&input), interval.tmin(), c);
        let Some(t) = v.t.clone().filter(|_| v.hit) else {
            continue;
        };
        match &mut best {
            None => best = Some((t, vec![(prim, v)])),
            Some((bt, members)) => match t.cmp(bt) {
                Ordering::Less => best = Some((t, vec![(prim, v)])),
                Ordering::Equal => members.push((prim, v)),
                Ordering::Greater => {}
            },
        }
    }
    match best {
        None => ClosestHit::default(),
        Some((t, members)) => ClosestHit {
            hit: true,
            t: Some(t),
            location: members[0].1.location,
            front_face: members[0].1.front_face,
            prims: members.iter().map(|(p, _)| *p).collect(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Interval;
    use glam::Vec3;

    /// A closed octahedron: every edge shared by two faces, every vertex by
    /// four; faces wound outward.
    fn octahedron() -> mesh::Mesh {
        let v = vec![
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, -1.0),
        ];
        let t = vec![
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        mesh::Mesh::new(v, t).unwrap()
    }

    fn ray(o: [f32; 3], d: [f32; 3]) -> crate::geom::Ray {
        crate::geom::Ray::new(Vec3::from(o), Vec3::from(d)).unwrap()
    }

    /// [`ClosestHit`] as a [`RoundedHit`]: the exact `t` rounded.
    fn rounded_of<P: Real>(h: &ClosestHit) -> Option<RoundedHit<P>> {
        Some(RoundedHit {
            prim: *h.prims.first()?,
            t: h.t.as_ref()?.round::<P>(),
            location: h.location,
            front_face: h.front_face,
        })
    }

    #[test]
    fn a_rounded_t_next_to_an_f32_midpoint_is_the_exact_t_rounded() {
        // A face in the plane z = 1, the ray from z = o along (0, 0, d).
        let v = vec![
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(1.0, -1.0, 1.0),
            Vec3::new(0.0, 1.0, 1.0),
        ];
        let s = Scene::new(mesh::Mesh::new(v, vec![[0, 1, 2]]).unwrap());
        let c = Conventions::default();
        let d = 1.0 - 2.0f32.powi(-24);
        let midpoint = 1.0 + 2.0f64.powi(-24); // of the f32s 1 and 1 + 2⁻²³
        // o = 2⁻⁴⁸: t = (1 − 2⁻⁴⁸) / (1 − 2⁻²⁴) = 1 + 2⁻²⁴ exactly, the
        // midpoint, rounding to even (1). o = 2⁻⁴⁸ − 2⁻⁷²: t = the
        // midpoint + about 2⁻⁷², which f64 rounds onto the midpoint (and
        // f32 from there to 1, wrongly), while t itself rounds up.
        for (o, t32) in [
            (2.0f32.powi(-48), 1.0),
            (2.0f32.powi(-48) - 2.0f32.powi(-72), 1.0 + 2.0f32.powi(-23)),
        ] {
            let r = ray([0.0, 0.0, o], [0.0, 0.0, d]);
            let exact = s.closest_hit(&r, &Interval::default(), &c);
            let rounded = s.closest_hit_rounded::<f32>(&r, &Interval::default(), &c).0;
            assert_eq!(rounded, rounded_of::<f32>(&exact));
            assert_eq!(rounded.unwrap().t, t32, "o = {o:e}");
            let t64 = s.closest_hit_rounded::<f64>(&r, &Interval::default(), &c).0;
            assert_eq!(t64.unwrap().t, midpoint);
        }
    }

    #[test]
    fn a_ray_through_a_vertex_hits_every_face_around_it() {
        let s = Scene::new(octahedron());
        let h = s.closest_hit(
            &ray([0.0, 0.0, 3.0], [0.0, 0.0, -1.0]),
            &Interval::default(),
            &Conventions::default(),
        );
        assert_eq!(h.prims, [0, 1, 2, 3]);
        assert_eq!(h.t.unwrap().to_string(), "2/1");
        assert_eq!(h.location, Some(Location::Vertex));
    }

    #[test]
    fn a_ray_through_a_shared_edge_hits_both_faces_and_culling_keeps_the_front() {
        let s = Scene::new(octahedron());
        // Through the midpoint of the edge (1,0,0)-(0,0,1), from outside.
        let r = ray([1.5, -1.0, 1.5], [-1.0, 1.0, -1.0]);
        let h = s.closest_hit(&r, &Interval::default(), &Conventions::default());
        assert_eq!(h.prims, [0, 3]);
        assert_eq!(h.location, Some(Location::Edge));
        assert_eq!(h.front_face, Some(true));
        let culled = Conventions {
            cull: Cull::Back,
            ..Conventions::default()
        };
        assert_eq!(
            s.closest_hit(&r, &Interval::default(), &culled).prims,
            [0, 3]
        );
        // From inside, culling removes the near (back) faces: the far side
        // is hit instead... but from inside every face is a back face.
        let inside = ray([0.1, 0.1, 0.1], [1.0, 0.0, 0.0]);
        assert!(
            s.closest_hit(&inside, &Interval::default(), &Conventions::default())
                .hit
        );
        assert!(!s.closest_hit(&inside, &Interval::default(), &culled).hit);
    }

    #[test]
    fn an_open_tmin_skips_a_hit_at_exactly_tmin() {
        let s = Scene::new(octahedron());
        // Origin on face 0's plane, inside the face: t = 0 is a hit.
        let r = ray([0.25, 0.25, 0.5], [1.0, 1.0, 1.0]);
        let closed = s.closest_hit(&r, &Interval::default(), &Conventions::default());
        assert_eq!(
            (closed.prims.clone(), closed.t.unwrap().to_string()),
            (vec![0], "0/1".to_string())
        );
        let open = Conventions {
            tmin_open: true,
            ..Conventions::default()
        };
        assert!(!s.closest_hit(&r, &Interval::default(), &open).hit);
    }

    #[test]
    fn the_engine_agrees_with_brute_force_and_the_rug_reference_on_a_grid_of_rays() {
        let s = Scene::new(octahedron());
        let conventions = [
            Conventions::default(),
            Conventions {
                cull: Cull::Back,
                tmin_open: true,
                ..Conventions::default()
            },
        ];
        for i in -8..=8 {
            for j in -8..=8 {
                let r = ray([i as f32 * 0.25, j as f32 * 0.25, 2.0], [0.0, 0.0, -1.0]);
                let slanted = ray([i as f32 * 0.25, -2.0, j as f32 * 0.125], [0.1, 1.0, 0.05]);
                for r in [r, slanted] {
                    for c in &conventions {
                        let e = s.closest_hit(&r, &Interval::default(), c);
                        assert_eq!(
                            s.closest_hit_rounded::<f32>(&r, &Interval::default(), c).0,
                            rounded_of::<f32>(&e),
                            "{r:?}"
                        );
                        assert_eq!(
                            s.closest_hit_rounded::<f64>(&r, &Interval::default(), c).0,
                            rounded_of::<f64>(&e),
                            "{r:?}"
                        );
                        assert_eq!(
                            e,
                            brute_force(s.mesh(), &r, &Interval::default(), c),
                            "{r:?}"
                        );
                        #[cfg(feature = "rug")]
                        assert_eq!(e, reference(s.mesh(), &r, &Interval::default(), c), "{r:?}");
                    }
                }
            }
        }
    }
}
