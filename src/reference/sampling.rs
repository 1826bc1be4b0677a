//! Texture sampling in f64, mirroring what the GPU's sampler does with the same mip chain.
//!
//! Mirrored exactly: repeat wrap, texel centres at (i + 0.5)/size, bilinear weights, linear
//! blending between the two nearest mip levels (trilinear), level 0 magnified with bilinear
//! when λ <= 0, λ clamped to the last level, sRGB texels decoded before filtering, and the
//! very texels the GPU receives ([`crate::texels::MipChain`]).
//!
//! Approximated: the level of detail. The GPU takes uv differences across 2×2 pixel quads
//! (and may share one λ per quad and quantise it); the reference takes the analytic footprint
//! of a ray from ray differentials (the uv of rays half a footprint to each side: the pixel
//! at one sample per pixel, 1/n of it with n×n) and the
//! Vulkan formula λ = log2(max(|∂uv/∂x|, |∂uv/∂y|) · size), without anisotropy. The two
//! differ where the footprint changes within a quad. Bilinear weights are exact here; GPUs
//! quantise them (typically to 8 bits), an error below 1/255 of the texel step.

use glam::{DVec2, DVec3};

use crate::texels::{MipChain, code_to_linear};

/// A material map as the reference samples it.
#[derive(Clone, Debug)]
pub enum MapSampler {
    /// A flat colour: the same everywhere, no filtering.
    Flat(DVec3),
    /// A mipmapped texture (shared by the materials that use the same map).
    Texture(std::sync::Arc<TextureSampler>),
}

impl MapSampler {
    /// The map's value at `uv` for a pixel whose footprint is (`duv_dx`, `duv_dy`).
    #[must_use]
    pub fn sample(&self, uv: DVec2, duv_dx: DVec2, duv_dy: DVec2) -> DVec3 {
        match self {
            Self::Flat(c) => *c,
            Self::Texture(t) => t.sample(uv, duv_dx, duv_dy),
        }
    }
}

/// One mip level as f64 RGB values (decoded from sRGB when the chain is sRGB).
#[derive(Clone, Debug)]
struct Level {
    width: usize,
    height: usize,
    texels: Vec<DVec3>,
}

/// A mip chain ready for trilinear sampling.
#[derive(Clone, Debug)]
pub struct TextureSampler {
    levels: Vec<Level>,
}

impl TextureSampler {
    /// Converts the chain's bytes into f64 values once.
    #[must_use]
    pub fn new(chain: &MipChain) -> Self {
        let decode: Vec<f64> = (0..=255_u8)
            .map(|b| {
                if chain.srgb {
                    code_to_linear(b)
                } else {
                    f64::from(b) / 255.0
                }
            })
            .collect();
        let levels = chain
            .levels
            .iter()
            .map(|img| Level {
                width: img.width() as usize,
                height: img.height() as usize,
                texels: img
                    .pixels()
                    .map(|p| {
                        DVec3::new(
                            decode[usize::from(p[0])],
                            decode[usize::from(p[1])],
                            decode[usize::from(p[2])],
                        )
                    })
                    .collect(),
            })
            .collect();
        Self { levels }
    }

    /// The level of detail λ for a footprint, in level-0 texels.
    #[must_use]
    pub fn lod(&self, duv_dx: DVec2, duv_dy: DVec2) -> f64 {
        let base = &self.levels[0];
        let size = DVec2::new(base.width as f64, base.height as f64);
        let rho = (duv_dx * size).length().max((duv_dy * size).length());
        if rho > 0.0 && rho.is_finite() {
            rho.log2()
        } else if rho > 0.0 {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }
    }

    /// Trilinear sample.
    #[must_use]
    pub fn sample(&self, uv: DVec2, duv_dx: DVec2, duv_dy: DVec2) -> DVec3 {
        let lambda = self.lod(duv_dx, duv_dy);
        let last = (self.levels.len() - 1) as f64;
        if lambda <= 0.0 {
            return self.bilinear(0, uv);
        }
        let lambda = lambda.min(last);
        let lower = lambda.floor();
        let frac = lambda - lower;
        let a = self.bilinear(lower as usize, uv);
        if frac == 0.0 {
            return a;
        }
        let b = self.bilinear((lower as usize + 1).min(self.levels.len() - 1), uv);
        a + (b - a) * frac
    }

    /// Bilinear sample of one level with repeat wrap.
    fn bilinear(&self, level: usize, uv: DVec2) -> DVec3 {
        let l = &self.levels[level];
        let x = uv.x * l.width as f64 - 0.5;
        let y = uv.y * l.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let wrap = |i: f64, n: usize| (i as i64).rem_euclid(n as i64) as usize;
        let (xa, xb) = (wrap(x0, l.width), wrap(x0 + 1.0, l.width));
        let (ya, yb) = (wrap(y0, l.height), wrap(y0 + 1.0, l.height));
        let at = |x: usize, y: usize| l.texels[y * l.width + x];
        let top = at(xa, ya) * (1.0 - fx) + at(xb, ya) * fx;
        let bottom = at(xa, yb) * (1.0 - fx) + at(xb, yb) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgba, RgbaImage};

    fn checker() -> TextureSampler {
        let img = RgbaImage::from_fn(4, 4, |x, y| {
            let v = if (x + y) % 2 == 0 { 255 } else { 0 };
            Rgba([v, v, v, 255])
        });
        TextureSampler::new(&MipChain::build(img, false))
    }

    #[test]
    fn texel_centres_are_exact_and_midpoints_blend() {
        let t = checker();
        let zero = DVec2::ZERO;
        assert_eq!(t.sample(DVec2::new(0.125, 0.125), zero, zero), DVec3::ONE);
        assert_eq!(t.sample(DVec2::new(0.375, 0.125), zero, zero), DVec3::ZERO);
        let mid = t.sample(DVec2::new(0.25, 0.125), zero, zero);
        assert!((mid - DVec3::splat(0.5)).length() < 1e-12);
    }

    #[test]
    fn repeat_wraps_around() {
        let t = checker();
        let zero = DVec2::ZERO;
        let a = t.sample(DVec2::new(0.125, 0.125), zero, zero);
        let b = t.sample(DVec2::new(1.125, -0.875), zero, zero);
        assert_eq!(a, b);
    }

    #[test]
    fn a_large_footprint_reads_the_smallest_level() {
        let t = checker();
        let big = DVec2::new(10.0, 0.0);
        let c = t.sample(DVec2::new(0.3, 0.7), big, big);
        // The 1×1 level of a checker averages to (128/255).
        assert!((c.x - 128.0 / 255.0).abs() < 1e-12);
        assert_eq!(t.lod(DVec2::new(0.5, 0.0), DVec2::ZERO), 1.0);
    }
}
