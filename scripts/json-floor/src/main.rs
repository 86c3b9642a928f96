//! The floor a JSON-lines tool is held to: every line of a file parsed
//! into a generic `serde_json::Value` and written back, on one thread.
//! `scripts/throughput.py` times `rayproof check` and `rayproof judge`
//! beside it on the same lines.
//!
//! ```sh
//! cargo build --release --manifest-path scripts/json-floor/Cargo.toml
//! scripts/json-floor/target/release/json-floor cases.jsonl > /dev/null
//! ```
//!
//! A line that is not JSON is an error (exit 1), as it would be for the
//! tools it is a floor of; blank lines are skipped.

use std::io::{BufRead, BufReader, BufWriter, Write};

fn main() -> std::process::ExitCode {
    let Some(path) = std::env::args_os().nth(1) else {
        eprintln!("usage: json_floor FILE.jsonl");
        return std::process::ExitCode::from(2);
    };
    match run(std::path::Path::new(&path)) {
        Ok(lines) => {
            eprintln!("{lines} lines");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("json_floor: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(path: &std::path::Path) -> Result<u64, Box<dyn std::error::Error>> {
    let input = BufReader::with_capacity(1 << 16, std::fs::File::open(path)?);
    let mut out = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let mut lines = 0;
    for (n, line) in input.lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let value: serde_json::Value =
            serde_json::from_str(&line).map_err(|e| format!("line {}: {e}", n + 1))?;
        serde_json::to_writer(&mut out, &value)?;
        out.write_all(b"\n")?;
        lines += 1;
    }
    out.flush()?;
    Ok(lines)
}
