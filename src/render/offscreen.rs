//! Offscreen rendering: the same [`MembersPipeline`] into a texture on a wgpu device
//! without a surface, read back to an RGBA image (for `tiedarch snapshot` and its test).

use super::geometry::RibbonVertex;
use super::pipeline::{MembersPipeline, required_limits};
use std::fmt;

/// Background colour of the 3D view (sRGB, matches egui's dark panel).
pub const BACKGROUND: [f64; 4] = [0.106, 0.106, 0.118, 1.0];

/// Why an offscreen render failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderError(pub String);

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "offscreen rendering failed: {}", self.0)
    }
}

impl std::error::Error for RenderError {}

/// Renders `vertices` with the camera matrix `view_proj` into a `width × height` RGBA8
/// image (rows top to bottom).
pub fn render_rgba(
    vertices: &[RibbonVertex],
    view_proj: glam::Mat4,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, RenderError> {
    pollster::block_on(render_async(vertices, view_proj, width, height))
}

async fn render_async(
    vertices: &[RibbonVertex],
    view_proj: glam::Mat4,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, RenderError> {
    let err = |what: &str, e: &dyn fmt::Display| RenderError(format!("{what}: {e}"));
    let max = required_limits().max_texture_dimension_2d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(RenderError(format!(
            "size {width}×{height} must be from 1 to {max} pixels each way"
        )));
    }
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        })
        .await
        .map_err(|e| err("no graphics adapter", &e))?;
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("tiedarch offscreen"),
            required_limits: required_limits().using_resolution(adapter.limits()),
            ..Default::default()
        })
        .await
        .map_err(|e| err("no device", &e))?;
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("snapshot target"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let mut pipeline = MembersPipeline::new(&device, format, 1);
    pipeline.prepare(
        &device,
        &queue,
        vertices,
        view_proj,
        [width as f32, height as f32],
    );
    let row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("snapshot readback"),
        size: u64::from(row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("snapshot pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: BACKGROUND[0],
                        g: BACKGROUND[1],
                        b: BACKGROUND[2],
                        a: BACKGROUND[3],
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pipeline.paint(&mut pass);
    }
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    let submission = queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    device
        .poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: None,
        })
        .map_err(|e| err("waiting for the GPU", &e))?;
    let data = slice
        .get_mapped_range()
        .map_err(|e| err("reading the image back", &e))?;
    let mut pixels = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height as usize {
        let start = y * row as usize;
        pixels.extend_from_slice(&data[start..start + (width * 4) as usize]);
    }
    drop(data);
    readback.unmap();
    image::RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError("image buffer has the wrong size".into()))
}
