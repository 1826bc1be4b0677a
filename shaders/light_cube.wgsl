// light_cube.wgsl: the small cube that marks a light, drawn in one flat colour (its light's
// diffuse colour, brightest channel scaled to 1). Unlit: it is the light itself.
// Prepended with globals.wgsl. Keep in sync with `CubeInstance` in src/render/gpu_types.rs
// and with the reference's light cubes (src/reference/frame.rs).

struct VertexIn {
    @location(0) position: vec3f,
    // rel_from_model, by columns.
    @location(3) m0: vec4f,
    @location(4) m1: vec4f,
    @location(5) m2: vec4f,
    @location(6) m3: vec4f,
    @location(7) color: vec4f,
}

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) color: vec3f,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let rel_from_model = mat4x4f(in.m0, in.m1, in.m2, in.m3);
    var out: VertexOut;
    out.clip = globals.clip_from_rel * (rel_from_model * vec4f(in.position, 1.0));
    out.color = in.color.rgb;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    return vec4f(in.color, 1.0);
}
