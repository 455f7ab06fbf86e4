//! The chapter's formulas as the book publishes them, errata included (`../shared/ERRATA.md`),
//! for the negative controls: each test that shows the library fixes an erratum calls the
//! published form from here, so the control is a production function, not arithmetic written
//! inside the test. Nothing outside tests uses these.

use crate::geometry::cpu::bezier::cubic_bezier;
use crate::geometry::cpu::Vector;
use crate::geometry::projection::View;
use glam::Mat4;

/// The book's segment lookup (erratum 1): segment `min(floor(t k), k - 1)`, but the segment's
/// own parameter taken as `fract(t)` of the global t.
pub fn spline_segment_fract(t: f64, k: u32) -> (u32, f64) {
    let t = t.clamp(0.0, 1.0);
    let i = ((t * f64::from(k)).floor() as u32).min(k - 1);
    (i, t.fract())
}

/// The book's composite Bezier spline on `3k + 1` points with [`spline_segment_fract`].
pub fn bezier_spline_fract<V: Vector<S = f64>>(cp: &[V], t: f64) -> V {
    let k = ((cp.len() - 1) / 3) as u32;
    let (i, s) = spline_segment_fract(t, k);
    let j = 3 * i as usize;
    cubic_bezier(cp[j], cp[j + 1], cp[j + 2], cp[j + 3], s)
}

/// The book's Hermite segment (erratum 5): handles at `P0 + V0` and `P1 - V1`, which make the
/// velocity at each end `3 V` instead of `V`.
pub fn hermite_segment_full_handles<V: Vector>(p0: V, v0: V, p1: V, v1: V, s: V::S) -> V {
    cubic_bezier(p0, p0 + v0, p1 - v1, p1, s)
}

/// The published vmath `ortho` (erratum 8): depth translation `+(f + n) / (f - n)`, right
/// only when `n = -f`.
pub fn vmath_ortho(v: &View) -> Mat4 {
    let mut m = crate::geometry::projection::ortho_gl(v);
    m.w_axis.z = (v.far + v.near) / (v.far - v.near);
    m
}

/// A cubic's first derivative without the hodograph's factor 3 (the mistake a velocity
/// written as the difference of control points makes): a derivative that must fail a
/// finite-difference check.
pub fn cubic_bezier_d1_without_factor<V: Vector>(a: V, b: V, c: V, d: V, t: V::S) -> V {
    crate::geometry::cpu::bezier::quadratic_bezier(b - a, c - b, d - c, t)
}
