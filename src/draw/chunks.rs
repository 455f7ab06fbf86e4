//! How a render's work is split to fit the device's bindings (pure, tested without a GPU).
//!
//! * Evaluation: the stroke samples of all curves live in one buffer, but one storage-buffer
//!   binding (`maxStorageBufferRange`, 128 MiB on lavapipe: 8 Mi samples) bounds what one
//!   `eval.comp` dispatch writes, so runs of whole curves are evaluated through their own
//!   binding ranges ([`eval_chunks`]).
//! * Rasterization: the tile lists and the image are bound per band of tile rows
//!   ([`bands`]), each band within one texel buffer's entries and one storage range.
//!
//! Chunks change only which binding a value goes through, never an operation on it, and
//! every pixel is still stroked by one invocation walking its tile's whole list, so a
//! chunked render equals the unchunked one bit for bit (`tests/gpu/render.rs`, forced small
//! chunks).

use crate::shader_types::CurveDesc;
use std::ops::Range;

/// A run of whole curves whose samples `eval.comp` writes through one binding, which starts
/// at sample `base` (aligned down for the device) and ends at `end`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct EvalChunk {
    /// Indices of the curves.
    pub curves: Range<u32>,
    /// The binding's first sample (`EvalPush::sample_base`).
    pub base: u64,
    /// One past the run's last sample.
    pub end: u64,
}

impl EvalChunk {
    /// The binding's range, bytes (16 a sample).
    pub fn bytes(&self) -> (u64, u64) {
        (self.base * 16, (self.end - self.base) * 16)
    }
}

/// Runs of consecutive curves whose bindings span at most `max_samples` samples, each starting
/// at a multiple of `align` samples. A curve larger than `max_samples` (only when a test
/// forces a small limit: one curve's [`crate::limits::MAX_SAMPLES`] fit any device's range)
/// is a run of its own.
pub(crate) fn eval_chunks(descs: &[CurveDesc], max_samples: u64, align: u64) -> Vec<EvalChunk> {
    let mut chunks = Vec::new();
    let mut i = 0;
    while i < descs.len() {
        let first = u64::from(descs[i].first_sample);
        let base = first - first % align;
        let mut end = first + u64::from(descs[i].sample_count);
        let mut j = i + 1;
        while j < descs.len() {
            let e = u64::from(descs[j].first_sample) + u64::from(descs[j].sample_count);
            if e - base > max_samples {
                break;
            }
            end = e;
            j += 1;
        }
        chunks.push(EvalChunk {
            curves: i as u32..j as u32,
            base,
            end,
        });
        i = j;
    }
    chunks
}

/// A band of tile rows rasterized by one dispatch: its tiles' entries and its image rows, each
/// in a buffer of their own.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Band {
    /// Tile rows.
    pub rows: Range<u32>,
    /// Indices of the band's entries among all tiles' (`tile_start` values).
    pub entries: Range<u32>,
    /// The band's first pixel.
    pub pixel_base: u64,
    /// One past the band's last pixel.
    pub pixel_end: u64,
}

/// The tile grid and image a render's bands cut.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub width: u32,
    pub height: u32,
}

/// What one band may bind.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BandLimits {
    /// Entries of one band's lists (one texel buffer).
    pub entries: u64,
    /// Pixels of one band's image (one storage-buffer range, 4 bytes a pixel).
    pub pixels: u64,
}

/// Consecutive bands of whole tile rows covering the grid, as few as the limits allow
/// (`starts` from [`crate::draw::tiles::Bins::starts`]). None when one tile row alone has more
/// entries than a band may bind.
pub(crate) fn bands(starts: &[u32], grid: Grid, limits: BandLimits) -> Option<Vec<Band>> {
    let row_start = |r: u32| starts[(r * grid.tiles_x) as usize];
    let pixel =
        |r: u32| u64::from((r * crate::draw::tiles::TILE).min(grid.height)) * u64::from(grid.width);
    let mut bands = Vec::new();
    let mut r0 = 0;
    while r0 < grid.tiles_y {
        let pixel_base = pixel(r0);
        let fits = |r1: u32| {
            u64::from(row_start(r1) - row_start(r0)) <= limits.entries
                && pixel(r1) - pixel_base <= limits.pixels
        };
        if !fits(r0 + 1) {
            return None;
        }
        let mut r1 = r0 + 1;
        while r1 < grid.tiles_y && fits(r1 + 1) {
            r1 += 1;
        }
        bands.push(Band {
            rows: r0..r1,
            entries: row_start(r0)..row_start(r1),
            pixel_base,
            pixel_end: pixel(r1),
        });
        r0 = r1;
    }
    Some(bands)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn desc(first_sample: u32, sample_count: u32) -> CurveDesc {
        CurveDesc {
            first_sample,
            sample_count,
            ..CurveDesc::default()
        }
    }

    #[test]
    fn eval_chunks_take_whole_curves_within_the_range() {
        let descs = [
            desc(0, 10),
            desc(10, 30),
            desc(40, 5),
            desc(45, 100),
            desc(145, 1),
        ];
        assert_eq!(
            eval_chunks(&descs, 1000, 1),
            [EvalChunk {
                curves: 0..5,
                base: 0,
                end: 146
            }]
        );
        let c = eval_chunks(&descs, 40, 1);
        assert_eq!(
            c,
            [
                EvalChunk {
                    curves: 0..2,
                    base: 0,
                    end: 40
                },
                EvalChunk {
                    curves: 2..3,
                    base: 40,
                    end: 45
                },
                EvalChunk {
                    curves: 3..4,
                    base: 45,
                    end: 145
                },
                EvalChunk {
                    curves: 4..5,
                    base: 145,
                    end: 146
                },
            ]
        );
        // Aligned bases: a chunk's binding starts before its first curve.
        let c = eval_chunks(&descs, 40, 16);
        assert_eq!(
            c[1],
            EvalChunk {
                curves: 2..3,
                base: 32,
                end: 45
            }
        );
        assert!(c.iter().all(|c| c.base % 16 == 0));
        // Every curve in exactly one chunk, in order.
        let all: Vec<u32> = c.iter().flat_map(|c| c.curves.clone()).collect();
        assert_eq!(all, [0, 1, 2, 3, 4]);
        assert!(eval_chunks(&[], 10, 1).is_empty());
    }

    #[test]
    fn bands_split_rows_at_the_limits() {
        // 2 tiles a row, 4 rows; entries per tile 1, 2 | 3, 0 | 5, 5 | 1, 1.
        let counts = [1, 2, 3, 0, 5, 5, 1, 1];
        let mut starts = vec![0u32];
        for c in counts {
            starts.push(starts.last().unwrap() + c);
        }
        let grid = Grid {
            tiles_x: 2,
            tiles_y: 4,
            width: 16,
            height: 30,
        };
        let wide = BandLimits {
            entries: 100,
            pixels: 1 << 20,
        };
        let one = bands(&starts, grid, wide).unwrap();
        assert_eq!(
            one,
            [Band {
                rows: 0..4,
                entries: 0..18,
                pixel_base: 0,
                pixel_end: 480
            }]
        );
        let b = bands(
            &starts,
            grid,
            BandLimits {
                entries: 10,
                ..wide
            },
        )
        .unwrap();
        // Rows hold 3, 3, 10 and 2 entries.
        let rows: Vec<_> = b.iter().map(|b| b.rows.clone()).collect();
        assert_eq!(rows, [0..2, 2..3, 3..4]);
        assert_eq!(b[1].entries, 6..16);
        // The last row is cut at the image's height (30, not 32).
        assert_eq!((b[2].pixel_base, b[2].pixel_end), (384, 480));
        // A row of 10 entries cannot go into bands of 9.
        assert!(bands(&starts, grid, BandLimits { entries: 9, ..wide }).is_none());
        // 128 pixels a band: one tile row of 16 pixels each.
        let b = bands(
            &starts,
            grid,
            BandLimits {
                pixels: 128,
                ..wide
            },
        )
        .unwrap();
        assert_eq!(b.len(), 4);
        assert_eq!((b[1].pixel_base, b[1].pixel_end), (128, 256));
        assert!(b.iter().all(|b| b.pixel_end - b.pixel_base <= 128));
    }
}
