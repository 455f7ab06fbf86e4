//! The commands that make curves: `split`, `offset`, `fit`, and `render -o OUT.svg`, through
//! the binary. Every scene they write is valid input to `render`, `check` and `eval`.

use crate::cli::{stderr, stdout, vkcurves};
use std::path::{Path, PathBuf};
use vkcurves::cpu::curve::CurveF64;
use vkcurves::Scene;

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("making");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run_ok(args: &[&str]) -> String {
    let o = vkcurves(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    assert!(
        !stderr(&o).contains("validation"),
        "{args:?}: {}",
        stderr(&o)
    );
    stdout(&o)
}

/// `render` (to a PNG), `check` and `eval` (both backends) all accept the scene.
pub(crate) fn assert_valid_input(scene: &Path) {
    let s = scene.to_str().unwrap();
    let png = scene.with_extension("png");
    run_ok(&["render", s, "-o", png.to_str().unwrap()]);
    assert!(std::fs::metadata(&png).unwrap().len() > 0);
    run_ok(&["check", s]);
    run_ok(&["check", s, "--json"]);
    let gpu = run_ok(&["eval", s, "--samples", "9"]);
    let cpu = run_ok(&["eval", s, "--samples", "9", "--backend", "cpu"]);
    assert_eq!(gpu.lines().count(), cpu.lines().count());
    assert!(gpu.lines().count() > 1);
}

/// The largest difference between curve `c` of `scene` at global t and `f(t)`, over a grid.
fn worst_on(scene: &Scene, c: usize, f: impl Fn(f64) -> glam::DVec4) -> f64 {
    let curve = CurveF64::new(&scene.curves[c].curve);
    (0..=200)
        .map(|i| {
            let t = f64::from(i) / 200.0;
            let a = curve.evaluate(t).p;
            let b = f(t);
            (a.truncate() / a.w - b.truncate() / b.w)
                .abs()
                .max_element()
        })
        .fold(0.0, f64::max)
}

/// `split` cuts the book's spline and the all-kinds Hermite spline: the pieces stand where
/// the curve stood and trace it (against the original's own evaluation, within f32
/// rounding), the other curves and the canvas are the input's; bad cuts are one line with
/// nothing written.
#[test]
fn split_writes_the_pieces_in_place() {
    let out = tmp("split-spline.toml");
    let _ = std::fs::remove_file(&out);
    run_ok(&[
        "split",
        "scenes/fig-4-16-spline.toml",
        "--at",
        "0.25,0.5",
        "-o",
        out.to_str().unwrap(),
    ]);
    let original = Scene::load(Path::new("scenes/fig-4-16-spline.toml")).unwrap();
    let cut = Scene::load(&out).unwrap();
    assert_eq!(cut.canvas, original.canvas);
    assert_eq!(cut.curves.len(), 3);
    let whole = CurveF64::new(&original.curves[0].curve);
    // Piece 0 spans [0, 0.25] (parts of segment 0), piece 1 [0.25, 0.5], piece 2 [0.5, 1];
    // piece 2 has a partial segment 1 and all of segment 2: u in [0, 1/2] maps to [0.5, 2/3].
    let maps: [&dyn Fn(f64) -> f64; 3] = [
        &|u| 0.25 * u,
        &|u| {
            if u <= 0.5 {
                0.25 + u * (1.0 / 3.0 - 0.25) * 2.0
            } else {
                1.0 / 3.0 + (u - 0.5) * (0.5 - 1.0 / 3.0) * 2.0
            }
        },
        &|u| {
            if u <= 0.5 {
                0.5 + u * (2.0 / 3.0 - 0.5) * 2.0
            } else {
                2.0 / 3.0 + (u - 0.5) * (2.0 / 3.0)
            }
        },
    ];
    for (c, map) in maps.iter().enumerate() {
        let err = worst_on(&cut, c, |u| whole.evaluate(map(u)).p);
        assert!(err < 1e-5, "piece {c}: {err:e}");
        assert_eq!(cut.curves[c].color, original.curves[0].color);
        assert!(cut.curves[c].show_control);
    }
    // Negative control: piece 2 read with the linear map of its ends is off.
    let linear = worst_on(&cut, 2, |u| whole.evaluate(0.5 + 0.5 * u).p);
    assert!(linear > 1e-2, "{linear}");
    assert_valid_input(&out);

    // The Hermite spline of all-kinds (curve 5), cut inside its first segment.
    let out = tmp("split-hermite.toml");
    run_ok(&[
        "split",
        "scenes/all-kinds.toml",
        "--curve",
        "5",
        "--at",
        "0.2",
        "-o",
        out.to_str().unwrap(),
    ]);
    let original = Scene::load(Path::new("scenes/all-kinds.toml")).unwrap();
    let cut = Scene::load(&out).unwrap();
    assert_eq!(cut.curves.len(), 7);
    assert_eq!(&cut.curves[..5], &original.curves[..5]);
    assert_eq!(cut.curves[5].curve.kind(), vkcurves::CurveKind::Hermite);
    assert_eq!(
        cut.curves[6].curve.kind(),
        vkcurves::CurveKind::BezierSpline
    );
    let whole = CurveF64::new(&original.curves[5].curve);
    assert!(worst_on(&cut, 5, |u| whole.evaluate(0.2 * u).p) < 1e-5);
    assert_valid_input(&out);

    for (at, says) in [
        ("0.5,0.25", "must rise"),
        ("1", "strictly between 0 and 1"),
        ("x", "invalid value"),
    ] {
        let bad = tmp("split-bad.toml");
        let _ = std::fs::remove_file(&bad);
        let o = vkcurves(&[
            "split",
            "scenes/fig-4-16-spline.toml",
            "--at",
            at,
            "-o",
            bad.to_str().unwrap(),
        ]);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(says), "{at}: {}", stderr(&o));
        assert!(!bad.exists(), "nothing written for {at}");
    }
    let o = vkcurves(&[
        "split",
        "scenes/fig-4-16-spline.toml",
        "--curve",
        "3",
        "--at",
        "0.5",
        "-o",
        tmp("x.toml").to_str().unwrap(),
    ]);
    assert!(stderr(&o).contains("--curve 3"), "{}", stderr(&o));
}
