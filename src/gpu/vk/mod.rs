//! The Vulkan engine: raw Vulkan 1.3 through ash, memory through gpu-allocator.
//!
//! All `unsafe` Vulkan code of the crate lives under this module, behind RAII types that borrow
//! the [`Context`] they were made from (so they cannot outlive it) and free themselves in Drop.
//! One file per object family: `context` (instance, device, queue, allocator), `debug`
//! (validation messenger), [`buffer`], [`image`], `command` (one-shot submissions),
//! `pipeline` (shader modules, layouts, pipelines), `timestamps` (GPU timestamp queries), and
//! [`conv`] (pure conversions).

pub mod buffer;
pub(crate) mod command;
pub(crate) mod context;
pub mod conv;
pub(crate) mod debug;
pub mod image;
pub(crate) mod pipeline;
pub(crate) mod timestamps;

pub use buffer::Buffer;
pub(crate) use context::Context;
pub use image::Image;

use ash::vk;
use thiserror::Error;

/// What went wrong in the engine, naming the Vulkan call where one failed.
///
/// ```
/// let e = vkcurves::VkError::MissingFeature("sampleRateShading");
/// assert_eq!(e.to_string(), "the device lacks sampleRateShading, which vkcurves needs");
/// ```
#[derive(Debug, Error)]
pub enum VkError {
    /// The loader library itself is missing.
    #[error(
        "could not load the Vulkan loader (libvulkan.so.1): {0}. \
         Install it and a driver: apt-get install -y libvulkan1 mesa-vulkan-drivers"
    )]
    Loader(#[from] ash::LoadingError),
    /// The loader found no usable driver (`vkCreateInstance` failed).
    #[error(
        "no Vulkan driver could be loaded ({0}). Install one, e.g. the software driver \
         lavapipe: apt-get install -y mesa-vulkan-drivers; VK_DRIVER_FILES picks a driver"
    )]
    NoDriver(vk::Result),
    /// A Vulkan call failed.
    #[error("{call} failed: {result}")]
    Call {
        /// The call's name, e.g. `vkCreateBuffer`.
        call: &'static str,
        /// What it returned.
        result: vk::Result,
    },
    /// No device has what vkcurves needs.
    #[error(
        "no Vulkan 1.3 device with a graphics+compute queue was found. For the software \
         driver lavapipe: apt-get install -y mesa-vulkan-drivers"
    )]
    NoDevice,
    /// [`ContextOptions::device`](crate::ContextOptions::device) matched no usable device.
    #[error(
        "no Vulkan device could be chosen{}: {reason}; devices: {available}",
        if selector.is_empty() { String::new() } else { format!(" for {selector:?}") }
    )]
    DeviceNotFound {
        /// The device selector, empty when none was given.
        selector: String,
        /// Why nothing matched.
        reason: String,
        /// The devices there are, for the message.
        available: String,
    },
    /// Validation was asked for (`VKCURVES_VALIDATION`) but the layer is not installed.
    #[error(
        "validation was requested but the layer VK_LAYER_KHRONOS_validation is not \
         installed: apt-get install -y vulkan-validationlayers"
    )]
    NoValidationLayer,
    /// An on/off environment variable holds something else.
    #[error("{var}={value:?}: use 1, true, yes or on to turn it on, 0, false, no or off for off (any case)")]
    BadSwitch {
        /// The variable's name.
        var: &'static str,
        /// Its value.
        value: String,
    },
    /// A device feature or format vkcurves needs is missing.
    #[error("the device lacks {0}, which vkcurves needs")]
    MissingFeature(&'static str),
    /// A texel buffer would exceed `maxTexelBufferElements`.
    #[error(
        "{elements} texels in one texel buffer, more than this device's \
         maxTexelBufferElements ({limit}): use fewer curves, points or samples at a time"
    )]
    TexelBufferTooLarge {
        /// Texels asked for.
        elements: u64,
        /// The device's limit.
        limit: u64,
    },
    /// The validation layer reported these messages (also printed on stderr) during a job.
    #[error("{} Vulkan validation message(s), see above", .0.len())]
    Validation(Vec<String>),
    /// gpu-allocator could not provide memory.
    #[error("device memory: {0}")]
    Allocation(#[from] gpu_allocator::AllocationError),
}

/// Attaches the name of the Vulkan call to a failed [`vk::Result`].
pub(crate) trait Check<T> {
    fn check(self, call: &'static str) -> Result<T, VkError>;
}

impl<T> Check<T> for Result<T, vk::Result> {
    fn check(self, call: &'static str) -> Result<T, VkError> {
        self.map_err(|result| VkError::Call { call, result })
    }
}

#[cfg(test)]
mod tests {
    /// Lines `i` of `text` where an `unsafe` block has no `SAFETY:` comment on its line or in
    /// the comments right above its statement.
    fn unexplained_unsafe(text: &str) -> Vec<usize> {
        let lines: Vec<&str> = text.lines().collect();
        let mut missing = Vec::new();
        for (i, line) in lines.iter().enumerate() {
            let code = line.trim_start();
            // Code, not a comment, and not inside a string literal (an odd count of quotes
            // before it).
            let opens = code.find(concat!("unsafe", " {")).is_some_and(|at| {
                !code.starts_with("//") && code[..at].matches('"').count() % 2 == 0
            });
            if !opens || line.contains("SAFETY") {
                continue;
            }
            let mut j = i;
            let mut explained = false;
            while j > 0 {
                let above = lines[j - 1].trim();
                let continues =
                    above.ends_with('=') || above.ends_with('(') || above.starts_with('.');
                if above.starts_with("//") {
                    if above.contains("SAFETY") {
                        explained = true;
                        break;
                    }
                } else if !continues {
                    break;
                }
                j -= 1;
            }
            if !explained {
                missing.push(i + 1);
            }
        }
        missing
    }

    fn rust_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                rust_files(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }

    #[test]
    fn every_unsafe_block_says_why_it_is_sound() {
        let mut files = Vec::new();
        rust_files(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
            &mut files,
        );
        let mut missing = Vec::new();
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap();
            for line in unexplained_unsafe(&text) {
                missing.push(format!("{}:{line}", f.display()));
            }
        }
        assert!(files.len() > 40, "found only {} files", files.len());
        assert!(
            missing.is_empty(),
            "unsafe blocks without a SAFETY comment: {missing:#?}"
        );
        // The negative control: the check sees a block without one.
        let bare = "fn f() {\n    let x = 1;\n    unsafe { g() };\n}\n";
        assert_eq!(unexplained_unsafe(bare), vec![3]);
        let explained = "fn f() {\n    // SAFETY: g has no preconditions.\n    let y =\n        unsafe { g() };\n}\n";
        assert!(unexplained_unsafe(explained).is_empty());
    }
}
