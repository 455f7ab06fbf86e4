#version 460
#include "contract.glsl"
// Strokes curves as chains of capsules, one quad per segment between consecutive samples; no
// vertex buffer. The fragment shader keeps the pixels within half the stroke width of the
// segment, so the union of capsules is the polyline's exact stroke with round joins and caps,
// and zero-length segments (coincident points, cusps) become discs instead of NaNs.
//
// Two ways to get the samples (specialization constant EVAL_IN_VERTEX):
// * false (the default path): eval.comp has evaluated every curve's samples in pixels, in draw
//   order, each tagged with its curve; vertices 4g..4g+3 are the quad from sample g to g+1
//   (nothing where g is a curve's last sample). One draw covers every curve.
// * true: one draw per curve (push constant `curve`) and this shader evaluates samples s and
//   s + 1 itself with the curve library: the book's "curves in the vertex shader".
// Specialization ids, the push-constant block (StrokePush: `curve` is the curve an
// EVAL_IN_VERTEX draw strokes, `sample_total` the samples otherwise) and CurveDesc come from
// contract.glsl, generated from src/shader_types.rs.

layout(constant_id = STROKE_SPEC_EVAL_IN_VERTEX) const bool EVAL_IN_VERTEX = false;
// Analytic coverage at one sample per pixel (true) or exact coverage per MSAA sample (false).
layout(constant_id = STROKE_SPEC_ANALYTIC) const bool ANALYTIC = true;

layout(set = 0, binding = 0) uniform samplerBuffer points;
layout(set = 0, binding = 1) uniform usamplerBuffer curves;
// EVAL_IN_VERTEX false: eval.comp's output, (pixel x, pixel y, depth as float bits, curve).
layout(set = 0, binding = 2) uniform usamplerBuffer samples;

vec4 curve_point(int index)
{
    return texelFetch(points, index);
}

#include "curve.glsl"
#include "stroke.glsl"

layout(push_constant) uniform StrokePush { STROKE_PUSH_MEMBERS } pc;

// Packed into few vec4s: lavapipe stores every input of every triangle while binning, so
// each one costs memory and time in proportion to the triangle count.
layout(location = 0) out vec2 v_pixel;
layout(location = 1) flat out vec4 v_segment;    // a.xy, b.xy
// The neighbouring segments' far ends (equal to a / b at a curve's ends).
layout(location = 2) flat out vec4 v_neighbours; // prev.xy, next.xy
layout(location = 3) flat out vec4 v_color;
layout(location = 4) flat out vec2 v_radius_depth;

vec3 evaluate_pixel(CurveDesc c, uint i)
{
    vec4 p, d1, d2;
    evaluate_curve(c.kind, c, i, curve_param(c, i), p, d1, d2);
    return pixel_from_world(pc.clip_from_world, pc.viewport, p);
}

void main()
{
    // Four vertices per quad; the index buffer makes its two triangles (0 1 2, 0 2 3), so
    // the vertex stage shades four vertices per quad instead of six.
    uint quad_index = uint(gl_VertexIndex) / 4u;
    uint q = uint(gl_VertexIndex) % 4u;
    uint id;
    vec3 a, b;
    vec2 prev, next;
    bool draw = true;
    if (EVAL_IN_VERTEX) {
        id = pc.curve;
        CurveDesc c = load_curve(id);
        uint last = c.sample_count - 1u;
        uint i0 = min(quad_index, last);
        bool discs = (c.flags & FLAG_DISCS) != 0u;
        uint i1 = discs ? i0 : min(quad_index + 1u, last);
        a = evaluate_pixel(c, i0);
        b = i1 == i0 ? a : evaluate_pixel(c, i1);
        prev = discs || i0 == 0u ? a.xy : evaluate_pixel(c, i0 - 1u).xy;
        next = discs || i1 == last ? b.xy : evaluate_pixel(c, i1 + 1u).xy;
    } else {
        uint n = pc.sample_total;
        uvec4 sa = texelFetch(samples, int(quad_index));
        id = sa.w;
        CurveDesc c = load_curve(id);
        a = uintBitsToFloat(sa.xyz);
        b = a;
        prev = a.xy;
        next = a.xy;
        if ((c.flags & FLAG_DISCS) == 0u && c.sample_count > 1u) {
            uvec4 sb = texelFetch(samples, int(min(quad_index + 1u, n - 1u)));
            // A curve's last sample starts no segment.
            draw = quad_index + 1u < n && sb.w == id;
            b = uintBitsToFloat(sb.xyz);
            uvec4 sp = texelFetch(samples, int(max(quad_index, 1u) - 1u));
            uvec4 sn = texelFetch(samples, int(min(quad_index + 2u, n - 1u)));
            prev = quad_index > 0u && sp.w == id ? uintBitsToFloat(sp.xy) : a.xy;
            next = quad_index + 2u < n && sn.w == id ? uintBitsToFloat(sn.xy) : b.xy;
        }
    }
    CurveDesc style = load_curve(id);
    float half_width = style.half_width;

    vec2 pixel = capsule_corner(a.xy, b.xy, half_width, ANALYTIC, q);
    float depth = capsule_corner_at_end(q) ? b.z : a.z;

    v_pixel = pixel;
    v_segment = vec4(a.xy, b.xy);
    v_neighbours = vec4(prev, next);
    v_color = style.color;
    v_radius_depth = vec2(half_width, style.depth);
    // A skipped quad collapses to a point: no fragments. The point is inside the view volume,
    // since a primitive that needs clipping sends lavapipe down its slow path.
    gl_Position = draw ? vec4(pixel / pc.viewport * 2.0 - 1.0, depth, 1.0) : vec4(0.0, 0.0, 0.5, 1.0);
}
