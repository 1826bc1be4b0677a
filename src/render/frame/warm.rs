//! The warmer's thread (see `device::warmer`): what it draws on its private device, with a
//! renderer of its own, and what a renderer asks of it.

use std::collections::HashSet;

use eframe::egui_wgpu::wgpu;

use super::Renderer;
use crate::render::device::gpu::Gpu;
use crate::render::device::pipeline::PipelineKey;
use crate::render::device::target::{RenderTarget, TargetKind, half_samples};
use crate::render::device::warmer::{
    Job, Wake, WarmKey, Warmer, Worker, output_key, stand_ins, warm_side,
};
use crate::render::error::RenderError;
use crate::render::passes::accumulate::GRID;
use crate::render::shaders::compose::{ShaderKey, ShaderMode};
use crate::scene::Scene;

/// The warmer's thread: a private device of the adapter named `adapter` and a renderer on
/// it, drawing each job as it comes.
fn run(adapter: &str, worker: &Worker) {
    let gpu = match Gpu::new(Some(adapter)) {
        Ok(gpu) => gpu,
        Err(e) => {
            worker.fail(format!(
                "the pipeline warmer's device could not be made ({e}): new pipelines compile \
                 as the viewport first draws them, which can hold the window for a moment"
            ));
            return;
        }
    };
    let mut renderer = gpu.renderer();
    while let Some((jobs, skipped)) = worker.next_jobs() {
        for (i, job) in jobs.iter().enumerate() {
            if worker.stopped() {
                return;
            }
            warm(&mut renderer, job, worker);
            worker.done(1 + if i == 0 { skipped } else { 0 });
        }
    }
}

impl Renderer {
    /// Draws every pipeline first on a private device of `adapter` (see `device::warmer`),
    /// starting with the general pipeline of every output and sample count; `wake` is called
    /// when something is ready. Every renderer on the device shares the warmer.
    pub fn warm_on(&self, adapter: &str, wake: Option<Wake>) {
        let adapter = adapter.to_owned();
        self.res
            .warm_with(|| Warmer::start(wake, move |worker| run(&adapter, &worker)));
    }

    /// Asks the warmer (if any) to make `scene`'s pipelines into targets of `samples` ready,
    /// drawn as this renderer draws them (through the float frame where it always does).
    pub(crate) fn request_warm(&self, scene: &Scene, samples: u32) {
        self.res.request_warm(
            scene,
            self.asset_dir.clone(),
            (samples, self.pot),
            self.linear.always,
        );
    }

    /// Whether a frame whose pipelines are not ready to draw waits instead of compiling on
    /// the queue: the viewport's frames after its first, where a warmer works.
    pub(crate) fn may_wait(&self) -> bool {
        self.background_builds && self.prepared_passes > 0 && self.res.warms()
    }

    /// [`RenderError::NotReady`] where the output pass of `scene` from a float frame of
    /// `source`'s kind would compile at its first draw (see [`Self::may_wait`]); asks the
    /// warmer for the scene's pipelines into targets of `samples` then.
    pub(crate) fn output_ready(
        &mut self,
        scene: &Scene,
        (source, samples): (TargetKind, u32),
    ) -> Result<(), RenderError> {
        let key = output_key(&scene.render.output, source, self.pot);
        if self.may_wait() && !self.res.ready(&key) {
            self.request_warm(scene, samples);
            self.missing.push(key);
            return Err(RenderError::NotReady);
        }
        Ok(())
    }

    /// The pipelines the last pass lacked (not built, or not drawn by the warmer yet).
    #[must_use]
    pub fn missing(&self) -> Vec<WarmKey> {
        self.missing.clone()
    }

    /// Whether every one of `keys` is built and ready to draw (a frame drawn with the
    /// general shader standing in can then be drawn with its own).
    #[must_use]
    pub fn all_ready(&self, keys: &[WarmKey]) -> bool {
        keys.iter().all(|k| {
            let built = match k {
                WarmKey::Lighting(key, _) => self.res.pipelines().cached_lighting(key).is_some(),
                WarmKey::Output(..) => true,
            };
            built && self.res.ready(k)
        })
    }
}

/// Draws `job` on the private device every way the viewport may, most wanted first: its
/// own pipelines culled and not, each kind of light re-shaded alone, an idle refinement
/// sample, then the general shader single-sampled, as it stands in (a general job: that
/// alone). After each draw the worker publishes every key drawn so far.
fn warm(r: &mut Renderer, job: &Job, worker: &Worker) {
    r.res.use_sources(&job.sources);
    r.set_asset_dir(job.dir.clone());
    r.linear.always = job.always_linear;
    let (w, h) = (warm_side(job.pot.0), warm_side(job.pot.1));
    let target = RenderTarget::new(r.device(), w, h, job.samples, TargetKind::Display);
    let scene = &job.scene;
    r.reshade_edits = false;
    // Every object drawn, whatever the small target shows: the viewport may see any of them.
    r.savings.outside_view = false;
    let single = RenderTarget::new(r.device(), w, h, 1, TargetKind::Display);
    // The general shader stands in single-sampled (see `request_general`).
    let whole = |r: &mut Renderer, mode: ShaderMode| {
        r.mode = mode;
        let into = if mode == ShaderMode::General {
            &single
        } else {
            &target
        };
        for cull in [true, false] {
            r.savings.cull_and_sort = cull;
            draw(r, scene, into, worker);
        }
        r.mode = ShaderMode::Specialized;
        r.savings.cull_and_sort = true;
        worker.publish(r.drawn.clone());
    };
    if job.general {
        whole(r, ShaderMode::General);
        return;
    }
    whole(r, ShaderMode::Specialized);
    // The re-shading of an edited light: the base without it, the light alone added.
    r.reshade_edits = true;
    let first_point = scene.point_lights.iter().position(|l| l.enabled);
    let first_spot = scene.spot_lights.iter().position(|l| l.enabled);
    for (point, spot) in [(first_point, None), (None, first_spot)] {
        if (point.is_none() && spot.is_none()) || worker.stopped() {
            continue;
        }
        let mut edited = scene.clone();
        if let Some(i) = point {
            edited.point_lights[i].colors.diffuse[0] += 0.001;
        }
        if let Some(i) = spot {
            edited.spot_lights[i].colors.diffuse[0] += 0.001;
        }
        draw(r, scene, &target, worker);
        draw(r, &edited, &target, worker);
        worker.publish(r.drawn.clone());
    }
    r.reshade_edits = false;
    r.reshade.forget();
    // Idle refinement's frames: one sample, half float, maps at a finer level of detail.
    if !worker.stopped() && r.refine(scene, &single, (0, GRID), true).is_ok() {
        let _ = r.device().poll(wgpu::PollType::wait_indefinitely());
        worker.publish(r.drawn.clone());
    }
    whole(r, ShaderMode::General);
}

/// Draws `scene` and waits for it (the compiles happen as the queue runs the draw), unless
/// the warmer is stopping.
fn draw(r: &mut Renderer, scene: &Scene, target: &RenderTarget, worker: &Worker) {
    if !worker.stopped() && r.render(scene, target).is_ok() {
        let _ = r.device().poll(wgpu::PollType::wait_indefinitely());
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
            (TargetKind::Half, half_samples(samples))
        } else {
            (TargetKind::Display, samples)
        };
        let key = PipelineKey {
            shader: ShaderKey {
                probe: self.probe,
                ..ShaderKey::general()
            },
            format: kind.format(srgb),
            samples: n,
            additive: false,
        };
        let mut keys = self.material_warm_keys(scene, &key);
        if linear {
            keys.push(output_key(out, TargetKind::Half, self.pot));
        }
        keys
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
        let dir = self.asset_dir.clone();
        for map in scene.maps() {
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
