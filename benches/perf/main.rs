//! Side-by-side benchmark (release: `cargo bench --bench perf`). Every comparison runs ours
//! and its anchor alternately on the same work in one process and reports medians and their
//! ratio, because this machine is shared and noisy; absolute times alone mean little.
//!
//! * eval: GPU (`Evaluator`, end to end into host memory) vs the CPU reference vs a memcpy
//!   of the same bytes, on mixed-kind batches of 2^20 and 2^22 samples.
//! * render: `Renderer::render` + PNG encoding vs tiny-skia stroking the same flattened
//!   curves (same samples, round caps and joins, anti-aliased) and vello_cpu stroking the
//!   cubics themselves (2 worker threads), each + the same PNG encoding.
//! * whole process: `vkcurves render` vs `resvg` (if on PATH or in ~/.cargo/bin) on the same
//!   curves as SVG and vs vello_cpu (this binary run as `--vello-anchor`, 2 worker threads),
//!   with peak memory; one curve at 2^20 samples; the marginal time per small scene when many
//!   render in one process.
//! * suite: `vkcurves test tests/golden` (one process) vs a `vkcurves render` and a
//!   `vkcurves compare` process per case, with the same settings.
//!
//! * animate: `vkcurves animate`'s work (60 frames of fig. 4.15 with `--construction`, one
//!   renderer, APNG and GIF) vs 60 stills of the same scene rendered and PNG-encoded in one
//!   process.
//!
//! * width: variable-width strokes (issue 19): scenes with width profiles vs the same scenes
//!   at constant widths (their widest), and the 5,000-cubic scene with a random profile per
//!   curve vs resvg (in process) filling the same outlines (the SVG export's tapered
//!   capsules), both + PNG encoding.
//! * analysis: intersections of 1,000 random cubics, and `nearest` throughput (no anchor).
//! * suite scale: 250 vs 1,000 small cases in one `vkcurves test` process (marginal cost per
//!   case, peak memory), and `--jobs 1` vs `--jobs 2` on 200 failing cases.
//!
//! * fills: 10,000 fixed-seed filled shapes at 2048x2048 (issue 29), whole process, beside
//!   resvg (the same shapes as SVG) and vello_cpu (`--vello-fills`, 2 worker threads), with
//!   peak memory (`fills.rs`).
//!
//! * scaling (only with `VKCURVES_BENCH_ONLY=scaling`, minutes): whole-process time and peak
//!   memory against curve count, canvas side, dash count and samples per curve, each beside
//!   resvg on the same input, with the fitted log-log slopes (issue 23 item 6).
//!
//! * scale accuracy (only with `VKCURVES_BENCH_ONLY=scale-accuracy`, minutes): the issue's
//!   50,000 cubics at 4096x4096 and its long dashed spiral against tiny-skia, with negative
//!   controls (issue 23's "done when").
//!
//! `VKCURVES_BENCH_ROUNDS` sets the rounds (default 9; `VKCURVES_BENCH_SCALING_ROUNDS` those
//! of the scaling rows, default 1); `VKCURVES_BENCH_ONLY=eval,csv,render,process,fills,
//! suite,animate,width,analysis,suite-scale,scaling,scale-accuracy` runs some sections only.

mod fills;

use glam::Vec4;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};
use vkcurves::cpu::testing::{random_curve, Rng};
use vkcurves::io::{encode_png, PngCompression};
use vkcurves::Evaluator;
use vkcurves::Scene;
use vkcurves::{Context, ContextOptions};
use vkcurves::{Curve, CurveKind};
use vkcurves::{RenderOptions, Renderer};

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// Runs every job once per round, in turn, and returns each job's median.
fn alternate(rounds: usize, jobs: &mut [&mut dyn FnMut()]) -> Vec<Duration> {
    for job in jobs.iter_mut() {
        job(); // warm-up: pipelines, shader JIT, page faults of reused memory
    }
    let mut times = vec![Vec::new(); jobs.len()];
    for _ in 0..rounds {
        for (job, t) in jobs.iter_mut().zip(&mut times) {
            let start = Instant::now();
            job();
            t.push(start.elapsed());
        }
    }
    times.into_iter().map(median).collect()
}

fn eval_section(ctx: &Context, rounds: usize) {
    let gpu = Evaluator::new(ctx).unwrap();
    let mut rng = Rng::new(42);
    // 16 curves of each kind, in mixed order.
    let curves: Vec<Curve> = (0..96)
        .map(|i| random_curve(&mut rng, CurveKind::ALL[i % 6], 3))
        .collect();
    println!(
        "\n## eval: {} curves of 6 kinds, mixed order, end to end into host memory",
        curves.len()
    );
    println!(
        "| samples | output | GPU ms | CPU ref ms | memcpy ms | GPU Msamples/s | GPU vs CPU | GPU / memcpy throughput |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for log2 in [20u32, 22] {
        let total = 1u32 << log2;
        let per = total / curves.len() as u32;
        let batch: Vec<(&Curve, u32)> = curves
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let extra = if i == 0 {
                    total - per * curves.len() as u32
                } else {
                    0
                };
                (c, per + extra)
            })
            .collect();
        for derivatives in [false, true] {
            let values = total as usize * if derivatives { 3 } else { 1 };
            let src = vec![Vec4::ONE; values];
            let mut dst = vec![Vec4::ZERO; values];
            let t = alternate(
                rounds,
                &mut [
                    &mut || {
                        let s = gpu.evaluate(&batch, derivatives).unwrap();
                        std::hint::black_box(s.values()[0]);
                    },
                    &mut || {
                        let s = vkcurves::Samples::cpu(&batch, derivatives).unwrap();
                        std::hint::black_box(s.values()[0]);
                    },
                    &mut || {
                        dst.copy_from_slice(std::hint::black_box(&src));
                        std::hint::black_box(&dst);
                    },
                ],
            );
            println!(
                "| 2^{log2} | {} | {:.1} | {:.1} | {:.2} | {:.0} | {:.2}x | {:.2} |",
                if derivatives {
                    "p, d1, d2"
                } else {
                    "positions"
                },
                ms(t[0]),
                ms(t[1]),
                ms(t[2]),
                f64::from(total) / t[0].as_secs_f64() / 1e6,
                t[1].as_secs_f64() / t[0].as_secs_f64(),
                t[2].as_secs_f64() / t[0].as_secs_f64(),
            );
        }
    }
}

/// The CSV writer `vkcurves eval` had before (fmt's `{}` per number), as the anchor.
fn csv_with_fmt(out: &mut impl std::io::Write, s: &vkcurves::Samples<'_>) {
    use std::io::Write as _;
    let mut out = std::io::BufWriter::new(out);
    let d = s.has_derivatives();
    write!(out, "curve,sample,t,x,y,z,w").unwrap();
    if d {
        write!(out, ",dx,dy,dz,dw,ddx,ddy,ddz,ddw").unwrap();
    }
    writeln!(out).unwrap();
    for c in 0..s.curve_count() {
        let n = s.sample_count(c);
        for i in 0..n {
            let t = vkcurves::cpu::curve::sample_param(i, n);
            let e = s.get(c, i);
            let p = e.p;
            write!(out, "{c},{i},{t},{},{},{},{}", p.x, p.y, p.z, p.w).unwrap();
            if d {
                for v in [e.d1, e.d2] {
                    write!(out, ",{},{},{},{}", v.x, v.y, v.z, v.w).unwrap();
                }
            }
            writeln!(out).unwrap();
        }
    }
    out.flush().unwrap();
}

fn csv_section(rounds: usize) {
    let mut rng = Rng::new(7);
    let curves: Vec<Curve> = (0..96)
        .map(|i| random_curve(&mut rng, CurveKind::ALL[i % 6], 3))
        .collect();
    let batch: Vec<(&Curve, u32)> = curves.iter().map(|c| (c, (1 << 20) / 96)).collect();
    println!("\n## eval output: 1,048,512 rows into a sink (bytes identical, checked)");
    println!("| columns | fmt ms | write_csv ms | speed-up | write_npy ms |");
    println!("|---|---|---|---|---|");
    for derivatives in [false, true] {
        let s = vkcurves::Samples::cpu(&batch, derivatives).unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        csv_with_fmt(&mut a, &s);
        vkcurves::io::write_csv(&mut b, &s).unwrap();
        assert!(a == b, "CSV bytes differ");
        let t = alternate(
            rounds,
            &mut [
                &mut || csv_with_fmt(&mut std::io::sink(), &s),
                &mut || vkcurves::io::write_csv(&mut std::io::sink(), &s).unwrap(),
                &mut || vkcurves::io::write_npy(&mut std::io::sink(), &s).unwrap(),
            ],
        );
        println!(
            "| {} | {:.0} | {:.0} | {:.2}x | {:.1} |",
            if derivatives { "15" } else { "7" },
            ms(t[0]),
            ms(t[1]),
            t[0].as_secs_f64() / t[1].as_secs_f64(),
            ms(t[2])
        );
    }
}

/// tiny-skia strokes the polyline through the same samples our renderer strokes.
fn tiny_skia_render(scene: &Scene, options: &RenderOptions) -> tiny_skia::Pixmap {
    let c = &scene.canvas;
    let viewport = c.viewport(options.scale);
    let mut pixmap = tiny_skia::Pixmap::new(viewport.x as u32, viewport.y as u32).unwrap();
    let bg = c.background;
    pixmap.fill(tiny_skia::Color::from_rgba(bg[0], bg[1], bg[2], bg[3]).unwrap());
    let m = vkcurves::testing::ortho_vk(&c.view);
    for sc in &scene.curves {
        let n = sc.sample_count(c, options.scale);
        let mut pb = tiny_skia::PathBuilder::new();
        for (i, (_, e)) in vkcurves::cpu::curve::evaluate_samples(&sc.curve, n).enumerate() {
            let p = vkcurves::sampling::pixel(&m, viewport, e.p);
            if i == 0 {
                pb.move_to(p.x, p.y);
            } else {
                pb.line_to(p.x, p.y);
            }
        }
        let Some(path) = pb.finish() else { continue };
        let mut paint = tiny_skia::Paint::default();
        let [r, g, b, a] = sc.color;
        paint.set_color(tiny_skia::Color::from_rgba(r, g, b, a).unwrap());
        paint.anti_alias = true;
        let stroke = tiny_skia::Stroke {
            width: sc.width * options.scale,
            line_cap: tiny_skia::LineCap::Round,
            line_join: tiny_skia::LineJoin::Round,
            ..tiny_skia::Stroke::default()
        };
        pixmap.stroke_path(
            &path,
            &paint,
            &stroke,
            tiny_skia::Transform::identity(),
            None,
        );
    }
    pixmap
}

/// One random cubic of a benchmark scene, in pixels with +y up (the scene's view is the
/// canvas), and its color.
#[derive(Clone)]
struct Cubic {
    p: [(f64, f64); 4],
    color: [u8; 3],
}

/// `n` seeded cubics with control points anywhere on a `side` x `side` canvas (on a grid of
/// quarter pixels). Seed 5000, n 5,000, side 2048 is the benchmark scene.
fn random_cubics(seed: u64, n: usize, side: f64) -> Vec<Cubic> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let mut p = [(0.0, 0.0); 4];
            for q in &mut p {
                *q = (
                    (rng.range(0.0, side) * 4.0).round() / 4.0,
                    (rng.range(0.0, side) * 4.0).round() / 4.0,
                );
            }
            let color = [0; 3].map(|_| (rng.next_u64() % 200) as u8);
            Cubic { p, color }
        })
        .collect()
}

/// `cubics` as a scene on a `side` x `side` white canvas, 2 px strokes, `samples` per curve
/// (`None`: "auto", the default); written as `dir/STEM.toml` for vkcurves and `STEM.svg`
/// for resvg.
fn write_cubic_scene(
    dir: &Path,
    stem: &str,
    cubics: &[Cubic],
    side: u32,
    samples: Option<u32>,
) -> (PathBuf, PathBuf) {
    use std::fmt::Write as _;
    let mut toml = format!(
        "[canvas]\nwidth = {side}\nheight = {side}\nbackground = \"#ffffff\"\n\
         view = {{ left = 0.0, right = {side}.0, bottom = 0.0, top = {side}.0 }}\n"
    );
    if let Some(n) = samples {
        let _ = writeln!(toml, "samples = {n}");
    }
    toml.push('\n');
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{side}\" height=\"{side}\" \
         viewBox=\"0 0 {side} {side}\">\n<rect width=\"{side}\" height=\"{side}\" fill=\"#ffffff\"/>\n"
    );
    let side_f = f64::from(side);
    for c in cubics {
        let [r, g, b] = c.color;
        let color = format!("#{r:02x}{g:02x}{b:02x}");
        let p = c.p;
        let _ = write!(
            toml,
            "[[curve]]\nkind = \"cubic\"\npoints = [[{}, {}], [{}, {}], [{}, {}], [{}, {}]]\n\
             color = \"{color}\"\nwidth = 2.0\n\n",
            p[0].0, p[0].1, p[1].0, p[1].1, p[2].0, p[2].1, p[3].0, p[3].1
        );
        // SVG y runs down; the scene's view has +y up.
        let y = |v: f64| side_f - v;
        let _ = writeln!(
            svg,
            "<path d=\"M{} {} C{} {} {} {} {} {}\" fill=\"none\" stroke=\"{color}\" \
             stroke-width=\"2\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
            p[0].0,
            y(p[0].1),
            p[1].0,
            y(p[1].1),
            p[2].0,
            y(p[2].1),
            p[3].0,
            y(p[3].1)
        );
    }
    svg += "</svg>\n";
    let t = dir.join(format!("{stem}.toml"));
    let s = dir.join(format!("{stem}.svg"));
    std::fs::write(&t, toml).unwrap();
    std::fs::write(&s, svg).unwrap();
    (t, s)
}

/// The 5,000-cubic scene: fixed seed, control points anywhere on a 2048x2048 canvas, 2 px
/// strokes, `samples = "auto"` (the default); written as TOML for vkcurves and as SVG for
/// resvg (and the cubics themselves, for vello_cpu).
fn write_cubics(dir: &Path) -> (PathBuf, PathBuf, Vec<Cubic>) {
    let cubics = random_cubics(5000, 5000, 2048.0);
    let (t, s) = write_cubic_scene(dir, "cubics-5000", &cubics, 2048, None);
    (t, s, cubics)
}

/// Worker threads vello_cpu renders with (its `multithreading` feature; the thread that
/// records the scene comes on top): two, one per core of this machine.
const VELLO_THREADS: u16 = 2;

/// vello_cpu (0.5) strokes `cubics` as the cubics they are (its own flattening), 2 px wide
/// with round caps and joins, over a white `side` x `side` canvas: the same drawing as the
/// SVG resvg renders. Straight-alpha RGBA out (opaque here, so the same bytes).
fn vello_render(cubics: &[Cubic], side: u32) -> image::RgbaImage {
    use vello_cpu::color::AlphaColor;
    use vello_cpu::kurbo::{BezPath, Cap, Join, Rect, Stroke};
    let s = u16::try_from(side).expect("vello_cpu images are at most 65535 a side");
    let settings = vello_cpu::RenderSettings {
        num_threads: VELLO_THREADS,
        ..Default::default()
    };
    let mut ctx = vello_cpu::RenderContext::new_with(s, s, settings);
    ctx.set_paint(AlphaColor::from_rgba8(255, 255, 255, 255));
    ctx.fill_rect(&Rect::new(0.0, 0.0, f64::from(side), f64::from(side)));
    ctx.set_stroke(
        Stroke::new(2.0)
            .with_caps(Cap::Round)
            .with_join(Join::Round),
    );
    let y = |v: f64| f64::from(side) - v;
    for c in cubics {
        let [r, g, b] = c.color;
        ctx.set_paint(AlphaColor::from_rgba8(r, g, b, 255));
        let p = c.p;
        let mut path = BezPath::new();
        path.move_to((p[0].0, y(p[0].1)));
        path.curve_to(
            (p[1].0, y(p[1].1)),
            (p[2].0, y(p[2].1)),
            (p[3].0, y(p[3].1)),
        );
        ctx.stroke_path(&path);
    }
    ctx.flush();
    let mut pixmap = vello_cpu::Pixmap::new(s, s);
    ctx.render(&mut pixmap, &mut vello_cpu::Resources::new());
    let rgba = pixmap.take_rgba8(vello_cpu::peniko::ImageAlphaType::Alpha);
    image::RgbaImage::from_raw(side, side, rgba).unwrap()
}

/// The whole-process vello_cpu anchor: this benchmark binary run as `perf --vello-anchor
/// IN.cubics OUT.png` reads the cubics (as [`write_cubic_list`] wrote them), renders them
/// with [`vello_render`], encodes the PNG as vkcurves does and writes it.
fn vello_anchor(input: &Path, output: &Path) {
    let text = std::fs::read_to_string(input).unwrap();
    let mut lines = text.lines();
    let side: u32 = lines.next().unwrap().parse().unwrap();
    let cubics: Vec<Cubic> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(' ').map(|x| x.parse().unwrap()).collect();
            Cubic {
                p: [(v[0], v[1]), (v[2], v[3]), (v[4], v[5]), (v[6], v[7])],
                color: [v[8] as u8, v[9] as u8, v[10] as u8],
            }
        })
        .collect();
    let image = vello_render(&cubics, side);
    let mut png = std::io::BufWriter::new(std::fs::File::create(output).unwrap());
    encode_png(&mut png, &image, &[], PngCompression::Fast).unwrap();
    std::io::Write::flush(&mut png).unwrap();
}

/// `cubics` as the vello anchor's input: the side, then one cubic a line (8 coordinates, +y
/// up, and 3 color bytes).
fn write_cubic_list(path: &Path, cubics: &[Cubic], side: u32) {
    use std::fmt::Write as _;
    let mut text = format!("{side}\n");
    for c in cubics {
        let p = c.p;
        let [r, g, b] = c.color;
        let _ = writeln!(
            text,
            "{} {} {} {} {} {} {} {} {r} {g} {b}",
            p[0].0, p[0].1, p[1].0, p[1].1, p[2].0, p[2].1, p[3].0, p[3].1
        );
    }
    std::fs::write(path, text).unwrap();
}

/// A scene of the render section; `cubics` when vello_cpu draws it too.
struct RenderCase<'a> {
    name: &'a str,
    path: PathBuf,
    cubics: Option<&'a [Cubic]>,
}

fn render_section(ctx: &Context, rounds: usize, scenes: &[RenderCase<'_>]) {
    let renderer = Renderer::new(ctx).unwrap();
    let options = RenderOptions::default();
    println!(
        "\n## render in one process: Renderer::render + PNG (fast) vs tiny-skia (our samples) \
         and vello_cpu ({VELLO_THREADS} worker threads, the cubics themselves), each + the same PNG encoding"
    );
    println!(
        "| scene | size | samples | ours ms | tiny-skia ms | speed-up | vello_cpu ms | speed-up |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut vello_apart = None;
    for RenderCase { name, path, cubics } in scenes {
        let scene = Scene::load(path).unwrap();
        let samples: u64 = scene
            .curves
            .iter()
            .map(|c| u64::from(c.sample_count(&scene.canvas, options.scale)))
            .sum();
        let t = alternate(
            rounds,
            &mut [
                &mut || {
                    let img = renderer.render(&scene, &options).unwrap();
                    let mut png = Vec::new();
                    encode_png(&mut png, &img, &[], PngCompression::Fast).unwrap();
                    std::hint::black_box(png);
                },
                &mut || {
                    let pixmap = tiny_skia_render(&scene, &options);
                    let img =
                        image::RgbaImage::from_raw(pixmap.width(), pixmap.height(), pixmap.take())
                            .unwrap();
                    let mut png = Vec::new();
                    encode_png(&mut png, &img, &[], PngCompression::Fast).unwrap();
                    std::hint::black_box(png);
                },
                &mut || {
                    let Some(cubics) = cubics else { return };
                    let img = vello_render(cubics, scene.canvas.width);
                    let mut png = Vec::new();
                    encode_png(&mut png, &img, &[], PngCompression::Fast).unwrap();
                    std::hint::black_box(png);
                },
            ],
        );
        let vello = if let Some(cubics) = cubics {
            // The same drawing: how many pixels differ visibly from ours.
            let ours = renderer.render(&scene, &options).unwrap();
            let theirs = vello_render(cubics, scene.canvas.width);
            let apart = ours
                .pixels()
                .zip(theirs.pixels())
                .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 64))
                .count();
            vello_apart = Some(apart as f64 / f64::from(ours.width() * ours.height()));
            format!(
                "{:.1} | {:.2}x",
                ms(t[2]),
                t[2].as_secs_f64() / t[0].as_secs_f64()
            )
        } else {
            "- | -".into()
        };
        println!(
            "| {name} | {}x{} | {samples} | {:.1} | {:.1} | {:.2}x | {vello} |",
            scene.canvas.width,
            scene.canvas.height,
            ms(t[0]),
            ms(t[1]),
            t[1].as_secs_f64() / t[0].as_secs_f64()
        );
    }
    if let Some(f) = vello_apart {
        println!(
            "(the same drawing: {:.3}% of the pixels of vello_cpu's cubics-5000 differ from ours by \
             more than 64 in a channel)",
            f * 100.0
        );
    }
}

/// `scene` with every curve at a constant width (its profile's widest).
fn constant_widths(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    for c in &mut s.curves {
        c.profile = None;
    }
    s
}

/// The 5,000-cubic scene with a random profile per curve: three stops (ends and a middle),
/// 0.5 to 6 px, linear or smooth.
fn with_random_profiles(scene: &Scene) -> Scene {
    use vkcurves::width::{WidthInterp, WidthProfile, WidthStops};
    let mut rng = Rng::new(19);
    let mut s = scene.clone();
    for c in &mut s.curves {
        let mid = 0.3 + 0.4 * rng.range(0.0, 1.0) as f32;
        let mut w = || rng.range(0.5, 6.0) as f32;
        let stops = vec![[0.0, w()], [mid, w()], [1.0, w()]];
        let p = WidthProfile {
            stops: WidthStops::Stops(stops),
            interp: if rng.next_u64() % 2 == 0 {
                WidthInterp::Linear
            } else {
                WidthInterp::Smooth
            },
        };
        c.width = p.max_width();
        c.profile = Some(p);
    }
    s
}

fn width_section(ctx: &Context, rounds: usize, scenes: &[(&str, PathBuf)], cubics: &Path) {
    let renderer = Renderer::new(ctx).unwrap();
    let options = RenderOptions::default();
    let ours = |scene: &Scene| {
        let img = renderer.render(scene, &options).unwrap();
        let mut png = Vec::new();
        encode_png(&mut png, &img, &[], PngCompression::Fast).unwrap();
        std::hint::black_box(png);
    };
    println!(
        "
## width profiles: Renderer::render + PNG, profile vs the same scene at constant (widest) widths"
    );
    println!("| scene | size | profile ms | constant ms | ratio |");
    println!("|---|---|---|---|---|");
    let cubic_scene = Scene::load(cubics).unwrap();
    let random = with_random_profiles(&cubic_scene);
    let mut all: Vec<(String, Scene)> = scenes
        .iter()
        .map(|(n, p)| (n.to_string(), Scene::load(p).unwrap()))
        .collect();
    all.push(("cubics-5000, random profiles".into(), random.clone()));
    for (name, scene) in &all {
        let constant = constant_widths(scene);
        let t = alternate(rounds, &mut [&mut || ours(scene), &mut || ours(&constant)]);
        println!(
            "| {name} | {}x{} | {:.1} | {:.1} | {:.2}x |",
            scene.canvas.width,
            scene.canvas.height,
            ms(t[0]),
            ms(t[1]),
            t[0].as_secs_f64() / t[1].as_secs_f64()
        );
    }
    // resvg fills the SVG export's outlines (parsed beforehand: only drawing is timed).
    let svg = random.to_svg(&options);
    let tree = resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default()).unwrap();
    let size = tree.size().to_int_size();
    let t = alternate(
        rounds,
        &mut [&mut || ours(&random), &mut || {
            let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
            resvg::render(
                &tree,
                tiny_skia::Transform::identity(),
                &mut pixmap.as_mut(),
            );
            let img =
                image::RgbaImage::from_raw(pixmap.width(), pixmap.height(), pixmap.take()).unwrap();
            let mut png = Vec::new();
            encode_png(&mut png, &img, &[], PngCompression::Fast).unwrap();
            std::hint::black_box(png);
        }],
    );
    println!(
        "\ncubics-5000 with random profiles: ours {:.1} ms, resvg filling the same outlines ({} KiB of SVG) {:.1} ms: {:.2}x",
        ms(t[0]),
        svg.len() / 1024,
        ms(t[1]),
        t[1].as_secs_f64() / t[0].as_secs_f64()
    );
}

fn animate_section(ctx: &Context, rounds: usize, scene: &Path) {
    use vkcurves::animate::{animate, AnimationOptions, Container};
    let renderer = Renderer::new(ctx).unwrap();
    let scene = Scene::load(scene).unwrap();
    let frames = 60;
    let options = AnimationOptions {
        frames,
        fps: 30,
        style: vkcurves::animate::FrameStyle {
            construction: true,
            ..Default::default()
        },
        render: RenderOptions::default(),
        compression: PngCompression::Fast,
        construction_of: None,
    };
    let (mut apng, mut gif) = (0, 0);
    let t = alternate(
        rounds,
        &mut [
            &mut || {
                let mut out = Vec::new();
                animate(
                    ctx,
                    &renderer,
                    &scene,
                    &options,
                    Container::Apng,
                    &mut out,
                    &|| {},
                )
                .unwrap();
                apng = out.len();
            },
            &mut || {
                let mut out = Vec::new();
                animate(
                    ctx,
                    &renderer,
                    &scene,
                    &options,
                    Container::Gif,
                    &mut out,
                    &|| {},
                )
                .unwrap();
                gif = out.len();
            },
            &mut || {
                for _ in 0..frames {
                    let img = renderer.render(&scene, &options.render).unwrap();
                    let mut png = Vec::new();
                    encode_png(&mut png, &img, &[], PngCompression::Fast).unwrap();
                    std::hint::black_box(png);
                }
            },
        ],
    );
    println!(
        "\n## animate: {frames} frames of fig-4-15-cubic --construction ({}x{}) vs {frames} stills (render + PNG fast) in one process",
        scene.canvas.width, scene.canvas.height
    );
    println!("| job | ms | ms per frame | vs stills | bytes |");
    println!("|---|---|---|---|---|");
    for (name, i, bytes) in [
        ("animate APNG (fast)", 0, Some(apng)),
        ("animate GIF", 1, Some(gif)),
        ("60 stills", 2, None),
    ] {
        println!(
            "| {name} | {:.1} | {:.2} | {:.2}x | {} |",
            ms(t[i]),
            ms(t[i]) / f64::from(frames),
            t[i].as_secs_f64() / t[2].as_secs_f64(),
            bytes.map_or("-".into(), |b| b.to_string())
        );
    }
}

/// Runs `program args` to completion: its wall time, and its peak resident memory in KiB
/// as GNU time reports it (0 without /usr/bin/time). The child's own rusage would not do:
/// Linux counts the benchmark's memory at fork, before the exec.
fn run_measured(program: &Path, args: &[&std::ffi::OsStr]) -> (Duration, u64) {
    let (elapsed, mem, code) = run_exit(program, args);
    assert_eq!(code, 0, "{} {args:?} failed", program.display());
    (elapsed, mem)
}

/// [`run_measured`] for a command that may exit nonzero (a suite whose cases fail): also
/// its exit code.
fn run_exit(program: &Path, args: &[&std::ffi::OsStr]) -> (Duration, u64, i32) {
    let gnu_time = Path::new("/usr/bin/time");
    let mem_file = std::env::temp_dir().join(format!("vkcurves-bench-{}.mem", std::process::id()));
    let mut cmd = if gnu_time.exists() {
        let mut c = Command::new(gnu_time);
        c.arg("-f").arg("%M").arg("-o").arg(&mem_file).arg(program);
        c
    } else {
        Command::new(program)
    };
    cmd.args(args).stdout(std::process::Stdio::null());
    let start = Instant::now();
    let status = cmd.status().expect("spawn");
    let elapsed = start.elapsed();
    // (GNU time passes the command's exit code on.)
    let mem = std::fs::read_to_string(&mem_file)
        .ok()
        .and_then(|s| s.lines().last().and_then(|l| l.trim().parse().ok()))
        .unwrap_or(0);
    (elapsed, mem, status.code().unwrap_or(-1))
}

fn resvg_binary() -> Option<PathBuf> {
    let home = std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo/bin/resvg"));
    std::env::var_os("PATH")
        .into_iter()
        .flat_map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .map(|d| d.join("resvg"))
        .chain(home)
        .find(|p| p.is_file())
}

/// The bench spline as SVG: its cubic segments mapped to the canvas.
fn spline_svg(scene: &Scene, path: &Path) {
    let c = &scene.canvas;
    let m = vkcurves::testing::ortho_vk(&c.view);
    let viewport = c.viewport(1.0);
    let sc = &scene.curves[0];
    let pts: Vec<_> = sc
        .curve
        .points()
        .iter()
        .map(|&p| vkcurves::sampling::pixel(&m, viewport, p))
        .collect();
    let mut d = format!("M{} {}", pts[0].x, pts[0].y);
    for s in pts[1..].chunks(3) {
        d += &format!(
            " C{} {} {} {} {} {}",
            s[0].x, s[0].y, s[1].x, s[1].y, s[2].x, s[2].y
        );
    }
    std::fs::write(
        path,
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\">\
             <rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/><path d=\"{d}\" fill=\"none\" \
             stroke=\"#9467bd\" stroke-width=\"{sw}\" stroke-linecap=\"round\" \
             stroke-linejoin=\"round\"/></svg>\n",
            w = c.width,
            h = c.height,
            sw = sc.width
        ),
    )
    .unwrap();
}

/// This benchmark's own executable, run as the whole-process vello_cpu anchor
/// ([`vello_anchor`]).
fn vello_binary() -> PathBuf {
    std::env::current_exe().expect("the benchmark's path")
}

fn process_section(rounds: usize, dir: &Path, cubics: (&Path, &Path, &[Cubic])) {
    let bin = env!("CARGO_BIN_EXE_vkcurves");
    let out = dir.join("out.png");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spline = root.join("scenes/bench/one-spline.toml");
    let spline_svg_path = dir.join("one-spline.svg");
    spline_svg(&Scene::load(&spline).unwrap(), &spline_svg_path);
    let big = dir.join("one-curve-2-20.toml");
    std::fs::write(
        &big,
        "[canvas]\nwidth = 800\nheight = 600\n\
         view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }\n\
         [[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 5], [6, 5], [7, 1]]\n\
         width = 3\nsamples = 1048576\n",
    )
    .unwrap();
    let resvg = resvg_binary();
    println!(
        "\n## whole process: `vkcurves render SCENE -o OUT.png` vs `resvg IN.svg OUT.png` ({})",
        resvg.as_ref().map_or(
            "not found: install with `cargo install resvg@0.45.1`".into(),
            |p| p.display().to_string()
        )
    );
    println!(
        "vello_cpu: this benchmark run as `perf --vello-anchor IN OUT.png` ({VELLO_THREADS} worker \
         threads): reads the cubics from a plain list (no SVG parsing), strokes them, encodes \
         the PNG as vkcurves does (fast)"
    );
    println!("| scene | vkcurves ms | peak MiB | resvg ms | peak MiB | speed-up | vello_cpu ms | peak MiB | speed-up |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let list = dir.join("cubics-5000.cubics");
    write_cubic_list(&list, cubics.2, 2048);
    let cases: [(&str, &Path, Option<&Path>, Option<&Path>); 3] = [
        ("one-spline 600x600", &spline, Some(&spline_svg_path), None),
        (
            "cubics-5000 2048x2048",
            cubics.0,
            Some(cubics.1),
            Some(&list),
        ),
        ("one cubic at 2^20 samples", &big, None, None),
    ];
    let vello = vello_binary();
    for (name, toml, svg, vello_input) in cases {
        let mut ours = Vec::new();
        let mut theirs = Vec::new();
        let mut vellos = Vec::new();
        let (mut ours_mem, mut theirs_mem, mut vello_mem) = (0, 0, 0);
        let vello_args = vello_input.map(|i| {
            [
                std::ffi::OsStr::new("--vello-anchor"),
                i.as_os_str(),
                out.as_os_str(),
            ]
        });
        // One untimed run each: Mesa's shader cache and the page cache.
        let args = [
            "render".as_ref(),
            toml.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ];
        run_measured(bin.as_ref(), &args);
        if let Some(a) = &vello_args {
            run_measured(&vello, a);
        }
        for _ in 0..rounds.min(5) {
            let (t, m) = run_measured(bin.as_ref(), &args);
            ours.push(t);
            ours_mem = ours_mem.max(m);
            if let (Some(r), Some(svg)) = (&resvg, svg) {
                let (t, m) = run_measured(r, &[svg.as_os_str(), out.as_os_str()]);
                theirs.push(t);
                theirs_mem = theirs_mem.max(m);
            }
            if let Some(a) = &vello_args {
                let (t, m) = run_measured(&vello, a);
                vellos.push(t);
                vello_mem = vello_mem.max(m);
            }
        }
        let o = median(ours);
        let mib = |kib: u64| kib as f64 / 1024.0;
        let anchor = |times: Vec<Duration>, mem: u64| {
            if times.is_empty() {
                return "- | - | -".to_string();
            }
            let t = median(times);
            format!(
                "{:.0} | {:.0} | {:.2}x",
                ms(t),
                mib(mem),
                t.as_secs_f64() / o.as_secs_f64()
            )
        };
        println!(
            "| {name} | {:.0} | {:.0} | {} | {} |",
            ms(o),
            mib(ours_mem),
            anchor(theirs, theirs_mem),
            anchor(vellos, vello_mem)
        );
    }
    // Marginal time per small scene: 1 vs 21 scenes in one process.
    let mut small: Vec<PathBuf> = std::fs::read_dir(root.join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    small.sort();
    let many_dir = dir.join("many");
    std::fs::create_dir_all(&many_dir).unwrap();
    let list: Vec<PathBuf> = (0..21)
        .map(|i| {
            let dst = many_dir.join(format!("scene-{i:02}.toml"));
            std::fs::copy(&small[i % small.len()], &dst).unwrap();
            dst
        })
        .collect();
    let render_all = |scenes: &[PathBuf]| {
        let mut args: Vec<&std::ffi::OsStr> = vec!["render".as_ref()];
        args.extend(scenes.iter().map(|p| p.as_os_str()));
        args.extend(["--out-dir".as_ref(), many_dir.as_os_str()]);
        run_measured(bin.as_ref(), &args).0
    };
    let (mut one, mut many) = (Vec::new(), Vec::new());
    for _ in 0..rounds.min(5) {
        one.push(render_all(&list[..1]));
        many.push(render_all(&list));
    }
    let (one, many) = (median(one), median(many));
    println!(
        "\nmany scenes in one process (scenes/*.toml): 1 scene {:.0} ms, 21 scenes {:.0} ms: \
         {:.1} ms per additional scene",
        ms(one),
        ms(many),
        (ms(many) - ms(one)) / 20.0
    );
}

/// `vkcurves test tests/golden` vs one `render` + one `compare` process per case, alternating.
fn suite_section(rounds: usize, dir: &Path) {
    let bin = Path::new(env!("CARGO_BIN_EXE_vkcurves"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let golden = root.join("tests/golden");
    let suite = vkcurves::suite::discover(&golden, None).unwrap();
    let out_dir = dir.join("suite");
    std::fs::create_dir_all(&out_dir).unwrap();
    let one_process = || {
        let args = [
            "test".as_ref(),
            golden.as_os_str(),
            "--out".as_ref(),
            out_dir.as_os_str(),
        ];
        run_measured(bin, &args).0
    };
    let separate = || {
        let start = Instant::now();
        for case in &suite.cases {
            let s = &case.settings;
            let png = out_dir.join(case.name.replace('/', "_") + ".png");
            let (msaa, scale) = (s.msaa.to_string(), s.scale.to_string());
            let mut args: Vec<&std::ffi::OsStr> = vec![
                "render".as_ref(),
                case.scene_file.as_os_str(),
                "-o".as_ref(),
                png.as_os_str(),
                "--msaa".as_ref(),
                msaa.as_ref(),
                "--scale".as_ref(),
                scale.as_ref(),
            ];
            if s.control_polygon {
                args.push("--control-polygon".as_ref());
            }
            let show: Vec<&str> = s.overlays.iter().map(|o| o.name()).collect();
            let show = show.join(",");
            let comb = s.overlays.comb_scale.map(|k| k.to_string());
            if !show.is_empty() {
                args.push("--show".as_ref());
                args.push(show.as_ref());
            }
            if let Some(k) = &comb {
                args.push("--comb-scale".as_ref());
                args.push(k.as_ref());
            }
            // Frame cases (`at`): the still of that frame, with its overlays.
            let at = s.at.map(|t| t.to_string());
            if let Some(t) = &at {
                args.push("--at".as_ref());
                args.push(t.as_ref());
                for (on, flag) in [
                    (s.construction, "--construction"),
                    (s.ghost, "--ghost"),
                    (s.constant_speed, "--constant-speed"),
                ] {
                    if on {
                        args.push(flag.as_ref());
                    }
                }
            }
            run_measured(bin, &args);
            let (tolerance, budget) = (
                s.threshold.tolerance.to_string(),
                match s.threshold.budget {
                    vkcurves::compare::Budget::Pixels(n) => n.to_string(),
                    vkcurves::compare::Budget::Percent(p) => format!("{p}%"),
                },
            );
            run_measured(
                bin,
                &[
                    "compare".as_ref(),
                    case.reference.as_os_str(),
                    png.as_os_str(),
                    "--threshold".as_ref(),
                    tolerance.as_ref(),
                    "--budget".as_ref(),
                    budget.as_ref(),
                ],
            );
        }
        start.elapsed()
    };
    let n = suite.cases.len();
    println!(
        "\n## suite: `vkcurves test tests/golden` ({n} cases) vs {n} x (`render` + `compare`) processes"
    );
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    one_process(); // warm-up: the shader and page caches
    separate();
    for _ in 0..rounds.min(5) {
        ours.push(one_process());
        theirs.push(separate());
    }
    let (o, t) = (median(ours), median(theirs));
    println!("| work | ms |\n|---|---|");
    println!("| vkcurves test, one process | {:.0} |", ms(o));
    println!("| {n} render + {n} compare processes | {:.0} |", ms(t));
    println!(
        "one process is {:.1}x faster",
        t.as_secs_f64() / o.as_secs_f64()
    );
}

/// `analysis`: every crossing among 1,000 seeded random cubics (control points uniform in a
/// 100 x 100 square, so nearly every pair overlaps), the work of `check` on such a scene; and
/// `nearest` on the book's spline (fig. 4.16) for 10,000 seeded query points. No anchor: no
/// crate at hand does either for every kind; the times are the bound the README states.
fn analysis_section(rounds: usize) {
    let mut rng = Rng::new(1000);
    let cubics: Vec<Curve> = (0..1000)
        .map(|_| {
            let p: Vec<Vec4> = (0..4)
                .map(|_| {
                    Vec4::new(
                        rng.range(0.0, 100.0) as f32,
                        rng.range(0.0, 100.0) as f32,
                        0.0,
                        1.0,
                    )
                })
                .collect();
            Curve::new(CurveKind::Cubic, p, vec![]).unwrap()
        })
        .collect();
    let refs: Vec<&Curve> = cubics.iter().collect();
    let mut found = 0;
    let t = alternate(
        rounds.min(3),
        &mut [&mut || {
            found = vkcurves::analysis::all_intersections(&refs).len();
        }],
    );
    println!(
        "analysis: intersections of 1,000 random cubics: {found} crossings in {:.0} ms ({:.2} us per crossing)",
        ms(t[0]),
        ms(t[0]) * 1e3 / found.max(1) as f64
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spline = Scene::load(&root.join("scenes/fig-4-16-spline.toml")).unwrap();
    let queries: Vec<glam::DVec2> = (0..10_000)
        .map(|_| glam::DVec2::new(rng.range(-1.0, 12.0), rng.range(-1.0, 7.0)))
        .collect();
    let mut sum = 0.0;
    let t = alternate(
        rounds,
        &mut [&mut || {
            sum = queries
                .iter()
                .map(|&q| vkcurves::analysis::nearest(&spline.curves[0].curve, q).distance)
                .sum::<f64>();
        }],
    );
    println!(
        "analysis: nearest on fig. 4.16 (3 segments), 10,000 queries: {:.0} ms, {:.0} queries/s (mean distance {:.3})",
        ms(t[0]),
        1e4 / t[0].as_secs_f64(),
        sum / 1e4
    );
}

/// Writes a suite of `n` cases under `dir`, each a `width` x `height` canvas with one random
/// cubic (seeded: the same `n` gives the same cases, the first of a larger suite included)
/// drawn in `color`; `case-00000.toml`, ... in 10 subfolders.
fn write_scale_suite(dir: &Path, n: usize, (width, height): (u32, u32), color: &str) {
    let mut rng = Rng::new(21);
    for i in 0..n {
        let p: Vec<f64> = (0..8)
            .map(|k| {
                let side = if k % 2 == 0 { width } else { height };
                (rng.range(0.0, f64::from(side)) * 4.0).round() / 4.0
            })
            .collect();
        let sub = dir.join(format!("part-{}", i % 10));
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(
            sub.join(format!("case-{i:05}.toml")),
            format!(
                "[canvas]\nwidth = {width}\nheight = {height}\nbackground = \"#ffffff\"\n\
                 view = {{ left = 0.0, right = {width}.0, bottom = 0.0, top = {height}.0 }}\n\n\
                 [[curve]]\nkind = \"cubic\"\npoints = [[{}, {}], [{}, {}], [{}, {}], [{}, {}]]\n\
                 color = \"{color}\"\nwidth = 2.0\n",
                p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
            ),
        )
        .unwrap();
    }
}

/// A suite of many small cases in one process: 250 and 1,000 cases of 64x48 (the marginal
/// cost per case, and peak memory of each: it must not grow with the cases beyond the
/// results), and `--jobs 1` vs `--jobs 2` on work the worker threads do while rendering
/// goes on (comparison, PNG encoding, writing).
fn suite_scale_section(rounds: usize, dir: &Path) {
    let bin = Path::new(env!("CARGO_BIN_EXE_vkcurves"));
    let base = dir.join("suite-scale");
    let _ = std::fs::remove_dir_all(&base);
    let out = base.join("out");
    let suite = |name: &str, n: usize, size: (u32, u32)| {
        let d = base.join(name);
        write_scale_suite(&d, n, size, "#1f77b4");
        let args = ["test".as_ref(), d.as_os_str(), "--bless".as_ref()];
        run_measured(bin, &args);
        d
    };
    let (small, large) = (suite("n250", 250, (64, 48)), suite("n1000", 1000, (64, 48)));
    let run = |d: &Path, jobs: &str| {
        let args = [
            "test".as_ref(),
            d.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--jobs".as_ref(),
            jobs.as_ref(),
        ];
        run_exit(bin, &args)
    };
    let (mut t250, mut t1000, mut m250, mut m1000) = (vec![], vec![], 0, 0);
    run(&small, "2");
    for _ in 0..rounds.min(5) {
        let (t, m, c) = run(&small, "2");
        assert_eq!(c, 0);
        t250.push(t);
        m250 = m250.max(m);
        let (t, m, c) = run(&large, "2");
        assert_eq!(c, 0);
        t1000.push(t);
        m1000 = m1000.max(m);
    }
    let (a, b) = (median(t250), median(t1000));
    println!("\n## suite scale: many small cases (64x48, one cubic each) in one `vkcurves test` process, --jobs 2");
    println!("| cases | ms | peak MiB |\n|---|---|---|");
    println!("| 250 | {:.0} | {:.0} |", ms(a), m250 as f64 / 1024.0);
    println!("| 1000 | {:.0} | {:.0} |", ms(b), m1000 as f64 / 1024.0);
    println!(
        "marginal cost {:.2} ms per case (250 -> 1000); 1000 cases take {:.2}x the time of 250",
        (ms(b) - ms(a)) / 750.0,
        b.as_secs_f64() / a.as_secs_f64()
    );
    // --jobs on work that runs on the workers: failing cases (every reference differs, so
    // each case compares and encodes and writes expected, actual and diff PNGs), the same
    // with FLIP, and --bless all (each reference encoded at High compression and written).
    let failing = base.join("failing");
    write_scale_suite(&failing, 200, (256, 256), "#1f77b4");
    run_measured(
        bin,
        &["test".as_ref(), failing.as_os_str(), "--bless".as_ref()],
    );
    write_scale_suite(&failing, 200, (256, 256), "#d62728");
    let flip = base.join("flip");
    write_scale_suite(&flip, 100, (256, 256), "#1f77b4");
    run_measured(
        bin,
        &["test".as_ref(), flip.as_os_str(), "--bless".as_ref()],
    );
    write_scale_suite(&flip, 100, (256, 256), "#d62728");
    let bless = base.join("bless");
    write_scale_suite(&bless, 200, (256, 256), "#1f77b4");
    let work: [(&str, &Path, &[&str], i32); 3] = [
        (
            "200 failing 256x256 cases (compare, 3 PNGs encoded and written each)",
            &failing,
            &[],
            1,
        ),
        (
            "100 failing 256x256 cases, --metric flip",
            &flip,
            &["--metric", "flip"],
            1,
        ),
        (
            "200 cases 256x256, --bless all (High compression, written)",
            &bless,
            &["--bless", "all"],
            0,
        ),
    ];
    println!("\n## suite --jobs: work on the worker threads (rendering stays serial)");
    println!("| work | --jobs 1 ms | --jobs 2 ms | ratio |\n|---|---|---|---|");
    for (what, d, extra, want) in work {
        let go = |jobs: &str| {
            let mut args: Vec<&std::ffi::OsStr> = vec![
                "test".as_ref(),
                d.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
                "--jobs".as_ref(),
                jobs.as_ref(),
            ];
            args.extend(extra.iter().map(std::ffi::OsStr::new));
            let (t, _, c) = run_exit(bin, &args);
            assert_eq!(c, want, "{what}");
            t
        };
        go("2");
        let (mut one, mut two) = (Vec::new(), Vec::new());
        for _ in 0..rounds.min(5) {
            one.push(go("1"));
            two.push(go("2"));
        }
        let (j1, j2) = (median(one), median(two));
        println!(
            "| {what} | {:.0} | {:.0} | {:.2}x the time |",
            ms(j1),
            ms(j2),
            j2.as_secs_f64() / j1.as_secs_f64()
        );
    }
}

/// One whole process for the scaling table: its wall time and peak resident memory (KiB, GNU
/// time), or the last line of its stderr when it failed (a scene a limit refuses).
fn run_row(program: &Path, args: &[&std::ffi::OsStr]) -> Result<(Duration, u64), String> {
    let mem_file =
        std::env::temp_dir().join(format!("vkcurves-scaling-{}.mem", std::process::id()));
    let _ = std::fs::remove_file(&mem_file);
    let mut cmd = Command::new("/usr/bin/time");
    cmd.arg("-f")
        .arg("%M")
        .arg("-o")
        .arg(&mem_file)
        .arg(program);
    cmd.args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped());
    let start = Instant::now();
    let output = cmd.output().expect("spawn /usr/bin/time");
    let elapsed = start.elapsed();
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        let line = err
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty() && !l.starts_with("Command exited"))
            .unwrap_or("(no message)");
        // `vkcurves: error: SCENE: message`: the message is the news.
        let line = line.trim().trim_start_matches("vkcurves: error: ");
        let scene = args
            .iter()
            .find_map(|a| a.to_str().filter(|a| a.ends_with(".toml")));
        let line = scene
            .and_then(|s| line.strip_prefix(s))
            .map_or(line, |rest| rest.trim_start_matches(": "));
        return Err(line.to_string());
    }
    let mem = std::fs::read_to_string(&mem_file)
        .ok()
        .and_then(|s| s.lines().last().and_then(|l| l.trim().parse().ok()))
        .unwrap_or(0);
    Ok((elapsed, mem))
}

/// `rounds` runs of `program args` (an untimed one first when `warm`): the median time and
/// the largest peak, or the first refusal.
fn measure_row(
    program: &Path,
    args: &[&std::ffi::OsStr],
    rounds: usize,
) -> Result<(Duration, u64), String> {
    let mut times = Vec::new();
    let mut peak = 0;
    for _ in 0..rounds.max(1) {
        let (t, m) = run_row(program, args)?;
        times.push(t);
        peak = peak.max(m);
    }
    Ok((median(times), peak))
}

/// The least-squares slope of log(y) against log(x): 1 is linear.
fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|&(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// A long path for the dash rows: an Archimedean spiral about the centre of a 2048x2048
/// canvas, from radius 40 to 1000 px in `turns` turns, as a Catmull-Rom spline through a
/// point every 15 degrees; 2 px wide, `dash` if any. Returns the scene's text.
fn spiral_scene(turns: f64, dash: Option<f64>) -> String {
    use std::fmt::Write as _;
    let steps = (turns * 24.0).round() as usize;
    let mut points = String::new();
    for i in 0..=steps {
        let a = i as f64 / steps as f64;
        let (r, theta) = (40.0 + 960.0 * a, a * turns * std::f64::consts::TAU);
        let _ = write!(
            points,
            "{}[{:.3}, {:.3}]",
            if i == 0 { "" } else { ", " },
            1024.0 + r * theta.cos(),
            1024.0 + r * theta.sin()
        );
    }
    let dash = dash.map_or(String::new(), |d| format!("dash = [{d}, {d}]\n"));
    format!(
        "[canvas]\nwidth = 2048\nheight = 2048\nbackground = \"#ffffff\"\n\
         view = {{ left = 0.0, right = 2048.0, bottom = 0.0, top = 2048.0 }}\n\n\
         [[curve]]\nkind = \"catmull-rom\"\npoints = [{points}]\ncolor = \"#1f77b4\"\n\
         width = 2.0\n{dash}"
    )
}

/// A row of the scaling table: the axis, what varies (for the fit), a label, and the inputs.
struct ScalingRow {
    axis: &'static str,
    x: f64,
    label: String,
    toml: PathBuf,
    svg: PathBuf,
    /// Left out of the axis's fit (a row beside the axis, e.g. the issue's scene).
    extra: bool,
}

/// Issue 23 item 6 (`VKCURVES_BENCH_ONLY=scaling`): whole-process time and peak memory of
/// `vkcurves render` beside `resvg` on the same input, one axis at a time: curve count (500 /
/// 5,000 / 50,000 random cubics at 2048x2048, and the 50,000 at 4096x4096 of the issue),
/// canvas side (the 5,000 cubics spread over 1024 / 2048 / 4096 / 8192 a side), dash count
/// on one long spiral (none / 3,000 / 10,000 / 100,000 dashes) and samples per curve (the
/// 5,000 cubics at 16 / 64 / 256 / 1024 samples each; resvg flattens by itself, so its row
/// is the same work each time). A row a limit refuses prints `refused: <error>`.
/// `VKCURVES_BENCH_SCALING_ROUNDS` (default 1) sets the rounds of each row.
fn scaling_section(dir: &Path) {
    let rounds: usize = std::env::var("VKCURVES_BENCH_SCALING_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let bin = Path::new(env!("CARGO_BIN_EXE_vkcurves"));
    let base = dir.join("scaling");
    std::fs::create_dir_all(&base).unwrap();
    let out = base.join("out.png");
    let resvg = resvg_binary();
    let mut rows = Vec::new();
    let mut cubic_row = |axis, x: f64, label: String, n, side: u32, samples: Option<u32>, extra| {
        let stem = format!("cubics-{n}-{side}-{}", samples.unwrap_or(0));
        let cubics = random_cubics(5000, n, f64::from(side));
        let (toml, svg) = write_cubic_scene(&base, &stem, &cubics, side, samples);
        rows.push(ScalingRow {
            axis,
            x,
            label,
            toml,
            svg,
            extra,
        });
    };
    for n in [500usize, 5000, 50_000] {
        cubic_row(
            "curves",
            n as f64,
            format!("{n} cubics, 2048x2048"),
            n,
            2048,
            None,
            false,
        );
    }
    cubic_row(
        "curves",
        50_000.0,
        "50000 cubics, 4096x4096 (the issue's)".into(),
        50_000,
        4096,
        None,
        true,
    );
    for side in [1024u32, 2048, 4096, 8192] {
        let label = format!("5000 cubics, {side}x{side}");
        cubic_row(
            "canvas side",
            f64::from(side),
            label,
            5000,
            side,
            None,
            false,
        );
    }
    for samples in [16u32, 64, 256, 1024] {
        let label = format!("5000 cubics, 2048x2048, {samples} samples each");
        cubic_row(
            "samples per curve",
            f64::from(samples),
            label,
            5000,
            2048,
            Some(samples),
            false,
        );
    }
    // The spiral: its length fixes the dash period for each count.
    let turns = 92.0;
    let undashed = spiral_scene(turns, None);
    let spiral = Scene::parse(&undashed, "spiral.toml").unwrap();
    let length = vkcurves::cpu::arclength::ArcLength::new(&spiral.curves[0].curve).total();
    // A dashed spiral's row: the scene written, and resvg's input as vkcurves' own SVG
    // export of it.
    let spiral_row = |stem: &str, text: String, x: f64, label: String, extra: bool| {
        let toml = base.join(format!("{stem}.toml"));
        let svg = base.join(format!("{stem}.svg"));
        std::fs::write(&toml, text).unwrap();
        let args = [
            "render".as_ref(),
            toml.as_os_str(),
            "-o".as_ref(),
            svg.as_os_str(),
        ];
        run_measured(bin, &args);
        ScalingRow {
            axis: "dash count",
            x,
            label,
            toml,
            svg,
            extra,
        }
    };
    for dashes in [0u32, 3000, 10_000, 100_000] {
        // An on-off pair per dash: period = length / dashes, half on.
        let dash = (dashes > 0).then(|| length / f64::from(dashes) / 2.0);
        let label = match dash {
            Some(d) => format!("spiral {length:.0} px, {dashes} dashes of {d:.2} px"),
            None => format!("spiral {length:.0} px, no dashes"),
        };
        let text = spiral_scene(turns, dash);
        rows.push(spiral_row(
            &format!("dashes-{dashes}"),
            text,
            f64::from(dashes),
            label,
            false,
        ));
    }
    // The issue's own long dashed path, beside the axis.
    let label = "the issue's spiral, 69,000 px, dash [3, 3] (~11,500 dashes)".to_string();
    rows.push(spiral_row(
        "issue-spiral",
        issue_spiral(),
        11_500.0,
        label,
        true,
    ));
    println!(
        "\n## scaling: whole process, `vkcurves render X.toml -o X.png` vs `resvg X.svg X.png` on the same input ({} round(s) each, medians; peak resident memory by GNU time; {})",
        rounds,
        resvg.as_ref().map_or("resvg not found: install with `cargo install resvg@0.45.1`".into(), |p| p.display().to_string())
    );
    // Mesa's shader cache and the page cache, before any row.
    run_measured(
        bin,
        &[
            "render".as_ref(),
            rows[0].toml.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ],
    );
    println!(
        "| axis | input | vkcurves ms | peak MiB | resvg ms | peak MiB | resvg time / vkcurves |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mib = |kib: u64| kib as f64 / 1024.0;
    // Per axis: (x, seconds, peak KiB) of ours and of resvg, for the fits.
    type Points = Vec<(f64, f64, f64)>;
    let mut fits: Vec<(&str, Points, Points)> = Vec::new();
    for row in &rows {
        let ours = measure_row(
            bin,
            &[
                "render".as_ref(),
                row.toml.as_os_str(),
                "-o".as_ref(),
                out.as_os_str(),
            ],
            rounds,
        );
        let theirs = resvg
            .as_ref()
            .map(|r| measure_row(r, &[row.svg.as_os_str(), out.as_os_str()], rounds));
        let cell = |r: &Result<(Duration, u64), String>| match r {
            Ok((t, m)) => format!("{:.0} | {:.0}", ms(*t), mib(*m)),
            Err(e) => format!("refused: {e} | -"),
        };
        let ratio = match (&ours, &theirs) {
            (Ok((o, _)), Some(Ok((t, _)))) => format!("{:.2}x", t.as_secs_f64() / o.as_secs_f64()),
            _ => "-".into(),
        };
        println!(
            "| {} | {}{} | {} | {} | {ratio} |",
            row.axis,
            row.label,
            if row.extra { " (not in the fit)" } else { "" },
            cell(&ours),
            theirs.as_ref().map_or("- | -".into(), cell),
        );
        if row.extra {
            continue;
        }
        let entry = match fits.iter().position(|f| f.0 == row.axis) {
            Some(i) => &mut fits[i],
            None => {
                fits.push((row.axis, Vec::new(), Vec::new()));
                fits.last_mut().unwrap()
            }
        };
        if let Ok((t, m)) = &ours {
            entry.1.push((row.x, t.as_secs_f64(), *m as f64));
        }
        if let Some(Ok((t, m))) = &theirs {
            entry.2.push((row.x, t.as_secs_f64(), *m as f64));
        }
    }
    println!("\nfitted log-log slopes per axis (1 = linear; the rows that rendered; the dash axis without the undashed row):");
    println!("| axis | vkcurves time | vkcurves memory | resvg time | resvg memory |");
    println!("|---|---|---|---|---|");
    let slope = |pts: &[(f64, f64, f64)], time: bool| {
        let xy: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(x, t, m)| (x, if time { t } else { m }))
            .collect();
        log_log_slope(&xy).map_or("-".into(), |s| format!("{s:.2}"))
    };
    for (axis, ours, theirs) in &fits {
        println!(
            "| {axis} | {} | {} | {} | {} |",
            slope(ours, true),
            slope(ours, false),
            slope(theirs, true),
            slope(theirs, false)
        );
    }
}

/// The issue's long dashed path (issue 23 item 2): a Catmull-Rom spiral of 21 turns through
/// 2,001 points (radius 50 to 1,000 px, about 69,000 px long), 2 px wide, `dash = [3, 3]`
/// (about 11,500 dashes) on 2048x2048.
fn issue_spiral() -> String {
    use std::fmt::Write as _;
    let n = 2001;
    let mut points = String::new();
    for i in 0..n {
        let a = i as f64 / (n - 1) as f64;
        let (r, theta) = (50.0 + 950.0 * a, a * 21.0 * std::f64::consts::TAU);
        let _ = write!(
            points,
            "{}[{:.3}, {:.3}]",
            if i == 0 { "" } else { ", " },
            1024.0 + r * theta.cos(),
            1024.0 + r * theta.sin()
        );
    }
    format!(
        "[canvas]\nwidth = 2048\nheight = 2048\nbackground = \"#ffffff\"\n\
         view = {{ left = 0.0, right = 2048.0, bottom = 0.0, top = 2048.0 }}\n\n\
         [[curve]]\nkind = \"catmull-rom\"\npoints = [{points}]\ncolor = \"#202080\"\n\
         width = 2.0\ndash = [3, 3]\n"
    )
}

/// tiny-skia stroking `cubics` itself (its own flattening), 2 px, round caps and joins, on a
/// white `side` x `side` canvas, moved by `shift` pixels (the negative control's).
fn tiny_skia_cubics(cubics: &[Cubic], side: u32, shift: f32) -> image::RgbaImage {
    let mut pixmap = white_pixmap(side, side);
    let at = |q: (f64, f64)| (q.0 as f32 + shift, (f64::from(side) - q.1) as f32);
    for c in cubics {
        let mut pb = tiny_skia::PathBuilder::new();
        let p = c.p.map(at);
        pb.move_to(p[0].0, p[0].1);
        pb.cubic_to(p[1].0, p[1].1, p[2].0, p[2].1, p[3].0, p[3].1);
        let [r, g, b] = c.color;
        round_stroke(&mut pixmap, pb, [r, g, b, 255], 2.0);
    }
    image::RgbaImage::from_raw(side, side, pixmap.data().to_vec()).unwrap()
}

/// A white tiny-skia canvas.
fn white_pixmap(w: u32, h: u32) -> tiny_skia::Pixmap {
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    pixmap
}

/// Strokes `path` into `pixmap` anti-aliased, `width` px, round caps and joins.
fn round_stroke(
    pixmap: &mut tiny_skia::Pixmap,
    path: tiny_skia::PathBuilder,
    rgba: [u8; 4],
    width: f32,
) {
    let mut paint = tiny_skia::Paint::default();
    paint.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
    paint.anti_alias = true;
    let stroke = tiny_skia::Stroke {
        width,
        line_cap: tiny_skia::LineCap::Round,
        line_join: tiny_skia::LineJoin::Round,
        ..Default::default()
    };
    let path = path.finish().unwrap();
    pixmap.stroke_path(
        &path,
        &paint,
        &stroke,
        tiny_skia::Transform::identity(),
        None,
    );
}

/// The scene's one curve dashed in f64 by kurbo (`kurbo::dash`, arc length to 1e-6) from its
/// Bezier form in pixels, every dash then stroked by tiny-skia (2 px, round caps). Not
/// tiny-skia's own dashing of a dense polyline: it sums the pieces' lengths in f32, which
/// over this spiral's 69,000 px puts its dashes out of phase with the curve's arc length.
fn kurbo_dashed_curve(s: &Scene, offset: f64) -> image::RgbaImage {
    let (w, h) = (s.canvas.width, s.canvas.height);
    let m = vkcurves::testing::ortho_vk(&s.canvas.view);
    let px = |p: Vec4| {
        let clip = m * p;
        kurbo::Point::new(
            f64::from((clip.x / clip.w * 0.5 + 0.5) * w as f32),
            f64::from((clip.y / clip.w * 0.5 + 0.5) * h as f32),
        )
    };
    let c = &s.curves[0];
    let mut path = kurbo::BezPath::new();
    for (i, (degree, q)) in c.curve.bezier_segments().into_iter().enumerate() {
        if i == 0 {
            path.move_to(px(q[0]));
        }
        match degree {
            1 => path.line_to(px(q[1])),
            2 => path.quad_to(px(q[1]), px(q[2])),
            _ => path.curve_to(px(q[1]), px(q[2]), px(q[3])),
        }
    }
    let dashes: Vec<f64> = c.dash.iter().map(|&d| f64::from(d)).collect();
    let mut pb = tiny_skia::PathBuilder::new();
    let f = |p: kurbo::Point| (p.x as f32, p.y as f32);
    for el in kurbo::dash(path.iter(), f64::from(c.dash_offset) + offset, &dashes) {
        match el {
            kurbo::PathEl::MoveTo(p) => pb.move_to(f(p).0, f(p).1),
            kurbo::PathEl::LineTo(p) => pb.line_to(f(p).0, f(p).1),
            kurbo::PathEl::QuadTo(a, b) => pb.quad_to(f(a).0, f(a).1, f(b).0, f(b).1),
            kurbo::PathEl::CurveTo(a, b, p) => {
                pb.cubic_to(f(a).0, f(a).1, f(b).0, f(b).1, f(p).0, f(p).1)
            }
            kurbo::PathEl::ClosePath => pb.close(),
        }
    }
    let mut pixmap = white_pixmap(w, h);
    round_stroke(
        &mut pixmap,
        pb,
        c.color.map(|v| (v * 255.0).round() as u8),
        c.width,
    );
    image::RgbaImage::from_raw(w, h, pixmap.data().to_vec()).unwrap()
}

/// Share of pixels where some channel differs by more than 64, and the mean absolute channel
/// difference.
fn color_apart(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64) {
    let (mut apart, mut sum) = (0usize, 0u64);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = p.0.iter().zip(q.0).map(|(x, y)| x.abs_diff(y));
        let mut most = 0;
        for v in d {
            sum += u64::from(v);
            most = most.max(v);
        }
        apart += usize::from(most > 64);
    }
    let n = a.pixels().len() as f64;
    (apart as f64 / n, sum as f64 / (4.0 * n))
}

/// Issue 23's "done when" (`VKCURVES_BENCH_ONLY=scale-accuracy`, minutes): its two big
/// scenes against tiny-skia. The 50,000 random cubics at 4096x4096 (the scaling table's
/// scene) beside tiny-skia stroking the cubics itself; the long dashed spiral
/// ([`issue_spiral`]) beside kurbo's f64 dashes of the same curve stroked by tiny-skia
/// (tiny-skia's own dashing of a 512,000-point polyline drifted: 1.35% of the pixels more than
/// 64 apart from ours, none within 200 px of the spiral's start, most past 600). Inked pixels within 1 px
/// both ways ([`vkcurves::testing::coverage::mismatches`]; every pixel of the dense scene is
/// ink, so there the colors say more: the share more than 64 apart in a channel), each beside
/// a negative control (tiny-skia's cubics 1 px to the right; its dashes shifted 3 px along
/// the curve, where ours are gaps).
fn scale_accuracy_section(ctx: &Context, dir: &Path) {
    use vkcurves::testing::coverage::mismatches;
    let renderer = Renderer::new(ctx).unwrap();
    let base = dir.join("scaling");
    std::fs::create_dir_all(&base).unwrap();
    println!("\n## the issue's big scenes against tiny-skia (in process; ours by `Renderer::render`, the tile rasterizer)");
    println!("| scene | inked (ours) | ours-only beyond 1 px | tiny-skia-only beyond 1 px | pixels > 64 apart | mean channel difference | negative control |");
    println!("|---|---|---|---|---|---|---|");
    let cubics = random_cubics(5000, 50_000, 4096.0);
    let (toml, _) = write_cubic_scene(&base, "cubics-50000-4096-0", &cubics, 4096, None);
    let scene = Scene::load(&toml).unwrap();
    let ours = renderer.render(&scene, &RenderOptions::default()).unwrap();
    let theirs = tiny_skia_cubics(&cubics, 4096, 0.0);
    let (o, t, inked) = mismatches(&ours, &theirs);
    let (apart, mean) = color_apart(&ours, &theirs);
    let shifted = tiny_skia_cubics(&cubics, 4096, 1.0);
    let (apart_shifted, mean_shifted) = color_apart(&ours, &shifted);
    println!(
        "| 50,000 cubics, 4096x4096 | {inked} | {o} | {t} | {:.3}% | {mean:.2} | 1 px to the right: {:.2}% > 64 apart, mean {mean_shifted:.2} |",
        apart * 100.0,
        apart_shifted * 100.0
    );
    let text = issue_spiral();
    std::fs::write(base.join("issue-spiral.toml"), &text).unwrap();
    let scene = Scene::parse(&text, "issue-spiral.toml").unwrap();
    let ours = renderer.render(&scene, &RenderOptions::default()).unwrap();
    let theirs = kurbo_dashed_curve(&scene, 0.0);
    let (o, t, inked) = mismatches(&ours, &theirs);
    let (apart, mean) = color_apart(&ours, &theirs);
    let shifted = kurbo_dashed_curve(&scene, 3.0);
    let (apart_shifted, mean_shifted) = color_apart(&ours, &shifted);
    println!(
        "| spiral, 69,000 px, dash [3, 3] | {inked} | {o} | {t} | {:.3}% | {mean:.2} | dashes 3 px along (on for off; within 1 px the 1 px gaps between round caps vanish, so only the colors can tell): {:.2}% > 64 apart, mean {mean_shifted:.2} |",
        apart * 100.0,
        apart_shifted * 100.0
    );
    // Kept for a look: ours and tiny-skia's.
    ours.save(base.join("issue-spiral-ours.png")).unwrap();
    theirs
        .save(base.join("issue-spiral-tiny-skia.png"))
        .unwrap();
}

fn main() {
    // The whole-process vello_cpu anchor (process_section runs this binary so).
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    if args.get(1).is_some_and(|a| a == "--vello-anchor") {
        vello_anchor(Path::new(&args[2]), Path::new(&args[3]));
        return;
    }
    if args.get(1).is_some_and(|a| a == "--vello-fills") {
        fills::vello_fills(Path::new(&args[2]), Path::new(&args[3]));
        return;
    }
    let rounds: usize = std::env::var("VKCURVES_BENCH_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(9);
    let ctx = Context::new(&ContextOptions::from_env().expect("VKCURVES_VALIDATION"))
        .expect("Vulkan context");
    let cpus = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!(
        "device: {}; {cpus} CPUs; medians of {rounds} alternating rounds",
        ctx.info().driver_description()
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target/bench");
    std::fs::create_dir_all(&dir).unwrap();
    let (cubics_toml, cubics_svg, cubics) = write_cubics(&dir);
    let only = std::env::var("VKCURVES_BENCH_ONLY").unwrap_or_default();
    let run = |name: &str| only.is_empty() || only.split(',').any(|s| s == name);
    if run("eval") {
        eval_section(&ctx, rounds);
    }
    if run("csv") {
        csv_section(rounds);
    }
    if run("render") {
        render_section(
            &ctx,
            rounds,
            &[
                RenderCase {
                    name: "one-spline",
                    path: root.join("scenes/bench/one-spline.toml"),
                    cubics: None,
                },
                RenderCase {
                    name: "cubics-5000",
                    path: cubics_toml.clone(),
                    cubics: Some(&cubics),
                },
            ],
        );
    }
    if run("process") {
        process_section(rounds, &dir, (&cubics_toml, &cubics_svg, &cubics));
    }
    if run("fills") {
        fills::fills_section(rounds, &dir);
    }
    if run("suite") {
        suite_section(rounds, &dir);
    }
    if run("animate") {
        animate_section(&ctx, rounds, &root.join("scenes/fig-4-15-cubic.toml"));
    }
    if run("width") {
        width_section(
            &ctx,
            rounds,
            &[
                ("brush", root.join("scenes/brush.toml")),
                ("tapers", root.join("scenes/tapers.toml")),
            ],
            &cubics_toml,
        );
    }
    if run("analysis") {
        analysis_section(rounds);
    }
    if run("suite-scale") {
        suite_scale_section(rounds, &dir);
    }
    // Minutes of work: only when asked for.
    if only.split(',').any(|s| s == "scaling") {
        scaling_section(&dir);
    }
    if only.split(',').any(|s| s == "scale-accuracy") {
        scale_accuracy_section(&ctx, &dir);
    }
}
