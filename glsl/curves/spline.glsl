// Composite cubic Bezier splines (SuperBible ch. 4, "Splines", fig. 4.16). The book calls the
// ten-point curve a "cubic B-spline"; it is a piecewise cubic Bezier curve (erratum 3): it passes
// through its welds and is only C0 there unless the neighbouring handles are aligned.
// Mirror: src/geometry/cpu/spline.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
#ifndef VKCURVES_SPLINE_GLSL
#define VKCURVES_SPLINE_GLSL

#include "curves/bezier.glsl"

// Control point `index` of the curve being evaluated. The shader that includes this file
// defines it (ours read a texel buffer), so the general spline works on any point source.
vec4 curve_point(int index);

// Maps a global t in [0, 1] over k segments to a segment i and its own parameter s:
//   f = t k,  i = min(floor(f), k - 1),  s = f - i.
// Erratum 1: the book's listing takes s = fract(t), evaluating every segment at the global t.
// The min() makes t = 1 the end of the last segment instead of the start of a segment k.
void spline_segment(float t, int k, out int i, out float s)
{
    float f = clamp(t, 0.0, 1.0) * float(k);
    i = min(int(floor(f)), k - 1);
#ifdef VKCURVES_BOOK_FRACT_BUG
    // The book's bug, compiled only into the test-only `Variant::BookFractBug` shaders that
    // the negative controls use to prove our comparisons can fail.
    s = fract(clamp(t, 0.0, 1.0));
#else
    s = f - float(i);
#endif
}

// Ten points A..J, three segments (A B C D), (D E F G), (G H I J); welds D and G.
vec4 cubic_bspline_10(vec4 CP[10], float t)
{
    int i;
    float s;
    spline_segment(t, 3, i, s);
    return cubic_bezier(CP[i * 3], CP[i * 3 + 1], CP[i * 3 + 2], CP[i * 3 + 3], s);
}

// dP/dt = 3 dP/ds: the global t runs three times slower than each segment's s.
vec4 cubic_bspline_10_d1(vec4 CP[10], float t)
{
    int i;
    float s;
    spline_segment(t, 3, i, s);
    return 3.0 * cubic_bezier_d1(CP[i * 3], CP[i * 3 + 1], CP[i * 3 + 2], CP[i * 3 + 3], s);
}

// d2P/dt2 = 9 d2P/ds2
vec4 cubic_bspline_10_d2(vec4 CP[10], float t)
{
    int i;
    float s;
    spline_segment(t, 3, i, s);
    return 9.0 * cubic_bezier_d2(CP[i * 3], CP[i * 3 + 1], CP[i * 3 + 2], CP[i * 3 + 3], s);
}

// k segments on the 3k + 1 points curve_point(first) .. curve_point(first + 3k).
vec4 bezier_spline(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    int j = first + 3 * i;
    return cubic_bezier(curve_point(j), curve_point(j + 1), curve_point(j + 2), curve_point(j + 3), s);
}

// dP/dt = k dP/ds
vec4 bezier_spline_d1(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    int j = first + 3 * i;
    return float(k) * cubic_bezier_d1(curve_point(j), curve_point(j + 1), curve_point(j + 2), curve_point(j + 3), s);
}

// d2P/dt2 = k^2 d2P/ds2
vec4 bezier_spline_d2(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    int j = first + 3 * i;
    return (float(k) * float(k)) * cubic_bezier_d2(curve_point(j), curve_point(j + 1), curve_point(j + 2), curve_point(j + 3), s);
}

#endif
