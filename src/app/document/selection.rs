//! What the editor works on: no light, one light, or several.
//!
//! A [`LightId`] names one light of a scene by kind and index. A [`Selection`] is the lights
//! picked, in the order they were picked; the last one is the *active* light, whose editor
//! the lights panel shows and whose gizmo the viewport draws. List operations (remove,
//! duplicate, solo) act on every selected light.

use serde::{Deserialize, Serialize};

use crate::scene::Scene;

/// One light of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LightId {
    /// The directional light.
    Sun,
    /// A point light by index.
    Point(usize),
    /// A spotlight by index.
    Spot(usize),
}

impl LightId {
    /// Whether `scene` has this light.
    #[must_use]
    pub fn exists_in(self, scene: &Scene) -> bool {
        match self {
            Self::Sun => scene.directional_light.is_some(),
            Self::Point(i) => i < scene.point_lights.len(),
            Self::Spot(i) => i < scene.spot_lights.len(),
        }
    }

    /// Every light of `scene`, in the list's order: the sun, the point lights, the spotlights.
    pub fn all(scene: &Scene) -> impl Iterator<Item = Self> + '_ {
        scene
            .directional_light
            .iter()
            .map(|_| Self::Sun)
            .chain((0..scene.point_lights.len()).map(Self::Point))
            .chain((0..scene.spot_lights.len()).map(Self::Spot))
    }

    /// The light's name in `scene`, if it has the light.
    #[must_use]
    pub fn name(self, scene: &Scene) -> Option<&str> {
        match self {
            Self::Sun => scene.directional_light.as_ref().map(|s| s.name.as_str()),
            Self::Point(i) => scene.point_lights.get(i).map(|l| l.name.as_str()),
            Self::Spot(i) => scene.spot_lights.get(i).map(|l| l.name.as_str()),
        }
    }

    /// Whether the light is on (false when `scene` lacks it).
    #[must_use]
    pub fn enabled(self, scene: &Scene) -> bool {
        match self {
            Self::Sun => scene.directional_light.as_ref().is_some_and(|s| s.enabled),
            Self::Point(i) => scene.point_lights.get(i).is_some_and(|l| l.enabled),
            Self::Spot(i) => scene.spot_lights.get(i).is_some_and(|l| l.enabled),
        }
    }
}

/// The selected lights, oldest pick first; the last is the active one.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Selection {
    lights: Vec<LightId>,
}

impl Selection {
    /// Nothing selected.
    #[must_use]
    pub const fn none() -> Self {
        Self { lights: Vec::new() }
    }

    /// Only `light`.
    #[must_use]
    pub fn one(light: LightId) -> Self {
        Self {
            lights: vec![light],
        }
    }

    /// `lights`, in that order (the last one active), each once.
    #[must_use]
    pub fn of(lights: impl IntoIterator<Item = LightId>) -> Self {
        let mut s = Self::none();
        for l in lights {
            if !s.contains(l) {
                s.lights.push(l);
            }
        }
        s
    }

    /// What a document opens with: its sun, else its first light, else nothing.
    #[must_use]
    pub fn first(scene: &Scene) -> Self {
        LightId::all(scene)
            .next()
            .map_or_else(Self::none, Self::one)
    }

    /// The active light: the last one picked.
    #[must_use]
    pub fn active(&self) -> Option<LightId> {
        self.lights.last().copied()
    }

    /// Whether `light` is selected.
    #[must_use]
    pub fn contains(&self, light: LightId) -> bool {
        self.lights.contains(&light)
    }

    /// Whether nothing is selected.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// How many lights are selected.
    #[must_use]
    pub fn len(&self) -> usize {
        self.lights.len()
    }

    /// The selected lights, oldest pick first.
    pub fn iter(&self) -> impl Iterator<Item = LightId> + '_ {
        self.lights.iter().copied()
    }

    /// Adds `light` as the active one, or takes it out if it was selected (Ctrl/Shift+click).
    pub fn toggle(&mut self, light: LightId) {
        if self.contains(light) {
            self.lights.retain(|&l| l != light);
        } else {
            self.lights.push(light);
        }
    }

    /// The selected lights that `scene` has (a session or a removed light can leave an index
    /// behind).
    #[must_use]
    pub fn within(mut self, scene: &Scene) -> Self {
        self.lights.retain(|l| l.exists_in(scene));
        self
    }
}

impl From<LightId> for Selection {
    fn from(light: LightId) -> Self {
        Self::one(light)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::preset::default_scene;

    #[test]
    fn the_last_pick_is_active_and_a_second_pick_takes_a_light_out() {
        let mut s = Selection::one(LightId::Point(1));
        s.toggle(LightId::Spot(0));
        assert_eq!(s.active(), Some(LightId::Spot(0)));
        assert_eq!(s.len(), 2);
        s.toggle(LightId::Spot(0));
        assert_eq!(s.active(), Some(LightId::Point(1)));
        s.toggle(LightId::Point(1));
        assert!(s.is_empty());
        assert_eq!(s.active(), None);
    }

    #[test]
    fn lights_the_scene_lacks_are_dropped() {
        let scene = default_scene();
        let mut s = Selection::one(LightId::Point(9));
        s.toggle(LightId::Point(3));
        assert_eq!(s.within(&scene), Selection::one(LightId::Point(3)));
        let mut no_sun = scene.clone();
        no_sun.directional_light = None;
        assert!(Selection::one(LightId::Sun).within(&no_sun).is_empty());
        assert_eq!(Selection::first(&no_sun), Selection::one(LightId::Point(0)));
        assert_eq!(Selection::first(&scene), Selection::one(LightId::Sun));
    }

    #[test]
    fn every_light_is_listed_once_in_list_order() {
        let scene = default_scene();
        let all: Vec<LightId> = LightId::all(&scene).collect();
        assert_eq!(all.len(), 1 + 4 + 1);
        assert_eq!(all[0], LightId::Sun);
        assert_eq!(all[5], LightId::Spot(0));
        assert_eq!(LightId::Spot(0).name(&scene), Some("Flashlight"));
    }
}
