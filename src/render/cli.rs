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
//!
//! # What it promises
//!
//! * Every option is checked before any work: a repeated option, a
//!   non-finite or negative number, a size over [`MAX_PIXELS`], `-bounces`
//!   over [`MAX_BOUNCES`], an unknown image extension (`.png` and `.tga` in
//!   any case), a TGA too large for its 16-bit header, `--to-json` not
//!   ending in `.json`, two outputs (or an output and the input) naming the
//!   same file, or an output whose folder is missing or not writable is
//!   refused with a [`CliError`] naming the option and the value, before
//!   the scene is read.
//! * Images are written before anything is printed, and stdout is written
//!   through a handle: a reader that closes the pipe (`| head -1`) ends the
//!   command quietly with status 0, the images already written; any other
//!   error writing stdout is reported, never a panic.

use super::image::{DiffCounts, Format, ImageError, diff};
use super::trace::{Arith, Stats, TriangleTest};
use super::world::{World, WorldError};
use super::{LoadError, Options, Render, load_scene, render};
use std::fs::OpenOptions;
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use thiserror::Error;

const USAGE: &str = "usage: rayproof render -input SCENE -size W H [-output IMG] [-depth NEAR FAR IMG] [-normals IMG]
                       [-shadows] [-bounces N] [-weight W] [-shade_back]
                       [--arith f32|exact|both] [--triangle barycentric|plucker|moller_trumbore|watertight]
                       [--diff IMG] [--stats] [--filter] [--to-json FILE.json]
                       [--max-mesh-bytes N]
SCENE: the course's text format, or JSON (.json). IMG: .png or .tga.
A TriangleMesh's obj_file must be a regular file of at most N bytes (default 256 MiB).
--arith exact decides closest hits among triangles by the exact closest-hit
engine; --filter decides each triangle test by the f32 form's certificate first.";

/// The most pixels an image may have: 2²⁵ = 33,554,432 (8K UHD, 7680 ×
/// 4320, fits). A render holds its images as f32 RGB and per-pixel hits
/// while it runs: about 120 bytes a pixel at most (measured with every
/// image and `--arith both`), so the largest render needs about 4 GB, and
/// a size such as 100000 × 100000 is refused before anything is allocated.
pub const MAX_PIXELS: u64 = 1 << 25;

/// The largest `-bounces`. Reflection chains are followed in a loop
/// ([`super::trace::Tracer::shade`]), not on the stack, but each bounce
/// keeps 24 bytes until the chain is summed; this bounds that at 24 MB per
/// thread (and the time at a million rays per pixel).
pub const MAX_BOUNCES: u32 = 1_000_000;

/// Why `rayproof render` refused its arguments or failed. Each names the
/// option and the value, or the file, at fault.
#[derive(Debug, Error)]
pub enum CliError {
    /// An option that needs a value is last.
    #[error("{flag} needs {what}")]
    MissingValue {
        /// The option.
        flag: String,
        /// What it needs.
        what: &'static str,
    },
    /// An option's value is not what it takes.
    #[error("{flag}: expected {what}, found `{found}`")]
    BadValue {
        /// The option.
        flag: String,
        /// What it takes.
        what: &'static str,
        /// The value given.
        found: String,
    },
    /// `-depth`'s distances are not finite or not increasing.
    #[error("-depth: need finite NEAR < FAR, found {near} {far}")]
    Depth {
        /// NEAR as given.
        near: f32,
        /// FAR as given.
        far: f32,
    },
    /// An option this command does not know.
    #[error("unknown option `{0}`\n{USAGE}")]
    Unknown(String),
    /// A required option is missing.
    #[error("{0} is required\n{USAGE}")]
    Required(&'static str),
    /// An option is given twice (the second would silently win).
    #[error("{0} given twice")]
    Repeated(String),
    /// `--diff` without `--arith both`.
    #[error("--diff needs --arith both")]
    DiffNeedsBoth,
    /// The image would have more than [`MAX_PIXELS`] pixels.
    #[error(
        "-size {width} {height}: {pixels} pixels is more than the {MAX_PIXELS} an image may have",
        pixels = u64::from(*width) * u64::from(*height)
    )]
    TooLarge {
        /// The width given.
        width: u32,
        /// The height given.
        height: u32,
    },
    /// An image's extension names no format this command writes.
    #[error("{flag} {}: the output format is chosen by extension: .png or .tga", path.display())]
    Format {
        /// The option.
        flag: &'static str,
        /// The file.
        path: PathBuf,
    },
    /// A TGA image larger than its 16-bit header can describe.
    #[error(
        "{flag} {}: TGA images are at most 65535 pixels wide and high, not {width} × {height}",
        path.display()
    )]
    TgaTooLarge {
        /// The option.
        flag: &'static str,
        /// The file.
        path: PathBuf,
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
    },
    /// `--to-json` names a file `-input` would not read back as JSON.
    #[error(
        "--to-json {}: the file must end in .json, which is how -input tells the JSON form",
        path.display()
    )]
    JsonExtension {
        /// The file.
        path: PathBuf,
    },
    /// Two outputs, or an output and the input, name the same file.
    #[error("{first} and {second} both name {}", path.display())]
    SameFile {
        /// The first option.
        first: &'static str,
        /// The second option.
        second: &'static str,
        /// The file.
        path: PathBuf,
    },
    /// An output cannot be written where it is to go.
    #[error("{flag} {}: {reason}", path.display())]
    Output {
        /// The option.
        flag: &'static str,
        /// The file.
        path: PathBuf,
        /// Why not.
        reason: String,
    },
    /// The scene could not be read.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The scene is invalid.
    #[error("{}: {source}", path.display())]
    World {
        /// The scene file.
        path: PathBuf,
        /// What is wrong.
        source: WorldError,
    },
    /// Writing the JSON form failed.
    #[error("{}: {source}", path.display())]
    WriteJson {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// Writing an image failed.
    #[error(transparent)]
    Image(#[from] ImageError),
    /// Writing to standard output failed (other than a closed pipe).
    #[error("stdout: {0}")]
    Stdout(std::io::Error),
}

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
    /// `--max-mesh-bytes`: the largest OBJ file a `TriangleMesh` reads.
    pub max_mesh_bytes: u64,
}

impl Args {
    /// Every file the command writes, with the option that names it: the
    /// images, the f32 colour image of `--arith both` beside `-output`, and
    /// the JSON form.
    pub(crate) fn outputs(&self) -> Vec<(&'static str, PathBuf)> {
        let mut out = Vec::new();
        if let Some(p) = &self.output {
            out.push(("-output", p.clone()));
            if self.arith.len() == 2 {
                out.push(("-output's f32 image", sibling(p, "f32")));
            }
        }
        if let Some((_, _, p)) = &self.depth {
            out.push(("-depth", p.clone()));
        }
        if let Some(p) = &self.normals {
            out.push(("-normals", p.clone()));
        }
        if let Some(p) = &self.diff {
            out.push(("--diff", p.clone()));
        }
        if let Some(p) = &self.to_json {
            out.push(("--to-json", p.clone()));
        }
        out
    }
}

/// Parses the arguments after `render`; `Ok(None)` for `-help`. Checks
/// everything that does not need the file system (see the module doc).
pub(crate) fn parse_args(args: &[String]) -> Result<Option<Args>, CliError> {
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
        max_mesh_bytes: crate::mesh::DEFAULT_MAX_BYTES,
    };
    fn value<'a>(
        it: &mut impl Iterator<Item = &'a String>,
        flag: &str,
        what: &'static str,
    ) -> Result<&'a String, CliError> {
        it.next().ok_or_else(|| CliError::MissingValue {
            flag: flag.to_string(),
            what,
        })
    }
    fn bad(flag: &str, what: &'static str, found: &str) -> CliError {
        CliError::BadValue {
            flag: flag.to_string(),
            what,
            found: found.to_string(),
        }
    }
    fn count(s: &str, flag: &str, what: &'static str) -> Result<u32, CliError> {
        s.parse().map_err(|_| bad(flag, what, s))
    }
    /// A finite f32: Rust parses `NaN` and `inf`, which no option means.
    fn finite(s: &str, flag: &str, what: &'static str) -> Result<f32, CliError> {
        s.parse::<f32>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(flag, what, s))
    }
    let mut seen: Vec<&str> = Vec::new();
    while let Some(flag) = it.next() {
        if seen.contains(&flag.as_str()) {
            return Err(CliError::Repeated(flag.clone()));
        }
        seen.push(flag);
        match flag.as_str() {
            "-help" | "--help" | "-h" => return Ok(None),
            "-input" => input = Some(PathBuf::from(value(&mut it, flag, "a scene file")?)),
            "-size" => {
                let what = "a width and a height";
                let (w, h) = (value(&mut it, flag, what)?, value(&mut it, flag, what)?);
                let w = count(w, flag, "a positive width")?;
                let h = count(h, flag, "a positive height")?;
                if w == 0 {
                    return Err(bad(flag, "a positive width", "0"));
                }
                if h == 0 {
                    return Err(bad(flag, "a positive height", "0"));
                }
                if u64::from(w) * u64::from(h) > MAX_PIXELS {
                    return Err(CliError::TooLarge {
                        width: w,
                        height: h,
                    });
                }
                size = Some((w, h));
            }
            "-output" => a.output = Some(PathBuf::from(value(&mut it, flag, "an image file")?)),
            "-depth" => {
                let what = "NEAR FAR FILE";
                let near = finite(value(&mut it, flag, what)?, flag, "a finite near distance")?;
                let far = finite(value(&mut it, flag, what)?, flag, "a finite far distance")?;
                let file = PathBuf::from(value(&mut it, flag, what)?);
                if far <= near {
                    return Err(CliError::Depth { near, far });
                }
                a.depth = Some((near, far, file));
            }
            "-normals" => a.normals = Some(PathBuf::from(value(&mut it, flag, "an image file")?)),
            "-shadows" => a.shadows = true,
            "-shade_back" => {}
            "-bounces" => {
                let what = "a count of at most 1000000";
                a.bounces = count(value(&mut it, flag, "a count")?, flag, what)?;
                if a.bounces > MAX_BOUNCES {
                    return Err(bad(flag, what, &a.bounces.to_string()));
                }
            }
            "-weight" => {
                let what = "a finite weight >= 0";
                let w = value(&mut it, flag, "a weight")?;
                // `finite` matters here: `w >= NaN` never holds, so a NaN
                // weight would silently cast no reflection ray at all.
                a.weight = finite(w, flag, what)?;
                if a.weight < 0.0 {
                    return Err(bad(flag, what, w));
                }
            }
            "--arith" => {
                a.arith = match value(&mut it, flag, "f32, exact or both")?.as_str() {
                    "f32" => vec![Arith::F32],
                    "exact" => vec![Arith::Exact],
                    "both" => vec![Arith::F32, Arith::Exact],
                    other => return Err(bad(flag, "f32, exact or both", other)),
                }
            }
            "--triangle" => {
                const NAMES: &str = "barycentric, plucker, moller_trumbore or watertight";
                let name = value(&mut it, flag, NAMES)?;
                a.triangle = TriangleTest::from_name(name).ok_or_else(|| bad(flag, NAMES, name))?;
            }
            "--diff" => a.diff = Some(PathBuf::from(value(&mut it, flag, "an image file")?)),
            "--stats" => a.stats = true,
            "--filter" => a.filter = true,
            "--max-mesh-bytes" => {
                let n = value(&mut it, flag, "a byte count")?;
                a.max_mesh_bytes = n.parse().map_err(|_| bad(flag, "a byte count", n))?;
            }
            "--to-json" => a.to_json = Some(PathBuf::from(value(&mut it, flag, "a JSON file")?)),
            other => return Err(CliError::Unknown(other.to_string())),
        }
    }
    a.input = input.ok_or(CliError::Required("-input"))?;
    a.size = size.ok_or(CliError::Required("-size"))?;
    if a.diff.is_some() && a.arith.len() != 2 {
        return Err(CliError::DiffNeedsBoth);
    }
    // Refuse an image format, or a size it cannot hold, before rendering.
    for (flag, path) in a.outputs() {
        if flag == "--to-json" {
            if !path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"))
            {
                return Err(CliError::JsonExtension { path });
            }
            continue;
        }
        let Some(format) = Format::of(&path) else {
            return Err(CliError::Format { flag, path });
        };
        let (width, height) = a.size;
        if !format.fits(width, height) {
            return Err(CliError::TgaTooLarge {
                flag,
                path,
                width,
                height,
            });
        }
    }
    Ok(Some(a))
}

/// Checks, before any work, that every output can be written where it is
/// to go and that no two outputs, nor an output and the input, are the
/// same file (each would overwrite the other).
pub(crate) fn check_outputs(args: &Args) -> Result<(), CliError> {
    let outputs = args.outputs();
    let mut files: Vec<(&'static str, PathBuf)> = Vec::new();
    if let Ok(input) = std::fs::canonicalize(&args.input) {
        files.push(("-input", input));
    }
    for (flag, path) in &outputs {
        check_writable(flag, path)?;
        let key = file_identity(path).map_err(|reason| CliError::Output {
            flag,
            path: path.clone(),
            reason,
        })?;
        if let Some((first, _)) = files.iter().find(|(_, k)| *k == key) {
            return Err(CliError::SameFile {
                first,
                second: flag,
                path: path.clone(),
            });
        }
        files.push((flag, key));
    }
    Ok(())
}

/// The folder `path` is in (`.` for a bare file name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The file `path` names, as an absolute path with links resolved, so
/// that `out.png` and `./dir/../out.png` compare equal.
fn file_identity(path: &Path) -> Result<PathBuf, String> {
    if let Ok(p) = std::fs::canonicalize(path) {
        return Ok(p);
    }
    let name = path
        .file_name()
        .ok_or_else(|| "names no file".to_string())?;
    std::fs::canonicalize(folder(path))
        .map(|dir| dir.join(name))
        .map_err(|e| format!("the folder {} cannot be used: {e}", folder(path).display()))
}

fn check_writable(flag: &'static str, path: &Path) -> Result<(), CliError> {
    let err = |reason: String| CliError::Output {
        flag,
        path: path.to_path_buf(),
        reason,
    };
    let dir = folder(path);
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => return Err(err(format!("{} is not a folder", dir.display()))),
        Err(e) if e.kind() == ErrorKind::NotFound => {
            return Err(err(format!("the folder {} does not exist", dir.display())));
        }
        Err(e) => {
            return Err(err(format!(
                "the folder {} cannot be used: {e}",
                dir.display()
            )));
        }
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(err("is a folder".into())),
        // Opening without truncating tests permission and leaves the file as it is.
        Ok(_) => OpenOptions::new()
            .write(true)
            .open(path)
            .map(drop)
            .map_err(|e| err(format!("cannot be written: {e}"))),
        // Creating the file and removing it again is the one sure test that
        // the folder takes new files; nothing is left behind if the render
        // then fails.
        Err(_) => {
            OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(path)
                .map_err(|e| err(format!("cannot be created: {e}")))?;
            std::fs::remove_file(path).map_err(|e| err(format!("cannot be created: {e}")))
        }
    }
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

/// Runs `rayproof render ARGS...`: checks the arguments and every output
/// path, reads the scene, renders, writes the images, and only then prints
/// the report (see the module doc).
pub fn run(args: &[String]) -> Result<ExitCode, CliError> {
    let Some(args) = parse_args(args)? else {
        return print(&format!("{USAGE}\n"));
    };
    check_outputs(&args)?;
    let scene = load_scene(&args.input)?;
    if let Some(path) = &args.to_json {
        crate::files::write_atomic(path, |w| w.write_all(scene.to_json().as_bytes())).map_err(
            |source| CliError::WriteJson {
                path: path.clone(),
                source,
            },
        )?;
    }
    let dir = args.input.parent().unwrap_or(Path::new("."));
    let world = World::build_limited(&scene, dir, args.max_mesh_bytes).map_err(|source| {
        CliError::World {
            path: args.input.clone(),
            source,
        }
    })?;
    let both = args.arith.len() == 2;
    // What the command prints, held until every image is written: a closed
    // or failing stdout must not lose them.
    let mut report: Vec<String> = Vec::new();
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
        report.push(format!(
            "{} {}x{} {} (triangles: {}): {:.3} s",
            args.input.display(),
            args.size.0,
            args.size.1,
            arith.name(),
            args.triangle.name(),
            secs
        ));
        if args.stats {
            report.extend(stats_lines(&r.stats));
        }
        renders.push((arith, r, secs));
    }
    if both {
        let (f, e) = (&renders[0], &renders[1]);
        report.push(format!("exact / f32 time: {:.1}x", e.2 / f.2.max(1e-9)));
        let (img, counts) = diff(args.size.0, args.size.1, &f.1.hits, &e.1.hits);
        report.push(diff_line(args.triangle, &counts));
        if let (Some(a), Some(b)) = (&f.1.hit_counts, &e.1.hit_counts) {
            let c = census(a, b);
            report.push(format!(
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
            ));
        }
        if let Some(path) = &args.diff {
            img.write(path)?;
        }
        if let (Some(out), Some(c)) = (&args.output, &f.1.color) {
            c.write(&sibling(out, "f32"))?;
        }
    }
    let last = &renders[renders.len() - 1].1;
    for (path, img) in [
        (args.output.as_ref(), last.color.as_ref()),
        (args.depth.as_ref().map(|d| &d.2), last.depth.as_ref()),
        (args.normals.as_ref(), last.normals.as_ref()),
    ] {
        if let (Some(path), Some(img)) = (path, img) {
            img.write(path)?;
        }
    }
    let mut text = report.join("\n");
    text.push('\n');
    print(&text)
}

/// Writes `text` to stdout. A closed pipe means the reader has all it
/// wants (`| head -1`): stop quietly with success, as Unix tools do (Rust
/// ignores SIGPIPE, so it arrives as an error, not a signal).
fn print(text: &str) -> Result<ExitCode, CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) if e.kind() == ErrorKind::BrokenPipe => Ok(ExitCode::SUCCESS),
        Err(e) => Err(CliError::Stdout(e)),
    }
}

fn stats_lines(s: &Stats) -> Vec<String> {
    s.to_string().lines().map(|l| format!("  {l}")).collect()
}

fn diff_line(triangle: TriangleTest, c: &DiffCounts) -> String {
    format!(
        "diff ({} f32 vs exact): {} pixels differ: {} holes, {} spurious hits, {} other object",
        triangle.name(),
        c.differ,
        c.holes,
        c.spurious,
        c.other_object
    )
}
