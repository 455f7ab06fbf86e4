//! Mirror of `glsl/curves/path.glsl`: a path as `k` cubic Bezier segments of four points each
//! (lines and quadratics raised to cubics by `crate::geometry::svg_path`); the global `t` spans the
//! segments equally.

use super::bezier::{cubic_bezier, cubic_bezier_d1, cubic_bezier_d2};
use super::spline::spline_segment;
use super::{Scalar, Vector};

fn segments<V>(p: &[V]) -> u32 {
    debug_assert!(
        p.len() >= 4 && p.len() % 4 == 0,
        "a path has 4 points a segment"
    );
    (p.len() / 4) as u32
}

/// The path at global `t`: the cubic Bezier segment [`spline_segment`] picks, at its own `s`.
pub fn path_spline<V: Vector>(p: &[V], t: V::S) -> V {
    let (i, s) = spline_segment(t, segments(p));
    let j = 4 * i as usize;
    cubic_bezier(p[j], p[j + 1], p[j + 2], p[j + 3], s)
}

/// `dP/dt = k dP/ds`.
pub fn path_spline_d1<V: Vector>(p: &[V], t: V::S) -> V {
    let k = segments(p);
    let (i, s) = spline_segment(t, k);
    let j = 4 * i as usize;
    cubic_bezier_d1(p[j], p[j + 1], p[j + 2], p[j + 3], s) * V::S::from_u32(k)
}

/// `d2P/dt2 = k^2 d2P/ds2`.
pub fn path_spline_d2<V: Vector>(p: &[V], t: V::S) -> V {
    let k = segments(p);
    let (i, s) = spline_segment(t, k);
    let j = 4 * i as usize;
    let kk = V::S::from_u32(k) * V::S::from_u32(k);
    cubic_bezier_d2(p[j], p[j + 1], p[j + 2], p[j + 3], s) * kk
}
