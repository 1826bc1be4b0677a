//! The long fuzzing run: `cargo run --release --features tools --example fuzz -- [--minutes M] [--target preset|image|obj|glb|all]`.
//!
//! Splits the time between the targets, prints executions, corpus size, distinct outcomes,
//! the slowest input and any crash; crashing inputs are written to `target/fuzz-crashes/`.

use std::time::{Duration, Instant};

use lightlab::fuzz::{Target, run, seeds};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let minutes: f64 = value("--minutes")
        .and_then(|m| m.parse().ok())
        .unwrap_or(10.0);
    let targets = match value("--target").as_deref() {
        Some("preset") => vec![Target::Preset],
        Some("image") => vec![Target::Image],
        Some("obj") => vec![Target::Obj],
        Some("glb") => vec![Target::Glb],
        _ => vec![Target::Preset, Target::Image, Target::Obj, Target::Glb],
    };
    let share = Duration::from_secs_f64(minutes * 60.0 / targets.len() as f64);
    let mut crashed = false;
    for target in targets {
        let start = Instant::now();
        let report = run(
            target,
            &seeds(target),
            0xF022,
            u64::MAX,
            Some(start + share),
        );
        println!(
            "{target:?}: {} executions in {:.0} s ({:.0}/s), corpus {}, {} distinct outcomes, slowest input {:?}, {} crashes",
            report.executions,
            start.elapsed().as_secs_f64(),
            report.executions as f64 / start.elapsed().as_secs_f64(),
            report.corpus,
            report.outcomes,
            report.slowest,
            report.crashes.len()
        );
        for (i, (input, message)) in report.crashes.iter().enumerate().take(20) {
            let dir = std::path::Path::new("target/fuzz-crashes");
            let _ = std::fs::create_dir_all(dir);
            let path = dir.join(format!("{target:?}-{i}.bin"));
            let _ = std::fs::write(&path, input);
            println!("  crash: {message} ({})", path.display());
            crashed = true;
        }
    }
    if crashed {
        std::process::exit(1);
    }
}
