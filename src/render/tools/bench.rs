//! Frame timing: how long the GPU takes per frame of a configuration.
//!
//! Each frame is recorded, submitted and waited for. Where the device has timestamp queries
//! the pass is bracketed by two of them (GPU time); the wall time from submit to completion
//! is always measured too. Warm-up frames (the first builds the pipeline and uploads
//! textures) are not counted. Timings are reported, never asserted.

use std::time::Instant;

use eframe::egui_wgpu::wgpu;

use crate::render::device::target::{RenderTarget, TargetKind};
use crate::render::error::RenderError;
use crate::render::frame::Renderer;
use crate::render::shaders::compose::ShaderMode;
use crate::scene::{MAX_POINT_LIGHTS, Scene};

/// One configuration to time.
#[derive(Clone, Debug)]
pub struct BenchConfig {
    /// What varies, for the table.
    pub label: String,
    /// The scene.
    pub scene: Scene,
    /// Frame width.
    pub width: u32,
    /// Frame height.
    pub height: u32,
    /// MSAA samples (clamped to what the adapter has).
    pub samples: u32,
    /// Shader specialisation.
    pub mode: ShaderMode,
    /// Back faces culled and containers sorted (the renderer's default; false: as the classic
    /// program draws).
    pub cull_and_sort: bool,
    /// Each frame changes one light (its diffuse colour), as a slider drag does, and the
    /// renderer re-shades only that light (timed from submit to completion).
    pub edit_light: bool,
    /// What the frame is drawn into (default the 8-bit display target).
    pub target: TargetKind,
}

impl BenchConfig {
    /// `scene` at `width`×`height`, one sample, specialised, culled and sorted, into the
    /// display target: the configuration every other varies one thing of.
    #[must_use]
    pub fn plain(label: String, scene: Scene, (width, height): (u32, u32)) -> Self {
        Self {
            label,
            scene,
            width,
            height,
            samples: 1,
            mode: ShaderMode::Specialized,
            cull_and_sort: true,
            edit_light: false,
            target: TargetKind::Display,
        }
    }
}

/// Per-frame times of one configuration, in milliseconds.
#[derive(Clone, Debug)]
pub struct BenchResult {
    /// The configuration's label.
    pub label: String,
    /// Frame size.
    pub size: (u32, u32),
    /// Samples actually used.
    pub samples: u32,
    /// GPU time per frame from timestamp queries (empty without them).
    pub gpu_ms: Vec<f64>,
    /// Wall time per frame from submit to completion.
    pub wall_ms: Vec<f64>,
    /// CPU time to prepare each frame (scene conversion and uploads).
    pub prepare_ms: Vec<f64>,
    /// Time to build the pipeline on the first frame.
    pub pipeline_build_ms: f64,
}

/// The scene-linear path (shaded into half float, then the output pass: AgX at +1 EV) at
/// each size and with MSAA 4, beside the 8-bit path with MSAA 4.
fn linear_configs(scene: &Scene, sizes: &[(u32, u32)], (w, h): (u32, u32)) -> Vec<BenchConfig> {
    let config = |label: &str, scene: &Scene, size: (u32, u32), samples| BenchConfig {
        label: label.into(),
        scene: scene.clone(),
        width: size.0,
        height: size.1,
        samples,
        mode: ShaderMode::Specialized,
        cull_and_sort: true,
        edit_light: false,
        target: TargetKind::Display,
    };
    let mut linear = scene.clone();
    linear.render.output.view_transform = crate::scene::ViewTransform::Agx;
    linear.render.output.exposure_ev = 1.0;
    let mut out: Vec<BenchConfig> = sizes
        .iter()
        .map(|&sz| config("scene, float path (AgX +1 EV)", &linear, sz, 1))
        .collect();
    out.push(config("MSAA 4, 8-bit path", scene, (w, h), 4));
    out.push(config("MSAA 4, float path (AgX +1 EV)", &linear, (w, h), 4));
    out
}

/// `n` point lights spread through the classic scene's volume (a low-discrepancy pattern),
/// coloured like the scene's first point light.
#[must_use]
pub fn with_point_lights(scene: &Scene, n: usize) -> Scene {
    let mut s = scene.clone();
    let template = scene.point_lights.first().cloned().unwrap_or_default();
    s.point_lights = (0..n)
        .map(|i| {
            let f = |k: f64| (i as f64 * k).fract() as f32;
            crate::scene::PointLight {
                name: format!("Point light {i}"),
                position: [
                    -4.0 + 8.0 * f(0.618_034),
                    -3.5 + 7.0 * f(0.381_966),
                    -13.0 + 15.0 * f(0.723_607),
                ],
                ..template.clone()
            }
        })
        .collect();
    s
}

/// The configurations `lightlab bench` times: the scene at each size (or only `size`),
/// each shader mode, 0 to 64 point lights, and MSAA 1 against 4, the last three at `size`
/// (default 1280×720), then the most point lights and 1000 instanced containers. All at
/// MSAA 1 unless MSAA is what varies.
#[must_use]
pub fn standard_configs(scene: &Scene, size: Option<(u32, u32)>) -> Vec<BenchConfig> {
    let sizes = size.map_or_else(|| vec![(800, 600), (1280, 720), (1920, 1080)], |s| vec![s]);
    let (w, h) = size.unwrap_or((1280, 720));
    let config = |label: String, scene: Scene, size: (u32, u32), samples, mode| BenchConfig {
        samples,
        mode,
        ..BenchConfig::plain(label, scene, size)
    };
    let mut out: Vec<BenchConfig> = sizes
        .iter()
        .map(|&sz| {
            config(
                "scene".into(),
                scene.clone(),
                sz,
                1,
                ShaderMode::Specialized,
            )
        })
        .collect();
    out.extend(edit_configs(scene, &sizes));
    out.push(BenchConfig {
        cull_and_sort: false,
        ..config(
            "scene, drawn as the classic program (no culling, file order)".into(),
            scene.clone(),
            (w, h),
            1,
            ShaderMode::Specialized,
        )
    });
    out.extend(linear_configs(scene, &sizes, (w, h)));
    // The bare targets a scene-linear frame could use, against the 8-bit one (1 sample).
    for (kind, label) in [
        (TargetKind::Half, "scene into Rgba16Float"),
        (TargetKind::Float, "scene into Rgba32Float"),
    ] {
        for &sz in &sizes {
            out.push(BenchConfig {
                target: kind,
                ..config(label.into(), scene.clone(), sz, 1, ShaderMode::Specialized)
            });
        }
    }
    for mode in ShaderMode::ALL {
        out.push(config(
            format!("shader: {}", mode.label()),
            scene.clone(),
            (w, h),
            1,
            mode,
        ));
    }
    for n in [0, 1, 4, 16, 64] {
        out.push(config(
            format!("{n} point lights"),
            with_point_lights(scene, n),
            (w, h),
            1,
            ShaderMode::Specialized,
        ));
    }
    for samples in [1, 4] {
        out.push(config(
            format!("MSAA {samples}"),
            scene.clone(),
            (w, h),
            samples,
            ShaderMode::Specialized,
        ));
    }
    out.push(config(
        format!("{MAX_POINT_LIGHTS} point lights (the most)"),
        with_point_lights(scene, MAX_POINT_LIGHTS),
        (w, h),
        1,
        ShaderMode::Specialized,
    ));
    out.extend(many_light_configs((w, h)));
    out.extend(crowd_configs(scene, (w, h)));
    out
}

/// A thousand containers, and the same crowd as spheres of 32 segments (992 triangles each,
/// a million in all), all instanced.
fn crowd_configs(scene: &Scene, size: (u32, u32)) -> Vec<BenchConfig> {
    let crowd = crate::scene::extremes::extreme_cases()
        .into_iter()
        .find(|c| c.name == "thousand_containers")
        .map_or_else(|| scene.clone(), |c| c.scene);
    let mut spheres = crowd.clone();
    for o in &mut spheres.objects {
        o.shape = crate::scene::Shape::Sphere { segments: 32 };
    }
    [
        ("1000 containers (instanced)", crowd),
        ("1000 spheres of 1k triangles (instanced)", spheres),
    ]
    .map(|(label, scene)| BenchConfig::plain(label.into(), scene, size))
    .into()
}

/// "Edit one light" at each size, without MSAA and with 4 samples (the editor's default): a
/// slider's frames, re-shading only that light.
fn edit_configs(scene: &Scene, sizes: &[(u32, u32)]) -> Vec<BenchConfig> {
    sizes
        .iter()
        .flat_map(|&size| {
            [(1, ""), (4, ", MSAA 4")].map(|(samples, label)| BenchConfig {
                samples,
                edit_light: true,
                ..BenchConfig::plain(
                    format!("edit one light (re-shade){label}"),
                    scene.clone(),
                    size,
                )
            })
        })
        .collect()
}

/// The many-lights preset with light culling off and at its default.
fn many_light_configs(size: (u32, u32)) -> Vec<BenchConfig> {
    let Some(many) = crate::scene::preset::builtin("many_lights").and_then(|p| p.scene().ok())
    else {
        return Vec::new();
    };
    let mut unculled = many.clone();
    unculled.render.light_cull_steps = 0.0;
    [
        (
            "many lights (128 lamps, 400 containers): culling off",
            unculled,
        ),
        (
            "many lights (128 lamps, 400 containers): culling 0.5 step",
            many,
        ),
    ]
    .into_iter()
    .map(|(label, scene)| BenchConfig::plain(label.into(), scene, size))
    .collect()
}

/// The `q`-quantile (0..1) of `v` by nearest rank; NaN for an empty slice.
#[must_use]
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let i = ((q * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1;
    s[i]
}

impl BenchResult {
    /// The frame times that count: GPU timestamps where present, else wall time.
    #[must_use]
    pub fn frame_ms(&self) -> &[f64] {
        if self.gpu_ms.is_empty() {
            &self.wall_ms
        } else {
            &self.gpu_ms
        }
    }

    /// Median frame time.
    #[must_use]
    pub fn median(&self) -> f64 {
        quantile(self.frame_ms(), 0.5)
    }

    /// 90th percentile frame time.
    #[must_use]
    pub fn p90(&self) -> f64 {
        quantile(self.frame_ms(), 0.9)
    }
}

/// Times `frames` frames of `config` (after `warmup` uncounted ones).
pub fn run(
    renderer: &mut Renderer,
    config: &BenchConfig,
    warmup: u32,
    frames: u32,
) -> Result<BenchResult, RenderError> {
    let samples = renderer.supported_samples(config.samples);
    let target = RenderTarget::new(
        renderer.device(),
        config.width,
        config.height,
        samples,
        config.target,
    );
    let old = (renderer.mode, renderer.savings);
    renderer.mode = config.mode;
    renderer.savings.cull_and_sort = config.cull_and_sort;
    let result = if config.edit_light {
        time_edits(renderer, config, &target, warmup, frames)
    } else {
        time_frames(renderer, config, &target, warmup, frames)
    };
    (renderer.mode, renderer.savings) = old;
    result
}

/// Two timestamp queries around a frame's GPU work, where the device has them.
#[derive(Debug)]
pub struct GpuTimer(super::frame_timer::Stamps);

impl GpuTimer {
    /// A timer, or None when the device has no timestamp queries.
    #[must_use]
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        super::frame_timer::Stamps::new(device, queue).map(Self)
    }

    /// Timestamp writes for a pass: at its beginning (`begin`), at its end (`end`), or both.
    #[must_use]
    pub fn writes(&self, begin: bool, end: bool) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.0.set,
            beginning_of_pass_write_index: begin.then_some(0),
            end_of_pass_write_index: end.then_some(1),
        }
    }

    /// Copies the timestamps out at the end of the frame's encoder.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.resolve(encoder);
    }

    /// The time between the two timestamps of the last submitted frame, in milliseconds.
    pub fn read_ms(&self, device: &wgpu::Device) -> Result<f64, RenderError> {
        Ok(read_timestamps(device, &self.0.read)? * self.0.period_ns / 1e6)
    }
}

/// Waits for the queue to finish, returning the wall time since `start` in milliseconds.
pub fn wait_ms(device: &wgpu::Device, start: Instant) -> Result<f64, RenderError> {
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::ReadBack(format!("waiting for a frame: {e}")))?;
    Ok(start.elapsed().as_secs_f64() * 1e3)
}

fn time_frames(
    renderer: &mut Renderer,
    config: &BenchConfig,
    target: &RenderTarget,
    warmup: u32,
    frames: u32,
) -> Result<BenchResult, RenderError> {
    let device = renderer.device().clone();
    let queue = renderer.queue().clone();
    let timer = GpuTimer::new(&device, &queue);
    let mut result = BenchResult {
        label: config.label.clone(),
        size: (config.width, config.height),
        samples: target.samples,
        gpu_ms: Vec::new(),
        wall_ms: Vec::new(),
        prepare_ms: Vec::new(),
        pipeline_build_ms: 0.0,
    };
    for frame in 0..warmup + frames {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("lightlab bench frame"),
        });
        let info = renderer.encode(
            &config.scene,
            target,
            &mut encoder,
            glam::DMat4::IDENTITY,
            None,
            timer.as_ref().map(|t| t.writes(true, true)),
        )?;
        if let Some(t) = &timer {
            t.resolve(&mut encoder);
        }
        let start = Instant::now();
        queue.submit([encoder.finish()]);
        let wall = wait_ms(&device, start)?;
        if frame == 0 {
            result.pipeline_build_ms = info.pipeline_build_time.as_secs_f64() * 1e3;
        }
        let gpu = timer.as_ref().map(|t| t.read_ms(&device)).transpose()?;
        if frame >= warmup {
            result.wall_ms.push(wall);
            result
                .prepare_ms
                .push(info.prepare_time.as_secs_f64() * 1e3);
            if let Some(g) = gpu {
                result.gpu_ms.push(g);
            }
        }
    }
    Ok(result)
}

/// Times frames that each change one light (the first point light's diffuse colour, else the
/// first spotlight's), re-shading only it; wall time from submit to completion.
fn time_edits(
    renderer: &mut Renderer,
    config: &BenchConfig,
    target: &RenderTarget,
    warmup: u32,
    frames: u32,
) -> Result<BenchResult, RenderError> {
    let device = renderer.device().clone();
    let mut result = BenchResult {
        label: config.label.clone(),
        size: (config.width, config.height),
        samples: target.samples,
        gpu_ms: Vec::new(),
        wall_ms: Vec::new(),
        prepare_ms: Vec::new(),
        pipeline_build_ms: 0.0,
    };
    let was = renderer.reshade_edits;
    renderer.reshade_edits = true;
    let mut scene = config.scene.clone();
    for frame in 0..warmup + frames {
        let k = 1.0 + 0.01 * (frame % 50) as f32;
        if let Some(p) = scene.point_lights.first_mut() {
            p.colors.diffuse = config.scene.point_lights[0].colors.diffuse.map(|c| c * k);
        } else if let Some(s) = scene.spot_lights.first_mut() {
            s.colors.diffuse = config.scene.spot_lights[0].colors.diffuse.map(|c| c * k);
        }
        let start = Instant::now();
        let info = renderer.render(&scene, target);
        let wall = wait_ms(&device, start);
        let (info, wall) = match (info, wall) {
            (Ok(i), Ok(w)) => (i, w),
            (Err(e), _) | (_, Err(e)) => {
                renderer.reshade_edits = was;
                return Err(e);
            }
        };
        if frame >= warmup {
            result.wall_ms.push(wall);
            result
                .prepare_ms
                .push(info.prepare_time.as_secs_f64() * 1e3);
        }
    }
    renderer.reshade_edits = was;
    Ok(result)
}

/// The difference of the two timestamps in `read`, in ticks.
fn read_timestamps(device: &wgpu::Device, read: &wgpu::Buffer) -> Result<f64, RenderError> {
    let bytes = crate::render::device::target::read_buffer(device, read)?;
    let stamp = |i: usize| {
        bytes
            .get(i * 8..i * 8 + 8)
            .and_then(|b| b.try_into().ok())
            .map_or(0, u64::from_le_bytes)
    };
    Ok(stamp(1).saturating_sub(stamp(0)) as f64)
}

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn quantiles_by_nearest_rank() {
        let v = [5.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.9), 5.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
