//! Keys to actions, and control points to pixels and back (hit tests and drags).

use glam::Vec4;
use vkcurves::{Curve, CurveKind, Scene};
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

/// A world point (x, y) to image pixels (y down), by the scene's view.
pub(crate) fn to_pixels(scene: &Scene, size: (u32, u32), x: f64, y: f64) -> (f64, f64) {
    let v = &scene.canvas.view;
    let (l, r, b, t) = (
        f64::from(v.left),
        f64::from(v.right),
        f64::from(v.bottom),
        f64::from(v.top),
    );
    (
        (x - l) / (r - l) * f64::from(size.0),
        (t - y) / (t - b) * f64::from(size.1),
    )
}

/// Image pixels to world (x, y): the inverse of [`to_pixels`].
pub(crate) fn to_world(scene: &Scene, size: (u32, u32), px: f64, py: f64) -> (f64, f64) {
    let v = &scene.canvas.view;
    let (l, r, b, t) = (
        f64::from(v.left),
        f64::from(v.right),
        f64::from(v.bottom),
        f64::from(v.top),
    );
    (
        l + px / f64::from(size.0) * (r - l),
        t - py / f64::from(size.1) * (t - b),
    )
}

/// A control point: curve index and point index within `curve.points()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Hit {
    pub(crate) curve: usize,
    pub(crate) point: usize,
}

/// Whether a curve's points can be dragged (a path's come from its `d` string).
fn draggable(kind: CurveKind) -> bool {
    kind != CurveKind::Path
}

/// The point nearest the pixel (px, py) within [`HIT_RADIUS`]; later curves (drawn on top)
/// win ties.
pub(crate) fn hit_test(scene: &Scene, size: (u32, u32), px: f64, py: f64) -> Option<Hit> {
    let mut best: Option<(f64, Hit)> = None;
    for (c, sc) in scene.curves.iter().enumerate() {
        if !draggable(sc.curve.kind()) {
            continue;
        }
        for (i, p) in sc.curve.points().iter().enumerate() {
            let (x, y) = to_pixels(scene, size, f64::from(p.x / p.w), f64::from(p.y / p.w));
            let d = (x - px).hypot(y - py);
            if d <= HIT_RADIUS && best.map_or(true, |(b, _)| d <= b) {
                best = Some((d, Hit { curve: c, point: i }));
            }
        }
    }
    best.map(|(_, h)| h)
}

/// The hit curve with its point moved to world (x, y) (z and w kept; a weighted point keeps
/// its weight), or None where the curve would not be valid there.
pub(crate) fn moved_curve(scene: &Scene, hit: Hit, x: f64, y: f64) -> Option<Curve> {
    let old = &scene.curves.get(hit.curve)?.curve;
    let mut points = old.points().to_vec();
    let p = points.get_mut(hit.point)?;
    let moved = Vec4::new(x as f32 * p.w, y as f32 * p.w, p.z, p.w);
    if moved == *p {
        return None;
    }
    *p = moved;
    let curve = Curve::new(old.kind(), points, old.velocities().to_vec()).ok()?;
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
        assert_eq!(to_pixels(&s, (800, 600), 2.0, 5.0), (200.0, 100.0));
        assert_eq!(to_world(&s, (800, 600), 200.0, 100.0), (2.0, 5.0));
    }

    #[test]
    fn hits_the_nearest_point_within_the_radius() {
        let s = Scene::parse(SCENE, "t.toml").unwrap();
        let hit = hit_test(&s, (800, 600), 203.0, 104.0);
        assert_eq!(hit, Some(Hit { curve: 0, point: 1 }));
        assert_eq!(hit_test(&s, (800, 600), 220.0, 100.0), None);
        let moved = moved_curve(&s, hit.unwrap(), 2.5, 4.0).unwrap();
        assert_eq!(moved.points()[1], Vec4::new(2.5, 4.0, 0.0, 1.0));
        assert_eq!(moved.points()[0], s.curves[0].curve.points()[0]);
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
    }
}
