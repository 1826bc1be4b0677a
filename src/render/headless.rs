//! A GPU without a window, and whole images of any size from it.
//!
//! [`Gpu::new`] picks an adapter (by name when asked; otherwise the first of Vulkan, Metal,
//! DX12, GL, preferring real GPUs over software ones), creates a device with the adapter's
//! own limits (so 16k textures work where the adapter has them) and the timestamp feature
//! where offered, and logs uncaptured wgpu errors. [`render_image`] draws a scene at any size
//! by splitting it into tiles that fit the adapter's texture limit (and a memory budget),
//! each through the same [`Renderer::encode`] with an off-centre projection.

use std::time::{Duration, Instant};

use image::RgbaImage;

use super::target::{RenderTarget, TargetKind};
use super::{RenderError, Renderer, tile_transform, wgpu};
use crate::scene::Scene;

/// An adapter, its device and queue.
#[derive(Debug)]
pub struct Gpu {
    /// The instance the adapter came from.
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// The queue.
    pub queue: wgpu::Queue,
    /// Name, backend and driver of the adapter.
    pub info: wgpu::AdapterInfo,
    /// How long instance, adapter and device creation took.
    pub startup: Duration,
}

fn backend_rank(b: wgpu::Backend) -> u8 {
    match b {
        wgpu::Backend::Vulkan => 0,
        wgpu::Backend::Metal => 1,
        wgpu::Backend::Dx12 => 2,
        wgpu::Backend::Gl => 3,
        _ => 4,
    }
}

fn device_rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

/// One line describing an adapter: name, backend, driver.
#[must_use]
pub fn describe(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {} {})",
        info.name, info.backend, info.driver, info.driver_info
    )
}

/// Whether `adapter` can view a texture in a format other than its own (sRGB of Rgba8Unorm),
/// which lightlab's frames need.
#[must_use]
pub fn views_formats(adapter: &wgpu::Adapter) -> bool {
    adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::VIEW_FORMATS)
}

/// The MSAA sample counts the adapter supports for the display format and depth.
#[must_use]
pub fn sample_counts(adapter: &wgpu::Adapter) -> Vec<u32> {
    let color = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba8Unorm);
    let srgb = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba8UnormSrgb);
    let depth = adapter.get_texture_format_features(super::target::DEPTH_FORMAT);
    [1, 2, 4, 8, 16]
        .into_iter()
        .filter(|&n| {
            color.flags.sample_count_supported(n)
                && srgb.flags.sample_count_supported(n)
                && depth.flags.sample_count_supported(n)
        })
        .collect()
}

impl Gpu {
    /// Opens an adapter without a window. `name` picks the first adapter whose name
    /// contains it (case-insensitive).
    pub fn new(name: Option<&str>) -> Result<Self, RenderError> {
        Self::with_limits(name, None)
    }

    /// [`Gpu::new`] with the device limited to `limits` (None: all the adapter offers), e.g.
    /// to try what a smaller GPU would do.
    pub fn with_limits(
        name: Option<&str>,
        limits: Option<wgpu::Limits>,
    ) -> Result<Self, RenderError> {
        let start = Instant::now();
        // Vulkan, Metal and DX12 first; GL only when none of them has an adapter (or when
        // WGPU_BACKEND asks for it), which also keeps EGL's start-up noise away.
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        let chosen = descriptor.backends;
        descriptor.backends = chosen & wgpu::Backends::PRIMARY;
        let mut instance = wgpu::Instance::new(descriptor);
        let mut adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        if adapters.is_empty() && chosen.contains(wgpu::Backends::GL) {
            let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            descriptor.backends = wgpu::Backends::GL;
            instance = wgpu::Instance::new(descriptor);
            adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        }
        let names: Vec<String> = adapters.iter().map(|a| describe(&a.get_info())).collect();
        if let Some(name) = name {
            let wanted = name.to_lowercase();
            adapters.retain(|a| a.get_info().name.to_lowercase().contains(&wanted));
            if adapters.is_empty() {
                return Err(RenderError::NoAdapter(format!(
                    "none is named like {name:?}; found: {}",
                    if names.is_empty() {
                        "none".to_owned()
                    } else {
                        names.join("; ")
                    }
                )));
            }
        }
        // lightlab's frames view an Rgba8Unorm texture as sRGB; an adapter that cannot
        // (wgpu's GL backend) would draw blank frames.
        let lacking: Vec<String> = adapters
            .iter()
            .filter(|a| !views_formats(a))
            .map(|a| describe(&a.get_info()))
            .collect();
        adapters.retain(views_formats);
        if adapters.is_empty() && !lacking.is_empty() {
            return Err(RenderError::NoAdapter(format!(
                "{} cannot view a texture in another format (wgpu's VIEW_FORMATS: an sRGB view \
                 of an Rgba8Unorm texture), which lightlab's frames need; a Vulkan driver can \
                 (on Linux without a GPU: apt-get install mesa-vulkan-drivers)",
                lacking.join("; ")
            )));
        }
        adapters.sort_by_key(|a| {
            let i = a.get_info();
            (backend_rank(i.backend), device_rank(i.device_type))
        });
        let adapter = adapters.into_iter().next().ok_or_else(|| {
            RenderError::NoAdapter(
                "wgpu found no adapter (on Linux without a GPU, install Mesa's lavapipe: \
                 apt-get install mesa-vulkan-drivers)"
                    .to_owned(),
            )
        })?;
        let info = adapter.get_info();
        let required_features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("lightlab device"),
            required_features,
            required_limits: limits.unwrap_or_else(|| adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(format!("{}: {e}", describe(&info))))?;
        install_error_handler(&device);
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
            info,
            startup: start.elapsed(),
        })
    }

    /// A renderer on this GPU.
    #[must_use]
    pub fn renderer(&self) -> Renderer {
        Renderer::new(
            self.device.clone(),
            self.queue.clone(),
            sample_counts(&self.adapter),
        )
    }
}

/// Logs wgpu errors nobody captured (every object is labelled, so the log says which).
pub fn install_error_handler(device: &wgpu::Device) {
    device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| {
        log::error!("wgpu: {e}");
    }));
}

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
    let forced = renderer.linear.always;
    renderer.linear.always = true;
    let result = for_each_tile(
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
    );
    renderer.linear.always = forced;
    result.map(|()| out)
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
            super::validated(&device, || {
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
