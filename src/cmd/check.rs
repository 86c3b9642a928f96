//! `rayproof check`: one JSON row per case, in input order, streamed.

use super::{output_failure, row_bytes, stdout, write_bytes};
use anyhow::Result;
use rayproof::stream::{Records, catch_panic, internal_error, ordered_map, sources};
use rayproof::{case, check};
use serde_json::Value;
use std::path::PathBuf;
use std::process::ExitCode;

/// Checks every case of `paths`; exit status 1 when a line or a file was
/// in error, an `expect` did not hold, or an exact form disagreed with
/// the others (`cross_check`).
pub(crate) fn run(
    paths: &[PathBuf],
    threads: usize,
    read: &super::ConventionArgs,
    cross_check: check::CrossCheck,
) -> Result<ExitCode> {
    let (max_mesh_bytes, defaults) = (read.max_mesh_bytes, read.defaults());
    let srcs = sources(paths);
    let many = srcs.len() > 1;
    let records = Records::new(srcs);
    let out = std::cell::RefCell::new(stdout());
    let mut failed = false;
    let result = ordered_map(
        records,
        |r: &Records| r.has_buffered(),
        threads,
        256,
        |rec| {
            let file = (many || rec.line == 0).then(|| rec.file.to_string());
            let error = |line: usize, e: String| {
                let mut v = check::error_line(line, &e);
                if line == 0 {
                    v = serde_json::json!({"error": e});
                }
                if let (Some(f), Some(o)) = (&file, v.as_object_mut()) {
                    o.insert("file".into(), Value::String(f.clone()));
                }
                (row_bytes(&v), true)
            };
            let answer = || match &rec.text {
                Err(e) => error(rec.line, e.clone()),
                Ok(text) => match case::parse_any_in(
                    text,
                    &case::ReadContext::of_source(&rec.file, max_mesh_bytes, defaults),
                ) {
                    Err(e) => error(rec.line, e.to_string()),
                    Ok(c) => match check::check_row_with(rec.line, &c, cross_check) {
                        Err(e) => error(rec.line, e.to_string()),
                        Ok(mut row) => {
                            row.file = file.clone();
                            let bad =
                                row.expect_ok == Some(false) || !row.forms_disagree.is_empty();
                            (row_bytes(&row), bad)
                        }
                    },
                },
            };
            // A bug that panics on one line costs that line's row only.
            catch_panic(answer).unwrap_or_else(|msg| error(rec.line, internal_error(&msg)))
        },
        |(row, bad): (Vec<u8>, bool)| {
            failed |= bad;
            write_bytes(&mut *out.borrow_mut(), &row)
        },
        || super::exit_if_gone(std::io::Write::flush(&mut *out.borrow_mut())),
    );
    if let Err(e) = result {
        return output_failure(e, "standard output");
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}
