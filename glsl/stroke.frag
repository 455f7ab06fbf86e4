#version 460
// Keeps the samples within half the stroke width of the segment (a capsule: round ends).
// Runs per sample under MSAA (sample shading), so coverage is exact at every sample position;
// the stencil test lets each sample take a curve's color once, so translucent strokes do not
// darken where capsules overlap.

layout(location = 0) sample in vec2 v_pixel;
layout(location = 1) flat in vec2 v_a;
layout(location = 2) flat in vec2 v_b;
layout(location = 3) flat in vec4 v_color;
layout(location = 4) flat in float v_radius;

layout(location = 0) out vec4 out_color;

void main()
{
    vec2 pa = v_pixel - v_a;
    vec2 ba = v_b - v_a;
    float h = clamp(dot(pa, ba) / max(dot(ba, ba), 1e-12), 0.0, 1.0);
    if (length(pa - ba * h) > v_radius) {
        discard;
    }
    // Premultiplied alpha: blending is ONE, ONE_MINUS_SRC_ALPHA.
    out_color = vec4(v_color.rgb * v_color.a, v_color.a);
}
