//! `vkcurves check`.

use crate::io::say;
use anyhow::Result;
use std::path::Path;
use vkcurves::Scene;

pub(crate) fn check(path: &Path, json: bool) -> Result<()> {
    let scene = Scene::load(path)?;
    let reports: Vec<_> = scene
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| vkcurves::check::check(i, &c.curve))
        .collect();
    let text = if json {
        vkcurves::check::to_json(&reports)
    } else {
        vkcurves::check::to_text(&reports)
    };
    say(format_args!("{}", text.trim_end()))
}
