//! f64 cases for renderers that compute in f64: every f32 class widened
//! (exactly: the same geometry, in f64), and three classes built to trouble
//! f64 arithmetic as the f32 ones trouble f32:
//!
//! * `near_boundary_f64`: a ray exactly through a vertex or edge (a box
//!   corner or edge, a polygon vertex or edge point for 2D tests) whose
//!   direction (2D: point) is then nudged by 1 to 8 **f64** ulps;
//! * `huge_tiny_f64`: a random case scaled by `2^±300` or `2^±600`, exact,
//!   where degree-3 products of f64 coordinates overflow or underflow;
//! * `far_offset_f64`: an edge-aimed case scaled by `2^16` and moved
//!   `2^40` away (both exact), where f64 differences cancel.
//!
//! Like the f32 classes, a case is addressed by `(seed, test, class,
//! index)`, so shards are disjoint and any case can be rebuilt alone.

use super::generate;
use crate::Query64;
use crate::case::widen;
use crate::classes::Rng;
use crate::geom::RayOf;
use crate::query::Probe;
use glam::{DVec2, DVec3};

/// The classes only f64 cases have.
pub const F64_CLASSES: [&str; 3] = ["near_boundary_f64", "huge_tiny_f64", "far_offset_f64"];

/// The classes of `test` in f64: its f32 classes (widened) and [`F64_CLASSES`].
pub fn class_names(test: &str) -> Vec<&'static str> {
    let mut v = generate::class_names(test);
    if !v.is_empty() {
        v.extend(F64_CLASSES);
    }
    v
}

fn nudge64(rng: &mut Rng, x: f64) -> f64 {
    let steps = rng.int(1, 8);
    let up = rng.coin();
    (0..steps).fold(x, |y, _| if up { y.next_up() } else { y.next_down() })
}

/// Nudges a case's ray direction (2D: its point) by a few f64 ulps.
fn nudge_case(rng: &mut Rng, q: &Query64) -> Option<Query64> {
    let mut nudged = |v: DVec3| {
        let first = rng.int(0, 2) as usize;
        let mut out = v;
        for k in 0..3 {
            if k == first || rng.coin() {
                out[k] = nudge64(rng, v[k]);
            }
        }
        out
    };
    let probe = match q.probe() {
        Probe::Ray(ray, interval) => {
            Probe::Ray(RayOf::new(ray.origin(), nudged(ray.dir())).ok()?, interval)
        }
        Probe::Point(p) => {
            let moved = nudged(DVec3::new(p.x, p.y, 0.0));
            Probe::Point(DVec2::new(moved.x, moved.y))
        }
    };
    q.with_probe(probe)
}

/// The f32 class an f64 class starts from.
fn base_class(test: &str, class: &str) -> Option<&'static str> {
    crate::with_test_named!(
        test,
        |T| T::F64_BASES
            .iter()
            .find(|(c, _)| *c == class)
            .map(|(_, b)| *b),
        None
    )
}

/// Case `index` of `class` for `test` in f64: the queries (several for a
/// mesh group), or `None` for an unknown test or class.
pub fn generate64(test: &str, class: &str, seed: u64, index: u64) -> Option<Vec<Query64>> {
    if !F64_CLASSES.contains(&class) {
        let g = generate::generate(test, class, seed, index)?;
        return Some(g.queries.iter().map(widen).collect());
    }
    let base = base_class(test, class)?;
    let mut rng = Rng::for_case(seed, test, class, index);
    // Draw until the transformed case is valid (as the f32 classes do).
    for attempt in 0..64u64 {
        let g = generate::generate(test, base, seed ^ 0x6464, index.wrapping_mul(64) + attempt)?;
        let wide: Vec<Query64> = g.queries.iter().map(widen).collect();
        let out: Option<Vec<Query64>> = match class {
            "near_boundary_f64" => wide.iter().map(|q| nudge_case(&mut rng, q)).collect(),
            "huge_tiny_f64" => {
                let e = rng.pick(&[300i32, -300, 600, -600]);
                let s = 2f64.powi(e);
                wide.iter().map(|q| q.map(&|x| x * s, &|x| x * s)).collect()
            }
            "far_offset_f64" => {
                let off = 2f64.powi(40) * if rng.coin() { 1.0 } else { -1.0 };
                let s = 2f64.powi(16);
                wide.iter()
                    .map(|q| q.map(&|x| x * s + off, &|x| x * s))
                    .collect()
            }
            _ => None,
        };
        if let Some(v) = out {
            return Some(v);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "rug")]
    #[test]
    fn f64_classes_are_deterministic_and_decided_alike_by_both_exact_oracles() {
        for test in crate::TEST_NAMES {
            for class in F64_CLASSES {
                for i in 0..40 {
                    let a = generate64(test, class, 3, i).expect("a case");
                    assert_eq!(Some(a.clone()), generate64(test, class, 3, i));
                    for q in &a {
                        let c = crate::query::Conventions::default();
                        assert_eq!(
                            q.exact_with(&c),
                            q.reference_with(&c),
                            "{test}/{class}/{i}: {q:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn widened_f32_classes_keep_their_exact_verdicts() {
        for i in 0..30 {
            let g = generate::generate("barycentric", "vertex", 1, i).unwrap();
            let w = generate64("barycentric", "vertex", 1, i).unwrap();
            let c = crate::query::Conventions::default();
            assert_eq!(g.queries[0].exact_with(&c), w[0].exact_with(&c));
        }
    }
}
