// One curve of any kind, as laid out in the `curves` texel buffer, and its evaluation.
// The includer defines `vec4 curve_point(int index)` (see curves/spline.glsl) and
// `usamplerBuffer curves`. Mirror: src/geometry/cpu/curve.rs.
#ifndef VKCURVES_CURVE_GLSL
#define VKCURVES_CURVE_GLSL

#include "contract.glsl"
#include "curves/hermite.glsl"
#include "curves/catmull_rom.glsl"
#include "curves/bspline.glsl"
#include "curves/path.glsl"

// One curve's description: CurveDesc and curve_desc_from are generated from
// src/shader_types.rs (contract.glsl), as are the kind ids (from CurveKind) and FLAG_DISCS.
// Texels: 0 = first_point, segments, first_velocity, sample_count; 1 = first_sample, kind,
// flags, first_param; 2 = color; 3 = half_width, depth, t_range (floats as bits).
CurveDesc load_curve(uint index)
{
    return curve_desc_from(texelFetch(curves, int(4u * index)), texelFetch(curves, int(4u * index + 1u)),
                           texelFetch(curves, int(4u * index + 2u)), texelFetch(curves, int(4u * index + 3u)));
}

// t_i = i / (n - 1), and t = 0 for a single sample.
float sample_param(uint i, uint n)
{
    return n <= 1u ? 0.0 : float(i) / float(n - 1u);
}

// Sample i of the curve's uniform samples over t_range = [t0, t1]: t0 (1 - u) + t1 u at u = t_i, which
// is u itself, bit for bit, on [0, 1]. `precise`: no fused multiply-add, as in the CPU mirror.
// A fill's ring (FLAG_RING) spreads all but its last sample so, and evaluates the last at the
// first's parameter: the ring closes on the same bits. Mirror: range_param, ring_param.
float curve_param(CurveDesc c, uint i)
{
    bool ring = (c.flags & FLAG_RING) != 0u;
    uint n = ring ? c.sample_count - 1u : c.sample_count;
    float u = sample_param(ring && i == n ? 0u : i, n);
    precise float t = c.t_range.x * (1.0 - u) + c.t_range.y * u;
    return t;
}

// Sample i's parameter: explicit (FLAG_EXPLICIT_T, four to a vec4 from first_param: the
// samples of a width profile, src/geometry/width.rs) or curve_param's. For the vertex stage, which
// has no EXPLICIT_T pipelines; eval.comp reads the same parameters by its specialization.
float sample_t(CurveDesc c, uint i)
{
    if ((c.flags & FLAG_EXPLICIT_T) != 0u) {
        return curve_point(int(c.first_param + i / 4u))[i % 4u];
    }
    return curve_param(c, i);
}

// A build of eval.comp for one kind defines VKCURVES_ONLY_KIND (build.rs): its module then
// holds that kind's code alone. Specialization would remove the rest too, but lavapipe
// translates the whole module at every pipeline creation first, so each kind's code there
// costs start-up time in every process.
#ifdef VKCURVES_ONLY_KIND
#define VKCURVES_HAS_KIND(id) (VKCURVES_ONLY_KIND == id)
#else
#define VKCURVES_HAS_KIND(id) 1
#endif

// Position and first and second derivatives with respect to the curve's global t, for sample
// i at parameter t. Every shader passes a specialization constant (or a constant) as `kind`
// where it can: lavapipe executes both sides of every branch, so only then does a sample pay
// for one kind alone. Bezier splines of any k, the book's ten-point one included, go through
// bezier_spline: cubic_bspline_10's dynamically indexed array is slow on lavapipe and gives
// the same bits (a CPU-mirror test compares the two; the GPU tests compare the shader with the
// mirror).
void evaluate_curve(uint kind, CurveDesc c, uint i, float t, out vec4 p, out vec4 d1, out vec4 d2)
{
    int f = int(c.first_point);
    int k = int(c.segments);
    p = vec4(0.0);
    d1 = vec4(0.0);
    d2 = vec4(0.0);
#if VKCURVES_HAS_KIND(KIND_LINE_ID)
    if (kind == KIND_LINE) {
        vec4 A = curve_point(f), B = curve_point(f + 1);
        p = linear_bezier(A, B, t);
        d1 = linear_bezier_d1(A, B, t);
        d2 = linear_bezier_d2(A, B, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_QUADRATIC_ID)
    if (kind == KIND_QUADRATIC) {
        vec4 A = curve_point(f), B = curve_point(f + 1), C = curve_point(f + 2);
        p = quadratic_bezier(A, B, C, t);
        d1 = quadratic_bezier_d1(A, B, C, t);
        d2 = quadratic_bezier_d2(A, B, C, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_CUBIC_ID)
    if (kind == KIND_CUBIC) {
        vec4 A = curve_point(f), B = curve_point(f + 1), C = curve_point(f + 2), D = curve_point(f + 3);
        p = cubic_bezier(A, B, C, D, t);
        d1 = cubic_bezier_d1(A, B, C, D, t);
        d2 = cubic_bezier_d2(A, B, C, D, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_QUINTIC_ID)
    if (kind == KIND_QUINTIC) {
        vec4 A = curve_point(f), B = curve_point(f + 1), C = curve_point(f + 2);
        vec4 D = curve_point(f + 3), E = curve_point(f + 4);
        p = quintic_bezier(A, B, C, D, E, t);
        d1 = quintic_bezier_d1(A, B, C, D, E, t);
        d2 = quintic_bezier_d2(A, B, C, D, E, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_BEZIER_SPLINE_ID)
    if (kind == KIND_BEZIER_SPLINE) {
        p = bezier_spline(f, k, t);
        d1 = bezier_spline_d1(f, k, t);
        d2 = bezier_spline_d2(f, k, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_HERMITE_ID)
    if (kind == KIND_HERMITE) {
        int v = int(c.first_velocity);
        p = hermite_spline(f, v, k, t);
        d1 = hermite_spline_d1(f, v, k, t);
        d2 = hermite_spline_d2(f, v, k, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_CATMULL_ROM_ID)
    if (kind == KIND_CATMULL_ROM) {
        int knots = int(c.first_velocity);
        p = catmull_rom_spline(f, knots, k, t);
        d1 = catmull_rom_spline_d1(f, knots, k, t);
        d2 = catmull_rom_spline_d2(f, knots, k, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_BSPLINE_ID)
    if (kind == KIND_BSPLINE) {
        p = bspline(f, k, t);
        d1 = bspline_d1(f, k, t);
        d2 = bspline_d2(f, k, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_PATH_ID)
    if (kind == KIND_PATH) {
        p = path_spline(f, k, t);
        d1 = path_spline_d1(f, k, t);
        d2 = path_spline_d2(f, k, t);
    }
#endif
#if VKCURVES_HAS_KIND(KIND_POLYLINE_ID)
    if (kind == KIND_POLYLINE) {
        p = curve_point(f + int(i));
    }
#endif
}

#endif
