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

use crate::cpu::kind::Extra;
use crate::curve::{Curve, CurveKind};
use crate::limits::MAX_SAMPLES;
use crate::limits::MIN_TOLERANCE;
use crate::limits::{
    MAX_CANVAS, MAX_FPS, MAX_FRAMES, MAX_POINTS, MAX_SCENE_BYTES, MAX_STROKE_WIDTH,
};
pub use crate::projection::View;
pub use crate::sampling::Param;
use crate::sampling::{SampleCount, DEFAULT_TOLERANCE};
use glam::Vec4;
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use thiserror::Error;
use toml::Spanned;

/// A scene that failed to load: where and why.
#[derive(Debug, Error)]
#[error("{file}{}: {}{message}", location(*.line, *.column), curve.map(|c| format!("curve {c}: ")).unwrap_or_default())]
pub struct SceneError {
    /// The scene file's name, as given.
    pub file: String,
    /// 1-based line and column, where known.
    pub line: Option<usize>,
    /// 1-based column, in characters.
    pub column: Option<usize>,
    /// Index of the `[[curve]]` table in file order, where the error is in one.
    pub curve: Option<usize>,
    /// What is wrong.
    pub message: String,
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

/// RGBA color, straight alpha, components 0..1 (as written in the file, sRGB-encoded).
pub type Color = [f32; 4];

/// The `[canvas]` table: the image and the world rectangle it shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    /// Image width in pixels at scale 1.
    pub width: u32,
    /// Image height in pixels at scale 1.
    pub height: u32,
    /// Background color (opaque white by default).
    pub background: Color,
    /// The world rectangle the image shows (by default the canvas in pixels, y up).
    pub view: View,
    /// Default sample count of a curve (`auto` unless the file says otherwise).
    pub samples: SampleCount,
}

/// One `[[curve]]` table: a validated curve and how to stroke it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneCurve {
    /// The curve.
    pub curve: Curve,
    /// Stroke color.
    pub color: Color,
    /// Stroke width in pixels.
    pub width: f32,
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
}

/// A parsed scene file: the canvas, and the curves in drawing order.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The `[canvas]` table.
    pub canvas: Canvas,
    /// The `[[curve]]` tables, in file (drawing) order.
    pub curves: Vec<SceneCurve>,
    /// The `[animation]` table: `vkcurves animate`'s defaults (the command line wins).
    pub animation: Animation,
}

/// The `[animation]` table; unset keys are None.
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAnimation {
    frames: Option<Spanned<i64>>,
    fps: Option<Spanned<i64>>,
    construction: Option<bool>,
    constant_speed: Option<bool>,
    ghost: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    canvas: Option<Spanned<RawCanvas>>,
    #[serde(default)]
    curve: Vec<Spanned<RawCurve>>,
    animation: Option<RawAnimation>,
    /// Settings for `vkcurves test` (see `crate::suite`): not part of the drawing.
    #[allow(dead_code)]
    test: Option<serde::de::IgnoredAny>,
}

#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCanvas {
    width: Option<Spanned<i64>>,
    height: Option<Spanned<i64>>,
    background: Option<Spanned<String>>,
    view: Option<Spanned<RawView>>,
    samples: Option<Spanned<RawSamples>>,
    tolerance: Option<Spanned<f64>>,
}

/// `samples = 64` or `samples = "auto"`.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawSamples {
    Count(i64),
    Word(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawView {
    left: f32,
    right: f32,
    bottom: f32,
    top: f32,
    near: Option<f32>,
    far: Option<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCurve {
    kind: Spanned<String>,
    points: Option<Spanned<Vec<Vec<f64>>>>,
    /// catmull-rom: the knot exponent.
    alpha: Option<Spanned<f64>>,
    /// path: SVG path data.
    d: Option<Spanned<String>>,
    velocities: Option<Spanned<Vec<Vec<f64>>>>,
    color: Option<Spanned<String>>,
    width: Option<Spanned<f64>>,
    samples: Option<Spanned<RawSamples>>,
    tolerance: Option<Spanned<f64>>,
    show_control: Option<bool>,
    param: Option<Spanned<String>>,
    dash: Option<Spanned<Vec<f64>>>,
    dash_offset: Option<Spanned<f64>>,
}

/// Parses `#rrggbb` or `#rrggbbaa`.
pub fn parse_color(s: &str) -> Option<Color> {
    let hex = s.strip_prefix('#')?;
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

/// The text being parsed and where it is: the file name and the whole text, so an error can
/// say `file:line:col` (see [`Source::err`]).
struct Source<'a> {
    file: &'a str,
    text: &'a str,
    /// Where the text the spans index starts in `text` (a table parsed on its own).
    base: usize,
}

/// Longest error message, in characters.
const MAX_MESSAGE_CHARS: usize = 240;

/// The index of the `[[curve]]` table that the text `before` ends in, if it ends in one: the
/// last table header before it is `[[curve]]`. A header is a line of `[name]` or `[[name]]`
/// alone (and a comment); lines of a multi-line array start with `[` too but are not headers.
fn curve_at(before: &str) -> Option<usize> {
    let mut curves = 0;
    let mut in_curve = false;
    for line in before.lines() {
        if let Some(h) = table_header(line) {
            in_curve = h == "[[curve]]";
            curves += usize::from(in_curve);
        }
    }
    in_curve.then(|| curves - 1)
}

/// The table header on `line` (`[name]` or `[[name]]` alone, maybe with a comment), without
/// spaces, or None: lines of a multi-line array start with `[` too but are not headers.
fn table_header(line: &str) -> Option<String> {
    let l = line.split('#').next().unwrap_or("").trim();
    let inner = l.strip_prefix('[')?.strip_suffix(']')?;
    let inner = inner
        .strip_prefix('[')
        .and_then(|i| i.strip_suffix(']'))
        .unwrap_or(inner)
        .trim();
    let name_like = !inner.is_empty()
        && inner
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.\" ".contains(c));
    name_like.then(|| l.replace(' ', ""))
}

impl Source<'_> {
    fn err(&self, span: Option<Range<usize>>, curve: Option<usize>, message: String) -> SceneError {
        let mut curve = curve;
        let (line, column) = match &span {
            Some(r) => {
                let mut at = (r.start + self.base).min(self.text.len());
                while !self.text.is_char_boundary(at) {
                    at -= 1;
                }
                let before = &self.text[..at];
                let line = before.matches('\n').count() + 1;
                // Columns count characters, not bytes.
                let column = before[before.rfind('\n').map_or(0, |i| i + 1)..]
                    .chars()
                    .count()
                    + 1;
                // Errors the TOML reader finds (types, unknown keys) know only their place:
                // name the curve whose table holds it.
                curve = curve.or_else(|| curve_at(before));
                (Some(line), Some(column))
            }
            None => (None, None),
        };
        // One line per error (toml's messages can span several), and a bounded one: a value
        // quoted in it may be megabytes long.
        let mut message = message
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        if message.chars().count() > MAX_MESSAGE_CHARS {
            message = message.chars().take(MAX_MESSAGE_CHARS).collect::<String>() + "...";
        }
        SceneError {
            // Control characters (a newline in a file name) would split the line.
            file: if self.file.chars().any(char::is_control) {
                self.file.escape_debug().to_string()
            } else {
                self.file.to_string()
            },
            line,
            column,
            curve,
            message,
        }
    }
}

/// The tables of `text` as (header, body range), split at header lines; None when there is
/// content before the first header (top-level keys), so the caller parses the whole file.
fn split_tables(text: &str) -> Option<Vec<(String, Range<usize>)>> {
    let mut tables: Vec<(String, Range<usize>)> = Vec::new();
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        let start = at;
        at += line.len();
        if let Some(header) = table_header(line) {
            if let Some(last) = tables.last_mut() {
                last.1.end = start;
            }
            tables.push((header, at..text.len()));
        } else if tables.is_empty() && !line.split('#').next().unwrap_or("").trim().is_empty() {
            return None;
        }
    }
    Some(tables)
}

/// Reads a scene file as UTF-8 text, at most [`MAX_SCENE_BYTES`], so a huge file or an
/// endless one (`/dev/zero`) is an error instead of exhausting memory.
pub fn read_text(path: &Path) -> Result<String, SceneError> {
    use std::io::Read as _;
    let file = path.display().to_string();
    let fail = |message: String| SceneError {
        file: file.clone(),
        line: None,
        column: None,
        curve: None,
        message,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SCENE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(format!("cannot read the scene file: {e}")))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(fail(format!(
            "the scene file is larger than {} MiB",
            MAX_SCENE_BYTES >> 20
        )));
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| fail(format!("the scene file is not UTF-8 text: {e}")))?;
    Ok(text)
}

/// The table headers of `text` (lines of `[name]` or `[[name]]` alone), without spaces.
pub fn table_headers(text: &str) -> Vec<String> {
    text.lines().filter_map(table_header).collect()
}

/// Places spans of a TOML text (or of one table parsed on its own) in their file, for
/// errors as `file:line:col: message` like the scene's own.
pub struct Locator<'a>(Source<'a>);

impl<'a> Locator<'a> {
    /// Spans are byte offsets into `text[base..]`.
    pub fn new(file: &'a str, text: &'a str, base: usize) -> Self {
        Locator(Source { file, text, base })
    }

    /// An error at `span` (None: the whole text), as `file:line:col: message`.
    pub fn error(&self, span: Option<Range<usize>>, message: String) -> SceneError {
        self.0.err(span, None, message)
    }
}

/// A scene file's `[test]` table (the settings of `vkcurves test`, which rendering ignores)
/// as `T`, with the locator of its spans; None when the file has no such table. Parses that
/// table alone where the file splits into tables, so a large scene costs little.
pub fn test_table<'a, T: serde::de::DeserializeOwned>(
    text: &'a str,
    file: &'a str,
) -> Result<Option<(T, Locator<'a>)>, SceneError> {
    if let Some(tables) = split_tables(text) {
        let mut found = tables.iter().filter(|(h, _)| h == "[test]");
        let known = |h: &str| matches!(h, "[canvas]" | "[[curve]]" | "[test]" | "[animation]");
        if tables.iter().all(|(h, _)| known(h)) {
            let Some((_, range)) = found.next() else {
                return Ok(None);
            };
            if found.next().is_none() {
                let at = Locator::new(file, text, range.start);
                return match toml::from_str(&text[range.clone()]) {
                    Ok(v) => Ok(Some((v, at))),
                    Err(e) => Err(at.error(e.span(), e.message().to_string())),
                };
            }
        }
    }
    #[derive(Deserialize)]
    struct Only<T> {
        test: Option<T>,
    }
    let at = Locator::new(file, text, 0);
    match toml::from_str::<Only<T>>(text) {
        Ok(o) => Ok(o.test.map(|t| (t, at))),
        Err(e) => Err(at.error(e.span(), e.message().to_string())),
    }
}

fn to_vec4(c: &[f64], w: f32) -> Option<Vec4> {
    match c {
        [x, y] => Some(Vec4::new(*x as f32, *y as f32, 0.0, w)),
        [x, y, z] => Some(Vec4::new(*x as f32, *y as f32, *z as f32, w)),
        [x, y, z, w] => Some(Vec4::new(*x as f32, *y as f32, *z as f32, *w as f32)),
        _ => None,
    }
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
        let scene = match Self::parse_by_tables(text, file) {
            Some(Ok(scene)) => scene,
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

    /// Parses each `[canvas]` / `[[curve]]` table of `text` on its own (a `[test]` table is
    /// skipped). The `toml` crate's document tree takes about 40 times the text's size; one
    /// table at a time, peak memory is the scene itself. None when the file has other headers
    /// (lines of `[name]` alone), more than one canvas or test table, or content before the
    /// first header.
    fn parse_by_tables(text: &str, file: &str) -> Option<Result<Scene, SceneError>> {
        let mut canvas: Option<(usize, usize)> = None;
        let mut curves: Vec<(usize, usize)> = Vec::new();
        let mut test = false;
        let mut animation: Option<(usize, usize)> = None;
        for (header, range) in split_tables(text)? {
            match header.as_str() {
                "[[curve]]" => curves.push((range.start, range.end)),
                // A second canvas or test table is for the whole-file parse to report.
                "[canvas]" if canvas.replace((range.start, range.end)).is_some() => return None,
                "[canvas]" => {}
                "[test]" if std::mem::replace(&mut test, true) => return None,
                "[test]" => {}
                "[animation]" if animation.replace((range.start, range.end)).is_some() => {
                    return None
                }
                "[animation]" => {}
                _ => return None,
            }
        }
        let table = |(start, end): (usize, usize)| {
            let src = Source {
                file,
                text,
                base: start,
            };
            (src, &text[start..end])
        };
        Some((|| {
            let canvas = match canvas {
                None => Self::canvas(
                    &Source {
                        file,
                        text,
                        base: 0,
                    },
                    None,
                )?,
                Some(range) => {
                    let (src, body) = table(range);
                    let raw: RawCanvas = toml::from_str(body)
                        .map_err(|e| src.err(e.span(), None, e.message().to_string()))?;
                    Self::canvas(&src, Some(Spanned::new(0..body.len(), raw)))?
                }
            };
            let animation = match animation {
                None => Animation::default(),
                Some(range) => {
                    let (src, body) = table(range);
                    let raw: RawAnimation = toml::from_str(body)
                        .map_err(|e| src.err(e.span(), None, e.message().to_string()))?;
                    Self::animation(&src, raw)?
                }
            };
            if curves.is_empty() {
                return Err(Source {
                    file,
                    text,
                    base: 0,
                }
                .err(None, None, "the scene has no [[curve]] tables".into()));
            }
            curves
                .into_iter()
                .enumerate()
                .map(|(i, range)| {
                    let (src, body) = table(range);
                    let raw: RawCurve = toml::from_str(body)
                        .map_err(|e| src.err(e.span(), Some(i), e.message().to_string()))?;
                    Self::curve(&src, i, Spanned::new(0..body.len(), raw), canvas.samples)
                })
                .collect::<Result<_, _>>()
                .map(|curves| Scene {
                    canvas,
                    curves,
                    animation,
                })
        })())
    }

    fn parse_whole(text: &str, file: &str) -> Result<Scene, SceneError> {
        let src = Source {
            file,
            text,
            base: 0,
        };
        let raw: RawScene =
            toml::from_str(text).map_err(|e| src.err(e.span(), None, e.message().to_string()))?;
        let canvas = Self::canvas(&src, raw.canvas)?;
        let animation = match raw.animation {
            None => Animation::default(),
            Some(a) => Self::animation(&src, a)?,
        };
        if raw.curve.is_empty() {
            return Err(src.err(None, None, "the scene has no [[curve]] tables".into()));
        }
        let curves = raw
            .curve
            .into_iter()
            .enumerate()
            .map(|(i, c)| Self::curve(&src, i, c, canvas.samples))
            .collect::<Result<_, _>>()?;
        Ok(Scene {
            canvas,
            curves,
            animation,
        })
    }

    fn animation(src: &Source<'_>, raw: RawAnimation) -> Result<Animation, SceneError> {
        let count = |v: Option<Spanned<i64>>, name: &str, max: u32| match v {
            None => Ok(None),
            Some(s) if (1..=i64::from(max)).contains(s.get_ref()) => Ok(Some(*s.get_ref() as u32)),
            Some(s) => Err(src.err(
                Some(s.span()),
                None,
                format!("animation {name} must be 1 to {max}, got {}", s.get_ref()),
            )),
        };
        Ok(Animation {
            frames: count(raw.frames, "frames", MAX_FRAMES)?,
            fps: count(raw.fps, "fps", MAX_FPS)?,
            construction: raw.construction,
            constant_speed: raw.constant_speed,
            ghost: raw.ghost,
        })
    }

    fn canvas(src: &Source<'_>, raw: Option<Spanned<RawCanvas>>) -> Result<Canvas, SceneError> {
        // No [canvas] table is an empty one: every default is written once, below.
        let raw = raw.map(Spanned::into_inner).unwrap_or_default();
        let side = |v: Option<Spanned<i64>>, name: &str, default: u32| match v {
            None => Ok(default),
            Some(s) if (1..=i64::from(MAX_CANVAS)).contains(s.get_ref()) => Ok(*s.get_ref() as u32),
            Some(s) => Err(src.err(
                Some(s.span()),
                None,
                format!(
                    "canvas {name} must be 1 to {MAX_CANVAS} pixels, got {}",
                    s.get_ref()
                ),
            )),
        };
        let width = side(raw.width, "width", 800)?;
        let height = side(raw.height, "height", 600)?;
        let background = match raw.background {
            None => [1.0; 4],
            Some(s) => parse_color(s.get_ref()).ok_or_else(|| {
                src.err(
                    Some(s.span()),
                    None,
                    format!("background {:?} is not #rrggbb or #rrggbbaa", s.get_ref()),
                )
            })?,
        };
        let view = match raw.view {
            None => View {
                left: 0.0,
                right: width as f32,
                bottom: 0.0,
                top: height as f32,
                near: -1.0,
                far: 1.0,
            },
            Some(s) => {
                let span = s.span();
                let v = s.into_inner();
                let view = View {
                    left: v.left,
                    right: v.right,
                    bottom: v.bottom,
                    top: v.top,
                    near: v.near.unwrap_or(-1.0),
                    far: v.far.unwrap_or(1.0),
                };
                let all = [
                    view.left,
                    view.right,
                    view.bottom,
                    view.top,
                    view.near,
                    view.far,
                ];
                if all.iter().any(|x| !x.is_finite()) {
                    return Err(src.err(Some(span), None, "view bounds must be finite".into()));
                }
                if view.left == view.right || view.bottom == view.top || view.near == view.far {
                    return Err(src.err(
                        Some(span),
                        None,
                        "view is empty: left/right, bottom/top and near/far must differ".into(),
                    ));
                }
                // A view so thin that 1/extent overflows f32 maps everything to infinity.
                let extents = [
                    view.right - view.left,
                    view.top - view.bottom,
                    view.far - view.near,
                ];
                if extents
                    .iter()
                    .any(|e| !(1.0 / e).is_finite() || !e.is_finite())
                {
                    return Err(src.err(
                        Some(span),
                        None,
                        format!(
                            "view extents {extents:?} are too small (or large) for f32: \
                             nothing could be drawn"
                        ),
                    ));
                }
                view
            }
        };
        let tolerance = match &raw.tolerance {
            None => DEFAULT_TOLERANCE,
            Some(t) => tolerance(src, t, None)?,
        };
        let samples = match raw.samples {
            None => SampleCount::Auto { tolerance },
            Some(s) => sample_count(src, &s, None, tolerance)?,
        };
        Ok(Canvas {
            width,
            height,
            background,
            view,
            samples,
        })
    }

    fn curve(
        src: &Source<'_>,
        index: usize,
        raw: Spanned<RawCurve>,
        default_samples: SampleCount,
    ) -> Result<SceneCurve, SceneError> {
        let raw = raw.into_inner();
        let here = Some(index);
        let kind = CurveKind::from_name(raw.kind.get_ref()).ok_or_else(|| {
            let names: Vec<&str> = CurveKind::ALL.iter().map(|k| k.name()).collect();
            src.err(
                Some(raw.kind.span()),
                here,
                format!(
                    "unknown kind {:?}; expected one of {} (quartic is quintic)",
                    raw.kind.get_ref(),
                    names.join(", ")
                ),
            )
        })?;
        let vectors = |list: &Spanned<Vec<Vec<f64>>>, what: &str, w: f32| {
            list.get_ref()
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    if let Some(bad) = c.iter().find(|x| !x.is_finite()) {
                        return Err(format!("{what} {j} has a non-finite coordinate ({bad})"));
                    }
                    if let Some(bad) = c.iter().find(|x| x.abs() > f64::from(f32::MAX)) {
                        return Err(format!(
                            "{what} {j} has a coordinate beyond f32 range ({bad})"
                        ));
                    }
                    let v = to_vec4(c, w).ok_or_else(|| {
                        format!("{what} {j} has {} components; give 2, 3 or 4", c.len())
                    })?;
                    // A point at w = 0 is at infinity: it would draw nothing, silently.
                    if what == "point" && v.w == 0.0 {
                        return Err(format!("point {j} has w = 0 (a point at infinity)"));
                    }
                    Ok(v)
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(|m| src.err(Some(list.span()), here, m))
        };
        let kind_span = Some(raw.kind.span());
        // What the kind reads besides points: its row of the kind table (src/cpu/kind.rs).
        let extra = kind.facts().extra;
        let is_path = extra == Extra::PathData;
        let curve = match (is_path, &raw.points, &raw.d) {
            (true, Some(p), _) => {
                return Err(src.err(
                    Some(p.span()),
                    here,
                    "a path takes its segments from `d` (SVG path data), not `points`".into(),
                ))
            }
            (true, None, None) => {
                return Err(src.err(
                    kind_span,
                    here,
                    "a path needs `d`, SVG path data such as \"M 0 0 C 1 2, 3 2, 4 0\"".into(),
                ))
            }
            (true, None, Some(d)) => path_curve(src, here, d)?,
            (false, _, Some(d)) => {
                return Err(src.err(
                    Some(d.span()),
                    here,
                    format!("`d` is for paths only, not for a {kind} curve"),
                ))
            }
            (false, None, None) => {
                return Err(src.err(kind_span, here, format!("a {kind} curve needs `points`")))
            }
            (false, Some(raw_points), None) => {
                // Points default w = 1; velocities are vectors, w = 0.
                let points = vectors(raw_points, "point", 1.0)?;
                let velocities = match &raw.velocities {
                    Some(v) => vectors(v, "velocity", 0.0)?,
                    None => Vec::new(),
                };
                let span = match &raw.velocities {
                    Some(v) if extra != Extra::Velocities || v.get_ref().len() != points.len() => {
                        v.span()
                    }
                    _ => raw_points.span(),
                };
                Curve::new(kind, points, velocities)
                    .map_err(|e| src.err(Some(span), here, e.to_string()))?
            }
        };
        let curve = match (&raw.alpha, extra) {
            (None, _) => curve,
            (Some(a), Extra::Alpha) => {
                let v = *a.get_ref();
                curve.with_alpha(v as f32).map_err(|_| {
                    src.err(
                        Some(a.span()),
                        here,
                        format!(
                            "alpha must be 0 to 1 (0 uniform, 0.5 centripetal, 1 chordal), \
                             got {v}"
                        ),
                    )
                })?
            }
            (Some(a), _) => {
                return Err(src.err(
                    Some(a.span()),
                    here,
                    format!("alpha is for catmull-rom splines only, not for a {kind} curve"),
                ))
            }
        };
        let color = match &raw.color {
            None => [0.0, 0.0, 0.0, 1.0],
            Some(s) => parse_color(s.get_ref()).ok_or_else(|| {
                src.err(
                    Some(s.span()),
                    here,
                    format!("color {:?} is not #rrggbb or #rrggbbaa", s.get_ref()),
                )
            })?,
        };
        let width = match &raw.width {
            None => 2.0,
            Some(w) => {
                let v = *w.get_ref();
                // Checked as f32 too: 1e-300 is above 0 but rounds to a stroke of nothing.
                if !(v > 0.0 && v <= f64::from(MAX_STROKE_WIDTH) && (v as f32) > 0.0) {
                    return Err(src.err(
                        Some(w.span()),
                        here,
                        format!(
                            "width must be above 0 and at most {MAX_STROKE_WIDTH} pixels, got {v:?}"
                        ),
                    ));
                }
                v as f32
            }
        };
        // A curve's tolerance overrides the canvas's, for the canvas default and its own auto.
        let own_tolerance = raw
            .tolerance
            .as_ref()
            .map(|t| tolerance(src, t, here))
            .transpose()?;
        let canvas_tolerance = match default_samples {
            SampleCount::Auto { tolerance } => tolerance,
            SampleCount::Fixed(_) => DEFAULT_TOLERANCE,
        };
        let tol = own_tolerance.unwrap_or(canvas_tolerance);
        let samples = match &raw.samples {
            None => match (default_samples, own_tolerance) {
                (SampleCount::Auto { .. }, Some(t)) => SampleCount::Auto { tolerance: t },
                (d, _) => d,
            },
            Some(s) => sample_count(src, s, here, tol)?,
        };
        Ok(SceneCurve {
            curve,
            color,
            width,
            samples,
            show_control: raw.show_control.unwrap_or(false),
            param: match &raw.param {
                None => Param::Uniform,
                Some(p) => Param::from_name(p.get_ref()).ok_or_else(|| {
                    src.err(
                        Some(p.span()),
                        here,
                        format!(
                            "param must be \"uniform\" or \"arclength\", got {:?}",
                            p.get_ref()
                        ),
                    )
                })?,
            },
            dash: match &raw.dash {
                None => Vec::new(),
                Some(d) => {
                    dash_pattern(d.get_ref()).map_err(|m| src.err(Some(d.span()), here, m))?
                }
            },
            dash_offset: match &raw.dash_offset {
                None => 0.0,
                Some(o) if o.get_ref().is_finite() && o.get_ref().abs() <= 1e9 => {
                    *o.get_ref() as f32
                }
                Some(o) => {
                    return Err(src.err(
                        Some(o.span()),
                        here,
                        format!(
                            "dash_offset must be -1e9 to 1e9 pixels, got {}",
                            o.get_ref()
                        ),
                    ))
                }
            },
        })
    }
}

/// A `kind = "path"` curve from its `d`; syntax errors point at their character in the file.
fn path_curve(
    src: &Source<'_>,
    curve: Option<usize>,
    d: &Spanned<String>,
) -> Result<Curve, SceneError> {
    let data = crate::svg_path::parse(d.get_ref(), crate::limits::MAX_SEGMENTS).map_err(|e| {
        // The value's text in the file: the error's character is at the same place inside
        // the quotes when the string has no escapes (else point at the string).
        let span = d.span();
        let raw = src
            .text
            .get(span.start + src.base..span.end + src.base)
            .unwrap_or("");
        let open = if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
            3 + usize::from(raw[3..].starts_with('\n'))
        } else {
            1
        };
        let plain = !raw.starts_with('"') || !raw.contains('\\');
        let at = match d.get_ref().char_indices().nth(e.at) {
            Some((byte, _)) if plain => span.start + open + byte,
            None if plain => span.start + open + d.get_ref().len(),
            _ => span.start,
        };
        src.err(Some(at..at + 1), curve, format!("path data: {}", e.message))
    })?;
    let v = |q: glam::DVec2| Vec4::new(q.x as f32, q.y as f32, 0.0, 1.0);
    let points = data.segments.iter().flatten().map(|&q| v(q)).collect();
    Curve::path(points, data.subpaths).map_err(|e| src.err(Some(d.span()), curve, e.to_string()))
}

/// A dash pattern as SVG's `stroke-dasharray`: lengths in pixels, at least 0 and not all 0;
/// an odd count repeats the list (so `[4]` is 4 on, 4 off).
fn dash_pattern(d: &[f64]) -> Result<Vec<f32>, String> {
    if d.is_empty() {
        return Ok(Vec::new());
    }
    if let Some(bad) = d.iter().find(|v| !v.is_finite() || **v < 0.0 || **v > 1e6) {
        return Err(format!(
            "dash lengths must be 0 to 1000000 pixels, got {bad}"
        ));
    }
    if d.iter().all(|&v| v == 0.0) {
        return Err("a dash pattern of zeros draws nothing: give an on length above 0".into());
    }
    let mut out: Vec<f32> = d.iter().map(|&v| v as f32).collect();
    if out.len() % 2 == 1 {
        out.extend_from_within(..);
    }
    Ok(out)
}

/// The error for a scene of `points` points and velocities in all, if that is over
/// [`MAX_POINTS`]. (A 128 MiB file can hold about 22 million two-number points.)
fn point_total_error(points: usize) -> Option<String> {
    (points > MAX_POINTS).then(|| {
        format!(
            "the scene has {points} points and velocities in all; the limit is {MAX_POINTS}: \
             split it into several scenes"
        )
    })
}

fn sample_count(
    src: &Source<'_>,
    s: &Spanned<RawSamples>,
    curve: Option<usize>,
    tolerance: f32,
) -> Result<SampleCount, SceneError> {
    match s.get_ref() {
        RawSamples::Count(v) if crate::limits::samples_allowed(*v) => {
            Ok(SampleCount::Fixed(*v as u32))
        }
        RawSamples::Word(w) if w == "auto" => Ok(SampleCount::Auto { tolerance }),
        RawSamples::Count(v) => Err(src.err(
            Some(s.span()),
            curve,
            format!("samples must be 1 to {MAX_SAMPLES} or \"auto\", got {v}"),
        )),
        RawSamples::Word(w) => Err(src.err(
            Some(s.span()),
            curve,
            format!("samples must be 1 to {MAX_SAMPLES} or \"auto\", got {w:?}"),
        )),
    }
}

fn tolerance(src: &Source<'_>, t: &Spanned<f64>, curve: Option<usize>) -> Result<f32, SceneError> {
    let v = *t.get_ref();
    if v.is_finite() && v >= f64::from(MIN_TOLERANCE) && v <= 100.0 {
        Ok(v as f32)
    } else {
        Err(src.err(
            Some(t.span()),
            curve,
            format!("tolerance must be {MIN_TOLERANCE} to 100 pixels, got {v}"),
        ))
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
    /// This curve's sample count when drawn at `scale` (or evaluated, at scale 1).
    pub fn sample_count(&self, canvas: &Canvas, scale: f32) -> u32 {
        self.samples.resolve(
            &self.curve,
            &crate::projection::ortho_vk(&canvas.view),
            canvas.viewport(scale),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r##"
[canvas]
width = 80
height = 60
background = "#ffffff80"
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }
samples = 16

[[curve]]
kind = "cubic"
points = [[1, 1], [2, 5], [6, 5], [7, 1]]
color = "#1f77b4"
width = 4.0

[[curve]]
kind = "hermite"
points = [[1, 1, 0.5], [4, 2]]
velocities = [[1, 0], [0, 1]]
samples = 9
"##;

    #[test]
    fn samples_auto_and_tolerance() {
        let base = "[canvas]\nwidth = 80\nheight = 60\n";
        let curve = "[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n";
        let auto = |t| SampleCount::Auto { tolerance: t };
        let s = Scene::parse(&format!("{base}{curve}"), "a.toml").unwrap();
        assert_eq!(s.curves[0].samples, auto(DEFAULT_TOLERANCE));
        let s = Scene::parse(&format!("{base}tolerance = 0.5\n{curve}"), "a.toml").unwrap();
        assert_eq!(s.curves[0].samples, auto(0.5));
        let s = Scene::parse(
            &format!("{base}samples = 64\n{curve}samples = \"auto\"\ntolerance = 2\n"),
            "a.toml",
        )
        .unwrap();
        assert_eq!(s.curves[0].samples, auto(2.0));
        let e = Scene::parse(&format!("{base}{curve}samples = \"many\"\n"), "a.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("curve 0: samples must be 1 to"), "{e}");
        let e = Scene::parse(&format!("{base}{curve}tolerance = 0\n"), "a.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("curve 0: tolerance must be"), "{e}");
    }

    #[test]
    fn reader_errors_name_the_curve_and_stay_short() {
        let two = "[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n\n[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n";
        let e = Scene::parse(&format!("{two}width = \"4\"\n"), "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("f.toml:8:9: curve 1: "), "{e}");
        let e = Scene::parse(&format!("{two}widht = 4\n"), "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("curve 1: ") && e.contains("widht"), "{e}");
        // After a multi-line points array, still in that curve.
        let multi = "[[curve]]\nkind = \"line\"\npoints = [\n  [0, 0],\n  [1, 1],\n]\nwidht = 4\n";
        let e = Scene::parse(multi, "f.toml").unwrap_err().to_string();
        assert!(e.contains("curve 0: "), "{e}");
        // Not in a curve: no curve named.
        let e = Scene::parse(&format!("[canvas]\nwidht = 3\n{two}"), "f.toml")
            .unwrap_err()
            .to_string();
        assert!(!e.contains("curve "), "{e}");
        let long = "a".repeat(100_000);
        let e = Scene::parse(&format!("{two}color = \"{long}\"\n"), "f\nname.toml")
            .unwrap_err()
            .to_string();
        assert!(e.len() < 400, "{} bytes", e.len());
        assert!(!e.contains('\n'), "{e}");
        // Columns count characters: "é" is two bytes.
        let e = Scene::parse("[canvas]\nwidth = 80 # é\nbackground = \"é\" x\n", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("f.toml:3:18:"), "{e}");
    }

    /// Mutated scenes (bytes flipped, deleted, duplicated, truncated; from every example)
    /// never panic, and every error is one bounded line naming the file.
    #[test]
    fn mutated_scenes_give_one_line_errors() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes");
        let mut texts: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect();
        texts.sort();
        let mut rng = crate::cpu::testing::Rng::new(77);
        let alphabet = b"[]{}=,.\"#-+0123456789eEaz \n_";
        let (mut ok, mut errors) = (0, 0);
        for round in 0..3000 {
            let mut bytes = texts[round % texts.len()].clone().into_bytes();
            for _ in 0..1 + rng.next_u64() % 4 {
                let at = (rng.next_u64() as usize) % bytes.len().max(1);
                match rng.next_u64() % 4 {
                    0 => bytes[at] = alphabet[(rng.next_u64() as usize) % alphabet.len()],
                    1 => {
                        bytes.remove(at);
                    }
                    2 => bytes.insert(at, alphabet[(rng.next_u64() as usize) % alphabet.len()]),
                    _ => bytes.truncate(at),
                }
                if bytes.is_empty() {
                    bytes.push(b'\n');
                }
            }
            let text = String::from_utf8_lossy(&bytes);
            // The fuzz target's properties: one bounded line naming the file, or a scene
            // whose curves sample and evaluate.
            crate::testing::fuzzing::scene(text.as_bytes());
            match Scene::parse(&text, "m.toml") {
                Ok(_) => ok += 1,
                Err(_) => errors += 1,
            }
        }
        // Both outcomes occur: the mutations are neither all harmless nor all fatal.
        assert!(ok > 100 && errors > 1000, "{ok} parsed, {errors} errors");
    }

    /// Table by table gives the whole-file parse's scene for every example and golden scene,
    /// and steps aside for files it cannot split safely.
    #[test]
    fn table_by_table_equals_whole_file() {
        let root = env!("CARGO_MANIFEST_DIR");
        let mut checked = 0;
        for dir in ["scenes", "scenes/bench", "tests/golden"] {
            for e in std::fs::read_dir(format!("{root}/{dir}")).unwrap() {
                let path = e.unwrap().path();
                if path.extension().is_none_or(|x| x != "toml") {
                    continue;
                }
                let text = std::fs::read_to_string(&path).unwrap();
                // Suite cases that name another scene (`[test] scene = ...`) draw nothing.
                if !table_headers(&text).iter().any(|h| h == "[[curve]]") {
                    continue;
                }
                let fast = Scene::parse_by_tables(&text, "f").expect("splits").unwrap();
                assert_eq!(fast, Scene::parse_whole(&text, "f").unwrap(), "{path:?}");
                checked += 1;
            }
        }
        assert!(checked >= 15, "{checked}");
        // Other headers, a second canvas, keys before any header: the whole-file parse.
        for text in [
            "[canvas.view]\nleft = 0\n",
            "[canvas]\n[canvas]\n",
            "canvas = { width = 4 }\n[[curve]]\n",
            "[[curve]]\npoints = [\n[0]\n]\n",
        ] {
            assert!(Scene::parse_by_tables(text, "f").is_none(), "{text:?}");
        }
        // A [test] table is skipped by both parses and found by `test_table` either way.
        #[derive(Deserialize, Debug, PartialEq)]
        struct T {
            k: Spanned<i64>,
        }
        let with_test = format!("{GOOD}\n[test]\nk = 5\n");
        assert_eq!(
            Scene::parse_by_tables(&with_test, "f")
                .expect("splits")
                .unwrap(),
            Scene::parse_whole(&with_test, "f").unwrap()
        );
        // Another header: the whole-file parse finds it.
        let split = format!("{GOOD}\n[notes]\nx = 1\n\n[test]\nk = 5\n");
        for text in [&with_test, &split] {
            let (t, at) = test_table::<T>(text, "f").unwrap().unwrap();
            assert_eq!(*t.k.get_ref(), 5);
            let line = text.lines().position(|l| l == "k = 5").unwrap() + 1;
            let e = at.error(Some(t.k.span()), "bad".into()).to_string();
            assert_eq!(e, format!("f:{line}:5: bad"));
        }
        assert!(test_table::<T>(GOOD, "f").unwrap().is_none());
        // Errors come from the whole-file parse, naming the place in the whole file.
        let e = Scene::parse(
            GOOD.replace("width = 4.0", "width = \"4\"").as_str(),
            "s.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("s.toml:13:9: curve 0: invalid type"), "{e}");
    }

    /// The new keys' errors name their place: alpha, d, param, dash.
    #[test]
    fn new_keys_are_checked() {
        let curve = |body: &str| format!("[[curve]]\n{body}\n");
        let cases = [
            (
                "kind = \"catmull-rom\"\npoints = [[0, 0], [1, 1]]\nalpha = 1.5",
                "s.toml:4:9: curve 0: alpha must be 0 to 1",
            ),
            (
                "kind = \"cubic\"\npoints = [[0, 0], [1, 1], [2, 0], [3, 1]]\nalpha = 0.5",
                "s.toml:4:9: curve 0: alpha is for catmull-rom",
            ),
            ("kind = \"path\"", "s.toml:2:8: curve 0: a path needs `d`"),
            (
                "kind = \"cubic\"\nd = \"M 0 0 L 1 1\"",
                "s.toml:3:5: curve 0: `d` is for paths only",
            ),
            (
                "kind = \"path\"\nd = \"M 0 0 L 1 1 A 1 1 0 0 1 2 2\"",
                "s.toml:3:18: curve 0: path data: arcs",
            ),
            (
                "kind = \"path\"\nd = \"M 0 0 L 1 x\"",
                "s.toml:3:16: curve 0: path data: expected a number",
            ),
            (
                "kind = \"line\"\npoints = [[0, 0], [1, 1]]\nparam = \"arc\"",
                "s.toml:4:9: curve 0: param must be",
            ),
            (
                "kind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [1, -2]",
                "s.toml:4:8: curve 0: dash lengths must be 0",
            ),
            (
                "kind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [0, 0]",
                "s.toml:4:8: curve 0: a dash pattern of zeros",
            ),
        ];
        for (body, want) in cases {
            let e = error(&curve(body));
            assert!(e.starts_with(want), "{body:?}: {e}");
        }
        let s = Scene::parse(
            &curve("kind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [3]\nparam = \"arclength\""),
            "s.toml",
        )
        .unwrap();
        assert_eq!(s.curves[0].dash, vec![3.0, 3.0], "an odd list repeats");
        assert_eq!(s.curves[0].param, Param::ArcLength);
    }

    /// `[animation]` reads the same table by table and whole-file, and a bad value names its
    /// place in the file on both paths.
    #[test]
    fn animation_table() {
        let text = format!("{GOOD}\n[animation]\nframes = 48\nfps = 24\nconstruction = true\n");
        let fast = Scene::parse_by_tables(&text, "a").expect("splits").unwrap();
        assert_eq!(fast, Scene::parse_whole(&text, "a").unwrap());
        let want = Animation {
            frames: Some(48),
            fps: Some(24),
            construction: Some(true),
            ..Animation::default()
        };
        assert_eq!(fast.animation, want);
        assert_eq!(
            Scene::parse(GOOD, "a").unwrap().animation,
            Animation::default()
        );
        let line = text.lines().position(|l| l == "fps = 24").unwrap() + 1;
        let bad = text.replace("fps = 24", "fps = 0");
        let e = Scene::parse(&bad, "a.toml").unwrap_err().to_string();
        assert_eq!(
            e,
            format!("a.toml:{line}:7: animation fps must be 1 to {MAX_FPS}, got 0")
        );
        let whole = Scene::parse_whole(&bad, "a.toml").unwrap_err().to_string();
        assert_eq!(whole, e);
        let e = Scene::parse(&text.replace("fps = 24", "fsp = 24"), "a.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("a.toml:{line}:1:")) && e.contains("fsp"),
            "{e}"
        );
        let e = Scene::parse(&text.replace("frames = 48", "frames = 10001"), "a.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("animation frames must be 1 to 10000"), "{e}");
    }

    #[test]
    fn point_total_is_limited() {
        assert_eq!(point_total_error(MAX_POINTS), None);
        let e = point_total_error(MAX_POINTS + 1).unwrap();
        assert!(e.contains("the limit is 16777216"), "{e}");
    }

    #[test]
    fn colors_need_hex_digits() {
        assert_eq!(parse_color("#ff8000"), Some([1.0, 128.0 / 255.0, 0.0, 1.0]));
        assert_eq!(parse_color("#+f+f+f"), None);
        assert_eq!(parse_color("#-1ffff"), None);
        assert_eq!(parse_color("#ff8000 "), None);
    }

    #[test]
    fn parses_a_scene() {
        let s = Scene::parse(GOOD, "good.toml").unwrap();
        assert_eq!(s.canvas.width, 80);
        assert_eq!(s.canvas.background[3], 128.0 / 255.0);
        assert_eq!(s.canvas.view.near, -1.0);
        assert_eq!(s.curves[0].samples, SampleCount::Fixed(16));
        assert_eq!(s.curves[1].samples, SampleCount::Fixed(9));
        assert_eq!(s.curves[1].curve.points()[0], Vec4::new(1.0, 1.0, 0.5, 1.0));
        assert_eq!(
            s.curves[1].curve.velocities()[1],
            Vec4::new(0.0, 1.0, 0.0, 0.0)
        );
    }

    fn error(text: &str) -> String {
        Scene::parse(text, "s.toml").unwrap_err().to_string()
    }

    #[test]
    fn errors_name_file_line_and_curve() {
        let bad_count = GOOD
            .replace("[7, 1]]\ncolor", "]\ncolor")
            .replace(", [6, 5]]", "]");
        let e = error(&bad_count);
        assert!(
            e.starts_with("s.toml:11:10: curve 0: a cubic curve needs 4 points, got 3"),
            "{e}"
        );
        let e = error(&GOOD.replace("\"cubic\"", "\"nurbs\""));
        assert!(
            e.contains("s.toml:10:8: curve 0: unknown kind \"nurbs\""),
            "{e}"
        );
        let e = error(&GOOD.replace("width = 4.0", "widht = 4.0"));
        assert!(
            e.contains("s.toml:13:1") && e.contains("unknown field `widht`"),
            "{e}"
        );
        let e = error(&GOOD.replace("width = 4.0", "width = 0.0"));
        assert!(e.contains("curve 0: width must be above 0"), "{e}");
        let e = error(&GOOD.replace("width = 4.0", "width = 1e-300"));
        assert!(e.contains("curve 0: width must be above 0"), "{e}");
        let e = error(&GOOD.replace("right = 8.0", "right = 1e-45"));
        assert!(e.contains("too small"), "{e}");
        let e = error(&GOOD.replace(
            "[[1, 1], [2, 5], [6, 5], [7, 1]]",
            "[[1, 1, 0, 0], [2, 5], [6, 5], [7, 1]]",
        ));
        assert!(e.contains("curve 0: point 0 has w = 0"), "{e}");
        let e = error(&GOOD.replace("samples = 9", "samples = 0"));
        assert!(e.contains("curve 1: samples must be 1 to"), "{e}");
        let e = error(&GOOD.replace("[4, 2]]", "[4, nan]]"));
        assert!(
            e.contains("curve 1: point 1 has a non-finite coordinate"),
            "{e}"
        );
        let e = error(&GOOD.replace("[[1, 0], [0, 1]]", "[[1, 0]]"));
        assert!(e.contains("2 welds, 1 velocities"), "{e}");
        let e = error(&GOOD.replace("color = \"#1f77b4\"", "velocities = [[1, 1]]"));
        assert!(
            e.contains("curve 0: velocities are only used by hermite"),
            "{e}"
        );
        let e = error("[canvas]\nwidth = 0\n[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n");
        assert!(
            e.starts_with("s.toml:2:9: canvas width must be 1 to"),
            "{e}"
        );
        let e = error("[[curve]\n");
        assert!(e.starts_with("s.toml:1:"), "{e}");
        let e = error("");
        assert!(e.contains("no [[curve]]"), "{e}");
        let e = Scene::load(Path::new("/nonexistent/x.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("/nonexistent/x.toml: cannot read"), "{e}");
    }

    #[test]
    fn colors() {
        assert_eq!(parse_color("#ff0000"), Some([1.0, 0.0, 0.0, 1.0]));
        assert_eq!(parse_color("#00000000"), Some([0.0; 4]));
        assert_eq!(parse_color("ff0000"), None);
        assert_eq!(parse_color("#ff00"), None);
        assert_eq!(parse_color("#gg0000"), None);
    }
}
