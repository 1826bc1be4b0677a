//! The shaders: the WGSL files of `shaders/`, the lighting shader's composition and keys
//! ([`compose`]), and the structs the shaders read, mirrored byte for byte ([`gpu_types`]).

pub mod compose;
pub mod gpu_types;

/// The output pass's shader, before its constants are filled in ([`output_wgsl`]).
pub const OUTPUT_WGSL: &str = include_str!("../../../shaders/output.wgsl");

/// The output pass's shader with the constants it shares with the reference
/// ([`crate::tone`]).
#[must_use]
pub fn output_wgsl() -> String {
    crate::tone::fill(OUTPUT_WGSL)
}

/// Refinement's accumulation shader.
pub const ACCUMULATE_WGSL: &str = include_str!("../../../shaders/accumulate.wgsl");

/// The supersampled frame's box-filter downsample.
pub const DOWNSAMPLE_WGSL: &str = include_str!("../../../shaders/downsample.wgsl");
