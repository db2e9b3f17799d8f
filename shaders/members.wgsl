// The bridge's bodies as lit triangles: a directional light (the sun, from above and in
// front of the default view) plus an ambient term that is a little brighter facing up.

struct Uniforms {
    // Projection times view (world to clip).
    view_proj: mat4x4<f32>,
    // xyz: unit direction towards the light (world); w: 1 when the target is sRGB
    // (colours are linearised), 0 otherwise.
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.position = u.view_proj * vec4<f32>(v.position, 1.0);
    var rgb = v.color.rgb;
    if (u.light.w > 0.5) {
        rgb = pow(rgb, vec3<f32>(2.2));
    }
    out.color = vec4<f32>(rgb, v.color.a);
    out.normal = v.normal;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal + vec3<f32>(0.0, 0.0, 1e-6));
    let diffuse = max(dot(n, u.light.xyz), 0.0);
    let ambient = 0.34 + 0.10 * n.z;
    let shade = min(ambient + 0.70 * diffuse, 1.15);
    return vec4<f32>(in.color.rgb * shade, in.color.a);
}
