//! SVG path data (`d`, SVG 1.1 section 8.3) as cubic Bezier segments, for `kind = "path"`.
//!
//! Supported: M L H V C S Q T A Z, absolute and relative, implicit repeats (pairs after a
//! move-to are line-tos), and SVG's run-together numbers (`10-5`, `.5.5`) and flags
//! (`a1 1 0 1150 50`).
//!
//! An elliptical arc (`A rx ry x-axis-rotation large-arc-flag sweep-flag x y`) is taken as SVG
//! 1.1's implementation notes define it (Appendix F.6, "Elliptical arc implementation
//! notes"): identical end points omit the arc (F.6.2); a zero radius makes it a straight
//! line (F.6.2); negative radii are taken as their absolute values and radii too small to
//! reach the end point are scaled up by `sqrt(Lambda)`, `Lambda = x1'^2/rx^2 + y1'^2/ry^2`
//! (F.6.6); the end points are converted to the centre parameterization by F.6.5's
//! formulas (F.6.5.1 to F.6.5.6: the sign of the centre's root from the two flags, the
//! start angle and the sweep, adjusted to the sweep flag's direction). The arc is then cut
//! into pieces of at most a quarter turn, each the standard cubic of an elliptical arc
//! through its two end points with tangent handles `4/3 tan(delta/4)` of the derivative
//! (radial error at most 2.7e-4 of the radius for a quarter turn: drawing accuracy, like
//! every curve's polyline), the last ending exactly at the given end point.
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

    /// An arc's flag: one character, `0` or `1` (SVG's grammar lets flags run together with
    /// what follows: `11` is two flags).
    fn flag(&mut self) -> Result<bool, PathError> {
        self.skip_separators()?;
        let v = match self.chars.get(self.pos).map(|&(_, c)| c) {
            Some('0') => false,
            Some('1') => true,
            Some(c) => return Err(self.err(format!("an arc flag must be 0 or 1, found {c:?}"))),
            None => {
                return Err(self.err("expected an arc flag (0 or 1), found the end of the data"))
            }
        };
        self.pos += 1;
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
                let (rx, ry) = (lx.number()?, lx.number()?);
                let rotation = lx.number()?;
                let (large, sweep) = (lx.flag()?, lx.flag()?);
                let p = base + lx.pair()?;
                for seg in arc_cubics(current, DVec2::new(rx, ry), rotation, large, sweep, p) {
                    push(&mut out, &mut started, seg, &lx)?;
                }
                current = p;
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

/// An SVG arc's centre parameterization (SVG 1.1, F.6.5): centre, radii (after F.6.6's
/// correction), the x axis's rotation (radians), the start angle and the signed sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArcCenter {
    pub(crate) center: DVec2,
    pub(crate) radii: DVec2,
    pub(crate) phi: f64,
    pub(crate) theta1: f64,
    pub(crate) dtheta: f64,
}

impl ArcCenter {
    /// The arc's point at angle `theta` and its derivative in `theta` (F.6.3).
    fn at(&self, theta: f64) -> (DVec2, DVec2) {
        let rot = DVec2::from_angle(self.phi);
        let (s, c) = theta.sin_cos();
        let p = self.center + rot.rotate(DVec2::new(self.radii.x * c, self.radii.y * s));
        let d = rot.rotate(DVec2::new(-self.radii.x * s, self.radii.y * c));
        (p, d)
    }
}

/// The centre parameterization of the arc from `p1` to `p2` (SVG 1.1, F.6.5 and F.6.6), or
/// None where F.6.2 makes it no arc: equal end points (omitted) or a zero radius (a line).
/// `rotation` in degrees, as path data gives it.
pub(crate) fn arc_center(
    p1: DVec2,
    radii: DVec2,
    rotation: f64,
    large: bool,
    sweep: bool,
    p2: DVec2,
) -> Option<ArcCenter> {
    if p1 == p2 || radii.x == 0.0 || radii.y == 0.0 {
        return None;
    }
    // F.6.6 step 1: the absolute radii.
    let (mut rx, mut ry) = (radii.x.abs(), radii.y.abs());
    let phi = (rotation % 360.0).to_radians();
    let (sin, cos) = phi.sin_cos();
    // F.6.5.1: (x1', y1'), the half chord rotated by -phi.
    let h = (p1 - p2) / 2.0;
    let x1 = cos * h.x + sin * h.y;
    let y1 = -sin * h.x + cos * h.y;
    // F.6.6 steps 2 and 3: radii too small to reach are scaled up.
    let lambda = (x1 * x1) / (rx * rx) + (y1 * y1) / (ry * ry);
    if lambda > 1.0 {
        let k = lambda.sqrt();
        rx *= k;
        ry *= k;
    }
    // F.6.5.2: (cx', cy'), the sign + where the flags differ.
    let num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    let den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    let sign = if large != sweep { 1.0 } else { -1.0 };
    let coef = sign * (num / den).max(0.0).sqrt();
    let (cx1, cy1) = (coef * rx * y1 / ry, -coef * ry * x1 / rx);
    // F.6.5.3: the centre.
    let mid = (p1 + p2) / 2.0;
    let center = DVec2::new(cos * cx1 - sin * cy1 + mid.x, sin * cx1 + cos * cy1 + mid.y);
    // F.6.5.5 and F.6.5.6: the start angle and the sweep, of the sweep flag's sign.
    let angle = |u: DVec2, v: DVec2| u.perp_dot(v).atan2(u.dot(v));
    let u = DVec2::new((x1 - cx1) / rx, (y1 - cy1) / ry);
    let v = DVec2::new((-x1 - cx1) / rx, (-y1 - cy1) / ry);
    let theta1 = angle(DVec2::X, u);
    let mut dtheta = angle(u, v) % std::f64::consts::TAU;
    if !sweep && dtheta > 0.0 {
        dtheta -= std::f64::consts::TAU;
    } else if sweep && dtheta < 0.0 {
        dtheta += std::f64::consts::TAU;
    }
    Some(ArcCenter {
        center,
        radii: DVec2::new(rx, ry),
        phi,
        theta1,
        dtheta,
    })
}

/// The arc from `p1` to `p2` as cubics (module doc): none for equal end points, a line for
/// a zero radius.
fn arc_cubics(
    p1: DVec2,
    radii: DVec2,
    rotation: f64,
    large: bool,
    sweep: bool,
    p2: DVec2,
) -> Vec<[DVec2; 4]> {
    if p1 == p2 {
        return Vec::new();
    }
    let Some(a) = arc_center(p1, radii, rotation, large, sweep, p2) else {
        return vec![[p1, p1 + (p2 - p1) / 3.0, p1 + (p2 - p1) * (2.0 / 3.0), p2]];
    };
    let n = (a.dtheta.abs() / std::f64::consts::FRAC_PI_2)
        .ceil()
        .max(1.0) as usize;
    let delta = a.dtheta / n as f64;
    let k = 4.0 / 3.0 * (delta / 4.0).tan();
    let mut out = Vec::with_capacity(n);
    let mut from = p1;
    for i in 0..n {
        let (t0, t1) = (
            a.theta1 + delta * i as f64,
            a.theta1 + delta * (i + 1) as f64,
        );
        let (_, d0) = a.at(t0);
        let (e, d1) = a.at(t1);
        let to = if i + 1 == n { p2 } else { e };
        out.push([from, from + d0 * k, to - d1 * k, to]);
        from = to;
    }
    out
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

    /// Issue 32 item 15: arcs as SVG 1.1's implementation notes define them (F.6), against
    /// kurbo 0.11's `Arc::from_svg_arc` (an independent implementation of the same notes):
    /// the centre and radii (within 1e-6 of the arc's size) and the angles (1e-6) of 2,000
    /// seeded arcs (both flags, any rotation, radii
    /// too small, negative), and the cubics on the ellipse (radial error within 3e-4 of the
    /// radius), starting and ending at the given points, turning the way kurbo's sweep does.
    #[test]
    fn arcs_follow_the_svg_implementation_notes() {
        let mut rng = crate::geometry::cpu::testing::Rng::new(15);
        for _ in 0..2000 {
            let p1 = p(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0));
            let p2 = p(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0));
            let radii = p(rng.range(-60.0, 60.0), rng.range(-60.0, 60.0));
            let rotation = rng.range(-400.0, 400.0);
            let (large, sweep) = (rng.range(0.0, 1.0) < 0.5, rng.range(0.0, 1.0) < 0.5);
            let k = kurbo::Arc::from_svg_arc(&kurbo::SvgArc {
                from: kurbo::Point::new(p1.x, p1.y),
                to: kurbo::Point::new(p2.x, p2.y),
                radii: kurbo::Vec2::new(radii.x, radii.y),
                x_rotation: rotation.to_radians(),
                large_arc: large,
                sweep,
            })
            .expect("an arc");
            let a = arc_center(p1, radii, rotation, large, sweep, p2).expect("an arc");
            let what = format!("{p1} {p2} {radii} {rotation} {large} {sweep}: {a:?} vs {k:?}");
            // Within 1e-6: where the radii are scaled up the centre's root is of a rounding
            // difference (kurbo takes its absolute value, we clamp it at 0), so both are
            // within sqrt(eps) of the chord's middle.
            let size = 1.0 + k.radii.x.max(k.radii.y) + k.center.x.abs().max(k.center.y.abs());
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * size;
            assert!(
                close(a.center.x, k.center.x) && close(a.center.y, k.center.y),
                "{what}"
            );
            assert!(
                close(a.radii.x, k.radii.x) && close(a.radii.y, k.radii.y),
                "{what}"
            );
            assert!((a.dtheta - k.sweep_angle).abs() < 1e-6, "{what}");
            // Angles of the same direction.
            let turn = (a.theta1 - k.start_angle).rem_euclid(std::f64::consts::TAU);
            assert!(
                !(1e-6..=std::f64::consts::TAU - 1e-6).contains(&turn),
                "{what}"
            );
            let cubics = arc_cubics(p1, radii, rotation, large, sweep, p2);
            assert_eq!(cubics[0][0], p1);
            assert_eq!(cubics.last().unwrap()[3], p2);
            assert!(
                cubics.len() <= 4
                    && cubics.len() as f64 >= a.dtheta.abs() / std::f64::consts::FRAC_PI_2 - 1e-9
            );
            // On kurbo's ellipse: in the ellipse's own frame |(x/rx, y/ry)| = 1.
            let (kc, kr) = (p(k.center.x, k.center.y), p(k.radii.x, k.radii.y));
            let frame = DVec2::from_angle(-k.x_rotation);
            for c in &cubics {
                for i in 0..=16 {
                    let t = f64::from(i) / 16.0;
                    let mt = 1.0 - t;
                    let q = c[0] * (mt * mt * mt)
                        + c[1] * (3.0 * mt * mt * t)
                        + c[2] * (3.0 * mt * t * t)
                        + c[3] * (t * t * t);
                    let l = frame.rotate(q - kc);
                    let r = (l / kr).length();
                    assert!((r - 1.0).abs() < 3e-4, "{what}: {r}");
                }
            }
            // The middle of the arc, where kurbo's sweep puts it.
            let mid_angle = k.start_angle + k.sweep_angle / 2.0;
            let rot = DVec2::from_angle(k.x_rotation);
            let want = kc + rot.rotate(p(kr.x * mid_angle.cos(), kr.y * mid_angle.sin()));
            let nearest = cubics
                .iter()
                .flat_map(|c| {
                    (0..=64).map(move |i| {
                        let t = f64::from(i) / 64.0;
                        let mt = 1.0 - t;
                        c[0] * (mt * mt * mt)
                            + c[1] * (3.0 * mt * mt * t)
                            + c[2] * (3.0 * mt * t * t)
                            + c[3] * (t * t * t)
                    })
                })
                .map(|q| q.distance(want))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 0.05 * kr.max_element(), "{what}: {nearest}");
        }
        // F.6.2: equal end points omit the arc, a zero radius is a line.
        let d = parse("M 1 1 A 5 5 0 0 1 1 1 L 2 2", 10).unwrap();
        assert_eq!(d.segments.len(), 1);
        let d = parse("M 0 0 A 0 5 30 1 0 3 0", 10).unwrap();
        assert_eq!(
            d.segments,
            vec![[p(0., 0.), p(1., 0.), p(2., 0.), p(3., 0.)]]
        );
        // Flags run together with the numbers after them, relative arcs move from the
        // current point: a half circle of radius 1 from (2, 0) to (4, 0), then back.
        let d = parse("M2 0a1 1 0 112 0 1 1 0 01-2 0", 10).unwrap();
        assert_eq!(d.segments.len(), 4);
        assert_eq!(d.segments[1][3], p(4., 0.));
        assert_eq!(d.segments.last().unwrap()[3], p(2., 0.));
        let d = parse("M 0 0 a 1 1 0 0 1 2 0", 10).unwrap();
        assert_eq!(d.segments.len(), 2);
        // A half turn: two quarter cubics meeting at the top or the bottom of the circle.
        let top = d.segments[0][3];
        assert!(
            (top - p(1., -1.)).length() < 1e-12 || (top - p(1., 1.)).length() < 1e-12,
            "{top}"
        );
    }

    #[test]
    fn errors_point_at_the_character() {
        let e = |d: &str| parse(d, 100).unwrap_err();
        assert_eq!(e("M 0 0 A 1 1 0 2 1 2 2").at, 14);
        assert!(e("M 0 0 A 1 1 0 2 1 2 2")
            .message
            .contains("arc flag must be 0 or 1"));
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
