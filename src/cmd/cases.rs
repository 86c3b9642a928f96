//! `rayproof cases`: every generated case of the chosen tests and
//! classes, in the case format, ready for another renderer to answer.
//! The lines come from [`rayproof::harness::export`] (shared with the
//! language bindings); this module writes them.

use super::{output_failure, stdout};
use anyhow::{Context, Result, bail};
pub use rayproof::harness::export::Plan;
use rayproof::harness::export::{PlanError, for_each_line, validate};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// A failure while writing: a refused plan or an output error.
enum Failure {
    Plan(PlanError),
    Io(std::io::Error),
}

impl From<PlanError> for Failure {
    fn from(e: PlanError) -> Self {
        Failure::Plan(e)
    }
}

/// Writes the plan's cases to `out` (a file, checked first) or standard
/// output.
pub(crate) fn run(plan: &Plan, out: Option<&Path>) -> Result<ExitCode> {
    validate(plan)?;
    // A case names its mesh relative to its own file's folder.
    let mut plan = plan.clone();
    if let (Some(mesh), Some(out)) = (&plan.mesh, out) {
        let folder = out.parent().filter(|d| !d.as_os_str().is_empty());
        plan.mesh_name = Some(relative_to(
            Path::new(mesh),
            folder.unwrap_or(Path::new(".")),
        )?);
    }
    let plan = &plan;
    let mut sink: Box<dyn Write> = match out {
        Some(p) => {
            if let Some(parent) = p.parent().filter(|d| !d.as_os_str().is_empty())
                && !parent.is_dir()
            {
                bail!(
                    "cannot write {}: {} is not a directory",
                    p.display(),
                    parent.display()
                );
            }
            Box::new(std::io::BufWriter::new(
                std::fs::File::create(p).with_context(|| format!("creating {}", p.display()))?,
            ))
        }
        None => Box::new(stdout()),
    };
    let result = for_each_line(plan, |l| {
        sink.write_all(l.as_bytes()).map_err(Failure::Io)?;
        sink.write_all(b"\n").map_err(Failure::Io)
    })
    .and_then(|w| sink.flush().map(|()| w).map_err(Failure::Io));
    let written = match result {
        Ok(w) => w,
        Err(Failure::Plan(e)) => return Err(e.into()),
        Err(Failure::Io(e)) => {
            return output_failure(
                e,
                out.map_or("standard output".to_string(), |p| p.display().to_string())
                    .as_str(),
            );
        }
    };
    note!("wrote {} cases", written.lines);
    if written.skipped > 0 {
        note!(
            "{} indices skipped: the generator found no valid case for them in 64 draws",
            written.skipped
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `target` as a path relative to the folder `base` (both made absolute
/// first): what a case file in `base` writes to name `target`.
fn relative_to(target: &Path, base: &Path) -> Result<String> {
    use std::path::Component;
    let target =
        std::fs::canonicalize(target).with_context(|| format!("--mesh {}", target.display()))?;
    let base = std::fs::canonicalize(base).with_context(|| format!("{}", base.display()))?;
    let (t, b): (Vec<Component>, Vec<Component>) =
        (target.components().collect(), base.components().collect());
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut rel = std::path::PathBuf::new();
    for _ in common..b.len() {
        rel.push("..");
    }
    for c in &t[common..] {
        rel.push(c.as_os_str());
    }
    Ok(rel.to_string_lossy().into_owned())
}
