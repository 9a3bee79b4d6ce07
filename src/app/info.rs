//! `voxen info`: the device, its features, limits and memory heaps.
#![deny(unsafe_code)]
use crate::vk::{raw as vk, Gpu};

pub fn run(validate: bool) -> anyhow::Result<()> {
    let gpu = Gpu::headless(validate)?;
    let d = gpu.device();
    let p = &d.properties;
    let l = &p.limits;
    let v = p.api_version;
    println!("device      {} ({:?})", d.name(), p.device_type);
    println!("api         Vulkan {}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v));
    println!("driver      {:#x}   vendor {:#06x}   device {:#06x}", p.driver_version, p.vendor_id, p.device_id);
    println!("validation  {}", if gpu.shared.instance.validation { "on (core + synchronization)" } else { "off (use --validate)" });
    println!("features    required: Vulkan 1.3 dynamicRendering synchronization2 maintenance4 VK_KHR_push_descriptor");
    println!(
        "            optional: fillModeNonSolid={} samplerAnisotropy={} timestamps={} conservativeRasterization={} geometryShader={} fragmentStoresAndAtomics={}",
        d.features.fill_mode_non_solid,
        d.features.sampler_anisotropy,
        d.features.timestamps,
        d.features.conservative_rasterization,
        d.features.geometry_shader,
        d.features.fragment_stores_and_atomics
    );
    if let Some(msg) = d.features.disabled_message() {
        println!("            {msg}");
    }
    println!("limits      maxImageDimension2D {}   maxImageDimension3D {}", l.max_image_dimension2_d, l.max_image_dimension3_d);
    println!("            maxPushConstantsSize {}   maxPerStageDescriptorStorageImages {}", l.max_push_constants_size, l.max_per_stage_descriptor_storage_images);
    println!("            maxComputeWorkGroupInvocations {}   timestampPeriod {} ns", l.max_compute_work_group_invocations, l.timestamp_period);
    println!("            maxGeometryOutputVertices {}   maxStorageBufferRange {}", l.max_geometry_output_vertices, l.max_storage_buffer_range);
    let m = &d.memory;
    for (i, h) in m.memory_heaps[..m.memory_heap_count as usize].iter().enumerate() {
        println!("heap {i}      {:.0} MiB {:?}", h.size as f64 / (1024.0 * 1024.0), h.flags);
    }
    for (i, t) in m.memory_types[..m.memory_type_count as usize].iter().enumerate() {
        println!("  type {i:2}   heap {} {:?}", t.heap_index, t.property_flags);
    }
    Ok(())
}
