//! Variable stroke widths: a width profile along a curve's arc length (issue 19).
//!
//! A scene's `width` is a number (a constant stroke), a list of numbers (one per weld), or a
//! list of `[s, w]` stops, `s` the fraction of the curve's arc length in output pixels (as
//! dashes measure it), `w` pixels; the width is constant before the first stop and after the
//! last. Between stops it is interpolated in `s`:
//!
//! * `"linear"`: straight lines between stops;
//! * `"smooth"`: the monotone piecewise cubic Hermite interpolant of Fritsch and Carlson
//!   ("Monotone Piecewise Cubic Interpolation", SIAM J. Numer. Anal. 17(2), 1980): tangents
//!   start as the mean of the neighbouring secants (zero where the data turn, and at the two
//!   ends, so the curve meets the constant extensions with slope 0), then each interval's
//!   pair (alpha, beta) of tangent-to-secant ratios is pulled back into the circle
//!   alpha^2 + beta^2 <= 9, which their Theorem 2 / section 4 shows keeps each cubic piece
//!   monotone. So the width is C1 and never leaves the range of the two stops around it.
//!
//! The renderer strokes the polyline of samples as tapered capsules (the convex hull of the
//! discs at two consecutive samples, `glsl/taper.glsl`), whose width is linear between
//! samples; [`sample_params`] places samples at every stop and, for smooth profiles, as many
//! more as keep the linear pieces within [`WIDTH_TOLERANCE`] of the profile.

use crate::geometry::cpu::curve::range_param;
use crate::limits::{MAX_SAMPLES, MAX_STROKE_WIDTH};
use crate::{Curve, CurveKind};
use glam::{DVec2, DVec4};

/// Welds a per-weld `width` list has one entry for: a spline's k + 1 segment ends; a single
/// Bezier curve's, a line's or a path's two ends.
pub fn weld_count(curve: &Curve) -> usize {
    match curve.kind() {
        CurveKind::BezierSpline
        | CurveKind::Hermite
        | CurveKind::CatmullRom
        | CurveKind::BSpline => curve.segments() as usize + 1,
        CurveKind::Line
        | CurveKind::Quadratic
        | CurveKind::Cubic
        | CurveKind::Quintic
        | CurveKind::Path => 2,
    }
}

/// The global parameter of each weld ([`weld_count`]): `i / k`.
pub fn weld_params(curve: &Curve) -> Vec<f64> {
    let n = weld_count(curve);
    (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
}

/// How a profile's width runs between its stops.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WidthInterp {
    /// Straight between stops (`width_interp = "linear"`, the default).
    #[default]
    Linear,
    /// C1, monotone between stops, no overshoot (Fritsch-Carlson; `"smooth"`).
    Smooth,
}

impl WidthInterp {
    /// The scene's name for it.
    pub fn name(self) -> &'static str {
        match self {
            WidthInterp::Linear => "linear",
            WidthInterp::Smooth => "smooth",
        }
    }

    /// The interpolation named `name` in a scene.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "linear" => Some(WidthInterp::Linear),
            "smooth" => Some(WidthInterp::Smooth),
            _ => None,
        }
    }
}

/// Where a profile's widths sit along the curve, as written in the scene.
#[derive(Clone, Debug, PartialEq)]
pub enum WidthStops {
    /// One width per weld (splines: k + 1; other curves: their two ends), pixels; each
    /// weld's `s` is its share of the arc length.
    Welds(Vec<f32>),
    /// `[s, w]` stops: `s` in [0, 1] of the arc length, strictly increasing; `w` pixels.
    Stops(Vec<[f32; 2]>),
}

/// A stroke width that changes along the curve.
///
/// ```
/// use vkcurves::width::{WidthInterp, WidthProfile, WidthStops};
/// let p = WidthProfile { stops: WidthStops::Stops(vec![[0.0, 1.0], [0.5, 9.0], [1.0, 1.0]]), interp: WidthInterp::Linear };
/// let r = p.resolve(&[]);
/// assert_eq!(r.at(0.25), 5.0);
/// assert_eq!(p.max_width(), 9.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct WidthProfile {
    /// The widths and where they sit.
    pub stops: WidthStops,
    /// How the width runs between them.
    pub interp: WidthInterp,
}

/// Largest difference, in pixels of width, between the profile and the width the renderer
/// draws between two samples (the issue's 0.1 px along the stroke).
pub const WIDTH_TOLERANCE: f64 = 0.1;

impl WidthProfile {
    fn widths(&self) -> Vec<f32> {
        match &self.stops {
            WidthStops::Welds(w) => w.clone(),
            WidthStops::Stops(s) => s.iter().map(|p| p[1]).collect(),
        }
    }

    /// The widest the stroke gets, pixels.
    pub fn max_width(&self) -> f32 {
        self.widths().into_iter().fold(0.0, f32::max)
    }

    /// The narrowest, pixels.
    pub fn min_width(&self) -> f32 {
        self.widths().into_iter().fold(f32::INFINITY, f32::min)
    }

    /// Checks the profile for a curve with `welds` welds; the message names what is wrong.
    pub fn validate(&self, welds: usize, kind: &str) -> Result<(), String> {
        let bad_width = |i: usize, n: usize, w: f32, at_end: bool| -> Option<String> {
            let ok = w.is_finite() && w <= MAX_STROKE_WIDTH && (w > 0.0 || (w == 0.0 && at_end));
            (!ok).then(|| {
                let which = if n > 1 {
                    format!(" (entry {})", i + 1)
                } else {
                    String::new()
                };
                format!(
                    "width{which} must be above 0 and at most {MAX_STROKE_WIDTH} pixels (0 at an \
                     end of the curve only), got {w:?}"
                )
            })
        };
        match &self.stops {
            WidthStops::Welds(w) => {
                if w.len() != welds {
                    return Err(format!(
                        "width has {} entries, but a {kind} curve has {welds} welds: give one \
                         width per weld, or [s, w] stops",
                        w.len()
                    ));
                }
                for (i, &v) in w.iter().enumerate() {
                    if let Some(e) = bad_width(i, w.len(), v, i == 0 || i + 1 == w.len()) {
                        return Err(e);
                    }
                }
            }
            WidthStops::Stops(s) => {
                if s.is_empty() {
                    return Err("width stops are empty: give at least one [s, w]".into());
                }
                for (i, &[at, _]) in s.iter().enumerate() {
                    if !(0.0..=1.0).contains(&at) {
                        return Err(format!(
                            "width stop {}: s must be 0 to 1 (a fraction of the arc length), got {at:?}",
                            i + 1
                        ));
                    }
                    if i > 0 && at <= s[i - 1][0] {
                        return Err(format!(
                            "width stop {}: stops must be sorted by s, each above the last \
                             ({at} after {})",
                            i + 1,
                            s[i - 1][0]
                        ));
                    }
                }
                // Widths after the order: in `[[1, 0], [0, 2]]` the stops are out of order,
                // which is what to say (not that 0 is only allowed at an end).
                for (i, &[at, w]) in s.iter().enumerate() {
                    let at_end = (i == 0 && at == 0.0) || (i + 1 == s.len() && at == 1.0);
                    if let Some(e) = bad_width(i, s.len(), w, at_end) {
                        return Err(e);
                    }
                }
            }
        }
        if self.max_width() <= 0.0 {
            return Err("width is 0 everywhere: the stroke would draw nothing".into());
        }
        Ok(())
    }

    /// The profile as stops in f64 with their interpolant; `weld_s` is each weld's share of
    /// the arc length (for [`WidthStops::Welds`]; spaced evenly where it is not given).
    pub fn resolve(&self, weld_s: &[f64]) -> Resolved {
        let (s, w): (Vec<f64>, Vec<f64>) = match &self.stops {
            WidthStops::Welds(w) => w
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let at = weld_s.get(i).copied().unwrap_or_else(|| {
                        if w.len() > 1 {
                            i as f64 / (w.len() - 1) as f64
                        } else {
                            0.0
                        }
                    });
                    (at, f64::from(v))
                })
                .unzip(),
            WidthStops::Stops(st) => st
                .iter()
                .map(|&[a, v]| (f64::from(a), f64::from(v)))
                .unzip(),
        };
        let m = match self.interp {
            WidthInterp::Linear => Vec::new(),
            WidthInterp::Smooth => fritsch_carlson(&s, &w),
        };
        Resolved { s, w, m }
    }
}

/// Tangents of the monotone cubic Hermite interpolant through (s, w) (module doc). Zero at
/// both ends and wherever the data turn or stay level.
fn fritsch_carlson(s: &[f64], w: &[f64]) -> Vec<f64> {
    let n = s.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let secant = |k: usize| {
        let h = s[k + 1] - s[k];
        if h > 0.0 {
            (w[k + 1] - w[k]) / h
        } else {
            0.0
        }
    };
    for (k, mk) in m.iter_mut().enumerate().take(n - 1).skip(1) {
        let (a, b) = (secant(k - 1), secant(k));
        *mk = if a * b > 0.0 { (a + b) / 2.0 } else { 0.0 };
    }
    for k in 0..n - 1 {
        let d = secant(k);
        if d == 0.0 {
            m[k] = 0.0;
            m[k + 1] = 0.0;
            continue;
        }
        let (alpha, beta) = (m[k] / d, m[k + 1] / d);
        let r = alpha * alpha + beta * beta;
        if r > 9.0 {
            let tau = 3.0 / r.sqrt();
            m[k] = tau * alpha * d;
            m[k + 1] = tau * beta * d;
        }
    }
    m
}

/// A profile in f64, ready to evaluate ([`WidthProfile::resolve`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    s: Vec<f64>,
    w: Vec<f64>,
    /// Hermite tangents (smooth); empty for linear.
    m: Vec<f64>,
}

impl Resolved {
    /// The stops' positions along the arc length, fractions.
    pub fn stops(&self) -> &[f64] {
        &self.s
    }

    /// Whether it is smooth (cubic) between stops.
    pub fn is_smooth(&self) -> bool {
        !self.m.is_empty()
    }

    /// The width (pixels) at `s`, the fraction of the arc length.
    pub fn at(&self, s: f64) -> f64 {
        let n = self.s.len();
        if s <= self.s[0] || n == 1 {
            return self.w[0];
        }
        if s >= self.s[n - 1] {
            return self.w[n - 1];
        }
        let k = self.s.partition_point(|&x| x <= s) - 1;
        let h = self.s[k + 1] - self.s[k];
        if h <= 0.0 {
            return self.w[k + 1];
        }
        let u = (s - self.s[k]) / h;
        let (w0, w1) = (self.w[k], self.w[k + 1]);
        if self.m.is_empty() {
            return w0 + (w1 - w0) * u;
        }
        // The cubic Hermite basis on [0, 1].
        let (u2, u3) = (u * u, u * u * u);
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = u3 - 2.0 * u2 + u;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = u3 - u2;
        h00 * w0 + h10 * h * self.m[k] + h01 * w1 + h11 * h * self.m[k + 1]
    }
}

/// A curve's arc length in output pixels as a table over its global parameter: the length
/// of its f64 Bezier form's polyline, each segment at enough points (at least one per
/// `spacing` pixels of its control polygon, and `per_segment`) that chords and arcs agree far
/// within [`WIDTH_TOLERANCE`]; a path's move-tos add nothing. Lengths and parameters between
/// entries are interpolated linearly. A table, not [`crate::geometry::cpu::arclength`]'s adaptive
/// quadrature: a profile asks the length at every sample, and 5,000 curves' quadrature
/// tables took seconds.
#[derive(Clone, Debug)]
pub struct LengthTable {
    t: Vec<f64>,
    len: Vec<f64>,
}

impl LengthTable {
    /// The table of `curve` mapped to pixels by `to_px` (world, homogeneous, to pixels).
    pub fn new(
        curve: &Curve,
        to_px: &dyn Fn(DVec4) -> DVec2,
        per_segment: usize,
        spacing: f64,
    ) -> Self {
        let segments = crate::geometry::cpu::curve::CurveF64::new(curve).bezier_segments();
        let k = segments.len() as f64;
        let mut t = Vec::new();
        let mut len = Vec::new();
        let mut total = 0.0;
        for (j, (_, p)) in segments.iter().enumerate() {
            let polygon: f64 = p
                .windows(2)
                .map(|q| (to_px(q[1]) - to_px(q[0])).length())
                .sum();
            let m = ((polygon / spacing).ceil() as usize).clamp(per_segment.max(1), 1 << 16);
            let mut prev = to_px(p[0]);
            for i in 0..=m {
                let u = i as f64 / m as f64;
                let q = to_px(bezier_at(p, u));
                total += (q - prev).length();
                prev = q;
                t.push((j as f64 + u) / k);
                len.push(total);
            }
        }
        LengthTable { t, len }
    }

    /// The whole length, pixels.
    pub fn total(&self) -> f64 {
        self.len.last().copied().unwrap_or(0.0)
    }

    /// Length from 0 to global parameter `t`.
    pub fn length_at(&self, t: f64) -> f64 {
        let i = self.t.partition_point(|&x| x <= t);
        if i == 0 {
            return 0.0;
        }
        if i >= self.t.len() {
            return self.total();
        }
        let (t0, t1) = (self.t[i - 1], self.t[i]);
        let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        self.len[i - 1] + (self.len[i] - self.len[i - 1]) * u
    }

    /// The global parameter at length `l` (the first, where a stretch has no length).
    pub fn param_at(&self, l: f64) -> f64 {
        let i = self.len.partition_point(|&x| x < l);
        if i == 0 {
            return self.t.first().copied().unwrap_or(0.0);
        }
        if i >= self.len.len() {
            return self.t.last().copied().unwrap_or(1.0);
        }
        let (l0, l1) = (self.len[i - 1], self.len[i]);
        let u = if l1 > l0 { (l - l0) / (l1 - l0) } else { 0.0 };
        self.t[i - 1] + (self.t[i] - self.t[i - 1]) * u
    }
}

impl WidthProfile {
    /// The profile of the part of the curve between global parameters `t0 < t1` (a piece
    /// `split` cuts), as stops along the piece's own length: the widths at its two ends and
    /// every stop between, placed by `arc` (the whole curve's
    /// [`SceneCurve::measure`](crate::SceneCurve::measure)). Exact for linear
    /// profiles; a smooth one keeps its stops' widths, but its cubics next to a cut start
    /// level there (Fritsch-Carlson's ends).
    pub fn restricted(
        &self,
        arc: &LengthTable,
        weld_s: &[f64],
        [t0, t1]: [f64; 2],
    ) -> WidthProfile {
        let r = self.resolve(weld_s);
        let total = arc.total();
        let frac = |t: f64| {
            if total > 0.0 {
                arc.length_at(t) / total
            } else {
                t
            }
        };
        let (sa, sb) = (frac(t0), frac(t1));
        let mut stops = vec![[0.0f32, r.at(sa) as f32]];
        if sb > sa {
            for (&s, &w) in r.s.iter().zip(&r.w) {
                if s > sa && s < sb {
                    let at = ((s - sa) / (sb - sa)) as f32;
                    if at > stops.last().expect("one")[0] && at < 1.0 {
                        stops.push([at, w as f32]);
                    }
                }
            }
            stops.push([1.0, r.at(sb) as f32]);
        }
        WidthProfile {
            stops: WidthStops::Stops(stops),
            interp: self.interp,
        }
    }
}

/// A point of a Bezier segment (homogeneous control points) by de Casteljau.
fn bezier_at(p: &[DVec4], u: f64) -> DVec4 {
    // Degree 4 at most (the quintic's form); on the stack, as it runs for every table entry.
    let mut q = [DVec4::ZERO; 8];
    q[..p.len()].copy_from_slice(p);
    for level in (1..p.len()).rev() {
        for i in 0..level {
            q[i] = q[i] * (1.0 - u) + q[i + 1] * u;
        }
    }
    q[0]
}

/// A curve's profile measured along it, for one part (a subpath) of it: s at a part's
/// parameter t is the whole curve's arc length (output pixels) up to its global parameter
/// `span[0] + t (span[1] - span[0])`, over the whole length.
pub struct Along<'a> {
    /// The profile.
    pub profile: &'a Resolved,
    /// The whole curve's arc length, in output pixels.
    pub arc: &'a LengthTable,
    /// The whole curve's parameter range the part spans ([0, 1] for most curves).
    pub span: [f64; 2],
}

impl Along<'_> {
    fn s_at(&self, t: f64) -> f64 {
        let total = self.arc.total();
        if total > 0.0 {
            let g = self.span[0] + t * (self.span[1] - self.span[0]);
            (self.arc.length_at(g) / total).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    fn t_at(&self, s: f64) -> f64 {
        let g = self.arc.param_at(s * self.arc.total());
        let w = self.span[1] - self.span[0];
        if w > 0.0 {
            ((g - self.span[0]) / w).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The sample parameters and half widths (pixels, times `scale`) of a piece `range` of a
/// curve stroked with a profile: its `n` uniform samples (as `glsl/curve.glsl`'s
/// `curve_param` places them), every stop within the range, and for a smooth profile more
/// samples until every linear piece is within [`WIDTH_TOLERANCE`] of the profile, at most
/// [`MAX_SAMPLES`] in all (past that the pieces are left as they are).
///
/// A linear piece is tested where the profile leaves its chord most (`worst_deviation`:
/// the extremum of the cubic's distance to the chord, not only its midpoint, where an
/// antisymmetric smoothstep meets the chord) and split there, depth first, each sample
/// appended once: linear in the samples (times the logarithmic look-ups of s and t), where
/// an insertion per refinement was quadratic (65,536 smooth stops took minutes).
pub fn sample_params(
    along: &Along<'_>,
    range: [f32; 2],
    n: u32,
    scale: f32,
) -> (Vec<f32>, Vec<f32>) {
    // The uniform samples and the stops' parameters, both ascending: merged.
    let uniform = (0..n).map(|i| range_param(range, i, n));
    let mut stops: Vec<f32> = Vec::new();
    if range[1] > range[0] {
        let (s0, s1) = (
            along.s_at(f64::from(range[0])),
            along.s_at(f64::from(range[1])),
        );
        stops.extend(
            along
                .profile
                .stops()
                .iter()
                .filter(|&&s| s > s0 && s < s1)
                .map(|&s| along.t_at(s) as f32),
        );
    }
    let mut base: Vec<f32> = Vec::with_capacity(n as usize + stops.len());
    let (mut a, mut b) = (uniform.peekable(), stops.into_iter().peekable());
    loop {
        let next = match (a.peek(), b.peek()) {
            (Some(&x), Some(&y)) if y < x => b.next(),
            (Some(_), _) => a.next(),
            (None, _) => b.next(),
        };
        let Some(t) = next else { break };
        // Monotone by construction; a stop's parameter may repeat a sample's.
        if t >= range[0] && t <= range[1] && base.last().map_or(true, |&l| t > l) {
            base.push(t);
        }
    }
    let sample = |t: f32| {
        let s = along.s_at(f64::from(t));
        (t, s, along.profile.at(s))
    };
    let mut out: Vec<(f32, f64, f64)> = Vec::with_capacity(base.len());
    let refine = along.profile.is_smooth() && range[1] > range[0];
    let scale64 = f64::from(scale);
    let mut budget = (MAX_SAMPLES as usize).saturating_sub(base.len());
    let mut stack: Vec<(f32, f64, f64)> = Vec::new();
    for t in base {
        let right = sample(t);
        let Some(&first) = out.last() else {
            out.push(right);
            continue;
        };
        if !refine {
            out.push(right);
            continue;
        }
        // Depth first from the last sample towards `right`: the stack holds the right ends
        // still to reach, nearest on top.
        let mut left = first;
        stack.push(right);
        while let Some(&r) = stack.last() {
            let split = (budget > 0)
                .then(|| worst_deviation(along.profile, (left.1, left.2), (r.1, r.2)))
                .filter(|&(_, err)| err * scale64 > WIDTH_TOLERANCE / 2.0)
                .map(|(s, _)| along.t_at(s) as f32)
                .filter(|&tm| tm > left.0 && tm < r.0);
            match split {
                Some(tm) => {
                    budget -= 1;
                    stack.push(sample(tm));
                }
                None => {
                    stack.pop();
                    out.push(r);
                    left = r;
                }
            }
        }
    }
    let ts = out.iter().map(|v| v.0).collect();
    let radii = out.iter().map(|v| (v.2 * scale64 / 2.0) as f32).collect();
    (ts, radii)
}

/// Where between `(s0, w0)` and `(s1, w1)` the profile is farthest from the chord, and how
/// far (pixels of width). Inside one cubic piece the difference is a cubic vanishing at both
/// ends, `u (1 - u) (a + b u)`: fitted at u = 1/3 and 2/3, its extrema are the roots of
/// `a + 2 (b - a) u - 3 b u^2`; the profile itself is evaluated there (and at 1/3, 1/2, 2/3),
/// so a piece that spans a stop is still measured, not extrapolated.
fn worst_deviation(p: &Resolved, (s0, w0): (f64, f64), (s1, w1): (f64, f64)) -> (f64, f64) {
    let e = |u: f64| p.at(s0 + (s1 - s0) * u) - (w0 + (w1 - w0) * u);
    let (e1, e2) = (e(1.0 / 3.0), e(2.0 / 3.0));
    let (big1, big2) = (e1 * 4.5, e2 * 4.5);
    let b = 3.0 * (big2 - big1);
    let a = 2.0 * big1 - big2;
    // a + 2 (b - a) u - 3 b u^2 = 0.
    let (qa, qb, qc) = (-3.0 * b, 2.0 * (b - a), a);
    let mut roots = [f64::NAN; 2];
    if qa.abs() <= 1e-12 * (qb.abs() + qc.abs()) {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let q = -0.5 * (qb + qb.signum() * disc.sqrt());
            roots = [q / qa, if q != 0.0 { qc / q } else { f64::NAN }];
        }
    }
    let mut best = (0.5, e(0.5).abs());
    for (u, v) in [(1.0 / 3.0, e1.abs()), (2.0 / 3.0, e2.abs())] {
        if v > best.1 {
            best = (u, v);
        }
    }
    for u in roots {
        if u > 0.0 && u < 1.0 {
            let v = e(u).abs();
            if v > best.1 {
                best = (u, v);
            }
        }
    }
    (s0 + (s1 - s0) * best.0, best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    fn stops(s: &[[f32; 2]], interp: WidthInterp) -> WidthProfile {
        WidthProfile {
            stops: WidthStops::Stops(s.to_vec()),
            interp,
        }
    }

    #[test]
    fn linear_between_and_constant_outside() {
        let p = stops(&[[0.2, 2.0], [0.6, 10.0]], WidthInterp::Linear).resolve(&[]);
        assert_eq!(p.at(0.0), 2.0);
        assert_eq!(p.at(0.2), 2.0);
        assert!((p.at(0.4) - 6.0).abs() < 1e-5);
        assert_eq!(p.at(0.9), 10.0);
    }

    /// Fritsch-Carlson: C1 (checked by finite differences at the stops), monotone between
    /// stops and never outside them, on random data; a plain Catmull-Rom-like Hermite with
    /// mean tangents does overshoot on the same data (negative control).
    #[test]
    fn smooth_is_monotone_c1_and_never_overshoots() {
        let mut rng = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut overshoots_without = 0;
        for _ in 0..200 {
            let n = 3 + (next() * 6.0) as usize;
            let mut s: Vec<f32> = (0..n).map(|_| next() as f32).collect();
            s.sort_by(f32::total_cmp);
            s.dedup();
            let st: Vec<[f32; 2]> = s.iter().map(|&x| [x, 0.5 + 20.0 * next() as f32]).collect();
            let r = stops(&st, WidthInterp::Smooth).resolve(&[]);
            for k in 0..st.len() - 1 {
                let (a, b) = (f64::from(st[k][0]), f64::from(st[k + 1][0]));
                let (wa, wb) = (f64::from(st[k][1]), f64::from(st[k + 1][1]));
                let (lo, hi) = (wa.min(wb), wa.max(wb));
                let mut prev = wa;
                for j in 1..=50 {
                    let x = a + (b - a) * f64::from(j) / 50.0;
                    let v = r.at(x);
                    assert!(v >= lo - 1e-9 && v <= hi + 1e-9, "{v} outside [{lo}, {hi}]");
                    assert!((v - prev) * (wb - wa) >= -1e-9, "not monotone");
                    prev = v;
                }
            }
            // Finite differences a small share of the shortest interval wide; the slopes
            // reach 20 / that interval, so the bound is relative to the steepest secant.
            let gaps: Vec<f64> = st
                .windows(2)
                .map(|p| f64::from(p[1][0] - p[0][0]))
                .collect();
            let hmin = gaps.iter().copied().fold(f64::INFINITY, f64::min);
            let steep = 20.0 / hmin;
            for stop in &st {
                let x = f64::from(stop[0]);
                let e = 1e-6 * hmin;
                let left = (r.at(x) - r.at(x - e)) / e;
                let right = (r.at(x + e) - r.at(x)) / e;
                assert!(
                    (left - right).abs() < 1e-4 * steep,
                    "kink at {x}: {left} vs {right}"
                );
            }
            // The same tangents without the circle's limit.
            let (sv, wv): (Vec<f64>, Vec<f64>) = st
                .iter()
                .map(|p| (f64::from(p[0]), f64::from(p[1])))
                .unzip();
            let mut m = vec![0.0; sv.len()];
            for k in 1..sv.len() - 1 {
                m[k] = ((wv[k] - wv[k - 1]) / (sv[k] - sv[k - 1])
                    + (wv[k + 1] - wv[k]) / (sv[k + 1] - sv[k]))
                    / 2.0;
            }
            let plain = Resolved {
                s: sv.clone(),
                w: wv.clone(),
                m,
            };
            'outer: for k in 0..sv.len() - 1 {
                let (lo, hi) = (wv[k].min(wv[k + 1]), wv[k].max(wv[k + 1]));
                for j in 1..50 {
                    let v = plain.at(sv[k] + (sv[k + 1] - sv[k]) * f64::from(j) / 50.0);
                    if v < lo - 1e-6 || v > hi + 1e-6 {
                        overshoots_without += 1;
                        break 'outer;
                    }
                }
            }
        }
        assert!(overshoots_without > 20, "{overshoots_without}");
    }

    fn cubic() -> Curve {
        let p = [[0.0, 0.0], [1.0, 3.0], [4.0, -1.0], [5.0, 2.0]]
            .map(|[x, y]| glam::Vec4::new(x, y, 0.0, 1.0));
        Curve::new(CurveKind::Cubic, p.to_vec(), Vec::new()).unwrap()
    }

    /// The length table against the f64 adaptive quadrature of `cpu::arclength` (an
    /// independent method), in pixels of 40 per world unit.
    #[test]
    fn length_table_matches_quadrature() {
        let c = cubic();
        let to_px = |p: DVec4| DVec2::new(p.x / p.w * 40.0, -p.y / p.w * 40.0);
        let table = LengthTable::new(&c, &to_px, 128, 16.0);
        let arc = crate::geometry::cpu::arclength::ArcLength::in_space(
            &c,
            glam::DVec3::new(40.0, 40.0, 0.0),
        );
        assert!(
            (table.total() - arc.total()).abs() < 0.02,
            "{} {}",
            table.total(),
            arc.total()
        );
        for i in 0..=20 {
            let t = f64::from(i) / 20.0;
            assert!(
                (table.length_at(t) - arc.length_at(t)).abs() < 0.03,
                "t = {t}"
            );
            let l = arc.total() * t;
            assert!(
                (table.param_at(l) - arc.param_at(l)).abs() < 1e-3,
                "l = {l}"
            );
        }
    }

    /// Samples land on every stop inside the range, and between consecutive samples the
    /// linear width the renderer draws stays within WIDTH_TOLERANCE of the profile (checked
    /// at 20 points per piece) for smooth profiles; linear ones need the stops alone.
    /// Negative control: the uniform samples alone miss the 0.1 px bound.
    #[test]
    fn samples_follow_the_profile_within_a_tenth_of_a_pixel() {
        let c = cubic();
        let to_px = |p: DVec4| DVec2::new(p.x / p.w * 40.0, -p.y / p.w * 40.0);
        let table = LengthTable::new(&c, &to_px, 64, 16.0);
        for interp in [WidthInterp::Linear, WidthInterp::Smooth] {
            let p = stops(
                &[
                    [0.0, 0.0],
                    [0.13, 30.0],
                    [0.5, 4.0],
                    [0.77, 22.0],
                    [1.0, 1.0],
                ],
                interp,
            )
            .resolve(&[]);
            let along = Along {
                profile: &p,
                arc: &table,
                span: [0.0, 1.0],
            };
            for range in [[0.0, 1.0], [0.2, 0.9]] {
                let (ts, radii) = sample_params(&along, range, 24, 1.0);
                let s: Vec<f64> = ts.iter().map(|&t| along.s_at(f64::from(t))).collect();
                for &stop in p.stops() {
                    let inside = stop > s[0] && stop < *s.last().unwrap();
                    assert!(
                        !inside || s.iter().any(|&x| (x - stop).abs() < 1e-6),
                        "stop {stop}"
                    );
                }
                let mut worst = 0.0f64;
                for i in 0..ts.len() - 1 {
                    for j in 1..20 {
                        let u = f64::from(j) / 20.0;
                        let at = s[i] + (s[i + 1] - s[i]) * u;
                        let drawn =
                            2.0 * (f64::from(radii[i]) * (1.0 - u) + f64::from(radii[i + 1]) * u);
                        worst = worst.max((drawn - p.at(at)).abs());
                    }
                }
                assert!(
                    worst <= WIDTH_TOLERANCE + 1e-4,
                    "{interp:?} {range:?}: {worst}"
                );
                // The uniform samples alone, with the profile at each.
                let n = 24;
                let uni: Vec<f64> = (0..n)
                    .map(|i| along.s_at(f64::from(range_param(range, i, n))))
                    .collect();
                let mut off = 0.0f64;
                for i in 0..uni.len() - 1 {
                    for j in 1..20 {
                        let u = f64::from(j) / 20.0;
                        let at = uni[i] + (uni[i + 1] - uni[i]) * u;
                        let drawn = p.at(uni[i]) * (1.0 - u) + p.at(uni[i + 1]) * u;
                        off = off.max((drawn - p.at(at)).abs());
                    }
                }
                assert!(off > WIDTH_TOLERANCE, "{interp:?}: {off}");
            }
        }
    }

    /// The drawn width (linear between samples) against `want` at `at + 1` s across the piece:
    /// the largest difference, pixels.
    fn worst_against(
        along: &Along<'_>,
        ts: &[f32],
        radii: &[f32],
        want: &dyn Fn(f64) -> f64,
        at: u32,
    ) -> f64 {
        let s: Vec<f64> = ts.iter().map(|&t| along.s_at(f64::from(t))).collect();
        let (lo, hi) = (s[0], *s.last().unwrap());
        let mut worst = 0.0f64;
        for j in 0..=at {
            let at = lo + (hi - lo) * f64::from(j) / f64::from(at);
            let i = s.partition_point(|&x| x <= at).clamp(1, s.len() - 1) - 1;
            let u = if s[i + 1] > s[i] {
                (at - s[i]) / (s[i + 1] - s[i])
            } else {
                0.0
            };
            let drawn = 2.0 * (f64::from(radii[i]) * (1.0 - u) + f64::from(radii[i + 1]) * u);
            worst = worst.max((drawn - want(at)).abs());
        }
        worst
    }

    /// The length table of a 400 px horizontal line in pixel coordinates.
    fn line_400px() -> LengthTable {
        let line = Curve::new(
            CurveKind::Line,
            vec![
                Vec4::new(0.0, 0.0, 0.0, 1.0),
                Vec4::new(400.0, 0.0, 0.0, 1.0),
            ],
            vec![],
        )
        .unwrap();
        let to_px = |p: DVec4| DVec2::new(p.x / p.w, p.y / p.w);
        LengthTable::new(&line, &to_px, 64, 16.0)
    }

    /// Issue 32 item 6: a smooth profile on a straight line, `[[0, 2], [1, 100]]`, is the
    /// smoothstep `2 + 98 (3 s^2 - 2 s^3)` (two stops: level ends), which meets the chord at
    /// its midpoint: refinement that tested only midpoints drew it linear (76.2 px where it
    /// says 84.8). Now every s is within the tolerance of that closed form, on a line's few
    /// uniform samples and on more.
    #[test]
    fn a_smooth_profile_on_a_line_follows_its_closed_form() {
        let table = line_400px();
        let p = stops(&[[0.0, 2.0], [1.0, 100.0]], WidthInterp::Smooth).resolve(&[]);
        let along = Along {
            profile: &p,
            arc: &table,
            span: [0.0, 1.0],
        };
        let closed = |s: f64| 2.0 + 98.0 * (3.0 * s * s - 2.0 * s * s * s);
        assert!((closed(0.75) - 84.6875).abs() < 1e-12);
        for n in [2, 3, 24] {
            let (ts, radii) = sample_params(&along, [0.0, 1.0], n, 1.0);
            let worst = worst_against(&along, &ts, &radii, &closed, 10_000);
            assert!(
                worst <= WIDTH_TOLERANCE + 1e-4,
                "{n} samples: {worst} px ({} samples)",
                ts.len()
            );
            // Not by brute force: the sample count stays near the smoothstep's need.
            assert!(ts.len() < 400, "{}", ts.len());
        }
    }

    /// Issue 32 item 6: 65,536 smooth stops of random widths on a 400 px line (each stop a
    /// fraction of a pixel from the next) sample in linear time, bounded by MAX_SAMPLES, and
    /// within the tolerance of the profile wherever it is not at that bound (before: a
    /// `Vec::insert` per refinement, over 300 s).
    #[test]
    fn many_smooth_stops_sample_in_linear_time() {
        let table = line_400px();
        let mut rng = crate::geometry::cpu::testing::Rng::new(6);
        let n = crate::limits::MAX_WIDTH_STOPS;
        // Widths of 1 to 100 px a fraction of a pixel apart need more than the bound; 10 to
        // 12 px fit under it, and are then within the tolerance everywhere.
        for (lo, hi) in [(1.0, 100.0), (10.0, 12.0)] {
            let st: Vec<[f32; 2]> = (0..n)
                .map(|i| [i as f32 / (n - 1) as f32, rng.range(lo, hi) as f32])
                .collect();
            let p = stops(&st, WidthInterp::Smooth).resolve(&[]);
            let along = Along {
                profile: &p,
                arc: &table,
                span: [0.0, 1.0],
            };
            let start = std::time::Instant::now();
            let (ts, radii) = sample_params(&along, [0.0, 1.0], 2, 1.0);
            let took = start.elapsed();
            assert!(ts.len() <= MAX_SAMPLES as usize, "{}", ts.len());
            assert!(ts.windows(2).all(|w| w[0] < w[1]));
            assert!(
                took.as_secs_f64() < 20.0,
                "{took:?} for {} samples",
                ts.len()
            );
            eprintln!(
                "65,536 smooth stops of {lo} to {hi} px: {} samples in {took:?}",
                ts.len()
            );
            if hi - lo < 10.0 {
                assert!(ts.len() < MAX_SAMPLES as usize, "{}", ts.len());
                let worst = worst_against(&along, &ts, &radii, &|s| p.at(s), 400_000);
                assert!(worst <= WIDTH_TOLERANCE + 1e-3, "{worst}");
            }
        }
    }

    /// A linear profile restricted to a piece gives, along the piece, the whole's widths.
    #[test]
    fn restricted_profiles_keep_their_widths() {
        let c = cubic();
        let to_px = |p: DVec4| DVec2::new(p.x / p.w * 40.0, -p.y / p.w * 40.0);
        let arc = LengthTable::new(&c, &to_px, 128, 16.0);
        let p = stops(
            &[[0.0, 1.0], [0.3, 12.0], [0.6, 3.0], [1.0, 8.0]],
            WidthInterp::Linear,
        );
        let whole = p.resolve(&[]);
        let (t0, t1) = (0.25, 0.8);
        let piece = p.restricted(&arc, &[], [t0, t1]);
        assert!(piece.validate(2, "cubic").is_ok(), "{piece:?}");
        let part = piece.resolve(&[]);
        let total = arc.total();
        let (sa, sb) = (arc.length_at(t0) / total, arc.length_at(t1) / total);
        for i in 0..=50 {
            let u = f64::from(i) / 50.0;
            let s = sa + (sb - sa) * u;
            assert!((part.at(u) - whole.at(s)).abs() < 1e-4, "u = {u}");
        }
        // Negative control: the whole profile read along the piece is not the piece's.
        let off = (0..=50)
            .map(|i| (whole.at(f64::from(i) / 50.0) - part.at(f64::from(i) / 50.0)).abs())
            .fold(0.0, f64::max);
        assert!(off > 1.0, "{off}");
    }

    #[test]
    fn validation_messages() {
        let w = |v: Vec<f32>| WidthProfile {
            stops: WidthStops::Welds(v),
            interp: WidthInterp::Linear,
        };
        assert!(w(vec![1.0, 2.0, 3.0]).validate(3, "hermite").is_ok());
        assert!(w(vec![0.0, 2.0, 0.0]).validate(3, "hermite").is_ok());
        let e = w(vec![1.0, 2.0]).validate(3, "hermite").unwrap_err();
        assert!(e.contains("2 entries") && e.contains("3 welds"), "{e}");
        let e = w(vec![1.0, 0.0, 1.0]).validate(3, "hermite").unwrap_err();
        assert!(e.contains("entry 2") && e.contains("0 at an end"), "{e}");
        assert!(w(vec![1.0, 1001.0]).validate(2, "line").is_err());
        assert!(w(vec![0.0, 0.0]).validate(2, "line").is_err());
        let l = WidthInterp::Linear;
        assert!(stops(&[[0.0, 0.0], [1.0, 3.0]], l)
            .validate(2, "line")
            .is_ok());
        let e = stops(&[[0.1, 0.0], [1.0, 3.0]], l)
            .validate(2, "line")
            .unwrap_err();
        assert!(e.contains("0 at an end"), "{e}");
        let e = stops(&[[0.5, 1.0], [0.5, 3.0]], l)
            .validate(2, "line")
            .unwrap_err();
        assert!(e.contains("sorted"), "{e}");
        let e = stops(&[[0.5, 1.0], [1.5, 3.0]], l)
            .validate(2, "line")
            .unwrap_err();
        assert!(e.contains("0 to 1"), "{e}");
        assert!(stops(&[], l).validate(2, "line").is_err());
        assert!(stops(&[[0.5, f32::NAN]], l).validate(2, "line").is_err());
    }
}
