//! The unit sphere: radius 0.5 about the origin, drawn as a UV sphere of `segments` around
//! and `segments / 2` rings. u runs with the longitude φ = atan2(−z, x) (from +X towards −Z,
//! so the texture reads left to right seen from outside), `u = φ / 2π`; v with the polar
//! angle θ from the north pole at +Y, `v = θ / π`: the texture's top row is at the pole and
//! it wraps once around.

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use super::MeshVertex;

/// The sphere's radius in model space.
pub const RADIUS: f64 = 0.5;

/// A point of the sphere at longitude `phi` and polar angle `theta`.
fn point(phi: f64, theta: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.cos(),
        -theta.sin() * phi.sin(),
    ) * RADIUS
}

/// The texture coordinates of a point on (or off) the sphere, by its direction from the
/// centre: u in [0, 1), v in [0, 1].
#[must_use]
pub fn uv(p: DVec3) -> DVec2 {
    let n = p.normalize_or(DVec3::Y);
    let phi = (-n.z).atan2(n.x).rem_euclid(TAU);
    let theta = n.y.clamp(-1.0, 1.0).acos();
    DVec2::new(phi / TAU, theta / PI)
}

/// The tangent frame at longitude `phi`: T = ∂P/∂φ / |∂P/∂φ| = (−sin φ, 0, −cos φ), defined
/// at the poles too; v grows towards the south pole, along −(N × T): handedness −1.
fn tangent_at(phi: f64) -> glam::DVec4 {
    glam::DVec4::new(-phi.sin(), 0.0, -phi.cos(), -1.0)
}

/// The tangent frame at a point of (or off) the sphere, by its longitude (+X's at the poles).
#[must_use]
pub fn tangent(p: DVec3) -> glam::DVec4 {
    tangent_at(uv(p).x * TAU)
}

/// The rings from pole to pole for `segments` around.
#[must_use]
pub const fn rings(segments: u32) -> u32 {
    segments / 2
}

/// Its triangles, counter-clockwise seen from outside, normals along the radius; the seam's
/// vertices are doubled (u = 0 and u = 1) and each pole has one vertex per segment, at the
/// middle of its segment's u.
#[must_use]
pub fn vertices(segments: u32) -> Vec<MeshVertex> {
    let rings = rings(segments);
    let vertex = |i: u32, j: u32, u_shift: f64| {
        let u = (f64::from(i) + u_shift) / f64::from(segments);
        let v = f64::from(j) / f64::from(rings);
        let p = point(u * TAU, v * PI);
        MeshVertex {
            position: p.as_vec3().to_array(),
            normal: (p / RADIUS).as_vec3().to_array(),
            uv: DVec2::new(u, v).as_vec2().to_array(),
            tangent: tangent_at(u * TAU).as_vec4().to_array(),
        }
    };
    let mut out = Vec::with_capacity((segments * rings * 6) as usize);
    for j in 0..rings {
        for i in 0..segments {
            // Corners of the quad between rings j and j + 1, segments i and i + 1.
            if j == 0 {
                out.extend([vertex(i, 0, 0.5), vertex(i, 1, 0.0), vertex(i + 1, 1, 0.0)]);
            } else if j + 1 == rings {
                out.extend([
                    vertex(i, j, 0.0),
                    vertex(i, j + 1, 0.5),
                    vertex(i + 1, j, 0.0),
                ]);
            } else {
                let (a, b) = (vertex(i, j, 0.0), vertex(i + 1, j, 0.0));
                let (c, d) = (vertex(i, j + 1, 0.0), vertex(i + 1, j + 1, 0.0));
                out.extend([a, c, d, d, b, a]);
            }
        }
    }
    out
}

/// The visible (t) where the model-space ray `o + t·d` meets the sphere at t >= near: where
/// it enters, or (not `culled`) where it leaves from inside.
#[must_use]
pub fn intersect(o: DVec3, d: DVec3, near: f64, culled: bool) -> Option<f64> {
    let a = d.length_squared();
    if a < 1e-300 {
        return None;
    }
    let b = o.dot(d);
    let c = o.length_squared() - RADIUS * RADIUS;
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    // The two roots without cancellation: q = −(b + sign(b)·√disc).
    let q = -(b + disc.sqrt().copysign(b));
    let (t0, t1) = if q == 0.0 {
        (0.0, 0.0)
    } else {
        let (x, y) = (q / a, c / q);
        (x.min(y), x.max(y))
    };
    if t0 >= near {
        Some(t0)
    } else if t1 >= near && !culled {
        Some(t1)
    } else {
        None
    }
}
