//! The output pass in f64: exposure, view transforms and encoding, function by function as
//! `shaders/output.wgsl` writes them, with the same guards.
//!
//! Each transform takes scene-linear light after the exposure (≥ 0 and finite: the shading
//! clamps to [0, MAX_OUTPUT] and 2^EV is at most 1024) and returns display-linear values in
//! [0, 1]; the encoding follows ([`encode`]), except for false colour, whose band colours are
//! written as they are.

use glam::{DMat3, DVec3};

use crate::scene::{Output, OutputEncoding, ViewTransform};
use crate::texels::linear_to_srgb;
pub use crate::tone::{
    AGX_MAX_EV, AGX_MIN_EV, AGX_MIN_INPUT, FALSE_COLOUR_BANDS, FALSE_COLOUR_MIN_LUMINANCE,
    LUMINANCE, MIDDLE_GREY, NEUTRAL_DESATURATION, NEUTRAL_START,
};

/// LearnOpenGL's exposure curve: 1 − e^(−x).
#[must_use]
pub fn learnopengl(c: DVec3) -> DVec3 {
    DVec3::ONE - (-c).exp()
}

/// Reinhard extended with white point `w` (≥ 1): x·(1 + x/w²)/(1 + x).
#[must_use]
pub fn reinhard(c: DVec3, w: f64) -> DVec3 {
    c * (DVec3::ONE + c / (w * w)) / (DVec3::ONE + c)
}

/// Hill's sRGB → "ACES" input matrix (rows as BakingLab's ACES.hlsl writes them).
const ACES_INPUT: DMat3 = DMat3::from_cols_array(&[
    0.59719, 0.07600, 0.02840, // column 0
    0.35458, 0.90834, 0.13383, // column 1
    0.04823, 0.01566, 0.83777, // column 2
]);
/// Hill's output matrix back to sRGB.
const ACES_OUTPUT: DMat3 = DMat3::from_cols_array(&[
    1.60475, -0.10208, -0.00327, // column 0
    -0.53108, 1.10813, -0.07276, // column 1
    -0.07367, -0.00605, 1.07602, // column 2
]);

/// Hill's rational fit of the RRT and ODT.
#[must_use]
pub fn aces_curve(v: DVec3) -> DVec3 {
    let a = v * (v + 0.024_578_6) - 0.000_090_537;
    let b = v * (0.983_729 * v + 0.432_951) + 0.238_081;
    a / b
}

/// ACES, Hill's fit: input matrix, curve, output matrix.
#[must_use]
pub fn aces(c: DVec3) -> DVec3 {
    ACES_OUTPUT * aces_curve(ACES_INPUT * c)
}

/// AgX's inset matrix (GLSL's column order, as Wrensch's listing).
const AGX_INSET: DMat3 = DMat3::from_cols_array(&[
    0.842_479_062_253_094,
    0.042_328_242_261_012_3,
    0.042_375_654_905_705_1,
    0.078_433_599_999_999_2,
    0.878_468_636_469_772,
    0.078_433_6,
    0.079_223_745_147_764_3,
    0.079_166_127_460_543_4,
    0.879_142_973_793_104,
]);
/// Its inverse, the outset.
const AGX_OUTSET: DMat3 = DMat3::from_cols_array(&[
    1.196_879_005_120_17,
    -0.052_896_851_757_456_2,
    -0.052_971_635_514_443_8,
    -0.098_020_881_140_136_8,
    1.151_903_129_904_17,
    -0.098_043_450_117_124_1,
    -0.099_029_744_079_720_5,
    -0.098_961_176_844_843_3,
    1.151_073_672_641_16,
]);

/// AgX's default contrast: Wrensch's 6th-order polynomial of the sigmoid.
#[must_use]
pub fn agx_contrast(x: DVec3) -> DVec3 {
    let x2 = x * x;
    let x4 = x2 * x2;
    15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x
        - DVec3::splat(0.002_32)
}

/// AgX up to its display encoding (the polynomial's output, before the outset).
#[must_use]
pub fn agx_encoded(c: DVec3) -> DVec3 {
    let v = (AGX_INSET * c).max(DVec3::splat(AGX_MIN_INPUT));
    let v = v
        .log2()
        .clamp(DVec3::splat(AGX_MIN_EV), DVec3::splat(AGX_MAX_EV));
    agx_contrast((v - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV))
}

/// AgX, display-linear: the outset, then the 2.2 power Wrensch's `agxEotf` applies.
#[must_use]
pub fn agx(c: DVec3) -> DVec3 {
    (AGX_OUTSET * agx_encoded(c)).max(DVec3::ZERO).powf(2.2)
}

/// Khronos PBR Neutral, as its specification writes it.
#[must_use]
pub fn khronos_neutral(c: DVec3) -> DVec3 {
    let x = c.min_element();
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let c = c - offset;
    let peak = c.max_element();
    if peak < NEUTRAL_START {
        return c;
    }
    let d = 1.0 - NEUTRAL_START;
    let new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START);
    let c = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (NEUTRAL_DESATURATION * (peak - new_peak) + 1.0);
    c.lerp(DVec3::splat(new_peak), g)
}

/// The stops of `c`'s luminance from middle grey.
#[must_use]
pub fn stops_from_grey(c: DVec3) -> f64 {
    (c.dot(LUMINANCE).max(FALSE_COLOUR_MIN_LUMINANCE) / MIDDLE_GREY).log2()
}

/// False colour: the band colour of the luminance's stops.
#[must_use]
pub fn false_colour(c: DVec3) -> DVec3 {
    let s = stops_from_grey(c);
    let band = FALSE_COLOUR_BANDS.iter().filter(|(t, _)| s >= *t).count();
    match band {
        0 => DVec3::ZERO,
        i => DVec3::from(FALSE_COLOUR_BANDS[i - 1].1),
    }
}

/// The transform of exposed light `c`, clamped to the display's [0, 1].
#[must_use]
pub fn transform(c: DVec3, t: ViewTransform, white: f64) -> DVec3 {
    let v = match t {
        ViewTransform::Clamp => c,
        ViewTransform::LearnOpenGl => learnopengl(c),
        ViewTransform::Reinhard => reinhard(c, white),
        ViewTransform::Aces => aces(c),
        ViewTransform::Agx => agx(c),
        ViewTransform::KhronosNeutral => khronos_neutral(c),
        ViewTransform::FalseColour => false_colour(c),
    };
    v.clamp(DVec3::ZERO, DVec3::ONE)
}

/// The output pass on scene-linear light: exposure, transform, encoding; stored values in
/// [0, 1] (a byte is this × 255, rounded).
#[must_use]
pub fn output(c: DVec3, out: &Output) -> DVec3 {
    let exposed = c * out.exposure_scale();
    let v = transform(exposed, out.view_transform, f64::from(out.white));
    if out.view_transform.is_encoded() {
        encode(v, out.encoding)
    } else {
        v
    }
}

/// The encoding of display-linear `v` in [0, 1].
#[must_use]
pub fn encode(v: DVec3, encoding: OutputEncoding) -> DVec3 {
    match encoding {
        OutputEncoding::Classic => v,
        OutputEncoding::GammaCorrect => DVec3::new(
            linear_to_srgb(v.x),
            linear_to_srgb(v.y),
            linear_to_srgb(v.z),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(x: f64) -> DVec3 {
        DVec3::splat(x)
    }

    #[test]
    fn learnopengl_is_one_minus_e_to_the_minus_x() {
        // The HDR chapter's curve: 1 − e^(−x·exposure); at exposure 1, x = 1 gives 1 − 1/e.
        assert!((learnopengl(grey(1.0)).x - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
        assert_eq!(learnopengl(grey(0.0)).x, 0.0);
        assert!(learnopengl(grey(50.0)).x > 0.999_999);
    }

    #[test]
    fn reinhard_maps_the_white_point_to_one() {
        // Reinhard et al. 2002, equation 4: L_white maps to 1, small values stay themselves.
        for w in [1.0, 4.0, 11.2] {
            assert!((reinhard(grey(w), w).x - 1.0).abs() < 1e-12);
        }
        assert!((reinhard(grey(1e-4), 4.0).x - 1e-4).abs() < 1e-8);
        // Without a white point (w → ∞) it is x / (1 + x): 1 → 0.5.
        assert!((reinhard(grey(1.0), 1e9).x - 0.5).abs() < 1e-9);
    }

    #[test]
    fn aces_keeps_grey_grey_and_saturates_near_one() {
        // Hill's matrices have rows that sum to 1: grey stays grey.
        for m in [ACES_INPUT, ACES_OUTPUT] {
            let g = m * DVec3::ONE;
            assert!((g - DVec3::ONE).abs().max_element() < 2e-5, "{g}");
        }
        // The curve's published constants: 0.18 → 0.1056, its limit 1/0.983729.
        assert!((aces_curve(grey(0.18)).x - 0.105_59).abs() < 1e-4);
        assert!((aces_curve(grey(1e9)).x - 1.0 / 0.983_729).abs() < 1e-6);
        // Black stays black after the clamp (the fit dips to −0.00038 at 0).
        assert_eq!(
            transform(DVec3::ZERO, ViewTransform::Aces, 4.0),
            DVec3::ZERO
        );
    }

    #[test]
    fn agx_puts_middle_grey_at_ten_of_its_sixteen_and_a_half_stops() {
        // log2(0.18) = −2.474: 10 stops above the range's bottom, 10/16.5 of it.
        let inset_grey = AGX_INSET * grey(0.18);
        let x = (inset_grey.x.log2() - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
        assert!((x - 10.0 / 16.5).abs() < 2e-4, "{x}");
        // The polynomial there: display-encoded middle grey near 0.5.
        let e = agx_encoded(grey(0.18));
        assert!((e.x - 0.4967).abs() < 2e-3, "{e}");
        // The polynomial's ends: −0.00232 at 0, 0.99858 at 1.
        assert!((agx_contrast(DVec3::ZERO).x + 0.002_32).abs() < 1e-12);
        assert!((agx_contrast(DVec3::ONE).x - 0.998_58).abs() < 1e-5);
        // Zero input is guarded (no log of 0) and gives black.
        let black = agx(DVec3::ZERO);
        assert!(black.is_finite() && black.max_element() < 1e-4, "{black}");
    }

    #[test]
    fn neutral_is_the_identity_below_compression_less_its_offset() {
        // The specification: colours whose peak stays below 0.76 only lose the offset (0.04
        // where the darkest channel is ≥ 0.08).
        let c = DVec3::new(0.5, 0.3, 0.1);
        assert!((khronos_neutral(c) - (c - 0.04)).abs().max_element() < 1e-15);
        // Near black the offset is x − 6.25x², so black stays black.
        assert_eq!(khronos_neutral(DVec3::ZERO), DVec3::ZERO);
        // Continuous where compression starts, and white approaches 1 from below.
        let at = khronos_neutral(grey(NEUTRAL_START + 0.04));
        assert!((at.x - NEUTRAL_START).abs() < 1e-12);
        let bright = khronos_neutral(grey(1e6));
        assert!(bright.x < 1.0 && bright.x > 0.999_99);
    }

    #[test]
    fn false_colour_puts_middle_grey_in_the_grey_band() {
        assert_eq!(false_colour(grey(0.18)), grey(0.5));
        assert_eq!(false_colour(grey(0.18 * 2f64.powf(7.0))), DVec3::ONE);
        assert_eq!(false_colour(DVec3::ZERO), DVec3::ZERO);
        assert_eq!(
            false_colour(grey(0.18 * 2f64.powf(-3.0))),
            DVec3::new(0.0, 0.7, 0.85)
        );
    }

    #[test]
    fn every_transform_stays_in_range_on_extreme_light() {
        let out = crate::guards::MAX_OUTPUT * 1024.0;
        for t in ViewTransform::ALL {
            for c in [
                DVec3::ZERO,
                DVec3::new(out, 0.0, 0.0),
                grey(out),
                grey(1e-300),
                DVec3::new(0.0, 1e-20, 3.0),
            ] {
                let v = transform(c, t, 4.0);
                assert!(
                    v.is_finite() && v.min_element() >= 0.0 && v.max_element() <= 1.0,
                    "{t:?} {c} → {v}"
                );
            }
        }
    }
}
