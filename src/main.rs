//! The `lightlab` command line: no subcommand opens the editor; the rest run headless.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use lightlab::export::PictureKind;
use lightlab::render::device::gpu::{Gpu, describe};
use lightlab::scene::{EXPOSURE_EV, Scene, ViewTransform, preset};

#[derive(Parser)]
#[command(
    name = "lightlab",
    version,
    about = "An interactive lighting editor and material playground"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Write a preset with a model (Wavefront OBJ, glTF 2.0, GLB) standing in the classic
    /// scene (the built-in `learnopengl`), or in the preset given, where its camera looks; then render it headless.
    Import {
        /// The model file.
        model: PathBuf,
        /// The preset file to write.
        #[arg(short, long)]
        output: PathBuf,
        /// The scene to stand it in: a preset file or a built-in preset's name.
        #[arg(long, default_value = "learnopengl")]
        into: String,
    },
    /// Check preset files: print every problem (each line starts with the file), exit 1 if any.
    Check {
        /// Preset files (.ron).
        #[arg(required = true)]
        presets: Vec<PathBuf>,
    },
    /// Render the f64 CPU reference frame of a preset to a PNG, or its scene-linear
    /// radiance to an OpenEXR file.
    Reference {
        #[command(flatten)]
        job: PictureJob,
        /// Rays per pixel along each axis (N×N in all).
        #[arg(long, default_value_t = 4)]
        samples: u32,
    },
    /// Render a preset on the GPU to a PNG, or its scene-linear frame to an OpenEXR file (any
    /// size: large frames are drawn in tiles).
    Render {
        #[command(flatten)]
        job: PictureJob,
        /// Refine: average this many jittered single-sample frames (1 to 64; 4, 16 and 64
        /// are whole 2×2, 4×4 and 8×8 grids, the reference's --samples 2, 4 and 8) instead
        /// of one MSAA frame. 1: one MSAA frame.
        #[arg(long, default_value_t = 1)]
        samples: u32,
        /// MSAA samples per pixel: 1, 2, 4 or 8 (default: the preset's). When the adapter
        /// offers fewer, the largest it offers is used, and the command says so.
        #[arg(long, value_parser = parse_msaa)]
        msaa: Option<u32>,
        /// Use the first adapter whose name contains this (e.g. llvmpipe).
        #[arg(long)]
        adapter: Option<String>,
    },
    /// Measure every rendering configuration's error against the f64 reference and its cost.
    Report {
        /// A preset file or the name of a built-in preset.
        #[arg(default_value = "learnopengl")]
        preset: String,
        /// Frame size (default 640x360, or 256x144 with --quick).
        #[arg(long, value_parser = parse_size)]
        size: Option<(u32, u32)>,
        /// The small version (under a minute on lavapipe).
        #[arg(long)]
        quick: bool,
        /// Folder for report.md, report.json and report.png.
        #[arg(short, long, default_value = "report")]
        output: PathBuf,
        /// Use the first adapter whose name contains this.
        #[arg(long)]
        adapter: Option<String>,
    },
    /// Compare two presets (or a preset and its f64 reference) frame to frame: print RMSE,
    /// p99 and max in 8-bit steps and the parameters that differ; exit 0 when the RMSE is
    /// within --max-rmse, 1 when not, 2 on an error.
    Diff {
        /// Preset A: a file or the name of a built-in preset.
        a: String,
        /// Preset B (leave out with --reference).
        #[arg(conflicts_with = "reference")]
        b: Option<String>,
        /// Compare A's GPU frame with A's f64 reference frame (lightlab's error).
        #[arg(long)]
        reference: bool,
        /// Compare the scene-linear light (before exposure and view transform) instead of
        /// the pictures: relative error where lit, as two OpenEXR frames would be compared.
        #[arg(long)]
        linear: bool,
        /// Write the difference picture here (false colour; black where equal).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Frame size as WIDTHxHEIGHT.
        #[arg(long, default_value = "800x600", value_parser = parse_size)]
        size: (u32, u32),
        /// The largest RMSE (8-bit steps, a number ≥ 0) that counts as the same; exit 1 above it.
        #[arg(long, value_parser = parse_max_rmse, allow_hyphen_values = true)]
        max_rmse: Option<f64>,
        /// Reference rays per pixel along each axis (with --reference).
        #[arg(long, default_value_t = 4)]
        samples: u32,
        #[command(flatten)]
        look: LookArgs,
        /// Use the first adapter whose name contains this.
        #[arg(long)]
        adapter: Option<String>,
    },
    /// Time frames on the GPU: sizes, shader specialisation, light counts and MSAA.
    Bench {
        /// A preset file or the name of a built-in preset.
        #[arg(default_value = "learnopengl")]
        preset: String,
        /// Only this frame size (default: 800x600, 1280x720 and 1920x1080).
        #[arg(long, value_parser = parse_size)]
        size: Option<(u32, u32)>,
        /// Counted frames per configuration (at least 1).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..))]
        frames: u32,
        /// Only the configurations whose label contains this (repeatable; e.g. "scene",
        /// "point lights", "edit one light").
        #[arg(long = "config")]
        configs: Vec<String>,
        /// Print one JSON object per configuration instead of the table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        look: LookArgs,
        /// Also measure the editor's window at this size (the smoke mode: window frame,
        /// drag updates per second, the frames after adding a light); needs a display.
        #[arg(long, value_parser = parse_size)]
        window: Option<(u32, u32)>,
        /// Use the first adapter whose name contains this.
        #[arg(long)]
        adapter: Option<String>,
    },
}

/// How a picture file is written.
#[derive(clap::Args, Clone, Copy)]
struct PictureArgs {
    /// Bits per channel of a PNG: 8 or 16.
    #[arg(long, default_value_t = 8)]
    depth: u8,
    /// Write an OpenEXR file in 32-bit float instead of half.
    #[arg(long)]
    float: bool,
}

/// The exposure and view transform, over the preset's own.
#[derive(clap::Args, Clone, Copy, Default)]
struct LookArgs {
    /// Exposure in stops, −10 to +10 (default: the preset's).
    #[arg(long, value_parser = parse_exposure, allow_hyphen_values = true)]
    exposure: Option<f32>,
    /// View transform: clamp, learnopengl, reinhard, aces, agx, neutral or false-colour
    /// (default: the preset's).
    #[arg(long, value_parser = parse_view_transform)]
    view_transform: Option<ViewTransform>,
}

impl LookArgs {
    /// `scene` with the exposure and transform asked for.
    fn apply(self, mut scene: Scene) -> Scene {
        if let Some(ev) = self.exposure {
            scene.render.output.exposure_ev = ev;
        }
        if let Some(t) = self.view_transform {
            scene.render.output.view_transform = t;
        }
        scene
    }
}

/// Parses `--exposure`: stops within [`EXPOSURE_EV`].
fn parse_exposure(s: &str) -> Result<f32, String> {
    let ev: f32 = s
        .parse()
        .map_err(|_| format!("not a number of stops: {s}"))?;
    match EXPOSURE_EV.problem(ev) {
        Some(p) => Err(p),
        None => Ok(ev),
    }
}

/// Parses `--view-transform` by its command-line name.
fn parse_view_transform(s: &str) -> Result<ViewTransform, String> {
    ViewTransform::ALL
        .into_iter()
        .find(|t| {
            t.cli_name().eq_ignore_ascii_case(s)
                || (s == "false-color" && *t == ViewTransform::FalseColour)
        })
        .ok_or_else(|| {
            let names: Vec<&str> = ViewTransform::ALL.iter().map(|t| t.cli_name()).collect();
            format!(
                "unknown view transform {s}; the transforms are {}",
                names.join(", ")
            )
        })
}

/// Parses `--max-rmse`: a finite number of 8-bit steps, 0 or more.
fn parse_max_rmse(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!(
            "{s:?} is not an RMSE: give a number of 8-bit steps, 0 or more (e.g. 1.5)"
        )),
    }
}

/// Parses `WIDTHxHEIGHT`.
fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X', '×'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, got {s:?}"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&n| (1..=65_536).contains(&n))
            .ok_or_else(|| format!("{v:?} is not a size between 1 and 65536"))
    };
    Ok((parse(w)?, parse(h)?))
}

/// Parses an MSAA count: one of the counts a frame may ask for.
fn parse_msaa(s: &str) -> Result<u32, String> {
    let n: u32 = s
        .trim()
        .parse()
        .map_err(|_| format!("expected a sample count, got {s:?}"))?;
    if lightlab::scene::MSAA_COUNTS.contains(&n) {
        Ok(n)
    } else {
        Err(format!(
            "{n} is not a sample count: use {}",
            lightlab::scene::validate::msaa_choices()
        ))
    }
}

/// Loads a preset argument: a file, or a built-in preset's name. Returns the scene and the
/// folder its relative image paths start from.
fn load_preset(arg: &str) -> Result<(Scene, Option<PathBuf>)> {
    let path = Path::new(arg);
    if !path.exists() {
        if let Some(builtin) = preset::builtin(arg) {
            return Ok((builtin.scene()?, None));
        }
        let names: Vec<&str> = preset::BUILTIN_PRESETS.iter().map(|p| p.name).collect();
        bail!(
            "{arg}: no such preset file, and not a built-in preset (those are: {})",
            names.join(", ")
        );
    }
    let scene = preset::load(path)?;
    Ok((scene, path.parent().map(Path::to_owned)))
}

/// An error and its causes, each said once (a cause already in the text is not repeated).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
    }
    text
}

/// A progress bar on a terminal (hidden otherwise).
fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} rows ({eta})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_owned());
    bar
}

fn check(presets: &[PathBuf]) -> ExitCode {
    let mut clean = true;
    for path in presets {
        let problems = lightlab::check::check_preset(path);
        if problems.is_empty() {
            println!("{}: ok", path.display());
        } else {
            clean = false;
            for line in problems {
                println!("{line}");
            }
        }
    }
    if clean {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// What `lightlab reference` and `lightlab render` were asked for.
#[derive(clap::Args)]
struct PictureJob {
    /// A preset file, or the name of a built-in preset (learnopengl, desert, factory,
    /// horror, biochemical_lab, many_lights, floor, material_ball, brick_wall).
    preset: String,
    /// The picture to write: *.png (after the view transform) or *.exr (scene-linear).
    #[arg(short, long)]
    output: PathBuf,
    /// Frame size as WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    size: (u32, u32),
    #[command(flatten)]
    picture: PictureArgs,
    #[command(flatten)]
    look: LookArgs,
}

impl PictureJob {
    /// The kind of file to write and the preset with the look asked for.
    fn prepare(&self) -> Result<(PictureKind, Scene, Option<PathBuf>)> {
        let kind = PictureKind::for_path(&self.output, self.picture.depth, self.picture.float)
            .map_err(|why| anyhow::anyhow!("{}: {why}", self.output.display()))?;
        let (scene, dir) = load_preset(&self.preset)?;
        Ok((kind, self.look.apply(scene), dir))
    }
}

fn reference(job: &PictureJob, samples: u32) -> Result<()> {
    if samples == 0 || samples > 64 {
        bail!("--samples must be between 1 and 64, got {samples}");
    }
    let (kind, scene, dir) = job.prepare()?;
    let (width, height) = job.size;
    let bar = progress_bar(u64::from(height), "reference");
    let start = std::time::Instant::now();
    let frame = lightlab::reference::render(
        &scene,
        dir.as_deref(),
        lightlab::reference::FrameOptions {
            width,
            height,
            samples,
        },
        &|_| bar.inc(1),
    )?;
    bar.finish_and_clear();
    let elapsed = start.elapsed();
    lightlab::export::save_reference(&frame, &job.output, kind)?;
    println!(
        "{}: {width}×{height}, {samples}×{samples} samples per pixel, {}, {}, {:.2} s",
        job.output.display(),
        scene.render.output.describe(),
        kind.describe(),
        elapsed.as_secs_f64()
    );
    Ok(())
}

/// Prints warnings and errors of the library (wgpu's among them) to stderr.
struct StderrLogger;

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record<'_>) {
        if self.enabled(record.metadata()) {
            eprintln!(
                "{}: {}",
                record.level().as_str().to_lowercase(),
                record.args()
            );
        }
    }

    fn flush(&self) {}
}

fn render(job: &PictureJob, refine: u32, msaa: Option<u32>, adapter: Option<&str>) -> Result<()> {
    let (kind, scene, dir) = job.prepare()?;
    if refine > 1 {
        return render_refined(job, (kind, &scene, dir), refine, adapter);
    }
    let (width, height) = job.size;
    let start = std::time::Instant::now();
    let gpu = Gpu::new(adapter)?;
    let mut renderer = gpu.renderer();
    renderer.set_asset_dir(dir);
    let requested = msaa.unwrap_or(scene.render.msaa);
    let samples = renderer.supported_samples(requested);
    if samples != requested {
        eprintln!(
            "note: the adapter does not offer MSAA {requested}; rendering with MSAA {samples}, the most it offers below that"
        );
    }
    let tiles = {
        let side = lightlab::render::tools::headless::tile_side(&gpu.device);
        u64::from(width.div_ceil(side) * height.div_ceil(side))
    };
    let bar = indicatif::ProgressBar::new(tiles);
    if tiles > 1
        && let Ok(style) =
            indicatif::ProgressStyle::with_template("render [{bar:40}] {pos}/{len} tiles ({eta})")
    {
        bar.set_style(style.progress_chars("=> "));
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    lightlab::export::save_gpu(
        &mut renderer,
        &scene,
        job.size,
        samples,
        &job.output,
        kind,
        &mut |done, _| {
            bar.set_position(u64::from(done));
        },
    )?;
    bar.finish_and_clear();
    for problem in renderer.take_texture_problems() {
        eprintln!("warning: {problem}");
    }
    let samples = if kind == PictureKind::Png8 && !scene.render.output.is_linear() {
        samples
    } else {
        lightlab::render::device::target::half_samples(samples)
    };
    println!(
        "{}: {width}×{height}, MSAA {samples}, {}, {}, {:.2} s on {}",
        job.output.display(),
        scene.render.output.describe(),
        kind.describe(),
        start.elapsed().as_secs_f64(),
        describe(&gpu.info)
    );
    Ok(())
}

/// `lightlab render --samples N` with N > 1: the mean of N jittered frames.
fn render_refined(
    job: &PictureJob,
    (kind, scene, dir): (PictureKind, &Scene, Option<PathBuf>),
    samples: u32,
    adapter: Option<&str>,
) -> Result<()> {
    let start = std::time::Instant::now();
    let gpu = Gpu::new(adapter)?;
    let mut renderer = gpu.renderer();
    renderer.set_asset_dir(dir);
    lightlab::export::save_refined(&mut renderer, scene, job.size, samples, &job.output, kind)?;
    for problem in renderer.take_texture_problems() {
        eprintln!("warning: {problem}");
    }
    let n = lightlab::export::refinement_grid(samples);
    println!(
        "{}: {}×{}, refined: {samples} jittered frames on a {n}×{n} grid, {}, {}, {:.2} s on {}",
        job.output.display(),
        job.size.0,
        job.size.1,
        scene.render.output.describe(),
        kind.describe(),
        start.elapsed().as_secs_f64(),
        describe(&gpu.info)
    );
    Ok(())
}

/// What `lightlab diff` was asked for.
struct DiffArgs<'a> {
    a: &'a str,
    /// None: A's f64 reference.
    b: Option<&'a str>,
    output: Option<&'a Path>,
    size: (u32, u32),
    max_rmse: Option<f64>,
    samples: u32,
    look: LookArgs,
    linear: bool,
    adapter: Option<&'a str>,
}

/// One side of a diff (`arg`, read as `scene` with its folder `dir`), rendered on the GPU:
/// its frame, its cost, and a line about it.
fn diff_side(
    gpu: &Gpu,
    arg: &str,
    (scene, dir): &(Scene, Option<PathBuf>),
    size: (u32, u32),
) -> Result<lightlab::render::tools::headless::TimedFrame> {
    let mut renderer = gpu.renderer();
    renderer.set_asset_dir(dir.clone());
    let samples = renderer.supported_samples(scene.render.msaa);
    let frame =
        lightlab::render::tools::headless::timed_frame(&mut renderer, scene, size, samples, 5)?;
    for problem in renderer.take_texture_problems() {
        eprintln!("warning: {problem}");
    }
    let kind = if frame.gpu { "GPU" } else { "wall" };
    println!(
        "{arg}: MSAA {samples}, scene {:.2} ms ({kind}, median of 5)",
        frame.median.as_secs_f64() * 1e3
    );
    Ok(frame)
}

/// Refuses what can be refused before any rendering: the samples, the picture's name and
/// folder (the presets are read before anything renders too).
fn check_diff_args(args: &DiffArgs<'_>) -> Result<()> {
    if args.samples == 0 || args.samples > 64 {
        bail!("--samples must be between 1 and 64, got {}", args.samples);
    }
    if let Some(path) = args.output {
        let png = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if !png {
            bail!(
                "{}: the difference picture is a PNG; name it *.png",
                path.display()
            );
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
            && !dir.is_dir()
        {
            bail!(
                "{}: no such folder to write the picture into",
                dir.display()
            );
        }
    }
    Ok(())
}

/// `lightlab diff`: true when the frames are within --max-rmse (or none was given).
fn diff(args: &DiffArgs<'_>) -> Result<bool> {
    let (width, height) = args.size;
    check_diff_args(args)?;
    // Both presets are read (and any problem of either reported) before anything renders.
    let with_look = |(scene, dir): (Scene, Option<PathBuf>)| (args.look.apply(scene), dir);
    let side_a = with_look(load_preset(args.a)?);
    let side_b = args
        .b
        .map(|b| load_preset(b).map(|side| (b, with_look(side))))
        .transpose()?;
    let gpu = Gpu::new(args.adapter)?;
    println!("{width}×{height} on {}", describe(&gpu.info));
    if args.linear {
        diff_linear(&gpu, args, &side_a, side_b.as_ref().map(|(_, s)| s))?;
        return Ok(true);
    }
    let a = diff_side(&gpu, args.a, &side_a, args.size)?;
    let (scene_a, dir_a) = side_a;
    let mut edges = None;
    let (b_image, changes) = if let Some((b, side)) = &side_b {
        let frame = diff_side(&gpu, b, side, args.size)?;
        (frame.image, lightlab::ab::differences(&scene_a, &side.0))
    } else {
        let start = std::time::Instant::now();
        let bar = progress_bar(u64::from(height), "reference");
        let frame = lightlab::reference::render(
            &scene_a,
            dir_a.as_deref(),
            lightlab::reference::FrameOptions {
                width,
                height,
                samples: args.samples,
            },
            &|_| bar.inc(1),
        )?;
        bar.finish_and_clear();
        edges = Some(frame.edge.clone());
        println!(
            "reference of {}: {n}×{n} rays per pixel in f64, {:.2} s (CPU)",
            args.a,
            start.elapsed().as_secs_f64(),
            n = args.samples,
        );
        (frame.to_rgba8(), Vec::new())
    };
    let figures = lightlab::ab::compare(&a.image, &b_image)?;
    println!("difference: {}", figures.summary());
    if let Some(edges) = &edges {
        // Pixels where the reference's rays hit more than one surface: there MSAA and
        // supersampling differ by design, not by a shading error.
        let interior = lightlab::ab::compare_where(&a.image, &b_image, |i| !edges[i])?;
        let left_out = 100.0 * (1.0 - interior.pixels as f64 / figures.pixels.max(1) as f64);
        if interior.pixels == 0 {
            println!("without edge pixels: none is left at this size (every pixel is on an edge)");
        } else {
            println!(
                "without edge pixels (the {left_out:.1}% of the frame on edges left out): {}",
                interior.summary()
            );
        }
    }
    if args.b.is_some() {
        if changes.is_empty() {
            println!("parameters that differ: none");
        } else {
            println!("parameters that differ ({}):", changes.len());
            for c in &changes {
                println!("  {c}");
            }
        }
    }
    if let Some(path) = args.output {
        let picture = lightlab::ab::diff_image(&a.image, &b_image, figures.legend_top())?;
        lightlab::atomic_write::save_png(path, &picture)
            .with_context(|| format!("{}: cannot save the image", path.display()))?;
        println!(
            "{}: the difference in false colour: black equal, blue 1 step … red {} steps",
            path.display(),
            figures.legend_top()
        );
    }
    Ok(match args.max_rmse {
        Some(limit) => {
            let within = figures.rmse <= limit;
            println!(
                "RMSE {:.3} {} --max-rmse {limit}",
                figures.rmse,
                if within { "is within" } else { "exceeds" }
            );
            within
        }
        None => true,
    })
}

/// The light of one side: its GPU float frame (MSAA as its preset says), RGB.
fn linear_side(
    gpu: &Gpu,
    (scene, dir): &(Scene, Option<PathBuf>),
    size: (u32, u32),
) -> Result<Vec<[f32; 3]>> {
    let mut renderer = gpu.renderer();
    renderer.set_asset_dir(dir.clone());
    let samples = renderer.supported_samples(scene.render.msaa);
    let side = lightlab::render::tools::headless::tile_side(&gpu.device);
    Ok(lightlab::render::tools::headless::render_linear_in_tiles(
        &mut renderer,
        scene,
        size,
        samples,
        side,
        &mut |_, _| {},
    )?)
}

/// `lightlab diff --linear`: A's light against B's (or against A's f64 reference light),
/// the relative error of each channel where the second side is lit (above 0.01).
fn diff_linear(
    gpu: &Gpu,
    args: &DiffArgs<'_>,
    side_a: &(Scene, Option<PathBuf>),
    side_b: Option<&(Scene, Option<PathBuf>)>,
) -> Result<()> {
    let a = linear_side(gpu, side_a, args.size)?;
    let (b, what): (Vec<[f32; 3]>, String) = if let Some(side) = side_b {
        (
            linear_side(gpu, side, args.size)?,
            args.b.unwrap_or_default().to_owned(),
        )
    } else {
        let frame = lightlab::reference::render(
            &side_a.0,
            side_a.1.as_deref(),
            lightlab::reference::FrameOptions {
                width: args.size.0,
                height: args.size.1,
                samples: args.samples,
            },
            &|_| {},
        )?;
        let light = frame
            .radiance
            .iter()
            .map(|c| [c.x as f32, c.y as f32, c.z as f32])
            .collect();
        (
            light,
            format!(
                "the f64 reference of {} ({n}×{n} rays)",
                args.a,
                n = args.samples
            ),
        )
    };
    if let Some(path) = args.output {
        let picture = linear_error_picture(&a, &b, args.size);
        lightlab::atomic_write::save_png(path, &picture)
            .with_context(|| format!("{}: cannot save the image", path.display()))?;
        println!(
            "{}: the relative error of the light in false colour (its largest channel): \
             black unlit or below 1e-4, blue 1e-4 … red 1 and above, in decades",
            path.display()
        );
    }
    let mut relative: Vec<f64> = a
        .iter()
        .zip(&b)
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c], q[c])))
        .filter(|(_, q)| *q > 0.01)
        .map(|(p, q)| f64::from((p - q).abs() / q))
        .collect();
    relative.sort_by(f64::total_cmp);
    if relative.is_empty() {
        println!("linear light: nothing lit above 0.01 in {what}");
        return Ok(());
    }
    let at = |q: f64| relative[((q * relative.len() as f64) as usize).min(relative.len() - 1)];
    println!(
        "linear light of {} against {what}, relative error where lit ({} channels): median {:.2e}, p90 {:.2e}, p99 {:.2e}, max {:.2e}",
        args.a,
        relative.len(),
        at(0.5),
        at(0.9),
        at(0.99),
        relative[relative.len() - 1]
    );
    Ok(())
}

/// The relative error of `a`'s light against `b`'s, pixel by pixel (the largest of the
/// channels lit above 0.01 in `b`), in the difference picture's false colour over four
/// decades: black below 1e-4 or unlit, blue at 1e-4 … red at 1 and above.
fn linear_error_picture(a: &[[f32; 3]], b: &[[f32; 3]], (w, h): (u32, u32)) -> image::RgbaImage {
    const TOP: u8 = 201;
    image::RgbaImage::from_fn(w, h, |x, y| {
        let i = (y * w + x) as usize;
        let (Some(p), Some(q)) = (a.get(i), b.get(i)) else {
            return image::Rgba([0, 0, 0, 255]);
        };
        let e = (0..3)
            .filter(|&c| q[c] > 0.01)
            .map(|c| f64::from((p[c] - q[c]).abs() / q[c]))
            .fold(0.0, f64::max);
        let steps = if e < 1e-4 {
            0
        } else {
            1 + ((e.log10() + 4.0) * 50.0).clamp(0.0, 200.0) as u8
        };
        let [r, g, b] = lightlab::ab::false_colour(steps, TOP);
        image::Rgba([r, g, b, 255])
    })
}

/// `lightlab diff`'s exit status: 0 within --max-rmse, 1 beyond it, 2 on an error.
fn diff_exit(args: &DiffArgs<'_>) -> ExitCode {
    match diff(args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {}", error_text(&e));
            ExitCode::from(2)
        }
    }
}

/// What `lightlab bench` was asked for.
struct BenchArgs<'a> {
    preset: &'a str,
    size: Option<(u32, u32)>,
    frames: u32,
    configs: &'a [String],
    json: bool,
    look: LookArgs,
    window: Option<(u32, u32)>,
    adapter: Option<&'a str>,
}

fn bench(args: &BenchArgs<'_>) -> Result<()> {
    let BenchArgs {
        preset,
        size,
        frames,
        configs: wanted,
        json,
        look,
        window,
        adapter,
    } = *args;
    if window.is_some() && !has_display() {
        bail!("--window needs a display (DISPLAY or WAYLAND_DISPLAY); on a server run under Xvfb");
    }
    let (scene, dir) = load_preset(preset)?;
    let scene = look.apply(scene);
    // The window first, so that its editor starts as a user's would: nothing compiled yet
    // by this run (its figures are printed last).
    let window_figures = window.map(window_figures).transpose()?;
    let gpu = Gpu::new(adapter)?;
    let mut renderer = gpu.renderer();
    renderer.set_asset_dir(dir);
    let say = |line: String| {
        if json {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    };
    say(format!("adapter: {}", describe(&gpu.info)));
    let timing = timing_kind(&gpu.device);
    say(format!(
        "timing: {timing}; {frames} frames per configuration after 5 warm-up frames"
    ));
    say(format!(
        "device start-up: {:.1} ms",
        gpu.startup.as_secs_f64() * 1e3
    ));
    let configs: Vec<_> = lightlab::render::tools::bench::standard_configs(&scene, size)
        .into_iter()
        .filter(|c| {
            wanted.is_empty()
                || wanted
                    .iter()
                    .any(|w| c.label.to_lowercase().contains(&w.to_lowercase()))
        })
        .collect();
    if configs.is_empty() {
        bail!(
            "no configuration matches {}; the labels are: {}",
            wanted.join(", "),
            lightlab::render::tools::bench::standard_configs(&scene, size)
                .iter()
                .map(|c| c.label.clone())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if !json {
        println!(
            "{:<34} {:>10} {:>5} {:>10} {:>10} {:>8} {:>11} {:>10}",
            "configuration", "size", "msaa", "median ms", "p90 ms", "fps", "prepare ms", "build ms"
        );
    }
    for config in &configs {
        let r = lightlab::render::tools::bench::run(&mut renderer, config, 5, frames)?;
        if json {
            println!(
                "{}",
                serde_json::json!({
                    "configuration": r.label,
                    "width": r.size.0,
                    "height": r.size.1,
                    "msaa": r.samples,
                    "timing": timing,
                    "median_ms": r.median(),
                    "p90_ms": r.p90(),
                    "prepare_ms": lightlab::render::tools::bench::quantile(&r.prepare_ms, 0.5),
                    "pipeline_build_ms": r.pipeline_build_ms,
                })
            );
            continue;
        }
        println!(
            "{:<34} {:>10} {:>5} {:>10.2} {:>10.2} {:>8.1} {:>11.3} {:>10.1}",
            r.label,
            format!("{}x{}", r.size.0, r.size.1),
            r.samples,
            r.median(),
            r.p90(),
            1000.0 / r.median(),
            lightlab::render::tools::bench::quantile(&r.prepare_ms, 0.5),
            r.pipeline_build_ms,
        );
    }
    if let (Some(size), Some(figures)) = (window, window_figures) {
        print_window_figures(size, &figures, json);
    }
    Ok(())
}

/// Prints the editor window's figures (see [`window_figures`]).
fn print_window_figures(size: (u32, u32), figures: &serde_json::Value, json: bool) {
    if json {
        println!(
            "{}",
            serde_json::json!({ "configuration": "editor window (smoke)", "window": figures })
        );
    } else {
        println!("editor window {}x{} (smoke): {figures}", size.0, size.1);
    }
}

/// How `bench` times frames on `device`.
fn timing_kind(device: &lightlab::render::wgpu::Device) -> &'static str {
    if device
        .features()
        .contains(lightlab::render::wgpu::Features::TIMESTAMP_QUERY)
    {
        "GPU timestamps"
    } else {
        "wall time to queue completion"
    }
}

fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

/// Runs the editor's smoke mode in a window of `size` and returns its `smoke-json` figures.
/// Its other lines (the timeline of its actions, for a probe watching the window) go to
/// stderr; its capture of the window is kept where `LIGHTLAB_SMOKE_CAPTURE` asks, if it does.
fn window_figures((w, h): (u32, u32)) -> Result<serde_json::Value> {
    let asked = std::env::var_os("LIGHTLAB_SMOKE_CAPTURE").map(PathBuf::from);
    let capture = asked.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("lightlab-bench-{}.png", std::process::id()))
    });
    let output = std::process::Command::new(std::env::current_exe()?)
        .env("LIGHTLAB_SMOKE_CAPTURE", &capture)
        .env("LIGHTLAB_SMOKE_WINDOW", format!("{w}x{h}"))
        .stdin(std::process::Stdio::null())
        .output()?;
    if asked.is_none() {
        let _ = std::fs::remove_file(&capture);
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    for line in stdout.lines().filter(|l| !l.starts_with("smoke-json: ")) {
        eprintln!("{line}");
    }
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("smoke-json: "))
        .ok_or_else(|| {
            anyhow::anyhow!(
                "the editor's smoke run gave no figures ({}): {}",
                output.status,
                String::from_utf8_lossy(&output.stderr).trim()
            )
        })?;
    // Figures from an editor that then failed (at quitting, say) are not a measurement.
    if !output.status.success() {
        bail!(
            "the editor's smoke run failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    Ok(serde_json::from_str(line)?)
}

fn report(
    preset: &str,
    size: Option<(u32, u32)>,
    quick: bool,
    output: &Path,
    adapter: Option<&str>,
) -> Result<()> {
    let (scene, dir) = load_preset(preset)?;
    let gpu = Gpu::new(adapter)?;
    let mut renderer = gpu.renderer();
    let options = lightlab::report::ReportOptions {
        size: size.unwrap_or(if quick { (256, 144) } else { (640, 360) }),
        quick,
    };
    let bar = indicatif::ProgressBar::new(1000);
    if let Ok(style) = indicatif::ProgressStyle::with_template("report [{bar:40}] {percent}% {msg}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    let start = std::time::Instant::now();
    let name = Path::new(preset)
        .file_stem()
        .map_or_else(|| preset.to_owned(), |s| s.to_string_lossy().into_owned());
    let report = lightlab::report::run(
        &mut renderer,
        &describe(&gpu.info),
        &name,
        &scene,
        dir.as_deref(),
        options,
        &|fraction, stage| {
            bar.set_position((fraction * 1000.0) as u64);
            bar.set_message(stage.to_owned());
        },
        &std::sync::atomic::AtomicBool::new(false),
    )?;
    bar.finish_and_clear();
    lightlab::report::write(&report, output)?;
    println!("{}", lightlab::report::markdown(&report));
    println!(
        "wrote {}/report.md, report.json and report.png in {:.1} s",
        output.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `lightlab import`: the model standing in the scene `into`, written to `output`.
fn import(model: &Path, output: &Path, into: &str) -> Result<()> {
    let (mut scene, dir) = load_preset(into)?;
    let out_dir = output
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    preset::rebase_maps(&mut scene, dir.as_deref(), out_dir);
    let file = lightlab::models::ModelFile::new(model);
    let mesh = match file.status() {
        lightlab::models::Status::Ready(mesh) => mesh,
        lightlab::models::Status::Failed(e) => bail!("{e}"),
        lightlab::models::Status::Loading => bail!("{}: still loading", model.display()),
    };
    if scene.objects.len() >= lightlab::scene::MAX_OBJECTS {
        bail!("{into}: its scene holds the most objects a scene may");
    }
    let object = lightlab::models::standing_object(file, &scene, &scene.camera);
    let [x, y, z] = object.position;
    let size = object.scale[0];
    scene.objects.push(object);
    if mesh.maps.any() {
        let last = scene.objects.len() - 1;
        lightlab::models::use_its_maps(&mut scene, last, file, &mesh.maps);
    }
    preset::save(&scene, output)?;
    println!(
        "{}: {} ({} triangles) at ({x:.2}, {y:.2}, {z:.2}), {size:.2} units at its largest, in {into}",
        output.display(),
        model.display(),
        mesh.triangles(),
    );
    for repair in &mesh.repairs {
        println!("  repaired: {repair}");
    }
    Ok(())
}

fn main() -> ExitCode {
    lightlab::app::ui::smoke::mark_launch();
    let _ = log::set_logger(&StderrLogger);
    log::set_max_level(log::LevelFilter::Warn);
    let cli = Cli::parse();
    let result = match cli.command {
        None => {
            lightlab::app::run().map_err(|e| anyhow::anyhow!("the editor could not start: {e}"))
        }
        Some(Command::Check { presets }) => return check(&presets),
        Some(Command::Import {
            model,
            output,
            into,
        }) => import(&model, &output, &into),
        Some(Command::Diff {
            a,
            b,
            reference,
            output,
            size,
            max_rmse,
            samples,
            look,
            linear,
            adapter,
        }) => {
            if b.is_none() && !reference {
                eprintln!(
                    "error: diff needs a second preset B, or --reference to compare {a} with \
                     its f64 reference frame"
                );
                return ExitCode::from(2);
            }
            let args = DiffArgs {
                a: &a,
                b: if reference { None } else { b.as_deref() },
                output: output.as_deref(),
                size,
                max_rmse,
                samples,
                look,
                linear,
                adapter: adapter.as_deref(),
            };
            return diff_exit(&args);
        }
        Some(Command::Reference { job, samples }) => reference(&job, samples),
        Some(Command::Render {
            job,
            samples,
            msaa,
            adapter,
        }) => render(&job, samples, msaa, adapter.as_deref()),
        Some(Command::Report {
            preset,
            size,
            quick,
            output,
            adapter,
        }) => report(&preset, size, quick, &output, adapter.as_deref()),
        Some(Command::Bench {
            preset,
            size,
            frames,
            configs,
            json,
            look,
            window,
            adapter,
        }) => bench(&BenchArgs {
            preset: &preset,
            size,
            frames,
            configs: &configs,
            json,
            look,
            window,
            adapter: adapter.as_deref(),
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_text(&e));
            ExitCode::FAILURE
        }
    }
}
