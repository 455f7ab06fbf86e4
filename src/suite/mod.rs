//! Golden-image suites (`vkcurves test DIR`): every `DIR/**/NAME.toml` is a case, rendered
//! with one renderer and compared with `NAME.png` beside it.
//!
//! A case's optional `[test]` table (which rendering ignores) sets its threshold and render
//! options, or names another scene file to draw (`scene = "../x.toml"`) so one scene can be
//! checked several ways without copies; `DIR/vkcurves-test.toml` holds the suite's defaults
//! with the same keys. Rendering is serial on the one queue; comparing and PNG encoding run
//! on `jobs` worker threads. [`report`] writes the results as JUnit XML and an HTML page.

pub mod report;

use crate::compare::{compare, diff_image, Budget, Comparison, Threshold};
use crate::construction::{frame_at, FrameStyle};
use crate::limits::MAX_JOBS;
use crate::png_io::{decode_png, encode_png, png_size, PngCompression};
use crate::render::{RenderOptions, Renderer};
use crate::scene::{self, Locator, Scene, SceneError};
use crate::vk::Context;
use image::RgbaImage;
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;
use thiserror::Error;
use toml::Spanned;

/// The suite's defaults, in the suite's top directory.
pub const DEFAULTS_FILE: &str = "vkcurves-test.toml";
/// The text chunk that records the driver a reference was made with.
pub const DRIVER_KEY: &str = "vkcurves-driver";

/// A suite that cannot run: a missing directory, a bad setting (file:line:col), no cases.
#[derive(Debug, Error)]
pub enum SuiteError {
    /// A bad setting in a case's `[test]` table or the defaults file.
    #[error(transparent)]
    Setting(#[from] SceneError),
    /// The directory, a case or a reference cannot be used.
    #[error("{path}: {message}")]
    Setup {
        /// The file or directory.
        path: String,
        /// What is wrong with it.
        message: String,
    },
}

fn setup(path: &Path, message: impl Into<String>) -> SuiteError {
    SuiteError::Setup {
        path: path.display().to_string(),
        message: message.into(),
    }
}

/// How a render is compared with its reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Metric {
    /// [`crate::compare`]: pixels over a per-channel tolerance, within a budget.
    #[default]
    Tolerance,
    /// NVIDIA FLIP's mean perceptual error, at most `flip_threshold`.
    Flip,
}

/// Default largest mean FLIP error (see the README's table of negative controls).
pub const DEFAULT_FLIP_THRESHOLD: f32 = 0.005;

/// One case's settings: the suite defaults with its `[test]` table applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Pixel tolerance and budget ([`Metric::Tolerance`]).
    pub threshold: Threshold,
    /// Largest mean FLIP error ([`Metric::Flip`]).
    pub flip_threshold: f32,
    /// MSAA sample count to render with (1: analytic coverage).
    pub msaa: u32,
    /// Multiplies the canvas size and stroke widths.
    pub scale: f32,
    /// Draw every curve's control polygon.
    pub control_polygon: bool,
    /// Draw frame `at` of the scene's animation (as `render --at`), with these overlays
    /// (each also on where the scene's `[animation]` table sets it).
    pub at: Option<f32>,
    /// Draw de Casteljau's construction (with `at`).
    pub construction: bool,
    /// Draw the untraced rest faintly (with `at`).
    pub ghost: bool,
    /// Frame fractions are fractions of arc length (with `at`).
    pub constant_speed: bool,
    /// Why the threshold is what it is (shown with failures).
    pub reason: Option<String>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            threshold: Threshold::default(),
            flip_threshold: DEFAULT_FLIP_THRESHOLD,
            msaa: 1,
            scale: 1.0,
            control_polygon: false,
            at: None,
            construction: false,
            ghost: false,
            constant_speed: false,
            reason: None,
        }
    }
}

impl Settings {
    /// The renderer's options for these settings.
    pub fn render_options(&self) -> RenderOptions {
        RenderOptions {
            msaa: self.msaa,
            scale: self.scale,
            control_polygon: self.control_polygon,
            ..RenderOptions::default()
        }
    }

    /// The frame overlays for `scene`: these settings or its `[animation]` table.
    pub fn frame_style(&self, scene: &Scene) -> FrameStyle {
        let a = scene.animation;
        FrameStyle {
            construction: self.construction || a.construction.unwrap_or(false),
            ghost: self.ghost || a.ghost.unwrap_or(false),
            constant_speed: self.constant_speed || a.constant_speed.unwrap_or(false),
        }
    }

    /// Renders `scene` as these settings ask: the still, or frame `at`.
    pub fn render(
        &self,
        renderer: &Renderer<'_>,
        scene: &Scene,
    ) -> Result<RgbaImage, crate::render::RenderError> {
        let options = self.render_options();
        match self.at {
            None => renderer.render(scene, &options),
            Some(t) => {
                let frame = frame_at(scene, t, self.frame_style(scene));
                renderer.render_frame(scene, &options, &frame)
            }
        }
    }
}

/// The keys of a `[test]` table and of [`DEFAULTS_FILE`].
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSettings {
    threshold: Option<Spanned<i64>>,
    budget: Option<Spanned<RawBudget>>,
    flip_threshold: Option<Spanned<f64>>,
    msaa: Option<Spanned<i64>>,
    scale: Option<Spanned<f64>>,
    control_polygon: Option<bool>,
    at: Option<Spanned<f64>>,
    construction: Option<bool>,
    ghost: Option<bool>,
    constant_speed: Option<bool>,
    reason: Option<String>,
    scene: Option<Spanned<String>>,
}

/// `budget = 25` (pixels) or `budget = "0.1%"`.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawBudget {
    Pixels(i64),
    /// Neither a count nor a percentage: read only to say so in the error.
    Number(#[allow(dead_code)] f64),
    Text(String),
}

impl RawSettings {
    /// `base` with these settings applied; values checked, errors placed by `at`.
    fn apply(&self, base: &Settings, at: &Locator<'_>) -> Result<Settings, SceneError> {
        let bad = |span: std::ops::Range<usize>, m: String| at.error(Some(span), m);
        let mut s = base.clone();
        if let Some(t) = &self.threshold {
            s.threshold.tolerance = u8::try_from(*t.get_ref()).map_err(|_| {
                bad(
                    t.span(),
                    format!("threshold must be 0 to 255, got {}", t.get_ref()),
                )
            })?;
        }
        if let Some(b) = &self.budget {
            s.threshold.budget = match b.get_ref() {
                RawBudget::Pixels(n) if *n >= 0 => Some(Budget::Pixels(*n as u64)),
                RawBudget::Pixels(_) | RawBudget::Number(_) => None,
                RawBudget::Text(t) => Budget::parse(t),
            }
            .ok_or_else(|| {
                bad(
                    b.span(),
                    "budget must be a pixel count (25) or a percentage (\"0.1%\")".into(),
                )
            })?;
        }
        if let Some(f) = &self.flip_threshold {
            let v = *f.get_ref();
            if !(v > 0.0 && v <= 1.0) {
                return Err(bad(
                    f.span(),
                    format!("flip_threshold must be above 0 and at most 1, got {v}"),
                ));
            }
            s.flip_threshold = v as f32;
        }
        if let Some(m) = &self.msaa {
            s.msaa = match *m.get_ref() {
                v @ (1 | 2 | 4 | 8) => v as u32,
                v => return Err(bad(m.span(), format!("msaa must be 1, 2, 4 or 8, got {v}"))),
            };
        }
        if let Some(k) = &self.scale {
            let v = *k.get_ref();
            let max = f64::from(crate::limits::MAX_SCALE);
            if !(v > 0.0 && v <= max) {
                return Err(bad(
                    k.span(),
                    format!("scale must be above 0 and at most {max}, got {v}"),
                ));
            }
            s.scale = v as f32;
        }
        if let Some(c) = self.control_polygon {
            s.control_polygon = c;
        }
        if let Some(a) = &self.at {
            let v = *a.get_ref();
            if !(0.0..=1.0).contains(&v) {
                return Err(bad(a.span(), format!("at must be 0 to 1, got {v}")));
            }
            s.at = Some(v as f32);
        }
        for (flag, slot) in [
            (self.construction, &mut s.construction),
            (self.ghost, &mut s.ghost),
            (self.constant_speed, &mut s.constant_speed),
        ] {
            if let Some(v) = flag {
                *slot = v;
            }
        }
        if s.at.is_none() && (s.construction || s.ghost || s.constant_speed) {
            return Err(at.error(
                None,
                "construction, ghost and constant_speed draw a frame: set at (0 to 1) too".into(),
            ));
        }
        if let Some(r) = &self.reason {
            s.reason = Some(r.clone());
        }
        Ok(s)
    }
}

/// One case: `NAME.toml`, the scene it draws, and `NAME.png`.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The path relative to the suite directory, without `.toml`, `/`-separated.
    pub name: String,
    /// The case file, `NAME.toml`.
    pub case_file: PathBuf,
    /// The case file itself, or the file its `scene` key names.
    pub scene_file: PathBuf,
    /// The reference image, `NAME.png`.
    pub reference: PathBuf,
    /// Its settings.
    pub settings: Settings,
    /// Why it cannot be checked, found while reading it: its `[test]` table is not TOML
    /// (`file:line:col: ...`). The case is that ERROR, never judged by the defaults instead.
    pub error: Option<String>,
}

/// The cases of one directory tree, in name order.
#[derive(Clone, Debug)]
pub struct Suite {
    /// As given (messages quote it in commands).
    pub dir: PathBuf,
    /// The cases found.
    pub cases: Vec<Case>,
}

/// Whether `name` is selected by `pattern`: `=NAME` is that case alone, a pattern with `*` or
/// `?` a glob on the whole name, anything else a substring.
pub fn filter_matches(pattern: &str, name: &str) -> bool {
    if let Some(exact) = pattern.strip_prefix('=') {
        return name == exact;
    }
    if !pattern.contains(['*', '?']) {
        return name.contains(pattern);
    }
    fn glob(p: &[char], n: &[char]) -> bool {
        match p.split_first() {
            None => n.is_empty(),
            Some(('*', rest)) => (0..=n.len()).any(|i| glob(rest, &n[i..])),
            Some(('?', rest)) => !n.is_empty() && glob(rest, &n[1..]),
            Some((c, rest)) => n.first() == Some(c) && glob(rest, &n[1..]),
        }
    }
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    glob(&p, &n)
}

/// Finds the cases under `dir` (sorted by name; regular files only, symlinked directories
/// and hidden entries not followed) and reads their settings.
pub fn discover(dir: &Path, filter: Option<&str>) -> Result<Suite, SuiteError> {
    if !dir.is_dir() {
        return Err(setup(dir, "not a directory (give the suite's directory)"));
    }
    let defaults_path = dir.join(DEFAULTS_FILE);
    let defaults = match std::fs::symlink_metadata(&defaults_path) {
        Ok(m) if !m.is_file() => {
            return Err(setup(&defaults_path, "not a regular file"));
        }
        Ok(_) => {
            let text = scene::read_text(&defaults_path)?;
            let file = defaults_path.display().to_string();
            let at = Locator::new(&file, &text, 0);
            let raw: RawSettings =
                toml::from_str(&text).map_err(|e| at.error(e.span(), e.message().to_string()))?;
            if let Some(s) = &raw.scene {
                return Err(at
                    .error(
                        Some(s.span()),
                        "scene belongs in a case's [test] table".into(),
                    )
                    .into());
            }
            raw.apply(&Settings::default(), &at)?
        }
        Err(_) => Settings::default(),
    };
    let mut files = Vec::new();
    collect(dir, dir, &mut files)?;
    files.sort();
    let mut cases = Vec::new();
    for (name, path) in files {
        if filter.is_some_and(|f| !filter_matches(f, &name)) {
            continue;
        }
        match read_case(name.clone(), path.clone(), &defaults) {
            Ok(case) => cases.push(case),
            // A case that is not TOML at all is that case's error: its scene's error if the
            // scene cannot load, else this one (a TOML error inside the [test] table, which
            // the table-by-table scene parser skips); a bad [test] value in valid TOML stays
            // a setup error.
            Err(e) if !scene::read_text(&path).is_ok_and(|t| t.parse::<toml::Table>().is_ok()) => {
                cases.push(Case {
                    name,
                    reference: path.with_extension("png"),
                    scene_file: path.clone(),
                    case_file: path,
                    settings: defaults.clone(),
                    error: Some(e.to_string()),
                })
            }
            Err(e) => return Err(e),
        }
    }
    if cases.is_empty() {
        return Err(setup(
            dir,
            match filter {
                Some(f) => format!("no case matches the filter {f:?}"),
                None => "no cases (NAME.toml scenes with NAME.png beside them)".into(),
            },
        ));
    }
    Ok(Suite {
        dir: dir.to_path_buf(),
        cases,
    })
}

fn collect(root: &Path, dir: &Path, out: &mut Vec<(String, PathBuf)>) -> Result<(), SuiteError> {
    let entries = std::fs::read_dir(dir).map_err(|e| setup(dir, e.to_string()))?;
    for entry in entries {
        let entry = entry.map_err(|e| setup(dir, e.to_string()))?;
        let path = entry.path();
        let file_name = entry.file_name();
        if file_name.to_string_lossy().starts_with('.') {
            continue;
        }
        // DirEntry's type does not follow symlinks: a symlinked directory is not entered
        // (it could loop or leave the suite), and only regular files are cases.
        let kind = entry.file_type().map_err(|e| setup(&path, e.to_string()))?;
        if kind.is_dir() {
            collect(root, &path, out)?;
        } else if kind.is_file()
            && path.extension().is_some_and(|e| e == "toml")
            && !(dir == root && file_name == DEFAULTS_FILE)
        {
            let rel = path.strip_prefix(root).unwrap_or(&path).with_extension("");
            let name = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy())
                .collect::<Vec<_>>()
                .join("/");
            out.push((name, path));
        }
    }
    Ok(())
}

fn read_case(name: String, case_file: PathBuf, defaults: &Settings) -> Result<Case, SuiteError> {
    let text = scene::read_text(&case_file)?;
    let file = case_file.display().to_string();
    let found = scene::test_table::<RawSettings>(&text, &file)?;
    let (settings, scene_file) = match &found {
        None => (defaults.clone(), case_file.clone()),
        Some((raw, at)) => {
            let settings = raw.apply(defaults, at)?;
            let scene_file = match &raw.scene {
                None => case_file.clone(),
                Some(s) => {
                    let here = case_file.parent().unwrap_or(Path::new("."));
                    let target = here.join(s.get_ref());
                    let place = |m: String| at.error(Some(s.span()), m);
                    if scene::table_headers(&text)
                        .iter()
                        .any(|h| h == "[canvas]" || h == "[[curve]]")
                    {
                        return Err(place(
                            "scene names another file, so this file's [canvas] and [[curve]] \
                             tables would be ignored: keep one or the other"
                                .into(),
                        )
                        .into());
                    }
                    if !target.is_file() {
                        let why = if target.exists() {
                            "is not a regular file"
                        } else {
                            "no such file"
                        };
                        return Err(place(format!("scene {}: {why}", target.display())).into());
                    }
                    target
                }
            };
            (settings, scene_file)
        }
    };
    Ok(Case {
        name,
        reference: case_file.with_extension("png"),
        case_file,
        scene_file,
        settings,
        error: None,
    })
}

/// How a run behaves.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// How renders are judged.
    pub metric: Metric,
    /// Write the references of missing and failing cases.
    pub bless: bool,
    /// Worker threads for comparison and PNG encoding (1..=[`MAX_JOBS`]).
    pub jobs: usize,
    /// Where failure images go (`NAME-expected.png`, `-actual.png`, `-diff.png`).
    pub out_dir: PathBuf,
}

/// What the metric measured.
#[derive(Clone, Debug, PartialEq)]
pub enum Measure {
    /// What [`crate::compare`] found.
    Tolerance(Comparison),
    /// The mean FLIP error and the threshold it was held to.
    Flip {
        /// Mean FLIP error over the image.
        mean: f32,
        /// The largest allowed.
        threshold: f32,
    },
}

impl Measure {
    /// Within the metric's threshold.
    pub fn matches(&self) -> bool {
        match self {
            Measure::Tolerance(c) => c.matches(),
            Measure::Flip { mean, threshold } => mean <= threshold,
        }
    }
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Measure::Tolerance(c) => {
                let total = u64::from(c.width) * u64::from(c.height);
                write!(
                    f,
                    "{} of {total} px differ by more than {} (allowed {}), max channel difference {}",
                    c.differing, c.threshold.tolerance, c.allowed, c.max_channel_diff
                )
            }
            Measure::Flip { mean, threshold } => {
                write!(f, "FLIP mean error {mean:.5} (allowed {threshold})")
            }
        }
    }
}

/// What became of one case.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The render matches the reference.
    Pass,
    /// A mismatch, a size change or a missing reference.
    Fail(String),
    /// The case could not be checked: its scene, its render or its reference is unreadable.
    Error(String),
    /// `--bless` wrote the reference (of this many bytes).
    Blessed {
        /// Size of the reference written.
        bytes: u64,
        /// What the reference was before: "was missing", "was unreadable" or "was failing".
        was: String,
    },
}

/// A PNG written for a failure: where, and its bytes (for the HTML page).
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Where it was written.
    pub path: PathBuf,
    /// Its bytes.
    pub png: Vec<u8>,
}

/// The pictures written for a failing case.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Pictures {
    /// The reference as decoded.
    pub expected: Option<Picture>,
    /// The render.
    pub actual: Option<Picture>,
    /// Where the two differ.
    pub diff: Option<Picture>,
}

/// One case's result.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// What became of it.
    pub outcome: Outcome,
    /// What the metric measured, where it ran.
    pub measure: Option<Measure>,
    /// Failure pictures (none for a pass).
    pub pictures: Pictures,
    /// Seconds taken to render and check it.
    pub seconds: f64,
}

impl CaseResult {
    /// The verdict word of the per-case line.
    pub fn verdict(&self) -> &'static str {
        match self.outcome {
            Outcome::Pass => "PASS",
            Outcome::Fail(_) => "FAIL",
            Outcome::Error(_) => "ERROR",
            Outcome::Blessed { .. } => "BLESSED",
        }
    }

    /// One line: verdict, name, what the metric says (or why it could not).
    pub fn line(&self) -> String {
        let measure = self.measure.as_ref().map(|m| m.to_string());
        let detail = match &self.outcome {
            Outcome::Pass => measure.unwrap_or_default(),
            Outcome::Fail(m) | Outcome::Error(m) => m.clone(),
            Outcome::Blessed { bytes, was } => {
                format!(
                    "{was}: wrote {} ({bytes} bytes)",
                    self.case.reference.display()
                )
            }
        };
        // Control characters (in a case's name, its paths) would forge or split lines.
        format!("{:<7} {}: {detail}", self.verdict(), self.case.name)
            .chars()
            .map(|c| {
                if c.is_control() {
                    c.escape_default().to_string()
                } else {
                    c.to_string()
                }
            })
            .collect()
    }
}

/// Counts of a finished run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Cases that passed.
    pub passed: usize,
    /// Cases that failed.
    pub failed: usize,
    /// Cases that could not be checked.
    pub errors: usize,
    /// Cases whose references were written.
    pub blessed: usize,
}

impl Summary {
    /// Counts `results`' outcomes.
    pub fn of(results: &[CaseResult]) -> Summary {
        let mut s = Summary::default();
        for r in results {
            match r.outcome {
                Outcome::Pass => s.passed += 1,
                Outcome::Fail(_) => s.failed += 1,
                Outcome::Error(_) => s.errors += 1,
                Outcome::Blessed { .. } => s.blessed += 1,
            }
        }
        s
    }

    /// No failures and no errors (blessed cases count as done).
    pub fn success(&self) -> bool {
        self.failed == 0 && self.errors == 0
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} passed, {} failed, {} errors",
            self.passed, self.failed, self.errors
        )?;
        if self.blessed > 0 {
            write!(f, ", {} blessed", self.blessed)?;
        }
        Ok(())
    }
}

/// Quotes `s` for a POSIX shell when it needs it.
fn shell_word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./,:=+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The command that blesses `case` of the suite in `dir`.
pub fn bless_command(dir: &Path, case: &str) -> String {
    format!(
        "vkcurves test {} --bless --filter {}",
        shell_word(&dir.display().to_string()),
        shell_word(&format!("={case}"))
    )
}

/// A rendered case on its way to a worker.
struct Rendered {
    index: usize,
    image: RgbaImage,
    started: Instant,
}

/// Renders every case in order with `renderer` and checks it on `options.jobs` threads.
/// `on_result` sees each result as soon as it and all before it are done, in case order.
/// Validation messages raised by a render make that case an error.
pub fn run(
    ctx: &Context,
    renderer: &Renderer<'_>,
    suite: &Suite,
    options: &RunOptions,
    on_result: &(dyn Fn(&CaseResult) + Sync),
) -> Vec<CaseResult> {
    let driver = ctx.info().driver_description();
    let n = suite.cases.len();
    let ordered = std::sync::Mutex::new((0usize, vec![None; n]));
    let deliver = |index: usize, result: CaseResult| {
        let mut guard = ordered.lock().unwrap_or_else(|e| e.into_inner());
        let (next, slots) = &mut *guard;
        slots[index] = Some(result);
        while *next < n {
            match &slots[*next] {
                Some(r) => on_result(r),
                None => break,
            }
            *next += 1;
        }
    };
    let jobs = options.jobs.clamp(1, MAX_JOBS);
    let (send, receive) = std::sync::mpsc::sync_channel::<Rendered>(jobs);
    let receive = std::sync::Mutex::new(receive);
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                let next = receive.lock().unwrap_or_else(|e| e.into_inner()).recv();
                let Ok(r) = next else { break };
                let case = &suite.cases[r.index];
                let mut result = check(suite, case, r.image, options, &driver);
                result.seconds = r.started.elapsed().as_secs_f64();
                deliver(r.index, result);
            });
        }
        for (index, case) in suite.cases.iter().enumerate() {
            let started = Instant::now();
            // A case that could not be read is its error, after its scene's own (if any):
            // neither rendered nor blessed.
            let image = Scene::load(&case.scene_file)
                .map_err(|e| e.to_string())
                .and_then(|s| case.error.clone().map_or(Ok(s), Err))
                .and_then(|s| {
                    case.settings
                        .render(renderer, &s)
                        .map_err(|e| format!("{}: {e}", case.scene_file.display()))
                })
                .and_then(|image| {
                    let messages = ctx.take_validation_messages();
                    if messages.is_empty() {
                        Ok(image)
                    } else {
                        Err(format!(
                            "{} Vulkan validation message(s) while rendering, see stderr",
                            messages.len()
                        ))
                    }
                });
            match image {
                Ok(image) => {
                    // The workers end only when the sender is dropped.
                    let _ = send.send(Rendered {
                        index,
                        image,
                        started,
                    });
                }
                Err(message) => deliver(
                    index,
                    CaseResult {
                        case: case.clone(),
                        outcome: Outcome::Error(message),
                        measure: None,
                        pictures: Pictures::default(),
                        seconds: started.elapsed().as_secs_f64(),
                    },
                ),
            }
        }
        drop(send);
    });
    let (_, slots) = ordered.into_inner().unwrap_or_else(|e| e.into_inner());
    slots
        .into_iter()
        .map(|r| r.expect("every case has a result"))
        .collect()
}

fn png_bytes(image: &RgbaImage, text: &[(&str, &str)], compression: PngCompression) -> Vec<u8> {
    let mut bytes = Vec::new();
    encode_png(&mut bytes, image, text, compression).expect("encoding into memory");
    bytes
}

/// Writes `bytes` to `path` atomically, creating its directory.
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    use std::io::Write as _;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut out = crate::output_file::OutputFile::create(path).map_err(|e| e.to_string())?;
    out.file()
        .write_all(bytes)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    out.commit().map_err(|e| e.to_string())
}

/// Compares one render with its reference (or blesses it) and writes failure images.
fn check(
    suite: &Suite,
    case: &Case,
    actual: RgbaImage,
    options: &RunOptions,
    driver: &str,
) -> CaseResult {
    let mut result = CaseResult {
        case: case.clone(),
        outcome: Outcome::Pass,
        measure: None,
        pictures: Pictures::default(),
        seconds: 0.0,
    };
    let bless_hint = || {
        format!(
            "bless it with `{}` and review the new PNG",
            bless_command(&suite.dir, &case.name)
        )
    };
    // A missing reference fails; an unreadable one is an error; either may be blessed.
    // Only a regular file is read: a FIFO would block the run.
    // The header is read first: a reference of another size fails without being decoded (a
    // small file can hold a huge image).
    let regular = std::fs::metadata(&case.reference).map(|m| m.is_file());
    let mut was = "was failing";
    let expected = match regular.and_then(|ok| {
        if ok {
            std::fs::read(&case.reference)
        } else {
            Err(std::io::Error::other("not a regular file"))
        }
    }) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            was = "was missing";
            Err(Outcome::Fail(format!(
                "missing reference {}: {}",
                case.reference.display(),
                bless_hint()
            )))
        }
        Err(e) => Err(Outcome::Error(format!("{}: {e}", case.reference.display()))),
        Ok(bytes) => match png_size(&bytes, &case.reference) {
            Ok(size) if size != actual.dimensions() => {
                Err(Outcome::Fail(size_changed(size, actual.dimensions())))
            }
            Ok(_) => decode_png(&bytes, &case.reference).map_err(|e| Outcome::Error(e.to_string())),
            Err(e) => Err(Outcome::Error(e.to_string())),
        },
    };
    if matches!(expected, Err(Outcome::Error(_))) {
        was = "was unreadable";
    }
    let failure = match &expected {
        Err(outcome) => Some(outcome.clone()),
        Ok((image, text)) => match measure(image, &actual, &case.settings, options.metric) {
            Err(m) => Some(Outcome::Fail(m)),
            Ok((m, _)) if m.matches() => {
                result.measure = Some(m);
                None
            }
            Ok((m, diff)) => {
                let mut line = m.to_string();
                if let Some(r) = &case.settings.reason {
                    line += &format!(" (threshold: {r})");
                }
                let made_with = text.iter().find(|(k, _)| k == DRIVER_KEY).map(|(_, v)| v);
                if let Some(other) = made_with.filter(|d| *d != driver) {
                    line += &format!(
                        "; the reference was made with {other:?}, this run uses {driver:?}"
                    );
                }
                result.measure = Some(m);
                result.pictures.diff = Some(Picture {
                    path: failure_path(options, case, "diff"),
                    png: png_bytes(&diff, &[], PngCompression::Fast),
                });
                Some(Outcome::Fail(line))
            }
        },
    };
    let Some(failure) = failure else {
        return result;
    };
    if options.bless {
        let png = png_bytes(&actual, &[(DRIVER_KEY, driver)], PngCompression::High);
        result.pictures = Pictures::default();
        result.outcome = match write_file(&case.reference, &png) {
            Ok(()) => Outcome::Blessed {
                bytes: png.len() as u64,
                was: was.into(),
            },
            Err(e) => Outcome::Error(format!("blessing failed: {e}")),
        };
        return result;
    }
    let mut message = match failure {
        Outcome::Fail(m) => m,
        other => {
            result.outcome = other;
            return result;
        }
    };
    // The images a reviewer needs, beside each other under the output directory.
    if let Ok((image, _)) = &expected {
        result.pictures.expected = Some(Picture {
            path: failure_path(options, case, "expected"),
            png: png_bytes(image, &[], PngCompression::Fast),
        });
    }
    result.pictures.actual = Some(Picture {
        path: failure_path(options, case, "actual"),
        png: png_bytes(&actual, &[(DRIVER_KEY, driver)], PngCompression::Fast),
    });
    let p = &result.pictures;
    let written: Result<Vec<String>, String> = [&p.expected, &p.actual, &p.diff]
        .into_iter()
        .flatten()
        .map(|pic| write_file(&pic.path, &pic.png).map(|()| pic.path.display().to_string()))
        .collect();
    match written {
        Ok(paths) => message += &format!("; see {}", paths.join(" ")),
        Err(e) => message += &format!("; writing the failure images failed: {e}"),
    }
    if was == "was failing" {
        message += &format!("; if the change is intended, {}", bless_hint());
    }
    result.outcome = Outcome::Fail(message);
    result
}

fn size_changed(expected: (u32, u32), actual: (u32, u32)) -> String {
    format!("size changed: the reference is {expected:?}, the render {actual:?}")
}

fn failure_path(options: &RunOptions, case: &Case, kind: &str) -> PathBuf {
    options.out_dir.join(format!("{}-{kind}.png", case.name))
}

/// Applies the metric; also returns its picture of the differences.
fn measure(
    expected: &RgbaImage,
    actual: &RgbaImage,
    settings: &Settings,
    metric: Metric,
) -> Result<(Measure, RgbaImage), String> {
    if expected.dimensions() != actual.dimensions() {
        return Err(size_changed(expected.dimensions(), actual.dimensions()));
    }
    match metric {
        Metric::Tolerance => {
            let c = compare(expected, actual, settings.threshold).map_err(|e| e.to_string())?;
            let diff = diff_image(expected, actual, settings.threshold.tolerance);
            Ok((Measure::Tolerance(c), diff))
        }
        Metric::Flip => {
            let (mean, diff) = flip::mean_error(expected, actual)?;
            Ok((
                Measure::Flip {
                    mean,
                    threshold: settings.flip_threshold,
                },
                diff,
            ))
        }
    }
}

#[cfg(feature = "flip")]
pub mod flip {
    //! NVIDIA FLIP (the `nv-flip` crate): a perceptual difference in 0..1 per pixel.
    use image::{Rgba, RgbaImage};

    /// FLIP compares sRGB color without alpha: each image is composited over white, and,
    /// where any pixel is translucent, over black too (the larger mean counts).
    pub fn mean_error(
        expected: &RgbaImage,
        actual: &RgbaImage,
    ) -> Result<(f32, RgbaImage), String> {
        let translucent = expected
            .pixels()
            .chain(actual.pixels())
            .any(|p| p.0[3] < 255);
        let mut best: Option<(f32, nv_flip::FlipImageFloat)> = None;
        for background in [255u8, 0].iter().take(if translucent { 2 } else { 1 }) {
            let flat = |img: &RgbaImage| {
                let rgb = over(img, *background);
                nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &rgb)
            };
            let map = nv_flip::flip(
                flat(expected),
                flat(actual),
                nv_flip::DEFAULT_PIXELS_PER_DEGREE,
            );
            let mean = nv_flip::FlipPool::from_image(&map).mean();
            if best.as_ref().map_or(true, |(m, _)| mean > *m) {
                best = Some((mean, map));
            }
        }
        let (mean, map) = best.expect("one background at least");
        let colored = map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
        let diff = RgbaImage::from_fn(map.width(), map.height(), |x, y| {
            let i = 3 * (y * map.width() + x) as usize;
            Rgba([colored[i], colored[i + 1], colored[i + 2], 255])
        });
        Ok((mean, diff))
    }

    fn over(img: &RgbaImage, background: u8) -> Vec<u8> {
        let bg = u32::from(background);
        img.pixels()
            .flat_map(|p| {
                let a = u32::from(p.0[3]);
                let mix = move |c: u8| ((u32::from(c) * a + bg * (255 - a) + 127) / 255) as u8;
                [mix(p.0[0]), mix(p.0[1]), mix(p.0[2])]
            })
            .collect()
    }
}

#[cfg(not(feature = "flip"))]
pub mod flip {
    //! Built without the `flip` feature: `--metric flip` is an error.
    use image::RgbaImage;

    pub fn mean_error(_: &RgbaImage, _: &RgbaImage) -> Result<(f32, RgbaImage), String> {
        Err("this vkcurves was built without the `flip` feature (NVIDIA FLIP)".into())
    }
}

/// Whether `metric` is available in this build.
pub fn metric_available(metric: Metric) -> bool {
    metric == Metric::Tolerance || cfg!(feature = "flip")
}

#[cfg(test)]
mod tests;
