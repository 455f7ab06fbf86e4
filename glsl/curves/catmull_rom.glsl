// Catmull-Rom spline through k + 1 welds (beyond the book; Catmull and Rom 1974), uniform,
// centripetal or chordal by its knot exponent alpha (Yuksel, Schaefer and Keyser,
// "Parameterization and applications of Catmull-Rom curves", Computer-Aided Design 43(7), 2011).
//
// Inputs, prepared on the CPU (src/geometry/curve.rs):
// * points E_0 .. E_(k+2): the welds with a reflected neighbour at each end,
//   E_0 = 2 P_0 - P_1 and E_(k+2) = 2 P_k - P_(k-1); segment i runs from E_(i+1) to E_(i+2);
// * per segment one vec4 (a, b, c, 0): the knot intervals |E_(j+1) - E_j|^alpha of its three
//   chords (GLSL pow is not Rust's powf, so the GPU is given the intervals, not alpha).
//
// The Barry-Goldman tangents at the segment's ends, in the knot parameter, scaled by b to the
// segment's own s in [0, 1], make it the Hermite segment (E1, V1, E2, V2):
//   V1 = b ((E1 - E0) / a - (E2 - E0) / (a + b) + (E2 - E1) / b)
//   V2 = b ((E2 - E1) / b - (E3 - E1) / (b + c) + (E3 - E2) / c)
// For alpha = 0 (a = b = c = 1) this is V = (E2 - E0) / 2 at every weld. The spline is C1 in the
// knot parameter; with unequal intervals the global t (which spans segments equally) sees the
// speed change at a weld: G1 there, not C1.
// Mirror: src/geometry/cpu/catmull_rom.rs (same names, same operation order; tests/gpu/eval.rs checks the two
// agree bit for bit on lavapipe).
#ifndef VKCURVES_CATMULL_ROM_GLSL
#define VKCURVES_CATMULL_ROM_GLSL

#include "curves/hermite.glsl"

void catmull_rom_tangents(vec4 E0, vec4 E1, vec4 E2, vec4 E3, vec4 knots, out vec4 V1, out vec4 V2)
{
    float a = knots.x, b = knots.y, c = knots.z;
    precise vec4 v1 = b * ((E1 - E0) / a - (E2 - E0) / (a + b) + (E2 - E1) / b);
    precise vec4 v2 = b * ((E2 - E1) / b - (E3 - E1) / (b + c) + (E3 - E2) / c);
    V1 = v1;
    V2 = v2;
}

// Segment i of the spline whose extended points start at `first` and knots at `knots`.
void catmull_rom_segment(int first, int knots, int i, out vec4 E1, out vec4 V1, out vec4 E2, out vec4 V2)
{
    int j = first + i;
    vec4 E0 = curve_point(j);
    E1 = curve_point(j + 1);
    E2 = curve_point(j + 2);
    vec4 E3 = curve_point(j + 3);
    catmull_rom_tangents(E0, E1, E2, E3, curve_point(knots + i), V1, V2);
}

vec4 catmull_rom_spline(int first, int knots, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    vec4 E1, V1, E2, V2;
    catmull_rom_segment(first, knots, i, E1, V1, E2, V2);
    return hermite_segment(E1, V1, E2, V2, s);
}

// dP/dt = k dP/ds
vec4 catmull_rom_spline_d1(int first, int knots, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    vec4 E1, V1, E2, V2;
    catmull_rom_segment(first, knots, i, E1, V1, E2, V2);
    return float(k) * hermite_segment_d1(E1, V1, E2, V2, s);
}

// d2P/dt2 = k^2 d2P/ds2
vec4 catmull_rom_spline_d2(int first, int knots, int k, float t)
{
    int i;
    float s;
    spline_segment(t, k, i, s);
    vec4 E1, V1, E2, V2;
    catmull_rom_segment(first, knots, i, E1, V1, E2, V2);
    return (float(k) * float(k)) * hermite_segment_d2(E1, V1, E2, V2, s);
}

#endif
