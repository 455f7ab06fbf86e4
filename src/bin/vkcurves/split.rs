//! `vkcurves split`.

use crate::io::{commit_scene, create_output};
use anyhow::{bail, Result};
use std::path::Path;
use vkcurves::Scene;

/// Cuts curve `index` of the scene at `at` and writes the scene with the pieces in its place.
pub(crate) fn split(scene_path: &Path, index: usize, at: &[f64], output: &Path) -> Result<()> {
    let out = create_output(output, &[scene_path.to_path_buf()])?;
    let mut scene = Scene::load(scene_path)?;
    let Some(original) = scene.curves.get(index).cloned() else {
        bail!(
            "--curve {index}: {} has {} curve(s), 0 to {}",
            scene_path.display(),
            scene.curves.len(),
            scene.curves.len().saturating_sub(1)
        );
    };
    if original.profile.is_some() {
        anyhow::bail!(
            "{}: curve {index}: split does not carry a width profile to the pieces yet: give \
             the curve a constant width first",
            scene_path.display()
        );
    }
    let pieces = original
        .curve
        .split_at(at)
        .map_err(|e| anyhow::anyhow!("{}: curve {index}: --at: {e}", scene_path.display()))?;
    let pieces = pieces.into_iter().map(|p| vkcurves::SceneCurve {
        curve: p.curve,
        ..original.clone()
    });
    scene.curves.splice(index..=index, pieces);
    commit_scene(out, &scene)
}
