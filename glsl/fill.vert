#version 460
#include "contract.glsl"
// A fill's ring as a triangle fan for the quad path's stencil-then-cover (src/gpu/render/
// quads.rs): vertex 3t + {0, 1, 2} of a draw is ring sample {0, t + 1, t + 2} of the ring
// desc `pc.curve`. The stencil pass counts each sample's winding number from the fans'
// facing (or its parity); the cover pass draws the same fans where the count is not zero.
// Samples from eval.comp, or (EVAL_IN_VERTEX) evaluated here with the curve library, as
// stroke.vert does; a ring's last sample is its first (FLAG_RING, curve_param).

layout(constant_id = STROKE_SPEC_EVAL_IN_VERTEX) const bool EVAL_IN_VERTEX = false;

layout(set = 0, binding = 0) uniform samplerBuffer points;
layout(set = 0, binding = 1) uniform usamplerBuffer curves;
layout(set = 0, binding = 2) uniform usamplerBuffer samples;
layout(set = 0, binding = 3) uniform samplerBuffer radii;

vec4 curve_point(int index)
{
    return texelFetch(points, index);
}

#include "curve.glsl"
#include "stroke.glsl"

layout(push_constant) uniform StrokePush { STROKE_PUSH_MEMBERS } pc;

layout(location = 0) flat out vec4 v_color;

void main()
{
    CurveDesc c = load_curve(pc.curve);
    uint t = uint(gl_VertexIndex) / 3u;
    uint corner = uint(gl_VertexIndex) % 3u;
    uint i = min(corner == 0u ? 0u : t + corner, c.sample_count - 1u);
    vec2 pixel;
    if (EVAL_IN_VERTEX) {
        vec4 p, d1, d2;
        evaluate_curve(c.kind, c, i, sample_t(c, i), p, d1, d2);
        pixel = pixel_from_world(pc.clip_from_world, pc.viewport, p).xy;
    } else {
        pixel = uintBitsToFloat(texelFetch(samples, int(c.first_sample + i)).xy);
    }
    v_color = c.color;
    gl_Position = vec4(pixel / pc.viewport * 2.0 - 1.0, 0.5, 1.0);
}
