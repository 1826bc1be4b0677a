//! The stability table: stiff and extreme scenes that must still give finite pixels.
//!
//! Each case is the classic scene pushed to one edge of its ranges (or, for the cases marked
//! invalid, past them: states an editor can pass through while dragging, which validation
//! would reject in a file). The reference, the GPU renderer and the precision report all run
//! this same table, so a new hazard is added once, here.

use super::{Attenuation, Object, PointLight, Scene, Shape, SpotLight};

/// One row of the stability table.
#[derive(Clone, Debug)]
pub struct ExtremeCase {
    /// Short identifier (used for output file names).
    pub name: &'static str,
    /// What is extreme about it.
    pub what: &'static str,
    /// Whether the scene passes validation (false: only the guards stand between it and NaN).
    pub valid: bool,
    /// The scene.
    pub scene: Scene,
}

fn base() -> Scene {
    let mut s = Scene::classic();
    s.render.msaa = 1;
    s
}

fn with_points(f: impl Fn(&mut PointLight)) -> Scene {
    let mut s = base();
    s.point_lights.iter_mut().for_each(f);
    s
}

fn with_spot(f: impl Fn(&mut SpotLight)) -> Scene {
    let mut s = base();
    s.spot_lights.iter_mut().for_each(f);
    s
}

/// Every case of the table.
#[must_use]
#[expect(
    clippy::too_many_lines,
    reason = "a table of cases reads best as one list"
)]
pub fn extreme_cases() -> Vec<ExtremeCase> {
    let case = |name, what, valid, scene| ExtremeCase {
        name,
        what,
        valid,
        scene,
    };
    let shift = 1.0e6_f32;
    let mut far_away = base();
    far_away.camera.position = [shift, shift, shift + 3.0];
    for o in &mut far_away.objects {
        o.position = [
            o.position[0] + shift,
            o.position[1] + shift,
            o.position[2] + shift,
        ];
    }
    for p in &mut far_away.point_lights {
        p.position = [
            p.position[0] + shift,
            p.position[1] + shift,
            p.position[2] + shift,
        ];
    }
    let mut distant_light = base();
    distant_light.point_lights[0].position = [1.0e6, 1.0e6, 1.0e6];
    distant_light.point_lights[0].attenuation = Attenuation::new(1.0, 0.0, 0.0);
    let mut corner = base();
    corner.camera.position = [0.5, 0.5, 0.5];
    corner.camera.yaw_deg = -135.0;
    corner.camera.pitch_deg = -35.0;
    let mut crowd = base();
    crowd.objects = (0..1000)
        .map(|i| {
            let (x, y, z) = ((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32);
            Object {
                position: [x * 1.6 - 7.2, y * 1.6 - 7.2, -z * 1.6 - 2.0],
                rotation_deg: (i * 37 % 360) as f32,
                ..Object::default()
            }
        })
        .collect();
    let mut no_dir = base();
    if let Some(d) = &mut no_dir.directional_light {
        d.direction = [0.0; 3];
    }
    let mut zero_shininess = base();
    zero_shininess.materials[0].shininess = 0.0;
    let mut shininess_1 = base();
    shininess_1.materials[0].shininess = 1.0;
    let mut shininess_4096 = base();
    shininess_4096.materials[0].shininess = 4096.0;
    let mut bright = with_points(|p| p.colors = super::LightColors::grey(1.0e4, 1.0e4, 1.0e4));
    if let Some(d) = &mut bright.directional_light {
        d.colors = super::LightColors::grey(1.0e4, 1.0e4, 1.0e4);
    }
    let mut light_in_box = base();
    light_in_box.point_lights[0].position = [0.0, 0.0, 0.0];
    let mut light_on_face = base();
    light_on_face.point_lights[0].position = [0.0, 0.0, 0.5];
    let mut depth_range = base();
    depth_range.camera.near = 1.0e-6;
    depth_range.camera.far = 1.0e7;
    let mut light_at_eye = base();
    light_at_eye.point_lights[0].position = light_at_eye.camera.position;
    vec![
        case(
            "attenuation_tiny",
            "Kc = Kl = Kq = 1e-20: F_att at its 1e6 cap everywhere",
            true,
            with_points(|p| p.attenuation = Attenuation::new(1.0e-20, 1.0e-20, 1.0e-20)),
        ),
        case(
            "quadratic_huge",
            "Kq = 1e6: the lights vanish within a millimetre",
            true,
            with_points(|p| p.attenuation.quadratic = 1.0e6),
        ),
        case(
            "light_inside_box",
            "a point light at the centre of container 0",
            true,
            light_in_box,
        ),
        case(
            "light_on_face",
            "a point light exactly on container 0's front face (d = 0 there)",
            true,
            light_on_face,
        ),
        case(
            "inner_equals_outer",
            "spot inner = outer = 15°: a hard edge, no division",
            true,
            with_spot(|s| {
                s.inner_cutoff_deg = 15.0;
                s.outer_cutoff_deg = 15.0;
            }),
        ),
        case(
            "outer_89_9",
            "spot inner 80°, outer 89.9°: a cone almost a half-space",
            true,
            with_spot(|s| {
                s.inner_cutoff_deg = 80.0;
                s.outer_cutoff_deg = 89.9;
            }),
        ),
        case(
            "shininess_1",
            "shininess 1: the broadest highlight",
            true,
            shininess_1,
        ),
        case(
            "shininess_4096",
            "shininess 4096: a pinpoint highlight",
            true,
            shininess_4096,
        ),
        case(
            "intensity_1e4",
            "every light's colours 1e4: saturated, never infinite",
            true,
            bright,
        ),
        case(
            "far_from_origin",
            "camera, containers and lights all shifted 1e6 units from the origin",
            true,
            far_away,
        ),
        case(
            "distant_light",
            "an unattenuated point light 1e6 units away",
            true,
            distant_light,
        ),
        case(
            "camera_at_box_corner",
            "the eye exactly on container 0's corner, looking into it",
            true,
            corner,
        ),
        case(
            "thousand_containers",
            "1000 containers in a 10×10×10 grid",
            true,
            crowd,
        ),
        case(
            "eye_inside_sphere",
            "a sphere of diameter 4 around the eye: its inside seen, normals pointing away",
            true,
            eye_inside_sphere(),
        ),
        case(
            "plane_edge_on_flat_sphere",
            "a plane edge-on at the eye's height and a sphere squashed to a disc (X scale 1e-3)",
            true,
            plane_and_disc(),
        ),
        case(
            "depth_range_1e13",
            "near 1e-6, far 1e7: a depth range of 13 decades, no surfaces fighting",
            true,
            depth_range,
        ),
        case(
            "light_at_eye",
            "a point light at the eye: from inside its cube the scene shows",
            true,
            light_at_eye,
        ),
        case(
            "inner_above_outer",
            "spot inner 20° > outer 10° (invalid): no inverted edge",
            false,
            with_spot(|s| {
                s.inner_cutoff_deg = 20.0;
                s.outer_cutoff_deg = 10.0;
            }),
        ),
        case(
            "attenuation_zero",
            "Kc = Kl = Kq = 0 (invalid): the guard caps F_att",
            false,
            with_points(|p| p.attenuation = Attenuation::new(0.0, 0.0, 0.0)),
        ),
        case(
            "shininess_0",
            "shininess 0 (invalid): pow(0, 0) never runs",
            false,
            zero_shininess,
        ),
        case(
            "normal_map_strength_16",
            "the plane-and-disc scene normal-mapped at strength 16 (invalid above 4): tangents \
             squashed and at the sphere's poles, tilted normals near the surface",
            false,
            normal_mapped(plane_and_disc()),
        ),
        case(
            "zero_directions",
            "a zero sun direction and a zero spot direction (invalid): fallbacks",
            false,
            {
                let mut s = no_dir;
                s.spot_lights[0].attach_to_camera = false;
                s.spot_lights[0].position = [0.0, 1.5, 1.0];
                s.spot_lights[0].direction = [0.0; 3];
                s
            },
        ),
    ]
}

/// The classic scene with a sphere (diameter 4) around its eye.
fn eye_inside_sphere() -> Scene {
    let mut s = base();
    s.objects.push(Object {
        shape: Shape::SPHERE,
        position: s.camera.position,
        scale: [4.0; 3],
        ..Object::default()
    });
    s
}

/// The classic scene with a floor-sized plane through the eye's height, seen exactly
/// edge-on, and a sphere flattened to a disc in front of the containers (a thousandth of its
/// width thick: at a millionth its two halves lie closer than the depth buffer resolves, and
/// drawn two-sided, as the classic program would, they fight). Its poles lie on its rim: a
/// pole seen face-on is where the GPU's facets and the true sphere's mapping part most (the
/// texture pinches there; 88 steps in a few pixels of a disc facing the eye).
fn plane_and_disc() -> Scene {
    let mut s = base();
    let [x, y, z] = s.camera.position;
    s.objects.push(Object {
        shape: Shape::Plane { tiling: [8.0, 8.0] },
        position: [x, y, z - 10.0],
        rotation_axis: [0.0, 1.0, 0.0],
        scale: [20.0, 1.0, 20.0],
        ..Object::default()
    });
    s.objects.push(Object {
        shape: Shape::SPHERE,
        position: [0.6, 0.4, 1.2],
        rotation_axis: [0.0, 1.0, 0.0],
        rotation_deg: 60.0,
        scale: [1.0e-3, 1.0, 1.0],
        ..Object::default()
    });
    s
}

/// `s` with every object's material the brick wall's normal map at the renderers' largest
/// strength (DirectX, so the green's sign flips too).
fn normal_mapped(mut s: Scene) -> Scene {
    for m in &mut s.materials {
        m.normal_map = super::Map::Builtin(super::BuiltinTexture::BrickNormal);
        m.normal_strength = super::NORMAL_STRENGTH.clamp.1;
        m.normal_convention = super::NormalConvention::DirectX;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::validate::validate;

    #[test]
    fn validity_flags_are_true() {
        for c in extreme_cases() {
            let problems = validate(&c.scene);
            assert_eq!(problems.is_empty(), c.valid, "{}: {problems:?}", c.name);
        }
    }
}
