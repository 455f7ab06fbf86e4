//! A [`Scene`] written back as scene-file TOML: what `split`, `offset` and `fit` write. Every
//! number is the shortest decimal that reads back as the same f32 (ryu), so
//! `Scene::parse(&scene.to_toml())` gives the scene back exactly (tested on every example).
//! Keys that hold their default are left out.

use super::*;
use crate::geometry::sampling::SampleCount;
use std::fmt::Write as _;

/// The shortest decimal that reads back as `v` (finite; `1e30`, not 31 digits: TOML's
/// integers stop at 2^63).
fn num(v: f32) -> String {
    ryu::Buffer::new().format_finite(v).to_string()
}

/// `[x, y]` when `z` is 0 and `w` is `default_w`, `[x, y, z]` when only `w` is, else all four.
fn vector(p: Vec4, default_w: f32) -> String {
    let comps: &[f32] = if p.w != default_w {
        &[p.x, p.y, p.z, p.w]
    } else if p.z != 0.0 {
        &[p.x, p.y, p.z]
    } else {
        &[p.x, p.y]
    };
    let parts: Vec<String> = comps.iter().map(|&c| num(c)).collect();
    format!("[{}]", parts.join(", "))
}

fn vectors(list: &[Vec4], default_w: f32) -> String {
    let parts: Vec<String> = list.iter().map(|&p| vector(p, default_w)).collect();
    if parts.len() <= 4 {
        return format!("[{}]", parts.join(", "));
    }
    let mut s = String::from("[\n");
    for chunk in parts.chunks(4) {
        let _ = writeln!(s, "  {},", chunk.join(", "));
    }
    s + "]"
}

/// `#rrggbb`, or `#rrggbbaa` when not opaque: what [`parse_color`] reads back as `c` when `c`
/// came from a scene (components k / 255).
pub(crate) fn color_hex(c: Color) -> String {
    let b = c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    if b[3] == 255 {
        format!("#{:02x}{:02x}{:02x}", b[0], b[1], b[2])
    } else {
        format!("#{:02x}{:02x}{:02x}{:02x}", b[0], b[1], b[2], b[3])
    }
}

/// A path's segments as SVG path data: `M` at each subpath's start, then one `C` per
/// segment (each segment starts where the one before it ends; a path's own points do).
pub(crate) fn path_data(curve: &Curve) -> String {
    let p = curve.points();
    let starts = curve.subpaths();
    let mut d = String::new();
    for i in 0..p.len() / 4 {
        let seg = &p[4 * i..4 * i + 4];
        if starts.contains(&(i as u32)) {
            if !d.is_empty() {
                d.push(' ');
            }
            let _ = write!(d, "M {} {}", num(seg[0].x), num(seg[0].y));
        }
        let _ = write!(d, " C");
        for q in &seg[1..] {
            let _ = write!(d, " {} {}", num(q.x), num(q.y));
        }
    }
    d
}

fn samples(s: SampleCount, out: &mut String) {
    match s {
        SampleCount::Fixed(n) => {
            let _ = writeln!(out, "samples = {n}");
        }
        SampleCount::Auto { tolerance } => {
            let _ = writeln!(out, "samples = \"auto\"\ntolerance = {}", num(tolerance));
        }
    }
}

impl Scene {
    /// The scene as scene-file TOML, which [`Scene::parse`] reads back as this scene.
    ///
    /// ```
    /// let text = "[[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 5], [6, 5], [7, 1.5]]\n";
    /// let scene = vkcurves::Scene::parse(text, "a.toml")?;
    /// let written = scene.to_toml();
    /// assert!(written.contains("points = [[1.0, 1.0], [2.0, 5.0], [6.0, 5.0], [7.0, 1.5]]"));
    /// assert_eq!(vkcurves::Scene::parse(&written, "b.toml")?, scene);
    /// # Ok::<(), vkcurves::SceneError>(())
    /// ```
    pub fn to_toml(&self) -> String {
        let c = &self.canvas;
        let v = &c.view;
        let mut out = String::from("[canvas]\n");
        let _ = writeln!(out, "width = {}\nheight = {}", c.width, c.height);
        let _ = writeln!(out, "background = \"{}\"", color_hex(c.background));
        let _ = writeln!(
            out,
            "view = {{ left = {}, right = {}, bottom = {}, top = {}, near = {}, far = {} }}",
            num(v.left),
            num(v.right),
            num(v.bottom),
            num(v.top),
            num(v.near),
            num(v.far)
        );
        samples(c.samples, &mut out);
        let a = &self.animation;
        if *a != Animation::default() {
            out += "\n[animation]\n";
            for (key, value) in [("frames", a.frames), ("fps", a.fps)] {
                if let Some(n) = value {
                    let _ = writeln!(out, "{key} = {n}");
                }
            }
            for (key, value) in [
                ("construction", a.construction),
                ("constant_speed", a.constant_speed),
                ("ghost", a.ghost),
            ] {
                if let Some(b) = value {
                    let _ = writeln!(out, "{key} = {b}");
                }
            }
        }
        for sc in &self.curves {
            out += "\n[[curve]]\n";
            out += &sc.to_toml(c.samples);
        }
        out
    }
}

impl SceneCurve {
    /// The keys of this curve's `[[curve]]` table; `samples` only where it differs from the
    /// canvas's `canvas_samples`.
    fn to_toml(&self, canvas_samples: SampleCount) -> String {
        let curve = &self.curve;
        let kind = curve.kind();
        let mut out = format!("kind = \"{}\"\n", kind.name());
        match kind.facts().extra {
            Extra::PathData => {
                let _ = writeln!(out, "d = \"{}\"", path_data(curve));
            }
            extra => {
                let _ = writeln!(out, "points = {}", vectors(curve.points(), 1.0));
                if extra == Extra::Velocities {
                    let _ = writeln!(out, "velocities = {}", vectors(curve.velocities(), 0.0));
                }
                if extra == Extra::Alpha && curve.alpha() != 0.0 {
                    let _ = writeln!(out, "alpha = {}", num(curve.alpha()));
                }
            }
        }
        if self.stroked {
            let _ = writeln!(out, "color = \"{}\"", color_hex(self.color));
        } else {
            out += "color = \"none\"\n";
        }
        if let Some(f) = &self.fill {
            let _ = writeln!(out, "fill = \"{}\"", color_hex(f.color));
            if f.rule != FillRule::NonZero {
                let _ = writeln!(out, "fill_rule = \"{}\"", f.rule.name());
            }
        }
        match &self.profile {
            None => {
                let _ = writeln!(out, "width = {}", num(self.width));
            }
            Some(p) => {
                let list: Vec<String> = match &p.stops {
                    WidthStops::Welds(w) => w.iter().map(|&v| num(v)).collect(),
                    WidthStops::Stops(s) => s
                        .iter()
                        .map(|&[a, w]| format!("[{}, {}]", num(a), num(w)))
                        .collect(),
                };
                let _ = writeln!(out, "width = [{}]", list.join(", "));
                if p.interp != WidthInterp::Linear {
                    let _ = writeln!(out, "width_interp = \"{}\"", p.interp.name());
                }
            }
        }
        if self.samples != canvas_samples {
            samples(self.samples, &mut out);
        }
        if self.show_control {
            out += "show_control = true\n";
        }
        if self.param == Param::ArcLength {
            out += "param = \"arclength\"\n";
        }
        if !self.dash.is_empty() {
            let parts: Vec<String> = self.dash.iter().map(|&d| num(d)).collect();
            let _ = writeln!(out, "dash = [{}]", parts.join(", "));
        }
        if self.dash_offset != 0.0 {
            let _ = writeln!(out, "dash_offset = {}", num(self.dash_offset));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every example scene and golden case written and read back is the same scene: the
    /// reference is the parser, which reads the original file.
    #[test]
    fn every_example_round_trips() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut n = 0;
        for dir in ["scenes", "scenes/bench", "tests/golden"] {
            for entry in std::fs::read_dir(root.join(dir)).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().map_or(true, |e| e != "toml") {
                    continue;
                }
                let Ok(scene) = Scene::load(&path) else {
                    continue; // a [test]-only case
                };
                let text = scene.to_toml();
                let back = Scene::parse(&text, "written.toml")
                    .unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
                assert_eq!(back, scene, "{}", path.display());
                n += 1;
            }
        }
        assert!(n > 20, "{n} scenes");
    }

    /// Values a scene file rarely spells: 3D and homogeneous points, a velocity with w,
    /// huge and tiny numbers, a translucent color, per-curve samples, dashes, subpaths.
    #[test]
    fn unusual_values_round_trip() {
        let text = r##"
[canvas]
width = 31
height = 17
background = "#10203040"
view = { left = -1e30, right = 3e30, bottom = 1e-30, top = 2e-30, near = -5, far = 0.25 }
samples = 12
[animation]
fps = 12
ghost = false
[[curve]]
kind = "hermite"
points = [[1, 2, 3], [4, 5, 6, 2]]
velocities = [[1, 0, 0, 0.5], [0, 1e-7]]
color = "#ff000080"
samples = "auto"
tolerance = 0.3
[[curve]]
kind = "path"
d = "M 0 0 L 1 1 Q 2 0 3 1 M 5 5 C 6 6 7 7 8 5 Z"
dash = [4, 2, 1]
dash_offset = -3.5
param = "arclength"
[[curve]]
kind = "catmull-rom"
points = [[0, 0], [1, 1], [2, 0]]
alpha = 0.5
show_control = true
"##;
        let scene = Scene::parse(text, "u.toml").unwrap();
        let back = Scene::parse(&scene.to_toml(), "w.toml").unwrap();
        assert_eq!(back, scene);
        // The negative control: a changed number is seen by the comparison.
        let changed = Scene::parse(&scene.to_toml().replace("0.3", "0.31"), "w.toml").unwrap();
        assert_ne!(changed, scene);
    }
}
