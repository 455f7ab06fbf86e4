//! GPU compute evaluation against the CPU reference.

use crate::common::{assert_matches_cpu, bound, compare, gpu, random_curve};
use vkcurves::cpu::curve::evaluate_f64;
use vkcurves::cpu::testing::Rng;
use vkcurves::{Curve, CurveKind};

/// Seeded random curves of every kind, several spline lengths, and awkward sample counts.
fn batch(seed: u64) -> Vec<(Curve, u32)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    for kind in CurveKind::ALL {
        for (j, &segments) in [1usize, 2, 3, 5, 17].iter().enumerate() {
            let n = [1u32, 2, 7, 64, 1000][j];
            out.push((random_curve(&mut rng, kind, segments), n));
        }
    }
    // Centripetal, chordal and in-between Catmull-Rom splines: knot intervals other than 1.
    for alpha in [0.25, 0.5, 1.0] {
        for segments in [1usize, 4] {
            let c = random_curve(&mut rng, CurveKind::CatmullRom, segments);
            out.push((c.with_alpha(alpha).unwrap(), 101));
        }
    }
    out
}

fn as_refs(b: &[(Curve, u32)]) -> Vec<(&Curve, u32)> {
    b.iter().map(|(c, n)| (c, *n)).collect()
}

/// Every kind: GPU positions and derivatives equal the CPU reference within the stated bound,
/// and bit for bit on lavapipe (whose `mix` is not fused).
#[test]
fn gpu_equals_cpu_for_every_kind() {
    let g = gpu();
    for seed in [1, 2, 3] {
        let owned = batch(seed);
        let b = as_refs(&owned);
        let gpu = g.eval.evaluate(&b, true).unwrap();
        let d = assert_matches_cpu(g.ctx, &b, &gpu);
        println!(
            "seed {seed}: {} of {} values differ, max |gpu - cpu| = {:?} (pos, d1, d2), worst {:.3} of bound",
            d.differing, d.total, d.max_abs, d.worst_ratio
        );
    }
}

/// The bound is not vacuous: the f32 reference itself stays inside it against f64.
#[test]
fn bound_holds_for_f32_against_f64() {
    let owned = batch(4);
    for (curve, n) in &owned {
        for i in 0..*n {
            let t = vkcurves::cpu::curve::sample_param(i, *n);
            let exact = evaluate_f64(curve, f64::from(t));
            let f = vkcurves::cpu::curve::evaluate(curve, t);
            for (order, (a, e)) in [(f.p, exact.p), (f.d1, exact.d1), (f.d2, exact.d2)]
                .into_iter()
                .enumerate()
            {
                let err = (a.as_dvec4() - e).abs().max_element();
                assert!(
                    err <= f64::from(bound(curve, order)),
                    "{} order {order}: {err}",
                    curve.kind()
                );
            }
        }
    }
}

/// Negative control: the book's `fract(t)` spline bug, compiled into a test-only shader
/// variant, is caught by the same comparison for both spline kinds.
#[test]
fn book_fract_bug_is_caught() {
    let g = gpu();
    let owned = batch(1);
    for kind in CurveKind::ALL.into_iter().filter(|k| k.is_spline()) {
        let b: Vec<_> = as_refs(&owned)
            .into_iter()
            .filter(|(c, n)| c.kind() == kind && c.segments() > 1 && *n > 2)
            .collect();
        let bad = g.eval_book_bug.evaluate(&b, true).unwrap();
        let cpu = vkcurves::Samples::cpu(&b, true).unwrap();
        let d = compare(&b, &bad, &cpu);
        println!(
            "{kind} with the book's bug: worst {:.3e} of bound ({})",
            d.worst_ratio, d.worst
        );
        assert!(
            d.worst_ratio > 1.0,
            "{kind}: the comparison missed the book's bug"
        );
    }
    // Single Bezier curves do not use the spline lookup: the variant agrees there. (A
    // one-segment spline does use it: the book's fract(1) = 0 sends t = 1 to the start.)
    let single: Vec<_> = as_refs(&owned)
        .into_iter()
        .filter(|(c, _)| !c.kind().is_spline())
        .collect();
    let d = compare(
        &single,
        &g.eval_book_bug.evaluate(&single, true).unwrap(),
        &vkcurves::Samples::cpu(&single, true).unwrap(),
    );
    assert!(d.worst_ratio <= 1.0, "{}", d.worst);
}

/// A batch split over many dispatches (two workgroups each), or over many submissions (48 kB
/// of output each), gives the same result.
#[test]
fn batches_beyond_one_dispatch() {
    let mut g = gpu();
    let owned = batch(5);
    let b = as_refs(&owned);
    let whole = g.eval.evaluate(&b, false).unwrap();
    g.eval.set_max_groups_per_dispatch(2);
    let split = g.eval.evaluate(&b, false);
    g.eval.set_max_groups_per_dispatch(u32::MAX);
    let split = split.unwrap();
    assert_eq!(split, whole);
    assert_matches_cpu(g.ctx, &b, &split);
    assert!(!split.has_derivatives());
    // The largest curve (1000 samples, 48 bytes each with derivatives) just fits.
    g.eval.set_max_chunk_bytes(48_000);
    let chunked = g.eval.evaluate(&b, true);
    let too_big = g.eval.evaluate(&[(b[0].0, 3001)], false);
    g.eval.set_max_chunk_bytes(u64::MAX);
    assert_eq!(chunked.unwrap(), g.eval.evaluate(&b, true).unwrap());
    assert!(matches!(
        too_big,
        Err(vkcurves::EvalError::TooLarge { curve: 0, .. })
    ));
}

/// Long curves (batches averaging 1024 samples or more take four samples per invocation),
/// with sample counts that are not multiples of four and dispatches split at 3 workgroups,
/// equal the CPU reference.
#[test]
fn long_curves_four_samples_per_invocation() {
    let mut g = gpu();
    let mut rng = Rng::new(21);
    let owned: Vec<(Curve, u32)> = CurveKind::ALL
        .iter()
        .enumerate()
        .map(|(i, &kind)| (random_curve(&mut rng, kind, 1 + i), 1021 + 1000 * i as u32))
        .collect();
    let b = as_refs(&owned);
    for derivatives in [false, true] {
        let whole = g.eval.evaluate(&b, derivatives).unwrap();
        assert_matches_cpu(g.ctx, &b, &whole);
        g.eval.set_max_groups_per_dispatch(3);
        let split = g.eval.evaluate(&b, derivatives);
        g.eval.set_max_groups_per_dispatch(u32::MAX);
        assert_eq!(split.unwrap(), whole);
    }
}

/// The staging-copy readback (what discrete GPUs use) gives the same values as the direct
/// one, also when the batch is split over submissions into one host buffer.
#[test]
fn copy_readback_equals_direct() {
    use vkcurves::{Evaluator, Readback};
    let g = gpu();
    let owned = batch(9);
    let b = as_refs(&owned);
    let mut copy = Evaluator::new(g.ctx).unwrap();
    copy.set_readback(Readback::Copy);
    assert_eq!(copy.readback(), Readback::Copy);
    for derivatives in [false, true] {
        let direct = g.eval.evaluate(&b, derivatives).unwrap();
        let copied = copy.evaluate(&b, derivatives).unwrap();
        assert_eq!(copied, direct);
        assert_matches_cpu(g.ctx, &b, &copied);
    }
    copy.set_max_chunk_bytes(48_000);
    assert_eq!(
        copy.evaluate(&b, true).unwrap(),
        g.eval.evaluate(&b, true).unwrap()
    );
}

/// One curve at the most samples allowed, and a batch of many small curves.
#[test]
fn large_and_many() {
    let g = gpu();
    let mut rng = Rng::new(6);
    let c = random_curve(&mut rng, CurveKind::Hermite, 40);
    let b = [(&c, vkcurves::limits::MAX_SAMPLES)];
    assert_matches_cpu(g.ctx, &b, &g.eval.evaluate(&b, false).unwrap());
    let many: Vec<_> = (0..2000)
        .map(|i| random_curve(&mut rng, CurveKind::ALL[i % 6], 1 + i % 4))
        .collect();
    let b: Vec<_> = many
        .iter()
        .enumerate()
        .map(|(i, c)| (c, 1 + (i % 5) as u32))
        .collect();
    assert_matches_cpu(g.ctx, &b, &g.eval.evaluate(&b, true).unwrap());
}

/// Negative control for the validation check itself: an invalid call is reported.
#[test]
fn validation_messages_are_caught() {
    let g = gpu();
    assert!(g.ctx.validation());
    let info = ash::vk::BufferCreateInfo::default()
        .size(0)
        .usage(ash::vk::BufferUsageFlags::STORAGE_BUFFER);
    // SAFETY: deliberately invalid (size 0) to provoke VUID-VkBufferCreateInfo-size-00912;
    // the buffer, if any, is destroyed at once.
    unsafe {
        if let Ok(b) = g.ctx.device().create_buffer(&info, None) {
            g.ctx.device().destroy_buffer(b, None);
        }
    }
    let messages = g.ctx.take_validation_messages();
    assert!(
        messages.iter().any(|m| m.contains("size-00912")),
        "validation did not report a zero-size buffer: {messages:?}"
    );
}

/// Explicit parameters (`EXPLICIT_T`): the GPU equals the CPU mirror at the same parameters
/// for every kind, and uniform parameters given explicitly equal the uniform evaluation bit
/// for bit. Negative control: the parameters reversed differ.
#[test]
fn explicit_parameters_match_the_cpu() {
    let g = gpu();
    let owned = batch(6);
    let mut rng = Rng::new(7);
    let params: Vec<Vec<f32>> = owned
        .iter()
        .map(|(_, n)| (0..*n).map(|_| rng.range(0.0, 1.0) as f32).collect())
        .collect();
    let at: Vec<(&Curve, &[f32])> = owned
        .iter()
        .zip(&params)
        .map(|((c, _), p)| (c, &p[..]))
        .collect();
    let gpu_at = g.eval.evaluate_at(&at, true).unwrap();
    let cpu_at = vkcurves::Samples::cpu_at(&at, true).unwrap();
    let b = as_refs(&owned);
    let d = compare(&b, &gpu_at, &cpu_at);
    assert!(d.worst_ratio <= 1.0, "{}", d.worst);
    if g.ctx.info().is_lavapipe() {
        assert_eq!(d.differing, 0, "{}", d.worst);
    }
    assert_eq!(gpu_at.param(3, 2), params[3][2]);
    // Uniform parameters, given explicitly: the same bits as the uniform path.
    let uniform: Vec<Vec<f32>> = owned
        .iter()
        .map(|(_, n)| {
            (0..*n)
                .map(|i| vkcurves::cpu::curve::sample_param(i, *n))
                .collect()
        })
        .collect();
    let at_uniform: Vec<(&Curve, &[f32])> = owned
        .iter()
        .zip(&uniform)
        .map(|((c, _), p)| (c, &p[..]))
        .collect();
    let explicit = g.eval.evaluate_at(&at_uniform, false).unwrap();
    let plain = g.eval.evaluate(&b, false).unwrap();
    assert_eq!(explicit, plain);
    // Reversed parameters are caught by the same comparison.
    let reversed: Vec<Vec<f32>> = params
        .iter()
        .map(|p| p.iter().rev().copied().collect())
        .collect();
    let at_rev: Vec<(&Curve, &[f32])> = owned
        .iter()
        .zip(&reversed)
        .map(|((c, _), p)| (c, &p[..]))
        .collect();
    let wrong = g.eval.evaluate_at(&at_rev, true).unwrap();
    assert!(compare(&b, &wrong, &cpu_at).worst_ratio > 1.0);
}

/// `EvalOutput::Curvature`: the GPU's kappa equals the CPU mirror (`cpu::curvature`) bit for
/// bit on lavapipe, NaN included at a cusp, and within 1e-4 of it relative to the
/// curvature's scale elsewhere; positions and derivatives equal the derivative output's.
/// Negative control: |q'|^3 rounded another way (`speed2 * sqrt(speed2)`) changes the bits of
/// some samples, so the bitwise comparison is not vacuous.
#[test]
fn gpu_curvature_equals_cpu_mirror() {
    use vkcurves::EvalOutput;
    let g = gpu();
    let mut owned = batch(5);
    let p = |x: f32, y: f32| glam::Vec4::new(x, y, 0.0, 1.0);
    // A cusp at t = 1/2, which sample 1 of 3 hits exactly.
    let cusp = Curve::new(
        CurveKind::Cubic,
        vec![p(0.0, 0.0), p(1.0, 1.0), p(0.0, 1.0), p(1.0, 0.0)],
        vec![],
    )
    .unwrap();
    owned.push((cusp, 3));
    let b = as_refs(&owned);
    let gpu = g.eval.evaluate(&b, EvalOutput::Curvature).unwrap();
    let cpu = vkcurves::Samples::cpu(&b, EvalOutput::Curvature).unwrap();
    let derivs = g.eval.evaluate(&b, EvalOutput::Derivatives).unwrap();
    assert_eq!(gpu.output(), EvalOutput::Curvature);
    let lavapipe = g.ctx.info().is_lavapipe();
    let (mut differing, mut other_rounding, mut total) = (0, 0, 0);
    for (c, &(_, n)) in b.iter().enumerate() {
        for i in 0..n {
            let (kg, kc) = (gpu.curvature(c, i).unwrap(), cpu.curvature(c, i).unwrap());
            assert_eq!(gpu.get(c, i), derivs.get(c, i), "curve {c} sample {i}");
            total += 1;
            differing += usize::from(kg.to_bits() != kc.to_bits());
            let e = gpu.get(c, i);
            if !lavapipe && kc.is_finite() {
                let q1 = (e.d1.truncate() - e.p.truncate() / e.p.w * e.d1.w) / e.p.w;
                let scale = e.d2.truncate().length() / e.p.w / q1.length_squared();
                assert!(
                    (kg - kc).abs() <= 1e-4 * scale,
                    "curve {c} sample {i}: {kg} vs {kc}"
                );
            }
            // The same formula with |q'|^3 rounded in one product instead of two quotients.
            let (w, q) = (e.p.w, e.p.truncate() / e.p.w);
            let q1 = (e.d1.truncate() - q * e.d1.w) / w;
            let q2 = (e.d2.truncate() - 2.0 * e.d1.w * q1 - e.d2.w * q) / w;
            let s2 = q1.x * q1.x + q1.y * q1.y;
            let alt = (q1.x * q2.y - q1.y * q2.x) / (s2 * s2.sqrt());
            other_rounding += usize::from(s2 > 0.0 && alt.to_bits() != kc.to_bits());
        }
    }
    let cusp = b.len() - 1;
    assert!(gpu.curvature(cusp, 1).unwrap().is_nan(), "the cusp's kappa");
    assert!(cpu.curvature(cusp, 1).unwrap().is_nan());
    println!("curvature: {differing} of {total} kappas differ from the mirror's bits; another rounding differs in {other_rounding}");
    if lavapipe {
        assert_eq!(differing, 0, "lavapipe should be bit-exact");
    }
    assert!(
        other_rounding > 0,
        "the bitwise comparison would not see a rounding change"
    );
}
