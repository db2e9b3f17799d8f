//! egui's untextured triangles drawn inside its render pass with `flat.wgsl`, a shader
//! without texture sampling. On lavapipe (llvmpipe, Mesa 22.3) egui-wgpu 0.37's fragment
//! shader costs about 73 CPU-ns a pixel whatever it draws, 7 times a plain textured
//! fragment: llvmpipe runs both sides of its branch on `predictable_texture_filtering`,
//! the software side's four texel loads with integer wrapping included. A plain
//! rectangle, line or curve samples only the font atlas's white texel, so its fragments
//! are the vertex colour, which this shader gives for the price of a plain fragment. The
//! vertices are egui's (`epaint::Vertex`: position in points, texture coordinate, sRGBA
//! colour, 20 bytes), taken as bytes so that the renderer stays free of egui.

use super::pipeline::{plain_pipeline, uniform_layout};
use wgpu::util::DeviceExt;

/// The WGSL source of the flat shader.
pub const FLAT_WGSL: &str = include_str!("../../shaders/flat.wgsl");

/// Bytes of one egui vertex: position (2 × f32), texture coordinate (2 × f32), colour (u32).
pub const VERTEX_BYTES: u64 = 20;

/// The pipeline and its uniform (the screen's size in points).
#[derive(Debug)]
pub struct FlatPipeline {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// One run of triangles, uploaded.
#[derive(Debug)]
pub struct FlatMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl FlatPipeline {
    /// Builds the pipeline for egui's colour target of `format` (one sample, no depth),
    /// blending as egui-wgpu does.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("flat.wgsl"),
            source: wgpu::ShaderSource::Wgsl(FLAT_WGSL.into()),
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("flat uniforms"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let (pipeline_layout, bind_group) =
            uniform_layout(device, "flat", &uniforms, wgpu::ShaderStages::VERTEX);
        // egui-wgpu's blend: premultiplied colour over the destination.
        let blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        let vertices = wgpu::VertexBufferLayout {
            array_stride: VERTEX_BYTES,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &[
                wgpu::VertexAttribute {
                    format: wgpu::VertexFormat::Float32x2,
                    offset: 0,
                    shader_location: 0,
                },
                wgpu::VertexAttribute {
                    format: wgpu::VertexFormat::Uint32,
                    offset: 16,
                    shader_location: 2,
                },
            ],
        };
        let fragment = if format.is_srgb() {
            "fs_linear_framebuffer"
        } else {
            "fs_gamma_framebuffer"
        };
        let pipeline = plain_pipeline(
            device,
            &pipeline_layout,
            &shader,
            &[Some(vertices)],
            fragment,
            format,
            Some(blend),
        );
        Self {
            pipeline,
            uniforms,
            bind_group,
        }
    }

    /// Uploads a run of triangles (`vertices` as egui's vertex bytes, `indices` into them)
    /// and the screen's size in points for this frame.
    pub fn upload(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen_points: [f32; 2],
        vertices: &[u8],
        indices: &[u32],
    ) -> FlatMesh {
        let locals = [screen_points[0], screen_points[1], 0.0, 0.0];
        queue.write_buffer(&self.uniforms, 0, bytemuck::cast_slice(&locals));
        let buffer = |label, contents, usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        FlatMesh {
            vertices: buffer("flat vertices", vertices, wgpu::BufferUsages::VERTEX),
            indices: buffer(
                "flat indices",
                bytemuck::cast_slice(indices),
                wgpu::BufferUsages::INDEX,
            ),
            count: indices.len() as u32,
        }
    }

    /// Draws `mesh` over the whole target (`target_px`), inside the scissor egui set.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, mesh: &FlatMesh, target_px: [u32; 2]) {
        let [w, h] = target_px.map(|v| v as f32);
        pass.set_viewport(0.0, 0.0, w, h, 0.0, 1.0);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.count, 0, 0..1);
    }
}
