//! Preset files: a [`Scene`] serialised as RON, loaded with precise errors and saved atomically.
//!
//! Loading is three steps, each with its own error: read the bytes ([`PresetError::Read`]),
//! parse the RON into the scene's shape ([`PresetError::Syntax`], with line and column, also for
//! unknown fields and wrong types), then check the values ([`PresetError::Invalid`], every
//! problem with its field path). The `version` is read first, so a file from a newer lightlab
//! says so instead of failing on a field this build does not know, and a file of an older
//! version goes through its migration step (`scene::migrate`); saving writes the current
//! version.
//!
//! Saving writes the whole scene except empty light sections, deterministically (the same scene
//! gives the same bytes), through [`crate::atomic_write`]. Image paths in a preset are relative
//! to the preset's folder; [`rebase_maps`] rewrites them when a scene moves to another folder.
//!
//! The shipped presets are also embedded in the binary ([`BUILTIN_PRESETS`]).

use std::fmt::Write as _;
use std::io;
use std::path::{Component, Path, PathBuf};

use serde::Deserialize;

use super::validate::{Problem, validate};
use super::{Map, SCENE_VERSION, Scene};
use crate::atomic_write::write_atomic;

/// Why a preset could not be loaded or saved. Every message starts with the file's path.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// The file could not be read.
    #[error("{}: cannot read the preset: {source}", path.display())]
    Read {
        /// The preset file.
        path: PathBuf,
        /// What the system said.
        source: io::Error,
    },
    /// The text is not a scene: bad syntax, a wrong type, an unknown field.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Syntax {
        /// The preset file.
        path: PathBuf,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// What the parser expected.
        message: String,
    },
    /// The scene parsed but breaks rules; each problem names its field.
    #[error("{}", problems_text(path, problems))]
    Invalid {
        /// The preset file.
        path: PathBuf,
        /// Every broken rule, in file order.
        problems: Vec<Problem>,
    },
    /// The file is from a newer lightlab whose format this build does not know.
    #[error(
        "{}: made by a newer lightlab (preset version {found}; this build reads versions up to {SCENE_VERSION})",
        path.display()
    )]
    TooNew {
        /// The preset file.
        path: PathBuf,
        /// The version the file states.
        found: u32,
    },
    /// The file could not be written; the previous file, if any, is unchanged.
    #[error("{}: cannot save the preset: {source}", path.display())]
    Write {
        /// The preset file.
        path: PathBuf,
        /// What the system said.
        source: io::Error,
    },
}

fn problems_text(path: &Path, problems: &[Problem]) -> String {
    let mut text = String::new();
    for (i, p) in problems.iter().enumerate() {
        if i > 0 {
            text.push('\n');
        }
        let _ = write!(text, "{}: {p}", path.display());
    }
    text
}

impl PresetError {
    /// The message as lines, each starting with the file's path (for `lightlab check`).
    #[must_use]
    pub fn lines(&self) -> Vec<String> {
        self.to_string().lines().map(str::to_owned).collect()
    }
}

/// A preset shipped inside the binary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuiltinPreset {
    /// File stem under `presets/`, e.g. `learnopengl`.
    pub name: &'static str,
    /// Label for menus.
    pub label: &'static str,
    /// The RON text.
    pub text: &'static str,
}

/// The shipped presets, the classic scene first (the shapes' scenes last: the tests alternate
/// the encodings over this order).
pub const BUILTIN_PRESETS: [BuiltinPreset; 9] = [
    BuiltinPreset {
        name: "learnopengl",
        label: "Classic (LearnOpenGL)",
        text: include_str!("../../presets/learnopengl.ron"),
    },
    BuiltinPreset {
        name: "desert",
        label: "Desert",
        text: include_str!("../../presets/desert.ron"),
    },
    BuiltinPreset {
        name: "factory",
        label: "Factory",
        text: include_str!("../../presets/factory.ron"),
    },
    BuiltinPreset {
        name: "horror",
        label: "Horror",
        text: include_str!("../../presets/horror.ron"),
    },
    BuiltinPreset {
        name: "biochemical_lab",
        label: "Biochemical lab",
        text: include_str!("../../presets/biochemical_lab.ron"),
    },
    BuiltinPreset {
        name: "many_lights",
        label: "Many lights (128 lamps)",
        text: include_str!("../../presets/many_lights.ron"),
    },
    BuiltinPreset {
        name: "floor",
        label: "Floor (the classic containers on a floor)",
        text: include_str!("../../presets/floor.ron"),
    },
    BuiltinPreset {
        name: "material_ball",
        label: "Material ball (sphere, box, plane)",
        text: include_str!("../../presets/material_ball.ron"),
    },
    BuiltinPreset {
        name: "brick_wall",
        label: "Brick wall (a normal map)",
        text: include_str!("../../presets/brick_wall.ron"),
    },
];

impl BuiltinPreset {
    /// The path shown in messages about this preset (`presets/<name>.ron`).
    #[must_use]
    pub fn display_path(&self) -> PathBuf {
        PathBuf::from(format!("presets/{}.ron", self.name))
    }

    /// The scene it holds.
    pub fn scene(&self) -> Result<Scene, PresetError> {
        parse(self.text, &self.display_path())
    }
}

/// The built-in preset named `name`, if there is one.
#[must_use]
pub fn builtin(name: &str) -> Option<&'static BuiltinPreset> {
    BUILTIN_PRESETS.iter().find(|p| p.name == name)
}

/// What a scene holds, in a sentence: "A sun, 5 point lights and 1 spotlight over 10
/// containers." (a saved preset's description when its old one no longer fits).
#[must_use]
pub fn contents(scene: &Scene) -> String {
    let count = |n: usize, one: &str, many: &str| match n {
        1 => format!("1 {one}"),
        n => format!("{n} {many}"),
    };
    let mut lights = Vec::new();
    if scene.directional_light.is_some() {
        lights.push("a sun".to_owned());
    }
    if !scene.point_lights.is_empty() {
        lights.push(count(
            scene.point_lights.len(),
            "point light",
            "point lights",
        ));
    }
    if !scene.spot_lights.is_empty() {
        lights.push(count(scene.spot_lights.len(), "spotlight", "spotlights"));
    }
    let lights = match lights.as_slice() {
        [] => "No light".to_owned(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    };
    let mut lights = lights;
    if let Some(first) = lights.get(..1) {
        lights = first.to_uppercase() + &lights[1..];
    }
    format!(
        "{lights} over {}.",
        count(scene.objects.len(), "container", "containers")
    )
}

/// The classic scene from the embedded `presets/learnopengl.ron`.
#[must_use]
pub fn default_scene() -> Scene {
    // A test proves the embedded preset parses; should it ever not, the code copy is the same.
    BUILTIN_PRESETS[0]
        .scene()
        .unwrap_or_else(|_| Scene::classic())
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Only the version, read before the whole scene so newer files fail politely. Named as the
/// scene, since its name shows in syntax errors ("Expected struct `Scene` but found …").
#[derive(Deserialize)]
#[serde(rename = "Scene")]
struct VersionProbe {
    #[serde(default)]
    version: Option<u32>,
}

fn syntax_error(path: &Path, e: &ron::error::SpannedError) -> PresetError {
    PresetError::Syntax {
        path: path.to_owned(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    }
}

/// Parses and validates preset text; `path` names it in messages, and its folder is where
/// the models it names are found (their paths relative to it).
pub fn parse(text: &str, path: &Path) -> Result<Scene, PresetError> {
    crate::models::with_base_dir(path.parent(), || parse_here(text, path))
}

fn parse_here(text: &str, path: &Path) -> Result<Scene, PresetError> {
    let options = ron_options();
    let probe: VersionProbe = options.from_str(text).map_err(|e| syntax_error(path, &e))?;
    let version = probe.version.unwrap_or(SCENE_VERSION);
    if version > SCENE_VERSION {
        return Err(PresetError::TooNew {
            path: path.to_owned(),
            found: version,
        });
    }
    let scene: Scene = if probe.version.is_none() {
        // No version: today's layout, or a hand-written file of the one-material layout.
        options.from_str(text).or_else(|e| {
            options
                .from_str(text)
                .map(super::migrate::v3_to_v4)
                .map_err(|_| syntax_error(path, &e))
        })?
    } else if version <= 3 {
        // Version 3 added the objects' shapes: a version 2 scene holds boxes, as it reads.
        let v3 = if version <= 1 {
            let v1 = if version == 0 {
                let old: super::migrate::SceneV0 =
                    options.from_str(text).map_err(|e| syntax_error(path, &e))?;
                super::migrate::v0_to_v1(old)
            } else {
                options.from_str(text).map_err(|e| syntax_error(path, &e))?
            };
            super::migrate::v1_to_v2(v1)
        } else {
            options.from_str(text).map_err(|e| syntax_error(path, &e))?
        };
        super::migrate::v3_to_v4(v3)
    } else {
        options.from_str(text).map_err(|e| syntax_error(path, &e))?
    };
    let scene = Scene {
        version: SCENE_VERSION,
        ..scene
    };
    let problems = validate(&scene);
    if problems.is_empty() {
        Ok(scene)
    } else {
        Err(PresetError::Invalid {
            path: path.to_owned(),
            problems,
        })
    }
}

/// Reads, parses and validates a preset file.
pub fn load(path: &Path) -> Result<Scene, PresetError> {
    let bytes = std::fs::read(path).map_err(|source| PresetError::Read {
        path: path.to_owned(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let valid = std::str::from_utf8(valid).unwrap_or_default();
        PresetError::Syntax {
            path: path.to_owned(),
            line: valid.matches('\n').count() + 1,
            column: valid.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            message: "the file is not UTF-8 text".to_owned(),
        }
    })?;
    parse(&text, path)
}

/// The first line of every saved preset.
const HEADER: &str =
    "// lightlab scene preset: edit it here or in the editor (`cargo run --release`).\n";

/// The preset text of `scene`: deterministic, so equal scenes give equal bytes.
#[must_use]
pub fn to_ron(scene: &Scene) -> String {
    let config = ron::ser::PrettyConfig::new()
        .indentor("    ")
        .struct_names(false)
        .separate_tuple_members(false)
        .compact_arrays(false);
    let body = ron_options()
        .to_string_pretty(scene, config)
        // The scene holds only strings, numbers, sequences and plain enums; RON writes them all.
        .unwrap_or_else(|e| format!("// cannot serialise this scene: {e}\n"));
    format!("{HEADER}{body}\n")
}

/// Saves `scene` to `path` atomically. Relative image paths are written as they are: call
/// [`rebase_maps`] first when the scene came from another folder; model paths are written
/// relative to `path`'s folder.
pub fn save(scene: &Scene, path: &Path) -> Result<(), PresetError> {
    // Its models' paths are written relative to the file's folder.
    let text = crate::models::with_base_dir(path.parent(), || to_ron(scene));
    write_atomic(path, text.as_bytes()).map_err(|source| PresetError::Write {
        path: path.to_owned(),
        source,
    })
}

/// Rewrites the scene's relative image paths, which were relative to `from_dir`, to be
/// relative to `to_dir` (where the scene is about to be saved). `from_dir` None means the
/// paths are absolute or the scene has no folder yet; absolute paths become relative too.
pub fn rebase_maps(scene: &mut Scene, from_dir: Option<&Path>, to_dir: &Path) {
    for map in scene.maps_mut() {
        if let Map::File(path) = map {
            let absolute = match from_dir {
                Some(dir) if path.is_relative() => dir.join(&*path),
                _ => path.clone(),
            };
            *path = relative_path(&absolute, to_dir);
        }
    }
}

/// `target` expressed relative to the folder `base` (both made absolute first), or `target`
/// absolute when they share no root.
#[must_use]
pub fn relative_path(target: &Path, base: &Path) -> PathBuf {
    let (Ok(target), Ok(base)) = (std::path::absolute(target), std::path::absolute(base)) else {
        return target.to_owned();
    };
    let target = lexical_normal(&target);
    let base = lexical_normal(&base);
    let t: Vec<Component> = target.components().collect();
    let b: Vec<Component> = base.components().collect();
    if t.first() != b.first() {
        return target;
    }
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out
}

/// Removes `.` and folds `a/..` without touching the file system.
#[must_use]
pub fn lexical_normal(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    out
}

/// Resolves a map's file path against the preset's folder (`None`: the current folder).
#[must_use]
pub fn resolve_map_path(path: &Path, preset_dir: Option<&Path>) -> PathBuf {
    match preset_dir {
        Some(dir) if path.is_relative() => dir.join(path),
        _ => path.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contents_say_what_a_scene_holds() {
        let mut scene = default_scene();
        assert_eq!(
            contents(&scene),
            "A sun, 4 point lights and 1 spotlight over 10 containers."
        );
        scene.directional_light = None;
        scene.spot_lights.clear();
        scene.point_lights.truncate(1);
        scene.objects.truncate(1);
        assert_eq!(contents(&scene), "1 point light over 1 container.");
    }

    #[test]
    fn builtin_presets_parse() {
        for p in &BUILTIN_PRESETS {
            p.scene().unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn embedded_classic_preset_equals_the_code_copy() {
        assert_eq!(default_scene(), Scene::classic());
    }

    #[test]
    fn relative_paths() {
        let p = relative_path(Path::new("/a/b/tex.png"), Path::new("/a/c/d"));
        assert_eq!(p, Path::new("../../b/tex.png"));
        let p = relative_path(Path::new("/a/b/./x/../tex.png"), Path::new("/a/b"));
        assert_eq!(p, Path::new("tex.png"));
    }

    #[test]
    fn rebase_keeps_pointing_at_the_same_file() {
        let mut s = Scene::default();
        s.materials[0].diffuse_map = Map::File("img/wood.png".into());
        rebase_maps(
            &mut s,
            Some(Path::new("/home/u/presets")),
            Path::new("/home/u/out"),
        );
        assert_eq!(
            s.materials[0].diffuse_map,
            Map::File("../presets/img/wood.png".into())
        );
    }
}
