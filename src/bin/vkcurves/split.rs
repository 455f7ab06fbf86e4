//! `vkcurves split`.

use crate::io::{commit_scene, SceneOut};
use anyhow::{bail, Result};
use std::path::Path;
use vkcurves::Scene;

/// Cuts curve `index` of the scene at `at` and writes the scene with the pieces in its place.
pub(crate) fn split(scene_path: &Path, index: usize, at: &[f64], output: &Path) -> Result<()> {
    let out = SceneOut::open(output, &[scene_path.to_path_buf()])?;
    let mut scene = Scene::load(scene_path)?;
    let Some(original) = scene.curves.get(index).cloned() else {
        bail!(
            "--curve {index}: {} has {} curve(s), 0 to {}",
            scene_path.display(),
            scene.curves.len(),
            scene.curves.len().saturating_sub(1)
        );
    };
    // A width profile goes with the pieces, each its stretch of it.
    let measured = original
        .profile
        .as_ref()
        .map(|_| original.measure(&scene.canvas, 1.0));
    let pieces = original
        .curve
        .split_at(at)
        .map_err(|e| anyhow::anyhow!("{}: curve {index}: --at: {e}", scene_path.display()))?;
    let pieces = pieces.into_iter().map(|p| {
        let ends = [p.knots[0], *p.knots.last().expect("two knots at least")];
        let profile = original
            .profile
            .as_ref()
            .zip(measured.as_ref())
            .map(|(w, (arc, weld_s))| w.restricted(arc, weld_s, ends));
        vkcurves::SceneCurve {
            curve: p.curve,
            width: profile.as_ref().map_or(original.width, |w| w.max_width()),
            profile,
            ..original.clone()
        }
    });
    scene.curves.splice(index..=index, pieces);
    commit_scene(out, &scene)
}
