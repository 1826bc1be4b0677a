// downsample.wgsl: supersampling's resolve. Each output pixel is the mean of a FACTOR×FACTOR
// block of the large frame, read with textureLoad (no filtering). Through sRGB views the
// texels are decoded before averaging and the mean is encoded on write (the gamma-correct
// output); through plain views the stored bytes are averaged (the classic look), as an MSAA
// resolve of the same target would.

@group(0) @binding(0) var src: texture_2d<f32>;

override FACTOR: u32 = 2u;

// One triangle that covers the whole target.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let base = vec2u(p.xy) * FACTOR;
    var sum = vec4f(0.0);
    for (var y = 0u; y < FACTOR; y++) {
        for (var x = 0u; x < FACTOR; x++) {
            sum += textureLoad(src, base + vec2u(x, y), 0);
        }
    }
    return sum / f32(FACTOR * FACTOR);
}
