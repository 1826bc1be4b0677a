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

use glam::{DMat4, DVec3};

use super::target::DEPTH_FORMAT;
use super::{FrameInfo, RenderError, RenderTarget, Renderer, Shape, TargetKind, wgpu};
use crate::render::shader::{Probe, ShaderMode};
use crate::scene::{DebugView, Map, Scene};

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
struct BaseKey {
    /// The sanitized scene with the edited light disabled.
    scene: Scene,
    light: EditedLight,
    width: u32,
    height: u32,
    samples: u32,
    format: wgpu::TextureFormat,
}

/// The base and its depth.
struct Cache {
    key: BaseKey,
    base: wgpu::Texture,
    depth: wgpu::TextureView,
}

/// The re-shading state of one renderer.
#[derive(Default)]
pub struct Reshade {
    cache: Option<Cache>,
    /// The last frame's sanitized scene and target size (to see what a new frame changed).
    last: Option<(Scene, u32, u32, u32)>,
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
fn without(scene: &Scene, light: EditedLight) -> Scene {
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
fn single_light_edit(before: &Scene, after: &Scene) -> Option<EditedLight> {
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
fn alone(scene: &Scene, light: EditedLight) -> Scene {
    let mut s = scene.clone();
    s.directional_light = None;
    s.material.emission_map = Map::Flat([0.0; 3]);
    s.render.light_cull_steps = 0.0;
    for (i, l) in s.point_lights.iter_mut().enumerate() {
        l.enabled &= light == EditedLight::Point(i);
    }
    for (i, l) in s.spot_lights.iter_mut().enumerate() {
        l.enabled &= light == EditedLight::Spot(i);
    }
    s
}

fn texture(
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

impl Renderer {
    /// Draws `scene` into `target` and submits, re-shading only the edited light when the
    /// scene differs from the last frame's in one light (see the module docs); returns what
    /// the frame was.
    pub(crate) fn render_reshaded(
        &mut self,
        scene: &Scene,
        target: &RenderTarget,
    ) -> Result<FrameInfo, RenderError> {
        let s = scene.sanitized();
        self.pot = super::warm::pot(target);
        let eligible = target.kind == TargetKind::Display
            && self.mode == ShaderMode::Specialized
            && self.probe == Probe::Color
            && s.render.debug_view == DebugView::Full;
        let last = self.reshade.last.take();
        self.reshade.last = Some((s.clone(), target.width, target.height, target.samples));
        if !eligible {
            self.reshade.cache = None;
            return self.render_full(&s, target);
        }
        let linear = s.render.output.is_linear() || self.linear.always;
        if !linear {
            return match self.reshade_onto(&s, target, last)? {
                Some(info) => Ok(info),
                None => self.render_full(&s, target),
            };
        }
        // The scene-linear frame: the base and the edited light in half float, then the
        // output pass into `target`.
        self.output_ready(&s, (TargetKind::Half, target.samples))?;
        self.linear_frame_for(target);
        let Some(frame) = self.linear.frame.take() else {
            return self.render_full(&s, target);
        };
        let drawn = self.reshade_onto(&s, &frame.target, last);
        if let Ok(Some(_)) = &drawn {
            let mut encoder =
                self.res
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("lightlab reshaded output"),
                    });
            frame.encode_output(
                &self.res,
                &mut encoder,
                target,
                &s.render.output,
                self.linear.clip_overlay,
            );
            self.res.queue.submit([encoder.finish()]);
            self.linear.used = true;
            self.drawn.insert(super::warm::output_key(
                &s.render.output,
                TargetKind::Half,
                self.pot,
            ));
        }
        self.linear.frame = Some(frame);
        match drawn? {
            Some(info) => Ok(info),
            None => self.render_full(&s, target),
        }
    }

    /// Re-shades the edited light of `s` onto the base in `drawn` (the display target, or
    /// the float frame of a scene-linear one) and submits; None where the frame must be
    /// drawn whole (no single-light edit, or its pipeline not ready).
    fn reshade_onto(
        &mut self,
        s: &Scene,
        drawn: &RenderTarget,
        last: Option<(Scene, u32, u32, u32)>,
    ) -> Result<Option<FrameInfo>, RenderError> {
        let srgb = s.render.output.is_srgb();
        let format = drawn.format(srgb);
        let same_target = |k: &BaseKey| {
            (k.width, k.height, k.samples, k.format)
                == (drawn.width, drawn.height, drawn.samples, format)
        };
        let cached = self.reshade.cache.as_ref().and_then(|c| {
            (same_target(&c.key) && c.key.scene == without(s, c.key.light)).then_some(c.key.light)
        });
        let light = if let Some(light) = cached {
            light
        } else {
            // The last frame's size is the display target's; a float frame has its size.
            let edit = last
                .filter(|(_, w, h, n)| {
                    (*w, *h) == (drawn.width, drawn.height)
                        && (*n == drawn.samples || drawn.kind == TargetKind::Half)
                })
                .and_then(|(before, ..)| single_light_edit(&before, s));
            let Some(light) = edit else {
                self.reshade.cache = None;
                return Ok(None);
            };
            if !self.additive_ready(s, light, drawn, format) {
                // Its pipeline would compile at its first draw: whole frames until it is
                // ready (the edit still shows, at a whole frame's cost).
                return Ok(None);
            }
            self.draw_base(s, light, drawn, format)?;
            light
        };
        self.reshade.reshaded_frames += 1;
        self.draw_edited(s, light, drawn, format).map(Some)
    }

    /// Whether the pipeline that adds `light` alone can be drawn without a compile at its
    /// first draw (where the driver compiles then, once the warmer drew it); asks the warmer
    /// for it if not. Built here if it is not cached (a build alone is quick).
    fn additive_ready(
        &mut self,
        s: &Scene,
        light: EditedLight,
        target: &RenderTarget,
        format: wgpu::TextureFormat,
    ) -> bool {
        let key = super::PipelineKey {
            shader: super::ShaderKey {
                probe: self.probe,
                ..super::ShaderKey::for_scene(&alone(s, light), self.mode)
            },
            format,
            samples: target.samples,
            additive: true,
        };
        let ready = self.drawable_now(s, &key);
        if !ready {
            self.request_warm(s, target.samples);
        }
        ready
    }

    /// Where the warmer runs: whether `scene`'s frames into display targets of `samples`
    /// draw without a compile at their first draw, a full frame and the re-shading of its
    /// first point light and first spotlight alike; asks the warmer for them when not. The
    /// viewport asks this while idle for the reduced frame of a gesture (1 sample), so that a
    /// slider's first frames re-shade instead of falling back on whole frames.
    pub fn ready_to_draw(&mut self, scene: &Scene, samples: u32) -> bool {
        if self.res.warmer().is_none() {
            return true;
        }
        let s = scene.sanitized();
        let srgb = s.render.output.is_srgb();
        let (format, samples) = if s.render.output.is_linear() || self.linear.always {
            (
                TargetKind::Half.format(srgb),
                super::target::half_samples(samples),
            )
        } else {
            (TargetKind::Display.format(srgb), samples)
        };
        let key = |scene: &Scene, additive| super::PipelineKey {
            shader: super::ShaderKey {
                probe: self.probe,
                ..super::ShaderKey::for_scene(scene, self.mode)
            },
            format,
            samples,
            additive,
        };
        let point = s.point_lights.iter().position(|l| l.enabled);
        let spot = s.spot_lights.iter().position(|l| l.enabled);
        let aspect = self.aspect;
        let mut keys = self.pass_keys(&s, &key(&s, false), aspect);
        for light in point
            .map(EditedLight::Point)
            .into_iter()
            .chain(spot.map(EditedLight::Spot))
        {
            let one = alone(&s, light);
            keys.extend(self.pass_keys(&one, &key(&one, true), aspect));
        }
        // Every key asked (each queued for building if it is not built), not only up to
        // the first that is not ready.
        let waiting = keys.iter().filter(|k| !self.drawable_now(&s, k)).count();
        let ready = waiting == 0;
        if !ready {
            self.request_warm(&s, samples);
        }
        ready
    }

    /// Whether `key` draws `s` without a compile at its first draw: where a warmer works,
    /// drawn by it and built (queued for building if not); elsewhere always (a missing
    /// pipeline builds at once: no driver compiles at the first draw there).
    fn drawable_now(&self, s: &Scene, key: &super::PipelineKey) -> bool {
        let warm = self.warm_key(s, key);
        if self.background_builds && self.res.warms() {
            matches!(self.res.lighting_or_queue(key, Some(&warm)), Ok(Some(_)))
        } else {
            self.res.ready(&warm)
        }
    }

    /// A full frame (the scene is sanitized already; sanitizing again is idempotent).
    fn render_full(&mut self, s: &Scene, target: &RenderTarget) -> Result<FrameInfo, RenderError> {
        let mut encoder = self
            .res
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab frame"),
            });
        let info = self.encode(s, target, &mut encoder, DMat4::IDENTITY, None, None)?;
        self.res.queue.submit([encoder.finish()]);
        Ok(info)
    }

    /// Draws the scene without `light` into a fresh base (and its depth) and submits.
    fn draw_base(
        &mut self,
        s: &Scene,
        light: EditedLight,
        target: &RenderTarget,
        format: wgpu::TextureFormat,
    ) -> Result<(), RenderError> {
        self.reshade.bases_drawn += 1;
        let key = BaseKey {
            scene: without(s, light),
            light,
            width: target.width,
            height: target.height,
            samples: target.samples,
            format,
        };
        let plain = target.format(false);
        let base = texture(
            &self.res.device,
            "lightlab reshade base",
            plain,
            &[format],
            &key,
        );
        let depth = texture(
            &self.res.device,
            "lightlab reshade depth",
            DEPTH_FORMAT,
            &[],
            &key,
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        let view = base.create_view(&wgpu::TextureViewDescriptor {
            format: Some(format),
            ..Default::default()
        });
        let aspect = f64::from(target.width) / f64::from(target.height);
        // Nothing culled by reach in the base: a full frame spends the culling budget, and a
        // base that spent it differently could sit a step away from it.
        let mut base_scene = key.scene.clone();
        base_scene.render.light_cull_steps = 0.0;
        let plan = self.prepare(
            &base_scene,
            Shape {
                format,
                samples: target.samples,
                additive: false,
            },
            aspect,
            DMat4::IDENTITY,
        )?;
        let bg = key.scene.background;
        let mut encoder = self
            .res
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab reshade base"),
            });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("lightlab reshade base pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(super::clear_value(format, bg)),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.record(&mut pass, &plan, false);
        drop(pass);
        self.res.queue.submit([encoder.finish()]);
        self.reshade.cache = Some(Cache { key, base, depth });
        Ok(())
    }

    /// The base copied into `target`, the edited light alone added onto the base's depth,
    /// the light cubes on top back to front; one submission.
    fn draw_edited(
        &mut self,
        s: &Scene,
        light: EditedLight,
        target: &RenderTarget,
        format: wgpu::TextureFormat,
    ) -> Result<FrameInfo, RenderError> {
        let aspect = f64::from(target.width) / f64::from(target.height);
        let plan = self.prepare(
            &alone(s, light),
            Shape {
                format,
                samples: target.samples,
                additive: true,
            },
            aspect,
            DMat4::IDENTITY,
        )?;
        // The light cubes of the whole scene, far to near: drawn without writing depth, so
        // the base's depth stays as it is.
        let mut cubes = super::gpu_types::cube_instances(s, self.near_cube_share);
        let distance = |c: &super::gpu_types::CubeInstance| {
            let t = c.rel_from_model[3];
            DVec3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2])).length_squared()
        };
        cubes.sort_by(|a, b| distance(b).total_cmp(&distance(a)));
        self.frame.cubes.write(
            &self.res.device,
            &self.res.queue,
            bytemuck::cast_slice(&cubes),
        );
        let cube_pipeline =
            self.res
                .pipelines()
                .cubes(&self.res.device, format, target.samples, false)?;
        let srgb = s.render.output.is_srgb();
        let Some(cache) = &self.reshade.cache else {
            return Err(RenderError::NoFrame);
        };
        let mut encoder = self
            .res
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab reshaded frame"),
            });
        encoder.copy_texture_to_texture(
            cache.base.as_image_copy(),
            target.drawn_texture().as_image_copy(),
            wgpu::Extent3d {
                width: target.width,
                height: target.height,
                depth_or_array_layers: 1,
            },
        );
        let (view, resolve) = target.attachment(srgb);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("lightlab reshade pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: if resolve.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &cache.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.record(&mut pass, &plan, false);
        if !cubes.is_empty() {
            pass.set_pipeline(&cube_pipeline);
            pass.set_bind_group(0, &self.frame.frame_group, &[0]);
            pass.set_vertex_buffer(0, self.res.vertices.slice(..));
            pass.set_vertex_buffer(1, self.frame.cubes.buffer.slice(..));
            pass.draw(0..36, 0..cubes.len() as u32);
        }
        drop(pass);
        self.res.queue.submit([encoder.finish()]);
        Ok(plan.info)
    }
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
        assert!(s.material.emission_map.is_black());
    }
}
