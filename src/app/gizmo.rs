//! The translate gizmo of the selected point light or spotlight: three axis handles (x red,
//! y green, z blue) from the light's centre. Dragging one moves the light along that axis
//! only, by the distance the pointer moved in the scene (the point of the axis nearest the
//! pointer's ray); holding Ctrl snaps the coordinate to 0.25 units. Every frame of a drag is
//! an `Action::Edit`, and the drag as a whole is one undo step (the editor's gesture rule).
//! Written for lightlab: transform-gizmo 0.9 needs egui 0.34 and a newer Rust than the 1.95
//! here.

use glam::DVec3;

use super::panels::lights::Selection;
use super::picking::View;
use crate::scene::Scene;

/// A handle's length on screen, in points.
pub const HANDLE_POINTS: f32 = 70.0;
/// How near the pointer must press to a handle, in points.
pub const GRAB_POINTS: f32 = 6.0;
/// Ctrl snaps a dragged coordinate to multiples of this (world units).
pub const SNAP: f64 = 0.25;

const AXES: [DVec3; 3] = [DVec3::X, DVec3::Y, DVec3::Z];
const COLOURS: [egui::Color32; 3] = [
    egui::Color32::from_rgb(230, 70, 60),
    egui::Color32::from_rgb(90, 200, 80),
    egui::Color32::from_rgb(70, 130, 240),
];

/// A drag of one axis handle in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// The light being moved.
    pub light: Selection,
    /// 0, 1, 2: x, y, z.
    pub axis: usize,
    /// Its position when the drag began.
    pub start: DVec3,
    /// The axis parameter under the pointer when the drag began.
    pub t0: f64,
}

/// The position of the selected light, if it can be moved (a point light, or a spotlight not
/// attached to the camera).
#[must_use]
pub fn movable(scene: &Scene, selection: Selection) -> Option<DVec3> {
    let p = match selection {
        Selection::Point(i) => scene.point_lights.get(i).map(|l| l.position),
        Selection::Spot(i) => scene
            .spot_lights
            .get(i)
            .filter(|l| !l.attach_to_camera)
            .map(|l| l.position),
        Selection::Sun => None,
    }?;
    Some(DVec3::from(p.map(f64::from)))
}

/// The three handles on screen: (axis, from, to), or None where the light is behind the eye.
#[must_use]
pub fn handles(view: &View<'_>, p: DVec3) -> Option<Vec<(usize, egui::Pos2, egui::Pos2)>> {
    let centre = view.project(p)?;
    let b = view.camera.basis_f64();
    let depth = (p - b.eye).dot(b.front).max(1e-6);
    // World units per point at the light's depth.
    let per_point = 2.0 * depth * (f64::from(view.camera.fov_deg).to_radians() / 2.0).tan()
        / f64::from(view.rect.height().max(1.0));
    let length = f64::from(HANDLE_POINTS) * per_point;
    Some(
        AXES.iter()
            .enumerate()
            .filter_map(|(k, a)| Some((k, centre, view.project(p + *a * length)?)))
            .collect(),
    )
}

fn segment_distance(p: egui::Pos2, a: egui::Pos2, b: egui::Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// The handle under `pos`, if any (the nearest).
#[must_use]
pub fn grab(view: &View<'_>, p: DVec3, pos: egui::Pos2) -> Option<usize> {
    handles(view, p)?
        .into_iter()
        .map(|(k, a, b)| (segment_distance(pos, a, b), k))
        .filter(|(d, _)| *d <= GRAB_POINTS)
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(_, k)| k)
}

/// The parameter t of the point of the line `origin + axis·t` nearest the ray under `pos`.
#[must_use]
pub fn axis_parameter(view: &View<'_>, origin: DVec3, axis: usize, pos: egui::Pos2) -> Option<f64> {
    let u = AXES[axis];
    let eye = view.camera.basis_f64().eye;
    let v = view.ray(pos);
    let w0 = origin - eye;
    let (b, d, e) = (u.dot(v), u.dot(w0), v.dot(w0));
    let denom = 1.0 - b * b;
    (denom > 1e-9).then(|| (b * e - d) / denom)
}

/// Where the drag puts the light for the pointer at `pos` (Ctrl: `snap`).
#[must_use]
pub fn dragged_to(view: &View<'_>, drag: &Drag, pos: egui::Pos2, snap: bool) -> Option<DVec3> {
    let t = axis_parameter(view, drag.start, drag.axis, pos)?;
    let mut p = drag.start + AXES[drag.axis] * (t - drag.t0);
    if snap {
        p[drag.axis] = (p[drag.axis] / SNAP).round() * SNAP;
    }
    p.is_finite().then_some(p)
}

/// Paints the handles of the light at `p` (the dragged one brighter).
pub fn paint(painter: &egui::Painter, view: &View<'_>, p: DVec3, active: Option<usize>) {
    let painter = painter.with_clip_rect(view.rect);
    for (k, a, b) in handles(view, p).unwrap_or_default() {
        let width = if active == Some(k) { 4.0 } else { 2.5 };
        painter.line_segment([a, b], egui::Stroke::new(width, COLOURS[k]));
        painter.circle_filled(b, 4.0, COLOURS[k]);
    }
}
