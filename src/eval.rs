//! Evaluating a batch of curves at many parameters: on the GPU with `glsl/eval.comp`, or on
//! the CPU with [`crate::cpu`]. Both return the same [`Samples`] layout.

use crate::cpu::curve::{evaluate_samples, Eval};
use crate::curve::{Curve, CurveKind};
use crate::shader_types::{CurveDesc, EvalPush};
use crate::shaders::{self, Variant};
use crate::vk::command::submit_and_wait;
use crate::vk::pipeline::{Interface, Pipeline};
use crate::vk::{Buffer, Context, VkError};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;
use thiserror::Error;

/// Most samples one curve may be evaluated at.
pub const MAX_SAMPLES: u32 = 1 << 20;

/// Invocations per workgroup of `eval.comp` (its `local_size_x`).
const LOCAL_SIZE: u32 = 64;

#[derive(Debug, Error)]
pub enum EvalError {
    #[error("curve {curve}: sample count must be 1 to {MAX_SAMPLES}, got {got}")]
    SampleCount { curve: usize, got: u32 },
    #[error("nothing to evaluate: the batch has no curves")]
    Empty,
    #[error(
        "curve {curve} needs {bytes} bytes of output, more than this device allows in one \
         buffer ({limit} bytes): evaluate it at fewer samples"
    )]
    TooLarge {
        curve: usize,
        bytes: u64,
        limit: u64,
    },
    #[error(transparent)]
    Vulkan(#[from] VkError),
}

/// The shader-side layout of a batch: every curve's points (and velocities) in one array and
/// one [`CurveDesc`] per curve with running sample offsets.
#[derive(Clone, Debug, Default)]
pub struct Packed {
    pub points: Vec<Vec4>,
    pub descs: Vec<CurveDesc>,
    pub total_samples: u64,
}

impl Packed {
    /// Appends `curve`'s points (then its velocities) and its desc, and returns the desc so a
    /// caller can fill in the rendering fields.
    pub fn push_curve(&mut self, curve: &Curve, samples: u32) -> &mut CurveDesc {
        let first_point = self.points.len() as u32;
        self.points.extend_from_slice(curve.points());
        let first_velocity = self.points.len() as u32;
        self.points.extend_from_slice(curve.velocities());
        self.push_desc(CurveDesc {
            kind: curve.kind().gpu_id(),
            first_point,
            segments: curve.segments(),
            first_velocity: if curve.kind() == CurveKind::Hermite {
                first_velocity
            } else {
                0
            },
            sample_count: samples,
            ..CurveDesc::default()
        })
    }

    /// Appends `points` and a desc drawing them (its `first_point` is set here).
    pub fn push_points(&mut self, points: &[Vec4], desc: CurveDesc) -> &mut CurveDesc {
        let first_point = self.points.len() as u32;
        self.points.extend_from_slice(points);
        self.push_desc(CurveDesc {
            first_point,
            ..desc
        })
    }

    fn push_desc(&mut self, desc: CurveDesc) -> &mut CurveDesc {
        let first_sample = self.total_samples as u32;
        self.total_samples += u64::from(desc.sample_count);
        self.descs.push(CurveDesc {
            first_sample,
            ..desc
        });
        self.descs.last_mut().unwrap()
    }
}

/// Packs `(curve, sample count)` pairs. Rendering fields of the descs are left zero.
pub fn pack<'a>(curves: impl IntoIterator<Item = (&'a Curve, u32)>) -> Packed {
    let mut out = Packed::default();
    for (curve, samples) in curves {
        out.push_curve(curve, samples);
    }
    out
}

/// Evaluation results: per curve, per sample, the position and (if asked) derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    stride: usize,
    first: Vec<usize>,
    counts: Vec<u32>,
    data: Vec<Vec4>,
}

impl Samples {
    pub fn curve_count(&self) -> usize {
        self.counts.len()
    }

    pub fn sample_count(&self, curve: usize) -> u32 {
        self.counts[curve]
    }

    pub fn has_derivatives(&self) -> bool {
        self.stride == 3
    }

    /// Sample `i` of `curve`; derivatives are zero unless the batch was evaluated with them.
    pub fn get(&self, curve: usize, i: u32) -> Eval<Vec4> {
        let at = (self.first[curve] + i as usize) * self.stride;
        if self.stride == 3 {
            Eval {
                p: self.data[at],
                d1: self.data[at + 1],
                d2: self.data[at + 2],
            }
        } else {
            Eval {
                p: self.data[at],
                d1: Vec4::ZERO,
                d2: Vec4::ZERO,
            }
        }
    }
}

fn check_batch(curves: &[(&Curve, u32)]) -> Result<(), EvalError> {
    if curves.is_empty() {
        return Err(EvalError::Empty);
    }
    for (i, &(_, n)) in curves.iter().enumerate() {
        if n == 0 || n > MAX_SAMPLES {
            return Err(EvalError::SampleCount { curve: i, got: n });
        }
    }
    Ok(())
}

fn layout(curves: &[(&Curve, u32)], derivatives: bool) -> (usize, Vec<usize>, Vec<u32>) {
    let counts: Vec<u32> = curves.iter().map(|&(_, n)| n).collect();
    let first = counts
        .iter()
        .scan(0usize, |acc, &n| {
            let f = *acc;
            *acc += n as usize;
            Some(f)
        })
        .collect();
    (if derivatives { 3 } else { 1 }, first, counts)
}

/// Evaluates the batch on the CPU with the f32 reference.
pub fn evaluate_cpu(curves: &[(&Curve, u32)], derivatives: bool) -> Result<Samples, EvalError> {
    check_batch(curves)?;
    let (stride, first, counts) = layout(curves, derivatives);
    let total: usize = counts.iter().map(|&n| n as usize).sum();
    let mut data = Vec::with_capacity(total * stride);
    for &(curve, n) in curves {
        for (_, e) in evaluate_samples(curve, n) {
            data.push(e.p);
            if derivatives {
                data.push(e.d1);
                data.push(e.d2);
            }
        }
    }
    Ok(Samples {
        stride,
        first,
        counts,
        data,
    })
}

/// Runs `glsl/eval.comp`. Reusable: create once, evaluate many batches.
pub struct GpuEvaluator<'c> {
    ctx: &'c Context,
    pipeline: Pipeline<'c>,
    max_groups: u32,
    max_chunk_bytes: u64,
}

impl<'c> GpuEvaluator<'c> {
    /// The evaluator for `variant` ([`Variant::Fixed`] unless you want the book's bug).
    pub fn new(ctx: &'c Context, variant: Variant) -> Result<Self, VkError> {
        let pipeline = Pipeline::compute(
            ctx,
            shaders::spirv("eval.comp", variant),
            &Interface {
                storage_buffers: 3,
                stages: vk::ShaderStageFlags::COMPUTE,
                push_constant_size: std::mem::size_of::<EvalPush>() as u32,
            },
        )?;
        Ok(GpuEvaluator {
            ctx,
            pipeline,
            max_groups: ctx.limits().max_compute_work_group_count[0],
            max_chunk_bytes: u64::from(ctx.limits().max_storage_buffer_range),
        })
    }

    /// Caps the output bytes of one submission below the device's `maxStorageBufferRange`,
    /// so tests can exercise the split of a batch into several submissions.
    pub fn set_max_chunk_bytes(&mut self, bytes: u64) {
        self.max_chunk_bytes =
            bytes.clamp(1, u64::from(self.ctx.limits().max_storage_buffer_range));
    }

    /// Caps workgroups per dispatch below the device limit, so tests can exercise the split
    /// of a batch over several dispatches without huge buffers.
    pub fn set_max_groups_per_dispatch(&mut self, groups: u32) {
        self.max_groups = groups.clamp(1, self.ctx.limits().max_compute_work_group_count[0]);
    }

    /// Evaluates every curve at its own sample count. The output of one submission must fit
    /// one storage buffer (`maxStorageBufferRange`, at least 128 MiB), so larger batches are
    /// split into runs of whole curves, each one submission: all its dispatches, then one copy
    /// of its result into a host-visible buffer.
    pub fn evaluate(
        &self,
        curves: &[(&Curve, u32)],
        derivatives: bool,
    ) -> Result<Samples, EvalError> {
        check_batch(curves)?;
        let (stride, first, counts) = layout(curves, derivatives);
        let per_sample = stride as u64 * 16;
        let limit = self.max_chunk_bytes.min(u64::from(u32::MAX));
        let mut data =
            Vec::with_capacity(counts.iter().map(|&n| n as usize).sum::<usize>() * stride);
        let mut start = 0;
        while start < curves.len() {
            let mut end = start;
            let mut bytes = 0;
            while end < curves.len() {
                let b = u64::from(curves[end].1) * per_sample;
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
                bytes += b;
                end += 1;
            }
            data.extend(self.evaluate_chunk(&curves[start..end], stride)?);
            start = end;
        }
        Ok(Samples {
            stride,
            first,
            counts,
            data,
        })
    }

    fn evaluate_chunk(
        &self,
        curves: &[(&Curve, u32)],
        stride: usize,
    ) -> Result<Vec<Vec4>, EvalError> {
        let packed = pack(curves.iter().copied());
        let bytes = packed.total_samples * stride as u64 * 16;
        let ctx = self.ctx;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let points = Buffer::with_data(ctx, "eval points", storage, &packed.points)?;
        let descs = Buffer::with_data(ctx, "eval curves", storage, &packed.descs)?;
        let output = Buffer::new(
            ctx,
            "eval samples",
            bytes,
            storage | vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::GpuOnly,
        )?;
        let readback = Buffer::new(
            ctx,
            "eval readback",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        let set = self.pipeline.bind(&[&points, &descs, &output])?;
        let total = packed.total_samples as u32;
        let groups_total = total.div_ceil(LOCAL_SIZE);
        let per_dispatch = self.max_groups;
        submit_and_wait(ctx, |rec| {
            let write = (
                vk::PipelineStageFlags2::COMPUTE_SHADER,
                vk::AccessFlags2::SHADER_STORAGE_WRITE,
            );
            rec.bind(&self.pipeline, &set);
            let mut group = 0;
            while group < groups_total {
                let n = per_dispatch.min(groups_total - group);
                if group > 0 {
                    // Dispatches write disjoint ranges, but validation tracks whole bindings.
                    rec.barrier(write, write);
                }
                rec.push_constants(
                    &self.pipeline,
                    &EvalPush {
                        sample_base: group * LOCAL_SIZE,
                        sample_count: total,
                        curve_count: packed.descs.len() as u32,
                        stride: stride as u32,
                    },
                );
                rec.dispatch(n);
                group += n;
            }
            rec.barrier(
                write,
                (
                    vk::PipelineStageFlags2::COPY,
                    vk::AccessFlags2::TRANSFER_READ,
                ),
            );
            rec.copy_buffer(&output, &readback, bytes);
            rec.transfer_to_host();
        })?;
        Ok(bytemuck::pod_collect_to_vec(
            &readback.mapped()[..bytes as usize],
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_offsets() {
        let p = |n: usize| (0..n).map(|i| Vec4::splat(i as f32)).collect::<Vec<_>>();
        let cubic = Curve::new(CurveKind::Cubic, p(4), vec![]).unwrap();
        let herm = Curve::new(CurveKind::Hermite, p(3), p(3)).unwrap();
        let packed = pack([(&cubic, 5), (&herm, 7), (&cubic, 1)]);
        assert_eq!(packed.points.len(), 4 + 6 + 4);
        assert_eq!(packed.total_samples, 13);
        let d = &packed.descs;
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
        let s = evaluate_cpu(&[(&c, 3)], true).unwrap();
        assert_eq!(s.get(0, 1).p, Vec4::splat(0.5));
        assert_eq!(s.get(0, 1).d1, Vec4::ONE);
    }
}
