//! The viewer's own Vulkan objects: instance (with the surface extensions and, when asked,
//! validation and a messenger that counts its messages), surface, device, swapchain, and the
//! copy of a rendered image into the acquired swapchain image. vkcurves draws on this device
//! through [`vkcurves::Context::from_raw`]; this file is the only unsafe code of the CLI.
#![allow(unsafe_code)]

use anyhow::{anyhow, bail, Context as _, Result};
use ash::vk;
use image::RgbaImage;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::ffi::c_void;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Validation warnings and errors reported so far (each also printed on stderr).
static MESSAGES: AtomicUsize = AtomicUsize::new(0);

/// How many validation warnings and errors the messenger has seen.
pub(crate) fn validation_messages() -> usize {
    MESSAGES.load(Ordering::SeqCst)
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _: *mut c_void,
) -> vk::Bool32 {
    let bad = vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
        | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR;
    if severity.intersects(bad) {
        MESSAGES.fetch_add(1, Ordering::SeqCst);
        // SAFETY: the layer passes a valid message for the duration of the call.
        let text = unsafe { (*data).message_as_c_str() }.unwrap_or_default();
        eprintln!("vkcurves: validation: {}", text.to_string_lossy());
    }
    vk::FALSE
}

const RANGE: vk::ImageSubresourceRange = vk::ImageSubresourceRange {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    base_mip_level: 0,
    level_count: 1,
    base_array_layer: 0,
    layer_count: 1,
};

const LAYERS: vk::ImageSubresourceLayers = vk::ImageSubresourceLayers {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    mip_level: 0,
    base_array_layer: 0,
    layer_count: 1,
};

/// A host-visible, coherent buffer kept mapped.
struct HostBuffer {
    buffer: vk::Buffer,
    memory: vk::DeviceMemory,
    ptr: *mut u8,
    size: u64,
}

/// What [`Gpu::present`] did.
pub(crate) enum Presented {
    /// The frame is on screen; with a readback, the swapchain image's pixels under the
    /// rendered image (RGBA, straight as drawn).
    Shown(Option<RgbaImage>),
    /// The swapchain is out of date or the window has no area: nothing was shown.
    Skipped,
}

/// The instance, device, surface and swapchain of one window.
pub(crate) struct Gpu {
    entry: ash::Entry,
    instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    surface_fn: ash::khr::surface::Instance,
    surface: vk::SurfaceKHR,
    physical: vk::PhysicalDevice,
    family: u32,
    device: ash::Device,
    queue: vk::Queue,
    swapchain_fn: ash::khr::swapchain::Device,
    swapchain: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    /// Signalled by each image's copy, waited on by its present (one per image, so a
    /// semaphore is never re-signalled while a present may still wait on it).
    copied: Vec<vk::Semaphore>,
    format: vk::Format,
    extent: vk::Extent2D,
    acquired: vk::Semaphore,
    fence: vk::Fence,
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    staging: Option<HostBuffer>,
    readback: Option<HostBuffer>,
    memory: vk::PhysicalDeviceMemoryProperties,
    /// The window's size, for surfaces that leave the extent to the application.
    window_size: (u32, u32),
    /// The swapchain must be recreated before the next frame.
    stale: bool,
    validation: bool,
}

impl Gpu {
    /// Creates the instance, surface, device and swapchain for a window.
    pub(crate) fn new(
        display: RawDisplayHandle,
        window: RawWindowHandle,
        window_size: (u32, u32),
        validation: bool,
        device_choice: Option<&str>,
    ) -> Result<Gpu> {
        // SAFETY: loading the system's Vulkan loader; its entry points are used as specified.
        let entry = unsafe { ash::Entry::load() }.context("loading the Vulkan loader")?;
        let app = vk::ApplicationInfo::default()
            .application_name(c"vkcurves view")
            .api_version(vk::API_VERSION_1_3);
        let mut extensions = ash_window::enumerate_required_extensions(display)
            .context("this display has no Vulkan surface extension")?
            .to_vec();
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        if validation {
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
        }
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_extension_names(&extensions);
        if validation {
            info = info.enabled_layer_names(&layers).push_next(&mut features);
        }
        // SAFETY: the create info and everything it points to live across the call.
        let instance =
            unsafe { entry.create_instance(&info, None) }.context("creating a Vulkan instance")?;
        let debug = if validation {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(
                    vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                        | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
                )
                .message_type(
                    vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                        | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                        | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
                )
                .pfn_user_callback(Some(on_message));
            // SAFETY: the instance enabled VK_EXT_debug_utils; the callback is 'static.
            let m = unsafe { loader.create_debug_utils_messenger(&info, None) }
                .context("creating the validation messenger")?;
            Some((loader, m))
        } else {
            None
        };
        let surface_fn = ash::khr::surface::Instance::new(&entry, &instance);
        // SAFETY: the handles come from a live winit window and its event loop, which
        // outlive this Gpu (the caller drops the Gpu first).
        let surface =
            unsafe { ash_window::create_surface(&entry, &instance, display, window, None) }
                .context("creating the window's Vulkan surface")?;
        let picked = pick_device(&instance, &surface_fn, surface, device_choice);
        let (physical, family, device) = match picked {
            Ok(p) => p,
            Err(e) => {
                // SAFETY: nothing else was made from these yet.
                unsafe {
                    surface_fn.destroy_surface(surface, None);
                    if let Some((loader, m)) = &debug {
                        loader.destroy_debug_utils_messenger(*m, None);
                    }
                    instance.destroy_instance(None);
                }
                return Err(e);
            }
        };
        // SAFETY: the device was created with one queue of `family`; the objects below are
        // the device's and destroyed in Drop.
        let (queue, memory, pool, cmd, acquired, fence) = unsafe {
            let queue = device.get_device_queue(family, 0);
            let memory = instance.get_physical_device_memory_properties(physical);
            let pool = device.create_command_pool(
                &vk::CommandPoolCreateInfo::default()
                    .queue_family_index(family)
                    .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER),
                None,
            )?;
            let cmd = device.allocate_command_buffers(
                &vk::CommandBufferAllocateInfo::default()
                    .command_pool(pool)
                    .level(vk::CommandBufferLevel::PRIMARY)
                    .command_buffer_count(1),
            )?[0];
            let acquired = device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None)?;
            let fence = device.create_fence(
                &vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED),
                None,
            )?;
            (queue, memory, pool, cmd, acquired, fence)
        };
        let swapchain_fn = ash::khr::swapchain::Device::new(&instance, &device);
        let mut gpu = Gpu {
            entry,
            instance,
            debug,
            surface_fn,
            surface,
            physical,
            family,
            device,
            queue,
            swapchain_fn,
            swapchain: vk::SwapchainKHR::null(),
            images: Vec::new(),
            copied: Vec::new(),
            format: vk::Format::UNDEFINED,
            extent: vk::Extent2D::default(),
            acquired,
            fence,
            pool,
            cmd,
            staging: None,
            readback: None,
            memory,
            window_size,
            stale: true,
            validation,
        };
        gpu.recreate()?;
        Ok(gpu)
    }

    /// The objects vkcurves needs to draw on this device.
    pub(crate) fn raw(&self) -> vkcurves::RawDevice {
        vkcurves::RawDevice {
            entry: self.entry.clone(),
            instance: self.instance.clone(),
            physical_device: self.physical,
            device: self.device.clone(),
            queue_family: self.family,
            queue_index: 0,
            debug_utils: self.validation,
        }
    }

    /// A context for vkcurves on this device. It must be dropped before the Gpu.
    pub(crate) fn context(&self) -> Result<vkcurves::Context> {
        // SAFETY: the instance is Vulkan 1.3, the device was made with the required features
        // and one graphics+compute queue of `family`; the Gpu outlives the context (the
        // caller drops it first); the viewer submits to the queue only between vkcurves'
        // calls, on one thread; debug_utils is enabled exactly when `validation` is.
        Ok(unsafe { vkcurves::Context::from_raw(self.raw()) }?)
    }

    /// The window was resized: the swapchain follows before the next frame.
    pub(crate) fn resized(&mut self, size: (u32, u32)) {
        self.window_size = size;
        self.stale = true;
    }

    /// (Re)creates the swapchain for the surface's current size: FIFO, a UNORM format where
    /// the surface offers one (so bytes are shown as written), TRANSFER_DST (+ SRC for
    /// screenshots).
    fn recreate(&mut self) -> Result<()> {
        // SAFETY: queries on the live surface; the device is idle before the old swapchain
        // and its semaphores are destroyed.
        unsafe {
            self.device.device_wait_idle()?;
            let caps = self
                .surface_fn
                .get_physical_device_surface_capabilities(self.physical, self.surface)?;
            let extent = if caps.current_extent.width != u32::MAX {
                caps.current_extent
            } else {
                vk::Extent2D {
                    width: self
                        .window_size
                        .0
                        .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                    height: self
                        .window_size
                        .1
                        .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
                }
            };
            if extent.width == 0 || extent.height == 0 {
                // Minimised: keep the old swapchain until the window has an area again.
                self.extent = extent;
                return Ok(());
            }
            let formats = self
                .surface_fn
                .get_physical_device_surface_formats(self.physical, self.surface)?;
            let pick = |f: vk::Format| formats.iter().find(|s| s.format == f).copied();
            let format = pick(vk::Format::B8G8R8A8_UNORM)
                .or_else(|| pick(vk::Format::R8G8B8A8_UNORM))
                .or_else(|| formats.first().copied())
                .ok_or_else(|| anyhow!("the surface offers no format"))?;
            if !matches!(
                format.format,
                vk::Format::B8G8R8A8_UNORM
                    | vk::Format::R8G8B8A8_UNORM
                    | vk::Format::B8G8R8A8_SRGB
                    | vk::Format::R8G8B8A8_SRGB
            ) {
                bail!(
                    "the surface offers no 8-bit RGBA/BGRA format ({:?})",
                    format.format
                );
            }
            let usage = vk::ImageUsageFlags::TRANSFER_DST
                | (caps.supported_usage_flags & vk::ImageUsageFlags::TRANSFER_SRC);
            if !caps
                .supported_usage_flags
                .contains(vk::ImageUsageFlags::TRANSFER_DST)
            {
                bail!("the surface's images cannot be copied to (no TRANSFER_DST)");
            }
            let mut count = caps.min_image_count + 1;
            if caps.max_image_count > 0 {
                count = count.min(caps.max_image_count);
            }
            let old = self.swapchain;
            let info = vk::SwapchainCreateInfoKHR::default()
                .surface(self.surface)
                .min_image_count(count)
                .image_format(format.format)
                .image_color_space(format.color_space)
                .image_extent(extent)
                .image_array_layers(1)
                .image_usage(usage)
                .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
                .pre_transform(caps.current_transform)
                .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
                .present_mode(vk::PresentModeKHR::FIFO)
                .clipped(true)
                .old_swapchain(old);
            let swapchain = self
                .swapchain_fn
                .create_swapchain(&info, None)
                .context("creating the swapchain")?;
            if old != vk::SwapchainKHR::null() {
                self.swapchain_fn.destroy_swapchain(old, None);
            }
            for s in self.copied.drain(..) {
                self.device.destroy_semaphore(s, None);
            }
            self.swapchain = swapchain;
            self.images = self.swapchain_fn.get_swapchain_images(swapchain)?;
            for _ in &self.images {
                self.copied.push(
                    self.device
                        .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)?,
                );
            }
            self.format = format.format;
            self.extent = extent;
            self.stale = false;
        }
        Ok(())
    }

    /// A host buffer of at least `size` bytes in `slot`, made anew when too small.
    fn host_buffer(
        &mut self,
        readback: bool,
        size: u64,
        usage: vk::BufferUsageFlags,
    ) -> Result<*mut u8> {
        let slot = if readback {
            &mut self.readback
        } else {
            &mut self.staging
        };
        if let Some(b) = slot {
            if b.size >= size {
                return Ok(b.ptr);
            }
        }
        // SAFETY: the fence was waited on, so no submission uses the old buffer; the new
        // one is bound to host-visible coherent memory and mapped whole.
        unsafe {
            if let Some(old) = slot.take() {
                self.device.destroy_buffer(old.buffer, None);
                self.device.free_memory(old.memory, None);
            }
            let buffer = self.device.create_buffer(
                &vk::BufferCreateInfo::default().size(size).usage(usage),
                None,
            )?;
            let req = self.device.get_buffer_memory_requirements(buffer);
            let host =
                vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
            let index = (0..self.memory.memory_type_count)
                .find(|&i| {
                    req.memory_type_bits & (1 << i) != 0
                        && self.memory.memory_types[i as usize]
                            .property_flags
                            .contains(host)
                })
                .ok_or_else(|| anyhow!("no host-visible memory for the staging buffer"))?;
            let memory = self.device.allocate_memory(
                &vk::MemoryAllocateInfo::default()
                    .allocation_size(req.size)
                    .memory_type_index(index),
                None,
            )?;
            self.device.bind_buffer_memory(buffer, memory, 0)?;
            let ptr =
                self.device
                    .map_memory(memory, 0, vk::WHOLE_SIZE, vk::MemoryMapFlags::empty())?
                    as *mut u8;
            *slot = Some(HostBuffer {
                buffer,
                memory,
                ptr,
                size,
            });
            Ok(ptr)
        }
    }

    /// Shows `image` at the window's top-left corner, the rest cleared to `background`
    /// (RGBA bytes); with `readback`, also returns what the swapchain image holds under it.
    pub(crate) fn present(
        &mut self,
        image: &RgbaImage,
        background: [u8; 4],
        readback: bool,
    ) -> Result<Presented> {
        if self.stale {
            self.recreate()?;
        }
        if self.extent.width == 0 || self.extent.height == 0 {
            return Ok(Presented::Skipped);
        }
        let bgra = matches!(
            self.format,
            vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB
        );
        let (w, h) = image.dimensions();
        let bytes = u64::from(w) * u64::from(h) * 4;
        // SAFETY: one frame in flight: waiting on the fence makes the command buffer, the
        // staging and readback buffers and the acquire semaphore free to reuse.
        unsafe {
            self.device.wait_for_fences(&[self.fence], true, u64::MAX)?;
        }
        let staging = self.host_buffer(false, bytes.max(4), vk::BufferUsageFlags::TRANSFER_SRC)?;
        let readback_ptr = if readback {
            Some(self.host_buffer(true, bytes.max(4), vk::BufferUsageFlags::TRANSFER_DST)?)
        } else {
            None
        };
        // SAFETY: `staging` maps at least `bytes` bytes that no submission uses (fence).
        let dst = unsafe { std::slice::from_raw_parts_mut(staging, bytes as usize) };
        dst.copy_from_slice(image.as_raw());
        if bgra {
            for px in dst.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        // SAFETY: the acquire semaphore is unsignalled (its last wait completed: fence).
        let acquired = unsafe {
            self.swapchain_fn.acquire_next_image(
                self.swapchain,
                u64::MAX,
                self.acquired,
                vk::Fence::null(),
            )
        };
        let index = match acquired {
            Ok((index, suboptimal)) => {
                if suboptimal {
                    // Shown this time; the swapchain follows before the next frame.
                    self.stale = true;
                }
                index
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.stale = true;
                return Ok(Presented::Skipped);
            }
            Err(e) => return Err(e).context("vkAcquireNextImageKHR"),
        };
        let target = self.images[index as usize];
        let covered = w >= self.extent.width && h >= self.extent.height;
        let copy_w = w.min(self.extent.width);
        let copy_h = h.min(self.extent.height);
        let device = &self.device;
        let cmd = self.cmd;
        let staging_buffer = self.staging.as_ref().map(|b| b.buffer).unwrap_or_default();
        let readback_buffer = self.readback.as_ref().map(|b| b.buffer);
        let region = vk::BufferImageCopy {
            buffer_row_length: w,
            buffer_image_height: h,
            image_subresource: LAYERS,
            image_extent: vk::Extent3D {
                width: copy_w,
                height: copy_h,
                depth: 1,
            },
            ..Default::default()
        };
        let barrier = |src_stage, src_access, dst_stage, dst_access, old, new| {
            vk::ImageMemoryBarrier2::default()
                .src_stage_mask(src_stage)
                .src_access_mask(src_access)
                .dst_stage_mask(dst_stage)
                .dst_access_mask(dst_access)
                .old_layout(old)
                .new_layout(new)
                .image(target)
                .subresource_range(RANGE)
        };
        let transfer = vk::PipelineStageFlags2::ALL_TRANSFER;
        // SAFETY: the command buffer is not in use (fence); every handle is live; the
        // barriers order the acquire (semaphore wait at ALL_TRANSFER) before the layout
        // change, the clear before the copy, the copy before the readback and the present.
        unsafe {
            device.reset_fences(&[self.fence])?;
            device.reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())?;
            device.begin_command_buffer(
                cmd,
                &vk::CommandBufferBeginInfo::default()
                    .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
            )?;
            let to_dst = [barrier(
                transfer,
                vk::AccessFlags2::NONE,
                transfer,
                vk::AccessFlags2::TRANSFER_WRITE,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            )];
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&to_dst),
            );
            if !covered {
                let c = |i: usize| f32::from(background[i]) / 255.0;
                let color = if bgra {
                    [c(2), c(1), c(0), c(3)]
                } else {
                    [c(0), c(1), c(2), c(3)]
                };
                device.cmd_clear_color_image(
                    cmd,
                    target,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &vk::ClearColorValue { float32: color },
                    &[RANGE],
                );
                let after_clear = [barrier(
                    transfer,
                    vk::AccessFlags2::TRANSFER_WRITE,
                    transfer,
                    vk::AccessFlags2::TRANSFER_WRITE,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                )];
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().image_memory_barriers(&after_clear),
                );
            }
            device.cmd_copy_buffer_to_image(
                cmd,
                staging_buffer,
                target,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            );
            let mut last = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
            if let (Some(buffer), true) = (readback_buffer, readback) {
                let to_src = [barrier(
                    transfer,
                    vk::AccessFlags2::TRANSFER_WRITE,
                    transfer,
                    vk::AccessFlags2::TRANSFER_READ,
                    last,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                )];
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().image_memory_barriers(&to_src),
                );
                device.cmd_copy_image_to_buffer(
                    cmd,
                    target,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    buffer,
                    &[region],
                );
                let to_host = [vk::MemoryBarrier2::default()
                    .src_stage_mask(transfer)
                    .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                    .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                    .dst_access_mask(vk::AccessFlags2::HOST_READ)];
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().memory_barriers(&to_host),
                );
                last = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
            }
            let to_present = [barrier(
                transfer,
                vk::AccessFlags2::TRANSFER_WRITE,
                vk::PipelineStageFlags2::NONE,
                vk::AccessFlags2::NONE,
                last,
                vk::ImageLayout::PRESENT_SRC_KHR,
            )];
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&to_present),
            );
            device.end_command_buffer(cmd)?;
            let waits = [vk::SemaphoreSubmitInfo::default()
                .semaphore(self.acquired)
                .stage_mask(transfer)];
            let signals = [vk::SemaphoreSubmitInfo::default()
                .semaphore(self.copied[index as usize])
                .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
            let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            device.queue_submit2(
                self.queue,
                &[vk::SubmitInfo2::default()
                    .wait_semaphore_infos(&waits)
                    .command_buffer_infos(&cmds)
                    .signal_semaphore_infos(&signals)],
                self.fence,
            )?;
            let wait = [self.copied[index as usize]];
            let swapchains = [self.swapchain];
            let indices = [index];
            match self.swapchain_fn.queue_present(
                self.queue,
                &vk::PresentInfoKHR::default()
                    .wait_semaphores(&wait)
                    .swapchains(&swapchains)
                    .image_indices(&indices),
            ) {
                Ok(false) => {}
                Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.stale = true,
                Err(e) => return Err(e).context("vkQueuePresentKHR"),
            }
        }
        let Some(ptr) = readback_ptr else {
            return Ok(Presented::Shown(None));
        };
        // SAFETY: the copy's submission is complete after the fence wait; the buffer holds
        // `copy_w` x `copy_h` pixels at a row length of `w`.
        let pixels = unsafe {
            self.device.wait_for_fences(&[self.fence], true, u64::MAX)?;
            std::slice::from_raw_parts(ptr, bytes as usize)
        };
        let mut out = RgbaImage::new(copy_w, copy_h);
        for y in 0..copy_h {
            let row = (y * w * 4) as usize;
            let src = &pixels[row..row + (copy_w * 4) as usize];
            let dst_row = &mut out.as_mut()[(y * copy_w * 4) as usize..][..(copy_w * 4) as usize];
            dst_row.copy_from_slice(src);
        }
        if bgra {
            for px in out.as_mut().chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        Ok(Presented::Shown(Some(out)))
    }
}

/// Picks a Vulkan 1.3 device with a graphics + compute queue family that presents to the
/// surface (a discrete GPU first), and creates the device with the swapchain extension and
/// the features vkcurves needs.
fn pick_device(
    instance: &ash::Instance,
    surface_fn: &ash::khr::surface::Instance,
    surface: vk::SurfaceKHR,
    choice: Option<&str>,
) -> Result<(vk::PhysicalDevice, u32, ash::Device)> {
    // SAFETY: plain queries on a live instance.
    let pds = unsafe { instance.enumerate_physical_devices() }?;
    let mut candidates = Vec::new();
    for (index, &pd) in pds.iter().enumerate() {
        // SAFETY: plain queries on a live physical device.
        let props = unsafe { instance.get_physical_device_properties(pd) };
        let name = props
            .device_name_as_c_str()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        if let Some(c) = choice {
            let by_index = c.parse::<usize>().ok() == Some(index);
            if !by_index && !name.to_lowercase().contains(&c.to_lowercase()) {
                continue;
            }
        }
        if props.api_version < vk::API_VERSION_1_3 {
            continue;
        }
        // SAFETY: as above.
        let families = unsafe { instance.get_physical_device_queue_family_properties(pd) };
        let want = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
        for (f, q) in families.iter().enumerate() {
            // SAFETY: `f` is a queue family of `pd`; the surface is live.
            let presents =
                unsafe { surface_fn.get_physical_device_surface_support(pd, f as u32, surface) }
                    .unwrap_or(false);
            if q.queue_flags.contains(want) && presents {
                let discrete = props.device_type == vk::PhysicalDeviceType::DISCRETE_GPU;
                candidates.push((!discrete, pd, f as u32));
                break;
            }
        }
    }
    candidates.sort_by_key(|c| c.0);
    let Some(&(_, physical, family)) = candidates.first() else {
        bail!(
            "no Vulkan 1.3 device{} has a graphics+compute queue that can present to this window",
            choice
                .map(|c| format!(" matching {c:?}"))
                .unwrap_or_default()
        );
    };
    let (features10, mut features13) = vkcurves::Context::required_features();
    let mut features2 = vk::PhysicalDeviceFeatures2::default()
        .features(features10)
        .push_next(&mut features13);
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(family)
        .queue_priorities(&priorities)];
    let extensions = [ash::khr::swapchain::NAME.as_ptr()];
    // SAFETY: the create info and its chain live across the call.
    let device = unsafe {
        instance.create_device(
            physical,
            &vk::DeviceCreateInfo::default()
                .queue_create_infos(&queues)
                .enabled_extension_names(&extensions)
                .push_next(&mut features2),
            None,
        )
    }
    .context("creating the Vulkan device")?;
    Ok((physical, family, device))
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // SAFETY: vkcurves' context (dropped before the Gpu) has destroyed its objects; the
        // device is idle before anything is destroyed; every handle is destroyed once.
        unsafe {
            let _ = self.device.device_wait_idle();
            for b in [self.staging.take(), self.readback.take()]
                .into_iter()
                .flatten()
            {
                self.device.destroy_buffer(b.buffer, None);
                self.device.free_memory(b.memory, None);
            }
            for s in self.copied.drain(..) {
                self.device.destroy_semaphore(s, None);
            }
            self.device.destroy_semaphore(self.acquired, None);
            self.device.destroy_fence(self.fence, None);
            self.device.destroy_command_pool(self.pool, None);
            self.swapchain_fn.destroy_swapchain(self.swapchain, None);
            self.device.destroy_device(None);
            self.surface_fn.destroy_surface(self.surface, None);
            if let Some((loader, m)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(m, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}
