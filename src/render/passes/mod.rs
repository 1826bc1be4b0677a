//! The passes, each a file that says what it draws and what it reads: the scene ([`scene`]),
//! the one-light re-shade onto a kept base ([`reshade`]), the output pass from a float frame
//! ([`output`]), refinement's accumulation ([`accumulate`]) and the supersampled frame's
//! downsample ([`downsample`]). The frame (`frame`) runs them in sequence; their pipelines
//! live with the device (`device`).

pub mod accumulate;
pub mod downsample;
pub mod output;
pub mod reshade;
pub mod scene;

use eframe::egui_wgpu::wgpu;

/// Records one fullscreen pass into `view` (cleared first) with `pipeline` and `group`.
pub(crate) fn fullscreen_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    (pipeline, group): (&wgpu::RenderPipeline, &wgpu::BindGroup),
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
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
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, group, &[]);
    pass.draw(0..3, 0..1);
}
