//! The book's construction of a curve point (SuperBible ch. 4, "Curves", figs. 4.14 and
//! 4.15): de Casteljau's nested `mix`, level by level (the frames of an animation that runs
//! t from 0 to 1 are `crate::draw::frame`).
//!
//! De Casteljau (e.g. Farin, "Curves and Surfaces for CAGD", 5th ed., 4.1): level 0 is the
//! control polygon `P_0..P_n`; level `r` holds `P^r_i = mix(P^(r-1)_i, P^(r-1)_(i+1), s)`;
//! level `n` is the one point `P(s)`. `glsl/curves/bezier.glsl` nests `mix` in the same
//! order, so for the Bezier kinds the last level is the evaluated point bit for bit.

use crate::geometry::cpu::spline::spline_segment;
use crate::geometry::curve::Curve;
use glam::Vec4;

/// Every level of de Casteljau's construction on `points` at `s`: level 0 is `points`
/// itself, each next level one point shorter, the last a single point.
pub fn de_casteljau(points: &[Vec4], s: f32) -> Vec<Vec<Vec4>> {
    let mut levels = vec![points.to_vec()];
    while levels.last().is_some_and(|l| l.len() > 1) {
        let prev = levels.last().expect("checked above");
        // glam's lerp is GLSL's mix, x (1 - a) + y a (tested in cpu::line).
        let next = prev.windows(2).map(|w| w[0].lerp(w[1], s)).collect();
        levels.push(next);
    }
    levels
}

/// The construction of one curve at global `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct Construction {
    /// The active segment (0 for the single Bezier kinds).
    pub segment: u32,
    /// Its own parameter.
    pub s: f32,
    /// [`de_casteljau`] on the segment's Bezier form (for Hermite and Catmull-Rom splines the
    /// inner points are the handles `P +- V/3`; for a B-spline, its Bezier points).
    pub levels: Vec<Vec<Vec4>>,
}

/// The construction of `curve` at `t` in [0, 1]: for splines the segment `t` falls in, at
/// its own parameter ([`spline_segment`], as the shaders map t).
pub fn construction(curve: &Curve, t: f32) -> Construction {
    let (segment, s) = if curve.kind().is_spline() {
        spline_segment(t, curve.segments())
    } else {
        (0, t)
    };
    let segments = curve.bezier_segments();
    let (_, points) = &segments[segment as usize];
    Construction {
        segment,
        s,
        levels: de_casteljau(points, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::curve::{evaluate, sample_param};
    use crate::geometry::cpu::testing::{random_curve, Rng};
    use crate::CurveKind;

    /// For the Bezier kinds, and splines made of Bezier segments (bezier-spline, path), the
    /// last level is the shader mirror's point bit for bit; each level is one point shorter.
    #[test]
    fn last_level_is_the_curve_point_bit_for_bit() {
        let mut rng = Rng::new(101);
        for kind in CurveKind::ALL {
            for _ in 0..20 {
                let c = random_curve(&mut rng, kind, 3);
                for i in 0..=40 {
                    let t = sample_param(i, 41);
                    let k = construction(&c, t);
                    let degree = c.bezier_segments()[k.segment as usize].0 as usize;
                    assert_eq!(k.levels.len(), degree + 1, "{kind}");
                    for (r, l) in k.levels.iter().enumerate() {
                        assert_eq!(l.len(), degree + 1 - r);
                    }
                    let p = k.levels.last().unwrap()[0];
                    let e = evaluate(&c, t).p;
                    match kind {
                        // Hermite, Catmull-Rom and B-spline evaluate by their own basis: the
                        // same point, rounded differently.
                        CurveKind::Hermite | CurveKind::CatmullRom | CurveKind::BSpline => {
                            let scale = e.abs().max_element().max(1.0);
                            let err = (p - e).abs().max_element();
                            assert!(err < 1e-4 * scale, "{kind} t = {t}: {p} vs {e}");
                        }
                        _ => assert_eq!(p.to_array(), e.to_array(), "{kind} t = {t}"),
                    }
                }
            }
        }
    }

    /// The segment and its parameter follow the shaders' mapping; a wrong segment (the
    /// neighbour's) would give another point.
    #[test]
    fn splines_use_the_active_segment() {
        let mut rng = Rng::new(102);
        let c = random_curve(&mut rng, CurveKind::BezierSpline, 3);
        let k = construction(&c, 0.5);
        assert_eq!((k.segment, k.s), (1, 0.5));
        assert_eq!(k.levels[0], c.points()[3..7].to_vec());
        let wrong = de_casteljau(&c.points()[0..4], 0.5);
        assert_ne!(wrong.last(), k.levels.last());
        let end = construction(&c, 1.0);
        assert_eq!((end.segment, end.s), (2, 1.0));
        assert_eq!(end.levels.last().unwrap()[0], c.points()[9]);
    }

    /// The book's quadratic at t = 0.5 (fig. 4.14): D, E and P as the example scene draws them.
    #[test]
    fn figure_4_14() {
        let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
        let l = de_casteljau(&[p(1.0, 1.0), p(4.0, 5.5), p(7.0, 1.0)], 0.5);
        assert_eq!(l[1], vec![p(2.5, 3.25), p(5.5, 3.25)]);
        assert_eq!(l[2], vec![p(4.0, 3.25)]);
    }
}
