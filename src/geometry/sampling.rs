//! How many samples a curve gets: a fixed count, or `auto`, the fewest uniform samples for
//! which the polyline through them stays within a tolerance (in output pixels) of the curve.
//!
//! `auto` uses Wang's formula (S.-W. Wang, 1984; as in Skia's `GrWangsFormula` and Vello's
//! flattening bound): a degree-n Bezier curve with control points P_0..P_n, split into N
//! uniform parameter steps, deviates from its chords by at most
//!
//! ```text
//! n (n - 1) / (8 N^2) * max_i |P_(i+2) - 2 P_(i+1) + P_i|
//! ```
//!
//! so `N = ceil(sqrt(n (n - 1) max_i |...| / (8 tolerance)))` steps suffice. The bound holds
//! for the polynomial curve in the space where it is measured: we map the control points to
//! pixels first (the view is affine in x and y once w is constant). Splines get
//! `k * max_i N_i` steps over their global t, so every segment has at least its own N_i.
//! Curves whose points have different `w` (rational curves) are not polynomial in pixels;
//! for them the bound is applied to the projected points and then doubled, a heuristic.

use crate::geometry::curve::Curve;
use crate::limits::MAX_SAMPLES;
use glam::{Mat4, Vec2, Vec4};

/// Default tolerance of `samples = "auto"`, in output pixels.
pub const DEFAULT_TOLERANCE: f32 = 0.1;

/// A curve's sample count as the scene gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleCount {
    /// Exactly this many samples.
    Fixed(u32),
    /// The fewest samples within `tolerance` output pixels of the curve.
    Auto {
        /// Largest allowed distance from the curve, output pixels.
        tolerance: f32,
    },
}

/// World to output pixels: `viewport * (ndc * 0.5 + 0.5)` after `clip_from_world`, as the
/// renderer does (`glsl/stroke.glsl`).
pub fn pixel(clip_from_world: &Mat4, viewport: Vec2, p: Vec4) -> Vec2 {
    let clip = *clip_from_world * p;
    (clip.truncate().truncate() / clip.w * 0.5 + 0.5) * viewport
}

/// Steps Wang's formula asks of one degree-`n` segment with pixel control points `q`.
pub fn wang_steps(n: u32, q: &[Vec2], tolerance: f32) -> f64 {
    if n < 2 {
        return 1.0;
    }
    let m = q
        .windows(3)
        .map(|w| f64::from((w[2] - 2.0 * w[1] + w[0]).length()))
        .fold(0.0, f64::max);
    let nn = f64::from(n * (n - 1));
    (nn * m / (8.0 * f64::from(tolerance)))
        .sqrt()
        .ceil()
        .max(1.0)
}

/// Samples for `curve` at `tolerance` output pixels, given the world-to-pixel mapping.
pub fn auto_samples(curve: &Curve, clip_from_world: &Mat4, viewport: Vec2, tolerance: f32) -> u32 {
    let rational = curve.points().iter().any(|p| p.w != curve.points()[0].w);
    let mut steps: f64 = 1.0;
    for (n, points) in curve.bezier_segments() {
        let q: Vec<Vec2> = points
            .iter()
            .map(|&p| pixel(clip_from_world, viewport, p))
            .collect();
        if q.iter().any(|v| !v.is_finite()) {
            // A point at w = 0 (or mapped to infinity): no bound; the most samples.
            return MAX_SAMPLES;
        }
        steps = steps.max(wang_steps(n, &q, tolerance));
    }
    if rational {
        steps *= 2.0;
    }
    let total = steps * f64::from(curve.segments()) + 1.0;
    total.min(f64::from(MAX_SAMPLES)) as u32
}

/// How sample parameters are placed along a curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Param {
    /// `t_i = i / (n - 1)`.
    #[default]
    Uniform,
    /// At equal steps of arc length: sample i at `i / (n - 1)` of the length.
    ArcLength,
}

impl Param {
    /// Parses `uniform` or `arclength`.
    pub fn from_name(name: &str) -> Option<Param> {
        match name {
            "uniform" => Some(Param::Uniform),
            "arclength" => Some(Param::ArcLength),
            _ => None,
        }
    }
}

/// The parameters of `n` samples of `curve` placed by `param`: `i / (n - 1)`, or at equal
/// steps of arc length (found in f64, [`crate::geometry::cpu::arclength`], rounded once).
pub fn sample_params(curve: &Curve, n: u32, param: Param) -> Vec<f32> {
    match param {
        Param::Uniform => (0..n)
            .map(|i| crate::geometry::cpu::curve::sample_param(i, n))
            .collect(),
        Param::ArcLength => crate::geometry::cpu::arclength::ArcLength::new(curve)
            .equal_steps(n)
            .into_iter()
            .map(|t| t as f32)
            .collect(),
    }
}

impl SampleCount {
    /// The count for a curve drawn with `clip_from_world` on a `viewport`-pixel image.
    pub fn resolve(self, curve: &Curve, clip_from_world: &Mat4, viewport: Vec2) -> u32 {
        match self {
            SampleCount::Fixed(n) => n,
            SampleCount::Auto { tolerance } => {
                auto_samples(curve, clip_from_world, viewport, tolerance)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::curve::{evaluate_f64, sample_param_f64};
    use crate::geometry::cpu::testing::{random_curve, Rng};
    use crate::CurveKind;
    use glam::DVec2;

    fn dist_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
        let ab = b - a;
        let h = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
        (p - a - ab * h).length()
    }

    /// The polyline through the auto samples stays within the tolerance of the f64 curve
    /// (checked at 16 points between every pair of samples), for random curves of every
    /// kind at several scales; and the count is not wasteful: half the steps break the bound
    /// somewhere for most curves.
    #[test]
    fn auto_samples_meet_the_tolerance() {
        let mut rng = Rng::new(11);
        let mut tight = 0;
        let mut cases = 0;
        for scale in [0.5f32, 1.0, 4.0, 16.0] {
            let viewport = Vec2::new(800.0, 600.0) * scale;
            let view = crate::scene::View {
                left: -10.0,
                right: 10.0,
                bottom: -10.0,
                top: 10.0,
                near: -20.0,
                far: 20.0,
            };
            let m = crate::geometry::projection::ortho_vk(&view);
            for kind in CurveKind::ALL {
                for segs in [1usize, 3] {
                    let curve = random_curve(&mut rng, kind, segs);
                    let tol = 0.1;
                    let samples = auto_samples(&curve, &m, viewport, tol);
                    let px = |t: f64| {
                        let p = evaluate_f64(&curve, t).p;
                        let clip = m.as_dmat4() * p;
                        (DVec2::new(clip.x, clip.y) / clip.w * 0.5 + 0.5) * viewport.as_dvec2()
                    };
                    let worst = |samples: u32| -> f64 {
                        let mut worst: f64 = 0.0;
                        for i in 0..samples - 1 {
                            let t0 = sample_param_f64(i, samples);
                            let t1 = sample_param_f64(i + 1, samples);
                            let (a, b) = (px(t0), px(t1));
                            for j in 1..16 {
                                let t = t0 + (t1 - t0) * f64::from(j) / 16.0;
                                worst = worst.max(dist_to_segment(px(t), a, b));
                            }
                        }
                        worst
                    };
                    let w = worst(samples);
                    assert!(
                        w <= f64::from(tol),
                        "{kind} x{scale}: {samples} samples, {w} px from the curve"
                    );
                    if kind != CurveKind::Line {
                        cases += 1;
                        let half = (samples - 1) / 2 + 1;
                        if half >= 2 && worst(half) > f64::from(tol) {
                            tight += 1;
                        }
                    }
                }
            }
        }
        assert!(
            tight * 10 >= cases * 7,
            "only {tight} of {cases} counts are tight"
        );
    }

    #[test]
    fn lines_need_two_and_counts_are_capped() {
        let line = Curve::new(CurveKind::Line, vec![Vec4::W, Vec4::ONE], vec![]).unwrap();
        let m = Mat4::IDENTITY;
        assert_eq!(auto_samples(&line, &m, Vec2::splat(100.0), 0.1), 2);
        let big = Curve::new(
            CurveKind::Quadratic,
            vec![
                Vec4::new(0.0, 0.0, 0.0, 1.0),
                Vec4::new(1e6, 0.0, 0.0, 1.0),
                Vec4::new(0.0, 1.0, 0.0, 1.0),
            ],
            vec![],
        )
        .unwrap();
        assert_eq!(
            auto_samples(&big, &m, Vec2::splat(1e4), crate::limits::MIN_TOLERANCE),
            MAX_SAMPLES
        );
    }
}
