//! `vkcurves check`.

use crate::io::say;
use anyhow::{bail, Context as _, Result};
use std::path::Path;

pub(crate) fn check(path: &Path, json: bool) -> Result<()> {
    let scene = crate::io::load_scene(path)?;
    if let Some(note) = partial_canvas(path, &scene) {
        eprintln!("vkcurves: note: {note}");
    }
    let reports: Vec<_> = scene
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| vkcurves::check::check(i, &c.curve).with_profile(c.profile.as_ref()))
        .collect();
    let curves: Vec<&vkcurves::Curve> = scene.curves.iter().map(|c| &c.curve).collect();
    let intersections = vkcurves::check::scene_intersections(&curves);
    let text = if json {
        vkcurves::check::to_json(&reports, &intersections)
    } else {
        vkcurves::check::to_text(&reports, &intersections)
    };
    say(format_args!("{}", text.trim_end()))
}

/// A canvas given one side only takes the other's default (800x600): said, since the image
/// then comes out another shape than the one side suggests (`width = 400`: 400x600).
fn partial_canvas(path: &Path, scene: &vkcurves::Scene) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let value: toml::Table = toml::from_str(&text).ok()?;
    let canvas = value.get("canvas")?.as_table()?;
    let (w, h) = (canvas.contains_key("width"), canvas.contains_key("height"));
    let (given, missing, default) = match (w, h) {
        (true, false) => ("width", "height", 600),
        (false, true) => ("height", "width", 800),
        _ => return None,
    };
    Some(format!(
        "{}: the canvas gives its {given} but not its {missing}, which is the default {default}: \
         the image is {}x{} pixels (the defaults are 800x600)",
        path.display(),
        scene.canvas.width,
        scene.canvas.height
    ))
}

/// Reads `x,y` rows ([`vkcurves::io::parse_points_csv`]: a first line with no number is a
/// header, any other bad line an error at its line).
pub(crate) fn read_points(path: &Path) -> Result<Vec<glam::DVec2>> {
    let text = std::fs::read_to_string(path).with_context(|| path.display().to_string())?;
    vkcurves::io::parse_points_csv(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}:{}: {}, got {:?}",
            path.display(),
            e.line,
            e.reason,
            e.text
        )
    })
}

/// `vkcurves nearest`.
pub(crate) fn nearest(
    path: &Path,
    point: Option<(f64, f64)>,
    points: Option<&Path>,
    only: Option<usize>,
    json: bool,
) -> Result<()> {
    let scene = crate::io::load_scene(path)?;
    let queries = match (point, points) {
        (_, Some(file)) => read_points(file)?,
        (Some((x, y)), None) if x.is_finite() && y.is_finite() => vec![glam::DVec2::new(x, y)],
        _ => bail!("the query point must be two finite numbers X Y"),
    };
    if let Some(i) = only {
        if i >= scene.curves.len() {
            bail!(
                "--curve {i}: the scene has {} curve(s), 0 to {}",
                scene.curves.len(),
                scene.curves.len() - 1
            );
        }
    }
    let curves: Vec<(usize, &vkcurves::Curve)> = scene
        .curves
        .iter()
        .enumerate()
        .filter(|(i, _)| only.map_or(true, |o| o == *i))
        .map(|(i, c)| (i, &c.curve))
        .collect();
    let mut out = String::new();
    if json {
        out.push('[');
    } else {
        out += "query,curve,t,x,y,distance\n";
    }
    let mut first = true;
    for (q, &point) in queries.iter().enumerate() {
        for &(i, curve) in &curves {
            let n = vkcurves::analysis::nearest(curve, point);
            let [x, y] = n.point;
            if json {
                if !first {
                    out.push(',');
                }
                out += &format!(
                    "{{\"query\":{q},\"curve\":{i},\"t\":{},\"x\":{x},\"y\":{y},\"distance\":{}}}",
                    n.t, n.distance
                );
            } else {
                out += &format!("{q},{i},{},{x},{y},{}\n", n.t, n.distance);
            }
            first = false;
        }
    }
    if json {
        out.push(']');
    }
    say(format_args!("{}", out.trim_end()))
}
