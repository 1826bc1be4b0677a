//! OpenEXR files as a compositor gets them: written by `lightlab render` and `lightlab
//! reference`, read back by readers lightlab did not write: OpenEXR's `exrheader` (Debian's
//! `openexr`) and the OpenEXR Python bindings (the interpreter in `LIGHTLAB_EXR_PYTHON`, or
//! `python3`). Without them the test says so and skips, except under `CI=true`, where
//! `.ci/run` installs both.

use std::path::{Path, PathBuf};
use std::process::Command;

use lightlab::scene::preset::{default_scene, to_ron};
use lightlab::scene::{Map, ViewTransform};

fn dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exr");
    std::fs::create_dir_all(&dir).expect("dir");
    dir
}

fn lightlab(args: &[&str]) {
    // Compiled without LLVM's optimisation passes on lavapipe (see `cli.rs`).
    let o = Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args(args)
        .env("GALLIVM_PERF", "nopt")
        .output()
        .expect("the binary runs");
    assert!(
        o.status.success(),
        "lightlab {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A tool's output, or None (with the reason printed) when it cannot run; under `CI=true`
/// a missing tool fails the test.
fn outside(program: &str, args: &[&str]) -> Option<String> {
    match Command::new(program).args(args).output() {
        Ok(o) if o.status.success() => Some(String::from_utf8_lossy(&o.stdout).into_owned()),
        Ok(o) => panic!(
            "{program} {args:?} failed: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "CI=true and {program} cannot run: {e}"
            );
            eprintln!("skipping the {program} check: {e}");
            None
        }
    }
}

/// The reader: OpenEXR's Python bindings write the file's R, G, B as raw f32 to `raw`.
const READ_EXR: &str = r#"
import sys, OpenEXR, numpy as np
with OpenEXR.File(sys.argv[1]) as f:
    ch = f.channels()
    rgb = ch["RGB"].pixels if "RGB" in ch else np.stack([ch[c].pixels for c in "RGB"], -1)
    print(rgb.dtype, rgb.shape[1], rgb.shape[0])
    np.ascontiguousarray(rgb, dtype=np.float32).tofile(sys.argv[2])
"#;

/// The pixels of `exr` as the Python bindings read them: (dtype, width, height, RGB f32).
fn read_with_python(exr: &Path) -> Option<(String, u32, u32, Vec<f32>)> {
    let python = std::env::var("LIGHTLAB_EXR_PYTHON").unwrap_or_else(|_| "python3".into());
    let raw = exr.with_extension("raw");
    let exr_arg = exr.to_string_lossy().into_owned();
    let raw_arg = raw.to_string_lossy().into_owned();
    let printed = match Command::new(&python)
        .args(["-c", READ_EXR, &exr_arg, &raw_arg])
        .output()
    {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).into_owned(),
        Ok(o) => {
            let err = String::from_utf8_lossy(&o.stderr);
            // Under CI both modules are installed (`.ci/run`): either one missing fails.
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "CI=true and {python} lacks a module the check needs: {err}"
            );
            assert!(err.contains("No module named"), "{python} failed: {err}");
            eprintln!("skipping the Python check: {err}");
            return None;
        }
        Err(e) => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "CI=true and {python} cannot run: {e}"
            );
            eprintln!("skipping the Python check: {e}");
            return None;
        }
    };
    let mut words = printed.split_whitespace();
    let dtype = words.next().unwrap_or_default().to_owned();
    let w = words.next().and_then(|s| s.parse().ok()).unwrap_or(0);
    let h = words.next().and_then(|s| s.parse().ok()).unwrap_or(0);
    let bytes = std::fs::read(&raw).expect("raw pixels");
    let values = bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    Some((dtype, w, h, values))
}

/// OpenEXR's own `exrheader` reads the header of the half file and of the float one.
fn check_headers(half: &Path, float: &Path) {
    let arg = |p: &Path| p.to_string_lossy().into_owned();
    if let Some(header) = outside("exrheader", &[&arg(half)]) {
        for expected in [
            "compression (type compression): none",
            "dataWindow (type box2i): (0 0) - (159 119)",
            "R, 16-bit floating-point",
            "B, 16-bit floating-point",
        ] {
            assert!(header.contains(expected), "{expected:?} not in:\n{header}");
        }
        let header = outside("exrheader", &[&arg(float)]).unwrap_or_default();
        assert!(header.contains("G, 32-bit floating-point"), "{header}");
    }
}

#[test]
fn renders_and_references_export_exr_that_openexr_reads() {
    if !crate::cli::has_gpu() {
        return;
    }
    let dir = dir();
    // Flat maps leave texture filtering out: the GPU's frame and the reference's then differ
    // by f32 shading and half-float storage only. AgX +1 EV in the preset: the EXR is the
    // light before exposure and transform all the same.
    let mut scene = default_scene();
    scene.materials[0].diffuse_map = Map::Flat([0.8, 0.6, 0.4]);
    scene.materials[0].specular_map = Map::Flat([0.5; 3]);
    scene.render.output.view_transform = ViewTransform::Agx;
    scene.render.output.exposure_ev = 1.0;
    let preset = dir.join("flat.ron");
    std::fs::write(&preset, to_ron(&scene)).expect("write preset");
    let preset = preset.to_string_lossy().into_owned();
    let (gpu, reference) = (dir.join("gpu.exr"), dir.join("ref.exr"));
    let (gpu32, ref32) = (dir.join("gpu32.exr"), dir.join("ref32.exr"));
    let arg = |p: &Path| p.to_string_lossy().into_owned();
    lightlab(&[
        "render",
        &preset,
        "--size",
        "160x120",
        "--msaa",
        "1",
        "-o",
        &arg(&gpu),
    ]);
    lightlab(&[
        "render",
        &preset,
        "--size",
        "160x120",
        "--msaa",
        "1",
        "--float",
        "-o",
        &arg(&gpu32),
    ]);
    lightlab(&[
        "reference",
        &preset,
        "--size",
        "160x120",
        "--samples",
        "1",
        "-o",
        &arg(&reference),
    ]);
    lightlab(&[
        "reference",
        &preset,
        "--size",
        "160x120",
        "--samples",
        "1",
        "--float",
        "-o",
        &arg(&ref32),
    ]);

    check_headers(&gpu, &ref32);

    let Some((dtype, w, h, gpu_px)) = read_with_python(&gpu) else {
        return;
    };
    assert_eq!((dtype.as_str(), w, h), ("float16", 160, 120));
    let (_, _, _, ref_px) = read_with_python(&reference).expect("read as the first");
    let (dtype, _, _, gpu32_px) = read_with_python(&gpu32).expect("read as the first");
    assert_eq!(dtype, "float32");
    let (_, _, _, ref32_px) = read_with_python(&ref32).expect("read as the first");
    // Where lit (above the 0.1 background), the GPU's half-float light against the
    // reference's float file: within half's rounding (2^-11) and f32 shading but at the
    // silhouettes, where rasterising and ray casting pick different sides of an edge.
    let mut relative: Vec<f64> = gpu_px
        .iter()
        .zip(&ref32_px)
        .filter(|(_, r)| **r > 0.12)
        .map(|(g, r)| f64::from((g - r).abs() / r))
        .collect();
    relative.sort_by(f64::total_cmp);
    let median = relative[relative.len() / 2];
    let p90 = relative[relative.len() * 9 / 10];
    let p99 = relative[relative.len() * 99 / 100];
    let above_one = ref_px.iter().filter(|v| **v > 1.0).count();
    eprintln!(
        "EXR, GPU against reference where lit ({} channels, {above_one} above 1): relative error median {median:.2e}, p90 {p90:.2e}, p99 {p99:.2e}",
        relative.len()
    );
    assert!(
        median < 4.9e-4 && p90 < 1.0e-3,
        "median {median}, p90 {p90}"
    );
    assert!(above_one > 0, "the EXR keeps light beyond 1");
    // The GPU's frame is half float: its float file holds the very same values. The
    // reference's float file is its f64 light rounded once to f32; its half file is that
    // within half's rounding (2^-11 relative for normal halves).
    assert_eq!(gpu_px, gpu32_px);
    let worst = ref_px
        .iter()
        .zip(&ref32_px)
        .filter(|(_, f)| **f > 1.0e-4)
        .map(|(h, f)| f64::from((h - f).abs() / f))
        .fold(0.0, f64::max);
    assert!(worst <= 1.0 / 2048.0 + 1e-7, "half against float: {worst}");
}
