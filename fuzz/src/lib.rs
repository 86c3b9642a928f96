//! The fuzz targets' shared structure.
//!
//! Each query target (`slab`, `crossing`, `winding`, `barycentric`,
//! `plucker`, `ray_polygon`, `sphere`, `plane`, `closest_hit`) reads its
//! input one of two ways:
//!
//! * a leading `0` byte, then a case line in the shared case format: how
//!   the seed corpora (made from `corpus/` by `scripts/fuzz-seeds.sh`) enter;
//! * anything else: structured input through `arbitrary`, which builds the
//!   library's own geometry types with structure that reaches the hard
//!   cases: coordinates on a small integer grid, on a dyadic grid, or raw
//!   bits (NaN and infinities included, which must give a typed error);
//!   rays aimed at a vertex, an edge point, a box corner, edge or face,
//!   with direction components forced to zero (rays in a face plane) and
//!   nudged by a few ulps.
//!
//! What each target asserts (so it can fail). On **every input**:
//!
//! * nothing panics in what runs: invalid input yields the typed error;
//! * every f32 answer is explainable: an answer (of an f32 or f64 form)
//!   that its form's error bound certifies (`rayproof::bound`) equals the
//!   exact (robust) one, under each checked convention the test states
//!   (the sphere states no `cull`, the 2D tests no `tmin_open`: see
//!   [`every_input_checks`]). Where a form has no bound (the angle-sum
//!   winding number) a disagreement is only recorded;
//! * `closest_hit`, whose forms have no bound: the exact engine (its
//!   hierarchy traversed with the conservative box test) equals the exact
//!   brute force over every triangle, under one of those conventions
//!   (picked by the input's hash);
//! * under each of those conventions where no form's answer is certified
//!   (every bound too wide: the input lies near a decision boundary,
//!   where the robust form's exact stage decides), the fast exact and
//!   robust verdicts against the rug reference
//!   (`rayproof::harness::campaign::reference_check_under`), so that
//!   every input gets an independent check under each: a certified
//!   form's answer, a brute force, or rug.
//!
//! On a **sampled input**, one in [`REFERENCE_SAMPLE`] (picked by a hash
//! of its bytes, so a failure replays; every input with
//! `RAYPROOF_FUZZ_SAMPLE=1`), besides, the rug cross-checks, which cost
//! 75–91% of an unsampled execution's time (docs/fuzzing.md):
//!
//! * under every checked convention the fast exact verdict equals the rug
//!   reference's and the robust verdict the reference rounded, and the
//!   certificate checks above run under the conventions the test does not
//!   state too (`rayproof::harness::campaign::reference_checks`);
//! * the independent exact oracles agree (slab vs naive slab, barycentric
//!   vs Plücker, crossing parity vs winding, and on polygons built simple
//!   crossing parity ≡ winding ≠ 0, the +x ray vs the +y ray off the
//!   boundary, the tie rules vs an explicitly perturbed point everywhere,
//!   ray_polygon on triangles vs barycentric, the sphere's rug surds vs
//!   its discriminant by Lagrange's identity, the plane's hit point on the
//!   plane); for `closest_hit`, the exact engine equals the exact brute
//!   force under every checked convention, and the rug reference;
//! * f64 inputs: the target builds f64 queries from its input (see
//!   [`f64_variants`]: widened, scaled across the whole exponent range,
//!   positions and directions in different binades, a coordinate replaced
//!   by an extreme or by raw bits, nudged by an f64 ulp), and on each the
//!   fast exact stage equals the rug reference under every checked
//!   convention (and on triangles the Cramer and Plücker references
//!   agree). f64 queries have no f32 forms, so the certificate checks
//!   are f32-only, as are the other cross-checks above.
//!
//! So a sampled input is checked exactly as every input was before
//! sampling (`check_invariants` and the f64 checks).
//!
//! The `case_parser` target reads case lines; the `scene_parser` target
//! reads the renderer's inputs (see [`run_scene_parser`]).

use arbitrary::Unstructured;
use rayproof::harness::campaign::{
    CHECKED_CONVENTIONS, Truth, certificate_checks, reference_check_under, reference_checks,
};
use rayproof::query::Conventions;
use rayproof::{Query, Query64};

/// The structured input of `test`: each test builds its own from the
/// bytes (`rayproof::query::FuzzInput::fuzz_input`, in the test's folder).
fn structured(test: &str, u: &mut Unstructured) -> arbitrary::Result<Option<(Query, bool)>> {
    rayproof::with_test_named!(
        test,
        |T| T::fuzz_input(u)
            .map(|o| o.map(|(i, simple)| (<T as rayproof::Variant>::wrap(i), simple))),
        Ok(None)
    )
}

/// Decodes a target's input into its query (and whether its polygon is
/// simple by construction); `None` when the input builds no valid query.
pub fn decode(test: &str, data: &[u8]) -> Option<(Query, bool)> {
    if let [0, rest @ ..] = data {
        let text = std::str::from_utf8(rest).ok()?;
        match rayproof::case::parse_line(text) {
            Ok(case) if case.query.name() == test => Some((case.query, false)),
            _ => None,
        }
    } else {
        structured(test, &mut Unstructured::new(data))
            .ok()
            .flatten()
    }
}

/// One input in this many (chosen by [`sample_hash`] of its bytes, so a
/// failing input fails again when replayed) gets the rug cross-checks:
/// [`reference_checks`] (the fast exact stage against the rug reference
/// under every checked convention, the robust verdict against the
/// reference rounded, the test's independent rug oracles) and the f64
/// checks ([`f64_checks`]). They cost 75–91% of an execution; every
/// input still gets the checks of [`every_input_checks`] (and the rug
/// reference where no answer was certified).
/// [`SAMPLE_ENV`] sets another rate.
pub const REFERENCE_SAMPLE: u64 = 32;

/// `RAYPROOF_FUZZ_SAMPLE=N`: the rug cross-checks on one input in `N`
/// instead of [`REFERENCE_SAMPLE`]; `1` checks every input in full, as
/// before sampling (what a seed-corpus replay, `-runs=0`, should use).
pub const SAMPLE_ENV: &str = "RAYPROOF_FUZZ_SAMPLE";

/// The sample rate: [`SAMPLE_ENV`] if set (a positive integer, else a
/// panic, which [`init`] raises before the first input), else
/// [`REFERENCE_SAMPLE`].
pub fn sample_rate() -> u64 {
    static RATE: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *RATE.get_or_init(|| match std::env::var(SAMPLE_ENV) {
        Err(_) => REFERENCE_SAMPLE,
        Ok(v) => match v.trim().parse::<u64>() {
            Ok(n) if n > 0 => n,
            _ => panic!("{SAMPLE_ENV}={v:?}: expected a positive integer (1: every input)"),
        },
    })
}

/// The query targets' start (libFuzzer's initialisation, before any
/// input): reads [`SAMPLE_ENV`], so that a bad value stops the target
/// there, not as the first input's crash.
pub fn init() {
    let _ = sample_rate();
}

/// A hash of the input's bytes (FNV-1a, then a 64-bit finaliser so that
/// the low bits mix): which inputs are sampled, the same on every run.
pub fn sample_hash(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^ (h >> 33)
}

/// Whether input `data` gets the rug cross-checks (see [`REFERENCE_SAMPLE`]).
pub fn sampled(data: &[u8]) -> bool {
    let rate = sample_rate();
    rate == 1 || sample_hash(data).is_multiple_of(rate)
}

/// Runs target `test` on `data`: panics (a fuzz failure) on any violated
/// invariant, naming it and printing the case in the shared format.
///
/// Every input gets [`every_input_checks`], and the rug reference under
/// each convention where those found no certified answer to compare
/// with; a sampled one
/// ([`sampled`]) gets, besides, the rug cross-checks and every checked
/// convention, so that on it the checks are exactly `check_invariants`
/// and the f64 checks, as they were for every input before sampling.
pub fn run(test: &str, data: &[u8]) {
    let Some((query, simple)) = decode(test, data) else {
        return;
    };
    let full = sampled(data);
    let every = every_input_checks(&query, data, full);
    let mut problems = every.problems;
    if full {
        problems.extend(reference_checks(&query, simple));
        problems.extend(f64_checks(&query, data));
    } else {
        for c in &every.uncertified {
            problems.extend(reference_check_under(&query, c).0);
        }
    }
    if !problems.is_empty() {
        let case = rayproof::case::write_case(&rayproof::case::Case::new(query));
        panic!(
            "{test}: invariant violated:\n  {}\ncase: {case}",
            problems.join("\n  ")
        );
    }
}

/// Whether checked convention `k` is the first of [`CHECKED_CONVENTIONS`]
/// to differ from the earlier ones in a convention the query's test
/// states ([`Query::conventions`]): the others decide the query alike by
/// the test's own statement (the sphere has no `cull`, the 2D tests no
/// `tmin_open`), so they are checked on the sampled inputs only.
fn distinct_convention(query: &Query, k: usize) -> bool {
    use rayproof::query::Convention;
    let stated = query.conventions();
    let project = |c: &Conventions| {
        (
            stated.contains(&Convention::Cull).then_some(c.cull),
            stated.contains(&Convention::Tie).then_some(c.tie),
            stated
                .contains(&Convention::TminOpen)
                .then_some(c.tmin_open),
        )
    };
    let key = project(&CHECKED_CONVENTIONS[k]);
    CHECKED_CONVENTIONS[..k].iter().all(|c| project(c) != key)
}

/// What [`every_input_checks`] found.
pub struct EveryInput {
    /// The violated invariants.
    pub problems: Vec<String>,
    /// The conventions checked under which no independent check was
    /// made: no form's answer was certified by its error bound (every
    /// bound too wide: the input is near a decision boundary, where the
    /// robust form's exact stage decides). [`run`] asks the rug reference
    /// under each of them, sampled or not. (`closest_hit` always has one:
    /// the brute force.)
    pub uncertified: Vec<Conventions>,
}

/// The checks every input gets, sampled or not: under every checked
/// convention the test distinguishes (all of them when `all`), each f32
/// and f64 form's answer that its error bound certifies equals the exact
/// (robust) verdict; and for `closest_hit` (whose forms have no bound),
/// the exact engine equals the exact brute force over every triangle,
/// under one of those conventions (picked by the input's hash).
/// Nothing here runs rug: the rug cross-checks are [`run`]'s.
pub fn every_input_checks(query: &Query, data: &[u8], all: bool) -> EveryInput {
    let mut out = EveryInput {
        problems: Vec::new(),
        uncertified: Vec::new(),
    };
    let distinct: Vec<usize> = (0..CHECKED_CONVENTIONS.len())
        .filter(|&k| all || distinct_convention(query, k))
        .collect();
    // The convention the engine is checked under (closest_hit): one of the
    // distinct ones, by the hash's high bits (its low bits pick the sample).
    let engine_under = distinct[(sample_hash(data) >> 32) as usize % distinct.len()];
    for &k in &distinct {
        let c = &CHECKED_CONVENTIONS[k];
        let certified = certificates(query, c, &mut out.problems);
        if let Query::ClosestHit(i) = query {
            if !all && k == engine_under {
                // (On a sampled input the rug oracles make this check,
                // under every convention.)
                let engine = i.closest_hit(c);
                let brute = rayproof::query::closest_hit::engine::brute_force(
                    i.scene.mesh(),
                    &i.ray,
                    &i.interval,
                    c,
                );
                if engine != brute {
                    out.problems.push(format!(
                        "the exact engine ({engine:?}) != the exact brute force ({brute:?}) under {c:?}"
                    ));
                }
            }
        } else if !certified {
            out.uncertified.push(*c);
        }
    }
    out
}

/// The certificate check under `c`, its violations added to `problems`:
/// no form's answer that its error bound certifies differs from the
/// robust verdict it is judged against (`certificate_checks` on the
/// certified forms only: an uncertified one can fail nothing, so the
/// robust verdict is computed only when some form is certified). Returns
/// whether some form was.
fn certificates(query: &Query, c: &Conventions, problems: &mut Vec<String>) -> bool {
    let mut forms = query.run_forms_with(c);
    forms.retain(|f| f.certified);
    if forms.is_empty() {
        return false;
    }
    let mut truth = Truth::new(query, *c, query.robust_with(c));
    problems.extend(certificate_checks(&mut truth, &forms));
    true
}

/// The f64 inputs a query target builds from its f32 query (each a valid
/// f64 query or skipped), from the input's last two bytes and its first
/// eight: the widened query and two of the others:
///
/// * the query widened (every coordinate exact);
/// * scaled by `2^k` (exact; `k` up to `±1016`: the whole exponent range);
/// * mixed binades: positions scaled by `2^a`, directions by `2^b`
///   (`a`, `b` anywhere in `[-1074, 1023]`), so a ray's parameters move
///   across the range as well, down to below the least f64 (`t` about
///   `2^-2000`) and past the largest; what rounds keeps no structure but
///   is still an input the exact paths must decide;
/// * extremes: one coordinate (picked by a byte) replaced by `±f64::MAX`,
///   the least subnormal, the least normal, `1e300` or `1e-300`, so that
///   `1e-300` sits beside `1e300` in one query;
/// * raw bits: one coordinate replaced by the f64 of the first eight
///   bytes (NaN and infinities are refused by the constructors: skipped);
/// * the direction nudged by one f64 ulp.
pub fn f64_variants(query: &Query, data: &[u8]) -> Vec<Query64> {
    let byte = |i: usize| {
        data.get(data.len().wrapping_sub(i + 1))
            .copied()
            .unwrap_or(0)
    };
    let (b0, b1) = (byte(0), byte(1));
    let pick = usize::from(b1);
    let raw = f64::from_bits(u64::from_le_bytes(std::array::from_fn(|i| {
        data.get(i).copied().unwrap_or(0)
    })));
    // `2^e` for any exponent of the f64 range, subnormal ones included.
    let pow2 = |e: i32| {
        if e >= -1022 {
            f64::from_bits(((e.min(1023) + 1023) as u64) << 52)
        } else {
            f64::from_bits(1u64 << (e.max(-1074) + 1074))
        }
    };
    let s = pow2(i32::from(b0 as i8) * 8);
    let spread = |b: u8| -1074 + (i32::from(b) * 2097) / 255;
    let (sa, sb) = (pow2(spread(b0)), pow2(spread(b1.wrapping_mul(37))));
    const EXTREMES: [f64; 8] = [
        f64::MAX,
        -f64::MAX,
        5e-324,
        -5e-324,
        f64::MIN_POSITIVE,
        1e300,
        1e-300,
        -1e300,
    ];
    let extreme = EXTREMES[usize::from(b0) % EXTREMES.len()];
    // Replaces the coordinate the mapping visits `pick`-th (modulo the
    // count, positions and directions alike) by `v`.
    let replace = |v: f64| {
        let seen = std::cell::Cell::new(0usize);
        let count = std::cell::Cell::new(0usize);
        let _ = query.map(
            &|x: f32| {
                count.set(count.get() + 1);
                f64::from(x)
            },
            &|x: f32| {
                count.set(count.get() + 1);
                f64::from(x)
            },
        );
        let k = pick % count.get().max(1);
        let f = |x: f32| {
            let n = seen.get();
            seen.set(n + 1);
            if n == k { v } else { f64::from(x) }
        };
        query.map(&f, &f)
    };
    // The widened query, then two of the five others (picked by the
    // input's second-to-last byte, so that the fuzzer reaches each; five
    // on every input would cost twice the time for the same reach).
    let derived = |k: u8| match k % 5 {
        0 => query.map(&|x: f32| f64::from(x) * s, &|x: f32| f64::from(x) * s),
        1 => query.map(&|x: f32| f64::from(x) * sa, &|x: f32| f64::from(x) * sb),
        2 => replace(extreme),
        3 => replace(raw),
        _ => query.map(&f64::from, &|x: f32| f64::from(x).next_up()),
    };
    [
        Some(query.widen()),
        derived(b1),
        derived(b1 % 5 + 1 + (b1 / 5) % 4),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// The f64 checks of every query target, on each of [`f64_variants`]:
/// the fast exact stage and the rug reference decide alike under every
/// checked convention; on a triangle, the two independent rug references
/// (Cramer's rule and Plücker coordinates) decide alike (but for a
/// degenerate triangle, where only the former says why).
fn f64_checks(query: &Query, data: &[u8]) -> Vec<String> {
    use rayproof::query::Location;
    let mut out = Vec::new();
    for q in f64_variants(query, data) {
        let mut default_reference = None;
        for c in CHECKED_CONVENTIONS {
            let (e, r) = (q.exact_with(&c), q.reference_with(&c));
            if e != r {
                out.push(format!(
                    "f64 fast exact {e:?} != rug reference {r:?} under {c:?}: {q:?}"
                ));
            }
            if c == Conventions::default() {
                default_reference = Some(r);
            }
        }
        let other = match &q {
            Query64::Barycentric(i) => Some(Query64::Plucker(*i)),
            Query64::Plucker(i) => Some(Query64::Barycentric(*i)),
            _ => None,
        };
        if let Some(o) = other {
            let c = Conventions::default();
            // The reference under the defaults is the one just computed.
            let a = default_reference.unwrap_or_else(|| q.reference_with(&c));
            let b = o.reference_with(&c);
            let degenerate = [&a, &b]
                .iter()
                .any(|v| v.location == Some(Location::Degenerate));
            if a != b && !degenerate {
                out.push(format!(
                    "f64 rug references of barycentric and plucker differ: {a:?} vs {b:?}: {q:?}"
                ));
            }
        }
    }
    out
}

/// The `case_parser` target: any bytes parse or give an error; what parses
/// is checked, written, re-read, and must come back the same, bit for bit.
/// Each line is also judged as a claim (nothing may panic), and rayproof's
/// strict JSON reader must accept exactly what serde_json accepts, but for
/// a key given twice and nesting deeper than its bound, which only it
/// refuses, and must read the same value.
pub fn run_case_parser(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for line in text.lines() {
        json_agrees_with_serde(line);
        let j = rayproof::judge::judge_line(
            1,
            line,
            &rayproof::judge::Options {
                t_ulps: 1,
                ..Default::default()
            },
        );
        let _ = serde_json::to_vec(&j.row).expect("a verdict row serializes");
    }
    let whole_is_json = json_agrees_with_serde(&text);
    // The raw bytes through the reader `check` and `judge` use, as a JSONL
    // file, and as a `.json` file where that differs (one JSON value, read
    // whole; any other text a `.json` file reads line by line, as above).
    round_trip_file("fuzz.jsonl", data);
    // `parse_json` reads what `json::parse` reads after a byte-order mark:
    // without one, the answer is the one just computed.
    let is_json = if text.starts_with('\u{feff}') {
        rayproof::case::parse_json(&text).is_ok()
    } else {
        whole_is_json
    };
    if is_json {
        round_trip_file("fuzz.json", data);
    }
}

/// Every case `check` would read from a file named `name` holding `data`
/// writes back and re-reads to the same case, bit for bit.
fn round_trip_file(name: &str, data: &[u8]) {
    for (line, item) in rayproof::case::parse_file_any(name, data) {
        let Ok(case) = item else { continue };
        // Reporting a case runs every test on it: it must not panic.
        let _ = rayproof::check::report_any(line, &case);
        let written = rayproof::case::write_any(&case);
        let again = rayproof::case::parse_any(&written)
            .unwrap_or_else(|e| panic!("written case does not re-read: {e}\n{written}"));
        let rewritten = rayproof::case::write_any(&again);
        assert_eq!(written, rewritten, "a case changed on a round trip");
        assert_eq!(again, case, "a case changed on a round trip: {written}");
    }
}

/// Checks rayproof's JSON reader against serde_json on `text`; returns
/// whether rayproof's reader accepts it.
fn json_agrees_with_serde(text: &str) -> bool {
    use rayproof::json::{JsonError, parse};
    let ours = parse(text);
    let theirs = serde_json::from_str::<serde_json::Value>(text);
    match (&ours, &theirs) {
        (Ok(raw), Ok(v)) => assert_eq!(
            &raw.to_value(),
            v,
            "the JSON readers read {text:?} differently"
        ),
        (Err(JsonError::DuplicateKey(_) | JsonError::TooDeep), _) => {}
        (Err(e), Ok(_)) => {
            panic!("rayproof's JSON reader refuses {text:?} ({e}), serde_json reads it")
        }
        (Ok(_), Err(e)) => {
            panic!("rayproof's JSON reader reads {text:?}, serde_json refuses it ({e})")
        }
        (Err(_), Err(_)) => {}
    }
    ours.is_ok()
}

/// The `scene_parser` target: any bytes, read as a scene in the course's
/// text format, as a JSON scene and as an OBJ file, parse or give an error;
/// nothing panics or overflows the stack. What each reader accepts must
/// hold what it promises:
///
/// * a scene nests within the bound, and the JSON that `--to-json` writes
///   for it reads back (`-input x.json`) as the same scene;
/// * a scene without meshes either is refused by `World::build` with an
///   error or traces: a few camera rays in both arithmetics, shaded with
///   shadows and reflections (meshes are skipped: their files are named by
///   the input, and reading them is not this target's business);
/// * an OBJ mesh has a face and every index names a vertex.
pub fn run_scene_parser(data: &[u8]) {
    use rayproof::render::{parse, scene::Scene};
    let text = String::from_utf8_lossy(data);
    if let Ok(scene) = parse::parse_scene(&text) {
        check_scene(&scene);
    }
    if let Ok(scene) = Scene::from_json(&text) {
        check_scene(&scene);
    }
    if let Ok(mesh) = rayproof::mesh::parse_obj_bytes::<f32>(data) {
        assert!(!mesh.triangles().is_empty(), "an OBJ mesh without a face");
        let n = mesh.vertices().len();
        assert!(
            mesh.triangles().iter().flatten().all(|&i| (i as usize) < n),
            "an OBJ face names a vertex that does not exist"
        );
    }
}

fn check_scene(scene: &rayproof::render::scene::Scene) {
    use rayproof::render::scene::{MAX_NESTING, Object, Scene};
    use rayproof::render::trace::{Arith, TraceSettings, Tracer, TriangleTest};
    use rayproof::render::world::World;
    assert!(
        scene.group.nesting() <= MAX_NESTING,
        "a scene nested too deep"
    );
    let json = scene.to_json();
    let again = Scene::from_json(&json)
        .unwrap_or_else(|e| panic!("--to-json wrote JSON that does not read back: {e}\n{json}"));
    assert_eq!(
        &again, scene,
        "a scene changed on the JSON round trip:\n{json}"
    );
    let mut stack = vec![&scene.group];
    while let Some(o) = stack.pop() {
        match o {
            Object::Mesh { .. } => return,
            Object::Group { objects } => stack.extend(objects),
            Object::Transform { object, .. } => stack.push(object),
            _ => {}
        }
    }
    let Ok(world) = World::build(scene, std::path::Path::new("/nonexistent")) else {
        return;
    };
    for arith in [Arith::F32, Arith::Exact] {
        let settings = TraceSettings {
            arith,
            triangle: TriangleTest::Barycentric,
            shadows: true,
            bounces: 3,
            min_weight: 0.0,
            filter: arith == Arith::Exact,
        };
        let mut tracer = Tracer::new(&world, settings);
        for (i, j) in [(0, 0), (1, 1), (2, 1)] {
            let Some(ray) = world.camera.ray(i, j, 3, 2) else {
                continue;
            };
            if let Some(hit) = tracer.closest(&ray, 0.0, f32::INFINITY) {
                let _ = tracer.shade(&ray, &hit, 0, 1.0);
            }
            let _ = tracer.count_hits(&ray);
        }
    }
}

/// AddressSanitizer's defaults for every target (`ASAN_OPTIONS` still
/// overrides each). Stack-use-after-return detection is off: it gives
/// every call with a large frame a heap-allocated "fake stack" frame,
/// some 15% of an execution, for a bug that safe Rust rules out (rayproof
/// has no `unsafe`, and GMP, the C code, is not instrumented at all); and
/// an allocation's or a free's stack in a report is kept to 2 frames, not
/// 30 (5%). Heap overflows, use after free and leaks are found as before.
/// `ASAN_OPTIONS=detect_stack_use_after_return=1:malloc_context_size=30`
/// restores ASan's own defaults.
#[unsafe(no_mangle)]
pub extern "C" fn __asan_default_options() -> *const std::ffi::c_char {
    c"detect_stack_use_after_return=0:malloc_context_size=2".as_ptr()
}
