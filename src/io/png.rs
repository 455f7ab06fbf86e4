//! PNG files: atomic writes (temporary file + rename) with optional text chunks, and reading
//! an image with its text chunks.

use crate::io::output_file::{OutputError, OutputFile};
use crate::limits::MAX_PIXELS;
use image::{ImageBuffer, Rgba, RgbaImage};
use std::io::Write;
use std::ops::Deref;
use std::path::Path;
use thiserror::Error;

/// Why a PNG could not be read or written.
#[derive(Debug, Error)]
pub enum PngError {
    /// Reading or writing the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file's path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// The file is not a PNG the decoder reads.
    #[error("{path}: not a readable PNG: {message}")]
    Decode {
        /// The file's path.
        path: String,
        /// The decoder's message.
        message: String,
    },
    /// The image has more pixels than [`MAX_PIXELS`]: refused before decoding (a small file
    /// can hold a huge image).
    #[error("{path}: the image is {width}x{height} pixels, more than the limit of {MAX_PIXELS} pixels per image")]
    TooLarge {
        /// The file's path.
        path: String,
        /// Width in its header.
        width: u32,
        /// Height in its header.
        height: u32,
    },
    /// Encoding failed.
    #[error("{path}: encoding PNG failed: {message}")]
    Encode {
        /// The output's path.
        path: String,
        /// The encoder's message.
        message: String,
    },
    /// Writing the output failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PngError + '_ {
    move |source| PngError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// How hard to compress PNGs. Measured on a 2048x2048 render of 5,000 thin curves (lavapipe
/// machine, `cargo bench --bench perf`): see the README's performance table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PngCompression {
    /// fdeflate and the Sub filter: tens of milliseconds for a large image, files somewhat
    /// larger.
    #[default]
    Fast,
    /// zlib-style default level.
    Balanced,
    /// Smallest files, seconds for a large image: what the golden references use.
    High,
}

impl PngCompression {
    fn to_png(self) -> png::Compression {
        match self {
            PngCompression::Fast => png::Compression::Fast,
            PngCompression::Balanced => png::Compression::Balanced,
            PngCompression::High => png::Compression::High,
        }
    }
}

/// Writes `image` to `path` atomically ([`OutputFile`]): on failure `path` is untouched and
/// no temporary file remains. `text` becomes tEXt chunks (keyword, value).
pub fn write_png_atomic<C: Deref<Target = [u8]>>(
    path: &Path,
    image: &ImageBuffer<Rgba<u8>, C>,
    text: &[(&str, &str)],
    compression: PngCompression,
) -> Result<(), PngError> {
    let mut out = OutputFile::create(path)?;
    write_png(&mut out, image, text, compression)?;
    out.commit()?;
    Ok(())
}

/// Writes `image` into an [`OutputFile`] opened before the work that made it.
pub fn write_png<C: Deref<Target = [u8]>>(
    out: &mut OutputFile,
    image: &ImageBuffer<Rgba<u8>, C>,
    text: &[(&str, &str)],
    compression: PngCompression,
) -> Result<(), PngError> {
    let mut rows = PngRows::new(out, image.width(), image.height(), text, compression)?;
    rows.write(image.as_raw())?;
    rows.finish()
}

/// Encodes `image` as PNG into `out`, streamed a few rows at a time (no filtered or
/// compressed copy of the whole image is held).
pub fn encode_png<C: Deref<Target = [u8]>>(
    out: impl Write,
    image: &ImageBuffer<Rgba<u8>, C>,
    text: &[(&str, &str)],
    compression: PngCompression,
) -> Result<(), png::EncodingError> {
    let mut writer =
        png_encoder(out, image.width(), image.height(), text, compression)?.write_header()?;
    let mut stream = writer.stream_writer_with_size(STREAM_BYTES)?;
    stream.write_all(image.as_raw())?;
    stream.finish()?;
    writer.finish()
}

/// Bytes the PNG stream buffers before it compresses and writes a chunk.
const STREAM_BYTES: usize = 1 << 20;

/// A PNG encoder of straight RGBA8 into `out`, with its text chunks.
fn png_encoder<W: Write>(
    out: W,
    width: u32,
    height: u32,
    text: &[(&str, &str)],
    compression: PngCompression,
) -> Result<png::Encoder<'static, W>, png::EncodingError> {
    let mut enc = png::Encoder::new(out, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(compression.to_png());
    if compression == PngCompression::Fast {
        // The fixed Sub filter instead of the adaptive choice per row: measured on the
        // 5,000-cubic benchmark image, 26 ms instead of 47 ms and 2% smaller.
        enc.set_filter(png::Filter::Sub);
    }
    for (k, v) in text {
        enc.add_text_chunk(k.to_string(), v.to_string())?;
    }
    Ok(enc)
}

/// A PNG written into an [`OutputFile`] a band of rows at a time, as a renderer finishes them
/// ([`crate::Renderer::render_png`]): only the stream's buffer is held, never the image.
pub struct PngRows {
    stream: png::StreamWriter<'static, std::fs::File>,
    path: String,
}

impl PngRows {
    /// Starts a `width` x `height` PNG in `out` (commit `out` after [`PngRows::finish`]).
    pub fn new(
        out: &mut OutputFile,
        width: u32,
        height: u32,
        text: &[(&str, &str)],
        compression: PngCompression,
    ) -> Result<Self, PngError> {
        let path = out.path().display().to_string();
        let io = |source| PngError::Io {
            path: path.clone(),
            source,
        };
        // A handle of its own on the same file; the stream buffers STREAM_BYTES itself, so
        // the file needs no BufWriter (whose drop would lose a write error).
        let file = out.file().try_clone().map_err(io)?;
        let stream = png_encoder(file, width, height, text, compression)
            .and_then(|e| e.write_header()?.into_stream_writer_with_size(STREAM_BYTES))
            .map_err(|e| encode_error(&path, e))?;
        Ok(PngRows { stream, path })
    }

    /// Appends whole rows (straight RGBA8, top to bottom).
    pub fn write(&mut self, rows: &[u8]) -> Result<(), PngError> {
        self.stream.write_all(rows).map_err(|source| PngError::Io {
            path: self.path.clone(),
            source,
        })
    }

    /// Ends the image (an error if rows are missing).
    pub fn finish(self) -> Result<(), PngError> {
        let path = self.path;
        self.stream.finish().map_err(|e| encode_error(&path, e))
    }
}

fn encode_error(path: &str, e: png::EncodingError) -> PngError {
    PngError::Encode {
        path: path.to_string(),
        message: e.to_string(),
    }
}

/// Reads a PNG as RGBA8 and its tEXt chunks.
pub fn read_png(path: &Path) -> Result<(RgbaImage, Vec<(String, String)>), PngError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    decode_png(&bytes, path)
}

/// A PNG's tEXt chunks, (keyword, text).
pub(crate) type TextChunks = Vec<(String, String)>;

/// A PNG's width and height and the tEXt chunks before its pixels, from its header alone:
/// no pixel is decoded.
pub(crate) fn png_header(bytes: &[u8], path: &Path) -> Result<((u32, u32), TextChunks), PngError> {
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .map_err(|e| PngError::Decode {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    let text = reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .map(|t| (t.keyword.clone(), t.text.clone()))
        .collect();
    Ok((reader.info().size(), text))
}

/// Decodes PNG bytes (read from `path`, which errors name) as RGBA8 and its tEXt chunks. The
/// header is read first: an image of more than [`MAX_PIXELS`] pixels is refused before any
/// pixel is decoded.
pub fn decode_png(
    bytes: &[u8],
    path: &Path,
) -> Result<(RgbaImage, Vec<(String, String)>), PngError> {
    let ((width, height), text) = png_header(bytes, path)?;
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(PngError::TooLarge {
            path: path.display().to_string(),
            width,
            height,
        });
    }
    let decode = |m: String| PngError::Decode {
        path: path.display().to_string(),
        message: m,
    };
    let image = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| decode(e.to_string()))?
        .to_rgba8();
    Ok((image, text))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mutated reference PNGs (bytes flipped, cut, inserted) decode or fail with an error;
    /// they never panic.
    #[test]
    fn mutated_pngs_never_panic() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/golden/kind-line.png"
        ));
        let original = std::fs::read(path).unwrap();
        let mut rng = crate::geometry::cpu::testing::Rng::new(5);
        let (mut ok, mut errors) = (0, 0);
        for _ in 0..1500 {
            let mut bytes = original.clone();
            for _ in 0..1 + rng.next_u64() % 3 {
                let at = (rng.next_u64() as usize) % bytes.len();
                match rng.next_u64() % 3 {
                    0 => bytes[at] ^= 1 << (rng.next_u64() % 8),
                    1 => bytes.truncate(at.max(1)),
                    _ => bytes.insert(at, rng.next_u64() as u8),
                }
            }
            crate::testing::fuzzing::png(&bytes);
            match decode_png(&bytes, path) {
                Ok(_) => ok += 1,
                Err(_) => errors += 1,
            }
        }
        assert!(errors > 500, "{ok} decoded, {errors} errors");
    }

    /// A grayscale PNG of zeros, streamed row by row: 16384x16384 is about 260 KB that would
    /// decode to 1.3 GB (256 MiB of gray, then 1 GiB as RGBA8).
    fn zeros_png(width: u32, height: u32) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::High);
        enc.set_filter(png::Filter::NoFilter);
        let mut writer = enc.write_header().unwrap();
        let mut rows = writer.stream_writer().unwrap();
        let row = vec![0u8; width as usize];
        for _ in 0..height {
            rows.write_all(&row).unwrap();
        }
        rows.finish().unwrap();
        writer.finish().unwrap();
        out
    }

    /// A decompression bomb: its header gives its size, and decoding refuses it in one line
    /// before any pixel is decoded (undecoded, it took 1.3 GB and seconds). One pixel over
    /// the limit is refused; a small image still decodes.
    #[test]
    fn huge_images_are_refused_before_decoding() {
        let path = Path::new("bomb.png");
        let bomb = zeros_png(16384, 16384);
        assert!(bomb.len() < 1 << 20, "{} bytes", bomb.len());
        assert_eq!(png_header(&bomb, path).unwrap().0, (16384, 16384));
        // (`err()`: a decoded bomb is not printed.)
        let e = decode_png(&bomb, path).err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some(
                "bomb.png: the image is 16384x16384 pixels, more than the limit of 67108864 \
                 pixels per image"
            )
        );
        let over = zeros_png(8193, 8192);
        let e = decode_png(&over, path).err().map(|e| e.to_string());
        assert!(e.is_some_and(|e| e.contains("8193x8192 pixels, more than the limit")));
        let (small, _) = decode_png(&zeros_png(3, 2), path).unwrap();
        assert_eq!(
            small,
            RgbaImage::from_pixel(3, 2, image::Rgba([0, 0, 0, 255]))
        );
    }

    #[test]
    fn atomic_write_round_trip_and_failure_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("vkcurves-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.png");
        let img = RgbaImage::from_fn(3, 2, |x, y| {
            image::Rgba([x as u8 * 80, y as u8 * 100, 7, 255])
        });
        write_png_atomic(
            &path,
            &img,
            &[("vkcurves-driver", "test driver")],
            PngCompression::High,
        )
        .unwrap();
        let (back, text) = read_png(&path).unwrap();
        assert_eq!(back, img);
        assert_eq!(
            text,
            vec![("vkcurves-driver".to_string(), "test driver".to_string())]
        );
        // Writing into a missing directory fails and leaves the old file and no temp file.
        let bad = dir.join("missing").join("b.png");
        assert!(write_png_atomic(&bad, &img, &[], PngCompression::Fast).is_err());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.png")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
