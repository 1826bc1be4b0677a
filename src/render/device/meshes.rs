//! The shapes' meshes on the device: one indexed vertex buffer per kind of mesh (the box, the
//! plane, a sphere of each segment count in use, each model file), made the first time a
//! frame draws it and kept as long as the device (a model's until its file is read again).
//! Indexed, each vertex a sphere's triangles share is shaded once per batch rather than six
//! times (lavapipe reuses the vertices an index names again).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use eframe::egui_wgpu::wgpu;
use wgpu::util::DeviceExt as _;

use super::lock::lock;
use crate::models::ModelMesh;
use crate::render::shaders::gpu_types;
use crate::scene::MeshKind;

/// One mesh: its distinct vertices (the layout of `gpu_types::Vertex`), their tangent frames
/// (a buffer of their own, bound only where a normal map reads them) and three indices per
/// triangle.
#[derive(Debug)]
pub struct Mesh {
    /// The vertex buffer.
    pub buffer: wgpu::Buffer,
    /// The vertices' tangent frames (`gpu_types::Tangent`), in the vertex buffer's order;
    /// a model has them only once a normal-mapped material draws it.
    pub tangents: Option<wgpu::Buffer>,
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

/// The meshes made so far; a model's with the mesh it was made from.
#[derive(Debug, Default)]
pub struct Meshes(Mutex<HashMap<MeshKind, Made>>);

/// A mesh made, and the model's mesh it was made from.
type Made = (Arc<Mesh>, Option<Arc<ModelMesh>>);

fn buffer(
    device: &wgpu::Device,
    label: &str,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage,
    })
}

impl Meshes {
    /// The mesh of `kind`, made on `device` if it is new (with `tangents` for a model, its
    /// tangent frames too); None for a model whose file is not (or not yet) loaded.
    pub fn get(&self, device: &wgpu::Device, kind: MeshKind, tangents: bool) -> Option<Arc<Mesh>> {
        let MeshKind::Model(file) = kind else {
            return Some(Arc::clone(
                &lock(&self.0)
                    .entry(kind)
                    .or_insert_with(|| (Arc::new(shape_mesh(device, kind)), None))
                    .0,
            ));
        };
        let model = file.mesh()?;
        let mut meshes = lock(&self.0);
        let mesh = match meshes.get(&kind) {
            Some((mesh, Some(from))) if Arc::ptr_eq(from, &model) => {
                if mesh.tangents.is_some() || !tangents {
                    return Some(Arc::clone(mesh));
                }
                // Its tangent frames, now a normal-mapped shader draws it; the rest stays.
                Arc::new(Mesh {
                    tangents: Some(tangent_buffer(device, &model)),
                    buffer: mesh.buffer.clone(),
                    indices: mesh.indices.clone(),
                    count: mesh.count,
                })
            }
            _ => Arc::new(model_mesh(device, &model, tangents)),
        };
        meshes.insert(kind, (Arc::clone(&mesh), Some(model)));
        Some(mesh)
    }
}

fn shape_mesh(device: &wgpu::Device, kind: MeshKind) -> Mesh {
    let (corners, indices) = indexed(&gpu_types::mesh_vertices(kind));
    let vertices: Vec<gpu_types::Vertex> = corners.iter().map(|c| c.0).collect();
    let tangents: Vec<gpu_types::Tangent> = corners.iter().map(|c| c.1).collect();
    let label = format!("lightlab {kind:?}");
    Mesh {
        buffer: buffer(
            device,
            &label,
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        tangents: Some(buffer(
            device,
            &label,
            bytemuck::cast_slice(&tangents),
            wgpu::BufferUsages::VERTEX,
        )),
        indices: buffer(
            device,
            &label,
            bytemuck::cast_slice(&indices),
            wgpu::BufferUsages::INDEX,
        ),
        count: indices.len() as u32,
    }
}

/// A model's mesh as it is (already indexed), its tangent frames only where asked for.
fn model_mesh(device: &wgpu::Device, model: &ModelMesh, tangents: bool) -> Mesh {
    let vertices: Vec<gpu_types::Vertex> = (0..model.positions.len())
        .map(|i| gpu_types::Vertex {
            position: model.positions[i],
            normal: model.normals[i],
            uv: model.uvs[i],
        })
        .collect();
    let label = "lightlab model";
    Mesh {
        buffer: buffer(
            device,
            label,
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        tangents: tangents.then(|| tangent_buffer(device, model)),
        indices: buffer(
            device,
            label,
            bytemuck::cast_slice(&model.indices),
            wgpu::BufferUsages::INDEX,
        ),
        count: model.indices.len() as u32,
    }
}

/// A model's tangent frames (MikkTSpace, made on first use) as a vertex buffer.
fn tangent_buffer(device: &wgpu::Device, model: &ModelMesh) -> wgpu::Buffer {
    buffer(
        device,
        "lightlab model tangents",
        bytemuck::cast_slice(model.tangents()),
        wgpu::BufferUsages::VERTEX,
    )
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
