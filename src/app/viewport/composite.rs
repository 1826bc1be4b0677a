//! Shows the viewport's frame inside egui's own render pass, through egui_wgpu's paint
//! callback: one triangle over the viewport's rectangle that copies the frame's texels.
//!
//! The frame is already drawn (and submitted) when egui paints; `paint` only composites it,
//! so the window never waits for the scene. Texels are read with `textureLoad` (no filter,
//! no blending, no colour conversion): the bytes the renderer wrote reach the window as
//! they are, in classic and gamma-correct mode alike, as they reach a screenshot. A frame
//! drawn at a reduced resolution (during a gesture) is scaled up by nearest texel.

use std::sync::Arc;

use eframe::egui_wgpu::{self, wgpu};

const SHADER: &str = r"
@group(0) @binding(0) var frame: texture_2d<f32>;

struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs(@builtin(vertex_index) i: u32) -> Out {
    // One triangle that covers the viewport (egui sets the pass's viewport to our rect).
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: Out;
    out.position = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

@fragment
fn fs(in: Out) -> @location(0) vec4<f32> {
    let size = textureDimensions(frame);
    let texel = min(vec2<u32>(in.uv * vec2<f32>(size)), size - vec2<u32>(1u));
    return vec4<f32>(textureLoad(frame, texel, 0).rgb, 1.0);
}
";

/// The compositing pipeline, kept in egui_wgpu's callback resources.
pub struct Compositor {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    /// Whether the window's surface is sRGB (then the frame is read through its sRGB view,
    /// so the surface's encoding gives back the renderer's bytes).
    srgb_surface: bool,
}

impl Compositor {
    /// Installs the pipeline for the window's surface format into egui's callback resources.
    pub fn install(render_state: &egui_wgpu::RenderState) {
        let device = &render_state.device;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lightlab composite layout"),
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
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lightlab composite"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lightlab composite layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let format = render_state.target_format;
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("lightlab composite"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            multiview_mask: None,
            cache: None,
        });
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(Self {
                pipeline,
                layout,
                srgb_surface: format.is_srgb(),
            });
    }

    /// The bind group that shows `target`'s frame, or None before [`Self::install`].
    #[must_use]
    pub fn bind(
        render_state: &egui_wgpu::RenderState,
        target: &crate::render::RenderTarget,
    ) -> Option<Arc<wgpu::BindGroup>> {
        let renderer = render_state.renderer.read();
        let this: &Self = renderer.callback_resources.get()?;
        let view = match (&target.srgb_view, this.srgb_surface) {
            (Some(srgb), true) => srgb,
            _ => &target.view,
        };
        Some(Arc::new(render_state.device.create_bind_group(
            &wgpu::BindGroupDescriptor {
                label: Some("lightlab composite frame"),
                layout: &this.layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                }],
            },
        )))
    }
}

/// The paint callback: the frame to show.
pub struct ShowFrame(pub Arc<wgpu::BindGroup>);

impl egui_wgpu::CallbackTrait for ShowFrame {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(c) = resources.get::<Compositor>() {
            render_pass.set_pipeline(&c.pipeline);
            render_pass.set_bind_group(0, self.0.as_ref(), &[]);
            render_pass.draw(0..3, 0..1);
        }
    }
}
