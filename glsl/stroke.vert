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
// Every sample's half width in pixels, by the same index (CurveDesc.first_sample + i): the
// curve's constant one, or its width profile's (src/geometry/width.rs).
layout(set = 0, binding = 3) uniform samplerBuffer radii;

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
// The half widths at prev, a, b and next: each segment is a tapered capsule (taper.glsl).
layout(location = 4) flat out vec4 v_radii;
layout(location = 5) flat out float v_depth;

vec3 evaluate_pixel(CurveDesc c, uint i)
{
    vec4 p, d1, d2;
    evaluate_curve(c.kind, c, i, sample_t(c, i), p, d1, d2);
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
    // Sample indices of prev, a, b and next in `radii`.
    uvec4 r;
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
        uint ip = discs || i0 == 0u ? i0 : i0 - 1u;
        uint in_ = discs || i1 == last ? i1 : i1 + 1u;
        prev = ip == i0 ? a.xy : evaluate_pixel(c, ip).xy;
        next = in_ == i1 ? b.xy : evaluate_pixel(c, in_).xy;
        r = c.first_sample + uvec4(ip, i0, i1, in_);
    } else {
        uint n = pc.sample_total;
        uvec4 sa = texelFetch(samples, int(quad_index));
        id = sa.w;
        CurveDesc c = load_curve(id);
        a = uintBitsToFloat(sa.xyz);
        b = a;
        prev = a.xy;
        next = a.xy;
        r = uvec4(quad_index);
        if ((c.flags & FLAG_DISCS) == 0u && c.sample_count > 1u) {
            uvec4 sb = texelFetch(samples, int(min(quad_index + 1u, n - 1u)));
            // A curve's last sample starts no segment; a fill's ring is never stroked.
            draw = quad_index + 1u < n && sb.w == id && (c.flags & FLAG_RING) == 0u;
            b = uintBitsToFloat(sb.xyz);
            uvec4 sp = texelFetch(samples, int(max(quad_index, 1u) - 1u));
            uvec4 sn = texelFetch(samples, int(min(quad_index + 2u, n - 1u)));
            bool has_prev = quad_index > 0u && sp.w == id;
            bool has_next = quad_index + 2u < n && sn.w == id;
            prev = has_prev ? uintBitsToFloat(sp.xy) : a.xy;
            next = has_next ? uintBitsToFloat(sn.xy) : b.xy;
            uint ib = min(quad_index + 1u, n - 1u);
            r = uvec4(has_prev ? quad_index - 1u : quad_index, quad_index, ib,
                      has_next ? quad_index + 2u : ib);
        }
    }
    CurveDesc style = load_curve(id);
    vec4 radius = vec4(texelFetch(radii, int(r.x)).x, texelFetch(radii, int(r.y)).x,
                       texelFetch(radii, int(r.z)).x, texelFetch(radii, int(r.w)).x);

    // The quad of the capsule of the larger radius holds the tapered one.
    vec2 pixel = capsule_corner(a.xy, b.xy, max(radius.y, radius.z), ANALYTIC, q);
    float depth = capsule_corner_at_end(q) ? b.z : a.z;

    v_pixel = pixel;
    v_segment = vec4(a.xy, b.xy);
    v_neighbours = vec4(prev, next);
    v_color = style.color;
    v_radii = radius;
    v_depth = style.depth;
    // A skipped quad collapses to a point: no fragments. The point is inside the view volume,
    // since a primitive that needs clipping sends lavapipe down its slow path.
    gl_Position = draw ? vec4(pixel / pc.viewport * 2.0 - 1.0, depth, 1.0) : vec4(0.0, 0.0, 0.5, 1.0);
}
