//! Undo and redo over whole scenes, one step per gesture.
//!
//! The app hands every changed scene to [`History::record`] together with whether a gesture
//! (a drag, a held pointer) is still going on. The scene as it was *before* the gesture is
//! kept as the pending step; when the gesture ends ([`History::settle`]) that one step goes
//! on the undo stack, however many frames the drag lasted. Scenes are small (a few KB), so
//! storing them whole keeps undo exact and simple.

use crate::scene::Scene;

/// The most steps kept.
pub const MAX_STEPS: usize = 200;

/// Undo and redo stacks of scenes.
#[derive(Debug, Default)]
pub struct History {
    undo: Vec<Scene>,
    redo: Vec<Scene>,
    /// The scene before the gesture in progress.
    pending: Option<Scene>,
    /// Steps recorded since the start (for "autosave every few edits").
    steps: u64,
}

impl History {
    /// Notes that the scene changed from `before`. During a gesture only its first `before`
    /// is kept.
    pub fn record(&mut self, before: &Scene) {
        if self.pending.is_none() {
            self.pending = Some(before.clone());
        }
        self.redo.clear();
    }

    /// Ends the gesture in progress, if any, making it one undo step.
    pub fn settle(&mut self) {
        if let Some(before) = self.pending.take() {
            self.steps += 1;
            self.undo.push(before);
            if self.undo.len() > MAX_STEPS {
                self.undo.remove(0);
            }
        }
    }

    /// The scene to go back to from `current`, if any.
    pub fn undo(&mut self, current: &Scene) -> Option<Scene> {
        self.settle();
        let previous = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(previous)
    }

    /// The scene to go forward to from `current`, if any.
    pub fn redo(&mut self, current: &Scene) -> Option<Scene> {
        self.settle();
        let next = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(next)
    }

    /// Whether there is something to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.pending.is_some() || !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// How many edit steps were recorded since the start.
    #[must_use]
    pub const fn steps(&self) -> u64 {
        self.steps
    }

    /// Forgets the stacks (a new document); the step count goes on.
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
        self.pending = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(bg: f32) -> Scene {
        Scene {
            background: [bg; 3],
            ..Scene::default()
        }
    }

    #[test]
    fn a_gesture_is_one_step() {
        let mut h = History::default();
        // Three frames of one drag: 0 -> 1 -> 2 -> 3.
        h.record(&scene(0.0));
        h.record(&scene(1.0));
        h.record(&scene(2.0));
        h.settle();
        assert_eq!(h.undo(&scene(3.0)), Some(scene(0.0)));
        assert_eq!(h.undo(&scene(0.0)), None);
        assert_eq!(h.redo(&scene(0.0)), Some(scene(3.0)));
    }

    #[test]
    fn a_new_edit_clears_redo() {
        let mut h = History::default();
        h.record(&scene(0.0));
        h.settle();
        assert!(h.undo(&scene(1.0)).is_some());
        assert!(h.can_redo());
        h.record(&scene(0.0));
        assert!(!h.can_redo());
    }
}
