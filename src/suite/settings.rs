//! A case's settings: the suite's defaults with its `[test]` table applied.

use super::*;
use crate::limits::MAX_IGNORE_REGIONS;

/// How a render is compared with its reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Metric {
    /// [`compare`](crate::suite::compare::compare): pixels over a per-channel tolerance, within a budget.
    #[default]
    Tolerance,
    /// NVIDIA FLIP's mean perceptual error, at most `flip_threshold`.
    Flip,
}

/// Default largest mean FLIP error (see the README's table of negative controls).
pub const DEFAULT_FLIP_THRESHOLD: f32 = 0.005;

/// One case's settings: the suite defaults with its `[test]` table applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Pixel tolerance and budget ([`Metric::Tolerance`]).
    pub threshold: Threshold,
    /// Largest mean FLIP error ([`Metric::Flip`]).
    pub flip_threshold: f32,
    /// MSAA sample count to render with (1: analytic coverage).
    pub msaa: u32,
    /// Multiplies the canvas size and stroke widths.
    pub scale: f32,
    /// Draw every curve's control polygon.
    pub control_polygon: bool,
    /// Draw frame `at` of the scene's animation (as `render --at`), with these overlays
    /// (each also on where the scene's `[animation]` table sets it).
    pub at: Option<f32>,
    /// Draw de Casteljau's construction (with `at`).
    pub construction: bool,
    /// Draw the untraced rest faintly (with `at`).
    pub ghost: bool,
    /// Frame fractions are fractions of arc length (with `at`).
    pub constant_speed: bool,
    /// Analysis overlays (`show = "curvature,inflections"`, as `render --show`; and
    /// `comb_scale`).
    pub overlays: crate::Overlays,
    /// Why the threshold is what it is (shown with failures).
    pub reason: Option<String>,
    /// Regions of the output image left out of the metric (`ignore = [[x, y, w, h], ...]`).
    pub ignore: Vec<Region>,
}

/// A rectangle of the output image (pixels after `scale`) that the metric leaves out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Region {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width in pixels (at least 1).
    pub width: u32,
    /// Height in pixels (at least 1).
    pub height: u32,
    /// Where it was written, `file:line:col`, for the error when it leaves the image.
    pub place: String,
}

impl Region {
    /// Whether the region lies inside an image of `size`.
    pub fn fits(&self, size: (u32, u32)) -> bool {
        u64::from(self.x) + u64::from(self.width) <= u64::from(size.0)
            && u64::from(self.y) + u64::from(self.height) <= u64::from(size.1)
    }

    /// The error when it does not fit an image of `size`.
    pub fn outside(&self, size: (u32, u32)) -> String {
        format!(
            "{}: ignore region [{}, {}, {}, {}] reaches outside the {}x{} image (regions are \
             pixels of the output image, after scale)",
            self.place, self.x, self.y, self.width, self.height, size.0, size.1
        )
    }

    /// Whether pixel (`x`, `y`) is inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x
            && y >= self.y
            && u64::from(x) < u64::from(self.x) + u64::from(self.width)
            && u64::from(y) < u64::from(self.y) + u64::from(self.height)
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            threshold: Threshold::default(),
            flip_threshold: DEFAULT_FLIP_THRESHOLD,
            msaa: 1,
            scale: 1.0,
            control_polygon: false,
            at: None,
            construction: false,
            ghost: false,
            constant_speed: false,
            overlays: crate::Overlays::NONE,
            reason: None,
            ignore: Vec::new(),
        }
    }
}

impl Settings {
    /// The renderer's options for these settings.
    pub fn render_options(&self) -> RenderOptions {
        RenderOptions {
            msaa: self.msaa,
            scale: self.scale,
            control_polygon: self.control_polygon,
            overlays: self.overlays,
            ..RenderOptions::default()
        }
    }

    /// The frame overlays for `scene`: these settings or its `[animation]` table.
    pub fn frame_style(&self, scene: &Scene) -> FrameStyle {
        let a = scene.animation;
        FrameStyle {
            construction: self.construction || a.construction.unwrap_or(false),
            ghost: self.ghost || a.ghost.unwrap_or(false),
            constant_speed: self.constant_speed || a.constant_speed.unwrap_or(false),
        }
    }

    /// Renders `scene` as these settings ask: the still, or frame `at`.
    pub fn render(
        &self,
        renderer: &Renderer<'_>,
        scene: &Scene,
    ) -> Result<RgbaImage, crate::gpu::render::RenderError> {
        let options = self.render_options();
        match self.at {
            None => renderer.render(scene, &options),
            Some(t) => {
                let frame = frame_at(scene, t, self.frame_style(scene));
                renderer.render_frame(scene, &options, &frame)
            }
        }
    }
}

/// One `[x, y, w, h]` of `ignore`, each number with its place.
pub(super) type RawRegion = Spanned<Vec<Spanned<i64>>>;

/// The keys of a `[test]` table and of [`DEFAULTS_FILE`].
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSettings {
    pub(super) threshold: Option<Spanned<i64>>,
    pub(super) budget: Option<Spanned<RawBudget>>,
    pub(super) flip_threshold: Option<Spanned<f64>>,
    pub(super) msaa: Option<Spanned<i64>>,
    pub(super) scale: Option<Spanned<f64>>,
    pub(super) control_polygon: Option<bool>,
    pub(super) at: Option<Spanned<f64>>,
    pub(super) construction: Option<bool>,
    pub(super) ghost: Option<bool>,
    pub(super) constant_speed: Option<bool>,
    pub(super) show: Option<Spanned<String>>,
    pub(super) comb_scale: Option<Spanned<f64>>,
    pub(super) reason: Option<String>,
    pub(super) scene: Option<Spanned<String>>,
    pub(super) ignore: Option<Spanned<Vec<RawRegion>>>,
}

/// One `[x, y, w, h]` of `ignore`, checked; placed by `at`.
fn region(r: &RawRegion, at: &Locator<'_>) -> Result<Region, SceneError> {
    let v: Vec<i64> = r.get_ref().iter().map(|n| *n.get_ref()).collect();
    let whole = |n: i64, min: i64| (min..=i64::from(u32::MAX)).contains(&n);
    let ok = v.len() == 4 && whole(v[0], 0) && whole(v[1], 0) && whole(v[2], 1) && whole(v[3], 1);
    let place = at.error(Some(r.span()), String::new());
    if !ok {
        let shown: Vec<String> = v.iter().map(i64::to_string).collect();
        return Err(at.error(
            Some(r.span()),
            format!(
                "an ignore region is [x, y, width, height]: 4 integers, x and y at least 0, \
                 width and height at least 1; got [{}]",
                shown.join(", ")
            ),
        ));
    }
    Ok(Region {
        x: v[0] as u32,
        y: v[1] as u32,
        width: v[2] as u32,
        height: v[3] as u32,
        place: format!("{}{}", place.file, scene_location(place.line, place.column)),
    })
}

fn scene_location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

/// `budget = 25` (pixels) or `budget = "0.1%"`.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum RawBudget {
    Pixels(i64),
    /// Neither a count nor a percentage: read only to say so in the error.
    Number(#[allow(dead_code)] f64),
    Text(String),
}

impl RawSettings {
    /// `base` with these settings applied; values checked, errors placed by `at`.
    pub(super) fn apply(&self, base: &Settings, at: &Locator<'_>) -> Result<Settings, SceneError> {
        let bad = |span: std::ops::Range<usize>, m: String| at.error(Some(span), m);
        let mut s = base.clone();
        if let Some(t) = &self.threshold {
            s.threshold.tolerance = u8::try_from(*t.get_ref()).map_err(|_| {
                bad(
                    t.span(),
                    format!("threshold must be 0 to 255, got {}", t.get_ref()),
                )
            })?;
        }
        if let Some(b) = &self.budget {
            s.threshold.budget = match b.get_ref() {
                RawBudget::Pixels(n) if *n >= 0 => Some(Budget::Pixels(*n as u64)),
                RawBudget::Pixels(_) | RawBudget::Number(_) => None,
                RawBudget::Text(t) => Budget::parse(t),
            }
            .ok_or_else(|| {
                bad(
                    b.span(),
                    "budget must be a pixel count (25) or a percentage (\"0.1%\")".into(),
                )
            })?;
        }
        if let Some(f) = &self.flip_threshold {
            let v = *f.get_ref();
            if !(v > 0.0 && v <= 1.0) {
                return Err(bad(
                    f.span(),
                    format!("flip_threshold must be above 0 and at most 1, got {v}"),
                ));
            }
            s.flip_threshold = v as f32;
        }
        if let Some(m) = &self.msaa {
            s.msaa = match *m.get_ref() {
                v @ (1 | 2 | 4 | 8) => v as u32,
                v => return Err(bad(m.span(), format!("msaa must be 1, 2, 4 or 8, got {v}"))),
            };
        }
        if let Some(k) = &self.scale {
            let v = *k.get_ref();
            let max = f64::from(crate::limits::MAX_SCALE);
            if !(v > 0.0 && v <= max) {
                return Err(bad(
                    k.span(),
                    format!("scale must be above 0 and at most {max}, got {v}"),
                ));
            }
            s.scale = v as f32;
        }
        if let Some(c) = self.control_polygon {
            s.control_polygon = c;
        }
        if let Some(a) = &self.at {
            let v = *a.get_ref();
            if !(0.0..=1.0).contains(&v) {
                return Err(bad(a.span(), format!("at must be 0 to 1, got {v}")));
            }
            s.at = Some(v as f32);
        }
        for (flag, slot) in [
            (self.construction, &mut s.construction),
            (self.ghost, &mut s.ghost),
            (self.constant_speed, &mut s.constant_speed),
        ] {
            if let Some(v) = flag {
                *slot = v;
            }
        }
        if s.at.is_none() && (s.construction || s.ghost || s.constant_speed) {
            return Err(at.error(
                None,
                "construction, ghost and constant_speed draw a frame: set at (0 to 1) too".into(),
            ));
        }
        if let Some(list) = &self.show {
            let comb_scale = s.overlays.comb_scale;
            s.overlays = crate::Overlays::parse(list.get_ref())
                .map_err(|m| bad(list.span(), format!("show: {m}")))?;
            s.overlays.comb_scale = comb_scale;
        }
        if let Some(k) = &self.comb_scale {
            let v = *k.get_ref();
            if !(v > 0.0 && v.is_finite()) {
                return Err(bad(
                    k.span(),
                    format!("comb_scale must be above 0, got {v}"),
                ));
            }
            s.overlays.comb_scale = Some(v);
        }
        if let Some(r) = &self.reason {
            s.reason = Some(r.clone());
        }
        if let Some(list) = &self.ignore {
            if list.get_ref().len() > MAX_IGNORE_REGIONS {
                return Err(bad(
                    list.span(),
                    format!(
                        "ignore has {} regions, more than the limit of {MAX_IGNORE_REGIONS}",
                        list.get_ref().len()
                    ),
                ));
            }
            s.ignore = list
                .get_ref()
                .iter()
                .map(|r| region(r, at))
                .collect::<Result<_, _>>()?;
        }
        Ok(s)
    }
}
