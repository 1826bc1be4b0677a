//! Measuring a GPU frame against the reference: error statistics and a difference image.
//!
//! Errors are in 8-bit units (1.0 = one step of 1/255), per colour channel, against the
//! reference's *unquantised* value in the output encoding, so a perfect 8-bit frame still
//! shows up to 0.5 of rounding. Which pixels count is the caller's choice: all, interior
//! (not [`ReferenceFrame::edge`]) or edges only.

use glam::DVec3;
use image::RgbaImage;

use super::ReferenceFrame;

/// Error statistics over a set of pixels, in 8-bit units.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct ErrorStats {
    /// Pixels compared.
    pub pixels: usize,
    /// Mean absolute error over all channels.
    pub mean: f64,
    /// Root mean square error.
    pub rmse: f64,
    /// 99th percentile of the per-pixel largest channel error.
    pub p99: f64,
    /// 99.9th percentile of the per-pixel largest channel error.
    pub p999: f64,
    /// Largest error.
    pub max: f64,
}

/// Which pixels to compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// Every pixel.
    All,
    /// Pixels away from silhouettes and face boundaries.
    Interior,
    /// Only those near them.
    Edges,
}

impl Region {
    /// Whether pixel `i` of `frame` is in the region.
    #[must_use]
    pub fn contains(self, frame: &ReferenceFrame, i: usize) -> bool {
        match self {
            Self::All => true,
            Self::Interior => !frame.edge[i],
            Self::Edges => frame.edge[i],
        }
    }
}

/// The reference pixel `i` as stored (after the output pass), 0..255 unquantised.
#[must_use]
pub fn expected_8bit(frame: &ReferenceFrame, i: usize) -> DVec3 {
    frame.stored(i) * 255.0
}

/// Statistics of per-pixel channel errors given as (largest, sum, sum of squares) triples.
#[must_use]
pub fn stats_of(errors: &[[f64; 3]]) -> ErrorStats {
    if errors.is_empty() {
        return ErrorStats::default();
    }
    let mut largest: Vec<f64> = errors.iter().map(|e| e[0].max(e[1]).max(e[2])).collect();
    let n = errors.len() as f64;
    let sum: f64 = errors.iter().flatten().sum();
    let squares: f64 = errors.iter().flatten().map(|e| e * e).sum();
    // The quantiles' ranks, found by selection (each a partition of what lies above the
    // last), not by sorting every error.
    let rank = |q: f64| ((q * n).ceil() as usize).clamp(1, errors.len()) - 1;
    let (r99, r999) = (rank(0.99), rank(0.999));
    let (_, &mut p99, above) = largest.select_nth_unstable_by(r99, f64::total_cmp);
    let p999 = if r999 == r99 {
        p99
    } else {
        *above
            .select_nth_unstable_by(r999 - r99 - 1, f64::total_cmp)
            .1
    };
    let max = largest[r99..].iter().copied().fold(p99, f64::max);
    ErrorStats {
        pixels: errors.len(),
        mean: sum / (3.0 * n),
        rmse: (squares / (3.0 * n)).sqrt(),
        p99,
        p999,
        max,
    }
}

/// Per-channel absolute errors of `image` against `frame` in `region`.
#[must_use]
pub fn channel_errors(image: &RgbaImage, frame: &ReferenceFrame, region: Region) -> Vec<[f64; 3]> {
    (0..frame.ids.len())
        .filter(|&i| region.contains(frame, i))
        .map(|i| {
            let (x, y) = ((i as u32) % frame.width, (i as u32) / frame.width);
            let p = image.get_pixel(x, y);
            let e = expected_8bit(frame, i);
            [
                (f64::from(p[0]) - e.x).abs(),
                (f64::from(p[1]) - e.y).abs(),
                (f64::from(p[2]) - e.z).abs(),
            ]
        })
        .collect()
}

/// The error statistics of an 8-bit frame against the reference.
#[must_use]
pub fn compare_rgba8(image: &RgbaImage, frame: &ReferenceFrame, region: Region) -> ErrorStats {
    stats_of(&channel_errors(image, frame, region))
}

/// The error statistics of a float frame (linear, unclamped) against the reference's
/// radiance, in 8-bit units (1/255 per unit) relative to max(1, |expected|): large values are
/// compared relatively, small ones absolutely.
#[must_use]
pub fn compare_f32(pixels: &[[f32; 4]], frame: &ReferenceFrame, region: Region) -> ErrorStats {
    let errors: Vec<[f64; 3]> = (0..frame.ids.len())
        .filter(|&i| region.contains(frame, i))
        .map(|i| {
            let e = frame.radiance[i];
            let p = pixels[i];
            let err =
                |got: f32, want: f64| (f64::from(got) - want).abs() / want.abs().max(1.0) * 255.0;
            [err(p[0], e.x), err(p[1], e.y), err(p[2], e.z)]
        })
        .collect();
    stats_of(&errors)
}

/// A difference image: black where equal, brighter where the error is larger (×16), edges
/// tinted blue so masked pixels can be told apart.
#[must_use]
pub fn diff_image(image: &RgbaImage, frame: &ReferenceFrame) -> RgbaImage {
    RgbaImage::from_fn(frame.width, frame.height, |x, y| {
        let i = (y * frame.width + x) as usize;
        let p = image.get_pixel(x, y);
        let e = expected_8bit(frame, i);
        let d = |a: u8, b: f64| ((f64::from(a) - b).abs() * 16.0).min(255.0) as u8;
        let (r, g, b) = (d(p[0], e.x), d(p[1], e.y), d(p[2], e.z));
        let m = r.max(g).max(b);
        if frame.edge[i] {
            image::Rgba([m / 2, m / 2, m.max(40), 255])
        } else {
            image::Rgba([m, m, m, 255])
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_known_errors() {
        let s = stats_of(&[[0.0, 0.0, 0.0], [3.0, 0.0, 0.0]]);
        assert_eq!(s.pixels, 2);
        assert!((s.mean - 0.5).abs() < 1e-12);
        assert!((s.rmse - (9.0_f64 / 6.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.max, 3.0);
        assert_eq!(s.p99, 3.0);
        assert_eq!(stats_of(&[]), ErrorStats::default());
    }

    #[test]
    fn quantiles_are_those_of_the_sorted_errors() {
        for n in [1_usize, 2, 999, 1000, 1001, 12_345] {
            // Errors with ties (whole steps) and without, in no order.
            let errors: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let x = ((i * 7919) % 1009) as f64;
                    [x.floor() / 97.0, (x / 13.0).floor(), 0.5]
                })
                .collect();
            let mut sorted: Vec<f64> = errors.iter().map(|e| e[0].max(e[1]).max(e[2])).collect();
            sorted.sort_by(f64::total_cmp);
            let at = |q: f64| sorted[((q * n as f64).ceil() as usize).clamp(1, n) - 1];
            let s = stats_of(&errors);
            assert_eq!(
                (s.p99, s.p999, s.max),
                (at(0.99), at(0.999), sorted[n - 1]),
                "{n}"
            );
        }
    }
}
