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
    /// `eval.comp` is built once per GPU kind id, with that kind's code alone.
    pub kind: Option<u32>,
    /// The SPIR-V words.
    pub words: &'static [u32],
}

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The SPIR-V of `name` (a path under `glsl/`) in `variant` (for a shader built per kind,
/// its first kind's build).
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

/// The SPIR-V of `name` in `variant` built for GPU kind `kind` alone (`eval.comp`).
///
/// # Panics
/// If no such build exists: the kinds are fixed at build time.
pub fn spirv_for_kind(name: &str, variant: Variant, kind: u32) -> &'static [u32] {
    SHADERS
        .iter()
        .find(|s| s.name == name && s.variant == variant && s.kind == Some(kind))
        .unwrap_or_else(|| panic!("no compiled shader {name} ({variant:?}) for kind {kind}"))
        .words
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_in_every_variant() {
        // Every stage file under glsl/ (subfolders too), found on disk, is in the table in
        // both variants.
        fn find(dir: &std::path::Path, prefix: &str, out: &mut Vec<String>) {
            for e in std::fs::read_dir(dir).unwrap() {
                let e = e.unwrap();
                let name = format!("{prefix}{}", e.file_name().into_string().unwrap());
                if e.path().is_dir() {
                    find(&e.path(), &format!("{name}/"), out);
                } else if [".comp", ".vert", ".frag"]
                    .iter()
                    .any(|x| name.ends_with(x))
                {
                    out.push(name);
                }
            }
        }
        let mut stages = Vec::new();
        find(
            std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/glsl")),
            "",
            &mut stages,
        );
        stages.sort();
        assert_eq!(
            stages,
            [
                "eval.comp",
                "fill.frag",
                "fill.vert",
                "probe/capsule.comp",
                "raster.comp",
                "stroke.frag",
                "stroke.vert"
            ]
        );
        for name in &stages {
            for v in [Variant::Fixed, Variant::BookFractBug] {
                let words = spirv(name, v);
                assert_eq!(words[0], 0x0723_0203, "{name}: SPIR-V magic");
            }
        }
        // eval.comp once per GPU kind (the curve kinds and the polyline), the others once.
        let kinds = crate::CurveKind::ALL.len() + 1;
        assert_eq!(SHADERS.len(), 2 * (stages.len() - 1 + kinds));
        for k in 0..kinds as u32 {
            assert_eq!(
                spirv_for_kind("eval.comp", Variant::Fixed, k)[0],
                0x0723_0203
            );
        }
        // The bug variant differs where the spline code is compiled in, and only there.
        assert_ne!(
            spirv("stroke.vert", Variant::Fixed),
            spirv("stroke.vert", Variant::BookFractBug)
        );
        for kind in crate::CurveKind::ALL {
            let (fixed, bug) = (
                spirv_for_kind("eval.comp", Variant::Fixed, kind.gpu_id()),
                spirv_for_kind("eval.comp", Variant::BookFractBug, kind.gpu_id()),
            );
            assert_eq!(fixed != bug, kind.is_spline(), "eval.comp for {kind}");
        }
    }
}
