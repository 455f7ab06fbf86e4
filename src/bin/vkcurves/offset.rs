//! `vkcurves offset`.

use crate::io::{commit_scene, SceneOut};
use anyhow::{bail, Context as _, Result};
use std::path::Path;
use vkcurves::Scene;

/// Writes the offset of every curve (or curve `only`) at `distance` world units within
/// `tolerance_px` output pixels, and says how many cubics each took.
pub(crate) fn offset(
    scene_path: &Path,
    distance: f64,
    tolerance_px: f64,
    only: Option<usize>,
    output: &Path,
) -> Result<()> {
    if !(tolerance_px > 0.0 && tolerance_px.is_finite() && distance.is_finite()) {
        bail!("--distance must be finite and --tolerance above 0 (output pixels)");
    }
    let out = SceneOut::open(output, &[scene_path.to_path_buf()])?;
    let scene = Scene::load(scene_path)?;
    if let Some(i) = only {
        if i >= scene.curves.len() {
            bail!(
                "--curve {i}: {} has {} curve(s), 0 to {}",
                scene_path.display(),
                scene.curves.len(),
                scene.curves.len().saturating_sub(1)
            );
        }
    }
    // Output pixels to world units: the finer of the view's two scales.
    let c = &scene.canvas;
    let per_px = |extent: f32, px: u32| (f64::from(extent) / f64::from(px)).abs();
    let world_per_px = per_px(c.view.right - c.view.left, c.width)
        .min(per_px(c.view.top - c.view.bottom, c.height));
    let tolerance = tolerance_px * world_per_px;
    let mut curves = Vec::new();
    let mut report = String::new();
    for (i, sc) in scene.curves.iter().enumerate() {
        if only.is_some_and(|o| o != i) {
            continue;
        }
        let curve = sc
            .offset(c, distance, tolerance)
            .with_context(|| format!("{}: curve {i}", scene_path.display()))?;
        let n = curve.curve.segments();
        report += &format!("curve {i}: {n} cubic{}\n", if n == 1 { "" } else { "s" });
        curves.push(curve);
    }
    let written = Scene {
        canvas: scene.canvas.clone(),
        curves,
        animation: Default::default(),
        notes: Vec::new(),
    };
    let to_stdout = out.is_stdout();
    commit_scene(out, &written)?;
    crate::io::report(to_stdout, format_args!("{}", report.trim_end()))
}
