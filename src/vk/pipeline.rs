//! Graphics (with an optional geometry stage) and compute pipelines. Descriptor set layouts and
//! push-constant ranges are built from SPIR-V reflection, so bindings are never implied by order.
use super::deletion::Deletable;
use super::error::{GfxError, GfxResult, VkContext};
use super::gpu::{Gpu, Shared};
use ash::vk;
use std::collections::BTreeMap;
use std::sync::Arc;

/// One reflected descriptor binding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReflectedBinding {
    pub ty: vk::DescriptorType,
    pub count: u32,
    pub name: String,
    pub stages: vk::ShaderStageFlags,
}

/// What the shaders of a pipeline declare: set → binding → descriptor, and the push range.
#[derive(Clone, Debug, Default)]
pub struct Interface {
    pub sets: BTreeMap<u32, BTreeMap<u32, ReflectedBinding>>,
    pub push_size: u32,
    pub push_stages: vk::ShaderStageFlags,
}

/// A SPIR-V module for one stage.
#[derive(Clone)]
pub struct Stage {
    pub file: String,
    pub spirv: Vec<u32>,
}

impl Stage {
    pub fn from_bytes(file: &str, bytes: &[u8]) -> GfxResult<Self> {
        if !bytes.len().is_multiple_of(4) || bytes.len() < 20 {
            return Err(GfxError::Shader { name: file.into(), reason: "not SPIR-V (size)".into() });
        }
        let spirv = bytes.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        Ok(Self { file: file.into(), spirv })
    }
    fn bytes(&self) -> Vec<u8> {
        self.spirv.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

pub fn reflect(stages: &[(vk::ShaderStageFlags, &Stage)]) -> GfxResult<Interface> {
    let mut iface = Interface::default();
    for (flag, stage) in stages {
        let err = |e: String| GfxError::Shader { name: stage.file.clone(), reason: format!("reflection: {e}") };
        let r = rspirv_reflect::Reflection::new_from_spirv(&stage.bytes()).map_err(|e| err(format!("{e:?}")))?;
        for (set, bindings) in r.get_descriptor_sets().map_err(|e| err(format!("{e:?}")))? {
            for (binding, info) in bindings {
                let count = match info.binding_count {
                    rspirv_reflect::BindingCount::One => 1,
                    rspirv_reflect::BindingCount::StaticSized(n) => n as u32,
                    rspirv_reflect::BindingCount::Unbounded => {
                        return Err(err(format!("binding {binding} '{}' is unbounded (no bindless on this device)", info.name)))
                    }
                };
                let ty = vk::DescriptorType::from_raw(info.ty.0 as i32);
                let entry = iface.sets.entry(set).or_default().entry(binding).or_insert(ReflectedBinding {
                    ty,
                    count,
                    name: info.name.clone(),
                    stages: vk::ShaderStageFlags::empty(),
                });
                if entry.ty != ty || entry.count != count {
                    return Err(err(format!("set {set} binding {binding} declared differently in two stages")));
                }
                entry.stages |= *flag;
            }
        }
        if let Some(pc) = r.get_push_constant_range().map_err(|e| err(format!("{e:?}")))? {
            iface.push_size = iface.push_size.max(pc.offset + pc.size);
            iface.push_stages |= *flag;
        }
    }
    Ok(iface)
}

pub struct Pipeline {
    shared: Arc<Shared>,
    pub raw: vk::Pipeline,
    pub layout: vk::PipelineLayout,
    set_layouts: Vec<vk::DescriptorSetLayout>,
    pub bind_point: vk::PipelineBindPoint,
    pub interface: Interface,
    pub name: String,
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        self.shared.defer(Deletable::Pipeline(self.raw));
        self.shared.defer(Deletable::PipelineLayout(self.layout));
        for l in self.set_layouts.drain(..) {
            self.shared.defer(Deletable::SetLayout(l));
        }
    }
}

fn create_layout(gpu: &Gpu, name: &str, iface: &Interface) -> GfxResult<(vk::PipelineLayout, Vec<vk::DescriptorSetLayout>)> {
    let dev = gpu.raw();
    let max_set = iface.sets.keys().next_back().copied().map(|s| s + 1).unwrap_or(0);
    let mut set_layouts = Vec::new();
    for set in 0..max_set {
        let bindings: Vec<vk::DescriptorSetLayoutBinding> = iface
            .sets
            .get(&set)
            .map(|b| {
                b.iter()
                    .map(|(&binding, r)| {
                        vk::DescriptorSetLayoutBinding::default()
                            .binding(binding)
                            .descriptor_type(r.ty)
                            .descriptor_count(r.count)
                            .stage_flags(r.stages)
                    })
                    .collect()
            })
            .unwrap_or_default();
        // Set 0 holds per-pass bindings as push descriptors (only one push set is allowed per
        // layout); higher sets are allocated from pools (see descriptors.rs).
        let flags = if set == 0 { vk::DescriptorSetLayoutCreateFlags::PUSH_DESCRIPTOR_KHR } else { vk::DescriptorSetLayoutCreateFlags::empty() };
        let info = vk::DescriptorSetLayoutCreateInfo::default().flags(flags).bindings(&bindings);
        // SAFETY: valid device; bindings live for the call.
        let l = unsafe { dev.create_descriptor_set_layout(&info, None) }.ctx("vkCreateDescriptorSetLayout")?;
        gpu.device().set_name(l, &format!("{name}.set{set}"));
        set_layouts.push(l);
    }
    let ranges = [vk::PushConstantRange { stage_flags: iface.push_stages, offset: 0, size: iface.push_size }];
    let mut info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts);
    if iface.push_size > 0 {
        info = info.push_constant_ranges(&ranges);
    }
    // SAFETY: valid device; set layouts were just created.
    let layout = unsafe { dev.create_pipeline_layout(&info, None) }.ctx("vkCreatePipelineLayout")?;
    gpu.device().set_name(layout, &format!("{name}.layout"));
    Ok((layout, set_layouts))
}

fn module(gpu: &Gpu, stage: &Stage) -> GfxResult<vk::ShaderModule> {
    let info = vk::ShaderModuleCreateInfo::default().code(&stage.spirv);
    // SAFETY: valid device; the code is SPIR-V produced by shaderc.
    let m = unsafe { gpu.raw().create_shader_module(&info, None) }.ctx("vkCreateShaderModule")?;
    gpu.device().set_name(m, &stage.file);
    Ok(m)
}

fn destroy_modules(gpu: &Gpu, modules: &[vk::ShaderModule]) {
    for &m in modules {
        // SAFETY: modules are only needed during pipeline creation.
        unsafe { gpu.raw().destroy_shader_module(m, None) };
    }
}

impl Pipeline {
    /// The layout of descriptor set `set` (for allocating sets that bind to this pipeline).
    pub fn set_layout(&self, set: u32) -> Option<vk::DescriptorSetLayout> {
        self.set_layouts.get(set as usize).copied()
    }

    pub fn compute(gpu: &Gpu, name: &str, stage: &Stage) -> GfxResult<Self> {
        let iface = reflect(&[(vk::ShaderStageFlags::COMPUTE, stage)])?;
        let (layout, set_layouts) = create_layout(gpu, name, &iface)?;
        let m = module(gpu, stage)?;
        let info = [vk::ComputePipelineCreateInfo::default()
            .stage(vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::COMPUTE).module(m).name(c"main"))
            .layout(layout)];
        // SAFETY: valid device, module and layout.
        let res = unsafe { gpu.raw().create_compute_pipelines(vk::PipelineCache::null(), &info, None) };
        destroy_modules(gpu, &[m]);
        let raw = res.map_err(|(_, e)| GfxError::Vk { call: "vkCreateComputePipelines", result: e })?[0];
        gpu.device().set_name(raw, name);
        gpu.shared.pipeline_created(name);
        Ok(Self {
            shared: gpu.shared.clone(),
            raw,
            layout,
            set_layouts,
            bind_point: vk::PipelineBindPoint::COMPUTE,
            interface: iface,
            name: name.into(),
        })
    }

    pub fn graphics(gpu: &Gpu, desc: &GraphicsDesc) -> GfxResult<Self> {
        let mut stages: Vec<(vk::ShaderStageFlags, &Stage)> = vec![(vk::ShaderStageFlags::VERTEX, &desc.vertex)];
        if let Some(g) = &desc.geometry {
            stages.push((vk::ShaderStageFlags::GEOMETRY, g));
        }
        if let Some(f) = &desc.fragment {
            stages.push((vk::ShaderStageFlags::FRAGMENT, f));
        }
        let iface = reflect(&stages)?;
        let (layout, set_layouts) = create_layout(gpu, &desc.name, &iface)?;
        let mut modules = Vec::new();
        for (_, s) in &stages {
            match module(gpu, s) {
                Ok(m) => modules.push(m),
                Err(e) => {
                    destroy_modules(gpu, &modules);
                    return Err(e);
                }
            }
        }
        let stage_infos: Vec<_> = stages
            .iter()
            .zip(&modules)
            .map(|((f, _), &m)| vk::PipelineShaderStageCreateInfo::default().stage(*f).module(m).name(c"main"))
            .collect();
        let vi = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&desc.vertex_bindings)
            .vertex_attribute_descriptions(&desc.vertex_attributes);
        let ia = vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
        let vp = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        if desc.conservative && !gpu.device().features.conservative_rasterization {
            return Err(GfxError::Invalid(format!("pipeline '{}': conservative rasterization requested but VK_EXT_conservative_rasterization is not enabled", desc.name)));
        }
        let mut conservative = vk::PipelineRasterizationConservativeStateCreateInfoEXT::default()
            .conservative_rasterization_mode(vk::ConservativeRasterizationModeEXT::OVERESTIMATE)
            .extra_primitive_overestimation_size(0.0);
        let rs = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(desc.polygon_mode)
            .cull_mode(desc.cull_mode)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0)
            .depth_clamp_enable(false)
            .depth_bias_enable(desc.depth_bias);
        let rs = if desc.conservative { rs.push_next(&mut conservative) } else { rs };
        let ms = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let ds = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth_test)
            .depth_write_enable(desc.depth_write)
            .depth_compare_op(desc.depth_compare);
        let blend: Vec<_> = desc
            .color_formats
            .iter()
            .map(|_| {
                let b = vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
                if desc.alpha_blend {
                    b.blend_enable(true)
                        .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
                        .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                        .color_blend_op(vk::BlendOp::ADD)
                        .src_alpha_blend_factor(vk::BlendFactor::ONE)
                        .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                        .alpha_blend_op(vk::BlendOp::ADD)
                } else {
                    b
                }
            })
            .collect();
        let cb = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend);
        let mut dyn_states = vec![vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        if desc.depth_bias {
            dyn_states.push(vk::DynamicState::DEPTH_BIAS);
        }
        let dy = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dyn_states);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&desc.color_formats)
            .depth_attachment_format(desc.depth_format.unwrap_or(vk::Format::UNDEFINED));
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stage_infos)
            .vertex_input_state(&vi)
            .input_assembly_state(&ia)
            .viewport_state(&vp)
            .rasterization_state(&rs)
            .multisample_state(&ms)
            .depth_stencil_state(&ds)
            .color_blend_state(&cb)
            .dynamic_state(&dy)
            .layout(layout)
            .push_next(&mut rendering)];
        // SAFETY: every referenced struct lives until the call returns.
        let res = unsafe { gpu.raw().create_graphics_pipelines(vk::PipelineCache::null(), &info, None) };
        destroy_modules(gpu, &modules);
        let raw = match res {
            Ok(p) => p[0],
            Err((_, e)) => {
                // SAFETY: the layouts are unused.
                unsafe {
                    gpu.raw().destroy_pipeline_layout(layout, None);
                    for l in set_layouts {
                        gpu.raw().destroy_descriptor_set_layout(l, None);
                    }
                }
                return Err(GfxError::Vk { call: "vkCreateGraphicsPipelines", result: e });
            }
        };
        gpu.device().set_name(raw, &desc.name);
        gpu.shared.pipeline_created(&desc.name);
        Ok(Self {
            shared: gpu.shared.clone(),
            raw,
            layout,
            set_layouts,
            bind_point: vk::PipelineBindPoint::GRAPHICS,
            interface: iface,
            name: desc.name.clone(),
        })
    }
}

/// Everything a graphics pipeline is made of (dynamic rendering: attachment formats, no render pass).
#[derive(Clone)]
pub struct GraphicsDesc {
    pub name: String,
    pub vertex: Stage,
    pub geometry: Option<Stage>,
    pub fragment: Option<Stage>,
    pub vertex_bindings: Vec<vk::VertexInputBindingDescription>,
    pub vertex_attributes: Vec<vk::VertexInputAttributeDescription>,
    pub topology: vk::PrimitiveTopology,
    pub polygon_mode: vk::PolygonMode,
    pub cull_mode: vk::CullModeFlags,
    pub color_formats: Vec<vk::Format>,
    pub depth_format: Option<vk::Format>,
    pub depth_test: bool,
    pub depth_write: bool,
    pub depth_compare: vk::CompareOp,
    pub depth_bias: bool,
    pub alpha_blend: bool,
    /// Overestimating conservative rasterization (needs `EnabledFeatures::conservative_rasterization`).
    pub conservative: bool,
}

impl GraphicsDesc {
    /// Defaults every pass starts from: vertex stage only, no vertex input, triangle list, fill,
    /// no culling, no attachments, no depth, no bias, no blending.
    pub fn new(name: &str, vertex: Stage) -> Self {
        Self {
            name: name.into(),
            vertex,
            geometry: None,
            fragment: None,
            vertex_bindings: vec![],
            vertex_attributes: vec![],
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            polygon_mode: vk::PolygonMode::FILL,
            cull_mode: vk::CullModeFlags::NONE,
            color_formats: vec![],
            depth_format: None,
            depth_test: false,
            depth_write: false,
            depth_compare: vk::CompareOp::ALWAYS,
            depth_bias: false,
            alpha_blend: false,
            conservative: false,
        }
    }

    /// A full-screen triangle pipeline (no vertex input, no depth).
    pub fn fullscreen(name: &str, vertex: Stage, fragment: Stage, color: vk::Format) -> Self {
        Self { fragment: Some(fragment), color_formats: vec![color], ..Self::new(name, vertex) }
    }
}
