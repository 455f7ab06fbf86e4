use std::path::Path;

/// Archives from Debian 12's glslang-dev (12.0) and spirv-tools (2023.1), in dependency order.
const ARCHIVES: &[&str] = &[
    "glslang",
    "MachineIndependent",
    "GenericCodeGen",
    "OSDependent",
    "OGLCompiler",
    "HLSL",
    "SPIRV",
    "glslang-default-resource-limits",
    "SPIRV-Tools-opt",
    "SPIRV-Tools",
];

fn main() {
    let dir = std::env::var("SHADERC_DEBIAN_LIB_DIR")
        .unwrap_or_else(|_| "/usr/lib/x86_64-linux-gnu".to_string());
    println!("cargo:rerun-if-env-changed=SHADERC_DEBIAN_LIB_DIR");
    println!("cargo:rerun-if-env-changed=SHADERC_LIB_DIR");
    // Only Debian's under-linked shared library needs the fix. Elsewhere (another system,
    // SHADERC_LIB_DIR pointing at a complete shaderc, or shaderc built from source: feature
    // `off`) there is nothing to add.
    let debian_shaderc = Path::new(&dir).join("libshaderc.so").exists()
        && std::env::var_os("SHADERC_LIB_DIR").is_none()
        && std::env::var_os("CARGO_FEATURE_OFF").is_none();
    if !debian_shaderc {
        return;
    }
    let missing: Vec<_> = ARCHIVES
        .iter()
        .filter(|a| !Path::new(&dir).join(format!("lib{a}.a")).exists())
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "shaderc-debian-link: missing static archives {missing:?} in {dir}.\n\
             Install them with: apt-get install -y libshaderc-dev glslang-dev spirv-tools\n\
             (or run scripts/setup.sh), or build shaderc from source with\n\
             `cargo build --no-default-features --features shaderc-from-source` (needs cmake)."
        );
        std::process::exit(1);
    }
    println!("cargo:rustc-link-search=native={dir}");
    for a in ARCHIVES {
        println!("cargo:rustc-link-lib=static:+whole-archive={a}");
    }
}
