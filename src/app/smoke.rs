//! A self-check of the real window, for CI and for measuring: with `LIGHTLAB_SMOKE_CAPTURE`
//! set to a PNG path, the editor renders `LIGHTLAB_SMOKE_FRAMES` frames (default 30) back to
//! back, prints what they cost, captures the window's own framebuffer into the PNG and quits.
//! The capture comes from eframe's screenshot command, so it shows exactly what a user sees.
//! `LIGHTLAB_SMOKE_WINDOW=WxH` sets the window size for measurements, and
//! `LIGHTLAB_SMOKE_SELECT_POINT=i` opens point light i's editor.

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

static LAUNCH: OnceLock<Instant> = OnceLock::new();

/// Notes the moment the program started (call first thing in `main`).
pub fn mark_launch() {
    LAUNCH.get_or_init(Instant::now);
}

fn since_launch() -> Duration {
    LAUNCH.get_or_init(Instant::now).elapsed()
}

/// The smoke run in progress.
#[derive(Debug)]
pub struct Smoke {
    capture: PathBuf,
    frames: u64,
    first_frame: Option<Duration>,
    measured_from: Option<(Instant, u64)>,
    counted: u64,
    scene_ms: f64,
    requested: bool,
}

impl Smoke {
    /// The smoke run the environment asks for, if any.
    #[must_use]
    pub fn from_env() -> Option<Self> {
        let capture = std::env::var_os("LIGHTLAB_SMOKE_CAPTURE")?;
        let frames = std::env::var("LIGHTLAB_SMOKE_FRAMES")
            .ok()
            .and_then(|f| f.parse().ok())
            .unwrap_or(30);
        Some(Self {
            capture: PathBuf::from(capture),
            frames,
            first_frame: None,
            measured_from: None,
            counted: 0,
            scene_ms: 0.0,
            requested: false,
        })
    }

    /// Called every frame with the number of frames rendered so far and the last one's
    /// scene time; returns whether the viewport must render again.
    pub fn step(
        &mut self,
        ctx: &egui::Context,
        rendered: u64,
        last: Option<Duration>,
        size: Option<(u32, u32)>,
    ) -> bool {
        if rendered >= 1 && self.first_frame.is_none() {
            self.first_frame = Some(since_launch());
            self.measured_from = Some((Instant::now(), rendered));
        }
        if let (Some((_, from)), Some(last)) = (self.measured_from, last)
            && rendered > from + self.counted
        {
            self.counted += 1;
            self.scene_ms += last.as_secs_f64() * 1e3;
        }
        if rendered < self.frames {
            ctx.request_repaint();
            return true;
        }
        if !self.requested {
            self.requested = true;
            let (start, from) = self.measured_from.unwrap_or((Instant::now(), rendered));
            let counted = rendered.saturating_sub(from).max(1);
            let per_frame = start.elapsed().as_secs_f64() / counted as f64;
            println!(
                "smoke: {rendered} frames rendered, first lit frame {:.0} ms after launch, \
                 {:.1} ms per window frame ({:.1} fps), of which the scene {:.1} ms, at {} px",
                self.first_frame.unwrap_or_default().as_secs_f64() * 1e3,
                per_frame * 1e3,
                1.0 / per_frame,
                self.scene_ms / self.counted.max(1) as f64,
                size.map_or_else(|| "?".to_owned(), |(w, h)| format!("{w}×{h}")),
            );
            let path = self.capture.clone();
            let c = ctx.clone();
            ctx.request_screenshot(move |image| {
                let [w, h] = image.size;
                let bytes: Vec<u8> = image
                    .pixels
                    .iter()
                    .flat_map(egui::Color32::to_array)
                    .collect();
                match image::RgbaImage::from_raw(w as u32, h as u32, bytes)
                    .map(|img| crate::atomic_write::save_png(&path, &img))
                {
                    Some(Ok(())) => println!("smoke: captured the window to {}", path.display()),
                    Some(Err(e)) => eprintln!("smoke: {}: {e}", path.display()),
                    None => eprintln!("smoke: the capture had the wrong size"),
                }
                c.send_viewport_cmd(egui::ViewportCommand::Close);
                c.request_repaint();
            });
        }
        false
    }
}
