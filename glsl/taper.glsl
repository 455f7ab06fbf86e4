// The tapered capsule: the convex hull of the discs of radius ra at a and rb at b, the piece a
// variable-width stroke draws between two samples (src/width.rs), and its analytic coverage.
// Shared by raster.comp (tiles) and stroke.frag (quads); mirror: src/cpu/taper.rs, same
// operations in the same order (`precise`: no fused multiply-add or reassociation).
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

// One segment's tapered capsule, set up once for all the pixels it is tested against.
struct Taper {
    vec2 a;    // start (the larger disc's center when it holds the other)
    vec2 ba;   // b - a (zero when one disc holds the other)
    vec2 u;    // unit chord
    float ra;  // radius at a
    float dr;  // rb - ra
    float sn;  // sin(th) = (ra - rb) / L
    float cs;  // cos(th)
    float inv; // 1 / (L cos(th)), 0 for a single disc
};

Taper taper_segment(vec2 a, vec2 b, float ra, float rb)
{
    vec2 ba = b - a;
    precise float len = sqrt(ba.x * ba.x + ba.y * ba.y);
    precise float sn = (ra - rb) / max(len, 1e-30);
    precise float cs = sqrt(max(1.0 - sn * sn, 0.0));
    precise float lc = len * cs;
    Taper t;
    if (lc > 1e-6) {
        t.a = a;
        t.ba = ba;
        t.u = ba / len;
        t.ra = ra;
        t.dr = rb - ra;
        t.sn = sn;
        t.cs = cs;
        t.inv = 1.0 / lc;
    } else {
        // One disc holds the other (or the segment has no length): the larger disc.
        t.a = ra >= rb ? a : b;
        t.ba = vec2(0.0);
        t.u = vec2(1.0, 0.0);
        t.ra = max(ra, rb);
        t.dr = 0.0;
        t.sn = 0.0;
        t.cs = 1.0;
        t.inv = 0.0;
    }
    return t;
}

// (distance from p to the center of the disc whose boundary is nearest p, that disc's radius).
vec2 taper_disc(Taper t, vec2 p)
{
    vec2 pa = p - t.a;
    precise float x = pa.x * t.u.x + pa.y * t.u.y;
    precise float y = abs(pa.y * t.u.x - pa.x * t.u.y);
    precise float l = clamp((x * t.cs - y * t.sn) * t.inv, 0.0, 1.0);
    precise vec2 c = pa - t.ba * l;
    precise float d = sqrt(c.x * c.x + c.y * c.y);
    precise float r = t.ra + t.dr * l;
    return vec2(d, r);
}

// The share of a one-pixel box across the edge that the band of half-width r around a
// center at distance d covers: 1 inside, 1/2 on the edge, 0 half a pixel outside.
float band_coverage(vec2 dr)
{
    precise float c = clamp(min(dr.x + dr.y, 0.5) - max(dr.x - dr.y, -0.5), 0.0, 1.0);
    return c;
}

#endif
