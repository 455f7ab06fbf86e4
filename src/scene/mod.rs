//! The TOML scene file shared by `vkcurves eval` and `vkcurves render`.
//!
//! ```toml
//! [canvas]
//! width = 800
//! height = 600
//! background = "#ffffff"
//! view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }  # near/far default -1, 1
//! samples = 128
//!
//! [[curve]]
//! kind = "cubic"
//! points = [[1, 1], [2, 5], [6, 5], [7, 1]]
//! color = "#1f77b4"
//! width = 4.0
//! ```
//!
//! Errors name the file, the line and column, and the curve index where they apply.

use crate::geometry::cpu::kind::Extra;
use crate::geometry::curve::{Curve, CurveKind};
pub use crate::geometry::projection::View;
pub use crate::geometry::sampling::Param;
use crate::geometry::sampling::{SampleCount, DEFAULT_TOLERANCE};
use crate::limits::MAX_SAMPLES;
use crate::limits::MIN_TOLERANCE;
use crate::limits::{
    MAX_CANVAS, MAX_FPS, MAX_FRAMES, MAX_POINTS, MAX_SCENE_BYTES, MAX_STROKE_WIDTH,
    MAX_UNSPLIT_SCENE_BYTES,
};
use glam::{DVec2, DVec4, Vec4};
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use thiserror::Error;

mod arrays;
mod css_colors;
mod derive;
mod locate;
mod plan;
mod schema;
mod tables;
mod validate;
mod write;

use crate::geometry::width::{weld_params, LengthTable, WidthInterp, WidthProfile, WidthStops};
use arrays::{parse_toml, Numbers, RawWidth, Rows};
use locate::*;
pub use locate::{read_text, table_headers, test_table, Locator, SceneError};
pub use plan::{EvalPlan, PlanError, PlanOptions};
use schema::*;
use tables::*;
use toml::Spanned;
use validate::*;
pub(crate) use write::color_hex;

/// RGBA color, straight alpha, components 0..1 (as written in the file, sRGB-encoded).
///
/// ```
/// # let scene = vkcurves::Scene::parse("[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\ncolor = \"#ff000080\"\n", "s.toml")?;
/// let color: vkcurves::Color = scene.curves[0].color;
/// assert_eq!(color[0], 1.0);
/// assert!((color[3] - 128.0 / 255.0).abs() < 1e-6);
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
pub type Color = [f32; 4];

/// The `[canvas]` table: the image and the world rectangle it shows.
///
/// ```
/// # let scene = vkcurves::Scene::parse(
/// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
/// #     "s.toml",
/// # )?;
/// let c: &vkcurves::Canvas = &scene.canvas;
/// assert_eq!((c.width, c.height), (40, 30));
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    /// Image width in pixels at scale 1.
    pub width: u32,
    /// Image height in pixels at scale 1.
    pub height: u32,
    /// Background color (opaque white by default).
    pub background: Color,
    /// The world rectangle the image shows (`view = "auto"` or none: the curves' tight box
    /// with a margin, see the README).
    pub view: View,
    /// Default sample count of a curve (`auto` unless the file says otherwise).
    pub samples: SampleCount,
}

/// One `[[curve]]` table: a validated curve and how to stroke it.
///
/// ```
/// # let scene = vkcurves::Scene::parse(
/// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
/// #     "s.toml",
/// # )?;
/// let c: &vkcurves::SceneCurve = &scene.curves[0];
/// assert_eq!(c.curve.kind(), vkcurves::CurveKind::Line);
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SceneCurve {
    /// The curve.
    pub curve: Curve,
    /// Stroke color.
    pub color: Color,
    /// Stroke width in pixels; with a [`SceneCurve::profile`], the widest it gets.
    pub width: f32,
    /// A width that changes along the curve (`width` given as a list), if any.
    pub profile: Option<crate::geometry::width::WidthProfile>,
    /// How many samples it is evaluated at (the canvas's default unless given).
    pub samples: SampleCount,
    /// Draw the control polygon of this curve.
    pub show_control: bool,
    /// Where `eval` places the samples along the curve.
    pub param: Param,
    /// Dash pattern in output pixels (at scale 1): on, off, on, ... (empty: solid).
    pub dash: Vec<f32>,
    /// Where along the pattern the curve starts, in output pixels.
    pub dash_offset: f32,
    /// Whether the curve is stroked (false for `color = "none"`: a fill-only shape).
    pub stroked: bool,
    /// The curve's fill, painted under its stroke, if any.
    pub fill: Option<Fill>,
}

/// Which points a self-crossing boundary encloses (SVG's `fill-rule`): where the boundary
/// winds around a point a nonzero number of times, or an odd number of times.
///
/// ```
/// let star = "[[curve]]\nkind = \"path\"\nd = \"M 0 -1 L 0.59 0.81 L -0.95 -0.31 L 0.95 -0.31 L -0.59 0.81 Z\"\nfill = \"red\"\nfill_rule = \"evenodd\"\n";
/// let scene = vkcurves::Scene::parse(star, "star.toml")?;
/// assert_eq!(scene.curves[0].fill.unwrap().rule, vkcurves::FillRule::EvenOdd);
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FillRule {
    /// Inside where the winding number is not 0 (SVG's default).
    #[default]
    NonZero,
    /// Inside where the winding number is odd.
    EvenOdd,
}

impl FillRule {
    /// The scene file's word for it.
    pub fn name(self) -> &'static str {
        match self {
            FillRule::NonZero => "nonzero",
            FillRule::EvenOdd => "evenodd",
        }
    }

    /// The rule a scene file's word names.
    pub fn from_name(s: &str) -> Option<FillRule> {
        match s {
            "nonzero" => Some(FillRule::NonZero),
            "evenodd" => Some(FillRule::EvenOdd),
            _ => None,
        }
    }
}

/// A curve's fill: every subpath of a `path`, and any other curve from its first point to its
/// last, is closed by a straight segment (as SVG closes open subpaths), and the region the
/// subpaths enclose together under `rule` is painted in `color`, under the curve's stroke.
///
/// ```
/// let heart = "[[curve]]\nkind = \"path\"\nd = \"M 0 0 C 0 1 1 1 1 0 C 1 -1 0 -1 0 0\"\nfill = \"#ff000080\"\ncolor = \"none\"\n";
/// let scene = vkcurves::Scene::parse(heart, "heart.toml")?;
/// let c = &scene.curves[0];
/// assert_eq!(c.fill, Some(vkcurves::Fill::new([1.0, 0.0, 0.0, 128.0 / 255.0], vkcurves::FillRule::NonZero)));
/// assert!(!c.stroked);
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Fill {
    /// Straight (not premultiplied) RGBA.
    pub color: Color,
    /// The fill rule.
    pub rule: FillRule,
}

impl Fill {
    /// A fill of `color` under `rule`.
    pub fn new(color: Color, rule: FillRule) -> Fill {
        Fill { color, rule }
    }
}

/// A parsed scene file: the canvas, and the curves in drawing order.
///
/// ```
/// let scene = vkcurves::Scene::parse(
///     r#"
/// [canvas]
/// width = 400
/// height = 300
/// [[curve]]
/// kind = "quadratic"
/// points = [[1, 1], [4, 5], [7, 1]]
/// "#,
///     "fig.toml",
/// )?;
/// assert_eq!(scene.curves.len(), 1);
/// // Errors name the file, line:column and curve:
/// let e = vkcurves::Scene::parse("[[curve]]\nkind = \"cubic\"\npoints = [[0, 0]]\n", "bad.toml").unwrap_err();
/// assert_eq!(e.to_string(), "bad.toml:3:10: curve 0: a cubic curve needs 4 points, got 1");
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The `[canvas]` table.
    pub canvas: Canvas,
    /// The `[[curve]]` tables, in file (drawing) order.
    pub curves: Vec<SceneCurve>,
    /// The `[animation]` table: `vkcurves animate`'s defaults (the command line wins).
    pub animation: Animation,
    /// What the scene draws otherwise than a reader may expect, one located line each
    /// (`file:line:col: curve N: ...`), for a program to show (the CLI prints them on
    /// stderr): a path that is only a dot or draws nothing.
    pub notes: Vec<String>,
}

/// The `[animation]` table; unset keys are None.
///
/// ```
/// let scene = vkcurves::Scene::parse("[animation]\nfps = 24\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n", "a.toml")?;
/// let a: vkcurves::Animation = scene.animation;
/// assert_eq!(a.fps, Some(24));
/// # Ok::<(), vkcurves::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Animation {
    /// Frames in the animation.
    pub frames: Option<u32>,
    /// Frames per second.
    pub fps: Option<u32>,
    /// Draw de Casteljau's construction.
    pub construction: Option<bool>,
    /// Frame fractions are fractions of arc length, not of t.
    pub constant_speed: Option<bool>,
    /// Draw the untraced rest of each curve faintly.
    pub ghost: Option<bool>,
}

/// Parses `#rrggbb`, `#rrggbbaa` or a CSS named color (`red`, `steelblue`; any case).
pub fn parse_color(s: &str) -> Option<Color> {
    let Some(hex) = s.strip_prefix('#') else {
        // The longest name has 20 letters: a longer string is not lowercased.
        if s.len() > 20 {
            return None;
        }
        let name = s.to_ascii_lowercase();
        let i = css_colors::CSS_NAMED_COLORS
            .binary_search_by(|(n, _)| (*n).cmp(name.as_str()))
            .ok()?;
        let rgb = css_colors::CSS_NAMED_COLORS[i].1;
        return Some([
            f32::from((rgb >> 16) as u8) / 255.0,
            f32::from((rgb >> 8) as u8) / 255.0,
            f32::from(rgb as u8) / 255.0,
            1.0,
        ]);
    };
    // Every character a hex digit: from_str_radix alone would take "+f" as 15.
    if !(hex.len() == 6 || hex.len() == 8) || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let mut c = [1.0; 4];
    for (i, slot) in c.iter_mut().enumerate().take(hex.len() / 2) {
        *slot = f32::from(u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).ok()?) / 255.0;
    }
    Some(c)
}

impl Scene {
    /// Reads and validates a scene file.
    /// Reads at most [`MAX_SCENE_BYTES`], so a huge file or an endless one (`/dev/zero`)
    /// is an error instead of exhausting memory.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = read_text(path)?;
        Scene::parse(&text, &path.display().to_string())
    }

    /// Parses and validates scene text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Scene, SceneError> {
        // Table by table when the file allows; any doubt or error goes to the whole-file
        // parse, whose result is the reference (and whose errors are the ones reported).
        // The whole-file parse costs the `toml` crate's tree, about 70 times the text: past
        // MAX_UNSPLIT_SCENE_BYTES a file must be in table form, and an error found table by
        // table is reported as found.
        let big = text.len() as u64 > MAX_UNSPLIT_SCENE_BYTES;
        let scene = match Self::parse_by_tables(text, file) {
            Some(Ok(scene)) => scene,
            Some(Err(e)) if big => return Err(e),
            None if big => {
                return Err(Source {
                    file,
                    text,
                    base: 0,
                }
                .err(
                    None,
                    None,
                    format!(
                        "a scene over {} MiB must be written as [canvas], [[curve]], \
                         [animation] and [test] tables of key = value lines (this one has keys \
                         before its first table, another header, or a table twice), so that it \
                         is read table by table",
                        MAX_UNSPLIT_SCENE_BYTES >> 20
                    ),
                ))
            }
            _ => Self::parse_whole(text, file)?,
        };
        let points: usize = scene
            .curves
            .iter()
            .map(|c| c.curve.points().len() + c.curve.velocities().len())
            .sum();
        match point_total_error(points) {
            Some(message) => Err(Source {
                file,
                text,
                base: 0,
            }
            .err(None, None, message)),
            None => Ok(scene),
        }
    }
}

impl Canvas {
    /// The size of the image at `scale` (as the renderer makes it) in pixels.
    pub fn viewport(&self, scale: f32) -> glam::Vec2 {
        let side = |v: u32| (f64::from(v) * f64::from(scale)).round().max(1.0) as f32;
        glam::Vec2::new(side(self.width), side(self.height))
    }
}

impl SceneCurve {
    /// This curve measured in output pixels at `scale` (as the renderer and dashes measure
    /// it): its length table and each weld's share of the length. The table has twice the
    /// samples the curve is drawn with per segment and at least one entry per 16 px of its
    /// control polygon (for small fixed counts): auto counts keep the polyline within the
    /// tolerance of the curve, so its chords measure the arc closely.
    pub fn measure(&self, canvas: &Canvas, scale: f32) -> (LengthTable, Vec<f64>) {
        let c = self;
        let v = &canvas.view;
        let px = canvas.viewport(scale);
        let (sx, sy) = (
            (f64::from(px.x) / (f64::from(v.right) - f64::from(v.left))).abs(),
            (f64::from(px.y) / (f64::from(v.top) - f64::from(v.bottom))).abs(),
        );
        let (left, top) = (f64::from(v.left), f64::from(v.top));
        let to_px = |p: DVec4| DVec2::new((p.x / p.w - left) * sx, (top - p.y / p.w) * sy);
        let samples = c
            .samples
            .resolve(&c.curve, &crate::geometry::projection::ortho_vk(v), px);
        let per_segment = 2 * (samples / c.curve.segments().max(1)) as usize + 1;
        let arc = LengthTable::new(&c.curve, &to_px, per_segment, 16.0);
        let total = arc.total();
        let weld_s = weld_params(&c.curve)
            .into_iter()
            .map(|t| {
                if total > 0.0 {
                    arc.length_at(t) / total
                } else {
                    t
                }
            })
            .collect();
        (arc, weld_s)
    }

    /// This curve's sample count when drawn at `scale` (or evaluated, at scale 1).
    pub fn sample_count(&self, canvas: &Canvas, scale: f32) -> u32 {
        self.samples.resolve(
            &self.curve,
            &crate::geometry::projection::ortho_vk(&canvas.view),
            canvas.viewport(scale),
        )
    }
}

#[cfg(test)]
mod tests;
