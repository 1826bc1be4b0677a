//! The shapes' meshes on the device: one vertex buffer per kind of mesh (the box, the plane,
//! a sphere of each segment count in use), made the first time a frame draws it and kept as
//! long as the device.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use eframe::egui_wgpu::wgpu;
use wgpu::util::DeviceExt as _;

use super::lock::lock;
use crate::render::shaders::gpu_types;
use crate::scene::MeshKind;

/// One mesh's vertices (three per triangle, the layout of `gpu_types::Vertex`).
#[derive(Debug)]
pub struct Mesh {
    /// The vertex buffer.
    pub buffer: wgpu::Buffer,
    /// How many vertices.
    pub count: u32,
}

/// The meshes made so far.
#[derive(Debug, Default)]
pub struct Meshes(Mutex<HashMap<MeshKind, Arc<Mesh>>>);

impl Meshes {
    /// The mesh of `kind`, made on `device` if it is new.
    pub fn get(&self, device: &wgpu::Device, kind: MeshKind) -> Arc<Mesh> {
        Arc::clone(lock(&self.0).entry(kind).or_insert_with(|| {
            let vertices = gpu_types::mesh_vertices(kind);
            Arc::new(Mesh {
                buffer: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&format!("lightlab {kind:?} vertices")),
                    contents: bytemuck::cast_slice(&vertices),
                    usage: wgpu::BufferUsages::VERTEX,
                }),
                count: vertices.len() as u32,
            })
        }))
    }
}
