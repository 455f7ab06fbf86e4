//! Evaluating a batch of curves at many parameters: on the GPU with `glsl/eval.comp`, or on
//! the CPU with [`crate::geometry::cpu`]. Both return the same [`Samples`] layout; GPU results are read
//! in place from the memory the shader wrote, without a copy where the device allows it.

use crate::draw::packing::{GpuBatch, KindGroup, KINDS};
use crate::geometry::cpu::curve::{evaluate_samples, Eval};
use crate::geometry::curve::Curve;
use crate::gpu::shaders::{self, Variant};
use crate::gpu::vk::command::scopes::{COPY_READ, HOST_READ, SHADER_WRITE};
use crate::gpu::vk::command::Recorder;
use crate::gpu::vk::pipeline::{
    BindingKind, DescriptorSet, Pipeline, PipelineLayoutDesc, Resource,
};
use crate::gpu::vk::{Buffer, Context, VkError};
use crate::limits::{MAX_BATCH_BYTES, MAX_SAMPLES};
use crate::shader_types::{eval_spec, CurveDesc, EvalPush, ScheduleEntry, KIND_POLYLINE};
use ash::vk;
use glam::Vec4;
use gpu_allocator::MemoryLocation;
use std::sync::{Arc, Mutex, OnceLock};
use thiserror::Error;

mod cpu;
mod gpu;
mod kernel;
mod samples;

pub(crate) use cpu::{evaluate_cpu, evaluate_cpu_at};
pub use gpu::{EvalInputs, Evaluator};
pub(crate) use kernel::{texel_views, EvalKernel, KernelInputs};
pub use samples::Samples;
use samples::{Pooled, Spare, Values};

/// Why a batch cannot be evaluated.
///
/// ```
/// # let line = vkcurves::Curve::new(vkcurves::CurveKind::Line, vec![glam::Vec4::W; 2], vec![])?;
/// let e = vkcurves::Samples::cpu(&[(&line, 0)], false).unwrap_err();
/// assert!(matches!(e, vkcurves::EvalError::SampleCount { curve: 0, got: 0 }));
/// # Ok::<(), vkcurves::CurveError>(())
/// ```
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

/// What each sample of an evaluation holds. `true` and `false` convert to
/// [`EvalOutput::Derivatives`] and [`EvalOutput::Positions`].
///
/// ```
/// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
/// # let arch = vkcurves::Curve::new(vkcurves::CurveKind::Quadratic, vec![p(-1.0, 0.0), p(0.0, 2.0), p(1.0, 0.0)], vec![])?;
/// use vkcurves::{EvalOutput, Samples};
/// let samples = Samples::cpu(&[(&arch, 3)], EvalOutput::Curvature)?;
/// // y = 1 - x^2 at its top (t = 0.5): P' = (2, 0), P'' = (0, -4), turning clockwise.
/// assert_eq!(samples.curvature(0, 1), Some(-2.0));
/// # Ok::<(), vkcurves::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum EvalOutput {
    /// The position `(x, y, z, w)`: one `Vec4` per sample.
    #[default]
    Positions,
    /// The position and its first and second derivatives with respect to `t`: three.
    Derivatives,
    /// As [`EvalOutput::Derivatives`], then `(kappa, 0, 0, 0)`: four. `kappa` is the signed
    /// curvature of the projected curve `(x, y) / w` (positive turning counter-clockwise, y
    /// up; NaN where the projected velocity is zero), computed in `glsl/curvature.glsl` from
    /// the derivatives in f32 ([`crate::geometry::cpu::curvature`] is its mirror).
    Curvature,
}

impl EvalOutput {
    /// `Vec4`s per sample.
    pub fn stride(self) -> usize {
        match self {
            EvalOutput::Positions => 1,
            EvalOutput::Derivatives => 3,
            EvalOutput::Curvature => 4,
        }
    }

    /// `eval.comp`'s `OUTPUT` specialization for it.
    pub(crate) fn spec(self) -> u32 {
        match self {
            EvalOutput::Positions => eval_spec::OUTPUT_POSITIONS,
            EvalOutput::Derivatives => eval_spec::OUTPUT_DERIVATIVES,
            EvalOutput::Curvature => eval_spec::OUTPUT_CURVATURE,
        }
    }

    /// The output of `stride` values per sample.
    pub(crate) fn from_stride(stride: usize) -> Self {
        match stride {
            1 => EvalOutput::Positions,
            3 => EvalOutput::Derivatives,
            _ => EvalOutput::Curvature,
        }
    }
}

impl From<bool> for EvalOutput {
    /// `true`: derivatives; `false`: positions only.
    fn from(derivatives: bool) -> Self {
        if derivatives {
            EvalOutput::Derivatives
        } else {
            EvalOutput::Positions
        }
    }
}

fn check_batch(items: &[Item<'_>], output: EvalOutput) -> Result<(), EvalError> {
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
    let bytes = samples * output.stride() as u64 * 16;
    if bytes > MAX_BATCH_BYTES {
        return Err(EvalError::BatchTooLarge { samples, bytes });
    }
    Ok(())
}

/// How results reach host memory.
///
/// ```
/// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// let mut evaluator = vkcurves::Evaluator::new(&ctx)?;
/// evaluator.set_readback(vkcurves::Readback::Copy); // a staging copy even on unified memory
/// assert_eq!(evaluator.readback(), vkcurves::Readback::Copy);
/// # Ok::<(), vkcurves::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Readback {
    /// The shader writes into host-visible memory the caller reads in place (devices with
    /// [`Context::unified_memory`], like lavapipe).
    Direct,
    /// The shader writes device-local memory, copied into a host buffer afterwards.
    Copy,
}

#[cfg(test)]
mod tests;
