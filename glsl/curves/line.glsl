// Linear interpolation: the degree-1 Bezier curve (SuperBible ch. 4, "Interpolation", fig. 4.13).
// Mirror: src/geometry/cpu/line.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
#ifndef VKCURVES_LINE_GLSL
#define VKCURVES_LINE_GLSL

// P(t) = mix(A, B, t) = A(1 - t) + Bt. GLSL defines mix exactly this way (erratum 7: the
// published vmath.h gets it wrong), which is also glam's `lerp`.
vec4 linear_bezier(vec4 A, vec4 B, float t)
{
    return mix(A, B, t);
}

// P'(t) = B - A
vec4 linear_bezier_d1(vec4 A, vec4 B, float t)
{
    return B - A;
}

// P''(t) = 0
vec4 linear_bezier_d2(vec4 A, vec4 B, float t)
{
    return vec4(0.0);
}

#endif
