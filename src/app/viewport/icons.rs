//! Light icons: a disc of constant size on screen at every light the viewport can place (point
//! lights, detached spotlights, the sun where its aim handle starts), coloured by the light's
//! diffuse colour with a glyph per kind (a point with rays, a cone along the spotlight's aim,
//! a sun's ring of rays). The selected ones are outlined, the active one brightest, the
//! hovered one ringed; a light behind a container or switched off is drawn faint. Icons are
//! what a click or a press picks, as Blender's and Godot's are: they stay pickable where the
//! light's cube is hidden or too small to hit. The frame's cubes stay as the lecture draws
//! them; the icons are drawn over them, and the gizmo over the icons.

use glam::DVec3;

use super::gizmo;
use super::picking::View;
use crate::app::document::{LightId, Selection};
use crate::scene::{Scene, light_cube_color};

/// An icon's radius on screen, in points.
pub const RADIUS: f32 = 9.0;
/// How near (in points) a press must land to an icon's centre to pick it (more than the
/// 8 points every hit area has at least).
pub const HIT: f32 = 12.0;

/// What an icon's glyph shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A point light.
    Point,
    /// A spotlight, with its aim on screen (a unit vector).
    Spot(egui::Vec2),
    /// The directional light.
    Sun,
}

/// One light's icon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Icon {
    /// Its light.
    pub light: LightId,
    /// Its centre on screen.
    pub at: egui::Pos2,
    /// What it shows.
    pub kind: Kind,
    /// The light's diffuse colour, brightest channel at 1.
    pub colour: egui::Color32,
    /// Its distance from the eye (the nearest is picked where icons overlap).
    pub distance: f64,
    /// A container stands between the eye and the light.
    pub hidden: bool,
    /// The light is on.
    pub enabled: bool,
}

/// The icons of `scene`'s lights in `view` that are in front of the eye, farthest first (the
/// order they are drawn in).
#[must_use]
pub fn icons(view: &View<'_>, scene: &Scene) -> Vec<Icon> {
    let eye = view.camera.basis_f64().eye;
    let colour = |c: [f32; 3]| {
        let [r, g, b] = light_cube_color(c).map(|v| (v * 255.0).round() as u8);
        egui::Color32::from_rgb(r, g, b)
    };
    let containers = crate::raycast::Containers::of(scene);
    let mut out: Vec<Icon> = LightId::all(scene)
        .filter_map(|light| {
            let (p, kind, diffuse) = match light {
                LightId::Sun => {
                    let sun = scene.directional_light.as_ref()?;
                    let t = gizmo::target(view, scene, light)?;
                    (t.at, Kind::Sun, sun.colors.diffuse)
                }
                LightId::Point(i) => {
                    let l = &scene.point_lights[i];
                    (to_d(l.position), Kind::Point, l.colors.diffuse)
                }
                LightId::Spot(i) => {
                    let l = scene.spot_lights.get(i).filter(|l| !l.attach_to_camera)?;
                    let p = to_d(l.position);
                    (
                        p,
                        Kind::Spot(aim_on_screen(view, p, to_d(l.direction))),
                        l.colors.diffuse,
                    )
                }
            };
            let at = view.project(p)?;
            let distance = (p - eye).length();
            let hidden = light != LightId::Sun && containers.hides(eye, p, 0.05);
            Some(Icon {
                light,
                at,
                kind,
                colour: colour(diffuse),
                distance,
                hidden,
                enabled: light.enabled(scene),
            })
        })
        .collect();
    out.sort_by(|a, b| b.distance.total_cmp(&a.distance));
    out
}

fn to_d(v: [f32; 3]) -> DVec3 {
    DVec3::from(v.map(f64::from))
}

/// The direction on screen of a spotlight at `p` aiming along `direction` (down where the
/// aim points at or away from the eye).
fn aim_on_screen(view: &View<'_>, p: DVec3, direction: DVec3) -> egui::Vec2 {
    let Some(d) = direction.try_normalize() else {
        return egui::Vec2::DOWN;
    };
    let depth = (p - view.camera.basis_f64().eye).length().max(1e-3);
    match (view.project(p), view.project(p + d * depth * 0.1)) {
        (Some(a), Some(b)) if (b - a).length() > 0.5 => (b - a).normalized(),
        _ => egui::Vec2::DOWN,
    }
}

/// The light whose icon is under `pos`, the nearest to the eye where icons overlap (one not
/// hidden by a container before one that is).
#[must_use]
pub fn at(icons: &[Icon], pos: egui::Pos2) -> Option<LightId> {
    icons
        .iter()
        .filter(|i| i.at.distance(pos) <= HIT)
        .min_by(|a, b| {
            (a.hidden, a.distance)
                .partial_cmp(&(b.hidden, b.distance))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .map(|i| i.light)
}

/// The light under `pos` in `view`: its icon's (see [`at`]), else the nearest light whose
/// cube, larger on screen than its icon, is under it and not hidden.
#[must_use]
pub fn light_at(view: &View<'_>, scene: &Scene, pos: egui::Pos2) -> Option<LightId> {
    light_among(&icons(view, scene), view, scene, pos)
}

/// [`light_at`] among `icons`, the scene's icons in `view` worked out already.
#[must_use]
pub fn light_among(
    icons: &[Icon],
    view: &View<'_>,
    scene: &Scene,
    pos: egui::Pos2,
) -> Option<LightId> {
    // The viewport draws no cube higher than a share of the frame.
    let largest =
        view.rect.height() * crate::render::shaders::gpu_types::NEAR_CUBE_SHARE as f32 / 2.0;
    let cubes = scene.render.show_light_cubes;
    at(icons, pos).or_else(|| {
        icons
            .iter()
            .filter(|i| {
                cubes
                    && i.kind != Kind::Sun
                    && !i.hidden
                    && i.enabled
                    && i.at.distance(pos) <= view.cube_radius(i.distance).min(largest)
            })
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .map(|i| i.light)
    })
}

/// The selection outline's colour (Blender's orange), and the active light's.
const SELECTED: egui::Color32 = egui::Color32::from_rgb(241, 136, 26);
const ACTIVE: egui::Color32 = egui::Color32::from_rgb(255, 214, 110);

/// Paints `icons` (see [`icons`]) in `rect`: the selected ones outlined, `hovered` ringed.
pub fn paint(
    painter: &egui::Painter,
    rect: egui::Rect,
    icons: &[Icon],
    selection: &Selection,
    hovered: Option<LightId>,
) {
    let painter = painter.with_clip_rect(rect);
    for icon in icons {
        let faint = icon.hidden || !icon.enabled;
        let colour = if icon.enabled {
            icon.colour
        } else {
            egui::Color32::from_gray(150)
        };
        let colour = if faint {
            colour.gamma_multiply(0.55)
        } else {
            colour
        };
        let c = icon.at;
        painter.circle_filled(
            c,
            RADIUS,
            egui::Color32::from_black_alpha(if faint { 90 } else { 150 }),
        );
        glyph(&painter, c, icon.kind, colour);
        let outline = if selection.active() == Some(icon.light) {
            Some((ACTIVE, 2.0))
        } else if selection.contains(icon.light) {
            Some((SELECTED, 2.0))
        } else if hovered == Some(icon.light) {
            Some((egui::Color32::from_white_alpha(200), 1.5))
        } else {
            None
        };
        if let Some((colour, width)) = outline {
            painter.circle_stroke(c, RADIUS + 1.5, egui::Stroke::new(width, colour));
        }
    }
}

/// The glyph of a `kind` of light at `c`.
fn glyph(painter: &egui::Painter, c: egui::Pos2, kind: Kind, colour: egui::Color32) {
    let stroke = egui::Stroke::new(1.5, colour);
    let rays = |from: f32, to: f32| {
        for k in 0..8 {
            let a = std::f32::consts::TAU * (k as f32) / 8.0;
            let d = egui::vec2(a.cos(), a.sin());
            painter.line_segment([c + d * from, c + d * to], stroke);
        }
    };
    match kind {
        Kind::Point => {
            painter.circle_filled(c, 3.5, colour);
            rays(5.0, 7.5);
        }
        Kind::Sun => {
            painter.circle_stroke(c, 3.5, stroke);
            rays(5.5, 8.0);
        }
        Kind::Spot(d) => {
            // A cone opening along the aim, its apex behind the centre.
            let side = d.rot90();
            let apex = c - d * 5.5;
            let base = c + d * 4.5;
            painter.add(egui::Shape::convex_polygon(
                vec![apex, base + side * 5.0, base - side * 5.0],
                colour,
                egui::Stroke::NONE,
            ));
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
    fn every_placeable_light_has_one_icon_and_the_flashlight_none() {
        let scene = Scene::classic();
        let icons = icons(&view(&scene), &scene);
        let lights: Vec<_> = icons.iter().map(|i| i.light).collect();
        // The sun and four point lights; the classic flashlight rides on the camera.
        assert_eq!(lights.len(), 5, "{lights:?}");
        assert!(lights.contains(&LightId::Sun));
        assert!(!lights.iter().any(|l| matches!(l, LightId::Spot(_))));
        // Farthest first.
        assert!(icons.windows(2).all(|w| w[0].distance >= w[1].distance));
    }

    #[test]
    fn a_press_near_an_icon_picks_its_light_and_the_nearest_wins() {
        let mut scene = Scene::classic();
        let v = view(&scene);
        let icons_now = icons(&v, &scene);
        let p0 = icons_now
            .iter()
            .find(|i| i.light == LightId::Point(0))
            .expect("point light 0 has an icon");
        assert_eq!(
            at(&icons_now, p0.at + egui::vec2(HIT - 1.0, 0.0)),
            Some(LightId::Point(0))
        );
        assert_eq!(at(&icons_now, p0.at + egui::vec2(HIT + 1.0, 0.0)), None);
        // A second light behind the first, on the same ray: the nearer one is picked.
        let eye = scene.camera.basis_f64().eye;
        let behind = eye + (to_d(scene.point_lights[0].position) - eye) * 1.5;
        scene.point_lights[1].position = behind.as_vec3().to_array();
        let v = view(&scene);
        let both = icons(&v, &scene);
        assert_eq!(at(&both, p0.at), Some(LightId::Point(0)));
    }
}
