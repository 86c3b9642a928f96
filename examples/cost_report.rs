//! The accuracy–cost report: the bench table (ns/query and ratios) and the
//! frontier plot (SVG), from criterion's output of `benches/peers.rs` and
//! a campaign report. `scripts/cost-report.sh` runs it; see there.
//!
//! ```text
//! cargo run --release --example cost_report -- \
//!     --criterion target/criterion --campaign out/campaign/report.json \
//!     --summary docs/bench/estimates.json --table docs/bench/table.md --svg docs/frontier.svg
//! cargo run --release --features peers --example cost_report -- \
//!     --campaign out/campaign/report.json --measure-peers docs/bench/peers.json
//! cargo run --release --example cost_report -- --from-summary docs/bench/estimates.json \
//!     --campaign target/ci-campaign/report.json --peers docs/bench/peers.json --svg target/ci-frontier.svg
//! ```
//!
//! Every point of the plot is a form: x its ns/query on the hard inputs of
//! `benches/peers.rs` (log scale), y its share of wrong answers (false
//! hits, false misses, wrong winding numbers) on the campaign's hard
//! classes (every class but `random`), judged against the exact verdict
//! under the convention the form decides by (PNPOLY's tie rule
//! `right_up`, which the report's cells name). Exact forms sit at y = 0.
//!
//! The peers (parry3d's box and triangle ray casts, geo's point in
//! polygon) are points too, hollow: `--measure-peers` (with `--features
//! peers`) runs them on every case of the campaign's report of their tests
//! and judges each answer against the exact verdict under the peer's own
//! convention ([`PEERS`]: parry3d's closed interval `[0, max_toi]`, its
//! two-sided triangles; geo's nonzero rule and its answer `OnBoundary`),
//! into a file `--peers` reads. A peer with no measured accuracy is drawn
//! as a vertical line at its cost.
//!
//! Labels are placed so that none overlaps another, a marker or the
//! legend ([`place_labels`]); one moved away from its point has a leader
//! line to it.

use plotters::prelude::*;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Inputs per criterion iteration in `benches/peers.rs`.
const BATCH: f64 = 256.0;

/// The bench groups' tests, in table order, with the f32 form the ratios
/// are against and the peers (an f32 one, an exact one).
const GROUPS: [(&str, &str, &str, &str); 7] = [
    ("slab", "textbook", "parry3d", "orient2d_exact"),
    ("triangle", "barycentric", "parry3d", "orient3d_exact"),
    ("point", "crossing", "geo", "orient2d_exact"),
    ("ray_polygon", "textbook", "", "orient3d_exact"),
    ("sphere", "textbook", "", ""),
    ("plane", "textbook", "", ""),
    ("closest_hit", "moller_trumbore", "", ""),
];

/// The groups benched through the registry: named after their test, each
/// bench after its form (benches/peers.rs, `registry_benches`).
const REGISTRY_GROUPS: [&str; 3] = ["sphere", "plane", "closest_hit"];

/// What a bench measures: `(test, form)` of a campaign row, `Exact` (y =
/// 0), `Peer` (no campaign row), or `Skip` (not a decision: a certificate).
enum Kind {
    Row(&'static str, &'static str),
    Exact,
    Peer,
    Skip,
}

fn kind(group: &str, bench: &str) -> Kind {
    use Kind::*;
    match (group, bench) {
        (_, "robust" | "exact_stage" | "orient2d_exact" | "orient3d_exact") => Exact,
        (_, b) if b.starts_with("rug") => Exact,
        (_, b) if b.ends_with("certified") => Skip,
        (_, "parry3d" | "parry3d_f64" | "geo") => Peer,
        ("slab", "textbook") => Row("slab", "textbook"),
        ("slab", "textbook_f64") => Row("slab", "textbook_f64"),
        ("slab", "fast") => Row("slab", "fast"),
        ("slab", "pbrt") => Row("slab", "pbrt"),
        ("slab", "williams") => Row("slab", "williams"),
        ("triangle", "barycentric") => Row("barycentric", "textbook"),
        ("triangle", "barycentric_f64") => Row("barycentric", "textbook_f64"),
        ("triangle", "moller_trumbore") => Row("barycentric", "moller_trumbore"),
        ("triangle", "watertight") => Row("barycentric", "watertight"),
        ("triangle", "plucker") => Row("plucker", "textbook"),
        ("triangle", "plucker_f64") => Row("plucker", "textbook_f64"),
        ("point", "crossing") => Row("crossing", "textbook"),
        ("point", "crossing_f64") => Row("crossing", "textbook_f64"),
        ("point", "pnpoly") => Row("crossing", "pnpoly"),
        ("point", "winding") => Row("winding", "textbook"),
        ("point", "winding_f64") => Row("winding", "textbook_f64"),
        ("point", "angle_sum") => Row("winding", "angle_sum"),
        ("ray_polygon", "textbook") => Row("ray_polygon", "textbook"),
        (g, b) if REGISTRY_GROUPS.contains(&g) => {
            let test = rayproof::TEST_NAMES.iter().find(|t| **t == g);
            let form = rayproof::harness::campaign::test_forms(g)
                .into_iter()
                .find(|f| *f == b);
            match (test, form) {
                (Some(t), Some(f)) => Row(t, f),
                _ => Skip,
            }
        }
        _ => Skip,
    }
}

/// `group-mix` → bench → ns/query.
type Estimates = BTreeMap<String, BTreeMap<String, f64>>;

fn read_criterion(dir: &Path) -> Result<Estimates, String> {
    let mut out = Estimates::new();
    for (group, ..) in GROUPS {
        for mix in ["generic", "hard"] {
            let g = format!("{group}-{mix}");
            let gdir = dir.join(&g);
            let Ok(entries) = std::fs::read_dir(&gdir) else {
                return Err(format!(
                    "{} is missing: run `cargo bench --bench peers` first",
                    gdir.display()
                ));
            };
            for e in entries.flatten() {
                let bench = e.file_name().to_string_lossy().to_string();
                let est = e.path().join("new/estimates.json");
                let Ok(text) = std::fs::read_to_string(&est) else {
                    continue;
                };
                let v: Value =
                    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", est.display()))?;
                let ns = v["median"]["point_estimate"]
                    .as_f64()
                    .ok_or_else(|| format!("{}: no median", est.display()))?;
                out.entry(g.clone()).or_default().insert(bench, ns / BATCH);
            }
        }
    }
    Ok(out)
}

/// The kinds of wrong answer a cell counts: a campaign cell's three, and
/// a peer's `wrong_location` (a point on the boundary answered as inside
/// or outside, or the other way round).
const WRONG: [&str; 4] = ["false_hit", "false_miss", "wrong_winding", "wrong_location"];

/// Share of wrong answers of `test/form` on the hard classes, from the
/// `cells` of a campaign report (or of a peers file: the same keys).
fn wrong_share(campaign: &Value, test: &str, form: &str) -> Option<f64> {
    let cells = campaign["cells"].as_object()?;
    let (mut cases, mut wrong) = (0u64, 0u64);
    for (key, c) in cells {
        let mut parts = key.splitn(3, '/');
        let (t, f, class) = (parts.next()?, parts.next()?, parts.next()?);
        if t == test && f == form && class != "random" {
            cases += c["cases"].as_u64()?;
            wrong += WRONG
                .iter()
                .map(|k| c[k].as_u64().unwrap_or(0))
                .sum::<u64>();
        }
    }
    (cases > 0).then(|| wrong as f64 / cases as f64)
}

fn table(est: &Estimates) -> String {
    let mut s = String::new();
    for (group, base, peer, exact_peer) in GROUPS {
        let (Some(generic), Some(hard)) = (
            est.get(&format!("{group}-generic")),
            est.get(&format!("{group}-hard")),
        ) else {
            continue;
        };
        s.push_str(&format!(
            "\n**{group}** (ns/query; × {base}{}{})\n\n| form | generic | hard | generic × {base} | hard × {base} |{}{}\n|---|---:|---:|---:|---:|{}{}\n",
            if peer.is_empty() { String::new() } else { format!(", × {peer}") },
            if exact_peer.is_empty() { String::new() } else { format!(", × {exact_peer}") },
            if peer.is_empty() { "" } else { " generic × f32 peer |" },
            if exact_peer.is_empty() { "" } else { " hard × exact peer |" },
            if peer.is_empty() { "" } else { "---:|" },
            if exact_peer.is_empty() { "" } else { "---:|" },
        ));
        let ratio = |a: Option<&f64>, b: Option<&f64>| match (a, b) {
            (Some(a), Some(b)) if *b > 0.0 => format!("{:.2}", a / b),
            _ => "-".into(),
        };
        for (bench, g) in generic {
            let h = hard.get(bench);
            s.push_str(&format!(
                "| {bench} | {g:.1} | {} | {} | {} |",
                h.map_or("-".into(), |h| format!("{h:.1}")),
                ratio(Some(g), generic.get(base)),
                ratio(h, hard.get(base)),
            ));
            if !peer.is_empty() {
                s.push_str(&format!(" {} |", ratio(Some(g), generic.get(peer))));
            }
            if !exact_peer.is_empty() {
                s.push_str(&format!(" {} |", ratio(h, hard.get(exact_peer))));
            }
            s.push('\n');
        }
    }
    s
}

/// The peers whose accuracy is measured on the campaign's own cases
/// (`--measure-peers`, with `--features peers`): bench group, bench, the
/// campaign test whose cases they answer, and the convention they decide
/// by, which they are judged under (against the exact verdict under it).
const PEERS: [(&str, &str, &str, &str); 5] = [
    (
        "slab",
        "parry3d",
        "slab",
        "a solid box, the closed interval [0, max_toi]",
    ),
    (
        "slab",
        "parry3d_f64",
        "slab",
        "a solid box, the closed interval [0, max_toi], in f64",
    ),
    (
        "triangle",
        "parry3d",
        "barycentric",
        "two-sided, the closed interval [0, max_toi]",
    ),
    (
        "triangle",
        "parry3d_f64",
        "barycentric",
        "two-sided, the closed interval [0, max_toi], in f64",
    ),
    (
        "point",
        "geo",
        "crossing",
        "the nonzero winding rule, a point on the boundary answered as on_boundary",
    ),
];

/// A plotted point: a form of the registry, an exact form (y = 0), or a
/// peer crate whose accuracy was measured on the campaign's cases.
#[derive(Debug, Clone, PartialEq)]
struct Point {
    /// `test form` (`group bench` for exact forms and peers): what the
    /// registry check looks for.
    key: String,
    /// What the plot writes beside it: the key, and the convention the
    /// form is judged under where it has one of its own.
    label: String,
    /// The bench group (its colour).
    group: usize,
    /// ns/query on the hard inputs.
    ns: f64,
    /// Share of wrong answers on the campaign's hard classes.
    wrong: f64,
    /// A peer crate (drawn hollow), not one of rayproof's forms.
    peer: bool,
}

/// The tie rule a campaign cell of `test/form` names (the form's own,
/// where it is not the default one).
fn tie_of(campaign: &Value, test: &str, form: &str) -> Option<String> {
    let prefix = format!("{test}/{form}/");
    campaign["cells"]
        .as_object()?
        .iter()
        .find(|(k, _)| k.starts_with(&prefix))
        .and_then(|(_, c)| c["tie"].as_str().map(String::from))
}

/// Every plotted point, and the peers with no measured accuracy (label,
/// ns: drawn as vertical lines). `peers`: a file `--measure-peers` wrote.
fn points(
    est: &Estimates,
    campaign: &Value,
    peers: Option<&Value>,
) -> (Vec<Point>, Vec<(String, f64)>) {
    let mut pts = Vec::new();
    let mut lines = Vec::new();
    for (gi, (group, ..)) in GROUPS.iter().enumerate() {
        let Some(hard) = est.get(&format!("{group}-hard")) else {
            continue;
        };
        for (bench, &ns) in hard {
            let point = |key: String, label: String, wrong: f64, peer: bool| Point {
                key,
                label,
                group: gi,
                ns,
                wrong,
                peer,
            };
            match kind(group, bench) {
                Kind::Row(test, form) => {
                    if let Some(w) = wrong_share(campaign, test, form) {
                        let key = format!("{test} {form}");
                        let label = match tie_of(campaign, test, form) {
                            Some(t) => format!("{key} (tie {t})"),
                            None => key.clone(),
                        };
                        pts.push(point(key, label, w, false));
                    }
                }
                Kind::Exact => {
                    let key = format!("{group} {bench}");
                    pts.push(point(key.clone(), key, 0.0, false));
                }
                Kind::Peer => {
                    let key = format!("{group} {bench}");
                    match peers.and_then(|p| wrong_share(p, group, bench)) {
                        Some(w) => pts.push(point(key.clone(), key, w, true)),
                        None => lines.push((key, ns)),
                    }
                }
                Kind::Skip => {}
            }
        }
    }
    (pts, lines)
}

/// A box in pixels: left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    /// The `w` × `h` box centred on `p`.
    fn around(p: (f64, f64), w: f64, h: f64) -> Rect {
        Rect {
            x: p.0 - w / 2.0,
            y: p.1 - h / 2.0,
            w,
            h,
        }
    }

    /// Whether the two boxes share any area (touching edges do not).
    fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }

    /// Whether the box lies wholly in `area`.
    fn within(&self, area: &Rect) -> bool {
        self.x >= area.x
            && self.y >= area.y
            && self.x + self.w <= area.x + area.w
            && self.y + self.h <= area.y + area.h
    }

    /// The point of the box nearest to `p`.
    fn nearest(&self, p: (f64, f64)) -> (f64, f64) {
        (
            p.0.clamp(self.x, self.x + self.w),
            p.1.clamp(self.y, self.y + self.h),
        )
    }

    /// How far the box is from `p` (0 when it holds `p`).
    fn distance(&self, p: (f64, f64)) -> f64 {
        let q = self.nearest(p);
        (q.0 - p.0).hypot(q.1 - p.1)
    }
}

/// The grid step of the label search, in pixels.
const STEP: f64 = 2.0;
/// What a leader line across a label, a marker or another leader line
/// costs a label's place, in pixels of distance from its point.
const CROSSING: f64 = 120.0;

/// Whether the segment `a`–`b` passes through the inside of `r` (Liang–
/// Barsky clipping; touching its edge does not count).
fn segment_hits(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x),
        (dx, r.x + r.w - a.0),
        (-dy, a.1 - r.y),
        (dy, r.y + r.h - a.1),
    ] {
        if p == 0.0 {
            if q <= 0.0 {
                return false;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    t0 < t1
}

/// Whether the segments `a`–`b` and `c`–`d` cross at a point inside both.
fn segments_cross(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let side = |p: (f64, f64), q: (f64, f64), r: (f64, f64)| {
        ((q.0 - p.0) * (r.1 - p.1) - (q.1 - p.1) * (r.0 - p.0)).signum()
    };
    side(a, b, c) * side(a, b, d) < 0.0 && side(c, d, a) * side(c, d, b) < 0.0
}

/// The leader line of a label at `r` for its point `p`: from the point to
/// the nearest point of the label, when that is farther than `from`.
fn leader(p: (f64, f64), r: &Rect, from: f64) -> Option<((f64, f64), (f64, f64))> {
    (r.distance(p) > from).then(|| (p, r.nearest(p)))
}

/// Places a label of size `sizes[i]` (width, height) beside each point
/// `anchors[i]`, greedily in the order given: each at the position nearest
/// its point (on a grid of [`STEP`] pixels around it, at most `reach`
/// pixels away) that lies in `area` and overlaps neither a label placed
/// before it nor an obstacle (the points' markers, the legend). A label
/// farther than `leader_from` from its point gets a leader line
/// ([`leader`]); each leader line across a label, another leader line or
/// another point's marker (or a label across a leader line placed before
/// it) counts as [`CROSSING`] pixels more distance, so that they are few.
/// At equal distance a label right of its point is preferred, then one
/// above it. `None` where no position within `reach` is free.
fn place_labels(
    anchors: &[(f64, f64)],
    sizes: &[(f64, f64)],
    obstacles: &[Rect],
    area: Rect,
    reach: f64,
    leader_from: f64,
) -> Vec<Option<Rect>> {
    let mut placed: Vec<Rect> = Vec::new();
    let mut leaders: Vec<((f64, f64), (f64, f64))> = Vec::new();
    let mut out = Vec::with_capacity(anchors.len());
    for (&p, &(w, h)) in anchors.iter().zip(sizes) {
        let kx = ((reach + w / 2.0) / STEP).ceil() as i64;
        let ky = ((reach + h / 2.0) / STEP).ceil() as i64;
        let mut candidates: Vec<(f64, Rect)> = Vec::new();
        for i in -kx..=kx {
            for j in -ky..=ky {
                let r = Rect::around((p.0 + i as f64 * STEP, p.1 + j as f64 * STEP), w, h);
                let d = r.distance(p);
                if d > reach || !r.within(&area) {
                    continue;
                }
                // Small preferences, far below a grid step: right of the
                // point, then above it.
                let off_level = if r.y > p.1 || r.y + h < p.1 { 0.1 } else { 0.0 };
                let not_right = if r.x < p.0 { 0.1 } else { 0.0 };
                let left = if r.x + w / 2.0 < p.0 { 0.1 } else { 0.0 };
                let below = if r.y + h / 2.0 > p.1 { 0.05 } else { 0.0 };
                candidates.push((d + off_level + not_right + left + below, r));
            }
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        // A leader line across a label, a marker or another leader costs
        // as much as moving the label CROSSING pixels farther.
        let crossings = |r: &Rect| {
            let through = leaders
                .iter()
                .filter(|&&(a, b)| segment_hits(a, b, r))
                .count();
            through
                + leader(p, r, leader_from).map_or(0, |(a, b)| {
                    placed.iter().filter(|o| segment_hits(a, b, o)).count()
                        + leaders
                            .iter()
                            .filter(|&&(c, d)| segments_cross(a, b, c, d))
                            .count()
                        + obstacles
                            .iter()
                            .filter(|o| o.distance(p) > 0.0 && segment_hits(a, b, o))
                            .count()
                })
        };
        let mut spot: Option<(f64, Rect)> = None;
        for (d, r) in candidates {
            if spot.is_some_and(|(best, _)| d >= best) {
                break;
            }
            if obstacles.iter().chain(&placed).any(|o| o.overlaps(&r)) {
                continue;
            }
            let cost = d + CROSSING * crossings(&r) as f64;
            if spot.is_none_or(|(best, _)| cost < best) {
                spot = Some((cost, r));
            }
        }
        let spot = spot.map(|(_, r)| r);
        if let Some(r) = spot {
            placed.push(r);
            leaders.extend(leader(p, &r, leader_from));
        }
        out.push(spot);
    }
    out
}

/// The font size of the point labels (plotters writes 1/1.24 of it as
/// the SVG font-size).
const LABEL_FONT: f64 = 12.0;

/// A generous estimate of a label's box in pixels (sans-serif glyphs
/// average under 0.6 em; plus a pixel of padding each side).
fn label_size(text: &str) -> (f64, f64) {
    let em = LABEL_FONT / 1.24;
    (text.chars().count() as f64 * 0.62 * em + 2.0, em * 1.3)
}

/// The radius of a point's marker, in pixels.
const MARKER: i32 = 5;
/// A label farther than this from its point (in pixels) has a leader line.
const LEADER_FROM: f64 = 10.0;

fn plot(
    path: &PathBuf,
    est: &Estimates,
    campaign: &Value,
    peers: Option<&Value>,
) -> Result<usize, Box<dyn std::error::Error>> {
    let (pts, lines) = points(est, campaign, peers);
    let colours = [
        RGBColor(0x1f, 0x77, 0xb4),
        RGBColor(0xd6, 0x27, 0x28),
        RGBColor(0x2c, 0xa0, 0x2c),
        RGBColor(0x94, 0x67, 0xbd),
        RGBColor(0x8c, 0x56, 0x4b),
        RGBColor(0xe3, 0x77, 0xc2),
        RGBColor(0x17, 0xbe, 0xcf),
    ];
    let all_ns = || pts.iter().map(|p| p.ns).chain(lines.iter().map(|l| l.1));
    let xmax = all_ns().fold(1.0f64, f64::max) * 2.0;
    let xmin = all_ns().fold(f64::INFINITY, f64::min) / 2.0;
    let ymax = pts.iter().map(|p| p.wrong).fold(0.0f64, f64::max).max(0.01) * 1.1;
    let root = SVGBackend::new(path, (1200, 940)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, note) = root.split_vertically(866);
    let mut chart = ChartBuilder::on(&top)
        .caption(
            "What accuracy costs: every form, hard inputs",
            ("sans-serif", 22),
        )
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d((xmin..xmax).log_scale(), -ymax * 0.1..ymax)?;
    chart
        .configure_mesh()
        .x_desc("ns per query (log; benches/peers.rs, hard inputs)")
        .y_desc("share of wrong answers on the campaign's hard classes")
        .y_label_formatter(&|y| format!("{:.0}%", y * 100.0))
        .draw()?;
    for (_, ns) in &lines {
        chart.draw_series(LineSeries::new(
            [(*ns, 0.0), (*ns, ymax * 0.95)],
            BLACK.mix(0.25),
        ))?;
    }
    for p in &pts {
        let c = colours[p.group];
        if p.peer {
            let (x, y) = chart.backend_coord(&(p.ns, p.wrong));
            root.draw(&Rectangle::new(
                [(x - MARKER, y - MARKER), (x + MARKER, y + MARKER)],
                c.stroke_width(2),
            ))?;
        } else {
            chart.draw_series([Circle::new((p.ns, p.wrong), MARKER, c.filled())])?;
        }
    }

    // The legend: one entry per group, then the two kinds of marker.
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let entries: Vec<(String, Option<usize>, bool)> = GROUPS
        .iter()
        .enumerate()
        .map(|(gi, g)| (g.0.to_string(), Some(gi), false))
        .chain([
            ("a rayproof form".to_string(), None, false),
            (
                "a peer crate, judged under its own convention".to_string(),
                None,
                true,
            ),
        ])
        .collect();
    let row = 18;
    let legend = Rect {
        x: f64::from(xr.end - 16 - 340),
        y: f64::from(yr.start + 10),
        w: 340.0,
        h: f64::from(row * entries.len() as i32 + 10),
    };
    let (lx, ly) = (legend.x as i32, legend.y as i32);
    root.draw(&Rectangle::new(
        [(lx, ly), (lx + legend.w as i32, ly + legend.h as i32)],
        WHITE.mix(0.9).filled(),
    ))?;
    root.draw(&Rectangle::new(
        [(lx, ly), (lx + legend.w as i32, ly + legend.h as i32)],
        BLACK.stroke_width(1),
    ))?;
    for (k, (text, group, peer)) in entries.iter().enumerate() {
        let (cx, cy) = (lx + 16, ly + 14 + row * k as i32);
        let c = group.map_or(RGBColor(0x55, 0x55, 0x55), |g| colours[g]);
        if *peer {
            root.draw(&Rectangle::new(
                [(cx - MARKER, cy - MARKER), (cx + MARKER, cy + MARKER)],
                c.stroke_width(2),
            ))?;
        } else {
            root.draw(&Circle::new((cx, cy), MARKER, c.filled()))?;
        }
        root.draw(&Text::new(
            text.clone(),
            (cx + 14, cy - 7),
            ("sans-serif", 14).into_font().color(&BLACK),
        ))?;
    }

    // The labels: placed so that none overlaps another, a marker or the
    // legend; one moved away from its point gets a leader line.
    let anchors: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            let (x, y) = chart.backend_coord(&(p.ns, p.wrong));
            (f64::from(x), f64::from(y))
        })
        .chain(lines.iter().map(|(_, ns)| {
            let (x, y) = chart.backend_coord(&(*ns, ymax * 0.95));
            (f64::from(x), f64::from(y))
        }))
        .collect();
    let texts: Vec<&str> = pts
        .iter()
        .map(|p| p.label.as_str())
        .chain(lines.iter().map(|l| l.0.as_str()))
        .collect();
    let sizes: Vec<(f64, f64)> = texts.iter().map(|t| label_size(t)).collect();
    let m = f64::from(MARKER) + 1.5;
    let mut obstacles: Vec<Rect> = anchors[..pts.len()]
        .iter()
        .map(|&a| Rect::around(a, 2.0 * m, 2.0 * m))
        .collect();
    obstacles.push(legend);
    let area = Rect {
        x: f64::from(xr.start),
        y: f64::from(yr.start),
        w: f64::from(xr.end - xr.start),
        h: f64::from(yr.end - yr.start),
    };
    // The crowded points first, so that their labels get the nearest
    // free places; then left to right.
    let crowd = |a: (f64, f64)| {
        anchors
            .iter()
            .filter(|b| (a.0 - b.0).hypot(a.1 - b.1) < 60.0)
            .count()
    };
    let mut order: Vec<usize> = (0..anchors.len()).collect();
    order.sort_by(|&i, &j| {
        crowd(anchors[j])
            .cmp(&crowd(anchors[i]))
            .then(anchors[i].0.total_cmp(&anchors[j].0))
    });
    let pick = |v: &[(f64, f64)]| order.iter().map(|&k| v[k]).collect::<Vec<_>>();
    let placed = place_labels(
        &pick(&anchors),
        &pick(&sizes),
        &obstacles,
        area,
        320.0,
        LEADER_FROM,
    );
    let mut spots = vec![None; anchors.len()];
    for (&k, r) in order.iter().zip(placed) {
        spots[k] = r;
    }
    let colour_of = |k: usize| pts.get(k).map_or(BLACK, |p| colours[p.group]);
    for (k, spot) in spots.iter().enumerate() {
        let r = spot.ok_or_else(|| format!("no room for the label {:?}", texts[k]))?;
        let a = anchors[k];
        if let Some((_, q)) = leader(a, &r, LEADER_FROM) {
            root.draw(&PathElement::new(
                [
                    (a.0 as i32, a.1 as i32),
                    (q.0.round() as i32, q.1.round() as i32),
                ],
                colour_of(k).mix(0.6).stroke_width(1),
            ))?;
        }
        root.draw(&Text::new(
            texts[k].to_string(),
            ((r.x + 1.0).round() as i32, (r.y + 1.0).round() as i32),
            ("sans-serif", LABEL_FONT).into_font().color(&colour_of(k)),
        ))?;
    }

    // What the peers and the forms with a rule of their own are judged under.
    let mut note_lines = vec![
        "Every point is judged against the exact verdict under the convention it decides by."
            .to_string(),
    ];
    if pts.iter().any(|p| p.label.contains("(tie right_up)")) {
        note_lines.push(
            "(tie right_up): a point on an edge or level with a vertex counts as nudged right and up, as PNPOLY decides it."
                .into(),
        );
    }
    let mut said: Vec<String> = Vec::new();
    for (group, bench, _, convention) in PEERS {
        if pts
            .iter()
            .any(|p| p.peer && p.key == format!("{group} {bench}"))
        {
            said.push(format!("{group} {bench}: {convention}"));
        }
    }
    for (k, pair) in said.chunks(2).enumerate() {
        let head = if k == 0 {
            "Peers (hollow squares): "
        } else {
            "    "
        };
        note_lines.push(format!("{head}{}.", pair.join("; ")));
    }
    if !lines.is_empty() {
        note_lines.push(
            "Vertical lines: peers whose accuracy was not measured (their cost only).".into(),
        );
    }
    for (k, l) in note_lines.iter().enumerate() {
        note.draw(&Text::new(
            l.clone(),
            (16, 2 + 13 * k as i32),
            ("sans-serif", 13).into_font().color(&BLACK),
        ))?;
    }
    root.present()?;
    Ok(pts.len())
}

/// Measuring the peers' accuracy on the campaign's cases (needs the peer
/// crates: `--features peers`).
#[cfg(feature = "peers")]
mod measure {
    use glam::Vec3;
    use parry3d::query::RayCast;
    use parry3d_f64::query::RayCast as RayCast64;
    use rayproof::Query;
    use rayproof::query::Location;

    /// A peer's answer to one query, against the exact verdict under the
    /// peer's own convention.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Judged {
        /// The same answer.
        Agree,
        /// The peer hits (is inside), exact misses (is outside).
        FalseHit,
        /// The peer misses, exact hits.
        FalseMiss,
        /// One says on the boundary, the other does not.
        WrongLocation,
        /// The peer cannot state the query (a ray interval that does not
        /// start at 0, where parry3d's starts).
        Skipped,
    }

    fn judged(peer: bool, exact: bool) -> Judged {
        match (peer, exact) {
            (a, b) if a == b => Judged::Agree,
            (true, false) => Judged::FalseHit,
            _ => Judged::FalseMiss,
        }
    }

    fn pv(v: Vec3) -> parry3d::math::Vector {
        parry3d::math::Vector::new(v.x, v.y, v.z)
    }

    fn pv64(v: Vec3) -> parry3d_f64::math::Vector {
        parry3d_f64::math::Vector::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
    }

    /// Peer `bench`'s answer to `q`, judged (see [`Judged`]); `None`
    /// when `bench` does not answer this test.
    pub fn judge(bench: &str, q: &Query) -> Option<Judged> {
        let exact = || q.robust().hit;
        Some(match (bench, q) {
            ("parry3d" | "parry3d_f64", Query::Slab(i)) => {
                if i.interval.tmin() != 0.0 {
                    return Some(Judged::Skipped);
                }
                let (o, d, lo, hi) = (i.ray.origin(), i.ray.dir(), i.aabb.min(), i.aabb.max());
                let tmax = i.interval.tmax();
                let hit = if bench == "parry3d" {
                    parry3d::bounding_volume::Aabb::new(pv(lo), pv(hi))
                        .cast_local_ray(&parry3d::query::Ray::new(pv(o), pv(d)), tmax, true)
                        .is_some()
                } else {
                    parry3d_f64::bounding_volume::Aabb::new(pv64(lo), pv64(hi))
                        .cast_local_ray(
                            &parry3d_f64::query::Ray::new(pv64(o), pv64(d)),
                            f64::from(tmax),
                            true,
                        )
                        .is_some()
                };
                judged(hit, exact())
            }
            ("parry3d" | "parry3d_f64", Query::Barycentric(i)) => {
                if i.interval.tmin() != 0.0 {
                    return Some(Judged::Skipped);
                }
                let (o, d) = (i.ray.origin(), i.ray.dir());
                let [a, b, c] = i.triangle.vertices();
                let tmax = i.interval.tmax();
                let hit = if bench == "parry3d" {
                    parry3d::shape::Triangle::new(pv(a), pv(b), pv(c))
                        .cast_local_ray(&parry3d::query::Ray::new(pv(o), pv(d)), tmax, true)
                        .is_some()
                } else {
                    parry3d_f64::shape::Triangle::new(pv64(a), pv64(b), pv64(c))
                        .cast_local_ray(
                            &parry3d_f64::query::Ray::new(pv64(o), pv64(d)),
                            f64::from(tmax),
                            true,
                        )
                        .is_some()
                };
                judged(hit, exact())
            }
            ("geo", Query::Crossing(i)) => {
                use geo::coordinate_position::CoordPos;
                use geo::{Coord, CoordinatePosition, LineString, Polygon};
                let ring: Vec<(f32, f32)> =
                    i.polygon().vertices().iter().map(|v| (v.x, v.y)).collect();
                let got =
                    Polygon::new(LineString::from(ring), vec![]).coordinate_position(&Coord {
                        x: i.point().x,
                        y: i.point().y,
                    });
                // geo decides by the nonzero rule, the boundary apart: the
                // exact verdict under it is the winding test's.
                let w = rayproof::query::winding::robust(i);
                match (got, w.location) {
                    (CoordPos::OnBoundary, Some(Location::Boundary)) => Judged::Agree,
                    (CoordPos::OnBoundary, _) | (_, Some(Location::Boundary)) => {
                        Judged::WrongLocation
                    }
                    (got, _) => judged(got == CoordPos::Inside, w.hit),
                }
            }
            _ => return None,
        })
    }
}

/// The peers' accuracy on the cases of `campaign` (an unsharded report):
/// every query of every case it ran of the peers' tests, regenerated from
/// its seed, answered by each peer and judged under the peer's convention.
#[cfg(feature = "peers")]
fn measure_peers(campaign: &Value) -> Result<Value, String> {
    use measure::Judged;
    use rayon::prelude::*;
    use rayproof::harness::generate;
    if campaign["shards"] != serde_json::json!(["0/1"]) || campaign["truncated"] != false {
        return Err("--measure-peers needs a whole, unsharded campaign report".into());
    }
    let seed = campaign["seed"].as_u64().ok_or("the report has no seed")?;
    let mut tests: Vec<&str> = PEERS.iter().map(|p| p.2).collect();
    tests.dedup();
    let mut cases_run = serde_json::Map::new();
    let mut cells = serde_json::Map::new();
    for test in tests {
        let peers: Vec<_> = PEERS.iter().filter(|p| p.2 == test).collect();
        let classes: Vec<(&str, u64)> = generate::class_names(test)
            .into_iter()
            .filter_map(|c| Some((c, campaign["cases_run"][format!("{test}/{c}")].as_u64()?)))
            .collect();
        let counts: Vec<Vec<[u64; 6]>> = classes
            .par_iter()
            .map(|&(class, n)| {
                let mut per_peer = vec![[0u64; 6]; peers.len()];
                for index in 0..n {
                    let Some(g) = generate::generate(test, class, seed, index) else {
                        continue;
                    };
                    for q in &g.queries {
                        for (k, p) in peers.iter().enumerate() {
                            let j = judge_index(measure::judge(p.1, q).expect("a peer's test"));
                            per_peer[k][j] += 1;
                        }
                    }
                }
                per_peer
            })
            .collect();
        for (&(class, n), per_peer) in classes.iter().zip(counts) {
            cases_run.insert(format!("{test}/{class}"), n.into());
            for (p, c) in peers.iter().zip(per_peer) {
                let [agree, false_hit, false_miss, wrong_location, skipped, _] = c;
                cells.insert(
                    format!("{}/{}/{class}", p.0, p.1),
                    serde_json::json!({
                        "cases": agree + false_hit + false_miss + wrong_location,
                        "agree": agree,
                        "false_hit": false_hit,
                        "false_miss": false_miss,
                        "wrong_location": wrong_location,
                        "skipped": skipped,
                    }),
                );
            }
        }
        fn judge_index(j: Judged) -> usize {
            match j {
                Judged::Agree => 0,
                Judged::FalseHit => 1,
                Judged::FalseMiss => 2,
                Judged::WrongLocation => 3,
                Judged::Skipped => 4,
            }
        }
    }
    let peers: serde_json::Map<String, Value> = PEERS
        .iter()
        .map(|(g, b, t, c)| {
            (
                format!("{g}/{b}"),
                serde_json::json!({"cases_of": t, "judged_under": c}),
            )
        })
        .collect();
    Ok(serde_json::json!({
        "about": "The peers' answers on the campaign's cases (examples/cost_report.rs --measure-peers), each judged against the exact verdict under the peer's own convention; cells keyed bench group/peer/class, `cases` the queries judged, `skipped` those the peer cannot state.",
        "seed": seed,
        "cases_run": cases_run,
        "peers": peers,
        "cells": cells,
    }))
}

/// Whether a peers file was measured on the cases of `campaign`: the same
/// seed and the same cases run for every test × class it measured.
fn same_cases(peers: &Value, campaign: &Value) -> Result<(), String> {
    if peers["seed"] != campaign["seed"] {
        return Err(format!(
            "measured with seed {}, the campaign has seed {}",
            peers["seed"], campaign["seed"]
        ));
    }
    for (key, n) in peers["cases_run"].as_object().ok_or("no cases_run")? {
        if campaign["cases_run"][key] != *n {
            return Err(format!(
                "measured on {n} cases of {key}, the campaign ran {}",
                campaign["cases_run"][key]
            ));
        }
    }
    Ok(())
}

fn main() {
    let mut criterion = PathBuf::from("target/criterion");
    let mut from_summary: Option<PathBuf> = None;
    let mut campaign: Option<PathBuf> = None;
    let mut peers: Option<PathBuf> = None;
    let mut measure_peers_out: Option<PathBuf> = None;
    let (mut summary, mut table_out, mut svg): (Option<PathBuf>, Option<PathBuf>, Option<PathBuf>) =
        (None, None, None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || {
            PathBuf::from(
                args.next()
                    .unwrap_or_else(|| die(&format!("{a} needs a value"))),
            )
        };
        match a.as_str() {
            "--criterion" => criterion = val(),
            "--from-summary" => from_summary = Some(val()),
            "--campaign" => campaign = Some(val()),
            "--peers" => peers = Some(val()),
            "--measure-peers" => measure_peers_out = Some(val()),
            "--summary" => summary = Some(val()),
            "--table" => table_out = Some(val()),
            "--svg" => svg = Some(val()),
            "-h" | "--help" => {
                println!("see the doc at the top of examples/cost_report.rs");
                return;
            }
            other => die(&format!("unknown argument {other}")),
        }
    }
    let read_json = |p: &Path| -> Value {
        serde_json::from_str(
            &std::fs::read_to_string(p).unwrap_or_else(|e| die(&format!("{}: {e}", p.display()))),
        )
        .unwrap_or_else(|e| die(&format!("{}: {e}", p.display())))
    };
    if let Some(out) = &measure_peers_out {
        let c = campaign
            .as_deref()
            .unwrap_or_else(|| die("--measure-peers needs --campaign REPORT.json"));
        #[cfg(feature = "peers")]
        {
            let v = measure_peers(&read_json(c)).unwrap_or_else(|e| die(&e));
            std::fs::write(out, serde_json::to_string_pretty(&v).expect("json") + "\n")
                .unwrap_or_else(|e| die(&format!("{}: {e}", out.display())));
            eprintln!("wrote {}", out.display());
            if svg.is_none() && summary.is_none() && table_out.is_none() {
                return;
            }
        }
        #[cfg(not(feature = "peers"))]
        die(&format!(
            "--measure-peers {} (on {}) needs the peer crates: build with --features peers",
            out.display(),
            c.display()
        ));
    }
    let est: Estimates = match &from_summary {
        Some(p) => {
            let v: Value = serde_json::from_str(
                &std::fs::read_to_string(p)
                    .unwrap_or_else(|e| die(&format!("{}: {e}", p.display()))),
            )
            .unwrap_or_else(|e| die(&format!("{}: {e}", p.display())));
            serde_json::from_value(v["ns_per_query"].clone())
                .unwrap_or_else(|e| die(&format!("{}: {e}", p.display())))
        }
        None => read_criterion(&criterion).unwrap_or_else(|e| die(&e)),
    };
    let t = table(&est);
    println!("{t}");
    if let Some(p) = &summary {
        let v = serde_json::json!({
            "machine": std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|c| c.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())),
            "cores": std::thread::available_parallelism().map_or(1, |n| n.get()),
            "profile": "bench (release, codegen-units = 1)",
            "ns_per_query": est,
        });
        std::fs::write(p, serde_json::to_string_pretty(&v).expect("json") + "\n")
            .unwrap_or_else(|e| die(&format!("{}: {e}", p.display())));
    }
    if let Some(p) = &table_out {
        std::fs::write(p, &t).unwrap_or_else(|e| die(&format!("{}: {e}", p.display())));
    }
    if let Some(p) = &svg {
        let c = campaign
            .as_deref()
            .unwrap_or_else(|| die("--svg needs --campaign REPORT.json"));
        let v = read_json(c);
        let peers_v = peers.as_deref().map(|p| {
            let pv = read_json(p);
            same_cases(&pv, &v).unwrap_or_else(|e| {
                die(&format!(
                    "{} was not measured on the cases of {}: {e} (scripts/cost-report.sh --picture measures it again)",
                    p.display(),
                    c.display()
                ))
            });
            pv
        });
        // Every form of the registry must have its point: a new form
        // without a bench row fails here instead of silently missing.
        let (pts, _) = points(&est, &v, peers_v.as_ref());
        for test in rayproof::TEST_NAMES {
            if let Some(g) = rayproof::harness::generate::generate(test, "random", 1, 0) {
                for f in g.queries[0].run_forms() {
                    let label = format!("{test} {}", f.form);
                    if !pts.iter().any(|p| p.key == label) {
                        die(&format!(
                            "the form {label} has no point: add it to benches/peers.rs and to kind() in examples/cost_report.rs"
                        ));
                    }
                }
            }
        }
        let n = plot(p, &est, &v, peers_v.as_ref())
            .unwrap_or_else(|e| die(&format!("{}: {e}", p.display())));
        eprintln!("wrote {} ({n} forms)", p.display());
    }
}

fn die(msg: &str) -> ! {
    eprintln!("cost_report: {msg}");
    std::process::exit(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Places the labels and checks that every one is placed, in the area,
    /// over no obstacle and no other label; returns them.
    fn check(
        anchors: &[(f64, f64)],
        sizes: &[(f64, f64)],
        obstacles: &[Rect],
        area: Rect,
    ) -> Vec<Rect> {
        let spots = place_labels(anchors, sizes, obstacles, area, 400.0, LEADER_FROM);
        let placed: Vec<Rect> = spots
            .iter()
            .enumerate()
            .map(|(k, s)| s.unwrap_or_else(|| panic!("label {k} not placed")))
            .collect();
        for (k, r) in placed.iter().enumerate() {
            assert!(r.within(&area), "label {k} {r:?} leaves {area:?}");
            assert_eq!((r.w, r.h), sizes[k], "label {k} changed size");
            for o in obstacles {
                assert!(!r.overlaps(o), "label {k} {r:?} covers obstacle {o:?}");
            }
            for (j, q) in placed.iter().enumerate().skip(k + 1) {
                assert!(!r.overlaps(q), "labels {k} {r:?} and {j} {q:?} overlap");
            }
        }
        placed
    }

    #[test]
    fn segments_and_boxes_meet_as_drawn() {
        let r = Rect {
            x: 10.0,
            y: 10.0,
            w: 20.0,
            h: 10.0,
        };
        assert!(segment_hits((0.0, 15.0), (40.0, 15.0), &r));
        assert!(segment_hits((20.0, 0.0), (20.0, 12.0), &r));
        assert!(!segment_hits((0.0, 0.0), (40.0, 5.0), &r));
        assert!(
            !segment_hits((0.0, 10.0), (40.0, 10.0), &r),
            "along its edge"
        );
        assert!(
            !segment_hits((0.0, 15.0), (10.0, 15.0), &r),
            "ending on its edge"
        );
        assert!(segments_cross(
            (0.0, 0.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (10.0, 0.0)
        ));
        assert!(!segments_cross(
            (0.0, 0.0),
            (10.0, 10.0),
            (20.0, 0.0),
            (30.0, 10.0)
        ));
        assert!(
            !segments_cross((0.0, 0.0), (10.0, 0.0), (10.0, 0.0), (10.0, 10.0)),
            "sharing an end"
        );
    }

    #[test]
    fn labels_of_a_dense_cluster_overlap_nothing() {
        // 40 points within 30 px, as the exact forms crowd the 0 % line.
        let anchors: Vec<(f64, f64)> = (0..40)
            .map(|k| {
                (
                    300.0 + f64::from(k % 8) * 4.0,
                    500.0 - f64::from(k / 8) * 6.0,
                )
            })
            .collect();
        let sizes: Vec<(f64, f64)> = (0..40).map(|k| (60.0 + f64::from(k) * 3.0, 12.0)).collect();
        let markers: Vec<Rect> = anchors
            .iter()
            .map(|&a| Rect::around(a, 13.0, 13.0))
            .collect();
        let area = Rect {
            x: 80.0,
            y: 40.0,
            w: 900.0,
            h: 480.0,
        };
        check(&anchors, &sizes, &markers, area);
    }

    #[test]
    fn labels_avoid_the_legend_and_stay_in_the_area() {
        let anchors = [(890.0, 60.0), (895.0, 62.0), (20.0, 20.0)];
        let sizes = [(120.0, 12.0), (150.0, 12.0), (100.0, 12.0)];
        let legend = Rect {
            x: 700.0,
            y: 45.0,
            w: 290.0,
            h: 170.0,
        };
        let area = Rect {
            x: 0.0,
            y: 0.0,
            w: 1000.0,
            h: 700.0,
        };
        check(&anchors, &sizes, &[legend], area);
    }

    #[test]
    fn a_lone_label_sits_just_right_of_its_point() {
        let p = (200.0, 200.0);
        let marker = Rect::around(p, 13.0, 13.0);
        let area = Rect {
            x: 0.0,
            y: 0.0,
            w: 1000.0,
            h: 700.0,
        };
        let r =
            place_labels(&[p], &[(80.0, 12.0)], &[marker], area, 400.0, LEADER_FROM)[0].unwrap();
        assert!(r.x >= p.0 + 6.5 && r.x <= p.0 + 6.5 + STEP, "{r:?}");
        assert!(
            r.y <= p.1 && r.y + r.h >= p.1,
            "{r:?} not level with its point"
        );
    }

    #[test]
    fn a_label_with_no_room_is_not_placed() {
        let area = Rect {
            x: 0.0,
            y: 0.0,
            w: 100.0,
            h: 20.0,
        };
        let spots = place_labels(
            &[(50.0, 10.0)],
            &[(120.0, 12.0)],
            &[],
            area,
            400.0,
            LEADER_FROM,
        );
        assert_eq!(spots, vec![None]);
    }

    #[test]
    fn a_form_with_its_own_tie_rule_is_labelled_with_it() {
        let est: Estimates = serde_json::from_value(serde_json::json!({
            "point-hard": {"pnpoly": 28.5, "crossing": 25.9, "geo": 42.5, "robust": 185.0}
        }))
        .unwrap();
        let cell = |tie: Option<&str>, wrong: u64| {
            let mut c = serde_json::json!({"cases": 100, "agree": 100 - wrong, "false_hit": wrong});
            if let Some(t) = tie {
                c["tie"] = t.into();
            }
            c
        };
        let campaign = serde_json::json!({"cells": {
            "crossing/pnpoly/on_edge": cell(Some("right_up"), 0),
            "crossing/pnpoly/random": cell(Some("right_up"), 50),
            "crossing/textbook/on_edge": cell(None, 10),
        }});
        let peers = serde_json::json!({"cells": {
            "point/geo/on_edge": {"cases": 50, "agree": 40, "wrong_location": 10},
        }});
        let (pts, lines) = points(&est, &campaign, Some(&peers));
        let find = |key: &str| pts.iter().find(|p| p.key == key).expect(key);
        // Judged on the hard classes only: `random` does not count.
        assert_eq!(
            find("crossing pnpoly").label,
            "crossing pnpoly (tie right_up)"
        );
        assert_eq!(find("crossing pnpoly").wrong, 0.0);
        assert_eq!(find("crossing textbook").label, "crossing textbook");
        assert_eq!(find("crossing textbook").wrong, 0.1);
        // A measured peer is a point, with its wrong locations counted.
        assert!(find("point geo").peer);
        assert_eq!(find("point geo").wrong, 0.2);
        assert!(lines.is_empty());
        // Without the peers' file it is a line at its cost.
        let (pts, lines) = points(&est, &campaign, None);
        assert!(pts.iter().all(|p| !p.peer));
        assert_eq!(lines, vec![("point geo".to_string(), 42.5)]);
    }

    #[test]
    fn a_peers_file_of_other_cases_is_refused() {
        let campaign = serde_json::json!({"seed": 1, "cases_run": {"slab/edge": 5000}});
        let peers =
            |seed: u64, n: u64| serde_json::json!({"seed": seed, "cases_run": {"slab/edge": n}});
        assert!(same_cases(&peers(1, 5000), &campaign).is_ok());
        assert!(same_cases(&peers(2, 5000), &campaign).is_err());
        assert!(same_cases(&peers(1, 1000), &campaign).is_err());
    }
}
