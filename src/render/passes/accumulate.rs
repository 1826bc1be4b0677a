//! Refinement: a picture that converges to the f64 reference's n×n supersampling while
//! nothing changes.
//!
//! Sample k of a refinement (0-based) draws the scene single-sampled into a half-float frame
//! with the projection shifted by [`jitter`]`(k, n)` (the k-th of the reference's n×n
//! sub-pixel centres, in an order whose first 4 and 16 samples spread as 2×2 and 4×4 grids),
//! its maps' level of detail biased by −log2(n) (each sample filters 1/n of the pixel
//! across, as a reference ray does). `shaders/accumulate.wgsl` folds it into the running mean
//! of the samples before (f32, two targets in turn), and the output pass
//! (`render::passes::output`) writes the mean into the display target. After n² samples the mean
//! holds exactly the reference's sample positions. At Clamp and 0 EV each sample is clamped
//! to [0, 1] before it is averaged, as the classic path's MSAA resolve averages clamped
//! samples; any other output averages the light and transforms the mean, as the reference
//! does.

use eframe::egui_wgpu::wgpu;
use glam::{DMat4, DVec3};

use super::output::OutputSource;
use crate::render::device::fullscreen;
use crate::render::device::resources::Resources;
use crate::render::device::target::{RenderTarget, TargetKind};
use crate::render::shaders::ACCUMULATE_WGSL;

/// Samples per axis of a full refinement (8×8 = 64 frames, the reference's 8×8 rays).
pub const GRID: u32 = 8;

/// The sub-pixel offset of sample `k` of an n×n grid (n a power of two), in pixels from the
/// pixel's centre (x right, y down). The cells are visited in bit-reversed order along each
/// axis, so each first 4^m samples spread as a 2^m × 2^m grid, and each axis's cells are
/// then renumbered ([`centred`]) so that those first samples are centred on the pixel too (a
/// first 2×2 of an 8×8 grid at cells 2 and 5, not 0 and 4, which would shift the picture a
/// fifth of a pixel).
#[must_use]
pub fn jitter(k: u32, n: u32) -> (f64, f64) {
    let bits = n.max(1).trailing_zeros();
    let (mut i, mut j) = (0u32, 0u32);
    for b in 0..bits {
        i |= ((k >> (2 * b)) & 1) << (bits - 1 - b);
        j |= ((k >> (2 * b + 1)) & 1) << (bits - 1 - b);
    }
    let (i, j) = (centred(i, n), centred(j, n));
    let n = f64::from(n.max(1));
    (
        (f64::from(i) + 0.5) / n - 0.5,
        (f64::from(j) + 0.5) / n - 0.5,
    )
}

/// The cell of bit-reversed index `v` along an axis of `n` cells: a permutation whose first
/// 2 and 4 entries (in bit-reversed order 0, 4, 2, 6, …) are centred on the axis's middle.
#[must_use]
pub const fn centred(v: u32, n: u32) -> u32 {
    match n {
        4 => [1, 0, 2, 3][(v & 3) as usize],
        8 => [2, 1, 0, 3, 5, 4, 7, 6][(v & 7) as usize],
        _ => v,
    }
}

/// The projection's shift for a sub-pixel offset in a `width`×`height` frame: clip-space x
/// and y move by 2·offset/size (y flipped: framebuffer y runs down).
#[must_use]
pub fn jitter_transform((dx, dy): (f64, f64), width: u32, height: u32) -> DMat4 {
    DMat4::from_translation(DVec3::new(
        2.0 * dx / f64::from(width.max(1)),
        -2.0 * dy / f64::from(height.max(1)),
        0.0,
    ))
}

/// The accumulation pass's uniform.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Params {
    pub(crate) weight: f32,
    pub(crate) clamp01: u32,
    pub(crate) pad: [f32; 2],
}

/// One renderer's refinement: the jittered frame, the two means, their passes.
#[derive(Debug)]
pub struct Refinement {
    /// The jittered sample (half float, one sample per pixel).
    pub(crate) frame: RenderTarget,
    /// The running mean, written into each in turn (f32).
    pub(crate) means: [RenderTarget; 2],
    /// Accumulating into means[i] reads means[1 − i] and the frame.
    pub(crate) groups: [wgpu::BindGroup; 2],
    /// The output pass over means[i].
    pub(crate) outputs: [OutputSource; 2],
    pub(crate) params: wgpu::Buffer,
    pub(crate) pipeline: wgpu::RenderPipeline,
}

impl Refinement {
    pub(crate) fn new(res: &Resources, width: u32, height: u32) -> Self {
        let device = &res.device;
        let frame = RenderTarget::new(device, width, height, 1, TargetKind::Half);
        let means = [0, 1].map(|_| RenderTarget::new(device, width, height, 1, TargetKind::Float));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lightlab accumulate layout"),
            entries: &[
                fullscreen::texture_entry(0),
                fullscreen::texture_entry(1),
                fullscreen::uniform_entry(2),
            ],
        });
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lightlab accumulate params"),
            size: std::mem::size_of::<Params>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = |into: usize| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("lightlab accumulate bind group"),
                layout: &layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&means[1 - into].view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&frame.view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: params.as_entire_binding(),
                    },
                ],
            })
        };
        let groups = [group(0), group(1)];
        let outputs = [0, 1].map(|i| OutputSource::new(device, &res.output, &means[i].view));
        let pipeline = accumulate_pipeline(device, &layout);
        Self {
            frame,
            means,
            groups,
            outputs,
            params,
            pipeline,
        }
    }

    pub(crate) fn fits(&self, width: u32, height: u32) -> bool {
        (self.frame.width, self.frame.height) == (width.max(1), height.max(1))
    }
}

fn accumulate_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("lightlab accumulate.wgsl"),
        source: wgpu::ShaderSource::Wgsl(ACCUMULATE_WGSL.into()),
    });
    fullscreen::pipeline(
        device,
        "lightlab accumulate pipeline",
        &module,
        layout,
        wgpu::TextureFormat::Rgba32Float,
        &[],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jitter_visits_every_cell_once_and_spreads_each_prefix() {
        let n = GRID;
        let mut seen = std::collections::HashSet::new();
        for k in 0..n * n {
            let (x, y) = jitter(k, n);
            assert!(x.abs() < 0.5 && y.abs() < 0.5);
            assert!(seen.insert(((x * 16.0) as i32, (y * 16.0) as i32)), "{k}");
        }
        // The first 4 samples lie one in each quadrant, the first 16 one in each 4×4 cell.
        for (count, cells) in [(4u32, 2.0), (16, 4.0)] {
            let mut cells_seen = std::collections::HashSet::new();
            for k in 0..count {
                let (x, y) = jitter(k, n);
                let cell = (((x + 0.5) * cells) as i32, ((y + 0.5) * cells) as i32);
                assert!(cells_seen.insert(cell), "prefix {count}, sample {k}");
            }
        }
        // Each whole 2^m × 2^m prefix is centred on the pixel.
        for count in [4u32, 16, 64] {
            let (sx, sy) = (0..count)
                .map(|k| jitter(k, n))
                .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
            assert!(
                sx.abs() < 1e-12 && sy.abs() < 1e-12,
                "prefix {count}: {sx} {sy}"
            );
        }
        // One sample is the pixel centre; 4 on a 2×2 grid are the reference's 2×2 rays.
        assert_eq!(jitter(0, 1), (0.0, 0.0));
        let mut four: Vec<(f64, f64)> = (0..4).map(|k| jitter(k, 2)).collect();
        four.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        assert_eq!(
            four,
            [(-0.25, -0.25), (-0.25, 0.25), (0.25, -0.25), (0.25, 0.25)]
        );
    }
}
