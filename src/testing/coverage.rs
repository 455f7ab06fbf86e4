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

/// Pixels of `a` with no pixel of `b` within 1 px (Chebyshev) whose colour is within `tol`
/// in every channel (RGBA, 0-255), and vice versa; and the pixels compared. Unlike
/// [`mismatches`], a wrong colour, a wrong fill rule or a missing translucent layer fails
/// even where the shape's outline is right.
pub fn color_mismatches(a: &RgbaImage, b: &RgbaImage, tol: u8) -> (usize, usize, usize) {
    assert_eq!(a.dimensions(), b.dimensions(), "images of one drawing");
    let (w, h) = (a.width() as i64, a.height() as i64);
    let close = |p: [u8; 4], q: [u8; 4]| p.iter().zip(&q).all(|(x, y)| x.abs_diff(*y) <= tol);
    let unmatched = |a: &RgbaImage, b: &RgbaImage| {
        let mut n = 0;
        for y in 0..h {
            for x in 0..w {
                let p = a.get_pixel(x as u32, y as u32).0;
                let found = (-1..=1).any(|dy| {
                    (-1..=1).any(|dx| {
                        let (u, v) = (x + dx, y + dy);
                        u >= 0
                            && v >= 0
                            && u < w
                            && v < h
                            && close(p, b.get_pixel(u as u32, v as u32).0)
                    })
                });
                n += usize::from(!found);
            }
        }
        n
    };
    (unmatched(a, b), unmatched(b, a), (w * h) as usize)
}

/// `big` box-filtered by `factor` in each direction (its size a multiple of `factor`): the
/// supersampled reference of an image `factor` times smaller. Averages premultiplied colour.
pub fn box_filter(big: &RgbaImage, factor: u32) -> RgbaImage {
    let (w, h) = (big.width() / factor, big.height() / factor);
    RgbaImage::from_fn(w, h, |x, y| {
        let mut sum = [0f64; 4];
        for v in 0..factor {
            for u in 0..factor {
                let p = big
                    .get_pixel(x * factor + u, y * factor + v)
                    .0
                    .map(f64::from);
                let a = p[3] / 255.0;
                for c in 0..3 {
                    sum[c] += p[c] * a;
                }
                sum[3] += p[3];
            }
        }
        let n = f64::from(factor * factor);
        let a = sum[3] / n;
        let un = |c: f64| {
            if a > 0.0 {
                (c / n / (a / 255.0)).round().clamp(0.0, 255.0) as u8
            } else {
                0
            }
        };
        image::Rgba([un(sum[0]), un(sum[1]), un(sum[2]), a.round() as u8])
    })
}

/// The largest and the 99.9th-percentile per-pixel difference (the largest of a pixel's four
/// channels, 0-255) between two images of one drawing.
pub fn channel_errors(a: &RgbaImage, b: &RgbaImage) -> (u8, u8) {
    assert_eq!(a.dimensions(), b.dimensions(), "images of one drawing");
    let mut d: Vec<u8> = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| {
            p.0.iter()
                .zip(&q.0)
                .map(|(x, y)| x.abs_diff(*y))
                .max()
                .unwrap_or(0)
        })
        .collect();
    d.sort_unstable();
    let p999 = d[((d.len() - 1) as f64 * 0.999).round() as usize];
    (d.last().copied().unwrap_or(0), p999)
}
