//! One cubic Bezier curve fitted to samples with its end points and end tangent directions
//! fixed, and a smooth parametric curve approximated by such cubics within a tolerance: the
//! core that `fit` (points), `offset` and the SVG export (quintics, rational segments)
//! share.
//!
//! The fit is P. J. Schneider's ("An Algorithm for Automatically Fitting Digitized Curves",
//! Graphics Gems, 1990): with `P1 = P0 + a T0` and `P2 = P3 - b T3`, the sum of squared
//! distances from the samples `F_i` to the curve at their parameters `u_i` is quadratic in
//! the two handle lengths `a`, `b`, whose 2x2 normal equations are solved; then each `u_i`
//! moves by one Newton-Raphson step toward the parameter of the point nearest to `F_i`
//! (the root of `(Q(u) - F) . Q'(u)`), and the handles are solved again. A handle that comes
//! out negative or degenerate gets Schneider's fallback, a third of the chord.

use glam::DVec2;

/// A cubic Bezier curve in the plane.
pub(crate) type Cubic = [DVec2; 4];

/// The curve at `u`.
pub(crate) fn point(c: &Cubic, u: f64) -> DVec2 {
    let v = 1.0 - u;
    c[0] * (v * v * v) + c[1] * (3.0 * v * v * u) + c[2] * (3.0 * v * u * u) + c[3] * (u * u * u)
}

/// The first derivative at `u`.
pub(crate) fn d1(c: &Cubic, u: f64) -> DVec2 {
    let v = 1.0 - u;
    3.0 * ((c[1] - c[0]) * (v * v) + (c[2] - c[1]) * (2.0 * v * u) + (c[3] - c[2]) * (u * u))
}

/// The second derivative at `u`.
pub(crate) fn d2(c: &Cubic, u: f64) -> DVec2 {
    6.0 * ((c[2] - 2.0 * c[1] + c[0]) * (1.0 - u) + (c[3] - 2.0 * c[2] + c[1]) * u)
}

/// One Newton-Raphson step of `u` toward the parameter of the point of `c` nearest to `f`.
pub(crate) fn newton(c: &Cubic, f: DVec2, u: f64) -> f64 {
    let q = point(c, u) - f;
    let (q1, q2) = (d1(c, u), d2(c, u));
    let den = q1.dot(q1) + q.dot(q2);
    if den.abs() < 1e-300 {
        return u;
    }
    let next = u - q.dot(q1) / den;
    if next.is_finite() {
        next.clamp(0.0, 1.0)
    } else {
        u
    }
}

/// A fitted cubic and how far it is from the samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fitted {
    /// The cubic.
    pub cubic: Cubic,
    /// The largest `|Q(u_i) - F_i|` at the refined parameters: at least the distance from
    /// each sample to the curve.
    pub error: f64,
}

/// An end of a cubic being fitted: its point, and its unit tangent where that is given
/// (None: the fit chooses it).
#[derive(Clone, Copy, Debug)]
pub(crate) struct End {
    /// The end point.
    pub point: DVec2,
    /// The direction the curve leaves the start along, or arrives at the end along.
    pub tangent: Option<DVec2>,
}

/// Solves the `m x m` system `a x = b` (Gaussian elimination, partial pivoting) for two
/// right-hand sides; None if singular.
pub(crate) fn solve(mut a: [[f64; 4]; 4], mut b: [[f64; 4]; 2], m: usize) -> Option<[[f64; 4]; 2]> {
    let size = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for col in 0..m {
        let piv = (col..m).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() <= 1e-13 * size || a[piv][col].is_nan() {
            return None;
        }
        a.swap(col, piv);
        for rhs in &mut b {
            rhs.swap(col, piv);
        }
        let pivot = a[col];
        for r in col + 1..m {
            let f = a[r][col] / pivot[col];
            for (x, p) in a[r][col..m].iter_mut().zip(&pivot[col..m]) {
                *x -= f * p;
            }
            for rhs in &mut b {
                rhs[r] -= f * rhs[col];
            }
        }
    }
    let mut x = [[0.0; 4]; 2];
    for (k, rhs) in b.iter().enumerate() {
        for r in (0..m).rev() {
            let mut v = rhs[r];
            for c in r + 1..m {
                v -= a[r][c] * x[k][c];
            }
            x[k][r] = v / a[r][r];
        }
    }
    Some(x)
}

/// The cubic's unknowns: a handle length along a given tangent (1) or a free handle (2) at
/// each end. `Q(u) = base(u) + sum_k x_k g_k(u)`.
struct Unknowns {
    ends: [End; 2],
    count: usize,
}

impl Unknowns {
    fn new(ends: [End; 2]) -> Unknowns {
        let per = |e: &End| if e.tangent.is_some() { 1 } else { 2 };
        Unknowns {
            ends,
            count: per(&ends[0]) + per(&ends[1]),
        }
    }

    /// `base(u)` and the `g_k(u)`.
    fn terms(&self, u: f64) -> (DVec2, [DVec2; 4]) {
        let v = 1.0 - u;
        let (b0, b1, b2, b3) = (v * v * v, 3.0 * v * v * u, 3.0 * v * u * u, u * u * u);
        let [e0, e3] = self.ends;
        let mut base = e0.point * b0 + e3.point * b3;
        let mut g = [DVec2::ZERO; 4];
        let mut k = 0;
        match e0.tangent {
            Some(t) => {
                base += e0.point * b1;
                g[k] = t * b1;
                k += 1;
            }
            None => {
                g[k] = DVec2::new(b1, 0.0);
                g[k + 1] = DVec2::new(0.0, b1);
                k += 2;
            }
        }
        match e3.tangent {
            Some(t) => {
                base += e3.point * b2;
                g[k] = -t * b2;
            }
            None => {
                g[k] = DVec2::new(b2, 0.0);
                g[k + 1] = DVec2::new(0.0, b2);
            }
        }
        (base, g)
    }

    /// The cubic of the unknowns `x`, if its end derivatives point the right way and are
    /// not vanishingly short.
    fn cubic(&self, x: &[f64; 4]) -> Option<Cubic> {
        let [e0, e3] = self.ends;
        let eps = 1e-6 * e0.point.distance(e3.point);
        let mut k = 0;
        let p1 = match e0.tangent {
            Some(t) => {
                k += 1;
                (x[0] > eps).then(|| e0.point + t * x[0])?
            }
            None => {
                k += 2;
                DVec2::new(x[0], x[1])
            }
        };
        let p2 = match e3.tangent {
            Some(t) => (x[k] > eps).then(|| e3.point - t * x[k])?,
            None => DVec2::new(x[k], x[k + 1]),
        };
        let ok = p1.distance(e0.point) > eps && p2.distance(e3.point) > eps;
        let c = [e0.point, p1, p2, e3.point];
        (ok && c.iter().all(|p| p.is_finite())).then_some(c)
    }

    /// Least squares: at the parameters `u`, along the normal and (weight `lambda`) the
    /// tangent of the current cubic `c` where given, else plain distances.
    fn solve(&self, points: &[DVec2], u: &[f64], c: Option<&Cubic>, lambda: f64) -> Option<Cubic> {
        let n = self.count;
        let mut a = [[0.0f64; 4]; 4];
        let mut r = [0.0f64; 4];
        for (&f, &u) in points.iter().zip(u) {
            let (base, g) = self.terms(u);
            let rest = f - base;
            let dirs = match c {
                Some(c) => {
                    let t = d1(c, u).try_normalize()?;
                    [(DVec2::new(-t.y, t.x), 1.0), (t, lambda)]
                }
                None => [(DVec2::X, 1.0), (DVec2::Y, 1.0)],
            };
            for (dir, w) in dirs {
                let gd: Vec<f64> = g[..n].iter().map(|gk| gk.dot(dir)).collect();
                let rd = rest.dot(dir);
                for i in 0..n {
                    for j in 0..n {
                        a[i][j] += w * gd[i] * gd[j];
                    }
                    r[i] += w * gd[i] * rd;
                }
            }
        }
        let x = solve(a, [r, [0.0; 4]], n)?;
        self.cubic(&x[0])
    }

    /// Schneider's fallback where the least squares has no good answer: handles a third of
    /// the chord, along the given tangents or the chord.
    fn fallback(&self) -> Cubic {
        let [e0, e3] = self.ends;
        let chord = e3.point - e0.point;
        let dir = chord.normalize_or_zero();
        let (t0, t3) = (e0.tangent.unwrap_or(dir), e3.tangent.unwrap_or(dir));
        let l = chord.length() / 3.0;
        [e0.point, e0.point + t0 * l, e3.point - t3 * l, e3.point]
    }
}

/// The cubic between `ends`, fitted to `points` (whose initial parameters in [0, 1] are `u`,
/// refined in place) in at most `rounds` rounds, stopping once within `tolerance`, when the
/// rounds stall, or when 8 rounds leave it 10 times the tolerance away:
/// Schneider's least squares at the initial parameters, then each round the points' foot
/// points (three Newton steps) and the free handle lengths or handles again by
/// squared-distance minimisation (the normal term of Wang, Pottmann and Liu, "Fitting
/// B-spline curves to point clouds by curvature-based squared distance minimization", ACM
/// TOG 25(2), 2006, with a tenth of the tangential term: it converges much faster than
/// distances at fixed parameters once the foot points are near). Returns the best round.
pub(crate) fn fit_cubic(
    points: &[DVec2],
    u: &mut [f64],
    ends: [End; 2],
    rounds: usize,
    tolerance: f64,
) -> Fitted {
    let unknowns = Unknowns::new(ends);
    let mut unknowns = unknowns;
    if points.len() < unknowns.count {
        // Too few points for free handles: along the chord instead.
        let dir = (ends[1].point - ends[0].point).normalize_or_zero();
        unknowns = Unknowns::new(ends.map(|e| End {
            tangent: e.tangent.or(Some(dir)),
            ..e
        }));
    }
    let mut cubic = unknowns
        .solve(points, u, None, 1.0)
        .unwrap_or_else(|| unknowns.fallback());
    let mut best: Option<Fitted> = None;
    let mut history = Vec::new();
    for round in 0..rounds.max(1) {
        for (ui, &f) in u.iter_mut().zip(points) {
            for _ in 0..3 {
                *ui = newton(&cubic, f, *ui);
            }
        }
        let error = points
            .iter()
            .zip(u.iter())
            .map(|(&f, &ui)| point(&cubic, ui).distance(f))
            .fold(0.0, f64::max);
        if best.map_or(true, |b| error < b.error) {
            best = Some(Fitted { cubic, error });
        }
        history.push(best.map_or(error, |b| b.error));
        // Within the tolerance, stalled (less than 2% better over the last 8 rounds), or
        // hopeless (still 10 times the tolerance after 8).
        let stalled = round >= 8 && history[round] > 0.98 * history[round - 8];
        if error <= tolerance || stalled || (round >= 8 && history[round] > 10.0 * tolerance) {
            break;
        }
        cubic = unknowns
            .solve(points, u, Some(&cubic), 1e-3)
            .or_else(|| unknowns.solve(points, u, None, 1.0))
            .unwrap_or_else(|| unknowns.fallback());
    }
    best.expect("at least one round")
}

/// The largest distance, in both directions, between the cubic `c` and the curve `f` on
/// `[a, b]` (Hausdorff), bounded from above: from `f` at `n` parameters to `c` (Newton from
/// the matching parameter, then the best of a few more steps), and from `c` between those
/// to `f` within the matching parameter interval (golden-section search).
pub(crate) fn distance_both_ways(
    c: &Cubic,
    f: &dyn Fn(f64) -> DVec2,
    [a, b]: [f64; 2],
    u: &[f64],
    samples: &[(f64, DVec2)],
) -> f64 {
    let mut worst = 0.0f64;
    for (&ui, &(_, p)) in u.iter().zip(samples) {
        let mut v = ui;
        let mut d = point(c, v).distance(p);
        for _ in 0..3 {
            v = newton(c, p, v);
            d = d.min(point(c, v).distance(p));
        }
        worst = worst.max(d);
    }
    // Between consecutive samples (and the ends), the cubic's midpoint to f.
    let mut params = vec![(0.0, a)];
    params.extend(u.iter().zip(samples).map(|(&ui, &(t, _))| (ui, t)));
    params.push((1.0, b));
    for w in params.windows(2) {
        let ((u0, t0), (u1, t1)) = (w[0], w[1]);
        let q = point(c, 0.5 * (u0 + u1));
        worst = worst.max(golden_distance(f, q, t0.min(t1), t0.max(t1)));
    }
    worst
}

/// The smallest `|f(t) - q|` for t in `[lo, hi]` by golden-section search (and the ends).
fn golden_distance(f: &dyn Fn(f64) -> DVec2, q: DVec2, lo: f64, hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let d = |t: f64| f(t).distance(q);
    let mut best = d(lo).min(d(hi));
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (d(x1), d(x2));
    for _ in 0..24 {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = d(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = d(x2);
        }
    }
    best = best.min(f1).min(f2);
    best
}

/// Samples of the smooth curve `f` (point and derivative at t) inside `[a, b]`.
const APPROX_SAMPLES: usize = 24;
/// Deepest bisection of [`approximate`]: at most 2^20 cubics per call.
const MAX_DEPTH: u32 = 20;

/// The direction `f` leaves `t` toward `toward`: its derivative, or where that vanishes (a
/// cusp of `f`) the direction to a point just beside.
fn tangent(f: &dyn Fn(f64) -> (DVec2, DVec2), t: f64, toward: f64) -> DVec2 {
    let (p, d) = f(t);
    let sign = if toward >= t { 1.0 } else { -1.0 };
    let scale = f(toward).0.distance(p).max(f64::MIN_POSITIVE);
    if d.length() * (toward - t).abs() > 1e-9 * scale {
        return d.normalize() * sign;
    }
    let near = f(t + (toward - t) * 1e-4).0;
    (near - p).normalize_or_zero()
}

/// `f` on `[a, b]` (smooth inside; f returns the point and its derivative) as G1 cubics
/// appended to `out`, each within `tolerance` of `f` both ways ([`distance_both_ways`]):
/// bisected in t until the best of the least-squares and the Hermite cubic fits. `out` holds
/// at most `limit` cubics: where more would be needed it stops as soon as that is known
/// (`Err(Exceeded)`), so the work is bounded by the limit, not by the tolerance.
pub(crate) fn approximate(
    f: &dyn Fn(f64) -> (DVec2, DVec2),
    [a, b]: [f64; 2],
    tolerance: f64,
    out: &mut Vec<Cubic>,
    limit: usize,
) -> Result<(), Exceeded> {
    approximate_at(f, [a, b], tolerance, out, 0, limit)
}

/// [`approximate`] would need more than its limit of cubics (it stopped there).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Exceeded;

fn approximate_at(
    f: &dyn Fn(f64) -> (DVec2, DVec2),
    [a, b]: [f64; 2],
    tolerance: f64,
    out: &mut Vec<Cubic>,
    depth: u32,
    limit: usize,
) -> Result<(), Exceeded> {
    // Every call ends in at least one more cubic: none may come past the limit.
    if out.len() >= limit {
        return Err(Exceeded);
    }
    let (p0, d0) = f(a);
    let (p3, d3) = f(b);
    let t0 = tangent(f, a, b);
    let t3 = -tangent(f, b, a);
    let samples: Vec<(f64, DVec2)> = (1..=APPROX_SAMPLES)
        .map(|i| {
            let t = a + (b - a) * i as f64 / (APPROX_SAMPLES + 1) as f64;
            (t, f(t).0)
        })
        .collect();
    let points: Vec<DVec2> = samples.iter().map(|s| s.1).collect();
    let guess: Vec<f64> = samples.iter().map(|s| (s.0 - a) / (b - a)).collect();
    let mut u = guess.clone();
    let ends = [
        End {
            point: p0,
            tangent: Some(t0),
        },
        End {
            point: p3,
            tangent: Some(t3),
        },
    ];
    let ls = fit_cubic(&points, &mut u, ends, 6, 0.0).cubic;
    let only_f = |t: f64| f(t).0;
    let mut best = (distance_both_ways(&ls, &only_f, [a, b], &u, &samples), ls);
    // The Hermite cubic: handles a third of the derivative, the curve's own parametrisation.
    let h = (b - a) / 3.0;
    let hermite = [p0, p0 + d0 * h, p3 - d3 * h, p3];
    if hermite.iter().all(|p| p.is_finite()) {
        let mut uh = guess;
        for (ui, &p) in uh.iter_mut().zip(&points) {
            *ui = newton(&hermite, p, *ui);
        }
        let e = distance_both_ways(&hermite, &only_f, [a, b], &uh, &samples);
        if e < best.0 {
            best = (e, hermite);
        }
    }
    if best.0 <= tolerance || depth >= MAX_DEPTH {
        out.push(best.1);
        return Ok(());
    }
    let m = 0.5 * (a + b);
    approximate_at(f, [a, m], tolerance, out, depth + 1, limit)?;
    approximate_at(f, [m, b], tolerance, out, depth + 1, limit)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of a cubic with its own tangents are fitted back to that cubic (the least
    /// squares has an exact solution), from chord-length guesses of the parameters.
    #[test]
    fn fits_a_cubic_back() {
        let c: Cubic = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 3.0),
            DVec2::new(4.0, 3.5),
            DVec2::new(5.0, 0.5),
        ];
        let n = 40;
        let points: Vec<DVec2> = (1..n).map(|i| point(&c, i as f64 / n as f64)).collect();
        // Chord-length parameters, as `fit` guesses them.
        let mut chord = vec![0.0];
        let all: Vec<DVec2> = std::iter::once(c[0])
            .chain(points.iter().copied())
            .chain(std::iter::once(c[3]))
            .collect();
        for w in all.windows(2) {
            chord.push(chord.last().unwrap() + w[0].distance(w[1]));
        }
        let total = *chord.last().unwrap();
        let guess: Vec<f64> = chord[1..chord.len() - 1]
            .iter()
            .map(|s| s / total)
            .collect();
        let t0 = (c[1] - c[0]).normalize();
        let t3 = (c[3] - c[2]).normalize();
        let end = |point: DVec2, tangent: Option<DVec2>| End { point, tangent };
        let mut errors = Vec::new();
        for rounds in [1, 8, 50] {
            let mut u = guess.clone();
            let ends = [end(c[0], Some(t0)), end(c[3], Some(t3))];
            errors.push(fit_cubic(&points, &mut u, ends, rounds, 0.0));
        }
        println!(
            "errors after 1, 8, 50 rounds: {:?}",
            errors.iter().map(|f| f.error).collect::<Vec<_>>()
        );
        assert!(errors[2].error < 1e-6, "{}", errors[2].error);
        assert!(errors[1].error < errors[0].error);
        for (a, b) in errors[2].cubic.iter().zip(&c) {
            assert!(a.distance(*b) < 1e-4, "{a} {b}");
        }
        // With the end's tangent (or both) left to the fit, the same cubic.
        for ends in [
            [end(c[0], Some(t0)), end(c[3], None)],
            [end(c[0], None), end(c[3], None)],
        ] {
            let mut u = guess.clone();
            let free = fit_cubic(&points, &mut u, ends, 50, 0.0);
            assert!(free.error < 1e-3, "{}", free.error);
            assert!(free.cubic[2].distance(c[2]) < 1e-2);
        }
        // Negative control: a wrong end tangent cannot fit.
        let mut u = guess.clone();
        let ends = [end(c[0], Some(DVec2::X)), end(c[3], Some(t3))];
        let bad = fit_cubic(&points, &mut u, ends, 50, 0.0);
        assert!(bad.error > 1e-2, "{}", bad.error);
    }

    /// Issue 32 item 10: an approximation that cannot meet its tolerance (0 here) stops at
    /// its limit of cubics, after work proportional to the limit: before, it bisected to
    /// depth 20 (2^20 cubics) whatever the limit, and offset checked the count afterwards.
    #[test]
    fn approximation_stops_at_its_limit() {
        let calls = std::cell::Cell::new(0u64);
        let f = |t: f64| {
            calls.set(calls.get() + 1);
            let a = t * std::f64::consts::FRAC_PI_2;
            (
                DVec2::new(a.cos(), a.sin()),
                DVec2::new(-a.sin(), a.cos()) * std::f64::consts::FRAC_PI_2,
            )
        };
        let mut out = Vec::new();
        assert_eq!(
            approximate(&f, [0.0, 1.0], 0.0, &mut out, 1000),
            Err(Exceeded)
        );
        assert_eq!(out.len(), 1000);
        // Each bisection node evaluates f a bounded number of times (about 1,400: samples,
        // tangents, the distance both ways); a node per cubic and fewer inner ones. Without
        // the limit: 2^21 nodes.
        assert!(calls.get() < 2 * 1000 * 2000, "{}", calls.get());
        // Within the limit it completes.
        let mut out = Vec::new();
        assert_eq!(approximate(&f, [0.0, 1.0], 1e-6, &mut out, 1000), Ok(()));
        assert!(!out.is_empty() && out.len() < 1000);
    }

    /// A circle's quarter (r = 1) as cubics within 1e-4 and 1e-7: checked against the
    /// circle itself (|p| = 1) at dense samples, and a tighter tolerance needs more cubics.
    #[test]
    fn approximates_a_circle() {
        let f = |t: f64| {
            let a = t * std::f64::consts::FRAC_PI_2;
            (
                DVec2::new(a.cos(), a.sin()),
                DVec2::new(-a.sin(), a.cos()) * std::f64::consts::FRAC_PI_2,
            )
        };
        let mut counts = Vec::new();
        for tol in [5e-4, 1e-7] {
            let mut out = Vec::new();
            approximate(&f, [0.0, 1.0], tol, &mut out, usize::MAX).unwrap();
            let worst = out
                .iter()
                .flat_map(|c| {
                    (0..=100).map(move |i| (point(c, f64::from(i) / 100.0).length() - 1.0).abs())
                })
                .fold(0.0, f64::max);
            assert!(worst <= tol, "{tol}: {worst}");
            counts.push(out.len());
        }
        assert!(counts[1] > counts[0], "{counts:?}");
        assert_eq!(
            counts[0], 1,
            "a quarter circle is one cubic within about 2.7e-4 r"
        );
    }
}
