//! A GPU without a window: [`Gpu::new`] picks an adapter (by name when asked; otherwise the
//! first of Vulkan, Metal, DX12, GL, preferring real GPUs over software ones), creates a device
//! with the adapter's own limits (so 16k textures work where the adapter has them) and the
//! timestamp feature where offered, and logs uncaptured wgpu errors.

use std::time::{Duration, Instant};

use eframe::egui_wgpu::wgpu;

use crate::render::error::RenderError;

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
}

/// Logs wgpu errors nobody captured (every object is labelled, so the log says which).
pub fn install_error_handler(device: &wgpu::Device) {
    device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| {
        log::error!("wgpu: {e}");
    }));
}
