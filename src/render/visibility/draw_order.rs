//! Which objects are drawn, in what order, with which sides: work saved without changing a
//! pixel.
//!
//! An object whose unit cube (which bounds every shape) lies wholly outside the view (beyond
//! one plane of the frustum, near and far included) is left out.
//!
//! A box or a sphere is closed, so from outside only its front faces can be seen: its
//! back faces are culled (on lavapipe a hidden face drawn before the face in front of it is
//! shaded in full, and masked-off work is not skipped, so culling is the way to save it). A
//! container the eye is inside of, or so close to that the near plane cuts its front face
//! (then the far side shows, as in the reference), or mirrored (negative scale turns its
//! winding), is drawn two-sided, as the classic program draws every box; so is every plane
//! (seen from both sides, and it cannot hide itself). The culled ones go
//! front to back, so the depth test rejects what lies behind before it is shaded.

use glam::{DMat3, DMat4, DVec3, DVec4};

use super::View;
use crate::scene::Scene;

/// The objects in the order they are drawn: indices into `scene.objects`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DrawOrder {
    /// Every object drawn, the two-sided ones first, then the culled ones front to back.
    pub objects: Vec<usize>,
    /// How many of the first `objects` are drawn two-sided.
    pub two_sided: usize,
}

/// The work a pass may save.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Savings {
    /// Back faces of closed shapes seen from outside culled, those drawn front to back, and
    /// objects outside the view left out (no pixel changes). Off: every object two-sided,
    /// in file order (the classic way).
    pub cull_and_sort: bool,
    /// Objects outside the view left out (with `cull_and_sort`). Off where every object's
    /// pipeline must be drawn whatever is in view (the warmer).
    pub outside_view: bool,
}

impl Savings {
    /// Every saving.
    pub const ALL: Self = Self {
        cull_and_sort: true,
        outside_view: true,
    };
    /// None: every object two-sided, in file order.
    pub const NONE: Self = Self {
        cull_and_sort: false,
        outside_view: false,
    };
}

/// Whether `object`'s unit cube may reach into `view`: false only when all its corners lie
/// beyond one plane of the frustum (−w ≤ x, y ≤ w and 0 ≤ z ≤ w in clip space).
fn in_view(object: &crate::scene::Object, view: &View) -> bool {
    let m = view.clip_from_rel * DMat4::from_translation(-view.eye) * object.world_from_model_f64();
    let corners: Vec<DVec4> = (0..8)
        .map(|k| {
            let c = |bit: u32| if k & bit == 0 { -0.5 } else { 0.5 };
            m * DVec4::new(c(1), c(2), c(4), 1.0)
        })
        .collect();
    // Beyond a plane by more than the GPU's f32 rounding could move a corner.
    let beyond = |d: f64, c: &DVec4| d < -1.0e-5 * (c.x.abs() + c.y.abs() + c.z.abs() + c.w.abs());
    let planes: [fn(&DVec4) -> f64; 6] = [
        |c| c.w - c.x,
        |c| c.w + c.x,
        |c| c.w - c.y,
        |c| c.w + c.y,
        |c| c.z,
        |c| c.w - c.z,
    ];
    !planes
        .iter()
        .any(|plane| corners.iter().all(|c| beyond(plane(c), c)))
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

/// The draw order of a sanitized scene's objects in `view`, saving what `savings` allow.
#[must_use]
pub fn draw_order(scene: &Scene, view: &View, savings: Savings) -> DrawOrder {
    let n = scene.objects.len();
    if !savings.cull_and_sort {
        return DrawOrder {
            objects: (0..n).collect(),
            two_sided: n,
        };
    }
    let eye = view.eye;
    let reach = near_reach(scene, view.aspect);
    let (mut inside, mut outside): (Vec<usize>, Vec<usize>) = (0..n)
        .filter(|&i| !savings.outside_view || in_view(&scene.objects[i], view))
        .partition(|&i| two_sided(&scene.objects[i], eye, reach));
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

    fn view(s: &Scene, aspect: f64) -> View {
        View::new(s, aspect, DMat4::IDENTITY)
    }

    #[test]
    fn objects_wholly_outside_the_view_are_left_out_and_those_reaching_into_it_kept() {
        let mut s = Scene::classic();
        s.objects.truncate(1); // container 0 at the origin, in the middle of the view
        let at = |position: [f32; 3]| Object {
            position,
            ..Object::default()
        };
        // The eye at (0, 0, 3) looks down −Z; the classic view is 45° high, 4:3.
        s.objects.extend([
            at([0.0, 0.0, 6.0]),    // 1: behind the eye
            at([0.0, 0.0, -120.0]), // 2: beyond the far plane (100)
            at([30.0, 0.0, -5.0]),  // 3: far off to the right
            at([4.1, 0.0, -5.0]),   // 4: its near left edge inside the right edge (x = 4.14 there)
            at([0.0, 0.0, 3.2]),    // 5: the eye inside it
            at([0.0, -5.0, -5.0]),  // 6: below the bottom edge (y = -3.31), wholly
        ]);
        let whole = draw_order(&s, &view(&s, 4.0 / 3.0), Savings::ALL);
        let mut drawn = whole.objects.clone();
        drawn.sort_unstable();
        assert_eq!(drawn, [0, 4, 5]);
        assert_eq!(whole.two_sided, 1, "the box around the eye");
        let every = Savings {
            outside_view: false,
            ..Savings::ALL
        };
        assert_eq!(draw_order(&s, &view(&s, 4.0 / 3.0), every).objects.len(), 7);
        // A tile of the frame's left half: the box at the right edge is outside it.
        let left = DMat4::from_translation(glam::DVec3::new(1.0, 0.0, 0.0))
            * DMat4::from_scale(glam::DVec3::new(2.0, 1.0, 1.0));
        let half = draw_order(&s, &View::new(&s, 4.0 / 3.0, left), Savings::ALL);
        let mut drawn = half.objects;
        drawn.sort_unstable();
        assert_eq!(drawn, [0, 5]);
    }

    #[test]
    fn the_classic_view_culls_every_box_and_sorts_them_near_to_far() {
        let s = Scene::classic();
        let order = draw_order(&s, &view(&s, 4.0 / 3.0), Savings::ALL);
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
        let order = draw_order(&s, &view(&s, 1.0), Savings::ALL);
        assert_eq!(order.two_sided, 2);
        assert!(order.objects[..2].contains(&0));
        assert!(order.objects[..2].contains(&10));
        let plain = draw_order(&s, &view(&s, 1.0), Savings::NONE);
        assert_eq!(plain.two_sided, 11);
        assert_eq!(plain.objects, (0..11).collect::<Vec<_>>());
    }
}
