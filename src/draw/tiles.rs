//! Binning stroke segments into 8x8-pixel tiles for `glsl/raster.comp`: for every segment
//! (two consecutive samples of a curve) or disc (a lone sample, or a sample of a dot overlay),
//! the tiles its capsule's coverage can reach, listed per tile in draw order.

use super::fill_tiles::list_fill;
pub use super::fill_tiles::FillSpan;
use super::listings::{is_header, Listing, Listings};
pub use super::listings::{CurveSpan, DISC, TILE};
use crate::shader_types::FLAG_DISCS;
use glam::Vec4;

/// The tile lists (row-major tiles), binned in two steps so that neither scatters memory
/// accesses over the whole image: every segment is first listed, with its run of tiles, in
/// each tile row it reaches (per run of curves, one per thread, in draw order; the tiles are
/// counted at the same time), then each row's tiles are filled from that row's listings alone,
/// rows in parallel, straight into the caller's buffer ([`Bins::write_rows`]), so the lists
/// are never held twice.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bins {
    /// Tiles per row.
    pub tiles_x: u32,
    /// Tile rows.
    pub tiles_y: u32,
    /// Per tile row, per run of curves: the listings reaching the row (taken when written).
    rows: Vec<Vec<Listings>>,
    /// `starts[t]..starts[t + 1]` index tile t's entries.
    starts: Vec<u32>,
    /// Per tile, the words listed before its last opaque solid fill header, which are not
    /// written: that header paints every pixel of the tile exactly (`dst = color`, whatever
    /// was under it), so the tile's pixels are the same bits without them.
    dropped: Vec<u32>,
}

impl Bins {
    /// Entries over all tiles.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        *self.starts.last().unwrap_or(&0) as usize
    }

    /// `starts()[t]..starts()[t + 1]` indexes tile t's entries in [`Bins::write_rows`]'s
    /// output.
    pub fn starts(&self) -> &[u32] {
        &self.starts
    }

    /// Writes the entries of the tile rows in `rows`, tile after tile, into `out` (of their
    /// count: `starts[rows.end * tiles_x] - starts[rows.start * tiles_x]`), rows spread over
    /// the cores. Each row's listings are freed once written, so the lists' memory moves
    /// into `out` instead of being held twice; each row can be written once.
    pub fn write_rows(&mut self, rows: std::ops::Range<u32>, out: &mut [u32]) {
        let tx = self.tiles_x as usize;
        let starts = &self.starts;
        // Split `out` into each row's part, then hand runs of rows to threads.
        let mut parts = Vec::with_capacity(rows.len());
        let mut rest = out;
        let listed = &mut self.rows[rows.start as usize..rows.end as usize];
        for (r, listings) in rows.zip(listed) {
            let row0 = r as usize * tx;
            let n = (starts[row0 + tx] - starts[row0]) as usize;
            let (part, tail) = rest.split_at_mut(n);
            let dropped = &self.dropped[row0..row0 + tx];
            parts.push((
                &starts[row0..row0 + tx],
                dropped,
                std::mem::take(listings),
                part,
            ));
            rest = tail;
        }
        debug_assert!(rest.is_empty());
        let work: usize = parts.iter().map(|(_, _, _, p)| p.len()).sum();
        let per = parts.len().div_ceil(worker_threads(work as u64)).max(1);
        std::thread::scope(|scope| {
            for group in parts.chunks_mut(per) {
                scope.spawn(move || {
                    for (starts, dropped, listings, part) in group.iter_mut() {
                        fill_row(starts, dropped, std::mem::take(listings), part);
                    }
                });
            }
        });
    }

    #[cfg(test)]
    /// Every tile's entries (for tests).
    pub fn tiles(mut self) -> Vec<Vec<u32>> {
        let mut all = vec![0; self.len()];
        self.write_rows(0..self.tiles_y, &mut all);
        (0..self.starts.len() - 1)
            .map(|t| all[self.starts[t] as usize..self.starts[t + 1] as usize].to_vec())
            .collect()
    }
}

/// Fills one row's tiles' entries into `out` (the row's part of the lists) from its
/// listings (per run of curves, in draw order); `starts` are the row's tiles' starts, and
/// each tile's first `dropped` words are left out.
fn fill_row(starts: &[u32], dropped: &[u32], listings: Vec<Listings>, out: &mut [u32]) {
    let base = starts[0];
    let mut next: Vec<u32> = starts.iter().map(|s| s - base).collect();
    let mut skip = dropped.to_vec();
    for run in listings {
        for l in run.iter() {
            let header = is_header(l.entry);
            let words = 1 + u32::from(header);
            let (x0, x1) = (usize::from(l.x0), usize::from(l.x1));
            for (at, skip) in next[x0..=x1].iter_mut().zip(&mut skip[x0..=x1]) {
                if *skip > 0 {
                    *skip -= words;
                    continue;
                }
                out[*at as usize] = l.entry;
                *at += 1;
                if header {
                    out[*at as usize] = l.winding as u32;
                    *at += 1;
                }
            }
        }
    }
}

/// Threads for binning `work` items: one below 65,536 (threads would cost more than they
/// save), else every core up to 8.
fn worker_threads(work: u64) -> usize {
    if work < 65_536 {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get().min(8))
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
    // (Non-negative values truncate to their floor: no call to floorf.)
    let t = |v: f32, n: u32| ((v / size).max(0.0) as u32).min(n - 1);
    Some([
        t(lo.x, tiles_x),
        t(hi.x, tiles_x),
        t(lo.y, tiles_y),
        t(hi.y, tiles_y),
    ])
}

/// Which tiles the capsule `a`-`b` of coverage radius `pad` can reach (raster.comp's coverage
/// is nonzero at a pixel center closer to the segment than the half width + 1/2, and `pad` is
/// that), by two tests that hold for every such tile: in its row, the tile's pixel centers
/// lie within `pad` across of the part of the segment within `pad` of the row
/// ([`Reach::row_span`]); and its center lies within `pad` plus the centers' extent along the
/// segment's normal of the segment's line. Both are convex in the tile's column, so a row's
/// tiles that pass form one run. A margin of 1/64 px plus 1e-6 of the ends' coordinates covers
/// the shader's rounding (f32 differences of far-away points cancel their low bits).
#[derive(Clone, Copy, Debug)]
struct Reach {
    a: glam::Vec2,
    b: glam::Vec2,
    pad: f32,
    /// The rounding margin added to `pad`.
    margin: f32,
    /// The segment's unit normal (none for a disc), and how far across it a reached tile's
    /// center may lie.
    normal: Option<(glam::Vec2, f32)>,
    /// `1 / (b - a).y` (infinite for a level segment).
    inv_dy: f32,
}

impl Reach {
    fn new(a: glam::Vec2, b: glam::Vec2, pad: f32) -> Reach {
        let d = b - a;
        let len = d.length();
        let margin = 1.0 / 64.0 + 1e-6 * (a.abs().max_element() + b.abs().max_element());
        let normal = (len > 1e-6).then(|| {
            let n = glam::Vec2::new(-d.y, d.x) / len;
            // A tile's pixel centers lie within 3.5 px of its center in x and in y.
            let across = pad + margin + 3.5 * (n.x.abs() + n.y.abs());
            (n, across)
        });
        Reach {
            a,
            b,
            pad,
            margin,
            normal,
            inv_dy: 1.0 / d.y,
        }
    }

    /// Whether tile (x, y) passes the normal's test.
    fn across(&self, x: u32, y: u32) -> bool {
        self.normal.map_or(true, |(n, across)| {
            let c = glam::Vec2::new(x as f32, y as f32) * TILE as f32 + TILE as f32 / 2.0;
            n.dot(c - self.a).abs() <= across
        })
    }

    /// Whether the capsule can reach tile (x, y).
    #[cfg(test)]
    fn touches(&self, x: u32, y: u32) -> bool {
        self.row_span(y)
            .is_some_and(|(lo, hi)| (lo..=hi).contains(&x))
            && self.across(x, y)
    }

    /// The tile columns `lo..=hi` (perhaps beyond the image) that the capsule can reach in
    /// tile row `y`: those whose pixel centers come within `pad` in x of the part of the
    /// segment within `pad` in y of the row's (with the margin), or None where no part is.
    fn row_span(&self, y: u32) -> Option<(u32, u32)> {
        let (a, b) = (self.a, self.b);
        let reach = self.pad + self.margin;
        let size = TILE as f32;
        let (ylo, yhi) = (y as f32 * size + 0.5 - reach, y as f32 * size + 7.5 + reach);
        let d = b - a;
        let (t0, t1) = if d.y == 0.0 {
            if a.y < ylo || a.y > yhi {
                return None;
            }
            (0.0, 1.0)
        } else {
            let (u, v) = ((ylo - a.y) * self.inv_dy, (yhi - a.y) * self.inv_dy);
            (u.min(v).max(0.0), u.max(v).min(1.0))
        };
        if t0 > t1 {
            return None;
        }
        let (xa, xb) = (a.x + d.x * t0, a.x + d.x * t1);
        let (xmin, xmax) = (xa.min(xb) - reach, xa.max(xb) + reach);
        // Tile x's centers span x*8 + 0.5 ..= x*8 + 7.5: the columns from the first whose
        // last center reaches xmin to the last whose first center is within xmax (ceil and
        // floor by truncation of clamped values, which cost no calls to ceilf and floorf).
        let most = f32::from(u16::MAX);
        let first = ((xmin - 7.5) / size).clamp(0.0, most);
        let lo = first as u32 + u32::from((first as u32 as f32) < first);
        let last = (xmax - 0.5) / size;
        if last.is_nan() || last < 0.0 {
            return None;
        }
        let hi = last.min(most) as u32;
        (hi >= lo).then_some((lo, hi))
    }
}

/// Bins every segment and disc of `curves` (in order) for a `width` x `height` image.
/// `samples` holds (pixel x, pixel y, depth, curve index as bits) per sample, the index into
/// `curves`. Returns None if the lists would exceed `max_entries` in all (very wide strokes
/// over many samples), found by counting before the lists are written, so the caller can
/// draw another way. Runs on every core.
pub fn bin(
    samples: &[Vec4],
    curves: &[CurveSpan],
    fills: &[FillSpan],
    width: u32,
    height: u32,
    max_entries: usize,
) -> Option<Bins> {
    let total: u64 = curves.iter().map(|c| u64::from(c.sample_count)).sum();
    bin_with_threads(
        samples,
        curves,
        fills,
        width,
        height,
        max_entries,
        worker_threads(total),
    )
}

/// [`bin`] with the rows listed by `threads` runs of curves with about equal sample counts.
fn bin_with_threads(
    samples: &[Vec4],
    curves: &[CurveSpan],
    fills: &[FillSpan],
    width: u32,
    height: u32,
    max_entries: usize,
    threads: usize,
) -> Option<Bins> {
    let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
    // Listings keep tile columns in 16 bits (MAX_CANVAS / TILE = 2048).
    assert!(tiles_x <= u32::from(u16::MAX), "image too wide to bin");
    let total: u64 = curves.iter().map(|c| u64::from(c.sample_count)).sum();
    let mut runs = Vec::new();
    let mut start = 0;
    let mut acc = 0u64;
    for (i, c) in curves.iter().enumerate() {
        acc += u64::from(c.sample_count);
        // A fill's rings stay in one run: its headers count all of them.
        let mid_fill = c.fill != 0 && curves.get(i + 1).is_some_and(|n| n.fill == c.fill);
        if acc * threads as u64 >= total * (runs.len() as u64 + 1) && !mid_fill {
            runs.push(start..i + 1);
            start = i + 1;
        }
    }
    if start < curves.len() || runs.is_empty() {
        runs.push(start..curves.len());
    }
    // Step 1: each run lists its entries in the rows they reach, and counts its tiles'.
    let listed: Vec<Option<Listed>> = std::thread::scope(|scope| {
        let handles: Vec<_> = runs
            .iter()
            .map(|run| {
                let run = run.clone();
                scope.spawn(move || {
                    list_rows(samples, curves, run, fills, tiles_x, tiles_y, max_entries)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("binning thread"))
            .collect()
    });
    let listed: Vec<_> = listed.into_iter().collect::<Option<_>>()?;
    let tiles = (tiles_x * tiles_y) as usize;
    let mut starts = Vec::with_capacity(tiles + 1);
    let mut dropped = vec![0u32; tiles];
    let mut at = 0u64;
    starts.push(0);
    for t in 0..tiles {
        // Everything before the last run's last opaque solid header is hidden by it.
        let mut kept = 0u64;
        for (_, counts, cuts) in &listed {
            if cuts[t] != NO_CUT {
                dropped[t] += kept as u32 + cuts[t];
                kept = u64::from(counts[t] - cuts[t]);
            } else {
                kept += u64::from(counts[t]);
            }
        }
        at += kept;
        if at > max_entries as u64 || at > u64::from(u32::MAX) {
            return None;
        }
        starts.push(at as u32);
    }
    // Rows by run to runs by row, so that each row's listings go (and are freed) together.
    let mut rows: Vec<Vec<Listings>> = (0..tiles_y).map(|_| Vec::new()).collect();
    for (run_rows, _, _) in listed {
        for (row, l) in rows.iter_mut().zip(run_rows) {
            row.push(l);
        }
    }
    Some(Bins {
        tiles_x,
        tiles_y,
        rows,
        starts,
        dropped,
    })
}

/// No opaque solid fill header in a tile (see [`Bins`]'s `dropped`).
pub(crate) const NO_CUT: u32 = u32::MAX;

/// One run of curves' listings per tile row, its words per tile, and per tile the words it
/// listed before its last opaque solid fill header ([`NO_CUT`]: none).
type Listed = (Vec<Listings>, Vec<u32>, Vec<u32>);

/// Step 1 of binning for one run of curves: per tile row, the listings of the entries (a
/// segment's first sample, or a disc's sample with [`DISC`]) reaching it, and the run's entry
/// count per tile. None past `max_entries` entries.
fn list_rows(
    samples: &[Vec4],
    all: &[CurveSpan],
    run: std::ops::Range<usize>,
    fills: &[FillSpan],
    tiles_x: u32,
    tiles_y: u32,
    max_entries: usize,
) -> Option<Listed> {
    let mut rows = vec![Listings::default(); tiles_y as usize];
    let mut counts = vec![0u32; (tiles_x * tiles_y) as usize];
    let mut cuts = vec![NO_CUT; (tiles_x * tiles_y) as usize];
    let mut entries = 0usize;
    let visit = |rows: &mut [Listings],
                 counts: &mut [u32],
                 entries: &mut usize,
                 e: u32,
                 a: Vec4,
                 b: Vec4,
                 r: f32|
     -> bool {
        let Some([x0, x1, y0, y1]) = reach(a, b, r, tiles_x, tiles_y) else {
            return true;
        };
        let (a2, b2) = (a.truncate().truncate(), b.truncate().truncate());
        let capsule = Reach::new(a2, b2, r + 0.5);
        for y in y0..=y1 {
            let Some((lo, hi)) = capsule.row_span(y) else {
                continue;
            };
            let hit = |x: u32| capsule.across(x, y);
            let Some(first) = (lo.max(x0)..=hi.min(x1)).find(|&x| hit(x)) else {
                continue;
            };
            let last = (first..=hi.min(x1))
                .rev()
                .find(|&x| hit(x))
                .unwrap_or(first);
            rows[y as usize].push(Listing::of(e, first as u16, last as u16));
            let row = (y * tiles_x) as usize;
            for c in &mut counts[row + first as usize..=row + last as usize] {
                *c += 1;
            }
            *entries += (last - first + 1) as usize;
        }
        *entries <= max_entries
    };
    for i in run {
        let c = &all[i];
        if c.fill != 0 {
            // A fill, whole, at its first ring.
            let f = &fills[c.fill as usize - 1];
            if f.rings.start as usize == i {
                let rings = &all[f.rings.start as usize..f.rings.end as usize];
                list_fill(
                    samples,
                    rings,
                    c.fill - 1,
                    f,
                    tiles_x,
                    tiles_y,
                    &mut rows,
                    &mut counts,
                    &mut cuts,
                    &mut entries,
                );
                if entries > max_entries {
                    return None;
                }
            }
            continue;
        }
        let first = c.first_sample;
        let n = c.sample_count;
        if c.flags & FLAG_DISCS != 0 || n <= 1 {
            for g in first..first + n {
                let s = samples[g as usize];
                if !visit(
                    &mut rows,
                    &mut counts,
                    &mut entries,
                    g | DISC,
                    s,
                    s,
                    c.half_width,
                ) {
                    return None;
                }
            }
        } else {
            for g in first..first + n - 1 {
                let (a, b) = (samples[g as usize], samples[g as usize + 1]);
                if !visit(&mut rows, &mut counts, &mut entries, g, a, b, c.half_width) {
                    return None;
                }
            }
        }
    }
    Some((rows, counts, cuts))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample of curve `c` at pixel (x, y), depth z: the curve index rides in w's bits as
    /// eval.comp writes it.
    fn at(x: f32, y: f32, z: f32, c: u32) -> Vec4 {
        Vec4::new(x, y, z, f32::from_bits(c))
    }

    #[test]
    fn bins_segments_in_order_and_skips_what_cannot_show() {
        // Curve 0: a segment inside tile (0, 0); curve 1: one from tile (0,0) to (2,0);
        // curve 2: a disc in tile (1, 1); curve 3: outside the image; curve 4: beyond far.
        let samples = [
            at(2.0, 2.0, 0.5, 0),
            at(4.0, 4.0, 0.5, 0),
            at(3.0, 3.0, 0.5, 1),
            at(20.0, 3.0, 0.5, 1),
            at(12.0, 12.0, 0.5, 2),
            at(-50.0, 3.0, 0.5, 3),
            at(-40.0, 3.0, 0.5, 3),
            at(3.0, 3.0, 1.5, 4),
            at(4.0, 3.0, 1.5, 4),
        ];
        let span = |first_sample, sample_count, flags| CurveSpan {
            first_sample,
            sample_count,
            half_width: 1.0,
            flags,
            fill: 0,
        };
        let curves = [
            span(0, 2, 0),
            span(2, 2, 0),
            span(4, 1, 0),
            span(5, 2, 0),
            span(7, 2, 0),
        ];
        let b = bin(&samples, &curves, &[], 24, 16, 1000).unwrap();
        assert_eq!((b.tiles_x, b.tiles_y), (3, 2));
        assert_eq!(b.starts(), [0, 2, 3, 4, 4, 5, 5]);
        let tiles = b.tiles();
        let tile = |x: u32, y: u32| tiles[(y * 3 + x) as usize].clone();
        assert_eq!(tile(0, 0), [0, 2]);
        assert_eq!(tile(1, 0), [2]);
        assert_eq!(tile(2, 0), [2]);
        // The disc at (12, 12) with radius 1.5 reaches x 10.5..13.5: tile (1, 1) only.
        assert_eq!(tile(1, 1), [4 | DISC]);
        assert_eq!(tile(0, 1), Vec::<u32>::new());
        assert!(bin(&samples, &curves, &[], 24, 16, 4).is_none());
    }

    /// Conservative binning: every pixel that raster.comp's coverage reaches (its capsule,
    /// as the CPU mirror computes it) lies in a tile listed for the segment, for segments
    /// (some from 2e6 px away), discs and widths of all sizes; a reach a quarter pixel shorter misses some (negative
    /// control), so the test is tight.
    #[test]
    fn listed_tiles_hold_every_covered_pixel() {
        use crate::geometry::cpu::taper::{band_coverage, capsule_disc, capsule_segment};
        use glam::Vec2;
        let mut rng = crate::geometry::cpu::testing::Rng::new(23);
        let mut f = |lo: f32, hi: f32| rng.range(lo.into(), hi.into()) as f32;
        let (w, h) = (96u32, 80u32);
        let tx = w.div_ceil(TILE);
        let (mut covered, mut missed_tight) = (0u64, 0u64);
        for i in 0..3000 {
            let a = Vec2::new(f(-10.0, 106.0), f(-10.0, 90.0));
            let (a, b) = match i % 10 {
                0 => (a, a),
                1 => {
                    // A long segment from far away (up to 2e6 px: a zoomed view) through the
                    // image, where f32 differences of far points lose their low bits.
                    let dir = Vec2::from_angle(f(0.0, std::f32::consts::TAU));
                    let (p, q) = (a - dir * f(1e3, 2e6), a + dir * f(0.0, 200.0));
                    if i % 20 == 1 {
                        (p, q)
                    } else {
                        (q, p)
                    }
                }
                _ => (a, a + Vec2::new(f(-40.0, 40.0), f(-40.0, 40.0))),
            };
            let r = f(0.05, 6.0);
            let samples = [at(a.x, a.y, 0.5, 0), at(b.x, b.y, 0.5, 0)];
            let curves = [CurveSpan {
                first_sample: 0,
                sample_count: 2,
                half_width: r,
                flags: 0,
                fill: 0,
            }];
            let Some(tiles) = bin(&samples, &curves, &[], w, h, usize::MAX).map(Bins::tiles) else {
                continue;
            };
            let seg = capsule_segment(a, b, r);
            for py in 0..h {
                for px in 0..w {
                    let p = Vec2::new(px as f32 + 0.5, py as f32 + 0.5);
                    if band_coverage(capsule_disc(&seg, p)) > 0.0 {
                        covered += 1;
                        let (x, y) = (px / TILE, py / TILE);
                        assert!(
                            !tiles[(y * tx + x) as usize].is_empty(),
                            "pixel ({px}, {py}) of {a}-{b} r {r} in an unlisted tile"
                        );
                        missed_tight += u64::from(!Reach::new(a, b, r + 0.25).touches(x, y));
                    }
                }
            }
        }
        assert!(covered > 100_000, "{covered}");
        assert!(
            missed_tight > 0,
            "a tighter reach should miss covered pixels"
        );
    }

    /// Packed listings decode to what was pushed: discs, long steps in sample index, `x0`
    /// moving either way by the most a row allows, wide runs.
    /// Random curves: the lists equal a brute-force binning (every entry tested against every
    /// tile with the same reach and touch rules, in draw order), with one thread and with
    /// four, whole and written by bands of rows.
    #[test]
    fn lists_equal_brute_force_on_any_thread_count() {
        let mut rng = crate::geometry::cpu::testing::Rng::new(9);
        let mut samples = Vec::new();
        let mut curves = Vec::new();
        for i in 0..700u32 {
            let n = 1 + (i % 5) * 60;
            curves.push(CurveSpan {
                first_sample: samples.len() as u32,
                sample_count: n,
                half_width: rng.range(0.2, 6.0) as f32,
                flags: if i % 97 == 0 { FLAG_DISCS } else { 0 },
                fill: 0,
            });
            let mut p = glam::Vec2::new(rng.range(0.0, 300.0) as f32, rng.range(0.0, 200.0) as f32);
            for _ in 0..n {
                p += glam::Vec2::new(rng.range(-4.0, 4.0) as f32, rng.range(-4.0, 4.0) as f32);
                samples.push(at(p.x, p.y, 0.5, i));
            }
        }
        let (w, h) = (300u32, 200u32);
        let (tx, ty) = (w.div_ceil(TILE), h.div_ceil(TILE));
        let mut brute = vec![Vec::new(); (tx * ty) as usize];
        for c in &curves {
            let r = c.half_width;
            let entries: Vec<(u32, Vec4, Vec4)> =
                if c.flags & FLAG_DISCS != 0 || c.sample_count <= 1 {
                    (c.first_sample..c.first_sample + c.sample_count)
                        .map(|g| (g | DISC, samples[g as usize], samples[g as usize]))
                        .collect()
                } else {
                    (c.first_sample..c.first_sample + c.sample_count - 1)
                        .map(|g| (g, samples[g as usize], samples[g as usize + 1]))
                        .collect()
                };
            for (e, a, b) in entries {
                let Some([x0, x1, y0, y1]) = reach(a, b, r, tx, ty) else {
                    continue;
                };
                let (a, b) = (a.truncate().truncate(), b.truncate().truncate());
                let capsule = Reach::new(a, b, r + 0.5);
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        if capsule.touches(x, y) {
                            brute[(y * tx + x) as usize].push(e);
                        }
                    }
                }
            }
        }
        let expected: Vec<u32> = brute.concat();
        assert!(expected.len() > 100_000);
        for threads in [1, 4] {
            let mut b =
                bin_with_threads(&samples, &curves, &[], w, h, usize::MAX, threads).unwrap();
            assert_eq!(b.len(), expected.len());
            let mut whole = vec![0; b.len()];
            b.clone().write_rows(0..ty, &mut whole);
            assert!(whole == expected, "{threads} threads");
            // Bands of rows write the same lists.
            let mut banded = Vec::new();
            for rows in [0..7, 7..8, 8..ty] {
                let tiles =
                    b.starts()[(rows.start * tx) as usize]..b.starts()[(rows.end * tx) as usize];
                let mut part = vec![0; tiles.len()];
                b.write_rows(rows, &mut part);
                banded.extend(part);
            }
            assert!(banded == expected);
            // The limit counts all runs together.
            assert!(
                bin_with_threads(&samples, &curves, &[], w, h, expected.len() - 1, threads)
                    .is_none()
            );
        }
    }
}
