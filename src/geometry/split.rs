//! Cutting a curve at global parameters into pieces given by exact control points.
//!
//! Every kind is cut on its Bezier form ([`CurveF64::bezier_segments`], f64). The part of a
//! degree-n Bezier segment between its own parameters `s0 < s1` is again a Bezier curve of
//! degree n, whose j-th control point is the blossom (polar form) of the segment at
//! `(s0 [n - j times], s1 [j times])`: de Casteljau's algorithm with `s0` in the first
//! `n - j` levels and `s1` in the rest (Ramshaw, "Blossoms are polar forms", 1989; Farin,
//! "Curves and Surfaces for CAGD", ch. 4). The first and last points are de Casteljau's
//! P(s0) and P(s1) by the same operations, so neighbouring pieces share their welds bit for
//! bit.
//!
//! What each kind becomes:
//!
//! * `line`, `quadratic`, `cubic`, `quintic`: the same kind (the same degree);
//! * `bezier-spline`: a `bezier-spline` of the segments the piece crosses, the first and
//!   last cut; `path`: a `path`, its move-tos kept;
//! * `hermite`: a `hermite` spline whose velocities are rescaled to each piece segment's own
//!   parameter, `V' = (s1 - s0) V`. A Hermite weld has one velocity for both of its
//!   segments, so this is exact only where the two segments beside every interior weld of
//!   the piece span equal parameter lengths (a piece within one segment, or cut at welds);
//!   any other piece is written as its exact `bezier-spline` instead;
//! * `catmull-rom`, `bspline`: a `path` of the cubic segments (a `bezier-spline` where a
//!   point has z != 0 or w != 1, which path data cannot hold).
//!
//! A spline's piece has a segment per original (part of a) segment, so its own global
//! parameter `u` maps to the original's `t` piecewise linearly ([`Piece::original_t`]).
//!
//! Precision: the f64 pieces ([`Piece::exact`]) equal the original at the matching t within
//! 1e-12 relative (issue 20's bound; measured 2.2e-15). A scene holds its points as f32, so
//! [`Piece::curve`], and the scene `vkcurves split` writes, are those pieces rounded to f32,
//! about 6e-8 relative per coordinate: fine for drawing, but within f32 rounding of the
//! original, not 1e-12. It shows most in the kinds converted to cubics (`catmull-rom`,
//! `bspline`), whose written points are all new: a cut at x = 3.5859232332641975 is written
//! 3.5859232. For the f64 pieces, use [`Curve::split_at`] from the library.

use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::curve::{Curve, CurveError, CurveKind};
use glam::DVec4;
use thiserror::Error;

/// Why a curve cannot be cut where asked.
#[derive(Debug, Error, PartialEq)]
pub enum SplitError {
    /// A cut outside (0, 1), or not finite.
    #[error("cut parameters must lie strictly between 0 and 1, got {0}")]
    OutOfRange(f64),
    /// Cuts not strictly rising.
    #[error("cut parameters must rise: {0} is followed by {1}")]
    NotRising(f64, f64),
    /// A piece rounded to f32 is not a valid curve.
    #[error("a piece is not a valid curve: {0}")]
    Curve(#[from] CurveError),
}

/// One piece of a cut curve ([`Curve::split_at`]).
#[derive(Clone, Debug)]
pub struct Piece {
    /// The piece as a curve (its points rounded to f32, as a scene holds them).
    pub curve: Curve,
    /// The same piece with its control points in f64, before rounding.
    pub exact: CurveF64,
    /// The original's global t at the piece's segment boundaries (segments + 1 values,
    /// the first and last the cuts).
    pub knots: Vec<f64>,
}

impl Piece {
    /// The original's global t at the piece's own global parameter `u`: linear within each
    /// of the piece's segments.
    pub fn original_t(&self, u: f64) -> f64 {
        let m = self.knots.len() - 1;
        let f = u.clamp(0.0, 1.0) * m as f64;
        let j = (f.floor() as usize).min(m - 1);
        let s = f - j as f64;
        self.knots[j] * (1.0 - s) + self.knots[j + 1] * s
    }
}

/// The part of the Bezier segment `p` between its parameters `s0` and `s1`, by blossoming.
pub(crate) fn subsegment(p: &[DVec4], s0: f64, s1: f64) -> Vec<DVec4> {
    let n = p.len() - 1;
    (0..=n)
        .map(|j| {
            let mut q = p.to_vec();
            for level in 1..=n {
                let s = if level <= n - j { s0 } else { s1 };
                for i in 0..=n - level {
                    q[i] = q[i].lerp(q[i + 1], s);
                }
            }
            q[0]
        })
        .collect()
}

impl Curve {
    /// The curve cut at the global parameters `cuts` (rising, each strictly inside 0..1)
    /// into `cuts.len() + 1` pieces, in order. Each piece evaluated at its own parameter
    /// `u` is the original at [`Piece::original_t`]`(u)` (exactly, up to f64 rounding, in
    /// [`Piece::exact`]); what each kind becomes is in this module's documentation.
    ///
    /// ```
    /// use glam::Vec4;
    /// use vkcurves::{Curve, CurveKind};
    /// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
    /// let cubic = Curve::new(CurveKind::Cubic, vec![p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)], vec![])?;
    /// let pieces = cubic.split_at(&[0.5])?;
    /// assert_eq!(pieces.len(), 2);
    /// // The halves of this cubic, by de Casteljau at 1/2.
    /// assert_eq!(pieces[0].curve.points(), &[p(0.0, 0.0), p(0.5, 1.0), p(1.25, 1.5), p(2.0, 1.5)]);
    /// assert_eq!(pieces[1].original_t(0.5), 0.75);
    /// # Ok::<(), vkcurves::split::SplitError>(())
    /// ```
    pub fn split_at(&self, cuts: &[f64]) -> Result<Vec<Piece>, SplitError> {
        if let Some(&bad) = cuts.iter().find(|t| !(**t > 0.0 && **t < 1.0)) {
            return Err(SplitError::OutOfRange(bad));
        }
        if let Some(w) = cuts.windows(2).find(|w| w[0] >= w[1]) {
            return Err(SplitError::NotRising(w[0], w[1]));
        }
        let segments: Vec<Vec<DVec4>> = CurveF64::new(self)
            .bezier_segments()
            .into_iter()
            .map(|(_, p)| p)
            .collect();
        let k = segments.len();
        // Where a piece starts: the segment and its s in [0, 1); where one ends: in (0, 1].
        let locate = |t: f64, end: bool| -> (usize, f64) {
            let f = t * k as f64;
            let i = (f.floor() as usize).min(k - 1);
            let s = f - i as f64;
            if end && s == 0.0 && i > 0 {
                (i - 1, 1.0)
            } else {
                (i, s)
            }
        };
        let bounds: Vec<f64> = std::iter::once(0.0)
            .chain(cuts.iter().copied())
            .chain(std::iter::once(1.0))
            .collect();
        bounds
            .windows(2)
            .map(|w| {
                let (ia, sa) = if w[0] == 0.0 {
                    (0, 0.0)
                } else {
                    locate(w[0], false)
                };
                let (ib, sb) = if w[1] == 1.0 {
                    (k - 1, 1.0)
                } else {
                    locate(w[1], true)
                };
                let mut subs = Vec::new();
                let mut lengths = Vec::new();
                let mut knots = vec![w[0]];
                for (i, seg) in segments.iter().enumerate().take(ib + 1).skip(ia) {
                    let s0 = if i == ia { sa } else { 0.0 };
                    let s1 = if i == ib { sb } else { 1.0 };
                    subs.push(subsegment(seg, s0, s1));
                    lengths.push(s1 - s0);
                    knots.push(if i == ib {
                        w[1]
                    } else {
                        (i + 1) as f64 / k as f64
                    });
                }
                self.piece(&subs, &lengths, ia, ib, knots)
            })
            .collect()
    }

    /// The piece made of the Bezier `subs` of segments `ia..=ib`, each spanning `lengths` of
    /// its segment's parameter.
    fn piece(
        &self,
        subs: &[Vec<DVec4>],
        lengths: &[f64],
        ia: usize,
        ib: usize,
        knots: Vec<f64>,
    ) -> Result<Piece, SplitError> {
        let joined = || -> Vec<DVec4> {
            let mut p = subs[0].clone();
            for s in &subs[1..] {
                p.extend_from_slice(&s[1..]);
            }
            p
        };
        let flat = || subs.iter().flatten().copied().collect::<Vec<DVec4>>();
        let planar = self.points().iter().all(|p| p.z == 0.0 && p.w == 1.0);
        let (kind, points, velocities, subpaths) = match self.kind() {
            CurveKind::Line | CurveKind::Quadratic | CurveKind::Cubic | CurveKind::Quintic => {
                (self.kind(), subs[0].clone(), vec![], vec![0])
            }
            CurveKind::BezierSpline => (CurveKind::BezierSpline, joined(), vec![], vec![0]),
            CurveKind::Path => {
                let starts = self
                    .subpaths()
                    .iter()
                    .map(|&s| s as usize)
                    .filter(|&s| s > ia && s <= ib)
                    .map(|s| (s - ia) as u32);
                let subpaths = std::iter::once(0).chain(starts).collect();
                (CurveKind::Path, flat(), vec![], subpaths)
            }
            CurveKind::Hermite
                if lengths
                    .windows(2)
                    .all(|l| (l[0] - l[1]).abs() <= 1e-12 * l[0].max(l[1])) =>
            {
                let mut welds: Vec<DVec4> = subs.iter().map(|s| s[0]).collect();
                let mut v: Vec<DVec4> = subs.iter().map(|s| 3.0 * (s[1] - s[0])).collect();
                let last = subs.last().expect("a piece has a segment");
                welds.push(last[3]);
                v.push(3.0 * (last[3] - last[2]));
                (CurveKind::Hermite, welds, v, vec![0])
            }
            CurveKind::Hermite => (CurveKind::BezierSpline, joined(), vec![], vec![0]),
            CurveKind::CatmullRom | CurveKind::BSpline if planar => {
                let two_d = flat()
                    .into_iter()
                    .map(|p| DVec4::new(p.x, p.y, 0.0, 1.0))
                    .collect();
                (CurveKind::Path, two_d, vec![], vec![0])
            }
            CurveKind::CatmullRom | CurveKind::BSpline => {
                (CurveKind::BezierSpline, joined(), vec![], vec![0])
            }
        };
        let f32s = |v: &[DVec4]| v.iter().map(|p| p.as_vec4()).collect::<Vec<_>>();
        let curve = if kind == CurveKind::Path {
            Curve::path(f32s(&points), subpaths)?
        } else {
            Curve::new(kind, f32s(&points), f32s(&velocities))?
        };
        Ok(Piece {
            curve,
            exact: CurveF64::from_inputs(kind, points, velocities),
            knots,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cpu::testing::{random_curve, Rng};

    /// The largest difference between each piece (f64, at its own u) and the original's
    /// own evaluation (its kind's function, not the Bezier form) at `map(piece, u)`, over
    /// 257 u per piece, relative to the curve's largest coordinate.
    fn worst(curve: &Curve, pieces: &[Piece], map: impl Fn(usize, f64) -> f64) -> f64 {
        let original = CurveF64::new(curve);
        let scale = curve
            .points()
            .iter()
            .chain(curve.velocities())
            .map(|p| f64::from(p.abs().max_element()))
            .fold(1.0, f64::max);
        let mut worst = 0.0f64;
        for (j, piece) in pieces.iter().enumerate() {
            for i in 0..=256 {
                let u = f64::from(i) / 256.0;
                let got = piece.exact.evaluate(u).p;
                let want = original.evaluate(map(j, u)).p;
                worst = worst.max((got - want).abs().max_element() / scale);
            }
        }
        worst
    }

    /// Seeded curves of every kind, 1 to 4 segments, cut at 1 to 4 random parameters (and at
    /// a weld): every piece equals the original at the matching t within 1e-12 relative.
    /// Negative controls: the piece read at the linear map of its ends (wrong where a
    /// spline piece's segments differ in length) and cuts moved by 1e-6 fail.
    #[test]
    fn pieces_equal_the_original_at_matching_t() {
        let mut rng = Rng::new(20);
        let (mut linear_failed, mut moved_failed, mut cases) = (0, 0, 0);
        let mut largest = 0.0f64;
        for kind in CurveKind::ALL {
            for segments in 1..=4 {
                for case in 0..6 {
                    let curve = random_curve(&mut rng, kind, segments);
                    let n = 1 + case % 4;
                    let mut cuts: Vec<f64> = (0..n).map(|_| rng.range(0.01, 0.99)).collect();
                    if case == 5 && segments > 1 {
                        cuts = vec![1.0 / segments as f64];
                    }
                    cuts.sort_by(f64::total_cmp);
                    cuts.dedup();
                    let pieces = curve.split_at(&cuts).unwrap();
                    assert_eq!(pieces.len(), cuts.len() + 1);
                    let err = worst(&curve, &pieces, |j, u| pieces[j].original_t(u));
                    assert!(err < 1e-12, "{kind} {segments} cuts {cuts:?}: {err:e}");
                    largest = largest.max(err);
                    // The f32 curve is the same piece rounded.
                    for p in &pieces {
                        let f = CurveF64::new(&p.curve);
                        for u in [0.0, 0.3, 1.0] {
                            let (a, b) = (f.evaluate(u).p, p.exact.evaluate(u).p);
                            let scale = b.abs().max_element().max(1.0);
                            assert!((a - b).abs().max_element() < 1e-5 * scale);
                        }
                    }
                    let linear = |j: usize, u: f64| {
                        let (a, b) = (pieces[j].knots[0], *pieces[j].knots.last().unwrap());
                        a + u * (b - a)
                    };
                    if worst(&curve, &pieces, linear) > 1e-9 {
                        linear_failed += 1;
                    }
                    // Pieces cut 1e-6 later, read where the true pieces lie.
                    let moved: Vec<f64> = cuts.iter().map(|t| t + 1e-6).collect();
                    let moved = curve.split_at(&moved).unwrap();
                    if worst(&curve, &moved, |j, u| pieces[j].original_t(u)) > 1e-9 {
                        moved_failed += 1;
                    }
                    cases += 1;
                }
            }
        }
        println!("{cases} cases: worst {largest:e}; linear map failed {linear_failed}");
        assert_eq!(moved_failed, cases, "every moved cut is seen");
        assert!(
            linear_failed > 40,
            "the linear map fails spline pieces: {linear_failed}"
        );
    }

    /// What each kind becomes, and that the pieces meet: each piece starts where the one
    /// before it ends, bit for bit.
    #[test]
    fn kinds_of_pieces() {
        use CurveKind::*;
        let mut rng = Rng::new(7);
        for (kind, at, want) in [
            (Cubic, vec![0.25, 0.5], vec![Cubic; 3]),
            (Quintic, vec![0.5], vec![Quintic; 2]),
            (BezierSpline, vec![0.4], vec![BezierSpline; 2]),
            (Path, vec![0.4], vec![Path; 2]),
            // Within one segment, or at welds: Hermite stays Hermite.
            (
                Hermite,
                vec![0.1, 0.2, 1.0 / 3.0],
                vec![Hermite, Hermite, Hermite, Hermite],
            ),
            // A piece across a weld with a partial segment: its exact Bezier form.
            (Hermite, vec![0.5], vec![BezierSpline, BezierSpline]),
            (CatmullRom, vec![0.5], vec![BezierSpline; 2]),
            (BSpline, vec![0.5], vec![BezierSpline; 2]),
        ] {
            let curve = random_curve(&mut rng, kind, 3);
            let pieces = curve.split_at(&at).unwrap();
            let kinds: Vec<CurveKind> = pieces.iter().map(|p| p.curve.kind()).collect();
            // random_curve's points are 3D: catmull-rom and bspline pieces stay bezier-spline.
            assert_eq!(kinds, want, "{kind}");
            for w in pieces.windows(2) {
                let end = crate::geometry::cpu::curve::evaluate(&w[0].curve, 1.0).p;
                let start = w[1].curve.bezier_segments()[0].1[0];
                assert_eq!(end, start, "{kind}");
            }
        }
        let p = |x: f32, y: f32| glam::Vec4::new(x, y, 0.0, 1.0);
        let planar = Curve::new(
            CatmullRom,
            vec![p(0.0, 0.0), p(1.0, 2.0), p(3.0, 1.0), p(4.0, 3.0)],
            vec![],
        )
        .unwrap()
        .with_alpha(0.5)
        .unwrap();
        let pieces = planar.split_at(&[0.5]).unwrap();
        assert!(pieces.iter().all(|p| p.curve.kind() == Path));
        assert_eq!(pieces[0].curve.segments() + pieces[1].curve.segments(), 4);
    }

    #[test]
    fn subpaths_are_kept() {
        let scene = crate::Scene::parse(
            "[[curve]]\nkind = \"path\"\nd = \"M 0 0 L 1 0 L 1 1 M 5 5 L 6 5 L 6 6\"\n",
            "p.toml",
        )
        .unwrap();
        let path = &scene.curves[0].curve;
        let pieces = path.split_at(&[0.125]).unwrap();
        assert_eq!(pieces[0].curve.subpaths(), &[0]);
        assert_eq!(pieces[1].curve.subpaths(), &[0, 2]);
        // A cut at the move-to: the second piece starts the second subpath.
        let pieces = path.split_at(&[0.5]).unwrap();
        assert_eq!(pieces[0].curve.segments(), 2);
        assert_eq!(pieces[1].curve.subpaths(), &[0]);
    }

    #[test]
    fn bad_cuts_are_errors() {
        let curve = random_curve(&mut Rng::new(1), CurveKind::Cubic, 1);
        for (cuts, want) in [
            (vec![0.0], SplitError::OutOfRange(0.0)),
            (vec![1.0], SplitError::OutOfRange(1.0)),
            (vec![f64::NAN], SplitError::OutOfRange(f64::NAN)),
            (vec![0.5, 0.5], SplitError::NotRising(0.5, 0.5)),
            (vec![0.6, 0.5], SplitError::NotRising(0.6, 0.5)),
        ] {
            let e = curve.split_at(&cuts).unwrap_err();
            assert_eq!(e.to_string(), want.to_string());
        }
        assert_eq!(curve.split_at(&[]).unwrap().len(), 1);
    }
}
