//! Evaluating a batch of curves at many parameters: on the GPU with `glsl/eval.comp`, or on
//! the CPU with [`crate::cpu`]. Both return the same [`Samples`] layout; GPU results are read
//! in place from the memory the shader wrote, without a copy where the device allows it.

use crate::cpu::curve::{evaluate_samples, Eval};
use crate::curve::Curve;
use crate::limits::{MAX_BATCH_BYTES, MAX_SAMPLES};
use crate::packing::{GpuBatch, KindGroup, KINDS};
use crate::shader_types::{eval_spec, CurveDesc, EvalPush, ScheduleEntry, KIND_POLYLINE};
use crate::shaders::{self, Variant};
use crate::vk::command::scopes::{COPY_READ, HOST_READ, SHADER_WRITE};
use crate::vk::command::{submit_and_wait, Recorder};
use crate::vk::pipeline::{BindingKind, DescriptorSet, Pipeline, PipelineLayoutDesc, Resource};
use crate::vk::{Buffer, Context, VkError};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;
use std::sync::{Arc, Mutex, OnceLock};
use thiserror::Error;

/// Invocations per workgroup of `eval.comp` (its `local_size_x`), where the device allows.
const LOCAL_SIZE: u32 = 256;

/// Why a batch cannot be evaluated.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum EvalError {
    /// A curve's sample count is 0 or above [`MAX_SAMPLES`].
    #[error("curve {curve}: sample count must be 1 to {MAX_SAMPLES}, got {got}")]
    SampleCount {
        /// The curve's index in the batch.
        curve: usize,
        /// Its sample count.
        got: u32,
    },
    /// The batch has no curves.
    #[error("nothing to evaluate: the batch has no curves")]
    Empty,
    /// The results would exceed [`MAX_BATCH_BYTES`].
    #[error(
        "the batch has {samples} samples, {bytes} bytes of results; the limit is \
         {MAX_BATCH_BYTES} bytes: evaluate fewer curves or fewer samples at a time"
    )]
    BatchTooLarge {
        /// Samples in the batch.
        samples: u64,
        /// Bytes of results they make.
        bytes: u64,
    },
    /// The host could not hold the results.
    #[error("could not allocate {bytes} bytes of host memory for the results")]
    HostMemory {
        /// Bytes asked for.
        bytes: u64,
    },
    /// One curve's results exceed what one buffer binding may hold on this device.
    #[error(
        "curve {curve} needs {bytes} bytes of output, more than this device allows in one \
         buffer ({limit} bytes): evaluate it at fewer samples"
    )]
    TooLarge {
        /// The curve's index in the batch.
        curve: usize,
        /// Bytes of its results.
        bytes: u64,
        /// The most one binding may hold (`maxStorageBufferRange`, below 4 GiB).
        limit: u64,
    },
    /// A Vulkan failure.
    #[error(transparent)]
    Vulkan(#[from] VkError),
}

/// Where evaluation results live: a vector (CPU backend) or the mapped GPU buffer the
/// shader wrote (or the staging copy, on devices without unified memory).
enum Values<'c> {
    Host(Vec<Vec4>),
    Mapped(Pooled<'c>),
}

/// The evaluator's spare output buffer: a result hands its buffer back when dropped, so the
/// next evaluation writes memory that is already mapped and faulted in (on lavapipe, fresh
/// memory costs a page fault and a zero-fill per 4 KiB, several ms per 16 MiB).
type Spare<'c> = Arc<Mutex<Option<Buffer<'c>>>>;

/// A mapped buffer that returns to its [`Spare`] slot on drop.
struct Pooled<'c> {
    buffer: Option<Buffer<'c>>,
    spare: Spare<'c>,
}

impl Drop for Pooled<'_> {
    fn drop(&mut self) {
        let mut slot = self.spare.lock().unwrap_or_else(|e| e.into_inner());
        // Keep the larger of the two.
        if slot.as_ref().map_or(0, Buffer::size) < self.buffer.as_ref().map_or(0, Buffer::size) {
            *slot = self.buffer.take();
        }
    }
}

/// Evaluation results: per curve, per sample, the position and (if asked) derivatives.
pub struct Samples<'c> {
    stride: usize,
    /// Per curve, the index of its first value in [`Samples::values`].
    first: Vec<usize>,
    counts: Vec<u32>,
    /// Per curve, its explicit sample parameters (a batch evaluated at given parameters).
    params: Option<Vec<Vec<f32>>>,
    values: Values<'c>,
}

impl<'s> Samples<'s> {
    /// The batch evaluated on the CPU with the f32 reference (`vkcurves::cpu`): the same
    /// operations as the shader, so on lavapipe the same bits as [`Evaluator::evaluate`].
    ///
    /// ```
    /// # use vkcurves::{Curve, CurveKind, Samples};
    /// let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// let quadratic = Curve::new(CurveKind::Quadratic, vec![p(0.0, 0.0), p(1.0, 2.0), p(2.0, 0.0)], vec![])?;
    /// let samples = Samples::cpu(&[(&quadratic, 3)], false)?;
    /// assert_eq!(samples.curve(0)[1], p(1.0, 1.0));
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    /// (The result borrows nothing; its lifetime is free so that it can stand where a GPU
    /// result does.)
    pub fn cpu<'c>(curves: &[(&Curve, u32)], derivatives: bool) -> Result<Samples<'c>, EvalError> {
        evaluate_cpu(curves, derivatives)
    }

    /// [`Samples::cpu`] at the given parameters of each curve (as [`Evaluator::evaluate_at`]).
    pub fn cpu_at<'c>(
        curves: &[(&Curve, &[f32])],
        derivatives: bool,
    ) -> Result<Samples<'c>, EvalError> {
        evaluate_cpu_at(curves, derivatives)
    }

    /// Curves in the batch.
    pub fn curve_count(&self) -> usize {
        self.counts.len()
    }

    /// Samples of curve `curve`.
    pub fn sample_count(&self, curve: usize) -> u32 {
        self.counts[curve]
    }

    /// Whether each sample holds the first and second derivatives besides the position.
    pub fn has_derivatives(&self) -> bool {
        self.stride == 3
    }

    /// The parameter `t` of sample `i` of `curve`: the given one, or `i / (n - 1)`.
    pub fn param(&self, curve: usize, i: u32) -> f32 {
        match &self.params {
            Some(p) => p[curve][i as usize],
            None => crate::cpu::curve::sample_param(i, self.counts[curve]),
        }
    }

    /// Every value, without a copy: per sample its position, then (with derivatives) the first
    /// and second derivative. Curves follow each other in batch order, possibly with unused
    /// values between them where a device aligns buffer ranges; [`Samples::curve`] gives one
    /// curve's values alone.
    pub fn values(&self) -> &[Vec4] {
        match &self.values {
            Values::Host(v) => v,
            // A reused buffer may be larger than this batch needs: end at its last value.
            Values::Mapped(b) => {
                let used = self.first.last().map_or(0, |&f| {
                    f + *self.counts.last().unwrap() as usize * self.stride
                });
                &b.buffer.as_ref().expect("taken only on drop").mapped_as()[..used]
            }
        }
    }

    /// The values of `curve`: `sample_count * (1 or 3)` of them.
    pub fn curve(&self, curve: usize) -> &[Vec4] {
        let at = self.first[curve];
        &self.values()[at..at + self.counts[curve] as usize * self.stride]
    }

    /// Sample `i` of `curve`; derivatives are zero unless the batch was evaluated with them.
    pub fn get(&self, curve: usize, i: u32) -> Eval<Vec4> {
        let v = &self.curve(curve)[i as usize * self.stride..];
        if self.stride == 3 {
            Eval {
                p: v[0],
                d1: v[1],
                d2: v[2],
            }
        } else {
            Eval {
                p: v[0],
                d1: Vec4::ZERO,
                d2: Vec4::ZERO,
            }
        }
    }
}

impl PartialEq for Samples<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.stride == other.stride
            && self.counts == other.counts
            && (0..self.curve_count()).all(|c| self.curve(c) == other.curve(c))
    }
}

impl std::fmt::Debug for Samples<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Samples")
            .field("stride", &self.stride)
            .field("counts", &self.counts)
            .finish_non_exhaustive()
    }
}

/// One curve of a batch: its sample count, and its parameters if they are explicit.
#[derive(Clone, Copy)]
struct Item<'a> {
    curve: &'a Curve,
    n: u32,
    params: Option<&'a [f32]>,
}

fn uniform_items<'a>(curves: &[(&'a Curve, u32)]) -> Vec<Item<'a>> {
    curves
        .iter()
        .map(|&(curve, n)| Item {
            curve,
            n,
            params: None,
        })
        .collect()
}

fn explicit_items<'a>(curves: &[(&'a Curve, &'a [f32])]) -> Vec<Item<'a>> {
    curves
        .iter()
        .map(|&(curve, params)| Item {
            curve,
            // Out-of-range lengths are refused by check_batch.
            n: u32::try_from(params.len()).unwrap_or(u32::MAX),
            params: Some(params),
        })
        .collect()
}

fn check_batch(items: &[Item<'_>], derivatives: bool) -> Result<(), EvalError> {
    if items.is_empty() {
        return Err(EvalError::Empty);
    }
    for (i, item) in items.iter().enumerate() {
        if !crate::limits::samples_allowed(i64::from(item.n)) {
            return Err(EvalError::SampleCount {
                curve: i,
                got: item.n,
            });
        }
    }
    let samples: u64 = items.iter().map(|item| u64::from(item.n)).sum();
    let bytes = samples * if derivatives { 48 } else { 16 };
    if bytes > MAX_BATCH_BYTES {
        return Err(EvalError::BatchTooLarge { samples, bytes });
    }
    Ok(())
}

/// Evaluates the batch on the CPU with the f32 reference. (The result borrows nothing; the
/// lifetime is free so that it can stand where a GPU result does.)
pub fn evaluate_cpu<'c>(
    curves: &[(&Curve, u32)],
    derivatives: bool,
) -> Result<Samples<'c>, EvalError> {
    evaluate_cpu_items(&uniform_items(curves), derivatives)
}

/// [`evaluate_cpu`] at the given parameters of each curve (as [`Evaluator::evaluate_at`]).
pub fn evaluate_cpu_at<'c>(
    curves: &[(&Curve, &[f32])],
    derivatives: bool,
) -> Result<Samples<'c>, EvalError> {
    evaluate_cpu_items(&explicit_items(curves), derivatives)
}

fn evaluate_cpu_items<'c>(items: &[Item<'_>], derivatives: bool) -> Result<Samples<'c>, EvalError> {
    check_batch(items, derivatives)?;
    let stride = if derivatives { 3 } else { 1 };
    let total: usize = items.iter().map(|item| item.n as usize).sum();
    let mut data = Vec::new();
    data.try_reserve_exact(total * stride)
        .map_err(|_| EvalError::HostMemory {
            bytes: (total * stride * 16) as u64,
        })?;
    let mut first = Vec::with_capacity(items.len());
    for item in items {
        first.push(data.len());
        let mut push = |e: Eval<Vec4>| {
            data.push(e.p);
            if derivatives {
                data.push(e.d1);
                data.push(e.d2);
            }
        };
        match item.params {
            None => evaluate_samples(item.curve, item.n).for_each(|(_, e)| push(e)),
            Some(ts) => ts
                .iter()
                .for_each(|&t| push(crate::cpu::curve::evaluate(item.curve, t))),
        }
    }
    Ok(Samples {
        stride,
        first,
        counts: items.iter().map(|item| item.n).collect(),
        params: params_of(items),
        values: Values::Host(data),
    })
}

/// The explicit parameters of a batch, if it has them.
fn params_of(items: &[Item<'_>]) -> Option<Vec<Vec<f32>>> {
    items
        .iter()
        .map(|item| item.params.map(<[f32]>::to_vec))
        .collect()
}

/// How results reach host memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Readback {
    /// The shader writes into host-visible memory the caller reads in place (devices with
    /// [`Context::unified_memory`], like lavapipe).
    Direct,
    /// The shader writes device-local memory, copied into a host buffer afterwards.
    Copy,
}

/// `eval.comp` with its pipelines (one per kind and output, made at first use), shared by
/// [`Evaluator`] and the renderer's compute pass.
pub(crate) struct EvalKernel<'c> {
    ctx: &'c Context,
    variant: Variant,
    local_size: u32,
    max_groups: u32,
    /// Per kind, output, samples per invocation (1 or 4) and explicit parameters.
    pipelines: [[[[OnceLock<Pipeline<'c>>; 2]; 2]; 3]; KINDS],
}

/// Samples per invocation of `eval.comp` for batches whose curves average at least
/// `LONG_CURVE` samples; 1 otherwise (a tile of a short curve would be mostly idle).
const PER_INVOCATION_LONG: u32 = 4;
const LONG_CURVE: u64 = 1024;

/// The buffers `eval.comp` reads, for one packed batch.
pub(crate) struct KernelInputs<'c> {
    points: Buffer<'c>,
    curves: Buffer<'c>,
    schedule: Buffer<'c>,
    tiles: usize,
    groups: Vec<KindGroup>,
    per_invocation: u32,
    explicit_params: bool,
}

impl<'c> KernelInputs<'c> {
    /// The inputs for `batch`, tiled for `kernel`.
    pub(crate) fn new(
        ctx: &'c Context,
        kernel: &EvalKernel<'_>,
        batch: &GpuBatch,
    ) -> Result<Self, VkError> {
        let usage = vk::BufferUsageFlags::UNIFORM_TEXEL_BUFFER;
        let long = batch.total_samples >= LONG_CURVE * batch.descs.len() as u64;
        let per_invocation = if long { PER_INVOCATION_LONG } else { 1 };
        let schedule = batch.schedule(kernel.local_size * per_invocation);
        let no_curve = [CurveDesc::default()];
        let descs: &[CurveDesc] = if batch.descs.is_empty() {
            &no_curve
        } else {
            &batch.descs
        };
        // A texel view may not be empty: a batch without points still binds one.
        let points: &[Vec4] = if batch.points.is_empty() {
            &[Vec4::ZERO]
        } else {
            &batch.points
        };
        Ok(KernelInputs {
            points: Buffer::with_data(ctx, "eval points", usage, points)?,
            curves: Buffer::with_data(ctx, "eval curves", usage, descs)?,
            schedule: Buffer::with_data(ctx, "eval schedule", usage, &schedule.entries)?,
            tiles: schedule.entries.len(),
            groups: schedule.groups,
            per_invocation,
            explicit_params: batch.explicit_params,
        })
    }
}

/// Texel views of [`KernelInputs`]: points (RGBA32F), curves (RGBA32UI), schedule (RG32UI).
pub(crate) fn texel_views<'a>(
    inputs: &'a KernelInputs<'_>,
    batch: &GpuBatch,
) -> Result<[crate::vk::buffer::TexelView<'a>; 3], VkError> {
    let points = (batch.points.len().max(1) * 16) as u64;
    // Empty views are invalid: a batch without curves (a scene built in code) binds one.
    let curves = (batch.descs.len().max(1) * std::mem::size_of::<CurveDesc>()) as u64;
    let schedule = (inputs.tiles.max(1) * std::mem::size_of::<ScheduleEntry>()) as u64;
    Ok([
        inputs
            .points
            .texel_view(vk::Format::R32G32B32A32_SFLOAT, 0, points)?,
        inputs
            .curves
            .texel_view(vk::Format::R32G32B32A32_UINT, 0, curves)?,
        inputs
            .schedule
            .texel_view(vk::Format::R32G32_UINT, 0, schedule)?,
    ])
}

impl<'c> EvalKernel<'c> {
    pub(crate) fn new(ctx: &'c Context, variant: Variant) -> Self {
        let l = ctx.limits();
        EvalKernel {
            ctx,
            variant,
            local_size: LOCAL_SIZE
                .min(l.max_compute_work_group_size[0])
                .min(l.max_compute_work_group_invocations),
            max_groups: l.max_compute_work_group_count[0],
            pipelines: Default::default(),
        }
    }

    fn layout_desc() -> PipelineLayoutDesc<'static> {
        PipelineLayoutDesc {
            bindings: &[
                BindingKind::UniformTexelBuffer,
                BindingKind::UniformTexelBuffer,
                BindingKind::UniformTexelBuffer,
                BindingKind::StorageBuffer,
            ],
            stages: vk::ShaderStageFlags::COMPUTE,
            push_constant_size: std::mem::size_of::<EvalPush>() as u32,
        }
    }

    /// The pipeline for `kind` writing `output` (an `eval_spec::OUTPUT_*`) with the
    /// invocation layout and parameter source of `inputs`, made at first use.
    fn pipeline(
        &self,
        kind: u32,
        output: u32,
        inputs: &KernelInputs<'_>,
    ) -> Result<&Pipeline<'c>, VkError> {
        let per = inputs.per_invocation;
        let explicit = inputs.explicit_params;
        let cell = &self.pipelines[kind as usize][output as usize][usize::from(per > 1)]
            [usize::from(explicit)];
        if let Some(p) = cell.get() {
            return Ok(p);
        }
        let p = Pipeline::compute(
            self.ctx,
            shaders::spirv_for_kind("eval.comp", self.variant, kind),
            &[
                (eval_spec::LOCAL_SIZE, self.local_size),
                (eval_spec::KIND, kind),
                (eval_spec::OUTPUT, output),
                (eval_spec::PER_INVOCATION, per),
                (eval_spec::EXPLICIT_T, u32::from(explicit)),
            ],
            &Self::layout_desc(),
        )?;
        // Another thread may have made it meanwhile; either is fine.
        let _ = cell.set(p);
        Ok(cell.get().expect("set above"))
    }

    /// Makes the pipelines `inputs` need, so that recording cannot fail.
    fn prepare(&self, inputs: &KernelInputs<'_>, output: u32) -> Result<(), VkError> {
        for g in &inputs.groups {
            self.pipeline(g.kind, output, inputs)?;
        }
        Ok(())
    }

    /// A descriptor set for the kernel: `inputs` (through `views`) and `output` as the
    /// samples buffer, for the pipelines `inputs` need with `output_mode` (made here if
    /// needed; all share one set layout, so the first group's will do).
    pub(crate) fn bind<'r>(
        &self,
        views: [crate::vk::buffer::TexelView<'r>; 3],
        inputs: &KernelInputs<'_>,
        output_mode: u32,
        output: Resource<'r>,
    ) -> Result<DescriptorSet<'r>, VkError>
    where
        'c: 'r,
    {
        self.prepare(inputs, output_mode)?;
        let kind = inputs.groups.first().map_or(KIND_POLYLINE, |g| g.kind);
        let [points, curves, schedule] = views;
        self.pipeline(kind, output_mode, inputs)?.bind(vec![
            Resource::Texel(points),
            Resource::Texel(curves),
            Resource::Texel(schedule),
            output,
        ])
    }

    /// Records one dispatch per kind group (split at the device's workgroup-count limit),
    /// with barriers between them. `set` must come from [`EvalKernel::bind`] for `inputs`.
    pub(crate) fn record<'a>(
        &'a self,
        rec: &Recorder<'a>,
        set: &'a DescriptorSet<'_>,
        inputs: &KernelInputs<'_>,
        output: u32,
        push: EvalPush,
    ) {
        let mut first = true;
        for g in &inputs.groups {
            let pipeline = self
                .pipeline(g.kind, output, inputs)
                .expect("EvalKernel::bind made it");
            rec.bind(pipeline, set);
            let mut done = 0;
            while done < g.tiles {
                let n = self.max_groups.min(g.tiles - done);
                if !first {
                    // Dispatches write disjoint ranges, but validation tracks whole bindings.
                    rec.barrier(SHADER_WRITE, SHADER_WRITE);
                }
                first = false;
                rec.push_constants(
                    pipeline,
                    &EvalPush {
                        tile_base: g.first + done,
                        ..push
                    },
                );
                rec.dispatch(n, 1);
                done += n;
            }
        }
    }
}

/// Runs `glsl/eval.comp`. Reusable: create once, evaluate many batches.
pub struct Evaluator<'c> {
    ctx: &'c Context,
    kernel: EvalKernel<'c>,
    spare: Spare<'c>,
    max_chunk_bytes: u64,
    readback: Readback,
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
        derivatives: bool,
    ) -> Result<Samples<'c>, EvalError> {
        self.evaluate_items(&uniform_items(curves), derivatives)
    }

    /// Evaluates every curve at the parameters given for it (e.g. at equal arc-length
    /// steps, [`crate::cpu::arclength`]), otherwise as [`Evaluator::evaluate`].
    pub fn evaluate_at(
        &self,
        curves: &[(&Curve, &[f32])],
        derivatives: bool,
    ) -> Result<Samples<'c>, EvalError> {
        self.evaluate_items(&explicit_items(curves), derivatives)
    }

    fn evaluate_items(
        &self,
        curves: &[Item<'_>],
        derivatives: bool,
    ) -> Result<Samples<'c>, EvalError> {
        check_batch(curves, derivatives)?;
        let stride = if derivatives { 3 } else { 1 };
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
        let output = if derivatives {
            eval_spec::OUTPUT_DERIVATIVES
        } else {
            eval_spec::OUTPUT_POSITIONS
        };
        for (range, offset, bytes) in chunks {
            self.evaluate_chunk(&curves[range], output, &host, offset, bytes)?;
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
        submit_and_wait(ctx, |rec| {
            self.kernel
                .record(rec, &set, &inputs, output, EvalPush::default());
            match &device_side {
                Some(b) => {
                    rec.barrier(SHADER_WRITE, COPY_READ);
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
        derivatives: bool,
    ) -> Result<EvalInputs<'e, 'c>, EvalError> {
        let items = uniform_items(curves);
        check_batch(&items, derivatives)?;
        let stride: u64 = if derivatives { 3 } else { 1 };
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
            output: if derivatives {
                eval_spec::OUTPUT_DERIVATIVES
            } else {
                eval_spec::OUTPUT_POSITIONS
            },
            first,
            bytes,
        })
    }
}

/// A batch uploaded for evaluation into a buffer of yours ([`Evaluator::upload`]).
pub struct EvalInputs<'e, 'c> {
    evaluator: &'e Evaluator<'c>,
    batch: GpuBatch,
    inputs: KernelInputs<'c>,
    output: u32,
    first: Vec<u64>,
    bytes: u64,
}

impl EvalInputs<'_, '_> {
    /// Bytes the results take: per sample a position (4 f32: x, y, z, w), followed, with
    /// derivatives, by the first and the second derivative; curves one after another in
    /// batch order.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::schedule::workgroup_samples;
    use crate::packing::{pack, Schedule};
    use crate::CurveKind;

    #[test]
    fn packing_offsets() {
        let p = |n: usize| (0..n).map(|i| Vec4::splat(i as f32)).collect::<Vec<_>>();
        let cubic = Curve::new(CurveKind::Cubic, p(4), vec![]).unwrap();
        let herm = Curve::new(CurveKind::Hermite, p(3), p(3)).unwrap();
        let batch = pack([(&cubic, 5), (&herm, 7), (&cubic, 1)]);
        assert_eq!(batch.points.len(), 4 + 6 + 4);
        assert_eq!(batch.total_samples, 13);
        let d = &batch.descs;
        assert_eq!(
            (d[0].first_point, d[0].first_sample, d[0].segments),
            (0, 0, 1)
        );
        assert_eq!(
            (d[1].first_point, d[1].first_velocity, d[1].segments),
            (4, 7, 2)
        );
        assert_eq!(
            (d[1].first_sample, d[2].first_sample, d[2].first_point),
            (5, 12, 10)
        );
    }

    #[test]
    fn bad_batches() {
        let c = Curve::new(CurveKind::Line, vec![Vec4::ZERO, Vec4::ONE], vec![]).unwrap();
        assert!(matches!(evaluate_cpu(&[], false), Err(EvalError::Empty)));
        assert!(matches!(
            evaluate_cpu(&[(&c, 0)], false),
            Err(EvalError::SampleCount { curve: 0, got: 0 })
        ));
        assert!(evaluate_cpu(&[(&c, MAX_SAMPLES + 1)], false).is_err());
        // 4,097 curves at 2^20 positions: 64 GiB + 16 MiB, refused before allocating.
        let many = vec![(&c, MAX_SAMPLES); 4097];
        assert!(matches!(
            evaluate_cpu(&many, false),
            Err(EvalError::BatchTooLarge { .. })
        ));
        let s = evaluate_cpu(&[(&c, 3)], true).unwrap();
        assert_eq!(s.get(0, 1).p, Vec4::splat(0.5));
        assert_eq!(s.get(0, 1).d1, Vec4::ONE);
    }

    /// How many times eval.comp writes each output sample of `packed` when dispatched over
    /// `schedule` with `local_size` invocations of `per` samples (the CPU mirror of its
    /// lookup, [`crate::cpu::schedule`]).
    fn writes_per_sample(
        packed: &GpuBatch,
        schedule: &Schedule,
        local_size: u32,
        per: u32,
    ) -> Vec<u32> {
        let mut writes = vec![0u32; packed.total_samples as usize];
        for g in &schedule.groups {
            for entry in &schedule.entries[g.first as usize..(g.first + g.tiles) as usize] {
                let desc = &packed.descs[entry.curve as usize];
                // Each group's pipeline runs its kind's code only.
                assert_eq!(desc.kind, g.kind, "{entry:?}");
                let samples =
                    workgroup_samples(entry.first_sample, desc.sample_count, local_size, per);
                for i in samples {
                    // eval.comp's `at`.
                    writes[(desc.first_sample + i) as usize] += 1;
                }
            }
        }
        writes
    }

    /// Every sample of every curve is written exactly once, for the tile sizes KernelInputs
    /// uses (local size times samples per invocation) and others; a schedule tiled with the
    /// wrong size leaves gaps or writes twice, and is caught.
    #[test]
    fn schedule_writes_every_sample_once() {
        use crate::cpu::testing::{random_curve, Rng};
        let mut rng = Rng::new(11);
        let mut curves = Vec::new();
        for _ in 0..40 {
            let kind = CurveKind::ALL[(rng.next_u64() % CurveKind::ALL.len() as u64) as usize];
            let n = match rng.next_u64() % 4 {
                0 => 1,
                1 => 1 + (rng.next_u64() % 8) as u32,
                2 => 255 + (rng.next_u64() % 3) as u32,
                _ => 1 + (rng.next_u64() % 5000) as u32,
            };
            curves.push((random_curve(&mut rng, kind, 3), n));
        }
        let packed = pack(curves.iter().map(|(c, n)| (c, *n)));
        for local_size in [1, 7, 64, LOCAL_SIZE] {
            for per in [1, PER_INVOCATION_LONG] {
                let tile = local_size * per;
                let writes = writes_per_sample(&packed, &packed.schedule(tile), local_size, per);
                let wrong: Vec<_> = writes.iter().enumerate().filter(|(_, &w)| w != 1).collect();
                assert!(
                    wrong.is_empty(),
                    "tile {local_size} x {per}: (sample, writes) {wrong:?}"
                );
                // Negative controls: tiles one sample too long leave gaps; too short, overlaps.
                let gaps = writes_per_sample(&packed, &packed.schedule(tile + 1), local_size, per);
                assert!(gaps.contains(&0), "tile {local_size} x {per} + 1");
                if tile > 1 {
                    let twice =
                        writes_per_sample(&packed, &packed.schedule(tile - 1), local_size, per);
                    assert!(twice.contains(&2), "tile {local_size} x {per} - 1");
                }
            }
        }
    }

    #[test]
    fn schedule_tiles_by_kind_in_order() {
        let p = |n: usize| (0..n).map(|i| Vec4::splat(i as f32)).collect::<Vec<_>>();
        let cubic = Curve::new(CurveKind::Cubic, p(4), vec![]).unwrap();
        let line = Curve::new(CurveKind::Line, p(2), vec![]).unwrap();
        let batch = pack([(&cubic, 5), (&line, 7), (&cubic, 3), (&line, 1)]);
        let s = batch.schedule(4);
        let e = |first_sample, curve| ScheduleEntry {
            first_sample,
            curve,
        };
        // Lines (kind 0) first: curve 1 in tiles of 4 samples, then curve 3; then cubics.
        assert_eq!(
            s.entries,
            vec![e(0, 1), e(4, 1), e(0, 3), e(0, 0), e(4, 0), e(0, 2)]
        );
        assert_eq!(
            s.groups,
            vec![
                KindGroup {
                    kind: 0,
                    first: 0,
                    tiles: 3
                },
                KindGroup {
                    kind: 2,
                    first: 3,
                    tiles: 3
                },
            ]
        );
    }
}
