//! How screenshots are exported: their size, MSAA and folder (kept with the session), and
//! the time-stamped name a default export gets. The export itself is the files layer's
//! (`files::screenshot`), the window that edits these the UI's.

use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

/// The size of an exported frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ScreenshotSize {
    /// The viewport's own size in pixels.
    #[default]
    Viewport,
    /// 1920×1080.
    FullHd,
    /// 3840×2160.
    UltraHd,
    /// The custom width and height.
    Custom,
}

/// Export settings (persisted with the session).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ScreenshotSettings {
    /// Which size.
    pub size: ScreenshotSize,
    /// Width and height for [`ScreenshotSize::Custom`].
    pub custom: (u32, u32),
    /// MSAA samples of the export.
    pub msaa: u32,
    /// Where exports go by default (None: ~/Pictures, else the current folder).
    pub folder: Option<PathBuf>,
}

impl Default for ScreenshotSettings {
    fn default() -> Self {
        Self {
            size: ScreenshotSize::Viewport,
            custom: (2560, 1440),
            msaa: 4,
            folder: None,
        }
    }
}

/// The largest side an export may have.
pub const MAX_SIDE: u32 = 16_384;

/// (year, month, day) of a count of days since 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

/// `lightlab-YYYYMMDD-HHMMSS.png` for the current UTC time.
#[must_use]
pub fn timestamped_name() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (y, m, d) = civil_from_days(secs.div_euclid(86_400));
    let t = secs.rem_euclid(86_400);
    format!(
        "lightlab-{y:04}{m:02}{d:02}-{:02}{:02}{:02}.png",
        t / 3600,
        (t / 60) % 60,
        t % 60
    )
}

impl ScreenshotSettings {
    /// The folder exports go to.
    #[must_use]
    pub fn folder(&self) -> PathBuf {
        if let Some(f) = &self.folder {
            return f.clone();
        }
        std::env::var_os("HOME")
            .map(|h| PathBuf::from(h).join("Pictures"))
            .filter(|p| p.is_dir())
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("."))
    }

    /// A fresh default file path.
    #[must_use]
    pub fn default_path(&self) -> PathBuf {
        self.folder().join(timestamped_name())
    }

    /// The pixel size for a viewport of `viewport` pixels.
    #[must_use]
    pub fn pixels(&self, viewport: Option<(u32, u32)>) -> (u32, u32) {
        let (w, h) = match self.size {
            ScreenshotSize::Viewport => viewport.unwrap_or((1280, 720)),
            ScreenshotSize::FullHd => (1920, 1080),
            ScreenshotSize::UltraHd => (3840, 2160),
            ScreenshotSize::Custom => self.custom,
        };
        (w.clamp(1, MAX_SIDE), h.clamp(1, MAX_SIDE))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(20_436), (2025, 12, 14));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
    }

    #[test]
    fn sizes() {
        let mut s = ScreenshotSettings::default();
        assert_eq!(s.pixels(Some((800, 600))), (800, 600));
        s.size = ScreenshotSize::UltraHd;
        assert_eq!(s.pixels(None), (3840, 2160));
        s.size = ScreenshotSize::Custom;
        s.custom = (0, 99_999);
        assert_eq!(s.pixels(None), (1, MAX_SIDE));
    }
}
