//! Mirror of `glsl/stroke.glsl`'s capsule expansion: the quad `glsl/stroke.vert` puts around
//! each segment. Same names and the same f32 operations in the same order (Rust fuses no
//! multiply-add), so on lavapipe the GPU's corners are these bits; `tests/gpu/stroke.rs`
//! compares the two through `glsl/probe/capsule.comp`.

use glam::Vec2;

/// Whether corner `q` of a segment's quad lies at its end `b` (1 and 2) or its start `a`.
pub fn capsule_corner_at_end(q: u32) -> bool {
    q == 1 || q == 2
}

/// Corner `q` (0..3) of the quad around the capsule of the segment `a..b` (pixels): 0 = start,
/// right side; 1 = end, right; 2 = end, left; 3 = start, left. The quad reaches
/// `half_width` plus a margin (0.5 px analytic, 1 px per MSAA sample) past the segment on
/// every side; a segment shorter than 1e-6 px gets an axis-aligned quad (a disc).
pub fn capsule_corner(a: Vec2, b: Vec2, half_width: f32, analytic: bool, q: u32) -> Vec2 {
    let chord = b - a;
    // sqrt(x * x + y * y), as the GLSL writes it out.
    let len = (chord.x * chord.x + chord.y * chord.y).sqrt();
    let t = if len > 1e-6 {
        chord / len
    } else {
        Vec2::new(1.0, 0.0)
    };
    let n = Vec2::new(-t.y, t.x);
    let r = half_width + if analytic { 0.5 } else { 1.0 };
    let at_end = capsule_corner_at_end(q);
    let side = if q == 0 || q == 1 { -1.0 } else { 1.0 };
    let base = if at_end { b } else { a };
    base + t * (if at_end { r } else { -r }) + n * (side * r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_of_a_horizontal_segment() {
        let (a, b) = (Vec2::new(10.0, 20.0), Vec2::new(30.0, 20.0));
        // R = 2 + 0.5; N = (0, 1) points to corners 2 and 3.
        let c = |q| capsule_corner(a, b, 2.0, true, q);
        assert_eq!(c(0), Vec2::new(7.5, 17.5));
        assert_eq!(c(1), Vec2::new(32.5, 17.5));
        assert_eq!(c(2), Vec2::new(32.5, 22.5));
        assert_eq!(c(3), Vec2::new(7.5, 22.5));
        // MSAA: a 1 px margin.
        assert_eq!(capsule_corner(a, b, 2.0, false, 0), Vec2::new(7.0, 17.0));
    }

    #[test]
    fn short_segments_get_a_square_around_the_disc() {
        let a = Vec2::new(0.25, 0.5);
        for b in [a, a + Vec2::new(5e-7, -5e-7)] {
            let c: Vec<Vec2> = (0..4).map(|q| capsule_corner(a, b, 1.5, true, q)).collect();
            assert!(c.iter().all(|p| p.is_finite()), "{c:?}");
            assert_eq!(c[0], a + Vec2::new(-2.0, -2.0));
            assert_eq!(c[3], a + Vec2::new(-2.0, 2.0));
        }
    }

    /// What the margin is for: the quad holds the whole capsule grown by the margin (every
    /// point within R = half_width + margin of the segment), coincident ends included, and
    /// ends there: a point just past R beyond either cap is outside.
    #[test]
    fn quad_holds_the_grown_capsule() {
        use crate::geometry::cpu::testing::Rng;
        use glam::DVec2;
        let mut rng = Rng::new(3);
        let inside = |c: &[DVec2], p: DVec2| {
            (0..4).all(|k| (c[(k + 1) % 4] - c[k]).perp_dot(p - c[k]) >= -1e-9)
        };
        for s in 0..500 {
            let a = Vec2::new(rng.range(0.0, 100.0) as f32, rng.range(0.0, 100.0) as f32);
            let b = if s % 10 == 0 {
                a
            } else {
                Vec2::new(rng.range(0.0, 100.0) as f32, rng.range(0.0, 100.0) as f32)
            };
            let half_width = rng.range(0.0, 10.0) as f32;
            for (analytic, margin) in [(true, 0.5), (false, 1.0)] {
                let c: Vec<DVec2> = (0..4)
                    .map(|q| capsule_corner(a, b, half_width, analytic, q).as_dvec2())
                    .collect();
                let (a, b) = (a.as_dvec2(), b.as_dvec2());
                let r = f64::from(half_width) + margin;
                for _ in 0..20 {
                    let on = a.lerp(b, rng.range(0.0, 1.0));
                    let dir = DVec2::from_angle(rng.range(0.0, std::f64::consts::TAU));
                    let p = on + dir * (r * rng.range(0.0, 0.999));
                    assert!(inside(&c, p), "{p} outside {c:?}");
                }
                let t = (b - a).try_normalize().unwrap_or(DVec2::X);
                assert!(!inside(&c, a - t * (r * 1.01)), "past the start: {c:?}");
                assert!(!inside(&c, b + t * (r * 1.01)), "past the end: {c:?}");
            }
        }
    }
}
