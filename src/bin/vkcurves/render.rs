//! `vkcurves render`.

use crate::flags::FrameFlags;
use crate::io::{close, create_output, one_line, progress};
use anyhow::{bail, Context as _, Result};
use std::path::{Path, PathBuf};
use vkcurves::io::OutputFile;
use vkcurves::io::{write_png, PngCompression};
use vkcurves::{Context, ContextOptions};
use vkcurves::{RenderOptions, Renderer};

/// Renders each scene with one context and renderer. Returns exit code 1 if any failed.
pub(crate) fn render(
    options: &ContextOptions,
    scenes: &[PathBuf],
    output: Option<&Path>,
    out_dir: Option<&Path>,
    Frame { size, at }: Frame,
    render_options: &RenderOptions,
    compression: PngCompression,
) -> Result<i32> {
    // Several scenes (`render tests/golden/*.toml --out-dir D`): a suite's defaults file
    // among them is skipped with a note; named alone it is an error (render_case_file).
    let all = scenes;
    let skipped: Vec<&PathBuf> = if all.len() > 1 {
        all.iter()
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n == vkcurves::suite::DEFAULTS_FILE)
            })
            .collect()
    } else {
        Vec::new()
    };
    for p in &skipped {
        eprintln!(
            "vkcurves: note: skipped {}: a suite's defaults file (the [test] settings of the \
             cases beside it), not a scene",
            p.display()
        );
    }
    let kept: Vec<PathBuf> = all
        .iter()
        .filter(|p| !skipped.contains(p))
        .cloned()
        .collect();
    let scenes = &kept[..];
    if output.is_some() && scenes.len() > 1 {
        bail!(
            "{} scenes but one -o file: use --out-dir DIR for several",
            scenes.len()
        );
    }
    if output.is_some_and(crate::io::is_stdout) {
        return render_to_stdout(options, &scenes[0], size, at, render_options, compression)
            .map(|()| 0);
    }
    if let Some(o) = output {
        if o.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
            if at.is_some() {
                bail!(
                    "-o {}: --at draws an animation frame, which only a PNG holds; an SVG is \
                     the still scene",
                    o.display()
                );
            }
            if !render_options.overlays.is_empty() {
                bail!(
                    "-o {}: --show overlays are drawn into PNGs only; an SVG holds the curves \
                     and --control-polygon",
                    o.display()
                );
            }
            return write_svg(&scenes[0], o, size, render_options).map(|()| 0);
        }
        crate::io::check_extension(
            "-o",
            o,
            &["png", "svg"],
            "render writes PNG or SVG, by the name's extension (`-o -`: a PNG on stdout)",
            true,
        )?;
    }
    if let Some(dir) = out_dir {
        prepare_out_dir(dir)?;
    }
    let target = |scene: &Path| -> PathBuf {
        match (output, out_dir) {
            (Some(o), _) => o.to_path_buf(),
            (None, Some(d)) => {
                let stem = scene.file_stem().unwrap_or(scene.as_os_str());
                d.join(Path::new(stem).with_extension("png"))
            }
            (None, None) => unreachable!("clap requires -o or --out-dir"),
        }
    };
    // Two scenes with one file name would write one PNG twice.
    let mut names = std::collections::HashSet::new();
    for scene in scenes {
        if !names.insert(target(scene)) {
            bail!(
                "{}: another scene also renders to {}; rename one or render them apart",
                scene.display(),
                target(scene).display()
            );
        }
    }
    // With one scene, a bad -o fails before the context is made.
    let first_out = if scenes.len() == 1 {
        Some(create_output(&target(&scenes[0]), scenes)?)
    } else {
        None
    };
    let ctx = crate::io::context(options)?;
    let failed = render_all(
        &ctx,
        scenes,
        &target,
        first_out,
        Frame { size, at },
        render_options,
        compression,
    )?;
    close(ctx)?;
    if failed > 0 {
        eprintln!(
            "vkcurves: {failed} of {} scenes failed; the others were written",
            scenes.len()
        );
        return Ok(1);
    }
    Ok(0)
}

/// `--msaa N` that the device does not offer is the flag's error, not every scene's.
fn check_msaa(renderer: &Renderer<'_>, options: &RenderOptions) -> Result<()> {
    let supported = renderer.supported_msaa();
    if !supported.contains(&options.msaa) {
        let list: Vec<String> = supported.iter().map(u32::to_string).collect();
        bail!(
            "--msaa {}: this device offers {}",
            options.msaa,
            list.join(", ")
        );
    }
    Ok(())
}

/// What each picture is: its size (`--width`, `--height`) and frame (`--at`).
#[derive(Clone, Copy)]
pub(crate) struct Frame {
    /// `--width W` / `--height H`.
    pub(crate) size: Option<Size>,
    /// `--at T` and the frame's flags.
    pub(crate) at: Option<(f32, FrameFlags)>,
}

/// `--width W` / `--height H`: the output's size in pixels, the scene's aspect kept.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Size {
    /// `--width W`.
    Width(u32),
    /// `--height H`.
    Height(u32),
}

/// `options` with the `--scale` that makes `scene` the asked size.
fn sized(
    options: &RenderOptions,
    scene: &vkcurves::Scene,
    size: Option<Size>,
) -> Result<RenderOptions> {
    let Some(size) = size else {
        return Ok(options.clone());
    };
    let (flag, want, has) = match size {
        Size::Width(w) => ("--width", w, scene.canvas.width),
        Size::Height(h) => ("--height", h, scene.canvas.height),
    };
    let scale = want as f32 / has as f32;
    let max = vkcurves::limits::MAX_SCALE;
    if !(scale > 0.0 && scale <= max) {
        bail!(
            "{flag} {want}: the canvas is {}x{}, so that is a scale of {scale}, above the limit \
             of {max}",
            scene.canvas.width,
            scene.canvas.height
        );
    }
    Ok(RenderOptions {
        scale,
        ..options.clone()
    })
}

/// A case file's image ([`crate::test::render_case_file`]); its own options set its size.
fn case_file(
    renderer: &Renderer<'_>,
    path: &Path,
    size: Option<Size>,
) -> Result<Option<image::RgbaImage>> {
    let image = crate::test::render_case_file(renderer, path)?;
    if image.is_some() && size.is_some() {
        bail!(
            "{}: a case file renders at its own [test] scale; --width and --height are for scenes",
            path.display()
        );
    }
    Ok(image)
}

/// `render -o -`: the PNG on standard output (not a terminal), rendered whole and then
/// encoded (a pipe is not a file to stream bands into atomically).
fn render_to_stdout(
    options: &ContextOptions,
    scene_path: &Path,
    size: Option<Size>,
    at: Option<(f32, FrameFlags)>,
    render_options: &RenderOptions,
    compression: PngCompression,
) -> Result<()> {
    use std::io::{IsTerminal, Write};
    if std::io::stdout().is_terminal() {
        bail!(
            "-o -: stdout is a terminal; pipe the PNG somewhere (`| display`) or give a file name"
        );
    }
    let ctx = crate::io::context(options)?;
    let image = (|| -> Result<image::RgbaImage> {
        let mut renderer = Renderer::new(&ctx)?;
        renderer.set_timings(crate::io::timings());
        check_msaa(&renderer, render_options)?;
        if let Some(image) = case_file(&renderer, scene_path, size)? {
            return Ok(image);
        }
        let scene = crate::io::load_scene(scene_path)?;
        let sized = sized(render_options, &scene, size)?;
        let render_options = &sized;
        let image = match at {
            None => renderer.render(&scene, render_options),
            Some((t, flags)) => {
                let mut frame = vkcurves::animate::frame_at(&scene, t, flags.style(&scene));
                frame.construction_of = flags.construction_of(&scene)?;
                renderer.render_frame(&scene, render_options, &frame)
            }
        };
        image.with_context(|| scene_path.display().to_string())
    })();
    let driver = ctx.info().driver_description();
    let written = image.and_then(|image| {
        let text = [("Software", "vkcurves"), ("vkcurves-driver", &driver)];
        let mut stdout = std::io::stdout().lock();
        crate::io::timed("encode", || {
            vkcurves::io::encode_png(&mut stdout, &image, &text, compression)
        })
        .map_err(|e| match e {
            png::EncodingError::IoError(io) => anyhow::Error::from(io),
            e => anyhow::Error::from(e),
        })
        .and_then(|()| Ok(stdout.flush()?))
        .context("writing the PNG to stdout")
    });
    let closed = close(ctx);
    written.and(closed)
}

/// `render -o OUT.svg`: the scene as SVG ([`Scene::to_svg`]), on the CPU, atomically.
fn write_svg(
    scene: &Path,
    output: &Path,
    size: Option<Size>,
    options: &RenderOptions,
) -> Result<()> {
    let mut out = create_output(output, &[scene.to_path_buf()])?;
    let scene = crate::io::timed("parse", || vkcurves::Scene::load(scene))?;
    let options = sized(options, &scene, size)?;
    let svg = crate::io::timed("encode", || scene.to_svg(&options));
    crate::io::timed("write", || {
        std::io::Write::write_all(out.file(), svg.as_bytes())
    })
    .with_context(|| output.display().to_string())?;
    crate::io::commit(out)
}

/// Makes `--out-dir` a directory: a missing one is created when its parent exists.
fn prepare_out_dir(dir: &Path) -> Result<()> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => return Ok(()),
        Ok(_) => bail!("--out-dir {}: not a directory", dir.display()),
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            bail!("--out-dir {}: {e}", dir.display())
        }
        Err(_) => {}
    }
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!(
            "--out-dir {}: does not exist, nor does its parent {}",
            dir.display(),
            parent.display()
        );
    }
    std::fs::create_dir(dir).with_context(|| format!("--out-dir {}", dir.display()))
}

/// Renders each scene with one renderer; returns how many failed (each reported on stderr).
pub(crate) fn render_all(
    ctx: &Context,
    scenes: &[PathBuf],
    target: &dyn Fn(&Path) -> PathBuf,
    mut first_out: Option<OutputFile>,
    Frame { size, at }: Frame,
    render_options: &RenderOptions,
    compression: PngCompression,
) -> Result<usize> {
    let mut renderer = Renderer::new(ctx)?;
    renderer.set_timings(crate::io::timings());
    check_msaa(&renderer, render_options)?;
    let driver = ctx.info().driver_description();
    let mut failed = 0;
    // Many scenes: a progress bar (on a terminal only).
    let bar = if scenes.len() > 1 {
        progress(scenes.len() as u64, "scenes")
    } else {
        indicatif::ProgressBar::hidden()
    };
    for scene_path in scenes {
        let mut one = || -> Result<()> {
            let out = match first_out.take() {
                Some(o) => o,
                None => create_output(&target(scene_path), scenes)?,
            };
            let mut out = out;
            // A suite's case file that names a scene draws it with the case's options.
            if let Some(image) = case_file(&renderer, scene_path, size)? {
                let text = [("Software", "vkcurves"), ("vkcurves-driver", &driver)];
                crate::io::timed("encode", || write_png(&mut out, &image, &text, compression))?;
                return crate::io::commit(out);
            }
            let scene = crate::io::load_scene_beside(scene_path, &bar)?;
            let sized = sized(render_options, &scene, size)?;
            let render_options = &sized;
            let text = [("Software", "vkcurves"), ("vkcurves-driver", &driver)];
            let frame = match at {
                None => None,
                Some((t, flags)) => {
                    let mut frame = vkcurves::animate::frame_at(&scene, t, flags.style(&scene));
                    frame.construction_of = flags.construction_of(&scene)?;
                    Some(frame)
                }
            };
            // Encoded band by band as the rasterizer finishes them: a large image is never
            // held whole. Render errors (limits, the device; a validation message fails the
            // render itself) name the scene; load errors already do.
            renderer
                .render_png(
                    &scene,
                    render_options,
                    frame.as_ref(),
                    &mut out,
                    &text,
                    compression,
                )
                .with_context(|| scene_path.display().to_string())?;
            let written = out.path().to_path_buf();
            crate::io::commit(out)?;
            crate::io::say_wrote(&written, &bar);
            Ok(())
        };
        if let Err(e) = one() {
            if scenes.len() == 1 {
                return Err(e);
            }
            bar.suspend(|| eprintln!("vkcurves: error: {}", one_line(&e)));
            failed += 1;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(failed)
}
