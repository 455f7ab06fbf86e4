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
    pub(super) view: Option<Spanned<RawViewSpec>>,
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

/// `view = "auto"` or `view = { left = .., right = .., bottom = .., top = .. }`.
pub(super) enum RawViewSpec {
    Auto,
    Rect(RawView),
}

impl<'de> Deserialize<'de> for RawViewSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // A visitor rather than `untagged`, so a table keeps RawView's own errors (a missing
        // `top`, an unknown key).
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = RawViewSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"auto\" or a table { left, right, bottom, top }")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<RawViewSpec, E> {
                if s == "auto" {
                    Ok(RawViewSpec::Auto)
                } else {
                    Err(E::custom(format!(
                        "view must be \"auto\" or a table {{ left, right, bottom, top }}, got {s:?}"
                    )))
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                m: A,
            ) -> Result<RawViewSpec, A::Error> {
                RawView::deserialize(serde::de::value::MapAccessDeserializer::new(m))
                    .map(RawViewSpec::Rect)
            }
        }
        d.deserialize_any(V)
    }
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
    pub(super) points: Option<Spanned<Rows>>,
    /// catmull-rom: the knot exponent.
    pub(super) alpha: Option<Spanned<f64>>,
    /// path: SVG path data.
    pub(super) d: Option<Spanned<String>>,
    pub(super) velocities: Option<Spanned<Rows>>,
    pub(super) color: Option<Spanned<String>>,
    pub(super) width: Option<Spanned<RawWidth>>,
    pub(super) width_interp: Option<Spanned<String>>,
    pub(super) samples: Option<Spanned<RawSamples>>,
    pub(super) tolerance: Option<Spanned<f64>>,
    pub(super) show_control: Option<bool>,
    pub(super) param: Option<Spanned<String>>,
    pub(super) dash: Option<Spanned<Numbers>>,
    pub(super) dash_offset: Option<Spanned<f64>>,
    /// Fill colour (any `color` form, or "none").
    pub(super) fill: Option<Spanned<String>>,
    /// "nonzero" or "evenodd".
    pub(super) fill_rule: Option<Spanned<String>>,
}
