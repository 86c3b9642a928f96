//! Robustness maps (`rayproof map`): where a form decides wrongly, as a
//! picture, in the style of Kettner, Mehlhorn, Pion, Schirra and Yap,
//! "Classroom examples of robustness problems in geometric computations"
//! (CGTA 2008).
//!
//! A map fixes one hard case from the campaign's generators (a ray
//! through the shared edge of two triangles, a point on a polygon's
//! vertex, a ray along a box's edge, ...) and varies two of its inputs over
//! a grid of *consecutive* floats: cell `(i, j)` of an `N × N` map moves
//! the first input `i − N/2` steps and the second `j − N/2` steps from the
//! case's own. For 2D tests the inputs are the point's `x` and `y`, and a
//! step is one ulp: consecutive f32 values. For ray tests the inputs are
//! the two coordinates of the ray origin across the ray (the axes other
//! than the direction's largest component), and a step is one ulp of the
//! larger of the origin's coordinate and the exact hit point's (an origin
//! near zero would otherwise move the hit by less than one of its ulps):
//! the hit point then walks over consecutive f32 values, and every origin
//! of the grid is an f32. `i` runs left to right, `j` bottom to top.
//!
//! Each cell is decided by the chosen form and by the exact (robust) test,
//! for every primitive of the case (one, or a mesh group), and coloured by
//! [`Cell`]: for one primitive, correct hit / correct miss / false hit /
//! false miss (and wrong winding number); for a group, correct (one hit,
//! or several where the exact ray touches several) / hole (none claimed
//! where the exact test hits) / extra hits / a wrong member, a correct
//! single hit coloured by the triangle hit. Cells that
//! lie exactly on the boundary (several members hit, or a location on an
//! edge, vertex or face) are drawn black, and so is every border between
//! cells whose exact answers differ: the exact boundary line.

use crate::geom::RayOf;
use crate::harness::generate;
use crate::query::{Location, Probe, Robust};
use crate::render::image::Image;
use crate::{Query, TEST_NAMES};
use glam::{Vec2, Vec3};
use serde::Serialize;
use std::collections::BTreeMap;
use thiserror::Error;

/// What a map cell shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cell {
    /// The form and the exact test both miss (outside).
    CorrectMiss,
    /// Both hit the same primitive (inside), exact one hit.
    CorrectHit,
    /// Both hit the same several primitives (the exact ray touches them all).
    CorrectMultiple,
    /// The form hits (inside) where the exact test misses.
    FalseHit,
    /// The form misses where the exact test hits one primitive.
    FalseMiss,
    /// A group: the form hits none where the exact test hits some (a hole).
    Hole,
    /// A group: the form hits more members than the exact test.
    Extra,
    /// A group: the form hits as many members but others, or fewer but some.
    WrongMember,
    /// Same inside/outside, another winding number.
    WrongWinding,
}

impl Cell {
    /// All cells, in legend order.
    pub const ALL: [Cell; 9] = [
        Cell::CorrectMiss,
        Cell::CorrectHit,
        Cell::CorrectMultiple,
        Cell::FalseHit,
        Cell::FalseMiss,
        Cell::Hole,
        Cell::Extra,
        Cell::WrongMember,
        Cell::WrongWinding,
    ];

    /// The name counts and legends use.
    pub fn name(self) -> &'static str {
        match self {
            Cell::CorrectMiss => "correct_miss",
            Cell::CorrectHit => "correct_hit",
            Cell::CorrectMultiple => "correct_multiple",
            Cell::FalseHit => "false_hit",
            Cell::FalseMiss => "false_miss",
            Cell::Hole => "hole",
            Cell::Extra => "extra",
            Cell::WrongMember => "wrong_member",
            Cell::WrongWinding => "wrong_winding",
        }
    }

    /// Whether the form's answer is wrong.
    pub(crate) fn wrong(self) -> bool {
        !matches!(
            self,
            Cell::CorrectMiss | Cell::CorrectHit | Cell::CorrectMultiple
        )
    }

    /// The colour (sRGB bytes).
    pub fn rgb(self) -> [u8; 3] {
        match self {
            Cell::CorrectMiss => [0xf4, 0xf4, 0xf4],
            Cell::CorrectHit => [0xa6, 0xce, 0xe3],
            Cell::CorrectMultiple => [0x1f, 0x78, 0xb4],
            Cell::FalseHit => [0xff, 0x7f, 0x00],
            Cell::FalseMiss => [0xe3, 0x1a, 0x1c],
            Cell::Hole => [0xe3, 0x1a, 0x1c],
            Cell::Extra => [0x6a, 0x3d, 0x9a],
            Cell::WrongMember => [0xb1, 0x59, 0x28],
            Cell::WrongWinding => [0x33, 0xa0, 0x2c],
        }
    }
}

/// The class of hard case each `--around` names, per test (the test's
/// [`crate::query::Classes::AROUND`]).
pub fn class_around(test: &str, around: &str) -> Option<&'static str> {
    arounds_of(test)
        .iter()
        .find(|(a, _)| *a == around)
        .map(|(_, c)| *c)
}

fn arounds_of(test: &str) -> &'static [(&'static str, &'static str)] {
    crate::with_test_named!(test, |T| T::AROUND, &[])
}

/// The `--around` names a test has.
pub fn arounds(test: &str) -> Vec<&'static str> {
    arounds_of(test).iter().map(|(a, _)| *a).collect()
}

/// The largest grid: `MAX_ULPS × MAX_ULPS` cells.
pub const MAX_ULPS: u32 = 4096;
/// The most pixels a side of a cell may have.
pub const MAX_SCALE: u32 = 16;
/// The largest picture, in pixels a side (`ulps × scale`): the picture is
/// held as f32 RGB, 12 bytes a pixel, so at most 201 MB (the grid 4096 ×
/// 4096 at one pixel a cell, or 256 × 256 at 16).
pub const MAX_SIDE: u32 = 4096;
/// The most decisions a map makes: cells × the primitives of its case
/// (each cell decides every primitive by the form and exactly). 2²⁴ =
/// 16,777,216: a 4096 × 4096 map of one box or polygon, about 30 s on one
/// core; a mesh group of `m` triangles gets `√(2²⁴ / m)` ulps.
pub const MAX_DECISIONS: u64 = 1 << 24;

/// Why a map cannot be drawn: each variant names what to change.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MapError {
    /// `--test` names no test.
    #[error("unknown test {0:?}; the tests are {tests}", tests = TEST_NAMES.join(", "))]
    UnknownTest(String),
    /// A test with no map presets (closest_hit).
    #[error(
        "map does not draw {0}: a map varies one primitive's inputs and colours hit or miss, not \
         which triangle; `rayproof judge --report DIR` draws a mesh's wrong claims"
    )]
    NotDrawn(String),
    /// `--class` names none of the test's classes.
    #[error("{test} has no class {class:?}; see `rayproof campaign --list-classes`")]
    UnknownClass {
        /// The test.
        test: String,
        /// The class given.
        class: String,
    },
    /// `--form` names none of the test's forms.
    #[error("{test} has no form {form:?}; its forms are {forms}")]
    UnknownForm {
        /// The test.
        test: String,
        /// The form given.
        form: String,
        /// The test's forms, comma-separated.
        forms: String,
    },
    /// A size over a limit.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// No case near enough to the boundary without `--index`.
    #[error(
        "no {test}/{class} case among the first 256 has its boundary inside a map of {ulps} ulps; \
         give --index"
    )]
    NoCrossing {
        /// The test.
        test: String,
        /// The class.
        class: String,
        /// The map's side in ulps.
        ulps: u32,
    },
    /// The generator drew no case.
    #[error("the generator made no {test}/{class} case for seed {seed} index {index}")]
    NoCase {
        /// The test.
        test: String,
        /// The class.
        class: String,
        /// The seed.
        seed: u64,
        /// The index.
        index: u64,
    },
    /// A cell's input left the valid range.
    #[error("a moved input left the valid range")]
    OutOfRange,
    /// The form gave no answer.
    #[error("the form gave no answer")]
    NoAnswer,
}

/// A map size over a limit: refused before any work, naming the option.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SizeError {
    /// `--ulps` odd, or outside 2 to [`MAX_ULPS`].
    #[error("--ulps {0} must be even, from 2 to {MAX_ULPS}")]
    Ulps(u32),
    /// `--scale` outside 1 to [`MAX_SCALE`].
    #[error("--scale {0} must be 1 to {MAX_SCALE} pixels per cell")]
    Scale(u32),
    /// The picture would be more than [`MAX_SIDE`] pixels a side.
    #[error(
        "--ulps {ulps} × --scale {scale} is a picture {side} pixels a side, more than the \
         {MAX_SIDE} a map's picture may have: give --scale {max_scale} or less (or fewer --ulps)"
    )]
    Side {
        /// The grid's cells a side.
        ulps: u32,
        /// Pixels a cell.
        scale: u32,
        /// `ulps × scale`.
        side: u64,
        /// The largest scale this grid may have.
        max_scale: u32,
    },
    /// The map would make more than [`MAX_DECISIONS`] decisions.
    #[error(
        "--ulps {ulps}: {ulps} × {ulps} cells of {members} primitives each is {decisions} \
         decisions, more than the {MAX_DECISIONS} a map may make: give --ulps {max_ulps} or less"
    )]
    Decisions {
        /// The grid's cells a side.
        ulps: u32,
        /// The primitives of the case (a mesh group has several).
        members: usize,
        /// `ulps² × members`.
        decisions: u64,
        /// The largest (even) `--ulps` for this case.
        max_ulps: u32,
    },
}

/// Checks the sizes a user gives a map, before any work: `ulps` even
/// and within [`MAX_ULPS`], `scale` within [`MAX_SCALE`], and the picture
/// (`ulps × scale` a side) within [`MAX_SIDE`].
pub fn check_size(ulps: u32, scale: u32) -> Result<(), SizeError> {
    if !(2..=MAX_ULPS).contains(&ulps) || !ulps.is_multiple_of(2) {
        return Err(SizeError::Ulps(ulps));
    }
    if !(1..=MAX_SCALE).contains(&scale) {
        return Err(SizeError::Scale(scale));
    }
    let side = u64::from(ulps) * u64::from(scale);
    if side > u64::from(MAX_SIDE) {
        return Err(SizeError::Side {
            ulps,
            scale,
            side,
            max_scale: MAX_SIDE / ulps,
        });
    }
    Ok(())
}

/// Checks the work of a map of `ulps × ulps` cells over a case of
/// `members` primitives against [`MAX_DECISIONS`].
pub(crate) fn check_decisions(ulps: u32, members: usize) -> Result<(), SizeError> {
    let m = (members as u64).max(1);
    let decisions = u64::from(ulps) * u64::from(ulps) * m;
    if decisions > MAX_DECISIONS {
        let max_ulps = ((MAX_DECISIONS / m).isqrt() as u32) & !1;
        return Err(SizeError::Decisions {
            ulps,
            members,
            decisions,
            max_ulps,
        });
    }
    Ok(())
}

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The test.
    pub test: String,
    /// The form (a registry name of the test's forms, or `robust`).
    pub form: String,
    /// The generator class of the base case.
    pub class: String,
    /// The grid is `ulps × ulps` cells (even, 2 to [`MAX_ULPS`], and at
    /// most [`MAX_DECISIONS`] with the case's primitives).
    pub ulps: u32,
    /// The generators' seed and the case index.
    pub seed: u64,
    /// The case index within its class; `None`: the first case (of the
    /// first 256) whose exact answer changes across the map, so that the
    /// boundary crosses it.
    pub index: Option<u64>,
}

/// A computed map.
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    /// The spec.
    pub spec: Spec,
    /// `ulps × ulps` cells, row `j` (from the bottom) after row `j − 1`.
    pub cells: Vec<Cell>,
    /// Per cell, an id of the exact answer (cells with different ids are
    /// separated by the boundary line).
    pub exact: Vec<u32>,
    /// Per cell, whether it lies exactly on the boundary.
    pub on_boundary: Vec<bool>,
    /// The axes varied (`x`, `y`, `z` of the origin, or of the point).
    pub axes: [&'static str; 2],
    /// The case index used.
    pub index: u64,
    /// Whether the case is a mesh group.
    pub group: bool,
}

/// Correct single hits of a group map, coloured by the member hit.
const MEMBER_RGB: [[u8; 3]; 4] = [
    [0xa6, 0xce, 0xe3],
    [0xb2, 0xdf, 0x8a],
    [0xfd, 0xe6, 0x8a],
    [0xca, 0xb2, 0xd6],
];

/// Counts of a map's cells, by [`Cell::name`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Cells in all.
    pub cells: u64,
    /// Cells where the form is wrong.
    pub wrong: u64,
    /// Cells exactly on the boundary.
    pub on_boundary: u64,
    /// Per kind of cell (only kinds present).
    pub by_kind: BTreeMap<&'static str, u64>,
}

/// `x` moved by `k` representable f32 values (through zero as the number
/// line does; clamped to the finite range).
pub(crate) fn step_ulps(x: f32, k: i64) -> f32 {
    // The order-preserving map of finite f32s to integers (−0 and +0 both 0).
    let key = |x: f32| -> i64 {
        let b = x.to_bits();
        if b >> 31 == 1 {
            -i64::from(b & 0x7fff_ffff)
        } else {
            i64::from(b)
        }
    };
    let max = i64::from(f32::MAX.to_bits());
    let k = (key(x) + k).clamp(-max, max);
    if k < 0 {
        f32::from_bits((-k) as u32 | 0x8000_0000)
    } else {
        f32::from_bits(k as u32)
    }
}

/// A map-only base case of a test (see [`crate::query::Classes::map_case`]).
fn map_case(test: &str, class: &str) -> Option<Vec<Query>> {
    crate::with_test_named!(
        test,
        |T| T::map_case(class).map(|v| v.into_iter().map(<T as crate::Variant>::wrap).collect()),
        None
    )
}

/// The queries of a map's base case (several for a mesh group).
fn base_case(test: &str, class: &str, seed: u64, index: u64) -> Option<Vec<Query>> {
    if let Some(q) = map_case(test, class) {
        return Some(q);
    }
    generate::generate(test, class, seed, index).map(|g| g.queries)
}

fn check_spec(s: &Spec) -> Result<(), MapError> {
    if !TEST_NAMES.contains(&s.test.as_str()) {
        return Err(MapError::UnknownTest(s.test.clone()));
    }
    if arounds(&s.test).is_empty() {
        return Err(MapError::NotDrawn(s.test.clone()));
    }
    let known = generate::class_names(&s.test).contains(&s.class.as_str())
        || map_case(&s.test, &s.class).is_some();
    if !known {
        return Err(MapError::UnknownClass {
            test: s.test.clone(),
            class: s.class.clone(),
        });
    }
    if !(2..=MAX_ULPS).contains(&s.ulps) || !s.ulps.is_multiple_of(2) {
        return Err(SizeError::Ulps(s.ulps).into());
    }
    Ok(())
}

/// The form names of a test (`robust` first: the exact decision).
pub fn form_names(test: &str) -> Vec<&'static str> {
    let mut names = vec!["robust"];
    names.extend(crate::harness::campaign::test_forms(test));
    names
}

/// The two inputs a map varies, and how to set them.
enum Vary {
    /// Origin axes `u`, `v` of every ray, in steps `du`, `dv`.
    Origin(usize, usize, f64, f64),
    /// The 2D point, one ulp a step.
    Point,
}

/// One ulp of `x` in f32 (the gap above `|x|`).
fn ulp32(x: f64) -> f64 {
    let a = (x.abs() as f32).max(0.0);
    f64::from(a.next_up()) - f64::from(a)
}

/// The ray of a ray query.
fn ray_of(q: &Query) -> Option<RayOf<f32>> {
    match q.probe() {
        Probe::Ray(ray, _) => Some(ray),
        Probe::Point(_) => None,
    }
}

/// How `queries` (sharing one ray) are varied: see the module doc.
fn vary_of(queries: &[Query]) -> Vary {
    let Some(ray) = ray_of(&queries[0]) else {
        return Vary::Point;
    };
    let dir = ray.dir();
    let d = dir.abs();
    let big = if d.x >= d.y && d.x >= d.z {
        0
    } else if d.y >= d.z {
        1
    } else {
        2
    };
    let (u, v) = [(1, 2), (0, 2), (0, 1)][big];
    // The exact hit point of the first member hit (else of the first).
    let t = queries
        .iter()
        .map(Query::robust)
        .find(|r| r.hit)
        .and_then(|r| r.t)
        .map_or(0.0, f64::from);
    let (o, d) = (ray.origin(), dir);
    let step = |a: usize| {
        let hit = f64::from(o[a]) + t * f64::from(d[a]);
        ulp32(f64::from(o[a])).max(ulp32(hit))
    };
    Vary::Origin(u, v, step(u), step(v))
}

fn moved(q: &Query, vary: &Vary, di: i64, dj: i64) -> Option<Query> {
    let probe = match (q.probe(), vary) {
        (Probe::Ray(r, interval), Vary::Origin(u, v, du, dv)) => {
            let mut o: Vec3 = r.origin();
            // Multiples of a step no finer than the coordinate's ulp: f32s.
            o[*u] = (f64::from(o[*u]) + di as f64 * du) as f32;
            o[*v] = (f64::from(o[*v]) + dj as f64 * dv) as f32;
            Probe::Ray(RayOf::new(o, r.dir()).ok()?, interval)
        }
        (Probe::Point(p), _) => Probe::Point(Vec2::new(step_ulps(p.x, di), step_ulps(p.y, dj))),
        (Probe::Ray(..), Vary::Point) => return None,
    };
    q.with_probe(probe)
}

/// The form's hit (and winding) on `q`.
/// The form's hit and winding on `q`, and the exact verdict it is judged
/// against (under its own tie rule, where it has one).
fn form_answer(q: &Query, form: &str) -> Option<(bool, Option<i64>, Robust)> {
    if form == "robust" {
        let r = q.robust();
        return Some((r.hit, r.winding, r));
    }
    q.run_forms().into_iter().find(|f| f.form == form).map(|f| {
        (
            f.verdict.hit,
            f.verdict.winding,
            q.robust_with(&f.judged_under),
        )
    })
}

/// Whether a single primitive's exact answer lies on its boundary: a
/// triangle's or polygon's edge or vertex, a box's edge or corner (a box
/// hit enters through a face anyway), a 2D point on the polygon.
fn on_boundary(r: &Robust) -> bool {
    matches!(
        r.location,
        Some(Location::Edge | Location::Vertex | Location::Corner | Location::Boundary)
    )
}

/// The exact answer's id at cell offset `(di, dj)` (see [`Map::exact`]).
fn exact_id(queries: &[Query], vary: &Vary, di: i64, dj: i64) -> Option<u32> {
    let mut id = 0u32;
    for (m, q) in queries.iter().enumerate() {
        let r = moved(q, vary, di, dj)?.robust();
        id |= u32::from(r.hit) << m;
        id |= r.winding.map_or(0, |w| (w as i32 as u32) << 8);
    }
    Some(id)
}

/// The first index whose exact answer differs between the map's corners
/// and centre.
fn crossing_index(spec: &Spec) -> Option<u64> {
    let h = i64::from(spec.ulps / 2);
    (0..256).find(|&index| {
        let Some(queries) = base_case(&spec.test, &spec.class, spec.seed, index) else {
            return false;
        };
        let vary = vary_of(&queries);
        let ids: Vec<Option<u32>> = [(-h, -h), (h - 1, -h), (-h, h - 1), (h - 1, h - 1), (0, 0)]
            .iter()
            .map(|&(i, j)| exact_id(&queries, &vary, i, j))
            .collect();
        ids.iter().all(Option::is_some) && ids.windows(2).any(|w| w[0] != w[1])
    })
}

/// Computes the map of `spec`.
pub fn compute(spec: &Spec) -> Result<Map, MapError> {
    check_spec(spec)?;
    let index = match spec.index {
        Some(i) => i,
        None => crossing_index(spec).ok_or_else(|| MapError::NoCrossing {
            test: spec.test.clone(),
            class: spec.class.clone(),
            ulps: spec.ulps,
        })?,
    };
    let queries =
        base_case(&spec.test, &spec.class, spec.seed, index).ok_or_else(|| MapError::NoCase {
            test: spec.test.clone(),
            class: spec.class.clone(),
            seed: spec.seed,
            index,
        })?;
    check_decisions(spec.ulps, queries.len())?;
    let forms = form_names(&spec.test);
    if !forms.contains(&spec.form.as_str()) {
        return Err(MapError::UnknownForm {
            test: spec.test.clone(),
            form: spec.form.clone(),
            forms: forms.join(", "),
        });
    }
    let vary = vary_of(&queries);
    let axes = match vary {
        Vary::Origin(u, v, ..) => [["x", "y", "z"][u], ["x", "y", "z"][v]],
        Vary::Point => ["x", "y"],
    };
    let n = spec.ulps as i64;
    let group = queries.len() > 1;
    let mut cells = Vec::with_capacity((n * n) as usize);
    let mut exact_ids = Vec::with_capacity((n * n) as usize);
    let mut boundary = Vec::with_capacity((n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let (di, dj) = (i - n / 2, j - n / 2);
            let mut e_set = 0u32;
            let mut f_set = 0u32;
            let mut e_winding = None;
            let mut f_winding = None;
            let mut edge = false;
            for (m, q) in queries.iter().enumerate() {
                let q = moved(q, &vary, di, dj).ok_or(MapError::OutOfRange)?;
                let (hit, winding, r) = form_answer(&q, &spec.form).ok_or(MapError::NoAnswer)?;
                if r.hit {
                    e_set |= 1 << m;
                }
                if hit {
                    f_set |= 1 << m;
                }
                e_winding = r.winding;
                f_winding = winding;
                edge |= !group && on_boundary(&r);
            }
            let e_count = e_set.count_ones();
            let cell = if group {
                if f_set == e_set {
                    match e_count {
                        0 => Cell::CorrectMiss,
                        1 => Cell::CorrectHit,
                        _ => Cell::CorrectMultiple,
                    }
                } else if f_set == 0 {
                    Cell::Hole
                } else if e_set == 0 {
                    Cell::FalseHit
                } else if f_set.count_ones() > e_count {
                    Cell::Extra
                } else {
                    Cell::WrongMember
                }
            } else {
                match (f_set != 0, e_set != 0) {
                    (true, false) => Cell::FalseHit,
                    (false, true) => Cell::FalseMiss,
                    (true, true) if f_winding.is_some() && f_winding != e_winding => {
                        Cell::WrongWinding
                    }
                    (true, true) => Cell::CorrectHit,
                    (false, false) if f_winding.is_some() && f_winding != e_winding => {
                        Cell::WrongWinding
                    }
                    (false, false) => Cell::CorrectMiss,
                }
            };
            cells.push(cell);
            exact_ids.push(e_set | e_winding.map_or(0, |w| (w as i32 as u32) << 8));
            boundary.push(edge || (group && e_count >= 2));
        }
    }
    Ok(Map {
        spec: spec.clone(),
        cells,
        exact: exact_ids,
        on_boundary: boundary,
        axes,
        index,
        group,
    })
}

impl Map {
    /// The counts of its cells.
    pub fn counts(&self) -> Counts {
        let mut by_kind = BTreeMap::new();
        for c in &self.cells {
            *by_kind.entry(c.name()).or_default() += 1;
        }
        Counts {
            cells: self.cells.len() as u64,
            wrong: self.cells.iter().filter(|c| c.wrong()).count() as u64,
            on_boundary: self.on_boundary.iter().filter(|&&b| b).count() as u64,
            by_kind,
        }
    }

    /// [`Map::image`] for a `scale` a user gave: refused when the picture
    /// would be over the limits of [`check_size`].
    pub fn try_image(&self, scale: u32) -> Result<Image, SizeError> {
        check_size(self.spec.ulps, scale)?;
        Ok(self.image(scale))
    }

    /// The picture: each cell `scale × scale` pixels, the exact boundary in
    /// black (boundary cells, and the borders between cells with different
    /// exact answers), row 0 at the bottom. It takes `(ulps × scale)²` × 12
    /// bytes, with no limit: for a scale a user gave, [`Map::try_image`].
    pub fn image(&self, scale: u32) -> Image {
        let n = self.spec.ulps as usize;
        let s = scale.max(1) as usize;
        let (w, h) = (n * s, n * s);
        let mut pixels = vec![[0.0f32; 3]; w * h];
        let id = |i: usize, j: usize| self.exact[j * n + i];
        for j in 0..n {
            for i in 0..n {
                let k = j * n + i;
                let colour = if self.on_boundary[k] {
                    [0, 0, 0]
                } else if self.group && self.cells[k] == Cell::CorrectHit {
                    // One member hit: a light colour per member.
                    MEMBER_RGB[(self.exact[k] & 0xff).trailing_zeros() as usize % MEMBER_RGB.len()]
                } else {
                    self.cells[k].rgb()
                };
                for y in 0..s {
                    for x in 0..s {
                        // Borders with a differing right or upper neighbour.
                        let right = x == s - 1 && i + 1 < n && id(i + 1, j) != id(i, j);
                        let up = y == s - 1 && j + 1 < n && id(i, j + 1) != id(i, j);
                        let c = if (right || up) && s > 1 {
                            [0, 0, 0]
                        } else {
                            colour
                        };
                        // Image rows run top to bottom.
                        let row = h - 1 - (j * s + y);
                        pixels[row * w + i * s + x] = c.map(|b| f32::from(b) / 255.0);
                    }
                }
            }
        }
        Image {
            width: w as u32,
            height: h as u32,
            pixels,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_at_each_limit_pass_and_one_step_over_is_refused() {
        assert_eq!(check_size(MAX_ULPS, 1), Ok(()));
        assert_eq!(check_size(256, MAX_SCALE), Ok(()));
        assert_eq!(check_size(2, 1), Ok(()));
        assert_eq!(
            check_size(MAX_ULPS + 2, 1),
            Err(SizeError::Ulps(MAX_ULPS + 2))
        );
        assert_eq!(check_size(3, 1), Err(SizeError::Ulps(3)));
        assert_eq!(check_size(0, 1), Err(SizeError::Ulps(0)));
        assert_eq!(check_size(64, 0), Err(SizeError::Scale(0)));
        assert_eq!(check_size(64, MAX_SCALE + 1), Err(SizeError::Scale(17)));
        assert_eq!(
            check_size(258, MAX_SCALE),
            Err(SizeError::Side {
                ulps: 258,
                scale: 16,
                side: 4128,
                max_scale: 15
            })
        );
        assert_eq!(check_decisions(MAX_ULPS, 1), Ok(()));
        let Err(SizeError::Decisions { max_ulps, .. }) = check_decisions(MAX_ULPS, 3) else {
            panic!("4096² × 3 decisions passed");
        };
        assert_eq!(max_ulps, 2364);
        assert_eq!(check_decisions(max_ulps, 3), Ok(()));
        assert!(check_decisions(max_ulps + 2, 3).is_err());
    }

    #[test]
    fn stepping_walks_consecutive_floats_through_zero() {
        assert_eq!(step_ulps(1.0, 1), 1.0f32.next_up());
        assert_eq!(step_ulps(1.0, -1), 1.0f32.next_down());
        assert_eq!(step_ulps(0.0, 1), f32::from_bits(1));
        assert_eq!(step_ulps(0.0, -1), -f32::from_bits(1));
        assert_eq!(step_ulps(f32::from_bits(1), -2), -f32::from_bits(1));
        assert_eq!(step_ulps(f32::MAX, 5), f32::MAX);
        for k in -5..5 {
            assert_eq!(
                crate::arith::Real::ulps(step_ulps(0.3, k), 0.3),
                k.unsigned_abs()
            );
        }
    }
}
