//! Image comparison for golden-image tests: a per-channel tolerance and a budget of pixels
//! allowed to exceed it.
//!
//! Why this metric: on one driver our renders are deterministic, so a reference made there
//! compares exactly. Across drivers, what legitimately changes is the coverage of edge
//! samples (FMA-contracted curve evaluation moves a stroke edge by a fraction of a pixel),
//! which flips a few edge pixels by one MSAA step (1/4 of the color difference), never the
//! interior. A small tolerance absorbs rounding; the budget absorbs a few flipped edge pixels
//! while a shifted, widened, recolored or broken curve changes many pixels by a lot.

use image::{Rgba, RgbaImage};
use std::fmt;
use thiserror::Error;

/// When two images match.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Threshold {
    /// A pixel differs if any channel differs by more than this (0..=255).
    pub tolerance: u8,
    /// How many differing pixels are allowed.
    pub budget: Budget,
}

/// Allowed differing pixels: a count or a fraction of all pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// A number of pixels.
    Pixels(u64),
    /// Percent of the image's pixels.
    Percent(f64),
}

impl Budget {
    /// The allowed count for an image of `total` pixels (a percentage rounds down).
    pub fn pixels(self, total: u64) -> u64 {
        match self {
            Budget::Pixels(n) => n,
            Budget::Percent(p) => (p / 100.0 * total as f64).floor() as u64,
        }
    }

    /// Parses `25` (pixels) or `0.1%` (of the image).
    pub fn parse(s: &str) -> Option<Budget> {
        match s.strip_suffix('%') {
            Some(p) => {
                let p = p.trim();
                // A nonzero number too small for f64 (1e-400) reads as 0: refused like one
                // too large, not taken as a budget of 0.
                let mantissa = p.split(['e', 'E']).next().unwrap_or(p);
                let nonzero = mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b));
                p.parse::<f64>()
                    .ok()
                    .filter(|v| (0.0..=100.0).contains(v) && (*v != 0.0 || !nonzero))
                    .map(Budget::Percent)
            }
            None => s.trim().parse().ok().map(Budget::Pixels),
        }
    }
}

impl fmt::Display for Budget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Budget::Pixels(n) => write!(f, "{n} px"),
            Budget::Percent(p) => write!(f, "{p}%"),
        }
    }
}

impl Default for Threshold {
    /// Exact up to 2/255 per channel, with 0.05% of the pixels allowed to differ more.
    fn default() -> Self {
        Threshold {
            tolerance: 2,
            budget: Budget::Percent(0.05),
        }
    }
}

/// Why two images cannot be compared.
#[derive(Debug, Error, PartialEq)]
pub enum CompareError {
    /// They differ in size, so no pixel corresponds.
    #[error(
        "images differ in size: expected {}x{}, actual {}x{}",
        expected.0,
        expected.1,
        actual.0,
        actual.1
    )]
    Size {
        /// The expected image's width and height.
        expected: (u32, u32),
        /// The actual image's.
        actual: (u32, u32),
    },
}

/// What a comparison found.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Pixels with a channel difference above the tolerance.
    pub differing: u64,
    /// Differing pixels allowed.
    pub allowed: u64,
    /// Largest channel difference anywhere.
    pub max_channel_diff: u8,
    /// Mean absolute channel difference over all pixels and channels.
    pub mean_abs_diff: f64,
    /// The threshold it was judged by.
    pub threshold: Threshold,
}

impl Comparison {
    /// Within the threshold: no more differing pixels than allowed.
    pub fn matches(&self) -> bool {
        self.differing <= self.allowed
    }
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let total = u64::from(self.width) * u64::from(self.height);
        write!(
            f,
            "{}: {} of {} pixels differ by more than {} (allowed {}, budget {}); max channel difference {}, mean {:.4}",
            if self.matches() { "match" } else { "MISMATCH" },
            self.differing,
            total,
            self.threshold.tolerance,
            self.allowed,
            self.threshold.budget,
            self.max_channel_diff,
            self.mean_abs_diff
        )
    }
}

/// Compares `actual` against `expected`.
pub fn compare(
    expected: &RgbaImage,
    actual: &RgbaImage,
    threshold: Threshold,
) -> Result<Comparison, CompareError> {
    if expected.dimensions() != actual.dimensions() {
        return Err(CompareError::Size {
            expected: expected.dimensions(),
            actual: actual.dimensions(),
        });
    }
    let (mut differing, mut max, mut sum) = (0u64, 0u8, 0u64);
    for (e, a) in expected.pixels().zip(actual.pixels()) {
        let d = channel_diff(e, a);
        max = max.max(d);
        sum +=
            e.0.iter()
                .zip(a.0)
                .map(|(&x, y)| u64::from(x.abs_diff(y)))
                .sum::<u64>();
        if d > threshold.tolerance {
            differing += 1;
        }
    }
    let total = u64::from(expected.width()) * u64::from(expected.height());
    Ok(Comparison {
        width: expected.width(),
        height: expected.height(),
        differing,
        allowed: threshold.budget.pixels(total),
        max_channel_diff: max,
        mean_abs_diff: sum as f64 / (4 * total.max(1)) as f64,
        threshold,
    })
}

fn channel_diff(e: &Rgba<u8>, a: &Rgba<u8>) -> u8 {
    e.0.iter()
        .zip(a.0)
        .map(|(&x, y)| x.abs_diff(y))
        .max()
        .unwrap_or(0)
}

/// A picture of the differences: the expected image faded to light gray, with pixels over the
/// tolerance in red (brighter = larger difference) and pixels within it but not equal in blue.
/// Images of different sizes give the picture of their overlap (the top-left corner both
/// have).
pub fn diff_image(expected: &RgbaImage, actual: &RgbaImage, tolerance: u8) -> RgbaImage {
    let width = expected.width().min(actual.width());
    let height = expected.height().min(actual.height());
    RgbaImage::from_fn(width, height, |x, y| {
        let (e, a) = (expected.get_pixel(x, y), actual.get_pixel(x, y));
        let d = channel_diff(e, a);
        if d > tolerance {
            Rgba([128 + d / 2, 0, 0, 255])
        } else if d > 0 {
            Rgba([0, 0, 255, 255])
        } else {
            let l = (u16::from(e.0[0]) + u16::from(e.0[1]) + u16::from(e.0[2])) / 3;
            let v = (192 + l / 4) as u8;
            Rgba([v, v, v, 255])
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(f: impl Fn(u32, u32) -> [u8; 4]) -> RgbaImage {
        RgbaImage::from_fn(10, 10, |x, y| Rgba(f(x, y)))
    }

    #[test]
    fn tolerance_and_budget() {
        let a = img(|_, _| [100, 100, 100, 255]);
        let b = img(|x, y| {
            if x == 0 && y < 3 {
                [110, 100, 100, 255]
            } else {
                [101, 100, 100, 255]
            }
        });
        let t = |tolerance, budget| Threshold { tolerance, budget };
        let c = compare(&a, &b, t(1, Budget::Pixels(3))).unwrap();
        assert_eq!((c.differing, c.max_channel_diff), (3, 10));
        assert!(c.matches());
        assert!(!compare(&a, &b, t(1, Budget::Pixels(2))).unwrap().matches());
        assert!(!compare(&a, &b, t(0, Budget::Percent(50.0)))
            .unwrap()
            .matches());
        assert!(compare(&a, &b, t(10, Budget::Pixels(0))).unwrap().matches());
        assert!(compare(&a, &a, t(0, Budget::Pixels(0))).unwrap().matches());
        let small = RgbaImage::new(3, 3);
        assert!(matches!(
            compare(&a, &small, Threshold::default()),
            Err(CompareError::Size { .. })
        ));
        let d = diff_image(&a, &b, 1);
        assert_eq!(d.get_pixel(0, 0).0, [133, 0, 0, 255]);
        assert_eq!(d.get_pixel(5, 5).0, [0, 0, 255, 255]);
    }

    #[test]
    fn budgets_parse() {
        assert_eq!(Budget::parse("25"), Some(Budget::Pixels(25)));
        assert_eq!(Budget::parse("0.5%"), Some(Budget::Percent(0.5)));
        assert_eq!(Budget::parse("101%"), None);
        assert_eq!(Budget::parse("x"), None);
        // Out of f64's range either way: refused, not 0 or infinity.
        assert_eq!(Budget::parse("1e400%"), None);
        assert_eq!(Budget::parse("1e-400%"), None);
        assert_eq!(Budget::parse("0e-400%"), Some(Budget::Percent(0.0)));
        assert_eq!(Budget::parse("0.000%"), Some(Budget::Percent(0.0)));
        assert_eq!(Budget::parse("1e-300%"), Some(Budget::Percent(1e-300)));
        assert_eq!(Budget::Percent(1.0).pixels(1000), 10);
    }
}
