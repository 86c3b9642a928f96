//! `rayproof campaign` and `campaign merge`: the differential campaign,
//! its output folder checked before any work, its shards merged only
//! when they make one whole campaign.

use super::{ensure_dir, output_failure, stdout};
use anyhow::{Context, Result, bail};
use rayproof::TEST_NAMES;
use rayproof::files::write_atomic;
use rayproof::harness::{campaign, generate, report};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The arguments of `rayproof campaign`.
#[derive(clap::Args)]
pub struct Args {
    #[arg(long, value_delimiter = ',', help = format!(
        "Tests to run, comma-separated (default: all): {}.",
        rayproof::TEST_NAMES.join(", ")
    ))]
    pub tests: Vec<String>,
    /// Classes to run, comma-separated (default: all classes of each test). `--list-classes` shows them.
    #[arg(long, value_delimiter = ',')]
    pub classes: Vec<String>,
    /// Cases per test and class (default 5000; unlimited with --time alone).
    #[arg(long)]
    pub cases: Option<u64>,
    /// Seed of the deterministic generators.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Stop after about this many seconds in all (shared evenly by the tests).
    #[arg(long)]
    pub time: Option<f64>,
    /// Worker threads (default: all cores; at most 8 × max(cores, 8)).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only shard K of N (0-based), a disjoint deterministic slice of
    /// every class; `auto` takes K and N from the batch engine.
    ///
    /// `auto` in a Slurm array job (sbatch --array=MIN-MAX[:STEP]): K =
    /// (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP,
    /// N = SLURM_ARRAY_TASK_COUNT (so --array=1-8 runs shards 0/8 .. 7/8;
    /// IDs not evenly spaced, as in --array=1,2,5, are refused). In a
    /// Kubernetes Indexed Job: K = JOB_COMPLETION_INDEX, N =
    /// RAYPROOF_SHARD_COUNT, which the manifest sets to the Job's
    /// completions (Kubernetes does not tell a pod the count). Set in a
    /// Slurm array, RAYPROOF_SHARD_COUNT must equal SLURM_ARRAY_TASK_COUNT;
    /// both engines' variables set must agree. No engine's variables, a
    /// value that is not a number or an index not below the count is an
    /// error (exit 2). The shard found is noted on standard error and
    /// recorded in the report as K/N, so `campaign merge` takes the
    /// reports as it takes given shards (scripts/campaign.sbatch,
    /// scripts/campaign-job.yaml).
    #[arg(long, value_parser = crate::parse_shard, default_value = "0/1", value_name = "K/N|auto")]
    pub shard: (u64, u64),
    /// Output folder.
    #[arg(long, default_value = "out/campaign")]
    pub out: PathBuf,
    /// List the tests and classes, then exit.
    #[arg(long)]
    pub list_classes: bool,
}

/// Writes report.json, report.md and cases/ into `out` (checked by
/// [`ensure_dir`] before the work).
fn write_report(r: &campaign::Report, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out.join("cases"))
        .with_context(|| format!("creating {}/cases", out.display()))?;
    let json = serde_json::to_string_pretty(r)?;
    // Each file replaced whole (written beside, flushed, renamed): a
    // writer stopped half way leaves the old report, not half of a new one.
    let replace = |path: &Path, bytes: &[u8]| {
        write_atomic(path, |w| w.write_all(bytes))
            .with_context(|| format!("writing {}", path.display()))
    };
    replace(&out.join("report.json"), json.as_bytes())?;
    replace(&out.join("report.md"), report::markdown(r).as_bytes())?;
    for test in TEST_NAMES {
        let lines = campaign::sample_cases(r, test);
        let path = out.join("cases").join(format!("{test}.jsonl"));
        if lines.is_empty() {
            let _ = std::fs::remove_file(&path);
        } else {
            replace(&path, (lines.join("\n") + "\n").as_bytes())?;
        }
    }
    Ok(())
}

/// Writes the report files first, then prints the Markdown (a closed
/// standard output loses nothing).
fn finish(r: &campaign::Report, out: &Path) -> Result<ExitCode> {
    write_report(r, out)?;
    note!(
        "wrote {0}/report.json, {0}/report.md and the worst cases to {0}/cases/",
        out.display()
    );
    let mut o = stdout();
    match writeln!(o, "{}", report::markdown(r)).and_then(|()| o.flush()) {
        // The work is in the files: a reader that has gone loses nothing.
        Err(e) if super::is_broken_pipe(&e) => {}
        Err(e) => return output_failure(e, "standard output"),
        Ok(()) => {}
    }
    if r.failures_total > 0 {
        note!(
            "rayproof: BUG: {} exact cross-check failures (see the report); exit 1",
            r.failures_total
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

fn list_classes() -> Result<ExitCode> {
    let mut o = stdout();
    let written = TEST_NAMES
        .iter()
        .try_for_each(|test| writeln!(o, "{test}: {}", generate::class_names(test).join(", ")))
        .and_then(|()| o.flush());
    match written {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) => output_failure(e, "standard output"),
    }
}

/// Runs `rayproof campaign`.
pub(crate) fn run(args: &Args) -> Result<ExitCode> {
    use std::io::IsTerminal;
    if args.list_classes {
        return list_classes();
    }
    let tests: Vec<String> = if args.tests.is_empty() {
        TEST_NAMES.iter().map(|s| s.to_string()).collect()
    } else {
        args.tests.clone()
    };
    // A test or class named twice would be run twice, into one report
    // whose counts no longer match its plan.
    for (option, names) in [("--tests", &tests), ("--classes", &args.classes)] {
        if let Some(n) = names
            .iter()
            .enumerate()
            .find_map(|(i, n)| names[..i].contains(n).then_some(n))
        {
            bail!("{option} names {n:?} twice");
        }
    }
    for t in &tests {
        if !TEST_NAMES.contains(&t.as_str()) {
            bail!(
                "unknown test {t:?}; the tests are {}",
                TEST_NAMES.join(", ")
            );
        }
    }
    for c in &args.classes {
        if !tests
            .iter()
            .any(|t| generate::class_names(t).contains(&c.as_str()))
        {
            bail!("class {c:?} belongs to none of the tests run; see --list-classes");
        }
    }
    if let Some(t) = args.time
        && !(t.is_finite() && t > 0.0)
    {
        bail!("--time must be a positive number of seconds");
    }
    let threads = super::threads(args.threads)?;
    // The output folder is checked before any work.
    ensure_dir(&args.out)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()?;
    let plan = campaign::Plan {
        tests,
        classes: args.classes.clone(),
        cases: args.cases.or(if args.time.is_some() {
            None
        } else {
            Some(5000)
        }),
        seed: args.seed,
        time: args.time,
        shard: args.shard,
    };
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new_spinner()
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} {elapsed} {prefix:12} {pos} queries ({per_sec}) {msg}",
        )
        .expect("valid template"),
    );
    let progress = |test: &str, done: u64, disagreements: u64| {
        bar.set_prefix(test.to_string());
        bar.set_position(done);
        bar.set_message(format!("{disagreements} f32 disagreements"));
    };
    let r = campaign::run(&plan, &progress);
    bar.finish_and_clear();
    if r.truncated {
        note!(
            "note: --time stopped the campaign before its case count; the report is marked \
             truncated (cases actually run are in cases_run)"
        );
    }
    finish(&r, &args.out)
}

/// Runs `rayproof campaign merge`.
pub(crate) fn merge(paths: &[PathBuf], out: &Path, partial: bool) -> Result<ExitCode> {
    ensure_dir(out)?;
    let mut reports = Vec::new();
    for path in paths {
        let bytes = rayproof::files::read_bounded(path, campaign::MAX_REPORT_BYTES)?;
        let r: campaign::Report = serde_json::from_slice(&bytes)
            .with_context(|| format!("{} is not a campaign report", path.display()))?;
        reports.push((path.display().to_string(), r));
    }
    let merged = campaign::merge_reports(&reports, partial).map_err(|e| anyhow::anyhow!(e))?;
    if merged.truncated {
        note!("note: merged time-truncated shards (--partial): the report is marked partial");
    }
    finish(&merged, out)
}
