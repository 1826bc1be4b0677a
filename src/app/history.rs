//! Undo and redo over whole document states, one step per action or gesture.
//!
//! The document hands [`History::record`] its state *before* each change. During a gesture
//! (a drag, a held pointer, typing in a field) only the first of those is kept, as the pending
//! step; when the gesture ends ([`History::settle`]) that one state goes on the undo stack,
//! however many frames the gesture lasted. A discrete action (a button) records and settles at
//! once. States are small (a scene of a few KB and the selection), so storing them whole keeps
//! undo exact and simple.

/// The most steps kept.
pub const MAX_STEPS: usize = 200;

/// Undo and redo stacks of states.
#[derive(Debug)]
pub struct History<T> {
    undo: Vec<T>,
    redo: Vec<T>,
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

impl<T: Clone> History<T> {
    /// Notes that the state is about to change from `before`. During a gesture only its first
    /// `before` is kept.
    pub fn record(&mut self, before: &T) {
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

    /// The state to go back to from `current`, if any.
    pub fn undo(&mut self, current: &T) -> Option<T> {
        self.settle();
        let previous = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(previous)
    }

    /// The state to go forward to from `current`, if any.
    pub fn redo(&mut self, current: &T) -> Option<T> {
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

    #[test]
    fn a_gesture_is_one_step() {
        let mut h = History::default();
        // Three frames of one drag: 0 -> 1 -> 2 -> 3.
        h.record(&0);
        h.record(&1);
        h.record(&2);
        h.settle();
        assert_eq!(h.undo(&3), Some(0));
        assert_eq!(h.undo(&0), None);
        assert_eq!(h.redo(&0), Some(3));
    }

    #[test]
    fn a_new_edit_clears_redo() {
        let mut h = History::default();
        h.record(&0);
        h.settle();
        assert!(h.undo(&1).is_some());
        assert!(h.can_redo());
        h.record(&0);
        assert!(!h.can_redo());
    }
}
