//! Supersampling: draw the frame k times larger, then average k×k blocks in a render pass
//! (`shaders/downsample.wgsl`) into the output target. The error report compares it with
//! MSAA; the large frame goes through the same `Renderer::encode` as any other.

use std::collections::HashMap;

use eframe::egui_wgpu::wgpu;

use crate::render::device::fullscreen;
use crate::render::device::target::RenderTarget;
use crate::render::error::RenderError;
use crate::render::shaders::DOWNSAMPLE_WGSL;

/// Downsample pipelines by (output format, factor).
#[derive(Debug)]
pub struct Downsampler {
    layout: wgpu::BindGroupLayout,
    pipelines: HashMap<(wgpu::TextureFormat, u32), wgpu::RenderPipeline>,
}

impl Downsampler {
    /// The shared layout; pipelines are made on first use.
    #[must_use]
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lightlab downsample layout"),
            entries: &[fullscreen::texture_entry(0)],
        });
        Self {
            layout,
            pipelines: HashMap::new(),
        }
    }

    fn pipeline(
        &mut self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        factor: u32,
    ) -> &wgpu::RenderPipeline {
        let layout = &self.layout;
        self.pipelines.entry((format, factor)).or_insert_with(|| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("lightlab downsample.wgsl"),
                source: wgpu::ShaderSource::Wgsl(DOWNSAMPLE_WGSL.into()),
            });
            let constants = [("FACTOR", f64::from(factor))];
            fullscreen::pipeline(
                device,
                "lightlab downsample pipeline",
                &module,
                layout,
                format,
                &constants,
            )
        })
    }

    /// Records the downsampling of `large` (a whole multiple of `small`'s size, the same in
    /// both directions) into `small`, through sRGB views when `srgb`.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        large: &RenderTarget,
        small: &RenderTarget,
        srgb: bool,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> Result<(), RenderError> {
        let factor = (large.width / small.width.max(1)).max(1);
        if large.width != small.width * factor
            || large.height != small.height * factor
            || small.samples != 1
        {
            return Err(RenderError::WrongTarget(format!(
                "downsample needs a {factor}× larger frame and a single-sampled output, got {}×{} → {}×{}",
                large.width, large.height, small.width, small.height
            )));
        }
        let src_view = if srgb {
            large.srgb_view.as_ref().unwrap_or(&large.view)
        } else {
            &large.view
        };
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lightlab downsample bind group"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(src_view),
            }],
        });
        let format = small.format(srgb);
        let pipeline = self.pipeline(device, format, factor).clone();
        let (view, _) = small.attachment(srgb);
        super::fullscreen_pass(
            encoder,
            "lightlab downsample pass",
            view,
            (&pipeline, &group),
            timestamps,
        );
        Ok(())
    }
}
