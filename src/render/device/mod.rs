//! What lives as long as the device: the device itself ([`gpu`]), its shared resources
//! ([`resources`]: the pipeline caches, the [`texture`] cache (each map uploaded by
//! `texture_upload`, image files read on the worker of `texture_loads` for the editor),
//! the sampler, the shapes' [`meshes`]), the targets frames
//! are drawn into ([`target`]), the background pipeline builder ([`background`]) and the
//! warmer's handle ([`warmer`]), with the lock they all share ([`lock`]).

pub mod background;
pub mod fullscreen;
pub mod gpu;
pub mod lock;
pub mod meshes;
pub mod output_pipelines;
pub mod pipeline;
pub mod resources;
pub mod target;
pub mod texture;
mod texture_loads;
mod texture_upload;
pub mod warmer;
