//! The Compare tool (a tab of the dock): where A comes from, how A and B show, and their
//! figures (RMSE, p99 and max in 8-bit steps, each side's cost, the parameters that differ). It reads the
//! comparison and pushes actions; the viewport (`viewport::ab`) carries them out.

use crate::app::action::{Action, Mode, Source};
use crate::app::viewport::Panel;
use crate::app::viewport::compare::{Comparison, HeldA, Kind};
use crate::scene::preset;

/// The Compare tool: where A comes from, how A and B show, and their figures.
pub fn ui(ui: &mut egui::Ui, viewport: &Panel, actions: &mut Vec<Action>) {
    let c = &viewport.compare;
    // B's cost: the live frame's last reading (a frame's time arrives a frame later).
    let b_cost = viewport.frame.as_ref().map_or_else(String::new, |v| {
        v.last_frame_time.map_or_else(
            || "not measured".to_owned(),
            |t| crate::app::viewport::ab::ms(t, v.has_timestamps()),
        )
    });
    sources_ui(ui, c, actions);
    // The row stays whether a reference is computed or not: nothing below it moves when
    // one finishes, so a click meant for Cancel never lands on another control.
    ui.horizontal(|ui| {
        let running = c.progress();
        if ui
            .add_enabled(running.is_some(), egui::Button::new("Cancel"))
            .on_hover_text("Stop computing the f64 reference; A stays as it is")
            .clicked()
        {
            actions.push(Action::CancelReference);
        }
        let bar = egui::ProgressBar::new(running.unwrap_or(0.0));
        ui.add(match running {
            Some(_) => bar.text("computing the f64 reference"),
            // An empty bar, no dot of fill at its start.
            None => bar
                .fill(egui::Color32::TRANSPARENT)
                .text("no reference being computed"),
        });
    });
    let Some(a) = &c.a else {
        super::widgets::note(
            ui,
            "Hold a frame, pick a preset, or compute the reference to compare with.",
        );
        return;
    };
    ui.horizontal(|ui| {
        for (mode, text) in [
            (Mode::Split, "Split"),
            (Mode::Toggle, "Toggle (T)"),
            (Mode::Difference, "Difference"),
        ] {
            if ui.selectable_label(c.mode == mode, text).clicked() {
                actions.push(Action::CompareMode(mode));
            }
        }
    });
    if let Some((path, _)) = &c.from_disk {
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        if ui
            .button(format!("Take A: reload {name}"))
            .on_hover_text("Your edits are replaced by the file (Undo brings them back)")
            .clicked()
        {
            actions.push(Action::TakeDiskA);
        }
    }
    if a.stale {
        ui.label(if c.progress().is_some() {
            "The reference is of an earlier view or scene; recomputing it."
        } else {
            "The reference is of an earlier view or scene; it is recomputed \
             when the drag ends."
        });
    }
    figures_ui(ui, c, a, &b_cost);
}

/// Where A comes from: the buttons along the window's top.
fn sources_ui(ui: &mut egui::Ui, c: &Comparison, actions: &mut Vec<Action>) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Hold as A")
            .on_hover_text("Keep the frame on screen, and its scene, as A")
            .clicked()
        {
            actions.push(Action::HoldAsA(Source::Held));
        }
        ui.menu_button("A from preset", |ui| {
            if ui.button("Preset file…").clicked() {
                actions.push(Action::HoldAsA(Source::PickFile));
            }
            for p in &preset::BUILTIN_PRESETS {
                if ui.button(p.label).clicked() {
                    actions.push(Action::HoldAsA(Source::Builtin(p.name)));
                }
            }
        });
        let running = c.progress().is_some();
        if ui
            .add_enabled(!running, egui::Button::new("A = f64 reference"))
            .on_hover_text(
                "The exact frame of the live scene, computed on the CPU: the \
                 difference is lightlab's error",
            )
            .clicked()
        {
            actions.push(Action::HoldAsA(Source::Reference));
        }
        if c.a.is_some() && ui.button("Clear A").clicked() {
            actions.push(Action::ClearA);
        }
    });
}

fn figures_ui(ui: &mut egui::Ui, c: &Comparison, a: &HeldA, b_cost: &str) {
    if let Some(why) = &c.unmeasured {
        let old = if c.figures.is_some() {
            "the figures below are of an earlier frame"
        } else {
            "no figures"
        };
        ui.colored_label(ui.visuals().warn_fg_color, format!("{why}: {old}"));
    }
    let Some(f) = &c.figures else {
        if c.unmeasured.is_none() {
            ui.label("Measuring…");
        }
        return;
    };
    egui::Grid::new("ab figures")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            ui.label("A");
            ui.label(format!("{} · {}", a.label, a.cost));
            ui.end_row();
            ui.label("B");
            ui.label(format!("live · {b_cost}"));
            ui.end_row();
            ui.label("RMSE");
            ui.label(format!("{:.3} steps", f.diff.rmse));
            ui.end_row();
            ui.label("p99");
            ui.label(format!("{} steps", f.diff.p99));
            ui.end_row();
            ui.label("max");
            ui.label(format!("{} steps", f.diff.max));
            ui.end_row();
            ui.label("differ");
            ui.label(format!("{} of {} pixels", f.diff.differing, f.diff.pixels));
            ui.end_row();
            if let Some(i) = &f.interior {
                ui.label("no edges");
                ui.label(format!(
                    "RMSE {:.3} · p99 {} · max {}",
                    i.rmse, i.p99, i.max
                ));
                ui.end_row();
            }
        });
    if let Some(i) = &f.interior {
        super::widgets::note(
            ui,
            &format!(
                "No edges: without the {} pixels where the reference's rays hit more than one \
                 surface (there MSAA and supersampling differ by design).",
                f.diff.pixels - i.pixels
            ),
        );
    }
    super::widgets::note(
        ui,
        &format!(
            "Steps of 1/255 per channel; a pixel's difference is its largest channel's. \
             Measured in {:.0} ms (B read back, compared{}).",
            f.took.as_secs_f64() * 1e3,
            if f.picture.is_some() {
                ", pictured"
            } else {
                ""
            }
        ),
    );
    ui.separator();
    if a.kind == Kind::Reference && !a.stale {
        super::widgets::note(
            ui,
            "A is the f64 reference of this scene: the difference is lightlab's error.",
        );
    }
    if f.params.is_empty() {
        ui.label("No parameter differs.");
    } else {
        ui.label(format!("Parameters that differ ({}):", f.params.len()));
        egui::ScrollArea::vertical()
            .max_height(200.0)
            .show(ui, |ui| {
                for d in &f.params {
                    ui.add(egui::Label::new(d.ascii()).wrap());
                }
            });
    }
}
