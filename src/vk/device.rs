//! Physical device selection (with a clear list of what is missing) and logical device creation.
use super::error::{GfxError, GfxResult, VkContext};
use super::instance::Instance;
use ash::{ext, khr, vk};
use std::ffi::{c_char, CStr};

pub struct Device {
    pub physical: vk::PhysicalDevice,
    pub raw: ash::Device,
    pub queue: vk::Queue,
    pub queue_family: u32,
    pub properties: vk::PhysicalDeviceProperties,
    pub memory: vk::PhysicalDeviceMemoryProperties,
    pub push_descriptor: khr::push_descriptor::Device,
    pub debug_utils: Option<ext::debug_utils::Device>,
    pub swapchain: Option<khr::swapchain::Device>,
    pub features: EnabledFeatures,
    /// Set when the device reports Vulkan < 1.3 (e.g. under RenderDoc 1.24's layer): dynamic
    /// rendering and synchronization2 then come from their KHR extensions.
    ext13: Option<(khr::dynamic_rendering::Device, khr::synchronization2::Device)>,
}

const EXT13: [&CStr; 3] = [khr::dynamic_rendering::NAME, khr::synchronization2::NAME, khr::maintenance4::NAME];

/// Optional features that were found and enabled.
#[derive(Clone, Copy, Debug, Default)]
pub struct EnabledFeatures {
    pub fill_mode_non_solid: bool,
    pub sampler_anisotropy: bool,
    pub timestamps: bool,
    /// VK_EXT_conservative_rasterization (overestimation): the voxelizer then lets the
    /// rasterizer do the conservative coverage instead of expanding triangles itself.
    pub conservative_rasterization: bool,
    /// multiDrawIndirect: a streamed terrain's face lists (one per chunk) in one draw call;
    /// without it, one call per list.
    pub multi_draw_indirect: bool,
    /// geometryShader: the voxel cube raster, voxel shadow casting and the GPU voxelizer
    /// (triangle expansion / dominant-axis projection) use geometry shaders.
    pub geometry_shader: bool,
    /// fragmentStoresAndAtomics: the GPU voxelizer's fragment shader writes a 3D storage image
    /// with atomics.
    pub fragment_stores_and_atomics: bool,
}

/// Features that `InstanceOptions::masked_features` (or `VOXEN_MASK_FEATURES`, comma-separated)
/// may hide from device selection, as Vulkan spells them: a device is then treated as if it
/// lacked them (tests of the degraded paths on any device).
pub const MASKABLE_FEATURES: [&str; 3] = ["geometryShader", "fragmentStoresAndAtomics", "multiDrawIndirect"];

impl EnabledFeatures {
    /// The features the voxel cube raster and voxel shadow casting need that are missing.
    pub fn missing_for_voxel_raster(&self) -> Vec<&'static str> {
        if self.geometry_shader { vec![] } else { vec!["geometryShader"] }
    }

    /// The one message that says what is off on this device and why (None: nothing is).
    pub fn disabled_message(&self) -> Option<String> {
        let raster = self.missing_for_voxel_raster();
        let voxelizer = self.missing_for_gpu_voxelizer();
        if !raster.is_empty() {
            Some(format!("lacks {}: voxel cubes, voxel shadow casting and the GPU voxelizer are disabled (volumes are still ray-marched)", voxelizer.join(" and ")))
        } else if !voxelizer.is_empty() {
            Some(format!("lacks {}: the GPU voxelizer is disabled", voxelizer.join(" and ")))
        } else {
            None
        }
    }

    /// The features the GPU voxelizer needs that are missing.
    pub fn missing_for_gpu_voxelizer(&self) -> Vec<&'static str> {
        let mut m = self.missing_for_voxel_raster();
        if !self.fragment_stores_and_atomics {
            m.push("fragmentStoresAndAtomics");
        }
        m
    }
}

/// The masked feature names: `masked` plus `VOXEN_MASK_FEATURES`; an unknown name is an error
/// listing the valid ones.
pub fn masked_features(masked: &[String]) -> GfxResult<Vec<String>> {
    let env = std::env::var("VOXEN_MASK_FEATURES").unwrap_or_default();
    let mut out = Vec::new();
    for name in masked.iter().map(String::as_str).chain(env.split(',')).map(str::trim).filter(|n| !n.is_empty()) {
        if !MASKABLE_FEATURES.contains(&name) {
            return Err(GfxError::Invalid(format!("cannot mask device feature '{name}': maskable features are {}", MASKABLE_FEATURES.join(", "))));
        }
        out.push(name.to_string());
    }
    Ok(out)
}

/// Everything a device must have, checked one by one so the error can list all missing items.
fn missing_requirements(instance: &Instance, pd: vk::PhysicalDevice, need_swapchain: bool) -> Vec<String> {
    let mut missing = Vec::new();
    // SAFETY: queries on a physical device enumerated from this instance.
    let props = unsafe { instance.raw.get_physical_device_properties(pd) };
    // SAFETY: as above.
    let exts = unsafe { instance.raw.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    let has = |n: &CStr| exts.iter().any(|e| e.extension_name_as_c_str().map(|x| x == n).unwrap_or(false));
    let core13 = props.api_version >= vk::API_VERSION_1_3;
    if props.api_version < vk::API_VERSION_1_2 {
        missing.push(format!("Vulkan 1.3 or 1.2 + extensions (device has {}.{})", vk::api_version_major(props.api_version), vk::api_version_minor(props.api_version)));
    }
    if !core13 {
        for e in EXT13 {
            if !has(e) {
                missing.push(format!("{} (device is Vulkan 1.2)", e.to_string_lossy()));
            }
        }
    }
    let mut dr = vk::PhysicalDeviceDynamicRenderingFeatures::default();
    let mut s2 = vk::PhysicalDeviceSynchronization2Features::default();
    let mut m4 = vk::PhysicalDeviceMaintenance4Features::default();
    let mut f2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut dr).push_next(&mut s2).push_next(&mut m4);
    // SAFETY: as above; the chain lives on the stack for the call.
    unsafe { instance.raw.get_physical_device_features2(pd, &mut f2) };
    let f = f2.features;
    let checks = [
        (dr.dynamic_rendering, "dynamicRendering"),
        (s2.synchronization2, "synchronization2"),
        (m4.maintenance4, "maintenance4"),
        (f.shader_storage_image_write_without_format, "shaderStorageImageWriteWithoutFormat"),
        // Face lists with chunk-relative positions draw with the chunk's offset as firstInstance.
        (f.draw_indirect_first_instance, "drawIndirectFirstInstance"),
    ];
    for (have, name) in checks {
        if have == vk::FALSE {
            missing.push(name.to_string());
        }
    }
    if !has(khr::push_descriptor::NAME) {
        missing.push("VK_KHR_push_descriptor".into());
    }
    if need_swapchain && !has(khr::swapchain::NAME) {
        missing.push("VK_KHR_swapchain".into());
    }
    if find_queue(instance, pd).is_none() {
        missing.push("a queue family with graphics + compute".into());
    }
    missing
}

fn find_queue(instance: &Instance, pd: vk::PhysicalDevice) -> Option<u32> {
    // SAFETY: query on a valid physical device.
    let fams = unsafe { instance.raw.get_physical_device_queue_family_properties(pd) };
    fams.iter()
        .position(|q| q.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE))
        .map(|i| i as u32)
}

pub fn device_name(props: &vk::PhysicalDeviceProperties) -> String {
    props.device_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

impl Device {
    /// Picks the first device meeting every requirement, preferring discrete GPUs. The env var
    /// `VOXEN_DEVICE` (substring of the device name) forces a choice.
    /// Features named in `masked` (see `MASKABLE_FEATURES`) are neither required nor enabled.
    pub fn new(instance: &Instance, need_swapchain: bool, masked: &[String]) -> GfxResult<Self> {
        let masked = masked_features(masked)?;
        let unmasked = |name: &str| !masked.iter().any(|m| m == name);
        // SAFETY: enumeration on a valid instance.
        let pds = unsafe { instance.raw.enumerate_physical_devices() }.ctx("vkEnumeratePhysicalDevices")?;
        if pds.is_empty() {
            return Err(GfxError::NoDevice(
                "no Vulkan device found; install the apt packages mesa-vulkan-drivers libvulkan1 \
                 vulkan-validationlayers (lavapipe provides a CPU device)"
                    .into(),
            ));
        }
        let wanted = std::env::var("VOXEN_DEVICE").ok();
        let mut report = Vec::new();
        let mut candidates = Vec::new();
        for &pd in &pds {
            // SAFETY: valid physical device.
            let props = unsafe { instance.raw.get_physical_device_properties(pd) };
            let name = device_name(&props);
            if let Some(w) = &wanted {
                if !name.contains(w.as_str()) {
                    continue;
                }
            }
            let missing = missing_requirements(instance, pd, need_swapchain);
            if missing.is_empty() {
                let score = match props.device_type {
                    vk::PhysicalDeviceType::DISCRETE_GPU => 0,
                    vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
                    vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
                    _ => 3,
                };
                candidates.push((score, pd));
            } else {
                report.push(format!("{name}: missing {}", missing.join(", ")));
            }
        }
        candidates.sort_by_key(|c| c.0);
        let Some(&(_, physical)) = candidates.first() else {
            return Err(GfxError::NoDevice(if report.is_empty() {
                format!("no device matches VOXEN_DEVICE={}", wanted.unwrap_or_default())
            } else {
                report.join("; ")
            }));
        };
        let queue_family = find_queue(instance, physical).ok_or_else(|| GfxError::NoDevice("queue".into()))?;
        // SAFETY: valid physical device.
        let (properties, memory, supported) = unsafe {
            (
                instance.raw.get_physical_device_properties(physical),
                instance.raw.get_physical_device_memory_properties(physical),
                instance.raw.get_physical_device_features(physical),
            )
        };
        // SAFETY: valid physical device.
        let device_exts = unsafe { instance.raw.enumerate_device_extension_properties(physical) }.unwrap_or_default();
        let has_ext = |n: &CStr| device_exts.iter().any(|e| e.extension_name_as_c_str().map(|x| x == n).unwrap_or(false));
        let conservative = has_ext(ext::conservative_rasterization::NAME) && std::env::var("VOXEN_NO_CONSERVATIVE_RASTER").map(|v| v != "1").unwrap_or(true);
        let features = EnabledFeatures {
            fill_mode_non_solid: supported.fill_mode_non_solid == vk::TRUE,
            sampler_anisotropy: supported.sampler_anisotropy == vk::TRUE,
            timestamps: properties.limits.timestamp_compute_and_graphics == vk::TRUE,
            conservative_rasterization: conservative,
            multi_draw_indirect: supported.multi_draw_indirect == vk::TRUE && unmasked("multiDrawIndirect"),
            geometry_shader: supported.geometry_shader == vk::TRUE && unmasked("geometryShader"),
            fragment_stores_and_atomics: supported.fragment_stores_and_atomics == vk::TRUE && unmasked("fragmentStoresAndAtomics"),
        };
        if let Some(msg) = features.disabled_message() {
            log::warn!("device '{}': {msg}", device_name(&properties));
        }
        let core = vk::PhysicalDeviceFeatures::default()
            .geometry_shader(features.geometry_shader)
            .fragment_stores_and_atomics(features.fragment_stores_and_atomics)
            .shader_storage_image_write_without_format(true)
            .draw_indirect_first_instance(true)
            .multi_draw_indirect(features.multi_draw_indirect)
            .fill_mode_non_solid(features.fill_mode_non_solid)
            .sampler_anisotropy(features.sampler_anisotropy);
        let core13 = properties.api_version >= vk::API_VERSION_1_3;
        let mut dr = vk::PhysicalDeviceDynamicRenderingFeatures::default().dynamic_rendering(true);
        let mut s2 = vk::PhysicalDeviceSynchronization2Features::default().synchronization2(true);
        let mut m4 = vk::PhysicalDeviceMaintenance4Features::default().maintenance4(true);
        let mut f2 = vk::PhysicalDeviceFeatures2::default().features(core).push_next(&mut dr).push_next(&mut s2).push_next(&mut m4);
        let mut exts: Vec<*const c_char> = vec![khr::push_descriptor::NAME.as_ptr()];
        if !core13 {
            exts.extend(EXT13.iter().map(|e| e.as_ptr()));
        }
        if need_swapchain {
            exts.push(khr::swapchain::NAME.as_ptr());
        }
        if features.conservative_rasterization {
            exts.push(ext::conservative_rasterization::NAME.as_ptr());
        }
        let prio = [1.0f32];
        let qinfo = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&prio)];
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&qinfo)
            .enabled_extension_names(&exts)
            .push_next(&mut f2);
        // SAFETY: all pointers in `info` reference locals alive for the call.
        let raw = unsafe { instance.raw.create_device(physical, &info, None) }.ctx("vkCreateDevice")?;
        // SAFETY: queue family/index were requested above.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };
        let push_descriptor = khr::push_descriptor::Device::new(&instance.raw, &raw);
        let debug_utils = instance.has_debug_utils().then(|| ext::debug_utils::Device::new(&instance.raw, &raw));
        let swapchain = need_swapchain.then(|| khr::swapchain::Device::new(&instance.raw, &raw));
        let ext13 = (!core13).then(|| (khr::dynamic_rendering::Device::new(&instance.raw, &raw), khr::synchronization2::Device::new(&instance.raw, &raw)));
        if !core13 {
            log::info!("device reports Vulkan 1.2: using VK_KHR_dynamic_rendering / synchronization2 / maintenance4");
        }
        Ok(Self { physical, raw, queue, queue_family, properties, memory, push_descriptor, debug_utils, swapchain, features, ext13 })
    }

    // Vulkan 1.3 commands, from the core or from their KHR extensions (same semantics).

    /// # Safety
    /// As `vkCmdBeginRendering`.
    pub unsafe fn cmd_begin_rendering(&self, cmd: vk::CommandBuffer, info: &vk::RenderingInfo) {
        // SAFETY: forwarded contract.
        unsafe {
            match &self.ext13 {
                Some((dr, _)) => dr.cmd_begin_rendering(cmd, info),
                None => self.raw.cmd_begin_rendering(cmd, info),
            }
        }
    }

    /// # Safety
    /// As `vkCmdEndRendering`.
    pub unsafe fn cmd_end_rendering(&self, cmd: vk::CommandBuffer) {
        // SAFETY: forwarded contract.
        unsafe {
            match &self.ext13 {
                Some((dr, _)) => dr.cmd_end_rendering(cmd),
                None => self.raw.cmd_end_rendering(cmd),
            }
        }
    }

    /// # Safety
    /// As `vkCmdPipelineBarrier2`.
    pub unsafe fn cmd_pipeline_barrier2(&self, cmd: vk::CommandBuffer, dep: &vk::DependencyInfo) {
        // SAFETY: forwarded contract.
        unsafe {
            match &self.ext13 {
                Some((_, s2)) => s2.cmd_pipeline_barrier2(cmd, dep),
                None => self.raw.cmd_pipeline_barrier2(cmd, dep),
            }
        }
    }

    /// # Safety
    /// As `vkCmdWriteTimestamp2`.
    pub unsafe fn cmd_write_timestamp2(&self, cmd: vk::CommandBuffer, stage: vk::PipelineStageFlags2, pool: vk::QueryPool, q: u32) {
        // SAFETY: forwarded contract.
        unsafe {
            match &self.ext13 {
                Some((_, s2)) => s2.cmd_write_timestamp2(cmd, stage, pool, q),
                None => self.raw.cmd_write_timestamp2(cmd, stage, pool, q),
            }
        }
    }

    /// # Safety
    /// As `vkQueueSubmit2` (externally synchronised queue).
    pub unsafe fn queue_submit2(&self, submits: &[vk::SubmitInfo2], fence: vk::Fence) -> Result<(), vk::Result> {
        // SAFETY: forwarded contract.
        unsafe {
            match &self.ext13 {
                Some((_, s2)) => s2.queue_submit2(self.queue, submits, fence),
                None => self.raw.queue_submit2(self.queue, submits, fence),
            }
        }
    }

    /// Pipeline stages barriers must not name on this device (geometry shaders when the
    /// feature is off).
    pub fn unsupported_stages(&self) -> vk::PipelineStageFlags2 {
        if self.features.geometry_shader {
            vk::PipelineStageFlags2::empty()
        } else {
            vk::PipelineStageFlags2::GEOMETRY_SHADER
        }
    }

    pub fn name(&self) -> String {
        device_name(&self.properties)
    }

    /// Gives a Vulkan object a debug name (shown by validation messages and RenderDoc).
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(du) = &self.debug_utils else { return };
        let Ok(cname) = std::ffi::CString::new(name.replace('\0', "")) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&cname);
        // SAFETY: the handle belongs to this device; the name outlives the call.
        let _ = unsafe { du.set_debug_utils_object_name(&info) };
    }
}
