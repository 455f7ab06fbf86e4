//! One-shot command submission: record, submit, wait. Every GPU job of vkcurves is
//! synchronous, which keeps resource lifetimes simple (a resource may be dropped once the
//! call that used it returns).

use super::{Check, Context, VkError};
use ash::vk;

/// Records commands with `record`, submits them on the context's queue and waits.
pub fn submit_and_wait(
    ctx: &Context,
    record: impl FnOnce(&ash::Device, vk::CommandBuffer),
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
    record(device, cmd);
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

/// A global memory barrier (synchronization2).
pub fn memory_barrier(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
) {
    let barrier = [vk::MemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)];
    let info = vk::DependencyInfo::default().memory_barriers(&barrier);
    // SAFETY: recording into a command buffer in the recording state.
    unsafe { device.cmd_pipeline_barrier2(cmd, &info) };
}
