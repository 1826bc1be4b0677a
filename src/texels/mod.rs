//! The material maps as texel data: decoding with limits, sRGB conversion and mip chains.
//!
//! Both the GPU renderer and the f64 reference read textures from here, so they see the very
//! same texels: an image is decoded once to RGBA8 and its mip chain is built on the CPU by one
//! function ([`MipChain::build`]), then uploaded level by level (GPU) or sampled in f64
//! (reference). Classic mode averages the stored bytes; gamma-correct mode averages in linear
//! light, as an sRGB texture's filtering does.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{ImageReader, RgbaImage};

use crate::scene::{BuiltinTexture, Map};

mod samples;
pub use samples::{header_only_png, sample_images};

/// Largest accepted image side, in pixels; larger headers fail before any pixel is decoded.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// Largest allocation the decoder may make, in bytes.
pub const MAX_IMAGE_BYTES: u64 = 512 * 1024 * 1024;

/// Why a map's image could not be loaded. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The file could not be read.
    #[error("{}: cannot read the image: {source}", path.display())]
    Read {
        /// The image file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The bytes are not an image this build decodes, or it breaks the limits.
    #[error("{}: cannot decode the image: {message}", path.display())]
    Decode {
        /// The image file.
        path: PathBuf,
        /// What the decoder said.
        message: String,
    },
}

fn limits() -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(MAX_IMAGE_BYTES);
    limits
}

/// The size check every image passes before any pixel is decoded: each side within
/// [`MAX_IMAGE_SIDE`], the decoded RGBA within [`MAX_IMAGE_BYTES`].
fn check_size(w: u32, h: u32, path: &Path) -> Result<(), TextureError> {
    let fail = |message: String| {
        Err(TextureError::Decode {
            path: path.to_owned(),
            message,
        })
    };
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return fail(format!(
            "{w}×{h} is larger than {MAX_IMAGE_SIDE}×{MAX_IMAGE_SIDE}"
        ));
    }
    let bytes = u64::from(w) * u64::from(h) * 4;
    if bytes > MAX_IMAGE_BYTES {
        return fail(format!(
            "{w}×{h} would need {} MiB decoded, more than the {} MiB limit",
            bytes >> 20,
            MAX_IMAGE_BYTES >> 20
        ));
    }
    Ok(())
}

/// Decodes PNG or JPEG bytes into RGBA8 under the size limits; `path` names it in errors.
/// The header is read first, so a forged size is refused before anything is allocated.
pub fn decode(bytes: &[u8], path: &Path) -> Result<RgbaImage, TextureError> {
    let decode_error = |e: &dyn std::fmt::Display| TextureError::Decode {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let reader = || {
        ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| decode_error(&e))
    };
    let (w, h) = reader()?.into_dimensions().map_err(|e| decode_error(&e))?;
    check_size(w, h, path)?;
    let mut reader = reader()?;
    reader.limits(limits());
    let image = reader.decode().map_err(|e| decode_error(&e))?;
    Ok(image.into_rgba8())
}

/// The bytes of the image file at `path`, or of the image inside a glTF or GLB file that
/// it names (`model.glb#image0`, see [`crate::models::embedded_image`]).
fn file_bytes(path: &Path) -> Result<Vec<u8>, TextureError> {
    match crate::models::embedded_image(path) {
        Some((model, index)) => {
            crate::models::embedded_image_bytes(&model, index).map_err(|e| match e {
                crate::models::ModelError::Read { source, .. } => TextureError::Read {
                    path: path.to_owned(),
                    source,
                },
                crate::models::ModelError::Invalid { message, .. } => TextureError::Decode {
                    path: path.to_owned(),
                    message,
                },
            })
        }
        _ => std::fs::read(path).map_err(|source| TextureError::Read {
            path: path.to_owned(),
            source,
        }),
    }
}

/// Reads an image's header only: its size, or why it would fail to load.
pub fn probe(path: &Path) -> Result<(u32, u32), TextureError> {
    let decode_error = |e: &dyn std::fmt::Display| TextureError::Decode {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let (w, h) = if crate::models::embedded_image(path).is_some() {
        let bytes = file_bytes(path)?;
        ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| decode_error(&e))?
            .into_dimensions()
            .map_err(|e| decode_error(&e))?
    } else {
        ImageReader::open(path)
            .map_err(|source| TextureError::Read {
                path: path.to_owned(),
                source,
            })?
            .with_guessed_format()
            .map_err(|source| TextureError::Read {
                path: path.to_owned(),
                source,
            })?
            .into_dimensions()
            .map_err(|e| decode_error(&e))?
    };
    check_size(w, h, path)?;
    Ok((w, h))
}

/// The PNG bytes of a built-in texture (embedded in the binary).
#[must_use]
pub const fn builtin_png(texture: BuiltinTexture) -> &'static [u8] {
    match texture {
        BuiltinTexture::ContainerDiffuse => include_bytes!("../../assets/container_diffuse.png"),
        BuiltinTexture::ContainerSpecular => include_bytes!("../../assets/container_specular.png"),
        BuiltinTexture::ContainerEmission => include_bytes!("../../assets/container_emission.png"),
        BuiltinTexture::BrickColor => include_bytes!("../../assets/brick_color.png"),
        BuiltinTexture::BrickNormal => include_bytes!("../../assets/brick_normal.png"),
    }
}

/// The image of a map, or None for a flat colour. Relative file paths are resolved against
/// `preset_dir` (the current folder when None).
pub fn load_map(map: &Map, preset_dir: Option<&Path>) -> Result<Option<RgbaImage>, TextureError> {
    match map {
        Map::Flat(_) => Ok(None),
        Map::Builtin(b) => decode(builtin_png(*b), Path::new(b.asset_path())).map(Some),
        Map::File(path) => {
            let path = crate::scene::preset::resolve_map_path(path, preset_dir);
            decode(&file_bytes(&path)?, &path).map(Some)
        }
    }
}

/// sRGB electro-optical transfer: an encoded value in 0..1 to linear light.
#[must_use]
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The inverse: linear light in 0..1 to the sRGB-encoded value.
#[must_use]
pub fn linear_to_srgb(c: f64) -> f64 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// A texture with all its mip levels, level 0 first, down to 1×1.
#[derive(Clone, Debug)]
pub struct MipChain {
    /// The levels; level i is max(1, w >> i) × max(1, h >> i).
    pub levels: Vec<RgbaImage>,
    /// Whether the texels are sRGB-encoded (decoded before filtering) or plain.
    pub srgb: bool,
}

impl MipChain {
    /// Builds the chain by 2×2 box filtering (the last row or column of an odd level is
    /// dropped). With `srgb`, colour channels are averaged in linear light; alpha always
    /// linearly. Values are rounded to nearest.
    #[must_use]
    pub fn build(base: RgbaImage, srgb: bool) -> Self {
        let encoder = &*SRGB;
        let mut levels = vec![base];
        loop {
            let src = &levels[levels.len() - 1];
            if src.dimensions() == (1, 1) {
                break;
            }
            let next = half(src, srgb.then_some(encoder));
            levels.push(next);
        }
        Self { levels, srgb }
    }
}

/// The next level of `src`: each texel the mean of a 2×2 block (the last row or column of
/// an odd side left out, a side of 1 taken twice), colour channels averaged in linear light
/// with `srgb` (the encoder), rounded to nearest.
fn half(src: &RgbaImage, srgb: Option<&SrgbEncoder>) -> RgbaImage {
    let (w, h) = src.dimensions();
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let raw = src.as_raw();
    let at = |x: u32, y: u32| (y as usize * w as usize + x as usize) * 4;
    let mut out = Vec::with_capacity(nw as usize * nh as usize * 4);
    for y in 0..nh {
        let ys = [(2 * y).min(h - 1), (2 * y + 1).min(h - 1)];
        for x in 0..nw {
            let xs = [(2 * x).min(w - 1), (2 * x + 1).min(w - 1)];
            let block = [
                at(xs[0], ys[0]),
                at(xs[1], ys[0]),
                at(xs[0], ys[1]),
                at(xs[1], ys[1]),
            ];
            for c in 0..4 {
                let texels = block.map(|i| raw[i + c]);
                out.push(match srgb {
                    Some(encoder) if c < 3 => encoder.encode(
                        texels
                            .iter()
                            .map(|&b| encoder.decoded[usize::from(b)])
                            .sum::<f64>()
                            / 4.0,
                    ),
                    _ => ((texels.iter().map(|&b| u32::from(b)).sum::<u32>() + 2) / 4) as u8,
                });
            }
        }
    }
    RgbaImage::from_raw(nw, nh, out).expect("a level holds its texels")
}

/// The linear light of 8-bit sRGB code `code`.
#[must_use]
pub fn code_to_linear(code: u8) -> f64 {
    SRGB.decoded[usize::from(code)]
}

/// The sRGB codes' linear values, and linear light in 0..1 to the nearest code.
static SRGB: std::sync::LazyLock<SrgbEncoder> = std::sync::LazyLock::new(SrgbEncoder::new);

/// Steps of linear light by which [`SrgbEncoder`] starts its search.
const BUCKETS: usize = 4096;

/// Each sRGB code's linear value, and linear light in 0..1 to the nearest code,
/// `(linear_to_srgb(c) * 255).round()`, found among the codes' midpoints in linear light
/// instead of by a power per texel.
struct SrgbEncoder {
    /// Code b's linear value.
    decoded: [f64; 256],
    /// Code b + 1 from `midpoints[b]` on.
    midpoints: [f64; 255],
    /// The code of linear light k / BUCKETS (the midpoints below it).
    start: Vec<u8>,
}

impl SrgbEncoder {
    fn new() -> Self {
        let midpoints: [f64; 255] =
            std::array::from_fn(|b| srgb_to_linear((b as f64 + 0.5) / 255.0));
        Self {
            decoded: std::array::from_fn(|b| srgb_to_linear(b as f64 / 255.0)),
            midpoints,
            start: (0..=BUCKETS)
                .map(|k| midpoints.partition_point(|&m| m < k as f64 / BUCKETS as f64) as u8)
                .collect(),
        }
    }

    fn encode(&self, c: f64) -> u8 {
        let bucket = ((c * BUCKETS as f64) as usize).min(BUCKETS);
        let mut code = usize::from(self.start[bucket]);
        while self.midpoints.get(code).is_some_and(|&m| m < c) {
            code += 1;
        }
        // On a midpoint, give or take the power's rounding, the formula itself decides.
        let near = |i: usize| self.midpoints.get(i).is_some_and(|m| (m - c).abs() < 1e-12);
        if near(code) || code.checked_sub(1).is_some_and(near) {
            return (linear_to_srgb(c) * 255.0).round() as u8;
        }
        code as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_srgb_encoder_gives_the_formulas_code() {
        let formula = |c: f64| (linear_to_srgb(c) * 255.0).round() as u8;
        let encoder = &*SRGB;
        let to_linear = |b: u32| srgb_to_linear(f64::from(b) / 255.0);
        // Every mean of two codes (a 2×2 texel of two pairs), and the midpoints themselves.
        for a in 0..=255 {
            for b in 0..=255 {
                let mean = f64::midpoint(to_linear(a), to_linear(b));
                assert_eq!(encoder.encode(mean), formula(mean), "{a} {b}");
            }
        }
        for m in encoder.midpoints {
            for c in [m, m.next_up(), m.next_down()] {
                assert_eq!(encoder.encode(c), formula(c), "{c}");
            }
        }
        // The search's starting steps, and a little either side of each.
        for k in 0..=BUCKETS {
            let c = k as f64 / BUCKETS as f64;
            for c in [c, c.next_up(), c.next_down().max(0.0), c + 1e-7, c - 1e-7] {
                let c = c.clamp(0.0, 1.0);
                assert_eq!(encoder.encode(c), formula(c), "{c}");
            }
        }
    }

    #[test]
    fn builtin_textures_decode_at_their_sizes() {
        let sizes = [
            (BuiltinTexture::ContainerDiffuse, 512),
            (BuiltinTexture::ContainerSpecular, 500),
            (BuiltinTexture::ContainerEmission, 512),
        ];
        for (t, side) in sizes {
            let img = load_map(&Map::Builtin(t), None)
                .expect("decodes")
                .expect("is an image");
            assert_eq!(img.dimensions(), (side, side));
        }
    }

    #[test]
    fn mip_chain_goes_down_to_one_texel() {
        let base = RgbaImage::from_pixel(500, 500, image::Rgba([10, 20, 30, 255]));
        let chain = MipChain::build(base, false);
        let sizes: Vec<u32> = chain.levels.iter().map(RgbaImage::width).collect();
        assert_eq!(sizes, [500, 250, 125, 62, 31, 15, 7, 3, 1]);
        assert_eq!(chain.levels[8].get_pixel(0, 0).0, [10, 20, 30, 255]);
    }

    #[test]
    fn a_level_averages_each_2x2_block_and_drops_an_odd_last_column() {
        // 3×2: texel (2, y) is left out; the 2×2 block's channels round to nearest.
        let base = RgbaImage::from_fn(3, 2, |x, y| {
            image::Rgba([[1, 2, 200][x as usize], 10 * y as u8, 3, 255])
        });
        let chain = MipChain::build(base, false);
        assert_eq!(chain.levels[1].dimensions(), (1, 1));
        // (1 + 2 + 1 + 2) / 4 = 1.5 -> 2; (0 + 0 + 10 + 10) / 4 = 5; 3; 255.
        assert_eq!(chain.levels[1].get_pixel(0, 0).0, [2, 5, 3, 255]);
    }

    #[test]
    fn srgb_mips_average_in_linear_light() {
        let base = RgbaImage::from_fn(2, 1, |x, _| image::Rgba([if x == 0 { 0 } else { 255 }; 4]));
        let plain = MipChain::build(base.clone(), false);
        let srgb = MipChain::build(base, true);
        assert_eq!(plain.levels[1].get_pixel(0, 0)[0], 128);
        // Half of full linear light encodes to about 188.
        assert_eq!(srgb.levels[1].get_pixel(0, 0)[0], 188);
    }

    #[test]
    fn srgb_round_trip() {
        for i in 0..=100 {
            let x = f64::from(i) / 100.0;
            assert!((linear_to_srgb(srgb_to_linear(x)) - x).abs() < 1e-12);
        }
    }

    #[test]
    fn garbage_is_a_decode_error_naming_the_file() {
        let err = decode(b"not an image", Path::new("wood.png")).expect_err("garbage");
        assert!(
            err.to_string()
                .starts_with("wood.png: cannot decode the image")
        );
    }
}
