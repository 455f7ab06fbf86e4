//! `glsl/eval.comp`: its pipelines (one per `PipelineKey`, made at first use), the
//! buffers it reads, and the recording of its dispatches, shared by the [`Evaluator`] and
//! the renderer's compute pass.

use super::*;

/// Invocations per workgroup of `eval.comp` (its `local_size_x`), where the device allows.
pub(super) const LOCAL_SIZE: u32 = 256;

/// What one `eval.comp` pipeline is specialized for: its specialization constants besides
/// the local size, which is fixed per device.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PipelineKey {
    /// The GPU kind id (`KIND`), a curve kind's or `KIND_POLYLINE`.
    pub kind: u32,
    /// What it writes (`OUTPUT`: an `eval_spec::OUTPUT_*`).
    pub output: u32,
    /// Samples per invocation (`PER_INVOCATION`): 1 or [`PER_INVOCATION_LONG`].
    pub per_invocation: u32,
    /// Parameters from a buffer rather than uniform (`EXPLICIT_T`).
    pub explicit_params: bool,
}

impl PipelineKey {
    /// Outputs `eval.comp` knows (positions, derivatives, stroke samples, curvature).
    pub(super) const OUTPUTS: usize = 4;
    /// Every key there can be.
    pub(super) const COUNT: usize = KINDS * Self::OUTPUTS * 2 * 2;

    /// The key's slot in [`EvalKernel`]'s table.
    pub(super) fn index(self) -> usize {
        debug_assert!((self.kind as usize) < KINDS && (self.output as usize) < Self::OUTPUTS);
        let per = usize::from(self.per_invocation > 1);
        ((self.kind as usize * Self::OUTPUTS + self.output as usize) * 2 + per) * 2
            + usize::from(self.explicit_params)
    }
}

/// `eval.comp` with its pipelines (one per kind and output, made at first use), shared by
/// [`Evaluator`] and the renderer's compute pass.
pub(crate) struct EvalKernel<'c> {
    pub(super) ctx: &'c Context,
    pub(super) variant: Variant,
    pub(super) local_size: u32,
    pub(super) max_groups: u32,
    /// Per kind, output, samples per invocation (1 or 4) and explicit parameters.
    pub(super) pipelines: [OnceLock<Pipeline<'c>>; PipelineKey::COUNT],
    /// Where pipeline compilation is timed (the renderer's or evaluator's timings).
    pub(crate) timings: Option<std::sync::Arc<crate::Timings>>,
}

/// Samples per invocation of `eval.comp` for batches whose curves average at least
/// `LONG_CURVE` samples; 1 otherwise (a tile of a short curve would be mostly idle).
pub(super) const PER_INVOCATION_LONG: u32 = 4;
pub(super) const LONG_CURVE: u64 = 1024;

/// The buffers `eval.comp` reads, for one packed batch.
pub(crate) struct KernelInputs<'c> {
    pub(super) points: Buffer<'c>,
    pub(super) curves: Buffer<'c>,
    pub(super) schedule: Buffer<'c>,
    /// The schedule's entries, kept to find a run of curves' tiles ([`EvalKernel::record_curves`]).
    pub(super) entries: Vec<ScheduleEntry>,
    pub(super) tiles: usize,
    pub(super) groups: Vec<KindGroup>,
    pub(super) per_invocation: u32,
    pub(super) explicit_params: bool,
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
            entries: schedule.entries,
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
) -> Result<[crate::gpu::vk::buffer::TexelView<'a>; 3], VkError> {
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
            pipelines: std::array::from_fn(|_| OnceLock::new()),
            timings: None,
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
        let key = PipelineKey {
            kind,
            output,
            per_invocation: per,
            explicit_params: explicit,
        };
        let cell = &self.pipelines[key.index()];
        if let Some(p) = cell.get() {
            return Ok(p);
        }
        let _t = crate::gpu::timings::stage(self.timings.as_deref(), "pipelines");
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
        views: [crate::gpu::vk::buffer::TexelView<'r>; 3],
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
        self.record_curves(rec, set, inputs, output, push, 0..u32::MAX);
    }

    /// [`EvalKernel::record`] for the curves in `curves` only (indices into the batch): a
    /// chunk of a batch whose output is bound from `push.sample_base`. Within a kind group the
    /// schedule lists curves in order, so a run of curves is a run of its tiles.
    pub(crate) fn record_curves<'a>(
        &'a self,
        rec: &Recorder<'a>,
        set: &'a DescriptorSet<'_>,
        inputs: &KernelInputs<'_>,
        output: u32,
        push: EvalPush,
        curves: std::ops::Range<u32>,
    ) {
        let mut first = true;
        for g in &inputs.groups {
            let tiles = &inputs.entries[g.first as usize..(g.first + g.tiles) as usize];
            let lo = tiles.partition_point(|e| e.curve < curves.start) as u32;
            let hi = tiles.partition_point(|e| e.curve < curves.end) as u32;
            if lo == hi {
                continue;
            }
            let pipeline = self
                .pipeline(g.kind, output, inputs)
                .expect("EvalKernel::bind made it");
            rec.bind(pipeline, set);
            let mut done = lo;
            while done < hi {
                let n = self.max_groups.min(hi - done);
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
