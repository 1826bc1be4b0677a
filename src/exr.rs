//! Writing scene-linear frames as OpenEXR: single-part scanline files, uncompressed, with
//! R, G and B channels in half or full float.
//!
//! The format is the one OpenEXR's "Technical Introduction" and file layout document give:
//! the magic number and version, a header of typed attributes (`channels`, `compression`,
//! `dataWindow`, `displayWindow`, `lineOrder`, `pixelAspectRatio`, `screenWindowCenter`,
//! `screenWindowWidth`), a table of scanline offsets and one chunk per scanline with each
//! channel's values in turn (channels in alphabetical order: B, G, R). Uncompressed files are
//! read by every EXR reader; the tests check them with OpenEXR's own tools (Debian's
//! `openexr`, which CI installs). Files are written atomically.

use std::io;
use std::path::Path;

/// The value type of a file's channels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// IEEE 754 binary16: 11 significant bits, up to 65504 (the renderer's own precision).
    #[default]
    Half,
    /// IEEE 754 binary32.
    Float,
}

impl Precision {
    /// The pixel type OpenEXR's header names (1 HALF, 2 FLOAT).
    const fn pixel_type(self) -> i32 {
        match self {
            Self::Half => 1,
            Self::Float => 2,
        }
    }

    /// Bytes per value.
    const fn size(self) -> usize {
        match self {
            Self::Half => 2,
            Self::Float => 4,
        }
    }
}

/// f32 to binary16, rounded to nearest even; beyond 65504 it saturates (the renderer never
/// writes more), NaN stays NaN.
#[must_use]
pub fn f32_to_half(x: f32) -> u16 {
    let bits = x.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let exp = ((bits >> 23) & 0xff) as i32;
    let mant = bits & 0x007f_ffff;
    if exp == 0xff {
        return sign | if mant == 0 { 0x7c00 } else { 0x7e00 };
    }
    let e = exp - 127 + 15;
    if e >= 31 {
        return sign | 0x7bff;
    }
    if e <= 0 {
        // A subnormal half (or zero): shift the full significand into place.
        if e < -10 {
            return sign;
        }
        let m = mant | 0x0080_0000;
        let shift = (14 - e) as u32;
        let half = 1u32 << (shift - 1);
        let rounded = m + half - 1 + ((m >> shift) & 1);
        return sign | (rounded >> shift) as u16;
    }
    let rounded = mant + 0x0fff + ((mant >> 13) & 1);
    let value = ((e as u32) << 10) + (rounded >> 13);
    if value >= 0x7c00 {
        sign | 0x7bff
    } else {
        sign | value as u16
    }
}

fn attribute(out: &mut Vec<u8>, name: &str, kind: &str, value: &[u8]) {
    out.extend_from_slice(name.as_bytes());
    out.push(0);
    out.extend_from_slice(kind.as_bytes());
    out.push(0);
    out.extend_from_slice(&(value.len() as i32).to_le_bytes());
    out.extend_from_slice(value);
}

fn i32s(values: &[i32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The whole file of an RGB image (`pixels` row by row from the top, linear values).
#[must_use]
pub fn encode(width: u32, height: u32, pixels: &[[f32; 3]], precision: Precision) -> Vec<u8> {
    let (w, h) = (width.max(1) as usize, height.max(1) as usize);
    let mut out = Vec::new();
    out.extend_from_slice(&20_000_630i32.to_le_bytes());
    out.extend_from_slice(&2i32.to_le_bytes());
    let mut channels = Vec::new();
    for name in ["B", "G", "R"] {
        channels.extend_from_slice(name.as_bytes());
        channels.push(0);
        channels.extend_from_slice(&precision.pixel_type().to_le_bytes());
        // pLinear and three reserved bytes, then x and y sampling.
        channels.extend_from_slice(&[0, 0, 0, 0]);
        channels.extend_from_slice(&i32s(&[1, 1]));
    }
    channels.push(0);
    attribute(&mut out, "channels", "chlist", &channels);
    attribute(&mut out, "compression", "compression", &[0]);
    let window = i32s(&[0, 0, w as i32 - 1, h as i32 - 1]);
    attribute(&mut out, "dataWindow", "box2i", &window);
    attribute(&mut out, "displayWindow", "box2i", &window);
    attribute(&mut out, "lineOrder", "lineOrder", &[0]);
    attribute(&mut out, "pixelAspectRatio", "float", &1f32.to_le_bytes());
    let centre: Vec<u8> = [0f32, 0.0].iter().flat_map(|v| v.to_le_bytes()).collect();
    attribute(&mut out, "screenWindowCenter", "v2f", &centre);
    attribute(&mut out, "screenWindowWidth", "float", &1f32.to_le_bytes());
    out.push(0);
    let line_bytes = w * 3 * precision.size();
    let table_start = out.len();
    let first_chunk = table_start + 8 * h;
    for y in 0..h {
        let offset = (first_chunk + y * (8 + line_bytes)) as u64;
        out.extend_from_slice(&offset.to_le_bytes());
    }
    for y in 0..h {
        out.extend_from_slice(&(y as i32).to_le_bytes());
        out.extend_from_slice(&(line_bytes as i32).to_le_bytes());
        let row = &pixels[y * w..(y + 1) * w];
        // Channel order B, G, R: indices 2, 1, 0.
        for c in [2, 1, 0] {
            for p in row {
                match precision {
                    Precision::Half => out.extend_from_slice(&f32_to_half(p[c]).to_le_bytes()),
                    Precision::Float => out.extend_from_slice(&p[c].to_le_bytes()),
                }
            }
        }
    }
    out
}

/// Writes an RGB image as OpenEXR at `path`, atomically.
pub fn save(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[f32; 3]],
    precision: Precision,
) -> io::Result<()> {
    if pixels.len() != width as usize * height as usize {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} pixels for a {width}×{height} image", pixels.len()),
        ));
    }
    let bytes = encode(width, height, pixels, precision);
    crate::atomic_write::write_atomic_with(path, |w| w.write_all(&bytes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::device::target::half_to_f32;

    #[test]
    fn halves_round_to_nearest_even_and_round_trip() {
        for (x, h) in [
            (1.0, 0x3c00),
            (-2.0, 0xc000),
            (65504.0, 0x7bff),
            (1e9, 0x7bff),
            (2f32.powi(-24), 0x0001),
            (0.0, 0x0000),
            // 1 + 2^-11 is halfway between 1 and the next half: ties to even (1).
            (1.0 + 2f32.powi(-11), 0x3c00),
            (1.0 + 3.0 * 2f32.powi(-11), 0x3c02),
        ] {
            assert_eq!(f32_to_half(x), h, "{x}");
        }
        // Every finite half survives the trip through f32.
        for h in (0u16..0x7c00).step_by(7) {
            assert_eq!(f32_to_half(half_to_f32(h)), h);
        }
        assert!(half_to_f32(f32_to_half(f32::NAN)).is_nan());
    }

    #[test]
    fn the_layout_has_the_offsets_the_chunks_are_at() {
        let pixels = vec![[0.5, 0.25, 2.0]; 6];
        for precision in [Precision::Half, Precision::Float] {
            let bytes = encode(3, 2, &pixels, precision);
            assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01]);
            let header_end = bytes.len() - 2 * 8 - 2 * (8 + 3 * 3 * precision.size());
            let offset = u64::from_le_bytes(
                bytes[header_end..header_end + 8]
                    .try_into()
                    .unwrap_or_default(),
            );
            let chunk = offset as usize;
            assert_eq!(&bytes[chunk..chunk + 4], &0i32.to_le_bytes());
            // The first value of line 0 is B = 2.0.
            let first = &bytes[chunk + 8..chunk + 8 + precision.size()];
            match precision {
                Precision::Half => assert_eq!(first, &f32_to_half(2.0).to_le_bytes()),
                Precision::Float => assert_eq!(first, &2f32.to_le_bytes()),
            }
        }
    }
}
