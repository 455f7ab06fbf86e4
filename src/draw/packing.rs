//! GPU buffer packing shared by evaluation and rendering: every curve's shader inputs in one
//! points array, one [`CurveDesc`] per curve with running sample offsets, and the tiles of
//! `eval.comp`'s schedule.

use crate::geometry::curve::Curve;
use crate::shader_types::{CurveDesc, ScheduleEntry, KIND_POLYLINE};
use glam::Vec4;

/// GPU kind ids `eval.comp` has a pipeline for: the curve kinds and the renderer's polylines.
pub(crate) const KINDS: usize = KIND_POLYLINE as usize + 1;

/// The shader-side layout of a batch: every curve's points (and velocities) in one array and
/// one [`CurveDesc`] per curve with running sample offsets.
#[derive(Clone, Debug, Default)]
pub struct GpuBatch {
    /// The `points` texel buffer: control points, then velocities or knot intervals, then any
    /// explicit sample parameters, curve after curve.
    pub points: Vec<Vec4>,
    /// The `curves` texel buffer, in drawing (or evaluation) order.
    pub descs: Vec<CurveDesc>,
    /// Samples of all curves: the next curve's `first_sample`.
    pub total_samples: u64,
    /// Every curve's sample parameters are explicit ([`GpuBatch::push_params`]), for
    /// `eval.comp`'s `EXPLICIT_T` pipelines.
    pub explicit_params: bool,
}

impl GpuBatch {
    /// Appends `curve`'s points (then its velocities) and its desc, and returns the desc so a
    /// caller can fill in the rendering fields.
    pub fn push_curve(&mut self, curve: &Curve, samples: u32) -> &mut CurveDesc {
        let (points, extra) = curve.shader_inputs();
        let first_point = self.points.len() as u32;
        self.points.extend_from_slice(points);
        let first_velocity = self.points.len() as u32;
        self.points.extend_from_slice(extra);
        self.push_desc(CurveDesc {
            kind: curve.kind().gpu_id(),
            first_point,
            segments: curve.segments(),
            first_velocity: if extra.is_empty() { 0 } else { first_velocity },
            sample_count: samples,
            t_range: [0.0, 1.0],
            ..CurveDesc::default()
        })
    }

    /// Appends another piece of the curve the last desc draws (a dash, a traced part): a
    /// desc that shares that curve's points instead of copying them, with `samples` samples
    /// and `t_range` [0, 1] (set it after), so pieces cost memory in their number, not in
    /// pieces x the curve's points.
    pub fn push_piece_of_last(&mut self, samples: u32) -> &mut CurveDesc {
        let last = *self.descs.last().expect("a curve to take a piece of");
        self.push_desc(CurveDesc {
            sample_count: samples,
            t_range: [0.0, 1.0],
            ..last
        })
    }

    /// Appends the last curve's sample parameters (one per sample), four to a vec4, for a
    /// batch evaluated with explicit parameters.
    pub fn push_params(&mut self, params: &[f32]) {
        let last = self
            .descs
            .len()
            .checked_sub(1)
            .expect("a curve to give parameters to");
        self.push_params_of(last, params);
    }

    /// Appends desc `index`'s sample parameters (one per sample), four to a vec4.
    pub fn push_params_of(&mut self, index: usize, params: &[f32]) {
        let desc = &mut self.descs[index];
        debug_assert_eq!(params.len(), desc.sample_count as usize);
        desc.first_param = self.points.len() as u32;
        self.points.extend(params.chunks(4).map(|c| {
            let mut v = [0.0; 4];
            v[..c.len()].copy_from_slice(c);
            Vec4::from_array(v)
        }));
    }

    /// Appends `points` and a desc drawing them (its `first_point` is set here).
    pub fn push_points(&mut self, points: &[Vec4], desc: CurveDesc) -> &mut CurveDesc {
        let first_point = self.points.len() as u32;
        self.points.extend_from_slice(points);
        self.push_desc(CurveDesc {
            first_point,
            ..desc
        })
    }

    fn push_desc(&mut self, desc: CurveDesc) -> &mut CurveDesc {
        let first_sample = self.total_samples as u32;
        self.total_samples += u64::from(desc.sample_count);
        self.descs.push(CurveDesc {
            first_sample,
            ..desc
        });
        self.descs.last_mut().unwrap()
    }
}

impl GpuBatch {
    /// The work of `eval.comp` in tiles of `tile` consecutive samples of one curve (one
    /// workgroup each, so no invocation searches for its curve), grouped by kind: one
    /// dispatch per kind, so each pipeline runs one kind's code. Within a kind, curves keep
    /// their order.
    pub fn schedule(&self, tile: u32) -> Schedule {
        let mut entries = Vec::new();
        let mut groups = Vec::new();
        for kind in 0..KINDS as u32 {
            let first = entries.len() as u32;
            for (i, d) in self.descs.iter().enumerate() {
                if d.kind == kind {
                    entries.extend((0..d.sample_count).step_by(tile as usize).map(|s| {
                        ScheduleEntry {
                            first_sample: s,
                            curve: i as u32,
                        }
                    }));
                }
            }
            let tiles = entries.len() as u32 - first;
            if tiles > 0 {
                groups.push(KindGroup { kind, first, tiles });
            }
        }
        Schedule { entries, groups }
    }
}

/// [`GpuBatch::schedule`]: the `schedule` texel buffer's tiles and one group per kind.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule {
    /// The tiles, grouped by kind, each group's tiles consecutive.
    pub entries: Vec<ScheduleEntry>,
    /// One group per kind that has tiles: one dispatch each.
    pub groups: Vec<KindGroup>,
}

/// The tiles of one kind: `entries[first..first + tiles]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KindGroup {
    /// GPU kind id: the pipeline that evaluates these tiles.
    pub kind: u32,
    /// Index of the group's first entry.
    pub first: u32,
    /// Entries in the group: the dispatch's workgroup count.
    pub tiles: u32,
}

#[cfg(test)]
/// Packs `(curve, sample count)` pairs. Rendering fields of the descs are left zero.
pub fn pack<'a>(curves: impl IntoIterator<Item = (&'a Curve, u32)>) -> GpuBatch {
    let mut out = GpuBatch::default();
    for (curve, samples) in curves {
        out.push_curve(curve, samples);
    }
    out
}
