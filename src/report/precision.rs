//! Shading precision on its own: the GPU's f32 arithmetic against f64 at the very same inputs.
//!
//! The lighting shader can write its inputs instead of its colour ([`Probe`]): the
//! eye-relative position, the interpolated normal and the sampled texels, into Rgba32Float
//! targets. Shading exactly those inputs with [`crate::reference::shading::shade`] in f64 and
//! comparing with the GPU's unclamped float colour separates arithmetic error from sampling
//! error (which the frame comparison measures). Run over the scene and the whole stability
//! table.

use glam::DVec3;
use serde::Serialize;

use super::{ReportError, ReportOptions};
use crate::lights::Lights;
use crate::reference::compare::stats_of;
use crate::reference::shading::{Fragment, shade};
use crate::render::shaders::compose::Probe;
use crate::render::{RenderTarget, Renderer, TargetKind};
use crate::scene::Scene;
use crate::scene::extremes::extreme_cases;

/// The arithmetic error of one scene.
#[derive(Clone, Debug, Serialize)]
pub struct PrecisionRow {
    /// The scene.
    pub scene: String,
    /// Pixels compared (every pixel a container covers).
    pub pixels: usize,
    /// Largest error, 8-bit steps relative to max(1, |value|).
    pub max: f64,
    /// 99.9th percentile of the per-pixel error.
    pub p999: f64,
}

fn read(
    renderer: &mut Renderer,
    scene: &Scene,
    probe: Probe,
    w: u32,
    h: u32,
) -> Result<Vec<[f32; 4]>, ReportError> {
    let target = RenderTarget::new(renderer.device(), w, h, 1, TargetKind::Float);
    let old = renderer.probe;
    renderer.probe = probe;
    let result = renderer.render(scene, &target);
    renderer.probe = old;
    result?;
    Ok(target.read_f32(renderer.device(), renderer.queue())?)
}

fn v3(p: [f32; 4]) -> DVec3 {
    DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))
}

/// The precision of one scene at `w`×`h`.
pub fn measure(
    renderer: &mut Renderer,
    name: &str,
    scene: &Scene,
    w: u32,
    h: u32,
) -> Result<PrecisionRow, ReportError> {
    let mut s = scene.sanitized();
    s.render.show_light_cubes = false;
    s.background = [0.0; 3];
    let color = read(renderer, &s, Probe::Color, w, h)?;
    let position = read(renderer, &s, Probe::Position, w, h)?;
    let normal = read(renderer, &s, Probe::Normal, w, h)?;
    let diffuse = read(renderer, &s, Probe::DiffuseTexel, w, h)?;
    let specular = read(renderer, &s, Probe::SpecularTexel, w, h)?;
    let emission = read(renderer, &s, Probe::Emission, w, h)?;
    let lights = Lights::prepare(&s);
    let eye = s.camera.basis_f64().eye;
    let errors: Vec<[f64; 3]> = (0..color.len())
        // Where a surface was drawn (the cleared target's normal is 0; a drawn one is the
        // interpolated normal before normalising, 1/4 long on a sphere scaled 4).
        .filter(|&i| v3(normal[i]).length_squared() > 0.0)
        .map(|i| {
            let fragment = Fragment {
                normal: v3(normal[i]),
                position: eye + v3(position[i]),
                view_pos: eye,
                diffuse_texel: v3(diffuse[i]),
                specular_texel: v3(specular[i]),
                emission: v3(emission[i]),
            };
            // The normal probe's w is the fragment's material's exponent.
            let params = crate::lights::specular_params(&s, f64::from(normal[i][3]));
            let want = shade(&lights, &fragment, &params, s.render.debug_view);
            let got = v3(color[i]);
            let e = |g: f64, w: f64| (g - w).abs() / w.abs().max(1.0) * 255.0;
            [e(got.x, want.x), e(got.y, want.y), e(got.z, want.z)]
        })
        .collect();
    let stats = stats_of(&errors);
    Ok(PrecisionRow {
        scene: name.to_owned(),
        pixels: stats.pixels,
        max: stats.max,
        p999: stats.p999,
    })
}

/// The precision of `scene` and of every case of the stability table.
pub fn table(
    renderer: &mut Renderer,
    scene: &Scene,
    options: ReportOptions,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Vec<PrecisionRow>, ReportError> {
    let (w, h) = if options.quick { (128, 96) } else { (320, 240) };
    let mut rows = vec![measure(renderer, "this scene", scene, w, h)?];
    for case in extreme_cases() {
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            return Err(ReportError::Cancelled);
        }
        rows.push(measure(renderer, case.name, &case.scene, w, h)?);
    }
    Ok(rows)
}
