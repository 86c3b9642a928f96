//! `Scene.closest_hits`: the exact closest hit of many rays in one call,
//! read from and written to flat buffers (a numpy array, an
//! `array.array`), decided on worker threads with the GIL released.

use crate::numbers::{exact_in, v3, vec3};
use oracle::arith::{Precision, Real};
use oracle::geom::{IntervalOf, RayOf};
use oracle::query::closest_hit::engine::SceneOf;
use oracle::query::{Conventions, Location};
use pyo3::buffer::PyBuffer;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use rayon::prelude::*;

/// Rays per task handed to a worker thread.
const CHUNK: usize = 256;

/// The location codes of `closest_hits`' `location` column, in order.
pub const LOCATIONS: [&str; 3] = ["interior", "edge", "vertex"];

/// `n × 3` coordinates, row after row: from a buffer of float32 or
/// float64 (a C-ordered `(n, 3)` numpy array, or any buffer of `3n`
/// floats), else from a sequence of `[x, y, z]` (read as
/// `Scene.closest_hit` reads one). Each value must be a value of
/// `precision` (float32 buffers always are).
pub fn rows3(obj: &Bound<'_, PyAny>, name: &str, precision: Precision) -> PyResult<Vec<[f64; 3]>> {
    let py = obj.py();
    // Copied in C order (whatever the buffer's strides), then widened.
    fn rows<T: pyo3::buffer::Element + Copy>(
        b: &PyBuffer<T>,
        py: Python<'_>,
        name: &str,
        f: impl Fn(T) -> f64,
    ) -> PyResult<Vec<[f64; 3]>> {
        check_shape(b.shape(), name)?;
        let three = |c: &[T]| [f(c[0]), f(c[1]), f(c[2])];
        Ok(b.to_vec(py)?.chunks_exact(3).map(three).collect())
    }
    if let Ok(b) = PyBuffer::<f32>::get(obj) {
        return rows(&b, py, name, f64::from);
    }
    if let Ok(b) = PyBuffer::<f64>::get(obj) {
        let v = rows(&b, py, name, |x| x)?;
        if precision == Precision::F32 {
            for (i, r) in v.iter().enumerate() {
                for (k, &x) in r.iter().enumerate() {
                    exact_in(x, &|| format!("{name}[{i}][{k}]"), precision)?;
                }
            }
        }
        return Ok(v);
    }
    let items = obj.try_iter().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name} is a {}, not rows of 3 numbers (a float32 or float64 array of shape (n, 3), or a sequence of [x, y, z])",
            obj.get_type().name().map_or("?".into(), |n| n.to_string())
        ))
    })?;
    items
        .enumerate()
        .map(|(i, row)| vec3(&row?, &|| format!("{name}[{i}]"), precision))
        .collect()
}

/// A buffer's shape must be `(n, 3)`, or flat with a multiple of 3.
fn check_shape(shape: &[usize], name: &str) -> PyResult<()> {
    match shape {
        [_, 3] => Ok(()),
        [n] if n % 3 == 0 => Ok(()),
        _ => Err(PyValueError::new_err(format!(
            "{name} has shape {shape:?}, not (n, 3)"
        ))),
    }
}

/// One ray's answer, as the columns of `Scene.closest_hits` hold it.
#[derive(Clone, Copy)]
struct Row {
    t_nearest: f64,
    prim: i64,
    hit: u8,
    location: i8,
    front_face: i8,
}

impl Row {
    fn new(hit: bool, t: f64, prim: i64, l: Option<Location>, f: Option<bool>) -> Row {
        Row {
            t_nearest: t,
            prim,
            hit: u8::from(hit),
            location: match l {
                Some(Location::Interior) => 0,
                Some(Location::Edge) => 1,
                Some(Location::Vertex) => 2,
                _ => -1,
            },
            front_face: f.map_or(-1, i8::from),
        }
    }
}

/// The answers, a row a ray (one push a ray; the columns are taken out
/// once, in `columns`).
#[derive(Default)]
struct Columns {
    rows: Vec<Row>,
    /// With `full`: each ray's exact `t` and every triangle attaining it.
    exact: Vec<(Option<String>, Vec<u32>)>,
}

impl Columns {
    fn with_capacity(n: usize, full: bool) -> Columns {
        Columns {
            rows: Vec::with_capacity(n),
            exact: Vec::with_capacity(if full { n } else { 0 }),
        }
    }

    fn push(&mut self, hit: bool, t: f64, prim: i64, l: Option<Location>, f: Option<bool>) {
        self.rows.push(Row::new(hit, t, prim, l, f));
    }

    fn append(&mut self, mut o: Columns) {
        self.rows.append(&mut o.rows);
        self.exact.append(&mut o.exact);
    }
}

/// The answers of `rays` (origin, direction) in `scene`; the first ray
/// that is not a ray (a zero direction, a coordinate out of range) is an
/// error naming its index.
fn decide<F: Real>(
    scene: &SceneOf<F>,
    origins: &[[f64; 3]],
    dirs: &[[f64; 3]],
    (tmin, tmax): (f64, f64),
    c: &Conventions,
    full: bool,
) -> Result<Columns, String> {
    let interval =
        IntervalOf::<F>::new(F::from_f64(tmin), F::from_f64(tmax)).map_err(|e| e.to_string())?;
    let chunks: Vec<Result<Columns, String>> = origins
        .par_chunks(CHUNK)
        .zip(dirs.par_chunks(CHUNK))
        .enumerate()
        .map(|(k, (os, ds))| {
            let mut out = Columns::with_capacity(os.len(), full);
            for (i, (&o, &d)) in os.iter().zip(ds).enumerate() {
                let ray = RayOf::<F>::new(v3::<F>(o), v3::<F>(d))
                    .map_err(|e| format!("ray {}: {e}", k * CHUNK + i))?;
                if full {
                    let h = scene.closest_hit(&ray, &interval, c);
                    let t = h.t.as_ref().map_or(f64::NAN, |t| t.round::<F>().to_f64());
                    let prim = h.prims.first().map_or(-1, |&p| i64::from(p));
                    out.push(h.hit, t, prim, h.location, h.front_face);
                    out.exact
                        .push((h.t.as_ref().map(ToString::to_string), h.prims));
                } else {
                    match scene.closest_hit_rounded::<F>(&ray, &interval, c).0 {
                        None => out.push(false, f64::NAN, -1, None, None),
                        Some(h) => out.push(
                            true,
                            h.t.to_f64(),
                            i64::from(h.prim),
                            h.location,
                            h.front_face,
                        ),
                    }
                }
            }
            Ok(out)
        })
        .collect();
    let mut all = Columns::with_capacity(origins.len(), full);
    for c in chunks {
        all.append(c?);
    }
    Ok(all)
}

/// An `array.array` of `typecode` holding `bytes` (native order).
fn array<'py>(py: Python<'py>, typecode: &str, bytes: &[u8]) -> PyResult<Bound<'py, PyAny>> {
    let a = py.import("array")?.getattr("array")?.call1((typecode,))?;
    a.call_method1("frombytes", (PyBytes::new(py, bytes),))?;
    Ok(a)
}

/// The bytes of a column, in native order.
fn bytes<const W: usize>(rows: &[Row], to: impl Fn(&Row) -> [u8; W]) -> Vec<u8> {
    let mut out = Vec::with_capacity(rows.len() * W);
    for r in rows {
        out.extend_from_slice(&to(r));
    }
    out
}

/// The columns as the dict `Scene.closest_hits` returns.
fn columns<'py>(py: Python<'py>, c: Columns, full: bool) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let r = &c.rows;
    d.set_item("hit", array(py, "B", &bytes(r, |r| [r.hit]))?)?;
    let t = bytes(r, |r| r.t_nearest.to_ne_bytes());
    d.set_item("t_nearest", array(py, "d", &t)?)?;
    let prim = bytes(r, |r| r.prim.to_ne_bytes());
    d.set_item("prim", array(py, "q", &prim)?)?;
    let location = bytes(r, |r| r.location.to_ne_bytes());
    d.set_item("location", array(py, "b", &location)?)?;
    let front = bytes(r, |r| r.front_face.to_ne_bytes());
    d.set_item("front_face", array(py, "b", &front)?)?;
    if full {
        let (ts, prims): (Vec<Option<String>>, Vec<Vec<u32>>) = c.exact.into_iter().unzip();
        d.set_item("t", PyList::new(py, ts)?)?;
        d.set_item("prims", PyList::new(py, prims)?)?;
    }
    Ok(d)
}

/// Decides every ray and builds the dict (see `Scene.closest_hits`).
#[allow(clippy::too_many_arguments)]
pub fn run<'py, F: Real>(
    py: Python<'py>,
    scene: &SceneOf<F>,
    origins: &[[f64; 3]],
    dirs: &[[f64; 3]],
    ends: (f64, f64),
    c: &Conventions,
    full: bool,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    if origins.len() != dirs.len() {
        return Err(PyValueError::new_err(format!(
            "origins has {} rays and dirs {}",
            origins.len(),
            dirs.len()
        )));
    }
    let pool = match threads {
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyValueError::new_err(format!("threads={n}: {e}")))?,
        ),
        None => None,
    };
    let answers = py
        .detach(|| {
            crate::guarded(|| {
                let work = || decide(scene, origins, dirs, ends, c, full);
                match &pool {
                    Some(p) => p.install(work),
                    None => work(),
                }
            })
        })
        .map_err(PyValueError::new_err)?;
    columns(py, answers, full)
}
