// Members as screen-space ribbons: every segment (a, b) is drawn as two triangles whose
// width is given in physical pixels, so thin hangers stay visible at any zoom.

struct Uniforms {
    // Projection times view (world to clip).
    view_proj: mat4x4<f32>,
    // x, y: viewport size in pixels; z: 1 when the target is sRGB (colours are
    // linearised), 0 otherwise; w: unused.
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) a: vec3<f32>,
    @location(1) b: vec3<f32>,
    @location(2) color: vec4<f32>,
    // x: 0 at a, 1 at b; y: side, -1 or +1; z: width in pixels.
    @location(3) extra: vec3<f32>,
};

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let ca = u.view_proj * vec4<f32>(v.a, 1.0);
    let cb = u.view_proj * vec4<f32>(v.b, 1.0);
    let half = u.viewport.xy * 0.5;
    let wa = max(ca.w, 1e-6);
    let wb = max(cb.w, 1e-6);
    let sa = ca.xy / wa * half;
    let sb = cb.xy / wb * half;
    var dir = sb - sa;
    let len = length(dir);
    if (len < 1e-6) {
        dir = vec2<f32>(1.0, 0.0);
    } else {
        dir = dir / len;
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    let c = mix(ca, cb, v.extra.x);
    let offset = normal * v.extra.y * v.extra.z * 0.5 / half * c.w;
    var out: VertexOut;
    out.position = vec4<f32>(c.xy + offset, c.z, c.w);
    var rgb = v.color.rgb;
    if (u.viewport.z > 0.5) {
        rgb = pow(rgb, vec3<f32>(2.2));
    }
    out.color = vec4<f32>(rgb, v.color.a);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
