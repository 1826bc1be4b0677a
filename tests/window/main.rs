//! The real editor window under Xvfb: it starts, renders frames, a capture of the window
//! shows the lit containers (not a blank or black viewport), and from a fresh start with an
//! empty Mesa shader cache no action freezes it as the X server sees it (`x_frames`). The
//! editor is started by `lightlab bench --window`, whose figures and table are checked too.
//!
//! A test binary of its own: it times the window's frames, which the other tests running
//! beside it in one binary would disturb (cargo runs test binaries one after another).

use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Write as _};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod x_frames;

fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

fn skip(reason: &str) {
    assert!(!ci(), "CI=true: {reason}");
    // Past libtest's capture of a passing test's output, so that `cargo test` shows it.
    let _ = writeln!(std::io::stderr(), "SKIPPED the window test: {reason}");
}

/// A child process stopped whatever happens to the test (a failed assertion, a panic).
struct Stopped(std::process::Child);

impl Drop for Stopped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn the_editor_window_shows_the_lit_containers_and_never_freezes() {
    // The binary itself says whether an adapter renders here.
    let probe = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window-adapter.png");
    let render = Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args(["render", "learnopengl", "--size", "64x48", "-o"])
        .arg(&probe)
        .output()
        .expect("the binary runs");
    if !render.status.success() {
        return skip(&format!(
            "no GPU adapter: {}",
            String::from_utf8_lossy(&render.stderr).trim()
        ));
    }
    // A gap over twice the steady one fails the test when a second start, from scratch
    // (a new X server, Mesa's cache emptied again), shows one too: a compile on the
    // viewport's queue freezes every start (1–6 s, 12–24× the steady gap), while a one-frame
    // hitch of 2.1× came and went between runs. Both tables are printed.
    let Err(first) = attempt() else { return };
    eprintln!("the first start froze after {first}; a second start from scratch:");
    if let Err(second) = attempt() {
        panic!(
            "the window froze (a gap over twice the steady one) after {second}, and after {first} in a first start"
        );
    }
}

/// One start of the editor under a new X server with an empty Mesa cache: its figures and
/// capture checked (a panic), and Err(what froze, with the table) when a gap after an action
/// was over twice the steady one.
fn attempt() -> Result<(), String> {
    // The window's size: 1440×880, or `LIGHTLAB_WINDOW_TEST_SIZE` (e.g. 1930x800); the
    // screen a little larger.
    let size = std::env::var("LIGHTLAB_WINDOW_TEST_SIZE").unwrap_or_else(|_| "1440x880".into());
    let (w, h) = size
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .expect("LIGHTLAB_WINDOW_TEST_SIZE is WIDTHxHEIGHT");
    let screen = format!("{}x{}x24", w + 160, h + 120);
    let xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            &screen,
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let Ok(xvfb) = xvfb else {
        skip("Xvfb is not installed (apt-get install xvfb)");
        return Ok(());
    };
    let mut xvfb = Stopped(xvfb);
    let mut display = String::new();
    if let Some(out) = xvfb.0.stdout.take() {
        let _ = BufReader::new(out).read_line(&mut display);
    }
    let display = format!(":{}", display.trim());
    assert!(display.len() > 1, "Xvfb did not report a display");

    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let capture = tmp.join("window-capture.png");
    let _ = std::fs::remove_file(&capture);
    // A new user's machine: Mesa's shader cache empty, so every pipeline compiles.
    let cache = tmp.join("window-mesa-cache");
    let _ = std::fs::remove_dir_all(&cache);
    // The editor as `bench --window` starts it (the bench's own table, one small
    // configuration, measured after the window): its figures and the window's frames
    // come from one start.
    let editor = Command::new(env!("CARGO_BIN_EXE_lightlab"))
        .args([
            "bench", "--config", "edit one", "--size", "64x48", "--frames", "1", "--json",
        ])
        .args(["--window", size.as_str()])
        // Shaders compiled as a user's are (`cargo test` runs the tests with them unoptimised,
        // see `.cargo/config.toml`): the compiles and frames timed here are the user's.
        .env_remove("GALLIVM_PERF")
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("MESA_SHADER_CACHE_DIR", &cache)
        .env("LIGHTLAB_SMOKE_CAPTURE", &capture)
        .env("LIGHTLAB_SMOKE_FRAMES", "16")
        // One action of each kind (within the budget of `cargo test`, CI's too); every
        // action with LIGHTLAB_WINDOW_TEST_ACTIONS=all.
        .env(
            "LIGHTLAB_SMOKE_ACTIONS",
            std::env::var("LIGHTLAB_WINDOW_TEST_ACTIONS").unwrap_or_else(|_| "kinds".into()),
        )
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the editor starts");
    let probe = x_frames::FrameProbe::start(&display, "lightlab", Duration::from_mins(1));
    let mut editor = Stopped(editor);
    let start = Instant::now();
    let status = loop {
        if let Some(status) = editor.0.try_wait().expect("wait") {
            break Some(status);
        }
        if start.elapsed() > Duration::from_mins(4) {
            break None;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let frames = probe.finish();
    let mut out = String::new();
    let mut err = String::new();
    if let Some(mut o) = editor.0.stdout.take() {
        let _ = std::io::Read::read_to_string(&mut o, &mut out);
    }
    if let Some(mut e) = editor.0.stderr.take() {
        let _ = std::io::Read::read_to_string(&mut e, &mut err);
    }
    // The bench's stderr holds the editor's timeline, its stdout the JSON lines.
    eprintln!("{err}");
    assert!(
        status.is_some_and(|s| s.success()),
        "the editor or its bench failed or hung:\n{out}\n{err}"
    );
    check_smoke_figures(&window_figures(&out));
    assert_lit_wood(&capture);
    let frames = frames.unwrap_or_else(|e| panic!("the X server's frames: {e}"));
    check_no_freeze(&err, &frames)
}

/// No action's frames, as the X server got them, are further apart than twice the steady
/// gap between full frames (each drawing a new scene frame) of the scene the action leaves:
/// the largest of the classic scene's, the one the smoke run measured for the scene an
/// action left (a preset, the light range's read-back) and the median of the last third of
/// the action's own frames (the 128-lamp preset's frames cost three of the classic scene's,
/// a scene with a spotlight more costs more: those are its frames, not a freeze).
fn check_no_freeze(out: &str, frames: &[f64]) -> Result<(), String> {
    let stamps = |prefix: &str| -> Vec<(String, f64, f64)> {
        out.lines()
            .filter_map(|l| l.strip_prefix(prefix))
            .filter_map(|rest| {
                let mut p = rest.split_whitespace();
                let (name, a, b) = (p.next()?, p.next()?, p.next()?);
                Some((name.replace('_', " "), a.parse().ok()?, b.parse().ok()?))
            })
            .collect()
    };
    let steady: std::collections::HashMap<String, f64> = stamps("smoke-steady: ")
        .into_iter()
        .map(|(name, a, b)| (name, x_frames::median(&x_frames::gaps_in(frames, a, b))))
        .collect();
    let steady_gap = steady.get("steady").copied().unwrap_or(0.0);
    assert!(
        steady_gap > 0.0,
        "no steady frames reached the X server: {steady:?}"
    );
    let mut table = format!(
        "frames as the X server saw them: steady gap {steady_gap:.0} ms between full frames\n"
    );
    let mut frozen = Vec::new();
    for (name, from, to) in stamps("smoke-act: ") {
        let gaps = x_frames::gaps_in(frames, from, to);
        let longest = gaps.iter().copied().fold(0.0, f64::max);
        // The scene an action leaves may cost more than the classic one (a light more):
        // its steady gap is that of the last third of the action's frames, once settled.
        let settled = if gaps.len() >= 9 {
            x_frames::median(&gaps[gaps.len() * 2 / 3..])
        } else {
            0.0
        };
        let own = steady
            .get(&name)
            .copied()
            .unwrap_or(0.0)
            .max(steady_gap)
            .max(settled);
        let _ = writeln!(
            table,
            "  {name:<24} longest gap {longest:>6.0} ms ({:.1}× its scene's steady {own:.0} ms) over {} frames",
            longest / own,
            gaps.len()
        );
        if gaps.is_empty() || longest > 2.0 * own {
            frozen.push(name);
        }
    }
    eprintln!("{table}");
    if frozen.is_empty() {
        Ok(())
    } else {
        Err(format!("{frozen:?}\n{table}"))
    }
}

/// Every figure of the smoke run is there and positive.
fn check_smoke_figures(figures: &serde_json::Value) {
    let json = figures;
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
        "longest_update_ms_after_add_light",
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
    let after = figures["longest_update_ms_after"]
        .as_object()
        .expect("longest updates after each action");
    assert!(after.contains_key("add point"), "{after:?}");
    for (action, figure) in after {
        positive(format!("after {action}"), figure);
    }
}

/// The window's figures in `bench --json`'s output, after its table's lines.
fn window_figures(out: &str) -> serde_json::Value {
    let lines: Vec<serde_json::Value> = out
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    assert!(
        lines
            .iter()
            .any(|v| v["median_ms"].as_f64().is_some_and(|ms| ms > 0.0)),
        "no timed configuration in {out}"
    );
    lines
        .into_iter()
        .find(|v| v["configuration"] == "editor window (smoke)")
        .map_or_else(
            || panic!("no window figures in {out}"),
            |v| v["window"].clone(),
        )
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
