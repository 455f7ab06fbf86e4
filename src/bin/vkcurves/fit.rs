//! `vkcurves fit`.

use crate::io::{commit_scene, SceneOut};
use anyhow::{bail, Context as _, Result};
use glam::DVec2;
use std::path::{Path, PathBuf};
use vkcurves::fit::{FitKind, FitOptions};
use vkcurves::sampling::SampleCount;
use vkcurves::{Canvas, Scene, SceneCurve, View};

/// Where the points come from.
pub(crate) enum Source {
    /// x,y rows of a CSV file.
    Csv(PathBuf),
    /// The samples of curve `curve` of a scene, as the scene samples it.
    Scene { scene: PathBuf, curve: usize },
}

/// A canvas 800 pixels on its longer side whose view frames `points` with a 5% margin, at
/// one scale in x and y.
fn framing(points: &[DVec2]) -> Canvas {
    let (lo, hi) = points
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let size = (hi - lo)
        .max(DVec2::splat((hi - lo).max_element() * 0.05))
        .max(DVec2::splat(1e-9));
    let (w, h) = (size.x * 1.1, size.y * 1.1);
    let px_per = 800.0 / w.max(h);
    let (cw, ch) = ((w * px_per).round().max(1.0), (h * px_per).round().max(1.0));
    let centre = (lo + hi) * 0.5;
    let (hw, hh) = (0.5 * cw / px_per, 0.5 * ch / px_per);
    Canvas {
        width: cw as u32,
        height: ch as u32,
        background: [1.0; 4],
        view: View {
            left: (centre.x - hw) as f32,
            right: (centre.x + hw) as f32,
            bottom: (centre.y - hh) as f32,
            top: (centre.y + hh) as f32,
            near: -1.0,
            far: 1.0,
        },
        samples: SampleCount::Auto {
            tolerance: vkcurves::sampling::DEFAULT_TOLERANCE,
        },
    }
}

pub(crate) fn fit(
    source: &Source,
    tolerance: Option<f64>,
    kind: FitKind,
    closed: bool,
    corner_angle: f64,
    output: &Path,
) -> Result<()> {
    if !(corner_angle > 0.0 && corner_angle <= 180.0) {
        bail!("--corner-angle {corner_angle}: a turning angle in degrees, above 0 and at most 180");
    }
    let input = match source {
        Source::Csv(p) | Source::Scene { scene: p, .. } => p.clone(),
    };
    let out = SceneOut::open(output, &[input])?;
    let (points, canvas, style) = match source {
        Source::Csv(path) => {
            let points = crate::check::read_points(path)?;
            let canvas = framing(&points);
            (points, canvas, None)
        }
        Source::Scene { scene, curve } => {
            let s = Scene::load(scene)?;
            let Some(c) = s.curves.get(*curve) else {
                bail!(
                    "--curve {curve}: {} has {} curve(s), 0 to {}",
                    scene.display(),
                    s.curves.len(),
                    s.curves.len().saturating_sub(1)
                );
            };
            let n = c.sample_count(&s.canvas, 1.0);
            let f = vkcurves::cpu::curve::CurveF64::new(&c.curve);
            let points = (0..n)
                .map(|i| {
                    let p = f.evaluate(vkcurves::cpu::curve::sample_param_f64(i, n)).p;
                    DVec2::new(p.x / p.w, p.y / p.w)
                })
                .collect();
            (points, s.canvas.clone(), Some((c.color, c.width)))
        }
    };
    let mut options = FitOptions::for_points(&points);
    options.kind = kind;
    options.closed = closed;
    options.corner_angle = corner_angle;
    if let Some(t) = tolerance {
        options.tolerance = t;
    }
    let fitted = vkcurves::fit::fit(&points, &options).with_context(|| match source {
        Source::Csv(p) => p.display().to_string(),
        Source::Scene { scene, curve } => format!("{}: curve {curve}", scene.display()),
    })?;
    // tab10's blue, #1f77b4 exactly (the first curve colour of the palette; 0.12, 0.47,
    // 0.71 wrote #1f78b5).
    let blue = [31.0 / 255.0, 119.0 / 255.0, 180.0 / 255.0, 1.0];
    let (color, width) = style.unwrap_or((blue, 2.0));
    let samples = canvas.samples;
    let segments = fitted.curve.segments();
    let scene = Scene {
        canvas,
        curves: vec![SceneCurve {
            curve: fitted.curve,
            color,
            width,
            profile: None,
            samples,
            show_control: false,
            param: Default::default(),
            dash: Vec::new(),
            dash_offset: 0.0,
            stroked: true,
            fill: None,
        }],
        animation: Default::default(),
        notes: Vec::new(),
    };
    let to_stdout = out.is_stdout();
    commit_scene(out, &scene)?;
    // Catmull-Rom fits have no corners to report (they are C1 through every weld).
    let corners = match kind {
        FitKind::BezierSpline => {
            let n = fitted.corners.len();
            format!(", {n} corner{}", if n == 1 { "" } else { "s" })
        }
        FitKind::CatmullRom => String::new(),
    };
    crate::io::report(
        to_stdout,
        format_args!(
            "{} points: {segments} segment{}, largest distance {} (tolerance {}){corners}",
            points.len(),
            if segments == 1 { "" } else { "s" },
            short(fitted.max_distance),
            short(options.tolerance),
        ),
    )
}

/// A distance for people: four significant digits, e-notation only far from 1 (`0.04579`,
/// `123.5`, `1.235e-7`).
pub(crate) fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-4..6).contains(&magnitude) {
        let decimals = (3 - magnitude).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}
