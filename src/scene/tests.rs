use super::*;

const GOOD: &str = r##"
[canvas]
width = 80
height = 60
background = "#ffffff80"
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }
samples = 16

[[curve]]
kind = "cubic"
points = [[1, 1], [2, 5], [6, 5], [7, 1]]
color = "#1f77b4"
width = 4.0

[[curve]]
kind = "hermite"
points = [[1, 1, 0.5], [4, 2]]
velocities = [[1, 0], [0, 1]]
samples = 9
"##;

#[test]
fn samples_auto_and_tolerance() {
    let base = "[canvas]\nwidth = 80\nheight = 60\n";
    let curve = "[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n";
    let auto = |t| SampleCount::Auto { tolerance: t };
    let s = Scene::parse(&format!("{base}{curve}"), "a.toml").unwrap();
    assert_eq!(s.curves[0].samples, auto(DEFAULT_TOLERANCE));
    let s = Scene::parse(&format!("{base}tolerance = 0.5\n{curve}"), "a.toml").unwrap();
    assert_eq!(s.curves[0].samples, auto(0.5));
    let s = Scene::parse(
        &format!("{base}samples = 64\n{curve}samples = \"auto\"\ntolerance = 2\n"),
        "a.toml",
    )
    .unwrap();
    assert_eq!(s.curves[0].samples, auto(2.0));
    let e = Scene::parse(&format!("{base}{curve}samples = \"many\"\n"), "a.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("curve 0: samples must be 1 to"), "{e}");
    let e = Scene::parse(&format!("{base}{curve}tolerance = 0\n"), "a.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("curve 0: tolerance must be"), "{e}");
}

#[test]
fn reader_errors_name_the_curve_and_stay_short() {
    let two = "[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n\n[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n";
    let e = Scene::parse(&format!("{two}width = \"4\"\n"), "f.toml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("f.toml:8:9: curve 1: "), "{e}");
    let e = Scene::parse(&format!("{two}widht = 4\n"), "f.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("curve 1: ") && e.contains("widht"), "{e}");
    // After a multi-line points array, still in that curve.
    let multi = "[[curve]]\nkind = \"line\"\npoints = [\n  [0, 0],\n  [1, 1],\n]\nwidht = 4\n";
    let e = Scene::parse(multi, "f.toml").unwrap_err().to_string();
    assert!(e.contains("curve 0: "), "{e}");
    // Not in a curve: no curve named.
    let e = Scene::parse(&format!("[canvas]\nwidht = 3\n{two}"), "f.toml")
        .unwrap_err()
        .to_string();
    assert!(!e.contains("curve "), "{e}");
    let long = "a".repeat(100_000);
    let e = Scene::parse(&format!("{two}color = \"{long}\"\n"), "f\nname.toml")
        .unwrap_err()
        .to_string();
    assert!(e.len() < 400, "{} bytes", e.len());
    assert!(!e.contains('\n'), "{e}");
    // Columns count characters: "é" is two bytes.
    let e = Scene::parse("[canvas]\nwidth = 80 # é\nbackground = \"é\" x\n", "f.toml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("f.toml:3:18:"), "{e}");
}

/// Mutated scenes (bytes flipped, deleted, duplicated, truncated; from every example)
/// never panic, and every error is one bounded line naming the file.
#[test]
fn mutated_scenes_give_one_line_errors() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes");
    let mut texts: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    texts.sort();
    let mut rng = crate::geometry::cpu::testing::Rng::new(77);
    let alphabet = b"[]{}=,.\"#-+0123456789eEaz \n_";
    let (mut ok, mut errors) = (0, 0);
    for round in 0..3000 {
        let mut bytes = texts[round % texts.len()].clone().into_bytes();
        for _ in 0..1 + rng.next_u64() % 4 {
            let at = (rng.next_u64() as usize) % bytes.len().max(1);
            match rng.next_u64() % 4 {
                0 => bytes[at] = alphabet[(rng.next_u64() as usize) % alphabet.len()],
                1 => {
                    bytes.remove(at);
                }
                2 => bytes.insert(at, alphabet[(rng.next_u64() as usize) % alphabet.len()]),
                _ => bytes.truncate(at),
            }
            if bytes.is_empty() {
                bytes.push(b'\n');
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        // The fuzz target's properties: one bounded line naming the file, or a scene
        // whose curves sample and evaluate.
        crate::testing::fuzzing::scene(text.as_bytes());
        match Scene::parse(&text, "m.toml") {
            Ok(_) => ok += 1,
            Err(_) => errors += 1,
        }
    }
    // Both outcomes occur: the mutations are neither all harmless nor all fatal.
    assert!(ok > 100 && errors > 1000, "{ok} parsed, {errors} errors");
}

/// Table by table gives the whole-file parse's scene for every example and golden scene,
/// and steps aside for files it cannot split safely.
#[test]
fn table_by_table_equals_whole_file() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut checked = 0;
    for dir in ["scenes", "scenes/bench", "tests/golden"] {
        for e in std::fs::read_dir(format!("{root}/{dir}")).unwrap() {
            let path = e.unwrap().path();
            if path.extension().is_none_or(|x| x != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // Suite cases that name another scene (`[test] scene = ...`) draw nothing.
            if !table_headers(&text).iter().any(|h| h == "[[curve]]") {
                continue;
            }
            let fast = Scene::parse_by_tables(&text, "f").expect("splits").unwrap();
            assert_eq!(fast, Scene::parse_whole(&text, "f").unwrap(), "{path:?}");
            checked += 1;
        }
    }
    assert!(checked >= 15, "{checked}");
    // Other headers, a second canvas, keys before any header: the whole-file parse.
    for text in [
        "[canvas.view]\nleft = 0\n",
        "[canvas]\n[canvas]\n",
        "canvas = { width = 4 }\n[[curve]]\n",
        "[[curve]]\npoints = [\n[0]\n]\n",
    ] {
        assert!(Scene::parse_by_tables(text, "f").is_none(), "{text:?}");
    }
    // A [test] table is skipped by both parses and found by `test_table` either way.
    #[derive(Deserialize, Debug, PartialEq)]
    struct T {
        k: Spanned<i64>,
    }
    let with_test = format!("{GOOD}\n[test]\nk = 5\n");
    assert_eq!(
        Scene::parse_by_tables(&with_test, "f")
            .expect("splits")
            .unwrap(),
        Scene::parse_whole(&with_test, "f").unwrap()
    );
    // Another header: the whole-file parse finds it.
    let split = format!("{GOOD}\n[notes]\nx = 1\n\n[test]\nk = 5\n");
    for text in [&with_test, &split] {
        let (t, at) = test_table::<T>(text, "f").unwrap().unwrap();
        assert_eq!(*t.k.get_ref(), 5);
        let line = text.lines().position(|l| l == "k = 5").unwrap() + 1;
        let e = at.error(Some(t.k.span()), "bad".into()).to_string();
        assert_eq!(e, format!("f:{line}:5: bad"));
    }
    assert!(test_table::<T>(GOOD, "f").unwrap().is_none());
    // Errors come from the whole-file parse, naming the place in the whole file.
    let e = Scene::parse(
        GOOD.replace("width = 4.0", "width = \"4\"").as_str(),
        "s.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("s.toml:13:9: curve 0: invalid type"), "{e}");
}

/// The new keys' errors name their place: alpha, d, param, dash.
#[test]
fn new_keys_are_checked() {
    let curve = |body: &str| format!("[[curve]]\n{body}\n");
    let cases = [
        (
            "kind = \"catmull-rom\"\npoints = [[0, 0], [1, 1]]\nalpha = 1.5",
            "s.toml:4:9: curve 0: alpha must be 0 to 1",
        ),
        (
            "kind = \"cubic\"\npoints = [[0, 0], [1, 1], [2, 0], [3, 1]]\nalpha = 0.5",
            "s.toml:4:9: curve 0: alpha is for catmull-rom",
        ),
        ("kind = \"path\"", "s.toml:2:8: curve 0: a path needs `d`"),
        (
            "kind = \"cubic\"\nd = \"M 0 0 L 1 1\"",
            "s.toml:3:5: curve 0: `d` is for paths only",
        ),
        (
            "kind = \"path\"\nd = \"M 0 0 L 1 1 A 1 1 0 3 1 2 2\"",
            "s.toml:3:26: curve 0: path data: an arc flag must be 0 or 1",
        ),
        (
            "kind = \"path\"\nd = \"M 0 0 L 1 x\"",
            "s.toml:3:16: curve 0: path data: expected a number",
        ),
        (
            "kind = \"line\"\npoints = [[0, 0], [1, 1]]\nparam = \"arc\"",
            "s.toml:4:9: curve 0: param must be",
        ),
        (
            "kind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [1, -2]",
            "s.toml:4:8: curve 0: dash lengths must be 0",
        ),
        (
            "kind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [0, 0]",
            "s.toml:4:8: curve 0: a dash pattern of zeros",
        ),
    ];
    for (body, want) in cases {
        let e = error(&curve(body));
        assert!(e.starts_with(want), "{body:?}: {e}");
    }
    let s = Scene::parse(
        &curve("kind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [3]\nparam = \"arclength\""),
        "s.toml",
    )
    .unwrap();
    assert_eq!(s.curves[0].dash, vec![3.0, 3.0], "an odd list repeats");
    assert_eq!(s.curves[0].param, Param::ArcLength);
}

/// `[animation]` reads the same table by table and whole-file, and a bad value names its
/// place in the file on both paths.
#[test]
fn animation_table() {
    let text = format!("{GOOD}\n[animation]\nframes = 48\nfps = 24\nconstruction = true\n");
    let fast = Scene::parse_by_tables(&text, "a").expect("splits").unwrap();
    assert_eq!(fast, Scene::parse_whole(&text, "a").unwrap());
    let want = Animation {
        frames: Some(48),
        fps: Some(24),
        construction: Some(true),
        ..Animation::default()
    };
    assert_eq!(fast.animation, want);
    assert_eq!(
        Scene::parse(GOOD, "a").unwrap().animation,
        Animation::default()
    );
    let line = text.lines().position(|l| l == "fps = 24").unwrap() + 1;
    let bad = text.replace("fps = 24", "fps = 0");
    let e = Scene::parse(&bad, "a.toml").unwrap_err().to_string();
    assert_eq!(
        e,
        format!("a.toml:{line}:7: animation fps must be 1 to {MAX_FPS}, got 0")
    );
    let whole = Scene::parse_whole(&bad, "a.toml").unwrap_err().to_string();
    assert_eq!(whole, e);
    let e = Scene::parse(&text.replace("fps = 24", "fsp = 24"), "a.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("a.toml:{line}:1:")) && e.contains("fsp"),
        "{e}"
    );
    let e = Scene::parse(&text.replace("frames = 48", "frames = 10001"), "a.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("animation frames must be 1 to 10000"), "{e}");
}

#[test]
fn point_total_is_limited() {
    assert_eq!(point_total_error(MAX_POINTS), None);
    let e = point_total_error(MAX_POINTS + 1).unwrap();
    assert!(e.contains("the limit is 16777216"), "{e}");
}

#[test]
fn colors_need_hex_digits() {
    assert_eq!(parse_color("#ff8000"), Some([1.0, 128.0 / 255.0, 0.0, 1.0]));
    assert_eq!(parse_color("#+f+f+f"), None);
    assert_eq!(parse_color("#-1ffff"), None);
    assert_eq!(parse_color("#ff8000 "), None);
}

#[test]
fn parses_a_scene() {
    let s = Scene::parse(GOOD, "good.toml").unwrap();
    assert_eq!(s.canvas.width, 80);
    assert_eq!(s.canvas.background[3], 128.0 / 255.0);
    assert_eq!(s.canvas.view.near, -1.0);
    assert_eq!(s.curves[0].samples, SampleCount::Fixed(16));
    assert_eq!(s.curves[1].samples, SampleCount::Fixed(9));
    assert_eq!(s.curves[1].curve.points()[0], Vec4::new(1.0, 1.0, 0.5, 1.0));
    assert_eq!(
        s.curves[1].curve.velocities()[1],
        Vec4::new(0.0, 1.0, 0.0, 0.0)
    );
}

fn error(text: &str) -> String {
    Scene::parse(text, "s.toml").unwrap_err().to_string()
}

#[test]
fn errors_name_file_line_and_curve() {
    let bad_count = GOOD
        .replace("[7, 1]]\ncolor", "]\ncolor")
        .replace(", [6, 5]]", "]");
    let e = error(&bad_count);
    assert!(
        e.starts_with("s.toml:11:10: curve 0: a cubic curve needs 4 points, got 3"),
        "{e}"
    );
    let e = error(&GOOD.replace("\"cubic\"", "\"nurbs\""));
    assert!(
        e.contains("s.toml:10:8: curve 0: unknown kind \"nurbs\""),
        "{e}"
    );
    let e = error(&GOOD.replace("width = 4.0", "widht = 4.0"));
    assert!(
        e.contains("s.toml:13:1") && e.contains("unknown field `widht`"),
        "{e}"
    );
    let e = error(&GOOD.replace("width = 4.0", "width = 0.0"));
    assert!(e.contains("curve 0: width must be above 0"), "{e}");
    let e = error(&GOOD.replace("width = 4.0", "width = 1e-300"));
    assert!(e.contains("curve 0: width must be above 0"), "{e}");
    let e = error(&GOOD.replace("right = 8.0", "right = 1e-45"));
    assert!(e.contains("too small"), "{e}");
    let e = error(&GOOD.replace(
        "[[1, 1], [2, 5], [6, 5], [7, 1]]",
        "[[1, 1, 0, 0], [2, 5], [6, 5], [7, 1]]",
    ));
    assert!(e.contains("curve 0: point 0 has w = 0"), "{e}");
    let e = error(&GOOD.replace("samples = 9", "samples = 0"));
    assert!(e.contains("curve 1: samples must be 1 to"), "{e}");
    let e = error(&GOOD.replace("[4, 2]]", "[4, nan]]"));
    assert!(
        e.contains("curve 1: point 1 has a non-finite coordinate"),
        "{e}"
    );
    let e = error(&GOOD.replace("[[1, 0], [0, 1]]", "[[1, 0]]"));
    assert!(e.contains("2 welds, 1 velocities"), "{e}");
    let e = error(&GOOD.replace("color = \"#1f77b4\"", "velocities = [[1, 1]]"));
    assert!(
        e.contains("curve 0: velocities are only used by hermite"),
        "{e}"
    );
    let e = error("[canvas]\nwidth = 0\n[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n");
    assert!(
        e.starts_with("s.toml:2:9: canvas width must be 1 to"),
        "{e}"
    );
    let e = error("[[curve]\n");
    assert!(e.starts_with("s.toml:1:"), "{e}");
    let e = error("");
    assert!(e.contains("no [[curve]]"), "{e}");
    let e = Scene::load(Path::new("/nonexistent/x.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("/nonexistent/x.toml: cannot read"), "{e}");
}

#[test]
fn colors() {
    assert_eq!(parse_color("#ff0000"), Some([1.0, 0.0, 0.0, 1.0]));
    assert_eq!(parse_color("#00000000"), Some([0.0; 4]));
    assert_eq!(parse_color("ff0000"), None);
    assert_eq!(parse_color("#ff00"), None);
    assert_eq!(parse_color("#gg0000"), None);
    // CSS Color 4 names, any case; nothing else.
    assert_eq!(parse_color("red"), Some([1.0, 0.0, 0.0, 1.0]));
    assert_eq!(parse_color("SteelBlue"), parse_color("#4682b4"));
    assert_eq!(parse_color("rebeccapurple"), parse_color("#663399"));
    assert_eq!(parse_color("lightgoldenrodyellow"), parse_color("#fafad2"));
    assert_eq!(parse_color("grey"), parse_color("gray"));
    for bad in [
        "",
        "redd",
        "re d",
        "transparent",
        "rgb(1,2,3)",
        "steelblue ",
    ] {
        assert_eq!(parse_color(bad), None, "{bad:?}");
    }
    let s = Scene::parse(
        "[canvas]\nbackground = \"navy\"\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\ncolor = \"steelblue\"\n",
        "a.toml",
    )
    .unwrap();
    assert_eq!(Some(s.canvas.background), parse_color("#000080"));
    assert_eq!(Some(s.curves[0].color), parse_color("#4682b4"));
    let e = Scene::parse(
        "[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\ncolor = \"steelblu\"\n",
        "a.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("is not #rrggbb, #rrggbbaa, a CSS color name"),
        "{e}"
    );
}

/// A path of one zero-length subpath (`M-65.4,9z`, one of the Ghostscript tiger's 240 paths)
/// and one of move-tos only no longer take the scene with them: the first is a dot (SVG's
/// round-cap rule), the second stays in the scene transparent, and each leaves one located
/// note; the other curves load as before.
#[test]
fn paths_without_length_keep_the_scene() {
    let text = "[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n\
                [[curve]]\nkind = \"path\"\nd = \"M-65.4,9z\"\n\
                [[curve]]\nkind = \"path\"\nd = \"M 1 2 M 3 4\"\ncolor = \"red\"\n";
    let s = Scene::parse(text, "t.toml").unwrap();
    assert_eq!(s.curves.len(), 3);
    let dot = &s.curves[1];
    assert_eq!(dot.curve.points(), &[Vec4::new(-65.4, 9.0, 0.0, 1.0); 4]);
    assert_eq!(dot.color[3], 1.0);
    let nothing = &s.curves[2];
    assert_eq!(nothing.curve.points(), &[Vec4::new(1.0, 2.0, 0.0, 1.0); 4]);
    assert_eq!(nothing.color, [1.0, 0.0, 0.0, 0.0], "drawn transparent");
    assert_eq!(s.notes.len(), 2, "{:?}", s.notes);
    assert!(
        s.notes[0].starts_with("t.toml:6:5: curve 1: the path data has no length"),
        "{:?}",
        s.notes
    );
    assert!(s.notes[1].starts_with("t.toml:9:5: curve 2: the path data is move-tos only"));
    // Negative control: a path that draws has no note.
    let plain = Scene::parse(
        "[[curve]]\nkind = \"path\"\nd = \"M 0 0 L 1 1\"\n",
        "t.toml",
    )
    .unwrap();
    assert!(plain.notes.is_empty());
}

/// `view = "auto"` and a missing view frame the curves' tight box (the arch's top is at
/// y = 2.25, not its control points' 3) with square pixels and a margin of 5% of the
/// shorter side plus half the widest stroke; an explicit view is kept as written.
#[test]
fn auto_view_frames_the_tight_box() {
    let curves =
        "[[curve]]\nkind = \"cubic\"\npoints = [[0, 0], [1, 3], [3, 3], [4, 0]]\nwidth = 10\n\
                  [[curve]]\nkind = \"line\"\npoints = [[0, -1], [4, -1]]\n";
    let auto = Scene::parse(&format!("[canvas]\nview = \"auto\"\n{curves}"), "t.toml").unwrap();
    let missing = Scene::parse(curves, "t.toml").unwrap();
    assert_eq!(auto.canvas.view, missing.canvas.view);
    let v = auto.canvas.view;
    let (w, h) = (800.0f64, 600.0f64);
    let px = |x: f64, y: f64| {
        let (l, r, b, t) = (v.left as f64, v.right as f64, v.bottom as f64, v.top as f64);
        ((x - l) / (r - l) * w, (t - y) / (t - b) * h)
    };
    // Box x 0..4, y -1..2.25 with a margin of 30 + 5 px: the height decides (3.25 / 530 >
    // 4 / 730).
    let (x0, y0) = px(0.0, -1.0);
    let (x1, y1) = px(4.0, 2.25);
    assert!(
        (y1 - 35.0).abs() < 1e-3 && (y0 - 565.0).abs() < 1e-3,
        "{y0} {y1}"
    );
    assert!((x0 + x1 - w).abs() < 1e-3, "centred across: {x0} {x1}");
    let per_px_x = (v.right - v.left) as f64 / w;
    let per_px_y = (v.top - v.bottom) as f64 / h;
    assert!((per_px_x / per_px_y - 1.0).abs() < 1e-6, "square pixels");
    // One point: a world unit across the shorter side less the margins (30 + 1 px).
    let dot = Scene::parse(
        "[[curve]]\nkind = \"line\"\npoints = [[5, 5], [5, 5]]\n",
        "t.toml",
    )
    .unwrap()
    .canvas
    .view;
    assert!(
        ((dot.top - dot.bottom) as f64 - 600.0 / 538.0).abs() < 1e-5,
        "{dot:?}"
    );
    assert_eq!((dot.left + dot.right) / 2.0, 5.0);
    // Negative control: an explicit view is not reframed.
    let explicit = Scene::parse(
        &format!("[canvas]\nview = {{ left = 0, right = 8, bottom = 0, top = 6 }}\n{curves}"),
        "t.toml",
    )
    .unwrap();
    assert_eq!(
        (explicit.canvas.view.left, explicit.canvas.view.right),
        (0.0, 8.0)
    );
    // A word other than auto is one located line.
    let e = Scene::parse(&format!("[canvas]\nview = \"fit\"\n{curves}"), "t.toml").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("t.toml:2:8: view must be \"auto\" or a table"),
        "{e}"
    );
}

/// Where a scene draws outside its view: each curve's tight box grown by half its stroke,
/// and its control polygon's points grown by 4 px (their dots), in pixels of the canvas.
fn drawn_outside(scene: &Scene) -> Vec<String> {
    let v = scene.canvas.view;
    let (w, h) = (
        f64::from(scene.canvas.width),
        f64::from(scene.canvas.height),
    );
    let px = |x: f64, y: f64| {
        let (l, r, b, t) = (v.left as f64, v.right as f64, v.bottom as f64, v.top as f64);
        ((x - l) / (r - l) * w, (t - y) / (t - b) * h)
    };
    let mut out = Vec::new();
    let mut test = |i: usize, what: &str, x: f64, y: f64, r: f64| {
        let (a, b) = px(x, y);
        if a - r < 0.0 || a + r > w || b - r < 0.0 || b + r > h {
            out.push(format!(
                "curve {i}: {what} at ({x}, {y}) is outside the view"
            ));
        }
    };
    for (i, c) in scene.curves.iter().enumerate() {
        let b = crate::geometry::analysis::bounding_box(&c.curve);
        let half = f64::from(c.width) / 2.0;
        for (x, y) in [(b[0], b[1]), (b[2], b[3])] {
            test(i, "the curve", x, y, half);
        }
        for (p, _) in c.curve.control_polygon() {
            test(
                i,
                "a control point",
                f64::from(p.x / p.w),
                f64::from(p.y / p.w),
                4.0,
            );
        }
    }
    out
}

/// scenes/all-kinds.toml shows every kind, its curves and control polygons inside the view;
/// so does the README's scene example. Negative control: a curve past the view is caught.
#[test]
fn example_scenes_show_everything_inside_their_view() {
    let root = env!("CARGO_MANIFEST_DIR");
    let all = Scene::load(Path::new(&format!("{root}/scenes/all-kinds.toml"))).unwrap();
    let kinds: Vec<CurveKind> = all.curves.iter().map(|c| c.curve.kind()).collect();
    assert_eq!(
        kinds,
        CurveKind::ALL.to_vec(),
        "all nine kinds, in the table's order"
    );
    assert_eq!(drawn_outside(&all), Vec::<String>::new());
    let readme = std::fs::read_to_string(format!("{root}/README.md")).unwrap();
    let section = &readme[readme.find("## Scene files").unwrap()..];
    let block = &section[section.find("```toml\n").unwrap() + 8..];
    let block = &block[..block.find("```").unwrap()];
    let example = Scene::parse(block, "README.md").unwrap();
    assert!(example.curves.len() >= 3);
    assert_eq!(drawn_outside(&example), Vec::<String>::new());
    let past = Scene::parse(
        "[canvas]\nview = { left = 0, right = 8, bottom = 0, top = 6 }\n\
         [[curve]]\nkind = \"line\"\npoints = [[1, 1], [9, 1]]\n",
        "t.toml",
    )
    .unwrap();
    assert_eq!(drawn_outside(&past).len(), 2, "{:?}", drawn_outside(&past));
}

/// `width = 6.0` for a pixel count says in plain words that a whole number is needed (it
/// was serde's "invalid type: floating point `6.0`, expected i64"); other errors keep theirs.
#[test]
fn integers_are_asked_for_in_plain_words() {
    let e = error("[canvas]\nwidth = 6.0\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n");
    assert_eq!(
        e,
        "s.toml:2:9: a whole number is needed here (write 6, not 6.0), got floating point `6.0`"
    );
    let e =
        error("[animation]\nfps = 2.5\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n");
    assert!(
        e.ends_with("a whole number is needed here, got floating point `2.5`"),
        "{e}"
    );
    let e =
        error("[canvas]\nwidth = \"x\"\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\n");
    assert!(
        e.contains("a whole number is needed here, got string \"x\""),
        "{e}"
    );
}

/// Width profiles (issue 19): each form parses to its profile, and every error names the
/// file, line and column of the `width` (or `width_interp`) and the curve.
#[test]
fn width_profiles_parse_and_errors_have_places() {
    let head =
        "[canvas]\nwidth = 100\nheight = 50\n[[curve]]\nkind = \"line\"\npoints = [[0,0],[1,1]]\n";
    let spline = "[canvas]\nwidth = 100\nheight = 50\n[[curve]]\nkind = \"hermite\"\npoints = [[0,0],[1,1],[2,0]]\nvelocities = [[1,0],[1,0],[1,0]]\n";
    let s = Scene::parse(&format!("{head}width = 3\n"), "s.toml").unwrap();
    assert_eq!(
        (s.curves[0].width, s.curves[0].profile.is_none()),
        (3.0, true)
    );
    let s = Scene::parse(&format!("{spline}width = [1, 8, 0]\n"), "s.toml").unwrap();
    let p = s.curves[0].profile.as_ref().unwrap();
    assert_eq!(p.stops, WidthStops::Welds(vec![1.0, 8.0, 0.0]));
    assert_eq!(p.interp, WidthInterp::Linear);
    assert_eq!(s.curves[0].width, 8.0);
    let s = Scene::parse(
        &format!("{head}width = [[0, 1], [0.5, 6], [1, 1]]\nwidth_interp = \"smooth\"\n"),
        "s.toml",
    )
    .unwrap();
    let p = s.curves[0].profile.as_ref().unwrap();
    assert_eq!(
        p.stops,
        WidthStops::Stops(vec![[0.0, 1.0], [0.5, 6.0], [1.0, 1.0]])
    );
    assert_eq!(p.interp, WidthInterp::Smooth);
    // A long list (extracted before toml sees it) reads the same.
    let long: Vec<String> = (0..100)
        .map(|i| format!("[{}, {}]", f64::from(i) / 99.0, 1 + i % 7))
        .collect();
    let s = Scene::parse(&format!("{head}width = [{}]\n", long.join(", ")), "s.toml").unwrap();
    match &s.curves[0].profile.as_ref().unwrap().stops {
        WidthStops::Stops(v) => assert_eq!(v.len(), 100),
        other => panic!("{other:?}"),
    }
    let cases: [(&str, &str, &str); 11] = [
        (spline, "width = [1, 2]\n", "s.toml:8:9: curve 0: width has 2 entries, but a hermite curve has 3 welds"),
        (spline, "width = [1, 0, 2]\n", "s.toml:8:9: curve 0: width (entry 2) must be above 0"),
        (head, "width = [[0.5, 1], [0.4, 2]]\n", "s.toml:7:9: curve 0: width stop 2: stops must be sorted by s"),
        // Issue 32 item 17: the order is named, not the 0 width of a stop out of order.
        (head, "width = [[1, 0], [0, 2]]\n", "s.toml:7:9: curve 0: width stop 2: stops must be sorted by s, each above the last (0 after 1)"),
        (head, "width = [[0, 1], [1.5, 2]]\n", "s.toml:7:9: curve 0: width stop 2: s must be 0 to 1"),
        (head, "width = [[0, 1], [1, 2, 3]]\n", "s.toml:7:9: curve 0: a width stop is [s, w], two numbers"),
        (head, "width = [[0.2, 0], [1, 2]]\n", "s.toml:7:9: curve 0: width (entry 1) must be above 0 and at most 1000 pixels (0 at an end"),
        (head, "width = [[0, 1], [1, 2000]]\n", "s.toml:7:9: curve 0: width (entry 2) must be above 0 and at most 1000"),
        (head, "width = [1, [1, 2]]\n", "s.toml:7:9"),
        (head, "width = 2\nwidth_interp = \"smooth\"\n", "s.toml:8:16: curve 0: width_interp needs a width profile"),
        (head, "width = [1, 2]\nwidth_interp = \"cubic\"\n", "s.toml:8:16: curve 0: width_interp must be \"linear\" or \"smooth\""),
    ];
    for (base, key, want) in cases {
        let e = error(&format!("{base}{key}"));
        assert!(e.starts_with(want), "{key}: {e}");
    }
    let e = error(&format!("{head}width = [1, [1, 2]]\n"));
    assert!(e.contains("mixes numbers and [s, w] stops"), "{e}");
    let e = error(&format!("{head}width = []\n"));
    assert!(e.contains("curve 0: width has 0 entries"), "{e}");
    let e = error(&format!("{head}width = [0, 0]\n"));
    assert!(e.contains("curve 0: width is 0 everywhere"), "{e}");
    let e = error(&format!("{head}width_interp = \"smooth\"\n"));
    assert!(
        e.contains("s.toml:7:16: curve 0: width_interp needs"),
        "{e}"
    );
}

/// Fills (issue 29): `fill` takes every colour form, `color = "none"` leaves the stroke out,
/// `fill_rule` names a rule; each mistake is an error at its place; no key means no fill,
/// the stroke on and the nonzero rule; the keys round-trip through `to_toml`.
#[test]
fn fills_and_their_errors() {
    let with = |keys: &str| GOOD.replace("width = 4.0", &format!("width = 4.0\n{keys}"));
    let s = Scene::parse(GOOD, "s.toml").unwrap();
    assert_eq!((s.curves[0].fill, s.curves[0].stroked), (None, true));
    let none = with("fill = \"steelblue\"\nfill_rule = \"evenodd\"")
        .replace("color = \"#1f77b4\"", "color = \"none\"");
    let s = Scene::parse(&none, "s.toml").unwrap();
    let c = &s.curves[0];
    assert_eq!(
        c.fill,
        Some(Fill::new(
            [70.0 / 255.0, 130.0 / 255.0, 180.0 / 255.0, 1.0],
            FillRule::EvenOdd
        ))
    );
    assert!(!c.stroked);
    let back = Scene::parse(&s.to_toml(), "back.toml").unwrap();
    assert_eq!(
        (back.curves[0].fill, back.curves[0].stroked),
        (c.fill, false)
    );
    let e = error(&with("fill_rule = \"evenodd\""));
    assert!(
        e.starts_with("s.toml:14:13: curve 0: fill_rule needs a fill"),
        "{e}"
    );
    let e = error(&with("fill = \"red\"\nfill_rule = \"odd\""));
    assert!(
        e.starts_with(
            "s.toml:15:13: curve 0: fill_rule must be \"nonzero\" or \"evenodd\", got \"odd\""
        ),
        "{e}"
    );
    let e = error(&with("fill = \"#12345\""));
    assert!(
        e.starts_with("s.toml:14:8: curve 0: fill \"#12345\" is not"),
        "{e}"
    );
    // "none" is no fill.
    let s = Scene::parse(&with("fill = \"none\""), "s.toml").unwrap();
    assert_eq!(s.curves[0].fill, None);
}
