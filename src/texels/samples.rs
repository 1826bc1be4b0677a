//! Small images of every kind, and a forged one, for the tests and the fuzz corpus.

use std::io::Cursor;

/// A PNG written directly with the png crate (for colour types `image` does not write).
fn raw_png(
    (width, height): (u32, u32),
    depth: png::BitDepth,
    color: png::ColorType,
    data: &[u8],
    palette: Option<Vec<u8>>,
) -> Vec<u8> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(color);
        encoder.set_depth(depth);
        if let Some(p) = palette {
            encoder.set_palette(p);
        }
        let written = encoder
            .write_header()
            .and_then(|mut w| w.write_image_data(data));
        if written.is_err() {
            return Vec::new();
        }
    }
    bytes
}

/// Small encoded images of every kind the loader must accept, for tests and the fuzz corpus:
/// 1×1, odd sizes, grey, grey+alpha, 1-bit grey, 16-bit, palette and JPEG.
#[must_use]
pub fn sample_images() -> Vec<(&'static str, Vec<u8>)> {
    use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, LumaA, Rgb, Rgba};
    let encode = |img: DynamicImage, format: ImageFormat| {
        let mut bytes = Vec::new();
        img.write_to(&mut Cursor::new(&mut bytes), format)
            .map(|()| bytes)
            .unwrap_or_default()
    };
    let png = |img: DynamicImage| encode(img, ImageFormat::Png);
    let mut out = vec![
        (
            "1x1 rgba",
            png(DynamicImage::ImageRgba8(ImageBuffer::from_pixel(
                1,
                1,
                Rgba([200, 100, 50, 255]),
            ))),
        ),
        (
            "3x5 rgb",
            png(DynamicImage::ImageRgb8(ImageBuffer::from_fn(
                3,
                5,
                |x, y| Rgb([x as u8 * 80, y as u8 * 50, 7]),
            ))),
        ),
        (
            "7x3 grey",
            png(DynamicImage::ImageLuma8(ImageBuffer::from_fn(
                7,
                3,
                |x, y| Luma([(x * 30 + y * 9) as u8]),
            ))),
        ),
        (
            "5x5 grey+alpha",
            png(DynamicImage::ImageLumaA8(ImageBuffer::from_fn(
                5,
                5,
                |x, _| LumaA([x as u8 * 50, 128]),
            ))),
        ),
        (
            "4x3 16-bit rgb",
            png(DynamicImage::ImageRgb16(ImageBuffer::from_fn(
                4,
                3,
                |x, y| Rgb([x as u16 * 9000, y as u16 * 20_000, 65_535]),
            ))),
        ),
        (
            "9x7 jpeg",
            encode(
                DynamicImage::ImageRgb8(ImageBuffer::from_fn(9, 7, |x, y| {
                    Rgb([x as u8 * 25, y as u8 * 30, 90])
                })),
                ImageFormat::Jpeg,
            ),
        ),
    ];
    out.push((
        "6x2 palette",
        raw_png(
            (6, 2),
            png::BitDepth::Eight,
            png::ColorType::Indexed,
            &[0, 1, 2, 2, 1, 0, 1, 1, 0, 0, 2, 2],
            Some(vec![255, 0, 0, 0, 255, 0, 0, 0, 255]),
        ),
    ));
    out.push((
        "8x2 1-bit grey",
        raw_png(
            (8, 2),
            png::BitDepth::One,
            png::ColorType::Grayscale,
            &[0b1010_1010, 0b0101_0101],
            None,
        ),
    ));
    out
}

/// The bytes of a PNG that claims to be `width`×`height` but holds almost no data: what a
/// decompression bomb or a forged header looks like to a decoder.
#[must_use]
pub fn header_only_png(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = 0xFFFF_FFFF_u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let chunk = |kind: &[u8; 4], data: &[u8]| {
        let mut c = (data.len() as u32).to_be_bytes().to_vec();
        let mut body = kind.to_vec();
        body.extend_from_slice(data);
        c.extend_from_slice(&body);
        c.extend_from_slice(&crc32(&body).to_be_bytes());
        c
    };
    let mut ihdr = width.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(chunk(b"IHDR", &ihdr));
    // A few bytes of zlib data that would inflate to far more than they are.
    png.extend(chunk(
        b"IDAT",
        &[
            0x78, 0x9c, 0xed, 0xc1, 0x01, 0x0d, 0x00, 0x00, 0x00, 0xc2, 0xa0,
        ],
    ));
    png.extend(chunk(b"IEND", &[]));
    png
}
