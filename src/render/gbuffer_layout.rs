//! The vertex input layout of scene meshes (`scene::Vertex`), shared by every pass that draws
//! them (G-buffer, shadow).
#![deny(unsafe_code)]
use crate::scene::Vertex;
use crate::vk::raw as vk;

pub fn vertex_layout() -> (Vec<vk::VertexInputBindingDescription>, Vec<vk::VertexInputAttributeDescription>) {
    let stride = std::mem::size_of::<Vertex>() as u32;
    let attr = |location, format, offset| vk::VertexInputAttributeDescription { location, binding: 0, format, offset };
    (
        vec![vk::VertexInputBindingDescription { binding: 0, stride, input_rate: vk::VertexInputRate::VERTEX }],
        vec![
            attr(0, vk::Format::R32G32B32_SFLOAT, std::mem::offset_of!(Vertex, position) as u32),
            attr(1, vk::Format::R32G32B32_SFLOAT, std::mem::offset_of!(Vertex, normal) as u32),
            attr(2, vk::Format::R32G32_SFLOAT, std::mem::offset_of!(Vertex, uv) as u32),
            attr(3, vk::Format::R32G32B32A32_SFLOAT, std::mem::offset_of!(Vertex, tangent) as u32),
        ],
    )
}


/// Position only (depth-only passes), same stride.
pub fn position_layout() -> (Vec<vk::VertexInputBindingDescription>, Vec<vk::VertexInputAttributeDescription>) {
    let (b, mut a) = vertex_layout();
    a.truncate(1);
    (b, a)
}
