//! What the editor works on: nothing, one light or several, or one object.
//!
//! A [`LightId`] names one light of a scene by kind and index. A [`Selection`] is the lights
//! picked, in the order they were picked; the last one is the *active* light, whose editor
//! the lights panel shows and whose gizmo the viewport draws. List operations (remove,
//! duplicate, solo) act on every selected light. Or it is one object (by index), which the
//! objects panel edits and the viewport's gizmo and keys move, turn and scale: picking a
//! light drops the object and picking an object drops the lights.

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

/// What the viewport's gizmo and the keys G, R and S act on first: the active light, or the
/// selected object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subject {
    /// A light.
    Light(LightId),
    /// An object by index.
    Object(usize),
}

impl From<LightId> for Subject {
    fn from(light: LightId) -> Self {
        Self::Light(light)
    }
}

/// The selected lights, oldest pick first (the last is the active one), or one object.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Selection {
    lights: Vec<LightId>,
    object: Option<usize>,
}

impl Selection {
    /// Nothing selected.
    #[must_use]
    pub const fn none() -> Self {
        Self {
            lights: Vec::new(),
            object: None,
        }
    }

    /// Only `light`.
    #[must_use]
    pub fn one(light: LightId) -> Self {
        Self {
            lights: vec![light],
            object: None,
        }
    }

    /// Only the object at index `i` of the scene's objects.
    #[must_use]
    pub const fn object_at(i: usize) -> Self {
        Self {
            lights: Vec::new(),
            object: Some(i),
        }
    }

    /// What the gizmo shows: the active light or the object.
    #[must_use]
    pub fn subject(&self) -> Option<Subject> {
        self.object
            .map(Subject::Object)
            .or_else(|| self.active().map(Subject::Light))
    }

    /// Whether `subject` is selected.
    #[must_use]
    pub fn has(&self, subject: Subject) -> bool {
        match subject {
            Subject::Light(l) => self.contains(l),
            Subject::Object(i) => self.object == Some(i),
        }
    }

    /// The selected object's index, if an object is selected.
    #[must_use]
    pub const fn object(&self) -> Option<usize> {
        self.object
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
        self.lights.is_empty() && self.object.is_none()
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

    /// Adds `light` as the active one, or takes it out if it was selected (Ctrl/Shift+click);
    /// either way no object stays selected.
    pub fn toggle(&mut self, light: LightId) {
        self.object = None;
        if self.contains(light) {
            self.lights.retain(|&l| l != light);
        } else {
            self.lights.push(light);
        }
    }

    /// The selected lights and object that `scene` has (a session or a removed light or
    /// object can leave an index behind).
    #[must_use]
    pub fn within(mut self, scene: &Scene) -> Self {
        self.lights.retain(|l| l.exists_in(scene));
        self.object = self.object.filter(|&i| i < scene.objects.len());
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
    fn an_object_and_lights_are_never_selected_together() {
        let scene = default_scene();
        let mut s = Selection::object_at(2);
        assert_eq!(
            (s.object(), s.active(), s.is_empty()),
            (Some(2), None, false)
        );
        s.toggle(LightId::Sun);
        assert_eq!((s.object(), s.active()), (None, Some(LightId::Sun)));
        // The classic scene has ten objects.
        assert_eq!(Selection::object_at(9).within(&scene).object(), Some(9));
        assert_eq!(Selection::object_at(10).within(&scene), Selection::none());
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
