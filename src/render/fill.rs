//! Plain fills of large opaque rectangles inside egui's render pass, drawn without egui's
//! shader. On lavapipe (llvmpipe) egui-wgpu 0.37's fragment shader costs about 73 CPU-ns
//! a pixel, 7 times a plain textured fragment (9.8 ns): llvmpipe runs both sides of its
//! branch on `predictable_texture_filtering`, and the software side's four texel loads
//! with integer wrapping, for every fragment. A 1280×720 window's panel backgrounds alone
//! (0.92 M pixels) took 67 CPU-ms a frame that way; this pipeline fills them for about 2.

use super::pipeline::{BLIT_WGSL, viewport_pipeline};

/// The fill pipeline: one triangle over the viewport, its colour the pass's blend
/// constant (`blit.wgsl`'s `fs_fill`).
#[derive(Debug)]
pub struct FillPipeline {
    pipeline: wgpu::RenderPipeline,
    srgb: bool,
}

/// The blend that writes the blend constant: Constant × 1 + Zero × destination.
const WRITE_CONSTANT: wgpu::BlendComponent = wgpu::BlendComponent {
    src_factor: wgpu::BlendFactor::Constant,
    dst_factor: wgpu::BlendFactor::Zero,
    operation: wgpu::BlendOperation::Add,
};

impl FillPipeline {
    /// Builds the pipeline for a colour target of `format` (one sample, no depth).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit.wgsl"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fill pipeline layout"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let blend = wgpu::BlendState {
            color: WRITE_CONSTANT,
            alpha: WRITE_CONSTANT,
        };
        Self {
            pipeline: viewport_pipeline(device, &layout, &shader, "fs_fill", format, Some(blend)),
            srgb: format.is_srgb(),
        }
    }

    /// Whether its target is sRGB: it then stores linear light, and a colour given to
    /// [`Self::paint`] is linear.
    pub fn is_srgb(&self) -> bool {
        self.srgb
    }

    /// Fills the viewport egui set with the opaque colour `rgb` (channels in [0, 1]) in the
    /// target's encoding ([`Self::is_srgb`]).
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, rgb: [f32; 3]) {
        let c = rgb.map(f64::from);
        pass.set_pipeline(&self.pipeline);
        pass.set_blend_constant(wgpu::Color {
            r: c[0],
            g: c[1],
            b: c[2],
            a: 1.0,
        });
        pass.draw(0..3, 0..1);
    }
}
