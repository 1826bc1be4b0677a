//! GPU textures of the material maps, cached by source.
//!
//! A map's image is decoded and mipmapped on the CPU ([`crate::texels`], the same chain the
//! reference samples), uploaded once per (source, sRGB) pair and kept. A map that cannot be
//! loaded becomes a visible magenta checker and a message naming the file; an image larger
//! than the adapter allows is scaled down with a notice. Nothing here fails the frame.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use image::RgbaImage;

use crate::scene::preset::resolve_map_path;
use crate::scene::{BuiltinTexture, Map};
use crate::texels::{MipChain, TextureError, load_map};
use eframe::egui_wgpu::wgpu;

/// One uploaded texture.
#[derive(Debug)]
pub struct GpuTexture {
    /// The texture.
    pub texture: wgpu::Texture,
    /// Its view over all mip levels.
    pub view: wgpu::TextureView,
    /// The brightest red, green or blue of its full-size level, as stored (sRGB-encoded in an
    /// sRGB texture): no filtered sample can exceed it (light culling's bound).
    pub max_rgb: u8,
}

/// What a software rasteriser's compiled shader depends on in a bound texture beyond the
/// pipeline (llvmpipe keys its shader variants by it): the format (sRGB decoding or not),
/// whether each side is a power of two, and whether it has one level only. Two draws of one
/// pipeline with maps of different shapes compile twice (see `warm`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureShape {
    /// Decoded from sRGB.
    pub srgb: bool,
    /// Width and height are powers of two.
    pub pot: (bool, bool),
    /// A single mip level.
    pub one_level: bool,
}

impl GpuTexture {
    /// Its [`TextureShape`].
    #[must_use]
    pub fn shape(&self) -> TextureShape {
        let t = &self.texture;
        TextureShape {
            srgb: t.format().is_srgb(),
            pot: (t.width().is_power_of_two(), t.height().is_power_of_two()),
            one_level: t.mip_level_count() == 1,
        }
    }
}

impl GpuTexture {
    /// The brightest value a sample can return, in the shader's units.
    #[must_use]
    pub fn max_sample(&self, srgb: bool) -> f64 {
        let stored = f64::from(self.max_rgb) / 255.0;
        if srgb {
            crate::texels::srgb_to_linear(stored)
        } else {
            stored
        }
    }
}

/// Where a texture's texels came from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Source {
    Builtin(BuiltinTexture),
    File(PathBuf),
    /// The magenta checker that stands in for a map that failed to load.
    Placeholder,
    /// A white texel, bound where the general shader needs a texture the scene lacks.
    White,
}

/// The uploaded textures and what went wrong loading any of them.
#[derive(Debug, Default)]
pub struct TextureCache {
    entries: HashMap<(Source, bool), Arc<GpuTexture>>,
    problems: Vec<String>,
    /// Counts the times image files were (to be) read again, so what shows them (the
    /// editor's thumbnails) knows when to read them again too.
    generation: u64,
}

/// An 8×8 magenta and black checker.
fn placeholder_image() -> RgbaImage {
    RgbaImage::from_fn(8, 8, |x, y| {
        if (x + y) % 2 == 0 {
            image::Rgba([255, 0, 255, 255])
        } else {
            image::Rgba([0, 0, 0, 255])
        }
    })
}

fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    image: RgbaImage,
    srgb: bool,
    label: &str,
) -> GpuTexture {
    let max_rgb = image
        .pixels()
        .flat_map(|p| [p[0], p[1], p[2]])
        .max()
        .unwrap_or(0);
    let chain = MipChain::build(image, srgb);
    let (w, h) = chain.levels[0].dimensions();
    let format = if srgb {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        wgpu::TextureFormat::Rgba8Unorm
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: chain.levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, img) in chain.levels.iter().enumerate() {
        let (lw, lh) = img.dimensions();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            img.as_raw(),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * lw),
                rows_per_image: Some(lh),
            },
            wgpu::Extent3d {
                width: lw,
                height: lh,
                depth_or_array_layers: 1,
            },
        );
    }
    let view = texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some(label),
        ..Default::default()
    });
    GpuTexture {
        texture,
        view,
        max_rgb,
    }
}

/// Whether two paths name one file (also when one of them no longer exists).
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    if a == b {
        return true;
    }
    let canon = |p: &Path| {
        p.canonicalize()
            .or_else(|_| std::path::absolute(p))
            .unwrap_or_else(|_| p.to_owned())
    };
    canon(a) == canon(b)
}

/// Where `map`'s texels come from.
fn source_of(map: &Map, asset_dir: Option<&Path>) -> Source {
    match map {
        Map::Builtin(b) => Source::Builtin(*b),
        Map::File(p) => Source::File(resolve_map_path(p, asset_dir)),
        Map::Flat(_) => Source::White,
    }
}

/// Scales `image` down to fit `max` texels on a side, keeping its aspect ratio.
fn fit(image: RgbaImage, max: u32) -> (RgbaImage, Option<(u32, u32)>) {
    let (w, h) = image.dimensions();
    if w <= max && h <= max {
        return (image, None);
    }
    let scale = f64::from(max) / f64::from(w.max(h));
    let nw = ((f64::from(w) * scale).round() as u32).clamp(1, max);
    let nh = ((f64::from(h) * scale).round() as u32).clamp(1, max);
    let small = image::imageops::resize(&image, nw, nh, image::imageops::FilterType::Triangle);
    (small, Some((w, h)))
}

impl TextureCache {
    /// The texture of `map` (which must not be flat), loading it on first use. Relative
    /// file paths are resolved against `asset_dir`.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &Map,
        asset_dir: Option<&Path>,
        srgb: bool,
    ) -> Arc<GpuTexture> {
        let source = source_of(map, asset_dir);
        if let Some(t) = self.entries.get(&(source.clone(), srgb)) {
            return Arc::clone(t);
        }
        let label = format!("lightlab map {source:?}");
        let image = match &source {
            Source::White => Ok(RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]))),
            Source::Placeholder => Ok(placeholder_image()),
            Source::Builtin(_) | Source::File(_) => {
                load_map(map, asset_dir).map(|img| img.unwrap_or_else(placeholder_image))
            }
        };
        let texture = match image {
            Ok(image) => {
                let max = device.limits().max_texture_dimension_2d;
                let (image, original) = fit(image, max);
                if let (Some((w, h)), Source::File(path)) = (original, &source) {
                    self.problems.push(format!(
                        "{}: the image is {w}×{h}, larger than this adapter's {max}×{max} limit; \
                         it was scaled down to {}×{}",
                        path.display(),
                        image.width(),
                        image.height()
                    ));
                }
                Arc::new(upload(device, queue, image, srgb, &label))
            }
            Err(e) => {
                self.problems
                    .push(format!("{e} (showing a magenta placeholder instead)"));
                return self.get_placeholder(device, queue, srgb, source);
            }
        };
        self.entries.insert((source, srgb), Arc::clone(&texture));
        texture
    }

    /// The placeholder, cached under the failed source so the failure is reported once.
    fn get_placeholder(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        srgb: bool,
        failed: Source,
    ) -> Arc<GpuTexture> {
        let texture = if let Some(t) = self.entries.get(&(Source::Placeholder, srgb)) {
            Arc::clone(t)
        } else {
            let t = Arc::new(upload(
                device,
                queue,
                placeholder_image(),
                srgb,
                "lightlab placeholder",
            ));
            self.entries
                .insert((Source::Placeholder, srgb), Arc::clone(&t));
            t
        };
        self.entries.insert((failed, srgb), Arc::clone(&texture));
        texture
    }

    /// A white 1×1 texture for bindings a flat map leaves unused.
    pub fn white(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        srgb: bool,
    ) -> Arc<GpuTexture> {
        self.get(device, queue, &Map::Flat([1.0; 3]), None, srgb)
    }

    /// Forgets every file texture, so the next frame reads the files again (after the user
    /// picked or changed an image).
    pub fn forget_files(&mut self) {
        self.entries
            .retain(|(s, _), _| !matches!(s, Source::File(_)));
        self.generation += 1;
    }

    /// How many times image files were read again (see [`Self::forget_files`] and
    /// [`Self::reload_file`]).
    #[must_use]
    pub const fn generation(&self) -> u64 {
        self.generation
    }

    /// Reads the image file at `path` again and replaces the textures of every map that uses
    /// it. When it cannot be read, the textures stay as they are and the error is returned.
    /// Ok(false): no map uses the file.
    pub fn reload_file(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: &Path,
    ) -> Result<bool, TextureError> {
        let keys: Vec<(Source, bool)> = self
            .entries
            .keys()
            .filter(|(s, _)| matches!(s, Source::File(p) if same_file(p, path)))
            .cloned()
            .collect();
        if keys.is_empty() {
            return Ok(false);
        }
        let image =
            load_map(&Map::File(path.to_owned()), None)?.ok_or_else(|| TextureError::Decode {
                path: path.to_owned(),
                message: "not an image file".to_owned(),
            })?;
        let max = device.limits().max_texture_dimension_2d;
        let (image, _) = fit(image, max);
        for (source, srgb) in keys {
            let label = format!("lightlab map {source:?}");
            let texture = Arc::new(upload(device, queue, image.clone(), srgb, &label));
            self.entries.insert((source, srgb), texture);
        }
        self.generation += 1;
        Ok(true)
    }

    /// Whether the texture of `map` in this encoding is loaded (or stands in for a file that
    /// failed).
    #[must_use]
    pub fn has(&self, map: &Map, asset_dir: Option<&Path>, srgb: bool) -> bool {
        self.entries
            .contains_key(&(source_of(map, asset_dir), srgb))
    }

    /// Loads `map` in the other encoding too, so that switching the output does not decode
    /// and filter its images in the frame of the switch (about 100 ms for the container's
    /// maps here). Its failures stay unreported: they were reported for the encoding in use.
    pub fn load_quietly(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &Map,
        asset_dir: Option<&Path>,
        srgb: bool,
    ) {
        let reported = self.problems.len();
        let _ = self.get(device, queue, map, asset_dir, srgb);
        self.problems.truncate(reported);
    }

    /// Takes the messages of textures that failed to load since the last call.
    pub fn take_problems(&mut self) -> Vec<String> {
        std::mem::take(&mut self.problems)
    }
}
