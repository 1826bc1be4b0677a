//! Writes `presets/many_lights.ron`: 128 small lamps over a 20×20 field of containers, to
//! measure light culling by reach. Reproducible: `cargo run --features tools --example make_many_lights`.
//!
//! Quadratic fall-off has a long tail: a lamp of Ogre3D range 7 and brightness 1 still gives
//! half an 8-bit step 22 units away, and a hundred such tails add up to several steps. Culling
//! keeps a frame within one step of the unculled one only by leaving out no more than that sum
//! allows, so lamps of range 7 to 20 over this field can hardly be culled at all. These lamps
//! reach 2 to 4 units (the `coefficients_for_range` terms), which is what culling can use.

use lightlab::attenuation::coefficients_for_range;
use lightlab::scene::{
    Attenuation, Camera, DirectionalLight, LightColors, Object, PointLight, Scene, preset,
};

fn main() -> anyhow::Result<()> {
    let spacing = 3.0_f32;
    let side = 20;
    let half = (side - 1) as f32 * spacing / 2.0;
    let objects = (0..side * side)
        .map(|i| {
            let (x, z) = ((i % side) as f32, (i / side) as f32);
            Object {
                position: [x * spacing - half, 0.0, z * spacing - half],
                rotation_axis: [0.0, 1.0, 0.0],
                rotation_deg: ((i * 37) % 90) as f32,
                ..Object::default()
            }
        })
        .collect();
    // Warm and cool lamps over the field.
    let palette = [
        [1.0, 0.55, 0.2],
        [0.3, 0.6, 1.0],
        [1.0, 0.85, 0.5],
        [0.5, 1.0, 0.6],
        [1.0, 0.35, 0.45],
    ];
    // Small lamps: ranges 2 to 4 (the terms of `coefficients_for_range`, beyond the Ogre3D
    // table's first row of 7), so their tails stay faint where a container is far away.
    let ogre_row = |i: usize| {
        let (constant, linear, quadratic) =
            coefficients_for_range(2.0 + f64::from((i * 7 % 3) as u32));
        lightlab::attenuation::OgreRow {
            distance: 0.0,
            constant,
            linear,
            quadratic,
        }
    };
    let point_lights = (0..128)
        .map(|i| {
            let f = |k: f64| (f64::from(i) * k).fract() as f32;
            let ogre = ogre_row(i as usize);
            let colour = palette[i as usize % palette.len()];
            // Just above the top of a container picked along a Fibonacci lattice, so each
            // lamp lights a pool of its own.
            let col = (f(0.618_034) * side as f32).floor();
            let row = ((f64::from(i) + 0.5) / 128.0 * f64::from(side)).floor() as f32;
            PointLight {
                name: format!("Lamp {i}"),
                position: [
                    col * spacing - half,
                    0.8 + 0.2 * f(0.414_214),
                    row * spacing - half,
                ],
                colors: LightColors {
                    ambient: colour.map(|c| 0.01 * c),
                    diffuse: colour.map(|c| 0.6 * c),
                    specular: colour.map(|c| 0.3 * c),
                },
                attenuation: Attenuation::new(
                    ogre.constant as f32,
                    ogre.linear as f32,
                    ogre.quadratic as f32,
                ),
                ..PointLight::default()
            }
        })
        .collect();
    let scene = Scene {
        description: "Many lights: 128 small lamps (ranges 2 to 4) over a field of 400 \
                      containers, under a faint moon. Each container is reached by a fraction \
                      of them: light culling by reach draws each with those only."
            .to_owned(),
        camera: Camera {
            position: [0.0, 18.0, 38.0],
            pitch_deg: -30.0,
            ..Camera::default()
        },
        directional_light: Some(DirectionalLight {
            name: "Moon".to_owned(),
            direction: [0.3, -1.0, -0.2],
            colors: LightColors::grey(0.05, 0.18, 0.1),
            ..DirectionalLight::default()
        }),
        point_lights,
        objects,
        background: [0.02, 0.02, 0.04],
        ..Scene::default()
    };
    let problems = lightlab::scene::validate::validate(&scene);
    anyhow::ensure!(problems.is_empty(), "{problems:?}");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/many_lights.ron");
    preset::save(&scene, &path)?;
    println!("wrote {}", path.display());
    Ok(())
}
