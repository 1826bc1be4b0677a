//! The f64 reference's ray test for a model: a bounding volume hierarchy over its triangles,
//! built once per mesh (the first ray that needs it), each triangle met exactly in f64
//! (Möller–Trumbore on the mesh's own f32 corners).

use glam::DVec3;

use super::ModelMesh;

/// A box of the hierarchy: its bounds, and either two children or a run of triangles.
#[derive(Clone, Copy, Debug)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: the first of `count` entries of `Bvh::order`; inner: the left child (the right
    /// one follows its subtree, at `right`).
    first: u32,
    count: u32,
    right: u32,
}

/// The hierarchy of one mesh.
#[derive(Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle indices, leaf by leaf.
    order: Vec<u32>,
    corners: Vec<[DVec3; 3]>,
}

/// Triangles in a leaf at most.
const LEAF: usize = 4;

impl Bvh {
    /// Builds it for `mesh`.
    #[must_use]
    pub fn build(mesh: &ModelMesh) -> Self {
        let corners: Vec<[DVec3; 3]> = (0..mesh.triangles())
            .map(|t| {
                mesh.triangle(t)
                    .map(|i| glam::Vec3::from(mesh.positions[i]).as_dvec3())
            })
            .collect();
        let centres: Vec<DVec3> = corners.iter().map(|c| (c[0] + c[1] + c[2]) / 3.0).collect();
        let mut order: Vec<u32> = (0..corners.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * corners.len() / LEAF + 1);
        // (node index, first, count) still to split.
        let mut todo = vec![(0_usize, 0_usize, order.len())];
        nodes.push(Node {
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            first: 0,
            count: 0,
            right: 0,
        });
        while let Some((at, first, count)) = todo.pop() {
            let run = &mut order[first..first + count];
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let (mut clo, mut chi) = (lo, hi);
            for &t in run.iter() {
                for c in corners[t as usize] {
                    lo = lo.min(c);
                    hi = hi.max(c);
                }
                clo = clo.min(centres[t as usize]);
                chi = chi.max(centres[t as usize]);
            }
            nodes[at].lo = lo;
            nodes[at].hi = hi;
            let extent = chi - clo;
            if count <= LEAF || extent.max_element() <= 0.0 {
                nodes[at].first = first as u32;
                nodes[at].count = count as u32;
                continue;
            }
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let half = count / 2;
            run.select_nth_unstable_by(half, |&a, &b| {
                centres[a as usize][axis].total_cmp(&centres[b as usize][axis])
            });
            let left = nodes.len();
            nodes.push(nodes[at]);
            let right = nodes.len();
            nodes.push(nodes[at]);
            nodes[at].first = left as u32;
            nodes[at].right = right as u32;
            nodes[at].count = 0;
            todo.push((left, first, half));
            todo.push((right, first + half, count - half));
        }
        Self {
            nodes,
            order,
            corners,
        }
    }

    /// The nearest triangle the ray `o + t·d` meets at t >= `near`: (t, triangle); either
    /// side of a triangle counts (a model is seen from both sides).
    #[must_use]
    pub fn intersect(&self, o: DVec3, d: DVec3, near: f64) -> Option<(f64, usize)> {
        let inv = DVec3::ONE / d;
        let mut best: Option<(f64, usize)> = None;
        let mut stack = vec![0_usize];
        while let Some(at) = stack.pop() {
            let node = &self.nodes[at];
            let far = best.map_or(f64::INFINITY, |b| b.0);
            if !slab(node, o, inv, near, far) {
                continue;
            }
            if node.count > 0 {
                let run = &self.order[node.first as usize..(node.first + node.count) as usize];
                for &t in run {
                    if let Some(hit) = triangle(&self.corners[t as usize], o, d)
                        && hit >= near
                        && best.is_none_or(|b| hit < b.0)
                    {
                        best = Some((hit, t as usize));
                    }
                }
            } else {
                stack.push(node.right as usize);
                stack.push(node.first as usize);
            }
        }
        best
    }
}

/// Whether the ray meets the node's box within [near, far].
fn slab(node: &Node, o: DVec3, inv: DVec3, near: f64, far: f64) -> bool {
    let a = (node.lo - o) * inv;
    let b = (node.hi - o) * inv;
    // A ray along a slab's plane gives NaN there: that axis does not limit it.
    let enter = a.min(b);
    let exit = a.max(b);
    let enter = [enter.x, enter.y, enter.z]
        .into_iter()
        .filter(|v| !v.is_nan())
        .fold(near, f64::max);
    let exit = [exit.x, exit.y, exit.z]
        .into_iter()
        .filter(|v| !v.is_nan())
        .fold(far, f64::min);
    enter <= exit * (1.0 + 1e-12) + 1e-12
}

/// Where the ray meets the triangle (either side), by Möller–Trumbore.
fn triangle(c: &[DVec3; 3], o: DVec3, d: DVec3) -> Option<f64> {
    let e1 = c[1] - c[0];
    let e2 = c[2] - c[0];
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = o - c[0];
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(q) / det)
}

/// The barycentric weights of `p` (projected onto the triangle's plane) in `c`.
#[must_use]
pub fn barycentric(c: &[DVec3; 3], p: DVec3) -> DVec3 {
    let (e1, e2, ep) = (c[1] - c[0], c[2] - c[0], p - c[0]);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (dp1, dp2) = (ep.dot(e1), ep.dot(e2));
    let det = d11 * d22 - d12 * d12;
    if det.abs() < 1e-300 {
        return DVec3::new(1.0, 0.0, 0.0);
    }
    let v = (d22 * dp1 - d12 * dp2) / det;
    let w = (d11 * dp2 - d12 * dp1) / det;
    DVec3::new(1.0 - v - w, v, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::load::tests::CUBE_OBJ;

    #[test]
    fn the_hierarchy_finds_the_nearest_triangle_as_a_scan_does() {
        let mesh = crate::models::parse(CUBE_OBJ.as_bytes(), std::path::Path::new("c.obj"))
            .expect("a cube");
        let bvh = Bvh::build(&mesh);
        let mut rng = crate::fuzz::Rng::new(7);
        let mut r = || (rng.next_u64() % 2001) as f64 / 1000.0 - 1.0;
        for _ in 0..500 {
            let o = DVec3::new(r(), r(), r()) * 2.0;
            let d = DVec3::new(r(), r(), r());
            let scan = (0..mesh.triangles())
                .filter_map(|t| {
                    let hit = triangle(&bvh.corners[t], o, d)?;
                    (hit >= 0.0).then_some(hit)
                })
                .fold(None, |b: Option<f64>, t| Some(b.map_or(t, |b| b.min(t))));
            assert_eq!(bvh.intersect(o, d, 0.0).map(|h| h.0), scan, "{o} {d}");
        }
        // Straight down onto the floor's middle: the floor at y = −0.5.
        let (t, tri) = bvh
            .intersect(DVec3::new(0.1, 2.0, 0.1), DVec3::NEG_Y, 0.0)
            .expect("the top");
        assert!((t - 1.5).abs() < 1e-12);
        let c = bvh.corners[tri];
        let w = barycentric(&c, DVec3::new(0.1, 0.5, 0.1));
        assert!((w.x + w.y + w.z - 1.0).abs() < 1e-12 && w.min_element() >= 0.0);
    }
}
