//! The C entry points called from Rust: hand-made cases with known answers,
//! the typed results against the JSON rows on generated hard cases, and
//! every failure path (NULL, bad UTF-8, invalid geometry, a caught panic).

use super::*;
use oracle::case::{AnyCase, parse_any};
use oracle::harness::export::{Plan, case_lines};
use oracle::{Query, QueryOf};
use serde_json::Value;

const O: [f32; 3] = [0.25, 0.5, -1.0];
const D: [f32; 3] = [0.0, 0.0, 1.0];
const A: [f32; 3] = [0.0, 0.0, 0.0];
const B: [f32; 3] = [1.0, 0.0, 0.0];
const C: [f32; 3] = [0.0, 1.0, 0.0];

fn tri32(o: [f32; 3], d: [f32; 3]) -> RayproofTriangleF32 {
    unsafe {
        rayproof_triangle_f32(
            o.as_ptr(),
            d.as_ptr(),
            A.as_ptr(),
            B.as_ptr(),
            C.as_ptr(),
            0.0,
            f32::INFINITY,
        )
    }
}

fn last_error() -> String {
    unsafe { CStr::from_ptr(rayproof_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

fn name(p: *const c_char) -> &'static str {
    unsafe { CStr::from_ptr(p) }.to_str().unwrap()
}

/// Takes a returned row: parsed, and freed.
fn take_row(p: *mut c_char) -> Value {
    assert!(!p.is_null());
    let text = unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string();
    unsafe { rayproof_free_string(p) };
    serde_json::from_str(&text).unwrap()
}

fn check_json(line: &str) -> Value {
    let c = CString::new(line).unwrap();
    take_row(unsafe { rayproof_check_json(c.as_ptr()) })
}

fn judge_json(line: &str, t_ulps: u64) -> Value {
    let c = CString::new(line).unwrap();
    take_row(unsafe { rayproof_judge_json(c.as_ptr(), t_ulps) })
}

#[test]
fn a_ray_through_the_interior_hits_at_t_one_on_the_back_face() {
    let r = tri32(O, D);
    assert_eq!(r.status, RayproofStatus::Ok);
    assert!(r.hit);
    assert_eq!(r.t, 1.0);
    assert_eq!(r.location, RayproofLocation::Interior);
    // n = (b - a) × (c - a) = +z, and D · n > 0: the back face.
    assert_eq!(r.front_face, 0);
    assert_eq!(last_error(), "");
}

#[test]
fn rays_through_an_edge_a_vertex_and_along_the_plane_are_located() {
    assert_eq!(tri32([0.5, 0.0, -1.0], D).location, RayproofLocation::Edge);
    assert_eq!(tri32([0.5, 0.5, -1.0], D).location, RayproofLocation::Edge);
    assert_eq!(
        tri32([0.0, 1.0, -1.0], D).location,
        RayproofLocation::Vertex
    );
    let p = tri32([0.0, 0.0, -1.0], [1.0, 0.0, 0.0]);
    assert!(!p.hit);
    assert!(p.t.is_nan());
    assert_eq!(p.location, RayproofLocation::Parallel);
    assert_eq!(p.front_face, -1);
    let outside = tri32([0.75, 0.5, -1.0], D);
    assert!(!outside.hit);
    assert_eq!(outside.location, RayproofLocation::None);
}

#[test]
fn t_is_rounded_once_to_the_precision_of_the_inputs() {
    // The plane z = 0.1 (as an f32 or an f64) from z = 0: t is that value.
    let z32 = 0.1f32;
    let a = [0.0, 0.0, z32];
    let b = [1.0, 0.0, z32];
    let c = [0.0, 1.0, z32];
    let r = unsafe {
        rayproof_triangle_f32(
            [0.25f32, 0.25, 0.0].as_ptr(),
            D.as_ptr(),
            a.as_ptr(),
            b.as_ptr(),
            c.as_ptr(),
            0.0,
            f32::INFINITY,
        )
    };
    assert_eq!(r.t, z32);
    // From z = -1 to z = 0.1f32 the exact t is 1 + 0.1f32, which f32 rounds.
    let r = unsafe {
        rayproof_triangle_f32(
            [0.25f32, 0.25, -1.0].as_ptr(),
            D.as_ptr(),
            a.as_ptr(),
            b.as_ptr(),
            c.as_ptr(),
            0.0,
            f32::INFINITY,
        )
    };
    assert_eq!(r.t, (1.0f64 + f64::from(z32)) as f32);
    let d64 = [0.0, 0.0, 1.0f64];
    let r = unsafe {
        rayproof_triangle_f64(
            [0.25, 0.25, -1.0f64].as_ptr(),
            d64.as_ptr(),
            [0.0, 0.0, 0.1f64].as_ptr(),
            [1.0, 0.0, 0.1f64].as_ptr(),
            [0.0, 1.0, 0.1f64].as_ptr(),
            0.0,
            f64::INFINITY,
        )
    };
    assert_eq!(r.status, RayproofStatus::Ok);
    // 1 + 0.1 (the f64) is exact in rationals; its nearest f64 is 1.1.
    assert_eq!(r.t, 1.1);
}

#[test]
fn the_interval_bounds_the_hit() {
    let r = unsafe {
        rayproof_triangle_f32(
            O.as_ptr(),
            D.as_ptr(),
            A.as_ptr(),
            B.as_ptr(),
            C.as_ptr(),
            0.0,
            0.5,
        )
    };
    assert!(!r.hit);
    let r = unsafe {
        rayproof_triangle_f32(
            O.as_ptr(),
            D.as_ptr(),
            A.as_ptr(),
            B.as_ptr(),
            C.as_ptr(),
            1.0,
            1.0,
        )
    };
    assert!(r.hit);
}

#[test]
fn null_pointers_and_invalid_geometry_are_statuses_with_a_message() {
    let r = unsafe {
        rayproof_triangle_f32(
            O.as_ptr(),
            std::ptr::null(),
            A.as_ptr(),
            B.as_ptr(),
            C.as_ptr(),
            0.0,
            1.0,
        )
    };
    assert_eq!(r.status, RayproofStatus::NullPointer);
    assert!(!r.hit && r.t.is_nan());
    assert_eq!(last_error(), "dir is a null pointer");
    let r = tri32([f32::NAN, 0.0, 0.0], D);
    assert_eq!(r.status, RayproofStatus::InvalidInput);
    assert!(
        last_error().contains("ray.origin[0] is NaN"),
        "{}",
        last_error()
    );
    let r = tri32(O, [0.0; 3]);
    assert_eq!(r.status, RayproofStatus::InvalidInput);
    assert!(
        last_error().contains("non-zero direction"),
        "{}",
        last_error()
    );
    let r = unsafe {
        rayproof_triangle_f32(
            O.as_ptr(),
            D.as_ptr(),
            A.as_ptr(),
            B.as_ptr(),
            C.as_ptr(),
            2.0,
            1.0,
        )
    };
    assert_eq!(r.status, RayproofStatus::InvalidInput);
    assert!(last_error().contains("interval"), "{}", last_error());
    let s = unsafe {
        rayproof_slab_f64(
            [0.0; 3].as_ptr(),
            [1.0, 0.0, 0.0].as_ptr(),
            [1.0; 3].as_ptr(),
            [0.0; 3].as_ptr(),
            0.0,
            f64::INFINITY,
        )
    };
    assert_eq!(s.status, RayproofStatus::InvalidInput);
    assert!(last_error().contains("box.min[0]"), "{}", last_error());
    let j = unsafe {
        rayproof_judge_triangle_f64(
            std::ptr::null(),
            D.map(f64::from).as_ptr(),
            A.map(f64::from).as_ptr(),
            B.map(f64::from).as_ptr(),
            C.map(f64::from).as_ptr(),
            0.0,
            1.0,
            true,
            1.0,
            0,
        )
    };
    assert_eq!(
        (j.status, j.verdict),
        (RayproofStatus::NullPointer, RayproofVerdict::None)
    );
    assert_eq!(last_error(), "origin is a null pointer");
    // A later success clears the message.
    assert!(tri32(O, D).hit);
    assert_eq!(last_error(), "");
}

#[test]
fn a_panic_is_caught_and_reported_not_unwound_into_c() {
    let prev = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let status = typed(
        || -> Result<RayproofStatus, Failure> { panic!("boom") },
        |s| s,
    );
    let row = take_row(json_call(|| panic!("bang {}", 1)));
    std::panic::set_hook(prev);
    assert_eq!(status, RayproofStatus::Internal);
    assert_eq!(last_error(), "internal error: boom");
    assert_eq!(row["error"], "internal error: bang 1");
    assert_eq!(row["line"], 1);
}

#[test]
fn the_slab_entry_exit_and_location_are_exact() {
    // Along the top face y = 1 of [1,2]×[-1,1]×[-1,1]: enters at an edge.
    let s = unsafe {
        rayproof_slab_f32(
            [0.0, 1.0, 0.0f32].as_ptr(),
            [1.0, 0.0, 0.0f32].as_ptr(),
            [1.0, -1.0, -1.0f32].as_ptr(),
            [2.0, 1.0, 1.0f32].as_ptr(),
            0.0,
            f32::INFINITY,
        )
    };
    assert_eq!(s.status, RayproofStatus::Ok);
    assert!(s.hit);
    assert_eq!((s.t, s.t_exit), (1.0, 2.0));
    assert_eq!(s.location, RayproofLocation::Edge);
    let miss = unsafe {
        rayproof_slab_f64(
            [0.0, 1.5, 0.0f64].as_ptr(),
            [1.0, 0.0, 0.0f64].as_ptr(),
            [1.0, -1.0, -1.0f64].as_ptr(),
            [2.0, 1.0, 1.0f64].as_ptr(),
            0.0,
            f64::INFINITY,
        )
    };
    assert!(!miss.hit && miss.t.is_nan() && miss.t_exit.is_nan());
}

#[test]
fn check_json_gives_the_check_row_and_error_rows_for_bad_input() {
    let line = r#"{"query": "barycentric", "ray": {"origin": [0.25, 0.5, -1], "dir": [0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}"#;
    let row = check_json(line);
    let want =
        serde_json::to_value(oracle::check::check_row(1, &parse_any(line).unwrap()).unwrap())
            .unwrap();
    assert_eq!(row, want);
    assert_eq!(row["exact"]["t"], "1/1");
    assert_eq!(row["exact"]["location"], "interior");

    let row = take_row(unsafe { rayproof_check_json(std::ptr::null()) });
    assert_eq!(row["error"], "case_line is a null pointer");
    let bad = [b'{', 0xff, b'}', 0];
    let row = take_row(unsafe { rayproof_check_json(bad.as_ptr().cast()) });
    assert!(
        row["error"]
            .as_str()
            .unwrap()
            .contains("not valid UTF-8 (at byte 1)"),
        "{row}"
    );
    let row = check_json(r#"{"query": "barycentric"}"#);
    let err = parse_any(r#"{"query": "barycentric"}"#)
        .unwrap_err()
        .to_string();
    assert_eq!(row, serde_json::json!({"line": 1, "error": err}));
    let row = check_json(&line.replace("0.25", "1e39"));
    assert!(
        row["error"]
            .as_str()
            .unwrap()
            .contains("rounds to infinity"),
        "{row}"
    );
}

#[test]
fn judge_json_gives_the_judge_row() {
    let claim = r#"{"query": "barycentric", "ray": {"origin": [0.25, 0.5, -1], "dir": [0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "claim": {"hit": true, "t": 1.0000001}}"#;
    let row = judge_json(claim, 0);
    assert_eq!(row["verdict"], "correct");
    assert_eq!(row["t_ulps"], 1);
    assert_eq!(row["within"], false);
    assert_eq!(judge_json(claim, 1)["within"], true);
    let miss = judge_json(
        &claim.replace(r#""hit": true, "t": 1.0000001"#, r#""hit": false"#),
        0,
    );
    assert_eq!(miss["verdict"], "false_miss");
    let bad = judge_json(&claim.replace("\"t\":", "\"tt\":"), 0);
    assert!(bad["error"].as_str().unwrap().contains("claim.tt"), "{bad}");
    let row = take_row(unsafe { rayproof_judge_json(std::ptr::null(), 0) });
    assert_eq!(row["error"], "claim_line is a null pointer");
    unsafe { rayproof_free_string(std::ptr::null_mut()) };
}

#[test]
fn names_are_those_of_the_case_format() {
    use oracle::query::Location as L;
    for l in [
        L::Interior,
        L::Face,
        L::Edge,
        L::Corner,
        L::Vertex,
        L::Inside,
        L::Outside,
        L::Boundary,
        L::Parallel,
        L::Degenerate,
        L::Tangent,
        L::Secant,
    ] {
        assert_eq!(
            name(rayproof_location_name(RayproofLocation::of(Some(l)) as i32)),
            l.name()
        );
    }
    assert_eq!(name(rayproof_location_name(0)), "none");
    assert_eq!(name(rayproof_location_name(13)), "unknown");
    assert_eq!(name(rayproof_location_name(-1)), "unknown");
    let codes = [
        RayproofVerdict::Correct,
        RayproofVerdict::FalseHit,
        RayproofVerdict::FalseMiss,
        RayproofVerdict::WrongLocation,
        RayproofVerdict::WrongWinding,
        RayproofVerdict::WrongCrossings,
    ];
    for (v, code) in oracle::judge::Verdict::ALL.iter().zip(codes) {
        assert_eq!(name(rayproof_verdict_name(code as i32)), v.name());
    }
    assert_eq!(name(rayproof_verdict_name(7)), "unknown");
    assert_eq!(
        name(rayproof_status_name(RayproofStatus::InvalidInput as i32)),
        "invalid_input"
    );
    assert_eq!(name(rayproof_version()), env!("CARGO_PKG_VERSION"));
}

/// The generated hard cases of a test, parsed.
fn generated(test: &str, f64: bool, count: u64) -> Vec<(String, AnyCase)> {
    let plan = Plan {
        tests: vec![test.into()],
        count,
        precision: if f64 {
            oracle::arith::Precision::F64
        } else {
            oracle::arith::Precision::F32
        },
        ..Plan::default()
    };
    let lines = case_lines(&plan).unwrap();
    assert!(lines.len() as u64 >= count);
    lines
        .into_iter()
        .map(|l| (l.clone(), parse_any(&l).unwrap()))
        .collect()
}

/// A row's number, read in the row's precision: an f32 row's decimals
/// are the shortest that read back as the f32, so they are read as f32
/// (once, from the text), an f64 row's as f64.
fn num(v: &Value, f64: bool) -> Option<f64> {
    let text = v.as_number()?.to_string();
    Some(if f64 {
        text.parse::<f64>().unwrap()
    } else {
        f64::from(text.parse::<f32>().unwrap())
    })
}

/// The typed answer, widened: hit, t, location, front face (None for slab).
type Typed = (bool, f64, RayproofLocation, Option<i8>);

fn assert_same_as_row(typed: Typed, row: &Value, line: &str, f64: bool) {
    let e = &row["exact"];
    let nearest = e.get("t_f32").or_else(|| e.get("t_nearest")).unwrap();
    assert_eq!(typed.0, e["hit"].as_bool().unwrap(), "{line}\n{row}");
    match num(nearest, f64) {
        Some(t) => assert_eq!(typed.1, t, "{line}\n{row}"),
        None => assert!(typed.1.is_nan(), "{line}\n{row}"),
    }
    assert_eq!(
        name(rayproof_location_name(typed.2 as i32)),
        e["location"].as_str().unwrap_or("none"),
        "{line}\n{row}"
    );
    let ff = match e.get("front_face").and_then(Value::as_bool) {
        Some(true) => 1,
        Some(false) => 0,
        None => -1,
    };
    if let Some(f) = typed.3 {
        assert_eq!(f, ff, "{line}\n{row}");
    }
}

#[test]
fn typed_triangle_answers_are_the_check_rows_on_every_generated_class() {
    for f64 in [false, true] {
        for (line, case) in generated("barycentric", f64, 6) {
            let row = check_json(&line);
            let typed = match &case {
                AnyCase::F32(c) => {
                    let QueryOf::Barycentric(i) = &c.query else {
                        unreachable!()
                    };
                    let [a, b, cc] = i.triangle.vertices().map(|v| v.to_array());
                    let r = unsafe {
                        rayproof_triangle_f32(
                            i.ray.origin().to_array().as_ptr(),
                            i.ray.dir().to_array().as_ptr(),
                            a.as_ptr(),
                            b.as_ptr(),
                            cc.as_ptr(),
                            i.interval.tmin(),
                            i.interval.tmax(),
                        )
                    };
                    assert_eq!(r.status, RayproofStatus::Ok);
                    (r.hit, f64::from(r.t), r.location, Some(r.front_face))
                }
                AnyCase::F64(c) => {
                    let QueryOf::Barycentric(i) = &c.query else {
                        unreachable!()
                    };
                    let [a, b, cc] = i.triangle.vertices().map(|v| v.to_array());
                    let r = unsafe {
                        rayproof_triangle_f64(
                            i.ray.origin().to_array().as_ptr(),
                            i.ray.dir().to_array().as_ptr(),
                            a.as_ptr(),
                            b.as_ptr(),
                            cc.as_ptr(),
                            i.interval.tmin(),
                            i.interval.tmax(),
                        )
                    };
                    assert_eq!(r.status, RayproofStatus::Ok);
                    (r.hit, r.t, r.location, Some(r.front_face))
                }
            };
            assert_same_as_row(typed, &row, &line, f64);
        }
    }
}

#[test]
fn typed_slab_answers_are_the_check_rows_on_every_generated_class() {
    for f64 in [false, true] {
        for (line, case) in generated("slab", f64, 6) {
            let row = check_json(&line);
            let (typed, t_exit) = match &case {
                AnyCase::F32(c) => {
                    let QueryOf::Slab(i) = &c.query else {
                        unreachable!()
                    };
                    let r = unsafe {
                        rayproof_slab_f32(
                            i.ray.origin().to_array().as_ptr(),
                            i.ray.dir().to_array().as_ptr(),
                            i.aabb.min().to_array().as_ptr(),
                            i.aabb.max().to_array().as_ptr(),
                            i.interval.tmin(),
                            i.interval.tmax(),
                        )
                    };
                    assert_eq!(r.status, RayproofStatus::Ok);
                    (
                        (r.hit, f64::from(r.t), r.location, None),
                        f64::from(r.t_exit),
                    )
                }
                AnyCase::F64(c) => {
                    let QueryOf::Slab(i) = &c.query else {
                        unreachable!()
                    };
                    let r = unsafe {
                        rayproof_slab_f64(
                            i.ray.origin().to_array().as_ptr(),
                            i.ray.dir().to_array().as_ptr(),
                            i.aabb.min().to_array().as_ptr(),
                            i.aabb.max().to_array().as_ptr(),
                            i.interval.tmin(),
                            i.interval.tmax(),
                        )
                    };
                    assert_eq!(r.status, RayproofStatus::Ok);
                    ((r.hit, r.t, r.location, None), r.t_exit)
                }
            };
            assert_same_as_row(typed, &row, &line, f64);
            // t_exit: the row's exact fraction, rounded to the precision.
            match row["exact"]["t_exit"].as_str() {
                Some(q) => {
                    let f = oracle::arith::Fraction::parse(q).unwrap();
                    let want = if f64 {
                        f.round::<f64>()
                    } else {
                        f64::from(f.round::<f32>())
                    };
                    assert_eq!(t_exit, want, "{line}\n{row}");
                }
                None => assert!(t_exit.is_nan(), "{line}\n{row}"),
            }
        }
    }
}

/// A claim for a generated f32 triangle case: the exact answer, flipped
/// or nudged by the index so that every verdict and `t` distance occurs.
fn claim_of(k: usize, exact: &RayproofTriangleF32) -> (bool, f32) {
    let hit = if k.is_multiple_of(5) {
        !exact.hit
    } else {
        exact.hit
    };
    let t = match (hit, k % 3) {
        (false, _) => f32::NAN,
        (true, 0) if exact.hit => exact.t.next_up(),
        (true, 1) => f32::NAN,
        _ if exact.hit => exact.t,
        _ => 1.0,
    };
    (hit, t)
}

#[test]
fn the_typed_judge_agrees_with_the_judge_rows() {
    let mut seen = std::collections::BTreeSet::new();
    for (k, (line, case)) in generated("barycentric", false, 6).into_iter().enumerate() {
        let AnyCase::F32(c) = &case else {
            unreachable!()
        };
        let Query::Barycentric(i) = &c.query else {
            unreachable!()
        };
        let [a, b, cc] = i.triangle.vertices().map(|v| v.to_array());
        let (o, d) = (i.ray.origin().to_array(), i.ray.dir().to_array());
        let (tmin, tmax) = (i.interval.tmin(), i.interval.tmax());
        let exact = unsafe {
            rayproof_triangle_f32(
                o.as_ptr(),
                d.as_ptr(),
                a.as_ptr(),
                b.as_ptr(),
                cc.as_ptr(),
                tmin,
                tmax,
            )
        };
        let (hit, t) = claim_of(k, &exact);
        let j = unsafe {
            rayproof_judge_triangle_f32(
                o.as_ptr(),
                d.as_ptr(),
                a.as_ptr(),
                b.as_ptr(),
                cc.as_ptr(),
                tmin,
                tmax,
                hit,
                t,
                0,
            )
        };
        assert_eq!(j.status, RayproofStatus::Ok);
        // Debug output compares NaN t as equal.
        assert_eq!(format!("{:?}", j.exact), format!("{exact:?}"));
        let claim = if t.is_nan() {
            format!(r#"{{"hit": {hit}}}"#)
        } else {
            format!(r#"{{"hit": {hit}, "t": {t}}}"#)
        };
        let claim_line = format!(r#"{},"claim":{claim}}}"#, line.strip_suffix('}').unwrap());
        let row = judge_json(&claim_line, 0);
        assert_eq!(
            name(rayproof_verdict_name(j.verdict as i32)),
            row["verdict"].as_str().unwrap(),
            "{claim_line}\n{row}"
        );
        assert_eq!(
            j.t_compared,
            row.get("t_ulps").is_some(),
            "{claim_line}\n{row}"
        );
        if j.t_compared {
            assert_eq!(
                Some(j.t_ulps),
                row["t_ulps"].as_u64(),
                "{claim_line}\n{row}"
            );
            assert_eq!(
                Some(j.within),
                row["within"].as_bool(),
                "{claim_line}\n{row}"
            );
        }
        seen.insert((row["verdict"].as_str().unwrap().to_string(), j.t_ulps));
    }
    for v in ["correct", "false_hit", "false_miss"] {
        assert!(seen.iter().any(|(s, _)| s == v), "no {v} among {seen:?}");
    }
    assert!(
        seen.iter().any(|(_, u)| *u == 1),
        "no 1-ulp t among {seen:?}"
    );
}
