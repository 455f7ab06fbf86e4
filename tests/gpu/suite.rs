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
    let mut want = all_pass.clone();
    want[1].1 = "failure".into();
    assert_eq!(junit_cases(&cwd.join("r.xml")), want);
    let page = std::fs::read_to_string(cwd.join("r.html")).unwrap();
    assert!(page.contains("<section id=\"b\">"), "{page}");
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
    write(
        &dir,
        "a.toml",
        &format!("{}\n[test]\nbudget = -3\n", scene("#000000")),
    );
    one_line(&["test", "s"], "s/a.toml:12:10: budget must be");
    assert!(!cwd.join("target").exists());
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
