//! The scene's ray caster, in f64: the containers and light cubes as boxes, the slab test
//! of a box, and the first container a ray meets.
//!
//! The reference shades what these rays hit; the editor picks lights, places new ones and
//! dims helpers a container hides with the same test. It stands apart from both, so the
//! measuring stick (the reference) is not also the floor the editor stands on.

use glam::{DMat4, DVec3};

use crate::scene::{LIGHT_CUBE_SCALE, Scene};

/// What a box is.
#[derive(Clone, Copy, Debug)]
pub enum BoxKind {
    /// A container: shaded with the material.
    Container,
    /// A light's marker: a flat colour.
    LightCube(DVec3),
}

/// A box with its transforms.
#[derive(Clone, Copy, Debug)]
pub struct SceneBox {
    /// Takes world points into the unit box's space.
    pub model_from_world: DMat4,
    /// (model_from_world)ᵀ: takes model normals to world normals.
    pub normal_from_model: DMat4,
    /// What it is.
    pub kind: BoxKind,
}

/// A ray's nearest visible surface.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// The ray parameter.
    pub t: f64,
    /// Which box of [`scene_boxes`].
    pub box_index: usize,
    /// 0..6: axis · 2 + (1 if the face's normal is +axis).
    pub face: usize,
}

/// The boxes of a scene in draw order (containers, then light cubes).
#[must_use]
pub fn scene_boxes(scene: &Scene) -> Vec<SceneBox> {
    let containers = scene
        .objects
        .iter()
        .map(|o| (o.world_from_model_f64(), BoxKind::Container));
    let cubes = scene.light_cubes().into_iter().map(|(pos, color)| {
        let world_from_model = DMat4::from_scale_rotation_translation(
            DVec3::splat(f64::from(LIGHT_CUBE_SCALE)),
            glam::DQuat::IDENTITY,
            DVec3::from(pos.map(f64::from)),
        );
        (
            world_from_model,
            BoxKind::LightCube(DVec3::from(color.map(f64::from))),
        )
    });
    containers
        .chain(cubes)
        .map(|(world_from_model, kind)| {
            let model_from_world = world_from_model.inverse();
            SceneBox {
                model_from_world,
                normal_from_model: model_from_world.transpose(),
                kind,
            }
        })
        .collect()
}

/// Slab test of the unit box ±0.5 in model space; returns the visible (t, face) at t >= near.
/// A `culled` box is only seen through its front faces (where the ray enters it).
#[must_use]
pub fn intersect_box(o: DVec3, d: DVec3, near: f64, culled: bool) -> Option<(f64, usize)> {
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

/// Where a world-space ray from `origin` along `dir` first meets a container's face facing
/// it: the distance (in units of `dir`) and the face's unit normal in world space (placing
/// lights in the editor).
#[must_use]
pub fn first_container_surface(scene: &Scene, origin: DVec3, dir: DVec3) -> Option<(f64, DVec3)> {
    scene
        .objects
        .iter()
        .filter_map(|o| {
            let model_from_world = o.world_from_model_f64().inverse();
            let mo = model_from_world.transform_point3(origin);
            let md = model_from_world.transform_vector3(dir);
            intersect_box(mo, md, 0.0, true).map(|(t, face)| {
                let n = model_from_world
                    .transpose()
                    .transform_vector3(crate::cube::face_normal(face));
                (t, n.normalize_or_zero())
            })
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// The nearest container a world-space ray from `origin` along `dir` meets: its distance
/// (in units of `dir`) and index (picking and placing lights in the editor).
#[must_use]
pub fn first_container_hit(scene: &Scene, origin: DVec3, dir: DVec3) -> Option<(f64, usize)> {
    Containers::of(scene).first_hit(origin, dir)
}

/// A scene's containers made ready for many rays (each box's inverse transform once): the
/// editor's helpers ask hundreds of rays a frame whether a container hides a point.
#[derive(Clone, Debug)]
pub struct Containers {
    model_from_world: Vec<DMat4>,
}

impl Containers {
    /// The containers of `scene`.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        Self {
            model_from_world: scene
                .objects
                .iter()
                .map(|o| o.world_from_model_f64().inverse())
                .collect(),
        }
    }

    /// [`first_container_hit`] of these containers.
    #[must_use]
    pub fn first_hit(&self, origin: DVec3, dir: DVec3) -> Option<(f64, usize)> {
        self.model_from_world
            .iter()
            .enumerate()
            .filter_map(|(i, m)| {
                let mo = m.transform_point3(origin);
                let md = m.transform_vector3(dir);
                intersect_box(mo, md, 0.0, true).map(|(t, _)| (t, i))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// Whether a container stands between `eye` and `p` (short of it by `margin` units).
    #[must_use]
    pub fn hides(&self, eye: DVec3, p: DVec3, margin: f64) -> bool {
        let to = p - eye;
        let distance = to.length();
        to.try_normalize().is_some_and(|d| {
            self.first_hit(eye, d)
                .is_some_and(|(t, _)| t + margin < distance)
        })
    }
}
