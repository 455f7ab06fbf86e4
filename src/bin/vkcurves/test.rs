//! `vkcurves test`: golden-image suites.

use crate::io::{close, is_broken_pipe, resolved, say};
use anyhow::{bail, Context as _, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use vkcurves::io::OutputFile;
use vkcurves::suite;
use vkcurves::ContextOptions;
use vkcurves::Renderer;

/// What to run and where the reports go.
pub(crate) struct Request<'a> {
    pub(crate) dir: &'a Path,
    pub(crate) filter: Option<&'a str>,
    pub(crate) shard: Option<suite::Shard>,
    pub(crate) junit: Option<&'a Path>,
    pub(crate) json: Option<&'a Path>,
    pub(crate) html: Option<&'a Path>,
}

pub(crate) fn test(
    options: &ContextOptions,
    request: &Request<'_>,
    run_options: &suite::RunOptions,
) -> Result<i32> {
    let started = std::time::Instant::now();
    let (dir, filter) = (request.dir, request.filter);
    if !suite::metric_available(run_options.metric) {
        bail!("--metric flip: this vkcurves was built without the `flip` feature (NVIDIA FLIP)");
    }
    let mut suite = crate::io::timed("discover", || suite::discover(dir, filter))?;
    let all_cases = suite.cases.len();
    if let Some(shard) = request.shard {
        suite = suite.shard(shard);
    }
    // Reports never replace a case, a scene or a reference; failure images stay out of DIR.
    let root = resolved(dir);
    if resolved(&run_options.out_dir).starts_with(&root) {
        bail!(
            "--out {} is inside the suite {}: failure images would mix with references",
            run_options.out_dir.display(),
            dir.display()
        );
    }
    // A file there (`--out /dev/null`) would fail every failure image: a setup error.
    if run_options.out_dir.exists() && !run_options.out_dir.is_dir() {
        bail!(
            "--out {}: not a directory (give the folder for failure images)",
            run_options.out_dir.display()
        );
    }
    let images: Vec<PathBuf> = suite
        .failure_images(&run_options.out_dir)
        .iter()
        .map(|p| resolved(p))
        .collect();
    // --out above the suite: a case in a folder named like it would write there.
    if let Some(inside) = images.iter().find(|p| p.starts_with(&root)) {
        bail!(
            "--out {}: the failure image {} would be inside the suite {}; give another --out",
            run_options.out_dir.display(),
            inside.display(),
            dir.display()
        );
    }
    let inputs: Vec<PathBuf> = suite
        .cases
        .iter()
        .flat_map(|c| [&c.case_file, &c.scene_file, &c.reference])
        .map(|p| resolved(p))
        .chain([resolved(&dir.join(suite::DEFAULTS_FILE))])
        .collect();
    let mut reports = Vec::new();
    for (flag, path) in [
        ("--junit", request.junit),
        ("--json", request.json),
        ("--html", request.html),
    ] {
        let Some(path) = path else { continue };
        crate::io::refuse_stdout(flag, path, "stdout carries the cases' lines")?;
        let real = resolved(path);
        if inputs.contains(&real) {
            bail!(
                "{flag} {}: that is a case, scene or reference of the suite; give another path",
                path.display()
            );
        }
        // Inside the suite, a .toml report would become a case and a .png one a reference.
        let becomes_input = real.extension().is_some_and(|e| e == "toml" || e == "png");
        if real.starts_with(&root) && becomes_input {
            bail!(
                "{flag} {}: a .toml or .png inside the suite would be read as a case or a \
                 reference; give another path",
                path.display()
            );
        }
        if images.contains(&real) {
            bail!(
                "{flag} {}: the run writes a failure image there; give another path",
                path.display()
            );
        }
        if let Some((other, ..)) = reports
            .iter()
            .find(|(_, p, _): &&(_, PathBuf, _)| *p == real)
        {
            bail!("{other} and {flag} name the same file {}", path.display());
        }
        // Opened now, so a bad path fails before any rendering.
        reports.push((flag, real, OutputFile::create(path)?));
    }
    // The images under --out are this run's only: an old failure never shows in CI.
    suite::clear_failure_images(&suite, &run_options.out_dir)?;
    let ctx = crate::io::context(options)?;
    let driver = suite::Driver::of(&ctx);
    // stdout's first failure is kept and reported at the end (exit 2), after the run, its
    // blessings and its reports; later lines are dropped. A closed pipe (`| head`) is not
    // reported: the exit code carries the verdict.
    let stdout_error = std::sync::Mutex::new(None::<anyhow::Error>);
    let tell = |text: std::fmt::Arguments<'_>| {
        let mut first = stdout_error.lock().unwrap_or_else(|e| e.into_inner());
        if first.is_none() {
            *first = say(text).err();
        }
    };
    if let Some(shard) = request.shard {
        tell(format_args!(
            "shard {shard}: {} of the {all_cases} cases",
            suite.cases.len()
        ));
    }
    let results = {
        let mut renderer = Renderer::new(&ctx)?;
        renderer.set_timings(crate::io::timings());
        let print = |r: &suite::CaseResult| tell(format_args!("{}", r.line()));
        suite::run(&ctx, &renderer, &suite, run_options, &print)
    };
    let summary = suite::Summary::of(&results);
    let about = suite::report::About {
        suite: dir.display().to_string(),
        driver: driver.description.clone(),
        driver_tag: driver.tag.clone(),
        metric: run_options.metric,
        shard: request.shard,
        seconds: started.elapsed().as_secs_f64(),
    };
    for (flag, _, mut out) in reports {
        let text = match flag {
            "--junit" => suite::report::junit(&about.suite, &results),
            "--json" => suite::report::json(&about, &results),
            _ => suite::report::html(&about, &results),
        };
        let shown = out.path().display().to_string();
        crate::io::timed("write", || out.file().write_all(text.as_bytes()))
            .with_context(|| format!("writing {shown}"))?;
        crate::io::commit(out)?;
        tell(format_args!("wrote {shown}"));
    }
    tell(format_args!("{}: {summary}", dir.display()));
    if !summary.success() && summary.failed > 0 {
        let bless = suite::bless_command(dir, filter).map_or_else(
            || {
                "vkcurves test DIR --bless (the runner cannot print a pasteable command: DIR or \
                 the filter has control characters or is not UTF-8)"
                    .to_string()
            },
            |c| format!("`{c}`"),
        );
        // A relative --out (the default target/vkcurves-test) is under the working
        // directory, not the suite: said so, with the absolute path.
        let out = &run_options.out_dir;
        let shown = if out.is_relative() {
            format!(
                "{} (under the working directory: {})",
                out.display(),
                crate::io::resolved(out).display()
            )
        } else {
            out.display().to_string()
        };
        tell(format_args!(
            "failure images are in {shown}; bless intended changes with {bless}"
        ));
    }
    close(ctx)?;
    match stdout_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        Some(e) if !is_broken_pipe(&e) => Err(e),
        _ => Ok(if summary.success() { 0 } else { 1 }),
    }
}

/// `render` of a case file: a file that holds only `[test]` with `scene = ...` draws that
/// scene with the case's own options (`None` for any other file, drawn as a scene); the
/// suite's defaults file is refused in one line.
pub(crate) fn render_case_file(
    renderer: &Renderer<'_>,
    path: &Path,
) -> Result<Option<image::RgbaImage>> {
    let Some((scene_file, settings)) = suite::case_scene(path)? else {
        return Ok(None);
    };
    let scene = crate::io::timed("parse", || vkcurves::Scene::load(&scene_file))?;
    let image = settings.render(renderer, &scene).with_context(|| {
        format!(
            "{} (the case {} draws it)",
            scene_file.display(),
            path.display()
        )
    })?;
    Ok(Some(image))
}
