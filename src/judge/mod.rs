//! Judging another renderer's answers against the exact oracle
//! (`rayproof judge`, `docs/format.md`, "Claims and judge rows").
//!
//! A claim line is a case plus `claim`: `hit` (required), and where the
//! renderer gives them `t` (in the case's precision: a number, a hex float
//! or `bits:`), `location`, `winding`, `crossings`, `front_face`. Any other
//! field of `claim` makes the line an error row. [`judge_line`] decides
//! the case exactly (under its `cull` and `tie`) and gives the verdict:
//! the first of `false_hit`, `false_miss`, `wrong_location`,
//! `wrong_winding`, `wrong_crossings` that applies, else `correct`. A `t`
//! that differs is not a wrong verdict: `t_ulps` (the distance from the
//! claimed `t` to the exact `t` correctly rounded to the case's precision,
//! in units in the last place of that precision), `t_rel` and `within`
//! (`t_ulps` at most the tolerance) say how far it is. A claimed
//! `front_face` is checked into `front_face_ok`.
//!
//! [`Summary`] gathers the rows: verdict counts by test × class (the
//! case's `class`, else its `name`), a `t_ulps` histogram, and per `group`
//! (cases sharing an id are the triangles one ray is tested against) the
//! group's claimed hits — holes (none claimed where the exact test hits
//! some member), single, multiple — with each hole classed as a `crack`
//! or a `graze` (`crate::query::triangle::hole_kind`).
//!
//! ```
//! use rayproof::judge::{judge_line, Options};
//! let line = r#"{"query": "barycentric", "ray": {"origin": [0.25, 0.5, -1], "dir": [0, 0, 1]}, "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "claim": {"hit": true, "t": 1.0000001}}"#;
//! let j = judge_line(1, line, &Options::default());
//! assert_eq!(j.value()["verdict"], "correct");
//! assert_eq!(j.value()["t_ulps"], 1);
//! assert_eq!(j.value()["within"], false);
//! ```

use crate::arith::{Fraction, Precision, Real};
use crate::case::{AnyCase, ReadContext, from_raw_in, parse_num_raw, parse_raw};
use crate::check::ExactRow;
use crate::json::Raw;
use crate::query::triangle::{HoleKind, RayCoords, TriangleCoords};
use crate::query::{ClaimedPrim, ExactVerdict, Location};
use serde::Serialize;
use serde_json::Value;

pub mod groups;
mod report;

pub use report::{Counts, GroupCensus, GroupTotals, Report, Summary, T_ULPS_BUCKETS};

/// How claims are judged.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// The largest `t` error, in ulps of the claims' precision, that counts
    /// as `within` (default 0: exactly the correctly rounded `t`).
    pub t_ulps: u64,
    /// `--claims-arith f64`: the claims' numbers are f64 answers, judged in
    /// f64 (an f32 case widened exactly: `t_nearest` and every ulps figure
    /// in f64). `false`: in the case's own precision.
    pub claims_f64: bool,
}

/// A judged claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The claim decides as the exact test does.
    Correct,
    /// Claimed hit (inside), exact miss (outside).
    FalseHit,
    /// Claimed miss, exact hit.
    FalseMiss,
    /// Both hit, at another location.
    WrongLocation,
    /// Another winding number.
    WrongWinding,
    /// Another crossing count.
    WrongCrossings,
    /// A closest hit claimed on a triangle that is not among the closest
    /// (`prim_is`: `farther`, `neighbour` or `missed`).
    WrongPrim,
}

impl Verdict {
    /// The name rows and reports use.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Correct => "correct",
            Verdict::FalseHit => "false_hit",
            Verdict::FalseMiss => "false_miss",
            Verdict::WrongLocation => "wrong_location",
            Verdict::WrongWinding => "wrong_winding",
            Verdict::WrongCrossings => "wrong_crossings",
            Verdict::WrongPrim => "wrong_prim",
        }
    }

    /// Every verdict, in the order the spec lists them.
    pub const ALL: [Verdict; 7] = [
        Verdict::Correct,
        Verdict::FalseHit,
        Verdict::FalseMiss,
        Verdict::WrongLocation,
        Verdict::WrongWinding,
        Verdict::WrongCrossings,
        Verdict::WrongPrim,
    ];
}

/// The fields a claim may give.
pub const CLAIM_FIELDS: [&str; 11] = [
    "hit",
    "t",
    "t_exit",
    "location",
    "winding",
    "crossings",
    "front_face",
    "prim",
    "vertices",
    "point",
    "distance",
];

/// The location names a claim may give: every [`Location`].
const LOCATIONS: &[Location] = Location::ALL;

/// A renderer's answer, read from `claim`.
#[derive(Debug, Clone, PartialEq)]
struct Claim {
    hit: bool,
    t: Option<f64>,
    location: Option<String>,
    winding: Option<i64>,
    crossings: Option<u64>,
    front_face: Option<bool>,
    prim: Option<ClaimedPrim>,
    t_exit: Option<f64>,
    /// The hit point, in the claims' precision.
    point: Option<[f64; 3]>,
    /// The distance along the unit direction, `t·|D|`.
    distance: Option<f64>,
}

fn read_claim(claim: Option<&Raw>, precision: Precision) -> Result<Claim, String> {
    let claim = claim.ok_or("missing field `claim` (the renderer's answer)")?;
    let obj = claim
        .as_object()
        .ok_or_else(|| format!("`claim` must be an object, found {claim}"))?;
    let mut c = Claim {
        hit: false,
        t: None,
        location: None,
        winding: None,
        crossings: None,
        front_face: None,
        prim: None,
        t_exit: None,
        point: None,
        distance: None,
    };
    let mut hit = None;
    let number = |field: &str, v: &Raw| -> Result<f64, String> {
        match precision {
            Precision::F64 => parse_num_raw::<f64>(field, v).map_err(|e| e.to_string()),
            Precision::F32 => parse_num_raw::<f32>(field, v)
                .map(f64::from)
                .map_err(|e| e.to_string()),
        }
    };
    for (k, v) in obj {
        let wrong = |what: &str| format!("`claim.{k}` must be {what}, found {v}");
        let int = |v: &Raw| match v {
            Raw::Num(n) => n.parse::<i64>().ok(),
            _ => None,
        };
        match (k.as_ref(), v) {
            (_, Raw::Null) if k != "hit" => {}
            ("hit", Raw::Bool(b)) => hit = Some(*b),
            ("hit", _) => return Err(wrong("true or false")),
            ("t", v) => c.t = Some(number("claim.t", v)?),
            ("t_exit", v) => c.t_exit = Some(number("claim.t_exit", v)?),
            ("location", Raw::Str(s)) if LOCATIONS.iter().any(|l| l.name() == s) => {
                c.location = Some(s.to_string())
            }
            ("location", _) => {
                return Err(wrong(&format!(
                    "a location name ({})",
                    LOCATIONS
                        .iter()
                        .map(|l| l.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            ("prim" | "vertices", _) if c.prim.is_some() => {
                return Err(
                    "`claim.prim` and `claim.vertices` both name the triangle: give one".into(),
                );
            }
            ("prim", v) => {
                c.prim = Some(ClaimedPrim::Index(
                    int(v)
                        .and_then(|n| u64::try_from(n).ok())
                        .ok_or_else(|| wrong("a triangle index (an integer from 0)"))?,
                ))
            }
            ("vertices", v) => {
                let index = |v: &Raw| int(v).and_then(|n| u64::try_from(n).ok());
                let ijk = match v {
                    Raw::Arr(a) if a.len() == 3 => match (index(&a[0]), index(&a[1]), index(&a[2]))
                    {
                        (Some(i), Some(j), Some(k)) => Some([i, j, k]),
                        _ => None,
                    },
                    _ => None,
                };
                c.prim = Some(ClaimedPrim::Vertices(ijk.ok_or_else(|| {
                    wrong("three vertex indices [i, j, k] (integers from 0)")
                })?));
            }
            ("point", v) => {
                let p = match v {
                    Raw::Arr(a) if a.len() == 3 => [
                        number("claim.point[0]", &a[0])?,
                        number("claim.point[1]", &a[1])?,
                        number("claim.point[2]", &a[2])?,
                    ],
                    _ => return Err(wrong("a point [x, y, z]")),
                };
                c.point = Some(p);
            }
            ("distance", v) => c.distance = Some(number("claim.distance", v)?),
            ("winding", v) => c.winding = Some(int(v).ok_or_else(|| wrong("an integer"))?),
            ("crossings", v) => {
                c.crossings = Some(
                    int(v)
                        .and_then(|n| u64::try_from(n).ok())
                        .ok_or_else(|| wrong("a non-negative integer"))?,
                )
            }
            ("front_face", Raw::Bool(b)) => c.front_face = Some(*b),
            ("front_face", _) => return Err(wrong("true or false")),
            _ => {
                return Err(format!(
                    "`claim.{k}` is not a claim field (one of {})",
                    CLAIM_FIELDS.join(", ")
                ));
            }
        }
    }
    c.hit = hit.ok_or("`claim.hit` is required")?;
    Ok(c)
}

/// A wrong claim's point on a mesh, for `judge --report`'s picture.
#[derive(Debug, Clone)]
pub struct Mark {
    /// The mesh and its path as the case names it.
    pub scene: (std::sync::Arc<crate::Scene>, String),
    /// The exact closest hit point (the claimed point for a false hit).
    pub point: [f64; 3],
    /// The verdict.
    pub verdict: Verdict,
    /// A false miss's hole.
    pub hole: Option<HoleKind>,
    /// A wrong prim's `prim_is`.
    pub prim_is: Option<crate::query::PrimIs>,
}

impl PartialEq for Mark {
    fn eq(&self, o: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.scene.0, &o.scene.0)
            && self.scene.1 == o.scene.1
            && self.point == o.point
            && (self.verdict, self.hole, self.prim_is) == (o.verdict, o.hole, o.prim_is)
    }
}

/// The marks kept of one mesh: the mesh, and each wrong claim's point.
#[derive(Debug, Clone)]
pub struct MeshMarks {
    /// The mesh.
    pub scene: std::sync::Arc<crate::Scene>,
    /// The points, with verdict, hole and `prim_is`.
    pub points: Vec<MarkPoint>,
}

/// One wrong claim's mark: the point, its verdict, hole and `prim_is`.
pub type MarkPoint = (
    [f64; 3],
    Verdict,
    Option<HoleKind>,
    Option<crate::query::PrimIs>,
);

/// The most marks kept for the pictures (all meshes together); later
/// wrong claims are counted but not drawn.
pub const MAX_MARKS: usize = 200_000;

/// What a group member contributes to its group's census.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// The group id.
    pub group: String,
    /// The renderer claims a hit.
    pub claimed: bool,
    /// The exact test hits.
    pub exact_hit: bool,
    /// The exact `t` of a hit.
    pub t: Option<Fraction>,
    /// For triangles: the ray `(R, D)` and the vertices (as f64, exact).
    pub triangle: Option<(RayCoords, TriangleCoords)>,
    /// What members of one group must share (the spec: they are the
    /// primitives one ray is tested against): a hash of the test, the
    /// precision, the ray or point and interval, and the conventions.
    pub key: u64,
}

/// The [`Member::key`] of a case.
fn group_key(case: &AnyCase) -> u64 {
    use std::hash::{Hash, Hasher};
    // Debug prints each float so that it reads back as the same value:
    // equal keys mean equal bits (up to a 64-bit hash collision).
    let probe = match case {
        AnyCase::F32(c) => format!("{:?} {:?}", c.query.probe(), c.conventions),
        AnyCase::F64(c) => format!("f64 {:?} {:?}", c.query.probe(), c.conventions),
    };
    let probe = unsigned_zeros(&probe);
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (case.test_name(), probe).hash(&mut h);
    h.finish()
}

/// `text` with each negative zero as Debug prints it (`-0.0`, not part of
/// a longer number) made `0.0`: a ray with a `-0` coordinate is the same
/// ray as with `0`, so a group's members may write either.
fn unsigned_zeros(text: &str) -> std::borrow::Cow<'_, str> {
    let b = text.as_bytes();
    let number_byte = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E');
    let mut out = String::new();
    let mut from = 0;
    for (i, _) in text.match_indices("-0.0") {
        let alone = !b.get(i + 4).copied().is_some_and(number_byte)
            && (i == 0 || !(number_byte(b[i - 1]) || b[i - 1].is_ascii_alphabetic()));
        if alone {
            out.push_str(&text[from..i]);
            out.push_str("0.0");
            from = i + 4;
        }
    }
    if from == 0 {
        return std::borrow::Cow::Borrowed(text);
    }
    out.push_str(&text[from..]);
    std::borrow::Cow::Owned(out)
}

/// The row `judge` prints for a line (keys in this order; absent ones
/// are not printed): a verdict row, or an error row (`line` and `error`;
/// no `line` for an error about a whole file).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Row {
    /// The line (or array position) from 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<usize>,
    /// The test.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub query: Option<&'static str>,
    /// The case's `group`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    /// The case's `class`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub class: Option<Value>,
    /// The case's `name`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<Value>,
    /// The verdict's name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verdict: Option<&'static str>,
    /// A closest hit's false miss: `crack` (the triangles hit at the
    /// closest point cover a neighbourhood of it seen along the ray: every
    /// nearby ray meets them) or `graze` (they do not: a silhouette, a
    /// reflex vertex touched, a gap).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hole: Option<&'static str>,
    /// A wrong prim: `farther` (the ray meets it beyond the closest hit),
    /// `neighbour` (it does not meet it, but shares a vertex with a closest
    /// triangle) or `missed` (neither).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prim_is: Option<&'static str>,
    /// The exact verdict, with `t_nearest` in the claim's precision.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact: Option<ExactRow>,
    /// Ulps (of the claim's precision) from the claimed `t` to `t_nearest`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_ulps: Option<u64>,
    /// The `t` error at the query's scale: `|Δt| · ‖D‖∞` in ulps of the
    /// query's largest coordinate (meaningful near `t = 0`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_scale_ulps: Option<u64>,
    /// Ulps from a claimed `t_exit` (a slab's exit) to the exact exit
    /// correctly rounded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_exit_ulps: Option<u64>,
    /// Ulps from a claimed `point` to the exact point correctly rounded:
    /// the largest of its three coordinates'.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point_ulps: Option<u64>,
    /// Ulps from a claimed `distance` to the exact `t·|D|` correctly
    /// rounded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance_ulps: Option<u64>,
    /// Relative error of the claimed `t`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_rel: Option<f64>,
    /// The claim's error within the tolerance: the smaller of `t_ulps` and
    /// `t_scale_ulps`, and `point_ulps`, `distance_ulps` where given, each
    /// at most `--t-ulps`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub within: Option<bool>,
    /// Whether a claimed `front_face` is the exact one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front_face_ok: Option<bool>,
    /// Why the line could not be judged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The source, when several are read (or for an error about a file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
}

/// One judged line.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// The row `judge` prints.
    pub row: Row,
    /// The test (empty for an error row).
    pub test: &'static str,
    /// The summary's class: the case's `class`, else the `CLASS` of a
    /// `TEST/CLASS/INDEX[/MEMBER]` name, else `-`.
    pub class: String,
    /// The verdict (`None` for an error row).
    pub verdict: Option<Verdict>,
    /// The claim's error in ulps, for a `correct` claim that gives a `t`,
    /// `point` or `distance`: what `within` is judged on (the largest of
    /// min(`t_ulps`, `t_scale_ulps`), `point_ulps` and `distance_ulps`).
    pub t_ulps: Option<u64>,
    /// A false miss's hole, where the test tells its kind (closest hit).
    pub hole: Option<HoleKind>,
    /// Where a wrong claim on a mesh named by path lies, for the report's
    /// picture.
    pub mark: Option<Mark>,
    /// Whether the line carries a `group`, and what it says of it.
    pub member: Option<Member>,
}

impl Judged {
    /// The error row of line `line` (0: an error about a file, no line).
    pub fn error(line: usize, message: String) -> Judged {
        Judged {
            row: Row {
                line: (line > 0).then_some(line),
                error: Some(message),
                ..Row::default()
            },
            test: "",
            class: String::new(),
            verdict: None,
            t_ulps: None,
            hole: None,
            mark: None,
            member: None,
        }
    }

    /// The row as a JSON value.
    pub fn value(&self) -> Value {
        serde_json::to_value(&self.row).expect("a row always serializes")
    }
}

/// Judges one claim line (see the module doc), read as from standard
/// input (mesh paths relative to the current folder).
pub fn judge_line(line: usize, text: &str, opts: &Options) -> Judged {
    judge_line_in(line, text, opts, &ReadContext::default())
}

/// [`judge_line`] of a line read from `context` (a case file's folder and
/// the conventions given on the command line).
pub fn judge_line_in(line: usize, text: &str, opts: &Options, context: &ReadContext) -> Judged {
    let raw = match parse_raw(text) {
        Ok(r) => r,
        Err(e) => return Judged::error(line, not_json(text).unwrap_or_else(|| e.to_string())),
    };
    // The claim is read from the parsed text itself, not kept as an extra.
    let case = match from_raw_in(&raw, &["claim"], context) {
        Ok(c) => c,
        Err(e) => return Judged::error(line, e.to_string()),
    };
    match read_claim(raw.get("claim"), claims_precision(&case, opts)) {
        Ok(claim) => judge_claim(line, &case, &claim, opts),
        Err(e) => Judged::error(line, e),
    }
}

/// The message for a line that is not a JSON object at all, quoting its
/// first bytes (a renderer's banner or log on standard output is the usual
/// cause); `None` for a line that starts as an object.
fn not_json(text: &str) -> Option<String> {
    const SHOWN: usize = 60;
    let t = text.trim_start();
    if t.starts_with('{') {
        return None;
    }
    let head: String = t.chars().take(SHOWN).collect();
    let more = if t.chars().nth(SHOWN).is_some() {
        "…"
    } else {
        ""
    };
    Some(format!(
        "not a JSON object: the line starts {head:?}{more} (a renderer's banner or log on \
         standard output? claims must be the only output)"
    ))
}

/// The precision a claim's numbers are read and judged in.
fn claims_precision(case: &AnyCase, opts: &Options) -> Precision {
    if opts.claims_f64 {
        Precision::F64
    } else {
        case.precision()
    }
}

/// The summary's class of a case: its `class`, else the `CLASS` of a
/// `TEST/CLASS/INDEX[/MEMBER]` name, else `-` (never the whole name: the
/// summary's cells stay as few as the classes however many names there
/// are).
fn class_of(extra: &serde_json::Map<String, Value>) -> String {
    if let Some(v) = extra.get("class") {
        return v.as_str().map_or_else(|| v.to_string(), str::to_string);
    }
    extra
        .get("name")
        .and_then(Value::as_str)
        .and_then(crate::harness::shard::name_parts)
        .map_or_else(|| "-".to_string(), |(_, class, _)| class.to_string())
}

fn ulps_in(precision: Precision, a: f64, exact: &Fraction) -> u64 {
    precision.ulps(a, precision.round(exact))
}

/// The `t` error at the scale of the query: the distance between the
/// claimed and the exact hit points, `|Δt| · ‖D‖∞`, in units in the last
/// place (of the case's precision) of the query's largest coordinate (its
/// vertices, box, origin). Where `t` is near 0, `t_ulps` (relative to `t`)
/// says nothing useful: a claim of `1.6e-16` against an exact `0` is
/// 624,730,845 ulps away in `t`, but a fraction of one ulp at the scene's
/// scale.
fn scale_ulps<F: Real>(
    q: &crate::QueryOf<F>,
    claimed: f64,
    exact: crate::query::ExactT<'_>,
    precision: Precision,
) -> Option<u64> {
    let crate::query::Probe::Ray(ray, _) = q.probe() else {
        return None;
    };
    let d = crate::arith::real::v3_f64::<F>(ray.dir());
    let dmax = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let ulp = precision.ulp_of(q.scale());
    let e = (claimed - exact.approx()).abs() * dmax / ulp;
    Some(if e.is_finite() {
        e.ceil() as u64
    } else {
        u64::MAX
    })
}

/// What a verdict needs of the case's query, in either precision.
struct Decided {
    exact: ExactVerdict,
    prim_is: Option<Result<crate::query::PrimIs, crate::verdict::ClaimError>>,
    hole: Option<HoleKind>,
    scale_ulps: Option<u64>,
    /// `point_ulps` and `distance_ulps`, where claimed and both hit.
    readings: Result<(Option<u64>, Option<u64>), String>,
    /// The ray, in f64 (exact): for the picture's marks.
    ray: Option<([f64; 3], [f64; 3])>,
}

fn decide<F: Real>(
    q: &crate::QueryOf<F>,
    c: &crate::query::Conventions,
    claim: &Claim,
    (precision, test): (Precision, &'static str),
) -> Decided {
    let exact = q.exact_with(c);
    let prim_is = claim.prim.map(|p| q.claimed_prim(p, c, &exact));
    let hole = (!claim.hit && exact.hit).then(|| q.hole(&exact)).flatten();
    let both = claim.hit && exact.hit;
    let scale_ulps = match (claim.t, exact.exact_t(), both) {
        (Some(ct), Some(et), true) => scale_ulps(q, ct, et, precision),
        _ => None,
    };
    let ray = match q.probe() {
        crate::query::Probe::Ray(r, _) => Some((
            crate::arith::real::v3_f64::<F>(r.origin()),
            crate::arith::real::v3_f64::<F>(r.dir()),
        )),
        _ => None,
    };
    let readings = if both && (claim.point.is_some() || claim.distance.is_some()) {
        readings(claim, &exact, ray, precision, test)
    } else {
        Ok((None, None))
    };
    Decided {
        exact,
        prim_is,
        hole,
        scale_ulps,
        readings,
        ray,
    }
}

/// A claimed `point` and `distance` against the exact hit point `R + tD`
/// and distance `t·|D|`, each correctly rounded to `precision`: their
/// ulps (the point's largest coordinate's).
fn readings(
    claim: &Claim,
    exact: &ExactVerdict,
    ray: Option<([f64; 3], [f64; 3])>,
    precision: Precision,
    test: &str,
) -> Result<(Option<u64>, Option<u64>), String> {
    let field = if claim.point.is_some() {
        "point"
    } else {
        "distance"
    };
    let Some((o, d)) = ray else {
        return Err(format!(
            "`claim.{field}` is for ray tests: a {test} case has no ray"
        ));
    };
    let Some(t) = exact.t.as_ref() else {
        return Err(format!(
            "`claim.{field}`: the exact t of a {test} case is irrational, and a {field} is \
             judged only where t is a fraction; claim `t`"
        ));
    };
    let frac = Fraction::from_float;
    let point = claim.point.map(|p| {
        (0..3)
            .map(|k| {
                let exact_k = frac(o[k]).plus_times(t, &frac(d[k]));
                precision.ulps(p[k], precision.round(&exact_k))
            })
            .max()
            .unwrap_or(0)
    });
    let distance = claim.distance.map(|dist| {
        let dd = (0..3).fold(Fraction::from_int(0), |acc, k| {
            acc.plus_times(&frac(d[k]), &frac(d[k]))
        });
        let nearest = match precision {
            Precision::F32 => f64::from(t.round_times_sqrt::<f32>(&dd)),
            Precision::F64 => t.round_times_sqrt::<f64>(&dd),
        };
        precision.ulps(dist, nearest)
    });
    Ok((point, distance))
}

fn judge_claim(line: usize, case: &AnyCase, claim: &Claim, opts: &Options) -> Judged {
    let precision = claims_precision(case, opts);
    let conventions = case.conventions();
    let decided = match case {
        AnyCase::F32(c) => decide(&c.query, &conventions, claim, (precision, case.test_name())),
        AnyCase::F64(c) => decide(&c.query, &conventions, claim, (precision, case.test_name())),
    };
    let Decided {
        exact,
        prim_is,
        hole,
        scale_ulps,
        readings,
        ray,
    } = decided;
    let prim_is = match prim_is.transpose() {
        Ok(p) => p,
        Err(e) => return Judged::error(line, e.to_string()),
    };
    let (point_ulps, distance_ulps) = match readings {
        Ok(r) => r,
        Err(e) => return Judged::error(line, e),
    };
    if claim.t_exit.is_some() && !case.has_exit() {
        return Judged::error(
            line,
            format!(
                "`claim.t_exit` is the exit of a box: a {} case has none",
                case.test_name()
            ),
        );
    }
    let verdict = if claim.hit && !exact.hit {
        Verdict::FalseHit
    } else if !claim.hit && exact.hit {
        Verdict::FalseMiss
    } else if claim.hit && prim_is.is_some_and(|p| p != crate::query::PrimIs::Among) {
        Verdict::WrongPrim
    } else if claim
        .location
        .as_ref()
        .is_some_and(|l| Some(l.as_str()) != exact.location.map(Location::name))
    {
        Verdict::WrongLocation
    } else if claim.winding.is_some() && claim.winding != exact.winding {
        Verdict::WrongWinding
    } else if claim.crossings.is_some() && claim.crossings != exact.crossings {
        Verdict::WrongCrossings
    } else {
        Verdict::Correct
    };
    let extra = case.extra();
    let group = extra.get("group").and_then(|g| match g {
        Value::String(s) => Some(s.clone()),
        Value::Number(n) => Some(n.to_string()),
        _ => None,
    });
    let mut exact_row = ExactRow::new(&exact, case.planar(), Precision::F64);
    if precision == Precision::F32 {
        exact_row.t_nearest = exact_row.t_nearest.map(|_| {
            exact
                .exact_t()
                .map_or(Value::Null, |t| crate::case::num(t.round::<f32>()))
        });
    }
    let mut row = Row {
        line: Some(line),
        query: Some(case.test_name()),
        group: group.clone(),
        class: extra.get("class").cloned(),
        name: extra.get("name").cloned(),
        verdict: Some(verdict.name()),
        exact: Some(exact_row),
        hole: (verdict == Verdict::FalseMiss)
            .then_some(hole)
            .flatten()
            .map(HoleKind::name),
        prim_is: (verdict == Verdict::WrongPrim)
            .then_some(prim_is)
            .flatten()
            .map(crate::query::PrimIs::name),
        ..Row::default()
    };
    // The claim's error: the largest of its readings' (a `t` counts by
    // the smaller of its two measures: small relative to t, or small at
    // the query's scale, near t = 0 only the latter means anything).
    let mut t_err: Option<u64> = None;
    if let (Some(ct), Some(et), true, true) = (claim.t, exact.exact_t(), claim.hit, exact.hit) {
        let u = precision.ulps(ct, et.round_in(precision));
        let e = et.approx();
        let rel = if e == 0.0 {
            ct.abs()
        } else {
            ((ct - e) / e).abs()
        };
        row.t_ulps = Some(u);
        row.t_scale_ulps = scale_ulps;
        row.t_rel = Some(rel);
        t_err = Some(scale_ulps.map_or(u, |s| s.min(u)));
    }
    row.point_ulps = point_ulps;
    row.distance_ulps = distance_ulps;
    for r in [point_ulps, distance_ulps].into_iter().flatten() {
        t_err = Some(t_err.map_or(r, |e| e.max(r)));
    }
    row.within = t_err.map(|e| e <= opts.t_ulps);
    if let (Some(ct), Some(et), true, true) = (claim.t_exit, &exact.t_exit, claim.hit, exact.hit) {
        row.t_exit_ulps = Some(ulps_in(precision, ct, et));
    }
    if let Some(f) = claim.front_face {
        row.front_face_ok = Some(Some(f) == exact.front_face);
    }
    let class = class_of(extra);
    let mark = match (case, verdict) {
        (_, Verdict::Correct) => None,
        (AnyCase::F32(c), _) => c.query.scene().and_then(|scene| {
            let (o, d) = ray?;
            // A false hit is drawn where the renderer put it.
            let point = match (verdict, claim.point) {
                (Verdict::FalseHit, Some(p)) => p,
                _ => {
                    let t = match (verdict, claim.t, claim.distance) {
                        (Verdict::FalseHit, Some(t), _) => t,
                        (Verdict::FalseHit, None, Some(dist)) => {
                            dist / d.iter().map(|x| x * x).sum::<f64>().sqrt()
                        }
                        (Verdict::FalseHit, None, None) => return None,
                        _ => exact.t.as_ref()?.approx(),
                    };
                    [0, 1, 2].map(|k| o[k] + t * d[k])
                }
            };
            Some(Mark {
                scene,
                point,
                verdict,
                hole,
                prim_is,
            })
        }),
        _ => None,
    };
    let member = group.map(|g| Member {
        group: g,
        claimed: claim.hit,
        exact_hit: exact.hit,
        t: exact.t.clone(),
        triangle: triangle_of(case),
        key: group_key(case),
    });
    Judged {
        row,
        test: case.test_name(),
        class,
        verdict: Some(verdict),
        // Every t-error figure of the summary is over correct claims.
        t_ulps: t_err.filter(|_| verdict == Verdict::Correct),
        hole: (verdict == Verdict::FalseMiss).then_some(hole).flatten(),
        mark,
        member,
    }
}

fn triangle_of(case: &AnyCase) -> Option<(RayCoords, TriangleCoords)> {
    match case {
        AnyCase::F32(c) => c.query.triangle_coords(),
        AnyCase::F64(c) => c.query.triangle_coords(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const TRI: &str = r#""query": "barycentric", "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]"#;

    fn judged(ray: &str, claim: &str, more: &str) -> Judged {
        judge_line(
            1,
            &format!(r#"{{{TRI}, "ray": {ray}{more}, "claim": {claim}}}"#),
            &Options {
                t_ulps: 1,
                ..Options::default()
            },
        )
    }

    const IN: &str = r#"{"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}"#;
    const OUT: &str = r#"{"origin": [2, 2, -1], "dir": [0, 0, 1]}"#;
    const EDGE: &str = r#"{"origin": [0.5, 0, -1], "dir": [0, 0, 1]}"#;

    #[test]
    fn every_verdict_kind_is_given() {
        let v = |j: Judged| j.value()["verdict"].as_str().unwrap().to_string();
        assert_eq!(v(judged(IN, r#"{"hit": true}"#, "")), "correct");
        assert_eq!(v(judged(OUT, r#"{"hit": true}"#, "")), "false_hit");
        assert_eq!(v(judged(IN, r#"{"hit": false}"#, "")), "false_miss");
        assert_eq!(v(judged(OUT, r#"{"hit": false}"#, "")), "correct");
        assert_eq!(
            v(judged(EDGE, r#"{"hit": true, "location": "interior"}"#, "")),
            "wrong_location"
        );
        assert_eq!(
            v(judged(EDGE, r#"{"hit": true, "location": "edge"}"#, "")),
            "correct"
        );
        let winding = |w: i64| {
            judge_line(
                1,
                &format!(
                    r#"{{"query": "winding", "point": [0.5, 0.5], "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]], "claim": {{"hit": true, "winding": {w}}}}}"#
                ),
                &Options::default(),
            )
        };
        assert_eq!(v(winding(1)), "correct");
        assert_eq!(v(winding(-1)), "wrong_winding");
        let crossings = judge_line(
            1,
            r#"{"query": "crossing", "point": [0.5, 0.5], "polygon": [[0, 0], [1, 0], [1, 1], [0, 1]], "claim": {"hit": true, "crossings": 3}}"#,
            &Options::default(),
        );
        assert_eq!(v(crossings), "wrong_crossings");
    }

    #[test]
    fn every_location_a_verdict_can_have_is_a_claimable_name() {
        // A sphere's `tangent` and `secant` are locations like the others:
        // a claim naming one is judged, not an error row.
        let sphere = |loc: &str| {
            judge_line(
                1,
                &format!(
                    r#"{{"query": "sphere", "ray": {{"origin": [1, 0, -3], "dir": [0, 0, 1]}}, "sphere": {{"center": [0, 0, 0], "radius": 1}}, "claim": {{"hit": true, "t": 3, "location": "{loc}"}}}}"#
                ),
                &Options::default(),
            )
            .value()["verdict"]
                .as_str()
                .map(str::to_string)
        };
        assert_eq!(sphere("tangent").as_deref(), Some("correct"));
        assert_eq!(sphere("secant").as_deref(), Some("wrong_location"));
        let names: std::collections::BTreeSet<&str> =
            Location::ALL.iter().map(|l| l.name()).collect();
        assert_eq!(names.len(), Location::ALL.len(), "{names:?}");
    }

    #[test]
    fn t_is_measured_in_ulps_of_the_claims_precision_against_a_tolerance() {
        let one_up = judged(IN, r#"{"hit": true, "t": 1.0000001}"#, "");
        assert_eq!(
            (
                one_up.value()["t_ulps"].clone(),
                one_up.value()["within"].clone()
            ),
            (json!(1), json!(true))
        );
        let two_up = judged(IN, r#"{"hit": true, "t": "0x1.000004p0"}"#, "");
        assert_eq!(
            (
                two_up.value()["t_ulps"].clone(),
                two_up.value()["within"].clone()
            ),
            (json!(2), json!(false))
        );
        // f64: the claimed t is read as an f64, and ulps are f64 ulps.
        let f64_line = format!(
            r#"{{{TRI}, "arith": "f64", "ray": {{"origin": [0.1, 0.1, -0.3], "dir": [0, 0, 1]}}, "claim": {{"hit": true, "t": 0.30000000000000004}}}}"#
        );
        let j = judge_line(1, &f64_line, &Options::default());
        assert_eq!(j.value()["t_ulps"], json!(1), "{:?}", j.row);
        assert_eq!(j.value()["exact"]["t_nearest"], json!(0.3));
    }

    #[test]
    fn an_unknown_claim_field_or_a_missing_hit_is_an_error_row() {
        let j = judged(IN, r#"{"hit": true, "tt": 1}"#, "");
        assert!(
            j.value()["error"].as_str().unwrap().contains("claim.tt"),
            "{:?}",
            j.row.error
        );
        assert!(j.verdict.is_none());
        let j = judged(IN, r#"{"t": 1}"#, "");
        assert!(
            j.value()["error"].as_str().unwrap().contains("claim.hit"),
            "{:?}",
            j.row.error
        );
        let j = judge_line(7, "{not json", &Options::default());
        assert_eq!(j.value()["line"], json!(7));
    }

    /// The unit square split along x + y = 1 into triangles 0 and 1 (in
    /// z = 0, n = +z), a triangle 2 behind it (z = 1), and a triangle 3 far
    /// off to the side.
    const SQUARE: &str = r#""mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [2, 0, 1], [0, 2, 1], [5, 5, 5], [6, 5, 5], [5, 6, 5]], "triangles": [[0, 1, 2], [1, 3, 2], [4, 5, 6], [7, 8, 9]]}"#;

    fn closest(ray: &str, claim: &str, more: &str) -> Judged {
        judge_line(
            1,
            &format!(
                r#"{{"query": "closest_hit", {SQUARE}, "ray": {ray}{more}, "claim": {claim}}}"#
            ),
            &Options::default(),
        )
    }

    fn verdict_from_counts(j: &Judged) -> (String, Value, Value) {
        let v = j.value();
        (
            v["verdict"].as_str().unwrap_or("error").to_string(),
            v.get("prim_is").cloned().unwrap_or(Value::Null),
            v.get("hole").cloned().unwrap_or(Value::Null),
        )
    }

    /// Straight through the shared edge's midpoint, from below.
    const THROUGH_EDGE: &str = r#"{"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}"#;

    #[test]
    fn a_ray_through_a_shared_edge_claimed_on_either_triangle_is_correct() {
        for prim in [0, 1] {
            let j = closest(
                THROUGH_EDGE,
                &format!(r#"{{"hit": true, "prim": {prim}, "t": 1}}"#),
                "",
            );
            assert_eq!(
                verdict_from_counts(&j).0,
                "correct",
                "prim {prim}: {:?}",
                j.row
            );
            assert_eq!(j.value()["exact"]["prims"], json!([0, 1]));
            assert_eq!(j.value()["exact"]["location"], json!("edge"));
            assert_eq!(j.value()["t_ulps"], json!(0));
        }
    }

    /// The ray of [`THROUGH_EDGE`] with a direction of length 3 at an
    /// interior point of triangle 0: t = 1/3, distance 1, point (¼, ¼, 0).
    const INTO_TRIANGLE_0: &str = r#"{"origin": [0.25, 0.25, -1], "dir": [0, 0, 3]}"#;

    #[test]
    fn a_triangle_named_by_its_vertices_in_any_order_is_judged_as_by_its_index() {
        for (claim, verdict, prim_is) in [
            (r#"{"hit": true, "prim": 0}"#, "correct", Value::Null),
            (
                r#"{"hit": true, "vertices": [0, 1, 2]}"#,
                "correct",
                Value::Null,
            ),
            (
                r#"{"hit": true, "vertices": [2, 0, 1]}"#,
                "correct",
                Value::Null,
            ),
            (
                r#"{"hit": true, "prim": 2}"#,
                "wrong_prim",
                json!("farther"),
            ),
            (
                r#"{"hit": true, "vertices": [6, 4, 5]}"#,
                "wrong_prim",
                json!("farther"),
            ),
            (
                r#"{"hit": true, "vertices": [1, 3, 2]}"#,
                "wrong_prim",
                json!("neighbour"),
            ),
            (
                r#"{"hit": true, "vertices": [9, 8, 7]}"#,
                "wrong_prim",
                json!("missed"),
            ),
        ] {
            let j = closest(INTO_TRIANGLE_0, claim, "");
            let (v, p, _) = verdict_from_counts(&j);
            assert_eq!((v.as_str(), p), (verdict, prim_is), "{claim}: {:?}", j.row);
        }
        for (claim, says) in [
            (
                r#"{"hit": true, "vertices": [0, 1, 3]}"#,
                "no triangle of the mesh has these three vertices",
            ),
            (
                r#"{"hit": true, "vertices": [0, 1, 10]}"#,
                "names vertex 10: the mesh has 10",
            ),
            (
                r#"{"hit": true, "vertices": [0, 1]}"#,
                "three vertex indices",
            ),
            (
                r#"{"hit": true, "prim": 0, "vertices": [0, 1, 2]}"#,
                "give one",
            ),
        ] {
            let j = closest(INTO_TRIANGLE_0, claim, "");
            let e = j.row.error.clone().unwrap_or_default();
            assert!(e.contains(says), "{claim}: {e:?}");
        }
    }

    #[test]
    fn a_neighbour_across_the_shared_edge_is_told_from_a_triangle_elsewhere() {
        // Through the interior of triangle 1: triangle 0 shares its edge
        // (a neighbour), triangle 3 shares nothing (missed).
        let ray = r#"{"origin": [0.75, 0.75, -1], "dir": [0, 0, 1]}"#;
        let neighbour = closest(ray, r#"{"hit": true, "prim": 0, "t": 1}"#, "");
        assert_eq!(
            verdict_from_counts(&neighbour),
            ("wrong_prim".into(), json!("neighbour"), Value::Null)
        );
        let elsewhere = closest(ray, r#"{"hit": true, "prim": 3, "t": 1}"#, "");
        assert_eq!(
            verdict_from_counts(&elsewhere),
            ("wrong_prim".into(), json!("missed"), Value::Null)
        );
    }

    #[test]
    fn a_point_and_a_distance_are_judged_against_the_exact_ones_correctly_rounded() {
        // t = 1/3, |D| = 3: the distance is exactly 1, the point (¼, ¼, 0).
        let exact = closest(
            INTO_TRIANGLE_0,
            r#"{"hit": true, "prim": 0, "distance": 1, "point": [0.25, 0.25, 0]}"#,
            "",
        );
        let v = exact.value();
        assert_eq!(v["verdict"], "correct", "{v}");
        assert_eq!(
            (v["point_ulps"].clone(), v["distance_ulps"].clone()),
            (json!(0), json!(0))
        );
        assert_eq!(v["within"], true);
        assert!(v.get("t_ulps").is_none(), "no t was claimed: {v}");
        // One f32 ulp off in the distance, two in the point's x.
        let off = closest(
            INTO_TRIANGLE_0,
            r#"{"hit": true, "vertices": [1, 2, 0], "distance": 1.0000001, "point": [0.25000006, 0.25, 0]}"#,
            "",
        );
        let v = off.value();
        assert_eq!(
            (v["point_ulps"].clone(), v["distance_ulps"].clone()),
            (json!(2), json!(1))
        );
        assert_eq!(v["within"], false);
        assert_eq!(
            off.t_ulps,
            Some(2),
            "the claim's error is its largest reading's"
        );
        // An irrational distance: |D| = √2 along (1, 0, 1) into z = 0 from
        // (0.25, 0.25, -1): t = 1, distance √2 rounded once.
        let diagonal = r#"{"origin": [0.25, 0.25, -1], "dir": [0.25, 0, 1]}"#;
        let d = 1.0625f32.sqrt();
        let j = closest(
            diagonal,
            &format!(r#"{{"hit": true, "distance": {d}}}"#),
            "",
        );
        assert_eq!(j.value()["distance_ulps"], json!(0), "{:?}", j.row);
        let up = f32::from_bits(d.to_bits() + 1);
        let j = closest(
            diagonal,
            &format!(r#"{{"hit": true, "distance": {up}}}"#),
            "",
        );
        assert_eq!(j.value()["distance_ulps"], json!(1), "{:?}", j.row);
    }

    #[test]
    fn claims_arith_f64_judges_an_f64_answer_to_an_f32_case_in_f64_ulps() {
        let line = format!(
            r#"{{"query": "closest_hit", {SQUARE}, "ray": {INTO_TRIANGLE_0}, "claim": {{"hit": true, "prim": 0, "t": 0.3333333333333333}}}}"#
        );
        let f32_judged = judge_line(1, &line, &Options::default());
        let f64_judged = judge_line(
            1,
            &line,
            &Options {
                claims_f64: true,
                ..Options::default()
            },
        );
        // In f32 the claim reads as 0.33333334 (the f32 nearest 1/3); in
        // f64 it is the f64 nearest 1/3 itself.
        assert_eq!(f32_judged.value()["exact"]["t_nearest"], json!(0.33333334));
        assert_eq!(
            f64_judged.value()["exact"]["t_nearest"],
            json!(0.3333333333333333)
        );
        assert_eq!(f64_judged.value()["t_ulps"], json!(0));
        let off = line.replace("0.3333333333333333", "0.33333333333333337");
        let j = judge_line(
            1,
            &off,
            &Options {
                claims_f64: true,
                ..Options::default()
            },
        );
        assert_eq!(j.value()["t_ulps"], json!(1), "one f64 ulp: {:?}", j.row);
    }

    #[test]
    fn a_tmin_floor_ignores_hits_closer_than_it_and_stops_at_tmax() {
        use crate::case::{ConventionDefaults, ReadContext, TminFloor};
        let at = |floor: &str, claim: &str, more: &str| {
            let context = ReadContext {
                defaults: ConventionDefaults {
                    tmin_floor: Some(TminFloor::parse("--tmin", floor).unwrap()),
                    ..ConventionDefaults::default()
                },
                ..ReadContext::default()
            };
            let line = format!(
                r#"{{"query": "closest_hit", {SQUARE}, "ray": {THROUGH_EDGE}{more}, "claim": {claim}}}"#
            );
            judge_line_in(1, &line, &Options::default(), &context)
        };
        // The square at t = 1, triangle 2 at t = 2.
        let j = at("1.5", r#"{"hit": true, "prim": 2, "t": 2}"#, "");
        assert_eq!(j.value()["verdict"], "correct", "{:?}", j.row);
        let j = at("0.5", r#"{"hit": true, "prim": 2, "t": 2}"#, "");
        assert_eq!(j.value()["verdict"], "wrong_prim");
        // A case's own larger tmin wins over the floor.
        let j = at(
            "0.5",
            r#"{"hit": true, "prim": 2, "t": 2}"#,
            r#", "tmin": 1.5"#,
        );
        assert_eq!(j.value()["verdict"], "correct");
        let j = at("3", r#"{"hit": false}"#, r#", "tmax": 2.5"#);
        let e = j.row.error.clone().unwrap_or_default();
        assert!(e.contains("--tmin 3 is above the case's tmax"), "{e}");
    }

    #[test]
    fn a_line_that_is_not_json_is_quoted_in_its_error_row() {
        let j = judge_line(3, "Warp 1.4.0 initialized:", &Options::default());
        let e = j.row.error.unwrap();
        assert!(
            e.contains(r#"the line starts "Warp 1.4.0 initialized:""#),
            "{e}"
        );
        let long = "x".repeat(200);
        let e = judge_line(3, &long, &Options::default()).row.error.unwrap();
        assert!(e.contains(&format!("{:?}…", "x".repeat(60))), "{e}");
    }

    #[test]
    fn the_summary_class_is_the_class_else_the_names_class_else_a_dash() {
        let with =
            |more: &str| closest(THROUGH_EDGE, r#"{"hit": true, "prim": 0, "t": 1}"#, more).class;
        assert_eq!(with(r#", "class": "c", "name": "bunny/mesh_edge/3""#), "c");
        assert_eq!(with(r#", "name": "bunny/mesh_edge/3""#), "mesh_edge");
        assert_eq!(with(r#", "name": "bunny/mesh_edge/3/1""#), "mesh_edge");
        assert_eq!(with(r#", "name": "my own case 17""#), "-");
        assert_eq!(with(r#", "name": "a/b/c""#), "-");
        assert_eq!(with(""), "-");
    }

    #[test]
    fn the_t_error_figures_are_over_correct_claims_only() {
        // A wrong prim's t is printed on its row but not summarised.
        let wrong = closest(THROUGH_EDGE, r#"{"hit": true, "prim": 2, "t": 3}"#, "");
        assert_eq!(wrong.value()["verdict"], "wrong_prim");
        assert!(wrong.value()["t_ulps"].as_u64().unwrap() > 0);
        assert_eq!(wrong.t_ulps, None);
        let right = closest(THROUGH_EDGE, r#"{"hit": true, "prim": 0, "t": 1}"#, "");
        assert_eq!(right.t_ulps, Some(0));
        let mut summary = Summary::new(0);
        summary.add(&wrong).unwrap();
        summary.add(&right).unwrap();
        let r = summary.report();
        let c = &r.cells["closest_hit/-"];
        assert_eq!((c.t_ulps_hist.iter().sum::<u64>(), c.t_ulps_max), (1, 0));
    }

    #[test]
    fn a_claim_of_a_farther_or_a_missed_triangle_is_a_wrong_prim() {
        let farther = closest(THROUGH_EDGE, r#"{"hit": true, "prim": 2, "t": 2}"#, "");
        assert_eq!(
            verdict_from_counts(&farther),
            ("wrong_prim".into(), json!("farther"), Value::Null)
        );
        let missed = closest(THROUGH_EDGE, r#"{"hit": true, "prim": 3}"#, "");
        assert_eq!(
            verdict_from_counts(&missed),
            ("wrong_prim".into(), json!("missed"), Value::Null)
        );
        let out_of_range = closest(THROUGH_EDGE, r#"{"hit": true, "prim": 4}"#, "");
        assert!(
            out_of_range.value()["error"]
                .as_str()
                .unwrap()
                .contains("not a triangle of the mesh"),
            "{:?}",
            out_of_range.row
        );
    }

    #[test]
    fn a_missed_closest_hit_is_a_crack_inside_the_surface_and_a_graze_at_its_rim() {
        let crack = closest(THROUGH_EDGE, r#"{"hit": false}"#, "");
        assert_eq!(
            verdict_from_counts(&crack),
            ("false_miss".into(), Value::Null, json!("crack"))
        );
        // Along the square's outer edge x = 0 (and past triangle 2's rim
        // there too): every triangle touched lies on one side of the ray.
        let rim = closest(
            r#"{"origin": [0, 0.25, -1], "dir": [0, 0, 1]}"#,
            r#"{"hit": false}"#,
            "",
        );
        assert_eq!(
            verdict_from_counts(&rim),
            ("false_miss".into(), Value::Null, json!("graze"))
        );
        let miss = closest(
            r#"{"origin": [3, 3, -1], "dir": [0, 0, 1]}"#,
            r#"{"hit": true, "prim": 0}"#,
            "",
        );
        assert_eq!(verdict_from_counts(&miss).0, "false_hit");
        let right_miss = closest(
            r#"{"origin": [3, 3, -1], "dir": [0, 0, 1]}"#,
            r#"{"hit": false}"#,
            "",
        );
        assert_eq!(verdict_from_counts(&right_miss).0, "correct");
    }

    #[test]
    fn culling_and_an_open_tmin_move_the_closest_hit_as_renderers_do() {
        // From above (D = −z) every face is seen from its front side
        // (n = +z, D · n < 0).
        let down = r#"{"origin": [0.25, 0.25, 3], "dir": [0, 0, -1]}"#;
        let j = closest(down, r#"{"hit": true, "prim": 2}"#, r#", "cull": "back""#);
        // Triangle 2 (z = 1) is hit first, on its front face.
        assert_eq!(verdict_from_counts(&j).0, "correct", "{:?}", j.row);
        // From below every face is seen from the back: culled, nothing is hit.
        let up = closest(
            THROUGH_EDGE,
            r#"{"hit": true, "prim": 0}"#,
            r#", "cull": "back""#,
        );
        assert_eq!(verdict_from_counts(&up).0, "false_hit");
        // Origin on the square: closed, the hit is at t = 0; open, the next
        // triangle up (t = 1) is the closest.
        let on = r#"{"origin": [0.25, 0.25, 0], "dir": [0, 0, 1]}"#;
        let closed = closest(on, r#"{"hit": true, "prim": 0, "t": 0}"#, "");
        assert_eq!(verdict_from_counts(&closed).0, "correct");
        assert_eq!(closed.value()["exact"]["t"], json!("0/1"));
        let open = closest(
            on,
            r#"{"hit": true, "prim": 0, "t": 0}"#,
            r#", "tmin_open": true"#,
        );
        assert_eq!(
            verdict_from_counts(&open),
            ("wrong_prim".into(), json!("missed"), Value::Null)
        );
        let open_right = closest(
            on,
            r#"{"hit": true, "prim": 2, "t": 1}"#,
            r#", "tmin_open": true"#,
        );
        assert_eq!(verdict_from_counts(&open_right).0, "correct");
    }

    #[test]
    fn a_t_near_zero_is_measured_at_the_scenes_scale() {
        // The exact t is 0; a claim of 1e-10 is billions of ulps of t away,
        // but a fraction of an ulp of the scene's coordinates (scale 6).
        let on = r#"{"origin": [0.25, 0.25, 0], "dir": [0, 0, 1]}"#;
        let j = closest(on, r#"{"hit": true, "prim": 0, "t": 1e-10}"#, "");
        let v = j.value();
        assert!(v["t_ulps"].as_u64().unwrap() > 1_000_000, "{v}");
        assert_eq!(v["t_scale_ulps"], json!(1), "{v}");
        assert_eq!(j.t_ulps, Some(1));
    }

    #[test]
    fn a_slab_claim_may_give_the_exit() {
        let line = r#"{"query": "slab", "ray": {"origin": [0.5, 0.5, 0.5], "dir": [1, 0, 0]}, "box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "claim": {"hit": true, "t": 0, "t_exit": 0.5}}"#;
        let j = judge_line(1, line, &Options::default());
        assert_eq!(j.value()["verdict"], json!("correct"), "{:?}", j.row);
        assert_eq!(j.value()["t_exit_ulps"], json!(0));
        let bad = judge_line(
            1,
            &line.replace(r#""t_exit": 0.5"#, r#""t_exit": 0.75"#),
            &Options::default(),
        );
        assert!(bad.value()["t_exit_ulps"].as_u64().unwrap() > 0);
        let not_a_box = judged(IN, r#"{"hit": true, "t_exit": 1}"#, "");
        assert!(
            not_a_box.value()["error"]
                .as_str()
                .unwrap()
                .contains("t_exit")
        );
    }

    #[test]
    fn an_unknown_location_name_is_an_error_row() {
        let j = judged(EDGE, r#"{"hit": true, "location": "interiour"}"#, "");
        assert!(j.verdict.is_none(), "{:?}", j.row);
        assert!(
            j.value()["error"]
                .as_str()
                .unwrap()
                .contains("claim.location")
        );
    }

    #[test]
    fn a_negative_zero_is_unsigned_in_the_group_key_and_nothing_else() {
        assert_eq!(
            unsigned_zeros("[-0.0, 0.0, -0.05, 1e-0.0, -0.0]"),
            "[0.0, 0.0, -0.05, 1e-0.0, 0.0]"
        );
        assert!(matches!(
            unsigned_zeros("[1.0, -2.0]"),
            std::borrow::Cow::Borrowed(_)
        ));
    }

    #[test]
    fn a_group_member_with_another_ray_is_an_error_row_and_not_counted() {
        let member = |g: &str, origin: &str, tri: &str| {
            judge_line(
                1,
                &format!(
                    r#"{{"query": "barycentric", "group": "{g}", "ray": {{"origin": {origin}, "dir": [0, 0, 1]}}, "triangle": {tri}, "claim": {{"hit": false}}}}"#
                ),
                &Options::default(),
            )
        };
        let (a, b) = (
            "[[0, 0, 0], [0.5, 0, 0], [0.5, 1, 0]]",
            "[[0.5, 0, 0], [1, 0, 0], [0.5, 1, 0]]",
        );
        let mut s = Summary::new(0);
        s.add(&member("g", "[0.5, 0.5, -1]", a)).unwrap();
        s.add(&member("g", "[0.5, 0.5, -1]", b)).unwrap();
        // One ulp off in the origin: another ray, so not the group's.
        let why = s.add(&member("g", "[0.50000006, 0.5, -1]", b)).unwrap_err();
        assert!(
            why.contains("`group` \"g\"") && why.contains("share the ray"),
            "{why}"
        );
        // Another test on the same ray is not the group's either.
        let slab = judge_line(
            1,
            r#"{"query": "slab", "group": "g", "ray": {"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}, "box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "claim": {"hit": true}}"#,
            &Options::default(),
        );
        assert!(s.add(&slab).is_err());
        let r = s.report();
        assert_eq!((r.claims, r.errors), (2, 2));
        assert_eq!(r.group_totals.groups, 1);
        assert_eq!(r.groups["g"].members, 2);
        assert_eq!(r.group_totals.cracks, 1);
    }

    #[test]
    fn groups_tell_cracks_from_silhouette_grazes() {
        let mut s = Summary::new(0);
        // A crack: two triangles on both sides of the shared edge x = 0.5
        // (in the plane z = 0), the ray straight through it, both missed.
        let crack = [
            r#"[[0, 0, 0], [0.5, 0, 0], [0.5, 1, 0]]"#,
            r#"[[0.5, 0, 0], [1, 0, 0], [0.5, 1, 0]]"#,
        ];
        // A graze: the same edge, but the second triangle folded up to lie
        // on the first one's side (seen along the ray, both left of it).
        let graze = [
            r#"[[0, 0, 0], [0.5, 0, 0], [0.5, 1, 0]]"#,
            r#"[[0.5, 0, 0], [0.5, 1, 0], [0.25, 0.5, 1]]"#,
        ];
        for (g, tris) in [("crack", crack), ("graze", graze)] {
            for t in tris {
                let line = format!(
                    r#"{{"query": "barycentric", "group": "{g}", "ray": {{"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}}, "triangle": {t}, "claim": {{"hit": false}}}}"#
                );
                s.add(&judge_line(1, &line, &Options::default())).unwrap();
            }
        }
        // A group's members need not be consecutive: a second crack
        // member elsewhere, claimed, turns that group into a single hit.
        let line = format!(
            r#"{{"query": "barycentric", "group": "late", "ray": {{"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}}, "triangle": {}, "claim": {{"hit": false}}}}"#,
            crack[0]
        );
        s.add(&judge_line(1, &line, &Options::default())).unwrap();
        s.add(&judge_line(
            2,
            &line
                .replace("\"hit\": false", "\"hit\": true")
                .replace(crack[0], crack[1]),
            &Options::default(),
        ))
        .unwrap();
        let r = s.report();
        assert!(!r.groups.contains_key("late"), "{:?}", r.groups.get("late"));
        assert_eq!(r.group_totals.single, 1);
        assert_eq!(r.groups["crack"].hole, Some(HoleKind::Crack));
        assert_eq!(r.groups["graze"].hole, Some(HoleKind::Graze));
        assert_eq!((r.group_totals.cracks, r.group_totals.grazes), (1, 1));
        assert!(
            r.markdown().contains("| 3 | 1 | 1 | 0 | 1 |"),
            "{}",
            r.markdown()
        );
        assert!(s.failed(), "false misses make the run fail");
    }

    /// The command line writes `report.json` one hole at a time; it must
    /// be the pretty JSON of the whole report, byte for byte, with and
    /// without holes, and `report_with` must keep the totals whole.
    #[test]
    fn the_streamed_report_json_is_the_whole_report_byte_for_byte() {
        let mut s = Summary::new(0);
        let mut lines = Vec::new();
        for k in 0..40 {
            // Holes of triangles (an interior hit: a crack), holes of
            // boxes (not classed), single hits, and ids that sort
            // otherwise than they arrive.
            let (tri, slab) = (
                r#"[[0, 0, 0], [1, 0, 0], [0, 1, 0]]"#,
                r#""box": {"min": [0, 0, 0], "max": [1, 1, 1]}"#,
            );
            let hit = k % 3 == 0;
            lines.push(format!(
                r#"{{"query": "barycentric", "group": "t\"{}", "ray": {{"origin": [0.25, 0.25, -1], "dir": [0, 0, 1]}}, "triangle": {tri}, "claim": {{"hit": {hit}}}}}"#,
                40 - k
            ));
            lines.push(format!(
                r#"{{"query": "slab", "group": "s{k}", "ray": {{"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}}, {slab}, "claim": {{"hit": false}}}}"#
            ));
        }
        // A summary without groups: `"groups": {}`, as serde writes it.
        let mut empty = Summary::new(0);
        let no_group = r#"{"query": "slab", "ray": {"origin": [0.5, 0.5, -1], "dir": [0, 0, 1]}, "box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "claim": {"hit": true}}"#;
        empty
            .add(&judge_line(1, no_group, &Options::default()))
            .unwrap();
        for l in &lines {
            s.add(&judge_line(1, l, &Options::default())).unwrap();
        }
        for s in [&s, &empty] {
            let whole = serde_json::to_string_pretty(&s.report()).unwrap();
            let mut streamed = Vec::new();
            s.write_report_json(&s.report_with(3), &mut streamed)
                .unwrap();
            assert_eq!(String::from_utf8(streamed).unwrap(), whole);
        }
        let (all, few) = (s.report(), s.report_with(3));
        assert_eq!(all.groups.len(), 66, "26 triangle holes and 40 box holes");
        assert_eq!(few.groups.len(), 3);
        assert_eq!(few.group_totals, all.group_totals);
        assert_eq!(
            (all.group_totals.cracks, all.group_totals.holes_other),
            (26, 40)
        );
        assert!(few.markdown().contains("and 63 more"), "{}", few.markdown());
    }
}
