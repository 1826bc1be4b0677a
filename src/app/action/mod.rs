//! The one way the editor's state changes: an [`Action`] (`actions.rs`), carried out by
//! [`Editor::apply`] (`apply.rs`).
//!
//! Panels, menus, shortcuts, the viewport's gizmo and camera, dialogs, drag-and-drop, file
//! watchers and prompts never touch the state: they push actions. [`Editor`] holds what the
//! actions change (the document, the view, the settings, the prompts, the open windows,
//! the messages), and `apply` (in `apply.rs`) is the only code that holds the document
//! mutably: it edits the scene, records undo per action or gesture, replaces documents
//! (asking first before unsaved changes are lost) and saves. What an action needs from the
//! layers above (a texture read again, a file dialog, a screenshot rendered, A of a
//! comparison drawn) it returns as an [`Effect`], which `app/mod.rs` hands to the layer that
//! owns it. This layer knows the document and nothing above it: no viewport, no files, no
//! widgets, no egui. This file only hands the layer's names on.

pub mod actions;
mod apply;
pub mod editor;
pub mod effect;
mod materials;
pub mod messages;
pub mod navigation;
pub mod session;
pub mod settings;

pub use actions::{
    Action, Changed, Chosen, Decision, DiskChange, DiskChoice, Kind, MaterialAction, MaterialDrag,
    Mode, Purpose, Replace, Source, Window,
};
pub use editor::{Editor, Prompts, Windows};
pub use effect::{CompareCommand, Effect};
pub use messages::{Level, Message, Messages};
pub use navigation::{
    Button, CameraControl, CameraMode, LightRange, MouseScheme, Navigation, ViewDrag, ViewFrom,
};
pub use session::Session;
pub use settings::{PictureFormat, ScreenshotSettings, ScreenshotSize};
