//! The 3D viewport: the scene rendered by the shared [`Renderer`] into a texture egui shows.
//!
//! The frame is drawn into our own offscreen target (MSAA colour + depth, resolved into an
//! Rgba8Unorm texture) at the panel's size in physical pixels, then shown through egui as a
//! native texture. It is registered through its plain Rgba8Unorm view: egui treats texels as
//! gamma-encoded bytes and blends in gamma space, so the bytes the renderer wrote are the
//! bytes the user sees, in classic and gamma-correct mode alike; it is what a screenshot
//! saves. A new frame is rendered only when the scene differs from the last one drawn, the
//! size changed, or something outside the scene changed (`request`: a texture or shader
//! reload), never while idle.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use eframe::egui_wgpu::{self, wgpu};

use crate::render::headless::{Gpu, render_image, sample_counts};
use crate::render::{RenderError, RenderTarget, Renderer, TargetKind};
use crate::scene::Scene;

/// After the window's device was lost: a fresh headless device whose frames reach the screen
/// through the CPU (slower, but the editor carries on).
struct Fallback {
    /// Keeps the new device alive.
    _gpu: Gpu,
    texture: Option<egui::TextureHandle>,
    image: Option<image::RgbaImage>,
}

/// The viewport's renderer, target and egui texture.
pub struct Viewport {
    render_state: egui_wgpu::RenderState,
    /// The renderer every frame, screenshot and quality run goes through.
    pub renderer: Renderer,
    target: Option<RenderTarget>,
    texture: Option<egui::TextureId>,
    needs_render: bool,
    /// The scene of the frame on screen.
    drawn: Option<Scene>,
    /// The adapter that renders now (the fallback's after a device loss).
    adapter: String,
    /// How many frames were rendered since start (an idle editor renders none).
    pub frames_rendered: u64,
    /// Time of the last frame: recording, submitting and waiting for the GPU.
    pub last_frame_time: Option<Duration>,
    last_error: Option<String>,
    lost: Arc<Mutex<Option<String>>>,
    fallback: Option<Fallback>,
}

impl std::fmt::Debug for Viewport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Viewport")
            .field("frames_rendered", &self.frames_rendered)
            .finish_non_exhaustive()
    }
}

impl Viewport {
    /// A viewport on eframe's device.
    #[must_use]
    pub fn new(render_state: &egui_wgpu::RenderState) -> Self {
        crate::render::headless::install_error_handler(&render_state.device);
        let lost = Arc::new(Mutex::new(None));
        let flag = Arc::clone(&lost);
        render_state
            .device
            .set_device_lost_callback(move |reason, message| {
                if let Ok(mut l) = flag.lock() {
                    *l = Some(format!("{reason:?}: {message}"));
                }
            });
        let mut renderer = Renderer::new(
            render_state.device.clone(),
            render_state.queue.clone(),
            sample_counts(&render_state.adapter),
        );
        // A slider on one light re-shades only that light.
        renderer.reshade_edits = true;
        Self {
            render_state: render_state.clone(),
            renderer,
            target: None,
            texture: None,
            needs_render: true,
            drawn: None,
            adapter: crate::render::headless::describe(&render_state.adapter.get_info()),
            frames_rendered: 0,
            last_frame_time: None,
            last_error: None,
            lost,
            fallback: None,
        }
    }

    /// If the device was lost since the last call: switches to a fresh headless device (the
    /// renderer is replaced, so screenshots and reports keep working) and returns the reason
    /// and whether the switch worked.
    pub fn take_device_loss(&mut self) -> Option<(String, Result<String, RenderError>)> {
        let reason = self.lost.lock().ok()?.take()?;
        let switched = Gpu::new(None).map(|gpu| {
            let name = crate::render::headless::describe(&gpu.info);
            self.adapter.clone_from(&name);
            self.renderer = gpu.renderer();
            self.fallback = Some(Fallback {
                _gpu: gpu,
                texture: None,
                image: None,
            });
            self.needs_render = true;
            name
        });
        Some((reason, switched))
    }

    /// Destroys the device, as a driver reset would (for the fault-injection tests).
    pub fn simulate_device_loss(&self) {
        self.render_state.device.destroy();
        let _ = self.render_state.device.poll(wgpu::PollType::Poll);
    }

    /// Whether frames come from the fallback device.
    #[must_use]
    pub fn on_fallback_device(&self) -> bool {
        self.fallback.is_some()
    }

    /// Replaces the lighting shader template; on error the last good shader stays.
    pub fn reload_shader(&mut self, template: String, scene: &Scene) -> Result<(), RenderError> {
        let Some(target) = &self.target else {
            return Err(RenderError::NoFrame);
        };
        self.renderer
            .set_lighting_template(template, scene, target)?;
        self.needs_render = true;
        Ok(())
    }

    /// Asks for a new frame (the scene, camera or options changed).
    pub fn request(&mut self) {
        self.needs_render = true;
    }

    /// The device, queue and MSAA counts that render now (after a device loss, the
    /// fallback's), for work on another thread.
    #[must_use]
    pub fn gpu_handles(&self) -> super::quality::GpuHandles {
        super::quality::GpuHandles {
            device: self.renderer.device().clone(),
            queue: self.renderer.queue().clone(),
            sample_counts: self.renderer.sample_counts().to_vec(),
            adapter: self.adapter.clone(),
        }
    }

    /// The name and backend of the adapter that renders now.
    #[must_use]
    pub fn adapter_name(&self) -> &str {
        &self.adapter
    }

    /// Makes sure the target matches `size` (physical pixels) and `samples`.
    fn ensure_target(&mut self, size: [u32; 2], samples: u32) {
        let fits = self
            .target
            .as_ref()
            .is_some_and(|t| t.width == size[0] && t.height == size[1] && t.samples == samples);
        if fits {
            return;
        }
        let device = &self.render_state.device;
        let target = RenderTarget::new(device, size[0], size[1], samples, TargetKind::Display);
        let view = &target.view;
        let mut egui_renderer = self.render_state.renderer.write();
        match self.texture {
            Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                device,
                view,
                wgpu::FilterMode::Linear,
                id,
            ),
            None => {
                self.texture = Some(egui_renderer.register_native_texture(
                    device,
                    view,
                    wgpu::FilterMode::Linear,
                ));
            }
        }
        drop(egui_renderer);
        self.target = Some(target);
        self.needs_render = true;
    }

    /// Renders (when needed) and shows `scene` in `rect`. Returns an error to report once.
    pub fn paint(&mut self, ui: &egui::Ui, rect: egui::Rect, scene: &Scene) -> Option<RenderError> {
        let ppp = ui.ctx().pixels_per_point();
        let size = [
            ((rect.width() * ppp).round() as u32).clamp(1, 16_384),
            ((rect.height() * ppp).round() as u32).clamp(1, 16_384),
        ];
        let samples = self.renderer.supported_samples(scene.render.msaa);
        if self.fallback.is_some() {
            return self.paint_fallback(ui, rect, scene, size, samples);
        }
        self.ensure_target(size, samples);
        let mut error = None;
        if (self.needs_render || self.drawn.as_ref() != Some(scene))
            && let Some(target) = &self.target
        {
            let start = Instant::now();
            match self.renderer.render(scene, target) {
                Ok(_) => {
                    // Wait for the frame so the overlay shows what it cost.
                    let _ = self
                        .render_state
                        .device
                        .poll(wgpu::PollType::wait_indefinitely());
                    self.last_frame_time = Some(start.elapsed());
                    self.frames_rendered += 1;
                    self.last_error = None;
                }
                Err(e) => {
                    if self.last_error.as_deref() != Some(&e.to_string()) {
                        self.last_error = Some(e.to_string());
                        error = Some(e);
                    }
                }
            }
            self.needs_render = false;
            self.drawn = Some(scene.clone());
        }
        if let Some(id) = self.texture {
            ui.painter().image(
                id,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        error
    }

    /// Renders on the fallback device and shows the frame through an egui texture.
    fn paint_fallback(
        &mut self,
        ui: &egui::Ui,
        rect: egui::Rect,
        scene: &Scene,
        size: [u32; 2],
        samples: u32,
    ) -> Option<RenderError> {
        let mut error = None;
        let stale = self
            .fallback
            .as_ref()
            .and_then(|f| f.image.as_ref())
            .is_none_or(|i| i.dimensions() != (size[0], size[1]));
        if self.needs_render || stale || self.drawn.as_ref() != Some(scene) {
            let start = Instant::now();
            match render_image(
                &mut self.renderer,
                scene,
                size[0],
                size[1],
                samples,
                &mut |_, _| {},
            ) {
                Ok(image) => {
                    let color = egui::ColorImage::from_rgba_unmultiplied(
                        [image.width() as usize, image.height() as usize],
                        image.as_raw(),
                    );
                    if let Some(f) = &mut self.fallback {
                        match &mut f.texture {
                            Some(t) => t.set(color, egui::TextureOptions::LINEAR),
                            None => {
                                f.texture = Some(ui.ctx().load_texture(
                                    "lightlab fallback frame",
                                    color,
                                    egui::TextureOptions::LINEAR,
                                ));
                            }
                        }
                        f.image = Some(image);
                    }
                    self.last_frame_time = Some(start.elapsed());
                    self.frames_rendered += 1;
                }
                Err(e) => error = Some(e),
            }
            self.needs_render = false;
            self.drawn = Some(scene.clone());
        }
        if let Some(t) = self.fallback.as_ref().and_then(|f| f.texture.as_ref()) {
            ui.painter().image(
                t.id(),
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        error
    }

    /// The size of the current frame in physical pixels.
    #[must_use]
    pub fn size(&self) -> Option<(u32, u32)> {
        if let Some(image) = self.fallback.as_ref().and_then(|f| f.image.as_ref()) {
            return Some(image.dimensions());
        }
        self.target.as_ref().map(|t| (t.width, t.height))
    }

    /// Reads the last frame back (for the tests).
    pub fn read_pixels(&self) -> Result<image::RgbaImage, RenderError> {
        if let Some(f) = &self.fallback {
            return f.image.clone().ok_or(RenderError::NoFrame);
        }
        let target = self.target.as_ref().ok_or(RenderError::NoFrame)?;
        target.read_rgba8(&self.render_state.device, &self.render_state.queue)
    }
}
