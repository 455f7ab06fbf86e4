#version 460
// Strokes a curve in the vertex stage: no vertex buffer. Vertex 6s..6s+5 is a quad around
// the capsule of segment s, from sample s to sample s + 1, both evaluated here with the same
// curve library as the compute path. The fragment shader keeps the pixels within half the
// stroke width of the segment, so the union of capsules is the polyline's exact stroke with
// round joins and round caps, and zero-length segments (coincident points, cusps) become
// discs instead of NaNs.
// Keep the push constants in sync with src/shader_types.rs (StrokePush).

layout(std430, set = 0, binding = 0) readonly buffer Points { vec4 points[]; };

vec4 curve_point(int index)
{
    return points[index];
}

#include "curve.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Curves { CurveDesc curves[]; };

layout(push_constant) uniform StrokePush {
    mat4 clip_from_world;
    vec2 viewport;
    uint curve;
    uint pad0;
} pc;

// Renderer-only kinds and flags. Keep in sync with src/shader_types.rs.
const uint KIND_POLYLINE = 6u;     // sample i is control point i itself
const uint FLAG_DISCS = 1u;        // one disc per sample instead of segments between them

layout(location = 0) out vec2 v_pixel;
layout(location = 1) flat out vec2 v_a;
layout(location = 2) flat out vec2 v_b;
layout(location = 3) flat out vec4 v_color;
layout(location = 4) flat out float v_radius;

// Sample i of the curve in pixels (y down) and its depth.
vec3 sample_pixel(CurveDesc c, uint i)
{
    vec4 p;
    if (c.kind == KIND_POLYLINE) {
        p = curve_point(int(c.first_point + i));
    } else {
        vec4 d1, d2;
        evaluate_curve(c, sample_param(i, c.sample_count), p, d1, d2);
    }
    vec4 clip = pc.clip_from_world * p;
    vec3 ndc = clip.xyz / clip.w;
    return vec3((ndc.xy * 0.5 + 0.5) * pc.viewport, ndc.z);
}

void main()
{
    CurveDesc c = curves[pc.curve];
    uint seg = uint(gl_VertexIndex) / 6u;
    uint corner = uint(gl_VertexIndex) % 6u;
    uint last = c.sample_count - 1u;
    uint i0 = min(seg, last);
    uint i1 = (c.flags & FLAG_DISCS) != 0u ? i0 : min(seg + 1u, last);
    vec3 a = sample_pixel(c, i0);
    vec3 b = sample_pixel(c, i1);

    vec2 chord = b.xy - a.xy;
    float len = length(chord);
    vec2 T = len > 1e-6 ? chord / len : vec2(1.0, 0.0);
    vec2 N = vec2(-T.y, T.x);
    // One pixel of margin so every covered sample position lies inside the quad.
    float R = c.half_width + 1.0;
    // Corners: 0 = start, right side; 1 = end, right; 2 = end, left; 3 = start, left.
    const uint quad[6] = uint[6](0u, 1u, 2u, 0u, 2u, 3u);
    uint q = quad[corner];
    bool at_end = q == 1u || q == 2u;
    float side = (q == 0u || q == 1u) ? -1.0 : 1.0;
    vec3 base = at_end ? b : a;
    vec2 pixel = base.xy + T * (at_end ? R : -R) + N * (side * R);

    v_pixel = pixel;
    v_a = a.xy;
    v_b = b.xy;
    v_color = c.color;
    v_radius = c.half_width;
    gl_Position = vec4(pixel / pc.viewport * 2.0 - 1.0, base.z, 1.0);
}
