//! Where a renderer fails on a mesh, as a picture: what `judge --report`
//! draws beside `report.md` for each mesh its closest-hit claims name.
//!
//! The mesh is rendered by rayproof's exact closest-hit engine
//! ([`crate::query::closest_hit::engine`]) from a perspective camera framing its bounding box
//! (from the `+z` side, a little above and to the right), shaded by a
//! headlight (the cosine between the view ray and the face normal). Each
//! failing claim's point is then drawn as a dot of its verdict's colour:
//! the exact closest hit point for a false miss (red: a crack; violet: a
//! graze) or a wrong prim (brown: farther; orange-brown: missed), the
//! claimed point for a false hit (orange). A dot hidden behind the surface
//! seen at its pixel is drawn hollow.

use super::image::Image;
use crate::query::closest_hit::engine::Scene;
use glam::{DVec3, Vec3};

/// What a dot stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A false miss through the surface.
    Crack,
    /// A false miss at a silhouette (or unclassed).
    Graze,
    /// A claimed hit where the exact ray misses.
    FalseHit,
    /// A claim of a triangle farther than the closest.
    Farther,
    /// A claim of a triangle the ray does not meet.
    Missed,
}

impl Kind {
    /// The dot's colour (sRGB in `[0, 1]`).
    pub fn rgb(self) -> [f32; 3] {
        let c = |r: u8, g: u8, b: u8| {
            [
                f32::from(r) / 255.0,
                f32::from(g) / 255.0,
                f32::from(b) / 255.0,
            ]
        };
        match self {
            Kind::Crack => c(0xe3, 0x1a, 0x1c),
            Kind::Graze => c(0x6a, 0x3d, 0x9a),
            Kind::FalseHit => c(0xff, 0x7f, 0x00),
            Kind::Farther => c(0xb1, 0x59, 0x28),
            Kind::Missed => c(0xd9, 0x8c, 0x3f),
        }
    }

    /// The legend's words.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Crack => "false miss, crack",
            Kind::Graze => "false miss, graze",
            Kind::FalseHit => "false hit",
            Kind::Farther => "wrong prim, farther",
            Kind::Missed => "wrong prim, missed",
        }
    }
}

/// The camera: eye, and the view's orthonormal frame, and the focal scale.
struct Camera {
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    focal: f64,
}

impl Camera {
    fn framing(scene: &Scene) -> Camera {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for v in scene.mesh().vertices() {
            let v = v.as_dvec3();
            lo = lo.min(v);
            hi = hi.max(v);
        }
        let centre = (lo + hi) / 2.0;
        let radius = ((hi - lo).length() / 2.0).max(1e-30);
        let from = DVec3::new(0.35, 0.3, 1.0).normalize();
        let eye = centre + from * radius * 2.8;
        let forward = (centre - eye).normalize();
        let right = forward.cross(DVec3::Y).normalize_or(DVec3::X);
        let up = right.cross(forward);
        Camera {
            eye,
            forward,
            right,
            up,
            focal: 2.4,
        }
    }

    /// The ray through pixel centre `(i, j)` of a `size × size` image.
    fn ray(&self, i: u32, j: u32, size: u32) -> DVec3 {
        let s = f64::from(size);
        let x = (f64::from(i) + 0.5) / s * 2.0 - 1.0;
        let y = 1.0 - (f64::from(j) + 0.5) / s * 2.0;
        (self.forward * self.focal + self.right * x + self.up * y).normalize()
    }

    /// The pixel a point projects to, and its distance along the view.
    fn project(&self, p: DVec3, size: u32) -> Option<(i64, i64, f64)> {
        let v = p - self.eye;
        let z = v.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let (x, y) = (
            v.dot(self.right) / z * self.focal,
            v.dot(self.up) / z * self.focal,
        );
        let s = f64::from(size);
        Some((
            ((x + 1.0) / 2.0 * s) as i64,
            ((1.0 - y) / 2.0 * s) as i64,
            v.length(),
        ))
    }
}

/// The picture of `scene` with `marks` (a point and what it stands for),
/// `size × size` pixels.
pub fn picture(scene: &Scene, marks: &[([f64; 3], Kind)], size: u32) -> Image {
    use crate::geom::{Interval, Ray};
    use crate::query::Conventions;
    let cam = Camera::framing(scene);
    let n = (size * size) as usize;
    let mut pixels = vec![[1.0f32; 3]; n];
    let mut depth = vec![f64::INFINITY; n];
    for j in 0..size {
        for i in 0..size {
            let d = cam.ray(i, j, size);
            let Ok(ray) = Ray::new(cam.eye.as_vec3(), d.as_vec3()) else {
                continue;
            };
            let hit = scene.closest_hit(&ray, &Interval::default(), &Conventions::default());
            let (Some(t), Some(&prim)) = (hit.t.as_ref(), hit.prims.first()) else {
                continue;
            };
            let [a, b, c] = scene.mesh().triangle(prim).map(Vec3::as_dvec3);
            let normal = (b - a).cross(c - a).normalize_or_zero();
            let shade = (0.25 + 0.7 * normal.dot(d).abs()) as f32;
            let k = (j * size + i) as usize;
            pixels[k] = [shade * 0.93, shade * 0.95, shade];
            depth[k] = t.approx() * ray.dir().as_dvec3().length();
        }
    }
    let mut image = Image {
        width: size,
        height: size,
        pixels,
    };
    // Dots: 5×5 (hollow when hidden behind the surface at their pixel).
    for &(p, kind) in marks {
        let Some((x, y, dist)) = cam.project(DVec3::from(p), size) else {
            continue;
        };
        let (xi, yi) = (
            x.clamp(0, i64::from(size) - 1),
            y.clamp(0, i64::from(size) - 1),
        );
        if xi != x || yi != y {
            continue;
        }
        let k = (yi as u32 * size + xi as u32) as usize;
        let hidden = dist > depth[k] * (1.0 + 1e-3) + 1e-9;
        for dy in -2i64..=2 {
            for dx in -2i64..=2 {
                let ring = dx.abs() == 2 || dy.abs() == 2;
                if hidden && !ring {
                    continue;
                }
                let (px, py) = (x + dx, y + dy);
                if px < 0 || py < 0 || px >= i64::from(size) || py >= i64::from(size) {
                    continue;
                }
                image.pixels[(py as u32 * size + px as u32) as usize] = kind.rgb();
            }
        }
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Mesh;

    #[test]
    fn a_mark_on_the_surface_is_drawn_in_its_colour_and_the_mesh_is_shaded() {
        let mesh = Mesh::new(
            vec![
                Vec3::new(-1.0, -1.0, 0.0),
                Vec3::new(1.0, -1.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(-1.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap();
        let scene = Scene::new(mesh);
        let img = picture(&scene, &[([0.0, 0.0, 0.0], Kind::Crack)], 64);
        let crack = img
            .pixels
            .iter()
            .filter(|p| **p == Kind::Crack.rgb())
            .count();
        assert_eq!(crack, 25, "a full 5×5 dot");
        let shaded = img.pixels.iter().filter(|p| p[0] < 0.99).count();
        assert!(shaded > 500, "{shaded} shaded pixels");
        // A point behind the square, seen through it: a hollow dot.
        let behind = picture(&scene, &[([0.0, 0.0, -0.5], Kind::FalseHit)], 64);
        let dot = behind
            .pixels
            .iter()
            .filter(|p| **p == Kind::FalseHit.rgb())
            .count();
        assert_eq!(dot, 16, "a ring of 16");
    }
}
