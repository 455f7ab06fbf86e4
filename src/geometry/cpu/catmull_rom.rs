//! Mirror of `glsl/curves/catmull_rom.glsl`: the Catmull-Rom spline through its welds, with
//! knot exponent `alpha` (0 uniform, 0.5 centripetal, 1 chordal; Yuksel, Schaefer and Keyser,
//! "Parameterization and applications of Catmull-Rom curves", CAD 43(7), 2011).
//!
//! The shader is given prepared inputs ([`catmull_rom_inputs`]): the welds with a reflected
//! neighbour at each end, and per segment the knot intervals `|E_(j+1) - E_j|^alpha` of its
//! three chords. Segment `i` is the Hermite segment from `E_(i+1)` to `E_(i+2)` whose
//! velocities are the Barry-Goldman tangents scaled to the segment's own `s`:
//! `V1 = b ((E1 - E0)/a - (E2 - E0)/(a + b) + (E2 - E1)/b)` and
//! `V2 = b ((E2 - E1)/b - (E3 - E1)/(b + c) + (E3 - E2)/c)`.

use super::hermite::{hermite_segment, hermite_segment_d1, hermite_segment_d2};
use super::spline::spline_segment;
use super::{Scalar, Vector};
use glam::{DVec4, Vec4};

/// The segment's velocities at its start and end, on its own `s`; `knots` = (a, b, c, _).
pub fn catmull_rom_tangents<V: Vector>(e: [V; 4], knots: V) -> (V, V) {
    let [e0, e1, e2, e3] = e;
    let [a, b, c] = knots.xyz();
    let v1 = ((e1 - e0).div(a) - (e2 - e0).div(a + b) + (e2 - e1).div(b)) * b;
    let v2 = ((e2 - e1).div(b) - (e3 - e1).div(b + c) + (e3 - e2).div(c)) * b;
    (v1, v2)
}

/// Segment `i`: its end points and velocities. `ext` are the extended points, `knots` one
/// `(a, b, c, 0)` per segment.
pub fn catmull_rom_segment<V: Vector>(ext: &[V], knots: &[V], i: usize) -> [V; 4] {
    let e = [ext[i], ext[i + 1], ext[i + 2], ext[i + 3]];
    let (v1, v2) = catmull_rom_tangents(e, knots[i]);
    [e[1], v1, e[2], v2]
}

fn segments<V>(ext: &[V]) -> u32 {
    debug_assert!(
        ext.len() >= 4,
        "a Catmull-Rom spline needs 2 welds and their neighbours"
    );
    (ext.len() - 3) as u32
}

/// The spline at global `t`: the segment's Hermite form with its tangents from the knots
/// (`ext` holds the welds with a neighbour added at each end).
pub fn catmull_rom_spline<V: Vector>(ext: &[V], knots: &[V], t: V::S) -> V {
    let (i, s) = spline_segment(t, segments(ext));
    let [p1, v1, p2, v2] = catmull_rom_segment(ext, knots, i as usize);
    hermite_segment(p1, v1, p2, v2, s)
}

/// `dP/dt = k dP/ds`.
pub fn catmull_rom_spline_d1<V: Vector>(ext: &[V], knots: &[V], t: V::S) -> V {
    let k = segments(ext);
    let (i, s) = spline_segment(t, k);
    let [p1, v1, p2, v2] = catmull_rom_segment(ext, knots, i as usize);
    hermite_segment_d1(p1, v1, p2, v2, s) * V::S::from_u32(k)
}

/// `d2P/dt2 = k^2 d2P/ds2`.
pub fn catmull_rom_spline_d2<V: Vector>(ext: &[V], knots: &[V], t: V::S) -> V {
    let k = segments(ext);
    let (i, s) = spline_segment(t, k);
    let [p1, v1, p2, v2] = catmull_rom_segment(ext, knots, i as usize);
    let kk = V::S::from_u32(k) * V::S::from_u32(k);
    hermite_segment_d2(p1, v1, p2, v2, s) * kk
}

/// The knot interval of the chord from `p` to `q`: `|q - p|^alpha`, measured on the projected
/// points (xyz / w). A zero-length chord (a repeated weld) counts as 1, so no tangent divides
/// by zero; that segment is then a point with handles.
fn knot_interval(p: DVec4, q: DVec4, alpha: f64) -> f64 {
    let d = (q.truncate() / q.w - p.truncate() / p.w).length();
    if alpha == 0.0 || d.is_nan() || d <= 0.0 || !d.is_finite() {
        1.0
    } else {
        let v = d.powf(alpha);
        if v.is_finite() && v > 0.0 {
            v
        } else {
            1.0
        }
    }
}

/// The welds `p` with a reflected neighbour at each end: `2 P_0 - P_1, P_0 .. P_k,
/// 2 P_k - P_(k-1)`, and the knot interval (in f64) of each chord between them.
fn extended<V: Vector>(p: &[V], to_f64: impl Fn(V) -> DVec4, alpha: f64) -> (Vec<V>, Vec<f64>) {
    let n = p.len();
    debug_assert!(n >= 2);
    let two = V::S::from_u32(2);
    let mut ext = Vec::with_capacity(n + 2);
    ext.push(p[0] * two - p[1]);
    ext.extend_from_slice(p);
    ext.push(p[n - 1] * two - p[n - 2]);
    let d = ext
        .windows(2)
        .map(|w| knot_interval(to_f64(w[0]), to_f64(w[1]), alpha))
        .collect();
    (ext, d)
}

/// The shader's inputs for the welds `p` (at least 2): the extended points (in f32, as the
/// GPU reads them) and per segment the intervals `(a, b, c, 0)` of its three chords, computed
/// in f64 and rounded once.
pub fn catmull_rom_inputs(p: &[Vec4], alpha: f32) -> (Vec<Vec4>, Vec<Vec4>) {
    let (ext, d) = extended(p, Vec4::as_dvec4, f64::from(alpha));
    let knots = d
        .windows(3)
        .map(|w| Vec4::new(w[0] as f32, w[1] as f32, w[2] as f32, 0.0))
        .collect();
    (ext, knots)
}

/// [`catmull_rom_inputs`] in f64 throughout, for reference values.
pub fn catmull_rom_inputs_f64(p: &[DVec4], alpha: f64) -> (Vec<DVec4>, Vec<DVec4>) {
    let (ext, d) = extended(p, |v| v, alpha);
    let knots = d
        .windows(3)
        .map(|w| DVec4::new(w[0], w[1], w[2], 0.0))
        .collect();
    (ext, knots)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{assert_close, Rng};

    /// The independent reference: the Barry-Goldman pyramid of linear interpolations in the
    /// knot parameter (Yuksel et al. 2011, eq. 2), on knots t0 = 0, t1 = a, t2 = a + b,
    /// t3 = a + b + c, evaluated at u = t1 + s b.
    fn barry_goldman(e: [DVec4; 4], knots: DVec4, s: f64) -> DVec4 {
        let (a, b, c) = (knots.x, knots.y, knots.z);
        let t = [0.0, a, a + b, a + b + c];
        let u = t[1] + s * b;
        let lerp = |p: DVec4, q: DVec4, t0: f64, t1: f64| {
            p * ((t1 - u) / (t1 - t0)) + q * ((u - t0) / (t1 - t0))
        };
        let a1 = lerp(e[0], e[1], t[0], t[1]);
        let a2 = lerp(e[1], e[2], t[1], t[2]);
        let a3 = lerp(e[2], e[3], t[2], t[3]);
        let b1 = lerp(a1, a2, t[0], t[2]);
        let b2 = lerp(a2, a3, t[1], t[3]);
        lerp(b1, b2, t[1], t[2])
    }

    #[test]
    fn equals_barry_goldman_for_every_alpha() {
        let mut rng = Rng::new(50);
        for alpha in [0.0, 0.25, 0.5, 1.0] {
            for welds in 2..=6 {
                let p = rng.points(welds);
                let (ext, knots) = catmull_rom_inputs_f64(&p, alpha);
                let k = (welds - 1) as u32;
                for _ in 0..50 {
                    let t = rng.range(0.0, 1.0);
                    let (i, s) = spline_segment(t, k);
                    let i = i as usize;
                    let e = [ext[i], ext[i + 1], ext[i + 2], ext[i + 3]];
                    let want = barry_goldman(e, knots[i], s);
                    assert_close(catmull_rom_spline(&ext, &knots, t), want, 1e-9, "position");
                }
            }
        }
    }

    /// Through every weld; uniform velocities are (P_(i+1) - P_(i-1)) / 2; reflected ends.
    #[test]
    fn interpolates_welds_with_the_uniform_tangents() {
        let mut rng = Rng::new(51);
        let p = rng.points(5);
        let (ext, knots) = catmull_rom_inputs_f64(&p, 0.0);
        for (j, &w) in p.iter().enumerate() {
            assert_close(
                catmull_rom_spline(&ext, &knots, j as f64 / 4.0),
                w,
                1e-12,
                "weld",
            );
        }
        for i in 0..4 {
            let [_, v1, _, v2] = catmull_rom_segment(&ext, &knots, i);
            assert_close(v1, (ext[i + 2] - ext[i]) / 2.0, 1e-12, "V at start");
            assert_close(v2, (ext[i + 3] - ext[i + 1]) / 2.0, 1e-12, "V at end");
        }
        assert_close(ext[0], 2.0 * p[0] - p[1], 0.0, "reflected start");
    }

    /// C1 in t for alpha = 0 (equal intervals); the second derivative jumps.
    #[test]
    fn uniform_is_c1_at_welds() {
        let mut rng = Rng::new(52);
        let p = rng.points(5);
        let (ext, knots) = catmull_rom_inputs_f64(&p, 0.0);
        let e = 1e-9;
        for j in 1..4 {
            let w = j as f64 / 4.0;
            let d1 = (catmull_rom_spline_d1(&ext, &knots, w + e)
                - catmull_rom_spline_d1(&ext, &knots, w - e))
            .length();
            assert!(d1 < 1e-5, "C1 at weld {j}: {d1}");
        }
    }

    /// A repeated weld (a zero-length chord) gives finite values with alpha > 0.
    #[test]
    fn repeated_welds_stay_finite() {
        let p = [
            Vec4::new(0.0, 0.0, 0.0, 1.0),
            Vec4::new(1.0, 1.0, 0.0, 1.0),
            Vec4::new(1.0, 1.0, 0.0, 1.0),
            Vec4::new(2.0, 0.0, 0.0, 1.0),
        ];
        let (ext, knots) = catmull_rom_inputs(&p, 0.5);
        for i in 0..=30 {
            let t = i as f32 / 30.0;
            assert!(catmull_rom_spline(&ext, &knots, t).is_finite(), "t = {t}");
            assert!(
                catmull_rom_spline_d2(&ext, &knots, t).is_finite(),
                "t = {t}"
            );
        }
    }

    #[test]
    fn derivatives_equal_finite_differences() {
        let mut rng = Rng::new(53);
        let h = 1e-6;
        let p = rng.points(4);
        let (ext, knots) = catmull_rom_inputs_f64(&p, 0.5);
        for _ in 0..200 {
            let t = rng.range(h, 1.0 - h);
            if spline_segment(t - h, 3).0 != spline_segment(t + h, 3).0 {
                continue;
            }
            let f = |t| catmull_rom_spline(&ext, &knots, t);
            let f1 = |t| catmull_rom_spline_d1(&ext, &knots, t);
            assert_close(f1(t), (f(t + h) - f(t - h)) / (2.0 * h), 1e-4, "d1");
            assert_close(
                catmull_rom_spline_d2(&ext, &knots, t),
                (f1(t + h) - f1(t - h)) / (2.0 * h),
                1e-3,
                "d2",
            );
        }
    }
}
