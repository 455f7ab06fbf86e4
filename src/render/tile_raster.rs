//! The tile rasterizer, the default: samples from `eval.comp` into host-visible memory, binned
//! into 8x8-pixel tiles on the CPU ([`crate::tiles`]), then `glsl/raster.comp` strokes every
//! pixel on the compute cores, compositing each curve once ([`super`], "Each curve once per
//! pixel").

use super::{premultiplied, straight_image, DrawList, RenderError, Renderer};
use crate::eval::{texel_views, KernelInputs};
use crate::projection::ortho_vk;
use crate::scene::Scene;
use crate::shader_types::{eval_spec, EvalPush, RasterPush};
use crate::shaders::{self, Variant};
use crate::tiles::{self, CurveSpan};
use crate::vk::command::scopes::{HOST_AND_COMPUTE_READ, HOST_READ, SHADER_WRITE};
use crate::vk::command::submit_and_wait;
use crate::vk::pipeline::{BindingKind, Pipeline, PipelineLayoutDesc, Resource};
use crate::vk::{Buffer, VkError};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;
use image::RgbaImage;

/// Most tile-list entries the tile rasterizer accepts (256 MiB of lists); beyond it (very wide
/// strokes over many samples) the renderer draws quads instead.
const MAX_TILE_ENTRIES: usize = 1 << 26;

impl<'c> Renderer<'c> {
    fn raster_pipeline(&self) -> Result<&Pipeline<'c>, VkError> {
        if let Some(p) = self.raster.get() {
            return Ok(p);
        }
        let p = Pipeline::compute(
            self.ctx,
            shaders::spirv("raster.comp", Variant::Fixed),
            &[],
            &PipelineLayoutDesc {
                bindings: &[
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::StorageBuffer,
                    BindingKind::UniformTexelBuffer,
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
    pub(super) fn draw_tiles(
        &self,
        scene: &Scene,
        list: &DrawList,
        width: u32,
        height: u32,
    ) -> Result<Option<RgbaImage>, RenderError> {
        let ctx = self.ctx;
        let limits = ctx.limits();
        let bytes = u64::from(width) * u64::from(height) * 4;
        // A scene without curves leaves the quad path to draw its background.
        if list.batch.descs.is_empty() || bytes > u64::from(limits.max_storage_buffer_range) {
            return Ok(None);
        }
        let batch = &list.batch;
        let kernel = &self.kernel;
        let inputs = KernelInputs::new(ctx, kernel, batch)?;
        let views = texel_views(&inputs, batch)?;
        let total = batch.total_samples as usize;
        let samples = Buffer::new(
            ctx,
            "stroke samples",
            total as u64 * 16,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let eval_set = kernel.bind(
            views,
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
            rec.barrier(SHADER_WRITE, HOST_AND_COMPUTE_READ);
        })?;
        let spans: Vec<CurveSpan> = batch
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
        let styles: Vec<[u32; 2]> = batch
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
        // Every sample's half width (the tapered capsules' radii).
        let radii = list.sample_radii();
        let radii_buf = Buffer::with_data(ctx, "raster radii", texel, &radii)?;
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
            radii_buf.texel_view(vk::Format::R32_SFLOAT, 0, radii.len() as u64 * 4)?,
        ];
        let pipeline = self.raster_pipeline()?;
        let [samples_view, styles_view, starts_view, entries_view, radii_view] = views;
        let set = pipeline.bind(vec![
            Resource::Texel(samples_view),
            Resource::Texel(styles_view),
            Resource::Texel(starts_view),
            Resource::Texel(entries_view),
            Resource::WholeStorage(&image),
            Resource::Texel(radii_view),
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
            rec.barrier(SHADER_WRITE, HOST_READ);
        })?;
        Ok(Some(straight_image(&image, width, height)))
    }
}
