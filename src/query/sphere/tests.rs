use super::*;
use crate::query::Conventions;
use glam::Vec3;

fn input(o: [f32; 3], d: [f32; 3], c: [f32; 3], r: f32) -> Input {
    Input {
        ray: RayOf::new(Vec3::from(o), Vec3::from(d)).unwrap(),
        interval: IntervalOf::default(),
        sphere: SphereOf::new(Vec3::from(c), r).unwrap(),
    }
}

fn open() -> Conventions {
    Conventions {
        tmin_open: true,
        ..Conventions::default()
    }
}

#[test]
fn a_tangent_ray_hits_at_the_double_root_and_one_ulp_outside_misses() {
    let tangent = input([1.0, 0.0, -3.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    let v = SphereTest::exact(&tangent, &Conventions::default());
    assert!(v.hit);
    assert_eq!(v.location, Some(Location::Tangent));
    assert_eq!(v.t, Fraction::parse("3/1"));
    assert_eq!(
        SphereTest::robust(&tangent, &Conventions::default()).t,
        Some(3.0)
    );
    let outside = input(
        [1.0f32.next_up(), 0.0, -3.0],
        [0.0, 0.0, 1.0],
        [0.0; 3],
        1.0,
    );
    assert!(!SphereTest::exact(&outside, &Conventions::default()).hit);
    let inside = input(
        [1.0f32.next_down(), 0.0, -3.0],
        [0.0, 0.0, 1.0],
        [0.0; 3],
        1.0,
    );
    let v = SphereTest::exact(&inside, &Conventions::default());
    assert_eq!(v.location, Some(Location::Secant));
    assert!(v.t.is_none() && v.t_root.is_some(), "irrational: {v:?}");
}

#[test]
fn an_origin_on_the_surface_hits_at_t_zero_unless_tmin_is_open() {
    // Pointing out of the sphere: roots −2 and 0.
    let out = input([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3], 1.0);
    let v = SphereTest::exact(&out, &Conventions::default());
    assert_eq!((v.hit, v.t), (true, Fraction::parse("0/1")));
    assert!(!SphereTest::exact(&out, &open()).hit);
    assert!(!SphereTest::robust(&out, &open()).hit);
    // Pointing in: roots 0 and 2; with an open tmin the far side is hit.
    let inward = input([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0; 3], 1.0);
    assert_eq!(
        SphereTest::exact(&inward, &Conventions::default()).t,
        Fraction::parse("0/1")
    );
    let v = SphereTest::exact(&inward, &open());
    assert_eq!((v.hit, v.t), (true, Fraction::parse("2/1")));
    assert_eq!(SphereTest::robust(&inward, &open()).t, Some(2.0));
    #[cfg(feature = "rug")]
    for c in [Conventions::default(), open()] {
        assert_eq!(
            SphereTest::reference(&inward, &c),
            SphereTest::exact(&inward, &c)
        );
        assert_eq!(SphereTest::reference(&out, &c), SphereTest::exact(&out, &c));
    }
}

#[test]
fn a_ray_starting_inside_hits_the_larger_root_as_a_root_string() {
    let i = input([0.0; 3], [1.0, 1.0, 0.0], [0.0; 3], 1.0);
    let v = SphereTest::exact(&i, &Conventions::default());
    let root = v.t_root.clone().expect("t = 1/√2 is irrational");
    assert!(root.larger);
    assert_eq!(root.to_string(), "root:larger:2/1,0/1,-1/1");
    assert_eq!(v.rounded::<f64>().t, Some(0.5f64.sqrt()));
    assert_eq!(
        SphereTest::robust64(&i, &Conventions::default()).t,
        Some(0.5f64.sqrt())
    );
}

#[test]
fn the_interval_is_closed_at_both_ends() {
    let mut i = input([0.0, 0.0, -3.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    // Roots 2 and 4.
    i.interval = IntervalOf::new(2.0, 2.0).unwrap();
    assert_eq!(
        SphereTest::exact(&i, &Conventions::default()).t,
        Fraction::parse("2/1")
    );
    i.interval = IntervalOf::new(4.0, 9.0).unwrap();
    assert_eq!(
        SphereTest::exact(&i, &Conventions::default()).t,
        Fraction::parse("4/1")
    );
    assert!(
        !SphereTest::exact(&i, &open()).hit,
        "(4, 9] excludes the far root 4"
    );
    i.interval = IntervalOf::new(2.0f32.next_up(), 4.0f32.next_down()).unwrap();
    assert!(!SphereTest::exact(&i, &Conventions::default()).hit);
}

#[test]
fn the_exact_stage_alone_agrees_with_the_filtered_robust_form() {
    let mut rng = crate::classes::Rng::new(7);
    for class in classes::CLASSES {
        for _ in 0..200 {
            let Some(b) = (class.build)(&mut rng) else {
                continue;
            };
            let i = &b.inputs[0];
            for open in [false, true] {
                let q = Coords::of(i);
                assert_eq!(
                    robust_query::<f32>(&q, open),
                    robust_exact::<f32>(&q, open),
                    "{}: {i:?}",
                    class.name
                );
                assert_eq!(
                    robust_query::<f64>(&q, open),
                    robust_exact::<f64>(&q, open),
                    "{}: {i:?}",
                    class.name
                );
            }
        }
    }
}

#[test]
fn f64_inputs_across_the_whole_exponent_range_are_decided_without_panic() {
    let tiny = f64::from_bits(1);
    let huge = f64::MAX / 4.0;
    let i = InputOf::<f64> {
        ray: RayOf::new(glam::DVec3::new(tiny, 0.0, -huge), glam::DVec3::Z).unwrap(),
        interval: IntervalOf::default(),
        sphere: SphereOf::new(glam::DVec3::new(0.0, 0.0, 0.0), huge).unwrap(),
    };
    // The origin is on the sphere up to `tiny`: a hit near t = 0 (inside
    // by tiny² it is not: |R − c|² = tiny² + huge² > huge²).
    let v = SphereTest::exact(&i, &Conventions::default());
    assert!(v.hit);
    #[cfg(feature = "rug")]
    assert_eq!(v, SphereTest::reference(&i, &Conventions::default()));
}

#[test]
fn certified_forms_agree_with_the_exact_answer_on_easy_rays() {
    let i = input([0.2, 0.1, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    for f in SphereTest::forms() {
        assert!((f.certified)(&i), "{} certifies an easy hit", f.name);
        assert!((f.run)(&i).hit, "{}", f.name);
    }
    let miss = input([3.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    for f in SphereTest::forms() {
        assert!((f.certified)(&miss), "{} certifies an easy miss", f.name);
        assert!(!(f.run)(&miss).hit, "{}", f.name);
    }
    // The tangent ray is never certified.
    let t = input([1.0, 0.0, -3.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    for f in SphereTest::forms() {
        assert!(!(f.certified)(&t), "{} certifies a tangent", f.name);
    }
}

#[test]
fn every_form_finds_both_exact_roots_of_a_lecture_sphere() {
    // Roots 4 and 6; from inside (origin at the centre) only 1.
    let i = input([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    let inside = input([0.0; 3], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    for (name, f) in [
        ("textbook", textbook_of::<f32> as fn(&Input) -> Option<f32>),
        ("half_b", half_b_of::<f32>),
        ("rtg", rtg_of::<f32>),
    ] {
        assert_eq!(f(&i), Some(4.0), "{name}");
        assert_eq!(f(&inside), Some(1.0), "{name}");
    }
    assert_eq!(rtg_of::<f64>(&i), Some(4.0));
}

#[test]
fn the_exact_search_starts_within_ulps_of_a_huge_spheres_roots() {
    use crate::arith::root;
    // |R − c|² − r² cancels in f64 (both about 10^60): an estimate from
    // the f64 inputs is off by far more than the root itself, one from
    // the exact coefficients within a few ulps.
    let i = input(
        [0.25, 0.5, 0.75],
        [0.001, 0.002, 1.0],
        [0.0, 0.0, 1e30],
        1e30,
    );
    let q = robust::Coords::of(&i);
    let s = robust::Ints::of(&q);
    let oc: [f64; 3] = std::array::from_fn(|k| q.origin[k] - q.center[k]);
    let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let (a, b, c) = (
        dot(q.dir, q.dir),
        2.0 * dot(q.dir, oc),
        dot(oc, oc) - q.radius * q.radius,
    );
    for larger in [false, true] {
        let t: f64 = robust::round_exact(&s, larger);
        let ulps = |x: f64| (x.to_bits() as i64 - t.to_bits() as i64).unsigned_abs();
        assert!(
            ulps(s.estimate(larger)) <= 4,
            "{larger}: {t} vs {}",
            s.estimate(larger)
        );
        if !larger {
            let naive = root::estimate(a, b, c, larger);
            assert!(ulps(naive) > 1 << 20, "the f64 estimate {naive} near {t}");
        }
    }
}
