//! The material panel: which material (the selected object's, or one picked from the
//! scene's list), its name, its diffuse, specular and emission maps and shininess; new,
//! copy, paste, remove, and a handle to drag it onto an object in the view.
//!
//! Each map shows a thumbnail (a fixed-size box, whatever the map is, so the panel never
//! reflows) and where it comes from, and can be opened from a file, set to a built-in
//! texture, made a flat colour or cleared. A flat map is a uniform (no texture is sampled).
//! Images are checked when picked: an unreadable one leaves the old map and says why.

use std::collections::HashMap;
use std::path::Path;

use egui::{ComboBox, Ui};

use crate::app::action::{Action, MaterialAction, MaterialDrag};
use crate::app::document::Document;
use crate::app::ui::widgets::{color_row, grid, push_edit, row, slider, wide_slider};
use crate::scene::{
    BuiltinTexture, FLAT_COLOR, Map, MapSlot, Material, NORMAL_STRENGTH, NormalConvention,
    SHININESS, Scene,
};

/// The thumbnails' side, in points.
const THUMB: f32 = 48.0;
/// The width of an empty slot's name ("Emission", the longest), in points.
const EMPTY_SLOT_LABEL: f32 = 58.0;

/// Thumbnails of maps, made once per source (and again when the renderer reads image files
/// again: its texture generation).
#[derive(Default)]
pub struct Thumbnails {
    cache: HashMap<String, Option<egui::TextureHandle>>,
    generation: u64,
}

impl std::fmt::Debug for Thumbnails {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Thumbnails")
            .field("cached", &self.cache.len())
            .field("generation", &self.generation)
            .finish()
    }
}

/// What a map's thumbnail box shows.
enum Thumb {
    /// Its image.
    Image(egui::TextureHandle),
    /// Its image is loading (the viewport's renderer decodes it off the window's thread).
    Loading,
    /// A flat colour's swatch, or "missing" for an unreadable file.
    Plain,
}

impl Thumbnails {
    /// The thumbnail of `map`: from the viewport's `renderer` (a level of the texture it
    /// loads on its worker, `srgb` as it samples it) or, without one, decoded here.
    fn get(
        &mut self,
        ctx: &egui::Context,
        map: &Map,
        (dir, srgb): (Option<&Path>, bool),
        renderer: Option<&crate::render::Renderer>,
    ) -> Thumb {
        if !map.is_texture() {
            return Thumb::Plain;
        }
        let key = format!("{map:?} in {dir:?}");
        if let Some(t) = self.cache.get(&key) {
            return t.clone().map_or(Thumb::Plain, Thumb::Image);
        }
        let small = if let Some(r) = renderer {
            match r.map_thumbnail(map, srgb) {
                crate::render::Thumbnail::Loading => return Thumb::Loading,
                crate::render::Thumbnail::Missing => None,
                crate::render::Thumbnail::Ready(image) => Some((*image).clone()),
            }
        } else {
            crate::texels::load_map(map, dir)
                .ok()
                .flatten()
                .map(|image| image::imageops::thumbnail(&image, 64, 64))
        };
        let handle = small.filter(|s| s.width() > 0).map(|small| {
            let color = egui::ColorImage::from_rgba_unmultiplied(
                [small.width() as usize, small.height() as usize],
                small.as_raw(),
            );
            ctx.load_texture(
                format!("thumbnail {map:?}"),
                color,
                egui::TextureOptions::LINEAR,
            )
        });
        self.cache.insert(key, handle.clone());
        handle.map_or(Thumb::Plain, Thumb::Image)
    }

    /// Forgets the thumbnails when the renderer's textures are of a newer `generation`.
    pub fn sync(&mut self, generation: u64) {
        if generation != self.generation {
            self.cache.clear();
            self.generation = generation;
        }
    }
}

fn describe(map: &Map) -> String {
    match map {
        Map::Builtin(b) => b.label().to_owned(),
        Map::File(p) => p.file_name().map_or_else(
            || p.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        ),
        Map::Flat(_) if map.is_black() => "none".to_owned(),
        Map::Flat(_) => "flat colour".to_owned(),
    }
}

/// The thumbnail box: the image, a spinner while it loads, a flat colour's swatch, or
/// "missing" for an unreadable file.
fn thumbnail_ui(ui: &mut Ui, thumb: &Thumb, map: &Map) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(THUMB, THUMB), egui::Sense::hover());
    let painter = ui.painter();
    match (thumb, map) {
        (Thumb::Image(t), _) => {
            painter.image(
                t.id(),
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        (Thumb::Loading, _) => {
            let spinner =
                egui::Rect::from_center_size(rect.center(), egui::Vec2::splat(THUMB / 2.0));
            ui.put(spinner, egui::Spinner::new().size(THUMB / 2.0))
                .on_hover_text("Loading the image");
        }
        (Thumb::Plain, Map::Flat(c)) => {
            let [r, g, b] = c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
            painter.rect_filled(rect, 2.0, egui::Color32::from_rgb(r, g, b));
        }
        (Thumb::Plain, _) => {
            painter.rect_filled(rect, 2.0, egui::Color32::from_rgb(255, 0, 255));
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "missing",
                egui::FontId::proportional(11.0),
                egui::Color32::BLACK,
            );
        }
    }
    ui.painter().rect_stroke(
        rect,
        2.0,
        ui.visuals().widgets.noninteractive.bg_stroke,
        egui::StrokeKind::Inside,
    );
}

/// "3 objects" use it.
fn users_text(n: usize) -> String {
    match n {
        0 => "no object".to_owned(),
        1 => "1 object".to_owned(),
        n => format!("{n} objects"),
    }
}

/// Which material the panel edits (picking one gives it to the selected object, or shows
/// it), how many objects use it, and the list's buttons.
fn list_ui(
    ui: &mut Ui,
    doc: &Document,
    m: usize,
    clipboard: Option<&Material>,
    actions: &mut Vec<Action>,
) {
    let scene = doc.scene();
    let object = doc.selection().object();
    let name = scene.materials.get(m).map_or("", |x| x.name.as_str());
    let users = scene.material_users(m);
    grid(ui, "material list", |ui| {
        let label = object.map_or_else(|| "Edit".to_owned(), |i| format!("Object {}", i + 1));
        row(ui, &label, |ui| {
            ui.horizontal(|ui| {
                let pick = ComboBox::from_id_salt("material pick")
                    .selected_text(name)
                    .show_ui(ui, |ui| {
                        for (k, material) in scene.materials.iter().enumerate() {
                            let text = format!("{} ({})", material.name, scene.material_users(k));
                            if ui.selectable_label(k == m, text).clicked() && k != m {
                                actions.push(Action::Material(match object {
                                    Some(object) => MaterialAction::Assign {
                                        object,
                                        material: k,
                                    },
                                    None => MaterialAction::Show(k),
                                }));
                            }
                        }
                    })
                    .response
                    .on_hover_text(if object.is_some() {
                        "The selected object's material: pick another to give it that one"
                    } else {
                        "The material to edit (select an object to edit its own)"
                    });
                ui.label(users_text(users));
                pick
            })
            .inner
        });
    });
    ui.horizontal(|ui| {
        if ui
            .button("New")
            .accessible_name("New material")
            .on_hover_text(
                "A copy of this material under a new name (the selected object takes it)",
            )
            .clicked()
        {
            actions.push(Action::Material(MaterialAction::New));
        }
        if ui
            .button("Copy")
            .accessible_name("Copy material")
            .on_hover_text("Remember this material's maps and shininess")
            .clicked()
        {
            actions.push(Action::Material(MaterialAction::Copy(m)));
        }
        let paste = clipboard.map_or_else(
            || "Copy a material first".to_owned(),
            |c| {
                format!(
                    "Give this material the maps and shininess of \"{}\"",
                    c.name
                )
            },
        );
        if ui
            .add_enabled(clipboard.is_some(), egui::Button::new("Paste"))
            .accessible_name("Paste material")
            .on_hover_text(paste)
            .on_disabled_hover_text("Copy a material first")
            .clicked()
        {
            actions.push(Action::Material(MaterialAction::Paste(m)));
        }
        let removable = users == 0 && scene.materials.len() > 1;
        if ui
            .add_enabled(removable, egui::Button::new("Remove"))
            .accessible_name("Remove material")
            .on_hover_text("Remove this material from the scene")
            .on_disabled_hover_text("Only a material no object uses can go (and one must stay)")
            .clicked()
        {
            actions.push(Action::Material(MaterialAction::Remove(m)));
        }
        ui.dnd_drag_source(egui::Id::unique("material drag"), MaterialDrag(m), |ui| {
            egui::Frame::group(ui.style())
                .inner_margin(egui::Margin::symmetric(4, 1))
                .show(ui, |ui| ui.label("Drag"));
        })
        .response
        .on_hover_text("Drag onto an object in the view to give it this material");
    });
}

/// The material's name: typed in place (the text stays as typed while the field has the
/// focus), taken without its outer spaces when it is not empty and no other material has
/// it; the objects that name it follow.
fn name_ui(ui: &mut Ui, scene: &mut Scene, m: usize) {
    let id = ui.make_persistent_id(("material name", m));
    let current = scene.materials[m].name.clone();
    let mut text: String = ui
        .data_mut(|d| d.get_temp(id))
        .unwrap_or_else(|| current.clone());
    let mut focused = false;
    grid(ui, "material name", |ui| {
        row(ui, "Name", |ui| {
            let r = ui.text_edit_singleline(&mut text);
            focused = r.has_focus();
            r
        });
    });
    let trimmed = text.trim().to_owned();
    let clash = scene
        .materials
        .iter()
        .enumerate()
        .any(|(k, x)| k != m && x.name == trimmed);
    let refused = trimmed.is_empty() || clash;
    if refused {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            if clash {
                "Another material has this name"
            } else {
                "A material needs a name"
            },
        );
    }
    if focused || refused {
        ui.data_mut(|d| d.insert_temp(id, text));
    } else {
        ui.data_mut(|d| d.remove::<String>(id));
    }
    if !refused && trimmed != current {
        for o in &mut scene.objects {
            if o.material == current {
                o.material.clone_from(&trimmed);
            }
        }
        scene.materials[m].name = trimmed;
    }
}

/// The thumbnails, the folder relative paths start from, and the viewport's renderer.
type Thumbs<'a> = (
    &'a mut Thumbnails,
    Option<&'a Path>,
    Option<&'a crate::render::Renderer>,
);

/// One map's rows: its thumbnail, name and source, and the buttons that change it. A slot
/// without a map (none: flat black) is one line of buttons.
fn slot_ui(
    ui: &mut Ui,
    (m, slot): (usize, MapSlot),
    map: &mut Map,
    (thumbs, dir, renderer): Thumbs<'_>,
    encoding: crate::scene::OutputEncoding,
    actions: &mut Vec<Action>,
) {
    if map.is_black() {
        ui.horizontal(|ui| {
            // The short name in a column of its own, so the empty slots' buttons line up
            // with each other.
            let label = egui::Label::new(egui::RichText::new(slot.short()).strong());
            ui.add_sized([EMPTY_SLOT_LABEL, ui.spacing().interact_size.y], label)
                .on_hover_text(format!("{}: none", slot.label()));
            map_buttons(ui, (m, slot), map, actions);
        });
        return;
    }
    ui.horizontal(|ui| {
        let srgb = encoding == crate::scene::OutputEncoding::GammaCorrect && slot.is_color();
        let thumb = thumbs.get(ui.ctx(), map, (dir, srgb), renderer);
        thumbnail_ui(ui, &thumb, map);
        ui.vertical(|ui| {
            ui.strong(slot.label());
            let source = ui.add(egui::Label::new(describe(map)).truncate());
            if let Map::File(p) = map {
                source.on_hover_text(p.display().to_string());
            }
        });
    });
    ui.horizontal(|ui| map_buttons(ui, (m, slot), map, actions));
    if let Map::Flat(c) = map
        && c.iter().any(|&x| x != 0.0)
    {
        grid(ui, "flat colour", |ui| {
            let label = format!("{} colour", slot.short());
            color_row(ui, &label, c, &FLAT_COLOR, encoding);
        });
    }
}

/// Open…, Built-in…, Flat and Clear (a normal map: None, and no Flat); Clear is left out
/// where there is no map to clear.
fn map_buttons(ui: &mut Ui, (m, slot): (usize, MapSlot), map: &mut Map, actions: &mut Vec<Action>) {
    if ui
        .button("Open…")
        .on_hover_text("Pick an image file (or drop one on the window)")
        .clicked()
    {
        actions.push(Action::PickMap(m, slot));
    }
    // The line above names the map; the picker's own text stays short, so the row keeps its
    // width whatever is picked.
    ComboBox::from_id_salt("built-in")
        .selected_text("Built-in…")
        .show_ui(ui, |ui| {
            // A normal map's slot offers the normal maps, the others the colours.
            for b in BuiltinTexture::ALL
                .into_iter()
                .filter(|b| b.is_normal_map() == (slot == MapSlot::Normal))
            {
                if ui
                    .selectable_label(*map == Map::Builtin(b), b.label())
                    .clicked()
                {
                    *map = Map::Builtin(b);
                }
            }
        })
        .response
        .accessible_name(format!("{} built-in", slot.short()))
        .on_hover_text("A texture that comes with lightlab");
    // A black map is "no map" (Clear): Flat gives it a colour again. A normal map is an
    // image or none.
    let flat_now = matches!(map, Map::Flat(_)) && !map.is_black();
    if slot.is_color()
        && ui
            .add_enabled(!flat_now, egui::Button::new("Flat"))
            .on_hover_text("A single colour instead of an image")
            .clicked()
    {
        *map = Map::Flat(if slot == MapSlot::Emission {
            [0.1; 3]
        } else {
            [0.5; 3]
        });
    }
    if map.is_black() {
        return;
    }
    let (clear, what) = if slot.is_color() {
        ("Clear", "No map: black (no specular, no emission)")
    } else {
        ("None", "No normal map: the surface's own normal")
    };
    if ui.button(clear).on_hover_text(what).clicked() {
        *map = Map::Flat([0.0; 3]);
    }
}

/// The normal map's strength and convention.
fn normal_ui(ui: &mut Ui, material: &mut Material) {
    grid(ui, "normal map", |ui| {
        row(ui, "Normal strength", |ui| {
            wide_slider(
                ui,
                slider(&mut material.normal_strength, NORMAL_STRENGTH.ui_range()),
            )
            .on_hover_text("How far the map tilts the normal: 0 the flat surface, 1 as drawn")
        });
        row(ui, "Green channel", |ui| {
            ComboBox::from_id_salt("normal convention")
                .selected_text(material.normal_convention.label())
                .show_ui(ui, |ui| {
                    for c in NormalConvention::ALL {
                        ui.selectable_value(&mut material.normal_convention, c, c.label());
                    }
                })
                .response
                .on_hover_text(
                    "Which way the map's green channel points: OpenGL maps (Blender, glTF) \
                     up the image, DirectX maps (Unreal, 3ds Max) down. If the relief looks \
                     lit from the wrong side, switch it.",
                )
        });
    });
}

/// The panel.
pub fn ui(
    ui: &mut Ui,
    doc: &Document,
    clipboard: Option<&Material>,
    (thumbs, renderer): (&mut Thumbnails, Option<&crate::render::Renderer>),
    actions: &mut Vec<Action>,
) {
    let original = doc.scene();
    let mut scene = original.clone();
    let dir = doc.asset_dir();
    ui.heading("Material");
    let m = doc.edited_material();
    if m >= scene.materials.len() {
        return;
    }
    list_ui(ui, doc, m, clipboard, actions);
    name_ui(ui, &mut scene, m);
    let encoding = scene.render.output.encoding;
    for slot in MapSlot::ALL {
        let map = slot.get_mut(&mut scene.materials[m]);
        ui.push_id(slot.label(), |ui| {
            slot_ui(
                ui,
                (m, slot),
                map,
                (thumbs, dir.as_deref(), renderer),
                encoding,
                actions,
            );
        });
        ui.add_space(4.0);
    }
    if scene.materials[m].has_normal_map() {
        normal_ui(ui, &mut scene.materials[m]);
    }
    grid(ui, "shininess", |ui| {
        row(ui, "Shininess", |ui| {
            wide_slider(
                ui,
                slider(&mut scene.materials[m].shininess, SHININESS.ui_range()).logarithmic(true),
            )
            .on_hover_text("The Phong exponent: higher is a smaller, sharper highlight")
        });
    });
    push_edit(original, scene, actions);
}
