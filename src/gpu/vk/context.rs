//! [`Context`]: Vulkan entry, instance, debug messenger, physical device, device, queue and
//! the gpu-allocator [`Allocator`], destroyed in reverse order of creation.

use super::debug::{self, Messages};
use super::{conv, Check, VkError};
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use gpu_allocator::{AllocationSizes, AllocatorDebugSettings};
use std::ffi::CStr;
use std::mem::ManuallyDrop;
use std::sync::{Mutex, MutexGuard};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// gpu-allocator memory block size; larger allocations get blocks of their own.
const BLOCK_SIZE: u64 = 8 << 20;

/// How to create a [`Context`].
///
/// ```
/// // What `VKCURVES_VALIDATION` and `VKCURVES_DEVICE` say, with the validation layer forced on.
/// let options = vkcurves::ContextOptions { validation: true, ..vkcurves::ContextOptions::from_env()? };
/// let ctx = vkcurves::Context::new(&options)?;
/// assert!(ctx.validation());
/// # Ok::<(), vkcurves::Error>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct ContextOptions {
    /// Enable `VK_LAYER_KHRONOS_validation` (core and synchronization validation) and collect
    /// its warnings and errors ([`Context::take_validation_messages`]).
    pub validation: bool,
    /// Device index (as `vkcurves info` lists them) or part of the device name.
    pub device: Option<String>,
}

impl ContextOptions {
    /// `VKCURVES_VALIDATION` (`1`, `true` or `yes` turn it on; unset, empty, `0`, `false` or
    /// `no` leave it off; anything else is an error rather than silently off) and
    /// `VKCURVES_DEVICE`.
    pub fn from_env() -> Result<ContextOptions, VkError> {
        let value = std::env::var("VKCURVES_VALIDATION").unwrap_or_default();
        let validation = conv::parse_switch(&value).ok_or(VkError::BadSwitch {
            var: "VKCURVES_VALIDATION",
            value,
        })?;
        Ok(ContextOptions {
            validation,
            device: std::env::var("VKCURVES_DEVICE")
                .ok()
                .filter(|s| !s.is_empty()),
        })
    }
}

/// What `vkcurves info` shows of a physical device.
///
/// ```
/// # let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// let info: &vkcurves::DeviceInfo = ctx.info();
/// println!("{} ({})", info.driver_description(), if info.is_lavapipe() { "bit-exact" } else { "within tolerance" });
/// # Ok::<(), vkcurves::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    /// Its index in the instance's device list, as `--device` takes it.
    pub index: usize,
    /// `deviceName`.
    pub name: String,
    /// Discrete, integrated, CPU (lavapipe), ...
    pub device_type: vk::PhysicalDeviceType,
    /// The device's Vulkan version (`VK_MAKE_API_VERSION`).
    pub api_version: u32,
    /// The driver's name (`VkPhysicalDeviceDriverProperties`), e.g. "llvmpipe".
    pub driver_name: String,
    /// The driver's version string, e.g. "Mesa 22.3.6 (LLVM 15.0.6)".
    pub driver_info: String,
    /// Which driver, to recognise lavapipe whatever its name.
    pub driver_id: vk::DriverId,
    /// Vulkan 1.3 and a queue family with graphics and compute.
    pub usable: bool,
    /// Why the device is not usable (empty when it is).
    pub unusable_because: String,
    /// The limits the engine checks against (image size, buffer ranges, sample counts).
    pub limits: vk::PhysicalDeviceLimits,
    /// The largest single allocation (`maxMemoryAllocationSize`, Vulkan 1.1): it bounds one
    /// buffer, such as a render's samples.
    pub max_allocation_bytes: u64,
}

impl DeviceInfo {
    /// "llvmpipe (LLVM 15.0.6, 256 bits), Mesa 22.3.6 (LLVM 15.0.6)": what a reference image
    /// records as the driver it was made with.
    pub fn driver_description(&self) -> String {
        format!("{}, {} {}", self.name, self.driver_name, self.driver_info)
    }

    /// Mesa's lavapipe: the driver references are made on, where GPU and CPU agree bit for bit.
    pub fn is_lavapipe(&self) -> bool {
        self.driver_id == vk::DriverId::MESA_LLVMPIPE
    }
}

/// The devices of a Vulkan instance and which one [`Context::new`] would choose.
///
/// ```
/// let probe = vkcurves::Context::probe(&vkcurves::ContextOptions::default())?;
/// for d in &probe.devices {
///     println!("{}: {} usable: {}", d.index, d.name, d.usable);
/// }
/// # Ok::<(), vkcurves::Error>(())
/// ```
#[derive(Debug)]
pub struct Probe {
    /// The instance's Vulkan version.
    pub instance_version: u32,
    /// Every physical device, in instance order.
    pub devices: Vec<DeviceInfo>,
    /// The index into `devices` that [`Context::new`] would pick, or why none.
    pub chosen: Result<usize, String>,
}

/// Owns every Vulkan object that lives as long as the engine.
///
/// ```
/// // Its own instance and device (`Context::from_raw` takes yours: examples/embed.rs).
/// let ctx = vkcurves::Context::new(&vkcurves::ContextOptions::from_env()?)?;
/// println!("on {}", ctx.info().name);
/// // Dropping it destroys everything; `close` also reports objects that outlived it.
/// assert!(ctx.close().is_empty());
/// # Ok::<(), vkcurves::Error>(())
/// ```
pub struct Context {
    // Field order is irrelevant: Drop below destroys explicitly, allocator before device.
    allocator: ManuallyDrop<Mutex<Allocator>>,
    device: ash::Device,
    queue: Mutex<vk::Queue>,
    queue_family: u32,
    physical: vk::PhysicalDevice,
    info: DeviceInfo,
    sample_rate_shading: bool,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// Names objects for validation messages (with validation on).
    names: Option<ash::ext::debug_utils::Device>,
    instance: ash::Instance,
    // Boxed so the messenger's user-data pointer stays valid; outlives the messenger.
    messages: Box<Messages>,
    /// Set by [`Context::close`], so that Drop does not destroy twice.
    closed: bool,
    /// Whether the instance and device are ours to destroy ([`Context::new`]) or the
    /// caller's ([`Context::from_raw`]).
    owned: bool,
    _entry: ash::Entry,
}

/// A caller's Vulkan objects for [`Context::from_raw`].
///
/// The whole sequence (instance, device, `from_raw`, recording into your command buffer) is
/// `examples/embed.rs`:
///
/// ```text
/// let ctx = unsafe { Context::from_raw(RawDevice { entry, instance, physical_device, device,
///     queue_family, queue_index: 0, debug_utils: false }) }?;
/// ```
pub struct RawDevice {
    /// The loader the instance was created with.
    pub entry: ash::Entry,
    /// An instance of Vulkan 1.3.
    pub instance: ash::Instance,
    /// The physical device `device` was created on.
    pub physical_device: vk::PhysicalDevice,
    /// A device created with the features of [`Context::required_features`] enabled.
    pub device: ash::Device,
    /// A queue family with graphics and compute.
    pub queue_family: u32,
    /// The index of the queue vkcurves submits to (its own jobs only, e.g.
    /// [`crate::Renderer::render`]; recorded work goes into your command buffers).
    pub queue_index: u32,
    /// Whether the instance has `VK_EXT_debug_utils` enabled: then vkcurves names its objects
    /// for your validation messages.
    pub debug_utils: bool,
}

fn c_str(bytes: Result<&CStr, std::ffi::FromBytesUntilNulError>) -> String {
    bytes
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Creates an instance (with validation and a messenger chained in if asked).
fn create_instance(
    entry: &ash::Entry,
    validation: bool,
    messages: &Messages,
) -> Result<ash::Instance, VkError> {
    // SAFETY: plain queries on a loaded entry.
    let version = unsafe { entry.try_enumerate_instance_version() }
        .check("vkEnumerateInstanceVersion")?
        .unwrap_or(vk::API_VERSION_1_0);
    if version < vk::API_VERSION_1_3 {
        return Err(VkError::NoDevice);
    }
    let app = vk::ApplicationInfo::default()
        .application_name(c"vkcurves")
        .engine_name(c"vkcurves")
        .api_version(vk::API_VERSION_1_3);
    let mut layers = Vec::new();
    let mut extensions = Vec::new();
    if validation {
        // SAFETY: plain query.
        let available = unsafe { entry.enumerate_instance_layer_properties() }
            .check("vkEnumerateInstanceLayerProperties")?;
        if !available
            .iter()
            .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER))
        {
            return Err(VkError::NoValidationLayer);
        }
        layers.push(VALIDATION_LAYER.as_ptr());
        extensions.push(ash::ext::debug_utils::NAME.as_ptr());
    }
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut messenger = debug::create_info(messages);
    let mut info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions);
    if validation {
        info = info.push_next(&mut features).push_next(&mut messenger);
    }
    // SAFETY: every pointer in `info` refers to locals that outlive the call.
    match unsafe { entry.create_instance(&info, None) } {
        Err(
            e @ (vk::Result::ERROR_INCOMPATIBLE_DRIVER | vk::Result::ERROR_INITIALIZATION_FAILED),
        ) => Err(VkError::NoDriver(e)),
        r => r.check("vkCreateInstance"),
    }
}

fn describe(instance: &ash::Instance, index: usize, pd: vk::PhysicalDevice) -> DeviceInfo {
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    let mut maintenance3 = vk::PhysicalDeviceMaintenance3Properties::default();
    let mut props2 = vk::PhysicalDeviceProperties2::default()
        .push_next(&mut driver)
        .push_next(&mut maintenance3);
    // SAFETY: `pd` came from this instance; the chain is valid for Vulkan 1.1+.
    let queues = unsafe {
        instance.get_physical_device_properties2(pd, &mut props2);
        instance.get_physical_device_queue_family_properties(pd)
    };
    let props = props2.properties;
    let mut why = Vec::new();
    if props.api_version < vk::API_VERSION_1_3 {
        why.push(format!(
            "Vulkan {} (needs 1.3)",
            conv::api_version_string(props.api_version)
        ));
    }
    if graphics_compute_queue(&queues).is_none() {
        why.push("no queue family with graphics and compute".to_string());
    }
    let usable = why.is_empty();
    DeviceInfo {
        index,
        name: c_str(props.device_name_as_c_str()),
        device_type: props.device_type,
        api_version: props.api_version,
        driver_name: c_str(driver.driver_name_as_c_str()),
        driver_info: c_str(driver.driver_info_as_c_str()),
        driver_id: driver.driver_id,
        usable,
        unusable_because: why.join(", "),
        limits: props.limits,
        max_allocation_bytes: maintenance3.max_memory_allocation_size,
    }
}

fn graphics_compute_queue(queues: &[vk::QueueFamilyProperties]) -> Option<u32> {
    let want = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
    queues
        .iter()
        .position(|q| q.queue_flags.contains(want) && q.queue_count > 0)
        .map(|i| i as u32)
}

/// Picks a device: the selector (index or case-insensitive name part) if given, else the best
/// usable device by type (discrete first).
pub fn choose_device(devices: &[DeviceInfo], selector: Option<&str>) -> Result<usize, String> {
    let usable = || devices.iter().filter(|d| d.usable);
    match selector {
        Some(sel) => {
            let found = match sel.parse::<usize>() {
                Ok(i) => devices.iter().find(|d| d.index == i),
                Err(_) => {
                    let lower = sel.to_lowercase();
                    devices
                        .iter()
                        .find(|d| d.name.to_lowercase().contains(&lower))
                }
            };
            match found {
                Some(d) if d.usable => Ok(d.index),
                Some(d) => Err(format!(
                    "device {} ({}) is not usable: {}",
                    d.index, d.name, d.unusable_because
                )),
                None => Err(format!("no device matches {sel:?}")),
            }
        }
        None => usable()
            .min_by_key(|d| (conv::device_type_rank(d.device_type), d.index))
            .map(|d| d.index)
            .ok_or_else(|| format!("no usable device among {}", device_list(devices))),
    }
}

fn device_list(devices: &[DeviceInfo]) -> String {
    if devices.is_empty() {
        return "none".into();
    }
    devices
        .iter()
        .map(|d| {
            if d.usable {
                format!("{}: {}", d.index, d.name)
            } else {
                format!("{}: {} (unusable: {})", d.index, d.name, d.unusable_because)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Lists the devices without creating a [`Context`] (for `vkcurves info`).
pub(crate) fn probe(options: &ContextOptions) -> Result<Probe, VkError> {
    // SAFETY: loading the system Vulkan loader; its symbols are used only through ash.
    let entry = unsafe { ash::Entry::load() }?;
    let messages = Messages::default();
    let instance = create_instance(&entry, false, &messages)?;
    // SAFETY: the instance is valid until destroyed at the end of this function.
    let result = unsafe { instance.enumerate_physical_devices() }
        .check("vkEnumeratePhysicalDevices")
        .map(|pds| {
            let devices: Vec<_> = pds
                .iter()
                .enumerate()
                .map(|(i, &pd)| describe(&instance, i, pd))
                .collect();
            let chosen = choose_device(&devices, options.device.as_deref());
            (devices, chosen)
        });
    // SAFETY: a plain query on a loaded entry.
    let version = unsafe { entry.try_enumerate_instance_version() }
        .ok()
        .flatten()
        .unwrap_or(vk::API_VERSION_1_0);
    // SAFETY: nothing created from the instance is alive.
    unsafe { instance.destroy_instance(None) };
    let (devices, chosen) = result?;
    Ok(Probe {
        instance_version: version,
        devices,
        chosen,
    })
}

impl Context {
    /// The device features a [`Context::from_raw`] device must have enabled: Vulkan 1.0's
    /// `sampleRateShading` (MSAA strokes) and Vulkan 1.3's `synchronization2`,
    /// `dynamicRendering`, `maintenance4` and `shaderDemoteToHelperInvocation`. Chain the second
    /// into your `VkDeviceCreateInfo` (as `vkcurves`'s own device does).
    pub fn required_features() -> (
        vk::PhysicalDeviceFeatures,
        vk::PhysicalDeviceVulkan13Features<'static>,
    ) {
        (
            vk::PhysicalDeviceFeatures::default().sample_rate_shading(true),
            vk::PhysicalDeviceVulkan13Features::default()
                .synchronization2(true)
                .dynamic_rendering(true)
                .maintenance4(true)
                .shader_demote_to_helper_invocation(true),
        )
    }

    /// The devices Vulkan offers and which one [`Context::new`] would choose, without
    /// creating a device.
    pub fn probe(options: &ContextOptions) -> Result<Probe, VkError> {
        probe(options)
    }

    /// Loads Vulkan, creates the instance (with validation if asked), picks a device
    /// (`choose_device`) and creates the device, its queue and the allocator. The errors say
    /// what to install or choose when something is missing.
    pub fn new(options: &ContextOptions) -> Result<Context, VkError> {
        // SAFETY: loading the system Vulkan loader; its symbols are used only through ash.
        let entry = unsafe { ash::Entry::load() }?;
        let messages = Box::new(Messages::default());
        let instance = create_instance(&entry, options.validation, &messages)?;
        // From here on, a failure must destroy what was created: `Partial` does that.
        let mut partial = Partial {
            instance: Some(&instance),
            debug: None,
        };
        if options.validation {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let info = debug::create_info(&messages);
            // SAFETY: valid instance with VK_EXT_debug_utils enabled; `messages` outlives it.
            let messenger = unsafe { loader.create_debug_utils_messenger(&info, None) }
                .check("vkCreateDebugUtilsMessengerEXT")?;
            partial.debug = Some((loader, messenger));
        }
        // SAFETY: valid instance.
        let pds =
            unsafe { instance.enumerate_physical_devices() }.check("vkEnumeratePhysicalDevices")?;
        let devices: Vec<_> = pds
            .iter()
            .enumerate()
            .map(|(i, &pd)| describe(&instance, i, pd))
            .collect();
        let index = match choose_device(&devices, options.device.as_deref()) {
            Ok(i) => i,
            Err(_) if options.device.is_none() && devices.is_empty() => {
                return Err(VkError::NoDevice)
            }
            Err(reason) => {
                return Err(VkError::DeviceNotFound {
                    selector: options.device.clone().unwrap_or_default(),
                    reason,
                    available: device_list(&devices),
                })
            }
        };
        let physical = pds[index];
        let info = devices[index].clone();

        // SAFETY: queries on a device of this instance.
        let (queues, features, mut v13) = unsafe {
            let queues = instance.get_physical_device_queue_family_properties(physical);
            let mut v13 = vk::PhysicalDeviceVulkan13Features::default();
            let mut f2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut v13);
            instance.get_physical_device_features2(physical, &mut f2);
            let features = f2.features;
            (queues, features, v13)
        };
        v13.p_next = std::ptr::null_mut();
        if v13.synchronization2 == vk::FALSE {
            return Err(VkError::MissingFeature("synchronization2"));
        }
        if v13.dynamic_rendering == vk::FALSE {
            return Err(VkError::MissingFeature("dynamicRendering"));
        }
        // glslang's SPIR-V 1.6 output declares workgroup sizes with LocalSizeId, and newer
        // glslang (shaderc-from-source) turns `discard` into OpDemoteToHelperInvocation.
        // Both features are required of every Vulkan 1.3 device, but must be enabled.
        if v13.maintenance4 == vk::FALSE {
            return Err(VkError::MissingFeature("maintenance4"));
        }
        if v13.shader_demote_to_helper_invocation == vk::FALSE {
            return Err(VkError::MissingFeature("shaderDemoteToHelperInvocation"));
        }
        let queue_family = graphics_compute_queue(&queues).ok_or(VkError::NoDevice)?;
        let sample_rate_shading = features.sample_rate_shading == vk::TRUE;
        let enabled =
            vk::PhysicalDeviceFeatures::default().sample_rate_shading(sample_rate_shading);
        let (_, mut enabled13) = Context::required_features();
        let mut enabled2 = vk::PhysicalDeviceFeatures2::default()
            .features(enabled)
            .push_next(&mut enabled13);
        let priorities = [1.0];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities)];
        let device_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .push_next(&mut enabled2);
        // SAFETY: the create info points at locals that outlive the call.
        let device = unsafe { instance.create_device(physical, &device_info, None) }
            .check("vkCreateDevice")?;
        // SAFETY: family and index exist (one queue requested).
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let allocator = new_allocator(&instance, &device, physical);
        let allocator = match allocator {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: nothing was created from the device.
                unsafe { device.destroy_device(None) };
                return Err(e);
            }
        };
        let debug = partial.debug.take();
        let names = debug
            .as_ref()
            .map(|_| ash::ext::debug_utils::Device::new(&instance, &device));
        partial.instance = None;
        drop(partial);
        Ok(Context {
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            device,
            queue: Mutex::new(queue),
            queue_family,
            physical,
            info,
            sample_rate_shading,
            names,
            debug,
            instance,
            messages,
            closed: false,
            owned: true,
            _entry: entry,
        })
    }

    /// A context on your instance and device (as ash's examples make them): vkcurves makes
    /// its allocator, pipelines and buffers there and destroys only those, when the context
    /// is dropped. Your validation messenger, if any, reports vkcurves' mistakes too;
    /// [`Context::take_validation_messages`] stays empty.
    ///
    /// # Safety
    /// * `raw.instance` (Vulkan 1.3), `raw.physical_device` and `raw.device` are valid, from
    ///   `raw.entry`, and outlive the context; the device was created with the features of
    ///   [`Context::required_features`] enabled and a queue `raw.queue_index` of `raw.queue_family`,
    ///   which supports graphics and compute.
    /// * While vkcurves submits to that queue (the methods that return results, such as
    ///   [`crate::Renderer::render`]), nothing else uses it: Vulkan requires queues to be
    ///   externally synchronised.
    /// * `raw.debug_utils` is true only if the instance enabled `VK_EXT_debug_utils`.
    pub unsafe fn from_raw(raw: RawDevice) -> Result<Context, VkError> {
        let RawDevice {
            entry,
            instance,
            physical_device: physical,
            device,
            queue_family,
            queue_index,
            debug_utils,
        } = raw;
        // SAFETY (whole body): the caller guarantees the handles are valid.
        let pds =
            unsafe { instance.enumerate_physical_devices() }.check("vkEnumeratePhysicalDevices")?;
        let index = pds.iter().position(|&p| p == physical).unwrap_or(0);
        let info = describe(&instance, index, physical);
        if info.api_version < vk::API_VERSION_1_3 {
            return Err(VkError::NoDevice);
        }
        // SAFETY: the caller's physical device of this instance (from_raw's contract).
        let features = unsafe { instance.get_physical_device_features(physical) };
        // SAFETY: the caller created the device with this queue.
        let queue = unsafe { device.get_device_queue(queue_family, queue_index) };
        let allocator = new_allocator(&instance, &device, physical)?;
        let names = debug_utils.then(|| ash::ext::debug_utils::Device::new(&instance, &device));
        Ok(Context {
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            device,
            queue: Mutex::new(queue),
            queue_family,
            physical,
            info,
            // The caller promised to enable it where it exists.
            sample_rate_shading: features.sample_rate_shading == vk::TRUE,
            names,
            debug: None,
            instance,
            messages: Box::default(),
            closed: false,
            owned: false,
            _entry: entry,
        })
    }

    /// The logical device.
    pub fn device(&self) -> &ash::Device {
        &self.device
    }

    /// The Vulkan instance.
    pub fn instance(&self) -> &ash::Instance {
        &self.instance
    }

    /// The chosen physical device.
    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.physical
    }

    /// The family of the one queue that every submission uses (graphics and compute).
    pub fn queue_family(&self) -> u32 {
        self.queue_family
    }

    /// The queue, locked: Vulkan requires external synchronisation of submissions.
    pub(crate) fn queue(&self) -> MutexGuard<'_, vk::Queue> {
        self.queue.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The chosen device.
    pub fn info(&self) -> &DeviceInfo {
        &self.info
    }

    /// The chosen device's limits.
    pub fn limits(&self) -> &vk::PhysicalDeviceLimits {
        &self.info.limits
    }

    /// Whether per-sample shading is available (MSAA strokes need it for exact coverage).
    pub fn sample_rate_shading(&self) -> bool {
        self.sample_rate_shading
    }

    /// Whether images of `format` with optimal tiling support `features`.
    pub fn optimal_tiling_supports(
        &self,
        format: vk::Format,
        features: vk::FormatFeatureFlags,
    ) -> bool {
        // SAFETY: plain query on this instance's physical device.
        let props = unsafe {
            self.instance
                .get_physical_device_format_properties(self.physical, format)
        };
        props.optimal_tiling_features.contains(features)
    }

    /// Whether the device has memory that is device-local, host-visible and host-cached (as
    /// lavapipe's only memory type is, and integrated GPUs' often are): then shaders write
    /// results straight into memory the CPU reads, with no staging copy.
    pub fn unified_memory(&self) -> bool {
        let wanted = vk::MemoryPropertyFlags::DEVICE_LOCAL
            | vk::MemoryPropertyFlags::HOST_VISIBLE
            | vk::MemoryPropertyFlags::HOST_CACHED;
        // SAFETY: plain query on this instance's physical device.
        let props = unsafe {
            self.instance
                .get_physical_device_memory_properties(self.physical)
        };
        props.memory_types[..props.memory_type_count as usize]
            .iter()
            .any(|t| t.property_flags.contains(wanted))
    }

    /// Gives `handle` a debug name, so validation messages say which buffer or image they
    /// are about. Does nothing without validation (debug utils are enabled only then).
    pub(crate) fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(names) = &self.names else { return };
        let Ok(name) = std::ffi::CString::new(name) else {
            return;
        };
        let info = vk::DebugUtilsObjectNameInfoEXT::default()
            .object_handle(handle)
            .object_name(&name);
        // SAFETY: a live object of this device; naming is advisory, so a failure is ignored.
        let _ = unsafe { names.set_debug_utils_object_name(&info) };
    }

    /// Whether the validation layer is on.
    pub fn validation(&self) -> bool {
        self.debug.is_some()
    }

    /// Validation warnings and errors since the last call.
    pub fn take_validation_messages(&self) -> Vec<String> {
        self.messages.take()
    }
}

impl Context {
    /// Destroys the context and returns the validation messages raised while doing so: the
    /// layer reports every object still alive when the device is destroyed, so an empty list
    /// means nothing leaked (with validation on; without it, always empty).
    pub fn close(mut self) -> Vec<String> {
        self.teardown();
        self.messages.take()
    }

    fn teardown(&mut self) {
        if self.closed {
            return;
        }
        self.closed = true;
        // SAFETY: every resource borrowing the Context is gone (the borrow checker ensures it),
        // so after the device is idle nothing uses these objects. Order: allocator (frees its
        // memory blocks with the device), device, messenger, instance. A caller's device
        // and instance ([`Context::from_raw`]) are theirs to destroy.
        unsafe {
            let _ = self.device.device_wait_idle();
            ManuallyDrop::drop(&mut self.allocator);
            if !self.owned {
                return;
            }
            self.device.destroy_device(None);
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        self.teardown();
    }
}

/// The gpu-allocator allocator every buffer and image of a context comes from.
fn new_allocator(
    instance: &ash::Instance,
    device: &ash::Device,
    physical: vk::PhysicalDevice,
) -> Result<Allocator, VkError> {
    Ok(Allocator::new(&AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: AllocatorDebugSettings::default(),
        buffer_device_address: false,
        // gpu-allocator's default blocks are 256 MiB (device) and 64 MiB (host); lavapipe
        // backs memory with zeroed host pages, so a large block costs its full size in page
        // clearing and resident memory even for one small image.
        allocation_sizes: AllocationSizes::new(BLOCK_SIZE, BLOCK_SIZE),
    })?)
}

/// Destroys a half-made context's instance-level objects on an early return.
struct Partial<'a> {
    instance: Option<&'a ash::Instance>,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
}

impl Drop for Partial<'_> {
    fn drop(&mut self) {
        if let Some(instance) = self.instance {
            // SAFETY: called only on failure paths, before anything else was made from them.
            unsafe {
                if let Some((loader, m)) = self.debug.take() {
                    loader.destroy_debug_utils_messenger(m, None);
                }
                instance.destroy_instance(None);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dev(index: usize, name: &str, t: vk::PhysicalDeviceType, usable: bool) -> DeviceInfo {
        DeviceInfo {
            index,
            name: name.into(),
            device_type: t,
            api_version: vk::API_VERSION_1_3,
            driver_name: String::new(),
            driver_info: String::new(),
            driver_id: vk::DriverId::MESA_LLVMPIPE,
            usable,
            unusable_because: if usable {
                String::new()
            } else {
                "Vulkan 1.2 (needs 1.3)".into()
            },
            limits: vk::PhysicalDeviceLimits::default(),
            max_allocation_bytes: 1 << 30,
        }
    }

    #[test]
    fn device_choice() {
        let d = [
            dev(0, "llvmpipe (LLVM 15)", vk::PhysicalDeviceType::CPU, true),
            dev(1, "NVIDIA H100", vk::PhysicalDeviceType::DISCRETE_GPU, true),
            dev(2, "Old GPU", vk::PhysicalDeviceType::DISCRETE_GPU, false),
        ];
        assert_eq!(choose_device(&d, None), Ok(1));
        assert_eq!(choose_device(&d, Some("0")), Ok(0));
        assert_eq!(choose_device(&d, Some("LLVMpipe")), Ok(0));
        let e = choose_device(&d, Some("old")).unwrap_err();
        assert!(e.contains("not usable: Vulkan 1.2 (needs 1.3)"), "{e}");
        assert!(choose_device(&d, Some("7")).is_err());
        let e = choose_device(&d[2..], None).unwrap_err();
        assert!(e.contains("2: Old GPU (unusable: Vulkan 1.2"), "{e}");
    }
}
