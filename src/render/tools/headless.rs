//! Whole images of any size, and timed frames, from a renderer (a device without a window:
//! [`crate::render::device::gpu::Gpu`]). [`render_image`] draws a scene at any size by
//! splitting it into tiles that fit the adapter's texture limit (and a memory budget), each
//! through the same [`Renderer::encode`] with an off-centre projection.

use std::time::Duration;

use image::RgbaImage;

use eframe::egui_wgpu::wgpu;
use glam::DMat4;

use crate::render::device::target::{RenderTarget, TargetKind};
use crate::render::error::RenderError;
use crate::render::frame::Renderer;
use crate::scene::Scene;

/// The largest tile side used for big frames: bounded by the adapter and by memory
/// (a 4096² MSAA×4 tile already needs about 0.5 GiB of colour and depth).
#[must_use]
pub fn tile_side(device: &wgpu::Device) -> u32 {
    device.limits().max_texture_dimension_2d.min(4096)
}

/// Draws `scene` at `width`×`height` with `samples` MSAA and reads it back, in tiles where
/// the frame is larger than [`tile_side`]; `progress(done, total)` is called after each tile.
pub fn render_image(
    renderer: &mut Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
    samples: u32,
    progress: &mut dyn FnMut(u32, u32),
) -> Result<RgbaImage, RenderError> {
    let side = tile_side(renderer.device());
    render_image_in_tiles(renderer, scene, (width, height), samples, side, progress)
}

/// [`render_image`] with tiles of at most `side`×`side` pixels.
pub fn render_image_in_tiles(
    renderer: &mut Renderer,
    scene: &Scene,
    (width, height): (u32, u32),
    samples: u32,
    side: u32,
    progress: &mut dyn FnMut(u32, u32),
) -> Result<RgbaImage, RenderError> {
    let buffer = image_buffer::<u8>(renderer, width, height, 4)?;
    let mut out = RgbaImage::from_raw(width, height, buffer)
        .ok_or_else(|| RenderError::WrongTarget("image buffer has the wrong size".into()))?;
    for_each_tile(
        renderer,
        scene,
        (width, height),
        (samples, side),
        progress,
        &mut |r, t, x0, y0| {
            let pixels = t.read_rgba8(r.device(), r.queue())?;
            image::imageops::replace(&mut out, &pixels, i64::from(x0), i64::from(y0));
            Ok(())
        },
    )?;
    Ok(out)
}

/// The scene-linear frame of `scene` (what the float target holds before the output pass:
/// mean radiance per pixel, RGB), in tiles like [`render_image_in_tiles`]; the exposure
/// and view transform do not apply.
pub fn render_linear_in_tiles(
    renderer: &mut Renderer,
    scene: &Scene,
    (width, height): (u32, u32),
    samples: u32,
    side: u32,
    progress: &mut dyn FnMut(u32, u32),
) -> Result<Vec<[f32; 3]>, RenderError> {
    let mut out = image_buffer::<[f32; 3]>(renderer, width, height, 12)?;
    for_each_linear_tile(
        renderer,
        scene,
        (width, height),
        (samples, side),
        progress,
        &mut |r, _, x0, y0| {
            let linear = r
                .linear_frame()
                .ok_or_else(|| RenderError::WrongTarget("no float frame was drawn".into()))?;
            let pixels = linear.read_f16(r.device(), r.queue())?;
            let w = linear.width as usize;
            for (row, line) in pixels.chunks(w).enumerate() {
                let start = (y0 as usize + row) * width as usize + x0 as usize;
                for (o, p) in out[start..start + w].iter_mut().zip(line) {
                    *o = [p[0], p[1], p[2]];
                }
            }
            Ok(())
        },
    )?;
    Ok(out)
}

/// A 16-bit picture of `scene`: each tile's scene-linear frame through the output pass into a
/// float target (the pass the display target's 8 bits come from), rounded to 16 bits.
pub fn render_picture16_in_tiles(
    renderer: &mut Renderer,
    scene: &Scene,
    (width, height): (u32, u32),
    samples: u32,
    side: u32,
    progress: &mut dyn FnMut(u32, u32),
) -> Result<image::ImageBuffer<image::Rgba<u16>, Vec<u16>>, RenderError> {
    let mut out = image_buffer::<u16>(renderer, width, height, 8)?;
    let mut picture: Option<RenderTarget> = None;
    let output = scene.sanitized().render.output;
    for_each_linear_tile(
        renderer,
        scene,
        (width, height),
        (samples, side),
        progress,
        &mut |r, tile, x0, y0| {
            let p = match &mut picture {
                Some(p) if (p.width, p.height) == (tile.width, tile.height) => p,
                slot => slot.insert(RenderTarget::new(
                    r.device(),
                    tile.width,
                    tile.height,
                    1,
                    TargetKind::Float,
                )),
            };
            r.linear_picture_into(p, &output)?;
            let pixels = p.read_f32(r.device(), r.queue())?;
            let w = p.width as usize;
            for (row, line) in pixels.chunks(w).enumerate() {
                let start = ((y0 as usize + row) * width as usize + x0 as usize) * 4;
                for (o, v) in out[start..start + w * 4].chunks_mut(4).zip(line) {
                    for c in 0..4 {
                        o[c] = to_u16(v[c]);
                    }
                }
            }
            Ok(())
        },
    )?;
    image::ImageBuffer::from_raw(width, height, out)
        .ok_or_else(|| RenderError::WrongTarget("a 16-bit picture of the wrong size".into()))
}

/// A picture's value in [0, 1] as a 16-bit channel.
#[must_use]
pub fn to_u16(v: f32) -> u16 {
    (v.clamp(0.0, 1.0) * 65535.0).round() as u16
}

/// A zeroed buffer of `width`×`height` values of `bytes_per_pixel`, within the renderer's
/// image budget.
fn image_buffer<T: Clone + Default>(
    renderer: &Renderer,
    width: u32,
    height: u32,
    bytes_per_pixel: u64,
) -> Result<Vec<T>, RenderError> {
    let bytes = u64::from(width) * u64::from(height) * bytes_per_pixel;
    if bytes > renderer.image_budget_bytes {
        return Err(RenderError::TooLarge {
            width,
            height,
            bytes,
            budget: renderer.image_budget_bytes,
        });
    }
    let len = (bytes / std::mem::size_of::<T>().max(1) as u64) as usize;
    let mut buffer: Vec<T> = Vec::new();
    buffer
        .try_reserve_exact(len)
        .map_err(|e| RenderError::OutOfMemory(format!("a {width}×{height} image: {e}")))?;
    buffer.resize(len, T::default());
    Ok(buffer)
}

/// [`for_each_tile`] with every tile drawn through the scene-linear frame (whatever the
/// scene's output), the renderer's own setting put back after.
fn for_each_linear_tile(
    renderer: &mut Renderer,
    scene: &Scene,
    size: (u32, u32),
    tiles: (u32, u32),
    progress: &mut dyn FnMut(u32, u32),
    take: &mut TakeTile<'_>,
) -> Result<(), RenderError> {
    let forced = renderer.linear.always;
    renderer.linear.always = true;
    let result = for_each_tile(renderer, scene, size, tiles, progress, take);
    renderer.linear.always = forced;
    result
}

/// What [`for_each_tile`] hands each tile to: the renderer, the tile's target, its corner.
type TakeTile<'a> = dyn FnMut(&Renderer, &RenderTarget, u32, u32) -> Result<(), RenderError> + 'a;

/// Draws `scene` tile by tile (at most `side`×`side` each, `samples` per pixel) and hands
/// each tile's target and its corner to `take`.
fn for_each_tile(
    renderer: &mut Renderer,
    scene: &Scene,
    (width, height): (u32, u32),
    (samples, side): (u32, u32),
    progress: &mut dyn FnMut(u32, u32),
    take: &mut TakeTile<'_>,
) -> Result<(), RenderError> {
    let side = side.max(1);
    let samples = renderer.supported_samples(samples);
    let (cols, rows) = (width.div_ceil(side), height.div_ceil(side));
    let full_aspect = f64::from(width) / f64::from(height);
    let mut target: Option<RenderTarget> = None;
    for row in 0..rows {
        for col in 0..cols {
            let (x0, y0) = (col * side, row * side);
            let (w, h) = (side.min(width - x0), side.min(height - y0));
            if target
                .as_ref()
                .is_none_or(|t| t.width != w || t.height != h)
            {
                target = Some(RenderTarget::new(
                    renderer.device(),
                    w,
                    h,
                    samples,
                    TargetKind::Display,
                ));
            }
            let Some(t) = target.as_ref() else {
                continue;
            };
            let mut encoder =
                renderer
                    .device()
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("lightlab tile"),
                    });
            let tile = tile_transform(width, height, x0, y0, w, h);
            let device = renderer.device().clone();
            let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
            crate::render::error::validated(&device, || {
                renderer.encode(scene, t, &mut encoder, tile, Some(full_aspect), None)?;
                renderer.queue().submit([encoder.finish()]);
                Ok(())
            })?;
            if let Some(e) = pollster::block_on(scope.pop()) {
                return Err(RenderError::OutOfMemory(format!("the GPU: {e}")));
            }
            take(renderer, t, x0, y0)?;
            progress(row * cols + col + 1, rows * cols);
        }
    }
    Ok(())
}

/// A frame and what it cost: the median of `frames` timed renders (after one untimed, so
/// pipelines and textures are built), GPU timestamps where the device has them.
#[derive(Debug)]
pub struct TimedFrame {
    /// The last frame, read back.
    pub image: RgbaImage,
    /// The median scene time.
    pub median: Duration,
    /// Whether the times are GPU timestamps (else wall time from submission to done).
    pub gpu: bool,
}

/// Renders `scene` at `width`×`height` with `samples` MSAA `frames + 1` times into one target,
/// timing all but the first, and reads the last frame back.
pub fn timed_frame(
    renderer: &mut Renderer,
    scene: &Scene,
    (width, height): (u32, u32),
    samples: u32,
    frames: u32,
) -> Result<TimedFrame, RenderError> {
    let target = RenderTarget::new(
        renderer.device(),
        width,
        height,
        samples,
        TargetKind::Display,
    );
    renderer.render(scene, &target)?;
    let mut timer = super::frame_timer::FrameTimer::new(renderer.device(), renderer.queue());
    let mut times = Vec::new();
    let mut gpu = timer.has_timestamps();
    for _ in 0..frames.max(1) {
        timer.begin();
        renderer.render(scene, &target)?;
        timer.end();
        let reading = loop {
            renderer
                .device()
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| RenderError::ReadBack(format!("waiting for the GPU: {e}")))?;
            if let Some(t) = timer.poll() {
                break t;
            }
        };
        gpu &= reading.gpu.is_some();
        times.push(reading.scene());
    }
    times.sort();
    let image = target.read_rgba8(renderer.device(), renderer.queue())?;
    Ok(TimedFrame {
        image,
        median: times[times.len() / 2],
        gpu,
    })
}

/// The NDC transform that makes a projection draw only the tile (x0, y0, w, h) of a
/// `full_w`×`full_h` frame (pixels, y down), so large frames can be drawn piece by piece.
#[must_use]
pub fn tile_transform(full_w: u32, full_h: u32, x0: u32, y0: u32, w: u32, h: u32) -> DMat4 {
    let (fw, fh) = (f64::from(full_w), f64::from(full_h));
    let (x0, y0, w, h) = (f64::from(x0), f64::from(y0), f64::from(w), f64::from(h));
    let sx = fw / w;
    let sy = fh / h;
    let tx = (fw - 2.0 * x0 - w) / w;
    let ty = (2.0 * y0 + h - fh) / h;
    DMat4::from_cols_array(&[
        sx, 0.0, 0.0, 0.0, //
        0.0, sy, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        tx, ty, 0.0, 1.0,
    ])
}
