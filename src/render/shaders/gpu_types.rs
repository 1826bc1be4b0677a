//! The GPU's view of a scene: `#[repr(C)]` structs, one per WGSL struct, and `to_gpu`.
//!
//! Keep in sync with `shaders/globals.wgsl` and `shaders/lighting.wgsl`: same field names,
//! same order, every field a vec4-sized slot (explicit padding) so the std140-like uniform
//! layout matches byte for byte. The conversions start from the f64 preparation the
//! reference uses ([`crate::lights::Lights::prepare`]: normalised directions,
//! cone cosines, flashlights resolved), then make positions eye-relative and cast to f32.

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4, DVec3};

use super::compose::{ShaderKey, debug_view_index};
use crate::lights::{self, Lights};
use crate::scene::{LIGHT_CUBE_SCALE, Map, Material, Scene, ShadingModel, SpecularGate};

fn v4(v: DVec3, w: f32) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w]
}

/// `Globals` in `shaders/globals.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Globals {
    /// Projection × camera rotation: eye-relative positions to clip space.
    pub clip_from_rel: [[f32; 4]; 4],
    /// The debug view's index (general shader).
    pub debug_view: u32,
    /// [`flags::BLINN`] and [`flags::GATED`] (general shader).
    pub flags: u32,
    /// Added to the maps' level of detail (0; −log2(n) in an n×n refinement frame).
    pub lod_bias: f32,
    /// Padding to the struct's 16-byte size.
    pub unused: u32,
}

/// `Material` in `shaders/lighting.wgsl`: one material's block (group 1, binding 4).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialBlock {
    /// The Phong exponent.
    pub shininess: f32,
    /// The map bits of [`flags`] (general shader).
    pub flags: u32,
    /// The normal map's strength (its texels' x and y scaled by it).
    pub normal_strength: f32,
    /// The sign a normal map's green takes along the tangent frame's v: −1 for the OpenGL
    /// convention (green up the image, v grows down it), +1 for DirectX.
    pub normal_y: f32,
    /// Diffuse colour where the map is flat.
    pub diffuse_flat: [f32; 4],
    /// Specular colour where the map is flat.
    pub specular_flat: [f32; 4],
    /// Emission colour where the map is flat.
    pub emission_flat: [f32; 4],
}

/// Bits of [`Globals::flags`] (the model) and [`MaterialBlock::flags`] (the maps); keep in
/// sync with `FLAG_*` in `shaders/lighting.wgsl`.
pub mod flags {
    /// Blinn-Phong instead of Phong.
    pub const BLINN: u32 = 1;
    /// Specular gated by N·L.
    pub const GATED: u32 = 2;
    /// The diffuse map is a flat colour.
    pub const DIFFUSE_FLAT: u32 = 4;
    /// The specular map is a flat colour.
    pub const SPECULAR_FLAT: u32 = 8;
    /// The emission map is a flat (non-black) colour.
    pub const EMISSION_FLAT: u32 = 16;
    /// The emission map is a texture.
    pub const EMISSION_TEXTURE: u32 = 32;
    /// The material has a normal map.
    pub const NORMAL_TEXTURE: u32 = 64;
}

/// `DirLight` in `shaders/lighting.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct DirLight {
    /// Unit vector towards the light.
    pub to_light: [f32; 4],
    /// Ambient colour.
    pub ambient: [f32; 4],
    /// Diffuse colour.
    pub diffuse: [f32; 4],
    /// Specular colour.
    pub specular: [f32; 4],
}

/// `PointLight` in `shaders/lighting.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct PointLight {
    /// Eye-relative position.
    pub position: [f32; 4],
    /// (Kc, Kl, Kq, 0).
    pub attenuation: [f32; 4],
    /// Ambient colour.
    pub ambient: [f32; 4],
    /// Diffuse colour.
    pub diffuse: [f32; 4],
    /// Specular colour.
    pub specular: [f32; 4],
}

/// `SpotLight` in `shaders/lighting.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SpotLight {
    /// Eye-relative position.
    pub position: [f32; 4],
    /// Unit direction of the cone.
    pub direction: [f32; 4],
    /// (cos outer, ε, 0, 0).
    pub cone: [f32; 4],
    /// (Kc, Kl, Kq, 0).
    pub attenuation: [f32; 4],
    /// Ambient colour.
    pub ambient: [f32; 4],
    /// Diffuse colour.
    pub diffuse: [f32; 4],
    /// Specular colour.
    pub specular: [f32; 4],
}

/// One container instance: `VertexIn` locations 3..=9 of `shaders/lighting.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ContainerInstance {
    /// `rel_from_model` by columns.
    pub rel_from_model: [[f32; 4]; 4],
    /// The normal matrix by columns; the first two columns' w the texture's repeats along u
    /// and v (a plane's tiling, 1 for other shapes), the third's −1 where the transform
    /// mirrors (a negative scale: the tangent frame's handedness flips), else 1.
    pub normal_matrix: [[f32; 4]; 3],
}

/// One light cube instance: `VertexIn` locations 3..=7 of `shaders/light_cube.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CubeInstance {
    /// `rel_from_model` by columns.
    pub rel_from_model: [[f32; 4]; 4],
    /// Flat colour (w unused).
    pub color: [f32; 4],
}

/// One mesh vertex: `VertexIn` locations 0..=2.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Vertex {
    /// Model-space position.
    pub position: [f32; 3],
    /// Face normal.
    pub normal: [f32; 3],
    /// Texture coordinates.
    pub uv: [f32; 2],
}

impl DirLight {
    /// `to_gpu` of the prepared directional light.
    #[must_use]
    pub fn to_gpu(l: &lights::DirLight) -> Self {
        Self {
            to_light: v4(l.to_light, 0.0),
            ambient: v4(l.ambient, 0.0),
            diffuse: v4(l.diffuse, 0.0),
            specular: v4(l.specular, 0.0),
        }
    }
}

impl PointLight {
    /// `to_gpu` of a prepared point light, relative to `eye`.
    #[must_use]
    pub fn to_gpu(l: &lights::PointLight, eye: DVec3) -> Self {
        Self {
            position: v4(l.position - eye, 1.0),
            attenuation: v4(l.attenuation, 0.0),
            ambient: v4(l.ambient, 0.0),
            diffuse: v4(l.diffuse, 0.0),
            specular: v4(l.specular, 0.0),
        }
    }
}

impl SpotLight {
    /// `to_gpu` of a prepared spotlight, relative to `eye`.
    #[must_use]
    pub fn to_gpu(l: &lights::SpotLight, eye: DVec3) -> Self {
        Self {
            position: v4(l.position - eye, 1.0),
            direction: v4(l.direction, 0.0),
            cone: [l.cos_outer as f32, l.epsilon as f32, 0.0, 0.0],
            attenuation: v4(l.attenuation, 0.0),
            ambient: v4(l.ambient, 0.0),
            diffuse: v4(l.diffuse, 0.0),
            specular: v4(l.specular, 0.0),
        }
    }
}

fn flat(map: &Map) -> [f32; 4] {
    match map {
        Map::Flat(c) => [c[0], c[1], c[2], 0.0],
        Map::Builtin(_) | Map::File(_) => [0.0; 4],
    }
}

/// The globals of a sanitized scene.
#[must_use]
pub fn globals(scene: &Scene, clip_from_rel: [[f32; 4]; 4]) -> Globals {
    let mut f = 0;
    if scene.render.shading == ShadingModel::BlinnPhong {
        f |= flags::BLINN;
    }
    if scene.render.specular_gate == SpecularGate::FacingLight {
        f |= flags::GATED;
    }
    Globals {
        clip_from_rel,
        debug_view: debug_view_index(scene.render.debug_view),
        flags: f,
        lod_bias: 0.0,
        unused: 0,
    }
}

/// The sign of a normal map's green along v (see [`MaterialBlock::normal_y`]); the reference
/// reads it too.
#[must_use]
pub const fn normal_y(convention: crate::scene::NormalConvention) -> f32 {
    match convention {
        crate::scene::NormalConvention::OpenGl => -1.0,
        crate::scene::NormalConvention::DirectX => 1.0,
    }
}

/// The block of one material of a sanitized scene.
#[must_use]
pub fn material_block(m: &Material) -> MaterialBlock {
    let mut f = 0;
    if !m.diffuse_map.is_texture() {
        f |= flags::DIFFUSE_FLAT;
    }
    if !m.specular_map.is_texture() {
        f |= flags::SPECULAR_FLAT;
    }
    if m.emission_map.is_texture() {
        f |= flags::EMISSION_TEXTURE;
    } else if !m.emission_map.is_black() {
        f |= flags::EMISSION_FLAT;
    }
    if m.has_normal_map() {
        f |= flags::NORMAL_TEXTURE;
    }
    MaterialBlock {
        shininess: m.shininess,
        flags: f,
        normal_strength: m.normal_strength,
        normal_y: normal_y(m.normal_convention),
        diffuse_flat: flat(&m.diffuse_map),
        specular_flat: flat(&m.specular_map),
        emission_flat: flat(&m.emission_map),
    }
}

/// The bytes of the `Lights` uniform for a sanitized scene, laid out as `key`'s shader
/// declares it: a counts header, then the sun's slot, the point lights and the spotlights
/// (each section present only where the key has it; arrays padded to their declared length).
#[must_use]
pub fn lights_bytes(scene: &Scene, key: &ShaderKey) -> Vec<u8> {
    let lights = Lights::prepare(scene);
    let all = crate::render::visibility::light_lists::LightList {
        points: (0..lights.points.len() as u32).collect(),
        spots: (0..lights.spots.len() as u32).collect(),
    };
    lights_block(scene, &lights, &all, key)
}

/// The `Lights` uniform of one draw: the sun and the listed point lights and spotlights of
/// `lights` (prepared from the sanitized `scene`), laid out for `key`.
#[must_use]
pub fn lights_block(
    scene: &Scene,
    prepared: &Lights,
    list: &crate::render::visibility::light_lists::LightList,
    key: &ShaderKey,
) -> Vec<u8> {
    let eye = scene.camera.basis_f64().eye;
    let (point_len, spot_len) = key.array_lengths();
    let lights = Lights {
        dir: prepared.dir,
        points: list
            .points
            .iter()
            .filter_map(|&i| prepared.points.get(i as usize).copied())
            .collect(),
        spots: list
            .spots
            .iter()
            .filter_map(|&i| prepared.spots.get(i as usize).copied())
            .collect(),
    };
    let counts = [
        lights.points.len() as u32,
        lights.spots.len() as u32,
        u32::from(lights.dir.is_some()),
        0,
    ];
    let mut bytes = bytemuck::bytes_of(&counts).to_vec();
    if key.has_dir_slot() {
        let dir = lights
            .dir
            .as_ref()
            .map_or_else(DirLight::zeroed, DirLight::to_gpu);
        bytes.extend_from_slice(bytemuck::bytes_of(&dir));
    }
    let points: Vec<PointLight> = (0..point_len as usize)
        .map(|i| {
            lights
                .points
                .get(i)
                .map_or_else(PointLight::zeroed, |l| PointLight::to_gpu(l, eye))
        })
        .collect();
    bytes.extend_from_slice(bytemuck::cast_slice(&points));
    let spots: Vec<SpotLight> = (0..spot_len as usize)
        .map(|i| {
            lights
                .spots
                .get(i)
                .map_or_else(SpotLight::zeroed, |l| SpotLight::to_gpu(l, eye))
        })
        .collect();
    bytes.extend_from_slice(bytemuck::cast_slice(&spots));
    bytes
}

/// The largest `Lights` uniform any key needs.
pub const MAX_LIGHTS_BYTES: usize = 16
    + size_of::<DirLight>()
    + crate::scene::MAX_POINT_LIGHTS * size_of::<PointLight>()
    + crate::scene::MAX_SPOT_LIGHTS * size_of::<SpotLight>();

/// −1 where `world_from_model` mirrors (its determinant is negative), else 1: a mirrored
/// object's tangent frame flips its handedness. The reference reads it too.
#[must_use]
pub fn mirror_sign(world_from_model: &DMat4) -> f32 {
    if DMat3::from_mat4(*world_from_model).determinant() < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The container instances of a sanitized scene, eye-relative, in the draw order `order`
/// (indices into `scene.objects`).
#[must_use]
pub fn container_instances(scene: &Scene, order: &[usize]) -> Vec<ContainerInstance> {
    let eye = scene.camera.basis_f64().eye;
    order
        .iter()
        .map(|&i| &scene.objects[i])
        .map(|o| {
            let world_from_model = o.world_from_model_f64();
            let rel_from_model = DMat4::from_translation(-eye) * world_from_model;
            let normal = DMat3::from_mat4(world_from_model).inverse().transpose();
            let [tile_u, tile_v] = o.shape.uv_scale();
            ContainerInstance {
                rel_from_model: rel_from_model.as_mat4().to_cols_array_2d(),
                normal_matrix: [
                    v4(normal.x_axis, tile_u),
                    v4(normal.y_axis, tile_v),
                    v4(normal.z_axis, mirror_sign(&world_from_model)),
                ],
            }
        })
        .collect()
}

/// The most of the frame's height a light cube may fill in the editor's viewport (a quarter:
/// the classic scene's nearest cube fills a fifth at its own camera, and stays as it is).
pub const NEAR_CUBE_SHARE: f64 = 0.25;

/// The light cube instances of a sanitized scene, eye-relative. `near_share`: a cube whose
/// height on screen would pass that share of the frame's is drawn smaller, so it fills
/// exactly that share (the editor's viewport: a light near the eye is not a wall); None:
/// every cube at the lecture's size (exports, tests).
#[must_use]
pub fn cube_instances(scene: &Scene, near_share: Option<f64>) -> Vec<CubeInstance> {
    let eye = scene.camera.basis_f64().eye;
    let tan_half = (f64::from(scene.camera.fov_deg).to_radians() / 2.0).tan();
    scene
        .light_cubes()
        .into_iter()
        .map(|(pos, color)| {
            let rel = DVec3::from(pos.map(f64::from)) - eye;
            let mut size = f64::from(LIGHT_CUBE_SCALE);
            if let Some(share) = near_share {
                // The frame's height at the cube's distance, times the share it may fill.
                size = size.min(rel.length() * 2.0 * tan_half * share);
            }
            let m = DMat4::from_scale_rotation_translation(
                DVec3::splat(size.max(1e-6)),
                glam::DQuat::IDENTITY,
                rel,
            );
            CubeInstance {
                rel_from_model: m.as_mat4().to_cols_array_2d(),
                color: [color[0], color[1], color[2], 1.0],
            }
        })
        .collect()
}

/// The vertices of a mesh.
#[must_use]
pub fn mesh_vertices(mesh: crate::scene::MeshKind) -> Vec<(Vertex, Tangent)> {
    crate::shapes::vertices(mesh)
        .into_iter()
        .map(|v| {
            let vertex = Vertex {
                position: v.position,
                normal: v.normal,
                uv: v.uv,
            };
            (vertex, v.tangent)
        })
        .collect()
}

/// A vertex's tangent frame (`VertexIn` location 10, in a buffer of its own: bound only to a
/// normal-mapped material's draws): the tangent and its handedness.
pub type Tangent = [f32; 4];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::shaders::compose::ShaderMode;

    #[test]
    fn only_a_cube_near_the_eye_is_drawn_smaller() {
        let mut scene = Scene::classic();
        let size = |c: &CubeInstance| c.rel_from_model[0][0];
        // The classic scene's cubes are the lecture's, shrinking or not.
        let lecture = cube_instances(&scene, None);
        assert_eq!(cube_instances(&scene, Some(NEAR_CUBE_SHARE)), lecture);
        assert!(lecture.iter().all(|c| size(c) == LIGHT_CUBE_SCALE));
        // A light 0.3 units ahead of the eye would fill 80% of the frame: a quarter now.
        scene.point_lights[0].position = [0.0, 0.0, 2.7];
        let near = cube_instances(&scene, Some(NEAR_CUBE_SHARE));
        let tan_half = (f64::from(scene.camera.fov_deg).to_radians() / 2.0).tan();
        let share = f64::from(size(&near[0])) / (0.3 * 2.0 * tan_half);
        assert!((share - NEAR_CUBE_SHARE).abs() < 1e-4, "{share}");
        assert_eq!(size(&cube_instances(&scene, None)[0]), LIGHT_CUBE_SCALE);
        assert_eq!(near[1..], lecture[1..]);
    }

    #[test]
    fn sizes_match_the_wgsl_layout() {
        assert_eq!(size_of::<Globals>(), 80);
        assert_eq!(size_of::<MaterialBlock>(), 64);
        assert_eq!(size_of::<DirLight>(), 64);
        assert_eq!(size_of::<PointLight>(), 80);
        assert_eq!(size_of::<SpotLight>(), 112);
        assert_eq!(size_of::<ContainerInstance>(), 112);
        const {
            assert!(
                MAX_LIGHTS_BYTES <= 16 * 1024,
                "fits the smallest uniform binding limit"
            );
        };
    }

    #[test]
    fn lights_buffer_follows_the_key() {
        let scene = Scene::classic();
        let key = ShaderKey::for_scene(&scene, ShaderMode::Specialized);
        assert_eq!(lights_bytes(&scene, &key).len(), 16 + 64 + 4 * 80 + 112);
        let general = ShaderKey::general();
        assert_eq!(lights_bytes(&scene, &general).len(), MAX_LIGHTS_BYTES);
    }
}
