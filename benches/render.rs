//! Render and eval timings (release only: `cargo bench --bench render`).
//!
//! For each example scene: the first render in a fresh process (pipeline creation and, on
//! lavapipe, shader compilation at first submit), then the mean of warm renders. Also the
//! compute path on a large batch. Prints a table; no statistics framework, no assertions.

use std::path::Path;
use std::time::{Duration, Instant};
use vkcurves::eval::GpuEvaluator;
use vkcurves::render::{RenderOptions, Renderer};
use vkcurves::scene::Scene;
use vkcurves::shaders::Variant;
use vkcurves::vk::{Context, ContextOptions};

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    let t0 = Instant::now();
    let ctx = Context::new(&ContextOptions::from_env()).expect("Vulkan context");
    let context_time = t0.elapsed();
    let t = Instant::now();
    let renderer = Renderer::new(&ctx).unwrap();
    println!("device: {}", ctx.info().driver_description());
    println!(
        "context creation: {:.1} ms, renderer: {:.1} ms",
        ms(context_time),
        ms(t.elapsed())
    );
    let mut examples: Vec<_> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
    examples.sort();
    println!(
        "{:<22} {:>9} {:>10} {:>10} {:>10}",
        "scene", "size", "first ms", "warm ms", "msaa1 ms"
    );
    let o = RenderOptions::default();
    let o1 = RenderOptions {
        msaa: 1,
        ..RenderOptions::default()
    };
    for path in examples {
        let scene = Scene::load(&path).unwrap();
        let t = Instant::now();
        renderer.render(&scene, &o).unwrap();
        let first = t.elapsed();
        let n = 10;
        let t = Instant::now();
        for _ in 0..n {
            renderer.render(&scene, &o).unwrap();
        }
        let warm = t.elapsed() / n;
        renderer.render(&scene, &o1).unwrap();
        let t = Instant::now();
        for _ in 0..n {
            renderer.render(&scene, &o1).unwrap();
        }
        let warm1 = t.elapsed() / n;
        println!(
            "{:<22} {:>9} {:>10.2} {:>10.2} {:>10.2}",
            path.file_stem().unwrap().to_string_lossy(),
            format!("{}x{}", scene.canvas.width, scene.canvas.height),
            ms(first),
            ms(warm),
            ms(warm1)
        );
    }
    // Compute: every curve of all-kinds at 2^20 samples with derivatives.
    let scene = Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/all-kinds.toml"))
        .unwrap();
    let eval = GpuEvaluator::new(&ctx, Variant::Fixed).unwrap();
    let batch: Vec<_> = scene
        .curves
        .iter()
        .map(|c| (&c.curve, 1u32 << 20))
        .collect();
    eval.evaluate(&batch, true).unwrap();
    let t = Instant::now();
    let n = 5;
    for _ in 0..n {
        eval.evaluate(&batch, true).unwrap();
    }
    let gpu = t.elapsed() / n;
    let t = Instant::now();
    vkcurves::eval::evaluate_cpu(&batch, true).unwrap();
    let cpu = t.elapsed();
    let samples = batch.len() as f64 * f64::from(1u32 << 20);
    for c in &scene.curves {
        let one = [(&c.curve, 1u32 << 20)];
        eval.evaluate(&one, false).unwrap();
        let t = Instant::now();
        eval.evaluate(&one, false).unwrap();
        let g = t.elapsed();
        let t = Instant::now();
        vkcurves::eval::evaluate_cpu(&one, false).unwrap();
        println!(
            "eval {:<14} 2^20 samples, positions only: gpu {:7.1} ms, cpu reference {:6.1} ms",
            c.curve.kind().name(),
            ms(g),
            ms(t.elapsed())
        );
    }
    println!(
        "eval {} curves x 2^20 samples with derivatives: gpu {:.1} ms ({:.1} Msamples/s), cpu reference {:.1} ms",
        batch.len(),
        ms(gpu),
        samples / gpu.as_secs_f64() / 1e6,
        ms(cpu)
    );
}
