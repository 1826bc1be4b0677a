//! The numeric guards that keep every pixel finite, shared by the WGSL and the f64 reference.
//!
//! The classic shader divides by zero when inner == outer or Kc = Kl = Kq = 0, takes
//! pow(0, 0) at shininess 0, and normalises zero vectors. lightlab guards each hazard in
//! the shader *and* in the reference with these same constants: the shader composer writes
//! them into `shaders/lighting.wgsl` (`{{NAME}}` placeholders), the reference reads them
//! here. Change a value here and both follow.

use glam::DVec3;

pub use crate::attenuation::ATT_MIN_DENOMINATOR;

/// Squared lengths at or below this are "no direction": the vector takes its fallback.
/// Far above f32's smallest normal (1.2e-38), so a tiny vector's dot product cannot underflow
/// into a false positive.
pub const NORMALIZE_MIN_LEN2: f64 = 1.0e-24;

/// A spotlight whose cos(inner) − cos(outer) is below this has a hard edge: intensity 1
/// inside the outer cone (θ >= cos outer), 0 outside; no division happens.
pub const SPOT_MIN_EPSILON: f64 = 1.0e-6;

/// Every output channel is clamped to [0, this] (the largest half-float), so even a float16
/// target never receives an infinity.
pub const MAX_OUTPUT: f64 = 65_504.0;

/// Attenuation sums below this are shown as the bottom of the false-colour scale (keeps the
/// logarithm away from −∞).
pub const MIN_FALSE_COLOR_INPUT: f64 = 1.0e-30;

/// `v` normalised, or `fallback` when |v|² <= [`NORMALIZE_MIN_LEN2`].
#[must_use]
pub fn safe_normalize(v: DVec3, fallback: DVec3) -> DVec3 {
    let len2 = v.length_squared();
    if len2 > NORMALIZE_MIN_LEN2 {
        v / len2.sqrt()
    } else {
        fallback
    }
}

/// The guard constants by the names the WGSL uses for them, for the shader composer.
#[must_use]
pub fn wgsl_constants() -> [(&'static str, f64); 5] {
    [
        ("ATT_MIN_DENOMINATOR", ATT_MIN_DENOMINATOR),
        ("NORMALIZE_MIN_LEN2", NORMALIZE_MIN_LEN2),
        ("SPOT_MIN_EPSILON", SPOT_MIN_EPSILON),
        ("MAX_OUTPUT", MAX_OUTPUT),
        ("MIN_FALSE_COLOR_INPUT", MIN_FALSE_COLOR_INPUT),
    ]
}
