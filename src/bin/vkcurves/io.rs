//! What every command shares: outputs that never replace an input, stdout that reports
//! its failures, progress bars on a terminal only, and closing the context.

use anyhow::{bail, Context as _, Result};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use vkcurves::io::OutputFile;
use vkcurves::Context;

/// `--timings`: the command's stages, when asked for ([`start_timings`]).
static TIMINGS: std::sync::OnceLock<std::sync::Arc<vkcurves::Timings>> = std::sync::OnceLock::new();

/// Starts the clock of `--timings`: the command's stages are recorded from here on.
pub(crate) fn start_timings() {
    let _ = TIMINGS.set(std::sync::Arc::new(vkcurves::Timings::new()));
}

/// The command's timings, when `--timings` was given (for `Renderer::set_timings`).
pub(crate) fn timings() -> Option<std::sync::Arc<vkcurves::Timings>> {
    TIMINGS.get().cloned()
}

/// Times stage `name` of the command until the guard drops, with `--timings`.
pub(crate) fn stage(name: &'static str) -> Option<vkcurves::timings::StageGuard<'static>> {
    TIMINGS.get().map(|t| t.stage(name))
}

/// Runs `f` as stage `name` of the command ([`stage`]).
pub(crate) fn timed<T>(name: &'static str, f: impl FnOnce() -> T) -> T {
    let _stage = stage(name);
    f()
}

/// Prints the `--timings` report on stderr (nothing without `--timings`).
pub(crate) fn print_timings() {
    if let Some(t) = TIMINGS.get() {
        eprint!("{}", t.report());
    }
}

/// A progress bar on stderr with rate and ETA, only when stderr is a terminal: nothing on a
/// pipe or in CI logs.
pub(crate) fn progress(len: u64, unit: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let template = format!("{{bar:32}} {{pos}}/{{len}} {unit}, {{rate}}, ETA {{eta}}");
    let style = indicatif::ProgressStyle::with_template(&template)
        .expect("a valid template")
        // indicatif's {per_sec} prints four decimals (29.0423/s).
        .with_key(
            "rate",
            |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{}", rate(s.per_sec()));
            },
        )
        .progress_chars("=> ");
    indicatif::ProgressBar::new(len).with_style(style)
}
/// On a terminal, says on stderr which file a command wrote (quiet in pipes and CI logs, as
/// the progress bars are). `bar` is suspended around it.
pub(crate) fn say_wrote(path: &Path, bar: &indicatif::ProgressBar) {
    if std::io::stderr().is_terminal() {
        bar.suspend(|| eprintln!("vkcurves: wrote {}", path.display()));
    }
}

/// Loads a scene and prints its notes (a path that is only a dot or draws nothing) on
/// stderr, once.
pub(crate) fn load_scene(path: &Path) -> Result<vkcurves::Scene> {
    load_scene_beside(path, &indicatif::ProgressBar::hidden())
}

/// [`load_scene`] with a progress bar on the terminal, suspended around the notes.
pub(crate) fn load_scene_beside(
    path: &Path,
    bar: &indicatif::ProgressBar,
) -> Result<vkcurves::Scene> {
    let scene = timed("parse", || vkcurves::Scene::load(path))?;
    for note in &scene.notes {
        bar.suspend(|| eprintln!("vkcurves: note: {note}"));
    }
    Ok(scene)
}

/// A progress rate for people: `29.0/s`, `0.43/s`, `1234/s`.
pub(crate) fn rate(per_sec: f64) -> String {
    match per_sec {
        r if !r.is_finite() => "-/s".into(),
        r if r >= 100.0 => format!("{r:.0}/s"),
        r if r >= 1.0 => format!("{r:.1}/s"),
        r => format!("{r:.2}/s"),
    }
}

/// Whether `output` names the same existing file as `input` (an output would replace it).
pub(crate) fn same_file(output: &Path, input: &Path) -> bool {
    match (std::fs::canonicalize(output), std::fs::canonicalize(input)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Makes the Vulkan context, timed as stage `context`.
pub(crate) fn context(options: &vkcurves::ContextOptions) -> Result<Context> {
    Ok(timed("context", || Context::new(options))?)
}

/// Puts an output in place ([`OutputFile::commit`]: flush, sync, rename), timed as stage
/// `write`.
pub(crate) fn commit(out: OutputFile) -> Result<()> {
    Ok(timed("write", || out.commit())?)
}

/// Opens an output (see [`OutputFile`]) unless it would replace one of `inputs`.
pub(crate) fn create_output(path: &Path, inputs: &[PathBuf]) -> Result<OutputFile> {
    if let Some(input) = inputs.iter().find(|i| same_file(path, i)) {
        bail!(
            "{} is the input {}: writing it would replace it; give another output path",
            path.display(),
            input.display()
        );
    }
    Ok(OutputFile::create(path)?)
}

pub(crate) fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Writes `text` and a newline to stdout, returning failures (a full disk, a closed pipe)
/// instead of panicking as `println!` does.
pub(crate) fn say(text: std::fmt::Arguments<'_>) -> Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|()| out.flush())
        .context("writing to stdout")
}
/// `path` made absolute with its existing part's symlinks resolved, so two spellings of one
/// file compare equal even before it exists.
pub(crate) fn resolved(path: &Path) -> PathBuf {
    let mut rest = Vec::new();
    let mut at = path;
    loop {
        if let Ok(real) = std::fs::canonicalize(at) {
            return rest.iter().rev().fold(real, |p, r| p.join(r));
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                at = if parent.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    parent
                };
            }
            _ => return path.to_path_buf(),
        }
    }
}

/// Destroys the context; with validation on, objects still alive are an error.
pub(crate) fn close(ctx: Context) -> Result<()> {
    let leaks = timed("teardown", || ctx.close());
    if !leaks.is_empty() {
        bail!(
            "{} Vulkan object(s) outlived the device (validation, see above)",
            leaks.len()
        );
    }
    Ok(())
}

/// `e` and its causes on one line, `a: b: c`, each cause said once: a library error that
/// already shows its source (`x.png: No such file or directory`) does not repeat it.
pub(crate) fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if line.is_empty() {
            line = text;
        } else if !line.ends_with(&text) {
            line += ": ";
            line += &text;
        }
    }
    line
}

/// What the command line adds to a library error: which command or flag helps.
pub(crate) fn hint(e: &anyhow::Error) -> &'static str {
    match e
        .chain()
        .find_map(|c| c.downcast_ref::<vkcurves::VkError>())
    {
        Some(vkcurves::VkError::NoDevice) => {
            "; `vkcurves info` lists the devices, and --device or VKCURVES_DEVICE picks one"
        }
        Some(vkcurves::VkError::DeviceNotFound { .. }) => {
            ". `vkcurves info` lists them; --device or VKCURVES_DEVICE takes an index or a \
             part of the name"
        }
        Some(vkcurves::VkError::Validation(_)) => "; nothing written",
        _ => "",
    }
}

/// Whether an output path is `-`: standard output.
pub(crate) fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Refuses `FLAG NAME` whose extension names another format than `formats` (lower case,
/// without the dot; any case matches); with `required`, a name without one too (a command
/// that picks its format by the extension). `what` says what the command writes.
pub(crate) fn check_extension(
    flag: &str,
    path: &Path,
    formats: &[&str],
    what: &str,
    required: bool,
) -> Result<()> {
    if path.is_dir() {
        return Ok(()); // said better by OutputFile::create: "is a directory"
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let ok = match &ext {
        Some(e) => formats.contains(&e.as_str()),
        None => !required,
    };
    if !ok {
        let names: Vec<String> = formats.iter().map(|f| format!(".{f}")).collect();
        let found = match &ext {
            Some(e) => format!("a .{e} name"),
            None => "a name without an extension".into(),
        };
        bail!(
            "{flag} {}: {what}, and {found} would say otherwise; give a name ending in {}",
            path.display(),
            names.join(" or ")
        );
    }
    Ok(())
}

/// Refuses `FLAG -` for an output that only goes to a file (`why` says so).
pub(crate) fn refuse_stdout(flag: &str, path: &Path, why: &str) -> Result<()> {
    if is_stdout(path) {
        bail!("{flag} -: {why}; give a file name");
    }
    Ok(())
}

/// Where a scene file goes: a file ([`create_output`]) or, for `-o -`, standard output.
pub(crate) enum SceneOut {
    /// Written atomically.
    File(OutputFile),
    /// `-o -`.
    Stdout,
}

impl SceneOut {
    /// `-o OUT.toml` (or `-`) for the scene a command writes, checked before any work: a
    /// name whose extension says another format (`split -o cut.png`) is refused.
    pub(crate) fn open(path: &Path, inputs: &[PathBuf]) -> Result<SceneOut> {
        if is_stdout(path) {
            return Ok(SceneOut::Stdout);
        }
        check_extension("-o", path, &["toml"], "this writes a scene (TOML)", false)?;
        Ok(SceneOut::File(create_output(path, inputs)?))
    }

    /// Whether the scene goes to standard output (the command's report then goes to
    /// stderr: [`report`]).
    pub(crate) fn is_stdout(&self) -> bool {
        matches!(self, SceneOut::Stdout)
    }
}

/// Prints a command's report: on stdout, or on stderr when stdout carries its output.
pub(crate) fn report(stdout_taken: bool, text: std::fmt::Arguments<'_>) -> Result<()> {
    if stdout_taken {
        eprintln!("{text}");
        Ok(())
    } else {
        say(text)
    }
}

/// Writes `scene` as a scene file to `out` (opened by [`SceneOut::open`] before the work):
/// a file is put in place complete or not at all.
pub(crate) fn commit_scene(out: SceneOut, scene: &vkcurves::Scene) -> Result<()> {
    let text = scene.to_toml();
    match out {
        SceneOut::File(mut out) => {
            out.file()
                .write_all(text.as_bytes())
                .context("writing the scene")?;
            Ok(out.commit()?)
        }
        SceneOut::Stdout => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
                .context("writing to stdout")
        }
    }
}

#[cfg(test)]
mod tests {
    /// Rates are rounded to what a person reads (indicatif's own has four decimals).
    #[test]
    fn rates_are_rounded() {
        assert_eq!(super::rate(29.0423), "29.0/s");
        assert_eq!(super::rate(0.4321), "0.43/s");
        assert_eq!(super::rate(1234.4), "1234/s");
        assert_eq!(super::rate(f64::INFINITY), "-/s");
    }
}
