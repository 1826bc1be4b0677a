//! Keyboard transforms in Blender's grammar. **G** grabs the selected lights (point lights
//! and spotlights not attached to the camera): they follow the pointer in the plane facing
//! the view through the active one. **X**, **Y** or **Z** locks the move to that world axis
//! (the pointer's motion along the axis's direction on screen), **Shift+X/Y/Z** to the plane
//! normal to it; the same key again frees it. A typed number (digits, `.`, `-`; Backspace
//! takes one back) moves by exactly that many units along the locked axis (x when none is).
//! **Enter** or a left click confirms: the whole grab is one undo step. **Esc** or a right
//! click puts every light back exactly, and leaves no undo step. **Shift+D** duplicates the
//! selection and grabs the copies.
//!
//! **R** rotates the direction of the selected spotlights (not attached to the camera) and
//! the sun, with the same grammar: about the axis facing the viewer by the pointer's turn
//! around the active light's point on screen (the sun's: its icon), or about a locked world
//! axis; a typed number turns by exactly that many degrees (counter-clockwise seen from the
//! axis's tip).
//!
//! A selected object is grabbed (G) and rotated (R) the same way, about its centre, and
//! scaled by **S** (in Fly mode, where S flies back, **Shift+S**): by the pointer's distance
//! from its centre on screen over the distance where it began, or by a typed factor; X, Y or
//! Z scales only along the object's own axis, Shift+X/Y/Z along the other two.

use glam::{DQuat, DVec3};

use super::gizmo::{movable, movable_position, on_axis_plane, on_view_plane};
use super::picking::View;
use crate::app::action::{Action, CameraMode, Editor};
use crate::app::document::LightId;
use crate::scene::{Object, Scene};

const AXES: [DVec3; 3] = [DVec3::X, DVec3::Y, DVec3::Z];
const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// The direction of `light` a rotation turns, as the scene holds it: a spotlight's not
/// attached to the camera, the sun's.
fn direction_of(scene: &Scene, light: LightId) -> Option<[f32; 3]> {
    match light {
        LightId::Sun => scene.directional_light.as_ref().map(|s| s.direction),
        LightId::Spot(i) => scene
            .spot_lights
            .get(i)
            .filter(|l| !l.attach_to_camera)
            .map(|l| l.direction),
        LightId::Point(_) => None,
    }
}

/// What a grab is locked to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lock {
    /// One world axis (0, 1, 2: x, y, z).
    Axis(usize),
    /// The plane normal to a world axis.
    Plane(usize),
}

/// What a keyboard transform changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// G: the positions.
    Move,
    /// R: the lights' directions, an object's rotation.
    Rotate,
    /// S: an object's scale.
    Scale,
}

/// What a grab holds, exactly as the scene held it when it began.
#[derive(Clone, Debug, PartialEq)]
enum Grabbed {
    /// Lights and their positions (rotating: directions).
    Lights(Vec<(LightId, [f32; 3])>),
    /// An object by index, as it was.
    Object(usize, Box<Object>),
}

/// What the pointer or the typed number asks of the grabbed things so far.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Change {
    /// Back exactly as they were.
    Back,
    /// Moved by this much (world units).
    By(DVec3),
    /// Turned by this (world axes).
    Turn(DQuat),
    /// An object's scale times this, per own axis.
    Times(DVec3),
}

/// A keyboard grab in progress.
#[derive(Clone, Debug, PartialEq)]
pub struct Grab {
    /// Moving, rotating or scaling.
    pub mode: Mode,
    /// What is grabbed, as it was when the grab began.
    grabbed: Grabbed,
    /// Where the active light (the object) was when it began (the plane and axes go through
    /// it; a rotation turns around it on screen, a scale measures from it).
    pivot: DVec3,
    /// Where the pointer was when it began.
    anchor: egui::Pos2,
    /// The axis or plane lock, if any.
    pub lock: Option<Lock>,
    /// The number typed so far.
    pub typed: String,
}

/// What the keys and the pointer asked of a grab this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    Continue,
    Confirm,
    Cancel,
}

impl Grab {
    /// A grab of what is selected, in `mode`, with the pointer at `anchor`, when it is an
    /// object.
    fn object(editor: &Editor, mode: Mode, anchor: egui::Pos2) -> Option<Self> {
        let i = editor.document().selection().object()?;
        let o = editor.scene().objects.get(i)?;
        Some(Self {
            mode,
            grabbed: Grabbed::Object(i, Box::new(o.clone())),
            pivot: DVec3::from(o.position.map(f64::from)),
            anchor,
            lock: None,
            typed: String::new(),
        })
    }

    /// A scale of the selected object with the pointer at `anchor`; None when no object is
    /// selected.
    #[must_use]
    pub fn scale(editor: &Editor, anchor: egui::Pos2) -> Option<Self> {
        Self::object(editor, Mode::Scale, anchor)
    }

    /// A grab of the selected object or the selection's movable lights, with the pointer at
    /// `anchor`; None when nothing selected can move.
    #[must_use]
    pub fn start(editor: &Editor, anchor: egui::Pos2) -> Option<Self> {
        if let Some(g) = Self::object(editor, Mode::Move, anchor) {
            return Some(g);
        }
        let scene = editor.scene();
        let selection = editor.document().selection();
        let lights: Vec<_> = selection
            .iter()
            .filter_map(|l| movable_position(scene, l).map(|p| (l, p)))
            .collect();
        let active = selection.active().and_then(|l| movable(scene, l));
        let pivot =
            active.or_else(|| lights.first().map(|(_, p)| DVec3::from(p.map(f64::from))))?;
        Some(Self {
            mode: Mode::Move,
            grabbed: Grabbed::Lights(lights),
            pivot,
            anchor,
            lock: None,
            typed: String::new(),
        })
    }

    /// A rotation of the selected object or the selection's directed lights (detached
    /// spotlights, the sun) with the pointer at `anchor`; None when nothing selected has a
    /// direction to turn.
    #[must_use]
    pub fn rotate(editor: &Editor, view: &View<'_>, anchor: egui::Pos2) -> Option<Self> {
        if let Some(g) = Self::object(editor, Mode::Rotate, anchor) {
            return Some(g);
        }
        let scene = editor.scene();
        let selection = editor.document().selection();
        let lights: Vec<_> = selection
            .iter()
            .filter_map(|l| direction_of(scene, l).map(|d| (l, d)))
            .collect();
        let first = *lights.first()?;
        let active = selection
            .active()
            .filter(|a| lights.iter().any(|(l, _)| l == a))
            .unwrap_or(first.0);
        let pivot = match active {
            LightId::Sun => super::gizmo::target(view, &editor.render_scene(), active)?.at,
            _ => movable(scene, active)?,
        };
        Some(Self {
            mode: Mode::Rotate,
            grabbed: Grabbed::Lights(lights),
            pivot,
            anchor,
            lock: None,
            typed: String::new(),
        })
    }

    /// The turn so far for the pointer at `pos` (rotating).
    fn turn(&self, view: &View<'_>, pos: egui::Pos2) -> Option<DQuat> {
        let b = view.camera.basis_f64();
        let axis = match self.lock {
            Some(Lock::Axis(k) | Lock::Plane(k)) => AXES[k],
            None => -b.front,
        };
        if let Ok(deg) = self.typed.parse::<f64>() {
            return Some(DQuat::from_axis_angle(axis, deg.to_radians()));
        }
        // The pointer's turn around the pivot on screen, counter-clockwise positive.
        let c = view.project(self.pivot)?;
        let angle = |p: egui::Pos2| f64::from(-(p.y - c.y)).atan2(f64::from(p.x - c.x));
        let (a, p) = (self.anchor - c, pos - c);
        if a.length() < 2.0 || p.length() < 2.0 {
            return Some(DQuat::IDENTITY);
        }
        let mut turn = angle(pos) - angle(self.anchor);
        // Seen from behind the axis, the screen's turn is the other way round it.
        if axis.dot(-b.front) < 0.0 {
            turn = -turn;
        }
        Some(DQuat::from_axis_angle(axis, turn))
    }

    /// The move so far for the pointer at `pos`, in world units.
    fn offset(&self, view: &View<'_>, pos: egui::Pos2) -> Option<DVec3> {
        if let Ok(v) = self.typed.parse::<f64>() {
            let k = match self.lock {
                Some(Lock::Axis(k)) => k,
                _ => 0,
            };
            return Some(AXES[k] * v);
        }
        match self.lock {
            None => Some(
                on_view_plane(view, self.pivot, pos)?
                    - on_view_plane(view, self.pivot, self.anchor)?,
            ),
            Some(Lock::Plane(k)) => Some(
                on_axis_plane(view, self.pivot, k, pos)?
                    - on_axis_plane(view, self.pivot, k, self.anchor)?,
            ),
            Some(Lock::Axis(k)) => {
                // The pointer's motion along the axis's direction on screen, in units.
                let a = view.project(self.pivot)?;
                let b = view.project(self.pivot + AXES[k])?;
                let per_unit = b - a;
                let len_sq = f64::from(per_unit.length_sq());
                if len_sq < 1e-6 {
                    return Some(DVec3::ZERO);
                }
                let t = f64::from((pos - self.anchor).dot(per_unit)) / len_sq;
                Some(AXES[k] * t)
            }
        }
    }

    /// The scale so far for the pointer at `pos`, per own axis of the object.
    fn factor(&self, view: &View<'_>, pos: egui::Pos2) -> Option<DVec3> {
        let f = if let Ok(f) = self.typed.parse::<f64>() {
            f
        } else {
            let c = view.project(self.pivot)?;
            let (from, to) = (
                f64::from((self.anchor - c).length()),
                f64::from((pos - c).length()),
            );
            if from < 2.0 { 1.0 } else { to / from }
        };
        Some(match self.lock {
            None => DVec3::splat(f),
            Some(Lock::Axis(k)) => DVec3::ONE + (f - 1.0) * AXES[k],
            Some(Lock::Plane(k)) => DVec3::splat(f) + (1.0 - f) * AXES[k],
        })
    }

    /// `scene` with what is grabbed changed by `change` from how it began.
    fn moved(&self, scene: &Scene, change: Change) -> Scene {
        let mut s = scene.clone();
        let lights = match &self.grabbed {
            Grabbed::Object(i, start) => {
                if let Some(o) = s.objects.get_mut(*i) {
                    *o = changed_object(start, change);
                }
                return s;
            }
            Grabbed::Lights(lights) => lights,
        };
        for &(light, start) in lights {
            let v = DVec3::from(start.map(f64::from));
            let changed = match change {
                Change::By(o) => Some(v + o),
                Change::Turn(q) => Some(q * v),
                Change::Back | Change::Times(_) => None,
            };
            let value = changed.map_or(start, |p| p.as_vec3().to_array());
            match (self.mode, light) {
                (Mode::Move, LightId::Point(i)) => s.point_lights[i].position = value,
                (Mode::Move, LightId::Spot(i)) => s.spot_lights[i].position = value,
                (Mode::Rotate, LightId::Spot(i)) => s.spot_lights[i].direction = value,
                (Mode::Rotate, LightId::Sun) => {
                    if let Some(sun) = &mut s.directional_light {
                        sun.direction = value;
                    }
                }
                _ => {}
            }
        }
        s
    }

    /// What this frame's keys and buttons do to the grab.
    fn keys(&mut self, ctx: &egui::Context) -> Step {
        let mut step = Step::Continue;
        ctx.input_mut(|i| {
            for event in &i.events {
                match event {
                    egui::Event::Key {
                        key,
                        pressed: true,
                        modifiers,
                        ..
                    } => match key {
                        egui::Key::Enter => step = Step::Confirm,
                        egui::Key::Escape => step = Step::Cancel,
                        egui::Key::Backspace => {
                            self.typed.pop();
                        }
                        egui::Key::X | egui::Key::Y | egui::Key::Z => {
                            let k = match key {
                                egui::Key::X => 0,
                                egui::Key::Y => 1,
                                _ => 2,
                            };
                            let lock = if modifiers.shift {
                                Lock::Plane(k)
                            } else {
                                Lock::Axis(k)
                            };
                            self.lock = (self.lock != Some(lock)).then_some(lock);
                        }
                        _ => {}
                    },
                    egui::Event::Text(t) => {
                        self.typed.extend(
                            t.chars()
                                .filter(|c| c.is_ascii_digit() || *c == '.' || *c == '-'),
                        );
                    }
                    _ => {}
                }
            }
            if i.pointer.button_pressed(egui::PointerButton::Primary) {
                step = Step::Confirm;
            }
            if i.pointer.button_pressed(egui::PointerButton::Secondary) {
                step = Step::Cancel;
            }
            // The grab's keys are its own: no shortcut or fly key acts on them this frame.
            for key in [
                egui::Key::Enter,
                egui::Key::Escape,
                egui::Key::X,
                egui::Key::Y,
                egui::Key::Z,
            ] {
                i.consume_key(egui::Modifiers::NONE, key);
                i.consume_key(egui::Modifiers::SHIFT, key);
            }
        });
        step
    }

    /// The line the overlay shows while grabbing.
    #[must_use]
    pub fn status(&self) -> String {
        let lock = match (self.lock, self.mode) {
            (None, Mode::Move) => "in the view plane".to_owned(),
            (None, Mode::Rotate) => "about the view axis".to_owned(),
            (None, Mode::Scale) => "evenly".to_owned(),
            (Some(Lock::Axis(k) | Lock::Plane(k)), Mode::Rotate) => {
                format!("about {}", AXIS_NAMES[k])
            }
            (Some(Lock::Axis(k)), Mode::Move) => format!("along {}", AXIS_NAMES[k]),
            (Some(Lock::Plane(k)), Mode::Move) => {
                format!("in the plane normal to {}", AXIS_NAMES[k])
            }
            (Some(Lock::Axis(k)), Mode::Scale) => format!("along its {}", AXIS_NAMES[k]),
            (Some(Lock::Plane(k)), Mode::Scale) => format!("all but its {}", AXIS_NAMES[k]),
        };
        let typed = match (self.typed.is_empty(), self.mode) {
            (true, _) => String::new(),
            (false, Mode::Move) => format!(" by {}", self.typed),
            (false, Mode::Rotate) => format!(" by {}°", self.typed),
            (false, Mode::Scale) => format!(" by ×{}", self.typed),
        };
        let (verb, keys) = match self.mode {
            Mode::Rotate => ("Rotate", "X Y Z: about an axis · type degrees"),
            Mode::Move => ("Grab", "X Y Z: an axis (Shift: a plane) · type a distance"),
            Mode::Scale => (
                "Scale",
                "X Y Z: its axis (Shift: the other two) · type a factor",
            ),
        };
        let what = match &self.grabbed {
            Grabbed::Object(i, _) => format!("object {}", i + 1),
            Grabbed::Lights(l) if l.len() == 1 => "1 light".to_owned(),
            Grabbed::Lights(l) => format!("{} lights", l.len()),
        };
        format!(
            "{verb} {what} {lock}{typed} · {keys} · Enter/click confirms · Esc/right click \
             cancels"
        )
    }
}

/// `start` changed by `change`: moved, turned about its centre, or scaled along its own axes,
/// then kept within the scene's bounds as the renderers keep it (a scale kept non-zero with
/// its sign: a factor of 0 leaves the smallest scale).
fn changed_object(start: &Object, change: Change) -> Object {
    let mut o = start.clone();
    match change {
        Change::Back => return o,
        Change::By(d) => {
            let p = DVec3::from(start.position.map(f64::from)) + d;
            o.position = p.as_vec3().to_array();
        }
        Change::Turn(q) => o.set_rotation(q * start.rotation_f64()),
        Change::Times(f) => {
            for (s, f) in o.scale.iter_mut().zip(f.to_array()) {
                let v = f64::from(*s) * f;
                *s = if v == 0.0 {
                    0.0_f32.copysign(*s)
                } else {
                    v as f32
                };
            }
        }
    }
    o.sanitize();
    o
}

/// Starts (G, R, S, Shift+D), continues and ends a keyboard grab (`grab`, the one in progress;
/// `pending`: a duplicate asked for last frame, whose copies are grabbed now); true while
/// one is on (the camera then stays put).
pub fn input(
    grab: &mut Option<Grab>,
    pending: &mut bool,
    editor: &Editor,
    rect: egui::Rect,
    response: &egui::Response,
    actions: &mut Vec<Action>,
) -> bool {
    let ctx = &response.ctx;
    let pointer = ctx
        .input(|i| i.pointer.hover_pos())
        .unwrap_or(rect.center());
    if grab.is_none() {
        // Over the viewport, whatever is drawn there (the split line's handle too).
        let here = ctx
            .input(|i| i.pointer.hover_pos())
            .is_some_and(|p| rect.contains(p))
            || response.has_focus();
        let free = !ctx.text_edit_focused() && here;
        let key = |modifiers, key| free && ctx.input_mut(|i| i.consume_key(modifiers, key));
        // In Fly mode S flies back: scaling takes Shift+S there.
        let scale_key = if editor.navigation().control.mode == CameraMode::Fly {
            egui::Modifiers::SHIFT
        } else {
            egui::Modifiers::NONE
        };
        let object = editor.document().selection().object();
        if std::mem::take(pending) {
            *grab = Grab::start(editor, pointer);
        } else if key(egui::Modifiers::SHIFT, egui::Key::D) {
            actions.push(object.map_or(Action::DuplicateLight, Action::DuplicateObject));
            *pending = true;
            return true;
        } else if key(egui::Modifiers::NONE, egui::Key::G) {
            *grab = Grab::start(editor, pointer);
        } else if key(egui::Modifiers::NONE, egui::Key::R) {
            let scene = editor.render_scene();
            let view = View {
                camera: &scene.camera,
                rect,
            };
            *grab = Grab::rotate(editor, &view, pointer);
        } else if object.is_some() && key(scale_key, egui::Key::S) {
            *grab = Grab::scale(editor, pointer);
        }
    }
    let Some(g) = grab else { return false };
    // Typing into a field (a path asked for, a value) is not typing for the grab: it ends it,
    // and what it moved goes back.
    let step = if ctx.text_edit_focused() {
        Step::Cancel
    } else {
        g.keys(ctx)
    };
    let scene = editor.render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let change = match (step, g.mode) {
        (Step::Cancel, _) => Some(Change::Back),
        (_, Mode::Move) => g
            .offset(&view, pointer)
            .filter(|o| o.is_finite())
            .map(Change::By),
        (_, Mode::Rotate) => g
            .turn(&view, pointer)
            .filter(|q| q.is_finite())
            .map(Change::Turn),
        (_, Mode::Scale) => g
            .factor(&view, pointer)
            .filter(|f| f.is_finite())
            .map(Change::Times),
    };
    if let Some(s) = change.map(|c| g.moved(editor.scene(), c))
        && &s != editor.scene()
    {
        actions.push(Action::Edit(Box::new(s)));
    }
    if step != Step::Continue {
        *grab = None;
    }
    true
}
