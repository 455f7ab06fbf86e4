//! Mirror of `glsl/curve.glsl`: evaluation of a [`crate::Curve`] of any kind, and the sample
//! parameters `t_i = i / (n - 1)`.

use super::bezier::*;
use super::bspline::{bspline, bspline_d1, bspline_d2};
use super::catmull_rom::*;
use super::hermite::{hermite_spline, hermite_spline_d1, hermite_spline_d2};
use super::kind::{CurveInputs, CurveKind};
use super::line::*;
use super::path::{path_spline, path_spline_d1, path_spline_d2};
use super::spline::*;
use super::Vector;
use glam::{DVec4, Vec4};

/// Position and first and second derivatives with respect to the global t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eval<V> {
    /// Position.
    pub p: V,
    /// First derivative.
    pub d1: V,
    /// Second derivative.
    pub d2: V,
}

/// `t_i = i / (n - 1)`; `t = 0` for a single sample. Same float operations as the shader.
pub fn sample_param(i: u32, n: u32) -> f32 {
    if n <= 1 {
        0.0
    } else {
        i as f32 / (n - 1) as f32
    }
}

/// Sample `i` of `n` uniform samples over `[t0, t1]`: `t0 (1 - u) + t1 u` at
/// `u = sample_param(i, n)`, as `curve_param` in `glsl/curve.glsl` (on [0, 1] it is `u`).
pub fn range_param([t0, t1]: [f32; 2], i: u32, n: u32) -> f32 {
    let u = sample_param(i, n);
    t0 * (1.0 - u) + t1 * u
}

/// Sample `i` of a fill's ring of `n` samples over `[t0, t1]` (`FLAG_RING`): the first `n - 1`
/// as [`range_param`] spreads `n - 1`, the last at the first's parameter, so the ring closes
/// on the same bits (`curve_param` in `glsl/curve.glsl`).
pub fn ring_param(t_range: [f32; 2], i: u32, n: u32) -> f32 {
    let n = n.saturating_sub(1);
    range_param(t_range, if i == n { 0 } else { i }, n)
}

/// The same parameter in f64, for accurate reference values.
pub fn sample_param_f64(i: u32, n: u32) -> f64 {
    if n <= 1 {
        0.0
    } else {
        f64::from(i) / f64::from(n - 1)
    }
}

/// `p` and `v` are the kind's shader inputs ([`crate::Curve::shader_inputs`]).
fn evaluate_generic<V: Vector>(kind: CurveKind, p: &[V], v: &[V], t: V::S) -> Eval<V> {
    match kind {
        CurveKind::Line => Eval {
            p: linear_bezier(p[0], p[1], t),
            d1: linear_bezier_d1(p[0], p[1], t),
            d2: linear_bezier_d2(p[0], p[1], t),
        },
        CurveKind::Quadratic => Eval {
            p: quadratic_bezier(p[0], p[1], p[2], t),
            d1: quadratic_bezier_d1(p[0], p[1], p[2], t),
            d2: quadratic_bezier_d2(p[0], p[1], p[2], t),
        },
        CurveKind::Cubic => Eval {
            p: cubic_bezier(p[0], p[1], p[2], p[3], t),
            d1: cubic_bezier_d1(p[0], p[1], p[2], p[3], t),
            d2: cubic_bezier_d2(p[0], p[1], p[2], p[3], t),
        },
        CurveKind::Quintic => Eval {
            p: quintic_bezier(p[0], p[1], p[2], p[3], p[4], t),
            d1: quintic_bezier_d1(p[0], p[1], p[2], p[3], p[4], t),
            d2: quintic_bezier_d2(p[0], p[1], p[2], p[3], p[4], t),
        },
        // Every k, the book's ten-point spline included, as in glsl/curve.glsl; the test below
        // shows cubic_bspline_10 gives the same bits.
        CurveKind::BezierSpline => Eval {
            p: bezier_spline(p, t),
            d1: bezier_spline_d1(p, t),
            d2: bezier_spline_d2(p, t),
        },
        CurveKind::Hermite => Eval {
            p: hermite_spline(p, v, t),
            d1: hermite_spline_d1(p, v, t),
            d2: hermite_spline_d2(p, v, t),
        },
        CurveKind::CatmullRom => Eval {
            p: catmull_rom_spline(p, v, t),
            d1: catmull_rom_spline_d1(p, v, t),
            d2: catmull_rom_spline_d2(p, v, t),
        },
        CurveKind::BSpline => Eval {
            p: bspline(p, t),
            d1: bspline_d1(p, t),
            d2: bspline_d2(p, t),
        },
        CurveKind::Path => Eval {
            p: path_spline(p, t),
            d1: path_spline_d1(p, t),
            d2: path_spline_d2(p, t),
        },
    }
}

/// The Bezier form of every segment of a curve of `kind` with shader inputs `p`, `v`
/// ([`crate::Curve::shader_inputs`]), in segment order: (degree, control points). The one place
/// that knows each kind's segments, in f32 ([`crate::Curve::bezier_segments`]) and f64
/// ([`CurveF64::bezier_segments`]).
pub fn bezier_form<V: Vector>(kind: CurveKind, p: &[V], v: &[V]) -> Vec<(u32, Vec<V>)> {
    let three = <V::S as super::Scalar>::from_u32(3);
    let hermite =
        |p0: V, v0: V, p1: V, v1: V| (3, vec![p0, p0 + v0.div(three), p1 - v1.div(three), p1]);
    match kind {
        CurveKind::Line => vec![(1, p.to_vec())],
        CurveKind::Quadratic => vec![(2, p.to_vec())],
        CurveKind::Cubic => vec![(3, p.to_vec())],
        CurveKind::Quintic => vec![(4, p.to_vec())],
        CurveKind::BezierSpline => p.windows(4).step_by(3).map(|w| (3, w.to_vec())).collect(),
        CurveKind::Path => p.chunks(4).map(|w| (3, w.to_vec())).collect(),
        CurveKind::BSpline => p
            .windows(4)
            .map(|w| (3, super::bspline::bspline_bezier(w).to_vec()))
            .collect(),
        CurveKind::Hermite => (0..p.len() - 1)
            .map(|i| hermite(p[i], v[i], p[i + 1], v[i + 1]))
            .collect(),
        CurveKind::CatmullRom => (0..p.len() - 3)
            .map(|i| {
                let [p0, v0, p1, v1] = catmull_rom_segment(p, v, i);
                hermite(p0, v0, p1, v1)
            })
            .collect(),
    }
}

/// f32 evaluation, operation for operation as on the GPU.
pub fn evaluate(curve: &(impl CurveInputs + ?Sized), t: f32) -> Eval<Vec4> {
    let (p, v) = curve.shader_inputs();
    evaluate_generic(curve.kind(), p, v, t)
}

/// A curve's control points and extra vectors in f64 (Catmull-Rom's neighbours and knot
/// intervals recomputed in f64 from its welds), for many f64 evaluations.
#[derive(Clone, Debug)]
pub struct CurveF64 {
    kind: CurveKind,
    p: Vec<DVec4>,
    v: Vec<DVec4>,
}

impl CurveF64 {
    /// The curve's inputs in f64.
    pub fn new(curve: &(impl CurveInputs + ?Sized)) -> CurveF64 {
        let d = |s: &[Vec4]| s.iter().map(|p| p.as_dvec4()).collect::<Vec<_>>();
        let (p, v) = if curve.kind().derives_inputs() {
            catmull_rom_inputs_f64(&d(curve.points()), f64::from(curve.alpha()))
        } else {
            (d(curve.points()), d(curve.velocities()))
        };
        CurveF64 {
            kind: curve.kind(),
            p,
            v,
        }
    }

    /// A curve of `kind` from its points and velocities in f64, for a kind whose shader
    /// inputs are those (every kind but Catmull-Rom, which derives its knots): e.g. the
    /// exact pieces of [`crate::Curve::split_at`], before they are rounded to f32.
    ///
    /// # Panics
    /// For Catmull-Rom, or counts that do not fit the kind.
    pub fn from_inputs(kind: CurveKind, p: Vec<DVec4>, v: Vec<DVec4>) -> CurveF64 {
        assert!(!kind.derives_inputs(), "{kind} derives its shader inputs");
        assert!(
            kind.segments_for(p.len()).is_some(),
            "{} {kind} points",
            p.len()
        );
        CurveF64 { kind, p, v }
    }

    /// Position and derivatives at `t`, in f64.
    pub fn evaluate(&self, t: f64) -> Eval<DVec4> {
        evaluate_generic(self.kind, &self.p, &self.v, t)
    }

    /// The curve's kind.
    pub fn kind(&self) -> CurveKind {
        self.kind
    }

    /// The Bezier form of every segment, in f64 ([`bezier_form`]).
    pub fn bezier_segments(&self) -> Vec<(u32, Vec<DVec4>)> {
        bezier_form(self.kind, &self.p, &self.v)
    }
}

/// f64 evaluation of the same control points: the accurate value for error bounds.
pub fn evaluate_f64(curve: &(impl CurveInputs + ?Sized), t: f64) -> Eval<DVec4> {
    CurveF64::new(curve).evaluate(t)
}

/// Evaluates `samples` parameters of one curve on the CPU, in sample order.
pub fn evaluate_samples(
    curve: &(impl CurveInputs + ?Sized),
    samples: u32,
) -> impl Iterator<Item = (f32, Eval<Vec4>)> + '_ {
    (0..samples).map(move |i| {
        let t = sample_param(i, samples);
        (t, evaluate(curve, t))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_params() {
        for n in [1, 2, 7, 1000, 1 << 20] {
            for i in [0, n / 3, n - 1] {
                assert_eq!(range_param([0.0, 1.0], i, n), sample_param(i, n));
            }
        }
        assert_eq!(range_param([0.25, 0.75], 1, 3), 0.5);
        assert_eq!(sample_param(0, 1), 0.0);
        assert_eq!(sample_param(0, 5), 0.0);
        assert_eq!(sample_param(2, 5), 0.5);
        assert_eq!(sample_param(4, 5), 1.0);
    }

    /// The book's fixed-size ten-point function and the general spline agree bit for bit, so
    /// evaluate_curve may route k = 3 through bezier_spline (fast on the GPU).
    #[test]
    fn cubic_bspline_10_equals_bezier_spline() {
        let mut rng = crate::geometry::cpu::testing::Rng::new(3);
        for _ in 0..50 {
            let p: Vec<Vec4> = rng.points(10).iter().map(|p| p.as_vec4()).collect();
            let cp: &[Vec4; 10] = p.as_slice().try_into().unwrap();
            for i in 0..=64 {
                let t = sample_param(i, 65);
                assert_eq!(cubic_bspline_10(cp, t), bezier_spline(&p, t));
                assert_eq!(cubic_bspline_10_d1(cp, t), bezier_spline_d1(&p, t));
                assert_eq!(cubic_bspline_10_d2(cp, t), bezier_spline_d2(&p, t));
            }
        }
    }

    /// The f32 mirror stays within a few ulp-scaled units of the f64 value.
    #[test]
    fn f32_tracks_f64() {
        let c = crate::Curve::new(
            CurveKind::Cubic,
            vec![
                Vec4::new(1.0, 1.0, 0.0, 1.0),
                Vec4::new(2.0, 5.0, 0.0, 1.0),
                Vec4::new(6.0, 5.0, 0.0, 1.0),
                Vec4::new(7.0, 1.0, 0.0, 1.0),
            ],
            vec![],
        )
        .unwrap();
        for (i, (t, e)) in evaluate_samples(&c, 101).enumerate() {
            let r = evaluate_f64(&c, f64::from(t));
            let err = (e.p.as_dvec4() - r.p).abs().max_element();
            assert!(err < 1e-5, "sample {i}: {err}");
        }
    }
}
