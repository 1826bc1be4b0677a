//! Saving frames as pictures: which kind a file name and its options ask for, and writing
//! a GPU or reference frame as that kind.
//!
//! - `.png`: the picture after the output pass, 8 bits per channel as the display target
//!   holds it, or 16 (`--depth 16`): the same output pass on the GPU into a float target,
//!   rounded to 16 bits.
//! - `.exr`: the scene-linear frame before exposure and view transform, half float (the
//!   float target's own precision) or full float on request ([`crate::exr`]).
//!
//! The command line and the editor's screenshot dialog both go through [`PictureKind`].

use std::path::Path;

use crate::exr::Precision;
use crate::reference::ReferenceFrame;
use crate::render::Renderer;
use crate::render::tools::headless::{
    render_image, render_linear_in_tiles, render_picture16_in_tiles, tile_side, to_u16,
};
use crate::scene::Scene;

/// What a picture file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureKind {
    /// 8-bit PNG of the transformed picture.
    Png8,
    /// 16-bit PNG of the transformed picture.
    Png16,
    /// OpenEXR of the scene-linear frame.
    Exr(Precision),
}

impl PictureKind {
    /// The kind `path`'s extension asks for: `.png` (8 or 16 bits by `depth`) or `.exr`
    /// (full float with `float`); otherwise why not (the caller names the file).
    pub fn for_path(path: &Path, depth: u8, float: bool) -> Result<Self, String> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "png" if float => Err(
                "--float is for OpenEXR; a PNG holds the transformed picture in 8 or 16 bits"
                    .to_owned(),
            ),
            "png" => match depth {
                8 => Ok(Self::Png8),
                16 => Ok(Self::Png16),
                d => Err(format!("a PNG has 8 or 16 bits per channel, not {d}")),
            },
            "exr" if depth != 8 => Err(
                "--depth is for PNG; an OpenEXR file is half float, or float with --float"
                    .to_owned(),
            ),
            "exr" => Ok(Self::Exr(if float {
                Precision::Float
            } else {
                Precision::Half
            })),
            _ => Err(
                "name the picture *.png (the transformed picture) or *.exr (scene-linear)"
                    .to_owned(),
            ),
        }
    }

    /// A short description for messages: "8-bit PNG", "half-float OpenEXR".
    #[must_use]
    pub const fn describe(self) -> &'static str {
        match self {
            Self::Png8 => "8-bit PNG",
            Self::Png16 => "16-bit PNG",
            Self::Exr(Precision::Half) => "half-float OpenEXR (scene-linear)",
            Self::Exr(Precision::Float) => "float OpenEXR (scene-linear)",
        }
    }
}

fn save_png16(
    path: &Path,
    image: &image::ImageBuffer<image::Rgba<u16>, Vec<u16>>,
) -> std::io::Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(std::io::Error::other)?;
    crate::atomic_write::write_atomic(path, &bytes)
}

/// Renders `scene` on the GPU at `size` with `samples` and saves it at `path` as `kind`
/// (in tiles where it is large). `progress` gets (tiles done, tiles).
pub fn save_gpu(
    renderer: &mut Renderer,
    scene: &Scene,
    size: (u32, u32),
    samples: u32,
    path: &Path,
    kind: PictureKind,
    progress: &mut dyn FnMut(u32, u32),
) -> anyhow::Result<()> {
    use anyhow::Context;
    let (w, h) = size;
    match kind {
        PictureKind::Png8 => {
            let image = render_image(renderer, scene, w, h, samples, progress)?;
            crate::atomic_write::save_png(path, &image)
        }
        PictureKind::Png16 => {
            let side = tile_side(renderer.device());
            let picture =
                render_picture16_in_tiles(renderer, scene, size, samples, side, progress)?;
            save_png16(path, &picture)
        }
        PictureKind::Exr(precision) => {
            let side = tile_side(renderer.device());
            let linear = render_linear_in_tiles(renderer, scene, size, samples, side, progress)?;
            crate::exr::save(path, w, h, &linear, precision)
        }
    }
    .with_context(|| format!("{}: cannot save the image", path.display()))
}

/// The grid of a refinement of `samples` frames: the smallest power of two whose square
/// holds them (1, 2, 4 or 8), so 4, 16 and 64 frames are whole 2×2, 4×4 and 8×8 grids.
#[must_use]
pub fn refinement_grid(samples: u32) -> u32 {
    let mut n = 1;
    while n * n < samples {
        n *= 2;
    }
    n
}

/// Renders `samples` refinement frames of `scene` (see `render::passes::accumulate`; 1 to 64) at `size`
/// in one target and saves their mean at `path` as `kind`.
pub fn save_refined(
    renderer: &mut Renderer,
    scene: &Scene,
    size: (u32, u32),
    samples: u32,
    path: &Path,
    kind: PictureKind,
) -> anyhow::Result<()> {
    use anyhow::Context;
    let (w, h) = size;
    let side = tile_side(renderer.device());
    if w > side || h > side {
        anyhow::bail!(
            "{}: a refined picture is drawn in one piece, at most {side}×{side}; {w}×{h} is larger",
            path.display()
        );
    }
    if !(1..=64).contains(&samples) {
        anyhow::bail!("--samples must be between 1 and 64, got {samples}");
    }
    let n = refinement_grid(samples);
    let target = crate::render::RenderTarget::new(
        renderer.device(),
        w,
        h,
        1,
        crate::render::TargetKind::Display,
    );
    for k in 0..samples {
        renderer.refine(scene, &target, (k, n), k + 1 == samples)?;
    }
    let last = samples - 1;
    match kind {
        PictureKind::Png8 => {
            let image = target.read_rgba8(renderer.device(), renderer.queue())?;
            crate::atomic_write::save_png(path, &image)
        }
        PictureKind::Png16 => {
            let picture = crate::render::RenderTarget::new(
                renderer.device(),
                w,
                h,
                1,
                crate::render::TargetKind::Float,
            );
            renderer.refined_picture_into(last, &picture, &scene.sanitized().render.output)?;
            let values = picture.read_f32(renderer.device(), renderer.queue())?;
            let channels = values.iter().flatten().map(|&v| to_u16(v)).collect();
            let image = image::ImageBuffer::from_raw(w, h, channels)
                .ok_or_else(|| anyhow::anyhow!("a {w}×{h} picture of the wrong size"))?;
            save_png16(path, &image)
        }
        PictureKind::Exr(precision) => {
            let light: Vec<[f32; 3]> = renderer
                .refined_light(last)?
                .iter()
                .map(|p| [p[0], p[1], p[2]])
                .collect();
            crate::exr::save(path, w, h, &light, precision)
        }
    }
    .with_context(|| format!("{}: cannot save the image", path.display()))
}

/// Saves a reference frame at `path` as `kind`: its mean radiance for OpenEXR, its stored
/// picture for PNG.
pub fn save_reference(
    frame: &ReferenceFrame,
    path: &Path,
    kind: PictureKind,
) -> anyhow::Result<()> {
    use anyhow::Context;
    match kind {
        PictureKind::Png8 => crate::atomic_write::save_png(path, &frame.to_rgba8()),
        PictureKind::Png16 => save_png16(path, &frame.to_rgba16()),
        PictureKind::Exr(precision) => {
            let pixels: Vec<[f32; 3]> = frame
                .radiance
                .iter()
                .map(|c| [c.x as f32, c.y as f32, c.z as f32])
                .collect();
            crate::exr::save(path, frame.width, frame.height, &pixels, precision)
        }
    }
    .with_context(|| format!("{}: cannot save the image", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_and_options_pick_the_kind() {
        let k = |p: &str, d, f| PictureKind::for_path(Path::new(p), d, f);
        assert_eq!(k("a.png", 8, false), Ok(PictureKind::Png8));
        assert_eq!(k("a.PNG", 16, false), Ok(PictureKind::Png16));
        assert_eq!(k("a.exr", 8, false), Ok(PictureKind::Exr(Precision::Half)));
        assert_eq!(k("a.exr", 8, true), Ok(PictureKind::Exr(Precision::Float)));
        assert!(k("a.png", 8, true).is_err_and(|e| e.contains("--float")));
        assert!(k("a.png", 12, false).is_err());
        assert!(k("a.exr", 16, false).is_err());
        assert!(k("a.jpg", 8, false).is_err_and(|e| e.contains("*.exr")));
    }
}
