//! One map's texture: its image decoded ([`crate::texels`]), fitted to the adapter, mipmapped
//! on the CPU (the same chain the reference samples) and uploaded, with a small picture of it.

use std::path::{Path, PathBuf};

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
pub(super) enum Source {
    Builtin(BuiltinTexture),
    File(PathBuf),
    /// The magenta checker that stands in for a map that failed to load.
    Placeholder,
    /// A white texel, bound where the general shader needs a texture the scene lacks.
    White,
}

/// What loading one map gave: its texture, its thumbnail, and a notice when it was scaled
/// down to fit the adapter.
pub(super) struct Loaded {
    pub(super) texture: GpuTexture,
    pub(super) thumbnail: RgbaImage,
    pub(super) notice: Option<String>,
}

/// The side a thumbnail's level fits in.
const THUMBNAIL_SIDE: u32 = 64;

/// Decodes, filters and uploads `map` (a texture, not flat), relative to `asset_dir`.
pub(super) fn load_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    map: &Map,
    asset_dir: Option<&Path>,
    srgb: bool,
) -> Result<Loaded, TextureError> {
    let image = load_map(map, asset_dir)?.unwrap_or_else(placeholder_image);
    let max = device.limits().max_texture_dimension_2d;
    let (image, original) = fit(image, max);
    let notice = match (original, map) {
        (Some((w, h)), Map::File(path)) => Some(format!(
            "{}: the image is {w}×{h}, larger than this adapter's {max}×{max} limit; \
             it was scaled down to {}×{}",
            resolve_map_path(path, asset_dir).display(),
            image.width(),
            image.height()
        )),
        _ => None,
    };
    let label = format!("lightlab map {map:?}");
    let (texture, thumbnail) = upload(device, queue, image, srgb, &label);
    Ok(Loaded {
        texture,
        thumbnail,
        notice,
    })
}

/// An 8×8 magenta and black checker.
pub(super) fn placeholder_image() -> RgbaImage {
    RgbaImage::from_fn(8, 8, |x, y| {
        if (x + y) % 2 == 0 {
            image::Rgba([255, 0, 255, 255])
        } else {
            image::Rgba([0, 0, 0, 255])
        }
    })
}

/// Uploads `image` with its mip chain; returns the texture and the chain's first level
/// within [`THUMBNAIL_SIDE`] on a side.
pub(super) fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    image: RgbaImage,
    srgb: bool,
    label: &str,
) -> (GpuTexture, RgbaImage) {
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
    let thumbnail = chain
        .levels
        .iter()
        .find(|l| l.width().max(l.height()) <= THUMBNAIL_SIDE)
        .cloned()
        .unwrap_or_default();
    (
        GpuTexture {
            texture,
            view,
            max_rgb,
        },
        thumbnail,
    )
}

/// The size an image of `w`×`h` is given to fit `max` texels on a side, keeping its aspect
/// ratio.
pub(super) fn fitted_size(w: u32, h: u32, max: u32) -> (u32, u32) {
    if w <= max && h <= max {
        return (w, h);
    }
    let scale = f64::from(max) / f64::from(w.max(h));
    let side = |s: u32| ((f64::from(s) * scale).round() as u32).clamp(1, max);
    (side(w), side(h))
}

/// Scales `image` down to fit `max` texels on a side, keeping its aspect ratio.
pub(super) fn fit(image: RgbaImage, max: u32) -> (RgbaImage, Option<(u32, u32)>) {
    let (w, h) = image.dimensions();
    let (nw, nh) = fitted_size(w, h, max);
    if (nw, nh) == (w, h) {
        return (image, None);
    }
    let small = image::imageops::resize(&image, nw, nh, image::imageops::FilterType::Triangle);
    (small, Some((w, h)))
}
