//! Every user-facing limit, in one place: each is checked where its input is read (the scene
//! parser, the evaluator, the renderer, the CLI) and stated in the README's lists, which a
//! test below compares with these values. Limits keep bad or huge input a one-line error
//! instead of an abort: they bound memory, GPU indices and work.

/// Most segments of one spline or path (GPU indices and per-curve work stay bounded).
pub const MAX_SEGMENTS: usize = 65_536;
/// Largest canvas side a scene may ask for (the renderer also checks the device's limit).
pub const MAX_CANVAS: u32 = 16_384;
/// Most pixels of one image (an RGBA8 image of 256 MiB), rendered or read: a PNG's header is
/// checked before its pixels are decoded (`png_io::decode_png`).
pub const MAX_PIXELS: u64 = 1 << 26;
/// Largest `--scale`.
pub const MAX_SCALE: f32 = 16.0;
/// Largest scene file read (a million curves take about 130 MiB).
pub const MAX_SCENE_BYTES: u64 = 128 << 20;
/// Most entries of one curve's `points` or `velocities` array: the most any kind takes (a
/// bezier-spline of [`MAX_SEGMENTS`] segments). Checked while the file is read, before the
/// array is kept (`scene/arrays.rs`).
pub const MAX_CURVE_POINTS: usize = 3 * MAX_SEGMENTS + 1;
/// Most entries of one `dash` pattern.
pub const MAX_DASH_ENTRIES: usize = 65_536;
/// Most entries of one curve's `width` profile (per-weld widths or `[s, w]` stops).
pub const MAX_WIDTH_STOPS: usize = 65_536;
/// Most entries of any other array in a scene file (none of the scene's keys takes more).
pub const MAX_ARRAY_ENTRIES: usize = MAX_CURVE_POINTS;
/// Largest scene file read whole rather than table by table (keys before the first table,
/// inline tables for curves, other headers): the `toml` crate's tree of a whole file takes
/// about 70 times its size.
pub const MAX_UNSPLIT_SCENE_BYTES: u64 = 8 << 20;
/// Most control points (velocities included) in one scene: 256 MiB of GPU input.
pub const MAX_POINTS: usize = 1 << 24;
/// Widest stroke, in pixels.
pub const MAX_STROKE_WIDTH: f32 = 1_000.0;
/// Most samples one curve may be evaluated at.
pub const MAX_SAMPLES: u32 = 1 << 20;
/// Default of `eval --max-samples`: samples of all curves together (1 GiB of positions).
pub const DEFAULT_MAX_SAMPLES: u64 = 1 << 26;
/// Most bytes of results one batch may have (positions: 16 bytes a sample; with
/// derivatives 48), whichever backend: past it a batch is refused before any allocation.
pub const MAX_BATCH_BYTES: u64 = 1 << 32;
/// Most pieces one image draws (curves, dashes, subpaths, overlays): 1 GiB of their
/// descriptions. The quad path draws them in depth passes of 65,534
/// (`render::draw_list::DEPTH_PASS`).
pub const MAX_DRAWN_CURVES: usize = 1 << 24;
/// Smallest `tolerance` of `samples = "auto"`, output pixels.
pub const MIN_TOLERANCE: f32 = 1e-3;
/// Most frames of one animation.
pub const MAX_FRAMES: u32 = 10_000;
/// Highest frame rate.
pub const MAX_FPS: u32 = 240;
/// Highest GIF frame rate: delays are whole 1/100 s, and browsers slow shorter ones down.
pub const MAX_GIF_FPS: u32 = 50;
/// Most worker threads `vkcurves test --jobs` may ask for.
pub const MAX_JOBS: usize = 64;
/// The most the |w| of a curve's Bezier-form points may differ by, as a ratio: beyond it the
/// projected curve (x/w, y/w) spans more than f32 can place (2^24 steps) between its parts.
pub const MAX_W_RATIO: f32 = 1e6;
/// Most `ignore` regions of one golden-suite case (`vkcurves test`): each is painted into the
/// case's mask, so this bounds that work.
pub const MAX_IGNORE_REGIONS: usize = 256;

/// Whether `n` samples of one curve are allowed (1 to [`MAX_SAMPLES`]): the one check the
/// scene parser, `eval --samples`, the evaluator and the renderer share.
pub fn samples_allowed(n: i64) -> bool {
    (1..=i64::from(MAX_SAMPLES)).contains(&n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `2^k` for a power of two, else the number.
    fn pow2(v: u64) -> String {
        if v.is_power_of_two() && v >= 1 << 10 {
            format!("2^{}", v.trailing_zeros())
        } else {
            v.to_string()
        }
    }

    /// The README states every limit as these phrases, made from the values: changing a
    /// limit without the README fails here.
    #[test]
    fn readme_states_every_limit() {
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
            .unwrap()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        let phrases = [
            ("MAX_CANVAS", format!("canvas sides 1..{MAX_CANVAS}")),
            (
                "MAX_PIXELS",
                format!("at most {} pixels per image", pow2(MAX_PIXELS)),
            ),
            (
                "MAX_STROKE_WIDTH",
                format!("stroke width up to {MAX_STROKE_WIDTH} px"),
            ),
            ("MAX_SCALE", format!("scale up to {MAX_SCALE}")),
            (
                "MAX_SAMPLES",
                format!("1..{} samples per curve", pow2(u64::from(MAX_SAMPLES))),
            ),
            (
                "MAX_SEGMENTS",
                format!("{MAX_SEGMENTS} segments per spline or path"),
            ),
            (
                "MAX_CURVE_POINTS",
                format!("{MAX_CURVE_POINTS} entries in one curve's points or velocities"),
            ),
            (
                "MAX_DASH_ENTRIES",
                format!("{MAX_DASH_ENTRIES} dash entries"),
            ),
            ("MAX_WIDTH_STOPS", format!("{MAX_WIDTH_STOPS} width stops")),
            (
                "MAX_ARRAY_ENTRIES",
                format!("{MAX_ARRAY_ENTRIES} entries in any other array"),
            ),
            (
                "MAX_UNSPLIT_SCENE_BYTES",
                format!(
                    "over {} MiB must be written as tables",
                    MAX_UNSPLIT_SCENE_BYTES >> 20
                ),
            ),
            (
                "MAX_POINTS",
                format!(
                    "{} points and velocities per scene",
                    pow2(MAX_POINTS as u64)
                ),
            ),
            (
                "MAX_DRAWN_CURVES",
                format!("{MAX_DRAWN_CURVES} drawn pieces per image"),
            ),
            (
                "MAX_SCENE_BYTES",
                format!("scene files up to {} MiB", MAX_SCENE_BYTES >> 20),
            ),
            (
                "DEFAULT_MAX_SAMPLES",
                format!("(default {};", pow2(DEFAULT_MAX_SAMPLES)),
            ),
            (
                "MAX_BATCH_BYTES",
                format!("more than {} GiB of results", MAX_BATCH_BYTES >> 30),
            ),
            (
                "MIN_TOLERANCE",
                format!("tolerance {MIN_TOLERANCE} to 100 pixels"),
            ),
            ("MAX_FRAMES", format!("1..{MAX_FRAMES}, default 60")),
            ("MAX_FPS", format!("1..{MAX_FPS}, default 30")),
            (
                "MAX_GIF_FPS",
                format!("GIF plays at most {MAX_GIF_FPS} fps"),
            ),
            ("MAX_JOBS", format!("`--jobs N` (1-{MAX_JOBS}")),
            (
                "MAX_W_RATIO",
                format!("w within a factor of {MAX_W_RATIO:e} of each other"),
            ),
            (
                "MAX_IGNORE_REGIONS",
                format!("at most {MAX_IGNORE_REGIONS} ignore regions per case"),
            ),
        ];
        for (name, phrase) in phrases {
            assert!(
                readme.contains(&phrase),
                "README does not state {name} as {phrase:?}"
            );
        }
    }
}
