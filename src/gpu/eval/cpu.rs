//! The CPU backend: the f32 reference over a batch, in the GPU's result layout.

use super::*;

/// Evaluates the batch on the CPU with the f32 reference. (The result borrows nothing; the
/// lifetime is free so that it can stand where a GPU result does.)
pub fn evaluate_cpu<'c>(
    curves: &[(&Curve, u32)],
    output: impl Into<EvalOutput>,
) -> Result<Samples<'c>, EvalError> {
    evaluate_cpu_items(&uniform_items(curves), output.into())
}

/// [`evaluate_cpu`] at the given parameters of each curve (as [`Evaluator::evaluate_at`]).
pub fn evaluate_cpu_at<'c>(
    curves: &[(&Curve, &[f32])],
    output: EvalOutput,
) -> Result<Samples<'c>, EvalError> {
    evaluate_cpu_items(&explicit_items(curves), output)
}

pub(super) fn evaluate_cpu_items<'c>(
    items: &[Item<'_>],
    output: EvalOutput,
) -> Result<Samples<'c>, EvalError> {
    check_batch(items, output)?;
    let stride = output.stride();
    let total: usize = items.iter().map(|item| item.n as usize).sum();
    let mut data = Vec::new();
    data.try_reserve_exact(total * stride)
        .map_err(|_| EvalError::HostMemory {
            bytes: (total * stride * 16) as u64,
        })?;
    let mut first = Vec::with_capacity(items.len());
    for item in items {
        first.push(data.len());
        let mut push = |e: Eval<Vec4>| {
            data.push(e.p);
            if output != EvalOutput::Positions {
                data.push(e.d1);
                data.push(e.d2);
            }
            if output == EvalOutput::Curvature {
                let kappa = crate::geometry::cpu::curvature::projected_curvature(e.p, e.d1, e.d2);
                data.push(Vec4::new(kappa, 0.0, 0.0, 0.0));
            }
        };
        match item.params {
            None => evaluate_samples(item.curve, item.n).for_each(|(_, e)| push(e)),
            Some(ts) => ts
                .iter()
                .for_each(|&t| push(crate::geometry::cpu::curve::evaluate(item.curve, t))),
        }
    }
    Ok(Samples {
        stride,
        first,
        counts: items.iter().map(|item| item.n).collect(),
        params: params_of(items),
        values: Values::Host(data),
    })
}

/// The explicit parameters of a batch, if it has them.
pub(super) fn params_of(items: &[Item<'_>]) -> Option<Vec<Vec<f32>>> {
    items
        .iter()
        .map(|item| item.params.map(<[f32]>::to_vec))
        .collect()
}
