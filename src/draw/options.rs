//! How to render: the options the CPU preparation and both rasterizers read.

use crate::draw::Overlays;

/// Where curve samples are evaluated.
///
/// ```
/// // The book's way: the vertex shader evaluates the curve (and MSAA covers the quads).
/// let options = vkcurves::RenderOptions { eval_stage: vkcurves::EvalStage::Vertex, msaa: 4, ..Default::default() };
/// # let _ = options;
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum EvalStage {
    /// In a compute pass (`eval.comp`) on every core; the vertex shader only expands them.
    #[default]
    Compute,
    /// In the vertex shader, as the book does: one draw per curve. Slower on lavapipe, whose
    /// vertex stage runs on one thread; kept to show the curve library in a vertex shader.
    Vertex,
}

/// How to render.
///
/// ```
/// let options = vkcurves::RenderOptions { scale: 2.0, control_polygon: true, ..Default::default() };
/// assert_eq!(options.msaa, 1); // analytic coverage by default
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// 1: analytic coverage at one sample per pixel (the default: fast, 256 levels of
    /// anti-aliasing), by the tile rasterizer with [`EvalStage::Compute`]; with
    /// [`EvalStage::Vertex`] by quads, where scenes with translucent strokes are drawn with
    /// 4x MSAA instead (see [`Renderer::render`](crate::Renderer::render)). 2 or more: MSAA with exact coverage at
    /// every sample (lavapipe offers 4).
    pub msaa: u32,
    /// Multiplies the canvas size and every stroke width.
    pub scale: f32,
    /// Draw every curve's control polygon (as a curve's `show_control = true` does).
    pub control_polygon: bool,
    /// Where samples are evaluated.
    pub eval_stage: EvalStage,
    /// Analysis overlays drawn over the curves (`--show`).
    pub overlays: Overlays,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            msaa: 1,
            scale: 1.0,
            control_polygon: false,
            eval_stage: EvalStage::Compute,
            overlays: Overlays::NONE,
        }
    }
}
