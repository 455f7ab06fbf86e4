//! The shader contract's one source: the structs, push constants and specialization
//! constants the shaders use. build.rs generates their GLSL side from this file
//! (`contract.glsl`, see build-support/contract.rs): constants, `pub mod *_spec` ids,
//! `CurveDesc` with its texel loader, and the members of every `*Push` block (fields named
//! `pad*` are padding). The tests below read the compiled SPIR-V back and compare every
//! push-constant offset and specialization id with these definitions.

use bytemuck::{Pod, Zeroable};

/// Renderer-only kind (`glsl/curve.glsl`): sample i is control point i itself. Its id
/// follows the curve kinds' (build.rs reads this expression as the kind count).
pub const KIND_POLYLINE: u32 = crate::CurveKind::COUNT as u32;
/// `CurveDesc::flags` (`glsl/curve.glsl`): one disc per sample instead of segments.
pub const FLAG_DISCS: u32 = 1;
/// `CurveDesc::flags`: the sample parameters are explicit (`first_param`), for the vertex
/// stage, which evaluates a batch whose pieces have width profiles (`src/geometry/width.rs`).
pub const FLAG_EXPLICIT_T: u32 = 2;
/// `CurveDesc::flags`: a fill's ring: its last sample is evaluated at its first's parameter
/// (the first `sample_count - 1` samples spread over `t_range` as usual), so the ring closes
/// on the same bits (`glsl/curve.glsl`, `curve_param`).
pub const FLAG_RING: u32 = 4;

/// The words of raster.comp's tile lists (`src/draw/tiles.rs` writes them): a stroke's
/// segment is its first sample's index `g` (the segment g -> g + 1), a disc `ENTRY_DISC | g`,
/// a fill's edge `ENTRY_FILL_EDGE | g`, and a fill's header `ENTRY_FILL_HEADER | f` (f
/// indexes the fills; with `ENTRY_FILL_CROSSED` where its edges cross) followed by one word: the winding number the tile starts from, as i32
/// bits (`src/draw/fill_tiles.rs`). A disc at sample g alone:
pub const ENTRY_DISC: u32 = 0x8000_0000;
/// A fill's edge from sample g to g + 1.
pub const ENTRY_FILL_EDGE: u32 = 0x4000_0000;
/// A fill's header (both kind bits).
pub const ENTRY_FILL_HEADER: u32 = 0xC000_0000;
/// The index bits below the kind.
pub const ENTRY_INDEX: u32 = 0x3FFF_FFFF;
/// In a fill's header: two of the fill's edges cross within the tile (raster.comp applies
/// the rule to 4x4 cells of each pixel there).
pub const ENTRY_FILL_CROSSED: u32 = 0x2000_0000;
/// A fill header's fill index bits.
pub const ENTRY_FILL_INDEX: u32 = 0x1FFF_FFFF;

/// One curve in the `curves` texel buffer (`glsl/curve.glsl`): four RGBA32UI texels.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CurveDesc {
    /// Index of the curve's first control point in the points buffer.
    pub first_point: u32,
    /// Segments of a composite curve (1 for a single one).
    pub segments: u32,
    /// Hermite: the first velocity; Catmull-Rom: the first knot-interval vec4.
    pub first_velocity: u32,
    /// Samples to evaluate.
    pub sample_count: u32,
    /// Index of the curve's first sample in the output (per sample, not per vec4).
    pub first_sample: u32,
    /// GPU kind id ([`crate::CurveKind::gpu_id`], or [`KIND_POLYLINE`]).
    pub kind: u32,
    /// `FLAG_*` bits.
    pub flags: u32,
    /// `eval.comp` with `EXPLICIT_T`: index of the vec4 in the points buffer holding the
    /// parameters of samples 0..4 (then 4..8, ...).
    pub first_param: u32,
    /// Renderer: straight (not premultiplied) RGBA.
    pub color: [f32; 4],
    /// Renderer: half the stroke width, pixels.
    pub half_width: f32,
    /// Renderer: the depth every fragment of this curve writes (later curves nearer).
    pub depth: f32,
    /// Uniform samples span `t_range[0]..=t_range[1]` of the curve's parameter ([0, 1]
    /// but for the renderer's partial curves).
    pub t_range: [f32; 2],
}

/// One tile of `eval.comp`'s `schedule` texel buffer (RG32UI): the samples
/// `first_sample..first_sample + local_size` of one curve, one workgroup.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ScheduleEntry {
    /// The tile's first sample, counted within the curve.
    pub first_sample: u32,
    /// Index of the curve in the `curves` buffer.
    pub curve: u32,
}

/// Specialization constant ids of `glsl/eval.comp`.
pub mod eval_spec {
    /// `local_size_x`.
    pub const LOCAL_SIZE: u32 = 0;
    /// The curve kind the pipeline evaluates.
    pub const KIND: u32 = 1;
    /// What a sample writes: one of the `OUTPUT_*` values.
    pub const OUTPUT: u32 = 2;
    /// One vec4 per sample: the position.
    pub const OUTPUT_POSITIONS: u32 = 0;
    /// Three vec4s per sample: the position and the first and second derivatives.
    pub const OUTPUT_DERIVATIVES: u32 = 1;
    /// One uvec4 per sample for the renderer: pixel x, y, depth (float bits) and curve index.
    pub const OUTPUT_STROKE: u32 = 2;
    /// Four vec4s per sample: position, first and second derivative, and `(kappa, 0, 0, 0)`,
    /// the signed curvature of the projected curve (`glsl/curvature.glsl`).
    pub const OUTPUT_CURVATURE: u32 = 3;
    /// Consecutive samples each invocation evaluates.
    pub const PER_INVOCATION: u32 = 3;
    /// Sample parameters are read from the points buffer (`CurveDesc::first_param`)
    /// instead of spaced uniformly over `t_range`.
    pub const EXPLICIT_T: u32 = 4;
}

/// Specialization constant ids of `glsl/stroke.vert` and `glsl/stroke.frag`.
pub mod stroke_spec {
    /// The vertex shader evaluates the curve itself (one draw per curve).
    pub const EVAL_IN_VERTEX: u32 = 0;
    /// Analytic coverage at one sample per pixel (else exact per-MSAA-sample coverage).
    pub const ANALYTIC: u32 = 1;
}

/// Specialization constant ids of `glsl/raster.comp`.
pub mod raster_spec {
    /// Some curve has a width profile: every segment reads its two samples' radii (else
    /// each curve's one half width, and the capsule code without the taper's terms).
    pub const TAPERED: u32 = 0;
    /// Some curve is filled: tile lists hold fill headers and edges.
    pub const FILLS: u32 = 1;
}

/// Push constants of `glsl/eval.comp`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct EvalPush {
    /// World to Vulkan clip space, column-major (`OUTPUT_STROKE` only).
    pub clip_from_world: [[f32; 4]; 4],
    /// Render target size in pixels (`OUTPUT_STROKE` only).
    pub viewport: [f32; 2],
    /// Schedule entry (tile) of this dispatch's first workgroup.
    pub tile_base: u32,
    /// The sample index at the start of the bound output range: a sample's global index
    /// (`CurveDesc::first_sample` + i) minus it is where it is written, so a batch larger than
    /// one storage-buffer range is evaluated in chunks of whole curves into one buffer.
    pub sample_base: u32,
    /// Pads the block to a multiple of 16 bytes.
    pub pad: [u32; 4],
}

/// Push constants of `glsl/raster.comp`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct RasterPush {
    /// Premultiplied background color.
    pub background: [f32; 4],
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Tiles per row.
    pub tiles_x: u32,
    /// The first tile row of this dispatch (a band of rows: workgroup y counts from it).
    pub row_base: u32,
    /// The entry index at the start of the bound `entries` view (the band's view starts
    /// there, aligned down): a tile's entries are `tile_start[t] - entry_base ..`.
    pub entry_base: u32,
    /// The pixel index at the start of the bound image range (the band's, aligned down).
    pub pixel_base: u32,
    /// Pads the block to a multiple of 16 bytes.
    pub pad: [u32; 2],
}

/// Push constants of `glsl/stroke.vert` and `glsl/stroke.frag`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrokePush {
    /// World to Vulkan clip space, column-major (`crate::geometry::projection::ortho_vk`).
    pub clip_from_world: [[f32; 4]; 4],
    /// Render target size in pixels.
    pub viewport: [f32; 2],
    /// `EVAL_IN_VERTEX`: index of the curve this draw strokes.
    pub curve: u32,
    /// Otherwise: samples in the `samples` buffer.
    pub sample_total: u32,
}

/// Push constants of `glsl/probe/capsule.comp` (a test probe, [`crate::probes`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CapsuleProbePush {
    /// Inputs in the buffer.
    pub count: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn curve_desc_is_four_texels() {
        assert_eq!(size_of::<CurveDesc>(), 64);
        assert_eq!(offset_of!(CurveDesc, first_point), 0);
        assert_eq!(offset_of!(CurveDesc, sample_count), 12);
        assert_eq!(offset_of!(CurveDesc, first_sample), 16);
        assert_eq!(offset_of!(CurveDesc, kind), 20);
        assert_eq!(offset_of!(CurveDesc, flags), 24);
        assert_eq!(offset_of!(CurveDesc, color), 32);
        assert_eq!(offset_of!(CurveDesc, half_width), 48);
        assert_eq!(offset_of!(CurveDesc, depth), 52);
        assert_eq!(offset_of!(CurveDesc, first_param), 28);
        assert_eq!(offset_of!(CurveDesc, t_range), 56);
        assert_eq!(size_of::<ScheduleEntry>(), 8);
    }

    #[test]
    fn push_constants() {
        assert_eq!(size_of::<EvalPush>(), 96);
        assert_eq!(offset_of!(EvalPush, viewport), 64);
        assert_eq!(offset_of!(EvalPush, tile_base), 72);
        assert_eq!(offset_of!(EvalPush, sample_base), 76);
        assert_eq!(size_of::<RasterPush>(), 48);
        assert_eq!(offset_of!(RasterPush, tiles_x), 24);
        assert_eq!(offset_of!(RasterPush, pixel_base), 36);
        assert_eq!(size_of::<StrokePush>(), 80);
        assert_eq!(offset_of!(StrokePush, viewport), 64);
        assert_eq!(offset_of!(StrokePush, curve), 72);
        assert_eq!(offset_of!(StrokePush, sample_total), 76);
    }
}

/// The compiled shaders' own view of the contract: push-constant member offsets and
/// specialization ids read from the SPIR-V (OpName, OpMemberName, OpMemberDecorate Offset,
/// OpDecorate SpecId; SPIR-V 1.6 spec, 2.3 and 3.20), compared with the Rust definitions.
/// (rspirv 0.13 rejects the SPIR-V 1.6 that Vulkan 1.3 builds emit; this reads just what it
/// needs.)
#[cfg(test)]
mod spirv_reflection {
    use super::*;
    use crate::gpu::shaders::{spirv, Variant};
    use std::collections::HashMap;
    use std::mem::offset_of;

    /// Instructions after the 5-word header: (opcode, operands).
    fn instructions(words: &[u32]) -> Vec<(u32, &[u32])> {
        let mut out = Vec::new();
        let mut i = 5;
        while i < words.len() {
            let count = (words[i] >> 16) as usize;
            out.push((words[i] & 0xffff, &words[i + 1..i + count]));
            i += count.max(1);
        }
        out
    }

    fn string(words: &[u32]) -> String {
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
        String::from_utf8_lossy(&bytes[..end]).into_owned()
    }

    /// The members of the struct named `block`, as (name, offset), in member order.
    fn block_offsets(shader: &str, block: &str) -> Vec<(String, u32)> {
        let ins = instructions(spirv(shader, Variant::Fixed));
        let id = ins
            .iter()
            .find(|(op, a)| *op == 5 && string(&a[1..]) == block)
            .unwrap_or_else(|| panic!("{shader}: no {block}"))
            .1[0];
        let mut names = HashMap::new();
        let mut offsets = HashMap::new();
        for (op, a) in &ins {
            match op {
                6 if a[0] == id => {
                    names.insert(a[1], string(&a[2..]));
                }
                72 if a[0] == id && a[2] == 35 => {
                    offsets.insert(a[1], a[3]);
                }
                _ => {}
            }
        }
        let mut members: Vec<_> = names.into_iter().collect();
        members.sort();
        members
            .into_iter()
            .map(|(m, name)| (name, offsets[&m]))
            .collect()
    }

    /// Specialization ids by constant name.
    fn spec_ids(shader: &str) -> HashMap<String, u32> {
        let ins = instructions(spirv(shader, Variant::Fixed));
        let names: HashMap<u32, String> = ins
            .iter()
            .filter(|(op, _)| *op == 5)
            .map(|(_, a)| (a[0], string(&a[1..])))
            .collect();
        ins.iter()
            .filter(|(op, a)| *op == 71 && a[1] == 1)
            .filter_map(|(_, a)| names.get(&a[0]).map(|n| (n.clone(), a[2])))
            .collect()
    }

    fn rust(fields: &[(&str, usize)]) -> Vec<(String, u32)> {
        fields
            .iter()
            .map(|&(n, o)| (n.to_string(), o as u32))
            .collect()
    }

    #[test]
    fn push_constant_offsets_match() {
        assert_eq!(
            block_offsets("eval.comp", "EvalPush"),
            rust(&[
                ("clip_from_world", offset_of!(EvalPush, clip_from_world)),
                ("viewport", offset_of!(EvalPush, viewport)),
                ("tile_base", offset_of!(EvalPush, tile_base)),
                ("sample_base", offset_of!(EvalPush, sample_base)),
            ])
        );
        assert_eq!(
            block_offsets("raster.comp", "RasterPush"),
            rust(&[
                ("background", offset_of!(RasterPush, background)),
                ("width", offset_of!(RasterPush, width)),
                ("height", offset_of!(RasterPush, height)),
                ("tiles_x", offset_of!(RasterPush, tiles_x)),
                ("row_base", offset_of!(RasterPush, row_base)),
                ("entry_base", offset_of!(RasterPush, entry_base)),
                ("pixel_base", offset_of!(RasterPush, pixel_base)),
            ])
        );
        assert_eq!(
            block_offsets("stroke.vert", "StrokePush"),
            rust(&[
                ("clip_from_world", offset_of!(StrokePush, clip_from_world)),
                ("viewport", offset_of!(StrokePush, viewport)),
                ("curve", offset_of!(StrokePush, curve)),
                ("sample_total", offset_of!(StrokePush, sample_total)),
            ])
        );
        assert_eq!(
            block_offsets("probe/capsule.comp", "CapsuleProbePush"),
            rust(&[("count", offset_of!(CapsuleProbePush, count))])
        );
    }

    #[test]
    fn specialization_ids_match() {
        let eval = spec_ids("eval.comp");
        for (name, id) in [
            ("KIND", eval_spec::KIND),
            ("OUTPUT", eval_spec::OUTPUT),
            ("PER_INVOCATION", eval_spec::PER_INVOCATION),
            ("EXPLICIT_T", eval_spec::EXPLICIT_T),
        ] {
            assert_eq!(eval.get(name), Some(&id), "eval.comp {name}: {eval:?}");
        }
        let vert = spec_ids("stroke.vert");
        assert_eq!(
            vert.get("EVAL_IN_VERTEX"),
            Some(&stroke_spec::EVAL_IN_VERTEX)
        );
        assert_eq!(vert.get("ANALYTIC"), Some(&stroke_spec::ANALYTIC));
        assert_eq!(
            spec_ids("stroke.frag").get("ANALYTIC"),
            Some(&stroke_spec::ANALYTIC)
        );
        assert_eq!(
            spec_ids("raster.comp").get("TAPERED"),
            Some(&raster_spec::TAPERED)
        );
    }
}
