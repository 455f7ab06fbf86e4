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
/// compressed copy of the whole image is held). Every write error of `out` is returned, also
/// those the encoder's destructors would drop (`Trap`).
pub fn encode_png<C: Deref<Target = [u8]>>(
    out: impl Write,
    image: &ImageBuffer<Rgba<u8>, C>,
    text: &[(&str, &str)],
    compression: PngCompression,
) -> Result<(), png::EncodingError> {
    let trap = Trap::new(out);
    let error = trap.error.clone();
    let encoded = (|| {
        let mut writer =
            png_encoder(trap, image.width(), image.height(), text, compression)?.write_header()?;
        let mut stream = writer.stream_writer_with_size(STREAM_BYTES)?;
        stream.write_all(image.as_raw())?;
        stream.finish()?;
        writer.finish()
    })();
    match take_error(&error) {
        Some(e) => Err(e.into()),
        None => encoded,
    }
}

/// A writer that keeps the first error of the writer it wraps and fails every write after
/// it. png's `StreamWriter::finish` drops its chunk writer, whose `Drop` writes the last
/// IDAT chunk and ignores the error, and an owned `png::Writer` writes IEND in its `Drop`:
/// the image data of a whole small image goes out in that first flush, so on a full disk
/// the encoder reported success over a truncated file (issue 32 item 1). The error is shared
/// so the owner reads it after the encoder is gone.
struct Trap<W> {
    inner: W,
    error: std::sync::Arc<std::sync::Mutex<Option<std::io::Error>>>,
}

impl<W: Write> Trap<W> {
    fn new(inner: W) -> Trap<W> {
        Trap {
            inner,
            error: Default::default(),
        }
    }

    fn check<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        let mut kept = self.error.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = kept.as_ref() {
            // Nothing after a failed write: the file would have a hole.
            return Err(std::io::Error::new(e.kind(), e.to_string()));
        }
        r.map_err(|e| {
            let copy = std::io::Error::new(e.kind(), e.to_string());
            *kept = Some(e);
            copy
        })
    }
}

/// The first error a [`Trap`] kept, if any.
fn take_error(error: &std::sync::Mutex<Option<std::io::Error>>) -> Option<std::io::Error> {
    error.lock().unwrap_or_else(|e| e.into_inner()).take()
}

impl<W: Write> Write for Trap<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.check(Ok(()))?;
        let r = self.inner.write(buf);
        self.check(r)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.check(Ok(()))?;
        let r = self.inner.flush();
        self.check(r)
    }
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
pub struct PngRows<W: Write + 'static = std::fs::File> {
    stream: png::StreamWriter<'static, Trap<W>>,
    /// The first write error of the file ([`Trap`]).
    error: std::sync::Arc<std::sync::Mutex<Option<std::io::Error>>>,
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
        // A handle of its own on the same file; the stream buffers STREAM_BYTES itself, so
        // the file needs no BufWriter (whose drop would lose a write error).
        let file = out.file().try_clone().map_err(|source| PngError::Io {
            path: path.clone(),
            source,
        })?;
        PngRows::to_writer(file, path, width, height, text, compression)
    }
}

impl<W: Write + 'static> PngRows<W> {
    /// Starts a PNG in any writer; `path` names it in errors.
    pub(crate) fn to_writer(
        out: W,
        path: String,
        width: u32,
        height: u32,
        text: &[(&str, &str)],
        compression: PngCompression,
    ) -> Result<Self, PngError> {
        let trap = Trap::new(out);
        let error = trap.error.clone();
        let stream = png_encoder(trap, width, height, text, compression)
            .and_then(|e| e.write_header()?.into_stream_writer_with_size(STREAM_BYTES));
        let mut rows = PngRows {
            stream: match stream {
                Ok(s) => s,
                Err(e) => {
                    return Err(match take_error(&error) {
                        Some(source) => PngError::Io { path, source },
                        None => encode_error(&path, e),
                    })
                }
            },
            error,
            path,
        };
        rows.failed()?;
        Ok(rows)
    }

    /// The first write error, if the file had one.
    fn failed(&mut self) -> Result<(), PngError> {
        match take_error(&self.error) {
            Some(source) => Err(PngError::Io {
                path: self.path.clone(),
                source,
            }),
            None => Ok(()),
        }
    }

    /// Appends whole rows (straight RGBA8, top to bottom).
    pub fn write(&mut self, rows: &[u8]) -> Result<(), PngError> {
        let written = self.stream.write_all(rows);
        self.failed()?;
        written.map_err(|source| PngError::Io {
            path: self.path.clone(),
            source,
        })
    }

    /// Ends the image: writes the last image data and IEND, and returns any write error on
    /// the way (an error too if rows are missing).
    pub fn finish(self) -> Result<(), PngError> {
        let PngRows {
            stream,
            error,
            path,
        } = self;
        // The encoder's last writes happen in destructors that drop their errors: read them
        // from the trap once the stream is gone.
        let finished = stream.finish();
        match take_error(&error) {
            Some(source) => Err(PngError::Io { path, source }),
            None => finished.map_err(|e| encode_error(&path, e)),
        }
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

    /// A writer that takes `left` bytes and then fails, as a full disk does.
    struct FailAfter {
        written: Vec<u8>,
        left: usize,
    }

    impl Write for FailAfter {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.left == 0 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "disk full (test)",
                ));
            }
            let n = buf.len().min(self.left);
            self.written.extend_from_slice(&buf[..n]);
            self.left -= n;
            Ok(n)
        }

        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// Issue 32 item 1: a write that fails at any byte of a PNG fails the encoding, for both
    /// writers (`encode_png`, and `PngRows`, which `render_png` and `write_png` use) and every
    /// compression. The cuts include the image data (which png's stream writer sends in a
    /// flush from a destructor that dropped the error) and IEND (an owned `png::Writer`
    /// writes it in its `Drop`); with room for every byte the file is whole.
    #[test]
    fn a_write_error_at_any_byte_fails_the_png() {
        let mut rng = crate::geometry::cpu::testing::Rng::new(32);
        let image = RgbaImage::from_fn(120, 90, |x, y| {
            let n = rng.next_u64() as u8 & 0x0f;
            image::Rgba([x as u8 ^ n, y as u8, (x + y) as u8, 255])
        });
        let text = [("Software", "vkcurves")];
        let rows = |w: FailAfter, compression| -> (Result<(), PngError>, Vec<u8>) {
            let mut out = std::sync::Arc::new(std::sync::Mutex::new(w));
            let shared = Shared(out.clone());
            let r = PngRows::to_writer(shared, "t.png".into(), 120, 90, &text, compression)
                .and_then(|mut p| {
                    // In bands, as a render writes them.
                    for band in image.as_raw().chunks(120 * 4 * 16) {
                        p.write(band)?;
                    }
                    p.finish()
                });
            let bytes = std::mem::take(
                &mut std::sync::Arc::get_mut(&mut out)
                    .unwrap()
                    .get_mut()
                    .unwrap()
                    .written,
            );
            (r, bytes)
        };
        let mut wrong = Vec::new();
        for compression in [
            PngCompression::Fast,
            PngCompression::Balanced,
            PngCompression::High,
        ] {
            let mut whole = Vec::new();
            encode_png(&mut whole, &image, &text, compression).unwrap();
            let len = whole.len();
            assert!(len > 1000, "{len} bytes");
            let (r, bytes) = rows(
                FailAfter {
                    written: Vec::new(),
                    left: len,
                },
                compression,
            );
            r.unwrap();
            assert_eq!(
                bytes, whole,
                "{compression:?}: PngRows and encode_png differ"
            );
            assert_eq!(decode_png(&whole, Path::new("t.png")).unwrap().0, image);
            for cut in [0, 8, 40, len / 2, len - 13, len - 12, len - 1] {
                let mut fail = FailAfter {
                    written: Vec::new(),
                    left: cut,
                };
                match encode_png(&mut fail, &image, &text, compression) {
                    Err(e) if e.to_string().contains("disk full") => {}
                    r => wrong.push(format!(
                        "{compression:?} encode_png, cut at {cut} of {len}: {r:?}"
                    )),
                }
                let fail = FailAfter {
                    written: Vec::new(),
                    left: cut,
                };
                match rows(fail, compression).0 {
                    Err(e) if e.to_string() == "t.png: disk full (test)" => {}
                    r => wrong.push(format!(
                        "{compression:?} PngRows, cut at {cut} of {len}: {r:?}"
                    )),
                }
            }
        }
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }

    /// A writer shared with the test, which reads what was written after the encoder is gone.
    struct Shared(std::sync::Arc<std::sync::Mutex<FailAfter>>);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().write(buf)
        }

        fn flush(&mut self) -> std::io::Result<()> {
            self.0.lock().unwrap().flush()
        }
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
