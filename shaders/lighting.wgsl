// lighting.wgsl: the lecture's multiple-lights shader (Phong or Blinn-Phong), specialised.
//
// Glossary
//   N      unit surface normal (interpolated, tilted by the normal map if any, normalised)
//   T, B   the tangent frame: T where the texture's u grows, B = w·(N × T) where v grows
//   L      unit vector from the fragment towards the light
//   V      unit vector from the fragment towards the eye
//   R      reflect(-L, N): the mirror direction of the light (Phong)
//   H      normalize(L + V): the half vector (Blinn-Phong)
//   θ      dot(L, normalize(-spot direction)): cosine of the angle off the spot's axis
//   ε      cos(inner cutoff) - cos(outer cutoff): the soft edge's width in cosine
//   I      clamp((θ - cos outer) / ε, 0, 1): the spot's soft-edge intensity
//   d      distance from the fragment to the light
//   F_att  1 / (Kc + Kl·d + Kq·d²): distance attenuation
//
// Each light returns its ambient, diffuse and specular terms *without* the texels; the sums
// are multiplied by the diffuse and specular texels once, so each map is sampled once per
// fragment (the classic shader samples each map once per light).
//
// This file is a template, filled in by src/render/shader.rs for each pipeline key: lines
// between `//#if NAME` and `//#endif` (with `//#else`) are kept or dropped, and NAME in
// double braces is replaced by its value. A scene without spotlights gets no spotlight code; one without a specular
// map gets no specular texture, binding or sample. The "general" variant keeps everything
// and reads counts and switches from uniforms instead.
//
// Keep in sync with src/reference/shading.rs (same function names, the same order of
// operations, the same guards), with src/guards.rs (the constants below) and with
// src/render/gpu_types.rs (the structs).

const ATT_MIN_DENOMINATOR: f32 = {{ATT_MIN_DENOMINATOR}};
const NORMALIZE_MIN_LEN2: f32 = {{NORMALIZE_MIN_LEN2}};
const SPOT_MIN_EPSILON: f32 = {{SPOT_MIN_EPSILON}};
const MAX_OUTPUT: f32 = {{MAX_OUTPUT}};
const MIN_FALSE_COLOR_INPUT: f32 = {{MIN_FALSE_COLOR_INPUT}};

// Bits of globals.flags (general variant only).
const FLAG_BLINN: u32 = 1u;
const FLAG_GATED: u32 = 2u;
// Bits of material.flags (general variant only).
const FLAG_DIFFUSE_FLAT: u32 = 4u;
const FLAG_SPECULAR_FLAT: u32 = 8u;
const FLAG_EMISSION_FLAT: u32 = 16u;
const FLAG_EMISSION_TEXTURE: u32 = 32u;
const FLAG_NORMAL_TEXTURE: u32 = 64u;

//#if OVERRIDES
override HAS_DIR: bool = false;
override POINT_COUNT: u32 = 0u;
override SPOT_COUNT: u32 = 0u;
override BLINN: bool = false;
override GATED: bool = false;
override DEBUG_VIEW: u32 = 0u;
//#endif

//#if DIR_LIGHT
struct DirLight {
    to_light: vec4f,
    ambient: vec4f,
    diffuse: vec4f,
    specular: vec4f,
}
//#endif

//#if POINT_LIGHTS
struct PointLight {
    position: vec4f,
    // (Kc, Kl, Kq, unused)
    attenuation: vec4f,
    ambient: vec4f,
    diffuse: vec4f,
    specular: vec4f,
}
//#endif

//#if SPOT_LIGHTS
struct SpotLight {
    position: vec4f,
    direction: vec4f,
    // (cos outer, ε, unused, unused)
    cone: vec4f,
    attenuation: vec4f,
    ambient: vec4f,
    diffuse: vec4f,
    specular: vec4f,
}
//#endif

struct Lights {
    // (point lights, spotlights, 1 if the sun shines, unused): read by the general variant.
    counts: vec4u,
//#if DIR_LIGHT
    dir: DirLight,
//#endif
//#if POINT_LIGHTS
    points: array<PointLight, {{POINT_ARRAY_LEN}}>,
//#endif
//#if SPOT_LIGHTS
    spots: array<SpotLight, {{SPOT_ARRAY_LEN}}>,
//#endif
}

@group(0) @binding(1) var<uniform> lights: Lights;

// The surface a draw shades: each material is a bind group (group 1), its block and its maps.
struct Material {
    // The Phong exponent (clamped to 0..4096 on the CPU).
    shininess: f32,
    // Bit flags, read by the general shader only: FLAG_DIFFUSE_FLAT … above.
    flags: u32,
    // The normal map's texels' x and y are scaled by it.
    normal_strength: f32,
    // The sign of the map's green along B: -1 for the OpenGL convention (green runs up the
    // image and v grows down it), +1 for DirectX.
    normal_y: f32,
    // Flat map colours, used where a map is a colour rather than a texture.
    diffuse_flat: vec4f,
    specular_flat: vec4f,
    emission_flat: vec4f,
}

@group(1) @binding(4) var<uniform> material: Material;
//#if DIFFUSE_TEXTURE
@group(1) @binding(0) var diffuse_map: texture_2d<f32>;
//#endif
//#if SPECULAR_TEXTURE
@group(1) @binding(1) var specular_map: texture_2d<f32>;
//#endif
//#if EMISSION_TEXTURE
@group(1) @binding(2) var emission_map: texture_2d<f32>;
//#endif
//#if NORMAL_MAP
@group(1) @binding(5) var normal_map: texture_2d<f32>;
//#endif
//#if ANY_TEXTURE
@group(1) @binding(3) var map_sampler: sampler;

// A map's texel at uv; a refinement frame's maps at a finer level of detail (globals.lod_bias).
fn sample_map(map: texture_2d<f32>, uv: vec2f) -> vec4f {
//#if LOD_BIAS
    return textureSampleBias(map, map_sampler, uv, globals.lod_bias);
//#else
    return textureSample(map, map_sampler, uv);
//#endif
}
//#endif

struct VertexIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    // rel_from_model, by columns.
    @location(3) m0: vec4f,
    @location(4) m1: vec4f,
    @location(5) m2: vec4f,
    @location(6) m3: vec4f,
    // The normal matrix (inverse transpose of world_from_model), by columns (xyz); n0.w and
    // n1.w the texture's repeats along u and v (a plane's tiling, else 1); n2.w -1 where the
    // transform mirrors (the tangent frame's handedness flips), else 1.
    @location(7) n0: vec4f,
    @location(8) n1: vec4f,
    @location(9) n2: vec4f,
//#if NORMAL_MAP
    // The tangent (model space) and its handedness (±1).
    @location(10) tangent: vec4f,
//#endif
}

struct VertexOut {
    // Invariant: every specialisation computes the same depth, so a re-shaded light drawn
    // onto another pipeline's depth (reshade.rs, greater or equal) hits exactly its samples.
    @invariant @builtin(position) clip: vec4f,
    @location(0) pos_rel: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
//#if NORMAL_MAP
    // T (eye-relative space, not normalised) and the handedness.
    @location(3) tangent: vec4f,
//#endif
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let rel_from_model = mat4x4f(in.m0, in.m1, in.m2, in.m3);
    let normal_matrix = mat3x3f(in.n0.xyz, in.n1.xyz, in.n2.xyz);
    let pos_rel = rel_from_model * vec4f(in.position, 1.0);
    var out: VertexOut;
    out.clip = globals.clip_from_rel * pos_rel;
    out.pos_rel = pos_rel.xyz;
    out.normal = normal_matrix * in.normal;
    out.uv = in.uv * vec2f(in.n0.w, in.n1.w);
//#if NORMAL_MAP
    // A tangent is a direction on the surface: it follows the model matrix (a normal follows
    // its inverse transpose).
    out.tangent = vec4f(mat3x3f(in.m0.xyz, in.m1.xyz, in.m2.xyz) * in.tangent.xyz, in.tangent.w * in.n2.w);
//#endif
    return out;
}

struct Terms {
    ambient: vec3f,
    diffuse: vec3f,
    specular: vec3f,
}

fn add_terms(a: Terms, b: Terms) -> Terms {
    return Terms(a.ambient + b.ambient, a.diffuse + b.diffuse, a.specular + b.specular);
}

// v normalised, or `fallback` when |v|² <= NORMALIZE_MIN_LEN2.
fn safe_normalize(v: vec3f, fallback: vec3f) -> vec3f {
    let len2 = dot(v, v);
    if len2 > NORMALIZE_MIN_LEN2 {
        return v * inverseSqrt(len2);
    }
    return fallback;
}

//#if NORMAL_MAP
// The normal the normal map's texel gives, in the frame (T, B, N) at the fragment; not
// normalised. T is made perpendicular to N first (Gram-Schmidt); where it runs along N or
// vanishes, or the tilted normal vanishes, the surface keeps N.
fn perturbed_normal(n: vec3f, tangent: vec4f, texel: vec3f) -> vec3f {
    let t_along = tangent.xyz - n * dot(n, tangent.xyz);
    let t_len2 = dot(t_along, t_along);
    if t_len2 <= NORMALIZE_MIN_LEN2 {
        return n;
    }
    let t = t_along * inverseSqrt(t_len2);
    let b = cross(n, t) * select(-1.0, 1.0, tangent.w >= 0.0);
    let m = texel * 2.0 - 1.0;
    let tilted = t * (m.x * material.normal_strength)
        + b * (m.y * material.normal_strength * material.normal_y) + n * m.z;
    if dot(tilted, tilted) <= NORMALIZE_MIN_LEN2 {
        return n;
    }
    return tilted;
}
//#endif

//#if ATTENUATED
// F_att = 1 / max(Kc + Kl·d + Kq·d², ATT_MIN_DENOMINATOR).
fn attenuation(k: vec3f, d: f32) -> f32 {
    let denominator = k.x + k.y * d + k.z * (d * d);
    return 1.0 / max(denominator, ATT_MIN_DENOMINATOR);
}
//#endif

//#if SPOT_LIGHTS
// I = clamp((θ - cos outer) / ε, 0, 1); a hard step when ε < SPOT_MIN_EPSILON.
fn spot_intensity(theta: f32, cos_outer: f32, epsilon: f32) -> f32 {
    if epsilon < SPOT_MIN_EPSILON {
        return select(0.0, 1.0, theta >= cos_outer);
    }
    return clamp((theta - cos_outer) / epsilon, 0.0, 1.0);
}
//#endif

// max(V·R, 0)^s or max(N·H, 0)^s; 0 when the base is not positive (pow(0, s) never runs)
// and, when gated, where N·L <= 0.
fn specular_factor(n: vec3f, l: vec3f, v: vec3f) -> f32 {
    if {{GATED}} && dot(n, l) <= 0.0 {
        return 0.0;
    }
    var base: f32;
    if {{BLINN}} {
        let h = safe_normalize(l + v, vec3f(0.0));
        base = max(dot(n, h), 0.0);
    } else {
        let r = reflect(-l, n);
        base = max(dot(v, r), 0.0);
    }
    if base > 0.0 {
        return pow(base, material.shininess);
    }
    return 0.0;
}

// A light's three terms, each scaled by k (F_att, times I for a spotlight; 1 for the sun).
fn light_terms(ambient: vec3f, diffuse: vec3f, specular: vec3f, diff: f32, spec: f32, k: f32) -> Terms {
    return Terms(ambient * k, diffuse * (diff * k), specular * (spec * k));
}

//#if DIR_LIGHT
fn dir_light(light: DirLight, n: vec3f, v: vec3f) -> Terms {
    let l = light.to_light.xyz;
    let diff = max(dot(n, l), 0.0);
    let spec = specular_factor(n, l, v);
    return light_terms(light.ambient.rgb, light.diffuse.rgb, light.specular.rgb, diff, spec, 1.0);
}
//#endif

//#if ATTENUATED
// How light from a point reaches the fragment: L, d, max(N·L, 0) and the specular factor.
struct Incidence {
    l: vec3f,
    distance: f32,
    diff: f32,
    spec: f32,
}

// A fragment at the light's position takes L = N.
fn incidence(light_pos: vec3f, n: vec3f, frag_pos: vec3f, v: vec3f) -> Incidence {
    let to_light = light_pos - frag_pos;
    let distance = length(to_light);
    let l = safe_normalize(to_light, n);
    return Incidence(l, distance, max(dot(n, l), 0.0), specular_factor(n, l, v));
}
//#endif

//#if POINT_LIGHTS
struct PointResult {
    terms: Terms,
    att: f32,
}

fn point_light(light: PointLight, n: vec3f, frag_pos: vec3f, v: vec3f) -> PointResult {
    let i = incidence(light.position.xyz, n, frag_pos, v);
    let att = attenuation(light.attenuation.xyz, i.distance);
    let terms = light_terms(light.ambient.rgb, light.diffuse.rgb, light.specular.rgb, i.diff, i.spec, att);
    return PointResult(terms, att);
}
//#endif

//#if SPOT_LIGHTS
struct SpotResult {
    terms: Terms,
    att: f32,
    intensity: f32,
}

fn spot_light(light: SpotLight, n: vec3f, frag_pos: vec3f, v: vec3f) -> SpotResult {
    let i = incidence(light.position.xyz, n, frag_pos, v);
    let att = attenuation(light.attenuation.xyz, i.distance);
    let theta = dot(i.l, -light.direction.xyz);
    let intensity = spot_intensity(theta, light.cone.x, light.cone.y);
    let terms = light_terms(light.ambient.rgb, light.diffuse.rgb, light.specular.rgb, i.diff, i.spec, att * intensity);
    return SpotResult(terms, att, intensity);
}
//#endif

// A ramp from blue through cyan and yellow to red for t in 0..1.
fn false_color(t_in: f32) -> vec3f {
    let t = clamp(t_in, 0.0, 1.0) * 3.0;
    if t < 1.0 {
        return vec3f(0.0, t, 1.0);
    } else if t < 2.0 {
        return vec3f(t - 1.0, 1.0, 2.0 - t);
    }
    return vec3f(1.0, 3.0 - t, 0.0);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    // Each map is sampled once per fragment.
//#if DIFFUSE_TEXTURE
    var diffuse_texel = sample_map(diffuse_map, in.uv).rgb;
//#if GENERAL
    if (material.flags & FLAG_DIFFUSE_FLAT) != 0u {
        diffuse_texel = material.diffuse_flat.rgb;
    }
//#endif
//#else
    let diffuse_texel = material.diffuse_flat.rgb;
//#endif
//#if SPECULAR_TEXTURE
    var specular_texel = sample_map(specular_map, in.uv).rgb;
//#if GENERAL
    if (material.flags & FLAG_SPECULAR_FLAT) != 0u {
        specular_texel = material.specular_flat.rgb;
    }
//#endif
//#else
    let specular_texel = material.specular_flat.rgb;
//#endif
    var emission = vec3f(0.0);
//#if EMISSION
//#if EMISSION_TEXTURE
    let emission_sample = sample_map(emission_map, in.uv).rgb;
//#if GENERAL
    if (material.flags & FLAG_EMISSION_TEXTURE) != 0u {
        emission = emission_sample;
    } else if (material.flags & FLAG_EMISSION_FLAT) != 0u {
        emission = material.emission_flat.rgb;
    }
//#else
    emission = emission_sample;
//#endif
//#else
    emission = material.emission_flat.rgb;
//#endif
//#endif

    // The normal the lights see: the interpolated one, tilted by the normal map.
    var normal_in = in.normal;
//#if NORMAL_MAP
    let normal_texel = sample_map(normal_map, in.uv).rgb;
    let geometric = safe_normalize(in.normal, vec3f(0.0, 0.0, 1.0));
//#if GENERAL
    if (material.flags & FLAG_NORMAL_TEXTURE) != 0u {
        normal_in = perturbed_normal(geometric, in.tangent, normal_texel);
    }
//#else
    normal_in = perturbed_normal(geometric, in.tangent, normal_texel);
//#endif
//#endif
    let n = safe_normalize(normal_in, vec3f(0.0, 0.0, 1.0));
    // The eye is the origin of the eye-relative positions.
    let v = safe_normalize(-in.pos_rel, n);
    var sum = Terms(vec3f(0.0), vec3f(0.0), vec3f(0.0));
    var att_sum = 0.0;
    var spot_max = 0.0;
//#if DIR_LIGHT
    if {{HAS_DIR}} {
        sum = add_terms(sum, dir_light(lights.dir, n, v));
    }
//#endif
//#if POINT_LIGHTS
    for (var i = 0u; i < {{POINT_COUNT}}; i++) {
        let r = point_light(lights.points[i], n, in.pos_rel, v);
        sum = add_terms(sum, r.terms);
        att_sum += r.att;
    }
//#endif
//#if SPOT_LIGHTS
    for (var i = 0u; i < {{SPOT_COUNT}}; i++) {
        let r = spot_light(lights.spots[i], n, in.pos_rel, v);
        sum = add_terms(sum, r.terms);
        att_sum += r.att;
        spot_max = max(spot_max, r.intensity);
    }
//#endif

    var color: vec3f;
    switch {{DEBUG_VIEW}} {
        case 1u: {
            color = sum.ambient * diffuse_texel;
        }
        case 2u: {
            color = sum.diffuse * diffuse_texel;
        }
        case 3u: {
            color = sum.specular * specular_texel;
        }
        case 4u: {
            // log10(Σ F_att) / 2 + 0.5: 0.1 maps to 0, 10 to 1 (the classic scene's lights
            // sum to 0.5-3 over its containers).
            color = false_color(log2(max(att_sum, MIN_FALSE_COLOR_INPUT)) * 0.30102999566 / 2.0 + 0.5);
        }
        case 5u: {
            color = vec3f(spot_max);
        }
        case 6u: {
            color = n * 0.5 + 0.5;
        }
        default: {
            color = sum.ambient * diffuse_texel + sum.diffuse * diffuse_texel
                + sum.specular * specular_texel + emission;
        }
    }
    // The colour clamped to [0, MAX_OUTPUT] (or, for the precision report, an input).
    return {{OUTPUT}};
}
