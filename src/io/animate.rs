//! Animation: de Casteljau's construction at t ([`construction`], [`de_casteljau`]), the
//! frames of a scene as t runs from 0 to 1 ([`frames`], [`frame_at`]), rendered one after another by one [`Renderer`] while another
//! thread encodes them as an APNG (`.png`, loops forever) or a GIF (`.gif`).

pub use crate::draw::frame::{curve_params, frame_at, frame_fraction, frames, Frame, FrameStyle};
use crate::draw::{DrawList, RenderOptions};
pub use crate::geometry::construction::{construction, de_casteljau, Construction};
use crate::gpu::render::{RenderError, Renderer};
use crate::gpu::vk::Context;
use crate::io::png::PngCompression;
use crate::limits::MAX_GIF_FPS;
use crate::scene::{Color, Scene};
use image::RgbaImage;
use std::collections::HashMap;
use std::io::Write;
use std::path::Path;
use thiserror::Error;

/// Default frame count.
pub const DEFAULT_FRAMES: u32 = 60;
/// Default frame rate, frames per second.
pub const DEFAULT_FPS: u32 = 30;

/// Why an animation could not be made.
#[derive(Debug, Error)]
pub enum AnimateError {
    /// Rendering a frame failed.
    #[error("frame {frame}: {source}")]
    Render {
        /// The frame's index.
        frame: u32,
        /// Why.
        source: RenderError,
    },
    /// A frame raised validation messages (with `VKCURVES_VALIDATION`).
    #[error("frame {frame}: {count} Vulkan validation message(s), see above")]
    Validation {
        /// The frame's index.
        frame: u32,
        /// Messages it raised.
        count: usize,
    },
    /// The APNG or GIF encoder failed.
    #[error("encoding {what} failed: {message}")]
    Encode {
        /// "APNG" or "GIF".
        what: &'static str,
        /// The encoder's message.
        message: String,
    },
    /// The image is larger than a GIF can be.
    #[error(
        "a GIF is at most 65535 pixels a side; this one would be {width}x{height}: \
         write an APNG (.png) or render at a smaller scale"
    )]
    GifTooLarge {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// More frames per second than a GIF plays reliably ([`MAX_GIF_FPS`]).
    #[error(
        "a GIF plays at most {MAX_GIF_FPS} frames per second (delays are whole 1/100 s, and \
         browsers slow shorter ones down), got {0}: write an APNG (.png) for more"
    )]
    GifFps(u32),
}

/// The file format, from the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Container {
    /// Animated PNG.
    Apng,
    /// GIF, with one global palette ([`Palette`]).
    Gif,
}

impl Container {
    /// `.png` (APNG) or `.gif`, in any case; None otherwise.
    pub fn for_path(path: &Path) -> Option<Container> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" | "apng" => Some(Container::Apng),
            "gif" => Some(Container::Gif),
            _ => None,
        }
    }
}

/// What to animate and how.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationOptions {
    /// Frames in the animation.
    pub frames: u32,
    /// Frames per second.
    pub fps: u32,
    /// What each frame draws.
    pub style: FrameStyle,
    /// How each frame is rendered.
    pub render: RenderOptions,
    /// PNG compression of APNG frames.
    pub compression: PngCompression,
    /// With `style.construction`, only this curve's construction (None: every curve's).
    pub construction_of: Option<usize>,
}

/// The frames of `options` for `scene`: frame j at fraction `j / (frames - 1)`.
pub fn animation_frames(scene: &Scene, options: &AnimationOptions) -> Vec<Frame> {
    let us: Vec<f32> = (0..options.frames)
        .map(|j| frame_fraction(j, options.frames))
        .collect();
    let mut list = frames(scene, &us, options.style);
    for f in &mut list {
        f.construction_of = options.construction_of;
    }
    list
}

/// GIF delays in 1/100 s for `n` frames at `fps`: each the step of the rounded running total
/// `round(100 (j + 1) / fps) - round(100 j / fps)`, so 30 fps alternates 3 and 4 and any
/// stretch of frames lasts its true time to within 1/100 s.
pub fn gif_delays(n: u32, fps: u32) -> Vec<u16> {
    let at = |j: u32| ((u64::from(j) * 200 + u64::from(fps)) / (2 * u64::from(fps))) as i64;
    (0..n).map(|j| (at(j + 1) - at(j)) as u16).collect()
}

/// How many of the colors `scene`'s frames draw a GIF palette cannot hold exactly (0 for up
/// to 255 or so): those are drawn with the nearest palette entry.
pub fn gif_colors_lost(scene: &Scene, options: &AnimationOptions) -> usize {
    let list = animation_frames(scene, options);
    let mut drawn: Vec<[u8; 3]> = Vec::new();
    for j in [0, list.len() / 2, list.len().saturating_sub(1)] {
        if let Some(frame) = list.get(j) {
            let l = DrawList::for_frame(scene, &options.render, frame);
            drawn.extend(l.batch.descs.iter().map(|d| rgb8(d.color)));
        }
    }
    drawn.push(rgb8(scene.canvas.background));
    drawn.sort_unstable();
    drawn.dedup();
    let palette = Palette::for_frames(scene, &options.render, &list);
    drawn.iter().filter(|c| !palette.colors.contains(c)).count()
}

/// Renders every frame of `scene` with `renderer` and writes the animation to `out`;
/// `on_frame` is called as each frame is encoded. Validation messages (on `ctx`) after any
/// frame are an error. The caller commits the output only on success.
pub fn animate(
    ctx: &Context,
    renderer: &Renderer<'_>,
    scene: &Scene,
    options: &AnimationOptions,
    container: Container,
    out: impl Write + Send,
    on_frame: &(dyn Fn() + Sync),
) -> Result<(), AnimateError> {
    let timings = renderer.timings();
    let list = crate::gpu::timings::time(timings, "sampling", || animation_frames(scene, options));
    let (width, height) = crate::gpu::render::output_size(scene, options.render.scale, u32::MAX)
        .map_err(|source| AnimateError::Render { frame: 0, source })?;
    let gif = match container {
        Container::Apng => None,
        Container::Gif => {
            if options.fps > MAX_GIF_FPS {
                return Err(AnimateError::GifFps(options.fps));
            }
            if width > 65535 || height > 65535 {
                return Err(AnimateError::GifTooLarge { width, height });
            }
            Some(Palette::for_frames(scene, &options.render, &list))
        }
    };
    // Rendering on this thread, encoding on another: a frame's PNG compression overlaps the
    // next frame's render.
    let (send, receive) = std::sync::mpsc::sync_channel::<RgbaImage>(2);
    std::thread::scope(|scope| {
        let encoder = scope.spawn(move || -> Result<(), AnimateError> {
            match gif {
                None => write_apng(out, (width, height), options, receive, on_frame, timings),
                Some(p) => write_gif(
                    out,
                    (width, height),
                    options,
                    &p,
                    receive,
                    (on_frame, timings),
                ),
            }
        });
        let rendered = (|| {
            for (j, frame) in list.iter().enumerate() {
                let j = j as u32;
                let image = renderer
                    .render_frame(scene, &options.render, frame)
                    .map_err(|source| AnimateError::Render { frame: j, source })?;
                let count = ctx.take_validation_messages().len();
                if count > 0 {
                    return Err(AnimateError::Validation { frame: j, count });
                }
                if send.send(image).is_err() {
                    break; // the encoder failed: its error is reported below
                }
            }
            Ok(())
        })();
        drop(send);
        let encoded = encoder.join().expect("the encoder thread does not panic");
        // A render error comes first: the encoder then only saw too few frames.
        rendered.and(encoded)
    })
}

fn encode_error(what: &'static str) -> impl Fn(String) -> AnimateError {
    move |message| AnimateError::Encode { what, message }
}

fn write_apng(
    out: impl Write,
    (width, height): (u32, u32),
    options: &AnimationOptions,
    frames: std::sync::mpsc::Receiver<RgbaImage>,
    on_frame: &(dyn Fn() + Sync),
    timings: Option<&crate::Timings>,
) -> Result<(), AnimateError> {
    let fail = encode_error("APNG");
    let e = |e: png::EncodingError| fail(e.to_string());
    let mut enc = png::Encoder::new(std::io::BufWriter::new(out), width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(match options.compression {
        PngCompression::Fast => png::Compression::Fast,
        PngCompression::Balanced => png::Compression::Balanced,
        PngCompression::High => png::Compression::High,
    });
    if options.compression == PngCompression::Fast {
        enc.set_filter(png::Filter::Sub); // as png_io::encode_png
    }
    // acTL: every frame, played forever (num_plays 0); fcTL: each shown 1/fps s.
    enc.set_animated(options.frames, 0).map_err(e)?;
    enc.set_frame_delay(1, options.fps as u16).map_err(e)?;
    enc.add_text_chunk("Software".into(), "vkcurves".into())
        .map_err(e)?;
    let mut writer = enc.write_header().map_err(e)?;
    let mut written = 0;
    for image in frames {
        crate::gpu::timings::time(timings, "encode", || {
            writer.write_image_data(image.as_raw())
        })
        .map_err(e)?;
        written += 1;
        on_frame();
    }
    if written < options.frames {
        return Err(fail(format!("{written} of {} frames", options.frames)));
    }
    writer.finish().map_err(e)
}

fn write_gif(
    out: impl Write,
    (width, height): (u32, u32),
    options: &AnimationOptions,
    palette: &Palette,
    frames: std::sync::mpsc::Receiver<RgbaImage>,
    (on_frame, timings): (&(dyn Fn() + Sync), Option<&crate::Timings>),
) -> Result<(), AnimateError> {
    let fail = encode_error("GIF");
    let e = |e: gif::EncodingError| fail(e.to_string());
    let mut enc = gif::Encoder::new(
        std::io::BufWriter::new(out),
        width as u16,
        height as u16,
        &palette.flat(),
    )
    .map_err(e)?;
    enc.set_repeat(gif::Repeat::Infinite).map_err(e)?;
    let delays = gif_delays(options.frames, options.fps);
    let mut cache = HashMap::new();
    let mut written = 0;
    for (image, delay) in frames.into_iter().zip(delays) {
        let encoding = crate::gpu::timings::stage(timings, "encode");
        // Runs of one color (the background, mostly) skip the lookup.
        let mut last = None;
        let indices: Vec<u8> = image
            .pixels()
            .map(|p| match last {
                Some((px, i)) if px == p.0 => i,
                _ => {
                    let i = palette.index(p.0, &mut cache);
                    last = Some((p.0, i));
                    i
                }
            })
            .collect();
        enc.write_frame(&gif::Frame {
            width: width as u16,
            height: height as u16,
            delay,
            // Transparent pixels show what is under them: clear each frame first.
            dispose: if palette.transparent.is_some() {
                gif::DisposalMethod::Background
            } else {
                gif::DisposalMethod::Keep
            },
            transparent: palette.transparent,
            buffer: std::borrow::Cow::Owned(indices),
            ..gif::Frame::default()
        })
        .map_err(e)?;
        drop(encoding);
        written += 1;
        on_frame();
    }
    if written < options.frames {
        return Err(fail(format!("{written} of {} frames", options.frames)));
    }
    enc.into_inner()
        .map_err(e)?
        .flush()
        .map_err(|x| fail(x.to_string()))
}

/// A GIF's global palette that keeps the scene's colors exactly: the background and every
/// color drawn (curves, ghosts, overlays, construction, marker) first, then the
/// anti-aliasing blends of each with the background, evenly spaced in the rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Palette {
    /// The palette, at most 256 entries (with a translucent background the last is the
    /// transparent one).
    pub colors: Vec<[u8; 3]>,
    /// The index of transparent pixels, when the background is translucent.
    pub transparent: Option<u8>,
}

fn rgb8(c: Color) -> [u8; 3] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [q(c[0]), q(c[1]), q(c[2])]
}

impl Palette {
    /// From the colors the first, middle and last frames draw (every frame draws the same
    /// ones, less those of pieces of no length).
    pub fn for_frames(scene: &Scene, options: &RenderOptions, frames: &[Frame]) -> Palette {
        let mut drawn = Vec::new();
        let picks = [0, frames.len() / 2, frames.len().saturating_sub(1)];
        for &j in picks.iter().filter(|&&j| j < frames.len()) {
            let list = DrawList::for_frame(scene, options, &frames[j]);
            drawn.extend(list.batch.descs.iter().map(|d| d.color));
        }
        Palette::new(scene.canvas.background, &drawn)
    }

    /// The palette for `background` and the colors `drawn`: the background, then each drawn
    /// color once, then blends of each with the background in the entries left.
    pub fn new(background: Color, drawn: &[Color]) -> Palette {
        let transparent = background[3] < 1.0;
        let size = if transparent { 255 } else { 256 };
        let bg = rgb8(background);
        let mut colors = vec![bg];
        for &c in drawn {
            let c = rgb8(c);
            if !colors.contains(&c) && colors.len() < size {
                colors.push(c);
            }
        }
        let keys = colors.len();
        if keys > 1 {
            let levels = (size - keys) / (keys - 1);
            for k in 1..keys {
                let c = colors[k];
                for i in 1..=levels {
                    let f = i as f32 / (levels + 1) as f32;
                    let mix = |a: u8, b: u8| (f32::from(a) * (1.0 - f) + f32::from(b) * f).round();
                    let m = [0, 1, 2].map(|ch| mix(bg[ch], c[ch]) as u8);
                    if !colors.contains(&m) {
                        colors.push(m);
                    }
                }
            }
        }
        let transparent = transparent.then(|| {
            colors.push(bg);
            (colors.len() - 1) as u8
        });
        Palette {
            colors,
            transparent,
        }
    }

    /// `[r, g, b, ...]`, padded to a power of two as GIF needs.
    pub fn flat(&self) -> Vec<u8> {
        let n = self.colors.len().next_power_of_two().max(2);
        let mut v: Vec<u8> = self.colors.iter().flatten().copied().collect();
        v.resize(3 * n, 0);
        v
    }

    /// The nearest palette entry to a straight-alpha pixel (alpha under half: transparent,
    /// where the palette has transparency).
    pub fn index(&self, px: [u8; 4], cache: &mut HashMap<[u8; 4], u8>) -> u8 {
        if let Some(t) = self.transparent.filter(|_| px[3] < 128) {
            return t;
        }
        let solid = self.transparent.map_or(self.colors.len(), usize::from);
        *cache.entry(px).or_insert_with(|| {
            let d = |c: &[u8; 3]| {
                (0..3)
                    .map(|i| (i32::from(c[i]) - i32::from(px[i])).pow(2))
                    .sum::<i32>()
            };
            (0..solid)
                .min_by_key(|&i| d(&self.colors[i]))
                .expect("a palette has the background") as u8
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gif_delays_average_the_frame_rate() {
        let d = gif_delays(30, 30);
        assert!(d.iter().all(|&x| x == 3 || x == 4), "{d:?}");
        assert_eq!(d.iter().map(|&x| u32::from(x)).sum::<u32>(), 100);
        assert_eq!(gif_delays(3, 25), vec![4, 4, 4]);
        // Any run of frames lasts its true time within 1/100 s.
        let d = gif_delays(60, 24);
        for j in 0..60 {
            let sum: u32 = d[..j].iter().map(|&x| u32::from(x)).sum();
            let exact = 100.0 * j as f64 / 24.0;
            assert!(
                (f64::from(sum) - exact).abs() <= 0.5,
                "{j}: {sum} vs {exact}"
            );
        }
    }

    /// Every drawn color is in the palette exactly; blends sit between them and the
    /// background; a translucent background gets a transparent index.
    #[test]
    fn palette_keeps_scene_colors() {
        let bg = [1.0, 1.0, 1.0, 1.0];
        let drawn = [[0.122, 0.467, 0.706, 1.0], crate::draw::MARKER_COLOR];
        let p = Palette::new(bg, &drawn);
        assert!(
            p.colors.len() <= 256 && p.colors.len() > 200,
            "{}",
            p.colors.len()
        );
        let mut cache = HashMap::new();
        for c in drawn {
            let q = rgb8(c);
            let i = p.index([q[0], q[1], q[2], 255], &mut cache);
            assert_eq!(p.colors[usize::from(i)], q);
        }
        assert_eq!(p.index([255, 255, 255, 255], &mut cache), 0);
        assert_eq!(p.transparent, None);
        assert_eq!(p.flat().len(), 3 * 256);
        let t = Palette::new([1.0, 1.0, 1.0, 0.0], &drawn);
        let ti = t.transparent.unwrap();
        assert_eq!(t.index([0, 0, 0, 0], &mut HashMap::new()), ti);
        assert_ne!(t.index([255, 255, 255, 255], &mut HashMap::new()), ti);
    }

    #[test]
    fn containers_from_extensions() {
        assert_eq!(
            Container::for_path(Path::new("a.PNG")),
            Some(Container::Apng)
        );
        assert_eq!(
            Container::for_path(Path::new("a.gif")),
            Some(Container::Gif)
        );
        assert_eq!(Container::for_path(Path::new("a.webp")), None);
    }
}
