//! The one-light re-shade as a renderer draws it (the pass and its base: `passes::reshade`).

use eframe::egui_wgpu::wgpu;
use glam::{DMat4, DVec3};

use super::Renderer;
use crate::render::device::pipeline::PipelineKey;
use crate::render::device::target::{DEPTH_FORMAT, RenderTarget, TargetKind, half_samples};
use crate::render::device::warmer::{WarmKey, output_key, pot};
use crate::render::error::RenderError;
use crate::render::passes::reshade::{
    BaseKey, Cache, EditedLight, alone, single_light_edit, texture, without,
};
use crate::render::passes::scene::{self as scene_pass, FrameInfo, Shape};
use crate::render::shaders::compose::{Probe, ShaderKey, ShaderMode};
use crate::render::shaders::gpu_types;
use crate::render::visibility::View;
use crate::scene::{DebugView, Scene};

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
        self.pot = pot(target);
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
            self.drawn
                .insert(output_key(&s.render.output, TargetKind::Half, self.pot));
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
        let key = PipelineKey {
            shader: ShaderKey {
                probe: self.probe,
                ..ShaderKey::for_scene(&alone(s, light), self.mode)
            },
            format,
            samples: target.samples,
            additive: true,
        };
        let keys = self.pass_keys(&alone(s, light), &key, self.aspect);
        let ready = keys.iter().all(|(k, w)| self.drawable_now(k, w));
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
            (TargetKind::Half.format(srgb), half_samples(samples))
        } else {
            (TargetKind::Display.format(srgb), samples)
        };
        let key = |scene: &Scene, additive| PipelineKey {
            shader: ShaderKey {
                probe: self.probe,
                ..ShaderKey::for_scene(scene, self.mode)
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
        let waiting = keys
            .iter()
            .filter(|(k, w)| !self.drawable_now(k, w))
            .count();
        let ready = waiting == 0;
        if !ready {
            self.request_warm(&s, samples);
        }
        ready
    }

    /// Whether `key` draws `s` without a compile at its first draw: where a warmer works,
    /// drawn by it and built (queued for building if not); elsewhere always (a missing
    /// pipeline builds at once: no driver compiles at the first draw there).
    fn drawable_now(&self, key: &PipelineKey, warm: &WarmKey) -> bool {
        if self.background_builds && self.res.warms() {
            matches!(self.res.lighting_or_queue(key, Some(warm)), Ok(Some(_)))
        } else {
            self.res.ready(warm)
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
            &View::new(&base_scene, aspect, DMat4::IDENTITY),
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
                    load: wgpu::LoadOp::Clear(scene_pass::clear_value(format, bg)),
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
        scene_pass::record(&mut pass, &plan, &self.frame, &self.res.vertices, false);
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
        let one = alone(s, light);
        let plan = self.prepare(
            &one,
            Shape {
                format,
                samples: target.samples,
                additive: true,
            },
            &View::new(&one, aspect, DMat4::IDENTITY),
        )?;
        // The light cubes of the whole scene, far to near: drawn without writing depth, so
        // the base's depth stays as it is.
        let mut cubes = gpu_types::cube_instances(s, self.near_cube_share);
        let distance = |c: &gpu_types::CubeInstance| {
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
        scene_pass::record(&mut pass, &plan, &self.frame, &self.res.vertices, false);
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
