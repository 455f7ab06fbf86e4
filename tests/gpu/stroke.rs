//! The vertex stage's capsule expansion, `capsule_corner` of `glsl/stroke.glsl` (the quad
//! `stroke.vert` puts around each segment), run on the GPU by `glsl/probe/capsule.comp`,
//! against its CPU mirror `vkcurves::cpu::stroke`.

use crate::common::gpu;
use glam::Vec2;
use vkcurves::cpu::stroke::{capsule_corner, capsule_corner_at_end};
use vkcurves::cpu::testing::Rng;
use vkcurves::testing::probes::{capsule_corners, CapsuleInput};

/// 256 seeded segments, each at both margins and all four corners: 2,048 corners. Among them
/// coincident ends (a == b), segments shorter than the 1e-6 px threshold (kept below 5e-7 px,
/// so no driver's rounding of the length can cross it), short, axis-aligned and long ones.
fn inputs(seed: u64) -> Vec<CapsuleInput> {
    let mut rng = Rng::new(seed);
    let pixel = |rng: &mut Rng| {
        Vec2::new(
            rng.range(-50.0, 2100.0) as f32,
            rng.range(-50.0, 2100.0) as f32,
        )
    };
    let mut out = Vec::new();
    for s in 0..256 {
        let a = pixel(&mut rng);
        let angle = rng.range(0.0, std::f64::consts::TAU);
        let dir = |len: f64| Vec2::new((len * angle.cos()) as f32, (len * angle.sin()) as f32);
        let (a, b) = match s % 8 {
            0 => (a, a),
            1 => {
                // Near the origin, where a float can move by less than 1e-6.
                let a = Vec2::new(rng.range(-0.5, 0.5) as f32, rng.range(-0.5, 0.5) as f32);
                (a, a + dir(rng.range(1e-8, 4e-7)))
            }
            2 => (a, a + dir(rng.range(1e-3, 1.0))),
            3 => (a, a + Vec2::new(rng.range(-300.0, 300.0) as f32, 0.0)),
            4 => (a, a + Vec2::new(0.0, rng.range(-300.0, 300.0) as f32)),
            _ => (a, pixel(&mut rng)),
        };
        let half_width = match s % 5 {
            0 => 0.0,
            1 => 0.5,
            _ => rng.range(0.0, 20.0) as f32,
        };
        for analytic in [true, false] {
            for q in 0..4 {
                out.push(CapsuleInput {
                    a,
                    b,
                    half_width,
                    analytic,
                    q,
                });
            }
        }
    }
    out
}

/// How far a driver that fuses or reorders the corner's few operations may stray: a few ulp
/// of the corner's magnitude (the sum base + T R + N R) and of R (the unit vector T).
fn tolerance(i: &CapsuleInput) -> f32 {
    let r = i.half_width + 1.0;
    let base = if capsule_corner_at_end(i.q) { i.b } else { i.a };
    8.0 * f32::EPSILON * (base.abs().max_element() + 2.0 * r)
}

#[derive(Debug, Default)]
struct Diff {
    /// Corners whose bits differ.
    differing: usize,
    /// Corners further apart than [`tolerance`].
    outside: usize,
    worst: String,
}

fn compare(inputs: &[CapsuleInput], gpu: &[Vec2], mirror: impl Fn(&CapsuleInput) -> Vec2) -> Diff {
    let mut d = Diff::default();
    let mut worst = -1.0f32;
    for (i, g) in inputs.iter().zip(gpu) {
        let c = mirror(i);
        if c.to_array().map(f32::to_bits) != g.to_array().map(f32::to_bits) {
            d.differing += 1;
        }
        let err = (c - *g).abs();
        // A NaN on either side is outside (max_element would skip it).
        let ratio = if err.is_nan() {
            f32::INFINITY
        } else {
            err.max_element() / tolerance(i)
        };
        if ratio > 1.0 {
            d.outside += 1;
        }
        if ratio > worst {
            worst = ratio;
            d.worst = format!("{i:?}: GPU {g} vs CPU {c} ({ratio:.3} of tolerance)");
        }
    }
    d
}

/// The pass criterion: bit for bit on lavapipe (both sides round the same f32 operations
/// in the same order), within [`tolerance`] elsewhere.
fn agrees(d: &Diff, lavapipe: bool) -> bool {
    d.outside == 0 && (!lavapipe || d.differing == 0)
}

#[test]
fn capsule_corners_equal_cpu_mirror() {
    let g = gpu();
    let lavapipe = g.ctx.info().is_lavapipe();
    let inputs = inputs(11);
    let below_threshold = inputs
        .iter()
        .filter(|i| (i.b.as_dvec2() - i.a.as_dvec2()).length() <= 1e-6)
        .count();
    let coincident = inputs.iter().filter(|i| i.a == i.b).count();
    // Both branches of the length test are exercised, the short one not only by a == b.
    assert!(coincident > 0 && below_threshold > coincident);
    let gpu = capsule_corners(g.ctx, &inputs).unwrap();
    assert_eq!(gpu.len(), inputs.len());

    let d = compare(&inputs, &gpu, |i| {
        capsule_corner(i.a, i.b, i.half_width, i.analytic, i.q)
    });
    println!(
        "{} corners, {below_threshold} of them of segments below 1e-6 px ({coincident} with \
         a == b): {} differ in bits, {} outside the tolerance; worst {}",
        inputs.len(),
        d.differing,
        d.outside,
        d.worst
    );
    assert!(agrees(&d, lavapipe), "GPU vs CPU mirror: {d:?}");

    // Negative control: the mirror with its corners in mirrored order (0 <-> 3, 1 <-> 2, the
    // quad flipped across the segment) fails the same comparison.
    let flipped = compare(&inputs, &gpu, |i| {
        capsule_corner(i.a, i.b, i.half_width, i.analytic, 3 - i.q)
    });
    println!(
        "mirrored corner order: {} differ, {} outside",
        flipped.differing, flipped.outside
    );
    assert!(!agrees(&flipped, lavapipe), "{flipped:?}");
    assert_eq!(flipped.outside, inputs.len(), "{flipped:?}");

    // And the bit-for-bit half has teeth: the same corner with its final sum grouped the other
    // way, base + (T R' + N R''), stays inside the tolerance but moves some corners by an ulp.
    if lavapipe {
        let regrouped = compare(&inputs, &gpu, |i| {
            let chord = i.b - i.a;
            let len = (chord.x * chord.x + chord.y * chord.y).sqrt();
            let t = if len > 1e-6 {
                chord / len
            } else {
                Vec2::new(1.0, 0.0)
            };
            let n = Vec2::new(-t.y, t.x);
            let r = i.half_width + if i.analytic { 0.5 } else { 1.0 };
            let at_end = capsule_corner_at_end(i.q);
            let side = if i.q < 2 { -1.0 } else { 1.0 };
            let base = if at_end { i.b } else { i.a };
            base + (t * (if at_end { r } else { -r }) + n * (side * r))
        });
        println!(
            "regrouped sum: {} differ in bits, {} outside the tolerance",
            regrouped.differing, regrouped.outside
        );
        assert_eq!(regrouped.outside, 0, "{regrouped:?}");
        assert!(!agrees(&regrouped, true), "{regrouped:?}");
    }
}
