//! Timestamp queries: a [`QueryPool`] of GPU timestamps (RAII, named for validation) and the
//! queue's clock, for timing submissions ([`super::command::submit_and_wait_timed`]).

use super::{Check, Context, VkError};
use ash::vk;

/// The queue family's timestamp bits (`timestampValidBits`: 0 means no timestamps on this
/// queue) and the nanoseconds per tick (`timestampPeriod`).
pub(crate) fn clock(ctx: &Context) -> (u32, f32) {
    // SAFETY: a plain query on the context's physical device.
    let families = unsafe {
        ctx.instance()
            .get_physical_device_queue_family_properties(ctx.physical_device())
    };
    let bits = families
        .get(ctx.queue_family() as usize)
        .map_or(0, |f| f.timestamp_valid_bits);
    (bits, ctx.limits().timestamp_period)
}

/// A pool of `count` timestamp queries, destroyed on Drop.
pub(crate) struct QueryPool<'c> {
    ctx: &'c Context,
    raw: vk::QueryPool,
    count: u32,
}

impl<'c> QueryPool<'c> {
    /// A pool of `count` timestamps, named `name` for validation messages. Reset it in the
    /// command buffer before writing (`vkCmdResetQueryPool`).
    pub(crate) fn new(ctx: &'c Context, name: &str, count: u32) -> Result<Self, VkError> {
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(count);
        // SAFETY: valid create info; destroyed in Drop.
        let raw =
            unsafe { ctx.device().create_query_pool(&info, None) }.check("vkCreateQueryPool")?;
        ctx.set_name(raw, name);
        Ok(QueryPool { ctx, raw, count })
    }

    pub(crate) fn raw(&self) -> vk::QueryPool {
        self.raw
    }

    pub(crate) fn count(&self) -> u32 {
        self.count
    }

    /// The first `n` timestamps, in ticks, waiting until they are available. Call after the
    /// submission that wrote them has completed.
    pub(crate) fn read(&self, n: u32) -> Result<Vec<u64>, VkError> {
        let mut ticks = vec![0u64; n.min(self.count) as usize];
        // SAFETY: the queries 0..n were reset and written by a completed submission;
        // `ticks` holds one u64 per query (the 64-bit flag).
        unsafe {
            self.ctx.device().get_query_pool_results(
                self.raw,
                0,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .check("vkGetQueryPoolResults")?;
        Ok(ticks)
    }
}

impl Drop for QueryPool<'_> {
    fn drop(&mut self) {
        // SAFETY: the submissions that used the pool have completed (submit_and_wait_timed
        // waits for its fence before the pool is dropped).
        unsafe { self.ctx.device().destroy_query_pool(self.raw, None) };
    }
}
