//! `lightlab check`: every problem of a preset file, each line starting with the file's path.
//!
//! A preset is checked the way the editor would load it: parse and validate (see
//! [`crate::scene::preset`]), then open the header of every image it names (no pixels are
//! decoded, so even a decompression bomb is answered at once).

use std::path::Path;

use crate::scene::Map;
use crate::scene::preset::{self, resolve_map_path};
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
        [
            (format!("materials[{i}].diffuse_map"), &m.diffuse_map),
            (format!("materials[{i}].specular_map"), &m.specular_map),
            (format!("materials[{i}].emission_map"), &m.emission_map),
        ]
    });
    maps.filter_map(|(field, map)| match map {
        Map::File(p) => texels::probe(&resolve_map_path(p, dir))
            .err()
            .map(|e| format!("{}: {field}: {e}", path.display())),
        Map::Builtin(_) | Map::Flat(_) => None,
    })
    .collect()
}
