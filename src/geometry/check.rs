//! `vkcurves check`: what a curve really is (beyond the book): its arc length, its tight
//! bounding box, the continuity at every weld, and its cusps.
//!
//! Everything is computed in f64 on the Bezier form of each segment
//! ([`CurveF64::bezier_segments`]), on the projected point `q = (x, y, z) / w`:
//!
//! * **bounding box**: the segment ends plus every zero of `x'` and `y'` inside a segment
//!   (sign changes of the projected derivative on a fine grid, refined by bisection), not the
//!   control hull;
//! * **welds** (the ends of a spline's segments, inside the curve): the jumps `|dq|`,
//!   `|dq'|`, `|dq''|` in the global t between the two sides, and the highest of
//!   C0 < G1 < C1 < G2 < C2 that holds within [`TOLERANCE`] relative (G1: equal unit
//!   tangents; G2: G1 and equal curvature vectors). A path's move-to is a weld whose
//!   continuity is "none";
//! * **cusps**: parameters where `q' = 0` (local minima of `|q'|^2` refined by golden-section
//!   search, kept where `|q'|` is below [`TOLERANCE`] of the segment's largest speed);
//! * **stationary stretches**: runs of whole segments along which the curve does not move
//!   (all of a segment's Bezier points project to one point; a curve whose points are all
//!   equal is one such stretch). `q' = 0` all along one, so it is reported once as its
//!   `[t0, t1]`, its two ends are its cusps, and no extremum, inflection, curvature or
//!   self-crossing is reported inside it: every kind and segment count gives the same
//!   answer for a point (cusps at 0 and 1).
//!
//! The book claims its composite Bezier spline is C2 at its welds (erratum 4); this is how
//! to see that it is C1 (Hermite, aligned handles) or only C0/G1 in general.

use crate::geometry::analysis::{Extrema, MaxCurvature};
use crate::geometry::bezier::{at, minima};
use crate::geometry::cpu::arclength::ArcLength;
use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::curve::{Curve, CurveKind};
use glam::DVec3;
use serde::Serialize;

pub use crate::geometry::bezier::TOLERANCE;

/// One weld's continuity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Continuity {
    /// Not even C0 (a path's move-to).
    #[serde(rename = "none")]
    None,
    /// Continuous position.
    C0,
    /// Equal unit tangents.
    G1,
    /// Continuous first derivative.
    C1,
    /// G1 and equal curvature vectors.
    G2,
    /// Continuous first and second derivatives.
    C2,
}

impl std::fmt::Display for Continuity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match self {
            Continuity::None => "none",
            Continuity::C0 => "C0",
            Continuity::G1 => "G1",
            Continuity::C1 => "C1",
            Continuity::G2 => "G2",
            Continuity::C2 => "C2",
        };
        f.write_str(s)
    }
}

/// A weld: where two segments meet, inside the curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Weld {
    /// Its global parameter.
    pub t: f64,
    /// The highest continuity that holds within [`TOLERANCE`].
    pub continuity: Continuity,
    /// `|dq|`, `|dq'|`, `|dq''|` across it (derivatives in the global t).
    pub jump: [f64; 3],
}

/// What `check` reports of one curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CurveReport {
    /// The curve's index in the scene.
    pub index: usize,
    /// Its kind's name, as the scene spells it.
    pub kind: String,
    /// Segments it has.
    pub segments: u32,
    /// Arc length of the projected curve (world units).
    pub length: f64,
    /// `[x0, y0, x1, y1]` of the projected curve.
    pub bbox: [f64; 4],
    /// Every interior weld, in order.
    pub welds: Vec<Weld>,
    /// Parameters where the derivative vanishes (a stationary stretch: its two ends).
    pub cusps: Vec<f64>,
    /// `[t0, t1]` ranges of whole segments along which the curve stands still (a curve whose
    /// points are all equal: `[[0, 1]]`).
    pub stationary: Vec<[f64; 2]>,
    /// Parameters where the signed curvature changes sign ([`crate::geometry::analysis::inflections`]).
    pub inflections: Vec<f64>,
    /// Parameters where `dx/dt`, `dy/dt` change sign ([`crate::geometry::analysis::extrema`]).
    pub extrema: Extrema,
    /// The largest `|curvature|` away from cusps and where; null for a straight curve.
    pub curvature: Option<MaxCurvature>,
    /// `[min, max]` of a width profile's stroke width, pixels (absent for a constant width:
    /// a scene's, not the curve's, so set by the caller; see [`CurveReport::with_profile`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<[f32; 2]>,
}

impl CurveReport {
    /// The report with the range of `profile`'s widths (the scene curve's `profile`).
    pub fn with_profile(mut self, profile: Option<&crate::geometry::width::WidthProfile>) -> Self {
        self.width = profile.map(|p| [p.min_width(), p.max_width()]);
        self
    }
}

fn near(a: DVec3, b: DVec3, scale: f64) -> bool {
    (a - b).length() <= TOLERANCE * scale.max(f64::MIN_POSITIVE)
}

/// The highest continuity of the two sides `l` and `r` (value, d1, d2), with `size` the
/// curve's coordinate scale and `k` its segment count: derivatives are compared relative to
/// the larger side, but at least to `size k^j` (the scale of a j-th derivative in the global
/// t), so that two sides both near zero (an inflection) count as equal.
fn continuity(l: [DVec3; 3], r: [DVec3; 3], size: f64, k: f64) -> Continuity {
    if !near(l[0], r[0], size) {
        return Continuity::None;
    }
    let speed = l[1].length().max(r[1].length()).max(size * k);
    let accel = l[2].length().max(r[2].length()).max(size * k * k);
    let c1 = near(l[1], r[1], speed);
    let c2 = c1 && near(l[2], r[2], accel);
    let unit = |v: DVec3| v.normalize_or_zero();
    // With a zero derivative on either side (a cusp at the weld) no tangent is defined.
    let g1 = l[1].length() > TOLERANCE * speed
        && r[1].length() > TOLERANCE * speed
        && near(unit(l[1]), unit(r[1]), 1.0);
    // The curvature vector (q'' - (q''.T) T) / |q'|^2.
    let kappa = |d: [DVec3; 3]| {
        let t = unit(d[1]);
        (d[2] - t * d[2].dot(t)) / d[1].length_squared()
    };
    let g2 = g1 && {
        let (kl, kr) = (kappa(l), kappa(r));
        near(kl, kr, kl.length().max(kr.length()).max(1.0 / size))
    };
    match (c2, g2, c1, g1) {
        (true, ..) => Continuity::C2,
        (_, true, ..) => Continuity::G2,
        (_, _, true, _) => Continuity::C1,
        (.., true) => Continuity::G1,
        _ => Continuity::C0,
    }
}

/// The curve's own size: the extent (largest side of the box) of its projected points, so a
/// curve means the same at every scale (issue 32: an S-cubic scaled by 1e-13 is no point).
/// At least `1/64` of the points' magnitude, where rounding of the coordinates themselves
/// (64 ulps of them, against the `1e-12` of [`stands_still`]) is what remains of a curve
/// that does not move.
fn scale(curve: &Curve) -> f64 {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let mut magnitude: f64 = 0.0;
    for p in curve.points() {
        let q = p.as_dvec4().truncate() / f64::from(p.w);
        lo = lo.min(q);
        hi = hi.max(q);
        magnitude = magnitude.max(q.abs().max_element());
    }
    let extent = (hi - lo).max_element();
    let size = extent.max(magnitude / 64.0);
    if size.is_finite() && size > 0.0 {
        size
    } else {
        f64::MIN_POSITIVE
    }
}

/// Whether a segment's largest speed (global t) is nothing at the curve's scale: below
/// 1e-12 of `size k`, the speed of a segment crossing the whole curve.
fn stands_still(top_speed: f64, size: f64, k: f64) -> bool {
    top_speed <= 1e-12 * size * k
}

/// The largest `|q'|^2` of a segment on a grid of 65 parameters.
fn top_speed2(seg: &[glam::DVec4], k: f64) -> f64 {
    (0..=64)
        .map(|j| at(seg, f64::from(j) / 64.0, k)[1].length_squared())
        .fold(0.0, f64::max)
}

/// The stationary stretches of a curve (see the module doc): runs of whole segments that do
/// not move, as `[t0, t1]` in the global t, merged where they touch.
pub fn stationary(curve: &Curve) -> Vec<[f64; 2]> {
    let segments = CurveF64::new(curve).bezier_segments();
    let k = segments.len() as f64;
    let size = scale(curve);
    let mut out: Vec<[f64; 2]> = Vec::new();
    for (i, (_, seg)) in segments.iter().enumerate() {
        if stands_still(top_speed2(seg, k).sqrt(), size, k) {
            let (t0, t1) = (i as f64 / k, (i + 1) as f64 / k);
            match out.last_mut() {
                Some(last) if last[1] == t0 => last[1] = t1,
                _ => out.push([t0, t1]),
            }
        }
    }
    out
}

/// Whether `t` lies in one of `stretches` (ends included).
fn in_stretch(stretches: &[[f64; 2]], t: f64) -> bool {
    stretches.iter().any(|r| (r[0]..=r[1]).contains(&t))
}

/// Checks one curve.
pub fn check(index: usize, curve: &Curve) -> CurveReport {
    let c = CurveF64::new(curve);
    let segments = c.bezier_segments();
    let k = segments.len() as f64;
    let size = scale(curve);
    let global = |i: usize, s: f64| (i as f64 + s) / k;
    let mut cusps = Vec::new();
    let push_cusp = |cusps: &mut Vec<f64>, t: f64| {
        if cusps.last().map_or(true, |&l: &f64| (t - l).abs() > 1e-9) {
            cusps.push(t);
        }
    };
    let still = stationary(curve);
    for (i, (_, seg)) in segments.iter().enumerate() {
        let top = top_speed2(seg, k);
        if stands_still(top.sqrt(), size, k) {
            // A stationary stretch: its ends are its cusps, nothing inside it.
            if still.iter().any(|r| r[0] == global(i, 0.0)) {
                push_cusp(&mut cusps, global(i, 0.0));
            }
            if still.iter().any(|r| r[1] == global(i, 1.0)) {
                push_cusp(&mut cusps, global(i, 1.0));
            }
            continue;
        }
        let speed2 = |s: f64| at(seg, s, k)[1].length_squared();
        for (s, v) in minima(speed2) {
            if v.sqrt() <= TOLERANCE * top.sqrt() {
                // Ends of a segment count once, at exactly 0 or 1.
                let t = match s {
                    s if s < 1e-9 => global(i, 0.0),
                    s if s > 1.0 - 1e-9 => global(i, 1.0),
                    s => global(i, s),
                };
                push_cusp(&mut cusps, t);
            }
        }
    }
    let gaps: Vec<u32> = curve.subpaths().iter().skip(1).copied().collect();
    let welds = (1..segments.len())
        .map(|i| {
            let l = at(&segments[i - 1].1, 1.0, k);
            let r = at(&segments[i].1, 0.0, k);
            let jump = [0, 1, 2].map(|j| (l[j] - r[j]).length());
            let continuity = if gaps.contains(&(i as u32)) {
                Continuity::None
            } else {
                continuity(l, r, size, k)
            };
            Weld {
                t: i as f64 / k,
                continuity,
                jump,
            }
        })
        .collect();
    let outside =
        |ts: Vec<f64>| -> Vec<f64> { ts.into_iter().filter(|&t| !in_stretch(&still, t)).collect() };
    let extrema = crate::geometry::analysis::extrema(curve);
    CurveReport {
        index,
        kind: curve.kind().name().to_string(),
        segments: curve.segments(),
        length: ArcLength::new(curve).total(),
        bbox: crate::geometry::analysis::bounding_box(curve),
        welds,
        cusps,
        inflections: outside(crate::geometry::analysis::inflections(curve)),
        extrema: Extrema {
            x: outside(extrema.x),
            y: outside(extrema.y),
        },
        // A curve that never moves has no curvature anywhere.
        curvature: crate::geometry::analysis::max_curvature(curve)
            .filter(|c| !in_stretch(&still, c.t)),
        width: None,
        stationary: still,
    }
}

/// `check`'s text output: one block per curve, then the intersections.
pub fn to_text(reports: &[CurveReport], intersections: &[SceneIntersection]) -> String {
    let mut out = String::new();
    for r in reports {
        out += &format!(
            "curve {}: {}, {} segment{}, length {:.6}, bbox x {:.6} .. {:.6}, y {:.6} .. {:.6}\n",
            r.index,
            r.kind,
            r.segments,
            if r.segments == 1 { "" } else { "s" },
            r.length,
            r.bbox[0],
            r.bbox[2],
            r.bbox[1],
            r.bbox[3]
        );
        if !r.welds.is_empty() {
            out += "  weld t      continuity  |dP|        |dP'|       |dP''|\n";
            for w in &r.welds {
                // An exact 0 is `0`, not `0.0000e0`.
                let jump = |x: f64| {
                    if x == 0.0 {
                        "0".to_string()
                    } else {
                        format!("{x:.4e}")
                    }
                };
                out += &format!(
                    "  {:<10.7} {:<11} {:<11} {:<11} {}\n",
                    w.t,
                    w.continuity.to_string(),
                    jump(w.jump[0]),
                    jump(w.jump[1]),
                    jump(w.jump[2])
                );
            }
        }
        let list = |ts: &[f64]| {
            ts.iter()
                .map(|t| format!("{t:.7}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if !r.cusps.is_empty() {
            out += &format!("  cusps at t = {}\n", list(&r.cusps));
        }
        for s in &r.stationary {
            let whole = if s[0] == 0.0 && s[1] == 1.0 {
                " (the whole curve is one point)"
            } else {
                ""
            };
            out += &format!("  stands still for t = {:.7} .. {:.7}{whole}\n", s[0], s[1]);
        }
        if !r.inflections.is_empty() {
            out += &format!("  inflections at t = {}\n", list(&r.inflections));
        }
        for (axis, ts) in [("x", &r.extrema.x), ("y", &r.extrema.y)] {
            if !ts.is_empty() {
                out += &format!("  {axis} extrema at t = {}\n", list(ts));
            }
        }
        if let Some(c) = r.curvature {
            out += &format!("  largest |curvature| {:.6} at t = {:.7}\n", c.max_abs, c.t);
        }
        if let Some([lo, hi]) = r.width {
            out += &format!("  width: [{lo}, {hi}] px (a width profile)\n");
        }
    }
    for x in intersections {
        out += &format!(
            "curves {} and {} meet at t = {:.7} and {:.7}, point ({:.6}, {:.6}){}\n",
            x.curves[0],
            x.curves[1],
            x.t[0],
            x.t[1],
            x.point[0],
            x.point[1],
            if x.tangent { ", touching" } else { "" }
        );
    }
    out
}

/// Where two curves of a scene (or one with itself) meet.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneIntersection {
    /// The curves' indices, `i <= j`.
    pub curves: [usize; 2],
    /// Their global parameters there (for `i = j`, the smaller first).
    pub t: [f64; 2],
    /// The point (x, y).
    pub point: [f64; 2],
    /// The curves touch rather than cross (present only then).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub tangent: bool,
}

/// Every crossing between curves of a scene and of each curve with itself
/// ([`crate::geometry::analysis::all_intersections`]).
pub fn scene_intersections(curves: &[&Curve]) -> Vec<SceneIntersection> {
    let all = crate::geometry::analysis::all_intersections(curves);
    // A stationary stretch is not a curve meeting itself.
    let still: Vec<Vec<[f64; 2]>> = curves.iter().map(|c| stationary(c)).collect();
    all.into_iter()
        .filter(|(i, j, x)| {
            i != j
                || !still[*i]
                    .iter()
                    .any(|r| x.t.iter().all(|&t| (r[0]..=r[1]).contains(&t)))
        })
        .map(|(i, j, x)| SceneIntersection {
            curves: [i, j],
            t: x.t,
            point: x.point,
            tangent: x.tangent,
        })
        .collect()
}

/// `check --json`: `{"curves":[...],"intersections":[...]}`.
pub fn to_json(reports: &[CurveReport], intersections: &[SceneIntersection]) -> String {
    #[derive(Serialize)]
    struct All<'a> {
        curves: &'a [CurveReport],
        intersections: &'a [SceneIntersection],
    }
    serde_json::to_string(&All {
        curves: reports,
        intersections,
    })
    .expect("plain data")
}

/// Whether `kind` has welds (segments joined inside the curve).
pub fn has_welds(kind: CurveKind) -> bool {
    kind.is_spline()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    fn v(x: f32, y: f32) -> Vec4 {
        Vec4::new(x, y, 0.0, 1.0)
    }

    fn book_spline() -> Curve {
        let p = [
            (1., 1.),
            (1.5, 4.),
            (3., 5.),
            (4., 3.5),
            (5., 2.),
            (6., 1.),
            (7., 2.5),
            (8., 4.),
            (9.5, 5.),
            (10., 2.),
        ];
        Curve::new(
            CurveKind::BezierSpline,
            p.iter().map(|&(x, y)| v(x, y)).collect(),
            vec![],
        )
        .unwrap()
    }

    /// The book's spline (fig. 4.16, aligned handles at equal distances) is C1, not C2
    /// (erratum 4); the B-spline on the same points is C2.
    #[test]
    fn book_spline_is_c1_and_bspline_c2() {
        let r = check(0, &book_spline());
        assert_eq!(r.welds.len(), 2);
        for w in &r.welds {
            assert_eq!(w.continuity, Continuity::C1, "{w:?}");
            assert!(w.jump[2] > 1.0, "{w:?}");
        }
        let b = Curve::new(CurveKind::BSpline, book_spline().points().to_vec(), vec![]).unwrap();
        let r = check(0, &b);
        assert_eq!(r.welds.len(), 6);
        assert!(
            r.welds.iter().all(|w| w.continuity == Continuity::C2),
            "{:?}",
            r.welds
        );
    }

    #[test]
    fn each_level_is_found() {
        // A kink: C0.
        let kink = Curve::new(
            CurveKind::BezierSpline,
            vec![
                v(0., 0.),
                v(1., 1.),
                v(2., 1.),
                v(3., 0.),
                v(4., 1.),
                v(5., 1.),
                v(6., 0.),
            ],
            vec![],
        )
        .unwrap();
        assert_eq!(check(0, &kink).welds[0].continuity, Continuity::C0);
        // Aligned handles of unequal length: G1.
        let g1 = Curve::new(
            CurveKind::BezierSpline,
            vec![
                v(0., 0.),
                v(1., 1.),
                v(2., 1.),
                v(3., 1.),
                v(5., 1.),
                v(6., 2.),
                v(7., 0.),
            ],
            vec![],
        )
        .unwrap();
        assert_eq!(check(0, &g1).welds[0].continuity, Continuity::G1);
        // Uniform Catmull-Rom: C1; centripetal with unequal chords: G1 in the global t.
        let p = vec![v(0., 0.), v(1., 2.), v(4., 2.5), v(5., 0.)];
        let cr = Curve::new(CurveKind::CatmullRom, p.clone(), vec![]).unwrap();
        assert!(check(0, &cr)
            .welds
            .iter()
            .all(|w| w.continuity == Continuity::C1));
        let centripetal = cr.with_alpha(0.5).unwrap();
        assert!(check(0, &centripetal)
            .welds
            .iter()
            .all(|w| w.continuity == Continuity::G1));
        // A path's move-to: none.
        let d = crate::geometry::svg_path::parse("M 0 0 L 1 0 M 5 5 L 6 5", 10).unwrap();
        let pts = d
            .segments
            .iter()
            .flatten()
            .map(|q| v(q.x as f32, q.y as f32))
            .collect();
        let path = Curve::path(pts, d.subpaths).unwrap();
        assert_eq!(check(0, &path).welds[0].continuity, Continuity::None);
    }

    /// The tight box, not the control hull: (0,0) (1,3) (3,3) (4,0) peaks at y = 2.25.
    #[test]
    fn bbox_is_tight() {
        let c = Curve::new(
            CurveKind::Cubic,
            vec![v(0., 0.), v(1., 3.), v(3., 3.), v(4., 0.)],
            vec![],
        )
        .unwrap();
        let b = check(0, &c).bbox;
        assert!(
            (b[3] - 2.25).abs() < 1e-12 && b[0] == 0.0 && b[2] == 4.0 && b[1] == 0.0,
            "{b:?}"
        );
    }

    #[test]
    fn cusps_are_found_once() {
        let cusp = Curve::new(
            CurveKind::Cubic,
            vec![v(0., 0.), v(4., 4.), v(0., 4.), v(4., 0.)],
            vec![],
        )
        .unwrap();
        let r = check(0, &cusp);
        assert_eq!(r.cusps.len(), 1, "{:?}", r.cusps);
        assert!((r.cusps[0] - 0.5).abs() < 1e-6);
        // Negative control: a plain arch has none.
        let arch = Curve::new(
            CurveKind::Cubic,
            vec![v(0., 0.), v(1., 3.), v(3., 3.), v(4., 0.)],
            vec![],
        )
        .unwrap();
        assert!(check(0, &arch).cusps.is_empty());
    }

    /// A curve whose points are all equal stands still from 0 to 1 whatever its kind and
    /// segment count: cusps at 0 and 1 exactly, and no extrema, inflections, curvature or
    /// self-crossings (before, a line said cusp 1 only, a spline 0.5 and 1, and every grid
    /// point was an extremum).
    #[test]
    fn a_point_reports_the_same_for_every_kind() {
        for kind in CurveKind::ALL {
            // Two segments where the kind has segments.
            let rule = kind.facts().points;
            let n = rule.per_segment * 2 + rule.extra;
            let c = match kind.facts().extra {
                crate::geometry::cpu::kind::Extra::PathData => {
                    Curve::path(vec![v(2., 3.); n], vec![0]).unwrap()
                }
                crate::geometry::cpu::kind::Extra::Velocities => {
                    Curve::new(kind, vec![v(2., 3.); n], vec![Vec4::ZERO; n]).unwrap()
                }
                _ => Curve::new(kind, vec![v(2., 3.); n], vec![]).unwrap(),
            };
            let r = check(0, &c);
            assert_eq!(r.cusps, vec![0.0, 1.0], "{kind:?}");
            assert_eq!(r.stationary, vec![[0.0, 1.0]], "{kind:?}");
            assert!(
                r.extrema.x.is_empty() && r.extrema.y.is_empty(),
                "{kind:?} {r:?}"
            );
            assert!(
                r.inflections.is_empty() && r.curvature.is_none(),
                "{kind:?}"
            );
            assert!(scene_intersections(&[&c]).is_empty(), "{kind:?}");
            assert!(to_text(&[r], &[]).contains("the whole curve is one point"));
        }
        // One stationary segment inside a moving spline: its ends are cusps, the rest moves.
        let p = [
            (0., 0.),
            (1., 1.),
            (2., 1.),
            (3., 0.),
            (3., 0.),
            (3., 0.),
            (3., 0.),
        ];
        let c = Curve::new(
            CurveKind::BezierSpline,
            p.iter().map(|&(x, y)| v(x, y)).collect(),
            vec![],
        )
        .unwrap();
        let r = check(0, &c);
        assert_eq!(r.stationary, vec![[0.5, 1.0]]);
        assert_eq!(r.cusps, vec![0.5, 1.0]);
        assert_eq!(r.extrema.y.len(), 1, "{:?}", r.extrema);
        // Negative control: a moving curve has no stationary stretch.
        assert!(check(0, &book_spline()).stationary.is_empty());
    }

    /// Issue 32 item 9: a curve means the same at every scale. An S-cubic scaled by 1e-13
    /// (normal f32 values) was "one point" with no inflection or extrema, because the
    /// still-test's scale was its largest coordinate, w = 1 included: now the curve's own
    /// extent. Scaled by 1e-13, 1e-30 and 1e13, and moved far from the origin, the report
    /// is the unscaled one's (within the f32 rounding of the scaled points); a point stays a point at every scale (the negative control).
    #[test]
    fn a_curve_reports_the_same_at_every_scale() {
        let s_cubic = |scale: f32, shift: f32| {
            let q = [(0., 0.), (1., 1.), (2., -1.), (3., 0.)];
            Curve::new(
                CurveKind::Cubic,
                q.iter()
                    .map(|&(x, y)| v(x * scale + shift, y * scale))
                    .collect(),
                vec![],
            )
            .unwrap()
        };
        let base = check(0, &s_cubic(1.0, 0.0));
        assert_eq!(base.inflections.len(), 1);
        assert_eq!(base.extrema.y.len(), 2);
        for (scale, shift) in [(1e-13, 0.0), (1e-30, 0.0), (1e13, 0.0), (1.0, 1000.0)] {
            let r = check(0, &s_cubic(scale, shift));
            let what = format!("scale {scale:e}, shift {shift}");
            assert!(
                r.stationary.is_empty() && r.cusps.is_empty(),
                "{what}: {r:?}"
            );
            assert_eq!(r.inflections.len(), 1, "{what}: {r:?}");
            assert!(
                (r.inflections[0] - base.inflections[0]).abs() < 1e-6,
                "{what}: {r:?} vs {base:?}"
            );
            assert_eq!(r.extrema.y.len(), 2, "{what}: {r:?}");
            for (a, b) in r.extrema.y.iter().zip(&base.extrema.y) {
                assert!((a - b).abs() < 1e-6, "{what}: {r:?}");
            }
            let rel = (r.length / f64::from(scale) - base.length).abs() / base.length;
            assert!(rel < 1e-6, "{what}: length {}", r.length);
            let k = r.curvature.expect("curved");
            assert!(
                (k.max_abs * f64::from(scale) / base.curvature.unwrap().max_abs - 1.0).abs() < 1e-6
            );
        }
        // Nor does it meet itself at any scale (intersection tolerances were absolute below 1).
        for scale in [1e-13f32, 1.0, 1e13] {
            let c = s_cubic(scale, 0.0);
            assert!(scene_intersections(&[&c]).is_empty(), "{scale:e}");
        }
        for scale in [1e-13f32, 1.0, 1e13] {
            let point =
                Curve::new(CurveKind::Cubic, vec![v(2. * scale, 3. * scale); 4], vec![]).unwrap();
            assert_eq!(check(0, &point).stationary, vec![[0.0, 1.0]], "{scale:e}");
        }
    }

    #[test]
    fn json_has_the_documented_shape() {
        let j = to_json(&[check(0, &book_spline())], &[]);
        assert!(
            j.starts_with(
                "{\"curves\":[{\"index\":0,\"kind\":\"bezier-spline\",\"segments\":3,\"length\":"
            ),
            "{j}"
        );
        assert!(j.contains("\"continuity\":\"C1\""), "{j}");
    }
}
