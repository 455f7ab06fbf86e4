//! vkcurves: the curve functions of the OpenGL SuperBible, chapter 4 ("Interpolation, Lines,
//! Curves, and Splines") as a GLSL library, run by a raw Vulkan 1.3 engine (ash) in compute and
//! vertex stages, and checked against a CPU reference ([`cpu`]).
//!
//! * [`curve`]: curve kinds and validated curves.
//! * [`cpu`]: the CPU mirror of `glsl/`, function for function.
//! * [`vk`]: the Vulkan engine; all `unsafe` Vulkan code lives there.
//! * [`eval`]: evaluating batches of curves on the GPU (compute) or the CPU.
//! * [`render`]: stroking curves to an image (samples from a compute pass or the vertex stage).
//! * [`samples_io`]: evaluation results as CSV or NumPy `.npy`; [`output_file`]: atomic writes.
//! * [`scene`]: the TOML scene file.
//! * [`construction`]: de Casteljau's construction and animation frames; [`animate`]: frame
//!   sequences as APNG or GIF.
//! * [`suite`]: golden-image suites (`vkcurves test`) and their JUnit / HTML reports.

// `unsafe` is allowed in `vk` alone: the rest of the crate records and submits GPU work
// through its safe API.
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod animate;
#[doc(hidden)]
pub mod book;
pub mod check;
pub mod compare;
pub mod construction;
pub mod cpu;
pub mod curve;
pub mod dash;
pub mod eval;
#[doc(hidden)]
pub mod fuzzing;
pub mod limits;
pub mod output_file;
pub mod packing;
pub mod png_io;
#[doc(hidden)]
pub mod probes;
pub mod projection;
pub mod render;
pub mod samples_io;
pub mod sampling;
pub mod scene;
pub mod shader_types;
pub mod shaders;
pub mod suite;
pub mod svg_path;
pub mod tiles;
#[allow(unsafe_code)]
pub mod vk;

pub use curve::{Curve, CurveError, CurveKind};
