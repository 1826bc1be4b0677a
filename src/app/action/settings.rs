//! How screenshots are exported: their size, MSAA and folder (kept with the session), and
//! the time-stamped name a default export gets. The export itself is the files layer's
//! (`files::screenshot`), the window that edits these the UI's.

use std::path::{Path, PathBuf};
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
    /// What the default file is; a chosen path's extension decides for itself.
    pub format: PictureFormat,
}

/// What a screenshot file holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PictureFormat {
    /// The picture after the view transform, 8 bits per channel.
    #[default]
    Png8,
    /// The same, 16 bits per channel.
    Png16,
    /// The scene-linear frame, half float.
    ExrHalf,
    /// The scene-linear frame, 32-bit float.
    ExrFloat,
}

impl PictureFormat {
    /// Every format, for the picker.
    pub const ALL: [Self; 4] = [Self::Png8, Self::Png16, Self::ExrHalf, Self::ExrFloat];

    /// A label for the picker.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Png8 => "PNG, 8-bit (as shown)",
            Self::Png16 => "PNG, 16-bit (as shown)",
            Self::ExrHalf => "OpenEXR, half (scene-linear)",
            Self::ExrFloat => "OpenEXR, float (scene-linear)",
        }
    }

    /// The file extension.
    #[must_use]
    pub const fn extension(self) -> &'static str {
        match self {
            Self::Png8 | Self::Png16 => "png",
            Self::ExrHalf | Self::ExrFloat => "exr",
        }
    }

    /// What a file at `path` holds: its extension picks PNG or OpenEXR, this format the
    /// depth or precision; for any other extension, why not.
    pub fn kind_for(self, path: &Path) -> Result<crate::export::PictureKind, String> {
        let depth = if self == Self::Png16 { 16 } else { 8 };
        let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
        let exr = ext.as_deref() == Some("exr");
        let depth = if exr { 8 } else { depth };
        crate::export::PictureKind::for_path(path, depth, exr && self == Self::ExrFloat)
    }
}

impl Default for ScreenshotSettings {
    fn default() -> Self {
        Self {
            size: ScreenshotSize::Viewport,
            custom: (2560, 1440),
            msaa: 4,
            folder: None,
            format: PictureFormat::Png8,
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

    /// A fresh default file path, with the format's extension.
    #[must_use]
    pub fn default_path(&self) -> PathBuf {
        self.folder()
            .join(timestamped_name())
            .with_extension(self.format.extension())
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
    fn the_extension_picks_the_file_and_the_format_its_depth() {
        use crate::export::PictureKind;
        use crate::exr::Precision;
        let kind = |f: PictureFormat, p: &str| f.kind_for(Path::new(p));
        assert_eq!(kind(PictureFormat::Png16, "a.png"), Ok(PictureKind::Png16));
        assert_eq!(
            kind(PictureFormat::ExrFloat, "a.png"),
            Ok(PictureKind::Png8)
        );
        assert_eq!(
            kind(PictureFormat::Png16, "a.exr"),
            Ok(PictureKind::Exr(Precision::Half))
        );
        assert_eq!(
            kind(PictureFormat::ExrFloat, "a.EXR"),
            Ok(PictureKind::Exr(Precision::Float))
        );
        assert!(kind(PictureFormat::Png8, "a.tif").is_err_and(|e| e.contains("*.exr")));
        let s = ScreenshotSettings {
            format: PictureFormat::ExrHalf,
            ..ScreenshotSettings::default()
        };
        assert!(s.default_path().to_string_lossy().ends_with(".exr"));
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
