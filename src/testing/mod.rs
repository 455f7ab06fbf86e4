//! Test support (feature `testing`, which the crate's own tests, benchmarks and fuzz targets
//! enable): not part of the library's API, and free to change.
//!
//! * [`book`]: the chapter's formulas as published, errata included, for negative controls;
//! * [`coverage`]: where two renders' inked pixels differ by more than a pixel;
//! * [`probes`]: compute shaders that run one piece of stage code on a list of inputs;
//! * [`fuzzing`]: the bodies of the fuzz targets;
//! * [`Variant`]: shaders built with the book's `fract(t)` bug put back
//!   ([`crate::Evaluator::with_variant`], [`crate::Renderer::with_variant`]);
//! * internals that tests check directly.

pub mod book;
pub mod coverage;
pub mod fuzzing;
pub mod geometry;
pub mod probes;

pub use crate::draw::{DrawList, LEVEL_COLORS, MARKER_COLOR};
pub use crate::geometry::projection::{ortho_gl, ortho_vk};
pub use crate::gpu::shaders::Variant;

/// `overlays` with the curvature comb's teeth on the wrong side (towards the centre of
/// curvature): the golden comb case's negative control.
pub fn flip_comb(mut overlays: crate::Overlays) -> crate::Overlays {
    overlays.flip_comb = true;
    overlays
}

/// The engine's recording internals, for the `compile_fail` doctests that show their
/// lifetimes at work (`Pipeline::bind`, the `command` module).
pub mod vk {
    pub use crate::gpu::vk::command::{submit_and_wait, Recorder};
    pub use crate::gpu::vk::pipeline::{DescriptorSet, Pipeline, Resource};
    pub use crate::gpu::vk::Buffer;
    pub use ash::vk::BufferUsageFlags as BufferUsage;
    pub use gpu_allocator::MemoryLocation as Location;
}
