// The tapered capsule: the convex hull of the discs of radius ra at a and rb at b, the piece a
// variable-width stroke draws between two samples (src/geometry/width.rs), and its analytic coverage.
// Shared by raster.comp (tiles) and stroke.frag (quads); mirror: src/geometry/cpu/taper.rs, same
// operations in the same order. Where ra = rb these are, operation for operation, the
// capsule code each rasterizer had before (no `precise`, raster.comp multiplying by the
// inverse and stroke.frag dividing), so constant-width strokes keep their bits.
//
// The hull is the envelope of the discs whose centers and radii interpolate linearly,
// c(l) = a + (b - a) l, r(l) = ra + (rb - ra) l, l in [0, 1]. With u the unit chord, L its
// length and sin(th) = (ra - rb) / L, each outer tangent line has normal m = sin(th) u +
// cos(th) n (n normal to u, toward the point's side) and touches disc l at c(l) + r(l) m, at
// distance l L cos(th) along the line from its touch point on disc a. So for a point p whose
// coordinates are x along u and y = |across| from a, k = x cos(th) - y sin(th) is that
// distance for p's foot on the line, l = clamp(k / (L cos(th)), 0, 1) names the disc whose
// boundary is nearest p (disc a before the line's touch points, disc b after them), and p lies
// at |p - c(l)| from its center along its normal there. Coverage then is today's one-pixel
// band across the edge of that disc (as stroke.frag's capsules): for ra = rb it is the
// capsule's exactly. When |ra - rb| >= L one disc holds the other and the hull is the larger.
// Derived here; the same construction is Inigo Quilez's "uneven capsule" distance
// (iquilezles.org/articles/distfunctions2d).
#ifndef VKCURVES_TAPER_GLSL
#define VKCURVES_TAPER_GLSL

// One segment's tapered capsule, set up once for all the pixels it is tested against. With
// X = dot(p - a, b - a) = L x and Y = |cross(b - a, p - a)| = L y, l = (X - Y tan(th)) / L^2.
struct Taper {
    vec2 a;    // start (the larger disc's center when it holds the other)
    vec2 ba;   // b - a (zero when one disc holds the other)
    float ra;  // radius at a
    float dr;  // rb - ra
    float tn;  // tan(th), th the tangent lines' tilt: sin(th) = (ra - rb) / L
    float den; // max(L^2, 1e-12)
    float inv; // 1 / den
};

Taper taper_segment(vec2 a, vec2 b, float ra, float rb)
{
    Taper t;
    t.a = a;
    t.ba = b - a;
    t.ra = ra;
    t.dr = rb - ra;
    t.tn = 0.0;
    t.den = max(dot(t.ba, t.ba), 1e-12);
    t.inv = 1.0 / t.den;
    if (ra != rb) {
        float len = sqrt(dot(t.ba, t.ba));
        float sn = (ra - rb) / max(len, 1e-30);
        float cs = sqrt(max(1.0 - sn * sn, 0.0));
        if (len * cs > 1e-6) {
            t.tn = sn / cs;
        } else {
            // One disc holds the other (or the segment has no length): the larger disc.
            t.a = ra >= rb ? a : b;
            t.ba = vec2(0.0);
            t.ra = max(ra, rb);
            t.dr = 0.0;
        }
    }
    return t;
}

// The parameter l of the disc whose boundary is nearest p (pa = p - a), by the inverse
// (raster.comp) or by division (stroke.frag).
float taper_param(Taper t, vec2 pa, bool divide)
{
    float y = abs(pa.y * t.ba.x - pa.x * t.ba.y);
    float k = dot(pa, t.ba) - y * t.tn;
    return clamp(divide ? k / t.den : k * t.inv, 0.0, 1.0);
}

// (distance from p to the center of the disc whose boundary is nearest p, that disc's radius);
// their difference is the signed distance to the hull outside it.
vec2 taper_disc(Taper t, vec2 p, bool divide)
{
    vec2 pa = p - t.a;
    float l = taper_param(t, pa, divide);
    return vec2(length(pa - t.ba * l), t.ra + t.dr * l);
}

// The constant-width capsule (ra = rb = r): taper_segment's and taper_disc's results without
// the taper's terms, which are then exact zeros (tn = dr = 0), so the same bits for less work
// (raster.comp's TAPERED = false, where no curve has a width profile).
Taper capsule_segment(vec2 a, vec2 b, float r)
{
    Taper t;
    t.a = a;
    t.ba = b - a;
    t.ra = r;
    t.dr = 0.0;
    t.tn = 0.0;
    t.den = max(dot(t.ba, t.ba), 1e-12);
    t.inv = 1.0 / t.den;
    return t;
}

vec2 capsule_disc(Taper t, vec2 p)
{
    vec2 pa = p - t.a;
    float l = clamp(dot(pa, t.ba) * t.inv, 0.0, 1.0);
    return vec2(length(pa - t.ba * l), t.ra);
}

// The share of a one-pixel box across the edge that the band of half-width r around a
// center at distance d covers: 1 inside, 1/2 on the edge, 0 half a pixel outside.
float band_coverage(vec2 dr)
{
    float d = dr.x, r = dr.y;
    return clamp(min(d + r, 0.5) - max(d - r, -0.5), 0.0, 1.0);
}

#endif
