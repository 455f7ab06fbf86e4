#version 460
#include "contract.glsl"
// Evaluates a batch of curves of one kind, each at its own sample count: PER_INVOCATION
// consecutive samples per invocation, one workgroup per tile of consecutive samples of one
// curve (the schedule
// lists the tiles, so no invocation searches for its curve; the last tile of a curve has idle
// invocations). The kind
// and what is written are specialization constants, so each pipeline holds one kind's code
// (lavapipe would otherwise run every kind's code for every sample). Inputs are texel buffers:
// on lavapipe a texelFetch costs about a fifth of a storage-buffer load.
// Specialization ids, the push-constant block and CurveDesc come from contract.glsl, generated
// from src/shader_types.rs.

layout(local_size_x_id = EVAL_SPEC_LOCAL_SIZE) in;
layout(constant_id = EVAL_SPEC_KIND) const uint KIND = 0u;
// What a sample writes: 0 its position; 1 position, first and second derivative; 2 for the
// stroke renderer, (pixel x, pixel y, depth) as float bits and the curve index; 3 as 1, then
// the projected curve's signed curvature (curvature.glsl).
layout(constant_id = EVAL_SPEC_OUTPUT) const uint OUTPUT = 0u;
// Samples per invocation: the curve's description and points are loaded once for all of
// them (lavapipe gathers every load per invocation, and loads bound this shader), so long
// curves use 4; batches of short curves 1, to keep their tiles full.
layout(constant_id = EVAL_SPEC_PER_INVOCATION) const uint PER_INVOCATION = 1u;
// Sample parameters given in the points buffer (four to a vec4 from CurveDesc.first_param:
// arc-length or other explicit placements) instead of spaced uniformly.
layout(constant_id = EVAL_SPEC_EXPLICIT_T) const bool EXPLICIT_T = false;
const uint OUTPUT_DERIVATIVES = EVAL_SPEC_OUTPUT_DERIVATIVES;
const uint OUTPUT_STROKE = EVAL_SPEC_OUTPUT_STROKE;
const uint OUTPUT_CURVATURE = EVAL_SPEC_OUTPUT_CURVATURE;

layout(set = 0, binding = 0) uniform samplerBuffer points;
layout(set = 0, binding = 1) uniform usamplerBuffer curves;
// Per tile, kinds in dispatch order: (first sample of the tile within its curve, curve index).
layout(set = 0, binding = 2) uniform usamplerBuffer schedule;
// Written as bits (floatBitsToUint): the stroke output's curve index would be a subnormal
// float, which a driver may flush to zero; and positions keep their exact bits either way.
layout(std430, set = 0, binding = 3) writeonly buffer Samples { uvec4 samples[]; };

vec4 curve_point(int index)
{
    return texelFetch(points, index);
}

#include "curve.glsl"
#include "schedule.glsl"
#include "stroke.glsl"
#include "curvature.glsl"

// clip_from_world and viewport (OUTPUT_STROKE only), tile_base: the schedule entry of this
// dispatch's first workgroup; sample_base: the sample the bound output range starts at.
layout(push_constant) uniform EvalPush { EVAL_PUSH_MEMBERS } pc;

void main()
{
    uvec2 entry = texelFetch(schedule, int(pc.tile_base + gl_WorkGroupID.x)).xy;
    CurveDesc c = load_curve(entry.y);
    for (uint k = 0u; k < PER_INVOCATION; k++) {
        uint i = tile_sample(entry.x, gl_LocalInvocationID.x, PER_INVOCATION, k);
        if (i >= c.sample_count) {
            return;
        }
        float t;
        if (EXPLICIT_T) {
            t = texelFetch(points, int(c.first_param + i / 4u))[i % 4u];
        } else {
            t = curve_param(c, i);
        }
        vec4 p, d1, d2;
        evaluate_curve(KIND, c, i, t, p, d1, d2);
        // The bound output range starts at sample_base (a chunk of whole curves).
        uint at = c.first_sample + i - pc.sample_base;
        if (OUTPUT == OUTPUT_STROKE) {
            vec3 px = pixel_from_world(pc.clip_from_world, pc.viewport, p);
            samples[at] = uvec4(floatBitsToUint(px), entry.y);
        } else if (OUTPUT == OUTPUT_DERIVATIVES) {
            samples[3u * at] = floatBitsToUint(p);
            samples[3u * at + 1u] = floatBitsToUint(d1);
            samples[3u * at + 2u] = floatBitsToUint(d2);
        } else if (OUTPUT == OUTPUT_CURVATURE) {
            samples[4u * at] = floatBitsToUint(p);
            samples[4u * at + 1u] = floatBitsToUint(d1);
            samples[4u * at + 2u] = floatBitsToUint(d2);
            samples[4u * at + 3u] = uvec4(floatBitsToUint(projected_curvature(p, d1, d2)), 0u, 0u, 0u);
        } else {
            samples[at] = floatBitsToUint(p);
        }
    }
}
