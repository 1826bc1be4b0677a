//! How the shaded, scene-linear light becomes the picture: the exposure in stops, the view
//! transform and the output encoding (`render.output` in a preset).
//!
//! At Clamp and 0 EV the frame is drawn as it always was: each sample clamped to [0, 1] in an
//! 8-bit target. Any other setting shades into a float target and one output pass applies
//! `2^EV`, the transform and the encoding ([`Output::is_linear`]). The transforms' math is in
//! `reference::tonemap` (f64) and `shaders/output.wgsl` (the GPU), function by function.

use serde::{Deserialize, Serialize};

use super::Limit;

/// How shading values become stored pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum OutputEncoding {
    /// The classic look: textures read as plain 8-bit, results written with no gamma.
    #[default]
    Classic,
    /// Textures decoded from sRGB, lighting in linear light, results encoded to sRGB.
    GammaCorrect,
}

/// What maps scene-linear light (after the exposure) to the display's [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ViewTransform {
    /// Each channel clamped to [0, 1]: the lecture's picture.
    #[default]
    Clamp,
    /// LearnOpenGL's HDR chapter: 1 − e^(−x) per channel.
    LearnOpenGl,
    /// Reinhard et al. 2002, extended (their equation 4) per channel, with the white point
    /// [`Output::white`]: x·(1 + x/W²)/(1 + x), so W maps to 1.
    Reinhard,
    /// ACES, Stephen Hill's fit of the RRT and sRGB ODT (the one three.js and Godot use):
    /// sRGB → ACES AP1-ish input matrix, a rational curve, the output matrix.
    Aces,
    /// AgX, Troy Sobotka's, in Benjamin Wrensch's minimal form (the 6th-order polynomial of
    /// the default contrast, no look), as Blender 4's default and three.js ship it.
    Agx,
    /// Khronos PBR Neutral, as its specification writes it.
    KhronosNeutral,
    /// Bands of stops of luminance around middle grey (0.18), as Blender's False Color.
    FalseColour,
}

impl ViewTransform {
    /// Every transform, for pickers and tests.
    pub const ALL: [Self; 7] = [
        Self::Clamp,
        Self::LearnOpenGl,
        Self::Reinhard,
        Self::Aces,
        Self::Agx,
        Self::KhronosNeutral,
        Self::FalseColour,
    ];

    /// A label for the editor.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Clamp => "Clamp",
            Self::LearnOpenGl => "LearnOpenGL exposure",
            Self::Reinhard => "Reinhard (extended)",
            Self::Aces => "ACES (Hill's fit)",
            Self::Agx => "AgX",
            Self::KhronosNeutral => "Khronos PBR Neutral",
            Self::FalseColour => "False colour",
        }
    }

    /// The command line's name.
    #[must_use]
    pub const fn cli_name(self) -> &'static str {
        match self {
            Self::Clamp => "clamp",
            Self::LearnOpenGl => "learnopengl",
            Self::Reinhard => "reinhard",
            Self::Aces => "aces",
            Self::Agx => "agx",
            Self::KhronosNeutral => "neutral",
            Self::FalseColour => "false-colour",
        }
    }

    /// The shader's number for it (the `TRANSFORM` override of `output.wgsl`).
    #[must_use]
    pub const fn index(self) -> u32 {
        self as u32
    }

    /// Whether the output encoding applies after it: false colour writes its band colours as
    /// they are, in either encoding.
    #[must_use]
    pub const fn is_encoded(self) -> bool {
        !matches!(self, Self::FalseColour)
    }
}

/// The exposure in stops: −10 to +10, default 0.
pub const EXPOSURE_EV: Limit = Limit::closed(0.0, -10.0, 10.0);
/// Reinhard's white point, in scene-linear units after the exposure: 1 to 10⁴, default 4.
pub const WHITE_POINT: Limit = Limit::closed(4.0, 1.0, 1.0e4).with_ui(1.0, 64.0);

/// `render.output`: encoding, exposure and view transform.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Output {
    /// Classic or gamma-correct. Default classic.
    pub encoding: OutputEncoding,
    /// Stops of exposure: the light is multiplied by 2^EV before the transform. Default 0.
    pub exposure_ev: f32,
    /// The view transform. Default Clamp.
    pub view_transform: ViewTransform,
    /// Reinhard's white point ([`WHITE_POINT`]); the other transforms ignore it. Left out of
    /// the file at its default.
    #[serde(skip_serializing_if = "is_default_white")]
    pub white: f32,
}

#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if passes a reference"
)]
fn is_default_white(w: &f32) -> bool {
    *w == WHITE_POINT.default
}

impl Default for Output {
    fn default() -> Self {
        Self::from(OutputEncoding::Classic)
    }
}

impl From<OutputEncoding> for Output {
    /// The encoding at Clamp and 0 EV: the picture before exposure existed.
    fn from(encoding: OutputEncoding) -> Self {
        Self {
            encoding,
            exposure_ev: EXPOSURE_EV.default,
            view_transform: ViewTransform::Clamp,
            white: WHITE_POINT.default,
        }
    }
}

impl Output {
    /// Whether the frame goes through the float target and the output pass: any exposure or
    /// transform but Clamp at 0 EV.
    #[must_use]
    pub fn is_linear(&self) -> bool {
        self.exposure_ev != 0.0 || self.view_transform != ViewTransform::Clamp
    }

    /// Whether results are encoded to sRGB (and textures decoded from it).
    #[must_use]
    pub fn is_srgb(&self) -> bool {
        self.encoding == OutputEncoding::GammaCorrect
    }

    /// The factor the exposure multiplies light by: 2^EV.
    #[must_use]
    pub fn exposure_scale(&self) -> f64 {
        f64::from(self.exposure_ev).exp2()
    }

    /// A short description: "Classic, AgX +1.0 EV".
    #[must_use]
    pub fn describe(&self) -> String {
        let encoding = match self.encoding {
            OutputEncoding::Classic => "Classic",
            OutputEncoding::GammaCorrect => "Gamma-correct",
        };
        if self.is_linear() {
            format!(
                "{encoding}, {} {:+.1} EV",
                self.view_transform.label(),
                self.exposure_ev
            )
        } else {
            encoding.to_owned()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_clamp_at_zero_ev_keeps_the_classic_path() {
        let mut o = Output::default();
        assert!(!o.is_linear());
        o.exposure_ev = 0.5;
        assert!(o.is_linear());
        o.exposure_ev = 0.0;
        for t in ViewTransform::ALL {
            o.view_transform = t;
            assert_eq!(o.is_linear(), t != ViewTransform::Clamp, "{t:?}");
        }
    }

    #[test]
    fn shader_indices_follow_the_list() {
        for (i, t) in ViewTransform::ALL.iter().enumerate() {
            assert_eq!(t.index() as usize, i);
        }
        assert_eq!(Output::default().exposure_scale(), 1.0);
    }
}
