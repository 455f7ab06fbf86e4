//! A suite run as JUnit XML (for CI) and as one self-contained HTML page (for people): pure
//! functions of the results, tested without a GPU.

use super::{CaseResult, Outcome, Picture, Summary};
use base64::Engine as _;
use std::fmt::Write as _;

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
            '\t' | '\n' | '\r' => out.push(c),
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
    let time: f64 = results.iter().map(|r| r.seconds).sum();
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
            r.seconds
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
                let _ = write!(
                    detail,
                    "\nscene: {}\nreference: {}",
                    r.case.scene_file.display(),
                    r.case.reference.display()
                );
                for (what, pic) in pictures(r) {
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

fn pictures(r: &CaseResult) -> impl Iterator<Item = (&'static str, &Picture)> {
    let p = &r.pictures;
    [
        ("expected", &p.expected),
        ("actual", &p.actual),
        ("diff", &p.diff),
    ]
    .into_iter()
    .filter_map(|(w, pic)| pic.as_ref().map(|pic| (w, pic)))
}

fn data_uri(pic: &Picture) -> String {
    format!(
        "data:image/png;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&pic.png)
    )
}

const STYLE: &str = "body{font:14px system-ui,sans-serif;margin:1.5em;color:#222}\
h1{font-size:1.3em}.FAIL,.ERROR{color:#b00}.PASS{color:#070}.BLESSED{color:#05a}\
section{border:1px solid #ccc;border-radius:6px;padding:.6em 1em;margin:1em 0}\
.row{display:flex;gap:1em;flex-wrap:wrap;align-items:flex-start}\
figure{margin:0}figcaption{font-size:.85em;color:#555}\
img{image-rendering:pixelated;border:1px solid #ddd;background:repeating-conic-gradient(#eee 0 25%,#fff 0 50%) 0 0/16px 16px;max-width:100%}\
.flip{position:relative;display:inline-block}.flip img.top{position:absolute;left:0;top:0}\
code{word-break:break-all}details{margin:.3em 0}";

/// Flips between expected and actual: the slider uncovers actual from the left; the button
/// shows one or the other whole.
const SCRIPT: &str = "function slide(r){var t=r.parentNode.querySelector('.flip .top');\
t.style.clipPath='inset(0 '+(100-r.value)+'% 0 0)'}\
function toggle(b){var r=b.parentNode.querySelector('input');r.value=r.value>50?0:100;slide(r)}";

/// One HTML page, images inline as data URIs: failing cases first with expected / actual /
/// diff side by side and a slider or toggle between expected and actual; passing cases
/// collapsed.
pub fn html(suite: &str, results: &[CaseResult]) -> String {
    let s = Summary::of(results);
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>vkcurves test {}</title><style>{STYLE}</style><script>{SCRIPT}</script></head><body>\n\
         <h1>vkcurves test {}</h1>\n<p class=\"{}\">{}</p>\n",
        escape(suite),
        escape(suite),
        if s.success() { "PASS" } else { "FAIL" },
        escape(&s.to_string())
    );
    let failing = |r: &&CaseResult| matches!(r.outcome, Outcome::Fail(_) | Outcome::Error(_));
    for r in results.iter().filter(failing) {
        let message = match &r.outcome {
            Outcome::Fail(m) | Outcome::Error(m) => m.as_str(),
            _ => "",
        };
        let _ = write!(
            h,
            "<section id=\"{id}\"><h2><span class=\"{v}\">{v}</span> {name}</h2>\n<p><code>{msg}</code></p>\n\
             <p>scene <code>{scene}</code>, reference <code>{reference}</code></p>\n<div class=\"row\">",
            id = escape(&r.case.name),
            v = r.verdict(),
            name = escape(&r.case.name),
            msg = escape(message),
            scene = escape(&r.case.scene_file.display().to_string()),
            reference = escape(&r.case.reference.display().to_string()),
        );
        for (what, pic) in pictures(r) {
            let _ = write!(
                h,
                "<figure><img alt=\"{what}\" src=\"{}\"><figcaption>{what}: <code>{}</code></figcaption></figure>",
                data_uri(pic),
                escape(&pic.path.display().to_string())
            );
        }
        h.push_str("</div>\n");
        if let (Some(e), Some(a)) = (&r.pictures.expected, &r.pictures.actual) {
            let _ = writeln!(
                h,
                "<div><p>expected under actual: drag to uncover actual from the left</p>\
                 <div class=\"flip\"><img alt=\"expected\" src=\"{}\"><img class=\"top\" alt=\"actual\" src=\"{}\" \
                 style=\"clip-path:inset(0 50% 0 0)\"></div><br>\
                 <input type=\"range\" min=\"0\" max=\"100\" value=\"50\" oninput=\"slide(this)\" aria-label=\"expected/actual\"> \
                 <button onclick=\"toggle(this)\">expected / actual</button></div>",
                data_uri(e),
                data_uri(a)
            );
        }
        h.push_str("</section>\n");
    }
    let passing: Vec<&CaseResult> = results.iter().filter(|r| !failing(r)).collect();
    if !passing.is_empty() {
        let _ = writeln!(h, "<h2>{} passing</h2>", passing.len());
        for r in passing {
            let _ = writeln!(
                h,
                "<details><summary><span class=\"{v}\">{v}</span> {}</summary><p><code>{}</code></p></details>",
                escape(&r.case.name),
                escape(&r.line()),
                v = r.verdict()
            );
        }
    }
    h.push_str("</body></html>\n");
    h
}
