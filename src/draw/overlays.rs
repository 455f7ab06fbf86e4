//! Analysis overlays (`render --show`, `animate --show`, `view --show`): what
//! [`crate::geometry::analysis`] finds, drawn over the curves so that one sees what a curve does, as
//! Pomax's "A Primer on Bezier Curves" draws it (curvature combs, normals, inflections,
//! extrema, bounding boxes, intersections, osculating circles). Everything is computed on the
//! CPU in f64 on the projected curve and drawn as polylines and dots after every curve, in
//! colours apart from the curves' own ([`super::palette`]).

use super::draw_list::DrawList;
use super::palette::Palette;
use crate::geometry::analysis::{self, LocalFrame};
use crate::scene::{Color, Scene};
use glam::{DVec2, Vec4};
use std::fmt;

/// One analysis overlay.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Show {
    /// The curvature comb: at evenly spaced points of each segment a tooth along the normal,
    /// its length proportional to |curvature|, on the convex side (away from the centre of
    /// curvature, as CAD tools draw it), the tips joined per segment; both sides of a weld
    /// get a tooth, so a curvature jump shows as a step.
    Curvature,
    /// Unit normals (the tangent turned a quarter counter-clockwise), 24 px long.
    Normals,
    /// Dots where the signed curvature changes sign ([`analysis::inflections`]).
    Inflections,
    /// Dots where `x'` or `y'` changes sign ([`analysis::extrema`]).
    Extrema,
    /// The tight bounding box ([`analysis::bounding_box`]).
    BBox,
    /// Rings at every crossing or touching between curves and of a curve with itself
    /// ([`analysis::intersections`], [`analysis::self_intersections`]).
    Intersections,
    /// The osculating circle (radius 1/|curvature|, centred on the normal) at the frame's t,
    /// or at t = 0.5 in a still, with its centre and radius.
    Osculating,
}

impl Show {
    /// Every overlay, in drawing order.
    pub const ALL: [Show; 7] = [
        Show::BBox,
        Show::Curvature,
        Show::Normals,
        Show::Osculating,
        Show::Extrema,
        Show::Inflections,
        Show::Intersections,
    ];

    /// Its name in `--show` lists and `[test] show`.
    pub fn name(self) -> &'static str {
        match self {
            Show::Curvature => "curvature",
            Show::Normals => "normals",
            Show::Inflections => "inflections",
            Show::Extrema => "extrema",
            Show::BBox => "bbox",
            Show::Intersections => "intersections",
            Show::Osculating => "osculating",
        }
    }

    fn bit(self) -> u8 {
        1 << Show::ALL.iter().position(|&s| s == self).expect("listed")
    }
}

impl fmt::Display for Show {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of [`Show`] overlays, and the comb's scale.
///
/// ```
/// use vkcurves::{Overlays, Show};
/// let o = Overlays::parse("curvature,inflections")?;
/// assert!(o.contains(Show::Curvature) && !o.contains(Show::BBox));
/// assert!(Overlays::parse("curvature,teeth").unwrap_err().contains("teeth"));
/// # Ok::<(), String>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Overlays {
    bits: u8,
    /// Test hook ([`crate::testing::flip_comb`]): teeth on the wrong side, a negative control.
    pub(crate) flip_comb: bool,
    /// The comb's tooth length per unit of curvature, in world units squared (a tooth is
    /// `comb_scale * |curvature|` world units long). None: the 95th percentile of |curvature|
    /// over the scene's teeth gets a 40 px tooth. Either way no tooth exceeds 120 px (cusps).
    pub comb_scale: Option<f64>,
}

impl Overlays {
    /// No overlay.
    pub const NONE: Overlays = Overlays {
        bits: 0,
        flip_comb: false,
        comb_scale: None,
    };

    /// `self` with `show` added.
    pub fn with(mut self, show: Show) -> Overlays {
        self.bits |= show.bit();
        self
    }

    /// Whether `show` is in the set.
    pub fn contains(&self, show: Show) -> bool {
        self.bits & show.bit() != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.bits == 0
    }

    /// The overlays in the set, in drawing order.
    pub fn iter(&self) -> impl Iterator<Item = Show> + '_ {
        Show::ALL.into_iter().filter(|&s| self.contains(s))
    }

    /// A comma-separated list of names ([`Show::name`]); the error names the unknown one and
    /// the choices.
    pub fn parse(list: &str) -> Result<Overlays, String> {
        let mut o = Overlays::NONE;
        for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let show = Show::ALL
                .into_iter()
                .find(|s| s.name() == name)
                .ok_or_else(|| {
                    let names: Vec<&str> = Show::ALL.iter().map(|s| s.name()).collect();
                    format!("unknown overlay {name:?}: choose from {}", names.join(", "))
                })?;
            o = o.with(show);
        }
        Ok(o)
    }
}

/// Overlay styles, in pixels at scale 1, and their preferred colours (tab10).
const COMB_COLOR: Color = [0.580, 0.404, 0.741, 1.0];
const COMB_TOOTH: f32 = 1.0;
const COMB_TIPS: f32 = 1.5;
/// The default comb gives this length to the 95th percentile of |curvature|, and no tooth
/// exceeds `COMB_MAX`.
const COMB_LENGTH: f64 = 40.0;
const COMB_MAX: f64 = 120.0;
/// Teeth per segment, fewer where a scene has many segments (at most `COMB_TEETH` in all).
const COMB_PER_SEGMENT: usize = 33;
const COMB_TEETH: usize = 8192;
const NORMAL_COLOR: Color = [0.549, 0.337, 0.294, 1.0];
const NORMAL_LENGTH: f64 = 24.0;
const NORMAL_WIDTH: f32 = 1.5;
const NORMALS_PER_SEGMENT: usize = 9;
const NORMALS: usize = 2048;
const INFLECTION_COLOR: Color = [0.890, 0.467, 0.761, 1.0];
const INFLECTION_RADIUS: f32 = 5.0;
const EXTREMA_COLOR: Color = [0.737, 0.741, 0.133, 1.0];
const EXTREMA_RADIUS: f32 = 4.0;
const BBOX_COLOR: Color = [0.3, 0.3, 0.3, 1.0];
const BBOX_WIDTH: f32 = 1.0;
const INTERSECTION_COLOR: Color = [0.0, 0.0, 0.0, 1.0];
const INTERSECTION_RADIUS: f32 = 6.0;
const INTERSECTION_HOLE: f32 = 3.5;
const OSCULATING_COLOR: Color = [0.090, 0.745, 0.812, 1.0];
const OSCULATING_WIDTH: f32 = 1.5;
const OSCULATING_DOT: f32 = 3.0;
const CIRCLE_POINTS: usize = 193;

/// World units per pixel at scale 1 (overlay sizes are pixels at scale 1 and grow with the
/// scale, as stroke widths do), and the world z of overlays (the middle of the view's depth).
struct Space {
    world_per_px: f64,
    z: f32,
}

impl Space {
    fn new(scene: &Scene) -> Space {
        let v = &scene.canvas.view;
        let px = scene.canvas.viewport(1.0);
        let sx = f64::from(px.x) / (f64::from(v.right) - f64::from(v.left)).abs();
        let sy = f64::from(px.y) / (f64::from(v.top) - f64::from(v.bottom)).abs();
        Space {
            world_per_px: 1.0 / (sx * sy).sqrt(),
            z: -(v.near + v.far) / 2.0,
        }
    }

    fn point(&self, q: DVec2) -> Vec4 {
        Vec4::new(q.x as f32, q.y as f32, self.z, 1.0)
    }
}

/// One comb tooth: its frame, and its vector before scaling (`-normal * curvature`).
fn tooth(f: &LocalFrame) -> Option<DVec2> {
    f.curvature.is_finite().then(|| -f.normal * f.curvature)
}

/// The value at fraction `q` (0..1) of the sorted `v` (nearest rank).
fn percentile(mut v: Vec<f64>, q: f64) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let i = ((v.len() as f64 - 1.0) * q).round() as usize;
    v.get(i).copied()
}

impl DrawList {
    /// The overlays `overlays` for every curve of `scene` at output scale `scale`, each
    /// curve's osculating circle at `at[i]` (its frame's t).
    pub(crate) fn analysis_overlays(
        &mut self,
        scene: &Scene,
        overlays: &Overlays,
        scale: f32,
        at: &[f32],
        palette: &mut Palette,
    ) {
        let space = Space::new(scene);
        for show in overlays.iter() {
            let color = palette.pick(match show {
                Show::Curvature => COMB_COLOR,
                Show::Normals => NORMAL_COLOR,
                Show::Inflections => INFLECTION_COLOR,
                Show::Extrema => EXTREMA_COLOR,
                Show::BBox => BBOX_COLOR,
                Show::Intersections => INTERSECTION_COLOR,
                Show::Osculating => OSCULATING_COLOR,
            });
            match show {
                Show::Curvature => self.comb(scene, overlays, &space, color, scale),
                Show::Normals => self.normals(scene, &space, color, scale),
                Show::Inflections => {
                    let dots = scene.curves.iter().flat_map(|c| {
                        analysis::inflections(&c.curve)
                            .into_iter()
                            .filter_map(|t| analysis::local_frame(&c.curve, t))
                            .map(|f| space.point(f.point))
                            .collect::<Vec<_>>()
                    });
                    let dots: Vec<Vec4> = dots.collect();
                    self.polyline(&dots, color, INFLECTION_RADIUS * scale, true);
                }
                Show::Extrema => {
                    let mut dots = Vec::new();
                    for c in &scene.curves {
                        let e = analysis::extrema(&c.curve);
                        for t in e.x.into_iter().chain(e.y) {
                            let p = crate::geometry::cpu::curve::evaluate_f64(&c.curve, t).p;
                            dots.push(space.point(p.truncate().truncate() / p.w));
                        }
                    }
                    self.polyline(&dots, color, EXTREMA_RADIUS * scale, true);
                }
                Show::BBox => {
                    for c in &scene.curves {
                        let [x0, y0, x1, y1] = analysis::bounding_box(&c.curve);
                        let corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
                            .map(|[x, y]| space.point(DVec2::new(x, y)));
                        self.polyline(&corners, color, BBOX_WIDTH * scale / 2.0, false);
                    }
                }
                Show::Intersections => {
                    let curves: Vec<&crate::Curve> =
                        scene.curves.iter().map(|c| &c.curve).collect();
                    let rings: Vec<Vec4> = analysis::all_intersections(&curves)
                        .into_iter()
                        .map(|(_, _, x)| space.point(DVec2::from(x.point)))
                        .collect();
                    self.polyline(&rings, color, INTERSECTION_RADIUS * scale, true);
                    let hole = scene.canvas.background;
                    self.polyline(&rings, hole, INTERSECTION_HOLE * scale, true);
                }
                Show::Osculating => self.osculating(scene, at, &space, color, scale),
            }
        }
    }

    fn comb(
        &mut self,
        scene: &Scene,
        overlays: &Overlays,
        space: &Space,
        color: Color,
        scale: f32,
    ) {
        let segments: usize = scene
            .curves
            .iter()
            .map(|c| c.curve.segments() as usize)
            .sum();
        let per_segment = (COMB_TEETH / segments.max(1)).clamp(2, COMB_PER_SEGMENT);
        let frames: Vec<Vec<Vec<Option<LocalFrame>>>> = scene
            .curves
            .iter()
            .map(|c| analysis::segment_frames(&c.curve, per_segment))
            .collect();
        let all = frames.iter().flatten().flatten().flatten();
        let reference = percentile(
            all.filter_map(tooth)
                .map(|v| v.length())
                .filter(|&k| k > 0.0)
                .collect(),
            0.95,
        );
        let world_px = space.world_per_px;
        // World units of tooth per unit of curvature.
        let k = match (overlays.comb_scale, reference) {
            (Some(k), _) => k,
            (None, Some(r)) => COMB_LENGTH * world_px / r,
            (None, None) => return, // straight everywhere: no teeth
        };
        let k = if overlays.flip_comb { -k } else { k };
        let longest = COMB_MAX * world_px;
        for segment in frames.iter().flatten() {
            let mut tips = Vec::new();
            for f in segment.iter().flatten() {
                let Some(v) = tooth(f) else { continue };
                let mut v = v * k;
                if v.length() > longest {
                    v *= longest / v.length();
                }
                let tip = space.point(f.point + v);
                self.polyline(
                    &[space.point(f.point), tip],
                    color,
                    COMB_TOOTH * scale / 2.0,
                    false,
                );
                tips.push(tip);
            }
            self.polyline(&tips, color, COMB_TIPS * scale / 2.0, false);
        }
    }

    fn normals(&mut self, scene: &Scene, space: &Space, color: Color, scale: f32) {
        let segments: usize = scene
            .curves
            .iter()
            .map(|c| c.curve.segments() as usize)
            .sum();
        let per_segment = (NORMALS / segments.max(1)).clamp(2, NORMALS_PER_SEGMENT);
        let length = NORMAL_LENGTH * space.world_per_px;
        for c in &scene.curves {
            for segment in analysis::segment_frames(&c.curve, per_segment) {
                // A weld's two sides share a point: the second normal would hide the first.
                for f in segment.iter().skip(1).flatten() {
                    let line = [
                        space.point(f.point),
                        space.point(f.point + f.normal * length),
                    ];
                    self.polyline(&line, color, NORMAL_WIDTH * scale / 2.0, false);
                }
            }
            if let Some(f) = analysis::local_frame(&c.curve, 0.0) {
                let line = [
                    space.point(f.point),
                    space.point(f.point + f.normal * length),
                ];
                self.polyline(&line, color, NORMAL_WIDTH * scale / 2.0, false);
            }
        }
    }

    fn osculating(&mut self, scene: &Scene, at: &[f32], space: &Space, color: Color, scale: f32) {
        let v = &scene.canvas.view;
        let diagonal = f64::from(v.right - v.left).hypot(f64::from(v.top - v.bottom));
        for (c, &t) in scene.curves.iter().zip(at) {
            let Some(f) = analysis::local_frame(&c.curve, f64::from(t)) else {
                continue; // a cusp: no circle
            };
            let radius = 1.0 / f.curvature.abs();
            // Straight (or nearly): the circle would be a line far off the canvas.
            if !(radius.is_finite() && radius < 1e3 * diagonal) {
                continue;
            }
            let centre = f.point + f.normal / f.curvature;
            let circle: Vec<Vec4> = (0..CIRCLE_POINTS)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / (CIRCLE_POINTS - 1) as f64;
                    space.point(centre + radius * DVec2::from_angle(a))
                })
                .collect();
            self.polyline(&circle, color, OSCULATING_WIDTH * scale / 2.0, false);
            let spoke = [space.point(f.point), space.point(centre)];
            self.polyline(&spoke, color, OSCULATING_WIDTH * scale / 4.0, false);
            self.polyline(&[space.point(centre)], color, OSCULATING_DOT * scale, true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::RenderOptions;

    const SPLINE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/fig-4-16-spline.toml");

    fn spline() -> Scene {
        Scene::load(std::path::Path::new(SPLINE)).unwrap()
    }

    #[test]
    fn names_round_trip_and_unknown_ones_are_refused() {
        for s in Show::ALL {
            assert_eq!(
                Overlays::parse(s.name())
                    .unwrap()
                    .iter()
                    .collect::<Vec<_>>(),
                [s]
            );
        }
        let all = Overlays::parse("osculating, bbox,curvature").unwrap();
        assert_eq!(
            all.iter().collect::<Vec<_>>(),
            [Show::BBox, Show::Curvature, Show::Osculating]
        );
        let e = Overlays::parse("combs").unwrap_err();
        assert!(
            e.contains("\"combs\"") && e.contains("curvature, normals"),
            "{e}"
        );
    }

    /// The comb's teeth point away from the centre of curvature, and each segment's first and
    /// last teeth stand at its own ends, so the spline's C1 welds get two teeth each.
    #[test]
    fn comb_teeth_point_to_the_convex_side() {
        let s = spline();
        let o = RenderOptions {
            overlays: Overlays::NONE.with(Show::Curvature),
            ..RenderOptions::default()
        };
        let list = DrawList::for_scene(&s, &o);
        let teeth: Vec<_> = list
            .batch
            .descs
            .iter()
            .filter(|d| d.sample_count == 2 && d.kind == crate::shader_types::KIND_POLYLINE)
            .collect();
        assert_eq!(teeth.len(), 3 * COMB_PER_SEGMENT);
        let frames = analysis::segment_frames(&s.curves[0].curve, COMB_PER_SEGMENT);
        let frames: Vec<&LocalFrame> = frames.iter().flatten().flatten().collect();
        assert_eq!(frames.len(), teeth.len());
        let mut checked = 0;
        for (d, f) in teeth.iter().zip(frames) {
            let base = list.batch.points[d.first_point as usize];
            let tip = list.batch.points[d.first_point as usize + 1];
            assert!((base.truncate().truncate().as_dvec2() - f.point).length() < 1e-5);
            let v = (tip - base).truncate().truncate().as_dvec2();
            if f.curvature.abs() > 1e-6 {
                // Away from the centre (at normal / curvature).
                assert!(v.dot(f.normal) * f.curvature < 0.0, "t {}: {v}", f.t);
                checked += 1;
            }
        }
        assert!(checked > teeth.len() / 2);
        // At each weld the two sides' teeth differ in length: the C1 jump (erratum 4).
        for w in [1, 2] {
            let (l, r) = (teeth[w * COMB_PER_SEGMENT - 1], teeth[w * COMB_PER_SEGMENT]);
            let len = |d: &&crate::shader_types::CurveDesc| {
                let i = d.first_point as usize;
                (list.batch.points[i + 1] - list.batch.points[i]).length()
            };
            assert!((len(&l) - len(&r)).abs() > 1e-3, "weld {w}");
        }
    }

    /// Every overlay draws something on the book's spline and nothing takes a curve's colour.
    #[test]
    fn every_overlay_draws_in_its_own_colour() {
        let s = spline();
        let plain = DrawList::for_scene(&s, &RenderOptions::default())
            .batch
            .descs
            .len();
        for show in Show::ALL {
            let o = RenderOptions {
                overlays: Overlays::NONE.with(show),
                ..RenderOptions::default()
            };
            let list = DrawList::for_scene(&s, &o);
            if show == Show::Intersections {
                continue; // the spline does not cross itself
            }
            assert!(list.batch.descs.len() > plain, "{show} drew nothing");
            for d in &list.batch.descs[plain..] {
                if d.color != s.canvas.background {
                    // Apart, not merely unequal: the comb's preferred purple is within
                    // rounding of this curve's #9467bd.
                    let c = s.curves[0].color;
                    let gap = (0..3)
                        .map(|k| (d.color[k] - c[k]).powi(2))
                        .sum::<f32>()
                        .sqrt();
                    assert!(gap >= super::super::palette::MIN_DISTANCE, "{show}: {gap}");
                }
            }
        }
    }
}
