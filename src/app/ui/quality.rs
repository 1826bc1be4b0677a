//! The Quality window: the quick accuracy/cost report of the current scene, in the editor.
//!
//! The report runs on a helper thread with its own [`Renderer`] on the editor's device, so
//! the UI stays responsive (the f64 reference is the slow part); a progress bar follows it,
//! and the finished table and chart (error on a log axis against GPU time, Pareto front)
//! replace it.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::sync::{Arc, Mutex};

use crate::app::viewport::GpuHandles;
use crate::render::Renderer;
use crate::report::{Report, ReportError, ReportOptions};
use crate::scene::Scene;

/// Why there is no report.
#[derive(Debug, thiserror::Error)]
pub enum QualityError {
    /// The report failed (a frame, a map).
    #[error("the quality report failed: {0}")]
    Report(#[from] ReportError),
    /// The helper thread ended without an answer.
    #[error("the quality report stopped unexpectedly")]
    Stopped,
}

struct Job {
    progress: Arc<Mutex<(f32, String)>>,
    answer: Receiver<Result<Report, ReportError>>,
    /// Set to stop the helper thread (checked between configurations and frame rows).
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Job {
    /// Stops the helper thread and waits for it (a row or a frame: well under 0.2 s).
    fn stop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Job {
    fn drop(&mut self) {
        // The thread renders on the editor's device: it must not outlive the window.
        self.stop();
    }
}

/// What the user asked of the Quality window this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QualityAsks {
    /// Run a new report.
    pub start: bool,
    /// Stop the running one.
    pub cancel: bool,
}

/// The report's state: the one running, and the last result.
#[derive(Default)]
pub struct Quality {
    job: Option<Job>,
    result: Option<Result<Report, QualityError>>,
}

impl std::fmt::Debug for Quality {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Quality")
            .field("running", &self.job.is_some())
            .finish_non_exhaustive()
    }
}

/// The quick report's frame size.
pub const SIZE: (u32, u32) = (256, 144);

impl Quality {
    /// Whether a report is running.
    #[must_use]
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// The finished report, if any.
    #[must_use]
    pub fn report(&self) -> Option<&Report> {
        self.result.as_ref().and_then(|r| r.as_ref().ok())
    }

    /// Starts the quick report of `scene` on a helper thread.
    pub fn start(&mut self, gpu: GpuHandles, scene: Scene, preset_dir: Option<PathBuf>) {
        if self.running() {
            return;
        }
        let progress = Arc::new(Mutex::new((0.0, "starting".to_owned())));
        let (tx, rx) = channel();
        let shared = Arc::clone(&progress);
        let stop = Arc::new(AtomicBool::new(false));
        let stopped = Arc::clone(&stop);
        let thread = std::thread::spawn(move || {
            // Its own buffers on the viewport's pipelines and textures.
            let mut renderer = Renderer::on(gpu.resources);
            let options = ReportOptions {
                size: SIZE,
                quick: true,
            };
            let report = crate::report::run(
                &mut renderer,
                &gpu.adapter,
                "current scene",
                &scene,
                preset_dir.as_deref(),
                options,
                &|fraction, stage| {
                    if let Ok(mut p) = shared.lock() {
                        *p = (fraction, stage.to_owned());
                    }
                },
                &stopped,
            );
            let _ = tx.send(report);
        });
        self.job = Some(Job {
            progress,
            answer: rx,
            stop,
            thread: Some(thread),
        });
    }

    /// Stops the running report (if any) and waits for its thread; the last finished report
    /// stays.
    pub fn cancel(&mut self) {
        self.job = None;
    }

    /// Collects a finished report. Returns the error to show, once.
    pub fn poll(&mut self, ctx: &egui::Context) -> Option<String> {
        let job = self.job.as_ref()?;
        let result = match job.answer.try_recv() {
            Ok(result) => result.map_err(QualityError::from),
            Err(TryRecvError::Empty) => {
                // The bar moves four times a second: a window frame costs 50 ms or more of
                // the CPU the report's threads share on a software adapter.
                ctx.request_repaint_after(std::time::Duration::from_millis(250));
                return None;
            }
            Err(TryRecvError::Disconnected) => Err(QualityError::Stopped),
        };
        self.job = None;
        let error = result.as_ref().err().map(ToString::to_string);
        self.result = Some(result);
        // Its tab was drawn earlier this frame, with the bar: once more, with the table.
        ctx.request_repaint();
        error
    }

    /// The tool's tab. Returns what the user asked for: a new report, or to cancel the
    /// running one.
    pub fn ui(&mut self, ui: &mut egui::Ui) -> QualityAsks {
        let (mut start, mut cancel) = (false, false);
        ui.label(format!(
            "Every rendering configuration of the current scene against a converged f64 \
             reference, at {}×{}: what each costs on the GPU and what it buys.",
            SIZE.0, SIZE.1
        ));
        if let Some(job) = &self.job {
            let (fraction, stage) = job.progress.lock().map(|p| p.clone()).unwrap_or_default();
            ui.horizontal(|ui| {
                if ui.button("Cancel").clicked() {
                    cancel = true;
                }
                ui.add(
                    egui::ProgressBar::new(fraction)
                        .show_percentage()
                        .text(stage),
                );
            });
        } else if ui.button("Run the quick report").clicked() {
            start = true;
        }
        match &self.result {
            Some(Ok(report)) => report_ui(ui, report),
            Some(Err(e)) => {
                ui.colored_label(egui::Color32::from_rgb(240, 90, 80), e.to_string());
            }
            None => {}
        }
        QualityAsks { start, cancel }
    }
}

fn report_ui(ui: &mut egui::Ui, report: &Report) {
    for r in &report.references {
        super::widgets::note(
            ui,
            &format!(
                "{} reference {}×{} rays/pixel, {}×{} on {:.0}% of pixels, which moved it {:.3} RMSE ({})",
                r.output,
                r.samples,
                r.samples,
                r.check_samples,
                r.check_samples,
                100.0 * r.refined_share,
                r.difference_all,
                if r.converged {
                    "converged"
                } else {
                    "not converged"
                }
            ),
        );
    }
    egui::Grid::new("quality table")
        .striped(true)
        .show(ui, |ui| {
            for h in [
                "configuration",
                "GPU ms",
                "RMSE",
                "p99",
                "edge RMSE",
                "Pareto (per output)",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for c in &report.configs {
                ui.label(&c.label);
                ui.label(format!("{:.2}", c.gpu_median_ms));
                ui.label(format!("{:.2}", c.all.rmse));
                ui.label(format!("{:.1}", c.all.p99));
                ui.label(format!("{:.2}", c.edges.rmse));
                ui.label(if c.pareto { "yes" } else { "" });
                ui.end_row();
            }
        });
    chart_ui(ui, report);
}

/// Error against cost: one colour and one Pareto front per output (each output is measured
/// against its own reference, so only like is compared with like), the legend under the plot.
fn chart_ui(ui: &mut egui::Ui, report: &Report) {
    let log = |x: f64| x.max(1e-3).log10();
    let outputs = [
        ("classic", egui::Color32::from_rgb(70, 130, 230)),
        ("gamma-correct", egui::Color32::from_rgb(60, 180, 90)),
    ];
    egui_plot::Plot::new("quality chart")
        .height(240.0)
        .x_axis_label("GPU time per frame (ms)")
        .y_axis_label("RMSE (8-bit steps, log scale)")
        .y_axis_formatter(|mark, _| format!("{:.2}", 10_f64.powf(mark.value)))
        .include_x(0.0)
        .show(ui, |plot| {
            for (output, color) in outputs {
                let rows: Vec<_> = report
                    .configs
                    .iter()
                    .filter(|c| c.output == output)
                    .collect();
                let mut front: Vec<[f64; 2]> = rows
                    .iter()
                    .filter(|c| c.pareto)
                    .map(|c| [c.gpu_median_ms, log(c.all.rmse)])
                    .collect();
                front.sort_by(|a, b| a[0].total_cmp(&b[0]));
                plot.line(
                    egui_plot::Line::new(format!("{output} Pareto front"), front)
                        .color(color)
                        .width(2.0)
                        .allow_band(false),
                );
                for c in rows {
                    plot.points(
                        egui_plot::Points::new(
                            c.label.clone(),
                            vec![[c.gpu_median_ms, log(c.all.rmse)]],
                        )
                        .color(color)
                        .radius(if c.pareto { 5.0 } else { 3.5 }),
                    );
                }
            }
        });
    ui.horizontal_wrapped(|ui| {
        for (output, color) in outputs {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(18.0, 10.0), egui::Sense::hover());
            ui.painter().line_segment(
                [rect.left_center(), rect.right_center()],
                egui::Stroke::new(2.0, color),
            );
            ui.painter().circle_filled(rect.center(), 4.0, color);
            ui.label(format!("{output} output and its Pareto front"));
        }
    });
    super::widgets::note(
        ui,
        "Large dots are on their output's front: no configuration of that output is both \
         faster and closer to its reference.",
    );
}
