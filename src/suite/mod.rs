//! Golden-image suites (`vkcurves test DIR`): every `DIR/**/NAME.toml` is a case, rendered
//! with one renderer and compared with `NAME.png` beside it.
//!
//! A case's optional `[test]` table (which rendering ignores) sets its threshold and render
//! options, or names another scene file to draw (`scene = "../x.toml"`) so one scene can be
//! checked several ways without copies; `DIR/vkcurves-test.toml` holds the suite's defaults
//! with the same keys. Rendering is serial on the one queue; comparing and PNG encoding run
//! on `jobs` worker threads. [`report`] writes the results as JUnit XML and an HTML page.

pub mod report;

use crate::compare::{compare, diff_image, Budget, Comparison, Threshold};
use crate::construction::{frame_at, FrameStyle};
use crate::limits::MAX_JOBS;
use crate::png_io::{decode_png, encode_png, png_size, PngCompression};
use crate::render::{RenderOptions, Renderer};
use crate::scene::{self, Locator, Scene, SceneError};
use crate::vk::Context;
use image::RgbaImage;
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;
use thiserror::Error;
use toml::Spanned;

/// The suite's defaults, in the suite's top directory.
pub const DEFAULTS_FILE: &str = "vkcurves-test.toml";
/// The text chunk that records the driver a reference was made with.
pub const DRIVER_KEY: &str = "vkcurves-driver";

/// A suite that cannot run: a missing directory, a bad setting (file:line:col), no cases.
#[derive(Debug, Error)]
pub enum SuiteError {
    /// A bad setting in a case's `[test]` table or the defaults file.
    #[error(transparent)]
    Setting(#[from] SceneError),
    /// The directory, a case or a reference cannot be used.
    #[error("{path}: {message}")]
    Setup {
        /// The file or directory.
        path: String,
        /// What is wrong with it.
        message: String,
    },
}

fn setup(path: &Path, message: impl Into<String>) -> SuiteError {
    SuiteError::Setup {
        path: path.display().to_string(),
        message: message.into(),
    }
}

mod discover;
#[cfg(feature = "flip")]
#[path = "flip.rs"]
pub mod flip;
#[cfg(not(feature = "flip"))]
#[path = "flip_off.rs"]
pub mod flip;
mod result;
mod run;
mod settings;

pub use discover::{discover, filter_matches, Case, Suite};
pub use result::{bless_command, CaseResult, Measure, Outcome, Picture, Pictures, Summary};
pub use run::{clear_failure_images, run, RunOptions, FAILURE_KINDS};
use settings::*;
pub use settings::{Metric, Settings, DEFAULT_FLIP_THRESHOLD};

/// Whether `metric` is available in this build.
pub fn metric_available(metric: Metric) -> bool {
    metric == Metric::Tolerance || cfg!(feature = "flip")
}

#[cfg(test)]
mod tests;
