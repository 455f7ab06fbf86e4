//! What a scene draws: its curves and, where asked, their control polygons, packed for the
//! shaders in drawing order.

use super::RenderOptions;
use crate::draw::packing::GpuBatch;
use crate::draw::palette::Palette;
use crate::geometry::cpu::arclength::ArcLength;
use crate::geometry::curve::Curve;
use crate::geometry::dash::dash_intervals;
use crate::limits::MAX_DRAWN_CURVES;

/// Curves one depth pass of the quad path draws: each gets its own depth in 2^-16 steps of
/// the depth range, exact in D32, with room above and below (`glsl/stroke.frag`).
pub(crate) const DEPTH_PASS: usize = (1 << 16) - 2;
use crate::geometry::sampling::SampleCount;
use crate::geometry::width::{Along, LengthTable, Resolved};
use crate::limits::MAX_SAMPLES;
use crate::scene::{Color, FillRule, Scene, SceneCurve};
use crate::shader_types::{CurveDesc, FLAG_DISCS, FLAG_EXPLICIT_T, FLAG_RING, KIND_POLYLINE};
use glam::Vec4;
use std::ops::Range;

/// The most a fill's boundary polyline strays from the curve, pixels (at most; a curve's own
/// tolerance may be finer): half the stroke default, since a fill's edge pixels take the
/// chord's error as colour where a stroke's round caps and widths hide it.
pub(crate) const FILL_TOLERANCE: f32 = 0.05;

/// Overlay styles, in pixels at scale 1.
pub(crate) const POLYGON_COLOR: Color = [0.55, 0.55, 0.55, 1.0];
pub(crate) const POLYGON_WIDTH: f32 = 1.5;
pub(crate) const WELD_COLOR: Color = [0.1, 0.1, 0.1, 1.0];
pub(crate) const WELD_RADIUS: f32 = 4.5;
pub(crate) const HANDLE_COLOR: Color = [0.35, 0.35, 0.35, 1.0];
pub(crate) const HANDLE_RADIUS: f32 = 4.0;
pub(crate) const HANDLE_HOLE: f32 = 2.5;
pub(crate) const HOLE_COLOR: Color = [1.0, 1.0, 1.0, 1.0];

/// The control polygon's colours for one drawing, apart from the scene's curves (picked
/// only where a polygon is drawn, so a drawing without one keeps the palette's first picks
/// for what it does draw).
pub(crate) struct ControlStyle {
    pub(crate) polygon: Color,
    pub(crate) handle: Color,
    pub(crate) weld: Color,
    pub(crate) hole: Color,
}

impl ControlStyle {
    /// The control polygon's colours in a still of `scene` (what [`DrawList::for_scene`]
    /// picks; the SVG export uses them too).
    pub(crate) fn for_still(scene: &Scene, options: &RenderOptions) -> Self {
        Self::pick(&mut Palette::for_scene(scene), scene, options)
    }

    pub(crate) fn pick(palette: &mut Palette, scene: &Scene, options: &RenderOptions) -> Self {
        let drawn = options.control_polygon || scene.curves.iter().any(|c| c.show_control);
        let mut pick = |c: Color| if drawn { palette.pick_gray(c) } else { c };
        ControlStyle {
            polygon: pick(POLYGON_COLOR),
            handle: pick(HANDLE_COLOR),
            weld: pick(WELD_COLOR),
            hole: HOLE_COLOR,
        }
    }
}

/// What the vertex shader draws: points and descs in its buffers, and the quad count of each
/// desc, in drawing order.
#[derive(Debug, Default)]
pub struct DrawList {
    /// The shaders' inputs: every drawn curve's points and desc, in drawing order.
    pub batch: GpuBatch,
    /// Per desc, the quads the vertex stage draws (one per segment, or per sample for discs).
    pub quads: Vec<u32>,
    /// A curve had more dashes than [`MAX_DRAWN_CURVES`]: none of them was added (the
    /// renderer refuses the list before its pieces take memory and time).
    pub too_many: bool,
    /// Per desc, its samples' half widths (pixels) where they vary (a width profile,
    /// [`crate::geometry::width`]); None: the desc's `half_width` at every sample.
    pub radii: Vec<Option<Vec<f32>>>,
    /// Per desc, its explicit sample parameters (a width profile's), if any.
    params: Vec<Option<Vec<f32>>>,
    /// The fills, in drawing order, each before its curve's stroke.
    pub fills: Vec<FillGroup>,
    /// Per desc, the first desc of its run: the pieces of one stroke (its dashes, and its
    /// subpaths drawn one after another) share a run, which both rasterizers composite
    /// once ([`crate::gpu::render`], "Each curve once per pixel").
    runs: Vec<u32>,
    /// While [`DrawList::stroke`] pushes pieces: whose (the curve's address) and in what
    /// colour; a piece continues the run before it when both came from the same.
    stroking: Option<(usize, [u32; 4])>,
    last_stroked: Option<(usize, [u32; 4])>,
}

/// One curve's fill in a draw list: its rings (one desc per subpath, consecutive, each
/// [`FLAG_RING`]), whose windings add, and its colour and rule.
#[derive(Clone, Debug, PartialEq)]
pub struct FillGroup {
    /// The ring descs.
    pub descs: Range<u32>,
    /// Straight RGBA.
    pub color: Color,
    /// The fill rule.
    pub rule: FillRule,
}

impl DrawList {
    /// One quad per segment between samples, or per sample for discs.
    fn count_quads(&mut self) {
        let desc = self.batch.descs.last().unwrap();
        let n = desc.sample_count;
        let quads = if desc.flags & FLAG_DISCS != 0 {
            n
        } else {
            n.saturating_sub(1).max(1)
        };
        self.quads.push(quads);
        self.radii.push(None);
        self.params.push(None);
        let i = self.batch.descs.len() - 1;
        let start = match (self.stroking, self.last_stroked) {
            (Some(now), Some(before)) if now == before => self.runs[i - 1],
            _ => i as u32,
        };
        self.runs.push(start);
        self.last_stroked = self.stroking;
    }

    /// Per desc, the last desc of its run (see `runs`).
    pub fn run_last(&self) -> Vec<u32> {
        let mut last = vec![0; self.runs.len()];
        for i in (0..self.runs.len()).rev() {
            last[i] = match self.runs.get(i + 1) {
                Some(&next) if next == self.runs[i] => last[i + 1],
                _ => i as u32,
            };
        }
        last
    }

    /// Every sample's half width, pixels, in sample order: what the rasterizers read.
    pub fn sample_radii(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.batch.total_samples as usize);
        for (d, r) in self.batch.descs.iter().zip(&self.radii) {
            match r {
                Some(r) => out.extend_from_slice(r),
                None => out.extend(std::iter::repeat(d.half_width).take(d.sample_count as usize)),
            }
        }
        out
    }

    /// Where any piece has explicit sample parameters (a width profile), gives every desc
    /// its own: eval.comp's pipelines take them batch by batch. The others get exactly the
    /// parameters `curve_param` computes (`cpu::curve::range_param`), so they draw the same
    /// bits; each desc is flagged for the vertex stage (`glsl/curve.glsl`, `sample_t`).
    pub(crate) fn finish_params(&mut self) {
        if self.params.iter().all(Option::is_none) {
            return;
        }
        let params = std::mem::take(&mut self.params);
        for (i, p) in params.iter().enumerate() {
            let d = self.batch.descs[i];
            let p = p.clone().unwrap_or_else(|| {
                let param = if d.flags & FLAG_RING != 0 {
                    crate::geometry::cpu::curve::ring_param
                } else {
                    crate::geometry::cpu::curve::range_param
                };
                (0..d.sample_count)
                    .map(|k| param(d.t_range, k, d.sample_count))
                    .collect()
            });
            self.batch.push_params_of(i, &p);
            self.batch.descs[i].flags |= FLAG_EXPLICIT_T;
        }
        self.params = params;
        self.batch.explicit_params = true;
    }

    pub(crate) fn curve(&mut self, curve: &Curve, samples: u32, color: Color, half_width: f32) {
        let desc = self.batch.push_curve(curve, samples);
        desc.color = color;
        desc.half_width = half_width;
        self.count_quads();
    }

    /// A polyline overlay (or, with `discs`, a disc at every point). One piece holds at most
    /// [`MAX_SAMPLES`](crate::limits::MAX_SAMPLES) samples, so longer lists go as several
    /// pieces: discs apart, a line's pieces sharing their end points (issue 32: 1.6 M
    /// intersection rings were one polyline, and the render failed on its sample count).
    pub(crate) fn polyline(&mut self, points: &[Vec4], color: Color, half_width: f32, discs: bool) {
        let max = crate::limits::MAX_SAMPLES as usize;
        let step = if discs { max } else { max - 1 };
        let mut start = 0;
        while start < points.len() {
            let end = (start + max).min(points.len());
            self.polyline_piece(&points[start..end], color, half_width, discs);
            if end == points.len() {
                break;
            }
            start += step;
        }
    }

    fn polyline_piece(&mut self, points: &[Vec4], color: Color, half_width: f32, discs: bool) {
        self.batch.push_points(
            points,
            CurveDesc {
                kind: KIND_POLYLINE,
                segments: 1,
                sample_count: points.len() as u32,
                flags: if discs { FLAG_DISCS } else { 0 },
                color,
                half_width,
                ..CurveDesc::default()
            },
        );
        self.count_quads();
    }

    /// Later curves nearer, 2^-16 apart: the quad path's depth test lets each curve blend into
    /// a pixel once ([`crate::gpu::render`], "Each curve once per pixel"). The steps restart every
    /// [`DEPTH_PASS`] curves, where the quad path clears depth between passes.
    /// The pieces of one run share their first's depth (within a depth pass), so that a
    /// translucent stroke's dashes and subpaths blend into a pixel once too.
    pub(crate) fn set_depths(&mut self) {
        for (i, d) in self.batch.descs.iter_mut().enumerate() {
            let start = self.runs[i] as usize;
            let from = if start / DEPTH_PASS == i / DEPTH_PASS {
                start
            } else {
                i - i % DEPTH_PASS
            };
            d.depth = 1.0 - (from % DEPTH_PASS + 1) as f32 * (1.0 / 65536.0);
        }
    }

    /// Every curve of the scene, each with its overlay if asked: the control polygon under
    /// the curve, and on top of it solid dots at end points and welds and rings at interior
    /// control points (for Hermite splines, the handles P +- V/3, which show the velocities).
    pub fn for_scene(scene: &Scene, options: &RenderOptions) -> DrawList {
        let scale = options.scale;
        let mut list = DrawList::default();
        let mut palette = Palette::for_scene(scene);
        let style = ControlStyle::pick(&mut palette, scene, options);
        for c in &scene.curves {
            list.fill(scene, c, scale);
            let overlay = options.control_polygon || c.show_control;
            // A path's subpaths are stroked apart (no stroke crosses a move-to's gap), each
            // with its own polygon.
            for part in c.curve.subpath_curves() {
                let poly = part.control_polygon();
                if overlay {
                    list.overlay_polygon(&poly, scale, &style);
                }
                let samples = c.samples.resolve(
                    &part,
                    &crate::geometry::projection::ortho_vk(&scene.canvas.view),
                    scene.canvas.viewport(scale),
                );
                if c.stroked {
                    list.stroke(scene, c, &part, samples, [0.0, 1.0], c.color, scale);
                }
                if overlay {
                    list.overlay_points(&poly, scale, &style);
                }
            }
        }
        let middles = vec![0.5; scene.curves.len()];
        list.analysis_overlays(scene, &options.overlays, scale, &middles, &mut palette);
        list.finish_params();
        list.set_depths();
        list
    }

    /// `c`'s fill, if it has one: a ring per subpath (closed by a straight segment from its
    /// last sample to its first), sampled within [`FILL_TOLERANCE`].
    pub(crate) fn fill(&mut self, scene: &Scene, c: &SceneCurve, scale: f32) {
        let Some(fill) = c.fill else {
            return;
        };
        let samples = match c.samples {
            SampleCount::Auto { tolerance } => SampleCount::Auto {
                tolerance: tolerance.min(FILL_TOLERANCE),
            },
            fixed => fixed,
        };
        let first = self.batch.descs.len() as u32;
        for part in c.curve.subpath_curves() {
            let n = samples.resolve(
                &part,
                &crate::geometry::projection::ortho_vk(&scene.canvas.view),
                scene.canvas.viewport(scale),
            );
            // One more: the ring's closing sample.
            self.curve(&part, n.clamp(2, MAX_SAMPLES - 1) + 1, fill.color, 0.0);
            self.batch.descs.last_mut().expect("just pushed").flags |= FLAG_RING;
            // Never stroked: the quad path draws no quads for it.
            *self.quads.last_mut().expect("just pushed") = 0;
        }
        self.fills.push(FillGroup {
            descs: first..self.batch.descs.len() as u32,
            color: fill.color,
            rule: fill.rule,
        });
    }

    /// Whether desc `i` is a fill's ring (drawn only by its fill, never stroked).
    pub fn is_ring(&self, i: usize) -> bool {
        self.batch.descs[i].flags & FLAG_RING != 0
    }

    /// A curve's control polygon (drawn under it).
    pub(crate) fn overlay_polygon(
        &mut self,
        poly: &[(Vec4, bool)],
        scale: f32,
        style: &ControlStyle,
    ) {
        let all: Vec<Vec4> = poly.iter().map(|p| p.0).collect();
        self.polyline(&all, style.polygon, POLYGON_WIDTH * scale / 2.0, false);
    }

    /// A curve's control points (drawn over it): rings at interior points, dots on the curve.
    pub(crate) fn overlay_points(
        &mut self,
        poly: &[(Vec4, bool)],
        scale: f32,
        style: &ControlStyle,
    ) {
        let pick =
            |on: bool| -> Vec<Vec4> { poly.iter().filter(|p| p.1 == on).map(|p| p.0).collect() };
        let interior = pick(false);
        self.polyline(&interior, style.handle, HANDLE_RADIUS * scale, true);
        self.polyline(&interior, style.hole, HANDLE_HOLE * scale, true);
        self.polyline(&pick(true), style.weld, WELD_RADIUS * scale, true);
    }

    /// Strokes `range` of the parameter of `part` (a subpath of `c`, whose whole has
    /// `samples` samples) in `color`: one piece with its share of the samples (at least 2;
    /// none if it has no length), or, for a dashed curve, the parts of its dashes within
    /// `range` (a dash of no length is a dot, one sample). The whole curve keeps exactly
    /// `samples`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn stroke(
        &mut self,
        scene: &Scene,
        c: &SceneCurve,
        part: &Curve,
        samples: u32,
        range: [f32; 2],
        color: Color,
        scale: f32,
    ) {
        let half_width = c.width * scale / 2.0;
        let profile = profile_of(scene, c, part, scale);
        let along = profile.as_ref().map(|(p, arc, span)| Along {
            profile: p,
            arc,
            span: *span,
        });
        // The first piece brings the curve's points; later ones (dashes) share them.
        let mut shared = false;
        let Some(pieces) = piece_ranges(scene, c, part, samples, range, scale) else {
            self.too_many = true;
            return;
        };
        self.stroking = Some((c as *const SceneCurve as usize, color.map(f32::to_bits)));
        for (r, n) in pieces {
            // A profile places samples at its stops (and more where it curves) and gives
            // each its own half width.
            let varying = along
                .as_ref()
                .map(|a| crate::geometry::width::sample_params(a, r, n, scale));
            let n = varying.as_ref().map_or(n, |v| v.0.len() as u32);
            let piece_width = varying
                .as_ref()
                .map_or(half_width, |v| v.1.iter().copied().fold(0.0, f32::max));
            if shared {
                let desc = self.batch.push_piece_of_last(n);
                desc.color = color;
                desc.half_width = piece_width;
                self.count_quads();
            } else {
                self.curve(part, n, color, piece_width);
                shared = true;
            }
            self.batch.descs.last_mut().expect("just pushed").t_range = r;
            if let Some((params, radii)) = varying {
                *self.params.last_mut().expect("just pushed") = Some(params);
                *self.radii.last_mut().expect("just pushed") = Some(radii);
            }
        }
        self.stroking = None;
    }
}

/// The pieces [`DrawList::stroke`] draws of `range` of `part`: each parameter range with its
/// sample count (before a width profile adds its own). None past [`MAX_DRAWN_CURVES`] dashes.
fn piece_ranges(
    scene: &Scene,
    c: &SceneCurve,
    part: &Curve,
    samples: u32,
    range: [f32; 2],
    scale: f32,
) -> Option<Vec<([f32; 2], u32)>> {
    let count = |r: [f32; 2], dot: bool| {
        if r == [0.0, 1.0] {
            Some(samples)
        } else if r[1] > r[0] {
            Some(
                ((f64::from(r[1] - r[0]) * f64::from(samples)).ceil() as u32)
                    .clamp(2, samples.max(2)),
            )
        } else if dot {
            Some(1)
        } else {
            None
        }
    };
    let mut out = Vec::new();
    if c.dash.is_empty() {
        out.extend(count(range, false).map(|n| (range, n)));
        return Some(out);
    }
    for [a, b] in dashes(scene, c, part, scale)? {
        let (a0, b0) = (a.max(range[0]), b.min(range[1]));
        if a == b && a >= range[0] && a <= range[1] {
            out.extend(count([a, a], true).map(|n| ([a, a], n)));
        } else if a0 < b0 {
            out.extend(count([a0, b0], false).map(|n| ([a0, b0], n)));
        }
    }
    Some(out)
}

/// The pieces a still draws of `part` (a subpath of `c`, which has a width profile, with
/// `samples` samples): each piece's sample parameters and half widths in pixels at `scale`,
/// as the renderer draws them (the SVG export fills their outlines).
pub(crate) fn profile_pieces(
    scene: &Scene,
    c: &SceneCurve,
    part: &Curve,
    samples: u32,
    scale: f32,
) -> Vec<(Vec<f32>, Vec<f32>)> {
    let Some((p, arc, span)) = profile_of(scene, c, part, scale) else {
        return Vec::new();
    };
    let along = Along {
        profile: &p,
        arc: &arc,
        span,
    };
    piece_ranges(scene, c, part, samples, [0.0, 1.0], scale)
        .unwrap_or_default()
        .into_iter()
        .map(|(r, n)| crate::geometry::width::sample_params(&along, r, n, scale))
        .collect()
}

/// `c`'s width profile along `part` (one of its subpaths), if it has one: the profile with
/// its welds placed along the whole curve's arc length in output pixels at `scale`, that
/// arc length, and the whole curve's parameter range `part` spans.
fn profile_of(
    scene: &Scene,
    c: &SceneCurve,
    part: &Curve,
    scale: f32,
) -> Option<(Resolved, LengthTable, [f64; 2])> {
    let profile = c.profile.as_ref()?;
    let (arc, weld_s) = c.measure(&scene.canvas, scale);
    // A subpath spans segments a..b of the path's k: global t from a / k to b / k.
    let k = f64::from(c.curve.segments());
    let subpaths = c.curve.subpaths();
    let span = if subpaths.len() <= 1 {
        [0.0, 1.0]
    } else {
        // The subpath whose points these are (subpath_curves copies them).
        let n = part.points().len();
        let a = subpaths
            .iter()
            .copied()
            .find(|&s| {
                c.curve.points().get(4 * s as usize..4 * s as usize + n) == Some(part.points())
            })
            .unwrap_or(0);
        let b = a + part.segments();
        [f64::from(a) / k, f64::from(b) / k]
    };
    Some((profile.resolve(&weld_s), arc, span))
}

/// The world-to-output-pixel scale of each axis at `scale` (lengths in output pixels).
fn pixel_metric(scene: &Scene, scale: f32) -> glam::DVec3 {
    scene.canvas.pixel_metric(scale)
}

/// The parameter ranges of `curve`'s dashes (a part of `c`), laid along its arc length in
/// output pixels at `scale`; None past [`MAX_DRAWN_CURVES`] of them (found before any is
/// mapped to parameters, which costs a root-find each).
fn dashes(scene: &Scene, c: &SceneCurve, curve: &Curve, scale: f32) -> Option<Vec<[f32; 2]>> {
    let arc = ArcLength::in_space(curve, pixel_metric(scene, scale));
    let pattern: Vec<f32> = c.dash.iter().map(|d| d * scale).collect();
    let intervals = dash_intervals(
        arc.total(),
        &pattern,
        c.dash_offset * scale,
        MAX_DRAWN_CURVES + 1,
    );
    if intervals.len() > MAX_DRAWN_CURVES {
        return None;
    }
    // Each end is a root find on the arc-length table (most of a long dashed path's time):
    // runs of dashes on every core, each written in place, so the result is the same.
    let mut params = vec![[0.0f32; 2]; intervals.len()];
    let threads = if intervals.len() < 4096 {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get().min(8))
    };
    let per = intervals.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        for (out, ends) in params.chunks_mut(per).zip(intervals.chunks(per)) {
            let arc = &arc;
            scope.spawn(move || {
                for (o, &[a, b]) in out.iter_mut().zip(ends) {
                    *o = [arc.param_at(a) as f32, arc.param_at(b) as f32];
                }
            });
        }
    });
    Some(params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::tests::{scene, CUBIC};

    /// A dashed curve's dashes share its points (one copy, not one per dash), so memory grows
    /// with the dashes' count, not dashes x the curve's points (issue 23: 11,500 dashes of a
    /// 2,000-point spiral took 1.5 GB).
    #[test]
    fn dashes_share_their_curves_points() {
        let s = scene(
            "[canvas]\nwidth = 100\nheight = 50\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 2.0 }\n\
             [[curve]]\nkind = \"cubic\"\npoints = [[0,0],[1,1],[2,1],[3,0]]\ndash = [2, 2]\n",
        );
        let l = DrawList::for_scene(&s, &RenderOptions::default());
        let descs = &l.batch.descs;
        assert!(descs.len() > 10, "{} dashes", descs.len());
        assert_eq!(l.batch.points.len(), s.curves[0].curve.points().len());
        assert!(descs.iter().all(|d| d.first_point == 0));
        // Each dash its own range, in order.
        assert!(descs.windows(2).all(|w| w[0].t_range[1] <= w[1].t_range[0]));
    }

    /// Issue 32 item 10: an overlay of more points than one piece's MAX_SAMPLES goes as
    /// several pieces (all the discs once each; a line's pieces share their ends), so a
    /// scene with 1.6 M intersections renders its rings.
    #[test]
    fn long_overlays_go_as_several_pieces() {
        let max = crate::limits::MAX_SAMPLES as usize;
        let points: Vec<Vec4> = (0..2 * max + 5)
            .map(|i| Vec4::new(i as f32, 0.0, 0.0, 1.0))
            .collect();
        for discs in [true, false] {
            let mut l = DrawList::default();
            l.polyline(&points, Color::default(), 1.0, discs);
            let descs = &l.batch.descs;
            assert_eq!(descs.len(), 3, "{discs}");
            assert!(descs.iter().all(|d| d.sample_count as usize <= max));
            let total: usize = descs.iter().map(|d| d.sample_count as usize).sum();
            let shared = if discs { 0 } else { descs.len() - 1 };
            assert_eq!(total, points.len() + shared, "{discs}");
            // Each piece starts where the last one ended (a line) or after it (discs).
            for w in descs.windows(2) {
                let end = w[0].first_point + w[0].sample_count;
                assert_eq!(w[1].first_point, end, "{discs}");
                let (last, next) = (
                    l.batch.points[end as usize - 1],
                    l.batch.points[w[1].first_point as usize],
                );
                assert_eq!(last == next, !discs, "{discs}");
            }
        }
        // Short ones stay one piece.
        let mut l = DrawList::default();
        l.polyline(&points[..10], Color::default(), 1.0, true);
        assert_eq!(l.batch.descs.len(), 1);
    }

    #[test]
    fn draw_list_without_and_with_overlay() {
        let s = scene(CUBIC);
        let plain = DrawList::for_scene(&s, &RenderOptions::default());
        assert_eq!(plain.batch.descs.len(), 1);
        assert_eq!(plain.quads, vec![9]);
        assert_eq!(plain.batch.descs[0].half_width, 1.5);
        let o = RenderOptions {
            control_polygon: true,
            scale: 2.0,
            ..RenderOptions::default()
        };
        let l = DrawList::for_scene(&s, &o);
        // polygon, curve, handle rings (outer, hole), end points
        assert_eq!(l.batch.descs.len(), 5);
        assert_eq!(l.batch.descs[1].half_width, 3.0);
        assert_eq!(l.quads, vec![3, 9, 2, 2, 2]);
        assert_eq!(l.batch.descs[2].flags, FLAG_DISCS);
        assert_eq!(l.batch.descs[4].first_point, 4 + 4 + 2 + 2);
    }
}
