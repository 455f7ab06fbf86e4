// Cubic Hermite spline from welds and velocities (SuperBible ch. 4, end of "Splines"). Each
// segment is the cubic Bezier curve (P0, P0 + V0/3, P1 - V1/3, P1): a cubic Bezier's derivative
// at s = 0 is 3 (B - A), so handles at V/3 make dP/ds = V at every weld. The book's D +- V gives
// a velocity of 3V (erratum 5). Shared velocities make the spline C1, not C2 (erratum 4).
// Mirror: src/geometry/cpu/hermite.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
#ifndef VKCURVES_HERMITE_GLSL
#define VKCURVES_HERMITE_GLSL

#include "curves/spline.glsl"

// One segment on its own s in [0, 1].
vec4 hermite_segment(vec4 P0, vec4 V0, vec4 P1, vec4 V1, float s)
{
    return cubic_bezier(P0, P0 + V0 / 3.0, P1 - V1 / 3.0, P1, s);
}

vec4 hermite_segment_d1(vec4 P0, vec4 V0, vec4 P1, vec4 V1, float s)
{
    return cubic_bezier_d1(P0, P0 + V0 / 3.0, P1 - V1 / 3.0, P1, s);
}

vec4 hermite_segment_d2(vec4 P0, vec4 V0, vec4 P1, vec4 V1, float s)
{
    return cubic_bezier_d2(P0, P0 + V0 / 3.0, P1 - V1 / 3.0, P1, s);
}

// k segments over welds curve_point(welds + j) and velocities curve_point(velocities + j),
// j = 0..k; the global t in [0, 1] spans all segments.
vec4 hermite_spline(int welds, int velocities, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    return hermite_segment(curve_point(welds + i), curve_point(velocities + i),
                           curve_point(welds + i + 1), curve_point(velocities + i + 1), s);
}

// dP/dt = k dP/ds
vec4 hermite_spline_d1(int welds, int velocities, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    return float(k) * hermite_segment_d1(curve_point(welds + i), curve_point(velocities + i),
                                         curve_point(welds + i + 1), curve_point(velocities + i + 1), s);
}

// d2P/dt2 = k^2 d2P/ds2
vec4 hermite_spline_d2(int welds, int velocities, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    return (float(k) * float(k)) * hermite_segment_d2(curve_point(welds + i), curve_point(velocities + i),
                                                      curve_point(welds + i + 1), curve_point(velocities + i + 1), s);
}

#endif
