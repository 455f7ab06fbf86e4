//! `vkcurves view`: a window on a scene. The event loop and the viewer's state live here;
//! vulkan.rs owns the surface and swapchain, input.rs maps keys and hit-tests points,
//! save.rs writes moved points back into the file.

mod input;
mod save;
mod vulkan;

use crate::flags::FrameFlags;
use anyhow::{bail, Context as _, Result};
use image::RgbaImage;
use input::{Action, Hit};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use vkcurves::{ContextOptions, RenderOptions, Renderer, Scene, View};
use vulkan::{Gpu, Presented};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::keyboard::ModifiersState;
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

/// The key list: `view --help` and the `?`/`H` key print it.
pub(crate) const KEYS_HELP: &str = "Keys and mouse:\n  \
wheel, Left/Right   t -/+ 1/60 (frame stills, as `render --at`)\n  \
Space               play / pause at the scene's [animation] fps, looping\n  \
Home / End          t = 0 / t = 1\n  \
C G K S             toggle construction, ghost, control polygon, constant speed\n  \
drag a point        move a control point, weld or end point (the curve follows)\n  \
drag a handle       a hermite weld's ring P +- V/3: sets its velocity V\n  \
drag the background pan; Ctrl+wheel zooms about the cursor; 0 back to the scene's view\n  \
Ctrl+Z, Ctrl+Shift+Z  undo, redo\n  \
Ctrl+S              write the moved points back into the scene file (comments and layout kept)\n  \
P                   screenshot into --screenshot-dir: NAME-tT.png (NAME.png before t is set)\n  \
? or H              print this list\n  \
Esc, Q, closing the window, Ctrl+C   quit (exit 0)\n\n\
The title shows t, the cursor's world coordinates and the hovered point or handle (curve:index).";

/// What `vkcurves view` was asked for.
pub(crate) struct ViewArgs {
    pub(crate) scene: PathBuf,
    pub(crate) at: Option<f32>,
    pub(crate) frame: FrameFlags,
    pub(crate) render: RenderOptions,
    pub(crate) screenshot_dir: PathBuf,
    pub(crate) screenshot_on_idle: Option<PathBuf>,
    pub(crate) idle_screenshots: Option<PathBuf>,
    pub(crate) frame_times: bool,
}

/// Events sent to the loop from other threads.
#[derive(Debug, Clone, Copy)]
enum Wake {
    /// The scene file (or its directory entry) changed.
    FileChanged,
    /// Ctrl+C or SIGTERM: close the window and exit 0.
    Quit,
}

/// The running loop's proxy, for [`interrupt`].
static PROXY: std::sync::Mutex<Option<EventLoopProxy<Wake>>> = std::sync::Mutex::new(None);

/// Set by [`interrupt`]: the signal has removed unfinished outputs (`main::on_signals`).
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Ctrl+C / SIGTERM (from the signal thread): ends the loop, which then tears the window and
/// the Vulkan objects down and exits 0; before the loop exists, exits at once.
pub(crate) fn interrupt() {
    INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst);
    let proxy = PROXY.lock().ok().and_then(|p| p.clone());
    match proxy {
        Some(p) if p.send_event(Wake::Quit).is_ok() => {}
        _ => std::process::exit(0),
    }
}

/// A reload waits this long for more file events (an editor's write, rename, chmod...).
const RELOAD_SETTLE: Duration = Duration::from_millis(25);

/// Opens the window and runs until it is closed. Returns the exit code.
pub(crate) fn view(options: &ContextOptions, args: ViewArgs) -> Result<i32> {
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    if !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
        bail!("no display: neither DISPLAY nor WAYLAND_DISPLAY is set");
    }
    let scene = crate::io::load_scene(&args.scene)?;
    if args.at.is_some() {
        args.frame.construction_of(&scene)?;
    }
    let event_loop = EventLoop::<Wake>::with_user_event()
        .build()
        .context("connecting to the display")?;
    let proxy = event_loop.create_proxy();
    if let Ok(mut p) = PROXY.lock() {
        *p = Some(proxy.clone());
    }
    let _watcher = watch(&args.scene, proxy)?;

    let (w, h) = input::image_size(&scene, args.render.scale);
    let title = format!("vkcurves view {}", args.scene.display());
    #[allow(deprecated)] // The Vulkan objects must exist (and borrow nothing) before the loop.
    let window = event_loop
        .create_window(
            Window::default_attributes()
                .with_title(&title)
                .with_inner_size(PhysicalSize::new(w, h)),
        )
        .context("opening the window")?;
    // Larger than the screen: the window and the image shrink to fit it.
    let mut render = args.render.clone();
    if let Some(monitor) = window
        .current_monitor()
        .or_else(|| window.primary_monitor())
    {
        let screen = monitor.size();
        let fit =
            (f64::from(screen.width) / f64::from(w)).min(f64::from(screen.height) / f64::from(h));
        if fit < 1.0 && screen.width > 0 && screen.height > 0 {
            render.scale = (f64::from(render.scale) * fit * 0.95) as f32;
            let (w, h) = input::image_size(&scene, render.scale);
            let _ = window.request_inner_size(PhysicalSize::new(w, h));
        }
    }
    let size = window.inner_size();
    let mut gpu = Gpu::new(
        event_loop.display_handle()?.as_raw(),
        window.window_handle()?.as_raw(),
        (size.width, size.height),
        options.validation,
        options.device.as_deref(),
    )?;
    let ctx = gpu.context()?;
    let f = args.frame;
    let framed = f.construction || f.ghost || f.constant_speed;
    let renderer = Renderer::new(&ctx)?;
    let mut app = App {
        window: &window,
        gpu: &mut gpu,
        renderer: &renderer,
        path: args.scene.clone(),
        base: scene.clone(),
        scene,
        view: None,
        error: None,
        options: render,
        flags: args.frame,
        // The frame flags draw a frame (`render` asks for --at with them): t = 1 then, as
        // their keys do.
        t: args.at.or(framed.then_some(1.0)),
        playing: None,
        image: None,
        dirty: true,
        serial: 0,
        shown: None,
        want_shot: None,
        idle_count: 0,
        idle_serial: 0,
        screenshot_dir: args.screenshot_dir,
        screenshot_on_idle: args.screenshot_on_idle,
        idle_screenshots: args.idle_screenshots,
        frame_times: args.frame_times,
        reload_due: None,
        cursor: None,
        hovered: None,
        drag: None,
        undo: Vec::new(),
        redo: Vec::new(),
        modifiers: ModifiersState::empty(),
        failure: None,
    };
    window.request_redraw();
    event_loop.run_app(&mut app)?;
    if let Ok(mut p) = PROXY.lock() {
        *p = None;
    }
    let failure = app.failure.take();
    drop(app);
    drop(renderer);
    drop(ctx);
    drop(gpu);
    drop(window);
    if let Some(e) = failure {
        return Err(e);
    }
    let messages = vulkan::validation_messages();
    if messages > 0 {
        bail!("{messages} validation messages");
    }
    Ok(0)
}

/// Watches the scene's directory (editors replace files) for events on its name.
fn watch(path: &Path, proxy: EventLoopProxy<Wake>) -> Result<notify::RecommendedWatcher> {
    use notify::Watcher as _;
    let name = path.file_name().map(|n| n.to_os_string());
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
        let Ok(event) = event else { return };
        if event.kind.is_access() {
            return;
        }
        if event
            .paths
            .iter()
            .any(|p| p.file_name().map(|n| n.to_os_string()) == name)
        {
            let _ = proxy.send_event(Wake::FileChanged);
        }
    })
    .context("watching the scene file")?;
    watcher
        .watch(&dir, notify::RecursiveMode::NonRecursive)
        .with_context(|| format!("watching {}", dir.display()))?;
    Ok(watcher)
}

/// Why the next frame is read back from the swapchain.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shot {
    /// `--screenshot-on-idle`: write it and exit.
    Exit,
    /// `--idle-screenshots`: write DIR/shot-N.png.
    Idle,
    /// The `P` key.
    Key,
}

/// What the left button is dragging.
enum Drag {
    /// A point.
    Point {
        hit: Hit,
        /// Where the button went down (window pixels) and the point's world (x, y) then:
        /// the point moves by the cursor's displacement, so grabbing it off-centre does not
        /// jump.
        from: PhysicalPosition<f64>,
        origin: (f64, f64),
        /// Whether it has moved (an unmoved click leaves no undo step).
        moved: bool,
    },
    /// The background: the view pans with the cursor, from the view when the button went
    /// down (so the result depends only on the cursor's displacement).
    Pan {
        from: PhysicalPosition<f64>,
        view: View,
    },
}

/// How much one wheel step (Ctrl held) zooms.
const ZOOM_STEP: f64 = 1.25;

struct App<'a, 'c> {
    window: &'a Window,
    gpu: &'a mut Gpu,
    renderer: &'a Renderer<'c>,
    path: PathBuf,
    /// The scene as last loaded from the file; `scene` is it with the user's moves.
    base: Scene,
    scene: Scene,
    /// The panned or zoomed view; None: the scene's own (`scene.canvas.view`).
    view: Option<View>,
    /// The last reload's error (the picture is the last good scene's).
    error: Option<String>,
    options: RenderOptions,
    flags: FrameFlags,
    /// None: the still `render` draws; Some: the frame `render --at t` draws.
    t: Option<f32>,
    /// Playing: the frame index and when the next frame is due.
    playing: Option<(u32, Instant)>,
    image: Option<RgbaImage>,
    /// The scene, t or options changed since `image` was made.
    dirty: bool,
    /// Counts pictures rendered; `shown` is the one last presented.
    serial: u64,
    shown: Option<u64>,
    want_shot: Option<Shot>,
    /// `--idle-screenshots`: how many were written, and the picture the last one showed.
    idle_count: u64,
    idle_serial: u64,
    screenshot_dir: PathBuf,
    screenshot_on_idle: Option<PathBuf>,
    idle_screenshots: Option<PathBuf>,
    frame_times: bool,
    reload_due: Option<Instant>,
    cursor: Option<PhysicalPosition<f64>>,
    hovered: Option<Hit>,
    drag: Option<Drag>,
    undo: Vec<Scene>,
    redo: Vec<Scene>,
    modifiers: ModifiersState,
    failure: Option<anyhow::Error>,
}

impl App<'_, '_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.failure.is_none() {
            self.failure = Some(e);
        }
        event_loop.exit();
    }

    fn changed(&mut self) {
        self.dirty = true;
        self.window.request_redraw();
        self.update_title();
    }

    fn update_title(&self) {
        let name = self
            .path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let mut title = format!("vkcurves view {name}");
        if let Some(e) = &self.error {
            title = format!("{title} - ERROR: {e}");
            self.window.set_title(&title);
            return;
        }
        match self.t {
            Some(t) => title += &format!(" - t = {t:.3}"),
            None => title += " - still",
        }
        if self.playing.is_some() {
            title += " (playing)";
        }
        if let Some(p) = self.cursor {
            let (x, y) = input::to_world(&self.view(), self.image_size(), p.x, p.y);
            title += &format!(" - ({x:.3}, {y:.3})");
        }
        if let Some(h) = self.hovered {
            title += &format!(" - {h}");
        }
        if self.scene != self.base {
            title += " - modified (Ctrl+S saves)";
        }
        self.window.set_title(&title);
    }

    fn image_size(&self) -> (u32, u32) {
        input::image_size(&self.scene, self.options.scale)
    }

    /// The view shown: the panned or zoomed one, else the scene's.
    fn view(&self) -> View {
        self.view.unwrap_or(self.scene.canvas.view)
    }

    /// Renders the current scene at the current t, as `render` (or `render --at`) would,
    /// through the current view (the scene's own unless panned or zoomed).
    fn render(&mut self) -> Result<RgbaImage, vkcurves::RenderError> {
        let own = self.scene.canvas.view;
        self.scene.canvas.view = self.view();
        let image = self.render_scene();
        self.scene.canvas.view = own;
        image
    }

    fn render_scene(&mut self) -> Result<RgbaImage, vkcurves::RenderError> {
        match self.t {
            None => self.renderer.render(&self.scene, &self.options),
            Some(t) => {
                let mut frame =
                    vkcurves::animate::frame_at(&self.scene, t, self.flags.style(&self.scene));
                // (Checked at the start; a reloaded scene with fewer curves draws them all.)
                frame.construction_of = self.flags.curve.filter(|&i| i < self.scene.curves.len());
                self.renderer
                    .render_frame(&self.scene, &self.options, &frame)
            }
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let start = Instant::now();
        if self.dirty || self.image.is_none() {
            self.dirty = false;
            match self.render() {
                Ok(image) => {
                    self.image = Some(image);
                    self.serial += 1;
                }
                Err(e) => {
                    let text = format!("{}: {e}", self.path.display());
                    eprintln!("vkcurves: error: {text}");
                    self.error = Some(text);
                    self.update_title();
                    if self.image.is_none() {
                        return self.fail(event_loop, anyhow::anyhow!("no picture to show"));
                    }
                }
            }
        }
        let rendered = start.elapsed();
        let Some(image) = &self.image else { return };
        let bg = self
            .scene
            .canvas
            .background
            .map(|c| (c * 255.0).round() as u8);
        let shot = self.want_shot.take();
        let presented = match self.gpu.present(image, bg, shot.is_some()) {
            Ok(p) => p,
            Err(e) => return self.fail(event_loop, e),
        };
        if self.frame_times {
            let (w, h) = image.dimensions();
            eprintln!(
                "vkcurves: frame {w}x{h}: render {:.2} ms, present {:.2} ms",
                rendered.as_secs_f64() * 1e3,
                (start.elapsed() - rendered).as_secs_f64() * 1e3
            );
        }
        match presented {
            Presented::Skipped => {
                // Out of date: the swapchain is made anew on the next frame.
                self.want_shot = shot;
                self.window.request_redraw();
            }
            Presented::Shown(pixels) => {
                self.shown = Some(self.serial);
                if let (Some(shot), Some(pixels)) = (shot, pixels) {
                    if let Err(e) = self.write_shot(event_loop, shot, &pixels) {
                        // A closing signal removes unfinished outputs, so a screenshot being
                        // written then fails: that is the close (exit 0), not an error.
                        if !INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst) {
                            self.fail(event_loop, e);
                        }
                    }
                }
            }
        }
    }

    fn write_shot(
        &mut self,
        event_loop: &ActiveEventLoop,
        shot: Shot,
        pixels: &RgbaImage,
    ) -> Result<()> {
        let path = match shot {
            Shot::Exit => self.screenshot_on_idle.clone().expect("set with the flag"),
            Shot::Idle => {
                let dir = self.idle_screenshots.clone().expect("set with the flag");
                self.idle_count += 1;
                dir.join(format!("shot-{}.png", self.idle_count - 1))
            }
            Shot::Key => {
                let stem = self
                    .path
                    .file_stem()
                    .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
                let name = match self.t {
                    Some(t) => format!("{stem}-t{t:.3}.png"),
                    None => format!("{stem}.png"),
                };
                self.screenshot_dir.join(name)
            }
        };
        vkcurves::io::write_png_atomic(
            &path,
            pixels,
            &[("Software", "vkcurves view")],
            vkcurves::io::PngCompression::Fast,
        )
        .with_context(|| path.display().to_string())?;
        eprintln!("vkcurves: screenshot {}", path.display());
        if shot == Shot::Exit {
            event_loop.exit();
        }
        Ok(())
    }

    fn reload(&mut self) {
        match Scene::load(&self.path) {
            Ok(scene) => {
                // The file as last loaded (or as Ctrl+S wrote it): the picture, the user's
                // moves and the undo history stay.
                if scene == self.base && self.error.is_none() {
                    self.update_title();
                    return;
                }
                self.error = None;
                self.base = scene.clone();
                self.scene = scene;
                self.undo.clear();
                self.redo.clear();
                self.drag = None;
                self.changed();
            }
            Err(e) => {
                eprintln!("vkcurves: error: {e}");
                self.error = Some(e.to_string());
                self.update_title();
            }
        }
    }

    /// After Ctrl+S: the file as written (the moved numbers to the digits the zoom needs) is
    /// the new base and the scene shown, and the undo history stays; so the reload that the
    /// watcher brings for this write finds nothing new and clears nothing.
    fn saved(&mut self) {
        match Scene::load(&self.path) {
            Ok(s) if s.curves.len() == self.scene.curves.len() => {
                let redraw = s != self.scene;
                self.base = s.clone();
                self.scene = s;
                if redraw {
                    self.changed();
                } else {
                    self.update_title();
                }
            }
            // Changed by someone else meanwhile: the watcher's reload handles it.
            _ => {}
        }
    }

    fn set_t(&mut self, t: Option<f32>) {
        self.t = t.map(|t| t.clamp(0.0, 1.0));
        self.changed();
    }

    /// Moves t by `steps` frame stills of 1/60.
    fn step_t(&mut self, steps: i32) {
        let n = 60.0;
        let from = match self.t {
            Some(t) => t,
            None if steps > 0 => 0.0,
            None => 1.0,
        };
        let j = ((from * n).round() + steps as f32).clamp(0.0, n);
        self.playing = None;
        self.set_t(Some(j / n));
    }

    fn frames_and_fps(&self) -> (u32, u32) {
        let a = self.scene.animation;
        (
            a.frames.unwrap_or(vkcurves::animate::DEFAULT_FRAMES).max(1),
            a.fps.unwrap_or(vkcurves::animate::DEFAULT_FPS).max(1),
        )
    }

    fn act(&mut self, event_loop: &ActiveEventLoop, action: Action) {
        match action {
            Action::Step(s) => self.step_t(s),
            Action::Home => {
                self.playing = None;
                self.set_t(Some(0.0));
            }
            Action::End => {
                self.playing = None;
                self.set_t(Some(1.0));
            }
            Action::Play => {
                if self.playing.take().is_none() {
                    let (n, _) = self.frames_and_fps();
                    let j = self
                        .t
                        .map_or(0, |t| ((t * (n - 1) as f32).round() as u32).min(n - 1));
                    self.playing = Some((j, Instant::now()));
                    self.set_t(Some(vkcurves::animate::frame_fraction(j, n)));
                }
                self.update_title();
            }
            Action::Construction => {
                self.flags.construction = !self.flags.construction;
                self.t.get_or_insert(1.0);
                self.changed();
            }
            Action::Ghost => {
                self.flags.ghost = !self.flags.ghost;
                self.t.get_or_insert(1.0);
                self.changed();
            }
            Action::ControlPolygon => {
                self.options.control_polygon = !self.options.control_polygon;
                self.changed();
            }
            Action::ConstantSpeed => {
                self.flags.constant_speed = !self.flags.constant_speed;
                self.t.get_or_insert(1.0);
                self.changed();
            }
            Action::Help => eprintln!("{KEYS_HELP}"),
            Action::Screenshot => {
                self.want_shot = Some(Shot::Key);
                self.window.request_redraw();
            }
            Action::Undo => {
                if let Some(s) = self.undo.pop() {
                    self.redo.push(std::mem::replace(&mut self.scene, s));
                    self.changed();
                }
            }
            Action::Redo => {
                if let Some(s) = self.redo.pop() {
                    self.undo.push(std::mem::replace(&mut self.scene, s));
                    self.changed();
                }
            }
            Action::Save => {
                // Digits for the current zoom.
                let world_per_px = input::world_per_px(&self.view(), self.image_size()).0;
                match save::save(&self.path, &self.base, &self.scene, world_per_px) {
                    Ok(n) => {
                        eprintln!(
                            "vkcurves: saved {} ({n} point{} moved)",
                            self.path.display(),
                            if n == 1 { "" } else { "s" }
                        );
                        if n > 0 {
                            self.saved();
                        }
                    }
                    Err(e) => eprintln!("vkcurves: error: saving: {}", crate::io::one_line(&e)),
                }
            }
            Action::ResetView => {
                if self.view.take().is_some() {
                    self.changed();
                }
            }
            Action::Quit => event_loop.exit(),
        }
    }

    /// Ctrl + wheel: `steps` zoom steps (> 0 in) about the cursor.
    fn zoom(&mut self, steps: i32) {
        let size = self.image_size();
        let (w, h) = size;
        let p = self.cursor.unwrap_or(PhysicalPosition::new(
            f64::from(w) / 2.0,
            f64::from(h) / 2.0,
        ));
        let factor = ZOOM_STEP.powi(steps);
        if let Some(v) = input::zoomed(&self.view(), size, p.x, p.y, factor) {
            self.view = Some(v);
            self.hovered = input::hit_test(&self.scene, &v, size, p.x, p.y);
            self.changed();
        }
    }

    fn cursor_moved(&mut self, p: PhysicalPosition<f64>) {
        self.cursor = Some(p);
        let size = self.image_size();
        let view = self.view();
        match &mut self.drag {
            Some(Drag::Point {
                hit,
                from,
                origin,
                moved,
            }) => {
                let (x0, y0) = input::to_world(&view, size, from.x, from.y);
                let (x1, y1) = input::to_world(&view, size, p.x, p.y);
                let (x, y) = (origin.0 + x1 - x0, origin.1 + y1 - y0);
                if let Some(curve) = input::moved_curve(&self.scene, *hit, x, y) {
                    if !*moved {
                        *moved = true;
                        self.undo.push(self.scene.clone());
                        self.redo.clear();
                    }
                    self.scene.curves[hit.curve].curve = curve;
                    self.dirty = true;
                    self.window.request_redraw();
                }
            }
            Some(Drag::Pan { from, view: start }) => {
                let v = input::panned(start, size, p.x - from.x, p.y - from.y);
                if v != view {
                    self.view = Some(v);
                    self.dirty = true;
                    self.window.request_redraw();
                }
            }
            None => self.hovered = input::hit_test(&self.scene, &view, size, p.x, p.y),
        }
        self.update_title();
    }
}

impl ApplicationHandler<Wake> for App<'_, '_> {
    fn resumed(&mut self, _: &ActiveEventLoop) {}

    fn user_event(&mut self, event_loop: &ActiveEventLoop, event: Wake) {
        match event {
            Wake::FileChanged => self.reload_due = Some(Instant::now() + RELOAD_SETTLE),
            Wake::Quit => event_loop.exit(),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                self.gpu.resized((size.width, size.height));
                self.window.request_redraw();
            }
            WindowEvent::ScaleFactorChanged { .. } => {
                let size = self.window.inner_size();
                self.gpu.resized((size.width, size.height));
                self.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                if let Some(a) = input::action(&event.logical_key, self.modifiers) {
                    self.act(event_loop, a);
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y.signum() as i32,
                    MouseScrollDelta::PixelDelta(p) => p.y.signum() as i32,
                };
                if steps != 0 && self.modifiers.control_key() {
                    self.zoom(steps);
                } else if steps != 0 {
                    self.step_t(steps);
                }
            }
            WindowEvent::PinchGesture { delta, .. } if delta.is_finite() && delta != 0.0 => {
                let size = self.image_size();
                let p = self.cursor.unwrap_or_default();
                if let Some(v) = input::zoomed(&self.view(), size, p.x, p.y, delta.exp()) {
                    self.view = Some(v);
                    self.changed();
                }
            }
            WindowEvent::CursorMoved { position, .. } => self.cursor_moved(position),
            WindowEvent::CursorLeft { .. } => {
                self.cursor = None;
                self.hovered = None;
                self.update_title();
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => match state {
                ElementState::Pressed => {
                    self.drag = match (self.hovered, self.cursor) {
                        (Some(hit), Some(from)) => {
                            let origin = input::position(&self.scene, hit).unwrap_or_default();
                            Some(Drag::Point {
                                hit,
                                from,
                                origin,
                                moved: false,
                            })
                        }
                        (None, Some(from)) => Some(Drag::Pan {
                            from,
                            view: self.view(),
                        }),
                        (_, None) => None,
                    };
                }
                ElementState::Released => {
                    self.drag = None;
                    if let Some(p) = self.cursor {
                        let (view, size) = (self.view(), self.image_size());
                        self.hovered = input::hit_test(&self.scene, &view, size, p.x, p.y);
                    }
                    self.update_title();
                }
            },
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        if let Some(due) = self.reload_due {
            if now >= due {
                self.reload_due = None;
                self.reload();
            }
        }
        if let Some((j, due)) = self.playing {
            if now >= due {
                let (n, fps) = self.frames_and_fps();
                let next = (j + 1) % n;
                let period = Duration::from_secs_f64(1.0 / f64::from(fps));
                self.playing = Some((next, (due + period).max(now)));
                self.set_t(Some(vkcurves::animate::frame_fraction(next, n)));
            }
        }
        // Idle: the picture on screen is the current one and nothing is due.
        let idle = !self.dirty
            && self.shown.is_some()
            && self.shown == Some(self.serial)
            && self.want_shot.is_none()
            && self.reload_due.is_none()
            && self.playing.is_none()
            && self.drag.is_none();
        if idle {
            if self.screenshot_on_idle.is_some() {
                self.want_shot = Some(Shot::Exit);
                self.window.request_redraw();
            } else if self.idle_screenshots.is_some() && self.idle_serial < self.serial {
                // One shot per new picture.
                self.idle_serial = self.serial;
                self.want_shot = Some(Shot::Idle);
                self.window.request_redraw();
            }
        }
        let wake = [self.reload_due, self.playing.map(|p| p.1)]
            .into_iter()
            .flatten()
            .min();
        event_loop.set_control_flow(match wake {
            Some(at) => ControlFlow::WaitUntil(at),
            None => ControlFlow::Wait,
        });
    }
}
