//! The ground grid and the world axes, drawn over the frame in the editor only (never in an
//! export). The grid lies on the floor under the scene (the plane at the lowest point of its
//! containers), centred below where the view looks, its spacing a power of ten that suits
//! the distance (labelled in the viewport's corner); the world's x and z axes run across it
//! in red and blue through the point under the origin, and a green line rises from there to
//! the origin. A selected light gets a drop line to the floor and a cross where it lands:
//! the cue for how high and where it is. Any part a container hides is left out (a ray cast
//! per short segment), so the grid never shows through the boxes it stands under.

use glam::DVec3;

use super::picking::View;
use crate::app::document::Selection;
use crate::raycast::Containers;
use crate::scene::Scene;

/// Grid lines each side of the centre.
pub const HALF_LINES: i32 = 10;
/// Segments each grid line is cut into for the hidden-part test.
const SEGMENTS: i32 = 16;

/// Where and how fine the grid is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The floor's height (y).
    pub floor: f64,
    /// The distance between lines (a power of ten).
    pub spacing: f64,
    /// The grid's centre on the floor (x, z), on a line crossing.
    pub centre: [f64; 2],
}

/// The floor under `scene`: the lowest point of its objects (0 without any).
#[must_use]
pub fn floor(scene: &Scene) -> f64 {
    let lowest = scene
        .objects
        .iter()
        .map(|o| crate::shapes::lowest_y(&o.shape, &o.world_from_model_f64()))
        .fold(f64::INFINITY, f64::min);
    if lowest.is_finite() { lowest } else { 0.0 }
}

/// The grid for the view of `scene` (its camera).
#[must_use]
pub fn grid(scene: &Scene) -> Grid {
    let floor = floor(scene);
    let b = scene.camera.basis_f64();
    // Under where the view looks: its centre ray's landing on the floor, not too far off;
    // looking up, the point under the eye.
    let height = (b.eye.y - floor).abs().max(1e-3);
    let under_eye = DVec3::new(b.eye.x, floor, b.eye.z);
    let look = if b.front.y * (floor - b.eye.y) > 1e-6 {
        let t = ((floor - b.eye.y) / b.front.y).min(height * 8.0);
        b.eye + b.front * t
    } else {
        under_eye + DVec3::new(b.front.x, 0.0, b.front.z).normalize_or_zero() * height
    };
    // Lines a power of ten apart that suit the eye's height over the floor (a view along
    // the floor would pick the far point's, too coarse for what is near), the grid centred
    // toward where the view looks but always reaching the ground under the eye.
    let spacing = 10f64
        .powf(
            (height.max(look.distance(b.eye) / 8.0) / 2.0)
                .log10()
                .floor(),
        )
        .clamp(1e-3, 1e4);
    let reach = 0.5 * f64::from(HALF_LINES) * spacing;
    let look = under_eye + (look - under_eye).clamp_length_max(reach);
    let snap = |v: f64| (v / spacing).round() * spacing;
    Grid {
        floor,
        spacing,
        centre: [snap(look.x), snap(look.z)],
    }
}

const MINOR: egui::Color32 = egui::Color32::from_rgba_premultiplied(64, 64, 64, 64);
const X_AXIS: egui::Color32 = egui::Color32::from_rgb(200, 70, 60);
const Y_AXIS: egui::Color32 = egui::Color32::from_rgb(90, 190, 80);
const Z_AXIS: egui::Color32 = egui::Color32::from_rgb(70, 120, 220);

/// The stretches of the line from `a` to `b` a container does not hide, on screen: each a
/// polyline of the visible pieces in a row (one shape to draw, not one per piece).
fn visible(
    view: &View<'_>,
    containers: &Containers,
    a: DVec3,
    b: DVec3,
    parts: i32,
) -> Vec<Vec<egui::Pos2>> {
    let eye = view.camera.basis_f64().eye;
    let mut out: Vec<Vec<egui::Pos2>> = Vec::new();
    let mut open = false;
    for k in 0..parts {
        let p0 = a.lerp(b, f64::from(k) / f64::from(parts));
        let p1 = a.lerp(b, f64::from(k + 1) / f64::from(parts));
        let seen = !containers.hides(eye, (p0 + p1) / 2.0, 1e-3);
        match (seen, view.project(p0), view.project(p1)) {
            (true, Some(q0), Some(q1)) => {
                if open && let Some(run) = out.last_mut() {
                    run.push(q1);
                } else {
                    out.push(vec![q0, q1]);
                }
                open = true;
            }
            _ => open = false,
        }
    }
    out
}

/// Paints the grid `g` (the scene's, see [`grid`]), the world axes, and the drop lines of
/// the `selection`'s lights.
pub fn paint(
    painter: &egui::Painter,
    view: &View<'_>,
    scene: &Scene,
    g: &Grid,
    selection: &Selection,
) {
    let painter = painter.with_clip_rect(view.rect);
    let containers = Containers::of(scene);
    let half = f64::from(HALF_LINES) * g.spacing;
    let [cx, cz] = g.centre;
    let y = g.floor;
    let line = |a: DVec3, b: DVec3, colour: egui::Color32, width: f32| {
        for run in visible(view, &containers, a, b, SEGMENTS) {
            painter.add(egui::Shape::line(run, egui::Stroke::new(width, colour)));
        }
    };
    for k in -HALF_LINES..=HALF_LINES {
        let o = f64::from(k) * g.spacing;
        // Lines of constant x (along z) and of constant z (along x), the axes apart.
        let x = cx + o;
        if x.abs() > g.spacing * 1e-6 {
            line(
                DVec3::new(x, y, cz - half),
                DVec3::new(x, y, cz + half),
                MINOR,
                1.0,
            );
        }
        let z = cz + o;
        if z.abs() > g.spacing * 1e-6 {
            line(
                DVec3::new(cx - half, y, z),
                DVec3::new(cx + half, y, z),
                MINOR,
                1.0,
            );
        }
    }
    // The world axes through the point under the origin, where the grid reaches them.
    if (cz - half..=cz + half).contains(&0.0) {
        line(
            DVec3::new(cx - half, y, 0.0),
            DVec3::new(cx + half, y, 0.0),
            X_AXIS,
            1.5,
        );
    }
    if (cx - half..=cx + half).contains(&0.0) {
        line(
            DVec3::new(0.0, y, cz - half),
            DVec3::new(0.0, y, cz + half),
            Z_AXIS,
            1.5,
        );
    }
    line(DVec3::new(0.0, y, 0.0), DVec3::ZERO, Y_AXIS, 1.5);
    // Each selected light's drop line and landing cross.
    for light in selection.iter() {
        let Some(p) = super::gizmo::movable(scene, light) else {
            continue;
        };
        let foot = DVec3::new(p.x, y, p.z);
        line(p, foot, egui::Color32::from_white_alpha(110), 1.0);
        let r = g.spacing * 0.15;
        for d in [DVec3::X, DVec3::Z] {
            line(
                foot - d * r,
                foot + d * r,
                egui::Color32::from_white_alpha(160),
                1.5,
            );
        }
    }
}

/// The grid's label: its spacing and the floor's height.
#[must_use]
pub fn label(g: &Grid) -> String {
    let unit = if (g.spacing - 1.0).abs() < 1e-9 {
        "1 unit".to_owned()
    } else {
        // A power of ten: as many decimals as it has below 1.
        let decimals = (-g.spacing.log10().round()).max(0.0) as usize;
        format!("{:.decimals$} units", g.spacing)
    };
    format!("grid {unit} · floor y = {:.2}", g.floor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_classic_floor_is_under_its_lowest_container_and_the_grid_is_one_unit() {
        let scene = Scene::classic();
        let f = floor(&scene);
        // The lowest container sits at y = -2.2, turned: its lowest corner lies below.
        assert!(f < -2.2 && f > -2.2 - 0.87, "{f}");
        let g = grid(&scene);
        assert!((g.spacing - 1.0).abs() < 1e-12, "{g:?}");
        assert_eq!(g.floor, f);
    }

    #[test]
    fn the_spacing_grows_by_tens_with_the_distance() {
        let mut scene = Scene::classic();
        scene.camera.pitch_deg = -60.0;
        let near = grid(&scene).spacing;
        scene.camera.position[1] = 200.0;
        let far = grid(&scene).spacing;
        assert!(far >= near * 10.0, "{near} then {far}");
        assert!((far.log10() - far.log10().round()).abs() < 1e-9);
    }
}
