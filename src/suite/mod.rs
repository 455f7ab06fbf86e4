//! Golden-image suites (`vkcurves test DIR`): every `DIR/**/NAME.toml` is a case, rendered
//! with one renderer and compared with `NAME.png` beside it, or with `NAME@DRIVER.png` where
//! one exists for the driver the run uses ([`driver_tag`]).
//!
//! A case's optional `[test]` table (which rendering ignores) sets its threshold, render
//! options and ignored regions, or names another scene file to draw (`scene = "../x.toml"`)
//! so one scene can be checked several ways without copies; `DIR/vkcurves-test.toml` holds
//! the suite's defaults with the same keys. A case that cannot be read (its `[test]` table,
//! its scene pointer, its scene, its reference) is that case's error and the run goes on.
//! Rendering is serial on the one queue; comparing and PNG encoding run on `jobs` worker
//! threads. [`report`] writes the results as JUnit XML, JSON and an HTML page.

pub mod report;

use crate::draw::frame::{frame_at, FrameStyle};
use crate::draw::RenderOptions;
use crate::gpu::render::Renderer;
use crate::gpu::vk::Context;
use crate::io::png::{decode_png, encode_png, png_header, PngCompression};
use crate::limits::MAX_JOBS;
use crate::scene::{self, Locator, Scene, SceneError};
use crate::suite::compare::{compare, diff_image, Budget, Comparison, Threshold};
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

/// A suite that cannot run: a missing directory, a bad defaults file (file:line:col), no
/// cases. (A broken case is that case's error, not this.)
#[derive(Debug, Error)]
pub enum SuiteError {
    /// A bad setting in the defaults file.
    #[error(transparent)]
    Setting(#[from] SceneError),
    /// The directory or the defaults file cannot be used.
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

/// The driver name as per-driver references spell it (`NAME@DRIVER.png`): `driver_name` as
/// `vkcurves info` shows it (`VkPhysicalDeviceDriverProperties::driverName`), lower-cased,
/// each run of other characters than ASCII letters and digits one `-`: `llvmpipe`, `radv`,
/// `nvidia`, `intel-open-source-mesa-driver`.
pub fn driver_tag(driver_name: &str) -> String {
    let mut tag = String::new();
    for c in driver_name.chars() {
        if c.is_ascii_alphanumeric() {
            tag.push(c.to_ascii_lowercase());
        } else if !tag.is_empty() && !tag.ends_with('-') {
            tag.push('-');
        }
    }
    let tag = tag.trim_end_matches('-');
    if tag.is_empty() {
        "unknown".into()
    } else {
        tag.into()
    }
}

/// The driver a run renders with: what references record, and its tag.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Driver {
    /// What [`DRIVER_KEY`] records: [`crate::DeviceInfo::driver_description`],
    /// "DEVICE, DRIVER_NAME DRIVER_INFO".
    pub description: String,
    /// The driver name alone (`llvmpipe`, `radv`, `NVIDIA`).
    pub name: String,
    /// [`driver_tag`] of the name.
    pub tag: String,
}

impl Driver {
    /// The driver of `ctx`.
    pub fn of(ctx: &Context) -> Driver {
        let info = ctx.info();
        Driver::new(info.driver_description(), &info.driver_name)
    }

    /// A driver from its description and name (tests forge other drivers with it).
    pub fn new(description: String, name: &str) -> Driver {
        Driver {
            description,
            name: name.into(),
            tag: driver_tag(name),
        }
    }

    /// Whether a reference whose [`DRIVER_KEY`] chunk reads `recorded` was made with this
    /// driver (whatever its version): the chunk is "DEVICE, DRIVER_NAME DRIVER_INFO", and
    /// the device name may hold commas, so the driver name is matched as `, NAME ` in it.
    pub fn made(&self, recorded: &str) -> bool {
        let want = format!(", {} ", self.name.to_lowercase());
        recorded.to_lowercase().contains(&want)
    }
}

pub mod compare;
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

pub use discover::{case_scene, discover, filter_matches, tidy_path, Case, Shard, Suite};
pub use result::{
    bless_command, CaseResult, Measure, Outcome, Picture, Pictures, ReferenceUsed, Summary,
};
pub use run::{clear_failure_images, run, BlessMode, RunOptions, FAILURE_KINDS};
use settings::*;
pub use settings::{Metric, Region, Settings, DEFAULT_FLIP_THRESHOLD};

/// Whether `metric` is available in this build.
pub fn metric_available(metric: Metric) -> bool {
    metric == Metric::Tolerance || cfg!(feature = "flip")
}

#[cfg(test)]
mod tests;
