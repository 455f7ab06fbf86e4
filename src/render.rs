//! The stroke renderer: every curve of a [`Scene`] evaluated (in a compute pass by default,
//! or in the vertex stage) and stroked as the union of capsules between its samples, read
//! back as an [`RgbaImage`]. Two rasterizers:
//!
//! * tiles (the default: analytic coverage, samples from the compute pass): the CPU bins
//!   segments into 8x8-pixel tiles ([`crate::tiles`]) and `glsl/raster.comp` strokes every
//!   pixel on the compute cores, compositing each curve once with the largest coverage of
//!   its capsules;
//! * quads (MSAA, the vertex-stage path, and tile lists too large): `glsl/stroke.vert` expands
//!   a quad per segment and `glsl/stroke.frag` covers it, with dynamic rendering; a depth
//!   value per curve makes each curve cover a pixel once.

use crate::curve::Curve;
use crate::eval::{texel_views, EvalKernel, KernelInputs, Packed, MAX_SAMPLES, SHADER_WRITE};
use crate::projection::ortho_vk;
use crate::scene::{Color, Scene, MAX_CANVAS};
use crate::shader_types::{
    eval_spec, stroke_spec, CurveDesc, EvalPush, RasterPush, StrokePush, FLAG_DISCS, KIND_POLYLINE,
};
use crate::shaders::{self, Variant};
use crate::tiles::{self, CurveSpan};
use crate::vk::command::{submit_and_wait, Target, Transition, NONE};
use crate::vk::pipeline::{BindingKind, GraphicsDesc, Interface, Pipeline, Resource};
use crate::vk::{conv, Buffer, Context, Image, VkError};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;
use image::RgbaImage;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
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
    #[error(
        "the scene needs {samples} samples (with overlays), more than this device's {limit} \
         for one image: use fewer samples or a larger tolerance"
    )]
    TooManySamples { samples: u64, limit: u64 },
    #[error("the scene draws {0} curves (with overlays); the limit is {MAX_DRAWN_CURVES}")]
    TooManyCurves(usize),
    #[error("drawn curve {curve}: sample count must be 1 to {MAX_SAMPLES}, got {got}")]
    SampleCount { curve: usize, got: u32 },
    #[error(transparent)]
    Vulkan(#[from] VkError),
}

/// Most curves (overlays included) one image may draw: curve i gets the depth
/// `1 - (i + 1) 2^-16`, with 256 steps of 2^-24 below it for its coverage levels
/// (`glsl/stroke.frag`): exact in D32; in D24 (devices without D32 depth attachments) a
/// curve's top levels may round onto its successor's depth near 0.5.
pub const MAX_DRAWN_CURVES: usize = (1 << 16) - 2;

/// Where curve samples are evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum EvalStage {
    /// In a compute pass (`eval.comp`) on every core; the vertex shader only expands them.
    #[default]
    Compute,
    /// In the vertex shader, as the book does: one draw per curve. Slower on lavapipe, whose
    /// vertex stage runs on one thread; kept to show the curve library in a vertex shader.
    Vertex,
}

/// How to render.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// 1: analytic coverage at one sample per pixel (the default: fast, 256 levels of
    /// anti-aliasing), by the tile rasterizer with [`EvalStage::Compute`]; with
    /// [`EvalStage::Vertex`] by quads, where scenes with translucent strokes are drawn with
    /// 4x MSAA instead (see [`Renderer::render`]). 2 or more: MSAA with exact coverage at
    /// every sample (lavapipe offers 4).
    pub msaa: u32,
    /// Multiplies the canvas size and every stroke width.
    pub scale: f32,
    /// Draw every curve's control polygon (as a curve's `show_control = true` does).
    pub control_polygon: bool,
    /// Shader variant ([`Variant::BookFractBug`] draws splines with the book's bug).
    pub variant: Variant,
    /// Where samples are evaluated.
    pub eval_stage: EvalStage,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            msaa: 1,
            scale: 1.0,
            control_polygon: false,
            variant: Variant::Fixed,
            eval_stage: EvalStage::Compute,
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

/// Quads one indexed draw covers: the index buffer holds `6 * QUADS_PER_DRAW` indices
/// (0 1 2 0 2 3, 4 5 6 4 6 7, ...), reused by every draw with a vertex offset.
const QUADS_PER_DRAW: u32 = 1 << 16;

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

    fn curve(&mut self, curve: &Curve, samples: u32, color: Color, half_width: f32) {
        let desc = self.packed.push_curve(curve, samples);
        desc.color = color;
        desc.half_width = half_width;
        self.count_quads();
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
        self.count_quads();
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
            let samples = c.sample_count(&scene.canvas, s);
            list.curve(&c.curve, samples, c.color, c.width * s / 2.0);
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
        // Later curves nearer: with the depth test LESS, each curve covers a pixel once.
        for (i, d) in list.packed.descs.iter_mut().enumerate() {
            d.depth = 1.0 - (i + 1) as f32 * (1.0 / 65536.0);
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

/// Renders scenes; keeps its pipelines for reuse.
pub struct Renderer<'c> {
    ctx: &'c Context,
    depth_format: vk::Format,
    /// Made at first use of the quad path (1.5 MiB).
    quad_indices: std::sync::OnceLock<Buffer<'c>>,
    pipelines: Mutex<HashMap<(u32, Variant, EvalStage), Arc<Pipeline<'c>>>>,
    kernels: [EvalKernel<'c>; 2],
    raster: std::sync::OnceLock<Pipeline<'c>>,
}

/// Most tile-list entries the tile rasterizer accepts (256 MiB of lists); beyond it (very wide
/// strokes over many samples) the renderer draws quads instead.
const MAX_TILE_ENTRIES: usize = 1 << 26;

fn variant_index(v: Variant) -> usize {
    match v {
        Variant::Fixed => 0,
        Variant::BookFractBug => 1,
    }
}

impl<'c> Renderer<'c> {
    pub fn new(ctx: &'c Context) -> Result<Self, VkError> {
        if !ctx.sample_rate_shading() {
            return Err(VkError::MissingFeature("sampleRateShading"));
        }
        // Every Vulkan device supports one of these as a depth attachment. Depth-only
        // formats, so DEPTH_STENCIL_ATTACHMENT_OPTIMAL serves without
        // separateDepthStencilLayouts.
        let depth_format = [vk::Format::D32_SFLOAT, vk::Format::X8_D24_UNORM_PACK32]
            .into_iter()
            .find(|&f| {
                ctx.optimal_tiling_supports(f, vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT)
            })
            .ok_or(VkError::MissingFeature("a depth attachment format"))?;
        Ok(Renderer {
            ctx,
            depth_format,
            quad_indices: std::sync::OnceLock::new(),
            pipelines: Mutex::new(HashMap::new()),
            kernels: [
                EvalKernel::new(ctx, Variant::Fixed),
                EvalKernel::new(ctx, Variant::BookFractBug),
            ],
            raster: std::sync::OnceLock::new(),
        })
    }

    /// Sample counts usable for both color and depth; 1 is analytic coverage.
    pub fn supported_msaa(&self) -> Vec<u32> {
        let l = self.ctx.limits();
        conv::sample_counts(l.framebuffer_color_sample_counts & l.framebuffer_depth_sample_counts)
    }

    fn pipeline(
        &self,
        msaa: u32,
        variant: Variant,
        stage: EvalStage,
    ) -> Result<Arc<Pipeline<'c>>, VkError> {
        let key = (msaa, variant, stage);
        if let Some(p) = self
            .pipelines
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
        {
            return Ok(Arc::clone(p));
        }
        let p = Arc::new(self.create_pipeline(msaa, variant, stage)?);
        let mut map = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        Ok(Arc::clone(map.entry(key).or_insert(p)))
    }

    fn create_pipeline(
        &self,
        msaa: u32,
        variant: Variant,
        stage: EvalStage,
    ) -> Result<Pipeline<'c>, VkError> {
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
                specialization: &[
                    (
                        stroke_spec::EVAL_IN_VERTEX,
                        u32::from(stage == EvalStage::Vertex),
                    ),
                    (stroke_spec::ANALYTIC, u32::from(msaa == 1)),
                ],
                color_format: COLOR_FORMAT,
                depth_format: Some(self.depth_format),
                samples: conv::sample_count_flags(msaa).unwrap(),
                sample_shading: msaa > 1,
                depth_test: Some(vk::CompareOp::LESS),
                blend,
            },
            &Interface {
                bindings: &[BindingKind::UniformTexelBuffer; 3],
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
        if list.packed.descs.len() > MAX_DRAWN_CURVES {
            return Err(RenderError::TooManyCurves(list.packed.descs.len()));
        }
        // Scenes from files are checked when parsed; ones built in code may not be.
        if let Some((curve, d)) = list
            .packed
            .descs
            .iter()
            .enumerate()
            .find(|(_, d)| d.sample_count == 0 || d.sample_count > MAX_SAMPLES)
        {
            return Err(RenderError::SampleCount {
                curve,
                got: d.sample_count,
            });
        }
        let limit = u64::from(self.ctx.limits().max_storage_buffer_range / 16)
            .min(u64::from(self.ctx.limits().max_texel_buffer_elements));
        if list.packed.total_samples > limit {
            return Err(RenderError::TooManySamples {
                samples: list.packed.total_samples,
                limit,
            });
        }
        // Analytic coverage with samples from the compute pass: the tile rasterizer, exact
        // for translucent strokes too (unless its lists would be too large).
        if options.msaa == 1 && options.eval_stage == EvalStage::Compute {
            if let Some(image) = self.draw_tiles(scene, &list, width, height, options)? {
                return Ok(image);
            }
        }
        // Quads through the fixed-function rasterizer. With analytic coverage there, an
        // opaque curve raises a pixel's coverage with a later capsule (glsl/stroke.frag); a
        // translucent curve cannot blend twice, and would keep the first capsule's partial
        // coverage, which leaves light spots where segments are much shorter than the stroke
        // is wide. So such scenes use 4x MSAA, whose exact per-sample coverage needs no
        // second blend.
        let translucent = scene.curves.iter().any(|c| c.color[3] < 1.0);
        let msaa = if options.msaa == 1 && translucent && supported.contains(&4) {
            4
        } else {
            options.msaa
        };
        let options = &RenderOptions {
            msaa,
            ..options.clone()
        };
        let pipeline = self.pipeline(options.msaa, options.variant, options.eval_stage)?;
        self.draw(&pipeline, scene, &list, width, height, options)
    }

    fn quad_indices(&self) -> Result<&Buffer<'c>, VkError> {
        if let Some(b) = self.quad_indices.get() {
            return Ok(b);
        }
        let indices: Vec<u32> = (0..QUADS_PER_DRAW)
            .flat_map(|q| [0, 1, 2, 0, 2, 3].map(|c| 4 * q + c))
            .collect();
        let b = Buffer::with_data(
            self.ctx,
            "quad indices",
            vk::BufferUsageFlags::INDEX_BUFFER,
            &indices,
        )?;
        let _ = self.quad_indices.set(b);
        Ok(self.quad_indices.get().expect("set above"))
    }

    fn raster_pipeline(&self) -> Result<&Pipeline<'c>, VkError> {
        if let Some(p) = self.raster.get() {
            return Ok(p);
        }
        let p = Pipeline::compute(
            self.ctx,
            shaders::spirv("raster.comp", Variant::Fixed),
            &[],
            &Interface {
                bindings: &[
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::StorageBuffer,
                ],
                stages: vk::ShaderStageFlags::COMPUTE,
                push_constant_size: std::mem::size_of::<RasterPush>() as u32,
            },
        )?;
        let _ = self.raster.set(p);
        Ok(self.raster.get().expect("set above"))
    }

    /// The tile rasterizer (`glsl/raster.comp`): samples from eval.comp into host-visible
    /// memory, binned into tiles on the CPU (`crate::tiles`), then one compute pass that
    /// strokes every pixel. None when the image or the tile lists are larger than one buffer
    /// binding or texel buffer allows here (the quad path draws those).
    fn draw_tiles(
        &self,
        scene: &Scene,
        list: &DrawList,
        width: u32,
        height: u32,
        options: &RenderOptions,
    ) -> Result<Option<RgbaImage>, RenderError> {
        let ctx = self.ctx;
        let limits = ctx.limits();
        let bytes = u64::from(width) * u64::from(height) * 4;
        // A scene without curves leaves the quad path to draw its background.
        if list.packed.descs.is_empty() || bytes > u64::from(limits.max_storage_buffer_range) {
            return Ok(None);
        }
        let packed = &list.packed;
        let kernel = &self.kernels[variant_index(options.variant)];
        let inputs = KernelInputs::new(ctx, kernel, packed)?;
        let views = texel_views(&inputs, packed)?;
        let total = packed.total_samples as usize;
        let samples = Buffer::new(
            ctx,
            "stroke samples",
            total as u64 * 16,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let eval_set = kernel.bind(
            &views,
            &inputs,
            eval_spec::OUTPUT_STROKE,
            Resource::WholeStorage(&samples),
        )?;
        let viewport = [width as f32, height as f32];
        submit_and_wait(ctx, |rec| {
            kernel.record(
                rec,
                &eval_set,
                &inputs,
                eval_spec::OUTPUT_STROKE,
                EvalPush {
                    clip_from_world: ortho_vk(&scene.canvas.view).to_cols_array_2d(),
                    viewport,
                    ..EvalPush::default()
                },
            );
            // The CPU bins the samples, and the next submission's raster.comp reads them.
            rec.barrier(
                SHADER_WRITE,
                (
                    vk::PipelineStageFlags2::HOST | vk::PipelineStageFlags2::COMPUTE_SHADER,
                    vk::AccessFlags2::HOST_READ | vk::AccessFlags2::SHADER_SAMPLED_READ,
                ),
            );
        })?;
        let spans: Vec<CurveSpan> = packed
            .descs
            .iter()
            .map(|d| CurveSpan {
                first_sample: d.first_sample,
                sample_count: d.sample_count,
                half_width: d.half_width,
                flags: d.flags,
            })
            .collect();
        let positions = &samples.mapped_as::<Vec4>()[..total];
        let max_entries = MAX_TILE_ENTRIES.min(limits.max_texel_buffer_elements as usize);
        let Some(bins) = tiles::bin(positions, &spans, width, height, max_entries) else {
            return Ok(None);
        };
        // Scene colors are 8 bits a channel, so RGBA8 loses nothing.
        let styles: Vec<[u32; 2]> = packed
            .descs
            .iter()
            .map(|d| {
                let c = d.color.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u32);
                [
                    c[0] | c[1] << 8 | c[2] << 16 | c[3] << 24,
                    d.half_width.to_bits(),
                ]
            })
            .collect();
        let texel = vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER;
        let starts = bins.starts();
        let (tiles_x, tiles_y) = (bins.tiles_x, bins.tiles_y);
        let styles_buf = Buffer::with_data(ctx, "raster styles", texel, &styles)?;
        let start_buf = Buffer::with_data(ctx, "raster tile starts", texel, &starts)?;
        // The lists go straight into the buffer the shader reads (one texel at least).
        let entry_count = bins.len().max(1);
        let mut entries_buf = Buffer::new(
            ctx,
            "raster entries",
            entry_count as u64 * 4,
            texel,
            MemoryLocation::CpuToGpu,
        )?;
        bins.write_entries(&mut bytemuck::cast_slice_mut(entries_buf.mapped_mut())[..bins.len()]);
        drop(bins);
        let image = Buffer::new(
            ctx,
            "raster image",
            bytes,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let views = [
            samples.texel_view(vk::Format::R32G32B32A32_UINT, 0, total as u64 * 16)?,
            styles_buf.texel_view(vk::Format::R32G32_UINT, 0, styles.len() as u64 * 8)?,
            start_buf.texel_view(vk::Format::R32_UINT, 0, starts.len() as u64 * 4)?,
            entries_buf.texel_view(vk::Format::R32_UINT, 0, entry_count as u64 * 4)?,
        ];
        let pipeline = self.raster_pipeline()?;
        let set = pipeline.bind(&[
            Resource::Texel(&views[0]),
            Resource::Texel(&views[1]),
            Resource::Texel(&views[2]),
            Resource::Texel(&views[3]),
            Resource::WholeStorage(&image),
        ])?;
        submit_and_wait(ctx, |rec| {
            rec.bind(pipeline, &set);
            rec.push_constants(
                pipeline,
                &RasterPush {
                    background: premultiplied(scene.canvas.background),
                    width,
                    height,
                    tiles_x,
                    pad: 0,
                },
            );
            rec.dispatch(tiles_x, tiles_y);
            rec.barrier(
                SHADER_WRITE,
                (vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_READ),
            );
        })?;
        Ok(Some(straight_image(&image, width, height)))
    }

    fn draw(
        &self,
        pipeline: &Pipeline<'_>,
        scene: &Scene,
        list: &DrawList,
        width: u32,
        height: u32,
        options: &RenderOptions,
    ) -> Result<RgbaImage, RenderError> {
        let ctx = self.ctx;
        let msaa = options.msaa;
        let extent = vk::Extent2D { width, height };
        let samples = conv::sample_count_flags(msaa).unwrap();
        let clip_from_world = ortho_vk(&scene.canvas.view).to_cols_array_2d();
        let viewport = [width as f32, height as f32];

        // Inputs of both stages, and (compute path) the samples eval.comp writes for the
        // vertex stage: (pixel x, pixel y, depth, curve index).
        let packed = &list.packed;
        let kernel = &self.kernels[variant_index(options.variant)];
        let inputs = KernelInputs::new(ctx, kernel, packed)?;
        let views = texel_views(&inputs, packed)?;
        let compute = options.eval_stage == EvalStage::Compute && !packed.descs.is_empty();
        // The vertex-stage path binds a one-texel buffer here: it reads no samples.
        let sample_bytes = if compute {
            packed.total_samples * 16
        } else {
            16
        };
        let sample_buffer = Buffer::new(
            ctx,
            "stroke samples",
            sample_bytes,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER,
            MemoryLocation::GpuOnly,
        )?;
        let sample_view =
            sample_buffer.texel_view(vk::Format::R32G32B32A32_UINT, 0, sample_bytes)?;
        let eval_set = if compute {
            Some(kernel.bind(
                &views,
                &inputs,
                eval_spec::OUTPUT_STROKE,
                Resource::WholeStorage(&sample_buffer),
            )?)
        } else {
            None
        };
        let set = pipeline.bind(&[
            Resource::Texel(&views[0]),
            Resource::Texel(&views[1]),
            Resource::Texel(&sample_view),
        ])?;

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
        let depth = Image::new(
            ctx,
            "depth",
            extent,
            self.depth_format,
            samples,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
        )?;
        let quad_indices = self.quad_indices()?;
        let bytes = u64::from(width) * u64::from(height) * 4;
        let readback = Buffer::new(
            ctx,
            "image readback",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let bg = scene.canvas.background;
        let clear = premultiplied(bg);
        let push_base = StrokePush {
            clip_from_world,
            viewport,
            curve: 0,
            sample_total: packed.total_samples as u32,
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
            image: &depth,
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
            depth: &depth,
            clear,
            extent,
        };
        submit_and_wait(ctx, |rec| {
            if let Some(eval_set) = &eval_set {
                kernel.record(
                    rec,
                    eval_set,
                    &inputs,
                    eval_spec::OUTPUT_STROKE,
                    EvalPush {
                        clip_from_world,
                        viewport,
                        ..EvalPush::default()
                    },
                );
                rec.barrier(
                    SHADER_WRITE,
                    (
                        vk::PipelineStageFlags2::VERTEX_SHADER,
                        vk::AccessFlags2::SHADER_SAMPLED_READ,
                    ),
                );
            }
            rec.transitions(&transitions);
            rec.begin_rendering(&target);
            rec.bind(pipeline, &set);
            rec.bind_index_buffer(quad_indices);
            let draw_quads = |quads: u32| {
                let mut done = 0;
                while done < quads {
                    let n = QUADS_PER_DRAW.min(quads - done);
                    rec.draw_indexed(6 * n, (4 * done) as i32);
                    done += n;
                }
            };
            if compute {
                // Every curve at once: a quad per sample (none after a curve's last).
                rec.push_constants(pipeline, &push_base);
                draw_quads(packed.total_samples as u32);
            } else {
                for (i, &quads) in list.quads.iter().enumerate() {
                    rec.push_constants(
                        pipeline,
                        &StrokePush {
                            curve: i as u32,
                            ..push_base
                        },
                    );
                    draw_quads(quads);
                }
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
        Ok(straight_image(&readback, width, height))
    }
}

fn premultiplied(c: Color) -> [f32; 4] {
    [c[0] * c[3], c[1] * c[3], c[2] * c[3], c[3]]
}

/// The image in a host-visible buffer of premultiplied RGBA8, with straight alpha for PNG.
fn straight_image(buffer: &Buffer<'_>, width: u32, height: u32) -> RgbaImage {
    let bytes = width as usize * height as usize * 4;
    let mut rgba = buffer.mapped()[..bytes].to_vec();
    unpremultiply(&mut rgba);
    RgbaImage::from_raw(width, height, rgba).expect("buffer holds the whole image")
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
