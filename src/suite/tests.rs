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

/// The error of the one case of the suite in `dir` (a case's bad setting is its own error).
fn case_error(dir: &Path) -> String {
    let s = discover(dir, None).unwrap();
    let errors: Vec<&String> = s.cases.iter().filter_map(|c| c.error.as_ref()).collect();
    assert_eq!(errors.len(), 1, "{errors:?}");
    errors[0].clone()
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
    // The pointer's `..` resolved (it names the same file).
    assert_eq!(c.scene_file, d.join("a.toml"));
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
        case_error(d)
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
    let e = case_error(d);
    assert!(
        e.contains("x.toml:2:9: scene ") && e.contains("nowhere.toml: no such file"),
        "{e}"
    );
    // A pointer through a dangling symlink says so.
    std::os::unix::fs::symlink(d.join("gone.toml"), d.join("link.toml")).unwrap();
    write(d, "x.toml", "[test]\nscene = \"link.toml\"\n");
    let e = case_error(d);
    assert!(
        e.contains("x.toml:2:9: scene ")
            && e.contains("link.toml: a symlink to ")
            && e.contains("gone.toml, which does not exist"),
        "{e}"
    );
    std::fs::remove_file(d.join("link.toml")).unwrap();
    let e = case("scene = \"x.toml\"");
    assert!(e.contains("tables would be ignored"), "{e}");
    assert!(!e.contains('\n'), "{e}");
    let e = case("ignore = [[0, 0, 0, 4]]");
    assert!(
        e.starts_with(&format!(
            "{x}:10:11: an ignore region is [x, y, width, height]"
        )) && e.ends_with("got [0, 0, 0, 4]"),
        "{e}"
    );
    let e = case("ignore = [[0, 0, 4]]");
    assert!(e.ends_with("got [0, 0, 4]"), "{e}");
    let e = case("ignore = [[-1, 0, 4, 4]]");
    assert!(e.ends_with("got [-1, 0, 4, 4]"), "{e}");
    let e = case("ignore = [[0.5, 0, 4, 4]]");
    assert!(e.starts_with(&format!("{x}:10:")), "{e}");
    let many = vec!["[0, 0, 1, 1]"; crate::limits::MAX_IGNORE_REGIONS + 1].join(", ");
    let e = case(&format!("ignore = [{many}]"));
    assert!(e.contains("more than the limit of 256"), "{e}");
    // The other cases of the suite are still found: a bad case does not stop discovery.
    write(d, "y.toml", LINE);
    let s = discover(d, None).unwrap();
    assert_eq!(s.cases.len(), 2);
    assert_eq!(s.cases[1].error, None);
    std::fs::remove_file(d.join("y.toml")).unwrap();
    std::fs::remove_file(d.join("x.toml")).unwrap();
    write(d, "y.toml", LINE);
    write(d, DEFAULTS_FILE, "msaa = \"4\"\n");
    let e = error_of(d);
    assert!(e.contains("vkcurves-test.toml:1:8: "), "{e}");
    std::fs::remove_file(d.join(DEFAULTS_FILE)).unwrap();
    std::fs::remove_file(d.join("y.toml")).unwrap();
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
        reference: None,
        render_seconds: 0.25,
        check_seconds: 0.0,
    }
}

fn picture(path: &str) -> Option<Picture> {
    let img = RgbaImage::from_pixel(2, 2, image::Rgba([255, 0, 0, 255]));
    Some(Picture {
        path: path.into(),
        size: (2, 2),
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
                reference: None,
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
    // Issue 32 item 17: a newline, tab or CR in a name survives the attribute (raw, XML's
    // attribute-value normalization read them back as spaces).
    let name = "two\nlines\tand\rmore";
    let xml = report::junit("s", &[result(name, Outcome::Pass, Pictures::default())]);
    let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    let case = doc
        .descendants()
        .find(|n| n.has_tag_name("testcase"))
        .unwrap();
    assert_eq!(case.attribute("name"), Some(name));
}

fn about() -> report::About {
    report::About {
        suite: "suite".into(),
        driver: "llvmpipe (LLVM 15.0.6, 256 bits), llvmpipe Mesa 22.3.6".into(),
        driver_tag: "llvmpipe".into(),
        metric: Metric::Tolerance,
        shard: Some(Shard { index: 1, count: 2 }),
        seconds: 1.5,
    }
}

/// The page inlines each picture once (in the JSON block the script reads), with the views
/// naming it; escapes names; shows a passing case's thumbnail; wraps messages at spaces.
#[test]
fn html_inlines_each_image_once() {
    let mut results = sample_results();
    results[0].pictures.reference = picture("s/ok.png");
    let page = report::html(&about(), &results);
    assert_eq!(page.matches("data:image/png;base64,").count(), 4);
    // The failing case's three pictures: each named by its figure, expected and actual also
    // by the viewer.
    for (id, uses) in [("i0", 2), ("i1", 2), ("i2", 1), ("i3", 1)] {
        assert_eq!(
            page.matches(&format!("data-img=\"{id}\"")).count(),
            uses,
            "{id}"
        );
    }
    assert!(page.contains("<details><summary><span class=\"PASS\">PASS</span> ok</summary>"));
    assert!(page.contains(
        "reference (the render matched it): <code><span class=\"w\">s/ok.png</span></code>"
    ));
    assert!(page.contains("type=\"range\""));
    assert!(page.contains("class=\"line\""));
    assert!(page.contains("a&lt;b&gt;&amp;&quot;c&quot;"));
    assert!(!page.contains("<b>&"));
    assert!(!page.contains("break-all"));
    assert!(page.contains("<span class=\"w\">s/broken.png:</span> not a readable PNG"));
    // 2x2 pictures start at the largest zoom (2 px is far under 320).
    assert!(page.contains("data-z=\"8\" style=\"--z:8;--z0:8\""));
    // The JSON block parses, and its bytes decode back to the picture.
    let start = page.find("id=\"vk-images\">").unwrap() + 15;
    let end = start + page[start..].find("</script>").unwrap();
    let map: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(&page[start..end]).unwrap();
    assert_eq!(map.len(), 4);
    let uri = map["i0"].as_str().unwrap();
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(uri.strip_prefix("data:image/png;base64,").unwrap())
        .unwrap();
    assert_eq!(bytes, results[1].pictures.expected.as_ref().unwrap().png);
    use base64::Engine as _;
}

/// Words with a character a browser breaks after stay on one line; the text is unchanged
/// for a reader (and for copying).
#[test]
fn messages_wrap_at_spaces() {
    let w = report::words_for_tests;
    assert_eq!(
        w("bless it with `vkcurves test s --bless` & <go>"),
        "bless it with <span class=\"w\">`vkcurves</span> test s <span class=\"w\">--bless`</span> \
         <span class=\"w\">&amp;</span> <span class=\"w\">&lt;go&gt;</span>"
    );
    let long = "x/".repeat(40);
    assert_eq!(w(&long), long);
}

#[test]
fn first_zoom_shows_at_least_320_px() {
    use report::first_zoom_for_tests as z;
    assert_eq!(
        [z(160), z(400), z(100), z(2), z(320), z(319)],
        [2, 1, 4, 8, 1, 2]
    );
}

/// The JSON report parses back with its documented fields.
#[test]
fn json_report_reads_back() {
    let mut results = sample_results();
    results[0].measure = Some(Measure::Tolerance {
        comparison: crate::suite::compare::compare(
            &RgbaImage::new(4, 4),
            &RgbaImage::new(4, 4),
            Threshold::default(),
        )
        .unwrap(),
        ignored: 3,
    });
    results[0].reference = Some(ReferenceUsed {
        path: "s/ok@llvmpipe.png".into(),
        per_driver: true,
        made_with: Some("x, llvmpipe y".into()),
    });
    results[0].case.settings.ignore = vec![Region {
        x: 1,
        y: 2,
        width: 3,
        height: 1,
        place: "s/ok.toml:3:4".into(),
    }];
    let text = report::json(&about(), &results);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["schema"], report::JSON_SCHEMA);
    assert_eq!(v["shard"]["count"], 2);
    assert_eq!(v["summary"]["cases"], 3);
    assert_eq!(v["summary"]["failed"], 1);
    let c = &v["cases"];
    assert_eq!(c[0]["verdict"], "pass");
    assert_eq!(c[0]["reference"]["per_driver"], true);
    assert_eq!(c[0]["metric"]["pixels"], 13);
    assert_eq!(c[0]["metric"]["ignored"], 3);
    assert_eq!(c[0]["threshold"]["budget"]["percent"], 0.05);
    assert_eq!(c[0]["threshold"]["flip_threshold"], 0.005);
    assert_eq!(c[0]["ignore"][0], serde_json::json!([1, 2, 3, 1]));
    assert_eq!(c[0]["seconds"]["render"], 0.25);
    assert_eq!(c[1]["verdict"], "fail");
    assert_eq!(c[1]["images"]["diff"], "out/d.png");
    assert!(c[1]["message"].as_str().unwrap().contains("12 px differ"));
    assert_eq!(c[2]["verdict"], "error");
    assert_eq!(c[2]["images"]["actual"], serde_json::Value::Null);
}

/// Shards: deterministic by name, every case in exactly one, stable as cases are added,
/// and roughly even.
#[test]
fn shards_split_by_name() {
    let names: Vec<String> = (0..1000).map(|i| format!("dir/case-{i}")).collect();
    for n in [1, 2, 3, 7] {
        let mut counts = vec![0usize; n as usize];
        for name in &names {
            let homes: Vec<u32> = (1..=n)
                .filter(|&i| Shard { index: i, count: n }.contains(name))
                .collect();
            assert_eq!(homes.len(), 1, "{name} in {homes:?} of {n}");
            counts[homes[0] as usize - 1] += 1;
        }
        let even = 1000 / n as usize;
        assert!(
            counts.iter().all(|&c| c > even * 3 / 4 && c < even * 5 / 4),
            "{n}: {counts:?}"
        );
    }
    // The hash is FNV-1a 64 (its published test vector), so shards never move between
    // versions or machines.
    let fnv_a = 0xaf63_dc4c_8601_ec8c_u64;
    assert!(Shard {
        index: (fnv_a % 5) as u32 + 1,
        count: 5
    }
    .contains("a"));
    assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
    for bad in ["0/2", "3/2", "1", "a/b", "1/0", "-1/2"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
}

#[test]
fn paths_are_tidied_only_where_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "s/golden/a.toml", LINE);
    write(d, "scenes/x.toml", LINE);
    let raw = d.join("s/golden/../../scenes/x.toml");
    assert_eq!(tidy_path(&raw), d.join("scenes/x.toml"));
    // A missing file is tidied too (nothing on its way is a symlink).
    let gone = d.join("s/golden/../../scenes/gone.toml");
    assert_eq!(tidy_path(&gone), d.join("scenes/gone.toml"));
    assert_eq!(tidy_path(Path::new("../a")), Path::new("../a"));
    assert_eq!(tidy_path(Path::new("./a/./b")), Path::new("a/b"));
    assert_eq!(tidy_path(Path::new("a/../../b")), Path::new("../b"));
    assert_eq!(tidy_path(Path::new("/x/../..")), Path::new("/"));
    // After a symlink, `..` is the link target's parent: kept as written.
    std::os::unix::fs::symlink(d.join("s/golden"), d.join("link")).unwrap();
    let through = d.join("link/../scenes/x.toml");
    assert_eq!(tidy_path(&through), through);
    // Through a symlink but not back out of it: tidied.
    assert_eq!(
        tidy_path(&d.join("link/./sub/../a.toml")),
        d.join("link/a.toml")
    );
}

#[test]
fn driver_tags_and_recorded_drivers() {
    assert_eq!(driver_tag("llvmpipe"), "llvmpipe");
    assert_eq!(driver_tag("NVIDIA"), "nvidia");
    assert_eq!(driver_tag("radv"), "radv");
    assert_eq!(
        driver_tag("Intel open-source Mesa driver"),
        "intel-open-source-mesa-driver"
    );
    assert_eq!(driver_tag("  "), "unknown");
    let lvp = Driver::new(
        "llvmpipe (LLVM 15.0.6, 256 bits), llvmpipe Mesa 22.3.6".into(),
        "llvmpipe",
    );
    assert!(lvp.made("llvmpipe (LLVM 15.0.6, 256 bits), llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"));
    assert!(lvp.made("llvmpipe (LLVM 17.0.1, 256 bits), llvmpipe Mesa 24.0.0"));
    assert!(!lvp.made("AMD Radeon RX 7600 (RADV NAVI33), radv Mesa 24.2.0"));
    let case = Case {
        name: "sub/a".into(),
        case_file: "s/sub/a.toml".into(),
        scene_file: PathBuf::new(),
        reference: "s/sub/a.png".into(),
        settings: Settings::default(),
        error: None,
    };
    assert_eq!(case.driver_reference("radv"), Path::new("s/sub/a@radv.png"));
}

/// Ignore regions are left out of the metric and hatched in the diff: a change inside one
/// passes, the same change one pixel outside fails (the negative control).
#[test]
fn ignore_regions_leave_pixels_out() {
    let expected = RgbaImage::from_pixel(10, 10, image::Rgba([255, 255, 255, 255]));
    let mut changed = expected.clone();
    for y in 2..5 {
        for x in 3..6 {
            changed.put_pixel(x, y, image::Rgba([0, 0, 0, 255]));
        }
    }
    let region = |x, y, width, height| Region {
        x,
        y,
        width,
        height,
        place: "f:1:1".into(),
    };
    let exact = Settings {
        threshold: Threshold {
            tolerance: 0,
            budget: Budget::Pixels(0),
        },
        ignore: vec![region(3, 2, 3, 3)],
        ..Settings::default()
    };
    let (m, diff) = run::measure(&expected, &changed, &exact, Metric::Tolerance).unwrap();
    assert!(m.matches(), "{m}");
    assert_eq!(
        m.to_string(),
        "0 of 91 px differ by more than 0 (allowed 0), max channel difference 0; 9 px ignored"
    );
    assert_eq!(diff.get_pixel(3, 2).0, [255, 0, 255, 255]);
    let shifted = Settings {
        ignore: vec![region(4, 2, 3, 3)],
        ..exact.clone()
    };
    let (m, diff) = run::measure(&expected, &changed, &shifted, Metric::Tolerance).unwrap();
    assert!(!m.matches(), "{m}");
    assert!(m.to_string().starts_with("3 of 91 px differ"), "{m}");
    assert_eq!(diff.get_pixel(3, 3).0[..3], [255, 0, 0]);
    // A percentage budget counts the pixels outside the regions.
    let percent = Settings {
        threshold: Threshold {
            tolerance: 0,
            budget: Budget::Percent(50.0),
        },
        ignore: vec![region(0, 0, 10, 5)],
        ..exact
    };
    let (m, _) = run::measure(&expected, &expected, &percent, Metric::Tolerance).unwrap();
    let Measure::Tolerance { comparison, .. } = m else {
        unreachable!()
    };
    assert_eq!(comparison.allowed, 25);
    assert!(region(8, 8, 2, 2).fits((10, 10)));
    assert!(!region(8, 8, 3, 2).fits((10, 10)));
    assert!(!region(u32::MAX, 0, 1, 1).fits((10, 10)));
}

/// `render` of a case file that names a scene: that scene and the case's own options; of
/// the defaults file: refused, saying what it is.
#[test]
fn case_files_name_their_scene() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "a.toml", LINE);
    write(d, "sub/c.toml", "[test]\nscene = \"../a.toml\"\nmsaa = 4\n");
    write(d, "plain.toml", &format!("{LINE}\n[test]\nmsaa = 4\n"));
    write(d, DEFAULTS_FILE, "msaa = 2\n");
    let (scene, settings) = case_scene(&d.join("sub/c.toml")).unwrap().unwrap();
    assert_eq!(scene, d.join("a.toml"));
    assert_eq!(settings.msaa, 4);
    assert_eq!(case_scene(&d.join("plain.toml")).unwrap(), None);
    assert_eq!(case_scene(&d.join("a.toml")).unwrap(), None);
    let e = case_scene(&d.join(DEFAULTS_FILE)).unwrap_err().to_string();
    assert!(
        e.contains("vkcurves-test.toml: this is a suite's defaults file"),
        "{e}"
    );
    write(d, "sub/c.toml", "[test]\nscene = \"../b.toml\"\n");
    let e = case_scene(&d.join("sub/c.toml")).unwrap_err().to_string();
    assert!(
        e.contains("c.toml:2:9: scene ") && e.ends_with("b.toml: no such file"),
        "{e}"
    );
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
    let e = case_error(d);
    assert!(
        e.ends_with("f.toml:10:6: at must be 0 to 1, got 1.5"),
        "{e}"
    );
    write(d, "f.toml", &format!("{LINE}\n[test]\nghost = true\n"));
    let e = case_error(d);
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

/// Issue 32 item 2: `x@llvmpipe.toml`'s reference is also case `x`'s per-driver reference on
/// llvmpipe. Both cases are errors (with a filter selecting one of them too), as is any case
/// name with an '@'; other cases are untouched.
#[test]
fn case_names_never_collide_with_per_driver_references() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for name in [
        "x.toml",
        "x@llvmpipe.toml",
        "y@2x.toml",
        "sub/z.toml",
        "sub/z@radv.toml",
        "a@b/ok.toml",
        "ok.toml",
    ] {
        write(d, name, LINE);
    }
    let s = discover(d, None).unwrap();
    let errors: Vec<(&str, &str)> = s
        .cases
        .iter()
        .map(|c| (c.name.as_str(), c.error.as_deref().unwrap_or("")))
        .collect();
    let error = |n: &str| errors.iter().find(|(c, _)| *c == n).unwrap().1;
    for ok in ["ok", "a@b/ok"] {
        assert_eq!(error(ok), "", "{ok}");
    }
    let shown = |n: &str| d.join(n).display().to_string();
    assert_eq!(
        error("x@llvmpipe"),
        format!(
            "{}: a case name cannot have an '@', which marks per-driver references \
             (NAME@DRIVER.png): its reference {} is also case x's reference for the driver \
             llvmpipe; rename the case and its PNG without '@'",
            shown("x@llvmpipe.toml"),
            shown("x@llvmpipe.png")
        )
    );
    assert_eq!(
        error("x"),
        format!(
            "{}: the case x@llvmpipe is this case's name and an '@', so its reference {} \
             would be taken for this case's per-driver one (and blessing this case would \
             overwrite it): rename that case and its PNG without '@'",
            shown("x.toml"),
            shown("x@llvmpipe.png")
        )
    );
    assert!(error("y@2x").contains("would be read as a per-driver reference"));
    assert!(error("sub/z@radv").contains("is also case sub/z's reference for the driver radv"));
    assert!(error("sub/z").contains("the case sub/z@radv is this case's name"));
    // A filter that selects only `x` still sees the other case.
    let s = discover(d, Some("=x")).unwrap();
    assert_eq!(s.cases.len(), 1);
    assert!(s.cases[0]
        .error
        .as_deref()
        .is_some_and(|e| e.contains("x@llvmpipe")));
}
