//! Layer 4, gpu: the Vulkan engine. [`vk`] holds all unsafe code (the objects the engine is
//! built from); `shaders` the compiled SPIR-V; `eval` the [`Evaluator`] (eval.comp); `render`
//! the [`Renderer`] and its two rasterizers; [`timings`] GPU timestamp spans.
//!
//! [`Evaluator`]: crate::Evaluator
//! [`Renderer`]: crate::Renderer

pub(crate) mod eval;
pub(crate) mod render;
pub(crate) mod shaders;
pub mod timings;
// `unsafe` is allowed here alone (lib.rs denies it elsewhere).
#[allow(unsafe_code)]
pub mod vk;
