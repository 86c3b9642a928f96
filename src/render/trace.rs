//! Tracing one ray: closest hit, any hit (shadows), hit census, shading.
//!
//! A [`Tracer`] decides every hit in one arithmetic ([`Arith`]): the f32
//! forms of the core tests, or their exact forms. Everything else —
//! camera rays, hit points, normals, shading, secondary ray directions — is
//! f32 and the same code for both, so two renders differ only where a test
//! decided differently.
//!
//! # Closest hit and the tie rule
//!
//! The closest hit is the primitive with the smallest `t` in the interval;
//! **equal `t` goes to the lowest primitive index in scene order** (the
//! order objects appear in the scene file, a mesh's triangles in file
//! order). f32 compares the f32 `t`s; exact compares the exact ones: the
//! rationals of the planar tests and the [`Surd`]s of spheres, across kinds,
//! without rounding. Shading then uses the exact `t` rounded to the nearest
//! f32.
//!
//! In exact arithmetic the triangles' closest hit comes from the exact
//! closest-hit engine ([`crate::query::closest_hit::engine`], the one `check` and `judge` use for
//! `closest_hit` cases) over all the scene's triangles as one mesh
//! ([`World::triangles`]); the other primitives are walked in the renderer's
//! hierarchy, below that hit, and the two compared exactly. With the
//! certified filter (`--filter`) every triangle is tested on its own
//! instead, its f32 certificate first: the two give the same picture
//! (`tests/it/render.rs` checks it), and shadow rays (any hit) always test
//! primitive by primitive.
//!
//! # Secondary rays
//!
//! Shadow and reflection rays start at the f32 hit point and search
//! `[SECONDARY_TMIN, …]` ([`SECONDARY_TMIN`]), the course's epsilon against
//! re-hitting the surface the ray leaves; they are decided in the tracer's
//! arithmetic too.

use super::world::{Bvh, Kind, Shape, World};
use crate::geom::{Interval, Ray};
use crate::query::sphere::Surd;
use crate::query::{
    Conventions, Location, TriangleInput, barycentric, plane, plucker, ray_polygon, slab, sphere,
};
use glam::Vec3;
use std::cmp::Ordering;

/// Where shadow and reflection rays start searching (in units of their
/// unit-length direction).
pub const SECONDARY_TMIN: f32 = 1e-4;

/// Which arithmetic decides hits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arith {
    /// The f32 forms of the tests.
    F32,
    /// The exact forms.
    Exact,
}

impl Arith {
    /// `f32` or `exact`.
    pub fn name(self) -> &'static str {
        match self {
            Arith::F32 => "f32",
            Arith::Exact => "exact",
        }
    }
}

/// Which test decides ray versus triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TriangleTest {
    /// [`barycentric`]: Cramer's rule.
    Barycentric,
    /// [`plucker`]: Plücker side products.
    Plucker,
    /// [`barycentric::moller_trumbore`]: Möller–Trumbore (1997).
    MollerTrumbore,
    /// [`barycentric::watertight`]: Woop, Benthin and Wald (2013).
    Watertight,
}

impl TriangleTest {
    /// Every triangle test, in the order `--triangle` lists them.
    pub const ALL: [TriangleTest; 4] = [
        TriangleTest::Barycentric,
        TriangleTest::Plucker,
        TriangleTest::MollerTrumbore,
        TriangleTest::Watertight,
    ];

    /// `barycentric`, `plucker`, `moller_trumbore` or `watertight`.
    pub fn name(self) -> &'static str {
        match self {
            TriangleTest::Barycentric => "barycentric",
            TriangleTest::Plucker => "plucker",
            TriangleTest::MollerTrumbore => "moller_trumbore",
            TriangleTest::Watertight => "watertight",
        }
    }

    /// The test of that [`TriangleTest::name`].
    ///
    /// ```
    /// use rayproof::render::trace::TriangleTest;
    /// assert_eq!(TriangleTest::from_name("watertight"), Some(TriangleTest::Watertight));
    /// assert_eq!(TriangleTest::from_name("cramer"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<TriangleTest> {
        TriangleTest::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The f32 test.
    #[inline]
    pub(crate) fn run(self, input: &TriangleInput) -> Option<f32> {
        match self {
            TriangleTest::Barycentric => barycentric::textbook(input),
            TriangleTest::Plucker => plucker::textbook(input),
            TriangleTest::MollerTrumbore => barycentric::moller_trumbore(input),
            TriangleTest::Watertight => barycentric::watertight(input),
        }
    }

    /// Whether the f32 test's answer is certified by its error bound.
    #[inline]
    pub(crate) fn certified(self, input: &TriangleInput) -> bool {
        match self {
            TriangleTest::Barycentric => barycentric::textbook_certified(input),
            TriangleTest::Plucker => plucker::textbook_certified(input),
            TriangleTest::MollerTrumbore => barycentric::moller_trumbore_certified(input),
            TriangleTest::Watertight => barycentric::watertight_certified(input),
        }
    }
}

/// What a render computed. Every counter counts work actually done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Stats {
    /// Camera rays.
    pub primary_rays: u64,
    /// Shadow rays.
    pub shadow_rays: u64,
    /// Reflection rays.
    pub reflection_rays: u64,
    /// Intersection tests per primitive kind, [`Kind::ALL`] order.
    pub tests: [u64; 5],
    /// Hierarchy node boxes tested (padded f32 slab test).
    pub bvh_nodes: u64,
    /// Of those, nodes tested with the exact slab test (rays outside the
    /// padding's guarantee, exact arithmetic only).
    pub bvh_exact_nodes: u64,
    /// Flat-colour lookups (scenes without lights).
    pub flat: u64,
    /// Ambient terms.
    pub ambient: u64,
    /// Diffuse terms.
    pub diffuse: u64,
    /// Specular terms.
    pub specular: u64,
    /// Normals computed (for shading or the normals image).
    pub normals: u64,
    /// Depth values written.
    pub depth: u64,
    /// Camera rays that hit something.
    pub primary_hits: u64,
    /// Exact arithmetic: camera rays whose closest hit lies exactly on an edge.
    pub primary_edge_hits: u64,
    /// Exact arithmetic: camera rays whose closest hit lies exactly at a vertex.
    pub primary_vertex_hits: u64,
    /// Exact arithmetic with the filter: triangle tests decided by a
    /// certified f32 miss instead of exactly (counted in `tests` too).
    pub certified_misses: u64,
    /// Exact arithmetic: closest-hit queries answered by the exact
    /// closest-hit engine ([`crate::query::closest_hit::engine`]) over the scene's triangles
    /// (its triangle decisions are counted in `tests`).
    pub engine_queries: u64,
    /// The engine's hierarchy nodes tested (its own hierarchy, its exact
    /// conservative box test).
    pub engine_nodes: u64,
}

impl Stats {
    /// Adds `other` into `self`.
    pub(crate) fn add(&mut self, o: &Stats) {
        self.primary_rays += o.primary_rays;
        self.shadow_rays += o.shadow_rays;
        self.reflection_rays += o.reflection_rays;
        for k in 0..5 {
            self.tests[k] += o.tests[k];
        }
        self.bvh_nodes += o.bvh_nodes;
        self.bvh_exact_nodes += o.bvh_exact_nodes;
        self.flat += o.flat;
        self.ambient += o.ambient;
        self.diffuse += o.diffuse;
        self.specular += o.specular;
        self.normals += o.normals;
        self.depth += o.depth;
        self.primary_hits += o.primary_hits;
        self.primary_edge_hits += o.primary_edge_hits;
        self.primary_vertex_hits += o.primary_vertex_hits;
        self.certified_misses += o.certified_misses;
        self.engine_queries += o.engine_queries;
        self.engine_nodes += o.engine_nodes;
    }

    /// Intersection tests of one kind.
    pub(crate) fn tests_of(&self, kind: Kind) -> u64 {
        self.tests[kind_index(kind)]
    }

    /// All shading evaluations: flat, ambient, diffuse and specular terms.
    pub fn shading(&self) -> u64 {
        self.flat + self.ambient + self.diffuse + self.specular
    }
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "rays: primary {}, shadow {}, reflection {}",
            self.primary_rays, self.shadow_rays, self.reflection_rays
        )?;
        let tests: Vec<String> = Kind::ALL
            .iter()
            .map(|k| format!("{} {}", k.name(), self.tests_of(*k)))
            .collect();
        writeln!(f, "intersection tests: {}", tests.join(", "))?;
        writeln!(
            f,
            "bvh nodes: {} (exact slab: {}); certified f32 misses: {}",
            self.bvh_nodes, self.bvh_exact_nodes, self.certified_misses
        )?;
        writeln!(
            f,
            "exact closest-hit engine: {} queries, {} nodes",
            self.engine_queries, self.engine_nodes
        )?;
        writeln!(
            f,
            "shading: flat {}, ambient {}, diffuse {}, specular {}; normals {}; depth {}",
            self.flat, self.ambient, self.diffuse, self.specular, self.normals, self.depth
        )?;
        write!(
            f,
            "primary hits: {} (exactly on an edge {}, at a vertex {})",
            self.primary_hits, self.primary_edge_hits, self.primary_vertex_hits
        )
    }
}

fn kind_index(kind: Kind) -> usize {
    match kind {
        Kind::Sphere => 0,
        Kind::Plane => 1,
        Kind::Triangle => 2,
        Kind::Polygon => 3,
        Kind::Box => 4,
    }
}

/// A closest hit as shading sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// The primitive index.
    pub prim: u32,
    /// The ray parameter (exact arithmetic: the exact `t` rounded to nearest).
    pub t: f32,
    /// Exact arithmetic: where on the primitive the hit lies.
    pub location: Option<Location>,
}

/// Render settings a tracer needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSettings {
    /// The arithmetic.
    pub arith: Arith,
    /// The triangle test.
    pub triangle: TriangleTest,
    /// Whether shadow rays are cast.
    pub shadows: bool,
    /// Reflection depth limit (0: no reflection rays).
    pub bounces: u32,
    /// Reflection rays whose accumulated weight falls below this are not cast.
    pub min_weight: f32,
    /// Exact arithmetic: skip the exact triangle test where the f32 form
    /// misses and its error bound certifies the miss
    /// (`barycentric::textbook_certified`, `plucker::textbook_certified`).
    pub filter: bool,
}

/// Traces rays through a [`World`] in one arithmetic, counting its work.
pub struct Tracer<'w> {
    world: &'w World,
    settings: TraceSettings,
    /// Per-tracer copies of the polygon inputs, so that a test reuses them
    /// instead of allocating.
    polys: Vec<ray_polygon::Input>,
    /// [`Tracer::shade`]'s reflection chain, kept to reuse its allocation:
    /// each bounce's own colour and reflective colour.
    chain: Vec<(Vec3, Vec3)>,
    /// The work done so far.
    pub stats: Stats,
}

fn order_better(t: f32, p: u32, best: Option<(u32, f32)>) -> bool {
    best.is_none_or(|(bp, bt)| t < bt || (t == bt && p < bp))
}

impl<'w> Tracer<'w> {
    /// A tracer over `world`.
    pub fn new(world: &'w World, settings: TraceSettings) -> Self {
        let placeholder = Ray::new(Vec3::ZERO, Vec3::X).unwrap_or_else(|_| unreachable!());
        let polys = world
            .polygons
            .iter()
            .map(|p| ray_polygon::Input {
                ray: placeholder,
                interval: Interval::default(),
                polygon: p.clone(),
                rule: ray_polygon::Rule::Crossing,
            })
            .collect();
        Tracer {
            world,
            settings,
            polys,
            chain: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &TraceSettings {
        &self.settings
    }

    /// The ray in the primitive's own space (instances), or the ray itself.
    fn local_ray(&self, prim: u32, ray: &Ray) -> Option<Ray> {
        match self.world.prims[prim as usize].instance {
            Some(k) => self.world.instances[k as usize].object_ray(ray),
            None => Some(*ray),
        }
    }

    /// The f32 test of one primitive.
    pub(crate) fn test_f32(&mut self, prim: u32, ray: &Ray, interval: Interval) -> Option<f32> {
        let shape = self.world.prims[prim as usize].shape;
        self.stats.tests[kind_index(shape.kind())] += 1;
        let ray = self.local_ray(prim, ray)?;
        match shape {
            Shape::Sphere(s) => sphere::textbook(&sphere::Input {
                ray,
                interval,
                sphere: s,
            }),
            Shape::Plane(p) => plane::textbook(&plane::Input {
                ray,
                interval,
                plane: p,
            }),
            Shape::Triangle(triangle) => {
                let input = TriangleInput {
                    ray,
                    interval,
                    triangle,
                };
                self.settings.triangle.run(&input)
            }
            Shape::Polygon(k) => {
                let input = &mut self.polys[k as usize];
                input.ray = ray;
                input.interval = interval;
                ray_polygon::textbook(input).t.map(|t| t as f32)
            }
            Shape::Box(aabb) => slab::textbook(&slab::Input {
                ray,
                interval,
                aabb,
            })
            .map(|h| h.tnear),
        }
    }

    /// The exact test of one primitive by its robust form: the f32
    /// nearest to the exact `t`, and where the hit lies.
    pub(crate) fn test_exact(
        &mut self,
        prim: u32,
        ray: &Ray,
        interval: Interval,
    ) -> Option<(f32, Location)> {
        let shape = self.world.prims[prim as usize].shape;
        self.stats.tests[kind_index(shape.kind())] += 1;
        let ray = self.local_ray(prim, ray)?;
        match shape {
            // The renderer's statistics count a tangent as an edge hit,
            // as they always have.
            Shape::Sphere(s) => sphere::robust(&sphere::Input {
                ray,
                interval,
                sphere: s,
            })
            .map(|(t, l)| {
                let l = if l == Location::Tangent {
                    Location::Edge
                } else {
                    Location::Interior
                };
                (t, l)
            }),
            Shape::Plane(p) => plane::robust(&plane::Input {
                ray,
                interval,
                plane: p,
            })
            .map(|t| (t, Location::Interior)),
            Shape::Triangle(triangle) => {
                let input = TriangleInput {
                    ray,
                    interval,
                    triangle,
                };
                if self.settings.filter {
                    let test = self.settings.triangle;
                    let certified_miss = test.run(&input).is_none() && test.certified(&input);
                    if certified_miss {
                        self.stats.certified_misses += 1;
                        return None;
                    }
                }
                // Barycentric and Plücker state the same decision: one
                // robust form decides both.
                let v = barycentric::robust(&input);
                Some((v.t?, v.location?)).filter(|_| v.hit)
            }
            Shape::Polygon(k) => {
                let input = &mut self.polys[k as usize];
                input.ray = ray;
                input.interval = interval;
                let v = ray_polygon::robust(input);
                Some((v.t?, v.location?)).filter(|_| v.hit)
            }
            Shape::Box(aabb) => {
                let v = slab::robust(&slab::Input {
                    ray,
                    interval,
                    aabb,
                });
                Some((v.t?, v.location?)).filter(|_| v.hit)
            }
        }
    }

    /// The exact `t` of a primitive's hit, for the tie-break of two hits
    /// whose `t` rounds to the same f32: by the rug reference forms (a
    /// sphere's roots are irrational in general). Not counted in the
    /// statistics.
    fn exact_t(&self, prim: u32, ray: &Ray, interval: Interval) -> Option<Surd> {
        let shape = self.world.prims[prim as usize].shape;
        let ray = self.local_ray(prim, ray)?;
        match shape {
            Shape::Sphere(s) => sphere::reference(&sphere::Input {
                ray,
                interval,
                sphere: s,
            })
            .map(|h| h.t),
            Shape::Plane(p) => plane::reference(&plane::Input {
                ray,
                interval,
                plane: p,
            })
            .map(Surd::rational),
            Shape::Triangle(triangle) => barycentric::reference(&TriangleInput {
                ray,
                interval,
                triangle,
            })
            .map(|h| Surd::rational(h.t)),
            Shape::Polygon(k) => {
                let input = ray_polygon::Input {
                    ray,
                    interval,
                    ..self.polys[k as usize].clone()
                };
                let v = ray_polygon::exact_verdict(&input);
                v.t.filter(|_| v.hit).map(|t| Surd::rational(t.to_rug()))
            }
            Shape::Box(aabb) => slab::reference(&slab::Input {
                ray,
                interval,
                aabb,
            })
            .map(|h| Surd::rational(h.tnear)),
        }
    }

    /// Calls `f(self, prim, bound)` for every primitive the ray may hit
    /// within `[tmin, *bound]`: planes and instances, then the hierarchy's
    /// leaves, nearer child first. `f` may lower `*bound`, and stops the
    /// walk by returning true (then so does this).
    fn candidates(
        &mut self,
        ray: &Ray,
        tmin: f32,
        bound: &mut f32,
        f: impl FnMut(&mut Self, u32, &mut f32) -> bool,
    ) -> bool {
        let bvh = &self.world.bvh;
        self.candidates_in(bvh, ray, tmin, bound, f)
    }

    /// [`Tracer::candidates`] among the unbounded primitives and those of
    /// `bvh` (the world's, or [`World::rest`] beside the exact engine).
    fn candidates_in(
        &mut self,
        bvh: &Bvh,
        ray: &Ray,
        tmin: f32,
        bound: &mut f32,
        mut f: impl FnMut(&mut Self, u32, &mut f32) -> bool,
    ) -> bool {
        let world = self.world;
        for &p in &world.unbounded {
            if f(self, p, bound) {
                return true;
            }
        }
        if bvh.nodes.is_empty() {
            return false;
        }
        let exact_nodes = self.settings.arith == Arith::Exact && !bvh.padded_ok(ray);
        let dir = ray.dir();
        let mut fast = slab::FastRay {
            origin: ray.origin(),
            inv_dir: dir.recip(),
            tmin,
            tmax: *bound,
        };
        let mut stack = [0u32; 64];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let node = &bvh.nodes[stack[sp] as usize];
            self.stats.bvh_nodes += 1;
            let enter = if exact_nodes {
                self.stats.bvh_exact_nodes += 1;
                match Interval::new(tmin, *bound) {
                    Ok(interval) => slab::reference(&slab::Input {
                        ray: *ray,
                        interval,
                        aabb: node.bounds,
                    })
                    .is_some(),
                    Err(_) => true,
                }
            } else {
                fast.tmax = *bound;
                slab::fast(&fast, &node.padded).is_some()
            };
            if !enter {
                continue;
            }
            if node.count > 0 {
                for k in node.first..node.first + node.count {
                    if f(self, bvh.order[k as usize], bound) {
                        return true;
                    }
                }
            } else {
                // Push the farther child first so the nearer is walked first.
                let (near, far) = if dir[node.axis as usize] < 0.0 {
                    (node.right, node.left)
                } else {
                    (node.left, node.right)
                };
                stack[sp] = far;
                stack[sp + 1] = near;
                sp += 2;
            }
        }
        false
    }

    /// The closest hit in `[tmin, tmax]` (see the module doc for the tie rule).
    pub fn closest(&mut self, ray: &Ray, tmin: f32, tmax: f32) -> Option<Hit> {
        match self.settings.arith {
            Arith::F32 => self.closest_f32(ray, tmin, tmax).map(|(prim, t)| Hit {
                prim,
                t,
                location: None,
            }),
            Arith::Exact => self
                .closest_exact(ray, tmin, tmax)
                .map(|(prim, t, location)| Hit {
                    prim,
                    t,
                    location: Some(location),
                }),
        }
    }

    fn closest_f32(&mut self, ray: &Ray, tmin: f32, tmax: f32) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        let mut bound = tmax;
        self.candidates(ray, tmin, &mut bound, |tr, p, bound| {
            let interval = Interval::new(tmin, *bound).unwrap_or_default();
            if let Some(t) = tr.test_f32(p, ray, interval)
                && order_better(t, p, best)
            {
                best = Some((p, t));
                *bound = t;
            }
            false
        });
        best
    }

    /// The exact closest hit: exact `t`s compared exactly, equal `t` to the
    /// lowest index. Rounding is monotonic, so a smaller nearest-f32 `t`
    /// is a smaller exact `t`; only hits whose `t` round alike are compared
    /// exactly (`Tracer::exact_t`).
    pub fn closest_exact(
        &mut self,
        ray: &Ray,
        tmin: f32,
        tmax: f32,
    ) -> Option<(u32, f32, Location)> {
        let mut best: Option<(u32, f32, Location)> = None;
        let mut bound = tmax;
        // The triangles first, by the exact engine (unless the filter is
        // on: it decides each triangle test by its certificate first).
        let engine = match self.settings.filter {
            false => self.world.triangles.clone(),
            true => None,
        };
        if let (Some(scene), Ok(interval)) = (&engine, Interval::new(tmin, tmax)) {
            let (h, work) =
                scene.closest_hit_rounded::<f32>(ray, &interval, &Conventions::default());
            self.stats.engine_queries += 1;
            self.stats.engine_nodes += work.nodes;
            self.stats.tests[kind_index(Kind::Triangle)] += work.triangles;
            // Equal `t`: the lowest index.
            if let Some(h) = h
                && let Some(location) = h.location
            {
                let t = h.t;
                best = Some((self.world.triangle_prims[h.prim as usize], t, location));
                bound = if t.is_finite() { t.next_up() } else { t };
            }
        }
        // Beside the engine, only the primitives it does not decide (the
        // world's hierarchy holds its triangles too).
        let world = self.world;
        let bvh = if engine.is_some() {
            &world.rest
        } else {
            &world.bvh
        };
        self.candidates_in(bvh, ray, tmin, &mut bound, |tr, p, bound| {
            if engine.is_some() && tr.world.in_engine(p) {
                // (The unbounded list may name one: not in a built world.)
                return false;
            }
            let interval = Interval::new(tmin, *bound).unwrap_or_default();
            if let Some((t, location)) = tr.test_exact(p, ray, interval) {
                let better = match best {
                    None => true,
                    Some((bp, bt, _)) if t == bt => {
                        let search = Interval::new(tmin, tmax).unwrap_or_default();
                        match (tr.exact_t(p, ray, search), tr.exact_t(bp, ray, search)) {
                            (Some(a), Some(b)) => match a.cmp(&b) {
                                Ordering::Less => true,
                                Ordering::Equal => p < bp,
                                Ordering::Greater => false,
                            },
                            _ => p < bp,
                        }
                    }
                    Some((_, bt, _)) => t < bt,
                };
                if better {
                    // Every primitive with exact t <= this one's is still
                    // reached: the padded boxes are guaranteed up to any
                    // f32 >= t, and the next f32 up is one.
                    *bound = if t.is_finite() { t.next_up() } else { t };
                    best = Some((p, t, location));
                }
            }
            false
        });
        best
    }

    /// Whether anything is hit in `[tmin, tmax]` (shadow rays).
    pub(crate) fn occluded(&mut self, ray: &Ray, tmin: f32, tmax: f32) -> bool {
        let mut bound = tmax;
        let exact = self.settings.arith == Arith::Exact;
        self.candidates(ray, tmin, &mut bound, |tr, p, bound| {
            let interval = Interval::new(tmin, *bound).unwrap_or_default();
            if exact {
                tr.test_exact(p, ray, interval).is_some()
            } else {
                tr.test_f32(p, ray, interval).is_some()
            }
        })
    }

    /// How many primitives the ray hits in `[0, +inf]`, every one counted
    /// (not only the closest). The work is not added to [`Tracer::stats`].
    pub fn count_hits(&mut self, ray: &Ray) -> u32 {
        let saved = self.stats;
        let mut n = 0;
        let mut bound = f32::INFINITY;
        let exact = self.settings.arith == Arith::Exact;
        self.candidates(ray, 0.0, &mut bound, |tr, p, _| {
            let interval = Interval::default();
            let hit = if exact {
                tr.test_exact(p, ray, interval).is_some()
            } else {
                tr.test_f32(p, ray, interval).is_some()
            };
            n += u32::from(hit);
            false
        });
        self.stats = saved;
        n
    }

    /// The unit world-space normal of `hit` on `ray` (f32), as the
    /// primitive orients it.
    pub(crate) fn normal(&mut self, ray: &Ray, hit: &Hit) -> Vec3 {
        self.stats.normals += 1;
        let world = self.world;
        let prim = &world.prims[hit.prim as usize];
        let local = self.local_ray(hit.prim, ray).unwrap_or(*ray);
        let p = local.at(hit.t);
        let n = match prim.shape {
            Shape::Sphere(s) => p - s.center(),
            Shape::Plane(pl) => pl.normal(),
            Shape::Triangle(t) => {
                let [a, b, c] = t.vertices();
                (b - a).cross(c - a)
            }
            Shape::Polygon(k) => {
                let v = world.polygons[k as usize].vertices();
                ray_polygon::newell_normal(v)
            }
            Shape::Box(b) => {
                let mut best = (f32::INFINITY, Vec3::X);
                for i in 0..3 {
                    let mut e = Vec3::ZERO;
                    e[i] = 1.0;
                    for (dist, n) in [
                        ((p[i] - b.min()[i]).abs(), -e),
                        ((p[i] - b.max()[i]).abs(), e),
                    ] {
                        if dist < best.0 {
                            best = (dist, n);
                        }
                    }
                }
                best.1
            }
        };
        let n = match prim.instance {
            Some(k) => world.instances[k as usize].normal_to_world * n,
            None => n,
        };
        n.normalize_or_zero()
    }

    /// The colour seen along `ray` at `hit`: flat colour without lights;
    /// else ambient, then per light diffuse and specular terms where the
    /// material has them (after a shadow ray where shadows are on), then a
    /// reflection ray where the material is reflective and `depth` is
    /// below the bounce limit.
    ///
    /// The reflection chain is followed in a loop, not by recursion, so
    /// that the bounce limit is not bounded by the stack. Each bounce's own
    /// colour and reflective colour are kept, and the chain is summed from
    /// the innermost bounce out as `colour + reflective · (what it sees)`:
    /// the same f32 operations in the same order as the recursive
    /// definition, so the images do not change by a bit.
    pub fn shade(&mut self, ray: &Ray, hit: &Hit, depth: u32, weight: f32) -> Vec3 {
        let mut chain = std::mem::take(&mut self.chain);
        chain.clear();
        let (mut ray, mut hit, mut depth, mut weight) = (*ray, *hit, depth, weight);
        let mut seen = loop {
            let (color, reflection) = self.shade_one(&ray, &hit, depth, weight);
            let Some((reflective, reflected, w)) = reflection else {
                break color;
            };
            chain.push((color, reflective));
            match self.closest(&reflected, SECONDARY_TMIN, f32::INFINITY) {
                Some(h) => (ray, hit, depth, weight) = (reflected, h, depth + 1, w),
                None => break Vec3::from(self.world.background.color),
            }
        };
        for &(color, reflective) in chain.iter().rev() {
            seen = color + reflective * seen;
        }
        self.chain = chain;
        seen
    }

    /// One bounce of [`Tracer::shade`]: the colour at `hit` without
    /// reflection, and the reflection ray to follow, if any, with the
    /// material's reflective colour and the ray's weight.
    fn shade_one(
        &mut self,
        ray: &Ray,
        hit: &Hit,
        depth: u32,
        weight: f32,
    ) -> (Vec3, Option<(Vec3, Ray, f32)>) {
        let world = self.world;
        let m = world.material(hit.prim);
        let diffuse = Vec3::from(m.diffuse_color);
        if world.lights.is_empty() {
            self.stats.flat += 1;
            return (diffuse, None);
        }
        let specular = Vec3::from(m.specular_color);
        let reflective = Vec3::from(m.reflective_color);
        let mut n = self.normal(ray, hit);
        if n.dot(ray.dir()) > 0.0 {
            n = -n;
        }
        let p = ray.at(hit.t);
        self.stats.ambient += 1;
        let mut color = Vec3::from(world.background.ambient_light) * diffuse;
        let (has_diffuse, has_specular) = (diffuse != Vec3::ZERO, specular != Vec3::ZERO);
        for light in &world.lights {
            if !(has_diffuse || has_specular) {
                break;
            }
            let (to_light, distance, light_color) = match *light {
                super::scene::Light::Directional { direction, color } => (
                    -Vec3::from(direction).normalize_or_zero(),
                    f32::INFINITY,
                    Vec3::from(color),
                ),
                super::scene::Light::Point {
                    position,
                    color,
                    attenuation: [a, b, c],
                } => {
                    let v = Vec3::from(position) - p;
                    let d = v.length();
                    let att = 1.0 / (a + b * d + c * d * d);
                    (v.normalize_or_zero(), d, Vec3::from(color) * att)
                }
            };
            let ndotl = n.dot(to_light);
            if ndotl <= 0.0 || !ndotl.is_finite() {
                continue;
            }
            if self.settings.shadows {
                self.stats.shadow_rays += 1;
                if let Ok(shadow) = Ray::new(p, to_light)
                    && distance > SECONDARY_TMIN
                    && self.occluded(&shadow, SECONDARY_TMIN, distance)
                {
                    continue;
                }
            }
            if has_diffuse {
                self.stats.diffuse += 1;
                color += diffuse * light_color * ndotl;
            }
            if has_specular {
                self.stats.specular += 1;
                let h = (to_light - ray.dir().normalize_or_zero()).normalize_or_zero();
                color += specular * light_color * n.dot(h).max(0.0).powf(m.exponent);
            }
        }
        let w = weight * reflective.max_element();
        if reflective != Vec3::ZERO
            && depth < self.settings.bounces
            && w >= self.settings.min_weight
        {
            let d = ray.dir();
            if let Ok(reflected) = Ray::new(p, d - 2.0 * d.dot(n) * n) {
                self.stats.reflection_rays += 1;
                return (color, Some((reflective, reflected, w)));
            }
        }
        (color, None)
    }
}
