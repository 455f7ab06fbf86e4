//! Mirror of `glsl/taper.glsl`: the tapered capsule (the convex hull of two discs) a
//! variable-width stroke draws between two samples, and its analytic coverage. Same names and
//! the same f32 operations in the same order; the geometry is derived in the GLSL file's
//! header. The GLSL has no `precise` (so constant widths keep the capsules' bits), so a
//! driver may fuse its multiply-adds: this mirror is the CPU's form of the geometry, tested
//! against brute force, not a bit-for-bit twin.

use glam::Vec2;

/// One segment's tapered capsule, set up once for all the pixels it is tested against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Taper {
    /// Start (the larger disc's center when it holds the other).
    pub a: Vec2,
    /// `b - a` (zero when one disc holds the other).
    pub ba: Vec2,
    /// Radius at `a`.
    pub ra: f32,
    /// `rb - ra`.
    pub dr: f32,
    /// `tan(th)`, `sin(th) = (ra - rb) / L`.
    pub tn: f32,
    /// `max(L^2, 1e-12)`.
    pub den: f32,
    /// `1 / den`.
    pub inv: f32,
}

/// The tapered capsule of the discs of radius `ra` at `a` and `rb` at `b` (pixels).
pub fn taper_segment(a: Vec2, b: Vec2, ra: f32, rb: f32) -> Taper {
    let ba = b - a;
    let den = ba.dot(ba).max(1e-12);
    let mut t = Taper {
        a,
        ba,
        ra,
        dr: rb - ra,
        tn: 0.0,
        den,
        inv: 1.0 / den,
    };
    if ra != rb {
        let len = ba.dot(ba).sqrt();
        let sn = (ra - rb) / len.max(1e-30);
        let cs = (1.0 - sn * sn).max(0.0).sqrt();
        if len * cs > 1e-6 {
            t.tn = sn / cs;
        } else {
            t.a = if ra >= rb { a } else { b };
            t.ba = Vec2::ZERO;
            t.ra = ra.max(rb);
            t.dr = 0.0;
        }
    }
    t
}

/// The parameter of the disc whose boundary is nearest `pa + a`, by the inverse or by
/// division (as `glsl/taper.glsl`'s two rasterizers).
pub fn taper_param(t: &Taper, pa: Vec2, divide: bool) -> f32 {
    let y = (pa.y * t.ba.x - pa.x * t.ba.y).abs();
    let k = pa.dot(t.ba) - y * t.tn;
    (if divide { k / t.den } else { k * t.inv }).clamp(0.0, 1.0)
}

/// `(d, r)`: the distance from `p` to the center of the disc whose boundary is nearest `p`,
/// and that disc's radius; `d - r` is the signed distance to the hull outside it.
pub fn taper_disc(t: &Taper, p: Vec2, divide: bool) -> Vec2 {
    let pa = p - t.a;
    let l = taper_param(t, pa, divide);
    Vec2::new((pa - t.ba * l).length(), t.ra + t.dr * l)
}

/// The constant-width capsule of radius `r` (`taper_segment(a, b, r, r)`, whose taper terms
/// are then exact zeros).
pub fn capsule_segment(a: Vec2, b: Vec2, r: f32) -> Taper {
    let ba = b - a;
    let den = ba.dot(ba).max(1e-12);
    Taper {
        a,
        ba,
        ra: r,
        dr: 0.0,
        tn: 0.0,
        den,
        inv: 1.0 / den,
    }
}

/// [`taper_disc`] by the inverse for a constant-width capsule: the same bits without the
/// taper's terms (`y * tn` and `dr * l` are zeros there).
pub fn capsule_disc(t: &Taper, p: Vec2) -> Vec2 {
    let pa = p - t.a;
    let l = (pa.dot(t.ba) * t.inv).clamp(0.0, 1.0);
    Vec2::new((pa - t.ba * l).length(), t.ra)
}

/// The share of a one-pixel box across the edge that the band of half-width `r` around a
/// center at distance `d` covers.
pub fn band_coverage(dr: Vec2) -> f32 {
    let (d, r) = (dr.x, dr.y);
    ((d + r).min(0.5) - (d - r).max(-0.5)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    /// Signed distance to the convex hull of two discs by brute force in f64: the hull is the
    /// union of the discs c(l), r(l) for l in [0, 1] (densely sampled), so outside it the
    /// distance is the least |p - c(l)| - r(l).
    fn brute(p: DVec2, a: DVec2, b: DVec2, ra: f64, rb: f64) -> f64 {
        (0..=20_000)
            .map(|i| {
                let l = f64::from(i) / 20_000.0;
                (p - (a + (b - a) * l)).length() - (ra + (rb - ra) * l)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn signed_distance_matches_brute_force_outside_and_signs_inside() {
        let mut rng = 0x2545f4914f6cdd1du64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0f64;
        for _ in 0..300 {
            let a = DVec2::new(next() * 40.0, next() * 40.0);
            let b = a + DVec2::new(next() * 20.0 - 10.0, next() * 20.0 - 10.0);
            let (ra, rb) = (next() * 8.0, next() * 8.0);
            let t = taper_segment(a.as_vec2(), b.as_vec2(), ra as f32, rb as f32);
            for _ in 0..20 {
                let p = DVec2::new(next() * 60.0 - 10.0, next() * 60.0 - 10.0);
                let dr = taper_disc(&t, p.as_vec2(), false);
                let sd = f64::from(dr.x - dr.y);
                let want = brute(p, a, b, ra, rb);
                if want > 0.0 {
                    worst = worst.max((sd - want).abs());
                } else {
                    assert!(sd <= 1e-3, "inside, got {sd}");
                }
            }
        }
        assert!(worst < 2e-3, "{worst}");
    }

    /// Negative control: the plain capsule of the mean radius is far from the hull.
    #[test]
    fn a_constant_capsule_is_not_the_taper() {
        let (a, b) = (Vec2::new(0.0, 0.0), Vec2::new(10.0, 0.0));
        let t = taper_segment(a, b, 1.0, 5.0);
        let near_a = taper_disc(&t, Vec2::new(0.0, 2.0), true);
        assert!(near_a.x - near_a.y > 0.5, "{near_a}");
        let near_b = taper_disc(&t, Vec2::new(10.0, 4.5), true);
        assert!(near_b.x - near_b.y < 0.0, "{near_b}");
    }

    #[test]
    fn degenerate_shapes_are_finite_discs() {
        let a = Vec2::new(3.0, 4.0);
        for (b, ra, rb, want_r) in [
            (a, 2.0, 2.0, 2.0),
            (a, 0.0, 0.0, 0.0),
            (a + Vec2::new(1.0, 0.0), 5.0, 1.0, 5.0),
            (a + Vec2::new(1.0, 0.0), 1.0, 5.0, 5.0),
            (a + Vec2::new(1e-7, 0.0), 1.0, 1.0, 1.0),
            (a + Vec2::new(4.0, 0.0), 4.0, 0.0, 4.0),
        ] {
            let t = taper_segment(a, b, ra, rb);
            for p in [a, b, Vec2::new(-3.0, 9.0)] {
                let dr = taper_disc(&t, p, false);
                assert!(dr.is_finite(), "{t:?} {p}");
                assert!(band_coverage(dr).is_finite());
            }
            let far = taper_disc(&t, Vec2::new(100.0, 4.0), false);
            assert!((far.y - want_r).abs() < 1e-6, "{t:?}: {far}");
        }
    }

    /// The constant-width shortcut is the taper at ra = rb bit for bit (raster.comp picks it
    /// by specialization, and the goldens hold it at threshold 0); a different radius is not.
    #[test]
    fn capsule_is_the_taper_of_equal_radii_bit_for_bit() {
        let mut rng = crate::geometry::cpu::testing::Rng::new(19);
        let mut rng = move |lo: f32, hi: f32| rng.range(lo.into(), hi.into()) as f32;
        for _ in 0..2000 {
            let a = Vec2::new(rng(-50.0, 50.0), rng(-50.0, 50.0));
            let b = a + Vec2::new(rng(-20.0, 20.0), rng(-20.0, 20.0));
            let r = rng(0.0, 6.0);
            let (c, t) = (capsule_segment(a, b, r), taper_segment(a, b, r, r));
            assert_eq!(c, t);
            for _ in 0..8 {
                let p = Vec2::new(rng(-60.0, 60.0), rng(-60.0, 60.0));
                let got = capsule_disc(&c, p);
                assert_eq!(
                    got.to_array().map(f32::to_bits),
                    taper_disc(&t, p, false).to_array().map(f32::to_bits)
                );
            }
        }
        let t = taper_segment(Vec2::ZERO, Vec2::new(10.0, 0.0), 1.0, 1.5);
        let p = Vec2::new(5.0, 2.0);
        assert_ne!(
            capsule_disc(&capsule_segment(Vec2::ZERO, Vec2::new(10.0, 0.0), 1.0), p),
            taper_disc(&t, p, false)
        );
    }

    #[test]
    fn band_is_the_capsules() {
        assert_eq!(band_coverage(Vec2::new(2.0, 2.0)), 0.5);
        assert_eq!(band_coverage(Vec2::new(0.0, 2.0)), 1.0);
        assert_eq!(band_coverage(Vec2::new(2.6, 2.0)), 0.0);
        // A stroke thinner than a pixel covers its width.
        assert_eq!(band_coverage(Vec2::new(0.0, 0.25)), 0.5);
    }
}
