//! The scene flattened for tracing: validated primitives in world space, in
//! scene order, and a bounding-box hierarchy over the bounded ones.
//!
//! # Transforms
//!
//! A `Transform` is applied **at load time, in f32**, wherever the result is
//! again a primitive the core tests take: triangle, polygon and mesh
//! vertices are mapped to world coordinates (each vertex once, so vertices
//! shared in the file stay shared bit for bit); a plane `n · x = o` maps to
//! `(A⁻ᵀn) · y = o + (A⁻ᵀn) · b` for `y = A x + b`; a sphere under a
//! translation and uniform scale keeps a sphere, and a box under a
//! translation and per-axis scale keeps a box. Both arithmetics then decide
//! on the same (rounded) world geometry. Any other transformed sphere or box
//! is an *instance*: the ray is mapped into object space in f32 by the
//! inverse transform, and both arithmetics decide on that same f32 object
//! ray (the ray parameter `t` is the same in both spaces since the direction
//! is mapped linearly, not normalised).
//!
//! # The hierarchy and its padding
//!
//! Bounded world-space primitives (spheres, triangles, polygons, boxes) sit
//! in a median-split BVH of [`slab`](crate::query::slab)-tested boxes; planes and instances are
//! tested for every ray. Each node box is **padded** so that the f32
//! [`slab::fast`](crate::query::slab::fast) test can never reject a ray that exactly meets anything
//! inside it, which lets the exact renderer traverse in f32 and decide only
//! the leaves exactly. The bound (`Bvh::padding`): `slab::fast` computes
//! `t = fl(fl(X − R) · fl(1/D))`, three roundings, so `|t̃ − t| ≤ ε|t|` with
//! `ε = (1 + 2⁻²⁴)³ − 1 < 3.001 · 2⁻²⁴`. If the exact ray meets the unpadded
//! box at `t*`, each exact padded slab end lies at least `δᵢ / |Dᵢ|` beyond
//! `t*`, while its rounding error is at most `ε |X'ᵢ − Rᵢ| / |Dᵢ|`; so
//! `δᵢ ≥ ε (|X'ᵢ| + |Rᵢ|)` keeps every computed slab end on the right side
//! of `t*` and the test answers hit. With `W` a bound on `|Rᵢ|` and
//! `Lᵢ = max(|minᵢ|, |maxᵢ|)` the padding is `δᵢ = 4 · 2⁻²⁴ (Lᵢ + W) + 2⁻⁸⁰`,
//! applied with outward rounding. The argument assumes no overflow or
//! underflow in the slab arithmetic and `|Rᵢ| ≤ W`; `Bvh::padded_ok`
//! checks that (`|Rᵢ| ≤ W`, every non-zero `|Dᵢ|` in `[2⁻⁶⁰, 2⁶⁰]`), and a
//! ray that fails it is traversed with the exact slab test instead (counted
//! in the statistics). Both arithmetics traverse the same padded boxes, so
//! the hierarchy never decides a pixel: only the leaf tests do.

use super::scene::{Background, Camera, Light, MAX_NESTING, Material, Object, Scene, TransformOp};
use crate::geom::{Aabb, GeomError, Plane, Polygon3, Ray, Sphere, Triangle};
use glam::{Affine3A, Mat3, Mat4, Vec3};
use std::path::Path;
use thiserror::Error;

/// Why a scene could not be turned into a [`World`].
#[derive(Debug, Error)]
pub enum WorldError {
    /// A primitive's geometry is invalid.
    #[error("{object}: {source}")]
    Geom {
        /// Which object, e.g. `group[2].transform.sphere`.
        object: String,
        /// What is wrong.
        source: GeomError,
    },
    /// An object names a material the scene does not define.
    #[error("{object}: material {index} is out of range: the scene defines {count} materials")]
    Material {
        /// Which object.
        object: String,
        /// The index.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// A transform is singular, projective or not finite.
    #[error("{object}: {message}")]
    Transform {
        /// Which object.
        object: String,
        /// What is wrong.
        message: String,
    },
    /// The camera cannot make rays.
    #[error("camera: {0}")]
    Camera(String),
    /// A light is invalid.
    #[error("light {index}: {message}")]
    Light {
        /// Which light.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// Groups and transforms nest deeper than [`MAX_NESTING`].
    #[error(
        "groups and transforms nested {depth} deep: nesting deeper than {MAX_NESTING} is refused"
    )]
    Nesting {
        /// How deep the scene nests.
        depth: usize,
    },
    /// A mesh file could not be read: not a regular file, larger than the
    /// limit, unreadable or malformed (the error names the file).
    #[error("{0}")]
    Mesh(#[from] crate::mesh::FileError),
}

/// The kinds of primitive, for statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// [`crate::query::sphere`].
    Sphere,
    /// [`crate::query::plane`].
    Plane,
    /// [`crate::query::barycentric`] or [`crate::query::plucker`].
    Triangle,
    /// [`crate::query::ray_polygon`].
    Polygon,
    /// [`crate::query::slab`].
    Box,
}

impl Kind {
    /// All kinds, in the order statistics print them.
    pub const ALL: [Kind; 5] = [
        Kind::Sphere,
        Kind::Plane,
        Kind::Triangle,
        Kind::Polygon,
        Kind::Box,
    ];

    /// The name statistics print.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kind::Sphere => "sphere",
            Kind::Plane => "plane",
            Kind::Triangle => "triangle",
            Kind::Polygon => "polygon",
            Kind::Box => "box",
        }
    }
}

/// A primitive's geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// A plane.
    Plane(Plane),
    /// A triangle.
    Triangle(Triangle),
    /// A polygon: index into [`World::polygons`].
    Polygon(u32),
    /// A box.
    Box(Aabb),
}

impl Shape {
    /// Its kind.
    pub(crate) fn kind(&self) -> Kind {
        match self {
            Shape::Sphere(_) => Kind::Sphere,
            Shape::Plane(_) => Kind::Plane,
            Shape::Triangle(_) => Kind::Triangle,
            Shape::Polygon(_) => Kind::Polygon,
            Shape::Box(_) => Kind::Box,
        }
    }
}

/// A primitive: geometry, material, and the instance transform if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prim {
    /// The geometry (object space for an instance, else world space).
    pub shape: Shape,
    /// Index into [`World::materials`].
    pub material: u32,
    /// Index into [`World::instances`], for a primitive kept in object space.
    pub instance: Option<u32>,
}

/// The transform of an instanced primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instance {
    /// World to object space.
    pub to_object: Affine3A,
    /// Object-space normals to world space: the inverse transpose.
    pub normal_to_world: Mat3,
}

impl Instance {
    /// The world ray mapped into object space in f32 (`None` if the mapped
    /// direction underflows to zero).
    pub(crate) fn object_ray(&self, ray: &Ray) -> Option<Ray> {
        Ray::new(
            self.to_object.transform_point3(ray.origin()),
            self.to_object.transform_vector3(ray.dir()),
        )
        .ok()
    }
}

/// A validated camera, ready to make rays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraFrame {
    /// Whether the rays are parallel.
    pub orthographic: bool,
    /// Image-plane centre (orthographic) or eye (perspective).
    pub center: Vec3,
    /// Unit view direction.
    pub direction: Vec3,
    /// Unit up, perpendicular to `direction`.
    pub up: Vec3,
    /// Unit `direction × up`: image right.
    pub horizontal: Vec3,
    /// Image-plane width (orthographic) or `2 tan(angle / 2)` (perspective).
    pub extent: f32,
}

impl CameraFrame {
    /// The course's cameras: `up` is made perpendicular to `direction`.
    pub fn new(camera: &Camera) -> Result<Self, WorldError> {
        let (orthographic, center, direction, up, extent) = match *camera {
            Camera::Orthographic {
                center,
                direction,
                up,
                size,
            } => (true, center, direction, up, size),
            Camera::Perspective {
                center,
                direction,
                up,
                angle,
            } => {
                if !(angle > 0.0 && angle < 180.0) {
                    return Err(WorldError::Camera(format!(
                        "angle is {angle}, but must be in (0, 180) degrees"
                    )));
                }
                (
                    false,
                    center,
                    direction,
                    up,
                    2.0 * (angle.to_radians() / 2.0).tan(),
                )
            }
        };
        let (center, direction, up) = (Vec3::from(center), Vec3::from(direction), Vec3::from(up));
        if !(center.is_finite()
            && direction.is_finite()
            && up.is_finite()
            && extent.is_finite()
            && extent > 0.0)
        {
            return Err(WorldError::Camera(
                "center, direction, up and size must be finite, size > 0".into(),
            ));
        }
        let direction = direction
            .try_normalize()
            .ok_or_else(|| WorldError::Camera("direction is zero".into()))?;
        let up = (up - up.dot(direction) * direction)
            .try_normalize()
            .ok_or_else(|| WorldError::Camera("up is zero or parallel to direction".into()))?;
        let horizontal = direction
            .cross(up)
            .try_normalize()
            .ok_or_else(|| WorldError::Camera("up is parallel to direction".into()))?;
        Ok(CameraFrame {
            orthographic,
            center,
            direction,
            up,
            horizontal,
            extent,
        })
    }

    /// The ray through the centre of pixel `(i, j)` of a `width × height`
    /// image, row 0 at the top. Computed in f32; both arithmetics use it
    /// as it is. The vertical extent is the horizontal one times
    /// `height / width`.
    pub fn ray(&self, i: u32, j: u32, width: u32, height: u32) -> Option<Ray> {
        let x = (i as f32 + 0.5) / width as f32 - 0.5;
        let y = 0.5 - (j as f32 + 0.5) / height as f32;
        let sx = x * self.extent;
        let sy = y * self.extent * (height as f32 / width as f32);
        if self.orthographic {
            Ray::new(
                self.center + self.horizontal * sx + self.up * sy,
                self.direction,
            )
            .ok()
        } else {
            let d = self.direction + self.horizontal * sx + self.up * sy;
            Ray::new(self.center, d.normalize()).ok()
        }
    }

    /// A bound on `|R|∞` of the camera's rays for images of aspect
    /// `height / width <= 4`.
    fn origin_bound(&self) -> f32 {
        let c = self.center.abs().max_element();
        if self.orthographic {
            c + 4.0 * self.extent
        } else {
            c
        }
    }
}

/// A node of the hierarchy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// The box of the primitives below, as computed.
    pub bounds: Aabb,
    /// `bounds` padded by `Bvh::padding`.
    pub padded: Aabb,
    /// Inner node: the children; leaf: `u32::MAX`.
    pub left: u32,
    /// Inner node: the second child.
    pub right: u32,
    /// Leaf: first index into [`Bvh::order`].
    pub first: u32,
    /// Leaf: how many primitives.
    pub count: u32,
    /// Inner node: the split axis (`right` holds the larger centroids).
    pub axis: u8,
}

/// A bounding-box hierarchy over primitive indices.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Bvh {
    /// The nodes; the root is 0.
    pub nodes: Vec<Node>,
    /// Primitive indices, leaf by leaf.
    pub order: Vec<u32>,
    /// The bound `W` on ray origins the padding assumes.
    pub origin_bound: f32,
}

/// Primitives per leaf.
const LEAF: usize = 4;

impl Bvh {
    /// Builds over `items` (primitive index, bounds), splitting at the
    /// median centroid along the axis of largest centroid spread.
    pub(crate) fn build(mut items: Vec<(u32, Aabb)>, origin_bound: f32) -> Bvh {
        let mut bvh = Bvh {
            nodes: Vec::new(),
            order: Vec::with_capacity(items.len()),
            origin_bound,
        };
        if !items.is_empty() {
            bvh.split(&mut items);
        }
        bvh
    }

    fn split(&mut self, items: &mut [(u32, Aabb)]) -> u32 {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let (mut clo, mut chi) = (lo, hi);
        for (_, b) in items.iter() {
            lo = lo.min(b.min());
            hi = hi.max(b.max());
            let c = centroid(b);
            clo = clo.min(c);
            chi = chi.max(c);
        }
        let bounds = Aabb::new(lo, hi).unwrap_or_else(|_| unreachable_box());
        let index = self.nodes.len() as u32;
        self.nodes.push(Node {
            bounds,
            padded: self.padding(&bounds),
            left: u32::MAX,
            right: u32::MAX,
            first: self.order.len() as u32,
            count: 0,
            axis: 0,
        });
        if items.len() <= LEAF {
            self.order.extend(items.iter().map(|(p, _)| *p));
            self.nodes[index as usize].count = items.len() as u32;
            return index;
        }
        let axis = (chi - clo).max_position();
        let mid = items.len() / 2;
        items.select_nth_unstable_by(mid, |a, b| {
            centroid(&a.1)[axis].total_cmp(&centroid(&b.1)[axis])
        });
        let (left, right) = items.split_at_mut(mid);
        let l = self.split(left);
        let r = self.split(right);
        let node = &mut self.nodes[index as usize];
        node.left = l;
        node.right = r;
        node.axis = axis as u8;
        index
    }

    /// The padded box (see the module doc): `δᵢ = 4 · 2⁻²⁴ (Lᵢ + W) + 2⁻⁸⁰`,
    /// rounded up, subtracted from `min` and added to `max` with outward
    /// rounding.
    pub(crate) fn padding(&self, b: &Aabb) -> Aabb {
        let (lo, hi) = (b.min(), b.max());
        let w = f64::from(self.origin_bound);
        let mut plo = lo;
        let mut phi = hi;
        for i in 0..3 {
            let l = f64::from(lo[i].abs().max(hi[i].abs()));
            let delta = (4.0 * f64::from(f32::EPSILON) / 2.0 * (l + w) + 2f64.powi(-80)) as f32;
            let delta = delta.next_up();
            plo[i] = (lo[i] - delta).next_down();
            phi[i] = (hi[i] + delta).next_up();
        }
        Aabb::new(plo, phi).unwrap_or(*b)
    }

    /// Whether the padding guarantees `slab::fast` for this ray (see the
    /// module doc); otherwise traversal must use the exact slab test.
    pub(crate) fn padded_ok(&self, ray: &Ray) -> bool {
        let (o, d) = (ray.origin(), ray.dir());
        let small = 2f32.powi(-60);
        let big = 2f32.powi(60);
        o.abs().max_element() <= self.origin_bound
            && (0..3).all(|i| d[i] == 0.0 || (d[i].abs() >= small && d[i].abs() <= big))
    }
}

fn centroid(b: &Aabb) -> Vec3 {
    b.min() * 0.5 + b.max() * 0.5
}

fn unreachable_box() -> Aabb {
    // Bounds of validated finite primitives are always a valid box.
    Aabb::new(Vec3::ZERO, Vec3::ZERO).unwrap_or_else(|_| unreachable!())
}

/// The scene ready to trace.
#[derive(Debug, Clone)]
pub struct World {
    /// All primitives in scene order: the index is the tie rule's order.
    pub prims: Vec<Prim>,
    /// Polygon vertex lists, referred to by [`Shape::Polygon`].
    pub polygons: Vec<Polygon3>,
    /// Instance transforms, referred to by [`Prim::instance`].
    pub instances: Vec<Instance>,
    /// Materials; the last is the default white used for objects without one.
    pub materials: Vec<Material>,
    /// The lights, directions and colours as given.
    pub lights: Vec<Light>,
    /// Background and ambient light.
    pub background: Background,
    /// The camera.
    pub camera: CameraFrame,
    /// Whether the scene enables shadow rays.
    pub shadows: bool,
    /// The hierarchy over bounded primitives.
    pub bvh: Bvh,
    /// The hierarchy over the bounded primitives the exact engine does not
    /// decide (all but [`World::triangles`]'): what an exact closest-hit
    /// query walks beside the engine (empty without triangles).
    pub rest: Bvh,
    /// Primitives tested for every ray: planes and instances.
    pub unbounded: Vec<u32>,
    /// Every triangle primitive (all are in world space) as one mesh for
    /// the exact closest-hit engine ([`crate::query::closest_hit::engine`]), in scene order:
    /// the mesh's triangle `k` is primitive `triangle_prims[k]`. `None`
    /// when the scene has no triangle.
    pub triangles: Option<std::sync::Arc<crate::query::closest_hit::engine::Scene>>,
    /// The primitive index of each triangle of [`World::triangles`],
    /// ascending.
    pub triangle_prims: Vec<u32>,
}

impl World {
    /// Flattens and validates `scene`; mesh files are read relative to `dir`
    /// (regular files of at most
    /// [`DEFAULT_MAX_BYTES`](crate::mesh::DEFAULT_MAX_BYTES)).
    pub fn build(scene: &Scene, dir: &Path) -> Result<World, WorldError> {
        World::build_limited(scene, dir, crate::mesh::DEFAULT_MAX_BYTES)
    }

    /// [`World::build`] reading mesh files of at most `max_mesh_bytes`
    /// (checked before reading). Scenes nested deeper than [`MAX_NESTING`]
    /// are refused first: the flattening recurses once per level.
    pub(crate) fn build_limited(
        scene: &Scene,
        dir: &Path,
        max_mesh_bytes: u64,
    ) -> Result<World, WorldError> {
        let depth = scene.group.nesting();
        if depth > MAX_NESTING {
            return Err(WorldError::Nesting { depth });
        }
        let camera = CameraFrame::new(&scene.camera)?;
        for (index, light) in scene.lights.iter().enumerate() {
            let ok = match light {
                Light::Directional { direction, color } => {
                    Vec3::from(*direction).is_finite()
                        && Vec3::from(*direction) != Vec3::ZERO
                        && Vec3::from(*color).is_finite()
                }
                Light::Point {
                    position,
                    color,
                    attenuation,
                } => [position, color, attenuation]
                    .iter()
                    .all(|v| Vec3::from(**v).is_finite()),
            };
            if !ok {
                return Err(WorldError::Light {
                    index,
                    message: "vectors must be finite and a direction non-zero".into(),
                });
            }
        }
        let mut materials = scene.materials.clone();
        materials.push(Material::diffuse([1.0; 3]));
        let mut b = Builder {
            dir,
            max_mesh_bytes,
            world: World {
                prims: Vec::new(),
                polygons: Vec::new(),
                instances: Vec::new(),
                materials,
                lights: scene.lights.clone(),
                background: scene.background.clone(),
                camera,
                shadows: scene.shadows,
                bvh: Bvh::default(),
                rest: Bvh::default(),
                unbounded: Vec::new(),
                triangles: None,
                triangle_prims: Vec::new(),
            },
            bounded: Vec::new(),
        };
        b.object(&scene.group, &Affine3A::IDENTITY, "group")?;
        let mut world = b.world;
        let scene_bound = b
            .bounded
            .iter()
            .map(|(_, a)| a.min().abs().max(a.max().abs()).max_element())
            .fold(0.0f32, f32::max);
        let origin_bound = 2.0 * scene_bound.max(camera.origin_bound()) + 1.0;
        let bounded = b.bounded;
        world.bvh = Bvh::build(bounded.clone(), origin_bound);
        world.triangles = world.triangle_mesh();
        if world.triangles.is_some() {
            let rest = bounded
                .into_iter()
                .filter(|&(p, _)| !world.in_engine(p))
                .collect();
            world.rest = Bvh::build(rest, origin_bound);
        }
        Ok(world)
    }

    /// The triangle primitives as one mesh (three vertices each: the
    /// engine decides from coordinates, so sharing them changes nothing),
    /// and fills [`World::triangle_prims`].
    fn triangle_mesh(
        &mut self,
    ) -> Option<std::sync::Arc<crate::query::closest_hit::engine::Scene>> {
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for (p, prim) in self.prims.iter().enumerate() {
            if let (Shape::Triangle(t), None) = (prim.shape, prim.instance) {
                let k = vertices.len() as u32;
                vertices.extend(t.vertices());
                triangles.push([k, k + 1, k + 2]);
                self.triangle_prims.push(p as u32);
            }
        }
        let mesh = crate::mesh::Mesh::new(vertices, triangles).ok()?;
        Some(std::sync::Arc::new(
            crate::query::closest_hit::engine::Scene::new(mesh),
        ))
    }

    /// Whether primitive `prim` is a triangle of [`World::triangles`].
    pub(crate) fn in_engine(&self, prim: u32) -> bool {
        let p = &self.prims[prim as usize];
        matches!((p.shape, p.instance), (Shape::Triangle(_), None)) && self.triangles.is_some()
    }

    /// The material of primitive `prim`.
    pub(crate) fn material(&self, prim: u32) -> &Material {
        &self.materials[self.prims[prim as usize].material as usize]
    }
}

struct Builder<'a> {
    dir: &'a Path,
    max_mesh_bytes: u64,
    world: World,
    bounded: Vec<(u32, Aabb)>,
}

fn geom(object: &str) -> impl FnOnce(GeomError) -> WorldError + '_ {
    move |source| WorldError::Geom {
        object: object.to_string(),
        source,
    }
}

impl Builder<'_> {
    fn material(&self, material: Option<usize>, object: &str) -> Result<u32, WorldError> {
        let count = self.world.materials.len() - 1;
        match material {
            None => Ok(count as u32),
            Some(index) if index < count => Ok(index as u32),
            Some(index) => Err(WorldError::Material {
                object: object.to_string(),
                index,
                count,
            }),
        }
    }

    fn push(
        &mut self,
        shape: Shape,
        material: u32,
        instance: Option<Instance>,
        bounds: Option<Aabb>,
    ) {
        let index = self.world.prims.len() as u32;
        let instance = instance.map(|i| {
            self.world.instances.push(i);
            (self.world.instances.len() - 1) as u32
        });
        self.world.prims.push(Prim {
            shape,
            material,
            instance,
        });
        match bounds {
            Some(b) if instance.is_none() => self.bounded.push((index, b)),
            _ => self.world.unbounded.push(index),
        }
    }

    fn triangle(
        &mut self,
        v: [Vec3; 3],
        m: &Affine3A,
        material: u32,
        object: &str,
    ) -> Result<(), WorldError> {
        let [a, b, c] = v.map(|p| m.transform_point3(p));
        let t = Triangle::new(a, b, c).map_err(geom(object))?;
        let bounds = Aabb::new(a.min(b).min(c), a.max(b).max(c)).map_err(geom(object))?;
        self.push(Shape::Triangle(t), material, None, Some(bounds));
        Ok(())
    }

    fn object(&mut self, o: &Object, m: &Affine3A, name: &str) -> Result<(), WorldError> {
        match o {
            Object::Group { objects } => {
                for (k, child) in objects.iter().enumerate() {
                    self.object(child, m, &format!("{name}[{k}]"))?;
                }
            }
            Object::Transform { ops, object } => {
                let name = format!("{name}.transform");
                let local = transform_matrix(ops).map_err(|message| WorldError::Transform {
                    object: name.clone(),
                    message,
                })?;
                self.object(object, &(*m * local), &name)?;
            }
            Object::Triangle { vertices, material } => {
                let name = format!("{name}.triangle");
                let material = self.material(*material, &name)?;
                self.triangle(vertices.map(Vec3::from), m, material, &name)?;
            }
            Object::Mesh { obj_file, material } => {
                let name = format!("{name}.mesh");
                let material = self.material(*material, &name)?;
                let path = self.dir.join(obj_file);
                let (mesh, _) = crate::mesh::read_obj_file::<f32>(&path, self.max_mesh_bytes)?;
                let world: Vec<Vec3> = mesh
                    .vertices()
                    .iter()
                    .map(|v| m.transform_point3(*v))
                    .collect();
                for (k, t) in mesh.triangles().iter().enumerate() {
                    let v = t.map(|i| world[i as usize]);
                    self.triangle(
                        v,
                        &Affine3A::IDENTITY,
                        material,
                        &format!("{name}.triangle[{k}]"),
                    )?;
                }
            }
            Object::Polygon { vertices, material } => {
                let name = format!("{name}.polygon");
                let material = self.material(*material, &name)?;
                let v: Vec<Vec3> = vertices
                    .iter()
                    .map(|p| m.transform_point3(Vec3::from(*p)))
                    .collect();
                let lo = v.iter().fold(Vec3::splat(f32::INFINITY), |a, p| a.min(*p));
                let hi = v
                    .iter()
                    .fold(Vec3::splat(f32::NEG_INFINITY), |a, p| a.max(*p));
                let polygon = Polygon3::new(v).map_err(geom(&name))?;
                let bounds = Aabb::new(lo, hi).map_err(geom(&name))?;
                self.world.polygons.push(polygon);
                let k = (self.world.polygons.len() - 1) as u32;
                self.push(Shape::Polygon(k), material, None, Some(bounds));
            }
            Object::Plane {
                normal,
                offset,
                material,
            } => {
                let name = format!("{name}.plane");
                let material = self.material(*material, &name)?;
                let inv_t = m.matrix3.inverse().transpose();
                let n = Mat3::from(inv_t) * Vec3::from(*normal);
                let o = *offset + n.dot(Vec3::from(m.translation));
                let plane = Plane::new(n, o).map_err(geom(&name))?;
                self.push(Shape::Plane(plane), material, None, None);
            }
            Object::Sphere {
                center,
                radius,
                material,
            } => {
                let name = format!("{name}.sphere");
                let material = self.material(*material, &name)?;
                let a = Mat3::from(m.matrix3);
                let s = a.x_axis.x;
                let uniform = a == Mat3::from_diagonal(Vec3::splat(s));
                if uniform {
                    let sphere =
                        Sphere::new(m.transform_point3(Vec3::from(*center)), s.abs() * *radius)
                            .map_err(geom(&name))?;
                    let (c, r) = (sphere.center(), sphere.radius());
                    let lo = (c - Vec3::splat(r)).to_array().map(f32::next_down);
                    let hi = (c + Vec3::splat(r)).to_array().map(f32::next_up);
                    let bounds = Aabb::new(Vec3::from(lo), Vec3::from(hi)).map_err(geom(&name))?;
                    self.push(Shape::Sphere(sphere), material, None, Some(bounds));
                } else {
                    let sphere = Sphere::new(Vec3::from(*center), *radius).map_err(geom(&name))?;
                    let instance = instance(m, &name)?;
                    self.push(Shape::Sphere(sphere), material, Some(instance), None);
                }
            }
            Object::Box { min, max, material } => {
                let name = format!("{name}.box");
                let material = self.material(*material, &name)?;
                let a = Mat3::from(m.matrix3);
                let diagonal =
                    a == Mat3::from_diagonal(Vec3::new(a.x_axis.x, a.y_axis.y, a.z_axis.z));
                if diagonal {
                    let p = m.transform_point3(Vec3::from(*min));
                    let q = m.transform_point3(Vec3::from(*max));
                    // The course's box is given as min/max; a negative scale swaps them.
                    let b = Aabb::new(p.min(q), p.max(q)).map_err(geom(&name))?;
                    Aabb::new(Vec3::from(*min), Vec3::from(*max)).map_err(geom(&name))?;
                    self.push(Shape::Box(b), material, None, Some(b));
                } else {
                    let b = Aabb::new(Vec3::from(*min), Vec3::from(*max)).map_err(geom(&name))?;
                    let instance = instance(m, &name)?;
                    self.push(Shape::Box(b), material, Some(instance), None);
                }
            }
        }
        Ok(())
    }
}

fn instance(m: &Affine3A, name: &str) -> Result<Instance, WorldError> {
    let inv = m.inverse();
    if !inv.is_finite() {
        return Err(WorldError::Transform {
            object: name.to_string(),
            message: "the transform is singular".into(),
        });
    }
    Ok(Instance {
        to_object: inv,
        normal_to_world: Mat3::from(inv.matrix3).transpose(),
    })
}

/// The matrix of a transform list: `M = T₁ · T₂ · …`, so the first listed
/// is applied last.
pub(crate) fn transform_matrix(ops: &[TransformOp]) -> Result<Affine3A, String> {
    let mut m = Affine3A::IDENTITY;
    for op in ops {
        let t = match *op {
            TransformOp::Translate(v) => Affine3A::from_translation(Vec3::from(v)),
            TransformOp::Scale(v) => Affine3A::from_scale(Vec3::from(v)),
            TransformOp::UniformScale(s) => Affine3A::from_scale(Vec3::splat(s)),
            TransformOp::XRotate(d) => Affine3A::from_rotation_x(d.to_radians()),
            TransformOp::YRotate(d) => Affine3A::from_rotation_y(d.to_radians()),
            TransformOp::ZRotate(d) => Affine3A::from_rotation_z(d.to_radians()),
            TransformOp::Rotate { axis, degrees } => {
                let axis = Vec3::from(axis)
                    .try_normalize()
                    .ok_or_else(|| "Rotate needs a non-zero axis".to_string())?;
                Affine3A::from_axis_angle(axis, degrees.to_radians())
            }
            TransformOp::Matrix(rows) => {
                let m4 = Mat4::from_cols_array(&rows).transpose();
                if m4.row(3) != glam::Vec4::W {
                    return Err(
                        "a Matrix's last row must be 0 0 0 1 (projective maps are not supported)"
                            .into(),
                    );
                }
                Affine3A::from_mat4(m4)
            }
        };
        m *= t;
    }
    if !m.is_finite() || m.matrix3.determinant() == 0.0 {
        return Err("the transform is singular or not finite".into());
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Interval;
    use crate::query::slab;

    #[test]
    fn transforms_compose_as_written_the_first_applied_last() {
        let m = transform_matrix(&[
            TransformOp::Translate([1.0, 0.0, 0.0]),
            TransformOp::UniformScale(2.0),
        ])
        .unwrap();
        assert_eq!(m.transform_point3(Vec3::X), Vec3::new(3.0, 0.0, 0.0));
        let rows = [
            2.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        assert_eq!(transform_matrix(&[TransformOp::Matrix(rows)]).unwrap(), m);
        let r = transform_matrix(&[TransformOp::ZRotate(90.0)]).unwrap();
        assert!((r.transform_point3(Vec3::X) - Vec3::Y).length() < 1e-6);
        assert!(transform_matrix(&[TransformOp::Scale([1.0, 0.0, 1.0])]).is_err());
    }

    #[test]
    fn a_uniformly_scaled_sphere_stays_a_world_sphere_and_a_stretched_one_is_an_instance() {
        let scene = |op: TransformOp| Scene {
            camera: Camera::Orthographic {
                center: [0.0, 0.0, 10.0],
                direction: [0.0, 0.0, -1.0],
                up: [0.0, 1.0, 0.0],
                size: 1.0,
            },
            background: Background::default(),
            lights: vec![],
            materials: vec![],
            group: Object::Transform {
                ops: vec![TransformOp::Translate([1.0, 2.0, 3.0]), op],
                object: Box::new(Object::Sphere {
                    center: [0.0; 3],
                    radius: 1.0,
                    material: None,
                }),
            },
            shadows: false,
        };
        let w = World::build(&scene(TransformOp::UniformScale(2.0)), Path::new(".")).unwrap();
        assert_eq!(
            w.prims[0].shape,
            Shape::Sphere(Sphere::new(Vec3::new(1.0, 2.0, 3.0), 2.0).unwrap())
        );
        assert!(w.prims[0].instance.is_none() && w.unbounded.is_empty());
        let w = World::build(&scene(TransformOp::Scale([1.0, 2.0, 1.0])), Path::new(".")).unwrap();
        assert!(w.prims[0].instance.is_some());
        assert_eq!(w.unbounded, [0]);
    }

    /// A small deterministic generator (xorshift).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn coord(&mut self, scale: f32) -> f32 {
            (self.next() * 2.0 - 1.0) * scale
        }
    }

    #[test]
    fn a_padded_box_passes_the_fast_slab_test_for_every_ray_that_exactly_touches_the_box() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut grazing = 0;
        for k in 0..20_000 {
            let scale = [1.0, 1e3, 1e-3][k % 3];
            let lo = Vec3::new(rng.coord(scale), rng.coord(scale), rng.coord(scale));
            let hi = lo + Vec3::new(rng.next(), rng.next(), rng.next()) * scale;
            let aabb = Aabb::new(lo, hi).unwrap();
            // Aim at a corner, an edge point or a face point of the box.
            let mut target = lo + (hi - lo) * Vec3::new(rng.next(), rng.next(), rng.next());
            for i in 0..3 {
                if rng.next() < 0.6 {
                    target[i] = if rng.next() < 0.5 { lo[i] } else { hi[i] };
                }
            }
            let origin = Vec3::new(
                rng.coord(4.0 * scale),
                rng.coord(4.0 * scale),
                rng.coord(4.0 * scale),
            );
            let Ok(ray) = Ray::new(origin, target - origin) else {
                continue;
            };
            let bvh = Bvh {
                origin_bound: 5.0 * scale,
                ..Bvh::default()
            };
            assert!(bvh.padded_ok(&ray) || (target - origin).abs().min_element() < 2f32.powi(-60));
            let interval = Interval::default();
            let input = slab::Input {
                ray,
                interval,
                aabb,
            };
            if slab::reference(&input).is_some() && bvh.padded_ok(&ray) {
                let fast = slab::FastRay::new(&ray, &interval);
                assert!(
                    slab::fast(&fast, &bvh.padding(&aabb)).is_some(),
                    "{ray:?} {aabb:?}"
                );
                grazing += usize::from(slab::fast(&fast, &aabb).is_none());
            }
        }
        // The unpadded fast test does lose some of these rays: the padding matters.
        assert!(grazing > 0);
    }
}
