//! The order and sidedness the objects are drawn in: work saved without changing a pixel.
//!
//! A box or a sphere is closed, so from outside only its front faces can be seen: its
//! back faces are culled (on lavapipe a hidden face drawn before the face in front of it is
//! shaded in full, and masked-off work is not skipped, so culling is the way to save it). A
//! container the eye is inside of, or so close to that the near plane cuts its front face
//! (then the far side shows, as in the reference), or mirrored (negative scale turns its
//! winding), is drawn two-sided, as the classic program draws every box; so is every plane
//! (seen from both sides, and it cannot hide itself). The culled ones go
//! front to back, so the depth test rejects what lies behind before it is shaded.

use glam::{DMat3, DVec3};

use crate::scene::Scene;

/// The containers in the order they are drawn: indices into `scene.objects`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DrawOrder {
    /// Every container, the two-sided ones first, then the culled ones front to back.
    pub objects: Vec<usize>,
    /// How many of the first `objects` are drawn two-sided.
    pub two_sided: usize,
}

/// How far from the eye the near plane reaches (its corners), for a frame of `aspect`.
fn near_reach(scene: &Scene, aspect: f64) -> f64 {
    let c = &scene.camera;
    let tan_y = (f64::from(c.fov_deg).to_radians() / 2.0).tan();
    let tan_x = tan_y * aspect;
    f64::from(c.near) * (1.0 + tan_y * tan_y + tan_x * tan_x).sqrt()
}

/// Whether `object` must be drawn two-sided for an eye at `eye`: a plane, mirrored, or its
/// unit cube (which bounds every shape) within `reach` of the eye (inside it included).
fn two_sided(object: &crate::scene::Object, eye: DVec3, reach: f64) -> bool {
    if crate::shapes::two_sided(&object.shape) {
        return true;
    }
    let m = object.world_from_model_f64();
    let linear = DMat3::from_mat4(m);
    if linear.determinant() <= 0.0 {
        return true;
    }
    let local = m.inverse().transform_point3(eye);
    let closest = local.clamp(DVec3::splat(-0.5), DVec3::splat(0.5));
    // The distance in world units from the eye to the box (0 inside it).
    (linear * (local - closest)).length() <= reach * 1.01 + 1.0e-9
}

/// The draw order of a sanitized scene's containers for a frame of `aspect`. With
/// `optimize` false, every container is two-sided, in file order (the classic way).
#[must_use]
pub fn draw_order(scene: &Scene, aspect: f64, optimize: bool) -> DrawOrder {
    let n = scene.objects.len();
    if !optimize {
        return DrawOrder {
            objects: (0..n).collect(),
            two_sided: n,
        };
    }
    let eye = scene.camera.basis_f64().eye;
    let reach = near_reach(scene, aspect);
    let (mut inside, mut outside): (Vec<usize>, Vec<usize>) =
        (0..n).partition(|&i| two_sided(&scene.objects[i], eye, reach));
    let distance = |i: usize| {
        let p = scene.objects[i].position;
        (DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])) - eye).length_squared()
    };
    outside.sort_by(|&a, &b| distance(a).total_cmp(&distance(b)));
    let two_sided = inside.len();
    inside.extend(outside);
    DrawOrder {
        objects: inside,
        two_sided,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Object;

    #[test]
    fn the_classic_view_culls_every_box_and_sorts_them_near_to_far() {
        let s = Scene::classic();
        let order = draw_order(&s, 4.0 / 3.0, true);
        assert_eq!(order.two_sided, 0);
        assert_eq!(order.objects.len(), 10);
        // Container 0 at the origin is nearest the eye at (0, 0, 3), container 1 at
        // (2, 5, -15) the farthest.
        assert_eq!(order.objects[0], 0);
        assert_eq!(order.objects.last(), Some(&1));
    }

    #[test]
    fn boxes_the_eye_is_in_or_near_and_mirrored_boxes_are_two_sided() {
        let mut s = Scene::classic();
        s.camera.position = [0.0, 0.0, 0.55]; // 0.05 from container 0's face: inside the near plane's reach
        s.objects.push(Object {
            position: [0.0, 0.0, -30.0],
            scale: [-1.0, 1.0, 1.0],
            ..Object::default()
        });
        let order = draw_order(&s, 1.0, true);
        assert_eq!(order.two_sided, 2);
        assert!(order.objects[..2].contains(&0));
        assert!(order.objects[..2].contains(&10));
        let plain = draw_order(&s, 1.0, false);
        assert_eq!(plain.two_sided, 11);
        assert_eq!(plain.objects, (0..11).collect::<Vec<_>>());
    }
}
