//! The wgpu renderer: the one path from a [`Scene`] to pixels.
//!
//! [`Renderer::render`] draws a scene into a [`RenderTarget`]; the editor's viewport, the
//! screenshot export, the command line and the tests all call it. Per frame it sanitizes the
//! scene, converts it to GPU values ([`gpu_types`], camera-relative), picks the pipeline of
//! the scene's [`PipelineKey`] (composing and caching it on first use, [`pipeline`],
//! [`shader`]), binds the maps' textures ([`texture`]) and records one render pass: the
//! containers instanced, then the light cubes. It owns every wgpu object except the device,
//! which it is given ([`headless::Gpu`] makes one without a window; eframe lends its own).
//! It knows nothing of egui.

pub mod background;
pub mod bench;
pub mod draw_order;
mod frame_data;
pub mod frame_timer;
mod fullscreen;
pub mod gpu_types;
pub mod headless;
pub mod light_lists;
pub mod light_range;
pub mod output;
pub mod pipeline;
pub mod refine;
pub mod reshade;
pub mod resources;
pub mod shader;
pub mod supersample;
pub mod target;
pub mod texture;
pub mod warm;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

pub use eframe::egui_wgpu::wgpu;
use glam::DMat4;

use crate::scene::{DebugView, OutputEncoding, Scene};
pub use pipeline::PipelineKey;
pub use resources::Resources;
pub use shader::{ShaderKey, ShaderMode};
pub use target::{RenderTarget, TargetKind};

/// Why a frame could not be drawn.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RenderError {
    /// No adapter could be found or none matched.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the GPU device could not be created: {0}")]
    Device(String),
    /// A shader failed to compose or compile; the last good pipeline is kept.
    #[error("shader error: {0}")]
    Shader(String),
    /// The WGSL of a shader does not compile: where (in the shader file, not the composed
    /// text) and why.
    #[error("{file}:{line}:{column}: {message}{}", context.as_ref().map(|c| format!(" (in the {c})")).unwrap_or_default())]
    ShaderSource {
        /// The file in `shaders/`: "lighting.wgsl" or "globals.wgsl".
        file: &'static str,
        /// 1-based line in that file.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The compiler's message.
        message: String,
        /// Which composed shader failed ("specialised shader: sun, 4 point and 1 spot lights").
        context: Option<String>,
    },
    /// An image larger than the renderer's memory budget was asked for.
    #[error(
        "a {width}×{height} image needs {} MiB, more than the {} MiB allowed",
        bytes >> 20,
        budget >> 20
    )]
    TooLarge {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The memory it needs.
        bytes: u64,
        /// The budget ([`Renderer::image_budget_bytes`]).
        budget: u64,
    },
    /// The GPU (or the host, for an image's buffer) ran out of memory.
    #[error("out of memory: {0}")]
    OutOfMemory(String),
    /// Waiting for the GPU or mapping a read-back buffer failed (a lost device, usually).
    #[error("reading the frame back failed: {0}")]
    ReadBack(String),
    /// Nothing has been rendered yet, so there is nothing to read or reload against.
    #[error("no frame has been rendered yet")]
    NoFrame,
    /// wgpu found what the frame recorded invalid (the picture would be wrong or blank).
    #[error("wgpu rejected the frame: {0}")]
    Validation(String),
    /// A pipeline the frame needs is still being made ready to draw (see `warm`): drawing it
    /// now would stall the device's queue while the driver compiles. The caller keeps the
    /// frame it has and draws again when the warmer wakes it.
    #[error("the frame's pipelines are still being made ready")]
    NotReady,
    /// A target or pass was used for what it cannot do (a bug in the caller, not the user's).
    #[error("wrong target: {0}")]
    WrongTarget(String),
}

/// What happened in one frame.
#[derive(Clone, Copy, Debug)]
pub struct FrameInfo {
    /// The pipeline that drew it.
    pub key: PipelineKey,
    /// CPU time to convert the scene and upload uniforms and instances.
    pub prepare_time: Duration,
    /// Time spent building a pipeline this frame (zero when it was cached).
    pub pipeline_build_time: Duration,
}

/// Draws scenes into targets: one target's frames (its buffers and re-shade base) on the
/// device's shared [`Resources`].
#[derive(Debug)]
pub struct Renderer {
    res: Arc<Resources>,
    frame: frame_data::FrameData,
    asset_dir: Option<PathBuf>,
    /// How the lighting shader is specialised (default: text composition).
    pub mode: ShaderMode,
    /// What the lighting shader writes (default: the colour).
    pub probe: shader::Probe,
    /// The most memory a whole image read back from the GPU may take (default 2 GiB): a
    /// screenshot larger than this fails with a message instead of exhausting memory.
    pub image_budget_bytes: u64,
    /// Cull the back faces of containers seen from outside and draw them front to back
    /// (default true; no pixel changes, see `draw_order`). Off only to measure it.
    pub cull_and_sort: bool,
    /// Re-shade only the edited light when a frame differs from the last in one light
    /// (default false: the editor's viewport turns it on; see `reshade`).
    pub reshade_edits: bool,
    /// The re-shading cache.
    pub reshade: reshade::Reshade,
    /// The most of the frame's height a light cube near the eye may fill: it is drawn
    /// smaller (default None: the lecture's cubes, as exports draw them; the editor's
    /// viewport sets [`gpu_types::NEAR_CUBE_SHARE`]).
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
    pub(crate) drawn: std::collections::HashSet<warm::WarmKey>,
    /// The pipelines the last pass lacked (not built, or not drawn by the warmer yet).
    pub(crate) missing: Vec<warm::WarmKey>,
    /// Whether the sides of the last target drawn are powers of two (passes that sample a
    /// frame-sized texture compile per shape of it, see `warm`).
    pot: (bool, bool),
    /// The aspect ratio of the last frame drawn (its pipelines depend on what is in view).
    aspect: f64,
    /// The scene-linear frame and whether every frame goes through it.
    pub linear: output::Linear,
    /// Idle refinement's frames (made on the first [`Self::refine`]).
    refinement: Option<refine::Refinement>,
    /// Added to the maps' level of detail in the next prepared pass (refinement's −log2 n).
    lod_bias: f32,
}

/// Whether the general shader may stand in for a pass's pipelines not ready to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandIns {
    /// It may (or the pass builds what it needs, where nothing waits for a warmer).
    Allowed,
    /// It may not, where a warmer works: the pass is `NotReady` instead.
    Refused,
}

/// What a pass draws into: the colour format and samples, and whether it adds to what is
/// there (the re-shading of one light) instead of replacing it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shape {
    pub format: wgpu::TextureFormat,
    pub samples: u32,
    pub additive: bool,
}

/// A prepared pass: its pipelines, draws and counts (the uploads are done).
pub(crate) struct Plan {
    pub info: FrameInfo,
    grouped: light_lists::Grouped,
    draws: Vec<(Arc<pipeline::LightingPipeline>, u32, usize)>,
    cube_pipeline: Arc<wgpu::RenderPipeline>,
    containers: usize,
    cubes: usize,
}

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

/// The clear colour that writes `bg` as its correctly rounded byte (in the output encoding:
/// sRGB when `srgb`). The GPU converts a clear value in f32 and rounds ties to even, so a
/// background like 0.3 (76.500003 × 1/255) would land a step below the exact byte; the
/// middle of the right byte converts to that byte on any adapter.
#[must_use]
pub fn clear_colour(bg: [f32; 3], srgb: bool) -> wgpu::Color {
    let byte_middle = |c: f32| {
        let c = f64::from(c).clamp(0.0, 1.0);
        if srgb {
            let byte = (crate::texels::linear_to_srgb(c) * 255.0).round();
            crate::texels::srgb_to_linear(byte / 255.0)
        } else {
            (c * 255.0).round() / 255.0
        }
    };
    wgpu::Color {
        r: byte_middle(bg[0]),
        g: byte_middle(bg[1]),
        b: byte_middle(bg[2]),
        a: 1.0,
    }
}

/// The clear value of `bg` in a target of `format`: its exact byte in an 8-bit one
/// ([`clear_colour`]), the value itself in a float one.
pub(crate) fn clear_value(format: wgpu::TextureFormat, bg: [f32; 3]) -> wgpu::Color {
    match format {
        wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Rgba8UnormSrgb => {
            clear_colour(bg, format.is_srgb())
        }
        _ => wgpu::Color {
            r: f64::from(bg[0]),
            g: f64::from(bg[1]),
            b: f64::from(bg[2]),
            a: 1.0,
        },
    }
}

/// Begins the scene's pass into `target`: colour cleared to `bg` (its exact byte in a display
/// target, the value itself in a float one), reversed depth cleared to the far plane (0).
fn begin_scene_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    target: &'e RenderTarget,
    srgb: bool,
    bg: [f32; 3],
    timestamps: Option<wgpu::RenderPassTimestampWrites<'e>>,
) -> wgpu::RenderPass<'e> {
    let (view, resolve) = target.attachment(srgb);
    let clear = clear_value(target.format(srgb), bg);
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("lightlab scene pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: resolve,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: if resolve.is_some() {
                    wgpu::StoreOp::Discard
                } else {
                    wgpu::StoreOp::Store
                },
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: target.depth_view(),
            depth_ops: Some(wgpu::Operations {
                // Reversed depth: 0 is the far plane.
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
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

/// The NDC transform that makes a projection draw only the tile (x0, y0, w, h) of a
/// `full_w`×`full_h` frame (pixels, y down), so large frames can be drawn piece by piece.
#[must_use]
pub fn tile_transform(full_w: u32, full_h: u32, x0: u32, y0: u32, w: u32, h: u32) -> DMat4 {
    let (fw, fh) = (f64::from(full_w), f64::from(full_h));
    let (x0, y0, w, h) = (f64::from(x0), f64::from(y0), f64::from(w), f64::from(h));
    let sx = fw / w;
    let sy = fh / h;
    let tx = (fw - 2.0 * x0 - w) / w;
    let ty = (2.0 * y0 + h - fh) / h;
    DMat4::from_cols_array(&[
        sx, 0.0, 0.0, 0.0, //
        0.0, sy, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        tx, ty, 0.0, 1.0,
    ])
}

impl Renderer {
    /// A renderer on `device`, with resources of its own; `sample_counts` are the MSAA
    /// counts the adapter supports for the display format (see [`headless::sample_counts`]).
    #[must_use]
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, sample_counts: Vec<u32>) -> Self {
        Self::on(Resources::new(device, queue, sample_counts))
    }

    /// A renderer of its own targets and frames on the device's shared `res`.
    #[must_use]
    pub fn on(res: Arc<Resources>) -> Self {
        let frame = frame_data::FrameData::new(&res);
        Self {
            res,
            frame,
            asset_dir: None,
            mode: ShaderMode::Specialized,
            probe: shader::Probe::Color,
            image_budget_bytes: 2 << 30,
            cull_and_sort: true,
            reshade_edits: false,
            near_cube_share: None,
            reshade: reshade::Reshade::default(),
            background_builds: false,
            fallback_passes: 0,
            stand_ins: StandIns::Allowed,
            prepared_passes: 0,
            drawn: std::collections::HashSet::new(),
            missing: Vec::new(),
            pot: (false, false),
            aspect: 4.0 / 3.0,
            linear: output::Linear::default(),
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
    /// culling, the image budget).
    pub fn follow(&mut self, other: &Self) {
        self.asset_dir.clone_from(&other.asset_dir);
        self.mode = other.mode;
        self.probe = other.probe;
        self.image_budget_bytes = other.image_budget_bytes;
        self.cull_and_sort = other.cull_and_sort;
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

    /// Reads image files again on the next frame (every renderer on the device).
    pub fn reload_textures(&mut self) {
        self.res.textures().forget_files();
        self.forget_frames();
    }

    /// Re-reads one image file now and uploads it in place of its texture. When the file
    /// cannot be read (deleted, half written, not an image) the last good texture stays and
    /// the error is returned. Returns Ok(false) when no map uses the file.
    pub fn reload_texture_file(
        &mut self,
        path: &std::path::Path,
    ) -> Result<bool, crate::texels::TextureError> {
        let reloaded = self
            .res
            .textures()
            .reload_file(&self.res.device, &self.res.queue, path)?;
        if reloaded {
            self.forget_frames();
        }
        Ok(reloaded)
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
        let sources = shader::ShaderSources {
            lighting: template,
            ..self.shader_sources().as_ref().clone()
        };
        self.set_shader_sources(sources, scene, target)
    }

    /// Replaces the shader files (hot reload). The new files must build `scene`'s pipeline,
    /// and `scene`'s shader, every key of [`shader::coverage_keys`] and the light cubes'
    /// shader must compose and validate (so a block the scene does not use is checked too);
    /// if one fails, the old files and their pipelines stay and the error, naming the file,
    /// line and column, is returned.
    pub fn set_shader_sources(
        &mut self,
        sources: shader::ShaderSources,
        scene: &Scene,
        target: &RenderTarget,
    ) -> Result<(), RenderError> {
        let current = self.pipeline_key(&scene.sanitized(), target);
        let mut keys = vec![current];
        keys.extend(
            shader::coverage_keys()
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
    pub fn shader_sources(&self) -> Arc<shader::ShaderSources> {
        Arc::clone(&self.res.pipelines().sources)
    }

    /// The key a sanitized scene's frame into `target` uses (its float frame's format and
    /// samples where it has one).
    fn pipeline_key(&self, scene: &Scene, target: &RenderTarget) -> PipelineKey {
        let srgb = scene.render.output.is_srgb();
        let linear = (scene.render.output.is_linear() || self.linear.always)
            && target.kind == TargetKind::Display;
        let (format, samples) = if linear {
            (
                TargetKind::Half.format(srgb),
                target::half_samples(target.samples),
            )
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
        self.pot = warm::pot(target);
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
        let plan = self.prepare(&scene, shape, aspect, tile)?;
        let drawn = match (&self.linear.frame, linear) {
            (Some(frame), true) => &frame.target,
            _ => target,
        };
        let mut pass = begin_scene_pass(encoder, drawn, srgb, scene.background, timestamps);
        self.record(&mut pass, &plan, true);
        drop(pass);
        if let (Some(frame), true) = (&self.linear.frame, linear) {
            frame.encode_output(
                &self.res,
                encoder,
                target,
                &scene.render.output,
                self.linear.clip_overlay,
            );
            self.drawn.insert(warm::output_key(
                &scene.render.output,
                TargetKind::Half,
                self.pot,
            ));
        }
        Ok(plan.info)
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
    fn may_wait(&self) -> bool {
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
        let key = warm::output_key(&scene.render.output, source, self.pot);
        if self.may_wait() && !self.res.ready(&key) {
            self.request_warm(scene, samples);
            self.missing.push(key);
            return Err(RenderError::NotReady);
        }
        Ok(())
    }

    /// The pipelines the last pass lacked (not built, or not drawn by the warmer yet).
    #[must_use]
    pub fn missing(&self) -> Vec<warm::WarmKey> {
        self.missing.clone()
    }

    /// Whether every one of `keys` is built and ready to draw (a frame drawn with the
    /// general shader standing in can then be drawn with its own).
    #[must_use]
    pub fn all_ready(&self, keys: &[warm::WarmKey]) -> bool {
        keys.iter().all(|k| {
            let built = match k {
                warm::WarmKey::Lighting(key, _) => {
                    self.res.pipelines().cached_lighting(key).is_some()
                }
                warm::WarmKey::Output(..) => true,
            };
            built && self.res.ready(k)
        })
    }

    /// Makes the float frame fit `target` (a new one when its size or samples changed).
    fn linear_frame_for(&mut self, target: &RenderTarget) {
        let fits = self
            .linear
            .frame
            .as_ref()
            .is_some_and(|f| f.fits(target.width, target.height, target.samples));
        if !fits {
            self.linear.frame = Some(output::LinearFrame::new(
                &self.res.device,
                &self.res.output,
                target.width,
                target.height,
                target.samples,
            ));
        }
    }

    /// The scene-linear frame of the last [`Self::render`] or [`Self::encode`], where it went
    /// through one (a scene not at Clamp and 0 EV, or [`output::Linear::always`]).
    #[must_use]
    pub fn linear_frame(&self) -> Option<&RenderTarget> {
        self.linear
            .frame
            .as_ref()
            .filter(|_| self.linear.used)
            .map(|f| &f.target)
    }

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
            self.frame.frame_group = frame_data::frame_group(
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

    /// Records a prepared pass's draws: the containers, then (with `cubes`) the light cubes.
    pub(crate) fn record(&self, pass: &mut wgpu::RenderPass<'_>, plan: &Plan, cubes: bool) {
        if plan.containers > 0 {
            if let Some(maps) = &self.frame.maps {
                pass.set_bind_group(1, &maps.group, &[]);
            }
            pass.set_vertex_buffer(0, self.res.vertices.slice(..));
            pass.set_vertex_buffer(1, self.frame.containers.buffer.slice(..));
            for (pipeline, offset, g) in &plan.draws {
                let group = &plan.grouped.groups[*g];
                pass.set_bind_group(0, &self.frame.frame_group, &[*offset]);
                pass.set_pipeline(if group.two_sided {
                    &pipeline.pipeline
                } else {
                    &pipeline.culled
                });
                pass.draw(0..36, group.first..group.first + group.count);
            }
        }
        if cubes {
            self.record_cubes(pass, plan);
        }
    }

    /// Records the light cubes of a prepared pass.
    pub(crate) fn record_cubes(&self, pass: &mut wgpu::RenderPass<'_>, plan: &Plan) {
        if plan.cubes > 0 {
            pass.set_pipeline(&plan.cube_pipeline);
            pass.set_bind_group(0, &self.frame.frame_group, &[0]);
            pass.set_vertex_buffer(0, self.res.vertices.slice(..));
            pass.set_vertex_buffer(1, self.frame.cubes.buffer.slice(..));
            pass.draw(0..36, 0..plan.cubes as u32);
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
        let grouped = light_lists::group(order, &lists);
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
    pub(crate) fn warm_key(&self, scene: &Scene, key: &PipelineKey) -> warm::WarmKey {
        let srgb = scene.render.output.is_srgb();
        let mut shapes = [None; 3];
        for (binding, t) in self.bound_maps(scene, &key.shader, srgb) {
            shapes[binding as usize] = Some(t.shape());
        }
        warm::WarmKey::Lighting(*key, shapes)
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
        self.frame.maps = Some(frame_data::MapsBinding {
            pipeline: Arc::clone(lighting),
            textures: textures.into_iter().map(|(_, t)| t).collect(),
            group,
        });
    }
}

/// Runs `record` inside a validation error scope (this thread's): what wgpu finds invalid in
/// what it records and submits is [`RenderError::Validation`], never only a log line.
pub(crate) fn validated<T>(
    device: &wgpu::Device,
    record: impl FnOnce() -> Result<T, RenderError>,
) -> Result<T, RenderError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = record();
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(RenderError::Validation(e.to_string())),
        None => result,
    }
}
