//! The rayproof oracle as a WebAssembly module (`wasm32-unknown-unknown`),
//! for `bindings/wasm/rayproof.mjs`, which is its interface: nothing here
//! is meant to be called by hand.
//!
//! GMP does not build for wasm32, so this is the rug-free build of the
//! library: the robust exact forms decide every case (the answers the CLI
//! prints; the rug reference is the CLI's and the campaign's cross-check of
//! them, not a second answer).
//!
//! ## The ABI: strings in, one string out
//!
//! No wasm-bindgen: the interface is four calls on UTF-8 strings in the
//! module's memory, so that the module needs no generated glue and no
//! command-line tool pinned to a crate version to build.
//!
//! * [`rayproof_alloc`]`(len)` gives `len` bytes to write an argument into;
//!   [`rayproof_free`]`(ptr, len)` gives them back.
//! * [`rayproof_check`], [`rayproof_judge`], [`rayproof_cases`] read their
//!   argument from `(ptr, len)`, keep the answer in the module, and return
//!   its length in bytes; [`rayproof_result`] is where it is, until the next
//!   call. They never fail as calls: an unreadable line is an error row
//!   (`{"line":1,"error":"..."}`), as the CLI prints it.
//!
//! ## Numbers JavaScript can read with `JSON.parse`
//!
//! The CLI's rows write each float as the shortest decimal that reads back
//! as it *in its own precision*, and `JSON.parse` reads every decimal as an
//! f64: the f32 `t` printed `0.1` would come back as the f64 0.1. With
//! `js = 1`, [`rayproof_check`] and [`rayproof_judge`] write each f32 value
//! as the shortest decimal of that value *as an f64* (`0.10000000149011612`),
//! which `JSON.parse` reads back exactly; f64 values and integers are
//! written as the CLI writes them, which it reads exactly too.

use oracle::case::{parse_any, parse_raw};
use oracle::harness::export::{Plan, PlanError, for_each_line};
use serde_json::{Number, Value, json};
use std::cell::RefCell;
use std::str::FromStr;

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
        Err(e) => return error_row(&e),
    };
    let Ok(mut value) = serde_json::to_value(row) else {
        return error_row("internal error: the row did not serialize");
    };
    if js {
        for_js(&mut value, &mut Vec::new(), &|p| {
            oracle::rows::check_float(&case, p).map(|p| p.name())
        });
    }
    value.to_string()
}

fn judge(line: &str, t_ulps: u64, js: bool) -> String {
    let judged = oracle::judge::judge_line(1, line, &oracle::judge::Options { t_ulps });
    let mut value = judged.value();
    if js {
        // The judge row's one float of the claim's precision.
        let precision = parse_raw(line).ok().and_then(|raw| {
            raw.get("arith")
                .and_then(|a| a.as_str())
                .map(str::to_string)
        });
        let f32_claim = precision.as_deref() != Some("f64");
        for_js(&mut value, &mut Vec::new(), &|p| match p {
            ["exact", "t_nearest"] if f32_claim => Some("f32"),
            _ => None,
        });
    }
    value.to_string()
}

/// Rewrites each f32 value of `v` (where `precision` says `"f32"`) as the
/// shortest decimal of that value as an f64.
fn for_js<'a>(
    v: &'a mut Value,
    path: &mut Vec<&'a str>,
    precision: &dyn Fn(&[&str]) -> Option<&'static str>,
) {
    match v {
        Value::Number(n) => {
            if precision(path) == Some("f32")
                && let Some(x) = n.to_string().parse::<f32>().ok().filter(|x| x.is_finite())
                && let Ok(m) = Number::from_str(&format!("{:?}", f64::from(x)))
            {
                *n = m;
            }
        }
        Value::Object(m) => {
            for (k, x) in m.iter_mut() {
                path.push(k.as_str());
                for_js(x, path, precision);
                path.pop();
            }
        }
        Value::Array(items) => {
            for x in items.iter_mut() {
                for_js(x, path, precision);
            }
        }
        _ => {}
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
                plan.f64 = match x.as_str() {
                    Some("f32") => false,
                    Some("f64") => true,
                    _ => return Err(format!("arith is \"f32\" or \"f64\", not {x}")),
                }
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
