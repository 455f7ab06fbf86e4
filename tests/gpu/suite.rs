//! `vkcurves test DIR`, run as a user would: the built binary on small suites in temporary
//! directories (tiny canvases, so each run is quick).

use std::path::Path;
use std::process::{Command, Output};

fn vkcurves(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(args)
        .env("VKCURVES_VALIDATION", "1")
        .current_dir(cwd)
        .output()
        .expect("run vkcurves")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited")
}

/// A 16x16 scene: one diagonal line of `color`.
fn scene(color: &str) -> String {
    format!(
        "[canvas]\nwidth = 16\nheight = 16\n\n[[curve]]\nkind = \"line\"\npoints = [[2, 2], [14, 12]]\ncolor = \"{color}\"\nwidth = 3\n"
    )
}

fn write(dir: &Path, name: &str, text: &str) {
    let path = dir.join(name);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// The JUnit file parses as XML; returns (testcase name, "failure"/"error"/"") per case.
fn junit_cases(path: &Path) -> Vec<(String, String)> {
    let xml = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{e}: {xml}"));
    doc.descendants()
        .filter(|n| n.has_tag_name("testcase"))
        .map(|n| {
            let verdict = n
                .children()
                .find(|c| c.has_tag_name("failure") || c.has_tag_name("error"))
                .map_or("", |c| c.tag_name().name());
            (n.attribute("name").unwrap().to_string(), verdict.into())
        })
        .collect()
}

/// Missing references, bless, pass, a failing case (the negative control), a corrupt
/// reference, and bless again writing exactly the failing ones; JUnit and HTML each time.
#[test]
fn suite_lifecycle() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("suite");
    write(&dir, "a.toml", &scene("#1f77b4"));
    // A [test] table: `render` ignores it (checked below).
    write(
        &dir,
        "b.toml",
        &format!(
            "{}\n[test]\nthreshold = 0\nreason = \"exact\"\n",
            scene("#000000")
        ),
    );
    write(
        &dir,
        "sub/c.toml",
        "[test]\nscene = \"../a.toml\"\nmsaa = 4\n",
    );
    let cwd = tmp.path();
    let refs = ["suite/a.png", "suite/b.png", "suite/sub/c.png"].map(|r| cwd.join(r));

    // No references yet: every case fails with the command that blesses it; nothing written.
    let o = vkcurves(&["test", "suite"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert!(
        out.contains("missing reference")
            && out.contains("`vkcurves test suite --bless --filter==sub/c`"),
        "{out}"
    );
    assert!(out.contains("0 passed, 3 failed, 0 errors"), "{out}");
    assert!(refs.iter().all(|r| !r.exists()));
    assert!(cwd.join("target/vkcurves-test/sub/c-actual.png").is_file());

    let o = vkcurves(&["test", "suite", "--bless"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}{}", text(&o.stderr));
    assert_eq!(out.matches("BLESSED").count(), 3, "{out}");
    assert!(out.contains("was missing: wrote suite/sub/c.png"), "{out}");
    assert!(refs.iter().all(|r| r.is_file()));

    let o = vkcurves(
        &[
            "test", "suite", "--junit", "r.xml", "--html", "r.html", "--jobs", "3",
        ],
        cwd,
    );
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}{}", text(&o.stderr));
    assert!(
        out.contains("PASS    b: 0 of 256 px differ by more than 0"),
        "{out}"
    );
    assert!(out.contains("3 passed, 0 failed, 0 errors"), "{out}");
    let all_pass: Vec<(String, String)> = ["a", "b", "sub/c"]
        .iter()
        .map(|n| (n.to_string(), String::new()))
        .collect();
    assert_eq!(junit_cases(&cwd.join("r.xml")), all_pass);
    let page = std::fs::read_to_string(cwd.join("r.html")).unwrap();
    assert_eq!(page.matches("<details>").count(), 3);
    let o = vkcurves(&["test", "suite", "--metric", "flip"], cwd);
    assert_eq!(code(&o), 0, "{}{}", text(&o.stdout), text(&o.stderr));
    assert!(text(&o.stdout).contains("FLIP mean error 0.00000"));

    // `render` draws a case file with a [test] table: the same pixels as its reference.
    let o = vkcurves(&["render", "suite/b.toml", "-o", "b.png"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let (rendered, _) = vkcurves::io::read_png(&cwd.join("b.png")).unwrap();
    let (reference, _) = vkcurves::io::read_png(&refs[1]).unwrap();
    assert_eq!(rendered, reference);

    // The negative control: a changed scene fails, with images and both reports.
    write(
        &dir,
        "b.toml",
        &format!("{}\n[test]\nthreshold = 0\n", scene("#d62728")),
    );
    let o = vkcurves(
        &["test", "suite", "--junit", "r.xml", "--html", "r.html"],
        cwd,
    );
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert!(out.contains("FAIL    b: "), "{out}");
    assert!(out.contains("target/vkcurves-test/b-diff.png"), "{out}");
    // Issue 32 item 16: the summary says where the default --out is.
    let real = std::fs::canonicalize(cwd)
        .unwrap()
        .join("target/vkcurves-test");
    assert!(
        out.contains(&format!(
            "failure images are in target/vkcurves-test (under the working directory: {}); ",
            real.display()
        )),
        "{out}"
    );
    let mut want = all_pass.clone();
    want[1].1 = "failure".into();
    assert_eq!(junit_cases(&cwd.join("r.xml")), want);
    let page = std::fs::read_to_string(cwd.join("r.html")).unwrap();
    assert!(
        page.contains("<span class=\"FAIL\">FAIL</span> b</h2>"),
        "{page}"
    );
    // Each image once: b's expected, actual and diff, and the two passing thumbnails.
    assert_eq!(page.matches("data:image/png;base64,").count(), 5);
    for k in ["expected", "actual", "diff"] {
        assert!(cwd
            .join(format!("target/vkcurves-test/b-{k}.png"))
            .is_file());
    }
    let o = vkcurves(&["test", "suite", "--metric", "flip", "--filter", "b"], cwd);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));

    // A corrupt reference is an error (exit 1), not a panic.
    std::fs::write(&refs[0], b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let o = vkcurves(&["test", "suite", "--junit", "r.xml"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert!(
        out.contains("ERROR   a: suite/a.png: not a readable PNG"),
        "{out}"
    );
    assert!(!text(&o.stderr).contains("panicked"));
    want[0].1 = "error".into();
    assert_eq!(junit_cases(&cwd.join("r.xml")), want);

    // --bless writes exactly the failing and unreadable ones.
    let c_before = std::fs::read(&refs[2]).unwrap();
    let o = vkcurves(&["test", "suite", "--bless"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}{}", text(&o.stderr));
    let blessed: Vec<&str> = out.lines().filter(|l| l.starts_with("BLESSED")).collect();
    assert_eq!(blessed.len(), 2, "{out}");
    assert!(blessed[0].contains("a: was unreadable") && blessed[1].contains("b: was failing"));
    assert_eq!(std::fs::read(&refs[2]).unwrap(), c_before);
    let o = vkcurves(&["test", "suite"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
}

/// Usage and setup errors exit 2 with one line on stderr, and write nothing.
#[test]
fn suite_setup_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    write(&dir, "a.toml", &scene("#000000"));
    let one_line = |args: &[&str], want: &str| {
        let o = vkcurves(args, cwd);
        let err = text(&o.stderr);
        assert_eq!(code(&o), 2, "{args:?}: {err}{}", text(&o.stdout));
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(want), "{args:?}: {err}");
    };
    one_line(
        &["test", "nowhere"],
        "vkcurves: error: nowhere: not a directory",
    );
    write(&dir, "a.png", "placeholder");
    one_line(
        &["test", "s", "--junit", "s/a.png"],
        "--junit s/a.png: that is a case, scene or reference",
    );
    one_line(
        &["test", "s", "--html", "./s/../s/a.toml"],
        "that is a case, scene or reference",
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("a.png")).unwrap(),
        "placeholder"
    );
    one_line(&["test", "s", "--out", "s/images"], "is inside the suite");
    one_line(
        &["test", "s", "--out", "/dev/null"],
        "vkcurves: error: --out /dev/null: not a directory",
    );
    // clap's usage error: its line and the --help hint.
    let o = vkcurves(&["test", "s", "--jobs", "0"], cwd);
    assert_eq!(code(&o), 2);
    assert!(text(&o.stderr).starts_with("error: invalid value '0' for '--jobs <N>'"));
    one_line(
        &["test", "s", "--filter", "zzz"],
        "no case matches the filter \"zzz\"",
    );
    write(&dir, "vkcurves-test.toml", "budget = -3\n");
    one_line(&["test", "s"], "s/vkcurves-test.toml:1:10: budget must be");
    std::fs::remove_file(dir.join("vkcurves-test.toml")).unwrap();
    let o = vkcurves(&["test", "s", "--shard", "3/2"], cwd);
    assert_eq!(code(&o), 2);
    assert!(
        text(&o.stderr).starts_with(
            "error: invalid value '3/2' for '--shard <I/N>': a shard is I/N with 1 <= I <= N"
        ),
        "{}",
        text(&o.stderr)
    );
    one_line(
        &["test", "s", "--json", "r.json", "--html", "./r.json"],
        "--json and --html name the same file ./r.json",
    );
    assert!(!cwd.join("target").exists());
    assert!(!cwd.join("r.json").exists());
}

/// Hostile suites (found by testing the binary): a FIFO as a reference or defaults file is
/// refused instead of blocking, a report path that would become a case is refused, a case
/// that is not TOML is that case's error (exit 1), and control characters in a case name
/// stay on its line.
#[test]
fn odd_files_in_suites_are_handled() {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path();
    let s = cwd.join("s");
    std::fs::create_dir(&s).unwrap();
    let scene = "[canvas]\nwidth = 16\nheight = 16\n[[curve]]\nkind = \"line\"\npoints = [[1, 1], [15, 15]]\n";
    std::fs::write(s.join("a.toml"), scene).unwrap();
    let fifo = |p: &std::path::Path| {
        assert!(std::process::Command::new("mkfifo")
            .arg(p)
            .status()
            .unwrap()
            .success());
    };
    fifo(&s.join("a.png"));
    let o = vkcurves(&["test", "s", "--out", "out"], cwd);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("not a regular file"),
        "{}",
        text(&o.stdout)
    );
    std::fs::remove_file(s.join("a.png")).unwrap();
    fifo(&s.join("vkcurves-test.toml"));
    let o = vkcurves(&["test", "s", "--out", "out"], cwd);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("not a regular file"),
        "{}",
        text(&o.stderr)
    );
    std::fs::remove_file(s.join("vkcurves-test.toml")).unwrap();
    let o = vkcurves(&["test", "s", "--out", "out", "--junit", "s/zz.toml"], cwd);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(!s.join("zz.toml").exists());
    std::fs::write(s.join("broken.toml"), "this is = = not toml").unwrap();
    std::fs::write(s.join("evil\nPASS    fake.toml"), scene).unwrap();
    let o = vkcurves(&["test", "s", "--out", "out"], cwd);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.lines().any(|l| l.starts_with("ERROR   broken")),
        "{out}"
    );
    assert!(!out.lines().any(|l| l.starts_with("PASS    fake")), "{out}");
}

/// A TOML error inside a case's `[test]` table (the scene itself loads: the table-by-table
/// parser skips `[test]`) is that case's ERROR at its place, exit 1, with the rest of the
/// suite run; it is never judged by the suite's defaults (here a 50% budget, which passes
/// the changed color this case asks to match exactly), and `--bless` does not write it.
#[test]
fn a_bad_test_table_is_the_cases_error() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    write(&dir, "vkcurves-test.toml", "budget = \"50%\"\n");
    write(&dir, "a.toml", &scene("#000000"));
    write(&dir, "x.toml", &scene("#000000"));
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 0, "{}{}", text(&o.stdout), text(&o.stderr));
    let bad = format!(
        "{}\n[test]\nbudget = 0\nthreshold = 0\nreason = \"unclosed\n",
        scene("#1f77b4")
    );
    write(&dir, "x.toml", &bad);
    for args in [&["test", "s"][..], &["test", "s", "--bless"]] {
        let o = vkcurves(args, cwd);
        let out = text(&o.stdout);
        assert_eq!(code(&o), 1, "{args:?}: {out}{}", text(&o.stderr));
        assert!(
            out.contains("ERROR   x: s/x.toml:14:19: invalid basic string"),
            "{args:?}: {out}"
        );
        assert!(out.contains("PASS    a: "), "{out}");
        assert!(out.contains("1 passed, 0 failed, 1 error"), "{out}");
    }
    // Without a reference, --bless still writes nothing for it.
    std::fs::remove_file(dir.join("x.png")).unwrap();
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("ERROR   x: s/x.toml:14:19: "));
    assert!(!dir.join("x.png").exists());
}

/// A decompression bomb as a reference (16384x16384 in about 260 KB, 1.3 GB decoded): the
/// header alone makes it a size mismatch, under a 1 GiB address-space cap that decoding it
/// would blow; no panic, the failure images are the render's only, and `--bless` replaces it.
#[test]
fn a_huge_reference_is_a_size_mismatch_without_decoding() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    write(&dir, "a.toml", &scene("#000000"));
    crate::common::write_zeros_png(&dir.join("a.png"), 16384, 16384);
    let o = crate::common::vkcurves_capped(1 << 20, cwd, &["test", "s", "--out", "out"]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(code(&o), 1, "{out}{err}");
    assert!(
        out.contains("FAIL    a: size changed: the reference is 16384x16384, the render 16x16"),
        "{out}"
    );
    assert!(out.contains("if the change is intended, bless it"), "{out}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(cwd.join("out/a-actual.png").is_file());
    assert!(!cwd.join("out/a-expected.png").exists());
    let o = crate::common::vkcurves_capped(1 << 20, cwd, &["test", "s", "--bless"]);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}{}", text(&o.stderr));
    assert!(out.contains("BLESSED a: was failing"), "{out}");
    let (reference, _) = vkcurves::io::read_png(&dir.join("a.png")).unwrap();
    assert_eq!(reference.dimensions(), (16, 16));
}

/// `test` checks its writes to stdout like every command: a full disk is `writing to
/// stdout: ...` on one line and exit 2, with and without `--bless` (whose references are
/// still written: the run goes on, the error comes at the end).
#[test]
fn a_full_stdout_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    write(&cwd.join("s"), "a.toml", &scene("#000000"));
    for args in [&["test", "s", "--bless"][..], &["test", "s"]] {
        let o = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
            .args(args)
            .current_dir(cwd)
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        let err = text(&o.stderr);
        assert_eq!(code(&o), 2, "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with("vkcurves: error: writing to stdout: No space left on device"),
            "{err}"
        );
        assert!(cwd.join("s/a.png").is_file(), "{args:?}");
    }
}

/// The run's images under `--out` are its own: a `--junit`/`--html` path that is one of them
/// is refused (exit 2, one line, the image kept), a run first removes the stale images of
/// the cases it runs (others stay), and an `--out` above the suite where a case would write
/// into it is refused.
#[test]
fn reports_and_stale_images_never_pose_as_failure_images() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    write(&cwd.join("s"), "a.toml", &scene("#000000"));
    write(&cwd.join("s"), "b.toml", &scene("#ff0000"));
    write(cwd, "out/a-actual.png", "an old failure");
    for flag in ["--html", "--junit"] {
        let o = vkcurves(
            &["test", "s", "--out", "out", flag, "out/./a-actual.png"],
            cwd,
        );
        let err = text(&o.stderr);
        assert_eq!(code(&o), 2, "{err}{}", text(&o.stdout));
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains(&format!(
                "{flag} out/./a-actual.png: the run writes a failure image there"
            )),
            "{err}"
        );
    }
    assert_eq!(
        std::fs::read_to_string(cwd.join("out/a-actual.png")).unwrap(),
        "an old failure"
    );
    let o = vkcurves(&["test", "s", "--bless", "--filter", "a"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    for k in ["expected", "diff"] {
        write(cwd, &format!("out/a-{k}.png"), "an old failure");
    }
    write(cwd, "out/b-diff.png", "not run");
    write(cwd, "out/notes.png", "not a failure image");
    let o = vkcurves(&["test", "s", "--out", "out", "--filter=a"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    let mut left: Vec<String> = std::fs::read_dir(cwd.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["b-diff.png", "notes.png"]);
    // --out . above the suite s, whose case s/x would write s/x-actual.png into it.
    write(&cwd.join("s"), "s/x.toml", &scene("#000000"));
    let o = vkcurves(&["test", "s", "--out", "."], cwd);
    let err = text(&o.stderr);
    assert_eq!(code(&o), 2, "{err}");
    assert!(
        err.contains("the failure image") && err.contains("would be inside the suite s"),
        "{err}"
    );
}

/// The printed bless commands work when pasted into a POSIX shell (spaces, `;`, quotes, a
/// DIR that starts with `-`): each blesses what it says and nothing else. Names that are not
/// UTF-8 get no command (the runner says so) and never share a failure image.
#[test]
fn printed_bless_commands_run_in_a_shell() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = "-my suite; 'q' \"x\"";
    write(&cwd.join(dir), "a b;c'd.toml", &scene("#000000"));
    write(&cwd.join(dir), "a b.toml", &scene("#ff0000"));
    let o = vkcurves(&["test", "--out", "out", "--", dir], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    let quoted = |line: &str| line.split('`').nth(1).unwrap().to_string();
    let one = quoted(
        out.lines()
            .find(|l| l.contains("a b;c'd: missing"))
            .unwrap(),
    );
    let all = quoted(out.lines().last().unwrap());
    let bin = Path::new(env!("CARGO_BIN_EXE_vkcurves")).parent().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let sh = |command: &str| {
        let o = Command::new("sh")
            .args(["-c", command])
            .env("PATH", &path)
            .env("VKCURVES_VALIDATION", "1")
            .current_dir(cwd)
            .output()
            .unwrap();
        assert_eq!(
            code(&o),
            0,
            "{command}: {}{}",
            text(&o.stdout),
            text(&o.stderr)
        );
        text(&o.stdout)
    };
    let blessed = sh(&one);
    assert_eq!(blessed.matches("BLESSED").count(), 1, "{one}: {blessed}");
    assert!(cwd.join(dir).join("a b;c'd.png").is_file());
    assert!(!cwd.join(dir).join("a b.png").exists(), "{one}");
    let blessed = sh(&all);
    assert_eq!(blessed.matches("BLESSED").count(), 1, "{all}: {blessed}");
    assert!(cwd.join(dir).join("a b.png").is_file(), "{all}");

    use std::os::unix::ffi::OsStrExt;
    let u = cwd.join("u");
    std::fs::create_dir(&u).unwrap();
    for (byte, color) in [(0xff, "#000000"), (0xfe, "#ff0000")] {
        let name = [b'a', byte, b'.', b't', b'o', b'm', b'l'];
        std::fs::write(u.join(std::ffi::OsStr::from_bytes(&name)), scene(color)).unwrap();
    }
    let o = vkcurves(&["test", "u", "--out", "uout"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert_eq!(
        out.matches("the runner cannot print a pasteable command")
            .count(),
        2,
        "{out}"
    );
    let mut images: Vec<Vec<u8>> = std::fs::read_dir(cwd.join("uout"))
        .unwrap()
        .map(|e| e.unwrap().file_name().as_bytes().to_vec())
        .collect();
    images.sort();
    assert_eq!(images, [&b"a\xfe-actual.png"[..], b"a\xff-actual.png"]);
}

/// This run's driver tag, as `NAME@DRIVER.png` spells it.
fn driver_tag() -> String {
    vkcurves::suite::driver_tag(&crate::common::gpu().ctx.info().driver_name)
}

/// The lines of `out` that start with `verdict`.
fn lines_of<'a>(out: &'a str, verdict: &str) -> Vec<&'a str> {
    out.lines().filter(|l| l.starts_with(verdict)).collect()
}

/// Rewrites the PNG at `path` with `edit` applied to its pixels and `driver` as its driver
/// chunk (a reference "made" elsewhere).
fn forge(path: &Path, driver: &str, edit: impl Fn(&mut image::RgbaImage)) {
    let (mut img, _) = vkcurves::io::read_png(path).unwrap();
    edit(&mut img);
    vkcurves::io::write_png_atomic(
        path,
        &img,
        &[("vkcurves-driver", driver)],
        vkcurves::io::PngCompression::Fast,
    )
    .unwrap();
}

const RADV: &str = "AMD Radeon RX 7600 (RADV NAVI33), radv Mesa 24.2.0";

/// A copy of tests/golden moved elsewhere: every `scene = "../../scenes/..."` pointer breaks.
/// One run reports each as that case's ERROR at file:line:col (a tidy path, no `..`), runs
/// the rest (which pass), exits 1 and still writes the JUnit, JSON and HTML reports.
#[test]
fn a_moved_copy_reports_every_broken_pointer() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let copy = cwd.join("elsewhere/golden");
    std::fs::create_dir_all(&copy).unwrap();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut broken = Vec::new();
    for entry in std::fs::read_dir(&golden).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, copy.join(path.file_name().unwrap())).unwrap();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        if text.contains("scene = \"../../") {
            broken.push(path.file_stem().unwrap().to_str().unwrap().to_string());
        }
    }
    broken.sort();
    assert!(broken.len() >= 10, "{broken:?}");
    let o = vkcurves(
        &[
            "test",
            "elsewhere/golden",
            "--junit",
            "r.xml",
            "--json",
            "r.json",
            "--html",
            "r.html",
            "--out",
            "out",
        ],
        cwd,
    );
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    let errors = lines_of(&out, "ERROR");
    assert_eq!(errors.len(), broken.len(), "{out}");
    for (line, name) in errors.iter().zip(&broken) {
        let head = format!("ERROR   {name}: elsewhere/golden/{name}.toml:");
        assert!(line.starts_with(&head), "{line}");
        // The pointer's path tidied: elsewhere/golden/../../scenes/NAME.toml.
        assert!(line.contains(": scene scenes/"), "{line}");
        assert!(line.ends_with(".toml: no such file"), "{line}");
    }
    let cases = std::fs::read_dir(&golden)
        .unwrap()
        .filter(|e| {
            let p = e.as_ref().unwrap().path();
            p.extension().is_some_and(|x| x == "toml") && !p.ends_with("vkcurves-test.toml")
        })
        .count();
    assert_eq!(lines_of(&out, "PASS").len(), cases - broken.len(), "{out}");
    let junit = junit_cases(&cwd.join("r.xml"));
    assert_eq!(junit.len(), cases);
    assert_eq!(
        junit.iter().filter(|(_, v)| v == "error").count(),
        broken.len()
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cwd.join("r.json")).unwrap()).unwrap();
    assert_eq!(json["summary"]["errors"], broken.len());
    let page = std::fs::read_to_string(cwd.join("r.html")).unwrap();
    assert!(!page.contains("/../"), "paths on the page are tidy");
    for name in &broken {
        assert!(
            page.contains(&format!("<span class=\"ERROR\">ERROR</span> {name}</h2>")),
            "{name}"
        );
    }
}

/// Broken cases of every kind are that case's ERROR and the run goes on: a corrupt reference
/// (whose render is shown, with the command that blesses it), a dangling symlink as a
/// reference (said to be one, not "missing"), a pointer to a missing scene, a bad [test]
/// value, a scene that does not load. The good case passes; every report is written.
#[test]
fn broken_cases_are_errors_and_the_run_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    for name in ["ok", "corrupt", "dangling"] {
        write(&dir, &format!("{name}.toml"), &scene("#000000"));
    }
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    std::fs::write(dir.join("corrupt.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    std::fs::remove_file(dir.join("dangling.png")).unwrap();
    std::os::unix::fs::symlink("nowhere.png", dir.join("dangling.png")).unwrap();
    write(&dir, "pointer.toml", "[test]\nscene = \"gone.toml\"\n");
    write(
        &dir,
        "value.toml",
        &format!("{}\n[test]\nbudget = -3\n", scene("#000000")),
    );
    write(&dir, "unloadable.toml", "[[curve]]\nkind = \"spiral\"\n");
    let args = [
        "test", "s", "--out", "out", "--junit", "r.xml", "--json", "r.json", "--html", "r.html",
    ];
    let o = vkcurves(&args, cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert!(out.contains("1 passed, 0 failed, 5 errors"), "{out}");
    let line = |name: &str| {
        out.lines()
            .find(|l| l.starts_with(&format!("ERROR   {name}: ")))
            .unwrap_or_else(|| panic!("{name}: {out}"))
            .to_string()
    };
    let corrupt = line("corrupt");
    assert!(
        corrupt.contains("s/corrupt.png: not a readable PNG")
            && corrupt.contains("see out/corrupt-actual.png")
            && corrupt.contains("the render is fine: if it is right, bless it with `vkcurves test s --bless --filter==corrupt`"),
        "{corrupt}"
    );
    assert!(cwd.join("out/corrupt-actual.png").is_file());
    let dangling = line("dangling");
    assert!(
        dangling
            .contains("s/dangling.png: a dangling symlink (to nowhere.png, which does not exist)")
            && !dangling.contains("missing")
            && !dangling.contains("bless it"),
        "{dangling}"
    );
    assert!(
        line("pointer").contains("s/pointer.toml:2:9: scene s/gone.toml: no such file"),
        "{out}"
    );
    assert!(
        line("value").contains("s/value.toml:12:10: budget must be"),
        "{out}"
    );
    assert!(line("unloadable").contains("s/unloadable.toml:"), "{out}");
    assert!(out.contains("PASS    ok: "), "{out}");
    let junit = junit_cases(&cwd.join("r.xml"));
    assert_eq!(junit.iter().filter(|(_, v)| v == "error").count(), 5);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cwd.join("r.json")).unwrap()).unwrap();
    assert_eq!(json["summary"]["errors"], 5);
    // The page shows the corrupt case's render and its bless command.
    let page = std::fs::read_to_string(cwd.join("r.html")).unwrap();
    let at = page
        .find("<span class=\"ERROR\">ERROR</span> corrupt</h2>")
        .unwrap();
    let section = &page[at..at + page[at..].find("</section>").unwrap()];
    assert!(
        section.contains("data-img=")
            && section.contains("actual: <code><span class=\"w\">out/corrupt-actual.png"),
        "{section}"
    );
    assert!(section.contains("--filter==corrupt`"), "{section}");
    // --bless: the corrupt reference is written; the dangling link is not replaced.
    let o = vkcurves(&["test", "s", "--bless", "--out", "out"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}");
    assert!(out.contains("BLESSED corrupt: was unreadable"), "{out}");
    assert!(out.contains("ERROR   dangling: blessing failed: "), "{out}");
    assert!(std::fs::symlink_metadata(dir.join("dangling.png"))
        .unwrap()
        .is_symlink());
}

/// `--bless missing` writes only missing references, `--bless` (changed) missing, failing
/// and unreadable ones, `--bless all` every case's.
#[test]
fn bless_modes() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    write(&dir, "b.toml", &scene("#000000"));
    write(&dir, "c.toml", &scene("#000000"));
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    write(&dir, "a.toml", &scene("#000000"));
    write(&dir, "b.toml", &scene("#ff0000"));
    write(&dir, "d.toml", &scene("#000000"));
    std::fs::write(dir.join("d.png"), "garbage").unwrap();
    let b_before = std::fs::read(dir.join("b.png")).unwrap();

    let o = vkcurves(&["test", "s", "--bless", "missing"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}");
    let blessed = lines_of(&out, "BLESSED");
    assert_eq!(blessed.len(), 1, "{out}");
    assert!(
        blessed[0].starts_with("BLESSED a: was missing: wrote s/a.png ("),
        "{out}"
    );
    assert!(
        out.contains("FAIL    b: ") && out.contains("ERROR   d: "),
        "{out}"
    );
    assert_eq!(std::fs::read(dir.join("b.png")).unwrap(), b_before);
    assert_eq!(std::fs::read(dir.join("d.png")).unwrap(), b"garbage");

    let o = vkcurves(&["test", "s", "--bless"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}");
    let blessed = lines_of(&out, "BLESSED");
    assert_eq!(blessed.len(), 2, "{out}");
    assert!(blessed[0].starts_with("BLESSED b: was failing"), "{out}");
    assert!(blessed[1].starts_with("BLESSED d: was unreadable"), "{out}");
    assert_eq!(lines_of(&out, "PASS").len(), 2, "{out}");

    let o = vkcurves(&["test", "s", "--bless=all"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}");
    let blessed = lines_of(&out, "BLESSED");
    assert_eq!(blessed.len(), 4, "{out}");
    assert!(
        blessed
            .iter()
            .all(|l| l.contains(": was passing: wrote s/")),
        "{out}"
    );
    // A mode that does not exist is a usage error.
    let o = vkcurves(&["test", "s", "--bless", "some"], cwd);
    assert_eq!(code(&o), 2);
}

/// Per-driver references: a `NAME.png` recorded with another driver (a forged chunk) makes
/// `--bless` write `NAME@DRIVER.png` beside it, which later runs use (the line says so);
/// `--bless-default` writes `NAME.png` instead; another driver's `NAME@radv.png` is not used
/// here. With it, an ignore region: a change inside it passes, one outside fails, and a
/// region outside the image is the case's ERROR at file:line:col, not blessed.
#[test]
fn per_driver_references_and_ignore_regions() {
    let tag = driver_tag();
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    write(&dir, "a.toml", &scene("#000000"));
    write(&dir, "b.toml", &scene("#000000"));
    let ignore = |region: &str| {
        format!(
            "{}\n[test]\nthreshold = 0\nbudget = 0\nignore = [{region}]\n",
            scene("#000000")
        )
    };
    write(&dir, "c.toml", &ignore("[0, 0, 6, 16]"));
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    let smudge = |img: &mut image::RgbaImage| {
        for y in 5..9 {
            img.put_pixel(8, y, image::Rgba([0, 200, 0, 255]));
        }
    };
    let per_driver = |name: &str| dir.join(format!("{name}@{tag}.png"));
    // a.png and b.png "made" on RADV, and different.
    forge(&dir.join("a.png"), RADV, smudge);
    forge(&dir.join("b.png"), RADV, smudge);
    let a_forged = std::fs::read(dir.join("a.png")).unwrap();
    let o = vkcurves(&["test", "s", "--out", "out"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}");
    assert!(
        out.contains(&format!(
            "; reference s/a.png; the reference was made with \"{RADV}\""
        )),
        "{out}"
    );
    let o = vkcurves(&["test", "s", "--bless", "--filter==a"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}");
    assert!(
        out.contains(&format!("BLESSED a: was failing: wrote s/a@{tag}.png")),
        "{out}"
    );
    assert_eq!(std::fs::read(dir.join("a.png")).unwrap(), a_forged);
    let o = vkcurves(
        &["test", "s", "--bless", "--bless-default", "--filter==b"],
        cwd,
    );
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}");
    assert!(
        out.contains("BLESSED b: was failing: wrote s/b.png"),
        "{out}"
    );
    assert!(!per_driver("b").exists());
    // Another driver's reference is not this one's.
    std::fs::write(dir.join("b@radv.png"), "not for this driver").unwrap();
    let o = vkcurves(&["test", "s"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}");
    assert!(
        out.contains(&format!("PASS    a: 0 of 256 px differ by more than 2 (allowed 0), max channel difference 0; reference s/a@{tag}.png")),
        "{out}"
    );
    assert!(
        out.contains("PASS    b: ") && out.contains("; reference s/b.png"),
        "{out}"
    );
    // A per-driver reference in use is the one blessed, even with --bless-default.
    forge(&per_driver("a"), RADV, smudge);
    let o = vkcurves(
        &["test", "s", "--bless", "--bless-default", "--filter==a"],
        cwd,
    );
    let out = text(&o.stdout);
    assert!(out.contains(&format!("wrote s/a@{tag}.png")), "{out}");
    assert_eq!(std::fs::read(dir.join("a.png")).unwrap(), a_forged);

    // c: its reference this driver's, NAME.png another driver's; the column x < 6 ignored.
    std::fs::rename(dir.join("c.png"), per_driver("c")).unwrap();
    std::fs::copy(dir.join("a.png"), dir.join("c.png")).unwrap();
    forge(&per_driver("c"), &format!("x, {tag} y"), |img| {
        for y in 0..16 {
            img.put_pixel(2, y, image::Rgba([0, 200, 0, 255]));
        }
    });
    let o = vkcurves(&["test", "s", "--filter==c"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 0, "{out}");
    assert!(
        out.contains(&format!("PASS    c: 0 of 160 px differ by more than 0 (allowed 0), max channel difference 0; 96 px ignored; reference s/c@{tag}.png")),
        "{out}"
    );
    // The negative control: the same change one column outside the region fails.
    forge(&per_driver("c"), "x", |img| {
        for y in 0..16 {
            img.put_pixel(6, y, image::Rgba([0, 200, 0, 255]));
        }
    });
    let o = vkcurves(&["test", "s", "--filter==c", "--out", "out"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}");
    assert!(out.contains("FAIL    c: 16 of 160 px differ"), "{out}");
    // The diff image has the region hatched.
    let (diff, _) = vkcurves::io::read_png(&cwd.join("out/c-diff.png")).unwrap();
    assert_eq!(diff.get_pixel(0, 0).0, [255, 0, 255, 255]);
    assert_eq!(diff.get_pixel(6, 0).0[..3], [255, 0, 0]);
    // A region that leaves the image: the case's ERROR at its place, not blessed.
    write(&dir, "c.toml", &ignore("[0, 0, 6, 16], [10, 0, 8, 16]"));
    let before = std::fs::read(per_driver("c")).unwrap();
    for bless in [false, true] {
        let mut args = vec!["test", "s", "--filter==c"];
        if bless {
            args.push("--bless");
        }
        let o = vkcurves(&args, cwd);
        let out = text(&o.stdout);
        assert_eq!(code(&o), 1, "{out}");
        assert!(
            out.contains("ERROR   c: s/c.toml:14:26: ignore region [10, 0, 8, 16] reaches outside the 16x16 image"),
            "{out}"
        );
    }
    assert_eq!(std::fs::read(per_driver("c")).unwrap(), before);
}

/// `--shard I/N`: the shards together run every case exactly once (their JUnit merged by
/// scripts/merge-junit.py, as the README's CI example does), and a case keeps its shard
/// when cases are added.
#[test]
fn shards_run_every_case_once() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    let names: Vec<String> = (0..12).map(|i| format!("sub{}/case-{i}", i % 3)).collect();
    for n in &names {
        write(&dir, &format!("{n}.toml"), &scene("#000000"));
    }
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    let shard = |i: u32, n: u32| {
        let junit = format!("shard-{i}.xml");
        let o = vkcurves(
            &[
                "test",
                "s",
                "--shard",
                &format!("{i}/{n}"),
                "--junit",
                &junit,
            ],
            cwd,
        );
        let out = text(&o.stdout);
        assert_eq!(code(&o), 0, "{out}{}", text(&o.stderr));
        let ran: Vec<String> = junit_cases(&cwd.join(&junit))
            .into_iter()
            .map(|(name, _)| name)
            .collect();
        assert!(
            out.starts_with(&format!("shard {i}/{n}: {} of the ", ran.len())),
            "{out}"
        );
        ran
    };
    let (one, two) = (shard(1, 2), shard(2, 2));
    assert!(!one.is_empty() && !two.is_empty(), "{one:?} {two:?}");
    let mut all: Vec<String> = one.iter().chain(&two).cloned().collect();
    all.sort();
    let mut want = names.clone();
    want.sort();
    assert_eq!(all, want, "every case exactly once");
    let merge = Command::new("python3")
        .args(["scripts/merge-junit.py"])
        .arg(cwd.join("merged.xml"))
        .args([cwd.join("shard-1.xml"), cwd.join("shard-2.xml")])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python3 (scripts/setup.sh installs it)");
    assert!(merge.status.success(), "{}", text(&merge.stderr));
    let mut merged: Vec<String> = junit_cases(&cwd.join("merged.xml"))
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    merged.sort();
    assert_eq!(merged, want);
    let xml = std::fs::read_to_string(cwd.join("merged.xml")).unwrap();
    assert!(xml.contains("tests=\"12\""), "{xml}");
    // New cases elsewhere do not move the old ones.
    for i in 12..20 {
        write(&dir, &format!("new/case-{i}.toml"), &scene("#000000"));
    }
    let o = vkcurves(&["test", "s", "--bless", "missing"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    let again = shard(1, 2);
    let old: Vec<String> = again
        .into_iter()
        .filter(|n| !n.starts_with("new/"))
        .collect();
    assert_eq!(old, one);
}

/// `--json FILE`: read back, it agrees with the run: verdicts, the reference used and who
/// made it, the metric and its threshold, ignored pixels, the images on disk, timings.
#[test]
fn json_report_reads_back() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    write(
        &dir,
        "a.toml",
        &format!(
            "{}\n[test]\nignore = [[0, 0, 4, 2]]\nreason = \"r\"\n",
            scene("#000000")
        ),
    );
    write(&dir, "b.toml", &scene("#000000"));
    write(&dir, "c.toml", &scene("#000000"));
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    write(&dir, "b.toml", &scene("#ff0000"));
    std::fs::write(dir.join("c.png"), "garbage").unwrap();
    let o = vkcurves(&["test", "s", "--json", "r.json", "--out", "out"], cwd);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}");
    assert!(out.contains("wrote r.json"), "{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cwd.join("r.json")).unwrap()).unwrap();
    assert_eq!(v["schema"], vkcurves::suite::report::JSON_SCHEMA);
    assert_eq!(v["suite"], "s");
    assert_eq!(v["driver_tag"], driver_tag());
    assert_eq!(v["metric"], "tolerance");
    assert_eq!(v["shard"], serde_json::Value::Null);
    assert_eq!(
        v["summary"],
        serde_json::json!({"cases": 3, "passed": 1, "failed": 1, "errors": 1, "blessed": 0})
    );
    let cases = v["cases"].as_array().unwrap();
    let (a, b, c) = (&cases[0], &cases[1], &cases[2]);
    assert_eq!((&a["name"], &a["verdict"]), (&"a".into(), &"pass".into()));
    assert_eq!(a["reference"]["path"], "s/a.png");
    assert_eq!(a["reference"]["per_driver"], false);
    let made_with = a["reference"]["made_with"].as_str().unwrap();
    assert!(made_with.contains(&format!(
        ", {} ",
        crate::common::gpu().ctx.info().driver_name
    )));
    assert_eq!(a["metric"]["kind"], "tolerance");
    assert_eq!(
        (&a["metric"]["pixels"], &a["metric"]["ignored"]),
        (&248.into(), &8.into())
    );
    assert_eq!(a["metric"]["differing"], 0);
    assert_eq!(a["ignore"], serde_json::json!([[0, 0, 4, 2]]));
    assert_eq!(a["threshold"]["reason"], "r");
    assert_eq!(a["threshold"]["budget"]["percent"], 0.05);
    assert!(a["seconds"]["render"].as_f64().unwrap() > 0.0);
    assert_eq!(a["images"]["diff"], serde_json::Value::Null);
    assert_eq!(b["verdict"], "fail");
    let differing = b["metric"]["differing"].as_u64().unwrap();
    assert!(differing > 0);
    let line = out.lines().find(|l| l.starts_with("FAIL    b: ")).unwrap();
    assert_eq!(b["message"].as_str().unwrap(), &line["FAIL    b: ".len()..]);
    assert!(line.contains(&format!("{differing} of 256 px differ")));
    for kind in ["expected", "actual", "diff"] {
        let path = b["images"][kind].as_str().unwrap();
        assert_eq!(path, format!("out/b-{kind}.png"));
        assert!(cwd.join(path).is_file());
    }
    assert_eq!(c["verdict"], "error");
    assert_eq!(c["metric"], serde_json::Value::Null);
    assert_eq!(c["images"]["actual"], "out/c-actual.png");
    assert_eq!(c["reference"]["path"], "s/c.png");
}

/// Runs scripts/review-page.py on `page`: its JSON (console errors, checks, screenshots).
fn review_in_chromium(page: &Path, shots: &Path) -> serde_json::Value {
    let o = Command::new("python3")
        .arg("scripts/review-page.py")
        .args([page, shots])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python3 (scripts/setup.sh installs what the tests need)");
    assert!(
        o.status.success(),
        "review-page.py (needs chromium: scripts/setup.sh installs it): {}",
        text(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", text(&o.stdout)))
}

/// The review page in a real browser, headless Chromium driven over the DevTools protocol
/// (scripts/review-page.py): no console error or exception (a page with one is caught: the
/// negative control); every image decodes; each is inlined once; a 160x120 case first shows
/// 320 px wide, pixelated; 4x makes it 640 px; the toggle's buttons and the image's labels
/// say which image shows; the slider moves the split line; messages wrap at spaces; paths
/// are tidy; an opened passing case shows its thumbnail. In the screenshot the split line
/// is where the slider put it and the 4x zoom is nearest neighbour (4x4 blocks of one
/// color). Screenshots are kept in target/suite-screenshots/.
#[test]
fn review_page_in_chromium() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = cwd.join("s");
    let cubic = |color: &str, test: &str| {
        format!(
            "[canvas]\nwidth = 160\nheight = 120\n\n[[curve]]\nkind = \"cubic\"\n\
             points = [[20, 20], [40, 110], [120, 10], [150, 100]]\ncolor = \"{color}\"\nwidth = 4\n{test}"
        )
    };
    write(
        &dir,
        "a-failing.toml",
        &cubic("#1f77b4", "\n[test]\nignore = [[0, 0, 30, 20]]\n"),
    );
    write(&dir, "b-passing.toml", &cubic("#000000", ""));
    write(&dir, "c-unreadable.toml", &cubic("#000000", ""));
    write(
        &dir,
        "d-pointer.toml",
        "[test]\nscene = \"../../gone/x.toml\"\n",
    );
    let o = vkcurves(&["test", "s", "--bless"], cwd);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    write(
        &dir,
        "a-failing.toml",
        &cubic("#d62728", "\n[test]\nignore = [[0, 0, 30, 20]]\n"),
    );
    std::fs::write(dir.join("c-unreadable.png"), "garbage").unwrap();
    let o = vkcurves(&["test", "s", "--html", "r.html", "--out", "out"], cwd);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    let page = std::fs::read_to_string(cwd.join("r.html")).unwrap();
    // Inlined once each: a's expected, actual and diff, c's actual, b's thumbnail.
    assert_eq!(page.matches("data:image/png;base64,").count(), 5);
    assert!(!page.contains("break-all"));

    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/suite-screenshots");
    let _ = std::fs::remove_dir_all(&shots);
    let v = review_in_chromium(&cwd.join("r.html"), &shots);
    assert_eq!(v["console"], serde_json::json!([]), "{v:#}");
    let c = &v["checks"];
    assert_eq!(
        (&c["images"], &c["images_loaded"]),
        (&7.into(), &7.into()),
        "{c:#}"
    );
    assert_eq!(c["natural_width"], 160);
    assert_eq!(c["first_width"], 320.0);
    assert_eq!(c["image_rendering"], "pixelated");
    assert_eq!(c["zoom4_width"], 640.0);
    assert_eq!(c["zoom4_pressed"], "true");
    assert_eq!(
        c["split"]["tags"],
        serde_json::json!(["actual", "expected"])
    );
    assert_eq!(c["split"]["line"], true);
    assert_eq!(c["expected"]["showing"], "showing expected");
    assert_eq!(c["expected"]["tags"], serde_json::json!(["expected", ""]));
    assert_eq!(
        (&c["expected"]["over"], &c["expected"]["pressed"]),
        (&false.into(), &"true".into())
    );
    assert_eq!(c["actual"]["showing"], "showing actual");
    assert_eq!(
        (&c["actual"]["over"], &c["actual"]["clip"]),
        (&true.into(), &"none".into())
    );
    assert_eq!(c["after_slider"]["line"], true);
    let line_at = c["line_at"].as_f64().unwrap();
    assert!((line_at - 0.35).abs() < 0.01, "{line_at}");
    assert!(c["words"].as_u64().unwrap() > 50, "{c:#}");
    assert_eq!(c["words_broken"], 0, "{c:#}");
    assert_eq!(c["messages_overflowing"], 0, "{c:#}");
    assert_eq!(c["dotdot_paths"], false);
    assert_eq!(c["thumbnail"]["loaded"], true);
    assert!(c["thumbnail"]["width"].as_f64().unwrap() >= 320.0);

    // The screenshot of the failing case: the split line at 35% of the 640 px image, and
    // 4x4 blocks of one color right of it (nearest neighbour; smoothing would blend them).
    let shot = shots.join("failing-4x-split.png");
    let img = image::open(&shot).unwrap().to_rgba8();
    let s = &c["stage_in_clip"];
    let (sx, sy) = (s["x"].as_f64().unwrap(), s["y"].as_f64().unwrap());
    let line_x = (sx + 0.35 * 640.0).round() as u32;
    let magenta = |x: u32| {
        (sy as u32..sy as u32 + 480)
            .filter(|&y| img.get_pixel(x, y).0[..3] == [255, 0, 200])
            .count()
    };
    let best = (line_x - 1..=line_x + 1).map(magenta).max().unwrap();
    assert!(
        best >= 470,
        "split line: {best} px at x {line_x} in {}",
        shot.display()
    );
    // Nearest neighbour: along every row and column of the image right of the line, the
    // color changes only every 4 px, at one phase (smoothing changes it at every pixel).
    let (x0, y0) = (sx.round() as u32, sy.round() as u32);
    let (mut phases, mut changes) = (std::collections::BTreeSet::new(), 0);
    for y in y0 + 60..y0 + 470 {
        for x in line_x + 6..x0 + 636 {
            if img.get_pixel(x, y) != img.get_pixel(x - 1, y) {
                phases.insert(("x", (x - x0) % 4));
                changes += 1;
            }
        }
    }
    for x in line_x + 6..x0 + 636 {
        for y in y0 + 60..y0 + 470 {
            if img.get_pixel(x, y) != img.get_pixel(x, y - 1) {
                phases.insert(("y", (y - y0) % 4));
                changes += 1;
            }
        }
    }
    assert!(
        changes > 200,
        "{changes} changes: the curve is not in the screenshot?"
    );
    assert_eq!(
        phases.len(),
        2,
        "color changes at phases {phases:?}: not 4x nearest neighbour"
    );
    for name in ["failing-4x-split.png", "passing-opened.png", "page-top.png"] {
        assert!(shots.join(name).is_file(), "{name}");
    }
    // The negative control: an exception on a page is reported.
    std::fs::write(
        cwd.join("bad.html"),
        "<!DOCTYPE html><html><body><script>nope()</script></body></html>",
    )
    .unwrap();
    let v = review_in_chromium(&cwd.join("bad.html"), &cwd.join("bad-shots"));
    let console = v["console"].as_array().unwrap();
    assert_eq!(console.len(), 1, "{v:#}");
    assert!(
        console[0].as_str().unwrap().contains("nope is not defined"),
        "{v:#}"
    );
}

/// Issue 32 item 2: with cases `x` and `x@DRIVER` (DRIVER this run's), neither is judged nor
/// blessed: before, `x` silently used `x@DRIVER.png` as its per-driver reference and a plain
/// `--bless` wrote that file twice. Both are errors (exit 1) and neither reference is written.
#[test]
fn a_case_named_like_a_per_driver_reference_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tag = driver_tag();
    let other = format!("x@{tag}");
    write(d, "x.toml", &scene("#ff0000"));
    write(d, &format!("{other}.toml"), &scene("#0000ff"));
    write(d, "ok.toml", &scene("#00ff00"));
    let failures = tempfile::tempdir().unwrap();
    let out_dir = failures.path().to_str().unwrap();
    let o = vkcurves(&["test", ".", "--bless", "--out", out_dir], d);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert_eq!(lines_of(&out, "ERROR").len(), 2, "{out}");
    assert!(
        out.contains(&format!("the case {other} is this case's name")),
        "{out}"
    );
    assert!(
        out.contains(&format!("is also case x's reference for the driver {tag}")),
        "{out}"
    );
    let mut pngs: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".png"))
        .collect();
    pngs.sort();
    assert_eq!(pngs, ["ok.png"]);
    // Judged, `x` does not take the other case's reference for its own.
    std::fs::copy(d.join("ok.png"), d.join(format!("{other}.png"))).unwrap();
    std::fs::copy(d.join("ok.png"), d.join("x.png")).unwrap();
    let o = vkcurves(&["test", ".", "--filter", "=x", "--out", out_dir], d);
    let out = text(&o.stdout);
    assert_eq!(code(&o), 1, "{out}{}", text(&o.stderr));
    assert!(out.starts_with("ERROR   x: "), "{out}");
}

/// Issue 32 item 11: `test --bless all` killed (SIGTERM) at moments through the run: no
/// temporary file is left in the suite or --out, and every reference that was replaced is
/// either on a BLESSED line or in the handler's "written before the signal" list (a kill
/// used to leave `.NAME.png.XXXX.tmp` files, and printed 6 BLESSED where 7 were replaced).
/// The library's `closing_*` tests pin the interleavings down deterministically.
#[test]
fn a_killed_bless_leaves_no_temporary_file_and_reports_every_reference() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let all_kinds = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/all-kinds.toml"),
    )
    .unwrap();
    let names: Vec<String> = (0..12).map(|i| format!("c{i:02}")).collect();
    let failures = tempfile::tempdir().unwrap();
    for delay_ms in [150u64, 300, 450, 600, 750, 900, 1050, 1200] {
        for n in &names {
            write(d, &format!("{n}.toml"), &all_kinds);
            write(d, &format!("{n}.png"), "stale");
        }
        let child = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
            .args(["test", ".", "--bless", "all", "--jobs", "4", "--out"])
            .arg(failures.path())
            .current_dir(d)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status();
        let o = child.wait_with_output().unwrap();
        let (out, err) = (text(&o.stdout), text(&o.stderr));
        let leftovers: Vec<String> = [d, failures.path()]
            .iter()
            .flat_map(|p| std::fs::read_dir(p).unwrap())
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty(), "{delay_ms} ms: {leftovers:?}\n{err}");
        for n in &names {
            let replaced = std::fs::read(d.join(format!("{n}.png"))).unwrap() != b"stale";
            let said = out.contains(&format!("BLESSED {n}:"))
                || err.lines().any(|l| {
                    l.contains("written before the signal") && l.contains(&format!("{n}.png"))
                });
            assert!(
                !replaced || said,
                "{delay_ms} ms: {n}.png was replaced but not reported\n{out}\n{err}"
            );
        }
    }
}
