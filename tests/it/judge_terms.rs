//! A renderer judged in its own terms: the same answers written as `prim`
//! and `t`, as `vertices`, as `distance` and as `point` give the same
//! verdicts, and `--claims-arith f64` judges an f64 caster's unrounded
//! answers in f64 ulps.

use rayproof::case::ReadContext;
use rayproof::judge::{Options, judge_line_in};
use serde_json::{Value, json};
use std::collections::BTreeMap;

const MESH: &str = "scenes/bunny.obj";

/// The hard cases `rayproof cases --mesh` writes for the bunny.
fn cases() -> Vec<Value> {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rayproof"))
        .args(["cases", "--mesh", MESH, "--count", "25"])
        .output()
        .expect("rayproof runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// The mesh's vertices and triangles, read as a second program would.
fn mesh() -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let loaded =
        rayproof::query::closest_hit::engine::load::<f32>(std::path::Path::new(MESH), 1 << 30)
            .unwrap();
    let m = loaded.scene.mesh();
    let v = m.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
    (v, m.triangles().to_vec())
}

fn f3(v: &Value) -> [f32; 3] {
    [0, 1, 2].map(|k| v[k].as_f64().unwrap() as f32)
}

/// A third-party-style Möller–Trumbore over every triangle, in f32 or in
/// f64 (on the f32 mesh): the closest (prim, t), two-sided, t ≥ 0.
fn moller_trumbore<T>(o: [T; 3], d: [T; 3], v: &[[T; 3]], tris: &[[u32; 3]]) -> Option<(u32, T)>
where
    T: Copy
        + PartialOrd
        + std::ops::Sub<Output = T>
        + std::ops::Mul<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Div<Output = T>
        + From<f32>,
{
    let sub = |a: [T; 3], b: [T; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [T; 3], b: [T; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: [T; 3], b: [T; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let (zero, one) = (T::from(0.0), T::from(1.0));
    let mut best: Option<(u32, T)> = None;
    for (p, t) in tris.iter().enumerate() {
        let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
        let (e1, e2) = (sub(b, a), sub(c, a));
        let pv = cross(d, e2);
        let det = dot(e1, pv);
        if det == zero {
            continue;
        }
        let inv = one / det;
        let tv = sub(o, a);
        let u = dot(tv, pv) * inv;
        if u < zero || u > one {
            continue;
        }
        let qv = cross(tv, e1);
        let w = dot(d, qv) * inv;
        if w < zero || u + w > one {
            continue;
        }
        let t = dot(e2, qv) * inv;
        if t >= zero && best.is_none_or(|(_, b)| t < b) {
            best = Some((p as u32, t));
        }
    }
    best
}

/// The verdict counts of `claims` judged under `opts`; panics on an error
/// row.
fn verdicts(claims: &[Value], opts: &Options) -> BTreeMap<String, u64> {
    let mut counts = BTreeMap::new();
    for (i, c) in claims.iter().enumerate() {
        let j = judge_line_in(i + 1, &c.to_string(), opts, &ReadContext::default());
        assert!(j.row.error.is_none(), "{c}: {:?}", j.row.error);
        *counts
            .entry(j.row.verdict.unwrap().to_string())
            .or_insert(0) += 1;
    }
    counts
}

fn with_claim(case: &Value, claim: Value) -> Value {
    let mut c = case.clone();
    c["claim"] = claim;
    c
}

#[test]
fn vertices_distance_and_point_claims_give_the_verdicts_of_prim_and_t() {
    let cases = cases();
    let (v, tris) = mesh();
    let mut forms: [Vec<Value>; 5] = Default::default();
    for case in &cases {
        let (o, d) = (f3(&case["ray"]["origin"]), f3(&case["ray"]["dir"]));
        let Some((p, t)) = moller_trumbore(o, d, &v, &tris) else {
            for f in &mut forms {
                f.push(with_claim(case, json!({"hit": false})));
            }
            continue;
        };
        let ijk = tris[p as usize];
        // What an API that normalises rays, or returns a point, gives.
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let point = [0, 1, 2].map(|k| o[k] + t * d[k]);
        let claims = [
            json!({"hit": true, "prim": p, "t": t}),
            json!({"hit": true, "vertices": [ijk[2], ijk[0], ijk[1]], "t": t}),
            json!({"hit": true, "prim": p, "distance": t * len}),
            json!({"hit": true, "vertices": ijk, "point": point}),
            json!({"hit": true, "vertices": ijk, "distance": t * len, "point": point}),
        ];
        for (f, claim) in forms.iter_mut().zip(claims) {
            f.push(with_claim(case, claim));
        }
    }
    let opts = Options::default();
    let by_prim = verdicts(&forms[0], &opts);
    assert!(
        by_prim.len() > 1,
        "the hard rays catch the f32 form out: {by_prim:?}"
    );
    for (k, f) in forms.iter().enumerate().skip(1) {
        assert_eq!(verdicts(f, &opts), by_prim, "form {k}");
    }
}

#[test]
fn an_f64_casters_unrounded_answers_are_judged_in_f64_ulps() {
    let cases = cases();
    let (v, tris) = mesh();
    let v64: Vec<[f64; 3]> = v.iter().map(|p| p.map(f64::from)).collect();
    let mut claims = Vec::new();
    for case in &cases {
        let (o, d) = (f3(&case["ray"]["origin"]), f3(&case["ray"]["dir"]));
        let claim = match moller_trumbore(o.map(f64::from), d.map(f64::from), &v64, &tris) {
            Some((p, t)) => json!({"hit": true, "prim": p, "t": t}),
            None => json!({"hit": false}),
        };
        claims.push(with_claim(case, claim));
    }
    let f64_opts = Options {
        claims_f64: true,
        ..Options::default()
    };
    // The verdicts do not depend on the claims' precision.
    assert_eq!(
        verdicts(&claims, &f64_opts),
        verdicts(&claims, &Options::default())
    );
    let mut judged = 0;
    for (i, c) in claims.iter().enumerate() {
        let line = c.to_string();
        let wide = judge_line_in(i + 1, &line, &f64_opts, &ReadContext::default()).value();
        let narrow = judge_line_in(i + 1, &line, &Options::default(), &ReadContext::default());
        let narrow = narrow.value();
        if wide["verdict"] != "correct" || wide.get("t_ulps").is_none() {
            continue;
        }
        judged += 1;
        // t_nearest is the f64 nearest the exact t, not the f32 one.
        let exact = rayproof::arith::Fraction::parse(wide["exact"]["t"].as_str().unwrap()).unwrap();
        assert_eq!(
            wide["exact"]["t_nearest"].as_f64().unwrap(),
            exact.round::<f64>()
        );
        // (An f32 row writes the f32's shortest text, so read it as f32.)
        assert_eq!(
            narrow["exact"]["t_nearest"].as_f64().unwrap() as f32,
            exact.round::<f32>()
        );
        // Away from t = 0, an f64 Möller–Trumbore is within a few f64 ulps.
        if c["class"] != "spawn" {
            let u = wide["t_ulps"].as_u64().unwrap();
            assert!(u <= 1 << 12, "{line}: {u} f64 ulps");
        }
    }
    assert!(judged > 50, "{judged} correct hits with a t");
}
