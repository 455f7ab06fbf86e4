//! Binning a fill into 8x8-pixel tiles for `glsl/raster.comp`: per tile row, the fill's
//! edges (ring segments) in the tiles they reach, and a header in every tile that has edges
//! or lies inside the fill, carrying the winding number the tile's coverage starts from.
//!
//! # Exact area coverage from a tile's own edges
//!
//! A pixel's fill coverage is the integral over the pixel of the winding number `w(x, y)`
//! (the signed count of edges a ray from `(x, y)` to the left crosses), resolved by the rule
//! (nonzero: `min(|a|, 1)`; even-odd: the distance to the nearest even number), as Vello's
//! and vello_cpu's fine rasterizers do. One edge's share of the integral over a pixel row is
//! the signed area of the row's part of the pixel to the edge's right (`raster.comp`,
//! `edge_area`): exact for any edge, and its full height where the edge lies left of the
//! pixel. So a tile needs, besides its own edges, only what the edges it does not list add:
//! those wholly left of it in its row band.
//!
//! Write `T(y0)` for the indicator `[y > y0]` over a pixel row, so that an edge from `a` to
//! `b` wholly left of a pixel adds `L = T(a.y) - T(b.y)` there (down-going edges count +1),
//! and `X0`, `Y0` for the tile's left and top. Cut every listed edge at `x = X0` into its
//! part left of the tile and its part inside. Along each ring the left parts and the unlisted
//! left edges form chains; a chain's `L` telescopes to its ends' `T`s, and its ends lie on the
//! band's top or bottom line (constant `T`: 1 and 0 over the band) or where a listed edge
//! crosses `x = X0`. Folding each crossing's `T` back into its edge, the coverage of a pixel
//! of the tile is
//!
//! ```text
//! area = W + sum over listed edges (a -> b) of  E(edge) + [a.x < X0] T(a.y) - [b.x < X0] T(b.y)
//! ```
//!
//! (in the shader's sign: `E` is Vello's signed area, up-going edges positive), with one
//! integer per tile and fill, the header's winding number
//!
//! ```text
//! W = -( sum over unlisted edges left of the tile of  [a.y <= Y0] - [b.y <= Y0]
//!      + sum over listed edges of  [a.x < X0][a.y <= Y0] - [b.x < X0][b.y <= Y0] ).
//! ```
//!
//! Every term of `W` compares a sample with `X0` or `Y0`, multiples of 8: the CPU and the
//! shader see the same bits (the samples the CPU bins are the ones the shader reads), so `W`
//! is exact and a tile's coverage is off by no more than the shader's float rounding. A tile
//! no edge reaches has coverage `W` everywhere: a header alone fills it (or, where the rule
//! makes `W` outside, nothing is listed). Edges listed in more tiles than they reach change
//! nothing (their `E` there is 0 or the full height, and `W` counts them as listed); an
//! edge missing from a tile it reaches would, so the reach is conservative, with the stroke
//! binning's rounding margin. Right of the fill's last edge `W` is 0: the `L`s of a closed
//! ring sum to 0, which is why rings close on the same bits (`FLAG_RING`).

use super::listings::{CurveSpan, Listing, Listings, FILL_EDGE, FILL_HEADER, TILE};
use crate::shader_types::{ENTRY_FILL_CROSSED as FILL_CROSSED, ENTRY_FILL_INDEX};
use glam::{Vec2, Vec4};

/// One fill as the binner sees it: its rings (consecutive spans) and its rule.
#[derive(Clone, Debug, PartialEq)]
pub struct FillSpan {
    /// Indices of its ring curves in the binner's curve list.
    pub rings: std::ops::Range<u32>,
    /// Even-odd (else nonzero).
    pub even_odd: bool,
    /// Its colour is opaque: a tile it covers whole hides what was drawn there before.
    pub opaque: bool,
}

/// An edge's reach in one tile row: its first sample and the columns `x0..=x1` its part in
/// the row band can touch (-1: left of the image; `tiles_x`: right of it).
#[derive(Clone, Copy, Debug)]
struct BandEdge {
    g: u32,
    x0: i32,
    x1: i32,
    /// Its ring's first and last edges (which meet at the ring's first sample).
    ring: (u32, u32),
}

/// Lists fill `index` (its rings' edges from `samples`, the rings `rings`) into `rows` (one
/// per tile row) and counts its words per tile into `counts`; `entries` counts all words.
/// A fill with a sample that is not finite is left out whole (a missing edge would open its
/// rings).
#[allow(clippy::too_many_arguments)]
pub(crate) fn list_fill(
    samples: &[Vec4],
    rings: &[CurveSpan],
    index: u32,
    fill: &FillSpan,
    tiles_x: u32,
    tiles_y: u32,
    rows: &mut [Listings],
    counts: &mut [u32],
    cuts: &mut [u32],
    entries: &mut usize,
) {
    let even_odd = fill.even_odd;
    assert!(
        index <= ENTRY_FILL_INDEX,
        "fill index {index} beyond a header's bits"
    );
    let pos = |g: u32| samples[g as usize].truncate().truncate();
    let all = || {
        rings
            .iter()
            .flat_map(|r| r.first_sample..r.first_sample + r.sample_count)
    };
    if !all().all(|g| pos(g).is_finite()) {
        return;
    }
    let size = TILE as f32;
    let height = (tiles_y * TILE) as f32;
    let (ylo, yhi) = all().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), g| {
        let y = pos(g).y;
        (lo.min(y), hi.max(y))
    });
    if !(yhi > 0.0 && ylo < height) {
        return;
    }
    // The tile rows the fill's edges can reach.
    let band_of = |y: f32| ((y / size).max(0.0) as u32).min(tiles_y - 1);
    let (ty0, ty1) = (band_of(ylo), band_of(yhi));
    let mut bands: Vec<Vec<BandEdge>> = vec![Vec::new(); (ty1 - ty0 + 1) as usize];
    let column = |x: f32| (x / size).floor().clamp(-1.0, tiles_x as f32) as i32;
    for r in rings {
        let ring = (
            r.first_sample,
            (r.first_sample + r.sample_count).saturating_sub(2),
        );
        for g in r.first_sample..(r.first_sample + r.sample_count).saturating_sub(1) {
            let (a, b) = (pos(g), pos(g + 1));
            let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
            if !(hi > 0.0 && lo < height) {
                continue;
            }
            let margin = 1.0 / 64.0 + 1e-6 * (a.abs().max_element() + b.abs().max_element());
            let d = b - a;
            // Rows with lo < Y0 + 8 and hi > Y0: from floor(lo / 8) to ceil(hi / 8) - 1.
            let first = (lo / size).floor().max(0.0) as u32;
            let last = ((hi / size).ceil() - 1.0).min((tiles_y - 1) as f32);
            if last < first as f32 {
                continue;
            }
            for ty in first..=last as u32 {
                let (y0, y1) = (ty as f32 * size, (ty + 1) as f32 * size);
                let (xa, xb) = if d.y == 0.0 {
                    (a.x, b.x)
                } else {
                    let t0 = ((y0 - a.y) / d.y).clamp(0.0, 1.0);
                    let t1 = ((y1 - a.y) / d.y).clamp(0.0, 1.0);
                    (a.x + d.x * t0, a.x + d.x * t1)
                };
                bands[(ty - ty0) as usize].push(BandEdge {
                    g,
                    x0: column(xa.min(xb) - margin),
                    x1: column(xa.max(xb) + margin),
                    ring,
                });
            }
        }
    }
    let last_col = tiles_x as i32 - 1;
    for (i, edges) in bands.iter().enumerate() {
        if edges.is_empty() {
            continue;
        }
        let ty = ty0 + i as u32;
        let top = ty as f32 * size;
        let lo = edges.iter().map(|e| e.x0).min().unwrap_or(0).max(0);
        let hi = edges.iter().map(|e| e.x1).max().unwrap_or(0).min(last_col);
        if lo > hi {
            continue;
        }
        // Winding deltas by column (`delta[c - lo]` applies from column c on), and which
        // columns list an edge.
        let span = (hi - lo + 1) as usize;
        let mut delta = vec![0i32; span];
        let mut base = 0i32;
        let mut listed = vec![false; span];
        let mut add = |c: i32, v: i32| {
            if c <= lo {
                base += v;
            } else if c <= hi {
                delta[(c - lo) as usize] += v;
            }
        };
        for e in edges {
            let (a, b) = (pos(e.g), pos(e.g + 1));
            let above = |p: Vec2| i32::from(p.y <= top);
            let (ua, ub) = (above(a), above(b));
            // Wholly left of the columns after x1: [a.y <= Y0] - [b.y <= Y0].
            add(e.x1 + 1, ua - ub);
            // Listed in x0..=x1: [a.x < X0][a.y <= Y0] - [b.x < X0][b.y <= Y0], where
            // a.x < 8c exactly from c = floor(a.x / 8) + 1 on.
            for (p, u, sign) in [(a, ua, 1), (b, ub, -1)] {
                if u != 0 {
                    let from = (column(p.x) + 1).max(e.x0);
                    if from <= e.x1 {
                        add(from, sign);
                        add(e.x1 + 1, -sign);
                    }
                }
            }
            for c in e.x0.max(lo)..=e.x1.min(hi) {
                listed[(c - lo) as usize] = true;
            }
        }
        let crossed = crossed_columns(edges, &pos, lo, hi, top);
        // Headers, in runs of columns with the same winding: where an edge is listed or the
        // rule puts the tile inside.
        let row = &mut rows[ty as usize];
        let row_tiles = (ty * tiles_x) as usize..((ty + 1) * tiles_x) as usize;
        let counts = &mut counts[row_tiles.clone()];
        let cuts = &mut cuts[row_tiles];
        let inside = |w: i32| if even_odd { w % 2 != 0 } else { w != 0 };
        let mut w = base;
        // Runs of (first column, last column, winding, header entry).
        let mut run: Option<(i32, i32, i32, u32)> = None;
        let flush = |run: Option<(i32, i32, i32, u32)>, row: &mut Listings| {
            if let Some((x0, x1, w, entry)) = run {
                row.push(Listing {
                    entry,
                    x0: x0 as u16,
                    x1: x1 as u16,
                    winding: -w,
                });
            }
        };
        for c in lo..=hi {
            let k = (c - lo) as usize;
            if k > 0 {
                w += delta[k];
            }
            if listed[k] || inside(w) {
                // A tile inside an opaque fill with no edge of it: painted whole.
                if fill.opaque && !listed[k] {
                    cuts[c as usize] = counts[c as usize];
                }
                counts[c as usize] += 2;
                *entries += 2;
                let entry = FILL_HEADER | index | if crossed[k] { FILL_CROSSED } else { 0 };
                match &mut run {
                    Some((_, x1, rw, re)) if *x1 == c - 1 && *rw == w && *re == entry => *x1 = c,
                    _ => {
                        flush(run.take(), row);
                        run = Some((c, c, w, entry));
                    }
                }
            }
        }
        flush(run, row);
        for e in edges {
            let (x0, x1) = (e.x0.max(0), e.x1.min(last_col));
            if x0 > x1 {
                continue;
            }
            row.push(Listing::of(FILL_EDGE | e.g, x0 as u16, x1 as u16));
            for c in &mut counts[x0 as usize..=x1 as usize] {
                *c += 1;
            }
            *entries += (x1 - x0 + 1) as usize;
        }
    }
}

/// Most edges of one fill in one tile that are tested pairwise for crossings; a tile with more
/// is taken as crossed.
const MOST_PAIRED: usize = 48;

/// Per column `lo..=hi` of the tile row from `top`: whether two of the fill's edges listed
/// there (not neighbours on a ring, and not both upright or level) cross or touch within the
/// tile's box (1 px wider): where the rule must be applied finer than per pixel.
fn crossed_columns(
    edges: &[BandEdge],
    pos: &impl Fn(u32) -> Vec2,
    lo: i32,
    hi: i32,
    top: f32,
) -> Vec<bool> {
    let span = (hi - lo + 1) as usize;
    let mut per: Vec<Vec<usize>> = vec![Vec::new(); span];
    for (i, e) in edges.iter().enumerate() {
        for c in e.x0.max(lo)..=e.x1.min(hi) {
            per[(c - lo) as usize].push(i);
        }
    }
    let size = TILE as f64;
    per.iter()
        .enumerate()
        .map(|(k, list)| {
            if list.len() > MOST_PAIRED {
                return true;
            }
            let left = f64::from(lo + k as i32) * size;
            let (bx0, by0) = (left - 1.0, f64::from(top) - 1.0);
            let (bx1, by1) = (left + size + 1.0, f64::from(top) + size + 1.0);
            let neighbours = |a: &BandEdge, b: &BandEdge| {
                a.g.abs_diff(b.g) == 1
                    || a.ring == b.ring
                        && (a.g == a.ring.0 && b.g == a.ring.1
                            || b.g == a.ring.0 && a.g == a.ring.1)
            };
            list.iter().enumerate().any(|(n, &i)| {
                list[n + 1..].iter().any(|&j| {
                    let (e, f) = (&edges[i], &edges[j]);
                    if neighbours(e, f) {
                        return false;
                    }
                    let (p, q) = (pos(e.g).as_dvec2(), pos(e.g + 1).as_dvec2());
                    let (r, s) = (pos(f.g).as_dvec2(), pos(f.g + 1).as_dvec2());
                    let (d, g) = (q - p, s - r);
                    let den = d.perp_dot(g);
                    if den == 0.0 {
                        // Parallel: they touch only along a shared line; take it as crossed.
                        return d.perp_dot(r - p) == 0.0
                            && p.min(q).cmple(r.max(s)).all()
                            && r.min(s).cmple(p.max(q)).all();
                    }
                    let t = (r - p).perp_dot(g) / den;
                    let u = (r - p).perp_dot(d) / den;
                    let x = p + d * t;
                    (-1e-9..=1.0 + 1e-9).contains(&t)
                        && (-1e-9..=1.0 + 1e-9).contains(&u)
                        && x.x >= bx0
                        && x.x <= bx1
                        && x.y >= by0
                        && x.y <= by1
                })
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::listings::ENTRY_INDEX;
    use crate::draw::tiles::bin;
    use crate::geometry::cpu::fill::edge_area;
    use crate::geometry::cpu::testing::Rng;

    /// The winding integral over pixel (px, row) of the closed rings `rings`, by the
    /// definition in f64: per edge, the integral over the row of the share of the pixel's
    /// width right of the edge, `clamp(u, 0, 1)` with `u = px + 1 - x(y)` linear in y,
    /// through the antiderivative of `clamp` (independent of the binning and of the shader's
    /// formula), signed by the edge's direction.
    fn brute(rings: &[Vec<Vec2>], px: u32, row: u32) -> f32 {
        let (px, row) = (px as f64, row as f64);
        let big_f = |u: f64| {
            if u < 0.0 {
                0.0
            } else if u <= 1.0 {
                u * u / 2.0
            } else {
                u - 0.5
            }
        };
        let mut sum = 0.0;
        for ring in rings {
            for w in ring.windows(2) {
                let (a, b) = (w[0].as_dvec2(), w[1].as_dvec2());
                if a.y == b.y {
                    continue;
                }
                let sign = if b.y < a.y { 1.0 } else { -1.0 };
                let (y0, y1) = (a.y.min(b.y).max(row), a.y.max(b.y).min(row + 1.0));
                if y1 <= y0 {
                    continue;
                }
                let x = |y: f64| a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y);
                let (u0, u1) = (px + 1.0 - x(y0), px + 1.0 - x(y1));
                let du = (u1 - u0) / (y1 - y0);
                let integral = if du.abs() < 1e-12 {
                    u0.clamp(0.0, 1.0) * (y1 - y0)
                } else {
                    (big_f(u1) - big_f(u0)) / du
                };
                sum += sign * integral;
            }
        }
        sum as f32
    }

    /// Rings as the renderer evaluates them: samples (pixel x, pixel y, depth, curve) with the
    /// last of each ring equal to its first; their spans and the fill's.
    fn rings_of(rings: &[Vec<Vec2>]) -> (Vec<Vec4>, Vec<CurveSpan>) {
        let mut samples = Vec::new();
        let mut spans = Vec::new();
        for (i, r) in rings.iter().enumerate() {
            spans.push(CurveSpan {
                first_sample: samples.len() as u32,
                sample_count: r.len() as u32,
                half_width: 0.0,
                flags: 0,
                fill: 1,
            });
            samples.extend(
                r.iter()
                    .map(|p| Vec4::new(p.x, p.y, 0.5, f32::from_bits(i as u32))),
            );
        }
        (samples, spans)
    }

    /// Simulates raster.comp's fill loop on tile (tx, ty)'s entries: per pixel of the tile,
    /// the winding integral (header, then the listed edges), `drop` edges left out.
    fn shade(entries: &[u32], samples: &[Vec4], tx: u32, ty: u32, drop: usize) -> [[f32; 8]; 8] {
        let mut out = [[0.0; 8]; 8];
        if entries.is_empty() {
            return out;
        }
        assert_eq!(
            entries[0] & FILL_HEADER,
            FILL_HEADER,
            "a fill's tile starts with its header"
        );
        let w = entries[1] as i32 as f32;
        for (r, area) in out.iter_mut().enumerate() {
            *area = [w; 8];
            for &e in entries[2..].iter().skip(drop) {
                assert_eq!(e & FILL_HEADER, FILL_EDGE);
                let g = (e & ENTRY_INDEX) as usize;
                let (a, b) = (
                    samples[g].truncate().truncate(),
                    samples[g + 1].truncate().truncate(),
                );
                edge_area(
                    area,
                    a,
                    b,
                    (tx * TILE) as f32,
                    (ty * TILE + r as u32) as f32,
                    1.0,
                );
            }
        }
        out
    }

    fn random_rings(rng: &mut Rng, w: f32, h: f32) -> Vec<Vec<Vec2>> {
        let mut rings = Vec::new();
        for _ in 0..1 + ((rng.next_u64() as u32) % 3) {
            let c = Vec2::new(
                rng.range(-20.0, f64::from(w) + 20.0) as f32,
                rng.range(-20.0, f64::from(h) + 20.0) as f32,
            );
            let n = 3 + (rng.next_u64() as u32) % 12;
            let big = (rng.next_u64() as u32) % 4 == 0;
            let mut ring: Vec<Vec2> = (0..n)
                .map(|_| {
                    let r = if big { 200.0 } else { 40.0 };
                    c + Vec2::new(rng.range(-r, r) as f32, rng.range(-r, r) as f32)
                })
                .collect();
            // Some vertices on tile corners and edges, and level and upright edges.
            if (rng.next_u64() as u32) % 3 == 0 {
                ring[0] = (ring[0] / 8.0).round() * 8.0;
                ring[1] = Vec2::new(ring[1].x, ring[0].y);
                if n > 3 {
                    ring[2] = Vec2::new(ring[1].x, ring[2].y);
                }
            }
            ring.push(ring[0]);
            rings.push(ring);
        }
        rings
    }

    /// Each tile's header and listed edges give every pixel the winding integral of all the
    /// fill's edges (random self-crossing rings, several subpaths, vertices on tile corners,
    /// level and upright edges, parts off the image and far larger than it); leaving one
    /// listed edge out, or the header's winding, fails (negative controls).
    #[test]
    fn tiles_give_the_winding_integral_of_all_edges() {
        let mut rng = Rng::new(29);
        let (w, h) = (72u32, 56u32);
        let (tiles_x, tiles_y) = (w / TILE, h / TILE);
        let (mut checked, mut dropped_caught, mut header_caught) = (0, 0, 0);
        for case in 0..300 {
            let rings = random_rings(&mut rng, w as f32, h as f32);
            let (samples, spans) = rings_of(&rings);
            let fills = [FillSpan {
                rings: 0..spans.len() as u32,
                even_odd: case % 2 == 1,
                opaque: true,
            }];
            let tiles = bin(&samples, &spans, &fills, w, h, usize::MAX)
                .unwrap()
                .tiles();
            for ty in 0..tiles_y {
                for tx in 0..tiles_x {
                    let entries = &tiles[(ty * tiles_x + tx) as usize];
                    let got = shade(entries, &samples, tx, ty, 0);
                    for (r, row) in got.iter().enumerate() {
                        for (j, &a) in row.iter().enumerate() {
                            let want = brute(&rings, tx * TILE + j as u32, ty * TILE + r as u32);
                            let inside = if case % 2 == 1 {
                                want.abs().round() % 2.0 != 0.0
                            } else {
                                want.abs() > 0.5
                            };
                            if entries.is_empty() {
                                // Nothing listed: no edge here and the rule puts it outside.
                                assert!(
                                    want.abs() < 1e-4
                                        || !inside && (want - want.round()).abs() < 1e-4,
                                    "case {case} tile ({tx},{ty}) px ({j},{r}): {want}"
                                );
                            } else {
                                assert!(
                                    (a - want).abs() < 1e-4,
                                    "case {case} tile ({tx},{ty}) px ({j},{r}): {a} vs {want}"
                                );
                            }
                            checked += 1;
                        }
                    }
                    if entries.len() > 2 {
                        let fewer = shade(entries, &samples, tx, ty, 1);
                        dropped_caught += usize::from(fewer != got);
                    }
                    if !entries.is_empty() {
                        let mut off = entries.clone();
                        off[1] = (off[1] as i32 + 1) as u32;
                        header_caught += usize::from(shade(&off, &samples, tx, ty, 0) != got);
                    }
                }
            }
        }
        assert!(
            checked > 100_000 && dropped_caught > 1000 && header_caught > 1000,
            "{checked} {dropped_caught} {header_caught}"
        );
    }

    /// An opaque fill covering a tile whole (no edge of it there) leaves out what came
    /// before in that tile; a translucent one, or one whose edge is in the tile, does not.
    #[test]
    fn an_opaque_fill_hides_what_it_covers() {
        let square = |x0: f32, y0: f32, x1: f32, y1: f32| {
            vec![
                Vec2::new(x0, y0),
                Vec2::new(x0, y1),
                Vec2::new(x1, y1),
                Vec2::new(x1, y0),
                Vec2::new(x0, y0),
            ]
        };
        let (samples, mut spans) = rings_of(&[
            square(4.0, 4.0, 30.0, 30.0),
            square(-10.0, -10.0, 20.0, 60.0),
        ]);
        spans[1].fill = 2;
        for opaque in [true, false] {
            let fills = [
                FillSpan {
                    rings: 0..1,
                    even_odd: false,
                    opaque: true,
                },
                FillSpan {
                    rings: 1..2,
                    even_odd: false,
                    opaque,
                },
            ];
            let tiles = bin(&samples, &spans, &fills, 32, 32, usize::MAX)
                .unwrap()
                .tiles();
            // Tile (1, 1): inside both, no edge of the second: its header alone if opaque.
            let t = &tiles[4 + 1];
            if opaque {
                assert_eq!(t, &[FILL_HEADER | 1, (-1i32) as u32], "{t:x?}");
            } else {
                assert_eq!(t[0], FILL_HEADER, "{t:x?}");
                assert_eq!(t[t.len() - 2], FILL_HEADER | 1, "{t:x?}");
            }
            // Tile (2, 1) holds the second's right edge (x = 20): nothing is left out.
            assert_eq!(tiles[4 + 2][0], FILL_HEADER, "{:x?}", tiles[4 + 2]);
        }
    }
}
