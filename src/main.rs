//! The `rayproof` command line.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use rayproof::harness::{campaign, generate, report};
use rayproof::{TEST_NAMES, case, check};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Verified ray-casting predicates: f32 against exact rational arithmetic.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Decide every case of case files exactly and in f32, one JSON line per case.
    ///
    /// Each FILE is JSONL (one case a line), one JSON object, or an array of
    /// objects, in the format of shared/spec/cases.md; `-` reads standard
    /// input. Each output line holds the exact verdict (t as a reduced
    /// fraction p/q, t_f32, location), the f32 verdict of the slides' form,
    /// the other f32 forms under "variants", `agree` and `t_ulps`. A line
    /// that cannot be read prints {"line": N, "error": "..."}; the exit code
    /// is then 1, after every other line has been checked. With `expect`
    /// in a case, `expect_ok` says whether the exact verdict matches it, and
    /// a mismatch also makes the exit code 1.
    Check {
        /// Case files, or folders searched for *.jsonl and *.json files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Manage the curated corpus of hard cases (corpus/TEST/*.jsonl).
    Corpus {
        #[command(subcommand)]
        command: CorpusCommand,
    },
    /// Run the differential campaign: hard cases against every f32 form and the exact oracles.
    ///
    /// For every test and every class of generated hard case (rays through
    /// vertices, along edges, parallel to faces, huge and tiny coordinates,
    /// shared mesh edges, ...), each f32 form is compared with the exact
    /// test: agreement, false hits, false misses, wrong winding numbers, the
    /// t error in ulps, and how far each disagreement lies from the
    /// boundary. The exact oracles are cross-checked on the same cases
    /// (slab vs naive slab, barycentric vs Plücker, crossing vs winding,
    /// ray_polygon vs barycentric); any disagreement there is a bug, and the
    /// exit code is then 1.
    ///
    /// Writes OUT/report.json, OUT/report.md and OUT/cases/TEST.jsonl (the
    /// worst cases of every cell, in the case format, with `expect` filled
    /// in, so `rayproof check` reproduces each), and prints the Markdown
    /// table. `rayproof campaign merge A.json B.json ...` combines shard
    /// reports.
    #[command(args_conflicts_with_subcommands = true)]
    Campaign {
        #[command(subcommand)]
        merge: Option<CampaignCommand>,
        #[command(flatten)]
        args: CampaignArgs,
    },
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
}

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
    /// DIR/TEST/TOPIC.jsonl. A name already in the corpus is refused.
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
        /// The file within the test's folder (without .jsonl).
        #[arg(long, default_value = "added")]
        topic: String,
        /// Keep the case as it is instead of minimising it.
        #[arg(long)]
        no_minimise: bool,
    },
}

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
    },
}

#[derive(clap::Args)]
struct CampaignArgs {
    /// Tests to run, comma-separated (default: all): slab, crossing, winding, barycentric, plucker, ray_polygon.
    #[arg(long, value_delimiter = ',')]
    tests: Vec<String>,
    /// Classes to run, comma-separated (default: all classes of each test). `--list-classes` shows them.
    #[arg(long, value_delimiter = ',')]
    classes: Vec<String>,
    /// Cases per test and class (default 5000; unlimited with --time alone).
    #[arg(long)]
    cases: Option<u64>,
    /// Seed of the deterministic generators.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop after about this many seconds in all (shared evenly by the tests).
    #[arg(long)]
    time: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only shard K of N (0-based), a disjoint deterministic slice of every class.
    #[arg(long, value_parser = parse_shard, default_value = "0/1")]
    shard: (u64, u64),
    /// Output folder.
    #[arg(long, default_value = "out/campaign")]
    out: PathBuf,
    /// List the tests and classes, then exit.
    #[arg(long)]
    list_classes: bool,
}

fn parse_shard(s: &str) -> std::result::Result<(u64, u64), String> {
    let (k, n) = s.split_once('/').ok_or("expected K/N, e.g. 0/4")?;
    let k: u64 = k
        .trim()
        .parse()
        .map_err(|_| format!("shard index {k:?} is not a number"))?;
    let n: u64 = n
        .trim()
        .parse()
        .map_err(|_| format!("shard count {n:?} is not a number"))?;
    if n == 0 || k >= n {
        return Err(format!("shard {k}/{n}: need 0 <= K < N"));
    }
    Ok((k, n))
}

fn read_input(path: &Path) -> Result<String> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
            .context("reading standard input")?;
        Ok(s)
    } else {
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
    }
}

/// The case files named: files as given, folders searched (sorted) for
/// `*.jsonl` and `*.json`.
fn case_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found = Vec::new();
            let mut stack = vec![p.clone()];
            while let Some(d) = stack.pop() {
                for entry in
                    std::fs::read_dir(&d).with_context(|| format!("reading {}", d.display()))?
                {
                    let path = entry?.path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if path
                        .extension()
                        .is_some_and(|e| e == "jsonl" || e == "json")
                    {
                        found.push(path);
                    }
                }
            }
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

fn run_check(paths: &[PathBuf]) -> Result<ExitCode> {
    let files = case_files(paths)?;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut failed = false;
    for file in &files {
        let text = read_input(file)?;
        for (line, item) in case::parse_file(&text) {
            let mut value = match item {
                Ok(c) => {
                    let r = check::report(line, &c);
                    failed |= r.get("expect_ok") == Some(&serde_json::Value::Bool(false));
                    r
                }
                Err(e) => {
                    failed = true;
                    check::error_line(line, &e)
                }
            };
            if files.len() > 1
                && let Some(o) = value.as_object_mut()
            {
                o.insert("file".into(), file.display().to_string().into());
            }
            writeln!(out, "{value}")?;
        }
    }
    out.flush()?;
    Ok(if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

fn corpus_names(dir: &Path) -> Result<std::collections::BTreeSet<String>> {
    let mut names = std::collections::BTreeSet::new();
    if dir.exists() {
        for file in case_files(&[dir.to_path_buf()])? {
            for (_, item) in case::parse_file(&std::fs::read_to_string(&file)?) {
                if let Ok(c) = item
                    && let Some(n) = c.name()
                {
                    names.insert(n.to_string());
                }
            }
        }
    }
    Ok(names)
}

fn run_corpus_add(
    files: &[PathBuf],
    name: Option<&str>,
    note: Option<&str>,
    dir: &Path,
    topic: &str,
    minimise: bool,
) -> Result<ExitCode> {
    let mut cases = Vec::new();
    for file in case_files(files)? {
        for (line, item) in case::parse_file(&read_input(&file)?) {
            let c = item.with_context(|| format!("{}:{line}", file.display()))?;
            cases.push(c);
        }
    }
    anyhow::ensure!(!cases.is_empty(), "no cases in the files given");
    anyhow::ensure!(
        name.is_none() || cases.len() == 1,
        "--name names one case, but {} were given",
        cases.len()
    );
    let mut names = corpus_names(dir)?;
    for c in &cases {
        let entry = rayproof::harness::minimise::corpus_entry(c, name, note, minimise);
        let entry_name = entry.name().unwrap_or_default().to_string();
        anyhow::ensure!(
            !names.contains(&entry_name),
            "the corpus already has a case named {entry_name:?}; give --name"
        );
        names.insert(entry_name.clone());
        let folder = dir.join(entry.query.name());
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("creating {}", folder.display()))?;
        let path = folder.join(format!("{topic}.jsonl"));
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)?;
        writeln!(f, "{}", case::write_case(&entry))?;
        eprintln!("added {entry_name} to {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn write_report(r: &campaign::Report, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out.join("cases"))
        .with_context(|| format!("creating {}", out.display()))?;
    let json = serde_json::to_string_pretty(r)?;
    std::fs::write(out.join("report.json"), json).context("writing report.json")?;
    std::fs::write(out.join("report.md"), report::markdown(r)).context("writing report.md")?;
    for test in TEST_NAMES {
        let lines = campaign::sample_cases(r, test);
        let path = out.join("cases").join(format!("{test}.jsonl"));
        if lines.is_empty() {
            let _ = std::fs::remove_file(&path);
        } else {
            std::fs::write(&path, lines.join("\n") + "\n")
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

fn finish(r: &campaign::Report, out: &Path) -> Result<ExitCode> {
    write_report(r, out)?;
    println!("{}", report::markdown(r));
    eprintln!(
        "wrote {0}/report.json, {0}/report.md and the worst cases to {0}/cases/",
        out.display()
    );
    if r.failures_total > 0 {
        eprintln!(
            "rayproof: BUG: {} exact cross-check failures (see the report); exit 1",
            r.failures_total
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

fn run_campaign(args: &CampaignArgs) -> Result<ExitCode> {
    use std::io::IsTerminal;
    if args.list_classes {
        for test in TEST_NAMES {
            println!("{test}: {}", generate::class_names(test).join(", "));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let tests: Vec<String> = if args.tests.is_empty() {
        TEST_NAMES.iter().map(|s| s.to_string()).collect()
    } else {
        args.tests.clone()
    };
    for t in &tests {
        anyhow::ensure!(
            TEST_NAMES.contains(&t.as_str()),
            "unknown test {t:?}; the tests are {}",
            TEST_NAMES.join(", ")
        );
    }
    for c in &args.classes {
        anyhow::ensure!(
            tests
                .iter()
                .any(|t| generate::class_names(t).contains(&c.as_str())),
            "class {c:?} belongs to none of the tests run; see --list-classes"
        );
    }
    if let Some(n) = args.threads {
        anyhow::ensure!(n > 0, "--threads must be at least 1");
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()?;
    }
    if let Some(t) = args.time {
        anyhow::ensure!(
            t.is_finite() && t > 0.0,
            "--time must be a positive number of seconds"
        );
    }
    let plan = campaign::Plan {
        tests: tests.clone(),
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
    let bar = if std::io::stdout().is_terminal() {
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
    finish(&r, &args.out)
}

fn run_merge(reports: &[PathBuf], out: &Path) -> Result<ExitCode> {
    let mut merged: Option<campaign::Report> = None;
    for path in reports {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let r: campaign::Report = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a campaign report", path.display()))?;
        match &mut merged {
            None => merged = Some(r),
            Some(m) => {
                anyhow::ensure!(
                    m.seed == r.seed,
                    "{} has seed {}, the others {}: shards of different campaigns",
                    path.display(),
                    r.seed,
                    m.seed
                );
                anyhow::ensure!(
                    m.cases_per_class == r.cases_per_class,
                    "{} ran a different case count",
                    path.display()
                );
                anyhow::ensure!(
                    !r.shards.iter().any(|s| m.shards.contains(s)),
                    "{} repeats shard {:?}",
                    path.display(),
                    r.shards
                );
                m.merge(&r);
            }
        }
    }
    finish(&merged.expect("clap requires one report"), out)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check { files } => run_check(files),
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
        } => run_corpus_add(
            files,
            name.as_deref(),
            note.as_deref(),
            dir,
            topic,
            !no_minimise,
        ),
        Command::Campaign {
            merge: Some(CampaignCommand::Merge { reports, out }),
            ..
        } => run_merge(reports, out),
        Command::Campaign { merge: None, args } => run_campaign(args),
        Command::Render { args } => {
            rayproof::render::cli::run(args).map_err(|e| anyhow::anyhow!("{e}"))
        }
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // Not eprintln!, which panics when stderr is closed: the error
            // is the message, and the exit code still says it.
            let _ = writeln!(std::io::stderr(), "rayproof: {e:#}");
            ExitCode::from(2)
        }
    }
}
