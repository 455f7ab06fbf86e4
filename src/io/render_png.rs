//! A render streamed into a PNG: the renderer's bands encoded as they come
//! ([`Renderer::render_png`]). Here, above the engine, so that the engine needs no encoder.

use crate::draw::frame::Frame;
use crate::draw::{DrawList, RenderOptions};
use crate::gpu::render::ImageView;
use crate::io::output_file::OutputFile;
use crate::io::png::{PngCompression, PngRows};
use crate::scene::Scene;
use crate::Renderer;

impl Renderer<'_> {
    /// Renders `scene` (or, given `frame`, one frame of its animation) as a PNG into `out`,
    /// encoded band by band as the rasterizer finishes them: the image is never held whole,
    /// on the GPU side or the host's, so memory stays near the lists and samples.
    ///
    /// ```
    /// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
    /// # let scene = vkcurves::Scene::parse(
    /// #     "[canvas]\nwidth = 40\nheight = 30\nview = { left = 0.0, right = 4.0, bottom = 0.0, top = 3.0 }\n[[curve]]\nkind = \"line\"\npoints = [[0, 0], [4, 3]]\n",
    /// #     "s.toml",
    /// # )?;
    /// let renderer = vkcurves::Renderer::new(&ctx)?;
    /// let path = std::env::temp_dir().join("line-streamed.png");
    /// let mut out = vkcurves::io::OutputFile::create(&path)?;
    /// let options = vkcurves::RenderOptions::default();
    /// renderer.render_png(&scene, &options, None, &mut out, &[], vkcurves::io::PngCompression::Fast)?;
    /// out.commit()?;
    /// assert!(vkcurves::io::read_png(&path)?.0 == renderer.render(&scene, &options)?);
    /// # Ok::<(), vkcurves::Error>(())
    /// ```
    pub fn render_png(
        &self,
        scene: &Scene,
        options: &RenderOptions,
        frame: Option<&Frame>,
        out: &mut OutputFile,
        text: &[(&str, &str)],
        compression: PngCompression,
    ) -> Result<(), crate::Error> {
        let list = || match frame {
            None => DrawList::for_scene(scene, options),
            Some(f) => DrawList::for_frame(scene, options, f),
        };
        let mut png: Option<PngRows> = None;
        let mut failed = None;
        let timings = self.timings();
        let mut sink = |height: u32, rows: ImageView<'_>| {
            let _t = crate::gpu::timings::stage(timings, "encode");
            let written = match &mut png {
                Some(p) => p.write(rows.as_raw()),
                None => PngRows::new(out, rows.width(), height, text, compression)
                    .and_then(|p| png.insert(p).write(rows.as_raw())),
            };
            written.map_err(|e| failed = Some(e)).is_ok()
        };
        self.render_list(scene, options, &list, &mut sink)?;
        if let Some(e) = failed {
            return Err(e.into());
        }
        let png = png.expect("a render draws at least one row");
        Ok(crate::gpu::timings::time(timings, "encode", || {
            png.finish()
        })?)
    }
}
