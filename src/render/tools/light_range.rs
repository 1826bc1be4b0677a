//! The light's range in a scene-linear frame: a histogram of luminance in stops from middle
//! grey, the share of pixels a channel of which exceeds 1 after the exposure (what Clamp
//! clips), and the log-average luminance Meter exposes for.
//!
//! The viewport reads its float frame back when the user shows the range (View → Light
//! range) and measures it here; the Rendering section draws the histogram.

use crate::tone::{LUMINANCE, MIDDLE_GREY};

/// The stops from middle grey the histogram spans, low to high; values beyond fall in the
/// end bins.
pub const RANGE: (f64, f64) = (-12.0, 8.0);
/// Bins per stop.
pub const BINS_PER_STOP: usize = 2;
/// The histogram's bins.
pub const BINS: usize = ((RANGE.1 - RANGE.0) as usize) * BINS_PER_STOP;
/// The smallest luminance the log-average takes (black pixels would make it 0).
pub const LOG_AVERAGE_FLOOR: f64 = 1.0e-4;

/// A viewport's measuring: whether it measures each new frame, and the last figures.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measuring {
    /// Measure each new frame (View → Light range).
    pub on: bool,
    /// The last measured frame's light.
    pub stats: Option<LightStats>,
}

/// What a frame's light spans.
#[derive(Clone, Debug, PartialEq)]
pub struct LightStats {
    /// Pixels per bin of stops from middle grey, after the exposure ([`RANGE`]).
    pub bins: Vec<u32>,
    /// The share of pixels with a channel above 1 after the exposure (0 to 1).
    pub clipped: f64,
    /// exp(mean(ln(max(L, floor)))) of the luminance before the exposure.
    pub log_average: f64,
    /// Pixels measured.
    pub pixels: usize,
    /// The exposure (2^EV) the frame had.
    pub scale: f64,
}

impl LightStats {
    /// Measures RGBA pixels of a float frame drawn at exposure factor `scale` (2^EV).
    #[must_use]
    pub fn measure(pixels: &[[f32; 4]], scale: f64) -> Self {
        let mut bins = vec![0u32; BINS];
        let mut clipped = 0usize;
        let mut log_sum = 0.0;
        for p in pixels {
            let c = glam::DVec3::new(p[0].into(), p[1].into(), p[2].into());
            let l = c.dot(LUMINANCE);
            log_sum += l.max(LOG_AVERAGE_FLOOR).ln();
            let exposed = c * scale;
            clipped += usize::from(exposed.max_element() > 1.0);
            bins[bin_of(l * scale)] += 1;
        }
        let n = pixels.len().max(1) as f64;
        Self {
            bins,
            clipped: clipped as f64 / n,
            log_average: (log_sum / n).exp(),
            pixels: pixels.len(),
            scale,
        }
    }

    /// The exposure that maps the log-average luminance to middle grey, within the limits
    /// and to a tenth of a stop.
    #[must_use]
    pub fn meter_ev(&self) -> f32 {
        let ev = (MIDDLE_GREY / self.log_average.max(LOG_AVERAGE_FLOOR)).log2();
        let limit = &crate::scene::EXPOSURE_EV;
        ((ev * 10.0).round() / 10.0).clamp(f64::from(limit.clamp.0), f64::from(limit.clamp.1))
            as f32
    }
}

/// The bin of exposed luminance `l`.
#[must_use]
pub fn bin_of(l: f64) -> usize {
    let stops = (l.max(1.0e-30) / MIDDLE_GREY).log2();
    let k = ((stops - RANGE.0) * BINS_PER_STOP as f64).floor();
    k.clamp(0.0, (BINS - 1) as f64) as usize
}

/// The stops from middle grey at the lower edge of bin `k`.
#[must_use]
pub fn bin_stops(k: usize) -> f64 {
    RANGE.0 + k as f64 / BINS_PER_STOP as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn middle_grey_meters_to_zero_and_a_dim_frame_up() {
        let grey = vec![[0.18f32, 0.18, 0.18, 1.0]; 100];
        let s = LightStats::measure(&grey, 1.0);
        assert!((s.log_average - 0.18).abs() < 1e-6);
        assert_eq!(s.meter_ev(), 0.0);
        assert_eq!(s.clipped, 0.0);
        assert_eq!(s.bins[bin_of(0.18)], 100);
        assert_eq!(bin_stops(bin_of(0.18)), 0.0);
        // Two stops darker: Meter says +2.
        let dim = vec![[0.045f32, 0.045, 0.045, 1.0]; 10];
        assert_eq!(LightStats::measure(&dim, 1.0).meter_ev(), 2.0);
    }

    #[test]
    fn clipping_counts_a_channel_above_one_after_the_exposure() {
        let px = [[0.6f32, 0.1, 0.1, 1.0], [0.3, 0.3, 0.3, 1.0]];
        assert_eq!(LightStats::measure(&px, 1.0).clipped, 0.0);
        assert_eq!(LightStats::measure(&px, 2.0).clipped, 0.5);
        // The log-average is the light's own: the exposure does not change it.
        let a = LightStats::measure(&px, 1.0).log_average;
        assert!((LightStats::measure(&px, 4.0).log_average - a).abs() < 1e-12);
    }

    #[test]
    fn black_and_blinding_fall_in_the_end_bins() {
        assert_eq!(bin_of(0.0), 0);
        assert_eq!(bin_of(1e9), BINS - 1);
        let black = vec![[0.0f32; 4]; 4];
        let s = LightStats::measure(&black, 1.0);
        assert!(s.log_average.is_finite() && s.meter_ev() == 10.0);
    }
}
