//! The stroke samples of a draw list evaluated by `eval.comp` into one buffer, in chunks of
//! whole curves each written through its own binding range ([`super::chunks::eval_chunks`]),
//! for both rasterizers.

use super::Renderer;
use crate::draw::chunks::{eval_chunks, EvalChunk};
use crate::draw::packing::GpuBatch;
use crate::gpu::eval::{texel_views, KernelInputs};
use crate::gpu::vk::command::scopes::SHADER_WRITE;
use crate::gpu::vk::command::Recorder;
use crate::gpu::vk::pipeline::{DescriptorSet, Resource};
use crate::gpu::vk::{Buffer, VkError};
use crate::shader_types::{eval_spec, EvalPush};

/// `eval.comp`'s descriptor sets for a draw list's chunks, borrowing its samples buffer.
pub(super) struct StrokeEval<'i> {
    chunks: Vec<EvalChunk>,
    sets: Vec<DescriptorSet<'i>>,
}

impl<'i> StrokeEval<'i> {
    pub(super) fn into_sets(self) -> Vec<DescriptorSet<'i>> {
        self.sets
    }
}

impl<'c> Renderer<'c> {
    /// Binds `samples` (16 bytes for each of `batch`'s samples) as the output of each chunk.
    pub(super) fn bind_stroke_eval<'i>(
        &'i self,
        inputs: &'i KernelInputs<'_>,
        batch: &GpuBatch,
        samples: &'i Buffer<'_>,
    ) -> Result<StrokeEval<'i>, VkError> {
        let align = (self.ctx.limits().min_storage_buffer_offset_alignment / 16).max(1);
        let chunks = eval_chunks(&batch.descs, self.chunk_samples, align);
        let sets = chunks
            .iter()
            .map(|c| {
                let (offset, range) = c.bytes();
                self.kernel.bind(
                    texel_views(inputs, batch)?,
                    inputs,
                    eval_spec::OUTPUT_STROKE,
                    Resource::Storage {
                        buffer: samples,
                        offset,
                        range,
                    },
                )
            })
            .collect::<Result<_, _>>()?;
        Ok(StrokeEval { chunks, sets })
    }

    /// Records every chunk's dispatches (`push` with each chunk's `sample_base`).
    pub(super) fn record_stroke_eval<'a>(
        &'a self,
        rec: &Recorder<'a>,
        eval: &'a StrokeEval<'_>,
        inputs: &KernelInputs<'_>,
        push: EvalPush,
    ) {
        for (k, (chunk, set)) in eval.chunks.iter().zip(&eval.sets).enumerate() {
            if k > 0 {
                // Chunks write disjoint ranges, but validation tracks whole bindings.
                rec.barrier(SHADER_WRITE, SHADER_WRITE);
            }
            self.kernel.record_curves(
                rec,
                set,
                inputs,
                eval_spec::OUTPUT_STROKE,
                EvalPush {
                    sample_base: chunk.base as u32,
                    ..push
                },
                chunk.curves.clone(),
            );
        }
    }
}
