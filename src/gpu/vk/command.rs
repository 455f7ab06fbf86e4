//! One-shot command submission (`submit_and_wait`) and the `Recorder` through which the
//! rest of the crate records commands without `unsafe`.
//!
//! Every GPU job of vkcurves' own is synchronous: record, submit, wait. A [`Recorder<'a>`]
//! takes only objects borrowed for `'a`, a lifetime of `submit_and_wait`'s caller, so nothing
//! made inside the recording closure (and dropped at its end) can be recorded, and everything
//! recorded outlives the wait. Descriptor sets borrow what they bind
//! ([`super::pipeline::DescriptorSet`]), and binding checks that a set was made for the
//! pipeline's layout. Whether a command sequence is *valid* (a draw inside rendering,
//! barriers before reads) stays the crate's job: the recorder is not public, and the test
//! suite runs with core and synchronization validation, whose messages turn into an error
//! here, at the submit, for every caller.
//!
//! ```compile_fail,E0597
//! # use vkcurves::testing::vk::*;
//! # fn f(ctx: &vkcurves::Context, pipeline: &Pipeline<'_>) -> Result<(), vkcurves::VkError> {
//! submit_and_wait(ctx, |rec| {
//!     let set = pipeline.bind(vec![]).unwrap();
//!     rec.bind(pipeline, &set); // error[E0597]: `set` does not live long enough
//! })?;
//! # Ok(())
//! # }
//! ```

use super::pipeline::{DescriptorSet, Pipeline};
use super::{Buffer, Check, Context, Image, VkError};
use ash::vk;
use std::cell::RefCell;
use std::marker::PhantomData;

/// Records commands with `record`, submits them on the context's queue and waits. With
/// validation on, any message raised since the last check fails the job
/// ([`VkError::Validation`]).
pub fn submit_and_wait<'a>(
    ctx: &'a Context,
    record: impl FnOnce(&Recorder<'a>),
) -> Result<(), VkError> {
    submit(ctx, None, "", record).map(drop)
}

/// What [`submit_and_wait_timed`] measured.
pub(crate) enum GpuSpans {
    /// Each span's GPU time, in recording order (a name marked twice appears twice), and
    /// where the times come from.
    Timed {
        spans: Vec<(&'static str, std::time::Duration)>,
        clock: String,
    },
    /// The queue has no timestamps: why.
    Unsupported(String),
}

/// [`submit_and_wait`] with the GPU time of spans of the recording: the first, `first`,
/// starts with the command buffer, and each [`Recorder::span`] ends the one before it and
/// starts another; the last ends with the command buffer. Timestamp queries measure them,
/// where the queue family has them (`timestampValidBits > 0`).
pub(crate) fn submit_and_wait_timed<'a>(
    ctx: &'a Context,
    first: &'static str,
    record: impl FnOnce(&Recorder<'a>),
) -> Result<GpuSpans, VkError> {
    let (bits, period) = super::timestamps::clock(ctx);
    if bits == 0 {
        // Not an error: the work still runs, timed on the CPU only.
        submit(ctx, None, first, record)?;
        return Ok(GpuSpans::Unsupported(format!(
            "this device's queue family {} has no timestamps (timestampValidBits = 0)",
            ctx.queue_family()
        )));
    }
    let pool = super::timestamps::QueryPool::new(ctx, "submission timestamps", MAX_SPANS + 1)?;
    let names = submit(ctx, Some(&pool), first, record)?.unwrap_or_default();
    let ticks = pool.read(names.len() as u32 + 1)?;
    let mask = if bits >= 64 {
        u64::MAX
    } else {
        (1u64 << bits) - 1
    };
    let spans = names
        .into_iter()
        .zip(ticks.windows(2))
        .map(|(name, w)| {
            let ns = (w[1].wrapping_sub(w[0]) & mask) as f64 * f64::from(period);
            (name, std::time::Duration::from_nanos(ns.round() as u64))
        })
        .collect();
    Ok(GpuSpans::Timed {
        spans,
        clock: format!(
            "GPU times from timestamp queries (timestampPeriod {period} ns, \
             timestampValidBits {bits})"
        ),
    })
}

/// Most spans one timed submission measures; later marks extend the last span.
const MAX_SPANS: u32 = 8;

/// Records, submits and waits; with `timestamps`, marks the spans and returns their names.
fn submit<'a>(
    ctx: &'a Context,
    timestamps: Option<&super::timestamps::QueryPool<'_>>,
    first: &'static str,
    record: impl FnOnce(&Recorder<'a>),
) -> Result<Option<Vec<&'static str>>, VkError> {
    let device = ctx.device();
    let pool_info = vk::CommandPoolCreateInfo::default()
        .flags(vk::CommandPoolCreateFlags::TRANSIENT)
        .queue_family_index(ctx.queue_family());
    // SAFETY: valid create info; the pool is destroyed by the guard.
    let pool =
        unsafe { device.create_command_pool(&pool_info, None) }.check("vkCreateCommandPool")?;
    let guard = PoolGuard { device, pool };
    let alloc = vk::CommandBufferAllocateInfo::default()
        .command_pool(pool)
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(1);
    // SAFETY: the pool is valid; buffers are freed with the pool.
    let cmd =
        unsafe { device.allocate_command_buffers(&alloc) }.check("vkAllocateCommandBuffers")?[0];
    let begin =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: a fresh command buffer of our pool.
    unsafe { device.begin_command_buffer(cmd, &begin) }.check("vkBeginCommandBuffer")?;
    let rec = Recorder {
        device,
        cmd,
        timestamps: timestamps.map(|pool| Marks {
            pool: pool.raw(),
            capacity: pool.count(),
            names: RefCell::new(Vec::new()),
        }),
        _invariant: PhantomData,
    };
    if let Some(pool) = timestamps {
        // SAFETY: recording, outside a render pass; the pool outlives the submission.
        unsafe { device.cmd_reset_query_pool(cmd, pool.raw(), 0, pool.count()) };
        rec.span(first);
    }
    record(&rec);
    let names = rec.timestamps.map(|m| {
        // The end of the last span (the pool has room for it: see Marks::capacity).
        let end = m.names.borrow().len() as u32;
        // SAFETY: recording; `end` is below the pool's count.
        unsafe {
            device.cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::ALL_COMMANDS, m.pool, end)
        };
        m.names.into_inner()
    });
    // SAFETY: the command buffer is recording; the closure has returned.
    unsafe { device.end_command_buffer(cmd) }.check("vkEndCommandBuffer")?;

    // SAFETY: valid create info; destroyed below on every path.
    let fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
        .check("vkCreateFence")?;
    let cmd_info = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
    let submit = [vk::SubmitInfo2::default().command_buffer_infos(&cmd_info)];
    let result = {
        let queue = ctx.queue();
        // SAFETY: the queue is locked; the command buffer is fully recorded.
        unsafe { device.queue_submit2(*queue, &submit, fence) }.check("vkQueueSubmit2")
    }
    .and_then(|()| {
        // SAFETY: the fence belongs to this submission.
        unsafe { device.wait_for_fences(&[fence], true, u64::MAX) }.check("vkWaitForFences")
    });
    // SAFETY: the submission has completed (or was never made) when we get here, except if
    // the wait itself failed (device lost), where waiting idle is the best we can do.
    unsafe {
        if result.is_err() {
            let _ = device.device_wait_idle();
        }
        device.destroy_fence(fence, None);
    }
    drop(guard);
    result?;
    let messages = ctx.take_validation_messages();
    if !messages.is_empty() {
        return Err(VkError::Validation(messages));
    }
    Ok(names)
}

struct PoolGuard<'a> {
    device: &'a ash::Device,
    pool: vk::CommandPool,
}

impl Drop for PoolGuard<'_> {
    fn drop(&mut self) {
        // SAFETY: the pool's command buffers are no longer executing (see submit_and_wait).
        unsafe { self.device.destroy_command_pool(self.pool, None) };
    }
}

/// A pipeline stage and the accesses made there, one side of a barrier ([`scopes`] names
/// every one the crate uses).
pub type Scope = (vk::PipelineStageFlags2, vk::AccessFlags2);

/// The sides of every barrier and layout transition in the crate, named for what they order,
/// so a call site reads `rec.barrier(SHADER_WRITE, HOST_READ)`.
pub(crate) mod scopes {
    use super::Scope;
    use ash::vk::{AccessFlags2 as A, PipelineStageFlags2 as S};

    /// Nothing before: the first use of a resource (from layout UNDEFINED).
    pub const NONE: Scope = (S::NONE, A::NONE);
    /// Storage writes of a compute shader: `eval.comp`'s results, `raster.comp`'s pixels.
    pub const SHADER_WRITE: Scope = (S::COMPUTE_SHADER, A::SHADER_STORAGE_WRITE);
    /// The host reading mapped memory after the fence wait.
    pub const HOST_READ: Scope = (S::HOST, A::HOST_READ);
    /// The host binning samples after the wait, then the next submission's `raster.comp`
    /// reading them as a texel buffer.
    pub const HOST_AND_COMPUTE_READ: Scope = (
        S::from_raw(S::HOST.as_raw() | S::COMPUTE_SHADER.as_raw()),
        A::from_raw(A::HOST_READ.as_raw() | A::SHADER_SAMPLED_READ.as_raw()),
    );
    /// `stroke.vert` reading `eval.comp`'s samples as a texel buffer.
    pub const VERTEX_SAMPLED_READ: Scope = (S::VERTEX_SHADER, A::SHADER_SAMPLED_READ);
    /// The source side of a copy (buffer to buffer, image to buffer).
    pub const COPY_READ: Scope = (S::COPY, A::TRANSFER_READ);
    /// The destination side of a copy.
    pub const COPY_WRITE: Scope = (S::COPY, A::TRANSFER_WRITE);
    /// Color attachment writes.
    pub const COLOR_ATTACHMENT_WRITE: Scope =
        (S::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE);
    /// The depth test and depth writes, early or late (`stroke.frag` writes `gl_FragDepth`,
    /// so the tests run late).
    pub const DEPTH_ATTACHMENT: Scope = (
        S::from_raw(S::EARLY_FRAGMENT_TESTS.as_raw() | S::LATE_FRAGMENT_TESTS.as_raw()),
        A::from_raw(
            A::DEPTH_STENCIL_ATTACHMENT_READ.as_raw() | A::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw(),
        ),
    );
}

/// A layout transition of a whole single-level image.
pub struct Transition<'a> {
    /// The image.
    pub image: &'a Image<'a>,
    /// Its layout before.
    pub old: vk::ImageLayout,
    /// Its layout after.
    pub new: vk::ImageLayout,
    /// What comes before: stages and accesses.
    pub src: Scope,
    /// What waits: stages and accesses.
    pub dst: Scope,
}

/// A color attachment: an image of vkcurves', or a view of a caller's.
#[derive(Clone, Copy)]
pub enum Attachment<'a> {
    /// One of ours, borrowed.
    Image(&'a Image<'a>),
    /// A caller's view ([`Attachment::raw`]).
    Raw(vk::ImageView),
}

impl Attachment<'_> {
    /// A caller's color attachment.
    ///
    /// # Safety
    /// `view` is a valid 2D view of one mip level and layer of an image of the context's
    /// device with `COLOR_ATTACHMENT` usage, in the format and sample count of the pipeline
    /// it is drawn with, and outlives the execution of the commands recorded with it.
    pub(crate) unsafe fn raw(view: vk::ImageView) -> Attachment<'static> {
        Attachment::Raw(view)
    }

    fn view(self) -> vk::ImageView {
        match self {
            Attachment::Image(image) => image.view(),
            Attachment::Raw(view) => view,
        }
    }
}

/// Where a rendering pass draws: a color image (multisampled, then resolved into `resolve`,
/// or drawn directly), cleared to `clear`, and a depth image cleared to 1.
pub struct Target<'a> {
    /// Drawn into.
    pub color: Attachment<'a>,
    /// Where a multisampled `color` resolves to.
    pub resolve: Option<Attachment<'a>>,
    /// The depth attachment.
    pub depth: &'a Image<'a>,
    /// `depth` is the stencil attachment too (a combined format, cleared to 0).
    pub stencil: bool,
    /// The color cleared to, premultiplied.
    pub clear: [f32; 4],
    /// The render area, from the origin.
    pub extent: vk::Extent2D,
}

/// Records into one command buffer in the recording state (see the module docs). Invariant
/// in `'a`, so `'a` cannot shrink to a borrow made inside the recording closure.
pub struct Recorder<'a> {
    device: &'a ash::Device,
    cmd: vk::CommandBuffer,
    /// A timed submission's query pool and the spans marked so far.
    timestamps: Option<Marks>,
    _invariant: PhantomData<fn(&'a ()) -> &'a ()>,
}

/// The spans of a timed submission ([`submit_and_wait_timed`]): timestamp `i` of `pool`
/// starts span `i`, and the one after the last ends it.
struct Marks {
    /// Owned by `submit_and_wait_timed`, which outlives the recorder and the submission.
    pool: vk::QueryPool,
    /// Timestamps in the pool: at most `capacity - 1` spans, so the end has a slot.
    capacity: u32,
    names: RefCell<Vec<&'static str>>,
}

impl<'a> Recorder<'a> {
    /// A recorder on a caller's command buffer.
    ///
    /// # Safety
    /// `cmd` is a primary command buffer of `ctx`'s device in the recording state, outside
    /// any render pass, from a pool of a queue family with graphics and compute, and no one
    /// else records into it while the recorder exists. Everything recorded (borrowed for
    /// `'a`) must outlive the command buffer's execution: the caller waits for it before
    /// dropping them.
    pub(crate) unsafe fn from_raw(ctx: &'a Context, cmd: vk::CommandBuffer) -> Recorder<'a> {
        Recorder {
            device: ctx.device(),
            cmd,
            timestamps: None,
            _invariant: PhantomData,
        }
    }

    /// In a timed submission ([`submit_and_wait_timed`]), ends the current span when the
    /// commands recorded so far have completed, and starts span `name`; elsewhere it does
    /// nothing. Past the pool's room the last span goes on.
    pub fn span(&self, name: &'static str) {
        let Some(m) = &self.timestamps else { return };
        let mut names = m.names.borrow_mut();
        if names.len() as u32 + 1 >= m.capacity {
            return;
        }
        // SAFETY: recording; the index is below the pool's count, reset at the start of
        // this command buffer and not written before in it.
        unsafe {
            self.device.cmd_write_timestamp2(
                self.cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                m.pool,
                names.len() as u32,
            )
        };
        names.push(name);
    }
}

// SAFETY (every method): `cmd` is in the recording state for the life of the Recorder, and
// every handle passed in is borrowed for 'a, which outlives the submission (see the module
// docs and Recorder::from_raw).
impl<'a> Recorder<'a> {
    /// A global memory barrier.
    pub fn barrier(&self, src: Scope, dst: Scope) {
        let barrier = [vk::MemoryBarrier2::default()
            .src_stage_mask(src.0)
            .src_access_mask(src.1)
            .dst_stage_mask(dst.0)
            .dst_access_mask(dst.1)];
        let info = vk::DependencyInfo::default().memory_barriers(&barrier);
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe { self.device.cmd_pipeline_barrier2(self.cmd, &info) };
    }

    /// Makes transfer writes visible to the host after the fence wait.
    pub fn transfer_to_host(&self) {
        self.barrier(scopes::COPY_WRITE, scopes::HOST_READ);
    }

    /// Image layout transitions, in one barrier.
    pub fn transitions(&self, transitions: &[Transition<'a>]) {
        let barriers: Vec<_> = transitions
            .iter()
            .map(|t| {
                vk::ImageMemoryBarrier2::default()
                    .src_stage_mask(t.src.0)
                    .src_access_mask(t.src.1)
                    .dst_stage_mask(t.dst.0)
                    .dst_access_mask(t.dst.1)
                    .old_layout(t.old)
                    .new_layout(t.new)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .image(t.image.raw())
                    .subresource_range(t.image.range())
            })
            .collect();
        let info = vk::DependencyInfo::default().image_memory_barriers(&barriers);
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe { self.device.cmd_pipeline_barrier2(self.cmd, &info) };
    }

    /// Binds `pipeline` and its descriptor set.
    ///
    /// # Panics
    /// If `set` or `pipeline` comes from another context than the recorder's.
    pub fn bind(&self, pipeline: &'a Pipeline<'_>, set: &'a DescriptorSet<'_>) {
        assert!(
            std::ptr::eq(set.context().device(), self.device)
                && std::ptr::eq(pipeline.context().device(), self.device),
            "a descriptor set or pipeline of another context"
        );
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device
                .cmd_bind_pipeline(self.cmd, pipeline.bind_point, pipeline.raw);
            self.device.cmd_bind_descriptor_sets(
                self.cmd,
                pipeline.bind_point,
                pipeline.layout,
                0,
                &[set.raw],
                &[],
            );
        }
    }

    /// Sets the push constants of `pipeline`'s layout to `value`.
    pub fn push_constants<T: bytemuck::Pod>(&self, pipeline: &'a Pipeline<'_>, value: &T) {
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device.cmd_push_constants(
                self.cmd,
                pipeline.layout,
                pipeline.push_stages,
                0,
                bytemuck::bytes_of(value),
            );
        }
    }

    /// Dispatches the bound compute pipeline.
    pub fn dispatch(&self, groups_x: u32, groups_y: u32) {
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe { self.device.cmd_dispatch(self.cmd, groups_x, groups_y, 1) };
    }

    /// Copies `size` bytes from the start of `src` to `dst` at `dst_offset`.
    pub fn copy_buffer(
        &self,
        src: &'a Buffer<'_>,
        dst: &'a Buffer<'_>,
        dst_offset: u64,
        size: u64,
    ) {
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset,
            size,
        }];
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device
                .cmd_copy_buffer(self.cmd, src.raw(), dst.raw(), &region)
        };
    }

    /// Copies a color image in TRANSFER_SRC_OPTIMAL layout into a tightly packed buffer.
    pub fn copy_image_to_buffer(
        &self,
        image: &'a Image<'_>,
        dst: &'a Buffer<'_>,
        extent: vk::Extent2D,
    ) {
        let region = [vk::BufferImageCopy {
            buffer_offset: 0,
            buffer_row_length: 0,
            buffer_image_height: 0,
            image_subresource: vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            },
            image_offset: vk::Offset3D::default(),
            image_extent: vk::Extent3D {
                width: extent.width,
                height: extent.height,
                depth: 1,
            },
        }];
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device.cmd_copy_image_to_buffer(
                self.cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                dst.raw(),
                &region,
            );
        }
    }

    /// Begins dynamic rendering into `target` (images in attachment layouts) and sets the
    /// viewport and scissor to the whole target.
    pub fn begin_rendering(&self, target: &Target<'a>) {
        let color = vk::RenderingAttachmentInfo::default()
            .image_view(target.color.view())
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .clear_value(vk::ClearValue {
                color: vk::ClearColorValue {
                    float32: target.clear,
                },
            });
        let color = match target.resolve {
            Some(resolve) => color
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .resolve_mode(vk::ResolveModeFlags::AVERAGE)
                .resolve_image_view(resolve.view())
                .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
            None => color.store_op(vk::AttachmentStoreOp::STORE),
        };
        let depth = vk::RenderingAttachmentInfo::default()
            .image_view(target.depth.view())
            .image_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .clear_value(vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            });
        let area = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: target.extent,
        };
        let colors = [color];
        let mut info = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colors)
            .depth_attachment(&depth);
        if target.stencil {
            info = info.stencil_attachment(&depth);
        }
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: target.extent.width as f32,
            height: target.extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device.cmd_begin_rendering(self.cmd, &info);
            self.device.cmd_set_viewport(self.cmd, 0, &[viewport]);
            self.device.cmd_set_scissor(self.cmd, 0, &[area]);
        }
    }

    /// Ends dynamic rendering.
    pub fn end_rendering(&self) {
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe { self.device.cmd_end_rendering(self.cmd) };
    }

    /// Binds a buffer of u32 indices.
    pub fn bind_index_buffer(&self, buffer: &'a Buffer<'_>) {
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device
                .cmd_bind_index_buffer(self.cmd, buffer.raw(), 0, vk::IndexType::UINT32)
        };
    }

    /// Clears the current rendering's depth attachment to 1.0 (far) over `extent`: the quad
    /// path's next pass of curves reuses the depth steps of the one before.
    pub fn clear_depth(&self, extent: vk::Extent2D) {
        let attachment = vk::ClearAttachment {
            aspect_mask: vk::ImageAspectFlags::DEPTH,
            color_attachment: 0,
            clear_value: vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            },
        };
        let rect = vk::ClearRect {
            rect: vk::Rect2D {
                offset: vk::Offset2D::default(),
                extent,
            },
            base_array_layer: 0,
            layer_count: 1,
        };
        // SAFETY: `cmd` is recording inside a rendering with a depth attachment (callers
        // record this between begin_rendering and end_rendering).
        unsafe {
            self.device
                .cmd_clear_attachments(self.cmd, &[attachment], &[rect])
        };
    }

    /// Draws `count` indices from the start of the bound index buffer, each offset by
    /// `vertex_offset`, one instance, without vertex buffers.
    pub fn draw(&self, count: u32, first_vertex: u32) {
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe { self.device.cmd_draw(self.cmd, count, 1, first_vertex, 0) };
    }

    /// Draws `count` indices of the bound index buffer, from vertex `vertex_offset` on.
    pub fn draw_indexed(&self, count: u32, vertex_offset: i32) {
        // SAFETY: `cmd` is recording and every handle is borrowed for 'a, past the submission.
        unsafe {
            self.device
                .cmd_draw_indexed(self.cmd, count, 1, 0, vertex_offset, 0)
        };
    }
}
