//! [`Buffer`]: a `VkBuffer` with its gpu-allocator memory, freed on Drop; [`TexelView`]: a
//! `VkBufferView` that lets shaders read a buffer as a texel buffer.

use super::{Check, Context, VkError};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

/// A buffer and its memory. Borrows the [`Context`], so it cannot outlive the device.
pub struct Buffer<'c> {
    ctx: &'c Context,
    raw: vk::Buffer,
    allocation: Option<Allocation>,
    size: u64,
}

impl<'c> Buffer<'c> {
    /// A buffer of `size` bytes in `location`. Sizes under 16 bytes are rounded up to 16, so
    /// an empty batch still has a valid buffer to bind.
    pub fn new(
        ctx: &'c Context,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Buffer<'c>, VkError> {
        let size = size.max(16);
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        let device = ctx.device();
        // SAFETY: valid create info; the buffer is destroyed in Drop or on the error path below.
        let raw = unsafe { device.create_buffer(&info, None) }.check("vkCreateBuffer")?;
        ctx.set_name(raw, name);
        // SAFETY: a live object of this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(raw) };
        let allocation = ctx.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        });
        let allocation = match allocation {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: the buffer is unused.
                unsafe { device.destroy_buffer(raw, None) };
                return Err(e.into());
            }
        };
        let buffer = Buffer {
            ctx,
            raw,
            allocation: Some(allocation),
            size,
        };
        let a = buffer.allocation.as_ref().unwrap();
        // SAFETY: memory from the allocator satisfies the buffer's requirements.
        unsafe { device.bind_buffer_memory(raw, a.memory(), a.offset()) }
            .check("vkBindBufferMemory")?;
        Ok(buffer)
    }

    /// A host-visible buffer with `usage` holding `data`.
    pub fn with_data<T: bytemuck::Pod>(
        ctx: &'c Context,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[T],
    ) -> Result<Buffer<'c>, VkError> {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let mut b = Buffer::new(
            ctx,
            name,
            bytes.len() as u64,
            usage,
            MemoryLocation::CpuToGpu,
        )?;
        b.mapped_mut()[..bytes.len()].copy_from_slice(bytes);
        Ok(b)
    }

    /// The `VkBuffer`, to bind or copy.
    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }

    /// Its size in bytes (at least 16).
    pub fn size(&self) -> u64 {
        self.size
    }

    /// The mapped bytes of a host-visible buffer.
    ///
    /// # Panics
    /// If the buffer is not host-visible (made with `MemoryLocation::GpuOnly`).
    pub fn mapped(&self) -> &[u8] {
        let a = self.allocation.as_ref().unwrap();
        &a.mapped_slice().expect("buffer is not host-visible")[..self.size as usize]
    }

    /// The mapped memory of a host-visible buffer as `T`s (as many as fit).
    ///
    /// # Panics
    /// If the buffer is not host-visible, or its mapping is not aligned for `T` (allocations
    /// are aligned to at least the buffer's required alignment, 16 bytes or more on every
    /// device we know).
    pub fn mapped_as<T: bytemuck::Pod>(&self) -> &[T] {
        let bytes = self.mapped();
        let n = bytes.len() / std::mem::size_of::<T>();
        bytemuck::cast_slice(&bytes[..n * std::mem::size_of::<T>()])
    }

    /// A view of `range` bytes from `offset` as a texel buffer of `format` (the buffer needs
    /// `UNIFORM_TEXEL_BUFFER` usage).
    pub fn texel_view(
        &self,
        format: vk::Format,
        offset: u64,
        range: u64,
    ) -> Result<TexelView<'_>, VkError> {
        let limit = u64::from(self.ctx.limits().max_texel_buffer_elements);
        let texel = super::conv::texel_bytes(format).expect("a texel buffer format");
        if range.div_ceil(texel) > limit {
            return Err(VkError::TexelBufferTooLarge {
                elements: range.div_ceil(texel),
                limit,
            });
        }
        let info = vk::BufferViewCreateInfo::default()
            .buffer(self.raw)
            .format(format)
            .offset(offset)
            .range(range);
        // SAFETY: valid create info on a live buffer; the view borrows the buffer.
        let raw = unsafe { self.ctx.device().create_buffer_view(&info, None) }
            .check("vkCreateBufferView")?;
        Ok(TexelView { ctx: self.ctx, raw })
    }

    /// The mapped bytes of a host-visible buffer, for writing.
    pub fn mapped_mut(&mut self) -> &mut [u8] {
        let size = self.size as usize;
        let a = self.allocation.as_mut().unwrap();
        &mut a.mapped_slice_mut().expect("buffer is not host-visible")[..size]
    }
}

impl Drop for Buffer<'_> {
    fn drop(&mut self) {
        // SAFETY: callers wait for the GPU work using the buffer before dropping it (every
        // submission in this crate waits on its fence).
        unsafe { self.ctx.device().destroy_buffer(self.raw, None) };
        if let Some(a) = self.allocation.take() {
            // Freeing can only fail for a foreign allocation; nothing useful to do in Drop.
            let _ = self.ctx.allocator().free(a);
        }
    }
}

/// A texel-buffer view of (part of) a [`Buffer`], which it borrows.
pub struct TexelView<'a> {
    ctx: &'a Context,
    raw: vk::BufferView,
}

impl TexelView<'_> {
    /// The `VkBufferView`, to bind.
    pub fn raw(&self) -> vk::BufferView {
        self.raw
    }
}

impl Drop for TexelView<'_> {
    fn drop(&mut self) {
        // SAFETY: submissions are synchronous, so the view is idle.
        unsafe { self.ctx.device().destroy_buffer_view(self.raw, None) };
    }
}
