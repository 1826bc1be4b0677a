//! What an object is: the container box, a plane, a sphere or a model from a file, each
//! filling the unit cube (±0.5) of its model space, which the object's transform places and
//! sizes.

use serde::{Deserialize, Serialize};

use super::Limit;

/// An object's surface in model space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// The classic container: the unit cube, its texture once on each face.
    #[default]
    Box,
    /// A square of side 1 in the model's XZ plane, facing +Y (a floor; turned, a wall),
    /// its texture repeated `tiling` times along X and Z. Seen from both sides.
    Plane {
        /// Repeats of the texture along the model's X and Z.
        tiling: [f32; 2],
    },
    /// A sphere of diameter 1, its texture wrapped once around (u along the longitude from
    /// +X towards +Z, v from the north pole at +Y), drawn as `segments` around by
    /// `segments / 2` from pole to pole.
    Sphere {
        /// Facets around the equator.
        segments: u32,
    },
    /// A model from a file (OBJ, glTF, GLB), fitted to the unit cube: its largest side 1,
    /// standing on the cube's floor (so the object's scale is its size). Its path is written
    /// relative to the preset's folder.
    Model {
        /// The file.
        file: crate::models::ModelFile,
    },
}

/// A plane's texture repeats: more than 0, at most 10⁴; the editor offers up to 64.
pub const TILING: Limit = Limit::closed(1.0, 1.0e-3, 1.0e4).with_ui(0.05, 64.0);
/// A sphere's segments around its equator.
pub const SEGMENTS: (u32, u32) = (8, 512);
/// The segments a new sphere gets: a silhouette within 0.03 % of the true sphere's radius
/// (at 64 the texture's details near the silhouette moved by up to 12 steps against the f64
/// reference's true sphere, at 128 by 3.4: `material_ball`, 512×384).
pub const DEFAULT_SEGMENTS: u32 = 128;

/// The most triangles the distinct meshes of a scene's shapes may hold together (each sphere
/// segment count in use is a mesh of its own: 4096 spheres of different counts would
/// otherwise ask for gigabytes).
pub const MAX_MESH_TRIANGLES: u64 = 1 << 22;

/// The triangles of the distinct meshes `shapes` draw with.
#[must_use]
pub fn mesh_triangles<'a>(shapes: impl IntoIterator<Item = &'a Shape>) -> u64 {
    let mut meshes: Vec<MeshKind> = shapes.into_iter().map(Shape::mesh).collect();
    meshes.sort_unstable();
    meshes.dedup();
    meshes
        .iter()
        .map(|m| match *m {
            MeshKind::Box => 12,
            MeshKind::Plane => 2,
            // Two per quad, one per segment at each pole.
            MeshKind::Sphere(s) => u64::from(s) * u64::from(s / 2) * 2 - 2 * u64::from(s),
            // A model's file has limits of its own (`models::MAX_TRIANGLES`).
            MeshKind::Model(_) => 0,
        })
        .sum()
}

impl Shape {
    /// A plane with its texture once across.
    pub const PLANE: Self = Self::Plane { tiling: [1.0, 1.0] };
    /// A sphere of [`DEFAULT_SEGMENTS`].
    pub const SPHERE: Self = Self::Sphere {
        segments: DEFAULT_SEGMENTS,
    };

    /// Whether it is the container box (left out of a preset file: the default).
    #[must_use]
    pub fn is_box(&self) -> bool {
        *self == Self::Box
    }

    /// Its name in the editor.
    #[must_use]
    pub const fn label(&self) -> &'static str {
        match self {
            Self::Box => "Box",
            Self::Plane { .. } => "Plane",
            Self::Sphere { .. } => "Sphere",
            Self::Model { .. } => "Model",
        }
    }

    /// How many times its texture repeats along its u and v.
    #[must_use]
    pub const fn uv_scale(&self) -> [f32; 2] {
        match self {
            Self::Plane { tiling } => *tiling,
            Self::Box | Self::Sphere { .. } | Self::Model { .. } => [1.0, 1.0],
        }
    }

    /// The mesh that draws it (shapes differing only by tiling share one).
    #[must_use]
    pub const fn mesh(&self) -> MeshKind {
        match self {
            Self::Box => MeshKind::Box,
            Self::Plane { .. } => MeshKind::Plane,
            Self::Sphere { segments } => MeshKind::Sphere(*segments),
            Self::Model { file } => MeshKind::Model(*file),
        }
    }
}

/// One GPU mesh: what a group of instances draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeshKind {
    /// The unit cube's 36 vertices.
    Box,
    /// The unit square facing +Y.
    Plane,
    /// The UV sphere of this many segments around.
    Sphere(u32),
    /// A model file's mesh.
    Model(crate::models::ModelFile),
}
