//! The commands of the `rayproof` binary that stream case files:
//! `check`, `judge`, `cases`, and what they share.

#[cfg(feature = "rug")]
pub mod campaign;
pub mod cases;
pub mod check;
#[cfg(feature = "rug")]
pub mod corpus;
pub mod judge;
#[cfg(feature = "rug")]
pub mod map;

use anyhow::{Context, Result, bail};
use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

/// The exit status when standard output is closed under us (a reader such
/// as `head` stopped reading): quiet, as the Unix tools' SIGPIPE death is.
pub const BROKEN_PIPE: u8 = 141;

/// Worker threads for a command: all cores by default; an explicit count
/// must be at least 1 and at most 8 × max(cores, 8) (more only costs).
pub(crate) fn threads(asked: Option<usize>) -> Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match asked {
        None => Ok(cores),
        Some(0) => bail!("--threads must be at least 1"),
        Some(n) if n > 8 * cores.max(8) => bail!(
            "--threads {n} is more than 8 × max(cores, 8) on this machine of {cores} cores: at most {}",
            8 * cores.max(8)
        ),
        Some(n) => Ok(n),
    }
}

/// Whether an I/O error means the reader of our output has gone.
pub(crate) fn is_broken_pipe(e: &io::Error) -> bool {
    e.kind() == io::ErrorKind::BrokenPipe
}

/// The exit status of an output error: quiet for a broken pipe, else the
/// error is reported.
pub(crate) fn output_failure(e: io::Error, what: &str) -> Result<ExitCode> {
    if is_broken_pipe(&e) {
        Ok(ExitCode::from(BROKEN_PIPE))
    } else {
        bail!("writing {what}: {e}")
    }
}

/// A buffered standard output that rows are written to.
pub(crate) fn stdout() -> io::BufWriter<io::StdoutLock<'static>> {
    io::BufWriter::with_capacity(1 << 16, io::stdout().lock())
}

/// One JSON row and its newline, as bytes (made on a worker thread, so
/// that the writer only copies).
pub(crate) fn row_bytes(row: &impl serde::Serialize) -> Vec<u8> {
    let mut v = serde_json::to_vec(row).expect("a row always serializes");
    v.push(b'\n');
    v
}

/// Writes a row made by [`row_bytes`]; a broken pipe exits as in
/// [`exit_if_gone`].
pub(crate) fn write_bytes(out: &mut impl Write, row: &[u8]) -> io::Result<()> {
    exit_if_gone(out.write_all(row))
}

/// Passes `r` on, except that a broken pipe exits at once with
/// [`BROKEN_PIPE`]: when the reader of standard output has gone, as a
/// Unix tool killed by SIGPIPE does: nothing is left to say, and waiting
/// for more input (a slow pipe) would only hang.
pub(crate) fn exit_if_gone(r: io::Result<()>) -> io::Result<()> {
    match r {
        Err(e) if is_broken_pipe(&e) => std::process::exit(i32::from(BROKEN_PIPE)),
        r => r,
    }
}

/// `dir` exists as a directory (created if need be): checked before any work.
pub(crate) fn ensure_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!("{} exists and is not a directory", dir.display());
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let probe = dir.join(".rayproof-write-test");
    std::fs::write(&probe, b"").with_context(|| format!("{} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// The conventions a command states for every line (a line's own field
/// wins; a convention that does not apply to a line's test is not applied).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ConventionArgs {
    /// Triangles and polygons: `back` keeps only hits on the front face
    /// (D · n < 0, n = (b − a) × (c − a)), `none` is two-sided (the
    /// default). A line's own `cull` wins.
    #[arg(long, value_name = "SIDE", value_parser = ["none", "back"])]
    pub cull: Option<String>,
    /// 2D tests and ray_polygon: how a point on an edge or level with a
    /// vertex counts — `left_down` (the default: nudged by (−δ, −ε)) or
    /// `right_up` (nudged by (+δ, +ε), as PNPOLY decides). A line's own
    /// `tie` wins.
    #[arg(long, value_name = "RULE", value_parser = ["left_down", "right_up"])]
    pub tie: Option<String>,
    /// Ray tests: the interval is (tmin, tmax], so a hit at exactly t = tmin
    /// does not count (Embree's and Mitsuba's default). A line's own
    /// `tmin_open` wins.
    #[arg(long)]
    pub tmin_open: bool,
    /// The largest mesh file (a closest_hit case's OBJ) read, in bytes;
    /// a larger one is an error naming it.
    #[arg(long, value_name = "BYTES", default_value_t = rayproof::mesh::DEFAULT_MAX_BYTES)]
    pub max_mesh_bytes: u64,
}

impl ConventionArgs {
    /// The conventions stated for every line.
    pub(crate) fn defaults(&self) -> rayproof::case::ConventionDefaults {
        use rayproof::query::{Cull, Tie};
        rayproof::case::ConventionDefaults {
            cull: self
                .cull
                .as_deref()
                .map(|c| if c == "back" { Cull::Back } else { Cull::None }),
            tie: self.tie.as_deref().map(|t| {
                if t == "right_up" {
                    Tie::RightUp
                } else {
                    Tie::LeftDown
                }
            }),
            tmin_open: self.tmin_open.then_some(true),
            tmin_floor: None,
        }
    }
}
