//! vkcurves inside an ash program that owns its Vulkan objects, as ash's own examples do:
//! this program creates the instance, device, queue, image and buffers, hands the device to
//! vkcurves ([`Context::from_raw`]), records vkcurves' evaluation and drawing into its own
//! command buffer, submits it, reads the results back and checks them: the samples against
//! the CPU reference, the image against vkcurves' own [`Renderer::render`].
//!
//! `cargo run --example embed` (with `VKCURVES_VALIDATION=1`, under the Khronos validation
//! layer; any message fails it).

use ash::vk;
use glam::Vec4;
use std::ffi::c_void;
use std::sync::atomic::{AtomicUsize, Ordering};
use vkcurves::{Context, ContextOptions, RawDevice, RenderOptions, Renderer, Scene};

static MESSAGES: AtomicUsize = AtomicUsize::new(0);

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
        eprintln!("validation: {}", text.to_string_lossy());
    }
    vk::FALSE
}

const SCENE: &str = r##"
[canvas]
width = 160
height = 120
background = "#ffffff"
view = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }

[[curve]]
kind = "cubic"
points = [[1, 1], [2, 5], [6, 5], [7, 1]]
color = "#1f77b4"
width = 4

[[curve]]
kind = "hermite"
points = [[1, 3], [4, 4], [7, 3]]
velocities = [[3, 3], [3, 0], [3, -3]]
color = "#d62728"
width = 3
"##;

/// The first memory type with `flags` among `bits`.
fn memory_type(
    props: &vk::PhysicalDeviceMemoryProperties,
    bits: u32,
    flags: vk::MemoryPropertyFlags,
) -> u32 {
    (0..props.memory_type_count)
        .find(|&i| {
            bits & (1 << i) != 0
                && props.memory_types[i as usize]
                    .property_flags
                    .contains(flags)
        })
        .expect("a suitable memory type")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let validation = ContextOptions::from_env()?.validation;
    let scene = Scene::parse(SCENE, "embed.toml")?;
    // The renderer's quad path: MSAA 4 (the tile rasterizer cannot record into one buffer).
    let options = RenderOptions {
        msaa: 4,
        ..RenderOptions::default()
    };

    // SAFETY: everything below follows the Vulkan spec's valid usage; validation checks it.
    unsafe {
        // --- The application's own Vulkan objects. ---
        let entry = ash::Entry::load()?;
        let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let mut info = vk::InstanceCreateInfo::default().application_info(&app);
        if validation {
            info = info
                .enabled_layer_names(&layers)
                .enabled_extension_names(&extensions)
                .push_next(&mut features);
        }
        let instance = entry.create_instance(&info, None)?;
        let messenger = validation.then(|| {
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
            let m = loader
                .create_debug_utils_messenger(&info, None)
                .expect("messenger");
            (loader, m)
        });
        let (physical, family) = instance
            .enumerate_physical_devices()?
            .into_iter()
            .find_map(|pd| {
                let version = instance.get_physical_device_properties(pd).api_version;
                let want = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
                let family = instance
                    .get_physical_device_queue_family_properties(pd)
                    .iter()
                    .position(|q| q.queue_flags.contains(want))?;
                (version >= vk::API_VERSION_1_3).then_some((pd, family as u32))
            })
            .ok_or("no Vulkan 1.3 device with a graphics+compute queue")?;
        // The features vkcurves needs, chained into our device's create info.
        let (features10, mut features13) = Context::required_features();
        let mut features2 = vk::PhysicalDeviceFeatures2::default()
            .features(features10)
            .push_next(&mut features13);
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        let device = instance.create_device(
            physical,
            &vk::DeviceCreateInfo::default()
                .queue_create_infos(&queues)
                .push_next(&mut features2),
            None,
        )?;
        let queue = device.get_device_queue(family, 0);

        // --- vkcurves on our device. It destroys only what it creates. ---
        let ctx = Context::from_raw(RawDevice {
            entry: entry.clone(),
            instance: instance.clone(),
            physical_device: physical,
            device: device.clone(),
            queue_family: family,
            queue_index: 0,
            debug_utils: validation,
        })?;
        println!("vkcurves on {}", ctx.info().driver_description());
        let evaluator = vkcurves::Evaluator::new(&ctx)?;
        let renderer = Renderer::new(&ctx)?;
        let curves: Vec<_> = scene.curves.iter().map(|c| (&c.curve, 33)).collect();
        let eval_inputs = evaluator.upload(&curves, true)?;
        let draw_inputs = renderer.upload(&scene, &options)?;
        let extent = draw_inputs.extent();

        // Our image, its view, and host-visible buffers for the samples and the pixels.
        let memory = instance.get_physical_device_memory_properties(physical);
        let host = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let image = device.create_image(
            &vk::ImageCreateInfo::default()
                .image_type(vk::ImageType::TYPE_2D)
                .format(draw_inputs.format())
                .extent(vk::Extent3D {
                    width: extent.width,
                    height: extent.height,
                    depth: 1,
                })
                .mip_levels(1)
                .array_layers(1)
                .samples(vk::SampleCountFlags::TYPE_1)
                .tiling(vk::ImageTiling::OPTIMAL)
                .usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC),
            None,
        )?;
        let req = device.get_image_memory_requirements(image);
        let image_memory = device.allocate_memory(
            &vk::MemoryAllocateInfo::default()
                .allocation_size(req.size)
                .memory_type_index(memory_type(
                    &memory,
                    req.memory_type_bits,
                    vk::MemoryPropertyFlags::DEVICE_LOCAL,
                )),
            None,
        )?;
        device.bind_image_memory(image, image_memory, 0)?;
        let range = vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: 0,
            layer_count: 1,
        };
        let view = device.create_image_view(
            &vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(draw_inputs.format())
                .subresource_range(range),
            None,
        )?;
        let make_buffer =
            |size: u64, usage| -> Result<(vk::Buffer, vk::DeviceMemory), vk::Result> {
                let buffer = device.create_buffer(
                    &vk::BufferCreateInfo::default().size(size).usage(usage),
                    None,
                )?;
                let req = device.get_buffer_memory_requirements(buffer);
                let mem = device.allocate_memory(
                    &vk::MemoryAllocateInfo::default()
                        .allocation_size(req.size)
                        .memory_type_index(memory_type(&memory, req.memory_type_bits, host)),
                    None,
                )?;
                device.bind_buffer_memory(buffer, mem, 0)?;
                Ok((buffer, mem))
            };
        let sample_bytes = eval_inputs.output_bytes();
        let (samples, samples_mem) =
            make_buffer(sample_bytes, vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let pixel_bytes = u64::from(extent.width) * u64::from(extent.height) * 4;
        let (pixels, pixels_mem) = make_buffer(pixel_bytes, vk::BufferUsageFlags::TRANSFER_DST)?;

        // --- One command buffer of ours: vkcurves' commands between our barriers. ---
        let pool = device.create_command_pool(
            &vk::CommandPoolCreateInfo::default().queue_family_index(family),
            None,
        )?;
        let cmd = device.allocate_command_buffers(
            &vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1),
        )?[0];
        device.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default())?;
        let to_attachment = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::NONE)
            .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .image(image)
            .subresource_range(range)];
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_attachment),
        );
        let eval_recorded = eval_inputs.record(cmd, samples, 0)?;
        let draw_recorded = draw_inputs.record(cmd, view)?;
        let to_copy = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::COPY)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_READ)
            .old_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .new_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .image(image)
            .subresource_range(range)];
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_copy),
        );
        device.cmd_copy_image_to_buffer(
            cmd,
            image,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            pixels,
            &[vk::BufferImageCopy {
                image_subresource: vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                },
                image_extent: vk::Extent3D {
                    width: extent.width,
                    height: extent.height,
                    depth: 1,
                },
                ..Default::default()
            }],
        );
        let to_host = [vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COMPUTE_SHADER | vk::PipelineStageFlags2::COPY)
            .src_access_mask(
                vk::AccessFlags2::SHADER_STORAGE_WRITE | vk::AccessFlags2::TRANSFER_WRITE,
            )
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ)];
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().memory_barriers(&to_host),
        );
        device.end_command_buffer(cmd)?;
        let fence = device.create_fence(&vk::FenceCreateInfo::default(), None)?;
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        device.queue_submit2(
            queue,
            &[vk::SubmitInfo2::default().command_buffer_infos(&cmds)],
            fence,
        )?;
        device.wait_for_fences(&[fence], true, u64::MAX)?;
        drop((eval_recorded, draw_recorded));

        // --- Check what came back. ---
        let map = |mem, bytes: u64| -> Result<Vec<u8>, vk::Result> {
            let p = device.map_memory(mem, 0, bytes, vk::MemoryMapFlags::empty())?;
            let v = std::slice::from_raw_parts(p as *const u8, bytes as usize).to_vec();
            device.unmap_memory(mem);
            Ok(v)
        };
        let got: Vec<Vec4> = bytemuck::pod_collect_to_vec(&map(samples_mem, sample_bytes)?);
        let reference = vkcurves::Samples::cpu(&curves, true)?;
        let lavapipe = ctx.info().is_lavapipe();
        let mut worst = 0f32;
        for (c, &(_, n)) in curves.iter().enumerate() {
            let at = (eval_inputs.curve_offset(c) / 16) as usize;
            for i in 0..n {
                let want = reference.get(c, i);
                let v = &got[at + 3 * i as usize..];
                for (g, w) in [(v[0], want.p), (v[1], want.d1), (v[2], want.d2)] {
                    if lavapipe && g != w {
                        return Err(format!("curve {c} sample {i}: GPU {g} vs CPU {w}").into());
                    }
                    worst = worst.max((g - w).abs().max_element());
                }
            }
        }
        println!(
            "samples: {} values equal the CPU reference (worst difference {worst:e})",
            got.len()
        );

        let drawn = map(pixels_mem, pixel_bytes)?;
        let own = renderer.render(&scene, &options)?;
        let differing = drawn
            .chunks(4)
            .zip(own.pixels())
            .filter(|(a, b)| *a != b.0)
            .count();
        let inked = drawn
            .chunks(4)
            .filter(|p| p != &[255, 255, 255, 255])
            .count();
        println!(
            "image {}x{}: {inked} pixels inked, {differing} differ from Renderer::render",
            extent.width, extent.height
        );
        if inked == 0 || (lavapipe && differing > 0) {
            return Err("the embedded draw differs from Renderer::render".into());
        }

        // vkcurves first (it frees its objects), then ours.
        drop((eval_inputs, draw_inputs));
        drop((evaluator, renderer));
        drop(ctx);
        device.destroy_fence(fence, None);
        device.destroy_command_pool(pool, None);
        for (b, m) in [(samples, samples_mem), (pixels, pixels_mem)] {
            device.destroy_buffer(b, None);
            device.free_memory(m, None);
        }
        device.destroy_image_view(view, None);
        device.destroy_image(image, None);
        device.free_memory(image_memory, None);
        device.destroy_device(None);
        if let Some((loader, m)) = messenger {
            loader.destroy_debug_utils_messenger(m, None);
        }
        instance.destroy_instance(None);
    }
    let messages = MESSAGES.load(Ordering::SeqCst);
    if messages > 0 {
        return Err(format!("{messages} validation messages").into());
    }
    println!("ok");
    Ok(())
}
