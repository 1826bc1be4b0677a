//! The shapes' meshes on the device: one indexed vertex buffer per kind of mesh (the box, the
//! plane, a sphere of each segment count in use), made the first time a frame draws it and
//! kept as long as the device. Indexed, each vertex a sphere's triangles share is shaded once
//! per batch rather than six times (lavapipe reuses the vertices an index names again).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use eframe::egui_wgpu::wgpu;
use wgpu::util::DeviceExt as _;

use super::lock::lock;
use crate::render::shaders::gpu_types;
use crate::scene::MeshKind;

/// One mesh: its distinct vertices (the layout of `gpu_types::Vertex`), their tangent frames
/// (a buffer of their own, bound only where a normal map reads them) and three indices per
/// triangle.
#[derive(Debug)]
pub struct Mesh {
    /// The vertex buffer.
    pub buffer: wgpu::Buffer,
    /// The vertices' tangent frames (`gpu_types::Tangent`), in the vertex buffer's order.
    pub tangents: wgpu::Buffer,
    /// The index buffer (u32).
    pub indices: wgpu::Buffer,
    /// How many indices.
    pub count: u32,
}

/// A vertex and its tangent frame.
type Corner = (gpu_types::Vertex, gpu_types::Tangent);

/// The distinct vertices of a triangle list (equal in every bit, tangent frames included)
/// and the indices that name them, in the list's order.
#[must_use]
pub fn indexed(list: &[Corner]) -> (Vec<Corner>, Vec<u32>) {
    let mut seen: HashMap<[u32; 12], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let indices = list
        .iter()
        .map(|c| {
            let (v, t): ([u32; 8], [u32; 4]) = (bytemuck::cast(c.0), bytemuck::cast(c.1));
            let mut key = [0; 12];
            key[..8].copy_from_slice(&v);
            key[8..].copy_from_slice(&t);
            *seen.entry(key).or_insert_with(|| {
                vertices.push(*c);
                vertices.len() as u32 - 1
            })
        })
        .collect();
    (vertices, indices)
}

/// The meshes made so far.
#[derive(Debug, Default)]
pub struct Meshes(Mutex<HashMap<MeshKind, Arc<Mesh>>>);

impl Meshes {
    /// The mesh of `kind`, made on `device` if it is new.
    pub fn get(&self, device: &wgpu::Device, kind: MeshKind) -> Arc<Mesh> {
        Arc::clone(lock(&self.0).entry(kind).or_insert_with(|| {
            let (corners, indices) = indexed(&gpu_types::mesh_vertices(kind));
            let vertices: Vec<gpu_types::Vertex> = corners.iter().map(|c| c.0).collect();
            let tangents: Vec<gpu_types::Tangent> = corners.iter().map(|c| c.1).collect();
            Arc::new(Mesh {
                buffer: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&format!("lightlab {kind:?} vertices")),
                    contents: bytemuck::cast_slice(&vertices),
                    usage: wgpu::BufferUsages::VERTEX,
                }),
                tangents: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&format!("lightlab {kind:?} tangents")),
                    contents: bytemuck::cast_slice(&tangents),
                    usage: wgpu::BufferUsages::VERTEX,
                }),
                indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&format!("lightlab {kind:?} indices")),
                    contents: bytemuck::cast_slice(&indices),
                    usage: wgpu::BufferUsages::INDEX,
                }),
                count: indices.len() as u32,
            })
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_keeps_every_triangle_and_shares_the_spheres_vertices() {
        for kind in [MeshKind::Box, MeshKind::Plane, MeshKind::Sphere(32)] {
            let list = gpu_types::mesh_vertices(kind);
            let (vertices, indices) = indexed(&list);
            assert_eq!(indices.len(), list.len());
            for (i, v) in indices.iter().zip(&list) {
                let a: [u32; 8] = bytemuck::cast(vertices[*i as usize].0);
                let b: [u32; 8] = bytemuck::cast(v.0);
                assert_eq!(a, b);
                assert_eq!(vertices[*i as usize].1, v.1);
            }
            if kind == MeshKind::Box {
                assert_eq!(vertices.len(), 24, "four corners per face");
            }
            if let MeshKind::Sphere(_) = kind {
                assert!(
                    vertices.len() * 5 < list.len(),
                    "{} of {}",
                    vertices.len(),
                    list.len()
                );
            }
        }
    }
}
