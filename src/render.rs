//! The stroke renderer: every curve of a [`Scene`] evaluated and stroked in the vertex stage
//! (`glsl/stroke.vert`, `glsl/stroke.frag`), drawn headless with dynamic rendering into an
//! MSAA color image, resolved, and read back as an [`RgbaImage`].

use crate::curve::Curve;
use crate::eval::Packed;
use crate::projection::ortho_vk;
use crate::scene::{Color, Scene, MAX_CANVAS};
use crate::shader_types::{CurveDesc, StrokePush, FLAG_DISCS, KIND_POLYLINE};
use crate::shaders::{self, Variant};
use crate::vk::command::{submit_and_wait, Target, Transition, NONE};
use crate::vk::pipeline::{GraphicsDesc, Interface, Pipeline};
use crate::vk::{conv, Buffer, Context, Image, VkError};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;
use image::RgbaImage;
use std::collections::hash_map::Entry;
use std::collections::HashMap;
use std::sync::Mutex;
use thiserror::Error;

/// Most pixels one image may have (64 Mpx: 1 GiB of 4x MSAA color).
pub const MAX_PIXELS: u64 = 1 << 26;
/// Largest `--scale`.
pub const MAX_SCALE: f32 = 16.0;

const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

#[derive(Debug, Error)]
pub enum RenderError {
    #[error(
        "the image would be {width}x{height} pixels; the limit is {limit} pixels a side \
         (the device's maxImageDimension2D, at most {MAX_CANVAS}) and {MAX_PIXELS} pixels in all"
    )]
    TooLarge { width: u64, height: u64, limit: u32 },
    #[error("--scale must be above 0 and at most {MAX_SCALE}, got {0}")]
    Scale(f32),
    #[error("MSAA {requested}x is not supported here; this device offers {supported:?}")]
    Msaa { requested: u32, supported: Vec<u32> },
    #[error(transparent)]
    Vulkan(#[from] VkError),
}

/// How to render.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// MSAA samples per pixel: 1 or 4 (lavapipe offers only these).
    pub msaa: u32,
    /// Multiplies the canvas size and every stroke width.
    pub scale: f32,
    /// Draw every curve's control polygon (as a curve's `show_control = true` does).
    pub control_polygon: bool,
    /// Shader variant ([`Variant::BookFractBug`] draws splines with the book's bug).
    pub variant: Variant,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            msaa: 4,
            scale: 1.0,
            control_polygon: false,
            variant: Variant::Fixed,
        }
    }
}

/// Overlay styles, in pixels at scale 1.
const POLYGON_COLOR: Color = [0.55, 0.55, 0.55, 1.0];
const POLYGON_WIDTH: f32 = 1.5;
const WELD_COLOR: Color = [0.1, 0.1, 0.1, 1.0];
const WELD_RADIUS: f32 = 4.5;
const HANDLE_COLOR: Color = [0.35, 0.35, 0.35, 1.0];
const HANDLE_RADIUS: f32 = 4.0;
const HANDLE_HOLE: f32 = 2.5;
const HOLE_COLOR: Color = [1.0, 1.0, 1.0, 1.0];

/// What the vertex shader draws: points and descs in its buffers, and the vertex count of each
/// desc, in drawing order.
#[derive(Debug, Default)]
pub struct DrawList {
    pub packed: Packed,
    pub vertices: Vec<u32>,
}

impl DrawList {
    /// Six vertices (a quad) per segment between samples, or per sample for discs.
    fn count_vertices(&mut self) {
        let desc = self.packed.descs.last().unwrap();
        let n = desc.sample_count;
        let quads = if desc.flags & FLAG_DISCS != 0 {
            n
        } else {
            n.saturating_sub(1).max(1)
        };
        self.vertices.push(6 * quads);
    }

    fn curve(&mut self, curve: &Curve, samples: u32, color: Color, half_width: f32) {
        let desc = self.packed.push_curve(curve, samples);
        desc.color = color;
        desc.half_width = half_width;
        self.count_vertices();
    }

    fn polyline(&mut self, points: &[Vec4], color: Color, half_width: f32, discs: bool) {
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
        self.count_vertices();
    }

    /// Every curve of the scene, each with its overlay if asked: the control polygon under
    /// the curve, and on top of it solid dots at end points and welds and rings at interior
    /// control points (for Hermite splines, the handles P +- V/3, which show the velocities).
    pub fn for_scene(scene: &Scene, options: &RenderOptions) -> DrawList {
        let s = options.scale;
        let mut list = DrawList::default();
        for c in &scene.curves {
            let overlay = options.control_polygon || c.show_control;
            let poly = c.curve.control_polygon();
            if overlay {
                let all: Vec<Vec4> = poly.iter().map(|p| p.0).collect();
                list.polyline(&all, POLYGON_COLOR, POLYGON_WIDTH * s / 2.0, false);
            }
            list.curve(&c.curve, c.samples, c.color, c.width * s / 2.0);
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
        list
    }
}

/// Image size for a canvas at `scale`, checked against the limits.
pub fn output_size(scene: &Scene, scale: f32, side_limit: u32) -> Result<(u32, u32), RenderError> {
    if !(scale > 0.0 && scale <= MAX_SCALE) {
        return Err(RenderError::Scale(scale));
    }
    let w = (f64::from(scene.canvas.width) * f64::from(scale))
        .round()
        .max(1.0) as u64;
    let h = (f64::from(scene.canvas.height) * f64::from(scale))
        .round()
        .max(1.0) as u64;
    let limit = side_limit.min(MAX_CANVAS);
    if w > u64::from(limit) || h > u64::from(limit) || w * h > MAX_PIXELS {
        return Err(RenderError::TooLarge {
            width: w,
            height: h,
            limit,
        });
    }
    Ok((w as u32, h as u32))
}

/// Renders scenes; keeps its pipelines (one per MSAA count and shader variant) for reuse.
pub struct Renderer<'c> {
    ctx: &'c Context,
    stencil_format: vk::Format,
    pipelines: Mutex<HashMap<(u32, Variant), Pipeline<'c>>>,
}

fn stencil_aspect(format: vk::Format) -> vk::ImageAspectFlags {
    if format == vk::Format::S8_UINT {
        vk::ImageAspectFlags::STENCIL
    } else {
        vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
    }
}

impl<'c> Renderer<'c> {
    pub fn new(ctx: &'c Context) -> Result<Self, VkError> {
        if !ctx.sample_rate_shading() {
            return Err(VkError::MissingFeature("sampleRateShading"));
        }
        let stencil_format = [
            vk::Format::S8_UINT,
            vk::Format::D24_UNORM_S8_UINT,
            vk::Format::D32_SFLOAT_S8_UINT,
        ]
        .into_iter()
        .find(|&f| ctx.optimal_tiling_supports(f, vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT))
        .ok_or(VkError::MissingFeature("a stencil attachment format"))?;
        Ok(Renderer {
            ctx,
            stencil_format,
            pipelines: Mutex::new(HashMap::new()),
        })
    }

    /// MSAA counts usable for both color and stencil.
    pub fn supported_msaa(&self) -> Vec<u32> {
        let l = self.ctx.limits();
        conv::sample_counts(l.framebuffer_color_sample_counts & l.framebuffer_stencil_sample_counts)
    }

    fn with_pipeline<R>(
        &self,
        msaa: u32,
        variant: Variant,
        f: impl FnOnce(&Pipeline<'c>) -> R,
    ) -> Result<R, VkError> {
        let mut map = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        let pipeline = match map.entry((msaa, variant)) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(e) => e.insert(self.create_pipeline(msaa, variant)?),
        };
        Ok(f(pipeline))
    }

    fn create_pipeline(&self, msaa: u32, variant: Variant) -> Result<Pipeline<'c>, VkError> {
        let stencil = vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::REPLACE,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::NOT_EQUAL,
            compare_mask: 0xff,
            write_mask: 0xff,
            reference: 0,
        };
        let blend = vk::PipelineColorBlendAttachmentState {
            blend_enable: vk::TRUE,
            src_color_blend_factor: vk::BlendFactor::ONE,
            dst_color_blend_factor: vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
            color_blend_op: vk::BlendOp::ADD,
            src_alpha_blend_factor: vk::BlendFactor::ONE,
            dst_alpha_blend_factor: vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
            alpha_blend_op: vk::BlendOp::ADD,
            color_write_mask: vk::ColorComponentFlags::RGBA,
        };
        Pipeline::graphics(
            self.ctx,
            &GraphicsDesc {
                vertex: shaders::spirv("stroke.vert", variant),
                fragment: shaders::spirv("stroke.frag", variant),
                color_format: COLOR_FORMAT,
                stencil_format: Some(self.stencil_format),
                samples: conv::sample_count_flags(msaa).unwrap(),
                sample_shading: msaa > 1,
                stencil: Some(stencil),
                blend,
            },
            &Interface {
                storage_buffers: 2,
                stages: vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                push_constant_size: std::mem::size_of::<StrokePush>() as u32,
            },
        )
    }

    /// Renders `scene` to an image of the canvas size times `options.scale`.
    pub fn render(&self, scene: &Scene, options: &RenderOptions) -> Result<RgbaImage, RenderError> {
        let supported = self.supported_msaa();
        if !supported.contains(&options.msaa) {
            return Err(RenderError::Msaa {
                requested: options.msaa,
                supported,
            });
        }
        let (width, height) = output_size(
            scene,
            options.scale,
            self.ctx.limits().max_image_dimension2_d,
        )?;
        let list = DrawList::for_scene(scene, options);
        let pixels = self.with_pipeline(options.msaa, options.variant, |p| {
            self.draw(p, scene, &list, width, height, options.msaa)
        })??;
        Ok(pixels)
    }

    fn draw(
        &self,
        pipeline: &Pipeline<'_>,
        scene: &Scene,
        list: &DrawList,
        width: u32,
        height: u32,
        msaa: u32,
    ) -> Result<RgbaImage, RenderError> {
        let ctx = self.ctx;
        let extent = vk::Extent2D { width, height };
        let samples = conv::sample_count_flags(msaa).unwrap();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let points = Buffer::with_data(ctx, "stroke points", storage, &list.packed.points)?;
        let descs = Buffer::with_data(ctx, "stroke curves", storage, &list.packed.descs)?;
        let set = pipeline.bind(&[&points, &descs])?;
        let color_aspect = vk::ImageAspectFlags::COLOR;
        let resolved = Image::new(
            ctx,
            "resolved color",
            extent,
            COLOR_FORMAT,
            vk::SampleCountFlags::TYPE_1,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            color_aspect,
        )?;
        let multisampled = if msaa > 1 {
            Some(Image::new(
                ctx,
                "msaa color",
                extent,
                COLOR_FORMAT,
                samples,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
                color_aspect,
            )?)
        } else {
            None
        };
        let stencil_aspect = stencil_aspect(self.stencil_format);
        let stencil = Image::new(
            ctx,
            "stencil",
            extent,
            self.stencil_format,
            samples,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
            stencil_aspect,
        )?;
        let bytes = u64::from(width) * u64::from(height) * 4;
        let readback = Buffer::new(
            ctx,
            "image readback",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let bg = scene.canvas.background;
        let clear = [bg[0] * bg[3], bg[1] * bg[3], bg[2] * bg[3], bg[3]];
        let push_base = StrokePush {
            clip_from_world: ortho_vk(&scene.canvas.view).to_cols_array_2d(),
            viewport: [width as f32, height as f32],
            curve: 0,
            pad0: 0,
        };

        let attach = (
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
        );
        let to_attachment = |image| Transition {
            image,
            old: vk::ImageLayout::UNDEFINED,
            new: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            src: NONE,
            dst: attach,
        };
        let mut transitions: Vec<_> = [Some(&resolved), multisampled.as_ref()]
            .into_iter()
            .flatten()
            .map(to_attachment)
            .collect();
        transitions.push(Transition {
            image: &stencil,
            old: vk::ImageLayout::UNDEFINED,
            new: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            src: NONE,
            dst: (
                vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                    | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
                vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
                    | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
        });
        let target = Target {
            color: multisampled.as_ref().unwrap_or(&resolved),
            resolve: multisampled.as_ref().map(|_| &resolved),
            stencil: &stencil,
            clear,
            extent,
        };
        submit_and_wait(ctx, |rec| {
            rec.transitions(&transitions);
            rec.begin_rendering(&target);
            rec.bind(pipeline, &set);
            for (i, &vertices) in list.vertices.iter().enumerate() {
                // Each draw marks the samples it covers with its own stencil value and skips
                // samples it already marked. 255 values, then the stencil is cleared.
                if i > 0 && i % 255 == 0 {
                    rec.clear_stencil(extent);
                }
                rec.set_stencil_reference((i % 255) as u32 + 1);
                rec.push_constants(
                    pipeline,
                    &StrokePush {
                        curve: i as u32,
                        ..push_base
                    },
                );
                rec.draw(vertices);
            }
            rec.end_rendering();
            rec.transitions(&[Transition {
                image: &resolved,
                old: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                new: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                src: attach,
                dst: (
                    vk::PipelineStageFlags2::COPY,
                    vk::AccessFlags2::TRANSFER_READ,
                ),
            }]);
            rec.copy_image_to_buffer(&resolved, &readback, extent);
            rec.transfer_to_host();
        })?;
        let mut rgba = readback.mapped()[..bytes as usize].to_vec();
        unpremultiply(&mut rgba);
        Ok(RgbaImage::from_raw(width, height, rgba).expect("buffer holds the whole image"))
    }
}

/// Straight alpha for PNG from the premultiplied pixels the renderer blends in.
fn unpremultiply(rgba: &mut [u8]) {
    for px in rgba.chunks_exact_mut(4) {
        let a = u32::from(px[3]);
        if a != 0 && a != 255 {
            for c in &mut px[..3] {
                *c = ((u32::from(*c) * 255 + a / 2) / a).min(255) as u8;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Scene {
        Scene::parse(text, "t.toml").unwrap()
    }

    const CUBIC: &str = "[canvas]\nwidth = 100\nheight = 50\n[[curve]]\nkind = \"cubic\"\npoints = [[0,0],[1,1],[2,1],[3,0]]\nwidth = 3\nsamples = 10\n";

    #[test]
    fn draw_list_without_and_with_overlay() {
        let s = scene(CUBIC);
        let plain = DrawList::for_scene(&s, &RenderOptions::default());
        assert_eq!(plain.packed.descs.len(), 1);
        assert_eq!(plain.vertices, vec![6 * 9]);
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
        assert_eq!(l.vertices, vec![6 * 3, 6 * 9, 6 * 2, 6 * 2, 6 * 2]);
        assert_eq!(l.packed.descs[2].flags, FLAG_DISCS);
        assert_eq!(l.packed.descs[4].first_point, 4 + 4 + 2 + 2);
    }

    #[test]
    fn sizes_and_limits() {
        let s = scene(CUBIC);
        assert_eq!(output_size(&s, 1.0, 16384).unwrap(), (100, 50));
        assert_eq!(output_size(&s, 2.5, 16384).unwrap(), (250, 125));
        assert!(matches!(
            output_size(&s, 0.0, 16384),
            Err(RenderError::Scale(_))
        ));
        assert!(matches!(
            output_size(&s, f32::NAN, 16384),
            Err(RenderError::Scale(_))
        ));
        assert!(matches!(
            output_size(&s, 1.0, 64),
            Err(RenderError::TooLarge { .. })
        ));
    }

    #[test]
    fn unpremultiply_pixels() {
        let mut px = [64, 32, 0, 128, 10, 20, 30, 255, 0, 0, 0, 0];
        unpremultiply(&mut px);
        assert_eq!(px, [128, 64, 0, 128, 10, 20, 30, 255, 0, 0, 0, 0]);
    }
}
