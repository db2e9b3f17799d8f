// egui's untextured triangles (its shapes but text and images) drawn as egui-wgpu 0.37's
// `egui.wgsl` draws them, less its texture sampling: their texture coordinate is the font
// atlas's white texel, whose sample is exactly 1, so a fragment's colour is the vertex
// colour interpolated, premultiplied and in gamma, as there. (Neither side dithers: the
// window and the page turn egui's dithering off.)

struct Locals {
    // The screen in points, as egui-wgpu's own uniform.
    screen_size: vec2<f32>,
    _padding: vec2<f32>,
};
@group(0) @binding(0) var<uniform> locals: Locals;

struct VertexOutput {
    @location(0) color: vec4<f32>,
    @builtin(position) position: vec4<f32>,
};

// [u8; 4] sRGB as u32 -> [r, g, b, a] in 0-1.
fn unpack_color(color: u32) -> vec4<f32> {
    return vec4<f32>(
        f32(color & 255u),
        f32((color >> 8u) & 255u),
        f32((color >> 16u) & 255u),
        f32((color >> 24u) & 255u),
    ) / 255.0;
}

@vertex
fn vs_main(@location(0) a_pos: vec2<f32>, @location(2) a_color: u32) -> VertexOutput {
    var out: VertexOutput;
    out.color = unpack_color(a_color);
    out.position = vec4<f32>(
        2.0 * a_pos.x / locals.screen_size.x - 1.0,
        1.0 - 2.0 * a_pos.y / locals.screen_size.y,
        0.0,
        1.0,
    );
    return out;
}

// 0-1 linear from 0-1 sRGB gamma.
fn linear_from_gamma_rgb(srgb: vec3<f32>) -> vec3<f32> {
    let cutoff = srgb < vec3<f32>(0.04045);
    let lower = srgb / vec3<f32>(12.92);
    let higher = pow((srgb + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(2.4));
    return select(higher, lower, cutoff);
}

@fragment
fn fs_gamma_framebuffer(in: VertexOutput) -> @location(0) vec4<f32> {
    return in.color;
}

@fragment
fn fs_linear_framebuffer(in: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(linear_from_gamma_rgb(in.color.rgb), in.color.a);
}
