// output.wgsl: the output pass of a scene-linear frame. Each pixel of the resolved float
// frame is multiplied by 2^EV, mapped by one view transform (TRANSFORM, fixed when the
// pipeline is made, so only that transform's code is compiled in) and written to the 8-bit
// target, whose sRGB view encodes it, or to a float target (a 16-bit picture), encoded here. Mirrored in f64 by src/reference/tonemap.rs,
// function by function, with the same guards. The input is finite and >= 0 (the lighting
// shader clamps to [0, MAX_OUTPUT]) and 2^EV <= 1024, so no step below can overflow f32.

struct OutputParams {
    // 2^EV.
    scale: f32,
    // Reinhard's white point (>= 1).
    white: f32,
    // 1: stripe the pixels a channel of which exceeds 1 after the exposure (the editor's
    // clipping overlay); 0: the picture alone.
    clip: u32,
    // 1: encode sRGB here (a float target has no sRGB view); 0: written as it is.
    encode: u32,
}

// The clipping overlay's stripes: magenta and black, this many pixels wide on the diagonal.
const CLIP_STRIPE: u32 = 6u;

@group(0) @binding(0) var frame: texture_2d<f32>;
@group(0) @binding(1) var<uniform> params: OutputParams;

// 0 Clamp, 1 LearnOpenGL, 2 Reinhard, 3 ACES, 4 AgX, 5 Khronos PBR Neutral, 6 false colour.
override TRANSFORM: u32 = 0u;

// Filled in from `src/tone.rs`, which the f64 reference reads too.
const AGX_MIN_INPUT: f32 = {{AGX_MIN_INPUT}};
const AGX_MIN_EV: f32 = {{AGX_MIN_EV}};
const AGX_MAX_EV: f32 = {{AGX_MAX_EV}};
const NEUTRAL_START: f32 = {{NEUTRAL_START}};
const NEUTRAL_DESATURATION: f32 = {{NEUTRAL_DESATURATION}};
const FALSE_COLOUR_MIN_LUMINANCE: f32 = {{FALSE_COLOUR_MIN_LUMINANCE}};
const MIDDLE_GREY: f32 = {{MIDDLE_GREY}};
const LUMINANCE: vec3f = {{LUMINANCE}};

// One triangle that covers the whole target.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn learnopengl(c: vec3f) -> vec3f {
    return vec3f(1.0) - exp(-c);
}

fn reinhard(c: vec3f, w: f32) -> vec3f {
    return c * (vec3f(1.0) + c / (w * w)) / (vec3f(1.0) + c);
}

fn aces_curve(v: vec3f) -> vec3f {
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.432951) + 0.238081;
    return a / b;
}

fn aces(c: vec3f) -> vec3f {
    // Columns; Hill's rows are these read across.
    let input = mat3x3f(
        vec3f(0.59719, 0.07600, 0.02840),
        vec3f(0.35458, 0.90834, 0.13383),
        vec3f(0.04823, 0.01566, 0.83777),
    );
    let output = mat3x3f(
        vec3f(1.60475, -0.10208, -0.00327),
        vec3f(-0.53108, 1.10813, -0.07276),
        vec3f(-0.07367, -0.00605, 1.07602),
    );
    return output * aces_curve(input * c);
}

fn agx_contrast(x: vec3f) -> vec3f {
    let x2 = x * x;
    let x4 = x2 * x2;
    return 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2
        + 0.1191 * x - 0.00232;
}

fn agx(c: vec3f) -> vec3f {
    let inset = mat3x3f(
        vec3f(0.842479062253094, 0.0423282422610123, 0.0423756549057051),
        vec3f(0.0784335999999992, 0.878468636469772, 0.0784336),
        vec3f(0.0792237451477643, 0.0791661274605434, 0.879142973793104),
    );
    let outset = mat3x3f(
        vec3f(1.19687900512017, -0.0528968517574562, -0.0529716355144438),
        vec3f(-0.0980208811401368, 1.15190312990417, -0.0980434501171241),
        vec3f(-0.0990297440797205, -0.0989611768448433, 1.15107367264116),
    );
    let v = clamp(log2(max(inset * c, vec3f(AGX_MIN_INPUT))), vec3f(AGX_MIN_EV), vec3f(AGX_MAX_EV));
    let e = agx_contrast((v - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV));
    return pow(max(outset * e, vec3f(0.0)), vec3f(2.2));
}

fn khronos_neutral(color: vec3f) -> vec3f {
    let x = min(color.r, min(color.g, color.b));
    let offset = select(0.04, x - 6.25 * x * x, x < 0.08);
    let c = color - offset;
    let peak = max(c.r, max(c.g, c.b));
    if peak < NEUTRAL_START {
        return c;
    }
    let d = 1.0 - NEUTRAL_START;
    let new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START);
    let g = 1.0 - 1.0 / (NEUTRAL_DESATURATION * (peak - new_peak) + 1.0);
    return mix(c * (new_peak / peak), vec3f(new_peak), g);
}

fn false_colour(c: vec3f) -> vec3f {
    let s = log2(max(dot(c, LUMINANCE), FALSE_COLOUR_MIN_LUMINANCE) / MIDDLE_GREY);
    var edges = array<f32, 9>({{FALSE_COLOUR_EDGES}});
    // Below the first edge: black.
    var colours = array<vec3f, 10>({{FALSE_COLOUR_COLOURS}});
    var band = 0u;
    for (var i = 0u; i < 9u; i++) {
        band += select(0u, 1u, s >= edges[i]);
    }
    return colours[band];
}

// The sRGB transfer function (IEC 61966-2-1) of a value in [0, 1], as an sRGB view writes it.
fn srgb_encode(c: vec3f) -> vec3f {
    let curve = 1.055 * pow(c, vec3f(1.0 / 2.4)) - 0.055;
    return select(curve, c * 12.92, c <= vec3f(0.0031308));
}

@fragment
fn fs_main(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let c = textureLoad(frame, vec2u(p.xy), 0).rgb * params.scale;
    if params.clip != 0u && max(c.r, max(c.g, c.b)) > 1.0 {
        let on = ((u32(p.x) + u32(p.y)) / CLIP_STRIPE) % 2u == 0u;
        return select(vec4f(0.0, 0.0, 0.0, 1.0), vec4f(1.0, 0.0, 1.0, 1.0), on);
    }
    var v: vec3f;
    switch TRANSFORM {
        case 1u: { v = learnopengl(c); }
        case 2u: { v = reinhard(c, params.white); }
        case 3u: { v = aces(c); }
        case 4u: { v = agx(c); }
        case 5u: { v = khronos_neutral(c); }
        case 6u: { v = false_colour(c); }
        default: { v = c; }
    }
    let shown = clamp(v, vec3f(0.0), vec3f(1.0));
    if params.encode != 0u {
        return vec4f(srgb_encode(shown), 1.0);
    }
    return vec4f(shown, 1.0);
}
