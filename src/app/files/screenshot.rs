//! Screenshot export: the view rendered offscreen at a chosen size through the same
//! renderer (not a capture of the window), saved atomically as PNG (8 or 16 bits, after the
//! view transform) or OpenEXR (the scene-linear frame), see `crate::export`.

use std::path::{Path, PathBuf};

use crate::app::action::ScreenshotSettings;
use crate::render::Renderer;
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
    /// The file could not be written; nothing was left behind.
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
    let kind = settings
        .format
        .kind_for(path)
        .map_err(|why| ExportError::Save {
            path: path.to_owned(),
            source: std::io::Error::other(why),
        })?;
    crate::export::save_gpu(
        renderer,
        scene,
        (w, h),
        settings.msaa,
        path,
        kind,
        &mut |_, _| {},
    )
    .map_err(|e| match e.downcast::<crate::render::RenderError>() {
        Ok(source) => ExportError::Render {
            path: path.to_owned(),
            source,
        },
        Err(e) => ExportError::Save {
            path: path.to_owned(),
            source: std::io::Error::other(e.root_cause().to_string()),
        },
    })?;
    Ok((w, h))
}
