//! The quit-while-busy run (`LIGHTLAB_SMOKE_QUIT_MS=N`): on the first frame the scene is
//! saved to a scratch file (so it is watched) and the f64 reference, a quality report and a
//! new spotlight's pipelines (a background build) are started; the file is then rewritten (a
//! watcher event in flight), and the window is closed N ms after the first frame, with all
//! of it still running. The process must exit cleanly.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use super::step::SmokeStep;
use crate::app::action::{Action, Source};

/// The run in progress.
#[derive(Debug)]
pub struct BusyQuit {
    after: Duration,
    scratch: PathBuf,
    started: Option<Instant>,
    touched: bool,
}

impl BusyQuit {
    /// The run `LIGHTLAB_SMOKE_QUIT_MS` asks for, if any.
    #[must_use]
    pub fn from_env() -> Option<Self> {
        let ms = std::env::var("LIGHTLAB_SMOKE_QUIT_MS").ok()?.parse().ok()?;
        Some(Self {
            after: Duration::from_millis(ms),
            scratch: std::env::temp_dir()
                .join(format!("lightlab-busy-quit-{}.ron", std::process::id())),
            started: None,
            touched: false,
        })
    }

    /// This frame's step: starts everything once a frame is drawn, then closes in time.
    pub fn step(&mut self, ctx: &egui::Context, rendered: u64) -> SmokeStep {
        ctx.request_repaint();
        if rendered == 0 {
            return SmokeStep::render();
        }
        let Some(started) = self.started else {
            self.started = Some(Instant::now());
            return SmokeStep {
                actions: vec![
                    Action::SaveTo(self.scratch.clone()),
                    Action::HoldAsA(Source::Reference),
                    Action::RunQualityReport,
                    Action::AddSpotLight,
                ],
                ..SmokeStep::render()
            };
        };
        if !self.touched {
            // A save in another editor: the watcher's event is in flight at the close.
            self.touched = true;
            let mut scene = crate::scene::preset::default_scene();
            scene.materials[0].shininess = 64.0;
            if let Err(e) = crate::scene::preset::save(&scene, &self.scratch) {
                eprintln!("smoke: {}: {e}", self.scratch.display());
            }
        }
        if started.elapsed() >= self.after {
            println!(
                "smoke: closing {:.0} ms after the first frame, with the helpers running",
                started.elapsed().as_secs_f64() * 1e3
            );
            let _ = std::fs::remove_file(&self.scratch);
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        SmokeStep::default()
    }
}
