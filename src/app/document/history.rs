//! Undo and redo over whole document states, one step per action or gesture.
//!
//! The document hands [`History::record`] its state *before* each change. During a gesture
//! (a drag, a held pointer, typing in a field) only the first of those is kept, as the pending
//! step; when the gesture ends ([`History::settle`], given the state after it) the pair
//! (before, after) goes on the undo stack, however many frames the gesture lasted; a gesture
//! that changed nothing in the end leaves no step. A discrete action (a button) records and
//! settles at once. Undo returns a step's *before*, redo its *after*, so each brings back the
//! state as it was then (the selection included), whatever was selected in between. States
//! are small (a scene of a few KB and the selection), so storing them whole keeps undo exact
//! and simple.

/// The most steps kept.
pub const MAX_STEPS: usize = 200;

/// Undo and redo stacks of (before, after) states.
#[derive(Debug)]
pub struct History<T> {
    undo: Vec<(T, T)>,
    redo: Vec<(T, T)>,
    /// The state before the gesture in progress.
    pending: Option<T>,
    /// Steps recorded since the start (for "autosave every few edits").
    steps: u64,
}

impl<T> Default for History<T> {
    fn default() -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            pending: None,
            steps: 0,
        }
    }
}

impl<T: Clone + PartialEq> History<T> {
    /// Notes that the state is about to change from `before`. During a gesture only its first
    /// `before` is kept.
    pub fn record(&mut self, before: &T) {
        if self.pending.is_none() {
            self.pending = Some(before.clone());
        }
        self.redo.clear();
    }

    /// Ends the gesture in progress, if any, at state `after`: one undo step, unless
    /// `same(before, after)` says it changed nothing.
    pub fn settle(&mut self, after: &T, same: impl Fn(&T, &T) -> bool) {
        if let Some(before) = self.pending.take() {
            if same(&before, after) {
                return;
            }
            self.steps += 1;
            self.undo.push((before, after.clone()));
            if self.undo.len() > MAX_STEPS {
                self.undo.remove(0);
            }
        }
    }

    /// The state before the last step, if any (`current` ends a gesture in progress).
    pub fn undo(&mut self, current: &T, same: impl Fn(&T, &T) -> bool) -> Option<T> {
        self.settle(current, same);
        let step = self.undo.pop()?;
        let before = step.0.clone();
        self.redo.push(step);
        Some(before)
    }

    /// The state after the last undone step, if any.
    pub fn redo(&mut self, current: &T, same: impl Fn(&T, &T) -> bool) -> Option<T> {
        self.settle(current, same);
        let step = self.redo.pop()?;
        let after = step.1.clone();
        self.undo.push(step);
        Some(after)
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

    /// Whether a gesture is in progress.
    #[must_use]
    pub const fn in_gesture(&self) -> bool {
        self.pending.is_some()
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

    #[expect(
        clippy::trivially_copy_pass_by_ref,
        reason = "the signature History::settle asks for"
    )]
    fn same(a: &i32, b: &i32) -> bool {
        a == b
    }

    #[test]
    fn a_gesture_is_one_step() {
        let mut h = History::default();
        // Three frames of one drag: 0 -> 1 -> 2 -> 3.
        h.record(&0);
        h.record(&1);
        h.record(&2);
        h.settle(&3, same);
        assert_eq!(h.undo(&3, same), Some(0));
        assert_eq!(h.undo(&0, same), None);
        assert_eq!(h.redo(&0, same), Some(3));
    }

    #[test]
    fn a_new_edit_clears_redo() {
        let mut h = History::default();
        h.record(&0);
        h.settle(&1, same);
        assert!(h.undo(&1, same).is_some());
        assert!(h.can_redo());
        h.record(&0);
        assert!(!h.can_redo());
    }

    #[test]
    fn a_gesture_that_changed_nothing_leaves_no_step() {
        let mut h = History::default();
        // Typed a letter, then deleted it.
        h.record(&0);
        h.record(&1);
        h.settle(&0, same);
        assert!(!h.can_undo());
        assert_eq!(h.steps(), 0);
    }
}
