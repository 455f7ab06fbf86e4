//! The stroke renderer: every curve of a [`Scene`] evaluated and stroked in the vertex stage
//! (`glsl/stroke.vert`, `glsl/stroke.frag`), drawn headless with dynamic rendering into an
//! MSAA color image, resolved, and read back as an [`RgbaImage`].

use crate::curve::Curve;
use crate::projection::ortho_vk;
use crate::scene::{Color, Scene, MAX_CANVAS};
use crate::shader_types::{CurveDesc, StrokePush, FLAG_DISCS, KIND_POLYLINE};
use crate::shaders::{self, Variant};
use crate::vk::command::{memory_barrier, submit_and_wait};
use crate::vk::image::subresource_range;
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
    pub points: Vec<Vec4>,
    pub descs: Vec<CurveDesc>,
    pub vertices: Vec<u32>,
}

impl DrawList {
    fn push(&mut self, points: &[Vec4], desc: CurveDesc) {
        let first_point = self.points.len() as u32;
        self.points.extend_from_slice(points);
        let n = desc.sample_count;
        let quads = if desc.flags & FLAG_DISCS != 0 {
            n
        } else {
            n.saturating_sub(1).max(1)
        };
        self.vertices.push(6 * quads);
        let first_velocity = if desc.first_velocity != 0 {
            first_point + desc.first_velocity
        } else {
            0
        };
        self.descs.push(CurveDesc {
            first_point,
            first_velocity,
            ..desc
        });
    }

    fn curve(&mut self, curve: &Curve, samples: u32, color: Color, half_width: f32) {
        let mut pts = curve.points().to_vec();
        let first_velocity = if curve.velocities().is_empty() {
            0
        } else {
            pts.len() as u32
        };
        pts.extend_from_slice(curve.velocities());
        self.push(
            &pts,
            CurveDesc {
                kind: curve.kind().gpu_id(),
                segments: curve.segments(),
                first_velocity,
                sample_count: samples,
                color,
                half_width,
                ..CurveDesc::default()
            },
        );
    }

    fn polyline(&mut self, points: &[Vec4], color: Color, half_width: f32, discs: bool) {
        if points.is_empty() {
            return;
        }
        self.push(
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
        .find(|&f| {
            // SAFETY: plain query.
            let props = unsafe {
                ctx.instance()
                    .get_physical_device_format_properties(ctx.physical_device(), f)
            };
            props
                .optimal_tiling_features
                .contains(vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT)
        })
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
        let points = Buffer::with_data(ctx, "stroke points", storage, &list.points)?;
        let descs = Buffer::with_data(ctx, "stroke curves", storage, &list.descs)?;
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

        submit_and_wait(ctx, |device, cmd| {
            let attach = vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT;
            let tests = vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
                | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS;
            let mut barriers = vec![layout_barrier(
                resolved.raw(),
                color_aspect,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
                (attach, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
            )];
            if let Some(ms) = &multisampled {
                barriers.push(layout_barrier(
                    ms.raw(),
                    color_aspect,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
                    (attach, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
                ));
            }
            barriers.push(layout_barrier(
                stencil.raw(),
                stencil_aspect,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
                (
                    tests,
                    vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
                        | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE,
                ),
            ));
            // SAFETY (whole closure): recording into a fresh command buffer; every object
            // used lives until submit_and_wait has waited for the GPU.
            unsafe {
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().image_memory_barriers(&barriers),
                );
            }
            let clear_color = vk::ClearValue {
                color: vk::ClearColorValue { float32: clear },
            };
            let mut color = vk::RenderingAttachmentInfo::default()
                .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .clear_value(clear_color);
            color = match &multisampled {
                Some(ms) => color
                    .image_view(ms.view())
                    .store_op(vk::AttachmentStoreOp::DONT_CARE)
                    .resolve_mode(vk::ResolveModeFlags::AVERAGE)
                    .resolve_image_view(resolved.view())
                    .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
                None => color
                    .image_view(resolved.view())
                    .store_op(vk::AttachmentStoreOp::STORE),
            };
            let stencil_clear = vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            };
            let stencil_attachment = vk::RenderingAttachmentInfo::default()
                .image_view(stencil.view())
                .image_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .clear_value(stencil_clear);
            let area = vk::Rect2D {
                offset: vk::Offset2D::default(),
                extent,
            };
            let colors = [color];
            let rendering = vk::RenderingInfo::default()
                .render_area(area)
                .layer_count(1)
                .color_attachments(&colors)
                .stencil_attachment(&stencil_attachment);
            let viewport = vk::Viewport {
                x: 0.0,
                y: 0.0,
                width: width as f32,
                height: height as f32,
                min_depth: 0.0,
                max_depth: 1.0,
            };
            unsafe {
                device.cmd_begin_rendering(cmd, &rendering);
                device.cmd_set_viewport(cmd, 0, &[viewport]);
                device.cmd_set_scissor(cmd, 0, &[area]);
                device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw);
                device.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    pipeline.layout,
                    0,
                    &[set.raw],
                    &[],
                );
            }
            for (i, &vertices) in list.vertices.iter().enumerate() {
                // Each draw marks the samples it covers with its own stencil value and skips
                // samples it already marked. 255 values, then the stencil is cleared.
                let reference = (i % 255) as u32 + 1;
                let push = StrokePush {
                    curve: i as u32,
                    ..push_base
                };
                unsafe {
                    if i > 0 && i % 255 == 0 {
                        device.cmd_clear_attachments(
                            cmd,
                            &[vk::ClearAttachment {
                                aspect_mask: vk::ImageAspectFlags::STENCIL,
                                color_attachment: 0,
                                clear_value: stencil_clear,
                            }],
                            &[vk::ClearRect {
                                rect: area,
                                base_array_layer: 0,
                                layer_count: 1,
                            }],
                        );
                    }
                    device.cmd_set_stencil_reference(
                        cmd,
                        vk::StencilFaceFlags::FRONT_AND_BACK,
                        reference,
                    );
                    device.cmd_push_constants(
                        cmd,
                        pipeline.layout,
                        vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                        0,
                        bytemuck::bytes_of(&push),
                    );
                    device.cmd_draw(cmd, vertices, 1, 0, 0);
                }
            }
            unsafe { device.cmd_end_rendering(cmd) };
            let to_copy = [layout_barrier(
                resolved.raw(),
                color_aspect,
                vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                (attach, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
                (
                    vk::PipelineStageFlags2::COPY,
                    vk::AccessFlags2::TRANSFER_READ,
                ),
            )];
            let region = [vk::BufferImageCopy {
                buffer_offset: 0,
                buffer_row_length: 0,
                buffer_image_height: 0,
                image_subresource: vk::ImageSubresourceLayers {
                    aspect_mask: color_aspect,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                },
                image_offset: vk::Offset3D::default(),
                image_extent: vk::Extent3D {
                    width,
                    height,
                    depth: 1,
                },
            }];
            unsafe {
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().image_memory_barriers(&to_copy),
                );
                device.cmd_copy_image_to_buffer(
                    cmd,
                    resolved.raw(),
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    readback.raw(),
                    &region,
                );
            }
            memory_barrier(
                device,
                cmd,
                (
                    vk::PipelineStageFlags2::COPY,
                    vk::AccessFlags2::TRANSFER_WRITE,
                ),
                (vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_READ),
            );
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

fn layout_barrier(
    image: vk::Image,
    aspect: vk::ImageAspectFlags,
    old: vk::ImageLayout,
    new: vk::ImageLayout,
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)
        .old_layout(old)
        .new_layout(new)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(subresource_range(aspect))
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
        assert_eq!(plain.descs.len(), 1);
        assert_eq!(plain.vertices, vec![6 * 9]);
        assert_eq!(plain.descs[0].half_width, 1.5);
        let o = RenderOptions {
            control_polygon: true,
            scale: 2.0,
            ..RenderOptions::default()
        };
        let l = DrawList::for_scene(&s, &o);
        // polygon, curve, handle rings (outer, hole), end points
        assert_eq!(l.descs.len(), 5);
        assert_eq!(l.descs[1].half_width, 3.0);
        assert_eq!(l.vertices, vec![6 * 3, 6 * 9, 6 * 2, 6 * 2, 6 * 2]);
        assert_eq!(l.descs[2].flags, FLAG_DISCS);
        assert_eq!(l.descs[4].first_point, 4 + 4 + 2 + 2);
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
