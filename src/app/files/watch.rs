//! Watching the files the scene uses: the open preset, its image files, the shader.
//!
//! A `notify` watcher on each of their folders (not the files: an editor that saves by
//! writing a new file and renaming it over the old one would end a watch on the file) sends
//! events to a channel and wakes the UI. Each frame [`Watch::poll`] takes the events for the
//! files of interest and hands out each file once it has been quiet for [`DEBOUNCE`]: a save
//! is often several writes, and a half-written file must not be read. What a changed file
//! does is the app's business (`Action::FileChanged`, then [`super::live`]); a file
//! that cannot be read yet keeps the good state and is read again on its next event.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use notify::Watcher as _;

use crate::app::action::{Changed, Kind};

/// How long a file must be quiet before it is read.
pub const DEBOUNCE: Duration = Duration::from_millis(100);

/// The watcher and the events waiting for their quiet time.
pub struct Watch {
    watcher: Option<notify::RecommendedWatcher>,
    events: mpsc::Receiver<notify::Result<notify::Event>>,
    /// The files of interest, by their absolute path.
    files: HashMap<PathBuf, Kind>,
    /// The folders watched now.
    folders: HashSet<PathBuf>,
    /// Files with an event, and when their last event came.
    pending: HashMap<PathBuf, (Kind, Instant, Instant)>,
    /// Why watching does not work, if it does not.
    pub problem: Option<String>,
}

impl std::fmt::Debug for Watch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Watch")
            .field("files", &self.files)
            .field("pending", &self.pending.len())
            .finish_non_exhaustive()
    }
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_owned())
}

impl Watch {
    /// A watcher that calls `wake` after each event (the UI sleeps while idle).
    pub fn new(wake: impl Fn() + Send + 'static) -> Self {
        let (tx, events) = mpsc::channel();
        let watcher = notify::recommended_watcher(move |e| {
            let _ = tx.send(e);
            wake();
        });
        let (watcher, problem) = match watcher {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(format!("files cannot be watched: {e}"))),
        };
        Self {
            watcher,
            events,
            files: HashMap::new(),
            folders: HashSet::new(),
            pending: HashMap::new(),
            problem,
        }
    }

    /// Watches exactly these files (their folders); cheap when nothing changed.
    pub fn set_files(&mut self, files: &[(PathBuf, Kind)]) {
        let files: HashMap<PathBuf, Kind> = files.iter().map(|(p, k)| (absolute(p), *k)).collect();
        if files == self.files {
            return;
        }
        let folders: HashSet<PathBuf> = files
            .keys()
            .filter_map(|p| p.parent().map(Path::to_owned))
            .collect();
        if let Some(w) = &mut self.watcher {
            for gone in self.folders.difference(&folders) {
                let _ = w.unwatch(gone);
            }
            for new in folders.difference(&self.folders) {
                if let Err(e) = w.watch(new, notify::RecursiveMode::NonRecursive) {
                    self.problem = Some(format!("{}: cannot be watched: {e}", new.display()));
                }
            }
        }
        self.folders = folders;
        self.pending.retain(|p, _| files.contains_key(p));
        self.files = files;
    }

    /// The files watched now.
    #[must_use]
    pub fn files(&self) -> &HashMap<PathBuf, Kind> {
        &self.files
    }

    /// Takes the events that came and returns the files that have been quiet for
    /// [`DEBOUNCE`], and whether some are still waiting (then ask for a repaint).
    pub fn poll(&mut self, now: Instant) -> (Vec<Changed>, bool) {
        while let Ok(event) = self.events.try_recv() {
            let Ok(event) = event else { continue };
            if matches!(event.kind, notify::EventKind::Access(_)) {
                continue;
            }
            for path in event.paths {
                let path = absolute(&path);
                if let Some(&kind) = self.files.get(&path) {
                    let first = self.pending.get(&path).map_or(now, |p| p.1);
                    self.pending.insert(path, (kind, first, now));
                }
            }
        }
        let mut ready: Vec<Changed> = self
            .pending
            .iter()
            .filter(|(_, (_, _, last))| now.duration_since(*last) >= DEBOUNCE)
            .map(|(path, (kind, since, _))| Changed {
                path: path.clone(),
                kind: *kind,
                since: *since,
            })
            .collect();
        for c in &ready {
            self.pending.remove(&c.path);
        }
        // The shader first, then textures and models, then the preset (which may change the others).
        ready.sort_by_key(|c| match c.kind {
            Kind::Shader => 0,
            Kind::Texture | Kind::Model => 1,
            Kind::Preset => 2,
        });
        (ready, !self.pending.is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_is_handed_out_once_after_its_quiet_time() {
        let dir = std::env::temp_dir().join(format!("lightlab-watch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let file = dir.join("a.ron");
        let other = dir.join("b.ron");
        std::fs::write(&file, "1").expect("write");
        let mut w = Watch::new(|| {});
        w.set_files(&[(file.clone(), Kind::Preset)]);
        std::fs::write(&file, "2").expect("write");
        std::fs::write(&other, "2").expect("write");
        let start = Instant::now();
        let mut got = Vec::new();
        while got.is_empty() && start.elapsed() < Duration::from_secs(5) {
            std::thread::sleep(Duration::from_millis(20));
            got = w.poll(Instant::now()).0;
        }
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].path, absolute(&file));
        assert_eq!(got[0].kind, Kind::Preset);
        assert!(start.elapsed() >= DEBOUNCE);
        std::thread::sleep(DEBOUNCE * 2);
        assert!(w.poll(Instant::now()).0.is_empty(), "once");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
