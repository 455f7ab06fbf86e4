//! The Vulkan engine: raw Vulkan 1.3 through ash, memory through gpu-allocator.
//!
//! All `unsafe` Vulkan code of the crate lives under this module, behind RAII types that borrow
//! the [`Context`] they were made from (so they cannot outlive it) and free themselves in Drop.
//! One file per object family: [`context`] (instance, device, queue, allocator), [`debug`]
//! (validation messenger), [`buffer`], [`image`], [`command`] (one-shot submissions),
//! [`pipeline`] (shader modules, layouts, pipelines), and [`conv`] (pure conversions).

pub mod buffer;
pub mod command;
pub mod context;
pub mod conv;
pub mod debug;
pub mod image;
pub mod pipeline;

pub use buffer::Buffer;
pub use context::{Context, ContextOptions, DeviceInfo, Probe};
pub use image::Image;

use ash::vk;
use thiserror::Error;

/// What went wrong in the engine, naming the Vulkan call where one failed.
#[derive(Debug, Error)]
pub enum VkError {
    #[error(
        "could not load the Vulkan loader (libvulkan.so.1): {0}. \
         Install it and a driver: apt-get install -y libvulkan1 mesa-vulkan-drivers"
    )]
    Loader(#[from] ash::LoadingError),
    #[error(
        "no Vulkan driver could be loaded ({0}). Install one, e.g. the software driver \
         lavapipe: apt-get install -y mesa-vulkan-drivers; VK_DRIVER_FILES picks a driver"
    )]
    NoDriver(vk::Result),
    #[error("{call} failed: {result}")]
    Call {
        call: &'static str,
        result: vk::Result,
    },
    #[error(
        "no Vulkan 1.3 device with a graphics+compute queue was found. For the software \
         driver lavapipe: apt-get install -y mesa-vulkan-drivers; `vkcurves info` lists the \
         devices, and --device or VKCURVES_DEVICE picks one"
    )]
    NoDevice,
    #[error(
        "no Vulkan device could be chosen{}: {reason}; devices: {available}. \
         `vkcurves info` lists them; --device or VKCURVES_DEVICE takes an index or a part \
         of the name",
        if selector.is_empty() { String::new() } else { format!(" for {selector:?}") }
    )]
    DeviceNotFound {
        /// The --device / VKCURVES_DEVICE value, empty when none was given.
        selector: String,
        reason: String,
        available: String,
    },
    #[error(
        "validation was requested but the layer VK_LAYER_KHRONOS_validation is not \
         installed: apt-get install -y vulkan-validationlayers"
    )]
    NoValidationLayer,
    #[error("{var}={value:?}: use 1, true, yes or on to turn it on, 0, false, no or off for off (any case)")]
    BadSwitch { var: &'static str, value: String },
    #[error("the device lacks {0}, which vkcurves needs")]
    MissingFeature(&'static str),
    #[error(
        "{elements} texels in one texel buffer, more than this device's \
         maxTexelBufferElements ({limit}): use fewer curves, points or samples at a time"
    )]
    TexelBufferTooLarge { elements: u64, limit: u64 },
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
