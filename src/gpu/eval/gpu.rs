//! [`Evaluator`]: batches evaluated on the GPU, into host memory or (recorded) a buffer of
//! yours.

use super::cpu::params_of;
use super::*;

/// Runs `glsl/eval.comp`. Reusable: create once, evaluate many batches.
pub struct Evaluator<'c> {
    pub(super) ctx: &'c Context,
    pub(super) kernel: EvalKernel<'c>,
    pub(super) spare: Spare<'c>,
    pub(super) max_chunk_bytes: u64,
    pub(super) readback: Readback,
    pub(super) timings: Option<Arc<crate::Timings>>,
}

impl<'c> Evaluator<'c> {
    /// An evaluator on `ctx`. Pipelines are made at first use, one per curve kind in a
    /// batch.
    ///
    /// ```
    /// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
    /// let line = vkcurves::Curve::new(
    ///     vkcurves::CurveKind::Line,
    ///     vec![glam::Vec4::new(0.0, 0.0, 0.0, 1.0), glam::Vec4::new(2.0, 4.0, 0.0, 1.0)],
    ///     Vec::new(),
    /// )?;
    /// let samples = vkcurves::Evaluator::new(&ctx)?.evaluate(&[(&line, 3)], false)?;
    /// assert_eq!(samples.curve(0)[1], glam::Vec4::new(1.0, 2.0, 0.0, 1.0));
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    pub fn new(ctx: &'c Context) -> Result<Self, VkError> {
        Self::with_shader_variant(ctx, Variant::Fixed)
    }

    /// An evaluator whose shaders are built as `variant` (the book's `fract(t)` bug, for
    /// negative controls).
    #[cfg(feature = "testing")]
    pub fn with_variant(ctx: &'c Context, variant: Variant) -> Result<Self, VkError> {
        Self::with_shader_variant(ctx, variant)
    }

    fn with_shader_variant(ctx: &'c Context, variant: Variant) -> Result<Self, VkError> {
        Ok(Evaluator {
            ctx,
            kernel: EvalKernel::new(ctx, variant),
            spare: Spare::default(),
            max_chunk_bytes: u64::from(ctx.limits().max_storage_buffer_range),
            readback: if ctx.unified_memory() {
                Readback::Direct
            } else {
                Readback::Copy
            },
            timings: None,
        })
    }

    /// Caps the output bytes of one submission below the device's `maxStorageBufferRange`,
    /// so tests can exercise the split of a batch into several submissions.
    pub fn set_max_chunk_bytes(&mut self, bytes: u64) {
        self.max_chunk_bytes =
            bytes.clamp(16, u64::from(self.ctx.limits().max_storage_buffer_range));
    }

    /// Caps workgroups per dispatch below the device limit, so tests can exercise the split
    /// of a batch over several dispatches without huge buffers.
    pub fn set_max_groups_per_dispatch(&mut self, groups: u32) {
        self.kernel.max_groups = groups.clamp(1, self.ctx.limits().max_compute_work_group_count[0]);
    }

    /// Records this evaluator's stages into `timings` from now on (`upload`, `pipelines`,
    /// `eval`, with GPU times where the device has timestamps; see [`crate::gpu::timings`]);
    /// `None` stops.
    ///
    /// ```
    /// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
    /// # let line = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![glam::Vec4::W; 2], vec![])?;
    /// let timings = std::sync::Arc::new(vkcurves::Timings::new());
    /// let mut evaluator = vkcurves::Evaluator::new(&ctx)?;
    /// evaluator.set_timings(Some(timings.clone()));
    /// evaluator.evaluate(&[(&line, 100)], false)?;
    /// assert!(timings.stages().iter().any(|s| s.name == "eval"));
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    pub fn set_timings(&mut self, timings: Option<Arc<crate::Timings>>) {
        self.kernel.timings.clone_from(&timings);
        self.timings = timings;
    }

    /// How results reach the host.
    pub fn readback(&self) -> Readback {
        self.readback
    }

    /// How results reach the host: [`Readback::Direct`] where the device has unified memory
    /// (the default there), else [`Readback::Copy`]. Tests force `Copy` to cover both paths.
    pub fn set_readback(&mut self, readback: Readback) {
        // Direct needs host-visible device memory; Copy works everywhere.
        if readback == Readback::Copy || self.ctx.unified_memory() {
            self.readback = readback;
        }
    }

    /// Evaluates every curve at its own sample count. The result reads the GPU's output in
    /// place and, when dropped, leaves its buffer to the next evaluation. One storage-buffer range
    /// (`maxStorageBufferRange`, at least 128 MiB) bounds a submission's output, so larger
    /// batches are split into runs of whole curves, one submission each, all writing into
    /// one host-visible buffer that the result reads in place.
    pub fn evaluate(
        &self,
        curves: &[(&Curve, u32)],
        output: impl Into<EvalOutput>,
    ) -> Result<Samples<'c>, EvalError> {
        self.evaluate_items(&uniform_items(curves), output.into())
    }

    /// Evaluates every curve at the parameters given for it (e.g. at equal arc-length
    /// steps, [`crate::geometry::cpu::arclength`]), otherwise as [`Evaluator::evaluate`].
    pub fn evaluate_at(
        &self,
        curves: &[(&Curve, &[f32])],
        output: impl Into<EvalOutput>,
    ) -> Result<Samples<'c>, EvalError> {
        self.evaluate_items(&explicit_items(curves), output.into())
    }

    fn evaluate_items(
        &self,
        curves: &[Item<'_>],
        output: EvalOutput,
    ) -> Result<Samples<'c>, EvalError> {
        check_batch(curves, output)?;
        let _t = crate::gpu::timings::stage(self.timings.as_deref(), "upload");
        let stride = output.stride();
        let per_sample = stride as u64 * 16;
        let limit = self.max_chunk_bytes.min(u64::from(u32::MAX));
        let align = self
            .ctx
            .limits()
            .min_storage_buffer_offset_alignment
            .max(16);
        // Runs of whole curves, each within `limit` bytes, at aligned offsets.
        let mut chunks: Vec<(std::ops::Range<usize>, u64, u64)> = Vec::new();
        let mut first = Vec::with_capacity(curves.len());
        let mut offset = 0u64;
        let mut start = 0;
        while start < curves.len() {
            let mut end = start;
            let mut bytes = 0;
            while end < curves.len() {
                let b = u64::from(curves[end].n) * per_sample;
                if b > limit {
                    return Err(EvalError::TooLarge {
                        curve: end,
                        bytes: b,
                        limit,
                    });
                }
                if bytes + b > limit {
                    break;
                }
                first.push(((offset + bytes) / 16) as usize);
                bytes += b;
                end += 1;
            }
            chunks.push((start..end, offset, bytes));
            offset = (offset + bytes).next_multiple_of(align);
            start = end;
        }
        let total_bytes = chunks.last().map_or(0, |c| c.1 + c.2);
        // The spare buffer if it fits and is not wastefully large, else a new one.
        let spare = self
            .spare
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take_if(|b| b.size() >= total_bytes && b.size() / 4 <= total_bytes);
        let host = match spare {
            Some(b) => b,
            None => Buffer::new(
                self.ctx,
                "eval samples (host)",
                total_bytes,
                vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuToCpu,
            )?,
        };
        for (range, offset, bytes) in chunks {
            self.evaluate_chunk(&curves[range], output.spec(), &host, offset, bytes)?;
        }
        Ok(Samples {
            stride,
            first,
            counts: curves.iter().map(|item| item.n).collect(),
            params: params_of(curves),
            values: Values::Mapped(Pooled {
                buffer: Some(host),
                spare: Arc::clone(&self.spare),
            }),
        })
    }

    /// Evaluates `curves` into `bytes` bytes of `host` from `offset`.
    fn evaluate_chunk(
        &self,
        curves: &[Item<'_>],
        output: u32,
        host: &Buffer<'_>,
        offset: u64,
        bytes: u64,
    ) -> Result<(), EvalError> {
        let mut batch = GpuBatch::default();
        for item in curves {
            batch.push_curve(item.curve, item.n);
            if let Some(ts) = item.params {
                batch.push_params(ts);
                batch.explicit_params = true;
            }
        }
        let ctx = self.ctx;
        let inputs = KernelInputs::new(ctx, &self.kernel, &batch)?;
        let views = texel_views(&inputs, &batch)?;
        let device_side = match self.readback {
            Readback::Direct => None,
            Readback::Copy => Some(Buffer::new(
                ctx,
                "eval samples (device)",
                bytes,
                vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC,
                MemoryLocation::GpuOnly,
            )?),
        };
        let target = match &device_side {
            Some(b) => Resource::Storage {
                buffer: b,
                offset: 0,
                range: bytes,
            },
            None => Resource::Storage {
                buffer: host,
                offset,
                range: bytes,
            },
        };
        let set = self.kernel.bind(views, &inputs, output, target)?;
        crate::gpu::timings::submit(ctx, self.timings.as_deref(), ("eval", "eval"), |rec| {
            self.kernel
                .record(rec, &set, &inputs, output, EvalPush::default());
            match &device_side {
                Some(b) => {
                    rec.barrier(SHADER_WRITE, COPY_READ);
                    rec.span("readback");
                    rec.copy_buffer(b, host, offset, bytes);
                    rec.transfer_to_host();
                }
                None => rec.barrier(SHADER_WRITE, HOST_READ),
            }
        })?;
        Ok(())
    }
}

impl<'c> Evaluator<'c> {
    /// Uploads `curves` for evaluation into a buffer of yours with [`EvalInputs::record`]
    /// (one submission of yours: the batch's results must fit one storage-buffer range).
    pub fn upload<'e>(
        &'e self,
        curves: &[(&Curve, u32)],
        output: impl Into<EvalOutput>,
    ) -> Result<EvalInputs<'e, 'c>, EvalError> {
        let output = output.into();
        let items = uniform_items(curves);
        check_batch(&items, output)?;
        let stride = output.stride() as u64;
        let limit = u64::from(self.ctx.limits().max_storage_buffer_range);
        let mut batch = GpuBatch::default();
        let mut first = Vec::with_capacity(curves.len());
        let mut bytes = 0u64;
        for (i, &(curve, n)) in curves.iter().enumerate() {
            first.push(bytes);
            bytes += u64::from(n) * stride * 16;
            if bytes > limit {
                return Err(EvalError::TooLarge {
                    curve: i,
                    bytes,
                    limit,
                });
            }
            batch.push_curve(curve, n);
        }
        Ok(EvalInputs {
            evaluator: self,
            inputs: KernelInputs::new(self.ctx, &self.kernel, &batch)?,
            batch,
            output: output.spec(),
            first,
            bytes,
        })
    }
}

/// A batch uploaded for evaluation into a buffer of yours ([`Evaluator::upload`]).
///
/// ```
/// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// # let line = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![glam::Vec4::W; 2], vec![])?;
/// let evaluator = vkcurves::Evaluator::new(&ctx)?;
/// let inputs = evaluator.upload(&[(&line, 100)], true)?;
/// assert_eq!(inputs.output_bytes(), 100 * 3 * 16); // position, d1, d2 per sample
/// // Then, into your command buffer and buffer: `unsafe { inputs.record(cmd, buffer, 0) }`.
/// # Ok::<(), vkcurves::Error>(())
/// ```
pub struct EvalInputs<'e, 'c> {
    pub(super) evaluator: &'e Evaluator<'c>,
    pub(super) batch: GpuBatch,
    pub(super) inputs: KernelInputs<'c>,
    pub(super) output: u32,
    pub(super) first: Vec<u64>,
    pub(super) bytes: u64,
}

impl EvalInputs<'_, '_> {
    /// Bytes the results take: per sample a position (4 f32: x, y, z, w), followed, with
    /// derivatives, by the first and the second derivative, and with curvature by
    /// `(kappa, 0, 0, 0)` ([`EvalOutput`]); curves one after another in batch order.
    pub fn output_bytes(&self) -> u64 {
        self.bytes
    }

    /// Where curve `curve`'s first sample lies, bytes after the output's offset.
    pub fn curve_offset(&self, curve: usize) -> u64 {
        self.first[curve]
    }

    /// Records the evaluation into `cmd`, writing [`EvalInputs::output_bytes`] bytes of
    /// `buffer` from `offset`.
    ///
    /// Before: your earlier accesses to that range are ordered before `COMPUTE_SHADER` /
    /// `SHADER_STORAGE_WRITE`. After: the results are written at `COMPUTE_SHADER` with
    /// `SHADER_STORAGE_WRITE`; your barrier makes them visible to their reader (e.g.
    /// `HOST` / `HOST_READ` to map them after the fence, or a vertex shader).
    ///
    /// # Safety
    /// * `cmd` is a primary command buffer of the evaluator's device in the recording state,
    ///   outside any render pass, from a pool of a queue family with compute.
    /// * `buffer` has `STORAGE_BUFFER` usage, holds `offset + output_bytes()` bytes, and
    ///   `offset` is a multiple of `minStorageBufferOffsetAlignment`.
    /// * `self`, `buffer` and the returned [`crate::Recorded`] live until the commands have
    ///   executed (or `cmd` is reset or freed without being submitted).
    // Where a caller's raw handles enter (see `DrawInputs::record`); the unsafe calls are
    // into `vk`.
    #[allow(unsafe_code)]
    pub unsafe fn record(
        &self,
        cmd: vk::CommandBuffer,
        buffer: vk::Buffer,
        offset: u64,
    ) -> Result<crate::Recorded<'_>, VkError> {
        let e = self.evaluator;
        let views = texel_views(&self.inputs, &self.batch)?;
        // SAFETY: the caller's contract covers the buffer range and its lifetime.
        let output = unsafe { Resource::raw_storage(buffer, offset, self.bytes.max(16)) };
        let set = e.kernel.bind(views, &self.inputs, self.output, output)?;
        {
            // SAFETY: the caller's contract covers cmd and keeping self and the set (moved
            // into the result) alive until execution.
            let rec = unsafe { Recorder::from_raw(e.ctx, cmd) };
            e.kernel
                .record(&rec, &set, &self.inputs, self.output, EvalPush::default());
        }
        Ok(crate::Recorded::new(vec![set]))
    }
}
