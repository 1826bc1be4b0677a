//! Saving a file so that a failure never damages what was there before.
//!
//! Every save in lightlab (presets, screenshots, the recovery file) goes through
//! [`write_atomic`]: the bytes go to a temporary file in the same folder, are flushed to disk,
//! and only then renamed over the target. A crash, a full disk or a refused write leaves the
//! old file byte-identical; the temporary file is removed on failure.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `bytes` to `path` atomically (write to a sibling temporary file, sync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Like [`write_atomic`], with the content produced by `fill` into a buffered writer.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    if path.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "the path is a folder, not a file",
        ));
    }
    let tmp = temporary_sibling(path)?;
    let result = (|| {
        let file = File::create_new(&tmp)?;
        let mut writer = io::BufWriter::new(file);
        fill(&mut writer)?;
        let file = writer
            .into_inner()
            .map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        // The temporary file is ours alone; failing to remove it changes nothing the user has.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Encodes `image` as PNG and writes it atomically.
pub fn save_png(path: &Path, image: &image::RgbaImage) -> io::Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(&mut io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(io::Error::other)?;
    write_atomic(path, &bytes)
}

/// A fresh name beside `path`: `.name.tmp-<pid>-<n>`.
fn temporary_sibling(path: &Path) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path has no file name"))?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp_name = format!(".{}.tmp-{}-{n}", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp_name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("lightlab-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("scratch dir");
        dir
    }

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let path = dir.join("a.txt");
        write_atomic(&path, b"one").expect("first save");
        write_atomic(&path, b"two").expect("second save");
        assert_eq!(fs::read(&path).expect("read"), b"two");
        assert_eq!(fs::read_dir(&dir).expect("list").count(), 1);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_failing_writer_keeps_the_old_file() {
        let dir = scratch("fail");
        let path = dir.join("a.txt");
        write_atomic(&path, b"precious").expect("first save");
        let err = write_atomic_with(&path, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("injected: disk full"))
        })
        .expect_err("the injected error must surface");
        assert!(err.to_string().contains("disk full"));
        assert_eq!(fs::read(&path).expect("read"), b"precious");
        assert_eq!(fs::read_dir(&dir).expect("list").count(), 1);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_folder_is_not_overwritten() {
        let dir = scratch("dir");
        let err = write_atomic(&dir, b"x").expect_err("a folder is refused");
        assert_eq!(err.kind(), io::ErrorKind::IsADirectory);
        assert!(dir.is_dir());
        let _ = fs::remove_dir_all(&dir);
    }
}
