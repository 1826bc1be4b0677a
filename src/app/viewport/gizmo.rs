//! The translate gizmo of the selected object, point light or spotlight: three axis handles (x red,
//! y green, z blue) from its centre (an object's: its position). Dragging one moves it along that
//! axis only, by the distance the pointer moved in the scene (the point of the axis nearest the
//! pointer's ray); holding Ctrl snaps the coordinate to 0.25 units. A spotlight also has an aim
//! handle (white, along its direction): dragging it points the light at the pointer (on the plane
//! through the handle facing the view); Ctrl snaps azimuth and elevation to 5°. The ring at the
//! centre moves the light freely in the plane facing the view, and the three small squares move it
//! in the yz, zx and xy planes (Ctrl: the moved coordinates snapped). The sun has only an aim
//! handle, a few units ahead of the eye, low on the right of the view. Every frame of a drag is an
//! `Action::Edit`, and the drag as a whole is one undo step (the editor's gesture rule); Esc or a
//! right click during a drag puts the light back exactly and leaves no step.
//! Written for lightlab: transform-gizmo 0.9 needs egui 0.34 and a newer Rust than the 1.95
//! here.

use glam::DVec3;

use super::picking::View;
use crate::app::action::{Action, Editor};
use crate::app::document::{LightId, Subject};
use crate::scene::Scene;

/// A handle's length on screen, in points.
pub const HANDLE_POINTS: f32 = 70.0;
/// How near the pointer must press to a handle, in points.
pub const GRAB_POINTS: f32 = 6.0;
/// The centre ring's radius, in points: all of the disc inside it grabs the light (a
/// target the hand finds even where the light's cube is under it).
pub const RING_POINTS: f32 = 11.0;
/// Ctrl snaps a dragged coordinate to multiples of this (world units).
pub const SNAP: f64 = 0.25;
/// Ctrl snaps an aimed direction's azimuth and elevation to multiples of this (degrees).
pub const SNAP_DEG: f64 = 5.0;
/// Which handle is dragged: an axis (0, 1, 2: x, y, z), a spotlight's or the sun's aim, or
/// the centre (free move parallel to the view).
pub const AIM: usize = 3;
/// The centre handle: moves the light in the plane facing the view.
pub const FREE: usize = 4;
/// The plane handles: `PLANES + k` moves the light in the plane normal to axis k.
pub const PLANES: usize = 5;
/// How far ahead of the eye the sun's direction handle sits (world units).
pub const SUN_HANDLE_DISTANCE: f64 = 4.0;

const AXES: [DVec3; 3] = [DVec3::X, DVec3::Y, DVec3::Z];
const COLOURS: [egui::Color32; 3] = [
    egui::Color32::from_rgb(230, 70, 60),
    egui::Color32::from_rgb(90, 200, 80),
    egui::Color32::from_rgb(70, 130, 240),
];

/// A drag of one axis handle in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// The light or object being moved.
    pub subject: Subject,
    /// 0, 1, 2: x, y, z; [`AIM`]: the spotlight's aim handle.
    pub axis: usize,
    /// Its position when the drag began.
    pub start: DVec3,
    /// The axis parameter under the pointer when the drag began (the aim handle: its tip's
    /// depth then).
    pub t0: f64,
    /// The point under the pointer when the drag began, on the plane through `start` facing
    /// the view (the centre handle).
    pub grip: DVec3,
    /// What the drag changes, exactly as it was when it began: the light's position, or
    /// for the aim handle its direction (put back by Esc or a right click).
    pub before: [f32; 3],
    /// Esc or a right click ended it: nothing moves until the button is released.
    pub cancelled: bool,
}

/// What the gizmo of a selection works on: the point its handles start from, the direction
/// its aim handle shows, and whether it has axis and centre handles (the sun has only aim).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Where the handles start.
    pub at: DVec3,
    /// The direction of the aim handle, if any.
    pub aim: Option<DVec3>,
    /// Axis and centre handles (a light that can move).
    pub moves: bool,
}

/// The gizmo of `subject` in `view`, if it has one: an object or a point light (move), a
/// detached spotlight (move and aim), the sun (aim, from a point ahead of the eye).
#[must_use]
pub fn target(view: &View<'_>, scene: &Scene, subject: impl Into<Subject>) -> Option<Target> {
    let light = match subject.into() {
        Subject::Object(i) => {
            return scene.objects.get(i).map(|o| Target {
                at: DVec3::from(o.position.map(f64::from)),
                aim: None,
                moves: true,
            });
        }
        Subject::Light(light) => light,
    };
    if light == LightId::Sun {
        let d = DVec3::from(scene.directional_light.as_ref()?.direction.map(f64::from))
            .try_normalize()?;
        // Off the view's centre (low on the right), so drags there still orbit the view.
        let b = view.camera.basis_f64();
        let corner = view.rect.lerp_inside(egui::vec2(0.8, 0.78));
        return Some(Target {
            at: b.eye + view.ray(corner) * SUN_HANDLE_DISTANCE,
            aim: Some(d),
            moves: false,
        });
    }
    Some(Target {
        at: movable(scene, light)?,
        aim: aim_direction(scene, light),
        moves: true,
    })
}

/// The point under `pos` on the plane through `p` facing the view.
#[must_use]
pub fn on_view_plane(view: &View<'_>, p: DVec3, pos: egui::Pos2) -> Option<DVec3> {
    let b = view.camera.basis_f64();
    let ray = view.ray(pos);
    let denom = ray.dot(b.front);
    (denom.abs() > 1e-9).then(|| b.eye + ray * ((p - b.eye).dot(b.front) / denom))
}

/// The position of the selected light, if it can be moved (a point light, or a spotlight not
/// attached to the camera).
#[must_use]
pub fn movable(scene: &Scene, light: LightId) -> Option<DVec3> {
    movable_position(scene, light).map(|p| DVec3::from(p.map(f64::from)))
}

/// [`movable`], exactly as the scene holds it.
#[must_use]
pub fn movable_position(scene: &Scene, light: LightId) -> Option<[f32; 3]> {
    match light {
        LightId::Point(i) => scene.point_lights.get(i).map(|l| l.position),
        LightId::Spot(i) => scene
            .spot_lights
            .get(i)
            .filter(|l| !l.attach_to_camera)
            .map(|l| l.position),
        LightId::Sun => None,
    }
}

/// The selected spotlight's direction (unit), if it has an aim handle.
#[must_use]
pub fn aim_direction(scene: &Scene, light: LightId) -> Option<DVec3> {
    let LightId::Spot(i) = light else {
        return None;
    };
    let l = scene.spot_lights.get(i).filter(|l| !l.attach_to_camera)?;
    DVec3::from(l.direction.map(f64::from)).try_normalize()
}

/// A handle's world length at `p` (so it is [`HANDLE_POINTS`] long on screen).
fn handle_length(view: &View<'_>, p: DVec3) -> f64 {
    let b = view.camera.basis_f64();
    let depth = (p - b.eye).dot(b.front).max(1e-6);
    // World units per point at the light's depth.
    let per_point = 2.0 * depth * (f64::from(view.camera.fov_deg).to_radians() / 2.0).tan()
        / f64::from(view.rect.height().max(1.0));
    f64::from(HANDLE_POINTS) * per_point
}

/// The line handles of a gizmo `t` on screen: (handle, from, to), the axes (where it moves)
/// then the aim handle (where it aims); None where its point is behind the eye.
#[must_use]
pub fn handles_for(view: &View<'_>, t: &Target) -> Option<Vec<(usize, egui::Pos2, egui::Pos2)>> {
    let (p, aim) = (t.at, t.aim);
    let centre = view.project(p)?;
    let length = handle_length(view, p);
    let mut out: Vec<_> = if t.moves {
        AXES.iter()
            .enumerate()
            .filter_map(|(k, a)| Some((k, centre, view.project(p + *a * length)?)))
            .collect()
    } else {
        Vec::new()
    };
    if let Some(d) = aim
        && let Some(tip) = view.project(p + d * length * 1.5)
    {
        out.push((AIM, centre, tip));
    }
    Some(out)
}

/// The direction from `apex` to the pointer, on the plane facing the view at `depth` (the
/// aim handle's tip's when the drag began; Ctrl: azimuth and elevation snapped to
/// [`SNAP_DEG`]).
#[must_use]
pub fn aimed(
    view: &View<'_>,
    apex: DVec3,
    depth: f64,
    pos: egui::Pos2,
    snap: bool,
) -> Option<DVec3> {
    let b = view.camera.basis_f64();
    let ray = view.ray(pos);
    let denom = ray.dot(b.front);
    if denom.abs() < 1e-9 {
        return None;
    }
    let s = depth / denom;
    let d = (b.eye + ray * s - apex).try_normalize()?;
    if !snap {
        return Some(d);
    }
    let step = SNAP_DEG.to_radians();
    let azimuth = (d.z.atan2(d.x) / step).round() * step;
    let elevation = (d.y.clamp(-1.0, 1.0).asin() / step).round() * step;
    Some(DVec3::new(
        azimuth.cos() * elevation.cos(),
        elevation.sin(),
        azimuth.sin() * elevation.cos(),
    ))
}

/// How far ahead of the eye the aim handle's tip is (along the view).
#[must_use]
pub fn aim_depth(view: &View<'_>, apex: DVec3, direction: DVec3) -> f64 {
    let b = view.camera.basis_f64();
    (apex + direction * handle_length(view, apex) * 1.5 - b.eye).dot(b.front)
}

fn segment_distance(p: egui::Pos2, a: egui::Pos2, b: egui::Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// The two axes of the plane normal to axis `k`.
const fn in_plane(k: usize) -> (usize, usize) {
    ((k + 1) % 3, (k + 2) % 3)
}

/// The centre of the square handle of the plane normal to axis `k` (world space).
#[must_use]
pub fn plane_handle(view: &View<'_>, p: DVec3, k: usize) -> DVec3 {
    let (a, b) = in_plane(k);
    p + (AXES[a] + AXES[b]) * (0.35 * handle_length(view, p))
}

/// The point under `pos` on the plane through `p` normal to axis `k`.
#[must_use]
pub fn on_axis_plane(view: &View<'_>, p: DVec3, k: usize, pos: egui::Pos2) -> Option<DVec3> {
    let eye = view.camera.basis_f64().eye;
    let ray = view.ray(pos);
    let n = AXES[k];
    let denom = ray.dot(n);
    (denom.abs() > 1e-6).then(|| eye + ray * ((p - eye).dot(n) / denom))
}

/// The handle under `pos`, if any: the centre ring's disc, a plane square, else the nearest
/// line.
#[must_use]
pub fn grab(view: &View<'_>, t: &Target, pos: egui::Pos2) -> Option<usize> {
    let centre = view.project(t.at)?;
    if t.moves && centre.distance(pos) <= RING_POINTS {
        return Some(FREE);
    }
    if t.moves
        && let Some(k) = (0..3).find(|&k| {
            view.project(plane_handle(view, t.at, k))
                .is_some_and(|c| c.distance(pos) <= GRAB_POINTS)
        })
    {
        return Some(PLANES + k);
    }
    handles_for(view, t)?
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

/// Where a move drag (an axis, a plane square or the centre ring) puts the light for the
/// pointer at `pos` (Ctrl: the moved coordinates snapped).
fn moved_to(view: &View<'_>, drag: &Drag, pos: egui::Pos2, ctrl: bool) -> Option<DVec3> {
    if drag.axis >= PLANES {
        let k = drag.axis - PLANES;
        on_axis_plane(view, drag.start, k, pos).map(|p| {
            let mut p = drag.start + (p - drag.grip);
            p[k] = drag.start[k];
            if ctrl {
                let (a, b) = in_plane(k);
                p[a] = (p[a] / SNAP).round() * SNAP;
                p[b] = (p[b] / SNAP).round() * SNAP;
            }
            p
        })
    } else if drag.axis == FREE {
        on_view_plane(view, drag.start, pos).map(|p| {
            let mut p = drag.start + (p - drag.grip);
            if ctrl {
                p = (p / SNAP).round() * SNAP;
            }
            p
        })
    } else {
        dragged_to(view, drag, pos, ctrl)
    }
}

/// Paints the handles of the light at `p` (the dragged one brighter).
pub fn paint(painter: &egui::Painter, view: &View<'_>, t: &Target, active: Option<usize>) {
    let painter = painter.with_clip_rect(view.rect);
    if t.moves
        && let Some(c) = view.project(t.at)
    {
        // A dark halo under the white ring: it shows on a white light cube too.
        let width = if active == Some(FREE) { 3.0 } else { 1.5 };
        painter.circle_filled(c, RING_POINTS, egui::Color32::from_white_alpha(28));
        painter.circle_stroke(
            c,
            RING_POINTS,
            egui::Stroke::new(width + 2.0, egui::Color32::from_black_alpha(160)),
        );
        painter.circle_stroke(
            c,
            RING_POINTS,
            egui::Stroke::new(width, egui::Color32::WHITE),
        );
    }
    for k in (0..3).filter(|_| t.moves) {
        if let Some(c) = view.project(plane_handle(view, t.at, k)) {
            let alpha = if active == Some(PLANES + k) { 1.0 } else { 0.6 };
            painter.rect_filled(
                egui::Rect::from_center_size(c, egui::vec2(9.0, 9.0)),
                1.0,
                COLOURS[k].gamma_multiply(alpha),
            );
        }
    }
    for (k, a, b) in handles_for(view, t).unwrap_or_default() {
        let width = if active == Some(k) { 4.0 } else { 2.5 };
        let colour = COLOURS.get(k).copied().unwrap_or(egui::Color32::WHITE);
        painter.line_segment([a, b], egui::Stroke::new(width, colour));
        painter.circle_filled(b, if k == AIM { 6.0 } else { 4.0 }, colour);
    }
}

/// What a drag of `axis` changes on `subject`, as the scene holds it.
fn changed_value(scene: &Scene, subject: Subject, axis: usize) -> Option<[f32; 3]> {
    let light = match subject {
        Subject::Object(i) => return scene.objects.get(i).map(|o| o.position),
        Subject::Light(light) => light,
    };
    match (light, axis == AIM) {
        (LightId::Point(i), false) => scene.point_lights.get(i).map(|l| l.position),
        (LightId::Spot(i), false) => scene.spot_lights.get(i).map(|l| l.position),
        (LightId::Spot(i), true) => scene.spot_lights.get(i).map(|l| l.direction),
        (LightId::Sun, true) => scene.directional_light.as_ref().map(|s| s.direction),
        _ => None,
    }
}

/// `scene` with what a drag of `axis` changes on `subject` set to `value`.
fn set_value(scene: &mut Scene, subject: Subject, axis: usize, value: [f32; 3]) {
    let light = match subject {
        Subject::Object(i) => {
            if let Some(o) = scene.objects.get_mut(i) {
                o.position = value;
            }
            return;
        }
        Subject::Light(light) => light,
    };
    match (light, axis == AIM) {
        (LightId::Point(i), false) => scene.point_lights[i].position = value,
        (LightId::Spot(i), false) => scene.spot_lights[i].position = value,
        (LightId::Spot(i), true) => scene.spot_lights[i].direction = value,
        (LightId::Sun, true) => {
            if let Some(sun) = &mut scene.directional_light {
                sun.direction = value;
            }
        }
        _ => {}
    }
}

/// The drag that a press at `origin` on `t`'s handles starts, if it is on one.
fn start(
    view: &View<'_>,
    scene: &Scene,
    t: &Target,
    subject: Subject,
    origin: egui::Pos2,
) -> Option<Drag> {
    let axis = grab(view, t, origin)?;
    let t0 = match axis {
        AIM => t.aim.map(|d| aim_depth(view, t.at, d)),
        0..3 => axis_parameter(view, t.at, axis, origin),
        _ => Some(0.0),
    }?;
    let grip = if axis >= PLANES {
        on_axis_plane(view, t.at, axis - PLANES, origin)
    } else {
        on_view_plane(view, t.at, origin)
    }?;
    Some(Drag {
        subject,
        axis,
        start: t.at,
        t0,
        grip,
        before: changed_value(scene, subject, axis)?,
        cancelled: false,
    })
}

/// Starts, continues or ends a drag of the selected object's or active light's gizmo (`drag` is the
/// one in progress), and carries out an Alt+click aim; true while a drag is on (the camera then
/// stays put). `icon`: the light whose icon is under the press, when a drag starts there and on no
/// handle: it is selected and moves in the plane facing the view (the sun, which has no position,
/// is only selected); either way the view stays. Each frame of a drag pushes the moved light as an
/// edit; Esc or a right click during it puts the light back as it was (no undo step) and ends it.
pub fn input(
    drag: &mut Option<Drag>,
    editor: &Editor,
    rect: egui::Rect,
    response: &egui::Response,
    icon: Option<LightId>,
    actions: &mut Vec<Action>,
) -> bool {
    if !editor.navigation().show_helpers {
        // Hidden handles cannot be dragged.
        *drag = None;
        return false;
    }
    // Most frames neither start nor continue a drag nor click: nothing to work out.
    if drag.is_none() && !response.drag_started() && !response.clicked() {
        return false;
    }
    let selected = editor.document().selection();
    let active = selected.active();
    let subject = selected.subject();
    let scene = editor.render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let edit_light = |actions: &mut Vec<Action>, change: &dyn Fn(&mut Scene)| {
        let original = editor.scene();
        let mut edited = original.clone();
        change(&mut edited);
        if &edited != original {
            actions.push(Action::Edit(Box::new(edited)));
        }
    };
    let (origin, ctrl, alt) = response.ctx.input(|i| {
        (
            i.pointer.press_origin(),
            i.modifiers.command,
            i.modifiers.alt,
        )
    });
    let target = subject.and_then(|s| target(&view, &scene, s));
    if alt && response.clicked() {
        if let Some(light) = active {
            alt_click_aim(&view, &scene, light, target, response, &edit_light, actions);
        }
        return false;
    }
    let mut started_now = false;
    if response.drag_started_by(egui::PointerButton::Primary)
        && let Some(origin) = origin
    {
        let on_handle = target
            .zip(subject)
            .and_then(|(t, s)| start(&view, editor.scene(), &t, s, origin));
        let on_icon = || {
            let light = icon?;
            if !selected.contains(light) {
                actions.push(Action::Select(light.into()));
            }
            Some(start_on_icon(&view, editor.scene(), light, origin))
        };
        if let Some(started) = on_handle.or_else(on_icon) {
            *drag = Some(started);
            started_now = true;
        }
    }
    let Some(drag_now) = *drag else {
        return false;
    };
    // The dragged light stays selected (on the first frame, its selection is on its way).
    let still_selected = started_now || selected.has(drag_now.subject);
    // Esc (egui ends the drag itself on Esc) or a right click: back exactly as it was; the
    // gesture then changed nothing and leaves no undo step.
    let cancel = response.ctx.input(|i| {
        i.key_pressed(egui::Key::Escape) || i.pointer.button_pressed(egui::PointerButton::Secondary)
    });
    if cancel && !drag_now.cancelled && still_selected {
        edit_light(actions, &|s| {
            set_value(s, drag_now.subject, drag_now.axis, drag_now.before);
        });
        *drag = Some(Drag {
            cancelled: true,
            ..drag_now
        });
        return true;
    }
    if !response.dragged_by(egui::PointerButton::Primary) || !still_selected {
        *drag = None;
        return false;
    }
    if drag_now.cancelled {
        // The button is still down after a right click: the light stays put, and so does
        // the view.
        return true;
    }
    let Some(pos) = response.interact_pointer_pos() else {
        return true;
    };
    let drag = drag_now;
    let value = if drag.axis == AIM {
        aimed(&view, drag.start, drag.t0, pos, ctrl)
    } else {
        moved_to(&view, &drag, pos, ctrl)
    };
    if let Some(v) = value.filter(|v| v.is_finite()) {
        let v = v.as_vec3().to_array();
        edit_light(actions, &|s| set_value(s, drag.subject, drag.axis, v));
    }
    true
}

/// The drag a press on `light`'s icon at `origin` starts: a free move in the plane facing the
/// view, or (the sun, which has no position) one that moves nothing.
fn start_on_icon(view: &View<'_>, scene: &Scene, light: LightId, origin: egui::Pos2) -> Drag {
    let at = movable(scene, light);
    let grip = at.and_then(|p| on_view_plane(view, p, origin));
    let before = movable_position(scene, light);
    match (at, grip, before) {
        (Some(start), Some(grip), Some(before)) => Drag {
            subject: Subject::Light(light),
            axis: FREE,
            start,
            t0: 0.0,
            grip,
            before,
            cancelled: false,
        },
        _ => Drag {
            subject: Subject::Light(light),
            axis: FREE,
            start: DVec3::ZERO,
            t0: 0.0,
            grip: DVec3::ZERO,
            before: [0.0; 3],
            cancelled: true,
        },
    }
}

/// Pushes the edit a change of the scene makes, if it changes anything.
type EditLight<'a> = dyn Fn(&mut Vec<Action>, &dyn Fn(&mut Scene)) + 'a;

/// Alt+click on a container points the selected spotlight at that spot.
fn alt_click_aim(
    view: &View<'_>,
    scene: &Scene,
    selection: LightId,
    target: Option<Target>,
    response: &egui::Response,
    edit_light: &EditLight<'_>,
    actions: &mut Vec<Action>,
) {
    if let (LightId::Spot(i), Some(pos), Some(_)) = (
        selection,
        response.interact_pointer_pos(),
        target.and_then(|t| t.aim),
    ) && let Some(surface) = view.surface_under(scene, pos)
    {
        let apex = DVec3::from(scene.spot_lights[i].position.map(f64::from));
        if let Some(d) = (surface - apex).try_normalize() {
            edit_light(actions, &|s| {
                s.spot_lights[i].direction = d.as_vec3().to_array();
            });
        }
    }
}
