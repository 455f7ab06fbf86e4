//! The offset (parallel) curve at a signed distance, as cubic Bezier path data within a
//! tolerance: what `vkcurves offset` writes.
//!
//! On the projected curve `q = (x, y) / w` in world units, the offset at distance `D` is
//! `o = q + D n`, `n` the unit normal to the left of the direction of travel (y up), so a
//! positive `D` is to the left. Its derivative is `o' = q' (1 - D kappa)` with `kappa` the
//! signed curvature: where `D kappa = 1` (the distance reaches the radius of curvature on
//! the side it bends to) `o' = 0` and the offset has a cusp (Farouki and Neff, "Analytic
//! properties of plane offset curves", CAGD 7, 1990; the survey of approximation methods
//! is Elber, Lee and Kim, "Comparing offset curve approximation methods", IEEE CG&A 17(3),
//! 1997, after Tiller and Hanson, "Offsets of two-dimensional profiles", IEEE CG&A 4(9),
//! 1984).
//!
//! Each Bezier segment is cut where `|q'|^3 - D (q' x q'')` (the sign of `1 - D kappa`,
//! free of the pole at `q' = 0`) changes sign, and at its own cusps (`q' = 0`). Each piece
//! in between is smooth; `src/geometry/cubic_fit.rs` fits it with G1 cubics, bisecting
//! until each is within the tolerance of the true offset both ways. What the output does:
//!
//! * **at the offset's cusps** it keeps the swallowtail, as kurbo's `CubicOffset` does: the
//!   pieces meet at the cusp point and the loop beyond it stays, so the output is the whole
//!   parallel curve (trimming the loop is the stroker's business, not the offset's);
//! * **at a corner** (a weld where the tangent turns by `theta`, or the curve's own cusp,
//!   a half-turn) it follows the circular arc of radius `|D|` about the corner through
//!   `theta`: on the outer side that is a round join; on the inner side it is a small loop,
//!   the limit of the offsets of ever tighter roundings of the corner. At the curve's own
//!   cusp (a half-turn) it turns the way the branches leave it: up the left of a spike and
//!   down its right is a right turn, so the left offset rounds the spike's tip;
//! * a curve of no length has no offset (an error).

use crate::geometry::bezier::{at, minima, sign_changes, Signed};
use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::cubic_fit::{approximate, Cubic, Exceeded};
use crate::geometry::curve::{Curve, CurveError};
use crate::limits::MAX_SEGMENTS;
use glam::{DVec2, DVec4};
use thiserror::Error;

/// Why an offset cannot be made.
#[derive(Debug, Error, PartialEq)]
pub enum OffsetError {
    /// The distance or tolerance is not a finite number (the tolerance above 0).
    #[error(
        "the distance must be finite and the tolerance above 0, got {distance} and {tolerance}"
    )]
    Arguments {
        /// The distance asked for.
        distance: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// Every point of the curve is the same.
    #[error("the curve has no length, so no direction to offset along")]
    NoLength,
    /// More cubics than a path may hold (the search stops at the first one past the limit).
    #[error("the offset needs more than a path's {MAX_SEGMENTS} cubics: give a larger tolerance")]
    TooManySegments,
    /// A tolerance finer than the output's f32 points can hold at the offset's coordinates.
    #[error(
        "the tolerance {tolerance:e} is finer than the f32 points of this offset can hold \
         ({precision:e} world units at its coordinates and distance): give at least that"
    )]
    BelowPrecision {
        /// The tolerance asked for (world units).
        tolerance: f64,
        /// The finest the output holds: 8 f32 ulps of the curve's largest coordinate plus
        /// the distance.
        precision: f64,
    },
    /// The cubics rounded to f32 are not a valid path.
    #[error("the offset is not a valid curve: {0}")]
    Curve(#[from] CurveError),
}

fn perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// One Bezier segment's projected point and derivatives in its own s, in the plane.
fn plane(seg: &[DVec4], s: f64) -> [DVec2; 3] {
    let [q, q1, q2] = at(seg, s, 1.0);
    [q.truncate(), q1.truncate(), q2.truncate()]
}

/// A smooth stretch of a segment: no cusp of the curve and no sign change of `1 - D kappa`
/// inside.
#[derive(Clone, Copy)]
struct Stretch<'a> {
    seg: &'a [DVec4],
    s: [f64; 2],
    /// Whether each end is a cusp of the curve (q' = 0 there).
    cusp: [bool; 2],
}

impl Stretch<'_> {
    /// The unit tangent at its end `e` (0 start, 1 end), from its inside: the derivative's
    /// direction, or beside a cusp of the curve the chord's to a point just inside.
    fn tangent(&self, e: usize) -> DVec2 {
        let (s, inside) = (self.s[e], self.s[1 - e]);
        let [q, q1, _] = plane(self.seg, s);
        let scale = plane(self.seg, inside)[0]
            .distance(q)
            .max(f64::MIN_POSITIVE);
        if q1.length() * (inside - s).abs() > 1e-9 * scale {
            return q1.normalize();
        }
        let near = plane(self.seg, s + (inside - s) * 1e-6)[0];
        let chord = (near - q).normalize_or_zero();
        if e == 0 {
            chord
        } else {
            -chord
        }
    }

    /// The offset's point and derivative at `s`; beside a cusp of the curve, the normal of
    /// the stretch's one-sided tangent there and a zero derivative.
    fn offset(&self, d: f64, s: f64) -> (DVec2, DVec2) {
        let [q, q1, q2] = plane(self.seg, s);
        let speed = q1.length();
        let span = plane(self.seg, self.s[0])[0].distance(plane(self.seg, self.s[1])[0]);
        let e = usize::from((s - self.s[0]).abs() > (s - self.s[1]).abs());
        let at_cusp = self.cusp[e] && s == self.s[e];
        if at_cusp || speed * (self.s[1] - self.s[0]) <= 1e-9 * span.max(f64::MIN_POSITIVE) {
            return (q + d * perp(self.tangent(e)), DVec2::ZERO);
        }
        let n = perp(q1) / speed;
        let n1 = perp(q2) / speed - perp(q1) * (q1.dot(q2) / (speed * speed * speed));
        (q + d * n, q1 + d * n1)
    }
}

/// The signed angle from unit vector `a` to `b`, in (-pi, pi].
fn turn(a: DVec2, b: DVec2) -> f64 {
    cross(a, b).atan2(a.dot(b))
}

/// The smooth stretches of a subpath's segments, in order.
fn stretches(segments: &[Vec<DVec4>], d: f64) -> Vec<Stretch<'_>> {
    let mut out = Vec::new();
    for seg in segments {
        let speed2 = |s: f64| plane(seg, s)[1].length_squared();
        let top = (0..=64)
            .map(|j| speed2(f64::from(j) / 64.0))
            .fold(0.0, f64::max);
        let extent = seg
            .iter()
            .map(|p| (p.truncate() / p.w).truncate())
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p), hi.max(p))
            });
        let size = (extent.1 - extent.0).max_element();
        if top.sqrt() <= 1e-12 * size.max(f64::MIN_POSITIVE) || size == 0.0 {
            continue; // a segment of no length
        }
        // The curve's cusps: minima of the speed near 0, located to f64 precision as the
        // sign change of q' . q'' (half the speed's square's derivative).
        let dot = |s: f64| {
            let [_, q1, q2] = plane(seg, s);
            q1.dot(q2)
        };
        let cusps: Vec<f64> = minima(speed2)
            .into_iter()
            .filter(|&(_, v)| v.sqrt() <= 1e-6 * top.sqrt())
            .map(|(s, _)| {
                let (mut lo, mut hi) = ((s - 1e-3).max(0.0), (s + 1e-3).min(1.0));
                if dot(lo) < 0.0 && dot(hi) > 0.0 {
                    for _ in 0..80 {
                        let m = 0.5 * (lo + hi);
                        if dot(m) < 0.0 {
                            lo = m;
                        } else {
                            hi = m;
                        }
                    }
                    0.5 * (lo + hi)
                } else {
                    s
                }
            })
            .filter(|&s| s > 1e-9 && s < 1.0 - 1e-9)
            .collect();
        // The offset's own cusps: 1 - D kappa changes sign.
        let mut cuts: Vec<(f64, bool)> = cusps.iter().map(|&s| (s, true)).collect();
        cuts.extend(
            sign_changes(1, |_, s| {
                let [_, q1, q2] = plane(seg, s);
                Signed {
                    value: q1.length().powi(3) - d * cross(q1, q2),
                    noise: 0.0,
                }
            })
            .into_iter()
            .filter(|&s| s > 1e-9 && s < 1.0 - 1e-9 && cusps.iter().all(|c| (c - s).abs() > 1e-9))
            .map(|s| (s, false)),
        );
        cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut at, mut at_cusp) = (0.0, speed2(0.0).sqrt() <= 1e-6 * top.sqrt());
        let end_cusp = speed2(1.0).sqrt() <= 1e-6 * top.sqrt();
        for (s, cusp) in cuts.into_iter().chain(std::iter::once((1.0, end_cusp))) {
            if s - at > 1e-9 {
                out.push(Stretch {
                    seg,
                    s: [at, s],
                    cusp: [at_cusp, cusp],
                });
                at = s;
                at_cusp = cusp;
            }
        }
    }
    out
}

/// The finest tolerance [`offset`] accepts, in f32 ulps of the offset's coordinates: the
/// output's points are f32, and its cubics are fitted to 0.9 of the tolerance, so rounding
/// (at most ~0.7 ulp per point) stays within the rest.
const PRECISION_ULPS: f64 = 8.0;

/// The offset of one subpath (its segments' Bezier form) as cubics, in order; `Exceeded`
/// as soon as it would take more than `limit`.
fn offset_subpath(
    segments: &[Vec<DVec4>],
    d: f64,
    tolerance: f64,
    limit: usize,
) -> Result<Vec<Cubic>, Exceeded> {
    let pieces = stretches(segments, d);
    let mut out: Vec<Cubic> = Vec::new();
    for (i, piece) in pieces.iter().enumerate() {
        if i > 0 {
            // A corner between two stretches (a weld, or the curve's own cusp): the arc.
            let before = pieces[i - 1];
            let (t_in, t_out) = (before.tangent(1), piece.tangent(0));
            let mut theta = turn(t_in, t_out);
            if cross(t_in, t_out) == 0.0 && t_in.dot(t_out) < 0.0 {
                // Exactly opposite (a symmetric cusp to the last bit): the chords a little
                // farther out say which way the branches leave.
                let chord = |st: &Stretch, e: usize| {
                    let s = st.s[e] + (st.s[1 - e] - st.s[e]) * 1e-3;
                    plane(st.seg, s)[0] - plane(st.seg, st.s[e])[0]
                };
                theta = std::f64::consts::PI.copysign(cross(-chord(&before, 1), chord(piece, 0)));
            }
            if (d * theta).abs() > 1e-3 * tolerance {
                let c = plane(before.seg, before.s[1])[0];
                let arc = |phi: f64| {
                    let t = DVec2::from_angle(phi).rotate(t_in);
                    (c + d * perp(t), d * perp(perp(t)) * theta)
                };
                let arc_at = |u: f64| arc(u * theta);
                approximate(&arc_at, [0.0, 1.0], tolerance, &mut out, limit)?;
            }
        }
        let f = |s: f64| piece.offset(d, s);
        approximate(&f, piece.s, tolerance, &mut out, limit)?;
    }
    // Each cubic starts where the one before it ends (they agree within the tolerance of
    // the ends' own rounding; the path shares the point).
    for i in 1..out.len() {
        out[i][0] = out[i - 1][3];
    }
    Ok(out)
}

/// The offset of `curve` (projected to the plane, world units) at signed `distance`
/// (positive to the left of the direction of travel) as a `path` of cubics within
/// `tolerance` of the true offset everywhere, one subpath per subpath of the curve; see the
/// module documentation for cusps and corners.
///
/// ```
/// use glam::Vec4;
/// use vkcurves::{Curve, CurveKind};
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// // A line from (0, 0) to (4, 0): its offset 1 to the left is the line at y = 1.
/// let line = Curve::new(CurveKind::Line, vec![p(0.0, 0.0), p(4.0, 0.0)], vec![])?;
/// let o = vkcurves::offset::offset(&line, 1.0, 1e-3)?;
/// assert_eq!(o.kind(), CurveKind::Path);
/// let end = vkcurves::cpu::curve::evaluate(&o, 1.0).p;
/// assert!((end - p(4.0, 1.0)).length() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn offset(curve: &Curve, distance: f64, tolerance: f64) -> Result<Curve, OffsetError> {
    if !(distance.is_finite() && tolerance > 0.0 && tolerance.is_finite()) {
        return Err(OffsetError::Arguments {
            distance,
            tolerance,
        });
    }
    // The output's points are f32: a tolerance finer than their rounding at the offset's
    // coordinates cannot be met (and the bisection would run to its depth on every piece).
    let magnitude = CurveF64::new(curve)
        .bezier_segments()
        .iter()
        .flat_map(|(_, p)| {
            p.iter()
                .map(|q| (q.truncate().truncate() / q.w).abs().max_element())
        })
        .fold(0.0, f64::max);
    let precision = PRECISION_ULPS * f64::from(f32::EPSILON) * (magnitude + distance.abs());
    if tolerance < precision {
        return Err(OffsetError::BelowPrecision {
            tolerance,
            precision,
        });
    }
    let mut points = Vec::new();
    let mut subpaths = Vec::new();
    for part in curve.subpath_curves() {
        let segments: Vec<Vec<DVec4>> = CurveF64::new(&*part)
            .bezier_segments()
            .into_iter()
            .map(|(_, p)| p)
            .collect();
        // The cubics are fitted to 0.9 of the tolerance: their error is measured at samples.
        // At most MAX_SEGMENTS in all: the search stops as soon as more are needed.
        let limit = MAX_SEGMENTS - points.len() / 4;
        let cubics = offset_subpath(&segments, distance, 0.9 * tolerance, limit)
            .map_err(|Exceeded| OffsetError::TooManySegments)?;
        if cubics.is_empty() {
            continue;
        }
        subpaths.push((points.len() / 4) as u32);
        for c in cubics {
            points.extend(c.map(|p| glam::Vec4::new(p.x as f32, p.y as f32, 0.0, 1.0)));
        }
    }
    if points.is_empty() {
        return Err(OffsetError::NoLength);
    }
    Ok(Curve::path(points, subpaths)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::curve::Eval;
    use crate::geometry::cpu::testing::{random_curve, Rng};
    use crate::testing::geometry::{dense, directed, hausdorff};
    use crate::CurveKind;

    /// The projected point and unit tangent of an evaluation.
    fn projected(e: Eval<DVec4>) -> (DVec2, DVec2) {
        let q = (e.p.truncate() / e.p.w).truncate();
        let q1 = (e.d1.truncate().truncate() - q * e.d1.w) / e.p.w;
        (q, q1.normalize())
    }

    /// The true offset of `curve` at `d`, sampled 1/40 of `tolerance` apart, from the kind's
    /// own f64 evaluation (not the Bezier form): `q + d n` along each segment, and at each
    /// weld where the tangent turns the arc of radius |d| between the two normals.
    fn reference(curve: &Curve, d: f64, tolerance: f64) -> Vec<DVec2> {
        let c = CurveF64::new(curve);
        let k = f64::from(curve.segments());
        let offset = |t: f64| {
            let (q, t1) = projected(c.evaluate(t));
            q + d * perp(t1)
        };
        let mut out = Vec::new();
        for j in 0..curve.segments() {
            let (a, b) = (f64::from(j) / k + 1e-12, f64::from(j + 1) / k - 1e-12);
            out.extend(dense(&offset, [a, b], tolerance / 40.0));
            if j + 1 < curve.segments() {
                let (q, t_in) = projected(c.evaluate(b));
                let (_, t_out) = projected(c.evaluate(b + 2e-12));
                let theta = cross(t_in, t_out).atan2(t_in.dot(t_out));
                let arc = |u: f64| q + d * perp(DVec2::from_angle(u * theta).rotate(t_in));
                out.extend(dense(&arc, [0.0, 1.0], tolerance / 40.0));
            }
        }
        out
    }

    /// Issue 32 item 10: tolerances finer than the f32 output can hold are refused up front
    /// (1e-30 ran past 15 minutes, 1e-10 and a distance of 1e12 past 20 s), in well under a
    /// second. Negative control: the finest accepted tolerance works.
    #[test]
    fn impossible_offsets_are_refused_quickly() {
        let p = |x: f32, y: f32| glam::Vec4::new(x, y, 0.0, 1.0);
        let arch = Curve::new(
            CurveKind::Cubic,
            vec![p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)],
            vec![],
        )
        .unwrap();
        let start = std::time::Instant::now();
        for (d, tol) in [(0.5, 1e-30), (0.5, 1e-10), (1e12, 1e-3), (1e12, 1e4)] {
            match offset(&arch, d, tol) {
                Err(OffsetError::BelowPrecision {
                    tolerance,
                    precision,
                }) => {
                    assert_eq!(tolerance, tol);
                    assert!(
                        precision > tol && precision < 1e-5 * (4.0 + d),
                        "{precision}"
                    );
                }
                other => panic!("{d} {tol}: {other:?}"),
            }
        }
        assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
        // The finest accepted: 8 f32 ulps of 4.5.
        let finest = 8.0 * f64::from(f32::EPSILON) * 4.5;
        assert!(offset(&arch, 0.5, finest).is_ok());
        assert!(matches!(
            offset(&arch, 0.5, finest * 0.99),
            Err(OffsetError::BelowPrecision { .. })
        ));
        // The limit of cubics: cubic_fit's approximation_stops_at_its_limit.
    }

    /// The output path sampled as densely, by its own evaluation.
    fn sampled(path: &Curve, tolerance: f64) -> Vec<DVec2> {
        let c = CurveF64::new(path);
        dense(
            &|t| projected(c.evaluate(t)).0,
            [0.0, 1.0],
            tolerance / 40.0,
        )
    }

    /// Seeded curves of every kind (1 to 3 segments, corners at the welds of
    /// bezier-splines and paths, offsets with swallowtails where the curves bend tightly):
    /// the output is within the tolerance of the true offset both ways (Hausdorff of dense
    /// samples); the offset at twice the distance is not (the negative control).
    #[test]
    fn offsets_match_the_true_offset() {
        let mut rng = Rng::new(9);
        let tolerance = 0.02;
        let mut worst = 0.0f64;
        for kind in CurveKind::ALL {
            for segments in 1..=3 {
                let curve = random_curve(&mut rng, kind, segments);
                for d in [0.5, -0.5] {
                    let out = offset(&curve, d, tolerance).unwrap();
                    let truth = reference(&curve, d, tolerance);
                    let h = hausdorff(&sampled(&out, tolerance), &truth, 4.0 * tolerance);
                    assert!(h <= tolerance, "{kind} {segments} d {d}: {h}");
                    worst = worst.max(h);
                    let twice = offset(&curve, 2.0 * d, tolerance).unwrap();
                    let h2 = hausdorff(&sampled(&twice, tolerance), &truth, 4.0 * tolerance);
                    assert!(h2 > tolerance, "{kind} {segments}: 2d passes ({h2})");
                }
            }
        }
        println!("worst Hausdorff distance {worst:e} (tolerance {tolerance})");
    }

    /// An arch whose inner offset has two cusps: the output keeps the swallowtail (it
    /// passes through both cusp points, found by brute force where 1 - D kappa changes
    /// sign, and crosses itself between them), within the tolerance of the true offset.
    #[test]
    fn swallowtails_are_kept() {
        let p = |x: f32, y: f32| glam::Vec4::new(x, y, 0.0, 1.0);
        let arch = Curve::new(
            CurveKind::Cubic,
            vec![p(0.0, 0.0), p(1.0, 3.0), p(2.0, 3.0), p(3.0, 0.0)],
            vec![],
        )
        .unwrap();
        // The arch turns right (clockwise): its centres of curvature are to the right, so
        // an offset to the right (negative) of more than the top's radius has cusps.
        let d = -1.0;
        let tolerance = 1e-3;
        let out = offset(&arch, d, tolerance).unwrap();
        let truth = reference(&arch, d, tolerance);
        let samples = sampled(&out, tolerance);
        assert!(hausdorff(&samples, &truth, 4.0 * tolerance) <= tolerance);
        // 1 - D kappa on a fine grid of the cubic's own evaluation.
        let c = CurveF64::new(&arch);
        let g = |t: f64| {
            let e = c.evaluate(t);
            let (q1, q2) = (e.d1.truncate().truncate(), e.d2.truncate().truncate());
            1.0 - d * cross(q1, q2) / q1.length().powi(3)
        };
        let cusps: Vec<DVec2> = (0..20000)
            .filter(|&i| {
                g(f64::from(i) / 20000.0).signum() != g(f64::from(i + 1) / 20000.0).signum()
            })
            .map(|i| {
                let t = (f64::from(i) + 0.5) / 20000.0;
                let (q, t1) = projected(c.evaluate(t));
                q + d * perp(t1)
            })
            .collect();
        assert_eq!(cusps.len(), 2, "the arch's inner offset has two cusps");
        assert!(directed(&cusps, &samples, 1.0) <= 2.0 * tolerance);
        assert!(
            !crate::geometry::analysis::self_intersections(&out).is_empty(),
            "the swallowtail's loop crosses itself"
        );
        // The outer offset has none, and no loop.
        let outer = offset(&arch, -d, tolerance).unwrap();
        assert!(crate::geometry::analysis::self_intersections(&outer).is_empty());
    }

    /// A corner (a path's right angle) gets the arc about it on the outside, and the cusp
    /// cubic of the degenerate golden case a half-turn about its cusp.
    #[test]
    fn corners_and_cusps() {
        let scene = crate::Scene::parse(
            "[[curve]]\nkind = \"path\"\nd = \"M 0 0 L 4 0 L 4 4\"\n\
             [[curve]]\nkind = \"cubic\"\npoints = [[5, 2], [9, 8], [5, 8], [9, 2]]\n",
            "c.toml",
        )
        .unwrap();
        let tolerance = 1e-3;
        for (i, sc) in scene.curves.iter().enumerate() {
            for d in [1.0, -1.0] {
                let out = offset(&sc.curve, d, tolerance).unwrap();
                let samples = sampled(&out, tolerance);
                let truth = if i == 0 {
                    reference(&sc.curve, d, tolerance)
                } else {
                    // The cusp at t = 1/2: each half's offset, and the half-turn between.
                    let c = CurveF64::new(&sc.curve);
                    let o = |t: f64| {
                        let (q, t1) = projected(c.evaluate(t));
                        q + d * perp(t1)
                    };
                    let mut v = dense(&o, [0.0, 0.5 - 1e-9], tolerance / 40.0);
                    v.extend(dense(&o, [0.5 + 1e-9, 1.0], tolerance / 40.0));
                    let cusp = projected(c.evaluate(0.5 - 1e-6));
                    let centre = projected(c.evaluate(0.5)).0;
                    // Up the left of the spike, down its right: a right turn, -pi (the left
                    // offset, d = 1, rounds the tip).
                    let side = -std::f64::consts::PI;
                    let arc =
                        |u: f64| centre + d * perp(DVec2::from_angle(u * side).rotate(cusp.1));
                    v.extend(dense(&arc, [0.0, 1.0], tolerance / 40.0));
                    v
                };
                let h = hausdorff(&samples, &truth, 4.0 * tolerance);
                assert!(h <= tolerance, "curve {i} d {d}: {h}");
            }
        }
    }

    /// Our cubic counts against kurbo's `CubicOffset` fitted by `fit_to_bezpath_opt` (and
    /// `fit_to_bezpath`) for 40 seeded cubics at the same tolerance: within 2x in total.
    #[test]
    fn cubic_counts_near_kurbos() {
        use kurbo::{CubicBez, ParamCurve};
        let mut rng = Rng::new(11);
        let (mut ours, mut theirs_opt, mut theirs) = (0, 0, 0);
        let tolerance = 0.01;
        for _ in 0..40 {
            let curve = random_curve(&mut rng, CurveKind::Cubic, 1);
            let p: Vec<kurbo::Point> = curve
                .points()
                .iter()
                .map(|q| kurbo::Point::new(f64::from(q.x), f64::from(q.y)))
                .collect();
            let c = CubicBez::new(p[0], p[1], p[2], p[3]);
            let d = 0.5;
            ours += offset(&curve, d, tolerance).unwrap().segments();
            // kurbo's sign: the side whose start point is ours.
            let ours_start = {
                let (q, t1) = projected(CurveF64::new(&curve).evaluate(0.0));
                q + d * perp(t1)
            };
            let k = [d, -d]
                .into_iter()
                .min_by(|a, b| {
                    let s = |x: f64| {
                        let o = kurbo::offset::CubicOffset::new_regularized(c, x, 1e-6);
                        let path = kurbo::fit_to_bezpath(&o, tolerance);
                        let q = path.segments().next().unwrap().eval(0.0);
                        DVec2::new(q.x, q.y).distance(ours_start)
                    };
                    s(*a).total_cmp(&s(*b))
                })
                .unwrap();
            let o = kurbo::offset::CubicOffset::new_regularized(c, k, 1e-6);
            theirs_opt += kurbo::fit_to_bezpath_opt(&o, tolerance).segments().count() as u32;
            theirs += kurbo::fit_to_bezpath(&o, tolerance).segments().count() as u32;
        }
        println!("cubics for 40 offsets: ours {ours}, kurbo fit_to_bezpath_opt {theirs_opt}, fit_to_bezpath {theirs}");
        assert!(ours <= 2 * theirs_opt, "{ours} vs {theirs_opt}");
        // The negative control of the comparison: at a tenth of the tolerance we need more.
        let mut tight = 0;
        let mut rng = Rng::new(11);
        for _ in 0..40 {
            tight += offset(
                &random_curve(&mut rng, CurveKind::Cubic, 1),
                0.5,
                tolerance / 10.0,
            )
            .unwrap()
            .segments();
        }
        assert!(tight > ours, "{tight} vs {ours}");
    }

    /// A rational quadratic's quarter circle (radius 10, counter-clockwise): its offset 1 to
    /// the left is the concentric circle of radius 9, its offset to the right of radius 11
    /// (the closed form; a distance 1.05 misses it).
    #[test]
    fn a_circles_offsets_are_circles() {
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let arc = Curve::new(
            CurveKind::Quadratic,
            vec![
                glam::Vec4::new(10.0, 0.0, 0.0, 1.0),
                glam::Vec4::new(10.0 * h, 10.0 * h, 0.0, h),
                glam::Vec4::new(0.0, 10.0, 0.0, 1.0),
            ],
            vec![],
        )
        .unwrap();
        let tolerance = 1e-4;
        for (d, radius) in [(1.0, 9.0), (-1.0, 11.0)] {
            let out = sampled(&offset(&arc, d, tolerance).unwrap(), tolerance);
            let worst = out
                .iter()
                .map(|p| (p.length() - radius).abs())
                .fold(0.0, f64::max);
            // (f32 points: the circle itself is exact to about 1e-6 of its radius.)
            assert!(worst <= tolerance + 2e-5, "d {d}: {worst}");
            let wrong = offset(&arc, 1.05 * d, tolerance).unwrap();
            let off = sampled(&wrong, tolerance)
                .iter()
                .map(|p| (p.length() - radius).abs())
                .fold(0.0, f64::max);
            assert!(off > 10.0 * tolerance);
        }
    }

    #[test]
    fn bad_arguments_and_no_length() {
        let p = glam::Vec4::new(1.0, 1.0, 0.0, 1.0);
        let dot = Curve::new(CurveKind::Cubic, vec![p; 4], vec![]).unwrap();
        assert_eq!(offset(&dot, 1.0, 0.1).unwrap_err(), OffsetError::NoLength);
        let q = glam::Vec4::new(2.0, 3.0, 0.0, 1.0);
        let line = Curve::new(CurveKind::Line, vec![p, q], vec![]).unwrap();
        assert!(matches!(
            offset(&line, f64::NAN, 0.1),
            Err(OffsetError::Arguments { .. })
        ));
        assert!(matches!(
            offset(&line, 1.0, 0.0),
            Err(OffsetError::Arguments { .. })
        ));
    }
}
