//! Models from files (Wavefront OBJ, glTF 2.0 / GLB): one loaded mesh per file, shared by
//! the GPU renderer, the f64 reference and the editor's picking.
//!
//! An object whose shape is [`crate::scene::Shape::Model`] names its file by a
//! [`ModelFile`]: a small handle to the file's absolute path, interned for the process, so
//! a shape stays plain `Copy` data. The geometry behind it is loaded once ([`load`]) and
//! kept here; a file saved again is loaded again ([`ModelFile::reload`]).
//!
//! Who waits: a thread that asked [`never_wait_on_this_thread`] (the editor's, which draws
//! the window) is answered at once, the file loading in the background meanwhile (the object
//! is drawn once it is there); every other thread (exports, the reference, tests) loads the
//! file where it asks, or waits for the load under way.

mod bvh;
mod load;
pub mod samples;
mod tangents;

use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, LazyLock, Mutex, PoisonError};

pub use bvh::Bvh;

use crate::scene::{Camera, Map, MapSlot, Material, Object, Scene, Shape};
pub use load::{
    MAX_MODEL_BYTES, MAX_TRIANGLES, MAX_VERTICES, ModelError, ModelMaps, ModelMesh, parse,
};

/// A model file: its absolute path, interned (equal paths, equal handles).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ModelFile(u32);

/// What a model file's load has come to.
#[derive(Clone, Debug)]
pub enum Status {
    /// Not loaded yet, or loading.
    Loading,
    /// Its mesh.
    Ready(Arc<ModelMesh>),
    /// Why it could not be loaded (the message names the file).
    Failed(Arc<ModelError>),
}

#[derive(Default)]
struct State {
    /// The last load's outcome (kept while a newer one runs, so a reload shows the old mesh).
    current: Option<Result<Arc<ModelMesh>, Arc<ModelError>>>,
    /// A load runs now.
    loading: bool,
    /// The file changed since `current` was read.
    stale: bool,
}

struct Entry {
    path: PathBuf,
    state: Mutex<State>,
    done: Condvar,
}

#[derive(Default)]
struct Library {
    entries: Vec<Arc<Entry>>,
    by_path: HashMap<PathBuf, u32>,
}

static LIBRARY: LazyLock<Mutex<Library>> = LazyLock::new(Mutex::default);
/// How many loads have ended (what was drawn before may show a model differently now).
static LOADS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
/// What background loads could not load, not yet shown (the editor's messages take them).
static FAILURES: Mutex<Vec<String>> = Mutex::new(Vec::new());
/// Called when a background load ends (the editor asks for a frame).
static WAKER: Mutex<Option<Box<dyn Fn() + Send>>> = Mutex::new(None);

thread_local! {
    static NO_WAIT: Cell<bool> = const { Cell::new(false) };
    /// The folder a preset being read or written lives in: model paths in its text are
    /// relative to it.
    static BASE: RefCell<Option<PathBuf>> = const { RefCell::new(None) };
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// This thread never waits for a model: it gets what is there now, and loads start in the
/// background (the editor's thread, which draws the window).
pub fn never_wait_on_this_thread() {
    NO_WAIT.with(|w| w.set(true));
}

/// `wake` is called whenever a background load has ended.
pub fn on_loaded(wake: impl Fn() + Send + 'static) {
    *lock(&WAKER) = Some(Box::new(wake));
}

/// Runs `f` with model paths in preset text relative to `dir` (written relative to it, read
/// against it).
pub fn with_base_dir<T>(dir: Option<&Path>, f: impl FnOnce() -> T) -> T {
    let before = BASE.with(|b| b.replace(dir.map(Path::to_owned)));
    let out = f();
    BASE.with(|b| *b.borrow_mut() = before);
    out
}

impl ModelFile {
    /// The handle of the file at `path` (made absolute against the current folder).
    #[must_use]
    pub fn new(path: &Path) -> Self {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let path = crate::scene::preset::lexical_normal(&path);
        let mut library = lock(&LIBRARY);
        if let Some(&i) = library.by_path.get(&path) {
            return Self(i);
        }
        let i = library.entries.len() as u32;
        library.entries.push(Arc::new(Entry {
            path: path.clone(),
            state: Mutex::default(),
            done: Condvar::new(),
        }));
        library.by_path.insert(path, i);
        Self(i)
    }

    fn entry(self) -> Arc<Entry> {
        Arc::clone(&lock(&LIBRARY).entries[self.0 as usize])
    }

    /// The file's absolute path.
    #[must_use]
    pub fn path(self) -> PathBuf {
        self.entry().path.clone()
    }

    /// Its file name, for lists.
    #[must_use]
    pub fn name(self) -> String {
        let path = self.path();
        path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    }

    /// Its mesh: loaded here (or waited for) unless this thread never waits; None while it
    /// loads there, or where it failed.
    #[must_use]
    pub fn mesh(self) -> Option<Arc<ModelMesh>> {
        match self.status() {
            Status::Ready(mesh) => Some(mesh),
            Status::Loading | Status::Failed(_) => None,
        }
    }

    /// Where its load stands, starting or finishing it as [`ModelFile::mesh`] does.
    #[must_use]
    pub fn status(self) -> Status {
        let entry = self.entry();
        let no_wait = NO_WAIT.with(Cell::get);
        let mut state = lock(&entry.state);
        loop {
            let fresh = state.current.is_some() && !state.stale;
            if fresh || (no_wait && state.loading) {
                break;
            }
            if state.loading {
                state = entry
                    .done
                    .wait(state)
                    .unwrap_or_else(PoisonError::into_inner);
                continue;
            }
            state.loading = true;
            state.stale = false;
            drop(state);
            if no_wait {
                let entry = Arc::clone(&entry);
                std::thread::spawn(move || {
                    finish_load(&entry, true);
                    if let Some(wake) = &*lock(&WAKER) {
                        wake();
                    }
                });
            } else {
                finish_load(&entry, false);
            }
            state = lock(&entry.state);
        }
        match &state.current {
            Some(Ok(mesh)) => Status::Ready(Arc::clone(mesh)),
            Some(Err(e)) => Status::Failed(Arc::clone(e)),
            None => Status::Loading,
        }
    }

    /// The file changed: the next [`ModelFile::mesh`] reads it again (until then, and while
    /// it loads in the background, the last mesh stays).
    pub fn reload(self) {
        lock(&self.entry().state).stale = true;
    }
}

/// Loads the entry's file; `for_picking`: its ray-test hierarchy too (a background load for
/// the editor, whose clicks and placing would otherwise build it on the window's thread).
fn finish_load(entry: &Entry, for_picking: bool) {
    let loaded = load(&entry.path).map(Arc::new).map_err(Arc::new);
    if for_picking {
        match &loaded {
            Ok(mesh) => {
                let _ = mesh.bvh();
            }
            Err(e) => lock(&FAILURES).push(format!("{e}; the object shows as missing")),
        }
    }
    let mut state = lock(&entry.state);
    state.current = Some(loaded);
    state.loading = false;
    LOADS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    entry.done.notify_all();
}

/// The background loads that failed since last asked, each a message naming the file.
#[must_use]
pub fn take_failures() -> Vec<String> {
    std::mem::take(&mut *lock(&FAILURES))
}

/// How many model loads have ended in this process: a frame drawn at another count may show
/// a model differently (or not at all) from one drawn now.
#[must_use]
pub fn loads_ended() -> u64 {
    LOADS.load(std::sync::atomic::Ordering::SeqCst)
}

/// Reads and loads the model file at `path`.
pub fn load(path: &Path) -> Result<ModelMesh, ModelError> {
    parse(&read_model_file(path)?, path)
}

/// The path naming image `index` inside the glTF or GLB file at `model`:
/// `model.glb#image2` (what a material's map names for a texture a model file holds).
#[must_use]
pub fn embedded_image_path(model: &Path, index: usize) -> PathBuf {
    let mut name = model.file_name().unwrap_or_default().to_owned();
    name.push(format!("#image{index}"));
    model.with_file_name(name)
}

/// The glTF or GLB file and the image index `path` names, where it names an image inside
/// one (see [`embedded_image_path`]) and no file of that name is there.
#[must_use]
pub fn embedded_image(path: &Path) -> Option<(PathBuf, usize)> {
    if path.exists() {
        return None;
    }
    let name = path.file_name()?.to_str()?;
    let (model, index) = name.rsplit_once("#image")?;
    if index.is_empty() || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let model = path.with_file_name(model);
    let ext = model.extension()?.to_string_lossy().to_lowercase();
    matches!(ext.as_str(), "gltf" | "glb").then_some((model, index.parse().ok()?))
}

/// The encoded bytes (PNG or JPEG) of image `index` inside the glTF or GLB file `model`.
pub fn embedded_image_bytes(model: &Path, index: usize) -> Result<Vec<u8>, ModelError> {
    let bytes = read_model_file(model)?;
    load::gltf_image(&bytes, model, index).map_err(|message| ModelError::Invalid {
        path: model.to_owned(),
        message,
    })
}

/// The bytes of the model file at `path`, within [`MAX_MODEL_BYTES`].
fn read_model_file(path: &Path) -> Result<Vec<u8>, ModelError> {
    let size = std::fs::metadata(path)
        .map_err(|source| ModelError::Read {
            path: path.to_owned(),
            source,
        })?
        .len();
    if size > MAX_MODEL_BYTES {
        return Err(ModelError::Invalid {
            path: path.to_owned(),
            message: format!(
                "the file is {} MiB, more than the {} MiB a model may be",
                size >> 20,
                MAX_MODEL_BYTES >> 20
            ),
        });
    }
    std::fs::read(path).map_err(|source| ModelError::Read {
        path: path.to_owned(),
        source,
    })
}

/// A new object showing the model in `file`, standing where the centre of `view` meets
/// `scene` (on a surface facing up; beside one facing elsewhere; 3 units ahead where nothing
/// is there), its size half the view's height there.
#[must_use]
pub fn standing_object(file: ModelFile, scene: &Scene, view: &Camera) -> Object {
    const AHEAD: f64 = 3.0;
    let b = view.basis_f64();
    let hit = crate::raycast::first_container_surface(scene, b.eye, b.front);
    let t = hit.map_or(AHEAD, |(t, _)| t);
    let tan_half = (f64::from(view.fov_deg).to_radians() / 2.0).tan();
    let size = (t * tan_half).clamp(0.01, 1.0e4);
    let at = b.eye + b.front * t;
    let away = match hit {
        Some((_, n)) if n.y > 0.5 => glam::DVec3::Y,
        Some((_, n)) => n,
        None => glam::DVec3::ZERO,
    };
    Object {
        shape: Shape::Model { file },
        position: (at + away * size * 0.5).as_vec3().to_array(),
        rotation_axis: [0.0, 1.0, 0.0],
        rotation_deg: 0.0,
        scale: [size as f32; 3],
        material: String::new(),
    }
}

/// Gives object `object` of `scene` a material of the images its model's file names
/// (`maps`), named after the file (a material of that name already there is replaced, so
/// doing it again changes nothing). Returns whether it did (not where the scene's materials
/// are full).
pub fn use_its_maps(scene: &mut Scene, object: usize, file: ModelFile, maps: &ModelMaps) -> bool {
    let name = file
        .path()
        .file_stem()
        .map_or_else(|| "model".to_owned(), |s| s.to_string_lossy().into_owned());
    // Where the file names no image, its colour; where neither, plain: a white diffuse, a
    // mid-grey specular.
    let mut material = Material {
        name: name.clone(),
        diffuse_map: Map::Flat(maps.diffuse_colour.unwrap_or([0.8; 3])),
        specular_map: Map::Flat(maps.specular_colour.unwrap_or([0.5; 3])),
        ..Material::default()
    };
    for (slot, path) in [
        (MapSlot::Diffuse, &maps.diffuse),
        (MapSlot::Specular, &maps.specular),
        (MapSlot::Normal, &maps.normal),
    ] {
        if let Some(p) = path {
            *slot.get_mut(&mut material) = Map::File(p.clone());
        }
    }
    if let Some(existing) = scene.materials.iter_mut().find(|m| m.name == name) {
        *existing = material;
    } else if scene.materials.len() < crate::scene::MAX_MATERIALS {
        scene.materials.push(material);
    } else {
        return false;
    }
    if let Some(o) = scene.objects.get_mut(object) {
        o.material = name;
    }
    true
}

/// Whether `path` names a model file this build reads (by its extension).
#[must_use]
pub fn is_model_path(path: &Path) -> bool {
    path.extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .is_some_and(|e| matches!(e.as_str(), "obj" | "gltf" | "glb"))
}

impl serde::Serialize for ModelFile {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let path = self.path();
        let written = BASE.with(|b| {
            b.borrow().as_deref().map_or_else(
                || path.clone(),
                |dir| crate::scene::preset::relative_path(&path, dir),
            )
        });
        s.serialize_str(&written.to_string_lossy())
    }
}

impl<'de> serde::Deserialize<'de> for ModelFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        if text.is_empty() {
            return Err(serde::de::Error::custom("a model's file path is empty"));
        }
        let path = BASE.with(|b| {
            crate::scene::preset::resolve_map_path(Path::new(&text), b.borrow().as_deref())
        });
        Ok(Self::new(&path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_files_own_colours_are_its_material_where_it_names_no_image() {
        let dir = std::env::temp_dir().join(format!("lightlab-colours-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a folder");
        // An OBJ whose .mtl gives a diffuse image and a specular colour.
        std::fs::write(
            dir.join("m.mtl"),
            "newmtl red\nKd 0.8 0.1 0.05\nKs 0.2 0.3 0.4\nmap_Kd wood.png\n",
        )
        .expect("written");
        let obj = dir.join("cube.obj");
        std::fs::write(
            &obj,
            format!("mtllib m.mtl\nusemtl red\n{}", load::tests::CUBE_OBJ),
        )
        .expect("written");
        let maps = load(&obj).expect("loads").maps;
        assert_eq!(maps.diffuse, Some(dir.join("wood.png")));
        assert_eq!(maps.diffuse_colour, Some([0.8, 0.1, 0.05]));
        assert_eq!(maps.specular_colour, Some([0.2, 0.3, 0.4]));
        let mut scene = Scene::classic();
        scene.objects.push(Object::default());
        let file = ModelFile::new(&obj);
        assert!(use_its_maps(&mut scene, 10, file, &maps));
        let material = scene
            .materials
            .iter()
            .find(|m| m.name == "cube")
            .expect("its material");
        assert_eq!(material.diffuse_map, Map::File(dir.join("wood.png")));
        assert_eq!(material.specular_map, Map::Flat([0.2, 0.3, 0.4]));
        // A glTF material's base colour factor, no texture: a flat diffuse of it.
        let mut json: serde_json::Value =
            serde_json::from_str(&samples::torus_gltf_text(8, 4)).expect("json");
        json["materials"] = serde_json::json!([{"pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.5, 0.9, 1.0]}}]);
        json["meshes"][0]["primitives"][0]["material"] = 0.into();
        let gltf = dir.join("blue.gltf");
        let maps = parse(json.to_string().as_bytes(), &gltf)
            .expect("loads")
            .maps;
        assert_eq!(maps.diffuse, None);
        assert_eq!(maps.diffuse_colour, Some([0.1, 0.5, 0.9]));
        assert!(maps.any());
        assert!(use_its_maps(&mut scene, 10, ModelFile::new(&gltf), &maps));
        let material = scene
            .materials
            .iter()
            .find(|m| m.name == "blue")
            .expect("its material");
        assert_eq!(material.diffuse_map, Map::Flat([0.1, 0.5, 0.9]));
        assert_eq!(material.specular_map, Map::Flat([0.5; 3]));
        // Without a material of its own, the file names nothing.
        let plain = parse(samples::torus_gltf_text(8, 4).as_bytes(), &gltf).expect("loads");
        assert!(!plain.maps.any());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_image_inside_a_glb_is_its_material_and_loads_as_a_map() {
        let dir = std::env::temp_dir().join(format!("lightlab-embedded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a folder");
        let mut png = Vec::new();
        image::RgbaImage::from_pixel(4, 2, image::Rgba([200, 40, 10, 255]))
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .expect("a png");
        let glb = dir.join("painted.glb");
        std::fs::write(
            &glb,
            samples::torus_glb_with_image(12, 6, &png, "image/png"),
        )
        .expect("written");
        let mesh = load(&glb).expect("loads");
        let inside = dir.join("painted.glb#image0");
        assert_eq!(mesh.maps.diffuse.as_deref(), Some(inside.as_path()));
        assert_eq!(embedded_image(&inside), Some((glb.clone(), 0)));
        // What every renderer and the reference read, and what `check` opens.
        let image = crate::texels::load_map(&Map::File(inside.clone()), None)
            .expect("decodes")
            .expect("an image");
        assert_eq!(image.dimensions(), (4, 2));
        assert_eq!(image.get_pixel(3, 1).0, [200, 40, 10, 255]);
        assert_eq!(crate::texels::probe(&inside).expect("a header"), (4, 2));
        // Relative to a preset beside it, as a preset writes it.
        let relative = crate::scene::preset::relative_path(&inside, &dir);
        assert_eq!(relative, Path::new("painted.glb#image0"));
        // An image it does not hold, or a file that is not a model, says so.
        let e = crate::texels::load_map(&Map::File(dir.join("painted.glb#image3")), None)
            .expect_err("no image 3");
        assert!(e.to_string().contains("painted.glb#image3"), "{e}");
        assert!(e.to_string().contains("no image 3 (it has 1)"), "{e}");
        assert_eq!(embedded_image(Path::new("/a/photo.png#image0")), None);
        assert_eq!(embedded_image(Path::new("/a/painted.glb#image")), None);
        assert_eq!(embedded_image(Path::new("/a/painted.glb#imagex")), None);
        // A GLB cut short: its image reaches past the buffer.
        let whole = samples::torus_glb_with_image(12, 6, &png, "image/png");
        let cut = dir.join("cut.glb");
        std::fs::write(&cut, &whole[..whole.len() - 8]).expect("written");
        let e = crate::texels::probe(&dir.join("cut.glb#image0")).expect_err("cut short");
        assert!(e.to_string().contains("cut.glb#image0"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn equal_paths_are_one_handle_and_a_preset_writes_them_relative() {
        let a = ModelFile::new(Path::new("/tmp/lightlab-models/./a/../chair.obj"));
        let b = ModelFile::new(Path::new("/tmp/lightlab-models/chair.obj"));
        assert_eq!(a, b);
        assert_eq!(a.name(), "chair.obj");
        let text = with_base_dir(Some(Path::new("/tmp/lightlab-models/presets")), || {
            ron::to_string(&a).expect("a path")
        });
        assert_eq!(text, "\"../chair.obj\"");
        let back: ModelFile =
            with_base_dir(Some(Path::new("/tmp/lightlab-models/presets")), || {
                ron::from_str(&text).expect("a path")
            });
        assert_eq!(back, a);
    }

    #[test]
    fn a_missing_file_fails_with_its_name_and_a_waiting_thread_gets_the_answer() {
        let missing = ModelFile::new(Path::new("/nonexistent/lightlab/statue.glb"));
        let Status::Failed(e) = missing.status() else {
            panic!("a missing file loads");
        };
        assert!(
            e.to_string().contains("/nonexistent/lightlab/statue.glb"),
            "{e}"
        );
        // A thread that never waits gets the same, once it is there.
        std::thread::spawn(move || {
            never_wait_on_this_thread();
            assert!(matches!(missing.status(), Status::Failed(_)));
        })
        .join()
        .expect("the thread");
    }
}
