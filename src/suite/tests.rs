use super::run::png_bytes;
use super::*;

const LINE: &str =
    "[canvas]\nwidth = 8\nheight = 8\n\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [8, 8]]\n";

fn write(dir: &Path, name: &str, text: &str) {
    let path = dir.join(name);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

fn error_of(dir: &Path) -> String {
    discover(dir, None).unwrap_err().to_string()
}

#[test]
fn discovers_cases_with_settings() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        DEFAULTS_FILE,
        "threshold = 3\nbudget = 10\nreason = \"r\"\n",
    );
    write(d, "a.toml", LINE);
    write(
        d,
        "sub/b.toml",
        &format!("{LINE}\n[test]\nmsaa = 4\nbudget = \"1%\"\n"),
    );
    write(
        d,
        "sub/c.toml",
        "[test]\nscene = \"../a.toml\"\nscale = 2\ncontrol_polygon = true\n",
    );
    write(d, ".hidden.toml", LINE);
    write(d, "notes.txt", "not a case");
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(d.join("sub"), d.join("linked")).unwrap();
        std::os::unix::fs::symlink(d.join("a.toml"), d.join("alias.toml")).unwrap();
    }
    let s = discover(d, None).unwrap();
    let names: Vec<&str> = s.cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["a", "sub/b", "sub/c"]);
    let a = &s.cases[0].settings;
    assert_eq!(a.threshold.tolerance, 3);
    assert_eq!(a.threshold.budget, Budget::Pixels(10));
    assert_eq!(a.reason.as_deref(), Some("r"));
    let b = &s.cases[1].settings;
    assert_eq!((b.msaa, b.threshold.budget), (4, Budget::Percent(1.0)));
    assert_eq!(b.threshold.tolerance, 3);
    let c = &s.cases[2];
    assert_eq!(c.scene_file, d.join("sub/../a.toml"));
    assert_eq!(c.reference, d.join("sub/c.png"));
    assert_eq!((c.settings.scale, c.settings.control_polygon), (2.0, true));
    // The case file with a [test] table is still a scene for `render`.
    let with_test = Scene::load(&d.join("sub/b.toml")).unwrap();
    assert_eq!(with_test, Scene::load(&d.join("a.toml")).unwrap());

    let filtered = discover(d, Some("sub/")).unwrap();
    assert_eq!(filtered.cases.len(), 2);
    assert_eq!(discover(d, Some("*c")).unwrap().cases.len(), 1);
    let e = discover(d, Some("zzz")).unwrap_err().to_string();
    assert!(e.contains("no case matches the filter \"zzz\""), "{e}");
}

#[test]
fn bad_settings_name_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = |test: &str| {
        write(d, "x.toml", &format!("{LINE}\n[test]\n{test}\n"));
        error_of(d)
    };
    let x = d.join("x.toml").display().to_string();
    let e = case("threshold = 300");
    assert_eq!(e, format!("{x}:10:13: threshold must be 0 to 255, got 300"));
    let e = case("budget = \"lots\"");
    assert!(e.starts_with(&format!("{x}:10:10: budget must be")), "{e}");
    let e = case("msaa = 3");
    assert!(e.starts_with(&format!("{x}:10:8: msaa must be")), "{e}");
    let e = case("scale = 0");
    assert!(e.starts_with(&format!("{x}:10:9: scale must be")), "{e}");
    let e = case("flip_threshold = 2.0");
    assert!(e.starts_with(&format!("{x}:10:18: flip_threshold")), "{e}");
    let e = case("treshold = 2");
    assert!(
        e.starts_with(&format!("{x}:10:1: unknown field `treshold`")),
        "{e}"
    );
    write(d, "x.toml", "[test]\nscene = \"nowhere.toml\"\n");
    let e = error_of(d);
    assert!(
        e.contains("x.toml:2:9: scene ") && e.contains("nowhere.toml: no such file"),
        "{e}"
    );
    let e = case("scene = \"x.toml\"");
    assert!(e.contains("tables would be ignored"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    std::fs::remove_file(d.join("x.toml")).unwrap();
    write(d, DEFAULTS_FILE, "msaa = \"4\"\n");
    let e = error_of(d);
    assert!(e.contains("vkcurves-test.toml:1:8: "), "{e}");
    std::fs::remove_file(d.join(DEFAULTS_FILE)).unwrap();
    let e = error_of(d);
    assert!(
        e.ends_with(": no cases (NAME.toml scenes with NAME.png beside them)"),
        "{e}"
    );
    let e = error_of(&d.join("missing"));
    assert!(
        e.ends_with("missing: not a directory (give the suite's directory)"),
        "{e}"
    );
}

#[test]
fn filters_and_bless_commands() {
    assert!(filter_matches("cubic", "kind-cubic"));
    assert!(!filter_matches("kind-*", "widths"));
    assert!(filter_matches("kind-*", "kind-line"));
    // `=NAME` is that case alone: the bless command for "a" must not bless "sp ace/c a".
    assert!(filter_matches("=a", "a"));
    assert!(!filter_matches("=a", "sp ace/c a"));
    assert!(!filter_matches("=q?z", "qXz"));
    assert!(filter_matches("*/a?c", "x/abc"));
    assert!(!filter_matches("*/a?c", "x/abcd"));
    let case = |dir: &str, name: &str| Case {
        name: name.into(),
        case_file: Path::new(dir).join(format!("{name}.toml")),
        scene_file: PathBuf::new(),
        reference: PathBuf::new(),
        settings: Settings::default(),
        error: None,
    };
    let command = |dir: &str, name: &str| case(dir, name).bless_command(Path::new(dir));
    assert_eq!(
        command("tests/golden", "kind-line").unwrap(),
        "vkcurves test tests/golden --bless --filter==kind-line"
    );
    assert_eq!(
        command("my suite", "it's").unwrap(),
        r"vkcurves test 'my suite' --bless --filter='=it'\''s'"
    );
    // A leading `-` would be a flag: `./` keeps it DIR.
    assert_eq!(
        command("-s;x", "a").unwrap(),
        "vkcurves test './-s;x' --bless --filter==a"
    );
    assert_eq!(
        bless_command(Path::new("s"), Some("-a b")).unwrap(),
        "vkcurves test s --bless --filter='-a b'"
    );
    assert_eq!(
        bless_command(Path::new("s"), None).unwrap(),
        "vkcurves test s --bless"
    );
    // No pasteable command: control characters, a name that is not UTF-8.
    assert_eq!(command("s", "a\nb"), None);
    assert_eq!(command("s\tt", "a"), None);
    use std::os::unix::ffi::OsStrExt;
    let lossy = Case {
        case_file: Path::new(std::ffi::OsStr::from_bytes(b"s/a\xff.toml")).into(),
        ..case("s", "a\u{fffd}")
    };
    assert_eq!(lossy.bless_command(Path::new("s")), None);
}

fn result(name: &str, outcome: Outcome, pictures: Pictures) -> CaseResult {
    CaseResult {
        case: Case {
            name: name.into(),
            case_file: PathBuf::from(format!("s/{name}.toml")),
            scene_file: PathBuf::from(format!("s/{name}.toml")),
            reference: PathBuf::from(format!("s/{name}.png")),
            settings: Settings::default(),
            error: None,
        },
        outcome,
        measure: None,
        pictures,
        seconds: 0.25,
    }
}

fn picture(path: &str) -> Option<Picture> {
    let img = RgbaImage::from_pixel(2, 2, image::Rgba([255, 0, 0, 255]));
    Some(Picture {
        path: path.into(),
        png: png_bytes(&img, &[], PngCompression::Fast),
    })
}

fn sample_results() -> Vec<CaseResult> {
    let hostile = "a<b>&\"c\"'d'\u{1}]]>--";
    vec![
        result("ok", Outcome::Pass, Pictures::default()),
        result(
            hostile,
            Outcome::Fail(format!("12 px differ <{hostile}>")),
            Pictures {
                expected: picture("out/e.png"),
                actual: picture("out/a.png"),
                diff: picture("out/d.png"),
            },
        ),
        result(
            "broken",
            Outcome::Error("s/broken.png: not a readable PNG".into()),
            Pictures::default(),
        ),
    ]
}

#[test]
fn junit_parses_back_with_hostile_names() {
    let results = sample_results();
    let xml = report::junit("suite <&>", &results);
    let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    let suite = doc
        .descendants()
        .find(|n| n.has_tag_name("testsuite"))
        .unwrap();
    assert_eq!(suite.attribute("name"), Some("suite <&>"));
    assert_eq!(suite.attribute("tests"), Some("3"));
    assert_eq!(suite.attribute("failures"), Some("1"));
    assert_eq!(suite.attribute("errors"), Some("1"));
    let cases: Vec<_> = suite
        .children()
        .filter(|n| n.has_tag_name("testcase"))
        .collect();
    assert_eq!(cases.len(), 3);
    // The control character became U+FFFD; everything else survives.
    assert_eq!(
        cases[1].attribute("name"),
        Some("a<b>&\"c\"'d'\u{FFFD}]]>--")
    );
    let failure = cases[1]
        .children()
        .find(|n| n.has_tag_name("failure"))
        .unwrap();
    assert!(failure
        .attribute("message")
        .unwrap()
        .contains("12 px differ"));
    let text = failure.text().unwrap();
    assert!(
        text.contains("diff: out/d.png") && text.contains("reference: s/"),
        "{text}"
    );
    assert!(cases[2].children().any(|n| n.has_tag_name("error")));
    assert!(!cases[0]
        .children()
        .any(|n| n.has_tag_name("failure") || n.has_tag_name("error")));
    // A negative control: an unescaped name is not well-formed, so the parse above means
    // something.
    assert!(roxmltree::Document::parse(&xml.replace("&lt;b&gt;&amp;", "<b>&")).is_err());
}

#[test]
fn html_inlines_images_and_collapses_passes() {
    let results = sample_results();
    let page = report::html("suite", &results);
    assert_eq!(
        page.matches("data:image/png;base64,").count(),
        5,
        "3 + flip pair"
    );
    assert!(page.contains("<details><summary><span class=\"PASS\">PASS</span> ok</summary>"));
    assert!(page.contains("type=\"range\""));
    assert!(page.contains("a&lt;b&gt;&amp;&quot;c&quot;"));
    assert!(!page.contains("<b>&"));
    assert!(page.contains("s/broken.png: not a readable PNG"));
    // The inlined bytes decode back to the picture.
    let start = page.find("base64,").unwrap() + 7;
    let end = start + page[start..].find('"').unwrap();
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(&page[start..end])
        .unwrap();
    assert_eq!(bytes, results[1].pictures.expected.as_ref().unwrap().png);
    use base64::Engine as _;
}

/// The frame keys of `[test]`: `at` with its overlays; an overlay without `at`, or `at` out
/// of range, is an error at its place.
#[test]
fn frame_keys() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "f.toml",
        &format!(
            "{LINE}\n[test]\nat = 0.25\nconstruction = true\nghost = true\nconstant_speed = true\n"
        ),
    );
    let s = &discover(d, None).unwrap().cases[0].settings;
    assert_eq!(s.at, Some(0.25));
    assert!(s.construction && s.ghost && s.constant_speed);
    write(d, "f.toml", &format!("{LINE}\n[test]\nat = 1.5\n"));
    let e = error_of(d);
    assert!(
        e.ends_with("f.toml:10:6: at must be 0 to 1, got 1.5"),
        "{e}"
    );
    write(d, "f.toml", &format!("{LINE}\n[test]\nghost = true\n"));
    let e = error_of(d);
    assert!(
        e.contains("f.toml: construction, ghost and constant_speed draw a frame"),
        "{e}"
    );
}

/// A TOML error inside a case's `[test]` table (which the table-by-table scene parser skips,
/// so the scene itself loads) is that case's error at its place, not a case judged by the
/// suite's defaults; the other cases are still found.
#[test]
fn a_test_table_that_is_not_toml_is_the_cases_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, DEFAULTS_FILE, "budget = \"20%\"\n");
    write(d, "a.toml", LINE);
    let x = d.join("x.toml").display().to_string();
    for (bad, col) in [
        ("reason = \"unclosed", 19),
        ("threshold =", 12),
        ("budget = 1", 1),
        ("reason = \"\\q\"", 12),
        ("reason = 1979-13-45", 10),
        ("threshold = 99999999999999999999", 13),
        ("flip_threshold = 1e400", 18),
    ] {
        // Line 10 asks for an exact match; line 11 is the error.
        write(
            d,
            "x.toml",
            &format!("{LINE}\n[test]\nbudget = 0\n{bad}\nmsaa = 1\n"),
        );
        assert!(Scene::load(&d.join("x.toml")).is_ok(), "{bad}");
        let s = discover(d, None).unwrap_or_else(|e| panic!("{bad}: {e}"));
        let names: Vec<&str> = s.cases.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["a", "x"]);
        assert_eq!(s.cases[0].error, None);
        let e = s.cases[1]
            .error
            .as_deref()
            .unwrap_or_else(|| panic!("{bad}"));
        assert!(e.starts_with(&format!("{x}:11:{col}: ")), "{bad}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

/// Failure images are named by the case file's bytes: two names that are not UTF-8 (and so
/// print alike) never share one.
#[test]
fn failure_images_keep_the_names_bytes() {
    use std::os::unix::ffi::OsStrExt;
    let case = |bytes: &[u8]| Case {
        name: String::from_utf8_lossy(bytes).into_owned(),
        case_file: Path::new("s")
            .join(std::ffi::OsStr::from_bytes(bytes))
            .with_extension("toml"),
        scene_file: PathBuf::new(),
        reference: PathBuf::new(),
        settings: Settings::default(),
        error: None,
    };
    let suite = Suite {
        dir: "s".into(),
        cases: vec![case(b"sub/a\xff"), case(b"sub/a\xfe")],
    };
    let images = suite.failure_images(Path::new("out"));
    assert_eq!(images.len(), 6);
    assert_eq!(
        images[1].as_os_str().as_bytes(),
        b"out/sub/a\xff-actual.png"
    );
    assert_eq!(
        images[4].as_os_str().as_bytes(),
        b"out/sub/a\xfe-actual.png"
    );
}

#[test]
fn summary_counts_in_words() {
    let s = |errors| Summary {
        passed: 1,
        failed: 0,
        errors,
        blessed: 0,
    };
    assert_eq!(s(1).to_string(), "1 passed, 0 failed, 1 error");
    assert_eq!(s(0).to_string(), "1 passed, 0 failed, 0 errors");
    assert_eq!(s(2).to_string(), "1 passed, 0 failed, 2 errors");
}
