#version 460
// Evaluates a batch of curves of mixed kinds, each at its own sample count. The batch is
// dispatched once per curve kind present (pc.kind), so the kind branch in evaluate_curve is
// uniform: on lavapipe a per-invocation branch over all kinds costs about 3x. One invocation
// per sample of that kind; its curve is found by binary search in the kind's run of `runs`.
// Keep the push constants in sync with src/shader_types.rs (EvalPush, Run).

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Points { vec4 points[]; };

vec4 curve_point(int index)
{
    return points[index];
}

#include "curve.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Curves { CurveDesc curves[]; };

// The curves of each kind, in batch order: (curve index, first sample within the kind).
struct Run {
    uint curve;
    uint first;
};
layout(std430, set = 0, binding = 2) readonly buffer Runs { Run runs[]; };

// Per sample: position, then (if stride == 3) first and second derivative, in batch order.
layout(std430, set = 0, binding = 3) writeonly buffer Samples { vec4 samples[]; };

layout(push_constant) uniform EvalPush {
    uint kind;          // the curve kind of this dispatch
    uint run_first;     // its curves: runs[run_first .. run_first + run_count)
    uint run_count;
    uint sample_base;   // first sample (within the kind) of this dispatch
    uint sample_count;  // samples of this kind in the batch
    uint stride;        // vec4s per sample: 1 or 3
    uint pad0;
    uint pad1;
} pc;

void main()
{
    uint g = pc.sample_base + gl_GlobalInvocationID.x;
    if (g >= pc.sample_count) {
        return;
    }
    uint lo = pc.run_first;
    uint hi = pc.run_first + pc.run_count - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (runs[mid].first <= g) {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    Run run = runs[lo];
    CurveDesc c = curves[run.curve];
    c.kind = pc.kind;
    uint i = g - run.first;
    float t = sample_param(i, c.sample_count);
    vec4 p, d1, d2;
    evaluate_curve(c, t, p, d1, d2);
    uint at = (c.first_sample + i) * pc.stride;
    samples[at] = p;
    if (pc.stride == 3u) {
        samples[at + 1u] = d1;
        samples[at + 2u] = d2;
    }
}
