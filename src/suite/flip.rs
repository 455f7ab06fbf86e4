//! NVIDIA FLIP (the `nv-flip` crate): a perceptual difference in 0..1 per pixel.
use image::{Rgba, RgbaImage};

/// FLIP compares sRGB color without alpha: each image is composited over white, and,
/// where any pixel is translucent, over black too (the larger mean counts).
pub fn mean_error(expected: &RgbaImage, actual: &RgbaImage) -> Result<(f32, RgbaImage), String> {
    let translucent = expected
        .pixels()
        .chain(actual.pixels())
        .any(|p| p.0[3] < 255);
    let mut best: Option<(f32, nv_flip::FlipImageFloat)> = None;
    for background in [255u8, 0].iter().take(if translucent { 2 } else { 1 }) {
        let flat = |img: &RgbaImage| {
            let rgb = over(img, *background);
            nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &rgb)
        };
        let map = nv_flip::flip(
            flat(expected),
            flat(actual),
            nv_flip::DEFAULT_PIXELS_PER_DEGREE,
        );
        let mean = nv_flip::FlipPool::from_image(&map).mean();
        if best.as_ref().map_or(true, |(m, _)| mean > *m) {
            best = Some((mean, map));
        }
    }
    let (mean, map) = best.expect("one background at least");
    let colored = map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let diff = RgbaImage::from_fn(map.width(), map.height(), |x, y| {
        let i = 3 * (y * map.width() + x) as usize;
        Rgba([colored[i], colored[i + 1], colored[i + 2], 255])
    });
    Ok((mean, diff))
}

fn over(img: &RgbaImage, background: u8) -> Vec<u8> {
    let bg = u32::from(background);
    img.pixels()
        .flat_map(|p| {
            let a = u32::from(p.0[3]);
            let mix = move |c: u8| ((u32::from(c) * a + bg * (255 - a) + 127) / 255) as u8;
            [mix(p.0[0]), mix(p.0[1]), mix(p.0[2])]
        })
        .collect()
}
