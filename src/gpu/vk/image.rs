//! [`Image`]: a 2D `VkImage` with one view and its gpu-allocator memory, freed on Drop.

use super::{Check, Context, VkError};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

/// A 2D image with one view and its memory, for attachments. Borrows the [`Context`], so it
/// cannot outlive the device.
pub struct Image<'c> {
    ctx: &'c Context,
    raw: vk::Image,
    view: vk::ImageView,
    aspect: vk::ImageAspectFlags,
    allocation: Option<Allocation>,
}

impl<'c> Image<'c> {
    /// A device-local 2D image with one mip level and layer, and a view of `aspect`.
    pub fn new(
        ctx: &'c Context,
        name: &str,
        extent: vk::Extent2D,
        format: vk::Format,
        samples: vk::SampleCountFlags,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
    ) -> Result<Image<'c>, VkError> {
        let device = ctx.device();
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: extent.width,
                height: extent.height,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create info; destroyed in Drop (null handles ignored).
        let raw = unsafe { device.create_image(&info, None) }.check("vkCreateImage")?;
        ctx.set_name(raw, name);
        let mut image = Image {
            ctx,
            raw,
            view: vk::ImageView::null(),
            aspect,
            allocation: None,
        };
        // SAFETY: a live object of this device.
        let requirements = unsafe { device.get_image_memory_requirements(raw) };
        let allocation = ctx.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location: MemoryLocation::GpuOnly,
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        // SAFETY: the memory handle is only bound to this image, never freed by us directly.
        let (memory, offset) = (unsafe { allocation.memory() }, allocation.offset());
        image.allocation = Some(allocation);
        // SAFETY: memory from the allocator meets the image's requirements.
        unsafe { device.bind_image_memory(raw, memory, offset) }.check("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(subresource_range(aspect));
        // SAFETY: a view of the image just bound to memory; destroyed in Drop.
        image.view =
            unsafe { device.create_image_view(&view_info, None) }.check("vkCreateImageView")?;
        Ok(image)
    }

    /// The `VkImage`.
    pub fn raw(&self) -> vk::Image {
        self.raw
    }

    /// Its view (of the aspect it was made with).
    pub fn view(&self) -> vk::ImageView {
        self.view
    }

    /// The whole image, with the aspect it was made with.
    pub fn range(&self) -> vk::ImageSubresourceRange {
        subresource_range(self.aspect)
    }
}

/// The whole of a single-level, single-layer image.
pub fn subresource_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    }
}

impl Drop for Image<'_> {
    fn drop(&mut self) {
        let device = self.ctx.device();
        // SAFETY: submissions are synchronous, so the image is idle.
        unsafe {
            device.destroy_image_view(self.view, None);
            device.destroy_image(self.raw, None);
        }
        if let Some(a) = self.allocation.take() {
            let _ = self.ctx.allocator().free(a);
        }
    }
}
