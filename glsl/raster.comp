#version 460
#include "contract.glsl"
// Strokes every curve by tiles on the compute cores: one workgroup per 8x8-pixel tile, one
// invocation per row of it, eight pixels each: all invocations of a tile read the same list
// entry, so each load serves 64 pixels (lavapipe gathers a load for every invocation, and
// loads, not arithmetic, bounded the one-pixel-per-invocation version). The CPU has binned the segments (pairs of consecutive samples from
// eval.comp, OUTPUT_STROKE) into the tiles their capsules reach, in draw order (src/draw/tiles.rs).
// A pixel walks its tile's list: within a curve it keeps the largest coverage of any of the
// curve's capsules (the stroke's coverage, whatever the segment lengths), and when the curve
// changes it composites that curve once, premultiplied "over" (the once-per-curve rule:
// src/gpu/render/mod.rs). No fixed-function rasterizer is involved: on lavapipe triangle setup,
// binning and per-fragment overhead run largely on one thread and dominate thin strokes.
// The push-constant block (RasterPush: premultiplied background, image size, tiles per row)
// comes from contract.glsl, generated from src/shader_types.rs.

layout(local_size_x = 8) in;
const uint TILE = 8u;

// (pixel x, pixel y, depth as float bits, curve index) per sample.
layout(set = 0, binding = 0) uniform usamplerBuffer samples;
// Per curve: straight RGBA8 color (packUnorm4x8), the half width's float bits (its
// segments' radius when no curve is TAPERED), and the last curve of its run: the pieces of
// one stroke (its dashes and subpaths) are composited once, together.
layout(set = 0, binding = 1) uniform usamplerBuffer styles;
// tile_start[t] .. tile_start[t + 1] index `entries` for tile t (row-major).
layout(set = 0, binding = 2) uniform usamplerBuffer tile_start;
// Per entry (ENTRY_* in contract.glsl): the first sample of a segment, a disc at a sample
// alone, a fill's edge, or a fill's header and the winding number its tile starts from.
layout(set = 0, binding = 3) uniform usamplerBuffer entries;
// Premultiplied RGBA8 per pixel, row-major.
layout(std430, set = 0, binding = 4) writeonly buffer Image { uint pixels[]; };
// Per sample, by the index `samples` has: its half width in pixels (constant along a curve,
// or its width profile's: src/geometry/width.rs). A segment is the tapered capsule of its two. Read
// only when TAPERED.
layout(set = 0, binding = 5) uniform samplerBuffer radii;
// Per fill: straight RGBA8 color (packUnorm4x8) and its rule (1: even-odd).
layout(set = 0, binding = 6) uniform usamplerBuffer fill_styles;

// Some curve of the scene has a width profile. When none has, every segment is a capsule of
// its curve's half width: two radius fetches an entry and the taper's terms a pixel fewer,
// the same bits (taper.glsl, capsule_*), about a fifth of the raster time of thin strokes.
layout(constant_id = RASTER_SPEC_TAPERED) const bool TAPERED = true;
// Some curve of the scene is filled: without fills the fill code is removed.
layout(constant_id = RASTER_SPEC_FILLS) const bool FILLS = false;

#include "taper.glsl"

layout(push_constant) uniform RasterPush { RASTER_PUSH_MEMBERS } pc;

#include "fill.glsl"

void main()
{
    // A dispatch covers a band of tile rows from row_base; its entries view and image range
    // start at entry_base and pixel_base (src/gpu/render/tile_raster.rs: bands keep each binding
    // within the device's limits).
    uint tile_y = pc.row_base + gl_WorkGroupID.y;
    uint row = tile_y * TILE + gl_LocalInvocationID.x;
    uint x0 = gl_WorkGroupID.x * TILE;
    float py = float(row) + 0.5;
    uint tile = tile_y * pc.tiles_x + gl_WorkGroupID.x;
    uint begin = texelFetch(tile_start, int(tile)).x - pc.entry_base;
    uint end = texelFetch(tile_start, int(tile + 1u)).x - pc.entry_base;
    vec4 dst[TILE];
    float coverage[TILE];
    for (uint j = 0u; j < TILE; j++) {
        dst[j] = pc.background;
    }
    // Runs of one curve's entries: the inner loop keeps the largest coverage over a run, the
    // outer composites each run once. Every invocation of the tile walks the same entries,
    // so both loops' conditions are uniform, and the composite runs once a run rather than
    // (as a branch on lavapipe, which executes both sides) once an entry.
    uint k = begin;
    uint e = 0u;
    uvec4 sa = uvec4(0u);
    if (k < end) {
        e = texelFetch(entries, int(k)).x;
        sa = texelFetch(samples, int(e & ENTRY_INDEX));
    }
    while (k < end) {
        // A fill: its header (the tile's winding number), then its edges, composited once.
        // A loop of at most one pass: lavapipe skips a loop whose condition is false for the
        // whole tile, where it would run both sides of an `if`.
        while (FILLS && (e & ENTRY_FILL_HEADER) == ENTRY_FILL_HEADER) {
            bool crossed = (e & ENTRY_FILL_CROSSED) != 0u;
            uvec2 fs = texelFetch(fill_styles, int(e & ENTRY_FILL_INDEX)).xy;
            bool even_odd = (fs.y & 1u) != 0u;
            float winding = float(int(texelFetch(entries, int(k + 1u)).x));
            // The fill's first edge; an entry past the tile's last reads as 0 (no fill's).
            uint first = k + 2u;
            k = first;
            e = k < end ? texelFetch(entries, int(min(k, end - 1u))).x : 0u;
            // Most tiles: the rule applied to the winding integral over each pixel (so where
            // a boundary crossed itself within a pixel, windings 2 and 0 would average to 1:
            // conflation, as in Vello).
            while (!crossed) {
                for (uint j = 0u; j < TILE; j++) {
                    coverage[j] = winding;
                }
                while ((e & ENTRY_FILL_HEADER) == ENTRY_FILL_EDGE) {
                    uint g = e & ENTRY_INDEX;
                    vec2 a = uintBitsToFloat(texelFetch(samples, int(g)).xy);
                    vec2 b = uintBitsToFloat(texelFetch(samples, int(g + 1u)).xy);
                    edge_area(coverage, a, b, float(x0), float(row), 1.0);
                    k++;
                    e = k < end ? texelFetch(entries, int(min(k, end - 1u))).x : 0u;
                }
                for (uint j = 0u; j < TILE; j++) {
                    coverage[j] = fill_coverage(coverage[j], even_odd);
                }
                break;
            }
            // Where two of the fill's edges cross within the tile (the CPU marks it): the rule
            // applied to each of 4x4 cells of every pixel, strip by strip, so a crossing
            // conflates one cell. The cells' coordinates are 4x the pixels', from the strip's
            // top left; c0 holds pixels 0 and 1's cells, c1 2 and 3's, and so on.
            while (crossed) {
                for (uint j = 0u; j < TILE; j++) {
                    coverage[j] = 0.0;
                }
                for (uint s = 0u; s < 4u; s++) {
                    float ys = float(row) + 0.25 * float(s);
                    vec2 o = vec2(float(x0), ys);
                    float c0[8], c1[8], c2[8], c3[8];
                    for (uint j = 0u; j < 8u; j++) {
                        c0[j] = winding;
                        c1[j] = winding;
                        c2[j] = winding;
                        c3[j] = winding;
                    }
                    float step = 0.0;
                    k = first;
                    e = k < end ? texelFetch(entries, int(min(k, end - 1u))).x : 0u;
                    while ((e & ENTRY_FILL_HEADER) == ENTRY_FILL_EDGE) {
                        uint g = e & ENTRY_INDEX;
                        vec2 a = uintBitsToFloat(texelFetch(samples, int(g)).xy);
                        vec2 b = uintBitsToFloat(texelFetch(samples, int(g + 1u)).xy);
                        vec2 a4 = (a - o) * 4.0;
                        vec2 b4 = (b - o) * 4.0;
                        edge_share(c0, a4, b4, 0.0, 0.0, 1.0);
                        edge_share(c1, a4, b4, 8.0, 0.0, 1.0);
                        edge_share(c2, a4, b4, 16.0, 0.0, 1.0);
                        edge_share(c3, a4, b4, 24.0, 0.0, 1.0);
                        // Per cell: the step per unit width of the strip, times 4 x 4.
                        step += 4.0 * edge_step(a, b, float(x0), ys, 0.25);
                        k++;
                        e = k < end ? texelFetch(entries, int(min(k, end - 1u))).x : 0u;
                    }
                    coverage[0] += cells_coverage(c0, 0u, step, even_odd);
                    coverage[1] += cells_coverage(c0, 4u, step, even_odd);
                    coverage[2] += cells_coverage(c1, 0u, step, even_odd);
                    coverage[3] += cells_coverage(c1, 4u, step, even_odd);
                    coverage[4] += cells_coverage(c2, 0u, step, even_odd);
                    coverage[5] += cells_coverage(c2, 4u, step, even_odd);
                    coverage[6] += cells_coverage(c3, 0u, step, even_odd);
                    coverage[7] += cells_coverage(c3, 4u, step, even_odd);
                }
                break;
            }
            vec4 straight = unpackUnorm4x8(fs.x);
            vec4 color = vec4(straight.rgb * straight.a, straight.a);
            for (uint j = 0u; j < TILE; j++) {
                dst[j] = color * coverage[j] + dst[j] * (1.0 - color.a * coverage[j]);
            }
            sa = texelFetch(samples, int(e & ENTRY_INDEX));
        }
        if (k >= end) {
            break;
        }
        uint id = sa.w;
        uvec3 style = texelFetch(styles, int(id)).xyz;
        vec4 straight = unpackUnorm4x8(style.x);
        vec4 color = vec4(straight.rgb * straight.a, straight.a);
        float half_width = uintBitsToFloat(style.y);
        uint run_last = style.z;
        for (uint j = 0u; j < TILE; j++) {
            coverage[j] = 0.0;
        }
        while (true) {
            uint g = e & ENTRY_INDEX;
            vec2 a = uintBitsToFloat(sa.xy);
            bool disc = (e & ENTRY_DISC) != 0u;
            vec2 b = disc ? a : uintBitsToFloat(texelFetch(samples, int(g + 1u)).xy);
            // The segment's tapered capsule (a capsule where the width is constant), and for
            // each pixel the share of a one-pixel box across its edge it covers (as
            // stroke.frag's).
            if (TAPERED) {
                float ra = texelFetch(radii, int(g)).x;
                float rb = disc ? ra : texelFetch(radii, int(g + 1u)).x;
                Taper seg = taper_segment(a, b, ra, rb);
                for (uint j = 0u; j < TILE; j++) {
                    vec2 p = vec2(float(x0 + j) + 0.5, py);
                    coverage[j] = max(coverage[j], band_coverage(taper_disc(seg, p, false)));
                }
            } else {
                Taper seg = capsule_segment(a, b, half_width);
                for (uint j = 0u; j < TILE; j++) {
                    vec2 p = vec2(float(x0 + j) + 0.5, py);
                    coverage[j] = max(coverage[j], band_coverage(capsule_disc(seg, p)));
                }
            }
            k++;
            if (k >= end) {
                break;
            }
            e = texelFetch(entries, int(k)).x;
            sa = texelFetch(samples, int(e & ENTRY_INDEX));
            // The run ends at another curve's entry, or a fill's.
            if (sa.w > run_last || (FILLS && (e & ENTRY_FILL_EDGE) != 0u)) {
                break;
            }
        }
        // The curve composited once, premultiplied "over".
        for (uint j = 0u; j < TILE; j++) {
            dst[j] = color * coverage[j] + dst[j] * (1.0 - color.a * coverage[j]);
        }
    }
    for (uint j = 0u; j < TILE; j++) {
        uint x = x0 + j;
        if (x < pc.width && row < pc.height) {
            pixels[row * pc.width + x - pc.pixel_base] = packUnorm4x8(dst[j]);
        }
    }
}
