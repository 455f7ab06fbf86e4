#version 460
#include "contract.glsl"
// Test probe, not used for rendering: runs stroke.glsl's capsule_corner, the vertex stage's
// quad expansion, on a list of inputs so tests can compare the GPU's vertex positions with
// the CPU mirror (src/geometry/cpu/stroke.rs) without capturing a draw. Run by src/probes.rs.

layout(local_size_x = 64) in;

// Per input, two texels' worth: (a.x, a.y, b.x, b.y) and (half_width, analytic, q, unused),
// floats as bits. Layout: src/probes.rs, CapsuleInput::words.
layout(std430, set = 0, binding = 0) readonly buffer Inputs { uvec4 inputs[]; };
// Per input, the corner as float bits: a driver may flush a subnormal float it stores.
layout(std430, set = 0, binding = 1) writeonly buffer Corners { uvec2 corners[]; };

layout(push_constant) uniform CapsuleProbePush { CAPSULE_PROBE_PUSH_MEMBERS } pc;

#include "stroke.glsl"

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) {
        return;
    }
    uvec4 ab = inputs[2u * i];
    uvec4 rest = inputs[2u * i + 1u];
    vec2 a = uintBitsToFloat(ab.xy);
    vec2 b = uintBitsToFloat(ab.zw);
    vec2 corner = capsule_corner(a, b, uintBitsToFloat(rest.x), rest.y != 0u, rest.z);
    corners[i] = floatBitsToUint(corner);
}
