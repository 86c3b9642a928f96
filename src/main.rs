//! The `rayproof` command line.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use rayproof::{case, check};
use std::io::Write;
use std::path::PathBuf;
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
    /// Decide every case of a case file exactly and in f32, one JSON line per case.
    ///
    /// FILE is JSONL (one case a line), one JSON object, or an array of
    /// objects, in the format of shared/spec/cases.md; `-` reads standard
    /// input. Each output line holds the exact verdict (t as a reduced
    /// fraction p/q, t_f32, location), the f32 verdict of the slides' form,
    /// the other f32 forms under "variants", `agree` and `t_ulps`. A line
    /// that cannot be read prints {"line": N, "error": "..."}; the exit code
    /// is then 1, after every other line has been checked. With `expect`
    /// in a case, `expect_ok` says whether the exact verdict matches it, and
    /// a mismatch also makes the exit code 1.
    Check {
        /// The case file.
        file: PathBuf,
    },
}

fn read_input(path: &PathBuf) -> Result<String> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s).context("reading standard input")?;
        Ok(s)
    } else {
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
    }
}

fn run_check(file: &PathBuf) -> Result<ExitCode> {
    let text = read_input(file)?;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut failed = false;
    for (line, item) in case::parse_file(&text) {
        let value = match item {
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
        writeln!(out, "{value}")?;
    }
    out.flush()?;
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check { file } => run_check(file),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("rayproof: {e:#}");
            ExitCode::from(2)
        }
    }
}
