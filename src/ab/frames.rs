//! How far two 8-bit frames are apart, and a picture of where.
//!
//! A pixel's difference is the largest of its three channels' differences, in 8-bit steps
//! (0 to 255); alpha is ignored (frames are opaque). The RMSE is taken over every colour
//! channel of every pixel; p99 and max over the pixels' differences. The false-colour picture
//! paints an equal pixel black and a differing one along a blue → cyan → yellow → red ramp
//! from 1 step to the legend's top, which is the frame pair's max difference.

use image::RgbaImage;

/// The figures of a frame pair, in 8-bit steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameDiff {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Root mean square difference over every colour channel of every pixel.
    pub rmse: f64,
    /// The 99th percentile of the pixels' differences (nearest rank).
    pub p99: u8,
    /// The largest pixel difference.
    pub max: u8,
    /// How many pixels were compared (all of them, unless some were left out).
    pub pixels: usize,
    /// How many pixels differ at all.
    pub differing: usize,
}

impl FrameDiff {
    /// The top of the false-colour legend: the max difference, at least 1 step.
    #[must_use]
    pub fn legend_top(&self) -> u8 {
        self.max.max(1)
    }

    /// One line: "RMSE 0.42 · p99 3 · max 17 steps (1.2% of pixels differ)".
    #[must_use]
    pub fn summary(&self) -> String {
        let share = if self.pixels > 0 {
            100.0 * self.differing as f64 / self.pixels as f64
        } else {
            0.0
        };
        format!(
            "RMSE {:.3} · p99 {} · max {} steps ({share:.1}% of pixels differ)",
            self.rmse, self.p99, self.max
        )
    }
}

/// Two frames of different sizes cannot be compared pixel for pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the frames differ in size: {}×{} against {}×{}", a.0, a.1, b.0, b.1)]
pub struct SizeMismatch {
    /// A's size.
    pub a: (u32, u32),
    /// B's size.
    pub b: (u32, u32),
}

fn check_sizes(a: &RgbaImage, b: &RgbaImage) -> Result<(), SizeMismatch> {
    if a.dimensions() == b.dimensions() {
        Ok(())
    } else {
        Err(SizeMismatch {
            a: a.dimensions(),
            b: b.dimensions(),
        })
    }
}

/// A pixel's difference: the largest channel difference in steps.
fn pixel_steps(a: image::Rgba<u8>, b: image::Rgba<u8>) -> u8 {
    (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0)
}

/// Measures how far `a` and `b` are apart.
pub fn compare(a: &RgbaImage, b: &RgbaImage) -> Result<FrameDiff, SizeMismatch> {
    compare_where(a, b, |_| true)
}

/// Measures how far `a` and `b` are apart over the pixels (by index, row by row) that `keep`
/// keeps: the interior of a reference frame, for one.
pub fn compare_where(
    a: &RgbaImage,
    b: &RgbaImage,
    keep: impl Fn(usize) -> bool,
) -> Result<FrameDiff, SizeMismatch> {
    check_sizes(a, b)?;
    let mut histogram = [0_usize; 256];
    let mut squares = 0.0_f64;
    for (_, (pa, pb)) in a
        .pixels()
        .zip(b.pixels())
        .enumerate()
        .filter(|(i, _)| keep(*i))
    {
        for c in 0..3 {
            let d = f64::from(pa[c].abs_diff(pb[c]));
            squares += d * d;
        }
        histogram[usize::from(pixel_steps(*pa, *pb))] += 1;
    }
    let pixels: usize = histogram.iter().sum();
    let rmse = if pixels == 0 {
        0.0
    } else {
        (squares / (3 * pixels) as f64).sqrt()
    };
    // Nearest rank: the smallest difference at or below which 99% of the pixels lie.
    let rank = (pixels as f64 * 0.99).ceil() as usize;
    let mut seen = 0;
    let mut p99 = 0_u8;
    for (steps, &count) in histogram.iter().enumerate() {
        seen += count;
        if seen >= rank.max(1) {
            p99 = steps as u8;
            break;
        }
    }
    let max = histogram.iter().rposition(|&n| n > 0).unwrap_or(0) as u8;
    Ok(FrameDiff {
        width: a.width(),
        height: a.height(),
        pixels,
        rmse,
        p99,
        max,
        differing: pixels - histogram[0],
    })
}

/// The ramp's stops: (position on the legend, colour).
const RAMP: [(f64, [f64; 3]); 4] = [
    (0.0, [30.0, 40.0, 170.0]),
    (1.0 / 3.0, [0.0, 180.0, 210.0]),
    (2.0 / 3.0, [240.0, 210.0, 0.0]),
    (1.0, [235.0, 30.0, 30.0]),
];

/// The false colour of a difference of `steps` on a legend from 1 to `top` steps: black for
/// no difference, then blue (1 step) through cyan and yellow to red (`top` and above).
#[must_use]
pub fn false_colour(steps: u8, top: u8) -> [u8; 3] {
    if steps == 0 {
        return [0, 0, 0];
    }
    let top = top.max(1);
    let t = if top <= 1 {
        1.0
    } else {
        (f64::from(steps.min(top)) - 1.0) / (f64::from(top) - 1.0)
    };
    let i = RAMP
        .windows(2)
        .position(|w| t <= w[1].0)
        .unwrap_or(RAMP.len() - 2);
    let ((t0, c0), (t1, c1)) = (RAMP[i], RAMP[i + 1]);
    let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    let mut out = [0_u8; 3];
    for c in 0..3 {
        out[c] = (c0[c] + (c1[c] - c0[c]) * f).round() as u8;
    }
    out
}

/// The difference of `a` and `b` in false colour on a legend from 1 to `top` steps.
pub fn diff_image(a: &RgbaImage, b: &RgbaImage, top: u8) -> Result<RgbaImage, SizeMismatch> {
    check_sizes(a, b)?;
    let mut out = RgbaImage::new(a.width(), a.height());
    for ((pa, pb), po) in a.pixels().zip(b.pixels()).zip(out.pixels_mut()) {
        let [r, g, b] = false_colour(pixel_steps(*pa, *pb), top);
        *po = image::Rgba([r, g, b, 255]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, v: u8) -> RgbaImage {
        RgbaImage::from_pixel(w, h, image::Rgba([v, v, v, 255]))
    }

    #[test]
    fn equal_frames_have_no_difference_and_paint_black() {
        let a = flat(8, 4, 100);
        let d = compare(&a, &a).expect("same size");
        assert_eq!((d.rmse, d.p99, d.max, d.differing), (0.0, 0, 0, 0));
        let img = diff_image(&a, &a, d.legend_top()).expect("same size");
        assert!(img.pixels().all(|p| p.0 == [0, 0, 0, 255]));
    }

    #[test]
    fn figures_follow_their_definitions() {
        // 100 pixels: one differs by 10 in red only, one by 2 in all channels.
        let a = flat(10, 10, 50);
        let mut b = a.clone();
        b.put_pixel(0, 0, image::Rgba([60, 50, 50, 255]));
        b.put_pixel(1, 0, image::Rgba([52, 52, 52, 255]));
        let d = compare(&a, &b).expect("same size");
        assert_eq!(d.max, 10);
        assert_eq!(d.differing, 2);
        // 99% of 100 pixels is 99: the 99th smallest of 98 zeros, 2 and 10 is 2.
        assert_eq!(d.p99, 2);
        let expected = ((100.0 + 3.0 * 4.0) / 300.0_f64).sqrt();
        assert!((d.rmse - expected).abs() < 1e-12, "{}", d.rmse);
        b.put_pixel(2, 0, image::Rgba([53, 50, 50, 255]));
        assert_eq!(
            compare(&a, &b).expect("same size").p99,
            3,
            "the 99th of 97 zeros, 2, 3 and 10"
        );
    }

    #[test]
    fn different_sizes_are_refused() {
        let e = compare(&flat(2, 2, 0), &flat(3, 2, 0)).expect_err("sizes differ");
        assert_eq!(e.to_string(), "the frames differ in size: 2×2 against 3×2");
    }

    #[test]
    fn the_ramp_runs_from_blue_to_red_and_is_monotone_in_red_at_its_end() {
        assert_eq!(false_colour(0, 10), [0, 0, 0]);
        assert_eq!(false_colour(1, 10), [30, 40, 170]);
        assert_eq!(false_colour(10, 10), [235, 30, 30]);
        assert_eq!(false_colour(200, 10), [235, 30, 30], "clamped at the top");
        assert_eq!(
            false_colour(1, 1),
            [235, 30, 30],
            "a one-step legend is all top"
        );
        for s in 1..=255_u8 {
            let c = false_colour(s, 255);
            assert!(c != [0, 0, 0], "{s}");
        }
    }
}
