//! The wgpu pipeline of the 3D view: the bridge's lit triangles with a depth buffer and
//! MSAA where the device allows, rendered into the pipeline's own target and copied from
//! there into egui's render pass (window and browser) or read back (the offscreen
//! snapshot). One pipeline serves both, so both show the same pixels; owning the target
//! keeps the depth buffer and the samples independent of how egui's pass was made.

use super::mesh::MeshVertex;
use super::scene::Frame;
use wgpu::util::DeviceExt;

/// The WGSL source of the member shader.
pub const MEMBERS_WGSL: &str = include_str!("../../shaders/members.wgsl");
/// The WGSL source of the view's copy into egui's pass.
pub const BLIT_WGSL: &str = include_str!("../../shaders/blit.wgsl");

/// The depth buffer's format (WebGL2 has it).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// Background colour of the 3D view (sRGB, matches egui's dark panel).
pub const BACKGROUND: [f64; 4] = [0.106, 0.106, 0.118, 1.0];

/// Samples per pixel wanted for MSAA.
pub const MSAA_SAMPLES: u32 = 4;

/// Unit direction towards the light: from above, in front of and to the left of the
/// default 3D view.
pub const LIGHT: [f32; 3] = [-0.36, -0.56, 0.75];

/// The uniform block of `members.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Uniforms {
    /// World-to-clip, column-major.
    pub view_proj: [[f32; 4]; 4],
    /// (direction towards the light, 1 if the target is sRGB).
    pub light: [f32; 4],
}

/// Limits the pipeline needs: WebGL2's downlevel set, so the web build works too.
pub fn required_limits() -> wgpu::Limits {
    wgpu::Limits::downlevel_webgl2_defaults()
}

/// The MSAA sample count for colour targets of `format` on `adapter`: [`MSAA_SAMPLES`]
/// where both that format and the depth format support it, else 1.
pub fn sample_count(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    let ok = |f| {
        adapter
            .get_texture_format_features(f)
            .flags
            .sample_count_supported(MSAA_SAMPLES)
    };
    if ok(format) && ok(DEPTH_FORMAT) {
        MSAA_SAMPLES
    } else {
        1
    }
}

/// The MSAA sample count of the window's view: [`sample_count`], except on a software
/// rasteriser (a CPU adapter such as lavapipe), where 4× MSAA made the view three times
/// as costly (`tiedarch snapshot --bench`, 1280×720: 69 ms against 23 ms) and the frame
/// would not keep to 33 ms; the offscreen snapshot keeps its MSAA.
pub fn window_sample_count(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    if adapter.get_info().device_type == wgpu::DeviceType::Cpu {
        1
    } else {
        sample_count(adapter, format)
    }
}

/// The view's own render target at one size.
#[derive(Debug)]
struct Target {
    size: [u32; 2],
    msaa: Option<wgpu::TextureView>,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    blit: wgpu::BindGroup,
}

/// The GPU objects of the 3D view.
#[derive(Debug)]
pub struct MembersPipeline {
    ghost: wgpu::RenderPipeline,
    solid: wgpu::RenderPipeline,
    blit: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    capacity: u64,
    count: u32,
    ghost_count: u32,
    format: wgpu::TextureFormat,
    samples: u32,
    target: Option<Target>,
}

fn members_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    samples: u32,
    depth_write: bool,
) -> wgpu::RenderPipeline {
    let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if depth_write {
            "members pipeline"
        } else {
            "ghost pipeline"
        }),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
        },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                // The bodies are opaque: only the translucent ghost blends.
                blend: (!depth_write).then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        // The bodies are closed and face outwards (anticlockwise): the back faces of the
        // solid pass are hidden and culled (half the triangles rasterised); the ghost is
        // translucent and keeps both.
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: depth_write.then_some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(depth_write),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        multiview_mask: None,
        cache: None,
    })
}

/// The pipeline layout of a shader whose one binding is the uniform buffer `uniforms`
/// (group 0, binding 0, seen by `visibility`), and the bind group that binds it.
pub(super) fn uniform_layout(
    device: &wgpu::Device,
    label: &str,
    uniforms: &wgpu::Buffer,
    visibility: wgpu::ShaderStages,
) -> (wgpu::PipelineLayout, wgpu::BindGroup) {
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(&format!("{label} bind group layout")),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&format!("{label} bind group")),
        layout: &layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniforms.as_entire_binding(),
        }],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(&format!("{label} pipeline layout")),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    (pipeline_layout, bind_group)
}

/// A pipeline of `shader`'s `vs_main` reading vertex `buffers`, drawing triangle lists
/// without culling, fragment entry point `fragment`, writing `format` with `blend`, no
/// depth, one sample.
pub(super) fn plain_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    fragment: &str,
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(fragment),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(fragment),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}

impl MembersPipeline {
    /// Builds the pipeline for a view of colour `format` with `samples` MSAA samples (see
    /// [`sample_count`]).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Self {
        let samples = samples.max(1);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("members.wgsl"),
            source: wgpu::ShaderSource::Wgsl(MEMBERS_WGSL.into()),
        });
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("members uniforms"),
            contents: bytemuck::bytes_of(&Uniforms {
                view_proj: glam::Mat4::IDENTITY.to_cols_array_2d(),
                light: [LIGHT[0], LIGHT[1], LIGHT[2], 0.0],
            }),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let (pipeline_layout, bind_group) = uniform_layout(
            device,
            "members",
            &uniforms,
            wgpu::ShaderStages::VERTEX_FRAGMENT,
        );
        let ghost = members_pipeline(device, &pipeline_layout, &shader, format, samples, false);
        let solid = members_pipeline(device, &pipeline_layout, &shader, format, samples, true);
        let (blit, blit_layout) = Self::blit_pipeline(device, format);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("view sampler"),
            ..Default::default()
        });
        let capacity = 1 << 20;
        let vertices = Self::vertex_buffer(device, capacity);
        Self {
            ghost,
            solid,
            blit,
            blit_layout,
            sampler,
            uniforms,
            bind_group,
            vertices,
            capacity,
            count: 0,
            ghost_count: 0,
            format,
            samples,
            target: None,
        }
    }

    fn blit_pipeline(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
    ) -> (wgpu::RenderPipeline, wgpu::BindGroupLayout) {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit.wgsl"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blit bind group layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("blit pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = plain_pipeline(
            device,
            &pipeline_layout,
            &shader,
            &[],
            "fs_main",
            format,
            None,
        );
        (pipeline, layout)
    }

    fn vertex_buffer(device: &wgpu::Device, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("members vertices"),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// MSAA samples per pixel of this pipeline.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    fn texture(
        device: &wgpu::Device,
        size: [u32; 2],
        format: wgpu::TextureFormat,
        samples: u32,
        usage: wgpu::TextureUsages,
    ) -> wgpu::Texture {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some("view target"),
            size: wgpu::Extent3d {
                width: size[0],
                height: size[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    }

    fn target(&mut self, device: &wgpu::Device, size: [u32; 2]) -> &Target {
        if self.target.as_ref().is_none_or(|t| t.size != size) {
            let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
            let resolved = Self::texture(
                device,
                size,
                self.format,
                1,
                attachment | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
            );
            let resolved_view = resolved.create_view(&Default::default());
            let msaa = (self.samples > 1).then(|| {
                Self::texture(device, size, self.format, self.samples, attachment)
                    .create_view(&Default::default())
            });
            let depth = Self::texture(device, size, DEPTH_FORMAT, self.samples, attachment)
                .create_view(&Default::default());
            let blit = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("blit bind group"),
                layout: &self.blit_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&resolved_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                ],
            });
            self.target = Some(Target {
                size,
                msaa,
                resolved,
                resolved_view,
                depth,
                blit,
            });
        }
        self.target.as_ref().expect("the target was just made")
    }

    /// Uploads a frame's triangles and camera and renders them into the view's own target
    /// of `size_px` pixels (cleared to [`BACKGROUND`]), recorded in `encoder`.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame,
        view_proj: glam::Mat4,
        size_px: [u32; 2],
    ) {
        let bytes: &[u8] = bytemuck::cast_slice(&frame.vertices);
        if bytes.len() as u64 > self.capacity {
            self.capacity = (bytes.len() as u64).next_power_of_two();
            self.vertices = Self::vertex_buffer(device, self.capacity);
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.vertices, 0, bytes);
        }
        self.count = frame.vertices.len() as u32;
        self.ghost_count = frame.ghost.min(frame.vertices.len()) as u32;
        let srgb = self.format.is_srgb();
        let u = Uniforms {
            view_proj: view_proj.to_cols_array_2d(),
            light: [LIGHT[0], LIGHT[1], LIGHT[2], if srgb { 1.0 } else { 0.0 }],
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let size = [size_px[0].max(1), size_px[1].max(1)];
        let linear = |c: f64| if srgb { c.powf(2.2) } else { c };
        let target = self.target(device, size);
        let (view, resolve_target) = match &target.msaa {
            Some(msaa) => (msaa, Some(&target.resolved_view)),
            None => (&target.resolved_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("3D view pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: linear(BACKGROUND[0]),
                        g: linear(BACKGROUND[1]),
                        b: linear(BACKGROUND[2]),
                        a: BACKGROUND[3],
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if self.count > 0 {
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_pipeline(&self.ghost);
            pass.draw(0..self.ghost_count, 0..1);
            pass.set_pipeline(&self.solid);
            pass.draw(self.ghost_count..self.count, 0..1);
        }
    }

    /// The last rendered image (None before the first [`Self::render`]).
    pub fn image(&self) -> Option<&wgpu::Texture> {
        self.target.as_ref().map(|t| &t.resolved)
    }

    /// Copies the last rendered image into egui's render pass, over the viewport egui set.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        let Some(target) = &self.target else {
            return;
        };
        pass.set_pipeline(&self.blit);
        pass.set_bind_group(0, &target.blit, &[]);
        pass.draw(0..3, 0..1);
    }
}
