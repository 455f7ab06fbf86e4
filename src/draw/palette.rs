//! Colours for what the renderer draws besides the curves (construction levels, the frame's
//! marker, analysis overlays) that stay apart from every curve's own colour and from the
//! background, so no overlay can be mistaken for a curve (a construction level the green
//! of a green curve once was).

use crate::scene::{Color, Scene};

/// Two colours closer than this (Euclidean distance in RGB, channels 0..1) count as the
/// same: about the distance between tab10's blue and its cyan is 0.66, its red and orange 0.52,
/// while shades people confuse at a glance lie within 0.2.
pub(crate) const MIN_DISTANCE: f32 = 0.2;

/// Candidates tried, in order, when a colour's preferred value is taken: Matplotlib's tab10
/// and ColorBrewer's Dark2, then black and two grays.
const CANDIDATES: [Color; 20] = [
    [0.122, 0.467, 0.706, 1.0],
    [1.0, 0.498, 0.055, 1.0],
    [0.173, 0.627, 0.173, 1.0],
    [0.839, 0.153, 0.157, 1.0],
    [0.580, 0.404, 0.741, 1.0],
    [0.549, 0.337, 0.294, 1.0],
    [0.890, 0.467, 0.761, 1.0],
    [0.498, 0.498, 0.498, 1.0],
    [0.737, 0.741, 0.133, 1.0],
    [0.090, 0.745, 0.812, 1.0],
    [0.106, 0.620, 0.467, 1.0],
    [0.851, 0.373, 0.008, 1.0],
    [0.459, 0.439, 0.702, 1.0],
    [0.906, 0.161, 0.541, 1.0],
    [0.400, 0.651, 0.118, 1.0],
    [0.902, 0.671, 0.008, 1.0],
    [0.651, 0.463, 0.114, 1.0],
    [0.0, 0.0, 0.0, 1.0],
    [0.3, 0.3, 0.3, 1.0],
    [0.7, 0.7, 0.7, 1.0],
];

fn distance(a: Color, b: Color) -> f32 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Picks colours for one drawing: each apart from the scene's curves, its background and the
/// colours picked before it.
pub(crate) struct Palette {
    taken: Vec<Color>,
    /// How many of `taken` are the scene's own (its curves and background).
    own: usize,
}

impl Palette {
    /// The colours of `scene` (its curves' and background) taken.
    pub(crate) fn for_scene(scene: &Scene) -> Palette {
        let mut taken: Vec<Color> = scene.curves.iter().map(|c| c.color).collect();
        taken.push(scene.canvas.background);
        Palette {
            own: taken.len(),
            taken,
        }
    }

    /// `preferred` if it is free, else the first free candidate (else, once a scene of many
    /// colours has taken them all, the colour of a 6-level RGB grid farthest from every taken
    /// one); its alpha is `preferred`'s. The result is taken from then on.
    pub(crate) fn pick(&mut self, preferred: Color) -> Color {
        self.pick_from(preferred, &[], false)
    }

    /// As [`Palette::pick`] for the control polygon's parts, which may resemble each other
    /// and de Casteljau's level 0 (which is the polygon of a segment) but not a curve: only
    /// the scene's own colours are avoided, and other grays are tried before the colours.
    pub(crate) fn pick_gray(&mut self, preferred: Color) -> Color {
        const GRAYS: [Color; 6] = [
            [0.55, 0.55, 0.55, 1.0],
            [0.75, 0.75, 0.75, 1.0],
            [0.35, 0.35, 0.35, 1.0],
            [0.15, 0.15, 0.15, 1.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.88, 0.88, 0.88, 1.0],
        ];
        self.pick_from(preferred, &GRAYS, true)
    }

    fn pick_from(&mut self, preferred: Color, first: &[Color], own_only: bool) -> Color {
        let avoid = if own_only {
            &self.taken[..self.own]
        } else {
            &self.taken[..]
        };
        let gap = |c: Color| {
            avoid
                .iter()
                .map(|&t| distance(c, t))
                .fold(f32::INFINITY, f32::min)
        };
        let chosen = if gap(preferred) >= MIN_DISTANCE {
            preferred
        } else {
            first
                .iter()
                .chain(&CANDIDATES)
                .copied()
                .find(|&c| gap(c) >= MIN_DISTANCE)
                .unwrap_or_else(|| {
                    // All taken: the colour of a 6-level RGB grid farthest from every taken one.
                    let level = |i: u32| i as f32 / 5.0;
                    (0..216u32)
                        .map(|i| [level(i / 36), level(i / 6 % 6), level(i % 6), 1.0])
                        .max_by(|&a, &b| gap(a).total_cmp(&gap(b)))
                        .expect("a grid")
                })
        };
        let chosen = [chosen[0], chosen[1], chosen[2], preferred[3]];
        self.taken.push(chosen);
        chosen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The example scene's nine curves use tab10's colours, among them the construction's
    /// preferred level colours: twelve colours picked at once (more than the seven overlays)
    /// stay apart from all curves and from each other, the last ones from the RGB grid once
    /// the candidates are taken.
    #[test]
    fn picks_stay_apart_from_curves_and_each_other() {
        let scene = crate::Scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenes/all-kinds.toml"
        )))
        .unwrap();
        let curves: Vec<Color> = scene.curves.iter().map(|c| c.color).collect();
        let mut p = Palette::for_scene(&scene);
        let mut picked = Vec::new();
        for &c in &CANDIDATES[..12] {
            picked.push(p.pick(c));
        }
        for (i, &a) in picked.iter().enumerate() {
            for &c in &curves {
                assert!(
                    distance(a, c) >= MIN_DISTANCE,
                    "pick {i} {a:?} near curve {c:?}"
                );
            }
            for &b in &picked[..i] {
                assert!(distance(a, b) >= MIN_DISTANCE, "pick {i} {a:?} near {b:?}");
            }
        }
        // Negative control: the preferred colours themselves clash with the scene.
        let clash = CANDIDATES[..12]
            .iter()
            .any(|&a| curves.iter().any(|&c| distance(a, c) < MIN_DISTANCE));
        assert!(clash, "the scene no longer tests a clash");
    }

    /// A free preferred colour is kept as it is.
    #[test]
    fn free_colours_are_kept() {
        let mut p = Palette {
            taken: vec![[1.0, 1.0, 1.0, 1.0]],
            own: 1,
        };
        let purple = [0.580, 0.404, 0.741, 0.5];
        assert_eq!(p.pick(purple), purple);
        // Taken now: asking again gives another.
        assert_ne!(p.pick(purple), purple);
    }
}
