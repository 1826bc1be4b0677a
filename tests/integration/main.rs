//! lightlab's integration tests, one binary with a module per area: it links the crate (with
//! eframe, wgpu and egui_kittest) once instead of once per area. Only a test that needs a
//! process of its own (the panic hook's) has a binary of its own, `tests/panic_hook.rs`.

mod cli;
mod common;
mod editor;
mod exr;
mod faults;
mod fuzz;
mod gpu_frames;
mod layers;
mod presets;
mod reference;
mod report;
mod shaders;
mod view_transforms;
