//! `Scene::to_svg` (and `render -o OUT.svg`) against the renderer: the SVG, parsed back by
//! usvg and rendered by resvg, covers the pixels `Renderer::render` does within 1 px both
//! ways (the coverage measure of the tiny-skia tests), and has the scene's colors inside the
//! strokes.

use crate::common::gpu;
use crate::render::mismatches;
use image::RgbaImage;
use resvg::tiny_skia;
use vkcurves::{RenderOptions, Scene};

/// The SVG rendered by resvg over white, `shift` pixels moved (a negative control), with
/// straight alpha as our PNGs have it.
fn resvg_render(svg: &str, shift: (f32, f32)) -> RgbaImage {
    let tree = resvg::usvg::Tree::from_str(svg, &resvg::usvg::Options::default())
        .expect("usvg parses the export");
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(
        &tree,
        tiny_skia::Transform::from_translate(shift.0, shift.1),
        &mut pixmap.as_mut(),
    );
    let data = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue(), c.alpha()]
        })
        .collect();
    RgbaImage::from_raw(size.width(), size.height(), data).unwrap()
}

/// The scene with opaque black strokes on white: ink is coverage, as in the tiny-skia tests.
fn black(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.canvas.background = [1.0; 4];
    for c in &mut s.curves {
        c.color = [0.0, 0.0, 0.0, 1.0];
    }
    s
}

/// The colors a scene's curves have where they fully cover a pixel: each composited over
/// the background (straight alpha, as the PNG holds it).
fn stroke_colors(scene: &Scene) -> Vec<[u8; 4]> {
    let bg = scene.canvas.background;
    scene
        .curves
        .iter()
        .map(|c| {
            let a = c.color[3];
            let out_a = a + bg[3] * (1.0 - a);
            let mut px = [0u8; 4];
            for k in 0..3 {
                let v = (c.color[k] * a + bg[k] * bg[3] * (1.0 - a)) / out_a;
                px[k] = (v * 255.0).round() as u8;
            }
            px[3] = (out_a * 255.0).round() as u8;
            px
        })
        .collect()
}

/// Of our pixels that have a curve's full color (within 2 levels per channel), how many
/// have it in `theirs` too (within 3 levels), and how many there are.
fn colors_agree(ours: &RgbaImage, theirs: &RgbaImage, colors: &[[u8; 4]]) -> (usize, usize) {
    let near = |a: [u8; 4], b: [u8; 4], d: u8| (0..4).all(|k| a[k].abs_diff(b[k]) <= d);
    let (mut same, mut total) = (0, 0);
    for (o, t) in ours.pixels().zip(theirs.pixels()) {
        if let Some(c) = colors.iter().find(|c| near(o.0, **c, 2)) {
            total += 1;
            same += usize::from(near(t.0, *c, 3));
        }
    }
    (same, total)
}

/// Every example scene and the golden cases with 3D and homogeneous points, degenerate
/// curves, translucency, an off-origin view and dashes, with and without control polygons
/// (and at --scale 2): coverage within 1 px both ways, and inside strokes and background the
/// same colors within 3 levels (90% of the pixels a curve fully covers).
#[test]
fn svg_export_matches_the_renderer() {
    let g = gpu();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths: Vec<_> = std::fs::read_dir(root.join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    for case in [
        "points-3d",
        "degenerate",
        "translucent",
        "view-offset",
        "widths",
        "orientation",
    ] {
        paths.push(root.join(format!("tests/golden/{case}.toml")));
    }
    for path in &paths {
        let scene = Scene::load(path).unwrap();
        let name = path.file_stem().unwrap().to_str().unwrap();
        for (control_polygon, scale) in [(false, 1.0), (true, 1.0), (true, 2.0)] {
            if scale != 1.0 && name != "all-kinds" {
                continue;
            }
            let o = RenderOptions {
                control_polygon,
                scale,
                ..RenderOptions::default()
            };
            let what = format!("{name} control_polygon={control_polygon} scale={scale}");
            let b = black(&scene);
            let ours = g.renderer.render(&b, &o).unwrap();
            let theirs = resvg_render(&b.to_svg(&o), (0.0, 0.0));
            let (a, t, ink) = mismatches(&ours, &theirs);
            println!("{what}: {ink} inked, {a} ours-only, {t} resvg-only beyond 1 px");
            assert!(ink > 100, "{what}: too little ink");
            if (a, t) != (0, 0) {
                let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
                ours.save(dir.join(format!("svg-{name}-ours.png"))).unwrap();
                theirs
                    .save(dir.join(format!("svg-{name}-resvg.png")))
                    .unwrap();
                panic!("{what}: coverage differs; images in {}", dir.display());
            }
            let ours = g.renderer.render(&scene, &o).unwrap();
            let theirs = resvg_render(&scene.to_svg(&o), (0.0, 0.0));
            let (same, total) = colors_agree(&ours, &theirs, &stroke_colors(&scene));
            println!("{what}: {total} pixels of a curve's full color, {same} the same in resvg's");
            assert!(total > 20, "{what}: too few fully covered pixels ({total})");
            assert!(
                same * 10 >= total * 9,
                "{what}: colors differ ({same} of {total})"
            );
        }
    }
}

/// The measures catch wrong SVGs: one shifted by 2 px, strokes 4 px wider, and a curve's
/// color 10% off.
#[test]
fn wrong_svgs_fail() {
    let g = gpu();
    let scene = Scene::load(std::path::Path::new("scenes/all-kinds.toml")).unwrap();
    let o = RenderOptions::default();
    let b = black(&scene);
    let ours = g.renderer.render(&b, &o).unwrap();
    let shifted = mismatches(&ours, &resvg_render(&b.to_svg(&o), (2.0, 0.0)));
    assert!(
        shifted.0 > 0 && shifted.1 > 0,
        "a 2 px shift must not match: {shifted:?}"
    );
    let mut wide = b.clone();
    for c in &mut wide.curves {
        c.width += 4.0;
    }
    let wider = mismatches(&ours, &resvg_render(&wide.to_svg(&o), (0.0, 0.0)));
    assert!(wider.1 > 0, "4 px wider strokes must not match: {wider:?}");
    let ours = g.renderer.render(&scene, &o).unwrap();
    let mut off = scene.clone();
    off.curves[2].color[0] += 0.1;
    let theirs = resvg_render(&off.to_svg(&o), (0.0, 0.0));
    let colors = stroke_colors(&scene);
    let (same, total) = colors_agree(&ours, &theirs, &colors[2..3]);
    assert!(
        same * 10 < total * 9,
        "a color 10% off must not match: {same} of {total}"
    );
}

/// `render -o OUT.svg` writes what `Scene::to_svg` makes, atomically, and refuses `--at`.
#[test]
fn render_writes_svg() {
    use crate::cli::{stderr, vkcurves};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("all-kinds.svg");
    let o = vkcurves(&[
        "render",
        "scenes/all-kinds.toml",
        "-o",
        out.to_str().unwrap(),
        "--control-polygon",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let scene = Scene::load(std::path::Path::new("scenes/all-kinds.toml")).unwrap();
    let want = scene.to_svg(&RenderOptions {
        control_polygon: true,
        ..RenderOptions::default()
    });
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
    // An XML parser reads it as one svg element of paths.
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    // One path per subpath (the path kind's two make two).
    assert_eq!(
        doc.descendants().filter(|n| n.has_tag_name("path")).count(),
        scene
            .curves
            .iter()
            .map(|c| c.curve.subpath_curves().len())
            .sum::<usize>()
    );
    let bad = dir.path().join("frame.svg");
    let o = vkcurves(&[
        "render",
        "scenes/all-kinds.toml",
        "-o",
        bad.to_str().unwrap(),
        "--at",
        "0.5",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("only a PNG holds"), "{}", stderr(&o));
    assert!(!bad.exists());
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0]]\n").unwrap();
    let o = vkcurves(&[
        "render",
        broken.to_str().unwrap(),
        "-o",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("broken.toml:3:10"), "{}", stderr(&o));
    assert!(!bad.exists(), "nothing written on error");
}

/// Fills in the export (issue 29): `scenes/fills.toml`'s fills (both rules, rings, open curves
/// closed for filling, a translucent one) written as SVG and drawn by resvg match our render
/// in colour within 1 px (tolerance 32/255); the export with the rules swapped does not.
/// (Its strokes are left out here: their coverage is checked in ink by
/// `svg_export_matches_the_renderer`, and tiny-skia draws the 1.5 px outline darker than
/// the analytic coverage, by up to 57/255.)
#[test]
fn svg_export_fills_match_the_renderer_in_colour() {
    use vkcurves::testing::coverage::color_mismatches;
    let g = gpu();
    let root = env!("CARGO_MANIFEST_DIR");
    let mut scene = Scene::load(&std::path::Path::new(root).join("scenes/fills.toml")).unwrap();
    for c in &mut scene.curves {
        c.stroked = false;
    }
    let o = RenderOptions::default();
    let ours = g.renderer.render(&scene, &o).unwrap();
    let svg = scene.to_svg(&o);
    assert!(
        svg.contains("fill-rule=\"evenodd\"") && svg.contains("stroke=\"none\""),
        "{svg}"
    );
    let theirs = resvg_render(&svg, (0.0, 0.0));
    let (a, b, total) = color_mismatches(&ours, &theirs, 32);
    println!("fills.toml: {a} ours-only, {b} resvg-only of {total} pixels in colour");
    if (a, b) != (0, 0) {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
        ours.save(dir.join("svg-fills-ours.png")).unwrap();
        theirs.save(dir.join("svg-fills-resvg.png")).unwrap();
        panic!("fills.toml: images in {}", dir.display());
    }
    let swapped = svg
        .replace("fill-rule=\"evenodd\"", "fill-rule=\"x\"")
        .replace("fill-rule=\"nonzero\"", "fill-rule=\"evenodd\"")
        .replace("fill-rule=\"x\"", "fill-rule=\"nonzero\"");
    let (a, b, _) = color_mismatches(&ours, &resvg_render(&swapped, (0.0, 0.0)), 32);
    println!("rules swapped: {a} / {b} pixels differ");
    assert!(a + b > 500, "the other rules must fail: {a} {b}");
}
