use super::kernel::{LOCAL_SIZE, PER_INVOCATION_LONG};
use super::*;
use crate::draw::packing::{pack, Schedule};
use crate::geometry::cpu::schedule::workgroup_samples;
use crate::CurveKind;

#[test]
fn packing_offsets() {
    let p = |n: usize| (0..n).map(|i| Vec4::splat(i as f32)).collect::<Vec<_>>();
    let cubic = Curve::new(CurveKind::Cubic, p(4), vec![]).unwrap();
    let herm = Curve::new(CurveKind::Hermite, p(3), p(3)).unwrap();
    let batch = pack([(&cubic, 5), (&herm, 7), (&cubic, 1)]);
    assert_eq!(batch.points.len(), 4 + 6 + 4);
    assert_eq!(batch.total_samples, 13);
    let d = &batch.descs;
    assert_eq!(
        (d[0].first_point, d[0].first_sample, d[0].segments),
        (0, 0, 1)
    );
    assert_eq!(
        (d[1].first_point, d[1].first_velocity, d[1].segments),
        (4, 7, 2)
    );
    assert_eq!(
        (d[1].first_sample, d[2].first_sample, d[2].first_point),
        (5, 12, 10)
    );
}

#[test]
fn bad_batches() {
    let c = Curve::new(CurveKind::Line, vec![Vec4::ZERO, Vec4::ONE], vec![]).unwrap();
    assert!(matches!(evaluate_cpu(&[], false), Err(EvalError::Empty)));
    assert!(matches!(
        evaluate_cpu(&[(&c, 0)], false),
        Err(EvalError::SampleCount { curve: 0, got: 0 })
    ));
    assert!(evaluate_cpu(&[(&c, MAX_SAMPLES + 1)], false).is_err());
    // 4,097 curves at 2^20 positions: 64 GiB + 16 MiB, refused before allocating.
    let many = vec![(&c, MAX_SAMPLES); 4097];
    assert!(matches!(
        evaluate_cpu(&many, false),
        Err(EvalError::BatchTooLarge { .. })
    ));
    let s = evaluate_cpu(&[(&c, 3)], true).unwrap();
    assert_eq!(s.get(0, 1).p, Vec4::splat(0.5));
    assert_eq!(s.get(0, 1).d1, Vec4::ONE);
}

/// How many times eval.comp writes each output sample of `packed` when dispatched over
/// `schedule` with `local_size` invocations of `per` samples (the CPU mirror of its
/// lookup, [`crate::geometry::cpu::schedule`]).
fn writes_per_sample(
    packed: &GpuBatch,
    schedule: &Schedule,
    local_size: u32,
    per: u32,
) -> Vec<u32> {
    let mut writes = vec![0u32; packed.total_samples as usize];
    for g in &schedule.groups {
        for entry in &schedule.entries[g.first as usize..(g.first + g.tiles) as usize] {
            let desc = &packed.descs[entry.curve as usize];
            // Each group's pipeline runs its kind's code only.
            assert_eq!(desc.kind, g.kind, "{entry:?}");
            let samples = workgroup_samples(entry.first_sample, desc.sample_count, local_size, per);
            for i in samples {
                // eval.comp's `at`.
                writes[(desc.first_sample + i) as usize] += 1;
            }
        }
    }
    writes
}

/// Every sample of every curve is written exactly once, for the tile sizes KernelInputs
/// uses (local size times samples per invocation) and others; a schedule tiled with the
/// wrong size leaves gaps or writes twice, and is caught.
#[test]
fn schedule_writes_every_sample_once() {
    use crate::geometry::cpu::testing::{random_curve, Rng};
    let mut rng = Rng::new(11);
    let mut curves = Vec::new();
    for _ in 0..40 {
        let kind = CurveKind::ALL[(rng.next_u64() % CurveKind::ALL.len() as u64) as usize];
        let n = match rng.next_u64() % 4 {
            0 => 1,
            1 => 1 + (rng.next_u64() % 8) as u32,
            2 => 255 + (rng.next_u64() % 3) as u32,
            _ => 1 + (rng.next_u64() % 5000) as u32,
        };
        curves.push((random_curve(&mut rng, kind, 3), n));
    }
    let packed = pack(curves.iter().map(|(c, n)| (c, *n)));
    for local_size in [1, 7, 64, LOCAL_SIZE] {
        for per in [1, PER_INVOCATION_LONG] {
            let tile = local_size * per;
            let writes = writes_per_sample(&packed, &packed.schedule(tile), local_size, per);
            let wrong: Vec<_> = writes.iter().enumerate().filter(|(_, &w)| w != 1).collect();
            assert!(
                wrong.is_empty(),
                "tile {local_size} x {per}: (sample, writes) {wrong:?}"
            );
            // Negative controls: tiles one sample too long leave gaps; too short, overlaps.
            let gaps = writes_per_sample(&packed, &packed.schedule(tile + 1), local_size, per);
            assert!(gaps.contains(&0), "tile {local_size} x {per} + 1");
            if tile > 1 {
                let twice = writes_per_sample(&packed, &packed.schedule(tile - 1), local_size, per);
                assert!(twice.contains(&2), "tile {local_size} x {per} - 1");
            }
        }
    }
}

#[test]
fn schedule_tiles_by_kind_in_order() {
    let p = |n: usize| (0..n).map(|i| Vec4::splat(i as f32)).collect::<Vec<_>>();
    let cubic = Curve::new(CurveKind::Cubic, p(4), vec![]).unwrap();
    let line = Curve::new(CurveKind::Line, p(2), vec![]).unwrap();
    let batch = pack([(&cubic, 5), (&line, 7), (&cubic, 3), (&line, 1)]);
    let s = batch.schedule(4);
    let e = |first_sample, curve| ScheduleEntry {
        first_sample,
        curve,
    };
    // Lines (kind 0) first: curve 1 in tiles of 4 samples, then curve 3; then cubics.
    assert_eq!(
        s.entries,
        vec![e(0, 1), e(4, 1), e(0, 3), e(0, 0), e(4, 0), e(0, 2)]
    );
    assert_eq!(
        s.groups,
        vec![
            KindGroup {
                kind: 0,
                first: 0,
                tiles: 3
            },
            KindGroup {
                kind: 2,
                first: 3,
                tiles: 3
            },
        ]
    );
}

#[test]
fn pipeline_keys_have_slots_of_their_own() {
    use super::kernel::PipelineKey;
    let mut seen = std::collections::HashSet::new();
    for kind in 0..KINDS as u32 {
        for output in [
            eval_spec::OUTPUT_POSITIONS,
            eval_spec::OUTPUT_DERIVATIVES,
            eval_spec::OUTPUT_STROKE,
            eval_spec::OUTPUT_CURVATURE,
        ] {
            for per_invocation in [1, PER_INVOCATION_LONG] {
                for explicit_params in [false, true] {
                    let key = PipelineKey {
                        kind,
                        output,
                        per_invocation,
                        explicit_params,
                    };
                    assert!(key.index() < PipelineKey::COUNT, "{key:?}");
                    assert!(seen.insert(key.index()), "{key:?} shares a slot");
                }
            }
        }
    }
    assert_eq!(seen.len(), PipelineKey::COUNT);
}
