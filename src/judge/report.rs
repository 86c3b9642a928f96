//! The summary of a judge run ([`Summary`]): verdict counts by test ×
//! class, the t-error histogram of the correct claims, the group census (holes classed as
//! cracks or grazes), and the report written from it (`report.md`,
//! `report.json`).

use super::{Judged, MAX_MARKS, MeshMarks, Verdict, groups};
use crate::query::triangle::HoleKind;
use serde::Serialize;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Upper edges of the `t_ulps` histogram buckets (the last is open).
pub const T_ULPS_BUCKETS: [u64; 7] = [0, 1, 2, 4, 16, 256, 65536];

/// Counts of one test × class.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Counts {
    /// Claims judged.
    pub claims: u64,
    /// Per verdict name.
    pub verdicts: BTreeMap<&'static str, u64>,
    /// The correct claims that give a `t`, `point` or `distance`:
    /// histogram of their error ([`T_ULPS_BUCKETS`]), the figure `within`
    /// is judged on (the smaller of `t_ulps` and `t_scale_ulps`, and the
    /// largest of that, `point_ulps` and `distance_ulps`).
    pub t_ulps_hist: [u64; 8],
    /// Those whose error is within the tolerance.
    pub t_within: u64,
    /// The largest of those errors (the same figure: not the raw
    /// `t_ulps`).
    pub t_ulps_max: u64,
    /// False misses of a closest hit through the surface.
    pub cracks: u64,
    /// False misses of a closest hit at a silhouette.
    pub grazes: u64,
}

/// One group's census.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GroupCensus {
    /// Members.
    pub members: u64,
    /// Members the exact test hits.
    pub exact_hits: u64,
    /// Members the renderer claims to hit.
    pub claimed_hits: u64,
    /// `hole` (none claimed, some hit exactly), `single`, `multiple`, or
    /// `miss` (neither claims nor the exact test hits any).
    pub outcome: &'static str,
    /// For a hole of triangles: `crack` or `graze`.
    pub hole: Option<HoleKind>,
}

/// Holes, singles and multiples over all groups.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GroupTotals {
    /// Groups.
    pub groups: u64,
    /// Holes through the surface.
    pub cracks: u64,
    /// Holes at a silhouette.
    pub grazes: u64,
    /// Holes that are not of triangles (not classed).
    pub holes_other: u64,
    /// Groups with exactly one member claimed.
    pub single: u64,
    /// Groups with two or more members claimed.
    pub multiple: u64,
    /// Groups neither claimed nor hit.
    pub misses: u64,
}

/// Everything `judge` gathers for its summary: counts per test × class,
/// and per group id (members sharing an id anywhere in the input, as the
/// spec has it) a few counts — memory grows with the number of groups
/// (about 70 bytes each, see [`groups`]), never with the number of lines
/// or of a group's members.
#[derive(Debug, Default)]
pub struct Summary {
    /// test → class → counts.
    pub cells: BTreeMap<&'static str, BTreeMap<String, Counts>>,
    /// Error rows.
    pub errors: u64,
    /// Group id → what is kept of it.
    groups: groups::Groups,
    /// The tolerance used.
    pub t_ulps: u64,
    /// Wrong claims' points by mesh path, for the pictures.
    pub marks: BTreeMap<String, MeshMarks>,
    /// Marks past [`MAX_MARKS`], counted but not kept.
    pub marks_dropped: u64,
    marks_kept: usize,
    /// `judge --shard K/N`: the shard judged.
    pub shard: Option<(u64, u64)>,
    /// Lines of the other shards, read but not judged.
    pub other_shards: u64,
}

/// The report `--report DIR` writes as `report.json`.
#[derive(Debug, Serialize)]
pub struct Report {
    /// The `--t-ulps` tolerance.
    pub t_ulps_tolerance: u64,
    /// Claims judged (error rows excluded).
    pub claims: u64,
    /// Error rows.
    pub errors: u64,
    /// Verdict totals.
    pub verdicts: BTreeMap<&'static str, u64>,
    /// `test/class` → counts.
    pub cells: BTreeMap<String, Counts>,
    /// Totals over groups.
    pub group_totals: GroupTotals,
    /// `judge --shard K/N`: the shard judged, as `K/N`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// With `--shard`: the lines of the other shards, read but not judged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub other_shards: Option<u64>,
    /// Why some holes could not be classed (judge's temporary file of
    /// group members could not be read back): then counted as other.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Group id → census, for every group that is a hole (the first ones
    /// by id only, from [`Summary::report_with`]).
    pub groups: BTreeMap<String, GroupCensus>,
}

impl Report {
    /// The report without its holes.
    fn shallow(&self) -> Report {
        Report {
            t_ulps_tolerance: self.t_ulps_tolerance,
            claims: self.claims,
            errors: self.errors,
            verdicts: self.verdicts.clone(),
            cells: self.cells.clone(),
            group_totals: self.group_totals.clone(),
            shard: self.shard.clone(),
            other_shards: self.other_shards,
            error: self.error.clone(),
            groups: BTreeMap::new(),
        }
    }
}

impl Summary {
    /// An empty summary for tolerance `t_ulps`.
    pub fn new(t_ulps: u64) -> Summary {
        Summary {
            t_ulps,
            ..Summary::default()
        }
    }

    /// Adds a judged line.
    ///
    /// `Err(why)`, and the claim counted as an error row instead, when
    /// the line is a member of a group whose earlier members have another
    /// ray, interval, test, precision or conventions: such a group is no
    /// group of the spec, and its census would mean nothing. The caller
    /// prints the error row in place of the line's row.
    pub fn add(&mut self, j: &Judged) -> Result<(), String> {
        let Some(v) = j.verdict else {
            self.errors += 1;
            return Ok(());
        };
        if let Some(m) = &j.member
            && let Some(g) = self.groups.find(&m.group)
            && self.groups.get(g).key != m.key
        {
            self.errors += 1;
            return Err(format!(
                "`group` {:?}: this member's ray, interval, query or conventions differ from \
                 the group's first member's (members share the ray: they are the primitives \
                 one ray is tested against)",
                m.group
            ));
        }
        let classes = self.cells.entry(j.test).or_default();
        let c = match classes.get_mut(j.class.as_str()) {
            Some(c) => c,
            None => classes.entry(j.class.clone()).or_default(),
        };
        c.claims += 1;
        *c.verdicts.entry(v.name()).or_default() += 1;
        if let Some(m) = &j.mark {
            if self.marks_kept < MAX_MARKS {
                self.marks_kept += 1;
                self.marks
                    .entry(m.scene.1.clone())
                    .or_insert_with(|| MeshMarks {
                        scene: m.scene.0.clone(),
                        points: Vec::new(),
                    })
                    .points
                    .push((m.point, m.verdict, m.hole, m.prim_is));
            } else {
                self.marks_dropped += 1;
            }
        }
        match j.hole {
            Some(HoleKind::Crack) => c.cracks += 1,
            Some(HoleKind::Graze) => c.grazes += 1,
            None => {}
        }
        if let Some(u) = j.t_ulps {
            let b = T_ULPS_BUCKETS
                .iter()
                .position(|e| u <= *e)
                .unwrap_or(T_ULPS_BUCKETS.len());
            c.t_ulps_hist[b] += 1;
            c.t_ulps_max = c.t_ulps_max.max(u);
            c.t_within += u64::from(u <= self.t_ulps);
        }
        if let Some(m) = &j.member
            && let Err(why) = self.groups.add(&m.group, m.key, m)
        {
            self.errors += 1;
            return Err(why);
        }
        Ok(())
    }

    /// Whether any line was an error or any verdict not `correct`.
    pub fn failed(&self) -> bool {
        self.errors > 0
            || self
                .cells
                .values()
                .flat_map(BTreeMap::values)
                .any(|c| c.verdicts.iter().any(|(k, n)| *k != "correct" && *n > 0))
    }

    /// The census of group `i`: its outcome and, for a hole of
    /// triangles, whether it is a crack or a graze.
    fn census_of(&self, i: usize, error: &RefCell<Option<String>>) -> GroupCensus {
        let state = self.groups.get(i);
        let outcome = match state.claimed {
            0 if state.exact_hits > 0 => "hole",
            0 => "miss",
            1 => "single",
            _ => "multiple",
        };
        GroupCensus {
            members: state.members,
            exact_hits: state.exact_hits,
            claimed_hits: u64::from(state.claimed),
            outcome,
            hole: if outcome == "hole" {
                self.groups.hole_kind(i, error)
            } else {
                None
            },
        }
    }

    /// The group totals, and the holes (as group indices) in id order.
    fn holes(&self, error: &RefCell<Option<String>>) -> (GroupTotals, Vec<u32>) {
        let mut totals = GroupTotals::default();
        let mut holes = Vec::new();
        for i in 0..self.groups.len() {
            let g = self.census_of(i, error);
            count(&mut totals, &g);
            if g.outcome == "hole" {
                holes.push(i as u32);
            }
        }
        holes.sort_unstable_by(|&a, &b| {
            let id = |i: u32| &self.groups.get(i as usize).id;
            id(a).cmp(id(b))
        });
        (totals, holes)
    }

    /// The report, with every hole in [`Report::groups`] (memory then
    /// grows with the holes: the command line writes them with
    /// [`Summary::write_report_json`] instead).
    pub fn report(&self) -> Report {
        self.report_with(usize::MAX)
    }

    /// The report, with the first `max_holes` holes (by id) in
    /// [`Report::groups`]: the totals count them all.
    pub fn report_with(&self, max_holes: usize) -> Report {
        let error = RefCell::new(None);
        let (group_totals, holes) = self.holes(&error);
        let groups = holes
            .iter()
            .take(max_holes)
            .map(|&i| {
                let i = i as usize;
                (self.groups.get(i).id.to_string(), self.census_of(i, &error))
            })
            .collect();
        let mut verdicts = BTreeMap::new();
        let mut cells = BTreeMap::new();
        for (t, classes) in &self.cells {
            for (class, c) in classes {
                for (k, n) in &c.verdicts {
                    *verdicts.entry(*k).or_default() += n;
                }
                cells.insert(format!("{t}/{class}"), c.clone());
            }
        }
        Report {
            t_ulps_tolerance: self.t_ulps,
            claims: cells.values().map(|c: &Counts| c.claims).sum(),
            errors: self.errors,
            verdicts,
            cells,
            group_totals,
            shard: self.shard.map(|(k, n)| format!("{k}/{n}")),
            other_shards: self.shard.map(|_| self.other_shards),
            error: error.into_inner(),
            groups,
        }
    }

    /// Writes `report.json` (what `serde_json::to_string_pretty` writes
    /// for [`Summary::report`], byte for byte) with every hole, one at a
    /// time: memory does not grow with the holes. `head` is a report of
    /// this summary (its `groups` are not used).
    pub fn write_report_json(
        &self,
        head: &Report,
        w: &mut impl std::io::Write,
    ) -> std::io::Result<()> {
        let error = RefCell::new(head.error.clone());
        let (_, holes) = self.holes(&error);
        let bare = Report {
            error: error.borrow().clone(),
            ..head.shallow()
        };
        let text = serde_json::to_string_pretty(&bare).map_err(std::io::Error::other)?;
        let Some(start) = text.strip_suffix("{}\n}").filter(|_| !holes.is_empty()) else {
            return w.write_all(text.as_bytes());
        };
        w.write_all(start.as_bytes())?;
        w.write_all(b"{")?;
        for (k, &i) in holes.iter().enumerate() {
            let i = i as usize;
            let id =
                serde_json::to_string(&*self.groups.get(i).id).map_err(std::io::Error::other)?;
            let census = serde_json::to_string_pretty(&self.census_of(i, &error))
                .map_err(std::io::Error::other)?;
            let sep = if k == 0 { "\n" } else { ",\n" };
            write!(w, "{sep}    {id}: {}", census.replace('\n', "\n    "))?;
        }
        w.write_all(b"\n  }\n}")
    }
}

/// Adds a group's census to the totals.
fn count(totals: &mut GroupTotals, g: &GroupCensus) {
    totals.groups += 1;
    match (g.outcome, g.hole) {
        ("hole", Some(HoleKind::Crack)) => totals.cracks += 1,
        ("hole", Some(HoleKind::Graze)) => totals.grazes += 1,
        ("hole", None) => totals.holes_other += 1,
        ("miss", _) => totals.misses += 1,
        ("single", _) => totals.single += 1,
        _ => totals.multiple += 1,
    }
}

impl Report {
    /// What `--shard` judged, for the text and the Markdown.
    fn shard_line(&self, shard: &str) -> String {
        format!(
            "shard {shard}: the claims whose case index i has i % N == K; {} lines of the other shards read, not judged",
            self.other_shards.unwrap_or(0)
        )
    }

    /// The report as Markdown tables.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# rayproof judge\n\n{} claims judged, {} error rows; `t` within {} ulps counts as `within`.\n",
            self.claims, self.errors, self.t_ulps_tolerance
        );
        if let Some(shard) = &self.shard {
            let _ = writeln!(s, "{}\n", self.shard_line(shard));
        }
        s.push_str("| test | class | claims |");
        for v in Verdict::ALL {
            let _ = write!(s, " {} |", v.name());
        }
        s.push_str(" holes: cracks | holes: grazes | t within | max t ulps |\n|---|---|---:|");
        for _ in Verdict::ALL {
            s.push_str("---:|");
        }
        s.push_str("---:|---:|---:|---:|\n");
        for (key, c) in &self.cells {
            let (test, class) = key.split_once('/').unwrap_or((key, ""));
            let _ = write!(s, "| {test} | {class} | {} |", c.claims);
            for v in Verdict::ALL {
                let _ = write!(s, " {} |", c.verdicts.get(v.name()).copied().unwrap_or(0));
            }
            let timed: u64 = c.t_ulps_hist.iter().sum();
            let _ = writeln!(
                s,
                " {} | {} | {}/{} | {} |",
                c.cracks, c.grazes, c.t_within, timed, c.t_ulps_max
            );
        }
        let g = &self.group_totals;
        if g.groups > 0 {
            let _ = writeln!(
                s,
                "\n## Groups\n\n| groups | holes: cracks | holes: grazes | holes: other | single | multiple | neither |\n|---:|---:|---:|---:|---:|---:|---:|\n| {} | {} | {} | {} | {} | {} | {} |",
                g.groups, g.cracks, g.grazes, g.holes_other, g.single, g.multiple, g.misses
            );
            let holes: Vec<(&String, &GroupCensus)> = self
                .groups
                .iter()
                .filter(|(_, c)| c.outcome == "hole")
                .collect();
            if !holes.is_empty() {
                s.push_str("\nHoles (no member claimed, some hit exactly):\n\n");
                for (id, c) in holes.iter().take(50) {
                    let kind = c.hole.map_or("unclassed", |k| match k {
                        HoleKind::Crack => "crack",
                        HoleKind::Graze => "graze",
                    });
                    let _ = writeln!(
                        s,
                        "- `{id}`: {kind}, {} of {} members hit exactly",
                        c.exact_hits, c.members
                    );
                }
                // The report may hold the first holes only: the totals
                // count them all.
                let (all, shown) = (g.cracks + g.grazes + g.holes_other, holes.len().min(50));
                if all > shown as u64 {
                    let _ = writeln!(
                        s,
                        "- … and {} more (report.json lists all)",
                        all - shown as u64
                    );
                }
            }
        }
        s
    }

    /// The summary for standard error: the totals, then one line per
    /// test × class (claims and every verdict that occurs, holes as
    /// cracks and grazes), the `t` error histogram, and the groups.
    pub fn text(&self) -> String {
        let verdicts = |counts: &BTreeMap<&'static str, u64>| -> String {
            Verdict::ALL
                .iter()
                .filter_map(|v| {
                    let n = counts.get(v.name()).copied().unwrap_or(0);
                    (n > 0).then(|| format!("{n} {}", v.name()))
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut s = format!(
            "judged {} claims ({} error rows): {}",
            self.claims,
            self.errors,
            Verdict::ALL
                .iter()
                .map(|v| format!(
                    "{} {}",
                    self.verdicts.get(v.name()).copied().unwrap_or(0),
                    v.name()
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if let Some(shard) = &self.shard {
            let _ = write!(s, "\n{}", self.shard_line(shard));
        }
        if !self.cells.is_empty() {
            s.push_str("\nby test × class:");
            for (key, c) in &self.cells {
                let _ = write!(
                    s,
                    "\n  {key}: {} claims: {}",
                    c.claims,
                    verdicts(&c.verdicts)
                );
                if c.cracks + c.grazes > 0 {
                    let _ = write!(s, " (holes: {} cracks, {} grazes)", c.cracks, c.grazes);
                }
            }
            let mut hist = [0u64; 8];
            for c in self.cells.values() {
                for (h, n) in hist.iter_mut().zip(c.t_ulps_hist) {
                    *h += n;
                }
            }
            if hist.iter().sum::<u64>() > 0 {
                let mut labels: Vec<String> =
                    T_ULPS_BUCKETS.iter().map(|e| format!("<={e}")).collect();
                labels.push(format!(">{}", T_ULPS_BUCKETS[T_ULPS_BUCKETS.len() - 1]));
                let _ = write!(
                    s,
                    "\nt error of the correct claims, in ulps (within {}: {} of {}): {}",
                    self.t_ulps_tolerance,
                    self.cells.values().map(|c| c.t_within).sum::<u64>(),
                    hist.iter().sum::<u64>(),
                    labels
                        .iter()
                        .zip(hist)
                        .map(|(l, n)| format!("{l} {n}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
        }
        let g = &self.group_totals;
        if g.groups > 0 {
            let _ = write!(
                s,
                "\ngroups {}: holes {} ({} cracks, {} grazes, {} other), single {}, multiple {}, neither {}",
                g.groups,
                g.cracks + g.grazes + g.holes_other,
                g.cracks,
                g.grazes,
                g.holes_other,
                g.single,
                g.multiple,
                g.misses
            );
        }
        s
    }
}
