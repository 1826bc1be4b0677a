//! The light list's operations: add, duplicate, remove, solo, all on, move to the view.
//!
//! Each takes the scene and the selection and changes both the way a user expects: a new
//! light is selected, a removed light's neighbour takes its place, a copy gets a name of its
//! own. Remove, duplicate and solo act on every selected light. New lights are placed where
//! the view looks ([`placement`], with the scene's ray caster). Plain data in, plain data
//! out: the action layer records each call as one undo step.

use glam::DVec3;

use super::selection::{LightId, Selection};
use crate::scene::{
    Camera, DirectionalLight, MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS, PointLight, Scene, SpotLight,
};

/// How far ahead of the eye a new point light goes when nothing nearer is in view.
pub const NEW_LIGHT_DISTANCE: f64 = 2.0;

/// Where new lights go in `view`: (a point light's position, a spotlight's position, the
/// spotlight's direction), so that they light what the view looks at without hiding it.
/// The point light goes over the surface under the view's centre (the scene's ray caster),
/// lifted off it along its normal by [`LIFT`] of the distance to it and moved [`ASIDE`] of it
/// up and to the right on screen (so its cube does not cover the centre of the view and the
/// surface shows its fall-off, not a flood of light), never nearer the eye than a tenth of
/// that distance; the spotlight as far off the surface, a fifth of the distance up and to
/// the left, aimed at the surface. With no surface in view the point is
/// [`NEW_LIGHT_DISTANCE`] ahead.
#[must_use]
pub fn placement(scene: &Scene, view: &Camera) -> ([f32; 3], [f32; 3], [f32; 3]) {
    let b = view.basis_f64();
    let hit = crate::raycast::first_container_surface(scene, b.eye, b.front)
        .filter(|(t, n)| t.is_finite() && *t > 0.0 && n.is_finite());
    let (t, surface, normal) = hit.map_or(
        (
            NEW_LIGHT_DISTANCE,
            b.eye + b.front * NEW_LIGHT_DISTANCE,
            -b.front,
        ),
        |(t, n)| (t, b.eye + b.front * t, n),
    );
    let (lift, aside) = if hit.is_some() {
        (LIFT * t, ASIDE * t)
    } else {
        (0.0, 0.0)
    };
    let mut point = surface + normal * lift + (b.right + b.up) * aside;
    let nearest = 0.1 * t;
    if (point - b.eye).dot(b.front) < nearest {
        point = b.eye + b.front * nearest;
    }
    // The spotlight on the other side, above and to the left: the two cubes never meet.
    let spot = surface + normal * lift + (b.up - b.right) * (0.2 * t);
    let aim = (surface - spot).try_normalize().unwrap_or(b.front);
    let f = |v: DVec3| v.as_vec3().to_array();
    (f(point), f(spot), f(aim))
}

/// How far off the surface a new light goes, as a share of the distance to it.
pub const LIFT: f64 = 0.15;
/// How far up and to the right of the view's centre a new light goes, as a share of the
/// distance to the surface there.
pub const ASIDE: f64 = 0.15;

/// How far beside the original a duplicate goes, as a share of the original's distance from
/// the eye (at least [`DUPLICATE_MIN_OFFSET`] units): far enough that both can be seen.
pub const DUPLICATE_OFFSET: f64 = 0.12;
/// The smallest offset of a duplicate (world units).
pub const DUPLICATE_MIN_OFFSET: f64 = 0.3;

/// Where a copy of a light at `position` goes in `view`: to its right on screen.
fn beside(position: [f32; 3], view: &Camera) -> [f32; 3] {
    let b = view.basis_f64();
    let p = DVec3::from(position.map(f64::from));
    let depth = (p - b.eye).dot(b.front).abs();
    let offset = (DUPLICATE_OFFSET * depth).max(DUPLICATE_MIN_OFFSET);
    (p + b.right * offset).as_vec3().to_array()
}

/// Adds a point light where `view` looks and selects it (nothing when the scene is full).
pub fn add_point_light(scene: &mut Scene, selection: &mut Selection, view: &Camera) {
    if scene.point_lights.len() >= MAX_POINT_LIGHTS {
        return;
    }
    let (position, ..) = placement(scene, view);
    scene.point_lights.push(PointLight {
        name: unique_name(scene, "Point light"),
        position,
        ..PointLight::default()
    });
    *selection = Selection::one(LightId::Point(scene.point_lights.len() - 1));
}

/// Adds a spotlight aimed where `view` looks and selects it (nothing when the scene is full).
pub fn add_spot_light(scene: &mut Scene, selection: &mut Selection, view: &Camera) {
    if scene.spot_lights.len() >= MAX_SPOT_LIGHTS {
        return;
    }
    let (_, position, direction) = placement(scene, view);
    scene.spot_lights.push(SpotLight {
        name: unique_name(scene, "Spotlight"),
        position,
        direction,
        ..SpotLight::default()
    });
    *selection = Selection::one(LightId::Spot(scene.spot_lights.len() - 1));
}

/// Gives the scene the default sun (if it has none) and selects it.
pub fn add_sun(scene: &mut Scene, selection: &mut Selection) {
    scene
        .directional_light
        .get_or_insert_with(DirectionalLight::default);
    *selection = Selection::one(LightId::Sun);
}

/// Puts the active light at the eye, facing along the view (the sun: shining along it).
pub fn move_to_view(scene: &mut Scene, selection: &Selection, view: &Camera) {
    let b = view.basis_f64();
    let (eye, front) = (b.eye.as_vec3().to_array(), b.front.as_vec3().to_array());
    match selection.active() {
        Some(LightId::Point(i)) => {
            if let Some(l) = scene.point_lights.get_mut(i) {
                l.position = eye;
            }
        }
        Some(LightId::Spot(i)) => {
            if let Some(l) = scene.spot_lights.get_mut(i) {
                l.position = eye;
                l.direction = front;
            }
        }
        Some(LightId::Sun) => {
            if let Some(sun) = &mut scene.directional_light {
                sun.direction = front;
            }
        }
        None => {}
    }
}

/// `base` followed by the first number that makes a name no light has ("Point light 4").
fn unique_name(scene: &Scene, base: &str) -> String {
    // There are at most MAX_POINT_LIGHTS + MAX_SPOT_LIGHTS names, so one of these is free.
    (0..=MAX_POINT_LIGHTS + MAX_SPOT_LIGHTS)
        .map(|i| format!("{base} {i}"))
        .find(|n| !name_taken(scene, n))
        .unwrap_or_else(|| base.to_owned())
}

fn name_taken(scene: &Scene, name: &str) -> bool {
    scene.point_lights.iter().any(|l| l.name == name)
        || scene.spot_lights.iter().any(|l| l.name == name)
}

/// The name of a copy: "Lamp copy", then "Lamp copy 2", "Lamp copy 3"…
fn copy_name(scene: &Scene, original: &str) -> String {
    let first = format!("{original} copy");
    if !name_taken(scene, &first) {
        return first;
    }
    (2..=MAX_POINT_LIGHTS + MAX_SPOT_LIGHTS + 1)
        .map(|i| format!("{first} {i}"))
        .find(|n| !name_taken(scene, n))
        .unwrap_or(first)
}

/// The selected point lights and spotlights, by descending index within each kind (so that
/// inserting or removing one leaves the others' indices valid).
fn selected_from_the_end(selection: &Selection) -> Vec<LightId> {
    let mut lights: Vec<LightId> = selection
        .iter()
        .filter(|l| !matches!(l, LightId::Sun))
        .collect();
    lights.sort_by_key(|l| match *l {
        LightId::Point(i) => (0, std::cmp::Reverse(i)),
        LightId::Spot(i) => (1, std::cmp::Reverse(i)),
        LightId::Sun => (2, std::cmp::Reverse(0)),
    });
    lights
}

/// Copies every selected point light and spotlight (the sun has no copy: a scene has one),
/// each copy just after its original in the list and beside it in `view`, so both can be
/// seen; the copies become the selection.
pub fn duplicate(scene: &mut Scene, selection: &mut Selection, view: &Camera) {
    let mut copies = Vec::new();
    for light in selected_from_the_end(selection) {
        match light {
            LightId::Point(i) if scene.point_lights.len() < MAX_POINT_LIGHTS => {
                if let Some(l) = scene.point_lights.get(i).cloned() {
                    let name = copy_name(scene, &l.name);
                    let position = beside(l.position, view);
                    scene.point_lights.insert(
                        i + 1,
                        PointLight {
                            name,
                            position,
                            ..l
                        },
                    );
                    shift(&mut copies, LightId::Point(i + 1));
                    copies.push(LightId::Point(i + 1));
                }
            }
            LightId::Spot(i) if scene.spot_lights.len() < MAX_SPOT_LIGHTS => {
                if let Some(l) = scene.spot_lights.get(i).cloned() {
                    let name = copy_name(scene, &l.name);
                    let position = beside(l.position, view);
                    scene.spot_lights.insert(
                        i + 1,
                        SpotLight {
                            name,
                            position,
                            ..l
                        },
                    );
                    shift(&mut copies, LightId::Spot(i + 1));
                    copies.push(LightId::Spot(i + 1));
                }
            }
            _ => {}
        }
    }
    if !copies.is_empty() {
        copies.reverse();
        let mut s = Selection::none();
        for c in copies {
            s.toggle(c);
        }
        *selection = s;
    }
}

/// Moves the ids in `ids` of the same kind at or after `inserted` one place on.
fn shift(ids: &mut [LightId], inserted: LightId) {
    for id in ids {
        match (id, inserted) {
            (LightId::Point(i), LightId::Point(at)) | (LightId::Spot(i), LightId::Spot(at))
                if *i >= at =>
            {
                *i += 1;
            }
            _ => {}
        }
    }
}

/// Removes every selected light. The selection moves to the light now where the last
/// removed one was (or the one before it), or to nothing when its kind has none left.
pub fn remove(scene: &mut Scene, selection: &mut Selection) {
    let active = selection.active();
    // Removing the only lights on (a solo's) turns the others back on: a scene is never
    // left dark by a removal.
    let was_lit = any_enabled(scene);
    let only_removed_lit = was_lit
        && LightId::all(scene)
            .filter(|&l| is_enabled(scene, l))
            .all(|l| selection.contains(l));
    if selection.contains(LightId::Sun) {
        scene.directional_light = None;
    }
    for light in selected_from_the_end(selection) {
        match light {
            LightId::Point(i) if i < scene.point_lights.len() => {
                scene.point_lights.remove(i);
            }
            LightId::Spot(i) if i < scene.spot_lights.len() => {
                scene.spot_lights.remove(i);
            }
            _ => {}
        }
    }
    let below = |i: usize, removed: &dyn Fn(usize) -> bool| (0..i).filter(|&j| removed(j)).count();
    let next = match active {
        Some(LightId::Point(i)) if !scene.point_lights.is_empty() => {
            let gone = below(i, &|j| selection.contains(LightId::Point(j)));
            Some(LightId::Point((i - gone).min(scene.point_lights.len() - 1)))
        }
        Some(LightId::Spot(i)) if !scene.spot_lights.is_empty() => {
            let gone = below(i, &|j| selection.contains(LightId::Spot(j)));
            Some(LightId::Spot((i - gone).min(scene.spot_lights.len() - 1)))
        }
        _ => None,
    };
    *selection = next.map_or_else(Selection::none, Selection::one);
    if only_removed_lit && !any_enabled(scene) {
        set_all(scene, true);
    }
}

fn is_enabled(scene: &Scene, light: LightId) -> bool {
    match light {
        LightId::Sun => scene.directional_light.as_ref().is_some_and(|s| s.enabled),
        LightId::Point(i) => scene.point_lights.get(i).is_some_and(|l| l.enabled),
        LightId::Spot(i) => scene.spot_lights.get(i).is_some_and(|l| l.enabled),
    }
}

fn any_enabled(scene: &Scene) -> bool {
    LightId::all(scene).any(|l| is_enabled(scene, l))
}

/// Enables the selected lights and disables every other.
pub fn solo(scene: &mut Scene, selection: &Selection) {
    set_all(scene, false);
    for light in selection.iter() {
        match light {
            LightId::Sun => {
                if let Some(s) = &mut scene.directional_light {
                    s.enabled = true;
                }
            }
            LightId::Point(i) => {
                if let Some(l) = scene.point_lights.get_mut(i) {
                    l.enabled = true;
                }
            }
            LightId::Spot(i) => {
                if let Some(l) = scene.spot_lights.get_mut(i) {
                    l.enabled = true;
                }
            }
        }
    }
}

/// Enables (or disables) every light.
pub fn set_all(scene: &mut Scene, on: bool) {
    if let Some(s) = &mut scene.directional_light {
        s.enabled = on;
    }
    scene.point_lights.iter_mut().for_each(|l| l.enabled = on);
    scene.spot_lights.iter_mut().for_each(|l| l.enabled = on);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::preset::default_scene;

    fn names(scene: &Scene) -> Vec<&str> {
        scene.point_lights.iter().map(|l| l.name.as_str()).collect()
    }

    #[test]
    fn removing_a_soloed_light_turns_the_others_back_on() {
        let mut scene = default_scene();
        let mut s = Selection::one(LightId::Point(1));
        solo(&mut scene, &s);
        remove(&mut scene, &mut s);
        assert!(scene.point_lights.iter().all(|l| l.enabled));
        assert!(scene.directional_light.as_ref().is_some_and(|l| l.enabled));
        // A light removed while others are on leaves them as they are.
        let mut scene = default_scene();
        scene.point_lights[2].enabled = false;
        let mut s = Selection::one(LightId::Point(0));
        remove(&mut scene, &mut s);
        assert!(!scene.point_lights[1].enabled);
    }

    #[test]
    fn a_copy_goes_to_the_right_of_its_original_on_screen() {
        let mut scene = default_scene();
        let view = scene.camera.clone();
        let mut s = Selection::one(LightId::Point(0));
        duplicate(&mut scene, &mut s, &view);
        let b = view.basis_f64();
        let at = |i: usize| DVec3::from(scene.point_lights[i].position.map(f64::from));
        let moved = at(1) - at(0);
        assert!(moved.dot(b.right) >= DUPLICATE_MIN_OFFSET - 1e-6, "{moved}");
        assert!(moved.dot(b.up).abs() < 1e-6 && moved.dot(b.front).abs() < 1e-6);
    }

    #[test]
    fn new_lights_go_over_the_surface_in_view_and_not_near_the_eye() {
        let scene = default_scene();
        let view = scene.camera.clone();
        let b = view.basis_f64();
        let (point, spot, aim) = placement(&scene, &view);
        let (t, n) = crate::raycast::first_container_surface(&scene, b.eye, b.front)
            .expect("the classic view looks at a container");
        let surface = b.eye + b.front * t;
        let v = |p: [f32; 3]| DVec3::from(p.map(f64::from));
        // Lifted off the surface along its normal and moved up and right on screen.
        let want = surface + n * LIFT * t + (b.right + b.up) * ASIDE * t;
        assert!((v(point) - want).length() < 1e-5);
        // Off the centre of the view: its cube does not cover what the view looks at.
        let off = (v(point) - b.eye).normalize();
        assert!(off.dot(b.front) < 0.99, "{}", off.dot(b.front));
        for p in [point, spot] {
            let depth = (v(p) - b.eye).dot(b.front);
            assert!(depth >= 0.1 * t - 1e-6, "{depth} ahead, the surface {t}");
        }
        // The spotlight up and to the left (the point light up and right), aimed at the
        // surface under the centre.
        assert!((v(spot) - surface).dot(b.up) > 0.0 && (v(spot) - surface).dot(b.right) < 0.0);
        assert!((v(point) - surface).dot(b.right) > 0.0);
        let to_surface = (surface - v(spot)).normalize();
        assert!(v(aim).dot(to_surface) > 1.0 - 1e-5);
    }

    #[test]
    fn copies_are_named_after_their_light_and_selected() {
        let mut scene = default_scene();
        let mut s = Selection::one(LightId::Point(1));
        duplicate(&mut scene, &mut s, &default_scene().camera);
        assert_eq!(s, Selection::one(LightId::Point(2)));
        let mut s = Selection::one(LightId::Point(1));
        duplicate(&mut scene, &mut s, &default_scene().camera);
        assert_eq!(
            names(&scene)[1..4],
            [
                "Point light 1",
                "Point light 1 copy 2",
                "Point light 1 copy"
            ]
        );
    }

    #[test]
    fn duplicating_two_lights_copies_each_beside_its_original() {
        let mut scene = default_scene();
        let mut s = Selection::one(LightId::Point(0));
        s.toggle(LightId::Point(2));
        duplicate(&mut scene, &mut s, &default_scene().camera);
        assert_eq!(
            names(&scene),
            [
                "Point light 0",
                "Point light 0 copy",
                "Point light 1",
                "Point light 2",
                "Point light 2 copy",
                "Point light 3"
            ]
        );
        assert_eq!(
            s.iter().collect::<Vec<_>>(),
            [LightId::Point(1), LightId::Point(4)]
        );
    }

    #[test]
    fn removing_moves_the_selection_to_a_neighbour_or_to_nothing() {
        let mut scene = default_scene();
        let mut s = Selection::one(LightId::Point(3));
        remove(&mut scene, &mut s);
        assert_eq!(scene.point_lights.len(), 3);
        assert_eq!(s, Selection::one(LightId::Point(2)));
        let mut s = Selection::one(LightId::Spot(0));
        remove(&mut scene, &mut s);
        assert!(scene.spot_lights.is_empty());
        assert!(s.is_empty());
    }

    #[test]
    fn removing_several_lights_removes_exactly_those() {
        let mut scene = default_scene();
        let mut s = Selection::one(LightId::Point(0));
        s.toggle(LightId::Point(2));
        s.toggle(LightId::Sun);
        remove(&mut scene, &mut s);
        assert_eq!(names(&scene), ["Point light 1", "Point light 3"]);
        assert!(scene.directional_light.is_none());
    }

    #[test]
    fn solo_keeps_exactly_the_selected_lights_on() {
        let mut scene = default_scene();
        let mut s = Selection::one(LightId::Point(1));
        s.toggle(LightId::Spot(0));
        solo(&mut scene, &s);
        let on: Vec<LightId> = LightId::all(&scene).filter(|l| l.enabled(&scene)).collect();
        assert_eq!(on, [LightId::Point(1), LightId::Spot(0)]);
    }

    #[test]
    fn a_full_scene_takes_no_new_light() {
        let mut scene = default_scene();
        let view = scene.camera.clone();
        let mut s = Selection::none();
        for _ in 0..MAX_POINT_LIGHTS + 2 {
            add_point_light(&mut scene, &mut s, &view);
        }
        assert_eq!(scene.point_lights.len(), MAX_POINT_LIGHTS);
        assert_eq!(s, Selection::one(LightId::Point(MAX_POINT_LIGHTS - 1)));
    }
}
