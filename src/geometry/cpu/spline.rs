//! Mirror of `glsl/curves/spline.glsl`: composite cubic Bezier splines (SuperBible ch. 4,
//! "Splines", fig. 4.16). The book's "cubic B-spline" is a piecewise cubic Bezier curve
//! (erratum 3). A global `t` in [0, 1] spans all `k` segments, so `dP/dt = k dP/ds` and
//! `d2P/dt2 = k^2 d2P/ds2`.

use super::bezier::{cubic_bezier, cubic_bezier_d1, cubic_bezier_d2};
use super::{Scalar, Vector};

/// Segment `i` and its own parameter `s` for global `t` on `k` segments:
/// `f = t k`, `i = min(floor(f), k - 1)`, `s = f - i`, with `t` clamped to [0, 1].
///
/// Erratum 1: the book takes `s = fract(t)`, which evaluates each segment at the global `t`.
/// The `min` keeps `t = 1` on the last segment (`s = 1`) instead of a segment `k` that does not
/// exist.
pub fn spline_segment<S: Scalar>(t: S, k: u32) -> (u32, S) {
    let f = t.clamp01() * S::from_u32(k);
    let i = f.floor_index().min(k - 1);
    (i, f - S::from_u32(i))
}

/// The book's ten-point spline: segments (A B C D), (D E F G), (G H I J); welds D and G.
pub fn cubic_bspline_10<V: Vector>(cp: &[V; 10], t: V::S) -> V {
    bezier_spline(cp, t)
}

/// `dP/dt = 3 dP/ds`.
pub fn cubic_bspline_10_d1<V: Vector>(cp: &[V; 10], t: V::S) -> V {
    bezier_spline_d1(cp, t)
}

/// `d2P/dt2 = 9 d2P/ds2`.
pub fn cubic_bspline_10_d2<V: Vector>(cp: &[V; 10], t: V::S) -> V {
    bezier_spline_d2(cp, t)
}

/// Number of segments of a spline on `points` control points (`3k + 1`).
fn segments(points: usize) -> u32 {
    debug_assert!(
        points >= 4 && (points - 1) % 3 == 0,
        "bezier spline needs 3k + 1 points"
    );
    ((points - 1) / 3) as u32
}

/// `k` segments on the `3k + 1` points `cp`.
pub fn bezier_spline<V: Vector>(cp: &[V], t: V::S) -> V {
    let k = segments(cp.len());
    let (i, s) = spline_segment(t, k);
    let j = 3 * i as usize;
    cubic_bezier(cp[j], cp[j + 1], cp[j + 2], cp[j + 3], s)
}

/// `dP/dt = k dP/ds`.
pub fn bezier_spline_d1<V: Vector>(cp: &[V], t: V::S) -> V {
    let k = segments(cp.len());
    let (i, s) = spline_segment(t, k);
    let j = 3 * i as usize;
    cubic_bezier_d1(cp[j], cp[j + 1], cp[j + 2], cp[j + 3], s) * V::S::from_u32(k)
}

/// `d2P/dt2 = k^2 d2P/ds2`.
pub fn bezier_spline_d2<V: Vector>(cp: &[V], t: V::S) -> V {
    let k = segments(cp.len());
    let (i, s) = spline_segment(t, k);
    let j = 3 * i as usize;
    let kk = V::S::from_u32(k) * V::S::from_u32(k);
    cubic_bezier_d2(cp[j], cp[j + 1], cp[j + 2], cp[j + 3], s) * kk
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{assert_close, Rng};
    use glam::DVec4;

    #[test]
    fn segment_mapping() {
        assert_eq!(spline_segment(0.0f32, 3), (0, 0.0));
        assert_eq!(spline_segment(0.5f32, 3), (1, 0.5));
        assert_eq!(spline_segment(1.0f32, 3), (2, 1.0));
        assert_eq!(spline_segment(2.0f32, 3), (2, 1.0));
        assert_eq!(spline_segment(-1.0f32, 3), (0, 0.0));
        assert_eq!(spline_segment(0.75f64, 2), (1, 0.5));
    }

    /// Passes through every weld, including the end point at t = 1 (erratum 1's `min`).
    #[test]
    fn interpolates_welds() {
        let mut rng = Rng::new(10);
        let cp: [DVec4; 10] = rng.points(10).try_into().unwrap();
        for (j, t) in [(0usize, 0.0), (3, 1.0 / 3.0), (6, 2.0 / 3.0), (9, 1.0)] {
            assert_close(cubic_bspline_10(&cp, t), cp[j], 1e-12, "weld");
        }
    }

    /// With the book's `fract(t)` the curve jumps at a weld; with `f - i` it is continuous.
    #[test]
    fn continuous_at_welds_unlike_the_book() {
        let mut rng = Rng::new(11);
        let cp = rng.points(10);
        let e = 1e-9;
        for w in [1.0 / 3.0, 2.0 / 3.0] {
            let jump = (bezier_spline(&cp, w + e) - bezier_spline(&cp, w - e)).length();
            assert!(jump < 1e-6, "C0 at weld t = {w}: jump {jump}");
            // The book's version (erratum 1): segment by floor(3t), parameter fract(t).
            let book = |t: f64| crate::testing::book::bezier_spline_fract(&cp, t);
            assert!(
                (book(w + e) - book(w - e)).length() > 1e-3,
                "book's bug shows a jump"
            );
        }
    }

    /// Derivatives with respect to the global t equal finite differences of the position.
    #[test]
    fn derivatives_equal_finite_differences() {
        let mut rng = Rng::new(12);
        let h = 1e-6;
        for k in 1..=5usize {
            let cp = rng.points(3 * k + 1);
            for _ in 0..100 {
                let t = rng.range(h, 1.0 - h);
                // Keep the stencil inside one segment.
                let (i0, _) = spline_segment(t - h, k as u32);
                let (i1, _) = spline_segment(t + h, k as u32);
                if i0 != i1 {
                    continue;
                }
                let fd1 = (bezier_spline(&cp, t + h) - bezier_spline(&cp, t - h)) / (2.0 * h);
                let fd2 = (bezier_spline_d1(&cp, t + h) - bezier_spline_d1(&cp, t - h)) / (2.0 * h);
                assert_close(bezier_spline_d1(&cp, t), fd1, 1e-5, "d1");
                assert_close(bezier_spline_d2(&cp, t), fd2, 1e-5, "d2");
            }
        }
    }
}
