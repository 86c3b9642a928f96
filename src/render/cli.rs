//! `rayproof render`: the course's ray-caster command line.
//!
//! ```text
//! rayproof render -input scene.txt -size 200 200 [-output out.png]
//!     [-depth NEAR FAR depth.png] [-normals normals.png]
//!     [-shadows] [-bounces N] [-weight W] [-shade_back]
//!     [--arith f32|exact|both] [--triangle barycentric|plucker|moller_trumbore|watertight]
//!     [--diff diff.png] [--stats] [--filter] [--to-json scene.json]
//! ```
//!
//! The single-dash options are the course's. Images are PNG or TGA by
//! extension. `--arith both` renders twice, f32 then exact: `-output`,
//! `-depth` and `-normals` get the exact images, the f32 colour image goes
//! to `STEM-f32.EXT` beside `-output`, and the command prints how many
//! pixels differ (and, with `--diff`, writes the diff image) and the hit
//! [`Census`]: on how many camera rays f32 misses everything exact hits
//! (holes), hits more or fewer primitives than exact, and on the rays exact
//! finds on two or more primitives (shared edges), how often f32 does too.
//! `--filter` lets the exact renderer skip an exact triangle test where the
//! f32 form misses and its error bound certifies the miss (the answer is
//! the same; only the time changes). `--to-json` writes the scene's JSON form (which `-input` reads back
//! from any `.json` file). `-shade_back` is accepted for compatibility: back faces are always
//! shaded with the normal turned towards the viewer.

use super::image::{DiffCounts, diff};
use super::trace::{Arith, Stats, TriangleTest};
use super::world::World;
use super::{Options, Render, load_scene, render};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: rayproof render -input SCENE -size W H [-output IMG] [-depth NEAR FAR IMG] [-normals IMG]
                       [-shadows] [-bounces N] [-weight W] [-shade_back]
                       [--arith f32|exact|both] [--triangle barycentric|plucker|moller_trumbore|watertight] [--diff IMG] [--stats]
                       [--filter] [--to-json FILE]
SCENE: the course's text format, or JSON (.json). IMG: .png or .tga.";

/// The parsed command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Args {
    /// The scene file.
    pub input: PathBuf,
    /// Image size.
    pub size: (u32, u32),
    /// The colour image.
    pub output: Option<PathBuf>,
    /// Depth `near far file`.
    pub depth: Option<(f32, f32, PathBuf)>,
    /// The normals image.
    pub normals: Option<PathBuf>,
    /// `-shadows`.
    pub shadows: bool,
    /// `-bounces`.
    pub bounces: u32,
    /// `-weight`.
    pub weight: f32,
    /// `--arith`: the arithmetics to render, f32 first.
    pub arith: Vec<Arith>,
    /// `--triangle`.
    pub triangle: TriangleTest,
    /// `--diff`.
    pub diff: Option<PathBuf>,
    /// `--stats`.
    pub stats: bool,
    /// `--to-json`: write the scene's JSON form here.
    pub to_json: Option<PathBuf>,
    /// `--filter`: certified f32 misses skip the exact triangle test.
    pub filter: bool,
}

/// Parses the arguments after `render`; `Ok(None)` for `-help`.
pub fn parse_args(args: &[String]) -> Result<Option<Args>, String> {
    let mut it = args.iter();
    let mut input = None;
    let mut size = None;
    let mut a = Args {
        input: PathBuf::new(),
        size: (0, 0),
        output: None,
        depth: None,
        normals: None,
        shadows: false,
        bounces: 4,
        weight: 0.01,
        arith: vec![Arith::F32],
        triangle: TriangleTest::Barycentric,
        diff: None,
        stats: false,
        to_json: None,
        filter: false,
    };
    fn value<'a>(
        it: &mut impl Iterator<Item = &'a String>,
        flag: &str,
        what: &str,
    ) -> Result<&'a String, String> {
        it.next().ok_or_else(|| format!("{flag} needs {what}"))
    }
    fn number<T: std::str::FromStr>(s: &str, flag: &str, what: &str) -> Result<T, String> {
        s.parse()
            .map_err(|_| format!("{flag}: expected {what}, found `{s}`"))
    }
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "-help" | "--help" | "-h" => return Ok(None),
            "-input" => input = Some(PathBuf::from(value(&mut it, flag, "a scene file")?)),
            "-size" => {
                let w = number(
                    value(&mut it, flag, "a width and a height")?,
                    flag,
                    "a width",
                )?;
                let h = number(
                    value(&mut it, flag, "a width and a height")?,
                    flag,
                    "a height",
                )?;
                if w == 0 || h == 0 {
                    return Err("-size: width and height must be positive".into());
                }
                size = Some((w, h));
            }
            "-output" => a.output = Some(PathBuf::from(value(&mut it, flag, "an image file")?)),
            "-depth" => {
                let near: f32 = number(
                    value(&mut it, flag, "NEAR FAR FILE")?,
                    flag,
                    "a near distance",
                )?;
                let far: f32 = number(
                    value(&mut it, flag, "NEAR FAR FILE")?,
                    flag,
                    "a far distance",
                )?;
                let file = PathBuf::from(value(&mut it, flag, "NEAR FAR FILE")?);
                if !(near.is_finite() && far.is_finite() && far > near) {
                    return Err(format!(
                        "-depth: need finite NEAR < FAR, found {near} {far}"
                    ));
                }
                a.depth = Some((near, far, file));
            }
            "-normals" => a.normals = Some(PathBuf::from(value(&mut it, flag, "an image file")?)),
            "-shadows" => a.shadows = true,
            "-shade_back" => {}
            "-bounces" => a.bounces = number(value(&mut it, flag, "a count")?, flag, "a count")?,
            "-weight" => a.weight = number(value(&mut it, flag, "a weight")?, flag, "a weight")?,
            "--arith" => {
                a.arith = match value(&mut it, flag, "f32, exact or both")?.as_str() {
                    "f32" => vec![Arith::F32],
                    "exact" => vec![Arith::Exact],
                    "both" => vec![Arith::F32, Arith::Exact],
                    other => {
                        return Err(format!(
                            "--arith: expected f32, exact or both, found `{other}`"
                        ));
                    }
                }
            }
            "--triangle" => {
                let names = "barycentric, plucker, moller_trumbore or watertight";
                let name = value(&mut it, flag, names)?;
                a.triangle = TriangleTest::from_name(name)
                    .ok_or_else(|| format!("--triangle: expected {names}, found `{name}`"))?;
            }
            "--diff" => a.diff = Some(PathBuf::from(value(&mut it, flag, "an image file")?)),
            "--stats" => a.stats = true,
            "--filter" => a.filter = true,
            "--to-json" => a.to_json = Some(PathBuf::from(value(&mut it, flag, "a JSON file")?)),
            other => return Err(format!("unknown option `{other}`\n{USAGE}")),
        }
    }
    a.input = input.ok_or_else(|| format!("-input is required\n{USAGE}"))?;
    a.size = size.ok_or_else(|| format!("-size is required\n{USAGE}"))?;
    if a.diff.is_some() && a.arith.len() != 2 {
        return Err("--diff needs --arith both".into());
    }
    // Refuse an image format before rendering, not after.
    let images = [
        a.output.as_ref(),
        a.depth.as_ref().map(|d| &d.2),
        a.normals.as_ref(),
        a.diff.as_ref(),
    ];
    for path in images.into_iter().flatten() {
        if !matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("png" | "tga")
        ) {
            return Err(format!(
                "{}: the output format is chosen by extension: .png or .tga",
                path.display()
            ));
        }
    }
    Ok(Some(a))
}

/// `out.png` → `out-f32.png`.
fn sibling(path: &Path, tag: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{tag}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{tag}"),
    };
    path.with_file_name(name)
}

/// The census of two renders' per-ray hit counts (`f32` against `exact`),
/// counting every primitive each camera ray hits, not only the closest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Census {
    /// Rays where f32 hits nothing but exact hits something.
    pub holes: u64,
    /// Rays where f32 hits more primitives than exact.
    pub extra: u64,
    /// Rays where f32 hits fewer primitives than exact, but some.
    pub lost: u64,
    /// Rays exact finds on two or more primitives (through a shared edge
    /// or vertex of closed triangles, or overlapping surfaces).
    pub multi: u64,
    /// Of those, rays f32 also finds on two or more: it hits twice.
    pub multi_twice: u64,
    /// Of those, rays f32 finds on exactly one.
    pub multi_once: u64,
}

/// Counts a [`Census`] of per-ray hit counts.
pub fn census(f32_counts: &[u32], exact_counts: &[u32]) -> Census {
    let mut c = Census::default();
    for (&x, &y) in f32_counts.iter().zip(exact_counts) {
        if x == 0 && y > 0 {
            c.holes += 1;
        } else if x > y {
            c.extra += 1;
        } else if x < y {
            c.lost += 1;
        }
        if y >= 2 {
            c.multi += 1;
            c.multi_twice += u64::from(x >= 2);
            c.multi_once += u64::from(x == 1);
        }
    }
    c
}

/// Runs `rayproof render ARGS...`.
pub fn run(args: &[String]) -> Result<ExitCode, String> {
    let Some(args) = parse_args(args)? else {
        println!("{USAGE}");
        return Ok(ExitCode::SUCCESS);
    };
    let scene = load_scene(&args.input).map_err(|e| e.to_string())?;
    if let Some(path) = &args.to_json {
        std::fs::write(path, scene.to_json()).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let dir = args.input.parent().unwrap_or(Path::new("."));
    let world = World::build(&scene, dir).map_err(|e| format!("{}: {e}", args.input.display()))?;
    let both = args.arith.len() == 2;
    let mut renders: Vec<(Arith, Render, f64)> = Vec::new();
    for &arith in &args.arith {
        let final_pass = arith == *args.arith.last().unwrap_or(&arith);
        let opts = Options {
            width: args.size.0,
            height: args.size.1,
            arith,
            triangle: args.triangle,
            color: args.output.is_some(),
            depth: if final_pass {
                args.depth.as_ref().map(|d| (d.0, d.1))
            } else {
                None
            },
            normals: final_pass && args.normals.is_some(),
            shadows: args.shadows,
            bounces: args.bounces,
            min_weight: args.weight,
            census: both,
            filter: args.filter,
            progress: true,
        };
        let start = Instant::now();
        let r = render(&world, &opts);
        let secs = start.elapsed().as_secs_f64();
        println!(
            "{} {}x{} {} (triangles: {}): {:.3} s",
            args.input.display(),
            args.size.0,
            args.size.1,
            arith.name(),
            args.triangle.name(),
            secs
        );
        if args.stats {
            print_stats(&r.stats);
        }
        renders.push((arith, r, secs));
    }
    if both {
        let (f, e) = (&renders[0], &renders[1]);
        println!("exact / f32 time: {:.1}x", e.2 / f.2.max(1e-9));
        let (img, counts) = diff(args.size.0, args.size.1, &f.1.hits, &e.1.hits);
        print_diff(args.triangle, &counts);
        if let (Some(a), Some(b)) = (&f.1.hit_counts, &e.1.hit_counts) {
            let c = census(a, b);
            println!(
                "census ({} f32 vs exact, every primitive on each camera ray): holes {}, extra hits {}, lost hits {}; \
                 of {} rays exact hits two or more primitives, f32 hits two or more on {}, one on {}, none on {}",
                args.triangle.name(),
                c.holes,
                c.extra,
                c.lost,
                c.multi,
                c.multi_twice,
                c.multi_once,
                c.multi - c.multi_twice - c.multi_once
            );
        }
        if let Some(path) = &args.diff {
            img.write(path).map_err(|e| e.to_string())?;
        }
        if let (Some(out), Some(c)) = (&args.output, &f.1.color) {
            c.write(&sibling(out, "f32")).map_err(|e| e.to_string())?;
        }
    }
    let last = &renders[renders.len() - 1].1;
    for (path, img) in [
        (args.output.as_ref(), last.color.as_ref()),
        (args.depth.as_ref().map(|d| &d.2), last.depth.as_ref()),
        (args.normals.as_ref(), last.normals.as_ref()),
    ] {
        if let (Some(path), Some(img)) = (path, img) {
            img.write(path).map_err(|e| e.to_string())?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_stats(s: &Stats) {
    for line in s.to_string().lines() {
        println!("  {line}");
    }
}

fn print_diff(triangle: TriangleTest, c: &DiffCounts) {
    println!(
        "diff ({} f32 vs exact): {} pixels differ: {} holes, {} spurious hits, {} other object",
        triangle.name(),
        c.differ,
        c.holes,
        c.spurious,
        c.other_object
    );
}
