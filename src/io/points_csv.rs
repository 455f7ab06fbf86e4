//! Reading `x,y` rows (`vkcurves fit` and `nearest --points`): a CSV of points in order.
//!
//! A UTF-8 byte order mark (Excel's "CSV UTF-8") is stripped; lines end in LF, CRLF or a
//! lone CR (classic Mac, some exporters); blank lines are skipped. The first line is a header
//! only where none of its fields is a number (`x,y`); every other line must be exactly two
//! finite numbers, or it is an error naming its line: `0,abc`, `100,100,` or `1e400,0` as a
//! first line are errors, not headers, so no row is dropped silently.

use glam::DVec2;
use thiserror::Error;

/// A line of a points CSV that is not two finite numbers.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("line {line}: {reason}, got {text:?}")]
pub struct PointsCsvError {
    /// The line, from 1.
    pub line: usize,
    /// Its first 60 characters.
    pub text: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

/// The points of `text`, a CSV of `x,y` rows (module doc).
///
/// ```
/// let p = vkcurves::io::parse_points_csv("\u{feff}x,y\r1,2\r3,4.5\r")?;
/// assert_eq!(p, vec![glam::DVec2::new(1.0, 2.0), glam::DVec2::new(3.0, 4.5)]);
/// assert!(vkcurves::io::parse_points_csv("0,abc\n1,2\n").is_err());
/// # Ok::<(), vkcurves::io::PointsCsvError>(())
/// ```
pub fn parse_points_csv(text: &str) -> Result<Vec<DVec2>, PointsCsvError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    let mut first = true;
    // LF, CRLF and lone CR all end a line.
    let lines = text.split('\n').flat_map(|l| {
        let l = l.strip_suffix('\r').unwrap_or(l);
        l.split('\r')
    });
    for (i, raw) in lines.enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Vec<Option<f64>> = fields.iter().map(|v| v.parse::<f64>().ok()).collect();
        let was_first = std::mem::replace(&mut first, false);
        let error = |reason| PointsCsvError {
            line: i + 1,
            text: line.chars().take(60).collect(),
            reason,
        };
        match parsed[..] {
            [Some(x), Some(y)] if x.is_finite() && y.is_finite() => out.push(DVec2::new(x, y)),
            [Some(_), Some(_)] => return Err(error("the numbers must be finite")),
            _ if was_first && parsed.iter().all(Option::is_none) => {} // a header
            _ if parsed.len() != 2 => return Err(error("expected two numbers x,y")),
            _ => return Err(error("expected two numbers x,y (a field is not a number)")),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 32 item 4: a first line that is not two finite numbers was taken as a header
    /// and dropped (a BOM, `0,abc`, `100,100,`, `1e400,0`), so `nearest`'s queries shifted;
    /// a CR-only file gave no points. Only a line with no number is a header; everything else
    /// is an error at its line; a BOM is stripped; every line end works.
    #[test]
    fn rows_are_never_dropped() {
        let p = |x, y| DVec2::new(x, y);
        let two = vec![p(1.0, 2.0), p(3.0, 4.0)];
        for text in [
            "1,2\n3,4\n",
            "\u{feff}1,2\n3,4\n",
            "\u{feff}x,y\n1,2\n3,4",
            "x, y\r\n1, 2\r\n3, 4\r\n",
            "1,2\r3,4\r",
            "x,y\r1,2\r\r3,4",
            "\n1,2\n\n3,4\n\n",
        ] {
            assert_eq!(parse_points_csv(text), Ok(two.clone()), "{text:?}");
        }
        for (text, line) in [
            ("0,abc\n1,2\n", 1),
            ("100,100,\n1,2\n", 1),
            ("1e400,0\n1,2\n", 1),
            ("nan,1\n1,2\n", 1),
            ("1,2\n3\n", 2),
            ("x,y\r1,2\r3,4,5\r", 3),
            ("x,y\nx,y\n", 2),
            ("1,2\r\n\r\nfoo,bar\r\n", 3),
        ] {
            let e = parse_points_csv(text).expect_err(text);
            assert_eq!(e.line, line, "{text:?}: {e}");
        }
        assert_eq!(parse_points_csv(""), Ok(vec![]));
        assert_eq!(parse_points_csv("x,y\n"), Ok(vec![]));
    }
}
