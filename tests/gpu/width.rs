//! Variable-width strokes (issue 19) against independent references: tiny-skia filling the
//! exact union of tapered capsules (discs and their tangent quads, in f64, along densely
//! sampled curves with the profile measured along their f64 polyline), an 8x-supersampled
//! render, degenerate shapes and translucent seams.

use crate::common::gpu;
use crate::render::{assert_matches_tiny_skia, mismatches};
use glam::DVec2;
use image::RgbaImage;
use vkcurves::cpu::curve::CurveF64;
use vkcurves::width::{WidthInterp, WidthProfile, WidthStops};
use vkcurves::{EvalStage, RenderOptions, Scene};

/// xorshift64: seeded, so a failure reproduces.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A CCW circle of 8 cubic arcs (tiny-skia's own circle has its own orientation, and every
/// piece of the union must wind the same way for the nonzero rule to fill it once).
fn circle(pb: &mut tiny_skia::PathBuilder, c: DVec2, r: f64) {
    let k = 4.0 / 3.0 * (std::f64::consts::PI / 16.0).tan();
    let at = |a: f64| DVec2::new(a.cos(), a.sin());
    let step = std::f64::consts::PI / 4.0;
    let p0 = c + at(0.0) * r;
    pb.move_to(p0.x as f32, p0.y as f32);
    for i in 0..8 {
        let (a0, a1) = (step * f64::from(i), step * f64::from(i + 1));
        let (u0, u1) = (at(a0), at(a1));
        let c1 = c + (u0 + DVec2::new(-u0.y, u0.x) * k) * r;
        let c2 = c + (u1 - DVec2::new(-u1.y, u1.x) * k) * r;
        let p = c + u1 * r;
        pb.cubic_to(
            c1.x as f32,
            c1.y as f32,
            c2.x as f32,
            c2.y as f32,
            p.x as f32,
            p.y as f32,
        );
    }
    pb.close();
}

/// The outline of the convex hull of the discs (a, ra) and (b, rb) between them: the quad of
/// the four points where the two outer tangent lines touch the discs (the discs themselves
/// are added apart), CCW; None when one disc holds the other.
fn tangent_quad(a: DVec2, ra: f64, b: DVec2, rb: f64) -> Option<[DVec2; 4]> {
    let d = b - a;
    let len = d.length();
    if len <= (ra - rb).abs() || len == 0.0 {
        return None;
    }
    let u = d / len;
    let n = DVec2::new(-u.y, u.x);
    let sn = (ra - rb) / len;
    let cs = (1.0 - sn * sn).sqrt();
    let m1 = u * sn + n * cs;
    let m2 = u * sn - n * cs;
    let q = [a + m2 * ra, b + m2 * rb, b + m1 * rb, a + m1 * ra];
    let area: f64 = (0..4).map(|i| q[i].perp_dot(q[(i + 1) % 4])).sum();
    Some(if area < 0.0 {
        [q[3], q[2], q[1], q[0]]
    } else {
        q
    })
}

/// The profile's width at `s` as the test reads it: linear stops interpolated here; smooth
/// through the library's Fritsch-Carlson (tested on its own against its properties).
fn width_at(p: &WidthProfile, weld_s: &[f64], s: f64) -> f64 {
    let stops: Vec<(f64, f64)> = match &p.stops {
        WidthStops::Welds(w) => weld_s
            .iter()
            .zip(w)
            .map(|(&a, &v)| (a, f64::from(v)))
            .collect(),
        WidthStops::Stops(v) => v
            .iter()
            .map(|&[a, w]| (f64::from(a), f64::from(w)))
            .collect(),
    };
    if p.interp == WidthInterp::Smooth {
        return p.resolve(weld_s).at(s);
    }
    if s <= stops[0].0 {
        return stops[0].1;
    }
    for w in stops.windows(2) {
        if s <= w[1].0 {
            let u = (s - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + (w[1].1 - w[0].1) * u;
        }
    }
    stops.last().unwrap().1
}

/// A point of a Bezier segment (homogeneous control points) by de Casteljau, in f64.
fn bezier_at(p: &[glam::DVec4], u: f64) -> glam::DVec4 {
    let mut q = p.to_vec();
    for level in (1..q.len()).rev() {
        for i in 0..level {
            q[i] = q[i] * (1.0 - u) + q[i + 1] * u;
        }
    }
    q[0]
}

/// tiny-skia filling, per curve, the union of the tapered capsules between dense f64
/// samples (about 0.1 px apart; black on white) of its Bezier segments, split at its
/// subpaths, up to the global parameter `t_max`, and only along its dashes (laid along each
/// subpath's length, as SVG does); the profile read at `s + shift` (s the fraction of the
/// whole curve's length) and its widths times `scale`.
fn reference(s: &Scene, shift: f64, scale: f64, t_max: f64) -> RgbaImage {
    let (w, h) = (s.canvas.width, s.canvas.height);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    let v = &s.canvas.view;
    let px = |p: glam::DVec4| {
        DVec2::new(
            (p.x / p.w - f64::from(v.left)) / f64::from(v.right - v.left) * f64::from(w),
            (f64::from(v.top) - p.y / p.w) / f64::from(v.top - v.bottom) * f64::from(h),
        )
    };
    for c in &s.curves {
        let segments = CurveF64::new(&c.curve).bezier_segments();
        let k = segments.len();
        // Per subpath: its samples (point, length along the whole curve, global t).
        let mut runs: Vec<Vec<(DVec2, f64, f64)>> = Vec::new();
        let mut seg_start_len = Vec::new();
        let mut total = 0.0;
        for (j, (_, p)) in segments.iter().enumerate() {
            if j == 0 || c.curve.subpaths().contains(&(j as u32)) {
                runs.push(Vec::new());
            }
            seg_start_len.push(total);
            let run = runs.last_mut().unwrap();
            let rough = (px(p[p.len() - 1]) - px(p[0])).length()
                + p.windows(2)
                    .map(|q| (px(q[1]) - px(q[0])).length())
                    .sum::<f64>();
            let n = ((rough * 10.0) as usize).max(50);
            for i in 0..=n {
                if i == 0 && !run.is_empty() {
                    continue;
                }
                let u = i as f64 / n as f64;
                let q = px(bezier_at(p, u));
                if let Some(&(last, _, _)) = run.last() {
                    total += (q - last).length();
                }
                run.push((q, total, (j as f64 + u) / k as f64));
            }
        }
        seg_start_len.push(total);
        let profile = c.profile.as_ref().expect("a profile");
        let weld_s: Vec<f64> = if vkcurves::width::weld_count(&c.curve) == k + 1 {
            seg_start_len.iter().map(|l| l / total).collect()
        } else {
            vec![0.0, 1.0]
        };
        let radius =
            |l: f64| width_at(profile, &weld_s, (l / total + shift).clamp(0.0, 1.0)) * scale / 2.0;
        let period: f64 = c.dash.iter().map(|&d| f64::from(d)).sum();
        let mut pb = tiny_skia::PathBuilder::new();
        for run in &runs {
            let start = run[0].1;
            // Whether arc length l (along the whole curve) falls in a dash.
            let on = |l: f64| {
                if c.dash.is_empty() {
                    return true;
                }
                let mut at = (l - start + f64::from(c.dash_offset)).rem_euclid(period);
                for (i, &d) in c.dash.iter().enumerate() {
                    if at < f64::from(d) {
                        return i % 2 == 0;
                    }
                    at -= f64::from(d);
                }
                false
            };
            for i in 0..run.len() {
                let (p, l, t) = run[i];
                if t > t_max || !on(l) {
                    continue;
                }
                let r = radius(l);
                if r > 0.0 {
                    circle(&mut pb, p, r);
                }
                if let Some(&(q, lq, tq)) = run.get(i + 1) {
                    if tq <= t_max && on(lq) && on((l + lq) / 2.0) {
                        if let Some(quad) = tangent_quad(p, r, q, radius(lq)) {
                            pb.move_to(quad[0].x as f32, quad[0].y as f32);
                            for p in &quad[1..] {
                                pb.line_to(p.x as f32, p.y as f32);
                            }
                            pb.close();
                        }
                    }
                }
            }
        }
        let Some(path) = pb.finish() else { continue };
        let mut paint = tiny_skia::Paint::default();
        paint.set_color_rgba8(0, 0, 0, 255);
        paint.anti_alias = true;
        pixmap.fill_path(
            &path,
            &paint,
            tiny_skia::FillRule::Winding,
            tiny_skia::Transform::identity(),
            None,
        );
    }
    RgbaImage::from_raw(w, h, pixmap.data().to_vec()).unwrap()
}

/// Seeded random curves (cubic, hermite, catmull-rom, quadratic) with random profiles: stops
/// or per-weld widths, linear or smooth, up to 56 px (so that 1.1 times as wide is more than 1 px off), some ending in 0.
fn random_scene(seed: u64) -> String {
    let mut rng = Rng(seed);
    let mut out = String::from(
        "[canvas]\nwidth = 320\nheight = 240\nview = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }\n",
    );
    let pt = |rng: &mut Rng| format!("[{:.3}, {:.3}]", rng.range(0.8, 7.2), rng.range(0.8, 5.2));
    for i in 0..4 {
        let (kind, pts, welds) = match i % 4 {
            0 => ("cubic", 4, 2),
            1 => ("hermite", 3, 3),
            2 => ("catmull-rom", 5, 5),
            _ => ("quadratic", 3, 2),
        };
        let points: Vec<String> = (0..pts).map(|_| pt(&mut rng)).collect();
        out += &format!(
            "\n[[curve]]\nkind = \"{kind}\"\npoints = [{}]\n",
            points.join(", ")
        );
        if kind == "hermite" {
            let v: Vec<String> = (0..pts)
                .map(|_| format!("[{:.3}, {:.3}]", rng.range(-6.0, 6.0), rng.range(-6.0, 6.0)))
                .collect();
            out += &format!("velocities = [{}]\n", v.join(", "));
        }
        let wmax = if i % 2 == 0 { 56.0 } else { 14.0 };
        let w = |rng: &mut Rng, end: bool| {
            if end && rng.next() < 0.3 {
                0.0
            } else {
                rng.range(0.6, wmax)
            }
        };
        if rng.next() < 0.5 {
            let list: Vec<String> = (0..welds)
                .map(|j| format!("{:.3}", w(&mut rng, j == 0 || j + 1 == welds)))
                .collect();
            out += &format!("width = [{}]\n", list.join(", "));
        } else {
            let m = 2 + (rng.next() * 4.0) as usize;
            let mut s: Vec<f64> = (0..m).map(|_| rng.next()).collect();
            s.sort_by(f64::total_cmp);
            s[0] = 0.0;
            s[m - 1] = 1.0;
            let list: Vec<String> = s
                .iter()
                .enumerate()
                .map(|(j, a)| format!("[{a:.3}, {:.3}]", w(&mut rng, j == 0 || j + 1 == m)))
                .collect();
            out += &format!("width = [{}]\n", list.join(", "));
        }
        if rng.next() < 0.5 {
            out += "width_interp = \"smooth\"\n";
        }
    }
    out
}

/// Random variable-width curves cover tiny-skia's exact union of tapered capsules within
/// 1 px both ways on the tile rasterizer, the quads at MSAA 4 and the vertex stage; the
/// profile read 0.05 further along the arc length, or 1.1 times as wide, does not (negative
/// controls, on the default path).
#[test]
fn variable_widths_match_tiny_skia_outlines() {
    let g = gpu();
    for seed in [
        0x9e37_79b9_7f4a_7c15,
        0x2545_f491_4f6c_dd1d,
        0xd1b5_4a32_d192_ed03,
    ] {
        let text = random_scene(seed);
        let s = Scene::parse(&text, "random.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        let what = format!("profiles-{seed:x}");
        assert_matches_tiny_skia(&g, &what, &s, &reference(&s, 0.0, 1.0, 1.0), 2000);
        let img = g.renderer.render(&s, &RenderOptions::default()).unwrap();
        let shifted = mismatches(&img, &reference(&s, 0.05, 1.0, 1.0));
        let scaled = mismatches(&img, &reference(&s, 0.0, 1.1, 1.0));
        println!("{what}: shifted {shifted:?}, scaled {scaled:?}");
        assert!(
            shifted.0 + shifted.1 > 0,
            "{what}: a shifted profile must not match"
        );
        assert!(
            scaled.1 > 0,
            "{what}: a profile 1.1 times as wide must not match"
        );
    }
}

/// The largest channel difference between `img` and `big` box-filtered down by `k`.
fn supersampled_difference(img: &RgbaImage, big: &RgbaImage, k: u32) -> u8 {
    let mut worst = 0;
    let mut at = (0, 0);
    for y in 0..img.height() {
        for x in 0..img.width() {
            let mut sum = [0u32; 4];
            for dy in 0..k {
                for dx in 0..k {
                    let p = big.get_pixel(x * k + dx, y * k + dy).0;
                    for c in 0..4 {
                        sum[c] += u32::from(p[c]);
                    }
                }
            }
            let p = img.get_pixel(x, y).0;
            for c in 0..4 {
                let avg = (sum[c] as f64 / f64::from(k * k)).round() as i32;
                let d = (avg - i32::from(p[c])).unsigned_abs() as u8;
                if d > worst {
                    worst = d;
                    at = (x, y);
                }
            }
        }
    }
    println!("worst {worst} at {at:?}");
    worst
}

/// At the default settings scenes/brush.toml's variable-width render is within 24/255 of the
/// same scene rendered 8x larger and box-filtered (the issue's bound); the scene with every
/// curve at its widest constant width is measured the same way for comparison. (Random
/// curves with tight turns measure more, constant widths too: there the difference is the
/// polyline's facets at 1x, not the width.) Negative control: the 8x render of
/// the profile 1.1 times as wide is farther.
#[test]
fn variable_widths_match_an_8x_supersampled_render() {
    let g = gpu();
    let s = Scene::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/brush.toml"
    )))
    .unwrap();
    let big_options = RenderOptions {
        scale: 8.0,
        ..RenderOptions::default()
    };
    let img = g.renderer.render(&s, &RenderOptions::default()).unwrap();
    let big = g.renderer.render(&s, &big_options).unwrap();
    let d = supersampled_difference(&img, &big, 8);
    let mut constant = s.clone();
    for c in &mut constant.curves {
        c.profile = None;
    }
    let dc = supersampled_difference(
        &g.renderer
            .render(&constant, &RenderOptions::default())
            .unwrap(),
        &g.renderer.render(&constant, &big_options).unwrap(),
        8,
    );
    let mut wider = s.clone();
    for c in &mut wider.curves {
        if let Some(p) = &mut c.profile {
            match &mut p.stops {
                WidthStops::Welds(w) => w.iter_mut().for_each(|v| *v *= 1.1),
                WidthStops::Stops(st) => st.iter_mut().for_each(|v| v[1] *= 1.1),
            }
        }
    }
    let dw = supersampled_difference(&img, &g.renderer.render(&wider, &big_options).unwrap(), 8);
    println!("8x supersampled: profile {d}/255, constant width {dc}/255, wider profile {dw}/255");
    assert!(d <= 24, "{d}");
    assert!(dw > 24, "the negative control must fail: {dw}");
}

/// Issue 32 item 12: a Catmull-Rom with per-weld widths `[4, 4, 24, 2]` (here the all-kinds
/// one), smooth and linear, within issue 19's 24/255 of its 8x supersampled render (11/255
/// measured). The issue's own scene, 28 to 36/255, is not known: this one measures 11/255
/// with midpoint-only refinement too, so it guards the bound rather than reproducing the
/// report. Negative control: the 8x render of the profile 1.1 times as wide is farther.
#[test]
fn a_steep_profile_at_a_bend_matches_an_8x_supersampled_render() {
    let g = gpu();
    let mut s = Scene::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/all-kinds.toml"
    )))
    .unwrap();
    s.curves
        .retain(|c| c.curve.kind() == vkcurves::CurveKind::CatmullRom);
    assert_eq!(s.curves.len(), 1);
    let big_options = RenderOptions {
        scale: 8.0,
        ..RenderOptions::default()
    };
    for interp in [WidthInterp::Smooth, WidthInterp::Linear] {
        let with = |widths: Vec<f32>| {
            let mut t = s.clone();
            t.curves[0].profile = Some(WidthProfile {
                stops: WidthStops::Welds(widths),
                interp,
            });
            t.curves[0].width = 24.0;
            t
        };
        let profiled = with(vec![4.0, 4.0, 24.0, 2.0]);
        let img = g
            .renderer
            .render(&profiled, &RenderOptions::default())
            .unwrap();
        let big = g.renderer.render(&profiled, &big_options).unwrap();
        let d = supersampled_difference(&img, &big, 8);
        let wider = with(vec![4.4, 4.4, 26.4, 2.2]);
        let dw =
            supersampled_difference(&img, &g.renderer.render(&wider, &big_options).unwrap(), 8);
        println!("{interp:?} [4, 4, 24, 2]: 8x supersampled {d}/255, 1.1x wider {dw}/255");
        assert!(d <= 24, "{interp:?}: {d}");
        assert!(dw > 24, "{interp:?}: the negative control must fail: {dw}");
    }
}

/// Degenerate profiles and shapes: a disc swallowing the next (a widening far faster than
/// the curve's length), a zero-width end, stops at s = 0 and 1 only, a profile on a cusp, a
/// curve of no length: every path draws them without NaN (no validation message: the shared
/// context fails on any), with ink where the wide end is and no hole in it.
#[test]
fn degenerate_profiles_draw_without_holes() {
    let g = gpu();
    let text = r##"
[canvas]
width = 200
height = 120
view = { left = 0.0, right = 10.0, bottom = 0.0, top = 6.0 }

[[curve]]
kind = "line"                  # the first disc holds every later one
points = [[1.5, 3], [1.9, 3]]
width = [[0, 60], [1, 1]]

[[curve]]
kind = "cubic"                 # a cusp at t = 1/2, thin-thick-thin through it
points = [[4, 1], [7, 5], [4, 5], [7, 1]]
width = [[0, 0], [0.5, 14], [1, 0]]
width_interp = "smooth"

[[curve]]
kind = "line"                  # no length at all
points = [[8.5, 1], [8.5, 1]]
width = [10, 0]

[[curve]]
kind = "quadratic"
points = [[7.5, 4], [8.5, 5.8], [9.5, 4]]
width = [[0, 6], [1, 2]]
"##;
    let s = Scene::parse(text, "degenerate.toml").unwrap();
    for (msaa, eval_stage) in [
        (1, EvalStage::Compute),
        (4, EvalStage::Compute),
        (4, EvalStage::Vertex),
        (1, EvalStage::Vertex),
    ] {
        let o = RenderOptions {
            msaa,
            eval_stage,
            ..RenderOptions::default()
        };
        let img = g.renderer.render(&s, &o).unwrap();
        let ink = |x: u32, y: u32| 255 - img.get_pixel(x, y).0[0];
        // The 60 px disc around (1.5, 3) world = (30, 60) px: solid within 28 px of it.
        for (dx, dy) in [(0i32, 0i32), (25, 0), (-25, 0), (0, 25), (0, -25), (18, 18)] {
            let (x, y) = ((30 + dx) as u32, (60 + dy) as u32);
            assert_eq!(ink(x, y), 255, "{msaa} {eval_stage:?}: hole at ({x}, {y})");
        }
        // The cusp's curve is inked at its widest point (t = 1/2: world (5.5, 4.25)).
        assert!(
            ink(110, 35) > 200,
            "{msaa} {eval_stage:?}: {}",
            ink(110, 35)
        );
        // A zero-length line with a 10 px end is a 10 px dot (the larger disc).
        assert!(ink(170, 100) > 200, "{msaa} {eval_stage:?}");
        assert!(ink(178, 100) < 30, "{msaa} {eval_stage:?}");
    }
}

/// A translucent variable stroke is composited once: along a Catmull-Rom with per-weld
/// widths drawn at alpha 1/2 over white, no pixel is darker than one coat (no seams where
/// its tapered capsules overlap), on the tile rasterizer and at MSAA 4 on both stages; the
/// negative control, its capsules drawn as separate curves (two-sample pieces), is darker
/// where they overlap.
#[test]
fn translucent_profiles_have_no_seams() {
    let head = "[canvas]\nwidth = 240\nheight = 120\nview = { left = 0.0, right = 8.0, bottom = 0.0, top = 4.0 }\n";
    let curve = "[[curve]]\nkind = \"catmull-rom\"\npoints = [[0.5, 1], [2.5, 3], [4, 1], [6, 3], [7.5, 1.5]]\nalpha = 0.5\ncolor = \"#00000080\"\nwidth = [2, 20, 6, 24, 3]\nwidth_interp = \"smooth\"\n";
    let s = Scene::parse(&format!("{head}{curve}"), "t.toml").unwrap();
    let g = gpu();
    // One coat of 50% black over white: 127 or 128.
    let darkest = |img: &RgbaImage| img.pixels().map(|p| p.0[0]).min().unwrap();
    for o in crate::common::three_paths() {
        let (msaa, eval_stage) = (o.msaa, o.eval_stage);
        let img = g.renderer.render(&s, &o).unwrap();
        let d = darkest(&img);
        assert!(
            (126..=128).contains(&d),
            "{msaa} {eval_stage:?}: darkest {d}"
        );
    }
    // Negative control: the same union as separate two-sample pieces, each composited.
    let mut pieces = String::from(head);
    let p = [[0.5, 1.0], [2.5, 3.0], [4.0, 1.0]];
    let wdt = [2.0, 20.0, 6.0];
    for i in 0..2 {
        pieces += &format!(
            "[[curve]]\nkind = \"line\"\npoints = [[{}, {}], [{}, {}]]\ncolor = \"#00000080\"\nwidth = [{}, {}]\n",
            p[i][0], p[i][1], p[i + 1][0], p[i + 1][1], wdt[i], wdt[i + 1]
        );
    }
    let img = g
        .renderer
        .render(
            &Scene::parse(&pieces, "p.toml").unwrap(),
            &RenderOptions::default(),
        )
        .unwrap();
    assert!(darkest(&img) < 100, "overlapping pieces: {}", darkest(&img));
}

const PIECES: &str = r##"
[canvas]
width = 320
height = 240
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }

[[curve]]
kind = "hermite"
points = [[0.8, 4.5], [4, 3.5], [7.2, 5]]
velocities = [[4, -3], [6, 0], [4, 3]]
width = [4, 30, 2]
dash = [40, 14]
dash_offset = 6

[[curve]]
kind = "path"                  # two subpaths: s runs along both, the gap not counted
d = "M 40 200 C 80 140 120 260 160 200 M 190 200 C 230 140 270 260 300 180"
width = [[0, 2], [0.5, 26], [1, 6]]
width_interp = "smooth"
"##;

/// A dashed profile (each dash takes its range's widths, round caps at their local radius)
/// and a path's subpaths (s along the whole path) cover tiny-skia's union within 1 px both
/// ways on all three paths; the same pattern 8 px further along fails (negative control).
#[test]
fn dashes_and_subpaths_keep_their_profile() {
    let g = gpu();
    let s = Scene::parse(PIECES, "pieces.toml").unwrap();
    assert_matches_tiny_skia(
        &g,
        "profile-pieces",
        &s,
        &reference(&s, 0.0, 1.0, 1.0),
        3000,
    );
    let img = g.renderer.render(&s, &RenderOptions::default()).unwrap();
    let mut moved = s.clone();
    moved.curves[0].dash_offset += 8.0;
    let m = mismatches(&img, &reference(&moved, 0.0, 1.0, 1.0));
    assert!(
        m.0 > 0 && m.1 > 0,
        "dashes 8 px further must not match: {m:?}"
    );
}

/// `--at` (an animation frame) traces part of each curve with the widths it has there: the
/// frame at t = 0.6 covers the reference's union up to t = 0.6 (the marker's disc masked);
/// the whole curve's union does not. (`--scale`: the 8x supersampled test renders at 8.)
#[test]
fn a_traced_frame_keeps_its_widths() {
    let g = gpu();
    let s = Scene::parse(PIECES, "pieces.toml").unwrap();
    let mut one = s.clone();
    one.curves.truncate(1);
    one.curves[0].dash.clear();
    let t = 0.6f32;
    let frame = vkcurves::animate::frame_at(&one, t, vkcurves::animate::FrameStyle::default());
    assert_eq!(frame.t, vec![t]);
    let img = g
        .renderer
        .render_frame(&one, &RenderOptions::default(), &frame)
        .unwrap();
    // The marker: a disc at P(t); mask 12 px around it in both images.
    let p = vkcurves::cpu::curve::evaluate(&one.curves[0].curve, t).p;
    let (mx, my) = (f64::from(p.x) * 40.0, (6.0 - f64::from(p.y)) * 40.0);
    let mask = |mut im: RgbaImage| {
        for (x, y, q) in im.enumerate_pixels_mut() {
            if (f64::from(x) + 0.5 - mx).hypot(f64::from(y) + 0.5 - my) < 12.0 {
                q.0 = [255, 255, 255, 255];
            }
        }
        im
    };
    let ours = mask(img);
    let m = mismatches(&ours, &mask(reference(&one, 0.0, 1.0, f64::from(t))));
    println!("frame at t = {t}: {m:?}");
    assert_eq!((m.0, m.1), (0, 0), "{m:?}");
    let whole = mismatches(&ours, &mask(reference(&one, 0.0, 1.0, 1.0)));
    assert!(whole.1 > 0, "{whole:?}");
}
