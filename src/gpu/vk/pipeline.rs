//! Shader modules, descriptor set layouts, pipeline layouts with push constants, compute and
//! graphics pipelines with specialization constants, and per-call descriptor sets.

use super::buffer::TexelView;
use super::{Buffer, Check, Context, VkError};
use ash::vk;

/// A pipeline with its layout and descriptor set layout (one set).
pub struct Pipeline<'c> {
    ctx: &'c Context,
    pub(crate) set_layout: vk::DescriptorSetLayout,
    pub(crate) layout: vk::PipelineLayout,
    pub(crate) raw: vk::Pipeline,
    pub(crate) bind_point: vk::PipelineBindPoint,
    pub(crate) push_stages: vk::ShaderStageFlags,
    bindings: Vec<BindingKind>,
}

/// The descriptor type of one binding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// `buffer { ... }` in GLSL.
    StorageBuffer,
    /// `samplerBuffer` / `usamplerBuffer` read with `texelFetch`: on lavapipe about five
    /// times cheaper per load than a storage buffer.
    UniformTexelBuffer,
}

impl BindingKind {
    fn descriptor_type(self) -> vk::DescriptorType {
        match self {
            BindingKind::StorageBuffer => vk::DescriptorType::STORAGE_BUFFER,
            BindingKind::UniformTexelBuffer => vk::DescriptorType::UNIFORM_TEXEL_BUFFER,
        }
    }
}

/// What a pipeline binds: `bindings[i]` at binding i of set 0, visible to `stages`, and
/// `push_constant_size` bytes of push constants.
pub struct PipelineLayoutDesc<'a> {
    /// The descriptor type of each binding, in binding order.
    pub bindings: &'a [BindingKind],
    /// The stages that see the bindings and the push constants.
    pub stages: vk::ShaderStageFlags,
    /// Size of the push-constant block (one range from offset 0).
    pub push_constant_size: u32,
}

/// One resource for [`Pipeline::bind`], in binding order. The set borrows every buffer for
/// `'a` and takes texel views over, so nothing it binds can go while it exists.
pub enum Resource<'a> {
    /// `range` bytes of a buffer from `offset` (a multiple of minStorageBufferOffsetAlignment).
    Storage {
        /// The buffer.
        buffer: &'a Buffer<'a>,
        /// Byte offset of the range.
        offset: u64,
        /// Bytes in the range.
        range: u64,
    },
    /// A whole storage buffer (the stage-code probes bind these).
    #[cfg_attr(not(feature = "testing"), allow(dead_code))]
    WholeStorage(&'a Buffer<'a>),
    /// A texel-buffer view (`samplerBuffer` / `usamplerBuffer`), kept by the set.
    Texel(TexelView<'a>),
    /// A range of a buffer vkcurves did not create ([`Resource::raw_storage`]).
    RawStorage {
        /// The buffer.
        buffer: vk::Buffer,
        /// Byte offset of the range.
        offset: u64,
        /// Bytes in the range.
        range: u64,
    },
}

impl Resource<'_> {
    /// A range of a caller's buffer.
    ///
    /// # Safety
    /// `buffer` is a valid buffer of the context's device with `STORAGE_BUFFER` usage,
    /// `offset..offset + range` lies inside it, `offset` is a multiple of
    /// `minStorageBufferOffsetAlignment`, and it outlives every execution of commands
    /// recorded with the set.
    pub unsafe fn raw_storage(buffer: vk::Buffer, offset: u64, range: u64) -> Resource<'static> {
        Resource::RawStorage {
            buffer,
            offset,
            range,
        }
    }
}

/// Specialization constants: `(constant_id, value)`, every constant 32 bits wide (GLSL `uint`,
/// `int`, or `bool` as 0/1).
pub type Specialization<'a> = &'a [(u32, u32)];

/// Keeps the data a `vk::SpecializationInfo` points at.
struct SpecData {
    entries: Vec<vk::SpecializationMapEntry>,
    data: Vec<u8>,
}

impl SpecData {
    fn new(constants: Specialization<'_>) -> SpecData {
        let entries = constants
            .iter()
            .enumerate()
            .map(|(i, &(id, _))| vk::SpecializationMapEntry {
                constant_id: id,
                offset: 4 * i as u32,
                size: 4,
            })
            .collect();
        let data = constants
            .iter()
            .flat_map(|&(_, v)| v.to_ne_bytes())
            .collect();
        SpecData { entries, data }
    }

    fn info(&self) -> vk::SpecializationInfo<'_> {
        vk::SpecializationInfo::default()
            .map_entries(&self.entries)
            .data(&self.data)
    }
}

/// The graphics state [`Pipeline::graphics`] takes: stroke-style pipelines draw triangle
/// lists without vertex buffers into one color attachment (plus an optional depth one).
pub struct GraphicsDesc<'a> {
    /// SPIR-V of the vertex stage.
    pub vertex: &'a [u32],
    /// SPIR-V of the fragment stage.
    pub fragment: &'a [u32],
    /// Applied to both stages.
    pub specialization: Specialization<'a>,
    /// The color attachment's format.
    pub color_format: vk::Format,
    /// The depth attachment's format, if there is one.
    pub depth_format: Option<vk::Format>,
    /// Samples per pixel of the attachments.
    pub samples: vk::SampleCountFlags,
    /// Run the fragment shader per sample (exact coverage of analytic shapes under MSAA).
    pub sample_shading: bool,
    /// Depth test with this compare op, depth writes on.
    pub depth_test: Option<vk::CompareOp>,
    /// The stencil attachment's format (the depth attachment's, a combined format), if the
    /// rendering has one.
    pub stencil_format: Option<vk::Format>,
    /// The stencil test for front- and back-facing triangles, if any.
    pub stencil: Option<(vk::StencilOpState, vk::StencilOpState)>,
    /// The color attachment's blend state.
    pub blend: vk::PipelineColorBlendAttachmentState,
}

fn shader_module(device: &ash::Device, words: &[u32]) -> Result<vk::ShaderModule, VkError> {
    let info = vk::ShaderModuleCreateInfo::default().code(words);
    // SAFETY: `words` is SPIR-V produced by build.rs.
    unsafe { device.create_shader_module(&info, None) }.check("vkCreateShaderModule")
}

impl<'c> Pipeline<'c> {
    fn layouts(
        ctx: &'c Context,
        layout_desc: &PipelineLayoutDesc<'_>,
    ) -> Result<Pipeline<'c>, VkError> {
        let device = ctx.device();
        let bindings: Vec<_> = (0..)
            .zip(layout_desc.bindings)
            .map(|(i, kind)| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(i)
                    .descriptor_type(kind.descriptor_type())
                    .descriptor_count(1)
                    .stage_flags(layout_desc.stages)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid create infos; objects are destroyed in Drop (null handles are ignored).
        let set_layout = unsafe { device.create_descriptor_set_layout(&info, None) }
            .check("vkCreateDescriptorSetLayout")?;
        let mut p = Pipeline {
            ctx,
            set_layout,
            layout: vk::PipelineLayout::null(),
            raw: vk::Pipeline::null(),
            bind_point: vk::PipelineBindPoint::COMPUTE,
            push_stages: layout_desc.stages,
            bindings: layout_desc.bindings.to_vec(),
        };
        let ranges = [vk::PushConstantRange::default()
            .stage_flags(layout_desc.stages)
            .offset(0)
            .size(layout_desc.push_constant_size)];
        let set_layouts = [set_layout];
        let info = vk::PipelineLayoutCreateInfo::default()
            .set_layouts(&set_layouts)
            .push_constant_ranges(&ranges);
        // SAFETY: valid create info; destroyed in Drop (null handles are ignored).
        p.layout = unsafe { device.create_pipeline_layout(&info, None) }
            .check("vkCreatePipelineLayout")?;
        Ok(p)
    }

    /// A compute pipeline from SPIR-V with entry point `main`.
    pub fn compute(
        ctx: &'c Context,
        spirv: &[u32],
        specialization: Specialization<'_>,
        layout_desc: &PipelineLayoutDesc<'_>,
    ) -> Result<Self, VkError> {
        let mut p = Self::layouts(ctx, layout_desc)?;
        let device = ctx.device();
        let module = shader_module(device, spirv)?;
        let spec = SpecData::new(specialization);
        let spec_info = spec.info();
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module)
            .name(c"main")
            .specialization_info(&spec_info);
        let info = [vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(p.layout)];
        // SAFETY: valid module and layout; the module may be destroyed after creation.
        let result =
            unsafe { device.create_compute_pipelines(vk::PipelineCache::null(), &info, None) };
        // SAFETY: no pipeline creation uses the module after this.
        unsafe { device.destroy_shader_module(module, None) };
        p.raw = result
            .map_err(|(_, e)| e)
            .check("vkCreateComputePipelines")?[0];
        Ok(p)
    }

    /// A graphics pipeline for dynamic rendering: triangle list, no vertex input, dynamic
    /// viewport and scissor.
    pub fn graphics(
        ctx: &'c Context,
        desc: &GraphicsDesc<'_>,
        layout_desc: &PipelineLayoutDesc<'_>,
    ) -> Result<Self, VkError> {
        let mut p = Self::layouts(ctx, layout_desc)?;
        p.bind_point = vk::PipelineBindPoint::GRAPHICS;
        let device = ctx.device();
        let vs = shader_module(device, desc.vertex)?;
        let fs = match shader_module(device, desc.fragment) {
            Ok(m) => m,
            Err(e) => {
                // SAFETY: no pipeline creation uses the module after this.
                unsafe { device.destroy_shader_module(vs, None) };
                return Err(e);
            }
        };
        let spec = SpecData::new(desc.specialization);
        let spec_info = spec.info();
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(vs)
                .name(c"main")
                .specialization_info(&spec_info),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(fs)
                .name(c"main")
                .specialization_info(&spec_info),
        ];
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default();
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
            .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::NONE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(desc.samples)
            .sample_shading_enable(desc.sample_shading)
            .min_sample_shading(1.0);
        let mut depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default();
        if let Some(op) = desc.depth_test {
            depth_stencil = depth_stencil
                .depth_test_enable(true)
                .depth_write_enable(true)
                .depth_compare_op(op);
        }
        if let Some((front, back)) = desc.stencil {
            depth_stencil = depth_stencil
                .stencil_test_enable(true)
                .front(front)
                .back(back);
        }
        let attachments = [desc.blend];
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let formats = [desc.color_format];
        let mut rendering =
            vk::PipelineRenderingCreateInfo::default().color_attachment_formats(&formats);
        if let Some(f) = desc.depth_format {
            rendering = rendering.depth_attachment_format(f);
        }
        if let Some(f) = desc.stencil_format {
            rendering = rendering.stencil_attachment_format(f);
        }
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth_stencil)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(p.layout)
            .push_next(&mut rendering)];
        // SAFETY: every pointer in `info` refers to locals that outlive the call.
        let result =
            unsafe { device.create_graphics_pipelines(vk::PipelineCache::null(), &info, None) };
        // SAFETY: no pipeline creation uses the module after this.
        unsafe {
            device.destroy_shader_module(vs, None);
            device.destroy_shader_module(fs, None);
        }
        p.raw = result
            .map_err(|(_, e)| e)
            .check("vkCreateGraphicsPipelines")?[0];
        Ok(p)
    }

    /// A descriptor set binding `resources` to bindings 0.., in a pool of its own.
    ///
    /// # Panics
    /// If the resources do not match the pipeline's [`PipelineLayoutDesc`] one for one.
    ///
    /// The set borrows what it binds, so a bound buffer cannot be dropped while the set
    /// exists (and [`super::command::Recorder`] keeps the set until the GPU is done):
    ///
    /// ```compile_fail,E0505
    /// # use vkcurves::testing::vk::*;
    /// # fn f(ctx: &vkcurves::Context, pipeline: &Pipeline<'_>) -> Result<(), vkcurves::VkError> {
    /// let buffer = Buffer::new(ctx, "out", 64, BufferUsage::STORAGE_BUFFER, Location::GpuOnly)?;
    /// let set = pipeline.bind(vec![Resource::WholeStorage(&buffer)])?;
    /// drop(buffer); // error[E0505]: cannot move out of `buffer` because it is borrowed
    /// submit_and_wait(ctx, |rec| rec.bind(pipeline, &set))?;
    /// # Ok(())
    /// # }
    /// ```
    pub fn bind<'r>(&self, resources: Vec<Resource<'r>>) -> Result<DescriptorSet<'r>, VkError>
    where
        'c: 'r,
    {
        assert_eq!(
            resources.len(),
            self.bindings.len(),
            "one resource per binding"
        );
        let device = self.ctx.device();
        let sizes: Vec<_> = self
            .bindings
            .iter()
            .map(|k| vk::DescriptorPoolSize {
                ty: k.descriptor_type(),
                descriptor_count: 1,
            })
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid create info; destroyed by DescriptorSet's Drop.
        let pool = unsafe { device.create_descriptor_pool(&info, None) }
            .check("vkCreateDescriptorPool")?;
        let mut set = DescriptorSet {
            ctx: self.ctx,
            pool,
            raw: vk::DescriptorSet::null(),
            views: Vec::new(),
            _bound: std::marker::PhantomData,
        };
        let layouts = [self.set_layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: a pool made for one set of this layout.
        set.raw = unsafe { device.allocate_descriptor_sets(&alloc) }
            .check("vkAllocateDescriptorSets")?[0];
        let raw = set.raw;
        let buffer_infos: Vec<[vk::DescriptorBufferInfo; 1]> = resources
            .iter()
            .map(|r| match *r {
                Resource::Storage {
                    buffer,
                    offset,
                    range,
                } => [vk::DescriptorBufferInfo {
                    buffer: buffer.raw(),
                    offset,
                    range,
                }],
                Resource::WholeStorage(buffer) => [vk::DescriptorBufferInfo {
                    buffer: buffer.raw(),
                    offset: 0,
                    range: vk::WHOLE_SIZE,
                }],
                Resource::RawStorage {
                    buffer,
                    offset,
                    range,
                } => [vk::DescriptorBufferInfo {
                    buffer,
                    offset,
                    range,
                }],
                Resource::Texel(_) => [vk::DescriptorBufferInfo::default()],
            })
            .collect();
        let views: Vec<[vk::BufferView; 1]> = resources
            .iter()
            .map(|r| match r {
                Resource::Texel(v) => [v.raw()],
                _ => [vk::BufferView::null()],
            })
            .collect();
        let writes: Vec<_> = resources
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let expected = self.bindings[i];
                let w = vk::WriteDescriptorSet::default()
                    .dst_set(raw)
                    .dst_binding(i as u32)
                    .descriptor_type(expected.descriptor_type());
                match r {
                    Resource::Texel(_) => {
                        assert_eq!(expected, BindingKind::UniformTexelBuffer, "binding {i}");
                        w.texel_buffer_view(&views[i])
                    }
                    _ => {
                        assert_eq!(expected, BindingKind::StorageBuffer, "binding {i}");
                        w.buffer_info(&buffer_infos[i])
                    }
                }
            })
            .collect();
        // SAFETY: the set is not in use by any command buffer yet.
        unsafe { device.update_descriptor_sets(&writes, &[]) };
        drop(writes);
        set.views = resources
            .into_iter()
            .filter_map(|r| match r {
                Resource::Texel(v) => Some(v),
                _ => None,
            })
            .collect();
        Ok(set)
    }
}

impl Drop for Pipeline<'_> {
    fn drop(&mut self) {
        let device = self.ctx.device();
        // SAFETY: submissions are synchronous, so the pipeline is idle; null handles are no-ops.
        unsafe {
            device.destroy_pipeline(self.raw, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

/// A descriptor set and the pool it came from. `'r` is the borrow of everything it binds
/// (and of the context); the texel views it binds are its own.
pub struct DescriptorSet<'r> {
    ctx: &'r Context,
    pool: vk::DescriptorPool,
    pub(crate) raw: vk::DescriptorSet,
    /// Destroyed after the pool (fields drop after Drop::drop).
    views: Vec<TexelView<'r>>,
    _bound: std::marker::PhantomData<&'r ()>,
}

impl DescriptorSet<'_> {
    /// The context it was made on.
    pub(crate) fn context(&self) -> &Context {
        self.ctx
    }
}

impl Pipeline<'_> {
    /// The context it was made on.
    pub(crate) fn context(&self) -> &Context {
        self.ctx
    }
}

impl Drop for DescriptorSet<'_> {
    fn drop(&mut self) {
        // SAFETY: submissions are synchronous, so the set is idle; this frees it too.
        unsafe { self.ctx.device().destroy_descriptor_pool(self.pool, None) };
    }
}
