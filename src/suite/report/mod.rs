//! A suite run as JUnit XML and JSON (for CI) and as one self-contained HTML page (for
//! people): pure functions of the results, tested without a GPU.

use super::{CaseResult, Metric, Outcome, Shard, Summary};
use std::fmt::Write as _;

mod html;
mod json;
pub use html::html;
#[cfg(test)]
pub(crate) use html::{first_zoom as first_zoom_for_tests, words as words_for_tests};
pub use json::{json, JSON_SCHEMA};

/// What the reports say about the run as a whole.
#[derive(Clone, Debug)]
pub struct About {
    /// The suite's directory, as given.
    pub suite: String,
    /// The driver's description ([`crate::suite::Driver::description`]).
    pub driver: String,
    /// The driver's tag ([`crate::suite::driver_tag`]).
    pub driver_tag: String,
    /// The metric used.
    pub metric: Metric,
    /// The shard run, where one was asked for.
    pub shard: Option<Shard>,
    /// Wall-clock seconds of the whole run.
    pub seconds: f64,
}

/// Escapes text for XML and HTML content and attribute values. Characters XML 1.0 forbids
/// (most control characters) become U+FFFD, so any case name gives a well-formed file.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // As character references: an attribute value's raw tab or newline is read
            // back as a space (XML's attribute-value normalization), a name's newline lost.
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 || matches!(c as u32, 0xFFFE | 0xFFFF) => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// JUnit XML: one `testsuite` named `suite`, one `testcase` per case; a mismatch or missing
/// reference is a `failure` (message: the metric and the image paths), an unreadable scene
/// or reference an `error`.
pub fn junit(suite: &str, results: &[CaseResult]) -> String {
    let s = Summary::of(results);
    let time: f64 = results.iter().map(CaseResult::seconds).sum();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<testsuites name=\"vkcurves test\" tests=\"{n}\" failures=\"{f}\" errors=\"{e}\" time=\"{time:.3}\">\n  \
         <testsuite name=\"{name}\" tests=\"{n}\" failures=\"{f}\" errors=\"{e}\" skipped=\"0\" time=\"{time:.3}\">",
        n = results.len(),
        f = s.failed,
        e = s.errors,
        name = escape(suite),
    );
    for r in results {
        let _ = write!(
            x,
            "    <testcase name=\"{}\" classname=\"{}\" file=\"{}\" time=\"{:.3}\"",
            escape(&r.case.name),
            escape(suite),
            escape(&r.case.case_file.display().to_string()),
            r.seconds()
        );
        let body = match &r.outcome {
            Outcome::Pass => r
                .measure
                .as_ref()
                .map(|m| ("system-out", "", m.to_string())),
            Outcome::Blessed { .. } => Some(("system-out", "", r.line())),
            Outcome::Fail(m) => Some(("failure", "mismatch", m.clone())),
            Outcome::Error(m) => Some(("error", "error", m.clone())),
        };
        match body {
            None => x.push_str("/>\n"),
            Some(("system-out", _, text)) => {
                let _ = writeln!(
                    x,
                    ">\n      <system-out>{}</system-out>\n    </testcase>",
                    escape(&text)
                );
            }
            Some((element, kind, text)) => {
                let mut detail = text.clone();
                let reference = r.reference.as_ref().map_or(&r.case.reference, |u| &u.path);
                let _ = write!(
                    detail,
                    "\nscene: {}\nreference: {}",
                    r.case.scene_file.display(),
                    reference.display()
                );
                for (what, pic) in r.pictures.written() {
                    let _ = write!(detail, "\n{what}: {}", pic.path.display());
                }
                let _ = writeln!(
                    x,
                    ">\n      <{element} message=\"{}\" type=\"{kind}\">{}</{element}>\n    </testcase>",
                    escape(&text),
                    escape(&detail)
                );
            }
        }
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}
