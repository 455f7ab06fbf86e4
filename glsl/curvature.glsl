// The signed curvature of the projected curve q = (x, y) / w at one sample, from the
// homogeneous point and its first two derivatives (eval.comp, OUTPUT_CURVATURE). Mirror:
// src/geometry/cpu/curvature.rs, operation for operation.
#ifndef VKCURVES_CURVATURE_GLSL
#define VKCURVES_CURVATURE_GLSL

// kappa = (x'y'' - y'x'') / |q'|^3, positive where the curve turns counter-clockwise (y up)
// (do Carmo, "Differential Geometry of Curves and Surfaces", 1.5). The quotient rule gives
// q' = (P' - q w') / w and q'' = (P'' - 2 w' q' - w'' q) / w. NaN where q' = 0 (a cusp, or a
// curve that stands still): the curvature is undefined there. `precise`: no fused
// multiply-add or reassociation, as in the mirror. Dividing twice (by |q'|^2, then by |q'|)
// keeps |q'|^3 from overflowing f32 for speeds above about 1e12.
float projected_curvature(vec4 p, vec4 d1, vec4 d2)
{
    precise vec2 q = p.xy / p.w;
    precise vec2 q1 = (d1.xy - q * d1.w) / p.w;
    precise vec2 q2 = (d2.xy - 2.0 * d1.w * q1 - d2.w * q) / p.w;
    precise float cross = q1.x * q2.y - q1.y * q2.x;
    precise float speed2 = q1.x * q1.x + q1.y * q1.y;
    precise float kappa = cross / speed2 / sqrt(speed2);
    return speed2 > 0.0 ? kappa : uintBitsToFloat(0x7fc00000u);
}

#endif
