//! `judge_all`: a batch of claims judged as `rayproof judge` judges a
//! file, with its summary and report.

use crate::numbers::line_of;
use crate::{Reading, judge_row, row_to_py};
use oracle::arith::Precision;
use oracle::judge::{Judged, Options, Summary};
use oracle::mesh::DEFAULT_MAX_BYTES;
use oracle::stream::is_blank_or_comment;
use pyo3::exceptions::{PyOSError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use rayon::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Claims judged per batch handed to the worker threads (the GIL is
/// released while they judge).
const CHUNK: usize = 1024;

/// A judged batch of claims: the rows, and the summary `rayproof judge`
/// prints and writes with `--report`.
///
/// * `rows`: one dict per claim, in order, as `judge()` gives it (`line`
///   is the claim's position from 1); an unreadable claim is an error row
///   `{"line": N, "error": ...}` (`None` when `keep_rows=False`).
/// * `summary`: the report, as a dict mirroring `report.json`: `claims`,
///   `errors`, `verdicts` (totals), `cells` (`"test/class"` → `claims`,
///   `verdicts`, `t_ulps_hist` over `T_ULPS_BUCKETS`, `t_within`,
///   `t_ulps_max`, `cracks`, `grazes`), `group_totals` (`groups`, holes as
///   `cracks`, `grazes` and `holes_other`, `single`, `multiple`, `misses`)
///   and `groups` (the census of every group that is a hole).
/// * `text`: the summary the CLI prints on standard error; `markdown`:
///   `report.md`.
/// * `failed`: whether any row is an error or any verdict not `correct`
///   (the CLI's exit status 1).
#[pyclass(frozen, name = "Judgement", module = "rayproof")]
pub struct Judgement {
    rows: Option<Py<PyList>>,
    summary: Value,
    report_json: String,
    markdown: String,
    text: String,
    failed: bool,
}

/// Writes `report.json` and `report.md` to `dir` (made if missing).
fn write_report(dir: &Path, json: &str, markdown: &str) -> PyResult<()> {
    let fail = |what: &str, e: std::io::Error| {
        PyOSError::new_err(format!("{what} {}: {e}", dir.display()))
    };
    std::fs::create_dir_all(dir).map_err(|e| fail("making", e))?;
    std::fs::write(dir.join("report.json"), json).map_err(|e| fail("writing report.json in", e))?;
    std::fs::write(dir.join("report.md"), markdown).map_err(|e| fail("writing report.md in", e))
}

#[pymethods]
impl Judgement {
    /// One dict per claim, in order (`None` when judged with `keep_rows=False`).
    #[getter]
    fn rows(&self, py: Python<'_>) -> Option<Py<PyList>> {
        self.rows.as_ref().map(|r| r.clone_ref(py))
    }

    /// The report as a dict (a new one each time), mirroring `report.json`.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::numbers::to_py(py, &self.summary, &mut Vec::new())
    }

    /// The summary as the CLI prints it on standard error.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The report as Markdown tables (`report.md`).
    #[getter]
    fn markdown(&self) -> &str {
        &self.markdown
    }

    /// Whether any row is an error or any verdict is not `correct`.
    #[getter]
    fn failed(&self) -> bool {
        self.failed
    }

    /// Writes `report.json` and `report.md` into the folder `dir` (made if
    /// missing), as `rayproof judge --report DIR` does.
    fn write_report(&self, dir: PathBuf) -> PyResult<()> {
        write_report(&dir, &self.report_json, &self.markdown)
    }

    fn __repr__(&self) -> String {
        let first = self.text.lines().next().unwrap_or("");
        format!("<rayproof.Judgement: {first}>")
    }
}

/// Judges a batch of claims, as `rayproof judge` judges a file: a row per
/// claim and the summary (see `help(rayproof.Judgement)`).
///
/// `claims` is any iterable of claims (dicts or JSON line strs, as for
/// `judge()`; an open claim file works: blank and comment lines are
/// skipped). Claims are numbered by position from 1; one that cannot be
/// read — a float that is no f32 value in an f32 case, a field the format
/// does not know — is an error row and the batch goes on. Members of a
/// mesh group (cases sharing `group`) are censused together: a hole (no
/// member claimed where the exact test hits one) is classed as a crack or
/// a graze. `t_ulps` is the tolerance counted as `within`; `report_dir`
/// writes `report.json` and `report.md` there; `keep_rows=False` keeps
/// only the summary (memory flat in the batch's length). The other
/// keywords are `exact()`'s. The claims are judged on worker threads, the
/// GIL released.
#[pyfunction]
#[pyo3(signature = (claims, t_ulps = 0, *, report_dir = None, keep_rows = true, cull = None, tie = None, tmin_open = None, base = None, max_mesh_bytes = DEFAULT_MAX_BYTES))]
#[allow(clippy::too_many_arguments)]
pub fn judge_all(
    py: Python<'_>,
    claims: &Bound<'_, PyAny>,
    t_ulps: u64,
    report_dir: Option<PathBuf>,
    keep_rows: bool,
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
    base: Option<PathBuf>,
    max_mesh_bytes: u64,
) -> PyResult<Judgement> {
    if claims.is_instance_of::<PyString>() || claims.is_instance_of::<PyDict>() {
        return Err(PyTypeError::new_err(
            "judge_all takes an iterable of claims (a list, a generator, an open file); \
             judge() takes one claim",
        ));
    }
    let reading = Reading::new(cull, tie, tmin_open, base, max_mesh_bytes)?;
    let opts = Options {
        t_ulps,
        ..Default::default()
    };
    let mut summary = Summary::new(t_ulps);
    let rows = keep_rows.then(|| PyList::empty(py));
    let mut items = claims.try_iter()?;
    let mut position = 0usize;
    loop {
        let mut chunk: Vec<(usize, Result<String, String>)> = Vec::with_capacity(CHUNK);
        let mut taken = 0;
        for item in items.by_ref().take(CHUNK) {
            let item = item?;
            taken += 1;
            position += 1;
            if let Ok(s) = item.cast::<PyString>()
                && is_blank_or_comment(s.to_str()?)
            {
                continue;
            }
            chunk.push((
                position,
                line_of(&item).map_err(|e| e.value(py).to_string()),
            ));
        }
        let judged: Vec<(Judged, Precision)> = py.detach(|| {
            chunk
                .par_iter()
                .map(|(n, line)| match line {
                    Ok(text) => judge_row(*n, text, &opts, &reading),
                    Err(e) => (Judged::error(*n, e.clone()), Precision::F32),
                })
                .collect()
        });
        for (j, precision) in &judged {
            // A member whose ray differs from its group's is an error row.
            let inconsistent = summary
                .add(j)
                .err()
                .map(|why| Judged::error(j.row.line.unwrap_or(0), why));
            if let Some(rows) = &rows {
                rows.append(row_to_py(
                    py,
                    inconsistent.as_ref().unwrap_or(j),
                    *precision,
                )?)?;
            }
        }
        if taken < CHUNK {
            break;
        }
    }
    let report = summary.report();
    let report_json = serde_json::to_string_pretty(&report)
        .map_err(|e| PyOSError::new_err(format!("internal error: {e}")))?;
    let markdown = report.markdown();
    if let Some(dir) = &report_dir {
        write_report(dir, &report_json, &markdown)?;
    }
    Ok(Judgement {
        rows: rows.map(Bound::unbind),
        summary: serde_json::to_value(&report).expect("a report always serializes"),
        report_json,
        markdown,
        text: report.text(),
        failed: summary.failed(),
    })
}
