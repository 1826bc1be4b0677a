//! Lighting pipelines built on a worker thread, so a structural edit (a light added, a map
//! switched on) never stalls the editor while its specialised pipeline compiles.
//!
//! With [`Renderer::background_builds`] on (the editor's viewport), a frame whose pipelines
//! are not all cached queues them here and is drawn with the general shader (one pipeline for
//! every scene, counts and switches from uniforms) when that one is ready; the next frame
//! after a build finishes uses the specialised pipeline. Only when the general pipeline is
//! not built yet either (the first frame) does the frame build what it needs at once. A
//! build that fails is retried in the frame, which then reports the error as before. Jobs
//! carry the template's generation: a build from a replaced template (hot reload) is
//! dropped.

use std::collections::HashSet;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use super::pipeline::{LightingPipeline, PipelineKey, build_lighting};
use super::{Renderer, wgpu};

type Finished = Vec<(PipelineKey, u64, Option<Arc<LightingPipeline>>)>;

struct Job {
    key: PipelineKey,
    generation: u64,
    sources: Arc<super::shader::ShaderSources>,
}

/// The worker and what it has built.
#[derive(Default)]
pub struct Background {
    jobs: Option<mpsc::Sender<Job>>,
    finished: Arc<Mutex<Finished>>,
    queued: HashSet<PipelineKey>,
    failed: HashSet<PipelineKey>,
    generation: u64,
    /// Called on the worker when a build finishes (the editor asks for a repaint).
    wake: Option<Arc<dyn Fn() + Send + Sync>>,
    /// Builds finished since [`Renderer::take_background_ready`] was last called.
    ready: usize,
    /// Pipelines built in the background so far.
    pub built: usize,
    /// Passes drawn with the general shader while their own pipelines were built.
    pub fallback_passes: u64,
}

impl std::fmt::Debug for Background {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Background")
            .field("queued", &self.queued.len())
            .field("built", &self.built)
            .finish_non_exhaustive()
    }
}

impl Background {
    fn queue(&mut self, device: &wgpu::Device, layout: &wgpu::BindGroupLayout, job: Job) {
        if !self.queued.insert(job.key) {
            return;
        }
        let jobs = self.jobs.get_or_insert_with(|| {
            let (send, receive) = mpsc::channel::<Job>();
            let finished = Arc::clone(&self.finished);
            let wake = self.wake.clone();
            let device = device.clone();
            let layout = layout.clone();
            let spawned = std::thread::Builder::new()
                .name("lightlab pipelines".into())
                .spawn(move || {
                    for job in receive {
                        let built = build_lighting(&device, &layout, &job.sources, &job.key)
                            .ok()
                            .map(Arc::new);
                        if let Ok(mut f) = finished.lock() {
                            f.push((job.key, job.generation, built));
                        }
                        if let Some(w) = &wake {
                            w();
                        }
                    }
                });
            if spawned.is_err() {
                // No thread: nothing is queued, frames build what they need.
                let (dead, _) = mpsc::channel();
                return dead;
            }
            send
        });
        if jobs.send(job).is_err() {
            self.failed.extend(self.queued.drain());
        }
    }
}

impl Renderer {
    /// Builds pipelines on a worker thread from now on; `wake` is called when one is ready.
    pub fn build_in_background(&mut self, wake: Option<Arc<dyn Fn() + Send + Sync>>) {
        self.background_builds = true;
        self.background.wake = wake;
        self.background.jobs = None;
    }

    /// Moves finished builds into the cache; returns how many arrived.
    pub(crate) fn collect_background(&mut self) -> usize {
        let finished = match self.background.finished.lock() {
            Ok(mut f) => std::mem::take(&mut *f),
            Err(_) => return 0,
        };
        let mut arrived = 0;
        for (key, generation, built) in finished {
            self.background.queued.remove(&key);
            if generation != self.background.generation {
                continue;
            }
            match built {
                Some(p) => {
                    self.pipelines.insert_lighting(key, p);
                    self.background.built += 1;
                    arrived += 1;
                }
                None => {
                    self.background.failed.insert(key);
                }
            }
        }
        self.background.ready += arrived;
        arrived
    }

    /// Whether builds finished since the last call (the frame on screen may have been drawn
    /// with the general shader: draw it again).
    pub fn take_background_ready(&mut self) -> bool {
        self.collect_background();
        std::mem::take(&mut self.background.ready) > 0
    }

    /// Whether no build is queued or running.
    #[must_use]
    pub fn background_idle(&mut self) -> bool {
        self.collect_background();
        self.background.queued.is_empty()
    }

    /// Forgets queued builds of the old template (call when the template changes).
    pub(crate) fn new_template_generation(&mut self) {
        self.background.generation += 1;
        self.background.queued.clear();
        self.background.failed.clear();
    }

    /// The pipeline of `key` when it is cached; otherwise queues it on the worker and
    /// returns None. A key whose background build failed is built here (for its error).
    pub(crate) fn lighting_or_queue(
        &mut self,
        key: &PipelineKey,
    ) -> Result<Option<Arc<LightingPipeline>>, super::RenderError> {
        if let Some(p) = self.pipelines.cached_lighting(key) {
            return Ok(Some(p));
        }
        if self.background.failed.contains(key) {
            return self.pipelines.lighting(&self.device, key).map(Some);
        }
        let job = Job {
            key: *key,
            generation: self.background.generation,
            sources: Arc::new(self.pipelines.sources.clone()),
        };
        self.background
            .queue(&self.device, &self.pipelines.frame_layout, job);
        Ok(None)
    }
}

impl Renderer {
    /// Queues the general pipelines a viewport into `target` falls back on (its sample count
    /// and MSAA 1, opaque and additive) for `scene`'s output, so the first structural edit
    /// or gesture already has them.
    pub fn prewarm_general(&mut self, scene: &super::Scene, target: &super::RenderTarget) {
        if !self.background_builds {
            return;
        }
        let srgb = scene.render.output == crate::scene::OutputEncoding::GammaCorrect;
        for samples in [target.samples, 1] {
            for additive in [false, true] {
                let key = PipelineKey {
                    shader: super::ShaderKey {
                        probe: self.probe,
                        ..super::ShaderKey::general()
                    },
                    format: target.format(srgb),
                    samples,
                    additive,
                };
                // A key that fails here is built (and reported) by the frame that needs it.
                let _ = self.lighting_or_queue(&key);
            }
        }
    }
}
