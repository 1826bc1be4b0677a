//! A/B timing of two lighting templates on the same scene, interleaved to cancel the noise of
//! a shared machine: `cargo run --release --features tools --example shader_ab -- A.wgsl B.wgsl [PRESET]
//! [--size WxH] [--frames N] [--rounds R] [--points N] [--a-unoptimized]`. Prints each round's median GPU time
//! and the median over rounds for each template. A development tool; timings, not tests.

use std::path::PathBuf;

use lightlab::render::device::gpu::Gpu;
use lightlab::render::tools::bench::{BenchConfig, run, with_point_lights};
use lightlab::render::{RenderTarget, ShaderMode, TargetKind};
use lightlab::scene::preset;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

struct Stderr;
impl log::Log for Stderr {
    fn enabled(&self, m: &log::Metadata<'_>) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, r: &log::Record<'_>) {
        if self.enabled(r.metadata()) {
            eprintln!("{}: {}", r.level(), r.args());
        }
    }
    fn flush(&self) {}
}

fn main() -> anyhow::Result<()> {
    let _ = log::set_logger(&Stderr);
    log::set_max_level(log::LevelFilter::Warn);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let positional: Vec<&String> = args
        .iter()
        .enumerate()
        .filter(|(i, a)| !a.starts_with("--") && (*i == 0 || !args[i - 1].starts_with("--")))
        .map(|(_, a)| a)
        .collect();
    let (Some(a), Some(b)) = (positional.first(), positional.get(1)) else {
        anyhow::bail!(
            "usage: shader_ab A.wgsl B.wgsl [PRESET] [--size WxH] [--frames N] [--rounds R] [--points N]"
        );
    };
    let templates = [
        std::fs::read_to_string(PathBuf::from(a))?,
        std::fs::read_to_string(PathBuf::from(b))?,
    ];
    let name = positional.get(2).map_or("learnopengl", |s| s.as_str());
    let mut scene = preset::builtin(name)
        .map(preset::BuiltinPreset::scene)
        .transpose()?
        .map_or_else(|| preset::load(std::path::Path::new(name)), Ok)?;
    let points: i64 = arg(&args, "--points", -1);
    if points >= 0 {
        scene = with_point_lights(&scene, points as usize);
    }
    let size: String = arg(&args, "--size", "800x600".to_owned());
    let (w, h) = size
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
        .unwrap_or((800, 600));
    let frames = arg(&args, "--frames", 60);
    let rounds = arg(&args, "--rounds", 5);
    let gpu = Gpu::new(None)?;
    let renderer = gpu.renderer();
    let target = RenderTarget::new(&gpu.device, w, h, 1, TargetKind::Display);
    let config = BenchConfig {
        label: "ab".into(),
        scene: scene.clone(),
        width: w,
        height: h,
        samples: 1,
        mode: ShaderMode::Specialized,
        cull_and_sort: true,
        edit_light: false,
        target: TargetKind::Display,
    };
    // Two renderers, one per template, alternating frame by frame: the machine's drift
    // (other tenants, clocks) hits both alike.
    let mut renderers = [renderer, gpu.renderer()];
    let classic_a = args.iter().any(|a| a == "--a-unoptimized");
    let mut a_scene = config.scene.clone();
    if args.iter().any(|a| a == "--a-no-light-culling") {
        a_scene.render.light_cull_steps = 0.0;
    }
    let configs = [
        BenchConfig {
            // A draws the classic way (all two-sided, file order), B culled and sorted.
            cull_and_sort: !classic_a,
            scene: a_scene,
            ..config.clone()
        },
        config,
    ];

    for (r, t) in renderers.iter_mut().zip(&templates) {
        r.set_lighting_template(t.clone(), &scene, &target)?;
    }
    for (r, c) in renderers.iter_mut().zip(&configs) {
        run(r, c, 3, 1)?;
    }
    let mut times = [Vec::new(), Vec::new()];
    for _ in 0..rounds * frames {
        for (i, r) in renderers.iter_mut().enumerate() {
            times[i].push(run(r, &configs[i], 0, 1)?.median());
        }
    }
    for (i, t) in times.iter_mut().enumerate() {
        t.sort_by(f64::total_cmp);
        let q = |p: f64| t[((t.len() as f64 * p) as usize).min(t.len() - 1)];
        println!(
            "{}: GPU ms per frame over {} alternating frames: p10 {:.2}, median {:.2}, p90 {:.2}",
            ["A", "B"][i],
            t.len(),
            q(0.1),
            q(0.5),
            q(0.9)
        );
    }
    Ok(())
}
