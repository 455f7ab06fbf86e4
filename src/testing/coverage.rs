//! Coverage comparisons of images of the same drawing from different renderers, used by the
//! tests against tiny-skia and resvg and by the benchmark's checks at scale.

use image::RgbaImage;

/// Pixels whose ink coverage (black on white: 1 - luma) exceeds `coverage`.
pub fn inked(img: &RgbaImage, coverage: f32) -> Vec<bool> {
    img.pixels()
        .map(|p| {
            let [r, g, b, _] = p.0;
            let luma = (f32::from(r) + f32::from(g) + f32::from(b)) / (3.0 * 255.0);
            1.0 - luma > coverage
        })
        .collect()
}

/// Pixels of `a` more than half covered with no pixel of `b` at least a quarter covered
/// within 1 px (Chebyshev), and vice versa; and the count of `a`'s inked pixels. The two
/// thresholds keep a stroke edge that falls exactly on a pixel boundary (50% coverage in two
/// rows, which 4x MSAA and analytic coverage round differently) from counting as a miss.
pub fn mismatches(a: &RgbaImage, b: &RgbaImage) -> (usize, usize, usize) {
    let (w, h) = (a.width() as i64, a.height() as i64);
    let (ia, ib) = (inked(a, 0.5), inked(b, 0.5));
    let (wa, wb) = (inked(a, 0.25), inked(b, 0.25));
    let near = |m: &[bool], x: i64, y: i64| {
        (-1..=1).any(|dy| {
            (-1..=1).any(|dx| {
                let (u, v) = (x + dx, y + dy);
                u >= 0 && v >= 0 && u < w && v < h && m[(v * w + u) as usize]
            })
        })
    };
    let mut out = (0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            out.2 += usize::from(ia[i]);
            if ia[i] && !near(&wb, x, y) {
                out.0 += 1;
            }
            if ib[i] && !near(&wa, x, y) {
                out.1 += 1;
            }
        }
    }
    out
}
