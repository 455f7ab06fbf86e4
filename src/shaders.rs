//! SPIR-V compiled from `glsl/` by build.rs, embedded in the binary.

/// Which build of a shader: the library as fixed, or with one of the book's bugs put back
/// (for negative controls, and to show the bug). Keep in sync with `VARIANTS` in build.rs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The library with every erratum fixed.
    #[default]
    Fixed,
    /// The book's `s = fract(t)` in the spline segment lookup (erratum 1).
    BookFractBug,
}

/// One compiled shader.
#[derive(Debug)]
pub struct ShaderSpirv {
    /// Path under `glsl/`, e.g. `eval.comp`.
    pub name: &'static str,
    pub variant: Variant,
    pub words: &'static [u32],
}

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The SPIR-V of `name` (a path under `glsl/`) in `variant`.
///
/// # Panics
/// If no such shader was compiled: the names are fixed at build time.
pub fn spirv(name: &str, variant: Variant) -> &'static [u32] {
    SHADERS
        .iter()
        .find(|s| s.name == name && s.variant == variant)
        .unwrap_or_else(|| panic!("no compiled shader {name} ({variant:?})"))
        .words
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_in_every_variant() {
        for name in ["eval.comp"] {
            for v in [Variant::Fixed, Variant::BookFractBug] {
                let words = spirv(name, v);
                assert_eq!(words[0], 0x0723_0203, "SPIR-V magic");
            }
        }
        assert_ne!(
            spirv("eval.comp", Variant::Fixed),
            spirv("eval.comp", Variant::BookFractBug)
        );
    }
}
