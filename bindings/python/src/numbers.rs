//! Numbers between Python and the oracle, each exact both ways (see the
//! crate doc, "Numbers: no double rounding").
//!
//! In: a case dict becomes case text with every number exactly the value
//! it is ([`line_of`]); a coordinate given to a [`crate::scene::Scene`] is
//! read by [`coordinate`]. Out: a row's floats are widened by
//! `oracle::rows` (each written as the shortest decimal of its value as an
//! f64), and then become Python objects ([`to_py`]). Which numbers of a
//! line are floats of which precision is `oracle::rows`' rule, not this
//! module's.

use oracle::arith::Precision;
use oracle::rows::{FloatError, case_float, case_float_value, field_name};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};
use std::str::FromStr;

fn json_number(text: &str) -> Value {
    Value::Number(Number::from_str(text).expect("a number's text is a JSON number"))
}

/// What to do about a float that is not a value of the f32 case it is in.
const NOT_F32_HINT: &str = "and an f32 case takes each float as the exact value it is: \
     round it to f32 first (struct.unpack(\"f\", struct.pack(\"f\", x))[0]), pass the case as a \
     JSON line string (decimals are rounded once, to f32), or use \"arith\": \"f64\"";

/// A float with no form in a line, as Python's error.
fn float_error(e: FloatError) -> PyErr {
    match e {
        FloatError::NotF32 { .. } => PyValueError::new_err(format!("{e}, {NOT_F32_HINT}")),
        FloatError::NotFinite { .. } => PyValueError::new_err(e.to_string()),
    }
}

/// `x` if it is a value of `precision` (infinities and NaN pass: the
/// reader of the geometry refuses them, naming the field), else the error
/// naming `name`.
pub fn exact_in(x: f64, name: &dyn Fn() -> String, precision: Precision) -> PyResult<f64> {
    if x.is_finite() {
        oracle::rows::shortest(x, precision, name).map_err(float_error)?;
    }
    Ok(x)
}

/// The float a number-like object (a numpy scalar, a `Decimal`, a
/// `Fraction`) is, refused unless it is exactly that float: `float()`
/// would round a `Fraction(1, 3)` silently.
fn float_of_number_like(obj: &Bound<'_, PyAny>, name: &dyn Fn() -> String) -> PyResult<f64> {
    let x = obj.extract::<f64>()?;
    if !x.is_nan() && !obj.eq(x)? {
        return Err(PyValueError::new_err(format!(
            "{} = {} is not exactly a float: give the float itself",
            name(),
            obj.repr()?
        )));
    }
    Ok(x)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map_or("?".into(), |n| n.to_string())
}

/// A coordinate given outside a case (a scene's vertex, a ray): an int is
/// rounded once to `precision` (as the case reader rounds an integer's
/// text), a float must be a value of `precision`, a number-like object
/// exactly a float of it.
pub fn coordinate(
    obj: &Bound<'_, PyAny>,
    name: &dyn Fn() -> String,
    precision: Precision,
) -> PyResult<f64> {
    if let Ok(f) = obj.cast::<PyFloat>() {
        return exact_in(f.value(), name, precision);
    }
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{} is a bool, not a number",
            name()
        )));
    }
    if obj.is_instance_of::<PyInt>() {
        let text = obj.str()?.to_string();
        return Ok(precision
            .parse_decimal(&text)
            .expect("an int's decimal text parses"));
    }
    if let Ok(i) = obj.extract::<i128>() {
        return Ok(precision
            .parse_decimal(&i.to_string())
            .expect("an int's decimal text parses"));
    }
    match float_of_number_like(obj, name) {
        Ok(x) => exact_in(x, name, precision),
        Err(e) if e.is_instance_of::<PyValueError>(obj.py()) => Err(e),
        Err(_) => Err(PyTypeError::new_err(format!(
            "{} is a {}, not a number",
            name(),
            type_name(obj)
        ))),
    }
}

/// The vector of three coordinates read by [`coordinate`] (so each a
/// value of `F`'s precision: exact).
pub(crate) fn v3<F: oracle::arith::Real>(v: [f64; 3]) -> F::V3 {
    use oracle::arith::Vec3Like;
    F::V3::new(F::from_f64(v[0]), F::from_f64(v[1]), F::from_f64(v[2]))
}

/// Three coordinates (a list, tuple or array of 3 numbers).
pub fn vec3(
    obj: &Bound<'_, PyAny>,
    name: &dyn Fn() -> String,
    precision: Precision,
) -> PyResult<[f64; 3]> {
    if obj.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(format!(
            "{} is a str, not 3 numbers",
            name()
        )));
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| {
            PyTypeError::new_err(format!("{} is a {}, not 3 numbers", name(), type_name(obj)))
        })?
        .collect::<PyResult<_>>()?;
    if items.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "{} has {} numbers, not 3",
            name(),
            items.len()
        )));
    }
    let mut v = [0.0; 3];
    for (i, item) in items.iter().enumerate() {
        v[i] = coordinate(item, &|| format!("{}[{i}]", name()), precision)?;
    }
    Ok(v)
}

/// A float as case text, as `oracle::rows` writes a host's float at its
/// path: exactly the value, in the case's precision at a coordinate (an
/// f32 coordinate must be an f32 value), as `bits:` when not finite there
/// (so that the reader names the field), refused when not finite
/// elsewhere.
fn float_value(x: f64, path: &[String], line: &Line) -> PyResult<Value> {
    let at = case_float(line.query, line.precision, path);
    case_float_value(x, at, &|| field_name(path)).map_err(float_error)
}

/// What [`oracle::rows::case_float`] needs of the case a dict is.
struct Line<'a> {
    query: &'a str,
    precision: Precision,
}

/// A Python value as JSON, each number exact (see the crate doc).
fn to_json(obj: &Bound<'_, PyAny>, path: &mut Vec<String>, line: &Line) -> PyResult<Value> {
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        let text = obj.str()?.to_string();
        return Ok(json_number(&text));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return float_value(f.value(), path, line);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut m = Map::new();
        for (k, v) in d.iter() {
            let key = k
                .cast::<PyString>()
                .map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{}: keys must be str, found {}",
                        field_name(path),
                        type_name(&k)
                    ))
                })?
                .to_str()?
                .to_string();
            path.push(key.clone());
            let value = to_json(&v, path, line);
            path.pop();
            m.insert(key, value?);
        }
        return Ok(Value::Object(m));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            path.push(format!("[{i}]"));
            let value = to_json(&v?, path, line);
            path.pop();
            items.push(value?);
        }
        return Ok(Value::Array(items));
    }
    // Number-like objects (numpy scalars): integers exactly, else the
    // float they are exactly.
    if let Ok(i) = obj.extract::<i128>() {
        return Ok(json_number(&i.to_string()));
    }
    if obj.extract::<f64>().is_ok() {
        let x = float_of_number_like(obj, &|| field_name(path))?;
        return float_value(x, path, line);
    }
    Err(PyTypeError::new_err(format!(
        "{} is a {}, which a case has no form for",
        field_name(path),
        type_name(obj)
    )))
}

/// The JSON line of a case given as a str (as it is) or a dict.
pub fn line_of(case: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = case.cast::<PyString>() {
        return Ok(s.to_str()?.to_string());
    }
    let Ok(d) = case.cast::<PyDict>() else {
        return Err(PyTypeError::new_err(format!(
            "a case is a dict or a JSON line str, not a {}",
            type_name(case)
        )));
    };
    let text_of = |key: &str| -> PyResult<Option<String>> {
        Ok(match d.get_item(key)? {
            Some(a) => a.extract::<String>().ok(),
            None => None,
        })
    };
    // An unreadable `arith` or `query` is the reader's to name.
    let arith = text_of("arith")?;
    let query = text_of("query")?;
    let line = Line {
        query: query.as_deref().unwrap_or(""),
        precision: arith
            .as_deref()
            .and_then(Precision::from_name)
            .unwrap_or_default(),
    };
    Ok(to_json(case, &mut Vec::new(), &line)?.to_string())
}

/// A JSON value as Python objects: `null`, booleans, strings, lists and
/// dicts as such, a number of digits only as an int, every other number
/// as the float its text reads as in f64. A row's floats of another
/// precision must be widened first (`oracle::rows::widen_row`), so that
/// their text is their value as an f64.
pub fn to_py<'py>(
    py: Python<'py>,
    v: &Value,
    path: &mut Vec<String>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Number(n) => {
            let text = n.to_string();
            if text.bytes().all(|c| c.is_ascii_digit() || c == b'-') {
                py.import("builtins")?.getattr("int")?.call1((text,))?
            } else {
                PyFloat::new(py, parse_float(&text)?).into_any()
            }
        }
        Value::Array(items) => {
            let list = PyList::empty(py);
            for (i, x) in items.iter().enumerate() {
                path.push(format!("[{i}]"));
                let item = to_py(py, x, path);
                path.pop();
                list.append(item?)?;
            }
            list.into_any()
        }
        Value::Object(m) => {
            let dict = PyDict::new(py);
            for (k, x) in m {
                path.push(k.clone());
                let item = to_py(py, x, path);
                path.pop();
                dict.set_item(k, item?)?;
            }
            dict.into_any()
        }
    })
}

/// A row as Python objects, its floats those of `rule`'s precisions
/// (`oracle::rows::check_float`, `oracle::rows::judge_float`).
pub fn row_to_py<'py>(
    py: Python<'py>,
    mut row: Value,
    rule: &dyn Fn(&[&str]) -> Option<Precision>,
) -> PyResult<Bound<'py, PyAny>> {
    oracle::rows::widen_row(&mut row, rule);
    to_py(py, &row, &mut Vec::new())
}

fn parse_float(text: &str) -> PyResult<f64> {
    text.parse::<f64>()
        .map_err(|_| PyValueError::new_err(format!("internal error: {text} is not a number")))
}

/// A case line (as `cases()` writes it) as a dict, its coordinates the
/// exact floats of its precision (`oracle::rows::widen_case_line`).
pub fn case_to_py<'py>(py: Python<'py>, line: &str) -> PyResult<Bound<'py, PyAny>> {
    let v =
        oracle::rows::widen_case_line(line).map_err(|e| PyValueError::new_err(e.to_string()))?;
    to_py(py, &v, &mut Vec::new())
}
