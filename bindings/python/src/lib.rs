//! # rayproof-python: the exact ray-casting oracle as the Python module `rayproof`
//!
//! Built with maturin (`pip install ./bindings/python`, or `maturin build
//! --release -m bindings/python/Cargo.toml` and `pip install` the wheel),
//! on the rug-free library: no GMP, no m4, a build of minutes. The module
//! offers what the CLI does, so that a renderer's own Python test suite
//! can call the oracle:
//!
//! * `rayproof.exact(case)`: the row `rayproof check` prints for a case (a
//!   dict, or a JSON line string), as a dict: `row["exact"]` holds `hit`,
//!   `t` (the exact fraction `"p/q"`), `t_f32` (f32 cases) or `t_nearest`
//!   (f64 cases: the exact `t` correctly rounded), `location`, …
//! * `rayproof.judge(claim, t_ulps=0)`: the row `rayproof judge` prints for
//!   a claim (a case plus `"claim": {"hit": ..., "t": ...}`).
//! * `rayproof.judge_all(claims, t_ulps=0, report_dir=None)`: a batch
//!   judged as `rayproof judge` judges a file, as a `Judgement`: `.rows`,
//!   `.summary` (a dict mirroring `report.json`: verdicts per test × class,
//!   the `t` histogram, holes as cracks and grazes, single and multiple
//!   hits per group), `.text` (the summary the CLI prints), `.markdown`,
//!   `.failed`; `report_dir` writes `report.json` and `report.md`.
//! * `rayproof.cases(tests=None, classes=None, count=100, seed=1,
//!   arith="f32", shard=(0, 1), lines=False, mesh=None, cull=None,
//!   tie=None, tmin_open=None)`: the cases `rayproof cases` writes, as
//!   dicts, or (`lines=True`) as the very lines it writes; `mesh=PATH`
//!   writes closest_hit cases aimed at an OBJ mesh.
//! * `rayproof.Scene(vertices, triangles)` / `Scene.from_obj(path)`: a
//!   mesh and its hierarchy, built once; `scene.closest_hit(origin, dir,
//!   tmin, tmax, cull=..., tmin_open=...)` the exact closest hit (`t` as
//!   `"p/q"`, `t_nearest`, every triangle at it in `prims`, `location`,
//!   `front_face`).
//! * `rayproof.check_json(case)`, `rayproof.judge_json(claim, t_ulps=0)`:
//!   the rows as JSON text, error rows included (never raising for a bad
//!   case); `rayproof.to_line(case)`: the JSON line a dict is sent as.
//!
//! `exact`, `judge`, `judge_all` and the JSON forms take the CLI's
//! conventions as keywords (`cull`, `tie`, `tmin_open`: for every case
//! that states none of its own), `base` (the folder a relative mesh path
//! starts from) and `max_mesh_bytes`.
//!
//! ## Numbers: no double rounding
//!
//! Python floats are f64. The case format's f32 cases mean every
//! coordinate as an f32, and a decimal is rounded once, straight to f32.
//! So the module never rounds a float on the way in:
//!
//! * In a dict, a float is the exact binary value it is. In an f32 case
//!   (no `"arith"`, or `"f32"`) each coordinate (those of the test's
//!   fields: a ray, a box, a triangle, a polygon, a mesh's vertices) and
//!   the claimed `t` must be exactly an f32 value, or `ValueError` says
//!   which field is not; round it first if you mean it
//!   (`struct.unpack("f", struct.pack("f", x))[0]`, or
//!   `float(numpy.float32(x))`). Ints are exact (the reader rounds an
//!   int's decimal once). A number-like object (a numpy scalar, a
//!   `Decimal`, a `Fraction`) must be exactly a float. In an f64 case
//!   (`"arith": "f64"`) any float is exact. `-0.0` keeps its sign; NaN and
//!   infinities reach the case reader, which rejects them naming the field.
//! * A JSON line string is read as the CLI reads it: decimals rounded once
//!   to the case's precision, hex floats and `"bits:0x…"` exact. Pass the
//!   line when you have decimal text for f32 values.
//! * A `Scene`'s vertices and rays follow the same rule in the scene's
//!   precision (`arith="f32"` by default).
//!
//! On the way out, the floats of a row that hold values of the case's
//! precision (`t_f32`, `t_nearest`, each form's `t`, the coordinates of
//! the dicts `cases()` gives, a scene's `vertices`) are those exact
//! values: the row's shortest decimal is read back in that precision, then
//! widened to a Python float without rounding. Other numbers are as
//! `json.loads` reads them (ints as ints).
//!
//! ## Errors
//!
//! `exact` and `judge` raise `ValueError` with the message an error row
//! would carry (an unreadable case, an unknown claim field, …);
//! `judge_all` makes such a claim an error row and goes on, as the CLI
//! does; `cases` raises `ValueError` for an unknown test or class. A value
//! of a type JSON has no form for raises `TypeError` naming the field. The
//! rug-free library leaves a few f64 inputs (spread over hundreds of
//! binades) to the GMP reference; for those the module raises
//! `ValueError` saying so (build with `--features rug` to decide them).

#![warn(missing_docs)]

mod batch;
mod numbers;
mod rays;
mod scene;

use numbers::{case_to_py, line_of};
use oracle::arith::Precision;
use oracle::case::{ConventionDefaults, ReadContext, parse_any_in};
use oracle::harness::export::{Plan, case_lines};
use oracle::judge::{Judged, Options};
use oracle::mesh::DEFAULT_MAX_BYTES;
use oracle::query::{Cull, Tie};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString};
use serde_json::Value;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// `cull` as the case format names it: `"none"` or `"back"`.
pub(crate) fn cull_named(name: &str) -> PyResult<Cull> {
    match name {
        "none" => Ok(Cull::None),
        "back" => Ok(Cull::Back),
        other => Err(PyValueError::new_err(format!(
            "cull is \"none\" or \"back\", not {other:?}"
        ))),
    }
}

/// `tie` as the case format names it: `"left_down"` or `"right_up"`.
fn tie_named(name: &str) -> PyResult<Tie> {
    match name {
        "left_down" => Ok(Tie::LeftDown),
        "right_up" => Ok(Tie::RightUp),
        other => Err(PyValueError::new_err(format!(
            "tie is \"left_down\" or \"right_up\", not {other:?}"
        ))),
    }
}

/// The conventions stated for every case (a case's own field wins; one
/// that does not apply to a case's test is not applied), as the CLI's
/// `--cull`, `--tie`, `--tmin-open`.
pub(crate) fn defaults(
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
) -> PyResult<ConventionDefaults> {
    Ok(ConventionDefaults {
        cull: cull.map(cull_named).transpose()?,
        tie: tie.map(tie_named).transpose()?,
        tmin_open,
        tmin_floor: None,
    })
}

/// How cases are read: the folder a closest_hit case's relative mesh path
/// starts from, the largest mesh file read, the conventions stated for
/// every case.
pub(crate) struct Reading {
    base: PathBuf,
    max_mesh_bytes: u64,
    defaults: ConventionDefaults,
}

impl Reading {
    /// The reading the keyword arguments state (`base` `None`: the current
    /// folder).
    pub(crate) fn new(
        cull: Option<&str>,
        tie: Option<&str>,
        tmin_open: Option<bool>,
        base: Option<PathBuf>,
        max_mesh_bytes: u64,
    ) -> PyResult<Reading> {
        // Absolute, so that a mesh path names the same file however the
        // process's folder changes later: the library keeps a mesh it has
        // read by the path it was named by.
        let base = base.unwrap_or_else(|| PathBuf::from("."));
        let base = std::path::absolute(&base).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("base {}: {e}", base.display()))
        })?;
        Ok(Reading {
            base,
            max_mesh_bytes,
            defaults: defaults(cull, tie, tmin_open)?,
        })
    }

    /// The library's read context.
    pub(crate) fn context(&self) -> ReadContext<'_> {
        ReadContext {
            base: &self.base,
            max_mesh_bytes: self.max_mesh_bytes,
            defaults: self.defaults,
        }
    }
}

/// Runs `f`, turning a panic into its message. The module is built
/// without GMP (rug), and the library panics where only the rug
/// reference decides: f64 inputs spread over hundreds of binades (f32
/// inputs always fit its exact stage).
pub(crate) fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_string());
        Err(if message.contains("rug feature") {
            format!(
                "{message}: this module is built without GMP; build it with the `rug` feature \
                 (MATURIN_PEP517_ARGS=\"--features rug\" pip install ./bindings/python) to decide such inputs"
            )
        } else {
            format!("internal error: {message}")
        })
    })
}

/// The check row of a case line, with the line's parsed case.
fn check_row(line: &str, reading: &Reading) -> Result<(oracle::case::AnyCase, Value), String> {
    guarded(|| {
        let case = parse_any_in(line, &reading.context()).map_err(|e| e.to_string())?;
        let row = oracle::check::check_row(1, &case).map_err(|e| e.to_string())?;
        let value = serde_json::to_value(row).map_err(|e| e.to_string())?;
        Ok((case, value))
    })
}

fn error_row(line: usize, message: &str) -> Value {
    serde_json::json!({"line": line, "error": message})
}

/// Decides a case exactly: the row `rayproof check` prints for it, as a dict.
///
/// `case` is a dict (floats taken as the exact values they are: in an f32
/// case they must be f32 values) or a JSON line str (decimals rounded
/// once to the case's precision). Raises ValueError for an unreadable case.
///
/// Keywords, as the CLI's flags: `cull` ("none" or "back"), `tie`
/// ("left_down" or "right_up") and `tmin_open` (bool) for every case that
/// states none of its own and whose test they apply to; `base`, the folder
/// a closest_hit case's relative mesh path starts from (default: the
/// current folder); `max_mesh_bytes`, the largest mesh file read.
///
/// >>> r = rayproof.exact({"query": "barycentric",
/// ...     "ray": {"origin": [0.25, 0.5, -1], "dir": [0, 0, 1]},
/// ...     "triangle": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]})
/// >>> r["exact"]["hit"], r["exact"]["t"], r["exact"]["t_f32"], r["exact"]["location"]
/// (True, '1/1', 1.0, 'interior')
#[pyfunction]
#[pyo3(signature = (case, *, cull = None, tie = None, tmin_open = None, base = None, max_mesh_bytes = DEFAULT_MAX_BYTES))]
fn exact<'py>(
    py: Python<'py>,
    case: &Bound<'py, PyAny>,
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
    base: Option<PathBuf>,
    max_mesh_bytes: u64,
) -> PyResult<Bound<'py, PyAny>> {
    let reading = Reading::new(cull, tie, tmin_open, base, max_mesh_bytes)?;
    let line = line_of(case)?;
    let (case, row) = py
        .detach(|| check_row(&line, &reading))
        .map_err(PyValueError::new_err)?;
    numbers::row_to_py(py, row, &|p| oracle::rows::check_float(&case, p))
}

/// One claim line judged as `judge --t-ulps T_ULPS` judges it (line 1).
fn judge_one(line: &str, t_ulps: u64, reading: &Reading) -> (Judged, Precision) {
    let opts = Options {
        t_ulps,
        ..Default::default()
    };
    judge_row(1, line, &opts, reading)
}

/// The judged claim line `line` (numbered `n`), and the claim's precision.
pub(crate) fn judge_row(
    n: usize,
    line: &str,
    opts: &Options,
    reading: &Reading,
) -> (Judged, Precision) {
    let judged = guarded(|| {
        Ok(oracle::judge::judge_line_in(
            n,
            line,
            opts,
            &reading.context(),
        ))
    })
    .unwrap_or_else(|e| Judged::error(n, e));
    let precision = oracle::case::parse_raw(line)
        .map_or(Precision::F32, |raw| oracle::rows::line_precision(&raw));
    (judged, precision)
}

/// A judge row as a dict, `exact.t_nearest` in the claim's `precision`.
pub(crate) fn row_to_py<'py>(
    py: Python<'py>,
    j: &Judged,
    precision: Precision,
) -> PyResult<Bound<'py, PyAny>> {
    numbers::row_to_py(py, j.value(), &|p| oracle::rows::judge_float(precision, p))
}

/// Judges a renderer's claim: the row `rayproof judge --t-ulps T_ULPS`
/// prints for it, as a dict.
///
/// `claim` is a case plus `"claim": {"hit": bool, "t": float, ...}`, as a
/// dict or a JSON line str; the claimed `t` is in the case's precision (an
/// f32 case's `t` must be an f32 value); a closest_hit claim may name its
/// `prim`. `verdict` is correct, false_hit, false_miss, wrong_prim,
/// wrong_location, wrong_winding or wrong_crossings; `t_ulps` is the
/// claimed `t`'s distance from the exact one, `within` whether it is at
/// most `t_ulps`. Raises ValueError where the CLI prints an error row.
/// The keywords are `exact()`'s. For a batch and its summary (holes,
/// counts per test × class, the `t` histogram, report files), see
/// `judge_all`.
#[pyfunction]
#[pyo3(signature = (claim, t_ulps = 0, *, cull = None, tie = None, tmin_open = None, base = None, max_mesh_bytes = DEFAULT_MAX_BYTES))]
#[allow(clippy::too_many_arguments)]
fn judge<'py>(
    py: Python<'py>,
    claim: &Bound<'py, PyAny>,
    t_ulps: u64,
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
    base: Option<PathBuf>,
    max_mesh_bytes: u64,
) -> PyResult<Bound<'py, PyAny>> {
    let reading = Reading::new(cull, tie, tmin_open, base, max_mesh_bytes)?;
    let line = line_of(claim)?;
    let (j, precision) = py.detach(|| judge_one(&line, t_ulps, &reading));
    if let Some(e) = &j.row.error {
        return Err(PyValueError::new_err(e.clone()));
    }
    row_to_py(py, &j, precision)
}

/// The row `rayproof check` prints for a case (dict or JSON line str), as
/// JSON text; an unreadable case gives the error row, `{"line": 1, "error": ...}`.
/// The keywords are `exact()`'s.
#[pyfunction]
#[pyo3(signature = (case, *, cull = None, tie = None, tmin_open = None, base = None, max_mesh_bytes = DEFAULT_MAX_BYTES))]
fn check_json(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
    base: Option<PathBuf>,
    max_mesh_bytes: u64,
) -> PyResult<String> {
    let reading = Reading::new(cull, tie, tmin_open, base, max_mesh_bytes)?;
    let line = line_of(case)?;
    Ok(py
        .detach(|| check_row(&line, &reading))
        .map_or_else(|e| error_row(1, &e), |(_, row)| row)
        .to_string())
}

/// The row `rayproof judge --t-ulps T_ULPS` prints for a claim (dict or
/// JSON line str), as JSON text; an unreadable claim gives the error row.
/// The keywords are `exact()`'s.
#[pyfunction]
#[pyo3(signature = (claim, t_ulps = 0, *, cull = None, tie = None, tmin_open = None, base = None, max_mesh_bytes = DEFAULT_MAX_BYTES))]
#[allow(clippy::too_many_arguments)]
fn judge_json(
    py: Python<'_>,
    claim: &Bound<'_, PyAny>,
    t_ulps: u64,
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
    base: Option<PathBuf>,
    max_mesh_bytes: u64,
) -> PyResult<String> {
    let reading = Reading::new(cull, tie, tmin_open, base, max_mesh_bytes)?;
    let line = line_of(claim)?;
    let (j, _) = py.detach(|| judge_one(&line, t_ulps, &reading));
    Ok(j.value().to_string())
}

/// The JSON line a case (or claim) dict is sent to the oracle as: every
/// float exactly (an f32 case's floats must be f32 values), `-0.0` signed.
#[pyfunction]
fn to_line(case: &Bound<'_, PyAny>) -> PyResult<String> {
    line_of(case)
}

/// Names given as a comma-separated str or a sequence of str.
/// A case line read as the CLI reads it, as a dict: each coordinate of the
/// case (a ray, a triangle, a mesh's vertices, `tmin`, `tmax`, …) is the
/// exact float of the case's precision its text names (a decimal rounded
/// once, a hex float or `"bits:0x…"` exactly), widened to a Python float
/// without rounding; other numbers as `json.loads` reads them. Raises
/// ValueError naming the field for a line that is not a readable case
/// (its geometry is not checked: `exact` does that).
///
/// This is the number reader a renderer adapter needs to trace the very
/// ray the oracle decides (`rayproof.renderers` uses it).
///
/// >>> rayproof.read_case('{"query": "closest_hit", "mesh": "m.obj", '
/// ...     '"ray": {"origin": [0.1, 0, -1], "dir": ["0x1p-2", 0, 1]}}')["ray"]
/// {'origin': [0.10000000149011612, 0.0, -1.0], 'dir': [0.25, 0.0, 1.0]}
#[pyfunction]
fn read_case<'py>(py: Python<'py>, line: &str) -> PyResult<Bound<'py, PyAny>> {
    numbers::case_to_py(py, line)
}

fn names(v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(Vec::new());
    };
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s
            .to_str()?
            .split(',')
            .map(|x| x.trim().to_string())
            .filter(|x| !x.is_empty())
            .collect());
    }
    v.extract::<Vec<String>>().map_err(|_| {
        PyTypeError::new_err("tests and classes are a comma-separated str or a list of str")
    })
}

/// The generated hard cases, exactly as `rayproof cases` writes them.
///
/// For each test (default: all) and class (default: every class of each
/// test), the cases of indices 0..count of the shard `(k, n)`; mesh groups
/// whole (members share `group`); each case carries `class` and `name`.
/// `arith="f64"` gives f64 cases and adds the f64-only classes. Returns
/// dicts (coordinates as the exact floats of the case's precision), or with
/// `lines=True` the JSON lines themselves.
///
/// `mesh="bunny.obj"` (a path) writes closest_hit cases aimed at that OBJ
/// mesh instead (its shared edges and vertices, its silhouette, rays
/// nearly in a face's plane, secondary rays spawned from its surface,
/// random rays: classes mesh_edge, mesh_vertex, silhouette,
/// near_parallel, spawn, random), f32, each naming the mesh by the path as
/// given and its SHA-256: judge them from the same folder (or pass
/// `base=`). `cull`, `tie` and `tmin_open` are written into every case
/// they apply to, as `rayproof cases --cull/--tie/--tmin-open` does.
///
/// As in the CLI, a mesh file named by cases (here, or in the cases
/// `exact` and `judge` read) is read once per process by the path it is
/// named by: a file changed in place, or a relative path named again
/// after `os.chdir`, is not read again. `Scene.from_obj` reads the file
/// each time it is called.
#[pyfunction]
#[pyo3(signature = (tests = None, classes = None, count = 100, seed = 1, arith = "f32", shard = (0, 1), lines = false, *, mesh = None, cull = None, tie = None, tmin_open = None, max_mesh_bytes = DEFAULT_MAX_BYTES))]
#[allow(clippy::too_many_arguments)]
fn cases<'py>(
    py: Python<'py>,
    tests: Option<&Bound<'py, PyAny>>,
    classes: Option<&Bound<'py, PyAny>>,
    count: u64,
    seed: u64,
    arith: &str,
    shard: (u64, u64),
    lines: bool,
    mesh: Option<PathBuf>,
    cull: Option<&str>,
    tie: Option<&str>,
    tmin_open: Option<bool>,
    max_mesh_bytes: u64,
) -> PyResult<Bound<'py, PyList>> {
    let precision = match arith {
        "f32" => Precision::F32,
        "f64" => Precision::F64,
        other => {
            return Err(PyValueError::new_err(format!(
                "arith is \"f32\" or \"f64\", not {other:?}"
            )));
        }
    };
    let mut tests = names(tests)?;
    let mesh = match mesh {
        None => None,
        Some(path) => {
            if tests.iter().any(|t| t != "closest_hit") {
                return Err(PyValueError::new_err(format!(
                    "mesh= writes closest_hit cases: drop tests={tests:?}"
                )));
            }
            Some(
                path.to_str()
                    .ok_or_else(|| {
                        PyValueError::new_err(format!(
                            "mesh {}: a case names its mesh by a UTF-8 path",
                            path.display()
                        ))
                    })?
                    .to_string(),
            )
        }
    };
    if tests.is_empty() {
        tests = Plan::default().tests;
    }
    let plan = Plan {
        tests,
        classes: names(classes)?,
        count,
        seed,
        shard,
        precision,
        mesh,
        mesh_name: None,
        max_mesh_bytes,
        conventions: defaults(cull, tie, tmin_open)?,
    };
    let written = py
        .detach(|| guarded(|| case_lines(&plan).map_err(|e| e.to_string())))
        .map_err(PyValueError::new_err)?;
    let out = PyList::empty(py);
    for line in written {
        if lines {
            out.append(line)?;
        } else {
            out.append(case_to_py(py, &line)?)?;
        }
    }
    Ok(out)
}

/// rayproof: the exact ray-casting oracle (see help(rayproof.exact),
/// help(rayproof.judge), help(rayproof.judge_all), help(rayproof.cases),
/// help(rayproof.Scene)).
///
/// Numbers: a float in a dict is the exact value it is; in an f32 case
/// (the default precision) it must be an f32 value. Pass a JSON line str
/// to have decimals rounded once to f32, as the case format says.
#[pymodule(name = "_native")]
fn rayproof_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULT_MAX_MESH_BYTES", DEFAULT_MAX_BYTES)?;
    m.add("T_ULPS_BUCKETS", oracle::judge::T_ULPS_BUCKETS.to_vec())?;
    m.add("RUG", cfg!(feature = "rug"))?;
    m.add_function(wrap_pyfunction!(exact, m)?)?;
    m.add_function(wrap_pyfunction!(judge, m)?)?;
    m.add_function(wrap_pyfunction!(batch::judge_all, m)?)?;
    m.add_function(wrap_pyfunction!(cases, m)?)?;
    m.add_function(wrap_pyfunction!(check_json, m)?)?;
    m.add_function(wrap_pyfunction!(judge_json, m)?)?;
    m.add_function(wrap_pyfunction!(to_line, m)?)?;
    m.add_function(wrap_pyfunction!(read_case, m)?)?;
    m.add_class::<batch::Judgement>()?;
    m.add_class::<scene::Scene>()?;
    Ok(())
}
