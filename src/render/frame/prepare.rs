//! A pass prepared: the scene converted for the GPU and uploaded, its pipelines picked (built,
//! queued on the background worker, or stood in for by the general shader), its maps bound.

use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui_wgpu::wgpu;
use glam::DMat4;

use super::{Renderer, StandIns};
use crate::render::device::pipeline::{self, PipelineKey};
use crate::render::device::texture;
use crate::render::device::warmer::WarmKey;
use crate::render::error::RenderError;
use crate::render::passes::scene::{self as scene_pass, FrameInfo, MapsBinding, Plan, Shape};
use crate::render::shaders::compose::{ShaderKey, ShaderMode};
use crate::render::shaders::gpu_types;
use crate::render::visibility::{draw_order, light_lists};
use crate::scene::{DebugView, OutputEncoding, Scene};

/// The pipeline of one group of a pass of `key`: specialised for exactly its lights.
fn group_key(key: &PipelineKey, lights: &light_lists::LightList) -> PipelineKey {
    let shader = if key.shader.mode == ShaderMode::Specialized {
        ShaderKey {
            point_lights: lights.points.len() as u32,
            spot_lights: lights.spots.len() as u32,
            ..key.shader
        }
    } else {
        key.shader
    };
    PipelineKey { shader, ..*key }
}

/// Light culling's threshold in the shading's units: the scene's steps of 1/255, and in
/// gamma-correct output divided by 12.92, the steepest the sRGB encoding gets (near black), so
/// a culled light stays below the threshold after encoding too.
#[must_use]
pub fn cull_threshold(scene: &Scene) -> f64 {
    let step = f64::from(scene.render.light_cull_steps) / 255.0;
    match scene.render.output.encoding {
        OutputEncoding::Classic => step,
        OutputEncoding::GammaCorrect => step / 12.92,
    }
}

impl Renderer {
    /// Converts a sanitized scene for one pass into a target of `shape` and uploads its
    /// uniforms and instances (building pipelines it lacks). The uploads replace the last
    /// pass's: submit a pass before preparing the next.
    pub(crate) fn prepare(
        &mut self,
        scene: &Scene,
        shape: Shape,
        aspect: f64,
        tile: DMat4,
    ) -> Result<Plan, RenderError> {
        let start = Instant::now();
        let srgb = scene.render.output.is_srgb();
        let lod_bias = self.lod_bias != 0.0;
        let mut key = PipelineKey {
            shader: ShaderKey {
                probe: self.probe,
                lod_bias,
                ..ShaderKey::for_scene(scene, self.mode)
            },
            format: shape.format,
            samples: shape.samples,
            additive: shape.additive,
        };
        let order = draw_order::draw_order(scene, aspect, self.cull_and_sort);
        let build_start = Instant::now();
        let had = self.res.pipelines().cached();
        let queued = self.draws(scene, &key, &order, srgb, self.background_builds)?;
        let (grouped, draws, blocks) = if let Some(drawn) = queued {
            drawn
        } else {
            // Some pipeline is being built (or made ready to draw).
            self.request_warm(scene, shape.samples);
            key = self.stand_in(scene, key)?;
            self.draws(scene, &key, &order, srgb, false)?
                .ok_or_else(|| RenderError::Shader("no pipeline".to_owned()))?
        };
        let lighting = match draws.first() {
            Some((p, _, _)) => Arc::clone(p),
            None => self.res.lighting(&key)?,
        };
        let cube_pipeline = self.res.pipelines().cubes(
            &self.res.device,
            key.format,
            key.samples,
            !shape.additive,
        )?;
        let pipeline_build_time = if self.res.pipelines().cached() > had {
            build_start.elapsed()
        } else {
            Duration::ZERO
        };

        let mut globals = gpu_types::globals(scene, gpu_types::clip_from_rel(scene, aspect, tile));
        globals.lod_bias = self.lod_bias;
        self.res
            .queue
            .write_buffer(&self.frame.globals, 0, bytemuck::bytes_of(&globals));
        if self
            .frame
            .lights
            .write(&self.res.device, &self.res.queue, &blocks)
        {
            self.frame.frame_group = scene_pass::frame_group(
                &self.res.device,
                &self.res.frame_layout,
                &self.frame.globals,
                &self.frame.lights.buffer,
            );
        }
        let containers = gpu_types::container_instances(scene, &grouped.objects);
        self.frame.containers.write(
            &self.res.device,
            &self.res.queue,
            bytemuck::cast_slice(&containers),
        );
        let cubes = gpu_types::cube_instances(scene, self.near_cube_share);
        self.frame.cubes.write(
            &self.res.device,
            &self.res.queue,
            bytemuck::cast_slice(&cubes),
        );
        self.bind_maps(scene, &key, &lighting, srgb);
        self.prepared_passes += 1;
        Ok(Plan {
            info: FrameInfo {
                key,
                prepare_time: start.elapsed().saturating_sub(pipeline_build_time),
                pipeline_build_time,
            },
            meshes: grouped
                .groups
                .iter()
                .map(|g| self.res.meshes.get(&self.res.device, g.mesh))
                .collect(),
            grouped,
            draws,
            cube_pipeline,
            containers: containers.len(),
            cubes: cubes.len(),
        })
    }

    /// The key a pass whose own pipelines are not ready draws with: the general shader's
    /// when it is ready to draw, else its own built now (a first frame, or no warmer);
    /// [`RenderError::NotReady`] where the frame should wait instead (refinement always, it
    /// has no stand-in; the viewport's later frames when not even the general shader is
    /// ready: the frame on screen stays).
    fn stand_in(&mut self, scene: &Scene, key: PipelineKey) -> Result<PipelineKey, RenderError> {
        if (key.shader.lod_bias || self.stand_ins == StandIns::Refused) && self.may_wait() {
            return Err(RenderError::NotReady);
        }
        let general = PipelineKey {
            shader: ShaderKey {
                probe: self.probe,
                lod_bias: key.shader.lod_bias,
                ..ShaderKey::general()
            },
            ..key
        };
        let general_warm = self.warm_key(scene, &general);
        if self
            .res
            .lighting_or_queue(&general, Some(&general_warm))?
            .is_some()
        {
            self.fallback_passes += 1;
            Ok(general)
        } else if self.may_wait() {
            Err(RenderError::NotReady)
        } else {
            Ok(key)
        }
    }

    /// The draws of a frame: the containers grouped by their lights (culled by reach where the
    /// key allows), each group's pipeline (specialised for exactly its lights) and the offset
    /// of its `Lights` block in `blocks`. With `queue_missing`, pipelines not cached are
    /// queued on the background worker and the result is None.
    #[expect(
        clippy::type_complexity,
        reason = "a private helper's three results, taken apart at once"
    )]
    fn draws(
        &mut self,
        scene: &Scene,
        key: &PipelineKey,
        order: &draw_order::DrawOrder,
        srgb: bool,
        queue_missing: bool,
    ) -> Result<
        Option<(
            light_lists::Grouped,
            Vec<(Arc<pipeline::LightingPipeline>, u32, usize)>,
            Vec<u8>,
        )>,
        RenderError,
    > {
        let (prepared, grouped) = self.grouped(scene, key, order, srgb);

        // One pipeline per group: specialised for exactly its lights.
        let mut draws = Vec::with_capacity(grouped.groups.len());
        let mut blocks = Vec::new();
        let mut missing = false;
        let mut drawn = Vec::new();
        let align = u64::from(self.res.device.limits().min_uniform_buffer_offset_alignment);
        for (g, group) in grouped.groups.iter().enumerate() {
            if key.additive && group.lights.points.is_empty() && group.lights.spots.is_empty() {
                // Added onto the other lights' frame, no light adds nothing.
                continue;
            }
            let pk = group_key(key, &group.lights);
            let shader = pk.shader;
            let warm_key = self.warm_key(scene, &pk);
            let pipeline = if queue_missing {
                let Some(p) = self.res.lighting_or_queue(&pk, Some(&warm_key))? else {
                    missing = true;
                    self.missing.push(warm_key);
                    continue;
                };
                p
            } else {
                self.res.lighting(&pk)?
            };
            let offset = (blocks.len() as u64).next_multiple_of(align);
            blocks.resize(offset as usize, 0);
            blocks.extend(gpu_types::lights_block(
                scene,
                &prepared,
                &group.lights,
                &shader,
            ));
            draws.push((pipeline, offset as u32, g));
            drawn.push(warm_key);
        }
        // Every window of a block must lie inside the buffer.
        let end =
            (blocks.len() as u64).next_multiple_of(align) + gpu_types::MAX_LIGHTS_BYTES as u64;
        blocks.resize(end as usize, 0);
        if !missing {
            self.drawn.extend(drawn);
        }
        Ok((!missing).then_some((grouped, draws, blocks)))
    }

    /// The scene's lights as the shaders take them, and its containers grouped by the lights
    /// that reach them (culled by reach where `key` allows).
    fn grouped(
        &self,
        scene: &Scene,
        key: &PipelineKey,
        order: &draw_order::DrawOrder,
        srgb: bool,
    ) -> (crate::lights::Lights, light_lists::Grouped) {
        let prepared = crate::lights::Lights::prepare(scene);
        let culls = key.shader.mode == ShaderMode::Specialized
            && scene.render.light_cull_steps > 0.0
            && matches!(
                scene.render.debug_view,
                DebugView::Full | DebugView::Ambient | DebugView::Diffuse | DebugView::Specular
            );
        let lists = if culls {
            let texels = self.max_texels(scene, srgb);
            light_lists::light_lists(
                scene,
                &prepared,
                &order.objects,
                texels,
                cull_threshold(scene),
            )
        } else {
            let all = light_lists::LightList {
                points: (0..prepared.points.len() as u32).collect(),
                spots: (0..prepared.spots.len() as u32).collect(),
            };
            vec![all; order.objects.len()]
        };
        let grouped = light_lists::group(scene, order, &lists);
        (prepared, grouped)
    }

    /// The pipelines a pass of `key` draws `scene` with (one per group of containers, see
    /// `light_lists`), the view's aspect `aspect`.
    pub(crate) fn pass_keys(
        &self,
        scene: &Scene,
        key: &PipelineKey,
        aspect: f64,
    ) -> Vec<PipelineKey> {
        let order = draw_order::draw_order(scene, aspect, self.cull_and_sort);
        let srgb = scene.render.output.is_srgb();
        let (_, grouped) = self.grouped(scene, key, &order, srgb);
        grouped
            .groups
            .iter()
            .filter(|g| !key.additive || !g.lights.points.is_empty() || !g.lights.spots.is_empty())
            .map(|g| group_key(key, &g.lights))
            .collect()
    }

    /// The brightest samples the scene's diffuse and specular maps can give (light culling's
    /// bound), in the shading's units.
    fn max_texels(&self, scene: &Scene, srgb: bool) -> light_lists::MaxTexels {
        let dir = self.asset_dir.clone();
        let brightest = |map: &crate::scene::Map| match map {
            crate::scene::Map::Flat(c) => f64::from(c[0].max(c[1]).max(c[2]).max(0.0)),
            _ => self
                .res
                .textures()
                .get(&self.res.device, &self.res.queue, map, dir.as_deref(), srgb)
                .max_sample(srgb),
        };
        light_lists::MaxTexels {
            diffuse: brightest(&scene.material.diffuse_map),
            specular: brightest(&scene.material.specular_map),
        }
    }

    /// Makes (or reuses) the bind group of the maps `key`'s pipeline samples.
    /// The textures a pass with `shader` binds for `scene`'s maps, by binding (a flat map
    /// the shader samples gets a white texture).
    fn bound_maps(
        &self,
        scene: &Scene,
        shader: &ShaderKey,
        srgb: bool,
    ) -> Vec<(u32, Arc<texture::GpuTexture>)> {
        let (diffuse, specular, emission) = shader.textures();
        let m = &scene.material;
        let dir = self.asset_dir.clone();
        let mut textures = Vec::new();
        for (binding, present, map) in [
            (0, diffuse, &m.diffuse_map),
            (1, specular, &m.specular_map),
            (2, emission, &m.emission_map),
        ] {
            if present {
                let mut cache = self.res.textures();
                let t = if map.is_texture() {
                    cache.get(&self.res.device, &self.res.queue, map, dir.as_deref(), srgb)
                } else {
                    cache.white(&self.res.device, &self.res.queue, srgb)
                };
                textures.push((binding, t));
            }
        }
        textures
    }

    /// What the warmer must have drawn before this device draws `key` for `scene` without a
    /// compile: the pipeline with maps of the same shapes.
    pub(crate) fn warm_key(&self, scene: &Scene, key: &PipelineKey) -> WarmKey {
        let srgb = scene.render.output.is_srgb();
        let mut shapes = [None; 3];
        for (binding, t) in self.bound_maps(scene, &key.shader, srgb) {
            shapes[binding as usize] = Some(t.shape());
        }
        WarmKey::Lighting(*key, shapes)
    }

    fn bind_maps(
        &mut self,
        scene: &Scene,
        key: &PipelineKey,
        lighting: &Arc<pipeline::LightingPipeline>,
        srgb: bool,
    ) {
        let Some(layout) = &lighting.maps_layout else {
            self.frame.maps = None;
            return;
        };
        let textures = self.bound_maps(scene, &key.shader, srgb);
        let unchanged = self.frame.maps.as_ref().is_some_and(|m| {
            Arc::ptr_eq(&m.pipeline, lighting)
                && m.textures.len() == textures.len()
                && m.textures
                    .iter()
                    .zip(&textures)
                    .all(|(a, (_, b))| Arc::ptr_eq(a, b))
        });
        if unchanged {
            return;
        }
        let mut entries: Vec<wgpu::BindGroupEntry> = textures
            .iter()
            .map(|(binding, t)| wgpu::BindGroupEntry {
                binding: *binding,
                resource: wgpu::BindingResource::TextureView(&t.view),
            })
            .collect();
        entries.push(wgpu::BindGroupEntry {
            binding: 3,
            resource: wgpu::BindingResource::Sampler(&self.res.sampler),
        });
        let group = self
            .res
            .device
            .create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("lightlab maps bind group"),
                layout,
                entries: &entries,
            });
        self.frame.maps = Some(MapsBinding {
            pipeline: Arc::clone(lighting),
            textures: textures.into_iter().map(|(_, t)| t).collect(),
            group,
        });
    }
}
