//! Files in and out: PNG images (with text chunks), evaluation results as CSV or NumPy
//! `.npy`, and outputs written atomically (a temporary file beside the target, renamed on
//! success, so a failure leaves the target as it was).

pub use crate::output_file::{remove_unfinished, OutputError, OutputFile};
pub use crate::png_io::{
    decode_png, encode_png, read_png, write_png, write_png_atomic, PngCompression, PngError,
    PngRows,
};
pub use crate::samples_io::{write_csv, write_npy};
