//! A scene as an SVG 1.1 document: what `vkcurves render SCENE -o OUT.svg` writes.
//!
//! The canvas at `scale` is the viewBox, `0 0 W H` in output pixels, and every point is
//! mapped there as the renderer maps it (`glsl/stroke.glsl`: the view's left/top at the
//! image's top-left corner, world +y up), so stroke widths and dashes stay in pixels as the
//! scene gives them. Each curve is one `<path>` per subpath (the renderer strokes subpaths
//! apart, and dashes restart on each), in scene order over a background `<rect>`:
//!
//! * its segments' exact Bezier form ([`CurveF64::bezier_segments`], f64): `L` for lines,
//!   `Q` for quadratics, `C` for cubics (every spline's segments, the Hermite, Catmull-Rom
//!   and B-spline Bezier forms included);
//! * a quintic (degree 4) and any segment whose points have different w (a rational curve,
//!   whose projection is no polynomial) as cubics within [`TOLERANCE`] pixels of it;
//! * `stroke`/`stroke-opacity` from its color, `stroke-width`, round caps and joins, and its
//!   dash pattern as `stroke-dasharray`/`stroke-dashoffset` (pixels times `scale`); a curve
//!   with a width profile is filled instead, as the outline of its tapered capsules
//!   (`profile_outline`);
//! * with `control_polygon` (or the curve's `show_control`), the overlay `render
//!   --control-polygon` draws: the polygon under the curve, then rings at interior control
//!   points and dots on the curve, in the renderer's colors and sizes.

use crate::draw::draw_list::{
    profile_pieces, ControlStyle, HANDLE_HOLE, HANDLE_RADIUS, POLYGON_WIDTH, WELD_RADIUS,
};
use crate::draw::RenderOptions;
use crate::geometry::bezier::at;
use crate::geometry::cpu::curve::CurveF64;
use crate::geometry::cubic_fit::approximate;
use crate::scene::{color_hex, Color, Scene, SceneCurve};
use glam::{DVec2, DVec4};
use std::fmt::Write as _;

/// How far the cubics standing for a quintic or a rational segment may be from it, in
/// output pixels.
pub(crate) const TOLERANCE: f64 = 0.01;

/// A number in pixels with at most 4 decimals, no trailing zeros.
fn n(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" | "" => "0".into(),
        s => s.into(),
    }
}

/// `fill`/`stroke` attributes of a color: `#rrggbb` and an opacity below 1.
fn paint(attr: &str, c: Color) -> String {
    let hex = color_hex([c[0], c[1], c[2], 1.0]);
    if c[3] < 1.0 {
        format!("{attr}=\"{hex}\" {attr}-opacity=\"{}\"", n(f64::from(c[3])))
    } else {
        format!("{attr}=\"{hex}\"")
    }
}

/// World to output pixels, as the renderer maps them.
struct Pixels {
    left: f64,
    top: f64,
    sx: f64,
    sy: f64,
}

impl Pixels {
    fn of(&self, p: DVec4) -> DVec2 {
        let q = p.truncate() / p.w;
        DVec2::new((q.x - self.left) * self.sx, (self.top - q.y) * self.sy)
    }

    /// A vector (derivative) in world units to pixels.
    fn vector(&self, d: DVec2) -> DVec2 {
        DVec2::new(d.x * self.sx, -d.y * self.sy)
    }
}

/// One subpath's path data: `M` then a command per segment.
fn path_data(curve: &crate::Curve, px: &Pixels) -> String {
    let segments = CurveF64::new(curve).bezier_segments();
    let mut d = String::new();
    let pt = |d: &mut String, p: DVec2| {
        let _ = write!(d, " {} {}", n(p.x), n(p.y));
    };
    for (i, (degree, p)) in segments.iter().enumerate() {
        if i == 0 {
            d.push('M');
            pt(&mut d, px.of(p[0]));
        }
        let w0 = p[0].w;
        let polynomial = p.iter().all(|q| (q.w - w0).abs() <= 1e-12 * w0.abs());
        match (degree, polynomial) {
            (1, true) => {
                d.push_str(" L");
                pt(&mut d, px.of(p[1]));
            }
            (2, true) => {
                d.push_str(" Q");
                pt(&mut d, px.of(p[1]));
                pt(&mut d, px.of(p[2]));
            }
            (3, true) => {
                d.push_str(" C");
                for &q in &p[1..] {
                    pt(&mut d, px.of(q));
                }
            }
            _ => {
                // The projected segment (x/w, y/w) and its derivative, in pixels.
                let f = |s: f64| {
                    let [q, q1, _] = at(p, s, 1.0);
                    (
                        px.of(DVec4::new(q.x, q.y, q.z, 1.0)),
                        px.vector(q1.truncate()),
                    )
                };
                let mut cubics = Vec::new();
                // Bounded by the bisection's depth (2^20 cubics), not by a count.
                let _ = approximate(&f, [0.0, 1.0], TOLERANCE, &mut cubics, usize::MAX);
                for c in cubics {
                    d.push_str(" C");
                    for &q in &c[1..] {
                        pt(&mut d, q);
                    }
                }
            }
        }
    }
    d
}

/// The outline of a variable-width stroke (a curve with a width profile, [`crate::geometry::width`]):
/// SVG strokes have one width, so it is filled instead, as the union of the tapered capsules
/// the renderer draws between the same samples: per sample a disc (two arcs), per segment the
/// quad of the points where its two outer tangent lines touch the discs, every piece wound
/// the same way, so the nonzero rule fills the union once (a translucent one has no seams).
fn profile_outline(
    scene: &Scene,
    c: &SceneCurve,
    part: &crate::Curve,
    samples: u32,
    scale: f32,
    px: &Pixels,
) -> String {
    let f = CurveF64::new(part);
    let mut d = String::new();
    for (params, radii) in profile_pieces(scene, c, part, samples, scale) {
        let pts: Vec<DVec2> = params
            .iter()
            .map(|&t| px.of(f.evaluate(f64::from(t)).p))
            .collect();
        let r: Vec<f64> = radii.iter().map(|&v| f64::from(v)).collect();
        for i in 0..pts.len() {
            if r[i] > 0.0 {
                // Both arcs with sweep 1: the angle increasing, as the quads below.
                let (p, ri) = (pts[i], r[i]);
                let _ = write!(
                    d,
                    "M {} {} A {r} {r} 0 1 1 {} {} A {r} {r} 0 1 1 {} {} Z ",
                    n(p.x + ri),
                    n(p.y),
                    n(p.x - ri),
                    n(p.y),
                    n(p.x + ri),
                    n(p.y),
                    r = n(ri)
                );
            }
            if let Some(q) = pts
                .get(i + 1)
                .and_then(|&b| tangent_quad(pts[i], r[i], b, r[i + 1]))
            {
                let _ = write!(
                    d,
                    "M {} {} L {} {} L {} {} L {} {} Z ",
                    n(q[0].x),
                    n(q[0].y),
                    n(q[1].x),
                    n(q[1].y),
                    n(q[2].x),
                    n(q[2].y),
                    n(q[3].x),
                    n(q[3].y)
                );
            }
        }
    }
    d.trim_end().to_string()
}

/// The quad between the discs `(a, ra)` and `(b, rb)` bounded by their two outer tangent
/// lines (the tapered capsule less the discs), wound with the angle increasing; None when
/// one disc holds the other. The tangent lines' normals are `sin(th) u +- cos(th) n`,
/// `sin(th) = (ra - rb) / |b - a|` (derived in `glsl/taper.glsl`).
fn tangent_quad(a: DVec2, ra: f64, b: DVec2, rb: f64) -> Option<[DVec2; 4]> {
    let len = (b - a).length();
    if len <= (ra - rb).abs() || len == 0.0 {
        return None;
    }
    let u = (b - a) / len;
    let normal = DVec2::new(-u.y, u.x);
    let sn = (ra - rb) / len;
    let cs = (1.0 - sn * sn).sqrt();
    let (m1, m2) = (u * sn + normal * cs, u * sn - normal * cs);
    let q = [a + m2 * ra, b + m2 * rb, b + m1 * rb, a + m1 * ra];
    let area: f64 = (0..4).map(|i| q[i].perp_dot(q[(i + 1) % 4])).sum();
    Some(if area < 0.0 {
        [q[3], q[2], q[1], q[0]]
    } else {
        q
    })
}

/// Discs of radius `r` at `points`, filled with `color`.
fn discs(out: &mut String, points: &[DVec2], r: f64, color: Color) {
    for p in points {
        let _ = writeln!(
            out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {}/>",
            n(p.x),
            n(p.y),
            n(r),
            paint("fill", color)
        );
    }
}

impl Scene {
    /// The scene as an SVG 1.1 document at `options.scale`, with the control polygons
    /// `options.control_polygon` asks for (its `msaa` and `eval_stage` do not apply): see
    /// the module documentation. Rendered by an SVG renderer it covers the pixels
    /// `Renderer::render` does within 1 px (tested with resvg).
    ///
    /// ```
    /// let scene = vkcurves::Scene::parse(
    ///     "[canvas]\nwidth = 400\nheight = 300\nview = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }\n\
    ///      [[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 5], [6, 5], [7, 1]]\ncolor = \"#1f77b4\"\nwidth = 4.0\n",
    ///     "cubic.toml",
    /// )?;
    /// let svg = scene.to_svg(&vkcurves::RenderOptions::default());
    /// assert!(svg.contains("viewBox=\"0 0 400 300\""));
    /// // World (1, 1) is pixel (50, 250): the view's top-left is the image's.
    /// assert!(svg.contains("d=\"M 50 250 C 100 50 300 50 350 250\""));
    /// # Ok::<(), vkcurves::SceneError>(())
    /// ```
    pub fn to_svg(&self, options: &RenderOptions) -> String {
        let size = self.canvas.viewport(options.scale);
        let (w, h) = (f64::from(size.x), f64::from(size.y));
        let v = &self.canvas.view;
        let px = Pixels {
            left: f64::from(v.left),
            top: f64::from(v.top),
            sx: w / (f64::from(v.right) - f64::from(v.left)),
            sy: h / (f64::from(v.top) - f64::from(v.bottom)),
        };
        let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{}\" \
             height=\"{}\" viewBox=\"0 0 {} {}\">",
            n(w),
            n(h),
            n(w),
            n(h)
        );
        let _ = writeln!(
            out,
            "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" {}/>",
            n(w),
            n(h),
            paint("fill", self.canvas.background)
        );
        let scale = f64::from(options.scale);
        // The colours `render` picks, apart from the curves'.
        let style = ControlStyle::for_still(self, options);
        for c in &self.curves {
            let overlay = options.control_polygon || c.show_control;
            let parts = c.curve.subpath_curves();
            // The fill first, under the stroke: every subpath closed, one path, the rule's
            // windings over all of them.
            if let Some(f) = c.fill {
                let d: Vec<String> = parts.iter().map(|p| path_data(p, &px) + " Z").collect();
                let _ = writeln!(
                    out,
                    "<path d=\"{}\" fill-rule=\"{}\" {} stroke=\"none\"/>",
                    d.join(" "),
                    f.rule.name(),
                    paint("fill", f.color)
                );
            }
            // Without overlays between them, a stroke's subpaths are one path, composited
            // once as the renderer does.
            let mut joined = Vec::new();
            for part in &parts {
                let poly: Vec<(DVec2, bool)> = part
                    .control_polygon()
                    .into_iter()
                    .map(|(p, on)| (px.of(p.as_dvec4()), on))
                    .collect();
                if overlay {
                    let pts: Vec<String> = poly
                        .iter()
                        .map(|(p, _)| format!("{},{}", n(p.x), n(p.y)))
                        .collect();
                    let _ = writeln!(
                        out,
                        "<polyline points=\"{}\" fill=\"none\" {} stroke-width=\"{}\" \
                         stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
                        pts.join(" "),
                        paint("stroke", style.polygon),
                        n(f64::from(POLYGON_WIDTH) * scale)
                    );
                }
                if !c.stroked {
                } else if c.profile.is_some() {
                    let samples = c.samples.resolve(
                        part,
                        &crate::geometry::projection::ortho_vk(&self.canvas.view),
                        self.canvas.viewport(options.scale),
                    );
                    let d = profile_outline(self, c, part, samples, options.scale, &px);
                    let _ = writeln!(
                        out,
                        "<path d=\"{d}\" fill-rule=\"nonzero\" {}/>",
                        paint("fill", c.color)
                    );
                } else if overlay {
                    let _ = writeln!(
                        out,
                        "<path d=\"{}\" fill=\"none\" {}/>",
                        path_data(part, &px),
                        stroke(c, scale)
                    );
                } else {
                    joined.push(path_data(part, &px));
                }
                if overlay {
                    let pick = |on: bool| -> Vec<DVec2> {
                        poly.iter().filter(|p| p.1 == on).map(|p| p.0).collect()
                    };
                    let interior = pick(false);
                    let r = |v: f32| f64::from(v) * scale;
                    discs(&mut out, &interior, r(HANDLE_RADIUS), style.handle);
                    discs(&mut out, &interior, r(HANDLE_HOLE), style.hole);
                    discs(&mut out, &pick(true), r(WELD_RADIUS), style.weld);
                }
            }
            if !joined.is_empty() {
                let _ = writeln!(
                    out,
                    "<path d=\"{}\" fill=\"none\" {}/>",
                    joined.join(" "),
                    stroke(c, scale)
                );
            }
        }
        out + "</svg>\n"
    }
}

/// A curve's stroke attributes at `scale`.
fn stroke(c: &SceneCurve, scale: f64) -> String {
    let mut s = format!(
        "{} stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"",
        paint("stroke", c.color),
        n(f64::from(c.width) * scale)
    );
    if !c.dash.is_empty() {
        let dashes: Vec<String> = c.dash.iter().map(|&d| n(f64::from(d) * scale)).collect();
        let _ = write!(s, " stroke-dasharray=\"{}\"", dashes.join(","));
        if c.dash_offset != 0.0 {
            let _ = write!(
                s,
                " stroke-dashoffset=\"{}\"",
                n(f64::from(c.dash_offset) * scale)
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Scene {
        Scene::parse(text, "s.toml").unwrap()
    }

    /// Kinds become their exact commands; a quintic becomes cubics within the tolerance of
    /// the quintic itself (its own evaluation, in pixels), and a rational quadratic (a
    /// circular arc) cubics on the circle.
    #[test]
    fn commands_per_kind() {
        let head = "[canvas]\nwidth = 100\nheight = 100\nview = { left = 0.0, right = 10.0, bottom = 0.0, top = 10.0 }\n";
        let o = RenderOptions::default();
        let svg = scene(&format!(
            "{head}[[curve]]\nkind = \"line\"\npoints = [[0, 0], [10, 10]]\n\
             [[curve]]\nkind = \"quadratic\"\npoints = [[0, 0], [5, 10], [10, 0]]\n"
        ))
        .to_svg(&o);
        assert!(svg.contains("d=\"M 0 100 L 100 0\""), "{svg}");
        assert!(svg.contains("d=\"M 0 100 Q 50 0 100 100\""), "{svg}");

        let quintic = scene(&format!(
            "{head}[[curve]]\nkind = \"quintic\"\npoints = [[0, 5], [2, 9], [4, 1], [7, 9], [10, 5]]\n"
        ));
        let d = quintic.to_svg(&o);
        let d = d.split("d=\"").nth(1).unwrap().split('"').next().unwrap();
        let cubics = parse_cubics(d);
        assert!(cubics.len() > 1);
        let q = CurveF64::new(&quintic.curves[0].curve);
        // Every point of the cubics is near the quintic, and vice versa.
        let dense: Vec<DVec2> = (0..=2000)
            .map(|i| {
                let p = q.evaluate(f64::from(i) / 2000.0).p;
                DVec2::new(p.x * 10.0, 100.0 - p.y * 10.0)
            })
            .collect();
        let on_cubics: Vec<DVec2> = cubics
            .iter()
            .flat_map(|c| {
                (0..=200).map(move |i| crate::geometry::cubic_fit::point(c, f64::from(i) / 200.0))
            })
            .collect();
        // Each point of `a` to the nearest chord of the polyline `b` (the polylines are
        // fine enough that their chords are within 1e-3 px of their curves).
        let far = |a: &[DVec2], b: &[DVec2]| {
            a.iter()
                .map(|p| {
                    b.windows(2)
                        .map(|w| {
                            let (d, q) = (w[1] - w[0], *p - w[0]);
                            let t = (q.dot(d) / d.length_squared().max(1e-300)).clamp(0.0, 1.0);
                            (q - d * t).length()
                        })
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(0.0, f64::max)
        };
        let (there, back) = (far(&on_cubics, &dense), far(&dense, &on_cubics));
        assert!(
            there < TOLERANCE + 1e-3 && back < TOLERANCE + 1e-3,
            "{there} {back}"
        );
        // Negative control: the quintic's own control points as a cubic are far off.
        let wrong = [
            dense[0],
            DVec2::new(20.0, 10.0),
            DVec2::new(70.0, 10.0),
            dense[2000],
        ];
        let wrong: Vec<DVec2> = (0..=200)
            .map(|i| crate::geometry::cubic_fit::point(&wrong, f64::from(i) / 200.0))
            .collect();
        assert!(far(&wrong, &dense) > 1.0);

        // A quarter circle of radius 10 as a rational quadratic: w = 1, sqrt(2)/2, 1.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let r = 10.0 * h;
        let arc = scene(&format!(
            "{head}[[curve]]\nkind = \"quadratic\"\npoints = [[10, 0], [{r}, {r}, 0, {h}], [0, 10]]\n"
        ));
        let svg = arc.to_svg(&o);
        let d = svg.split("d=\"").nth(1).unwrap().split('"').next().unwrap();
        for c in parse_cubics(d) {
            for i in 0..=100 {
                let p = crate::geometry::cubic_fit::point(&c, f64::from(i) / 100.0);
                let r = DVec2::new(p.x, 100.0 - p.y).length();
                assert!((r - 100.0).abs() < TOLERANCE + 1e-3, "{r}");
            }
        }
    }

    /// The cubics of path data `M x y C ... C ...`.
    fn parse_cubics(d: &str) -> Vec<crate::geometry::cubic_fit::Cubic> {
        let nums: Vec<f64> = d
            .split(|c: char| c == ' ' || c.is_ascii_alphabetic())
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        let p = |i: usize| DVec2::new(nums[2 * i], nums[2 * i + 1]);
        (0..(nums.len() / 2 - 1) / 3)
            .map(|k| [p(3 * k), p(3 * k + 1), p(3 * k + 2), p(3 * k + 3)])
            .collect()
    }

    #[test]
    fn styles_dashes_and_overlays() {
        let s = scene(
            "[canvas]\nwidth = 40\nheight = 30\nbackground = \"#00000080\"\n\
             [[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 5], [6, 5], [7, 1]]\n\
             color = \"#ff000080\"\nwidth = 3\ndash = [4, 2]\ndash_offset = 1\nshow_control = true\n",
        );
        let svg = s.to_svg(&RenderOptions {
            scale: 2.0,
            ..RenderOptions::default()
        });
        assert!(svg.contains("width=\"80\" height=\"60\" viewBox=\"0 0 80 60\""));
        assert!(
            svg.contains("fill=\"#000000\" fill-opacity=\"0.502\""),
            "{svg}"
        );
        assert!(svg.contains(
            "stroke=\"#ff0000\" stroke-opacity=\"0.502\" stroke-width=\"6\" stroke-linecap=\"round\" \
             stroke-linejoin=\"round\" stroke-dasharray=\"8,4\" stroke-dashoffset=\"2\""
        ), "{svg}");
        // Polygon, then the curve, then 2 rings (outer and hole) and 2 end dots.
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert_eq!(svg.matches("<circle").count(), 6);
        assert!(svg.find("<polyline").unwrap() < svg.find("<path").unwrap());
        assert!(svg.find("<path").unwrap() < svg.find("<circle").unwrap());
    }
}
