//! The scene's materials as a list: show one, add, remove, copy and paste a surface, give an
//! object another. A material's maps and shininess are edited by the Material panel as any
//! value is (`Action::Edit`); renaming one renames it in every object that names it.

use super::actions::MaterialAction;
use super::editor::Editor;
use crate::app::document::Selection;
use crate::scene::{MAX_MATERIALS, Material, Scene};

/// A name like `base` that no material of `scene` has: `base`, else `base 2`, `base 3`, ….
#[must_use]
pub fn unique_name(scene: &Scene, base: &str) -> String {
    let taken = |n: &str| scene.materials.iter().any(|m| m.name == n);
    let base = base
        .trim_end_matches(|c: char| c.is_ascii_digit())
        .trim_end();
    let base = if base.is_empty() { "material" } else { base };
    if !taken(base) {
        return base.to_owned();
    }
    // At most MAX_MATERIALS names are taken, so one of the first MAX_MATERIALS + 1 is free.
    (2..MAX_MATERIALS + 3)
        .map(|k| format!("{base} {k}"))
        .find(|n| !taken(n))
        .unwrap_or_else(|| format!("{base} {}", scene.materials.len() + 2))
}

impl Editor {
    pub(super) fn material(&mut self, action: &MaterialAction) {
        let mut scene = self.doc.scene().clone();
        let selection = self.doc.selection().clone();
        match action {
            MaterialAction::Show(m) => self.doc.show_material(*m),
            MaterialAction::New => {
                if scene.materials.len() >= MAX_MATERIALS {
                    self.messages.warn(format!(
                        "a scene holds at most {MAX_MATERIALS} materials; remove one first"
                    ));
                    return;
                }
                let edited = self.doc.edited_material();
                let Some(base) = scene.materials.get(edited).cloned() else {
                    return;
                };
                let name = unique_name(&scene, &base.name);
                scene.materials.push(Material {
                    name: name.clone(),
                    ..base
                });
                let m = scene.materials.len() - 1;
                if let Some(o) = selection.object().and_then(|i| scene.objects.get_mut(i)) {
                    o.material = name;
                }
                self.doc.step(scene, selection);
                self.doc.show_material(m);
            }
            &MaterialAction::Remove(m) => {
                let users = scene.material_users(m);
                if m >= scene.materials.len() || scene.materials.len() == 1 || users > 0 {
                    self.messages.warn(if users > 0 {
                        format!("{users} objects use this material: give them another first")
                    } else {
                        "a scene keeps at least one material".to_owned()
                    });
                    return;
                }
                // Unused, so no object names it (nor takes it as the first by naming none).
                let removed = scene.materials.remove(m);
                self.doc.step(scene, selection);
                self.doc.show_material(m.saturating_sub(1));
                self.messages
                    .info(format!("Removed the material \"{}\"", removed.name));
            }
            &MaterialAction::Copy(m) => {
                if let Some(material) = scene.materials.get(m) {
                    self.material_clipboard = Some(material.clone());
                    self.messages
                        .info(format!("Copied the material \"{}\"", material.name));
                }
            }
            &MaterialAction::Paste(m) => {
                let (Some(copied), Some(target)) =
                    (self.material_clipboard.clone(), scene.materials.get_mut(m))
                else {
                    return;
                };
                *target = Material {
                    name: target.name.clone(),
                    ..copied
                };
                self.doc.step(scene, selection);
            }
            &MaterialAction::Assign { object, material } => {
                let Some(name) = scene.materials.get(material).map(|m| m.name.clone()) else {
                    return;
                };
                let Some(o) = scene.objects.get_mut(object) else {
                    return;
                };
                o.material = name;
                self.doc.step(scene, Selection::object_at(object));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::action::Action;
    use crate::scene::{Map, preset};

    fn editor() -> Editor {
        let mut e = Editor::restored(crate::app::action::Session::default());
        let scene = preset::builtin("material_ball")
            .and_then(|b| b.scene().ok())
            .expect("the material ball");
        e.doc = crate::app::document::Document::new(scene, crate::app::document::Origin::New);
        e
    }

    #[test]
    fn names_stay_unique() {
        let s = Scene::default();
        assert_eq!(unique_name(&s, "container"), "container 2");
        assert_eq!(unique_name(&s, "container 2"), "container 2");
        assert_eq!(unique_name(&s, "brick"), "brick");
        assert_eq!(unique_name(&s, "  "), "material");
    }

    #[test]
    fn a_new_material_goes_to_the_selected_object_and_undoes_in_one_step() {
        let mut e = editor();
        let before = e.doc.scene().clone();
        let _ = e.apply(Action::PickObject(Some(0)));
        let _ = e.apply(Action::Material(MaterialAction::New));
        let s = e.doc.scene();
        assert_eq!(s.materials.len(), before.materials.len() + 1);
        let new = s.materials.len() - 1;
        assert_eq!(s.material_index(&s.objects[0].material), new);
        assert_eq!(e.doc.edited_material(), new);
        // A copy of what the object had, under a name of its own.
        assert!(s.materials[new].same_surface(before.material_of(0)));
        assert_ne!(s.materials[new].name, before.material_of(0).name);
        let _ = e.apply(Action::Undo);
        assert_eq!(e.doc.scene(), &before);
    }

    #[test]
    fn a_used_material_stays_and_paste_keeps_the_name() {
        let mut e = editor();
        let used = e
            .doc
            .scene()
            .material_index(&e.doc.scene().objects[0].material);
        let _ = e.apply(Action::Material(MaterialAction::Remove(used)));
        assert_eq!(
            e.doc.scene().materials.len(),
            editor().doc.scene().materials.len()
        );
        let _ = e.apply(Action::Material(MaterialAction::Show(0)));
        let mut flat = e.doc.scene().clone();
        flat.materials[0].diffuse_map = Map::Flat([0.2, 0.4, 0.6]);
        let _ = e.apply(Action::Edit(Box::new(flat)));
        let _ = e.apply(Action::EndGesture);
        let _ = e.apply(Action::Material(MaterialAction::Copy(0)));
        let last = e.doc.scene().materials.len() - 1;
        let name = e.doc.scene().materials[last].name.clone();
        let _ = e.apply(Action::Material(MaterialAction::Paste(last)));
        let s = e.doc.scene();
        assert_eq!(s.materials[last].name, name);
        assert_eq!(s.materials[last].diffuse_map, Map::Flat([0.2, 0.4, 0.6]));
    }
}
