//! Shared helpers of the integration tests: a GPU (or a printed reason to skip), frames,
//! and where failures leave their pictures.

#![allow(
    dead_code,
    reason = "each test binary uses a different part of these helpers"
)]

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard, OnceLock};

use lightlab::reference::compare::{Region, compare_rgba8, diff_image};
use lightlab::reference::{self, FrameOptions, ReferenceFrame};
use lightlab::render::device::gpu::Gpu;
use lightlab::render::tools::headless::render_image;
use lightlab::render::{RenderTarget, Renderer, TargetKind};
use lightlab::scene::Scene;
use lightlab::scene::preset::{BUILTIN_PRESETS, BuiltinPreset};

/// The test binary's GPU and renderer, shared by its tests one at a time.
pub struct Shared {
    pub gpu: Gpu,
    pub renderer: Renderer,
}

static GPU: OnceLock<Option<Mutex<Shared>>> = OnceLock::new();

/// The shared GPU, or None with a printed reason; under `CI=true` a missing adapter panics.
pub fn gpu() -> Option<MutexGuard<'static, Shared>> {
    let shared = GPU.get_or_init(|| match Gpu::new(None) {
        Ok(gpu) => {
            eprintln!(
                "GPU tests on {}",
                lightlab::render::device::gpu::describe(&gpu.info)
            );
            let renderer = gpu.renderer();
            Some(Mutex::new(Shared { gpu, renderer }))
        }
        Err(_) => None,
    });
    if shared.is_none() {
        skip_gpu_test(&adapter().err().unwrap_or_default());
    }
    shared
        .as_ref()
        .map(|m| m.lock().unwrap_or_else(std::sync::PoisonError::into_inner))
}

/// GPU tests skipped so far in this run.
static SKIPPED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Says that the running GPU test skips, where `cargo test` shows it (libtest hides what a
/// passing test prints with `eprintln!`, not what it writes to the process's stderr), with
/// the count so far; under `CI=true` it fails instead.
pub fn skip_gpu_test(reason: &str) {
    use std::io::Write as _;
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "CI=true and no GPU adapter: {reason}"
    );
    let n = SKIPPED.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
    let test = std::thread::current()
        .name()
        .unwrap_or("a GPU test")
        .to_owned();
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED {test}: no GPU adapter ({reason}); {n} GPU tests skipped so far"
    );
}

/// Whether an adapter renders here, asked once for the whole binary (a device each time
/// costs a test's time); the reason when none does.
pub fn adapter() -> Result<(), String> {
    static ADAPTER: OnceLock<Result<(), String>> = OnceLock::new();
    ADAPTER
        .get_or_init(|| Gpu::new(None).map(drop).map_err(|e| e.to_string()))
        .clone()
}

/// Where this test binary writes its pictures.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).expect("output dir");
    dir
}

/// The reference frame (pixel centres, one sample) of a scene with built-in textures.
pub fn reference_frame(scene: &Scene, width: u32, height: u32, samples: u32) -> ReferenceFrame {
    reference::render(
        scene,
        None,
        FrameOptions {
            width,
            height,
            samples,
        },
        &|_| {},
    )
    .expect("textures load")
}

/// A GPU frame as 8-bit RGBA.
pub fn gpu_frame(
    shared: &mut Shared,
    scene: &Scene,
    width: u32,
    height: u32,
    samples: u32,
) -> image::RgbaImage {
    render_image(
        &mut shared.renderer,
        scene,
        width,
        height,
        samples,
        &mut |_, _| {},
    )
    .expect("renders")
}

/// A GPU frame into an Rgba32Float target: unclamped linear values.
pub fn gpu_float_frame(
    shared: &mut Shared,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Vec<[f32; 4]> {
    let target = RenderTarget::new(
        shared.renderer.device(),
        width,
        height,
        1,
        TargetKind::Float,
    );
    shared.renderer.render(scene, &target).expect("renders");
    target
        .read_f32(shared.renderer.device(), shared.renderer.queue())
        .expect("reads back")
}

/// Saves `actual` as `<name>-actual.png`, and on failure (when `ok` is false) also the
/// difference as `<name>-diff.png`, in `dir`.
pub fn save_pictures(
    dir: &std::path::Path,
    name: &str,
    actual: &image::RgbaImage,
    reference: &ReferenceFrame,
    ok: bool,
) {
    actual
        .save(dir.join(format!("{name}-actual.png")))
        .expect("save actual");
    if !ok {
        diff_image(actual, reference)
            .save(dir.join(format!("{name}-diff.png")))
            .expect("save diff");
        reference
            .to_rgba8()
            .save(dir.join(format!("{name}-reference.png")))
            .expect("save reference");
    }
}

/// Interior error of `actual` against `reference` within the bounds:
/// mean <= 0.5 and p99 <= 2 (8-bit units). Returns a description when it is not.
pub fn check_interior(
    actual: &image::RgbaImage,
    reference: &ReferenceFrame,
    mean: f64,
    p99: f64,
) -> Result<String, String> {
    let s = compare_rgba8(actual, reference, Region::Interior);
    let text = format!(
        "interior {} px: mean {:.3}, rmse {:.3}, p99 {:.3}, max {:.3}",
        s.pixels, s.mean, s.rmse, s.p99, s.max
    );
    if s.pixels > 0 && s.mean <= mean && s.p99 <= p99 {
        Ok(text)
    } else {
        Err(text)
    }
}

/// The built-in presets with their place in the list, but for the floor: the classic scene's
/// lights and material over a plane, which `material_ball` has too. For tests that go over
/// every preset for its lights and maps at a cost per preset (`every_shipped_preset_…` keeps
/// the floor).
pub fn presets_of_their_own() -> impl Iterator<Item = (usize, &'static BuiltinPreset)> {
    BUILTIN_PRESETS
        .iter()
        .enumerate()
        .filter(|(_, p)| p.name != "floor")
}
