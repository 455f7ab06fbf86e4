//! What a scene draws: its curves and, where asked, their control polygons, packed for the
//! shaders in drawing order.

use super::RenderOptions;
use crate::curve::Curve;
use crate::eval::Packed;
use crate::scene::{Color, Scene};
use crate::shader_types::{CurveDesc, FLAG_DISCS, KIND_POLYLINE};
use glam::Vec4;

/// Overlay styles, in pixels at scale 1.
pub(super) const POLYGON_COLOR: Color = [0.55, 0.55, 0.55, 1.0];
pub(super) const POLYGON_WIDTH: f32 = 1.5;
pub(super) const WELD_COLOR: Color = [0.1, 0.1, 0.1, 1.0];
pub(super) const WELD_RADIUS: f32 = 4.5;
pub(super) const HANDLE_COLOR: Color = [0.35, 0.35, 0.35, 1.0];
pub(super) const HANDLE_RADIUS: f32 = 4.0;
pub(super) const HANDLE_HOLE: f32 = 2.5;
pub(super) const HOLE_COLOR: Color = [1.0, 1.0, 1.0, 1.0];

/// What the vertex shader draws: points and descs in its buffers, and the quad count of each
/// desc, in drawing order.
#[derive(Debug, Default)]
pub struct DrawList {
    pub packed: Packed,
    pub quads: Vec<u32>,
}

impl DrawList {
    /// One quad per segment between samples, or per sample for discs.
    fn count_quads(&mut self) {
        let desc = self.packed.descs.last().unwrap();
        let n = desc.sample_count;
        let quads = if desc.flags & FLAG_DISCS != 0 {
            n
        } else {
            n.saturating_sub(1).max(1)
        };
        self.quads.push(quads);
    }

    pub(super) fn curve(&mut self, curve: &Curve, samples: u32, color: Color, half_width: f32) {
        let desc = self.packed.push_curve(curve, samples);
        desc.color = color;
        desc.half_width = half_width;
        self.count_quads();
    }

    pub(super) fn polyline(&mut self, points: &[Vec4], color: Color, half_width: f32, discs: bool) {
        if points.is_empty() {
            return;
        }
        self.packed.push_points(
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

    /// Later curves nearer: with the depth test LESS, each curve covers a pixel once.
    pub(super) fn set_depths(&mut self) {
        for (i, d) in self.packed.descs.iter_mut().enumerate() {
            d.depth = 1.0 - (i + 1) as f32 * (1.0 / 65536.0);
        }
    }

    /// Every curve of the scene, each with its overlay if asked: the control polygon under
    /// the curve, and on top of it solid dots at end points and welds and rings at interior
    /// control points (for Hermite splines, the handles P +- V/3, which show the velocities).
    pub fn for_scene(scene: &Scene, options: &RenderOptions) -> DrawList {
        let s = options.scale;
        let mut list = DrawList::default();
        for c in &scene.curves {
            let overlay = options.control_polygon || c.show_control;
            // A path's subpaths are stroked apart (no stroke crosses a move-to's gap), each
            // with its own polygon.
            for part in c.curve.subpath_curves() {
                let poly = part.control_polygon();
                if overlay {
                    let all: Vec<Vec4> = poly.iter().map(|p| p.0).collect();
                    list.polyline(&all, POLYGON_COLOR, POLYGON_WIDTH * s / 2.0, false);
                }
                let samples = c.samples.resolve(
                    &part,
                    &crate::projection::ortho_vk(&scene.canvas.view),
                    scene.canvas.viewport(s),
                );
                list.curve(&part, samples, c.color, c.width * s / 2.0);
                if overlay {
                    let pick = |on: bool| -> Vec<Vec4> {
                        poly.iter().filter(|p| p.1 == on).map(|p| p.0).collect()
                    };
                    let interior = pick(false);
                    list.polyline(&interior, HANDLE_COLOR, HANDLE_RADIUS * s, true);
                    list.polyline(&interior, HOLE_COLOR, HANDLE_HOLE * s, true);
                    list.polyline(&pick(true), WELD_COLOR, WELD_RADIUS * s, true);
                }
            }
        }
        // Later curves nearer: with the depth test LESS, each curve covers a pixel once.
        for (i, d) in list.packed.descs.iter_mut().enumerate() {
            d.depth = 1.0 - (i + 1) as f32 * (1.0 / 65536.0);
        }
        list
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{scene, CUBIC};
    use super::*;

    #[test]
    fn draw_list_without_and_with_overlay() {
        let s = scene(CUBIC);
        let plain = DrawList::for_scene(&s, &RenderOptions::default());
        assert_eq!(plain.packed.descs.len(), 1);
        assert_eq!(plain.quads, vec![9]);
        assert_eq!(plain.packed.descs[0].half_width, 1.5);
        let o = RenderOptions {
            control_polygon: true,
            scale: 2.0,
            ..RenderOptions::default()
        };
        let l = DrawList::for_scene(&s, &o);
        // polygon, curve, handle rings (outer, hole), end points
        assert_eq!(l.packed.descs.len(), 5);
        assert_eq!(l.packed.descs[1].half_width, 3.0);
        assert_eq!(l.quads, vec![3, 9, 2, 2, 2]);
        assert_eq!(l.packed.descs[2].flags, FLAG_DISCS);
        assert_eq!(l.packed.descs[4].first_point, 4 + 4 + 2 + 2);
    }
}
