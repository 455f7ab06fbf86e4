//! Binning stroke segments into 8x8-pixel tiles for `glsl/raster.comp`: for every segment
//! (two consecutive samples of a curve) or disc (a lone sample, or a sample of a dot overlay),
//! the tiles its capsule's coverage can reach, listed per tile in draw order.

use crate::shader_types::FLAG_DISCS;
use glam::Vec4;

/// Tile side in pixels (`raster.comp`'s workgroup size).
pub const TILE: u32 = 8;
/// Entry flag: a disc at this sample alone.
pub const DISC: u32 = 0x8000_0000;

/// One curve as the binner sees it: where its samples are and how wide it is drawn.
#[derive(Clone, Copy, Debug)]
pub struct CurveSpan {
    /// Index of its first sample in the samples buffer.
    pub first_sample: u32,
    /// Its samples.
    pub sample_count: u32,
    /// Half its stroke width, pixels: how far its capsules reach.
    pub half_width: f32,
    /// `CurveDesc::flags` ([`crate::shader_types::FLAG_DISCS`]: a disc per sample, no segments).
    pub flags: u32,
}

/// The tile lists of one run of curves: `entries[start[t]..start[t + 1]]` for tile t.
#[derive(Clone, Debug, Default, PartialEq)]
struct Run {
    start: Vec<u32>,
    entries: Vec<u32>,
}

/// The tile lists (row-major tiles), kept as the lists of consecutive runs of curves so that
/// joining them can write straight into the GPU's buffer ([`Bins::write_entries`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bins {
    /// Tiles per row.
    pub tiles_x: u32,
    /// Tile rows.
    pub tiles_y: u32,
    runs: Vec<Run>,
}

impl Bins {
    /// Entries over all tiles.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.runs.iter().map(|r| r.entries.len()).sum()
    }

    /// `starts()[t]..starts()[t + 1]` indexes tile t's entries in [`Bins::write_entries`]'s
    /// output.
    pub fn starts(&self) -> Vec<u32> {
        let tiles = (self.tiles_x * self.tiles_y) as usize;
        let mut start = Vec::with_capacity(tiles + 1);
        let mut at = 0;
        for t in 0..tiles {
            start.push(at);
            at += self
                .runs
                .iter()
                .map(|r| r.start[t + 1] - r.start[t])
                .sum::<u32>();
        }
        start.push(at);
        start
    }

    /// Writes every tile's entries, tile after tile, runs in order within a tile, into
    /// `out` (of [`Bins::len`] entries).
    #[cfg(test)]
    pub fn write_entries(&self, out: &mut [u32]) {
        self.write_entries_of(0..(self.tiles_x * self.tiles_y) as usize, out);
    }

    /// [`Bins::write_entries`] for the tiles in `tiles` only (a band of rows), into `out` of
    /// their entries' count.
    pub fn write_entries_of(&self, tiles: std::ops::Range<usize>, out: &mut [u32]) {
        let mut at = 0;
        for t in tiles {
            for r in &self.runs {
                let list = &r.entries[r.start[t] as usize..r.start[t + 1] as usize];
                out[at..at + list.len()].copy_from_slice(list);
                at += list.len();
            }
        }
    }

    #[cfg(test)]
    /// Tile `t`'s entries (for tests).
    pub fn tile(&self, t: usize) -> Vec<u32> {
        self.runs
            .iter()
            .flat_map(|r| r.entries[r.start[t] as usize..r.start[t + 1] as usize].to_vec())
            .collect()
    }
}

/// Tile ranges (x0..=x1, y0..=y1) a capsule from `a` to `b` of radius `r` can touch, or
/// None when it lies wholly outside the image or has an end outside the depth range [0, 1]
/// (the whole segment is dropped; the quad path clips it part-way instead, so 3D curves
/// crossing the near or far plane differ there by up to one segment).
fn reach(a: Vec4, b: Vec4, r: f32, tiles_x: u32, tiles_y: u32) -> Option<[u32; 4]> {
    // Coverage reaches half a pixel past the edge; pixel centers are at +0.5.
    let pad = r + 0.5;
    if !(a.z >= 0.0 && a.z <= 1.0 && b.z >= 0.0 && b.z <= 1.0) {
        return None;
    }
    let lo = a.truncate().truncate().min(b.truncate().truncate()) - pad;
    let hi = a.truncate().truncate().max(b.truncate().truncate()) + pad;
    let size = TILE as f32;
    let (w, h) = ((tiles_x * TILE) as f32, (tiles_y * TILE) as f32);
    if !(hi.x >= 0.0 && hi.y >= 0.0 && lo.x < w && lo.y < h) {
        return None;
    }
    let t = |v: f32, n: u32| ((v / size).floor().max(0.0) as u32).min(n - 1);
    Some([
        t(lo.x, tiles_x),
        t(hi.x, tiles_x),
        t(lo.y, tiles_y),
        t(hi.y, tiles_y),
    ])
}

/// Whether the capsule `a`-`b` of coverage radius `pad` can reach tile (x, y): the distance
/// from the tile's center to the segment is at most `pad` plus the tile's half-diagonal. Cuts
/// the bounding rectangle of a diagonal segment down to the tiles along it.
fn touches(a: glam::Vec2, b: glam::Vec2, pad: f32, x: u32, y: u32) -> bool {
    let half = TILE as f32 / 2.0;
    let c = glam::Vec2::new(x as f32, y as f32) * TILE as f32 + half;
    let ab = b - a;
    let h = ((c - a).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
    (c - a - ab * h).length() <= pad + half * std::f32::consts::SQRT_2
}

/// Bins every segment and disc of `curves` (in order) for a `width` x `height` image.
/// `samples` holds (pixel x, pixel y, depth, -) per sample. Returns None if the lists would
/// exceed `max_entries` in all (very wide strokes over many samples), found by counting
/// before anything is allocated, so the caller can draw another way. Runs on every core:
/// each bins a run of curves, and the runs' lists are joined tile by tile, in order.
pub fn bin(
    samples: &[Vec4],
    curves: &[CurveSpan],
    width: u32,
    height: u32,
    max_entries: usize,
) -> Option<Bins> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(8));
    let total: u64 = curves.iter().map(|c| u64::from(c.sample_count)).sum();
    let threads = if total < 65_536 { 1 } else { threads };
    bin_with_threads(samples, curves, width, height, max_entries, threads)
}

/// [`bin`] on `threads` runs of curves with about equal sample counts.
fn bin_with_threads(
    samples: &[Vec4],
    curves: &[CurveSpan],
    width: u32,
    height: u32,
    max_entries: usize,
    threads: usize,
) -> Option<Bins> {
    let grid = Grid {
        tiles_x: width.div_ceil(TILE),
        tiles_y: height.div_ceil(TILE),
    };
    let total: u64 = curves.iter().map(|c| u64::from(c.sample_count)).sum();
    let mut runs = Vec::new();
    let mut start = 0;
    let mut acc = 0u64;
    for (i, c) in curves.iter().enumerate() {
        acc += u64::from(c.sample_count);
        if acc * threads as u64 >= total * (runs.len() as u64 + 1) {
            runs.push(&curves[start..=i]);
            start = i + 1;
        }
    }
    if start < curves.len() || runs.is_empty() {
        runs.push(&curves[start..]);
    }
    let in_parallel = |f: &(dyn Fn(&[CurveSpan]) -> Run + Sync)| -> Vec<Run> {
        if runs.len() == 1 {
            return vec![f(runs[0])];
        }
        std::thread::scope(|scope| {
            let handles: Vec<_> = runs.iter().map(|run| scope.spawn(|| f(run))).collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("binning thread"))
                .collect()
        })
    };
    // Count first, so that an oversized result is refused before it is allocated.
    let counted = in_parallel(&|run| grid.count(samples, run));
    let entries: usize = counted.iter().map(|r| r.entries.capacity()).sum();
    if entries > max_entries {
        return None;
    }
    let mut filled = Vec::with_capacity(runs.len());
    std::thread::scope(|scope| {
        let handles: Vec<_> = runs
            .iter()
            .zip(counted)
            .map(|(run, counted)| scope.spawn(|| grid.fill(samples, run, counted)))
            .collect();
        filled.extend(
            handles
                .into_iter()
                .map(|h| h.join().expect("binning thread")),
        );
    });
    Some(Bins {
        tiles_x: grid.tiles_x,
        tiles_y: grid.tiles_y,
        runs: filled,
    })
}

/// The tile grid of an image.
#[derive(Clone, Copy)]
struct Grid {
    tiles_x: u32,
    tiles_y: u32,
}

impl Grid {
    /// Calls `f(entry, tile)` for every tile each segment or disc of `curves` reaches.
    fn each(&self, samples: &[Vec4], curves: &[CurveSpan], f: &mut dyn FnMut(u32, u32)) {
        let (tiles_x, tiles_y) = (self.tiles_x, self.tiles_y);
        let mut visit = |e: u32, a: Vec4, b: Vec4, r: f32| {
            if let Some([x0, x1, y0, y1]) = reach(a, b, r, tiles_x, tiles_y) {
                let (a2, b2) = (a.truncate().truncate(), b.truncate().truncate());
                let small = x1 - x0 <= 1 && y1 - y0 <= 1;
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        if small || touches(a2, b2, r + 0.5, x, y) {
                            f(e, y * tiles_x + x);
                        }
                    }
                }
            }
        };
        for c in curves {
            let first = c.first_sample;
            let n = c.sample_count;
            if c.flags & FLAG_DISCS != 0 || n <= 1 {
                for g in first..first + n {
                    let s = samples[g as usize];
                    visit(g | DISC, s, s, c.half_width);
                }
            } else {
                for g in first..first + n - 1 {
                    visit(
                        g,
                        samples[g as usize],
                        samples[g as usize + 1],
                        c.half_width,
                    );
                }
            }
        }
    }

    /// A run with its per-tile starts and room (capacity) for its entries, none written yet.
    fn count(&self, samples: &[Vec4], curves: &[CurveSpan]) -> Run {
        let tiles = (self.tiles_x * self.tiles_y) as usize;
        let mut start = vec![0u32; tiles + 1];
        let mut total = 0usize;
        self.each(samples, curves, &mut |_, t| {
            start[t as usize + 1] += 1;
            total += 1;
        });
        for t in 0..tiles {
            start[t + 1] += start[t];
        }
        Run {
            start,
            entries: Vec::with_capacity(total),
        }
    }

    /// Writes the entries of a run that [`Grid::count`] sized.
    fn fill(&self, samples: &[Vec4], curves: &[CurveSpan], counted: Run) -> Run {
        let Run { start, mut entries } = counted;
        entries.resize(*start.last().unwrap() as usize, 0);
        let mut next = start.clone();
        self.each(samples, curves, &mut |e, t| {
            let t = t as usize;
            entries[next[t] as usize] = e;
            next[t] += 1;
        });
        Run { start, entries }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_segments_in_order_and_skips_what_cannot_show() {
        let s = |x: f32, y: f32| Vec4::new(x, y, 0.5, 0.0);
        // Curve 0: a segment inside tile (0, 0); curve 1: one from tile (0,0) to (2,0);
        // curve 2: a disc in tile (1, 1); curve 3: outside the image; curve 4: beyond far.
        let samples = [
            s(2.0, 2.0),
            s(4.0, 4.0),
            s(3.0, 3.0),
            s(20.0, 3.0),
            s(12.0, 12.0),
            s(-50.0, 3.0),
            s(-40.0, 3.0),
            Vec4::new(3.0, 3.0, 1.5, 0.0),
            Vec4::new(4.0, 3.0, 1.5, 0.0),
        ];
        let span = |first_sample, sample_count, flags| CurveSpan {
            first_sample,
            sample_count,
            half_width: 1.0,
            flags,
        };
        let curves = [
            span(0, 2, 0),
            span(2, 2, 0),
            span(4, 1, 0),
            span(5, 2, 0),
            span(7, 2, 0),
        ];
        let b = bin(&samples, &curves, 24, 16, 1000).unwrap();
        assert_eq!((b.tiles_x, b.tiles_y), (3, 2));
        let tile = |x: u32, y: u32| b.tile((y * b.tiles_x + x) as usize);
        assert_eq!(tile(0, 0), [0, 2]);
        assert_eq!(tile(1, 0), [2]);
        assert_eq!(tile(2, 0), [2]);
        // The disc at (12, 12) with radius 1.5 reaches x 10.5..13.5: tile (1, 1) only.
        assert_eq!(tile(1, 1), [4 | DISC]);
        assert_eq!(tile(0, 1), Vec::<u32>::new());
        assert_eq!(b.starts(), [0, 2, 3, 4, 4, 5, 5]);
        assert!(bin(&samples, &curves, 24, 16, 4).is_none());
    }

    /// The parallel binner gives the serial one's lists exactly.
    #[test]
    fn parallel_equals_serial() {
        let mut rng = crate::cpu::testing::Rng::new(9);
        let mut samples = Vec::new();
        let mut curves = Vec::new();
        for i in 0..700 {
            let n = 1 + (i % 5) * 60;
            curves.push(CurveSpan {
                first_sample: samples.len() as u32,
                sample_count: n,
                half_width: rng.range(0.2, 6.0) as f32,
                flags: if i % 97 == 0 { FLAG_DISCS } else { 0 },
            });
            let mut p = glam::Vec2::new(rng.range(0.0, 300.0) as f32, rng.range(0.0, 200.0) as f32);
            for _ in 0..n {
                p += glam::Vec2::new(rng.range(-4.0, 4.0) as f32, rng.range(-4.0, 4.0) as f32);
                samples.push(Vec4::new(p.x, p.y, 0.5, 0.0));
            }
        }
        let serial = bin_with_threads(&samples, &curves, 300, 200, usize::MAX, 1).unwrap();
        let parallel = bin_with_threads(&samples, &curves, 300, 200, usize::MAX, 4).unwrap();
        assert!(serial.len() > 100_000);
        assert_eq!(parallel.runs.len(), 4);
        // The limit counts all runs together.
        assert!(bin_with_threads(&samples, &curves, 300, 200, serial.len() - 1, 4).is_none());
        assert_eq!(parallel.starts(), serial.starts());
        let written = |b: &Bins| {
            let mut out = vec![0; b.len()];
            b.write_entries(&mut out);
            out
        };
        assert_eq!(written(&parallel), written(&serial));
    }
}
