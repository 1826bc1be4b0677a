//! The classic unit cube: six faces of ±0.5, flat normals, and its texture coordinates.
//!
//! One definition for both renderers: the GPU mesh is built from [`vertices`], and the
//! reference's ray caster maps a hit on face `f` with [`face_uv`], so
//! the two can never disagree on which texel lands where. Faces are numbered
//! axis·2 + (1 if the outward normal points along +axis): 0 −X, 1 +X, 2 −Y, 3 +Y, 4 −Z, 5 +Z.

use glam::{DVec2, DVec3};

use super::MeshVertex;

/// The outward normal of a face.
#[must_use]
pub fn face_normal(face: usize) -> DVec3 {
    let mut n = DVec3::ZERO;
    n[face / 2] = if face % 2 == 1 { 1.0 } else { -1.0 };
    n
}

/// The texture coordinates of a point `p` on face `face`, as the classic vertex data has
/// them: ±Z faces u = x + 0.5, v = y + 0.5; ±X faces u = y + 0.5, v = 0.5 − z; ±Y faces
/// u = x + 0.5, v = 0.5 − z. Texel row 0 (the image's top row) is sampled at v = 0.
#[must_use]
pub fn face_uv(face: usize, p: DVec3) -> DVec2 {
    match face / 2 {
        0 => DVec2::new(p.y + 0.5, 0.5 - p.z),
        1 => DVec2::new(p.x + 0.5, 0.5 - p.z),
        _ => DVec2::new(p.x + 0.5, p.y + 0.5),
    }
}

/// A face's tangent frame: the direction in which [`face_uv`]'s u grows, and the
/// handedness with which N × T points where its v grows.
#[must_use]
pub fn face_tangent(face: usize) -> glam::DVec4 {
    let at = |p: DVec3| face_uv(face, p);
    let o = face_normal(face) * 0.5;
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    // face_uv is affine: its gradient along each model axis is its change over a unit step.
    let du = axes.map(|a| at(o + a).x - at(o).x);
    let dv = axes.map(|a| at(o + a).y - at(o).y);
    let t = DVec3::from(du);
    let along_v = DVec3::from(dv);
    let n = face_normal(face);
    // The face's own axis changes neither: T and along_v lie in the face.
    glam::DVec4::from((t, super::handedness(n, t, along_v)))
}

/// The 36 vertices of the cube: 6 faces × 2 triangles, no index buffer.
#[must_use]
pub fn vertices() -> Vec<MeshVertex> {
    let mut out = Vec::with_capacity(36);
    for face in 0..6 {
        let n = face_normal(face);
        let tangent = face_tangent(face).as_vec4().to_array();
        let axis = face / 2;
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        let corner = |sa: f64, sb: f64| {
            let mut p = n * 0.5;
            p[a] = sa * 0.5;
            p[b] = sb * 0.5;
            let uv = face_uv(face, p);
            MeshVertex {
                position: p.as_vec3().to_array(),
                normal: n.as_vec3().to_array(),
                uv: uv.as_vec2().to_array(),
                tangent,
            }
        };
        let quad = [
            corner(-1.0, -1.0),
            corner(1.0, -1.0),
            corner(1.0, 1.0),
            corner(-1.0, 1.0),
        ];
        // Counter-clockwise seen from outside: the corners above run counter-clockwise
        // around +axis, so faces looking down −axis take them in reverse.
        if face % 2 == 1 {
            out.extend([quad[0], quad[1], quad[2], quad[2], quad[3], quad[0]]);
        } else {
            out.extend([quad[0], quad[3], quad[2], quad[2], quad[1], quad[0]]);
        }
    }
    out
}

/// Slab test of the unit box ±0.5 in model space; returns the visible (t, face) at t >= near.
/// A `culled` box is only seen through its front faces (where the ray enters it).
#[must_use]
pub fn intersect(o: DVec3, d: DVec3, near: f64, culled: bool) -> Option<(f64, usize)> {
    let mut t_enter = f64::NEG_INFINITY;
    let mut t_exit = f64::INFINITY;
    let mut enter_face = 0;
    let mut exit_face = 0;
    for axis in 0..3 {
        let (oa, da) = (o[axis], d[axis]);
        if da.abs() < 1e-300 {
            if oa.abs() > 0.5 {
                return None;
            }
            continue;
        }
        let t1 = (-0.5 - oa) / da;
        let t2 = (0.5 - oa) / da;
        // Entering through the face whose normal opposes the ray.
        let (t_in, t_out) = if da > 0.0 { (t1, t2) } else { (t2, t1) };
        let (in_face, out_face) = if da > 0.0 {
            (axis * 2, axis * 2 + 1)
        } else {
            (axis * 2 + 1, axis * 2)
        };
        if t_in > t_enter {
            t_enter = t_in;
            enter_face = in_face;
        }
        if t_out < t_exit {
            t_exit = t_out;
            exit_face = out_face;
        }
    }
    if t_enter > t_exit {
        return None;
    }
    if t_enter >= near {
        Some((t_enter, enter_face))
    } else if t_exit >= near && !culled {
        Some((t_exit, exit_face))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirty_six_vertices_on_their_faces() {
        let v = vertices();
        assert_eq!(v.len(), 36);
        for (i, vertex) in v.iter().enumerate() {
            let face = i / 6;
            let n = face_normal(face).as_vec3();
            assert_eq!(glam::Vec3::from(vertex.normal), n);
            assert_eq!(glam::Vec3::from(vertex.position).dot(n), 0.5);
            for c in vertex.uv {
                assert!(c == 0.0 || c == 1.0);
            }
        }
    }

    #[test]
    fn every_triangle_winds_counter_clockwise_seen_from_outside() {
        let v = vertices();
        for (t, tri) in v.chunks_exact(3).enumerate() {
            let p: Vec<glam::Vec3> = tri.iter().map(|x| glam::Vec3::from(x.position)).collect();
            let winding = (p[1] - p[0]).cross(p[2] - p[0]);
            let n = glam::Vec3::from(tri[0].normal);
            assert!(winding.dot(n) > 0.0, "triangle {t} winds inwards");
        }
    }

    #[test]
    fn uv_mapping_follows_the_classic_cube() {
        assert_eq!(
            face_uv(2, DVec3::new(0.25, -0.5, 0.1)),
            DVec2::new(0.75, 0.4)
        );
        assert_eq!(face_uv(5, DVec3::new(-0.5, 0.5, 0.5)), DVec2::new(0.0, 1.0));
        assert_eq!(
            face_uv(0, DVec3::new(-0.5, 0.5, -0.5)),
            DVec2::new(1.0, 1.0)
        );
    }
}
