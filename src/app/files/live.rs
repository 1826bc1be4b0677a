//! The look-dev loop's file side: what a save in another editor does to the open scene.
//!
//! [`super::watch`] says which watched file changed. A texture is read again and uploaded
//! (a file that cannot be read, deleted or half written, keeps the last good texture, with a
//! message). The shaders are rebuilt for every specialisation the scene can reach and the
//! general one, and replace the old ones only if all build (else the error, with the file's
//! line and column, shows in the messages and as a banner on the viewport). The open preset
//! is read again: if it does not parse (a save in progress) nothing changes; otherwise it
//! becomes an [`Action::PresetOnDisk`], and the action layer decides (reload, or ask).
//! Each applied change notes how long it took from the save's first event to the new frame.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::watch::Watch;
use crate::app::action::{Action, Changed, Editor, Kind};
use crate::app::viewport::Viewport;
use crate::render::shaders::compose::SourceFile;
use crate::scene::{Map, preset};

/// The state of the loop.
#[derive(Debug, Default)]
pub struct Live {
    /// The watcher (None in tests built without a window).
    pub watch: Option<Watch>,
    /// The last shader error, shown as a banner until a good shader replaces it.
    pub shader_error: Option<String>,
    /// A change applied, waiting for its frame: when its first event came, the frame count
    /// then, and what changed.
    waiting: Option<(Instant, u64, String)>,
    /// The last latency from a save to its frame.
    pub last_latency: Option<Duration>,
}

/// Where shaders are reloaded from: `LIGHTLAB_SHADER_DIR`, else the source tree's `shaders/`
/// when it exists.
#[must_use]
pub fn shader_dir() -> Option<PathBuf> {
    std::env::var_os("LIGHTLAB_SHADER_DIR")
        .map(PathBuf::from)
        .or_else(|| Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")))
        .filter(|d| d.join(SourceFile::Lighting.name()).is_file())
}

/// The files the scene uses now: its preset, its image and model files, the shader files.
#[must_use]
pub fn watched_files(editor: &Editor) -> Vec<(PathBuf, Kind)> {
    let doc = editor.document();
    let mut files = Vec::new();
    if let Some(p) = doc.path() {
        files.push((p.to_owned(), Kind::Preset));
    }
    let dir = doc.asset_dir();
    for map in doc.scene().maps() {
        if let Map::File(p) = map {
            let path = preset::resolve_map_path(p, dir.as_deref());
            // An image inside a model file: that file is watched (read again, it is read
            // again as a model and its images as textures).
            match crate::models::embedded_image(&path) {
                Some((model, _)) => files.push((model, Kind::Model)),
                _ => files.push((path, Kind::Texture)),
            }
        }
    }
    for o in &doc.scene().objects {
        if let crate::scene::Shape::Model { file } = o.shape {
            files.push((file.path(), Kind::Model));
        }
    }
    if let Some(dir) = shader_dir() {
        for file in SourceFile::ALL {
            files.push((dir.join(file.name()), Kind::Shader));
        }
    }
    files
}

/// Whether a map of the scene is an image inside the model file at `model`.
fn holds_maps(editor: &Editor, model: &Path) -> bool {
    let doc = editor.document();
    let dir = doc.asset_dir();
    doc.scene().maps().any(|map| {
        matches!(map, Map::File(p) if crate::models::embedded_image(
            &preset::resolve_map_path(p, dir.as_deref())
        )
        .is_some_and(|(m, _)| crate::render::device::texture::same_file(&m, model)))
    })
}

/// Reads the open preset as it is on disk now, as an action (None when the document has no
/// file, or the file does not read as a preset: then a message says why).
#[must_use]
pub fn read_preset(editor: &mut Editor, path: &Path, since: Option<Instant>) -> Option<Action> {
    let scene = match std::fs::read_to_string(path) {
        Err(_) if !path.exists() => {
            editor.messages.warn(format!(
                "{} was deleted or moved on disk; your scene stays (Save writes it again)",
                path.display()
            ));
            return None;
        }
        Err(e) => {
            editor.messages.warn(format!(
                "{}: cannot be read: {e}; the scene stays",
                path.display()
            ));
            return None;
        }
        Ok(text) => match preset::parse(&text, path) {
            Ok(scene) => scene,
            Err(e) => {
                editor.messages.warn(format!(
                    "{e}\n(the file changed on disk but does not read as a preset, perhaps a \
                     save in progress; the scene stays, and the file is read again on its next \
                     change)"
                ));
                return None;
            }
        },
    };
    Some(Action::PresetOnDisk {
        path: path.to_owned(),
        scene: Box::new(scene),
        since,
    })
}

/// At start, and when watching is turned back on: the preset may have changed on disk while
/// nobody looked.
#[must_use]
pub fn check_preset_on_disk(editor: &mut Editor) -> Option<Action> {
    let path = editor.document().path().map(Path::to_owned)?;
    path.is_file()
        .then(|| read_preset(editor, &path, None))
        .flatten()
}

impl Live {
    /// Each frame: follows the scene's files and turns settled changes into actions.
    pub fn poll(&mut self, ctx: &egui::Context, editor: &mut Editor, actions: &mut Vec<Action>) {
        if !editor.watching() {
            return;
        }
        let files = watched_files(editor);
        let Some(w) = &mut self.watch else {
            return;
        };
        w.set_files(&files);
        if let Some(p) = w.problem.take() {
            editor.messages.warn(p);
        }
        let (ready, waiting) = w.poll(Instant::now());
        if waiting {
            ctx.request_repaint_after(super::watch::DEBOUNCE);
        }
        actions.extend(ready.into_iter().map(Action::FileChanged));
    }

    /// Watching was turned on (what changed meanwhile is read: the preset, the images, the
    /// shaders) or off.
    pub fn watch_files(
        &mut self,
        on: bool,
        editor: &mut Editor,
        frame: Option<&mut Viewport>,
    ) -> Vec<Action> {
        if !on {
            if let Some(w) = &mut self.watch {
                w.set_files(&[]);
            }
            return Vec::new();
        }
        let actions = check_preset_on_disk(editor).into_iter().collect();
        if let Some(v) = frame {
            v.renderer.reload_textures();
            v.request();
            if let Some(dir) = shader_dir() {
                self.reload_shaders_from(&dir, editor, v);
            }
        }
        actions
    }

    /// A watched file changed.
    pub fn file_changed(
        &mut self,
        change: &Changed,
        editor: &mut Editor,
        frame: Option<&mut Viewport>,
    ) -> Option<Action> {
        match change.kind {
            Kind::Shader => {
                let dir = change.path.parent().map(Path::to_owned).unwrap_or_default();
                if let Some(v) = frame
                    && self.reload_shaders_from(&dir, editor, v)
                {
                    self.wait_for_frame(v, change.since, "the shader");
                }
                None
            }
            Kind::Texture => {
                if let Some(v) = frame {
                    self.texture_changed(change, editor, v);
                }
                None
            }
            Kind::Model => {
                crate::models::ModelFile::new(&change.path).reload();
                if let Some(v) = frame {
                    if holds_maps(editor, &change.path) {
                        v.renderer.reload_textures();
                    }
                    v.request();
                    self.wait_for_frame(v, change.since, &change.path.display().to_string());
                }
                None
            }
            Kind::Preset => {
                let ours = editor
                    .document()
                    .path()
                    .is_some_and(|p| crate::render::device::texture::same_file(p, &change.path));
                ours.then(|| read_preset(editor, &change.path, Some(change.since)))
                    .flatten()
            }
        }
    }

    fn texture_changed(&mut self, change: &Changed, editor: &mut Editor, frame: &mut Viewport) {
        let path = &change.path;
        match frame.renderer.reload_texture_file(path) {
            Ok(true) => {
                // Its frame is drawn when the texture is there (`take_images_loaded`).
                self.wait_for_frame(frame, change.since, &path.display().to_string());
            }
            Ok(false) => {}
            Err(e) if !path.exists() => editor.messages.warn(format!(
                "{} was deleted or moved; the last good texture stays in use ({e})",
                path.display()
            )),
            Err(e) => editor.messages.warn(format!(
                "{e}; the last good texture stays in use (it is read again on its next change)"
            )),
        }
    }

    /// Reloads the shader files from `dir`: `lighting.wgsl`, and `globals.wgsl` and
    /// `light_cube.wgsl` where they are there (else the ones in use stay). Every shader a
    /// scene can need must compile (see `render::shaders::compose::coverage_keys`); a broken file keeps
    /// the last good shaders, and the error, naming the file, line and column, is shown (and
    /// stays as a banner over the viewport until good shaders replace it). Returns whether
    /// the shaders were replaced.
    pub fn reload_shaders_from(
        &mut self,
        dir: &Path,
        editor: &mut Editor,
        frame: &mut Viewport,
    ) -> bool {
        let scene = editor.render_scene();
        let mut sources = frame.renderer.shader_sources().as_ref().clone();
        let mut read = Vec::new();
        for file in SourceFile::ALL {
            let path = dir.join(file.name());
            match std::fs::read_to_string(&path) {
                Ok(text) => {
                    *sources.get_mut(file) = text;
                    read.push(file.name());
                }
                Err(e) if file == SourceFile::Lighting => {
                    editor
                        .messages
                        .error(format!("{}: cannot read the shader: {e}", path.display()));
                    return false;
                }
                // The others are optional: the one in use stays.
                Err(_) => {}
            }
        }
        match frame.reload_shaders(sources, &scene) {
            Ok(()) => {
                self.shader_error = None;
                editor.messages.info(format!(
                    "Reloaded {} from {}",
                    read.join(", "),
                    dir.display()
                ));
                true
            }
            Err(e) => {
                // "…/shaders/lighting.wgsl:123:9: message": the error names its file.
                let text = match &e {
                    crate::render::RenderError::ShaderSource { .. } => {
                        format!("{}{}{e}", dir.display(), std::path::MAIN_SEPARATOR)
                    }
                    e => format!("{}: {e}", dir.join(SourceFile::Lighting.name()).display()),
                };
                editor
                    .messages
                    .error(format!("{text}; the last good shader stays in use"));
                self.shader_error = Some(text);
                false
            }
        }
    }

    /// A change was applied: its latency is noted once its frame is drawn.
    pub fn wait_for_frame(&mut self, frame: &Viewport, since: Instant, what: &str) {
        self.waiting = Some((since, frame.frames_rendered, what.to_owned()));
    }

    /// After the viewport painted: notes the latency of a change whose frame is now drawn.
    pub fn note_latency(&mut self, frame: Option<&Viewport>, editor: &mut Editor) {
        let (Some((since, frames, what)), Some(v)) = (&mut self.waiting, frame) else {
            return;
        };
        if v.renderer.images_loading() {
            // Its image loads on the viewport's worker: the frames drawn meanwhile show the
            // texture it replaces.
            *frames = v.frames_rendered;
            return;
        }
        if v.frames_rendered > *frames {
            let latency = since.elapsed();
            editor.messages.info(format!(
                "{what} changed on disk; its frame was drawn {:.0} ms after the save",
                latency.as_secs_f64() * 1e3
            ));
            self.last_latency = Some(latency);
            self.waiting = None;
        }
    }
}
