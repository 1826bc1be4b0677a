//! Helpers drawn over the viewport for the selected lights, at a scale the user can read: a
//! point light's spheres where its F_att falls to half and to a tenth of its value at 1 unit
//! (each sphere's outline, or from inside it the horizontal great circle), labelled with
//! their distances, and its rated-range sphere as a faint outer ring only where that fits
//! in the view; a spotlight's inner and outer cones out to its half distance (or to the
//! first surface its axis meets, if nearer), four lines each and their rims, and its outer rim at the tenth distance, faint, where that is in
//! view. "…of every light" adds one compact ring per other light: its
//! half-distance outline (a spotlight's outer rim there). The sun's direction is its
//! gizmo's handle. They are painted by egui on top of the frame, so screenshots and exports
//! never contain them; each stretch is tested against the containers with the scene's ray
//! caster and drawn dimmed where one hides it, and everything is clipped to the viewport.

use glam::DVec3;

use super::picking::View;
use crate::app::document::LightId;
use crate::attenuation::{DEFAULT_THRESHOLD, f_att, rated_range};
use crate::scene::{Attenuation, Scene};

/// Points per circle.
const SEGMENTS: usize = 64;
/// The longest a spotlight's cone is drawn when its light reaches farther (world units).
const MAX_CONE: f64 = 1.0e4;

fn v3(p: [f32; 3]) -> DVec3 {
    DVec3::from(p.map(f64::from))
}

/// The distances a light's helpers show (world units; infinite where F_att never falls so).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// Where F_att falls to half its value at 1 unit.
    pub half: f64,
    /// Where it falls to a tenth of its value at 1 unit.
    pub tenth: f64,
    /// The rated range (F_att = 1/80.5, Ogre3D's yardstick).
    pub rated: f64,
}

/// The helper distances of `a`.
#[must_use]
pub fn reach(a: &Attenuation) -> Reach {
    let (c, l, q) = (
        f64::from(a.constant),
        f64::from(a.linear),
        f64::from(a.quadratic),
    );
    let at_one = f_att(c, l, q, 1.0);
    Reach {
        half: rated_range(c, l, q, 0.5 * at_one),
        tenth: rated_range(c, l, q, 0.1 * at_one),
        rated: rated_range(c, l, q, DEFAULT_THRESHOLD),
    }
}

/// How a helper line is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weight {
    /// The light's own helpers.
    Full,
    /// The rated range's outer ring.
    Faint,
}

/// One polyline of a helper (world space), how it is drawn, and its label (drawn at its
/// topmost point on screen).
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The points.
    pub points: Vec<DVec3>,
    /// How it is drawn.
    pub weight: Weight,
    /// Its label, if any.
    pub label: Option<String>,
}

impl Line {
    fn new(points: Vec<DVec3>, weight: Weight, label: Option<String>) -> Self {
        Self {
            points,
            weight,
            label,
        }
    }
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

/// The label of a distance: "half at 4.90" and the like.
fn label(what: &str, d: f64) -> String {
    if d >= 100.0 {
        format!("{what} at {d:.0}")
    } else {
        format!("{what} at {d:.2}")
    }
}

/// Whether the outline of the sphere of `radius` around `centre` lies within the view.
fn fits(view: &View<'_>, eye: DVec3, centre: DVec3, radius: f64) -> bool {
    sphere_silhouette(eye, centre, radius).is_some_and(|points| {
        points
            .iter()
            .all(|p| view.project(*p).is_some_and(|q| view.rect.contains(q)))
    })
}

/// The polylines that show `light`: its own helpers (`compact`: the one ring of "…of every
/// light").
#[must_use]
pub fn lines(view: &View<'_>, scene: &Scene, light: LightId, compact: bool) -> Vec<Line> {
    let eye = scene.camera.basis_f64().eye;
    let usable = |d: f64| d.is_finite() && d > 0.0;
    match light {
        LightId::Point(i) => {
            let Some(l) = scene.point_lights.get(i) else {
                return Vec::new();
            };
            let (c, r) = (v3(l.position), reach(&l.attenuation));
            let mut out = Vec::new();
            // From inside a sphere every circle of it runs across the whole view: the
            // light's point says "inside" instead.
            let mut inside = Vec::new();
            let spheres: &[(&str, f64)] = if compact {
                &[("half", r.half)]
            } else {
                &[("half", r.half), ("tenth", r.tenth)]
            };
            for &(what, d) in spheres.iter().filter(|(_, d)| usable(*d)) {
                match sphere_silhouette(eye, c, d) {
                    Some(ring) => {
                        let text = (!compact).then(|| label(what, d));
                        out.push(Line::new(ring, Weight::Full, text));
                    }
                    None => inside.push(label(what, d)),
                }
            }
            if !inside.is_empty() && !compact {
                let text = format!("the eye is inside: {}", inside.join(", "));
                out.push(Line::new(vec![c], Weight::Full, Some(text)));
            }
            if !compact
                && usable(r.rated)
                && let Some(ring) =
                    sphere_silhouette(eye, c, r.rated).filter(|_| fits(view, eye, c, r.rated))
            {
                let text = Some(label("rated", r.rated));
                out.push(Line::new(ring, Weight::Faint, text));
            }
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
            let r = reach(&l.attenuation);
            if !usable(r.half) {
                return Vec::new();
            }
            let rim = |cutoff: f32, length: f64| {
                let half = f64::from(cutoff).to_radians();
                circle(apex + dir * length * half.cos(), dir, length * half.sin())
            };
            // Out to the half distance, or to the first surface the axis meets if nearer:
            // where the cone lands is what it lights.
            let lands = crate::raycast::first_container_surface(scene, apex, dir)
                .map(|(t, _)| t)
                .filter(|t| t.is_finite() && *t > 0.0 && *t < r.half);
            let length = lands.unwrap_or(r.half).min(MAX_CONE);
            if compact {
                return vec![Line::new(
                    rim(l.outer_cutoff_deg, length),
                    Weight::Full,
                    None,
                )];
            }
            let mut out = Vec::new();
            for (n, cutoff) in [l.inner_cutoff_deg, l.outer_cutoff_deg]
                .into_iter()
                .enumerate()
            {
                let rim = rim(cutoff, length);
                for k in (0..SEGMENTS).step_by(SEGMENTS / 4) {
                    // In short stretches, so the part a container hides is drawn dimmed.
                    let line = (0..=16).map(|j| apex + (rim[k] - apex) * (f64::from(j) / 16.0));
                    out.push(Line::new(line.collect(), Weight::Full, None));
                }
                let text = (n == 1).then(|| {
                    if lands.is_some() {
                        label("lands", length)
                    } else {
                        label("half", length)
                    }
                });
                out.push(Line::new(rim, Weight::Full, text));
            }
            // Where it falls to a tenth: the outer rim there, faint, where it is in view.
            if usable(r.tenth) {
                let far = rim(l.outer_cutoff_deg, r.tenth.min(MAX_CONE));
                let seen = far
                    .iter()
                    .all(|p| view.project(*p).is_some_and(|q| view.rect.contains(q)));
                if seen {
                    out.push(Line::new(far, Weight::Faint, Some(label("tenth", r.tenth))));
                }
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

/// Paints `light`'s helpers over the viewport in `view.rect` (`compact`: the one ring of
/// "…of every light").
pub fn paint(
    painter: &egui::Painter,
    view: &View<'_>,
    scene: &Scene,
    light: LightId,
    compact: bool,
) {
    let colour = egui::Color32::from_rgb(255, 200, 40);
    let eye = scene.camera.basis_f64().eye;
    let painter = painter.with_clip_rect(view.rect);
    for line in lines(view, scene, light, compact) {
        let shown = match line.weight {
            Weight::Full => colour,
            Weight::Faint => colour.gamma_multiply(0.45),
        };
        let dim = shown.gamma_multiply(0.3);
        let mut top: Option<egui::Pos2> = None;
        for pair in line.points.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let (Some(pa), Some(pb)) = (view.project(a), view.project(b)) else {
                continue;
            };
            if view.rect.contains(pa) && top.is_none_or(|t| pa.y < t.y) {
                top = Some(pa);
            }
            let hide = hidden(scene, eye, (a + b) / 2.0);
            let stroke = egui::Stroke::new(1.5, if hide { dim } else { shown });
            painter.line_segment([pa, pb], stroke);
        }
        if let (Some(text), Some(at)) = (&line.label, top) {
            // Never under the overlay's line of figures along the top.
            let at = egui::pos2(at.x, at.y.max(view.rect.top() + 44.0));
            super::overlay::on_plate(
                &painter,
                at - egui::vec2(0.0, 3.0),
                egui::Align2::CENTER_BOTTOM,
                text,
                egui::FontId::proportional(12.0),
                shown,
            );
        }
        // A point's label (the eye inside its spheres) goes below its icon.
        if let ([p], Some(text)) = (line.points.as_slice(), &line.label)
            && let Some(at) = view.project(*p)
        {
            super::overlay::on_plate(
                &painter,
                at + egui::vec2(0.0, super::icons::RADIUS + 4.0),
                egui::Align2::CENTER_TOP,
                text,
                egui::FontId::proportional(12.0),
                shown,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(scene: &Scene) -> View<'_> {
        View::test_800x600(&scene.camera)
    }

    #[test]
    fn from_inside_its_spheres_a_light_draws_no_circle_across_the_view_but_says_so() {
        let scene = Scene::classic();
        // Point light 0 is 1.24 units from the classic eye, inside its half sphere (4.99).
        let lines = lines(&view(&scene), &scene, LightId::Point(0), false);
        assert!(
            lines
                .iter()
                .all(|l| l.points.len() == 1 || l.label.as_deref() != Some("half at 4.99"))
        );
        let inside: Vec<_> = lines.iter().filter(|l| l.points.len() == 1).collect();
        assert_eq!(inside.len(), 1);
        let text = inside[0].label.as_deref().unwrap_or_default();
        assert!(
            text.contains("inside") && text.contains("half at 4.99"),
            "{text}"
        );
        // Seen from far away, the same light has its two rings and no such label.
        let mut far = Scene::classic();
        far.camera.position = [0.0, 0.0, 60.0];
        let lines = super::lines(&view(&far), &far, LightId::Point(0), false);
        assert!(lines.iter().all(|l| l.points.len() > 1));
        assert!(
            lines
                .iter()
                .any(|l| l.label.as_deref() == Some("half at 4.99"))
        );
    }
}
