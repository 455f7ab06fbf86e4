//! Running a suite: render serially on the one queue, compare and encode on worker
//! threads, bless on request.

use super::*;

/// Which references `--bless` writes (Playwright's `--update-snapshots` modes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BlessMode {
    /// Only missing references.
    Missing,
    /// Missing, failing and unreadable ones (a bare `--bless`).
    #[default]
    Changed,
    /// Every case's, passing ones too.
    All,
}

/// How a run behaves.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// How renders are judged.
    pub metric: Metric,
    /// Write references ([`BlessMode`]); `None` judges only.
    pub bless: Option<BlessMode>,
    /// Bless `NAME.png` even where it was recorded with another driver (otherwise
    /// `NAME@DRIVER.png` is written beside it). A per-driver reference in use is still the
    /// one written.
    pub bless_default: bool,
    /// Worker threads for comparison and PNG encoding (1..=[`MAX_JOBS`]).
    pub jobs: usize,
    /// Where failure images go (`NAME-expected.png`, `-actual.png`, `-diff.png`; see
    /// [`Suite::failure_image`]). [`clear_failure_images`] removes an earlier run's.
    pub out_dir: PathBuf,
    /// Keep the images' bytes in the results (and a passing case's reference, for its
    /// thumbnail) for the HTML page; without it a result holds paths only, so a run's memory
    /// does not grow with its failures' images.
    pub keep_images: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            metric: Metric::Tolerance,
            bless: None,
            bless_default: false,
            jobs: 1,
            out_dir: PathBuf::from("target/vkcurves-test"),
            keep_images: false,
        }
    }
}

/// A rendered case on its way to a worker.
pub(super) struct Rendered {
    pub(super) index: usize,
    pub(super) image: RgbaImage,
    pub(super) render_seconds: f64,
}

/// Renders every case in order with `renderer` and checks it on `options.jobs` threads.
/// `on_result` sees each result as soon as it and all before it are done, in case order.
/// Validation messages raised by a render make that case an error. At most `jobs` renders
/// wait for a worker, so memory stays bounded however many cases there are.
pub fn run(
    ctx: &Context,
    renderer: &Renderer<'_>,
    suite: &Suite,
    options: &RunOptions,
    on_result: &(dyn Fn(&CaseResult) + Sync),
) -> Vec<CaseResult> {
    run_as(ctx, renderer, suite, options, &Driver::of(ctx), on_result)
}

/// [`run`] with references judged and blessed for `driver`.
fn run_as(
    ctx: &Context,
    renderer: &Renderer<'_>,
    suite: &Suite,
    options: &RunOptions,
    driver: &Driver,
    on_result: &(dyn Fn(&CaseResult) + Sync),
) -> Vec<CaseResult> {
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
                let started = Instant::now();
                let judge = || check(suite, case, r.image, options, driver);
                let mut result = crate::gpu::timings::time(renderer.timings(), "compare", judge);
                result.render_seconds = r.render_seconds;
                result.check_seconds = started.elapsed().as_secs_f64();
                deliver(r.index, result);
            });
        }
        for (index, case) in suite.cases.iter().enumerate() {
            let started = Instant::now();
            match render_case(ctx, renderer, case) {
                Ok(image) => {
                    // The workers end only when the sender is dropped.
                    let _ = send.send(Rendered {
                        index,
                        image,
                        render_seconds: started.elapsed().as_secs_f64(),
                    });
                }
                Err(message) => deliver(
                    index,
                    CaseResult {
                        case: case.clone(),
                        outcome: Outcome::Error(message),
                        measure: None,
                        pictures: Pictures::default(),
                        reference: None,
                        render_seconds: started.elapsed().as_secs_f64(),
                        check_seconds: 0.0,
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

/// Loads and renders one case; a case that could not be read is its error (a case file that
/// is its own scene reports its scene's error first, which says more): neither rendered nor
/// blessed.
fn render_case(ctx: &Context, renderer: &Renderer<'_>, case: &Case) -> Result<RgbaImage, String> {
    if let Some(e) = &case.error {
        if case.scene_file != case.case_file {
            return Err(e.clone());
        }
    }
    let load = || Scene::load(&case.scene_file);
    let scene =
        crate::gpu::timings::time(renderer.timings(), "parse", load).map_err(|e| e.to_string())?;
    if let Some(e) = &case.error {
        return Err(e.clone());
    }
    let image = case
        .settings
        .render(renderer, &scene)
        .map_err(|e| format!("{}: {e}", case.scene_file.display()))?;
    let messages = ctx.take_validation_messages();
    if messages.is_empty() {
        Ok(image)
    } else {
        Err(format!(
            "{} Vulkan validation message(s) while rendering, see stderr",
            messages.len()
        ))
    }
}

pub(super) fn png_bytes(
    image: &RgbaImage,
    text: &[(&str, &str)],
    compression: PngCompression,
) -> Vec<u8> {
    let mut bytes = Vec::new();
    encode_png(&mut bytes, image, text, compression).expect("encoding into memory");
    bytes
}

/// Writes `bytes` to `path` atomically, creating its directory.
pub(super) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    use std::io::Write as _;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut out = crate::io::output_file::OutputFile::create(path).map_err(|e| e.to_string())?;
    out.file()
        .write_all(bytes)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    out.commit().map_err(|e| e.to_string())
}

/// A reference as found on disk.
enum Found {
    /// No file (and no symlink) there.
    Missing,
    /// It cannot be used: why.
    Unreadable(String),
    /// Its bytes, size and text chunks (pixels not yet decoded).
    Read {
        bytes: Vec<u8>,
        size: (u32, u32),
        text: Vec<(String, String)>,
    },
}

/// Reads the reference at `path`: only a regular file (a FIFO would block the run), the
/// header first (a small file can hold a huge image). A dangling symlink is said to be one.
fn read_reference(path: &Path) -> Found {
    let shown = path.display();
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Found::Missing,
        Err(e) => return Found::Unreadable(format!("{shown}: {e}")),
        Ok(m) if m.file_type().is_symlink() && std::fs::metadata(path).is_err() => {
            let to = std::fs::read_link(path)
                .map(|t| t.display().to_string())
                .unwrap_or_default();
            return Found::Unreadable(format!(
                "{shown}: a dangling symlink (to {to}, which does not exist): restore its \
                 target or remove the link"
            ));
        }
        Ok(_) => {}
    }
    let bytes = match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => return Found::Unreadable(format!("{shown}: not a regular file")),
        Ok(_) => match std::fs::read(path) {
            Ok(b) => b,
            Err(e) => return Found::Unreadable(format!("{shown}: {e}")),
        },
        Err(e) => return Found::Unreadable(format!("{shown}: {e}")),
    };
    match png_header(&bytes, path) {
        Ok((size, text)) => Found::Read { bytes, size, text },
        Err(e) => Found::Unreadable(e.to_string()),
    }
}

/// What judging a render against its reference found.
enum Judged {
    Missing,
    Unreadable(String),
    SizeChanged(String),
    /// Compared: the measure, the decoded reference and the picture of differences.
    Compared(Measure, RgbaImage, RgbaImage),
}

/// Compares one render with its reference (or blesses it) and writes failure images.
pub(super) fn check(
    suite: &Suite,
    case: &Case,
    actual: RgbaImage,
    options: &RunOptions,
    driver: &Driver,
) -> CaseResult {
    let per_driver = case.driver_reference(&driver.tag);
    let use_per_driver = std::fs::symlink_metadata(&per_driver).is_ok();
    let path = if use_per_driver {
        per_driver.clone()
    } else {
        case.reference.clone()
    };
    let found = read_reference(&path);
    let made_with = match &found {
        Found::Read { text, .. } => text
            .iter()
            .find(|(k, _)| k == DRIVER_KEY)
            .map(|(_, v)| v.clone()),
        _ => None,
    };
    let mut result = CaseResult {
        case: case.clone(),
        outcome: Outcome::Pass,
        measure: None,
        pictures: Pictures::default(),
        reference: Some(ReferenceUsed {
            path: path.clone(),
            per_driver: use_per_driver,
            made_with: made_with.clone(),
        }),
        render_seconds: 0.0,
        check_seconds: 0.0,
    };
    // An ignore region outside the image is the case's error (its place in the file), as a
    // bad setting is; the render is shown.
    let size = actual.dimensions();
    if let Some(r) = case.settings.ignore.iter().find(|r| !r.fits(size)) {
        result.outcome = Outcome::Error(r.outside(size));
        result.pictures.actual = failure_picture(suite, case, options, "actual", &actual, driver);
        if let (Some(e), Outcome::Error(m)) = (write_pictures(&result), &mut result.outcome) {
            *m += &format!("; writing the failure images failed: {e}");
        }
        forget_bytes(&mut result, options);
        return result;
    }
    let reference_bytes = match &found {
        Found::Read { bytes, .. } if options.keep_images => Some(bytes.clone()),
        _ => None,
    };
    let judged = match found {
        Found::Missing => Judged::Missing,
        Found::Unreadable(m) => Judged::Unreadable(m),
        Found::Read { size: s, .. } if s != size => {
            Judged::SizeChanged(size_changed(&path, s, size))
        }
        Found::Read { bytes, .. } => match decode_png(&bytes, &path) {
            Err(e) => Judged::Unreadable(e.to_string()),
            Ok((expected, _)) => {
                match measure(&expected, &actual, &case.settings, options.metric) {
                    Ok((m, diff)) => Judged::Compared(m, expected, diff),
                    Err(e) => Judged::Unreadable(format!("{}: {e}", path.display())),
                }
            }
        },
    };
    let passed = matches!(&judged, Judged::Compared(m, ..) if m.matches());
    let bless = match options.bless {
        None => false,
        Some(BlessMode::Missing) => matches!(judged, Judged::Missing),
        Some(BlessMode::Changed) => !passed,
        Some(BlessMode::All) => true,
    };
    if let Judged::Compared(m, ..) = &judged {
        result.measure = Some(m.clone());
    }
    if bless {
        // The file to write: the per-driver one in use; else NAME.png, unless NAME.png
        // records another driver (then NAME@DRIVER.png beside it, without --bless-default).
        let other_driver = made_with.as_deref().is_some_and(|d| !driver.made(d));
        let target = if use_per_driver || (other_driver && !options.bless_default) {
            per_driver
        } else {
            case.reference.clone()
        };
        let was = match judged {
            Judged::Missing => "was missing",
            Judged::Unreadable(_) => "was unreadable",
            _ if passed => "was passing",
            _ => "was failing",
        };
        let png = png_bytes(
            &actual,
            &[(DRIVER_KEY, &driver.description)],
            PngCompression::High,
        );
        result.pictures = Pictures::default();
        result.outcome = match write_file(&target, &png) {
            Ok(()) => Outcome::Blessed {
                bytes: png.len() as u64,
                was: was.into(),
                path: target,
            },
            Err(e) => Outcome::Error(format!("blessing failed: {e}")),
        };
        return result;
    }
    if passed {
        if let Some(png) = reference_bytes {
            result.pictures.reference = Some(Picture {
                path: path.clone(),
                size,
                png,
            });
        }
        return result;
    }
    let bless_hint = || match case.bless_command(&suite.dir) {
        Some(command) => format!("bless it with `{command}` and review the new PNG"),
        None => "bless it with `vkcurves test DIR --bless` and a --filter that selects it, then \
                 review the new PNG (the runner cannot print a pasteable command: the name or \
                 DIR has control characters or is not UTF-8)"
            .into(),
    };
    // The images a reviewer needs, beside each other under the output directory.
    result.pictures.actual = failure_picture(suite, case, options, "actual", &actual, driver);
    // The message: what was found; the images; how to bless.
    let (head, hint, error) = match judged {
        Judged::Missing => (
            format!("missing reference {}: {}", path.display(), bless_hint()),
            String::new(),
            false,
        ),
        // (--bless never replaces a symlink: no command for one.)
        Judged::Unreadable(m) if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_symlink()) => {
            (m, String::new(), true)
        }
        Judged::Unreadable(m) => (
            m,
            format!("; the render is fine: if it is right, {}", bless_hint()),
            true,
        ),
        Judged::SizeChanged(m) => (
            m,
            format!("; if the change is intended, {}", bless_hint()),
            false,
        ),
        Judged::Compared(m, expected, diff) => {
            let mut line = format!("{m}; reference {}", path.display());
            if let Some(r) = &case.settings.reason {
                line += &format!(" (threshold: {r})");
            }
            if let Some(other) = made_with.as_deref().filter(|d| *d != driver.description) {
                line += &format!(
                    "; the reference was made with {other:?}, this run uses {:?}",
                    driver.description
                );
            }
            result.pictures.expected =
                failure_picture(suite, case, options, "expected", &expected, driver);
            result.pictures.diff = failure_picture(suite, case, options, "diff", &diff, driver);
            (
                line,
                format!("; if the change is intended, {}", bless_hint()),
                false,
            )
        }
    };
    let images = match write_pictures(&result) {
        Some(e) => format!("; writing the failure images failed: {e}"),
        None => {
            let paths: Vec<String> = result
                .pictures
                .written()
                .map(|(_, p)| p.path.display().to_string())
                .collect();
            format!("; see {}", paths.join(" "))
        }
    };
    forget_bytes(&mut result, options);
    let message = format!("{head}{images}{hint}");
    result.outcome = if error {
        Outcome::Error(message)
    } else {
        Outcome::Fail(message)
    };
    result
}

/// The failure image `kind` of `case`, encoded (fast) for writing.
fn failure_picture(
    suite: &Suite,
    case: &Case,
    options: &RunOptions,
    kind: &str,
    image: &RgbaImage,
    driver: &Driver,
) -> Option<Picture> {
    let text: &[(&str, &str)] = if kind == "actual" {
        &[(DRIVER_KEY, &driver.description)]
    } else {
        &[]
    };
    Some(Picture {
        path: suite.failure_image(case, &options.out_dir, kind),
        size: image.dimensions(),
        png: png_bytes(image, text, PngCompression::Fast),
    })
}

/// Writes the result's failure images; the first error, if any.
fn write_pictures(result: &CaseResult) -> Option<String> {
    let mut error = None;
    for (_, pic) in result.pictures.written() {
        if let Err(e) = write_file(&pic.path, &pic.png) {
            error.get_or_insert(e);
        }
    }
    error
}

/// Drops the failure images' bytes (written already) unless the run keeps them.
fn forget_bytes(result: &mut CaseResult, options: &RunOptions) {
    if options.keep_images {
        return;
    }
    let p = &mut result.pictures;
    for pic in [&mut p.expected, &mut p.actual, &mut p.diff]
        .into_iter()
        .flatten()
    {
        pic.png = Vec::new();
    }
}

pub(super) fn size_changed(path: &Path, expected: (u32, u32), actual: (u32, u32)) -> String {
    format!(
        "size changed: the reference is {}x{}, the render {}x{}; reference {}",
        expected.0,
        expected.1,
        actual.0,
        actual.1,
        path.display()
    )
}

/// The kinds of failure image, `NAME-KIND.png`.
pub const FAILURE_KINDS: [&str; 3] = ["expected", "actual", "diff"];

impl Suite {
    /// Where `case`'s failure image of `kind` goes: `OUT/NAME-KIND.png`, with NAME the case
    /// file's path under the suite without `.toml`, its bytes kept (two names that are not
    /// UTF-8 never share an image, though their printed names may look alike).
    pub fn failure_image(&self, case: &Case, out_dir: &Path, kind: &str) -> PathBuf {
        let rel = case
            .case_file
            .strip_prefix(&self.dir)
            .unwrap_or(Path::new(&case.name))
            .with_extension("");
        let mut name = rel.into_os_string();
        name.push(format!("-{kind}.png"));
        tidy_path(&out_dir.join(name))
    }

    /// Every failure image the cases of this suite may write under `out_dir`.
    pub fn failure_images(&self, out_dir: &Path) -> Vec<PathBuf> {
        self.cases
            .iter()
            .flat_map(|c| FAILURE_KINDS.map(|k| self.failure_image(c, out_dir, k)))
            .collect()
    }
}

/// Removes the failure images of this suite's cases left in `out_dir` by an earlier run, so
/// the images there are this run's only (a file or symlink; a directory is an error).
pub fn clear_failure_images(suite: &Suite, out_dir: &Path) -> Result<(), SuiteError> {
    for path in suite.failure_images(out_dir) {
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(setup(
                    &path,
                    format!("cannot remove this stale failure image: {e}"),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// The mask of `regions` over an image of `size` (row-major), and how many pixels it covers.
fn mask(regions: &[Region], size: (u32, u32)) -> (Vec<bool>, u64) {
    let mut m = vec![false; size.0 as usize * size.1 as usize];
    for r in regions {
        for y in r.y..r.y + r.height {
            let row = y as usize * size.0 as usize;
            m[row + r.x as usize..row + (r.x + r.width) as usize].fill(true);
        }
    }
    let n = m.iter().filter(|&&b| b).count() as u64;
    (m, n)
}

/// Applies the metric, leaving out the settings' ignore regions (which must fit: checked
/// before); also returns its picture of the differences, the regions hatched.
pub(super) fn measure(
    expected: &RgbaImage,
    actual: &RgbaImage,
    settings: &Settings,
    metric: Metric,
) -> Result<(Measure, RgbaImage), String> {
    if expected.dimensions() != actual.dimensions() {
        return Err(format!(
            "images differ in size: {}x{} and {}x{}",
            expected.width(),
            expected.height(),
            actual.width(),
            actual.height()
        ));
    }
    let (ignored, n_ignored) = mask(&settings.ignore, actual.dimensions());
    // Ignored pixels are made equal (the reference's), so neither metric sees them differ.
    let masked;
    let actual = if n_ignored == 0 {
        actual
    } else {
        let mut a = actual.clone();
        for ((p, e), &skip) in a.pixels_mut().zip(expected.pixels()).zip(&ignored) {
            if skip {
                *p = *e;
            }
        }
        masked = a;
        &masked
    };
    let (measure, mut diff) = match metric {
        Metric::Tolerance => {
            let mut c = compare(expected, actual, settings.threshold).map_err(|e| e.to_string())?;
            let total = u64::from(c.width) * u64::from(c.height);
            let counted = total - n_ignored;
            c.allowed = settings.threshold.budget.pixels(counted);
            c.mean_abs_diff *= total as f64 / counted.max(1) as f64;
            let diff = diff_image(expected, actual, settings.threshold.tolerance);
            (
                Measure::Tolerance {
                    comparison: c,
                    ignored: n_ignored,
                },
                diff,
            )
        }
        Metric::Flip => {
            let (mean, diff) = flip::mean_error(expected, actual)?;
            (
                Measure::Flip {
                    mean,
                    threshold: settings.flip_threshold,
                },
                diff,
            )
        }
    };
    hatch(&mut diff, &ignored);
    Ok((measure, diff))
}

/// Draws diagonal magenta stripes (every 4th diagonal) over the masked pixels of `image`.
pub(super) fn hatch(image: &mut RgbaImage, masked: &[bool]) {
    let w = image.width();
    for (i, (p, &m)) in image.pixels_mut().zip(masked).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        if m && (x + y) % 4 < 2 {
            *p = image::Rgba([255, 0, 255, 255]);
        }
    }
}
