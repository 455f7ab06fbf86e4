//! Shared GPU state for the tests: one Context with validation, created on first use.

use std::sync::{Mutex, MutexGuard, OnceLock};
use vkcurves::testing::Variant;
use vkcurves::Curve;
use vkcurves::Renderer;
use vkcurves::{Context, ContextOptions};
use vkcurves::{EvalStage, RenderOptions};
use vkcurves::{Evaluator, Samples};

pub struct Gpu {
    pub ctx: &'static Context,
    pub eval: Evaluator<'static>,
    pub eval_book_bug: Evaluator<'static>,
    pub renderer: Renderer<'static>,
    pub renderer_book_bug: Renderer<'static>,
}

static GPU: OnceLock<Mutex<Gpu>> = OnceLock::new();

/// Locks the shared GPU state. Tests run in parallel threads; GPU work is serialised here so
/// that validation messages can be attributed to the test that holds the lock.
pub fn gpu() -> GpuGuard {
    let m = GPU.get_or_init(|| {
        let options = ContextOptions {
            validation: true,
            device: std::env::var("VKCURVES_DEVICE").ok(),
        };
        let ctx = Context::new(&options).unwrap_or_else(|e| {
            panic!("GPU tests need a Vulkan device with validation layers: {e}")
        });
        // Leaked: the context lives for the whole test process.
        let ctx: &'static Context = Box::leak(Box::new(ctx));
        eprintln!("GPU tests on {}", ctx.info().driver_description());
        Mutex::new(Gpu {
            ctx,
            eval: Evaluator::new(ctx).unwrap(),
            eval_book_bug: Evaluator::with_variant(ctx, Variant::BookFractBug).unwrap(),
            renderer: Renderer::new(ctx).unwrap(),
            renderer_book_bug: Renderer::with_variant(ctx, Variant::BookFractBug).unwrap(),
        })
    });
    let guard = m.lock().unwrap_or_else(|e| e.into_inner());
    let stale = guard.ctx.take_validation_messages();
    assert!(
        stale.is_empty(),
        "validation messages from earlier work: {stale:#?}"
    );
    GpuGuard(guard)
}

/// Fails the test on any validation message raised while it held the GPU.
pub struct GpuGuard(MutexGuard<'static, Gpu>);

impl std::ops::Deref for GpuGuard {
    type Target = Gpu;
    fn deref(&self) -> &Gpu {
        &self.0
    }
}

impl std::ops::DerefMut for GpuGuard {
    fn deref_mut(&mut self) -> &mut Gpu {
        &mut self.0
    }
}

impl Drop for GpuGuard {
    fn drop(&mut self) {
        let messages = self.0.ctx.take_validation_messages();
        if !messages.is_empty() && !std::thread::panicking() {
            panic!("{} validation message(s): {messages:#?}", messages.len());
        }
    }
}

pub use vkcurves::cpu::testing::random_curve;

/// Largest difference between two evaluations of the same batch, per derivative order,
/// relative to the bound [`bound`] allows for that curve: > 1 means out of bounds.
#[derive(Debug, Default)]
pub struct Diff {
    pub worst_ratio: f64,
    pub worst: String,
    pub max_abs: [f32; 3],
    pub differing: usize,
    pub total: usize,
}

/// The bound asserted between GPU and CPU f32 evaluation of derivative `order`.
///
/// Both run the same sequence of f32 operations; a driver may still differ where it fuses
/// `a * (1 - t) + b * t` into an FMA or rounds a division differently. Each such change moves
/// one intermediate by about 1 ulp of its magnitude. De Casteljau's convex combinations do not
/// amplify such errors, but the spline parameter `s = t k - i` does: an error in `s` moves the
/// result by the next derivative's magnitude. So we allow 16 ulp of both terms:
/// `16 eps M (F_order + F_(order+1))`, with M the largest control coordinate and
/// `F_j = 2^j k^j n!/(n-j)!` bounding the j-th derivative of a degree-n, k-segment curve
/// (each difference of control points at most doubles M).
///
/// On lavapipe we additionally require bit equality, which is what we measure there.
pub fn bound(curve: &Curve, order: usize) -> f32 {
    // M covers the Bezier form too: Hermite handles and Catmull-Rom tangents are computed
    // from the points, and the curve is evaluated on them.
    let bezier = curve.bezier_segments();
    let m = curve
        .points()
        .iter()
        .chain(curve.velocities())
        .chain(bezier.iter().flat_map(|(_, p)| p))
        .map(|p| p.abs().max_element())
        .fold(1.0f32, f32::max);
    let n = bezier[0].0;
    let k = curve.segments() as f32;
    let f = |j: u32| -> f32 {
        if j > n {
            return 0.0;
        }
        let falling: u32 = (n - j + 1..=n).product();
        2f32.powi(j as i32) * k.powi(j as i32) * falling as f32
    };
    16.0 * f32::EPSILON * m * (f(order as u32) + f(order as u32 + 1))
}

/// Asserts that `gpu` matches the CPU reference for `batch`: within [`bound`] everywhere,
/// and bit for bit on lavapipe. Returns the comparison for reporting.
pub fn assert_matches_cpu(ctx: &Context, batch: &[(&Curve, u32)], gpu: &Samples) -> Diff {
    let cpu = vkcurves::Samples::cpu(batch, gpu.has_derivatives()).unwrap();
    let d = compare(batch, gpu, &cpu);
    assert!(d.worst_ratio <= 1.0, "GPU outside the bound: {}", d.worst);
    if ctx.info().is_lavapipe() {
        assert_eq!(d.differing, 0, "lavapipe should be bit-exact: {}", d.worst);
    }
    d
}

pub fn compare(batch: &[(&Curve, u32)], a: &Samples, b: &Samples) -> Diff {
    let mut d = Diff::default();
    for (c, &(curve, n)) in batch.iter().enumerate() {
        for i in 0..n {
            let (x, y) = (a.get(c, i), b.get(c, i));
            for (order, (u, v)) in [(x.p, y.p), (x.d1, y.d1), (x.d2, y.d2)]
                .into_iter()
                .enumerate()
            {
                let err = (u - v).abs().max_element();
                d.total += 1;
                if u != v {
                    d.differing += 1;
                }
                d.max_abs[order] = d.max_abs[order].max(err);
                let ratio = if err == 0.0 {
                    0.0
                } else {
                    f64::from(err) / f64::from(bound(curve, order))
                };
                if ratio > d.worst_ratio || ratio.is_nan() {
                    d.worst_ratio = if ratio.is_nan() { f64::INFINITY } else { ratio };
                    d.worst = format!(
                        "curve {c} ({}), sample {i}, order {order}: {u} vs {v}",
                        curve.kind()
                    );
                }
            }
        }
    }
    d
}

/// Writes a grayscale PNG of zeros, streamed row by row: a decompression bomb at 16384x16384
/// (about 260 KB that decode to 1.3 GB: 256 MiB of gray, then 1 GiB as RGBA8).
pub fn write_zeros_png(path: &std::path::Path, width: u32, height: u32) {
    use std::io::Write as _;
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut enc = png::Encoder::new(file, width, height);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    enc.set_filter(png::Filter::NoFilter);
    let mut writer = enc.write_header().unwrap();
    let mut rows = writer.stream_writer().unwrap();
    let row = vec![0u8; width as usize];
    for _ in 0..height {
        rows.write_all(&row).unwrap();
    }
    rows.finish().unwrap();
    writer.finish().unwrap();
}

/// Runs the built `vkcurves` with `args` in `cwd` under `ulimit -v` of `kib`, without
/// validation (the layer's own memory would make the figure about it).
pub fn vkcurves_capped(kib: u64, cwd: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_vkcurves"))
        .args(args)
        .current_dir(cwd)
        .env("VKCURVES_VALIDATION", "0")
        .output()
        .expect("run vkcurves")
}

/// The renderer's three paths: the tile rasterizer (samples from the compute pass), MSAA 4
/// quads from the compute pass, and the vertex stage (MSAA 4), as options.
pub fn three_paths() -> [RenderOptions; 3] {
    [
        (1, EvalStage::Compute),
        (4, EvalStage::Compute),
        (4, EvalStage::Vertex),
    ]
    .map(|(msaa, eval_stage)| RenderOptions {
        msaa,
        eval_stage,
        ..RenderOptions::default()
    })
}
