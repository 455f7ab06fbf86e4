//! Built without the `flip` feature: `--metric flip` is an error.
use image::RgbaImage;

/// Always an error: FLIP is not in this build.
pub fn mean_error(_: &RgbaImage, _: &RgbaImage) -> Result<(f32, RgbaImage), String> {
    Err("this vkcurves was built without the `flip` feature (NVIDIA FLIP)".into())
}
