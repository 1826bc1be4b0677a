//! One edit for every selected light: what the user changes on the active light in the
//! panel (a colour, the attenuation, a cutoff, on or off) is set on every other selected
//! light that has it, and only that field; positions, directions and names stay each
//! light's own. The panel names the fields the selected lights do not share ([`mixed`]).

use super::selection::{LightId, Selection};
use crate::scene::{Attenuation, LightColors, Scene};

/// The fields one edit may share, as one light holds them (None: the light has none).
#[derive(Clone, Debug, PartialEq)]
struct Shared {
    enabled: bool,
    colors: LightColors,
    attenuation: Option<Attenuation>,
    cutoffs: Option<(f32, f32)>,
}

fn shared(scene: &Scene, light: LightId) -> Option<Shared> {
    match light {
        LightId::Sun => scene.directional_light.as_ref().map(|s| Shared {
            enabled: s.enabled,
            colors: s.colors,
            attenuation: None,
            cutoffs: None,
        }),
        LightId::Point(i) => scene.point_lights.get(i).map(|l| Shared {
            enabled: l.enabled,
            colors: l.colors,
            attenuation: Some(l.attenuation),
            cutoffs: None,
        }),
        LightId::Spot(i) => scene.spot_lights.get(i).map(|l| Shared {
            enabled: l.enabled,
            colors: l.colors,
            attenuation: Some(l.attenuation),
            cutoffs: Some((l.inner_cutoff_deg, l.outer_cutoff_deg)),
        }),
    }
}

fn set_shared(scene: &mut Scene, light: LightId, s: &Shared) {
    match light {
        LightId::Sun => {
            if let Some(sun) = &mut scene.directional_light {
                sun.enabled = s.enabled;
                sun.colors = s.colors;
            }
        }
        LightId::Point(i) => {
            if let Some(l) = scene.point_lights.get_mut(i) {
                l.enabled = s.enabled;
                l.colors = s.colors;
                if let Some(a) = &s.attenuation {
                    l.attenuation = *a;
                }
            }
        }
        LightId::Spot(i) => {
            if let Some(l) = scene.spot_lights.get_mut(i) {
                l.enabled = s.enabled;
                l.colors = s.colors;
                if let Some(a) = &s.attenuation {
                    l.attenuation = *a;
                }
                if let Some((inner, outer)) = s.cutoffs {
                    l.inner_cutoff_deg = inner;
                    l.outer_cutoff_deg = outer;
                }
            }
        }
    }
}

/// Sets what the active light's edit (`before` → `after`) changed of its shared fields on
/// every other light in `selection` that has the field; each field the edit left alone keeps
/// each light's own value.
pub fn to_selection(before: &Scene, after: &mut Scene, selection: &Selection) {
    let Some(active) = selection.active() else {
        return;
    };
    let (Some(was), Some(now)) = (shared(before, active), shared(after, active)) else {
        return;
    };
    if was == now {
        return;
    }
    for other in selection.iter().filter(|&l| l != active) {
        let Some(mut s) = shared(after, other) else {
            continue;
        };
        if was.enabled != now.enabled {
            s.enabled = now.enabled;
        }
        let (c0, c1) = (&was.colors, &now.colors);
        if c0.ambient != c1.ambient {
            s.colors.ambient = c1.ambient;
        }
        if c0.diffuse != c1.diffuse {
            s.colors.diffuse = c1.diffuse;
        }
        if c0.specular != c1.specular {
            s.colors.specular = c1.specular;
        }
        if was.attenuation != now.attenuation && s.attenuation.is_some() {
            s.attenuation = now.attenuation;
        }
        if was.cutoffs != now.cutoffs && s.cutoffs.is_some() {
            s.cutoffs = now.cutoffs;
        }
        set_shared(after, other, &s);
    }
}

/// Whether the values are not all the same.
fn differ<T: PartialEq>(mut values: impl Iterator<Item = T>) -> bool {
    values
        .next()
        .is_some_and(|first| values.any(|v| v != first))
}

/// The names of the shared fields whose values differ among the selected lights that have
/// them ("Ambient", "Diffuse", "Specular", "Attenuation", "Cutoffs", "Enabled").
#[must_use]
pub fn mixed(scene: &Scene, selection: &Selection) -> Vec<&'static str> {
    let all: Vec<Shared> = selection.iter().filter_map(|l| shared(scene, l)).collect();
    let each = || all.iter();
    [
        ("Enabled", differ(each().map(|s| s.enabled))),
        ("Ambient", differ(each().map(|s| s.colors.ambient))),
        ("Diffuse", differ(each().map(|s| s.colors.diffuse))),
        ("Specular", differ(each().map(|s| s.colors.specular))),
        ("Attenuation", differ(each().filter_map(|s| s.attenuation))),
        ("Cutoffs", differ(each().filter_map(|s| s.cutoffs))),
    ]
    .into_iter()
    .filter_map(|(name, d)| d.then_some(name))
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::preset::default_scene;

    fn three() -> Selection {
        let mut s = Selection::one(LightId::Point(0));
        s.toggle(LightId::Point(2));
        s.toggle(LightId::Spot(0));
        s
    }

    #[test]
    fn an_edit_of_the_active_light_reaches_every_selected_light_and_only_that_field() {
        let before = default_scene();
        let selection = three();
        let active = selection.active().expect("one is active");
        assert_eq!(active, LightId::Spot(0), "the last one picked");
        let mut after = before.clone();
        after.spot_lights[0].colors.diffuse = [0.2, 0.4, 0.9];
        after.spot_lights[0].attenuation.linear = 0.5;
        to_selection(&before, &mut after, &selection);
        for i in [0, 2] {
            let l = &after.point_lights[i];
            assert_eq!(l.colors.diffuse, [0.2, 0.4, 0.9]);
            assert_eq!(l.attenuation.linear, 0.5);
            assert_eq!(l.colors.ambient, before.point_lights[i].colors.ambient);
            assert_eq!(l.position, before.point_lights[i].position);
        }
        assert_eq!(
            after.point_lights[1], before.point_lights[1],
            "not selected"
        );
        assert!(mixed(&after, &selection).contains(&"Ambient"));
        assert!(!mixed(&after, &selection).contains(&"Diffuse"));
    }

    #[test]
    fn a_cutoff_reaches_spotlights_only() {
        let mut before = default_scene();
        before.spot_lights.push(before.spot_lights[0].clone());
        let mut selection = Selection::one(LightId::Point(1));
        selection.toggle(LightId::Spot(1));
        selection.toggle(LightId::Spot(0));
        let mut after = before.clone();
        after.spot_lights[0].outer_cutoff_deg = 30.0;
        to_selection(&before, &mut after, &selection);
        assert_eq!(after.spot_lights[1].outer_cutoff_deg, 30.0);
        assert_eq!(after.point_lights[1], before.point_lights[1]);
    }
}
