//! The viewport's state (its frame, the comparison over it, the gizmo drag) and its two
//! steps each frame: the input, which becomes actions applied at once, and the drawing.

use super::compare::Comparison;
use super::frame::Viewport;
use super::picking::View;
use super::{
    box_select, camera_control, gizmo, grab, grid, helpers, icons, legend, orientation, outline,
    overlay,
};
use crate::app::action::{Action, CompareCommand, Editor};
use crate::app::document::LightId;

/// The viewport's state: its frame (None without wgpu), the comparison shown over it and the
/// gizmo drag in progress.
pub struct Panel {
    /// The frame and its renderer (None when eframe runs without wgpu).
    pub frame: Option<Viewport>,
    /// Why there is no frame, shown in its place (None: eframe runs without wgpu).
    pub off_because: Option<String>,
    /// The A/B comparison.
    pub compare: Comparison,
    /// The gizmo drag in progress.
    drag: Option<gizmo::Drag>,
    /// The keyboard grab in progress.
    grab: Option<grab::Grab>,
    /// Shift+D duplicated last frame: the copies are grabbed this one.
    pending_grab: bool,
    /// The box select being drawn.
    boxing: Option<box_select::BoxSelect>,
    /// A gesture is going on: a press that changed what the view shows.
    gesture: bool,
}

/// This frame's input on the viewport: where it is and what the pointer did there.
pub struct Input {
    /// The viewport's rectangle (points).
    pub rect: egui::Rect,
    /// The pointer's interaction with it.
    pub response: egui::Response,
    /// A light is being dragged by its gizmo (the camera stays).
    pub moving_light: bool,
    /// Keys are held: the next frame comes without waiting for input.
    pub animating: bool,
}

impl Panel {
    /// The viewport around `frame`.
    #[must_use]
    pub fn new(frame: Option<Viewport>) -> Self {
        Self {
            frame,
            off_because: None,
            compare: Comparison::new(),
            drag: None,
            grab: None,
            pending_grab: false,
            boxing: None,
            gesture: false,
        }
    }

    /// Whether a keyboard grab is on (it holds its edits in one undo step until it ends).
    #[must_use]
    pub fn grabbing(&self) -> bool {
        self.grab.is_some() || self.pending_grab
    }

    /// Takes the viewport's area and its input: a gizmo drag moves the light, otherwise the
    /// camera moves; a click on a light's cube selects it. The actions are applied before
    /// [`Self::paint`].
    pub fn input(
        &mut self,
        ui: &mut egui::Ui,
        editor: &Editor,
        actions: &mut Vec<Action>,
    ) -> Input {
        // The attenuation legend stands beside the frame, in a strip of its own.
        let mut size = ui.available_size();
        if legend::shown(editor.scene()) {
            size.x = (size.x - legend::STRIP).max(1.0);
        }
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        // A press on the comparison's split line (drawn later, over the frame) is the line's:
        // neither an icon under it nor the camera takes it.
        let on_split = self.grab.is_none()
            && self.drag.is_none()
            && self.compare.split_grip(rect).is_some_and(|(grip, _)| {
                response
                    .ctx
                    .input(|i| i.pointer.press_origin().is_some_and(|p| grip.contains(p)))
            });
        if on_split {
            return Input {
                rect,
                response,
                moving_light: false,
                animating: false,
            };
        }
        // A keyboard grab or a drag on a gizmo handle moves lights, not the camera.
        let grabbing = grab::input(
            &mut self.grab,
            &mut self.pending_grab,
            editor,
            rect,
            &response,
            actions,
        );
        // A press on a light's icon selects and moves it, never the view.
        let icon = response
            .drag_started()
            .then(|| response.ctx.input(|i| i.pointer.press_origin()))
            .flatten()
            .and_then(|origin| {
                let scene = editor.render_scene();
                let view = View {
                    camera: &scene.camera,
                    rect,
                };
                icons::light_at(&view, &scene, origin)
            });
        let moving_light =
            grabbing || gizmo::input(&mut self.drag, editor, rect, &response, icon, actions);
        let boxing =
            !moving_light && box_select::input(&mut self.boxing, editor, rect, &response, actions);
        let animating = !moving_light
            && !boxing
            && camera_control::navigate(editor.navigation(), &response, actions);
        if animating {
            ui.ctx().request_repaint();
        }
        if !grabbing {
            orientation::input(ui, rect, &editor.navigation().view, &response, actions);
            pick(editor, rect, &response, actions);
        }
        Input {
            rect,
            response,
            moving_light,
            animating,
        }
    }

    /// Draws the frame (rendering it when something changed) and what goes over it: A of a
    /// comparison, the helpers, the legend, the gizmo, the overlay (`overlays`: whether to,
    /// and `banner`, a shader error to show); `in_gesture` says a scripted drag is going on
    /// (the smoke run's).
    pub fn paint(
        &mut self,
        ui: &mut egui::Ui,
        input: &Input,
        editor: &mut Editor,
        (banner, overlays): (Option<&str>, bool),
        in_gesture: bool,
        actions: &mut Vec<Action>,
    ) {
        let rect = input.rect;
        if self.frame.is_none() {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                self.off_because.as_deref().unwrap_or("no wgpu renderer"),
                egui::FontId::proportional(18.0),
                egui::Color32::LIGHT_RED,
            );
            return;
        }
        self.compare.clip(&mut self.frame, rect);
        let scene = editor.render_scene();
        // A gesture (reduced frames, see `Viewport::scale`) is a press that changes what the
        // view shows, until the pointer is up: a box select or a tab's drag changes nothing
        // and keeps the full frame.
        let held =
            input.animating || input.response.dragged() || ui.input(|i| i.pointer.any_down());
        let changes = self.frame.as_ref().is_some_and(|v| !v.shows(&scene));
        self.gesture = in_gesture || (held && (self.gesture || changes || input.animating));
        let gesture = self.gesture;
        if let Some(v) = &mut self.frame {
            follow_light_range(v, editor.navigation().light_range);
            if let Some(e) = v.paint(ui, rect, &scene, gesture) {
                editor.messages.error(e.to_string());
            }
            for problem in v.renderer.take_texture_problems() {
                editor.messages.warn(problem);
            }
            for problem in crate::models::take_failures() {
                editor.messages.error(problem);
            }
            if let Some(problem) = v.renderer.resources().take_warmer_problem() {
                editor.messages.warn(problem);
            }
        }
        self.compare
            .update(ui.ctx(), &mut self.frame, editor, gesture);
        if let Some(v) = &self.frame {
            self.compare.paint(ui, v, rect, actions);
        }
        if let Some(e) = banner {
            overlay::shader_banner(ui.painter(), rect, e);
        }
        if !overlays {
            return;
        }
        let view = View {
            camera: &scene.camera,
            rect,
        };
        let nav = editor.navigation();
        let selection = editor.document().selection();
        if nav.show_grid {
            paint_grid(ui, &view, &scene, selection);
        }
        if nav.show_helpers {
            let others = LightId::all(&scene)
                .filter(|l| nav.all_helpers && !selection.contains(*l) && l.enabled(&scene));
            for light in others {
                helpers::paint(ui.painter(), &view, &scene, light, true);
            }
            for light in selection.iter() {
                helpers::paint(ui.painter(), &view, &scene, light, false);
            }
        }
        legend::paint(ui.painter(), rect, &scene);
        if nav.show_helpers {
            let all = icons::icons(&view, &scene);
            let hovered = input
                .response
                .hover_pos()
                .and_then(|p| icons::light_among(&all, &view, &scene, p));
            icons::paint(ui.painter(), rect, &all, selection, hovered);
        }
        box_select::paint(ui.painter(), rect, self.boxing.as_ref());
        if let Some(o) = selection.object().and_then(|i| scene.objects.get(i)) {
            outline::paint(ui.painter(), &view, o);
        }
        if nav.show_helpers
            && let Some(t) = selection
                .subject()
                .and_then(|subject| gizmo::target(&view, &scene, subject))
        {
            gizmo::paint(ui.painter(), &view, &t, self.drag.map(|d| d.axis));
        }
        orientation::paint(ui.painter(), rect, &scene.camera);
        let Some(v) = &self.frame else { return };
        let info = overlay::info(v, v.renderer.supported_samples(scene.render.msaa));
        overlay::info_line(ui, rect, &info, overlay::info_colour(v));
        overlay::text(
            ui,
            rect.left_bottom() + egui::vec2(8.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            &self.grab.as_ref().map_or_else(
                || nav.control.scheme.hint(nav.control.mode).to_owned(),
                grab::Grab::status,
            ),
            egui::FontId::proportional(13.0),
        );
    }
}

impl Panel {
    /// Carries out a command of the comparison (see `ab.rs`).
    pub fn compare_command(&mut self, command: CompareCommand, editor: &mut Editor) -> Vec<Action> {
        self.compare.command(command, &mut self.frame, editor)
    }
}

/// The ground grid and its label, under the orientation widget (clear of the hint along the
/// bottom).
fn paint_grid(
    ui: &egui::Ui,
    view: &View<'_>,
    scene: &crate::scene::Scene,
    selection: &crate::app::document::Selection,
) {
    let g = grid::grid(scene);
    grid::paint(ui.painter(), view, scene, &g, selection);
    overlay::text(
        ui,
        egui::pos2(
            view.rect.right() - 8.0,
            orientation::area(view.rect).bottom() + 6.0,
        ),
        egui::Align2::RIGHT_TOP,
        &grid::label(&g),
        egui::FontId::proportional(12.0),
    );
}

/// A click on a light's cube selects it (Ctrl or Shift+click adds it to the selection or
/// takes it out), a click elsewhere on an object picks it for the Objects panel; hovering a
/// light shows its name. A material dragged from the Material panel and let go over an
/// object gives it that material.
fn pick(editor: &Editor, rect: egui::Rect, response: &egui::Response, actions: &mut Vec<Action>) {
    drop_material(editor, rect, response, actions);
    let clicked = response.clicked();
    let hovering = response.hover_pos().filter(|_| !response.dragged());
    if !clicked && hovering.is_none() {
        return;
    }
    let scene = editor.render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    if clicked && let Some(pos) = response.interact_pointer_pos() {
        if let Some(light) = icons::light_at(&view, &scene, pos) {
            let adding = response
                .ctx
                .input(|i| i.modifiers.shift || i.modifiers.command);
            actions.push(if adding {
                Action::ToggleSelected(light)
            } else {
                Action::Select(light.into())
            });
        } else if let Some((_, object)) =
            crate::raycast::first_container_hit(&scene, scene.camera.basis_f64().eye, view.ray(pos))
        {
            // Where no light's icon is, the object under the pointer is selected (and the
            // lights are not).
            actions.push(Action::PickObject(Some(object)));
        }
    }
    if let Some(pos) = hovering
        && let Some(name) = icons::light_at(&view, &scene, pos).and_then(|l| l.name(&scene))
    {
        response.clone().on_hover_text_at_pointer(name);
    }
}

/// The object under the pointer takes a material let go over it; while one is dragged over
/// the view, the object it would go to is named.
fn drop_material(
    editor: &Editor,
    rect: egui::Rect,
    response: &egui::Response,
    actions: &mut Vec<Action>,
) {
    use crate::app::action::MaterialDrag;
    let hovered = response.dnd_hover_payload::<MaterialDrag>();
    let released = response.dnd_release_payload::<MaterialDrag>();
    let dropped = released.is_some();
    let Some((MaterialDrag(material), pos)) = released
        .or(hovered)
        .zip(response.ctx.pointer_latest_pos())
        .map(|(p, pos)| (*p, pos))
    else {
        return;
    };
    let scene = editor.render_scene();
    let view = View {
        camera: &scene.camera,
        rect,
    };
    let object =
        crate::raycast::first_container_hit(&scene, scene.camera.basis_f64().eye, view.ray(pos))
            .map(|(_, o)| o);
    let name = scene
        .materials
        .get(material)
        .map_or("", |m| m.name.as_str());
    match (object, dropped) {
        (Some(object), true) => actions.push(Action::Material(
            crate::app::action::MaterialAction::Assign { object, material },
        )),
        (Some(object), false) => {
            // A tooltip of its own: the view is not "hovered" while another widget drags.
            egui::Tooltip::always_open(
                response.ctx.clone(),
                response.layer_id,
                response.id,
                egui::PopupAnchor::Pointer,
            )
            .show(|ui| ui.label(format!("Object {} takes \"{name}\"", object + 1)));
        }
        (None, _) => {}
    }
}

/// Switches the viewport's float frame, clipping overlay and measuring to what View → Light
/// range asks for; a change draws the frame again.
fn follow_light_range(v: &mut Viewport, range: crate::app::action::LightRange) {
    if v.renderer.linear.always != range.needs_float_frame()
        || v.renderer.linear.clip_overlay != range.clipping
        || v.light.on != range.measure
    {
        v.request();
    }
    v.light.on = range.measure;
    v.renderer.linear.always = range.needs_float_frame();
    v.renderer.linear.clip_overlay = range.clipping;
    if !range.measure {
        v.light.stats = None;
    }
}
