//! The f64 Bezier core every CPU analysis shares: a segment's value and first two
//! derivatives by de Casteljau ([`bezier_d`]; Farin, "Curves and Surfaces for CAGD", 5th ed.,
//! 4.1 and 4.3: the derivative of a degree-n curve is n times the difference of the last
//! level's two points), the projection `q = (x, y, z) / w` with the quotient rule
//! ([`project`]), a curve's segments in its Bezier form with the global-t scale
//! ([`Segments`]), and the root and minimum searches on (0, 1) ([`sign_changes`],
//! [`minima`]). `analysis`, `check` and the rest import it; it imports only the mirror.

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
}

impl Segments {
    pub(crate) fn new(curve: &Curve) -> Segments {
        let segments: Vec<Vec<DVec4>> = CurveF64::new(curve)
            .bezier_segments()
            .into_iter()
            .map(|(_, p)| p)
            .collect();
        let k = segments.len() as f64;
        Segments { segments, k }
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

/// Parameters in (0, 1) where `f` changes sign, refined by bisection.
pub(crate) fn sign_changes(f: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut prev = f(0.0);
    for i in 1..=GRID {
        let b = f64::from(i) / f64::from(GRID);
        let fb = f(b);
        if fb == 0.0 && i < GRID {
            out.push(b);
        } else if prev != 0.0 && fb != 0.0 && (prev < 0.0) != (fb < 0.0) {
            let (mut lo, mut hi) = (f64::from(i - 1) / f64::from(GRID), b);
            let neg_lo = prev < 0.0;
            for _ in 0..60 {
                let m = (lo + hi) / 2.0;
                if (f(m) < 0.0) == neg_lo {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            out.push((lo + hi) / 2.0);
        }
        prev = fb;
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
