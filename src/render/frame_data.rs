//! What belongs to one renderer's target and frames: the globals uniform, the lights'
//! blocks, the container and light-cube instances, and the bind groups over them. Each
//! [`super::Renderer`] has its own, so several targets can be prepared before one submit
//! without sharing a per-frame buffer; the device's long-lived objects are in
//! [`super::resources`].

use std::sync::Arc;

use super::resources::Resources;
use super::{gpu_types, pipeline, texture, wgpu};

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

/// The maps bind group and what it was made from (held, so the comparison stays valid).
#[derive(Debug)]
pub(crate) struct MapsBinding {
    pub(crate) pipeline: Arc<pipeline::LightingPipeline>,
    pub(crate) textures: Vec<Arc<texture::GpuTexture>>,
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
    pub(crate) maps: Option<MapsBinding>,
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
            maps: None,
        }
    }
}
