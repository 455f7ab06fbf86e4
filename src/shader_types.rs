//! Rust mirrors of the structs and push constants the shaders use (std430 / push-constant
//! layout). Keep in sync with `glsl/curve.glsl` (CurveDesc), `glsl/eval.comp` (EvalPush) and
//! `glsl/stroke.vert` (StrokePush); the tests below pin sizes and offsets.

use bytemuck::{Pod, Zeroable};

/// Renderer-only kind (`glsl/stroke.vert`): sample i is control point i itself.
pub const KIND_POLYLINE: u32 = 6;
/// `CurveDesc::flags` (`glsl/stroke.vert`): one disc per sample instead of segments.
pub const FLAG_DISCS: u32 = 1;

/// One curve in the `Curves` storage buffer (`glsl/curve.glsl`), 64 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CurveDesc {
    pub kind: u32,
    pub first_point: u32,
    pub segments: u32,
    pub first_velocity: u32,
    pub sample_count: u32,
    pub first_sample: u32,
    pub flags: u32,
    pub pad0: u32,
    pub color: [f32; 4],
    pub half_width: f32,
    pub pad1: [f32; 3],
}

/// Push constants of `glsl/eval.comp`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct EvalPush {
    pub sample_base: u32,
    pub sample_count: u32,
    pub curve_count: u32,
    pub stride: u32,
}

/// Push constants of `glsl/stroke.vert` and `glsl/stroke.frag`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrokePush {
    /// World to Vulkan clip space, column-major (`crate::projection::ortho_vk`).
    pub clip_from_world: [[f32; 4]; 4],
    /// Render target size in pixels.
    pub viewport: [f32; 2],
    /// Index of the curve to draw in the `Curves` buffer.
    pub curve: u32,
    pub pad0: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn curve_desc_is_std430() {
        assert_eq!(size_of::<CurveDesc>(), 64);
        assert_eq!(offset_of!(CurveDesc, kind), 0);
        assert_eq!(offset_of!(CurveDesc, first_velocity), 12);
        assert_eq!(offset_of!(CurveDesc, sample_count), 16);
        assert_eq!(offset_of!(CurveDesc, first_sample), 20);
        assert_eq!(offset_of!(CurveDesc, color), 32);
        assert_eq!(offset_of!(CurveDesc, half_width), 48);
    }

    #[test]
    fn push_constants() {
        assert_eq!(size_of::<EvalPush>(), 16);
        assert_eq!(offset_of!(EvalPush, stride), 12);
        assert_eq!(size_of::<StrokePush>(), 80);
        assert_eq!(offset_of!(StrokePush, viewport), 64);
        assert_eq!(offset_of!(StrokePush, curve), 72);
    }
}
