//! A material: a name, diffuse, specular and emission maps and shininess. A scene holds a
//! list of them and each object names one (`Object::material`); objects may share one.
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

/// The textures the program carries inside its binary (see `assets/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BuiltinTexture {
    /// A wooden container with a steel frame, 512×512.
    ContainerDiffuse,
    /// Its specular map: black wood, grey-to-white worn steel, 500×500.
    ContainerSpecular,
    /// A green "circuit" emission map for the glowing-container exercise, 512×512.
    ContainerEmission,
}

impl BuiltinTexture {
    /// Every built-in texture, for pickers.
    pub const ALL: [Self; 3] = [
        Self::ContainerDiffuse,
        Self::ContainerSpecular,
        Self::ContainerEmission,
    ];

    /// A label for the editor.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::ContainerDiffuse => "Container (diffuse)",
            Self::ContainerSpecular => "Container (specular)",
            Self::ContainerEmission => "Container (emission)",
        }
    }

    /// The path of its PNG inside the repository (and inside the binary's embedded assets).
    #[must_use]
    pub const fn asset_path(self) -> &'static str {
        match self {
            Self::ContainerDiffuse => "assets/container_diffuse.png",
            Self::ContainerSpecular => "assets/container_specular.png",
            Self::ContainerEmission => "assets/container_emission.png",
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

/// One of the material's three maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapSlot {
    /// [`Material::diffuse_map`].
    Diffuse,
    /// [`Material::specular_map`].
    Specular,
    /// [`Material::emission_map`].
    Emission,
}

impl MapSlot {
    /// The three, in the panel's order.
    pub const ALL: [Self; 3] = [Self::Diffuse, Self::Specular, Self::Emission];

    /// "Diffuse map", for messages and headings.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Diffuse => "Diffuse map",
            Self::Specular => "Specular map",
            Self::Emission => "Emission map",
        }
    }

    /// "Diffuse", for compact labels.
    #[must_use]
    pub const fn short(self) -> &'static str {
        match self {
            Self::Diffuse => "Diffuse",
            Self::Specular => "Specular",
            Self::Emission => "Emission",
        }
    }

    /// The map in `material`.
    #[must_use]
    pub const fn get(self, material: &Material) -> &Map {
        match self {
            Self::Diffuse => &material.diffuse_map,
            Self::Specular => &material.specular_map,
            Self::Emission => &material.emission_map,
        }
    }

    /// The map in `material`, to change.
    pub const fn get_mut(self, material: &mut Material) -> &mut Map {
        match self {
            Self::Diffuse => &mut material.diffuse_map,
            Self::Specular => &mut material.specular_map,
            Self::Emission => &mut material.emission_map,
        }
    }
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
}

impl Material {
    /// Its three maps, in [`MapSlot::ALL`]'s order.
    #[must_use]
    pub fn maps(&self) -> [&Map; 3] {
        [&self.diffuse_map, &self.specular_map, &self.emission_map]
    }

    /// Its three maps, to change.
    pub fn maps_mut(&mut self) -> [&mut Map; 3] {
        [
            &mut self.diffuse_map,
            &mut self.specular_map,
            &mut self.emission_map,
        ]
    }

    /// Whether it looks the same as `other` (all but the name).
    #[must_use]
    pub fn same_surface(&self, other: &Self) -> bool {
        self.diffuse_map == other.diffuse_map
            && self.specular_map == other.specular_map
            && self.emission_map == other.emission_map
            && self.shininess.to_bits() == other.shininess.to_bits()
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
        }
    }
}
