//! `rayproof.Scene`: a triangle mesh and its hierarchy, built once, and
//! the exact closest hit of any number of rays.

use crate::numbers::{coordinate, v3, vec3};
use crate::{cull_named, guarded};
use oracle::arith::{Precision, Real, Vec3Like};
use oracle::geom::{IntervalOf, RayOf};
use oracle::mesh::{DEFAULT_MAX_BYTES, FileError, MeshOf, read_obj_file};
use oracle::query::Conventions;
use oracle::query::closest_hit::engine::{ClosestHit, SceneOf};
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The scene in its precision.
enum Inner {
    F32(Arc<SceneOf<f32>>),
    F64(Arc<SceneOf<f64>>),
}

/// A triangle mesh and its hierarchy (a BVH), built once and queried many
/// times: `Scene(vertices, triangles)` or `Scene.from_obj(path)`, then
/// `scene.closest_hit(origin, dir)` for each ray.
///
/// `vertices` is a sequence of `[x, y, z]` (lists, tuples or a numpy
/// array), `triangles` a sequence of `[i, j, k]` 0-based vertex indices;
/// a triangle's index in it is its `prim`. `arith="f32"` (the default: a
/// renderer's mesh) takes each float as the exact value it is, so it must
/// be an f32 value (round it first: `numpy.float32`, or
/// `struct.unpack("f", struct.pack("f", x))[0]`), else ValueError names
/// it; ints are rounded once to f32. `arith="f64"` takes any float.
///
/// >>> scene = rayproof.Scene([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],
/// ...                        [[0, 1, 2], [1, 3, 2]])
/// >>> hit = scene.closest_hit([0.5, 0.5, -1], [0, 0, 1])
/// >>> hit["prims"], hit["t"], hit["location"]
/// ([0, 1], '1/1', 'edge')
#[pyclass(frozen, name = "Scene", module = "rayproof")]
pub struct Scene {
    inner: Inner,
    sha256: Option<String>,
}

fn precision_named(arith: &str) -> PyResult<Precision> {
    match arith {
        "f32" => Ok(Precision::F32),
        "f64" => Ok(Precision::F64),
        other => Err(PyValueError::new_err(format!(
            "arith is \"f32\" or \"f64\", not {other:?}"
        ))),
    }
}

fn inline<F: Real>(vertices: &[[f64; 3]], triangles: Vec<[u32; 3]>) -> PyResult<SceneOf<F>> {
    let mesh = MeshOf::<F>::new(vertices.iter().map(|&v| v3::<F>(v)).collect(), triangles)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(SceneOf::new(mesh))
}

/// The triangles' indices: each a sequence of three ints.
fn triangles_of(triangles: &Bound<'_, PyAny>) -> PyResult<Vec<[u32; 3]>> {
    let mut out = Vec::new();
    for (i, t) in triangles.try_iter()?.enumerate() {
        let t = t?;
        let name = || format!("triangles[{i}]");
        let ks: Vec<Bound<'_, PyAny>> = if t.is_instance_of::<PyString>() {
            Vec::new()
        } else {
            t.try_iter()
                .map_err(|_| PyTypeError::new_err(format!("{} is not 3 vertex indices", name())))?
                .collect::<PyResult<_>>()?
        };
        if ks.len() != 3 {
            return Err(PyValueError::new_err(format!(
                "{} is not 3 vertex indices",
                name()
            )));
        }
        let mut tri = [0u32; 3];
        for (k, x) in ks.iter().enumerate() {
            tri[k] = x.extract::<u32>().map_err(|_| {
                PyValueError::new_err(format!(
                    "{}[{k}] = {} is not a vertex index (an int from 0 to 2^32 - 1)",
                    name(),
                    x.repr().map_or("?".into(), |r| r.to_string())
                ))
            })?;
        }
        out.push(tri);
    }
    Ok(out)
}

fn file_error(e: FileError) -> PyErr {
    match e {
        FileError::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// The exact closest hit as the dict `judge()` gives under `exact` for a
/// closest_hit case: `t` the exact fraction `"p/q"`, `t_nearest` the
/// float of the scene's precision nearest it.
fn hit_dict<'py>(
    py: Python<'py>,
    h: &ClosestHit,
    precision: Precision,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("hit", h.hit)?;
    d.set_item("t", h.t.as_ref().map(ToString::to_string))?;
    d.set_item("t_nearest", h.t.as_ref().map(|t| precision.round(t)))?;
    d.set_item("location", h.location.map(|l| l.name()))?;
    if let Some(f) = h.front_face {
        d.set_item("front_face", f)?;
    }
    d.set_item("prims", PyList::new(py, &h.prims)?)?;
    Ok(d)
}

/// The interval's ends (`tmin` 0 and `tmax` +∞ when `None`, read as
/// coordinates are) and the conventions of a closest-hit call.
fn interval_and_conventions(
    tmin: Option<&Bound<'_, PyAny>>,
    tmax: Option<&Bound<'_, PyAny>>,
    cull: &str,
    tmin_open: bool,
    precision: Precision,
) -> PyResult<((f64, f64), Conventions)> {
    let end = |v: Option<&Bound<'_, PyAny>>, name: &str, default: f64| match v {
        Some(v) if !v.is_none() => coordinate(v, &|| name.to_string(), precision),
        _ => Ok(default),
    };
    let ends = (end(tmin, "tmin", 0.0)?, end(tmax, "tmax", f64::INFINITY)?);
    let c = Conventions {
        cull: cull_named(cull)?,
        tmin_open,
        ..Conventions::default()
    };
    Ok((ends, c))
}

/// The closest hit of one ray in `scene`, its ends checked.
fn closest<F: Real>(
    scene: &SceneOf<F>,
    origin: [f64; 3],
    dir: [f64; 3],
    (tmin, tmax): (f64, f64),
    c: &Conventions,
) -> Result<ClosestHit, String> {
    let ray = RayOf::<F>::new(v3::<F>(origin), v3::<F>(dir)).map_err(|e| e.to_string())?;
    let interval =
        IntervalOf::<F>::new(F::from_f64(tmin), F::from_f64(tmax)).map_err(|e| e.to_string())?;
    Ok(scene.closest_hit(&ray, &interval, c))
}

#[pymethods]
impl Scene {
    #[new]
    #[pyo3(signature = (vertices, triangles, arith = "f32"))]
    fn new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
        arith: &str,
    ) -> PyResult<Scene> {
        let precision = precision_named(arith)?;
        let mut vs = Vec::new();
        for (i, v) in vertices.try_iter()?.enumerate() {
            vs.push(vec3(&v?, &|| format!("vertices[{i}]"), precision)?);
        }
        let ts = triangles_of(triangles)?;
        let inner = py.detach(|| -> PyResult<Inner> {
            Ok(match precision {
                Precision::F32 => Inner::F32(Arc::new(inline::<f32>(&vs, ts)?)),
                Precision::F64 => Inner::F64(Arc::new(inline::<f64>(&vs, ts)?)),
            })
        })?;
        Ok(Scene {
            inner,
            sha256: None,
        })
    }

    /// The scene of a Wavefront OBJ file (its `v` and `f` lines; a face of
    /// more than three vertices split into a fan from its first vertex),
    /// each coordinate the float of `arith` nearest its decimal text,
    /// rounded once. The file must be a regular file of at most
    /// `max_mesh_bytes`; it is read when called (a file changed since is
    /// read anew), and the hierarchy built once for the scene's life.
    #[staticmethod]
    #[pyo3(signature = (path, arith = "f32", max_mesh_bytes = DEFAULT_MAX_BYTES))]
    fn from_obj(
        py: Python<'_>,
        path: PathBuf,
        arith: &str,
        max_mesh_bytes: u64,
    ) -> PyResult<Scene> {
        fn read<F: Real>(path: &Path, limit: u64) -> Result<(Arc<SceneOf<F>>, String), FileError> {
            let (mesh, sha256) = read_obj_file::<F>(path, limit)?;
            Ok((Arc::new(SceneOf::new(mesh)), sha256))
        }
        let precision = precision_named(arith)?;
        let (inner, sha256) = py
            .detach(|| match precision {
                Precision::F32 => {
                    read::<f32>(&path, max_mesh_bytes).map(|(s, h)| (Inner::F32(s), h))
                }
                Precision::F64 => {
                    read::<f64>(&path, max_mesh_bytes).map(|(s, h)| (Inner::F64(s), h))
                }
            })
            .map_err(file_error)?;
        Ok(Scene {
            inner,
            sha256: Some(sha256),
        })
    }

    /// The exact closest hit of the ray `origin + t·dir`, `t` in
    /// `[tmin, tmax]` (`(tmin, tmax]` with `tmin_open=True`), over the
    /// closed triangles (two-sided; `cull="back"` keeps only those whose
    /// front face the ray meets, `dir · n < 0` with `n = (b − a) × (c − a)`).
    ///
    /// Returns a dict: `hit`; `t`, the exact `t` as a reduced fraction
    /// `"p/q"` (`fractions.Fraction(hit["t"])`), `None` on a miss;
    /// `t_nearest`, the float of the scene's precision nearest it;
    /// `prims`, **every** triangle attaining it, ascending (two at a shared
    /// edge, all around a shared vertex); `location` of the hit on the
    /// first of them (`interior`, `edge`, `vertex`); `front_face` whether
    /// the ray meets its front face. The same dict `judge()` gives under
    /// `exact` for the closest_hit case of this ray. Coordinates are read
    /// as the scene's vertices are. The GIL is released while it decides.
    #[pyo3(signature = (origin, dir, tmin = None, tmax = None, *, cull = "none", tmin_open = false))]
    #[allow(clippy::too_many_arguments)]
    fn closest_hit<'py>(
        &self,
        py: Python<'py>,
        origin: &Bound<'py, PyAny>,
        dir: &Bound<'py, PyAny>,
        tmin: Option<&Bound<'py, PyAny>>,
        tmax: Option<&Bound<'py, PyAny>>,
        cull: &str,
        tmin_open: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let precision = self.precision();
        let origin = vec3(origin, &|| "origin".into(), precision)?;
        let dir = vec3(dir, &|| "dir".into(), precision)?;
        let (ends, c) = interval_and_conventions(tmin, tmax, cull, tmin_open, precision)?;
        let hit = py
            .detach(|| {
                guarded(|| match &self.inner {
                    Inner::F32(s) => closest(s, origin, dir, ends, &c),
                    Inner::F64(s) => closest(s, origin, dir, ends, &c),
                })
            })
            .map_err(PyValueError::new_err)?;
        hit_dict(py, &hit, precision)
    }

    /// The exact closest hit of many rays in one call: `origins` and
    /// `dirs` are `n` rows of `[x, y, z]` each (a float32 or float64 numpy
    /// array of shape `(n, 3)`, any buffer of `3n` floats, or a sequence
    /// of `[x, y, z]`), the interval, `cull` and `tmin_open` as
    /// `closest_hit`'s, one for every ray. Numbers are read as
    /// `closest_hit` reads them: for an f32 scene a float64 array must
    /// hold f32 values (ValueError names the first that is not). The rays
    /// are decided on `threads` worker threads (default: every core) with
    /// the GIL released; a ray that is not one (a zero `dir`) is a
    /// ValueError naming its index.
    ///
    /// Returns a dict of columns, `array.array`s of `n` items (each also
    /// a buffer: `numpy.asarray(a)` shares it): `hit` (`B`: 1 or 0);
    /// `t_nearest` (`d`: the exact `t` correctly rounded to the scene's
    /// precision, NaN on a miss); `prim` (`q`: the first of the triangles
    /// attaining it, the one `closest_hit` lists first; -1 on a miss);
    /// `location` (`b`: the index in `Scene.LOCATIONS`, `interior`,
    /// `edge`, `vertex`, of the hit on that triangle; -1 on a miss);
    /// `front_face` (`b`: 1, 0, or -1 on a miss). With `full=True` also
    /// `t` (the exact `t` of each ray as a fraction `"p/q"`, or `None`)
    /// and `prims` (every triangle attaining it, ascending): exactly
    /// `closest_hit`'s answer, at the price of the fraction; without it
    /// the fraction is formed only where the rounding needs it.
    ///
    /// >>> scene = rayproof.Scene([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],
    /// ...                        [[0, 1, 2], [1, 3, 2]])
    /// >>> h = scene.closest_hits([[0.5, 0.5, -1], [2, 2, -1]], [[0, 0, 1], [0, 0, 1]])
    /// >>> list(h["hit"]), list(h["prim"]), [rayproof.Scene.LOCATIONS[k] for k in h["location"][:1]]
    /// ([1, 0], [0, -1], ['edge'])
    #[pyo3(signature = (origins, dirs, tmin = None, tmax = None, *, cull = "none", tmin_open = false, full = false, threads = None))]
    #[allow(clippy::too_many_arguments)]
    fn closest_hits<'py>(
        &self,
        py: Python<'py>,
        origins: &Bound<'py, PyAny>,
        dirs: &Bound<'py, PyAny>,
        tmin: Option<&Bound<'py, PyAny>>,
        tmax: Option<&Bound<'py, PyAny>>,
        cull: &str,
        tmin_open: bool,
        full: bool,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let precision = self.precision();
        let origins = crate::rays::rows3(origins, "origins", precision)?;
        let dirs = crate::rays::rows3(dirs, "dirs", precision)?;
        let (ends, c) = interval_and_conventions(tmin, tmax, cull, tmin_open, precision)?;
        match &self.inner {
            Inner::F32(s) => crate::rays::run(py, s, &origins, &dirs, ends, &c, full, threads),
            Inner::F64(s) => crate::rays::run(py, s, &origins, &dirs, ends, &c, full, threads),
        }
    }

    /// The names of `closest_hits`' `location` codes, by code.
    #[classattr]
    const LOCATIONS: [&'static str; 3] = crate::rays::LOCATIONS;

    /// The precision of the vertices: `"f32"` or `"f64"`.
    #[getter]
    fn arith(&self) -> &'static str {
        self.precision().name()
    }

    /// The SHA-256 of the OBJ file (a closest_hit case's `mesh_sha256`);
    /// `None` for a scene built from vertices and triangles.
    #[getter]
    fn sha256(&self) -> Option<&str> {
        self.sha256.as_deref()
    }

    /// The vertices as the oracle holds them: a list of `[x, y, z]`, each
    /// the exact float of the scene's precision (for a mesh read from OBJ,
    /// the decimal rounded once), so that a renderer under test in Python
    /// traces the very mesh the oracle decides.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        fn rows<F: Real>(s: &SceneOf<F>) -> Vec<[f64; 3]> {
            s.mesh()
                .vertices()
                .iter()
                .map(|v| v.to_array().map(Real::to_f64))
                .collect()
        }
        let vs = match &self.inner {
            Inner::F32(s) => rows(s),
            Inner::F64(s) => rows(s),
        };
        PyList::new(py, vs)
    }

    /// The triangles: a list of `[i, j, k]` vertex indices, a triangle's
    /// position its `prim` (after an OBJ face's fan split).
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let ts = match &self.inner {
            Inner::F32(s) => s.mesh().triangles(),
            Inner::F64(s) => s.mesh().triangles(),
        };
        PyList::new(py, ts)
    }

    /// The number of vertices.
    #[getter]
    fn vertex_count(&self) -> usize {
        match &self.inner {
            Inner::F32(s) => s.mesh().vertices().len(),
            Inner::F64(s) => s.mesh().vertices().len(),
        }
    }

    /// The number of triangles.
    fn __len__(&self) -> usize {
        match &self.inner {
            Inner::F32(s) => s.mesh().len(),
            Inner::F64(s) => s.mesh().len(),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "<rayproof.Scene: {} triangles, {} vertices, {}>",
            self.__len__(),
            self.vertex_count(),
            self.arith()
        )
    }
}

impl Scene {
    fn precision(&self) -> Precision {
        match self.inner {
            Inner::F32(_) => Precision::F32,
            Inner::F64(_) => Precision::F64,
        }
    }
}
