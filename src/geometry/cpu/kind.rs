//! Every fact about a curve kind that is not its math, in one place: its scene-file name,
//! how many points it takes, which of them lie on the curve, and the extra input it reads.
//! The math is in the kind's own file (`glsl/curves/NAME.glsl`, its mirror `src/geometry/cpu/NAME.rs`)
//! and its Bezier form in [`super::curve::bezier_form`]. Adding a kind: ARCHITECTURE.md,
//! "Adding a curve kind".

/// The curve kinds: the seed chapter's and three beyond it. The discriminants are the GPU
/// kind ids (build.rs generates `KIND_*` in `contract.glsl` from them, and checks that
/// [`CurveKind::ALL`] lists every variant).
///
/// ```
/// use vkcurves::CurveKind;
/// let k = CurveKind::from_name("quartic").unwrap(); // the book's "quintic" (erratum 2)
/// assert_eq!(k, CurveKind::Quintic);
/// assert_eq!(CurveKind::BezierSpline.point_count(3), 10);
/// assert_eq!(CurveKind::Hermite.segments_for(4), Some(3));
/// ```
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
    /// Catmull-Rom spline through `k + 1` welds, knot exponent `alpha` (beyond the book).
    CatmullRom = 6,
    /// Uniform cubic B-spline on `k + 3` control points (beyond the book).
    BSpline = 7,
    /// SVG path data as `k` cubic segments of 4 points each, in subpaths (beyond the book).
    Path = 8,
}

/// Points of a curve with `k >= 1` segments: `per_segment * k + extra` (single curves have
/// `per_segment` 0 and one segment).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PointRule {
    /// Points each segment adds.
    pub per_segment: usize,
    /// Points besides those.
    pub extra: usize,
}

/// Which points of a curve's control polygon lie on the curve (drawn as dots, the others as
/// rings).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnCurve {
    /// The first and the last point.
    Ends,
    /// Every third point (the welds of a composite Bezier spline).
    EveryThird,
    /// Every point (the welds of an interpolating spline).
    All,
    /// None (a B-spline's control points).
    None,
    /// The polygon is the Bezier form, segment by segment: its ends are the welds.
    BezierForm,
}

/// The input a kind takes besides its points (a scene key and a [`crate::Curve`] field).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extra {
    /// Nothing else.
    None,
    /// `velocities`: one dP/ds per weld.
    Velocities,
    /// `alpha`: the knot exponent in [0, 1].
    Alpha,
    /// `d`: SVG path data, instead of `points`.
    PathData,
}

/// A kind's facts ([`CurveKind::facts`]).
#[derive(Debug)]
pub struct KindFacts {
    /// The scene-file name.
    pub name: &'static str,
    /// Another name the scene file accepts.
    pub alias: Option<&'static str>,
    /// How many points it takes.
    pub points: PointRule,
    /// That rule in words, for error messages.
    pub expected_points: &'static str,
    /// Which control-polygon points lie on the curve.
    pub on_curve: OnCurve,
    /// What it reads besides points.
    pub extra: Extra,
}

const fn single(name: &'static str, n: usize, expected: &'static str) -> KindFacts {
    KindFacts {
        name,
        alias: None,
        points: PointRule {
            per_segment: 0,
            extra: n,
        },
        expected_points: expected,
        on_curve: OnCurve::Ends,
        extra: Extra::None,
    }
}

const LINE: KindFacts = single("line", 2, "2");
const QUADRATIC: KindFacts = single("quadratic", 3, "3");
const CUBIC: KindFacts = single("cubic", 4, "4");
const QUINTIC: KindFacts = KindFacts {
    alias: Some("quartic"),
    ..single("quintic", 5, "5")
};
const BEZIER_SPLINE: KindFacts = KindFacts {
    name: "bezier-spline",
    alias: None,
    points: PointRule {
        per_segment: 3,
        extra: 1,
    },
    expected_points: "3k+1 with k >= 1 (4, 7, 10, ...)",
    on_curve: OnCurve::EveryThird,
    extra: Extra::None,
};
const HERMITE: KindFacts = KindFacts {
    name: "hermite",
    alias: None,
    points: PointRule {
        per_segment: 1,
        extra: 1,
    },
    expected_points: "k+1 welds with k >= 1 (2 or more)",
    on_curve: OnCurve::BezierForm,
    extra: Extra::Velocities,
};
const CATMULL_ROM: KindFacts = KindFacts {
    name: "catmull-rom",
    on_curve: OnCurve::All,
    extra: Extra::Alpha,
    ..HERMITE
};
const BSPLINE: KindFacts = KindFacts {
    name: "bspline",
    alias: None,
    points: PointRule {
        per_segment: 1,
        extra: 3,
    },
    expected_points: "k+3 with k >= 1 (4 or more)",
    on_curve: OnCurve::None,
    extra: Extra::None,
};
const PATH: KindFacts = KindFacts {
    name: "path",
    alias: None,
    points: PointRule {
        per_segment: 4,
        extra: 0,
    },
    expected_points: "4k (cubic segments from `d`)",
    on_curve: OnCurve::BezierForm,
    extra: Extra::PathData,
};

impl CurveKind {
    /// Every kind, in id order (build.rs fails if a variant is missing here).
    pub const ALL: [CurveKind; 9] = [
        CurveKind::Line,
        CurveKind::Quadratic,
        CurveKind::Cubic,
        CurveKind::Quintic,
        CurveKind::BezierSpline,
        CurveKind::Hermite,
        CurveKind::CatmullRom,
        CurveKind::BSpline,
        CurveKind::Path,
    ];

    /// How many kinds there are.
    pub const COUNT: usize = CurveKind::ALL.len();

    /// The kind's facts. (No wildcard arm: a new kind fails to compile until it has its own.)
    pub(crate) const fn facts(self) -> &'static KindFacts {
        match self {
            CurveKind::Line => &LINE,
            CurveKind::Quadratic => &QUADRATIC,
            CurveKind::Cubic => &CUBIC,
            CurveKind::Quintic => &QUINTIC,
            CurveKind::BezierSpline => &BEZIER_SPLINE,
            CurveKind::Hermite => &HERMITE,
            CurveKind::CatmullRom => &CATMULL_ROM,
            CurveKind::BSpline => &BSPLINE,
            CurveKind::Path => &PATH,
        }
    }

    /// The scene-file name.
    pub fn name(self) -> &'static str {
        self.facts().name
    }

    /// Parses a scene-file name or alias (`quartic` for `quintic`).
    pub fn from_name(name: &str) -> Option<CurveKind> {
        CurveKind::ALL
            .into_iter()
            .find(|k| k.facts().name == name || k.facts().alias == Some(name))
    }

    /// The id used in `CurveDesc::kind` on the GPU.
    pub fn gpu_id(self) -> u32 {
        self as u32
    }

    /// Points (welds, for hermite) a curve of this kind with `segments` segments has;
    /// `segments` matters for splines only.
    pub fn point_count(self, segments: usize) -> usize {
        let r = self.facts().points;
        r.per_segment * segments + r.extra
    }

    /// The segments a curve of this kind with `points` points has, or None if no segment
    /// count gives that many points (the inverse of [`CurveKind::point_count`]).
    pub fn segments_for(self, points: usize) -> Option<usize> {
        let r = self.facts().points;
        let k = match r.per_segment {
            0 => 1,
            per => points.checked_sub(r.extra)? / per,
        };
        (k >= 1 && self.point_count(k) == points).then_some(k)
    }

    /// Whether the kind is made of segments over a global t (every kind but the four
    /// single Bezier curves).
    pub fn is_spline(self) -> bool {
        self.facts().points.per_segment > 0
    }

    /// Whether the shader reads inputs derived from the points rather than the points
    /// themselves: the kind with a knot exponent (Catmull-Rom's extended welds and knot
    /// intervals, from `alpha`).
    pub(crate) fn derives_inputs(self) -> bool {
        self.facts().extra == Extra::Alpha
    }

    /// What a point count must be, in words, for error messages.
    pub fn expected_points(self) -> &'static str {
        self.facts().expected_points
    }
}

/// What the CPU mirror reads of a curve: [`crate::Curve`] implements it, so this module
/// and its neighbours depend on nothing above `cpu/`.
pub trait CurveInputs {
    /// The curve's kind.
    fn kind(&self) -> CurveKind;
    /// Its points as given (welds, control points, or four per path segment).
    fn points(&self) -> &[glam::Vec4];
    /// Hermite velocities (empty for other kinds).
    fn velocities(&self) -> &[glam::Vec4];
    /// The Catmull-Rom knot exponent (0 for other kinds).
    fn alpha(&self) -> f32;
    /// What the shader reads: points (Catmull-Rom: the extended welds) and the per-kind
    /// extra vectors.
    fn shader_inputs(&self) -> (&[glam::Vec4], &[glam::Vec4]);
    /// Segments spanned by the global t.
    fn segments(&self) -> u32 {
        self.kind().segments_for(self.points().len()).unwrap_or(1) as u32
    }
}

impl std::fmt::Display for CurveKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_names_and_counts() {
        for (i, k) in CurveKind::ALL.into_iter().enumerate() {
            assert_eq!(k.gpu_id() as usize, i, "ALL is in id order");
            assert_eq!(CurveKind::from_name(k.name()), Some(k));
            for segments in 1..5 {
                let n = k.point_count(segments);
                let want = if k.is_spline() { segments } else { 1 };
                assert_eq!(k.segments_for(n), Some(want), "{k} with {n} points");
            }
        }
        assert_eq!(CurveKind::from_name("quartic"), Some(CurveKind::Quintic));
        assert_eq!(CurveKind::from_name("spline"), None);
        assert_eq!(CurveKind::COUNT, CurveKind::ALL.len());
        assert_eq!(CurveKind::Path.segments_for(6), None);
        assert_eq!(CurveKind::Line.segments_for(3), None);
    }
}
