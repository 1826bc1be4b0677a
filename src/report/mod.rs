//! The accuracy/cost report: every rendering configuration placed by its error against a
//! converged f64 reference and by what it costs on the GPU.
//!
//! [`run`] renders a converged reference (n×n supersampled, checked against 2n×2n), then
//! for each configuration (MSAA counts, supersampling, shader variants, output encodings)
//! times frames ([`crate::render::tools::bench::GpuTimer`]) and measures the last frame's error over
//! all pixels and over edge pixels ([`crate::reference::compare`]). [`precision`] separately
//! measures the shading arithmetic alone. [`write`](fn@write) produces `report.md`, `report.json` and
//! `report.png` (error against time, Pareto front drawn, [`chart`]).

pub mod chart;
pub mod precision;

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use serde::Serialize;

use crate::reference::compare::{ErrorStats, Region, compare_rgba8, expected_8bit, stats_of};
use crate::reference::{self, FrameOptions, ReferenceFrame};
use crate::render::passes::downsample::Downsampler;
use crate::render::tools::bench::{GpuTimer, quantile, wait_ms};
use crate::render::{RenderError, RenderTarget, Renderer, ShaderMode, TargetKind, wgpu};
use crate::scene::{OutputEncoding, Scene, ViewTransform};

/// What to measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReportOptions {
    /// Frame size.
    pub size: (u32, u32),
    /// The small version: fewer frames and a smaller precision table.
    pub quick: bool,
}

impl ReportOptions {
    /// Counted frames per configuration.
    #[must_use]
    pub const fn frames(&self) -> u32 {
        if self.quick { 8 } else { 40 }
    }

    /// Rays per pixel along each axis of the reference's first pass, and where a pixel has
    /// not settled ([`reference::Refine`]).
    #[must_use]
    pub const fn reference_samples(&self) -> (u32, u32) {
        (8, 16)
    }
}

/// Why a report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The scene's maps could not be loaded.
    #[error(transparent)]
    Texture(#[from] crate::texels::TextureError),
    /// A configuration's output encoding has no reference frame (a bug in the spec list).
    #[error("no reference frame for {0:?} output")]
    MissingReference(OutputEncoding),
    /// Stopped before it finished (the user cancelled it).
    #[error("the report was cancelled")]
    Cancelled,
    /// A report file could not be written.
    #[error("{}: cannot write the report: {source}", path.display())]
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
}

/// The converged reference of one output encoding.
#[derive(Clone, Debug, Serialize)]
pub struct ReferenceInfo {
    /// "classic" or "gamma-correct".
    pub output: String,
    /// Rays per pixel along each axis.
    pub samples: u32,
    /// Rays per pixel along each axis where a pixel had not settled.
    pub check_samples: u32,
    /// The share of pixels shaded again with `check_samples` (not settled, or on an edge).
    pub refined_share: f64,
    /// RMSE between the first pass (n×n everywhere) and the refined frame over all pixels
    /// (8-bit units).
    pub difference_all: f64,
    /// The same over edge pixels.
    pub difference_edges: f64,
    /// The tolerance `difference_all` must meet: half the smallest RMSE of the configurations
    /// measured against this reference (so the reference's own error cannot decide a ranking).
    pub tolerance: f64,
    /// Whether it met it.
    pub converged: bool,
    /// Seconds the reference and its check took on the CPU.
    pub seconds: f64,
}

/// One measured configuration.
#[derive(Clone, Debug, Serialize)]
pub struct ConfigRow {
    /// What it is.
    pub label: String,
    /// MSAA samples.
    pub msaa: u32,
    /// Supersampling factor per axis (1 = none).
    pub supersample: u32,
    /// Shader specialisation.
    pub shader: String,
    /// Output encoding.
    pub output: String,
    /// Median GPU time per frame, ms.
    pub gpu_median_ms: f64,
    /// 90th percentile GPU time per frame, ms.
    pub gpu_p90_ms: f64,
    /// Where the times come from: "GPU timestamps" or "wall time".
    pub timing: String,
    /// Median CPU time to prepare a frame (scene conversion, uniform and instance uploads), ms.
    pub prepare_ms: f64,
    /// Error over all pixels.
    pub all: ErrorStats,
    /// Error over edge pixels.
    pub edges: ErrorStats,
    /// Whether no other configuration of the same output is both faster and more accurate
    /// (RMSE over all pixels; each output is measured against its own reference).
    pub pareto: bool,
    /// Refinement frames averaged (0: one frame). A refinement takes the reference's own
    /// sample positions, so it converges on the reference, error and all: it does not
    /// count when the reference's convergence is judged.
    pub refined_frames: u32,
}

/// A whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The preset's name.
    pub preset: String,
    /// The adapter.
    pub adapter: String,
    /// Frame size.
    pub size: (u32, u32),
    /// The quick version?
    pub quick: bool,
    /// The references, one per output encoding.
    pub references: Vec<ReferenceInfo>,
    /// The configurations.
    pub configs: Vec<ConfigRow>,
    /// Shading arithmetic alone, per scene.
    pub precision: Vec<precision::PrecisionRow>,
}

/// A configuration to measure.
#[derive(Clone, Debug)]
struct Spec {
    label: String,
    msaa: u32,
    supersample: u32,
    mode: ShaderMode,
    output: OutputEncoding,
    /// Light culling's budget in steps (None: the scene's own).
    cull_steps: Option<f32>,
    /// The view transform and exposure (None: Clamp at 0 EV, the classic picture).
    look: Option<(ViewTransform, f32)>,
    /// Drawn through the half-float frame and the output pass even at Clamp and 0 EV.
    float_path: bool,
    /// Refinement: this many jittered frames on the 8×8 grid, timed together (0: none).
    refine: u32,
    /// Every sphere drawn with this many segments (None: its own), against the reference's
    /// true spheres.
    segments: Option<u32>,
    /// Every normal map left out (its tangent frames and sampling too), against the
    /// reference's relief: what the normal maps cost and what they give.
    flat_normals: bool,
}

impl Spec {
    /// The specialised shader at `msaa`, the classic output, everything else the scene's.
    fn plain(label: String, msaa: u32) -> Self {
        Self {
            label,
            msaa,
            supersample: 1,
            mode: ShaderMode::Specialized,
            output: OutputEncoding::Classic,
            cull_steps: None,
            look: None,
            float_path: false,
            refine: 0,
            segments: None,
            flat_normals: false,
        }
    }

    /// `scene` with this configuration's output and culling.
    fn scene(&self, scene: &Scene) -> Scene {
        let mut output = crate::scene::Output::from(self.output);
        if let Some((t, ev)) = self.look {
            output.view_transform = t;
            output.exposure_ev = ev;
        }
        let mut materials = scene.materials.clone();
        if self.flat_normals {
            for m in &mut materials {
                m.normal_map = crate::scene::Map::Flat([0.0; 3]);
            }
        }
        let mut objects = scene.objects.clone();
        if let Some(n) = self.segments {
            for o in &mut objects {
                if let crate::scene::Shape::Sphere { segments } = &mut o.shape {
                    *segments = n;
                }
            }
        }
        Scene {
            render: crate::scene::RenderOptions {
                output,
                light_cull_steps: self.cull_steps.unwrap_or(scene.render.light_cull_steps),
                ..scene.render.clone()
            },
            objects,
            materials,
            ..scene.clone()
        }
    }
}

fn output_label(o: OutputEncoding) -> &'static str {
    match o {
        OutputEncoding::Classic => "classic",
        OutputEncoding::GammaCorrect => "gamma-correct",
    }
}

/// The output a configuration's error is measured in: its encoding, and its transform where
/// it has one (each such output has its own Pareto front).
fn spec_output_label(spec: &Spec) -> String {
    match spec.look {
        Some((t, ev)) => format!("{}, {} {ev:+.0} EV", output_label(spec.output), t.label()),
        None => output_label(spec.output).to_owned(),
    }
}

/// The scene-linear configurations: Clamp through the float frame, AgX +1 EV, and idle
/// refinement after 4, 16 and 64 frames at Clamp and at AgX.
fn linear_specs(sample_counts: &[u32]) -> Vec<Spec> {
    let msaa = if sample_counts.contains(&4) { 4 } else { 1 };
    let base = |label: String| Spec::plain(label, msaa);
    let agx = Some((ViewTransform::Agx, 1.0));
    let mut out = vec![
        Spec {
            float_path: true,
            ..base(format!("float path (half), MSAA {msaa}"))
        },
        Spec {
            look: agx,
            ..base(format!("AgX +1 EV, MSAA {msaa}"))
        },
    ];
    for (look, what) in [(None, ""), (agx, ", AgX +1 EV")] {
        for frames in [4, 16, 64] {
            out.push(Spec {
                look,
                refine: frames,
                ..base(format!("refined, {frames} frames{what}"))
            });
        }
    }
    out
}

fn specs(sample_counts: &[u32], scene: &Scene, quick: bool) -> Vec<Spec> {
    let spec = |label: String, msaa, supersample, mode, output| Spec {
        supersample,
        mode,
        output,
        ..Spec::plain(label, msaa)
    };
    let classic = OutputEncoding::Classic;
    let mut out: Vec<Spec> = [1, 2, 4, 8]
        .into_iter()
        .filter(|n| sample_counts.contains(n))
        .map(|n| spec(format!("MSAA {n}"), n, 1, ShaderMode::Specialized, classic))
        .collect();
    for k in [2, 3] {
        out.push(spec(
            format!("supersampling {k}×{k}"),
            1,
            k,
            ShaderMode::Specialized,
            classic,
        ));
    }
    out.push(spec(
        "general shader, MSAA 1".into(),
        1,
        1,
        ShaderMode::General,
        classic,
    ));
    out.push(spec(
        "overrides shader, MSAA 1".into(),
        1,
        1,
        ShaderMode::Overrides,
        classic,
    ));
    for (label, steps) in [
        ("MSAA 1, no light culling", 0.0),
        ("MSAA 1, light culling 2 steps", 2.0),
    ] {
        out.push(Spec {
            cull_steps: Some(steps),
            ..spec(label.into(), 1, 1, ShaderMode::Specialized, classic)
        });
    }
    let gamma = OutputEncoding::GammaCorrect;
    out.push(spec(
        "gamma-correct, MSAA 1".into(),
        1,
        1,
        ShaderMode::Specialized,
        gamma,
    ));
    if sample_counts.contains(&4) {
        out.push(spec(
            "gamma-correct, MSAA 4".into(),
            4,
            1,
            ShaderMode::Specialized,
            gamma,
        ));
    }
    out.extend(linear_specs(sample_counts));
    out.extend(scene_specs(scene, quick));
    out
}

/// The rows only some scenes get: without their normal maps, and their spheres at other
/// tessellations.
fn scene_specs(scene: &Scene, quick: bool) -> Vec<Spec> {
    let spec = |label: String| Spec::plain(label, 1);
    let mut out = Vec::new();
    // A scene with normal maps: the same frame without them, cheaper and flatter.
    if scene
        .materials
        .iter()
        .any(crate::scene::Material::has_normal_map)
    {
        out.push(Spec {
            flat_normals: true,
            ..spec("normal maps left out, MSAA 1".into())
        });
    }
    // A scene with spheres: their tessellation, segments against error and cost (the
    // reference's spheres are exact).
    let spheres = scene
        .objects
        .iter()
        .any(|o| matches!(o.shape, crate::scene::Shape::Sphere { .. }));
    if spheres {
        let counts: &[u32] = if quick {
            &[16, 64, 256]
        } else {
            &[16, 32, 64, 128, 256]
        };
        for &n in counts {
            out.push(Spec {
                segments: Some(n),
                ..spec(format!("spheres of {n} segments, MSAA 1"))
            });
        }
    }
    out
}

/// The RMSE between two reference frames of the same size (8-bit units) over a region.
fn difference(a: &ReferenceFrame, b: &ReferenceFrame, region: Region) -> f64 {
    let errors: Vec<[f64; 3]> = (0..a.ids.len())
        .filter(|&i| region.contains(b, i))
        .map(|i| {
            let d = (expected_8bit(a, i) - expected_8bit(b, i)).abs();
            [d.x, d.y, d.z]
        })
        .collect();
    stats_of(&errors).rmse
}

/// Progress: the fraction done and what is running.
pub type Progress<'a> = &'a (dyn Fn(f32, &str) + Sync);

/// Each output's reference frame.
type References = Vec<(OutputEncoding, ReferenceFrame)>;

/// The reference frame of each output (classic and gamma-correct) and what is known of its
/// convergence: n×n rays everywhere, again with 4× the rays where a pixel had not settled
/// ([`reference::Refine`]); the difference between the two passes is reported.
fn reference_frames(
    scene: &Scene,
    preset_dir: Option<&Path>,
    options: ReportOptions,
    progress: &(dyn Fn(f32, &str) + Sync),
    stop: &AtomicBool,
) -> Result<(Vec<ReferenceInfo>, References), ReportError> {
    let (w, h) = options.size;
    let (n, check) = options.reference_samples();
    let mut references = Vec::new();
    let mut frames: References = Vec::new();
    let encodings = [OutputEncoding::Classic, OutputEncoding::GammaCorrect];
    for (k, output) in encodings.into_iter().enumerate() {
        let s = Scene {
            render: crate::scene::RenderOptions {
                output: output.into(),
                ..scene.render.clone()
            },
            ..scene.clone()
        };
        let start = Instant::now();
        let label = format!(
            "{} reference: {n}×{n} rays per pixel, {check}×{check} where unsettled",
            output_label(output)
        );
        let rows = AtomicUsize::new(0);
        let total = (2 * h) as f32;
        let row_done = |_| {
            let done = rows.fetch_add(1, Ordering::Relaxed) + 1;
            progress(
                (k as f32 + done as f32 / total) / encodings.len() as f32,
                &label,
            );
        };
        progress(k as f32 / encodings.len() as f32, &label);
        let materials = reference::Materials::load(&s, preset_dir)?;
        let frame_options = FrameOptions {
            width: w,
            height: h,
            samples: n,
        };
        let refine = reference::Refine {
            samples: check,
            threshold: REFINE_THRESHOLD,
        };
        let refined = reference::render_frame_refined_until(
            &s,
            &materials,
            frame_options,
            Some(refine),
            &row_done,
            stop,
        )
        .ok_or(ReportError::Cancelled)?;
        let first = ReferenceFrame {
            display: refined.first_pass.clone(),
            ..refined.frame.clone()
        };
        let frame = refined.frame;
        references.push(ReferenceInfo {
            output: output_label(output).to_owned(),
            samples: n,
            check_samples: check,
            refined_share: refined.refined as f64 / f64::from(w * h),
            difference_all: difference(&first, &frame, Region::All),
            difference_edges: difference(&first, &frame, Region::Edges),
            tolerance: f64::NAN,
            converged: false,
            seconds: start.elapsed().as_secs_f64(),
        });
        frames.push((output, frame));
    }
    Ok((references, frames))
}

/// The reference's refinement threshold in 8-bit steps: a pixel whose n×n and (n/2)×(n/2)
/// means differ by more is shaded again with 4× the rays (see the test against the full
/// frame in `tests/integration`).
const REFINE_THRESHOLD: f64 = 0.5;

/// Makes the report of `scene` (whose relative image paths start at `preset_dir`). Setting
/// `stop` ends it early with [`ReportError::Cancelled`] (a reference frame within a row's
/// time, a configuration within a frame's, the precision table within a scene's).
#[expect(
    clippy::too_many_arguments,
    reason = "what to measure, where, how, and the two channels to the caller"
)]
pub fn run(
    renderer: &mut Renderer,
    adapter: &str,
    preset: &str,
    scene: &Scene,
    preset_dir: Option<&Path>,
    options: ReportOptions,
    progress: Progress<'_>,
    stop: &AtomicBool,
) -> Result<Report, ReportError> {
    let stopped = || {
        if stop.load(Ordering::Relaxed) {
            Err(ReportError::Cancelled)
        } else {
            Ok(())
        }
    };
    let specs = specs(renderer.sample_counts(), scene, options.quick);
    // The stages' shares of the progress bar, roughly their shares of the time on lavapipe.
    let (reference_share, configs_share) = (0.45_f32, 0.45_f32);
    let (mut references, frames) = reference_frames(
        scene,
        preset_dir,
        options,
        &|f, label| progress(f * reference_share, label),
        stop,
    )?;
    let steps = specs.len() as f32;
    let mut done = 0.0_f32;
    let at = |done: f32| reference_share + configs_share * done / steps;
    renderer.set_asset_dir(preset_dir.map(Path::to_owned));
    let mut downsampler = Downsampler::new(renderer.device());
    let mut configs = Vec::new();
    // One untimed run first, so the first configuration does not pay for the driver's and
    // the thread pool's warm-up.
    if let (Some(first), Some((_, reference))) = (specs.first(), frames.first()) {
        measure(
            renderer,
            &mut downsampler,
            scene,
            first,
            options,
            reference,
            stop,
        )?;
    }
    for spec in &specs {
        stopped()?;
        progress(at(done), &format!("measuring {}", spec.label));
        let s = spec.scene(scene);
        let reference = frames
            .iter()
            .find(|(o, _)| *o == spec.output)
            .map(|(_, f)| f)
            .ok_or(ReportError::MissingReference(spec.output))?;
        // The reference keeps its light: a transformed configuration is measured against
        // the reference through the same output pass.
        let reference = ReferenceFrame {
            output: s.render.output,
            ..reference.clone()
        };
        let row = if spec.refine > 0 {
            measure_refined(renderer, &s, spec, options, &reference, stop)?
        } else {
            renderer.linear.always = spec.float_path;
            let row = measure(
                renderer,
                &mut downsampler,
                &s,
                spec,
                options,
                &reference,
                stop,
            );
            renderer.linear.always = false;
            row?
        };
        configs.push(row);
        done += 1.0;
    }
    mark_pareto(&mut configs);
    // The reference counts as converged when its own error, estimated by what its refinement
    // changed, is at most half the smallest error it measures.
    for info in &mut references {
        let best = configs
            .iter()
            .filter(|c| c.output == info.output && c.refined_frames == 0)
            .map(|c| c.all.rmse)
            .fold(f64::INFINITY, f64::min);
        info.tolerance = 0.5 * best;
        info.converged = info.difference_all <= info.tolerance;
    }

    stopped()?;
    progress(at(done), "shading precision");
    let precision = precision::table(renderer, scene, options, stop)?;
    progress(1.0, "done");
    Ok(Report {
        preset: preset.to_owned(),
        adapter: adapter.to_owned(),
        size: options.size,
        quick: options.quick,
        references,
        configs,
        precision,
    })
}

/// Times one configuration and measures its last frame; `stop` is checked before each frame.
fn measure(
    renderer: &mut Renderer,
    downsampler: &mut Downsampler,
    scene: &Scene,
    spec: &Spec,
    options: ReportOptions,
    reference: &ReferenceFrame,
    stop: &AtomicBool,
) -> Result<ConfigRow, ReportError> {
    let (w, h) = options.size;
    let device = renderer.device().clone();
    let queue = renderer.queue().clone();
    let k = spec.supersample.max(1);
    let samples = renderer.supported_samples(spec.msaa);
    let small = RenderTarget::new(
        &device,
        w,
        h,
        if k > 1 { 1 } else { samples },
        TargetKind::Display,
    );
    let large = (k > 1).then(|| RenderTarget::new(&device, w * k, h * k, 1, TargetKind::Display));
    let srgb = spec.output == OutputEncoding::GammaCorrect;
    let timer = GpuTimer::new(&device, &queue);
    let old_mode = renderer.mode;
    renderer.mode = spec.mode;
    let (mut gpu, mut wall, mut prepare) = (Vec::new(), Vec::new(), Vec::new());
    let warmup = 4;
    let result = (|| -> Result<(), ReportError> {
        for frame in 0..warmup + options.frames() {
            if stop.load(Ordering::Relaxed) {
                return Err(ReportError::Cancelled);
            }
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab report frame"),
            });
            let info = if let Some(large) = &large {
                let info = renderer.encode(
                    scene,
                    large,
                    &mut encoder,
                    glam::DMat4::IDENTITY,
                    None,
                    timer.as_ref().map(|t| t.writes(true, false)),
                )?;
                downsampler.encode(
                    &device,
                    &mut encoder,
                    large,
                    &small,
                    srgb,
                    timer.as_ref().map(|t| t.writes(false, true)),
                )?;
                info
            } else {
                renderer.encode(
                    scene,
                    &small,
                    &mut encoder,
                    glam::DMat4::IDENTITY,
                    None,
                    timer.as_ref().map(|t| t.writes(true, true)),
                )?
            };
            if let Some(t) = &timer {
                t.resolve(&mut encoder);
            }
            let start = Instant::now();
            queue.submit([encoder.finish()]);
            let ms = wait_ms(&device, start)?;
            let g = timer.as_ref().map(|t| t.read_ms(&device)).transpose()?;
            if frame >= warmup {
                wall.push(ms);
                prepare.push(info.prepare_time.as_secs_f64() * 1e3);
                if let Some(g) = g {
                    gpu.push(g);
                }
            }
        }
        Ok(())
    })();
    renderer.mode = old_mode;
    result?;
    let image = small.read_rgba8(&device, &queue)?;
    let times = if gpu.is_empty() { &wall } else { &gpu };
    Ok(ConfigRow {
        label: spec.label.clone(),
        msaa: if k > 1 { 1 } else { samples },
        supersample: k,
        shader: spec.mode.label().to_owned(),
        output: spec_output_label(spec),
        gpu_median_ms: quantile(times, 0.5),
        gpu_p90_ms: quantile(times, 0.9),
        timing: if gpu.is_empty() {
            "wall time"
        } else {
            "GPU timestamps"
        }
        .to_owned(),
        prepare_ms: quantile(&prepare, 0.5),
        all: compare_rgba8(&image, reference, Region::All),
        edges: compare_rgba8(&image, reference, Region::Edges),
        pareto: false,
        refined_frames: 0,
    })
}

/// Times a refinement of `spec.refine` frames (one untimed first, then three, the median
/// kept) and measures its picture.
fn measure_refined(
    renderer: &mut Renderer,
    scene: &Scene,
    spec: &Spec,
    options: ReportOptions,
    reference: &ReferenceFrame,
    stop: &AtomicBool,
) -> Result<ConfigRow, ReportError> {
    let (w, h) = options.size;
    let device = renderer.device().clone();
    let queue = renderer.queue().clone();
    let target = RenderTarget::new(&device, w, h, 1, TargetKind::Display);
    let grid = crate::render::passes::accumulate::GRID;
    let mut wall = Vec::new();
    for run in 0..4 {
        let start = Instant::now();
        for k in 0..spec.refine {
            if stop.load(Ordering::Relaxed) {
                return Err(ReportError::Cancelled);
            }
            renderer.refine(scene, &target, (k, grid), k + 1 == spec.refine)?;
        }
        let ms = wait_ms(&device, start)?;
        if run > 0 {
            wall.push(ms);
        }
    }
    let image = target.read_rgba8(&device, &queue)?;
    Ok(ConfigRow {
        label: spec.label.clone(),
        msaa: 1,
        supersample: 1,
        shader: spec.mode.label().to_owned(),
        output: spec_output_label(spec),
        gpu_median_ms: quantile(&wall, 0.5),
        gpu_p90_ms: quantile(&wall, 0.9),
        timing: format!("wall time of all {} frames", spec.refine),
        prepare_ms: 0.0,
        all: compare_rgba8(&image, reference, Region::All),
        edges: compare_rgba8(&image, reference, Region::Edges),
        pareto: false,
        refined_frames: spec.refine,
    })
}

/// Marks the configurations no other of the same output beats in both time and RMSE over
/// all pixels. Outputs are compared only with themselves: each is measured against its own
/// reference, so their errors are not on one scale.
fn mark_pareto(rows: &mut [ConfigRow]) {
    let points: Vec<(&str, f64, f64)> = rows
        .iter()
        .map(|r| (r.output.as_str(), r.gpu_median_ms, r.all.rmse))
        .collect();
    let beaten: Vec<bool> = points
        .iter()
        .enumerate()
        .map(|(i, &(o, t, e))| {
            points.iter().enumerate().any(|(j, &(oj, tj, ej))| {
                j != i && oj == o && tj <= t && ej <= e && (tj < t || ej < e)
            })
        })
        .collect();
    for (row, beaten) in rows.iter_mut().zip(beaten) {
        row.pareto = !beaten;
    }
}

fn fmt_stats(s: &ErrorStats) -> String {
    format!(
        "{:.2} | {:.2} | {:.2} | {:.1}",
        s.rmse, s.mean, s.p99, s.max
    )
}

/// The report as Markdown.
#[must_use]
pub fn markdown(r: &Report) -> String {
    use std::fmt::Write as _;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## Error against run time: `{}` at {}×{}{}\n",
        r.preset,
        r.size.0,
        r.size.1,
        if r.quick { " (quick)" } else { "" }
    );
    let _ = writeln!(md, "Adapter: {}.\n", r.adapter);
    for reference in &r.references {
        let _ = writeln!(
            md,
            "- {} reference: {}×{} rays per pixel, {}×{} on the {:.0}% of pixels that had not settled or lie on an edge; the refinement changed the frame by RMSE {:.3} over all pixels, {:.3} over edges ({}: tolerance {:.3}, half the best configuration's RMSE); {:.1} s on the CPU. Configurations are measured against the refined frame.",
            reference.output,
            reference.samples,
            reference.samples,
            reference.check_samples,
            reference.check_samples,
            100.0 * reference.refined_share,
            reference.difference_all,
            reference.difference_edges,
            if reference.converged {
                "converged"
            } else {
                "NOT converged"
            },
            reference.tolerance,
            reference.seconds
        );
    }
    let _ = writeln!(
        md,
        "\nErrors in 8-bit steps against the refined reference of each output. Times: median and p90 per frame ({}); prepare: CPU time to convert the scene and upload uniforms and instances.\n",
        r.configs.first().map_or("", |c| c.timing.as_str())
    );
    let _ = writeln!(
        md,
        "| configuration | GPU ms | p90 ms | prepare ms | RMSE | mean | p99 | max | edge RMSE | edge mean | edge p99 | edge max | Pareto (per output) |"
    );
    let _ = writeln!(
        md,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|"
    );
    for c in &r.configs {
        let _ = writeln!(
            md,
            "| {} | {:.2} | {:.2} | {:.3} | {} | {} | {} |",
            c.label,
            c.gpu_median_ms,
            c.gpu_p90_ms,
            c.prepare_ms,
            fmt_stats(&c.all),
            fmt_stats(&c.edges),
            if c.pareto { "●" } else { "" }
        );
    }
    let _ = writeln!(
        md,
        "\n### Shading precision alone\n\nThe GPU's f32 shading against f64 shading of the very same inputs (the GPU's position, normal and texels, read back from float targets), so sampling plays no part. Error in 8-bit steps, relative to max(1, |value|).\n"
    );
    let _ = writeln!(md, "| scene | pixels | max | p99.9 |");
    let _ = writeln!(md, "|---|---:|---:|---:|");
    for p in &r.precision {
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} |",
            p.scene, p.pixels, p.max, p.p999
        );
    }
    md
}

/// Writes `report.md`, `report.json`, `report.png` and `refinement.png` into `dir`.
pub fn write(report: &Report, dir: &Path) -> Result<(), ReportError> {
    let err = |path: &Path| {
        let path = path.to_owned();
        move |source| ReportError::Write { path, source }
    };
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let md = dir.join("report.md");
    crate::atomic_write::write_atomic(&md, markdown(report).as_bytes()).map_err(err(&md))?;
    let json = dir.join("report.json");
    let text = serde_json::to_string_pretty(report)
        .map_err(|e| std::io::Error::other(e.to_string()))
        .map_err(err(&json))?;
    crate::atomic_write::write_atomic(&json, text.as_bytes()).map_err(err(&json))?;
    let png = dir.join("report.png");
    let image = chart::draw(report)
        .map_err(std::io::Error::other)
        .map_err(err(&png))?;
    crate::atomic_write::save_png(&png, &image).map_err(err(&png))?;
    let png = dir.join("refinement.png");
    if let Some(image) = chart::draw_refinement(report)
        .map_err(std::io::Error::other)
        .map_err(err(&png))?
    {
        crate::atomic_write::save_png(&png, &image).map_err(err(&png))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere_rows(scene: &Scene, quick: bool) -> Vec<(String, Scene)> {
        specs(&[1, 4], scene, quick)
            .into_iter()
            .filter(|s| s.segments.is_some())
            .map(|s| (s.label.clone(), s.scene(scene)))
            .collect()
    }

    #[test]
    fn a_scene_with_normal_maps_gets_a_row_without_them_and_one_without_none() {
        let rows = |scene: &Scene| -> Vec<Scene> {
            specs(&[1, 4], scene, true)
                .into_iter()
                .filter(|s| s.flat_normals)
                .map(|s| s.scene(scene))
                .collect()
        };
        assert!(rows(&Scene::classic()).is_empty());
        let wall = crate::scene::preset::builtin("brick_wall")
            .and_then(|p| p.scene().ok())
            .expect("the brick wall");
        let flat = rows(&wall);
        assert_eq!(flat.len(), 1);
        assert!(
            !flat[0]
                .materials
                .iter()
                .any(crate::scene::Material::has_normal_map)
        );
        assert_eq!(flat[0].objects, wall.objects);
        assert_eq!(
            flat[0].materials[0].diffuse_map,
            wall.materials[0].diffuse_map
        );
    }

    #[test]
    fn a_scene_with_spheres_gets_a_row_per_tessellation_and_one_without_none() {
        let classic = Scene::classic();
        assert!(sphere_rows(&classic, false).is_empty());
        let ball = crate::scene::preset::builtin("material_ball")
            .and_then(|p| p.scene().ok())
            .expect("the material ball");
        let rows = sphere_rows(&ball, true);
        assert_eq!(rows.len(), 3);
        assert_eq!(sphere_rows(&ball, false).len(), 5);
        for (label, scene) in rows {
            for (o, before) in scene.objects.iter().zip(&ball.objects) {
                match o.shape {
                    // Each sphere at the row's count, every other object as it was.
                    crate::scene::Shape::Sphere { segments } => {
                        assert!(label.contains(&format!("{segments} segments")), "{label}");
                    }
                    _ => assert_eq!(o, before),
                }
            }
        }
    }
}
