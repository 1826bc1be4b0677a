//! The f64 reference: finite on every extreme scene, and the classic frame shows what the
//! classic scene has where it has it.

use crate::common;

use std::path::Path;

use glam::DVec3;
use lightlab::reference::ReferenceFrame;
use lightlab::scene::extremes::extreme_cases;
use lightlab::scene::preset::default_scene;
use lightlab::scene::{CLASSIC_POINT_LIGHT_POSITIONS, Scene};

fn out_dir() -> std::path::PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reference");
    std::fs::create_dir_all(&dir).expect("output dir");
    dir
}

fn frame(scene: &Scene, width: u32, height: u32, samples: u32) -> ReferenceFrame {
    common::reference_frame(scene, width, height, samples)
}

#[test]
fn every_extreme_scene_gives_finite_pixels() {
    let cases = extreme_cases();
    assert!(cases.len() >= 15);
    for case in &cases {
        let f = frame(&case.scene, 64, 48, 2);
        let bad = f.radiance.iter().filter(|c| !c.is_finite()).count();
        assert_eq!(bad, 0, "{}: {bad} non-finite pixels", case.name);
        let out_of_range = f
            .radiance
            .iter()
            .filter(|c| c.min_element() < 0.0 || c.max_element() > lightlab::guards::MAX_OUTPUT)
            .count();
        assert_eq!(out_of_range, 0, "{}", case.name);
        f.to_rgba8()
            .save(out_dir().join(format!("extreme-{}.png", case.name)))
            .expect("save");
    }
}

/// The pixel where a world point projects in a `w`×`h` frame of the default camera.
fn project(scene: &Scene, p: [f32; 3], w: u32, h: u32) -> (u32, u32) {
    let clip = scene.camera.clip_from_world(w as f32 / h as f32) * glam::Vec3::from(p).extend(1.0);
    let ndc = clip.truncate() / clip.w;
    let x = f32::midpoint(ndc.x, 1.0) * w as f32;
    let y = (1.0 - ndc.y) / 2.0 * h as f32;
    (x as u32, y as u32)
}

#[test]
fn classic_frame_shows_containers_light_cubes_and_the_flashlight() {
    let scene = default_scene();
    let (w, h) = (160, 120);
    let f = frame(&scene, w, h, 2);
    f.to_rgba8()
        .save(out_dir().join("classic-160x120.png"))
        .expect("save");
    let at = |x: u32, y: u32| f.display[(y * w + x) as usize];

    // All ten containers are in view: each has at least one pixel of one of its faces.
    for i in 0..10 {
        let ids = (1 + 6 * i)..(7 + 6 * i);
        assert!(
            f.ids.iter().any(|id| ids.contains(&(*id as usize))),
            "container {i} is not visible"
        );
    }

    // The background is the clear colour, unlit.
    assert!((at(2, 2) - DVec3::splat(0.1)).length() < 1e-7);

    // Point light 0's cube shows white at the right edge (only its far side is in view);
    // light 2 hides behind container 9 and light 3 behind container 0.
    let cube_ids = (1 + 6 * 10) as u32..(1 + 6 * 14) as u32;
    let cube_pixels: Vec<usize> = (0..f.ids.len())
        .filter(|&i| cube_ids.contains(&f.ids[i]))
        .collect();
    assert!(
        cube_pixels.len() > 10,
        "light cube 0 covers {} pixels",
        cube_pixels.len()
    );
    for &i in &cube_pixels {
        assert_eq!(f.ids[i], 61, "only light 0's -X face is visible");
        assert!(i as u32 % w >= w - 2, "at the right edge");
        if !f.edge[i] {
            assert_eq!(f.display[i], DVec3::ONE);
        }
    }
    for (light, container) in [(2, 9), (3, 0)] {
        let (x, y) = project(&scene, CLASSIC_POINT_LIGHT_POSITIONS[light], w, h);
        let id = f.ids[(y * w + x) as usize] as usize;
        assert!(
            (1 + 6 * container..7 + 6 * container).contains(&id),
            "light {light}: id {id}"
        );
    }

    // The flashlight sits at the eye, so the angle of a pixel's ray from the view axis is the
    // spot's θ: on container 0, pixels inside the 12.5° inner cone gain a lot from it; on
    // any container, pixels beyond the 15° outer cone gain nothing.
    let mut dark = scene.clone();
    dark.spot_lights[0].enabled = false;
    let g = frame(&dark, w, h, 2);
    let tan_half = (scene.camera.fov_deg.to_radians() / 2.0).tan();
    let angle_deg = |x: u32, y: u32| {
        let nx = (2.0 * (x as f32 + 0.5) / w as f32 - 1.0) * tan_half * (w as f32 / h as f32);
        let ny = (1.0 - 2.0 * (y as f32 + 0.5) / h as f32) * tan_half;
        nx.hypot(ny).atan().to_degrees()
    };
    let (mut inside, mut outside) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            if !(1..61).contains(&f.ids[i]) || f.edge[i] {
                continue;
            }
            let gain = (f.radiance[i] - g.radiance[i]).max_element();
            let a = angle_deg(x, y);
            if a < 12.0 && (1..7).contains(&f.ids[i]) {
                inside += 1;
                assert!(gain > 0.2, "inner cone pixel ({x}, {y}) gains only {gain}");
            } else if a > 15.5 {
                outside += 1;
                assert!(
                    gain.abs() < 1e-12,
                    "pixel ({x}, {y}) beyond the cone gains {gain}"
                );
            }
        }
    }
    assert!(
        inside > 100 && outside > 1000,
        "inside {inside}, outside {outside}"
    );
}

#[test]
fn supersampling_smooths_edges_but_keeps_interiors() {
    let scene = default_scene();
    let one = frame(&scene, 80, 60, 1);
    let four = frame(&scene, 80, 60, 4);
    assert_eq!(one.ids, four.ids);
    // Interior pixels of flat faces change little; edges change most.
    let diff = |i: usize| (one.display[i] - four.display[i]).abs().max_element();
    let interior: Vec<f64> = (0..one.ids.len())
        .filter(|&i| !four.edge[i])
        .map(diff)
        .collect();
    let edges: Vec<f64> = (0..one.ids.len())
        .filter(|&i| four.edge[i])
        .map(diff)
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(!interior.is_empty() && !edges.is_empty());
    assert!(mean(&interior) < mean(&edges));
}

/// The report's adaptive reference (8×8 rays, 16×16 where a pixel has not settled) against
/// the full 16×16 frame: the same picture within a small fraction of a step, for a fraction
/// of the rays. Scenes: the classic one in both encodings and one with many spotlights.
#[test]
fn the_adaptive_reference_matches_the_full_one() {
    use lightlab::reference::compare::expected_8bit;
    use lightlab::reference::{FrameOptions, Materials, Refine};
    use lightlab::scene::OutputEncoding;
    let never = std::sync::atomic::AtomicBool::new(false);
    let mut gamma = default_scene();
    gamma.render.output.encoding = OutputEncoding::GammaCorrect;
    let horror = lightlab::scene::preset::builtin("horror")
        .expect("built in")
        .scene()
        .expect("parses");
    for (name, scene) in [
        ("classic", default_scene()),
        ("gamma", gamma),
        ("horror", horror),
    ] {
        let (w, h) = (96, 54);
        let materials = Materials::load(&scene, None).expect("maps load");
        let options = |samples| FrameOptions {
            width: w,
            height: h,
            samples,
        };
        let full = lightlab::reference::render_frame(&scene, &materials, options(16), &|_| {});
        let refine = Refine {
            samples: 16,
            threshold: 0.5,
        };
        let adaptive = lightlab::reference::render_frame_refined_until(
            &scene,
            &materials,
            options(8),
            Some(refine),
            &|_| {},
            &never,
        )
        .expect("not stopped");
        let pixels = (w * h) as usize;
        let (mut squares, mut largest) = (0.0, 0.0_f64);
        for i in 0..pixels {
            let d = (expected_8bit(&adaptive.frame, i) - expected_8bit(&full, i)).abs();
            squares += d.length_squared() / 3.0;
            largest = largest.max(d.max_element());
        }
        let rmse = (squares / pixels as f64).sqrt();
        let share = adaptive.refined as f64 / pixels as f64;
        eprintln!(
            "{name}: RMSE {rmse:.4}, largest {largest:.3} steps, {:.0}% refined",
            share * 100.0
        );
        assert!(
            rmse < 0.1 && largest < 2.0,
            "{name}: RMSE {rmse}, largest {largest}"
        );
        assert!(share < 0.7, "{name}: {share} of the pixels refined");
        assert_eq!(adaptive.frame.ids, full.ids, "{name}: the same faces");
    }
}
