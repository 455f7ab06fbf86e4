//! Evaluates the book's figure 4.15 cubic and a Hermite spline on the GPU and prints the
//! samples beside the CPU reference's.
//!
//! `cargo run --example eval` (set `VK_DRIVER_FILES` to pick a driver, e.g. lavapipe).

use glam::Vec4;
use vkcurves::{Context, ContextOptions, Curve, CurveKind, Evaluator};

fn point(x: f32, y: f32) -> Vec4 {
    Vec4::new(x, y, 0.0, 1.0)
}

fn main() -> Result<(), vkcurves::Error> {
    let cubic = Curve::new(
        CurveKind::Cubic,
        vec![
            point(1.0, 1.0),
            point(2.0, 5.0),
            point(6.0, 5.0),
            point(7.0, 1.0),
        ],
        Vec::new(),
    )?;
    // Two segments; each weld has a velocity dP/ds (w = 0: a direction, not a point).
    let hermite = Curve::new(
        CurveKind::Hermite,
        vec![point(0.0, 0.0), point(2.0, 2.0), point(4.0, 0.0)],
        vec![
            Vec4::new(3.0, 0.0, 0.0, 0.0),
            Vec4::new(3.0, 0.0, 0.0, 0.0),
            Vec4::new(3.0, 0.0, 0.0, 0.0),
        ],
    )?;
    let batch = [(&cubic, 5), (&hermite, 5)];

    let ctx = Context::new(&ContextOptions::from_env()?)?;
    println!("device: {}", ctx.info().driver_description());
    let gpu = Evaluator::new(&ctx)?.evaluate(&batch, true)?;
    let cpu = vkcurves::Samples::cpu(&batch, true)?;
    for (c, (curve, _)) in batch.iter().enumerate() {
        println!("{}:", curve.kind().name());
        for i in 0..gpu.sample_count(c) {
            let (g, r) = (gpu.get(c, i), cpu.get(c, i));
            println!(
                "  t = {:.2}  P = ({:.4}, {:.4})  dP/dt = ({:.4}, {:.4})  cpu {}",
                gpu.param(c, i),
                g.p.x,
                g.p.y,
                g.d1.x,
                g.d1.y,
                if g == r { "equal" } else { "differs" }
            );
        }
    }
    if ctx.info().is_lavapipe() && gpu != cpu {
        eprintln!("lavapipe and the CPU reference should agree bit for bit");
        std::process::exit(1);
    }
    drop((gpu, cpu));
    let leaks = ctx.close();
    if !leaks.is_empty() {
        eprintln!("{} Vulkan objects outlived the device", leaks.len());
        std::process::exit(1);
    }
    Ok(())
}
