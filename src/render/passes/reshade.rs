//! Re-shading only what changed: while one light is edited and nothing else moves, the other
//! lights' sum is kept and only the edited light is shaded again.
//!
//! A frame is a sum of per-light terms (plus emission), clamped. When a frame's scene differs
//! from the last one in a single light L, the renderer draws once the scene without L (the
//! *base*, an image of the drawn target's format and samples, with its depth), and
//! from then on, as long as only L changes, each frame is: the base copied into the target,
//! L alone drawn onto the base's depth (greater or equal, so exactly the visible samples)
//! and added by the blender (which saturates as the clamp does), the light cubes on top back to
//! front, resolved as a full frame is. lavapipe converts float targets in software, so 8-bit
//! is also the fast choice. The base is rounded to 8 bits before L is added: a re-shaded frame
//! is within one step of a full one (tests hold it so on every preset, for both kinds of
//! light; at MSAA 4, a few edge pixels two steps, each sample rounding before the resolve).
//! Debug views, other shader modes and probes, and edits of the sun take the full path.

use eframe::egui_wgpu::wgpu;

use crate::scene::{Map, Scene};

/// Which light is edited.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EditedLight {
    /// A point light by index.
    Point(usize),
    /// A spotlight by index.
    Spot(usize),
}

/// What a cached base was drawn for.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BaseKey {
    /// The sanitized scene with the edited light disabled.
    pub(crate) scene: Scene,
    pub(crate) light: EditedLight,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) samples: u32,
    pub(crate) format: wgpu::TextureFormat,
}

/// The base and its depth.
pub(crate) struct Cache {
    pub(crate) key: BaseKey,
    pub(crate) base: wgpu::Texture,
    pub(crate) depth: wgpu::TextureView,
}

/// The re-shading state of one renderer.
#[derive(Default)]
pub struct Reshade {
    pub(crate) cache: Option<Cache>,
    /// The last frame's sanitized scene and target size (to see what a new frame changed).
    pub(crate) last: Option<(Scene, u32, u32, u32)>,
    /// How many frames took the re-shading path (for tests and the overlay).
    pub reshaded_frames: u64,
    /// How many bases were drawn (once per edited light while nothing else changes).
    pub bases_drawn: u64,
}

impl Reshade {
    /// Forgets the base and the last frame: the next frame is drawn in full (after a texture
    /// or the shader changed, which no scene comparison can see).
    pub(crate) fn forget(&mut self) {
        self.cache = None;
        self.last = None;
    }
}

impl std::fmt::Debug for Reshade {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Reshade")
            .field("cached", &self.cache.as_ref().map(|c| c.key.light))
            .field("reshaded_frames", &self.reshaded_frames)
            .finish_non_exhaustive()
    }
}

/// `scene` with `light` taken out: in its place a disabled default light, so two scenes that
/// differ only in that light compare equal.
pub(crate) fn without(scene: &Scene, light: EditedLight) -> Scene {
    let mut s = scene.clone();
    match light {
        EditedLight::Point(i) => {
            s.point_lights[i] = crate::scene::PointLight {
                enabled: false,
                ..crate::scene::PointLight::default()
            };
        }
        EditedLight::Spot(i) => {
            s.spot_lights[i] = crate::scene::SpotLight {
                enabled: false,
                ..crate::scene::SpotLight::default()
            };
        }
    }
    s
}

/// The one light `after` changed from `before`, if everything else is equal.
pub(crate) fn single_light_edit(before: &Scene, after: &Scene) -> Option<EditedLight> {
    if before.point_lights.len() != after.point_lights.len()
        || before.spot_lights.len() != after.spot_lights.len()
    {
        return None;
    }
    let points = (0..after.point_lights.len())
        .filter(|&i| before.point_lights[i] != after.point_lights[i])
        .map(EditedLight::Point);
    let spots = (0..after.spot_lights.len())
        .filter(|&i| before.spot_lights[i] != after.spot_lights[i])
        .map(EditedLight::Spot);
    let mut changed = points.chain(spots);
    let light = changed.next()?;
    if changed.next().is_some() {
        return None;
    }
    (without(before, light) == without(after, light)).then_some(light)
}

/// The scene of `light` alone: no sun, no emission, every other light off, nothing culled by
/// reach (a re-shaded frame culls nothing, so it stays within half a step of the unculled
/// frame, as a full frame does, and so within one step of the full frame).
pub(crate) fn alone(scene: &Scene, light: EditedLight) -> Scene {
    let mut s = scene.clone();
    s.directional_light = None;
    for m in &mut s.materials {
        m.emission_map = Map::Flat([0.0; 3]);
    }
    s.render.light_cull_steps = 0.0;
    for (i, l) in s.point_lights.iter_mut().enumerate() {
        l.enabled &= light == EditedLight::Point(i);
    }
    for (i, l) in s.spot_lights.iter_mut().enumerate() {
        l.enabled &= light == EditedLight::Spot(i);
    }
    s
}

pub(crate) fn texture(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    view_formats: &[wgpu::TextureFormat],
    key: &BaseKey,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: key.width,
            height: key.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: key.samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_changed_light_is_an_edit_and_anything_else_is_not() {
        let a = Scene::classic();
        let mut b = a.clone();
        b.point_lights[2].colors.diffuse = [2.0; 3];
        assert_eq!(single_light_edit(&a, &b), Some(EditedLight::Point(2)));
        b.spot_lights[0].inner_cutoff_deg = 10.0;
        assert_eq!(single_light_edit(&a, &b), None, "two lights");
        let mut c = a.clone();
        c.spot_lights[0].enabled = false;
        assert_eq!(single_light_edit(&a, &c), Some(EditedLight::Spot(0)));
        let mut d = a.clone();
        d.camera.yaw_deg += 1.0;
        assert_eq!(single_light_edit(&a, &d), None, "the camera moved");
        let mut e = a.clone();
        e.point_lights.pop();
        assert_eq!(single_light_edit(&a, &e), None, "a light removed");
        assert_eq!(single_light_edit(&a, &a), None, "nothing changed");
    }

    #[test]
    fn a_light_alone_has_no_sun_emission_or_other_light() {
        let s = alone(&Scene::classic(), EditedLight::Point(1));
        assert!(s.directional_light.is_none());
        assert_eq!(s.active_point_lights().count(), 1);
        assert_eq!(s.active_spot_lights().count(), 0);
        assert!(s.materials[0].emission_map.is_black());
    }
}
