// What the stroke renderer does with a sample, shared by the compute pass that evaluates
// samples for it (eval.comp, OUTPUT_STROKE) and the vertex stage that evaluates them itself
// (stroke.vert, EVAL_IN_VERTEX), so both paths place every sample on the same bits; and the
// quad stroke.vert puts around each segment (capsule_corner), which glsl/probe/capsule.comp
// runs for tests. Mirror of capsule_corner: src/geometry/cpu/stroke.rs (pixel_from_world has none).
#ifndef VKCURVES_STROKE_GLSL
#define VKCURVES_STROKE_GLSL

// A world point in pixels (x right, y down from the top-left corner) and its depth in the
// view volume (0..1 inside it).
vec3 pixel_from_world(mat4 clip_from_world, vec2 viewport, vec4 p)
{
    vec4 clip = clip_from_world * p;
    vec3 ndc = clip.xyz / clip.w;
    return vec3((ndc.xy * 0.5 + 0.5) * viewport, ndc.z);
}

// Whether corner q of a segment's quad (capsule_corner) lies at the segment's end b.
bool capsule_corner_at_end(uint q)
{
    return q == 1u || q == 2u;
}

// Corner q (0..3, the vertex within the quad) of the quad around the capsule of the segment
// a..b (pixels): 0 = start, right side; 1 = end, right; 2 = end, left; 3 = start, left. The
// quad reaches R = half_width + margin past the segment on every side, the margin keeping every
// pixel center (analytic coverage reaches 0 half a pixel out) or MSAA sample position that can
// be covered inside it. A segment shorter than 1e-6 px is drawn as a disc, its quad
// axis-aligned. tests/gpu/stroke.rs compares this with the mirror bit for bit.
vec2 capsule_corner(vec2 a, vec2 b, float half_width, bool analytic, uint q)
{
    vec2 chord = b - a;
    // `precise`: no fused multiply-add or reassociation, as in the mirror (glslang carries it to
    // every operation the corner depends on). length() is written out because glslang marks
    // arithmetic instructions NoContraction, not a GLSL.std.450 Length call.
    precise float len = sqrt(chord.x * chord.x + chord.y * chord.y);
    vec2 T = len > 1e-6 ? chord / len : vec2(1.0, 0.0);
    vec2 N = vec2(-T.y, T.x);
    float R = half_width + (analytic ? 0.5 : 1.0);
    bool at_end = capsule_corner_at_end(q);
    float side = (q == 0u || q == 1u) ? -1.0 : 1.0;
    vec2 base = at_end ? b : a;
    precise vec2 corner = base + T * (at_end ? R : -R) + N * (side * R);
    return corner;
}

#endif
