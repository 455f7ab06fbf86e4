//! Renders a scene file to a PNG: `cargo run --example render -- SCENE.toml OUT.png`
//! (defaults: `scenes/fig-4-16-spline.toml`, `fig-4-16-spline.png`).

use vkcurves::io::{write_png_atomic, PngCompression};
use vkcurves::{Context, ContextOptions, RenderOptions, Renderer, Scene};

fn main() -> Result<(), vkcurves::Error> {
    let mut args = std::env::args().skip(1);
    let scene_path = args.next().unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/fig-4-16-spline.toml").into()
    });
    let out = args.next().unwrap_or_else(|| "fig-4-16-spline.png".into());

    let scene = Scene::load(std::path::Path::new(&scene_path))?;
    let ctx = Context::new(&ContextOptions::from_env()?)?;
    let image = {
        let renderer = Renderer::new(&ctx)?;
        renderer.render(&scene, &RenderOptions::default())?
    };
    write_png_atomic(
        std::path::Path::new(&out),
        &image,
        &[],
        PngCompression::Fast,
    )?;
    println!("wrote {out} ({}x{})", image.width(), image.height());
    let leaks = ctx.close();
    if !leaks.is_empty() {
        eprintln!("{} Vulkan objects outlived the device", leaks.len());
        std::process::exit(1);
    }
    Ok(())
}
