//! The f64 CPU reference: the GPU shader's math in double precision, and whole frames.
//!
//! It exists to measure the renderer: every GPU frame can be compared with what the same
//! scene looks like when each fragment is shaded in f64 ([`shading`]), textures are sampled
//! the way the sampler does ([`sampling`]) and the boxes are ray-cast instead of rasterised
//! ([`frame`]). Data flows: `Scene` → [`Materials::load`] (the same texels the GPU gets) →
//! [`frame::render_frame`] → a [`ReferenceFrame`] of f64 pixels, hit ids and an edge mask.

pub mod compare;
pub mod frame;
pub mod sampling;
pub mod shading;
pub mod tonemap;

use std::path::Path;
use std::sync::Arc;

pub use frame::{
    FrameOptions, ReferenceFrame, Refine, RefinedFrame, render_frame, render_frame_refined_until,
    render_frame_until,
};
use sampling::{MapSampler, TextureSampler};

use crate::scene::{Map, Scene};
use crate::texels::{MipChain, TextureError, load_map};

/// One material's maps, ready to sample, and its specular exponent.
#[derive(Clone, Debug)]
pub struct MaterialMaps {
    /// The diffuse (and ambient) map.
    pub diffuse: MapSampler,
    /// The specular map.
    pub specular: MapSampler,
    /// The emission map; None when it is flat black (the GPU leaves emission out then).
    pub emission: Option<MapSampler>,
    /// The normal map (its texels read as stored), its strength and green's sign along B;
    /// None without one.
    pub normal: Option<(MapSampler, f64, f64)>,
    /// The Phong exponent.
    pub shininess: f64,
}

/// Every material of a scene, ready to sample: `list[m]` is `scene.materials[m]`.
#[derive(Clone, Debug)]
pub struct Materials {
    /// One per material, in the scene's order.
    pub list: Vec<MaterialMaps>,
}

impl Materials {
    /// Loads and mipmaps the scene's maps (each image once, however many materials use it),
    /// decoded the way its output mode reads them.
    pub fn load(scene: &Scene, preset_dir: Option<&Path>) -> Result<Self, TextureError> {
        let srgb = scene.render.output.is_srgb();
        let mut loaded: Vec<((Map, bool), MapSampler)> = Vec::new();
        let mut sampler = |map: &Map, srgb: bool| -> Result<MapSampler, TextureError> {
            if let Some((_, s)) = loaded.iter().find(|(m, _)| m.0 == *map && m.1 == srgb) {
                return Ok(s.clone());
            }
            let s = match (map, load_map(map, preset_dir)?) {
                (_, Some(image)) => MapSampler::Texture(Arc::new(TextureSampler::new(
                    &MipChain::build(image, srgb),
                ))),
                (Map::Flat(c), None) => MapSampler::Flat(glam::DVec3::from(c.map(f64::from))),
                (_, None) => MapSampler::Flat(glam::DVec3::ZERO),
            };
            loaded.push(((map.clone(), srgb), s.clone()));
            Ok(s)
        };
        let scene = scene.sanitized();
        let mut list = Vec::with_capacity(scene.materials.len());
        for m in &scene.materials {
            list.push(MaterialMaps {
                diffuse: sampler(&m.diffuse_map, srgb)?,
                specular: sampler(&m.specular_map, srgb)?,
                emission: if m.emission_map.is_black() {
                    None
                } else {
                    Some(sampler(&m.emission_map, srgb)?)
                },
                normal: if m.has_normal_map() {
                    Some((
                        sampler(&m.normal_map, false)?,
                        f64::from(m.normal_strength),
                        f64::from(crate::render::shaders::gpu_types::normal_y(
                            m.normal_convention,
                        )),
                    ))
                } else {
                    None
                },
                shininess: f64::from(m.shininess),
            });
        }
        Ok(Self { list })
    }

    /// Material `m` (the first for an index the scene lacks).
    ///
    /// # Panics
    /// Never for a list loaded from a scene: a sanitized scene has a material.
    #[must_use]
    pub fn get(&self, m: usize) -> &MaterialMaps {
        self.list.get(m).unwrap_or(&self.list[0])
    }
}

/// Loads the maps and renders the reference frame in one call.
pub fn render(
    scene: &Scene,
    preset_dir: Option<&Path>,
    options: FrameOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ReferenceFrame, TextureError> {
    let materials = Materials::load(scene, preset_dir)?;
    Ok(render_frame(scene, &materials, options, progress))
}

/// [`render`], stopped early (`Ok(None)`) once `stop` is set.
pub fn render_until(
    scene: &Scene,
    preset_dir: Option<&Path>,
    options: FrameOptions,
    progress: &(dyn Fn(usize) + Sync),
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Option<ReferenceFrame>, TextureError> {
    let materials = Materials::load(scene, preset_dir)?;
    Ok(render_frame_until(
        scene, &materials, options, progress, stop,
    ))
}
