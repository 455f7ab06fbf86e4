//! Mirror of `glsl/curves/bezier.glsl`: Bezier curves of degree 2, 3 and 4 by layered `mix`
//! (de Casteljau), SuperBible ch. 4, "Curves" (figs. 4.14, 4.15).
//!
//! Derivatives use the hodograph: a degree-n Bezier curve on points `P_j` has derivative
//! `n * B_{n-1}(P_{j+1} - P_j)`, and second derivative `n (n-1) * B_{n-2}(second differences)`.

use super::line::linear_bezier;
use super::{int_times, Vector};

/// `P(t) = (1-t)^2 A + 2t(1-t) B + t^2 C`.
pub fn quadratic_bezier<V: Vector>(a: V, b: V, c: V, t: V::S) -> V {
    let d = a.mix(b, t);
    let e = b.mix(c, t);
    d.mix(e, t)
}

/// `P'(t) = 2 [(1-t)(B - A) + t(C - B)]`.
pub fn quadratic_bezier_d1<V: Vector>(a: V, b: V, c: V, t: V::S) -> V {
    int_times(2, linear_bezier(b - a, c - b, t))
}

/// `P''(t) = 2 (C - 2B + A)`.
pub fn quadratic_bezier_d2<V: Vector>(a: V, b: V, c: V, _t: V::S) -> V {
    int_times(2, (c - b) - (b - a))
}

/// `P(t) = (1-t)^3 A + 3t(1-t)^2 B + 3t^2(1-t) C + t^3 D`, built on [`quadratic_bezier`].
pub fn cubic_bezier<V: Vector>(a: V, b: V, c: V, d: V, t: V::S) -> V {
    let e = a.mix(b, t);
    let f = b.mix(c, t);
    let g = c.mix(d, t);
    quadratic_bezier(e, f, g, t)
}

/// `P'(t) = 3 Q(t)`, `Q` the quadratic on `(B - A, C - B, D - C)`.
pub fn cubic_bezier_d1<V: Vector>(a: V, b: V, c: V, d: V, t: V::S) -> V {
    int_times(3, quadratic_bezier(b - a, c - b, d - c, t))
}

/// `P''(t) = 6 L(t)`, `L` the line on `(C - 2B + A, D - 2C + B)`.
pub fn cubic_bezier_d2<V: Vector>(a: V, b: V, c: V, d: V, t: V::S) -> V {
    int_times(6, linear_bezier((c - b) - (b - a), (d - c) - (c - b), t))
}

/// The book's "quintic": five control points, so degree 4 (quartic), erratum 2.
/// `P(t) = sum_j C(4, j) t^j (1-t)^(4-j) P_j`, built on [`cubic_bezier`].
pub fn quintic_bezier<V: Vector>(a: V, b: V, c: V, d: V, e: V, t: V::S) -> V {
    let f = a.mix(b, t);
    let g = b.mix(c, t);
    let h = c.mix(d, t);
    let i = d.mix(e, t);
    cubic_bezier(f, g, h, i, t)
}

/// `P'(t) = 4 K(t)`, `K` the cubic on the first differences.
pub fn quintic_bezier_d1<V: Vector>(a: V, b: V, c: V, d: V, e: V, t: V::S) -> V {
    int_times(4, cubic_bezier(b - a, c - b, d - c, e - d, t))
}

/// `P''(t) = 12 Q(t)`, `Q` the quadratic on the second differences.
pub fn quintic_bezier_d2<V: Vector>(a: V, b: V, c: V, d: V, e: V, t: V::S) -> V {
    int_times(
        12,
        quadratic_bezier((c - b) - (b - a), (d - c) - (c - b), (e - d) - (d - c), t),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{assert_close, Rng};
    use glam::{DVec4, Vec4};

    fn binomial(n: u32, k: u32) -> f64 {
        (0..k).fold(1.0, |acc, i| acc * f64::from(n - i) / f64::from(i + 1))
    }

    /// Bernstein form `sum_j C(n, j) t^j (1-t)^(n-j) P_j`, independent of de Casteljau.
    fn bernstein(p: &[DVec4], t: f64) -> DVec4 {
        let n = p.len() as u32 - 1;
        p.iter().enumerate().fold(DVec4::ZERO, |acc, (j, &pj)| {
            let j = j as u32;
            acc + pj * (binomial(n, j) * t.powi(j as i32) * (1.0 - t).powi((n - j) as i32))
        })
    }

    type Curve = fn(&[DVec4], f64) -> DVec4;
    const CURVES: [(usize, Curve, Curve, Curve); 3] = [
        (
            3,
            |p, t| quadratic_bezier(p[0], p[1], p[2], t),
            |p, t| quadratic_bezier_d1(p[0], p[1], p[2], t),
            |p, t| quadratic_bezier_d2(p[0], p[1], p[2], t),
        ),
        (
            4,
            |p, t| cubic_bezier(p[0], p[1], p[2], p[3], t),
            |p, t| cubic_bezier_d1(p[0], p[1], p[2], p[3], t),
            |p, t| cubic_bezier_d2(p[0], p[1], p[2], p[3], t),
        ),
        (
            5,
            |p, t| quintic_bezier(p[0], p[1], p[2], p[3], p[4], t),
            |p, t| quintic_bezier_d1(p[0], p[1], p[2], p[3], p[4], t),
            |p, t| quintic_bezier_d2(p[0], p[1], p[2], p[3], p[4], t),
        ),
    ];

    #[test]
    fn endpoints_are_exact() {
        let mut rng = Rng::new(1);
        for (n, f, _, _) in CURVES {
            for _ in 0..50 {
                let p = rng.points(n);
                assert_eq!(f(&p, 0.0), p[0]);
                assert_eq!(f(&p, 1.0), p[n - 1]);
            }
        }
    }

    #[test]
    fn known_midpoints() {
        let a = Vec4::new(0.0, 0.0, 0.0, 1.0);
        let b = Vec4::new(1.0, 2.0, 0.0, 1.0);
        let c = Vec4::new(2.0, 0.0, 0.0, 1.0);
        let d = Vec4::new(3.0, 2.0, 0.0, 1.0);
        // (A + 2B + C) / 4
        assert_eq!(
            quadratic_bezier(a, b, c, 0.5),
            Vec4::new(1.0, 1.0, 0.0, 1.0)
        );
        // (A + 3B + 3C + D) / 8
        assert_eq!(cubic_bezier(a, b, c, d, 0.5), Vec4::new(1.5, 1.0, 0.0, 1.0));
        // (A + 4B + 6C + 4D + E) / 16 with E = (4, 0)
        let e = Vec4::new(4.0, 0.0, 0.0, 1.0);
        assert_eq!(
            quintic_bezier(a, b, c, d, e, 0.5),
            Vec4::new(2.0, 1.0, 0.0, 1.0)
        );
    }

    #[test]
    fn de_casteljau_equals_bernstein() {
        let mut rng = Rng::new(2);
        for (n, f, _, _) in CURVES {
            for _ in 0..200 {
                let p = rng.points(n);
                let t = rng.range(0.0, 1.0);
                assert_close(
                    f(&p, t),
                    bernstein(&p, t),
                    1e-12,
                    "de Casteljau vs Bernstein",
                );
            }
        }
    }

    /// The worst difference between `d1`, `d2` and central finite differences of `f` and
    /// `d1`, over 200 random curves of `n` points.
    fn worst_derivative_error(n: usize, f: Curve, d1: Curve, d2: Curve) -> f64 {
        let mut rng = Rng::new(3);
        let h = 1e-5;
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let p = rng.points(n);
            let t = rng.range(h, 1.0 - h);
            let fd1 = (f(&p, t + h) - f(&p, t - h)) / (2.0 * h);
            let fd2 = (d1(&p, t + h) - d1(&p, t - h)) / (2.0 * h);
            worst = worst
                .max((d1(&p, t) - fd1).abs().max_element())
                .max((d2(&p, t) - fd2).abs().max_element());
        }
        worst
    }

    #[test]
    fn derivatives_equal_finite_differences() {
        for (n, f, d1, d2) in CURVES {
            let e = worst_derivative_error(n, f, d1, d2);
            assert!(e < 1e-6, "{n} points: {e}");
        }
    }

    /// A wrong derivative (a velocity without the hodograph's factor 3, `book.rs`) fails the
    /// same finite-difference harness: the check can fail.
    #[test]
    fn finite_difference_check_catches_a_wrong_derivative() {
        let (_, f, _, d2) = CURVES[1];
        let wrong: Curve =
            |p, t| crate::testing::book::cubic_bezier_d1_without_factor(p[0], p[1], p[2], p[3], t);
        assert!(worst_derivative_error(4, f, wrong, d2) > 1.0);
    }
}
