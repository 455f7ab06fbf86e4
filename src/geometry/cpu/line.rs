//! Mirror of `glsl/curves/line.glsl`: linear interpolation, the degree-1 Bezier curve
//! (SuperBible ch. 4, "Interpolation", fig. 4.13).

use super::Vector;

/// `P(t) = mix(A, B, t) = A(1 - t) + Bt`.
pub fn linear_bezier<V: Vector>(a: V, b: V, t: V::S) -> V {
    a.mix(b, t)
}

/// `P'(t) = B - A`.
pub fn linear_bezier_d1<V: Vector>(a: V, b: V, _t: V::S) -> V {
    b - a
}

/// `P''(t) = 0`.
pub fn linear_bezier_d2<V: Vector>(_a: V, _b: V, _t: V::S) -> V {
    V::zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn endpoints_and_midpoint() {
        let a = Vec4::new(1.0, 2.0, 3.0, 1.0);
        let b = Vec4::new(5.0, -2.0, 7.0, 1.0);
        assert_eq!(linear_bezier(a, b, 0.0), a);
        assert_eq!(linear_bezier(a, b, 1.0), b);
        assert_eq!(linear_bezier(a, b, 0.5), Vec4::new(3.0, 0.0, 5.0, 1.0));
        assert_eq!(linear_bezier_d1(a, b, 0.3), b - a);
    }

    /// The bit-exact GPU comparison rests on glam's `lerp` using GLSL's operation order
    /// `x * (1 - a) + y * a`; `x + (y - x) * a` rounds differently. Catches a glam change.
    #[test]
    fn glam_lerp_is_glsl_mix() {
        let x = Vec4::new(0.1, -3.7, 1e6, 0.3);
        let y = Vec4::new(7.3, 0.2, -2.5e-3, 0.9);
        for i in 0..=1000 {
            let a = i as f32 / 1000.0;
            assert_eq!(x.lerp(y, a), x * (1.0 - a) + y * a, "a = {a}");
        }
    }
}
