//! From serde's tables to a validated [`Scene`]: every value checked, every error at its
//! place.

use super::*;

/// The free margin of `view = "auto"` at each side, as a fraction of the canvas's shorter
/// side (half the widest stroke is added to it).
pub(super) const AUTO_VIEW_MARGIN: f64 = 0.05;

pub(super) fn to_vec4(c: &[f64], w: f32) -> Option<Vec4> {
    match c {
        [x, y] => Some(Vec4::new(*x as f32, *y as f32, 0.0, w)),
        [x, y, z] => Some(Vec4::new(*x as f32, *y as f32, *z as f32, w)),
        [x, y, z, w] => Some(Vec4::new(*x as f32, *y as f32, *z as f32, *w as f32)),
        _ => None,
    }
}

impl Scene {
    pub(super) fn animation(src: &Source<'_>, raw: RawAnimation) -> Result<Animation, SceneError> {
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

    /// The canvas, and whether its view is `"auto"` (or missing): then its view is set by
    /// [`Scene::frame_curves`] once the curves are read.
    pub(super) fn canvas(
        src: &Source<'_>,
        raw: Option<Spanned<RawCanvas>>,
    ) -> Result<(Canvas, bool), SceneError> {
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
                    format!("background {:?} is not #rrggbb, #rrggbbaa or a CSS color name like \"steelblue\"", s.get_ref()),
                )
            })?,
        };
        let (view, auto) = match raw.view.map(|s| (s.span(), s.into_inner())) {
            None | Some((_, RawViewSpec::Auto)) => (
                // A placeholder until the curves are read.
                View {
                    left: 0.0,
                    right: width as f32,
                    bottom: 0.0,
                    top: height as f32,
                    near: -1.0,
                    far: 1.0,
                },
                true,
            ),
            Some((span, RawViewSpec::Rect(v))) => {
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
                (view, false)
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
        Ok((
            Canvas {
                width,
                height,
                background,
                view,
                samples,
            },
            auto,
        ))
    }

    /// `view = "auto"` (or no view): the curves' tight box ([`crate::geometry::analysis::bounding_box`]; a
    /// curve that shows its control polygon adds its points), centred with square pixels
    /// and a margin of [`AUTO_VIEW_MARGIN`] of the shorter side plus half the widest stroke.
    /// A box of one point gets one world unit across the shorter side; near/far stay -1, 1.
    pub(super) fn frame_curves(src: &Source<'_>, scene: &mut Scene) -> Result<(), SceneError> {
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut widest = 0.0f32;
        for c in &scene.curves {
            let t = crate::geometry::analysis::bounding_box(&c.curve);
            b = [
                b[0].min(t[0]),
                b[1].min(t[1]),
                b[2].max(t[2]),
                b[3].max(t[3]),
            ];
            if c.show_control {
                for p in c.curve.points() {
                    let (x, y) = (f64::from(p.x / p.w), f64::from(p.y / p.w));
                    b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
                }
            }
            if c.color[3] > 0.0 {
                widest = widest.max(c.width);
            }
        }
        let canvas = &mut scene.canvas;
        let (w, h) = (f64::from(canvas.width), f64::from(canvas.height));
        let short = w.min(h);
        // Pixels kept free at each side; never more than a quarter of the shorter side.
        let margin = (AUTO_VIEW_MARGIN * short + f64::from(widest) / 2.0).min(short / 4.0);
        let per_px = ((b[2] - b[0]) / (w - 2.0 * margin)).max((b[3] - b[1]) / (h - 2.0 * margin));
        let per_px = if per_px > 0.0 {
            per_px
        } else {
            1.0 / (short - 2.0 * margin)
        };
        let (cx, cy) = ((b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0);
        let view = View {
            left: (cx - per_px * w / 2.0) as f32,
            right: (cx + per_px * w / 2.0) as f32,
            bottom: (cy - per_px * h / 2.0) as f32,
            top: (cy + per_px * h / 2.0) as f32,
            near: -1.0,
            far: 1.0,
        };
        let extents = [view.right - view.left, view.top - view.bottom];
        if extents
            .iter()
            .any(|e| *e <= 0.0 || !e.is_finite() || !(1.0 / e).is_finite())
        {
            return Err(src.err(
                None,
                None,
                format!(
                    "view = \"auto\": the curves' box x {} .. {}, y {} .. {} is too large \
                     (or small) for f32: give the view",
                    b[0], b[2], b[1], b[3]
                ),
            ));
        }
        canvas.view = view;
        Ok(())
    }

    pub(super) fn curve(
        src: &Source<'_>,
        index: usize,
        raw: Spanned<RawCurve>,
        default_samples: SampleCount,
    ) -> Result<(SceneCurve, Option<String>), SceneError> {
        let raw = raw.into_inner();
        let here = Some(index);
        let mut note = None;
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
        let vectors = |list: &Spanned<Rows>, what: &str, w: f32| {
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
        // What the kind reads besides points: its row of the kind table (src/geometry/cpu/kind.rs).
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
            (true, None, Some(d)) => {
                let (c, n) = path_curve(src, here, d)?;
                note = n;
                c
            }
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
                curve.with_alpha(v as f32).map_err(|e| {
                    if !matches!(e, crate::CurveError::Alpha(_)) {
                        // The spline's knots made from this alpha fail (e.g. a tiny w): that
                        // error, not a wrong alpha.
                        return src.err(Some(a.span()), here, e.to_string());
                    }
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
        // `color = "none"`: not stroked (a fill-only shape).
        let stroked = raw.color.as_ref().map_or(true, |s| s.get_ref() != "none");
        let paint = |key: &str, s: &Spanned<String>| {
            parse_color(s.get_ref()).ok_or_else(|| {
                src.err(
                    Some(s.span()),
                    here,
                    format!("{key} {:?} is not #rrggbb, #rrggbbaa, a CSS color name like \"steelblue\" or \"none\"", s.get_ref()),
                )
            })
        };
        let mut color = match &raw.color {
            None => [0.0, 0.0, 0.0, 1.0],
            Some(_) if !stroked => [0.0; 4],
            Some(s) => paint("color", s)?,
        };
        let fill_color = match &raw.fill {
            Some(s) if s.get_ref() != "none" => Some(paint("fill", s)?),
            _ => None,
        };
        let fill_rule = match &raw.fill_rule {
            None => FillRule::NonZero,
            Some(r) if fill_color.is_none() => {
                return Err(src.err(
                    Some(r.span()),
                    here,
                    "fill_rule needs a fill (fill = COLOR)".into(),
                ))
            }
            Some(r) => FillRule::from_name(r.get_ref()).ok_or_else(|| {
                src.err(
                    Some(r.span()),
                    here,
                    format!(
                        "fill_rule must be \"nonzero\" or \"evenodd\", got {:?}",
                        r.get_ref()
                    ),
                )
            })?,
        };
        let mut fill = fill_color.map(|c| Fill::new(c, fill_rule));
        let (width, profile) = stroke_width(src, &raw, &curve, here)?;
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
        if note == Some(PathNote::Nothing) {
            color[3] = 0.0;
            fill = None;
        }
        let note = note.map(|n| {
            let span = raw.d.as_ref().map(|d| d.span());
            src.err(span, here, n.message().into()).to_string()
        });
        let curve = SceneCurve {
            curve,
            color,
            width,
            profile,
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
            stroked,
            fill,
        };
        Ok((curve, note))
    }
}

/// A curve's `width` and `width_interp`: the constant width, or the widest of its profile
/// and the profile ([`crate::geometry::width`]).
fn stroke_width(
    src: &Source<'_>,
    raw: &RawCurve,
    curve: &Curve,
    here: Option<usize>,
) -> Result<(f32, Option<WidthProfile>), SceneError> {
    let interp = match &raw.width_interp {
        None => None,
        Some(i) => Some((
            WidthInterp::from_name(i.get_ref()).ok_or_else(|| {
                src.err(
                    Some(i.span()),
                    here,
                    format!(
                        "width_interp must be \"linear\" or \"smooth\", got {:?}",
                        i.get_ref()
                    ),
                )
            })?,
            i.span(),
        )),
    };
    let Some(w) = &raw.width else {
        if let Some((_, span)) = interp {
            return Err(src.err(
                Some(span),
                here,
                "width_interp needs a width profile: a list of widths or [s, w] stops".into(),
            ));
        }
        return Ok((2.0, None));
    };
    let stops = match w.get_ref() {
        RawWidth::Number(v) => {
            let v = *v;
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
            if let Some((_, span)) = interp {
                return Err(src.err(
                    Some(span),
                    here,
                    "width_interp needs a width profile: a list of widths or [s, w] stops".into(),
                ));
            }
            return Ok((v as f32, None));
        }
        RawWidth::Numbers(v) => WidthStops::Welds(v.iter().map(|&x| narrow(x)).collect()),
        RawWidth::Rows(rows) => {
            if let Some(r) = rows.iter().find(|r| r.len() != 2) {
                return Err(src.err(
                    Some(w.span()),
                    here,
                    format!(
                        "a width stop is [s, w], two numbers; got {} numbers",
                        r.len()
                    ),
                ));
            }
            WidthStops::Stops(rows.iter().map(|r| [narrow(r[0]), narrow(r[1])]).collect())
        }
    };
    let profile = WidthProfile {
        stops,
        interp: interp.map_or(WidthInterp::Linear, |i| i.0),
    };
    let kind = curve.kind();
    profile
        .validate(crate::geometry::width::weld_count(curve), kind.name())
        .map_err(|m| src.err(Some(w.span()), here, m))?;
    Ok((profile.max_width(), Some(profile)))
}

/// An f64 from the file as f32, keeping "not a number" and "too large" visible to the checks
/// (a finite value past f32's range becomes infinite, which they refuse).
fn narrow(v: f64) -> f32 {
    v as f32
}

/// What a path that has no length draws (see [`crate::geometry::svg_path`]'s rules).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum PathNote {
    /// Zero-length subpaths only: dots.
    Dots,
    /// Lone move-tos only: nothing (kept, transparent, so curve numbers match the file).
    Nothing,
}

impl PathNote {
    fn message(self) -> &'static str {
        match self {
            PathNote::Dots => {
                "the path data has no length (zero-length subpaths only): drawn as a \
                 dot, as SVG strokes a zero-length subpath with round caps"
            }
            PathNote::Nothing => {
                "the path data is move-tos only, which SVG does not stroke: the curve \
                 draws nothing (it stays in the scene, a transparent point at its first \
                 move-to, so curve numbers match the file)"
            }
        }
    }
}

/// A `kind = "path"` curve from its `d`; syntax errors point at their character in the file.
pub(super) fn path_curve(
    src: &Source<'_>,
    curve: Option<usize>,
    d: &Spanned<String>,
) -> Result<(Curve, Option<PathNote>), SceneError> {
    let data = crate::geometry::svg_path::parse(d.get_ref(), crate::limits::MAX_SEGMENTS).map_err(
        |e| {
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
        },
    )?;
    let v = |q: glam::DVec2| Vec4::new(q.x as f32, q.y as f32, 0.0, 1.0);
    let (points, subpaths, note) = if data.segments.is_empty() {
        (
            vec![v(data.first_move); 4],
            vec![0],
            Some(PathNote::Nothing),
        )
    } else {
        let dots = data.segments.iter().all(|s| s.iter().all(|&q| q == s[0]));
        let points = data.segments.iter().flatten().map(|&q| v(q)).collect();
        (points, data.subpaths, dots.then_some(PathNote::Dots))
    };
    let c =
        Curve::path(points, subpaths).map_err(|e| src.err(Some(d.span()), curve, e.to_string()))?;
    Ok((c, note))
}

/// A dash pattern as SVG's `stroke-dasharray`: lengths in pixels, at least 0 and not all 0;
/// an odd count repeats the list (so `[4]` is 4 on, 4 off).
pub(super) fn dash_pattern(d: &[f64]) -> Result<Vec<f32>, String> {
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
pub(super) fn point_total_error(points: usize) -> Option<String> {
    (points > MAX_POINTS).then(|| {
        format!(
            "the scene has {points} points and velocities in all; the limit is {MAX_POINTS}: \
             split it into several scenes"
        )
    })
}

pub(super) fn sample_count(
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

pub(super) fn tolerance(
    src: &Source<'_>,
    t: &Spanned<f64>,
    curve: Option<usize>,
) -> Result<f32, SceneError> {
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
