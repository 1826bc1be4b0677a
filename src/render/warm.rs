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
use crate::scene::{OutputEncoding, Scene, ViewTransform};

/// A pipeline the main device may draw without a compile once the warmer drew it: a
/// lighting pipeline, or the output pass of a view transform into a display format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WarmKey {
    /// A lighting pipeline and the shapes of the maps it was drawn with (diffuse, specular,
    /// emission; None where unbound): llvmpipe compiles a pipeline once per shape of its
    /// textures, so a pipeline warmed with the classic look's maps is not ready for the
    /// gamma-correct look's sRGB ones.
    Lighting(PipelineKey, [Option<super::texture::TextureShape>; 3]),
    /// The output pass of a transform writing a format, from a float frame of a format
    /// whose sides are (or are not) powers of two (the frame is a texture it samples: the
    /// live frame's half floats, refinement's mean in f32).
    Output(
        super::wgpu::TextureFormat,
        ViewTransform,
        (super::wgpu::TextureFormat, (bool, bool)),
    ),
}

/// Whether each side of `target` is a power of two.
#[must_use]
pub fn pot(target: &RenderTarget) -> (bool, bool) {
    (
        target.width.is_power_of_two(),
        target.height.is_power_of_two(),
    )
}

/// The side of the warmer's tiny targets: a power of two or not, as the viewport's.
const fn warm_side(pot: bool) -> u32 {
    if pot { 16 } else { 18 }
}

/// The scenes whose general pipelines stand in while a scene's own are made ready: the
/// default scene in both encodings, and scene-linear in both with every view transform (each
/// transform's output pass is a pipeline of its own).
#[must_use]
pub fn stand_ins() -> Vec<Scene> {
    let mut scenes = Vec::new();
    for encoding in [OutputEncoding::Classic, OutputEncoding::GammaCorrect] {
        let mut scene = crate::scene::preset::default_scene();
        scene.render.output.encoding = encoding;
        scenes.push(scene.clone());
        for transform in ViewTransform::ALL {
            let mut linear = scene.clone();
            linear.render.output.view_transform = transform;
            // Clamp is scene-linear only with an exposure.
            linear.render.output.exposure_ev = if transform == ViewTransform::Clamp {
                1.0
            } else {
                0.0
            };
            scenes.push(linear);
        }
    }
    scenes
}

/// What to make ready: a scene's frames into targets of `samples`, its images from `dir`,
/// its pipelines from `sources`.
#[derive(Clone, Debug)]
struct Job {
    scene: Scene,
    dir: Option<PathBuf>,
    samples: u32,
    /// Whether the viewport's sides are powers of two (the warmer's targets follow).
    pot: (bool, bool),
    /// Drawn through the float frame whatever the output (the light range measures it).
    always_linear: bool,
    sources: Arc<ShaderSources>,
    /// One of the general pipeline's jobs (never skipped for a newer one).
    general: bool,
}

/// The keys drawn on the private device so far, and whether a job is waiting or running.
#[derive(Debug, Default)]
struct Shared {
    ready: HashSet<WarmKey>,
    busy: usize,
    /// Draws finished since the main side last looked.
    finished: usize,
    /// Why the private device could not be made (then nothing waits for it: the main
    /// device draws every pipeline first itself, as without a warmer).
    failed: Option<String>,
    /// The failure, until the main side took it to tell the user.
    unreported: Option<String>,
}

/// Whether the warmer was told to stop (checked between draws: a quit waits for one draw's
/// compile at most, not for a whole job).
type Stop = Arc<std::sync::atomic::AtomicBool>;

/// A job's scene, image folder, (samples, power-of-two sides) and float-frame switch.
type Wanted = (Scene, Option<PathBuf>, (u32, (bool, bool)), bool);

/// The private device's thread and what it has made ready.
pub struct Warmer {
    jobs: Option<mpsc::Sender<Job>>,
    thread: Option<std::thread::JoinHandle<()>>,
    shared: Arc<Mutex<Shared>>,
    stop: Stop,
    /// The last job sent (the same scene is not sent twice in a row).
    last: Option<Wanted>,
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
                let gpu = match Gpu::new(Some(&adapter)) {
                    Ok(gpu) => gpu,
                    Err(e) => {
                        let why = format!(
                            "the pipeline warmer's device could not be made ({e}): new \
                             pipelines compile as the viewport first draws them, which \
                             can hold the window for a moment"
                        );
                        let mut s = lock(&theirs);
                        s.failed = Some(why.clone());
                        s.unreported = Some(why);
                        s.busy = 0;
                        drop(s);
                        if let Some(w) = &wake {
                            w();
                        }
                        return;
                    }
                };
                let mut renderer = gpu.renderer();
                while let Ok(job) = receive.recv() {
                    let mut jobs = vec![job];
                    jobs.extend(receive.try_iter());
                    // Of the scenes waiting for one kind of target only the newest matters
                    // (the scene moved on); the general pipelines' jobs all do.
                    let total = jobs.len();
                    let shape = |j: &Job| (j.samples, j.pot, j.always_linear);
                    let superseded: Vec<bool> = (0..total)
                        .map(|i| {
                            !jobs[i].general
                                && jobs[i + 1..]
                                    .iter()
                                    .any(|later| !later.general && shape(later) == shape(&jobs[i]))
                        })
                        .collect();
                    let mut index = 0;
                    jobs.retain(|_| {
                        index += 1;
                        !superseded[index - 1]
                    });
                    let skipped = total - jobs.len();
                    for (i, job) in jobs.iter().enumerate() {
                        if stopped.load(Ordering::Relaxed) {
                            return;
                        }
                        // Each draw's pipelines count as ready as soon as it is done, so
                        // the viewport takes the first (its own frame's) without waiting
                        // for the rest of the job.
                        let mut publish = |ready: HashSet<WarmKey>| {
                            let mut s = lock(&theirs);
                            let new = ready.difference(&s.ready).count();
                            s.ready.extend(ready);
                            s.finished += usize::from(new > 0);
                            drop(s);
                            if new > 0
                                && let Some(w) = &wake
                            {
                                w();
                            }
                        };
                        warm(&mut renderer, job, &stopped, &mut publish);
                        let mut s = lock(&theirs);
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
        (samples, pot): (u32, (bool, bool)),
        always_linear: bool,
        sources: &Arc<ShaderSources>,
    ) {
        let wanted = (scene.clone(), dir.clone(), (samples, pot), always_linear);
        if self.last.as_ref() == Some(&wanted) {
            return;
        }
        let Some(jobs) = &self.jobs else { return };
        let job = Job {
            scene: scene.clone(),
            dir,
            samples,
            pot,
            always_linear,
            sources: Arc::clone(sources),
            general: false,
        };
        if jobs.send(job).is_ok() {
            lock(&self.shared).busy += 1;
            self.last = Some(wanted);
        }
    }

    /// Asks for the general pipeline of every stand-in scene ([`stand_ins`]) to be made
    /// ready, single-sampled: the viewport draws a stand-in smaller and with one sample (it
    /// costs a full frame several times over).
    pub fn request_general(&mut self, sources: &Arc<ShaderSources>) {
        let Some(jobs) = &self.jobs else { return };
        for scene in stand_ins() {
            let job = Job {
                scene,
                dir: None,
                samples: 1,
                // A window's viewport is seldom a power of two wide or high.
                pot: (false, false),
                always_linear: false,
                sources: Arc::clone(sources),
                general: true,
            };
            if jobs.send(job).is_ok() {
                lock(&self.shared).busy += 1;
            }
        }
    }

    /// Whether `key` was drawn on the private device (its first draw here costs no compile),
    /// or the private device could not be made (nothing will ever be drawn there first).
    #[must_use]
    pub fn is_ready(&self, key: &WarmKey) -> bool {
        let s = lock(&self.shared);
        s.failed.is_some() || s.ready.contains(key)
    }

    /// Whether the warmer draws pipelines first (its device was made, or is being made).
    #[must_use]
    pub fn works(&self) -> bool {
        lock(&self.shared).failed.is_none()
    }

    /// Why the warmer could not start, once (for the editor's messages).
    #[must_use]
    pub fn take_problem(&self) -> Option<String> {
        lock(&self.shared).unreported.take()
    }

    /// Whether no job is waiting or running (none ever runs once the device failed, even
    /// one counted as it failed).
    #[must_use]
    pub fn idle(&self) -> bool {
        let s = lock(&self.shared);
        s.busy == 0 || s.failed.is_some()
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

/// Draws `job` on the private device every way the viewport may, most wanted first: its
/// own pipelines culled and not, each kind of light re-shaded alone, an idle refinement
/// sample, then the general shader single-sampled, as it stands in (a general job: that
/// alone). After each draw `publish` gets every key drawn so far.
fn warm(r: &mut Renderer, job: &Job, stop: &AtomicBool, publish: &mut dyn FnMut(HashSet<WarmKey>)) {
    r.res.use_sources(&job.sources);
    r.set_asset_dir(job.dir.clone());
    r.linear.always = job.always_linear;
    let (w, h) = (warm_side(job.pot.0), warm_side(job.pot.1));
    let target = RenderTarget::new(r.device(), w, h, job.samples, TargetKind::Display);
    let scene = &job.scene;
    r.reshade_edits = false;
    let single = RenderTarget::new(r.device(), w, h, 1, TargetKind::Display);
    // The general shader stands in single-sampled (see `request_general`).
    let whole = |r: &mut Renderer, mode: ShaderMode, publish: &mut dyn FnMut(_)| {
        r.mode = mode;
        let into = if mode == ShaderMode::General {
            &single
        } else {
            &target
        };
        for cull in [true, false] {
            r.cull_and_sort = cull;
            draw(r, scene, into, stop);
        }
        r.mode = ShaderMode::Specialized;
        r.cull_and_sort = true;
        publish(r.drawn.clone());
    };
    if job.general {
        whole(r, ShaderMode::General, publish);
        return;
    }
    whole(r, ShaderMode::Specialized, publish);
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
        publish(r.drawn.clone());
    }
    r.reshade_edits = false;
    r.reshade.forget();
    // Idle refinement's frames: one sample, half float, maps at a finer level of detail.
    if !stop.load(Ordering::Relaxed)
        && r.refine(scene, &single, (0, super::refine::GRID), true)
            .is_ok()
    {
        let _ = r.device().poll(super::wgpu::PollType::wait_indefinitely());
        publish(r.drawn.clone());
    }
    whole(r, ShaderMode::General, publish);
}

/// Draws `scene` and waits for it (the compiles happen as the queue runs the draw), unless
/// the warmer is stopping.
fn draw(r: &mut Renderer, scene: &Scene, target: &RenderTarget, stop: &AtomicBool) {
    if !stop.load(Ordering::Relaxed) && r.render(scene, target).is_ok() {
        let _ = r.device().poll(super::wgpu::PollType::wait_indefinitely());
    }
}

impl Renderer {
    /// Where the warmer runs: draws one stand-in ([`stand_ins`]) that the warmer made ready
    /// but this device never drew, with `scene`'s maps, into a tiny target of one of
    /// `samples` (the viewport's count and the reduced frame's 1); `primed` holds those drawn
    /// (by index and samples). The first draw of a warmed pipeline still loads it from the
    /// shader cache (about 100 ms for the general shader here): done while the editor is
    /// idle, it is not paid by the first edit that falls back on it. Returns whether it drew
    /// (one a call, none when nothing is left or there is no warmer).
    pub fn prime_general(
        &mut self,
        scene: &Scene,
        samples: &[u32],
        primed: &mut HashSet<(usize, u32)>,
    ) -> bool {
        if !self.res.warms() {
            return false;
        }
        for &n in samples {
            for (i, stand_in) in stand_ins().into_iter().enumerate() {
                if primed.contains(&(i, n)) {
                    continue;
                }
                let mut s = scene.clone();
                s.render.output = stand_in.render.output;
                let keys = self.stand_in_keys(&s, n);
                let built = keys.iter().all(|k| match k {
                    WarmKey::Lighting(k, _) => self.res.pipelines().cached_lighting(k).is_some(),
                    WarmKey::Output(..) => true,
                });
                if !built || !keys.iter().all(|k| self.res.ready(k)) {
                    continue;
                }
                let (w, h) = (warm_side(self.pot.0), warm_side(self.pot.1));
                let target = RenderTarget::new(self.device(), w, h, n, TargetKind::Display);
                let mut r = self.sibling();
                r.mode = ShaderMode::General;
                let _ = r.render(&s, &target);
                primed.insert((i, n));
                return true;
            }
        }
        false
    }

    /// The keys the general shader's frame of `scene` into a display target of `samples`
    /// draws: its lighting pipeline and, for a scene-linear output, the output pass.
    fn stand_in_keys(&self, scene: &Scene, samples: u32) -> Vec<WarmKey> {
        let out = &scene.render.output;
        let linear = out.is_linear();
        let srgb = out.is_srgb();
        let (kind, n) = if linear {
            (TargetKind::Half, super::target::half_samples(samples))
        } else {
            (TargetKind::Display, samples)
        };
        let key = PipelineKey {
            shader: super::ShaderKey {
                probe: self.probe,
                ..super::ShaderKey::general()
            },
            format: kind.format(srgb),
            samples: n,
            additive: false,
        };
        let mut keys = vec![self.warm_key(scene, &key)];
        if linear {
            keys.push(output_key(out, TargetKind::Half, self.pot));
        }
        keys
    }
}

/// The output pass `out` draws with from a frame of `source`'s format and `pot` sides.
#[must_use]
pub fn output_key(out: &crate::scene::Output, source: TargetKind, pot: (bool, bool)) -> WarmKey {
    let srgb = out.is_srgb() && out.view_transform.is_encoded();
    WarmKey::Output(
        TargetKind::Display.format(srgb),
        out.view_transform,
        (source.format(false), pot),
    )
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
