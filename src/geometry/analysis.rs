//! Curve analysis on the projected curve `q = (x, y, z) / w` in f64, world units, the global
//! `t` that `eval` uses: signed curvature, the parameters where `x'` or `y'` vanish (extrema),
//! inflections, the largest curvature, and the point nearest to a given one. `check` reports
//! them; the math is standard (e.g. do Carmo, "Differential Geometry of Curves and
//! Surfaces", 1.5: the signed curvature of a plane curve is `(x'y'' - y'x'') / |q'|^3`).
//!
//! Each segment is taken in its Bezier form ([`CurveF64::bezier_segments`]) and evaluated by
//! de Casteljau, so every kind is handled alike. Sign changes are searched along the whole
//! curve, welds included, on a grid of 128 steps per segment (`bezier::GRID`) and refined by
//! bisection; values within a noise bound relative to the point's own derivatives are zero,
//! and a zero counts only with opposite signs on its two sides. Minima are found by
//! golden-section search. The grid is the bound of what is found: two roots closer than a
//! grid step apart with the same sign on both sides of the pair are not seen.

use crate::geometry::bezier::{at, minima, sign_changes, Segments, Signed, TOLERANCE};
use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::curve::Curve;
use glam::{DVec2, DVec3, DVec4};
use serde::Serialize;

/// The parameters where the projected `x'` and `y'` vanish, in the global t: the extrema of
/// each coordinate, where the tight bounding box touches the curve.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Extrema {
    /// Where `dx/dt` changes sign.
    pub x: Vec<f64>,
    /// Where `dy/dt` changes sign.
    pub y: Vec<f64>,
}

/// The largest `|curvature|` over a curve and where ([`max_curvature`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MaxCurvature {
    /// `|kappa|`, 1 / world units.
    pub max_abs: f64,
    /// Its global parameter.
    pub t: f64,
}

/// The point of a curve nearest to a query ([`nearest`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Nearest {
    /// Its global parameter.
    pub t: f64,
    /// The point (x, y) on the projected curve.
    pub point: [f64; 2],
    /// Its distance to the query.
    pub distance: f64,
}

/// Signed curvature of the projected curve in the x-y plane: positive where it turns
/// counter-clockwise (y up). NaN where `q' = 0` (a cusp).
///
/// ```
/// use glam::Vec4;
/// // The parabola y = x^2 as a quadratic Bezier: curvature 2 at its vertex.
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// let parabola = vkcurves::Curve::new(vkcurves::CurveKind::Quadratic, vec![p(-1.0, 1.0), p(0.0, -1.0), p(1.0, 1.0)], vec![])?;
/// assert!((vkcurves::analysis::curvature(&parabola, 0.5) - 2.0).abs() < 1e-12);
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn curvature(curve: &Curve, t: f64) -> f64 {
    let s = Segments::new(curve);
    let (i, u) = s.local(t);
    kappa(s.at(i, u))
}

fn cross(d: &[DVec3; 3]) -> f64 {
    d[1].x * d[2].y - d[1].y * d[2].x
}

fn kappa(d: [DVec3; 3]) -> f64 {
    let speed = d[1].truncate().length();
    if speed == 0.0 {
        return f64::NAN;
    }
    cross(&d) / (speed * speed * speed)
}

/// The projected curve's local frame at one parameter: point, unit tangent (the direction of
/// travel), the left normal, and the signed curvature (so the centre of the osculating circle
/// is `point + normal / curvature`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    /// The global parameter.
    pub t: f64,
    /// The point `(x, y) / w`.
    pub point: DVec2,
    /// The unit tangent.
    pub tangent: DVec2,
    /// The tangent turned a quarter counter-clockwise.
    pub normal: DVec2,
    /// The signed curvature (positive turning towards `normal`).
    pub curvature: f64,
}

impl LocalFrame {
    fn from_derivatives(t: f64, d: [DVec3; 3]) -> Option<LocalFrame> {
        let speed = d[1].truncate().length();
        if !(speed > 0.0 && speed.is_finite()) {
            return None;
        }
        let tangent = d[1].truncate() / speed;
        Some(LocalFrame {
            t,
            point: d[0].truncate(),
            tangent,
            normal: tangent.perp(),
            curvature: kappa(d),
        })
    }
}

/// The local frame at global `t`; None where the curve stands still (`q' = 0`, a cusp).
///
/// ```
/// use glam::{DVec2, Vec4};
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// // y = 1 - x^2 over [-1, 1]: at its top the normal points up, the curve turns clockwise.
/// let arch = vkcurves::Curve::new(vkcurves::CurveKind::Quadratic, vec![p(-1.0, 0.0), p(0.0, 2.0), p(1.0, 0.0)], vec![])?;
/// let f = vkcurves::analysis::local_frame(&arch, 0.5).unwrap();
/// assert_eq!((f.point, f.tangent, f.normal), (DVec2::new(0.0, 1.0), DVec2::X, DVec2::Y));
/// assert!((f.curvature + 2.0).abs() < 1e-12); // radius 1/2, centre below
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn local_frame(curve: &Curve, t: f64) -> Option<LocalFrame> {
    let s = Segments::new(curve);
    let (i, u) = s.local(t);
    LocalFrame::from_derivatives(t, s.at(i, u))
}

/// Per segment, the local frames at `per_segment` (at least 2) evenly spaced points from its
/// start to its end: both sides of every weld, so a curvature jump there shows (None where
/// the curve stands still).
pub fn segment_frames(curve: &Curve, per_segment: usize) -> Vec<Vec<Option<LocalFrame>>> {
    let s = Segments::new(curve);
    let m = per_segment.max(2);
    (0..s.segments.len())
        .map(|i| {
            (0..m)
                .map(|j| {
                    let u = j as f64 / (m - 1) as f64;
                    LocalFrame::from_derivatives(s.global(i, u), s.at(i, u))
                })
                .collect()
        })
        .collect()
}

/// The tight bounding box `[x0, y0, x1, y1]` of the projected curve, the one every part uses
/// (`check`, `view = "auto"`, the bbox overlay): the segment ends plus every point inside a
/// segment where `x'` or `y'` changes sign. A segment whose Bezier points all lie within
/// the box of its two ends (the curve stays in its points' hull) needs no search.
pub fn bounding_box(curve: &Curve) -> [f64; 4] {
    let segments = CurveF64::new(curve).bezier_segments();
    let k = segments.len() as f64;
    let mut bbox = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut grow = |q: DVec3| {
        bbox[0] = bbox[0].min(q.x);
        bbox[1] = bbox[1].min(q.y);
        bbox[2] = bbox[2].max(q.x);
        bbox[3] = bbox[3].max(q.y);
    };
    for (_, seg) in &segments {
        let (a, b) = (at(seg, 0.0, k)[0], at(seg, 1.0, k)[0]);
        grow(a);
        grow(b);
        let (lo, hi) = (a.min(b), a.max(b));
        let inside = seg.iter().all(|p| {
            let q = p.truncate() / p.w;
            q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y
        });
        if inside {
            continue;
        }
        for axis in 0..2 {
            let d = |_: usize, s: f64| Signed {
                value: at(seg, s, k)[1][axis],
                noise: 0.0,
            };
            for s in sign_changes(1, d) {
                grow(at(seg, s, k)[0]);
            }
        }
    }
    bbox
}

/// Noise bounds of the searches, relative to each point's own derivatives and its segment's
/// coordinates (so the same answer at every scale): a derivative component within `1e-12`
/// of the speed (plus the rounding of the derivative, [`Segments::rounding`]) is an
/// axis-aligned tangent; a cross product within `1e-6` of `|q'| |q''|` (the angle between
/// them, below the f32 resolution of the points: control points collinear but for their
/// rounding to f32), plus `|q'|` times the rounding of `q''`, a straight piece.
const AXIS_NOISE: f64 = 1e-12;
const STRAIGHT_NOISE: f64 = 1e-6;

/// Where `dx/dt` and `dy/dt` change sign along the whole curve, sorted
/// (`bezier::sign_changes`): inside segments, and at
/// a weld whose two sides have opposite signs. A derivative that is zero all along a straight
/// or axis-aligned piece has no extrema, nor does one that touches zero without changing
/// sign; a component within `1e-12` of the speed counts as zero.
///
/// ```
/// use glam::Vec4;
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// let flat = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 1.0), p(3.0, 1.0)], vec![])?;
/// assert_eq!(vkcurves::analysis::extrema(&flat), Default::default());
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn extrema(curve: &Curve) -> Extrema {
    let s = Segments::new(curve);
    let search = |axis: usize| {
        sign_changes(s.segments.len(), |i, u| {
            let d = s.at(i, u)[1];
            Signed {
                value: d[axis],
                noise: AXIS_NOISE * d.truncate().length() + s.rounding(i, 1),
            }
        })
    };
    Extrema {
        x: search(0),
        y: search(1),
    }
}

/// Where the signed curvature changes sign along the whole curve, sorted: sign changes of
/// `x'y'' - y'x''` inside segments and across welds. A straight piece (the cross product
/// within `1e-6` of `|q'| |q''|`) has no sign; a curvature that reaches zero without
/// changing sign (at an end, or touching) is no inflection. None for lines and quadratics
/// (their curvature keeps its sign).
///
/// ```
/// use glam::Vec4;
/// // An S-shaped cubic turns left, then right: one inflection, at t = 0.5 by symmetry.
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// let s = vkcurves::Curve::new(vkcurves::CurveKind::Cubic, vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, -1.0), p(3.0, 0.0)], vec![])?;
/// let t = vkcurves::analysis::inflections(&s);
/// assert_eq!(t.len(), 1);
/// assert!((t[0] - 0.5).abs() < 1e-12);
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn inflections(curve: &Curve) -> Vec<f64> {
    let s = Segments::new(curve);
    sign_changes(s.segments.len(), |i, u| {
        let d = s.at(i, u);
        let (q1, q2) = (d[1].truncate().length(), d[2].truncate().length());
        Signed {
            value: cross(&d),
            noise: q1 * (STRAIGHT_NOISE * q2 + s.rounding(i, 2)),
        }
    })
}

/// The largest `|curvature|` and where, leaving out the neighbourhood of cusps (where it
/// grows without bound; `check` lists them apart). None for a straight curve.
pub fn max_curvature(curve: &Curve) -> Option<MaxCurvature> {
    let s = Segments::new(curve);
    let mut best: Option<MaxCurvature> = None;
    for i in 0..s.segments.len() {
        let top = (0..=64)
            .map(|j| s.at(i, f64::from(j) / 64.0)[1].truncate().length())
            .fold(0.0, f64::max);
        let neg_abs_kappa = |u: f64| {
            let d = s.at(i, u);
            if d[1].truncate().length() <= TOLERANCE * top {
                0.0 // a cusp: excluded
            } else {
                -kappa(d).abs()
            }
        };
        for (u, v) in minima(neg_abs_kappa) {
            let k = -v;
            if k > 0.0 && best.is_none_or_smaller(k) {
                best = Some(MaxCurvature {
                    max_abs: k,
                    t: s.global(i, u),
                });
            }
        }
        // The ends, which `minima` brackets only from inside.
        for u in [0.0, 1.0] {
            let k = -neg_abs_kappa(u);
            if k > 0.0 && best.is_none_or_smaller(k) {
                best = Some(MaxCurvature {
                    max_abs: k,
                    t: s.global(i, u),
                });
            }
        }
    }
    best
}

trait Smaller {
    fn is_none_or_smaller(&self, k: f64) -> bool;
}

impl Smaller for Option<MaxCurvature> {
    fn is_none_or_smaller(&self, k: f64) -> bool {
        self.map_or(true, |b| k > b.max_abs)
    }
}

/// The point of the projected curve (x, y) nearest to `query`: the global minimum of the
/// distance over the whole curve, end points included. Every local minimum of the squared
/// distance on a grid of 128 steps (`bezier::GRID`) per segment is refined by golden-section search, and
/// the best kept; a minimum narrower than a grid step could be missed.
///
/// ```
/// use glam::{DVec2, Vec4};
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// let line = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 0.0), p(4.0, 0.0)], vec![])?;
/// let n = vkcurves::analysis::nearest(&line, DVec2::new(1.0, 2.0));
/// assert_eq!((n.t, n.point, n.distance), (0.25, [1.0, 0.0], 2.0));
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn nearest(curve: &Curve, query: DVec2) -> Nearest {
    let s = Segments::new(curve);
    let mut best = Nearest {
        t: 0.0,
        point: [f64::NAN; 2],
        distance: f64::INFINITY,
    };
    for i in 0..s.segments.len() {
        let d2 = |u: f64| (s.at(i, u)[0].truncate() - query).length_squared();
        let ends = [(0.0, d2(0.0)), (1.0, d2(1.0))];
        // Golden-section search places a minimum only to ~sqrt(eps) in u (the distance is
        // flat there): a few Newton steps on (q - query) . q' = 0 finish it.
        let polish = |(mut u, mut v): (f64, f64)| {
            for _ in 0..8 {
                let d = s.at(i, u);
                let r = d[0].truncate() - query;
                let (q1, q2) = (d[1].truncate() / s.k, d[2].truncate() / (s.k * s.k));
                let slope = q1.length_squared() + r.dot(q2);
                if slope <= 0.0 {
                    break;
                }
                let next = (u - r.dot(q1) / slope).clamp(0.0, 1.0);
                let w = d2(next);
                if w > v {
                    break;
                }
                (u, v) = (next, w);
            }
            (u, v)
        };
        for (u, v) in minima(d2).into_iter().map(polish).chain(ends) {
            if v < best.distance * best.distance || best.distance.is_infinite() {
                let q = s.at(i, u)[0];
                best = Nearest {
                    t: s.global(i, u),
                    point: [q.x, q.y],
                    distance: v.sqrt(),
                };
            }
        }
    }
    best
}

/// A crossing or touching of two curves, or of a curve with itself ([`intersections`],
/// [`self_intersections`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Intersection {
    /// The global parameters on the first and the second curve (for a curve with itself,
    /// the smaller first).
    pub t: [f64; 2],
    /// The point (x, y) on the projected curves.
    pub point: [f64; 2],
    /// The curves touch there (their tangents are parallel within 1e-6) rather than cross.
    pub tangent: bool,
}

/// Control points of the highest degree a segment has (the quintic's 6).
const MAX_POINTS: usize = 6;

/// A piece of a segment: its control points' `(x, y, w)` (z plays no part in the projected
/// curve), its range of the segment's s, and the box of its projected control points, which
/// contains it (all w share a sign: `Curve::new` refuses others). Fixed-size, so subdivision
/// allocates nothing.
#[derive(Clone, Copy)]
struct Piece {
    points: [DVec3; MAX_POINTS],
    n: usize,
    s: [f64; 2],
    bbox: [f64; 4],
}

impl Piece {
    fn of(points: &[DVec4]) -> Piece {
        let mut p = [DVec3::ZERO; MAX_POINTS];
        for (q, c) in p.iter_mut().zip(points) {
            *q = DVec3::new(c.x, c.y, c.w);
        }
        Piece::new(p, points.len(), [0.0, 1.0])
    }

    fn new(points: [DVec3; MAX_POINTS], n: usize, s: [f64; 2]) -> Piece {
        let bbox = points[..n].iter().fold(
            [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            |b, p| {
                let (x, y) = (p.x / p.z, p.y / p.z);
                [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)]
            },
        );
        Piece { points, n, s, bbox }
    }

    fn size(&self) -> f64 {
        (self.bbox[2] - self.bbox[0]).max(self.bbox[3] - self.bbox[1])
    }

    fn projected(&self, i: usize) -> DVec2 {
        let p = self.points[i];
        DVec2::new(p.x / p.z, p.y / p.z)
    }

    /// Nearly a line: the projected control polygon is at most 1e-3 longer than its chord
    /// (a bound on how far the piece strays from the chord, relative to the chord).
    fn flat(&self) -> bool {
        let chord = (self.projected(self.n - 1) - self.projected(0)).length();
        let polygon: f64 = (1..self.n)
            .map(|i| (self.projected(i) - self.projected(i - 1)).length())
            .sum();
        polygon <= chord * (1.0 + 1e-3)
    }

    /// Its halves, by de Casteljau at 1/2 in homogeneous coordinates (exact for rational
    /// curves).
    fn halves(&self) -> (Piece, Piece) {
        let n = self.n;
        let mut q = self.points;
        let (mut left, mut right) = ([DVec3::ZERO; MAX_POINTS], [DVec3::ZERO; MAX_POINTS]);
        left[0] = q[0];
        right[n - 1] = q[n - 1];
        for m in (1..n).rev() {
            for j in 0..m {
                q[j] = (q[j] + q[j + 1]) * 0.5;
            }
            left[n - m] = q[0];
            right[m - 1] = q[m - 1];
        }
        let mid = (self.s[0] + self.s[1]) / 2.0;
        (
            Piece::new(left, n, [self.s[0], mid]),
            Piece::new(right, n, [mid, self.s[1]]),
        )
    }

    /// Whether the boxes of `self` and `other`, grown by `tol`, overlap.
    fn near(&self, other: &Piece, tol: f64) -> bool {
        let (a, b) = (self.bbox, other.bbox);
        !(a[2] < b[0] - tol || b[2] < a[0] - tol || a[3] < b[1] - tol || b[3] < a[1] - tol)
    }
}

/// The largest number of piece pairs one pair of segments may examine: coincident stretches
/// (infinitely many common points) stop there instead of subdividing without end.
const MAX_PAIRS: usize = 20_000;

/// Pieces of this size relative to the extent, and flat, end subdivision early: Newton from
/// their chords' crossing converges in a few steps (a transversal crossing is a simple root).
const COARSE: f64 = 1e-3;

/// Candidate (s_a, s_b) pairs where pieces of `a` and `b` meet, by subdivision of the
/// larger piece until their boxes part, or both are smaller than `coarse` and flat (the
/// chords' crossing is the candidate), or smaller than `tol` (their middles are).
fn subdivide(
    a: Piece,
    b: Piece,
    tol: f64,
    coarse: f64,
    budget: &mut usize,
    out: &mut Vec<[f64; 2]>,
) {
    if !a.near(&b, tol) {
        return;
    }
    // Pairs whose boxes meet; children are tested before they are pushed.
    let mut stack = vec![(a, b)];
    while let Some((a, b)) = stack.pop() {
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        let (sa, sb) = (a.size(), b.size());
        let middle = |p: &Piece| (p.s[0] + p.s[1]) / 2.0;
        if sa <= tol && sb <= tol {
            out.push([middle(&a), middle(&b)]);
            continue;
        }
        if sa <= coarse && sb <= coarse && a.flat() && b.flat() {
            // The chords' crossing, clamped to the pieces (parallel chords: the middles).
            let (p, q) = (a.projected(0), a.projected(a.n - 1) - a.projected(0));
            let (r, v) = (b.projected(0), b.projected(b.n - 1) - b.projected(0));
            let det = q.perp_dot(v);
            let (x, y) = if det.abs() > 1e-300 {
                let w = r - p;
                (
                    (w.perp_dot(v) / det).clamp(0.0, 1.0),
                    (w.perp_dot(q) / det).clamp(0.0, 1.0),
                )
            } else {
                (0.5, 0.5)
            };
            let at = |p: &Piece, f: f64| p.s[0] + (p.s[1] - p.s[0]) * f;
            out.push([at(&a, x), at(&b, y)]);
            continue;
        }
        if sa >= sb {
            let (l, r) = a.halves();
            for c in [r, l] {
                if c.near(&b, tol) {
                    stack.push((c, b));
                }
            }
        } else {
            let (l, r) = b.halves();
            for c in [r, l] {
                if a.near(&c, tol) {
                    stack.push((a, c));
                }
            }
        }
    }
}

/// Newton on `A(s) = B(u)` from a candidate; None if it leaves the segments or does not
/// converge.
fn refine(
    sa: &Segments,
    ia: usize,
    sb: &Segments,
    ib: usize,
    start: [f64; 2],
    scale: f64,
) -> Option<([f64; 2], bool)> {
    let [mut s, mut u] = start;
    for _ in 0..50 {
        let (a, b) = (sa.at(ia, s), sb.at(ib, u));
        let f = a[0].truncate() - b[0].truncate();
        if f.length() <= 1e-13 * scale {
            break;
        }
        // Derivatives in the segments' own s: the global ones over k.
        let (da, db) = (a[1].truncate() / sa.k, b[1].truncate() / sb.k);
        let det = da.x * (-db.y) - (-db.x) * da.y;
        if det.abs() < 1e-300 {
            break;
        }
        let ds = (f.x * (-db.y) - (-db.x) * f.y) / det;
        let du = (da.x * f.y - da.y * f.x) / det;
        s = (s - ds).clamp(0.0, 1.0);
        u = (u - du).clamp(0.0, 1.0);
    }
    let (a, b) = (sa.at(ia, s), sb.at(ib, u));
    if (a[0].truncate() - b[0].truncate()).length() > 1e-9 * scale {
        return None;
    }
    let (ta, tb) = (
        a[1].truncate().normalize_or_zero(),
        b[1].truncate().normalize_or_zero(),
    );
    let tangent = (ta.x * tb.y - ta.y * tb.x).abs() < 1e-6;
    Some(([s, u], tangent))
}

/// The scale of the curves, for tolerances: the largest side of the box of their projected
/// points (their own size, so a curve scaled by 1e-13 meets itself where it does at scale 1:
/// issue 32), at least 1/64 of the points' magnitude (what rounding of the coordinates
/// themselves leaves).
fn extent(curves: &[&Segments]) -> f64 {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    let mut magnitude: f64 = 0.0;
    for p in curves.iter().flat_map(|s| s.segments.iter().flatten()) {
        let q = DVec2::new(p.x / p.w, p.y / p.w);
        lo = lo.min(q);
        hi = hi.max(q);
        magnitude = magnitude.max(q.abs().max_element());
    }
    let size = (hi - lo).max_element().max(magnitude / 64.0);
    if size.is_finite() && size > 0.0 {
        size
    } else {
        f64::MIN_POSITIVE
    }
}

/// Where `a` and `b` (the same curve when `same`) meet, with tolerances for coordinates of
/// size `scale`.
fn meet(a: &Segments, b: &Segments, same: bool, scale: f64) -> Vec<Intersection> {
    let tol = 1e-10 * scale;
    let coarse = COARSE * scale;
    let mut found: Vec<Intersection> = Vec::new();
    let piece = |s: &Segments, i: usize| Piece::of(&s.segments[i]);
    for ia in 0..a.segments.len() {
        let first_b = if same { ia } else { 0 };
        for ib in first_b..b.segments.len() {
            let mut candidates = Vec::new();
            let mut budget = MAX_PAIRS;
            if same && ia == ib {
                // A segment with itself: its halves against each other, and each half with
                // itself, a few levels down (a cubic has at most one loop).
                let mut pieces = vec![(piece(a, ia), 0)];
                while let Some((p, depth)) = pieces.pop() {
                    let (l, r) = p.halves();
                    subdivide(l, r, tol, coarse, &mut budget, &mut candidates);
                    if depth < 4 {
                        pieces.push((l, depth + 1));
                        pieces.push((r, depth + 1));
                    }
                }
            } else {
                let (pa, pb) = (piece(a, ia), piece(b, ib));
                subdivide(pa, pb, tol, coarse, &mut budget, &mut candidates);
            }
            for c in candidates {
                let Some(([s, u], tangent)) = refine(a, ia, b, ib, c, scale) else {
                    continue;
                };
                let (ta, tb) = (a.global(ia, s), b.global(ib, u));
                let (ta, tb) = if same && tb < ta { (tb, ta) } else { (ta, tb) };
                // A curve meets itself wherever t = t: only distinct parameters count, and
                // neighbouring segments sharing their weld do not cross there.
                if same && (tb - ta).abs() < 1e-7 {
                    continue;
                }
                // Newton converges slowly to a touching (a double root): its candidates
                // land up to ~1e-7 apart, so one within 1e-5 in both t is the same point.
                if let Some(f) = found
                    .iter_mut()
                    .find(|f| (f.t[0] - ta).abs() < 1e-5 && (f.t[1] - tb).abs() < 1e-5)
                {
                    f.tangent |= tangent;
                    continue;
                }
                let q = a.at(ia, s)[0];
                found.push(Intersection {
                    t: [ta, tb],
                    point: [q.x, q.y],
                    tangent,
                });
            }
        }
    }
    found.sort_by(|x, y| x.t[0].total_cmp(&y.t[0]).then(x.t[1].total_cmp(&y.t[1])));
    found
}

/// Where two curves meet: every transversal crossing once, and touchings where found
/// (`tangent`). Bezier subdivision with box tests (the projected control points' box holds
/// a piece) until pieces part, or are flat and under 1e-3 of the curves' extent (then Newton
/// from their chords' crossing), or under 1e-10 of it (Newton from their middles); Newton's
/// result must put both curves within 1e-9 of the extent. At most 20,000 piece pairs per
/// pair of segments, so coincident stretches end instead of subdividing forever. Cost:
/// segments(a) x segments(b) box tests, and about 2 x 10 levels of halving per crossing.
///
/// ```
/// use glam::Vec4;
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// let a = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 0.0), p(2.0, 2.0)], vec![])?;
/// let b = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 2.0), p(2.0, 0.0)], vec![])?;
/// let x = vkcurves::analysis::intersections(&a, &b);
/// assert_eq!(x.len(), 1);
/// assert!((x[0].point[0] - 1.0).abs() < 1e-12 && (x[0].t[1] - 0.5).abs() < 1e-12);
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn intersections(a: &Curve, b: &Curve) -> Vec<Intersection> {
    let (a, b) = (Segments::new(a), Segments::new(b));
    let scale = extent(&[&a, &b]);
    meet(&a, &b, false, scale)
}

/// Where a curve meets itself (`t[0] < t[1]`): a loop, or segments of a spline that cross;
/// neighbouring segments that only share their weld do not count.
pub fn self_intersections(curve: &Curve) -> Vec<Intersection> {
    let s = Segments::new(curve);
    meet(&s, &s, true, extent(&[&s]))
}

/// Every crossing among `curves` and of each with itself, as `(i, j, crossing)` with
/// `i <= j`, sorted by `i`, `j`, then t; tolerances relative to the extent of all of them.
/// Pairs whose control-point boxes part are skipped (a sweep over x), and the rest are shared
/// among the machine's cores.
///
/// ```
/// use glam::Vec4;
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// let line = |a, b| vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![a, b], vec![]);
/// let (a, b, c) = (line(p(0.0, 0.0), p(2.0, 2.0))?, line(p(0.0, 2.0), p(2.0, 0.0))?, line(p(5.0, 0.0), p(6.0, 0.0))?);
/// let all = vkcurves::analysis::all_intersections(&[&a, &b, &c]);
/// assert_eq!(all.len(), 1);
/// assert_eq!((all[0].0, all[0].1), (0, 1));
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
pub fn all_intersections(curves: &[&Curve]) -> Vec<(usize, usize, Intersection)> {
    let segments: Vec<Segments> = curves.iter().map(|c| Segments::new(c)).collect();
    let refs: Vec<&Segments> = segments.iter().collect();
    let scale = extent(&refs);
    let tol = 1e-10 * scale;
    let boxes: Vec<[f64; 4]> = segments
        .iter()
        .map(|s| {
            s.segments.iter().fold(
                [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ],
                |b, seg| {
                    let p = Piece::of(seg).bbox;
                    [
                        b[0].min(p[0]),
                        b[1].min(p[1]),
                        b[2].max(p[2]),
                        b[3].max(p[3]),
                    ]
                },
            )
        })
        .collect();
    // By left edge: a curve meets only those that start before its right edge.
    let mut order: Vec<usize> = (0..curves.len()).collect();
    order.sort_by(|&i, &j| boxes[i][0].total_cmp(&boxes[j][0]));
    let work = |k: usize| -> Vec<(usize, usize, Intersection)> {
        let i = order[k];
        let mut out: Vec<(usize, usize, Intersection)> =
            meet(&segments[i], &segments[i], true, scale)
                .into_iter()
                .map(|x| (i, i, x))
                .collect();
        for &j in &order[k + 1..] {
            if boxes[j][0] > boxes[i][2] + tol {
                break;
            }
            if boxes[j][1] > boxes[i][3] + tol || boxes[i][1] > boxes[j][3] + tol {
                continue;
            }
            let (lo, hi) = (i.min(j), i.max(j));
            out.extend(
                meet(&segments[lo], &segments[hi], false, scale)
                    .into_iter()
                    .map(|x| (lo, hi, x)),
            );
        }
        out
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(16);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut all: Vec<(usize, usize, Intersection)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if k >= order.len() {
                            return mine;
                        }
                        mine.extend(work(k));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("intersection worker"))
            .collect()
    });
    all.sort_by(|x, y| {
        (x.0, x.1)
            .cmp(&(y.0, y.1))
            .then(x.2.t[0].total_cmp(&y.2.t[0]))
            .then(x.2.t[1].total_cmp(&y.2.t[1]))
    });
    all
}

/// The analysis as methods of the curve (beside their functions, as `split.rs` holds
/// [`Curve::split_at`]).
impl Curve {
    /// The signed curvature of the projected curve at global `t` ([`curvature`]).
    ///
    /// ```
    /// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// // y = x^2 over [-1, 1]: curvature 2 at the vertex, turning counter-clockwise.
    /// let parabola = vkcurves::Curve::new(vkcurves::CurveKind::Quadratic, vec![p(-1.0, 1.0), p(0.0, -1.0), p(1.0, 1.0)], vec![])?;
    /// assert!((parabola.curvature(0.5) - 2.0).abs() < 1e-12);
    /// # Ok::<(), vkcurves::CurveError>(())
    /// ```
    pub fn curvature(&self, t: f64) -> f64 {
        curvature(self, t)
    }

    /// Where the signed curvature changes sign ([`inflections`]).
    ///
    /// ```
    /// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// let s = vkcurves::Curve::new(vkcurves::CurveKind::Cubic, vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, -1.0), p(3.0, 0.0)], vec![])?;
    /// assert_eq!(s.inflections().len(), 1); // at t = 0.5, by symmetry
    /// # Ok::<(), vkcurves::CurveError>(())
    /// ```
    pub fn inflections(&self) -> Vec<f64> {
        inflections(self)
    }

    /// Where `x'` and `y'` change sign ([`extrema`]).
    ///
    /// ```
    /// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// let arch = vkcurves::Curve::new(vkcurves::CurveKind::Quadratic, vec![p(0.0, 0.0), p(1.0, 2.0), p(2.0, 0.0)], vec![])?;
    /// let e = arch.extrema();
    /// assert!(e.x.is_empty() && e.y == [0.5]);
    /// # Ok::<(), vkcurves::CurveError>(())
    /// ```
    pub fn extrema(&self) -> Extrema {
        extrema(self)
    }

    /// The point of the projected curve nearest to `point` ([`nearest`]).
    ///
    /// ```
    /// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// let line = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 0.0), p(4.0, 0.0)], vec![])?;
    /// let n = line.nearest(glam::DVec2::new(1.0, 2.0));
    /// assert_eq!((n.t, n.distance), (0.25, 2.0));
    /// # Ok::<(), vkcurves::CurveError>(())
    /// ```
    pub fn nearest(&self, point: glam::DVec2) -> Nearest {
        nearest(self, point)
    }

    /// Where this curve and `other` meet ([`intersections`]); with itself,
    /// [`self_intersections`].
    ///
    /// ```
    /// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// let a = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 0.0), p(2.0, 2.0)], vec![])?;
    /// let b = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![p(0.0, 2.0), p(2.0, 0.0)], vec![])?;
    /// assert_eq!(a.intersections(&b)[0].point, [1.0, 1.0]);
    /// # Ok::<(), vkcurves::CurveError>(())
    /// ```
    pub fn intersections(&self, other: &Curve) -> Vec<Intersection> {
        intersections(self, other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::curve::evaluate_f64;
    use crate::geometry::cpu::testing::{random_curve, Rng};
    use crate::CurveKind;
    use glam::Vec4;

    fn p(x: f32, y: f32) -> Vec4 {
        Vec4::new(x, y, 0.0, 1.0)
    }

    fn curve(kind: CurveKind, points: &[Vec4]) -> Curve {
        Curve::new(kind, points.to_vec(), vec![]).unwrap()
    }

    /// The projected point at global t by the kind's own basis (`cpu::curve`), not the
    /// Bezier form this module evaluates: the independent side of the comparisons.
    fn point(c: &Curve, t: f64) -> DVec2 {
        let q = evaluate_f64(c, t).p;
        DVec2::new(q.x / q.w, q.y / q.w)
    }

    #[test]
    fn curvature_of_a_parabola_and_a_circle_in_closed_form() {
        // y = x^2 with x = 2t - 1: kappa = 2 / (1 + 4x^2)^(3/2).
        let parabola = curve(
            CurveKind::Quadratic,
            &[p(-1.0, 1.0), p(0.0, -1.0), p(1.0, 1.0)],
        );
        // A rational quadratic with middle weight sqrt(2)/2 is a quarter of the unit circle,
        // traced counter-clockwise: kappa = 1 everywhere.
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let circle = curve(
            CurveKind::Quadratic,
            &[p(1.0, 0.0), Vec4::new(h, h, 0.0, h), p(0.0, 1.0)],
        );
        for i in 0..=20 {
            let t = f64::from(i) / 20.0;
            let x = 2.0 * t - 1.0;
            let want = 2.0 / (1.0 + 4.0 * x * x).powf(1.5);
            assert!((curvature(&parabola, t) - want).abs() < 1e-12, "t = {t}");
            // The circle's weight is an f32, so its radius is 1 within f32 rounding.
            assert!((curvature(&circle, t) - 1.0).abs() < 1e-6, "t = {t}");
        }
        // Clockwise is negative.
        let cw = curve(
            CurveKind::Quadratic,
            &[p(1.0, 1.0), p(0.0, -1.0), p(-1.0, 1.0)],
        );
        assert!((curvature(&cw, 0.5) + 2.0).abs() < 1e-12);
        assert!(curvature(&curve(CurveKind::Line, &[p(0.0, 0.0), p(0.0, 0.0)]), 0.5).is_nan());
    }

    /// Against central differences of the kind's own f64 evaluation, every kind.
    #[test]
    fn curvature_equals_finite_differences_for_every_kind() {
        let mut rng = Rng::new(18);
        let mut checked = 0;
        for kind in CurveKind::ALL {
            for _ in 0..6 {
                let c = random_curve(&mut rng, kind, 3);
                let k = f64::from(c.segments());
                for _ in 0..8 {
                    // Away from welds, where one-sided derivatives differ.
                    let t = ((rng.range(0.0, k).floor() + rng.range(0.1, 0.9)) / k).min(0.999);
                    let h = 1e-4 / k;
                    let (a, m, b) = (point(&c, t - h), point(&c, t), point(&c, t + h));
                    let d1 = (b - a) / (2.0 * h);
                    let d2 = (b - 2.0 * m + a) / (h * h);
                    let speed = d1.length();
                    if speed < 1e-3 || kind == CurveKind::Line {
                        continue;
                    }
                    let want = (d1.x * d2.y - d1.y * d2.x) / speed.powi(3);
                    let got = curvature(&c, t);
                    assert!(
                        (got - want).abs() <= 1e-4 * want.abs().max(1e-2),
                        "{kind} t = {t}: {got} vs finite differences {want}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 300, "{checked}");
    }

    /// Roots in (0, 1) of a cubic's inflection polynomial: with P(t) = a t^3 + b t^2 + c t + d,
    /// x'y'' - y'x'' is proportional to 3 (a x b) t^2 + 3 (a x c) t + (b x c).
    fn closed_form_inflections(q: [DVec2; 4]) -> Vec<f64> {
        let cross = |u: DVec2, v: DVec2| u.x * v.y - u.y * v.x;
        let a = q[3] - 3.0 * q[2] + 3.0 * q[1] - q[0];
        let b = 3.0 * (q[2] - 2.0 * q[1] + q[0]);
        let c = 3.0 * (q[1] - q[0]);
        let (qa, qb, qc) = (3.0 * cross(a, b), 3.0 * cross(a, c), cross(b, c));
        let mut roots = if qa.abs() < 1e-12 {
            vec![-qc / qb]
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc <= 0.0 {
                vec![] // no real roots, or a double one (no sign change)
            } else {
                // The form without cancellation (Numerical Recipes, 5.6).
                let q = -0.5 * (qb + qb.signum() * disc.sqrt());
                vec![q / qa, qc / q]
            }
        };
        roots.retain(|t| *t > 1e-6 && *t < 1.0 - 1e-6);
        roots.sort_by(f64::total_cmp);
        roots
    }

    #[test]
    fn inflections_of_cubics_are_the_closed_form_roots() {
        let mut rng = Rng::new(4);
        let mut found = 0;
        for _ in 0..500 {
            let q: [DVec2; 4] = std::array::from_fn(|_| rng.point().truncate().truncate());
            let c = curve(CurveKind::Cubic, &q.map(|v| p(v.x as f32, v.y as f32)));
            // The f32 points, exactly, for the closed form.
            let q = c
                .points()
                .iter()
                .map(|v| v.truncate().truncate().as_dvec2())
                .collect::<Vec<_>>();
            let want = closed_form_inflections([q[0], q[1], q[2], q[3]]);
            let got = inflections(&c);
            assert_eq!(got.len(), want.len(), "{q:?}: {got:?} vs {want:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-9, "{q:?}: {g} vs {w}");
            }
            found += got.len();
        }
        assert!(found > 100, "{found}");
        // The negative control: a convex arch has none, a line none.
        let arch = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)],
        );
        assert_eq!(inflections(&arch), Vec::<f64>::new());
        assert!(inflections(&curve(CurveKind::Line, &[p(0.0, 0.0), p(1.0, 1.0)])).is_empty());
        assert!(inflections(&curve(
            CurveKind::Quadratic,
            &[p(0.0, 0.0), p(1.0, 1.0), p(2.0, 0.0)]
        ))
        .is_empty());
    }

    /// The independent reference of issue 32 item 5: sign changes of dense samples of the
    /// kind's own evaluation ([`point`]), no derivatives and no Bezier form. `sign` gives the
    /// sign of each window of consecutive points (0 within rounding); a change is between two
    /// nonzero signs, at the middle of the window pair (and of any zeros between).
    fn brute_changes(
        c: &Curve,
        per_segment: u32,
        window: usize,
        sign: impl Fn(&[DVec2]) -> i8,
    ) -> Vec<f64> {
        let n = per_segment * c.segments();
        let pts: Vec<DVec2> = (0..=n)
            .map(|j| point(c, f64::from(j) / f64::from(n)))
            .collect();
        // Window j covers points j..j + window; its parameter is its middle.
        let mid = |j: usize| (j as f64 + (window - 1) as f64 / 2.0) / f64::from(n);
        let mut out = Vec::new();
        let mut last: Option<(usize, i8)> = None;
        for (j, w) in pts.windows(window).enumerate() {
            let s = sign(w);
            if s == 0 {
                continue;
            }
            if let Some((l, ls)) = last {
                if ls != s {
                    out.push((mid(l) + mid(j)) / 2.0);
                }
            }
            last = Some((j, s));
        }
        out
    }

    fn signum(v: f64, noise: f64) -> i8 {
        if v.abs() <= noise {
            0
        } else if v < 0.0 {
            -1
        } else {
            1
        }
    }

    /// Extrema: sign changes of each coordinate's differences between neighbours (zero within
    /// 1e-9 of the step's length).
    fn brute_extrema(c: &Curve, per_segment: u32) -> Extrema {
        let axis = |a: usize| {
            brute_changes(c, per_segment, 2, |w| {
                let d = w[1] - w[0];
                signum(d[a], 1e-9 * d.length())
            })
        };
        Extrema {
            x: axis(0),
            y: axis(1),
        }
    }

    /// Inflections: sign changes of the turn between consecutive chords (zero within 1e-7 of
    /// their lengths' product: rounding of the points, not curvature).
    fn brute_inflections(c: &Curve, per_segment: u32) -> Vec<f64> {
        brute_changes(c, per_segment, 3, |w| {
            let (a, b) = (w[1] - w[0], w[2] - w[1]);
            signum(a.perp_dot(b), 1e-7 * a.length() * b.length())
        })
    }

    #[track_caller]
    fn assert_matches(what: &str, got: &[f64], want: &[f64], tol: f64) {
        assert_eq!(
            got.len(),
            want.len(),
            "{what}: {got:?} vs brute force {want:?}"
        );
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= tol,
                "{what}: {got:?} vs brute force {want:?}"
            );
        }
    }

    fn hermite(points: &[[f32; 2]], velocities: &[[f32; 2]]) -> Curve {
        let v = velocities
            .iter()
            .map(|v| Vec4::new(v[0], v[1], 0.0, 0.0))
            .collect();
        Curve::new(
            CurveKind::Hermite,
            points.iter().map(|q| p(q[0], q[1])).collect(),
            v,
        )
        .unwrap()
    }

    fn pts(q: &[[f32; 2]]) -> Vec<Vec4> {
        q.iter().map(|q| p(q[0], q[1])).collect()
    }

    /// Issue 32 item 5: extrema and inflections of every kind are the sign changes a dense
    /// brute-force sampling sees: random curves, straight and axis-aligned ones (no extrema
    /// along a zero derivative), welds with a zero or a jump of the derivative, and touches
    /// of zero that are no change. The reference is first checked on answers known by hand.
    #[test]
    fn extrema_and_inflections_are_the_dense_sign_changes() {
        const N: u32 = 4096;
        let tol = |c: &Curve| 3.0 / f64::from(N * c.segments());
        let check = |what: &str, c: &Curve| {
            let (e, want) = (extrema(c), brute_extrema(c, N));
            assert_matches(&format!("{what}: x extrema"), &e.x, &want.x, tol(c));
            assert_matches(&format!("{what}: y extrema"), &e.y, &want.y, tol(c));
            assert_matches(
                &format!("{what}: inflections"),
                &inflections(c),
                &brute_inflections(c, N),
                tol(c),
            );
        };
        // Hand-made cases, with what each must give (so the reference is checked too).
        let cr = Curve::new(
            CurveKind::CatmullRom,
            pts(&[
                [1.0, 1.0],
                [4.0, 4.0],
                [7.0, 1.2],
                [10.0, 4.0],
                [13.0, 1.0],
                [15.0, 3.0],
            ]),
            vec![],
        )
        .unwrap()
        .with_alpha(0.5)
        .unwrap();
        let tapers_hermite = hermite(
            &[[1.0, 5.5], [6.0, 7.5], [11.0, 5.0], [15.0, 7.0]],
            &[[6.0, 3.0], [5.0, 0.0], [5.0, -1.0], [4.0, 4.0]],
        );
        let path = |q: &[[f32; 2]]| Curve::new(CurveKind::Path, pts(q), vec![]).unwrap();
        let third = 1.0 / 3.0;
        #[allow(clippy::type_complexity)]
        let known: Vec<(&str, Curve, [Vec<f64>; 3])> = vec![
            (
                "horizontal line",
                curve(CurveKind::Line, &pts(&[[0.0, 1.0], [3.0, 1.0]])),
                [vec![], vec![], vec![]],
            ),
            (
                "vertical line",
                curve(CurveKind::Line, &pts(&[[2.0, -1.0], [2.0, 5.0]])),
                [vec![], vec![], vec![]],
            ),
            (
                "horizontal cubic",
                curve(
                    CurveKind::Cubic,
                    &pts(&[[0.0, 1.0], [1.0, 1.0], [2.0, 1.0], [3.0, 1.0]]),
                ),
                [vec![], vec![], vec![]],
            ),
            (
                "horizontal quadratic",
                curve(
                    CurveKind::Quadratic,
                    &pts(&[[0.0, 2.5], [1.0, 2.5], [3.0, 2.5]]),
                ),
                [vec![], vec![], vec![]],
            ),
            (
                "diagonal cubic",
                curve(
                    CurveKind::Cubic,
                    &pts(&[[0.0, 0.0], [0.5, 0.5], [2.5, 2.5], [3.0, 3.0]]),
                ),
                [vec![], vec![], vec![]],
            ),
            (
                "horizontal spline",
                curve(
                    CurveKind::BezierSpline,
                    &pts(&[
                        [0.0, 1.0],
                        [1.0, 1.0],
                        [2.0, 1.0],
                        [3.0, 1.0],
                        [4.0, 1.0],
                        [5.0, 1.0],
                        [6.0, 1.0],
                        [7.0, 1.0],
                        [8.0, 1.0],
                        [9.0, 1.0],
                    ]),
                ),
                [vec![], vec![], vec![]],
            ),
            // Straight but doubling back: x' = 3 (3 (1 - s)^2 - 8 s (1 - s) + 3 s^2) has two
            // roots, y' none.
            (
                "horizontal cubic doubling back",
                curve(
                    CurveKind::Cubic,
                    &pts(&[[0.0, 1.0], [3.0, 1.0], [-1.0, 1.0], [2.0, 1.0]]),
                ),
                [vec![f64::NAN; 2], vec![], vec![]],
            ),
            // y' = 0 at t = 0.5 without changing sign: monotone, yet one inflection there.
            (
                "monotone cubic",
                curve(
                    CurveKind::Cubic,
                    &pts(&[[0.0, -1.0], [1.0, 1.0], [2.0, -1.0], [3.0, 1.0]]),
                ),
                [vec![], vec![], vec![0.5]],
            ),
            // A corner at the weld: y' jumps from + to -.
            (
                "roof path",
                path(&[
                    [0.0, 0.0],
                    [0.3, 0.3],
                    [0.7, 0.7],
                    [1.0, 1.0],
                    [1.0, 1.0],
                    [1.3, 0.7],
                    [1.7, 0.3],
                    [2.0, 0.0],
                ]),
                [vec![], vec![0.5], vec![]],
            ),
            // Flat, then down: y' is zero along the first segment, no sign.
            (
                "step path",
                path(&[
                    [0.0, 1.0],
                    [1.0, 1.0],
                    [2.0, 1.0],
                    [3.0, 1.0],
                    [3.0, 1.0],
                    [3.0, 0.5],
                    [3.0, 0.2],
                    [3.0, 0.0],
                ]),
                [vec![], vec![], vec![]],
            ),
            // y' = 0 exactly at the weld, + before and - after: a maximum at t = 1/3.
            (
                "tapers.toml hermite",
                tapers_hermite,
                [vec![], vec![third, f64::NAN], vec![f64::NAN; 2]],
            ),
            // y' = 0 at the weld with the same sign on both sides: no extremum.
            (
                "hermite touching",
                hermite(
                    &[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]],
                    &[[1.0, 1.0], [1.0, 0.0], [1.0, 1.0]],
                ),
                [vec![], vec![], vec![]],
            ),
            // The troughs at the welds t = 0.4 and 0.8, the peaks between.
            (
                "tapers.toml catmull-rom",
                cr,
                [vec![], vec![f64::NAN, 0.4, f64::NAN, 0.8], vec![]],
            ),
        ];
        for (what, c, [x, y, infl]) in &known {
            let e = extrema(c);
            let same = |got: &[f64], want: &[f64], which: &str| {
                let ok = got.len() == want.len()
                    && got
                        .iter()
                        .zip(want)
                        .all(|(g, w)| w.is_nan() || (g - w).abs() < 1e-9);
                assert!(ok, "{what}: {which} {got:?}, want {want:?} (NaN: any)");
            };
            same(&e.x, x, "x extrema");
            same(&e.y, y, "y extrema");
            // (An empty list of inflections here: not stated, the reference decides.)
            if !infl.is_empty() {
                same(&inflections(c), infl, "inflections");
            }
            // And the reference agrees (so it is a reference).
            let b = brute_extrema(c, N);
            same(&b.x, x, "the reference's x extrema");
            same(&b.y, y, "the reference's y extrema");
            check(what, c);
        }
        // Every kind, random.
        let mut rng = Rng::new(32);
        let mut found = 0;
        for kind in CurveKind::ALL {
            for segments in [1, 3] {
                for _ in 0..12 {
                    let c = random_curve(&mut rng, kind, segments);
                    check(&format!("{kind} {:?}", c.points()), &c);
                    let e = extrema(&c);
                    found += e.x.len() + e.y.len() + inflections(&c).len();
                }
            }
        }
        assert!(found > 200, "{found}");
    }

    /// Issue 32 item 5, the weld zeros the issue names: the Catmull-Rom's troughs at t = 0.4
    /// and 0.8 of `scenes/tapers.toml` and the Hermite's y extremum at t = 1/3 are there,
    /// and the Hermite's curvature reaching 0 at its end (t = 1) is no inflection.
    #[test]
    fn tapers_scene_extrema_and_inflections() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/tapers.toml");
        let scene = crate::Scene::load(std::path::Path::new(path)).unwrap();
        let h = &scene.curves[0].curve;
        assert!(
            extrema(h).y.iter().any(|t| (t - 1.0 / 3.0).abs() < 1e-12),
            "{:?}",
            extrema(h)
        );
        assert!(
            inflections(h).iter().all(|&t| t < 0.999),
            "{:?}",
            inflections(h)
        );
        let cr = &scene.curves[2].curve;
        for t in [0.4, 0.8] {
            assert!(
                extrema(cr).y.iter().any(|y| (y - t).abs() < 1e-12),
                "{:?}",
                extrema(cr)
            );
        }
        let line = &scene.curves[1].curve;
        assert_eq!(extrema(line), Extrema::default());
    }

    #[test]
    fn extrema_and_the_largest_curvature_of_an_arch() {
        let arch = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)],
        );
        let e = extrema(&arch);
        assert!(e.x.is_empty());
        assert_eq!(e.y.len(), 1);
        assert!((e.y[0] - 0.5).abs() < 1e-12);
        // The sharpest bend is at the top: q'(0.5) = (4.5, 0), q''(0.5) = (0, -12), so
        // |kappa| = 12 / 4.5^2 = 16/27 (at the ends it is 72 / (3 sqrt 5)^3, about 0.24).
        let c = max_curvature(&arch).unwrap();
        assert!((c.max_abs - 16.0 / 27.0).abs() < 1e-12, "{c:?}");
        assert!((c.t - 0.5).abs() < 1e-6, "{c:?}");
        assert!((curvature(&arch, 0.5) + 16.0 / 27.0).abs() < 1e-12);
        assert!(max_curvature(&curve(CurveKind::Line, &[p(0.0, 0.0), p(1.0, 1.0)])).is_none());
    }

    /// The brute-force reference: the kind's own evaluation at `n` parameters, the best few
    /// refined by golden-section search.
    fn brute_nearest(c: &Curve, q: DVec2, n: u32) -> f64 {
        let d = |t: f64| (point(c, t) - q).length();
        let mut samples: Vec<(f64, f64)> = (0..=n)
            .map(|i| f64::from(i) / f64::from(n))
            .map(|t| (d(t), t))
            .collect();
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
        let step = 1.0 / f64::from(n);
        samples
            .iter()
            .take(8)
            .map(|&(_, t)| {
                let (mut a, mut b) = ((t - step).max(0.0), (t + step).min(1.0));
                let r = (5f64.sqrt() - 1.0) / 2.0;
                for _ in 0..100 {
                    let (x, y) = (b - r * (b - a), a + r * (b - a));
                    if d(x) < d(y) {
                        b = y;
                    } else {
                        a = x;
                    }
                }
                d((a + b) / 2.0)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn nearest_is_the_brute_force_minimum() {
        let mut rng = Rng::new(10_000);
        let kinds = CurveKind::ALL;
        let mut queries = 0;
        for i in 0..2_500 {
            let kind = kinds[i % kinds.len()];
            let c = random_curve(&mut rng, kind, 1 + i % 3);
            for _ in 0..4 {
                let q = DVec2::new(rng.range(-15.0, 15.0), rng.range(-15.0, 15.0));
                let got = nearest(&c, q);
                let want = brute_nearest(&c, q, 2_000);
                // Never worse than the reference, and the reference never better.
                assert!(
                    (got.distance - want).abs() <= 1e-9 * want.max(1.0),
                    "{kind} {q}: {} vs brute force {want}",
                    got.distance
                );
                // The reported point is on the curve at t.
                assert!((point(&c, got.t) - DVec2::from(got.point)).length() < 1e-9);
                queries += 1;
            }
        }
        assert_eq!(queries, 10_000);
        // At an end point, at a cusp, equidistant from the two ends of an arch.
        let cusp = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(4.0, 4.0), p(0.0, 4.0), p(4.0, 0.0)],
        );
        let n = nearest(&cusp, DVec2::new(2.0, 3.0));
        assert!(n.distance < 1e-6 && (n.t - 0.5).abs() < 1e-3, "{n:?}");
        let arch = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)],
        );
        let n = nearest(&arch, DVec2::new(-1.0, -1.0));
        assert_eq!((n.t, n.point), (0.0, [0.0, 0.0]));
        let n = nearest(&arch, DVec2::new(2.0, -5.0));
        assert!((n.distance - 29f64.sqrt()).abs() < 1e-12 && (n.t == 0.0 || n.t == 1.0));
    }

    /// The brute-force reference for crossings: dense polylines from the kinds' own
    /// evaluation, every pair of their segments tested for a proper crossing.
    fn polyline(c: &Curve, n: u32) -> Vec<DVec2> {
        (0..=n)
            .map(|i| point(c, f64::from(i) / f64::from(n)))
            .collect()
    }

    fn crossings(a: &[DVec2], b: &[DVec2], same: bool) -> Vec<(usize, usize)> {
        let cross = |o: DVec2, p: DVec2, q: DVec2| (p - o).perp_dot(q - o);
        let mut out = Vec::new();
        for i in 0..a.len() - 1 {
            let lo = if same { i + 2 } else { 0 };
            for j in lo..b.len() - 1 {
                let (p, q, r, s) = (a[i], a[i + 1], b[j], b[j + 1]);
                let (d1, d2) = (cross(r, s, p), cross(r, s, q));
                let (d3, d4) = (cross(p, q, r), cross(p, q, s));
                if (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0) {
                    out.push((i, j));
                }
            }
        }
        out
    }

    #[test]
    fn intersections_agree_with_dense_polylines() {
        let mut rng = Rng::new(31);
        let mut total = 0;
        let mut pairs = 0;
        for i in 0..60 {
            let ka = CurveKind::ALL[i % CurveKind::COUNT];
            let kb = CurveKind::ALL[(i / CurveKind::COUNT + i) % CurveKind::COUNT];
            let a = random_curve(&mut rng, ka, 1 + i % 2);
            let b = random_curve(&mut rng, kb, 1 + (i / 2) % 2);
            let found = intersections(&a, &b);
            let n = 1_500;
            let want = crossings(&polyline(&a, n), &polyline(&b, n), false);
            // Each found point lies on both curves (the independent evaluation).
            for x in &found {
                let (pa, pb) = (point(&a, x.t[0]), point(&b, x.t[1]));
                assert!((pa - pb).length() < 1e-8, "{ka} x {kb}: {x:?}");
                assert!((pa - DVec2::from(x.point)).length() < 1e-8);
            }
            let transversal = found.iter().filter(|x| !x.tangent).count();
            assert_eq!(
                transversal,
                want.len(),
                "{ka} x {kb}: {found:?} vs polyline {want:?}"
            );
            total += transversal;
            pairs += 1;
        }
        assert!(
            total > 30 && pairs == 60,
            "{total} crossings in {pairs} pairs"
        );
        // Apart: none.
        let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
        let a = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)],
        );
        let b = curve(
            CurveKind::Cubic,
            &[p(0.0, -1.0), p(1.0, 1.0), p(3.0, 1.0), p(4.0, -1.0)],
        );
        assert!(intersections(&a, &b).is_empty());
    }

    /// The scene-wide search finds what the pairwise ones do (its box sweep drops no
    /// crossing), on 40 random curves of every kind, many of which overlap; and against the
    /// dense polylines, over the whole scene.
    #[test]
    fn all_intersections_equal_the_pairwise_ones() {
        let mut rng = Rng::new(77);
        let curves: Vec<Curve> = (0..40)
            .map(|i| random_curve(&mut rng, CurveKind::ALL[i % CurveKind::COUNT], 1 + i % 3))
            .collect();
        let refs: Vec<&Curve> = curves.iter().collect();
        let all = all_intersections(&refs);
        let mut pairwise = 0;
        let mut dense = 0;
        for i in 0..curves.len() {
            for j in i..curves.len() {
                let found = if i == j {
                    self_intersections(&curves[i])
                } else {
                    intersections(&curves[i], &curves[j])
                };
                let here: Vec<&Intersection> = all
                    .iter()
                    .filter(|x| (x.0, x.1) == (i, j))
                    .map(|x| &x.2)
                    .collect();
                assert_eq!(here.len(), found.len(), "curves {i}, {j}");
                for (a, b) in here.iter().zip(&found) {
                    assert!((a.t[0] - b.t[0]).abs() < 1e-9 && (a.t[1] - b.t[1]).abs() < 1e-9);
                }
                pairwise += found.len();
                if i != j {
                    let (a, b) = (polyline(&curves[i], 600), polyline(&curves[j], 600));
                    dense += crossings(&a, &b, false).len();
                }
            }
        }
        let between = all.iter().filter(|x| x.0 != x.1 && !x.2.tangent).count();
        assert_eq!(all.len(), pairwise);
        assert_eq!(
            between, dense,
            "the scene's crossings against dense polylines"
        );
        assert!(between > 100, "{between}");
    }

    /// The tight box holds every point of dense samples and each side touches one (within
    /// what the samples resolve); a control-point box is looser (negative control).
    #[test]
    fn bounding_box_is_tight() {
        let mut rng = Rng::new(5);
        let mut looser = 0;
        for kind in CurveKind::ALL {
            let c = random_curve(&mut rng, kind, 2);
            let b = bounding_box(&c);
            let hull = Piece::of(&CurveF64::new(&c).bezier_segments()[0].1).bbox;
            looser += usize::from(hull[0] < b[0] - 1e-3 || hull[2] > b[2] + 1e-3);
            let pts = polyline(&c, 20_000);
            let mut seen = [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ];
            for q in &pts {
                assert!(
                    q.x >= b[0] - 1e-9
                        && q.x <= b[2] + 1e-9
                        && q.y >= b[1] - 1e-9
                        && q.y <= b[3] + 1e-9
                );
                seen = [
                    seen[0].min(q.x),
                    seen[1].min(q.y),
                    seen[2].max(q.x),
                    seen[3].max(q.y),
                ];
            }
            for k in 0..4 {
                assert!(
                    (seen[k] - b[k]).abs() < 1e-6,
                    "{kind}: side {k}: {seen:?} vs {b:?}"
                );
            }
        }
        assert!(
            looser > 3,
            "the control points' box would pass too ({looser})"
        );
    }

    #[test]
    fn self_intersections_of_a_loop_and_a_crossing_spline() {
        let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
        let loop_cubic = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(4.0, 4.0), p(-2.0, 4.0), p(2.0, 0.0)],
        );
        let found = self_intersections(&loop_cubic);
        let dense = polyline(&loop_cubic, 4_000);
        let want = crossings(&dense, &dense, true);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(want.len(), 1, "{want:?}");
        let x = found[0];
        assert!((point(&loop_cubic, x.t[0]) - point(&loop_cubic, x.t[1])).length() < 1e-9);
        // Symmetric about x = 1, so t and 1 - t meet on that axis: x(t) = 1 gives
        // 10 t^2 - 10 t + 1 = 0, t = (5 - sqrt 15) / 10, where y = 1.2.
        let t0 = (5.0 - 15f64.sqrt()) / 10.0;
        assert!(
            (x.t[0] - t0).abs() < 1e-12 && (x.t[1] - (1.0 - t0)).abs() < 1e-12,
            "{x:?}"
        );
        assert!(
            (DVec2::from(x.point) - DVec2::new(1.0, 1.2)).length() < 1e-12,
            "{x:?}"
        );
        let (i, j) = want[0];
        assert!(
            (x.t[0] - i as f64 / 4000.0).abs() < 1e-3 && (x.t[1] - j as f64 / 4000.0).abs() < 1e-3
        );
        // A spline whose segments cross, and the book's spline, which does not.
        let z = Curve::new(
            CurveKind::CatmullRom,
            vec![p(0.0, 0.0), p(3.0, 3.0), p(3.0, 0.0), p(0.0, 3.0)],
            vec![],
        )
        .unwrap();
        let found = self_intersections(&z);
        let dense = polyline(&z, 4_000);
        assert_eq!(
            found.len(),
            crossings(&dense, &dense, true).len(),
            "{found:?}"
        );
        assert!(!found.is_empty());
        let arch = curve(
            CurveKind::Cubic,
            &[p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)],
        );
        assert!(self_intersections(&arch).is_empty());
        // Touching: a circle-like arch and the tangent line at its top.
        let top = curve(CurveKind::Line, &[p(0.0, 1.5), p(4.0, 1.5)]);
        let touch = intersections(&arch, &top);
        assert!(
            touch.iter().all(|x| x.tangent) && touch.len() <= 1,
            "{touch:?}"
        );
    }
}
