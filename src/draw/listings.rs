//! What the binners write per tile row: each entry's listing (its run of tiles in the row),
//! packed, and the binners' view of a curve. Shared by the strokes' binning
//! (`crate::draw::tiles`) and the fills' (`crate::draw::fill_tiles`).

pub use crate::shader_types::{
    ENTRY_DISC as DISC, ENTRY_FILL_EDGE as FILL_EDGE, ENTRY_FILL_HEADER as FILL_HEADER, ENTRY_INDEX,
};

/// Tile side in pixels (`raster.comp`'s workgroup size).
pub const TILE: u32 = 8;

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
    /// For a fill's ring, 1 + the fill's index in the binner's fills (never stroked); else 0.
    pub fill: u32,
}

/// An entry's listing in one tile row: the run of tiles `x0..=x1` of the row it reaches (a
/// run: [`Reach`]'s tests are convex in the tile's column). A fill's header carries the
/// winding number its tiles start from ([`crate::draw::fill_tiles`]), written as the word
/// after the entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Listing {
    pub(crate) entry: u32,
    pub(crate) x0: u16,
    pub(crate) x1: u16,
    /// A [`FILL_HEADER`] entry's winding number; 0 for the others.
    pub(crate) winding: i32,
}

impl Listing {
    /// A segment's, disc's or fill edge's listing over `x0..=x1`.
    pub(crate) fn of(entry: u32, x0: u16, x1: u16) -> Listing {
        Listing {
            entry,
            x0,
            x1,
            winding: 0,
        }
    }
}

/// Whether `entry` is a fill's header (its low bits index the fills, not the samples).
pub(crate) fn is_header(entry: u32) -> bool {
    entry & FILL_HEADER == FILL_HEADER
}

/// One tile row's listings from one run of curves, packed as LEB128 numbers relative to the
/// listing before: the step in sample index (at least 1 after the first, since a row's
/// listings come in sample order) shifted left two with the entry's kind (its two top
/// bits) below, the zigzagged step in `x0`, and `x1 - x0`; a fill header has its fill index
/// and zigzagged winding instead of a step. A listing then takes about 3 bytes instead of
/// 8: the lists of the 5,000-cubic benchmark held 16.7 MB of listings at once.
/// (Hand-written: the coding is a dozen lines, less than a crate's import would bring.)
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Listings {
    bytes: Vec<u8>,
    /// The last listing pushed: its sample index and `x0`.
    last: (u32, u16),
}

impl Listings {
    pub(crate) fn push(&mut self, l: Listing) {
        let kind = u64::from(l.entry >> 30);
        if is_header(l.entry) {
            put_leb128(&mut self.bytes, kind);
            put_leb128(&mut self.bytes, u64::from(l.entry & ENTRY_INDEX));
            put_leb128(&mut self.bytes, u64::from(zigzag(l.winding)));
        } else {
            let g = l.entry & ENTRY_INDEX;
            debug_assert!(g >= self.last.0, "listings come in sample order");
            put_leb128(
                &mut self.bytes,
                u64::from(g.wrapping_sub(self.last.0)) << 2 | kind,
            );
            self.last.0 = g;
        }
        let dx = i32::from(l.x0) - i32::from(self.last.1);
        put_leb128(&mut self.bytes, u64::from(zigzag(dx)));
        put_leb128(&mut self.bytes, u64::from(l.x1 - l.x0));
        self.last.1 = l.x0;
    }

    /// The listings in the order pushed.
    pub(crate) fn iter(&self) -> impl Iterator<Item = Listing> + '_ {
        let mut at = 0;
        let mut last = (0u32, 0u16);
        std::iter::from_fn(move || {
            if at == self.bytes.len() {
                return None;
            }
            let step = get_leb128(&self.bytes, &mut at);
            let kind = (step & 3) as u32;
            let (entry, winding) = if kind << 30 == FILL_HEADER {
                let index = get_leb128(&self.bytes, &mut at) as u32;
                let w = unzigzag(get_leb128(&self.bytes, &mut at) as u32);
                (FILL_HEADER | index, w)
            } else {
                last.0 = last.0.wrapping_add((step >> 2) as u32);
                (kind << 30 | last.0, 0)
            };
            let zx = get_leb128(&self.bytes, &mut at) as u32;
            let span = get_leb128(&self.bytes, &mut at) as u16;
            let x0 = (i32::from(last.1) + unzigzag(zx)) as u16;
            last.1 = x0;
            Some(Listing {
                entry,
                x0,
                x1: x0 + span,
                winding,
            })
        })
    }
}

fn zigzag(v: i32) -> u32 {
    ((v << 1) ^ (v >> 31)) as u32
}

fn unzigzag(z: u32) -> i32 {
    (z >> 1) as i32 ^ -((z & 1) as i32)
}

fn put_leb128(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push(v as u8 | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

fn get_leb128(bytes: &[u8], at: &mut usize) -> u64 {
    let mut v = 0u64;
    let mut shift = 0;
    loop {
        let b = bytes[*at];
        *at += 1;
        v |= u64::from(b & 0x7f) << shift;
        if b < 0x80 {
            return v;
        }
        shift += 7;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listings_round_trip() {
        let want = [
            Listing {
                entry: 0,
                x0: 5,
                x1: 5,
                winding: 0,
            },
            Listing {
                entry: 1 | DISC,
                x0: 2047,
                x1: 2047,
                winding: 0,
            },
            Listing {
                entry: 2,
                x0: 0,
                x1: 2047,
                winding: 0,
            },
            Listing {
                entry: (1 << 30) - 1,
                x0: 1000,
                x1: 1003,
                winding: 0,
            },
            Listing {
                entry: 1 << 30 | DISC,
                x0: 999,
                x1: 999,
                winding: 0,
            },
        ];
        let mut l = Listings::default();
        for w in want {
            l.push(w);
        }
        assert_eq!(l.iter().collect::<Vec<_>>(), want);
        // Mostly a byte a number.
        assert!(l.bytes.len() < want.len() * 3 + 12, "{}", l.bytes.len());
    }
}
