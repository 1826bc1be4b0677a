//! The unit plane: the square ±0.5 of the model's XZ plane, facing +Y, mapped as the cube's
//! top face is (u = x + 0.5, v = 0.5 − z), so a floor reads as the containers' lids do.

use glam::{DVec2, DVec3};

use super::MeshVertex;

/// The texture coordinates (before tiling) of a point on the plane.
#[must_use]
pub fn uv(p: DVec3) -> DVec2 {
    DVec2::new(p.x + 0.5, 0.5 - p.z)
}

/// Its tangent frame: u grows along +X, v along −Z = +Y × +X (handedness +1).
pub const TANGENT: glam::DVec4 = glam::DVec4::new(1.0, 0.0, 0.0, 1.0);

/// Its two triangles, counter-clockwise seen from above (+Y).
#[must_use]
pub fn vertices() -> Vec<MeshVertex> {
    let corner = |x: f64, z: f64| {
        let p = DVec3::new(x, 0.0, z);
        MeshVertex {
            position: p.as_vec3().to_array(),
            normal: [0.0, 1.0, 0.0],
            uv: uv(p).as_vec2().to_array(),
            tangent: TANGENT.as_vec4().to_array(),
        }
    };
    let q = [
        corner(-0.5, 0.5),
        corner(0.5, 0.5),
        corner(0.5, -0.5),
        corner(-0.5, -0.5),
    ];
    vec![q[0], q[1], q[2], q[2], q[3], q[0]]
}

/// Where the model-space ray `o + t·d` meets the plane within its square, at t >= near,
/// from either side.
#[must_use]
pub fn intersect(o: DVec3, d: DVec3, near: f64) -> Option<f64> {
    if d.y.abs() < 1e-300 {
        return None;
    }
    let t = -o.y / d.y;
    let p = o + d * t;
    (t >= near && p.x.abs() <= 0.5 && p.z.abs() <= 0.5).then_some(t)
}
