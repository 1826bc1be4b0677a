//! The scene as plain data: the truth every other module reads, and the preset format.
//!
//! A [`Scene`] is what the user edits and what a `presets/*.ron` file holds (serialised with a
//! `version`, see [`preset`]). It knows nothing of wgpu or egui. Data flows one way: a preset
//! is loaded and [`validate`]d into a `Scene`; the renderer and the f64 reference read it; the
//! editor changes it through commands and saves it back.
//!
//! Units: world units for positions, degrees for angles, linear RGB for colours.

mod camera;
pub mod extremes;
mod light;
pub mod limits;
mod material;
mod migrate;
mod output;
pub mod preset;
mod sanitize;
mod shape;
pub mod validate;

pub use camera::{
    Camera, CameraBasis, FAR, FOV_DEG, MOUSE_SENSITIVITY, MOVE_SPEED, NEAR, PITCH_DEG, YAW_DEG,
    look_at,
};
pub use light::{
    Attenuation, DirectionalLight, INNER_CUTOFF_DEG, LightColors, OUTER_CUTOFF_DEG, PointLight,
    SpotLight,
};
pub use limits::{Bound, Limit};
pub use material::{
    BuiltinTexture, DEFAULT_MATERIAL_NAME, Map, MapSlot, Material, NORMAL_STRENGTH,
    NormalConvention, SHININESS,
};
pub use output::{EXPOSURE_EV, Output, OutputEncoding, ViewTransform, WHITE_POINT};
pub use shape::{
    DEFAULT_SEGMENTS, MAX_MESH_TRIANGLES, MeshKind, SEGMENTS, Shape, TILING, mesh_triangles,
};

use glam::{DMat4, DVec3, Mat4, Quat, Vec3};
use serde::{Deserialize, Serialize};

/// The preset format's version that this build writes.
pub const SCENE_VERSION: u32 = 4;
/// The most point lights a scene may hold (the shader's uniform array size).
pub const MAX_POINT_LIGHTS: usize = 128;
/// The most spotlights a scene may hold.
pub const MAX_SPOT_LIGHTS: usize = 32;
/// The most containers a scene may hold (they are drawn instanced).
pub const MAX_OBJECTS: usize = 4096;
/// The most materials a scene may hold (each is a bind group, and a pipeline where its maps'
/// kinds differ).
pub const MAX_MATERIALS: usize = 64;
/// The largest allowed absolute value of a coordinate, in world units. Keeps squared
/// distances far from f32 overflow.
pub const MAX_COORDINATE: f32 = 1.0e7;
/// Every coordinate (positions, direction components): within ±[`MAX_COORDINATE`].
pub const COORDINATE: Limit = Limit::closed(0.0, -MAX_COORDINATE, MAX_COORDINATE);
/// The largest allowed colour channel (a light's intensity).
pub const MAX_COLOR: f32 = 1.0e6;
/// Every colour channel: 0 to [`MAX_COLOR`]. The editor's ranges differ by use, below.
pub const COLOR: Limit = Limit::closed(0.0, 0.0, MAX_COLOR);
/// A light's colour: the editor's intensity slider goes to 100 (five decades on a log scale,
/// fine enough to drag; brighter values can come from a file and stay as they are).
pub const LIGHT_COLOR: Limit = COLOR.with_ui(0.0, 100.0);
/// A flat map's colour: the editor offers up to 100.
pub const FLAT_COLOR: Limit = COLOR.with_ui(0.0, 100.0);
/// The background: the editor offers 0 to 1.
pub const BACKGROUND: Limit = COLOR.with_ui(0.0, 1.0);
/// The largest allowed attenuation term.
pub const MAX_ATTENUATION_TERM: f32 = 1.0e9;
/// Each attenuation term (Kc, Kl, Kq): 0 to [`MAX_ATTENUATION_TERM`], not all three 0.
pub const ATTENUATION_TERM: Limit =
    Limit::closed(0.0, 0.0, MAX_ATTENUATION_TERM).with_ui(0.0, 1.0e6);
/// The smallest allowed |scale| of a container axis (0 would flatten it).
pub const MIN_SCALE: f32 = 1.0e-6;
/// The sample counts a multisampled frame may ask for (the adapter may offer fewer).
pub const MSAA_COUNTS: [u32; 4] = [1, 2, 4, 8];
/// The most samples per pixel a multisampled frame may ask for.
pub const MAX_MSAA: u32 = MSAA_COUNTS[3];

/// A whole scene: camera, material, lights, containers and render options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// The preset format version; see [`SCENE_VERSION`]. Default the current one.
    pub version: u32,
    /// Free text shown in the editor; left out of the file when empty.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The viewer.
    pub camera: Camera,
    /// The surfaces objects name, 1 to [`MAX_MATERIALS`], names unique (version 4; an older
    /// file's one material is the list's one, named [`DEFAULT_MATERIAL_NAME`]).
    pub materials: Vec<Material>,
    /// The sun, if the scene has one; left out of the file when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub directional_light: Option<DirectionalLight>,
    /// Point lights, 0 to [`MAX_POINT_LIGHTS`]; left out of the file when empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub point_lights: Vec<PointLight>,
    /// Spotlights, 0 to [`MAX_SPOT_LIGHTS`]; left out of the file when empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub spot_lights: Vec<SpotLight>,
    /// The objects (containers, planes, spheres), 0 to [`MAX_OBJECTS`].
    pub objects: Vec<Object>,
    /// Clear colour behind everything, each channel in [`BACKGROUND`]. Default 0.1 grey. Like
    /// every colour it is linear: the classic output writes it as it is (0.1 is byte 26),
    /// gamma-correct output encodes it to sRGB (0.1 is byte 89).
    pub background: [f32; 3],
    /// How the frame is shaded and written.
    pub render: RenderOptions,
}

/// One object: a shape placed by model = translate(position) · rotate(axis, angle) · scale.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Object {
    /// What it is (version 3; a file of an older version holds only boxes). Default the
    /// container box, left out of the file.
    #[serde(skip_serializing_if = "Shape::is_box")]
    pub shape: Shape,
    /// Centre in world units. Default the origin.
    pub position: [f32; 3],
    /// Rotation axis, any non-zero length (normalised on use). Default (1, 0.3, 0.5).
    pub rotation_axis: [f32; 3],
    /// Rotation about the axis in degrees, counter-clockwise looking down the axis. Default 0.
    pub rotation_deg: f32,
    /// Scale per axis of the unit cube (±0.5) the shape fills, each non-zero. Default 1.
    pub scale: [f32; 3],
    /// The name of its material in [`Scene::materials`]; empty (the default, left out of the
    /// file) is the scene's first material.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub material: String,
}

impl Default for Object {
    fn default() -> Self {
        Self {
            shape: Shape::Box,
            position: [0.0; 3],
            rotation_axis: [1.0, 0.3, 0.5],
            rotation_deg: 0.0,
            scale: [1.0; 3],
            material: String::new(),
        }
    }
}

/// The reflection model of the specular term.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShadingModel {
    /// max(V·R, 0)^shininess with R = reflect(−L, N): the lecture's model.
    #[default]
    Phong,
    /// max(N·H, 0)^shininess with H = normalize(L + V).
    BlinnPhong,
}

/// Whether the specular term is gated by the surface facing the light.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SpecularGate {
    /// The classic shader: specular regardless of N·L (grazing back faces can glint).
    #[default]
    Classic,
    /// Specular only where N·L > 0.
    FacingLight,
}

/// Which part of the shading is shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DebugView {
    /// The whole result.
    #[default]
    Full,
    /// Only the ambient terms (attenuated and spot-weighted like the rest).
    Ambient,
    /// Only the diffuse terms.
    Diffuse,
    /// Only the specular terms.
    Specular,
    /// Σ F_att over point and spot lights in false colour (log scale, 0.1 blue to 10 red).
    Attenuation,
    /// The largest soft-edge intensity of any spotlight, as grey.
    SpotIntensity,
    /// The world-space normal mapped to colour (N · 0.5 + 0.5).
    Normals,
}

impl DebugView {
    /// Every view, for pickers.
    pub const ALL: [Self; 7] = [
        Self::Full,
        Self::Ambient,
        Self::Diffuse,
        Self::Specular,
        Self::Attenuation,
        Self::SpotIntensity,
        Self::Normals,
    ];

    /// A label for the editor.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Full => "Full",
            Self::Ambient => "Ambient only",
            Self::Diffuse => "Diffuse only",
            Self::Specular => "Specular only",
            Self::Attenuation => "Attenuation (false colour)",
            Self::SpotIntensity => "Spot intensity",
            Self::Normals => "Normals",
        }
    }
}

/// Options of how the scene is shaded and written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderOptions {
    /// Phong or Blinn-Phong. Default Phong.
    pub shading: ShadingModel,
    /// Classic or gated specular. Default classic.
    pub specular_gate: SpecularGate,
    /// The encoding, exposure and view transform. Default classic, 0 EV, Clamp.
    pub output: Output,
    /// Samples per pixel, one of [`MSAA_COUNTS`] (the adapter may offer fewer: then the
    /// largest it offers below this). Default 4.
    pub msaa: u32,
    /// Which term is shown. Default the full result.
    pub debug_view: DebugView,
    /// Draw each enabled light's small cube, tinted by its diffuse colour. Default true.
    pub show_light_cubes: bool,
    /// Light culling by reach, in 8-bit steps: a light is left out of a container where its
    /// largest possible contribution there (colours × F_att at the container's nearest point ×
    /// the maps' brightest texel) stays below this. 0 turns culling off; outside a spotlight's
    /// outer cone nothing is ever lost. Default and range: [`LIGHT_CULL_STEPS`]; left out of
    /// the file at its default. The f64 reference never culls.
    #[serde(skip_serializing_if = "is_default_cull")]
    pub light_cull_steps: f32,
}

/// Light culling's threshold in 8-bit steps (half a step by default: a culled light changes no
/// pixel by more than one step unless several culled lights meet there).
pub const LIGHT_CULL_STEPS: Limit = Limit::closed(0.5, 0.0, 8.0).with_ui(0.0, 4.0);

#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if passes a reference"
)]
fn is_default_cull(steps: &f32) -> bool {
    *steps == LIGHT_CULL_STEPS.default
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            shading: ShadingModel::Phong,
            specular_gate: SpecularGate::Classic,
            output: Output::default(),
            msaa: 4,
            debug_view: DebugView::Full,
            show_light_cubes: true,
            light_cull_steps: LIGHT_CULL_STEPS.default,
        }
    }
}

/// The positions of the classic scene's ten containers.
pub const CLASSIC_CONTAINER_POSITIONS: [[f32; 3]; 10] = [
    [0.0, 0.0, 0.0],
    [2.0, 5.0, -15.0],
    [-1.5, -2.2, -2.5],
    [-3.8, -2.0, -12.3],
    [2.4, -0.4, -3.5],
    [-1.7, 3.0, -7.5],
    [1.3, -2.0, -2.5],
    [1.5, 2.0, -2.5],
    [1.5, 0.2, -1.5],
    [-1.3, 1.0, -1.5],
];

/// The positions of the classic scene's four point lights.
pub const CLASSIC_POINT_LIGHT_POSITIONS: [[f32; 3]; 4] = [
    [0.7, 0.2, 2.0],
    [2.3, -3.3, -4.0],
    [-4.0, 2.0, -12.0],
    [0.0, 0.0, -3.0],
];

/// The edge length of a light's marker cube.
pub const LIGHT_CUBE_SCALE: f32 = 0.2;

impl Default for Scene {
    fn default() -> Self {
        Self {
            version: SCENE_VERSION,
            description: String::new(),
            camera: Camera::default(),
            materials: vec![Material::default()],
            directional_light: None,
            point_lights: Vec::new(),
            spot_lights: Vec::new(),
            objects: Vec::new(),
            background: [0.1; 3],
            render: RenderOptions::default(),
        }
    }
}

impl Scene {
    /// The classic "multiple lights" scene of the lecture (LearnOpenGL's "Multiple lights"
    /// chapter: ten containers, a sun, four point lights and a flashlight), in code.
    /// `presets/learnopengl.ron` holds the same values (a test keeps them equal).
    #[must_use]
    pub fn classic() -> Self {
        let objects = CLASSIC_CONTAINER_POSITIONS
            .iter()
            .enumerate()
            .map(|(i, &position)| Object {
                position,
                rotation_deg: 20.0 * i as f32,
                ..Object::default()
            })
            .collect();
        let point_lights = CLASSIC_POINT_LIGHT_POSITIONS
            .iter()
            .enumerate()
            .map(|(i, &position)| PointLight {
                name: format!("Point light {i}"),
                position,
                ..PointLight::default()
            })
            .collect();
        Self {
            description: "The classic multiple-lights container scene: a sun, four point \
                          lights and a flashlight."
                .to_owned(),
            directional_light: Some(DirectionalLight::default()),
            point_lights,
            spot_lights: vec![SpotLight {
                attach_to_camera: true,
                ..SpotLight::default()
            }],
            objects,
            ..Self::default()
        }
    }

    /// The index in [`Self::materials`] of the material named `name`: the first for an empty
    /// name or one the scene lacks (validation refuses that; sanitizing keeps it drawable).
    #[must_use]
    pub fn material_index(&self, name: &str) -> usize {
        if name.is_empty() {
            return 0;
        }
        self.materials
            .iter()
            .position(|m| m.name == name)
            .unwrap_or(0)
    }

    /// Each object's material index (see [`Self::material_index`]), in object order.
    #[must_use]
    pub fn object_materials(&self) -> Vec<usize> {
        let by_name: std::collections::HashMap<&str, usize> = self
            .materials
            .iter()
            .enumerate()
            .rev()
            .map(|(i, m)| (m.name.as_str(), i))
            .collect();
        self.objects
            .iter()
            .map(|o| by_name.get(o.material.as_str()).copied().unwrap_or(0))
            .collect()
    }

    /// The material of object `i` (the first material when there is no such object; the
    /// default one in a scene without materials, which validation refuses).
    #[must_use]
    pub fn material_of(&self, i: usize) -> &Material {
        static DEFAULT: std::sync::LazyLock<Material> = std::sync::LazyLock::new(Material::default);
        let name = self.objects.get(i).map_or("", |o| o.material.as_str());
        self.materials
            .get(self.material_index(name))
            .unwrap_or(&DEFAULT)
    }

    /// How many objects use material `m`.
    #[must_use]
    pub fn material_users(&self, m: usize) -> usize {
        self.object_materials().iter().filter(|&&k| k == m).count()
    }

    /// Every material's maps.
    pub fn maps(&self) -> impl Iterator<Item = &Map> {
        self.materials.iter().flat_map(Material::maps)
    }

    /// Every material's maps, to change.
    pub fn maps_mut(&mut self) -> impl Iterator<Item = &mut Map> {
        self.materials.iter_mut().flat_map(Material::maps_mut)
    }

    /// Where a spotlight is and where it points, resolving "attached to the camera", in f64.
    /// Keep in sync with the renderer's `to_gpu` (which calls this).
    #[must_use]
    pub fn spot_pose_f64(&self, spot: &SpotLight) -> (DVec3, DVec3) {
        if spot.attach_to_camera {
            let basis = self.camera.basis_f64();
            (basis.eye, basis.front)
        } else {
            (
                DVec3::from(spot.position.map(f64::from)),
                DVec3::from(spot.direction.map(f64::from)),
            )
        }
    }

    /// The enabled point lights.
    pub fn active_point_lights(&self) -> impl Iterator<Item = &PointLight> {
        self.point_lights.iter().filter(|l| l.enabled)
    }

    /// The enabled spotlights.
    pub fn active_spot_lights(&self) -> impl Iterator<Item = &SpotLight> {
        self.spot_lights.iter().filter(|l| l.enabled)
    }

    /// The enabled directional light, if any.
    #[must_use]
    pub fn active_directional_light(&self) -> Option<&DirectionalLight> {
        self.directional_light.as_ref().filter(|l| l.enabled)
    }

    /// The marker cubes to draw: (centre, flat colour) for every enabled point light and every
    /// enabled spotlight not attached to the camera, when the option is on.
    #[must_use]
    pub fn light_cubes(&self) -> Vec<([f32; 3], [f32; 3])> {
        if !self.render.show_light_cubes {
            return Vec::new();
        }
        let points = self
            .active_point_lights()
            .map(|l| (l.position, light_cube_color(l.colors.diffuse)));
        let spots = self
            .active_spot_lights()
            .filter(|l| !l.attach_to_camera)
            .map(|l| (l.position, light_cube_color(l.colors.diffuse)));
        points.chain(spots).collect()
    }
}

/// The flat colour of a light's marker cube: its diffuse colour scaled so the brightest
/// channel is 1 (a grey light gives the classic white cube); a black light gives black.
#[must_use]
pub fn light_cube_color(diffuse: [f32; 3]) -> [f32; 3] {
    let max = diffuse.iter().copied().fold(0.0_f32, f32::max);
    if max > 1.0e-6 {
        diffuse.map(|c| (c / max).clamp(0.0, 1.0))
    } else {
        [0.0; 3]
    }
}

impl Object {
    /// `world_from_model` in f32, for the GPU.
    #[must_use]
    pub fn world_from_model(&self) -> Mat4 {
        let axis = normalize_or(Vec3::from(self.rotation_axis), Vec3::Y);
        Mat4::from_scale_rotation_translation(
            Vec3::from(self.scale),
            Quat::from_axis_angle(axis, self.rotation_deg.to_radians()),
            Vec3::from(self.position),
        )
    }

    /// The rotation, in f64 (a zero axis turns about +Y, as drawn).
    #[must_use]
    pub fn rotation_f64(&self) -> glam::DQuat {
        let axis = DVec3::from(self.rotation_axis.map(f64::from));
        let axis = if axis.length_squared() > 0.0 {
            axis.normalize()
        } else {
            DVec3::Y
        };
        glam::DQuat::from_axis_angle(axis, f64::from(self.rotation_deg).to_radians())
    }

    /// Sets the rotation to `q` as an axis and an angle in degrees (none: the axis kept).
    pub fn set_rotation(&mut self, q: glam::DQuat) {
        let (axis, angle) = q.normalize().to_axis_angle();
        let deg = angle.to_degrees();
        if deg.abs() < 1e-9 || !axis.is_finite() {
            self.rotation_deg = 0.0;
        } else {
            self.rotation_axis = axis.as_vec3().to_array();
            self.rotation_deg = deg as f32;
        }
    }

    /// `world_from_model` in f64, for the reference.
    #[must_use]
    pub fn world_from_model_f64(&self) -> DMat4 {
        DMat4::from_scale_rotation_translation(
            DVec3::from(self.scale.map(f64::from)),
            self.rotation_f64(),
            DVec3::from(self.position.map(f64::from)),
        )
    }
}

/// `v` normalised, or `fallback` when `v` has no usable length.
fn normalize_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let len2 = v.length_squared();
    if len2 > 1.0e-30 && len2.is_finite() {
        v / len2.sqrt()
    } else {
        fallback
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classic_scene_has_the_reference_numbers() {
        let s = Scene::classic();
        assert_eq!(s.objects.len(), 10);
        assert_eq!(s.objects[3].position, [-3.8, -2.0, -12.3]);
        assert_eq!(s.objects[3].rotation_deg, 60.0);
        assert_eq!(s.point_lights.len(), 4);
        assert_eq!(s.point_lights[2].position, [-4.0, 2.0, -12.0]);
        assert_eq!(
            s.point_lights[0].attenuation,
            Attenuation::new(1.0, 0.09, 0.032)
        );
        let sun = s
            .directional_light
            .as_ref()
            .expect("classic scene has a sun");
        assert_eq!(sun.direction, [-0.2, -1.0, -0.3]);
        assert_eq!(sun.colors, LightColors::grey(0.05, 0.4, 0.5));
        let spot = &s.spot_lights[0];
        assert!(spot.attach_to_camera);
        assert_eq!((spot.inner_cutoff_deg, spot.outer_cutoff_deg), (12.5, 15.0));
        assert_eq!(spot.colors, LightColors::grey(0.0, 1.0, 1.0));
        assert_eq!(s.background, [0.1; 3]);
        assert_eq!(s.materials[0].shininess, 32.0);
    }

    #[test]
    fn light_cube_colour_keeps_hue_and_classic_white() {
        assert_eq!(light_cube_color([0.8; 3]), [1.0; 3]);
        assert_eq!(light_cube_color([0.5, 0.25, 0.0]), [1.0, 0.5, 0.0]);
        assert_eq!(light_cube_color([0.0; 3]), [0.0; 3]);
    }

    #[test]
    fn f32_and_f64_model_matrices_agree() {
        let o = Object {
            position: [1.0, -2.0, 3.0],
            rotation_deg: 140.0,
            scale: [1.0, 2.0, 0.5],
            ..Object::default()
        };
        let a = o.world_from_model();
        let b = o.world_from_model_f64().as_mat4();
        assert!(a.abs_diff_eq(b, 1e-5));
    }
}
