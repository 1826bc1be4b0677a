//! The editor's side panels: lights (and their attenuation), objects, material, rendering and
//! camera.
//!
//! A panel reads the document and returns actions: the value widgets edit a copy of the
//! scene, which becomes one `Action::Edit`; buttons and selections are actions of their own.
//! Rows are laid out in two-column grids (label, widget) sized to the panel, so nothing wraps
//! or widens it (the widgets are in `ui::widgets`).

pub mod attenuation;
pub mod light_range;
pub mod lights;
pub mod material;
pub mod objects;
pub mod render_options;
pub mod scene_info;
