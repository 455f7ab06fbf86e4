//! The curve kinds of the library and a validated curve value.

use glam::Vec4;
use thiserror::Error;

/// Most segments a spline may have (keeps GPU indices and per-curve work bounded).
pub const MAX_SEGMENTS: usize = 65_536;

/// The curve kinds of the seed chapter. Numbers are the GPU kind ids (`glsl/curve.glsl`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveKind {
    /// Linear interpolation between 2 points (`mix`).
    Line = 0,
    /// Quadratic Bezier curve, 3 points.
    Quadratic = 1,
    /// Cubic Bezier curve, 4 points.
    Cubic = 2,
    /// The book's "quintic": 5 points, degree 4 (erratum 2); `quartic` is accepted as its name.
    Quintic = 3,
    /// Composite cubic Bezier spline of `3k + 1` points, `k >= 1` segments.
    BezierSpline = 4,
    /// Cubic Hermite spline: `k + 1` welds and as many velocities.
    Hermite = 5,
}

impl CurveKind {
    pub const ALL: [CurveKind; 6] = [
        CurveKind::Line,
        CurveKind::Quadratic,
        CurveKind::Cubic,
        CurveKind::Quintic,
        CurveKind::BezierSpline,
        CurveKind::Hermite,
    ];

    /// The scene-file name.
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Line => "line",
            CurveKind::Quadratic => "quadratic",
            CurveKind::Cubic => "cubic",
            CurveKind::Quintic => "quintic",
            CurveKind::BezierSpline => "bezier-spline",
            CurveKind::Hermite => "hermite",
        }
    }

    /// Parses a scene-file name; `quartic` is an alias of `quintic`.
    pub fn from_name(name: &str) -> Option<CurveKind> {
        match name {
            "quartic" => Some(CurveKind::Quintic),
            _ => CurveKind::ALL.into_iter().find(|k| k.name() == name),
        }
    }

    /// The id used in `CurveDesc::kind` on the GPU.
    pub fn gpu_id(self) -> u32 {
        self as u32
    }

    /// Points (welds, for hermite) a curve of this kind with `segments` segments has;
    /// `segments` matters for splines only.
    pub fn point_count(self, segments: usize) -> usize {
        match self {
            CurveKind::Line => 2,
            CurveKind::Quadratic => 3,
            CurveKind::Cubic => 4,
            CurveKind::Quintic => 5,
            CurveKind::BezierSpline => 3 * segments + 1,
            CurveKind::Hermite => segments + 1,
        }
    }

    /// What a point count must be, in words, for error messages.
    pub fn expected_points(self) -> &'static str {
        match self {
            CurveKind::Line => "2",
            CurveKind::Quadratic => "3",
            CurveKind::Cubic => "4",
            CurveKind::Quintic => "5",
            CurveKind::BezierSpline => "3k+1 with k >= 1 (4, 7, 10, ...)",
            CurveKind::Hermite => "k+1 welds with k >= 1 (2 or more)",
        }
    }
}

impl std::fmt::Display for CurveKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a curve is invalid.
#[derive(Debug, Error, PartialEq)]
pub enum CurveError {
    #[error("a {kind} curve needs {} points, got {got}", kind.expected_points())]
    PointCount { kind: CurveKind, got: usize },
    #[error("a {kind} spline may have at most {MAX_SEGMENTS} segments, got {got}")]
    TooManySegments { kind: CurveKind, got: usize },
    #[error(
        "a hermite spline needs one velocity per weld: {welds} welds, {velocities} velocities"
    )]
    VelocityCount { welds: usize, velocities: usize },
    #[error("velocities are only used by hermite splines, not by a {kind} curve")]
    UnexpectedVelocities { kind: CurveKind },
    #[error("{what} {index} is not finite ({value})")]
    NotFinite {
        what: &'static str,
        index: usize,
        value: Vec4,
    },
}

/// A curve whose point and velocity counts fit its kind and whose values are finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    kind: CurveKind,
    points: Vec<Vec4>,
    velocities: Vec<Vec4>,
}

impl Curve {
    /// Checks counts and finiteness. `velocities` must be empty except for hermite splines.
    pub fn new(
        kind: CurveKind,
        points: Vec<Vec4>,
        velocities: Vec<Vec4>,
    ) -> Result<Curve, CurveError> {
        let n = points.len();
        let ok = match kind {
            CurveKind::Line => n == 2,
            CurveKind::Quadratic => n == 3,
            CurveKind::Cubic => n == 4,
            CurveKind::Quintic => n == 5,
            CurveKind::BezierSpline => n >= 4 && (n - 1) % 3 == 0,
            CurveKind::Hermite => n >= 2,
        };
        if !ok {
            return Err(CurveError::PointCount { kind, got: n });
        }
        let segments = match kind {
            CurveKind::BezierSpline => (n - 1) / 3,
            CurveKind::Hermite => n - 1,
            _ => 1,
        };
        if segments > MAX_SEGMENTS {
            return Err(CurveError::TooManySegments {
                kind,
                got: segments,
            });
        }
        match kind {
            CurveKind::Hermite if velocities.len() != n => {
                return Err(CurveError::VelocityCount {
                    welds: n,
                    velocities: velocities.len(),
                })
            }
            CurveKind::Hermite => {}
            _ if !velocities.is_empty() => return Err(CurveError::UnexpectedVelocities { kind }),
            _ => {}
        }
        for (what, list) in [("point", &points), ("velocity", &velocities)] {
            if let Some((index, &value)) = list.iter().enumerate().find(|(_, p)| !p.is_finite()) {
                return Err(CurveError::NotFinite { what, index, value });
            }
        }
        Ok(Curve {
            kind,
            points,
            velocities,
        })
    }

    pub fn kind(&self) -> CurveKind {
        self.kind
    }

    /// Control points, or welds for a hermite spline.
    pub fn points(&self) -> &[Vec4] {
        &self.points
    }

    /// Velocities `dP/ds` at the welds (hermite only; empty otherwise).
    pub fn velocities(&self) -> &[Vec4] {
        &self.velocities
    }

    /// Segments spanned by the global t: k for splines, 1 for single curves.
    pub fn segments(&self) -> u32 {
        match self.kind {
            CurveKind::BezierSpline => ((self.points.len() - 1) / 3) as u32,
            CurveKind::Hermite => (self.points.len() - 1) as u32,
            _ => 1,
        }
    }

    /// The control polygon of the curve's Bezier form, and whether each point lies on the
    /// curve (an end point or weld) rather than being an interior control point. For a hermite
    /// spline the interior points are the handles `P +- V/3`.
    pub fn control_polygon(&self) -> Vec<(Vec4, bool)> {
        match self.kind {
            CurveKind::Hermite => {
                let mut out = Vec::with_capacity(3 * self.points.len());
                for (i, (&p, &v)) in self.points.iter().zip(&self.velocities).enumerate() {
                    if i > 0 {
                        out.push((p - v / 3.0, false));
                    }
                    out.push((p, true));
                    if i + 1 < self.points.len() {
                        out.push((p + v / 3.0, false));
                    }
                }
                out
            }
            CurveKind::BezierSpline => self
                .points
                .iter()
                .enumerate()
                .map(|(i, &p)| (p, i % 3 == 0))
                .collect(),
            _ => {
                let last = self.points.len() - 1;
                self.points
                    .iter()
                    .enumerate()
                    .map(|(i, &p)| (p, i == 0 || i == last))
                    .collect()
            }
        }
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

    #[test]
    fn names_round_trip() {
        for k in CurveKind::ALL {
            assert_eq!(CurveKind::from_name(k.name()), Some(k));
        }
        assert_eq!(CurveKind::from_name("quartic"), Some(CurveKind::Quintic));
        assert_eq!(CurveKind::from_name("bspline"), None);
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
