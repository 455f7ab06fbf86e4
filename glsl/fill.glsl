// A fill's coverage on the tile rasterizer: one edge's share of the integral of the winding
// number over each pixel of a tile's row. Mirror: src/geometry/cpu/fill.rs (same operations
// in the same order).
#ifndef VKCURVES_FILL_GLSL
#define VKCURVES_FILL_GLSL

// Adds to each pixel j of the strip [y, y + h) of a row, from x0, the signed area of its part
// right of the fill edge a -> b (as Vello's fine rasterizer adds it, vello_shaders fine.wgsl,
// fill_path; up-going edges positive): the edge's share of the integral of the winding number
// over the pixel, exact for any edge, its full height where the edge lies left of the pixel.
void edge_share(inout float area[8], vec2 a, vec2 b, float x0, float y, float h)
{
    vec2 d = b - a;
    float ry = a.y - y;
    float y0 = clamp(ry, 0.0, h);
    float y1 = clamp(ry + d.y, 0.0, h);
    float dy = y0 - y1;
    float inv = 1.0 / (d.y == 0.0 ? 1.0 : d.y);
    float sx = a.x - x0;
    float xa = sx + (y0 - ry) * inv * d.x;
    float xb = sx + (y1 - ry) * inv * d.x;
    float lo = min(xa, xb);
    float hi = max(xa, xb);
    // The pixel's share right of the edge is the mean over the edge's x in the row of
    // 1 - clamp(x - j, 0, 1): with p0, p1 the clamped ends, the clamp's integral is
    // (p1^2 - p0^2) / 2 plus the part beyond 1. Written as ratios of differences of the
    // same rounded values, so it stays exact for a nearly upright edge (Vello's
    // (b + (d^2 - c^2) / 2 - xmin) / (xmax - xmin), with xmin lowered by 1e-6, loses up to
    // ~8% of such a pixel's share in f32).
    float w = hi - lo;
    float inv_w = w > 0.0 ? 1.0 / w : 0.0;
    for (uint j = 0u; j < 8u; j++) {
        float xl = lo - float(j);
        float xh = hi - float(j);
        float p0 = clamp(xl, 0.0, 1.0);
        float p1 = clamp(xh, 0.0, 1.0);
        float mean = (p1 - p0) * inv_w * (p0 + p1) * 0.5 + max(xh - max(xl, 1.0), 0.0) * inv_w;
        float share = 1.0 - (w > 0.0 ? mean : p1);
        area[j] += dy * share;
    }
}

// What the fill edge a -> b adds, per unit of width, to the strip [y, y + h) of every pixel of a
// tile whose left is `left`, for its ends left of the tile: the step its chain to the left
// would give (src/draw/fill_tiles.rs has the derivation).
float edge_step(vec2 a, vec2 b, float left, float y, float h)
{
    return (a.x < left ? clamp(y + h - a.y, 0.0, h) : 0.0)
         - (b.x < left ? clamp(y + h - b.y, 0.0, h) : 0.0);
}

// edge_share and edge_step together, for the pixels of a tile row from its left x0.
void edge_area(inout float area[8], vec2 a, vec2 b, float x0, float y, float h)
{
    edge_share(area, a, b, x0, y, h);
    float step = edge_step(a, b, x0, y, h);
    for (uint j = 0u; j < 8u; j++) {
        area[j] += step;
    }
}

// The coverage a pixel's (or strip's, per unit of its area) winding integral `w` gives under
// the rule: nonzero, |w| up to 1; even-odd, the distance from w to the nearest even number.
float fill_coverage(float w, bool even_odd)
{
    float a = abs(w);
    return even_odd ? abs(a - 2.0 * round(0.5 * a)) : min(a, 1.0);
}

// One pixel's coverage from four of its 4x4 cells' winding integrals (cell units: c[off..off
// + 4] plus `step` each), a sixteenth each.
float cells_coverage(float c[8], uint off, float step, bool even_odd)
{
    return (fill_coverage(c[off] + step, even_odd) + fill_coverage(c[off + 1u] + step, even_odd)
          + fill_coverage(c[off + 2u] + step, even_odd) + fill_coverage(c[off + 3u] + step, even_odd))
         * (1.0 / 16.0);
}

#endif
