//! One-shot command submission (`submit_and_wait`) and the `Recorder` through which the
//! rest of the crate records commands without `unsafe`.
//!
//! Every GPU job of vkcurves is synchronous: record, submit, wait. Resources used by the
//! commands are borrowed by the recording closure, so they outlive the wait, which is what
//! makes the recorder's methods sound to call. Whether a command sequence is *valid* (a draw
//! inside rendering, barriers before reads) stays the caller's job; the test suite runs with
//! core and synchronization validation and fails on any message.

use super::pipeline::{DescriptorSet, Pipeline};
use super::{Buffer, Check, Context, Image, VkError};
use ash::vk;

/// Records commands with `record`, submits them on the context's queue and waits.
pub(crate) fn submit_and_wait(
    ctx: &Context,
    record: impl FnOnce(&Recorder<'_>),
) -> Result<(), VkError> {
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
    unsafe { device.begin_command_buffer(cmd, &begin) }.check("vkBeginCommandBuffer")?;
    record(&Recorder { device, cmd });
    unsafe { device.end_command_buffer(cmd) }.check("vkEndCommandBuffer")?;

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
    result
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
pub(crate) type Scope = (vk::PipelineStageFlags2, vk::AccessFlags2);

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
pub(crate) struct Transition<'a> {
    pub image: &'a Image<'a>,
    pub old: vk::ImageLayout,
    pub new: vk::ImageLayout,
    pub src: Scope,
    pub dst: Scope,
}

/// Where a rendering pass draws: a color image (multisampled, then resolved into `resolve`,
/// or drawn directly), cleared to `clear`, and a depth image cleared to 1.
pub(crate) struct Target<'a> {
    pub color: &'a Image<'a>,
    pub resolve: Option<&'a Image<'a>>,
    pub depth: &'a Image<'a>,
    pub clear: [f32; 4],
    pub extent: vk::Extent2D,
}

/// Records into one command buffer in the recording state (see the module docs).
pub(crate) struct Recorder<'a> {
    device: &'a ash::Device,
    cmd: vk::CommandBuffer,
}

// SAFETY (every method): `cmd` is in the recording state for the life of the Recorder, and
// every handle passed in is borrowed from an object that outlives the submission.
impl Recorder<'_> {
    /// A global memory barrier.
    pub fn barrier(&self, src: Scope, dst: Scope) {
        let barrier = [vk::MemoryBarrier2::default()
            .src_stage_mask(src.0)
            .src_access_mask(src.1)
            .dst_stage_mask(dst.0)
            .dst_access_mask(dst.1)];
        let info = vk::DependencyInfo::default().memory_barriers(&barrier);
        unsafe { self.device.cmd_pipeline_barrier2(self.cmd, &info) };
    }

    /// Makes transfer writes visible to the host after the fence wait.
    pub fn transfer_to_host(&self) {
        self.barrier(scopes::COPY_WRITE, scopes::HOST_READ);
    }

    pub fn transitions(&self, transitions: &[Transition<'_>]) {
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
        unsafe { self.device.cmd_pipeline_barrier2(self.cmd, &info) };
    }

    /// Binds `pipeline` and its descriptor set.
    pub fn bind(&self, pipeline: &Pipeline<'_>, set: &DescriptorSet<'_>) {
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

    pub fn push_constants<T: bytemuck::Pod>(&self, pipeline: &Pipeline<'_>, value: &T) {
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

    pub fn dispatch(&self, groups_x: u32, groups_y: u32) {
        unsafe { self.device.cmd_dispatch(self.cmd, groups_x, groups_y, 1) };
    }

    /// Copies `size` bytes from the start of `src` to `dst` at `dst_offset`.
    pub fn copy_buffer(&self, src: &Buffer<'_>, dst: &Buffer<'_>, dst_offset: u64, size: u64) {
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset,
            size,
        }];
        unsafe {
            self.device
                .cmd_copy_buffer(self.cmd, src.raw(), dst.raw(), &region)
        };
    }

    /// Copies a color image in TRANSFER_SRC_OPTIMAL layout into a tightly packed buffer.
    pub fn copy_image_to_buffer(&self, image: &Image<'_>, dst: &Buffer<'_>, extent: vk::Extent2D) {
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
    pub fn begin_rendering(&self, target: &Target<'_>) {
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
        let info = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colors)
            .depth_attachment(&depth);
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: target.extent.width as f32,
            height: target.extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        unsafe {
            self.device.cmd_begin_rendering(self.cmd, &info);
            self.device.cmd_set_viewport(self.cmd, 0, &[viewport]);
            self.device.cmd_set_scissor(self.cmd, 0, &[area]);
        }
    }

    pub fn end_rendering(&self) {
        unsafe { self.device.cmd_end_rendering(self.cmd) };
    }

    /// Binds a buffer of u32 indices.
    pub fn bind_index_buffer(&self, buffer: &Buffer<'_>) {
        unsafe {
            self.device
                .cmd_bind_index_buffer(self.cmd, buffer.raw(), 0, vk::IndexType::UINT32)
        };
    }

    /// Draws `count` indices from the start of the bound index buffer, each offset by
    /// `vertex_offset`, one instance, without vertex buffers.
    pub fn draw_indexed(&self, count: u32, vertex_offset: i32) {
        unsafe {
            self.device
                .cmd_draw_indexed(self.cmd, count, 1, 0, vertex_offset, 0)
        };
    }
}
