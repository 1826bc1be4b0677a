//! Image files decoded, filtered and uploaded on a worker thread, for a renderer that never
//! waits for one (the editor's viewport): a 4096×4096 map costs most of a second, which
//! would otherwise be a frame of that second.
//!
//! Until a file's texture is there, its draws bind a *stand-in*: a few texels of a neutral
//! colour (mid grey, or a flat normal for a normal map) with the shape the file's texture
//! will have (its header read first: sRGB or not, each side a power of two or not, one level
//! or a chain), since llvmpipe compiles a shader variant per shape and the texture that
//! replaces it must not cost a compile. Each finished load is counted, so the frames drawn
//! with a stand-in are drawn again.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, mpsc};

use eframe::egui_wgpu::wgpu;
use image::RgbaImage;

use super::texture_upload::{GpuTexture, Loaded, Source, TextureShape, load_texture, upload};
use crate::scene::Map;
use crate::texels::TextureError;

/// A texture to load: its cache key, the map and folder it comes from.
pub(super) struct Job {
    pub(super) key: (Source, bool),
    pub(super) map: Map,
    pub(super) epoch: u64,
    /// Its failure goes unreported (a load of the encoding not in use).
    pub(super) quiet: bool,
    /// It reads a file that changed again: the texture it replaces stays until it is there.
    pub(super) replace: bool,
}

/// A finished load.
pub(super) struct Done {
    pub(super) key: (Source, bool),
    pub(super) epoch: u64,
    pub(super) quiet: bool,
    pub(super) replace: bool,
    pub(super) result: Result<Loaded, TextureError>,
}

/// The worker, the loads it has, and the stand-ins drawn meanwhile.
#[derive(Default)]
pub(super) struct Loads {
    jobs: Option<mpsc::Sender<Job>>,
    worker: Option<std::thread::JoinHandle<()>>,
    done: Arc<Mutex<Vec<Done>>>,
    /// The keys queued and not yet collected, with the shape their texture will have.
    pub(super) pending: HashMap<(Source, bool), TextureShape>,
    stand_ins: HashMap<(TextureShape, bool), Arc<GpuTexture>>,
    /// Called on the worker when a load ends (the editor asks for a frame).
    pub(super) wake: Option<Arc<dyn Fn() + Send + Sync>>,
    /// Bumped when the files are to be read again: loads queued before are dropped.
    pub(super) epoch: u64,
    /// Loads collected so far.
    pub(super) arrived: u64,
}

impl Drop for Loads {
    fn drop(&mut self) {
        // The load in progress ends before the device goes.
        self.jobs = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
    }
}

impl Loads {
    /// Queues a load on the worker (started on first use); false when no thread takes it.
    pub(super) fn queue(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        job: Job,
        shape: TextureShape,
    ) -> bool {
        if self.jobs.is_none() {
            let (send, receive) = mpsc::channel::<Job>();
            let done = Arc::clone(&self.done);
            let wake = self.wake.clone();
            let (device, queue) = (device.clone(), queue.clone());
            let spawned = std::thread::Builder::new()
                .name("lightlab images".into())
                .spawn(move || {
                    for job in receive {
                        let srgb = job.key.1;
                        // A decoder that panics fails this load, not the worker (whose
                        // other loads would wait for ever).
                        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                            load_texture(&device, &queue, &job.map, None, srgb)
                        }))
                        .unwrap_or_else(|_| {
                            Err(TextureError::Decode {
                                path: match &job.map {
                                    Map::File(path) => path.clone(),
                                    _ => std::path::PathBuf::new(),
                                },
                                message: "the decoder failed on it".to_owned(),
                            })
                        });
                        if let Ok(mut d) = done.lock() {
                            d.push(Done {
                                key: job.key,
                                epoch: job.epoch,
                                quiet: job.quiet,
                                replace: job.replace,
                                result,
                            });
                        }
                        if let Some(w) = &wake {
                            w();
                        }
                    }
                });
            let Ok(worker) = spawned else { return false };
            self.jobs = Some(send);
            self.worker = Some(worker);
        }
        let key = job.key.clone();
        if self.jobs.as_ref().is_some_and(|j| j.send(job).is_ok()) {
            self.pending.insert(key, shape);
            true
        } else {
            false
        }
    }

    /// The loads that ended since the last call, of this epoch (older ones dropped).
    pub(super) fn take_done(&mut self) -> Vec<Done> {
        let done = self
            .done
            .lock()
            .map(|mut d| std::mem::take(&mut *d))
            .unwrap_or_default();
        let mut current = Vec::new();
        for d in done {
            if d.epoch == self.epoch {
                self.pending.remove(&d.key);
                self.arrived += 1;
                current.push(d);
            }
        }
        current
    }

    /// Forgets every queued load: what ends of them is dropped (the files are read again).
    pub(super) fn restart(&mut self) {
        self.epoch += 1;
        self.pending.clear();
    }

    /// The stand-in of `shape`: a flat normal for a normal map, mid grey otherwise.
    pub(super) fn stand_in(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        shape: TextureShape,
        normal: bool,
    ) -> Arc<GpuTexture> {
        let make = || {
            let side = |pot: bool| {
                if shape.one_level {
                    1
                } else if pot {
                    2
                } else {
                    3
                }
            };
            let texel = if normal {
                [128, 128, 255, 255]
            } else {
                [128, 128, 128, 255]
            };
            let image =
                RgbaImage::from_pixel(side(shape.pot.0), side(shape.pot.1), image::Rgba(texel));
            let mut t = upload(device, queue, image, shape.srgb, "lightlab stand-in").0;
            // Light culling's bound: nothing a stand-in shows is culled.
            t.max_rgb = 255;
            Arc::new(t)
        };
        Arc::clone(self.stand_ins.entry((shape, normal)).or_insert_with(make))
    }
}
