//! The selected object's outline over the view: the edges of the unit cube its shape fills
//! (a plane's: its square), through its transform, in the selection's orange; an edge
//! crossing the eye's near plane is cut there.

use glam::DVec3;

use super::picking::View;
use crate::scene::Object;

/// The selection's colour.
pub const COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 160, 40);

/// The outline's edges in model space: the unit cube's twelve, or a plane's four.
fn edges(o: &Object) -> Vec<(DVec3, DVec3)> {
    let corner = |x: f64, y: f64, z: f64| DVec3::new(x, y, z) * 0.5;
    if crate::shapes::open(&o.shape) {
        let c =
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(x, z)| corner(x, 0.0, z));
        return (0..4).map(|k| (c[k], c[(k + 1) % 4])).collect();
    }
    let mut out = Vec::with_capacity(12);
    for axis in 0..3 {
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            let p = |t: f64| {
                let mut v = [0.0; 3];
                v[axis] = t;
                v[(axis + 1) % 3] = a;
                v[(axis + 2) % 3] = b;
                corner(v[0], v[1], v[2])
            };
            out.push((p(-1.0), p(1.0)));
        }
    }
    out
}

/// The part of the segment a–b in front of the eye's near plane, on screen.
fn on_screen(view: &View<'_>, a: DVec3, b: DVec3) -> Option<[egui::Pos2; 2]> {
    let basis = view.camera.basis_f64();
    let near = f64::from(view.camera.near) * 1.01;
    let depth = |p: DVec3| (p - basis.eye).dot(basis.front);
    let (da, db) = (depth(a), depth(b));
    if da < near && db < near {
        return None;
    }
    let cut = |p: DVec3, dp: f64, q: DVec3, dq: f64| {
        if dp >= near {
            p
        } else {
            p + (q - p) * ((near - dp) / (dq - dp))
        }
    };
    Some([
        view.project(cut(a, da, b, db))?,
        view.project(cut(b, db, a, da))?,
    ])
}

/// Paints `o`'s outline.
pub fn paint(painter: &egui::Painter, view: &View<'_>, o: &Object) {
    let painter = painter.with_clip_rect(view.rect);
    let m = o.world_from_model_f64();
    for (a, b) in edges(o) {
        if let Some(line) = on_screen(view, m.transform_point3(a), m.transform_point3(b)) {
            painter.line_segment(
                line,
                egui::Stroke::new(3.0, egui::Color32::from_black_alpha(140)),
            );
            painter.line_segment(line, egui::Stroke::new(1.5, COLOUR));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Shape;

    #[test]
    fn a_box_has_twelve_edges_of_unit_length_and_a_plane_four() {
        let cube = Object::default();
        let e = edges(&cube);
        assert_eq!(e.len(), 12);
        assert!(
            e.iter()
                .all(|(a, b)| ((*a - *b).length() - 1.0).abs() < 1e-12)
        );
        let plane = Object {
            shape: Shape::PLANE,
            ..Object::default()
        };
        let e = edges(&plane);
        assert_eq!(e.len(), 4);
        assert!(e.iter().all(|(a, b)| a.y == 0.0 && b.y == 0.0));
    }

    #[test]
    fn an_edge_through_the_eye_is_cut_at_the_near_plane() {
        let camera = crate::scene::Camera::default();
        let view = View::test_800x600(&camera);
        let eye = camera.basis_f64().eye;
        let front = camera.basis_f64().front;
        let line = on_screen(&view, eye - front * 2.0, eye + front * 2.0 + DVec3::X * 0.1);
        let [a, b] = line.expect("the part ahead is drawn");
        assert!(a.is_finite() && b.is_finite());
        assert!(on_screen(&view, eye - front, eye - front * 2.0).is_none());
    }
}
