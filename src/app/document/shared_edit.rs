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

/// One field of [`Shared`], as text to compare (None: the light has none).
type FieldOf = dyn Fn(&Shared) -> Option<String>;

/// The names of the shared fields whose values differ among the selected lights that have
/// them ("Ambient", "Diffuse", "Specular", "Attenuation", "Cutoffs", "Enabled").
#[must_use]
pub fn mixed(scene: &Scene, selection: &Selection) -> Vec<&'static str> {
    let all: Vec<Shared> = selection.iter().filter_map(|l| shared(scene, l)).collect();
    let differs = |f: &FieldOf| {
        let mut values = all.iter().filter_map(f);
        values
            .next()
            .is_some_and(|first| values.any(|v| v != first))
    };
    let mut out = Vec::new();
    let fields: [(&'static str, &FieldOf); 6] = [
        ("Enabled", &|s| Some(s.enabled.to_string())),
        ("Ambient", &|s| Some(format!("{:?}", s.colors.ambient))),
        ("Diffuse", &|s| Some(format!("{:?}", s.colors.diffuse))),
        ("Specular", &|s| Some(format!("{:?}", s.colors.specular))),
        ("Attenuation", &|s| {
            s.attenuation.as_ref().map(|a| format!("{a:?}"))
        }),
        ("Cutoffs", &|s| s.cutoffs.map(|c| format!("{c:?}"))),
    ];
    for (name, f) in fields {
        if differs(f) {
            out.push(name);
        }
    }
    out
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
