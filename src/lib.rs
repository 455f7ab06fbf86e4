//! The curve functions of the OpenGL SuperBible, chapter 4 ("Interpolation, Lines, Curves,
//! and Splines"), as a GLSL library run by a raw Vulkan 1.3 engine ([ash]) in compute and
//! vertex stages, and checked against a CPU reference ([`cpu`]) that performs the same
//! floating-point operations in the same order.
//!
//! ```
//! use vkcurves::{Context, ContextOptions, Curve, CurveKind, Evaluator};
//! use glam::Vec4;
//!
//! # fn main() -> Result<(), vkcurves::Error> {
//! // Figure 4.15's cubic Bezier curve, evaluated on the GPU at 5 parameters.
//! let points = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]]
//!     .map(|[x, y]| Vec4::new(x, y, 0.0, 1.0));
//! let cubic = Curve::new(CurveKind::Cubic, points.to_vec(), Vec::new())?;
//! let ctx = Context::new(&ContextOptions::from_env()?)?;
//! let evaluator = Evaluator::new(&ctx)?;
//! let samples = evaluator.evaluate(&[(&cubic, 5)], false)?;
//! assert_eq!(samples.curve(0)[2], Vec4::new(2.0, 1.5, 0.0, 1.0)); // t = 0.5
//! // The CPU reference gives the same bits (on lavapipe; other drivers may fuse to FMA).
//! let reference = vkcurves::Samples::cpu(&[(&cubic, 5)], false)?;
//! if ctx.info().is_lavapipe() {
//!     assert_eq!(samples, reference);
//! }
//! # Ok(())
//! # }
//! ```
//!
//! The root holds the engine: a [`Context`] (its own Vulkan device, or yours:
//! [`Context::from_raw`]), the [`Evaluator`] of curve batches and the stroke [`Renderer`],
//! scenes ([`Scene`]) and curves ([`Curve`], [`CurveKind`]), and one [`Error`]. Beside it:
//!
//! * [`cpu`]: the CPU mirror of `glsl/`, function for function, generic over f32 and f64;
//! * [`sampling`]: how many samples a curve gets and where (uniform t, equal arc length);
//! * [`analysis`]: curvature, extrema, inflections, nearest point;
//! * [`check`]: length, tight bounding box, continuity at welds, cusps, and the analysis;
//! * [`split`]: a curve cut into pieces with exact control points ([`Curve::split_at`]);
//! * [`offset`]: the parallel curve at a distance, as cubics within a tolerance;
//! * [`fit`]: a curve through ordered (noisy) points within a tolerance;
//! * [`animate`]: de Casteljau's construction and frame sequences (APNG, GIF);
//! * [`suite`] and [`compare`]: golden-image suites and their metric;
//! * [`io`]: PNG, CSV and NumPy outputs, written atomically;
//! * [`limits`]: every limit the library enforces;
//! * [`timings`]: where a render's or evaluation's time goes, stage by stage ([`Timings`]);
//! * [`vk`]: the Vulkan objects the engine is built from, for recording into your own
//!   command buffers.
//!
//! The `vkcurves` command line is this crate's binary (feature `cli`, on by default); a
//! library user depends on it with `default-features = false`.
//!
//! [ash]: https://docs.rs/ash

// `unsafe` is allowed in `vk` alone: the rest of the crate records and submits GPU work
// through its safe API.
#![deny(unsafe_code)]
#![warn(missing_docs)]

// The layers, bottom to top (ARCHITECTURE.md, "Layers"; tests/layers.rs enforces the rule
// that a file imports only its own layer and those below it).
mod draw;
mod error;
mod geometry;
mod gpu;
pub mod io;
#[cfg(test)]
mod layers;
pub mod limits;
mod scene;
mod shader_types;
pub mod suite;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

// The public modules under their short names.
pub use geometry::{analysis, check, cpu, fit, offset, sampling, split, width};
pub use gpu::{timings, vk};
pub use io::animate;
pub use suite::compare;

pub use draw::{EvalStage, Overlays, RenderOptions, Show};
pub use error::Error;
pub use geometry::curve::{Curve, CurveError, CurveKind};
pub use geometry::projection::View;
pub use gpu::eval::{EvalError, EvalInputs, EvalOutput, Evaluator, Readback, Samples};
pub use gpu::render::{DrawInputs, Recorded, RenderError, Renderer};
pub use gpu::timings::Timings;
pub use gpu::vk::context::{Context, ContextOptions, DeviceInfo, Probe, RawDevice};
pub use gpu::vk::VkError;
pub use scene::{
    Animation, Canvas, Color, EvalPlan, Fill, FillRule, PlanError, PlanOptions, Scene, SceneCurve,
    SceneError,
};
