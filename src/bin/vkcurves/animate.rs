//! `vkcurves animate`.

use crate::flags::FrameFlags;
use crate::io::{close, create_output, progress};
use anyhow::{bail, Context as _, Result};
use std::path::Path;
use vkcurves::animate::{AnimationOptions, Container};
use vkcurves::io::PngCompression;
use vkcurves::ContextOptions;
use vkcurves::{RenderOptions, Renderer};

/// `vkcurves animate`: one context and renderer for every frame.
pub(crate) fn animate(
    options: &ContextOptions,
    scene_path: &Path,
    output: &Path,
    (frames, fps, flags): (Option<u32>, Option<u32>, FrameFlags),
    render_options: RenderOptions,
    compression: PngCompression,
) -> Result<()> {
    crate::io::refuse_stdout(
        "-o",
        output,
        "animate writes a file (an APNG or a GIF, by the name's extension)",
    )?;
    let Some(container) = Container::for_path(output) else {
        bail!(
            "{}: the output's name must end in .png (APNG) or .gif, e.g. out.png",
            output.display()
        );
    };
    let mut out = create_output(output, &[scene_path.to_path_buf()])?;
    let scene = crate::io::load_scene(scene_path)?;
    let settings = AnimationOptions {
        frames: frames
            .or(scene.animation.frames)
            .unwrap_or(vkcurves::animate::DEFAULT_FRAMES),
        fps: fps
            .or(scene.animation.fps)
            .unwrap_or(vkcurves::animate::DEFAULT_FPS),
        style: flags.style(&scene),
        render: render_options,
        compression,
        construction_of: flags.construction_of(&scene)?,
    };
    if container == Container::Gif {
        let lost = vkcurves::animate::gif_colors_lost(&scene, &settings);
        if lost > 0 {
            eprintln!(
                "vkcurves: warning: {lost} of the scene's colors do not fit a GIF's 256-color \
                 palette and are drawn with the nearest entry (an APNG, OUT.png, keeps them)"
            );
        }
    }
    let ctx = crate::io::context(options)?;
    {
        let mut renderer = Renderer::new(&ctx)?;
        renderer.set_timings(crate::io::timings());
        let bar = progress(u64::from(settings.frames), "frames");
        let shown = out.path().display().to_string();
        vkcurves::animate::animate(
            &ctx,
            &renderer,
            &scene,
            &settings,
            container,
            out.file(),
            &|| bar.inc(1),
        )
        .with_context(|| format!("{}: {shown}", scene_path.display()))?;
        bar.finish_and_clear();
    }
    let written = out.path().to_path_buf();
    crate::io::commit(out)?;
    crate::io::say_wrote(&written, &indicatif::ProgressBar::hidden());
    close(ctx)
}
