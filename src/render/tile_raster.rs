//! The tile rasterizer, the default: samples from `eval.comp` into host-visible memory, binned
//! into 8x8-pixel tiles on the CPU ([`crate::tiles`]), then `glsl/raster.comp` strokes every
//! pixel on the compute cores, compositing each curve once ([`super`], "Each curve once per
//! pixel").

use super::chunks::{self, BandLimits, Grid};
use super::{premultiplied, straight_image, DrawList, RenderError, Renderer};
use crate::eval::KernelInputs;
use crate::projection::ortho_vk;
use crate::scene::Scene;
use crate::shader_types::{EvalPush, RasterPush};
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

/// Most tile-list entries the tile rasterizer keeps (1 GiB of lists, on the host while they
/// are binned and again in the bands' buffers); beyond it (very wide strokes over many
/// samples) the renderer draws quads instead.
const MAX_TILE_ENTRIES: usize = 1 << 28;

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
                ],
                stages: vk::ShaderStageFlags::COMPUTE,
                push_constant_size: std::mem::size_of::<RasterPush>() as u32,
            },
        )?;
        let _ = self.raster.set(p);
        Ok(self.raster.get().expect("set above"))
    }

    /// The tile rasterizer (`glsl/raster.comp`): samples from eval.comp into host-visible
    /// memory (in chunks of whole curves, [`super::chunks`]), binned into tiles on the CPU
    /// (`crate::tiles`), then one compute pass that strokes every pixel, by bands of tile
    /// rows that each fit the device's bindings. None when one tile row's lists alone exceed
    /// a texel buffer or all lists [`MAX_TILE_ENTRIES`] (the quad path draws those).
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
        if list.batch.descs.is_empty() {
            return Ok(None);
        }
        let batch = &list.batch;
        let kernel = &self.kernel;
        let inputs = KernelInputs::new(ctx, kernel, batch)?;
        let total = batch.total_samples as usize;
        let samples = Buffer::new(
            ctx,
            "stroke samples",
            total as u64 * 16,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let eval = self.bind_stroke_eval(&inputs, batch, &samples)?;
        let viewport = [width as f32, height as f32];
        submit_and_wait(ctx, |rec| {
            self.record_stroke_eval(
                rec,
                &eval,
                &inputs,
                EvalPush {
                    clip_from_world: ortho_vk(&scene.canvas.view).to_cols_array_2d(),
                    viewport,
                    ..EvalPush::default()
                },
            );
            // The CPU bins the samples, and the next submission's raster.comp reads them.
            rec.barrier(SHADER_WRITE, HOST_AND_COMPUTE_READ);
        })?;
        drop(eval);
        drop(inputs);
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
        let Some(bins) = tiles::bin(positions, &spans, width, height, MAX_TILE_ENTRIES) else {
            return Ok(None);
        };
        drop(spans);
        let starts = bins.starts();
        let (tiles_x, tiles_y) = (bins.tiles_x, bins.tiles_y);
        let storage_align = limits.min_storage_buffer_offset_alignment.max(4);
        let band_limits = BandLimits {
            entries: self.band_entries,
            // Room for the alignment's slack below a band's first pixel.
            pixels: (self.band_bytes - storage_align) / 4,
            pixel_align: storage_align / 4,
        };
        let grid = Grid {
            tiles_x,
            tiles_y,
            width,
            height,
        };
        let Some(bands) = chunks::bands(starts, grid, band_limits) else {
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
        let styles_buf = Buffer::with_data(ctx, "raster styles", texel, &styles)?;
        let start_buf = Buffer::with_data(ctx, "raster tile starts", texel, starts)?;
        // Each band's lists go straight into a buffer of its own (one texel at least), which
        // the shader reads from the band's first entry (`entry_base`).
        let band_entries = bands
            .iter()
            .map(|b| {
                let n = (b.entries.end - b.entries.start) as usize;
                let mut buf = Buffer::new(
                    ctx,
                    "raster entries",
                    n.max(1) as u64 * 4,
                    texel,
                    MemoryLocation::CpuToGpu,
                )?;
                bins.write_rows(
                    b.rows.clone(),
                    &mut bytemuck::cast_slice_mut(buf.mapped_mut())[..n],
                );
                Ok((buf, n.max(1) as u64))
            })
            .collect::<Result<Vec<_>, VkError>>()?;
        let start_count = starts.len() as u64;
        drop(bins);
        let image = Buffer::new(
            ctx,
            "raster image",
            bytes,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let pipeline = self.raster_pipeline()?;
        let sets = bands
            .iter()
            .zip(&band_entries)
            .map(|(band, (entries, n))| {
                pipeline.bind(vec![
                    Resource::Texel(samples.texel_view(
                        vk::Format::R32G32B32A32_UINT,
                        0,
                        total as u64 * 16,
                    )?),
                    Resource::Texel(styles_buf.texel_view(
                        vk::Format::R32G32_UINT,
                        0,
                        styles.len() as u64 * 8,
                    )?),
                    Resource::Texel(start_buf.texel_view(
                        vk::Format::R32_UINT,
                        0,
                        start_count * 4,
                    )?),
                    Resource::Texel(entries.texel_view(vk::Format::R32_UINT, 0, n * 4)?),
                    Resource::Storage {
                        buffer: &image,
                        offset: band.pixel_base * 4,
                        range: (band.pixel_end - band.pixel_base) * 4,
                    },
                ])
            })
            .collect::<Result<Vec<_>, VkError>>()?;
        submit_and_wait(ctx, |rec| {
            for (band, set) in bands.iter().zip(&sets) {
                rec.bind(pipeline, set);
                rec.push_constants(
                    pipeline,
                    &RasterPush {
                        background: premultiplied(scene.canvas.background),
                        width,
                        height,
                        tiles_x,
                        row_base: band.rows.start,
                        entry_base: band.entries.start,
                        pixel_base: band.pixel_base as u32,
                        pad: [0; 2],
                    },
                );
                rec.dispatch(tiles_x, band.rows.end - band.rows.start);
            }
            rec.barrier(SHADER_WRITE, HOST_READ);
        })?;
        Ok(Some(straight_image(&image, width, height)))
    }
}
