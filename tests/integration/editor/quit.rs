//! Quitting while the helpers run: an f64 reference, a quality report, a background pipeline
//! build and a watcher event are all in flight when the editor closes, at a random moment.
//! Closing must stop every helper thread before the device goes (a driver still compiling or
//! drawing for a thread while the process exits crashed the editor once in 15 quits); the real
//! binary does the same under Xvfb in `window.rs`.

use egui_kittest::Harness;
use lightlab::app::action::Source;
use lightlab::app::{Action, LightlabApp};

use super::scratch;

/// How many quits the test makes: one at each of the four moments, or
/// `LIGHTLAB_QUIT_STRESS` (CI makes 8, the last 4 at random moments; each quit starts and
/// stops a whole editor with its warmer, 1.7 s here).
fn quits() -> usize {
    std::env::var("LIGHTLAB_QUIT_STRESS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(MOMENTS as usize)
}

/// Quits come after 0 to `MOMENTS - 1` frames.
const MOMENTS: u64 = 4;

/// A small deterministic generator (xorshift), so a failure names a reproducible moment.
struct Moments(u64);

impl Moments {
    fn next(&mut self, below: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % below
    }
}

/// Starts every helper: a reference A, a quality report, a new light (its pipelines, like
/// the general ones queued after a fresh editor's first frame, build on the background
/// worker), and the open preset rewritten (a watcher event).
fn start_everything(harness: &mut Harness<'_, LightlabApp>, preset: &std::path::Path, i: usize) {
    let app = harness.state_mut();
    app.apply(Action::HoldAsA(Source::Reference));
    app.apply(Action::RunQualityReport);
    app.apply(Action::AddSpotLight);
    let mut scene = lightlab::scene::preset::default_scene();
    scene.materials[0].shininess = 10.0 + i as f32;
    lightlab::scene::preset::save(&scene, preset).expect("save");
}

#[test]
fn quitting_while_every_helper_runs_stops_them_all() {
    if !super::gpu_here() {
        return;
    }
    let dir = scratch("quit");
    let preset = dir.join("scene.ron");
    lightlab::scene::preset::save(&lightlab::scene::preset::default_scene(), &preset)
        .expect("save");
    let mut moments = Moments(0x9e37_79b9_7f4a_7c15);
    let quits = quits();
    let mut longest = std::time::Duration::ZERO;
    for i in 0..quits {
        let mut harness = small_editor();
        harness.state_mut().open_path(&preset);
        start_everything(&mut harness, &preset, i);
        let app = harness.state();
        assert!(app.quality().running(), "quit {i}: the report runs");
        assert!(
            !app.viewport().expect("viewport").renderer.background_idle(),
            "quit {i}: pipelines are being built"
        );
        assert!(
            app.comparison().progress().is_some(),
            "quit {i}: the reference runs"
        );
        // Quit at a random moment: right away, or after a few frames (a frame queues the
        // new pipelines on the worker, and the watcher sees the save).
        // The first quits take each moment in turn, later ones one at random.
        let frames = if i < MOMENTS as usize {
            i as u64
        } else {
            moments.next(MOMENTS)
        };
        for _ in 0..frames {
            harness.step();
        }
        // What eframe calls when the window closes, before the device goes.
        let start = std::time::Instant::now();
        eframe::App::on_exit(harness.state_mut());
        longest = longest.max(start.elapsed());
        let app = harness.state();
        assert!(!app.quality().running(), "quit {i}: the report stopped");
        assert!(
            app.comparison().progress().is_none(),
            "quit {i}: the reference stopped"
        );
        let renderer = &app.viewport().expect("viewport").renderer;
        assert!(
            renderer.resources().background_stopped(),
            "quit {i}: the pipeline builder stopped"
        );
        assert!(app.live().watch.is_none(), "quit {i}: the watcher stopped");
        drop(harness);
    }
    eprintln!("{quits} quits with every helper running; the longest stop took {longest:?}");
}

/// The editor in a small window (the quits make many).
fn small_editor() -> Harness<'static, LightlabApp> {
    let mut harness = Harness::builder()
        // Wide enough for the side panels and a viewport between them.
        .with_size(egui::vec2(1000.0, 400.0))
        .with_max_steps(8)
        .wgpu()
        .build_eframe(|cc| {
            LightlabApp::with_options(
                cc,
                lightlab::app::AppOptions {
                    data_dir: None,
                    native_dialogs: Some(false),
                    // On a CPU adapter: the warmer's private device compiling too.
                    warm_pipelines: None,
                    refine_samples: Some(0),
                },
            )
        });
    harness.step();
    harness
}
