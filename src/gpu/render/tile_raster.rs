//! The tile rasterizer, the default: samples from `eval.comp` into host-visible memory, binned
//! into 8x8-pixel tiles on the CPU ([`crate::draw::tiles`]), then `glsl/raster.comp` strokes every
//! pixel on the compute cores, compositing each curve once ([`super`], "Each curve once per
//! pixel").

use super::{premultiplied, unpremultiply, DrawList, ImageView, RenderError, Renderer, RowSink};
use crate::draw::chunks::{self, BandLimits, Grid};
use crate::draw::tiles::{self, CurveSpan, FillSpan};
use crate::geometry::projection::ortho_vk;
use crate::gpu::eval::KernelInputs;
use crate::gpu::shaders::{self, Variant};
use crate::gpu::vk::command::scopes::{HOST_AND_COMPUTE_READ, HOST_READ, SHADER_WRITE};
use crate::gpu::vk::pipeline::{BindingKind, Pipeline, PipelineLayoutDesc, Resource};
use crate::gpu::vk::{Buffer, VkError};
use crate::scene::FillRule;
use crate::scene::Scene;
use crate::shader_types::{raster_spec, EvalPush, RasterPush};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;

/// Most tile-list entries the tile rasterizer accepts (1 GiB of lists, counted before any is
/// written; the row listings they are filled from are freed as each band is written); beyond
/// it (very wide strokes over many samples) the renderer draws quads instead.
const MAX_TILE_ENTRIES: usize = 1 << 28;

/// Most pixels of one band of the image (2 MiB of RGBA8; 4 MiB cost the 5,000-cubic benchmark
/// 5.5 MiB more peak memory for no measurable time): the image is rasterized and handed
/// on band by band, so a large one is never held whole on the GPU side.
const STREAM_PIXELS: u64 = 1 << 19;

impl<'c> Renderer<'c> {
    /// raster.comp for scenes with width profiles (`tapered`) or without, with fills or
    /// without.
    fn raster_pipeline(&self, tapered: bool, fills: bool) -> Result<&Pipeline<'c>, VkError> {
        let cell = &self.raster[usize::from(tapered) | usize::from(fills) << 1];
        if let Some(p) = cell.get() {
            return Ok(p);
        }
        let _t = crate::gpu::timings::stage(self.timings(), "pipelines");
        let p = Pipeline::compute(
            self.ctx,
            shaders::spirv("raster.comp", Variant::Fixed),
            &[
                (raster_spec::TAPERED, u32::from(tapered)),
                (raster_spec::FILLS, u32::from(fills)),
            ],
            &PipelineLayoutDesc {
                bindings: &[
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::StorageBuffer,
                    BindingKind::UniformTexelBuffer,
                    BindingKind::UniformTexelBuffer,
                ],
                stages: vk::ShaderStageFlags::COMPUTE,
                push_constant_size: std::mem::size_of::<RasterPush>() as u32,
            },
        )?;
        let _ = cell.set(p);
        Ok(cell.get().expect("set above"))
    }

    /// The tile rasterizer (`glsl/raster.comp`): samples from eval.comp into host-visible
    /// memory (in chunks of whole curves, [`super::chunks`]), binned into tiles on the CPU
    /// (`crate::draw::tiles`), then a compute pass that strokes every pixel, band of tile rows by
    /// band (each within the device's bindings and [`STREAM_PIXELS`]), each band handed to
    /// `sink` as it is done. False, before `sink` sees anything, when one tile row's lists
    /// alone exceed a texel buffer or all lists [`MAX_TILE_ENTRIES`] (the quad path draws
    /// those).
    pub(super) fn draw_tiles(
        &self,
        scene: &Scene,
        list: &DrawList,
        width: u32,
        height: u32,
        sink: RowSink<'_>,
    ) -> Result<bool, RenderError> {
        let ctx = self.ctx;
        // A scene without curves leaves the quad path to draw its background.
        if list.batch.descs.is_empty() {
            return Ok(false);
        }
        let _t = crate::gpu::timings::stage(self.timings(), "upload");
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
        crate::gpu::timings::submit(ctx, self.timings(), ("eval", "eval"), |rec| {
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
        let mut spans: Vec<CurveSpan> = batch
            .descs
            .iter()
            .map(|d| CurveSpan {
                first_sample: d.first_sample,
                sample_count: d.sample_count,
                half_width: d.half_width,
                flags: d.flags,
                fill: 0,
            })
            .collect();
        let fills: Vec<FillSpan> = list
            .fills
            .iter()
            .enumerate()
            .map(|(f, g)| {
                for s in &mut spans[g.descs.start as usize..g.descs.end as usize] {
                    s.fill = f as u32 + 1;
                }
                FillSpan {
                    rings: g.descs.clone(),
                    even_odd: g.rule == FillRule::EvenOdd,
                    opaque: g.color[3] >= 1.0 && self.opaque_culling,
                }
            })
            .collect();
        let positions = &samples.mapped_as::<Vec4>()[..total];
        let binning = || tiles::bin(positions, &spans, &fills, width, height, MAX_TILE_ENTRIES);
        let Some(mut bins) = crate::gpu::timings::time(self.timings(), "binning", binning) else {
            return Ok(false);
        };
        drop(spans);
        let starts = bins.starts().to_vec();
        let (tiles_x, tiles_y) = (bins.tiles_x, bins.tiles_y);
        let band_limits = BandLimits {
            entries: self.band_entries,
            // Bands are also what is streamed to the caller: a few MiB of image at a time.
            pixels: (self.band_bytes / 4).min(STREAM_PIXELS),
        };
        let grid = Grid {
            tiles_x,
            tiles_y,
            width,
            height,
        };
        let Some(bands) = chunks::bands(&starts, grid, band_limits) else {
            return Ok(false);
        };
        // Scene colors are 8 bits a channel, so RGBA8 loses nothing.
        let rgba8 = |c: [f32; 4]| {
            let c = c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u32);
            c[0] | c[1] << 8 | c[2] << 16 | c[3] << 24
        };
        let run_last = list.run_last();
        let styles: Vec<[u32; 4]> = batch
            .descs
            .iter()
            .zip(&run_last)
            .map(|(d, &last)| [rgba8(d.color), d.half_width.to_bits(), last, 0])
            .collect();
        let fill_styles: Vec<[u32; 2]> = list
            .fills
            .iter()
            .map(|f| [rgba8(f.color), u32::from(f.rule == FillRule::EvenOdd)])
            .collect();
        let fill_styles = if fill_styles.is_empty() {
            vec![[0, 0]]
        } else {
            fill_styles
        };
        let texel = vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER;
        let styles_buf = Buffer::with_data(ctx, "raster styles", texel, &styles)?;
        let fill_styles_buf = Buffer::with_data(ctx, "raster fill styles", texel, &fill_styles)?;
        let start_buf = Buffer::with_data(ctx, "raster tile starts", texel, &starts)?;
        let most_pixels = bands
            .iter()
            .map(|b| b.pixel_end - b.pixel_base)
            .max()
            .unwrap_or(1);
        let mut image = Buffer::new(
            ctx,
            "raster band image",
            most_pixels * 4,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        // Every sample's half width (the tapered capsules' radii), where some curve has a
        // width profile; else raster.comp reads each curve's from `styles` (one texel bound).
        let tapered = list.radii.iter().any(Option::is_some);
        let radii = if tapered {
            list.sample_radii()
        } else {
            vec![0.0]
        };
        let radii_buf = Buffer::with_data(ctx, "raster radii", texel, &radii)?;
        let pipeline = self.raster_pipeline(tapered, !list.fills.is_empty())?;
        let background = premultiplied(scene.canvas.background);
        // Band by band, top to bottom: its lists written (and their listings freed) straight
        // into a buffer of its own (one texel at least, read from the band's first entry,
        // `entry_base`), rasterized into the band image, handed to `sink`.
        for band in &bands {
            let n = (band.entries.end - band.entries.start) as usize;
            let mut entries = Buffer::new(
                ctx,
                "raster entries",
                n.max(1) as u64 * 4,
                texel,
                MemoryLocation::CpuToGpu,
            )?;
            crate::gpu::timings::time(self.timings(), "binning", || {
                bins.write_rows(
                    band.rows.clone(),
                    &mut bytemuck::cast_slice_mut(entries.mapped_mut())[..n],
                )
            });
            let pixels = band.pixel_end - band.pixel_base;
            let set = pipeline.bind(vec![
                Resource::Texel(samples.texel_view(
                    vk::Format::R32G32B32A32_UINT,
                    0,
                    total as u64 * 16,
                )?),
                Resource::Texel(styles_buf.texel_view(
                    vk::Format::R32G32B32A32_UINT,
                    0,
                    styles.len() as u64 * 16,
                )?),
                Resource::Texel(start_buf.texel_view(
                    vk::Format::R32_UINT,
                    0,
                    starts.len() as u64 * 4,
                )?),
                Resource::Texel(entries.texel_view(
                    vk::Format::R32_UINT,
                    0,
                    n.max(1) as u64 * 4,
                )?),
                Resource::Storage {
                    buffer: &image,
                    offset: 0,
                    range: pixels * 4,
                },
                Resource::Texel(radii_buf.texel_view(
                    vk::Format::R32_SFLOAT,
                    0,
                    radii.len() as u64 * 4,
                )?),
                Resource::Texel(fill_styles_buf.texel_view(
                    vk::Format::R32G32_UINT,
                    0,
                    fill_styles.len() as u64 * 8,
                )?),
            ])?;
            crate::gpu::timings::submit(ctx, self.timings(), ("raster", "raster"), |rec| {
                rec.bind(pipeline, &set);
                rec.push_constants(
                    pipeline,
                    &RasterPush {
                        background,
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
                rec.barrier(SHADER_WRITE, HOST_READ);
            })?;
            drop(set);
            let rows = (pixels / u64::from(width)) as u32;
            let bytes = pixels as usize * 4;
            crate::gpu::timings::time(self.timings(), "readback", || {
                unpremultiply(&mut image.mapped_mut()[..bytes]);
            });
            let view =
                ImageView::from_raw(width, rows, &image.mapped()[..bytes]).expect("whole rows");
            if !sink(height, view) {
                break;
            }
        }
        Ok(true)
    }
}
