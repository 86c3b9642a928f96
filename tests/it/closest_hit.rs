//! The exact closest-hit engine against its two independent oracles: the
//! exact brute force (every triangle, no hierarchy) and the rug reference
//! (Cramer's rule over rationals, triangle by triangle), on random meshes
//! whose triangles share vertices and edges, with rays aimed exactly at
//! those vertices and edges, under every checked convention; and on the
//! bunny, with the rays `cases --mesh` writes.

use glam::Vec3;
use proptest::prelude::*;
use rayproof::geom::{Interval, Ray};
use rayproof::harness::campaign::CHECKED_CONVENTIONS;
use rayproof::mesh::Mesh;
use rayproof::query::closest_hit::engine::{Scene, SceneOf, brute_force, reference};

/// A mesh of `n × n` grid cells (two triangles each, sharing the cell's
/// diagonal and every grid edge) with integer heights, and a few loose
/// triangles over it (overlaps, duplicates, degenerate ones).
fn mesh_strategy() -> impl Strategy<Value = Mesh> {
    (
        1usize..5,
        prop::collection::vec(-3i32..4, 36),
        prop::collection::vec((-4i32..5, -4i32..5, -4i32..5), 0..9),
    )
        .prop_map(|(n, heights, loose)| {
            let mut v = Vec::new();
            for j in 0..=n {
                for i in 0..=n {
                    v.push(Vec3::new(
                        i as f32,
                        j as f32,
                        heights[j * 6 + i] as f32 * 0.5,
                    ));
                }
            }
            let mut t = Vec::new();
            let w = n as u32 + 1;
            for j in 0..n as u32 {
                for i in 0..n as u32 {
                    let a = j * w + i;
                    t.push([a, a + 1, a + w + 1]);
                    t.push([a, a + w + 1, a + w]);
                }
            }
            // Loose triangles from the grid's vertices and new ones.
            for (k, &(x, y, z)) in loose.iter().enumerate() {
                v.push(Vec3::new(x as f32 * 0.5, y as f32 * 0.5, z as f32 * 0.5));
                let last = v.len() as u32 - 1;
                let other = (k as u32 * 7) % last.max(1);
                t.push([last, other, (other + 1) % (last + 1)]);
            }
            Mesh::new(v, t).expect("a valid mesh")
        })
}

/// A ray aimed at a vertex, an edge point (midpoint or quarter point,
/// exact in f32) or a random point, from a grid origin.
fn ray_at(mesh: &Mesh, aim: u8, which: usize, origin: (i32, i32, i32), nudge: u8) -> Option<Ray> {
    let tri = mesh.triangle((which % mesh.len()) as u32);
    let target = match aim % 4 {
        0 => tri[which % 3],
        1 => (tri[0] + tri[1]) * 0.5,
        2 => tri[1] * 0.25 + tri[2] * 0.75,
        _ => (tri[0] + tri[1] + tri[2]) * (1.0 / 3.0),
    };
    let o = Vec3::new(origin.0 as f32, origin.1 as f32, origin.2 as f32 + 6.0);
    let mut d = target - o;
    // A nudge of some ulps, sometimes: one rounding off the boundary.
    let k = (nudge % 3) as usize;
    for _ in 0..nudge / 3 % 3 {
        d[k] = d[k].next_up();
    }
    Ray::new(o, d).ok()
}

/// The engine's closest hit equals the brute force's and the rug
/// reference's under every checked convention.
fn engine_equals_both_oracles<F: rayproof::arith::Real>(
    scene: &SceneOf<F>,
    ray: &rayproof::geom::RayOf<F>,
    interval: &rayproof::geom::IntervalOf<F>,
) -> Result<(), TestCaseError> {
    for c in &CHECKED_CONVENTIONS {
        let engine = scene.closest_hit(ray, interval, c);
        let brute = brute_force(scene.mesh(), ray, interval, c);
        prop_assert_eq!(&engine, &brute, "brute force under {:?}", c);
        let rug = reference(scene.mesh(), ray, interval, c);
        prop_assert_eq!(&engine, &rug, "rug reference under {:?}", c);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn the_engine_equals_the_exact_brute_force_and_the_rug_reference(
        mesh in mesh_strategy(),
        aim in 0u8..4,
        which in 0usize..64,
        origin in (-8i32..9, -8i32..9, -3i32..4),
        nudge in 0u8..9,
        tmin in prop_oneof![Just(0.0f32), Just(0.5), Just(1.0)],
    ) {
        let Some(ray) = ray_at(&mesh, aim, which, origin, nudge) else {
            return Err(TestCaseError::reject("no ray"));
        };
        let interval = Interval::new(tmin, f32::INFINITY).unwrap();
        engine_equals_both_oracles(&Scene::new(mesh), &ray, &interval)?;
    }
}

#[test]
fn on_the_bunny_every_class_agrees_with_the_rug_reference() {
    use rayproof::classes::Rng;
    use rayproof::query::closest_hit::classes::{MeshInfo, NAMES, generate};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bunny.obj");
    let loaded = rayproof::query::closest_hit::engine::load::<f32>(&path, 1 << 24).unwrap();
    let scene = &loaded.scene;
    let info = MeshInfo::of(scene.mesh());
    let mut hits = 0;
    for class in NAMES {
        for index in 0..4 {
            let mut rng = Rng::for_case(7, "closest_hit", class, index);
            let Some((ray, interval)) = generate(scene.mesh(), &info, class, &mut rng) else {
                continue;
            };
            for c in &CHECKED_CONVENTIONS {
                let engine = scene.closest_hit(&ray, &interval, c);
                hits += usize::from(engine.hit);
                assert_eq!(
                    engine,
                    reference(scene.mesh(), &ray, &interval, c),
                    "{class} {index} under {c:?}"
                );
            }
        }
    }
    assert!(hits > 30, "the rays hit the bunny ({hits} hits)");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The same meshes and rays in f64, positions scaled by `2^a` and
    /// directions by `2^b` anywhere in the f64 range (exact where the
    /// scaled values are representable, rounded to subnormals or
    /// overflowing where not), so that the hits' `t` run from far below
    /// the least f64 to past the largest: the engine equals the brute force
    /// and the rug reference under every checked convention (issue 16).
    #[test]
    fn the_engine_equals_both_oracles_over_the_whole_f64_range(
        mesh in mesh_strategy(),
        aim in 0u8..4,
        which in 0usize..64,
        origin in (-8i32..9, -8i32..9, -3i32..4),
        nudge in 0u8..9,
        (a, b) in (-1074i32..=1023, -1074i32..=1023),
    ) {
        use rayproof::geom::{IntervalOf, RayOf};
        let Some(ray) = ray_at(&mesh, aim, which, origin, nudge) else {
            return Err(TestCaseError::reject("no ray"));
        };
        // 2^e for any exponent of the range, subnormal ones included.
        let pow2 = |e: i32| {
            if e >= -1022 {
                f64::from_bits(((e + 1023) as u64) << 52)
            } else {
                f64::from_bits(1u64 << (e + 1074))
            }
        };
        let (sa, sb) = (pow2(a), pow2(b));
        let Some(mesh) = mesh.map(&|x: f32| f64::from(x) * sa) else {
            return Err(TestCaseError::reject("overflow"));
        };
        let (o, d) = (ray.origin().as_dvec3() * sa, ray.dir().as_dvec3() * sb);
        let Ok(ray) = RayOf::<f64>::new(o, d) else {
            return Err(TestCaseError::reject("no ray in f64"));
        };
        let interval = IntervalOf::<f64>::default();
        engine_equals_both_oracles(&SceneOf::new(mesh), &ray, &interval)?;
    }
}
