//! The `rayproof` command line.

/// `eprintln!` that a closed standard error does not turn into a panic.
macro_rules! note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod cmd;

/// The workers allocate rows, cases and partial counts that other threads
/// free: mimalloc does that without the lock contention of glibc's malloc
/// (measured: the campaign about 1.1×, check and judge about 1.1× faster).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use clap::{Parser, Subcommand};
use rayproof::TEST_NAMES;
use std::path::PathBuf;
use std::process::ExitCode;

/// Verified ray-casting predicates: f32 against exact rational arithmetic.
#[derive(Parser)]
#[command(version, about, long_about = None)]
#[cfg_attr(
    not(feature = "rug"),
    command(
        after_help = "This rayproof was built without the `rug` feature (no GMP): campaign, \
        corpus, map and render need the full build (`cargo build --release`)."
    )
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Decide every case of case files exactly and in f32, one JSON line per case.
    ///
    /// Each FILE is JSONL (one case a line), one JSON object, or an array of
    /// objects, in the format of docs/format.md; `-` reads standard
    /// input. Folders are searched (each real file once, in sorted order)
    /// for *.jsonl and *.json. Input is streamed: each row is printed as
    /// soon as its line and every earlier one are decided, in input order,
    /// decided in parallel; memory stays flat in the input size.
    ///
    /// Each output row holds the exact verdict (t as a reduced fraction p/q,
    /// the nearest float as t_f32 for f32 cases or t_nearest for f64 cases,
    /// location, front_face, t_exit), the verdict of the slides' f32 form,
    /// the other forms under "variants", `agree` and `t_ulps`. Fields the
    /// format does not know (`name`, `class`, `note`, any other, at any
    /// level of a case) are ignored. A line that cannot be read (bad
    /// JSON, bad UTF-8, longer than 1 MiB, a key given twice, a field of
    /// `expect` the format does not know) prints
    /// {"line": N, "error": "..."}; a file that cannot be read prints
    /// {"file": F, "error": "..."}; checking goes on and the exit code is
    /// then 1. With `expect` in a case, `expect_ok` says whether the exact
    /// verdict matches it, and a mismatch also makes the exit code 1.
    ///
    /// Every case is also decided by the project's other exact forms (see
    /// --cross-check); a form that disagrees with the exact verdict is
    /// named in the row's `forms_disagree` list, and the exit code is 1.
    Check {
        /// Case files or folders; `-` for standard input.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Which other exact forms decide each case besides the fast exact
        /// one: `all` (the robust forms with t rounded to f32 and to f64,
        /// the rug reference and each test's independent oracles), `robust`
        /// (the robust forms only: a fraction of the cost), or `off`.
        #[arg(long, value_name = "FORMS", default_value = "all", value_parser = parse_cross_check)]
        cross_check: rayproof::check::CrossCheck,
        /// Worker threads (default: all cores; at most 8 × max(cores, 8)).
        #[arg(long)]
        threads: Option<usize>,
        #[command(flatten)]
        conventions: cmd::ConventionArgs,
    },
    /// Judge a renderer's claimed answers against the exact oracle.
    ///
    /// Each line is a case plus `claim`: the renderer's answer. `hit` is
    /// required; where the renderer gives them, `t` (in the case's
    /// precision, or f64 with --claims-arith f64), `t_exit` (slab),
    /// `location`, `winding`, `crossings`, `front_face`, and for
    /// closest_hit the triangle as `prim` (its index in the file) or
    /// `vertices` ([i, j, k], any order: for a BVH that renumbers its
    /// triangles) and the hit as `t`, `point` ([x, y, z]) and/or `distance`
    /// (t·|D|, along the unit direction). One verdict row per line, streamed
    /// in input order: `verdict` is the first of `false_hit`, `false_miss`,
    /// `wrong_location`, `wrong_winding`, `wrong_crossings`, `wrong_prim`
    /// that applies, else `correct`; a false miss of a closest hit says
    /// `hole` (`crack` or `graze`), a wrong prim `prim_is` (`farther`,
    /// `neighbour`: it shares a vertex with a closest triangle, or
    /// `missed`).
    ///
    /// A claimed t is measured, not judged: `t_ulps` (from the exact t
    /// correctly rounded to the claims' precision, in its ulps),
    /// `t_scale_ulps` (the same error at the query's scale, what counts near
    /// t = 0), `t_rel`; `point_ulps` and `distance_ulps` likewise for a point
    /// and a distance; `within` is true when the claim's error (the smaller
    /// of `t_ulps` and `t_scale_ulps`, and every other reading given) is at
    /// most --t-ulps. A claimed `front_face` gives `front_face_ok`. An
    /// unknown claim field, a bad value or an unreadable line is an error
    /// row (a line that is not JSON at all is quoted: a renderer's banner on
    /// standard output is the usual cause).
    ///
    /// Then a summary by test × class (the case's `class`, else the CLASS of
    /// a TEST/CLASS/INDEX name, else `-`), the t-error histogram over the
    /// correct claims, and, for cases carrying `group`, the holes of each
    /// group, split into cracks and grazes; on standard error, and with
    /// --report as DIR/report.md and DIR/report.json.
    ///
    /// Exit code 1 when any claim was wrong or any line in error (0 with
    /// --no-fail), 2 on a usage error.
    Judge {
        /// Claim files or folders; `-` for standard input.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// A claim whose error (see above) is at most this many ulps (in
        /// the claims' precision) is `within`.
        #[arg(long, default_value_t = 0)]
        t_ulps: u64,
        /// The renderer ignores hits closer than T: every claim is judged on
        /// the interval from the larger of its case's tmin and T (read as a
        /// case number, in the case's precision). A case whose tmax is below
        /// T is an error row.
        #[arg(long, value_name = "T", allow_hyphen_values = true)]
        tmin: Option<String>,
        /// The claims' numbers are f64 answers (a caster that computes in
        /// f64 on an f32 mesh): f32 cases are judged in f64, the case
        /// widened exactly, `t_nearest` and every ulps figure in f64.
        #[arg(long, value_name = "f64", value_parser = ["f64"])]
        claims_arith: Option<String>,
        /// Resolve closest_hit cases' relative mesh paths against DIR
        /// instead of the claims file's folder (standard input: the current
        /// folder).
        #[arg(long, value_name = "DIR")]
        mesh_dir: Option<PathBuf>,
        /// Write the summary as DIR/report.md and DIR/report.json.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        /// Exit 0 even when claims are wrong (exploratory runs).
        #[arg(long)]
        no_fail: bool,
        /// Judge only shard K of N (0-based) of the input: the claims whose
        /// case index i (the INDEX of the `name` TEST/CLASS/INDEX[/MEMBER]
        /// that `rayproof cases` writes) has i % N == K, the very claims of
        /// `cases --shard K/N`, a mesh group whole; `auto` takes K and N
        /// from a Slurm array job or a Kubernetes Indexed Job, as `campaign
        /// --shard auto` does.
        ///
        /// Lines of other shards are read, not judged, and get no row (the
        /// summary counts them). A line whose name gives no index is an
        /// error row in the shard of its line number (l % N == K), so that
        /// exactly one of the N shards reports it. The report records the
        /// shard.
        #[arg(long, value_parser = parse_shard, value_name = "K/N|auto")]
        shard: Option<(u64, u64)>,
        /// Worker threads (default: all cores; at most 8 × max(cores, 8)).
        #[arg(long)]
        threads: Option<usize>,
        #[command(flatten)]
        conventions: cmd::ConventionArgs,
    },
    /// Write every generated hard case, ready for another renderer to answer.
    ///
    /// For each test and class, the cases of global indices 0..COUNT (of
    /// this shard), in the case format, one a line: mesh groups whole, each
    /// member carrying `group` (shared by the triangles of one ray) and
    /// `class`. With --arith f64 the cases are f64 (`arith: "f64"`), and the
    /// classes that trouble f64 code are added (near_boundary_f64,
    /// huge_tiny_f64, far_offset_f64). The same seed gives the same cases.
    Cases {
        /// Tests, comma-separated (default: all).
        #[arg(long, value_delimiter = ',')]
        tests: Vec<String>,
        /// Classes, comma-separated (default: all classes of each test).
        #[arg(long, value_delimiter = ',')]
        classes: Vec<String>,
        /// Cases per test and class.
        #[arg(long, default_value_t = 100)]
        count: u64,
        /// Seed of the deterministic generators.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Write only shard K of N (0-based): the indices i with i % N == K;
        /// `auto` takes K and N from a Slurm array job or a Kubernetes
        /// Indexed Job, as `campaign --shard auto` does (see `rayproof
        /// campaign --help`).
        #[arg(long, value_parser = parse_shard, default_value = "0/1", value_name = "K/N|auto")]
        shard: (u64, u64),
        /// The precision of the inputs written: f32 or f64.
        #[arg(long, default_value = "f32", value_parser = parse_precision)]
        arith: rayproof::arith::Precision,
        /// Write to this file instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write closest_hit cases aimed at this OBJ mesh (its shared
        /// edges and vertices, its silhouette, rays nearly in a face's
        /// plane, secondary rays spawned from its surface, random rays)
        /// instead of the tests' generated cases; each case names the mesh
        /// by this path (and its SHA-256), so answer and judge them from
        /// the same folder. Classes: mesh_edge, mesh_vertex, silhouette,
        /// near_parallel, spawn, random.
        #[arg(long, value_name = "FILE.obj")]
        mesh: Option<PathBuf>,
        #[command(flatten)]
        conventions: cmd::ConventionArgs,
    },
    #[cfg(feature = "rug")]
    /// Manage the curated corpus of hard cases (corpus/TEST/*.jsonl).
    Corpus {
        #[command(subcommand)]
        command: CorpusCommand,
    },
    #[cfg(feature = "rug")]
    /// Run the differential campaign: hard cases against every f32 form and the exact oracles.
    ///
    /// For every test and every class of generated hard case (rays through
    /// vertices, along edges, parallel to faces, huge and tiny coordinates,
    /// shared mesh edges, ...), each f32 form is compared with the exact
    /// test: agreement, false hits, false misses, wrong winding numbers, the
    /// t error in ulps, and how far each disagreement lies from the
    /// boundary. The exact oracles are cross-checked on the same cases
    /// (fast exact vs the rug reference, slab vs naive slab, barycentric vs
    /// Plücker, crossing vs winding, ray_polygon vs barycentric); any
    /// disagreement there is a bug, and the exit code is then 1.
    ///
    /// Writes OUT/report.json, OUT/report.md and OUT/cases/TEST.jsonl (the
    /// worst cases of every cell, in the case format, with `expect` filled
    /// in, so `rayproof check` reproduces each), and prints the Markdown
    /// table. `rayproof campaign merge A.json B.json ...` combines shard
    /// reports; it refuses shards that overlap, miss part of the campaign,
    /// come from different plans, do not add up, or whose parts contradict
    /// each other (timings against counts, histograms against their
    /// maxima, samples against the generators, failures against their
    /// count, an unknown field), naming the file and the field. A report
    /// is not signed: these checks catch an edit, not a consistent forgery.
    #[command(args_conflicts_with_subcommands = true)]
    Campaign {
        #[command(subcommand)]
        merge: Option<CampaignCommand>,
        #[command(flatten)]
        args: cmd::campaign::Args,
    },
    #[cfg(feature = "rug")]
    /// Draw a robustness map: where a form decides wrongly around a hard case.
    ///
    /// Takes one hard case (a ray through a mesh's shared edge or vertex, a
    /// point on a polygon's edge or vertex, a ray along a box's edge, ...)
    /// and varies two of its inputs over ULPS × ULPS consecutive f32 values
    /// (the ray origin's two coordinates across the ray, or the point's x
    /// and y). Each cell is coloured by what the form decides against the
    /// exact test: correct miss (light grey), correct hit (light blue),
    /// correct several hits (blue, where the exact ray touches several
    /// triangles), false hit (orange), false miss or hole (red), extra hits
    /// (purple), wrong member (brown), wrong winding (green). The exact
    /// boundary is drawn in black. Prints the counts as one JSON line.
    ///
    /// Sizes are limited, and a size over a limit is refused before any work
    /// (exit 2): ULPS even, 2 to 4096; SCALE 1 to 16; the picture ULPS ×
    /// SCALE at most 4096 pixels a side (201 MB); ULPS × ULPS × the case's
    /// primitives at most 16777216 decisions (a 4096 map of one primitive,
    /// about 30 s).
    ///
    /// rayproof map --test barycentric --form textbook --around edge --ulps 256 --out map.png
    Map(cmd::map::Args),
    #[cfg(feature = "rug")]
    /// Render a scene with the course's ray-caster command line (`rayproof render -help`).
    ///
    /// rayproof render -input scene.txt -size 200 200 -output out.png
    /// [-depth 9 10 depth.png] [-normals normals.png] [--arith f32|exact|both]
    /// [--diff diff.png] [--stats]
    #[command(disable_help_flag = true)]
    Render {
        /// The course-style arguments, passed through as given.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// The commands of the full build, in a build without `rug`: named, so
    /// that the error says how to get them.
    #[cfg(not(feature = "rug"))]
    #[command(external_subcommand)]
    NeedsRug(Vec<String>),
}

/// The commands only the full build has (they need the GMP reference).
#[cfg(not(feature = "rug"))]
const RUG_COMMANDS: [&str; 4] = ["campaign", "corpus", "map", "render"];

#[cfg(feature = "rug")]
#[derive(Subcommand)]
enum CorpusCommand {
    /// Add cases to the corpus: minimised, with `expect` from the exact oracle.
    ///
    /// Reads case files (a campaign's cases/TEST.jsonl, a fuzz crash turned
    /// into a case by scripts/crash-to-corpus.sh, any case file; `-` for
    /// standard input). Each case is shrunk while the set of f32 forms that
    /// disagree with the exact answer, and any invariant failure, stay the
    /// same; `expect` is filled in from the exact oracle; `name` and `note`
    /// are kept, given, or derived. The entry is appended to
    /// DIR/TEST/TOPIC.jsonl. The whole batch is checked first (every case
    /// readable, no name already in the corpus or given twice) and only
    /// then written, each file replaced atomically: a refused batch adds
    /// nothing. Concurrent adds are serialised by a lock on
    /// DIR/.rayproof-corpus.lock: none loses another's cases, and a name
    /// is admitted once across every topic.
    Add {
        /// The case files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The name of the entry (only with a single case).
        #[arg(long)]
        name: Option<String>,
        /// A one-line note saying why the case is hard.
        #[arg(long)]
        note: Option<String>,
        /// The corpus folder.
        #[arg(long, default_value = "corpus")]
        dir: PathBuf,
        /// The file within the test's folder (without .jsonl): letters,
        /// digits, `_`, `-` and `.`, not starting with `.`.
        #[arg(long, default_value = "added")]
        topic: String,
        /// Keep the case as it is instead of minimising it.
        #[arg(long)]
        no_minimise: bool,
    },
}

#[cfg(feature = "rug")]
#[derive(Subcommand)]
enum CampaignCommand {
    /// Merge shard reports (report.json files) into one report.
    Merge {
        /// The shard reports.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
        /// Where to write the merged report.json, report.md and cases/.
        #[arg(long, default_value = "out/merged")]
        out: PathBuf,
        /// Accept reports stopped by --time before their case count; the
        /// merged report is then marked partial.
        #[arg(long)]
        partial: bool,
    },
}

/// `--arith f32|f64`.
fn parse_cross_check(s: &str) -> std::result::Result<rayproof::check::CrossCheck, String> {
    rayproof::check::CrossCheck::from_name(s).ok_or_else(|| {
        format!(
            "{s:?} is not one of {}",
            rayproof::check::CrossCheck::NAMES.join(", ")
        )
    })
}

fn parse_precision(s: &str) -> std::result::Result<rayproof::arith::Precision, String> {
    rayproof::arith::Precision::from_name(s).ok_or_else(|| format!("{s:?} is not f32 or f64"))
}

/// `--shard K/N`, parsed as the reports record it, or `--shard auto`,
/// read from the batch engine's variables (noted on standard error).
pub(crate) fn parse_shard(s: &str) -> std::result::Result<(u64, u64), String> {
    let a = rayproof::harness::shard::parse_arg(s, |v| {
        std::env::var_os(v).map(|x| x.to_string_lossy().into_owned())
    })
    .map_err(|e| e.to_string())?;
    if s == "auto" {
        note!(
            "--shard auto: shard {}/{} ({})",
            a.shard.0,
            a.shard.1,
            a.source
        );
    }
    Ok(a.shard)
}

fn main() -> ExitCode {
    // GMP through mimalloc too (see the allocator above): first, while no
    // rug number exists and no other thread runs.
    #[cfg(feature = "rug")]
    // SAFETY: nothing has used GMP yet, and this is the only thread.
    unsafe {
        rayproof::exact::route_gmp_allocations();
    }
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check {
            files,
            threads,
            conventions,
            cross_check,
        } => cmd::threads(*threads)
            .and_then(|n| cmd::check::run(files, n, conventions, *cross_check)),
        Command::Judge {
            files,
            t_ulps,
            tmin,
            claims_arith,
            mesh_dir,
            report,
            no_fail,
            shard,
            threads,
            conventions,
        } => cmd::threads(*threads).and_then(|n| {
            cmd::judge::run(
                files,
                &cmd::judge::Flags {
                    opts: rayproof::judge::Options {
                        t_ulps: *t_ulps,
                        claims_f64: claims_arith.is_some(),
                    },
                    tmin: tmin.as_deref(),
                    mesh_dir: mesh_dir.as_deref(),
                    report: report.as_deref(),
                    no_fail: *no_fail,
                    shard: *shard,
                },
                n,
                conventions,
            )
        }),
        Command::Cases {
            tests,
            classes,
            count,
            seed,
            shard,
            arith,
            out,
            mesh,
            conventions,
        } => cmd::cases::run(
            &cmd::cases::Plan {
                tests: if tests.is_empty() {
                    TEST_NAMES.iter().map(|s| s.to_string()).collect()
                } else {
                    tests.clone()
                },
                classes: classes.clone(),
                count: *count,
                seed: *seed,
                shard: *shard,
                precision: *arith,
                mesh: mesh.as_ref().map(|m| m.to_string_lossy().into_owned()),
                mesh_name: None,
                max_mesh_bytes: conventions.max_mesh_bytes,
                conventions: conventions.defaults(),
            },
            out.as_deref(),
        ),
        #[cfg(feature = "rug")]
        Command::Corpus {
            command:
                CorpusCommand::Add {
                    files,
                    name,
                    note,
                    dir,
                    topic,
                    no_minimise,
                },
        } => cmd::corpus::add(
            files,
            name.as_deref(),
            note.as_deref(),
            dir,
            topic,
            !no_minimise,
        ),
        #[cfg(feature = "rug")]
        Command::Campaign {
            merge:
                Some(CampaignCommand::Merge {
                    reports,
                    out,
                    partial,
                }),
            ..
        } => cmd::campaign::merge(reports, out, *partial),
        #[cfg(feature = "rug")]
        Command::Campaign { merge: None, args } => cmd::campaign::run(args),
        #[cfg(feature = "rug")]
        Command::Map(args) => cmd::map::run(args),
        #[cfg(feature = "rug")]
        Command::Render { args } => {
            rayproof::render::cli::run(args).map_err(|e| anyhow::anyhow!("{e}"))
        }
        #[cfg(not(feature = "rug"))]
        Command::NeedsRug(args) => Err(match args.first().map(String::as_str) {
            Some(c) if RUG_COMMANDS.contains(&c) => anyhow::anyhow!(
                "`{c}` needs the GMP reference oracle, and this rayproof was built without \
                 the `rug` feature (check, judge and cases only): build the full one with \
                 `cargo build --release` (GMP needs m4; see the README's Prerequisites)"
            ),
            Some(c) => anyhow::anyhow!(
                "no command `{c}`: this rayproof (built without `rug`) has check, judge and \
                 cases; see `rayproof --help`"
            ),
            None => anyhow::anyhow!("no command given: see `rayproof --help`"),
        }),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // Not eprintln!, which panics when stderr is closed: the error
            // is the message, and the exit code still says it.
            note!("rayproof: {e:#}");
            ExitCode::from(2)
        }
    }
}
