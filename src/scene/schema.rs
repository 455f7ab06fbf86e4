//! The scene file's tables as serde reads them, before validation.

use super::*;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAnimation {
    pub(super) frames: Option<Spanned<i64>>,
    pub(super) fps: Option<Spanned<i64>>,
    pub(super) construction: Option<bool>,
    pub(super) constant_speed: Option<bool>,
    pub(super) ghost: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) canvas: Option<Spanned<RawCanvas>>,
    #[serde(default)]
    pub(super) curve: Vec<Spanned<RawCurve>>,
    pub(super) animation: Option<RawAnimation>,
    /// Settings for `vkcurves test` (see `crate::suite`): not part of the drawing.
    #[allow(dead_code)]
    pub(super) test: Option<serde::de::IgnoredAny>,
}

#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCanvas {
    pub(super) width: Option<Spanned<i64>>,
    pub(super) height: Option<Spanned<i64>>,
    pub(super) background: Option<Spanned<String>>,
    pub(super) view: Option<Spanned<RawView>>,
    pub(super) samples: Option<Spanned<RawSamples>>,
    pub(super) tolerance: Option<Spanned<f64>>,
}

/// `samples = 64` or `samples = "auto"`.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum RawSamples {
    Count(i64),
    Word(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawView {
    pub(super) left: f32,
    pub(super) right: f32,
    pub(super) bottom: f32,
    pub(super) top: f32,
    pub(super) near: Option<f32>,
    pub(super) far: Option<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCurve {
    pub(super) kind: Spanned<String>,
    pub(super) points: Option<Spanned<Vec<Vec<f64>>>>,
    /// catmull-rom: the knot exponent.
    pub(super) alpha: Option<Spanned<f64>>,
    /// path: SVG path data.
    pub(super) d: Option<Spanned<String>>,
    pub(super) velocities: Option<Spanned<Vec<Vec<f64>>>>,
    pub(super) color: Option<Spanned<String>>,
    pub(super) width: Option<Spanned<f64>>,
    pub(super) samples: Option<Spanned<RawSamples>>,
    pub(super) tolerance: Option<Spanned<f64>>,
    pub(super) show_control: Option<bool>,
    pub(super) param: Option<Spanned<String>>,
    pub(super) dash: Option<Spanned<Vec<f64>>>,
    pub(super) dash_offset: Option<Spanned<f64>>,
}
