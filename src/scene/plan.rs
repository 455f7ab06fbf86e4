//! What `eval` evaluates for a scene: each curve's sample count (its own, or one for all)
//! within a budget, and, where samples sit at equal arc length, their parameters, found on
//! the CPU in f64 ([`crate::geometry::cpu::arclength`]) and then evaluated like any others.

use super::*;
use crate::geometry::sampling::sample_params;

/// How to plan an evaluation ([`Scene::eval_plan`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanOptions {
    /// One sample count for every curve, instead of each curve's own.
    pub samples: Option<u32>,
    /// One placement for every curve, instead of each curve's `param`.
    pub param: Option<Param>,
    /// The most samples in all ([`crate::limits::DEFAULT_MAX_SAMPLES`] by default), checked
    /// before anything that scales with them is allocated.
    pub max_samples: u64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            samples: None,
            param: None,
            max_samples: crate::limits::DEFAULT_MAX_SAMPLES,
        }
    }
}

/// Why a scene's evaluation cannot be planned.
#[derive(Debug, Error, PartialEq)]
pub enum PlanError {
    /// [`PlanOptions::samples`] outside 1 to [`MAX_SAMPLES`].
    #[error("the sample count must be 1 to {MAX_SAMPLES}, got {0}")]
    SampleCount(u32),
    /// More samples in all than [`PlanOptions::max_samples`].
    #[error("the scene asks for {total} samples in all; the limit is {limit}")]
    OverBudget {
        /// Samples the scene asks for.
        total: u64,
        /// The budget.
        limit: u64,
    },
}

/// Each curve's sample count and, where any curve places samples at equal arc length, every
/// curve's parameters ([`Scene::eval_plan`]).
#[derive(Clone, Debug, PartialEq)]
pub struct EvalPlan {
    /// Samples per curve, in scene order.
    pub counts: Vec<u32>,
    /// Per curve, its parameters (all curves, when any is placed by arc length).
    pub params: Option<Vec<Vec<f32>>>,
}

impl EvalPlan {
    /// `(curve, samples)` pairs for [`crate::Evaluator::evaluate`] or [`crate::Samples::cpu`].
    pub fn batch<'s>(&self, scene: &'s Scene) -> Vec<(&'s Curve, u32)> {
        scene
            .curves
            .iter()
            .map(|c| &c.curve)
            .zip(self.counts.iter().copied())
            .collect()
    }

    /// `(curve, parameters)` pairs for [`crate::Evaluator::evaluate_at`] or
    /// [`crate::Samples::cpu_at`], when the plan has parameters.
    pub fn at<'a>(&'a self, scene: &'a Scene) -> Option<Vec<(&'a Curve, &'a [f32])>> {
        let params = self.params.as_ref()?;
        Some(
            scene
                .curves
                .iter()
                .map(|c| &c.curve)
                .zip(params.iter().map(|p| &p[..]))
                .collect(),
        )
    }
}

impl Scene {
    /// Plans an evaluation of every curve, as `vkcurves eval` does.
    ///
    /// ```
    /// let scene = vkcurves::Scene::parse("[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [1, 2], [3, 2], [4, 0]]\nparam = \"arclength\"\n", "s.toml")?;
    /// let plan = scene.eval_plan(&vkcurves::PlanOptions { samples: Some(5), ..Default::default() })?;
    /// assert_eq!(plan.counts, [5]);
    /// let t = &plan.params.as_ref().unwrap()[0]; // at equal arc-length steps
    /// assert_eq!((t[0], t[2], t[4]), (0.0, 0.5, 1.0)); // the arch is symmetric
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    pub fn eval_plan(&self, options: &PlanOptions) -> Result<EvalPlan, PlanError> {
        if let Some(n) = options.samples {
            if !crate::limits::samples_allowed(i64::from(n)) {
                return Err(PlanError::SampleCount(n));
            }
        }
        let counts: Vec<u32> = self
            .curves
            .iter()
            .map(|c| {
                options
                    .samples
                    .unwrap_or_else(|| c.sample_count(&self.canvas, 1.0))
            })
            .collect();
        let total: u64 = counts.iter().map(|&n| u64::from(n)).sum();
        if total > options.max_samples {
            return Err(PlanError::OverBudget {
                total,
                limit: options.max_samples,
            });
        }
        let param = |c: &SceneCurve| options.param.unwrap_or(c.param);
        let params = self
            .curves
            .iter()
            .any(|c| param(c) == Param::ArcLength)
            .then(|| {
                self.curves
                    .iter()
                    .zip(&counts)
                    .map(|(c, &n)| sample_params(&c.curve, n, param(c)))
                    .collect()
            });
        Ok(EvalPlan { counts, params })
    }
}
