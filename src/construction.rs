//! The book's construction of a curve point (SuperBible ch. 4, "Curves", figs. 4.14 and
//! 4.15): de Casteljau's nested `mix`, level by level, and the frames of an animation that
//! runs t from 0 to 1 (`vkcurves animate`, `vkcurves render --at`).
//!
//! De Casteljau (e.g. Farin, "Curves and Surfaces for CAGD", 5th ed., 4.1): level 0 is the
//! control polygon `P_0..P_n`; level `r` holds `P^r_i = mix(P^(r-1)_i, P^(r-1)_(i+1), s)`;
//! level `n` is the one point `P(s)`. `glsl/curves/bezier.glsl` nests `mix` in the same
//! order, so for the Bezier kinds the last level is the evaluated point bit for bit.

use crate::cpu::arclength::ArcLength;
use crate::cpu::spline::spline_segment;
use crate::curve::Curve;
use crate::scene::Scene;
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

/// What one frame of an animation draws on top of (or instead of part of) the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Each scene curve's parameter, in curve order: traced from 0 to it, marked at it.
    pub t: Vec<f32>,
    /// Draw the construction at `t`.
    pub construction: bool,
    /// Draw the untraced rest `[t, 1]` faintly.
    pub ghost: bool,
    /// With `construction`, only this curve's (an index into the scene's curves); None:
    /// every curve's.
    pub construction_of: Option<usize>,
}

/// How frames are made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStyle {
    /// Draw de Casteljau's construction of each curve's point (levels, lines, the marker).
    pub construction: bool,
    /// Draw the untraced rest of each curve faintly (`--ghost`).
    pub ghost: bool,
    /// Frame fraction `u` is a fraction of each curve's arc length instead of its t.
    pub constant_speed: bool,
}

/// Each curve's parameters for `u` in `us` (fractions of the animation's time): `u` itself,
/// or with `constant_speed` the t at arc length `u L` (each curve's length table made once).
pub fn curve_params(scene: &Scene, us: &[f32], constant_speed: bool) -> Vec<Vec<f32>> {
    let per_curve: Vec<Vec<f32>> = scene
        .curves
        .iter()
        .map(|c| {
            if !constant_speed {
                return us.to_vec();
            }
            let a = ArcLength::new(&c.curve);
            us.iter()
                .map(|&u| a.param_at(f64::from(u) * a.total()) as f32)
                .collect()
        })
        .collect();
    (0..us.len())
        .map(|j| per_curve.iter().map(|ts| ts[j]).collect())
        .collect()
}

/// The frames for the fractions `us`, in order.
pub fn frames(scene: &Scene, us: &[f32], style: FrameStyle) -> Vec<Frame> {
    curve_params(scene, us, style.constant_speed)
        .into_iter()
        .map(|t| Frame {
            t,
            construction: style.construction,
            ghost: style.ghost,
            construction_of: None,
        })
        .collect()
}

/// The frame at fraction `u` (as `vkcurves render --at u`).
pub fn frame_at(scene: &Scene, u: f32, style: FrameStyle) -> Frame {
    frames(scene, &[u], style).remove(0)
}

/// Frame j's fraction of `n`: `j / (n - 1)`, the renderer's sample parameter.
pub fn frame_fraction(j: u32, n: u32) -> f32 {
    crate::cpu::curve::sample_param(j, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::curve::{evaluate, sample_param};
    use crate::cpu::testing::{random_curve, Rng};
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

    const CUBIC: &str = "[canvas]\nwidth = 100\nheight = 50\n[[curve]]\nkind = \"cubic\"\npoints = [[0,0],[0.2,3],[3,3],[4,0]]\n";

    /// `constant_speed` puts the frames' points at equal arc-length steps (within 1%, here far
    /// closer); uniform t does not on this curve (the negative control).
    #[test]
    fn constant_speed_steps_equal_arc_length() {
        let scene = Scene::parse(CUBIC, "c.toml").unwrap();
        let curve = &scene.curves[0].curve;
        let a = ArcLength::new(curve);
        let n = 24;
        let us: Vec<f32> = (0..n).map(|j| frame_fraction(j, n)).collect();
        let worst = |constant_speed| {
            let ts: Vec<f32> = curve_params(&scene, &us, constant_speed)
                .iter()
                .map(|f| f[0])
                .collect();
            let step = a.total() / f64::from(n - 1);
            ts.windows(2)
                .map(|w| {
                    let d = a.length_at(f64::from(w[1])) - a.length_at(f64::from(w[0]));
                    (d - step).abs() / step
                })
                .fold(0.0, f64::max)
        };
        let even = worst(true);
        assert!(even < 0.01, "constant speed: worst step off by {even}");
        let uniform = worst(false);
        assert!(uniform > 0.05, "uniform t: worst step off by {uniform}");
    }
}
