//! A curve through ordered, possibly noisy points, within a tolerance of every point: what
//! `vkcurves fit` writes.
//!
//! **`bezier-spline`** is P. J. Schneider's algorithm ("An Algorithm for Automatically
//! Fitting Digitized Curves", Graphics Gems, 1990; `src/geometry/cubic_fit.rs`) with two changes:
//!
//! * **where pieces end**: instead of splitting a failed piece at its worst point, each piece
//!   is the longest run of points from where the last one ended that one cubic fits within
//!   the tolerance (found by doubling, then bisection, on the point count; each try starts
//!   from chord-length parameters, then, if that fails, from parameters uniform in the
//!   points' index). With feasibility monotone (a sub-run of a fitting run fits), this
//!   greedy reach gives the fewest pieces of an interval cover; exact samples of a
//!   k-segment cubic spline take at most 2k (about 1.2k to 1.4k measured);
//! * **tangents**: each piece after the first leaves along the direction the one before it
//!   arrived in, so the spline is G1 at every weld but corners; the direction a piece
//!   arrives in, and the first piece's start, are the fit's to choose (the least squares has
//!   three or four unknowns instead of Schneider's two). A closed curve without corners
//!   starts and ends along one tangent: a least-squares cubic's (in chord length) through
//!   the points within `4 T` of its start, across the closure.
//!
//! Corners are kept: a point whose turning angle between the chords to the first points `2 T`
//! away (straight-line distance: noise inflates chord lengths) exceeds the corner angle, is
//! not much less over `4 T` (a smooth bend turns more there), and is the largest within that
//! reach ends the pieces on both sides (a C0 weld, each side's tangent free). Each piece's
//! error is `|Q(u_i) - P_i|` at the points' Newton-refined parameters, at least each point's
//! distance to the curve, so every point is within the tolerance of the result (after its
//! rounding to f32, which keeps the handles at G1 welds collinear: a sine below 1e-7 where
//! handles are at least 0.5% of the coordinates' size, measured; `check`'s G1 test is 1e-6).
//!
//! **`catmull-rom`** (centripetal, alpha 0.5) places welds on a subset of the points: the
//! ends and the corners, then, round by round, each segment whose points are not all within
//! the tolerance gets its worst point as a new weld. It passes through its welds; it cannot
//! have corners, and closed it is only C0 where it closes (the kind reflects its ends).

use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::cubic_fit::{fit_cubic, newton, point, solve, Cubic, End};
use crate::geometry::curve::{Curve, CurveError, CurveKind};
use crate::limits::MAX_SEGMENTS;
use glam::{DVec2, Vec4};
use thiserror::Error;

/// Which kind of curve to fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitKind {
    /// A G1 composite cubic Bezier spline (C0 at corners).
    BezierSpline,
    /// A centripetal Catmull-Rom spline through a subset of the points.
    CatmullRom,
}

/// How to fit ([`fit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Largest distance from any point to the curve, in the points' units.
    pub tolerance: f64,
    /// The kind of curve.
    pub kind: FitKind,
    /// The points go round: the curve ends where it starts (smoothly, unless at a corner).
    pub closed: bool,
    /// A turning angle above this (degrees) is a corner.
    pub corner_angle: f64,
}

impl FitOptions {
    /// A bezier-spline, open, with [`default_tolerance`] of `points` and corners above 60
    /// degrees.
    pub fn for_points(points: &[DVec2]) -> FitOptions {
        FitOptions {
            tolerance: default_tolerance(points),
            kind: FitKind::BezierSpline,
            closed: false,
            corner_angle: 60.0,
        }
    }
}

/// What [`fit`] made.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The curve (f32 points, as a scene holds them).
    pub curve: Curve,
    /// The largest distance found from a point to the curve (an upper bound: at each point's
    /// refined parameter on its own segment), at most the tolerance.
    pub max_distance: f64,
    /// Indices of the points where corners were kept.
    pub corners: Vec<usize>,
}

/// Why points cannot be fitted.
#[derive(Debug, Error, PartialEq)]
pub enum FitError {
    /// Fewer than two distinct points.
    #[error("fitting needs at least 2 distinct points, got {0}")]
    TooFewPoints(usize),
    /// A coordinate is NaN or infinite.
    #[error("point {0} is not finite")]
    NotFinite(usize),
    /// A tolerance of 0, below f32's resolution of the points, or not finite.
    #[error(
        "the tolerance must be above 0 and above f32's resolution of the points ({min:e}), \
         got {got}"
    )]
    Tolerance {
        /// The tolerance asked for.
        got: f64,
        /// The smallest it may be.
        min: f64,
    },
    /// More segments than a spline may have.
    #[error(
        "the fit needs {0} segments, more than a spline's {MAX_SEGMENTS}: give a larger tolerance"
    )]
    TooManySegments(usize),
    /// The points rounded to f32 are not a valid curve.
    #[error("the fitted curve is not valid: {0}")]
    Curve(#[from] CurveError),
}

/// 0.5% of the diagonal of the points' bounding box (1 for a single point).
pub fn default_tolerance(points: &[DVec2]) -> f64 {
    let (lo, hi) = bbox(points);
    let d = (hi - lo).length();
    if d > 0.0 {
        0.005 * d
    } else {
        1.0
    }
}

fn bbox(points: &[DVec2]) -> (DVec2, DVec2) {
    points
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        })
}

/// The points of one fit: consecutive duplicates removed; closed, the first point repeated
/// at the end, and the sequence started at a corner if it has one.
struct Run {
    p: Vec<DVec2>,
    /// Chord length from the first point.
    s: Vec<f64>,
}

impl Run {
    fn new(p: Vec<DVec2>) -> Run {
        let mut s = vec![0.0; p.len()];
        for i in 1..p.len() {
            s[i] = s[i - 1] + p[i].distance(p[i - 1]);
        }
        Run { p, s }
    }

    /// The unit tangent at point `i` from a least-squares quadratic in chord length through
    /// the points within `reach` of it along the run, using only indices in `lo..=hi`
    /// (`wrap`: the run is closed and the window may cross its end).
    fn tangent(&self, i: usize, lo: usize, hi: usize, reach: f64, wrap: bool) -> DVec2 {
        let n = self.p.len();
        let total = self.s[n - 1];
        let mut window = vec![(0.0, self.p[i])];
        // Forward, then backward; at least two neighbours each way where there are any.
        for dir in [1i64, -1] {
            let mut j = i as i64;
            let mut taken = 0;
            loop {
                let next = j + dir;
                let (idx, offset) = if next < lo as i64 || next > hi as i64 {
                    if !wrap {
                        break;
                    }
                    // Closed: index n - 1 is point 0 again.
                    let m = (n - 1) as i64;
                    let w = next.rem_euclid(m);
                    let laps = (next - w).div_euclid(m);
                    (w as usize, laps as f64 * total)
                } else {
                    (next as usize, 0.0)
                };
                let s = self.s[idx] + offset - self.s[i];
                // (Reach is a straight-line distance: noise inflates chord lengths.)
                if self.p[idx].distance(self.p[i]) > reach && taken >= 2 {
                    break;
                }
                if s.abs() > 0.5 * total && wrap {
                    break;
                }
                window.push((s, self.p[idx]));
                taken += 1;
                j = next;
                if taken > n {
                    break;
                }
            }
        }
        quadratic_slope(&window).unwrap_or_else(|| {
            let (a, b) = (
                window.iter().min_by(|x, y| x.0.total_cmp(&y.0)).unwrap().1,
                window.iter().max_by(|x, y| x.0.total_cmp(&y.0)).unwrap().1,
            );
            (b - a).normalize_or_zero()
        })
    }
}

/// The unit direction at s = 0 of the least-squares polynomial `a + b s + c s^2 + d s^3`
/// through `(s, p)` (of lower degree where the points allow no more), or None.
fn quadratic_slope(w: &[(f64, DVec2)]) -> Option<DVec2> {
    let scale = w.iter().map(|x| x.0.abs()).fold(0.0, f64::max);
    if scale == 0.0 {
        return None;
    }
    let m = match w.len() {
        0..=2 => 2,
        3..=5 => 3,
        _ => 4,
    };
    let mut a = [[0.0f64; 4]; 4];
    let mut bx = [0.0f64; 4];
    let mut by = [0.0f64; 4];
    for &(s, p) in w {
        let s = s / scale;
        let pow = [1.0, s, s * s, s * s * s];
        for r in 0..m {
            for c in 0..m {
                a[r][c] += pow[r] * pow[c];
            }
            bx[r] += pow[r] * p.x;
            by[r] += pow[r] * p.y;
        }
    }
    let sol = solve(a, [bx, by], m)?;
    DVec2::new(sol[0][1], sol[1][1]).try_normalize()
}

/// The corners of a run: points whose turning angle between the chords to the first points
/// `reach` away (straight-line distance) exceeds `angle` (radians), is not much less than
/// over twice that reach, and is the largest within that reach. Closed runs are seen across
/// their end.
fn corners(run: &Run, reach: f64, angle: f64, closed: bool) -> Vec<usize> {
    let n = run.p.len();
    let last = if closed { n - 1 } else { n };
    // The first point at least `r` (straight-line distance: noise inflates chord lengths)
    // from point i going forward (`r` > 0) or back, or None past an open end. A closed
    // run's index n - 1 is point 0 again.
    let along = |i: usize, r: f64| -> Option<DVec2> {
        let step: i64 = if r > 0.0 { 1 } else { -1 };
        let m = (n - 1) as i64;
        let mut j = i as i64;
        for _ in 0..n {
            j += step;
            let k = if closed {
                j.rem_euclid(m) as usize
            } else if j < 0 || j >= n as i64 {
                return None;
            } else {
                j as usize
            };
            if run.p[k].distance(run.p[i]) >= r.abs() {
                return Some(run.p[k]);
            }
        }
        None
    };
    let turn_at = |i: usize, r: f64| match (along(i, -r), along(i, r)) {
        (Some(a), Some(b)) => {
            let (u, v) = (run.p[i] - a, b - run.p[i]);
            if u.length() == 0.0 || v.length() == 0.0 {
                0.0
            } else {
                (u.x * v.y - u.y * v.x).atan2(u.dot(v)).abs()
            }
        }
        _ => 0.0,
    };
    // A corner turns as much at twice the reach; a smooth bend (sampled coarsely, it can
    // look as sharp) turns more there.
    let turning: Vec<f64> = (0..last)
        .map(|i| {
            let t = turn_at(i, reach);
            if t > angle && t < 0.7 * turn_at(i, 2.0 * reach) {
                0.0
            } else {
                t
            }
        })
        .collect();
    let mut out = Vec::new();
    for i in 0..last {
        if turning[i] <= angle || (!closed && (i == 0 || i == n - 1)) {
            continue;
        }
        // The largest within reach (ties: the first).
        let mut is_max = true;
        for (j, &tj) in turning.iter().enumerate() {
            if j == i {
                continue;
            }
            let ds = run.p[j].distance(run.p[i]);
            if ds <= reach && (tj > turning[i] || (tj == turning[i] && j < i)) {
                is_max = false;
                break;
            }
        }
        if is_max {
            out.push(i);
        }
    }
    out
}

/// Chord-length parameters of the points strictly inside `a..e`, in (0, 1).
fn chord_params(run: &Run, a: usize, e: usize) -> Vec<f64> {
    let (s0, s1) = (run.s[a], run.s[e]);
    (a + 1..e).map(|i| (run.s[i] - s0) / (s1 - s0)).collect()
}

/// A fitted piece: its cubic, the index of its last point, and the refined parameters of
/// the points strictly inside.
type Piece = (Cubic, usize, Vec<f64>);

/// The cubic through points `a..=e` leaving along `ta` and arriving along `te` (None: the
/// fit's choice), if within `tolerance`.
fn try_piece(
    run: &Run,
    a: usize,
    e: usize,
    ta: Option<DVec2>,
    te: Option<DVec2>,
    tolerance: f64,
) -> Option<Piece> {
    let inner = &run.p[a + 1..e];
    let mut u = chord_params(run, a, e);
    let ends = [
        End {
            point: run.p[a],
            tangent: ta,
        },
        End {
            point: run.p[e],
            tangent: te,
        },
    ];
    let f = fit_cubic(inner, &mut u, ends, 64, tolerance);
    if f.error <= tolerance {
        return Some((f.cubic, e, u));
    }
    // Chord length misleads where the points bunch up (at a tight turn); the points' own
    // order, uniform in index, is the other usual guess (and exact for samples uniform in a
    // curve's parameter, as `--points-from` gives).
    let mut u: Vec<f64> = (1..e - a).map(|i| i as f64 / (e - a) as f64).collect();
    let f = fit_cubic(inner, &mut u, ends, 64, tolerance);
    (f.error <= tolerance).then_some((f.cubic, e, u))
}

/// The greedy longest pieces of points `lo..=hi`, leaving `lo` along `t_lo` and arriving at
/// `hi` along `t_hi` (None: free, as at an open end or a corner). Each piece after the
/// first leaves along the direction the one before it arrived in, so they meet G1.
fn fit_stretch(
    run: &Run,
    lo: usize,
    hi: usize,
    t_lo: Option<DVec2>,
    t_hi: Option<DVec2>,
    tolerance: f64,
) -> Vec<Piece> {
    let mut out = Vec::new();
    let (mut a, mut ta) = (lo, t_lo);
    while a < hi {
        let probe =
            |e: usize| try_piece(run, a, e, ta, if e == hi { t_hi } else { None }, tolerance);
        // Two points always fit (no point inside), as a straight cubic if need be.
        let mut good = probe(a + 1).unwrap_or_else(|| {
            let (p, q) = (run.p[a], run.p[a + 1]);
            let t0 = ta.unwrap_or((q - p).normalize_or_zero());
            let t1 = if a + 1 == hi { t_hi } else { None }.unwrap_or((q - p).normalize_or_zero());
            let l = p.distance(q) / 3.0;
            ([p, p + t0 * l, q - t1 * l, q], a + 1, Vec::new())
        });
        let mut bad = None;
        let mut span = 2;
        while good.1 < hi {
            let e = (a + span).min(hi);
            match probe(e) {
                Some(c) => {
                    good = c;
                    span *= 2;
                }
                None => {
                    bad = Some(e);
                    break;
                }
            }
        }
        if let Some(mut b) = bad {
            while b - good.1 > 1 {
                let mid = (good.1 + b) / 2;
                match probe(mid) {
                    Some(c) => good = c,
                    None => b = mid,
                }
            }
        }
        let c = good.0;
        ta = (c[3] - c[2]).try_normalize();
        a = good.1;
        out.push(good);
    }
    out
}

/// `x` moved by `k` steps of f32 precision (0 by subnormals; `x` itself where a step
/// would cross 0 or leave the finite numbers).
fn nudge(x: f32, k: i32) -> f32 {
    if x == 0.0 {
        return f32::from_bits(k.unsigned_abs()).copysign(k as f32);
    }
    let bits = i64::from(x.to_bits() & 0x7fff_ffff) + i64::from(k) * i64::from(x.signum() as i32);
    let y = f32::from_bits(bits.clamp(1, 0x7f7f_ffff) as u32).copysign(x);
    if y.is_finite() {
        y
    } else {
        x
    }
}

/// The handles `a` (before) and `b` (after) of weld `w`, rounded to f32 and nudged so that
/// `w - a` and `b - w` stay parallel in f32: rounding each on its own tilts them by up to
/// `ulp / |handle|`, which `check`'s G1 test (1e-6) would see. For each of the longer
/// handle's neighbours within 4 ulps, the shorter one is moved along the line through `w`
/// and it by up to 32 ulps of its larger coordinate, its other coordinate rounded to the
/// line: among those, some lie much nearer to it than an ulp. Handles move by at most 52
/// ulps.
pub(crate) fn round_g1(a: DVec2, w: Vec4, b: DVec2) -> (Vec4, Vec4) {
    let wd = DVec2::new(f64::from(w.x), f64::from(w.y));
    // The longer handle sets the direction (its rounding tilts it least); the shorter one
    // is placed on that line.
    let swap = (b - wd).length() > (a - wd).length();
    let (long, short) = if swap { (b, a) } else { (a, b) };
    let (rl, rs) = (long.as_vec2(), short.as_vec2());
    let sine = |u: DVec2, v: DVec2| (u.x * v.y - u.y * v.x).abs() / (u.length() * v.length());
    let f = |p: glam::Vec2| DVec2::new(f64::from(p.x), f64::from(p.y));
    let mut best = (sine(wd - f(rl), f(rs) - wd), rl, rs);
    for i in -4..=4 {
        for j in -4..=4 {
            let nl = glam::Vec2::new(nudge(rl.x, i), nudge(rl.y, j));
            let u = wd - f(nl);
            if u.length() == 0.0 {
                continue;
            }
            // Step along the short handle's coordinate in which the line moves most.
            let along_x = u.x.abs() >= u.y.abs();
            for k in -32..=32 {
                let ns = if along_x {
                    let x = nudge(rs.x, k);
                    let y = wd.y + (f64::from(x) - wd.x) * u.y / u.x;
                    glam::Vec2::new(x, y as f32)
                } else {
                    let y = nudge(rs.y, k);
                    let x = wd.x + (f64::from(y) - wd.y) * u.x / u.y;
                    glam::Vec2::new(x as f32, y)
                };
                let v = f(ns) - wd;
                // The short handle lies on the other side of the weld.
                let s = sine(u, v);
                if s < best.0 && u.dot(v) > 0.0 {
                    best = (s, nl, ns);
                }
            }
        }
    }
    let v = |p: glam::Vec2| Vec4::new(p.x, p.y, 0.0, 1.0);
    if swap {
        (v(best.2), v(best.1))
    } else {
        (v(best.1), v(best.2))
    }
}

/// The largest distance from the points of each group `(a, e)` strictly inside to its
/// segment, each from its parameter in `u` (or chord length) refined by Newton steps: at
/// least each point's distance to the curve. With the worst point's index.
fn distances(
    segments: &[Cubic],
    groups: &[(usize, usize)],
    u: Option<&[Vec<f64>]>,
    run: &Run,
) -> Vec<(f64, usize)> {
    segments
        .iter()
        .zip(groups)
        .enumerate()
        .map(|(j, (c, &(a, e)))| {
            let u0 = match u {
                Some(u) => u[j].clone(),
                None => chord_params(run, a, e),
            };
            let mut worst = (0.0, a);
            for (k, i) in (a + 1..e).enumerate() {
                let p = run.p[i];
                let mut u = u0[k];
                let mut d = point(c, u).distance(p);
                for _ in 0..6 {
                    u = newton(c, p, u);
                    d = d.min(point(c, u).distance(p));
                }
                if d > worst.0 {
                    worst = (d, i);
                }
            }
            worst
        })
        .collect()
}

/// A curve within `options.tolerance` of every point of `points` (ordered along it); see the
/// module documentation.
///
/// ```
/// use glam::DVec2;
/// use vkcurves::fit::{fit, FitOptions};
/// // 200 points on a half circle of radius 10.
/// let points: Vec<DVec2> = (0..200)
///     .map(|i| DVec2::from_angle(std::f64::consts::PI * f64::from(i) / 199.0) * 10.0)
///     .collect();
/// let options = FitOptions { tolerance: 0.01, ..FitOptions::for_points(&points) };
/// let f = fit(&points, &options)?;
/// assert_eq!(f.curve.kind(), vkcurves::CurveKind::BezierSpline);
/// assert!(f.max_distance <= 0.01);
/// assert_eq!(f.curve.segments(), 2); // a cubic holds a quarter circle within 2.7e-4 r
/// # Ok::<(), vkcurves::fit::FitError>(())
/// ```
pub fn fit(points: &[DVec2], options: &FitOptions) -> Result<Fit, FitError> {
    if let Some(i) = points.iter().position(|p| !p.is_finite()) {
        return Err(FitError::NotFinite(i));
    }
    let mut p: Vec<DVec2> = Vec::with_capacity(points.len() + 1);
    for &q in points {
        if p.last() != Some(&q) {
            p.push(q);
        }
    }
    if options.closed && p.len() > 1 && p[0] == p[p.len() - 1] {
        p.pop();
    }
    if p.len() < 2 {
        return Err(FitError::TooFewPoints(p.len()));
    }
    let (lo, hi) = bbox(&p);
    let magnitude = lo.abs().max(hi.abs()).max_element();
    // f32 rounding of the result moves points by up to half an ulp of the largest
    // coordinate, and the G1 nudges move handles by up to 52 (the curve by 4/9 of that):
    // the fit keeps that much in reserve.
    let reserve = 24.0 * magnitude * f64::from(f32::EPSILON);
    let t = options.tolerance;
    if !(t.is_finite() && t > 2.0 * reserve) {
        return Err(FitError::Tolerance {
            got: t,
            min: 2.0 * reserve,
        });
    }
    let inner_tolerance = t - reserve;
    let angle = options.corner_angle.to_radians();
    // Corners, and a closed run started at one.
    let probe = Run::new(if options.closed {
        let mut c = p.clone();
        c.push(p[0]);
        c
    } else {
        p.clone()
    });
    let found = corners(&probe, 2.0 * t, angle, options.closed);
    if options.closed {
        let start = found.first().copied().unwrap_or(0);
        p.rotate_left(start);
        p.push(p[0]);
    }
    let run = Run::new(p);
    let corner_idx: Vec<usize> = if options.closed {
        let start = found.first().copied().unwrap_or(0);
        let n = run.p.len() - 1;
        found.iter().map(|&c| (c + n - start) % n).collect()
    } else {
        found
    };
    match options.kind {
        FitKind::BezierSpline => fit_bezier(&run, &corner_idx, options.closed, t, inner_tolerance),
        FitKind::CatmullRom => fit_catmull_rom(&run, &corner_idx, inner_tolerance, t),
    }
}

fn fit_bezier(
    run: &Run,
    corners: &[usize],
    closed: bool,
    tolerance: f64,
    inner: f64,
) -> Result<Fit, FitError> {
    let n = run.p.len();
    let reach = 4.0 * tolerance;
    // Breaks: the ends (a closed run without corners: its start, smooth there) and corners.
    let mut breaks: Vec<usize> = std::iter::once(0)
        .chain(corners.iter().copied().filter(|&c| c != 0 && c != n - 1))
        .chain(std::iter::once(n - 1))
        .collect();
    breaks.dedup();
    let smooth_closure = closed && !corners.contains(&0);
    // A closed run without corners starts and ends along one tangent, estimated across its
    // closure; every other stretch's ends are the fit's to choose.
    let closure = smooth_closure.then(|| run.tangent(0, 0, n - 1, reach, true));
    let mut pieces: Vec<Piece> = Vec::new();
    let mut groups = Vec::new();
    for w in breaks.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let t_lo = if lo == 0 { closure } else { None };
        let t_hi = if hi == n - 1 { closure } else { None };
        // Each piece covers the points from its start weld to its end weld.
        let mut a = lo;
        for piece in fit_stretch(run, lo, hi, t_lo, t_hi, inner) {
            groups.push((a, piece.1));
            a = piece.1;
            pieces.push(piece);
        }
    }
    if pieces.len() > MAX_SEGMENTS {
        return Err(FitError::TooManySegments(pieces.len()));
    }
    // Round to f32; at G1 welds nudge the handles to stay collinear.
    let mut points: Vec<Vec4> = vec![Vec4::ZERO; 3 * pieces.len() + 1];
    let v = |p: DVec2| Vec4::new(p.x as f32, p.y as f32, 0.0, 1.0);
    for (j, (c, _, _)) in pieces.iter().enumerate() {
        for (k, &q) in c.iter().enumerate() {
            points[3 * j + k] = v(q);
        }
    }
    let weld_points: Vec<usize> = groups.iter().map(|g| g.0).skip(1).collect();
    for (j, &i) in weld_points.iter().enumerate() {
        if !corners.contains(&i) {
            let w = points[3 * (j + 1)];
            let (a, b) = round_g1(pieces[j].0[2], w, pieces[j + 1].0[1]);
            points[3 * (j + 1) - 1] = a;
            points[3 * (j + 1) + 1] = b;
        }
    }
    let m = pieces.len();
    if smooth_closure && m > 1 {
        let w = points[0];
        let (a, b) = round_g1(pieces[m - 1].0[2], w, pieces[0].0[1]);
        points[3 * m - 1] = a;
        points[1] = b;
        points[3 * m] = w;
    }
    let curve = Curve::new(CurveKind::BezierSpline, points, vec![])?;
    // The bound on the written (rounded) curve.
    let written: Vec<Cubic> = CurveF64::new(&curve)
        .bezier_segments()
        .into_iter()
        .map(|(_, p)| [0, 1, 2, 3].map(|k| p[k].truncate().truncate()))
        .collect();
    let params: Vec<Vec<f64>> = pieces.iter().map(|p| p.2.clone()).collect();
    let max_distance = distances(&written, &groups, Some(&params), run)
        .iter()
        .map(|d| d.0)
        .fold(0.0, f64::max);
    Ok(Fit {
        curve,
        max_distance,
        corners: corners.to_vec(),
    })
}

fn fit_catmull_rom(
    run: &Run,
    corners: &[usize],
    inner: f64,
    tolerance: f64,
) -> Result<Fit, FitError> {
    let n = run.p.len();
    let mut welds: Vec<usize> = std::iter::once(0)
        .chain(corners.iter().copied())
        .chain(std::iter::once(n - 1))
        .collect();
    welds.sort_unstable();
    welds.dedup();
    let v = |p: DVec2| Vec4::new(p.x as f32, p.y as f32, 0.0, 1.0);
    loop {
        if welds.len() - 1 > MAX_SEGMENTS {
            return Err(FitError::TooManySegments(welds.len() - 1));
        }
        let curve = Curve::new(
            CurveKind::CatmullRom,
            welds.iter().map(|&i| v(run.p[i])).collect(),
            vec![],
        )?
        .with_alpha(0.5)?;
        let segments: Vec<Cubic> = CurveF64::new(&curve)
            .bezier_segments()
            .into_iter()
            .map(|(_, p)| [0, 1, 2, 3].map(|k| p[k].truncate().truncate()))
            .collect();
        let groups: Vec<(usize, usize)> = welds.windows(2).map(|w| (w[0], w[1])).collect();
        let errors = distances(&segments, &groups, None, run);
        let max_distance = errors.iter().map(|e| e.0).fold(0.0, f64::max);
        let worse: Vec<usize> = errors.iter().filter(|e| e.0 > inner).map(|e| e.1).collect();
        if worse.is_empty() {
            debug_assert!(max_distance <= tolerance);
            return Ok(Fit {
                curve,
                max_distance,
                corners: corners.to_vec(),
            });
        }
        welds.extend(worse);
        welds.sort_unstable();
        welds.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangents_of_a_circle_and_a_corner() {
        let p: Vec<DVec2> = (0..=100)
            .map(|i| DVec2::from_angle(f64::from(i) * 0.01) * 5.0)
            .collect();
        let run = Run::new(p);
        for i in [0, 37, 100] {
            let t = run.tangent(i, 0, 100, 0.2, false);
            let want = DVec2::from_angle(i as f64 * 0.01 + std::f64::consts::FRAC_PI_2);
            assert!(t.distance(want) < 1e-5, "{i}: {t} vs {want}");
            // Negative control: the chord to the next point is off by half its angle.
            let chord = (run.p[(i + 1).min(100)] - run.p[i.min(99)]).normalize();
            assert!(chord.distance(want) > 1e-3);
        }
        // An L: one corner at its elbow, none on the arms.
        let mut l: Vec<DVec2> = (0..=50)
            .map(|i| DVec2::new(f64::from(i) * 0.1, 0.0))
            .collect();
        l.extend((1..=50).map(|i| DVec2::new(5.0, f64::from(i) * 0.1)));
        let run = Run::new(l);
        assert_eq!(corners(&run, 0.3, 60f64.to_radians(), false), vec![50]);
        assert_eq!(
            corners(&run, 0.3, 100f64.to_radians(), false),
            Vec::<usize>::new()
        );
    }

    #[test]
    fn g1_rounding_keeps_handles_parallel() {
        let mut rng = crate::geometry::cpu::testing::Rng::new(5);
        let (mut plain_worst, mut worst) = (0.0f64, 0.0f64);
        for _ in 0..200 {
            let w = DVec2::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0));
            let dir = DVec2::from_angle(rng.range(0.0, 6.3));
            // Handles at least 0.5% of the coordinates' magnitude (100).
            let a = w - dir * rng.range(0.5, 5.0);
            let b = w + dir * rng.range(0.5, 5.0);
            let wf = Vec4::new(w.x as f32, w.y as f32, 0.0, 1.0);
            let wd = DVec2::new(f64::from(wf.x), f64::from(wf.y));
            let sin = |a: DVec2, b: DVec2| {
                let (u, v) = (wd - a, b - wd);
                (u.x * v.y - u.y * v.x).abs() / (u.length() * v.length())
            };
            let (ra, rb) = round_g1(a, wf, b);
            let d = |p: Vec4| DVec2::new(f64::from(p.x), f64::from(p.y));
            worst = worst.max(sin(d(ra), d(rb)));
            // At most 4 and 32 ulps of each coordinate below 128 (2^-17 each).
            let ulp = 1.0 / 131072.0;
            assert!(
                d(ra).distance(a) < 52.0 * ulp && d(rb).distance(b) < 52.0 * ulp,
                "{} {} ulps; a {a} b {b} w {w}",
                d(ra).distance(a) / ulp,
                d(rb).distance(b) / ulp
            );
            // The negative control: rounding each alone.
            plain_worst = plain_worst.max(sin(a.as_vec2().as_dvec2(), b.as_vec2().as_dvec2()));
        }
        println!("largest sine: nudged {worst:e}, rounded alone {plain_worst:e}");
        assert!(worst < 1e-7, "{worst:e}");
        assert!(plain_worst > 1e-6, "{plain_worst:e}");
    }
}

#[cfg(test)]
mod curve_tests {
    use super::*;
    use crate::geometry::cpu::testing::{random_curve, Rng};
    use crate::testing::geometry::{dense, Grid};

    /// The largest distance from `points` to `curve`, by brute force: the curve sampled by
    /// its kind's own f64 evaluation 1/100 of `tolerance` apart, nearest sample through a
    /// grid (distances beyond 2 `tolerance` come back as 2 `tolerance`).
    fn farthest(points: &[DVec2], curve: &Curve, tolerance: f64) -> f64 {
        let c = CurveF64::new(curve);
        let f = |t: f64| {
            let p = c.evaluate(t).p;
            DVec2::new(p.x / p.w, p.y / p.w)
        };
        let grid = Grid::new(&dense(&f, [0.0, 1.0], tolerance / 100.0), 2.0 * tolerance);
        points.iter().map(|&p| grid.nearest(p)).fold(0.0, f64::max)
    }

    /// A random planar spline of `kind` and `k` segments, sampled at `m` points per
    /// segment in its global t (welds included).
    fn samples(rng: &mut Rng, kind: CurveKind, k: usize, m: usize) -> (Curve, Vec<DVec2>) {
        let c = random_curve(rng, kind, k);
        let flat = |v: &[Vec4], w: f32| v.iter().map(|p| Vec4::new(p.x, p.y, 0.0, w)).collect();
        let c = Curve::new(kind, flat(c.points(), 1.0), flat(c.velocities(), 0.0)).unwrap();
        let f = CurveF64::new(&c);
        let n = k * m;
        let pts = (0..=n)
            .map(|i| {
                let p = f.evaluate(i as f64 / n as f64).p;
                DVec2::new(p.x, p.y)
            })
            .collect();
        (c, pts)
    }

    /// Seeded noisy samples (noise up to a quarter of the tolerance) of random Hermite and
    /// B-splines: every point within the tolerance of the fitted bezier-spline and
    /// Catmull-Rom curves (brute force); the fit's own bound agrees; half the tolerance
    /// takes more segments. Negative control: the points moved by twice the tolerance are
    /// not within it.
    #[test]
    fn noisy_samples_are_within_the_tolerance() {
        let mut rng = Rng::new(31);
        for kind in [FitKind::BezierSpline, FitKind::CatmullRom] {
            let (mut segments, mut halved) = (0, 0);
            for case in 0..8 {
                let spline = if case % 2 == 0 {
                    CurveKind::Hermite
                } else {
                    CurveKind::BSpline
                };
                let (_, mut pts) = samples(&mut rng, spline, 2 + case % 3, 400);
                let t = default_tolerance(&pts);
                for p in &mut pts {
                    let r = 0.25 * t * rng.range(0.0, 1.0).sqrt();
                    *p += DVec2::from_angle(rng.range(0.0, std::f64::consts::TAU)) * r;
                }
                let options = FitOptions {
                    kind,
                    ..FitOptions::for_points(&pts)
                };
                let f = fit(&pts, &options).unwrap();
                let far = farthest(&pts, &f.curve, options.tolerance);
                assert!(
                    far <= options.tolerance * 1.01,
                    "{kind:?} case {case}: {far} > {}",
                    options.tolerance
                );
                assert!(
                    f.max_distance <= options.tolerance
                        && f.max_distance >= far - options.tolerance / 50.0
                );
                let moved: Vec<DVec2> = pts.iter().map(|p| *p + DVec2::new(2.0 * t, 0.0)).collect();
                assert!(farthest(&moved, &f.curve, options.tolerance) > options.tolerance);
                let half = FitOptions {
                    tolerance: options.tolerance / 2.0,
                    ..options
                };
                let h = fit(&pts, &half).unwrap();
                assert!(farthest(&pts, &h.curve, half.tolerance) <= half.tolerance * 1.01);
                segments += f.curve.segments();
                halved += h.curve.segments();
            }
            println!("{kind:?}: {segments} segments at T, {halved} at T/2");
            assert!(halved > segments, "{kind:?}: {halved} vs {segments}");
        }
    }

    /// A random planar composite Bezier spline of `k` segments whose welds are alternately
    /// smooth (collinear handles, G1) and sharp corners (the next handle turned by 90 to 150
    /// degrees).
    fn smooth_or_sharp(rng: &mut Rng, k: usize) -> Curve {
        let mut p: Vec<DVec2> = vec![DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0))];
        for j in 0..k {
            let w = p[3 * j];
            let out = if j == 0 {
                DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0))
            } else {
                let incoming = w - p[3 * j - 1];
                let turn = if j % 2 == 1 {
                    0.0
                } else {
                    rng.range(90f64, 150.0).to_radians()
                };
                w + DVec2::from_angle(turn).rotate(incoming).normalize() * rng.range(1.0, 6.0)
            };
            p.push(out);
            p.push(DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)));
            p.push(DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)));
        }
        let v = p
            .iter()
            .map(|q| Vec4::new(q.x as f32, q.y as f32, 0.0, 1.0))
            .collect();
        Curve::new(CurveKind::BezierSpline, v, vec![]).unwrap()
    }

    /// Exact samples of random k-segment splines (C1 Hermite, C2 B-splines, and composite
    /// Bezier splines whose welds are smooth or sharp corners) need at most 2k segments.
    #[test]
    fn exact_samples_need_at_most_2k_segments() {
        let mut rng = Rng::new(41);
        let mut report = Vec::new();
        for spline in [
            CurveKind::Hermite,
            CurveKind::BSpline,
            CurveKind::BezierSpline,
        ] {
            let mut total = (0, 0);
            for k in 1..=6 {
                for _ in 0..3 {
                    let mut source = Vec::new();
                    let pts = if spline == CurveKind::BezierSpline {
                        let c = smooth_or_sharp(&mut rng, k);
                        source = c.points().to_vec();
                        let f = CurveF64::new(&c);
                        (0..=100 * k)
                            .map(|i| {
                                let p = f.evaluate(i as f64 / (100 * k) as f64).p;
                                DVec2::new(p.x, p.y)
                            })
                            .collect()
                    } else {
                        samples(&mut rng, spline, k, 100).1
                    };
                    let options = FitOptions::for_points(&pts);
                    let f = fit(&pts, &options).unwrap();
                    let got = f.curve.segments() as usize;
                    assert!(
                        farthest(&pts, &f.curve, options.tolerance) <= options.tolerance * 1.01
                    );
                    assert!(
                        got <= 2 * k,
                        "{spline} with {k} segments took {got}, corners {:?} of {}: {source:?} -> {:?}",
                        f.corners,
                        pts.len(),
                        f.curve.points()
                    );
                    total = (total.0 + k, total.1 + got);
                }
            }
            report.push(format!(
                "{spline}: {} segments for {} spline segments",
                total.1, total.0
            ));
        }
        println!("{}", report.join("; "));
    }

    /// Corners are kept (C0 welds there, G1 elsewhere, as `check` classifies them); a
    /// closed circle closes G1; the corner angle decides.
    #[test]
    fn corners_and_closure() {
        use crate::geometry::check::{check, Continuity};
        // A square of side 10 traced by 400 points, then a rounded blob.
        let mut square = Vec::new();
        for side in 0..4 {
            let (a, b) = match side {
                0 => (DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0)),
                1 => (DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0)),
                2 => (DVec2::new(10.0, 10.0), DVec2::new(0.0, 10.0)),
                _ => (DVec2::new(0.0, 10.0), DVec2::new(0.0, 0.0)),
            };
            square.extend((0..100).map(|i| a.lerp(b, f64::from(i) / 100.0)));
        }
        let closed = FitOptions {
            closed: true,
            ..FitOptions::for_points(&square)
        };
        let f = fit(&square, &closed).unwrap();
        assert_eq!(f.corners.len(), 4);
        assert_eq!(f.curve.segments(), 4, "one line per side");
        let r = check(0, &f.curve);
        assert!(
            r.welds.iter().all(|w| w.continuity == Continuity::C0),
            "{:?}",
            r.welds
        );
        let first = f.curve.points()[0];
        assert_eq!(first, *f.curve.points().last().unwrap());
        // With corners only above 100 degrees, the square's 90 are rounded off instead.
        let rounded = fit(
            &square,
            &FitOptions {
                corner_angle: 100.0,
                ..closed
            },
        )
        .unwrap();
        assert!(rounded.corners.is_empty());
        assert!(farthest(&square, &rounded.curve, closed.tolerance) <= closed.tolerance * 1.01);
        assert!(check(0, &rounded.curve)
            .welds
            .iter()
            .all(|w| w.continuity >= Continuity::G1));

        let circle: Vec<DVec2> = (0..500)
            .map(|i| {
                DVec2::from_angle(f64::from(i) / 500.0 * std::f64::consts::TAU) * 3.0
                    + DVec2::new(100.0, -50.0)
            })
            .collect();
        let o = FitOptions {
            closed: true,
            ..FitOptions::for_points(&circle)
        };
        let f = fit(&circle, &o).unwrap();
        assert!(f.corners.is_empty());
        let pts = f.curve.points();
        assert_eq!(pts[0], *pts.last().unwrap());
        // The closure: the last handle, the start and the first handle in line.
        let d = |p: Vec4| DVec2::new(f64::from(p.x), f64::from(p.y));
        let (u, v) = (d(pts[0]) - d(pts[pts.len() - 2]), d(pts[1]) - d(pts[0]));
        assert!((u.x * v.y - u.y * v.x).abs() / (u.length() * v.length()) < 1e-6);
        assert!(check(0, &f.curve)
            .welds
            .iter()
            .all(|w| w.continuity >= Continuity::G1));
        // Open, the same points end apart (the last point is not the first).
        let open = fit(&circle, &FitOptions::for_points(&circle)).unwrap();
        let op = open.curve.points();
        assert_ne!(op[0], *op.last().unwrap());
    }

    /// 10,000 samples of the book's spline (fig. 4.16) 0.007 apart with noise of +-0.02
    /// (chord lengths four times the arc length): no false corners, a handful of G1
    /// segments, every point within the tolerance. (Chord-length reaches found corners at
    /// most points; straight-line reaches find none.)
    #[test]
    fn dense_noise_has_no_false_corners() {
        let scene = crate::Scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenes/fig-4-16-spline.toml"
        )))
        .unwrap();
        let c = CurveF64::new(&scene.curves[0].curve);
        let mut rng = Rng::new(3);
        let pts: Vec<DVec2> = (0..10_000)
            .map(|i| {
                let p = c.evaluate(f64::from(i) / 9999.0).p;
                DVec2::new(p.x + rng.range(-0.02, 0.02), p.y + rng.range(-0.02, 0.02))
            })
            .collect();
        let options = FitOptions::for_points(&pts);
        let f = fit(&pts, &options).unwrap();
        assert!(f.corners.is_empty(), "{} corners", f.corners.len());
        assert!(f.curve.segments() <= 12, "{} segments", f.curve.segments());
        assert!(farthest(&pts, &f.curve, options.tolerance) <= options.tolerance * 1.01);
        let report = crate::geometry::check::check(0, &f.curve);
        assert!(report
            .welds
            .iter()
            .all(|w| w.continuity >= crate::geometry::check::Continuity::G1));
        println!("10,000 noisy points: {} segments", f.curve.segments());
    }

    #[test]
    fn bad_input() {
        let one = [DVec2::new(1.0, 1.0); 5];
        assert_eq!(
            fit(&one, &FitOptions::for_points(&one)).unwrap_err(),
            FitError::TooFewPoints(1)
        );
        let nan = [DVec2::ZERO, DVec2::new(f64::NAN, 0.0)];
        assert_eq!(
            fit(&nan, &FitOptions::for_points(&[DVec2::ZERO])).unwrap_err(),
            FitError::NotFinite(1)
        );
        let two = [DVec2::ZERO, DVec2::new(1e6, 0.0)];
        let e = fit(
            &two,
            &FitOptions {
                tolerance: 1e-6,
                ..FitOptions::for_points(&two)
            },
        )
        .unwrap_err();
        assert!(matches!(e, FitError::Tolerance { .. }), "{e}");
    }
}
