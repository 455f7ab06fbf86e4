// Which sample of its tile's curve an eval.comp invocation evaluates. Mirror:
// src/geometry/cpu/schedule.rs (with eval.comp's loop around it), whose tests show that the schedule
// of eval::Packed has every sample of every curve written exactly once.
#ifndef VKCURVES_SCHEDULE_GLSL
#define VKCURVES_SCHEDULE_GLSL

// Sample k (0 .. per_invocation - 1) of invocation `lane` in the workgroup whose tile starts
// at sample `first` of its curve: each invocation takes per_invocation consecutive samples,
// so a tile covers first .. first + local_size * per_invocation - 1. Indices past the curve's
// sample count (its last tile) are not evaluated.
uint tile_sample(uint first, uint lane, uint per_invocation, uint k)
{
    return first + lane * per_invocation + k;
}

#endif
