//! Lighting pipelines built on a worker thread, so a structural edit (a light added, a map
//! switched on) never stalls the editor while its specialised pipeline compiles.
//!
//! With [`crate::render::Renderer::background_builds`] on (the editor's viewport), a frame whose pipelines
//! are not all cached queues them here and is drawn with the general shader (one pipeline for
//! every scene, counts and switches from uniforms) when that one is ready; the next frame
//! after a build finishes uses the specialised pipeline. Only when the general pipeline is
//! not built yet either (the first frame) does the frame build what it needs at once. A
//! build that fails is retried in the frame, which then reports the error as before. Jobs
//! carry the template's generation: a build from a replaced template (hot reload) is
//! dropped. The worker belongs to the device's [`super::resources::Resources`]; stopping it (or dropping the
//! resources) waits for the build in progress, so no compile is running in the driver when
//! the device and the process go.

use std::collections::HashSet;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use eframe::egui_wgpu::wgpu;

use super::pipeline::{LightingPipeline, PipelineKey, build_lighting};
use crate::render::shaders::compose::ShaderSources;

type Finished = Vec<(PipelineKey, u64, Option<Arc<LightingPipeline>>)>;

pub(crate) struct Job {
    pub(crate) key: PipelineKey,
    pub(crate) generation: u64,
    pub(crate) sources: Arc<ShaderSources>,
}

/// The worker and what it has built.
#[derive(Default)]
pub struct Background {
    pub(crate) jobs: Option<mpsc::Sender<Job>>,
    pub(crate) worker: Option<std::thread::JoinHandle<()>>,
    pub(crate) finished: Arc<Mutex<Finished>>,
    pub(crate) queued: HashSet<PipelineKey>,
    pub(crate) failed: HashSet<PipelineKey>,
    pub(crate) generation: u64,
    /// Called on the worker when a build finishes (the editor asks for a repaint).
    pub(crate) wake: Option<Arc<dyn Fn() + Send + Sync>>,
    /// Builds finished since [`Renderer::take_background_ready`] was last called.
    pub(crate) ready: usize,
    /// Pipelines built in the background so far.
    pub built: usize,
    /// Stopped for good: nothing is queued any more, frames build what they need.
    pub(crate) stopped: bool,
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
    pub(crate) fn queue(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        job: Job,
    ) -> bool {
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
