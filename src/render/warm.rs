//! Pipelines made ready to draw before the viewport draws them, where the driver compiles at
//! the first draw.
//!
//! lavapipe (llvmpipe) compiles a pipeline's fragment shader for its state when the pipeline
//! is first *drawn*, not when it is created, and it does so on its queue's thread: every
//! frame queued behind that draw waits (measured here: a seven-light pipeline built in 54 ms,
//! its first draw 1.3 to 2.7 s, the viewport's frames stalled for as long, whichever thread
//! drew it). Building pipelines on a worker (`background.rs`) does not help there.
//!
//! On such an adapter (a CPU device) the resources keep a *warmer*: a private device of the
//! same adapter on a thread of its own, with its own queue. Each scene the viewport needs
//! pipelines for is drawn there first, once, into a 16×16 target of the same formats and
//! samples: with back faces culled and not, each kind of light re-shaded alone, and with the
//! general shader too. That compiles every variant the viewport will draw into Mesa's shader
//! cache, which the main device's first draw then loads (its first frame with the seven-light
//! pipeline: 123 ms, 54 of them building it, against 1700 ms with the cache off). A pipeline
//! counts as ready to draw only once the warmer has drawn its key; until then the viewport
//! draws with the general pipeline, which the warmer makes ready for every output and sample
//! count at the start. The warmer's thread runs at the lowest priority (its device's threads
//! inherit it), so compiling never takes the viewport's cores.

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use super::headless::Gpu;
use super::pipeline::PipelineKey;
use super::resources::lock;
use super::shader::{ShaderMode, ShaderSources};
use super::{RenderTarget, Renderer, TargetKind};
use crate::scene::{OutputEncoding, Scene};

/// What to make ready: a scene's frames into targets of `samples`, its images from `dir`,
/// its pipelines from `sources`.
#[derive(Clone, Debug)]
struct Job {
    scene: Scene,
    dir: Option<PathBuf>,
    samples: u32,
    sources: Arc<ShaderSources>,
    /// One of the general pipeline's jobs (never skipped for a newer one).
    general: bool,
}

/// The keys drawn on the private device so far, and whether a job is waiting or running.
#[derive(Debug, Default)]
struct Shared {
    ready: HashSet<PipelineKey>,
    busy: usize,
    /// Jobs finished since the main side last looked.
    finished: usize,
}

/// Whether the warmer was told to stop (checked between draws: a quit waits for one draw's
/// compile at most, not for a whole job).
type Stop = Arc<std::sync::atomic::AtomicBool>;

/// The private device's thread and what it has made ready.
pub struct Warmer {
    jobs: Option<mpsc::Sender<Job>>,
    thread: Option<std::thread::JoinHandle<()>>,
    shared: Arc<Mutex<Shared>>,
    stop: Stop,
    /// The last job sent (the same scene is not sent twice in a row).
    last: Option<(Scene, Option<PathBuf>, u32)>,
}

impl std::fmt::Debug for Warmer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Warmer")
            .field("running", &self.thread.is_some())
            .finish_non_exhaustive()
    }
}

impl Drop for Warmer {
    fn drop(&mut self) {
        self.stop();
    }
}

impl Warmer {
    /// A warmer on a private device of the adapter named `adapter`; `wake` is called when it
    /// made something ready. None when the thread cannot start.
    #[must_use]
    pub fn start(adapter: &str, wake: Option<Arc<dyn Fn() + Send + Sync>>) -> Option<Self> {
        let (send, receive) = mpsc::channel::<Job>();
        let shared = Arc::new(Mutex::new(Shared::default()));
        let theirs = Arc::clone(&shared);
        let stop = Stop::default();
        let stopped = Arc::clone(&stop);
        let adapter = adapter.to_owned();
        let thread = std::thread::Builder::new()
            .name("lightlab warmer".into())
            .spawn(move || {
                // Its device's threads (the queue, the rasteriser) inherit this priority.
                let _ = thread_priority::set_current_thread_priority(
                    thread_priority::ThreadPriority::Min,
                );
                let Ok(gpu) = Gpu::new(Some(&adapter)) else {
                    return;
                };
                let mut renderer = gpu.renderer();
                while let Ok(job) = receive.recv() {
                    let mut jobs = vec![job];
                    jobs.extend(receive.try_iter());
                    // Of the scenes waiting only the newest matters (the scene moved on);
                    // the general pipelines' jobs all do.
                    let newest = jobs.iter().rposition(|j| !j.general);
                    let total = jobs.len();
                    let mut index = 0;
                    jobs.retain(|j| {
                        index += 1;
                        j.general || Some(index - 1) == newest
                    });
                    let skipped = total - jobs.len();
                    for (i, job) in jobs.iter().enumerate() {
                        if stopped.load(Ordering::Relaxed) {
                            return;
                        }
                        let ready = warm(&mut renderer, job, &stopped);
                        let mut s = lock(&theirs);
                        s.ready.extend(ready);
                        s.busy = s.busy.saturating_sub(1 + if i == 0 { skipped } else { 0 });
                        s.finished += 1;
                        drop(s);
                        if let Some(w) = &wake {
                            w();
                        }
                    }
                }
            })
            .ok()?;
        Some(Self {
            jobs: Some(send),
            thread: Some(thread),
            shared,
            stop,
            last: None,
        })
    }

    /// Asks for `scene`'s pipelines into targets of `samples` to be made ready.
    pub fn request(
        &mut self,
        scene: &Scene,
        dir: Option<PathBuf>,
        samples: u32,
        sources: &Arc<ShaderSources>,
    ) {
        let wanted = (scene.clone(), dir.clone(), samples);
        if self.last.as_ref() == Some(&wanted) {
            return;
        }
        let Some(jobs) = &self.jobs else { return };
        let job = Job {
            scene: scene.clone(),
            dir,
            samples,
            sources: Arc::clone(sources),
            general: false,
        };
        if jobs.send(job).is_ok() {
            lock(&self.shared).busy += 1;
            self.last = Some(wanted);
        }
    }

    /// Asks for the general pipeline of every output and sample count to be made ready.
    pub fn request_general(&mut self, sample_counts: &[u32], sources: &Arc<ShaderSources>) {
        let Some(jobs) = &self.jobs else { return };
        // The viewport's first: its default count (4) and the reduced frame's (1).
        let mut counts = sample_counts.to_vec();
        counts.sort_by_key(|&n| (n != 4, n != 1, n));
        for &samples in &counts {
            for output in [OutputEncoding::Classic, OutputEncoding::GammaCorrect] {
                let mut scene = crate::scene::preset::default_scene();
                scene.render.output.encoding = output;
                let job = Job {
                    scene,
                    dir: None,
                    samples,
                    sources: Arc::clone(sources),
                    general: true,
                };
                if jobs.send(job).is_ok() {
                    lock(&self.shared).busy += 1;
                }
            }
        }
    }

    /// Whether `key` was drawn on the private device (its first draw here costs no compile).
    #[must_use]
    pub fn is_ready(&self, key: &PipelineKey) -> bool {
        lock(&self.shared).ready.contains(key)
    }

    /// Whether no job is waiting or running.
    #[must_use]
    pub fn idle(&self) -> bool {
        lock(&self.shared).busy == 0
    }

    /// How many jobs finished since the last call.
    #[must_use]
    pub fn take_finished(&self) -> usize {
        std::mem::take(&mut lock(&self.shared).finished)
    }

    /// Ends the thread after the draw in progress and waits for it.
    pub fn stop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        self.jobs = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    /// The shader files changed: what was made ready from the old ones is not.
    pub fn forget(&mut self) {
        lock(&self.shared).ready.clear();
        self.last = None;
    }
}

/// Draws `job` on the private device every way the viewport may: culled and not, each kind
/// of light re-shaded alone, the general shader (a general job: that alone); returns the
/// keys it drew.
fn warm(r: &mut Renderer, job: &Job, stop: &AtomicBool) -> HashSet<PipelineKey> {
    r.res.use_sources(&job.sources);
    r.set_asset_dir(job.dir.clone());
    let target = RenderTarget::new(r.device(), 16, 16, job.samples, TargetKind::Display);
    let scene = &job.scene;
    r.reshade_edits = false;
    let modes: &[ShaderMode] = if job.general {
        &[ShaderMode::General]
    } else {
        &[ShaderMode::Specialized, ShaderMode::General]
    };
    for &mode in modes {
        r.mode = mode;
        for cull in [true, false] {
            r.cull_and_sort = cull;
            draw(r, scene, &target, stop);
        }
    }
    r.mode = ShaderMode::Specialized;
    r.cull_and_sort = true;
    if job.general {
        return r.res.pipelines().keys();
    }
    // The re-shading of an edited light: the base without it, the light alone added.
    r.reshade_edits = true;
    let first_point = scene.point_lights.iter().position(|l| l.enabled);
    let first_spot = scene.spot_lights.iter().position(|l| l.enabled);
    for (point, spot) in [(first_point, None), (None, first_spot)] {
        if (point.is_none() && spot.is_none()) || stop.load(Ordering::Relaxed) {
            continue;
        }
        let mut edited = scene.clone();
        if let Some(i) = point {
            edited.point_lights[i].colors.diffuse[0] += 0.001;
        }
        if let Some(i) = spot {
            edited.spot_lights[i].colors.diffuse[0] += 0.001;
        }
        draw(r, scene, &target, stop);
        draw(r, &edited, &target, stop);
    }
    r.reshade_edits = false;
    r.reshade.forget();
    r.res.pipelines().keys()
}

/// Draws `scene` and waits for it (the compiles happen as the queue runs the draw), unless
/// the warmer is stopping.
fn draw(r: &mut Renderer, scene: &Scene, target: &RenderTarget, stop: &AtomicBool) {
    if !stop.load(Ordering::Relaxed) && r.render(scene, target).is_ok() {
        let _ = r.device().poll(super::wgpu::PollType::wait_indefinitely());
    }
}

impl Renderer {
    /// Where the warmer runs: draws one general pipeline that the warmer made ready but this
    /// device never drew, for `scene` into a tiny target of one of `samples` (the viewport's
    /// count and the reduced frame's 1), both outputs; `primed` holds those drawn. The first
    /// draw of a warmed pipeline still loads it from the shader cache (about 100 ms for the
    /// general shader here): done while the editor is idle, it is not paid by the first edit
    /// that falls back on it. Returns whether it drew (one pipeline a call, none when nothing
    /// is left or there is no warmer).
    pub fn prime_general(
        &mut self,
        scene: &Scene,
        samples: &[u32],
        primed: &mut HashSet<PipelineKey>,
    ) -> bool {
        if self.res.warmer().is_none() {
            return false;
        }
        for &n in samples {
            for output in [OutputEncoding::Classic, OutputEncoding::GammaCorrect] {
                let key = PipelineKey {
                    shader: super::ShaderKey {
                        probe: self.probe,
                        ..super::ShaderKey::general()
                    },
                    format: TargetKind::Display.format(output == OutputEncoding::GammaCorrect),
                    samples: n,
                    additive: false,
                };
                let built = self.res.pipelines().cached_lighting(&key).is_some();
                if primed.contains(&key) || !built || !self.res.drawable(&key) {
                    continue;
                }
                let target = RenderTarget::new(self.device(), 16, 16, n, TargetKind::Display);
                let mut r = self.sibling();
                r.mode = ShaderMode::General;
                let mut s = scene.clone();
                s.render.output.encoding = output;
                let _ = r.render(&s, &target);
                primed.insert(key);
                return true;
            }
        }
        false
    }
}

impl Renderer {
    /// Where the warmer runs (a CPU adapter, where the editor's idle frames are few and
    /// dear): loads one of `scene`'s maps in the encoding it does not use yet (see
    /// `TextureCache::load_quietly`); returns whether it loaded one (one a call). Call while
    /// the editor is idle.
    pub fn prime_textures(&mut self, scene: &Scene) -> bool {
        if self.res.warmer().is_none() {
            return false;
        }
        let m = &scene.material;
        let dir = self.asset_dir.clone();
        for map in [&m.diffuse_map, &m.specular_map, &m.emission_map] {
            if !map.is_texture() {
                continue;
            }
            for srgb in [false, true] {
                let mut textures = self.res.textures();
                if !textures.has(map, dir.as_deref(), srgb) {
                    textures.load_quietly(
                        &self.res.device,
                        &self.res.queue,
                        map,
                        dir.as_deref(),
                        srgb,
                    );
                    return true;
                }
            }
        }
        false
    }
}
