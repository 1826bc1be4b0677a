//! A material: a name, diffuse, specular, emission and normal maps and shininess. A scene
//! holds a list of them and each object names one (`Object::material`); objects may share one.
//!
//! A map is either an image (a built-in one or a file whose path is stored relative to the
//! preset) or a flat colour. A flat map is a uniform, not a texture: the renderer's
//! specialisation leaves the texture binding and its sampling out of the shader.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::limits::Limit;

/// The Phong exponent: 1 to 4096 (below 1 the highlight inverts; 0 makes pow(0, 0)). The
/// renderers still draw 0, through their guards.
pub const SHININESS: Limit = Limit::closed(32.0, 1.0, 4096.0).with_clamp(0.0, 4096.0);

/// How far a normal map tilts the surface: its texel's tangent-plane part (x, y) is scaled by
/// it (0: the surface's own normal, 1: the map as drawn). Unitless; the renderers draw up to 16.
pub const NORMAL_STRENGTH: Limit = Limit::closed(1.0, 0.0, 4.0).with_clamp(0.0, 16.0);

/// Which way a normal map's green channel points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NormalConvention {
    /// Green points up the image (towards its first row): Blender, glTF, Substance's
    /// "OpenGL". The default.
    #[default]
    OpenGl,
    /// Green points down the image: Unreal, 3ds Max, Substance's "DirectX".
    DirectX,
}

impl NormalConvention {
    /// Both, for pickers.
    pub const ALL: [Self; 2] = [Self::OpenGl, Self::DirectX];

    /// A label for the editor.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::OpenGl => "OpenGL (green up)",
            Self::DirectX => "DirectX (green down)",
        }
    }
}

/// The textures the program carries inside its binary (see `assets/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BuiltinTexture {
    /// A wooden container with a steel frame, 512×512.
    ContainerDiffuse,
    /// Its specular map: black wood, grey-to-white worn steel, 500×500.
    ContainerSpecular,
    /// A green "circuit" emission map for the glowing-container exercise, 512×512.
    ContainerEmission,
    /// A red brick wall in running bond, tiling, 512×512.
    BrickColor,
    /// Its normal map (OpenGL convention): bevelled bricks standing out of the mortar.
    BrickNormal,
}

impl BuiltinTexture {
    /// Every built-in texture, for pickers.
    pub const ALL: [Self; 5] = [
        Self::ContainerDiffuse,
        Self::ContainerSpecular,
        Self::ContainerEmission,
        Self::BrickColor,
        Self::BrickNormal,
    ];

    /// Whether it is a normal map (offered for the normal slot, not the colour slots).
    #[must_use]
    pub const fn is_normal_map(self) -> bool {
        matches!(self, Self::BrickNormal)
    }

    /// A label for the editor.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::ContainerDiffuse => "Container (diffuse)",
            Self::ContainerSpecular => "Container (specular)",
            Self::ContainerEmission => "Container (emission)",
            Self::BrickColor => "Brick wall (colour)",
            Self::BrickNormal => "Brick wall (normal)",
        }
    }

    /// The path of its PNG inside the repository (and inside the binary's embedded assets).
    #[must_use]
    pub const fn asset_path(self) -> &'static str {
        match self {
            Self::ContainerDiffuse => "assets/container_diffuse.png",
            Self::ContainerSpecular => "assets/container_specular.png",
            Self::ContainerEmission => "assets/container_emission.png",
            Self::BrickColor => "assets/brick_color.png",
            Self::BrickNormal => "assets/brick_normal.png",
        }
    }
}

/// Where a material map's texels come from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Map {
    /// A texture embedded in the program.
    Builtin(BuiltinTexture),
    /// An image file (PNG or JPEG); a relative path is relative to the preset file's folder.
    File(PathBuf),
    /// One linear RGB colour everywhere, each channel >= 0; no texture is bound or sampled.
    Flat([f32; 3]),
}

impl Map {
    /// True when the map is a texture that the shader must sample.
    #[must_use]
    pub const fn is_texture(&self) -> bool {
        !matches!(self, Self::Flat(_))
    }

    /// True for a flat black map: the term it scales vanishes.
    #[must_use]
    pub fn is_black(&self) -> bool {
        matches!(self, Self::Flat(c) if c.iter().all(|&x| x == 0.0))
    }
}

/// One of the material's four maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapSlot {
    /// [`Material::diffuse_map`].
    Diffuse,
    /// [`Material::specular_map`].
    Specular,
    /// [`Material::emission_map`].
    Emission,
    /// [`Material::normal_map`].
    Normal,
}

impl MapSlot {
    /// The four, in the panel's order.
    pub const ALL: [Self; 4] = [Self::Diffuse, Self::Specular, Self::Emission, Self::Normal];

    /// Whether its texels are colours (decoded from sRGB in gamma-correct output); a normal
    /// map's are directions, always read as stored.
    #[must_use]
    pub const fn is_color(self) -> bool {
        !matches!(self, Self::Normal)
    }

    /// "Diffuse map", for messages and headings.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Diffuse => "Diffuse map",
            Self::Specular => "Specular map",
            Self::Emission => "Emission map",
            Self::Normal => "Normal map",
        }
    }

    /// Its field in a preset file: "diffuse_map".
    #[must_use]
    pub const fn field(self) -> &'static str {
        match self {
            Self::Diffuse => "diffuse_map",
            Self::Specular => "specular_map",
            Self::Emission => "emission_map",
            Self::Normal => "normal_map",
        }
    }

    /// "Diffuse", for compact labels.
    #[must_use]
    pub const fn short(self) -> &'static str {
        match self {
            Self::Diffuse => "Diffuse",
            Self::Specular => "Specular",
            Self::Emission => "Emission",
            Self::Normal => "Normal",
        }
    }

    /// The map in `material`.
    #[must_use]
    pub const fn get(self, material: &Material) -> &Map {
        match self {
            Self::Diffuse => &material.diffuse_map,
            Self::Specular => &material.specular_map,
            Self::Emission => &material.emission_map,
            Self::Normal => &material.normal_map,
        }
    }

    /// The map in `material`, to change.
    pub const fn get_mut(self, material: &mut Material) -> &mut Map {
        match self {
            Self::Diffuse => &mut material.diffuse_map,
            Self::Specular => &mut material.specular_map,
            Self::Emission => &mut material.emission_map,
            Self::Normal => &mut material.normal_map,
        }
    }
}

#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if passes a reference"
)]
fn is_default_strength(s: &f32) -> bool {
    s.to_bits() == NORMAL_STRENGTH.default.to_bits()
}

#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if passes a reference"
)]
fn is_default_convention(c: &NormalConvention) -> bool {
    *c == NormalConvention::OpenGl
}

/// The name of the default material (the lecture's container).
pub const DEFAULT_MATERIAL_NAME: &str = "container";

/// A surface that objects name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// What objects call it: unique within the scene, not empty. Default "container" (a file
    /// of version 3 or older has one material, read under this name).
    pub name: String,
    /// Albedo for the ambient and diffuse terms. Default the built-in container image.
    pub diffuse_map: Map,
    /// Strength (and tint) of the specular highlight. Default the built-in specular map.
    pub specular_map: Map,
    /// Light the surface gives off by itself, added unlit. Default flat black (no emission:
    /// its code is left out).
    pub emission_map: Map,
    /// Phong exponent: higher is a smaller, sharper highlight. Unitless; default and range:
    /// [`SHININESS`].
    pub shininess: f32,
    /// A tangent-space normal map (an image; its texels are read as stored, never decoded
    /// from sRGB), or flat black: none, the default (no tangent frames are computed then).
    /// Left out of a file when none, as are its strength and convention when default.
    #[serde(skip_serializing_if = "Map::is_black")]
    pub normal_map: Map,
    /// How far the normal map tilts the normal; default and range: [`NORMAL_STRENGTH`].
    #[serde(skip_serializing_if = "is_default_strength")]
    pub normal_strength: f32,
    /// Which way the normal map's green channel points. Default OpenGL (up the image).
    #[serde(skip_serializing_if = "is_default_convention")]
    pub normal_convention: NormalConvention,
}

impl Material {
    /// Its four maps, in [`MapSlot::ALL`]'s order.
    #[must_use]
    pub fn maps(&self) -> [&Map; 4] {
        [
            &self.diffuse_map,
            &self.specular_map,
            &self.emission_map,
            &self.normal_map,
        ]
    }

    /// Its four maps, to change.
    pub fn maps_mut(&mut self) -> [&mut Map; 4] {
        [
            &mut self.diffuse_map,
            &mut self.specular_map,
            &mut self.emission_map,
            &mut self.normal_map,
        ]
    }

    /// Whether it has a normal map: its draws compute tangent frames and sample it.
    #[must_use]
    pub const fn has_normal_map(&self) -> bool {
        self.normal_map.is_texture()
    }

    /// Whether it looks the same as `other` (all but the name).
    #[must_use]
    pub fn same_surface(&self, other: &Self) -> bool {
        self.diffuse_map == other.diffuse_map
            && self.specular_map == other.specular_map
            && self.emission_map == other.emission_map
            && self.shininess.to_bits() == other.shininess.to_bits()
            && self.normal_map == other.normal_map
            && self.normal_strength.to_bits() == other.normal_strength.to_bits()
            && self.normal_convention == other.normal_convention
    }
}

impl Default for Material {
    fn default() -> Self {
        Self {
            name: DEFAULT_MATERIAL_NAME.to_owned(),
            diffuse_map: Map::Builtin(BuiltinTexture::ContainerDiffuse),
            specular_map: Map::Builtin(BuiltinTexture::ContainerSpecular),
            emission_map: Map::Flat([0.0; 3]),
            shininess: SHININESS.default,
            normal_map: Map::Flat([0.0; 3]),
            normal_strength: NORMAL_STRENGTH.default,
            normal_convention: NormalConvention::OpenGl,
        }
    }
}
