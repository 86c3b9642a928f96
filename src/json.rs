//! A strict, borrowing JSON reader for case lines.
//!
//! `serde_json::Value` with `arbitrary_precision` keeps every number's
//! text (which the case format needs: an f32 decimal must be rounded once,
//! from its text, never through f64), but allocates a string per number, a
//! hash map per object, and cannot see a key given twice. [`parse`] reads
//! one JSON text (RFC 8259) into a [`Raw`] tree that borrows from the
//! text: numbers stay slices of it, strings are borrowed unless they hold
//! escapes, objects are small vectors in input order. A key given twice in
//! one object is an error, and so is nesting deeper than [`MAX_DEPTH`]
//! (hostile input cannot overflow the stack). [`Raw::to_value`] gives a
//! `serde_json::Value` where one is wanted.

use serde_json::{Map, Number, Value};
use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt;
use std::str::FromStr;

/// Objects of up to this many keys are checked for a repeated key by a
/// scan (a case's objects have a handful); larger ones by a hash set.
const SCAN_KEYS: usize = 16;

/// The deepest nesting of arrays and objects read (a case needs 3).
pub const MAX_DEPTH: usize = 64;

/// A JSON value borrowing from its text.
#[derive(Debug, Clone, PartialEq)]
pub enum Raw<'a> {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A number, as its text (valid JSON number syntax).
    Num(Cow<'a, str>),
    /// A string, unescaped.
    Str(Cow<'a, str>),
    /// An array.
    Arr(Vec<Raw<'a>>),
    /// An object, keys in input order (each key once).
    Obj(Vec<(Cow<'a, str>, Raw<'a>)>),
}

/// Why a text is not one JSON value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum JsonError {
    /// Not JSON: what was wrong, at which byte (from 0).
    Syntax(String, usize),
    /// A key given twice in one object.
    DuplicateKey(String),
    /// Arrays and objects nested deeper than [`MAX_DEPTH`].
    TooDeep,
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JsonError::Syntax(what, at) => write!(f, "{what} at byte {}", at + 1),
            JsonError::DuplicateKey(k) => write!(f, "key {k:?} given twice"),
            JsonError::TooDeep => write!(f, "nested deeper than {MAX_DEPTH} levels"),
        }
    }
}

impl<'a> Raw<'a> {
    /// The value of `key`, if this is an object that has it.
    pub fn get(&self, key: &str) -> Option<&Raw<'a>> {
        match self {
            Raw::Obj(fields) => fields.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }

    /// The string, if this is one.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Raw::Str(s) => Some(s),
            _ => None,
        }
    }

    /// The fields, if this is an object.
    pub(crate) fn as_object(&self) -> Option<&[(Cow<'a, str>, Raw<'a>)]> {
        match self {
            Raw::Obj(fields) => Some(fields),
            _ => None,
        }
    }

    /// The items, if this is an array.
    pub fn as_array(&self) -> Option<&[Raw<'a>]> {
        match self {
            Raw::Arr(items) => Some(items),
            _ => None,
        }
    }

    /// The same value as a `serde_json::Value` (numbers keep their text).
    pub fn to_value(&self) -> Value {
        match self {
            Raw::Null => Value::Null,
            Raw::Bool(b) => Value::Bool(*b),
            Raw::Num(n) => n
                .parse::<Number>()
                .map_or_else(|_| Value::String(n.to_string()), Value::Number),
            Raw::Str(s) => Value::String(s.to_string()),
            Raw::Arr(items) => Value::Array(items.iter().map(Raw::to_value).collect()),
            Raw::Obj(fields) => Value::Object(
                fields
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_value()))
                    .collect::<Map<String, Value>>(),
            ),
        }
    }

    /// A value borrowing from a `serde_json::Value` (numbers by their text).
    pub(crate) fn from_value(v: &'a Value) -> Raw<'a> {
        match v {
            Value::Null => Raw::Null,
            Value::Bool(b) => Raw::Bool(*b),
            Value::Number(n) => Raw::Num(Cow::Owned(n.to_string())),
            Value::String(s) => Raw::Str(Cow::Borrowed(s)),
            Value::Array(items) => Raw::Arr(items.iter().map(Raw::from_value).collect()),
            Value::Object(m) => Raw::Obj(
                m.iter()
                    .map(|(k, v)| (Cow::Borrowed(k.as_str()), Raw::from_value(v)))
                    .collect(),
            ),
        }
    }
}

impl fmt::Display for Raw<'_> {
    /// Compact JSON.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Raw::Null => f.write_str("null"),
            Raw::Bool(b) => write!(f, "{b}"),
            Raw::Num(n) => f.write_str(n),
            Raw::Str(s) => write!(f, "{}", Value::String(s.to_string())),
            Raw::Arr(items) => {
                f.write_str("[")?;
                for (i, v) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(",")?;
                    }
                    write!(f, "{v}")?;
                }
                f.write_str("]")
            }
            Raw::Obj(fields) => {
                f.write_str("{")?;
                for (i, (k, v)) in fields.iter().enumerate() {
                    if i > 0 {
                        f.write_str(",")?;
                    }
                    write!(f, "{}:{v}", Value::String(k.to_string()))?;
                }
                f.write_str("}")
            }
        }
    }
}

/// Whether `a` and `b` are the same JSON value, numbers compared by the
/// value their text denotes, exactly, not by the text (`1`, `1.0`, `10e-1`
/// and `1E+0` are one number, as another JSON writer may write it; `-0` is
/// not `0`, as a case's `-0.0` is not its `0`), objects by their keys in
/// any order.
///
/// ```
/// use rayproof::json::same_value;
/// let v = |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap();
/// assert!(same_value(&v(r#"{"a": [1, 0.5], "b": 3e38}"#), &v(r#"{"b": 3.0E+38, "a": [1.0, 5e-1]}"#)));
/// assert!(!same_value(&v("[-0.0]"), &v("[0]")));
/// assert!(!same_value(&v("[0.1]"), &v("[0.10000000000000001]")));
/// ```
pub fn same_value(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.to_string(), y.to_string());
            match (decimal(&x), decimal(&y)) {
                (Some(x), Some(y)) => x == y,
                _ => x == y,
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_value(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_value(v, w)))
        }
        _ => a == b,
    }
}

/// A JSON number's value as (negative, its significant digits without
/// leading or trailing zeros, the power of ten of the last one): equal
/// exactly for equal values (zero has no digits and keeps its sign).
/// `None` for an exponent out of `i64`.
fn decimal(text: &str) -> Option<(bool, String, i64)> {
    let (neg, text) = match text.strip_prefix('-') {
        Some(t) => (true, t),
        None => (false, text),
    };
    let (mantissa, exp) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
        None => (text, 0),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = format!("{int}{frac}");
    let mut exp = exp.checked_sub(i64::try_from(frac.len()).ok()?)?;
    let digits = digits.trim_start_matches('0');
    let kept = digits.trim_end_matches('0');
    exp = exp.checked_add(i64::try_from(digits.len() - kept.len()).ok()?)?;
    if kept.is_empty() {
        return Some((neg, String::new(), 0));
    }
    Some((neg, kept.to_string(), exp))
}

/// Reads one JSON text (surrounding whitespace allowed, nothing else).
pub fn parse(text: &str) -> Result<Raw<'_>, JsonError> {
    let mut p = Parser {
        s: text,
        b: text.as_bytes(),
        i: 0,
    };
    p.ws();
    let v = p.value(0)?;
    p.ws();
    if p.i < p.b.len() {
        return Err(p.err("trailing characters after the JSON value"));
    }
    Ok(v)
}

struct Parser<'a> {
    s: &'a str,
    b: &'a [u8],
    i: usize,
}

impl<'a> Parser<'a> {
    fn err(&self, what: &str) -> JsonError {
        JsonError::Syntax(what.to_string(), self.i)
    }

    fn ws(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.b.get(self.i) {
            self.i += 1;
        }
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.b.get(self.i) == Some(&c) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    fn literal(&mut self, word: &str, v: Raw<'a>) -> Result<Raw<'a>, JsonError> {
        if self.b[self.i..].starts_with(word.as_bytes()) {
            self.i += word.len();
            Ok(v)
        } else {
            Err(self.err("invalid literal"))
        }
    }

    fn value(&mut self, depth: usize) -> Result<Raw<'a>, JsonError> {
        match self.b.get(self.i) {
            None => Err(self.err("unexpected end of input")),
            Some(b'{') => self.object(depth + 1),
            Some(b'[') => self.array(depth + 1),
            Some(b'"') => Ok(Raw::Str(self.string()?)),
            Some(b't') => self.literal("true", Raw::Bool(true)),
            Some(b'f') => self.literal("false", Raw::Bool(false)),
            Some(b'n') => self.literal("null", Raw::Null),
            Some(b'-' | b'0'..=b'9') => self.number(),
            Some(_) => Err(self.err("expected a JSON value")),
        }
    }

    fn array(&mut self, depth: usize) -> Result<Raw<'a>, JsonError> {
        if depth > MAX_DEPTH {
            return Err(JsonError::TooDeep);
        }
        self.i += 1;
        // Case arrays are short (coordinates, vertices): no regrowth.
        let mut items = Vec::with_capacity(4);
        self.ws();
        if self.eat(b']') {
            return Ok(Raw::Arr(items));
        }
        loop {
            self.ws();
            items.push(self.value(depth)?);
            self.ws();
            if self.eat(b',') {
                continue;
            }
            if self.eat(b']') {
                return Ok(Raw::Arr(items));
            }
            return Err(self.err("expected , or ] in an array"));
        }
    }

    fn object(&mut self, depth: usize) -> Result<Raw<'a>, JsonError> {
        if depth > MAX_DEPTH {
            return Err(JsonError::TooDeep);
        }
        self.i += 1;
        let mut fields: Vec<(Cow<'a, str>, Raw<'a>)> = Vec::with_capacity(8);
        // Keys seen, hashed once the object outgrows a linear scan: the
        // check stays linear in the object's size (10^6 keys took minutes
        // when every key was compared with every earlier one).
        let mut seen: Option<HashSet<Cow<'a, str>>> = None;
        self.ws();
        if self.eat(b'}') {
            return Ok(Raw::Obj(fields));
        }
        loop {
            self.ws();
            if self.b.get(self.i) != Some(&b'"') {
                return Err(self.err("expected a string key"));
            }
            let key = self.string()?;
            let twice = match &mut seen {
                Some(set) => !set.insert(key.clone()),
                None if fields.len() < SCAN_KEYS => fields.iter().any(|(k, _)| *k == key),
                None => {
                    let mut set: HashSet<Cow<'a, str>> =
                        fields.iter().map(|(k, _)| k.clone()).collect();
                    let twice = !set.insert(key.clone());
                    seen = Some(set);
                    twice
                }
            };
            if twice {
                return Err(JsonError::DuplicateKey(key.into_owned()));
            }
            self.ws();
            if !self.eat(b':') {
                return Err(self.err("expected : after a key"));
            }
            self.ws();
            let v = self.value(depth)?;
            fields.push((key, v));
            self.ws();
            if self.eat(b',') {
                continue;
            }
            if self.eat(b'}') {
                return Ok(Raw::Obj(fields));
            }
            return Err(self.err("expected , or } in an object"));
        }
    }

    fn number(&mut self) -> Result<Raw<'a>, JsonError> {
        let start = self.i;
        let digits = |p: &mut Self| {
            let s = p.i;
            while p.b.get(p.i).is_some_and(u8::is_ascii_digit) {
                p.i += 1;
            }
            p.i - s
        };
        self.eat(b'-');
        match self.b.get(self.i) {
            Some(b'0') => self.i += 1,
            Some(b'1'..=b'9') => {
                digits(self);
            }
            _ => return Err(self.err("invalid number")),
        }
        if self.eat(b'.') && digits(self) == 0 {
            return Err(self.err("invalid number: no digit after the point"));
        }
        if self.eat(b'e') || self.eat(b'E') {
            if !self.eat(b'+') {
                self.eat(b'-');
            }
            if digits(self) == 0 {
                return Err(self.err("invalid number: no digit in the exponent"));
            }
        }
        Ok(Raw::Num(Cow::Borrowed(&self.s[start..self.i])))
    }

    fn hex4(&mut self) -> Result<u32, JsonError> {
        let h = self
            .s
            .get(self.i..self.i + 4)
            .filter(|h| h.bytes().all(|c| c.is_ascii_hexdigit()))
            .ok_or_else(|| self.err("invalid \\u escape"))?;
        self.i += 4;
        Ok(u32::from_str_radix(h, 16).expect("four hex digits"))
    }

    fn string(&mut self) -> Result<Cow<'a, str>, JsonError> {
        self.i += 1;
        let start = self.i;
        // The common case: no escape, borrowed.
        if let Some(n) = memchr::memchr2(b'"', b'\\', &self.b[start..]) {
            let end = start + n;
            if self.b[end] == b'"' {
                if let Some(bad) = self.b[start..end].iter().position(|&c| c < 0x20) {
                    self.i = start + bad;
                    return Err(self.err("control character in a string"));
                }
                self.i = end + 1;
                return Ok(Cow::Borrowed(&self.s[start..end]));
            }
        }
        while let Some(&c) = self.b.get(self.i) {
            match c {
                b'\\' => break,
                b'"' => unreachable!("a quote before any escape was taken above"),
                0..=0x1f => return Err(self.err("control character in a string")),
                _ => self.i += 1,
            }
        }
        let mut out = String::from(&self.s[start..self.i]);
        loop {
            let Some(&c) = self.b.get(self.i) else {
                return Err(self.err("unterminated string"));
            };
            match c {
                b'"' => {
                    self.i += 1;
                    return Ok(Cow::Owned(out));
                }
                b'\\' => {
                    self.i += 1;
                    let Some(&e) = self.b.get(self.i) else {
                        return Err(self.err("unterminated string"));
                    };
                    self.i += 1;
                    match e {
                        b'"' => out.push('"'),
                        b'\\' => out.push('\\'),
                        b'/' => out.push('/'),
                        b'b' => out.push('\u{8}'),
                        b'f' => out.push('\u{c}'),
                        b'n' => out.push('\n'),
                        b'r' => out.push('\r'),
                        b't' => out.push('\t'),
                        b'u' => {
                            let hi = self.hex4()?;
                            let code = if (0xD800..0xDC00).contains(&hi) {
                                if !(self.eat(b'\\') && self.eat(b'u')) {
                                    return Err(self.err("lone surrogate in a \\u escape"));
                                }
                                let lo = self.hex4()?;
                                if !(0xDC00..0xE000).contains(&lo) {
                                    return Err(self.err("lone surrogate in a \\u escape"));
                                }
                                0x10000 + ((hi - 0xD800) << 10) + (lo - 0xDC00)
                            } else {
                                hi
                            };
                            out.push(
                                char::from_u32(code)
                                    .ok_or_else(|| self.err("lone surrogate in a \\u escape"))?,
                            );
                        }
                        _ => return Err(self.err("invalid escape")),
                    }
                }
                0..=0x1f => return Err(self.err("control character in a string")),
                _ => {
                    // Copy the run up to the next quote or escape.
                    let run = self.i;
                    while self
                        .b
                        .get(self.i)
                        .is_some_and(|&c| c != b'"' && c != b'\\' && c >= 0x20)
                    {
                        self.i += 1;
                    }
                    out.push_str(&self.s[run..self.i]);
                }
            }
        }
    }
}

/// An f32 as a JSON number, written as the shortest decimal that reads back
/// as the same f32 (`format!("{}", x)`; `-0` keeps its sign). Non-finite
/// values (which no validated coordinate holds, but an f32 result can)
/// become the strings `"inf"`, `"-inf"`, `"nan"`.
pub fn num(x: f32) -> Value {
    if x.is_finite() {
        Value::Number(Number::from_str(&format!("{x}")).expect("f32 Display is a JSON number"))
    } else {
        non_finite(f64::from(x))
    }
}

/// `"nan"`, `"inf"` or `"-inf"`.
fn non_finite(x: f64) -> Value {
    Value::String(
        if x.is_nan() {
            "nan"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        }
        .into(),
    )
}

/// An f64 as a JSON number, the shortest decimal that reads back as the
/// same f64 (`-0.0` keeps its sign); non-finite values as in [`num`].
pub fn num64(x: f64) -> Value {
    if x.is_finite() {
        let text = if x == 0.0 && x.is_sign_negative() {
            "-0.0".to_string()
        } else {
            format!("{x:?}")
        };
        Value::Number(Number::from_str(&text).expect("f64 Debug is a JSON number"))
    } else {
        non_finite(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_serde_json_reads_and_keeps_number_text() {
        for text in [
            r#"{"a": [1, -0.0, 1e-50, 0.1, 12345678901234567890], "b": {"c": "x\u00e9\"\\\n\ud83d\ude00"}, "d": [true, false, null], "e": []}"#,
            "  [ ]  ",
            "\"\"",
            "-0",
        ] {
            let raw = parse(text).unwrap();
            let v: Value = serde_json::from_str(text).unwrap();
            assert_eq!(raw.to_value(), v, "{text}");
            assert_eq!(serde_json::from_str::<Value>(&raw.to_string()).unwrap(), v);
        }
        let raw = parse("[0.1000000000000000055511151231257827]").unwrap();
        assert_eq!(
            raw.as_array().unwrap()[0],
            Raw::Num("0.1000000000000000055511151231257827".into())
        );
    }

    #[test]
    fn refuses_what_json_refuses() {
        for text in [
            "",
            "{",
            "[1,]",
            "{\"a\":1,}",
            "01",
            "1.",
            ".5",
            "1e",
            "+1",
            "-",
            "[1 2]",
            "{\"a\" 1}",
            "{1:2}",
            "\"\\x\"",
            "\"\\ud800\"",
            "\"a\u{1}\"",
            "nul",
            "[1] x",
            "\"abc",
            "NaN",
        ] {
            assert!(parse(text).is_err(), "{text:?} was accepted");
            assert!(
                serde_json::from_str::<Value>(text).is_err(),
                "{text:?}: serde disagrees"
            );
        }
    }

    #[test]
    fn a_key_twice_and_deep_nesting_are_errors() {
        assert_eq!(
            parse(r#"{"a": 1, "b": {"a": 2}, "a": 3}"#),
            Err(JsonError::DuplicateKey("a".into()))
        );
        assert!(parse(r#"{"a": {"a": 1}}"#).is_ok());
        let many = |n: usize, last: &str| {
            let mut s = String::from("{");
            for k in 0..n {
                s.push_str(&format!("\"k{k}\":0,"));
            }
            s + &format!("\"{last}\":1}}")
        };
        assert_eq!(
            parse(&many(1000, "k999")),
            Err(JsonError::DuplicateKey("k999".into()))
        );
        assert_eq!(
            parse(&many(1000, "k3")),
            Err(JsonError::DuplicateKey("k3".into()))
        );
        assert!(parse(&many(1000, "k1000")).is_ok());
        let deep = "[".repeat(100_000) + &"]".repeat(100_000);
        assert_eq!(parse(&deep), Err(JsonError::TooDeep));
    }
}
