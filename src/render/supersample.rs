//! Supersampling: draw the frame k times larger, then average k×k blocks in a render pass
//! (`shaders/downsample.wgsl`) into the output target. The error report compares it with
//! MSAA; the large frame goes through the same [`super::Renderer::encode`] as any other.

use std::collections::HashMap;

use super::target::RenderTarget;
use super::{RenderError, wgpu};

/// The downsample shader.
pub const DOWNSAMPLE_WGSL: &str = include_str!("../../shaders/downsample.wgsl");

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
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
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
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("lightlab downsample pipeline layout"),
                bind_group_layouts: &[Some(layout)],
                immediate_size: 0,
            });
            let constants = [("FACTOR", f64::from(factor))];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("lightlab downsample pipeline"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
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
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("lightlab downsample pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
        Ok(())
    }
}
