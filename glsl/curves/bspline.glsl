// Uniform cubic B-spline (beyond the book). n >= 4 control points make k = n - 3 segments;
// segment i blends P_i .. P_(i+3) with the uniform cubic B-spline basis, evaluated here in its
// Bezier form (Boehm's conversion; e.g. Farin, "Curves and Surfaces for CAGD", 5th ed., 7.3):
//   B0 = (P_i + 4 P_(i+1) + P_(i+2)) / 6     B1 = (2 P_(i+1) + P_(i+2)) / 3
//   B2 = (P_(i+1) + 2 P_(i+2)) / 3           B3 = (P_(i+1) + 4 P_(i+2) + P_(i+3)) / 6
// Neighbouring segments share B3 = B0 and, unlike the book's Bezier spline, their first and
// second derivatives there: the curve is C2. It does not pass through its control points;
// tripling an end point pins the curve to it.
// Mirror: src/geometry/cpu/bspline.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
#ifndef VKCURVES_BSPLINE_GLSL
#define VKCURVES_BSPLINE_GLSL

#include "curves/spline.glsl"

// The Bezier points of the segment on curve_point(j) .. curve_point(j + 3). `precise`: the
// sums must not be reassociated, or the GPU would leave the CPU mirror's bits.
void bspline_bezier(int j, out vec4 B0, out vec4 B1, out vec4 B2, out vec4 B3)
{
    vec4 P0 = curve_point(j), P1 = curve_point(j + 1), P2 = curve_point(j + 2), P3 = curve_point(j + 3);
    precise vec4 b0 = (P0 + 4.0 * P1 + P2) / 6.0;
    precise vec4 b1 = (2.0 * P1 + P2) / 3.0;
    precise vec4 b2 = (P1 + 2.0 * P2) / 3.0;
    precise vec4 b3 = (P1 + 4.0 * P2 + P3) / 6.0;
    B0 = b0;
    B1 = b1;
    B2 = b2;
    B3 = b3;
}

// k segments on the k + 3 points curve_point(first) .. curve_point(first + k + 2).
vec4 bspline(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    vec4 B0, B1, B2, B3;
    bspline_bezier(first + i, B0, B1, B2, B3);
    return cubic_bezier(B0, B1, B2, B3, s);
}

// dP/dt = k dP/ds
vec4 bspline_d1(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    vec4 B0, B1, B2, B3;
    bspline_bezier(first + i, B0, B1, B2, B3);
    return float(k) * cubic_bezier_d1(B0, B1, B2, B3, s);
}

// d2P/dt2 = k^2 d2P/ds2
vec4 bspline_d2(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    vec4 B0, B1, B2, B3;
    bspline_bezier(first + i, B0, B1, B2, B3);
    return (float(k) * float(k)) * cubic_bezier_d2(B0, B1, B2, B3, s);
}

#endif
