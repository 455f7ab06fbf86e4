//! Mirror of `glsl/curves/bspline.glsl`: the uniform cubic B-spline (beyond the book).
//!
//! `n >= 4` control points make `k = n - 3` segments over the global `t`. Segment `i` blends
//! `P_i .. P_(i+3)` with the uniform cubic basis
//! `(1/6) [(1-s)^3, 3s^3 - 6s^2 + 4, -3s^3 + 3s^2 + 3s + 1, s^3]`, evaluated through its Bezier
//! form (Boehm's conversion; Farin, "Curves and Surfaces for CAGD", 5th ed., 7.3):
//! `B0 = (P_i + 4 P_(i+1) + P_(i+2)) / 6`, `B1 = (2 P_(i+1) + P_(i+2)) / 3`,
//! `B2 = (P_(i+1) + 2 P_(i+2)) / 3`, `B3 = (P_(i+1) + 4 P_(i+2) + P_(i+3)) / 6`.
//! The curve is C2 and does not pass through its control points (tripling an end point pins
//! it there).

use super::bezier::{cubic_bezier, cubic_bezier_d1, cubic_bezier_d2};
use super::spline::spline_segment;
use super::{int_times, Scalar, Vector};

/// The Bezier points of the segment on `p[0..4]`.
pub fn bspline_bezier<V: Vector>(p: &[V]) -> [V; 4] {
    let (three, six) = (V::S::from_u32(3), V::S::from_u32(6));
    [
        (p[0] + int_times(4, p[1]) + p[2]).div(six),
        (int_times(2, p[1]) + p[2]).div(three),
        (p[1] + int_times(2, p[2])).div(three),
        (p[1] + int_times(4, p[2]) + p[3]).div(six),
    ]
}

fn segments<V>(p: &[V]) -> u32 {
    debug_assert!(p.len() >= 4, "a B-spline needs at least 4 points");
    (p.len() - 3) as u32
}

/// `k = n - 3` segments on the `n` points `p`.
pub fn bspline<V: Vector>(p: &[V], t: V::S) -> V {
    let (i, s) = spline_segment(t, segments(p));
    let [b0, b1, b2, b3] = bspline_bezier(&p[i as usize..]);
    cubic_bezier(b0, b1, b2, b3, s)
}

/// `dP/dt = k dP/ds`.
pub fn bspline_d1<V: Vector>(p: &[V], t: V::S) -> V {
    let k = segments(p);
    let (i, s) = spline_segment(t, k);
    let [b0, b1, b2, b3] = bspline_bezier(&p[i as usize..]);
    int_times(k, cubic_bezier_d1(b0, b1, b2, b3, s))
}

/// `d2P/dt2 = k^2 d2P/ds2`.
pub fn bspline_d2<V: Vector>(p: &[V], t: V::S) -> V {
    let k = segments(p);
    let (i, s) = spline_segment(t, k);
    let [b0, b1, b2, b3] = bspline_bezier(&p[i as usize..]);
    let kk = V::S::from_u32(k) * V::S::from_u32(k);
    cubic_bezier_d2(b0, b1, b2, b3, s) * kk
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{assert_close, Rng};
    use glam::DVec4;

    /// The independent reference: the uniform cubic basis functions themselves.
    fn basis_form(p: &[DVec4], t: f64) -> DVec4 {
        let k = (p.len() - 3) as f64;
        let f = t.clamp(0.0, 1.0) * k;
        let i = (f.floor() as usize).min(p.len() - 4);
        let s = f - i as f64;
        let b = [
            (1.0 - s).powi(3),
            3.0 * s.powi(3) - 6.0 * s * s + 4.0,
            -3.0 * s.powi(3) + 3.0 * s * s + 3.0 * s + 1.0,
            s.powi(3),
        ];
        (0..4)
            .map(|j| p[i + j] * (b[j] / 6.0))
            .fold(DVec4::ZERO, |a, b| a + b)
    }

    #[test]
    fn bezier_form_equals_the_basis_functions() {
        let mut rng = Rng::new(40);
        for n in 4..=9 {
            let p = rng.points(n);
            for _ in 0..100 {
                let t = rng.range(0.0, 1.0);
                assert_close(bspline(&p, t), basis_form(&p, t), 1e-12, "B-spline");
            }
            assert_close(bspline(&p, 1.0), basis_form(&p, 1.0), 1e-12, "end");
        }
    }

    /// Position, first and second derivative agree on both sides of every weld: C2.
    #[test]
    fn c2_at_every_weld() {
        let mut rng = Rng::new(41);
        let p = rng.points(8);
        let k = 5.0;
        for j in 1..5 {
            let w = j as f64 / k;
            let e = 1e-10;
            for (f, tol, what) in [
                (bspline::<DVec4> as fn(&[DVec4], f64) -> DVec4, 1e-7, "C0"),
                (bspline_d1, 1e-6, "C1"),
                (bspline_d2, 1e-4, "C2"),
            ] {
                let jump = (f(&p, w + e) - f(&p, w - e)).length();
                assert!(jump < tol, "{what} at weld {j}: jump {jump}");
            }
        }
    }

    /// A tripled end point pins the curve to it; otherwise the curve misses its end points.
    #[test]
    fn tripled_end_points_pin_the_curve() {
        let mut rng = Rng::new(42);
        let inner = rng.points(3);
        let (a, b) = (rng.point(), rng.point());
        let pinned = [vec![a; 3], inner.clone(), vec![b; 3]].concat();
        assert_close(bspline(&pinned, 0.0), a, 1e-12, "start");
        assert_close(bspline(&pinned, 1.0), b, 1e-12, "end");
        let free = [vec![a], inner, vec![b]].concat();
        assert!((bspline(&free, 0.0) - a).length() > 1e-3);
    }

    #[test]
    fn derivatives_equal_finite_differences() {
        let mut rng = Rng::new(43);
        let h = 1e-6;
        let p = rng.points(7);
        for _ in 0..200 {
            let t = rng.range(h, 1.0 - h);
            if spline_segment(t - h, 4).0 != spline_segment(t + h, 4).0 {
                continue;
            }
            let fd1 = (bspline(&p, t + h) - bspline(&p, t - h)) / (2.0 * h);
            let fd2 = (bspline_d1(&p, t + h) - bspline_d1(&p, t - h)) / (2.0 * h);
            assert_close(bspline_d1(&p, t), fd1, 1e-5, "d1");
            assert_close(bspline_d2(&p, t), fd2, 1e-4, "d2");
        }
    }
}
