//! Long arrays of numbers without the `toml` crate's tree. `toml` parses a document into a
//! tree of spanned values before serde sees any of it: about 70 bytes per number, so a
//! 120 MB `dash = [1, 1, ...]` took 9 GB. Before `toml` sees a text, [`parse_toml`] finds every
//! array of numbers (or of arrays of numbers) given as a value and longer than
//! [`MIN_EXTRACTED`] bytes, reads it straight into `f64`s, checks its entries against the
//! key's limit ([`entry_limit`]), and hands `toml` the text with the array replaced by a
//! short placeholder string padded to the same length, newlines kept, so every other span
//! and line number stays where it was. The field types [`Numbers`] and [`Rows`] take the
//! placeholder's array back from this thread's table of extracted arrays.
//!
//! The scan knows TOML's lexical structure (strings of the four kinds, comments, keys) and
//! TOML 1.0's number grammar (signs, `_` between digits, `0x`/`0o`/`0b`, `inf`, `nan`, no
//! leading zeros): a number reads to the same `f64` as through `toml` (tested against it).
//! An array holding anything else (strings, booleans, tables) is left to `toml`.

use super::*;
use crate::limits::{MAX_ARRAY_ENTRIES, MAX_CURVE_POINTS, MAX_DASH_ENTRIES, MAX_WIDTH_STOPS};
use std::cell::RefCell;

/// Arrays shorter than this many bytes of text are left to `toml` (they cost it little).
pub(super) const MIN_EXTRACTED: usize = 256;

/// Most numbers a point or velocity has (x, y, z, w).
const MAX_ROW: usize = 4;

/// One extracted array: its numbers, and for an array of arrays each inner one's length.
#[derive(Debug, Default, PartialEq)]
struct Extracted {
    values: Vec<f64>,
    rows: Option<Vec<u8>>,
}

thread_local! {
    /// The arrays extracted from the text [`parse_toml`] is parsing, by placeholder index.
    static EXTRACTED: RefCell<Vec<Option<Extracted>>> = const { RefCell::new(Vec::new()) };
}

/// The placeholder's prefix: a NUL, which a TOML string holds only as an escape.
const MARK: &str = "\\u0000vkcurves-array-";

/// The most entries an array given for `key` may have (the key's last part, as written).
pub(super) fn entry_limit(key: &str) -> usize {
    match key {
        "points" | "velocities" => MAX_CURVE_POINTS,
        "dash" => MAX_DASH_ENTRIES,
        "width" => MAX_WIDTH_STOPS,
        _ => MAX_ARRAY_ENTRIES,
    }
}

/// `toml::from_str` with long numeric arrays read on the side (see the module doc). Errors
/// are `(span in text, message)`, as `toml`'s.
pub(super) fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
) -> Result<T, (Option<Range<usize>>, String)> {
    let (text, extracted) = extract(text)?;
    if extracted.is_empty() {
        return toml::from_str(&text).map_err(|e| (e.span(), e.message().to_string()));
    }
    EXTRACTED.with(|x| *x.borrow_mut() = extracted.into_iter().map(Some).collect());
    let result = toml::from_str(&text).map_err(|e| (e.span(), e.message().to_string()));
    EXTRACTED.with(|x| x.borrow_mut().clear());
    result
}

/// A scan error: where and what.
type ScanError = (Option<Range<usize>>, String);

/// The text with each long numeric array replaced by its placeholder (borrowed when there is
/// none), and the arrays in placeholder order.
fn extract(text: &str) -> Result<(std::borrow::Cow<'_, str>, Vec<Extracted>), ScanError> {
    let bytes = text.as_bytes();
    let mut found: Vec<(Range<usize>, Extracted)> = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'#' => i = line_end(bytes, i),
            b'"' | b'\'' => i = string_end(bytes, i),
            b'=' => {
                let key = last_key(&text[..i]);
                let mut j = i + 1;
                while j < bytes.len() && matches!(bytes[j], b' ' | b'\t') {
                    j += 1;
                }
                i += 1;
                if bytes.get(j) == Some(&b'[') {
                    let mut scan = Scan {
                        text,
                        at: j,
                        key,
                        limit: entry_limit(key),
                    };
                    if let Some(array) = scan.array()? {
                        if scan.at - j >= MIN_EXTRACTED {
                            found.push((j..scan.at, array));
                        }
                        i = scan.at;
                    }
                }
            }
            _ => i += 1,
        }
    }
    if found.is_empty() {
        return Ok((text.into(), Vec::new()));
    }
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    let mut arrays = Vec::with_capacity(found.len());
    for (n, (range, array)) in found.into_iter().enumerate() {
        out.push_str(&text[at..range.start]);
        let mark = format!("\"{MARK}{n}\"");
        out.push_str(&mark);
        // The rest as spaces, its line breaks kept (so lines and later spans stay put).
        let rest = &text[range.start..range.end];
        for b in rest.bytes().skip(mark.len()) {
            out.push(if b == b'\n' { '\n' } else { ' ' });
        }
        at = range.end;
        arrays.push(array);
    }
    out.push_str(&text[at..]);
    debug_assert_eq!(out.len(), text.len());
    Ok((out.into(), arrays))
}

/// Where the line of byte `i` ends (at its newline or the text's end).
fn line_end(bytes: &[u8], i: usize) -> usize {
    bytes[i..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |p| i + p)
}

/// Past the string that starts at `i` (basic or literal, one line or multi-line); an
/// unterminated one ends at its line's end (one line) or the text's (multi-line), for
/// `toml` to report.
fn string_end(bytes: &[u8], i: usize) -> usize {
    let q = bytes[i];
    let multi = bytes.get(i + 1) == Some(&q) && bytes.get(i + 2) == Some(&q);
    let mut j = if multi { i + 3 } else { i + 1 };
    while j < bytes.len() {
        let b = bytes[j];
        if q == b'"' && b == b'\\' {
            j += 2;
            continue;
        }
        if !multi && b == b'\n' {
            return j;
        }
        if b == q {
            if !multi {
                return j + 1;
            }
            if bytes.get(j + 1) == Some(&q) && bytes.get(j + 2) == Some(&q) {
                // Up to two more quotes may close it ("""" ends with a quote inside).
                let mut end = j + 3;
                while end < bytes.len() && bytes[end] == q && end < j + 5 {
                    end += 1;
                }
                return end;
            }
        }
        j += 1;
    }
    bytes.len()
}

/// The last part of the key before a `=` (bare or quoted), for its limit.
fn last_key(before: &str) -> &str {
    let s = before.trim_end_matches([' ', '\t']);
    match s.as_bytes().last() {
        Some(&q @ (b'"' | b'\'')) => {
            let inner = &s[..s.len() - 1];
            match inner.rfind(q as char) {
                Some(open) => &inner[open + 1..],
                None => "",
            }
        }
        _ => {
            // After the last character that cannot be in a bare key (a whole character: it
            // may be several bytes).
            let start = s
                .char_indices()
                .rev()
                .find(|&(_, c)| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
                .map_or(0, |(p, c)| p + c.len_utf8());
            &s[start..]
        }
    }
}

struct Scan<'a> {
    text: &'a str,
    at: usize,
    key: &'a str,
    limit: usize,
}

impl Scan<'_> {
    fn peek(&self) -> Option<u8> {
        self.text.as_bytes().get(self.at).copied()
    }

    /// Skips whitespace, newlines and comments (all allowed between array entries).
    fn skip(&mut self) {
        while let Some(b) = self.peek() {
            match b {
                b' ' | b'\t' | b'\n' => self.at += 1,
                b'\r' if self.text.as_bytes().get(self.at + 1) == Some(&b'\n') => self.at += 2,
                b'#' => self.at = line_end(self.text.as_bytes(), self.at),
                _ => break,
            }
        }
    }

    fn err(&self, at: usize, message: String) -> ScanError {
        let end = (at + 1).min(self.text.len());
        (Some(at..end.max(at)), message)
    }

    /// The array at `self.at` (its `[`) if it holds only numbers, or only arrays of at most
    /// [`MAX_ROW`] numbers; None (and `self.at` unspecified) for anything else.
    fn array(&mut self) -> Result<Option<Extracted>, ScanError> {
        let open = self.at;
        self.at += 1;
        let mut out = Extracted::default();
        let mut rows: Vec<u8> = Vec::new();
        let mut entries = 0usize;
        loop {
            self.skip();
            match self.peek() {
                Some(b']') => {
                    self.at += 1;
                    break;
                }
                Some(b'[') => {
                    if entries > 0 && rows.is_empty() {
                        return Ok(None); // numbers, then an array: mixed
                    }
                    let row_at = self.at;
                    self.at += 1;
                    let before = out.values.len();
                    loop {
                        self.skip();
                        match self.peek() {
                            Some(b']') => {
                                self.at += 1;
                                break;
                            }
                            _ => {
                                let Some(v) = self.number() else {
                                    return Ok(None);
                                };
                                out.values.push(v);
                                if out.values.len() - before > MAX_ROW {
                                    return Err(self.err(
                                        row_at,
                                        format!(
                                            "{}: an entry has more than {MAX_ROW} numbers (x, y, \
                                             z, w)",
                                            self.name()
                                        ),
                                    ));
                                }
                                self.skip();
                                match self.peek() {
                                    Some(b',') => self.at += 1,
                                    Some(b']') => {}
                                    _ => return Ok(None),
                                }
                            }
                        }
                    }
                    rows.push((out.values.len() - before) as u8);
                }
                Some(_) => {
                    if !rows.is_empty() {
                        return Ok(None); // arrays, then a number: mixed
                    }
                    let Some(v) = self.number() else {
                        return Ok(None);
                    };
                    out.values.push(v);
                }
                None => return Ok(None),
            }
            entries += 1;
            if entries > self.limit {
                return Err(self.err(
                    open,
                    format!(
                        "{} has more than {} entries: the limit is {}",
                        self.name(),
                        self.limit,
                        self.limit
                    ),
                ));
            }
            self.skip();
            match self.peek() {
                Some(b',') => self.at += 1,
                Some(b']') => {}
                _ => return Ok(None),
            }
        }
        if !rows.is_empty() {
            out.rows = Some(rows);
        }
        Ok(Some(out))
    }

    fn name(&self) -> String {
        if self.key.is_empty() {
            "the array".into()
        } else {
            format!("`{}`", self.key)
        }
    }

    /// A TOML number at `self.at`, moving past it; None (not moved past) if the token is
    /// not one.
    fn number(&mut self) -> Option<f64> {
        let rest = &self.text[self.at..];
        let len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '+' | '-' | '.')))
            .unwrap_or(rest.len());
        let v = toml_number(&rest[..len])?;
        self.at += len;
        Some(v)
    }
}

/// Digits of `radix` with single `_` between them (TOML's `digit *( digit / _ digit )`),
/// without the `_`s (borrowed when there are none).
fn digits(s: &str, radix: u32) -> Option<std::borrow::Cow<'_, str>> {
    let b = s.as_bytes();
    if b.is_empty() || b[0] == b'_' || b[b.len() - 1] == b'_' {
        return None;
    }
    if !s.contains('_') {
        return b
            .iter()
            .all(|&c| char::from(c).is_digit(radix))
            .then_some(s.into());
    }
    if s.contains("__") {
        return None;
    }
    let clean: String = s.chars().filter(|&c| c != '_').collect();
    clean
        .chars()
        .all(|c| c.is_digit(radix))
        .then_some(clean.into())
}

/// A TOML 1.0 integer or float token as the `f64` serde gets from `toml` (integers through
/// i64 or u64, floats through Rust's `f64` parsing); None for anything else.
pub(super) fn toml_number(token: &str) -> Option<f64> {
    let (negative, body) = match token.as_bytes().first()? {
        b'+' => (false, &token[1..]),
        b'-' => (true, &token[1..]),
        _ => (false, token),
    };
    let signed = body.len() != token.len();
    match body {
        "inf" => {
            return Some(if negative {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            })
        }
        "nan" => return Some(if negative { -f64::NAN } else { f64::NAN }),
        _ => {}
    }
    for (prefix, radix) in [("0x", 16), ("0o", 8), ("0b", 2)] {
        if let Some(d) = body.strip_prefix(prefix) {
            if signed {
                return None; // no sign on these
            }
            return integer(i128::from_str_radix(&digits(d, radix)?, radix).ok()?);
        }
    }
    // Decimal: int-part, then an optional fraction and exponent.
    let (int, after) = match body.find(['.', 'e', 'E']) {
        Some(p) => (&body[..p], &body[p..]),
        None => (body, ""),
    };
    let int_digits = digits(int, 10)?;
    if int_digits.len() > 1 && int_digits.starts_with('0') {
        return None; // no leading zeros
    }
    let sign = if negative { "-" } else { "" };
    if after.is_empty() {
        if !token.contains('_') && !token.starts_with('+') {
            return integer(token.parse().ok()?);
        }
        return integer(format!("{sign}{int_digits}").parse().ok()?);
    }
    let (frac, exp) = match after.strip_prefix('.') {
        Some(f) => match f.find(['e', 'E']) {
            Some(p) => (Some(&f[..p]), Some(&f[p + 1..])),
            None => (Some(f), None),
        },
        None => (None, Some(&after[1..])),
    };
    let frac = frac
        .map(|f| digits(f, 10))
        .map_or(Some(None), |d| d.map(Some))?;
    let exp = match exp {
        None => None,
        Some(e) => {
            let (esign, ed) = match e.as_bytes().first()? {
                b'+' => ("", &e[1..]),
                b'-' => ("-", &e[1..]),
                _ => ("", e),
            };
            Some((esign, digits(ed, 10)?))
        }
    };
    let value: f64 = if token.contains('_') {
        let mut clean = format!("{sign}{int_digits}");
        if let Some(f) = frac {
            clean.push('.');
            clean.push_str(&f);
        }
        if let Some((esign, ed)) = exp {
            clean.push('e');
            clean.push_str(esign);
            clean.push_str(&ed);
        }
        clean.parse().ok()?
    } else {
        // The token itself is in Rust's float syntax.
        token.parse().ok()?
    };
    // toml refuses a float that overflows (only `inf` is infinite).
    value.is_finite().then_some(value)
}

/// An integer as `toml` hands it to serde's `f64`: from an i64, or a u64 above that; beyond
/// both it is an error there.
fn integer(v: i128) -> Option<f64> {
    if let Ok(i) = i64::try_from(v) {
        Some(i as f64)
    } else {
        u64::try_from(v).ok().map(|u| u as f64)
    }
}

/// The extracted array a placeholder string names, taken out of this thread's table.
fn take<E: serde::de::Error>(s: &str) -> Result<Extracted, E> {
    let n = s
        .strip_prefix('\0')
        .and_then(|r| r.strip_prefix("vkcurves-array-"))
        .and_then(|n| n.parse::<usize>().ok());
    n.and_then(|n| EXTRACTED.with(|x| x.borrow_mut().get_mut(n).and_then(Option::take)))
        .ok_or_else(|| E::invalid_type(serde::de::Unexpected::Str(s), &"an array"))
}

/// An array of numbers (`dash`): from `toml`, or extracted.
#[derive(Debug, Default, PartialEq)]
pub(super) struct Numbers(pub(super) Vec<f64>);

/// An array of arrays of numbers (`points`, `velocities`): from `toml`, or extracted.
#[derive(Debug, Default, PartialEq)]
pub(super) struct Rows(pub(super) Vec<Vec<f64>>);

impl std::ops::Deref for Numbers {
    type Target = Vec<f64>;
    fn deref(&self) -> &Vec<f64> {
        &self.0
    }
}

impl std::ops::Deref for Rows {
    type Target = Vec<Vec<f64>>;
    fn deref(&self) -> &Vec<Vec<f64>> {
        &self.0
    }
}

impl<'de> Deserialize<'de> for Numbers {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Numbers;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an array of numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut s: A,
            ) -> Result<Numbers, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = s.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Numbers(v))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<Numbers, E> {
                let x = take::<E>(s)?;
                if x.rows.is_some() {
                    return Err(E::invalid_type(
                        serde::de::Unexpected::Seq,
                        &"numbers, not arrays",
                    ));
                }
                Ok(Numbers(x.values))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for Rows {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Rows;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an array of arrays of numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut s: A) -> Result<Rows, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = s.next_element::<Vec<f64>>()? {
                    v.push(x);
                }
                Ok(Rows(v))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<Rows, E> {
                let x = take::<E>(s)?;
                let Some(rows) = x.rows else {
                    return Err(E::invalid_type(
                        serde::de::Unexpected::Float(x.values.first().copied().unwrap_or(0.0)),
                        &"an array",
                    ));
                };
                let mut at = 0;
                let out = rows
                    .iter()
                    .map(|&n| {
                        let row = x.values[at..at + usize::from(n)].to_vec();
                        at += usize::from(n);
                        row
                    })
                    .collect();
                Ok(Rows(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// A curve's `width`: a number, or an array of numbers (one per weld) or of `[s, w]` pairs
/// (stops): from `toml`, or extracted.
#[derive(Debug, PartialEq)]
pub(super) enum RawWidth {
    Number(f64),
    Numbers(Vec<f64>),
    Rows(Vec<Vec<f64>>),
}

impl<'de> Deserialize<'de> for RawWidth {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        /// One entry of the array: a number or an array of numbers.
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Entry {
            Number(f64),
            Row(Vec<f64>),
        }
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = RawWidth;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, an array of numbers (one per weld) or of [s, w] stops")
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<RawWidth, E> {
                Ok(RawWidth::Number(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<RawWidth, E> {
                Ok(RawWidth::Number(v as f64))
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<RawWidth, E> {
                Ok(RawWidth::Number(v))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut s: A,
            ) -> Result<RawWidth, A::Error> {
                let (mut numbers, mut rows) = (Vec::new(), Vec::new());
                while let Some(e) = s.next_element::<Entry>()? {
                    match e {
                        Entry::Number(v) => numbers.push(v),
                        Entry::Row(r) => rows.push(r),
                    }
                }
                match (numbers.is_empty(), rows.is_empty()) {
                    (false, false) => Err(serde::de::Error::custom(
                        "width mixes numbers and [s, w] stops: give one number per weld, or \
                         stops only",
                    )),
                    (true, false) => Ok(RawWidth::Rows(rows)),
                    _ => Ok(RawWidth::Numbers(numbers)),
                }
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<RawWidth, E> {
                let x = take::<E>(s)?;
                Ok(match x.rows {
                    None => RawWidth::Numbers(x.values),
                    Some(rows) => {
                        let mut at = 0;
                        RawWidth::Rows(
                            rows.iter()
                                .map(|&n| {
                                    let row = x.values[at..at + usize::from(n)].to_vec();
                                    at += usize::from(n);
                                    row
                                })
                                .collect(),
                        )
                    }
                })
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every token of a grammar-directed random set reads as `toml` reads it: the same f64
    /// (bit for bit, NaN's sign aside) or refused by both (as a value `v = TOKEN`).
    #[test]
    fn numbers_read_as_toml_reads_them() {
        #[derive(Deserialize)]
        struct One {
            v: f64,
        }
        let mut rng = crate::geometry::cpu::testing::Rng::new(3);
        let parts = [
            "0",
            "1",
            "7",
            "00",
            "01",
            "1_0",
            "1__0",
            "_1",
            "1_",
            "+",
            "-",
            ".",
            "e",
            "E",
            "e+",
            "e-",
            "0x",
            "0o",
            "0b",
            "ff",
            "DEAD",
            "_",
            "inf",
            "nan",
            "9223372036854775807",
            "9223372036854775808",
            "18446744073709551616",
            "5",
            "1e400",
            "2",
            "x",
            "0.",
            ".5",
            "1e05",
            "ffffffffffffffff",
            "1e-400",
            "1e308",
            "0e0",
        ];
        let (mut agree, mut numbers) = (0, 0);
        for _ in 0..20_000 {
            let n = 1 + rng.next_u64() % 4;
            let token: String = (0..n)
                .map(|_| parts[(rng.next_u64() as usize) % parts.len()])
                .collect();
            let ours = toml_number(&token);
            let theirs = toml::from_str::<One>(&format!("v = {token}"))
                .ok()
                .map(|o| o.v);
            match (ours, theirs) {
                (Some(a), Some(b)) if a.is_nan() && b.is_nan() => {}
                (Some(a), Some(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{token}"),
                (None, None) => {}
                _ => panic!("{token:?}: ours {ours:?}, toml {theirs:?}"),
            }
            agree += 1;
            numbers += usize::from(ours.is_some());
        }
        assert!(
            numbers > 2000 && agree - numbers > 2000,
            "{numbers} of {agree}"
        );
    }

    /// A long array parses to what `toml` gives, spans after it stay in place, and its
    /// limit is checked before any of it is kept.
    #[test]
    fn long_arrays_are_read_on_the_side() {
        #[derive(Deserialize, Debug, PartialEq)]
        struct T {
            dash: Numbers,
            points: Rows,
            after: Spanned<String>,
        }
        #[derive(Deserialize, Debug, PartialEq)]
        struct Plain {
            dash: Vec<f64>,
            points: Vec<Vec<f64>>,
            after: Spanned<String>,
        }
        let dash: Vec<String> = (0..200).map(|i| format!("{i}.5")).collect();
        let points: Vec<String> = (0..100).map(|i| format!("[{i}, -{i}e1] # c\n")).collect();
        let text = format!(
            "dash = [{}]\npoints = [\n{}]\nafter = \"x\"\n",
            dash.join(", "),
            points.join(",")
        );
        assert!(extract(&text).unwrap().1.len() == 2, "both extracted");
        let ours: T = parse_toml(&text).unwrap();
        let theirs: Plain = toml::from_str(&text).unwrap();
        assert_eq!(ours.dash.0, theirs.dash);
        assert_eq!(ours.points.0, theirs.points);
        assert_eq!(ours.after, theirs.after, "same span after the arrays");
        // Over the limit: one error at the array, before anything is stored.
        let many = format!("dash = [{}]\n", vec!["1"; MAX_DASH_ENTRIES + 1].join(","));
        let (span, message) = parse_toml::<T>(&many).unwrap_err();
        assert_eq!(span, Some(7..8));
        assert_eq!(
            message,
            format!(
                "`dash` has more than {MAX_DASH_ENTRIES} entries: the limit is {MAX_DASH_ENTRIES}"
            )
        );
        // Strings, tables or mixed entries are left to toml, which reports them.
        let mixed = format!("dash = [{}, \"x\"]\n", dash.join(", "));
        assert!(extract(&mixed).unwrap().1.is_empty());
        assert!(parse_toml::<T>(&mixed).is_err());
        // Found by the scene fuzz target: a multi-byte character right before a `=` (the
        // key's start was taken one byte after it, inside the character).
        assert_eq!(last_key("h\u{350}"), "");
        assert_eq!(last_key("x.\u{350}dash "), "dash");
        assert!(extract("h\u{350}= [1]\n").is_ok());
        assert!(Scene::parse("h\u{350}= [1]\n[[curve]]\nkind = \"line\"\n", "t.toml").is_err());
        // A key inside a string or a comment is not a key.
        let quoted = format!(
            "s = \"dash = [{}]\"\n# dash = [{}]\n",
            dash.join(","),
            dash.join(",")
        );
        assert!(extract(&quoted).unwrap().1.is_empty());
    }
}
