//! The frame: [`Renderer`], one target's frames as the sequence of passes.
//!
//! [`Renderer::render`] draws a scene into a [`RenderTarget`]: it sanitizes the scene, prepares
//! the scene pass (`prepare`: converted to GPU values, camera-relative, its pipelines picked and
//! its maps bound), records it, then the output pass where the frame is scene-linear. An edit of
//! one light re-shades only that light (`reshade`); an idle view refines toward the reference
//! (`refine`); pipelines are built in the background (`background`) and made ready on the
//! warmer's device first (`warm`). It owns every per-target wgpu object; the device's are its
//! shared [`Resources`] (`device::gpu::Gpu` makes a device without a window; eframe lends its
//! own).

mod background;
mod prepare;
mod refine;
mod reshade;
mod warm;

use std::path::PathBuf;
use std::sync::Arc;

use eframe::egui_wgpu::wgpu;
use glam::DMat4;

use crate::render::device::gpu::{Gpu, sample_counts};
use crate::render::device::pipeline::PipelineKey;
use crate::render::device::resources::Resources;
use crate::render::device::target::{RenderTarget, TargetKind, half_samples};
use crate::render::device::texture::Thumbnail;
use crate::render::device::warmer::{WarmKey, output_key, pot};
use crate::render::error::{RenderError, validated};
use crate::render::passes::accumulate::Refinement;
use crate::render::passes::output::{Linear, LinearFrame};
use crate::render::passes::reshade::Reshade;
use crate::render::passes::scene::{self as scene_pass, FrameData, FrameInfo, Shape};
use crate::render::shaders::compose::{Probe, ShaderKey, ShaderMode, ShaderSources, coverage_keys};
use crate::render::visibility::View;
use crate::render::visibility::draw_order::Savings;
use crate::scene::Scene;

/// Draws scenes into targets: one target's frames (its buffers and re-shade base) on the
/// device's shared [`Resources`].
#[derive(Debug)]
pub struct Renderer {
    res: Arc<Resources>,
    frame: FrameData,
    asset_dir: Option<PathBuf>,
    /// How the lighting shader is specialised (default: text composition).
    pub mode: ShaderMode,
    /// What the lighting shader writes (default: the colour).
    pub probe: Probe,
    /// The most memory a whole image read back from the GPU may take (default 2 GiB): a
    /// screenshot larger than this fails with a message instead of exhausting memory.
    pub image_budget_bytes: u64,
    /// The work passes save without changing a pixel: back faces of closed objects culled,
    /// front to back, objects outside the view left out (default all, see `draw_order`;
    /// off only to measure it, and outside the view in the warmer, which draws every
    /// object's pipeline whatever its small target shows).
    pub savings: Savings,
    /// Re-shade only the edited light when a frame differs from the last in one light
    /// (default false: the editor's viewport turns it on; see `reshade`).
    pub reshade_edits: bool,
    /// The re-shading cache.
    pub reshade: Reshade,
    /// The most of the frame's height a light cube near the eye may fill: it is drawn
    /// smaller (default None: the lecture's cubes, as exports draw them; the editor's
    /// viewport sets `gpu_types::NEAR_CUBE_SHARE`).
    pub near_cube_share: Option<f64>,
    /// Build missing pipelines on a worker and draw with the general shader meanwhile
    /// (default false; the editor's viewport turns it on, see `background`).
    pub background_builds: bool,
    /// Passes drawn with the general shader while their own pipelines were built.
    pub fallback_passes: u64,
    /// Whether the general shader may stand in for pipelines not ready yet (default
    /// allowed; the viewport asks without first, then draws the stand-in smaller: the
    /// general shader costs a full frame several times over).
    pub stand_ins: StandIns,
    /// Passes prepared so far (after the first, a frame whose pipelines are not ready to
    /// draw is not drawn: [`RenderError::NotReady`]).
    prepared_passes: u64,
    /// Every pipeline (with its maps' shapes) this renderer has drawn: what the warmer's
    /// renderer reports as ready.
    pub(crate) drawn: std::collections::HashSet<WarmKey>,
    /// The pipelines the last pass lacked (not built, or not drawn by the warmer yet).
    pub(crate) missing: Vec<WarmKey>,
    /// Whether the sides of the last target drawn are powers of two (passes that sample a
    /// frame-sized texture compile per shape of it, see `warm`).
    pot: (bool, bool),
    /// The aspect ratio of the last frame drawn (its pipelines depend on what is in view).
    aspect: f64,
    /// The scene-linear frame and whether every frame goes through it.
    pub linear: Linear,
    /// Idle refinement's frames (made on the first [`Self::refine`]).
    refinement: Option<Refinement>,
    /// Added to the maps' level of detail in the next prepared pass (refinement's −log2 n).
    lod_bias: f32,
    /// The image loads on the worker that had ended, and the texture generation, when last
    /// asked (see [`Self::take_images_loaded`]).
    image_loads_seen: (u64, u64),
}

/// Whether the general shader may stand in for a pass's pipelines not ready to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandIns {
    /// It may (or the pass builds what it needs, where nothing waits for a warmer).
    Allowed,
    /// It may not, where a warmer works: the pass is `NotReady` instead.
    Refused,
}

impl Renderer {
    /// A renderer on `device`, with resources of its own; `sample_counts` are the MSAA
    /// counts the adapter supports for the display format (see [`sample_counts`]).
    #[must_use]
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, sample_counts: Vec<u32>) -> Self {
        Self::on(Resources::new(device, queue, sample_counts))
    }

    /// A renderer of its own targets and frames on the device's shared `res`.
    #[must_use]
    pub fn on(res: Arc<Resources>) -> Self {
        let frame = FrameData::new(&res);
        Self {
            res,
            frame,
            asset_dir: None,
            mode: ShaderMode::Specialized,
            probe: Probe::Color,
            image_budget_bytes: 2 << 30,
            savings: Savings::ALL,
            reshade_edits: false,
            near_cube_share: None,
            reshade: Reshade::default(),
            background_builds: false,
            fallback_passes: 0,
            stand_ins: StandIns::Allowed,
            prepared_passes: 0,
            drawn: std::collections::HashSet::new(),
            missing: Vec::new(),
            pot: (false, false),
            image_loads_seen: (0, 0),
            aspect: 4.0 / 3.0,
            linear: Linear::default(),
            refinement: None,
            lod_bias: 0.0,
        }
    }

    /// Another renderer on the same resources, with this one's folder and options, its
    /// own buffers and no re-shade base or background builds (it draws whole frames).
    #[must_use]
    pub fn sibling(&self) -> Self {
        let mut other = Self::on(Arc::clone(&self.res));
        other.follow(self);
        other
    }

    /// Takes `other`'s folder and the options that shape a whole frame (shader mode, probe,
    /// savings, the image budget).
    pub fn follow(&mut self, other: &Self) {
        self.asset_dir.clone_from(&other.asset_dir);
        self.mode = other.mode;
        self.probe = other.probe;
        self.image_budget_bytes = other.image_budget_bytes;
        self.savings = other.savings;
    }

    /// The device's shared resources.
    #[must_use]
    pub const fn resources(&self) -> &Arc<Resources> {
        &self.res
    }

    /// The device.
    #[must_use]
    pub fn device(&self) -> &wgpu::Device {
        &self.res.device
    }

    /// The queue.
    #[must_use]
    pub fn queue(&self) -> &wgpu::Queue {
        &self.res.queue
    }

    /// The folder relative image paths start from (the preset's folder). The texture cache
    /// is keyed by the resolved path, so renderers with other folders share it.
    pub fn set_asset_dir(&mut self, dir: Option<PathBuf>) {
        self.asset_dir = dir;
    }

    /// Reads image files again on the next frame (every renderer on the device); on the
    /// worker where this renderer never waits, each texture staying until its file is in.
    pub fn reload_textures(&mut self) {
        let (device, queue) = (&self.res.device, &self.res.queue);
        let mut textures = self.res.textures();
        if !(self.background_builds && textures.reread_files_queued(device, queue)) {
            textures.forget_files();
        }
        drop(textures);
        self.forget_frames();
    }

    /// Re-reads one image file now and uploads it in place of its texture (on the worker
    /// where this renderer never waits: then the error of a file whose header reads is
    /// reported with the texture problems). When the file cannot be read (deleted, half
    /// written, not an image) the last good texture stays and the error is returned.
    /// Returns Ok(false) when no map uses the file.
    pub fn reload_texture_file(
        &mut self,
        path: &std::path::Path,
    ) -> Result<bool, crate::texels::TextureError> {
        let (device, queue) = (&self.res.device, &self.res.queue);
        if self.background_builds {
            // Read on the worker: the frame is drawn again when it is there.
            return self.res.textures().reload_file_queued(device, queue, path);
        }
        let reloaded = self.res.textures().reload_file(device, queue, path)?;
        if reloaded {
            self.forget_frames();
        }
        Ok(reloaded)
    }

    /// Whether image files came in since the last call, loaded on the worker or read again
    /// (the frame on screen drew their stand-ins or old texels: draw it again).
    pub fn take_images_loaded(&mut self) -> bool {
        let mut textures = self.res.textures();
        let seen = (
            textures.collect(&self.res.device, &self.res.queue),
            textures.generation(),
        );
        drop(textures);
        let loaded = seen != self.image_loads_seen;
        self.image_loads_seen = seen;
        if loaded {
            self.forget_frames();
        }
        loaded
    }

    /// How many image files were read on the thread that asked for them, and how many on
    /// the worker (see `TextureCache::files_read`).
    #[must_use]
    pub fn image_files_read(&self) -> (u64, u64) {
        self.res.textures().files_read()
    }

    /// Whether image files are loading on the worker.
    #[must_use]
    pub fn images_loading(&self) -> bool {
        self.res.textures().loading()
    }

    /// The small picture of a texture map's image, its load queued if it has none yet.
    #[must_use]
    pub fn map_thumbnail(&self, map: &crate::scene::Map, srgb: bool) -> Thumbnail {
        self.res.textures().thumbnail(
            &self.res.device,
            &self.res.queue,
            map,
            self.asset_dir.as_deref(),
            srgb,
        )
    }

    /// A model's mesh was loaded or read again: earlier frames show it as it was.
    pub fn models_changed(&mut self) {
        self.forget_frames();
    }

    /// Forgets what the next frame could reuse of earlier ones (the re-shading base), after
    /// something outside the scene changed: a texture or the shader.
    fn forget_frames(&mut self) {
        self.reshade.forget();
    }

    /// How many times image files were read again: what else shows them (thumbnails) reads
    /// them again when this changes.
    #[must_use]
    pub fn texture_generation(&self) -> u64 {
        self.res.textures().generation()
    }

    /// Messages about maps that failed to load (shown as a magenta checker) since last asked.
    pub fn take_texture_problems(&mut self) -> Vec<String> {
        self.res.textures().take_problems()
    }

    /// The sample count actually used for a requested one: the largest supported count not
    /// above it.
    #[must_use]
    pub fn supported_samples(&self, requested: u32) -> u32 {
        self.res
            .sample_counts()
            .iter()
            .copied()
            .filter(|&n| n <= requested.max(1))
            .max()
            .unwrap_or(1)
    }

    /// Every supported sample count.
    #[must_use]
    pub fn sample_counts(&self) -> &[u32] {
        self.res.sample_counts()
    }

    /// How many lighting pipelines are cached.
    #[must_use]
    pub fn cached_pipelines(&self) -> usize {
        self.res.pipelines().cached()
    }

    /// Replaces the lighting template (hot reload); the other shader files stay. See
    /// [`Self::set_shader_sources`].
    pub fn set_lighting_template(
        &mut self,
        template: String,
        scene: &Scene,
        target: &RenderTarget,
    ) -> Result<(), RenderError> {
        let sources = ShaderSources {
            lighting: template,
            ..self.shader_sources().as_ref().clone()
        };
        self.set_shader_sources(sources, scene, target)
    }

    /// Replaces the shader files (hot reload). The new files must build `scene`'s pipeline,
    /// and `scene`'s shader, every key of [`coverage_keys`] and the light cubes'
    /// shader must compose and validate (so a block the scene does not use is checked too);
    /// if one fails, the old files and their pipelines stay and the error, naming the file,
    /// line and column, is returned.
    pub fn set_shader_sources(
        &mut self,
        sources: ShaderSources,
        scene: &Scene,
        target: &RenderTarget,
    ) -> Result<(), RenderError> {
        let current = self.pipeline_key(&scene.sanitized(), target);
        let mut keys = vec![current];
        keys.extend(
            coverage_keys()
                .into_iter()
                .map(|shader| PipelineKey { shader, ..current }),
        );
        self.res
            .pipelines()
            .try_sources(&self.res.device, sources, &keys)?;
        self.res.new_template_generation();
        self.res.rewarm();
        self.forget_frames();
        Ok(())
    }

    /// The lighting shader key `scene`'s frames use (the scene is sanitized first).
    #[must_use]
    pub fn shader_key(&self, scene: &Scene) -> ShaderKey {
        ShaderKey {
            probe: self.probe,
            ..ShaderKey::for_scene(&scene.sanitized(), self.mode)
        }
    }

    /// The shader files in use (the embedded ones, or the last good hot reload).
    #[must_use]
    pub fn shader_sources(&self) -> Arc<ShaderSources> {
        Arc::clone(&self.res.pipelines().sources)
    }

    /// The key a sanitized scene's frame into `target` uses (its float frame's format and
    /// samples where it has one).
    fn pipeline_key(&self, scene: &Scene, target: &RenderTarget) -> PipelineKey {
        let srgb = scene.render.output.is_srgb();
        let linear = (scene.render.output.is_linear() || self.linear.always)
            && target.kind == TargetKind::Display;
        let (format, samples) = if linear {
            (TargetKind::Half.format(srgb), half_samples(target.samples))
        } else {
            (target.format(srgb), target.samples)
        };
        PipelineKey {
            shader: ShaderKey {
                probe: self.probe,
                ..ShaderKey::for_scene(scene, self.mode)
            },
            format,
            samples,
            additive: false,
        }
    }

    /// Draws `scene` into `target` and submits the work (re-shading only an edited light when
    /// [`Self::reshade_edits`] is on).
    pub fn render(
        &mut self,
        scene: &Scene,
        target: &RenderTarget,
    ) -> Result<FrameInfo, RenderError> {
        self.missing.clear();
        let device = self.res.device.clone();
        validated(&device, || {
            if self.reshade_edits {
                self.render_reshaded(scene, target)
            } else {
                let mut encoder =
                    self.res
                        .device
                        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                            label: Some("lightlab frame"),
                        });
                let info = self.encode(scene, target, &mut encoder, DMat4::IDENTITY, None, None);
                self.res.queue.submit([encoder.finish()]);
                info
            }
        })
    }

    /// Records the frame of `scene` into `encoder`. `tile` restricts the projection to a
    /// part of a larger frame whose aspect ratio is `full_aspect` (None: the target's own);
    /// `timestamps` brackets the pass with two timestamp queries.
    pub fn encode(
        &mut self,
        scene: &Scene,
        target: &RenderTarget,
        encoder: &mut wgpu::CommandEncoder,
        tile: DMat4,
        full_aspect: Option<f64>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> Result<FrameInfo, RenderError> {
        let scene = scene.sanitized();
        self.pot = pot(target);
        let srgb = scene.render.output.is_srgb();
        let aspect = full_aspect.unwrap_or(f64::from(target.width) / f64::from(target.height));
        self.aspect = aspect;
        let linear = (scene.render.output.is_linear() || self.linear.always)
            && target.kind == TargetKind::Display;
        if linear {
            self.output_ready(&scene, (TargetKind::Half, target.samples))?;
            self.linear_frame_for(target);
        }
        self.linear.used = linear;
        let drawn = match (&self.linear.frame, linear) {
            (Some(frame), true) => &frame.target,
            _ => target,
        };
        let shape = Shape {
            format: drawn.format(srgb),
            samples: drawn.samples,
            additive: false,
        };
        let view = View::new(&scene, aspect, tile);
        let plan = self.prepare(&scene, shape, &view)?;
        let drawn = match (&self.linear.frame, linear) {
            (Some(frame), true) => &frame.target,
            _ => target,
        };
        let mut pass = scene_pass::begin(encoder, drawn, srgb, scene.background, timestamps);
        scene_pass::record(&mut pass, &plan, &self.frame, &self.res.vertices, true);
        drop(pass);
        if let (Some(frame), true) = (&self.linear.frame, linear) {
            frame.encode_output(
                &self.res,
                encoder,
                target,
                &scene.render.output,
                self.linear.clip_overlay,
            );
            self.drawn
                .insert(output_key(&scene.render.output, TargetKind::Half, self.pot));
        }
        Ok(plan.info)
    }

    /// Makes the float frame fit `target` (a new one when its size or samples changed).
    fn linear_frame_for(&mut self, target: &RenderTarget) {
        let fits = self
            .linear
            .frame
            .as_ref()
            .is_some_and(|f| f.fits(target.width, target.height, target.samples));
        if !fits {
            self.linear.frame = Some(LinearFrame::new(
                &self.res.device,
                &self.res.output,
                target.width,
                target.height,
                target.samples,
            ));
        }
    }

    /// Draws the picture of the last frame's scene-linear frame (see [`Self::linear_frame`])
    /// through the output pass of `out` into `target` (a float target: the picture a 16-bit
    /// PNG holds, the same pass as the display target's) and submits.
    pub fn linear_picture_into(
        &self,
        target: &RenderTarget,
        out: &crate::scene::Output,
    ) -> Result<(), RenderError> {
        let frame = self.used_linear_frame().ok_or(RenderError::NoFrame)?;
        frame.source().draw(&self.res, target, out);
        Ok(())
    }

    /// The scene-linear frame of the last [`Self::render`] or [`Self::encode`], where it went
    /// through one (a scene not at Clamp and 0 EV, or [`Linear::always`]).
    #[must_use]
    pub fn linear_frame(&self) -> Option<&RenderTarget> {
        self.used_linear_frame().map(|f| &f.target)
    }

    /// The float frame, where the last frame went through it.
    fn used_linear_frame(&self) -> Option<&LinearFrame> {
        self.linear.frame.as_ref().filter(|_| self.linear.used)
    }
}

impl Gpu {
    /// A renderer on this GPU.
    #[must_use]
    pub fn renderer(&self) -> Renderer {
        Renderer::new(
            self.device.clone(),
            self.queue.clone(),
            sample_counts(&self.adapter),
        )
    }
}
