//! Mirror of `glsl/fill.glsl`: one fill edge's share of the integral of the winding number
//! over each pixel of a tile's row (Vello's signed-area formula, with the step an end left of
//! the tile adds: `src/draw/fill_tiles.rs` derives it), and the coverage a rule makes of it.
//! The same f32 operations in the same order (not `precise`: a driver may fuse them).

use glam::Vec2;

/// Adds to `area[j]`, the strip `[x0 + j, x0 + j + 1) x [y, y + h)` of a pixel, the signed
/// area of its part right of the edge `a -> b` (up-going edges positive): the edge's share of
/// the winding integral (`glsl/fill.glsl`, `edge_share`).
pub fn edge_share(area: &mut [f32; 8], a: Vec2, b: Vec2, x0: f32, y: f32, h: f32) {
    let d = b - a;
    let ry = a.y - y;
    let y0 = ry.clamp(0.0, h);
    let y1 = (ry + d.y).clamp(0.0, h);
    let dy = y0 - y1;
    let inv = 1.0 / if d.y == 0.0 { 1.0 } else { d.y };
    let sx = a.x - x0;
    let xa = sx + (y0 - ry) * inv * d.x;
    let xb = sx + (y1 - ry) * inv * d.x;
    let lo = xa.min(xb);
    let hi = xa.max(xb);
    // The mean of 1 - clamp(x - j, 0, 1) over the edge's x, as ratios of differences
    // (`glsl/fill.glsl` says why).
    let w = hi - lo;
    let inv_w = if w > 0.0 { 1.0 / w } else { 0.0 };
    for (j, v) in area.iter_mut().enumerate() {
        let xl = lo - j as f32;
        let xh = hi - j as f32;
        let p0 = xl.clamp(0.0, 1.0);
        let p1 = xh.clamp(0.0, 1.0);
        let mean = (p1 - p0) * inv_w * (p0 + p1) * 0.5 + (xh - xl.max(1.0)).max(0.0) * inv_w;
        let share = 1.0 - if w > 0.0 { mean } else { p1 };
        *v += dy * share;
    }
}

/// What the edge `a -> b` adds per unit of width to the strip `[y, y + h)` of every pixel of
/// a tile whose left is `left`, for its ends left of the tile (`glsl/fill.glsl`,
/// `edge_step`; `src/draw/fill_tiles.rs` derives it).
pub fn edge_step(a: Vec2, b: Vec2, left: f32, y: f32, h: f32) -> f32 {
    let end = |p: Vec2| {
        if p.x < left {
            (y + h - p.y).clamp(0.0, h)
        } else {
            0.0
        }
    };
    end(a) - end(b)
}

/// [`edge_share`] and [`edge_step`] together, for the pixels of a tile row from its left
/// `x0` (`glsl/fill.glsl`, `edge_area`).
pub fn edge_area(area: &mut [f32; 8], a: Vec2, b: Vec2, x0: f32, y: f32, h: f32) {
    edge_share(area, a, b, x0, y, h);
    let step = edge_step(a, b, x0, y, h);
    for v in area.iter_mut() {
        *v += step;
    }
}

/// The coverage of a pixel (or strip, per unit of its area) whose winding integral is `w`: nonzero, `|w|` up to 1; even-odd,
/// the distance from `w` to the nearest even number (`glsl/fill.glsl`, `fill_coverage`).
pub fn fill_coverage(w: f32, even_odd: bool) -> f32 {
    let a = w.abs();
    if even_odd {
        (a - 2.0 * (0.5 * a).round()).abs()
    } else {
        a.min(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square's edges, anticlockwise on screen (y down: up the right side), give
    /// each pixel inside winding 1 and outside 0, exactly.
    #[test]
    fn a_square_covers_its_pixels() {
        let p = [(2.0, 2.0), (2.0, 5.0), (6.0, 5.0), (6.0, 2.0), (2.0, 2.0)].map(Vec2::from);
        for row in 0..8 {
            let mut area = [0.0; 8];
            for w in p.windows(2) {
                edge_area(&mut area, w[0], w[1], 0.0, row as f32, 1.0);
            }
            for (j, a) in area.iter().enumerate() {
                let inside = (2..6).contains(&j) && (2..5).contains(&row);
                assert_eq!(a.abs(), if inside { 1.0 } else { 0.0 }, "row {row} px {j}");
            }
        }
    }

    /// A half-covered pixel: the diagonal of a pixel splits it in half.
    #[test]
    fn a_diagonal_halves_its_pixel() {
        let mut area = [0.0; 8];
        // A triangle (0,0) (1,1) (0,1): half of pixel 0 of row 0.
        for (a, b) in [
            ((0.0, 0.0), (1.0, 1.0)),
            ((1.0, 1.0), (0.0, 1.0)),
            ((0.0, 1.0), (0.0, 0.0)),
        ] {
            edge_area(&mut area, Vec2::from(a), Vec2::from(b), 0.0, 0.0, 1.0);
        }
        assert!((area[0].abs() - 0.5).abs() < 1e-5, "{area:?}");
        assert!(area[1].abs() < 1e-6);
    }

    #[test]
    fn rules() {
        assert_eq!(fill_coverage(-2.0, false), 1.0);
        assert_eq!(fill_coverage(2.0, true), 0.0);
        assert_eq!(fill_coverage(1.25, true), 0.75);
        assert_eq!(fill_coverage(-0.25, true), 0.25);
    }
}
