//! Screenshot export: the view rendered offscreen at a chosen size through the same
//! renderer (not a capture of the window), saved atomically as PNG.

use std::path::{Path, PathBuf};

use crate::app::action::ScreenshotSettings;
use crate::render::Renderer;
use crate::render::headless::render_image;
use crate::scene::Scene;

/// Why a screenshot was not written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The frame could not be rendered (too large for the memory budget, a GPU error).
    #[error("{}: the screenshot could not be rendered: {source}", path.display())]
    Render {
        /// Where it was going.
        path: PathBuf,
        /// Why.
        source: crate::render::RenderError,
    },
    /// The PNG could not be written; nothing was left behind.
    #[error("{}: cannot save the screenshot: {source}", path.display())]
    Save {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Renders `scene` at the settings' size and writes it to `path`. Returns the size.
pub fn export(
    renderer: &mut Renderer,
    scene: &Scene,
    settings: &ScreenshotSettings,
    viewport: Option<(u32, u32)>,
    path: &Path,
) -> Result<(u32, u32), ExportError> {
    let (w, h) = settings.pixels(viewport);
    let image =
        render_image(renderer, scene, w, h, settings.msaa, &mut |_, _| {}).map_err(|source| {
            ExportError::Render {
                path: path.to_owned(),
                source,
            }
        })?;
    crate::atomic_write::save_png(path, &image).map_err(|source| ExportError::Save {
        path: path.to_owned(),
        source,
    })?;
    Ok((w, h))
}
