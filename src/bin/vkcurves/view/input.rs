//! Keys to actions, and control points to pixels and back (hit tests and drags).

use glam::Vec4;
use vkcurves::{Curve, CurveKind, Scene, View};
use winit::keyboard::{Key, ModifiersState, NamedKey};

/// How close (in window pixels) the cursor must be to a point to grab it.
pub(crate) const HIT_RADIUS: f64 = 8.0;

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Action {
    /// Move t by this many 1/60 steps.
    Step(i32),
    Home,
    End,
    Play,
    Construction,
    Ghost,
    ControlPolygon,
    ConstantSpeed,
    Help,
    Screenshot,
    Undo,
    Redo,
    Save,
    /// Back to the scene's own view (after a pan or zoom).
    ResetView,
    Quit,
}

/// The action of a pressed key, if any.
pub(crate) fn action(key: &Key, mods: ModifiersState) -> Option<Action> {
    let ctrl = mods.control_key();
    match key {
        Key::Named(NamedKey::ArrowRight | NamedKey::ArrowUp) => Some(Action::Step(1)),
        Key::Named(NamedKey::ArrowLeft | NamedKey::ArrowDown) => Some(Action::Step(-1)),
        Key::Named(NamedKey::Home) => Some(Action::Home),
        Key::Named(NamedKey::End) => Some(Action::End),
        Key::Named(NamedKey::Space) => Some(Action::Play),
        Key::Named(NamedKey::Escape) => Some(Action::Quit),
        Key::Character(c) => {
            let c = c.to_lowercase();
            match (c.as_str(), ctrl) {
                ("z", true) if mods.shift_key() => Some(Action::Redo),
                ("z", true) => Some(Action::Undo),
                ("s", true) => Some(Action::Save),
                (_, true) => None,
                ("c", _) => Some(Action::Construction),
                ("g", _) => Some(Action::Ghost),
                ("k", _) => Some(Action::ControlPolygon),
                ("s", _) => Some(Action::ConstantSpeed),
                ("?" | "h", _) => Some(Action::Help),
                ("p", _) => Some(Action::Screenshot),
                ("q", _) => Some(Action::Quit),
                ("0", _) => Some(Action::ResetView),
                _ => None,
            }
        }
        _ => None,
    }
}

/// The image's size for a scene at `scale` (as `render` computes it).
pub(crate) fn image_size(scene: &Scene, scale: f32) -> (u32, u32) {
    let side = |n: u32| (f64::from(n) * f64::from(scale)).round().max(1.0) as u32;
    (side(scene.canvas.width), side(scene.canvas.height))
}

/// The view's (left, right, bottom, top) in f64.
fn edges(v: &View) -> (f64, f64, f64, f64) {
    (
        f64::from(v.left),
        f64::from(v.right),
        f64::from(v.bottom),
        f64::from(v.top),
    )
}

/// A world point (x, y) to image pixels (y down), by `view`.
pub(crate) fn to_pixels(view: &View, size: (u32, u32), x: f64, y: f64) -> (f64, f64) {
    let (l, r, b, t) = edges(view);
    (
        (x - l) / (r - l) * f64::from(size.0),
        (t - y) / (t - b) * f64::from(size.1),
    )
}

/// Image pixels to world (x, y): the inverse of [`to_pixels`].
pub(crate) fn to_world(view: &View, size: (u32, u32), px: f64, py: f64) -> (f64, f64) {
    let (l, r, b, t) = edges(view);
    (
        l + px / f64::from(size.0) * (r - l),
        t - py / f64::from(size.1) * (t - b),
    )
}

/// World units per image pixel in x and y.
pub(crate) fn world_per_px(view: &View, size: (u32, u32)) -> (f64, f64) {
    let (l, r, b, t) = edges(view);
    ((r - l) / f64::from(size.0), (t - b) / f64::from(size.1))
}

/// `view` dragged by (dx, dy) window pixels: the picture follows the cursor, so the view
/// moves the other way (y up in the world, down on screen). Each edge is `edge -+ d * world
/// per pixel`, computed in f64 and rounded to f32 once.
pub(crate) fn panned(view: &View, size: (u32, u32), dx: f64, dy: f64) -> View {
    let (l, r, b, t) = edges(view);
    let (sx, sy) = world_per_px(view, size);
    let (mx, my) = (dx * sx, dy * sy);
    View {
        left: (l - mx) as f32,
        right: (r - mx) as f32,
        bottom: (b + my) as f32,
        top: (t + my) as f32,
        ..*view
    }
}

/// `view` zoomed by `factor` (> 1 zooms in) about the pixel (px, py), which keeps its world
/// point; None where the view would become too small or too large for f32.
pub(crate) fn zoomed(view: &View, size: (u32, u32), px: f64, py: f64, factor: f64) -> Option<View> {
    let (l, r, b, t) = edges(view);
    let (cx, cy) = to_world(view, size, px, py);
    let k = 1.0 / factor;
    let out = View {
        left: (cx + (l - cx) * k) as f32,
        right: (cx + (r - cx) * k) as f32,
        bottom: (cy + (b - cy) * k) as f32,
        top: (cy + (t - cy) * k) as f32,
        ..*view
    };
    let (w, h) = (
        f64::from(out.right - out.left).abs(),
        f64::from(out.top - out.bottom).abs(),
    );
    let scale = (f64::from(out.left).abs() + f64::from(out.right).abs())
        .max(f64::from(out.bottom).abs() + f64::from(out.top).abs())
        .max(1e-30);
    // Keep a pixel at least ~1000 f32 ulps wide, and the edges finite.
    let fine = w / f64::from(size.0) > scale * 1e-4 && h / f64::from(size.1) > scale * 1e-4;
    (fine && w.is_finite() && h.is_finite() && w < 1e30 && h < 1e30).then_some(out)
}

/// Which marker of a point: the point itself, or a hermite weld's handle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    /// The point (control point, weld or end point).
    Point,
    /// The outgoing handle `P + V/3` of a hermite weld.
    Out,
    /// The incoming handle `P - V/3` of a hermite weld.
    In,
}

/// A control point or handle: curve index, point index within `curve.points()` (a handle's
/// weld), and which marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Hit {
    pub(crate) curve: usize,
    pub(crate) point: usize,
    pub(crate) part: Part,
}

#[cfg(test)]
impl Hit {
    pub(crate) fn point(curve: usize, point: usize) -> Hit {
        Hit {
            curve,
            point,
            part: Part::Point,
        }
    }
}

impl std::fmt::Display for Hit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (c, i) = (self.curve, self.point);
        match self.part {
            Part::Point => write!(f, "point {c}:{i}"),
            Part::Out => write!(f, "handle {c}:{i} out (P + V/3)"),
            Part::In => write!(f, "handle {c}:{i} in (P - V/3)"),
        }
    }
}

/// Whether a curve's points can be dragged (a path's come from its `d` string).
fn draggable(kind: CurveKind) -> bool {
    kind != CurveKind::Path
}

/// The side of a handle: +1 out, -1 in.
fn side(part: Part) -> f32 {
    match part {
        Part::In => -1.0,
        Part::Point | Part::Out => 1.0,
    }
}

/// A marker's homogeneous position: the point, or `P +- V/3` (the rings
/// [`Curve::control_polygon`] draws).
fn marker(curve: &Curve, point: usize, part: Part) -> Option<Vec4> {
    let p = *curve.points().get(point)?;
    if part == Part::Point {
        return Some(p);
    }
    let v = *curve.velocities().get(point)?;
    Some(p + v * (side(part) / 3.0))
}

/// The draggable markers of a curve: its points, and for a hermite spline each weld's
/// handles as drawn (no incoming handle at the first weld, no outgoing one at the last).
fn markers(curve: &Curve) -> Vec<(usize, Part)> {
    if !draggable(curve.kind()) {
        return Vec::new();
    }
    let n = curve.points().len();
    let mut out: Vec<(usize, Part)> = (0..n).map(|i| (i, Part::Point)).collect();
    if curve.kind() == CurveKind::Hermite {
        out.extend((0..n.saturating_sub(1)).map(|i| (i, Part::Out)));
        out.extend((1..n).map(|i| (i, Part::In)));
    }
    out
}

/// Where a hit marker is, in world (x, y).
pub(crate) fn position(scene: &Scene, hit: Hit) -> Option<(f64, f64)> {
    let p = marker(&scene.curves.get(hit.curve)?.curve, hit.point, hit.part)?;
    Some((f64::from(p.x / p.w), f64::from(p.y / p.w)))
}

/// The marker nearest the pixel (px, py) within [`HIT_RADIUS`]; later curves (drawn on
/// top) win ties.
pub(crate) fn hit_test(
    scene: &Scene,
    view: &View,
    size: (u32, u32),
    px: f64,
    py: f64,
) -> Option<Hit> {
    let mut best: Option<(f64, Hit)> = None;
    for (c, sc) in scene.curves.iter().enumerate() {
        for (i, part) in markers(&sc.curve) {
            let Some(p) = marker(&sc.curve, i, part) else {
                continue;
            };
            let (x, y) = to_pixels(view, size, f64::from(p.x / p.w), f64::from(p.y / p.w));
            let d = (x - px).hypot(y - py);
            if d <= HIT_RADIUS && best.map_or(true, |(b, _)| d <= b) {
                let hit = Hit {
                    curve: c,
                    point: i,
                    part,
                };
                best = Some((d, hit));
            }
        }
    }
    best.map(|(_, h)| h)
}

/// The hit curve with its marker moved to world (x, y), or None where the curve would not
/// be valid there. A point keeps z and w (a weighted point keeps its weight); a handle H
/// sets its weld's velocity: V = 3 (H - P) for the outgoing handle, 3 (P - H) for the
/// incoming one (in homogeneous form, with the handle's w = P.w +- V.w/3 kept).
pub(crate) fn moved_curve(scene: &Scene, hit: Hit, x: f64, y: f64) -> Option<Curve> {
    let old = &scene.curves.get(hit.curve)?.curve;
    let mut points = old.points().to_vec();
    let mut velocities = old.velocities().to_vec();
    match hit.part {
        Part::Point => {
            let p = points.get_mut(hit.point)?;
            let moved = Vec4::new(x as f32 * p.w, y as f32 * p.w, p.z, p.w);
            if moved == *p {
                return None;
            }
            *p = moved;
        }
        Part::Out | Part::In => {
            let p = *points.get(hit.point)?;
            let v = velocities.get_mut(hit.point)?;
            let s = f64::from(side(hit.part));
            let wh = f64::from(p.w) + s * f64::from(v.w) / 3.0;
            let new = |h: f64, p: f32| (3.0 * s * (h * wh - f64::from(p))) as f32;
            let moved = Vec4::new(new(x, p.x), new(y, p.y), v.z, v.w);
            if moved == *v {
                return None;
            }
            *v = moved;
        }
    }
    let curve = Curve::new(old.kind(), points, velocities).ok()?;
    if old.kind() == CurveKind::CatmullRom {
        curve.with_alpha(old.alpha()).ok()
    } else {
        Some(curve)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "[canvas]\nwidth = 800\nheight = 600\n\
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }\n\
[[curve]]\nkind = \"cubic\"\npoints = [[1, 1], [2, 5], [6, 5], [7, 1]]\n";

    #[test]
    fn pixels_and_world_round_trip() {
        let s = Scene::parse(SCENE, "t.toml").unwrap();
        let v = &s.canvas.view;
        assert_eq!(to_pixels(v, (800, 600), 2.0, 5.0), (200.0, 100.0));
        assert_eq!(to_world(v, (800, 600), 200.0, 100.0), (2.0, 5.0));
    }

    #[test]
    fn pan_follows_the_cursor_and_zoom_keeps_the_point_under_it() {
        let s = Scene::parse(SCENE, "t.toml").unwrap();
        let v = s.canvas.view;
        let p = panned(&v, (800, 600), 100.0, -50.0);
        assert_eq!((p.left, p.right, p.bottom, p.top), (-1.0, 7.0, -0.5, 5.5));
        // The world point under the cursor before the drag is under it after.
        let near = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1) < 1e-5;
        assert!(near(to_world(&p, (800, 600), 300.0, 50.0), (2.0, 5.0)));
        let z = zoomed(&v, (800, 600), 200.0, 100.0, 2.0).unwrap();
        assert!(near(to_world(&z, (800, 600), 200.0, 100.0), (2.0, 5.0)));
        assert!(near(
            (f64::from(z.right - z.left), f64::from(z.top - z.bottom)),
            (4.0, 3.0)
        ));
        assert!(zoomed(&v, (800, 600), 0.0, 0.0, 1e9).is_none());
    }

    #[test]
    fn hits_the_nearest_point_within_the_radius() {
        let s = Scene::parse(SCENE, "t.toml").unwrap();
        let v = &s.canvas.view;
        let hit = hit_test(&s, v, (800, 600), 203.0, 104.0);
        assert_eq!(hit, Some(Hit::point(0, 1)));
        assert_eq!(hit_test(&s, v, (800, 600), 220.0, 100.0), None);
        let moved = moved_curve(&s, hit.unwrap(), 2.5, 4.0).unwrap();
        assert_eq!(moved.points()[1], Vec4::new(2.5, 4.0, 0.0, 1.0));
        assert_eq!(moved.points()[0], s.curves[0].curve.points()[0]);
    }

    #[test]
    fn hermite_handles_set_the_velocity() {
        let text = "[canvas]\nwidth = 640\nheight = 360\n\
view = { left = 0.0, right = 16.0, bottom = 0.0, top = 9.0 }\n\
[[curve]]\nkind = \"hermite\"\npoints = [[1, 2], [5, 7], [10, 3]]\n\
velocities = [[6, 9], [9, 0], [6, -3]]\n";
        let s = Scene::parse(text, "t.toml").unwrap();
        let v = &s.canvas.view;
        // Weld 1 = (5, 7), V = (9, 0): handles at (8, 7) and (2, 7), 40 px per unit.
        let out = hit_test(&s, v, (640, 360), 321.0, 81.0).unwrap();
        assert_eq!((out.point, out.part), (1, Part::Out));
        let inc = hit_test(&s, v, (640, 360), 80.0, 80.0).unwrap();
        assert_eq!((inc.point, inc.part), (1, Part::In));
        assert_eq!(position(&s, out), Some((8.0, 7.0)));
        // No incoming handle at the first weld (1, 2) - (2, 3) = (-1, -1): off the canvas.
        assert_eq!(hit_test(&s, v, (640, 360), -40.0, 400.0), None);
        let c = moved_curve(&s, out, 9.0, 6.5).unwrap();
        assert_eq!(c.velocities()[1], Vec4::new(12.0, -1.5, 0.0, 0.0));
        assert_eq!(c.points(), s.curves[0].curve.points());
        let c = moved_curve(&s, inc, 3.0, 8.0).unwrap();
        assert_eq!(c.velocities()[1], Vec4::new(6.0, -3.0, 0.0, 0.0));
        assert_eq!(c.velocities()[0], s.curves[0].curve.velocities()[0]);
    }

    #[test]
    fn keys() {
        let none = ModifiersState::empty();
        let ch = |s: &str| Key::Character(s.into());
        assert_eq!(action(&ch("c"), none), Some(Action::Construction));
        assert_eq!(action(&ch("S"), none), Some(Action::ConstantSpeed));
        assert_eq!(
            action(&ch("s"), ModifiersState::CONTROL),
            Some(Action::Save)
        );
        assert_eq!(
            action(&ch("Z"), ModifiersState::CONTROL | ModifiersState::SHIFT),
            Some(Action::Redo)
        );
        assert_eq!(action(&ch("?"), none), Some(Action::Help));
        assert_eq!(action(&ch("0"), none), Some(Action::ResetView));
    }
}
