//! Judge your own function: hard cases in, your renderer's answers
//! through, an exact verdict on each, a [`Scorecard`] out.
//!
//! Give a function in the shape a renderer has it — a ray–triangle test,
//! a ray–box test, a point-in-polygon test, a winding number, a
//! ray–sphere test, or a closest hit over a mesh — and a [`Trial`] (which
//! hard classes, how many cases, the seed, the conventions your function
//! decides under). The trial generates the cases `rayproof cases` writes
//! (rays through vertices, along edges, parallel to faces, ...), calls the
//! function on each, judges every answer exactly as `rayproof judge` does
//! and returns a [`Scorecard`]: verdict counts by class, the `t` error of
//! the correct hits, holes, and the first failures as case lines that
//! `rayproof check` (the case) and `rayproof judge` (the `line` with its
//! claim) reproduce. The scorecard is `Serialize`, the same from run to
//! run, and small: an `insta::assert_json_snapshot!` of it is a
//! regression test of your function (`examples/snapshot_mt.rs`), and
//! [`Trial::from_bytes`] turns a fuzzer's bytes into one hard case
//! (`fuzz/fuzz_targets/user_mt.rs`). No GMP: this is the rug-free
//! library.
//!
//! The numbers your function gets are the case's f32 values, exactly
//! (the oracle decides on the same floats); its `t` is judged in f32 ulps
//! against the correctly rounded exact `t` (`t_ulps` of the trial is the
//! tolerance of `within`). The conventions are the trial's: cases state
//! the trial's `cull`, `tie` and `tmin_open` when it sets them, else the
//! format's defaults (two-sided, closed interval `[tmin, tmax]`, closed
//! triangles and boxes, the left-down tie rule for 2D boundaries).
//!
//! ```
//! use rayproof::trial::{self, Ray, Trial};
//! use glam::Vec3;
//!
//! // A third-party Möller–Trumbore, two-sided, as the paper writes it.
//! fn moller_trumbore(ray: &Ray, [a, b, c]: &[Vec3; 3]) -> Option<f32> {
//!     let (e1, e2) = (*b - *a, *c - *a);
//!     let p = ray.dir.cross(e2);
//!     let det = e1.dot(p);
//!     if det == 0.0 {
//!         return None;
//!     }
//!     let s = ray.origin - *a;
//!     let u = s.dot(p) / det;
//!     let q = s.cross(e1);
//!     let v = ray.dir.dot(q) / det;
//!     if u < 0.0 || v < 0.0 || u + v > 1.0 {
//!         return None;
//!     }
//!     let t = e2.dot(q) / det;
//!     (ray.tmin <= t && t <= ray.tmax).then_some(t)
//! }
//!
//! let card = trial::triangle(&Trial::default().classes(&["vertex", "edge"]).count(50), moller_trumbore)
//!     .unwrap();
//! assert_eq!(card.claims, 100);
//! assert!(card.count("correct") > 0);
//! for f in &card.failures {
//!     // Each failure reproduces: `rayproof judge` on f.line gives f.verdict.
//!     assert!(f.line.contains("\"claim\""));
//! }
//! ```

use crate::QueryOf;
use crate::case::{AnyCase, ConventionDefaults, parse_any};
use crate::harness::export::{Plan, PlanError, for_each_line};
use crate::judge::{Counts, GroupTotals, Summary};
use crate::judge::{Options, judge_line_in};
use glam::{Vec2, Vec3};
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;
use thiserror::Error;

/// A ray as your function gets it: `P(t) = origin + t·dir`, searched over
/// `[tmin, tmax]` (open at `tmin` when the trial says `tmin_open`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// `R`.
    pub origin: Vec3,
    /// `D` (not normalised: `t` is in units of `|D|`).
    pub dir: Vec3,
    /// The least `t` searched (0 unless the case says otherwise).
    pub tmin: f32,
    /// The largest `t` searched (infinity unless the case says otherwise).
    pub tmax: f32,
}

impl Ray {
    fn of(ray: &crate::geom::Ray, interval: &crate::geom::Interval) -> Ray {
        Ray {
            origin: ray.origin(),
            dir: ray.dir(),
            tmin: interval.tmin(),
            tmax: interval.tmax(),
        }
    }
}

/// What to try a function on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Trial {
    /// The hard classes (`rayproof cases --tests T --list` names them);
    /// empty for every class of the test.
    pub classes: Vec<String>,
    /// Cases per class.
    pub count: u64,
    /// The generators' seed.
    pub seed: u64,
    /// The conventions written into every case (`cull`, `tie`,
    /// `tmin_open`): those your function decides under.
    pub conventions: ConventionDefaults,
    /// The `t` error, in f32 ulps, that still counts as `within`.
    pub t_ulps: u64,
    /// How many failures the scorecard keeps (all are counted).
    pub max_failures: usize,
}

impl Default for Trial {
    /// Every class, 100 cases each, seed 1, the format's conventions, `t`
    /// within 0 ulps, 10 failures kept.
    fn default() -> Self {
        Trial {
            classes: Vec::new(),
            count: 100,
            seed: 1,
            conventions: ConventionDefaults::default(),
            t_ulps: 0,
            max_failures: 10,
        }
    }
}

impl Trial {
    /// Only these classes.
    pub fn classes(mut self, classes: &[&str]) -> Self {
        self.classes = classes.iter().map(|c| c.to_string()).collect();
        self
    }

    /// `count` cases per class.
    pub fn count(mut self, count: u64) -> Self {
        self.count = count;
        self
    }

    /// The generators' seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Keep the first `n` failures.
    pub fn max_failures(mut self, n: usize) -> Self {
        self.max_failures = n;
        self
    }

    /// One hard case of `test` chosen by a fuzzer's bytes: the first byte
    /// picks the class (among [`Trial::classes`] when set, else among all
    /// of the test's), the next eight (little-endian, zeros when short)
    /// the seed; one case of that class and seed. The same bytes give the
    /// same case.
    pub fn from_bytes(mut self, test: &str, data: &[u8]) -> Self {
        let all = crate::harness::generate::class_names(test);
        let pool: Vec<&str> = if self.classes.is_empty() {
            all
        } else {
            self.classes.iter().map(String::as_str).collect()
        };
        let mut seed = [0u8; 8];
        for (s, d) in seed.iter_mut().zip(data.iter().skip(1)) {
            *s = *d;
        }
        let pick = usize::from(data.first().copied().unwrap_or(0));
        if let Some(class) = pool.get(pick % pool.len().max(1)) {
            self.classes = vec![class.to_string()];
        }
        self.count = 1;
        self.seed = u64::from_le_bytes(seed);
        self
    }
}

/// What a function got right and wrong, by class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scorecard {
    /// The test its cases are of (`barycentric`, `slab`, ...).
    pub test: &'static str,
    /// Answers judged (error rows excluded).
    pub claims: u64,
    /// Answers that could not be judged (a `t` that is not a finite
    /// float, ...): each is also a failure.
    pub errors: u64,
    /// Verdict totals (`correct`, `false_hit`, `false_miss`, ...).
    pub verdicts: BTreeMap<&'static str, u64>,
    /// Class → its counts: verdicts, the `t` error histogram of the
    /// correct hits ([`crate::judge::T_ULPS_BUCKETS`]), those
    /// within the tolerance, the largest, cracks and grazes.
    pub classes: BTreeMap<String, Counts>,
    /// Over the groups (a ray against every triangle of a small mesh, in
    /// the `mesh_edge` and `mesh_fan` classes): holes (cracks and grazes),
    /// single and multiple hits.
    pub groups: GroupTotals,
    /// All answers that are not `correct` (and error rows).
    pub failures_total: u64,
    /// The first [`Trial::max_failures`] of them, in case order.
    pub failures: Vec<Failure>,
}

impl Scorecard {
    /// How many answers got `verdict` (0 for a verdict none got).
    pub fn count(&self, verdict: &str) -> u64 {
        self.verdicts.get(verdict).copied().unwrap_or(0)
    }
}

/// One answer that is not `correct`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// The case's name (`TEST/CLASS/INDEX`).
    pub name: String,
    /// Its class.
    pub class: String,
    /// The verdict (`false_miss`, ..., or `error`).
    pub verdict: String,
    /// Where the exact test hits (`interior`, `edge`, `vertex`, `inside`,
    /// `boundary`, ...), when it hits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_location: Option<String>,
    /// The case line with the function's answer as its `claim`:
    /// `rayproof judge -` on it gives this verdict, and without `claim`
    /// it is the case `rayproof check` decides.
    pub line: String,
}

/// Why a trial did not run.
#[derive(Debug, Error)]
pub enum TrialError {
    /// The trial's classes, count or mesh are not a valid plan.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A generated case could not be read back (a bug: please report it).
    #[error("case {name}: {message}")]
    Case {
        /// The case's name.
        name: String,
        /// What went wrong.
        message: String,
    },
}

/// A function's answer, written as the claim `rayproof judge` reads.
#[derive(Serialize, Default)]
struct Claim {
    hit: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    prim: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    t: Option<Number>,
    #[serde(skip_serializing_if = "Option::is_none")]
    winding: Option<i32>,
}

/// A claimed `t`: a finite f32 as its shortest text; a NaN or an infinity
/// as a string, which the judge refuses in an error row (JSON has no such
/// number, and `null` would read as no `t` at all).
#[derive(Serialize)]
#[serde(untagged)]
enum Number {
    Finite(f32),
    Other(String),
}

impl Number {
    fn of(t: f32) -> Number {
        if t.is_finite() {
            Number::Finite(t)
        } else {
            Number::Other(t.to_string())
        }
    }
}

impl Claim {
    fn hit_at(answer: Option<f32>) -> Claim {
        Claim {
            hit: answer.is_some(),
            t: answer.map(Number::of),
            ..Claim::default()
        }
    }
}

/// Runs `test`'s cases of the trial (on the OBJ file `mesh` for a
/// closest hit) through `answer`, judging each.
fn run(
    test: &'static str,
    trial: &Trial,
    mesh: Option<&Path>,
    answer: &mut dyn FnMut(&QueryOf<f32>) -> Option<Claim>,
) -> Result<Scorecard, TrialError> {
    let plan = Plan {
        tests: vec![test.to_string()],
        classes: trial.classes.clone(),
        count: trial.count,
        seed: trial.seed,
        mesh: mesh.map(|m| m.to_string_lossy().into_owned()),
        conventions: trial.conventions,
        ..Plan::default()
    };
    let opts = Options {
        t_ulps: trial.t_ulps,
        claims_f64: false,
    };
    let context = crate::case::ReadContext::default();
    let mut summary = Summary::new(trial.t_ulps);
    let mut failures = Vec::new();
    let mut failures_total = 0;
    let mut line_no = 0;
    for_each_line(&plan, |line: String| -> Result<(), TrialError> {
        line_no += 1;
        let case = parse_any(&line).map_err(|e| TrialError::Case {
            name: line.clone(),
            message: e.to_string(),
        })?;
        let name = |key: &str| {
            case.extra()
                .get(key)
                .and_then(Value::as_str)
                .unwrap_or("-")
                .to_string()
        };
        let AnyCase::F32(c) = &case else {
            return Err(TrialError::Case {
                name: name("name"),
                message: "an f64 case in an f32 trial".into(),
            });
        };
        let Some(claim) = answer(&c.query) else {
            return Err(TrialError::Case {
                name: name("name"),
                message: format!("not a {test} case"),
            });
        };
        // The claim's numbers as the shortest text of the f32 they are.
        let claim = serde_json::to_string(&claim).expect("a claim serializes");
        let claimed = format!("{},\"claim\":{claim}}}", &line[..line.len() - 1]);
        let judged = judge_line_in(line_no, &claimed, &opts, &context);
        summary.add(&judged).map_err(|message| TrialError::Case {
            name: name("name"),
            message,
        })?;
        let row = judged.value();
        let verdict = row
            .get("verdict")
            .and_then(Value::as_str)
            .unwrap_or("error");
        if verdict != "correct" {
            failures_total += 1;
            if failures.len() < trial.max_failures {
                failures.push(Failure {
                    name: name("name"),
                    class: name("class"),
                    verdict: verdict.to_string(),
                    exact_location: row["exact"]
                        .get("location")
                        .and_then(Value::as_str)
                        .map(str::to_string),
                    line: claimed,
                });
            }
        }
        Ok(())
    })?;
    let report = summary.report_with(0);
    let prefix = format!("{test}/");
    Ok(Scorecard {
        test,
        claims: report.claims,
        errors: report.errors,
        verdicts: report.verdicts,
        classes: report
            .cells
            .into_iter()
            .map(|(k, v)| (k.strip_prefix(&prefix).unwrap_or(&k).to_string(), v))
            .collect(),
        groups: report.group_totals,
        failures_total,
        failures,
    })
}

/// A ray–triangle test, `f(ray, [a, b, c])` → the hit's `t`, on the
/// `barycentric` cases (every ray–triangle class: vertices, edges, grazes,
/// parallel rays, slivers, huge and tiny coordinates, shared edges and fans
/// of small meshes). A hit is judged against the closed triangle.
pub fn triangle(
    trial: &Trial,
    mut f: impl FnMut(&Ray, &[Vec3; 3]) -> Option<f32>,
) -> Result<Scorecard, TrialError> {
    run("barycentric", trial, None, &mut |q| match q {
        QueryOf::Barycentric(i) => Some(Claim::hit_at(f(
            &Ray::of(&i.ray, &i.interval),
            &i.triangle.vertices(),
        ))),
        _ => None,
    })
}

/// A ray–box test, `f(ray, min, max)` → the entry `t` (the larger of
/// `tnear` and `tmin`: 0 from inside the box), on the `slab` cases. The
/// box is closed: a ray along a face or through an edge hits it.
pub fn aabb(
    trial: &Trial,
    mut f: impl FnMut(&Ray, Vec3, Vec3) -> Option<f32>,
) -> Result<Scorecard, TrialError> {
    run("slab", trial, None, &mut |q| match q {
        QueryOf::Slab(i) => Some(Claim::hit_at(f(
            &Ray::of(&i.ray, &i.interval),
            i.aabb.min(),
            i.aabb.max(),
        ))),
        _ => None,
    })
}

/// A point-in-polygon test, `f(point, polygon)` → inside, on the
/// `crossing` cases. A point on the boundary is inside or outside by the
/// tie rule (the trial's `tie`; by default left-down: see
/// `docs/format.md`).
pub fn point_in_polygon(
    trial: &Trial,
    mut f: impl FnMut(Vec2, &[Vec2]) -> bool,
) -> Result<Scorecard, TrialError> {
    run("crossing", trial, None, &mut |q| match q {
        QueryOf::Crossing(i) => Some(Claim {
            hit: f(i.point(), i.polygon().vertices()),
            ..Claim::default()
        }),
        _ => None,
    })
}

/// A winding number, `f(point, polygon)` → the signed count of turns, on
/// the `winding` cases (the star pentagon's centre winds twice).
pub fn winding_number(
    trial: &Trial,
    mut f: impl FnMut(Vec2, &[Vec2]) -> i32,
) -> Result<Scorecard, TrialError> {
    run("winding", trial, None, &mut |q| match q {
        QueryOf::Winding(i) => {
            let w = f(i.point(), i.polygon().vertices());
            Some(Claim {
                hit: w != 0,
                winding: Some(w),
                ..Claim::default()
            })
        }
        _ => None,
    })
}

/// A ray–sphere test, `f(ray, center, radius)` → the nearest `t` in the
/// interval, on the `sphere` cases (tangent rays, huge and tiny spheres,
/// origins on the surface).
pub fn sphere(
    trial: &Trial,
    mut f: impl FnMut(&Ray, Vec3, f32) -> Option<f32>,
) -> Result<Scorecard, TrialError> {
    run("sphere", trial, None, &mut |q| match q {
        QueryOf::Sphere(i) => Some(Claim::hit_at(f(
            &Ray::of(&i.ray, &i.interval),
            i.sphere.center(),
            i.sphere.radius(),
        ))),
        _ => None,
    })
}

/// A closest hit over the mesh of the OBJ file `mesh`, `f(ray)` → the
/// triangle (its index in the file, faces of more than three vertices
/// split into fans in order) and the hit's `t`, on the hard rays
/// `rayproof cases --mesh` aims at that mesh (its shared edges and
/// vertices, its silhouette, near-parallel, spawned and random rays).
/// Build your scene from the same file; the cases name it by the path
/// given, so give one the judge can open from the current folder.
pub fn closest_hit(
    mesh: &Path,
    trial: &Trial,
    mut f: impl FnMut(&Ray) -> Option<(u32, f32)>,
) -> Result<Scorecard, TrialError> {
    run("closest_hit", trial, Some(mesh), &mut |q| match q {
        QueryOf::ClosestHit(i) => {
            let hit = f(&Ray::of(&i.ray, &i.interval));
            Some(Claim {
                hit: hit.is_some(),
                prim: hit.map(|h| h.0),
                t: hit.map(|h| Number::of(h.1)),
                ..Claim::default()
            })
        }
        _ => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook slab test of the slides, with 1/D.
    fn slab(ray: &Ray, min: Vec3, max: Vec3) -> Option<f32> {
        let (mut tnear, mut tfar) = (ray.tmin, ray.tmax);
        for k in 0..3 {
            let inv = 1.0 / ray.dir[k];
            let (mut t1, mut t2) = (
                (min[k] - ray.origin[k]) * inv,
                (max[k] - ray.origin[k]) * inv,
            );
            if t1 > t2 {
                std::mem::swap(&mut t1, &mut t2);
            }
            if ray.dir[k] == 0.0 {
                if ray.origin[k] < min[k] || ray.origin[k] > max[k] {
                    return None;
                }
                continue;
            }
            tnear = tnear.max(t1);
            tfar = tfar.min(t2);
        }
        (tnear <= tfar).then_some(tnear)
    }

    #[test]
    fn a_scorecard_counts_every_case_by_class_and_is_the_same_twice() {
        let trial = Trial::default().classes(&["random", "edge"]).count(20);
        let a = aabb(&trial, slab).unwrap();
        assert_eq!(a.test, "slab");
        assert_eq!(a.claims + a.errors, 40);
        assert_eq!(a.classes.keys().collect::<Vec<_>>(), ["edge", "random"]);
        assert_eq!(a.classes.values().map(|c| c.claims).sum::<u64>(), a.claims);
        assert_eq!(a.verdicts.values().sum::<u64>(), a.claims);
        assert_eq!(a, aabb(&trial, slab).unwrap());
        assert_eq!(a.failures_total, a.claims - a.count("correct") + a.errors);
    }

    #[test]
    fn a_function_that_always_misses_is_told_where_the_exact_test_hits() {
        let trial = Trial::default().classes(&["vertex"]).count(5);
        let card = triangle(&trial, |_, _| None).unwrap();
        assert_eq!(card.count("false_miss"), card.failures_total);
        assert!(card.failures_total > 0);
        let f = &card.failures[0];
        assert_eq!(f.verdict, "false_miss");
        assert_eq!(f.class, "vertex");
        assert!(f.name.starts_with("barycentric/vertex/"), "{}", f.name);
        // The line judges again to the same verdict.
        let again = crate::judge::judge_line(1, &f.line, &Options::default());
        assert_eq!(again.value()["verdict"], "false_miss");
    }

    #[test]
    fn a_t_that_is_not_a_float_is_an_error_failure_not_a_panic() {
        let trial = Trial::default().classes(&["random"]).count(3);
        let card = sphere(&trial, |_, _, _| Some(f32::NAN)).unwrap();
        assert_eq!(card.errors, 3);
        assert_eq!(card.failures_total, 3);
        assert!(card.failures.iter().all(|f| f.verdict == "error"));
    }

    #[test]
    fn from_bytes_picks_a_class_and_seed_and_the_same_bytes_the_same_case() {
        let a = Trial::default().from_bytes("barycentric", &[1, 2, 3]);
        assert_eq!(a.count, 1);
        assert_eq!(a.seed, u64::from_le_bytes([2, 3, 0, 0, 0, 0, 0, 0]));
        let classes = crate::harness::generate::class_names("barycentric");
        assert_eq!(a.classes, [classes[1]]);
        assert_eq!(a, Trial::default().from_bytes("barycentric", &[1, 2, 3]));
        let only = Trial::default()
            .classes(&["edge", "vertex"])
            .from_bytes("barycentric", &[3]);
        assert_eq!(only.classes, ["vertex"]);
        // No bytes: the first class, seed 0.
        let empty = Trial::default().from_bytes("barycentric", &[]);
        assert_eq!((empty.count, empty.seed), (1, 0));
    }

    #[test]
    fn an_unknown_class_is_a_plan_error() {
        let e = triangle(&Trial::default().classes(&["nope"]), |_, _| None).unwrap_err();
        assert!(matches!(e, TrialError::Plan(_)), "{e}");
    }
}
