//! The viewport's frame path: frames timed without waiting, reduced frames during a drag
//! that costs more than the budget, and the full frame when the drag ends.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lightlab::app::LightlabApp;

use super::{editor, frame};

/// Steps until the viewport has a frame reading (it arrives on a later frame).
fn wait_for_reading(harness: &mut Harness<'_, LightlabApp>, after: u64) {
    super::step_until(
        harness,
        std::time::Duration::from_mins(1),
        "no frame reading came",
        |h| h.state().viewport().expect("viewport").readings > after,
    );
}

#[test]
fn frame_times_arrive_on_a_later_frame_without_waiting() {
    let Some(mut harness) = editor() else { return };
    wait_for_reading(&mut harness, 0);
    let v = harness.state().viewport().expect("viewport");
    let (reading, scale) = v.last_reading.expect("a reading");
    assert!(reading.scene() > std::time::Duration::ZERO, "{reading:?}");
    assert!((scale - 1.0).abs() < f32::EPSILON);
    assert!(v.rates.updates_per_second() >= 1);
    assert!(v.last_record_time.is_some());
}

#[test]
fn a_drag_over_budget_draws_reduced_frames_and_the_full_frame_after() {
    let Some(mut harness) = editor() else { return };
    wait_for_reading(&mut harness, 0);
    let before = frame(&harness);
    let full = before.dimensions();
    // Every frame is over a zero budget: the drag draws at the smallest scale.
    harness
        .state_mut()
        .viewport_mut()
        .expect("viewport")
        .interactive_budget = std::time::Duration::ZERO;
    let left = harness.get_by_label("Lights").rect().right();
    let right = harness.get_by_label("Material").rect().left();
    let from = egui::pos2(f32::midpoint(left, right), 450.0);
    let button = egui::PointerButton::Secondary;
    let to = super::press_and_move(&mut harness, button, from, egui::vec2(40.0, 0.0), 4);
    let v = harness.state().viewport().expect("viewport");
    assert!(
        v.showing_reduced(),
        "a drag over budget shows a reduced frame"
    );
    let reduced = frame(&harness).dimensions();
    assert!(
        reduced.0 * 3 < full.0 && reduced.1 * 3 < full.1,
        "{reduced:?} against {full:?}"
    );
    harness.event(super::pointer_button(to, button, false));
    harness.run();
    let v = harness.state().viewport().expect("viewport");
    assert!(!v.showing_reduced(), "the full frame follows the drag");
    let after = frame(&harness);
    assert_eq!(after.dimensions(), full);
    assert_ne!(after, before, "the right-drag turned the camera");
}
