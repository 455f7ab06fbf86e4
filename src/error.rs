//! [`Error`]: any failure of the library, for callers that do not need to tell them apart.
//! Each part has its own typed error; this one wraps them, so `?` works across parts.

use thiserror::Error;

/// Any error of vkcurves. The messages say what is wrong with the value (a scene's
/// `file:line:col`, a limit and the value over it), never which command-line flag to change.
///
/// ```
/// fn load_and_check(text: &str) -> Result<usize, vkcurves::Error> {
///     let scene = vkcurves::Scene::parse(text, "s.toml")?; // a SceneError becomes an Error
///     Ok(vkcurves::Samples::cpu(&[(&scene.curves[0].curve, 8)], false)?.curve_count())
/// }
/// assert!(matches!(load_and_check("nonsense"), Err(vkcurves::Error::Scene(_))));
/// ```
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// The Vulkan engine: no driver or device, a failed call, out of memory.
    #[error(transparent)]
    Vulkan(#[from] crate::VkError),
    /// A scene file that cannot be read or is not valid.
    #[error(transparent)]
    Scene(#[from] crate::SceneError),
    /// A curve's points do not make a curve of its kind.
    #[error(transparent)]
    Curve(#[from] crate::CurveError),
    /// An evaluation that cannot be planned (a sample count or budget).
    #[error(transparent)]
    Plan(#[from] crate::PlanError),
    /// A batch that cannot be evaluated.
    #[error(transparent)]
    Eval(#[from] crate::EvalError),
    /// A scene that cannot be rendered with these options.
    #[error(transparent)]
    Render(#[from] crate::RenderError),
    /// Writing or reading a PNG.
    #[error(transparent)]
    Png(#[from] crate::io::PngError),
    /// An output file.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// An animation that cannot be written.
    #[error(transparent)]
    Animate(#[from] crate::io::animate::AnimateError),
    /// An I/O failure elsewhere.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}
