//! The scene's ray caster, in f64: its objects (boxes, planes, spheres: `shapes`) and light
//! cubes, and the first object a ray meets.
//!
//! The reference shades what these rays hit; the editor picks lights, places new ones and
//! dims helpers a container hides with the same test. It stands apart from both, so the
//! measuring stick (the reference) is not also the floor the editor stands on.

use glam::{DMat4, DVec3};

use crate::scene::{LIGHT_CUBE_SCALE, Scene, Shape};
pub use crate::shapes::cube::intersect as intersect_box;

/// What an object is.
#[derive(Clone, Copy, Debug)]
pub enum BoxKind {
    /// An object (a box, plane or sphere): shaded with the material.
    Container,
    /// A light's marker: a flat colour.
    LightCube(DVec3),
}

/// An object or light cube with its transforms.
#[derive(Clone, Copy, Debug)]
pub struct SceneBox {
    /// Its shape (a light cube's is the box).
    pub shape: Shape,
    /// Takes world points into the unit box's space.
    pub model_from_world: DMat4,
    /// Its inverse: takes model directions on the surface (tangents) to world ones.
    pub world_from_model: DMat4,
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
    /// A box's face, 0..6: axis · 2 + (1 if the face's normal is +axis); 0 for a plane or a
    /// sphere.
    pub face: usize,
}

/// The boxes of a scene in draw order (containers, then light cubes).
#[must_use]
pub fn scene_boxes(scene: &Scene) -> Vec<SceneBox> {
    let containers = scene
        .objects
        .iter()
        .map(|o| (o.shape, o.world_from_model_f64(), BoxKind::Container));
    let cubes = scene.light_cubes().into_iter().map(|(pos, color)| {
        let world_from_model = DMat4::from_scale_rotation_translation(
            DVec3::splat(f64::from(LIGHT_CUBE_SCALE)),
            glam::DQuat::IDENTITY,
            DVec3::from(pos.map(f64::from)),
        );
        (
            Shape::Box,
            world_from_model,
            BoxKind::LightCube(DVec3::from(color.map(f64::from))),
        )
    });
    containers
        .chain(cubes)
        .map(|(shape, world_from_model, kind)| {
            let model_from_world = world_from_model.inverse();
            SceneBox {
                shape,
                model_from_world,
                world_from_model,
                normal_from_model: model_from_world.transpose(),
                kind,
            }
        })
        .collect()
}

/// Where a world-space ray from `origin` along `dir` first meets an object's surface from
/// outside: the distance (in units of `dir`) and the surface's unit normal in world space,
/// turned towards the ray's origin (placing lights in the editor).
#[must_use]
pub fn first_container_surface(scene: &Scene, origin: DVec3, dir: DVec3) -> Option<(f64, DVec3)> {
    scene
        .objects
        .iter()
        .filter_map(|o| {
            let model_from_world = o.world_from_model_f64().inverse();
            let mo = model_from_world.transform_point3(origin);
            let md = model_from_world.transform_vector3(dir);
            crate::shapes::intersect(&o.shape, mo, md, 0.0, true).map(|(t, face)| {
                let (normal, _) = crate::shapes::surface(&o.shape, face, mo + md * t);
                let n = model_from_world
                    .transpose()
                    .transform_vector3(normal)
                    .normalize_or_zero();
                // A plane seen from below: the side the ray comes from.
                (t, if n.dot(dir) > 0.0 { -n } else { n })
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
    model_from_world: Vec<(Shape, DMat4)>,
}

impl Containers {
    /// The containers of `scene`.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        Self {
            model_from_world: scene
                .objects
                .iter()
                .map(|o| (o.shape, o.world_from_model_f64().inverse()))
                .collect(),
        }
    }

    /// [`first_container_hit`] of these containers.
    #[must_use]
    pub fn first_hit(&self, origin: DVec3, dir: DVec3) -> Option<(f64, usize)> {
        self.model_from_world
            .iter()
            .enumerate()
            .filter_map(|(i, (shape, m))| {
                let mo = m.transform_point3(origin);
                let md = m.transform_vector3(dir);
                crate::shapes::intersect(shape, mo, md, 0.0, true).map(|(t, _)| (t, i))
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
