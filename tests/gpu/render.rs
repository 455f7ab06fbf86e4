//! The stroke renderer (tile and quad rasterizers, compute and vertex stages): coverage
//! against tiny-skia, orientation, determinism, translucency, degenerate curves.

use crate::common::gpu;
use image::RgbaImage;
use vkcurves::cpu::curve::evaluate_samples;
use vkcurves::testing::ortho_vk;
use vkcurves::Scene;
use vkcurves::{EvalStage, RenderOptions};

pub(crate) use vkcurves::testing::coverage::mismatches;

fn scene(text: &str) -> Scene {
    Scene::parse(text, "test.toml").unwrap()
}

/// The same scene stroked by tiny-skia: each curve's samples (from the CPU reference, at the
/// same parameters) projected with the same matrix, stroked with round caps and joins.
fn tiny_skia_reference(s: &Scene, width_delta: f32, shift: (f32, f32)) -> RgbaImage {
    let (w, h) = (s.canvas.width, s.canvas.height);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    let m = ortho_vk(&s.canvas.view);
    for c in &s.curves {
        let mut pb = tiny_skia::PathBuilder::new();
        for (i, (_, e)) in evaluate_samples(&c.curve, c.sample_count(&s.canvas, 1.0)).enumerate() {
            let clip = m * e.p;
            let x = (clip.x / clip.w * 0.5 + 0.5) * w as f32 + shift.0;
            let y = (clip.y / clip.w * 0.5 + 0.5) * h as f32 + shift.1;
            if i == 0 {
                pb.move_to(x, y);
            } else {
                pb.line_to(x, y);
            }
        }
        let path = pb.finish().expect("path");
        let mut paint = tiny_skia::Paint::default();
        let [r, g, b, a] = c.color.map(|v| (v * 255.0).round() as u8);
        paint.set_color_rgba8(r, g, b, a);
        paint.anti_alias = true;
        let stroke = tiny_skia::Stroke {
            width: c.width + width_delta,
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
    RgbaImage::from_raw(w, h, pixmap.data().to_vec()).unwrap()
}

/// Our render of `s` covers `reference`'s inked pixels within 1 px both ways, with at least
/// `min_ink` inked, on the tile rasterizer, the quads at MSAA 4 and the vertex stage.
pub(crate) fn assert_matches_tiny_skia(
    g: &crate::common::GpuGuard,
    what: &str,
    s: &Scene,
    reference: &RgbaImage,
    min_ink: usize,
) {
    for (msaa, eval_stage) in [
        (4, EvalStage::Compute),
        (1, EvalStage::Compute),
        (1, EvalStage::Vertex),
    ] {
        let o = RenderOptions {
            msaa,
            eval_stage,
            ..RenderOptions::default()
        };
        let img = g.renderer.render(s, &o).unwrap();
        let (ours, theirs, total) = mismatches(&img, reference);
        println!(
            "{what}, msaa {msaa} {eval_stage:?}: {total} inked, {ours} ours-only, {theirs} tiny-skia-only beyond 1 px"
        );
        assert!(total > min_ink, "{what}: too little ink: {total}");
        if (ours, theirs) != (0, 0) {
            fail_with_images(what, &img, reference, msaa, eval_stage);
        }
    }
}

/// Saves our image and tiny-skia's under the test target directory and fails, naming them.
fn fail_with_images(
    what: &str,
    ours: &RgbaImage,
    theirs: &RgbaImage,
    msaa: u32,
    stage: EvalStage,
) -> ! {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    ours.save(dir.join(format!("{what}-msaa{msaa}-{stage:?}.png")))
        .unwrap();
    theirs
        .save(dir.join(format!("{what}-tiny-skia.png")))
        .unwrap();
    panic!(
        "{what}, msaa {msaa} {stage:?}: coverage differs from tiny-skia; images in {}",
        dir.display()
    );
}

const STROKES: &str = r##"
[canvas]
width = 320
height = 240
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }
samples = 96

[[curve]]
kind = "cubic"
points = [[1, 1], [2, 5], [6, 5], [7, 1]]
width = 6.0

[[curve]]
kind = "hermite"
points = [[1, 4.5], [4, 3], [7, 5.5]]
velocities = [[3, -6], [9, 0], [3, 6]]
width = 1.0

[[curve]]
kind = "cubic"                                  # a cusp: zero derivative at t = 1/2
points = [[3, 0.5], [5, 3.5], [3, 3.5], [5, 0.5]]
width = 10.0

[[curve]]
kind = "quintic"
points = [[0.5, 5.5], [2, 2], [4, 6], [6, 2], [7.5, 5.5]]
width = 3.0
"##;

/// Inked pixels agree with tiny-skia within 1 px both ways, at MSAA 4 and 1 (tiles, and quads
/// from the vertex stage); a stroke 4 px
/// too wide, and one shifted by 2 px, are caught (negative controls).
#[test]
fn strokes_match_tiny_skia() {
    let g = gpu();
    let s = scene(STROKES);
    let reference = tiny_skia_reference(&s, 0.0, (0.0, 0.0));
    assert_matches_tiny_skia(&g, "strokes", &s, &reference, 3000);
    let img = g.renderer.render(&s, &RenderOptions::default()).unwrap();
    let wide = tiny_skia_reference(&s, 4.0, (0.0, 0.0));
    assert_ne!(
        mismatches(&img, &wide).1,
        0,
        "a 4 px wider reference must not match"
    );
    let shifted = tiny_skia_reference(&s, 0.0, (2.0, 0.0));
    let m = mismatches(&img, &shifted);
    assert!(
        m.0 > 0 && m.1 > 0,
        "a 2 px shifted reference must not match: {m:?}"
    );
}

const ORIENTATION: &str = r##"
[canvas]
width = 200
height = 100
view = { left = 0.0, right = 4.0, bottom = 0.0, top = 2.0 }

[[curve]]
kind = "line"                      # red dot near world (0.5, 1.5): top left of the image
points = [[0.5, 1.5], [0.5, 1.5]]
color = "#ff0000"
width = 10.0

[[curve]]
kind = "line"                      # blue dot near world (3.5, 0.5): bottom right
points = [[3.5, 0.5], [3.5, 0.5]]
color = "#0000ff"
width = 10.0
"##;

fn orientation_ok(img: &RgbaImage) -> bool {
    let px = |x, y| img.get_pixel(x, y).0;
    px(25, 25) == [255, 0, 0, 255]
        && px(175, 75) == [0, 0, 255, 255]
        && px(25, 75) == [255, 255, 255, 255]
        && px(175, 25) == [255, 255, 255, 255]
}

/// World +y is up and the view's left/top is the image's left/top; a flipped image fails.
#[test]
fn orientation_is_asymmetric_and_right() {
    let g = gpu();
    let img = g
        .renderer
        .render(&scene(ORIENTATION), &RenderOptions::default())
        .unwrap();
    assert!(orientation_ok(&img));
    assert!(!orientation_ok(&image::imageops::flip_vertical(&img)));
    assert!(!orientation_ok(&image::imageops::flip_horizontal(&img)));
}

/// The same scene renders to the same bytes twice, and `--scale 2` doubles the size.
#[test]
fn renders_are_deterministic() {
    let g = gpu();
    let s = scene(STROKES);
    let o = RenderOptions {
        control_polygon: true,
        ..RenderOptions::default()
    };
    let a = g.renderer.render(&s, &o).unwrap();
    let b = g.renderer.render(&s, &o).unwrap();
    assert!(a == b, "two renders differ");
    let c = g.renderer.render(&s, &RenderOptions::default()).unwrap();
    assert!(a != c, "the overlay must change the image");
    let big = g
        .renderer
        .render(&s, &RenderOptions { scale: 2.0, ..o })
        .unwrap();
    assert_eq!(big.dimensions(), (640, 480));
}

const TRANSLUCENT: &str = r##"
[canvas]
width = 120
height = 120
view = { left = 0.0, right = 12.0, bottom = 0.0, top = 12.0 }
samples = 200

[[curve]]
kind = "cubic"                     # a self-intersecting loop, drawn once
points = [[1, 2], [14, 12], [-2, 12], [11, 2]]
color = "#ff000080"
width = 9.0
"##;

/// A translucent stroke covers each pixel once, even where its capsules and its own loop
/// overlap: every fully covered pixel has the single-blend color. Two overlapping curves,
/// by contrast, do blend twice (the check can see double blending).
#[test]
fn translucent_strokes_blend_once_per_curve() {
    let g = gpu();
    let once = [255u8, 127, 127, 255];
    let count = |img: &RgbaImage, c: [u8; 4]| img.pixels().filter(|p| p.0 == c).count();
    let img = g
        .renderer
        .render(&scene(TRANSLUCENT), &RenderOptions::default())
        .unwrap();
    let darker = img.pixels().filter(|p| p.0[1] < 120).count();
    assert!(count(&img, once) > 1500, "{}", count(&img, once));
    assert_eq!(darker, 0, "some pixels were blended twice");
    let two = format!("{TRANSLUCENT}\n[[curve]]\nkind = \"line\"\npoints = [[0, 7], [12, 7]]\ncolor = \"#ff000080\"\nwidth = 9.0\n");
    let img = g
        .renderer
        .render(&scene(&two), &RenderOptions::default())
        .unwrap();
    assert!(
        img.pixels().any(|p| p.0 == [255, 63, 63, 255]),
        "two curves blend twice"
    );
}

const DEGENERATE: &str = r##"
[canvas]
width = 100
height = 100
view = { left = 0.0, right = 10.0, bottom = 0.0, top = 10.0 }

[[curve]]
kind = "cubic"                     # all control points equal: a dot
points = [[3, 3], [3, 3], [3, 3], [3, 3]]
width = 10.0

[[curve]]
kind = "bezier-spline"             # repeated welds and handles
points = [[6, 6], [6, 6], [8, 8], [8, 8], [8, 8], [8, 8], [8, 8]]
width = 4.0
"##;

/// Coincident control points draw a round dot of the stroke width, without holes or spikes.
#[test]
fn degenerate_curves_draw_dots() {
    let g = gpu();
    let img = g
        .renderer
        .render(&scene(DEGENERATE), &RenderOptions::default())
        .unwrap();
    // Dot of diameter 10 px centred on pixel (30, 70): inked inside radius 4, clear beyond 6.
    for y in 0..100i32 {
        for x in 0..30i32 {
            let d = ((x as f32 + 0.5 - 30.0).powi(2) + (y as f32 + 0.5 - 70.0).powi(2)).sqrt();
            let ink = img.get_pixel(x as u32, y as u32).0[0] < 128;
            if d < 4.0 {
                assert!(ink, "hole at ({x}, {y})");
            } else if d > 6.0 {
                assert!(!ink, "spike at ({x}, {y})");
            }
        }
    }
    // The spline with repeated points is still a 4 px line from (60, 40) to (80, 20).
    assert!(img.get_pixel(70, 29).0[0] < 128);
    assert!(img.get_pixel(60, 30).0[0] > 128);
}

/// Many overlapping curves, in order: curve 255 (which an 8-bit per-curve counter would
/// confuse with curve 0) still shows where it overlaps curve 0, in both rasterizers (tiles,
/// and quads with a depth value per curve).
#[test]
fn many_curves_keep_their_order() {
    let g = gpu();
    let mut text = String::from("[canvas]\nwidth = 64\nheight = 64\nview = { left = 0.0, right = 64.0, bottom = 0.0, top = 64.0 }\n");
    for i in 0..300 {
        let color = if i == 255 { "#00ff00" } else { "#ff0000" };
        let y = if i == 0 || i == 255 {
            32.0
        } else {
            2.0 + (i % 10) as f32
        };
        text += &format!("[[curve]]\nkind = \"line\"\npoints = [[8, {y}], [56, {y}]]\ncolor = \"{color}\"\nwidth = 4\n");
    }
    for msaa in [1, 4] {
        let o = RenderOptions {
            msaa,
            ..RenderOptions::default()
        };
        let img = g.renderer.render(&scene(&text), &o).unwrap();
        assert_eq!(img.get_pixel(32, 31).0, [0, 255, 0, 255], "msaa {msaa}");
    }
}

/// Both places to evaluate samples draw the same image: the compute pass and the vertex
/// shader run the same curve library and the same pixel mapping (`glsl/stroke.glsl`), so on
/// lavapipe the pixels are identical; elsewhere they must at least pass the golden metric.
/// Compared at MSAA 4, where both go through the quad rasterizer (at 1 sample per pixel the
/// compute path uses the tile rasterizer; `strokes_match_tiny_skia` checks both stages
/// there). Negative control: the vertex stage with the book's fract(t) bug does not match.
#[test]
fn compute_and_vertex_stages_agree() {
    use vkcurves::compare::{compare, Budget, Threshold};
    let g = gpu();
    let s = scene(STROKES);
    let lavapipe = g.ctx.info().is_lavapipe();
    let threshold = Threshold {
        tolerance: 2,
        budget: Budget::Percent(0.1),
    };
    let o = RenderOptions {
        msaa: 4,
        ..RenderOptions::default()
    };
    let compute = g.renderer.render(&s, &o).unwrap();
    let vertex = g
        .renderer
        .render(
            &s,
            &RenderOptions {
                eval_stage: EvalStage::Vertex,
                ..o.clone()
            },
        )
        .unwrap();
    let c = compare(&compute, &vertex, threshold).unwrap();
    println!("msaa 4: compute vs vertex stage: {c}");
    assert!(c.matches(), "{c}");
    if lavapipe {
        assert!(compute == vertex, "not pixel-identical: {c}");
    }
    let bug = g
        .renderer_book_bug
        .render(
            &scene(&format!(
                "{STROKES}\n[[curve]]\nkind = \"bezier-spline\"\npoints = [[0,0],[1,5],[2,0],[3,5],[4,0],[5,5],[6,0]]\nwidth = 3\n"
            )),
            &RenderOptions {
                eval_stage: EvalStage::Vertex,
                ..o.clone()
            },
        )
        .unwrap();
    let fixed = g
        .renderer
        .render(
            &scene(&format!(
                "{STROKES}\n[[curve]]\nkind = \"bezier-spline\"\npoints = [[0,0],[1,5],[2,0],[3,5],[4,0],[5,5],[6,0]]\nwidth = 3\n"
            )),
            &o,
        )
        .unwrap();
    assert!(!compare(&fixed, &bug, threshold).unwrap().matches());
}

/// A scene built in code without curves (files must have one) draws its background, on both
/// rasterizers, validation-clean.
#[test]
fn empty_scene_draws_the_background() {
    let g = gpu();
    let mut s = scene("[canvas]\nwidth = 20\nheight = 10\nbackground = \"#336699\"\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n");
    s.curves.clear();
    for msaa in [1, 4] {
        let o = RenderOptions {
            msaa,
            ..RenderOptions::default()
        };
        let img = g.renderer.render(&s, &o).unwrap();
        assert!(
            img.pixels().all(|p| p.0 == [0x33, 0x66, 0x99, 255]),
            "msaa {msaa}"
        );
    }
}

const DASHED: &str = r##"
[canvas]
width = 320
height = 240
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }

[[curve]]
kind = "cubic"
points = [[1, 1], [2, 5], [6, 5], [7, 1]]
width = 4.0
dash = [14, 7]

[[curve]]
kind = "catmull-rom"
points = [[0.5, 5.5], [3, 4], [5, 5.5], [7.5, 4]]
alpha = 0.5
width = 3.0
dash = [20, 6, 3, 6]
dash_offset = 9
"##;

/// The same dashed scene by tiny-skia: each curve as a dense polyline in pixels (2048
/// samples, so its length is the arc length to ~1e-6), dashed by tiny-skia's StrokeDash.
fn tiny_skia_dashed(s: &Scene, extra_offset: f32) -> RgbaImage {
    let (w, h) = (s.canvas.width, s.canvas.height);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    let m = ortho_vk(&s.canvas.view);
    for c in &s.curves {
        let mut pb = tiny_skia::PathBuilder::new();
        for (i, (_, e)) in evaluate_samples(&c.curve, 2048).enumerate() {
            let clip = m * e.p;
            let x = (clip.x / clip.w * 0.5 + 0.5) * w as f32;
            let y = (clip.y / clip.w * 0.5 + 0.5) * h as f32;
            if i == 0 {
                pb.move_to(x, y);
            } else {
                pb.line_to(x, y);
            }
        }
        let path = pb.finish().expect("path");
        let mut paint = tiny_skia::Paint::default();
        paint.set_color_rgba8(0, 0, 0, 255);
        paint.anti_alias = true;
        let stroke = tiny_skia::Stroke {
            width: c.width,
            line_cap: tiny_skia::LineCap::Round,
            line_join: tiny_skia::LineJoin::Round,
            dash: tiny_skia::StrokeDash::new(c.dash.clone(), c.dash_offset + extra_offset),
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
    RgbaImage::from_raw(w, h, pixmap.data().to_vec()).unwrap()
}

/// Dashes laid along arc length cover the pixels tiny-skia's dashes of the same curves do,
/// within 1 px both ways, on both rasterizers and both eval stages; the same pattern shifted
/// by 5 px along the curve fails (negative control).
#[test]
fn dashes_match_tiny_skia() {
    let g = gpu();
    let s = scene(DASHED);
    let reference = tiny_skia_dashed(&s, 0.0);
    assert_matches_tiny_skia(&g, "dashes", &s, &reference, 1500);
    let img = g.renderer.render(&s, &RenderOptions::default()).unwrap();
    let m = mismatches(&img, &tiny_skia_dashed(&s, 5.0));
    assert!(
        m.0 > 0 && m.1 > 0,
        "a pattern shifted by 5 px must not match: {m:?}"
    );
}

/// A scene that overflows every chunk limit forced below: curves of many sample counts,
/// translucent and opaque, dashed, with a control polygon, over a canvas of several bands.
const CHUNKY: &str = r##"
[canvas]
width = 300
height = 200
view = { left = 0.0, right = 30.0, bottom = 0.0, top = 20.0 }
samples = 300

[[curve]]
kind = "cubic"
points = [[1, 2], [34, 22], [-4, 22], [29, 2]]
color = "#ff000080"
width = 9.0

[[curve]]
kind = "catmull-rom"
points = [[2, 10], [8, 18], [14, 3], [20, 17], [27, 6]]
color = "#0040ffc0"
width = 3.0
dash = [4, 2]
show_control = true

[[curve]]
kind = "bezier-spline"
points = [[1, 18], [10, 1], [20, 19], [29, 1], [20, 10], [10, 10], [3, 3]]
color = "#10a010"
width = 1.5
samples = 2000
"##;

/// Chunked renders equal the unchunked one bit for bit: evaluation in runs of whole curves
/// through their own binding ranges, rasterization in bands of tile rows (tiles), and
/// depth-tested quads (MSAA 4, and the vertex stage) with the evaluation chunked. Negative
/// control: the chunked tiles render differs from one of a slightly shifted scene, so the
/// equality is not vacuous.
#[test]
fn chunked_renders_equal_unchunked() {
    let g = gpu();
    let s = scene(CHUNKY);
    let mut chunked = vkcurves::Renderer::new(g.ctx).unwrap();
    // 100 samples an evaluation range, 700 entries and 2 tile rows of pixels a band.
    chunked.set_chunk_limits(100, 700, 2 * 8 * 300 * 4);
    for o in crate::common::three_paths() {
        let (msaa, eval_stage) = (o.msaa, o.eval_stage);
        let whole = g.renderer.render(&s, &o).unwrap();
        let parts = chunked.render(&s, &o).unwrap();
        assert!(
            whole == parts,
            "msaa {msaa} {eval_stage:?}: chunked differs"
        );
    }
    let shifted = scene(&CHUNKY.replace("[1, 2], [34, 22]", "[1, 2.1], [34, 22]"));
    let o = RenderOptions::default();
    assert!(chunked.render(&shifted, &o).unwrap() != g.renderer.render(&s, &o).unwrap());
}

/// More pieces than one depth pass holds (65,534): the quad path clears depth between
/// passes, so piece 65,534 (the second pass's first, at the same depth as piece 0) still
/// draws over piece 65,533 (the first pass's nearest); without the clear its depth test
/// would fail there. The tile rasterizer draws the same order.
#[test]
fn pieces_beyond_one_depth_pass_keep_their_order() {
    let g = gpu();
    let mut text = String::from("[canvas]\nwidth = 64\nheight = 64\nview = { left = 0.0, right = 64.0, bottom = 0.0, top = 64.0 }\nsamples = 2\n");
    let n = 65_540;
    for i in 0..n {
        let (color, y) = match i {
            65_533 => ("#ff0000", 32.0),
            65_534 => ("#00ff00", 32.0),
            _ => ("#0000ff", 2.0 + (i % 10) as f32),
        };
        text += &format!("[[curve]]\nkind = \"line\"\npoints = [[8, {y}], [56, {y}]]\ncolor = \"{color}\"\nwidth = 4\n");
    }
    let s = scene(&text);
    for msaa in [1, 4] {
        let o = RenderOptions {
            msaa,
            ..RenderOptions::default()
        };
        let img = g.renderer.render(&s, &o).unwrap();
        assert_eq!(img.get_pixel(32, 31).0, [0, 255, 0, 255], "msaa {msaa}");
    }
}
