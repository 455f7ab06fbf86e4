//! The quad rasterizer: `glsl/stroke.vert` expands a quad per segment (samples from the
//! compute pass, or evaluated in the vertex shader) and `glsl/stroke.frag` covers its capsule,
//! analytically or per MSAA sample, through dynamic rendering; all curves go in one indexed
//! draw. Each curve covers a pixel once by depth: see [`super`], "Each curve once per pixel".

use super::stroke_eval::StrokeEval;
use super::{
    premultiplied, unpremultiply, DrawList, EvalStage, ImageView, RenderError, RenderOptions,
    Renderer, RowSink, COLOR_FORMAT,
};
use crate::draw::draw_list::{FillGroup, DEPTH_PASS};
use crate::geometry::projection::ortho_vk;
use crate::gpu::eval::{texel_views, KernelInputs};
use crate::gpu::shaders::{self, Variant};
use crate::gpu::vk::command::scopes::{
    COLOR_ATTACHMENT_WRITE, COPY_READ, DEPTH_ATTACHMENT, NONE, SHADER_WRITE, VERTEX_SAMPLED_READ,
};
use crate::gpu::vk::command::{Attachment, Recorder, Target, Transition};
use crate::gpu::vk::pipeline::{
    BindingKind, DescriptorSet, GraphicsDesc, Pipeline, PipelineLayoutDesc, Resource,
};
use crate::gpu::vk::{conv, Buffer, Image, VkError};
use crate::scene::{FillRule, Scene};
use crate::shader_types::{stroke_spec, EvalPush, StrokePush};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// Quads one indexed draw covers: the index buffer holds `6 * QUADS_PER_DRAW` indices
/// (0 1 2 0 2 3, 4 5 6 4 6 7, ...), reused by every draw with a vertex offset.
const QUADS_PER_DRAW: u32 = 1 << 16;

/// Premultiplied "over", `src + (1 - src.a) dst` on color and alpha alike: `stroke.frag`
/// writes premultiplied color times coverage, and the target is cleared to the premultiplied
/// background, as `raster.comp` composites.
const PREMULTIPLIED_OVER: vk::PipelineColorBlendAttachmentState =
    vk::PipelineColorBlendAttachmentState {
        blend_enable: vk::TRUE,
        src_color_blend_factor: vk::BlendFactor::ONE,
        dst_color_blend_factor: vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
        color_blend_op: vk::BlendOp::ADD,
        src_alpha_blend_factor: vk::BlendFactor::ONE,
        dst_alpha_blend_factor: vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
        alpha_blend_op: vk::BlendOp::ADD,
        color_write_mask: vk::ColorComponentFlags::RGBA,
    };

/// With writes on and later curves nearer ([`DrawList::set_depths`]), a strictly-nearer test
/// lets a curve's first fragment at a pixel blend and fails its other capsules there: the
/// depth half of the once-per-curve rule ([`super`], "Each curve once per pixel").
const ONCE_PER_CURVE_DEPTH_TEST: vk::CompareOp = vk::CompareOp::LESS;

/// What a quad-path pipeline draws: strokes (`stroke.vert`/`.frag`), or one of a fill's two
/// passes (`fill.vert`/`.frag`): stencil-then-cover.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum QuadKind {
    /// The capsules of strokes.
    Stroke,
    /// A fill's fans into the stencil, colour writes off: front faces increment, back faces
    /// decrement (wrapping), so a sample's count is its winding number mod 256.
    StencilNonZero,
    /// The same, but each fan inverts the count's low bit: its parity.
    StencilEvenOdd,
    /// The fans again where the count is not 0, in the fill's colour, zeroing the count: each
    /// sample of the shape blends once, and the stencil is clear for the next fill.
    Cover,
}

/// A stencil op state: `pass` where the test (`compare` against 0 under `mask`) passes.
fn stencil(compare: vk::CompareOp, pass: vk::StencilOp, mask: u32) -> vk::StencilOpState {
    vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: pass,
        depth_fail_op: vk::StencilOp::KEEP,
        compare_op: compare,
        compare_mask: 0xFF,
        write_mask: mask,
        reference: 0,
    }
}

impl<'c> Renderer<'c> {
    /// The quad pipeline for these states, made at first use. The cache's lock is held only
    /// to look up or insert, never while a pipeline is created or drawn with: callers get an
    /// `Arc` (two threads may both create one; the first inserted is kept).
    pub(super) fn pipeline(
        &self,
        msaa: u32,
        variant: Variant,
        stage: EvalStage,
        kind: QuadKind,
    ) -> Result<Arc<Pipeline<'c>>, VkError> {
        let key = (msaa, variant, stage, kind);
        if let Some(p) = self
            .pipelines
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
        {
            return Ok(Arc::clone(p));
        }
        let p = Arc::new(self.create_pipeline(msaa, variant, stage, kind)?);
        let mut map = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        Ok(Arc::clone(map.entry(key).or_insert(p)))
    }

    fn create_pipeline(
        &self,
        msaa: u32,
        variant: Variant,
        stage: EvalStage,
        kind: QuadKind,
    ) -> Result<Pipeline<'c>, VkError> {
        let _t = crate::gpu::timings::stage(self.timings(), "pipelines");
        let always = vk::CompareOp::ALWAYS;
        let (vertex, fragment, depth_test, stencil, blend) = match kind {
            QuadKind::Stroke => (
                "stroke.vert",
                "stroke.frag",
                Some(ONCE_PER_CURVE_DEPTH_TEST),
                None,
                PREMULTIPLIED_OVER,
            ),
            QuadKind::StencilNonZero | QuadKind::StencilEvenOdd => {
                let (front, back, mask) = if kind == QuadKind::StencilNonZero {
                    (
                        vk::StencilOp::INCREMENT_AND_WRAP,
                        vk::StencilOp::DECREMENT_AND_WRAP,
                        0xFF,
                    )
                } else {
                    (vk::StencilOp::INVERT, vk::StencilOp::INVERT, 0x01)
                };
                let off = vk::PipelineColorBlendAttachmentState {
                    color_write_mask: vk::ColorComponentFlags::empty(),
                    ..PREMULTIPLIED_OVER
                };
                let faces = (stencil(always, front, mask), stencil(always, back, mask));
                ("fill.vert", "fill.frag", None, Some(faces), off)
            }
            QuadKind::Cover => {
                let cover = stencil(vk::CompareOp::NOT_EQUAL, vk::StencilOp::ZERO, 0xFF);
                (
                    "fill.vert",
                    "fill.frag",
                    None,
                    Some((cover, cover)),
                    PREMULTIPLIED_OVER,
                )
            }
        };
        if stencil.is_some() && !self.stencil {
            return Err(VkError::MissingFeature(
                "a depth and stencil attachment format",
            ));
        }
        Pipeline::graphics(
            self.ctx,
            &GraphicsDesc {
                vertex: shaders::spirv(vertex, variant),
                fragment: shaders::spirv(fragment, variant),
                specialization: &[
                    (
                        stroke_spec::EVAL_IN_VERTEX,
                        u32::from(stage == EvalStage::Vertex),
                    ),
                    (stroke_spec::ANALYTIC, u32::from(msaa == 1)),
                ],
                color_format: COLOR_FORMAT,
                depth_format: Some(self.depth_format),
                stencil_format: self.stencil.then_some(self.depth_format),
                samples: conv::sample_count_flags(msaa).unwrap(),
                sample_shading: msaa > 1 && kind == QuadKind::Stroke,
                depth_test,
                stencil,
                blend,
            },
            &PipelineLayoutDesc {
                bindings: &[BindingKind::UniformTexelBuffer; 4],
                stages: vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                push_constant_size: std::mem::size_of::<StrokePush>() as u32,
            },
        )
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

    /// Uploads what a quad draw of `list` reads and makes its attachments except the final
    /// color image (`resolved`), which the caller brings: one of ours ([`Renderer::draw`])
    /// or yours ([`crate::DrawInputs::record`]).
    pub(super) fn upload_quads(
        &self,
        pipeline: Arc<Pipeline<'c>>,
        scene: &Scene,
        list: DrawList,
        extent: vk::Extent2D,
        options: &RenderOptions,
    ) -> Result<QuadInputs<'c>, RenderError> {
        let _t = crate::gpu::timings::stage(self.timings(), "upload");
        let ctx = self.ctx;
        let msaa = options.msaa;
        let samples = conv::sample_count_flags(msaa).unwrap();
        let clip_from_world = ortho_vk(&scene.canvas.view).to_cols_array_2d();
        let viewport = [extent.width as f32, extent.height as f32];
        let batch = &list.batch;
        let inputs = KernelInputs::new(ctx, &self.kernel, batch)?;
        let compute = options.eval_stage == EvalStage::Compute && !batch.descs.is_empty();
        // Samples eval.comp writes for the vertex stage: (pixel x, pixel y, depth as float
        // bits, curve index). The vertex-stage path binds a one-texel buffer: it reads none.
        let sample_bytes = if compute {
            batch.total_samples * 16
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
        let multisampled = if msaa > 1 {
            Some(Image::new(
                ctx,
                "msaa color",
                extent,
                COLOR_FORMAT,
                samples,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
                vk::ImageAspectFlags::COLOR,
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
            if self.stencil {
                vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
            } else {
                vk::ImageAspectFlags::DEPTH
            },
        )?;
        // A fill's two passes, where the list has fills.
        let fills = if list.fills.is_empty() {
            None
        } else {
            let stage = options.eval_stage;
            let make = |kind| self.pipeline(msaa, self.variant, stage, kind);
            Some(FillPipelines {
                nonzero: make(QuadKind::StencilNonZero)?,
                even_odd: make(QuadKind::StencilEvenOdd)?,
                cover: make(QuadKind::Cover)?,
            })
        };
        self.quad_indices()?;
        // Every sample's half width, by sample index (one texel at least).
        let mut radii = list.sample_radii();
        if radii.is_empty() {
            radii.push(0.0);
        }
        let radii = Buffer::with_data(
            ctx,
            "stroke radii",
            vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER,
            &radii,
        )?;
        Ok(QuadInputs {
            radii,
            push: StrokePush {
                clip_from_world,
                viewport,
                curve: 0,
                sample_total: batch.total_samples as u32,
            },
            clear: premultiplied(scene.canvas.background),
            list,
            inputs,
            compute,
            sample_bytes,
            sample_buffer,
            multisampled,
            depth,
            pipeline,
            fills,
            extent,
        })
    }

    /// The descriptor sets of a quad draw (eval.comp's, when samples come from the compute
    /// pass, and the draw's).
    pub(super) fn bind_quads<'i>(&'i self, q: &'i QuadInputs<'_>) -> Result<QuadSets<'i>, VkError> {
        let batch = &q.list.batch;
        let eval = if q.compute {
            Some(self.bind_stroke_eval(&q.inputs, batch, &q.sample_buffer)?)
        } else {
            None
        };
        let [points_view, curves_view, _] = texel_views(&q.inputs, batch)?;
        let sample_view =
            q.sample_buffer
                .texel_view(vk::Format::R32G32B32A32_UINT, 0, q.sample_bytes)?;
        let radii_view = q
            .radii
            .texel_view(vk::Format::R32_SFLOAT, 0, q.radii.size())?;
        let draw = q.pipeline.bind(vec![
            Resource::Texel(points_view),
            Resource::Texel(curves_view),
            Resource::Texel(sample_view),
            Resource::Texel(radii_view),
        ])?;
        Ok(QuadSets { eval, draw })
    }

    /// Records the quad draw into `resolved` (COLOR_ATTACHMENT_OPTIMAL before and after,
    /// written at COLOR_ATTACHMENT_OUTPUT; see [`crate::DrawInputs::record`]).
    pub(super) fn record_quads<'a>(
        &'a self,
        rec: &Recorder<'a>,
        q: &'a QuadInputs<'_>,
        sets: &'a QuadSets<'_>,
        resolved: Attachment<'a>,
    ) {
        let batch = &q.list.batch;
        let pipeline: &'a Pipeline<'_> = &q.pipeline;
        if let Some(eval) = &sets.eval {
            self.record_stroke_eval(
                rec,
                eval,
                &q.inputs,
                EvalPush {
                    clip_from_world: q.push.clip_from_world,
                    viewport: q.push.viewport,
                    ..EvalPush::default()
                },
            );
            rec.barrier(SHADER_WRITE, VERTEX_SAMPLED_READ);
        }
        rec.span("raster");
        let mut transitions = Vec::new();
        if let Some(ms) = &q.multisampled {
            transitions.push(Transition {
                image: ms,
                old: vk::ImageLayout::UNDEFINED,
                new: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                src: NONE,
                dst: COLOR_ATTACHMENT_WRITE,
            });
        }
        transitions.push(Transition {
            image: &q.depth,
            old: vk::ImageLayout::UNDEFINED,
            new: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            src: NONE,
            dst: DEPTH_ATTACHMENT,
        });
        rec.transitions(&transitions);
        rec.begin_rendering(&Target {
            color: q.multisampled.as_ref().map_or(resolved, Attachment::Image),
            resolve: q.multisampled.as_ref().map(|_| resolved),
            depth: &q.depth,
            stencil: self.stencil,
            clear: q.clear,
            extent: q.extent,
        });
        rec.bind_index_buffer(self.quad_indices.get().expect("made by upload_quads"));
        // Quads from..to, as indexed draws of at most QUADS_PER_DRAW.
        let draw_quads = |from: u32, to: u32| {
            let mut done = from;
            while done < to {
                let n = QUADS_PER_DRAW.min(to - done);
                rec.draw_indexed(6 * n, (4 * done) as i32);
                done += n;
            }
        };
        let descs = &batch.descs;
        // The strokes of descs from..to: in the compute path a quad per sample (none after
        // a curve's last, none of a fill's ring), else one draw per desc.
        let strokes = |from: usize, to: usize| {
            if from >= to {
                return;
            }
            rec.bind(pipeline, &sets.draw);
            if q.compute {
                rec.push_constants(pipeline, &q.push);
                let end = descs[to - 1].first_sample + descs[to - 1].sample_count;
                draw_quads(descs[from].first_sample, end);
            } else {
                for (i, &quads) in q.list.quads.iter().enumerate().take(to).skip(from) {
                    rec.push_constants(
                        pipeline,
                        &StrokePush {
                            curve: i as u32,
                            ..q.push
                        },
                    );
                    draw_quads(0, quads);
                }
            }
        };
        // A fill: its rings' fans into the stencil, then again through it in its colour.
        let fill = |f: &FillGroup| {
            let fp = q
                .fills
                .as_ref()
                .expect("fill pipelines for a list with fills");
            let stencil = match f.rule {
                FillRule::NonZero => &fp.nonzero,
                FillRule::EvenOdd => &fp.even_odd,
            };
            for p in [&**stencil, &*fp.cover] {
                rec.bind(p, &sets.draw);
                for r in f.descs.clone() {
                    let n = descs[r as usize].sample_count;
                    rec.push_constants(p, &StrokePush { curve: r, ..q.push });
                    rec.draw(3 * n.saturating_sub(2), 0);
                }
            }
        };
        // Depth passes of DEPTH_PASS curves (DrawList::set_depths restarts its steps there),
        // with depth cleared between them: a later pass's curves draw over the earlier ones.
        // Within a pass, strokes and fills in drawing order (fills ignore depth: a fill paints
        // over the strokes before it, and the strokes after it over it).
        let mut fills = q.list.fills.iter().peekable();
        let mut at = 0;
        for (p, first) in (0..descs.len()).step_by(DEPTH_PASS).enumerate() {
            let last = (first + DEPTH_PASS).min(descs.len());
            if p > 0 {
                rec.clear_depth(q.extent);
            }
            at = at.max(first);
            while let Some(f) = fills.next_if(|f| (f.descs.start as usize) < last) {
                strokes(at, f.descs.start as usize);
                fill(f);
                at = f.descs.end as usize;
            }
            strokes(at, last);
            at = at.max(last);
        }
        rec.end_rendering();
    }

    /// Draws `list` with quads into an image of ours, reads it back and hands it to `sink`.
    pub(super) fn draw(&self, q: &QuadInputs<'_>, sink: RowSink<'_>) -> Result<(), RenderError> {
        let ctx = self.ctx;
        let extent = q.extent;
        let sets = self.bind_quads(q)?;
        let resolved = Image::new(
            ctx,
            "resolved color",
            extent,
            COLOR_FORMAT,
            vk::SampleCountFlags::TYPE_1,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::COLOR,
        )?;
        let bytes = u64::from(extent.width) * u64::from(extent.height) * 4;
        let readback = Buffer::new(
            ctx,
            "image readback",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        // One submission: eval.comp (or the vertex stage), the draw and the copy, each a GPU span.
        let first = if q.compute { "eval" } else { "raster" };
        crate::gpu::timings::submit(ctx, self.timings(), ("raster", first), |rec| {
            rec.transitions(&[Transition {
                image: &resolved,
                old: vk::ImageLayout::UNDEFINED,
                new: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                src: NONE,
                dst: COLOR_ATTACHMENT_WRITE,
            }]);
            self.record_quads(rec, q, &sets, Attachment::Image(&resolved));
            rec.transitions(&[Transition {
                image: &resolved,
                old: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                new: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                src: COLOR_ATTACHMENT_WRITE,
                dst: COPY_READ,
            }]);
            rec.span("readback");
            rec.copy_image_to_buffer(&resolved, &readback, extent);
            rec.transfer_to_host();
        })?;
        let mut readback = readback;
        let bytes = bytes as usize;
        crate::gpu::timings::time(self.timings(), "readback", || {
            unpremultiply(&mut readback.mapped_mut()[..bytes]);
        });
        let view = ImageView::from_raw(extent.width, extent.height, &readback.mapped()[..bytes])
            .expect("whole image");
        sink(extent.height, view);
        Ok(())
    }
}

/// What a quad draw reads, uploaded ([`Renderer::upload_quads`]), and its own attachments.
pub(crate) struct QuadInputs<'c> {
    push: StrokePush,
    clear: [f32; 4],
    pub(super) list: DrawList,
    inputs: KernelInputs<'c>,
    compute: bool,
    sample_bytes: u64,
    sample_buffer: Buffer<'c>,
    /// Every sample's half width (`DrawList::sample_radii`).
    radii: Buffer<'c>,
    multisampled: Option<Image<'c>>,
    depth: Image<'c>,
    pipeline: Arc<Pipeline<'c>>,
    /// The fills' pipelines, where the list has fills.
    fills: Option<FillPipelines<'c>>,
    pub(super) extent: vk::Extent2D,
}

/// A fill's stencil passes (by rule) and its cover pass on the quad path.
struct FillPipelines<'c> {
    nonzero: Arc<Pipeline<'c>>,
    even_odd: Arc<Pipeline<'c>>,
    cover: Arc<Pipeline<'c>>,
}

/// The descriptor sets of a quad draw, borrowing its [`QuadInputs`].
pub(crate) struct QuadSets<'i> {
    eval: Option<StrokeEval<'i>>,
    draw: DescriptorSet<'i>,
}

impl<'i> QuadSets<'i> {
    pub(super) fn into_vec(self) -> Vec<DescriptorSet<'i>> {
        let mut sets = self.eval.map_or_else(Vec::new, StrokeEval::into_sets);
        sets.push(self.draw);
        sets
    }
}
