//! Bounded fuzzing in `cargo test`: mutated presets, images and model files (OBJ, GLB) never
//! panic, and valid presets survive a save and reload unchanged. The long run: `cargo run --release --example fuzz`.

use lightlab::fuzz::{Target, run, seeds};

fn fuzz(target: Target, cases: u64) {
    let report = run(target, &seeds(target), 0x5EED ^ cases, cases, None);
    eprintln!(
        "{target:?}: {} executions, corpus {}, {} distinct outcomes, slowest {:?}, {} crashes",
        report.executions,
        report.corpus,
        report.outcomes,
        report.slowest,
        report.crashes.len()
    );
    if let Some((input, message)) = report.crashes.first() {
        let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-crashes");
        let _ = std::fs::create_dir_all(&dir);
        let _ = std::fs::write(dir.join(format!("{target:?}.bin")), input);
        panic!(
            "{} crashes; the first ({message}) is in {}",
            report.crashes.len(),
            dir.display()
        );
    }
    assert!(report.executions >= cases);
    assert!(
        report.outcomes >= 10,
        "the mutations reach only {} outcomes",
        report.outcomes
    );
}

#[test]
fn mutated_presets_never_panic() {
    fuzz(Target::Preset, 4000);
}

#[test]
fn mutated_images_never_panic() {
    fuzz(Target::Image, 1500);
}

#[test]
fn mutated_model_files_never_panic() {
    fuzz(Target::Obj, 10_000);
    fuzz(Target::Glb, 10_000);
}
