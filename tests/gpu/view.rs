//! `vkcurves view` in a window on Xvfb (validation on): what the swapchain shows equals
//! `render`; edits on disk reload; a drag with xdotool moves a point in the saved file.
//! A missing Xvfb or xdotool fails these tests (scripts/setup.sh installs both).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use vkcurves::io::read_png;
use vkcurves::Scene;

/// One X server on a free display, killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

/// Display numbers are picked one test at a time.
static PICK: Mutex<()> = Mutex::new(());

impl Xvfb {
    fn start() -> Xvfb {
        let _one = PICK.lock().unwrap_or_else(|e| e.into_inner());
        let base = 40 + (std::process::id() % 50) * 10;
        for n in base..base + 60 {
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
            if socket.exists() || Path::new(&format!("/tmp/.X{n}-lock")).exists() {
                continue;
            }
            let mut child = match Command::new("Xvfb")
                .args([
                    &format!(":{n}"),
                    "-screen",
                    "0",
                    "1280x1024x24",
                    "-nolisten",
                    "tcp",
                ])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
            {
                Ok(c) => c,
                Err(e) => panic!(
                    "cannot start Xvfb ({e}): the view tests need it; install the xvfb package \
                     (scripts/setup.sh does)"
                ),
            };
            let deadline = Instant::now() + Duration::from_secs(15);
            loop {
                if let Ok(Some(_)) = child.try_wait() {
                    break; // Lost the display to someone else: try the next one.
                }
                if socket.exists() {
                    return Xvfb {
                        child,
                        display: format!(":{n}"),
                    };
                }
                if Instant::now() > deadline {
                    let _ = child.kill();
                    let _ = child.wait();
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        panic!("Xvfb did not start on any display from :{base}");
    }

    fn command(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .env("VKCURVES_VALIDATION", "1");
        c
    }

    fn xdotool(&self, args: &[&str]) -> String {
        let o = self
            .command("xdotool")
            .args(args)
            .output()
            .unwrap_or_else(|e| {
                panic!(
                    "cannot run xdotool ({e}): install the xdotool package (scripts/setup.sh does)"
                )
            });
        assert!(
            o.status.success(),
            "xdotool {args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).into_owned()
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // SIGTERM, so that Xvfb removes its lock file and socket (SIGKILL leaves them).
        let term = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let deadline = Instant::now() + Duration::from_secs(5);
        while term.as_ref().is_ok_and(|s| s.success()) && Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_vkcurves")
}

/// A copy of scenes/NAME.toml in a fresh directory.
fn scene_copy(name: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("{name}.toml"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join("scenes").join(format!("{name}.toml")), &path).unwrap();
    (dir, path)
}

fn pixels(path: &Path) -> image::RgbaImage {
    read_png(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .0
}

/// `vkcurves render SCENE -o OUT ARGS...`, its pixels.
fn render(scene: &Path, args: &[&str]) -> image::RgbaImage {
    let out = scene.with_extension(format!(
        "render-{}.png",
        args.join("").replace(['-', '.'], "")
    ));
    let o = Command::new(exe())
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(&out)
        .args(args)
        .env("VKCURVES_VALIDATION", "1")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "render: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    pixels(&out)
}

/// Runs `view` to completion (with a time limit).
fn run_view(x: &Xvfb, args: &[&std::ffi::OsStr]) -> Output {
    let mut child = x
        .command(exe())
        .arg("view")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(180);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("view did not exit within 180 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("validation"), "validation messages:\n{err}");
    o
}

/// The window's content via `--screenshot-on-idle`, with `extra` options.
fn screenshot(x: &Xvfb, scene: &Path, extra: &[&str]) -> image::RgbaImage {
    let shot = scene.with_extension("shot.png");
    let mut args: Vec<&std::ffi::OsStr> = vec![scene.as_os_str()];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    args.push("--screenshot-on-idle".as_ref());
    args.push(shot.as_os_str());
    let o = run_view(x, &args);
    assert!(
        o.status.success(),
        "view: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    pixels(&shot)
}

#[test]
fn view_shows_what_render_draws() {
    let x = Xvfb::start();
    let (_dir, scene) = scene_copy("fig-4-16-spline");
    let shown = screenshot(&x, &scene, &[]);
    let want = render(&scene, &[]);
    assert_eq!(shown.dimensions(), want.dimensions());
    assert!(shown == want, "the window's pixels differ from `render`'s");
    // Negative controls: a frame mid-way and another scene differ.
    let (_d2, other) = scene_copy("fig-4-15-cubic");
    assert!(render(&other, &[]) != shown);
    assert!(render(&scene, &["--at", "0.5"]) != shown);
}

#[test]
fn view_at_t_shows_what_render_at_draws() {
    let x = Xvfb::start();
    let (_dir, scene) = scene_copy("fig-4-15-cubic");
    let args = ["--at", "0.5", "--construction", "--scale", "2"];
    let shown = screenshot(&x, &scene, &args);
    assert!(
        shown == render(&scene, &args),
        "differs from `render --at 0.5`"
    );
    assert!(shown != render(&scene, &["--at", "0.5", "--scale", "2"]));
    // --construction without --at starts at t = 1.
    let shown = screenshot(&x, &scene, &["--construction"]);
    assert!(shown == render(&scene, &["--at", "1", "--construction"]));
}

/// `view --show` draws the overlays `render --show` draws (and without them it differs).
#[test]
fn view_shows_the_analysis_overlays() {
    let x = Xvfb::start();
    let (_dir, scene) = scene_copy("fig-4-16-spline");
    let args = ["--show", "curvature,inflections,bbox"];
    let shown = screenshot(&x, &scene, &args);
    assert!(
        shown == render(&scene, &args),
        "differs from `render --show`"
    );
    assert!(shown != render(&scene, &[]));
}

#[test]
fn view_without_a_display_says_so() {
    let (_dir, scene) = scene_copy("fig-4-15-cubic");
    let o = Command::new(exe())
        .arg("view")
        .arg(&scene)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("DISPLAY") && err.contains("WAYLAND_DISPLAY"),
        "{err}"
    );
}

/// A running viewer whose stderr lines are collected.
struct Running {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

impl Running {
    fn start(x: &Xvfb, args: &[&std::ffi::OsStr]) -> Running {
        let mut child = x
            .command(exe())
            .arg("view")
            .args(args)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let lines = Arc::new(Mutex::new(Vec::new()));
        let stderr = child.stderr.take().unwrap();
        let sink = lines.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                sink.lock().unwrap().push(line);
            }
        });
        Running { child, lines }
    }

    /// Waits for a stderr line containing `text` after the first `skip` lines; returns its
    /// index.
    fn wait_line(&mut self, text: &str, skip: usize) -> usize {
        let deadline = Instant::now() + Duration::from_secs(120);
        loop {
            if let Some(i) = self
                .lines
                .lock()
                .unwrap()
                .iter()
                .skip(skip)
                .position(|l| l.contains(text))
            {
                return skip + i;
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                panic!("view exited ({status}) before {text:?}: {:?}", self.lines());
            }
            assert!(
                Instant::now() < deadline,
                "no {text:?} on stderr: {:?}",
                self.lines()
            );
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    fn lines(&self) -> Vec<String> {
        self.lines.lock().unwrap().clone()
    }

    /// Ctrl+C (SIGINT): the viewer exits 0.
    fn interrupt(mut self) {
        let ok = Command::new("kill")
            .args(["-INT", &self.child.id().to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
        let status = self.child.wait().unwrap();
        assert_eq!(status.code(), Some(0), "{:?}", self.lines());
        let lines = self.lines();
        assert!(
            !lines.iter().any(|l| l.contains("validation")),
            "validation messages: {lines:?}"
        );
    }
}

/// Replaces the file as editors do: a new file renamed over it.
fn save_as_editor(path: &Path, text: &str) {
    let tmp = path.with_extension("toml.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

#[test]
fn view_reloads_edits_and_keeps_the_picture_on_errors() {
    let x = Xvfb::start();
    let (dir, scene) = scene_copy("fig-4-15-cubic");
    let shots = dir.path().join("shots");
    std::fs::create_dir(&shots).unwrap();
    let original = std::fs::read_to_string(&scene).unwrap();
    let mut view = Running::start(
        &x,
        &[
            scene.as_os_str(),
            "--idle-screenshots".as_ref(),
            shots.as_os_str(),
        ],
    );
    let first = view.wait_line("shot-0.png", 0);
    assert!(pixels(&shots.join("shot-0.png")) == render(&scene, &[]));

    // An edit: another color.
    let edited = original.replacen("color = \"", "color = \"#2ca02c\" # was \"", 1);
    assert_ne!(edited, original);
    let start = Instant::now();
    save_as_editor(&scene, &edited);
    let second = view.wait_line("shot-1.png", first + 1);
    eprintln!("reload shown after {:?}", start.elapsed());
    let want = render(&scene, &[]);
    assert!(pixels(&shots.join("shot-1.png")) == want, "shows the edit");

    // A broken edit: the error as `render` words it, and no new picture.
    save_as_editor(
        &scene,
        &original.replacen("kind = \"cubic\"", "kind = \"cubical\"", 1),
    );
    let broken = Scene::load(&scene).unwrap_err().to_string();
    let at = view.wait_line(&broken, second + 1);
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        !shots.join("shot-2.png").exists(),
        "a broken scene keeps the old picture"
    );

    // The fix recovers.
    save_as_editor(&scene, &original);
    view.wait_line("shot-2.png", at + 1);
    assert!(pixels(&shots.join("shot-2.png")) == render(&scene, &[]));
    view.interrupt();
}

/// The viewer's window id.
fn window(x: &Xvfb) -> String {
    let wid = x.xdotool(&["search", "--name", "vkcurves view"]);
    wid.lines().next().expect("the window").trim().to_string()
}

/// A left-button drag in the window from `a` to `b` (window pixels), in two moves.
fn drag(x: &Xvfb, wid: &str, a: (i32, i32), b: (i32, i32)) {
    let s = |n: i32| n.to_string();
    let pause = || std::thread::sleep(Duration::from_millis(150));
    x.xdotool(&["mousemove", "--window", wid, &s(a.0), &s(a.1)]);
    std::thread::sleep(Duration::from_millis(300));
    x.xdotool(&["mousedown", "1"]);
    pause();
    let mid = ((a.0 + b.0) / 2, (a.1 + b.1) / 2);
    x.xdotool(&["mousemove", "--window", wid, &s(mid.0), &s(mid.1)]);
    pause();
    x.xdotool(&["mousemove", "--window", wid, &s(b.0), &s(b.1)]);
    pause();
    x.xdotool(&["mouseup", "1"]);
    std::thread::sleep(Duration::from_millis(300));
}

/// Keys typed into the window (focused first).
fn keys(x: &Xvfb, wid: &str, keys: &[&str]) {
    x.xdotool(&["windowfocus", wid]);
    std::thread::sleep(Duration::from_millis(200));
    for k in keys {
        x.xdotool(&["key", k]);
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// `--idle-screenshots DIR`: waits for the next shot after stderr line `skip`; returns its
/// pixels and its line's index.
fn next_shot(view: &mut Running, skip: usize) -> (image::RgbaImage, usize) {
    let at = view.wait_line("/shot-", skip);
    let line = view.lines()[at].clone();
    let path = line
        .split_once("screenshot ")
        .map(|(_, p)| p.trim().to_string())
        .unwrap_or_else(|| panic!("not a screenshot line: {line}"));
    (pixels(Path::new(&path)), at)
}

/// The viewer on a copy of scenes/NAME.toml with `extra`, `--idle-screenshots DIR/shots` and
/// `--screenshot-dir DIR/shots` (for `P`); its first shot (the picture as opened) is checked
/// against `render` with `extra`.
fn start_with_shots(
    x: &Xvfb,
    name: &str,
    extra: &[&str],
) -> (tempfile::TempDir, PathBuf, Running, usize) {
    let (dir, scene) = scene_copy(name);
    let shots = dir.path().join("shots");
    std::fs::create_dir(&shots).unwrap();
    let mut args: Vec<&std::ffi::OsStr> = vec![scene.as_os_str()];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    args.push("--idle-screenshots".as_ref());
    args.push(shots.as_os_str());
    args.push("--screenshot-dir".as_ref());
    args.push(shots.as_os_str());
    let mut view = Running::start(x, &args);
    let (first, at) = next_shot(&mut view, 0);
    assert!(
        first == render(&scene, extra),
        "the first picture is `render`'s"
    );
    (dir, scene, view, at)
}

#[test]
fn view_pan_shows_the_shifted_view_and_0_restores_it() {
    let x = Xvfb::start();
    let (dir, scene, mut view, at) = start_with_shots(&x, "fig-4-16-spline", &[]);
    let original = std::fs::read_to_string(&scene).unwrap();
    let wid = window(&x);
    // From a background pixel (no point within 8 px) by (dx, dy) window pixels.
    let (dx, dy) = (-64, 30);
    drag(&x, &wid, (600, 40), (600 + dx, 40 + dy));
    let (panned, at) = next_shot(&mut view, at + 1);

    // The same scene with its view moved against the drag by the matching world distance
    // (the picture follows the cursor; world y is up), each edge in f64, rounded to f32.
    let v = Scene::parse(&original, "s.toml").unwrap().canvas.view;
    let (w, h) = (640.0, 360.0);
    let sx = (f64::from(v.right) - f64::from(v.left)) / w;
    let sy = (f64::from(v.top) - f64::from(v.bottom)) / h;
    let (mx, my) = (f64::from(dx) * sx, f64::from(dy) * sy);
    let e = |edge: f32, by: f64| f64::from((f64::from(edge) + by) as f32);
    let line = "view = { left = 0.0, right = 11.0, bottom = 0.0, top = 6.1875 }";
    assert!(original.contains(line), "the scene's view line changed");
    let shifted_line = format!(
        "view = {{ left = {}, right = {}, bottom = {}, top = {} }}",
        e(v.left, -mx),
        e(v.right, -mx),
        e(v.bottom, my),
        e(v.top, my)
    );
    let shifted = dir.path().join("shifted.toml");
    std::fs::write(&shifted, original.replace(line, &shifted_line)).unwrap();
    let want = render(&shifted, &[]);
    assert!(want != render(&scene, &[]), "the shift shows");
    assert!(
        panned == want,
        "the panned window differs from `render` of {shifted_line}"
    );

    // `0`: the scene's own view again.
    keys(&x, &wid, &["0"]);
    let (back, _) = next_shot(&mut view, at + 1);
    assert!(back == render(&scene, &[]), "`0` restores the scene's view");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), original);
    view.interrupt();
}

#[test]
fn view_drag_and_save_moves_one_point() {
    let x = Xvfb::start();
    let (dir, scene) = scene_copy("fig-4-16-spline");
    let original = std::fs::read_to_string(&scene).unwrap();
    let parsed = Scene::parse(&original, "s.toml").unwrap();
    let shots = dir.path().join("shots");
    std::fs::create_dir(&shots).unwrap();
    let mut view = Running::start(
        &x,
        &[
            scene.as_os_str(),
            "--idle-screenshots".as_ref(),
            shots.as_os_str(),
        ],
    );
    let shown = view.wait_line("shot-0.png", 0);
    let wid = x.xdotool(&["search", "--name", "vkcurves view"]);
    let wid = wid.lines().next().expect("the window").trim().to_string();
    // Weld D = (4, 3.5), point 3; the view is 11 x 6.1875 world units on 640 x 360 pixels.
    let v = &parsed.canvas.view;
    let (w, h) = (640.0, 360.0);
    let px = |x: f32, y: f32| {
        (
            ((x - v.left) / (v.right - v.left) * w).round() as i32,
            ((v.top - y) / (v.top - v.bottom) * h).round() as i32,
        )
    };
    let (x0, y0) = px(4.0, 3.5);
    let (dx, dy) = (40, -24);
    let s = |n: i32| n.to_string();
    x.xdotool(&["mousemove", "--window", &wid, &s(x0), &s(y0)]);
    std::thread::sleep(Duration::from_millis(300));
    x.xdotool(&["mousedown", "1"]);
    std::thread::sleep(Duration::from_millis(100));
    x.xdotool(&[
        "mousemove",
        "--window",
        &wid,
        &s(x0 + dx / 2),
        &s(y0 + dy / 2),
    ]);
    std::thread::sleep(Duration::from_millis(100));
    x.xdotool(&["mousemove", "--window", &wid, &s(x0 + dx), &s(y0 + dy)]);
    std::thread::sleep(Duration::from_millis(100));
    x.xdotool(&["mouseup", "1"]);
    std::thread::sleep(Duration::from_millis(300));
    x.xdotool(&["windowfocus", &wid]);
    std::thread::sleep(Duration::from_millis(200));
    x.xdotool(&["key", "ctrl+s"]);
    view.wait_line("vkcurves: saved", shown + 1);
    let saved = std::fs::read_to_string(&scene).unwrap();
    let changed: Vec<(&str, &str)> = original
        .lines()
        .zip(saved.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(original.lines().count(), saved.lines().count(), "{saved}");
    assert_eq!(changed.len(), 1, "one line changes: {changed:?}");
    assert!(changed[0].0.contains("[4, 3.5]"), "{changed:?}");
    let after = Scene::parse(&saved, "s.toml").unwrap();
    let world_per_px = f64::from(v.right - v.left) / w as f64;
    for (i, (a, b)) in parsed.curves[0]
        .curve
        .points()
        .iter()
        .zip(after.curves[0].curve.points())
        .enumerate()
    {
        if i == 3 {
            let mx = f64::from(b.x - a.x) / world_per_px;
            let my = f64::from(a.y - b.y) / world_per_px;
            assert!(
                (mx - f64::from(dx)).abs() <= 0.125,
                "moved {mx} px in x, want {dx}"
            );
            assert!(
                (my - f64::from(dy)).abs() <= 0.125,
                "moved {my} px in y, want {dy}"
            );
        } else {
            assert_eq!(a, b, "point {i} stays");
        }
    }
    view.interrupt();
}

#[test]
fn view_drag_of_a_hermite_handle_saves_its_velocity() {
    let x = Xvfb::start();
    let (_dir, scene, mut view, at) = start_with_shots(&x, "hermite", &[]);
    let original = std::fs::read_to_string(&scene).unwrap();
    let parsed = Scene::parse(&original, "s.toml").unwrap();
    let wid = window(&x);
    // Weld 1 = (5, 7) with V = (9, 0): its outgoing handle P + V/3 = (8, 7) is at pixel
    // (320, 80) (16 x 9 world units on 640 x 360 pixels, 0.025 a pixel).
    let c = &parsed.curves[0].curve;
    assert_eq!((c.points()[1].x, c.points()[1].y), (5.0, 7.0));
    assert_eq!((c.velocities()[1].x, c.velocities()[1].y), (9.0, 0.0));
    let (dx, dy) = (40, 24);
    drag(&x, &wid, (320, 80), (320 + dx, 80 + dy));
    let (moved, _) = next_shot(&mut view, at + 1);
    assert!(moved != render(&scene, &[]), "the curve follows the handle");
    keys(&x, &wid, &["ctrl+s"]);
    view.wait_line("vkcurves: saved", at + 1);
    let saved = std::fs::read_to_string(&scene).unwrap();
    let changed: Vec<(&str, &str)> = original
        .lines()
        .zip(saved.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(original.lines().count(), saved.lines().count(), "{saved}");
    assert_eq!(changed.len(), 1, "one line changes: {changed:?}");
    assert!(changed[0].0.starts_with("velocities"), "{changed:?}");
    let after = Scene::parse(&saved, "s.toml").unwrap();
    let (a, b) = (&parsed.curves[0].curve, &after.curves[0].curve);
    assert_eq!(a.points(), b.points(), "the welds stay");
    let world_per_px = 16.0 / 640.0;
    for (i, (va, vb)) in a.velocities().iter().zip(b.velocities()).enumerate() {
        if i != 1 {
            assert_eq!(va, vb, "velocity {i} stays");
            continue;
        }
        // V = 3 (H - P): the handle moved (dx, -dy) pixels, so V by three times that.
        let mx = f64::from(vb.x - va.x) / 3.0 / world_per_px;
        let my = f64::from(va.y - vb.y) / 3.0 / world_per_px;
        assert!((mx - f64::from(dx)).abs() <= 0.125, "{mx} px, want {dx}");
        assert!((my - f64::from(dy)).abs() <= 0.125, "{my} px, want {dy}");
    }
    // The saved scene draws what the window showed.
    assert!(
        render(&scene, &[]) == moved,
        "the saved file renders as shown"
    );
    view.interrupt();
}

/// `P`: the window's current picture, written as DIR/shots/NAME (NAME.png before t is set,
/// NAME-tT.png after); waits for its stderr line after line `skip`.
fn key_shot(
    x: &Xvfb,
    wid: &str,
    view: &mut Running,
    dir: &Path,
    name: &str,
    skip: usize,
) -> (image::RgbaImage, usize) {
    // The keys and moves sent before are handled before this one.
    std::thread::sleep(Duration::from_millis(300));
    keys(x, wid, &["p"]);
    let at = view.wait_line(&format!("/{name}"), skip);
    (pixels(&dir.join("shots").join(name)), at)
}

#[test]
fn view_resize_keeps_the_picture_and_recreates_the_swapchain_cleanly() {
    let x = Xvfb::start();
    let (dir, scene, mut view, at) = start_with_shots(&x, "fig-4-16-spline", &[]);
    let want = render(&scene, &[]);
    let wid = window(&x);
    let name = "fig-4-16-spline.png";
    // Larger: the image at the top left, the rest the background; the readback is the
    // image area. Smaller: the image's top-left part. Back: the whole image again.
    let mut skip = at + 1;
    for (w, h) in [(800, 500), (400, 300), (640, 360)] {
        x.xdotool(&["windowsize", &wid, &w.to_string(), &h.to_string()]);
        std::thread::sleep(Duration::from_millis(300));
        let (shown, line) = key_shot(&x, &wid, &mut view, dir.path(), name, skip);
        skip = line + 1;
        let (cw, ch) = (w.min(640), h.min(360));
        assert_eq!(shown.dimensions(), (cw, ch), "at {w}x{h}");
        let crop = image::imageops::crop_imm(&want, 0, 0, cw, ch).to_image();
        assert!(
            shown == crop,
            "at {w}x{h} the image area is not `render`'s pixels"
        );
    }
    // interrupt() checks: exit 0, no validation message (swapchain recreated 3 times).
    view.interrupt();
}

#[test]
fn view_scrub_right_n_times_from_0_equals_render_at_n_over_60() {
    let x = Xvfb::start();
    let extra = ["--at", "0.5", "--construction"];
    let (dir, scene, mut view, at) = start_with_shots(&x, "fig-4-15-cubic", &extra);
    let wid = window(&x);
    let n = 5;
    let mut presses = vec!["Home"];
    presses.extend(std::iter::repeat("Right").take(n));
    keys(&x, &wid, &presses);
    let t = n as f32 / 60.0;
    let name = format!("fig-4-15-cubic-t{t:.3}.png");
    let (shown, _) = key_shot(&x, &wid, &mut view, dir.path(), &name, at + 1);
    let at_t = |t: f32| render(&scene, &["--at", &t.to_string(), "--construction"]);
    assert!(shown == at_t(t), "differs from `render --at {t}`");
    assert!(
        shown != at_t((n - 1) as f32 / 60.0),
        "negative control: one step less"
    );
    view.interrupt();
}

/// Weld D of fig-4-16 (4, 3.5) in window pixels (11 x 6.1875 world on 640 x 360).
const WELD_D: (i32, i32) = (233, 156);

#[test]
fn view_undo_and_redo_a_drag() {
    let x = Xvfb::start();
    let (dir, scene, mut view, at) = start_with_shots(&x, "fig-4-16-spline", &[]);
    let original = render(&scene, &[]);
    let wid = window(&x);
    drag(&x, &wid, WELD_D, (WELD_D.0 + 40, WELD_D.1 - 24));
    let (dragged, at) = next_shot(&mut view, at + 1);
    assert!(dragged != original, "the drag shows");
    let name = "fig-4-16-spline.png";
    keys(&x, &wid, &["ctrl+z"]);
    let (undone, at) = key_shot(&x, &wid, &mut view, dir.path(), name, at + 1);
    assert!(undone == original, "Ctrl+Z: the original picture");
    keys(&x, &wid, &["ctrl+shift+z"]);
    let (redone, _) = key_shot(&x, &wid, &mut view, dir.path(), name, at + 1);
    assert!(redone == dragged, "Ctrl+Shift+Z: the dragged picture again");
    view.interrupt();
}

#[test]
fn view_undo_survives_its_own_save() {
    let x = Xvfb::start();
    let (dir, scene, mut view, at) = start_with_shots(&x, "fig-4-16-spline", &[]);
    let original_text = std::fs::read_to_string(&scene).unwrap();
    let original = render(&scene, &[]);
    let wid = window(&x);
    drag(&x, &wid, WELD_D, (WELD_D.0 + 40, WELD_D.1 - 24));
    let (_, at) = next_shot(&mut view, at + 1);
    keys(&x, &wid, &["ctrl+s"]);
    let at = view.wait_line("vkcurves: saved", at + 1);
    let saved_text = std::fs::read_to_string(&scene).unwrap();
    assert_ne!(saved_text, original_text);
    // The watcher's reload of that write comes and goes (25 ms settle).
    std::thread::sleep(Duration::from_millis(700));
    keys(&x, &wid, &["ctrl+z"]);
    let name = "fig-4-16-spline.png";
    let (undone, at) = key_shot(&x, &wid, &mut view, dir.path(), name, at + 1);
    assert!(
        undone == original,
        "Ctrl+Z after Ctrl+S: the original picture"
    );
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), saved_text);
    // Saving the undone scene writes the weld's numbers back as they were.
    keys(&x, &wid, &["ctrl+s"]);
    view.wait_line("vkcurves: saved", at + 1);
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), original_text);
    view.interrupt();
}

#[test]
fn view_ctrl_wheel_zooms_about_the_cursor() {
    let x = Xvfb::start();
    let (dir, scene, mut view, at) = start_with_shots(&x, "fig-4-16-spline", &[]);
    let original = std::fs::read_to_string(&scene).unwrap();
    let wid = window(&x);
    let (px, py) = (160, 90);
    x.xdotool(&[
        "mousemove",
        "--window",
        &wid,
        &px.to_string(),
        &py.to_string(),
    ]);
    std::thread::sleep(Duration::from_millis(300));
    keys(&x, &wid, &[]);
    // Ctrl + wheel up. winit 0.30 on X11 reports the press and the release of XTEST's wheel
    // button 4 each as a wheel step (a real wheel's scroll valuator gives one step a notch,
    // its emulated button events skipped), so one `click 4` is two steps: 1.25 x 1.25.
    x.xdotool(&["keydown", "ctrl"]);
    x.xdotool(&["click", "4"]);
    x.xdotool(&["keyup", "ctrl"]);
    let (zoomed, at) = next_shot(&mut view, at + 1);

    // Each step keeps the world point under the cursor: each edge cx + (edge - cx) / 1.25, in
    // f64, rounded to f32.
    let v = Scene::parse(&original, "s.toml").unwrap().canvas.view;
    let step = |[l, r, b, t]: [f32; 4]| {
        let [l, r, b, t] = [l, r, b, t].map(f64::from);
        let cx = l + f64::from(px) / 640.0 * (r - l);
        let cy = t - f64::from(py) / 360.0 * (t - b);
        let k = 1.0 / 1.25;
        let e = |edge: f64, c: f64| (c + (edge - c) * k) as f32;
        [e(l, cx), e(r, cx), e(b, cy), e(t, cy)]
    };
    let [l, r, b, t] = step(step([v.left, v.right, v.bottom, v.top])).map(f64::from);
    let line = "view = { left = 0.0, right = 11.0, bottom = 0.0, top = 6.1875 }";
    let zoomed_line = format!("view = {{ left = {l}, right = {r}, bottom = {b}, top = {t} }}");
    let file = dir.path().join("zoomed.toml");
    std::fs::write(&file, original.replace(line, &zoomed_line)).unwrap();
    assert!(
        zoomed == render(&file, &[]),
        "differs from `render` of {zoomed_line}"
    );
    keys(&x, &wid, &["0"]);
    // A wheel event that X delivers late (winit counts XTEST's press and release, see above)
    // can show one more zoomed picture before `0`'s: the scene's view must come within the
    // next few pictures.
    let want = render(&scene, &[]);
    let mut at = at;
    let restored = (0..3).any(|_| {
        let (back, next) = next_shot(&mut view, at + 1);
        at = next;
        back == want
    });
    assert!(restored, "`0` restores the scene's view");
    view.interrupt();
}
