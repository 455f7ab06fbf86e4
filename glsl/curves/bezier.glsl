// Bezier curves of degree 2, 3 and 4 built by layering mix (de Casteljau's algorithm), as in
// SuperBible ch. 4, "Curves" (figs. 4.14, 4.15). Each degree calls the one below it.
// Derivatives use the hodograph: the derivative of a degree-n Bezier curve on points P_j is
// n times the degree-(n-1) Bezier curve on the differences (P_{j+1} - P_j).
// Mirror: src/geometry/cpu/bezier.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
//
// The derivatives are `precise`: without it Mesa folds the differences algebraically, e.g. a
// Hermite handle's (P + V/3) - P into V/3, so lavapipe no longer matched the CPU mirror
// (measured: 710 of 19332 values differed in tests/gpu/eval.rs; 0 with precise). `mix` itself
// needs no qualifier: lavapipe already evaluates it exactly as written.
#ifndef VKCURVES_BEZIER_GLSL
#define VKCURVES_BEZIER_GLSL

#include "curves/line.glsl"

// P(t) = (1-t)^2 A + 2t(1-t) B + t^2 C
vec4 quadratic_bezier(vec4 A, vec4 B, vec4 C, float t)
{
    vec4 D = mix(A, B, t);
    vec4 E = mix(B, C, t);
    return mix(D, E, t);
}

// P'(t) = 2 [(1-t)(B - A) + t(C - B)]
vec4 quadratic_bezier_d1(vec4 A, vec4 B, vec4 C, float t)
{
    precise vec4 d = 2.0 * linear_bezier(B - A, C - B, t);
    return d;
}

// P''(t) = 2 (C - 2B + A), written as a difference of differences.
vec4 quadratic_bezier_d2(vec4 A, vec4 B, vec4 C, float t)
{
    precise vec4 d = 2.0 * ((C - B) - (B - A));
    return d;
}

// P(t) = (1-t)^3 A + 3t(1-t)^2 B + 3t^2(1-t) C + t^3 D
vec4 cubic_bezier(vec4 A, vec4 B, vec4 C, vec4 D, float t)
{
    vec4 E = mix(A, B, t);
    vec4 F = mix(B, C, t);
    vec4 G = mix(C, D, t);
    return quadratic_bezier(E, F, G, t);
}

// P'(t) = 3 Q(t) with Q the quadratic on (B - A, C - B, D - C)
vec4 cubic_bezier_d1(vec4 A, vec4 B, vec4 C, vec4 D, float t)
{
    precise vec4 d = 3.0 * quadratic_bezier(B - A, C - B, D - C, t);
    return d;
}

// P''(t) = 6 L(t) with L the line on the second differences (C - 2B + A, D - 2C + B)
vec4 cubic_bezier_d2(vec4 A, vec4 B, vec4 C, vec4 D, float t)
{
    precise vec4 d = 6.0 * linear_bezier((C - B) - (B - A), (D - C) - (C - B), t);
    return d;
}

// Five control points, so this is the degree-4 (quartic) curve, not a quintic (erratum 2); the
// book's name is kept. P(t) = sum_j C(4,j) t^j (1-t)^(4-j) P_j
vec4 quintic_bezier(vec4 A, vec4 B, vec4 C, vec4 D, vec4 E, float t)
{
    vec4 F = mix(A, B, t);
    vec4 G = mix(B, C, t);
    vec4 H = mix(C, D, t);
    vec4 I = mix(D, E, t);
    return cubic_bezier(F, G, H, I, t);
}

// P'(t) = 4 K(t) with K the cubic on the first differences
vec4 quintic_bezier_d1(vec4 A, vec4 B, vec4 C, vec4 D, vec4 E, float t)
{
    precise vec4 d = 4.0 * cubic_bezier(B - A, C - B, D - C, E - D, t);
    return d;
}

// P''(t) = 12 Q(t) with Q the quadratic on the second differences
vec4 quintic_bezier_d2(vec4 A, vec4 B, vec4 C, vec4 D, vec4 E, float t)
{
    precise vec4 d = 12.0 * quadratic_bezier((C - B) - (B - A), (D - C) - (C - B), (E - D) - (D - C), t);
    return d;
}

#endif
