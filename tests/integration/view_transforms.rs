//! The scene-linear path against the f64 reference: every view transform on every shipped
//! preset in both encodings, the classic path left as it was, and the float frame's values.
//! Pictures go to `target/tmp/view_transforms/`.

use crate::common;

use common::{gpu, gpu_frame, out_dir, reference_frame, save_pictures};
use lightlab::reference::compare::{Region, compare_rgba8};
use lightlab::render::{RenderTarget, TargetKind};
use lightlab::scene::preset::default_scene;
use lightlab::scene::{OutputEncoding, ViewTransform};

/// The frame size of these comparisons (the classic comparisons' size: smaller frames put
/// more of their interior pixels next to an edge, and the bounds are set for this one).
const SIZE: (u32, u32) = (512, 384);

#[test]
fn every_transform_matches_the_reference_on_every_preset() {
    let Some(mut shared) = gpu() else { return };
    let dir = out_dir("view_transforms");
    let mut failures = Vec::new();
    let mut worst: (f64, f64) = (0.0, 0.0);
    // Each preset in one encoding, alternately. Exposure scales the shading's error by 2^EV
    // where a transform is linear (Clamp), so the classic presets are compared at 0 EV (Clamp
    // then forced through the float frame) and the gamma-correct ones at −0.5 EV.
    for (k, preset) in crate::common::presets_of_their_own() {
        let (encoding, ev) = if k % 2 == 0 {
            (OutputEncoding::Classic, 0.0)
        } else {
            (OutputEncoding::GammaCorrect, -0.5)
        };
        {
            let mut scene = preset.scene().expect("parses");
            scene.render.output.encoding = encoding;
            // The radiance does not depend on the transform: one reference per preset.
            let mut reference = reference_frame(&scene, SIZE.0, SIZE.1, 1);
            // The classic path's own error, the bar for Clamp through the float frame.
            let classic = (encoding == OutputEncoding::Classic).then(|| {
                let actual = gpu_frame(&mut shared, &scene, SIZE.0, SIZE.1, 1);
                let s = compare_rgba8(&actual, &reference, Region::Interior);
                eprintln!(
                    "{}: classic path: rmse {:.3}, p99 {:.2}",
                    preset.name, s.rmse, s.p99
                );
                s
            });
            for t in ViewTransform::ALL {
                scene.render.output.view_transform = t;
                scene.render.output.exposure_ev = ev;
                reference.output = scene.render.output;
                shared.renderer.linear.always = true;
                let actual = gpu_frame(&mut shared, &scene, SIZE.0, SIZE.1, 1);
                shared.renderer.linear.always = false;
                let s = compare_rgba8(&actual, &reference, Region::Interior);
                let name = format!("{}-{:?}-{}", preset.name, encoding, t.cli_name());
                // False colour is a step function: a pixel on a band's edge may land in the
                // neighbouring band. Its bound is on how many do (1 %), not on steps.
                let ok = match (t, classic) {
                    (ViewTransform::FalseColour, _) => s.p99 <= 2.0,
                    // Clamp at 0 EV is the classic picture: as close as the classic path.
                    (ViewTransform::Clamp, Some(c)) => s.rmse <= c.rmse + 0.02 && s.p99 <= 2.0,
                    _ => s.rmse < 0.5 && s.p99 <= 2.0,
                };
                eprintln!(
                    "{name}: interior {} px, rmse {:.3}, p99 {:.2}, max {:.1}",
                    s.pixels, s.rmse, s.p99, s.max
                );
                if t != ViewTransform::FalseColour {
                    worst = (worst.0.max(s.rmse), worst.1.max(s.p99));
                }
                save_pictures(&dir, &name, &actual, &reference, ok);
                if !ok {
                    failures.push(format!("{name}: rmse {:.3}, p99 {:.2}", s.rmse, s.p99));
                }
            }
        }
    }
    eprintln!(
        "worst over presets and transforms: rmse {:.3}, p99 {:.2}",
        worst.0, worst.1
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn clamp_at_zero_ev_takes_the_classic_path_and_other_settings_the_float_one() {
    let Some(mut shared) = gpu() else { return };
    let device = shared.renderer.device().clone();
    let target = RenderTarget::new(&device, 160, 120, 1, TargetKind::Display);
    let mut scene = default_scene();
    shared.renderer.render(&scene, &target).expect("renders");
    assert!(
        shared.renderer.linear_frame().is_none(),
        "no float frame at Clamp, 0 EV"
    );
    let queue = shared.renderer.queue().clone();
    let classic = target.read_rgba8(&device, &queue).expect("reads");

    scene.render.output.exposure_ev = 2.0;
    shared.renderer.render(&scene, &target).expect("renders");
    let linear = shared.renderer.linear_frame().expect("a float frame");
    assert_eq!((linear.width, linear.samples), (160, target.samples));
    let brighter = target.read_rgba8(&device, &queue).expect("reads");
    let sum = |img: &image::RgbaImage| img.pixels().map(|p| u64::from(p[0])).sum::<u64>();
    assert!(sum(&brighter) > sum(&classic) * 3 / 2, "+2 EV is brighter");

    // Forcing the float path at Clamp and 0 EV gives the classic picture back, within the
    // rounding of half floats (a byte at most, and only where a value sits on a boundary).
    scene.render.output.exposure_ev = 0.0;
    shared.renderer.linear.always = true;
    shared.renderer.render(&scene, &target).expect("renders");
    shared.renderer.linear.always = false;
    let through_float = target.read_rgba8(&device, &queue).expect("reads");
    // Single-sampled, the two differ only by half-float rounding: never more than a step.
    // (The classic background, 0.1, is 25.5 steps: a tie the display target's clear puts on
    // 26 and the float frame's 0.09998 on 25.)
    let mut differ = 0;
    for (a, b) in classic.pixels().zip(through_float.pixels()) {
        let step = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
        assert!(step <= 1, "{a:?} against {b:?}");
        differ += usize::from(step > 0);
    }
    eprintln!(
        "Clamp at 0 EV through the float frame: {differ} of {} pixels a step apart",
        160 * 120
    );
}

#[test]
fn the_float_frame_holds_the_references_radiance() {
    let Some(mut shared) = gpu() else { return };
    // Flat maps leave out texture filtering (where GPUs blend texels with 8-bit weights):
    // what is left is f32 shading and half-float storage against f64.
    let mut scene = default_scene();
    scene.materials[0].diffuse_map = lightlab::scene::Map::Flat([0.8, 0.6, 0.4]);
    scene.materials[0].specular_map = lightlab::scene::Map::Flat([0.5; 3]);
    scene.render.output.view_transform = ViewTransform::Agx;
    let (w, h) = (128, 96);
    let device = shared.renderer.device().clone();
    let queue = shared.renderer.queue().clone();
    let target = RenderTarget::new(&device, w, h, 1, TargetKind::Display);
    shared.renderer.render(&scene, &target).expect("renders");
    let pixels = shared
        .renderer
        .linear_frame()
        .expect("a float frame")
        .read_f16(&device, &queue)
        .expect("reads");
    let reference = reference_frame(&scene, w, h, 1);
    let mut worst: f64 = 0.0;
    let mut above_one = 0;
    for (i, p) in pixels.iter().enumerate() {
        if reference.edge[i] {
            continue;
        }
        let r = reference.radiance[i];
        for (g, e) in [(p[0], r.x), (p[1], r.y), (p[2], r.z)] {
            if e > 0.05 {
                worst = worst.max((f64::from(g) - e).abs() / e);
            }
            if e > 1.0 {
                above_one += 1;
            }
        }
    }
    eprintln!(
        "float frame: largest relative error where lit {worst:.2e}, {above_one} channels above 1"
    );
    // Half's rounding is at most 2^-11 relative; the GPU's f32 shading adds a little.
    assert!(worst < 2.0e-3, "relative error {worst}");
    assert!(
        above_one > 0,
        "the classic scene has light beyond 1 to keep"
    );
}

/// Idle refinement converges on the reference's supersampling: 16 jittered frames on a 4×4
/// grid against the reference's 4×4 rays, every pixel counted (edges too), at Clamp and 0 EV
/// (each sample clamped, as MSAA resolves) and at AgX +1 EV (the light averaged, then
/// transformed).
#[test]
fn refinement_converges_to_the_supersampled_reference() {
    let Some(mut shared) = gpu() else { return };
    let (w, h) = (160, 120);
    let device = shared.renderer.device().clone();
    let queue = shared.renderer.queue().clone();
    let target = RenderTarget::new(&device, w, h, 1, TargetKind::Display);
    for (name, transform, ev) in [
        ("clamp", ViewTransform::Clamp, 0.0),
        ("agx", ViewTransform::Agx, 1.0),
    ] {
        let mut scene = default_scene();
        scene.render.output.view_transform = transform;
        scene.render.output.exposure_ev = ev;
        let reference = reference_frame(&scene, w, h, 4);
        let mut curve = Vec::new();
        for k in 0..16 {
            shared
                .renderer
                .refine(&scene, &target, (k, 4), true)
                .expect("refines");
            if [0, 3, 15].contains(&k) {
                let image = target.read_rgba8(&device, &queue).expect("reads");
                let all = compare_rgba8(&image, &reference, Region::All);
                curve.push(all.rmse);
                if k == 15 {
                    save_pictures(
                        &out_dir("view_transforms"),
                        &format!("refined-{name}"),
                        &image,
                        &reference,
                        all.rmse < 0.5,
                    );
                }
            }
        }
        eprintln!(
            "refinement {name}: rmse after 1, 4, 16 frames {curve:.3?} (4×4 reference, all pixels)"
        );
        assert!(curve[0] > curve[1] && curve[1] > curve[2], "{curve:?}");
        assert!(curve[2] < 0.5, "{curve:?}");
    }
}
