// One curve of any kind, as laid out in the `Curves` storage buffer, and its evaluation.
// The includer defines `vec4 curve_point(int index)` (see curves/spline.glsl).
// Keep in sync with src/shader_types.rs (CurveDesc, kind numbers) and src/cpu/curve.rs.
#ifndef VKCURVES_CURVE_GLSL
#define VKCURVES_CURVE_GLSL

#include "curves/hermite.glsl"

const uint KIND_LINE = 0u;
const uint KIND_QUADRATIC = 1u;
const uint KIND_CUBIC = 2u;
const uint KIND_QUINTIC = 3u;
const uint KIND_BEZIER_SPLINE = 4u;
const uint KIND_HERMITE = 5u;

// std430, 64 bytes. Keep in sync with src/shader_types.rs.
struct CurveDesc {
    uint kind;
    uint first_point;    // index of the first control point (or weld) in the points buffer
    uint segments;       // k for splines, 1 otherwise
    uint first_velocity; // hermite: index of the first velocity in the points buffer
    uint sample_count;   // n >= 1
    uint first_sample;   // running sum of earlier curves' sample counts
    uint flags;
    uint pad0;
    vec4 color;          // renderer: straight (not premultiplied) RGBA
    float half_width;    // renderer: half the stroke width, pixels
    float pad1;
    float pad2;
    float pad3;
};

// t_i = i / (n - 1), and t = 0 for a single sample.
float sample_param(uint i, uint n)
{
    return n <= 1u ? 0.0 : float(i) / float(n - 1u);
}

// Position and first and second derivatives with respect to the curve's global t.
void evaluate_curve(CurveDesc c, float t, out vec4 p, out vec4 d1, out vec4 d2)
{
    int f = int(c.first_point);
    int k = int(c.segments);
    if (c.kind == KIND_LINE) {
        vec4 A = curve_point(f), B = curve_point(f + 1);
        p = linear_bezier(A, B, t);
        d1 = linear_bezier_d1(A, B, t);
        d2 = linear_bezier_d2(A, B, t);
    } else if (c.kind == KIND_QUADRATIC) {
        vec4 A = curve_point(f), B = curve_point(f + 1), C = curve_point(f + 2);
        p = quadratic_bezier(A, B, C, t);
        d1 = quadratic_bezier_d1(A, B, C, t);
        d2 = quadratic_bezier_d2(A, B, C, t);
    } else if (c.kind == KIND_CUBIC) {
        vec4 A = curve_point(f), B = curve_point(f + 1), C = curve_point(f + 2), D = curve_point(f + 3);
        p = cubic_bezier(A, B, C, D, t);
        d1 = cubic_bezier_d1(A, B, C, D, t);
        d2 = cubic_bezier_d2(A, B, C, D, t);
    } else if (c.kind == KIND_QUINTIC) {
        vec4 A = curve_point(f), B = curve_point(f + 1), C = curve_point(f + 2);
        vec4 D = curve_point(f + 3), E = curve_point(f + 4);
        p = quintic_bezier(A, B, C, D, E, t);
        d1 = quintic_bezier_d1(A, B, C, D, E, t);
        d2 = quintic_bezier_d2(A, B, C, D, E, t);
    } else if (c.kind == KIND_BEZIER_SPLINE && k == 3) {
        // The book's fixed-size function, so it runs on the GPU as written (errata fixed).
        vec4 CP[10];
        for (int j = 0; j < 10; j++) {
            CP[j] = curve_point(f + j);
        }
        p = cubic_bspline_10(CP, t);
        d1 = cubic_bspline_10_d1(CP, t);
        d2 = cubic_bspline_10_d2(CP, t);
    } else if (c.kind == KIND_BEZIER_SPLINE) {
        p = bezier_spline(f, k, t);
        d1 = bezier_spline_d1(f, k, t);
        d2 = bezier_spline_d2(f, k, t);
    } else {
        int v = int(c.first_velocity);
        p = hermite_spline(f, v, k, t);
        d1 = hermite_spline_d1(f, v, k, t);
        d2 = hermite_spline_d2(f, v, k, t);
    }
}

#endif
