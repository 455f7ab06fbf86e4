//! Where things are in a scene file: spans to `file:line:col`, the curve a place is in,
//! one-line messages, and reading a file within the size limit.

use super::*;

/// A scene that failed to load: where and why.
///
/// ```
/// let e = vkcurves::Scene::parse("[[curve]]\nkind = \"spiral\"\n", "s.toml").unwrap_err();
/// assert_eq!((e.line, e.curve), (Some(2), Some(0)));
/// ```
#[derive(Debug, Error)]
#[error("{file}{}: {}{message}", location(*.line, *.column), curve.map(|c| format!("curve {c}: ")).unwrap_or_default())]
pub struct SceneError {
    /// The scene file's name, as given.
    pub file: String,
    /// 1-based line and column, where known.
    pub line: Option<usize>,
    /// 1-based column, in characters.
    pub column: Option<usize>,
    /// Index of the `[[curve]]` table in file order, where the error is in one.
    pub curve: Option<usize>,
    /// What is wrong.
    pub message: String,
}

pub(super) fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

/// The text being parsed and where it is: the file name and the whole text, so an error can
/// say `file:line:col` (see [`Source::err`]).
pub(super) struct Source<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
    /// Where the text the spans index starts in `text` (a table parsed on its own).
    pub(super) base: usize,
}

/// Longest error message, in characters.
pub(super) const MAX_MESSAGE_CHARS: usize = 240;

/// The index of the `[[curve]]` table that the text `before` ends in, if it ends in one: the
/// last table header before it is `[[curve]]`. A header is a line of `[name]` or `[[name]]`
/// alone (and a comment); lines of a multi-line array start with `[` too but are not headers.
pub(super) fn curve_at(before: &str) -> Option<usize> {
    let mut curves = 0;
    let mut in_curve = false;
    for line in before.lines() {
        if let Some(h) = table_header(line) {
            in_curve = h == "[[curve]]";
            curves += usize::from(in_curve);
        }
    }
    in_curve.then(|| curves - 1)
}

/// The table header on `line` (`[name]` or `[[name]]` alone, maybe with a comment), without
/// spaces, or None: lines of a multi-line array start with `[` too but are not headers.
pub(super) fn table_header(line: &str) -> Option<String> {
    let l = line.split('#').next().unwrap_or("").trim();
    let inner = l.strip_prefix('[')?.strip_suffix(']')?;
    let inner = inner
        .strip_prefix('[')
        .and_then(|i| i.strip_suffix(']'))
        .unwrap_or(inner)
        .trim();
    let name_like = !inner.is_empty()
        && inner
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.\" ".contains(c));
    name_like.then(|| l.replace(' ', ""))
}

impl Source<'_> {
    pub(super) fn err(
        &self,
        span: Option<Range<usize>>,
        curve: Option<usize>,
        message: String,
    ) -> SceneError {
        let mut curve = curve;
        let (line, column) = match &span {
            Some(r) => {
                let mut at = (r.start + self.base).min(self.text.len());
                while !self.text.is_char_boundary(at) {
                    at -= 1;
                }
                let before = &self.text[..at];
                let line = before.matches('\n').count() + 1;
                // Columns count characters, not bytes.
                let column = before[before.rfind('\n').map_or(0, |i| i + 1)..]
                    .chars()
                    .count()
                    + 1;
                // Errors the TOML reader finds (types, unknown keys) know only their place:
                // name the curve whose table holds it.
                curve = curve.or_else(|| curve_at(before));
                (Some(line), Some(column))
            }
            None => (None, None),
        };
        // One line per error (toml's messages can span several), and a bounded one: a value
        // quoted in it may be megabytes long.
        let mut message = plain_words(&message)
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        if message.chars().count() > MAX_MESSAGE_CHARS {
            message = message.chars().take(MAX_MESSAGE_CHARS).collect::<String>() + "...";
        }
        SceneError {
            // Control characters (a newline in a file name) would split the line.
            file: if self.file.chars().any(char::is_control) {
                self.file.escape_debug().to_string()
            } else {
                self.file.to_string()
            },
            line,
            column,
            curve,
            message,
        }
    }
}

/// Reads a scene file as UTF-8 text, at most [`MAX_SCENE_BYTES`], so a huge file or an
/// endless one (`/dev/zero`) is an error instead of exhausting memory.
pub fn read_text(path: &Path) -> Result<String, SceneError> {
    use std::io::Read as _;
    let file = path.display().to_string();
    let fail = |message: String| SceneError {
        file: file.clone(),
        line: None,
        column: None,
        curve: None,
        message,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SCENE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(format!("cannot read the scene file: {e}")))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(fail(format!(
            "the scene file is larger than {} MiB",
            MAX_SCENE_BYTES >> 20
        )));
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| fail(format!("the scene file is not UTF-8 text: {e}")))?;
    Ok(text)
}

/// The table headers of `text` (lines of `[name]` or `[[name]]` alone), without spaces.
pub fn table_headers(text: &str) -> Vec<String> {
    text.lines().filter_map(table_header).collect()
}

/// Places spans of a TOML text (or of one table parsed on its own) in their file, for
/// errors as `file:line:col: message` like the scene's own.
pub struct Locator<'a>(Source<'a>);

impl<'a> Locator<'a> {
    /// Spans are byte offsets into `text[base..]`.
    pub fn new(file: &'a str, text: &'a str, base: usize) -> Self {
        Locator(Source { file, text, base })
    }

    /// An error at `span` (None: the whole text), as `file:line:col: message`.
    pub fn error(&self, span: Option<Range<usize>>, message: String) -> SceneError {
        self.0.err(span, None, message)
    }
}

/// A scene file's `[test]` table (the settings of `vkcurves test`, which rendering ignores)
/// as `T`, with the locator of its spans; None when the file has no such table. Parses that
/// table alone where the file splits into tables, so a large scene costs little.
pub fn test_table<'a, T: serde::de::DeserializeOwned>(
    text: &'a str,
    file: &'a str,
) -> Result<Option<(T, Locator<'a>)>, SceneError> {
    if let Some(tables) = split_tables(text) {
        let mut found = tables.iter().filter(|(h, _)| h == "[test]");
        let known = |h: &str| matches!(h, "[canvas]" | "[[curve]]" | "[test]" | "[animation]");
        if tables.iter().all(|(h, _)| known(h)) {
            let Some((_, range)) = found.next() else {
                return Ok(None);
            };
            if found.next().is_none() {
                let at = Locator::new(file, text, range.start);
                return match toml::from_str(&text[range.clone()]) {
                    Ok(v) => Ok(Some((v, at))),
                    Err(e) => Err(at.error(e.span(), e.message().to_string())),
                };
            }
        }
    }
    #[derive(Deserialize)]
    struct Only<T> {
        test: Option<T>,
    }
    let at = Locator::new(file, text, 0);
    match toml::from_str::<Only<T>>(text) {
        Ok(o) => Ok(o.test.map(|t| (t, at))),
        Err(e) => Err(at.error(e.span(), e.message().to_string())),
    }
}

/// serde's type errors in plain words where a user is likely to meet them: `width = 6.0`
/// where a count of pixels is read says "invalid type: floating point `6.0`, expected i64".
fn plain_words(message: &str) -> std::borrow::Cow<'_, str> {
    let Some(rest) = message.strip_prefix("invalid type: ") else {
        return message.into();
    };
    let Some(got) = rest.strip_suffix(", expected i64") else {
        return message.into();
    };
    let hint = match got
        .strip_prefix("floating point `")
        .and_then(|v| v.strip_suffix('`'))
        .and_then(|v| v.parse::<f64>().ok())
    {
        Some(v) if v.fract() == 0.0 && v.abs() < 1e15 => format!(" (write {v:.0}, not {v:?})"),
        _ => String::new(),
    };
    format!("a whole number is needed here{hint}, got {got}").into()
}
