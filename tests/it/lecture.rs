//! Every worked example of the MIT 6.837 "Ray Casting II" lecture, asserted
//! exactly and in f32, plus the `rayproof check` command on the spec's
//! example file.

use glam::{Vec2, Vec3};
use rayproof::Query;
use rayproof::arith::Fraction;
use rayproof::geom::{Aabb, Interval, Polygon2, Polygon3, Ray, Triangle};
use rayproof::query::{
    Cull, ExactVerdict, Location, PointInput, Tie, TriangleInput, barycentric, crossing, plucker,
    ray_polygon, slab, winding,
};
use rug::Rational;
use serde_json::Value;

// ---------------------------------------------------------------------------
// Builders
// ---------------------------------------------------------------------------

fn polygon2(v: &[[f32; 2]]) -> Polygon2 {
    Polygon2::new(v.iter().map(|p| Vec2::from_array(*p)).collect()).unwrap()
}

fn point_input(p: [f32; 2], v: &[[f32; 2]]) -> PointInput {
    PointInput::new(Vec2::from_array(p), polygon2(v)).unwrap()
}

fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
    Ray::new(Vec3::from_array(o), Vec3::from_array(d)).unwrap()
}

fn slab_input(o: [f32; 3], d: [f32; 3], min: [f32; 3], max: [f32; 3]) -> slab::Input {
    slab::Input {
        ray: ray(o, d),
        interval: Interval::default(),
        aabb: Aabb::new(Vec3::from_array(min), Vec3::from_array(max)).unwrap(),
    }
}

fn fast_slab(i: &slab::Input) -> Option<slab::Hit> {
    slab::fast(&slab::FastRay::new(&i.ray, &i.interval), &i.aabb)
}

fn tri_input(o: [f32; 3], d: [f32; 3], t: [[f32; 3]; 3]) -> TriangleInput {
    TriangleInput {
        ray: ray(o, d),
        interval: Interval::default(),
        triangle: Triangle::new(
            Vec3::from_array(t[0]),
            Vec3::from_array(t[1]),
            Vec3::from_array(t[2]),
        )
        .unwrap(),
    }
}

fn rp_input(
    o: [f32; 3],
    d: [f32; 3],
    v: &[[f32; 3]],
    rule: ray_polygon::Rule,
) -> ray_polygon::Input {
    ray_polygon::Input {
        ray: ray(o, d),
        interval: Interval::default(),
        polygon: Polygon3::new(v.iter().map(|p| Vec3::from_array(*p)).collect()).unwrap(),
        rule,
    }
}

fn r(n: i64, d: i64) -> Rational {
    Rational::from((n, d))
}

fn fr(n: i64, d: i64) -> Fraction {
    Fraction::from_rug(&r(n, d))
}

const UNIT_TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
const UNIT_SQUARE: [[f32; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
const UNIT_SQUARE_3D: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
];

// ---------------------------------------------------------------------------
// Star pentagon: crossing parity versus winding number
// ---------------------------------------------------------------------------

/// The pentagram: the vertices of a regular pentagon at 90 + 72k degrees,
/// taken in the order 0, 2, 4, 1, 3 (counter-clockwise, turning twice).
fn pentagram() -> Vec<[f32; 2]> {
    [0, 2, 4, 1, 3]
        .iter()
        .map(|&k| {
            let a = (90.0f32 + 72.0 * k as f32).to_radians();
            [a.cos(), a.sin()]
        })
        .collect()
}

/// An integer pentagram with the same combinatorics (used in the case file too).
const INT_PENTAGRAM: [[f32; 2]; 5] = [
    [0.0, 10.0],
    [-6.0, -8.0],
    [10.0, 3.0],
    [-10.0, 3.0],
    [6.0, -8.0],
];

#[test]
fn star_pentagon_centre_is_outside_by_crossing_parity_with_two_crossings() {
    for star in [pentagram(), INT_PENTAGRAM.to_vec()] {
        let input = point_input([0.0, 0.0], &star);
        let e = crossing::reference_full(&input, Tie::LeftDown);
        assert_eq!(e.counts.crossings, 2, "{star:?}");
        assert!(!e.on_boundary);
        assert_eq!(crossing::textbook(&input).crossings, 2);
        let v = Query::Crossing(input.clone()).exact();
        assert!(!v.hit);
        assert_eq!(v.location, Some(Location::Outside));
        assert_eq!(v.crossings, Some(2));
        for f in Query::Crossing(input).run_forms() {
            assert!(!f.verdict.hit, "{}", f.form);
        }
    }
}

#[test]
fn star_pentagon_centre_has_winding_number_two_exactly_and_in_every_f32_form() {
    for star in [pentagram(), INT_PENTAGRAM.to_vec()] {
        let input = point_input([0.0, 0.0], &star);
        assert_eq!(winding::reference(&input), 2);
        assert_eq!(winding::textbook(&input), 2);
        assert_eq!(winding::angle_sum(&input), 2);
        let q = Query::Winding(input);
        let v = q.exact();
        assert!(v.hit);
        assert_eq!(v.location, Some(Location::Inside));
        assert_eq!(v.winding, Some(2));
        let forms = q.run_forms();
        assert_eq!(
            forms.iter().map(|f| f.form).collect::<Vec<_>>(),
            ["textbook", "angle_sum", "textbook_f64"]
        );
        for f in forms {
            assert_eq!(f.verdict.winding, Some(2), "{}", f.form);
            assert!(f.verdict.hit && f.verdict.agrees(&v), "{}", f.form);
        }
    }
}

#[test]
fn reversed_star_pentagon_centre_has_winding_number_minus_two() {
    for mut star in [pentagram(), INT_PENTAGRAM.to_vec()] {
        star.reverse();
        let input = point_input([0.0, 0.0], &star);
        assert_eq!(winding::reference(&input), -2);
        assert_eq!(winding::textbook(&input), -2);
        assert_eq!(winding::angle_sum(&input), -2);
        assert_eq!(crossing::reference(&input).crossings, 2);
    }
}

#[test]
fn star_pentagon_tip_is_inside_by_both_rules_with_winding_one() {
    // A point in the top tip, above the horizontal edge at y = sin 18°.
    let input = point_input([0.0, 0.6], &pentagram());
    assert_eq!(crossing::reference(&input).crossings, 1);
    assert_eq!(crossing::textbook(&input).crossings, 1);
    assert_eq!(winding::reference(&input), 1);
    assert_eq!(winding::textbook(&input), 1);
    assert_eq!(winding::angle_sum(&input), 1);
}

// ---------------------------------------------------------------------------
// Crossing test: vertices and edges on the ray
// ---------------------------------------------------------------------------

/// Crossings counted exactly and in f32, asserting they are the same.
fn crossings_both(input: &PointInput) -> u64 {
    let exact = crossing::reference(input);
    let f = crossing::textbook(input);
    assert_eq!(exact, f, "exact and f32 counts differ for {input:?}");
    exact.crossings
}

#[test]
fn crossing_counts_a_vertex_on_the_ray_once_when_its_edges_go_to_opposite_sides() {
    // Vertex (2, 0) is on the ray y = 0 from (0, 0); its edges go down and up.
    let inside = point_input([0.0, 0.0], &[[-1.0, -1.0], [2.0, 0.0], [-1.0, 1.0]]);
    assert_eq!(crossings_both(&inside), 1);
    assert_eq!(winding::reference(&inside), 1);
    // From the left of the whole triangle: the left edge plus the vertex, once.
    let outside = point_input([-5.0, 0.0], &[[-1.0, -1.0], [2.0, 0.0], [-1.0, 1.0]]);
    assert_eq!(crossings_both(&outside), 2);
    assert_eq!(winding::reference(&outside), 0);
    assert_eq!(
        Query::Crossing(outside).exact().location,
        Some(Location::Outside)
    );
}

#[test]
fn crossing_counts_a_spike_vertex_touching_the_ray_from_above_zero_times() {
    // Vertex (2, 0) is the lowest point of the triangle: both edges stay above.
    let input = point_input([0.0, 0.0], &[[2.0, 0.0], [3.0, 1.0], [1.0, 1.0]]);
    assert_eq!(crossings_both(&input), 0);
    assert_eq!(winding::reference(&input), 0);
    // The same spike on the bottom of a box around the point: only the box's
    // right side is counted.
    let boxed = point_input(
        [0.0, 0.0],
        &[
            [-1.0, -1.0],
            [4.0, -1.0],
            [4.0, 1.0],
            [3.0, 1.0],
            [2.0, 0.0],
            [1.0, 1.0],
            [-1.0, 1.0],
        ],
    );
    assert_eq!(crossings_both(&boxed), 1);
    assert_eq!(winding::reference(&boxed), 1);
}

#[test]
fn crossing_counts_a_spike_vertex_touching_the_ray_from_below_twice_keeping_parity() {
    // Vertex (2, 0) is the highest point: a vertex on the ray counts as above
    // it, so both edges are crossed (the count of the point nudged down).
    let input = point_input([0.0, 0.0], &[[2.0, 0.0], [1.0, -1.0], [3.0, -1.0]]);
    assert_eq!(crossings_both(&input), 2);
    assert_eq!(winding::reference(&input), 0);
    let boxed = point_input(
        [0.0, 0.0],
        &[
            [-1.0, -1.0],
            [1.0, -1.0],
            [2.0, 0.0],
            [3.0, -1.0],
            [4.0, -1.0],
            [4.0, 1.0],
            [-1.0, 1.0],
        ],
    );
    assert_eq!(crossings_both(&boxed), 3);
    assert_eq!(winding::reference(&boxed), 1);
    assert!(Query::Crossing(boxed).exact().hit);
}

#[test]
fn crossing_never_counts_a_horizontal_edge_lying_on_the_ray() {
    // A step: up to (1, 0), along the ray to (2, 0), up again. Only the
    // vertical edge at x = 1 is counted.
    let step = point_input(
        [0.0, 0.0],
        &[
            [-1.0, -1.0],
            [1.0, -1.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [-1.0, 1.0],
        ],
    );
    assert_eq!(crossings_both(&step), 1);
    assert_eq!(winding::reference(&step), 1);
    assert_eq!(winding::textbook(&step), 1);
    // A ray along a rectangle's bottom edge, from outside: nothing is counted.
    let along = point_input(
        [-1.0, 0.0],
        &[[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]],
    );
    assert_eq!(crossings_both(&along), 0);
    assert_eq!(
        Query::Crossing(along).exact().location,
        Some(Location::Outside)
    );
}

#[test]
fn point_on_an_edge_is_decided_as_if_nudged_left_and_down_in_f32_and_exact() {
    // (point, inside after the nudge, crossings counted): right and top
    // edges are inside, left and bottom edges are outside; corners follow
    // both nudges. An even count of 2 means both vertical edges were counted.
    let cases: [([f32; 2], bool, u64); 8] = [
        ([1.0, 0.5], true, 1),
        ([0.5, 1.0], true, 1),
        ([0.0, 0.5], false, 2),
        ([0.5, 0.0], false, 0),
        ([1.0, 1.0], true, 1),
        ([0.0, 0.0], false, 0),
        ([1.0, 0.0], false, 0),
        ([0.0, 1.0], false, 2),
    ];
    for (p, inside, count) in cases {
        let input = point_input(p, &UNIT_SQUARE);
        for q in [
            Query::Crossing(input.clone()),
            Query::Winding(input.clone()),
        ] {
            let e = q.exact();
            assert_eq!(e.hit, inside, "{} at {p:?}", q.name());
            assert_eq!(
                e.location,
                Some(Location::Boundary),
                "{} at {p:?}",
                q.name()
            );
            let f = q.run_forms()[0].verdict;
            assert_eq!(f.hit, inside, "f32 {} at {p:?}", q.name());
            assert!(f.agrees(&e));
        }
        assert_eq!(crossings_both(&input), count, "{p:?}");
        assert_eq!(winding::reference(&input), i64::from(inside), "{p:?}");
        assert_eq!(winding::textbook(&input), i64::from(inside), "{p:?}");
        let e = crossing::reference_full(&input, Tie::LeftDown);
        assert!(e.on_boundary);
        assert_eq!(
            e.at_vertex,
            p.iter().all(|c| *c == 0.0 || *c == 1.0),
            "{p:?}"
        );
    }
}

// ---------------------------------------------------------------------------
// Slab test
// ---------------------------------------------------------------------------

#[test]
fn ray_along_the_min_face_hits_the_closed_box_exactly_and_in_textbook_but_fast_misses() {
    // D.z = 0 and R.z = box.min.z: the ray runs along the face z = 0.
    for dz in [0.0f32, -0.0] {
        let input = slab_input([-1.0, 0.5, 0.0], [1.0, 0.0, dz], [0.0; 3], [1.0; 3]);
        let hit = slab::reference(&input).expect("the closed box is hit");
        assert_eq!(hit.tnear, 1);
        assert_eq!(hit.tfar, 2);
        // Entry (0, 0.5, 0) is on the planes x = 0 and z = 0.
        assert_eq!(hit.location, Location::Edge);
        assert_eq!(slab::exact_naive(&input), Some(hit));
        let t = slab::textbook(&input).expect("textbook's strict parallel test says hit");
        assert_eq!((t.tnear, t.tfar), (1.0, 2.0));
        assert_eq!(
            fast_slab(&input),
            None,
            "0 * inf = NaN is dropped and the fast form misses"
        );
        // Starting on the face itself: the entry is a face point at tmin.
        let on_face = slab_input([0.5, 0.5, 0.0], [1.0, 0.0, dz], [0.0; 3], [1.0; 3]);
        let hit = slab::reference(&on_face).unwrap();
        assert_eq!(
            (hit.tnear.clone(), hit.tfar.clone(), hit.location),
            (r(0, 1), r(1, 2), Location::Face)
        );
        assert_eq!(slab::exact_naive(&on_face), Some(hit));
        assert!(slab::textbook(&on_face).is_some());
        assert_eq!(fast_slab(&on_face), None);
    }
}

#[test]
fn ray_along_the_max_face_hits_the_closed_box_exactly_and_in_textbook_but_fast_misses() {
    for dy in [0.0f32, -0.0] {
        // D.y = 0 and R.y = box.max.y = 1.
        let input = slab_input([-1.0, 1.0, 0.5], [1.0, dy, 0.0], [0.0; 3], [1.0; 3]);
        let hit = slab::reference(&input).expect("the closed box is hit");
        assert_eq!(
            (hit.tnear.clone(), hit.tfar.clone(), hit.location),
            (r(1, 1), r(2, 1), Location::Edge)
        );
        assert_eq!(slab::exact_naive(&input), Some(hit));
        assert_eq!(
            slab::textbook(&input).map(|h| (h.tnear, h.tfar)),
            Some((1.0, 2.0))
        );
        assert_eq!(fast_slab(&input), None);
        // Through the verdict registry: textbook agrees, fast does not.
        let q = Query::Slab(input);
        let e = q.exact();
        let forms = q.run_forms();
        assert_eq!(forms[0].form, "textbook");
        assert!(forms[0].verdict.agrees(&e));
        assert_eq!(forms[1].form, "fast");
        assert!(!forms[1].verdict.hit && !forms[1].verdict.agrees(&e));
    }
}

#[test]
fn ray_parallel_to_a_face_but_outside_its_slab_misses_in_every_form() {
    let input = slab_input([-1.0, 0.5, 1.5], [1.0, 0.0, 0.0], [0.0; 3], [1.0; 3]);
    assert_eq!(slab::reference(&input), None);
    assert_eq!(slab::exact_naive(&input), None);
    assert_eq!(slab::textbook(&input), None);
    assert_eq!(fast_slab(&input), None);
}

#[test]
fn slab_ray_starting_inside_the_box_clips_tnear_to_tmin_and_is_interior() {
    let mut input = slab_input([0.0; 3], [1.0, 0.0, 0.0], [-1.0; 3], [1.0; 3]);
    let hit = slab::reference(&input).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(0, 1), r(1, 1), Location::Interior)
    );
    assert_eq!(slab::exact_naive(&input), Some(hit));
    assert_eq!(
        slab::textbook(&input),
        Some(slab::Hit {
            tnear: 0.0,
            tfar: 1.0
        })
    );
    assert_eq!(
        fast_slab(&input),
        Some(slab::Hit {
            tnear: 0.0,
            tfar: 1.0
        })
    );
    input.interval = Interval::new(0.25, 0.75).unwrap();
    let hit = slab::reference(&input).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 4), r(3, 4), Location::Interior)
    );
    assert_eq!(slab::exact_naive(&input), Some(hit));
    assert_eq!(
        slab::textbook(&input),
        Some(slab::Hit {
            tnear: 0.25,
            tfar: 0.75
        })
    );
    assert_eq!(
        fast_slab(&input),
        Some(slab::Hit {
            tnear: 0.25,
            tfar: 0.75
        })
    );
}

#[test]
fn slab_box_behind_the_ray_is_a_miss() {
    let input = slab_input(
        [5.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, -1.0, -1.0],
        [2.0, 1.0, 1.0],
    );
    assert_eq!(slab::reference(&input), None);
    assert_eq!(slab::exact_naive(&input), None);
    assert_eq!(slab::textbook(&input), None);
    assert_eq!(fast_slab(&input), None);
    // With tmin = -10 the box is in the interval again.
    let mut back = input;
    back.interval = Interval::new(-10.0, f32::INFINITY).unwrap();
    let hit = slab::reference(&back).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(-4, 1), r(-3, 1), Location::Face)
    );
    assert_eq!(slab::textbook(&back).map(|h| h.tnear), Some(-4.0));
}

#[test]
fn slab_interval_ending_before_the_box_is_a_miss() {
    let mut input = slab_input(
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [1.0, -1.0, -1.0],
        [2.0, 1.0, 1.0],
    );
    input.interval = Interval::new(0.0, 0.5).unwrap();
    assert_eq!(slab::reference(&input), None);
    assert_eq!(slab::exact_naive(&input), None);
    assert_eq!(slab::textbook(&input), None);
    assert_eq!(fast_slab(&input), None);
    // tmax exactly at the entry face: the closed interval still touches it.
    input.interval = Interval::new(0.0, 1.0).unwrap();
    let hit = slab::reference(&input).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 1), r(1, 1), Location::Face)
    );
    assert_eq!(slab::exact_naive(&input), Some(hit));
}

#[test]
fn slab_entry_exactly_through_a_box_edge_is_located_edge() {
    // Enters at (0, 0, 0.5): on the planes x = 0 and y = 0.
    let input = slab_input([-1.0, -1.0, 0.5], [1.0, 1.0, 0.0], [0.0; 3], [1.0; 3]);
    let hit = slab::reference(&input).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 1), r(2, 1), Location::Edge)
    );
    assert_eq!(slab::exact_naive(&input), Some(hit));
    // Grazing the edge only: tnear = tfar.
    let graze = slab_input([-1.0, 1.0, 0.5], [1.0, -1.0, 0.0], [0.0; 3], [1.0; 3]);
    let hit = slab::reference(&graze).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 1), r(1, 1), Location::Edge)
    );
    assert_eq!(slab::exact_naive(&graze), Some(hit));
    assert_eq!(
        slab::textbook(&graze).map(|h| (h.tnear, h.tfar)),
        Some((1.0, 1.0))
    );
}

#[test]
fn slab_entry_exactly_through_a_box_corner_is_located_corner() {
    let input = slab_input([-1.0; 3], [1.0; 3], [0.0; 3], [1.0; 3]);
    let hit = slab::reference(&input).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 1), r(2, 1), Location::Corner)
    );
    assert_eq!(slab::exact_naive(&input), Some(hit));
    assert_eq!(
        slab::textbook(&input).map(|h| (h.tnear, h.tfar)),
        Some((1.0, 2.0))
    );
    assert_eq!(
        fast_slab(&input).map(|h| (h.tnear, h.tfar)),
        Some((1.0, 2.0))
    );
    // Grazing the corner (0, 0, 0) only.
    let graze = slab_input([-1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [0.0; 3], [1.0; 3]);
    let hit = slab::reference(&graze).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 1), r(1, 1), Location::Corner)
    );
    assert_eq!(slab::exact_naive(&graze), Some(hit));
}

#[test]
fn slab_spec_example_enters_the_x_face_at_t_one() {
    let input = slab_input(
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [1.0, -1.0, -1.0],
        [2.0, 1.0, 1.0],
    );
    let hit = slab::reference(&input).unwrap();
    assert_eq!(
        (hit.tnear.clone(), hit.tfar.clone(), hit.location),
        (r(1, 1), r(2, 1), Location::Face)
    );
    assert_eq!(
        slab::textbook(&input),
        Some(slab::Hit {
            tnear: 1.0,
            tfar: 2.0
        })
    );
    assert_eq!(
        fast_slab(&input),
        Some(slab::Hit {
            tnear: 1.0,
            tfar: 2.0
        })
    );
}

// ---------------------------------------------------------------------------
// Triangles: barycentric (Cramer) and Plücker
// ---------------------------------------------------------------------------

/// The exact verdicts of both triangle tests, asserted equal.
fn both_triangle_tests(input: &TriangleInput) -> ExactVerdict {
    let b = barycentric::exact_verdict(input);
    let p = plucker::exact_verdict(input);
    assert_eq!(b, p, "barycentric and plucker differ on {input:?}");
    b
}

#[test]
fn ray_through_a_triangle_vertex_hits_both_exact_tests_located_vertex() {
    for v in UNIT_TRI {
        let input = tri_input([v[0], v[1], -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
        let e = both_triangle_tests(&input);
        assert!(e.hit, "{v:?}");
        assert_eq!(e.t, Some(fr(1, 1)));
        assert_eq!(e.location, Some(Location::Vertex), "{v:?}");
        // Small integers: the f32 arithmetic is exact and hits too.
        assert_eq!(barycentric::textbook(&input), Some(1.0), "{v:?}");
        assert_eq!(plucker::textbook(&input), Some(1.0), "{v:?}");
    }
}

#[test]
fn ray_through_a_triangle_edge_point_hits_both_exact_tests_located_edge() {
    // Midpoints of the three edges, and a dyadic point on the hypotenuse,
    // reached by oblique rays.
    for (p, o) in [
        ([0.5f32, 0.0, 0.0], [0.0f32, 1.0, -2.0]),
        ([0.0, 0.5, 0.0], [3.0, 0.0, 1.0]),
        ([0.5, 0.5, 0.0], [-1.0, -1.0, -1.0]),
        ([0.25, 0.75, 0.0], [0.25, 0.75, 4.0]),
    ] {
        let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
        let input = tri_input(o, d, UNIT_TRI);
        let e = both_triangle_tests(&input);
        assert!(e.hit, "{p:?}");
        assert_eq!(e.t, Some(fr(1, 1)), "{p:?}");
        assert_eq!(e.location, Some(Location::Edge), "{p:?}");
        let h = barycentric::reference(&input).unwrap();
        let alpha = Rational::from(1) - &h.beta - &h.gamma;
        assert_eq!(
            [&h.beta, &h.gamma, &alpha]
                .iter()
                .filter(|x| x.is_zero())
                .count(),
            1
        );
    }
}

#[test]
fn ray_just_outside_a_triangle_edge_misses_both_exact_tests() {
    let input = tri_input([0.5, -0.25, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
    let e = both_triangle_tests(&input);
    assert!(!e.hit);
    assert_eq!(
        e.location, None,
        "a plane hit outside the triangle has no location"
    );
    assert_eq!(barycentric::textbook(&input), None);
    assert_eq!(plucker::textbook(&input), None);
}

#[test]
fn ray_parallel_to_a_triangle_plane_misses_located_parallel() {
    let input = tri_input([0.25, 0.25, -1.0], [1.0, 2.0, 0.0], UNIT_TRI);
    let e = both_triangle_tests(&input);
    assert!(!e.hit);
    assert_eq!(e.location, Some(Location::Parallel));
    assert_eq!(
        barycentric::reference_solve(&input),
        barycentric::Solve::Parallel
    );
    assert_eq!(barycentric::textbook(&input), None);
    assert_eq!(plucker::textbook(&input), None);
}

#[test]
fn ray_lying_in_the_triangle_plane_through_the_triangle_misses() {
    // The ray runs along y = 0.25 in the plane z = 0, right through the triangle.
    let input = tri_input([-1.0, 0.25, 0.0], [1.0, 0.0, 0.0], UNIT_TRI);
    let e = both_triangle_tests(&input);
    assert!(!e.hit);
    assert_eq!(e.location, Some(Location::Parallel));
    assert!(
        plucker::reference_sides(&input)
            .s
            .iter()
            .all(|s| s.is_zero())
    );
    assert_eq!(barycentric::textbook(&input), None);
    assert_eq!(plucker::textbook(&input), None);
}

#[test]
fn degenerate_triangle_misses_located_degenerate() {
    for t in [
        [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]],
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
        [[0.5, 0.5, 0.0]; 3],
    ] {
        let input = tri_input([0.5, 0.5, -1.0], [0.0, 0.0, 1.0], t);
        let e = both_triangle_tests(&input);
        assert!(!e.hit, "{t:?}");
        assert_eq!(e.location, Some(Location::Degenerate), "{t:?}");
        assert_eq!(
            barycentric::reference_solve(&input),
            barycentric::Solve::Degenerate
        );
        assert!(plucker::reference_sides(&input).degenerate);
        assert_eq!(barycentric::textbook(&input), None);
        assert_eq!(plucker::textbook(&input), None);
    }
}

#[test]
fn triangle_spec_example_hits_the_interior_at_t_one() {
    let input = tri_input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
    let e = both_triangle_tests(&input);
    assert!(e.hit);
    assert_eq!(e.t, Some(fr(1, 1)));
    assert_eq!(e.location, Some(Location::Interior));
    assert_eq!(barycentric::textbook(&input), Some(1.0));
    assert_eq!(plucker::textbook(&input), Some(1.0));
}

#[test]
fn triangle_hit_outside_the_interval_misses() {
    let mut input = tri_input([0.2, 0.2, -1.0], [0.0, 0.0, 1.0], UNIT_TRI);
    input.interval = Interval::new(0.0, 0.5).unwrap();
    assert!(!both_triangle_tests(&input).hit);
    input.interval = Interval::new(1.0, 1.0).unwrap();
    assert!(both_triangle_tests(&input).hit, "the interval is closed");
    input.interval = Interval::new(1.5, 9.0).unwrap();
    assert!(!both_triangle_tests(&input).hit);
    assert_eq!(barycentric::textbook(&input), None);
    assert_eq!(plucker::textbook(&input), None);
}

// ---------------------------------------------------------------------------
// Ray versus 3D polygon
// ---------------------------------------------------------------------------

#[test]
fn ray_polygon_square_hit_in_the_interior() {
    for rule in [ray_polygon::Rule::Crossing, ray_polygon::Rule::Winding] {
        let input = rp_input([0.5, 0.5, -1.0], [0.0, 0.0, 1.0], &UNIT_SQUARE_3D, rule);
        let e = ray_polygon::exact_verdict(&input);
        assert!(e.hit);
        assert_eq!(e.t, Some(fr(1, 1)));
        assert_eq!(e.location, Some(Location::Interior));
        match rule {
            ray_polygon::Rule::Crossing => assert_eq!(e.crossings, Some(1)),
            ray_polygon::Rule::Winding => assert_eq!(e.winding, Some(1)),
        }
        let f = ray_polygon::textbook(&input);
        assert!(f.hit);
        assert_eq!(f.t, Some(1.0));
        assert!(f.agrees(&e));
        let plane = ray_polygon::reference_plane(&input, Cull::None).unwrap();
        assert_eq!(plane.axis, 2, "normal along z: z is dropped");
    }
}

#[test]
fn ray_polygon_through_a_vertex_is_located_vertex_and_decided_by_the_2d_tie_rule() {
    // (x, y, hit): vertex (1, 1) is inside once nudged left and down; the
    // other three vertices are outside.
    for (x, y, hit) in [
        (1.0f32, 1.0f32, true),
        (0.0, 0.0, false),
        (1.0, 0.0, false),
        (0.0, 1.0, false),
    ] {
        let input = rp_input(
            [x, y, -1.0],
            [0.0, 0.0, 1.0],
            &UNIT_SQUARE_3D,
            ray_polygon::Rule::Crossing,
        );
        let e = ray_polygon::exact_verdict(&input);
        assert_eq!(e.location, Some(Location::Vertex), "({x}, {y})");
        assert_eq!(e.hit, hit, "({x}, {y})");
        assert_eq!(e.t, hit.then(|| fr(1, 1)));
        let f = ray_polygon::textbook(&input);
        assert_eq!(f.hit, hit, "f32 ({x}, {y})");
    }
}

#[test]
fn ray_polygon_through_an_edge_point_is_located_edge_and_decided_by_the_2d_tie_rule() {
    for (x, y, hit) in [
        (1.0f32, 0.5f32, true),
        (0.5, 1.0, true),
        (0.0, 0.5, false),
        (0.5, 0.0, false),
    ] {
        let input = rp_input(
            [x, y, -1.0],
            [0.0, 0.0, 1.0],
            &UNIT_SQUARE_3D,
            ray_polygon::Rule::Winding,
        );
        let e = ray_polygon::exact_verdict(&input);
        assert_eq!(e.location, Some(Location::Edge), "({x}, {y})");
        assert_eq!(e.hit, hit, "({x}, {y})");
        assert_eq!(ray_polygon::textbook(&input).hit, hit, "f32 ({x}, {y})");
    }
}

#[test]
fn ray_polygon_in_an_x_const_plane_drops_the_x_axis_and_hits() {
    let wall = [
        [2.0, 0.0, 0.0],
        [2.0, 1.0, 0.0],
        [2.0, 1.0, 1.0],
        [2.0, 0.0, 1.0],
    ];
    let mut reversed = wall;
    reversed.reverse();
    for (poly, flipped) in [(wall, false), (reversed, true)] {
        for (o, d, t) in [
            ([0.0, 0.25, 0.5], [1.0, 0.0, 0.0], 2),
            ([5.0, 0.25, 0.5], [-1.0, 0.0, 0.0], 3),
        ] {
            let input = rp_input(o, d, &poly, ray_polygon::Rule::Winding);
            let plane = ray_polygon::reference_plane(&input, Cull::None).unwrap();
            assert_eq!(plane.axis, 0, "dominant axis x");
            assert_eq!(plane.flipped, flipped);
            assert_eq!(plane.point2, [r(1, 4), r(1, 2)], "kept (y, z)");
            let e = ray_polygon::exact_verdict(&input);
            assert!(e.hit);
            assert_eq!(e.t, Some(fr(t, 1)));
            assert_eq!(e.location, Some(Location::Interior));
            assert_eq!(
                e.winding,
                Some(1),
                "relative to the polygon's own orientation"
            );
            let f = ray_polygon::textbook(&input);
            assert_eq!(
                (f.hit, f.t, f.winding),
                (true, Some(t as f32 as f64), Some(1))
            );
        }
        // Outside the wall's square in (y, z).
        let miss = rp_input(
            [0.0, 1.5, 0.5],
            [1.0, 0.0, 0.0],
            &poly,
            ray_polygon::Rule::Crossing,
        );
        let e = ray_polygon::exact_verdict(&miss);
        assert!(!e.hit);
        assert_eq!(e.location, None);
        assert!(!ray_polygon::textbook(&miss).hit);
    }
}

#[test]
fn ray_polygon_behind_the_ray_or_past_tmax_misses() {
    let behind = rp_input(
        [0.5, 0.5, 1.0],
        [0.0, 0.0, 1.0],
        &UNIT_SQUARE_3D,
        ray_polygon::Rule::Crossing,
    );
    let e = ray_polygon::exact_verdict(&behind);
    assert_eq!((e.hit, e.t, e.location), (false, None, None));
    assert_eq!(
        ray_polygon::reference_plane(&behind, Cull::None)
            .unwrap_err()
            .location,
        None,
        "plane hit at t = -1, outside [0, inf]"
    );
    assert!(!ray_polygon::textbook(&behind).hit);
    let mut short = rp_input(
        [0.5, 0.5, -1.0],
        [0.0, 0.0, 1.0],
        &UNIT_SQUARE_3D,
        ray_polygon::Rule::Winding,
    );
    short.interval = Interval::new(0.0, 0.5).unwrap();
    assert!(!ray_polygon::exact_verdict(&short).hit);
    assert!(!ray_polygon::textbook(&short).hit);
    short.interval = Interval::new(-2.0, 1.0).unwrap();
    assert_eq!(
        ray_polygon::exact_verdict(&short).t,
        Some(fr(1, 1)),
        "the interval is closed"
    );
    assert_eq!(ray_polygon::textbook(&short).t, Some(1.0));
}

#[test]
fn ray_polygon_parallel_and_degenerate_planes_miss_with_their_locations() {
    let parallel = rp_input(
        [0.5, 0.5, -1.0],
        [1.0, 0.0, 0.0],
        &UNIT_SQUARE_3D,
        ray_polygon::Rule::Crossing,
    );
    let e = ray_polygon::exact_verdict(&parallel);
    assert_eq!((e.hit, e.location), (false, Some(Location::Parallel)));
    let in_plane = rp_input(
        [-1.0, 0.5, 0.0],
        [1.0, 0.0, 0.0],
        &UNIT_SQUARE_3D,
        ray_polygon::Rule::Crossing,
    );
    let e = ray_polygon::exact_verdict(&in_plane);
    assert_eq!((e.hit, e.location), (false, Some(Location::Parallel)));
    let line = [
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [2.0, 2.0, 0.0],
        [3.0, 3.0, 0.0],
    ];
    let degenerate = rp_input(
        [0.5, 0.5, -1.0],
        [0.0, 0.0, 1.0],
        &line,
        ray_polygon::Rule::Crossing,
    );
    let e = ray_polygon::exact_verdict(&degenerate);
    assert_eq!((e.hit, e.location), (false, Some(Location::Degenerate)));
    assert!(!ray_polygon::textbook(&degenerate).hit);
}

#[test]
fn ray_polygon_star_centre_misses_by_crossing_and_hits_by_winding() {
    let star: Vec<[f32; 3]> = INT_PENTAGRAM.iter().map(|p| [p[0], p[1], 3.0]).collect();
    let crossing_input = rp_input(
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        &star,
        ray_polygon::Rule::Crossing,
    );
    let e = ray_polygon::exact_verdict(&crossing_input);
    assert_eq!((e.hit, e.crossings, e.location), (false, Some(2), None));
    assert!(!ray_polygon::textbook(&crossing_input).hit);
    let winding_input = rp_input(
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        &star,
        ray_polygon::Rule::Winding,
    );
    let e = ray_polygon::exact_verdict(&winding_input);
    assert_eq!(
        (e.hit, e.winding, e.location),
        (true, Some(2), Some(Location::Interior))
    );
    assert_eq!(e.t, Some(fr(3, 1)));
    let f = ray_polygon::textbook(&winding_input);
    assert_eq!((f.hit, f.winding, f.t), (true, Some(2), Some(3.0)));
}

// ---------------------------------------------------------------------------
// `rayproof check` on the spec's example file
// ---------------------------------------------------------------------------

fn run_check(path: &str) -> (std::process::Output, Vec<Value>) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rayproof"))
        .arg("check")
        .arg(path)
        .output()
        .expect("running rayproof check");
    let stdout = String::from_utf8(out.stdout.clone()).expect("stdout is UTF-8");
    let lines = stdout
        .lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON: {e}: {l}"));
            assert!(v.is_object(), "not one JSON object: {l}");
            v
        })
        .collect();
    (out, lines)
}

#[test]
fn check_prints_one_json_object_per_case_line_and_fails_on_bad_lines() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/spec.jsonl");
    let text = std::fs::read_to_string(path).unwrap();
    let case_lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, _)| i + 1)
        .collect();
    let (out, lines) = run_check(path);
    assert_eq!(lines.len(), case_lines.len(), "one object per case");
    let numbers: Vec<usize> = lines
        .iter()
        .map(|v| v["line"].as_u64().unwrap() as usize)
        .collect();
    assert_eq!(numbers, case_lines, "in order, numbered by file line");

    // The spec's six examples: all agree, all hit exactly.
    let expected = [
        "slab",
        "crossing",
        "winding",
        "barycentric",
        "plucker",
        "ray_polygon",
    ];
    for (v, name) in lines[..6].iter().zip(expected) {
        assert_eq!(v["query"], name, "{v}");
        assert_eq!(v["agree"], true, "{v}");
        assert_eq!(v["exact"]["hit"], true, "{v}");
        assert_eq!(v["f32"]["hit"], true, "{v}");
        assert!(v.get("error").is_none(), "{v}");
    }
    for v in [&lines[0], &lines[3], &lines[4], &lines[5]] {
        assert_eq!(v["exact"]["t"], "1/1", "{v}");
        assert_eq!(v["exact"]["t_f32"].as_f64(), Some(1.0), "{v}");
        assert_eq!(v["t_ulps"].as_u64(), Some(0), "{v}");
    }
    assert_eq!(lines[0]["exact"]["location"], "face");
    assert_eq!(lines[1]["exact"]["location"], "inside");
    assert_eq!(lines[1]["exact"]["crossings"].as_u64(), Some(1));
    assert_eq!(lines[2]["exact"]["winding"].as_i64(), Some(1));
    assert_eq!(lines[2]["f32"]["winding"].as_i64(), Some(1));
    assert_eq!(lines[3]["exact"]["location"], "interior");
    assert_eq!(lines[5]["exact"]["location"], "interior");
    assert_eq!(lines[0]["variants"]["fast"]["agree"], true);
    assert_eq!(
        lines[2]["variants"]["angle_sum"]["winding"].as_i64(),
        Some(1)
    );

    // Decimal text rounded once: the origin is exactly on the box's min face.
    let once = &lines[6];
    assert_eq!(once["name"], "decimal rounds once");
    assert_eq!(
        (once["exact"]["hit"].clone(), once["exact"]["t"].clone()),
        (Value::Bool(true), "0/1".into())
    );
    assert_eq!(once["exact"]["location"], "face");

    // Bad lines report their line number and an error, and checking goes on.
    let errors: Vec<usize> = lines
        .iter()
        .filter(|v| v.get("error").is_some())
        .map(|v| v["line"].as_u64().unwrap() as usize)
        .collect();
    assert_eq!(errors, [8, 9]);
    for v in lines.iter().filter(|v| v.get("error").is_some()) {
        assert!(v["error"].as_str().is_some_and(|s| !s.is_empty()), "{v}");
        assert_eq!(v.as_object().unwrap().len(), 2, "just line and error: {v}");
    }
    assert!(
        lines[8]["error"].as_str().unwrap().contains("ray.dir"),
        "{}",
        lines[8]
    );
    assert!(
        !out.status.success(),
        "bad lines make the exit code non-zero"
    );

    // The lecture's examples added after the bad lines.
    let by_name = |name: &str| {
        lines
            .iter()
            .find(|v| v["name"] == name)
            .unwrap_or_else(|| panic!("no line named {name:?}"))
    };
    let star_w = by_name("star pentagon centre: winding 2");
    assert_eq!(star_w["exact"]["winding"].as_i64(), Some(2));
    assert_eq!(star_w["f32"]["winding"].as_i64(), Some(2));
    assert_eq!(star_w["variants"]["angle_sum"]["winding"].as_i64(), Some(2));
    assert_eq!(star_w["agree"], true);
    let star_c = by_name("star pentagon centre: two crossings, outside");
    assert_eq!(star_c["exact"]["hit"], false);
    assert_eq!(star_c["exact"]["crossings"].as_u64(), Some(2));
    assert_eq!(star_c["exact"]["location"], "outside");
    let edge = by_name("on the right edge: nudged left, inside");
    assert_eq!(
        (edge["exact"]["hit"].clone(), edge["f32"]["hit"].clone()),
        (Value::Bool(true), Value::Bool(true))
    );
    assert_eq!(edge["exact"]["location"], "boundary");
    let face = by_name("ray along the z = min face");
    assert_eq!(face["exact"]["hit"], true);
    assert_eq!(face["exact"]["location"], "edge");
    assert_eq!(face["agree"], true, "textbook hits");
    assert_eq!(face["variants"]["fast"]["hit"], false);
    assert_eq!(
        face["variants"]["fast"]["agree"], false,
        "fast misses: 0 * inf = NaN"
    );
    let vertex = by_name("ray through a triangle vertex");
    assert_eq!(vertex["exact"]["location"], "vertex");
    assert_eq!(vertex["exact"]["t"], "1/1");
}

#[test]
fn check_of_the_six_spec_examples_alone_succeeds() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/spec.jsonl");
    let text = std::fs::read_to_string(path).unwrap();
    let six: String = text.lines().take(6).map(|l| format!("{l}\n")).collect();
    let dir = std::env::temp_dir().join(format!("rayproof-lecture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("six.jsonl");
    std::fs::write(&file, six).unwrap();
    let (out, lines) = run_check(file.to_str().unwrap());
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(lines.len(), 6);
    assert!(
        lines
            .iter()
            .all(|v| v["agree"] == true && v["exact"]["hit"] == true)
    );
    assert!(out.status.success(), "no bad line, exit code 0");
}
