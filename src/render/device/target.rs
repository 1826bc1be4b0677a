//! The offscreen target a frame is drawn into, and reading it back.
//!
//! A [`RenderTarget`] is a resolved colour texture (what the editor shows and what is saved),
//! an optional multisampled colour texture that resolves into it, and a Depth32Float buffer
//! with the same sample count. Display targets are `Rgba8Unorm` with an `Rgba8UnormSrgb`
//! view of the same memory: the classic look writes through the plain view, gamma-correct
//! output through the sRGB one, and egui shows the bytes either way. Float targets
//! (`Rgba32Float`, single-sampled) hold unclamped values for the NaN/Inf hunts; half-float
//! targets (`Rgba16Float`, 1 or 4 samples) hold the scene-linear frame of `render::passes::output`.

use image::RgbaImage;

use eframe::egui_wgpu::wgpu;

use crate::render::error::RenderError;

/// What a target stores.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetKind {
    /// 8-bit RGBA for showing and saving.
    Display,
    /// 32-bit float RGBA, unclamped (single-sampled only).
    Float,
    /// 16-bit float RGBA, unclamped, 1 or 4 samples (the counts WebGPU guarantees for it):
    /// the scene-linear frame.
    Half,
}

impl TargetKind {
    /// The colour format pipelines must write into a target of this kind, through its sRGB
    /// view or not.
    #[must_use]
    pub const fn format(self, srgb: bool) -> wgpu::TextureFormat {
        match (self, srgb) {
            (Self::Float, _) => wgpu::TextureFormat::Rgba32Float,
            (Self::Half, _) => wgpu::TextureFormat::Rgba16Float,
            (Self::Display, false) => wgpu::TextureFormat::Rgba8Unorm,
            (Self::Display, true) => wgpu::TextureFormat::Rgba8UnormSrgb,
        }
    }
}

/// The colour and depth textures of one frame size and sample count.
#[derive(Debug)]
pub struct RenderTarget {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Samples per pixel (1 means no MSAA).
    pub samples: u32,
    /// What it stores.
    pub kind: TargetKind,
    /// The resolved colour texture.
    pub color: wgpu::Texture,
    /// The plain (linear-bytes) view of [`Self::color`].
    pub view: wgpu::TextureView,
    /// The sRGB view of [`Self::color`] (display targets).
    pub srgb_view: Option<wgpu::TextureView>,
    msaa_texture: Option<wgpu::Texture>,
    msaa: Option<(wgpu::TextureView, Option<wgpu::TextureView>)>,
    depth: wgpu::TextureView,
}

/// The samples a half-float target has for `requested`: 4 from 4 up, else 1 (WebGPU
/// guarantees only these for `Rgba16Float`).
#[must_use]
pub const fn half_samples(requested: u32) -> u32 {
    if requested >= 4 { 4 } else { 1 }
}

/// The depth format of every target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Waits for the submitted work, maps `buffer` for reading and copies its bytes out.
pub(crate) fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
) -> Result<Vec<u8>, RenderError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::ReadBack(format!("waiting for the GPU: {e}")))?;
    rx.recv()
        .map_err(|e| RenderError::ReadBack(format!("the callback was lost: {e}")))?
        .map_err(|e| RenderError::ReadBack(format!("mapping the buffer: {e}")))?;
    let bytes = buffer
        .get_mapped_range(..)
        .map_err(|e| RenderError::ReadBack(format!("reading the buffer: {e}")))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

impl RenderTarget {
    /// Creates a target; `samples` must be one the adapter supports for the format (see
    /// `Renderer::supported_samples`).
    #[must_use]
    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        samples: u32,
        kind: TargetKind,
    ) -> Self {
        let (format, view_formats): (_, &[wgpu::TextureFormat]) = match kind {
            TargetKind::Display => (
                wgpu::TextureFormat::Rgba8Unorm,
                &[wgpu::TextureFormat::Rgba8UnormSrgb],
            ),
            TargetKind::Float => (wgpu::TextureFormat::Rgba32Float, &[]),
            TargetKind::Half => (wgpu::TextureFormat::Rgba16Float, &[]),
        };
        // The f32 targets are single-sampled; half float has 4 samples or 1.
        let samples = match kind {
            TargetKind::Display => samples.max(1),
            TargetKind::Half => half_samples(samples),
            TargetKind::Float => 1,
        };
        let size = wgpu::Extent3d {
            width: width.max(1),
            height: height.max(1),
            depth_or_array_layers: 1,
        };
        let texture = |label, sample_count, format, usage, view_formats| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let color = texture(
            "lightlab target colour",
            1,
            format,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats,
        );
        let view_of = |t: &wgpu::Texture, f: Option<wgpu::TextureFormat>, label| {
            t.create_view(&wgpu::TextureViewDescriptor {
                label: Some(label),
                format: f,
                ..Default::default()
            })
        };
        let view = view_of(&color, Some(format), "lightlab target view");
        let srgb_view = (kind == TargetKind::Display).then(|| {
            view_of(
                &color,
                Some(wgpu::TextureFormat::Rgba8UnormSrgb),
                "lightlab target sRGB view",
            )
        });
        let msaa = (samples > 1).then(|| {
            let t = texture(
                "lightlab target MSAA colour",
                samples,
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST,
                view_formats,
            );
            let plain = view_of(&t, Some(format), "lightlab MSAA view");
            let srgb = (kind == TargetKind::Display).then(|| {
                view_of(
                    &t,
                    Some(wgpu::TextureFormat::Rgba8UnormSrgb),
                    "lightlab MSAA sRGB view",
                )
            });
            (t, plain, srgb)
        });
        let (msaa_texture, msaa) = match msaa {
            Some((t, plain, srgb)) => (Some(t), Some((plain, srgb))),
            None => (None, None),
        };
        let depth = texture(
            "lightlab target depth",
            samples,
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            &[],
        );
        let depth = view_of(&depth, None, "lightlab depth view");
        Self {
            width: size.width,
            height: size.height,
            samples,
            kind,
            color,
            view,
            srgb_view,
            msaa_texture,
            msaa,
            depth,
        }
    }

    /// The texture the scene pass draws into: the multisampled one, or the colour itself.
    #[must_use]
    pub fn drawn_texture(&self) -> &wgpu::Texture {
        self.msaa_texture.as_ref().unwrap_or(&self.color)
    }

    /// The colour format pipelines must write for this target, through the sRGB view or not.
    #[must_use]
    pub fn format(&self, srgb: bool) -> wgpu::TextureFormat {
        self.kind.format(srgb)
    }

    /// The attachment views for a pass: (render-to view, resolve view), sRGB or plain.
    pub(crate) fn attachment(
        &self,
        srgb: bool,
    ) -> (&wgpu::TextureView, Option<&wgpu::TextureView>) {
        let srgb = srgb && self.kind == TargetKind::Display;
        let resolved = if srgb {
            self.srgb_view.as_ref().unwrap_or(&self.view)
        } else {
            &self.view
        };
        match &self.msaa {
            Some((plain, srgb_msaa)) => {
                let ms = if srgb {
                    srgb_msaa.as_ref().unwrap_or(plain)
                } else {
                    plain
                };
                (ms, Some(resolved))
            }
            None => (resolved, None),
        }
    }

    /// The depth view.
    pub(crate) fn depth_view(&self) -> &wgpu::TextureView {
        &self.depth
    }

    /// Copies the colour texture back, rows unpadded.
    fn read_bytes(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texel_size: u32,
    ) -> Result<Vec<u8>, RenderError> {
        let unpadded = self.width * texel_size;
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded = unpadded.div_ceil(align) * align;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lightlab read-back"),
            size: u64::from(padded) * u64::from(self.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("lightlab read-back"),
        });
        encoder.copy_texture_to_buffer(
            self.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let mapped = read_buffer(device, &buffer)?;
        let mut out = Vec::with_capacity((unpadded * self.height) as usize);
        for row in mapped.chunks(padded as usize) {
            out.extend_from_slice(&row[..unpadded as usize]);
        }
        Ok(out)
    }

    /// Reads a display target back as 8-bit RGBA.
    pub fn read_rgba8(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RgbaImage, RenderError> {
        if self.kind != TargetKind::Display {
            return Err(RenderError::WrongTarget(
                "read_rgba8 needs a display target".into(),
            ));
        }
        let bytes = self.read_bytes(device, queue, 4)?;
        RgbaImage::from_raw(self.width, self.height, bytes)
            .ok_or_else(|| RenderError::WrongTarget("the read-back has the wrong size".into()))
    }

    /// Reads a half-float target back as f32 RGBA per pixel, row by row (exactly: every half
    /// is an f32).
    pub fn read_f16(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        if self.kind != TargetKind::Half {
            return Err(RenderError::WrongTarget(
                "read_f16 needs a half-float target".into(),
            ));
        }
        let bytes = self.read_bytes(device, queue, 8)?;
        Ok(bytes
            .chunks_exact(8)
            .map(|c| {
                let f = |i: usize| half_to_f32(u16::from_le_bytes([c[i], c[i + 1]]));
                [f(0), f(2), f(4), f(6)]
            })
            .collect())
    }

    /// Reads a float target back: RGBA f32 per pixel, row by row.
    pub fn read_f32(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        if self.kind != TargetKind::Float {
            return Err(RenderError::WrongTarget(
                "read_f32 needs a float target".into(),
            ));
        }
        let bytes = self.read_bytes(device, queue, 16)?;
        Ok(bytes
            .chunks_exact(16)
            .map(|c| {
                let f = |i: usize| f32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
                [f(0), f(4), f(8), f(12)]
            })
            .collect())
    }
}

/// An IEEE 754 binary16 value as f32 (exact).
#[must_use]
pub fn half_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 == 0 { 1.0 } else { -1.0 };
    let exp = i32::from((h >> 10) & 0x1f);
    let mant = f32::from(h & 0x3ff);
    sign * match exp {
        0 => mant * (2f32).powi(-24),
        31 if mant == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        e => (1.0 + mant / 1024.0) * (2f32).powi(e - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::half_to_f32;

    #[test]
    fn halves_convert_exactly() {
        assert_eq!(half_to_f32(0x3c00), 1.0);
        assert_eq!(half_to_f32(0xc000), -2.0);
        assert_eq!(half_to_f32(0x7bff), 65504.0);
        assert_eq!(half_to_f32(0x0001), 2f32.powi(-24));
        assert_eq!(half_to_f32(0x3555), 0.333_251_95);
        assert!(half_to_f32(0x7c00).is_infinite());
        assert!(half_to_f32(0x7e00).is_nan());
    }
}
