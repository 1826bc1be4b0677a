// accumulate.wgsl: idle refinement's running mean. Each pixel of the new jittered frame
// (half float) joins the mean of the frames before it (f32): mean + (frame − mean) · weight,
// weight = 1/k for the k-th frame, so after k frames the target holds their exact mean.
// At Clamp and 0 EV each frame is clamped to [0, 1] first, as an 8-bit target clamps each
// sample before the MSAA resolve averages them. Mirrored by the reference's n×n rays.

struct AccumulateParams {
    // 1/k.
    weight: f32,
    // 1: clamp each frame to [0, 1] (the classic path's picture); 0: keep it unclamped.
    clamp01: u32,
    _pad: vec2f,
}

@group(0) @binding(0) var mean: texture_2d<f32>;
@group(0) @binding(1) var frame: texture_2d<f32>;
@group(0) @binding(2) var<uniform> params: AccumulateParams;

// One triangle that covers the whole target.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let at = vec2u(p.xy);
    var c = textureLoad(frame, at, 0);
    if params.clamp01 != 0u {
        c = clamp(c, vec4f(0.0), vec4f(1.0));
    }
    if params.weight >= 1.0 {
        return c;
    }
    let m = textureLoad(mean, at, 0);
    return m + (c - m) * params.weight;
}
