//! Debian 12's `libshaderc.so` (libshaderc1 2023.2) leaves glslang's and SPIRV-Tools' symbols
//! undefined instead of depending on their shared libraries, which Debian does not ship. Linking
//! anything against it then fails with `undefined reference: glslang::TShader::...`.
//!
//! This crate's build script adds the static archives from `glslang-dev` and `spirv-tools` with
//! `+whole-archive`. Whole-archive matters: the symbols are wanted by the shared library, not by
//! our objects, so a plain static link drops the objects it sees no use for and the program
//! builds, then crashes in glslang at run time.
//!
//! Reference [`LINKED`] from the crate that links shaderc so this crate's link flags are used.

/// Referenced by `build.rs` of vkcurves so that rustc keeps this crate (and its link flags).
pub const LINKED: bool = true;
