//! The `lightlab` command line: no subcommand opens the editor; the rest run headless.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use lightlab::scene::{Scene, preset};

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
    /// Check preset files: print every problem (each line starts with the file), exit 1 if any.
    Check {
        /// Preset files (.ron).
        #[arg(required = true)]
        presets: Vec<PathBuf>,
    },
    /// Render the f64 CPU reference frame of a preset to a PNG.
    Reference {
        /// A preset file, or the name of a built-in preset (learnopengl, desert, factory,
        /// horror, biochemical_lab).
        preset: String,
        /// The PNG to write.
        #[arg(short, long)]
        output: PathBuf,
        /// Frame size as WIDTHxHEIGHT.
        #[arg(long, default_value = "800x600", value_parser = parse_size)]
        size: (u32, u32),
        /// Rays per pixel along each axis (N×N in all).
        #[arg(long, default_value_t = 4)]
        samples: u32,
    },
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

/// Loads a preset argument: a file, or a built-in preset's name. Returns the scene and the
/// folder its relative image paths start from.
fn load_preset(arg: &str) -> Result<(Scene, Option<PathBuf>)> {
    let path = Path::new(arg);
    if !path.exists()
        && let Some(builtin) = preset::builtin(arg)
    {
        return Ok((builtin.scene()?, None));
    }
    let scene = preset::load(path)?;
    Ok((scene, path.parent().map(Path::to_owned)))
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

fn reference(preset: &str, output: &Path, (width, height): (u32, u32), samples: u32) -> Result<()> {
    if samples == 0 || samples > 64 {
        bail!("--samples must be between 1 and 64, got {samples}");
    }
    let (scene, dir) = load_preset(preset)?;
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
    lightlab::atomic_write::save_png(output, &frame.to_rgba8())
        .with_context(|| format!("{}: cannot save the image", output.display()))?;
    println!(
        "{}: {width}×{height}, {samples}×{samples} samples per pixel, {:.2} s",
        output.display(),
        elapsed.as_secs_f64()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => {
            use clap::CommandFactory;
            // The editor arrives with the editor issue; until then show what there is.
            let _ = Cli::command().print_help();
            Ok(())
        }
        Some(Command::Check { presets }) => return check(&presets),
        Some(Command::Reference {
            preset,
            output,
            size,
            samples,
        }) => reference(&preset, &output, size, samples),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
