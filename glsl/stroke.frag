#version 460
#include "contract.glsl"
// Keeps the pixels (or MSAA samples) within half the stroke width of the segment: a capsule
// with round ends. Each curve blends into a pixel once, by depth (written here): the rule and
// why are in src/gpu/render/mod.rs, "Each curve once per pixel".
//
// Because the first fragment wins, its coverage must be the stroke's, not its own capsule's:
// near a join the neighbouring capsule may cover a pixel more. So the distance is the least to
// this segment and its two neighbours, which is the stroke's wherever a pixel's nearest
// segment is one of those three. Where segments are much shorter than the stroke is wide
// (cusps of thick strokes), a farther capsule's edge can reach a pixel first: see the depth
// rule at the end for how opaque curves recover.

layout(constant_id = STROKE_SPEC_ANALYTIC) const bool ANALYTIC = true;

layout(location = 0) sample in vec2 v_pixel;
layout(location = 1) flat in vec4 v_segment;    // a.xy, b.xy
layout(location = 2) flat in vec4 v_neighbours; // prev.xy, next.xy
layout(location = 3) flat in vec4 v_color;
layout(location = 4) flat in vec4 v_radii;       // at prev, a, b, next
layout(location = 5) flat in float v_depth;

layout(location = 0) out vec4 out_color;

#include "taper.glsl"

void main()
{
    vec2 a = v_segment.xy, b = v_segment.zw;
    // Each segment is a tapered capsule (taper.glsl; a capsule where the width is constant).
    vec2 d0 = taper_disc(taper_segment(a, b, v_radii.y, v_radii.z), v_pixel, true);
    vec2 d1 = taper_disc(taper_segment(v_neighbours.xy, a, v_radii.x, v_radii.y), v_pixel, true);
    vec2 d2 = taper_disc(taper_segment(b, v_neighbours.zw, v_radii.z, v_radii.w), v_pixel, true);
    float coverage;
    if (ANALYTIC) {
        // The share of a one-pixel box, across the edge, that the band covers: 1 inside, 1/2
        // on the edge, 0 half a pixel outside. Exact for a straight edge crossing the pixel
        // perpendicular to an axis, close to it otherwise. The stroke's: the most of the three.
        coverage = max(band_coverage(d0), max(band_coverage(d1), band_coverage(d2)));
        if (coverage <= 0.0) {
            discard;
        }
    } else {
        if (min(d0.x - d0.y, min(d1.x - d1.y, d2.x - d2.y)) > 0.0) {
            discard;
        }
        coverage = 1.0;
    }
    // Premultiplied alpha: blending is ONE, ONE_MINUS_SRC_ALPHA.
    float alpha = v_color.a * coverage;
    out_color = vec4(v_color.rgb * alpha, alpha);
    // An opaque curve's fragment also passes where it covers a pixel more than the curve's
    // earlier fragments did: its depth sits up to 255 steps of 2^-24 below the curve's (curves
    // are 2^-16 apart). Over an opaque stroke of the same color, blending again only raises
    // coverage, so partial edges of short capsules cannot leave holes. Translucent curves keep
    // the first fragment, so they blend once.
    float level = (ANALYTIC && v_color.a == 1.0) ? round(coverage * 255.0) : 0.0;
    gl_FragDepth = v_depth - level * (1.0 / 16777216.0);
}
