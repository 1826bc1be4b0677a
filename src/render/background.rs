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
//! dropped. The worker belongs to the device's [`Resources`]; stopping it (or dropping the
//! resources) waits for the build in progress, so no compile is running in the driver when
//! the device and the process go.

use std::collections::HashSet;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use super::pipeline::{LightingPipeline, PipelineKey, build_lighting};
use super::resources::Resources;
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
    worker: Option<std::thread::JoinHandle<()>>,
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
    /// Stopped for good: nothing is queued any more, frames build what they need.
    stopped: bool,
}

impl std::fmt::Debug for Background {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Background")
            .field("queued", &self.queued.len())
            .field("built", &self.built)
            .finish_non_exhaustive()
    }
}

impl Drop for Background {
    fn drop(&mut self) {
        self.stop();
    }
}

impl Background {
    /// Queues a build; returns false when no worker takes it (stopped, or no thread).
    fn queue(&mut self, device: &wgpu::Device, layout: &wgpu::BindGroupLayout, job: Job) -> bool {
        if self.stopped {
            return false;
        }
        if !self.queued.insert(job.key) {
            return true;
        }
        if self.jobs.is_none() {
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
            let Ok(handle) = spawned else {
                // No thread: nothing is queued, frames build what they need.
                self.stopped = true;
                self.queued.clear();
                return false;
            };
            self.jobs = Some(send);
            self.worker = Some(handle);
        }
        if self.jobs.as_ref().is_some_and(|j| j.send(job).is_err()) {
            self.failed.extend(self.queued.drain());
        }
        true
    }

    /// Whether [`Self::stop`] was called (or no worker could start).
    #[must_use]
    pub const fn is_stopped(&self) -> bool {
        self.stopped && self.worker.is_none()
    }

    /// Ends the worker after the build in progress (the queued ones are dropped) and waits
    /// for it; later frames build what they need themselves.
    pub fn stop(&mut self) {
        self.stopped = true;
        self.jobs = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
        self.queued.clear();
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
        warm: Option<&super::warm::WarmKey>,
    ) -> Result<Option<Arc<LightingPipeline>>, super::RenderError> {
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

impl Renderer {
    /// Builds pipelines on a worker thread from now on; `wake` is called when one is ready.
    pub fn build_in_background(&mut self, wake: Option<Arc<dyn Fn() + Send + Sync>>) {
        self.background_builds = true;
        self.res.background().wake = wake;
    }

    /// Whether builds (or warmed pipelines) finished since the last call (the frame on
    /// screen may have been drawn with the general shader: draw it again).
    pub fn take_background_ready(&mut self) -> bool {
        self.res.collect_background();
        let warmed = self
            .res
            .warmer()
            .as_ref()
            .map_or(0, super::warm::Warmer::take_finished);
        std::mem::take(&mut self.res.background().ready) + warmed > 0
    }

    /// Whether no build is queued or running, and nothing is being made ready to draw.
    #[must_use]
    pub fn background_idle(&self) -> bool {
        self.res.collect_background();
        self.res.background().queued.is_empty()
            && self
                .res
                .warmer()
                .as_ref()
                .is_none_or(super::warm::Warmer::idle)
    }

    /// Pipelines built in the background so far.
    #[must_use]
    pub fn background_built(&self) -> usize {
        self.res.background().built
    }

    /// Queues the general pipelines a viewport into `target` falls back on (its sample count
    /// and MSAA 1, opaque and additive, both outputs), so the first structural edit, gesture
    /// or change of output already has them.
    pub fn prewarm_general(&mut self, target: &super::RenderTarget) {
        if !self.background_builds {
            return;
        }
        for (samples, srgb) in [
            (target.samples, false),
            (target.samples, true),
            (1, false),
            (1, true),
        ] {
            // Where a warmer works the viewport's stand-in is single-sampled only.
            if samples != 1 && self.res.warms() {
                continue;
            }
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
                let _ = self.res.lighting_or_queue(&key, None);
            }
        }
    }
}
