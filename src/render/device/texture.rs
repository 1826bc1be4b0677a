//! GPU textures of the material maps, cached by source.
//!
//! A map's image is decoded and mipmapped on the CPU ([`crate::texels`], the same chain the
//! reference samples), uploaded once per (source, sRGB) pair and kept. A map that cannot be
//! loaded becomes a visible magenta checker and a message naming the file; an image larger
//! than the adapter allows is scaled down with a notice. Nothing here fails the frame.
//! [`TextureCache::get_or_queue`] loads an image file on a worker instead ([`super::texture_loads`]).

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use image::RgbaImage;

use super::texture_loads::{Job, Loads};
pub use super::texture_upload::{GpuTexture, TextureShape};
use super::texture_upload::{
    Loaded, Source, fit, fitted_size, load_texture, placeholder_image, upload,
};
use crate::scene::Map;
use crate::scene::preset::resolve_map_path;
use crate::texels::{TextureError, load_map};
use eframe::egui_wgpu::wgpu;

/// The uploaded textures and what went wrong loading any of them.
#[derive(Default)]
pub struct TextureCache {
    entries: HashMap<(Source, bool), Arc<GpuTexture>>,
    /// Each loaded image's small picture (a level of its chain), for the editor.
    thumbnails: HashMap<Source, Arc<RgbaImage>>,
    problems: Vec<String>,
    /// Counts the times image files were (to be) read again, so what shows them (the
    /// editor's thumbnails) knows when to read them again too.
    generation: u64,
    loads: Loads,
    /// Image files read where they were asked for (not on the worker).
    files_read_here: u64,
}

impl std::fmt::Debug for TextureCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TextureCache")
            .field("entries", &self.entries.len())
            .field("loading", &self.loads.pending.len())
            .field("generation", &self.generation)
            .finish_non_exhaustive()
    }
}

/// A map's small picture, or where its load stands.
#[derive(Clone, Debug)]
pub enum Thumbnail {
    /// Its image loads on the worker.
    Loading,
    /// The first level of its chain within 64 texels on a side.
    Ready(Arc<RgbaImage>),
    /// It failed to load (its texture is the magenta placeholder).
    Missing,
}

/// Whether two paths name one file (also when one of them no longer exists).
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    if a == b {
        return true;
    }
    let canon = |p: &Path| {
        p.canonicalize()
            .or_else(|_| std::path::absolute(p))
            .unwrap_or_else(|_| p.to_owned())
    };
    canon(a) == canon(b)
}

/// Where `map`'s texels come from.
fn source_of(map: &Map, asset_dir: Option<&Path>) -> Source {
    match map {
        Map::Builtin(b) => Source::Builtin(*b),
        Map::File(p) => Source::File(resolve_map_path(p, asset_dir)),
        Map::Flat(_) => Source::White,
    }
}

impl TextureCache {
    /// The texture of `map` (which must not be flat), loading it on first use (here, also
    /// when the worker has it queued). Relative file paths are resolved against `asset_dir`.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &Map,
        asset_dir: Option<&Path>,
        srgb: bool,
    ) -> Arc<GpuTexture> {
        self.collect(device, queue);
        let source = source_of(map, asset_dir);
        if let Some(t) = self.entries.get(&(source.clone(), srgb)) {
            return Arc::clone(t);
        }
        let plain = |image: RgbaImage, label: &str| {
            let (texture, thumbnail) = upload(device, queue, image, srgb, label);
            Ok(Loaded {
                texture,
                thumbnail,
                notice: None,
            })
        };
        let loaded = match &source {
            Source::White => plain(
                RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
                "lightlab white",
            ),
            Source::Placeholder => plain(placeholder_image(), "lightlab placeholder"),
            Source::Builtin(_) => load_texture(device, queue, map, asset_dir, srgb),
            Source::File(_) => {
                self.files_read_here += 1;
                load_texture(device, queue, map, asset_dir, srgb)
            }
        };
        let loaded = match loaded {
            Ok(loaded) => loaded,
            Err(e) => return self.failed(device, queue, (source, srgb), &e, false),
        };
        self.arrive((source, srgb), loaded, false)
    }

    /// Like [`Self::get`], except that an image file not loaded yet is loaded on the worker
    /// (see [`super::texture_loads`]): meanwhile its stand-in is returned, a flat normal for a
    /// `normal` map.
    pub fn get_or_queue(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &Map,
        asset_dir: Option<&Path>,
        (srgb, normal): (bool, bool),
    ) -> Arc<GpuTexture> {
        self.collect(device, queue);
        let source = source_of(map, asset_dir);
        let key = (source, srgb);
        if let Some(t) = self.entries.get(&key) {
            return Arc::clone(t);
        }
        if let Some(shape) = self.loads.pending.get(&key).copied() {
            return self.loads.stand_in(device, queue, shape, normal);
        }
        match self.queue_file(device, queue, key, (false, false)) {
            Some(shape) => self.loads.stand_in(device, queue, shape, normal),
            None => self.get(device, queue, map, asset_dir, srgb),
        }
    }

    /// Queues the load of an image file's texture on the worker; returns the shape its
    /// texture will have, or None when it is not a file, its header cannot be read (then
    /// loading it where it is asked for reports why, as quickly) or no worker takes it.
    fn queue_file(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        key: (Source, bool),
        (quiet, replace): (bool, bool),
    ) -> Option<TextureShape> {
        let Source::File(path) = &key.0 else {
            return None;
        };
        let (w, h) = crate::texels::probe(path).ok()?;
        let (w, h) = fitted_size(w, h, device.limits().max_texture_dimension_2d);
        let shape = TextureShape {
            srgb: key.1,
            pot: (w.is_power_of_two(), h.is_power_of_two()),
            one_level: (w, h) == (1, 1),
        };
        let job = Job {
            map: Map::File(path.clone()),
            key,
            epoch: self.loads.epoch,
            quiet,
            replace,
        };
        self.loads.queue(device, queue, job, shape).then_some(shape)
    }

    /// Takes in the loads the worker finished; returns how many ended so far.
    pub fn collect(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> u64 {
        for done in self.loads.take_done() {
            if done.replace {
                match done.result {
                    Ok(loaded) => {
                        self.arrive(done.key, loaded, false);
                        self.generation += 1;
                    }
                    Err(e) => self.problems.push(format!(
                        "{e}; the last good texture stays in use (it is read again on its next change)"
                    )),
                }
                continue;
            }
            if self.entries.contains_key(&done.key) {
                // Loaded meanwhile where it was needed at once.
                continue;
            }
            match done.result {
                Ok(loaded) => {
                    self.arrive(done.key, loaded, done.quiet);
                }
                Err(e) => {
                    let _ = self.failed(device, queue, done.key, &e, done.quiet);
                }
            }
        }
        self.loads.arrived
    }

    /// How many image files were read where they were asked for, and how many on the
    /// worker (their loads ended and taken in).
    #[must_use]
    pub const fn files_read(&self) -> (u64, u64) {
        (self.files_read_here, self.loads.arrived)
    }

    /// Whether the worker has loads queued or running.
    #[must_use]
    pub fn loading(&self) -> bool {
        !self.loads.pending.is_empty()
    }

    /// Where the editor is woken when a load on the worker ends.
    pub fn set_wake(&mut self, wake: Option<Arc<dyn Fn() + Send + Sync>>) {
        self.loads.wake = wake;
    }

    /// Keeps a loaded texture (and reports its notice unless `quiet`).
    fn arrive(&mut self, key: (Source, bool), loaded: Loaded, quiet: bool) -> Arc<GpuTexture> {
        if let Some(notice) = loaded.notice.filter(|_| !quiet) {
            self.problems.push(notice);
        }
        self.thumbnails
            .insert(key.0.clone(), Arc::new(loaded.thumbnail));
        let texture = Arc::new(loaded.texture);
        self.entries.insert(key, Arc::clone(&texture));
        texture
    }

    /// A map that failed to load: reported (unless `quiet`), and the placeholder in its place.
    fn failed(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        key: (Source, bool),
        e: &TextureError,
        quiet: bool,
    ) -> Arc<GpuTexture> {
        if !quiet {
            self.problems
                .push(format!("{e} (showing a magenta placeholder instead)"));
        }
        self.get_placeholder(device, queue, key.1, key.0)
    }

    /// The placeholder, cached under the failed source so the failure is reported once.
    fn get_placeholder(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        srgb: bool,
        failed: Source,
    ) -> Arc<GpuTexture> {
        let texture = if let Some(t) = self.entries.get(&(Source::Placeholder, srgb)) {
            Arc::clone(t)
        } else {
            let t = Arc::new(
                upload(
                    device,
                    queue,
                    placeholder_image(),
                    srgb,
                    "lightlab placeholder",
                )
                .0,
            );
            self.entries
                .insert((Source::Placeholder, srgb), Arc::clone(&t));
            t
        };
        self.entries.insert((failed, srgb), Arc::clone(&texture));
        texture
    }

    /// A white 1×1 texture for bindings a flat map leaves unused.
    pub fn white(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        srgb: bool,
    ) -> Arc<GpuTexture> {
        self.get(device, queue, &Map::Flat([1.0; 3]), None, srgb)
    }

    /// Forgets every file texture, so the next frame reads the files again (after the user
    /// picked or changed an image).
    pub fn forget_files(&mut self) {
        self.entries
            .retain(|(s, _), _| !matches!(s, Source::File(_)));
        self.thumbnails.retain(|s, _| !matches!(s, Source::File(_)));
        self.loads.restart();
        self.generation += 1;
    }

    /// Reads every file texture's file again on the worker, each texture staying until its
    /// file is in (as [`Self::reload_file_queued`] does for one); false, with nothing queued,
    /// where no worker takes them.
    pub fn reread_files_queued(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        let keys: Vec<(Source, bool)> = self
            .entries
            .keys()
            .filter(|(s, _)| matches!(s, Source::File(_)))
            .cloned()
            .collect();
        for key in keys {
            if self.queue_file(device, queue, key, (false, true)).is_none() {
                // Its header does not read now, or no worker: read where asked, as before.
                self.loads.restart();
                return false;
            }
        }
        true
    }

    /// How many times image files were read again (see [`Self::forget_files`] and
    /// [`Self::reload_file`]).
    #[must_use]
    pub const fn generation(&self) -> u64 {
        self.generation
    }

    /// Reads the image file at `path` again and replaces the textures of every map that uses
    /// it. When it cannot be read, the textures stay as they are and the error is returned.
    /// Ok(false): no map uses the file.
    pub fn reload_file(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: &Path,
    ) -> Result<bool, TextureError> {
        let keys: Vec<(Source, bool)> = self
            .entries
            .keys()
            .filter(|(s, _)| matches!(s, Source::File(p) if same_file(p, path)))
            .cloned()
            .collect();
        if keys.is_empty() {
            return Ok(false);
        }
        self.files_read_here += 1;
        let image =
            load_map(&Map::File(path.to_owned()), None)?.ok_or_else(|| TextureError::Decode {
                path: path.to_owned(),
                message: "not an image file".to_owned(),
            })?;
        let max = device.limits().max_texture_dimension_2d;
        let (image, _) = fit(image, max);
        // A load queued before would bring the file as it was.
        self.loads.restart();
        for (source, srgb) in keys {
            let label = format!("lightlab map {source:?}");
            let (texture, thumbnail) = upload(device, queue, image.clone(), srgb, &label);
            self.thumbnails.insert(source.clone(), Arc::new(thumbnail));
            self.entries.insert((source, srgb), Arc::new(texture));
        }
        self.generation += 1;
        Ok(true)
    }

    /// Like [`Self::reload_file`], on the worker: every map that uses the file keeps its
    /// texture until the new one is there (a file that fails then is reported, and the last
    /// good texture stays). Err when its header cannot be read; Ok(false): no map uses it.
    pub fn reload_file_queued(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: &Path,
    ) -> Result<bool, TextureError> {
        let uses = |(s, _): &&(Source, bool)| matches!(s, Source::File(p) if same_file(p, path));
        let mut keys: Vec<(Source, bool)> = self.entries.keys().filter(uses).cloned().collect();
        // A load under way may have read the file as it was.
        keys.extend(self.loads.pending.keys().filter(uses).cloned());
        keys.sort_by_key(|(s, srgb)| (format!("{s:?}"), *srgb));
        keys.dedup();
        if keys.is_empty() {
            return Ok(false);
        }
        crate::texels::probe(path)?;
        for key in keys {
            if self
                .queue_file(device, queue, key.clone(), (false, true))
                .is_none()
            {
                // No worker: read here.
                return self.reload_file(device, queue, path);
            }
        }
        Ok(true)
    }

    /// Whether the texture of `map` in this encoding is loaded (or stands in for a file that
    /// failed), or loading on the worker.
    #[must_use]
    pub fn has(&self, map: &Map, asset_dir: Option<&Path>, srgb: bool) -> bool {
        let key = (source_of(map, asset_dir), srgb);
        self.entries.contains_key(&key) || self.loads.pending.contains_key(&key)
    }

    /// Loads `map` in the other encoding too, so that switching the output does not decode
    /// and filter its images in the frame of the switch (about 100 ms for the container's
    /// maps here); an image file on the worker. Its failures stay unreported: they were
    /// reported for the encoding in use.
    pub fn load_quietly(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &Map,
        asset_dir: Option<&Path>,
        srgb: bool,
    ) {
        let key = (source_of(map, asset_dir), srgb);
        if self.queue_file(device, queue, key, (true, false)).is_some() {
            return;
        }
        let reported = self.problems.len();
        let _ = self.get(device, queue, map, asset_dir, srgb);
        self.problems.truncate(reported);
    }

    /// The small picture of `map`'s image (a texture map): its load queued on the worker
    /// if it has none yet (see [`Self::get_or_queue`]).
    pub fn thumbnail(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &Map,
        asset_dir: Option<&Path>,
        srgb: bool,
    ) -> Thumbnail {
        let source = source_of(map, asset_dir);
        if !self.thumbnails.contains_key(&source) {
            let _ = self.get_or_queue(device, queue, map, asset_dir, (srgb, false));
        }
        if let Some(t) = self.thumbnails.get(&source) {
            Thumbnail::Ready(Arc::clone(t))
        } else if self.loads.pending.contains_key(&(source, srgb)) {
            Thumbnail::Loading
        } else {
            Thumbnail::Missing
        }
    }

    /// Takes the messages of textures that failed to load since the last call.
    pub fn take_problems(&mut self) -> Vec<String> {
        std::mem::take(&mut self.problems)
    }
}
