//! The rayproof oracle as a WebAssembly module (`wasm32-unknown-unknown`),
//! for `bindings/js/cases.mjs` and `bindings/wasm/rayproof.mjs`, which are
//! its interface: nothing here is meant to be called by hand.
//!
//! GMP does not build for wasm32, so this is the rug-free build of the
//! library: the robust exact forms decide every case (the answers the CLI
//! prints; the rug reference is the CLI's and the campaign's cross-check of
//! them, not a second answer).
//!
//! ## The ABI: strings in, one string out
//!
//! No wasm-bindgen: the interface is calls on UTF-8 strings in the
//! module's memory (and plain numbers), so that the module needs no
//! generated glue and no command-line tool pinned to a crate version to
//! build.
//!
//! * [`rayproof_alloc`]`(len)` gives `len` bytes to write an argument into;
//!   [`rayproof_free`]`(ptr, len)` gives them back.
//! * The oracle: [`rayproof_check`], [`rayproof_judge`], [`rayproof_cases`]
//!   read their argument from `(ptr, len)`, keep the answer in the module,
//!   and return its length in bytes; [`rayproof_result`] is where it is,
//!   until the next call. They never fail as calls: an unreadable line is
//!   an error row (`{"line":1,"error":"..."}`), as the CLI prints it.
//! * Case lines and numbers for JavaScript (`bindings/js/cases.mjs`):
//!   [`rayproof_read_case`], [`rayproof_write_case`], [`rayproof_number`],
//!   [`rayproof_format`], answering the same way with a JSON object:
//!   `{"case": …}`, `{"line": …}`, `{"value": …}` or `{"text": …}`, or
//!   `{"error": "...", "kind": "case" | "range"}` (the case reader's
//!   message, or a float with no form in the line).
//!
//! ## Numbers JavaScript can read with `JSON.parse`
//!
//! The CLI's rows write each float as the shortest decimal that reads back
//! as it *in its own precision*, and `JSON.parse` reads every decimal as an
//! f64: the f32 `t` printed `0.1` would come back as the f64 0.1. With
//! `js = 1`, [`rayproof_check`] and [`rayproof_judge`] write each float of
//! another precision as the shortest decimal of its value *as an f64*
//! (`0.10000000149011612`), which `JSON.parse` reads back exactly, and so
//! does [`rayproof_read_case`] for a case line's coordinates. Which numbers
//! are such floats is the library's rule (`rayproof::rows`), the one every
//! binding follows.

use oracle::arith::Precision;
use oracle::case::{CaseError, parse_any, parse_num_raw, parse_raw};
use oracle::harness::export::{Plan, PlanError, for_each_line};
use oracle::json::Raw;
use oracle::rows::{self, FloatError};
use serde_json::{Value, json};
use std::cell::RefCell;
use std::collections::HashMap;

thread_local! {
    /// The last answer, read by the caller through [`rayproof_result`].
    static RESULT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

/// The most lines one call of [`rayproof_cases`] writes: past it the plan
/// is refused (an error row), not left to exhaust the module's memory.
pub const MAX_CASE_LINES: u64 = 1_000_000;

/// `len` bytes of the module's memory for an argument (never NULL; a
/// `len` of 0 gives a dangling, aligned pointer that must not be read).
#[unsafe(no_mangle)]
pub extern "C" fn rayproof_alloc(len: usize) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(len);
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    p
}

/// Gives back memory from [`rayproof_alloc`].
///
/// # Safety
/// `(ptr, len)` came from one call of [`rayproof_alloc`] and is freed once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_free(ptr: *mut u8, len: usize) {
    // SAFETY: the caller's promise: a Vec's allocation of this capacity.
    drop(unsafe { Vec::from_raw_parts(ptr, 0, len) });
}

/// Where the last answer's bytes are (valid until the next call).
#[unsafe(no_mangle)]
pub extern "C" fn rayproof_result() -> *const u8 {
    RESULT.with(|r| r.borrow().as_ptr())
}

/// The row `rayproof check` prints for one case line; with `js != 0`, f32
/// values written for `JSON.parse` (see the crate doc). Returns its length.
///
/// # Safety
/// `(ptr, len)` is readable memory of the module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_check(ptr: *const u8, len: usize, js: u32) -> usize {
    // SAFETY: the caller's promise, passed on.
    let answer = match unsafe { text(ptr, len) } {
        Err(e) => error_row(&e),
        Ok(line) => check(line, js != 0),
    };
    keep(answer)
}

/// The row `rayproof judge --t-ulps T_ULPS` prints for one claim line;
/// with `js != 0`, f32 values written for `JSON.parse`. Returns its length.
///
/// # Safety
/// `(ptr, len)` is readable memory of the module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_judge(ptr: *const u8, len: usize, t_ulps: u32, js: u32) -> usize {
    // SAFETY: the caller's promise, passed on.
    let answer = match unsafe { text(ptr, len) } {
        Err(e) => error_row(&e),
        Ok(line) => judge(line, u64::from(t_ulps), js != 0),
    };
    keep(answer)
}

/// The case lines `rayproof cases` writes for a plan given as JSON
/// (`{"tests": [...], "classes": [...], "count": N, "seed": S, "arith":
/// "f32" | "f64", "shard": [K, N]}`, every key optional, the CLI's defaults
/// otherwise), one per line, each ending in `\n`; or, for a plan refused, a
/// single error row `{"error": "..."}` (no newline). Returns its length.
///
/// # Safety
/// `(ptr, len)` is readable memory of the module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_cases(ptr: *const u8, len: usize) -> usize {
    // SAFETY: the caller's promise, passed on.
    let answer = match unsafe { text(ptr, len) }.and_then(plan_of) {
        Err(e) => json!({ "error": e }).to_string(),
        Ok(plan) => cases(&plan).unwrap_or_else(|e| json!({ "error": e }).to_string()),
    };
    keep(answer)
}

/// Reads a case (or claim) line for JavaScript: `{"case": OBJECT}`, the
/// line's JSON with each float of the case's precision read as the case
/// reader reads it and written as the shortest decimal of its value as an
/// f64, which `JSON.parse` reads exactly (`rayproof::rows::widen_case_line`);
/// or `{"error": "...", "kind": "case"}` with the reader's message. Returns
/// the answer's length.
///
/// # Safety
/// `(ptr, len)` is readable memory of the module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_read_case(ptr: *const u8, len: usize) -> usize {
    // SAFETY: the caller's promise, passed on.
    let answer = match unsafe { text(ptr, len) } {
        Err(e) => case_error(&e),
        Ok(line) => match rows::widen_case_line(line) {
            Ok(case) => json!({ "case": case }).to_string(),
            Err(e) => case_error(&e.to_string()),
        },
    };
    keep(answer)
}

/// Writes a case (or claim) line from JavaScript's form of it:
/// `{"case": OBJECT, "special": [[PATH, WHAT], ...]}`, where OBJECT's
/// numbers are the texts `String(x)` gives (each the shortest decimal that
/// reads back as the Number, `-0.0` for negative zero), and `special` lists
/// the values JSON cannot hold, each at its `PATH` (keys and array
/// positions from the root) as `null` in OBJECT: `"NaN"`, `"Infinity"`,
/// `"-Infinity"`, or `"verbatim"` for a number whose text is to be written
/// as it is (a BigInt's digits). Each float of the case's precision
/// (`rayproof::rows::case_float`) is written by
/// `rayproof::rows::case_float_value`, every other number as given.
/// Answers `{"line": "..."}`, or `{"error": "...", "kind": "range"}` for a
/// float with no form (an f32 case's coordinate that is no f32 value, NaN
/// outside a coordinate) or `"kind": "case"` (an unreadable `arith`).
///
/// # Safety
/// `(ptr, len)` is readable memory of the module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_write_case(ptr: *const u8, len: usize) -> usize {
    // SAFETY: the caller's promise, passed on.
    let answer = match unsafe { text(ptr, len) }.and_then(|t| write_case(t).map_err(|e| e.0)) {
        Ok(line) => json!({ "line": line }).to_string(),
        Err(e) => e,
    };
    keep(answer)
}

/// Reads one number of precision `precision` (0: f32, 1: f64) from
/// `[FORM, TEXT, FIELD]` (JSON): FORM `"number"` reads TEXT as the case
/// reader reads a JSON number at field FIELD, `"string"` as it reads a
/// string there (a hex float or `"bits:…"`), both finite or an error with
/// the reader's message; `"decimal"`, `"hex"` and `"bits"` give the float
/// of TEXT as such (infinite on overflow, NaN from bits) or `null` when
/// TEXT is not one. Answers `{"value": X}`, X a JSON number that
/// `JSON.parse` reads exactly (`-0.0` for negative zero), `"NaN"`,
/// `"Infinity"`, `"-Infinity"` or `null`; or `{"error": ..., "kind":
/// "case"}`.
///
/// # Safety
/// `(ptr, len)` is readable memory of the module.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rayproof_number(ptr: *const u8, len: usize, precision: u32) -> usize {
    // SAFETY: the caller's promise, passed on.
    let answer = match unsafe { text(ptr, len) }.and_then(|t| number(t, precision)) {
        Ok(x) => json!({ "value": x }).to_string(),
        Err(e) => case_error(&e),
    };
    keep(answer)
}

/// The shortest decimal that reads back as `x` in precision `precision`
/// (0: f32, 1: f64), as the case format writes it (`rayproof::rows::shortest`,
/// the CLI's writer): `{"text": "..."}`, or `{"error": "...", "kind":
/// "range"}` when `x` is not finite or, for f32, not an f32 value.
#[unsafe(no_mangle)]
pub extern "C" fn rayproof_format(x: f64, precision: u32) -> usize {
    let answer = match precision_of(precision) {
        Err(e) => range_error(&e),
        Ok(p) => match rows::shortest(x, p, &String::new) {
            Ok(text) => json!({ "text": text }).to_string(),
            Err(FloatError::NotF32 { .. }) => range_error(&format!("{x:?} is not an f32 value")),
            Err(FloatError::NotFinite { .. }) => {
                range_error(&format!("{x} is not a finite number"))
            }
        },
    };
    keep(answer)
}

/// The UTF-8 text at `(ptr, len)`.
///
/// # Safety
/// `(ptr, len)` is readable memory.
unsafe fn text<'a>(ptr: *const u8, len: usize) -> Result<&'a str, String> {
    if ptr.is_null() {
        return Err("the argument is a NULL pointer".into());
    }
    // SAFETY: the caller's promise.
    let bytes = unsafe { std::slice::from_raw_parts(ptr, len) };
    std::str::from_utf8(bytes).map_err(|e| format!("the argument is not UTF-8: {e}"))
}

fn keep(answer: String) -> usize {
    let n = answer.len();
    RESULT.with(|r| *r.borrow_mut() = answer.into_bytes());
    n
}

fn error_row(message: &str) -> String {
    json!({ "line": 1, "error": message }).to_string()
}

fn check(line: &str, js: bool) -> String {
    let case = match parse_any(line) {
        Ok(c) => c,
        Err(e) => return error_row(&e.to_string()),
    };
    let row = match oracle::check::check_row(1, &case) {
        Ok(r) => r,
        Err(e) => return error_row(&e.to_string()),
    };
    let Ok(mut value) = serde_json::to_value(row) else {
        return error_row("internal error: the row did not serialize");
    };
    if js {
        rows::widen_row(&mut value, &|p| rows::check_float(&case, p));
    }
    value.to_string()
}

fn judge(line: &str, t_ulps: u64, js: bool) -> String {
    let judged = oracle::judge::judge_line(
        1,
        line,
        &oracle::judge::Options {
            t_ulps,
            ..Default::default()
        },
    );
    let mut value = judged.value();
    if js {
        let precision = parse_raw(line).map_or(Precision::F32, |raw| rows::line_precision(&raw));
        rows::widen_row(&mut value, &|p| rows::judge_float(precision, p));
    }
    value.to_string()
}

fn case_error(message: &str) -> String {
    json!({ "error": message, "kind": "case" }).to_string()
}

fn range_error(message: &str) -> String {
    json!({ "error": message, "kind": "range" }).to_string()
}

/// The precision of an ABI code.
fn precision_of(code: u32) -> Result<Precision, String> {
    match code {
        0 => Ok(Precision::F32),
        1 => Ok(Precision::F64),
        _ => Err(format!("precision code {code}: 0 is f32, 1 is f64")),
    }
}

/// A float for `JSON.parse`: a number that reads back exactly, or the
/// name of a value JSON has no number for.
fn js_value(x: f64) -> Value {
    if x.is_nan() {
        json!("NaN")
    } else if x.is_infinite() {
        json!(if x > 0.0 { "Infinity" } else { "-Infinity" })
    } else {
        oracle::case::num64(x)
    }
}

fn number(text: &str, precision: u32) -> Result<Value, String> {
    let precision = precision_of(precision)?;
    let args: Value = serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    let (Some(form), Some(text), Some(field)) =
        (args[0].as_str(), args[1].as_str(), args[2].as_str())
    else {
        return Err("the argument is [form, text, field], three strings".into());
    };
    let read = |raw: &Raw| -> Result<f64, CaseError> {
        match precision {
            Precision::F32 => parse_num_raw::<f32>(field, raw).map(f64::from),
            Precision::F64 => parse_num_raw::<f64>(field, raw),
        }
    };
    let x = match form {
        "number" if rows::decimal_value(text, precision).is_none() => {
            return Err(CaseError::Number {
                field: field.to_string(),
                text: text.to_string(),
                precision,
                reason: "not a decimal number".into(),
            }
            .to_string());
        }
        "number" => Some(read(&Raw::Num(text.into())).map_err(|e| e.to_string())?),
        "string" => Some(read(&Raw::Str(text.into())).map_err(|e| e.to_string())?),
        "decimal" => rows::decimal_value(text, precision),
        "hex" => rows::hex_value(text, precision),
        "bits" => rows::bits_value(text, precision),
        other => {
            return Err(format!(
                "unknown form {other:?} (number, string, decimal, hex, bits)"
            ));
        }
    };
    Ok(x.map_or(Value::Null, js_value))
}

/// Why a line could not be written: the answer to give.
struct WriteError(String);

impl From<FloatError> for WriteError {
    fn from(e: FloatError) -> WriteError {
        WriteError(range_error(&e.to_string()))
    }
}

impl From<CaseError> for WriteError {
    fn from(e: CaseError) -> WriteError {
        WriteError(case_error(&e.to_string()))
    }
}

/// A value JavaScript's form of a line holds for a value JSON cannot.
#[derive(Clone, Copy)]
enum Special {
    Float(f64),
    Verbatim,
}

fn write_case(text: &str) -> Result<String, WriteError> {
    let bad = |what: &str| WriteError(case_error(&format!("internal error: {what}")));
    // Only a JsonNumber's text (written as it is) can make it unreadable.
    let outer = oracle::json::parse(text)
        .map_err(|e| WriteError(case_error(&format!("not valid JSON: {e}"))))?;
    let case = outer.get("case").ok_or_else(|| bad("no case"))?;
    let mut special = HashMap::new();
    for item in outer.get("special").and_then(Raw::as_array).unwrap_or(&[]) {
        let (Some(path), Some(what)) = (
            item.as_array().and_then(|i| i.first()),
            item.as_array().and_then(|i| i.get(1)).and_then(Raw::as_str),
        ) else {
            return Err(bad("a special is [path, what]"));
        };
        let path: Vec<String> = path
            .as_array()
            .ok_or_else(|| bad("a path is an array"))?
            .iter()
            .map(|k| match k {
                Raw::Str(s) => s.to_string(),
                Raw::Num(i) => format!("[{i}]"),
                other => other.to_string(),
            })
            .collect();
        let value = match what {
            "NaN" => Special::Float(f64::NAN),
            "Infinity" => Special::Float(f64::INFINITY),
            "-Infinity" => Special::Float(f64::NEG_INFINITY),
            "verbatim" => Special::Verbatim,
            other => return Err(bad(&format!("special {other:?}"))),
        };
        special.insert(path, value);
    }
    let query = case.get("query").and_then(Raw::as_str).unwrap_or("");
    let line = Line {
        query,
        precision: oracle::case::arith_of(case)?,
        special: &special,
    };
    Ok(line.value(case, &mut Vec::new())?.to_string())
}

/// What writing JavaScript's form of a line needs to know of it.
struct Line<'a> {
    query: &'a str,
    precision: Precision,
    special: &'a HashMap<Vec<String>, Special>,
}

impl Line<'_> {
    fn value(&self, v: &Raw, path: &mut Vec<String>) -> Result<Value, WriteError> {
        let at = || rows::case_float(self.query, self.precision, path);
        let field = |path: &[String]| rows::field_name(path);
        Ok(match (v, self.special.get(path.as_slice())) {
            (Raw::Null, Some(Special::Float(x))) => {
                rows::case_float_value(*x, at(), &|| field(path))?
            }
            (Raw::Num(text), Some(Special::Verbatim)) => Raw::Num(text.clone()).to_value(),
            (Raw::Num(text), _) if at().is_some() => {
                let x: f64 = text.parse().map_err(|_| {
                    WriteError(case_error(&format!(
                        "internal error: {text} is not a number"
                    )))
                })?;
                rows::case_float_value(x, at(), &|| field(path))?
            }
            (Raw::Arr(items), _) => {
                let mut out = Vec::with_capacity(items.len());
                for (i, x) in items.iter().enumerate() {
                    path.push(format!("[{i}]"));
                    out.push(self.value(x, path)?);
                    path.pop();
                }
                Value::Array(out)
            }
            (Raw::Obj(fields), _) => {
                let mut out = serde_json::Map::new();
                for (k, x) in fields {
                    path.push(k.to_string());
                    out.insert(k.to_string(), self.value(x, path)?);
                    path.pop();
                }
                Value::Object(out)
            }
            (other, _) => other.to_value(),
        })
    }
}

/// The plan of a JSON plan text, every key checked.
fn plan_of(text: &str) -> Result<Plan, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("the plan is not JSON: {e}"))?;
    let Value::Object(m) = v else {
        return Err("the plan is a JSON object".into());
    };
    let mut plan = Plan::default();
    for (k, x) in &m {
        match k.as_str() {
            "tests" => plan.tests = names(k, x)?,
            "classes" => plan.classes = names(k, x)?,
            "count" => plan.count = whole(k, x)?,
            "seed" => plan.seed = whole(k, x)?,
            "arith" => {
                plan.precision = x
                    .as_str()
                    .and_then(oracle::arith::Precision::from_name)
                    .ok_or_else(|| format!("arith is \"f32\" or \"f64\", not {x}"))?
            }
            "shard" => {
                let pair = x
                    .as_array()
                    .filter(|a| a.len() == 2)
                    .ok_or_else(|| format!("shard is [k, n], two whole numbers, not {x}"))?;
                plan.shard = (whole(k, &pair[0])?, whole(k, &pair[1])?);
            }
            other => {
                return Err(format!(
                    "unknown plan key {other:?} (tests, classes, count, seed, arith, shard)"
                ));
            }
        }
    }
    if plan.tests.is_empty() {
        plan.tests = Plan::default().tests;
    }
    Ok(plan)
}

fn names(key: &str, v: &Value) -> Result<Vec<String>, String> {
    let bad = || format!("{key} is a list of names or one comma-separated string, not {v}");
    match v {
        Value::String(s) => Ok(s
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect()),
        Value::Array(items) => items
            .iter()
            .map(|x| x.as_str().map(str::to_string).ok_or_else(bad))
            .collect(),
        _ => Err(bad()),
    }
}

fn whole(key: &str, v: &Value) -> Result<u64, String> {
    v.as_u64()
        .ok_or_else(|| format!("{key} is a whole number from 0 to 2^64-1, not {v}"))
}

/// Why writing the cases stopped.
enum Stop {
    Plan(PlanError),
    TooMany,
}

impl From<PlanError> for Stop {
    fn from(e: PlanError) -> Stop {
        Stop::Plan(e)
    }
}

fn cases(plan: &Plan) -> Result<String, String> {
    let mut out = String::new();
    let mut lines = 0u64;
    let written = for_each_line(plan, |l| {
        lines += 1;
        if lines > MAX_CASE_LINES {
            return Err(Stop::TooMany);
        }
        out.push_str(&l);
        out.push('\n');
        Ok(())
    });
    match written {
        Ok(_) => Ok(out),
        Err(Stop::Plan(e)) => Err(e.to_string()),
        Err(Stop::TooMany) => Err(format!(
            "the plan writes more than {MAX_CASE_LINES} lines: shard it (shard: [k, n]) or lower count"
        )),
    }
}
