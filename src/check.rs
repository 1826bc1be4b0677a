//! `lightlab check`: every problem of a preset file, each line starting with the file's path.
//!
//! A preset is checked the way the editor would load it: parse and validate (see
//! [`crate::scene::preset`]), then open the header of every image it names (no pixels are
//! decoded, so even a decompression bomb is answered at once) and load every model file it
//! names (a model that cannot be loaded would show as missing).

use std::path::Path;

use crate::models::Status;
use crate::scene::preset::{self, resolve_map_path};
use crate::scene::{Map, MapSlot, Shape};
use crate::texels;

/// The problems of the preset at `path`; empty when it would load cleanly.
#[must_use]
pub fn check_preset(path: &Path) -> Vec<String> {
    let scene = match preset::load(path) {
        Ok(scene) => scene,
        Err(e) => return e.lines(),
    };
    let dir = path.parent();
    let maps = scene.materials.iter().enumerate().flat_map(|(i, m)| {
        MapSlot::ALL.map(|slot| (format!("materials[{i}].{}", slot.field()), slot.get(m)))
    });
    let mut problems: Vec<String> = maps
        .filter_map(|(field, map)| match map {
            Map::File(p) => texels::probe(&resolve_map_path(p, dir))
                .err()
                .map(|e| format!("{}: {field}: {e}", path.display())),
            Map::Builtin(_) | Map::Flat(_) => None,
        })
        .collect();
    for (i, o) in scene.objects.iter().enumerate() {
        if let Shape::Model { file } = o.shape
            && let Status::Failed(e) = file.status()
        {
            problems.push(format!("{}: objects[{i}].shape.file: {e}", path.display()));
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scratch folder of its own for the test `name`.
    fn scratch(name: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("lightlab-check-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch");
        dir
    }

    /// `check`'s one problem with `scene` saved in `dir`, which says `field` and `file`.
    fn one_problem(scene: &crate::scene::Scene, dir: &Path, field: &str, file: &str) {
        let path = dir.join("checked.ron");
        preset::save(scene, &path).expect("save");
        let lines = check_preset(&path);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(
            lines[0].contains(field) && lines[0].contains(file),
            "{lines:?}"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn every_map_slot_is_checked_the_normal_map_too() {
        let dir = scratch("n");
        let mut scene = crate::scene::Scene::classic();
        scene.materials[0].normal_map = Map::File("missing_normal.png".into());
        one_problem(
            &scene,
            &dir,
            "materials[0].normal_map",
            "missing_normal.png",
        );
    }

    #[test]
    fn a_model_that_cannot_be_loaded_is_a_problem_naming_its_object() {
        let dir = scratch("m");
        std::fs::write(
            dir.join("ring.obj"),
            crate::models::samples::torus_obj(8, 4),
        )
        .expect("a model");
        let mut scene = crate::scene::Scene::classic();
        for name in ["ring.obj", "gone.obj"] {
            scene.objects.push(crate::scene::Object {
                shape: Shape::Model {
                    file: crate::models::ModelFile::new(&dir.join(name)),
                },
                ..crate::scene::Object::default()
            });
        }
        one_problem(&scene, &dir, "objects[11].shape.file", "gone.obj");
    }
}
