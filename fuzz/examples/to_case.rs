//! Prints a fuzz input (a crash artifact, a corpus file) as a case line of
//! the shared format, so `rayproof corpus add` can take it:
//!
//! ```text
//! cargo run --manifest-path fuzz/Cargo.toml --example to_case -- TARGET FILE
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [target, file] = args.as_slice() else {
        eprintln!(
            "usage: to_case TARGET FILE   (TARGET: slab, crossing, winding, barycentric, plucker, ray_polygon)"
        );
        return ExitCode::from(2);
    };
    let data = match std::fs::read(file) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("to_case: reading {file}: {e}");
            return ExitCode::from(2);
        }
    };
    match rayproof_fuzz::decode(target, &data) {
        Some((query, _)) => {
            println!(
                "{}",
                rayproof::case::write_case(&rayproof::case::Case::new(query))
            );
            ExitCode::SUCCESS
        }
        None => {
            eprintln!(
                "to_case: {file} builds no valid {target} query (its input is rejected with a typed error)"
            );
            ExitCode::from(1)
        }
    }
}
