//! What lives as long as the device: pipelines, textures, the sampler, the cube mesh and the
//! background pipeline builder, shared by every [`crate::render::Renderer`] on the device.
//!
//! A renderer is one target's frames (its uniforms, instances, light lists and re-shade
//! base); the editor has several on one device (the viewport's, the A/B drawing's, the
//! Quality report's on its helper thread), and they share these through an `Arc`. The caches
//! sit behind mutexes held only to look up or insert: a pipeline is compiled outside its lock,
//! so a report compiling on its thread never holds the viewport's frame back.

use std::sync::{Arc, Mutex, MutexGuard};

use eframe::egui_wgpu::wgpu;
use wgpu::util::DeviceExt;

use super::background::{Background, Job};
use super::lock::lock;
use super::output_pipelines::OutputPipelines;
use super::pipeline::{LightingPipeline, PipelineKey, Pipelines, build_lighting};
use super::texture::TextureCache;
use super::warmer::{WarmKey, Warmer};
use crate::render::error::RenderError;
use crate::render::shaders::compose::ShaderSources;
use crate::render::shaders::gpu_types;
use crate::scene::MeshKind;

/// The device's long-lived objects.
#[derive(Debug)]
pub struct Resources {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    sample_counts: Vec<u32>,
    /// Group 0's layout (globals and one draw's lights), shared by every pipeline.
    pub(crate) frame_layout: wgpu::BindGroupLayout,
    pipelines: Mutex<Pipelines>,
    textures: Mutex<TextureCache>,
    pub(crate) sampler: wgpu::Sampler,
    /// The box's mesh (the light cubes').
    pub(crate) vertices: wgpu::Buffer,
    /// Every shape's mesh.
    pub(crate) meshes: super::meshes::Meshes,
    background: Mutex<Background>,
    /// Where the driver compiles at the first draw: the private device that draws first.
    warmer: Mutex<Option<Warmer>>,
    /// The output pass of scene-linear frames.
    pub(crate) output: OutputPipelines,
}

impl Resources {
    /// The resources of `device`; `sample_counts` are the MSAA counts the adapter supports
    /// for the display format (see [`super::gpu::sample_counts`]).
    #[must_use]
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, sample_counts: Vec<u32>) -> Arc<Self> {
        let pipelines = Pipelines::new(&device);
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("lightlab cube vertices"),
            contents: bytemuck::cast_slice(
                &gpu_types::mesh_vertices(MeshKind::Box)
                    .into_iter()
                    .map(|(v, _)| v)
                    .collect::<Vec<_>>(),
            ),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("lightlab map sampler (repeat, trilinear)"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let mut sample_counts = sample_counts;
        if sample_counts.is_empty() {
            sample_counts.push(1);
        }
        Arc::new(Self {
            frame_layout: pipelines.frame_layout.clone(),
            pipelines: Mutex::new(pipelines),
            textures: Mutex::new(TextureCache::default()),
            background: Mutex::new(Background::default()),
            warmer: Mutex::new(None),
            output: OutputPipelines::new(&device),
            device,
            queue,
            sample_counts,
            sampler,
            vertices,
            meshes: super::meshes::Meshes::default(),
        })
    }

    /// The device.
    #[must_use]
    pub const fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    #[must_use]
    pub const fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Every supported sample count.
    #[must_use]
    pub fn sample_counts(&self) -> &[u32] {
        &self.sample_counts
    }

    /// The pipeline cache (held only to look up or insert).
    pub(crate) fn pipelines(&self) -> MutexGuard<'_, Pipelines> {
        lock(&self.pipelines)
    }

    /// The texture cache.
    pub(crate) fn textures(&self) -> MutexGuard<'_, TextureCache> {
        lock(&self.textures)
    }

    /// The background builder.
    pub(crate) fn background(&self) -> MutexGuard<'_, Background> {
        lock(&self.background)
    }

    /// The warmer, if the device has one.
    pub(crate) fn warmer(&self) -> MutexGuard<'_, Option<Warmer>> {
        lock(&self.warmer)
    }

    /// Keeps the warmer `start` makes (see `frame::warm`) unless the device has one, and asks
    /// it for the general pipelines first.
    pub(crate) fn warm_with(&self, start: impl FnOnce() -> Option<Warmer>) {
        let sources = Arc::clone(&self.pipelines().sources);
        let mut w = self.warmer();
        if w.is_none() {
            *w = start();
            if let Some(w) = w.as_mut() {
                w.request_general(&sources);
            }
        }
    }

    /// The shader files changed: what the warmer made ready from the old ones is not; it
    /// starts again with the general pipelines.
    pub(crate) fn rewarm(&self) {
        let sources = Arc::clone(&self.pipelines().sources);
        if let Some(w) = self.warmer().as_mut() {
            w.forget();
            w.request_general(&sources);
        }
    }

    /// Whether a working warmer draws new pipelines first (frames may then wait for it).
    pub(crate) fn warms(&self) -> bool {
        self.warmer().as_ref().is_some_and(Warmer::works)
    }

    /// Why the warmer could not start, once.
    #[must_use]
    pub fn take_warmer_problem(&self) -> Option<String> {
        self.warmer().as_ref().and_then(Warmer::take_problem)
    }

    /// Whether the pipeline of `key` may be drawn without a compile at its first draw
    /// (always, where there is no warmer).
    pub(crate) fn ready(&self, key: &WarmKey) -> bool {
        self.warmer().as_ref().is_none_or(|w| w.is_ready(key))
    }

    /// Asks the warmer (if any) to make `scene`'s pipelines into targets of (samples,
    /// whether each side is a power of two) ready (`always_linear`: drawn through the float
    /// frame whatever the output).
    pub(crate) fn request_warm(
        &self,
        scene: &crate::scene::Scene,
        dir: Option<std::path::PathBuf>,
        target: (u32, (bool, bool)),
        always_linear: bool,
    ) {
        let sources = Arc::clone(&self.pipelines().sources);
        if let Some(w) = self.warmer().as_mut() {
            w.request(scene, dir, target, always_linear, &sources);
        }
    }

    /// Uses `sources` (already checked elsewhere) if they are not the ones in use: the
    /// warmer's device follows the viewport's hot reloads this way.
    pub(crate) fn use_sources(&self, sources: &Arc<ShaderSources>) {
        let mut p = self.pipelines();
        if !Arc::ptr_eq(&p.sources, sources) && *p.sources != **sources {
            p.replace_sources(Arc::clone(sources));
        }
    }

    /// The lighting pipeline of `key`, built now (outside the cache's lock) if it is not
    /// cached. A build from shader files replaced meanwhile (a hot reload) is used once and
    /// not cached.
    pub(crate) fn lighting(&self, key: &PipelineKey) -> Result<Arc<LightingPipeline>, RenderError> {
        let sources = {
            let p = self.pipelines();
            if let Some(cached) = p.cached_lighting(key) {
                return Ok(cached);
            }
            Arc::clone(&p.sources)
        };
        let built = Arc::new(build_lighting(
            &self.device,
            &self.frame_layout,
            &sources,
            key,
        )?);
        let mut p = self.pipelines();
        if Arc::ptr_eq(&p.sources, &sources) {
            p.insert_lighting(*key, Arc::clone(&built));
        }
        Ok(built)
    }

    /// Stops the background builder, waiting for the build in progress (before the device
    /// goes: a driver must not be compiling while the process exits). Later frames build
    /// what they need themselves.
    pub fn stop_background(&self) {
        self.background().stop();
        if let Some(w) = self.warmer().as_mut() {
            w.stop();
        }
    }

    /// Whether the background builder was stopped (no worker runs, none will start).
    #[must_use]
    pub fn background_stopped(&self) -> bool {
        self.background().is_stopped()
    }
}

impl Resources {
    /// Moves finished builds into the cache; returns how many arrived.
    pub(crate) fn collect_background(&self) -> usize {
        let (finished, generation) = {
            let mut b = self.background();
            let finished = match b.finished.lock() {
                Ok(mut f) => std::mem::take(&mut *f),
                Err(_) => return 0,
            };
            for (key, ..) in &finished {
                b.queued.remove(key);
            }
            (finished, b.generation)
        };
        let mut arrived = 0;
        let mut failed = Vec::new();
        {
            let mut p = self.pipelines();
            for (key, built_generation, built) in finished {
                if built_generation != generation {
                    continue;
                }
                match built {
                    Some(built) => {
                        p.insert_lighting(key, built);
                        arrived += 1;
                    }
                    None => failed.push(key),
                }
            }
        }
        let mut b = self.background();
        b.failed.extend(failed);
        b.built += arrived;
        b.ready += arrived;
        arrived
    }

    /// Forgets queued builds of the old template (call when the template changes).
    pub(crate) fn new_template_generation(&self) {
        let mut b = self.background();
        b.generation += 1;
        b.queued.clear();
        b.failed.clear();
    }

    /// The pipeline of `key` when it is cached (and, with `warm`, the warmer drew it so);
    /// otherwise queues it on the worker and returns None. A key whose background build failed (or with no worker) is built here
    /// (for its error).
    pub(crate) fn lighting_or_queue(
        &self,
        key: &PipelineKey,
        warm: Option<&WarmKey>,
    ) -> Result<Option<Arc<LightingPipeline>>, RenderError> {
        let sources = {
            let p = self.pipelines();
            if let Some(cached) = p.cached_lighting(key) {
                // Built; where its first draw would compile, only once the warmer drew it.
                return Ok(warm.is_none_or(|w| self.ready(w)).then_some(cached));
            }
            Arc::clone(&p.sources)
        };
        let queued = {
            let mut b = self.background();
            if b.failed.contains(key) {
                false
            } else {
                let job = Job {
                    key: *key,
                    generation: b.generation,
                    sources,
                };
                b.queue(&self.device, &self.frame_layout, job)
            }
        };
        if queued {
            Ok(None)
        } else {
            self.lighting(key).map(Some)
        }
    }
}
