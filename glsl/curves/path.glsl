// SVG path data (beyond the book) as k cubic Bezier segments of four points each,
// curve_point(first + 4i) .. curve_point(first + 4i + 3). The parser (src/geometry/svg_path.rs) raises
// lines and quadratics to cubics exactly (degree elevation, in f64), and a move-to starts a new
// subpath: its segments follow on, the renderer strokes each subpath apart.
// Mirror: src/geometry/cpu/path.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
#ifndef VKCURVES_PATH_GLSL
#define VKCURVES_PATH_GLSL

#include "curves/spline.glsl"

vec4 path_spline(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    int j = first + 4 * i;
    return cubic_bezier(curve_point(j), curve_point(j + 1), curve_point(j + 2), curve_point(j + 3), s);
}

// dP/dt = k dP/ds
vec4 path_spline_d1(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    int j = first + 4 * i;
    return float(k) * cubic_bezier_d1(curve_point(j), curve_point(j + 1), curve_point(j + 2), curve_point(j + 3), s);
}

// d2P/dt2 = k^2 d2P/ds2
vec4 path_spline_d2(int first, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    int j = first + 4 * i;
    return (float(k) * float(k)) * cubic_bezier_d2(curve_point(j), curve_point(j + 1), curve_point(j + 2), curve_point(j + 3), s);
}

#endif
