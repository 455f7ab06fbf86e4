//! The frame and overlay flags that `render`, `animate` and `view` share, and the rule that
//! merges them over a scene's `[animation]` table. Their own file, so that `args` (the
//! command line) and `view` both import them without importing each other.

use vkcurves::animate::FrameStyle;
use vkcurves::Scene;

/// What a frame of an animation draws besides the traced curves and markers.
#[derive(clap::Args, Clone, Copy)]
pub(crate) struct FrameFlags {
    /// Draw de Casteljau's construction at t: every level of the nested mix (a color per
    /// level); for splines the active segment's, on its Bezier form
    #[arg(long)]
    pub(crate) construction: bool,
    /// Draw the untraced rest of each curve faintly
    #[arg(long)]
    pub(crate) ghost: bool,
    /// Move at equal arc-length steps: t is the fraction of each curve's length
    #[arg(long)]
    pub(crate) constant_speed: bool,
    /// With --construction: draw only curve I's construction (0-based, in the scene's
    /// order, as `check` numbers them), not every curve's
    #[arg(long, value_name = "I")]
    pub(crate) curve: Option<usize>,
}

impl FrameFlags {
    /// These flags over the scene's [animation] table: a flag given wins.
    pub(crate) fn style(self, scene: &Scene) -> FrameStyle {
        let a = scene.animation;
        FrameStyle {
            construction: self.construction || a.construction.unwrap_or(false),
            ghost: self.ghost || a.ghost.unwrap_or(false),
            constant_speed: self.constant_speed || a.constant_speed.unwrap_or(false),
        }
    }

    /// `--curve I`, checked against the scene: it needs the construction on and a curve I.
    pub(crate) fn construction_of(self, scene: &Scene) -> anyhow::Result<Option<usize>> {
        let Some(i) = self.curve else {
            return Ok(None);
        };
        if !self.style(scene).construction {
            anyhow::bail!(
                "--curve {i} picks whose construction is drawn: give --construction too (or \
                 construction = true in the scene's [animation])"
            );
        }
        let n = scene.curves.len();
        if i >= n {
            anyhow::bail!(
                "--curve {i}: the scene has {n} curve{}, numbered 0 to {}",
                if n == 1 { "" } else { "s" },
                n - 1
            );
        }
        Ok(Some(i))
    }
}

/// Analysis overlays drawn over the curves (`render`, `animate`, `view`).
#[derive(clap::Args, Clone, Copy)]
pub(crate) struct ShowFlags {
    /// Draw analysis overlays over the curves, a comma-separated LIST of: curvature (the
    /// curvature comb: teeth along the normal, |curvature| long, on the convex side, tips
    /// joined, two teeth at each weld so a jump shows), normals, inflections, extrema (where
    /// x' or y' changes sign), bbox (the tight box), intersections (rings at crossings),
    /// osculating (the osculating circle at the frame's t, --at; at t = 0.5 in a still). In
    /// colours apart from every curve's
    #[arg(long, value_name = "LIST", value_parser = parse_show)]
    pub(crate) show: Option<vkcurves::Overlays>,
    /// The curvature comb's tooth length per unit of curvature, in world units squared (a
    /// tooth is S x |curvature| long). Default: the 95th percentile of |curvature| gets 40 px;
    /// no tooth exceeds 120 px either way
    #[arg(long, value_name = "S", value_parser = parse_comb_scale, requires = "show")]
    pub(crate) comb_scale: Option<f64>,
}

impl ShowFlags {
    /// The overlays these flags ask for.
    pub(crate) fn overlays(self) -> vkcurves::Overlays {
        let mut o = self.show.unwrap_or_default();
        o.comb_scale = self.comb_scale;
        o
    }
}

fn parse_show(s: &str) -> Result<vkcurves::Overlays, String> {
    vkcurves::Overlays::parse(s)
}

fn parse_comb_scale(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(k) if k > 0.0 && k.is_finite() => Ok(k),
        _ => Err(format!("{s:?} is not a positive number")),
    }
}
