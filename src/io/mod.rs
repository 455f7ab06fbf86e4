//! Files in and out: PNG images (with text chunks), evaluation results as CSV or NumPy
//! `.npy`, and outputs written atomically (a temporary file beside the target, renamed on
//! success, so a failure leaves the target as it was).
//!
//! Layer 5, io: above the engine (the renderer's PNG stream and `vkcurves animate`'s frames
//! are written here), below the golden suites.

pub mod animate;
pub(crate) mod output_file;
pub(crate) mod png;
mod points_csv;
mod render_png;
pub(crate) mod samples;

pub use crate::io::output_file::{remove_unfinished, OutputError, OutputFile};
pub use crate::io::png::{
    decode_png, encode_png, read_png, write_png, write_png_atomic, PngCompression, PngError,
    PngRows,
};
pub use crate::io::points_csv::{parse_points_csv, PointsCsvError};
pub use crate::io::samples::{write_csv, write_npy};
