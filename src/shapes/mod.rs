//! The shapes' geometry, one definition for both renderers: the GPU's meshes are built from
//! [`vertices`], and the f64 reference's rays meet the same shapes ([`intersect`]) and read
//! their normals and texture coordinates ([`surface`]) from the exact surface. Every shape
//! fills the unit cube ±0.5 of its model space (so a bounding sphere of that cube bounds it).
//!
//! Where the two differ, they differ by design: the GPU's sphere is the inscribed polyhedron
//! of its segments, the reference's the true sphere (a silhouette within 1 − cos(π/segments)
//! of the radius, 0.12 % at 64 segments, 0.03 % at 128).

pub mod cube;
pub mod plane;
pub mod sphere;

use glam::{DVec2, DVec3};

use crate::scene::{MeshKind, Shape};

/// One vertex of a mesh: what every shape's mesh is made of (one vertex layout for all).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshVertex {
    /// Model-space position.
    pub position: [f32; 3],
    /// Outward unit normal.
    pub normal: [f32; 3],
    /// Texture coordinates (before a plane's tiling).
    pub uv: [f32; 2],
    /// The unit tangent along which u grows (xyz), and the handedness w = ±1 with which
    /// w·(normal × tangent) points where v grows: the frame a normal map's texels live in.
    pub tangent: [f32; 4],
}

/// The triangles of a mesh, three vertices each (no index buffer), counter-clockwise seen
/// from outside.
#[must_use]
pub fn vertices(mesh: MeshKind) -> Vec<MeshVertex> {
    match mesh {
        MeshKind::Box => cube::vertices(),
        MeshKind::Plane => plane::vertices(),
        MeshKind::Sphere(segments) => sphere::vertices(segments),
        // A model is drawn indexed as it was loaded (`render::device::meshes`).
        MeshKind::Model(_) => Vec::new(),
    }
}

/// Whether a shape is seen from both sides whatever the view (a plane has no inside to hide
/// its back: the GPU draws it without culling, as the reference sees it).
#[must_use]
pub const fn open(shape: &Shape) -> bool {
    matches!(shape, Shape::Plane { .. })
}

/// Whether a shape is drawn without culling its back faces: a plane, and a model that is not
/// closed and wound outwards (a file's surfaces need not be; one still loading counts as
/// open).
#[must_use]
pub fn two_sided(shape: &Shape) -> bool {
    match shape {
        Shape::Plane { .. } => true,
        Shape::Model { file } => file.mesh().is_none_or(|m| !m.closed),
        Shape::Box | Shape::Sphere { .. } => false,
    }
}

/// The radius of the smallest sphere about the model's origin that holds `shape` scaled by
/// `scale` (per model axis), whatever its rotation.
#[must_use]
pub fn bounding_radius(shape: &Shape, scale: [f32; 3]) -> f64 {
    let [x, y, z] = scale.map(|s| f64::from(s).abs());
    match shape {
        // A model lies within the unit cube.
        Shape::Box | Shape::Model { .. } => 0.5 * (x * x + y * y + z * z).sqrt(),
        Shape::Plane { .. } => 0.5 * (x * x + z * z).sqrt(),
        Shape::Sphere { .. } => sphere::RADIUS * x.max(y).max(z),
    }
}

/// The lowest world height of `shape` placed by `world_from_model` (where a floor under it
/// lies): a box's or a plane's lowest corner, an ellipsoid's exact bottom.
#[must_use]
pub fn lowest_y(shape: &Shape, world_from_model: &glam::DMat4) -> f64 {
    let m = world_from_model;
    match shape {
        Shape::Sphere { .. } => {
            // y = t.y + row_y · p over |p| = r: at least t.y − r·|row_y|.
            let row = glam::DVec3::new(m.x_axis.y, m.y_axis.y, m.z_axis.y);
            m.w_axis.y - sphere::RADIUS * row.length()
        }
        Shape::Box | Shape::Plane { .. } | Shape::Model { .. } => {
            let ys: &[f64] = if open(shape) { &[0.0] } else { &[-0.5, 0.5] };
            let mut lowest = f64::INFINITY;
            for &y in ys {
                for (x, z) in [(-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)] {
                    lowest = lowest.min(m.transform_point3(DVec3::new(x, y, z)).y);
                }
            }
            lowest
        }
    }
}

/// Where the model-space ray `o + t·d` first meets `shape` at t >= near: (t, face), the face
/// 0 for the plane and the sphere. A `culled` closed shape is only seen from outside.
#[must_use]
pub fn intersect(
    shape: &Shape,
    o: DVec3,
    d: DVec3,
    near: f64,
    culled: bool,
) -> Option<(f64, usize)> {
    match shape {
        Shape::Box => cube::intersect(o, d, near, culled),
        Shape::Plane { .. } => plane::intersect(o, d, near).map(|t| (t, 0)),
        Shape::Sphere { .. } => sphere::intersect(o, d, near, culled).map(|t| (t, 0)),
        // The face is the triangle; a model is seen from both sides.
        Shape::Model { file } => file.mesh()?.bvh().intersect(o, d, near),
    }
}

/// The outward unit normal (model space) and the texture coordinates (tiling applied) at the
/// model-space point `p` of `face`.
#[must_use]
pub fn surface(shape: &Shape, face: usize, p: DVec3) -> (DVec3, DVec2) {
    match shape {
        Shape::Box => (cube::face_normal(face), cube::face_uv(face, p)),
        Shape::Plane { tiling } => (
            DVec3::Y,
            plane::uv(p) * DVec2::new(f64::from(tiling[0]), f64::from(tiling[1])),
        ),
        Shape::Sphere { .. } => (p.normalize_or(DVec3::Y), sphere::uv(p)),
        Shape::Model { file } => file
            .mesh()
            .map_or((DVec3::Y, DVec2::ZERO), |m| m.surface(face, p)),
    }
}

/// The tangent frame (model space) at the point `p` of `face`: the unit direction in which u
/// grows and the handedness w = ±1 (w·(N × T) is where v grows), as [`MeshVertex::tangent`].
#[must_use]
pub fn tangent(shape: &Shape, face: usize, p: DVec3) -> glam::DVec4 {
    match shape {
        Shape::Box => cube::face_tangent(face),
        Shape::Plane { .. } => plane::TANGENT,
        Shape::Sphere { .. } => sphere::tangent(p),
        Shape::Model { file } => file
            .mesh()
            .map_or(glam::DVec4::new(1.0, 0.0, 0.0, 1.0), |m| m.tangent(face, p)),
    }
}

/// The handedness of a frame: +1 when `n × t` points along `along_v` (where v grows), else
/// −1.
#[must_use]
pub fn handedness(n: DVec3, t: DVec3, along_v: DVec3) -> f64 {
    if n.cross(t).dot(along_v) >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// The texture coordinates where the model-space ray `o + t·d` meets the plane tangent to
/// `shape` at its point `p` of `face` (the footprint of a ray beside it, for filtering):
/// None where the ray runs along that plane. A sphere's u is unwrapped to lie within ½ of
/// `p`'s, as the GPU's facets interpolate it.
#[must_use]
pub fn uv_on_tangent_plane(
    shape: &Shape,
    face: usize,
    p: DVec3,
    o: DVec3,
    d: DVec3,
) -> Option<DVec2> {
    let (n, at_p) = surface(shape, face, p);
    let along = n.dot(d);
    if along.abs() < 1e-300 {
        return None;
    }
    let q = o + d * (n.dot(p - o) / along);
    let (_, mut uv) = surface(shape, face, q);
    if matches!(shape, Shape::Sphere { .. }) {
        uv.x -= (uv.x - at_p.x).round();
    }
    Some(uv)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangles_wind_outwards(mesh: MeshKind) {
        let v = vertices(mesh);
        assert_eq!(v.len() % 3, 0);
        for (t, tri) in v.chunks_exact(3).enumerate() {
            let p: Vec<glam::Vec3> = tri.iter().map(|x| glam::Vec3::from(x.position)).collect();
            let winding = (p[1] - p[0]).cross(p[2] - p[0]);
            let n: glam::Vec3 = tri.iter().map(|x| glam::Vec3::from(x.normal)).sum();
            assert!(winding.dot(n) > 0.0, "{mesh:?} triangle {t} winds inwards");
        }
    }

    #[test]
    fn every_mesh_winds_counter_clockwise_seen_from_outside() {
        for mesh in [
            MeshKind::Box,
            MeshKind::Plane,
            MeshKind::Sphere(8),
            MeshKind::Sphere(64),
        ] {
            triangles_wind_outwards(mesh);
        }
    }

    #[test]
    fn the_meshes_vertices_lie_on_the_exact_surface_with_its_normal_and_uv() {
        for shape in [Shape::PLANE, Shape::SPHERE, Shape::Sphere { segments: 12 }] {
            for v in vertices(shape.mesh()) {
                let p = glam::Vec3::from(v.position).as_dvec3();
                let (n, uv) = surface(&shape, 0, p);
                assert!(
                    (n - glam::Vec3::from(v.normal).as_dvec3()).length() < 1e-6,
                    "{shape:?} {v:?}"
                );
                let mesh_uv = glam::Vec2::from(v.uv).as_dvec2();
                // A pole's u is its segment's middle, the seam's 1 is the reference's 0.
                let pole = p.y.abs() > 0.5 - 1e-6;
                let du = (uv.x - mesh_uv.x) - (uv.x - mesh_uv.x).round();
                assert!(pole || du.abs() < 1e-6, "{shape:?} {v:?}: {uv}");
                assert!((uv.y - mesh_uv.y).abs() < 1e-6, "{shape:?} {v:?}: {uv}");
                if let Shape::Sphere { .. } = shape {
                    assert!((p.length() - sphere::RADIUS).abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn each_meshs_tangent_frame_follows_its_texture_coordinates() {
        // On every triangle, T is where u grows and w·(N × T) where v grows, as the uv of
        // the triangle's own corners says (the frame a normal map's texels are read in).
        for mesh in [MeshKind::Box, MeshKind::Plane, MeshKind::Sphere(16)] {
            for tri in vertices(mesh).chunks_exact(3) {
                let tri: [MeshVertex; 3] = [tri[0], tri[1], tri[2]];
                let p = tri.map(|v| glam::Vec3::from(v.position).as_dvec3());
                let uv = tri.map(|v| glam::Vec2::from(v.uv).as_dvec2());
                let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
                let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
                let det = d1.x * d2.y - d2.x * d1.y;
                let dp_du = (e1 * d2.y - e2 * d1.y) / det;
                let dp_dv = (e2 * d1.x - e1 * d2.x) / det;
                for v in &tri {
                    let t = glam::Vec4::from(v.tangent).as_dvec4();
                    let n = glam::Vec3::from(v.normal).as_dvec3();
                    assert!((t.truncate().length() - 1.0).abs() < 1e-6, "{mesh:?} {v:?}");
                    assert!(t.truncate().dot(dp_du.normalize()) > 0.9, "{mesh:?} {v:?}");
                    let b = n.cross(t.truncate()) * t.w;
                    assert!(b.dot(dp_dv.normalize()) > 0.9, "{mesh:?} {v:?}");
                }
            }
        }
        // The exact surface's frame is the mesh's at its vertices.
        for shape in [Shape::Box, Shape::PLANE, Shape::Sphere { segments: 16 }] {
            for (i, v) in vertices(shape.mesh()).iter().enumerate() {
                let p = glam::Vec3::from(v.position).as_dvec3();
                let face = if shape == Shape::Box { i / 6 } else { 0 };
                let exact = tangent(&shape, face, p);
                let pole = p.y.abs() > 0.5 - 1e-6 && shape != Shape::Box;
                let mesh_t = glam::Vec4::from(v.tangent).as_dvec4();
                assert!(pole || (exact - mesh_t).length() < 1e-6, "{shape:?} {v:?}");
            }
        }
    }

    #[test]
    fn rays_meet_the_plane_from_both_sides_and_the_sphere_at_its_radius() {
        let plane = Shape::Plane { tiling: [4.0, 2.0] };
        let down = intersect(&plane, DVec3::new(0.1, 2.0, 0.2), DVec3::NEG_Y, 0.0, true);
        assert_eq!(down, Some((2.0, 0)));
        let up = intersect(&plane, DVec3::new(0.1, -1.0, 0.2), DVec3::Y, 0.0, true);
        assert_eq!(up, Some((1.0, 0)));
        assert!(intersect(&plane, DVec3::new(0.6, 1.0, 0.0), DVec3::NEG_Y, 0.0, false).is_none());
        // Tiling repeats the texture: the far corner's uv is (4, 2).
        let (n, uv) = surface(&plane, 0, DVec3::new(0.5, 0.0, -0.5));
        assert_eq!((n, uv), (DVec3::Y, DVec2::new(4.0, 2.0)));

        let ball = Shape::SPHERE;
        let (t, _) =
            intersect(&ball, DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, 0.1, true).expect("hit");
        assert!((t - 2.5).abs() < 1e-12);
        // From inside, only an unculled sphere is seen (its far side).
        let (t, _) = intersect(&ball, DVec3::ZERO, DVec3::X, 0.1, false).expect("inside");
        assert!((t - 0.5).abs() < 1e-12);
        assert!(intersect(&ball, DVec3::ZERO, DVec3::X, 0.1, true).is_none());
        // A grazing ray just outside misses, just inside hits.
        assert!(
            intersect(
                &ball,
                DVec3::new(0.5 + 1e-9, 0.0, 3.0),
                DVec3::NEG_Z,
                0.0,
                true
            )
            .is_none()
        );
        assert!(
            intersect(
                &ball,
                DVec3::new(0.5 - 1e-9, 0.0, 3.0),
                DVec3::NEG_Z,
                0.0,
                true
            )
            .is_some()
        );
    }

    #[test]
    fn a_scenes_mesh_budget_counts_each_distinct_mesh_once() {
        for shape in [
            Shape::Box,
            Shape::PLANE,
            Shape::Sphere { segments: 8 },
            Shape::SPHERE,
        ] {
            let n = crate::scene::mesh_triangles([&shape, &shape]);
            assert_eq!(n as usize, vertices(shape.mesh()).len() / 3, "{shape:?}");
        }
        // Every count from 8 to 512 at once is over the budget; the largest alone is not.
        let all: Vec<Shape> = (8..=512)
            .map(|segments| Shape::Sphere { segments })
            .collect();
        assert!(crate::scene::mesh_triangles(&all) > crate::scene::MAX_MESH_TRIANGLES);
        let largest = Shape::Sphere { segments: 512 };
        assert!(crate::scene::mesh_triangles([&largest]) < crate::scene::MAX_MESH_TRIANGLES);
        let mut scene = crate::scene::Scene::classic();
        scene.objects = all
            .into_iter()
            .map(|shape| crate::scene::Object {
                shape,
                ..crate::scene::Object::default()
            })
            .collect();
        let problems = crate::scene::validate::validate(&scene);
        assert!(
            problems.iter().any(|p| p.field == "objects"),
            "{problems:?}"
        );
        assert!(crate::scene::validate::validate(&scene.sanitized()).is_empty());
    }

    #[test]
    fn the_lowest_point_is_the_shapes_own() {
        let m = glam::DMat4::from_scale_rotation_translation(
            DVec3::new(8.0, 1.0, 8.0),
            glam::DQuat::IDENTITY,
            DVec3::new(0.0, -0.75, 0.0),
        );
        assert_eq!(lowest_y(&Shape::PLANE, &m), -0.75);
        assert_eq!(lowest_y(&Shape::Box, &m), -1.25);
        // A sphere of diameter 1.5 at height 0, turned: its bottom at −0.75.
        let ball = glam::DMat4::from_scale_rotation_translation(
            DVec3::splat(1.5),
            glam::DQuat::from_rotation_x(0.7),
            DVec3::ZERO,
        );
        assert!((lowest_y(&Shape::SPHERE, &ball) + 0.75).abs() < 1e-12);
        // Squashed to half its height and turned a quarter about X: its Z radius is its
        // height now.
        let squashed = glam::DMat4::from_scale_rotation_translation(
            DVec3::new(1.0, 0.5, 2.0),
            glam::DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
            DVec3::ZERO,
        );
        assert!((lowest_y(&Shape::SPHERE, &squashed) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_bounding_radius_holds_every_vertex_of_the_mesh() {
        let scale = [1.5, 0.5, 2.0];
        for shape in [Shape::Box, Shape::PLANE, Shape::SPHERE] {
            let r = bounding_radius(&shape, scale);
            let farthest = vertices(shape.mesh())
                .iter()
                .map(|v| (glam::Vec3::from(v.position) * glam::Vec3::from(scale)).length())
                .fold(0.0_f32, f32::max);
            assert!(
                f64::from(farthest) <= r + 1e-6,
                "{shape:?}: {farthest} > {r}"
            );
            // Tight: a vertex lies within a hundredth of it.
            assert!(
                f64::from(farthest) > r * 0.99,
                "{shape:?}: {farthest} of {r}"
            );
        }
    }

    #[test]
    fn a_footprint_across_the_spheres_seam_stays_small() {
        let ball = Shape::SPHERE;
        // On the seam (u = 0 at +X), rays a little above and below along z.
        let p = DVec3::new(0.5, 0.0, 0.0);
        let o = DVec3::new(3.0, 0.0, 0.0);
        let a = uv_on_tangent_plane(&ball, 0, p, o, DVec3::new(-1.0, 0.0, 0.01)).expect("a");
        let b = uv_on_tangent_plane(&ball, 0, p, o, DVec3::new(-1.0, 0.0, -0.01)).expect("b");
        assert!((a - b).length() < 0.05, "{a} {b}");
    }
}
