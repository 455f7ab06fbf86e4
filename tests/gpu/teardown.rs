//! Teardown leaves nothing behind: with validation on, destroying the device reports every
//! object still alive, and [`Context::close`] returns those reports.

use vkcurves::eval::GpuEvaluator;
use vkcurves::render::{RenderOptions, Renderer};
use vkcurves::scene::Scene;
use vkcurves::shaders::Variant;
use vkcurves::vk::{Buffer, Context, ContextOptions};

fn context() -> Context {
    Context::new(&ContextOptions {
        validation: true,
        device: std::env::var("VKCURVES_DEVICE").ok(),
    })
    .expect("a Vulkan device with validation layers")
}

/// Evaluation and both rasterizers, then close: no object outlives the device. Negative
/// control: a buffer deliberately leaked is reported.
#[test]
fn close_reports_no_leaks_and_catches_one() {
    let ctx = context();
    {
        let scene = Scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/all-kinds.toml"
        )))
        .unwrap();
        let renderer = Renderer::new(&ctx).unwrap();
        for msaa in [1, 4] {
            let o = RenderOptions {
                msaa,
                control_polygon: true,
                ..RenderOptions::default()
            };
            renderer.render(&scene, &o).unwrap();
        }
        let eval = GpuEvaluator::new(&ctx, Variant::Fixed).unwrap();
        let batch: Vec<_> = scene.curves.iter().map(|c| (&c.curve, 100)).collect();
        let samples = eval.evaluate(&batch, true).unwrap();
        assert_eq!(samples.curve_count(), batch.len());
    }
    assert_eq!(ctx.take_validation_messages(), Vec::<String>::new());
    assert_eq!(
        ctx.close(),
        Vec::<String>::new(),
        "objects outlived the device"
    );

    let ctx = context();
    let leaked = Buffer::new(
        &ctx,
        "deliberately leaked",
        256,
        ash::vk::BufferUsageFlags::STORAGE_BUFFER,
        gpu_allocator::MemoryLocation::CpuToGpu,
    )
    .unwrap();
    std::mem::forget(leaked);
    let reports = ctx.close();
    assert!(
        // Named: the message says which buffer.
        reports
            .iter()
            .any(|m| m.contains("VkBuffer") && m.contains("deliberately leaked")),
        "the leak was not reported: {reports:#?}"
    );
}
