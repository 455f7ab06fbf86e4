//! Mirror of `glsl/curvature.glsl`: the signed curvature of the projected curve at one
//! sample, in f32 with the shader's operations in its order (the f64 value that bounds its
//! error is [`crate::geometry::analysis::curvature`]).

use glam::{Vec2, Vec4};

/// `kappa = (x'y'' - y'x'') / |q'|^3` of `q = (x, y) / w`, positive turning counter-clockwise
/// (y up), from the homogeneous point `p` and its derivatives `d1`, `d2` (do Carmo,
/// "Differential Geometry of Curves and Surfaces", 1.5; the quotient rule for `q'`, `q''`).
/// NaN (the quiet NaN `0x7fc00000`) where `q' = 0`.
///
/// ```
/// use glam::Vec4;
/// // The parabola y = x^2 at its vertex: P = (t, t^2), P' = (1, 0), P'' = (0, 2): kappa = 2.
/// let k = vkcurves::cpu::curvature::projected_curvature(Vec4::W, Vec4::X, Vec4::Y * 2.0);
/// assert_eq!(k, 2.0);
/// ```
pub fn projected_curvature(p: Vec4, d1: Vec4, d2: Vec4) -> f32 {
    let q = Vec2::new(p.x / p.w, p.y / p.w);
    let q1 = Vec2::new((d1.x - q.x * d1.w) / p.w, (d1.y - q.y * d1.w) / p.w);
    // GLSL evaluates `2.0 * d1.w * q1` as (2 d1.w) q1, left to right.
    let two_w1 = 2.0 * d1.w;
    let q2 = Vec2::new(
        (d2.x - two_w1 * q1.x - d2.w * q.x) / p.w,
        (d2.y - two_w1 * q1.y - d2.w * q.y) / p.w,
    );
    let cross = q1.x * q2.y - q1.y * q2.x;
    let speed2 = q1.x * q1.x + q1.y * q1.y;
    let kappa = cross / speed2 / speed2.sqrt();
    if speed2 > 0.0 {
        kappa
    } else {
        f32::from_bits(0x7fc0_0000)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::Rng;

    /// A circle of radius r as the rational quadratic with weights (1, cos(a/2), 1) over an
    /// arc of angle a has curvature 1/r everywhere (turning counter-clockwise): against f64.
    #[test]
    fn rational_circle_arc_has_curvature_one_over_r() {
        for r in [0.5f64, 1.0, 7.0] {
            let a = std::f64::consts::FRAC_PI_2;
            let w = (a / 2.0).cos();
            // The middle point (r, r) with weight w, stored homogeneous: (r w, r w, 0, w).
            let curve = crate::Curve::new(
                crate::CurveKind::Quadratic,
                vec![
                    Vec4::new(r as f32, 0.0, 0.0, 1.0),
                    Vec4::new((r * w) as f32, (r * w) as f32, 0.0, w as f32),
                    Vec4::new(0.0, r as f32, 0.0, 1.0),
                ],
                vec![],
            )
            .unwrap();
            for i in 0..=16 {
                let t = i as f32 / 16.0;
                let e = crate::geometry::cpu::curve::evaluate(&curve, t);
                let k = projected_curvature(e.p, e.d1, e.d2) as f64;
                assert!((k * r - 1.0).abs() < 1e-5, "r {r} t {t}: kappa {k}");
            }
        }
    }

    /// Turning clockwise is negative; a straight stretch is 0; a standing point is NaN.
    #[test]
    fn signs_zero_and_nan() {
        let k = projected_curvature(Vec4::W, Vec4::X, -2.0 * Vec4::Y);
        assert_eq!(k, -2.0);
        assert_eq!(projected_curvature(Vec4::W, Vec4::X, 3.0 * Vec4::X), 0.0);
        let nan = projected_curvature(Vec4::W, Vec4::ZERO, Vec4::Y);
        assert_eq!(nan.to_bits(), 0x7fc0_0000);
    }

    /// The f32 mirror stays within 2e-5 of the f64 curvature of random curves of every kind,
    /// in units of the curvature's scale `|q''| / |q'|^2` (its size were q'' normal to q';
    /// the cross product cancels below it), where the curve moves (`|q'|` > 1e-2).
    #[test]
    fn close_to_f64_curvature() {
        let mut rng = Rng::new(18);
        let mut worst = 0f64;
        for kind in crate::CurveKind::ALL {
            for _ in 0..20 {
                let c = crate::geometry::cpu::testing::random_curve(&mut rng, kind, 3);
                let f64_curve = crate::geometry::cpu::curve::CurveF64::new(&c);
                for i in 0..=50 {
                    let t = i as f32 / 50.0;
                    let e = crate::geometry::cpu::curve::evaluate(&c, t);
                    let d = f64_curve.evaluate(f64::from(t));
                    let q = d.p.truncate() / d.p.w;
                    let q1 = (d.d1.truncate() - q * d.d1.w) / d.p.w;
                    let q2 = (d.d2.truncate() - 2.0 * d.d1.w * q1 - d.d2.w * q) / d.p.w;
                    let (q1, q2) = (q1.truncate(), q2.truncate());
                    if q1.length().is_nan() || q1.length() <= 1e-2 {
                        continue;
                    }
                    let k32 = f64::from(projected_curvature(e.p, e.d1, e.d2));
                    let k64 = crate::geometry::analysis::curvature(&c, f64::from(t));
                    let scale = q2.length() / q1.length_squared();
                    worst = worst.max((k32 - k64).abs() / scale);
                }
            }
        }
        eprintln!("curvature f32 vs f64: worst error {worst:e} of |q''|/|q'|^2");
        assert!(worst < 2e-5, "worst error {worst:e} of the scale");
    }
}
