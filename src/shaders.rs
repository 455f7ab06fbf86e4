//! SPIR-V compiled from `glsl/` by build.rs, embedded in the binary.

/// Which build of a shader: the library as fixed, or with one of the book's bugs put back
/// (for negative controls, and to show the bug). build.rs's `VARIANTS` lists the same names:
/// its generated table names each variant, so one missing here fails to compile.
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
    /// The build it is.
    pub variant: Variant,
    /// The SPIR-V words.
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
        // Every stage file under glsl/, found on disk, is in the table in both variants.
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/glsl");
        let mut stages: Vec<String> = std::fs::read_dir(root)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.ends_with(".comp") || n.ends_with(".vert") || n.ends_with(".frag"))
            .collect();
        stages.sort();
        assert_eq!(
            stages,
            ["eval.comp", "raster.comp", "stroke.frag", "stroke.vert"]
        );
        for name in &stages {
            for v in [Variant::Fixed, Variant::BookFractBug] {
                let words = spirv(name, v);
                assert_eq!(words[0], 0x0723_0203, "{name}: SPIR-V magic");
            }
        }
        assert_eq!(SHADERS.len(), 2 * stages.len());
        // The bug variant differs where the spline code is compiled in.
        for name in ["eval.comp", "stroke.vert"] {
            assert_ne!(
                spirv(name, Variant::Fixed),
                spirv(name, Variant::BookFractBug),
                "{name}"
            );
        }
    }
}
