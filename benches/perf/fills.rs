//! The fill benchmark (issue 29, `VKCURVES_BENCH_ONLY=fills`): a fixed-seed scene of 10,000
//! filled shapes at 2048x2048 (60% closed cubic blobs, 25% self-intersecting stars under
//! either rule, 15% rings with holes; radii 0.4-6% of the side; a quarter translucent), drawn
//! whole-process by `vkcurves render`, by resvg from the same shapes as SVG, and by vello_cpu
//! (this binary as `perf --vello-fills IN OUT.png`, 2 worker threads) from a plain list;
//! medians of alternating rounds, with peak memory.

use super::{median, ms, resvg_binary, run_measured, vello_binary, VELLO_THREADS};
use std::fmt::Write as _;
use std::path::Path;
use vkcurves::cpu::testing::Rng;
use vkcurves::io::{encode_png, PngCompression};

/// One segment of a subpath, pixels (+y down): a line to a point, or a cubic.
#[derive(Clone, Copy)]
enum Seg {
    Line([f64; 2]),
    Cubic([f64; 2], [f64; 2], [f64; 2]),
}

/// A filled shape: closed subpaths (each from its start), colour (straight RGBA8), rule.
struct Shape {
    subpaths: Vec<([f64; 2], Vec<Seg>)>,
    color: [u8; 4],
    even_odd: bool,
}

fn random_shapes(seed: u64, n: usize, side: f64) -> Vec<Shape> {
    let mut rng = Rng::new(seed);
    let tau = std::f64::consts::TAU;
    (0..n)
        .map(|i| {
            let c = [rng.range(0.0, side), rng.range(0.0, side)];
            let r = side * rng.range(0.004, 0.06);
            let alpha = if i % 4 == 0 {
                rng.range(80.0, 220.0) as u8
            } else {
                255
            };
            let color = [
                rng.range(0.0, 230.0) as u8,
                rng.range(0.0, 230.0) as u8,
                rng.range(0.0, 230.0) as u8,
                alpha,
            ];
            let at = |a: f64, rr: f64| [c[0] + rr * a.cos(), c[1] + rr * a.sin()];
            let kind = i % 20;
            if kind < 12 {
                // A blob: k points around the center, a closed Catmull-Rom through them as
                // cubics.
                let k = 5 + (rng.next_u64() % 4) as usize;
                let pts: Vec<[f64; 2]> = (0..k)
                    .map(|j| at(j as f64 / k as f64 * tau, r * rng.range(0.6, 1.0)))
                    .collect();
                let segs = (0..k)
                    .map(|j| {
                        let (p0, p1, p2, p3) = (
                            pts[(j + k - 1) % k],
                            pts[j],
                            pts[(j + 1) % k],
                            pts[(j + 2) % k],
                        );
                        Seg::Cubic(
                            [p1[0] + (p2[0] - p0[0]) / 6.0, p1[1] + (p2[1] - p0[1]) / 6.0],
                            [p2[0] - (p3[0] - p1[0]) / 6.0, p2[1] - (p3[1] - p1[1]) / 6.0],
                            p2,
                        )
                    })
                    .collect();
                Shape {
                    subpaths: vec![(pts[0], segs)],
                    color,
                    even_odd: false,
                }
            } else if kind < 17 {
                // A star polygon {k/2} or {k/3}.
                let k = [5, 7, 7, 9][(rng.next_u64() % 4) as usize];
                let step = if k == 9 {
                    4
                } else {
                    2 + (rng.next_u64() % 2) as usize
                };
                let rot = rng.range(0.0, 1.0);
                let pts: Vec<[f64; 2]> = (0..k)
                    .map(|j| at(((j * step) % k) as f64 / k as f64 * tau + rot, r))
                    .collect();
                let segs = pts[1..]
                    .iter()
                    .chain(&pts[..1])
                    .map(|&p| Seg::Line(p))
                    .collect();
                Shape {
                    subpaths: vec![(pts[0], segs)],
                    color,
                    even_odd: rng.next_u64() % 2 == 0,
                }
            } else {
                // A ring: a circle of four cubics, and an inner one the other way.
                let inner = rng.range(0.3, 0.8);
                let circle = |rr: f64, dir: f64| {
                    let h = 0.5523 * rr;
                    let p = |a: f64| at(dir * a, rr);
                    let segs = (0..4)
                        .map(|q| {
                            let (a0, a1) = (q as f64 * tau / 4.0, (q + 1) as f64 * tau / 4.0);
                            let (s, e) = (p(a0), p(a1));
                            let (ta, tb) = ((dir * a0).sin(), (dir * a1).sin());
                            let (ua, ub) = ((dir * a0).cos(), (dir * a1).cos());
                            Seg::Cubic(
                                [s[0] - dir * h * ta, s[1] + dir * h * ua],
                                [e[0] + dir * h * tb, e[1] - dir * h * ub],
                                e,
                            )
                        })
                        .collect();
                    (p(0.0), segs)
                };
                Shape {
                    subpaths: vec![circle(r, 1.0), circle(r * inner, -1.0)],
                    color,
                    even_odd: false,
                }
            }
        })
        .collect()
}

fn path_data(s: &Shape, y: impl Fn(f64) -> f64) -> String {
    let mut d = String::new();
    for (start, segs) in &s.subpaths {
        let _ = write!(d, "M {:.2} {:.2}", start[0], y(start[1]));
        for seg in segs {
            match seg {
                Seg::Line(p) => {
                    let _ = write!(d, " L {:.2} {:.2}", p[0], y(p[1]));
                }
                Seg::Cubic(a, b, p) => {
                    let _ = write!(
                        d,
                        " C {:.2} {:.2} {:.2} {:.2} {:.2} {:.2}",
                        a[0],
                        y(a[1]),
                        b[0],
                        y(b[1]),
                        p[0],
                        y(p[1])
                    );
                }
            }
        }
        d += " Z ";
    }
    d
}

fn hex(c: [u8; 4]) -> String {
    format!("#{:02x}{:02x}{:02x}{:02x}", c[0], c[1], c[2], c[3])
}

/// The shapes as a scene (world = pixels, +y up, so y flips), an SVG, and vello's list.
fn write_inputs(dir: &Path, shapes: &[Shape], side: u32) -> [std::path::PathBuf; 3] {
    let s = f64::from(side);
    let mut toml = format!(
        "[canvas]\nwidth = {side}\nheight = {side}\nbackground = \"white\"\nview = {{ left = 0, right = {side}, bottom = 0, top = {side} }}\n"
    );
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{side}\" height=\"{side}\"><rect width=\"{side}\" height=\"{side}\" fill=\"#ffffff\"/>\n"
    );
    let mut list = format!("{side}\n");
    for sh in shapes {
        let rule = if sh.even_odd { "evenodd" } else { "nonzero" };
        let _ = write!(
            toml,
            "[[curve]]\nkind = \"path\"\nd = \"{}\"\nfill = \"{}\"\nfill_rule = \"{rule}\"\ncolor = \"none\"\n",
            path_data(sh, |y| s - y),
            hex(sh.color)
        );
        let [r, g, b, a] = sh.color;
        let _ = writeln!(
            svg,
            "<path d=\"{}\" fill=\"#{r:02x}{g:02x}{b:02x}\" fill-opacity=\"{:.4}\" fill-rule=\"{rule}\"/>",
            path_data(sh, |y| y),
            f64::from(a) / 255.0
        );
        let _ = writeln!(
            list,
            "{r} {g} {b} {a} {} {}",
            u8::from(sh.even_odd),
            path_data(sh, |y| y)
        );
    }
    svg += "</svg>\n";
    let paths = [
        dir.join("fills-10000.toml"),
        dir.join("fills-10000.svg"),
        dir.join("fills-10000.fills"),
    ];
    std::fs::write(&paths[0], toml).unwrap();
    std::fs::write(&paths[1], svg).unwrap();
    std::fs::write(&paths[2], list).unwrap();
    paths
}

/// The whole-process vello_cpu anchor for fills: `perf --vello-fills IN.fills OUT.png`.
pub(crate) fn vello_fills(input: &Path, output: &Path) {
    use vello_cpu::color::AlphaColor;
    use vello_cpu::kurbo::{BezPath, Rect};
    use vello_cpu::peniko::Fill;
    let text = std::fs::read_to_string(input).unwrap();
    let mut lines = text.lines();
    let side: u16 = lines.next().unwrap().parse().unwrap();
    let settings = vello_cpu::RenderSettings {
        num_threads: VELLO_THREADS,
        ..Default::default()
    };
    let mut ctx = vello_cpu::RenderContext::new_with(side, side, settings);
    ctx.set_paint(AlphaColor::from_rgba8(255, 255, 255, 255));
    ctx.fill_rect(&Rect::new(0.0, 0.0, f64::from(side), f64::from(side)));
    for l in lines {
        let mut it = l.splitn(6, ' ');
        let mut next = || it.next().unwrap();
        let rgba: Vec<u8> = (0..4).map(|_| next().parse().unwrap()).collect();
        let even_odd = next() == "1";
        let path = BezPath::from_svg(next()).unwrap();
        ctx.set_paint(AlphaColor::from_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]));
        ctx.set_fill_rule(if even_odd {
            Fill::EvenOdd
        } else {
            Fill::NonZero
        });
        ctx.fill_path(&path);
    }
    ctx.flush();
    let mut pixmap = vello_cpu::Pixmap::new(side, side);
    ctx.render(&mut pixmap, &mut vello_cpu::Resources::new());
    let rgba = pixmap.take_rgba8(vello_cpu::peniko::ImageAlphaType::Alpha);
    let image = image::RgbaImage::from_raw(u32::from(side), u32::from(side), rgba).unwrap();
    let mut png = std::io::BufWriter::new(std::fs::File::create(output).unwrap());
    encode_png(&mut png, &image, &[], PngCompression::Fast).unwrap();
    std::io::Write::flush(&mut png).unwrap();
}

pub(crate) fn fills_section(rounds: usize, dir: &Path) {
    let side = 2048;
    let shapes = random_shapes(29, 10_000, f64::from(side));
    let [toml, svg, list] = write_inputs(dir, &shapes, side);
    let bin = env!("CARGO_BIN_EXE_vkcurves");
    let out = dir.join("fills-out.png");
    let resvg = resvg_binary();
    let vello = vello_binary();
    println!(
        "\n## fills, whole process: 10,000 fixed-seed filled shapes at {side}x{side} (60% cubic blobs, 25% self-crossing stars under either rule, 15% rings; a quarter translucent)"
    );
    let ours_args = [
        "render".as_ref(),
        toml.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ];
    let vello_args = ["--vello-fills".as_ref(), list.as_os_str(), out.as_os_str()];
    // One untimed run each: Mesa's shader cache, the page cache.
    run_measured(bin.as_ref(), &ours_args);
    run_measured(&vello, &vello_args);
    let (mut o, mut r, mut v) = (Vec::new(), Vec::new(), Vec::new());
    let (mut om, mut rm, mut vm) = (0, 0, 0);
    for _ in 0..rounds.min(5) {
        let (t, m) = run_measured(bin.as_ref(), &ours_args);
        o.push(t);
        om = om.max(m);
        if let Some(resvg) = &resvg {
            let (t, m) = run_measured(resvg, &[svg.as_os_str(), out.as_os_str()]);
            r.push(t);
            rm = rm.max(m);
        }
        let (t, m) = run_measured(&vello, &vello_args);
        v.push(t);
        vm = vm.max(m);
    }
    let mib = |k: u64| k as f64 / 1024.0;
    let o = median(o);
    println!("| renderer | ms | peak MiB | vkcurves' speed-up | memory vs vkcurves |");
    println!("|---|---|---|---|---|");
    println!("| vkcurves | {:.0} | {:.0} | - | - |", ms(o), mib(om));
    if !r.is_empty() {
        let r = median(r);
        println!(
            "| resvg | {:.0} | {:.0} | {:.2}x | {:.2}x |",
            ms(r),
            mib(rm),
            r.as_secs_f64() / o.as_secs_f64(),
            om as f64 / rm.max(1) as f64
        );
    } else {
        println!("| resvg | not found: `cargo install resvg@0.45.1` | | | |");
    }
    let v = median(v);
    println!(
        "| vello_cpu ({VELLO_THREADS} threads) | {:.0} | {:.0} | {:.2}x | {:.2}x |",
        ms(v),
        mib(vm),
        v.as_secs_f64() / o.as_secs_f64(),
        om as f64 / vm.max(1) as f64
    );
}
