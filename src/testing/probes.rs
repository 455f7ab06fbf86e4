//! Test probes: compute shaders under `glsl/probe/` that run one piece of stage code on a list
//! of inputs and return its raw results, so tests can compare a stage with its CPU mirror
//! without capturing a draw. Not used for rendering.

use crate::gpu::shaders::{self, Variant};
use crate::gpu::vk::command::scopes::{HOST_READ, SHADER_WRITE};
use crate::gpu::vk::command::submit_and_wait;
use crate::gpu::vk::pipeline::{BindingKind, Pipeline, PipelineLayoutDesc, Resource};
use crate::gpu::vk::{Buffer, Context, VkError};
use crate::shader_types::CapsuleProbePush;
use ash::vk;
use glam::Vec2;
use gpu_allocator::MemoryLocation;

/// The arguments of one `capsule_corner` call (`glsl/stroke.glsl`, mirrored by
/// [`crate::geometry::cpu::stroke::capsule_corner`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapsuleInput {
    /// The segment's start, pixels.
    pub a: Vec2,
    /// Its end.
    pub b: Vec2,
    /// Half the stroke width, pixels.
    pub half_width: f32,
    /// Analytic coverage (a 0.5 px margin) rather than MSAA's 1 px.
    pub analytic: bool,
    /// The corner, 0..3.
    pub q: u32,
}

impl CapsuleInput {
    /// The two `uvec4`s `glsl/probe/capsule.comp` reads: (a, b) and (half_width, analytic, q,
    /// unused), floats as bits.
    fn words(&self) -> [u32; 8] {
        [
            self.a.x.to_bits(),
            self.a.y.to_bits(),
            self.b.x.to_bits(),
            self.b.y.to_bits(),
            self.half_width.to_bits(),
            u32::from(self.analytic),
            self.q,
            0,
        ]
    }
}

/// Invocations per workgroup of `glsl/probe/capsule.comp` (its `local_size_x`).
const CAPSULE_LOCAL_SIZE: u32 = 64;

/// `capsule_corner` of every input, as the GPU computes it (`glsl/probe/capsule.comp`).
pub fn capsule_corners(ctx: &Context, inputs: &[CapsuleInput]) -> Result<Vec<Vec2>, VkError> {
    if inputs.is_empty() {
        return Ok(Vec::new());
    }
    let pipeline = Pipeline::compute(
        ctx,
        shaders::spirv("probe/capsule.comp", Variant::Fixed),
        &[],
        &PipelineLayoutDesc {
            bindings: &[BindingKind::StorageBuffer, BindingKind::StorageBuffer],
            stages: vk::ShaderStageFlags::COMPUTE,
            push_constant_size: std::mem::size_of::<CapsuleProbePush>() as u32,
        },
    )?;
    let words: Vec<u32> = inputs.iter().flat_map(CapsuleInput::words).collect();
    let input = Buffer::with_data(
        ctx,
        "capsule probe inputs",
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &words,
    )?;
    let output = Buffer::new(
        ctx,
        "capsule probe corners",
        inputs.len() as u64 * 8,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        MemoryLocation::GpuToCpu,
    )?;
    let set = pipeline.bind(vec![
        Resource::WholeStorage(&input),
        Resource::WholeStorage(&output),
    ])?;
    let count = u32::try_from(inputs.len()).expect("a probe batch fits in u32");
    submit_and_wait(ctx, |rec| {
        rec.bind(&pipeline, &set);
        rec.push_constants(&pipeline, &CapsuleProbePush { count });
        rec.dispatch(count.div_ceil(CAPSULE_LOCAL_SIZE), 1);
        rec.barrier(SHADER_WRITE, HOST_READ);
    })?;
    let bits: &[[u32; 2]] = &output.mapped_as()[..inputs.len()];
    Ok(bits
        .iter()
        .map(|&[x, y]| Vec2::new(f32::from_bits(x), f32::from_bits(y)))
        .collect())
}
