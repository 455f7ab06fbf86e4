//! `vkcurves animate` and `render --at`: the golden construction stills fail when mirrored
//! or without their construction; an APNG's frames equal `render --at t_j` exactly; a GIF's
//! frame count and delays; constant speed spaces the rendered markers equally in arc length.

use crate::common::gpu;
use image::RgbaImage;
use std::path::Path;
use std::process::{Command, Output};
use vkcurves::animate::gif_delays;
use vkcurves::animate::{frame_at, frame_fraction, FrameStyle};
use vkcurves::compare::compare;
use vkcurves::cpu::arclength::ArcLength;
use vkcurves::cpu::curve::evaluate_f64;
use vkcurves::io::read_png;
use vkcurves::suite;
use vkcurves::testing::MARKER_COLOR;
use vkcurves::RenderOptions;
use vkcurves::Scene;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn vkcurves(args: &[&str]) -> Output {
    let o = Command::new(env!("CARGO_BIN_EXE_vkcurves"))
        .args(args)
        .env("VKCURVES_VALIDATION", "1")
        .current_dir(root())
        .output()
        .expect("run vkcurves");
    assert!(
        o.status.success(),
        "vkcurves {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    // Not a terminal: no progress bar.
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Each construction case matches its reference; the mirrored frame (1 - t) and the frame
/// without its construction do not.
#[test]
fn construction_stills_fail_mirrored_or_plain() {
    let g = gpu();
    let dir = root().join("tests/golden");
    let cases = suite::discover(&dir, Some("construction-")).unwrap().cases;
    assert_eq!(cases.len(), 3);
    for c in &cases {
        let scene = Scene::load(&c.scene_file).unwrap();
        let expected = read_png(&c.reference).unwrap().0;
        let check = |settings: &suite::Settings| {
            let actual = settings.render(&g.renderer, &scene).unwrap();
            compare(&expected, &actual, c.settings.threshold).unwrap()
        };
        let same = check(&c.settings);
        assert!(same.matches(), "{}: {same}", c.name);
        let t = c.settings.at.unwrap();
        let mirrored = suite::Settings {
            at: Some(1.0 - t),
            ..c.settings.clone()
        };
        let r = check(&mirrored);
        println!("{} at 1 - t: {r}", c.name);
        assert!(!r.matches(), "{} mirrored was not caught: {r}", c.name);
        let plain = suite::Settings {
            construction: false,
            ..c.settings.clone()
        };
        let r = check(&plain);
        println!("{} without construction: {r}", c.name);
        assert!(
            !r.matches(),
            "{} without construction was not caught: {r}",
            c.name
        );
    }
}

/// A decoded APNG frame: its delay (numerator, denominator) and RGBA pixels.
type ApngFrame = ((u16, u16), RgbaImage);

/// Decodes every frame of an APNG: (num_frames, num_plays), and the frames.
fn apng_frames(path: &Path) -> ((u32, u32), Vec<ApngFrame>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let actl = reader.info().animation_control.expect("an APNG");
    let mut frames = Vec::new();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    for _ in 0..actl.num_frames {
        let out = reader.next_frame(&mut buf).unwrap();
        let fc = reader.info().frame_control.expect("fcTL for each frame");
        assert_eq!(
            (fc.width, fc.height),
            (out.width, out.height),
            "full frames"
        );
        let image =
            RgbaImage::from_raw(out.width, out.height, buf[..out.buffer_size()].to_vec()).unwrap();
        frames.push(((fc.delay_num, fc.delay_den), image));
    }
    ((actl.num_frames, actl.num_plays), frames)
}

/// The APNG has N frames of delay 1/fps, loops forever, and frame j is `render --at t_j`
/// with the same options (overlays included: each frame's osculating circle at its t),
/// pixel for pixel; frame j + 1 is not (the comparison can fail).
#[test]
fn apng_frames_equal_render_at() {
    let dir = tempfile::tempdir().unwrap();
    let anim = dir.path().join("a.png");
    let scene = "tests/golden/construction-cubic.toml";
    let n = 5u32;
    vkcurves(&[
        "animate",
        scene,
        "-o",
        anim.to_str().unwrap(),
        "--frames",
        &n.to_string(),
        "--fps",
        "24",
        "--construction",
        "--ghost",
        "--show",
        "curvature,osculating",
    ]);
    let ((frames, plays), decoded) = apng_frames(&anim);
    assert_eq!((frames, plays), (n, 0));
    assert_eq!(decoded.len(), n as usize);
    let stills: Vec<RgbaImage> = (0..n)
        .map(|j| {
            let still = dir.path().join(format!("{j}.png"));
            // f32 Display is the shortest string that reads back as the same f32.
            let t = frame_fraction(j, n).to_string();
            vkcurves(&[
                "render",
                scene,
                "-o",
                still.to_str().unwrap(),
                "--at",
                &t,
                "--construction",
                "--ghost",
                "--show",
                "curvature,osculating",
            ]);
            read_png(&still).unwrap().0
        })
        .collect();
    for (j, ((delay, image), still)) in decoded.iter().zip(&stills).enumerate() {
        assert_eq!(*delay, (1, 24), "frame {j}");
        assert!(
            image.as_raw() == still.as_raw(),
            "frame {j} differs from render --at"
        );
        if let Some(next) = stills.get(j + 1) {
            assert!(
                image.as_raw() != next.as_raw(),
                "frame {j} equals frame {}",
                j + 1
            );
        }
    }
}

/// A GIF has N frames whose delays (1/100 s) average the frame rate, loops forever, and
/// keeps the curve's color exactly.
#[test]
fn gif_frames_and_delays() {
    let dir = tempfile::tempdir().unwrap();
    let anim = dir.path().join("a.gif");
    vkcurves(&[
        "animate",
        "tests/golden/construction-quadratic.toml",
        "-o",
        anim.to_str().unwrap(),
        "--frames",
        "9",
        "--fps",
        "30",
    ]);
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut d = options
        .read_info(std::fs::File::open(&anim).unwrap())
        .unwrap();
    assert_eq!(d.repeat(), gif::Repeat::Infinite);
    let mut delays = Vec::new();
    let mut blue = 0;
    while let Some(f) = d.read_next_frame().unwrap() {
        delays.push(f.delay);
        blue += f
            .buffer
            .chunks(4)
            .filter(|p| p == &[0x1f, 0x77, 0xb4, 255])
            .count();
    }
    assert_eq!(delays, gif_delays(9, 30));
    assert_eq!(delays, [3, 4, 3, 3, 4, 3, 3, 4, 3]);
    assert!(blue > 100, "{blue} pixels of the curve's color");
}

/// With constant speed the markers of the rendered frames (the centroids of the pixels in
/// the marker's color) are equally spaced in arc length within 1% of a step; with uniform t
/// they are not (the negative control).
#[test]
fn constant_speed_markers_in_rendered_frames() {
    let g = gpu();
    let text = "[canvas]\nwidth = 400\nheight = 300\nview = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }\n\
                [[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [1.2, 5.5], [5, 5.5], [7, 1]]\ncolor = \"#1f77b4\"\n";
    let scene = Scene::parse(text, "speed.toml").unwrap();
    let curve = &scene.curves[0].curve;
    let a = ArcLength::new(curve);
    let marker = MARKER_COLOR.map(|c| (c * 255.0).round() as u8);
    // World point of a pixel center: x = 8 (px + 0.5) / 400, y = 6 (1 - (py + 0.5) / 300).
    let n = 6;
    let worst = |constant_speed| {
        let lengths: Vec<f64> = (0..n)
            .map(|j| {
                let style = FrameStyle {
                    constant_speed,
                    ..FrameStyle::default()
                };
                let frame = frame_at(&scene, frame_fraction(j, n), style);
                let image = g
                    .renderer
                    .render_frame(&scene, &RenderOptions::default(), &frame)
                    .unwrap();
                let (mut sx, mut sy, mut k) = (0.0, 0.0, 0.0);
                for (x, y, p) in image.enumerate_pixels() {
                    if p.0[..3] == marker[..3] && p.0[3] == 255 {
                        sx += f64::from(x) + 0.5;
                        sy += f64::from(y) + 0.5;
                        k += 1.0;
                    }
                }
                assert!(k > 50.0, "frame {j}: {k} marker pixels");
                let (x, y) = (8.0 * sx / k / 400.0, 6.0 * (1.0 - sy / k / 300.0));
                // The arc length at the curve point nearest the centroid.
                let t = (0..=20_000)
                    .map(|i| f64::from(i) / 20_000.0)
                    .min_by(|&p, &q| {
                        let d = |t: f64| {
                            let e = evaluate_f64(curve, t).p;
                            (e.x - x).powi(2) + (e.y - y).powi(2)
                        };
                        d(p).total_cmp(&d(q))
                    })
                    .unwrap();
                a.length_at(t)
            })
            .collect();
        let step = a.total() / f64::from(n - 1);
        lengths
            .windows(2)
            .map(|w| ((w[1] - w[0]) - step).abs() / step)
            .fold(0.0, f64::max)
    };
    let even = worst(true);
    let uniform = worst(false);
    println!("worst arc-length step error: constant speed {even:.4}, uniform t {uniform:.4}");
    assert!(even < 0.01, "constant speed: {even}");
    assert!(uniform > 0.05, "uniform t: {uniform}");
}
