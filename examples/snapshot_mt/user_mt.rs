//! The renderer author's own function under test: Möller–Trumbore, and
//! the same with a one-character regression. Shared by the snapshot test
//! (`examples/snapshot_mt/main.rs`) and the fuzz target
//! (`fuzz/fuzz_targets/user_mt.rs`), as a renderer's own module would be.

use glam::Vec3;
use rayproof::trial::Ray;

/// Möller–Trumbore as the paper writes it, two-sided: the edge test keeps
/// `u + v <= 1`, so a ray through the edge opposite `a` hits.
pub fn moller_trumbore(ray: &Ray, tri: &[Vec3; 3]) -> Option<f32> {
    mt(ray, tri, false)
}

/// The same with `u + v < 1`: a one-character regression that drops hits
/// on the edge `b`–`c`.
pub fn moller_trumbore_regressed(ray: &Ray, tri: &[Vec3; 3]) -> Option<f32> {
    mt(ray, tri, true)
}

fn mt(ray: &Ray, [a, b, c]: &[Vec3; 3], regressed: bool) -> Option<f32> {
    let (e1, e2) = (*b - *a, *c - *a);
    let p = ray.dir.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let s = ray.origin - *a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = ray.dir.dot(q) / det;
    let inside = if regressed {
        u >= 0.0 && v >= 0.0 && u + v < 1.0
    } else {
        u >= 0.0 && v >= 0.0 && u + v <= 1.0
    };
    if !inside {
        return None;
    }
    let t = e2.dot(q) / det;
    (ray.tmin <= t && t <= ray.tmax).then_some(t)
}
