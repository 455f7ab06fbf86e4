//! Arc length of a curve and its inverse, in f64 on the CPU (beyond the book).
//!
//! Length is measured on the projected point `q = (x, y, z) / w`, whose speed is
//! `|q'| = |(p'.xyz w - p.xyz w') / w^2|`. Each segment of the global t (the speed may jump at
//! a weld) is integrated by 8-point Gauss-Legendre quadrature, split in halves until the two
//! halves agree with the whole to `1e-12` of the running estimate (adaptive quadrature, e.g.
//! kurbo's `arclen` or Press et al., "Numerical Recipes", 3rd ed., 4.6). The leaves of that
//! subdivision form a table of cumulative lengths; [`ArcLength::param_at`] inverts it with a
//! safeguarded Newton iteration inside one leaf.
//!
//! Why no GLSL twin: an f32 quadrature would be less accurate than the 1e-4 L placement
//! asked of it near cusps, and nothing on the GPU needs lengths; the GPU evaluates the
//! curve at the parameters found here (`eval.comp`'s `EXPLICIT_T`).

use super::curve::CurveF64;
use super::kind::CurveInputs;
use glam::DVec3;

/// Gauss-Legendre nodes and weights on [-1, 1], 8 points (Abramowitz and Stegun, 25.4.30).
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Relative agreement at which a leaf stops splitting.
const TOLERANCE: f64 = 1e-12;
/// Deepest split of one segment (2^-40 of its parameter range).
const MAX_DEPTH: u32 = 40;
/// Most leaves of one curve: a bound on work for pathological input (non-finite speeds).
const MAX_LEAVES: usize = 1 << 20;

/// A curve's arc-length table: cumulative length at the boundaries of the quadrature's
/// leaves, ascending in t.
#[derive(Clone, Debug)]
pub struct ArcLength {
    curve: CurveF64,
    /// Per-axis scale of the space lengths are measured in ([`ArcLength::in_space`]).
    metric: DVec3,
    /// Leaf boundaries in t, from 0 to 1.
    t: Vec<f64>,
    /// Length from 0 to `t[i]`.
    s: Vec<f64>,
}

/// The speed `|q'(t)|` of the projected point, each axis scaled by `metric`.
pub fn speed(curve: &CurveF64, metric: DVec3, t: f64) -> f64 {
    let e = curve.evaluate(t);
    let (p, d, w, dw) = (e.p.truncate(), e.d1.truncate(), e.p.w, e.d1.w);
    (metric * (d * w - p * dw) / (w * w)).length()
}

fn gauss(curve: &CurveF64, metric: DVec3, a: f64, b: f64) -> f64 {
    let (m, h) = ((a + b) / 2.0, (b - a) / 2.0);
    h * GL8
        .iter()
        .map(|&(x, w)| w * speed(curve, metric, m + h * x))
        .sum::<f64>()
}

impl ArcLength {
    /// Lengths in world units.
    pub fn new(curve: &(impl CurveInputs + ?Sized)) -> ArcLength {
        ArcLength::in_space(curve, DVec3::ONE)
    }

    /// Lengths after scaling each axis of the projected point by `metric` (an orthographic
    /// view's world-to-pixel scale: lengths in output pixels, for dashes).
    pub fn in_space(curve: &(impl CurveInputs + ?Sized), metric: DVec3) -> ArcLength {
        let c = CurveF64::new(curve);
        let k = curve.segments();
        let mut table = Table {
            t: vec![0.0],
            s: vec![0.0],
        };
        for i in 0..k {
            let (a, b) = (f64::from(i) / f64::from(k), f64::from(i + 1) / f64::from(k));
            // Integrate strictly inside the segment: the speed may jump at its welds.
            let whole = gauss(&c, metric, a, b);
            split(&c, metric, [a, b], whole, 0, &mut table);
        }
        ArcLength {
            curve: c,
            metric,
            t: table.t,
            s: table.s,
        }
    }

    /// The whole length.
    pub fn total(&self) -> f64 {
        *self.s.last().expect("at least one leaf")
    }

    /// Length from 0 to `t` (clamped to [0, 1]).
    pub fn length_at(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, 1.0);
        let i = self
            .t
            .partition_point(|&x| x <= t)
            .clamp(1, self.t.len() - 1)
            - 1;
        self.s[i] + gauss(&self.curve, self.metric, self.t[i], t)
    }

    /// The parameter at arc length `s` (clamped to [0, total]): the smallest t with
    /// `length_at(t) = s` up to about 1e-12 of the leaf's length.
    pub fn param_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.total());
        // The leaf whose cumulative range holds s.
        let i = self
            .s
            .partition_point(|&x| x < s)
            .clamp(1, self.s.len() - 1)
            - 1;
        let (mut lo, mut hi) = (self.t[i], self.t[i + 1]);
        let target = s - self.s[i];
        let leaf = self.s[i + 1] - self.s[i];
        if leaf.is_nan() || leaf <= 0.0 {
            return lo;
        }
        // Newton on f(t) = length(t_i..t) - target, kept inside the bracket [lo, hi].
        let mut t = lo + (hi - lo) * (target / leaf);
        for _ in 0..60 {
            let f = gauss(&self.curve, self.metric, self.t[i], t) - target;
            if f.abs() <= 1e-14 * self.total().max(f64::MIN_POSITIVE) {
                break;
            }
            if f > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let v = speed(&self.curve, self.metric, t);
            let newton = t - f / v;
            t = if v > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                (lo + hi) / 2.0
            };
            if hi - lo <= f64::EPSILON * hi.abs() {
                break;
            }
        }
        t
    }

    /// `n` parameters at equal arc-length steps: `t_i` with `s(t_i) = i / (n - 1) L`.
    pub fn equal_steps(&self, n: u32) -> Vec<f64> {
        let total = self.total();
        (0..n)
            .map(|i| self.param_at(total * crate::geometry::cpu::curve::sample_param_f64(i, n)))
            .collect()
    }

    /// The boundary leaves' count (for tests of the work bound).
    pub fn leaves(&self) -> usize {
        self.t.len() - 1
    }
}

/// The table adaptive quadrature fills: leaf boundaries and cumulative lengths.
struct Table {
    t: Vec<f64>,
    s: Vec<f64>,
}

/// Adaptive quadrature of `[a, b]`, whose whole-interval estimate is `whole`: appends leaf
/// boundaries and cumulative lengths to `table`.
fn split(c: &CurveF64, metric: DVec3, [a, b]: [f64; 2], whole: f64, depth: u32, table: &mut Table) {
    let m = (a + b) / 2.0;
    let (l, r) = (gauss(c, metric, a, m), gauss(c, metric, m, b));
    let last = *table.s.last().expect("starts at 0");
    let scale = (last + whole.abs()).max(f64::MIN_POSITIVE);
    // Non-finite speeds (coordinates near f32's limit) cannot converge: take the estimate.
    let done = !(l + r).is_finite()
        || (l + r - whole).abs() <= TOLERANCE * scale
        || depth >= MAX_DEPTH
        || table.t.len() >= MAX_LEAVES;
    if done {
        let v = if (l + r).is_finite() { l + r } else { 0.0 };
        table.t.push(b);
        table.s.push(last + v);
    } else {
        split(c, metric, [a, m], l, depth + 1, table);
        split(c, metric, [m, b], r, depth + 1, table);
    }
}

/// The projected point `(x, y, z) / w` of a homogeneous one.
pub fn projected(p: glam::DVec4) -> DVec3 {
    p.truncate() / p.w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{random_curve, Rng};
    use crate::{Curve, CurveKind};
    use glam::Vec4;

    /// The independent reference: composite Simpson with 2^16 steps per segment, in f64.
    fn simpson(curve: &Curve, t1: f64) -> f64 {
        let c = CurveF64::new(curve);
        let k = curve.segments();
        let mut total = 0.0;
        for i in 0..k {
            let (a, b) = (f64::from(i) / f64::from(k), f64::from(i + 1) / f64::from(k));
            let b = b.min(t1);
            if b <= a {
                break;
            }
            let n = 1 << 16;
            let h = (b - a) / f64::from(n);
            // The end nodes a hair inside: at a weld t = b belongs to the next segment, whose
            // speed may differ.
            let mut acc = speed(&c, DVec3::ONE, a + 1e-13) + speed(&c, DVec3::ONE, b - 1e-13);
            for j in 1..n {
                acc += speed(&c, DVec3::ONE, a + h * f64::from(j))
                    * if j % 2 == 1 { 4.0 } else { 2.0 };
            }
            total += acc * h / 3.0;
        }
        total
    }

    fn v(x: f32, y: f32) -> Vec4 {
        Vec4::new(x, y, 0.0, 1.0)
    }

    /// Curves every kind, plus the hard cases: a cusp and a repeated weld.
    fn cases() -> Vec<(String, Curve)> {
        let mut rng = Rng::new(60);
        let mut out: Vec<(String, Curve)> = CurveKind::ALL
            .iter()
            .map(|&k| (k.name().to_string(), random_curve(&mut rng, k, 3)))
            .collect();
        let cusp = Curve::new(
            CurveKind::Cubic,
            vec![v(0., 0.), v(4., 4.), v(0., 4.), v(4., 0.)],
            vec![],
        )
        .unwrap();
        out.push(("cusp cubic".into(), cusp));
        let repeated = Curve::new(
            CurveKind::CatmullRom,
            vec![v(0., 0.), v(2., 1.), v(2., 1.), v(4., 0.)],
            vec![],
        )
        .unwrap()
        .with_alpha(0.5)
        .unwrap();
        out.push(("catmull-rom, repeated weld".into(), repeated));
        let zero = Curve::new(
            CurveKind::Hermite,
            vec![v(0., 0.), v(1., 1.), v(1., 1.), v(3., 0.)],
            vec![
                Vec4::new(1., 0., 0., 0.),
                Vec4::new(0., 1., 0., 0.),
                Vec4::ZERO,
                Vec4::new(1., 0., 0., 0.),
            ],
        )
        .unwrap();
        out.push(("hermite, zero-length segment".into(), zero));
        out
    }

    #[test]
    fn lengths_and_equal_steps_meet_the_bound() {
        let mut worst_len: f64 = 0.0;
        let mut worst_step: f64 = 0.0;
        for (name, curve) in cases() {
            let a = ArcLength::new(&curve);
            let reference = simpson(&curve, 1.0);
            let rel = (a.total() - reference).abs() / reference;
            worst_len = worst_len.max(rel);
            assert!(
                rel < 1e-9,
                "{name}: length {} vs {reference} ({rel:e})",
                a.total()
            );
            // Placement: |s(t_i) - i/(n-1) L| <= 1e-4 L, with s measured by the reference.
            let n = 33;
            for (i, t) in a.equal_steps(n).into_iter().enumerate() {
                let want = reference * i as f64 / f64::from(n - 1);
                let err = (simpson(&curve, t) - want).abs() / reference;
                worst_step = worst_step.max(err);
                assert!(
                    err <= 1e-4,
                    "{name}: step {i} at t = {t} is off by {err:e} L"
                );
            }
        }
        println!("worst length error {worst_len:e} relative, worst step {worst_step:e} L");
    }

    /// A quadratic's length in closed form (e.g. Bronshtein, integral of sqrt(a s^2 + b s + c)).
    #[test]
    fn quadratic_has_its_closed_form_length() {
        let c = Curve::new(
            CurveKind::Quadratic,
            vec![v(0., 0.), v(1., 2.), v(3., 0.)],
            vec![],
        )
        .unwrap();
        // P'(t) = 2 [(1-t)(B - A) + t(C - B)] = A0 + A1 t with A0 = (2, 4), A1 = (2, -8).
        let (a0, a1) = (glam::DVec2::new(2., 4.), glam::DVec2::new(2., -8.));
        let (qa, qb, qc) = (a1.dot(a1), 2.0 * a0.dot(a1), a0.dot(a0));
        let f = |t: f64| {
            let r = (qa * t * t + qb * t + qc).sqrt();
            let u = 2.0 * qa * t + qb;
            (u * r) / (4.0 * qa)
                + (4.0 * qa * qc - qb * qb) / (8.0 * qa.powf(1.5)) * (2.0 * qa.sqrt() * r + u).ln()
        };
        let exact = f(1.0) - f(0.0);
        let got = ArcLength::new(&c).total();
        assert!((got - exact).abs() < 1e-9 * exact, "{got} vs {exact}");
    }

    /// Negative control: uniform t on the cusp curve misses equal arc-length steps by far
    /// more than the bound, so the placement test above can fail.
    #[test]
    fn uniform_t_is_not_equal_arc_length() {
        let (_, cusp) = cases()
            .into_iter()
            .find(|(n, _)| n == "cusp cubic")
            .unwrap();
        let reference = simpson(&cusp, 1.0);
        let worst = (0..33)
            .map(|i| {
                let t = f64::from(i) / 32.0;
                (simpson(&cusp, t) - reference * t).abs() / reference
            })
            .fold(0.0, f64::max);
        assert!(worst > 1e-2, "{worst}");
    }

    /// Non-finite speeds end the subdivision instead of running without end.
    #[test]
    fn huge_coordinates_stay_bounded() {
        let big = f32::MAX / 2.0;
        let c = Curve::new(
            CurveKind::Cubic,
            vec![v(-big, 0.), v(big, big), v(-big, big), v(big, 0.)],
            vec![],
        )
        .unwrap();
        let a = ArcLength::new(&c);
        assert!(a.leaves() <= MAX_LEAVES);
        let _ = a.param_at(a.total() / 2.0);
    }
}
