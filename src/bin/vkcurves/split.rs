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
    // A width profile and the dashes go with the pieces, each its stretch of them.
    let pieces = original
        .split_at(&scene.canvas, at)
        .map_err(|e| anyhow::anyhow!("{}: curve {index}: --at: {e}", scene_path.display()))?;
    // A piece filled on its own would close its own region, not the original's: pieces are
    // strokes only (SceneCurve::split_at).
    if original.fill.is_some() {
        eprintln!(
            "vkcurves: note: curve {index}'s fill is not kept: each piece would close a region of its own"
        );
    }
    if original.split_restarts_dashes(at) {
        eprintln!(
            "vkcurves: note: a piece starts inside a subpath of curve {index} and holds later \
             subpaths: their dashes start at the piece's dash_offset, not the original's"
        );
    }
    scene.curves.splice(index..=index, pieces);
    commit_scene(out, &scene)
}
