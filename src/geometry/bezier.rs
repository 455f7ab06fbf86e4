//! The f64 Bezier core every CPU analysis shares: a segment's value and first two
//! derivatives by de Casteljau ([`bezier_d`]; Farin, "Curves and Surfaces for CAGD", 5th ed.,
//! 4.1 and 4.3: the derivative of a degree-n curve is n times the difference of the last
//! level's two points), the projection `q = (x, y, z) / w` with the quotient rule
//! ([`project`]), a curve's segments in its Bezier form with the global-t scale
//! ([`Segments`]), the search for sign changes along a whole curve, welds included
//! ([`sign_changes`]), and the minimum search on (0, 1) ([`minima`]). `analysis`, `check` and the rest import it; it imports only the mirror.

use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::curve::Curve;
use glam::{DVec3, DVec4};

/// Relative tolerance of the continuity and cusp tests.
pub const TOLERANCE: f64 = 1e-6;

/// Grid steps per segment for brackets (of roots and minima).
pub(crate) const GRID: u32 = 128;

/// A Bezier segment's value and first two derivatives in its own s, by de Casteljau.
pub(crate) fn bezier_d(p: &[DVec4], s: f64) -> [DVec4; 3] {
    let n = p.len() - 1;
    // De Casteljau in place (degree at most 4): after the pass that leaves `m` points, keep
    // the level of three (for the second derivative) and of two (for the first).
    let mut q = [DVec4::ZERO; 5];
    q[..=n].copy_from_slice(p);
    let (mut two, mut three) = ([q[0], q[1]], [q[0], q[1], q[2]]);
    if n >= 2 {
        three.copy_from_slice(&q[..3]);
    }
    if n >= 1 {
        two.copy_from_slice(&q[..2]);
    }
    for m in (1..=n).rev() {
        for j in 0..m {
            q[j] = q[j].lerp(q[j + 1], s);
        }
        match m {
            3 => three.copy_from_slice(&q[..3]),
            2 => two.copy_from_slice(&q[..2]),
            _ => {}
        }
    }
    // The derivative is n times the difference of the last level's two points, the second
    // n (n - 1) times the second difference of the level of three.
    let d1 = if n >= 1 {
        (two[1] - two[0]) * n as f64
    } else {
        DVec4::ZERO
    };
    let d2 = if n >= 2 {
        (three[2] - 2.0 * three[1] + three[0]) * (n * (n - 1)) as f64
    } else {
        DVec4::ZERO
    };
    [q[0], d1, d2]
}

/// The projected point and its first two derivatives (quotient rule) from homogeneous ones.
pub(crate) fn project([p, d1, d2]: [DVec4; 3]) -> [DVec3; 3] {
    let (w, w1, w2) = (p.w, d1.w, d2.w);
    let q = p.truncate() / w;
    let q1 = (d1.truncate() - q * w1) / w;
    let q2 = (d2.truncate() - 2.0 * w1 * q1 - w2 * q) / w;
    [q, q1, q2]
}

/// The projected derivatives at `s` of a segment, scaled to the global t of `k` segments.
pub(crate) fn at(seg: &[DVec4], s: f64, k: f64) -> [DVec3; 3] {
    let [q, q1, q2] = project(bezier_d(seg, s));
    [q, q1 * k, q2 * (k * k)]
}

/// A curve's segments in f64 with the global-t scale.
pub(crate) struct Segments {
    pub(crate) segments: Vec<Vec<DVec4>>,
    pub(crate) k: f64,
    /// Per segment, the largest projected coordinate of its Bezier points.
    magnitude: Vec<f64>,
}

impl Segments {
    pub(crate) fn new(curve: &Curve) -> Segments {
        let segments: Vec<Vec<DVec4>> = CurveF64::new(curve)
            .bezier_segments()
            .into_iter()
            .map(|(_, p)| p)
            .collect();
        let k = segments.len() as f64;
        let magnitude = segments
            .iter()
            .map(|seg| {
                seg.iter()
                    .map(|p| (p.truncate() / p.w).abs().max_element())
                    .fold(0.0, f64::max)
            })
            .collect();
        Segments {
            segments,
            k,
            magnitude,
        }
    }

    /// A bound of the rounding of segment `i`'s `j`-th derivative (global t) where its true
    /// value is zero: `1e4` ulps of its coordinates' magnitude, times `k^j` (about `2e-12`
    /// of the magnitude; de Casteljau's differences of a degree-5 segment, and the quotient
    /// of a rational one, stay well inside it).
    pub(crate) fn rounding(&self, i: usize, j: i32) -> f64 {
        1e4 * f64::EPSILON * self.magnitude[i] * self.k.powi(j)
    }

    /// Segment `i`'s projected value and derivatives at its own `s`.
    pub(crate) fn at(&self, i: usize, s: f64) -> [DVec3; 3] {
        at(&self.segments[i], s, self.k)
    }

    pub(crate) fn global(&self, i: usize, s: f64) -> f64 {
        (i as f64 + s) / self.k
    }

    /// The segment and its own s for a global t in [0, 1].
    pub(crate) fn local(&self, t: f64) -> (usize, f64) {
        let f = t.clamp(0.0, 1.0) * self.k;
        let i = (f.floor() as usize).min(self.segments.len() - 1);
        (i, f - i as f64)
    }
}

/// A sampled value and the bound below which it is rounding, not a sign: `|value| <= noise`
/// counts as zero.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Signed {
    pub(crate) value: f64,
    pub(crate) noise: f64,
}

impl Signed {
    /// `-1`, `0` or `1`: the sign, with anything within the noise bound as zero.
    fn sign(self) -> i8 {
        if self.value.is_nan() || self.value.abs() <= self.noise {
            0 // NaN too: no sign
        } else if self.value < 0.0 {
            -1
        } else {
            1
        }
    }
}

/// Where `f(i, s)` (segment `i` of `segments`, its own `s` in [0, 1]) changes sign along the
/// whole curve, as sorted global parameters `(i + s) / segments`.
///
/// A sign change is a change between two *nonzero* signs (values within their noise bound
/// are zero): the samples are a grid of [`GRID`] steps per segment, each segment's both ends
/// included (a weld has two samples, one per side), and
///
/// * two neighbours of opposite signs inside one segment bracket a root, refined by
///   bisection (on the value's own sign);
/// * a weld whose two sides have opposite signs is a change at the weld (a corner);
/// * a run of zeros between opposite signs is one change: inside one segment bisected
///   between the two signed samples, across welds at the middle of the run (a zero at a weld
///   with opposite signs on its two sides is there);
/// * zeros with the same sign on both sides, or at the curve's ends, are no change: a
///   derivative that is zero all along a straight or axis-aligned segment has no root, and
///   a touch of zero is not a crossing.
///
/// Two changes closer than a grid step with the same sign outside the pair are not seen.
pub(crate) fn sign_changes(segments: usize, f: impl Fn(usize, f64) -> Signed) -> Vec<f64> {
    let k = segments as f64;
    let g = f64::from(GRID);
    let global = |i: usize, s: f64| (i as f64 + s) / k;
    let mut out: Vec<f64> = Vec::new();
    // The last signed sample: segment, grid index, sign; and where the zeros after it began.
    let mut last: Option<(usize, u32, i8)> = None;
    let mut zeros_from: Option<f64> = None;
    let mut zeros_to = 0.0;
    for i in 0..segments {
        for j in 0..=GRID {
            let s = f64::from(j) / g;
            let v = f(i, s);
            let sign = v.sign();
            if sign == 0 {
                zeros_from.get_or_insert(global(i, s));
                zeros_to = global(i, s);
                continue;
            }
            if let Some((li, lj, ls)) = last {
                if ls != sign {
                    let t = if li == i {
                        // Inside one segment (zeros between or not): bisect on the value's
                        // own sign between the two signed samples.
                        let (mut lo, mut hi) = (f64::from(lj) / g, s);
                        let neg_lo = ls < 0;
                        for _ in 0..60 {
                            let m = (lo + hi) / 2.0;
                            let fm = f(i, m).value;
                            if fm == 0.0 {
                                (lo, hi) = (m, m);
                                break;
                            }
                            if (fm < 0.0) == neg_lo {
                                lo = m;
                            } else {
                                hi = m;
                            }
                        }
                        global(i, (lo + hi) / 2.0)
                    } else if let Some(z0) = zeros_from {
                        (z0 + zeros_to) / 2.0
                    } else {
                        global(i, 0.0) // the two sides of a weld
                    };
                    if out.last().map_or(true, |&l| t > l) {
                        out.push(t);
                    }
                }
            }
            last = Some((i, j, sign));
            zeros_from = None;
        }
    }
    out
}

/// Local minima of `f` on (0, 1) (grid, then golden-section search), as (s, f(s)).
pub(crate) fn minima(f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let v: Vec<f64> = (0..=GRID)
        .map(|i| f(f64::from(i) / f64::from(GRID)))
        .collect();
    let mut out = Vec::new();
    for i in 0..=GRID as usize {
        let left = if i == 0 { f64::INFINITY } else { v[i - 1] };
        let right = if i == GRID as usize {
            f64::INFINITY
        } else {
            v[i + 1]
        };
        if v[i] <= left && v[i] < right {
            let g = f64::from(GRID);
            let (mut a, mut b) = ((i as f64 - 1.0).max(0.0) / g, (i as f64 + 1.0).min(g) / g);
            let r = (5f64.sqrt() - 1.0) / 2.0;
            for _ in 0..200 {
                let (c, d) = (b - r * (b - a), a + r * (b - a));
                if f(c) < f(d) {
                    b = d;
                } else {
                    a = c;
                }
                if b - a < 1e-15 {
                    break;
                }
            }
            let s = (a + b) / 2.0;
            out.push((s, f(s)));
        }
    }
    out
}
