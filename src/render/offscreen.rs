//! Offscreen rendering: the same [`MembersPipeline`] into its own target on a wgpu device
//! without a surface, read back to an RGBA image (for `tiedarch snapshot` and its test)
//! or only waited for (the renderer's benchmark).

use super::pipeline::{MSAA_SAMPLES, MembersPipeline, required_limits, sample_count};
use super::scene::Frame;
use std::fmt;

/// Why an offscreen render failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderError(pub String);

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "offscreen rendering failed: {}", self.0)
    }
}

impl std::error::Error for RenderError {}

/// A wgpu device without a surface with the view's pipeline, reused from frame to frame
/// (the offscreen snapshot renders one; the renderer's benchmark many).
#[derive(Debug)]
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: MembersPipeline,
}

/// The colour format of offscreen images.
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl Offscreen {
    /// Opens the device (`WGPU_BACKEND` picks the backend) and builds the pipeline, with
    /// at most `max_samples` MSAA samples where the adapter has them (1: none).
    pub fn new(max_samples: u32) -> Result<Self, RenderError> {
        pollster::block_on(Self::open(max_samples))
    }

    async fn open(max_samples: u32) -> Result<Self, RenderError> {
        let err = |what: &str, e: &dyn fmt::Display| RenderError(format!("{what}: {e}"));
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
        let samples = sample_count(&adapter, FORMAT).min(max_samples.max(1));
        let pipeline = MembersPipeline::new(&device, FORMAT, samples);
        Ok(Self {
            device,
            queue,
            pipeline,
        })
    }

    /// MSAA samples per pixel.
    pub fn samples(&self) -> u32 {
        self.pipeline.samples()
    }

    /// Renders `frame` with the camera matrix `view_proj` at `width × height` and waits
    /// for the GPU (no read-back).
    pub fn draw(
        &mut self,
        frame: &Frame,
        view_proj: glam::Mat4,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        self.submit(frame, view_proj, width, height, false)
            .map(|_| ())
    }

    /// Renders `frame` with the camera matrix `view_proj` into a `width × height` RGBA8
    /// image (rows top to bottom).
    pub fn render(
        &mut self,
        frame: &Frame,
        view_proj: glam::Mat4,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        let row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = self
            .submit(frame, view_proj, width, height, true)?
            .ok_or_else(|| RenderError("no image to read back".into()))?;
        let err = |what: &str, e: &dyn fmt::Display| RenderError(format!("{what}: {e}"));
        let slice = readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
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

    fn submit(
        &mut self,
        frame: &Frame,
        view_proj: glam::Mat4,
        width: u32,
        height: u32,
        read_back: bool,
    ) -> Result<Option<wgpu::Buffer>, RenderError> {
        let max = required_limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError(format!(
                "size {width}×{height} must be from 1 to {max} pixels each way"
            )));
        }
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.pipeline.render(
            &self.device,
            &self.queue,
            &mut encoder,
            frame,
            view_proj,
            [width, height],
        );
        let readback = match (read_back, self.pipeline.image()) {
            (true, Some(texture)) => {
                let row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
                    * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
                let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("snapshot readback"),
                    size: u64::from(row) * u64::from(height),
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                });
                encoder.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture,
                        mip_level: 0,
                        origin: wgpu::Origin3d::ZERO,
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer: &buffer,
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
                Some(buffer)
            }
            _ => None,
        };
        let submission = self.queue.submit([encoder.finish()]);
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(submission),
                timeout: None,
            })
            .map_err(|e| RenderError(format!("waiting for the GPU: {e}")))?;
        Ok(readback)
    }
}

/// Renders `frame` with the camera matrix `view_proj` into a `width × height` RGBA8 image
/// on a new offscreen device, with MSAA where the adapter has it.
pub fn render_rgba(
    frame: &Frame,
    view_proj: glam::Mat4,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, RenderError> {
    Offscreen::new(MSAA_SAMPLES)?.render(frame, view_proj, width, height)
}
