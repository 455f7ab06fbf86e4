//! Mirror of `glsl/schedule.glsl` and of the loop around it in `glsl/eval.comp`: which samples
//! of its tile's curve each workgroup of the eval shader evaluates. The tests of
//! `eval::Packed::schedule` use it to show that every sample of every curve is written exactly
//! once; `tests/gpu/eval.rs` compares what the GPU wrote with the CPU bit for bit.

/// Sample `k` (`0..per_invocation`) of invocation `lane` in the workgroup whose tile starts at
/// sample `first` of its curve.
pub fn tile_sample(first: u32, lane: u32, per_invocation: u32, k: u32) -> u32 {
    first + lane * per_invocation + k
}

/// The samples the workgroup for a tile starting at sample `first` of a curve of
/// `sample_count` samples evaluates, as `eval.comp`'s `main`: per invocation `lane` of
/// `local_size`, samples `k = 0..per_invocation` up to the first past the curve's end. The
/// shader writes sample `i` at `first_sample + i` of the output (in samples).
pub fn workgroup_samples(
    first: u32,
    sample_count: u32,
    local_size: u32,
    per_invocation: u32,
) -> impl Iterator<Item = u32> {
    (0..local_size).flat_map(move |lane| {
        (0..per_invocation)
            .map(move |k| tile_sample(first, lane, per_invocation, k))
            // The shader returns at the first index past the curve.
            .take_while(move |&i| i < sample_count)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_tile_stops_at_the_curve_end() {
        // Invocation 0 takes samples 8, 9 (10, 11 are past the end); invocation 1 none.
        assert_eq!(workgroup_samples(8, 10, 2, 4).collect::<Vec<_>>(), [8, 9]);
        // A full tile: invocation 1 takes 4 and 5.
        assert_eq!(
            workgroup_samples(0, 10, 3, 2).collect::<Vec<_>>(),
            [0, 1, 2, 3, 4, 5]
        );
    }
}
