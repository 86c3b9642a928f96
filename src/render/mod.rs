//! The scene ray caster of the course's assignments, built on the crate's
//! verified tests.
//!
//! * [`scene`]: the scene as plain data (also its JSON form);
//!   [`parse`]: the course's text format; OBJ meshes are read by
//!   [`crate::mesh`], as `cases --mesh` reads them.
//! * [`world`]: the scene flattened to validated primitives in world space,
//!   transforms applied (see there for how), and the bounding-box
//!   hierarchy with its padding bound.
//! * [`trace`]: closest hit, shadows, reflections and shading; the tie
//!   rule (equal `t`: lowest primitive index in scene order).
//! * [`image`]: PNG/TGA output, diff images; [`cli`]: the command line.
//!
//! Triangles, polygons and boxes are intersected by the core tests
//! ([`crate::query::barycentric`] or [`crate::query::plucker`],
//! [`crate::query::ray_polygon`], [`crate::query::slab`]); spheres and
//! planes by [`crate::query::sphere`] and [`crate::query::plane`]. The
//! camera makes f32 rays, and an f32 render and an exact render decide from
//! the same rays, so their images differ exactly where an f32 test decided
//! differently from its exact form.
//!
//! Effects are computed only when asked for: no lights means flat colour
//! and no normals; depth and normal images only when requested; diffuse and
//! specular terms only for materials with those colours; shadow rays only
//! when enabled; reflection rays only for reflective materials, up to the
//! bounce limit. [`trace::Stats`] counts what was done.
//!
//! ```
//! use rayproof::render::{parse::parse_scene, world::World, Options, render};
//! let scene = parse_scene("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }
//!     Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }
//!     Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }").unwrap();
//! let world = World::build(&scene, std::path::Path::new(".")).unwrap();
//! let out = render(&world, &Options::new(8, 8));
//! let color = out.color.unwrap();
//! assert_eq!(color.pixels[4 * 8 + 4], [1.0, 0.0, 0.0]); // the sphere, flat red
//! assert_eq!(color.pixels[0], [0.0, 0.0, 0.0]); // the background
//! assert_eq!(out.stats.normals, 0); // no lights: no normals computed
//! ```

pub mod cli;
pub mod image;
pub mod judged;
pub mod parse;
pub mod scene;
pub mod trace;
pub mod world;

use image::Image;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::Path;
use thiserror::Error;
use trace::{Arith, Stats, TraceSettings, Tracer, TriangleTest};
use world::World;

/// What to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Which arithmetic decides hits.
    pub arith: Arith,
    /// Which triangle test.
    pub triangle: TriangleTest,
    /// Whether to compute the colour image.
    pub color: bool,
    /// The depth image's `[near, far]`, if wanted.
    pub depth: Option<(f32, f32)>,
    /// Whether to compute the normals image.
    pub normals: bool,
    /// Cast shadow rays (also enabled by the scene's own `shadows`).
    pub shadows: bool,
    /// Reflection depth limit.
    pub bounces: u32,
    /// Reflection rays below this weight are not cast.
    pub min_weight: f32,
    /// Count, per camera ray, every primitive it hits (for the hole and
    /// double-hit census); not counted in the statistics.
    pub census: bool,
    /// Exact arithmetic: skip exact triangle tests whose f32 miss is
    /// certified by the form's error bound ([`TraceSettings::filter`]).
    pub filter: bool,
    /// Show a progress bar for renders of 65,536 pixels or more, only when
    /// stderr is a terminal.
    pub progress: bool,
}

impl Options {
    /// A colour image of `width × height` in f32 with barycentric
    /// triangles, 4 bounces, no shadows, nothing else.
    pub fn new(width: u32, height: u32) -> Self {
        Options {
            width,
            height,
            arith: Arith::F32,
            triangle: TriangleTest::Barycentric,
            color: true,
            depth: None,
            normals: false,
            shadows: false,
            bounces: 4,
            min_weight: 0.01,
            census: false,
            filter: false,
            progress: false,
        }
    }
}

/// The result of a render.
#[derive(Debug, Clone, PartialEq)]
pub struct Render {
    /// The colour image, if asked for.
    pub color: Option<Image>,
    /// The depth image, if asked for: `(far - t) / (far - near)` clamped
    /// to `[0, 1]` as grey (closer is brighter), black where nothing is hit.
    pub depth: Option<Image>,
    /// The normals image, if asked for: `|n|` per component as RGB.
    pub normals: Option<Image>,
    /// Per pixel, the primitive of the closest camera-ray hit.
    pub hits: Vec<Option<u32>>,
    /// Per pixel, how many primitives the camera ray hits ([`Options::census`]).
    pub hit_counts: Option<Vec<u32>>,
    /// The work done.
    pub stats: Stats,
}

struct Row {
    color: Vec<[f32; 3]>,
    depth: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    hits: Vec<Option<u32>>,
    counts: Vec<u32>,
    stats: Stats,
}

/// Renders `world` as `opts` asks, in parallel over rows.
pub fn render(world: &World, opts: &Options) -> Render {
    let settings = TraceSettings {
        arith: opts.arith,
        triangle: opts.triangle,
        shadows: opts.shadows || world.shadows,
        bounces: opts.bounces,
        min_weight: opts.min_weight,
        filter: opts.filter,
    };
    let (w, h) = (opts.width, opts.height);
    let long = u64::from(w) * u64::from(h) >= 65_536;
    let bar = if opts.progress && long && std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(u64::from(h));
        if let Ok(style) =
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} rows, {eta} left")
        {
            bar.set_style(style);
        }
        bar.set_message(format!("{} render", opts.arith.name()));
        bar
    } else {
        ProgressBar::hidden()
    };
    let background = world.background.color;
    let rows: Vec<Row> = (0..h)
        .into_par_iter()
        .map_init(
            || Tracer::new(world, settings),
            |tr, j| {
                tr.stats = Stats::default();
                let mut row = Row {
                    color: Vec::with_capacity(if opts.color { w as usize } else { 0 }),
                    depth: Vec::new(),
                    normals: Vec::new(),
                    hits: Vec::with_capacity(w as usize),
                    counts: Vec::new(),
                    stats: Stats::default(),
                };
                for i in 0..w {
                    let Some(ray) = world.camera.ray(i, j, w, h) else {
                        row.hits.push(None);
                        push_if(opts.color, &mut row.color, background);
                        push_if(opts.depth.is_some(), &mut row.depth, [0.0; 3]);
                        push_if(opts.normals, &mut row.normals, [0.0; 3]);
                        continue;
                    };
                    tr.stats.primary_rays += 1;
                    let hit = tr.closest(&ray, 0.0, f32::INFINITY);
                    row.hits.push(hit.map(|h| h.prim));
                    if opts.census {
                        row.counts.push(tr.count_hits(&ray));
                    }
                    if let Some(hit) = &hit {
                        tr.stats.primary_hits += 1;
                        match hit.location {
                            Some(crate::query::Location::Edge) => tr.stats.primary_edge_hits += 1,
                            Some(crate::query::Location::Vertex) => {
                                tr.stats.primary_vertex_hits += 1
                            }
                            _ => {}
                        }
                    }
                    if opts.color {
                        let c = match &hit {
                            Some(hit) => tr.shade(&ray, hit, 0, 1.0).to_array(),
                            None => background,
                        };
                        row.color.push(c);
                    }
                    if let Some((near, far)) = opts.depth {
                        let g = match &hit {
                            Some(hit) => {
                                tr.stats.depth += 1;
                                ((far - hit.t) / (far - near)).clamp(0.0, 1.0)
                            }
                            None => 0.0,
                        };
                        row.depth.push([g; 3]);
                    }
                    if opts.normals {
                        let n = match &hit {
                            Some(hit) => tr.normal(&ray, hit).abs().to_array(),
                            None => [0.0; 3],
                        };
                        row.normals.push(n);
                    }
                }
                row.stats = tr.stats;
                bar.inc(1);
                row
            },
        )
        .collect();
    bar.finish_and_clear();
    let mut stats = Stats::default();
    let mut out = Render {
        color: opts.color.then(|| image_of(w, h)),
        depth: opts.depth.map(|_| image_of(w, h)),
        normals: opts.normals.then(|| image_of(w, h)),
        // In usize: `w * h` overflows u32 from 65,536 × 65,536 on.
        hits: Vec::with_capacity(w as usize * h as usize),
        hit_counts: opts.census.then(Vec::new),
        stats: Stats::default(),
    };
    for row in rows {
        stats.add(&row.stats);
        out.hits.extend(row.hits);
        for (img, px) in [
            (&mut out.color, row.color),
            (&mut out.depth, row.depth),
            (&mut out.normals, row.normals),
        ] {
            if let Some(img) = img {
                img.pixels.extend(px);
            }
        }
        if let Some(c) = &mut out.hit_counts {
            c.extend(row.counts);
        }
    }
    out.stats = stats;
    out
}

fn push_if(on: bool, v: &mut Vec<[f32; 3]>, x: [f32; 3]) {
    if on {
        v.push(x);
    }
}

fn image_of(width: u32, height: u32) -> Image {
    Image {
        width,
        height,
        pixels: Vec::with_capacity(width as usize * height as usize),
    }
}

/// Why a scene file could not be loaded.
#[derive(Debug, Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// More than [`MAX_SCENE_BYTES`] (stated by its size, or given when
    /// read: a device, a pipe).
    #[error(
        "{path}: more than the limit of {MAX_SCENE_BYTES} bytes for a scene file{}",
        size.map_or_else(|| " (read until the limit was passed)".to_string(), |s| format!(" (its size is {s} bytes)"))
    )]
    TooLarge {
        /// The file.
        path: String,
        /// The size it states, when that already passes the limit.
        size: Option<u64>,
    },
    /// A JSON file is not UTF-8.
    #[error("{path}: byte {offset} is not UTF-8, which the JSON form must be")]
    NotUtf8 {
        /// The file.
        path: String,
        /// Offset of the first byte that is not.
        offset: usize,
    },
    /// The text format is malformed.
    #[error("{path}: {source}")]
    Parse {
        /// The file.
        path: String,
        /// Line, token and what was expected.
        source: parse::ParseError,
    },
    /// The JSON form is malformed (serde names line and column) or nested
    /// too deep.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// The error.
        source: scene::JsonError,
    },
    /// The scene is invalid.
    #[error("{path}: {source}")]
    World {
        /// The file.
        path: String,
        /// What is wrong.
        source: world::WorldError,
    },
}

/// The largest scene file read (64 MiB): a scene's bulk is in its OBJ
/// meshes, which have their own limit (`--max-mesh-bytes`). A file of any
/// kind (a device, a pipe) is read until this limit is passed, then
/// refused.
pub const MAX_SCENE_BYTES: u64 = 64 << 20;

/// Reads a scene file: JSON when it ends in `.json`, else the course's
/// text format. The text format is decoded leniently (an invalid UTF-8
/// byte becomes U+FFFD), so that a comment in another encoding does not
/// reject the scene while a token with such a byte is an error naming its
/// line; JSON must be UTF-8.
pub(crate) fn load_scene(path: &Path) -> Result<scene::Scene, LoadError> {
    let name = path.display().to_string();
    let bytes = crate::files::read_bounded(path, MAX_SCENE_BYTES).map_err(|e| match e {
        crate::files::ReadError::Io { source, .. } => LoadError::Io {
            path: name.clone(),
            source,
        },
        crate::files::ReadError::TooLarge { size, .. } => LoadError::TooLarge {
            path: name.clone(),
            size,
        },
    })?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        let text = std::str::from_utf8(&bytes).map_err(|e| LoadError::NotUtf8 {
            path: name.clone(),
            offset: e.valid_up_to(),
        })?;
        scene::Scene::from_json(text).map_err(|source| LoadError::Json { path: name, source })
    } else {
        parse::parse_scene(&String::from_utf8_lossy(&bytes))
            .map_err(|source| LoadError::Parse { path: name, source })
    }
}

/// Reads a scene file (`load_scene`) and builds its [`World`], meshes
/// read relative to the file's folder.
pub fn load(path: &Path) -> Result<World, LoadError> {
    let scene = load_scene(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    World::build(&scene, dir).map_err(|source| LoadError::World {
        path: path.display().to_string(),
        source,
    })
}
