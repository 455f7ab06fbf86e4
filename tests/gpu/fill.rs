//! Fills (issue 29) against independent references, on lavapipe with validation on: tiny-skia
//! filling the same curves (sampled densely in f64, 4096 points a subpath, so its polygon is
//! the curve within 1e-4 px) with the same rule, compared in colour; and edge accuracy against
//! an 8x supersampled, box-filtered render, beside tiny-skia's against the same reference.

use crate::common::{gpu, GpuGuard};
use image::RgbaImage;
use vkcurves::cpu::curve::evaluate_f64;
use vkcurves::testing::coverage::{box_filter, channel_errors, color_mismatches};
use vkcurves::testing::ortho_vk;
use vkcurves::{EvalStage, FillRule, RenderOptions, Scene};

/// The colour tolerance of the comparisons with tiny-skia (per channel, of 255): anti-aliased
/// edge pixels of two renderers differ by their coverage errors. tiny-skia's coverage comes in
/// quarter-pixel rows (an edge 1/8 into a pixel can read 0); at 4x MSAA ours comes in steps
/// of 1/4 as well, at sample positions that are not a grid.
const TOL: u8 = 32;
const TOL_MSAA: u8 = 80;

fn scene(text: &str) -> Scene {
    Scene::parse(text, "fill.toml").unwrap()
}

/// tiny-skia's fill of every filled curve of `s` (white background, no strokes) at `scale`,
/// moved by `shift` pixels, with the rules swapped if `swap_rule`.
fn tiny_skia(s: &Scene, scale: f32, shift: (f32, f32), swap_rule: bool) -> RgbaImage {
    let (w, h) = (
        (s.canvas.width as f32 * scale) as u32,
        (s.canvas.height as f32 * scale) as u32,
    );
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    for c in &s.curves {
        assert!(
            c.dash.is_empty() && c.profile.is_none(),
            "solid constant-width strokes only"
        );
        let (rings, stroke) = paths(s, c, w, h, shift);
        if let (Some(fill), Some(path)) = (c.fill, rings) {
            let mut paint = tiny_skia::Paint::default();
            let [r, g, b, a] = fill.color.map(|v| (v * 255.0).round() as u8);
            paint.set_color_rgba8(r, g, b, a);
            paint.anti_alias = true;
            let rule = match (fill.rule, swap_rule) {
                (FillRule::NonZero, false) | (FillRule::EvenOdd, true) => {
                    tiny_skia::FillRule::Winding
                }
                _ => tiny_skia::FillRule::EvenOdd,
            };
            pixmap.fill_path(&path, &paint, rule, tiny_skia::Transform::identity(), None);
        }
        if let (true, Some(path)) = (c.stroked, stroke) {
            let mut paint = tiny_skia::Paint::default();
            let [r, g, b, a] = c.color.map(|v| (v * 255.0).round() as u8);
            paint.set_color_rgba8(r, g, b, a);
            paint.anti_alias = true;
            let stroke = tiny_skia::Stroke {
                width: c.width * scale,
                line_cap: tiny_skia::LineCap::Round,
                line_join: tiny_skia::LineJoin::Round,
                ..Default::default()
            };
            pixmap.stroke_path(
                &path,
                &paint,
                &stroke,
                tiny_skia::Transform::identity(),
                None,
            );
        }
    }
    RgbaImage::from_raw(w, h, pixmap.data().to_vec()).unwrap()
}

/// A curve's subpaths in pixels (4096 points each, from the f64 mirror) as tiny-skia paths:
/// closed (for its fill) and open (for its stroke).
fn paths(
    s: &Scene,
    c: &vkcurves::SceneCurve,
    w: u32,
    h: u32,
    shift: (f32, f32),
) -> (Option<tiny_skia::Path>, Option<tiny_skia::Path>) {
    let m = ortho_vk(&s.canvas.view);
    let (mut closed, mut open) = (tiny_skia::PathBuilder::new(), tiny_skia::PathBuilder::new());
    for part in c.curve.subpath_curves() {
        let n = 4096;
        for i in 0..n {
            let p = evaluate_f64(&*part, f64::from(i) / f64::from(n - 1)).p;
            let clip = m.as_dmat4() * p;
            let x = (clip.x / clip.w * 0.5 + 0.5) as f32 * w as f32 + shift.0;
            let y = (clip.y / clip.w * 0.5 + 0.5) as f32 * h as f32 + shift.1;
            for pb in [&mut closed, &mut open] {
                if i == 0 {
                    pb.move_to(x, y);
                } else {
                    pb.line_to(x, y);
                }
            }
        }
        closed.close();
    }
    (closed.finish(), open.finish())
}

/// A seeded scene of `n` filled shapes on a 256x192 canvas (world = pixels, y up): closed
/// cubic blobs, self-intersecting stars under either rule, rings whose hole runs the other
/// way, a quarter of them translucent, some crossing the canvas's edge.
fn random_scene(seed: u64, n: usize) -> String {
    let mut rng = vkcurves::cpu::testing::Rng::new(seed);
    let mut out = String::from(
        "[canvas]\nwidth = 256\nheight = 192\nbackground = \"white\"\nview = { left = 0, right = 256, bottom = 0, top = 192 }\n",
    );
    let pt = |x: f64, y: f64| format!("{x:.3} {y:.3}");
    for i in 0..n {
        let (cx, cy) = (rng.range(-20.0, 276.0), rng.range(-20.0, 212.0));
        let r = rng.range(8.0, 70.0);
        let alpha = if i % 4 == 0 {
            rng.range(96.0, 220.0) as u8
        } else {
            255
        };
        let color = format!(
            "#{:02x}{:02x}{:02x}{alpha:02x}",
            rng.range(0.0, 200.0) as u8,
            rng.range(0.0, 200.0) as u8,
            rng.range(0.0, 200.0) as u8
        );
        let mut rule = "nonzero";
        let d = match i % 20 {
            0..=11 => {
                // A blob: k points around the center, joined by cubics with tangents along
                // the circle.
                let k = 4 + (rng.next_u64() % 5) as usize;
                let pts: Vec<(f64, f64, f64)> = (0..k)
                    .map(|j| {
                        let a = j as f64 / k as f64 * std::f64::consts::TAU;
                        (a, r * rng.range(0.5, 1.0), 0.0)
                    })
                    .collect();
                let at = |(a, rr, _): (f64, f64, f64)| (cx + rr * a.cos(), cy + rr * a.sin());
                let mut d = format!("M {}", {
                    let p = at(pts[0]);
                    pt(p.0, p.1)
                });
                for j in 0..k {
                    let (p, q) = (pts[j], pts[(j + 1) % k]);
                    let h = r * 0.5 * std::f64::consts::TAU / k as f64 * 0.6;
                    let (pa, qa) = (p.0, q.0);
                    let (p0, p3) = (at(p), at(q));
                    let c1 = (p0.0 - h * pa.sin(), p0.1 + h * pa.cos());
                    let c2 = (p3.0 + h * qa.sin(), p3.1 - h * qa.cos());
                    d += &format!(
                        " C {} {} {}",
                        pt(c1.0, c1.1),
                        pt(c2.0, c2.1),
                        pt(p3.0, p3.1)
                    );
                }
                d + " Z"
            }
            12..=16 => {
                // A star polygon {k/2} or {k/3}: its core is wound twice.
                let k = [5, 7, 7, 9][(rng.next_u64() % 4) as usize];
                let step = if k == 9 {
                    4
                } else {
                    2 + (rng.next_u64() % 2) as usize
                };
                rule = if rng.next_u64() % 2 == 0 {
                    "evenodd"
                } else {
                    "nonzero"
                };
                let rot = rng.range(0.0, 1.0);
                let mut d = String::new();
                for j in 0..k {
                    let a = ((j * step) % k) as f64 / k as f64 * std::f64::consts::TAU + rot;
                    d += &format!(
                        "{} {} ",
                        if j == 0 { "M" } else { "L" },
                        pt(cx + r * a.cos(), cy + r * a.sin())
                    );
                }
                d + "Z"
            }
            _ => {
                // A ring: an outer polygon one way, an inner one the other way.
                let k = 24;
                let mut d = String::new();
                for (rr, dir) in [(r, 1.0), (r * rng.range(0.3, 0.8), -1.0)] {
                    for j in 0..k {
                        let a = dir * j as f64 / k as f64 * std::f64::consts::TAU;
                        d += &format!(
                            "{} {} ",
                            if j == 0 { "M" } else { "L" },
                            pt(cx + rr * a.cos(), cy + rr * a.sin())
                        );
                    }
                    d += "Z ";
                }
                d
            }
        };
        out += &format!("[[curve]]\nkind = \"path\"\nd = \"{d}\"\nfill = \"{color}\"\nfill_rule = \"{rule}\"\ncolor = \"none\"\n");
    }
    out
}

/// Every kind filled (an open curve is closed by a straight segment from its last point to
/// its first), translucent, over one another.
const KINDS: &str = r##"[canvas]
width = 240
height = 160
background = "white"
view = { left = 0, right = 12, bottom = 0, top = 8 }
[[curve]]
kind = "quadratic"
points = [[0.5, 0.5], [2, 7.5], [3.5, 0.5]]
fill = "#d62728c0"
color = "none"
[[curve]]
kind = "cubic"
points = [[2.5, 1], [2.5, 8], [6, -2], [6.5, 6]]
fill = "#1f77b4a0"
color = "none"
[[curve]]
kind = "quintic"
points = [[5, 1], [6, 9], [8, -4], [10, 9], [7, 1]]
fill = "#2ca02c90"
color = "none"
[[curve]]
kind = "bezier-spline"
points = [[8, 1], [9, 3], [11, 1], [11.5, 3], [12, 5], [9, 7], [8, 5]]
fill = "#9467bd"
color = "none"
[[curve]]
kind = "hermite"
points = [[1, 5], [3, 7.5], [5, 5]]
velocities = [[2, 4], [4, 0], [2, -4]]
fill = "#8c564b80"
color = "none"
[[curve]]
kind = "catmull-rom"
points = [[6, 4], [8, 7.5], [10, 4], [11, 7], [7, 7.8]]
fill = "#e377c2a0"
fill_rule = "evenodd"
color = "none"
[[curve]]
kind = "bspline"
points = [[0.5, 2], [4, 0], [7, 3], [4, 4], [1, 3.5]]
fill = "#7f7f7f80"
color = "none"
"##;

/// Shapes larger than the canvas and crossing its edges: a disc 4x the canvas around it, and
/// a translucent band through it, and a ring whose hole holds the canvas.
const HUGE: &str = r##"[canvas]
width = 160
height = 120
background = "white"
view = { left = 0, right = 160, bottom = 0, top = 120 }
[[curve]]
kind = "path"
d = "M -300 60 C -300 -500 460 -500 460 60 C 460 620 -300 620 -300 60 Z M 20 20 L 140 20 L 140 100 L 20 100 Z"
fill = "#1f77b4"
fill_rule = "evenodd"
color = "none"
[[curve]]
kind = "path"
d = "M -1000 -1000 L 2000 300 L 2000 320 L -1000 -980 Z"
fill = "#ff7f0e80"
color = "none"
"##;

fn options(msaa: u32, eval_stage: EvalStage, scale: f32) -> RenderOptions {
    RenderOptions {
        msaa,
        eval_stage,
        scale,
        ..RenderOptions::default()
    }
}

/// The three rasterizer paths: tiles, quads at MSAA 4, the vertex stage.
const PATHS: [(u32, EvalStage); 3] = [
    (1, EvalStage::Compute),
    (4, EvalStage::Compute),
    (1, EvalStage::Vertex),
];

fn assert_matches(g: &GpuGuard, what: &str, s: &Scene) {
    assert_matches_within(g, what, s, TOL)
}

/// [`assert_matches`] with `tol` on the tiles (strokes take more: tiny-skia's stroke edges
/// are up to 106/255 off an 8x render, the issue measured).
fn assert_matches_within(g: &GpuGuard, what: &str, s: &Scene, tile_tol: u8) {
    let reference = tiny_skia(s, 1.0, (0.0, 0.0), false);
    for (msaa, stage) in PATHS {
        let img = g.renderer.render(s, &options(msaa, stage, 1.0)).unwrap();
        // The vertex stage's quads draw fills at 4x MSAA too (one sample would alias them).
        let tol = if (msaa, stage) == (1, EvalStage::Compute) {
            tile_tol
        } else {
            TOL_MSAA
        };
        let (ours, theirs, total) = color_mismatches(&img, &reference, tol);
        println!("{what}, msaa {msaa} {stage:?}: {ours} ours-only, {theirs} tiny-skia-only of {total} pixels in colour (within {tol})");
        if (ours, theirs) != (0, 0) {
            let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
            img.save(dir.join(format!("fill-{what}-{msaa}-{stage:?}.png")))
                .unwrap();
            reference
                .save(dir.join(format!("fill-{what}-tiny-skia.png")))
                .unwrap();
            panic!("{what}: images in {}", dir.display());
        }
    }
}

#[test]
fn fills_match_tiny_skia_in_colour() {
    let g = gpu();
    for seed in [1, 2, 3] {
        assert_matches(
            &g,
            &format!("random-{seed}"),
            &scene(&random_scene(seed, 40)),
        );
    }
    assert_matches(&g, "kinds", &scene(KINDS));
    assert_matches(&g, "huge", &scene(HUGE));
}

/// Each comparison fails on a wrong picture: the other rule, and another colour.
#[test]
fn fill_comparisons_fail_on_wrong_pictures() {
    let g = gpu();
    let s = scene(&random_scene(4, 40));
    let swapped = tiny_skia(&s, 1.0, (0.0, 0.0), true);
    for (msaa, stage) in PATHS {
        let ours = g.renderer.render(&s, &options(msaa, stage, 1.0)).unwrap();
        let tol = if msaa == 1 && stage == EvalStage::Compute {
            TOL
        } else {
            TOL_MSAA
        };
        let (a, b, _) = color_mismatches(&ours, &swapped, tol);
        println!("msaa {msaa} {stage:?}, the other rule: {a} / {b} pixels differ");
        assert!(a + b > 100, "the other rule must fail: {a} {b}");
    }
    let mut recoloured = s.clone();
    for c in &mut recoloured.curves {
        if let Some(f) = &mut c.fill {
            f.color[0] = (f.color[0] + 0.2).min(1.0) - if f.color[0] > 0.8 { 0.4 } else { 0.0 };
        }
    }
    let other = g
        .renderer
        .render(&recoloured, &options(1, EvalStage::Compute, 1.0))
        .unwrap();
    let (a, b, _) = color_mismatches(&other, &tiny_skia(&s, 1.0, (0.0, 0.0), false), TOL);
    println!("another red: {a} / {b} pixels differ");
    assert!(a + b > 1000, "another colour must fail: {a} {b}");
}

/// A seeded scene of shapes apart: a 6x4 grid of 40x44-pixel cells on a 256x192 canvas, each
/// holding one blob, ring or self-crossing star (some translucent, the stars under either
/// rule), so that every edge pixel sees one shape: the
/// scene that edge accuracy is measured on. (Where edges of two shapes share a pixel, every
/// renderer that composites coverage is off the supersampled render by their correlation,
/// and a self-crossing boundary conflates: those are measured apart below.)
fn apart_scene(seed: u64) -> String {
    let mut rng = vkcurves::cpu::testing::Rng::new(seed);
    let mut out = String::from(
        "[canvas]\nwidth = 256\nheight = 192\nbackground = \"white\"\nview = { left = 0, right = 256, bottom = 0, top = 192 }\n",
    );
    for cell in 0..24 {
        let (cx, cy) = (
            8.0 + 42.0 * (cell % 6) as f64 + 20.0,
            6.0 + 46.0 * (cell / 6) as f64 + 22.0,
        );
        let alpha = if cell % 3 == 0 { 160 } else { 255 };
        let color = format!(
            "#{:02x}{:02x}{:02x}{alpha:02x}",
            rng.range(0.0, 200.0) as u8,
            rng.range(0.0, 200.0) as u8,
            rng.range(0.0, 200.0) as u8
        );
        let k = 5 + (rng.next_u64() % 4) as usize;
        let r = rng.range(12.0, 19.0);
        let mut d = String::new();
        let mut rule = "nonzero";
        if cell % 4 == 3 {
            // A star {k/2} or {k/3}: its core wound twice, its edges crossing.
            let k = [5, 7, 7, 9][(rng.next_u64() % 4) as usize];
            let step = if k == 9 {
                4
            } else {
                2 + (rng.next_u64() % 2) as usize
            };
            rule = if cell % 8 == 3 { "evenodd" } else { "nonzero" };
            let rot = rng.range(0.0, 1.0);
            for j in 0..k {
                let a = ((j * step) % k) as f64 / k as f64 * std::f64::consts::TAU + rot;
                d += &format!(
                    "{} {:.3} {:.3} ",
                    if j == 0 { "M" } else { "L" },
                    cx + r * a.cos(),
                    cy + r * a.sin()
                );
            }
            out += &format!("[[curve]]\nkind = \"path\"\nd = \"{d}Z\"\nfill = \"{color}\"\nfill_rule = \"{rule}\"\ncolor = \"none\"\n");
            continue;
        }
        let rings: &[f64] = if cell % 5 == 4 { &[1.0, -0.5] } else { &[1.0] };
        for &s in rings {
            let pts: Vec<(f64, f64)> = (0..k)
                .map(|j| {
                    let a = s.signum() * j as f64 / k as f64 * std::f64::consts::TAU;
                    let rr = r * s.abs() * rng.range(0.75, 1.0);
                    (cx + rr * a.cos(), cy + rr * a.sin())
                })
                .collect();
            // A closed Catmull-Rom through the points, as cubics.
            d += &format!("M {:.3} {:.3} ", pts[0].0, pts[0].1);
            for j in 0..k {
                let (p0, p1, p2, p3) = (
                    pts[(j + k - 1) % k],
                    pts[j],
                    pts[(j + 1) % k],
                    pts[(j + 2) % k],
                );
                let c1 = (p1.0 + (p2.0 - p0.0) / 6.0, p1.1 + (p2.1 - p0.1) / 6.0);
                let c2 = (p2.0 - (p3.0 - p1.0) / 6.0, p2.1 - (p3.1 - p1.1) / 6.0);
                d += &format!(
                    "C {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} ",
                    c1.0, c1.1, c2.0, c2.1, p2.0, p2.1
                );
            }
            d += "Z ";
        }
        out += &format!("[[curve]]\nkind = \"path\"\nd = \"{d}\"\nfill = \"{color}\"\nfill_rule = \"{rule}\"\ncolor = \"none\"\n");
    }
    out
}

/// Our render's and tiny-skia's largest and 99.9th-percentile channel differences from an 8x
/// supersampled, box-filtered render of `s`; the reference is checked against tiny-skia's
/// own 8x render box-filtered (so it is not ours alone), and a shape 1 px off is checked to
/// be far from it (the metric fails a wrong picture).
fn edge_errors(g: &GpuGuard, what: &str, s: &Scene) -> ((u8, u8), (u8, u8)) {
    let big = g
        .renderer
        .render(s, &options(1, EvalStage::Compute, 8.0))
        .unwrap();
    let reference = box_filter(&big, 8);
    let theirs_big = box_filter(&tiny_skia(s, 8.0, (0.0, 0.0), false), 8);
    let (cross, _) = channel_errors(&reference, &theirs_big);
    assert!(cross <= 8, "{what}: the two 8x renders differ by {cross}");
    let shifted = box_filter(&tiny_skia(s, 8.0, (8.0, 0.0), false), 8);
    let (sm, _) = channel_errors(&shifted, &reference);
    assert!(
        sm > 100,
        "{what}: a shape 1 px off must be far from the reference: {sm}"
    );
    let ours = g
        .renderer
        .render(s, &options(1, EvalStage::Compute, 1.0))
        .unwrap();
    let theirs = tiny_skia(s, 1.0, (0.0, 0.0), false);
    let (o, t) = (
        channel_errors(&ours, &reference),
        channel_errors(&theirs, &reference),
    );
    println!(
        "{what}: ours max {} p99.9 {}; tiny-skia max {} p99.9 {} (/255); the 8x renders differ by at most {cross}, 1 px off by {sm}",
        o.0, o.1, t.0, t.1
    );
    (o, t)
}

/// Edge accuracy (issue 29): on shapes apart, the largest and the 99.9th-percentile channel
/// difference of our default render from the 8x supersampled render are at most half of
/// tiny-skia's on the same scenes. Overlapping and self-crossing scenes are measured and
/// printed (the README quotes them) but not bounded: see [`apart_scene`].
#[test]
fn fill_edges_are_closer_to_the_supersampled_render_than_tiny_skias() {
    let g = gpu();
    let (mut ours, mut theirs) = ((0u8, 0u8), (0u8, 0u8));
    for seed in [7, 8, 9] {
        let (o, t) = edge_errors(&g, &format!("apart-{seed}"), &scene(&apart_scene(seed)));
        ours = (ours.0.max(o.0), ours.1.max(o.1));
        theirs = (theirs.0.max(t.0), theirs.1.max(t.1));
    }
    println!(
        "fills apart, all scenes: ours max {} p99.9 {}; tiny-skia max {} p99.9 {}",
        ours.0, ours.1, theirs.0, theirs.1
    );
    for (what, text) in [
        ("overlapping-5", random_scene(5, 40)),
        ("kinds", KINDS.to_string()),
    ] {
        edge_errors(&g, what, &scene(&text));
    }
    assert!(
        2 * u32::from(ours.0) <= u32::from(theirs.0),
        "max: ours {}, tiny-skia {}",
        ours.0,
        theirs.0
    );
    assert!(
        2 * u32::from(ours.1) <= u32::from(theirs.1),
        "p99.9: ours {}, tiny-skia {}",
        ours.1,
        theirs.1
    );
}

/// A fill under its stroke (a heart with a 3 px outline, a translucent ring under a
/// translucent outline) against tiny-skia filling then stroking the same curves, on the three
/// paths.
#[test]
fn a_fill_lies_under_its_stroke() {
    let g = gpu();
    let s = scene(
        r##"[canvas]
width = 200
height = 160
background = "white"
view = { left = 0, right = 5, bottom = 5, top = 9 }
[[curve]]
kind = "path"
d = "M 2.5 5.2 C 1.9 6 0.5 6.6 0.6 8 C 0.7 9.2 2 9.6 2.5 8.6 C 3 9.6 4.3 9.2 4.4 8 C 4.5 6.6 3.1 6 2.5 5.2 Z"
fill = "#d62728"
color = "#5c0a0b"
width = 3
[[curve]]
kind = "path"
d = "M 4.5 7 C 4.5 7.8 3.8 8.5 3 8.5 C 2.2 8.5 1.5 7.8 1.5 7 C 1.5 6.2 2.2 5.5 3 5.5 C 3.8 5.5 4.5 6.2 4.5 7 Z M 3.8 7 C 3.8 6.55 3.45 6.2 3 6.2 C 2.55 6.2 2.2 6.55 2.2 7 C 2.2 7.45 2.55 7.8 3 7.8 C 3.45 7.8 3.8 7.45 3.8 7 Z"
fill = "#2ca02c90"
color = "#1f77b4a0"
width = 5
"##,
    );
    assert_matches_within(&g, "under-stroke", &s, 48);
}

/// A stroke's pieces composite once (issue 32 item 7): where a translucent path's two
/// subpaths cross, and where a translucent dashed stroke's round caps overlap at a dash
/// joint, the colour is a single layer's, on every path; two curves crossing composite twice
/// (the negative control: the comparison sees double compositing).
#[test]
fn pieces_of_one_curve_composite_once() {
    let g = gpu();
    let cross = |d: &str| {
        scene(&format!(
            "[canvas]\nwidth = 200\nheight = 200\nbackground = \"white\"\nview = {{ left = 0, right = 200, bottom = 0, top = 200 }}\n{d}"
        ))
    };
    let one = cross("[[curve]]\nkind = \"path\"\nd = \"M 20 100 L 180 100 M 100 20 L 100 180\"\ncolor = \"#0000ff80\"\nwidth = 12\n");
    let two = cross("[[curve]]\nkind = \"line\"\npoints = [[20, 100], [180, 100]]\ncolor = \"#0000ff80\"\nwidth = 12\n[[curve]]\nkind = \"line\"\npoints = [[100, 20], [100, 180]]\ncolor = \"#0000ff80\"\nwidth = 12\n");
    let dashed = cross("[[curve]]\nkind = \"line\"\npoints = [[10, 100], [190, 100]]\ncolor = \"#ff000080\"\nwidth = 20\ndash = [60, 5]\n");
    let px = |img: &RgbaImage, x: u32, y: u32| img.get_pixel(x, y).0;
    let near = |a: [u8; 4], b: [u8; 4]| a.iter().zip(&b).all(|(x, y)| x.abs_diff(*y) <= 2);
    for (msaa, stage) in PATHS {
        let o = options(msaa, stage, 1.0);
        let img = g.renderer.render(&one, &o).unwrap();
        let (at_cross, on_arm) = (px(&img, 100, 100), px(&img, 60, 100));
        println!("msaa {msaa} {stage:?}: subpaths' crossing {at_cross:?}, an arm {on_arm:?}");
        assert!(
            near(at_cross, on_arm),
            "subpaths composited twice at their crossing"
        );
        let img = g.renderer.render(&two, &o).unwrap();
        let (at_cross, on_arm) = (px(&img, 100, 100), px(&img, 60, 100));
        assert!(
            !near(at_cross, on_arm),
            "two curves composite twice: {at_cross:?} {on_arm:?}"
        );
        let img = g.renderer.render(&dashed, &o).unwrap();
        // The first dash is [10, 70) px along, the gap [70, 75): caps overlap around x = 72.
        let (joint, dash) = (px(&img, 72, 100), px(&img, 40, 100));
        println!("msaa {msaa} {stage:?}: dash joint {joint:?}, a dash {dash:?}");
        assert!(
            near(joint, dash),
            "a dashed stroke composited twice at its joints"
        );
    }
}

/// The tile rasterizer leaves out what an opaque fill covers whole in a tile: the same bits
/// as drawing it all (random overlapping scenes, translucent shapes among them).
#[test]
fn culling_under_opaque_fills_keeps_every_bit() {
    let mut g = gpu();
    for seed in [11, 12] {
        let s = scene(&random_scene(seed, 80));
        let o = options(1, EvalStage::Compute, 1.0);
        let culled = g.renderer.render(&s, &o).unwrap();
        g.renderer.set_opaque_culling(false);
        let whole = g.renderer.render(&s, &o);
        g.renderer.set_opaque_culling(true);
        assert!(
            culled == whole.unwrap(),
            "seed {seed}: culling changed pixels"
        );
    }
}
