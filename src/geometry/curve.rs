//! A validated curve value: its kind's facts are in [`crate::geometry::cpu::kind`]'s table.

pub use crate::geometry::cpu::kind::CurveKind;
use crate::geometry::cpu::kind::{CurveInputs, Extra, OnCurve};

use crate::limits::MAX_SEGMENTS;
use glam::Vec4;
use thiserror::Error;

/// Why a curve is invalid.
///
/// ```
/// use vkcurves::{Curve, CurveError, CurveKind};
/// let two = vec![glam::Vec4::W; 2];
/// let e = Curve::new(CurveKind::Cubic, two, vec![]).unwrap_err();
/// assert!(matches!(e, CurveError::PointCount { got: 2, .. }));
/// assert_eq!(e.to_string(), "a cubic curve needs 4 points, got 2");
/// ```
#[derive(Debug, Error, PartialEq)]
pub enum CurveError {
    /// The points do not fit the kind (or its k-segment form).
    #[error("a {kind} curve needs {} points, got {got}", kind.expected_points())]
    PointCount {
        /// The curve's kind.
        kind: CurveKind,
        /// Points given.
        got: usize,
    },
    /// More segments than the shaders' `MAX_SEGMENTS`.
    #[error("a {kind} spline may have at most {MAX_SEGMENTS} segments, got {got}")]
    TooManySegments {
        /// The curve's kind.
        kind: CurveKind,
        /// Segments the points make.
        got: usize,
    },
    /// A Hermite spline's velocities do not match its welds one for one.
    #[error(
        "a hermite spline needs one velocity per weld: {welds} welds, {velocities} velocities"
    )]
    VelocityCount {
        /// Welds (points) given.
        welds: usize,
        /// Velocities given.
        velocities: usize,
    },
    /// Velocities given to a kind that has none.
    #[error("velocities are only used by hermite splines, not by a {kind} curve")]
    UnexpectedVelocities {
        /// The curve's kind.
        kind: CurveKind,
    },
    /// A coordinate is NaN or infinite.
    #[error("{what} {index} is not finite ({value})")]
    NotFinite {
        /// Which list: "point" or "velocity".
        what: &'static str,
        /// Its index in its list.
        index: usize,
        /// The offending value.
        value: Vec4,
    },
    /// The curve's Bezier form (the reflected ends of a Catmull-Rom spline, a B-spline's
    /// Bezier points, Hermite handles) overflows f32.
    #[error(
        "the {0} curve's derived control points overflow f32 (coordinates near 3.4e38): \
         scale the curve down"
    )]
    Overflow(CurveKind),
    /// Control points (of the Bezier form) whose w differ in sign: the projected curve
    /// passes through infinity where w crosses 0.
    #[error(
        "the points' w must all have one sign: where w crosses 0 the curve passes through \
         infinity"
    )]
    WSign,
    /// The points' |w| (of the Bezier form) differ by more than [`crate::limits::MAX_W_RATIO`]:
    /// the projected curve would reach coordinates f32 cannot evaluate it at, e.g. a w of
    /// 1e-30 beside ones of 1.
    #[error(
        "the points' w range from {lo:e} to {hi:e} in size; they must lie within a factor of \
         {:e} of each other (a w near 0 puts the point near infinity)",
        crate::limits::MAX_W_RATIO
    )]
    WRange {
        /// The smallest |w|.
        lo: f32,
        /// The largest |w|.
        hi: f32,
    },
    /// A Catmull-Rom alpha outside [0, 1].
    #[error("alpha must be 0 to 1 (0 uniform, 0.5 centripetal, 1 chordal), got {0}")]
    Alpha(f32),
    /// A path's subpath starts are not increasing from 0 within its segments.
    #[error("subpath starts {0:?} must rise from 0 within the path's segments")]
    Subpaths(Vec<u32>),
}

/// A curve whose point and velocity counts fit its kind and whose values are finite.
///
/// ```
/// use glam::Vec4;
/// use vkcurves::{Curve, CurveKind};
/// let p = |x, y| Vec4::new(x, y, 0.0, 1.0);
/// // Figure 4.16's spline has 3k + 1 = 10 points: three cubic segments.
/// let points: Vec<Vec4> = (0..10).map(|i| p(i as f32, (i % 3) as f32)).collect();
/// let spline = Curve::new(CurveKind::BezierSpline, points, vec![])?;
/// assert_eq!(spline.segments(), 3);
/// // Where the library evaluates it: the CPU reference here, the GPU with `Evaluator`.
/// assert_eq!(vkcurves::cpu::curve::evaluate(&spline, 1.0).p, p(9.0, 0.0));
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    kind: CurveKind,
    /// Control points, welds, or (path) 4 points per cubic segment.
    points: Vec<Vec4>,
    /// Hermite: the velocity at each weld.
    velocities: Vec<Vec4>,
    /// Catmull-Rom: the knot exponent.
    alpha: f32,
    /// Path: the first segment of each subpath (`[0]` for other kinds).
    subpaths: Vec<u32>,
    /// Catmull-Rom: the welds with reflected end neighbours, and per segment its three knot
    /// intervals, as the shader reads them (`glsl/curves/catmull_rom.glsl`).
    extended: Vec<Vec4>,
    knots: Vec<Vec4>,
}

impl Curve {
    /// Checks counts and finiteness. `velocities` must be empty except for hermite splines.
    /// A Catmull-Rom spline made here is uniform (see [`Curve::with_alpha`]); a path is one
    /// subpath (see [`Curve::path`]).
    pub fn new(
        kind: CurveKind,
        points: Vec<Vec4>,
        velocities: Vec<Vec4>,
    ) -> Result<Curve, CurveError> {
        let n = points.len();
        let Some(segments) = kind.segments_for(n) else {
            return Err(CurveError::PointCount { kind, got: n });
        };
        if segments > MAX_SEGMENTS {
            return Err(CurveError::TooManySegments {
                kind,
                got: segments,
            });
        }
        let takes_velocities = kind.facts().extra == Extra::Velocities;
        if takes_velocities && velocities.len() != n {
            return Err(CurveError::VelocityCount {
                welds: n,
                velocities: velocities.len(),
            });
        }
        if !takes_velocities && !velocities.is_empty() {
            return Err(CurveError::UnexpectedVelocities { kind });
        }
        for (what, list) in [("point", &points), ("velocity", &velocities)] {
            if let Some((index, &value)) = list.iter().enumerate().find(|(_, p)| !p.is_finite()) {
                return Err(CurveError::NotFinite { what, index, value });
            }
        }
        let mut curve = Curve {
            kind,
            points,
            velocities,
            alpha: 0.0,
            subpaths: vec![0],
            extended: Vec::new(),
            knots: Vec::new(),
        };
        curve.prepare()?;
        Ok(curve)
    }

    /// A Catmull-Rom spline with knot exponent `alpha` in [0, 1].
    pub fn with_alpha(mut self, alpha: f32) -> Result<Curve, CurveError> {
        if !(0.0..=1.0).contains(&alpha) {
            return Err(CurveError::Alpha(alpha));
        }
        self.alpha = alpha;
        self.prepare()?;
        Ok(self)
    }

    /// A path of `points.len() / 4` cubic segments whose subpaths start at the segments
    /// `subpaths` (ascending, the first 0).
    pub fn path(points: Vec<Vec4>, subpaths: Vec<u32>) -> Result<Curve, CurveError> {
        let mut c = Curve::new(CurveKind::Path, points, Vec::new())?;
        let k = c.segments();
        let rising = subpaths.windows(2).all(|w| w[0] < w[1]);
        if subpaths.first() != Some(&0) || !rising || subpaths.last().is_some_and(|&l| l >= k) {
            return Err(CurveError::Subpaths(subpaths));
        }
        c.subpaths = subpaths;
        Ok(c)
    }

    /// Derived inputs of the shader (Catmull-Rom only), and the checks that need them: the
    /// Bezier form is finite in f32, and its w keep one sign (so w(t), a convex combination of
    /// them, never crosses 0).
    fn prepare(&mut self) -> Result<(), CurveError> {
        if self.kind.derives_inputs() {
            let (extended, knots) =
                crate::geometry::cpu::catmull_rom::catmull_rom_inputs(&self.points, self.alpha);
            self.extended = extended;
            self.knots = knots;
        }
        let segments = self.bezier_segments();
        let all = || segments.iter().flat_map(|(_, p)| p);
        if all().any(|p| !p.is_finite()) || self.knots.iter().any(|k| !k.is_finite()) {
            return Err(CurveError::Overflow(self.kind));
        }
        if all().any(|p| p.w > 0.0) && all().any(|p| p.w < 0.0) {
            return Err(CurveError::WSign);
        }
        let (lo, hi) = all().fold((f32::INFINITY, 0f32), |(lo, hi), p| {
            (lo.min(p.w.abs()), hi.max(p.w.abs()))
        });
        // (A w of exactly 0, a point at infinity, is the scene parser's to refuse, as
        // before; the library leaves it to the caller.)
        if lo > 0.0 && hi > lo * crate::limits::MAX_W_RATIO {
            return Err(CurveError::WRange { lo, hi });
        }
        Ok(())
    }

    /// The curve's kind.
    pub fn kind(&self) -> CurveKind {
        self.kind
    }

    /// Control points, welds (hermite, catmull-rom), or four points per cubic segment (path).
    pub fn points(&self) -> &[Vec4] {
        &self.points
    }

    /// Velocities `dP/ds` at the welds (hermite only; empty otherwise).
    pub fn velocities(&self) -> &[Vec4] {
        &self.velocities
    }

    /// The knot exponent of a Catmull-Rom spline (0 for other kinds).
    pub fn alpha(&self) -> f32 {
        self.alpha
    }

    /// The first segment of each subpath: `[0]` but for paths with move-tos.
    pub fn subpaths(&self) -> &[u32] {
        &self.subpaths
    }

    /// What the shader and its CPU mirror evaluate: the points (for Catmull-Rom, the
    /// extended welds) and the per-kind extra vectors (hermite: velocities; Catmull-Rom: one
    /// `(a, b, c, 0)` knot vec4 per segment; empty otherwise).
    pub fn shader_inputs(&self) -> (&[Vec4], &[Vec4]) {
        if self.kind.derives_inputs() {
            (&self.extended, &self.knots)
        } else {
            (&self.points, &self.velocities)
        }
    }

    /// Segments spanned by the global t: k for splines and paths, 1 for single curves.
    pub fn segments(&self) -> u32 {
        self.kind
            .segments_for(self.points.len())
            .expect("checked by Curve::new") as u32
    }

    /// The Bezier form of every segment, in segment order: (degree, control points), as
    /// [`crate::geometry::cpu::curve::bezier_form`] computes it in f32 from the shader inputs.
    pub fn bezier_segments(&self) -> Vec<(u32, Vec<Vec4>)> {
        let (p, v) = self.shader_inputs();
        crate::geometry::cpu::curve::bezier_form(self.kind, p, v)
    }

    /// The curve's subpaths as curves of their own (a path with move-tos; otherwise the
    /// curve itself): the renderer strokes each apart, so no stroke crosses a gap.
    pub fn subpath_curves(&self) -> Vec<std::borrow::Cow<'_, Curve>> {
        if self.subpaths.len() <= 1 {
            return vec![std::borrow::Cow::Borrowed(self)];
        }
        let k = self.segments();
        self.subpaths
            .iter()
            .zip(self.subpaths.iter().skip(1).chain(std::iter::once(&k)))
            .map(|(&a, &b)| {
                let points = self.points[4 * a as usize..4 * b as usize].to_vec();
                std::borrow::Cow::Owned(Curve::path(points, vec![0]).expect("a part of a path"))
            })
            .collect()
    }

    /// The control polygon of the curve's Bezier form, and whether each point lies on the
    /// curve (an end point or weld) rather than being an interior control point. For a hermite
    /// spline the interior points are the handles `P +- V/3`; a B-spline's polygon is its
    /// control points, none on the curve; a Catmull-Rom spline's are its welds.
    pub fn control_polygon(&self) -> Vec<(Vec4, bool)> {
        let last = self.points.len() - 1;
        let on = |rule: fn(usize) -> bool| -> Vec<(Vec4, bool)> {
            self.points
                .iter()
                .enumerate()
                .map(|(i, &p)| (p, rule(i)))
                .collect()
        };
        match self.kind.facts().on_curve {
            OnCurve::BezierForm => {
                let mut out = Vec::new();
                for (i, (_, seg)) in self.bezier_segments().into_iter().enumerate() {
                    // A path's segments may start new subpaths, so each brings its own
                    // start; a spline's segments share their welds.
                    if i == 0 || self.kind.facts().extra == Extra::PathData {
                        out.push((seg[0], true));
                    }
                    out.extend([(seg[1], false), (seg[2], false), (seg[3], true)]);
                }
                out
            }
            OnCurve::None => on(|_| false),
            OnCurve::All => on(|_| true),
            OnCurve::EveryThird => on(|i| i % 3 == 0),
            OnCurve::Ends => self
                .points
                .iter()
                .enumerate()
                .map(|(i, &p)| (p, i == 0 || i == last))
                .collect(),
        }
    }
}

impl CurveInputs for Curve {
    fn kind(&self) -> CurveKind {
        self.kind
    }
    fn points(&self) -> &[Vec4] {
        &self.points
    }
    fn velocities(&self) -> &[Vec4] {
        &self.velocities
    }
    fn alpha(&self) -> f32 {
        self.alpha
    }
    fn shader_inputs(&self) -> (&[Vec4], &[Vec4]) {
        Curve::shader_inputs(self)
    }
    fn segments(&self) -> u32 {
        Curve::segments(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(n: usize) -> Vec<Vec4> {
        (0..n).map(|i| Vec4::new(i as f32, 0.0, 0.0, 1.0)).collect()
    }

    #[test]
    fn point_counts() {
        use CurveKind::*;
        for (kind, good, bad) in [
            (Line, 2, 3),
            (Quadratic, 3, 2),
            (Cubic, 4, 5),
            (Quintic, 5, 6),
            (BezierSpline, 10, 9),
            (BezierSpline, 4, 1),
        ] {
            assert!(Curve::new(kind, pts(good), vec![]).is_ok(), "{kind} {good}");
            assert_eq!(
                Curve::new(kind, pts(bad), vec![]),
                Err(CurveError::PointCount { kind, got: bad })
            );
        }
        assert!(Curve::new(Hermite, pts(3), pts(3)).is_ok());
        assert!(matches!(
            Curve::new(Hermite, pts(3), pts(2)),
            Err(CurveError::VelocityCount { .. })
        ));
        assert!(matches!(
            Curve::new(Cubic, pts(4), pts(4)),
            Err(CurveError::UnexpectedVelocities { .. })
        ));
        let mut nan = pts(4);
        nan[2].y = f32::NAN;
        assert!(matches!(
            Curve::new(Cubic, nan, vec![]),
            Err(CurveError::NotFinite { index: 2, .. })
        ));
    }

    /// Curves whose Bezier form overflows f32, or whose w change sign (the projected curve
    /// passes through infinity), are refused rather than evaluated to NaN or infinity.
    #[test]
    fn overflowing_and_sign_changing_curves_are_refused() {
        let v = |x: f32, y: f32, w: f32| Vec4::new(x, y, 0.0, w);
        let big = Curve::new(
            CurveKind::CatmullRom,
            vec![v(-2e38, 0.0, 1.0), v(2e38, 0.0, 1.0)],
            vec![],
        );
        assert_eq!(big, Err(CurveError::Overflow(CurveKind::CatmullRom)));
        let b = [
            v(3e38, 3e38, 1.0),
            v(-3e38, 3e38, 1.0),
            v(3e38, -3e38, 1.0),
            v(-3e38, -3e38, 1.0),
        ];
        assert_eq!(
            Curve::new(CurveKind::BSpline, b.to_vec(), vec![]),
            Err(CurveError::Overflow(CurveKind::BSpline))
        );
        let w = Curve::new(
            CurveKind::Line,
            vec![v(1.0, 1.0, -1.0), v(2.0, 3.0, 1.0)],
            vec![],
        );
        assert_eq!(w, Err(CurveError::WSign));
        // One sign throughout is fine, negative included; so are large finite curves.
        assert!(Curve::new(
            CurveKind::Line,
            vec![v(1.0, 1.0, -1.0), v(2.0, 3.0, -2.0)],
            vec![]
        )
        .is_ok());
        assert!(Curve::new(
            CurveKind::CatmullRom,
            vec![v(-1e37, 0.0, 1.0), v(1e37, 0.0, 1.0)],
            vec![]
        )
        .is_ok());
    }

    #[test]
    fn names_round_trip() {
        for k in CurveKind::ALL {
            assert_eq!(CurveKind::from_name(k.name()), Some(k));
        }
        assert_eq!(CurveKind::from_name("quartic"), Some(CurveKind::Quintic));
        assert_eq!(CurveKind::from_name("nurbs"), None);
    }

    #[test]
    fn hermite_control_polygon_has_handles_at_v_over_3() {
        let c = Curve::new(
            CurveKind::Hermite,
            pts(2),
            vec![Vec4::new(3.0, 0.0, 0.0, 0.0); 2],
        )
        .unwrap();
        let poly = c.control_polygon();
        assert_eq!(poly.len(), 4);
        assert_eq!(poly[1], (Vec4::new(1.0, 0.0, 0.0, 1.0), false));
        assert_eq!(poly[2], (Vec4::new(0.0, 0.0, 0.0, 1.0), false));
        assert!(poly[0].1 && poly[3].1);
    }
}

#[cfg(test)]
mod w_range_tests {
    use super::*;

    /// Issue 22 item 4: a w of 1e-30 beside ones of 1 made a "length" of 1.5e14 while the chord
    /// alone is 1.4e30; such points are refused, naming w, and a Catmull-Rom spline with one
    /// no longer blames its alpha.
    #[test]
    fn tiny_w_is_refused_naming_w() {
        let p = |x: f32, y: f32, w: f32| Vec4::new(x * w, y * w, 0.0, w);
        let tiny = vec![
            p(1.0, 1.0, 1e-30),
            p(2.0, 2.0, 1.0),
            p(3.0, 1.0, 1.0),
            p(4.0, 2.0, 1.0),
        ];
        let e = Curve::new(CurveKind::Cubic, tiny, vec![]).unwrap_err();
        assert!(matches!(e, CurveError::WRange { .. }), "{e:?}");
        assert!(e.to_string().contains("w range from"), "{e}");
        // Within the ratio, rational curves stay (a circular arc's weights are 1 and 0.7).
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let arc = vec![p(1.0, 0.0, 1.0), Vec4::new(h, h, 0.0, h), p(0.0, 1.0, 1.0)];
        assert!(Curve::new(CurveKind::Quadratic, arc, vec![]).is_ok());
        let edge = vec![
            p(0.0, 0.0, 1.0),
            p(1.0, 1.0, 1.0 / crate::limits::MAX_W_RATIO),
        ];
        assert!(Curve::new(CurveKind::Line, edge, vec![]).is_ok());
        let text = "[[curve]]\nkind = \"catmull-rom\"\npoints = [[0, 0, 0, 1e-20], [1, 1], [2, 0], [3, 1]]\nalpha = 0.5\n";
        let e = crate::Scene::parse(text, "c.toml").unwrap_err().to_string();
        assert!(
            e.contains("w range from") && !e.contains("alpha must be"),
            "{e}"
        );
    }
}
