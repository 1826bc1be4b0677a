//! Light culling by reach: for each container, the lights that can light it.
//!
//! On lavapipe a fragment pays for every light its loop visits, work masked off inside a
//! branch is not skipped, and a loop whose count or indices are not constants costs a third
//! more than the unrolled one (measured), so the way to evaluate fewer lights is to give each
//! draw fewer: each container gets the list of point lights and spotlights that can reach it,
//! containers with the same list are drawn together ([`group`]) by a shader specialised for
//! exactly that many lights, whose uniform block holds exactly those lights.
//!
//! A light is left out of a container when its largest possible contribution anywhere on the
//! container's bounding sphere stays below the threshold: (ambient + diffuse) × the brightest
//! diffuse texel + specular × the brightest specular texel (N·L, the specular factor and the
//! spot factor are at most 1), times F_att at the sphere's nearest point. A spotlight is also
//! left out where the sphere lies wholly outside its outer cone, which loses nothing at all.
//! The f64 reference never culls; tests hold culled frames to unculled ones.

use glam::DVec3;

use crate::attenuation::f_att;
use crate::lights::Lights;
use crate::scene::{MeshKind, Scene};

/// The lights that can reach one container: indices into the scene's enabled point lights
/// and spotlights (as [`Lights::prepare`] lists them).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct LightList {
    /// Point lights.
    pub points: Vec<u32>,
    /// Spotlights.
    pub spots: Vec<u32>,
}

/// One draw: a run of object instances of one mesh and one material that share their
/// sidedness and their lights, so one specialised shader with exactly those lights (constant
/// counts, constant indices: the loops lavapipe runs fastest) and that material's maps draws
/// them all.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DrawGroup {
    /// Drawn with both faces (see `draw_order`).
    pub two_sided: bool,
    /// The mesh its instances are drawn with.
    pub mesh: MeshKind,
    /// Their material: an index into the scene's materials.
    pub material: usize,
    /// Its lights.
    pub lights: LightList,
    /// Its first instance.
    pub first: u32,
    /// How many instances.
    pub count: u32,
}

/// The objects regrouped into draws: the objects in instance order, and the draws.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Grouped {
    /// Indices into `scene.objects`, in instance order.
    pub objects: Vec<usize>,
    /// The draws, in the order they are made (each group where its nearest member was in the
    /// draw order, so near objects still come first).
    pub groups: Vec<DrawGroup>,
}

/// Groups `order`'s objects of `scene` by sidedness, mesh, material (`materials`, one per
/// object of the scene) and light list (`lists`, one per entry of `order.objects`).
#[must_use]
pub fn group(
    scene: &Scene,
    order: &crate::render::visibility::draw_order::DrawOrder,
    materials: &[usize],
    lists: &[LightList],
) -> Grouped {
    type Key<'a> = (bool, MeshKind, usize, &'a LightList);
    let mut index: std::collections::HashMap<Key<'_>, usize> = std::collections::HashMap::new();
    let mut members: Vec<(Key<'_>, Vec<usize>)> = Vec::new();
    for (k, (&object, list)) in order.objects.iter().zip(lists).enumerate() {
        let key = (
            k < order.two_sided,
            scene.objects[object].shape.mesh(),
            materials.get(object).copied().unwrap_or(0),
            list,
        );
        let g = *index.entry(key).or_insert_with(|| {
            members.push((key, Vec::new()));
            members.len() - 1
        });
        members[g].1.push(object);
    }
    let mut out = Grouped::default();
    for ((two_sided, mesh, material, list), objects) in members {
        out.groups.push(DrawGroup {
            two_sided,
            mesh,
            material,
            lights: list.clone(),
            first: out.objects.len() as u32,
            count: objects.len() as u32,
        });
        out.objects.extend(objects);
    }
    out
}

/// The brightest texels the maps can give, in the shading's units (linear in gamma-correct
/// output): what a light's colour is multiplied by at most.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaxTexels {
    /// The diffuse map's brightest channel.
    pub diffuse: f64,
    /// The specular map's brightest channel.
    pub specular: f64,
}

/// Slack for the GPU's f32 positions: distances are shortened and the cone widened by this
/// much (relative), so rounding never culls a light that reaches.
const F32_SLACK: f64 = 1.0e-4;

fn max_channel(c: DVec3) -> f64 {
    c.x.max(c.y).max(c.z).max(0.0)
}

/// The largest a light with these colours can give before F_att (N·L, the specular factor
/// and the spot factor are at most 1): its colours times the brightest texels.
fn brightest(ambient: DVec3, diffuse: DVec3, specular: DVec3, texels: MaxTexels) -> f64 {
    (max_channel(ambient) + max_channel(diffuse)) * texels.diffuse
        + max_channel(specular) * texels.specular
}

/// Whether a sphere (centre `c`, radius `r`) lies wholly outside the cone from `apex` along
/// unit `axis` with cosine `cos_outer`: then the spotlight gives it exactly nothing.
fn outside_cone(c: DVec3, r: f64, apex: DVec3, axis: DVec3, cos_outer: f64) -> bool {
    let v = c - apex;
    let along = v.dot(axis);
    let across = (v - axis * along).length();
    let cos = cos_outer.clamp(-1.0, 1.0);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    // The distance from the sphere's centre to the cone's surface (conservative behind the
    // apex), against the radius with some slack.
    across * cos - along * sin > r * (1.0 + F32_SLACK) + v.length() * F32_SLACK
}

/// The light lists of a sanitized scene's containers in draw `order`, each object's maps'
/// brightest texels `texels[materials[object]]`. Per container, the
/// lights are left out faintest first while the sum of what the left-out ones can give there
/// stays within `threshold` (in the shading's units): so the culled frame differs from the
/// unculled one by at most that much anywhere, however many faint lights add up. A spotlight
/// whose cone misses the container is always left out (it gives exactly nothing). With
/// `threshold` 0 only that.
#[must_use]
pub fn light_lists(
    scene: &Scene,
    lights: &Lights,
    order: &[usize],
    (materials, texels): (&[usize], &[MaxTexels]),
    threshold: f64,
) -> Vec<LightList> {
    let white = [MaxTexels {
        diffuse: 1.0,
        specular: 1.0,
    }];
    let texels = if texels.is_empty() {
        &white[..]
    } else {
        texels
    };
    // Per material, each light's largest contribution before F_att.
    let point_brightest: Vec<Vec<f64>> = texels
        .iter()
        .map(|&t| {
            let b = |l: &crate::lights::PointLight| brightest(l.ambient, l.diffuse, l.specular, t);
            lights.points.iter().map(b).collect()
        })
        .collect();
    let spot_brightest: Vec<Vec<f64>> = texels
        .iter()
        .map(|&t| {
            let b = |l: &crate::lights::SpotLight| brightest(l.ambient, l.diffuse, l.specular, t);
            lights.spots.iter().map(b).collect()
        })
        .collect();
    let mut out = Vec::with_capacity(order.len());
    // (bound, is a spot, index) of the lights that reach the container at all.
    let mut candidates: Vec<(f64, bool, u32)> = Vec::new();
    for &i in order {
        let o = &scene.objects[i];
        let m = materials.get(i).copied().unwrap_or(0).min(texels.len() - 1);
        let (point_brightest, spot_brightest) = (&point_brightest[m], &spot_brightest[m]);
        let centre = DVec3::from(o.position.map(f64::from));
        let radius = 0.5 * DVec3::from(o.scale.map(f64::from)).length();
        let near = |p: DVec3| ((p - centre).length() - radius).max(0.0) * (1.0 - F32_SLACK);
        candidates.clear();
        for (k, l) in lights.points.iter().enumerate() {
            let a = l.attenuation;
            let bound = point_brightest[k] * f_att(a.x, a.y, a.z, near(l.position));
            candidates.push((bound, false, k as u32));
        }
        for (k, l) in lights.spots.iter().enumerate() {
            if !outside_cone(centre, radius, l.position, l.direction, l.cos_outer) {
                let a = l.attenuation;
                let bound = spot_brightest[k] * f_att(a.x, a.y, a.z, near(l.position));
                candidates.push((bound, true, k as u32));
            }
        }
        // Leave out the faintest while their sum fits the budget.
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut spent = 0.0;
        let mut list = LightList::default();
        for &(bound, spot, k) in &candidates {
            if spent + bound <= threshold {
                spent += bound;
            } else if spot {
                list.spots.push(k);
            } else {
                list.points.push(k);
            }
        }
        list.points.sort_unstable();
        list.spots.sort_unstable();
        out.push(list);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Object;

    const WHITE: MaxTexels = MaxTexels {
        diffuse: 1.0,
        specular: 1.0,
    };
    /// Every object of the first material, whose maps are white at most.
    const ONE: (&[usize], &[MaxTexels]) = (&[], &[WHITE]);

    #[test]
    fn the_classic_scene_keeps_every_point_light_and_cones_the_flashlight() {
        let mut s = Scene::classic();
        s.objects.push(Object {
            position: [10.0, 0.0, 0.0],
            ..Object::default()
        });
        let lights = Lights::prepare(&s);
        let order: Vec<usize> = (0..s.objects.len()).collect();
        let lists = light_lists(&s, &lights, &order, ONE, 0.5 / 255.0);
        for (i, l) in lists.iter().enumerate() {
            assert_eq!(
                l.points,
                [0, 1, 2, 3],
                "container {i} keeps the four point lights"
            );
        }
        // The flashlight looks down -Z from (0, 0, 3) with a 15° outer cone: containers 2, 6
        // and 7 (2.5 units ahead, 2.2 or more off the axis) and one 10 units to the side lie
        // wholly outside it.
        let lit: Vec<usize> = lists.iter().map(|l| l.spots.len()).collect();
        assert_eq!(lit, [1, 1, 0, 1, 1, 1, 0, 0, 1, 1, 0]);
        // Two draws: the containers the flashlight reaches, and the others.
        let order = crate::render::visibility::draw_order::DrawOrder {
            objects: order,
            two_sided: 0,
        };
        let grouped = group(&s, &order, &[], &lists);
        assert_eq!(grouped.groups.len(), 2);
        assert_eq!(grouped.groups[0].count, 7);
        assert_eq!(grouped.objects[7..], [2, 6, 7, 10]);
    }

    #[test]
    fn each_object_is_culled_by_its_own_materials_brightest_texels_and_drawn_with_it() {
        let mut s = Scene::classic();
        s.spot_lights.clear();
        s.directional_light = None;
        s.objects.truncate(2);
        s.objects[1].material = "dark".into();
        let lights = Lights::prepare(&s);
        let dim = MaxTexels {
            diffuse: 1.0e-4,
            specular: 0.0,
        };
        let materials = [0, 1];
        let lists = light_lists(
            &s,
            &lights,
            &[0, 1],
            (&materials, &[WHITE, dim]),
            0.5 / 255.0,
        );
        assert_eq!(
            lists[0].points.len(),
            4,
            "a bright material keeps its lights"
        );
        assert!(
            lists[1].points.is_empty(),
            "no light shows on a near-black one"
        );
        // The same lights, two materials: two draws, each of one material.
        let same = vec![lists[0].clone(); 2];
        let order = crate::render::visibility::draw_order::DrawOrder {
            objects: vec![0, 1],
            two_sided: 0,
        };
        let grouped = group(&s, &order, &materials, &same);
        let drawn: Vec<usize> = grouped.groups.iter().map(|g| g.material).collect();
        assert_eq!(drawn, [0, 1]);
    }

    #[test]
    fn a_short_light_reaches_only_nearby_containers() {
        let mut s = Scene::classic();
        s.spot_lights.clear();
        s.objects = vec![
            Object {
                position: [0.0, 0.0, 0.0],
                ..Object::default()
            },
            Object {
                position: [60.0, 0.0, 0.0],
                ..Object::default()
            },
        ];
        for p in &mut s.point_lights {
            p.position = [1.5, 0.0, 0.0];
            p.attenuation = crate::scene::Attenuation::new(1.0, 0.7, 1.8); // Ogre range 7
        }
        let lights = Lights::prepare(&s);
        let lists = light_lists(&s, &lights, &[0, 1], ONE, 0.5 / 255.0);
        assert_eq!(lists[0].points.len(), 4);
        assert!(lists[1].points.is_empty());
        // Culling off keeps them all.
        let all = light_lists(&s, &lights, &[0, 1], ONE, 0.0);
        assert_eq!(all[1].points.len(), 4);
    }

    #[test]
    fn many_faint_lights_are_kept_once_their_sum_would_show() {
        // One container and 100 identical faint lights: each alone below the threshold, but
        // only as many are left out as fit the budget together.
        let mut s = Scene::classic();
        s.spot_lights.clear();
        s.objects.truncate(1);
        s.point_lights = (0..100)
            .map(|_| crate::scene::PointLight {
                position: [0.0, 0.0, 20.0],
                ..crate::scene::PointLight::default()
            })
            .collect();
        let lights = Lights::prepare(&s);
        let one = brightest(
            lights.points[0].ambient,
            lights.points[0].diffuse,
            lights.points[0].specular,
            WHITE,
        ) * f_att(1.0, 0.09, 0.032, 19.5);
        let threshold = 10.5 * one;
        let lists = light_lists(&s, &lights, &[0], ONE, threshold);
        assert_eq!(
            lists[0].points.len(),
            90,
            "ten left out, one more would exceed"
        );
    }

    #[test]
    fn the_cone_test_is_exact_at_the_edge() {
        let apex = DVec3::ZERO;
        let axis = DVec3::NEG_Z;
        let cos = 15.0_f64.to_radians().cos();
        // A unit sphere 10 ahead, 3 to the side: the cone's radius there is 2.68 and the
        // sphere's near edge at 2.0 is inside it; 5 to the side it is not.
        assert!(!outside_cone(
            DVec3::new(3.0, 0.0, -10.0),
            1.0,
            apex,
            axis,
            cos
        ));
        assert!(outside_cone(
            DVec3::new(5.0, 0.0, -10.0),
            1.0,
            apex,
            axis,
            cos
        ));
        // Behind the apex.
        assert!(outside_cone(
            DVec3::new(0.0, 0.0, 10.0),
            1.0,
            apex,
            axis,
            cos
        ));
        // Around the apex.
        assert!(!outside_cone(
            DVec3::new(0.0, 0.0, 0.5),
            1.0,
            apex,
            axis,
            cos
        ));
    }
}
