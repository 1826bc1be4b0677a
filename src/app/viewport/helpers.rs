//! Helpers drawn over the viewport for the selected light: a point light's rated-range
//! sphere (its silhouette and three great circles), a spotlight's inner and outer cones out
//! to its rated range (the sun's direction is its gizmo's handle). They are painted by egui on top of
//! the frame, so screenshots and exports never contain them; each stretch is tested against
//! the containers with the scene's ray caster and drawn dimmed where one hides it.

use glam::DVec3;

use super::picking::View;
use crate::app::document::LightId;
use crate::attenuation::{DEFAULT_THRESHOLD, rated_range};
use crate::scene::{Attenuation, Scene};

/// Points per circle.
const SEGMENTS: usize = 64;
/// The longest a spotlight's cone is drawn when its light reaches farther (world units).
const MAX_CONE: f64 = 1.0e4;

fn v3(p: [f32; 3]) -> DVec3 {
    DVec3::from(p.map(f64::from))
}

fn reach(a: &Attenuation) -> f64 {
    rated_range(
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
        DEFAULT_THRESHOLD,
    )
}

/// Two unit vectors perpendicular to `n` and to each other.
fn plane_basis(n: DVec3) -> (DVec3, DVec3) {
    let n = n.normalize();
    let helper = if n.y.abs() < 0.9 { DVec3::Y } else { DVec3::X };
    let u = n.cross(helper).normalize();
    (u, n.cross(u))
}

/// The circle of `radius` around `centre` in the plane normal to `normal`.
fn circle(centre: DVec3, normal: DVec3, radius: f64) -> Vec<DVec3> {
    let (u, v) = plane_basis(normal);
    (0..=SEGMENTS)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
            centre + (u * t.cos() + v * t.sin()) * radius
        })
        .collect()
}

/// The outline of a sphere seen from `eye` (None from inside it).
#[must_use]
pub fn sphere_silhouette(eye: DVec3, centre: DVec3, radius: f64) -> Option<Vec<DVec3>> {
    let to_eye = eye - centre;
    let d2 = to_eye.length_squared();
    if d2 <= radius * radius {
        return None;
    }
    let k = radius * radius / d2;
    Some(circle(
        centre + to_eye * k,
        to_eye,
        radius * (1.0 - k).sqrt(),
    ))
}

/// The polylines (world space) that show the selected light.
#[must_use]
pub fn lines(scene: &Scene, light: LightId) -> Vec<Vec<DVec3>> {
    let eye = scene.camera.basis_f64().eye;
    match light {
        LightId::Point(i) => {
            let Some(l) = scene.point_lights.get(i) else {
                return Vec::new();
            };
            let (c, r) = (v3(l.position), reach(&l.attenuation));
            if !(r.is_finite() && r > 0.0) {
                return Vec::new();
            }
            let mut out: Vec<Vec<DVec3>> = [DVec3::X, DVec3::Y, DVec3::Z]
                .into_iter()
                .map(|n| circle(c, n, r))
                .collect();
            out.extend(sphere_silhouette(eye, c, r));
            out
        }
        LightId::Spot(i) => {
            let Some(l) = scene.spot_lights.get(i).filter(|l| !l.attach_to_camera) else {
                return Vec::new();
            };
            let apex = v3(l.position);
            let Some(dir) = v3(l.direction).try_normalize() else {
                return Vec::new();
            };
            let length = reach(&l.attenuation).min(MAX_CONE);
            let mut out = Vec::new();
            for cutoff in [l.inner_cutoff_deg, l.outer_cutoff_deg] {
                let half = f64::from(cutoff).to_radians();
                let rim = circle(apex + dir * length * half.cos(), dir, length * half.sin());
                for k in (0..SEGMENTS).step_by(SEGMENTS / 8) {
                    out.push(vec![apex, rim[k]]);
                }
                out.push(rim);
            }
            out
        }
        // The sun's direction is its gizmo's aim handle (`gizmo`).
        LightId::Sun => Vec::new(),
    }
}

/// Whether a container hides world point `p` from the eye.
fn hidden(scene: &Scene, eye: DVec3, p: DVec3) -> bool {
    let to = p - eye;
    let distance = to.length();
    distance > 0.0
        && crate::raycast::first_container_hit(scene, eye, to / distance)
            .is_some_and(|(t, _)| t < distance - 1e-3)
}

/// Paints the selected light's helpers over the viewport in `view.rect`.
pub fn paint(painter: &egui::Painter, view: &View<'_>, scene: &Scene, light: LightId) {
    let colour = egui::Color32::from_rgb(255, 200, 40);
    let dim = colour.gamma_multiply(0.3);
    let eye = scene.camera.basis_f64().eye;
    let painter = painter.with_clip_rect(view.rect);
    for line in lines(scene, light) {
        for pair in line.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let (Some(pa), Some(pb)) = (view.project(a), view.project(b)) else {
                continue;
            };
            let hide = hidden(scene, eye, (a + b) / 2.0);
            let stroke = egui::Stroke::new(1.5, if hide { dim } else { colour });
            painter.line_segment([pa, pb], stroke);
        }
    }
}
