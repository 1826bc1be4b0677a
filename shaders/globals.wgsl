// globals.wgsl: what every lightlab shader shares, prepended to each of them.
//
// Positions on the GPU are relative to the eye (camera-relative rendering): the eye is the
// origin, so a scene a million units from the world origin keeps full f32 precision.
// Keep in sync with `Globals` in src/render/gpu_types.rs.

struct Globals {
    // Projection times the camera's rotation: takes eye-relative positions to clip space.
    clip_from_rel: mat4x4f,
    // Which term is shown (0 full … 6 normals); read by the general shader only.
    debug_view: u32,
    // Bit flags, read by the general shader only: see FLAG_* in lighting.wgsl.
    flags: u32,
    // Added to each map's level of detail in a refinement frame (the LOD_BIAS shaders):
    // −log2(n) when n×n jittered samples share the pixel (each then filters 1/n of it
    // across, as the reference's rays do).
    lod_bias: f32,
    unused: u32,
}

@group(0) @binding(0) var<uniform> globals: Globals;
