//! Plain fills of large rectangles inside egui's render pass, drawn without egui's
//! shader. On lavapipe (llvmpipe) egui-wgpu 0.37's fragment shader costs about 73 CPU-ns
//! a pixel, 7 times a plain textured fragment (9.8 ns): llvmpipe runs both sides of its
//! branch on `predictable_texture_filtering`, and the software side's four texel loads
//! with integer wrapping, for every fragment. A 1280×720 window's panel backgrounds alone
//! (0.92 M pixels) took 67 CPU-ms a frame that way; this pipeline fills them for about 2.
//! A translucent colour is blended as egui blends it (premultiplied: colour + (1 − α) ×
//! destination), in two draws: the destination darkened by 1 − α, then the colour added.

use super::pipeline::{BLIT_WGSL, viewport_pipeline};

/// The fill pipelines: one triangle over the viewport, its colour the pass's blend
/// constant (`blit.wgsl`'s `fs_fill`, whose fragments are 1).
#[derive(Debug)]
pub struct FillPipeline {
    /// Writes the constant: Constant × 1 + Zero × destination.
    write: wgpu::RenderPipeline,
    /// Scales the destination by the constant: Zero × 1 + Constant × destination.
    darken: wgpu::RenderPipeline,
    /// Adds the constant: Constant × 1 + One × destination.
    add: wgpu::RenderPipeline,
    srgb: bool,
}

/// The blend of `src_factor` × 1 + `dst_factor` × destination on every channel.
fn blend(src_factor: wgpu::BlendFactor, dst_factor: wgpu::BlendFactor) -> wgpu::BlendState {
    let component = wgpu::BlendComponent {
        src_factor,
        dst_factor,
        operation: wgpu::BlendOperation::Add,
    };
    wgpu::BlendState {
        color: component,
        alpha: component,
    }
}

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
        use wgpu::BlendFactor::{Constant, One, Zero};
        let pipeline = |src, dst| {
            viewport_pipeline(
                device,
                &layout,
                &shader,
                "fs_fill",
                format,
                Some(blend(src, dst)),
            )
        };
        Self {
            write: pipeline(Constant, Zero),
            darken: pipeline(Zero, Constant),
            add: pipeline(Constant, One),
            srgb: format.is_srgb(),
        }
    }

    /// Whether its target is sRGB: it then stores linear light, and a colour given to
    /// [`Self::paint`] is linear.
    pub fn is_srgb(&self) -> bool {
        self.srgb
    }

    /// Fills the viewport egui set with the premultiplied colour `rgba` (channels in
    /// [0, 1], in the target's encoding, [`Self::is_srgb`]): written where it is opaque,
    /// blended over the destination as egui blends where it is translucent.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, rgba: [f32; 4]) {
        let [r, g, b, a] = rgba.map(f64::from);
        let mut draw = |pipeline, r, g, b, a| {
            pass.set_pipeline(pipeline);
            pass.set_blend_constant(wgpu::Color { r, g, b, a });
            pass.draw(0..3, 0..1);
        };
        if a >= 1.0 {
            draw(&self.write, r, g, b, 1.0);
        } else {
            let keep = 1.0 - a;
            draw(&self.darken, keep, keep, keep, keep);
            draw(&self.add, r, g, b, a);
        }
    }
}
