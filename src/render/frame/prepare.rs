//! A pass prepared: the scene converted for the GPU and uploaded, its pipelines picked (built,
//! queued on the background worker, or stood in for by the general shader), its materials
//! bound (each one's block and maps in a bind group of its own).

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
use crate::render::visibility::{View, draw_order, light_lists};
use crate::scene::{DebugView, Material, OutputEncoding, Scene};

/// The pipeline of one group of a pass of `key`: specialised for exactly its lights and its
/// material's maps.
fn group_key(
    key: &PipelineKey,
    lights: &light_lists::LightList,
    material: &Material,
) -> PipelineKey {
    let shader = if key.shader.mode == ShaderMode::Specialized {
        ShaderKey {
            point_lights: lights.points.len() as u32,
            spot_lights: lights.spots.len() as u32,
            ..key.shader.with_material(material)
        }
    } else {
        key.shader
    };
    PipelineKey { shader, ..*key }
}

/// Material `m` of a sanitized scene (its first for an index it lacks).
fn material(scene: &Scene, m: usize) -> &Material {
    scene
        .materials
        .get(m)
        .unwrap_or_else(|| scene.material_of(0))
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
        view: &View,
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
        let order = draw_order::draw_order(scene, view, self.savings);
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

        let mut globals =
            gpu_types::globals(scene, view.clip_from_rel.as_mat4().to_cols_array_2d());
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
        self.bind_materials(scene, &grouped, &draws, srgb);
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
                .enumerate()
                .map(|(i, g)| {
                    // A model's tangent frames are made once a normal-mapped shader draws it.
                    let tangents = draws.iter().any(|(p, _, d)| *d == i && p.textures[3]);
                    self.res.meshes.get(&self.res.device, g.mesh, tangents)
                })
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
        let general_warm = self.material_warm_keys(scene, &general);
        if self
            .res
            .lighting_or_queue(&general, general_warm.first())?
            .is_some()
            && general_warm.iter().all(|w| self.res.ready(w))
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
            let pk = group_key(key, &group.lights, material(scene, group.material));
            let shader = pk.shader;
            let warm_key = self.warm_key(scene, &pk, group.material);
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
        let materials = scene.object_materials();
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
                (&materials, &texels),
                cull_threshold(scene),
            )
        } else {
            let all = light_lists::LightList {
                points: (0..prepared.points.len() as u32).collect(),
                spots: (0..prepared.spots.len() as u32).collect(),
            };
            vec![all; order.objects.len()]
        };
        let grouped = light_lists::group(scene, order, &materials, &lists);
        (prepared, grouped)
    }

    /// The pipelines a pass of `key` draws `scene` with (one per group of containers, see
    /// `light_lists`), the view's aspect `aspect`, each with what the warmer must have drawn.
    pub(crate) fn pass_keys(
        &self,
        scene: &Scene,
        key: &PipelineKey,
        aspect: f64,
    ) -> Vec<(PipelineKey, WarmKey)> {
        // Every object, whatever is in view: a key asked for here must be one the warmer
        // draws (it leaves nothing out).
        let view = View::new(scene, aspect, DMat4::IDENTITY);
        let savings = draw_order::Savings {
            outside_view: false,
            ..self.savings
        };
        let order = draw_order::draw_order(scene, &view, savings);
        let srgb = scene.render.output.is_srgb();
        let (_, grouped) = self.grouped(scene, key, &order, srgb);
        grouped
            .groups
            .iter()
            .filter(|g| !key.additive || !g.lights.points.is_empty() || !g.lights.spots.is_empty())
            .map(|g| {
                let pk = group_key(key, &g.lights, material(scene, g.material));
                (pk, self.warm_key(scene, &pk, g.material))
            })
            .collect()
    }

    /// The brightest samples each material's diffuse and specular maps can give (light
    /// culling's bound), in the shading's units.
    fn max_texels(&self, scene: &Scene, srgb: bool) -> Vec<light_lists::MaxTexels> {
        let dir = self.asset_dir.clone();
        let brightest = |map: &crate::scene::Map| match map {
            crate::scene::Map::Flat(c) => f64::from(c[0].max(c[1]).max(c[2]).max(0.0)),
            _ => self
                .map_texture(map, dir.as_deref(), srgb, false)
                .max_sample(srgb),
        };
        scene
            .materials
            .iter()
            .map(|m| light_lists::MaxTexels {
                diffuse: brightest(&m.diffuse_map),
                specular: brightest(&m.specular_map),
            })
            .collect()
    }

    /// The textures a draw whose shader samples `textures` (in `MapSlot::ALL`'s order)
    /// binds for material `m`'s maps, by slot (a flat map it samples gets a white texture).
    /// The colour maps are decoded from sRGB with `srgb`; a normal map never is.
    fn bound_maps(
        &self,
        scene: &Scene,
        textures: [bool; 4],
        m: usize,
        srgb: bool,
    ) -> Vec<(usize, Arc<texture::GpuTexture>)> {
        let dir = self.asset_dir.clone();
        let mut bound = Vec::new();
        for (slot, (present, map)) in textures
            .into_iter()
            .zip(material(scene, m).maps())
            .enumerate()
        {
            let srgb = srgb && crate::scene::MapSlot::ALL[slot].is_color();
            if present {
                let t = if map.is_texture() {
                    let normal = crate::scene::MapSlot::ALL[slot] == crate::scene::MapSlot::Normal;
                    self.map_texture(map, dir.as_deref(), srgb, normal)
                } else {
                    self.res
                        .textures()
                        .white(&self.res.device, &self.res.queue, srgb)
                };
                bound.push((slot, t));
            }
        }
        bound
    }

    /// The texture of a texture map: an image file on the worker while this renderer never
    /// waits (the editor's viewport, see `TextureCache::get_or_queue`), its stand-in drawn
    /// meanwhile.
    fn map_texture(
        &self,
        map: &crate::scene::Map,
        dir: Option<&std::path::Path>,
        srgb: bool,
        normal: bool,
    ) -> Arc<texture::GpuTexture> {
        let (device, queue) = (&self.res.device, &self.res.queue);
        let mut cache = self.res.textures();
        if self.background_builds {
            cache.get_or_queue(device, queue, map, dir, (srgb, normal))
        } else {
            cache.get(device, queue, map, dir, srgb)
        }
    }

    /// What the warmer must have drawn before this device draws `key` for `scene`'s
    /// material `m` without a compile: the pipeline with maps of the same shapes.
    pub(crate) fn warm_key(&self, scene: &Scene, key: &PipelineKey, m: usize) -> WarmKey {
        let srgb = scene.render.output.is_srgb();
        let mut shapes = [None; 4];
        for (slot, t) in self.bound_maps(scene, key.shader.textures(), m, srgb) {
            shapes[slot] = Some(t.shape());
        }
        WarmKey::Lighting(*key, shapes)
    }

    /// What the warmer must have drawn before `key` (one shader for every material: the
    /// general or overrides one) draws each of `scene`'s materials without a compile.
    pub(crate) fn material_warm_keys(&self, scene: &Scene, key: &PipelineKey) -> Vec<WarmKey> {
        let mut keys: Vec<WarmKey> = Vec::new();
        for m in 0..scene.materials.len().max(1) {
            let k = self.warm_key(scene, key, m);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
        keys
    }

    /// Writes every material's block and makes (or reuses) the bind group of each material
    /// that `draws` draw, with the layout of the first pipeline that draws it.
    fn bind_materials(
        &mut self,
        scene: &Scene,
        grouped: &light_lists::Grouped,
        draws: &[(Arc<pipeline::LightingPipeline>, u32, usize)],
        srgb: bool,
    ) {
        let align = u64::from(self.res.device.limits().min_uniform_buffer_offset_alignment);
        let stride = (size_of::<gpu_types::MaterialBlock>() as u64).next_multiple_of(align);
        let mut blocks = vec![0u8; stride as usize * scene.materials.len()];
        for (m, block) in scene
            .materials
            .iter()
            .zip(blocks.chunks_mut(stride as usize))
        {
            let bytes = gpu_types::material_block(m);
            block[..size_of::<gpu_types::MaterialBlock>()]
                .copy_from_slice(bytemuck::bytes_of(&bytes));
        }
        if self
            .frame
            .materials
            .write(&self.res.device, &self.res.queue, &blocks)
        {
            self.frame.maps.clear();
        }
        self.frame.maps.resize_with(scene.materials.len(), || None);
        let mut bound = vec![false; scene.materials.len()];
        for (lighting, _, g) in draws {
            let m = grouped.groups[*g].material;
            if bound.get(m) != Some(&false) {
                continue;
            }
            bound[m] = true;
            let textures = self.bound_maps(scene, lighting.textures, m, srgb);
            let unchanged = self.frame.maps[m].as_ref().is_some_and(|b| {
                b.textures.len() == textures.len()
                    && b.textures
                        .iter()
                        .zip(&textures)
                        .all(|((ba, ta), (bb, tb))| ba == bb && Arc::ptr_eq(ta, tb))
            });
            if unchanged {
                continue;
            }
            let mut entries: Vec<wgpu::BindGroupEntry> = textures
                .iter()
                .map(|(slot, t)| wgpu::BindGroupEntry {
                    binding: pipeline::MAP_BINDINGS[*slot],
                    resource: wgpu::BindingResource::TextureView(&t.view),
                })
                .collect();
            if !textures.is_empty() {
                entries.push(wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::Sampler(&self.res.sampler),
                });
            }
            entries.push(wgpu::BindGroupEntry {
                binding: 4,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &self.frame.materials.buffer,
                    offset: m as u64 * stride,
                    size: wgpu::BufferSize::new(size_of::<gpu_types::MaterialBlock>() as u64),
                }),
            });
            let group = self
                .res
                .device
                .create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("lightlab material bind group"),
                    layout: &lighting.material_layout,
                    entries: &entries,
                });
            self.frame.maps[m] = Some(MapsBinding {
                textures: textures.clone(),
                group,
            });
        }
    }
}
