//! Mirror of `glsl/curves/hermite.glsl`: the cubic Hermite spline of welds and velocities
//! (SuperBible ch. 4, end of "Splines").
//!
//! Segment `i` is the cubic Bezier curve `(P_i, P_i + V_i/3, P_{i+1} - V_{i+1}/3, P_{i+1})`.
//! A cubic Bezier curve leaves its start with `dP/ds = 3 (B - A)`, so handles at `V/3` make the
//! velocity at every weld exactly `V` (erratum 5: the book's `D +- V` gives `3V`). Both sides of
//! a weld share `V`, so the spline is C1; its second derivative jumps in general (erratum 4).

use super::bezier::{cubic_bezier, cubic_bezier_d1, cubic_bezier_d2};
use super::spline::spline_segment;
use super::{Scalar, Vector};

/// One segment on its own `s` in [0, 1].
pub fn hermite_segment<V: Vector>(p0: V, v0: V, p1: V, v1: V, s: V::S) -> V {
    let three = V::S::from_u32(3);
    cubic_bezier(p0, p0 + v0.div(three), p1 - v1.div(three), p1, s)
}

/// `dP/ds` of one segment: the Bezier derivative of its handles (`V` at either end).
pub fn hermite_segment_d1<V: Vector>(p0: V, v0: V, p1: V, v1: V, s: V::S) -> V {
    let three = V::S::from_u32(3);
    cubic_bezier_d1(p0, p0 + v0.div(three), p1 - v1.div(three), p1, s)
}

/// `d2P/ds2` of one segment.
pub fn hermite_segment_d2<V: Vector>(p0: V, v0: V, p1: V, v1: V, s: V::S) -> V {
    let three = V::S::from_u32(3);
    cubic_bezier_d2(p0, p0 + v0.div(three), p1 - v1.div(three), p1, s)
}

fn segments<V>(welds: &[V], velocities: &[V]) -> u32 {
    debug_assert!(welds.len() >= 2 && welds.len() == velocities.len());
    (welds.len() - 1) as u32
}

/// `k = welds.len() - 1` segments; the global `t` in [0, 1] spans them all.
pub fn hermite_spline<V: Vector>(welds: &[V], velocities: &[V], t: V::S) -> V {
    let (i, s) = spline_segment(t, segments(welds, velocities));
    let i = i as usize;
    hermite_segment(welds[i], velocities[i], welds[i + 1], velocities[i + 1], s)
}

/// `dP/dt = k dP/ds`.
pub fn hermite_spline_d1<V: Vector>(welds: &[V], velocities: &[V], t: V::S) -> V {
    let k = segments(welds, velocities);
    let (i, s) = spline_segment(t, k);
    let i = i as usize;
    hermite_segment_d1(welds[i], velocities[i], welds[i + 1], velocities[i + 1], s)
        * V::S::from_u32(k)
}

/// `d2P/dt2 = k^2 d2P/ds2`.
pub fn hermite_spline_d2<V: Vector>(welds: &[V], velocities: &[V], t: V::S) -> V {
    let k = segments(welds, velocities);
    let (i, s) = spline_segment(t, k);
    let i = i as usize;
    let kk = V::S::from_u32(k) * V::S::from_u32(k);
    hermite_segment_d2(welds[i], velocities[i], welds[i + 1], velocities[i + 1], s) * kk
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{assert_close, Rng};
    use glam::DVec4;

    fn random(rng: &mut Rng, welds: usize) -> (Vec<DVec4>, Vec<DVec4>) {
        let p = rng.points(welds);
        let v = (0..welds)
            .map(|_| rng.point() * DVec4::new(1.0, 1.0, 1.0, 0.0))
            .collect();
        (p, v)
    }

    /// The velocity at each weld, on the segment's own s, is exactly the given V (erratum 5).
    #[test]
    fn velocity_at_welds_is_v() {
        let mut rng = Rng::new(20);
        for _ in 0..50 {
            let (p, v) = random(&mut rng, 2);
            assert_close(
                hermite_segment_d1(p[0], v[0], p[1], v[1], 0.0),
                v[0],
                1e-12,
                "V0",
            );
            assert_close(
                hermite_segment_d1(p[0], v[0], p[1], v[1], 1.0),
                v[1],
                1e-12,
                "V1",
            );
            assert_close(
                hermite_segment(p[0], v[0], p[1], v[1], 1.0),
                p[1],
                1e-12,
                "P1",
            );
        }
        // The book's handles at P + V (erratum 5) leave with 3V: the check above would fail.
        let (p, v) = random(&mut rng, 2);
        let h = 1e-6;
        let book =
            |s| crate::testing::book::hermite_segment_full_handles(p[0], v[0], p[1], v[1], s);
        let velocity = (book(h) - book(0.0)) / h;
        assert_close(velocity, v[0] * 3.0, 1e-4, "book's 3V");
        assert!((velocity - v[0]).length() > 1e-2);
    }

    /// C0 and C1 hold at every weld (global t); C2 does not: the second derivative jumps.
    #[test]
    fn c1_at_welds_but_not_c2() {
        let mut rng = Rng::new(21);
        for welds in 3..=6usize {
            let (p, v) = random(&mut rng, welds);
            let k = (welds - 1) as f64;
            for j in 1..welds - 1 {
                let w = j as f64 / k;
                let e = 1e-9;
                let left = |f: fn(&[DVec4], &[DVec4], f64) -> DVec4| f(&p, &v, w - e);
                let right = |f: fn(&[DVec4], &[DVec4], f64) -> DVec4| f(&p, &v, w + e);
                assert!((left(hermite_spline) - right(hermite_spline)).length() < 1e-6);
                let d1 = (left(hermite_spline_d1) - right(hermite_spline_d1)).length();
                assert!(d1 < 1e-5, "C1 at weld {j}: jump {d1}");
                let d2 = (left(hermite_spline_d2) - right(hermite_spline_d2)).length();
                assert!(d2 > 1e-2, "second derivative should jump at weld {j}: {d2}");
            }
        }
    }

    #[test]
    fn derivatives_equal_finite_differences() {
        let mut rng = Rng::new(22);
        let h = 1e-6;
        let (p, v) = random(&mut rng, 4);
        for _ in 0..200 {
            let t = rng.range(h, 1.0 - h);
            if spline_segment(t - h, 3).0 != spline_segment(t + h, 3).0 {
                continue;
            }
            let fd1 = (hermite_spline(&p, &v, t + h) - hermite_spline(&p, &v, t - h)) / (2.0 * h);
            let fd2 =
                (hermite_spline_d1(&p, &v, t + h) - hermite_spline_d1(&p, &v, t - h)) / (2.0 * h);
            assert_close(hermite_spline_d1(&p, &v, t), fd1, 1e-5, "d1");
            assert_close(hermite_spline_d2(&p, &v, t), fd2, 1e-4, "d2");
        }
    }
}
