//! Layer 3, draw: the pure CPU preparation of a picture — what a still or an animation frame
//! draws ([`DrawList`]: curves, dashes, subpaths, overlays, their depths and colours), the
//! render options the preparation reads, the shader inputs of a batch (`packing`), the
//! binning of segments into tiles and the split of work into chunks and bands, and the SVG
//! export. Nothing here touches the GPU: every file is tested without a device.

pub(crate) mod chunks;
pub(crate) mod draw_list;
pub(crate) mod fill_tiles;
pub(crate) mod frame;
pub(crate) mod frame_list;
pub(crate) mod listings;
mod options;
pub(crate) mod overlays;
pub(crate) mod packing;
pub(crate) mod palette;
pub(crate) mod svg;
pub(crate) mod tiles;

pub use draw_list::DrawList;
#[cfg(any(test, feature = "testing"))]
pub use frame_list::{LEVEL_COLORS, MARKER_COLOR};
pub use options::{EvalStage, RenderOptions};
pub use overlays::{Overlays, Show};

#[cfg(test)]
pub(crate) mod tests {
    use crate::scene::Scene;

    /// Shared by the draw layer's and the renderer's unit tests.
    pub(crate) fn scene(text: &str) -> Scene {
        Scene::parse(text, "t.toml").unwrap()
    }

    pub(crate) const CUBIC: &str = "[canvas]\nwidth = 100\nheight = 50\n[[curve]]\nkind = \"cubic\"\npoints = [[0,0],[1,1],[2,1],[3,0]]\nwidth = 3\nsamples = 10\n";
}
