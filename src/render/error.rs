//! Why a frame could not be drawn: the one error type of the renderer's rooms, at the bottom
//! so that every room can return it.

use eframe::egui_wgpu::wgpu;

/// Why a frame could not be drawn.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RenderError {
    /// No adapter could be found or none matched.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the GPU device could not be created: {0}")]
    Device(String),
    /// A shader failed to compose or compile; the last good pipeline is kept.
    #[error("shader error: {0}")]
    Shader(String),
    /// The WGSL of a shader does not compile: where (in the shader file, not the composed
    /// text) and why.
    #[error("{file}:{line}:{column}: {message}{}", context.as_ref().map(|c| format!(" (in the {c})")).unwrap_or_default())]
    ShaderSource {
        /// The file in `shaders/`: "lighting.wgsl" or "globals.wgsl".
        file: &'static str,
        /// 1-based line in that file.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The compiler's message.
        message: String,
        /// Which composed shader failed ("specialised shader: sun, 4 point and 1 spot lights").
        context: Option<String>,
    },
    /// An image larger than the renderer's memory budget was asked for.
    #[error(
        "a {width}×{height} image needs {} MiB, more than the {} MiB allowed",
        bytes >> 20,
        budget >> 20
    )]
    TooLarge {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The memory it needs.
        bytes: u64,
        /// The budget ([`crate::render::Renderer::image_budget_bytes`]).
        budget: u64,
    },
    /// The GPU (or the host, for an image's buffer) ran out of memory.
    #[error("out of memory: {0}")]
    OutOfMemory(String),
    /// Waiting for the GPU or mapping a read-back buffer failed (a lost device, usually).
    #[error("reading the frame back failed: {0}")]
    ReadBack(String),
    /// Nothing has been rendered yet, so there is nothing to read or reload against.
    #[error("no frame has been rendered yet")]
    NoFrame,
    /// wgpu found what the frame recorded invalid (the picture would be wrong or blank).
    #[error("wgpu rejected the frame: {0}")]
    Validation(String),
    /// A pipeline the frame needs is still being made ready to draw (see `device::warmer`): drawing it
    /// now would stall the device's queue while the driver compiles. The caller keeps the
    /// frame it has and draws again when the warmer wakes it.
    #[error("the frame's pipelines are still being made ready")]
    NotReady,
    /// A target or pass was used for what it cannot do (a bug in the caller, not the user's).
    #[error("wrong target: {0}")]
    WrongTarget(String),
}

/// Runs `record` inside a validation error scope (this thread's): what wgpu finds invalid in
/// what it records and submits is [`RenderError::Validation`], never only a log line.
pub(crate) fn validated<T>(
    device: &wgpu::Device,
    record: impl FnOnce() -> Result<T, RenderError>,
) -> Result<T, RenderError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = record();
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(RenderError::Validation(e.to_string())),
        None => result,
    }
}
