//! `--timings` and [`vkcurves::Timings`]: the stages are named, their wall times fit in the
//! whole, GPU stages carry timestamp times, and timing changes no output. (No speed is
//! asserted: speed belongs in benches/.)

use crate::cli::{stderr, stdout, vkcurves};
use crate::common::gpu;
use std::sync::Arc;
use std::time::{Duration, Instant};
use vkcurves::{EvalOutput, RenderOptions, Scene, Timings};

/// One stage line of a report: name, wall ms (None for "-": GPU only), GPU ms.
#[derive(Debug)]
struct Line {
    name: String,
    wall: Option<f64>,
    gpu: Option<f64>,
}

/// The stage lines of a `--timings` report on stderr (between the header and the footer),
/// and its total in ms.
fn report(stderr: &str) -> (Vec<Line>, f64) {
    let lines: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("timings: "))
        .collect();
    assert!(
        lines.first().is_some_and(|l| l.starts_with("stage")),
        "no header: {stderr}"
    );
    let mut stages = Vec::new();
    let mut total = None;
    for l in &lines[1..] {
        // Names may hold one space ("(outside stages)", "encode (beside)"): the numbers are
        // the last fields.
        let fields: Vec<&str> = l.split_whitespace().collect();
        let number = |s: &str| s.parse::<f64>().ok();
        if fields.first() == Some(&"total") {
            total = number(fields[1]);
            continue;
        }
        if l.starts_with("wall times") || l.starts_with('"') || l.starts_with("a stage") {
            continue;
        }
        if l.starts_with("(outside stages)") {
            stages.push(Line {
                name: "(outside stages)".into(),
                wall: number(fields[2]),
                gpu: None,
            });
            continue;
        }
        // name [ (beside)] wall gpu calls
        let n = fields.len();
        assert!(n >= 4, "odd line {l:?} in {stderr}");
        stages.push(Line {
            name: fields[..n - 3].join(" "),
            wall: number(fields[n - 3]),
            gpu: number(fields[n - 2]),
        });
    }
    (
        stages,
        total.unwrap_or_else(|| panic!("no total: {stderr}")),
    )
}

/// The stage named `name`.
fn find<'a>(stages: &'a [Line], name: &str) -> &'a Line {
    stages
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no stage {name:?} in {stages:?}"))
}

/// A thread's stages and the time outside them make the total (to the report's rounding),
/// and the total fits in the process's wall time as the test measured it.
fn adds_up(stages: &[Line], total: f64, process: Duration) {
    let sum: f64 = stages
        .iter()
        .filter(|s| !s.name.ends_with("(beside)"))
        .filter_map(|s| s.wall)
        .sum();
    let rounding = 0.001 * stages.len() as f64;
    assert!(
        (sum - total).abs() <= rounding,
        "{sum} ms vs total {total} ms: {stages:?}"
    );
    let outside = find(stages, "(outside stages)").wall.unwrap();
    assert!(outside <= total + rounding, "{stages:?}");
    let process = process.as_secs_f64() * 1e3;
    assert!(
        total <= process,
        "total {total} ms > the process's {process} ms"
    );
}

fn run(args: &[&str]) -> (std::process::Output, Duration) {
    let start = Instant::now();
    let o = vkcurves(args);
    let elapsed = start.elapsed();
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    (o, elapsed)
}

/// Whether the GPU stages were timed by timestamp queries (the device's queue has them, as
/// lavapipe's does) or said why not.
fn gpu_clock(err: &str, lavapipe: bool) {
    let timed = err.contains("GPU times from timestamp queries");
    let why_not = err.contains("timestampValidBits = 0");
    assert!(timed || why_not, "{err}");
    if lavapipe {
        assert!(timed, "lavapipe has 64-bit timestamps: {err}");
    }
}

#[test]
fn render_timings_name_the_stages_and_change_no_output() {
    let lavapipe = gpu().ctx.info().is_lavapipe();
    let dir = tempfile::tempdir().unwrap();
    let (plain, timed) = (dir.path().join("plain.png"), dir.path().join("timed.png"));
    let scene = "scenes/dashes.toml";
    let (a, _) = run(&["render", scene, "-o", plain.to_str().unwrap()]);
    let (b, elapsed) = run(&["render", scene, "-o", timed.to_str().unwrap(), "--timings"]);
    assert_eq!(stdout(&a), stdout(&b));
    let (pa, pb) = (
        std::fs::read(&plain).unwrap(),
        std::fs::read(&timed).unwrap(),
    );
    assert!(pa == pb, "--timings changed the PNG");
    // The control: the comparison sees a different render.
    let other = dir.path().join("other.png");
    run(&[
        "render",
        scene,
        "-o",
        other.to_str().unwrap(),
        "--scale",
        "1.5",
    ]);
    assert!(std::fs::read(&other).unwrap() != pa);
    // Without the flag, no report.
    assert!(!stderr(&a).contains("timings:"), "{}", stderr(&a));
    let err = stderr(&b);
    let (stages, total) = report(&err);
    for name in [
        "context", "parse", "sampling", "upload", "eval", "binning", "raster", "readback",
        "encode", "write", "teardown",
    ] {
        find(&stages, name);
    }
    // The two submissions carry GPU time (where the device has timestamps); CPU stages none.
    if lavapipe {
        assert!(find(&stages, "eval").gpu.is_some() && find(&stages, "raster").gpu.is_some());
    }
    assert!(find(&stages, "binning").gpu.is_none() && find(&stages, "parse").gpu.is_none());
    gpu_clock(&err, lavapipe);
    adds_up(&stages, total, elapsed);

    // The quad path (MSAA): one submission, split on the GPU into eval, raster, readback.
    let msaa = dir.path().join("msaa.png");
    let (c, elapsed) = run(&[
        "render",
        scene,
        "-o",
        msaa.to_str().unwrap(),
        "--msaa",
        "4",
        "--timings",
    ]);
    let err = stderr(&c);
    let (stages, total) = report(&err);
    assert!(stages.iter().all(|s| s.name != "binning"), "{stages:?}");
    if lavapipe {
        for name in ["eval", "raster", "readback"] {
            assert!(find(&stages, name).gpu.is_some(), "{name}: {stages:?}");
        }
        // eval's wall time is inside raster's submission.
        assert!(find(&stages, "eval").wall.is_none(), "{stages:?}");
    }
    adds_up(&stages, total, elapsed);

    // An SVG: parse, encode, write (no GPU).
    let svg = dir.path().join("out.svg");
    let (d, elapsed) = run(&["render", scene, "-o", svg.to_str().unwrap(), "--timings"]);
    let err = stderr(&d);
    let (stages, total) = report(&err);
    for name in ["parse", "encode", "write"] {
        find(&stages, name);
    }
    assert!(stages.iter().all(|s| s.name != "context"), "{stages:?}");
    assert!(err.contains("no GPU work was timed"), "{err}");
    adds_up(&stages, total, elapsed);
}

#[test]
fn eval_timings_leave_stdout_byte_identical() {
    let lavapipe = gpu().ctx.info().is_lavapipe();
    for backend in ["gpu", "cpu"] {
        let args = [
            "eval",
            "scenes/all-kinds.toml",
            "--backend",
            backend,
            "--derivatives",
        ];
        let (a, _) = run(&args);
        let timed: Vec<&str> = args.iter().copied().chain(["--timings"]).collect();
        let (b, elapsed) = run(&timed);
        assert!(a.stdout == b.stdout, "{backend}: --timings changed stdout");
        assert!(!a.stdout.is_empty() && !String::from_utf8_lossy(&b.stdout).contains("timings"));
        let err = stderr(&b);
        let (stages, total) = report(&err);
        for name in ["parse", "sampling", "eval", "encode"] {
            find(&stages, name);
        }
        if backend == "gpu" {
            find(&stages, "context");
            find(&stages, "upload");
            gpu_clock(&err, lavapipe);
            if lavapipe {
                assert!(find(&stages, "eval").gpu.is_some(), "{stages:?}");
            }
        } else {
            assert!(find(&stages, "eval").gpu.is_none(), "{stages:?}");
            assert!(err.contains("no GPU work was timed"), "{err}");
        }
        adds_up(&stages, total, elapsed);
    }
    // The control: another request's stdout differs.
    let (c, _) = run(&["eval", "scenes/all-kinds.toml", "--samples", "3"]);
    let (a, _) = run(&["eval", "scenes/all-kinds.toml"]);
    assert!(a.stdout != c.stdout);
}

#[test]
fn animate_and_test_timings() {
    let lavapipe = gpu().ctx.info().is_lavapipe();
    let dir = tempfile::tempdir().unwrap();
    let (plain, timed) = (dir.path().join("a.png"), dir.path().join("b.png"));
    let scene = "scenes/fig-4-15-cubic.toml";
    let common = ["--frames", "6", "--construction"];
    let mut args = vec!["animate", scene, "-o", plain.to_str().unwrap()];
    args.extend(common);
    run(&args);
    let mut args = vec!["animate", scene, "-o", timed.to_str().unwrap(), "--timings"];
    args.extend(common);
    let (o, elapsed) = run(&args);
    assert!(std::fs::read(&plain).unwrap() == std::fs::read(&timed).unwrap());
    let err = stderr(&o);
    let (stages, total) = report(&err);
    for name in [
        "context", "parse", "sampling", "eval", "raster", "readback", "write",
    ] {
        find(&stages, name);
    }
    // The encoder runs on its own thread, beside the renders.
    find(&stages, "encode (beside)");
    assert!(err.contains("not part of the total"), "{err}");
    gpu_clock(&err, lavapipe);
    adds_up(&stages, total, elapsed);

    // A one-case suite (a copy of a golden case and its reference).
    let suite = dir.path().join("suite");
    std::fs::create_dir(&suite).unwrap();
    std::fs::copy("tests/golden/fig-4-15-cubic.png", suite.join("cubic.png")).unwrap();
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(scene);
    std::fs::write(
        suite.join("cubic.toml"),
        format!("[test]\nscene = {:?}\n", scene.to_str().unwrap()),
    )
    .unwrap();
    let out = dir.path().join("out");
    let args = [
        "test",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let (a, _) = run(&args);
    let timed: Vec<&str> = args.iter().copied().chain(["--timings"]).collect();
    let (b, elapsed) = run(&timed);
    assert_eq!(stdout(&a), stdout(&b));
    assert!(stdout(&a).contains("cubic"), "{}", stdout(&a));
    let err = stderr(&b);
    let (stages, total) = report(&err);
    for name in [
        "discover",
        "context",
        "parse",
        "sampling",
        "raster",
        "compare (beside)",
    ] {
        find(&stages, name);
    }
    adds_up(&stages, total, elapsed);
}

/// The library's side: a renderer with timings draws the same pixels as one without, and
/// records the stages it went through (the default tile path and the quad path).
#[test]
fn timed_renders_equal_untimed_ones() {
    let mut g = gpu();
    let scene = Scene::load(std::path::Path::new("scenes/all-kinds.toml")).unwrap();
    let lavapipe = g.ctx.info().is_lavapipe();
    for msaa in [1, 4] {
        let options = RenderOptions {
            msaa,
            ..Default::default()
        };
        let untimed = g.renderer.render(&scene, &options).unwrap();
        let timings = Arc::new(Timings::new());
        g.renderer.set_timings(Some(Arc::clone(&timings)));
        let timed = g.renderer.render(&scene, &options);
        g.renderer.set_timings(None);
        assert!(
            timed.unwrap() == untimed,
            "msaa {msaa}: timing changed the image"
        );
        let stages = timings.stages();
        let names: Vec<_> = stages.iter().map(|s| s.name).collect();
        let expected: &[&str] = if msaa == 1 {
            &[
                "sampling", "upload", "eval", "binning", "raster", "readback",
            ]
        } else {
            &["sampling", "upload", "eval", "raster", "readback"]
        };
        for name in expected {
            assert!(names.contains(name), "msaa {msaa}: {names:?}");
        }
        let sum: Duration = stages.iter().map(|s| s.wall).sum();
        assert!(sum <= timings.elapsed());
        if lavapipe {
            assert!(stages.iter().any(|s| s.name == "raster" && s.gpu.is_some()));
        }
    }
    // Without timings nothing is recorded anywhere (the renderer holds none).
    assert!(g.renderer.timings().is_none());
    // An evaluator copying through a staging buffer times the copy as a GPU span.
    let timings = Arc::new(Timings::new());
    let curves: Vec<_> = scene.curves.iter().map(|c| (&c.curve, 64)).collect();
    let untimed = g
        .eval
        .evaluate(&curves, EvalOutput::Positions)
        .unwrap()
        .values()
        .to_vec();
    g.eval.set_readback(vkcurves::Readback::Copy);
    g.eval.set_timings(Some(Arc::clone(&timings)));
    let timed = g
        .eval
        .evaluate(&curves, EvalOutput::Positions)
        .map(|s| s.values().to_vec());
    g.eval.set_timings(None);
    let direct = if g.ctx.unified_memory() {
        vkcurves::Readback::Direct
    } else {
        vkcurves::Readback::Copy
    };
    g.eval.set_readback(direct);
    assert!(timed.unwrap() == untimed);
    let stages = timings.stages();
    let names: Vec<_> = stages.iter().map(|s| s.name).collect();
    for name in ["upload", "eval", "readback"] {
        assert!(names.contains(&name), "{names:?}");
    }
    if lavapipe {
        let readback = stages.iter().find(|s| s.name == "readback").unwrap();
        assert!(
            readback.gpu.is_some() && readback.wall.is_zero(),
            "{stages:?}"
        );
    }
}
