//! A model's tangent frames, by MikkTSpace (what bakers of normal maps assume), made only
//! the first time a normal-mapped material draws the model; and the surface at a point of
//! one of its triangles, as the f64 reference reads it (the corners' attributes, weighted as
//! the GPU interpolates them).

use glam::{DVec2, DVec3, DVec4, Vec3};

use super::bvh::barycentric;
use super::{Bvh, ModelMesh};

struct Frames<'a> {
    mesh: &'a ModelMesh,
    out: Vec<[f32; 4]>,
}

impl bevy_mikktspace::Geometry for Frames<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangles()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.mesh.triangle(face)[vert]]
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.mesh.triangle(face)[vert]]
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[self.mesh.triangle(face)[vert]]
    }

    fn set_tangent(
        &mut self,
        tangent_space: Option<bevy_mikktspace::TangentSpace>,
        face: usize,
        vert: usize,
    ) {
        if let Some(t) = tangent_space {
            let i = self.mesh.triangle(face)[vert];
            self.out[i] = t.tangent_encoded();
        }
    }
}

impl ModelMesh {
    /// One tangent frame per vertex (xyz along which u grows, w the handedness, as
    /// [`crate::shapes::MeshVertex::tangent`]), made on first use. A vertex MikkTSpace gives
    /// none (no uv area around it) gets a frame perpendicular to its normal.
    pub fn tangents(&self) -> &[[f32; 4]] {
        self.tangents.get_or_init(|| {
            let fallback = self.normals.iter().map(|n| {
                let t = Vec3::from(*n).any_orthonormal_vector();
                [t.x, t.y, t.z, 1.0]
            });
            let mut frames = Frames {
                mesh: self,
                out: fallback.collect(),
            };
            // Its error type has no values: generation always succeeds.
            let _ = bevy_mikktspace::generate_tangents(&mut frames);
            for t in &mut frames.out {
                let v = Vec3::new(t[0], t[1], t[2]);
                if !v.is_finite() || v.length_squared() < 1.0e-12 {
                    *t = [1.0, 0.0, 0.0, 1.0];
                }
            }
            frames.out
        })
    }

    /// Its ray-test hierarchy, built on first use.
    pub fn bvh(&self) -> &Bvh {
        self.bvh.get_or_init(|| Bvh::build(self))
    }

    fn corners(&self, tri: usize) -> ([usize; 3], [DVec3; 3]) {
        let i = self.triangle(tri);
        (i, i.map(|i| Vec3::from(self.positions[i]).as_dvec3()))
    }

    /// The unit normal and texture coordinates at the model-space point `p` of triangle
    /// `tri`: its corners' interpolated (the normal made unit, the face's where they cancel).
    #[must_use]
    pub fn surface(&self, tri: usize, p: DVec3) -> (DVec3, DVec2) {
        let (i, c) = self.corners(tri);
        let w = barycentric(&c, p);
        let n: DVec3 = (0..3)
            .map(|k| Vec3::from(self.normals[i[k]]).as_dvec3() * w[k])
            .sum();
        let face = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or(DVec3::Y);
        let uv: DVec2 = (0..3)
            .map(|k| glam::Vec2::from(self.uvs[i[k]]).as_dvec2() * w[k])
            .sum();
        (n.normalize_or(face), uv)
    }

    /// The interpolated tangent frame at `p` of triangle `tri` (the first corner's
    /// handedness), as the GPU's varying interpolates it.
    #[must_use]
    pub fn tangent(&self, tri: usize, p: DVec3) -> DVec4 {
        let (i, c) = self.corners(tri);
        let w = barycentric(&c, p);
        let frames = self.tangents();
        let t: DVec3 = (0..3)
            .map(|k| {
                let f = frames[i[k]];
                DVec3::new(f64::from(f[0]), f64::from(f[1]), f64::from(f[2])) * w[k]
            })
            .sum();
        DVec4::from((t, f64::from(frames[i[0]][3])))
    }
}

#[cfg(test)]
mod tests {
    use crate::models::load::tests::CUBE_OBJ;

    #[test]
    fn tangent_frames_are_made_once_and_follow_the_uv() {
        let mesh = crate::models::parse(CUBE_OBJ.as_bytes(), std::path::Path::new("c.obj"))
            .expect("a cube");
        let t = mesh.tangents();
        assert_eq!(t.len(), mesh.positions.len());
        assert!(std::ptr::eq(t, mesh.tangents()));
        for f in t {
            let v = glam::Vec3::new(f[0], f[1], f[2]);
            assert!((v.length() - 1.0).abs() < 1e-3, "{f:?}");
            assert!(f[3] == 1.0 || f[3] == -1.0);
        }
        // On a torus (uv over its whole surface), each corner's T points where u grows
        // across every triangle.
        let torus = crate::models::samples::torus_obj(16, 8);
        let mesh =
            crate::models::parse(torus.as_bytes(), std::path::Path::new("t.obj")).expect("a torus");
        let t = mesh.tangents();
        for tri in 0..mesh.triangles() {
            let i = mesh.triangle(tri);
            let p = i.map(|k| glam::Vec3::from(mesh.positions[k]));
            let uv = i.map(|k| glam::Vec2::from(mesh.uvs[k]));
            let (e1, e2, d1, d2) = (p[1] - p[0], p[2] - p[0], uv[1] - uv[0], uv[2] - uv[0]);
            let det = d1.x * d2.y - d2.x * d1.y;
            let dp_du = (e1 * d2.y - e2 * d1.y) / det;
            for k in i {
                let f = t[k];
                assert!(
                    glam::Vec3::new(f[0], f[1], f[2]).dot(dp_du.normalize()) > 0.5,
                    "{tri}"
                );
            }
        }
    }
}
