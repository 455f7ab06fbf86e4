//! Golden-image regression tests: the suite `tests/golden` (one `NAME.toml` per case, its
//! `[test]` table and `tests/golden/vkcurves-test.toml` holding the settings), run through
//! the same runner as `vkcurves test tests/golden`, with the shared Context.
//!
//! * `cargo run --release -- test tests/golden --bless --filter==NAME` writes a missing or
//!   failing reference (and records the driver in its `vkcurves-driver` text chunk). Nothing
//!   else ever writes them: a missing reference fails with that command.
//! * On failure, `target/golden/NAME-{expected,actual,diff}.png` are written and their paths
//!   printed with the metric.

use crate::common::gpu;
use image::RgbaImage;
use std::path::{Path, PathBuf};
use vkcurves::compare::compare;
use vkcurves::io::read_png;
use vkcurves::suite::{self, Case, Outcome};
use vkcurves::Scene;
use vkcurves::{RenderOptions, Renderer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The one list of cases: the files under tests/golden.
fn cases() -> Vec<Case> {
    suite::discover(&root().join("tests/golden"), None)
        .unwrap()
        .cases
}

fn load_scene(case: &Case) -> Scene {
    Scene::load(&case.scene_file).unwrap()
}

fn render(renderer: &Renderer<'_>, scene: &Scene, options: &RenderOptions) -> RgbaImage {
    renderer.render(scene, options).unwrap()
}

/// Every case matches its reference.
#[test]
fn golden_images_match() {
    let g = gpu();
    let dir = root().join("tests/golden");
    let suite = suite::discover(&dir, None).unwrap();
    assert!(suite.cases.len() >= 22, "{} cases", suite.cases.len());
    let options = suite::RunOptions {
        metric: suite::Metric::Tolerance,
        bless: false,
        jobs: 2,
        out_dir: root().join("target/golden"),
    };
    let results = suite::run(g.ctx, &g.renderer, &suite, &options, &|r| {
        println!("{}", r.line())
    });
    let failures: Vec<String> = results
        .iter()
        .filter(|r| !matches!(r.outcome, Outcome::Pass))
        .map(|r| r.line())
        .collect();
    assert!(
        failures.is_empty(),
        "{} golden case(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The reference of a case, from disk.
fn reference_for(case: &Case) -> RgbaImage {
    read_png(&case.reference)
        .unwrap_or_else(|e| panic!("{e}: bless it with `vkcurves test tests/golden --bless`"))
        .0
}

/// Regressions produced through the real pipeline fail the comparison: a 1-pixel shift of
/// the view, a wrong color, a 1 px wider stroke, and the book's fract(t) spline bug. Also
/// prints what `--metric flip` reports on each (the README's table), and checks that a
/// re-render is 0 under both metrics.
#[test]
fn negative_controls() {
    let g = gpu();
    let all = cases();
    let case = |name: &str| all.iter().find(|c| c.name == name).unwrap();
    let mut checked = 0;
    let mut flip_caught = 0;
    let mut expect_mismatch_with = |renderer: &vkcurves::Renderer<'_>,
                                    what: &str,
                                    c: &Case,
                                    scene: &Scene,
                                    options: &RenderOptions| {
        let expected = reference_for(c);
        let actual = render(renderer, scene, options);
        let r = compare(&expected, &actual, c.settings.threshold).unwrap();
        let pct = 100.0 * r.differing as f64 / f64::from(r.width * r.height);
        let (flip, _) = suite::flip::mean_error(&expected, &actual).unwrap();
        println!(
            "{what} on {}: {r} ({pct:.2}% differ); FLIP mean {flip:.5}",
            c.name
        );
        assert!(!r.matches(), "{what} on {} was not caught: {r}", c.name);
        let fails = |mean: f32| mean > c.settings.flip_threshold;
        flip_caught += usize::from(fails(flip));
        checked += 1;
    };
    for name in [
        "fig-4-15-cubic",
        "kind-hermite",
        "widths",
        "widths-msaa4",
        "orientation",
    ] {
        let c = case(name);
        let mut s = load_scene(c);
        let px = (s.canvas.view.right - s.canvas.view.left) / s.canvas.width as f32;
        s.canvas.view.left -= px;
        s.canvas.view.right -= px;
        let mut expect_mismatch = |what: &str, c: &Case, scene: &Scene, options: &RenderOptions| {
            expect_mismatch_with(&g.renderer, what, c, scene, options)
        };
        expect_mismatch("1 px shift", c, &s, &c.settings.render_options());

        let mut s = load_scene(c);
        for curve in &mut s.curves {
            curve.width += 1.0;
        }
        expect_mismatch("1 px wider stroke", c, &s, &c.settings.render_options());

        let mut s = load_scene(c);
        // A plausible color bug: 10% off in one channel (e.g. a lost sRGB step would be more).
        let green = &mut s.curves[0].color[1];
        *green = if *green > 0.9 {
            *green - 0.1
        } else {
            *green + 0.1
        };
        expect_mismatch("wrong color", c, &s, &c.settings.render_options());
    }
    for name in [
        "fig-4-16-spline",
        "kind-bezier-spline",
        "kind-hermite",
        "hermite",
        "kind-catmull-rom",
        "kind-bspline",
        "kind-path",
    ] {
        let c = case(name);
        expect_mismatch_with(
            &g.renderer_book_bug,
            "book's fract(t) bug",
            c,
            &load_scene(c),
            &c.settings.render_options(),
        );
    }
    assert_eq!(checked, 22);
    println!("FLIP at the default threshold catches {flip_caught} of {checked}");
    // Not a regression, for scale: the same scene through the other rasterizer (analytic
    // coverage vs MSAA 4), as references made by another renderer would differ.
    let (a, b) = (
        reference_for(case("widths")),
        reference_for(case("widths-msaa4")),
    );
    let r = compare(&a, &b, case("widths").settings.threshold).unwrap();
    let pct = 100.0 * r.differing as f64 / f64::from(r.width * r.height);
    let flip = suite::flip::mean_error(&a, &b).unwrap().0;
    println!("analytic vs MSAA 4 on widths: {r} ({pct:.2}% differ); FLIP mean {flip:.5}");
    // Both metrics see no difference in a re-render (the control for the controls).
    let c = case("kind-hermite");
    let expected = reference_for(c);
    let again = render(&g.renderer, &load_scene(c), &c.settings.render_options());
    assert_eq!(suite::flip::mean_error(&expected, &again).unwrap().0, 0.0);
    assert!(compare(&expected, &again, c.settings.threshold)
        .unwrap()
        .matches());
}

/// Every case's reference exists, none is orphaned, and they stay small.
#[test]
fn references_are_complete_and_small() {
    let dir = root().join("tests/golden");
    let mut want: Vec<PathBuf> = cases().into_iter().map(|c| c.reference).collect();
    want.sort();
    let mut on_disk: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    on_disk.sort();
    assert_eq!(on_disk, want, "references and cases differ");
    for path in want {
        let size = std::fs::metadata(&path).unwrap().len();
        // Analytic anti-aliasing has 256 levels per edge, so references are larger than
        // MSAA 4 ones (5 levels); 40 KiB still keeps the suite small (the largest, all-kinds
        // at 800x600 with its nine curves, is 36 KB).
        assert!(size < 40 * 1024, "{} is {size} bytes", path.display());
    }
}
