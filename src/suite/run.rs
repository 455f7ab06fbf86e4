//! Running a suite: render serially on the one queue, compare and encode on worker
//! threads, bless on request.

use super::*;

/// How a run behaves.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// How renders are judged.
    pub metric: Metric,
    /// Write the references of missing and failing cases.
    pub bless: bool,
    /// Worker threads for comparison and PNG encoding (1..=[`MAX_JOBS`]).
    pub jobs: usize,
    /// Where failure images go (`NAME-expected.png`, `-actual.png`, `-diff.png`; see
    /// [`Suite::failure_image`]). [`clear_failure_images`] removes an earlier run's.
    pub out_dir: PathBuf,
}

/// A rendered case on its way to a worker.
pub(super) struct Rendered {
    pub(super) index: usize,
    pub(super) image: RgbaImage,
    pub(super) started: Instant,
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
    let mut out = crate::output_file::OutputFile::create(path).map_err(|e| e.to_string())?;
    out.file()
        .write_all(bytes)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    out.commit().map_err(|e| e.to_string())
}

/// Compares one render with its reference (or blesses it) and writes failure images.
pub(super) fn check(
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
    let bless_hint = || match case.bless_command(&suite.dir) {
        Some(command) => format!("bless it with `{command}` and review the new PNG"),
        None => "bless it with `vkcurves test DIR --bless` and a --filter that selects it, then \
                 review the new PNG (the runner cannot print a pasteable command: the name or \
                 DIR has control characters or is not UTF-8)"
            .into(),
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
                    path: suite.failure_image(case, &options.out_dir, "diff"),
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
            path: suite.failure_image(case, &options.out_dir, "expected"),
            png: png_bytes(image, &[], PngCompression::Fast),
        });
    }
    result.pictures.actual = Some(Picture {
        path: suite.failure_image(case, &options.out_dir, "actual"),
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

pub(super) fn size_changed(expected: (u32, u32), actual: (u32, u32)) -> String {
    format!(
        "size changed: the reference is {}x{}, the render {}x{}",
        expected.0, expected.1, actual.0, actual.1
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
        out_dir.join(name)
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

/// Applies the metric; also returns its picture of the differences.
pub(super) fn measure(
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
