//! The stroke renderer: every curve of a [`Scene`] evaluated (in a compute pass by default,
//! or in the vertex stage) and stroked as the union of capsules between its samples (tapered
//! capsules, `glsl/taper.glsl`, where a width profile gives each sample its own radius:
//! [`DrawList::sample_radii`]), read back as an [`RgbaImage`]. Two rasterizers:
//!
//! * tiles (the default: analytic coverage, samples from the compute pass): the CPU bins
//!   segments into 8x8-pixel tiles ([`crate::draw::tiles`]) and `glsl/raster.comp` strokes every
//!   pixel on the compute cores;
//! * quads (MSAA, the vertex-stage path, and tile lists too large): `glsl/stroke.vert` expands
//!   a quad per segment and `glsl/stroke.frag` covers it, with dynamic rendering.
//!
//! # Each curve once per pixel
//!
//! A stroke is the union of one capsule per segment, and neighbouring capsules overlap at
//! every join (many overlap where segments are shorter than the stroke is wide). Blending each
//! capsule would darken a translucent stroke where its own capsules overlap, so both
//! rasterizers blend a curve into a pixel once, with the stroke's coverage there, and curves
//! composite over each other in drawing order (scene order). This is the rule's home; the shaders and
//! `DrawList::set_depths` point here.
//!
//! A curve's pieces that are drawn one after another (its dashes, its subpaths) are one run
//! ([`DrawList::run_last`]) and composite together, once; a fill composites once under its
//! curve's stroke (tiles: the winding integral of all its rings resolved per pixel; quads:
//! stencil-then-cover, each sample blended once).
//!
//! * Tiles (`raster.comp`): a tile's list keeps drawing order; a pixel keeps the largest
//!   coverage of the current run's capsules and composites the run once, premultiplied
//!   "over", when the run ends. Exact for any segment lengths.
//! * Quads (`stroke.frag`): each run has its own depth, later runs nearer and 2^-16 apart
//!   (`DrawList::set_depths`), and the depth test is LESS with writes on, so a curve's first
//!   fragment at a pixel (or MSAA sample) blends and its other capsules there fail. That first
//!   fragment's coverage must then be the stroke's, so it measures the distance to its segment
//!   and both neighbours. Where segments are much shorter than the stroke is wide, a farther
//!   capsule can still come first with less coverage. An opaque curve recovers: its fragment
//!   sits up to 255 steps of 2^-24 nearer by coverage, and blending the same opaque color again
//!   only raises coverage. A translucent one cannot blend twice, so at one sample per pixel
//!   the quad path draws scenes with translucent strokes with 4x MSAA, whose per-sample
//!   coverage needs no second blend ([`Renderer::render`]).

mod quads;
mod stroke_eval;
mod tile_raster;

use crate::draw::{DrawList, EvalStage, RenderOptions};

use crate::gpu::eval::EvalKernel;
use crate::gpu::shaders::Variant;
use crate::gpu::vk::pipeline::Pipeline;
use crate::gpu::vk::{conv, Buffer, Context, VkError};
use crate::limits::{MAX_CANVAS, MAX_SAMPLES};
use crate::limits::{MAX_DRAWN_CURVES, MAX_PIXELS, MAX_SCALE};
use crate::scene::{Color, Scene};
use ash::vk;
use image::RgbaImage;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use thiserror::Error;

const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// Why a scene cannot be rendered with these options.
///
/// ```
/// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// # let scene = vkcurves::Scene::parse(
/// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
/// #     "s.toml",
/// # )?;
/// let renderer = vkcurves::Renderer::new(&ctx)?;
/// let options = vkcurves::RenderOptions { scale: 100.0, ..Default::default() };
/// let e = renderer.render(&scene, &options).unwrap_err();
/// assert!(matches!(e, vkcurves::RenderError::Scale(_)));
/// # Ok::<(), vkcurves::Error>(())
/// ```
#[derive(Debug, Error)]
pub enum RenderError {
    /// The image would exceed the device's or vkcurves' size limits.
    #[error(
        "the image would be {width}x{height} pixels; the limit is {limit} pixels a side \
         (the device's maxImageDimension2D, at most {MAX_CANVAS}) and {MAX_PIXELS} pixels in all"
    )]
    TooLarge {
        /// Width asked for, pixels.
        width: u64,
        /// Height asked for, pixels.
        height: u64,
        /// The most pixels a side here.
        limit: u32,
    },
    /// [`RenderOptions::scale`] outside (0, [`MAX_SCALE`]].
    #[error("the scale must be above 0 and at most {MAX_SCALE}, got {0}")]
    Scale(f32),
    /// The device does not offer this MSAA sample count.
    #[error("MSAA {requested}x is not supported here; this device offers {supported:?}")]
    Msaa {
        /// Samples per pixel asked for.
        requested: u32,
        /// The counts the device offers for color and depth.
        supported: Vec<u32>,
    },
    /// The samples (with overlays) exceed one buffer (`maxMemoryAllocationSize` / 16) or one
    /// texel buffer (`maxTexelBufferElements`) here: 2^27 on lavapipe.
    #[error(
        "the scene needs {samples} samples (with overlays), more than this device's {limit} \
         for one image: use fewer samples or a larger tolerance"
    )]
    TooManySamples {
        /// Samples the image needs.
        samples: u64,
        /// The most one image's samples buffer holds here.
        limit: u64,
    },
    /// More drawn curves (with overlays) than [`MAX_DRAWN_CURVES`].
    #[error(
        "the scene draws {0} or more pieces (curves, their dashes and subpaths, overlays); the \
         limit is {MAX_DRAWN_CURVES}: use fewer curves, or longer dashes and gaps"
    )]
    TooManyCurves(usize),
    /// A drawn curve's sample count is 0 or above [`MAX_SAMPLES`] (scenes built in code).
    #[error("drawn curve {curve}: sample count must be 1 to {MAX_SAMPLES}, got {got}")]
    SampleCount {
        /// Its index in the draw list.
        curve: usize,
        /// Its sample count.
        got: u32,
    },
    /// A Vulkan failure.
    #[error(transparent)]
    Vulkan(#[from] VkError),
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

/// A quad pipeline's states: MSAA samples, shader variant, eval stage, what it draws.
type QuadKey = (u32, Variant, EvalStage, quads::QuadKind);

/// Renders scenes; keeps its pipelines for reuse.
///
/// ```
/// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// # let scene = vkcurves::Scene::parse(
/// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
/// #     "s.toml",
/// # )?;
/// let renderer = vkcurves::Renderer::new(&ctx)?;
/// let image = renderer.render(&scene, &vkcurves::RenderOptions::default())?;
/// assert_eq!(image.dimensions(), (40, 30));
/// vkcurves::io::write_png_atomic(&std::env::temp_dir().join("line.png"), &image, &[], vkcurves::io::PngCompression::Fast)?;
/// # Ok::<(), vkcurves::Error>(())
/// ```
pub struct Renderer<'c> {
    ctx: &'c Context,
    depth_format: vk::Format,
    /// `depth_format` has a stencil aspect (for the quad path's fills).
    stencil: bool,
    /// Tiles leave out what an opaque fill covers whole (`Renderer::set_opaque_culling`).
    opaque_culling: bool,
    /// Made at first use of the quad path (1.5 MiB).
    quad_indices: std::sync::OnceLock<Buffer<'c>>,
    pipelines: Mutex<HashMap<QuadKey, Arc<Pipeline<'c>>>>,
    variant: Variant,
    kernel: EvalKernel<'c>,
    /// The tile rasterizer's pipelines, without and with width profiles (`TAPERED`, bit 0)
    /// and fills (`FILLS`, bit 1).
    raster: [std::sync::OnceLock<Pipeline<'c>>; 4],
    /// Most samples one `eval.comp` binding writes ([`Renderer::set_chunk_limits`]).
    chunk_samples: u64,
    /// Most tile-list entries one raster band binds.
    band_entries: u64,
    /// Most image bytes one raster band binds.
    band_bytes: u64,
    timings: Option<Arc<crate::Timings>>,
}

impl<'c> Renderer<'c> {
    /// A renderer on `ctx`; pipelines and buffers are made at first use. Fails without
    /// `sampleRateShading` or a depth attachment format.
    pub fn new(ctx: &'c Context) -> Result<Self, VkError> {
        Self::with_shader_variant(ctx, Variant::Fixed)
    }

    /// A renderer whose shaders are built as `variant` (the book's `fract(t)` bug, for
    /// negative controls).
    #[cfg(feature = "testing")]
    pub fn with_variant(ctx: &'c Context, variant: Variant) -> Result<Self, VkError> {
        Self::with_shader_variant(ctx, variant)
    }

    fn with_shader_variant(ctx: &'c Context, variant: Variant) -> Result<Self, VkError> {
        if !ctx.sample_rate_shading() {
            return Err(VkError::MissingFeature("sampleRateShading"));
        }
        // Every Vulkan device supports one of the first two as a depth and stencil
        // attachment (the quad path's fills are stencil-then-cover); one layout serves both
        // aspects, so DEPTH_STENCIL_ATTACHMENT_OPTIMAL needs no separateDepthStencilLayouts.
        let depth_format = [
            vk::Format::D32_SFLOAT_S8_UINT,
            vk::Format::D24_UNORM_S8_UINT,
            vk::Format::D32_SFLOAT,
            vk::Format::X8_D24_UNORM_PACK32,
        ]
        .into_iter()
        .find(|&f| ctx.optimal_tiling_supports(f, vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT))
        .ok_or(VkError::MissingFeature("a depth attachment format"))?;
        let stencil = matches!(
            depth_format,
            vk::Format::D32_SFLOAT_S8_UINT | vk::Format::D24_UNORM_S8_UINT
        );
        Ok(Renderer {
            ctx,
            depth_format,
            stencil,
            opaque_culling: true,
            quad_indices: std::sync::OnceLock::new(),
            pipelines: Mutex::new(HashMap::new()),
            variant,
            kernel: EvalKernel::new(ctx, variant),
            raster: Default::default(),
            chunk_samples: Self::device_chunk_limits(ctx)[0],
            band_entries: Self::device_chunk_limits(ctx)[1],
            band_bytes: Self::device_chunk_limits(ctx)[2],
            timings: None,
        })
    }

    /// What one binding holds here: samples an `eval.comp` dispatch writes (one
    /// storage-buffer range), tile-list entries a raster band reads (one texel buffer) and
    /// image bytes it writes (one storage-buffer range).
    fn device_chunk_limits(ctx: &Context) -> [u64; 3] {
        let l = ctx.limits();
        let storage = u64::from(l.max_storage_buffer_range);
        [
            storage / 16,
            u64::from(l.max_texel_buffer_elements),
            storage,
        ]
    }

    /// Whether the tile rasterizer leaves out what an opaque fill covers whole in a tile (on
    /// by default; the pixels are the same bits either way, which tests show by turning it
    /// off).
    #[cfg(any(test, feature = "testing"))]
    pub fn set_opaque_culling(&mut self, on: bool) {
        self.opaque_culling = on;
    }

    /// Caps what one binding of a render holds below the device's limits: `samples` written
    /// by one evaluation dispatch, tile-list `entries` and image `bytes` of one raster band.
    /// A scene beyond a limit is evaluated and rasterized in chunks (runs of whole curves,
    /// bands of tile rows) whose output equals the unchunked render bit for bit; tests force
    /// small limits to show it without huge scenes. Values are clamped to the device's limits
    /// and to what keeps one curve or one tile row drawable.
    pub fn set_chunk_limits(&mut self, samples: u64, entries: u64, bytes: u64) {
        let [s, e, b] = Self::device_chunk_limits(self.ctx);
        self.chunk_samples = samples.clamp(1, s);
        self.band_entries = entries.clamp(1, e);
        // One tile row of the widest image.
        let row = u64::from(crate::draw::tiles::TILE) * u64::from(MAX_CANVAS) * 4;
        self.band_bytes = bytes.clamp(row.min(b), b);
    }

    /// Records this renderer's stages into `timings` from now on (`sampling`, `pipelines`,
    /// `upload`, `eval`, `binning`, `raster`, `readback`, with GPU times where the device has
    /// timestamps; see [`crate::gpu::timings`]); `None` stops.
    ///
    /// ```
    /// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
    /// # let scene = vkcurves::Scene::parse(
    /// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
    /// #     "s.toml",
    /// # )?;
    /// let timings = std::sync::Arc::new(vkcurves::Timings::new());
    /// let mut renderer = vkcurves::Renderer::new(&ctx)?;
    /// renderer.set_timings(Some(timings.clone()));
    /// renderer.render(&scene, &vkcurves::RenderOptions::default())?;
    /// let names: Vec<_> = timings.stages().iter().map(|s| s.name).collect();
    /// assert!(names.contains(&"binning") && names.contains(&"raster"), "{names:?}");
    /// eprint!("{}", timings.report());
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    pub fn set_timings(&mut self, timings: Option<Arc<crate::Timings>>) {
        self.kernel.timings.clone_from(&timings);
        self.timings = timings;
    }

    /// The timings this renderer records into ([`Renderer::set_timings`]).
    pub fn timings(&self) -> Option<&crate::Timings> {
        self.timings.as_deref()
    }

    /// Sample counts usable for both color and depth; 1 is analytic coverage.
    pub fn supported_msaa(&self) -> Vec<u32> {
        let l = self.ctx.limits();
        conv::sample_counts(l.framebuffer_color_sample_counts & l.framebuffer_depth_sample_counts)
    }

    /// Renders `scene` to an image of the canvas size times `options.scale`.
    pub fn render(&self, scene: &Scene, options: &RenderOptions) -> Result<RgbaImage, RenderError> {
        self.collect(scene, options, &|| DrawList::for_scene(scene, options))
    }

    /// Renders one frame of an animation of `scene` (`DrawList::for_frame`).
    pub fn render_frame(
        &self,
        scene: &Scene,
        options: &RenderOptions,
        frame: &crate::draw::frame::Frame,
    ) -> Result<RgbaImage, RenderError> {
        self.collect(scene, options, &|| {
            DrawList::for_frame(scene, options, frame)
        })
    }

    /// Renders what `list` builds into an owned image.
    fn collect(
        &self,
        scene: &Scene,
        options: &RenderOptions,
        list: &dyn Fn() -> DrawList,
    ) -> Result<RgbaImage, RenderError> {
        let mut pixels = Vec::new();
        let mut width = 0;
        self.render_list(scene, options, list, &mut |height, rows| {
            width = rows.width();
            pixels.reserve_exact(width as usize * height as usize * 4 - pixels.len());
            pixels.extend_from_slice(rows.as_raw());
            true
        })?;
        let height = (pixels.len() / 4 / width.max(1) as usize) as u32;
        Ok(RgbaImage::from_raw(width, height, pixels).expect("whole rows"))
    }

    /// Renders what `list` builds (after the options are checked) over `scene`'s canvas.
    pub(crate) fn render_list(
        &self,
        scene: &Scene,
        options: &RenderOptions,
        list: &dyn Fn() -> DrawList,
        sink: RowSink<'_>,
    ) -> Result<(), RenderError> {
        let (list, width, height) = self.checked_list(scene, options, list)?;
        // Analytic coverage with samples from the compute pass: the tile rasterizer, exact
        // for translucent strokes too (unless its lists would be too large).
        if options.msaa == 1
            && options.eval_stage == EvalStage::Compute
            && self.draw_tiles(scene, &list, width, height, sink)?
        {
            return Ok(());
        }
        let quads = self.upload_quad_list(scene, options, list, width, height)?;
        self.draw(&quads, sink)
    }

    /// Checks the options, the image size and the draw list against the limits.
    fn checked_list(
        &self,
        scene: &Scene,
        options: &RenderOptions,
        list: &dyn Fn() -> DrawList,
    ) -> Result<(DrawList, u32, u32), RenderError> {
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
        let list = crate::gpu::timings::time(self.timings(), "sampling", list);
        if list.too_many || list.batch.descs.len() > MAX_DRAWN_CURVES {
            let pieces = list.batch.descs.len().max(MAX_DRAWN_CURVES + 1);
            return Err(RenderError::TooManyCurves(pieces));
        }
        // Scenes from files are checked when parsed; ones built in code may not be.
        if let Some((curve, d)) = list
            .batch
            .descs
            .iter()
            .enumerate()
            .find(|(_, d)| !crate::limits::samples_allowed(i64::from(d.sample_count)))
        {
            return Err(RenderError::SampleCount {
                curve,
                got: d.sample_count,
            });
        }
        // Samples are evaluated in chunks (`chunks.rs`), but all of them sit in one buffer
        // that the rasterizers read through one texel view.
        let limit = (self.ctx.info().max_allocation_bytes / 16)
            .min(u64::from(self.ctx.limits().max_texel_buffer_elements));
        if list.batch.total_samples > limit {
            return Err(RenderError::TooManySamples {
                samples: list.batch.total_samples,
                limit,
            });
        }
        Ok((list, width, height))
    }

    /// The quad path's inputs. Translucent scenes at one sample per pixel take 4x MSAA (the
    /// module docs, "Each curve once per pixel", say why).
    fn upload_quad_list(
        &self,
        scene: &Scene,
        options: &RenderOptions,
        list: DrawList,
        width: u32,
        height: u32,
    ) -> Result<quads::QuadInputs<'c>, RenderError> {
        // Fills too: their stencil is per sample, so one sample would alias their edges.
        let translucent = scene.curves.iter().any(|c| c.color[3] < 1.0) || !list.fills.is_empty();
        let msaa = if options.msaa == 1 && translucent && self.supported_msaa().contains(&4) {
            4
        } else {
            options.msaa
        };
        let options = &RenderOptions {
            msaa,
            ..options.clone()
        };
        let pipeline = self.pipeline(
            options.msaa,
            self.variant,
            options.eval_stage,
            quads::QuadKind::Stroke,
        )?;
        let extent = vk::Extent2D { width, height };
        self.upload_quads(pipeline, scene, list, extent, options)
    }

    /// Uploads `scene` for drawing into an image of yours with [`DrawInputs::record`]. It
    /// draws what [`Renderer::render`] draws through its quad rasterizer (the one
    /// `--msaa 4` and `--eval-stage vertex` use: the default tile rasterizer bins on the CPU
    /// between two submissions, so it cannot go into one command buffer), at the canvas size
    /// times `options.scale` ([`DrawInputs::extent`]).
    pub fn upload<'r>(
        &'r self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<DrawInputs<'r, 'c>, RenderError> {
        let (list, width, height) =
            self.checked_list(scene, options, &|| DrawList::for_scene(scene, options))?;
        Ok(DrawInputs {
            renderer: self,
            quads: self.upload_quad_list(scene, options, list, width, height)?,
        })
    }
}

/// A scene uploaded for drawing into your own image ([`Renderer::upload`]).
///
/// ```
/// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// # let scene = vkcurves::Scene::parse(
/// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
/// #     "s.toml",
/// # )?;
/// let renderer = vkcurves::Renderer::new(&ctx)?;
/// let draw = renderer.upload(&scene, &vkcurves::RenderOptions { msaa: 4, ..Default::default() })?;
/// assert_eq!((draw.extent().width, draw.extent().height), (40, 30));
/// // Then, into your command buffer and image view: `unsafe { draw.record(cmd, view) }`
/// // (examples/embed.rs).
/// # Ok::<(), vkcurves::Error>(())
/// ```
pub struct DrawInputs<'r, 'c> {
    renderer: &'r Renderer<'c>,
    quads: quads::QuadInputs<'c>,
}

/// What commands recorded by [`DrawInputs::record`] or [`crate::EvalInputs::record`] use:
/// keep it (and the inputs) until the GPU has executed them.
///
/// ```text
/// let recorded = unsafe { draw.record(cmd, view) }?;
/// // ... submit cmd, wait for its fence ...
/// drop(recorded); // only now (examples/embed.rs)
/// ```
#[must_use = "the recorded commands use it: drop it only after they have executed"]
pub struct Recorded<'a> {
    _sets: Vec<crate::gpu::vk::pipeline::DescriptorSet<'a>>,
}

impl Recorded<'_> {
    pub(crate) fn new(sets: Vec<crate::gpu::vk::pipeline::DescriptorSet<'_>>) -> Recorded<'_> {
        Recorded { _sets: sets }
    }
}

impl DrawInputs<'_, '_> {
    /// The image size the draw needs, pixels.
    pub fn extent(&self) -> vk::Extent2D {
        self.quads.extent
    }

    /// The color format the draw needs: `R8G8B8A8_UNORM`, premultiplied alpha.
    pub fn format(&self) -> vk::Format {
        COLOR_FORMAT
    }

    /// Records the draw into `cmd`, clearing `target` to the background and stroking every
    /// curve. The commands evaluate (compute pass or vertex stage), draw with dynamic
    /// rendering and resolve MSAA into `target`.
    ///
    /// Before: `target`'s image is in `COLOR_ATTACHMENT_OPTIMAL` layout, and your earlier
    /// accesses to it are ordered before `COLOR_ATTACHMENT_OUTPUT` /
    /// `COLOR_ATTACHMENT_WRITE` (its contents are cleared, not read). After: it is still in
    /// `COLOR_ATTACHMENT_OPTIMAL`, written at `COLOR_ATTACHMENT_OUTPUT` with
    /// `COLOR_ATTACHMENT_WRITE`: your barrier makes that visible to what reads it next (a
    /// copy, a sampled read, a present). The commands also use compute and vertex stages on
    /// vkcurves' own buffers, whose hazards they handle themselves.
    ///
    /// # Safety
    /// * `cmd` is a primary command buffer of the renderer's device in the recording state,
    ///   outside any render pass, from a pool of a queue family with graphics and compute.
    /// * `target` is a 2D view of one mip level and layer of an image with
    ///   `COLOR_ATTACHMENT` usage, format [`DrawInputs::format`], one sample per pixel and
    ///   extent [`DrawInputs::extent`], in the state stated above when the commands run.
    /// * `self` and the returned [`Recorded`] live until the commands have executed (or
    ///   `cmd` is reset or freed without being submitted).
    // One of the two places outside `vk` where `unsafe` is allowed: where a caller's raw
    // handles enter (the other is `EvalInputs::record`). The unsafe calls are into `vk`.
    #[allow(unsafe_code)]
    pub unsafe fn record(
        &self,
        cmd: vk::CommandBuffer,
        target: vk::ImageView,
    ) -> Result<Recorded<'_>, VkError> {
        let r = self.renderer;
        let sets = r.bind_quads(&self.quads)?;
        {
            // SAFETY: the caller's contract covers cmd, target, and keeping what is
            // recorded (self, and the sets moved into the result) alive until execution.
            let rec = unsafe { crate::gpu::vk::command::Recorder::from_raw(r.ctx, cmd) };
            // SAFETY: `target` is the caller's view, covered by this function's contract.
            let target = unsafe { crate::gpu::vk::command::Attachment::raw(target) };
            r.record_quads(&rec, &self.quads, &sets, target);
        }
        Ok(Recorded::new(sets.into_vec()))
    }
}

fn premultiplied(c: Color) -> [f32; 4] {
    [c[0] * c[3], c[1] * c[3], c[2] * c[3], c[3]]
}

/// An RGBA8 image borrowing its pixels: a band of a render's rows.
pub(crate) type ImageView<'a> = image::ImageBuffer<image::Rgba<u8>, &'a [u8]>;

/// Where a render's image goes, a band of whole rows at a time, top to bottom: called with
/// the whole image's height and the band (straight alpha); false stops the render.
pub(crate) type RowSink<'s> = &'s mut dyn FnMut(u32, ImageView<'_>) -> bool;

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
    use crate::draw::tests::{scene, CUBIC};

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
