//! The viewport: the frame, what is drawn over it, and what the mouse does in it.
//!
//! [`Panel`] (`panel.rs`) is the viewport's state and its frame's steps. [`Viewport`]
//! (`frame.rs`) renders the scene into its own target and composites it (`composite.rs`);
//! the comparison (`compare.rs`, `ab.rs`) shows A beside it. Over it, in the editor only:
//! the ground grid (`grid.rs`), the light helpers (`helpers.rs`), the light icons
//! (`icons.rs`), the attenuation legend (`legend.rs`), the gizmo (`gizmo.rs`), the
//! orientation widget (`orientation.rs`) and the overlay's figures (`overlay.rs`). Input
//! comes first each frame ([`Panel::input`]): a keyboard grab (`grab.rs`), a gizmo or icon
//! drag, a box select (`box_select.rs`), the camera (`camera_control.rs`) and a click on a
//! light's icon become actions, applied before [`Panel::paint`] draws the result. This layer
//! reads the editor's state and pushes actions; it never changes the document itself.

pub mod ab;
pub mod box_select;
pub mod camera_control;
pub mod compare;
pub mod composite;
pub mod frame;
pub mod gizmo;
pub mod grab;
pub mod grid;
pub mod helpers;
pub mod icons;
pub mod legend;
pub mod orientation;
pub mod outline;
pub mod overlay;
pub mod panel;
pub mod picking;

pub use compare::Comparison;
pub use frame::{GpuHandles, Still, Viewport};
pub use panel::{Input, Panel};
