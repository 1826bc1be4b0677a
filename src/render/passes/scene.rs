//! The scene pass: the containers instanced (one draw per group of containers that the same
//! lights reach, each with its own pipeline), then the light cubes, into a target cleared to
//! the background with reversed depth.
//!
//! It reads one renderer's `FrameData`: the globals uniform, the lights' blocks, the
//! materials' blocks, the container and light-cube instances, and the bind groups over them
//! (one per material: a draw binds its group's). Each renderer has its
//! own, so several targets can be prepared before one submit without sharing a per-frame
//! buffer; the device's long-lived objects are in `device::resources`. What a pass draws is
//! its `Plan`, made by the frame (`frame::prepare`).

use std::sync::Arc;
use std::time::Duration;

use eframe::egui_wgpu::wgpu;

use crate::render::device::meshes::Mesh;
use crate::render::device::pipeline::{self, PipelineKey};
use crate::render::device::resources::Resources;
use crate::render::device::target::RenderTarget;
use crate::render::device::texture;
use crate::render::shaders::gpu_types;
use crate::render::visibility::light_lists;

/// A buffer that grows to fit what is written to it.
#[derive(Debug)]
pub(crate) struct GrowingBuffer {
    pub(crate) buffer: wgpu::Buffer,
    label: &'static str,
    usage: wgpu::BufferUsages,
}

impl GrowingBuffer {
    pub(crate) fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 256,
                usage,
                mapped_at_creation: false,
            }),
            label,
            usage,
        }
    }

    /// Makes room for `size` bytes; returns whether the buffer was replaced.
    pub(crate) fn reserve(&mut self, device: &wgpu::Device, size: u64) -> bool {
        if size <= self.buffer.size() {
            return false;
        }
        self.buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(self.label),
            size: size.next_power_of_two(),
            usage: self.usage,
            mapped_at_creation: false,
        });
        true
    }

    /// Writes `bytes` at the start; returns whether the buffer was replaced.
    pub(crate) fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
    ) -> bool {
        if bytes.is_empty() {
            return false;
        }
        let replaced = self.reserve(device, bytes.len() as u64);
        queue.write_buffer(&self.buffer, 0, bytes);
        replaced
    }
}

/// Group 0: the globals and a window of one `Lights` block into `lights`.
pub(crate) fn frame_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    globals: &wgpu::Buffer,
    lights: &wgpu::Buffer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("lightlab frame bind group"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: lights,
                    offset: 0,
                    size: wgpu::BufferSize::new(gpu_types::MAX_LIGHTS_BYTES as u64),
                }),
            },
        ],
    })
}

/// One material's bind group and the textures it was made with, by binding (held, so the
/// comparison stays valid).
#[derive(Debug)]
pub(crate) struct MapsBinding {
    /// The textures bound, by map slot (see `pipeline::MAP_BINDINGS`).
    pub(crate) textures: Vec<(usize, Arc<texture::GpuTexture>)>,
    pub(crate) group: wgpu::BindGroup,
}

/// One renderer's per-frame buffers and bind groups.
#[derive(Debug)]
pub(crate) struct FrameData {
    pub(crate) globals: wgpu::Buffer,
    /// Every draw's `Lights` block, each at a multiple of the offset alignment.
    pub(crate) lights: GrowingBuffer,
    pub(crate) frame_group: wgpu::BindGroup,
    pub(crate) containers: GrowingBuffer,
    pub(crate) cubes: GrowingBuffer,
    /// Every material's block, each at a multiple of the offset alignment.
    pub(crate) materials: GrowingBuffer,
    /// Each material's bind group (None until a draw of it is prepared).
    pub(crate) maps: Vec<Option<MapsBinding>>,
}

impl FrameData {
    /// Fresh buffers on `res`'s device.
    pub(crate) fn new(res: &Resources) -> Self {
        let device = &res.device;
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lightlab globals"),
            size: size_of::<gpu_types::Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut lights = GrowingBuffer::new(device, "lightlab lights", wgpu::BufferUsages::UNIFORM);
        lights.reserve(device, gpu_types::MAX_LIGHTS_BYTES as u64);
        let frame_group = frame_group(device, &res.frame_layout, &globals, &lights.buffer);
        Self {
            frame_group,
            globals,
            lights,
            containers: GrowingBuffer::new(
                device,
                "lightlab container instances",
                wgpu::BufferUsages::VERTEX,
            ),
            cubes: GrowingBuffer::new(
                device,
                "lightlab light-cube instances",
                wgpu::BufferUsages::VERTEX,
            ),
            materials: GrowingBuffer::new(
                device,
                "lightlab material blocks",
                wgpu::BufferUsages::UNIFORM,
            ),
            maps: Vec::new(),
        }
    }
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
    pub(crate) grouped: light_lists::Grouped,
    pub(crate) draws: Vec<(Arc<pipeline::LightingPipeline>, u32, usize)>,
    /// Each of `grouped`'s groups' mesh.
    pub(crate) meshes: Vec<Option<Arc<Mesh>>>,
    pub(crate) cube_pipeline: Arc<wgpu::RenderPipeline>,
    pub(crate) containers: usize,
    pub(crate) cubes: usize,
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
pub(crate) fn begin<'e>(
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

/// Records a prepared pass's draws from `data`: the containers, then (with `cubes`) the
/// light cubes; `vertices` is the device's cube mesh.
pub(crate) fn record(
    pass: &mut wgpu::RenderPass<'_>,
    plan: &Plan,
    data: &FrameData,
    vertices: &wgpu::Buffer,
    cubes: bool,
) {
    if plan.containers > 0 {
        pass.set_vertex_buffer(1, data.containers.buffer.slice(..));
        for (pipeline, offset, g) in &plan.draws {
            let group = &plan.grouped.groups[*g];
            let Some(mesh) = &plan.meshes[*g] else {
                continue;
            };
            let Some(Some(material)) = data.maps.get(group.material) else {
                continue;
            };
            pass.set_bind_group(1, &material.group, &[]);
            pass.set_bind_group(0, &data.frame_group, &[*offset]);
            pass.set_pipeline(if group.two_sided {
                &pipeline.pipeline
            } else {
                &pipeline.culled
            });
            pass.set_vertex_buffer(0, mesh.buffer.slice(..));
            if pipeline.textures[3] {
                let Some(tangents) = &mesh.tangents else {
                    continue;
                };
                pass.set_vertex_buffer(2, tangents.slice(..));
            }
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.count, 0, group.first..group.first + group.count);
        }
    }
    if cubes {
        record_cubes(pass, plan, data, vertices);
    }
}

/// Records the light cubes of a prepared pass.
pub(crate) fn record_cubes(
    pass: &mut wgpu::RenderPass<'_>,
    plan: &Plan,
    data: &FrameData,
    vertices: &wgpu::Buffer,
) {
    if plan.cubes > 0 {
        pass.set_pipeline(&plan.cube_pipeline);
        pass.set_bind_group(0, &data.frame_group, &[0]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.set_vertex_buffer(1, data.cubes.buffer.slice(..));
        pass.draw(0..36, 0..plan.cubes as u32);
    }
}
