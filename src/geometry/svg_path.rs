//! SVG path data (`d`, SVG 1.1 section 8.3) as cubic Bezier segments, for `kind = "path"`.
//!
//! Supported: M L H V C S Q T Z, absolute and relative, implicit repeats (pairs after a
//! move-to are line-tos), and SVG's run-together numbers (`10-5`, `.5.5`). Arcs (A) are
//! refused.
//!
//! Degenerate subpaths follow SVG's stroking rules (SVG 1.1 section 11.4) for round caps,
//! vkcurves' only caps: a zero-length subpath (`M 3 4 Z`, `M 3 4 L 3 4`) is stroked as a
//! dot, so a close-path right after a move-to is one segment of zero length; a lone move-to
//! (`M 3 4` with nothing after it) is not stroked and adds no segment. Data of lone
//! move-tos only parses to no segments at all (the scene keeps such a curve but draws
//! nothing). Lines and quadratics are raised to cubics exactly (degree elevation, in f64):
//! a line `P0 P1` is `(P0, P0 + (P1 - P0)/3, P0 + 2(P1 - P0)/3, P1)`, a quadratic `P0 Q P2` is
//! `(P0, P0 + 2/3 (Q - P0), P2 + 2/3 (Q - P2), P2)`.

use glam::DVec2;
use thiserror::Error;

/// Path data parsed: cubic segments and where each subpath starts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathData {
    /// Every segment as a cubic Bezier curve (lines and quadratics raised), in drawing order.
    pub segments: Vec<[DVec2; 4]>,
    /// Index of the first segment of each subpath, ascending, starting at 0 (empty when
    /// there are no segments).
    pub subpaths: Vec<u32>,
    /// The first move-to's point (where data of lone move-tos stands).
    pub first_move: DVec2,
}

/// A syntax error at a character of the path data.
#[derive(Debug, Error, PartialEq)]
#[error("{message}")]
pub struct PathError {
    /// 0-based character offset in the data.
    pub at: usize,
    /// What is wrong there.
    pub message: String,
}

struct Lexer<'a> {
    chars: Vec<(usize, char)>,
    pos: usize,
    text: &'a str,
    /// A comma may come next: SVG's grammar puts one only between two numbers.
    comma_allowed: bool,
    /// A comma was read and no number after it yet.
    comma_pending: bool,
}

impl Lexer<'_> {
    fn skip_separators(&mut self) -> Result<(), PathError> {
        while let Some(&(_, c)) = self.chars.get(self.pos) {
            if c == ',' {
                if !self.comma_allowed {
                    return Err(self.err("unexpected ',': a comma goes only between two numbers"));
                }
                self.comma_allowed = false;
                self.comma_pending = true;
            } else if !c.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
        Ok(())
    }

    fn peek(&mut self) -> Result<Option<char>, PathError> {
        self.skip_separators()?;
        let c = self.chars.get(self.pos).map(|&(_, c)| c);
        if self.comma_pending && !c.is_some_and(Self::starts_number) {
            return Err(self.err("a comma must be followed by a number"));
        }
        Ok(c)
    }

    fn err(&self, message: impl Into<String>) -> PathError {
        PathError {
            at: self.pos,
            message: message.into(),
        }
    }

    fn starts_number(c: char) -> bool {
        c.is_ascii_digit() || c == '.' || c == '-' || c == '+'
    }

    /// One number of SVG's grammar: sign, digits, fraction, exponent.
    fn number(&mut self) -> Result<f64, PathError> {
        self.skip_separators()?;
        let start = self.pos;
        let at = |l: &Self, i: usize| l.chars.get(i).map(|&(_, c)| c);
        let mut i = start;
        if matches!(at(self, i), Some('+' | '-')) {
            i += 1;
        }
        let mut digits = 0;
        while at(self, i).is_some_and(|c| c.is_ascii_digit()) {
            i += 1;
            digits += 1;
        }
        if at(self, i) == Some('.') {
            i += 1;
            while at(self, i).is_some_and(|c| c.is_ascii_digit()) {
                i += 1;
                digits += 1;
            }
        }
        if digits == 0 {
            return Err(self.err(match at(self, start) {
                Some(c) => format!("expected a number, found {c:?}"),
                None => "expected a number, found the end of the data".into(),
            }));
        }
        if matches!(at(self, i), Some('e' | 'E')) {
            let mut j = i + 1;
            if matches!(at(self, j), Some('+' | '-')) {
                j += 1;
            }
            if at(self, j).is_some_and(|c| c.is_ascii_digit()) {
                while at(self, j).is_some_and(|c| c.is_ascii_digit()) {
                    j += 1;
                }
                i = j;
            }
        }
        let from = self.chars[start].0;
        let to = self.chars.get(i).map_or(self.text.len(), |&(b, _)| b);
        let v: f64 = self.text[from..to]
            .parse()
            .map_err(|_| self.err("malformed number"))?;
        if !v.is_finite() || v.abs() > f64::from(f32::MAX) {
            return Err(self.err(format!(
                "number {} is beyond f32 range",
                &self.text[from..to]
            )));
        }
        self.pos = i;
        self.comma_allowed = true;
        self.comma_pending = false;
        Ok(v)
    }

    fn pair(&mut self) -> Result<DVec2, PathError> {
        let x = self.number()?;
        let y = self.number()?;
        Ok(DVec2::new(x, y))
    }
}

/// Parses path data; at most `max_segments` segments.
pub fn parse(d: &str, max_segments: usize) -> Result<PathData, PathError> {
    let mut lx = Lexer {
        chars: d.char_indices().collect(),
        pos: 0,
        text: d,
        comma_allowed: false,
        comma_pending: false,
    };
    let mut out = PathData::default();
    let mut current = DVec2::ZERO;
    let mut start = DVec2::ZERO;
    // The last command's second control point, for S (cubic) and T (quadratic) reflections.
    let mut last_cubic: Option<DVec2> = None;
    let mut last_quad: Option<DVec2> = None;
    // A subpath is open for segments (after M, or after Z until the next M).
    let mut started = false;
    let mut command: Option<char> = None;
    let push = |out: &mut PathData, started: &mut bool, seg: [DVec2; 4], lx: &Lexer| {
        if !*started {
            out.subpaths.push(out.segments.len() as u32);
            *started = true;
        }
        if out.segments.len() >= max_segments {
            return Err(lx.err(format!("more than {max_segments} segments")));
        }
        out.segments.push(seg);
        Ok(())
    };
    let line = |a: DVec2, b: DVec2| [a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b];
    let quad =
        |a: DVec2, q: DVec2, b: DVec2| [a, a + (q - a) * (2.0 / 3.0), b + (q - b) * (2.0 / 3.0), b];
    while let Some(c) = lx.peek()? {
        let cmd = if c.is_ascii_alphabetic() {
            lx.pos += 1;
            lx.comma_allowed = false;
            c
        } else if Lexer::starts_number(c) {
            match command {
                // Pairs after a move-to are line-tos.
                Some('M') => 'L',
                Some('m') => 'l',
                Some(z) if z.eq_ignore_ascii_case(&'z') => {
                    return Err(lx.err("a number after Z: start a command"))
                }
                Some(prev) => prev,
                None => return Err(lx.err("path data must start with a move-to (M or m)")),
            }
        } else {
            return Err(lx.err(format!("unexpected character {c:?}")));
        };
        if command.is_none() && !cmd.eq_ignore_ascii_case(&'m') {
            lx.pos -= 1;
            return Err(lx.err("path data must start with a move-to (M or m)"));
        }
        let rel = cmd.is_ascii_lowercase();
        let base = if rel { current } else { DVec2::ZERO };
        let (mut next_cubic, mut next_quad) = (None, None);
        match cmd.to_ascii_uppercase() {
            'M' => {
                current = base + lx.pair()?;
                if command.is_none() {
                    out.first_move = current;
                }
                start = current;
                started = false;
            }
            'L' => {
                let p = base + lx.pair()?;
                push(&mut out, &mut started, line(current, p), &lx)?;
                current = p;
            }
            'H' => {
                let x = lx.number()? + if rel { current.x } else { 0.0 };
                let p = DVec2::new(x, current.y);
                push(&mut out, &mut started, line(current, p), &lx)?;
                current = p;
            }
            'V' => {
                let y = lx.number()? + if rel { current.y } else { 0.0 };
                let p = DVec2::new(current.x, y);
                push(&mut out, &mut started, line(current, p), &lx)?;
                current = p;
            }
            'C' => {
                let (c1, c2, p) = (base + lx.pair()?, base + lx.pair()?, base + lx.pair()?);
                push(&mut out, &mut started, [current, c1, c2, p], &lx)?;
                next_cubic = Some(c2);
                current = p;
            }
            'S' => {
                let c1 = last_cubic.map_or(current, |c| 2.0 * current - c);
                let (c2, p) = (base + lx.pair()?, base + lx.pair()?);
                push(&mut out, &mut started, [current, c1, c2, p], &lx)?;
                next_cubic = Some(c2);
                current = p;
            }
            'Q' => {
                let (q, p) = (base + lx.pair()?, base + lx.pair()?);
                push(&mut out, &mut started, quad(current, q, p), &lx)?;
                next_quad = Some(q);
                current = p;
            }
            'T' => {
                let q = last_quad.map_or(current, |c| 2.0 * current - c);
                let p = base + lx.pair()?;
                push(&mut out, &mut started, quad(current, q, p), &lx)?;
                next_quad = Some(q);
                current = p;
            }
            'Z' => {
                if started && current != start {
                    push(&mut out, &mut started, line(current, start), &lx)?;
                } else if !started && command.is_some_and(|c| c.eq_ignore_ascii_case(&'m')) {
                    // `M p Z`: a zero-length subpath, which round caps stroke as a dot.
                    push(&mut out, &mut started, [current; 4], &lx)?;
                }
                current = start;
                // SVG: a drawing command after Z starts a new subpath at the same point.
                started = false;
            }
            'A' => {
                lx.pos -= 1;
                return Err(lx.err(
                    "arcs (A, a) are not supported: approximate them with cubic Beziers (C)",
                ));
            }
            _ => {
                lx.pos -= 1;
                return Err(lx.err(format!("unknown path command {cmd:?}")));
            }
        }
        last_cubic = next_cubic;
        last_quad = next_quad;
        command = Some(cmd);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn the_issue_example() {
        let d = parse(
            "M 10 10 C 20 20, 40 20, 50 10 S 80 0, 90 10 Q 95 20, 100 10 L 110 10 Z",
            100,
        )
        .unwrap();
        assert_eq!(d.subpaths, vec![0]);
        assert_eq!(d.segments.len(), 5);
        assert_eq!(
            d.segments[0],
            [p(10., 10.), p(20., 20.), p(40., 20.), p(50., 10.)]
        );
        // S reflects the previous second control point (40, 20) about (50, 10).
        assert_eq!(
            d.segments[1],
            [p(50., 10.), p(60., 0.), p(80., 0.), p(90., 10.)]
        );
        assert_eq!(d.segments[2][3], p(100., 10.));
        assert_eq!(d.segments[4][3], p(10., 10.), "Z closes to the start");
    }

    #[test]
    fn relative_commands_repeats_and_run_together_numbers() {
        let a = parse("m1,1 l1 0 0 1 h-1 v-1", 100).unwrap();
        let ends: Vec<DVec2> = a.segments.iter().map(|s| s[3]).collect();
        assert_eq!(ends, vec![p(2., 1.), p(2., 2.), p(1., 2.), p(1., 1.)]);
        // Pairs after a move-to are line-tos; "10-5" is two numbers, ".5.5" too.
        let b = parse("M0 0 10-5 .5.5", 100).unwrap();
        assert_eq!(b.segments[0][3], p(10., -5.));
        assert_eq!(b.segments[1][3], p(0.5, 0.5));
        let c = parse("M0 0 1e1 2E-1", 100).unwrap();
        assert_eq!(c.segments[0][3], p(10., 0.2));
    }

    /// Degree elevation is exact: the cubic traces the line and the quadratic.
    #[test]
    fn elevation_is_exact() {
        use crate::geometry::cpu::bezier::{cubic_bezier, quadratic_bezier};
        use crate::geometry::cpu::line::linear_bezier;
        let d = parse("M 1 2 L 7 3 Q 9 9 4 6", 10).unwrap();
        let v = |q: DVec2| glam::DVec4::new(q.x, q.y, 0.0, 1.0);
        let s = &d.segments;
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            let c0 = cubic_bezier(v(s[0][0]), v(s[0][1]), v(s[0][2]), v(s[0][3]), t);
            let l = linear_bezier(v(p(1., 2.)), v(p(7., 3.)), t);
            assert!((c0 - l).length() < 1e-12, "line at {t}");
            let c1 = cubic_bezier(v(s[1][0]), v(s[1][1]), v(s[1][2]), v(s[1][3]), t);
            let q = quadratic_bezier(v(p(7., 3.)), v(p(9., 9.)), v(p(4., 6.)), t);
            assert!((c1 - q).length() < 1e-12, "quadratic at {t}");
        }
    }

    #[test]
    fn subpaths_and_reflections() {
        let d = parse("M0 0 L1 0 M5 5 Q6 6 7 5 T9 5 Z l1 1", 100).unwrap();
        assert_eq!(d.subpaths, vec![0, 1, 4]);
        // T reflects Q's control (6, 6) about (7, 5): (8, 4); its cubic's first handle is
        // 2/3 of the way there.
        let t = d.segments[2];
        assert!((t[1] - (p(7., 5.) + (p(8., 4.) - p(7., 5.)) * (2.0 / 3.0))).length() < 1e-12);
        // After Z, l starts a new subpath at the closed subpath's start (5, 5).
        assert_eq!(d.segments[4][0], p(5., 5.));
        assert_eq!(d.segments[4][3], p(6., 6.));
    }

    #[test]
    fn errors_point_at_the_character() {
        let e = |d: &str| parse(d, 100).unwrap_err();
        assert_eq!(e("M 0 0 A 1 1 0 0 1 2 2").at, 6);
        assert!(e("M 0 0 A 1 1 0 0 1 2 2").message.contains("arcs"));
        assert_eq!(e("L 1 1").at, 0);
        assert_eq!(e("M 0 0 L 1 x").at, 10);
        assert!(e("M 0 0 L 1").message.contains("end of the data"));
        assert!(e("M 0 0 L 1e39 0").message.contains("f32"));
        assert!(parse("M0 0 L1 1 L2 2 L3 3", 2)
            .unwrap_err()
            .message
            .contains("more than 2"));
        assert_eq!(e("M 0 0 K 1 1").message, "unknown path command 'K'");
    }

    /// SVG's stroking of degenerate subpaths with round caps: `M p Z` is a zero-length
    /// subpath (a dot: one segment of four equal points), a lone move-to adds nothing, and
    /// data of move-tos only is no segment at all (not an error).
    #[test]
    fn degenerate_subpaths() {
        let d = parse("M-65.4,9z", 10).unwrap();
        assert_eq!(d.segments, vec![[p(-65.4, 9.); 4]]);
        assert_eq!(d.subpaths, vec![0]);
        // Between two drawn subpaths, and relative.
        let d = parse("M 0 0 L 1 0 m 4 4 z M 9 9 L 9 8", 10).unwrap();
        assert_eq!(d.subpaths, vec![0, 1, 2]);
        assert_eq!(d.segments[1], [p(5., 4.); 4]);
        // A lone move-to adds nothing; move-tos only are no segments, the first kept.
        let d = parse("M 1 2 M 3 4", 10).unwrap();
        assert!(d.segments.is_empty() && d.subpaths.is_empty());
        assert_eq!(d.first_move, p(1., 2.));
        assert_eq!(parse("M 0 0 M 1 1 L 2 2", 10).unwrap().segments.len(), 1);
        // A second Z is no new dot, and a closed subpath adds no closing segment.
        assert_eq!(
            parse("M 0 0 L 1 0 L 0 0 Z Z", 10).unwrap().segments.len(),
            2
        );
    }

    /// SVG's grammar: a comma only between two numbers (of one command's arguments).
    #[test]
    fn commas_only_between_numbers() {
        let e = |d: &str| parse(d, 100).unwrap_err();
        assert!(parse("M 0,0 L 2,2 3 , 3,4,4", 100).is_ok());
        assert!(parse("M0,0L2,2", 100).is_ok());
        for (d, at) in [
            ("M 0 0 L 2,,2", 10),
            (",M 0 0 L 2 2", 0),
            ("M, 0 0 L 2 2", 1),
            ("M 0 0 L 2 2,", 12),
            ("M 0 0, L 2 2", 7),
            ("M 0 0 L, 2 2", 7),
        ] {
            assert_eq!(e(d).at, at, "{d:?}: {}", e(d).message);
            assert!(e(d).message.contains("comma"), "{d:?}: {}", e(d).message);
        }
    }
}
