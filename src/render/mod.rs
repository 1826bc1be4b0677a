//! The wgpu renderer: the one path from a [`Scene`](crate::scene::Scene) to pixels.
//!
//! [`Renderer::render`] draws a scene into a [`RenderTarget`]; the editor's viewport, the
//! screenshot export, the command line and the tests all call it. It knows nothing of egui.
//! Its files live in rooms, each a folder, and each imports only from the rooms below it
//! (`tests/integration/layers.rs` holds them so), bottom up:
//! - [`error`]: why a frame could not be drawn;
//! - [`visibility`]: what a pass draws and which lights reach it (CPU only);
//! - [`shaders`]: the WGSL sources, their composition and keys, the structs they read;
//! - [`device`]: what lives as long as the device (pipelines, textures, targets, the
//!   background builder, the warmer's handle, the device itself);
//! - [`passes`]: each pass, what it draws and what it reads (the scene, the one-light
//!   re-shade, the output pass, refinement's accumulation, the downsample);
//! - [`frame`]: [`Renderer`], one target's frames as the sequence of passes;
//! - [`tools`]: images of any size, the bench, the frame timer, the light range meter.

pub mod device;
pub mod error;
pub mod frame;
pub mod passes;
pub mod shaders;
pub mod tools;
pub mod visibility;

pub use device::pipeline::PipelineKey;
pub use device::resources::Resources;
pub use device::target::{RenderTarget, TargetKind};
pub use device::texture::Thumbnail;
pub use eframe::egui_wgpu::wgpu;
pub use error::RenderError;
pub use frame::{Renderer, StandIns};
pub use passes::scene::FrameInfo;
pub use shaders::compose::{ShaderKey, ShaderMode};
