//! What the editor and a smoke run tell each other each frame.

use std::time::Duration;

use crate::app::action::Action;

/// What a smoke step asks of the editor.
#[derive(Debug, Default)]
pub struct SmokeStep {
    /// Render the viewport again.
    pub render: bool,
    /// Apply these (a drag's edit, an action, the helpers a busy quit starts).
    pub actions: Vec<Action>,
    /// Hold the idle view's refinement: a part's frames show the viewport's last frame
    /// (refinement draws a whole scene frame each).
    pub hold_refinement: bool,
}

impl SmokeStep {
    /// A new frame, nothing else.
    #[must_use]
    pub fn render() -> Self {
        Self {
            render: true,
            ..Self::default()
        }
    }
}

/// What the editor tells the smoke run each frame.
#[derive(Clone, Copy, Debug)]
pub struct FrameStats {
    /// Frames rendered so far.
    pub rendered: u64,
    /// Frame readings (GPU times) arrived so far.
    pub readings: u64,
    /// The last reading.
    pub last: Option<Duration>,
    /// The frame's size in pixels.
    pub size: Option<(u32, u32)>,
    /// No pipeline is waiting to be built (or made ready to draw).
    pub idle: bool,
}
