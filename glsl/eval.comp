#version 460
// Evaluates a batch of curves of mixed kinds, each at its own sample count. One invocation per
// sample; the curve owning a sample is found by binary search on `first_sample`.
// Keep the push constants in sync with src/shader_types.rs (EvalPush).

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Points { vec4 points[]; };

vec4 curve_point(int index)
{
    return points[index];
}

#include "curve.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Curves { CurveDesc curves[]; };
// Per sample: position, then (if stride == 3) first and second derivative.
layout(std430, set = 0, binding = 2) writeonly buffer Samples { vec4 samples[]; };

layout(push_constant) uniform EvalPush {
    uint sample_base;   // first sample of this dispatch (dispatches are split at device limits)
    uint sample_count;  // total samples of the batch
    uint curve_count;
    uint stride;        // vec4s per sample: 1 or 3
} pc;

void main()
{
    uint g = pc.sample_base + gl_GlobalInvocationID.x;
    if (g >= pc.sample_count) {
        return;
    }
    uint lo = 0u;
    uint hi = pc.curve_count - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (curves[mid].first_sample <= g) {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    CurveDesc c = curves[lo];
    float t = sample_param(g - c.first_sample, c.sample_count);
    vec4 p, d1, d2;
    evaluate_curve(c, t, p, d1, d2);
    samples[g * pc.stride] = p;
    if (pc.stride == 3u) {
        samples[g * 3u + 1u] = d1;
        samples[g * 3u + 2u] = d2;
    }
}
