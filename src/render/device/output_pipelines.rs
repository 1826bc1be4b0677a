//! The output pass's pipelines, one per view transform and target format, shared by the
//! device's renderers (the pass itself: `passes::output`).

use std::collections::HashMap;
use std::sync::Mutex;

use eframe::egui_wgpu::wgpu;

use super::fullscreen;
use super::lock::lock;
use crate::render::shaders::output_wgsl;
use crate::scene::ViewTransform;

/// The output pass's layout and pipelines, shared by the device's renderers.
#[derive(Debug)]
pub struct OutputPipelines {
    pub(crate) layout: wgpu::BindGroupLayout,
    pub(crate) module: wgpu::ShaderModule,
    pub(crate) pipelines:
        Mutex<HashMap<(wgpu::TextureFormat, ViewTransform), wgpu::RenderPipeline>>,
}

impl OutputPipelines {
    /// The layout and the shader module; pipelines are made on first use.
    #[must_use]
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lightlab output layout"),
            entries: &[fullscreen::texture_entry(0), fullscreen::uniform_entry(1)],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lightlab output.wgsl"),
            source: wgpu::ShaderSource::Wgsl(output_wgsl().into()),
        });
        Self {
            layout,
            module,
            pipelines: Mutex::new(HashMap::new()),
        }
    }

    /// The pipeline of `transform` writing `format`, made now if it is new.
    pub(crate) fn pipeline(
        &self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        transform: ViewTransform,
    ) -> wgpu::RenderPipeline {
        let mut pipelines = lock(&self.pipelines);
        pipelines
            .entry((format, transform))
            .or_insert_with(|| {
                let constants = [("TRANSFORM", f64::from(transform.index()))];
                fullscreen::pipeline(
                    device,
                    "lightlab output pipeline",
                    &self.module,
                    &self.layout,
                    format,
                    &constants,
                )
            })
            .clone()
    }
}
