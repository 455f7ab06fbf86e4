//! `vkcurves eval`.

use crate::args::{Backend, Format};
use crate::io::{close, create_output};
use anyhow::{bail, Context as _, Result};
use std::io::Write;
use std::path::Path;
use vkcurves::sampling::Param;
use vkcurves::Evaluator;
use vkcurves::{Context, ContextOptions};

/// What `vkcurves eval` was asked for.
pub(crate) struct EvalRequest {
    pub(crate) samples: Option<u32>,
    pub(crate) backend: Backend,
    /// Positions, with derivatives, or with curvature too.
    pub(crate) output: vkcurves::EvalOutput,
    /// As asked; `None` follows the output's extension.
    pub(crate) format: Option<Format>,
    pub(crate) max_samples: u64,
    /// Overrides every curve's `param`.
    pub(crate) param: Option<Param>,
}

pub(crate) fn eval(
    options: &ContextOptions,
    path: &Path,
    request: EvalRequest,
    output: Option<&Path>,
) -> Result<()> {
    let EvalRequest {
        samples,
        backend,
        output: what,
        format,
        max_samples,
        param,
    } = request;
    let output = output.filter(|o| o.as_os_str() != "-");
    let format = format_for(output, format)?;
    // A bad -o fails before any work.
    let mut file = output
        .map(|o| create_output(o, &[path.to_path_buf()]))
        .transpose()?;
    let scene = crate::io::load_scene(path)?;
    let sampling = crate::io::stage("sampling");
    let plan = scene
        .eval_plan(&vkcurves::PlanOptions {
            samples,
            param,
            max_samples,
        })
        .map_err(|e| match e {
            vkcurves::PlanError::SampleCount(n) => anyhow::anyhow!(
                "--samples must be 1 to {}, got {n}",
                vkcurves::limits::MAX_SAMPLES
            ),
            e @ vkcurves::PlanError::OverBudget { .. } => anyhow::anyhow!(
                "{e}: raise it with --max-samples, or ask for fewer curves or samples"
            ),
        })?;
    let (batch, at) = (plan.batch(&scene), plan.at(&scene));
    drop(sampling);
    let mut ctx: Option<Context> = None;
    let result = match backend {
        Backend::Cpu => crate::io::timed("eval", || match &at {
            Some(at) => vkcurves::Samples::cpu_at(at, what),
            None => vkcurves::Samples::cpu(&batch, what),
        })?,
        Backend::Gpu => {
            let ctx = ctx.insert(crate::io::context(options)?);
            let mut evaluator = Evaluator::new(ctx)?;
            evaluator.set_timings(crate::io::timings());
            // Validation messages fail the job itself (VkError::Validation).
            match &at {
                Some(at) => evaluator.evaluate_at(at, what)?,
                None => evaluator.evaluate(&batch, what)?,
            }
        }
    };
    let write = |out: &mut dyn Write| -> std::io::Result<()> {
        let mut out = out;
        match format {
            Format::Csv => vkcurves::io::write_csv(&mut out, &result),
            Format::Npy => vkcurves::io::write_npy(&mut out, &result),
        }?;
        out.flush()
    };
    let encoding = crate::io::stage("encode");
    match &mut file {
        Some(f) => {
            let shown = f.path().display().to_string();
            write(f.file()).with_context(|| format!("writing {shown}"))?;
        }
        None => write(&mut std::io::stdout().lock()).context("writing to stdout")?,
    }
    drop(encoding);
    if let Some(f) = file {
        crate::io::commit(f)?;
    }
    drop(result);
    ctx.map_or(Ok(()), close)
}

/// The format asked for, else the one `output`'s extension names (`.csv` or `.txt`, `.npy`,
/// any case), else CSV; a name ending in the other format's extension is an error, and so is
/// one whose extension names neither (`-o out.json`).
fn format_for(output: Option<&Path>, asked: Option<Format>) -> Result<Format> {
    let named = output
        .and_then(|o| o.extension())
        .and_then(|e| e.to_str())
        .and_then(|e| {
            let e = e.to_ascii_lowercase();
            match e.as_str() {
                "csv" | "txt" => Some((Format::Csv, e)),
                "npy" => Some((Format::Npy, e)),
                _ => None,
            }
        });
    if let Some(o) = output {
        crate::io::check_extension(
            "-o",
            o,
            &["csv", "npy", "txt"],
            "eval writes CSV or NPY (`-o -`: stdout)",
            false,
        )?;
    }
    let name = |f: Format| match f {
        Format::Csv => "csv",
        Format::Npy => "npy",
    };
    match (asked, named) {
        (Some(a), Some((n, ext))) if a != n => bail!(
            "-o {} names a .{ext} file but --format is {}: make them agree",
            output.map_or_else(String::new, |o| o.display().to_string()),
            name(a)
        ),
        (Some(f), _) | (None, Some((f, _))) => Ok(f),
        (None, None) => Ok(Format::Csv),
    }
}
