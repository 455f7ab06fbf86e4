//! What one frame of an animation draws ([`Frame`]): each curve traced from 0 to its t (the
//! rest faint with `ghost`), the construction at t, and a marker at P(t).

use super::draw_list::{ControlStyle, DrawList};
use super::palette::Palette;
use super::RenderOptions;
use crate::draw::frame::Frame;
use crate::geometry::construction::construction;
use crate::geometry::cpu::spline::spline_segment;
use crate::geometry::curve::Curve;
use crate::scene::{Color, Scene};
use glam::Vec4;

/// Construction styles, in pixels at scale 1: level r of de Casteljau in `LEVEL_COLORS[r]`
/// (level 0, the control polygon, gray; then the tab10 green, orange, cyan, pink), each
/// replaced by another where a curve of the scene has (nearly) its colour
/// ([`super::palette`]).
pub const LEVEL_COLORS: [Color; 5] = [
    [0.498, 0.498, 0.498, 1.0],
    [0.173, 0.627, 0.173, 1.0],
    [1.0, 0.498, 0.055, 1.0],
    [0.090, 0.745, 0.812, 1.0],
    [0.890, 0.467, 0.761, 1.0],
];
const LEVEL_WIDTH: f32 = 1.5;
const LEVEL_RADIUS: f32 = 3.5;
/// The marker at P(t): tab10 red.
pub const MARKER_COLOR: Color = [0.839, 0.153, 0.157, 1.0];
const MARKER_RADIUS: f32 = 6.0;
/// How much of the background a ghost's color takes.
const GHOST_FADE: f32 = 0.75;

/// `color` faded toward the background (kept opaque where it was, so the renderer's
/// opaque path still applies).
fn ghost_color(color: Color, background: Color) -> Color {
    let f = |c: f32, b: f32| c * (1.0 - GHOST_FADE) + b * GHOST_FADE;
    [
        f(color[0], background[0]),
        f(color[1], background[1]),
        f(color[2], background[2]),
        color[3],
    ]
}

/// For a curve traced to global `t`, each subpath part's own traced fraction: a path's
/// subpaths are stroked apart and span their share of its segments; other curves are one part.
fn part_fractions(curve: &Curve, t: f32) -> Vec<f32> {
    let starts = curve.subpaths();
    if starts.len() <= 1 {
        return vec![t];
    }
    let k = curve.segments();
    let (i, s) = spline_segment(t, k);
    let f = i as f32 + s;
    let ends = starts.iter().skip(1).copied().chain(std::iter::once(k));
    starts
        .iter()
        .zip(ends)
        .map(|(&a, b)| ((f - a as f32) / (b - a) as f32).clamp(0.0, 1.0))
        .collect()
}

impl DrawList {
    /// One frame of `scene`: every curve traced from 0 to `frame.t[i]` (the rest drawn
    /// faintly with `frame.ghost`), the overlays of [`DrawList::for_scene`], the construction
    /// at t with `frame.construction`, and on top a marker at P(t) for every curve.
    pub fn for_frame(scene: &Scene, options: &RenderOptions, frame: &Frame) -> DrawList {
        let scale = options.scale;
        let mut list = DrawList::default();
        let mut palette = Palette::for_scene(scene);
        // Construction levels apart from the curves and each other, the marker apart from all.
        let levels = frame
            .construction
            .then(|| LEVEL_COLORS.map(|c| palette.pick(c)));
        let style = ControlStyle::pick(&mut palette, scene, options);
        let marker_color = palette.pick(MARKER_COLOR);
        let clip = crate::geometry::projection::ortho_vk(&scene.canvas.view);
        let viewport = scene.canvas.viewport(scale);
        for (c, &t) in scene.curves.iter().zip(&frame.t) {
            let overlay = options.control_polygon || c.show_control;
            let parts = c.curve.subpath_curves();
            for (part, traced) in parts.iter().zip(part_fractions(&c.curve, t)) {
                let poly = part.control_polygon();
                if overlay {
                    list.overlay_polygon(&poly, scale, &style);
                }
                let n = c.samples.resolve(part, &clip, viewport);
                if frame.ghost {
                    let faint = ghost_color(c.color, scene.canvas.background);
                    list.stroke(scene, c, part, n, [traced, 1.0], faint, scale);
                }
                list.stroke(scene, c, part, n, [0.0, traced], c.color, scale);
                if overlay {
                    list.overlay_points(&poly, scale, &style);
                }
            }
        }
        if let Some(levels) = levels {
            for (i, (c, &t)) in scene.curves.iter().zip(&frame.t).enumerate() {
                if frame.construction_of.is_some_and(|only| only != i) {
                    continue;
                }
                let k = construction(&c.curve, t);
                for (r, level) in k.levels.iter().enumerate().filter(|(_, l)| l.len() > 1) {
                    let color = levels[r % levels.len()];
                    list.polyline(level, color, LEVEL_WIDTH * scale / 2.0, false);
                    list.polyline(level, color, LEVEL_RADIUS * scale, true);
                }
            }
        }
        let markers: Vec<Vec4> = scene
            .curves
            .iter()
            .zip(&frame.t)
            .map(|(c, &t)| crate::geometry::cpu::curve::evaluate(&c.curve, t).p)
            .collect();
        list.analysis_overlays(scene, &options.overlays, scale, &frame.t, &mut palette);
        list.polyline(&markers, marker_color, MARKER_RADIUS * scale, true);
        list.finish_params();
        list.set_depths();
        list
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::frame::{frame_at, FrameStyle};
    use crate::draw::tests::{scene, CUBIC};
    use crate::shader_types::FLAG_DISCS;

    #[test]
    fn frame_traces_ghosts_constructs_and_marks() {
        let s = scene(CUBIC);
        let style = FrameStyle {
            construction: true,
            ghost: true,
            constant_speed: false,
        };
        let l = DrawList::for_frame(&s, &RenderOptions::default(), &frame_at(&s, 0.25, style));
        // ghost, traced, 3 construction levels (lines, discs), marker
        assert_eq!(l.batch.descs.len(), 2 + 3 * 2 + 1);
        assert_eq!(l.batch.descs[0].t_range, [0.25, 1.0]);
        assert_eq!(l.batch.descs[1].t_range, [0.0, 0.25]);
        // 10 samples for the whole curve: ceil(7.5) and ceil(2.5).
        assert_eq!(l.quads[..2], [7, 2]);
        assert_eq!(l.batch.descs[1].color, s.curves[0].color);
        assert_ne!(l.batch.descs[0].color, s.curves[0].color);
        let marker = l.batch.descs.last().unwrap();
        assert_eq!(marker.flags, FLAG_DISCS);
        assert_eq!(marker.color, MARKER_COLOR);
        let at = l.batch.points[marker.first_point as usize];
        assert_eq!(
            at,
            crate::geometry::cpu::curve::evaluate(&s.curves[0].curve, 0.25).p
        );
        // Without ghost and construction: the traced part and the marker.
        let plain = DrawList::for_frame(
            &s,
            &RenderOptions::default(),
            &frame_at(&s, 0.25, FrameStyle::default()),
        );
        assert_eq!(plain.batch.descs.len(), 2);
        // At t = 0 nothing is traced yet: only the marker.
        let start = DrawList::for_frame(
            &s,
            &RenderOptions::default(),
            &frame_at(&s, 0.0, FrameStyle::default()),
        );
        assert_eq!(start.batch.descs.len(), 1);
    }

    #[test]
    fn path_parts_trace_in_turn() {
        let c = Curve::path(
            (0..12)
                .map(|i| Vec4::new(i as f32, 0.0, 0.0, 1.0))
                .collect(),
            vec![0, 2],
        )
        .unwrap();
        assert_eq!(part_fractions(&c, 0.5), vec![0.75, 0.0]);
        assert_eq!(part_fractions(&c, 0.75), vec![1.0, 0.25]);
        assert_eq!(part_fractions(&c, 1.0), vec![1.0, 1.0]);
    }
}
