//! Golden-image regression tests: every example scene and the dedicated cases under
//! `tests/golden/scenes/`, rendered in this process with the shared Context and compared with
//! the references in `tests/golden/` (see `vkcurves::compare` for the metric).
//!
//! * `VKCURVES_BLESS=1 cargo test --test gpu golden` rewrites the references (and records the
//!   driver in each PNG's `vkcurves-driver` text chunk). Nothing else ever writes them: a
//!   missing reference fails with instructions.
//! * On failure, `target/golden/NAME-{expected,actual,diff}.png` are written and their paths
//!   printed with the metric.

use crate::common::gpu;
use image::RgbaImage;
use std::path::{Path, PathBuf};
use vkcurves::compare::{compare, diff_image, Budget, Threshold};
use vkcurves::png_io::{read_png, write_png_atomic, PngCompression};
use vkcurves::render::{RenderOptions, Renderer};
use vkcurves::scene::Scene;
use vkcurves::shaders::Variant;

const DRIVER_KEY: &str = "vkcurves-driver";

/// One golden case: a scene, how to render it, and when a render matches its reference.
struct Case {
    name: &'static str,
    /// Scene path relative to the crate root.
    scene: &'static str,
    options: RenderOptions,
    threshold: Threshold,
    /// Why this threshold (see `thresholds` below for the measurements).
    why: &'static str,
}

/// Thresholds, from measurement (`negative_controls` prints these numbers): on lavapipe a
/// re-render differs from its reference in 0 pixels. The regressions we guard against change
/// far more pixels by more than 2/255 (see the README's golden section for the measured
/// shares). A driver whose FMA-contracted evaluation moves edges by a fraction of a pixel
/// changes analytic coverage by a level or two, or flips an MSAA sample on some edge pixels.
/// So: tolerance 2 (rounding), budget 0.1% of pixels, well below the smallest regression.
const STANDARD: Threshold = Threshold {
    tolerance: 2,
    budget: Budget::Percent(0.1),
};
const STANDARD_WHY: &str = "lavapipe is deterministic (0 px differ); 0.1% absorbs edge changes \
     of other drivers and is well below the smallest regression measured";

fn msaa4() -> RenderOptions {
    RenderOptions {
        msaa: 4,
        ..RenderOptions::default()
    }
}

fn cases() -> Vec<Case> {
    let case = |name, scene| Case {
        name,
        scene,
        options: RenderOptions::default(),
        threshold: STANDARD,
        why: STANDARD_WHY,
    };
    vec![
        case("all-kinds", "examples/all-kinds.toml"),
        case("fig-4-13-line", "examples/fig-4-13-line.toml"),
        case("fig-4-14-quadratic", "examples/fig-4-14-quadratic.toml"),
        case("fig-4-15-cubic", "examples/fig-4-15-cubic.toml"),
        case("fig-4-16-spline", "examples/fig-4-16-spline.toml"),
        case("hermite", "examples/hermite.toml"),
        Case {
            // Half size keeps the reference small (18 KB at full size).
            options: RenderOptions {
                control_polygon: true,
                scale: 0.5,
                ..RenderOptions::default()
            },
            ..case("all-kinds-control-polygon", "examples/all-kinds.toml")
        },
        case("kind-line", "tests/golden/scenes/kind-line.toml"),
        case("kind-quadratic", "tests/golden/scenes/kind-quadratic.toml"),
        case("kind-cubic", "tests/golden/scenes/kind-cubic.toml"),
        case("kind-quintic", "tests/golden/scenes/kind-quintic.toml"),
        case(
            "kind-bezier-spline",
            "tests/golden/scenes/kind-bezier-spline.toml",
        ),
        case("kind-hermite", "tests/golden/scenes/kind-hermite.toml"),
        case("widths", "tests/golden/scenes/widths.toml"),
        Case {
            options: msaa4(),
            ..case("widths-msaa4", "tests/golden/scenes/widths.toml")
        },
        case("orientation", "tests/golden/scenes/orientation.toml"),
        case("degenerate", "tests/golden/scenes/degenerate.toml"),
        case("points-3d", "tests/golden/scenes/points-3d.toml"),
        case("view-offset", "tests/golden/scenes/view-offset.toml"),
        case("translucent", "tests/golden/scenes/translucent.toml"),
        Case {
            options: RenderOptions {
                scale: 0.5,
                ..msaa4()
            },
            ..case(
                "fig-4-16-spline-half-msaa4",
                "examples/fig-4-16-spline.toml",
            )
        },
        Case {
            // Adaptive sampling: at 16x a fixed count would show facets; auto shows none.
            options: RenderOptions {
                scale: 16.0,
                ..RenderOptions::default()
            },
            ..case("auto-samples-scale-16", "tests/golden/scenes/scale-16.toml")
        },
    ]
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn reference_path(name: &str) -> PathBuf {
    root().join("tests/golden").join(format!("{name}.png"))
}

fn blessing() -> bool {
    std::env::var("VKCURVES_BLESS").is_ok_and(|v| v == "1")
}

fn load_scene(case: &Case) -> Scene {
    Scene::load(&root().join(case.scene)).unwrap()
}

/// The reference image and the driver it was made with, or why there is none.
fn load_reference(path: &Path) -> Result<(RgbaImage, String), String> {
    if !path.exists() {
        return Err(format!(
            "missing reference {}: create it with `VKCURVES_BLESS=1 cargo test --test gpu golden` \
             and review the new PNG before committing it",
            path.display()
        ));
    }
    let (img, text) = read_png(path).map_err(|e| e.to_string())?;
    let driver = text
        .into_iter()
        .find(|(k, _)| k == DRIVER_KEY)
        .map(|(_, v)| v)
        .unwrap_or_else(|| "(not recorded)".into());
    Ok((img, driver))
}

fn render(renderer: &Renderer<'_>, scene: &Scene, options: &RenderOptions) -> RgbaImage {
    renderer.render(scene, options).unwrap()
}

/// Writes expected, actual and diff images under target/golden and returns a report line.
fn report_failure(name: &str, expected: &RgbaImage, actual: &RgbaImage, tolerance: u8) -> String {
    let dir = root().join("target/golden");
    std::fs::create_dir_all(&dir).unwrap();
    let paths: Vec<PathBuf> = ["expected", "actual", "diff"]
        .iter()
        .map(|k| dir.join(format!("{name}-{k}.png")))
        .collect();
    expected.save(&paths[0]).unwrap();
    actual.save(&paths[1]).unwrap();
    diff_image(expected, actual, tolerance)
        .save(&paths[2])
        .unwrap();
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Every case matches its reference (or, with VKCURVES_BLESS=1, becomes it).
#[test]
fn golden_images_match() {
    let g = gpu();
    let driver = g.ctx.info().driver_description();
    let cases = cases();
    let mut failures = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let scene = load_scene(case);
        let actual = render(&g.renderer, &scene, &case.options);
        let path = reference_path(case.name);
        if blessing() {
            write_png_atomic(
                &path,
                &actual,
                &[(DRIVER_KEY, &driver)],
                PngCompression::High,
            )
            .unwrap();
            let size = std::fs::metadata(&path).unwrap().len();
            println!(
                "[{}/{}] blessed {} ({size} bytes)",
                i + 1,
                cases.len(),
                path.display()
            );
            continue;
        }
        let (expected, made_with) = match load_reference(&path) {
            Ok(r) => r,
            Err(e) => {
                failures.push(e);
                continue;
            }
        };
        let c = match compare(&expected, &actual, case.threshold) {
            Ok(c) => c,
            Err(e) => {
                failures.push(format!("{}: {e}", case.name));
                continue;
            }
        };
        println!("[{}/{}] {}: {c}", i + 1, cases.len(), case.name);
        if !c.matches() {
            let files = report_failure(case.name, &expected, &actual, case.threshold.tolerance);
            let mut line = format!("{}: {c} (threshold: {}); see {files}", case.name, case.why);
            if made_with != driver {
                line += &format!(
                    "; the reference was made with {made_with:?}, this run uses {driver:?}: \
                     the difference may be the driver's"
                );
            }
            failures.push(line);
        }
    }
    assert!(
        failures.is_empty(),
        "{} golden case(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The reference of `name`: from disk, or freshly rendered while blessing.
fn reference_for(renderer: &Renderer<'_>, case: &Case) -> RgbaImage {
    if blessing() {
        return render(renderer, &load_scene(case), &case.options);
    }
    load_reference(&reference_path(case.name))
        .unwrap_or_else(|e| panic!("{e}"))
        .0
}

/// Regressions produced through the real pipeline fail the comparison: a 1-pixel shift of
/// the view, a wrong color, a 1 px wider stroke, and the book's fract(t) spline bug.
#[test]
fn negative_controls() {
    let g = gpu();
    let all = cases();
    let case = |name: &str| all.iter().find(|c| c.name == name).unwrap();
    let mut checked = 0;
    let mut expect_mismatch = |what: &str, c: &Case, scene: &Scene, options: &RenderOptions| {
        let expected = reference_for(&g.renderer, c);
        let actual = render(&g.renderer, scene, options);
        let r = compare(&expected, &actual, c.threshold).unwrap();
        let pct = 100.0 * r.differing as f64 / f64::from(r.width * r.height);
        println!("{what} on {}: {r} ({pct:.2}% differ)", c.name);
        assert!(!r.matches(), "{what} on {} was not caught: {r}", c.name);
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
        expect_mismatch("1 px shift", c, &s, &c.options);

        let mut s = load_scene(c);
        for curve in &mut s.curves {
            curve.width += 1.0;
        }
        expect_mismatch("1 px wider stroke", c, &s, &c.options);

        let mut s = load_scene(c);
        // A plausible color bug: 10% off in one channel (e.g. a lost sRGB step would be more).
        let green = &mut s.curves[0].color[1];
        *green = if *green > 0.9 {
            *green - 0.1
        } else {
            *green + 0.1
        };
        expect_mismatch("wrong color", c, &s, &c.options);
    }
    for name in [
        "fig-4-16-spline",
        "kind-bezier-spline",
        "kind-hermite",
        "hermite",
    ] {
        let c = case(name);
        let bug = RenderOptions {
            variant: Variant::BookFractBug,
            ..c.options.clone()
        };
        expect_mismatch("book's fract(t) bug", c, &load_scene(c), &bug);
    }
    assert_eq!(checked, 19);
}

/// A missing reference is an error that says how to create one; nothing is written.
#[test]
fn missing_reference_says_how_to_bless() {
    let path = root().join("tests/golden/no-such-case.png");
    let e = load_reference(&path).unwrap_err();
    assert!(e.contains("VKCURVES_BLESS=1"), "{e}");
    assert!(!path.exists());
}

/// Every case's reference exists, none is orphaned, and they stay small.
#[test]
fn references_are_complete_and_small() {
    if blessing() {
        return;
    }
    let names: Vec<String> = cases().iter().map(|c| format!("{}.png", c.name)).collect();
    let mut on_disk: Vec<String> = std::fs::read_dir(root().join("tests/golden"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    on_disk.sort();
    let mut want = names.clone();
    want.sort();
    assert_eq!(on_disk, want, "references and cases differ");
    for n in names {
        let size = std::fs::metadata(root().join("tests/golden").join(&n))
            .unwrap()
            .len();
        // Analytic anti-aliasing has 256 levels per edge, so references are larger than
        // MSAA 4 ones (5 levels); 32 KiB still keeps the suite small.
        assert!(size < 32 * 1024, "{n} is {size} bytes");
    }
}
