//! PNG files: atomic writes (temporary file + rename) with optional text chunks, and reading
//! an image with its text chunks.

use image::RgbaImage;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum PngError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: not a readable PNG: {message}")]
    Decode { path: String, message: String },
    #[error("{path}: encoding PNG failed: {message}")]
    Encode { path: String, message: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PngError + '_ {
    move |source| PngError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes `image` to `path` atomically: the PNG goes to a temporary file beside it, which is
/// renamed over `path` only once complete. On failure `path` is untouched and no temporary
/// file remains. `text` becomes tEXt chunks (keyword, value).
pub fn write_png_atomic(
    path: &Path,
    image: &RgbaImage,
    text: &[(&str, &str)],
) -> Result<(), PngError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| PngError::Io {
        path: path.display().to_string(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file path"),
    })?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result =
        write_png(&tmp, image, text).and_then(|()| std::fs::rename(&tmp, path).map_err(io(path)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn write_png(path: &Path, image: &RgbaImage, text: &[(&str, &str)]) -> Result<(), PngError> {
    let file = std::fs::File::create(path).map_err(io(path))?;
    let mut w = BufWriter::new(file);
    let enc_err = |e: png::EncodingError| PngError::Encode {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    {
        let mut enc = png::Encoder::new(&mut w, image.width(), image.height());
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::High);
        for (k, v) in text {
            enc.add_text_chunk(k.to_string(), v.to_string())
                .map_err(enc_err)?;
        }
        let mut writer = enc.write_header().map_err(enc_err)?;
        writer.write_image_data(image.as_raw()).map_err(enc_err)?;
        writer.finish().map_err(enc_err)?;
    }
    w.flush().map_err(io(path))?;
    w.get_ref().sync_all().map_err(io(path))?;
    Ok(())
}

/// Reads a PNG as RGBA8 and its tEXt chunks.
pub fn read_png(path: &Path) -> Result<(RgbaImage, Vec<(String, String)>), PngError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    let decode = |m: String| PngError::Decode {
        path: path.display().to_string(),
        message: m,
    };
    let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .map_err(|e| decode(e.to_string()))?
        .to_rgba8();
    let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
    let reader = decoder.read_info().map_err(|e| decode(e.to_string()))?;
    let text = reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .map(|t| (t.keyword.clone(), t.text.clone()))
        .collect();
    Ok((image, text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_round_trip_and_failure_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("vkcurves-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.png");
        let img = RgbaImage::from_fn(3, 2, |x, y| {
            image::Rgba([x as u8 * 80, y as u8 * 100, 7, 255])
        });
        write_png_atomic(&path, &img, &[("vkcurves-driver", "test driver")]).unwrap();
        let (back, text) = read_png(&path).unwrap();
        assert_eq!(back, img);
        assert_eq!(
            text,
            vec![("vkcurves-driver".to_string(), "test driver".to_string())]
        );
        // Writing into a missing directory fails and leaves the old file and no temp file.
        let bad = dir.join("missing").join("b.png");
        assert!(write_png_atomic(&bad, &img, &[]).is_err());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.png")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
