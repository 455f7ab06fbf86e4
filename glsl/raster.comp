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
// Per curve: straight RGBA8 color (packUnorm4x8) and the half width's float bits (its
// segments' radius when no curve is TAPERED).
layout(set = 0, binding = 1) uniform usamplerBuffer styles;
// tile_start[t] .. tile_start[t + 1] index `entries` for tile t (row-major).
layout(set = 0, binding = 2) uniform usamplerBuffer tile_start;
// Per entry: the first sample of a segment; top bit set: a disc at that sample alone.
layout(set = 0, binding = 3) uniform usamplerBuffer entries;
// Premultiplied RGBA8 per pixel, row-major.
layout(std430, set = 0, binding = 4) writeonly buffer Image { uint pixels[]; };
// Per sample, by the index `samples` has: its half width in pixels (constant along a curve,
// or its width profile's: src/geometry/width.rs). A segment is the tapered capsule of its two. Read
// only when TAPERED.
layout(set = 0, binding = 5) uniform samplerBuffer radii;

// Some curve of the scene has a width profile. When none has, every segment is a capsule of
// its curve's half width: two radius fetches an entry and the taper's terms a pixel fewer,
// the same bits (taper.glsl, capsule_*), about a fifth of the raster time of thin strokes.
layout(constant_id = RASTER_SPEC_TAPERED) const bool TAPERED = true;

#include "taper.glsl"

layout(push_constant) uniform RasterPush { RASTER_PUSH_MEMBERS } pc;

const uint DISC = 0x80000000u;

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
        sa = texelFetch(samples, int(e & ~DISC));
    }
    while (k < end) {
        uint id = sa.w;
        uvec2 style = texelFetch(styles, int(id)).xy;
        vec4 straight = unpackUnorm4x8(style.x);
        vec4 color = vec4(straight.rgb * straight.a, straight.a);
        float half_width = uintBitsToFloat(style.y);
        for (uint j = 0u; j < TILE; j++) {
            coverage[j] = 0.0;
        }
        while (true) {
            uint g = e & ~DISC;
            vec2 a = uintBitsToFloat(sa.xy);
            bool disc = (e & DISC) != 0u;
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
            sa = texelFetch(samples, int(e & ~DISC));
            if (sa.w != id) {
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
