//! The material panel: the diffuse, specular and emission maps, and shininess.
//!
//! Each map shows a thumbnail and where it comes from, and can be opened from a file, set to
//! a built-in texture, made a flat colour or cleared. A flat map is a uniform (no texture is
//! sampled). Images are checked when picked: an unreadable one leaves the old map and says
//! why (see the app's map loading).

use std::collections::HashMap;
use std::path::Path;

use egui::{ComboBox, Slider, Ui};

use super::{Command, color_ui};
use crate::scene::{BuiltinTexture, MAX_SHININESS, MIN_SHININESS, Map, Scene};

/// The three maps, in the order of [`Command::OpenMap`]'s index.
pub const MAP_NAMES: [&str; 3] = ["Diffuse map", "Specular map", "Emission map"];
/// Short names for the built-in pickers.
const SHORT_NAMES: [&str; 3] = ["Diffuse", "Specular", "Emission"];

/// Thumbnails of maps, made once per source.
#[derive(Default)]
pub struct Thumbnails {
    cache: HashMap<String, Option<egui::TextureHandle>>,
}

impl std::fmt::Debug for Thumbnails {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Thumbnails")
            .field("cached", &self.cache.len())
            .finish()
    }
}

impl Thumbnails {
    /// The thumbnail of a texture map (None for a flat map or an unreadable image).
    fn get(
        &mut self,
        ctx: &egui::Context,
        map: &Map,
        dir: Option<&Path>,
    ) -> Option<egui::TextureHandle> {
        if !map.is_texture() {
            return None;
        }
        self.cache
            .entry(format!("{map:?} in {dir:?}"))
            .or_insert_with(|| {
                let image = crate::texels::load_map(map, dir).ok().flatten()?;
                let small = image::imageops::thumbnail(&image, 64, 64);
                let color = egui::ColorImage::from_rgba_unmultiplied(
                    [small.width() as usize, small.height() as usize],
                    small.as_raw(),
                );
                Some(ctx.load_texture(
                    format!("thumbnail {map:?}"),
                    color,
                    egui::TextureOptions::LINEAR,
                ))
            })
            .clone()
    }

    /// Forgets file thumbnails (after files changed).
    pub fn forget(&mut self) {
        self.cache.clear();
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

/// The panel.
pub fn ui(
    ui: &mut Ui,
    scene: &mut Scene,
    dir: Option<&Path>,
    thumbs: &mut Thumbnails,
    commands: &mut Vec<Command>,
) {
    ui.heading("Material");
    let encoding = scene.render.output;
    let m = &mut scene.material;
    for (i, map) in [&mut m.diffuse_map, &mut m.specular_map, &mut m.emission_map]
        .into_iter()
        .enumerate()
    {
        let name = MAP_NAMES[i];
        ui.push_id(name, |ui| {
            ui.horizontal(|ui| {
                if let Some(t) = thumbs.get(ui.ctx(), map, dir) {
                    ui.image((t.id(), egui::vec2(48.0, 48.0)));
                } else if map.is_texture() {
                    ui.colored_label(egui::Color32::from_rgb(255, 0, 255), "missing");
                }
                ui.vertical(|ui| {
                    ui.strong(name);
                    ui.label(describe(map)).on_hover_text(match map {
                        Map::File(p) => p.display().to_string(),
                        _ => String::new(),
                    });
                });
            });
            ui.horizontal_wrapped(|ui| {
                if ui
                    .button("Open…")
                    .on_hover_text("Pick an image file (or drop one on the window)")
                    .clicked()
                {
                    commands.push(Command::OpenMap(i));
                }
                let picker = ui.label("Built-in");
                let combo = ComboBox::from_id_salt((name, "built-in"))
                    .selected_text(match map {
                        Map::Builtin(b) => b.label(),
                        _ => "choose",
                    })
                    .show_ui(ui, |ui| {
                        for b in BuiltinTexture::ALL {
                            if ui
                                .selectable_label(*map == Map::Builtin(b), b.label())
                                .clicked()
                            {
                                *map = Map::Builtin(b);
                            }
                        }
                    });
                let short = SHORT_NAMES[i];
                combo.response.labelled_by(picker.id).widget_info(|| {
                    egui::WidgetInfo::labeled(
                        egui::Role::ComboBox,
                        true,
                        format!("{short} built-in"),
                    )
                });
                let flat_now = matches!(map, Map::Flat(_)) && !(i == 2 && map.is_black());
                if !flat_now
                    && ui
                        .button("Flat")
                        .on_hover_text("A single colour instead of an image")
                        .clicked()
                {
                    *map = Map::Flat(if i == 2 { [0.1; 3] } else { [0.5; 3] });
                }
                if ui
                    .button("Clear")
                    .on_hover_text("No map: black (no specular, no emission)")
                    .clicked()
                {
                    *map = Map::Flat([0.0; 3]);
                }
            });
            if let Map::Flat(c) = map
                && !(i == 2 && c.iter().all(|&x| x == 0.0))
            {
                color_ui(
                    ui,
                    &format!("{} colour", SHORT_NAMES[i]),
                    c,
                    100.0,
                    encoding,
                );
            }
        });
        ui.add_space(4.0);
    }
    ui.add(
        Slider::new(&mut m.shininess, MIN_SHININESS..=MAX_SHININESS)
            .logarithmic(true)
            .text("Shininess"),
    )
    .on_hover_text("The Phong exponent: higher is a smaller, sharper highlight");
}
