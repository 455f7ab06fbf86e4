//! Layer 1, geometry: curves and the math on them, on the CPU. The validated [`Curve`]
//! (`curve`), the CPU mirror of `glsl/` ([`cpu`]), and everything computed from a curve's
//! Bezier form in f64: analysis, checks, splitting, offsetting, fitting, dashes, sampling,
//! width profiles, de Casteljau's construction. Imports only `limits` and `shader_types`
//! from outside this folder.
//!
//! [`Curve`]: crate::Curve

pub mod analysis;
pub(crate) mod bezier;
pub mod check;
pub(crate) mod construction;
pub mod cpu;
pub(crate) mod cubic_fit;
pub(crate) mod curve;
pub(crate) mod dash;
pub mod fit;
pub mod offset;
pub(crate) mod projection;
pub mod sampling;
pub mod split;
pub(crate) mod svg_path;
pub mod width;
