//! The `vkcurves` binary: eval on the examples with both backends, info, and bad input.

use std::path::Path;
use std::process::{Command, Output};

pub(crate) fn vkcurves(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(args)
        .env("VKCURVES_VALIDATION", "1")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run vkcurves")
}

pub(crate) fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// Parses `eval` CSV into rows of numbers.
fn rows(csv: &str) -> Vec<Vec<f32>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// Every example evaluates identically on both backends, validation-clean, and the CSV
/// round-trips the f32 values of the library evaluation.
#[test]
fn eval_examples_on_both_backends() {
    let lavapipe = crate::common::gpu().ctx.info().is_lavapipe();
    let mut examples: Vec<_> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
    examples.sort();
    assert!(!examples.is_empty());
    for ex in examples {
        let ex = ex.to_str().unwrap();
        let gpu = vkcurves(&["eval", ex, "--derivatives"]);
        assert!(gpu.status.success(), "{ex}: {}", stderr(&gpu));
        assert!(
            !stderr(&gpu).contains("validation"),
            "{ex}: {}",
            stderr(&gpu)
        );
        let cpu = vkcurves(&["eval", ex, "--derivatives", "--backend", "cpu"]);
        assert!(cpu.status.success(), "{ex}: {}", stderr(&cpu));
        if lavapipe {
            // Bit-exact only where the driver evaluates mix without FMA (lavapipe).
            assert_eq!(stdout(&gpu), stdout(&cpu), "{ex}: GPU and CPU CSV differ");
        } else {
            let (g, c) = (rows(&stdout(&gpu)), rows(&stdout(&cpu)));
            assert_eq!(g.len(), c.len());
            for (a, b) in g.iter().zip(&c) {
                for (x, y) in a.iter().zip(b) {
                    assert!((x - y).abs() <= 1e-4 * y.abs().max(1.0), "{ex}: {x} vs {y}");
                }
            }
        }
        let scene = vkcurves::Scene::load(Path::new(ex)).unwrap();
        let r = rows(&stdout(&gpu));
        assert_eq!(
            r.len(),
            scene
                .curves
                .iter()
                .map(|c| c.sample_count(&scene.canvas, 1.0) as usize)
                .sum::<usize>()
        );
        let row = &r[r.len() / 2];
        let (c, i) = (row[0] as usize, row[1] as u32);
        let sc = &scene.curves[c];
        let t = vkcurves::cpu::curve::sample_param(i, sc.sample_count(&scene.canvas, 1.0));
        let e = vkcurves::cpu::curve::evaluate(&sc.curve, t);
        assert_eq!(row[2], t);
        assert_eq!(&row[3..7], e.p.to_array().as_slice(), "{ex}: round trip");
        assert_eq!(&row[7..11], e.d1.to_array().as_slice());
    }
}

#[test]
fn eval_csv_shape_and_known_values() {
    let o = vkcurves(&["eval", "scenes/fig-4-15-cubic.toml", "--samples", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("curve,sample,t,x,y,z,w"));
    // Cubic (1,1) (2,5) (6,5) (7,1): P(1/2) = (A + 3B + 3C + D) / 8 = (4, 4).
    assert_eq!(lines.nth(1), Some("0,1,0.5,4,4,0,1"));
    let o = vkcurves(&[
        "eval",
        "scenes/fig-4-15-cubic.toml",
        "--samples",
        "1",
        "--derivatives",
    ]);
    let out = stdout(&o);
    assert!(
        out.starts_with("curve,sample,t,x,y,z,w,dx,dy,dz,dw,ddx,ddy,ddz,ddw\n0,0,0,1,1,0,1,3,12,"),
        "{out}"
    );
}

#[test]
fn info_lists_the_chosen_device() {
    let o = vkcurves(&["info"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("<- chosen"), "{}", stdout(&o));
}

/// Bad input: one line on stderr naming the problem, exit code 1, no panic, no CSV.
#[test]
fn bad_input_is_one_clear_line() {
    let dir = std::env::temp_dir().join(format!("vkcurves-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "kind = \"cubic\"\npoints = [[0,0],[1,1],[2,2]]\n",
            "bad.toml:3:10: curve 0: a cubic curve needs 4 points, got 3",
        ),
        (
            "kind = \"spline\"\npoints = [[0,0],[1,1]]\n",
            "curve 0: unknown kind \"spline\"",
        ),
        (
            "kind = \"line\"\npoints = [[0,0],[1,inf]]\n",
            "curve 0: point 1 has a non-finite coordinate",
        ),
        (
            "kind = \"line\"\npoints = [[0,0],[1,1]]\nsamples = 0\n",
            "bad.toml:4:11: curve 0: samples must be 1 to",
        ),
        (
            "kind = \"line\"\npoints = [[0,0],[1,1]]\ncolour = \"#000000\"\n",
            "unknown field `colour`",
        ),
        (
            "kind = \"hermite\"\npoints = [[0,0],[1,1]]\n",
            "2 welds, 0 velocities",
        ),
        (
            "kind = \"line\"\npoints = [[0,0],[1,1]\n",
            "bad.toml:3:22: curve 0: unclosed array, expected `]`",
        ),
    ];
    for (body, want) in cases {
        let path = dir.join("bad.toml");
        std::fs::write(&path, format!("[[curve]]\n{body}")).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
            .args(["eval", "bad.toml"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{body}: {err}");
        assert!(err.contains(want), "{body}: want {want:?}, got {err:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(o.stdout.is_empty());
    }
    let o = vkcurves(&["eval", "no-such-file.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no-such-file.toml: cannot read the scene file"));
    let o = vkcurves(&["eval", "scenes/all-kinds.toml", "--samples", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--samples must be 1 to"));
    let o = vkcurves(&["eval", "scenes/all-kinds.toml", "--device", "no-such-gpu"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("could be chosen for \"no-such-gpu\": no device matches"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Without a Vulkan driver the error says what to install.
#[test]
fn no_driver_says_what_to_install() {
    let o = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(["eval", "scenes/all-kinds.toml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("mesa-vulkan-drivers"), "{err}");
}

/// `render` writes a PNG with the driver recorded; bad input fails with one line and leaves
/// the output path as it was.
#[test]
fn render_writes_atomically_and_rejects_bad_input() {
    let dir = std::env::temp_dir().join(format!("vkcurves-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out.png");
    let ex = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/fig-4-15-cubic.toml");
    let o = vkcurves(&[
        "render",
        ex.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--msaa",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (img, text) = vkcurves::io::read_png(&out).unwrap();
    assert_eq!(img.dimensions(), (400, 300));
    assert!(text
        .iter()
        .any(|(k, v)| k == "vkcurves-driver" && !v.is_empty()));
    let before = std::fs::read(&out).unwrap();

    let curve = "[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n";
    let ex_text = std::fs::read_to_string(&ex).unwrap();
    let cases: Vec<(String, Vec<&str>, &str)> = vec![
        (
            format!("{curve}width = 0\n"),
            vec![],
            "width must be above 0",
        ),
        (
            format!("{curve}width = 1e9\n"),
            vec![],
            "at most 1000 pixels",
        ),
        (
            format!("[canvas]\nwidth = 0\n{curve}"),
            vec![],
            "canvas width must be 1 to 16384",
        ),
        (
            format!("[canvas]\nheight = 99999\n{curve}"),
            vec![],
            "canvas height must be 1 to 16384",
        ),
        (
            format!("[canvas]\nwidth = 9000\nheight = 10\n{curve}"),
            vec!["--scale", "2"],
            "limit is",
        ),
        (
            ex_text.clone(),
            vec!["--msaa", "3"],
            // The flag's error, not the scene file's (issue 32 item 17).
            "vkcurves: error: --msaa 3: this device offers 1",
        ),
    ];
    // Bad flag values are usage errors: clap's message, exit 2, nothing written.
    for extra in [vec!["--scale", "0"], vec!["--construction"]] {
        let mut args = vec!["render", ex.to_str().unwrap(), "-o", out.to_str().unwrap()];
        args.extend(&extra);
        let o = vkcurves(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).starts_with("error: "), "{}", stderr(&o));
        assert_eq!(std::fs::read(&out).unwrap(), before);
    }
    drop(ex_text);
    let path = dir.join("s.toml");
    for (body, extra, want) in cases {
        std::fs::write(&path, body).unwrap();
        let mut args = vec![
            "render",
            path.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = vkcurves(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{want}: {err}");
        assert!(err.contains(want), "want {want:?}, got {err:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert_eq!(
            std::fs::read(&out).unwrap(),
            before,
            "{want}: output was touched"
        );
    }
    // Unwritable outputs: a missing directory, and a directory itself.
    let missing = dir.join("no-such-dir").join("x.png");
    let o = vkcurves(&[
        "render",
        ex.to_str().unwrap(),
        "-o",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no-such-dir"), "{}", stderr(&o));
    let o = vkcurves(&["render", ex.to_str().unwrap(), "-o", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    let mut left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    left.sort();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("out.png"), "s.toml".into()],
        "stray files"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `compare`: exit 0 on match, 1 on mismatch, 2 on error, one summary line, optional diff.
#[test]
fn compare_exit_codes_and_diff() {
    let dir = std::env::temp_dir().join(format!("vkcurves-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let a = golden.join("kind-cubic.png");
    let b = golden.join("kind-line.png");
    let diff = dir.join("diff.png");
    let run = |args: &[&str]| {
        let o = vkcurves(args);
        (o.status.code(), stdout(&o), stderr(&o))
    };
    let (code, out, _) = run(&["compare", a.to_str().unwrap(), a.to_str().unwrap()]);
    assert_eq!(code, Some(0));
    assert!(out.starts_with("match: 0 of 19200 pixels differ"), "{out}");
    assert_eq!(out.lines().count(), 1);
    let (code, out, _) = run(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--diff",
        diff.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.starts_with("MISMATCH: "), "{out}");
    assert_eq!(image::open(&diff).unwrap().width(), 160);
    // A huge budget turns the mismatch into a match.
    let (code, _, _) = run(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--budget",
        "50%",
    ]);
    assert_eq!(code, Some(0));
    // Different sizes: a mismatch (exit 1) naming both, as in `test`; --diff is the overlap.
    let big = golden.join("widths.png");
    let (w, h) = image::image_dimensions(&big).unwrap();
    let (code, out, err) = run(&[
        "compare",
        a.to_str().unwrap(),
        big.to_str().unwrap(),
        "--diff",
        diff.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(
        out,
        format!("MISMATCH: images differ in size: expected 160x120, actual {w}x{h}\n")
    );
    assert_eq!(
        image::image_dimensions(&diff).unwrap(),
        (w.min(160), h.min(120))
    );
    // Errors: an unreadable file (its reason said once), a bad budget.
    let (code, _, err) = run(&["compare", a.to_str().unwrap(), "missing.png"]);
    assert_eq!(code, Some(2));
    assert_eq!(
        err,
        "vkcurves: error: missing.png: No such file or directory (os error 2)\n"
    );
    let (code, _, _) = run(&[
        "compare",
        a.to_str().unwrap(),
        a.to_str().unwrap(),
        "--budget",
        "lots",
    ]);
    assert_eq!(code, Some(2));
    // A decompression bomb (16384x16384 in about 260 KB, 1.3 GB decoded), either side: refused
    // from its header in one line, under a 1 GiB address-space cap that decoding would blow.
    let bomb = dir.join("bomb.png");
    crate::common::write_zeros_png(&bomb, 16384, 16384);
    for pair in [[&bomb, &a], [&a, &bomb]] {
        let args = [
            "compare",
            pair[0].to_str().unwrap(),
            pair[1].to_str().unwrap(),
        ];
        let o = crate::common::vkcurves_capped(1 << 20, &dir, &args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(
            err,
            format!(
                "vkcurves: error: {}: the image is 16384x16384 pixels, more than the limit of \
                 67108864 pixels per image\n",
                bomb.display()
            )
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `eval --format npy` loads with NumPy (python3-numpy, installed by scripts/setup.sh): the
/// field names and types are the CSV's and every value equals the CSV's bit for bit. A file
/// with one value changed is caught (negative control). `-o` into a missing directory fails
/// before any work and leaves nothing.
#[test]
fn eval_npy_loads_in_numpy_and_equals_csv() {
    let dir = tempfile::tempdir().unwrap();
    let npy = dir.path().join("all.npy");
    let csv = dir.path().join("all.csv");
    let ex = "scenes/all-kinds.toml";
    for (path, format) in [(&npy, "npy"), (&csv, "csv")] {
        let o = vkcurves(&[
            "eval",
            ex,
            "--derivatives",
            "--format",
            format,
            "-o",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
    let check = |npy: &Path| {
        // Debian's python3, which python3-numpy installs into (not a pyenv or venv one).
        Command::new("/usr/bin/python3")
            .arg("-c")
            .arg(
                "import sys, numpy as np\n\
                 a = np.load(sys.argv[1])\n\
                 names = open(sys.argv[2]).readline().strip().split(',')\n\
                 assert list(a.dtype.names) == names, a.dtype.names\n\
                 assert a.dtype['curve'] == np.dtype('<u4') and a.dtype['x'] == np.dtype('<f4')\n\
                 rows = [l.strip().split(',') for l in open(sys.argv[2]).readlines()[1:]]\n\
                 assert len(rows) == len(a), (len(rows), len(a))\n\
                 for r, row in zip(a, rows):\n\
                 \x20   for n, v in zip(names, row):\n\
                 \x20       want = np.uint32(v) if n in ('curve', 'sample') else np.float32(v)\n\
                 \x20       assert r[n] == want, (n, r[n], v)\n\
                 print(len(a))\n",
            )
            .arg(npy)
            .arg(&csv)
            .output()
            .expect("/usr/bin/python3 (scripts/setup.sh installs python3-numpy)")
    };
    let o = check(&npy);
    assert!(o.status.success(), "numpy: {}", stderr(&o));
    assert!(stdout(&o).trim().parse::<usize>().unwrap() > 100);
    // Negative control: flip one bit of the last value.
    let mut bytes = std::fs::read(&npy).unwrap();
    *bytes.last_mut().unwrap() ^= 0x01;
    let bad = dir.path().join("bad.npy");
    std::fs::write(&bad, bytes).unwrap();
    assert!(
        !check(&bad).status.success(),
        "a changed value was not caught"
    );

    let missing = dir.path().join("no/such/dir/x.npy");
    let o = vkcurves(&[
        "eval",
        ex,
        "--format",
        "npy",
        "-o",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such/dir"), "{}", stderr(&o));
    assert!(!dir.path().join("no").exists());
}

/// Several scenes in one process: each good one is written to --out-dir/NAME.png, a bad one
/// reports its error naming the file and the others still render; exit code 1. `-o` with
/// several scenes is a usage error.
#[test]
fn render_many_scenes_to_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0]]\n").unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let o = vkcurves(&[
        "render",
        "scenes/fig-4-13-line.toml",
        bad.to_str().unwrap(),
        "scenes/hermite.toml",
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("bad.toml") && err.contains("1 of 3 scenes failed"),
        "{err}"
    );
    let mut written: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    written.sort();
    assert_eq!(written, ["fig-4-13-line.png", "hermite.png"]);
    // The same pixels as a render of its own.
    let single = dir.path().join("single.png");
    let o = vkcurves(&[
        "render",
        "scenes/hermite.toml",
        "-o",
        single.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = image::open(&single).unwrap().to_rgba8();
    let b = image::open(out.join("hermite.png")).unwrap().to_rgba8();
    assert!(a == b, "batch render differs from a single one");
    let o = vkcurves(&[
        "render",
        "scenes/hermite.toml",
        "scenes/fig-4-13-line.toml",
        "-o",
        single.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--out-dir"), "{}", stderr(&o));
    // Two scenes named alike would write one PNG twice: refused before any work.
    let other = dir.path().join("sub");
    std::fs::create_dir(&other).unwrap();
    std::fs::copy("scenes/hermite.toml", other.join("hermite.toml")).unwrap();
    let again = dir.path().join("again");
    std::fs::create_dir(&again).unwrap();
    let o = vkcurves(&[
        "render",
        "scenes/hermite.toml",
        other.join("hermite.toml").to_str().unwrap(),
        "--out-dir",
        again.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("also renders to"), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&again).unwrap().count(), 0);
}

/// Outputs never replace an input; stdout failures are errors, not panics, and a reader that
/// leaves early ends the command quietly; oversized batches and scene files are refused with
/// a one-line message before any allocation.
#[test]
fn hardening_outputs_stdout_and_limits() {
    let dir = tempfile::tempdir().unwrap();
    // A scene may have any name; render writes only .png names, so one named .png shows
    // that the input is kept.
    for (name, why) in [("s.png", "is the input"), ("s.toml", "PNG or SVG")] {
        let scene = dir.path().join(name);
        std::fs::copy("scenes/hermite.toml", &scene).unwrap();
        let before = std::fs::read(&scene).unwrap();
        let o = vkcurves(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            scene.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains(why), "{}", stderr(&o));
        assert_eq!(std::fs::read(&scene).unwrap(), before);
    }
    let png = "tests/golden/hermite.png";
    let o = vkcurves(&["compare", png, png, "--diff", png]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("an input"), "{}", stderr(&o));

    // stdout on a full disk: an error with compare's error code, no panic.
    let full = std::fs::File::create("/dev/full").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(["compare", png, png])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
    // A reader that closes the pipe at once: exit 0, nothing on stderr.
    let mut child = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(["eval", "scenes/all-kinds.toml", "--samples", "100000"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));

    // 2,000 curves at 2^20 samples: 32 GB of results, refused on both backends.
    let big = dir.path().join("big.toml");
    let mut text = String::from("[canvas]\nwidth = 100\nheight = 100\n");
    for _ in 0..2000 {
        text += "[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n";
    }
    std::fs::write(&big, text).unwrap();
    for backend in ["cpu", "gpu"] {
        let start = std::time::Instant::now();
        let o = vkcurves(&[
            "eval",
            big.to_str().unwrap(),
            "--samples",
            "1048576",
            "--backend",
            backend,
        ]);
        assert_eq!(o.status.code(), Some(1), "{backend}");
        let e = stderr(&o);
        assert!(
            e.contains("2097152000 samples in all; the limit is 67108864")
                && e.contains("--max-samples")
                && e.lines().count() == 1,
            "{e}"
        );
        // Refused before any work (a generous bound: this runs beside other tests).
        assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
        // Raised past the 4 GiB ceiling of results, the batch is still refused, by that one.
        let o = vkcurves(&[
            "eval",
            big.to_str().unwrap(),
            "--samples",
            "1048576",
            "--backend",
            backend,
            "--max-samples",
            "100000000000",
        ]);
        assert_eq!(o.status.code(), Some(1), "{backend}");
        assert!(stderr(&o).contains("4294967296 bytes"), "{}", stderr(&o));
    }
    // Within a raised budget the work is done.
    let o = vkcurves(&[
        "eval",
        "scenes/fig-4-15-cubic.toml",
        "--samples",
        "101",
        "--max-samples",
        "100",
    ]);
    assert_eq!(o.status.code(), Some(1), "101 samples are over 100");
    let o = vkcurves(&[
        "eval",
        "scenes/fig-4-15-cubic.toml",
        "--samples",
        "100",
        "--max-samples",
        "100",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 101);
    // An endless scene file.
    let o = vkcurves(&["eval", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("larger than"), "{}", stderr(&o));
    // A color with signs in it.
    let bad = dir.path().join("color.toml");
    std::fs::write(
        &bad,
        "[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\ncolor = \"#+f+f+f\"\n",
    )
    .unwrap();
    let o = vkcurves(&["eval", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("#+f+f+f"), "{}", stderr(&o));
}

/// SIGTERM while an output is being written: the process exits 143 (128 + 15, as a shell
/// reports a process SIGTERM ended) and leaves neither the output nor its temporary file;
/// SIGINT (Ctrl-C) exits 130 the same way.
#[test]
fn sigterm_leaves_no_temporary_file() {
    signal_leaves_no_temporary_file("TERM", 143);
}

#[test]
fn sigint_leaves_no_temporary_file() {
    signal_leaves_no_temporary_file("INT", 130);
}

fn signal_leaves_no_temporary_file(signal: &str, code: i32) {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    let mut text = String::from("[canvas]\nwidth = 100\nheight = 100\n");
    for _ in 0..64 {
        text += "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [1, 3], [2, -3], [3, 0]]\nsamples = 1048576\n";
    }
    std::fs::write(&big, text).unwrap();
    let out = dir.path().join("out.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(["eval", big.to_str().unwrap(), "--backend", "cpu", "-o"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the temporary file (the output is opened before any work).
    let temp = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .find(|n| n.starts_with(".out.csv."))
    };
    let start = std::time::Instant::now();
    while temp().is_none() {
        assert!(start.elapsed().as_secs() < 20, "no temporary file appeared");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(code), "{signal}: {status:?}");
    assert_eq!(temp(), None, "the temporary file was left behind");
    assert!(!out.exists());
}

/// An 8192x8192 render under an address-space cap: 1 GiB succeeds (the image is streamed to
/// the PNG band by band: a whole one is 256 MiB, and lavapipe maps much more address space
/// than it uses); 24 curves of 2^20 samples each (384 MiB of samples) under 512 MiB fail with
/// one line when their buffer is refused; neither aborts (exit 134) or panics.
#[test]
fn big_render_under_a_memory_cap() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("big.toml");
    std::fs::write(
        &scene,
        "[canvas]\nwidth = 8192\nheight = 8192\nview = { left = 0, right = 8, bottom = 0, top = 8 }\n\
         [[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 7], [6, 7], [7, 1]]\nwidth = 40\n",
    )
    .unwrap();
    let out = dir.path().join("big.png");
    let run = |kib: u32, scene: &std::path::Path| {
        // Without validation: the layer's own memory would make the figure about it.
        Command::new("bash")
            .arg("-c")
            .arg(format!(
                "ulimit -v {kib} && exec \"$0\" render \"$1\" -o \"$2\""
            ))
            .arg(env!("CARGO_BIN_EXE_vkcurves"))
            .arg(scene)
            .arg(&out)
            .env("VKCURVES_VALIDATION", "0")
            .output()
            .unwrap()
    };
    let o = run(1 << 20, &scene);
    assert_eq!(o.status.code(), Some(0), "1 GiB: {}", stderr(&o));
    assert!(out.exists());
    std::fs::remove_file(&out).unwrap();
    let many = dir.path().join("many.toml");
    let mut text = String::from(
        "[canvas]\nwidth = 8192\nheight = 8192\nview = { left = 0, right = 8, bottom = 0, top = 8 }\n",
    );
    for i in 0..24 {
        text += &format!(
            "[[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 7], [6, 7], [7, {}]]\nsamples = 1048576\n",
            1 + i % 6
        );
    }
    std::fs::write(&many, text).unwrap();
    let o = run(512 << 10, &many);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "512 MiB: {e}");
    assert!(
        e.starts_with("vkcurves: error: ") && e.lines().count() == 1,
        "{e}"
    );
    assert!(!e.contains("panicked") && !out.exists(), "{e}");
}

/// `check`: the book's spline is C1 at both welds (not C2), the B-spline on its points is
/// C2; `--json` has the documented shape; errors are one line.
#[test]
fn check_reports_continuity() {
    let o = vkcurves(&["check", "scenes/fig-4-16-spline.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(text.matches(" C1 ").count(), 2, "{text}");
    assert!(!text.contains("C2"), "{text}");
    let o = vkcurves(&["check", "scenes/bspline.toml", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves[0]["kind"], "bezier-spline");
    let bspline = &curves[1];
    assert_eq!(bspline["kind"], "bspline");
    let welds = bspline["welds"].as_array().unwrap();
    assert_eq!(welds.len(), 10);
    assert!(welds.iter().all(|w| w["continuity"] == "C2"), "{welds:?}");
    assert_eq!(bspline["bbox"].as_array().unwrap().len(), 4);
    let o = vkcurves(&["check", "no-such.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
}

/// `eval --param arclength` (and a curve's `param = "arclength"`) places samples at equal
/// steps of arc length: consecutive chords of 65 samples agree within 1%, while uniform t on
/// the same curve varies by more than 10% (negative control). Both backends agree.
#[test]
fn eval_at_equal_arc_length() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(
        &scene,
        "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [1, 3], [5, 3], [4, 0]]\nsamples = 65\n",
    )
    .unwrap();
    let chords = |csv: &str| -> Vec<f32> {
        let r = rows(csv);
        r.windows(2)
            .map(|w| ((w[1][3] - w[0][3]).powi(2) + (w[1][4] - w[0][4]).powi(2)).sqrt())
            .collect()
    };
    let spread = |c: &[f32]| {
        let (lo, hi) = c
            .iter()
            .fold((f32::MAX, 0f32), |(l, h), &v| (l.min(v), h.max(v)));
        (hi - lo) / hi
    };
    let s = scene.to_str().unwrap();
    let gpu = vkcurves(&["eval", s, "--param", "arclength"]);
    assert!(gpu.status.success(), "{}", stderr(&gpu));
    let cpu = vkcurves(&["eval", s, "--param", "arclength", "--backend", "cpu"]);
    if crate::common::gpu().ctx.info().is_lavapipe() {
        assert_eq!(stdout(&gpu), stdout(&cpu));
    }
    let equal = spread(&chords(&stdout(&gpu)));
    assert!(equal < 0.01, "arc-length chords spread {equal}");
    let uniform = vkcurves(&["eval", s]);
    let spread_t = spread(&chords(&stdout(&uniform)));
    assert!(spread_t > 0.1, "uniform chords spread only {spread_t}");
    // The t column is the parameter found, not i/(n-1).
    let t: Vec<f32> = rows(&stdout(&gpu)).iter().map(|r| r[2]).collect();
    assert_eq!((t[0], t[64]), (0.0, 1.0));
    assert!((t[32] - 0.5).abs() > 1e-3, "{}", t[32]);
    // The same from the scene file.
    std::fs::write(
        &scene,
        "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [1, 3], [5, 3], [4, 0]]\nsamples = 65\nparam = \"arclength\"\n",
    )
    .unwrap();
    assert_eq!(stdout(&vkcurves(&["eval", s])), stdout(&gpu));
    assert_eq!(
        stdout(&vkcurves(&["eval", s, "--param", "uniform"])),
        stdout(&uniform)
    );
}

/// A dash pattern far finer than the curve is refused with one line naming the limit, not
/// drawn as millions of pieces.
#[test]
fn too_many_dashes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("d.toml");
    std::fs::write(
        &scene,
        "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [200, 600], [600, 600], [800, 0]]\ndash = [0.00001, 0.00001]\n",
    )
    .unwrap();
    let out = dir.path().join("d.png");
    let o = vkcurves(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("the limit is 16777216") && e.contains("longer dashes"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(!out.exists());
    // A pattern within the limit draws.
    std::fs::write(
        &scene,
        "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [200, 600], [600, 600], [800, 0]]\ndash = [1, 1]\n",
    )
    .unwrap();
    let o = vkcurves(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// A GIF of more colors than its palette holds says so on stderr (and still writes the
/// file); a scene of few colors gets no warning.
#[test]
fn gif_palette_overflow_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("many.toml");
    let mut text = String::from("[canvas]\nwidth = 64\nheight = 64\n");
    for i in 0..300u32 {
        let x = f64::from(i % 60) + 2.0;
        text += &format!(
            "[[curve]]\nkind = \"line\"\npoints = [[{x}, 2], [{x}, 60]]\nwidth = 1\ncolor = \"#{:02x}{:02x}{:02x}\"\n",
            i % 256,
            (i * 7) % 256,
            (i * 13) % 256
        );
    }
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("many.gif");
    let args = [
        "animate",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--frames",
        "2",
    ];
    let o = vkcurves(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning") && stderr(&o).contains("256-color"),
        "{}",
        stderr(&o)
    );
    assert!(out.exists());
    let few = dir.path().join("few.gif");
    let o = vkcurves(&[
        "animate",
        "scenes/fig-4-15-cubic.toml",
        "-o",
        few.to_str().unwrap(),
        "--frames",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
}

/// `check` reports inflections, extrema and the largest curvature; `nearest` answers one
/// query or a file of them as CSV or JSON. (The values are checked against independent
/// references in src/geometry/analysis.rs.)
#[test]
fn check_analysis_and_nearest() {
    let root = env!("CARGO_MANIFEST_DIR");
    let spline = format!("{root}/scenes/fig-4-16-spline.toml");
    let o = vkcurves(&["check", &spline, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = &v["curves"][0];
    // The book's spline turns the other way at both C1 welds (its curvature jumps there).
    let inflections: Vec<f64> = c["inflections"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(inflections.len(), 2, "{c}");
    assert!(
        (inflections[0] - 1.0 / 3.0).abs() < 1e-12 && (inflections[1] - 2.0 / 3.0).abs() < 1e-12
    );
    assert_eq!(c["extrema"]["y"].as_array().unwrap().len(), 3, "{c}");
    assert!(c["curvature"]["max_abs"].as_f64().unwrap() > 0.0);

    let o = vkcurves(&["nearest", &spline, "5", "3"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "query,curve,t,x,y,distance");
    let row: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    let (x, y, d) = (row[3], row[4], row[5]);
    assert!((((x - 5.0).powi(2) + (y - 3.0).powi(2)).sqrt() - d).abs() < 1e-12);

    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("q.csv");
    std::fs::write(&csv, "x,y\n0,0\n5,3\n-2.5,10\n").unwrap();
    let all = format!("{root}/scenes/all-kinds.toml");
    let o = vkcurves(&["nearest", &all, "--points", csv.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let scene = vkcurves::Scene::load(std::path::Path::new(&all)).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 3 * scene.curves.len());
    // Bad input: one line, exit 1.
    std::fs::write(&csv, "x,y\n1,nope\n").unwrap();
    let o = vkcurves(&["nearest", &all, "--points", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("q.csv:2: expected two numbers x,y"), "{err}");
    let o = vkcurves(&["nearest", &all, "0", "0", "--curve", "99"]);
    assert_eq!(o.status.code(), Some(1));
}

/// `eval -o` picks the format from the name unless --format says otherwise (a name of the
/// other format is an error, nothing written); `-o -` is stdout.
#[test]
fn eval_format_follows_the_output_name() {
    let dir = tempfile::tempdir().unwrap();
    let ex = "scenes/hermite.toml";
    let at = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let npy_magic = b"\x93NUMPY";
    for (name, format, npy) in [
        ("a.npy", None, true),
        ("b.NPY", None, true),
        ("c.csv", None, false),
        ("d.txt", None, false),
        ("f.npy", Some("npy"), true),
    ] {
        let path = at(name);
        let mut args = vec!["eval", ex, "-o", &path];
        if let Some(f) = format {
            args.extend(["--format", f]);
        }
        let o = vkcurves(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes.starts_with(npy_magic), npy, "{args:?}");
        if !npy {
            assert!(bytes.starts_with(b"curve,sample,t,"), "{args:?}");
        }
    }
    // A text file does not hold NPY (issue 32 item 13: the name says the format).
    for (name, format) in [("g.csv", "npy"), ("h.npy", "csv"), ("e.txt", "npy")] {
        let path = at(name);
        let o = vkcurves(&["eval", ex, "-o", &path, "--format", format]);
        assert_eq!(o.status.code(), Some(1), "{name}");
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains("but --format is"), "{e}");
        assert!(!Path::new(&path).exists());
    }
    let o = vkcurves(&["eval", ex, "-o", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("curve,sample,t,"));
    assert!(!Path::new(env!("CARGO_MANIFEST_DIR")).join("-").exists());
    let o = vkcurves(&["eval", ex, "-o", "-", "--format", "npy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.starts_with(npy_magic));
}

/// What a new user tries first: `render -o out.jpg` is refused in one line (only PNG is
/// written), a missing --out-dir is made when its parent exists (else "does not exist"), and
/// an error's reason is said once (`-o x.png/`, a missing compare input).
#[test]
fn first_use_guesses() {
    let dir = tempfile::tempdir().unwrap();
    let at = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let ex = "scenes/hermite.toml";
    let one_line = |args: &[&str], want: &str| {
        let o = vkcurves(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(want), "{args:?}: {e}");
        e
    };
    one_line(
        &["render", ex, "-o", &at("out.jpg")],
        "render writes PNG or SVG, by the name's extension (`-o -`: a PNG on stdout), and a \
         .jpg name would say otherwise; give a name ending in .png or .svg",
    );
    assert!(!Path::new(&at("out.jpg")).exists());
    let o = vkcurves(&["render", ex, "-o", &at("OUT.PNG")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = vkcurves(&["render", ex, "scenes/bspline.toml", "--out-dir", &at("new")]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(Path::new(&at("new/hermite.png")).is_file());
    one_line(
        &["render", ex, "--out-dir", &at("no/such")],
        &format!(
            "--out-dir {}: does not exist, nor does its parent",
            at("no/such")
        ),
    );
    assert!(!Path::new(&at("no")).exists());
    let e = one_line(&["render", ex, "-o", &at("x.png/")], "Not a directory");
    assert_eq!(e.matches("Not a directory").count(), 1, "{e}");
}

/// `eval --curvature`: a `kappa` column after the derivatives, the same bytes on both
/// backends (lavapipe), within 2e-5 of the curvature's scale of the f64 value
/// (`analysis::curvature`, the independent reference), and `NaN` at a cusp.
#[test]
fn eval_curvature_column() {
    let root = env!("CARGO_MANIFEST_DIR");
    let spline = format!("{root}/scenes/fig-4-16-spline.toml");
    let gpu = vkcurves(&["eval", &spline, "--curvature", "--samples", "33"]);
    assert!(gpu.status.success(), "{}", stderr(&gpu));
    let cpu = vkcurves(&[
        "eval",
        &spline,
        "--curvature",
        "--samples",
        "33",
        "--backend",
        "cpu",
    ]);
    assert_eq!(stdout(&gpu), stdout(&cpu));
    let text = stdout(&gpu);
    assert_eq!(
        text.lines().next().unwrap(),
        "curve,sample,t,x,y,z,w,dx,dy,dz,dw,ddx,ddy,ddz,ddw,kappa"
    );
    let scene = vkcurves::Scene::load(Path::new(&spline)).unwrap();
    let curve = &scene.curves[0].curve;
    for r in rows(&text) {
        let (t, k) = (f64::from(r[2]), f64::from(r[15]));
        let exact = vkcurves::analysis::curvature(curve, t);
        let (d1, d2) = (glam::Vec2::new(r[7], r[8]), glam::Vec2::new(r[11], r[12]));
        let scale = f64::from(d2.length() / d1.length_squared());
        assert!((k - exact).abs() <= 2e-5 * scale, "t {t}: {k} vs {exact}");
    }
    let dir = tempfile::tempdir().unwrap();
    let cusp = dir.path().join("cusp.toml");
    std::fs::write(
        &cusp,
        "[[curve]]\nkind = \"cubic\"\npoints = [[0,0],[1,1],[0,1],[1,0]]\n",
    )
    .unwrap();
    let o = vkcurves(&[
        "eval",
        cusp.to_str().unwrap(),
        "--curvature",
        "--samples",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let middle = stdout(&o).lines().nth(2).unwrap().to_string();
    assert!(
        middle.starts_with("0,1,0.5,") && middle.ends_with(",NaN"),
        "{middle}"
    );
}

/// `check --json` on the analysis scene lists the loop cubic's self-crossing (symmetric about
/// x = 3.5, so t0 + t1 = 1 there: an independent check) and crossings between curves whose
/// points lie on both curves (their distance to each, by `nearest`, under 1e-9); `render
/// --show` refuses unknown overlays in one line and `--comb-scale` needs `--show`.
#[test]
fn check_intersections_and_show_flags() {
    let root = env!("CARGO_MANIFEST_DIR");
    let scene_path = format!("{root}/scenes/analysis.toml");
    let o = vkcurves(&["check", &scene_path, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let crossings = v["intersections"].as_array().unwrap();
    let scene = vkcurves::Scene::load(Path::new(&scene_path)).unwrap();
    let mut own = 0;
    for x in crossings {
        let ij: Vec<usize> = x["curves"]
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i.as_u64().unwrap() as usize)
            .collect();
        let t: Vec<f64> = x["t"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_f64().unwrap())
            .collect();
        let p = glam::DVec2::new(
            x["point"][0].as_f64().unwrap(),
            x["point"][1].as_f64().unwrap(),
        );
        for &c in &ij {
            let d = vkcurves::analysis::nearest(&scene.curves[c].curve, p).distance;
            assert!(d < 1e-9, "{x}: {d:e} from curve {c}");
        }
        if ij == [0, 0] {
            own += 1;
            assert!(
                (t[0] + t[1] - 1.0).abs() < 1e-9 && (p.x - 3.5).abs() < 1e-9,
                "{x}"
            );
        }
    }
    assert_eq!(own, 1, "{crossings:?}");
    assert!(crossings.len() >= 4, "{crossings:?}");

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.png");
    let out = out.to_str().unwrap();
    let o = vkcurves(&[
        "render",
        &scene_path,
        "--show",
        "curvature,teeth",
        "-o",
        out,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("unknown overlay \"teeth\"") && err.contains("osculating"),
        "{err}"
    );
    let o = vkcurves(&["render", &scene_path, "--comb-scale", "2", "-o", out]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = vkcurves(&[
        "render",
        &scene_path,
        "--show",
        "curvature",
        "--comb-scale",
        "0.5",
        "-o",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!Path::new(&format!("{out}.tmp")).exists());
}

/// `render tests/golden/*.toml --out-dir D`: the case files that only name a scene
/// (`[test] scene = ...`) render it with their own options, pixel for pixel their golden
/// reference on lavapipe (a case with `msaa = 4` differs from the scene at the defaults: the
/// options are really applied); the suite's defaults file is skipped with a note among
/// several files and refused in one line saying what it is alone, and every other file is
/// written.
#[test]
fn render_draws_case_files_and_refuses_the_defaults_file() {
    let lavapipe = crate::common::gpu().ctx.info().is_lavapipe();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(&golden)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let out = tempfile::tempdir().unwrap();
    let mut args = vec!["render".to_string()];
    args.extend(files.iter().map(|p| p.display().to_string()));
    args.extend(["--out-dir".into(), out.path().display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = vkcurves(&args);
    let err = stderr(&o);
    // Issue 32 item 16: among several scenes the suite's defaults file is skipped with a
    // note (it failed the run, exit 1, as "1 of N scenes failed").
    assert_eq!(o.status.code(), Some(0), "{err}");
    let defaults = golden.join("vkcurves-test.toml");
    assert_eq!(
        err.lines().collect::<Vec<_>>(),
        [format!(
            "vkcurves: note: skipped {}: a suite's defaults file (the [test] settings of the \
             cases beside it), not a scene",
            defaults.display()
        )]
    );
    let mut pointers = 0;
    for f in files.iter().filter(|f| **f != defaults) {
        let png = out
            .path()
            .join(f.file_stem().unwrap())
            .with_extension("png");
        assert!(png.is_file(), "{}", png.display());
        let text = std::fs::read_to_string(f).unwrap();
        if text.contains("scene = ") && lavapipe {
            pointers += 1;
            let (rendered, _) = vkcurves::io::read_png(&png).unwrap();
            let (reference, _) = vkcurves::io::read_png(&f.with_extension("png")).unwrap();
            assert!(rendered == reference, "{}", f.display());
        }
    }
    assert!(pointers >= 10 || !lavapipe, "{pointers}");
    // The negative control: the MSAA 4 case drawn from its scene at the defaults differs.
    let case = golden.join("fig-4-16-spline-half-msaa4.toml");
    assert!(std::fs::read_to_string(&case).unwrap().contains("msaa = 4"));
    let (via_case, _) =
        vkcurves::io::read_png(&out.path().join("fig-4-16-spline-half-msaa4.png")).unwrap();
    let plain = out.path().join("plain.png");
    let o = vkcurves(&[
        "render",
        golden
            .join("../../scenes/fig-4-16-spline.toml")
            .to_str()
            .unwrap(),
        "-o",
        plain.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (plain, _) = vkcurves::io::read_png(&plain).unwrap();
    assert!(plain != via_case);
    // One file alone: the same line, exit 1, nothing written.
    let x = out.path().join("x.png");
    let o = vkcurves(&[
        "render",
        defaults.to_str().unwrap(),
        "-o",
        x.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(!x.exists());
}

/// A path whose data draws no segment (`M-65.4,9z`, from the Ghostscript tiger) no longer
/// fails the whole scene: `render` draws it as a dot (SVG's zero-length subpath with round
/// caps), draws the other curves, and says so on stderr once; a lone move-to draws nothing.
#[test]
fn a_path_without_length_keeps_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |d: &str| {
        let path = dir.path().join("s.toml");
        std::fs::write(
            &path,
            format!(
                "[canvas]\nwidth = 100\nheight = 100\nview = {{ left = -100, right = 100, bottom = -100, top = 100 }}\n\
                 [[curve]]\nkind = \"path\"\nd = \"{d}\"\nwidth = 10\n\
                 [[curve]]\nkind = \"line\"\npoints = [[0, 0], [50, 50]]\n"
            ),
        )
        .unwrap();
        path
    };
    let out = dir.path().join("o.png");
    let render = |d: &str| {
        let o = vkcurves(&[
            "render",
            scene(d).to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{d}: {}", stderr(&o));
        let img = image::open(&out).unwrap().to_rgba8();
        (stderr(&o), img)
    };
    // (-65.4, 9) is pixel (17.3, 45.5); the line passes (75, 25).
    let (e, img) = render("M-65.4,9z");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.contains("s.toml:7:5: curve 0: the path data has no length"),
        "{e}"
    );
    assert!(img.get_pixel(17, 45)[0] < 64, "the dot");
    assert!(img.get_pixel(75, 25)[0] < 128, "the other curve");
    let (e, img) = render("M-65.4,9");
    assert_eq!(e.matches("move-tos only").count(), 1, "{e}");
    assert_eq!(img.get_pixel(17, 45)[0], 255, "nothing drawn");
    assert!(img.get_pixel(75, 25)[0] < 128);
    // Negative control: a drawn path leaves no note.
    let (e, _) = render("M-65.4,9 l 10 0");
    assert!(e.is_empty(), "{e}");
}

/// `--construction --curve I` draws only curve I's construction, in `render --at` and in
/// `animate`; an I past the scene's curves, or `--curve` without a construction, is one line.
#[test]
fn construction_of_one_curve() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two.toml");
    std::fs::write(
        &scene,
        "[canvas]\nwidth = 200\nheight = 100\nview = { left = 0, right = 20, bottom = 0, top = 10 }\n\
         [[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 9], [8, 9], [9, 1]]\n\
         [[curve]]\nkind = \"cubic\"\npoints = [[11, 1], [12, 9], [18, 9], [19, 1]]\n",
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    let out = dir.path().join("o.png");
    let o = out.to_str().unwrap();
    // Pixel (50, 10) is on curve 0's control polygon (y = 9) only, (150, 10) on curve 1's.
    let polygons = |args: &[&str]| {
        let r = vkcurves(args);
        assert!(r.status.success(), "{args:?}: {}", stderr(&r));
        let img = image::open(&out).unwrap().to_rgba8();
        let drawn = |x, y| img.get_pixel(x, y).0[..3] != [255, 255, 255];
        (drawn(50, 10), drawn(150, 10))
    };
    let render = ["render", s, "--at", "0.5", "--construction", "-o", o];
    assert_eq!(polygons(&render), (true, true), "both without --curve");
    let one: Vec<&str> = render.iter().copied().chain(["--curve", "1"]).collect();
    assert_eq!(polygons(&one), (false, true));
    let animate = ["animate", s, "--frames", "2", "--construction", "-o", o];
    assert_eq!(polygons(&animate), (true, true));
    let one: Vec<&str> = animate.iter().copied().chain(["--curve", "0"]).collect();
    assert_eq!(polygons(&one), (true, false));
    for (args, want) in [
        (
            vec![
                "render",
                s,
                "--at",
                "0.5",
                "--construction",
                "--curve",
                "2",
                "-o",
                o,
            ],
            "--curve 2: the scene has 2 curves, numbered 0 to 1",
        ),
        (
            vec!["render", s, "--at", "0.5", "--curve", "1", "-o", o],
            "give --construction too",
        ),
    ] {
        let r = vkcurves(&args);
        assert_eq!(r.status.code(), Some(1), "{args:?}");
        assert_eq!(stderr(&r).lines().count(), 1, "{}", stderr(&r));
        assert!(stderr(&r).contains(want), "{}", stderr(&r));
    }
}

/// On a terminal (`script` gives the command a pseudo-terminal), `render` and `animate` say
/// which file they wrote; in a pipe they are quiet (negative control).
#[test]
fn the_written_path_is_said_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.png");
    let o = out.to_str().unwrap();
    let bin = env!("CARGO_BIN_EXE_vkcurves");
    for args in [
        vec!["render", "scenes/hermite.toml", "-o", o],
        vec!["animate", "scenes/hermite.toml", "--frames", "2", "-o", o],
    ] {
        let line = std::iter::once(bin)
            .chain(args.iter().copied())
            .map(|a| format!("'{a}'"))
            .collect::<Vec<_>>()
            .join(" ");
        let tty = Command::new("script")
            .args(["-qec", &line, "/dev/null"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("VKCURVES_VALIDATION", "1")
            .output()
            .unwrap();
        assert!(tty.status.success(), "{args:?}: {}", stdout(&tty));
        assert!(
            stdout(&tty).contains(&format!("vkcurves: wrote {o}")),
            "{args:?}: {:?}",
            stdout(&tty)
        );
        let piped = vkcurves(&args);
        assert!(piped.status.success());
        assert!(stderr(&piped).is_empty(), "{}", stderr(&piped));
    }
}

/// Scene memory is bounded for every shape of file, under a 1 GiB address-space cap: a
/// 100 MB `dash` of 50 million entries and a 54 MB `points` array are refused in one line at
/// their place (they took 9 GB and aborted before), a valid 60 MB file of the longest
/// `points` arrays loads, and so does an 8 MiB file written as inline tables (read whole);
/// past 8 MiB that form is refused in one line.
#[test]
fn scene_memory_is_bounded_under_a_cap() {
    use std::io::Write as _;
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, head: &str, body: &dyn Fn(&mut dyn std::io::Write), tail: &str| {
        let path = dir.path().join(name);
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        f.write_all(head.as_bytes()).unwrap();
        body(&mut f);
        f.write_all(tail.as_bytes()).unwrap();
        f.flush().unwrap();
        path
    };
    let capped = |scene: &Path| {
        let out = dir.path().join("out.csv");
        Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 1048576; exec \"$0\" eval \"$1\" --backend cpu --samples 2 -o \"$2\"")
            .arg(env!("CARGO_BIN_EXE_vkcurves"))
            .arg(scene)
            .arg(&out)
            .output()
            .unwrap()
    };
    let refused = |scene: &Path, want: &str| {
        let o = capped(scene);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(want), "{e}");
    };
    let dash = write(
        "dash.toml",
        "[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [",
        &|f| {
            for _ in 0..50_000_000 / 1000 {
                f.write_all("1,".repeat(1000).as_bytes()).unwrap();
            }
        },
        "1]\n",
    );
    assert!(std::fs::metadata(&dash).unwrap().len() > 100_000_000);
    refused(
        &dash,
        "dash.toml:4:8: curve 0: `dash` has more than 65536 entries: the limit is 65536",
    );
    let points = write(
        "points.toml",
        "[[curve]]\nkind = \"bezier-spline\"\npoints = [",
        &|f| {
            for _ in 0..4_200 {
                f.write_all("[1.25, 2.5], ".repeat(1000).as_bytes())
                    .unwrap();
            }
        },
        "[1, 1]]\n",
    );
    refused(
        &points,
        "points.toml:3:10: curve 0: `points` has more than 196609 entries: the limit is 196609",
    );
    // Valid: 25 curves of the longest points array a kind takes (196609), about 60 MB.
    let longest = write(
        "longest.toml",
        "",
        &|f| {
            for _ in 0..25 {
                f.write_all(b"[[curve]]\nkind = \"bezier-spline\"\npoints = [")
                    .unwrap();
                f.write_all("[1.5, 2.5], ".repeat(196_608).as_bytes())
                    .unwrap();
                f.write_all(b"[1, 1]]\n").unwrap();
            }
        },
        "",
    );
    let o = capped(&longest);
    assert!(o.status.success(), "{}", stderr(&o));
    // Inline tables (read whole): up to 8 MiB, then refused.
    let el = "{kind = \"line\", points = [[0, 0], [1, 1]], samples = 2}, ";
    let inline = |name: &str, bytes: usize| {
        write(
            name,
            "curve = [",
            &|f| {
                for _ in 0..bytes / el.len() {
                    f.write_all(el.as_bytes()).unwrap();
                }
            },
            "]\n",
        )
    };
    let o = capped(&inline("inline.toml", (8 << 20) - 1000));
    assert!(o.status.success(), "{}", stderr(&o));
    refused(
        &inline("big-inline.toml", 9 << 20),
        "a scene over 8 MiB must be written as [canvas], [[curve]], [animation] and [test] tables",
    );
}

/// Issue 32 item 13: `-o -` is standard output for every command that can write there (a PNG
/// from render, TOML from split, offset and fit; CSV from eval as before), with the report
/// lines on stderr; the others refuse it; and a name whose extension says another format is
/// refused (`render -o noext`, `split -o split.png`, `eval -o out.json`). No file named `-`
/// (or anything else) appears in the working directory.
#[test]
fn dash_is_stdout_and_extensions_name_the_format() {
    let cwd = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = |name: &str| root.join("scenes").join(name).to_str().unwrap().to_string();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_vkcurves"))
            .args(args)
            .env("VKCURVES_VALIDATION", "1")
            .current_dir(cwd.path())
            .output()
            .unwrap()
    };
    let cubic = scene("fig-4-15-cubic.toml");
    // render -o -: the PNG, the same pixels as a file.
    let o = run(&["render", &cubic, "-o", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let piped = vkcurves::io::decode_png(&o.stdout, Path::new("-"))
        .unwrap()
        .0;
    let file = cwd.path().join("file.png");
    let o = run(&["render", &cubic, "-o", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(piped == vkcurves::io::read_png(&file).unwrap().0);
    std::fs::remove_file(&file).unwrap();
    let o = run(&["render", &cubic, "--at", "0.5", "--construction", "-o", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(vkcurves::io::decode_png(&o.stdout, Path::new("-")).is_ok());
    // TOML on stdout; the reports on stderr.
    let points = cwd.path().join("points.csv");
    std::fs::write(&points, "0,0\n1,1\n2,0\n3,1\n4,0\n").unwrap();
    let spline = scene("fig-4-16-spline.toml");
    for args in [
        vec!["split", spline.as_str(), "--at", "0.5", "-o", "-"],
        vec!["offset", cubic.as_str(), "--distance", "0.5", "-o", "-"],
        vec!["fit", points.to_str().unwrap(), "-o", "-"],
    ] {
        let o = run(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let parsed = vkcurves::Scene::parse(&stdout(&o), "-");
        assert!(
            parsed.is_ok(),
            "{args:?}: {:?}\n{}",
            parsed.err(),
            stdout(&o)
        );
        if args[0] != "split" {
            assert!(
                !stderr(&o).is_empty(),
                "{args:?}: the report goes to stderr"
            );
        }
    }
    // Refused: names whose extension says another format, and `-` where only a file works.
    let out = |n: &str| cwd.path().join(n).to_str().unwrap().to_string();
    let refused: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["render".into(), cubic.clone(), "-o".into(), out("noext")],
            "render writes PNG or SVG, by the name's extension (`-o -`: a PNG on stdout), and a name without an extension would say otherwise; give a name ending in .png or .svg",
        ),
        (
            vec!["render".into(), cubic.clone(), "-o".into(), out("x.jpg")],
            "and a .jpg name would say otherwise; give a name ending in .png or .svg",
        ),
        (
            vec!["split".into(), spline.clone(), "--at".into(), "0.5".into(), "-o".into(), out("split.png")],
            "this writes a scene (TOML), and a .png name would say otherwise; give a name ending in .toml",
        ),
        (
            vec!["offset".into(), cubic.clone(), "--distance".into(), "1".into(), "-o".into(), out("o.svg")],
            "and a .svg name would say otherwise; give a name ending in .toml",
        ),
        (
            vec!["fit".into(), points.to_str().unwrap().into(), "-o".into(), out("f.csv")],
            "and a .csv name would say otherwise; give a name ending in .toml",
        ),
        (
            vec!["eval".into(), cubic.clone(), "-o".into(), out("out.json")],
            "eval writes CSV or NPY (`-o -`: stdout), and a .json name would say otherwise; give a name ending in .csv or .npy or .txt",
        ),
        (
            vec!["animate".into(), cubic.clone(), "-o".into(), "-".into()],
            "-o -: animate writes a file (an APNG or a GIF, by the name's extension); give a file name",
        ),
        (
            vec!["compare".into(), root.join("tests/golden/kind-line.png").to_str().unwrap().into(), root.join("tests/golden/kind-line.png").to_str().unwrap().into(), "--diff".into(), "-".into()],
            "--diff -: stdout carries the verdict; give a file name",
        ),
    ];
    for (args, message) in &refused {
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let o = run(&args);
        assert!(!o.status.success(), "{args:?}: accepted");
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
    let left: Vec<_> = std::fs::read_dir(cwd.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "points.csv")
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// Issue 32 item 14: `--width W` / `--height H` scale a scene to that size (aspect kept;
/// with --scale or each other a usage error); without -o or --out-dir the message names
/// both; `check` says when a canvas gives one side and the other is the default.
#[test]
fn render_to_a_pixel_size_and_canvas_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let at = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let ex = "scenes/fig-4-15-cubic.toml";
    let scene =
        vkcurves::Scene::load(Path::new(env!("CARGO_MANIFEST_DIR")).join(ex).as_path()).unwrap();
    let (w, h) = (scene.canvas.width, scene.canvas.height);
    for (flag, value, want) in [
        ("--width", 200, (200, 200 * h / w)),
        ("--height", 300, (300 * w / h, 300)),
    ] {
        let o = vkcurves(&["render", ex, flag, &value.to_string(), "-o", &at("s.png")]);
        assert!(o.status.success(), "{flag}: {}", stderr(&o));
        let (img, _) = vkcurves::io::read_png(Path::new(&at("s.png"))).unwrap();
        assert_eq!(img.dimensions(), want, "{flag} {value}");
        // The same pixels as the --scale it stands for.
        let scale = (value as f32 / if flag == "--width" { w } else { h } as f32).to_string();
        let o = vkcurves(&["render", ex, "--scale", &scale, "-o", &at("k.png")]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(img == vkcurves::io::read_png(Path::new(&at("k.png"))).unwrap().0);
    }
    for args in [
        vec![
            "render", ex, "--width", "200", "--scale", "2", "-o", "x.png",
        ],
        vec![
            "render", ex, "--width", "200", "--height", "100", "-o", "x.png",
        ],
    ] {
        let o = vkcurves(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
    }
    let o = vkcurves(&["render", ex]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "render needs -o OUT.png (or OUT.svg, or - for a PNG on stdout) for one scene, or \
             --out-dir DIR to write each scene as DIR/NAME.png"
        ),
        "{}",
        stderr(&o)
    );
    let partial = dir.path().join("partial.toml");
    std::fs::write(
        &partial,
        "[canvas]\nwidth = 400\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n",
    )
    .unwrap();
    let o = vkcurves(&["check", partial.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o).trim(),
        format!(
            "vkcurves: note: {}: the canvas gives its width but not its height, which is the \
             default 600: the image is 400x600 pixels (the defaults are 800x600)",
            partial.display()
        )
    );
}

/// Issue 32 item 17: messages. `fit` prints distances a person reads, no corners for a
/// Catmull-Rom fit, "1 segment" and the palette's #1f77b4; `offset` says "1 cubic";
/// `--msaa 8` is the flag's error, not the scene's; `--curve` without `--at` shows render's
/// usage; `--corner-angle` outside (0, 180] is refused; `check` prints an exact 0 as `0`; an
/// output over a read-only file is refused and the file kept.
#[test]
fn messages_a_person_reads() {
    let dir = tempfile::tempdir().unwrap();
    let at = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let points = at("points.csv");
    let rows: String = (0..50)
        .map(|i| {
            let t = f64::from(i) / 49.0;
            format!("{},{}\n", 4.0 * t, (3.0 * t).sin())
        })
        .collect();
    std::fs::write(&points, rows).unwrap();
    let o = vkcurves(&["fit", &points, "-o", &at("f.toml")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = stdout(&o);
    assert!(!line.contains("e-"), "{line}");
    let re_corners = line.trim_end().ends_with(" corners") || line.trim_end().ends_with(" corner");
    assert!(re_corners, "{line}");
    let written = std::fs::read_to_string(at("f.toml")).unwrap();
    assert!(written.contains("#1f77b4"), "{written}");
    let o = vkcurves(&["fit", &points, "--kind", "catmull-rom", "-o", &at("c.toml")]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("corner"), "{}", stdout(&o));
    for bad in ["-5", "nan", "720", "0"] {
        let o = vkcurves(&["fit", &points, "--corner-angle", bad, "-o", &at("x.toml")]);
        assert_eq!(o.status.code(), Some(1), "{bad}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("a turning angle in degrees, above 0 and at most 180"),
            "{bad}: {}",
            stderr(&o)
        );
    }
    let line = dir.path().join("line.toml");
    std::fs::write(
        &line,
        "[canvas]\nwidth = 100\nheight = 100\n[[curve]]\nkind = \"line\"\npoints = [[10, 10], [90, 90]]\n",
    )
    .unwrap();
    let o = vkcurves(&[
        "offset",
        line.to_str().unwrap(),
        "--distance",
        "2",
        "-o",
        &at("o.toml"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).trim(), "curve 0: 1 cubic");
    let o = vkcurves(&[
        "render",
        "scenes/fig-4-15-cubic.toml",
        "--msaa",
        "8",
        "-o",
        &at("m.png"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("vkcurves: error: --msaa 8: this device offers 1"),
        "{}",
        stderr(&o)
    );
    let o = vkcurves(&[
        "render",
        "scenes/fig-4-15-cubic.toml",
        "--curve",
        "0",
        "-o",
        &at("m.png"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Usage: vkcurves render"),
        "{}",
        stderr(&o)
    );
    let o = vkcurves(&["check", "scenes/fig-4-16-spline.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("0.0000e0"), "{}", stdout(&o));
    // A read-only output is kept.
    let kept = at("kept.png");
    std::fs::write(&kept, "mine").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&kept, std::fs::Permissions::from_mode(0o444)).unwrap();
        let o = vkcurves(&["render", "scenes/fig-4-15-cubic.toml", "-o", &kept]);
        assert_eq!(o.status.code(), Some(1));
        assert!(
            stderr(&o).contains("is read-only; refusing to replace it"),
            "{}",
            stderr(&o)
        );
        assert_eq!(std::fs::read_to_string(&kept).unwrap(), "mine");
    }
}
