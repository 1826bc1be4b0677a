//! The real editor window under Xvfb: it starts, renders frames, and a capture of the window
//! shows the lit containers (not a blank or black viewport).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn skip(reason: &str) {
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "CI=true: {reason}"
    );
    eprintln!("skipping the window smoke test: {reason}");
}

#[test]
fn the_editor_window_shows_the_lit_containers() {
    if lightlab::render::headless::Gpu::new(None).is_err() {
        return skip("no GPU adapter");
    }
    let xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1440x900x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let Ok(mut xvfb) = xvfb else {
        return skip("Xvfb is not installed (apt-get install xvfb)");
    };
    let mut display = String::new();
    if let Some(out) = xvfb.stdout.take() {
        let _ = BufReader::new(out).read_line(&mut display);
    }
    let display = display.trim().to_owned();
    assert!(!display.is_empty(), "Xvfb did not report a display");

    let capture = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window-capture.png");
    let _ = std::fs::remove_file(&capture);
    let mut editor = Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .env("DISPLAY", format!(":{display}"))
        .env_remove("WAYLAND_DISPLAY")
        .env("LIGHTLAB_SMOKE_CAPTURE", &capture)
        .env("LIGHTLAB_SMOKE_FRAMES", "10")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the editor starts");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = editor.try_wait().expect("wait") {
            break Some(status);
        }
        if start.elapsed() > Duration::from_mins(3) {
            let _ = editor.kill();
            break None;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let output = editor.wait_with_output().expect("output");
    // `bench --window` runs the same smoke mode and reports its figures.
    let bench = bench_with_window(&display);
    let _ = xvfb.kill();
    let _ = xvfb.wait();
    check_window_figures(&bench);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    eprintln!("{stdout}");
    assert!(
        status.is_some_and(|s| s.success()),
        "the editor failed or hung:\n{stdout}\n{stderr}"
    );
    let json = stdout
        .lines()
        .find_map(|l| l.strip_prefix("smoke-json: "))
        .unwrap_or_else(|| panic!("no smoke-json line in {stdout}"));
    check_smoke_figures(json);
    assert_lit_wood(&capture);
}

/// Every figure of the smoke run's JSON is there and positive.
fn check_smoke_figures(json: &str) {
    let figures: serde_json::Value = serde_json::from_str(json).expect("json");
    let positive = |what: String, v: &serde_json::Value| {
        let v = v.as_f64().unwrap_or(-1.0);
        assert!(v > 0.0 && v.is_finite(), "{what} = {v} in {json}");
    };
    for key in [
        "first_frame_ms",
        "window_frame_ms",
        "window_frame_ms_without_scene",
        "window_frame_ms_floor",
        "ready_ms",
        "scene_ms",
        "longest_frame_ms_after_add_light",
    ] {
        positive(key.to_owned(), &figures[key]);
    }
    for part in ["floor", "panels", "panels_and_viewport", "everything"] {
        positive(
            format!("part {part}"),
            &figures["window_frame_ms_parts"][part],
        );
    }
    for drag in ["slider", "gizmo", "camera"] {
        positive(format!("{drag} drag"), &figures["drag_updates_per_s"][drag]);
    }
    let after = figures["longest_frame_ms_after"]
        .as_object()
        .expect("longest frames after each action");
    for action in [
        "add point",
        "add spot",
        "duplicate",
        "remove",
        "gamma-correct",
        "debug normals",
        "msaa 1",
        "msaa 4",
        "preset load",
        "open compare",
        "open shader",
    ] {
        positive(format!("after {action}"), &after[action]);
    }
}

fn bench_with_window(display: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args([
            "bench", "--config", "edit one", "--size", "64x48", "--frames", "1",
        ])
        .args(["--window", "900x600", "--json"])
        // The frames and drags only: the test above follows every action.
        .env("LIGHTLAB_SMOKE_ACTIONS", "0")
        .env("LIGHTLAB_SMOKE_FRAMES", "6")
        .env("DISPLAY", format!(":{display}"))
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("bench runs")
}

fn check_window_figures(bench: &std::process::Output) {
    let bench_out = String::from_utf8_lossy(&bench.stdout);
    assert!(
        bench.status.success(),
        "{bench_out}{}",
        String::from_utf8_lossy(&bench.stderr)
    );
    let window_line = bench_out
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .find(|v| v["configuration"] == "editor window (smoke)")
        .unwrap_or_else(|| panic!("no window figures in {bench_out}"));
    assert!(
        window_line["window"]["drag_updates_per_s"]["slider"]
            .as_f64()
            .unwrap_or(0.0)
            > 0.0
    );
}

/// The viewport sits in the middle of the capture: most of it is lit wood.
fn assert_lit_wood(capture: &std::path::Path) {
    let img = image::open(capture)
        .expect("the capture was written")
        .into_rgba8();
    let (w, h) = img.dimensions();
    assert!(w >= 1000 && h >= 600, "window {w}×{h}");
    // Orange-brown: r > g > b.
    let mut wood = 0;
    let mut total = 0;
    for y in h / 4..3 * h / 4 {
        for x in 2 * w / 5..3 * w / 5 {
            let p = img.get_pixel(x, y);
            total += 1;
            if p[0] > 120 && p[0] > p[1] && p[1] > p[2] && p[0] - p[2] > 60 {
                wood += 1;
            }
        }
    }
    assert!(
        wood * 4 > total,
        "only {wood} of {total} pixels look like lit wood"
    );
}
