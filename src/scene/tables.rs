//! Parsing: table by table where the file allows (the `toml` crate's tree of a whole
//! large file costs ~40x its size), the whole file otherwise.

use super::*;

/// The tables of `text` as (header, body range), split at header lines; None when there is
/// content before the first header (top-level keys), so the caller parses the whole file.
pub(super) fn split_tables(text: &str) -> Option<Vec<(String, Range<usize>)>> {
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

impl Scene {
    /// Parses each `[canvas]` / `[[curve]]` table of `text` on its own (a `[test]` table is
    /// skipped). The `toml` crate's document tree takes about 40 times the text's size; one
    /// table at a time, peak memory is the scene itself. None when the file has other headers
    /// (lines of `[name]` alone), more than one canvas or test table, or content before the
    /// first header.
    pub(super) fn parse_by_tables(text: &str, file: &str) -> Option<Result<Scene, SceneError>> {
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
            let (canvas, auto) = match canvas {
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
                    let raw: RawCanvas =
                        parse_toml(body).map_err(|(span, m)| src.err(span, None, m))?;
                    Self::canvas(&src, Some(Spanned::new(0..body.len(), raw)))?
                }
            };
            let animation = match animation {
                None => Animation::default(),
                Some(range) => {
                    let (src, body) = table(range);
                    let raw: RawAnimation =
                        parse_toml(body).map_err(|(span, m)| src.err(span, None, m))?;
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
                    let raw: RawCurve =
                        parse_toml(body).map_err(|(span, m)| src.err(span, Some(i), m))?;
                    Self::curve(&src, i, Spanned::new(0..body.len(), raw), canvas.samples)
                })
                .collect::<Result<Vec<_>, _>>()
                .and_then(|curves| {
                    let whole = Source {
                        file,
                        text,
                        base: 0,
                    };
                    assemble(&whole, canvas, auto, animation, curves)
                })
        })())
    }

    pub(super) fn parse_whole(text: &str, file: &str) -> Result<Scene, SceneError> {
        let src = Source {
            file,
            text,
            base: 0,
        };
        let raw: RawScene = parse_toml(text).map_err(|(span, m)| src.err(span, None, m))?;
        let (canvas, auto) = Self::canvas(&src, raw.canvas)?;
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
            .collect::<Result<Vec<_>, _>>()?;
        assemble(&src, canvas, auto, animation, curves)
    }
}

/// The scene of validated curves (their notes set apart), framed when the view is "auto".
fn assemble(
    src: &Source<'_>,
    canvas: Canvas,
    auto: bool,
    animation: Animation,
    curves: Vec<(SceneCurve, Option<String>)>,
) -> Result<Scene, SceneError> {
    let (curves, notes) = split_notes(curves);
    let mut scene = Scene {
        canvas,
        curves,
        animation,
        notes,
    };
    if auto {
        Scene::frame_curves(src, &mut scene)?;
    }
    Ok(scene)
}

/// The curves and, in curve order, their notes.
fn split_notes(curves: Vec<(SceneCurve, Option<String>)>) -> (Vec<SceneCurve>, Vec<String>) {
    let mut notes = Vec::new();
    let curves = curves
        .into_iter()
        .map(|(c, note)| {
            notes.extend(note);
            c
        })
        .collect();
    (curves, notes)
}
