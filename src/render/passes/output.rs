//! The scene-linear frame and its output pass.
//!
//! A scene whose `render.output` is not Clamp at 0 EV ([`Output::is_linear`]) is shaded into
//! a half-float target ([`LinearFrame`], multisampled like the display target and resolved),
//! then one fullscreen pass (`shaders/output.wgsl`) reads each resolved pixel, applies 2^EV
//! and the view transform and writes the display target, through its sRGB view in
//! gamma-correct output. The pipelines are shared ([`OutputPipelines`], one per transform
//! and target format: the transform is an override constant, so a pipeline holds only its
//! own transform's code); each renderer keeps its own float target and parameters.

use eframe::egui_wgpu::wgpu;

use crate::render::device::output_pipelines::OutputPipelines;
use crate::render::device::resources::Resources;
use crate::render::device::target::{RenderTarget, TargetKind, half_samples};
use crate::scene::Output;

/// The output pass's uniform: 2^EV, Reinhard's white point, the clipping overlay.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    scale: f32,
    white: f32,
    clip: u32,
    /// 1: the pass encodes sRGB itself (into a float target, which has no sRGB view).
    encode: u32,
}

/// A renderer's scene-linear state.
#[derive(Debug, Default)]
pub struct Linear {
    /// Shade every frame into the float frame, even at Clamp and 0 EV (default false: only
    /// scenes whose output asks for it; OpenEXR and 16-bit exports and the editor's light
    /// range turn it on).
    pub always: bool,
    /// Stripe the pixels a channel of which exceeds 1 after the exposure, magenta and black
    /// (the editor's clipping overlay; default false, never in exports).
    pub clip_overlay: bool,
    /// The float frame, made on the first frame that needs it.
    pub(crate) frame: Option<LinearFrame>,
    /// Whether the last frame went through it.
    pub(crate) used: bool,
}

/// One renderer's scene-linear frame: the half-float target the scene is shaded into and the
/// output pass over it.
#[derive(Debug)]
pub struct LinearFrame {
    /// The float target (resolved colour, MSAA colour and depth).
    pub target: RenderTarget,
    source: OutputSource,
}

impl LinearFrame {
    /// A frame of `width`×`height` with `samples` (4 or 1, see `target::half_samples`).
    #[must_use]
    pub fn new(
        device: &wgpu::Device,
        pipelines: &OutputPipelines,
        width: u32,
        height: u32,
        samples: u32,
    ) -> Self {
        let target = RenderTarget::new(device, width, height, samples, TargetKind::Half);
        let source = OutputSource::new(device, pipelines, &target.view);
        Self { target, source }
    }

    /// Whether it is the frame for a display target of this size and sample count.
    #[must_use]
    pub fn fits(&self, width: u32, height: u32, samples: u32) -> bool {
        self.target.width == width.max(1)
            && self.target.height == height.max(1)
            && self.target.samples == half_samples(samples)
    }

    /// The output pass over this frame.
    #[must_use]
    pub const fn source(&self) -> &OutputSource {
        &self.source
    }

    /// Records the output pass from this frame into `display` under `out`.
    pub fn encode_output(
        &self,
        res: &Resources,
        encoder: &mut wgpu::CommandEncoder,
        display: &RenderTarget,
        out: &Output,
        clip_overlay: bool,
    ) {
        self.source.encode(res, encoder, display, out, clip_overlay);
    }
}

/// What an output pass reads: a float texture's view and the pass's parameters.
#[derive(Debug)]
pub struct OutputSource {
    params: wgpu::Buffer,
    group: wgpu::BindGroup,
}

impl OutputSource {
    /// The output pass over `view` (a single-sampled float texture).
    #[must_use]
    pub fn new(
        device: &wgpu::Device,
        pipelines: &OutputPipelines,
        view: &wgpu::TextureView,
    ) -> Self {
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lightlab output params"),
            size: std::mem::size_of::<Params>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lightlab output bind group"),
            layout: &pipelines.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: params.as_entire_binding(),
                },
            ],
        });
        Self { params, group }
    }

    /// Draws the output pass from this source into `display` under `out` (no clipping
    /// overlay: a picture to keep) and submits.
    pub fn draw(&self, res: &Resources, display: &RenderTarget, out: &Output) {
        let mut encoder = res
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab picture"),
            });
        self.encode(res, &mut encoder, display, out, false);
        res.queue.submit([encoder.finish()]);
    }

    /// Records the output pass from this source into `display` under `out`: a display
    /// target (8 bits, encoded by its sRGB view where the output is sRGB) or a float one (the
    /// picture at 16 bits or more, encoded by the pass).
    pub fn encode(
        &self,
        res: &Resources,
        encoder: &mut wgpu::CommandEncoder,
        display: &RenderTarget,
        out: &Output,
        clip_overlay: bool,
    ) {
        // False colour writes its band colours as they are; the others are encoded: by the
        // display target's sRGB view, or by the pass into a float target (a 16-bit picture).
        let srgb = out.is_srgb() && out.view_transform.is_encoded();
        let srgb_view = display.srgb_view.as_ref().filter(|_| srgb);
        let params = Params {
            scale: out.exposure_scale() as f32,
            white: out.white,
            clip: u32::from(clip_overlay),
            encode: u32::from(srgb && srgb_view.is_none()),
        };
        res.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        let pipeline = res
            .output
            .pipeline(&res.device, display.format(srgb), out.view_transform);
        // The resolved texture itself: a single-sampled pass needs no resolve.
        let view = srgb_view.unwrap_or(&display.view);
        super::fullscreen_pass(
            encoder,
            "lightlab output pass",
            view,
            (&pipeline, &self.group),
            None,
        );
    }
}
