//! The output pass's constants, shared by its WGSL (`shaders/output.wgsl`, filled in where
//! it says `{{NAME}}`), the f64 reference (`reference::tonemap`) and the editor's light
//! range and legends: one value each, so the measured code and the measuring stick cannot
//! drift apart.

use glam::DVec3;

/// The smallest value AgX takes the logarithm of (log2 of it is below AgX's range anyway).
pub const AGX_MIN_INPUT: f64 = 1.0e-10;
/// AgX's log2 range: 16.5 stops, middle grey at 10/16.5 of it.
pub const AGX_MIN_EV: f64 = -12.473_93;
/// The top of AgX's range.
pub const AGX_MAX_EV: f64 = 4.026_069;
/// Khronos PBR Neutral: where compression starts.
pub const NEUTRAL_START: f64 = 0.8 - 0.04;
/// Khronos PBR Neutral: how far highlights desaturate.
pub const NEUTRAL_DESATURATION: f64 = 0.15;
/// The smallest luminance false colour takes the logarithm of.
pub const FALSE_COLOUR_MIN_LUMINANCE: f64 = 1.0e-30;
/// Middle grey, the 0 EV of false colour and the target of Meter.
pub const MIDDLE_GREY: f64 = 0.18;
/// Rec. 709 luminance weights.
pub const LUMINANCE: DVec3 = DVec3::new(0.2126, 0.7152, 0.0722);

/// False colour's bands: the lower edge of each band above the first, in stops from middle
/// grey, with its colour (the first band, below −10 EV, is black).
pub const FALSE_COLOUR_BANDS: [(f64, [f64; 3]); 9] = [
    (-10.0, [0.16, 0.0, 0.5]),
    (-7.0, [0.0, 0.25, 0.9]),
    (-4.0, [0.0, 0.7, 0.85]),
    (-2.0, [0.2, 0.7, 0.2]),
    (-0.5, [0.5, 0.5, 0.5]),
    (0.5, [0.85, 0.85, 0.3]),
    (2.0, [1.0, 0.55, 0.1]),
    (4.0, [0.9, 0.1, 0.1]),
    (6.5, [1.0, 1.0, 1.0]),
];

/// A WGSL literal of `x` (Rust's shortest round-trip form: `0.18`, `1e-10`, `-10.0`).
fn float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e']) { s } else { s + ".0" }
}

fn vec3(v: [f64; 3]) -> String {
    format!("vec3f({}, {}, {})", float(v[0]), float(v[1]), float(v[2]))
}

/// Each `{{NAME}}` of the output shader with its value.
#[must_use]
pub fn wgsl_values() -> Vec<(&'static str, String)> {
    let edges: Vec<String> = FALSE_COLOUR_BANDS.iter().map(|b| float(b.0)).collect();
    let colours: Vec<String> = std::iter::once([0.0; 3])
        .chain(FALSE_COLOUR_BANDS.iter().map(|b| b.1))
        .map(vec3)
        .collect();
    vec![
        ("AGX_MIN_INPUT", float(AGX_MIN_INPUT)),
        ("AGX_MIN_EV", float(AGX_MIN_EV)),
        ("AGX_MAX_EV", float(AGX_MAX_EV)),
        ("NEUTRAL_START", float(NEUTRAL_START)),
        ("NEUTRAL_DESATURATION", float(NEUTRAL_DESATURATION)),
        (
            "FALSE_COLOUR_MIN_LUMINANCE",
            float(FALSE_COLOUR_MIN_LUMINANCE),
        ),
        ("MIDDLE_GREY", float(MIDDLE_GREY)),
        ("LUMINANCE", vec3(LUMINANCE.to_array())),
        ("FALSE_COLOUR_EDGES", edges.join(", ")),
        ("FALSE_COLOUR_COLOURS", colours.join(", ")),
    ]
}

/// `template` with every `{{NAME}}` of [`wgsl_values`] filled in.
#[must_use]
pub fn fill(template: &str) -> String {
    let mut out = template.to_owned();
    for (name, value) in wgsl_values() {
        out = out.replace(&format!("{{{{{name}}}}}"), &value);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_are_wgsl_floats() {
        assert_eq!(float(0.18), "0.18");
        assert_eq!(float(-10.0), "-10.0");
        assert_eq!(float(1.0e-30), "1e-30");
        assert!(!fill("{{MIDDLE_GREY}} {{FALSE_COLOUR_COLOURS}}").contains("{{"));
    }
}
