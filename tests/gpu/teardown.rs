//! Teardown leaves nothing behind: with validation on, destroying the device reports every
//! object still alive, and [`Context::close`] returns those reports.

use vkcurves::vk::Buffer;
use vkcurves::Evaluator;
use vkcurves::Scene;
use vkcurves::{Context, ContextOptions};
use vkcurves::{RenderOptions, Renderer};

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
            "/scenes/all-kinds.toml"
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
        let eval = Evaluator::new(&ctx).unwrap();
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

fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap()
}

/// Contexts made and closed repeatedly, and hundreds of renders and evaluations in one
/// process, with validation on: no message at any teardown, and resident memory stops
/// growing once pipelines and caches are warm. Resident memory is the whole process's, and
/// holding the shared GPU's lock did not keep the other tests' allocations out of it (tests
/// that need no GPU run beside it: full runs measured 41 and 54 MiB of theirs), so the body
/// runs in a process of its own: this test binary, filtered to it.
#[test]
fn repeated_contexts_and_many_scenes_stay_clean_and_bounded() {
    let out = std::process::Command::new(std::env::current_exe().expect("the test binary"))
        .args([
            "--ignored",
            "--exact",
            "teardown::bounded_in_a_process_of_its_own",
            "--nocapture",
            "--test-threads=1",
        ])
        .output()
        .expect("run the test binary");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    println!("{text}");
    assert!(out.status.success(), "the body failed:\n{text}");
    assert!(text.contains("1 passed"), "the body did not run:\n{text}");
}

#[test]
#[ignore = "run by repeated_contexts_and_many_scenes_stay_clean_and_bounded, alone in a process"]
fn bounded_in_a_process_of_its_own() {
    for _ in 0..3 {
        let ctx = context();
        drop(Renderer::new(&ctx).unwrap());
        assert_eq!(ctx.close(), Vec::<String>::new());
    }
    let ctx = context();
    let scenes: Vec<Scene> = ["all-kinds", "fig-4-16-spline", "hermite"]
        .iter()
        .map(|n| {
            Scene::load(
                &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{n}.toml")),
            )
            .unwrap()
        })
        .collect();
    {
        let renderer = Renderer::new(&ctx).unwrap();
        let eval = Evaluator::new(&ctx).unwrap();
        let round = |i: usize| {
            let s = &scenes[i % scenes.len()];
            let o = RenderOptions {
                msaa: if i % 2 == 0 { 1 } else { 4 },
                ..RenderOptions::default()
            };
            renderer.render(s, &o).unwrap();
            let batch: Vec<_> = s.curves.iter().map(|c| (&c.curve, 256)).collect();
            eval.evaluate(&batch, i % 3 == 0).unwrap();
        };
        for i in 0..30 {
            round(i);
        }
        let warm = resident_kib();
        for i in 0..300 {
            round(i);
        }
        let growth = resident_kib().saturating_sub(warm);
        println!("300 more renders and evaluations: resident memory grew {growth} KiB");
        assert!(growth < 16 * 1024, "grew {growth} KiB");
        assert_eq!(ctx.take_validation_messages(), Vec::<String>::new());
    }
    assert_eq!(ctx.close(), Vec::<String>::new());
}
