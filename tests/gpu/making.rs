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
    // The pieces stand where the Hermite stood; the other curves are copied around them.
    assert_eq!(cut.curves.len(), original.curves.len() + 1);
    assert_eq!(&cut.curves[..5], &original.curves[..5]);
    assert_eq!(&cut.curves[7..], &original.curves[6..]);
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

/// `offset` of the book's cubic at 0.5 draws as a parallel curve: every point of the output
/// is 0.5 from the cubic (its nearest point, `analysis::nearest`) within the tolerance (0.1
/// px = 0.002 world units); the offset at 1.0 is not. All-kinds' offsets are valid scenes.
#[test]
fn offset_draws_a_parallel_curve() {
    let out = tmp("offset-cubic.toml");
    let said = run_ok(&[
        "offset",
        "scenes/fig-4-15-cubic.toml",
        "--distance",
        "0.5",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(said.starts_with("curve 0: "), "{said}");
    let original = Scene::load(Path::new("scenes/fig-4-15-cubic.toml")).unwrap();
    let offset = Scene::load(&out).unwrap();
    assert_eq!(offset.canvas, original.canvas);
    assert_eq!(offset.curves.len(), 1);
    assert_eq!(offset.curves[0].curve.kind(), vkcurves::CurveKind::Path);
    assert_eq!(offset.curves[0].color, original.curves[0].color);
    let cubic = &original.curves[0].curve;
    let distances = |scene: &Scene| -> (f64, f64) {
        let c = CurveF64::new(&scene.curves[0].curve);
        (0..=2000)
            .map(|i| {
                let p = c.evaluate(f64::from(i) / 2000.0).p;
                vkcurves::analysis::nearest(cubic, glam::DVec2::new(p.x, p.y)).distance
            })
            .fold((f64::INFINITY, 0.0), |(lo, hi), d| (lo.min(d), hi.max(d)))
    };
    let (lo, hi) = distances(&offset);
    println!("offset 0.5 of fig-4-15: distances {lo} to {hi}");
    let tolerance = 0.1 * 8.0 / 400.0;
    assert!(lo >= 0.5 - tolerance && hi <= 0.5 + tolerance, "{lo} {hi}");
    assert_valid_input(&out);
    let far = tmp("offset-far.toml");
    run_ok(&[
        "offset",
        "scenes/fig-4-15-cubic.toml",
        "--distance",
        "1.0",
        "-o",
        far.to_str().unwrap(),
    ]);
    let (lo, _) = distances(&Scene::load(&far).unwrap());
    assert!(
        lo > 0.5 + tolerance,
        "the offset at 1.0 is not at 0.5: {lo}"
    );

    let all = tmp("offset-all.toml");
    let said = run_ok(&[
        "offset",
        "scenes/all-kinds.toml",
        "--distance",
        "-0.3",
        "-o",
        all.to_str().unwrap(),
    ]);
    let kinds = Scene::load(Path::new("scenes/all-kinds.toml"))
        .unwrap()
        .curves
        .len();
    assert_eq!(said.lines().count(), kinds, "{said}");
    assert_eq!(Scene::load(&all).unwrap().curves.len(), kinds);
    assert_valid_input(&all);
    let one = tmp("offset-one.toml");
    run_ok(&[
        "offset",
        "scenes/all-kinds.toml",
        "--distance",
        "0.3",
        "--curve",
        "4",
        "-o",
        one.to_str().unwrap(),
    ]);
    assert_eq!(Scene::load(&one).unwrap().curves.len(), 1);
    let o = vkcurves(&[
        "offset",
        "scenes/all-kinds.toml",
        "--distance",
        "0.3",
        "--tolerance",
        "0",
        "-o",
        one.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--tolerance above 0"), "{}", stderr(&o));
}

/// Noisy samples of the book's spline (fig. 4.16) as CSV: `fit` returns a scene that
/// `render` draws through the points (each point's pixel inked), `check` reports G1 or
/// better at every weld, and every point is within the tolerance of the curve (brute force).
/// Catmull-Rom, closed and `--points-from` fits are valid scenes too.
#[test]
fn fit_goes_through_noisy_samples_of_the_books_spline() {
    let book = Scene::load(Path::new("scenes/fig-4-16-spline.toml")).unwrap();
    let c = CurveF64::new(&book.curves[0].curve);
    let mut rng = vkcurves::cpu::testing::Rng::new(16);
    let mut csv = String::from("x,y\n");
    let mut points = Vec::new();
    for i in 0..=600 {
        let p = c.evaluate(f64::from(i) / 600.0).p;
        // Noise up to 0.02 world units (the default tolerance is 0.5% of the diagonal, ~0.05).
        let q = glam::DVec2::new(p.x + rng.range(-0.02, 0.02), p.y + rng.range(-0.02, 0.02));
        csv += &format!("{},{}\n", q.x, q.y);
        points.push(q);
    }
    let input = tmp("book-noisy.csv");
    std::fs::write(&input, csv).unwrap();
    let out = tmp("book-fit.toml");
    let said = run_ok(&["fit", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    println!("fit: {said}");
    assert!(said.contains("601 points"), "{said}");
    let fitted = Scene::load(&out).unwrap();
    assert_eq!(fitted.curves.len(), 1);
    assert_eq!(
        fitted.curves[0].curve.kind(),
        vkcurves::CurveKind::BezierSpline
    );
    // check: G1 or better at every weld.
    let json: serde_json::Value =
        serde_json::from_str(&run_ok(&["check", out.to_str().unwrap(), "--json"])).unwrap();
    let welds = json["curves"][0]["welds"].as_array().unwrap();
    assert!(!welds.is_empty());
    for w in welds {
        let c = w["continuity"].as_str().unwrap();
        assert!(["G1", "C1", "G2", "C2"].contains(&c), "a weld is {c}: {w}");
    }
    // Every point within the tolerance, by dense sampling of the written curve.
    let diag = {
        let (lo, hi) = points.iter().fold(
            (glam::DVec2::INFINITY, glam::DVec2::NEG_INFINITY),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        (hi - lo).length()
    };
    let tolerance = 0.005 * diag;
    let f = CurveF64::new(&fitted.curves[0].curve);
    let dense: Vec<glam::DVec2> = (0..=200_000)
        .map(|i| {
            let p = f.evaluate(f64::from(i) / 200_000.0).p;
            glam::DVec2::new(p.x, p.y)
        })
        .collect();
    let far = vkcurves::testing::geometry::directed(&points, &dense, 2.0 * tolerance);
    assert!(far <= tolerance * 1.01, "{far} > {tolerance}");
    // render draws through the points: within the tolerance (in pixels) and a pixel of each
    // point's pixel, the stroke is inked.
    assert_valid_input(&out);
    let png = image::open(out.with_extension("png")).unwrap().to_rgba8();
    let v = &fitted.canvas.view;
    let (w, h) = (fitted.canvas.width as f64, fitted.canvas.height as f64);
    let px_per_unit = w / f64::from(v.right - v.left);
    let reach = (tolerance * px_per_unit).ceil() as i64 + 1;
    let mut missed = 0;
    for p in &points {
        let x = (p.x - f64::from(v.left)) * px_per_unit;
        let y = (f64::from(v.top) - p.y) * px_per_unit;
        let inked = (-reach..=reach).any(|dx| {
            (-reach..=reach).any(|dy| {
                let px = (x as i64 + dx).clamp(0, w as i64 - 1);
                let py = (y as i64 + dy).clamp(0, h as i64 - 1);
                png.get_pixel(px as u32, py as u32).0[0] < 128
            })
        });
        missed += usize::from(!inked);
    }
    // The negative control: points moved by 3 tolerances are off the stroke.
    let mut off = 0;
    for p in &points {
        let x = (p.x - f64::from(v.left)) * px_per_unit;
        let y = (f64::from(v.top) - p.y - 3.0 * tolerance) * px_per_unit;
        let inked = (-reach..=reach).any(|dx| {
            (-reach..=reach).any(|dy| {
                let px = (x as i64 + dx).clamp(0, w as i64 - 1);
                let py = (y as i64 + dy).clamp(0, h as i64 - 1);
                png.get_pixel(px as u32, py as u32).0[0] < 128
            })
        });
        off += usize::from(!inked);
    }
    assert!(
        off > 100,
        "points 3 tolerances off still on the stroke: {off} missed"
    );
    assert_eq!(missed, 0, "points not on the drawn curve");

    let cr = tmp("book-fit-cr.toml");
    run_ok(&[
        "fit",
        input.to_str().unwrap(),
        "--kind",
        "catmull-rom",
        "-o",
        cr.to_str().unwrap(),
    ]);
    assert_eq!(
        Scene::load(&cr).unwrap().curves[0].curve.kind(),
        vkcurves::CurveKind::CatmullRom
    );
    assert_valid_input(&cr);
    let closed = tmp("book-fit-closed.toml");
    run_ok(&[
        "fit",
        input.to_str().unwrap(),
        "--closed",
        "-o",
        closed.to_str().unwrap(),
    ]);
    let pts = Scene::load(&closed).unwrap().curves[0]
        .curve
        .points()
        .to_vec();
    assert_eq!(pts[0], *pts.last().unwrap());
    assert_valid_input(&closed);
    let from = tmp("book-refit.toml");
    let said = run_ok(&[
        "fit",
        "--points-from",
        "scenes/fig-4-16-spline.toml",
        "--tolerance",
        "0.01",
        "-o",
        from.to_str().unwrap(),
    ]);
    println!("refit: {said}");
    let refit = Scene::load(&from).unwrap();
    assert_eq!(refit.canvas, book.canvas);
    assert!(refit.curves[0].curve.segments() <= 6, "{said}");
    assert_valid_input(&from);

    let bad = tmp("bad.csv");
    std::fs::write(&bad, "x,y\n1,2\n3,oops\n").unwrap();
    let o = vkcurves(&[
        "fit",
        bad.to_str().unwrap(),
        "-o",
        tmp("bad-fit.toml").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("bad.csv:3: expected two numbers"),
        "{}",
        stderr(&o)
    );
    assert!(!tmp("bad-fit.toml").exists());
}
