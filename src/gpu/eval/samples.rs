//! [`Samples`]: evaluation results, read in place from the memory the GPU wrote.

use super::*;

/// Where evaluation results live: a vector (CPU backend) or the mapped GPU buffer the
/// shader wrote (or the staging copy, on devices without unified memory).
pub(super) enum Values<'c> {
    Host(Vec<Vec4>),
    Mapped(Pooled<'c>),
}

/// The evaluator's spare output buffer: a result hands its buffer back when dropped, so the
/// next evaluation writes memory that is already mapped and faulted in (on lavapipe, fresh
/// memory costs a page fault and a zero-fill per 4 KiB, several ms per 16 MiB).
pub(super) type Spare<'c> = Arc<Mutex<Option<Buffer<'c>>>>;

/// A mapped buffer that returns to its [`Spare`] slot on drop.
pub(super) struct Pooled<'c> {
    pub(super) buffer: Option<Buffer<'c>>,
    pub(super) spare: Spare<'c>,
}

impl Drop for Pooled<'_> {
    fn drop(&mut self) {
        let mut slot = self.spare.lock().unwrap_or_else(|e| e.into_inner());
        // Keep the larger of the two.
        if slot.as_ref().map_or(0, Buffer::size) < self.buffer.as_ref().map_or(0, Buffer::size) {
            *slot = self.buffer.take();
        }
    }
}

/// Evaluation results: per curve, per sample, the position and (if asked) derivatives.
///
/// ```
/// # let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
/// # let cubic = vkcurves::Curve::new(vkcurves::CurveKind::Cubic, vec![p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)], vec![])?;
/// let samples = vkcurves::Samples::cpu(&[(&cubic, 3)], true)?;
/// let mid = samples.get(0, 1); // t = 0.5
/// assert_eq!((samples.param(0, 1), mid.p), (0.5, p(2.0, 1.5)));
/// assert_eq!(mid.d1, glam::Vec4::new(4.5, 0.0, 0.0, 0.0)); // dP/dt
/// # Ok::<(), vkcurves::Error>(())
/// ```
pub struct Samples<'c> {
    pub(super) stride: usize,
    /// Per curve, the index of its first value in [`Samples::values`].
    pub(super) first: Vec<usize>,
    pub(super) counts: Vec<u32>,
    /// Per curve, its explicit sample parameters (a batch evaluated at given parameters).
    pub(super) params: Option<Vec<Vec<f32>>>,
    pub(super) values: Values<'c>,
}

impl<'s> Samples<'s> {
    /// The batch evaluated on the CPU with the f32 reference (`vkcurves::cpu`): the same
    /// operations as the shader, so on lavapipe the same bits as [`Evaluator::evaluate`].
    ///
    /// ```
    /// # use vkcurves::{Curve, CurveKind, Samples};
    /// let p = |x, y| glam::Vec4::new(x, y, 0.0, 1.0);
    /// let quadratic = Curve::new(CurveKind::Quadratic, vec![p(0.0, 0.0), p(1.0, 2.0), p(2.0, 0.0)], vec![])?;
    /// let samples = Samples::cpu(&[(&quadratic, 3)], false)?;
    /// assert_eq!(samples.curve(0)[1], p(1.0, 1.0));
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    /// (The result borrows nothing; its lifetime is free so that it can stand where a GPU
    /// result does.)
    pub fn cpu<'c>(
        curves: &[(&Curve, u32)],
        output: impl Into<EvalOutput>,
    ) -> Result<Samples<'c>, EvalError> {
        evaluate_cpu(curves, output.into())
    }

    /// [`Samples::cpu`] at the given parameters of each curve (as [`Evaluator::evaluate_at`]).
    pub fn cpu_at<'c>(
        curves: &[(&Curve, &[f32])],
        output: impl Into<EvalOutput>,
    ) -> Result<Samples<'c>, EvalError> {
        evaluate_cpu_at(curves, output.into())
    }

    /// Curves in the batch.
    pub fn curve_count(&self) -> usize {
        self.counts.len()
    }

    /// Samples of curve `curve`.
    pub fn sample_count(&self, curve: usize) -> u32 {
        self.counts[curve]
    }

    /// What each sample holds.
    pub fn output(&self) -> EvalOutput {
        EvalOutput::from_stride(self.stride)
    }

    /// Whether each sample holds the first and second derivatives besides the position.
    pub fn has_derivatives(&self) -> bool {
        self.stride >= 3
    }

    /// The signed curvature of the projected curve at sample `i` of `curve`, if the batch
    /// was evaluated with [`EvalOutput::Curvature`] (NaN where it is undefined).
    pub fn curvature(&self, curve: usize, i: u32) -> Option<f32> {
        (self.stride == 4).then(|| self.curve(curve)[i as usize * 4 + 3].x)
    }

    /// The parameter `t` of sample `i` of `curve`: the given one, or `i / (n - 1)`.
    pub fn param(&self, curve: usize, i: u32) -> f32 {
        match &self.params {
            Some(p) => p[curve][i as usize],
            None => crate::geometry::cpu::curve::sample_param(i, self.counts[curve]),
        }
    }

    /// Every value, without a copy: per sample its position, then (with derivatives) the first
    /// and second derivative, then (with curvature) `(kappa, 0, 0, 0)`. Curves follow each other in batch order, possibly with unused
    /// values between them where a device aligns buffer ranges; [`Samples::curve`] gives one
    /// curve's values alone.
    pub fn values(&self) -> &[Vec4] {
        match &self.values {
            Values::Host(v) => v,
            // A reused buffer may be larger than this batch needs: end at its last value.
            Values::Mapped(b) => {
                let used = self.first.last().map_or(0, |&f| {
                    f + *self.counts.last().unwrap() as usize * self.stride
                });
                &b.buffer.as_ref().expect("taken only on drop").mapped_as()[..used]
            }
        }
    }

    /// The values of `curve`: `sample_count * EvalOutput::stride()` of them.
    pub fn curve(&self, curve: usize) -> &[Vec4] {
        let at = self.first[curve];
        &self.values()[at..at + self.counts[curve] as usize * self.stride]
    }

    /// Sample `i` of `curve`; derivatives are zero unless the batch was evaluated with them.
    pub fn get(&self, curve: usize, i: u32) -> Eval<Vec4> {
        let v = &self.curve(curve)[i as usize * self.stride..];
        if self.stride >= 3 {
            Eval {
                p: v[0],
                d1: v[1],
                d2: v[2],
            }
        } else {
            Eval {
                p: v[0],
                d1: Vec4::ZERO,
                d2: Vec4::ZERO,
            }
        }
    }
}

impl PartialEq for Samples<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.stride == other.stride
            && self.counts == other.counts
            && (0..self.curve_count()).all(|c| self.curve(c) == other.curve(c))
    }
}

impl std::fmt::Debug for Samples<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Samples")
            .field("stride", &self.stride)
            .field("counts", &self.counts)
            .finish_non_exhaustive()
    }
}
