#version 460
// Evaluates a batch of curves of one kind, each at its own sample count: one invocation per
// sample; the curve owning a sample is found by binary search in the kind's schedule. The kind
// and what is written are specialization constants, so each pipeline holds one kind's code
// (lavapipe would otherwise run every kind's code for every sample). Inputs are texel buffers:
// on lavapipe a texelFetch costs about a fifth of a storage-buffer load.
// Keep the push constants in sync with src/shader_types.rs (EvalPush).

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint KIND = 0u;
// What a sample writes: 0 its position; 1 position, first and second derivative; 2 for the
// stroke renderer, (pixel x, pixel y, depth, curve index as float bits).
layout(constant_id = 2) const uint OUTPUT = 0u;
const uint OUTPUT_POSITIONS = 0u;
const uint OUTPUT_DERIVATIVES = 1u;
const uint OUTPUT_STROKE = 2u;

layout(set = 0, binding = 0) uniform samplerBuffer points;
layout(set = 0, binding = 1) uniform usamplerBuffer curves;
// Per curve of this kind, in sample order: (first sample within the kind, curve index).
layout(set = 0, binding = 2) uniform usamplerBuffer schedule;
layout(std430, set = 0, binding = 3) writeonly buffer Samples { vec4 samples[]; };

vec4 curve_point(int index)
{
    return texelFetch(points, index);
}

#include "curve.glsl"
#include "stroke.glsl"

layout(push_constant) uniform EvalPush {
    mat4 clip_from_world; // OUTPUT_STROKE only
    vec2 viewport;        // OUTPUT_STROKE only
    uint entry_base;      // first schedule entry of this kind
    uint entry_count;     // curves of this kind
    uint sample_base;     // first sample (within the kind) of this dispatch
    uint sample_count;    // samples of this kind
} pc;

void main()
{
    uint g = pc.sample_base + gl_GlobalInvocationID.x;
    if (g >= pc.sample_count) {
        return;
    }
    uint lo = 0u;
    uint hi = pc.entry_count - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (texelFetch(schedule, int(pc.entry_base + mid)).x <= g) {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    uvec2 entry = texelFetch(schedule, int(pc.entry_base + lo)).xy;
    CurveDesc c = load_curve(entry.y);
    uint i = g - entry.x;
    float t = sample_param(i, c.sample_count);
    vec4 p, d1, d2;
    evaluate_curve(KIND, c, i, t, p, d1, d2);
    uint at = c.first_sample + i;
    if (OUTPUT == OUTPUT_STROKE) {
        vec3 px = pixel_from_world(pc.clip_from_world, pc.viewport, p);
        samples[at] = vec4(px, uintBitsToFloat(entry.y));
    } else if (OUTPUT == OUTPUT_DERIVATIVES) {
        samples[3u * at] = p;
        samples[3u * at + 1u] = d1;
        samples[3u * at + 2u] = d2;
    } else {
        samples[at] = p;
    }
}
