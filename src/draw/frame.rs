//! The frames of an animation that runs t from 0 to 1 (`vkcurves animate`, `vkcurves render
//! --at`): each curve's parameter per frame, and what a frame draws beside the scene.

use crate::geometry::cpu::arclength::ArcLength;
use crate::scene::Scene;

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
    crate::geometry::cpu::curve::sample_param(j, n)
}

#[cfg(test)]
mod tests {
    use super::*;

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
