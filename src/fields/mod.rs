//! The toolkit a test's case fields are read and written with: the
//! accessors of one case object ([`Fields`], every error naming the field
//! with its path), the numbers of the case format ([`parse_num`],
//! [`num_of`]: shortest decimals, hex floats, raw bits), the errors
//! ([`CaseError`]) and where a case is read from ([`ReadContext`]).
//!
//! It sits below the tests: a test's `read` and `write` are written with
//! it, and the case files ([`crate::case`]) put the tests' fields
//! together into lines.

mod numbers;

use numbers::num_at;
#[cfg(any(test, feature = "rug"))]
pub(crate) use numbers::parse_coord;
pub use numbers::{
    num, num_of, num64, parse_bits, parse_hex, parse_hex_float, parse_num, parse_num_raw,
};
pub(crate) use numbers::{vec2_value, vec3_value};

use crate::arith::{Precision, Real, Vec2Like, Vec3Like};
use crate::geom::{GeomError, IntervalOf, Polygon2Of, Polygon3Of, RayOf, TriangleOf};
use crate::json::{self, Raw};
use crate::verdict::{Convention, Conventions, Cull, Tie};
use serde_json::{Map, Value};
use std::borrow::Cow;
use thiserror::Error;

/// Why a case could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CaseError {
    /// The text is not JSON.
    #[error("not valid JSON: {0}")]
    Json(String),
    /// The JSON is not an object.
    #[error("a case must be a JSON object, found {0}")]
    NotObject(String),
    /// A required field is absent.
    #[error("missing field `{0}`")]
    Missing(String),
    /// A field has the wrong shape.
    #[error("field `{field}`: expected {expected}, found {found}")]
    Shape {
        /// The field.
        field: String,
        /// What was expected.
        expected: String,
        /// What was found (abbreviated).
        found: String,
    },
    /// A number could not be read as a finite float of the case's precision.
    #[error("field `{field}`: {text} is not a finite {precision} ({reason})")]
    Number {
        /// The field.
        field: String,
        /// The text given.
        text: String,
        /// The case's precision.
        precision: Precision,
        /// Why.
        reason: String,
    },
    /// `query` names no known test (the name, and the names there are).
    #[error("unknown query {0:?}; expected one of {1}")]
    UnknownQuery(String, String),
    /// A key appears twice in one object.
    #[error("key `{0}` given twice in one object")]
    DuplicateKey(String),
    /// A convention the test does not have.
    #[error("field `{field}` does not apply to a {query} case")]
    NotApplicable {
        /// The field.
        field: String,
        /// The test.
        query: String,
    },
    /// An f64 case where only f32 cases are read.
    #[error("an f64 case (`arith: \"f64\"`): this reader takes f32 cases only")]
    F64Case,
    /// The geometry is invalid.
    #[error("{0}")]
    Geom(#[from] GeomError),
    /// A mesh could not be read (a closest_hit case's `mesh`).
    #[error("{0}")]
    Mesh(String),
    /// The file's text could not be read as lines (a line over the limit,
    /// or not UTF-8).
    #[error("{0}")]
    Read(String),
    /// `judge --tmin T` with `T` above the case's `tmax`: the interval
    /// would be empty.
    #[error("--tmin {tmin} is above the case's tmax ({tmax}): the interval would be empty")]
    TminAboveTmax {
        /// The floor, in the case's precision.
        tmin: f64,
        /// The case's `tmax`.
        tmax: f64,
    },
}

/// A JSON value as an error message quotes it: compact, cut at 40
/// characters.
pub(crate) fn abbreviate(v: &Raw) -> String {
    let s = v.to_string();
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

pub(crate) fn shape(field: &str, expected: &str, found: &Raw) -> CaseError {
    CaseError::Shape {
        field: field.to_string(),
        expected: expected.to_string(),
        found: abbreviate(found),
    }
}

/// The fields of a JSON object, as [`json::parse`] reads them.
pub(crate) type Obj<'a> = [(Cow<'a, str>, Raw<'a>)];

pub(crate) fn lookup<'r, 'a>(obj: &'r Obj<'a>, field: &str) -> Option<&'r Raw<'a>> {
    obj.iter().find(|(k, _)| k == field).map(|(_, v)| v)
}

pub(crate) fn get<'r, 'a>(obj: &'r Obj<'a>, field: &str) -> Result<&'r Raw<'a>, CaseError> {
    lookup(obj, field).ok_or_else(|| CaseError::Missing(field.to_string()))
}

fn array<'r, 'a>(
    field: &dyn Fn() -> String,
    v: &'r Raw<'a>,
    len: Option<usize>,
) -> Result<&'r [Raw<'a>], CaseError> {
    match v {
        Raw::Arr(a) if len.is_none_or(|n| a.len() == n) => Ok(a),
        other => Err(shape(
            &field(),
            &len.map_or("an array".to_string(), |n| {
                format!("an array of {n} numbers")
            }),
            other,
        )),
    }
}

fn vec3<F: Real>(field: &dyn Fn() -> String, v: &Raw) -> Result<F::V3, CaseError> {
    let a = array(field, v, Some(3))?;
    Ok(F::V3::new(
        num_at::<F>(&|| format!("{}[0]", field()), &a[0])?,
        num_at::<F>(&|| format!("{}[1]", field()), &a[1])?,
        num_at::<F>(&|| format!("{}[2]", field()), &a[2])?,
    ))
}

fn vec2<F: Real>(field: &dyn Fn() -> String, v: &Raw) -> Result<F::V2, CaseError> {
    let a = array(field, v, Some(2))?;
    Ok(F::V2::new(
        num_at::<F>(&|| format!("{}[0]", field()), &a[0])?,
        num_at::<F>(&|| format!("{}[1]", field()), &a[1])?,
    ))
}

/// A field name, for messages: `prefix.name`, or `name` at the top.
fn path(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// Conventions stated for every line (the command line's `--cull`,
/// `--tie`, `--tmin-open`): a line's own field wins, and a convention that
/// does not apply to a line's test is not applied to it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ConventionDefaults {
    /// `cull` for every triangle and polygon case.
    pub cull: Option<Cull>,
    /// `tie` for every 2D case and ray_polygon.
    pub tie: Option<Tie>,
    /// `tmin_open` for every ray case.
    pub tmin_open: Option<bool>,
    /// `judge --tmin T`: every ray case's interval starts at the larger of
    /// its own `tmin` and `T` (a renderer that ignores hits closer than an
    /// epsilon).
    pub tmin_floor: Option<TminFloor>,
}

/// A least `t` stated for every line (`judge --tmin T`), read from its
/// decimal text once in each precision (rounded once, as a case's numbers
/// are).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TminFloor {
    f32_bits: u32,
    f64_bits: u64,
}

impl TminFloor {
    /// Reads `text` as a case number (a decimal, a hex float or `bits:`)
    /// in both precisions; `field` names it in an error.
    pub fn parse(field: &str, text: &str) -> Result<TminFloor, CaseError> {
        let raw = if text.starts_with("0x")
            || text.starts_with("-0x")
            || text.starts_with("+0x")
            || text.starts_with("bits:")
        {
            Raw::Str(text.into())
        } else {
            Raw::Num(text.into())
        };
        Ok(TminFloor {
            f32_bits: parse_num_raw::<f32>(field, &raw)?.to_bits(),
            f64_bits: parse_num_raw::<f64>(field, &raw)?.to_bits(),
        })
    }

    /// The floor in precision `F`.
    pub(crate) fn get<F: Real>(&self) -> F {
        match Precision::of::<F>() {
            Precision::F32 => F::from_f32(f32::from_bits(self.f32_bits)),
            Precision::F64 => F::from_f64(f64::from_bits(self.f64_bits)),
        }
    }
}

impl ConventionDefaults {
    /// The conventions these defaults give a test that may state `applies`.
    pub(crate) fn applied_to(&self, applies: &[Convention]) -> Conventions {
        let mut c = Conventions::default();
        if applies.contains(&Convention::Cull) {
            c.cull = self.cull.unwrap_or(c.cull);
        }
        if applies.contains(&Convention::Tie) {
            c.tie = self.tie.unwrap_or(c.tie);
        }
        if applies.contains(&Convention::TminOpen) {
            c.tmin_open = self.tmin_open.unwrap_or(c.tmin_open);
        }
        c
    }
}

/// Where a case is read from: the folder a mesh path is relative to (the
/// case file's folder; for standard input the current one), the largest
/// mesh file read, and the conventions stated for every line.
#[derive(Debug, Clone, Copy)]
pub struct ReadContext<'p> {
    /// The folder relative mesh paths start from.
    pub base: &'p std::path::Path,
    /// The largest mesh file read, in bytes.
    pub max_mesh_bytes: u64,
    /// Conventions for lines that state none of their own.
    pub defaults: ConventionDefaults,
}

impl Default for ReadContext<'_> {
    fn default() -> Self {
        ReadContext {
            base: std::path::Path::new("."),
            max_mesh_bytes: crate::mesh::DEFAULT_MAX_BYTES,
            defaults: ConventionDefaults::default(),
        }
    }
}

impl<'p> ReadContext<'p> {
    /// The context of the source named `file` (`-` for standard input).
    pub fn of_source(
        file: &'p str,
        max_mesh_bytes: u64,
        defaults: ConventionDefaults,
    ) -> ReadContext<'p> {
        let base = if file == "-" {
            std::path::Path::new(".")
        } else {
            std::path::Path::new(file)
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(std::path::Path::new("."))
        };
        ReadContext {
            base,
            max_mesh_bytes,
            defaults,
        }
    }
}

/// The fields of one case object (or of an object nested in one), as a
/// test's `query::CaseFields::read` reads them: every accessor names
/// the field in its error, with its full path (`box.min[2]`).
#[derive(Clone, Copy)]
pub struct Fields<'r, 'a> {
    obj: &'r Obj<'a>,
    prefix: &'r str,
    context: &'r ReadContext<'r>,
}

impl<'r, 'a> Fields<'r, 'a> {
    /// The fields of the top-level case object `obj`, read from `context`.
    pub(crate) fn top(obj: &'r Obj<'a>, context: &'r ReadContext<'r>) -> Self {
        Fields {
            obj,
            prefix: "",
            context,
        }
    }

    /// The value of `field`, if given.
    pub(crate) fn lookup(&self, field: &str) -> Option<&'r Raw<'a>> {
        lookup(self.obj, field)
    }

    /// The value of `field`, which must be given.
    pub(crate) fn get(&self, field: &str) -> Result<&'r Raw<'a>, CaseError> {
        self.lookup(field)
            .ok_or_else(|| CaseError::Missing(path(self.prefix, field)))
    }

    /// The error of a field of the wrong shape.
    pub(crate) fn shape(&self, field: &str, expected: &str, found: &Raw) -> CaseError {
        shape(&path(self.prefix, field), expected, found)
    }

    /// The object `field`, whose fields are named `field.…` in errors;
    /// `expected` says what it should hold.
    pub(crate) fn object<'p>(
        &self,
        field: &str,
        expected: &str,
        prefix: &'p mut String,
    ) -> Result<Fields<'p, 'a>, CaseError>
    where
        'r: 'p,
    {
        let v = self.get(field)?;
        *prefix = path(self.prefix, field);
        let obj = v.as_object().ok_or_else(|| shape(prefix, expected, v))?;
        Ok(Fields {
            obj,
            prefix,
            context: self.context,
        })
    }

    /// Where the case is read from.
    pub(crate) fn context(&self) -> &ReadContext<'_> {
        self.context
    }

    /// The field's full name, as errors give it.
    pub(crate) fn path(&self, field: &str) -> String {
        path(self.prefix, field)
    }

    /// A number of precision `F`.
    pub fn num<F: Real>(&self, field: &str) -> Result<F, CaseError> {
        num_at::<F>(&|| path(self.prefix, field), self.get(field)?)
    }

    /// A 3-vector of precision `F`.
    pub(crate) fn vec3<F: Real>(&self, field: &str) -> Result<F::V3, CaseError> {
        vec3::<F>(&|| path(self.prefix, field), self.get(field)?)
    }

    /// A 2-vector of precision `F`.
    pub(crate) fn vec2<F: Real>(&self, field: &str) -> Result<F::V2, CaseError> {
        vec2::<F>(&|| path(self.prefix, field), self.get(field)?)
    }

    /// A string field, if given (another type is an error naming what is
    /// expected).
    pub(crate) fn str_in(&self, field: &str, expected: &str) -> Result<Option<&'r str>, CaseError> {
        match self.lookup(field) {
            None => Ok(None),
            Some(v) => v
                .as_str()
                .map(Some)
                .ok_or_else(|| self.shape(field, expected, v)),
        }
    }

    /// The case's `ray`.
    pub fn ray<F: Real>(&self) -> Result<RayOf<F>, CaseError> {
        let mut prefix = String::new();
        let r = self.object("ray", "an object {\"origin\", \"dir\"}", &mut prefix)?;
        Ok(RayOf::new(r.vec3::<F>("origin")?, r.vec3::<F>("dir")?)?)
    }

    /// The case's interval: `tmin` (default 0) and `tmax` (default +∞).
    pub(crate) fn interval<F: Real>(&self) -> Result<IntervalOf<F>, CaseError> {
        let tmin = self
            .lookup("tmin")
            .map(|_| self.num::<F>("tmin"))
            .transpose()?
            .unwrap_or(F::ZERO);
        let tmax = self
            .lookup("tmax")
            .map(|_| self.num::<F>("tmax"))
            .transpose()?
            .unwrap_or(F::INFINITY);
        let tmin = match self.context.defaults.tmin_floor.map(|f| f.get::<F>()) {
            Some(floor) if floor > tmin => {
                if floor > tmax {
                    return Err(CaseError::TminAboveTmax {
                        tmin: floor.to_f64(),
                        tmax: tmax.to_f64(),
                    });
                }
                floor
            }
            _ => tmin,
        };
        Ok(IntervalOf::new(tmin, tmax)?)
    }

    /// The list `field` of 3D points.
    pub(crate) fn points3<F: Real>(&self, field: &str) -> Result<Vec<F::V3>, CaseError> {
        let name = path(self.prefix, field);
        let a = array(&|| name.clone(), self.get(field)?, None)?;
        a.iter()
            .enumerate()
            .map(|(i, p)| vec3::<F>(&|| format!("{name}[{i}]"), p))
            .collect()
    }

    /// The list `field` of 2D points.
    pub(crate) fn points2<F: Real>(&self, field: &str) -> Result<Vec<F::V2>, CaseError> {
        let name = path(self.prefix, field);
        let a = array(&|| name.clone(), self.get(field)?, None)?;
        a.iter()
            .enumerate()
            .map(|(i, p)| vec2::<F>(&|| format!("{name}[{i}]"), p))
            .collect()
    }

    /// The case's `polygon` of 2D vertices.
    pub(crate) fn polygon2<F: Real>(&self) -> Result<Polygon2Of<F>, CaseError> {
        Ok(Polygon2Of::new(self.points2::<F>("polygon")?)?)
    }

    /// The case's `polygon` of 3D vertices.
    pub(crate) fn polygon3<F: Real>(&self) -> Result<Polygon3Of<F>, CaseError> {
        Ok(Polygon3Of::new(self.points3::<F>("polygon")?)?)
    }

    /// The case's `triangle`: three 3D vertices.
    pub(crate) fn triangle<F: Real>(&self) -> Result<TriangleOf<F>, CaseError> {
        let v = self.get("triangle")?;
        let a = array(&|| "triangle".into(), v, Some(3)).map_err(|e| match e {
            CaseError::Shape { field, found, .. } => CaseError::Shape {
                field,
                expected: "an array of 3 vertices".into(),
                found,
            },
            e => e,
        })?;
        let vertex = |k: usize| vec3::<F>(&|| format!("triangle[{k}]"), &a[k]);
        Ok(TriangleOf::new(vertex(0)?, vertex(1)?, vertex(2)?)?)
    }
}

impl From<json::JsonError> for CaseError {
    fn from(e: json::JsonError) -> CaseError {
        match e {
            json::JsonError::DuplicateKey(k) => CaseError::DuplicateKey(k),
            e => CaseError::Json(e.to_string()),
        }
    }
}

/// Writes `ray` and the interval ends that differ from the defaults.
pub(crate) fn ray_fields<F: Real>(
    m: &mut Map<String, Value>,
    ray: &RayOf<F>,
    interval: &IntervalOf<F>,
) {
    let mut r = Map::new();
    r.insert("origin".into(), vec3_value::<F>(ray.origin()));
    r.insert("dir".into(), vec3_value::<F>(ray.dir()));
    m.insert("ray".into(), Value::Object(r));
    if interval.tmin() != F::ZERO || interval.tmin().is_sign_negative() {
        m.insert("tmin".into(), num_of(interval.tmin()));
    }
    if interval.tmax().is_finite() {
        m.insert("tmax".into(), num_of(interval.tmax()));
    }
}

/// A list of 3D points as a JSON array.
pub(crate) fn points3_value<F: Real>(points: &[F::V3]) -> Value {
    Value::Array(points.iter().map(|&v| vec3_value::<F>(v)).collect())
}
